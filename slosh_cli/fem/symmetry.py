"""Mirror symmetry of a mesh: its permutations, the basis of its classes, and the dense pencil
split by them (docs/design.md §4, "Symmetry classes").

A tank whose mesh is its own mirror image in the plane x = 0 and/or y = 0 (a box, a prismatic
section, every structured mesh of them) has a condensed stiffness K̃ and free-surface mass M that
commute with each reflection's permutation P of the free-surface nodes: P K̃ Pᵀ = K̃, P M Pᵀ = M.
The reflections generate an abelian group G (of order 2 or 4) whose irreducible representations
are its characters χ (a sign per reflection). The vectors

    v_i^χ = Σ_{g ∈ G} χ(g) e_{g(i)},   i the first node of each orbit of G,

the non-zero ones normalised, are an orthonormal basis Q = [Q_χ] of ℝⁿ (each orbit's span holds
each character at most once), and Qᵀ K̃ Q, Qᵀ M Q are block diagonal, one block per χ (Schur's
lemma; Bossavit 1986, "Symmetry, groups, and boundary value problems", Comput. Methods Appl.
Mech. Eng. 56:167–215). The pencil's eigenpairs are those of the blocks, φ = Q_χ y: the same
eigenvalues, and eigenvectors each even or odd in x and y. With two reflections the dense
eigensolver's work (∝ n³) falls to 4 (n/4)³ = n³/16: on the paper's tank (1 785 free-surface
nodes at 50 % fill) 7.1 s → 0.6 s.

Nothing is assumed: a reflection is used only when it maps the free-surface nodes onto
themselves (their (x, y) to ``REL_TOL`` of the tank's size) and both matrices commute with its
permutation to ``COMMUTE_TOL`` of their largest entry (the round-off of an assembly and of a
factor computed in orderings that are not symmetric); otherwise the whole pencil is solved at once.

The same basis over all the DOFs of the mesh (the mirrors of its structured grid,
:func:`grid_reflections`, checked on the sparse K and M by :func:`sparse_commutes`; the classes'
matrices Q_χᵀ K Q_χ with :func:`basis_matrix`) splits the condensation before it
(:class:`slosh_cli.tank.modal._Symmetric`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sl
import scipy.sparse as sp

#: Two nodes coincide when their coordinates agree to this fraction of the largest |x|, |y|.
REL_TOL = 1e-9
#: A matrix commutes with a permutation when max |P A Pᵀ − A| ≤ COMMUTE_TOL · max |A| (the
#: paper tank's condensed K̃ and M: 3e-15 to 2.4e-14).
COMMUTE_TOL = 1e-10
#: A column of an operator is even (odd) under a reflection when max |C[perm] ∓ C| of the column
#: is at most PARITY_TOL times its largest |entry| (:func:`mirror_fold`; the modes of the blocks
#: of :func:`symmetric_eigh` are even or odd to the last bit)
PARITY_TOL = 1e-12


def reflections(xy: np.ndarray) -> list[np.ndarray]:
    """The permutations (``perm[i]``: the node at the mirror image of node i) of the reflections
    x → −x and y → −y that map the points ``xy`` (n × 2) [m] onto themselves; a reflection that
    fixes every point (all y = 0) is left out, and so is one that maps a point off the set."""
    xy = np.asarray(xy, dtype=float)
    n = len(xy)
    if n == 0 or xy.ndim != 2 or xy.shape[1] != 2:
        return []
    scale = max(float(np.abs(xy).max()), 1e-300)
    key = np.rint(xy / (REL_TOL * scale)).astype(np.int64)
    out = []
    for axis in (0, 1):
        image = key.copy()
        image[:, axis] = -image[:, axis]
        if np.array_equal(image, key):
            continue  # every point on the mirror plane: nothing to split
        perm = _lookup(key, image)  # None: a point off the set, or two points at one place
        if perm is not None:
            out.append(perm)
    return out


def grid_reflections(grid: np.ndarray, axes=(0, 1)) -> list[np.ndarray]:
    """Candidate permutations of the nodes of a structured grid (``grid``: n × d integer indices)
    that mirror it along each of ``axes`` (index k → lo + hi − k): those that map the nodes
    onto themselves. Whether a matrix is symmetric under one is for :func:`sparse_commutes`."""
    grid = np.asarray(grid)
    n = len(grid)
    if n == 0 or grid.ndim != 2:
        return []
    key = grid.astype(np.int64)
    out = []
    for axis in axes:
        if axis >= key.shape[1]:
            continue
        image = key.copy()
        image[:, axis] = key[:, axis].min() + key[:, axis].max() - key[:, axis]
        perm = _lookup(key, image)
        if perm is not None and not np.array_equal(perm, np.arange(n)):
            out.append(perm)
    return out


def _lookup(key: np.ndarray, image: np.ndarray) -> np.ndarray | None:
    """perm with key[perm[i]] = image[i] for every i, or None when an image is not a key (or two
    keys coincide)."""
    n = len(key)
    _, inv = np.unique(np.vstack([key, image]), axis=0, return_inverse=True)
    inv = inv.ravel()
    own, mirrored = inv[:n], inv[n:]
    if np.unique(own).size != n:
        return None
    node = np.full(int(inv.max()) + 1, -1)
    node[own] = np.arange(n)
    perm = node[mirrored]
    return perm if np.all(perm >= 0) else None


def sparse_commutes(A, perm: np.ndarray) -> bool:
    """Whether the sparse ``A`` is unchanged by the permutation ``perm`` of its rows and columns
    (to ``COMMUTE_TOL`` of its largest entry)."""
    A = A.tocsr()
    big = float(abs(A).max()) if A.nnz else 0.0
    D = A[perm][:, perm] - A
    return bool((abs(D).max() if D.nnz else 0.0) <= COMMUTE_TOL * big)


def basis_matrix(idx: np.ndarray, coef: np.ndarray, n: int):
    """Q_χ (n × n_χ, sparse CSC) of one character's (idx, coef) (:func:`symmetry_basis`)."""
    cols = np.repeat(np.arange(len(idx)), idx.shape[1])
    return sp.csc_matrix((coef.ravel(), (idx.ravel(), cols)), shape=(n, len(idx)))


