"""Fourier-harmonic pressure FE model of a tank of revolution (docs/design.md §4).

The liquid of a tank of revolution about the tank z axis is meshed in the meridian half-plane
(x[0] = r, x[1] = z, tank frame, z up, bottom centre at the origin) with 4-node quads. The excess
pressure is expanded in Fourier harmonics (Zienkiewicz & Taylor, *The Finite Element Method*,
vol. 1, ch. "Axisymmetric problems with non-symmetric loading"):

    p(r, z, θ) = Σ_m p_m(r, z) cos mθ  (+ the sin mθ components, which have the same matrices).

With p_m = Σ_j N_j(r, z) p_mj and the test function N_i cos mθ, the Galerkin form of the paper's
field equations (Mitra et al. 2012, eqs. 6–9) decouples per harmonic, and every 3D integral becomes
a meridian integral times the θ-integral c_m = ∫ cos² mθ dθ (2π for m = 0, π for m ≥ 1):

    K_m,ij = c_m ∫∫ (∂_r N_i ∂_r N_j + ∂_z N_i ∂_z N_j + m² N_i N_j / r²) r dr dz
    M_m,ij = c_m [ (1/c²) ∫∫ N_i N_j r dr dz + (1/g) ∫_fs N_i N_j r dr ]

A harmonic m ≥ 1 vanishes on the axis (p_m ~ r^m), so the axis nodes are Dirichlet p_m = 0 and
are not DOFs; with them removed the m²/r² term is integrable and the 2×2 Gauss points (interior to
the elements) never sit on r = 0. Quadrature: 2×2 Gauss in the quads, 2 points on the edges
(docs/design.md §4). Everything is vectorized by scikit-fem; no Python loops over elements.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp
import skfem
from skfem import BilinearForm, LinearForm

from slosh_cli.fem.fe_model import FEModel
from slosh_cli.mesh import TankMesh


@BilinearForm
def _grad_r(u, v, w):
    """∫∫ ∇_rz u·∇_rz v r dr dz (the meridian part of ∇N_i·∇N_j dV / dθ)."""
    r = w.x[0]
    return (u.grad[0] * v.grad[0] + u.grad[1] * v.grad[1]) * r


@BilinearForm
def _circ(u, v, w):
    """∫∫ u v / r² r dr dz (the circumferential ∂_θ term, times m²)."""
    return u * v / w.x[0]


@BilinearForm
def _mass_r(u, v, w):
    """∫ u v r (volume: dr dz; free surface: dr)."""
    return u * v * w.x[0]


def _rz_moment(n_r, n_z, r, z):
    """Meridian factor of (x × n)_y = z n_x − x n_z = cos θ (z n_r − r n_z)."""
    return z * n_r - r * n_z


# ∫ N_i f(n, x) r dl over boundary edges, f the meridian factor of a rigid-acceleration component
_EDGE_NR = LinearForm(lambda v, w: v * w.n[0] * w.x[0])
_EDGE_NZ = LinearForm(lambda v, w: v * w.n[1] * w.x[0])
_EDGE_MY = LinearForm(lambda v, w: v * _rz_moment(w.n[0], w.n[1], w.x[0], w.x[1]) * w.x[0])
_EDGE_ONE = LinearForm(lambda v, w: v * w.x[0])


def theta_factor(m: int) -> float:
    """c_m = ∫₀^{2π} cos² mθ dθ: 2π for m = 0, π for m ≥ 1 [-]."""
    return 2.0 * math.pi if m == 0 else math.pi


def _rigid_rows(fb: skfem.FacetBasis, m: int, n: int) -> np.ndarray:
    """6 × n boundary integrals ∮ N_i cos mθ (rigid component k)·n dΓ, θ-integral included.

    Components k = a_x, a_y, a_z, α_x, α_y, α_z of the cos mθ load (FEModel docstring):
    m = 0 carries a_z (2π ∫ N n_z r dl); m = 1 carries a_x (π ∫ N n_r r dl) and α_y
    (π ∫ N (z n_r − r n_z) r dl); every other entry is zero (yaw of a body of revolution and
    m ≥ 2 have no rigid forcing).
    """
    rows = np.zeros((6, n))
    if m == 0:
        rows[2] = 2.0 * math.pi * _EDGE_NZ.assemble(fb)
    elif m == 1:
        rows[0] = math.pi * _EDGE_NR.assemble(fb)
        rows[4] = math.pi * _EDGE_MY.assemble(fb)
    return rows


def assemble_harmonic(tm: TankMesh, m: int, rho: float, sound_speed: float, g: float) -> FEModel:
    """Assemble K, M, B, L of Fourier harmonic ``m`` of a tank of revolution (docs/design.md §4).

    ``tm``: a meridian mesh (``skfem.MeshQuad``, x[0] = r, x[1] = z [m], tank frame).
    ``m`` ≥ 0 the harmonic; ``rho`` liquid density [kg/m³]; ``sound_speed`` c [m/s] (``inf``:
    incompressible); ``g`` [m/s²].

    The matrices are the true 3D integrals of the cos mθ mode (paper eqs. 7–8 with the θ-integral
    c_m, Zienkiewicz's harmonic decomposition), over the DOFs ``dofs`` (all mesh nodes for m = 0;
    the nodes off the axis for m ≥ 1):

    - ``K`` [m]  = c_m ∫∫ (∂_r N_i ∂_r N_j + ∂_z N_i ∂_z N_j + m² N_i N_j / r²) r dr dz;
    - ``M`` [s² m] = c_m [(1/c²) ∫∫ N_i N_j r dr dz + (1/g) ∫_fs N_i N_j r dr];
    - ``B`` [Pa m per m/s²] (n × 6) = −ρ ∮ N_i cos mθ (rigid component)·n dΓ over the whole closed
      boundary (walls and free surface; the axis is not a boundary): m = 0 column 2 (a_z),
      m = 1 columns 0 (a_x) and 4 (α_y); zero for m ≥ 2;
    - ``L`` [m², m³] (6 × n): the wall (not free-surface) integrals of the same components without
      −ρ: the force/moment [F_x..M_z] on the walls of p = N_j cos mθ about the tank origin;
    - ``fs_weights`` [m²] = c_m ∫_fs N_i r dr: for m = 0 the free-surface area of each node
      (∫_fs N_i dA), for m ≥ 1 the cos²-weighted area ∫_fs N_i cos² mθ dA, so that
      Σ_i w_i ζ_i ζ_i' gives the surface product of two cos mθ elevations (∫ ζ dA itself is 0);
    - ``fs_xy`` [m]: (r, 0) of the free-surface DOFs.
    """
    if m < 0:
        raise ValueError(f"the harmonic m must be >= 0, got {m}")
    mesh = tm.mesh
    n_all = mesh.p.shape[1]
    cm = theta_factor(m)
    elem = skfem.ElementQuad1()
    basis = skfem.Basis(mesh, elem, intorder=3)
    K = _grad_r.assemble(basis)
    if m:
        K = K + (m * m) * _circ.assemble(basis)
    if math.isfinite(sound_speed):
        M = _mass_r.assemble(basis) / sound_speed**2
    else:
        M = sp.csr_matrix((n_all, n_all))
    fs_nodes = tm.free_surface_nodes
    if len(tm.free_surface):
        fb_fs = skfem.FacetBasis(mesh, elem, facets=tm.free_surface, intorder=3)
        M = M + _mass_r.assemble(fb_fs) / g
        weights_all = cm * _EDGE_ONE.assemble(fb_fs)
    else:
        weights_all = np.zeros(n_all)
    bnd = np.concatenate([tm.wall, tm.free_surface])
    fb_all = skfem.FacetBasis(mesh, elem, facets=bnd, intorder=3)
    fb_wall = skfem.FacetBasis(mesh, elem, facets=tm.wall, intorder=3)
    B_all = -rho * _rigid_rows(fb_all, m, n_all).T
    L_all = _rigid_rows(fb_wall, m, n_all)

    if m:
        dofs = np.setdiff1d(np.arange(n_all), tm.axis_nodes)
    else:
        dofs = np.arange(n_all)
    K = (cm * K).tocsr()[dofs][:, dofs]
    M = (cm * M).tocsr()[dofs][:, dofs]
    fs_nodes = fs_nodes[np.isin(fs_nodes, dofs)]
    fs = np.searchsorted(dofs, fs_nodes)
    fs_xy = np.column_stack([mesh.p[0, fs_nodes], np.zeros(len(fs_nodes))])
    return FEModel(
        K=K.tocsr(),
        M=M.tocsr(),
        B=B_all[dofs],
        L=L_all[:, dofs],
        dofs=dofs,
        fs=fs,
        fs_xy=fs_xy,
        fs_weights=weights_all[fs_nodes],
        rho=rho,
        g=g,
        sound_speed=sound_speed,
        harmonic=m,
    )
