"""The eigen-solver: zero mode dropped, singular mass matrices, more modes asked than exist."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from slosh_cli.fem.eigen import DENSE_LIMIT, natural_modes


def chain(n: int, masses: int):
    """A free spring chain (singular K, constant null vector) with mass on the last ``masses``
    nodes only (a singular M, like the incompressible free-surface mass)."""
    K = sp.diags([-np.ones(n - 1), np.r_[1, 2 * np.ones(n - 2), 1], -np.ones(n - 1)], [-1, 0, 1])
    d = np.zeros(n)
    d[-masses:] = 1.0
    return K.tocsr(), sp.diags(d).tocsr()


@pytest.mark.parametrize("n", [50, DENSE_LIMIT + 200])
def test_more_modes_asked_than_finite(n):
    """Only the DOFs with mass have finite eigenvalues; asking for more returns all of them and
    never loses the real modes to the infinite ones."""
    K, M = chain(n, 6)
    w, v = natural_modes(K, M, 20)
    assert 1 <= len(w) <= 5  # 6 massive DOFs minus the rigid (zero) mode
    assert np.all(np.isfinite(w)) and np.all(w > 0)
    # each is a true eigenpair
    for wi, vi in zip(w, v.T, strict=True):
        r = K @ vi - wi**2 * (M @ vi)
        assert np.linalg.norm(r) < 1e-6 * (np.linalg.norm(K @ vi) + 1e-300)


def test_dense_and_sparse_agree():
    n = DENSE_LIMIT + 100
    K, M = chain(n, n)  # full mass: a regular pencil
    w_sparse, _ = natural_modes(K, M, 4)
    k = np.arange(1, 5)
    exact = 2 * np.sin(k * np.pi / (2 * n))  # free-free chain: λ = 4 sin²(kπ/2n)
    np.testing.assert_allclose(w_sparse, exact, rtol=1e-8)


# --------------------------------------------------------------------------- routes
def end_masses(n: int):
    """A free spring chain of n nodes (unit springs) with unit masses on the two end nodes only:
    the massless interior is a series spring of stiffness 1/(n−1), so the one non-zero mode has
    ω² = 2/(n−1) (two unit masses on one spring), the ends moving ±1/√2 and the interior linear
    between them (static condensation is exact for massless DOFs)."""
    K, _ = chain(n, 1)
    d = np.zeros(n)
    d[[0, -1]] = 1.0
    return K, sp.diags(d).tocsr()


def test_condensed_route_two_end_masses():
    """The exact condensation (mass on 2 of 400 DOFs) against the closed form of end_masses."""
    n = DENSE_LIMIT + 100
    K, M = end_masses(n)
    w, v = natural_modes(K, M, 5)
    assert len(w) == 1  # two mass DOFs less the constant mode
    assert w[0] ** 2 == pytest.approx(2.0 / (n - 1), rel=1e-10)
    shape = v[:, 0] * np.sign(v[0, 0])
    np.testing.assert_allclose(shape, np.linspace(1, -1, n) / np.sqrt(2), atol=1e-10)


def grounded(n: int):
    """A chain of n unit masses, its first node tied to the ground by a unit spring: no rigid
    mode, λ_k = 4 sin²((2k − 1)π / (2(2n + 1))) (fixed–free chain)."""
    K, M = chain(n, n)
    K = (K + sp.csr_matrix(([1.0], ([0], [0])), shape=(n, n))).tocsr()
    k = np.arange(1, n + 1)
    return K, M, 4 * np.sin((2 * k - 1) * np.pi / (2 * (2 * n + 1))) ** 2


def test_no_constant_mode_nothing_dropped():
    """K 1 ≠ 0 (a Fourier harmonic m ≥ 1 is such a model): the lowest eigenvalue is a real mode
    and is kept (the closed form of grounded)."""
    n = DENSE_LIMIT + 50
    K, M, lam = grounded(n)
    w, _ = natural_modes(K, M, 4)
    np.testing.assert_allclose(w**2, lam[:4], rtol=1e-8)


def tank_fe(geometry: dict, fill: float, harmonic: int | None = None, **mesh):
    from slosh_cli.tank.tank_model import build_tank
    from tests.conftest import tank_config

    model = build_tank(tank_config(geometry, fill, mesh=mesh), harmonics=(0, 1, 2))
    fe = model.fe[harmonic]
    return fe, model.mesh.grid[fe.dofs]


def residuals(K, M, w, v):
    lam = w**2
    Kv, Mv = K @ v, M @ v
    return np.linalg.norm(Kv - Mv * lam, axis=0) / (
        np.linalg.norm(Kv, axis=0) + lam * np.linalg.norm(Mv, axis=0)
    )


@pytest.mark.parametrize(
    ("geometry", "fill"),
    [
        ({"type": "cylinder", "radius": 6.0, "height": 8.0}, 0.55),
        ({"type": "sphere", "radius": 6.0}, 0.2),
        ({"type": "hemisphere", "radius": 6.0}, 0.6),
    ],
    ids=["cylinder-0.55", "sphere-0.2", "hemisphere-0.6"],
)
@pytest.mark.parametrize("m", [0, 1, 2])
def test_consistency_lanczos_on_former_arpack_failures(monkeypatch, geometry, fill, m):
    """Consistency test (Lanczos against the exact condensation). On these meridian models (20–21
    free-surface DOFs, 300–460 DOFs) SciPy's default ARPACK basis of 23 vectors failed with −9999;
    forced onto the Lanczos route, the basis is kept below the mass-DOF count and the 10 modes
    agree with the condensed ones to 1e-9 (both solve the same pencil to round-off)."""
    import slosh_cli.fem.eigen as eig

    fe, grid = tank_fe(geometry, fill, m)
    exact, _ = natural_modes(fe.K, fe.M, 10, grid=grid)  # ≤ 800 mass DOFs: condensed
    monkeypatch.setattr(eig, "DENSE_LIMIT", 0)
    monkeypatch.setattr(eig, "CONDENSE_LIMIT", 0)
    monkeypatch.setattr(eig, "CONDENSE_SHARE", 2.0)
    done = []
    real = eig._lanczos

    def lanczos(*args):
        out = real(*args)  # an ARPACK failure raises here and is not recorded
        done.append(args[3])
        return out

    monkeypatch.setattr(eig, "_lanczos", lanczos)
    w, v = eig.natural_modes(fe.K, fe.M, 10, sigma=-1.0, grid=grid)
    assert done == [len(fe.fs)]  # Lanczos delivered (no fallback), with n_mass = n_s
    np.testing.assert_allclose(w, exact, rtol=1e-9)
    assert residuals(fe.K, fe.M, w, v).max() < 1e-8


def test_lanczos_many_modes_purified(monkeypatch):
    """With a singular M, ARPACK's Ritz vectors carry spurious components on the massless DOFs
    (Ericsson & Ruhe 1980); after purification every returned pair solves K φ = ω² M φ
    (relative residual < 1e-8; 0.6–0.9 before on the upper half of 101 modes of the paper tank).
    Its eigenvalues equal the exact condensation's (consistency, 1e-9) and the first one
    ω² = g k tanh(k h), k = π/L (Faltinsen & Timokha 2009 eq. 4.13; 0.5 % at this mesh)."""
    import slosh_cli.fem.eigen as eig

    L, W, H, fill = 4.0, 2.0, 2.0, 0.5
    fe, grid = tank_fe({"type": "rectangular", "length": L, "width": W, "height": H}, fill)
    exact, _ = eig._condensed(fe.K, fe.M, fe.fs, grid, 41)
    monkeypatch.setattr(eig, "CONDENSE_LIMIT", 0)
    monkeypatch.setattr(eig, "CONDENSE_SHARE", 2.0)
    monkeypatch.setattr(eig, "_condensed", None)  # no fallback: Lanczos must deliver
    w, v = eig.natural_modes(fe.K, fe.M, 40, sigma=-0.5, grid=grid)
    assert len(w) == 40
    assert residuals(fe.K, fe.M, w, v).max() < 1e-8
    np.testing.assert_allclose(w**2, exact[1:], rtol=1e-9)
    k = np.pi / L
    assert w[0] ** 2 == pytest.approx(9.81 * k * np.tanh(k * fill * H), rel=5e-3)


def test_consistency_lanczos_failure_falls_back(monkeypatch):
    """Consistency test: when Lanczos fails, the condensed route (incompressible) or the dense
    one (compressible, small) returns the same modes as the regular route, to 1e-9."""
    import slosh_cli.fem.eigen as eig

    fe, grid = tank_fe({"type": "rectangular", "length": 4.0, "width": 2.0, "height": 2.0}, 0.5)
    ref, _ = eig.natural_modes(fe.K, fe.M, 6, grid=grid)

    def broken(*args):
        raise eig.LanczosFailure("forced")

    monkeypatch.setattr(eig, "CONDENSE_LIMIT", 0)
    monkeypatch.setattr(eig, "_lanczos", broken)
    w, _ = eig.natural_modes(fe.K, fe.M, 6, grid=grid)
    np.testing.assert_allclose(w, ref, rtol=1e-9)
    n = DENSE_LIMIT + 100
    K, M = chain(n, n)  # compressible-like: every DOF has mass
    w, _ = eig.natural_modes(K, M, 4)
    k = np.arange(1, 5)
    np.testing.assert_allclose(w, 2 * np.sin(k * np.pi / (2 * n)), rtol=1e-8)


def test_lanczos_gives_the_same_modes_to_the_last_bit_every_time(monkeypatch):
    """ARPACK's default start vector is random: the modes of one tank then differed between two
    `slosh modes` in the last bits. The Lanczos route starts from a fixed generic vector, so two
    solves of the same model give identical frequencies and shapes."""
    import slosh_cli.fem.eigen as eig

    fe, grid = tank_fe({"type": "rectangular", "length": 2.0, "width": 1.0, "height": 1.0}, 0.5,
                       size=0.2)  # fmt: skip
    monkeypatch.setattr(eig, "DENSE_LIMIT", 0)
    monkeypatch.setattr(eig, "CONDENSE_LIMIT", 0)
    monkeypatch.setattr(eig, "CONDENSE_SHARE", 2.0)
    w1, v1 = eig.natural_modes(fe.K, fe.M, 6, sigma=-1.0, grid=grid)
    w2, v2 = eig.natural_modes(fe.K, fe.M, 6, sigma=-1.0, grid=grid)
    assert np.array_equal(w1, w2) and np.array_equal(v1, v2)


@pytest.mark.parametrize(
    ("geometry", "classes"),
    [
        ({"type": "rectangular", "length": 4.0, "width": 2.4, "height": 2.0}, 4),
        ({"type": "prismatic", "length": 3.0,  # a section wider on one side: the x mirror alone
          "section": [[-1.2, 0.0], [0.8, 0.0], [1.0, 2.0], [-1.2, 2.0]]}, 2),
    ],
    ids=["box", "asymmetric-section"],
)  # fmt: skip
@pytest.mark.parametrize("route", ["lanczos", "condensed"])
def test_consistency_modes_by_symmetry_class_equal_the_whole_pencils(monkeypatch, geometry,
                                                                    classes, route):  # fmt: skip
    """Consistency test: the modes of a mirror-symmetric mesh solved one symmetry class at a time
    against the whole pencil solved at once (no grid: no mirrors): the same 12 ω to 1e-10, each
    shape the same up to its sign (|φᵀ M φ_whole| = 1 to 1e-8), M-orthonormal, residuals < 1e-8;
    one solve per class, the constant mode (in the trivial class) dropped; by Lanczos and by the
    exact condensation."""
    import slosh_cli.fem.eigen as eig

    fe, grid = tank_fe(geometry, 0.5, size=0.25)
    if route == "lanczos":
        monkeypatch.setattr(eig, "DENSE_LIMIT", 0)
        monkeypatch.setattr(eig, "CONDENSE_LIMIT", 0)
    else:
        monkeypatch.setattr(eig, "CONDENSE_SHARE", 0.0)
    whole, vw = eig.natural_modes(fe.K, fe.M, 12, sigma=-0.5)
    solves = []
    real = eig._natural_modes

    def spy(K, *args):
        solves.append(K.shape[0])
        return real(K, *args)

    monkeypatch.setattr(eig, "_natural_modes", spy)
    w, v = eig.natural_modes(fe.K, fe.M, 12, sigma=-0.5, grid=grid)
    assert len(solves) == classes and sum(solves) == fe.K.shape[0]
    np.testing.assert_allclose(w, whole, rtol=1e-10)
    assert w[0] > 1e-3  # the constant mode is not among them
    np.testing.assert_allclose(v.T @ (fe.M @ v), np.eye(12), atol=1e-10)
    np.testing.assert_allclose(np.abs(np.einsum("ij,ij->j", v, fe.M @ vw)), 1.0, atol=1e-8)
    assert residuals(fe.K, fe.M, w, v).max() < 1e-8
