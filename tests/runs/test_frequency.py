"""The coupled frequency-domain analysis (slosh_cli.runs.frequency, `slosh rao`): the tanks'
coefficients against the equivalent-mechanical limits (ω → 0: the whole liquid mass; ω → ∞: the
non-sloshing mass of Graham–Rodriguez / the Bessel-mode model), the coupled natural frequencies
of a tank on a spring, and the time stepper against the coupled RAO in regular waves."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.special import jnp_zeros

from slosh_cli.cli import main
from slosh_cli.config import Case, validate
from slosh_cli.models.coupled import build_coupled
from slosh_cli.runs.coupled import simulate_coupled
from slosh_cli.runs.frequency import (
    TankResponse,
    coupled_raos,
    natural_frequencies,
    rao_case,
    sloshing_masses,
    tank_coefficients,
)
from tests.runs.test_coupled import (
    D_T,
    H_T,
    LX_T,
    M_LIQ,
    RHO,
    W_T,
    _case,
    _graham_rodriguez,
    _lumped,
)

G = 9.81


def _held_ship_with(tank):
    """A lumped vessel with every DOF locked carrying ``tank`` (the coefficients do not depend
    on the ship)."""
    return _case(_lumped([None] * 6, [None] * 6, ["sway"], [0] * 6), [tank], 1.0, 0.01)


def _nonsloshing_rect(L, W, h, m_l, count=400):
    n = np.arange(1, count + 1)
    k = (2 * n - 1) * np.pi / W
    return m_l - np.sum(m_l * 8 * np.tanh(k * h) / ((2 * n - 1) ** 3 * np.pi**3 * h / W))


def _nonsloshing_cyl(R, h, m_l, count=200):
    """m_l − Σ m_n, m_n = m_l 2 tanh(ξ_n h/R) / (ξ_n (ξ_n² − 1) h/R), ξ_n the roots of J1′
    (Abramson 1966, NASA SP-106 §6.2; Ibrahim 2005 Table 6.1)."""
    xi = jnp_zeros(1, count)
    return m_l - np.sum(m_l * 2 * np.tanh(xi * h / R) / (xi * (xi**2 - 1) * h / R))


@pytest.mark.parametrize("shape", ["rect", "cyl"])
def test_sway_added_mass_of_a_tank_has_the_mechanical_limits(shape):
    """The tank's sway coefficient A_T,22(ω): the whole liquid mass as ω → 0 (the liquid follows
    the tank), the non-sloshing mass m_l − Σ m_n as ω → ∞ (the sloshing masses stay behind),
    within 1 %: Graham–Rodriguez for a rectangle, the J1-mode model for an upright cylinder."""
    if shape == "rect":
        geom = {"type": "rectangular", "length": LX_T, "width": W_T, "height": H_T}
        m_l = M_LIQ
        m0 = _nonsloshing_rect(LX_T, W_T, D_T, m_l)
        size = W_T / 30
    else:
        R = 0.5
        geom = {"type": "cylinder", "radius": R, "height": H_T}
        m_l = RHO * math.pi * R * R * D_T
        m0 = _nonsloshing_cyl(R, D_T, m_l)
        size = R / 25
    tank = {"name": "t", "geometry": geom, "fill": D_T / H_T, "liquid": {"density": RHO},
            "mesh": {"size": size}}  # fmt: skip
    setup = build_coupled(_held_ship_with(tank))
    resp = [TankResponse(setup.runs[0], G)]
    c = tank_coefficients(resp, np.array([1e-3, 200.0]))
    A = c["A_T"][:, 1, 1]
    assert A[0] == pytest.approx(m_l, rel=0.01)
    assert A[1] == pytest.approx(m0, rel=0.01)
    assert m0 < 0.8 * m_l  # the two limits differ: the test sees the sloshing mass


@pytest.mark.parametrize("ratio", [0.2, 1.0, 5.0])
def test_coupled_natural_frequencies_of_a_tank_on_a_spring(ratio):
    """`slosh rao`'s coupled natural frequencies (the undamped eigenproblem of the ship and the
    sloshing modes) equal the Graham–Rodriguez values within 1 %, for the lowest two."""
    M_v = M_LIQ / ratio
    _, w1 = _graham_rodriguez(M_v, 0.0)
    K = M_v * w1**2
    ref, _ = _graham_rodriguez(M_v, K)
    vessel = _lumped([None, M_v, None, None, None, None], [None, K, None, None, None, None],
                     ["sway"], [0] * 6)  # fmt: skip
    tank = {"name": "t", "geometry": {"type": "rectangular", "length": LX_T, "width": W_T,
            "height": H_T}, "fill": D_T / H_T, "liquid": {"density": RHO},
            "mesh": {"size": W_T / 30}}  # fmt: skip
    setup = build_coupled(_case(vessel, [tank], 1.0, 0.01))
    nat = natural_frequencies(setup.p, [TankResponse(setup.runs[0], G)], 8.0)
    w = np.array([q["omega"] for q in nat])
    assert w[:2] == pytest.approx(ref[:2], rel=0.01)


def _fit(t, y, w):
    """Amplitude of the ω-component of y(t) by least squares with a mean and a slow (quadratic)
    trend fitted away (the mean drift moves the unrestrained sway)."""
    tc = t - t.mean()
    A = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t), tc, tc * tc])
    c, *_ = np.linalg.lstsq(A, y, rcond=None)
    return math.hypot(c[0], c[1])


GEOMETRIES = {
    "rect": {"type": "rectangular", "length": 20.0, "width": 12.0, "height": 8.0},
    "cyl": {"type": "cylinder", "radius": 6.0, "height": 8.0},
}


def _wave_case(geom, period, duration, direction=90.0):
    return validate(Case, {
        "name": "r", "simulation": {"duration": duration, "dt": 0.05},
        "vessel": {"database": "supply80", "wave_loads": "initial_heading"},
        "environment": {"waves": {"spectrum": "regular", "amplitude": 0.5, "period": period,
                                  "direction_deg": direction}},
        "tanks": [{"name": "c", "geometry": geom, "fill": 0.3, "liquid": {"density": 820.0},
                   "position": [0, 0, 1.5], "mesh": {"size": 1.0}, "damping": 0.05,
                   "probes": [[0.0, 5.5]]}],
    })  # fmt: skip


@pytest.mark.parametrize("shape", ["rect", "cyl"])
def test_time_domain_reproduces_the_coupled_rao(shape):
    """supply80 with a slack oil tank (20 × 12 m box or R 6 m cylinder at 30 %, 5 % sloshing
    damping), all six DOFs free, 0.5 m regular beam waves at eight frequencies 0.45–1.26 rad/s
    spanning the coupled roll (0.62) and first sloshing (0.76) resonances: the steady-state
    amplitudes of sway, heave and roll, of the free surface at a wall probe and of the base
    shear equal the frequency-domain solution of `slosh rao` within 3 % (the mean drift and its
    slow sway trend are fitted away)."""
    geom = GEOMETRIES[shape]
    ws = np.array([0.45, 0.55, 0.62, 0.70, 0.76, 0.85, 1.0, 1.26])
    r = rao_case(_wave_case(geom, 8.0, 10.0), omega=ws)
    j = int(np.argmin(np.abs(r.heading - math.pi / 2)))
    worst = 0.0
    for i, w in enumerate(ws):
        out = simulate_coupled(_wave_case(geom, 2 * math.pi / w, 400.0))
        t = out["time"]
        sel = t > 200.0
        pairs = [(out["eta"][sel, d], r.coupled[i, j, d]) for d in (1, 2, 3)]
        tk = out["tanks"]["c"]
        pairs += [(tk["probe_elevation"][sel, 0], r.tanks["c"]["probe_elevation"][i, j, 0]),
                  (tk["base_shear"][sel, 1], r.tanks["c"]["base_shear"][i, j, 1])]  # fmt: skip
        for y, ref in pairs:
            err = abs(_fit(t[sel], y, w) / (0.5 * abs(ref)) - 1)
            worst = max(worst, err)
            assert err < 0.03, (w, err)
    assert worst > 0.0


def test_rao_command_json_and_files(tmp_path, capsys):
    """`slosh rao --json`: frequencies, headings, amplitude and phase per DOF for the coupled and
    the frozen liquid, natural frequencies with the dominant DOF, and the case sea state's
    statistics; the HDF5 file and the plots are written; a case without a vessel exits 2."""
    case = tmp_path / "c.yaml"
    case.write_text("""\
