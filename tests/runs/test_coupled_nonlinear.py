"""Coupled runs of a ship with a nonlinear tank (slosh_cli.runs.coupled
simulate_coupled_nonlinear) against the frequency-domain solution of `slosh rao` with the
linear FE tank at small amplitude, the result file of such a run, and the paper's baseline
storm with the nonlinear tank through its wave breaking (docs/nonlinear.md §12)."""

from __future__ import annotations

import math
from pathlib import Path

import h5py
import numpy as np
import pytest

import slosh_cli
from slosh_cli.cli import main
from slosh_cli.config import Case, validate
from slosh_cli.runs.coupled import simulate_coupled
from slosh_cli.runs.frequency import rao_case

AMP = 0.05  # wave amplitude [m]: ζ/h ≲ 0.01 in the tank
CASES = Path(__file__).resolve().parents[2] / "cases"


def _fit(t, y, w):
    """Amplitude of the ω-component of y(t) by least squares (mean and a slow quadratic trend
    fitted away: the mean drift moves the unrestrained sway)."""
    tc = t - t.mean()
    A = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t), tc, tc * tc])
    c, *_ = np.linalg.lstsq(A, y, rcond=None)
    return math.hypot(c[0], c[1])


def _case(model, period, duration, dt=0.05, **tank):
    t = {"name": "c", "geometry": {"type": "rectangular", "length": 20.0, "width": 12.0,
         "height": 8.0}, "fill": 0.3, "liquid": {"density": 820.0}, "position": [0, 0, 1.5],
         "model": model, **tank}  # fmt: skip
    return validate(Case, {
        "name": "r", "simulation": {"duration": duration, "dt": dt},
        "vessel": {"database": "supply80", "wave_loads": "initial_heading"},
        "environment": {"waves": {"spectrum": "regular", "amplitude": AMP, "period": period,
                                  "direction_deg": 90.0}},
        "tanks": [{**t, "probes": [[0.0, 5.5]],
                   "wall_probes": [[0.0, 6.0, 1.0], [0.0, -6.0, 2.0]]}],
    })  # fmt: skip


@pytest.mark.slow
def test_small_amplitude_coupled_run_reproduces_slosh_rao():
    """supply80 with a slack 20 × 12 m oil tank at 30 %, all six DOFs free, 5 cm regular beam
    waves at 0.45 and 0.55 rad/s (below the coupled roll 0.62 and the first sloshing mode 0.76),
    the tank nonlinear (24 transverse modes, Δt = 0.025 s): the steady-state amplitudes of
    sway, heave, roll, the free surface at a wall probe, the base shear and the dynamic
    pressure at two wall probes (both walls, below the surface: the compiled Bernoulli rows
    with the ship's accelerations in tank axes) equal `slosh rao`'s with the linear FE tank
    (mesh 0.5 m) within 1 % (measured ≤ 0.3 %; ≈ 60 s)."""
    ws = np.array([0.45, 0.55])
    r = rao_case(_case("linear", 8.0, 10.0, mesh={"size": 0.5}), omega=ws)
    j = int(np.argmin(np.abs(r.heading - math.pi / 2)))
    for i, w in enumerate(ws):
        out = simulate_coupled(_case("nonlinear", 2 * math.pi / w, 600.0, dt=0.025,
                                     nonlinear={"transverse": 24}))  # fmt: skip
        t = out["time"]
        sel = t > 200.0
        pairs = [(out["eta"][sel, d], r.coupled[i, j, d]) for d in (1, 2, 3)]
        tk = out["tanks"]["c"]
        pairs += [(tk["probe_elevation"][sel, 0], r.tanks["c"]["probe_elevation"][i, j, 0]),
                  (tk["base_shear"][sel, 1], r.tanks["c"]["base_shear"][i, j, 1])]  # fmt: skip
        pairs += [(tk["wall_probe_pressure"][sel, k], r.tanks["c"]["wall_probe_pressure"][i, j, k])
                  for k in (0, 1)]  # fmt: skip
        for k, (y, ref) in enumerate(pairs):
            err = abs(_fit(t[sel], y, w) / (AMP * abs(ref)) - 1)
            assert err < 0.01, (w, k, err)