def commutes(A: np.ndarray, perm: np.ndarray) -> bool:
    """Whether the dense symmetric ``A`` is unchanged by the permutation ``perm`` of its rows and
    columns (to ``COMMUTE_TOL`` of its largest entry)."""
    big = float(np.abs(A).max(initial=0.0))
    return bool(np.abs(A[np.ix_(perm, perm)] - A).max(initial=0.0) <= COMMUTE_TOL * big)


def _group(perms: list[np.ndarray]) -> tuple[np.ndarray, list[np.ndarray]]:
    """The group of the commuting involutions ``perms``, element by element: ``images`` (n × |G|,
    column g the permutation g(i), the identity first) and, per element, which reflections it is
    the product of (bool per reflection)."""
    elements = [np.arange(len(perms[0]))]
    gens = [np.zeros(len(perms), dtype=bool)]
    for k, p in enumerate(perms):
        elements += [p[e] for e in elements]
        gens += [s | (np.arange(len(perms)) == k) for s in gens]
    return np.stack(elements, axis=1), gens


def symmetry_basis(perms: list[np.ndarray]) -> list[tuple[np.ndarray, np.ndarray]]:
    """The basis Q_χ of each character χ of the group of the commuting involutions ``perms``
    (module docstring), each as (idx, coef) of shape (n_χ, |G|): column j of Q_χ is
    Σ_g coef[j, g] e_{idx[j, g]}. Characters without a vector are left out."""
    n = len(perms[0])
    images, signs = _group(perms)
    first = np.nonzero(images.min(axis=1) == np.arange(n))[0]  # the first node of each orbit
    idx = images[first]
    same = idx[:, :, None] == idx[:, None, :]
    out = []
    for chi in range(2 ** len(perms)):
        flip = np.array([(chi >> k) & 1 for k in range(len(perms))], dtype=bool)
        char = np.array([-1.0 if np.count_nonzero(s & flip) % 2 else 1.0 for s in signs])
        norm2 = np.einsum("g,h,jgh->j", char, char, same)
        keep = norm2 > 0.5  # an integer: 0 where the character cancels on the orbit
        if keep.any():
            out.append((idx[keep], char[None, :] / np.sqrt(norm2[keep])[:, None]))
    return out


def _project(A: np.ndarray, idx: np.ndarray, coef: np.ndarray) -> np.ndarray:
    """Q_χᵀ A Q_χ of a dense ``A`` that commutes with the group: with coef[j, g] = χ(g) a_j and
    A[g(i), h(k)] = A[i, (g h)(k)] (each g its own inverse), the double sum over the group is
    |G| a_j Σ_u A[i_j, u(i_k)] coef[k, u] — |G| gathers of the orbits' rows of A."""
    rows = A[idx[:, 0]]  # the first node of each orbit: the identity's image
    block = sum(rows[:, idx[:, u]] * coef[:, u] for u in range(idx.shape[1]))
    return idx.shape[1] * coef[:, :1] * block