name: rj
vessel: {database: supply80}
environment:
  waves: {spectrum: jonswap, hs: 2.0, tp: 9.0, direction_deg: 90}
tanks:
  - name: cargo
    geometry: {type: rectangular, length: 20.0, width: 12.0, height: 8.0}
    fill: 0.3
    liquid: {density: 820.0}
    position: [0.0, 0.0, 1.5]
    mesh: {size: 1.5}
""")
    assert main(["rao", str(case), "-o", str(tmp_path / "o"), "--json", "-n", "40"]) == 0
    data = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert len(data["omega"]) == 40 and data["headings_deg"] == [pytest.approx(90.0)]
    roll = np.array(data["rao"]["coupled"]["roll"]["amplitude"])[:, 0]
    frozen = np.array(data["rao"]["frozen"]["roll"]["amplitude"])[:, 0]
    assert roll.max() < frozen.max()  # the slack tank damps the roll peak (anti-roll tank)
    kinds = {q["dominant"] for q in data["natural_frequencies"]}
    assert "roll" in kinds and any(k.startswith("sloshing") for k in kinds)
    roll_st = data["statistics"]["coupled"]["roll"]
    assert (
        roll_st["significant_double_amplitude"]
        == pytest.approx(2 * roll_st["significant_amplitude"])
        and roll_st["significant_amplitude"] > 0
    )
    assert roll_st["mpm_3h"] > roll_st["mpm_duration"] > 0 and data["statistics"]["duration_s"]
    cargo = data["statistics"]["tanks"]["cargo"]
    assert cargo["overturning_moment"]["unit"] == "N m"
    assert len(cargo["overturning_moment"]["significant_amplitude"]) == 2
    assert all(q["period"] < 1e4 for q in data["natural_frequencies"])  # no rigid pseudo-mode
    assert isinstance(data["warnings"], list)
    assert (tmp_path / "o" / "rj_rao.h5").exists() and (tmp_path / "o" / "rj_rao.png").exists()
    bad = tmp_path / "b.yaml"
    bad.write_text("name: b\ntanks:\n  - {name: t, geometry: {type: rectangular, length: 1, "
                   "width: 1, height: 1}}\n")  # fmt: skip
    assert main(["rao", str(bad), "-o", str(tmp_path / "o")]) == 2
    assert "needs a 'vessel:'" in capsys.readouterr().err


def _mechanical_rect(W, h, m_l, omega, count=400):
    """Sway added mass of a rectangular tank, the equivalent mechanical model with every mode
    (Graham & Rodriguez 1952; Ibrahim 2005 §6.2): A(ω) = m0 + Σ m_n ω_n²/(ω_n² − ω²)."""
    n = np.arange(1, count + 1)
    k = (2 * n - 1) * np.pi / W
    m_n = m_l * 8 * np.tanh(k * h) / ((2 * n - 1) ** 3 * np.pi**3 * h / W)
    w2 = G * k * np.tanh(k * h)
    return m_l - m_n.sum() + np.sum(m_n * w2 / (w2 - omega**2)), m_n, np.sqrt(w2)


@pytest.mark.parametrize("modes", [1, "band"], ids=["modes=1", "omega_max"])
def test_reduced_tank_model_keeps_the_whole_mass_and_the_first_mode(modes):
    """``tanks[i].modes``: the reduced model (the lowest sloshing mode kept, by count or by a
    frequency band) with the static residual of the dropped modes has the tank's whole liquid
    mass at ω → 0 (to 1e-6: without the residual it would lack the dropped modes' sloshing
    masses, 2 % here) and, below the second mode, the sway coefficient of the mechanical model
    with every mode (Graham–Rodriguez) within 1 %."""
    A_ref, m_n, w_n = _mechanical_rect(W_T, D_T, M_LIQ, 0.0)
    spec = 1 if modes == 1 else {"omega_max": 1.2 * w_n[0]}
    tank = {"name": "t", "geometry": {"type": "rectangular", "length": LX_T, "width": W_T,
            "height": H_T}, "fill": D_T / H_T, "liquid": {"density": RHO},
            "mesh": {"size": W_T / 30}, "modes": spec}  # fmt: skip
    setup = build_coupled(_held_ship_with(tank))
    mm = setup.runs[0].steppers[0].model
    assert int((~mm.zero).sum()) == 1
    w = np.array([1e-4, 0.5 * w_n[0], 0.8 * w_n[0]])
    A = tank_coefficients([TankResponse(setup.runs[0], G)], w)["A_T"][:, 1, 1]
    assert A[0] == pytest.approx(M_LIQ, rel=1e-6)
    assert M_LIQ - m_n[0] - (M_LIQ - m_n.sum()) > 0.015 * M_LIQ  # what the residual carries
    for wi, Ai in zip(w[1:], A[1:], strict=True):
        assert Ai == pytest.approx(_mechanical_rect(W_T, D_T, M_LIQ, wi)[0], rel=0.01)


def test_reduced_model_with_every_mode_is_the_full_model():
    """Consistency: ``modes`` at least the number of free-surface modes is the full model (the
    same arrays), and dropping modes changes only the projections' q part by the residual."""
    from slosh_cli.tank.modal import select_modes, truncate

    tank = {"name": "t", "geometry": {"type": "rectangular", "length": LX_T, "width": W_T,
            "height": H_T}, "fill": D_T / H_T, "liquid": {"density": RHO},
            "mesh": {"size": W_T / 20}}  # fmt: skip
    setup = build_coupled(_held_ship_with(tank))
    mm = setup.runs[0].steppers[0].model
    assert truncate(mm, select_modes(mm, count=mm.n_modes + 5)) is mm
    red = truncate(mm, select_modes(mm, count=3))
    assert red.n_modes == 3 + int(mm.zero.sum())
    P, R = mm.ops[("load", 0)], red.ops[("load", 0)]
    np.testing.assert_array_equal(R.eta, P.eta[:, : red.n_modes])
    drop = np.arange(red.n_modes, mm.n_modes)
    resid = P.eta[:, drop] @ (mm.gamma[drop] / mm.omega2[drop][:, None])
    base = P.q if P.q is not None else 0.0
    np.testing.assert_allclose(R.q, base + resid, rtol=1e-12, atol=1e-12 * np.abs(resid).max())
    with pytest.raises(ValueError, match="at least one"):
        select_modes(mm, count=0)