def test_coupled_run_file_has_the_tank_group_and_the_verdict(tmp_path):
    """`slosh run` of a ship with a nonlinear tank: the vessel and coupling groups, the tank's
    histories (probe elevation, base shear, overturning moment, wall loads, load on the vessel,
    mode amplitudes, validity measures), the free-surface field at its own interval, the
    verdict attributes and the frozen-liquid reference (≈ 20 s)."""
    case = _case("nonlinear", 8.0, 20.0)
    path = slosh_cli.run(case, tmp_path / "c.h5")
    with h5py.File(path) as f:
        g = f["tanks/c"]
        for k in (
            "probe_elevation",
            "base_shear",
            "overturning_moment",
            "wall_loads",
            "load_on_vessel",
            "mode_amplitudes",
            "validity_measures",
            "free_surface_elevation",
            "field_time",
            "mode_pq",
            "wall_probe_pressure",
            "wall_probe_pressure_total",
            "wall_pressure",
        ):
            assert k in g, k
        assert g["wall_probe_pressure"].shape == (401, 2)
        assert g["wall_pressure"].shape[0] == g["field_time"].shape[0]
        assert g.attrs["validity_stop"] == "none"
        assert f["coupling"].attrs["kernel_loop"] == "compiled"
        assert "vessel_uncoupled/eta" in f
        assert f["vessel/eta"].shape[0] == f["time"].shape[0] == 401


@pytest.mark.slow
def test_baseline_storm_with_the_nonlinear_tank_runs_through_its_breaking(tmp_path):
    """`slosh run` of the paper's baseline coupled case (cases/supply80_coupled_tank.yaml) with
    ``tanks[0].model: nonlinear``, its first 300 s: the transverse wave passes the breaking
    onset at t ≈ 216 s (where the inviscid model stopped at 249.5 s, docs/nonlinear.md §11); the
    run ends with exit 0, the breaking warning with its first time in the file's warnings, the
    tank's attributes say the results depend on the breaking model, and no stop (≈ 3 min)."""
    text = (CASES / "supply80_coupled_tank.yaml").read_text()
    text = text.replace("duration: 600.0", "duration: 300.0")
    text = text.replace("    fill: 0.5\n", "    fill: 0.5\n    model: nonlinear\n")
    assert "model: nonlinear" in text and "duration: 300.0" in text
    path = tmp_path / "storm.yaml"
    path.write_text(text)
    assert main(["run", str(path), "-o", str(tmp_path / "out"), "-q"]) == 0
    (h5,) = (tmp_path / "out").glob("*.h5")
    with h5py.File(h5) as f:
        assert float(f["time"][-1]) == pytest.approx(300.0)
        warns = [w.decode() if isinstance(w, bytes) else str(w) for w in f.attrs["warnings"]]
        hit = [w for w in warns if "wave breaking modelled from t = " in w]
        assert hit and "the results depend on the breaking model" in hit[0], warns
        g = f["tanks/cargo"]
        assert g.attrs["breaking_active"] and g.attrs["results_depend_on_breaking_model"]
        assert 200.0 < g.attrs["breaking_first_time_s"] < 250.0
        assert g.attrs["validity_stop"] == "none"
        assert g.attrs["breaking_max_slope"] > math.tan(math.radians(30.0))


def _free_decay_case(model, duration, **tank):
    """supply80 in calm water with the 20 × 12 m oil tank at 30 %, its (0, 1) mode — the
    second of the box — at 2.4 cm (ζ/h = 0.01) at t = 0."""
    t = {"name": "c", "geometry": {"type": "rectangular", "length": 20.0, "width": 12.0,
         "height": 8.0}, "fill": 0.3, "liquid": {"density": 820.0}, "position": [0, 0, 1.5],
         "model": model, "damping": 0.0, "initial": {"mode": 2, "amplitude": 0.024},
         "probes": [[0.0, 5.5], [0.0, -5.5]], **tank}  # fmt: skip
    return validate(Case, {"name": "fd", "simulation": {"duration": duration, "dt": 0.025},
                           "vessel": {"database": "supply80"}, "tanks": [t]})  # fmt: skip