def symmetric_eigh(A: np.ndarray, B: np.ndarray, xy: np.ndarray, perms=None):
    """All eigenpairs of the symmetric pencil A φ = λ B φ (``B`` positive definite; both dense,
    their rows the points ``xy``), λ ascending, Φᵀ B Φ = I — by blocks when the points and
    both matrices are mirror-symmetric (module docstring), else by one ``eigh``. ``perms``:
    permutations A and B are already known to commute with (a condensation split by them),
    used instead of those of ``xy`` and their check. Returns (λ, Φ, number of blocks)."""
    if perms is None:
        perms = [p for p in reflections(xy) if commutes(A, p) and commutes(B, p)]
    if not perms:
        lam, phi = sl.eigh(A, B, driver="gvd", check_finite=False)
        return lam, phi, 1
    basis = symmetry_basis(perms)
    n = A.shape[0]
    if sum(len(idx) for idx, _ in basis) != n:  # pragma: no cover - an orbit theorem
        lam, phi = sl.eigh(A, B, driver="gvd", check_finite=False)
        return lam, phi, 1
    lams, phis = [], []
    for idx, coef in basis:
        Ab, Bb = _project(A, idx, coef), _project(B, idx, coef)
        lb, y = sl.eigh(0.5 * (Ab + Ab.T), 0.5 * (Bb + Bb.T), driver="gvd", check_finite=False)
        phi = np.zeros((n, len(lb)))
        for g in range(idx.shape[1]):  # a fixed g maps distinct orbits to distinct nodes
            phi[idx[:, g]] += coef[:, g, None] * y
        lams.append(lb)
        phis.append(phi)
    lam = np.concatenate(lams)
    order = np.argsort(lam, kind="stable")
    return lam[order], np.concatenate(phis, axis=1)[:, order], len(basis)


@dataclass(frozen=True)
class MirrorFold:
    """The product C η (C: n_out × m) of an operator whose rows are points that the reflections
    of :func:`reflections` map onto themselves, and whose columns are each even or odd under each
    reflection (the modes of a mirror-symmetric tank at its free-surface nodes): per character χ
    present, Z_χ = η_χ C_χᵀ over the columns of χ and one point of each orbit of the group
    (``rep``); the orbit's other points g(r) are Σ_χ χ(g) Z_χ(r). |G| times fewer
    multiplications than C η (the paper's tank: 473 modes at 1 785 points, 4 classes, 455
    orbits). Built by :func:`mirror_fold`."""

    n_out: int
    cols: tuple  # per character present: its columns of C (int arrays)
    blocks: tuple  # per character: C[rep][:, cols]ᵀ (m_χ × n_orbits), contiguous
    signs: np.ndarray  # (|G|, characters): χ(g)
    flat: np.ndarray  # (n_out,): g · n_orbits + (the position of r in rep) of row i = g(r)

    def apply(self, eta: np.ndarray) -> np.ndarray:
        """C η of ``eta`` (m,) or time-major (N × m): (n_out,) or (N × n_out)."""
        e = np.asarray(eta, dtype=float)
        e2 = e[None] if e.ndim == 1 else e
        n = e2.shape[0]
        Z = np.empty((n, len(self.cols), self.blocks[0].shape[1]))
        for k, (c, B) in enumerate(zip(self.cols, self.blocks, strict=True)):
            np.matmul(e2[:, c], B, out=Z[:, k, :])
        W = np.matmul(self.signs, Z)  # (N, |G|, orbits): every image of each orbit
        out = W.reshape(n, W.shape[1] * W.shape[2])[:, self.flat]  # N may be 0
        return out[0] if e.ndim == 1 else out


def mirror_fold(C: np.ndarray, xy: np.ndarray) -> MirrorFold | None:
    """The :class:`MirrorFold` of the dense ``C`` (n_out × m) whose rows are the points ``xy``
    (n_out × 2) [m], or None when the points have no mirror symmetry (:func:`reflections`) or a
    column is neither even nor odd under one of its reflections (to :data:`PARITY_TOL`)."""
    C = np.asarray(C, dtype=float)
    perms = reflections(xy) if C.ndim == 2 and C.shape[0] == len(xy) else []
    if not perms or C.shape[1] == 0:
        return None
    big = np.abs(C).max(axis=0)
    odd = []  # per reflection: which columns are odd
    for p in perms:
        ev = np.abs(C[p] - C).max(axis=0) <= PARITY_TOL * big
        od = np.abs(C[p] + C).max(axis=0) <= PARITY_TOL * big
        if not np.all(ev | od):
            return None
        odd.append(~ev)  # a zero column is even
    n = len(xy)
    images, gens = _group(perms)
    first = images.min(axis=1)  # the orbit's first point, of every point
    rep = np.unique(first)
    where = np.full(n, -1)
    where[rep] = np.arange(rep.size)
    g_of = np.argmax(images[first] == np.arange(n)[:, None], axis=1)  # i = g(first(i))
    code = sum(o.astype(int) << k for k, o in enumerate(odd))  # each column's character
    chars = np.unique(code)
    signs = np.array([[-1.0 if np.count_nonzero(s & ((c >> np.arange(len(perms))) & 1 == 1)) % 2
                       else 1.0 for c in chars] for s in gens])  # fmt: skip
    cols = tuple(np.flatnonzero(code == c) for c in chars)
    blocks = tuple(np.ascontiguousarray(C[np.ix_(rep, c)].T) for c in cols)
    flat = g_of * rep.size + where[first]
    return MirrorFold(n, cols, blocks, signs, flat)
