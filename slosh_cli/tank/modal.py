"""Exact condensed modal model of an incompressible tank with a free surface (pure; docs/design.md
§4).

Derivation
----------
For an incompressible liquid (c = ∞) the FE mass matrix lives on the free-surface DOFs s only,
M = (1/g) ∫_fs N_i N_j dΓ; the interior DOFs i are massless. Partition ``M p̈ + K p = B q``:

    M_ss p̈_s + K_ss p_s + K_si p_i = B_s q,        K_is p_s + K_ii p_i = B_i q.

The interior rows have no inertia, so every solution — and every Newmark step, which enforces the
equation of motion at t_{n+1} — satisfies them exactly: p_i = K_ii⁻¹ (B_i q − K_is p_s) (static
condensation, Guyan 1965, AIAA J. 3(2) 380; Irons 1965, AIAA J. 3(5) 961; here it is exact, not
an approximation, because the condensed DOFs carry no mass). Eliminating p_i,

    M_ss p̈_s + K̃ p_s = B̃ q,   K̃ = K_ss − K_si K_ii⁻¹ K_is,   B̃ = B_s − K_si K_ii⁻¹ B_i,

a dense n_s × n_s symmetric positive semi-definite system (the Schur complement of K_ii).
Newmark (β, γ) on the full system is Newmark on this system, with the same p_s history: the
Newmark predictor and corrector are linear in (p, ṗ, p̈) and the massless rows are solved exactly.

Diagonalise: K̃ Φ = M_ss Φ Λ with Φᵀ M_ss Φ = I (all n_s modes, dense ``eigh``; of a
mirror-symmetric mesh one ``eigh`` per symmetry class, :mod:`slosh_cli.fem.symmetry`). With
p_s = Φ η, η̈_k + λ_k η_k = f_k, f = Γ q, Γ = Φᵀ B̃ (n_s × 6). Because p_s ↦ η is a fixed linear
change of variables and Newmark is linear, Newmark applied mode by mode gives exactly Φ⁻¹ of
Newmark on the condensed system (Bathe 1996, *Finite Element Procedures*, §9.2.4 Newmark, §9.3
mode superposition): keeping ALL modes reproduces the direct sparse solver to round-off.

Zero mode. For a 3D model or the harmonic m = 0, K 1 = 0, hence K̃ 1_s = 0: one mode is the
constant, λ = 0. Rigid forcing does not excite it: 1_sᵀ B̃ q = 1ᵀ B q = ΣF = 0 (∮ a_eff·n dΓ = 0).
It is kept (an initial surface with a net volume keeps it constant), its eigenvalue is set to 0
exactly and its forcing to 0 after a check that ΣF vanishes. Its amplitude is
η₀ ∝ 1ᵀ M_ss p_s = (1/g) ∫_fs p dΓ, so η₀ = 0 is the volume condition of the static solver.

Outputs. Every derived quantity is C p for a sparse or dense C (n_out × n). With
p_i = K_ii⁻¹ B_i q − K_ii⁻¹ K_is Φ η,

    C p = C_η η + C_q q,   C_η = (C_s − C_i K_ii⁻¹ K_is) Φ,   C_q = C_i K_ii⁻¹ B_i,

precomputed once (:class:`Projection`), so an output row costs O(n_out · n_modes), no sparse
solve per step.

Computing the Schur complement
------------------------------
``method="trailing"`` (default): factor A_σ = K + σ M (regular for σ > 0) by LU with the interior
DOFs first (nested dissection of the structured grid) and the free-surface DOFs last, without
pivoting. Then A_σ = L U with L_ss U_ss = A_σ,ss − A_si A_ii⁻¹ A_is = K̃ + σ M_ss: the trailing
diagonal block of the factor IS the Schur complement, for the price of one sparse factorization
(the dense trailing block is eliminated by the supernodal kernels). With Z = A_σ⁻¹ [0; C_iᵀ]
(n_out solves): C_i K_ii⁻¹ K_is = −Z_sᵀ S_σ and C_i K_ii⁻¹ B_i = Z_iᵀ B_i + Z_sᵀ (B_s − B̃), where
S_σ = L_ss U_ss; and B̃ = S_σ W_s with A_σ W = B. ``method="blocks"``: K_ii⁻¹ K_is column block
by column block with a factor of K_ii (n_s solves; slower, kept as the reference).

Units: p [Pa], K [m], M [s² m], B [Pa m per m/s²] (FEModel); Φ [s⁻¹ m^-½] (Φᵀ M_ss Φ = I), so
η [Pa s m^½] and η̈ [Pa m^½ s⁻¹]; λ = ω² [rad²/s²]; Γ [Pa s m^-½] (f = Γ q with q in m/s²,
rad/s²; the rotational columns per rad/s² carry one more m).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Hashable, Mapping
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import reverse_cuthill_mckee

from slosh_cli.fem.fe_model import FEModel
from slosh_cli.fem.linalg import Factor, nested_dissection, trailing_block
from slosh_cli.fem.symmetry import (
    MirrorFold,
    basis_matrix,
    grid_reflections,
    mirror_fold,
    sparse_commutes,
    symmetric_eigh,
    symmetry_basis,
)

#: σ = SIGMA_REL · mean(diag K_ss) / mean(diag M_ss): the shift of the trailing-block factor.
SIGMA_REL = 1e-2
#: A mode with λ < ZERO_TOL · max λ is the constant mode (round-off of 0).
ZERO_TOL = 1e-10
#: A mode whose largest modal force is below PRUNE_TOL times the largest of all is unforced
#: (round-off of a zero set by symmetry: :func:`excited_modes`).
PRUNE_TOL = 1e-10
#: Eigenvalues within DEGENERATE_TOL · λ of each other form one cluster (:func:`concentrate`).
DEGENERATE_TOL = 1e-12
#: Columns per block of the reference (``blocks``) Schur complement.
BLOCK = 64


@dataclass(frozen=True)
class Projection:
    """An output operator C in modal form: C p = ``eta`` @ η + ``q`` @ q (rows: outputs).

    ``eta`` (n_out × n_modes), ``q`` (n_out × 6) or None when C has no interior part. ``fold``:
    the same ``eta`` product by the mirror symmetry of its rows and modes
    (:class:`slosh_cli.fem.symmetry.MirrorFold`, :meth:`folded`), or None."""

    eta: np.ndarray
    q: np.ndarray | None
    fold: MirrorFold | None = None

    def folded(self, xy: np.ndarray) -> Projection:
        """This projection with its ``eta`` product folded by the mirror symmetry of its rows,
        the points ``xy`` (n_out × 2) [m, tank axes] (:func:`slosh_cli.fem.symmetry.mirror_fold`:
        the free-surface field of a box or a prismatic tank, 1 785 points and 473 modes on the
        paper's, in 0.4 of the time of the whole product); itself when they have none."""
        fold = mirror_fold(self.eta, xy)
        return self if fold is None else dataclasses.replace(self, fold=fold)

    def apply(self, eta: np.ndarray, q: np.ndarray | None = None) -> np.ndarray:
        """Outputs of modal amplitudes ``eta`` (n_modes,) or time-major (N × n_modes), with the
        rigid accelerations ``q`` (6,) or (N × 6); returns (n_out,) or (N × n_out)."""
        out = eta @ self.eta.T if self.fold is None else self.fold.apply(eta)
        if self.q is not None and q is not None:
            out = out + q @ self.q.T
        return out


@dataclass(frozen=True)
class ModalModel:
    """The condensed modal model of one FE model (all n_s modes, or the modes a reduced model
    keeps with the static residual of the others in the projections' q part: :func:`truncate`).

    - ``fs``: the free-surface DOFs (``fe.fs``, the order of the rows of ``phi``);
    - ``omega2`` (n_m,) [rad²/s²] ascending, the zero mode exactly 0; ``zero``: its mask;
    - ``phi`` (n_s × n_m): free-surface pressure shapes, Φᵀ M_ss Φ = I;
    - ``gamma`` (n_m × 6): modal forces per rigid acceleration, f = Γ q;
    - ``m_ss`` (n_s × n_s) sparse free-surface mass [s² m] (initial conditions η₀ = Φᵀ M_ss p_s);
    - ``ops``: the :class:`Projection` of every output operator given to :func:`build_modal`;
    - ``timings``: set-up times [s] by stage;
    - ``unforced``: the number of unforced modes left out (:func:`prune`).
    """

    n: int
    fs: np.ndarray
    omega2: np.ndarray
    phi: np.ndarray
    gamma: np.ndarray
    m_ss: sp.csr_matrix
    zero: np.ndarray
    rho: float
    g: float
    harmonic: int | None
    ops: dict = field(default_factory=dict)
    timings: dict = field(default_factory=dict)
    unforced: int = 0

    @property
    def n_modes(self) -> int:
        return len(self.omega2)

    def amplitudes(self, p_fs: np.ndarray) -> np.ndarray:
        """Modal amplitudes η = Φᵀ M_ss p_s of free-surface pressures ``p_fs`` [Pa] (``fs``
        order)."""
        return self.phi.T @ (self.m_ss @ np.asarray(p_fs, dtype=float))

    def static_amplitudes(self, q: np.ndarray) -> np.ndarray:
        """Amplitudes of the held (static) response to constant rigid accelerations q (6,):
        η = Γ q / λ, and η = 0 for the zero mode (the mean free surface unchanged)."""
        f = self.gamma @ np.asarray(q, dtype=float)
        lam = np.where(self.zero, 1.0, self.omega2)
        return np.where(self.zero, 0.0, f / lam)

    def energy(self, eta: np.ndarray, eta_dot: np.ndarray) -> float:
        """E = (ṗᵀ M ṗ + pᵀ K p)/(2ρ) = (|η̇|² + Σ λ η²)/(2ρ) [J s⁻²] of the free sloshing
        (:func:`slosh_cli.tank.response.sloshing_energy` in modal coordinates, q = 0)."""
        return float(eta_dot @ eta_dot + self.omega2 @ (eta * eta)) / (2 * self.rho)


def applicable(fe: FEModel) -> bool:
    """True when the modal solver applies: incompressible liquid (c = ∞) with a free surface."""
    return bool(np.isinf(fe.sound_speed) and len(fe.fs) > 0)


def _split(fe: FEModel) -> tuple[np.ndarray, np.ndarray]:
    """(s, i): the free-surface DOFs (``fe.fs`` order) and the massless interior DOFs. Checks that
    the mass lives on the free surface only."""
    M = sp.csr_matrix(fe.M)
    d = np.abs(M.diagonal())
    mass = d > 1e-10 * d.max() if len(d) and d.max() > 0 else np.zeros(fe.n, bool)
    s = np.asarray(fe.fs)
    if not np.array_equal(np.sort(s), np.nonzero(mass)[0]):
        raise ValueError(
            "the modal solver needs an incompressible liquid with a free surface: the mass "
            "matrix must live on the free-surface DOFs only"
        )
    i = np.setdiff1d(np.arange(fe.n), s)
    return s, i


def _interior_order(K_ii: sp.csr_matrix, grid: np.ndarray | None) -> np.ndarray:
    if grid is not None and len(grid) == K_ii.shape[0]:
        return nested_dissection(grid)
    return np.asarray(reverse_cuthill_mckee(sp.csr_matrix(K_ii), symmetric_mode=True))


def _as_csr(C, n: int) -> sp.csr_matrix:
    C = sp.csr_matrix(C) if not sp.issparse(C) else C.tocsr()
    if C.shape[1] != n:
        raise ValueError(f"output operator has {C.shape[1]} columns, the model {n} DOFs")
    return C


class _Trailing:
    """Schur complement from the trailing block of an LU of K + σM (free surface last)."""

    def __init__(self, fe: FEModel, s, i, grid):
        K = sp.csr_matrix(fe.K)
        M = sp.csr_matrix(fe.M)
        self.ns, self.ni = len(s), len(i)
        self.s, self.i = s, i
        Kss_d = K[s][:, s].diagonal()
        Mss = M[s][:, s]
        self.sigma = SIGMA_REL * float(np.mean(Kss_d)) / float(np.mean(Mss.diagonal()))
        A = (K + self.sigma * M).tocsr()
        A.eliminate_zeros()
        gi = None if grid is None else np.asarray(grid)[i]
        self.perm = np.concatenate([i[_interior_order(K[i][:, i], gi)], s])
        Ap = sp.csc_matrix(A[self.perm][:, self.perm])
        lu = spla.splu(
            Ap, permc_spec="NATURAL", diag_pivot_thresh=0.0, options={"SymmetricMode": True}
        )
        ident = np.arange(fe.n)
        if not (np.array_equal(lu.perm_r, ident) and np.array_equal(lu.perm_c, ident)):
            raise np.linalg.LinAlgError("pivoting in the trailing-block factor")
        self.lu = lu
        ni, ns = self.ni, self.ns
        L = lu.L  # CSC, unit lower: columns >= ni only have rows >= ni
        Lss = trailing_block(L, ni, ns)
        del L
        U = lu.U
        Uss = trailing_block(U, ni, ns)
        del U
        S = Lss @ Uss  # K̃ + σ M_ss (symmetric up to round-off)
        del Lss, Uss
        self.S = 0.5 * (S + S.T)
        del S
        self.Kt = self.S - self.sigma * Mss.toarray()
        self.B_s = fe.B[s]
        self.B_i = fe.B[i]
        W = self._solve(fe.B)  # A_σ W = B
        self.Bt = self.S @ W[ni:]

    def _solve(self, b: np.ndarray) -> np.ndarray:
        """A_σ⁻¹ b, rows of ``b`` and of the result in the permuted order [interior; surface]."""
        return self.lu.solve(np.asarray(b, dtype=float)[self.perm])

    def interior(self, C_i: sp.csr_matrix) -> tuple[np.ndarray, np.ndarray]:
        """(C_i K_ii⁻¹ K_is, C_i K_ii⁻¹ B_i) for an operator C_i on the interior DOFs (``i``
        order): with Z = A_σ⁻¹ [0; C_iᵀ], C_i K_ii⁻¹ K_is = −Z_sᵀ S_σ and
        C_i K_ii⁻¹ B_i = Z_iᵀ B_i + Z_sᵀ (B_s − B̃)."""
        rhs = np.zeros((self.ni + self.ns, C_i.shape[0]))
        rhs[self.i] = C_i.T.toarray()
        Zp = self._solve(rhs)
        Z = np.empty_like(Zp)
        Z[self.perm] = Zp
        Zi, Zs = Z[self.i], Z[self.s]
        return -(Zs.T @ self.S), Zi.T @ self.B_i + Zs.T @ (self.B_s - self.Bt)


def _mirror_permutations(fe: FEModel, s: np.ndarray, grid) -> list[np.ndarray]:
    """The mirror permutations of the DOFs along the structured grid's first two axes
    (:func:`slosh_cli.fem.symmetry.grid_reflections`) that map the free surface onto itself and
    leave K and M unchanged (to round-off): the reflections x → −x, y → −y of a box or prismatic
    mesh. Empty without a grid or for a mesh that is not symmetric."""
    if grid is None or len(grid) != fe.n:
        return []
    on_surface = np.zeros(fe.n, dtype=bool)
    on_surface[s] = True
    return [
        p
        for p in grid_reflections(np.asarray(grid))
        if np.array_equal(on_surface[p], on_surface)
        and sparse_commutes(fe.K, p)
        and sparse_commutes(fe.M, p)
    ]


def _trailing(fe: FEModel, s, i, grid):
    """The trailing-block condensation: by symmetry classes when the mesh has mirrors
    (:func:`_mirror_permutations`), else of the whole."""
    perms = _mirror_permutations(fe, s, grid)
    return _Symmetric(fe, s, i, grid, perms) if perms else _Trailing(fe, s, i, grid)


class _Symmetric:
    """The Schur complement of a mirror-symmetric FE model one symmetry class at a time.

    In the orthonormal basis Q = [Q_χ] of the characters of the group of the mirror permutations
    (:func:`slosh_cli.fem.symmetry.symmetry_basis`; interior orbits to interior DOFs, surface
    orbits to surface DOFs), K, M are block diagonal: K̃ = Σ_χ Q_χ,s K̃_χ Q_χ,sᵀ with K̃_χ the
    Schur complement of Q_χᵀ K Q_χ, and K_ii⁻¹ = Σ_χ Q_χ,i K_χ,ii⁻¹ Q_χ,iᵀ. Each class is
    condensed by :class:`_Trailing` (its grid: the orbits' smallest indices, a quarter of the
    mesh for two mirrors); the same :attr:`Kt`, :attr:`Bt` and :meth:`interior` to round-off, for
    a factor of each quarter instead of one of the whole (tests/tank/test_modal.py)."""

    def __init__(self, fe: FEModel, s, i, grid, perms):
        n, ns = fe.n, len(s)
        K, M, B = sp.csr_matrix(fe.K), sp.csr_matrix(fe.M), np.asarray(fe.B, dtype=float)
        on_surface = np.zeros(n, dtype=bool)
        on_surface[s] = True
        grid = np.asarray(grid)
        self.s = s
        self.Kt = np.zeros((ns, ns))
        self.Bt = np.zeros((ns, B.shape[1]))
        self.parts = []
        for idx, coef in symmetry_basis(perms):
            Q = basis_matrix(idx, coef, n)
            surf = on_surface[idx[:, 0]]
            sc, ic = np.nonzero(surf)[0], np.nonzero(~surf)[0]
            part = _Trailing(
                _Pencil(K=(Q.T @ K @ Q).tocsr(), M=(Q.T @ M @ Q).tocsr(), B=Q.T @ B, n=len(idx)),
                sc, ic, grid[idx].min(axis=1),
            )  # fmt: skip
            Qs = Q[s][:, sc].tocsr()  # the class's surface columns, rows in ``s`` order
            self.Kt += Qs @ (Qs @ part.Kt).T
            self.Bt += Qs @ part.Bt
            self.parts.append((Q[i].tocsc(), Qs, part))
        self.Kt = 0.5 * (self.Kt + self.Kt.T)
        # the mirrors on the free surface (positions in ``s``; each maps the surface onto
        # itself): K̃ is assembled from its classes and M was checked whole, so the eigensolve
        # splits by them without a check of its own
        position = np.full(n, -1)
        position[s] = np.arange(ns)
        self.surface_perms = [position[p[s]] for p in perms]

    def interior(self, C_i: sp.csr_matrix) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`_Trailing.interior` summed over the classes: C_i Q_χ,i is the class's operator
        on its interior DOFs."""
        CY = np.zeros((C_i.shape[0], len(self.s)))
        CX = np.zeros((C_i.shape[0], self.Bt.shape[1]))
        for Qi, Qs, part in self.parts:
            Cc = sp.csr_matrix(C_i @ Qi)[:, part.i]
            if Cc.nnz == 0:
                continue
            cy, cx = part.interior(Cc)
            CY += (Qs @ cy.T).T
            CX += cx
        return CY, CX


@dataclass(frozen=True)
class _Pencil:
    """The matrices of one symmetry class (the fields of :class:`FEModel` that
    :class:`_Trailing` reads)."""

    K: sp.csr_matrix
    M: sp.csr_matrix
    B: np.ndarray
    n: int


class _Blocks:
    """Reference Schur complement: K_ii⁻¹ K_is by blocks of columns with a factor of K_ii."""

    def __init__(self, fe: FEModel, s, i, grid):
        K = sp.csr_matrix(fe.K)
        K_ii = K[i][:, i]
        self.K_is = K[i][:, s].tocsc()
        gi = None if grid is None else np.asarray(grid)[i]
        self.factor = Factor(K_ii, gi)
        ns = len(s)
        Kt = K[s][:, s].toarray()
        for j0 in range(0, ns, BLOCK):
            j1 = min(j0 + BLOCK, ns)
            Y = self.factor.solve(self.K_is[:, j0:j1].toarray())
            Kt[:, j0:j1] -= self.K_is.T @ Y
        self.Kt = 0.5 * (Kt + Kt.T)
        self.B_i = fe.B[i]
        self.Bt = fe.B[s] - self.K_is.T @ self.factor.solve(self.B_i)

    def interior(self, C_i: sp.csr_matrix) -> tuple[np.ndarray, np.ndarray]:
        Z = self.factor.solve(C_i.T.toarray())
        return (self.K_is.T @ Z).T, Z.T @ self.B_i


def build_modal(
    fe: FEModel,
    grid: np.ndarray | None = None,
    ops: Mapping[Hashable, object] | None = None,
    method: str = "trailing",
) -> ModalModel:
    """Condense ``fe`` onto its free surface, diagonalise, and project the output operators.

    ``grid``: structured-grid indices of ``fe.dofs`` (nested-dissection ordering of the interior);
    ``ops``: named output operators C (sparse or dense, n_out × fe.n) → ``model.ops[name]``;
    ``method``: "trailing" (one factorization, default) or "blocks" (reference).
    Raises ValueError for a compressible liquid or a tank without free surface.
    """
    if not applicable(fe):
        raise ValueError(
            "the modal solver needs an incompressible liquid (sound_speed: .inf) with a free "
            "surface; use the direct solver"
        )
    timings = {}
    t0 = time.perf_counter()
    s, i = _split(fe)
    if method == "trailing":
        try:
            cond = _trailing(fe, s, i, grid)
        except np.linalg.LinAlgError:  # pragma: no cover - SPD matrices do not pivot
            cond = _Blocks(fe, s, i, grid)
    elif method == "blocks":
        cond = _Blocks(fe, s, i, grid)
    else:
        raise ValueError(f"unknown condensation method {method!r}")
    surface_perms = getattr(cond, "surface_perms", None)
    # the interior parts of the outputs need the factor: C_s − C_i K_ii⁻¹ K_is, C_i K_ii⁻¹ B_i
    reduced = {}
    for key, C in (ops or {}).items():
        C = _as_csr(C, fe.n)
        C_s, C_i = C[:, s], C[:, i]
        C_i.eliminate_zeros()
        if C_i.nnz == 0:
            reduced[key] = (C_s, None)
        else:
            CY, CX = cond.interior(C_i)
            reduced[key] = (C_s.toarray() - CY, np.asarray(CX))
    Kt, Bt = cond.Kt, cond.Bt
    del cond  # the sparse factor is no longer needed
    t1 = time.perf_counter()
    timings["condensation_s"] = t1 - t0
    M = sp.csr_matrix(fe.M)
    m_ss = M[s][:, s].tocsr()
    lam, phi, _ = symmetric_eigh(Kt, m_ss.toarray(), fe.fs_xy, surface_perms)
    del Kt
    t2 = time.perf_counter()
    timings["eigen_s"] = t2 - t1
    zero = lam < ZERO_TOL * max(float(lam.max()), 0.0)
    lam = np.where(zero, 0.0, lam)
    gamma = phi.T @ Bt
    if zero.any():
        # the constant mode is not excited by a rigid motion: Σ F = 0 (to round-off of Σ|F|)
        scale = np.abs(phi[:, zero]).max() * np.abs(fe.B).sum(axis=0)
        if np.any(np.abs(gamma[zero]) > 1e-8 * scale + 1e-300):
            raise ValueError("the load vector excites the constant-pressure mode (Σ B q ≠ 0)")
        gamma[zero] = 0.0
    projected = {key: Projection(np.asarray(D @ phi), CX) for key, (D, CX) in reduced.items()}
    timings["projection_s"] = time.perf_counter() - t2
    return ModalModel(
        n=fe.n,
        fs=s,
        omega2=lam,
        phi=phi,
        gamma=gamma,
        m_ss=m_ss,
        zero=zero,
        rho=fe.rho,
        g=fe.g,
        harmonic=fe.harmonic,
        ops=projected,
        timings=timings,
    )


def select_modes(mm: ModalModel, count: int | None = None, omega_max: float | None = None):
    """Indices of the modes a reduced model keeps: the zero (constant) mode, if any, and the
    ``count`` lowest sloshing modes, or those with ω = √λ ≤ ``omega_max`` [rad/s] (both given:
    both conditions). None and None: every mode."""
    idx = np.arange(mm.n_modes)
    keep = np.ones(mm.n_modes, dtype=bool)
    if omega_max is not None:
        keep &= np.sqrt(np.maximum(mm.omega2, 0.0)) <= float(omega_max)
    if count is not None:
        if int(count) < 1:
            raise ValueError(f"a reduced model keeps at least one sloshing mode, not {count}")
        rank = np.cumsum(~mm.zero) - 1  # position among the sloshing modes (ascending λ)
        keep &= mm.zero | (rank < int(count))
    keep |= mm.zero
    return idx[keep]


def _scale(length: float) -> np.ndarray:
    """L_j: 1 for the translational columns of Γ, the tank's size [m] for the rotational ones
    (their Γ carries one more m), so that the six columns compare."""
    return np.array([1.0, 1.0, 1.0, length, length, length])


def concentrate(mm: ModalModel, length: float, rtol: float = DEGENERATE_TOL) -> ModalModel:
    """The same model with each cluster of equal eigenvalues (|Δλ| ≤ ``rtol`` λ: the double modes
    of a square tank, or of a rectangle whose sides are commensurate) rotated so that its modal
    forces lie on as few modes as possible: with Γ_c = U S Vᵀ (SVD of the cluster's rows of Γ,
    columns scaled by :func:`_scale`), Φ_c → Φ_c U, Γ_c → Uᵀ Γ_c and every projection C_η,c →
    C_η,c U. Within a cluster every combination is a mode (to ``rtol`` of λ, the spread the
    eigensolver left), so the model is the same; the rows past the rank of Γ_c are unforced."""
    lam = mm.omega2
    big = max(float(np.abs(lam).max(initial=0.0)), 1e-300)
    split = np.nonzero(np.diff(lam) > rtol * np.maximum(np.abs(lam[1:]), 1e-12 * big))[0] + 1
    groups = [
        g for g in np.split(np.arange(mm.n_modes), split) if g.size > 1 and not mm.zero[g].any()
    ]
    if not groups:
        return mm
    scale = _scale(length)
    phi, gamma, omega2 = mm.phi.copy(), mm.gamma.copy(), lam.copy()
    etas = {k: P.eta.copy() for k, P in mm.ops.items()}
    for g in groups:
        U = np.linalg.svd(gamma[g] * scale[None, :], full_matrices=True)[0]
        phi[:, g] = phi[:, g] @ U
        gamma[g] = U.T @ gamma[g]
        omega2[g] = (U * U).T @ lam[g]  # the Rayleigh quotients (λ to rtol)
        for e in etas.values():
            e[:, g] = e[:, g] @ U
    ops = {k: Projection(etas[k], P.q) for k, P in mm.ops.items()}
    return dataclasses.replace(mm, omega2=omega2, phi=phi, gamma=gamma, ops=ops)


def excited_modes(mm: ModalModel, length: float, eta0=(), tol: float = PRUNE_TOL) -> np.ndarray:
    """Indices of the modes that the tank's motion can set moving: the zero (constant) mode, every
    mode a rigid acceleration forces and every mode with a nonzero initial amplitude.

    The others are the modes that the symmetry of the tank (and of its mesh) leaves unforced. A
    rigid acceleration forces the free surface with a field linear in x, y (and uniform in the
    direction of a translation): heave forces no sloshing, surge and pitch only the modes odd in
    x and uniform in y, sway and roll those odd in y and uniform in x, yaw those odd in both
    (Faltinsen & Timokha 2009, *Sloshing*, §5.4); of a tank of revolution, the harmonic m = 1
    only. The other modes' forces Γ_k q are round-off, so such a mode that starts at rest stays at
    rest, contributes nothing to any output and takes nothing from the ship: leaving them out
    (:func:`drop_unforced`) changes no result beyond round-off — it is not an approximation.

    Mode k is unforced when max_j |Γ_kj| L_j ≤ ``tol`` · max_{k,j} |Γ_kj| L_j (L_j:
    :func:`_scale` with the tank's size ``length`` [m]) and its column of every wall-load
    projection ("load") is as small; ``eta0``: the initial amplitudes (n_modes,) of each
    component that shares the model."""
    scale = _scale(length)
    keep = mm.zero | _beyond(np.abs(mm.gamma * scale[None, :]).max(axis=1), tol)
    for key, P in mm.ops.items():
        if _is_load(key):
            keep |= _beyond(np.abs(P.eta / scale[:, None]).max(axis=0), tol)
    for e in eta0:
        keep |= _beyond(e, tol)
    return np.nonzero(keep)[0]


def _beyond(x, tol: float) -> np.ndarray:
    """Where |x| is beyond ``tol`` of its largest entry (:func:`excited_modes`,
    :func:`sparsify`)."""
    x = np.abs(np.asarray(x, dtype=float))
    return x > tol * max(float(x.max(initial=0.0)), 1e-300)


def _is_load(key) -> bool:
    """A wall-load projection: ``"load"`` or ``("load", …)``."""
    return key == "load" or (isinstance(key, tuple) and key[0] == "load")


def prune(mm: ModalModel, keep) -> ModalModel:
    """The model on the modes ``keep`` (:func:`excited_modes`) with NO residual: the modes left out
    are at rest for ever (their force is zero), so their share of every output is zero."""
    keep = np.unique(np.asarray(keep, dtype=np.int64))
    if keep.size == mm.n_modes:
        return mm
    ops = {k: Projection(np.ascontiguousarray(P.eta[:, keep]), P.q) for k, P in mm.ops.items()}
    return _on_modes(mm, keep, ops, unforced=mm.unforced + mm.n_modes - keep.size)


def _on_modes(mm: ModalModel, keep: np.ndarray, ops: dict, **changes) -> ModalModel:
    """``mm`` restricted to the modes ``keep`` with the projections ``ops`` (of :func:`prune` and
    :func:`truncate`, which differ in them)."""
    return dataclasses.replace(
        mm,
        omega2=mm.omega2[keep],
        phi=np.ascontiguousarray(mm.phi[:, keep]),
        gamma=mm.gamma[keep],
        zero=mm.zero[keep],
        ops=ops,
        **changes,
    )


def sparsify(mm: ModalModel, length: float, tol: float = PRUNE_TOL) -> ModalModel:
    """The model with the round-off entries of Γ and of the wall-load projections set to exact
    zeros: the entry-by-entry form of :func:`excited_modes`. The symmetry that leaves a mode
    unforced by some rigid accelerations also zeroes its modal force from them: a mode odd in both
    x and y is forced by yaw alone, one odd in x and uniform in y by surge and pitch alone
    (Faltinsen & Timokha 2009, §5.4), and heave forces none; the same holds for the load the
    mode puts on the walls (its C_η is ∝ Γᵀ). These entries come out of the eigensolver as
    round-off (< 1e-12 of the largest); Γ_kj with |Γ_kj| L_j ≤ ``tol`` · max |Γ L| (L_j:
    :func:`_scale`) and C_η,ik with |C_η,ik| / L_i ≤ ``tol`` · max |C_η / L| become 0, which
    changes no result beyond round-off and lets the compiled step skip them
    (:mod:`slosh_cli.kernels.compiled`)."""
    scale = _scale(length)

    def cut(x, w):  # x with the entries of |x · w| beyond tol of the largest kept
        return np.where(_beyond(x * w, tol), x, 0.0)

    ops = {key: Projection(cut(P.eta, 1.0 / scale[:, None]), P.q) if _is_load(key) else P
           for key, P in mm.ops.items()}  # fmt: skip
    return dataclasses.replace(mm, gamma=cut(mm.gamma, scale[None, :]), ops=ops)


def drop_unforced(mm: ModalModel, length: float, p_fs0s=()) -> ModalModel:
    """The model without the modes no rigid motion forces and no initial free surface ``p_fs0s``
    (free-surface pressures [Pa], ``fs`` order, of the components sharing the model) sets
    moving, and without the round-off of the others' forces: :func:`concentrate`,
    :func:`excited_modes`, :func:`prune`, :func:`sparsify`. ``length`` [m]: the tank's size."""
    mm = concentrate(mm, length)
    eta0 = [mm.amplitudes(p) for p in p_fs0s if p is not None]
    return sparsify(prune(mm, excited_modes(mm, length, eta0)), length)


def truncate(mm: ModalModel, keep) -> ModalModel:
    """The reduced model on the modes ``keep`` (indices, :func:`select_modes`) with the static
    residual correction of the others (the static correction of mode superposition, or
    mode-acceleration method: Hansteen & Bell 1979, Earthquake Eng. Struct. Dyn. 7(5) 405).

    A dropped mode k, far above the frequencies of the forcing, follows it quasi-statically:
    η_k = f_k / λ_k = Γ_k q / λ_k. Its share of an output C p is then C_η,k Γ_k q / λ_k, linear in
    q, and is added to the projection's q part:

        C p ≈ C_η,kept η_kept + (C_q + R_C) q,   R_C = Σ_{k dropped} C_η,k Γ_k / λ_k  (n_out × 6).

    At zero frequency (constant q) the reduced model gives every output exactly, whatever the
    number of modes kept (the static response is Σ_k C_η,k Γ_k q/λ_k + C_q q); with every mode
    kept, R_C = 0 and the model is the full one. The load on the walls keeps the symmetry of the
    full model (its C_η is ∝ Γᵀ: R_load ∝ Γ_dᵀ Λ_d⁻¹ Γ_d), so the coupled system stays
    energy-conserving. The dropped modes' inertia is not lost: the residual is the exact static
    flexibility of the liquid beyond the kept modes."""
    keep = np.unique(np.asarray(keep, dtype=np.int64))
    if keep.size and (keep[0] < 0 or keep[-1] >= mm.n_modes):
        raise IndexError(f"mode indices out of 0 … {mm.n_modes - 1}")
    if keep.size == mm.n_modes:
        return mm
    drop = np.setdiff1d(np.arange(mm.n_modes), keep)
    drop = drop[~mm.zero[drop]]  # the zero mode is never forced (Γ = 0): no residual
    static = mm.gamma[drop] / mm.omega2[drop][:, None]  # (n_dropped × 6): η_k per unit q
    ops = {}
    for key, P in mm.ops.items():
        R = P.eta[:, drop] @ static
        ops[key] = Projection(np.ascontiguousarray(P.eta[:, keep]), R if P.q is None else P.q + R)
    return _on_modes(mm, keep, ops)


def schur_complement(
    fe: FEModel, grid: np.ndarray | None = None, method: str = "trailing", split: bool = True
):
    """(K̃, B̃): the condensed stiffness (n_s × n_s) and load matrix (n_s × 6) on ``fe.fs``
    (checks and the speed comparison of the methods). ``split``: the trailing method one
    symmetry class at a time when the mesh is mirror-symmetric (what :func:`build_modal` does)."""
    s, i = _split(fe)
    if method != "trailing":
        cond = _Blocks(fe, s, i, grid)
    else:
        cond = _trailing(fe, s, i, grid) if split else _Trailing(fe, s, i, grid)
    return cond.Kt, cond.Bt