@pytest.mark.slow
def test_coupled_free_decay_at_small_amplitude_is_the_linear_coupled_run():
    """Consistency: the tank's (0, 1) mode released in calm water (tanks[0].initial) with the
    ship free, 12 s (≈ 2.3 sloshing periods, and the roll it drives): the nonlinear tank's odd
    probe elevation and the ship's roll equal the linear FE tank's (mesh 0.5 m) within 2 % of
    their peaks (the FE mode's sign from its start; over 40 s the FE model's own frequency
    error, ≈ 0.07 %, runs the difference up to 3.4 %)."""
    runs = {}
    for model, extra in (("linear", {"mesh": {"size": 0.5}}),
                         ("nonlinear", {"nonlinear": {"transverse": 24}})):  # fmt: skip
        runs[model] = simulate_coupled(_free_decay_case(model, 12.0, **extra))
    odd = lambda p: 0.5 * (p[:, 0] - p[:, 1])  # noqa: E731
    a, b = runs["linear"], runs["nonlinear"]
    x, y = odd(a["tanks"]["c"]["probe_elevation"]), odd(b["tanks"]["c"]["probe_elevation"])
    s = np.sign(x[0] * y[0])
    assert abs(y[0]) > 0.02
    err = np.max(np.abs(s * x - y)) / np.max(np.abs(y))
    assert err < 0.02, err
    roll_a, roll_b = s * a["eta"][:, 3], b["eta"][:, 3]
    assert np.max(np.abs(roll_b)) > 1e-4  # the sloshing drives the ship
    err = np.max(np.abs(roll_a - roll_b)) / np.max(np.abs(roll_b))
    assert err < 0.02, err


# --------------------------------------------------------------------------- mixed tanks
def _mixed(box_model="nonlinear", reverse=False, duration=2.0, dt=0.005, y0=0.005, **cyl_keys):
    """A lumped ship in sway and roll carrying a 0.2 × 1 × 1 m box at 50 % (``box_model``;
    nonlinear: 24 transverse modes, linear: its FE model at mesh W/30; undamped) and a linear
    upright cylinder of water (r = 0.3 m, 0.4 m deep), started ``y0`` [m] off in sway at rest;
    ``reverse``: the cylinder listed first; ``cyl_keys``: more keys of the cylinder."""
    mass = np.diag([1e5] * 6)
    stiff = np.zeros((6, 6))
    mass[1, 1], stiff[1, 1] = 150.0, 150.0 * (2 * math.pi / 1.6) ** 2
    mass[3, 3], stiff[3, 3] = 30.0, 900.0
    vessel = {
        "type": "lumped",
        "mass": mass.tolist(),
        "stiffness": stiff.tolist(),
        "dofs": ["sway", "roll"],
        "coriolis": False,
        "initial": {"eta": [0, y0, 0, 0, 0, 0]},
    }
    box = {"name": "box", "model": box_model, "geometry": {"type": "rectangular", "length": 0.2,
           "width": 1.0, "height": 1.0}, "fill": 0.5, "position": [-0.3, 0, 0.2], "damping": 0.0,
           "probes": [[0.0, 0.45], [0.0, -0.45]]}  # fmt: skip
    if box_model == "nonlinear":
        box["nonlinear"] = {"transverse": 24, "breaking": {"enabled": False}}
    else:
        box["mesh"] = {"size": 1.0 / 30}
    cyl = {"name": "cyl", "geometry": {"type": "cylinder", "radius": 0.3, "height": 0.8},
           "fill": 0.5, "position": [0.5, 0, 0.2], "probes": [[0.0, 0.25]], **cyl_keys}  # fmt: skip
    tanks = [cyl, box] if reverse else [box, cyl]
    return validate(Case, {"name": "mix", "simulation": {"duration": duration, "dt": dt},
                           "vessel": vessel, "tanks": tanks})  # fmt: skip


def _mixed_histories(out) -> dict:
    """Ship sway and roll, the box's first-order elevation at ±0.45 W (antisymmetric part) and
    sway base shear, the cylinder's probe elevation and sway base shear."""
    b, c = out["tanks"]["box"], out["tanks"]["cyl"]
    return {
        "sway": out["eta"][:, 1],
        "roll": out["eta"][:, 3],
        "box_elevation": 0.5 * (b["probe_elevation"][:, 0] - b["probe_elevation"][:, 1]),
        "box_base_shear": b["base_shear"][:, 1],
        "cyl_elevation": c["probe_elevation"][:, 0],
        "cyl_base_shear": c["base_shear"][:, 1],
    }


def test_consistency_mixed_tanks_small_amplitude_against_the_all_linear_case():
    """ζ/h ≈ 0.01 (the ship released 5 mm off in sway, 2 s ≈ 1.7 sloshing periods, Δt = 5 ms):
    the nonlinear box + linear cylinder mix (the cylinder's closure added to the nonlinear
    step's 6 × 6 system) equals the all-linear case (the box's FE model, mesh W/30) within
    0.5 % of each history's peak — ship sway and roll, both tanks' elevation and base shear
    (measured ≤ 0.37 %, the FE mesh error of the box: 0.7 % at W/20). Dropping the linear
    tank's closure from the step puts the histories 95–210 % off, counting it twice 30–80 %."""
    mix = simulate_coupled(_mixed("nonlinear"))
    lin = simulate_coupled(_mixed("linear"))
    assert mix["attrs"]["kernel_loop"] == "compiled" and "kernel_loop" not in lin["attrs"]
    a, b = _mixed_histories(mix), _mixed_histories(lin)
    assert 0.005 < np.max(np.abs(mix["tanks"]["box"]["probe_elevation"])) / 0.5 < 0.015
    for k, ref in b.items():
        assert np.max(np.abs(a[k] - ref)) < 0.005 * np.max(np.abs(ref)), k


