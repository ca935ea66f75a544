"""3D pressure FE model (docs/design.md §4, §9) against analytic sloshing and acoustic
frequencies."""

from __future__ import annotations

import numpy as np
import pytest

from slosh_cli.fem.assembly import assemble_3d
from slosh_cli.fem.eigen import natural_modes
from slosh_cli.geometry import shape_of
from slosh_cli.mesh import mesh_tank
from slosh_cli.tank.modes import tank_modes
from slosh_cli.tank.tank_model import build_tank

G = 9.81


def rect_omega(nx: int, ny: int, L: float, W: float, h: float) -> float:
    """ω of mode (nx, ny) of a rectangular tank: ω² = g k tanh(k h), k² = (nπ/L)² + (mπ/W)²
    (Faltinsen & Timokha 2009, eq. 4.13)."""
    k = np.hypot(nx * np.pi / L, ny * np.pi / W)
    return float(np.sqrt(G * k * np.tanh(k * h)))


def _by_indices(found):
    out = {}
    for m in found:
        out.setdefault(m.indices, m.omega)
    return out


@pytest.mark.parametrize("fill", [0.2, 0.5, 0.9])
def test_rectangular_modes_default_mesh(make_tank, fill):
    """First three longitudinal and first two transverse modes within 0.5 % at the default mesh
    of the paper's 50 m × 12 m × 8 m tank."""
    L, W, H = 50.0, 12.0, 8.0
    t = make_tank({"type": "rectangular", "length": L, "width": W, "height": H}, fill)
    model = build_tank(t)
    found = _by_indices(tank_modes(model, 20))
    for idx in [(1, 0), (2, 0), (3, 0), (0, 1), (0, 2)]:
        assert idx in found, f"mode {idx} not among the first 20"
        exact = rect_omega(*idx, L, W, fill * H)
        assert found[idx] == pytest.approx(exact, rel=5e-3), idx
        assert found[idx] >= exact * (1 - 1e-9)  # Rayleigh–Ritz: FE frequencies are upper bounds


def test_rectangular_convergence_second_order(make_tank):
    """Halving the element size divides the frequency error by about four."""
    L, W, H, fill = 2.0, 0.25, 1.0, 0.5  # depth 0.5 m: 4, 8, 16 uniform layers
    sizes = [0.125, 0.0625, 0.03125]
    errs = []
    for size in sizes:
        t = make_tank(
            {"type": "rectangular", "length": L, "width": W, "height": H},
            fill,
            mesh={"size": size, "grading": 1.0},
        )
        fe = build_tank(t).fe[None]
        w, _ = natural_modes(fe.K, fe.M, 3)
        errs.append(w[0] / rect_omega(1, 0, L, W, fill * H) - 1)
    rates = np.log(np.array(errs[:-1]) / np.array(errs[1:])) / np.log(2)
    assert np.all(rates > 1.7) and np.all(rates < 2.3), rates


def test_closed_box_acoustic_modes(make_tank):
    """Compressible closed box, no free surface: ω = cπ√((l/L)²+(m/W)²+(n/H)²) within 0.5 %
    (Kinsler et al., Fundamentals of Acoustics, §9.2)."""
    L, W, H, c = 3.0, 2.0, 1.0, 1500.0
    t = make_tank(
        {"type": "rectangular", "length": L, "width": W, "height": H},
        1.0,
        liquid={"sound_speed": c},
        mesh={"size": 0.1},
    )
    found = tank_modes(build_tank(t), 5)
    exact = sorted(
        c * np.pi * np.sqrt((a / L) ** 2 + (b / W) ** 2 + (n / H) ** 2)
        for a in range(4)
        for b in range(4)
        for n in range(3)
        if a + b + n > 0
    )[:5]
    assert [m.description for m in found] == ["acoustic"] * 5
    np.testing.assert_allclose([m.omega for m in found], exact, rtol=5e-3)


def test_prismatic_rectangle_equals_rectangular(make_tank):
    """A prismatic section tracing the rectangle gives the rectangular tank's frequencies."""
    L, W, H = 10.0, 4.0, 3.0
    rect = make_tank({"type": "rectangular", "length": L, "width": W, "height": H}, 0.6)
    sec = [[-W / 2, 0.0], [W / 2, 0.0], [W / 2, H], [-W / 2, H]]
    pris = make_tank({"type": "prismatic", "length": L, "section": sec}, 0.6)
    a = [m.omega for m in tank_modes(build_tank(rect), 6)]
    b = [m.omega for m in tank_modes(build_tank(pris), 6)]
    np.testing.assert_allclose(a, b, rtol=1e-10)