def test_a_ship_without_tanks_has_rao_with_no_tank_coefficients():
    """`slosh rao` of a ship alone (supply80 in the JONSWAP sea of cases/): no tank
    coefficients, and the coupled RAOs are the frozen-liquid ones (there is no liquid); it once
    failed building the empty tank sum."""
    import slosh_cli

    case = slosh_cli.load_case(Path(__file__).parents[2] / "cases" / "supply80_jonswap.yaml")
    res = slosh_cli.rao(case, n_omega=12)
    assert res.tanks == {}
    assert np.all(res.coefficients["A_T"] == 0.0) and np.all(res.coefficients["C_T"] == 0.0)
    np.testing.assert_allclose(res.coupled, res.frozen, rtol=1e-12, atol=0.0)
    assert np.abs(res.coupled[:, :, 3]).max() > 0.0  # it rolls


def test_a_closed_full_tank_has_rao_without_a_free_surface():
    """`slosh rao` of supply80 with a closed full tank (no free surface: the direct solver): the
    tank's outputs lack only ``free_surface_max``; it once failed on the empty free surface.
    Its heave RAO is the frozen ship's (a full tank moves with the ship in translation)."""
    case = validate(Case, {
        "name": "full", "simulation": {"duration": 10.0, "dt": 0.05},
        "vessel": {"database": "supply80"},
        "tanks": [{"name": "c", "geometry": {"type": "cylinder", "radius": 3.0, "height": 2.0},
                   "fill": 1.0, "position": [0.0, 0.0, 2.0]}],
        "environment": {"waves": {"spectrum": "regular", "amplitude": 0.5, "period": 8.0,
                                  "direction_deg": 90}},
    })  # fmt: skip
    res = rao_case(case, omega=np.array([0.5, 0.8]))
    assert "free_surface_max" not in res.tanks["c"] and "base_shear" in res.tanks["c"]
    np.testing.assert_allclose(np.abs(res.coupled[:, :, 2]), np.abs(res.frozen[:, :, 2]),
                               rtol=1e-6)  # fmt: skip