def test_the_order_of_the_tanks_does_not_change_a_mixed_run():
    """The same mix with the nonlinear tank first and with the linear tank first: the vessel
    rows and each tank's rows (by name) agree to round-off (1e-12 of their peaks)."""
    a = simulate_coupled(_mixed(duration=0.5))
    b = simulate_coupled(_mixed(reverse=True, duration=0.5))
    for k in ("eta", "nu", "nu_dot", "tau_tanks"):
        assert np.max(np.abs(a[k] - b[k])) <= 1e-12 * np.max(np.abs(a[k])), k
    for name in ("box", "cyl"):
        assert set(a["tanks"][name]) == set(b["tanks"][name])
        for k, v in a["tanks"][name].items():
            scale = max(np.max(np.abs(v)), 1e-300) if np.size(v) else 1.0
            assert np.max(np.abs(v - b["tanks"][name][k]), initial=0.0) <= 1e-12 * scale, (name, k)


def test_a_mix_with_a_directly_solved_linear_tank_takes_the_numpy_loop():
    """A compressible linear cylinder (solved directly, not packed for the compiled loop) in a
    mix: the run takes the numpy reference by itself, says so, and the tank acts on the ship."""
    out = simulate_coupled(_mixed(duration=0.1, liquid={"sound_speed": 1500.0}))
    assert out["setup"].runs[0].solver == "direct"
    assert out["attrs"]["kernel_loop"] == "numpy"
    assert np.max(np.abs(out["tanks"]["cyl"]["base_shear"][:, 1])) > 1.0
    assert np.all(np.isfinite(out["eta"]))


MIXED = CASES / "supply80_mixed_tanks.yaml"


def test_the_mixed_example_writes_both_kinds_of_tank_group(tmp_path):
    """`slosh run` of cases/supply80_mixed_tanks.yaml (its first 10 s): exit 0; the linear
    cylinder's group has the rows of a coupled linear run (probe elevation, base shear, wall
    loads, load on the vessel, free-surface and wall-pressure fields, its statics), the
    nonlinear tank's group its own (mode amplitudes, validity measures, the verdict); the mass
    bookkeeping counts both liquids; the loop is the compiled one, said in /coupling."""
    text = MIXED.read_text().replace("duration: 600.0", "duration: 10.0")
    text = text.replace("environment:", "outputs: {plots: false}\nenvironment:")
    path = tmp_path / "mixed.yaml"
    path.write_text(text)
    assert main(["check", str(path)]) == 0
    assert main(["run", str(path), "-o", str(tmp_path / "out"), "-q"]) == 0
    (h5,) = (tmp_path / "out").glob("*.h5")
    with h5py.File(h5) as f:
        n = f["time"].shape[0]
        assert n == 501 and f.attrs["status"] == "complete"
        w = f["tanks/fresh_water"]
        for k in ("probe_elevation", "base_shear", "wall_loads", "load_on_vessel"):
            assert w[k].shape[0] == n, k
        for k in ("free_surface_elevation", "wall_pressure", "field_time", "free_surface_xy"):
            assert k in w, k
        assert w.attrs["solver"] == "modal" and "linear_validity_band" in w.attrs
        c = f["tanks/cargo"]
        for k in ("mode_amplitudes", "validity_measures", "free_surface_elevation"):
            assert k in c, k
        assert c.attrs["solver"] == "nonlinear" and c.attrs["validity_stop"] == "none"
        g = f["coupling"].attrs
        m_cargo = 820.0 * 50 * 12 * 4.0
        m_fw = 1000.0 * math.pi * 2.5**2 * 2.0
        assert g["mass_liquid_mass_kg"] == pytest.approx(m_cargo + m_fw, rel=1e-6)
        assert g["kernel_loop"] == "compiled"
        assert np.max(np.abs(w["base_shear"][:, 1])) > 0
        assert "vessel_uncoupled/eta" in f


