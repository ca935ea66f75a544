"""Fully nonlinear potential flow in a 2D rectangular tank section: the reference solver
(docs/nonlinear.md §8).

σ-transformed finite differences after Turnbull, Borthwick & Eatock Taylor (2003, Int J Numer
Meth Fluids 42:641) and Frandsen (2004, J Comput Phys 196:53): the liquid 0 ≤ z ≤ D(x, t) =
h + ζ(x, t), −L/2 ≤ x ≤ L/2 (tank axes of the section: x along the motion, z up from the
bottom) is mapped onto the fixed rectangle (x, σ = z/D) ∈ [−L/2, L/2] × [0, 1]. In the tank
frame under the translation accelerations a = (a_x, a_z) (the linear model's q, heel term
included) the relative potential φ solves

    φ_xx + 2 σ_x φ_xσ + (σ_x² + D⁻²) φ_σσ + σ_xx φ_σ = 0,   σ_x = −σ D_x/D,
    σ_xx = −σ (D_xx/D − 2 D_x²/D²),

with φ_x = 0 on the walls (where D_x = 0: the flow reflects evenly), φ_σ = 0 on the bottom and
φ = ψ on σ = 1; the surface ζ and the surface potential ψ(x, t) = φ(x, D, t) move by the exact
kinematic and dynamic conditions (Zakharov's form)

    ζ_t = W (1 + ζ_x²) − ψ_x ζ_x,   ψ_t = −(g + a_z) ζ − a_x x − ½ ψ_x² + ½ W² (1 + ζ_x²),

W = φ_z = φ_σ/D at the surface. Second-order central differences on a uniform grid (one-sided
second order for W), one banded LU solve per stage, classical RK4 in time; an optional
Longuet-Higgins & Cokelet (1976) 5-point smoothing of ζ and ψ every ``smooth_every`` steps for
steep waves. Arrays in, arrays out; no model objects.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sl
import scipy.sparse as sp


@dataclass(frozen=True)
class Grid:
    """The σ-grid of a tank section: ``length`` L, ``depth`` h [m], ``nx`` nodes along x (walls
    included), ``nz`` levels in σ (bottom and surface included), ``g`` [m/s²]."""

    length: float
    depth: float
    nx: int
    nz: int
    g: float = 9.81

    @property
    def x(self) -> np.ndarray:
        """Node abscissae [m], tank axes (centre 0)."""
        return np.linspace(-0.5 * self.length, 0.5 * self.length, self.nx)

    @property
    def dx(self) -> float:
        return self.length / (self.nx - 1)

    @property
    def dsig(self) -> float:
        return 1.0 / (self.nz - 1)


def _dx1(f: np.ndarray, dx: float) -> np.ndarray:
    """∂f/∂x, central, even reflection at the walls (f_x = 0 there)."""
    g = np.empty_like(f)
    g[1:-1] = (f[2:] - f[:-2]) / (2 * dx)
    g[0] = g[-1] = 0.0
    return g


def _dx2(f: np.ndarray, dx: float) -> np.ndarray:
    """∂²f/∂x², central, even reflection at the walls."""
    g = np.empty_like(f)
    g[1:-1] = (f[2:] - 2 * f[1:-1] + f[:-2]) / dx**2
    g[0] = 2 * (f[1] - f[0]) / dx**2
    g[-1] = 2 * (f[-2] - f[-1]) / dx**2
    return g


#: the nine-point stencil of the transformed Laplacian: (di, dj) of each coefficient
_STENCIL = ((0, 0), (1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (-1, -1), (1, -1), (-1, 1))


@functools.lru_cache(maxsize=16)
def _pattern(nx: int, nz: int):
    """Where each stencil coefficient of every unknown goes, for an nx × nz grid (the unknowns
    φ_{i,j}, j = 0 … nz − 2, numbered i (nz − 1) + j): (row, col) of the entries of A (the walls
    and the bottom reflected evenly; the reflected duplicates are summed), and (row, surface
    node) of the entries that fall on the Dirichlet level j = nz − 1 (the map ψ ↦ b). Each is
    a pair of index arrays over the coefficients in :data:`_STENCIL` order, unknown by unknown,
    with the masks that select them."""
    nu = nz - 1
    I, J = np.meshgrid(np.arange(nx), np.arange(nu), indexing="ij")
    I, J = I.ravel(), J.ravel()
    r = I * nu + J
    rows, cols, top = [], [], []
    for di, dj in _STENCIL:
        ii, jj = I + di, J + dj
        ii = np.where(ii < 0, -ii, ii)  # wall reflection
        ii = np.where(ii > nx - 1, 2 * (nx - 1) - ii, ii)
        jj = np.where(jj < 0, -jj, jj)  # bottom reflection
        top.append(jj == nz - 1)
        rows.append(r)
        cols.append(np.where(top[-1], ii, ii * nu + jj))
    top = np.concatenate(top)
    rows, cols = np.concatenate(rows), np.concatenate(cols)
    return (rows[~top], cols[~top]), (rows[top], cols[top]), top


def _coefficients(grid: Grid, zeta: np.ndarray) -> np.ndarray:
    """The stencil coefficients of every unknown, (9 nx (nz − 1),) in :data:`_STENCIL` order,
    unknown by unknown (as :func:`_pattern`), of the transformed Laplace equation for the
    surface ζ."""
    nz = grid.nz
    dx, ds = grid.dx, grid.dsig
    D = grid.depth + zeta
    Dx, Dxx = _dx1(zeta, dx), _dx2(zeta, dx)
    S = (np.arange(nz - 1) * ds)[None, :]  # the unknown levels
    sx = -S * (Dx / D)[:, None]  # (nx, nz − 1)
    sxx = -S * ((Dxx / D) - 2 * (Dx / D) ** 2)[:, None]
    cxx = np.full(sx.shape, 1.0 / dx**2)
    css = (sx**2 + (1 / D**2)[:, None]) / ds**2
    cs = sxx / (2 * ds)
    cxs = 2 * sx / (4 * dx * ds)
    # mixed term: zero at the walls (σ_x = 0 there) and at the bottom (σ = 0)
    c = (-2 * cxx - 2 * css, cxx, cxx, css + cs, css - cs, cxs, cxs, -cxs, -cxs)
    return np.concatenate([a.ravel() for a in c])


def laplace_matrix(grid: Grid, zeta: np.ndarray):
    """(A, Top): the sparse system A φ = b of the transformed Laplace equation for the
    unknowns φ_{i,j}, j = 0 … nz − 2 (the surface level is Dirichlet), and the map
    ψ ↦ b (a sparse matrix: b = −Top ψ). The solver takes the same entries as a band
    (:func:`_potential`); this form is its check (tests/kernels/test_fnpf2d.py)."""
    (r, c), (tr, tc), top = _pattern(grid.nx, grid.nz)
    v = _coefficients(grid, zeta)
    n = grid.nx * (grid.nz - 1)
    A = sp.csc_matrix((v[~top], (r, c)), shape=(n, n))
    Top = sp.csr_matrix((v[top], (tr, tc)), shape=(n, grid.nx))
    return A, Top


def _potential(grid: Grid, zeta: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """φ at the unknowns (nx (nz − 1),) for the surface ζ and the surface potential ψ: A φ =
    −Top ψ of :func:`laplace_matrix`, solved as the banded system it is (with the unknowns
    numbered i (nz − 1) + j no entry lies farther than nz from the diagonal): LAPACK's banded
    LU (``gbsv``) instead of a general sparse LU, the same equations."""
    (r, c), (tr, tc), top = _pattern(grid.nx, grid.nz)
    v = _coefficients(grid, zeta)
    n = grid.nx * (grid.nz - 1)
    w = grid.nz  # half-bandwidth: |row − col| ≤ nz − 1 + 1
    ab = np.bincount((w + r - c) * n + c, weights=v[~top], minlength=(2 * w + 1) * n)
    b = -np.bincount(tr, weights=v[top] * psi[tc], minlength=n)
    return sl.solve_banded((w, w), ab.reshape(2 * w + 1, n), b, check_finite=False)


def surface_velocity(grid: Grid, zeta: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """W = φ_z at the surface [m/s] (nx): the Laplace solve, then φ_σ/D one-sided."""
    nu = grid.nz - 1
    P = _potential(grid, zeta, psi).reshape(grid.nx, nu)
    ds = grid.dsig
    phis = (3 * psi - 4 * P[:, nu - 1] + P[:, nu - 2]) / (2 * ds)
    return phis / (grid.depth + zeta)


def derivative(grid: Grid, zeta, psi, ax: float, az: float):
    """(ζ_t, ψ_t) [m/s, m²/s²] under the tank accelerations (a_x, a_z) [m/s², tank axes]."""
    W = surface_velocity(grid, zeta, psi)
    zx, px = _dx1(zeta, grid.dx), _dx1(psi, grid.dx)
    zt = W * (1 + zx**2) - px * zx
    pt = -(grid.g + az) * zeta - ax * grid.x - 0.5 * px**2 + 0.5 * W**2 * (1 + zx**2)
    return zt, pt


def _smooth(f: np.ndarray) -> np.ndarray:
    """Longuet-Higgins & Cokelet (1976) 5-point smoothing, even reflection at the walls."""
    e = np.concatenate([f[2:0:-1], f, f[-2:-4:-1]])
    return (-e[:-4] + 4 * e[1:-3] + 10 * e[2:-2] + 4 * e[3:-1] - e[4:]) / 16


def simulate(
    grid: Grid,
    zeta0,
    psi0,
    dt: float,
    A,
    smooth_every: int = 0,
    record_every: int = 1,
):
    """RK4 from (ζ₀, ψ₀) [m, m²/s] under A ((2n + 1) × 2: (a_x, a_z) [m/s²] at t₀ + k Δt/2):
    returns (t, ζ (rows × nx), ψ (rows × nx)) every ``record_every`` steps."""
    A = np.atleast_2d(np.asarray(A, float))
    n = (len(A) - 1) // 2
    z, p = np.array(zeta0, float), np.array(psi0, float)
    ts, Z, Ps = [0.0], [z.copy()], [p.copy()]
    for k in range(1, n + 1):
        a0, ah, a1 = A[2 * k - 2], A[2 * k - 1], A[2 * k]
        k1 = derivative(grid, z, p, *a0)
        k2 = derivative(grid, z + 0.5 * dt * k1[0], p + 0.5 * dt * k1[1], *ah)
        k3 = derivative(grid, z + 0.5 * dt * k2[0], p + 0.5 * dt * k2[1], *ah)
        k4 = derivative(grid, z + dt * k3[0], p + dt * k3[1], *a1)
        z = z + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        p = p + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        if smooth_every and k % smooth_every == 0:
            z, p = _smooth(z), _smooth(p)
        if not (np.all(np.isfinite(z)) and np.all(grid.depth + z > 0)):
            raise FloatingPointError(f"the free surface left the liquid at t = {k * dt:.4f} s")
        if k % record_every == 0:
            ts.append(k * dt)
            Z.append(z.copy())
            Ps.append(p.copy())
    return np.array(ts), np.array(Z), np.array(Ps)


def energy(grid: Grid, zeta, psi) -> float:
    """Energy per unit width and density [m⁴/s²]: ½ ∫ ψ (ζ_t) dx + ½ g ∫ ζ² dx, with the kinetic
    part by Green's theorem (½ ∫ φ ∂φ/∂n dS = ½ ∫ ψ (W(1 + ζ_x²) − ψ_x ζ_x) dx), trapezoid
    rule."""
    W = surface_velocity(grid, zeta, psi)
    zx, px = _dx1(zeta, grid.dx), _dx1(psi, grid.dx)
    flux = W * (1 + zx**2) - px * zx
    w = np.full(grid.nx, grid.dx)
    w[0] = w[-1] = 0.5 * grid.dx
    return float(0.5 * np.sum(w * psi * flux) + 0.5 * grid.g * np.sum(w * zeta**2))