TWO_TANKS = Path(__file__).resolve().parents[2] / "cases" / "supply80_two_tanks.yaml"


def test_consistency_the_frequency_batches_change_no_result():
    """`slosh rao` takes its frequencies in batches (every product and solve of a batch at once).
    Three headings, a modal tank (probes, wall probes), a closed full tank (the static solve)
    and a compressible one (a sparse solve per frequency): batches of 1, 4 and the default give
    the same RAOs, tank outputs and coefficients to round-off, also across a batch boundary."""
    case = validate(Case, {
        "name": "batches", "simulation": {"duration": 10.0, "dt": 0.05},
        "vessel": {"database": "supply80"},
        "tanks": [
            {"name": "slack", "geometry": {"type": "rectangular", "length": 8.0, "width": 6.0,
                                           "height": 4.0},
             "fill": 0.4, "position": [-14.0, 0.0, 2.0], "mesh": {"size": 1.0},
             "probes": [[0.0, 2.5]], "wall_probes": [[0.0, 3.0, 0.5]]},
            {"name": "full", "geometry": {"type": "cylinder", "radius": 2.0, "height": 2.0},
             "fill": 1.0, "position": [0.0, 0.0, 2.0], "mesh": {"size": 0.8}},
            {"name": "acoustic", "geometry": {"type": "rectangular", "length": 4.0,
                                              "width": 4.0, "height": 3.0},
             "fill": 0.5, "position": [12.0, 0.0, 2.0], "liquid": {"sound_speed": 200.0},
             "mesh": {"size": 1.0}},
        ],
    })  # fmt: skip
    setup = build_coupled(case)
    w = np.linspace(0.3, 2.4, 9)  # past the database's 2 rad/s: the held coefficients
    hs = np.radians([30.0, 90.0, 150.0])
    ref = coupled_raos(setup, w, hs, natural=False)
    assert set(ref.tanks["slack"]) >= {"probe_elevation", "wall_probe_pressure",
                                       "free_surface_max"}  # fmt: skip
    assert "free_surface_max" not in ref.tanks["full"]
    for block in (1, 4):
        res = coupled_raos(setup, w, hs, natural=False, block=block)
        for a, b in ((res.coupled, ref.coupled), (res.frozen, ref.frozen),
                     (res.coefficients["H"], ref.coefficients["H"])):  # fmt: skip
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12 * np.abs(b).max())
        for name, outs in ref.tanks.items():
            assert set(res.tanks[name]) == set(outs)
            for k, v in outs.items():
                np.testing.assert_allclose(
                    res.tanks[name][k],
                    v,
                    rtol=1e-12,
                    atol=1e-12 * np.abs(v).max(),
                    err_msg=f"{name}/{k}",
                )


