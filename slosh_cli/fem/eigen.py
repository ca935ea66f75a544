"""Natural modes of ``K φ = ω² M φ`` (docs/design.md §4): exact condensation, dense, or Lanczos.

Only the DOFs that carry mass have finite eigenvalues: all DOFs of a compressible liquid, the
free-surface DOFs alone of an incompressible one (M = (1/g) ∫_fs N_i N_j dΓ; the interior is
massless). Three routes, chosen by :func:`natural_modes`:

- **condensed** (incompressible, few mass DOFs or many modes asked): the interior DOFs i carry
  no mass, so K p = λ M p condenses exactly onto the mass DOFs s (static condensation, Guyan
  1965, exact here because the condensed DOFs are massless; docs/tank_response.md §3):
  K̃ φ_s = λ M_ss φ_s with K̃ = K_ss − K_si K_ii⁻¹ K_is, solved densely (``eigh``, all n_s
  modes), and p_i = −K_ii⁻¹ K_is φ_s. K̃ + σ M_ss is the trailing block of one sparse LU of
  K + σ M ordered with the mass DOFs last (the construction of
  :func:`slosh_cli.tank.modal.build_modal`).
- **dense** (n ≤ ``DENSE_LIMIT``): ``eigh(M, K − σM)``, μ = 1/(λ − σ), infinite λ (μ = 0)
  dropped.
- **Lanczos** (many mass DOFs, few modes): ARPACK shift-invert (``eigsh``, σ < 0 so K − σM is
  positive definite although K is singular), the Ritz vectors purified by one more application
  of (K − σM)⁻¹M (with a singular M they carry spurious massless components: on the paper tank
  with 101 modes the residuals of the upper half were 0.6–0.9 before, 1e-13 after), every pair
  checked by its residual; a failure or an inaccurate pair falls back to the condensed route (or
  the dense one).

Why the Lanczos route failed before (ARPACK error −9999 on tanks of revolution). In shift-invert
mode ARPACK builds a Krylov basis of OP = (K − σM)⁻¹ M, whose range has the dimension of the
mass DOFs, n_s (21 free-surface nodes of a meridian mesh with 20 elements along the radius).
SciPy's default basis size ncv = max(2k + 1, 20) = 23 for k = 11 exceeds it: after n_s steps the
basis spans the whole range, and every new start vector ARPACK draws is, after OP, again inside
it, so the factorization cannot be extended (−9999, "could not build an Arnoldi factorization").
Whether it failed depended on round-off — about a quarter of the fills. The condensed route
never builds a Krylov basis; the Lanczos route now keeps ncv below n_s.

The constant-pressure mode (K 1 = 0: 3D models and harmonic m = 0) has λ = 0 and is dropped: the
smallest eigenvalue when K 1 = 0, none otherwise (harmonics m ≥ 1, Dirichlet on the axis).

Symmetry. A mesh that is its own mirror image in x = 0 and/or y = 0 (a box, a prismatic section
symmetric about its centre line: the mirrors of its structured grid, with K and M unchanged by
each, :mod:`slosh_cli.fem.symmetry`) has K and M block diagonal in the basis Q = [Q_χ] of the
characters of the mirrors' group: each class's pencil Q_χᵀ K Q_χ, Q_χᵀ M Q_χ (a quarter of the
DOFs for two mirrors) is solved by the routes above for ``count`` modes, φ = Q_χ y (M-normalised:
Q is orthonormal), and the lowest ``count`` of all classes are the pencil's. The constant mode
lies in the class of the trivial character. The same eigenvalues to round-off (7e-15 on the
paper's tank), for four smaller factors and Lanczos runs: the paper's tank, 20 modes, 3.8 → 1.4 s
at 50 % fill, 8.5 → 2.2 s at 90 % (docs/performance.md, "Natural modes").
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import reverse_cuthill_mckee

from slosh_cli.errors import SloshRunError
from slosh_cli.fem.linalg import Factor, nested_dissection, trailing_block
from slosh_cli.fem.symmetry import basis_matrix, grid_reflections, sparse_commutes, symmetry_basis

#: Below this size the pencil is solved densely.
DENSE_LIMIT = 300
#: Incompressible models with at most this many mass DOFs are condensed and solved densely.
CONDENSE_LIMIT = 800
#: ... and so are those asked for more than this share of their mass DOFs (Lanczos would need a
#: basis nearly as large as the problem).
CONDENSE_SHARE = 0.125
#: A full dense solve is the last resort of a failed Lanczos run up to this size.
DENSE_FALLBACK = 4000
#: Largest relative residual ‖Kφ − λMφ‖ / (‖Kφ‖ + λ‖Mφ‖) accepted from Lanczos.
RESIDUAL_TOL = 1e-6
#: σ of the trailing-block factor: SIGMA_REL · mean(diag K_ss) / mean(diag M_ss) (> 0).
SIGMA_REL = 1e-2


class LanczosFailure(RuntimeError):
    """The Lanczos route cannot or did not deliver accurate pairs (the caller falls back)."""


def mass_dofs(M: sp.spmatrix) -> np.ndarray:
    """Mask of the DOFs that carry mass (M is positive semi-definite: a zero diagonal entry means
    a zero row)."""
    d = np.abs(sp.csr_matrix(M).diagonal())
    if d.size == 0 or d.max() <= 0:
        return np.zeros(d.size, bool)
    return d > 1e-12 * d.max()


def has_constant_mode(K: sp.spmatrix) -> bool:
    """True when K 1 = 0 (to round-off): the constant pressure is a zero-frequency mode."""
    K = sp.csr_matrix(K)
    return bool(np.abs(K @ np.ones(K.shape[0])).max() <= 1e-10 * abs(K).sum(axis=1).max())


def natural_modes(
    K: sp.spmatrix,
    M: sp.spmatrix,
    count: int,
    sigma: float | None = None,
    grid: np.ndarray | None = None,
):
    """The ``count`` lowest non-zero modes: (ω [rad/s] ascending, shapes (n × count), M-normalised).

    At most the finite modes exist (the mass DOFs less the constant mode): asking for more returns
    them all. ``sigma`` [rad²/s²] < 0: the Lanczos shift (default −1; a value near −λ₁/2 converges
    fastest). ``grid``: structured-grid indices of the DOFs (nested-dissection ordering; and the
    mirrors of a mesh that is its own mirror image: module docstring, "Symmetry").
    Raises :class:`SloshRunError` only if every route fails.
    """
    K = sp.csr_matrix(K)
    M = sp.csr_matrix(M)
    zero = has_constant_mode(K)
    perms = []
    if grid is not None and len(grid) == K.shape[0]:
        perms = [p for p in grid_reflections(grid) if sparse_commutes(K, p)
                 and sparse_commutes(M, p)]  # fmt: skip
    if not perms:
        return _natural_modes(K, M, count, sigma, grid, zero)
    n, grid = K.shape[0], np.asarray(grid)
    omegas, shapes = [], []
    for idx, coef in symmetry_basis(perms):
        Q = basis_matrix(idx, coef, n)
        trivial = bool(np.all(coef > 0))  # the class of the constant mode (K 1 = 0)
        w, v = _natural_modes((Q.T @ K @ Q).tocsr(), (Q.T @ M @ Q).tocsr(), count, sigma,
                              grid[idx].min(axis=1), zero and trivial)  # fmt: skip
        omegas.append(w)
        shapes.append(Q @ v)
    omega = np.concatenate(omegas)
    order = np.argsort(omega, kind="stable")[: int(count)]
    return omega[order], np.concatenate(shapes, axis=1)[:, order]


def _natural_modes(K: sp.csr_matrix, M: sp.csr_matrix, count: int, sigma, grid, zero: bool):
    """:func:`natural_modes` of one pencil, whole; ``zero``: it has the constant mode (λ = 0,
    dropped)."""
    n = K.shape[0]
    mass = mass_dofs(M)
    n_mass = int(mass.sum())
    count = min(int(count), n_mass - int(zero))
    if count <= 0:
        return np.zeros(0), np.zeros((n, 0))
    want = count + int(zero)
    s = np.flatnonzero(mass)
    condensable = n_mass < n
    if n <= DENSE_LIMIT:
        lam, vec = _dense(K, M)
    elif condensable and (n_mass <= CONDENSE_LIMIT or want > CONDENSE_SHARE * n_mass):
        lam, vec = _condensed(K, M, s, grid, want)
    else:
        try:
            lam, vec = _lanczos(K, M, want, n_mass, -1.0 if sigma is None else sigma, grid)
        except (
            LanczosFailure,
            spla.ArpackError,
            spla.ArpackNoConvergence,
            np.linalg.LinAlgError,
        ) as exc:
            if condensable:
                lam, vec = _condensed(K, M, s, grid, want)
            elif n <= DENSE_FALLBACK:
                lam, vec = _dense(K, M)
            else:
                raise SloshRunError(
                    f"the eigen-solver failed on {n} DOFs ({exc}); try a coarser mesh.size or "
                    "fewer modes"
                ) from exc
    order = np.argsort(lam)
    lam, vec = lam[order], vec[:, order]
    if zero:  # the constant-pressure mode is the smallest eigenvalue (0)
        lam, vec = lam[1:], vec[:, 1:]
    lam, vec = lam[:count], vec[:, :count]
    return np.sqrt(np.maximum(lam, 0.0)), vec


def _dense(K: sp.csr_matrix, M: sp.csr_matrix, sigma: float = -1.0):
    """All finite eigenpairs by ``eigh(M, K − σM)`` (μ = 1/(λ − σ); μ = 0 is an infinite λ)."""
    mu, vec = sla.eigh(M.toarray(), (K - sigma * M).toarray())
    ok = mu > 1e-12 * mu.max()
    lam = sigma + 1.0 / mu[ok]
    vec = vec[:, ok]
    vec = vec / np.sqrt(np.einsum("ij,ij->j", vec, M @ vec))
    return lam, vec


def _condensed(K: sp.csr_matrix, M: sp.csr_matrix, s: np.ndarray, grid, want: int):
    """The lowest ``want`` eigenpairs of the pencil condensed exactly onto the mass DOFs ``s``
    (massless interior): K̃ φ = λ M_ss φ by dense ``eigh``, interior p_i = −K_ii⁻¹ K_is φ."""
    n = K.shape[0]
    i = np.setdiff1d(np.arange(n), s)
    M_ss = M[s][:, s]
    sigma = SIGMA_REL * float(np.mean(K.diagonal()[s])) / float(np.mean(M_ss.diagonal()))
    A = (K + sigma * M).tocsr()
    K_ii = K[i][:, i]
    if grid is not None and len(grid) == n:
        inner = nested_dissection(np.asarray(grid)[i])
    else:
        inner = np.asarray(reverse_cuthill_mckee(sp.csr_matrix(K_ii), symmetric_mode=True))
    perm = np.concatenate([i[inner], s])
    lu = spla.splu(
        sp.csc_matrix(A[perm][:, perm]),
        permc_spec="NATURAL",
        diag_pivot_thresh=0.0,
        options={"SymmetricMode": True},
    )
    ident = np.arange(n)
    if not (np.array_equal(lu.perm_r, ident) and np.array_equal(lu.perm_c, ident)):
        raise np.linalg.LinAlgError("pivoting in the trailing-block factor")
    ni, ns = len(i), len(s)
    S = trailing_block(lu.L, ni, ns) @ trailing_block(lu.U, ni, ns)  # K̃ + σ M_ss
    S = 0.5 * (S + S.T)
    lam, phi = sla.eigh(
        S - sigma * M_ss.toarray(),
        M_ss.toarray(),
        driver="gvd",
        check_finite=False,
    )
    lam, phi = lam[:want], phi[:, :want]
    # A [p_i; φ] = [0; S φ] (A_ii = K_ii, A_is = K_is: no interior mass) gives p_i = −K_ii⁻¹K_is φ
    rhs = np.zeros((n, phi.shape[1]))
    rhs[ni:] = S @ phi
    vec = np.empty((n, phi.shape[1]))
    vec[perm] = lu.solve(rhs)
    vec[s] = phi
    return lam, vec


def _lanczos(K: sp.csr_matrix, M: sp.csr_matrix, k: int, n_mass: int, sigma: float, grid):
    """``k`` eigenpairs nearest σ by ARPACK shift-invert, the Krylov basis kept inside the range
    of (K − σM)⁻¹M (ncv < n_mass, module docstring); raises :class:`LanczosFailure` on an
    inaccurate pair or a basis that cannot fit."""
    n = K.shape[0]
    ncv = min(max(2 * k + 1, 20), n_mass - 1, n - 1)
    if k >= ncv:
        raise LanczosFailure(f"{k} modes need a Krylov basis of more than {ncv} vectors")
    factor = Factor(K - sigma * M, grid)
    # a fixed start vector (ARPACK's default is random): the same tank gives the same modes to
    # the last bit in every run; a generic vector, not orthogonal to any symmetry class
    v0 = np.random.default_rng(0).standard_normal(K.shape[0])
    lam, vec = spla.eigsh(K, k=k, M=M, sigma=sigma, which="LM", OPinv=factor.operator(), ncv=ncv,
                          v0=v0)  # fmt: skip
    # purification: with a singular M the Ritz vectors carry spurious components in the massless
    # directions (Ericsson & Ruhe 1980, Math. Comp. 35:1251; Nour-Omid et al. 1987); one more
    # application of OP = (K − σM)⁻¹M removes them, v ← (λ − σ) OP v.
    vec = factor.solve(M @ vec) * (lam - sigma)
    Kv, Mv = K @ vec, M @ vec
    res = np.linalg.norm(Kv - Mv * lam, axis=0)
    scale = np.linalg.norm(Kv, axis=0) + np.abs(lam) * np.linalg.norm(Mv, axis=0)
    live = lam > 1e-8 * np.abs(lam).max()  # the zero mode's residual is round-off over round-off
    if np.any(res[live] > RESIDUAL_TOL * scale[live]):
        raise LanczosFailure("inaccurate eigenpairs")
    return lam, vec