MIX_BAD = [
    ("position: [-31.0, 0.0, 1.5]", "position: [20.0, 0.0, 1.5]",
     ["tanks[1].position", "overlaps", "'cargo'"]),
    ("simulation: {duration: 600.0, dt: 0.02, seed: 1}",
     "simulation: {duration: 600.0, dt: 0.02, seed: 1, coupled: false}",
     ["simulation.coupled: false with a mix of linear and nonlinear tanks is not yet supported"]),
]  # fmt: skip


@pytest.mark.parametrize("old, new, words", MIX_BAD, ids=["overlap", "uncoupled"])
def test_bad_mixed_cases_exit_2_through_check_and_run(tmp_path, capsys, old, new, words):
    """The mixed example with its linear cylinder moved into the nonlinear tank, or uncoupled:
    `slosh check` and `slosh run` both exit 2 with the message, no traceback, no result
    file."""
    text = MIXED.read_text()
    assert old in text
    path = tmp_path / "bad.yaml"
    path.write_text(text.replace(old, new))
    for argv in (["check", str(path)], ["run", str(path), "-o", str(tmp_path / "o"), "-q"]):
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert "Traceback" not in err
        for w in words:
            assert w in err, (argv[0], w, err)
    assert not (tmp_path / "o").exists() or not list((tmp_path / "o").glob("*.h5"))


# --------------------------------------------------------------------------- DP
DP_SIMPLE = {"enabled": True, "max_force": [3.0e5, 1.2e5, 9.7e6]}


@pytest.mark.slow
def test_dp_with_a_nonlinear_tank_at_small_amplitude_is_dp_with_the_linear_tank():
    """Consistency with the linear model under DP: supply80 holding station (the simple
    thrusters) in 5 cm beam waves at 0.55 rad/s with the 20 × 12 m oil tank at 30 %: the steady
    amplitudes of sway, roll, the wall probe's elevation, the base shear and the sway thrust of
    the nonlinear tank (24 modes, the compiled nonlinear loop with the controller) equal the
    linear FE tank's (mesh 0.5 m, the vessel kernel's DP loop) within 1 %; the run carries the
    DP histories."""
    w = 0.55
    amps = {}
    for model, extra in (("linear", {"mesh": {"size": 0.5}}),
                         ("nonlinear", {"nonlinear": {"transverse": 24}})):  # fmt: skip
        case = _case(model, 2 * math.pi / w, 300.0, **extra)
        case = validate(Case, {**case.model_dump(exclude_unset=True), "thrusters": DP_SIMPLE})
        out = simulate_coupled(case)
        t = out["time"]
        sel = t > 120.0
        tk = out["tanks"]["c"]
        series = [out["eta"][:, 1], out["eta"][:, 3], tk["probe_elevation"][:, 0],
                  tk["base_shear"][:, 1], out["tau_thrust"][:, 1]]  # fmt: skip
        amps[model] = np.array([_fit(t[sel], y[sel], w) for y in series])
        assert out["tau_thrust"].shape[0] == t.size
        assert out["attrs"].get("kernel_loop", "compiled") == "compiled"
    assert amps["linear"][4] > 0  # the thrusters act
    err = np.abs(amps["nonlinear"] / amps["linear"] - 1)
    assert np.all(err < 0.01), err


def test_the_mixed_example_under_dp_runs(tmp_path, capsys):
    """The mixed example with DP (the refusal is gone): `slosh check` and a 4-s `slosh run`
    (no plots: the other `slosh run` tests of this file draw them) exit 0, the file has
    the thrusters' histories, both kinds of tank group and the DP-sloshing screening of each (on
    the case's linear copy); the compiled nonlinear loop ran it."""
    text = (
        MIXED.read_text()
        .replace(
            "environment:",
            "thrusters: {enabled: true, max_force: [3.0e5, 1.2e5, 9.7e6]}\n"
            "outputs: {plots: false}\nenvironment:",
        )
        .replace("simulation: {duration: 600.0,", "simulation: {duration: 4.0,")
    )
    path = tmp_path / "dp.yaml"
    path.write_text(text)
    assert main(["check", str(path)]) == 0
    assert main(["run", str(path), "-o", str(tmp_path / "o"), "-q"]) == 0, capsys.readouterr().err
    (h5,) = (tmp_path / "o").glob("*.h5")
    with h5py.File(h5) as f:
        assert "thrusters" in f and f["coupling"].attrs["kernel_loop"] == "compiled"
        assert len([k for k in f["tanks"]]) == 2
        # the DP-sloshing screening ran on the linear copy, for both tanks
        for name in f["tanks"]:
            assert "dp_sloshing_growth_rate" in f[f"tanks/{name}"].attrs, name