@pytest.mark.parametrize("fill", [0.3, 0.6, 0.9])
def test_v_trough_exact_transverse_mode(make_tank, fill):
    """A 90° V-shaped trough filled to depth h: the first antisymmetric transverse mode has the
    exact potential φ = y z and ω² = g / h at every depth (Lamb, Hydrodynamics, §258; McIver &
    McIver 2009 name it one of the two cross-sections with exact solutions)."""
    H = 4.0
    t = make_tank({"type": "prismatic", "length": 4.0, "section": [[0, 0], [H, H], [-H, H]]}, fill)
    found = _by_indices(tank_modes(build_tank(t), 8))
    assert found[(0, 1)] == pytest.approx(np.sqrt(G / (fill * H)), rel=2e-3)


def test_horizontal_cylinder_half_full(make_tank):
    """Half-full horizontal circular cylinder: first transverse (antisymmetric) mode
    ω² R / g = 1.3557 (Evans & Linton 1993, QJMAM 46(1):71, semicircular section; McIver 1989,
    JFM 201:243). Tolerance 0.5 %; also the refined mesh moves toward the value."""
    R = 2.0
    errs = []
    # the transverse mode is two-dimensional: a short cylinder carries the refined mesh
    for length, size in ((8.0, None), (1.0, 0.1)):
        t = make_tank(
            {"type": "prismatic", "length": length, "radius": R}, 0.5, mesh={"size": size}
        )
        found = _by_indices(tank_modes(build_tank(t), 10))
        lam = found[(0, 1)] ** 2 * R / G
        errs.append(abs(lam / 1.3557 - 1))
    assert errs[0] < 5e-3  # default size 0.2 m: R/10
    assert errs[1] < errs[0]


def test_load_matrix_sum_rules(make_tank):
    """Over the closed boundary ∮ n dΓ = 0 and ∮ x × n dΓ = 0: a rigid acceleration does not
    excite the constant-pressure mode (docs/design.md §4)."""
    t = make_tank({"type": "prismatic", "length": 5.0, "radius": 1.0}, 0.4)
    fe = build_tank(t).fe[None]
    scale = np.abs(fe.B).sum(axis=0)
    np.testing.assert_allclose(fe.B.sum(axis=0), 0.0, atol=1e-9 * scale.max())


def test_matrices_symmetric_and_fs_weights(make_tank):
    """K and M symmetric; the free-surface weights integrate to the free-surface area."""
    t = make_tank({"type": "rectangular", "length": 3.0, "width": 2.0, "height": 1.0}, 0.5)
    model = build_tank(t)
    fe = model.fe[None]
    assert abs(fe.K - fe.K.T).max() < 1e-12 * abs(fe.K).max()
    assert abs(fe.M - fe.M.T).max() < 1e-12 * abs(fe.M).max()
    assert fe.fs_weights.sum() == pytest.approx(model.properties.fs_area, rel=1e-12)
    # the constant vector is in the null space of K
    assert abs(fe.K @ np.ones(fe.n)).max() < 1e-10 * abs(fe.K).max()


def test_wall_load_of_hydrostatic_like_field(make_tank):
    """L integrates pressure over the walls: a unit pressure everywhere gives zero net force on a
    closed tank, and p = z gives the buoyancy-like force ∮ z n dΓ = V e_z."""
    t = make_tank({"type": "rectangular", "length": 3.0, "width": 2.0, "height": 1.0}, 1.0)
    model = build_tank(t)
    fe = model.fe[None]
    z = model.mesh.mesh.p[2]
    F = fe.L @ z
    assert F[2] == pytest.approx(model.properties.volume, rel=1e-10)
    np.testing.assert_allclose(F[[0, 1]], 0.0, atol=1e-10)
    np.testing.assert_allclose(fe.L @ np.ones(fe.n), 0.0, atol=1e-9)


def test_assemble_does_not_mutate_mesh(make_tank):
    t = make_tank({"type": "rectangular", "length": 3.0, "width": 2.0, "height": 1.0}, 0.5)
    shape = shape_of(t.geometry)
    tm = mesh_tank(shape, 0.5)
    before = tm.mesh.p.copy()
    assemble_3d(tm, 1000.0, np.inf, G)
    np.testing.assert_array_equal(before, tm.mesh.p)


@pytest.mark.parametrize("fill", [0.02, 0.05, 0.1])
def test_rectangular_slack_fill_default_mesh(make_tank, fill):
    """Slack fillings of the paper's 50 × 12 × 8 m tank (depth 0.16–0.8 m) at the default mesh,
    sized per direction (100 × 24 elements horizontally, 6 layers): the first three longitudinal
    and the first transverse modes within 0.2 % of ω² = g k tanh(k h) (Faltinsen & Timokha 2009
    eq. 4.13; measured ≤ 0.08 %, docs/validation.md) and above it (Rayleigh–Ritz)."""
    L, W, H = 50.0, 12.0, 8.0
    t = make_tank({"type": "rectangular", "length": L, "width": W, "height": H}, fill)
    found = _by_indices(tank_modes(build_tank(t), 10))
    for idx in [(1, 0), (2, 0), (3, 0), (0, 1)]:
        exact = rect_omega(*idx, L, W, fill * H)
        assert found[idx] == pytest.approx(exact, rel=2e-3), idx
        assert found[idx] >= exact * (1 - 1e-9)
