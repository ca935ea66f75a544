"""The mirror-symmetric pencil split by its symmetry classes (slosh_cli/fem/symmetry.py)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sl

from slosh_cli.fem.symmetry import mirror_fold, reflections, symmetric_eigh, symmetry_basis


def _grid(nx: int, ny: int, centre_y: bool = True) -> np.ndarray:
    """Points of a grid symmetric about x = 0 (and about y = 0 when ``centre_y``), with nodes
    on the mirror planes when the counts are odd."""
    x = np.linspace(-2.5, 2.5, nx)
    y = np.linspace(-1.0, 1.0, ny) if centre_y else np.linspace(0.0, 2.0, ny)
    X, Y = np.meshgrid(x, y, indexing="ij")
    return np.column_stack([X.ravel(), Y.ravel()])


def _invariant_pencil(xy, seed=0):
    """A random symmetric A and SPD B that commute with every reflection of ``xy``: a random
    matrix averaged over the group the reflections generate."""
    rng = np.random.default_rng(seed)
    n = len(xy)
    perms = reflections(xy)
    group = [np.arange(n)]
    for p in perms:
        group += [p[g] for g in group]

    def average(R):
        return sum(R[np.ix_(g, g)] for g in group) / len(group)

    R = rng.standard_normal((n, n))
    A = average(R + R.T)
    S = rng.standard_normal((n, n))
    B = average(S @ S.T / n + np.eye(n))
    return A, B, perms


def test_reflections_of_a_symmetric_grid_map_each_point_to_its_mirror_image():
    xy = _grid(7, 4)
    perms = reflections(xy)
    assert len(perms) == 2
    for axis, p in enumerate(perms):
        mirrored = xy.copy()
        mirrored[:, axis] *= -1
        np.testing.assert_allclose(xy[p], mirrored, atol=1e-12)
        np.testing.assert_array_equal(p[p], np.arange(len(xy)))  # an involution


def test_reflections_leave_out_a_plane_the_points_are_not_symmetric_about():
    """A grid off y = 0 has the x-reflection only; one point moved along x by 1e-6 of the size
    has no image under either; points all on y = 0 (a meridian's (r, 0)) have none to split by."""
    (p,) = reflections(_grid(6, 5, centre_y=False))
    np.testing.assert_allclose(_grid(6, 5, centre_y=False)[p][:, 0], -_grid(6, 5, False)[:, 0])
    xy = _grid(6, 5)
    xy[3, 0] += 2.5e-6
    assert reflections(xy) == []
    r0 = np.column_stack([np.linspace(0.0, 3.0, 9), np.zeros(9)])
    assert reflections(r0) == []


@pytest.mark.parametrize(("nx", "ny"), [(7, 5), (6, 4), (7, 4), (1, 6)])
def test_the_symmetry_basis_is_orthonormal_and_complete(nx, ny):
    """Q = [Q_χ] (every character's columns) is an orthogonal n × n matrix, each Q_χ even or odd
    under each reflection as its character says, with nodes on the mirror planes (odd counts)
    and without."""
    xy = _grid(nx, ny)
    perms = reflections(xy)
    n = len(xy)
    cols = []
    for idx, coef in symmetry_basis(perms):
        Q = np.zeros((n, len(idx)))
        for g in range(idx.shape[1]):
            Q[idx[:, g], np.arange(len(idx))] += coef[:, g]
        cols.append(Q)
        for p in perms:  # P Q_χ = ± Q_χ
            same, flipped = np.allclose(Q[p], Q), np.allclose(Q[p], -Q)
            assert same != flipped
    Q = np.hstack(cols)
    assert Q.shape == (n, n)
    np.testing.assert_allclose(Q.T @ Q, np.eye(n), atol=1e-13)


@pytest.mark.parametrize(("nx", "ny", "centre_y"), [(9, 7, True), (8, 6, True), (9, 6, False)])
def test_consistency_symmetric_eigh_equals_one_eigh_of_the_whole_pencil(nx, ny, centre_y):
    """Consistency test (two solves of one pencil): the eigenvalues by blocks equal those of
    ``scipy.linalg.eigh`` of the whole pencil (rtol 1e-12), each eigenvector satisfies
    A φ = λ B φ (residual ≤ 1e-11 of ‖A‖) and Φᵀ B Φ = I; 4 blocks for two planes, 2 for one."""
    xy = _grid(nx, ny, centre_y)
    A, B, perms = _invariant_pencil(xy)
    lam, phi, blocks = symmetric_eigh(A, B, xy)
    assert blocks == 2 ** len(perms)
    ref = sl.eigh(A, B, eigvals_only=True)
    np.testing.assert_allclose(lam, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
    res = A @ phi - (B @ phi) * lam
    assert np.abs(res).max() <= 1e-11 * np.abs(A).max() * np.abs(phi).max() * len(xy)
    np.testing.assert_allclose(phi.T @ B @ phi, np.eye(len(xy)), atol=1e-11)


def test_a_pencil_that_is_not_symmetric_is_solved_whole():
    """One entry of A changed by 1e-6 of its largest (and its transpose, so that A stays
    symmetric) breaks both reflections' commutation: one block, the eigh of the whole pencil."""
    xy = _grid(7, 5)
    A, B, _ = _invariant_pencil(xy, seed=3)
    A[0, 1] += 1e-6 * np.abs(A).max()
    A[1, 0] = A[0, 1]
    lam, phi, blocks = symmetric_eigh(A, B, xy)
    assert blocks == 1
    np.testing.assert_allclose(lam, sl.eigh(A, B, eigvals_only=True), rtol=1e-12, atol=1e-12)


def _parity_columns(xy, m, seed, kinds=((0, 0), (0, 1), (1, 0), (1, 1))):
    """m columns of products of cos (even) and sin (odd) in x and in y at the points ``xy``, of
    the parities ``kinds`` taken in turn."""
    rng = np.random.default_rng(seed)
    cols = []
    for j in range(m):
        px, py = kinds[j % len(kinds)]
        a, b = rng.uniform(0.3, 2.0, 2)
        fx = np.sin(a * xy[:, 0]) if px else np.cos(a * xy[:, 0])
        fy = np.sin(b * xy[:, 1]) if py else np.cos(b * xy[:, 1])
        cols.append(fx * fy)
    return np.column_stack(cols)


@pytest.mark.parametrize(("nx", "ny", "centre_y"), [(7, 5, True), (8, 6, True), (7, 4, False)])
def test_mirror_fold_equals_the_whole_product(nx, ny, centre_y):
    """C η folded by the reflections against C η by one product, for columns of every parity,
    points on and off the mirror planes, one or two reflections: to 1e-13 of the largest
    output; 1-D and time-major η; the orbits' count is the fold's saving."""
    xy = _grid(nx, ny, centre_y)
    kinds = ((0, 0), (0, 1), (1, 0), (1, 1)) if centre_y else ((0, 0), (1, 0))
    C = _parity_columns(xy, 23, seed=nx, kinds=kinds)
    fold = mirror_fold(C, xy)
    assert fold is not None and len(fold.cols) == len(kinds)
    G = 4 if centre_y else 2
    orbits = fold.blocks[0].shape[1]
    folded = np.round(
        np.column_stack([np.abs(xy[:, 0]), np.abs(xy[:, 1]) if centre_y else xy[:, 1]]), 9
    )
    assert orbits == len(np.unique(folded, axis=0))
    assert orbits < len(xy) / G + len(xy) / 2  # the points on a plane are their own images
    eta = np.random.default_rng(1).standard_normal((9, 23))
    want = eta @ C.T
    assert np.abs(fold.apply(eta) - want).max() <= 1e-13 * np.abs(want).max()
    assert np.abs(fold.apply(eta[4]) - want[4]).max() <= 1e-13 * np.abs(want).max()
    assert fold.apply(eta[:0]).shape == (0, len(xy))  # a block without a field row


def test_no_fold_of_a_mixed_column_or_asymmetric_points():
    """A column that is neither even nor odd (cos + sin in x), or points not mirrored onto
    themselves: None (the whole product is used)."""
    xy = _grid(7, 5)
    C = _parity_columns(xy, 8, seed=3)
    mixed = C.copy()
    mixed[:, 2] += np.cos(xy[:, 0])  # column 2 was odd in x
    assert mirror_fold(mixed, xy) is None
    shifted = xy + np.array([0.1, 0.0])  # about x = 0.1: a reflection in y only
    fold = mirror_fold(_parity_columns(shifted, 8, seed=3, kinds=((0, 0), (0, 1))), shifted)
    assert fold is not None and fold.signs.shape == (2, 2)
    assert mirror_fold(C, xy[::-1][:-1]) is None  # rows not the points