def _flat(st, prefix=""):
    out = {}
    for k, v in st.items():
        if isinstance(v, dict):
            out.update(_flat(v, f"{prefix}{k}/"))
        elif isinstance(v, np.ndarray):
            out[prefix + k] = v
    return out


def test_two_tank_statistics_do_not_depend_on_the_frequency_grid():
    """The case supply80_two_tanks (a deep centre tank of oil, a shallow wing tank of water,
    each with its viscous damping): every sea-state statistic of the ship and of both tanks
    within 1 % between `-n 200` and `-n 2000`, and converged: within 1 % of the statistics on a
    quadrature grid twice as fine (measured: 0.15 % against four times as fine). On the RAO grid
    with the liquid inviscid the wing tank's probe 4σ was 2.44 / 2.75 / 2.61 / 2.62 m and its
    overturning moment about y 0.31 / 0.54 / 0.94 / 0.55 MN m at -n 100 / 200 / 400 / 1000
    (issue 22)."""
    from slosh_cli.config import load_case

    case = load_case(TWO_TANKS)
    a = _flat(rao_case(case, n_omega=200).statistics)
    b = _flat(rao_case(case, n_omega=2000).statistics)
    c = _flat(rao_case(case, n_omega=50, refine=2.0).statistics)
    assert "tanks/wing/probe_elevation/significant_double_amplitude" in a
    for k, v in a.items():
        np.testing.assert_allclose(v, b[k], rtol=1e-2, err_msg=k)
        np.testing.assert_allclose(v, c[k], rtol=1e-2, err_msg=k)


def test_range_reaches_a_cylinder_first_mode_above_the_database_with_a_warning():
    """An upright cylinder R = 3 m, 3 m of liquid: first mode √(g ξ/R tanh(ξ h/R)) = 2.38 rad/s,
    above supply80's 2.0 rad/s. The default frequencies reach 1.25 times it with a warning that
    the ship's coefficients are held; an explicit range below it warns that the mode is
    outside; no rigid zero-frequency mode among the natural frequencies."""
    xi = jnp_zeros(1, 1)[0]
    w1 = math.sqrt(G * xi / 3.0 * math.tanh(xi))
    assert w1 > 2.0
    case = validate(Case, {
        "name": "cyl", "vessel": {"database": "supply80"},
        "environment": {"waves": {"spectrum": "jonswap", "hs": 2.0, "tp": 8.0,
                                  "direction_deg": 90}},
        "tanks": [{"name": "cyl", "geometry": {"type": "cylinder", "radius": 3.0,
                                               "height": 6.0}, "fill": 0.5,
                   "position": [0.0, 0.0, 1.0]}]})  # fmt: skip
    res = rao_case(case, n_omega=60)
    assert res.omega[-1] == pytest.approx(1.25 * w1, rel=2e-2)
    assert any("held at their values" in w and "2 rad/s" in w for w in res.warnings), res.warnings
    assert all(q["omega"] > 1e-3 for q in res.natural)
    short = rao_case(case, omega=np.linspace(0.2, 2.0, 30))
    assert any("'cyl'" in w and "outside" in w for w in short.warnings), short.warnings
    assert not any("tanks[0].damping" in w for w in res.warnings)
    inviscid = case.model_copy(deep=True)
    inviscid.tanks[0].damping = 0.0
    res0 = rao_case(inviscid, omega=np.linspace(0.2, 3.0, 30))
    assert any("tanks[0].damping: 0" in w and "grid" in w for w in res0.warnings), res0.warnings


def test_sloshing_masses_of_a_box_are_graham_rodriguez():
    """slosh_cli.runs.frequency.sloshing_masses, which sets how far the default range reaches:
    the sway sloshing masses of the first two transverse modes of the box of
    test_sway_added_mass… against m_n = m_l 8 tanh(k_n h) / ((2n − 1)³ π³ h / W) at
    ω_n² = g k_n tanh k_n h, k_n = (2n − 1)π/W (Graham & Rodriguez 1952), within 2 %."""
    geom = {"type": "rectangular", "length": LX_T, "width": W_T, "height": H_T}
    tank = {"name": "t", "geometry": geom, "fill": D_T / H_T, "liquid": {"density": RHO},
            "mesh": {"size": W_T / 30}}  # fmt: skip
    run = build_coupled(_held_ship_with(tank)).runs[0]
    sway = sorted((w, m[1]) for w, m in sloshing_masses(run) if m[1] > 1e-3 * M_LIQ)
    for n, (w, m) in zip((1, 2), sway[:2], strict=True):
        k = (2 * n - 1) * np.pi / W_T
        assert w == pytest.approx(math.sqrt(G * k * math.tanh(k * D_T)), rel=1e-2)
        ref = M_LIQ * 8 * math.tanh(k * D_T) / ((2 * n - 1) ** 3 * np.pi**3 * D_T / W_T)
        assert m == pytest.approx(ref, rel=2e-2), n


def test_rao_console_table_names_its_statistics_and_lists_every_tank(tmp_path, capsys):
    """`slosh rao` without --json prints the ship's and every tank's statistics with 2σ, the
    double amplitude 4σ, T_z and the MPM over the case's duration (labelled with it) and 3 h."""
    case = tmp_path / "c.yaml"
    case.write_text("""\
name: rt
simulation: {duration: 600.0}
vessel: {database: supply80}
environment:
  waves: {spectrum: jonswap, hs: 2.0, tp: 9.0, direction_deg: 90}
tanks:
  - name: cargo
    geometry: {type: rectangular, length: 20.0, width: 12.0, height: 8.0}
    fill: 0.3
    position: [0.0, 0.0, 1.5]
    mesh: {size: 1.5}
    probes: [[0.0, 5.9]]
""")
    assert main(["rao", str(case), "-o", str(tmp_path / "o"), "-n", "20"]) == 0
    err = capsys.readouterr().err
    for text in (
        "signif. ampl. 2σ",
        "double ampl. 4σ",
        "T_z (s)",
        "MPM 600 s",
        "MPM 3 h",
        "probe_elevation",
        "overturning_moment",
        "cargo",
        "% of the sea's m0",
    ):
        assert text in err, text
