"""Every example case of ``cases/`` (and every hull of ``cases/hulls/``) is loaded, validated and
— unless listed below with the reason — run through the library, and its result is checked
against an analytic or published value, or a physical sanity range.

The case files are found by glob: a new example is picked up without editing this module. What a
case is run as follows from its content (:func:`kind`): natural modes (tanks without a motion),
a tank run (tanks with a ``motion:`` or ``initial:``), a ship-only run, a DP run, or the coupled
ship–tank problem. A kind or a file that cannot be run is listed in ``NOT_RUN_KINDS`` /
``NOT_RUN`` with its reason.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import h5py
import numpy as np
import pytest
from scipy import signal
from scipy.special import jnp_zeros

from slosh_cli.config import load_case
from slosh_cli.vessel.hydro.schema import load_hull
from tests.tank.analytic import crossing_period, fit, phase_diff, rect_modes, rect_steady

ROOT = Path(__file__).resolve().parents[2]
CASES = ROOT / "cases"
CASE_FILES = sorted(CASES.glob("*.yaml"))
HULL_FILES = sorted((CASES / "hulls").glob("*.yaml"))
G = 9.81  # m/s², the library's default gravity (slosh_cli.fem.assembly)

#: kinds of case that no test can run yet, with the reason (load + validate still apply)
NOT_RUN_KINDS: dict[str, str] = {}
#: single files that are not run here, with the reason
NOT_RUN = {
    "hulls/supply80.yaml": "a ≈1 min BEM run: regenerated and compared with the shipped "
    "database by tests/vessel/hydro/test_database.py (slow)",
    "hulls/supply80_mesh.yaml": "a mesh hull without a closed form: built and compared with the "
    "supply80 database by tests/vessel/hydro/test_mesh_hulls.py (slow)",
}
#: runs of more than ~10 s on the reference machine: marked slow (`make test` runs them, the
#: quick suite does not)
SLOW = {
    "hulls/box_barge.yaml",  # BEM: 2 frequencies x 5 headings, 0.5 m panels
    "paper_rect_sway_near.yaml",  # the paper tank's default mesh, all free-surface modes
    "paper_rect_sway_away.yaml",
}
#: shortened durations [s] of the long example runs (the rest run their own duration)
SHORT = {
    "supply80_jonswap.yaml": 200.0,
    "dp_thrusters_on.yaml": 60.0,
    "dp_thrusters_off.yaml": 60.0,
    "supply80_coupled_tank.yaml": 60.0,
    "supply80_mixed_tanks.yaml": 20.0,  # the numpy loop of a mix: ≈ 3.4 ms per step
}


def kind(case) -> str:
    """What the example is run as: "modes", "tank", "vessel", "dp" or "coupled"."""
    if case.vessel is not None and case.tanks:
        return "coupled"
    if case.vessel is not None:
        return "dp" if case.thrusters is not None and case.thrusters.enabled else "vessel"
    if any(t.motion is not None or getattr(t, "initial", None) is not None for t in case.tanks):
        return "tank"
    return "modes"


def shortened(case, duration: float):
    """A copy of ``case`` with ``simulation.duration`` = ``duration`` [s] (the loaded case is not
    changed)."""
    sim = case.simulation.model_copy(update={"duration": duration})
    return case.model_copy(update={"simulation": sim})


def _rel(path: Path) -> str:
    return path.relative_to(CASES).as_posix()


def _ids(paths):
    return [_rel(p) for p in paths]


def test_the_examples_are_found():
    """The glob sees the shipped examples (a moved folder would silently test nothing)."""
    names = {p.name for p in CASE_FILES}
    assert {"paper_rect_tank.yaml", "supply80_roll_decay.yaml", "dp_thrusters_on.yaml"} <= names
    assert {p.name for p in HULL_FILES} >= {"supply80.yaml", "box_barge.yaml"}
    for name in list(NOT_RUN) + list(SHORT) + list(SLOW):
        assert (CASES / name).is_file(), f"{name}: listed here but not in cases/ (stale entry)"


@pytest.mark.parametrize("path", CASE_FILES, ids=_ids(CASE_FILES))
def test_every_case_loads_and_validates(path):
    """Each case file passes the schema; its kind is one the command line knows, and a case
    that `slosh run` takes resolves its run kind without an input error (files of a table
    motion exist, thrusters have a vessel)."""
    from slosh_cli.models.checks import run_kind

    case = load_case(path)
    assert case.name
    k = kind(case)
    if k == "modes":
        assert case.tanks, "a case without a vessel has tanks"
        return
    assert run_kind(case) == ("tank" if k == "tank" else k)
    if k == "tank":
        from slosh_cli.tank.motion import motion_of

        for i, t in enumerate(case.tanks):
            if t.motion is not None:
                motion_of(t.motion, path.parent, f"tanks[{i}].motion")


@pytest.mark.parametrize("path", HULL_FILES, ids=_ids(HULL_FILES))
def test_every_hull_loads_and_validates(path):
    """Each hull file of ``slosh hydro`` passes its schema (HULL.yaml)."""
    hull, text = load_hull(path)
    assert hull.name and text
    if hull.hull.type != "mesh":  # a mesh hull's dimensions are its file's
        assert hull.hull.draught < hull.hull.depth


# --------------------------------------------------------------------------- runs by kind
def _run_param(paths):
    out = []
    for p in paths:
        marks = [pytest.mark.slow] if _rel(p) in SLOW else []
        if _rel(p) in NOT_RUN:
            marks.append(pytest.mark.skip(reason=NOT_RUN[_rel(p)]))
        out.append(pytest.param(p, marks=marks))
    return out


@pytest.mark.parametrize("path", _run_param(CASE_FILES), ids=_ids(CASE_FILES))
def test_every_case_runs(path, tmp_path):
    """Run the example by its kind and check its result (the per-kind checks below)."""
    case = load_case(path)
    k = kind(case)
    if k in NOT_RUN_KINDS:
        pytest.skip(NOT_RUN_KINDS[k])
    if path.name in SHORT:
        case = shortened(case, SHORT[path.name])
    CHECKS[k](path, case, tmp_path)


@pytest.mark.parametrize("path", _run_param(HULL_FILES), ids=_ids(HULL_FILES))
def test_every_hull_builds(path, tmp_path):
    """A small hull: the BEM database is built and its hydrostatics match the closed form of a
    box barge (∇ = L B T, C33 = ρ g L B, GM = KB + BM − KG with KB = T/2, BM = B²/(12 T);
    inscribed panels of a box are exact, tolerance 1e-6 on ∇ and C33 and 1e-3 m on GM), the heave
    added mass and damping are positive and every coefficient is finite. At the two ends of the
    file's frequency grid only: the checks hold at each frequency alone, and the BEM's cost is
    per frequency (6 → 2: 25 s → 12 s; the BEM against published values: test_hemisphere.py)."""
    pytest.importorskip("capytaine")
    from slosh_cli.vessel.hydro.build import build
    from slosh_cli.vessel.hydro.database import read_database
    from slosh_cli.vessel.hydro.schema import Frequencies

    hull, _ = load_hull(path)
    ends = hull.frequencies.array()[[0, -1]]
    hull = hull.model_copy(update={"frequencies": Frequencies(values=sorted(set(ends)))})
    out, computed = build(path, tmp_path / "db.h5", hull=hull)
    assert computed
    db = read_database(out)
    for name in ("added_mass", "radiation_damping", "excitation_force", "motion_rao"):
        assert np.all(np.isfinite(getattr(db, name))), name
    assert np.all(db.added_mass[:, 2, 2] > 0) and np.all(db.radiation_damping[:, 2, 2] > 0)
    h = hull.hull
    if h.type != "box":
        pytest.fail(f"{_rel(path)}: no closed-form check for hull type {h.type!r}; add one")
    L, B, T = h.length, h.beam, h.draught
    assert db.displaced_volume == pytest.approx(L * B * T, rel=1e-6)
    assert db.hydrostatic_stiffness[2, 2] == pytest.approx(hull.rho * hull.g * L * B, rel=1e-6)
    gm = T / 2 + B**2 / (12 * T) - hull.mass_properties.kg
    assert db.metacentric_height == pytest.approx(gm, abs=1e-3)


# --------------------------------------------------------------------------- natural modes
def _sloshing(model, count):
    from slosh_cli.tank.modes import tank_modes

    return [m for m in tank_modes(model, count) if m.description != "acoustic"]


def _check_modes(path, case, tmp_path):
    """Each tank's lowest sloshing frequencies against the analytic or published value of its
    shape (the `slosh modes` computation):

    - rectangular: ω² = g k tanh(k h), k = π √((a/L)² + (b/W)²) (Lamb 1932 §257), the four
      lowest within 0.5 % (the default mesh gives ≤ 0.15 % in ω², docs/validation.md);
    - upright cylinder: the m = 1 mode ω² = g ξ/R tanh(ξ h/R), ξ = j′₁₁ = 1.8412 (Abramson 1966),
      within 0.5 %;
    - half-full horizontal circular cylinder: ω²R/g = 1.3557 (Evans & Linton 1993), within 0.5 %;
    - hemispherical bowl at h < R (= a sphere filled to the same depth): 1 < ω²R/g < 1.5601, between
      the pendulum limit of a shallow puddle and the half-full sphere (McIver 1989 Table 1; the
      frequency grows with fill, tests/fem/test_axisym.py), with 0.5 % slack on the upper end;
    - any prismatic section: bounds by domain monotonicity (the sloshing ω² of a liquid domain
      with the same free surface decreases as the domain shrinks; Rayleigh quotient): between
      the rectangle of the free-surface width with the depth below the surface down to the
      highest point where the section is narrower, and the rectangle of the full depth (0.5 %
      slack for the FE's upper-bound error).
    """
    from slosh_cli.tank.tank_model import build_tank

    for tank in case.tanks:
        model = build_tank(tank)
        modes = _sloshing(model, 8)
        assert modes, tank.name
        w2 = np.array([m.omega**2 for m in modes])
        assert np.all(np.isfinite(w2)) and np.all(w2 > 0)
        geo = tank.geometry
        h = model.properties.depth
        if geo.type == "rectangular":
            ab = [(a, b) for a in range(8) for b in range(8) if a + b]
            k = np.sort([math.pi * math.hypot(a / geo.length, b / geo.width) for a, b in ab])
            ref = G * k * np.tanh(k * h)
            np.testing.assert_allclose(w2[:4], ref[:4], rtol=5e-3)
        elif geo.type == "cylinder":
            xi = jnp_zeros(1, 1)[0]
            ref = G * xi / geo.radius * math.tanh(xi * h / geo.radius)
            assert w2[0] == pytest.approx(ref, rel=5e-3)
        elif geo.type == "hemisphere":
            assert h < geo.radius, "bounds hold for a bowl filled below its rim"
            lam = w2[0] * geo.radius / G
            assert 1.0 < lam < 1.5601 * 1.005, lam
        elif geo.type == "prismatic" and geo.radius is not None:
            assert tank.fill == 0.5, "published value for the half-full cylinder only"
            w2_t = w2[0] if geo.length < 2 * geo.radius else _transverse_w2(modes)
            assert w2_t * geo.radius / G == pytest.approx(1.3557, rel=5e-3)
        elif geo.type == "prismatic":
            sec = np.asarray(geo.section, float)
            width = _section_width(sec, h)
            # the highest z below the surface where the section is narrower than at the surface
            zs = np.linspace(0.0, h, 2001)
            widths = np.array([_section_width(sec, z) for z in zs])
            narrower = zs[widths < width * (1 - 1e-9)]
            d_in = h - (narrower.max() if len(narrower) else 0.0)
            lo = _rect_w2(width, d_in) * (1 - 5e-3)
            hi = _rect_w2(width, h) * (1 + 5e-3)
            transverse = w2[0] if geo.length < width else _transverse_w2(modes)
            assert lo < transverse < hi, (lo, transverse, hi)
        else:
            pytest.fail(f"{_rel(path)}: no analytic check for geometry {geo.type!r}; add one")


def _section_width(sec: np.ndarray, z: float) -> float:
    """Width [m] of the closed polygon ``sec`` ([[y, z], ...]) at height z (convex section)."""
    ys = []
    for (y0, z0), (y1, z1) in zip(sec, np.roll(sec, -1, axis=0), strict=True):
        if min(z0, z1) <= z <= max(z0, z1) and z1 != z0:
            ys.append(y0 + (z - z0) * (y1 - y0) / (z1 - z0))
        elif z0 == z1 == z:
            ys += [y0, y1]
    return max(ys) - min(ys)


def _rect_w2(width: float, depth: float) -> float:
    k = math.pi / width
    return G * k * math.tanh(k * depth)


def _transverse_w2(modes) -> float:
    """ω² of the first purely transverse mode (no wave along x): indices (0, 1)."""
    for m in modes:
        if tuple(m.indices) == (0, 1):
            return m.omega**2
    raise AssertionError([m.indices for m in modes])


# --------------------------------------------------------------------------- tank runs
def _check_tank(path, case, tmp_path):
    """Run the tank case (:func:`slosh_cli.runs.tank_only.run_case`) to a complete HDF5 file
    with finite histories, then compare with the analytic linear solution where the case is one
    of the paper's rectangular-tank set-ups (_rect_sway, _rect_table)."""
    from slosh_cli.io.hdf5 import read_result
    from slosh_cli.runs.tank_only import run_case

    out = run_case(case, tmp_path / f"{case.name}.h5")
    r = read_result(out)
    assert r["attrs"]["status"] == "complete"
    t = r["time"]
    assert t[-1] == pytest.approx(case.simulation.duration)
    for tank in case.tanks:
        res = r["tanks"][tank.name]
        for k, v in res.items():
            if not k.startswith("_"):
                assert np.all(np.isfinite(v)), (tank.name, k)
        m = tank.motion
        if m is None or tank.geometry.type != "rectangular":
            continue
        if m.type == "harmonic" and m.dof == "sway":
            _rect_sway(case, tank, t, res)
        elif m.type == "table":
            _rect_table(path, case, tank, t, res)


def _rect_sway(case, tank, t, res):
    """Ramped harmonic sway (paper §5.2): after the ramp the response is the analytic steady
    state at ω plus free oscillations at the natural frequencies (fitted away, 1st and 3rd
    transverse modes; tests/tank/analytic.py). The wall-probe amplitude within 3 % and phase
    within 3°. The FE error of ω₁² (≤ 0.15 %) is amplified by 1/|1 − ω²/ω₁²| in the steady
    amplitude: ≤ 1 % at the case nearest resonance (T = 1.08 T₁)."""
    m = tank.motion
    W, h = tank.geometry.width, tank.fill * tank.geometry.height
    w = 2 * math.pi / m.period
    _, _, wn, _ = rect_modes(W, h, 2)
    sel = t > m.ramp
    for j, (_, y) in enumerate(tank.probes):
        ref, _ = rect_steady(W, h, tank.geometry.length, m.amplitude * w * w, w, y)
        if abs(ref) < 1e-3 * m.amplitude:
            continue
        amp, ph = fit(t[sel], res["probe_elevation"][sel, j], w, wn)
        assert amp == pytest.approx(abs(ref), rel=0.03), (y, amp, ref)
        assert phase_diff(ph, 0.0 if ref > 0 else 180.0) < 3.0


def _rect_table(path, case, tank, t, res):
    """Sway accelerogram (paper §5.1, the 1940 El Centro NS record): the free-surface elevation
    at the probes against the analytic modal solution ü_n + ω_n² u_n = ω_n² c_n a(t) from rest,
    ζ(y) = −(1/g) Σ u_n sin(k_n y) (Faltinsen & Timokha 2009 ch. 5; docs/tank_response.md §6),
    integrated here by scipy's exact solution for a piecewise-linear input (the table is read
    and linearly interpolated here, as the case file says: t [s], a [g]; CSV or whitespace
    columns) with the tank-axes acceleration a = −a_body (body sway +y is tank −y).

    The record is broadband (most of its energy above 3 rad/s): the transverse modes n ≥ 3
    (ω ≥ 2.1 rad/s) are resolved by only a few elements per wavelength at the case's default mesh
    and drift apart undamped, so the whole signal is not compared (its peak differs by 13 % at
    y = 5 m, measured; 2 % at the walls). The sloshing band is: both signals through the same
    zero-phase 6th-order Butterworth low-pass at 1.6 rad/s, between the 1st (1.13 rad/s) and 3rd
    (2.15 rad/s) transverse modes. Its peak within 5 % (measured ≤ 2.1 %) and its history within
    8 % of that peak: the FE ω₁ is 0.11 % high, ≈ 0.067 rad of phase at the end of the 53.7 s
    record, ≈ 7 % of the peak at most (measured 4.3–4.6 %)."""
    m = tank.motion
    assert m.columns.get("sway_acc"), "the check is written for a sway acceleration table"
    lines = [ln for ln in (path.parent / m.file).read_text().splitlines() if ln[:1] != "#"]
    sep = "," if "," in lines[0] else None  # CSV, or whitespace columns ("t [s]  ag [g]")
    header = [
        c.strip() for c in (lines[0].split(",") if sep else re.findall(r"\S+ \[[^]]*\]", lines[0]))
    ]
    tcol = next(i for i, c in enumerate(header) if c.split()[0] == m.columns["time"])
    acol = next(i for i, c in enumerate(header) if c.split()[0] == m.columns["sway_acc"])
    assert header[tcol].endswith("[s]") and header[acol].endswith("[g]"), header
    data = np.array([[float(v) for v in ln.split(sep)] for ln in lines[1:] if ln.strip()])
    a_tank = -G * data[:, acol] * m.scale
    W, h = tank.geometry.width, tank.fill * tank.geometry.height
    _, k, wn, cn = rect_modes(W, h, 60)
    a = np.interp(t, data[:, tcol], a_tank, left=0.0, right=0.0)
    u = np.array(
        [
            signal.lsim(([w * w * c], [1.0, 0.0, w * w]), a, t)[1]
            for w, c in zip(wn, cn, strict=True)
        ]
    )
    low = signal.butter(6, 1.6, fs=2 * math.pi / (t[1] - t[0]))
    for j, (_, y) in enumerate(tank.probes):
        ref = -(np.sin(k * y) @ u) / G
        got = res["probe_elevation"][:, j]
        assert np.abs(ref).max() > 0.05, "the record moves the surface"
        ref_lo, got_lo = signal.filtfilt(*low, ref), signal.filtfilt(*low, got)
        assert np.abs(got_lo).max() == pytest.approx(np.abs(ref_lo).max(), rel=0.05), y
        err = np.abs(got_lo - ref_lo).max() / np.abs(ref_lo).max()
        assert err < 0.08, (y, err)


# --------------------------------------------------------------------------- ship runs
def _run_ship(case, tmp_path):
    from slosh_cli.io.reading import read_ship_result
    from slosh_cli.runs.ship import run_ship_case

    out = run_ship_case(case, tmp_path / f"{case.name}.h5")
    r = read_ship_result(out)
    assert r["attrs"]["status"] == "complete"
    assert r["time"][-1] == pytest.approx(case.simulation.duration)
    for grp in ("vessel", "environment"):
        for k, v in r[grp].items():
            assert np.all(np.isfinite(v)), (grp, k)
    return r


def _check_vessel(path, case, tmp_path):
    """A ship-only run: a free decay is checked against the database's natural frequency and
    damping; a run in a sea state against the direction the environment pushes the ship."""
    r = _run_ship(case, tmp_path)
    if case.vessel.initial is not None and case.environment is None:
        _free_decay(case, r)
    elif case.environment is not None:
        _drift(case, r)
    else:
        pytest.fail(f"{path.name}: no check for a ship run without initial state or sea")


def _free_decay(case, r):
    """Free decay from an initial heel in calm water (released roll, Fossen 2011 §4.1):

    - period within 2 % of 2π/ω_n, ω_n = √(C44 / (I44 + A44(ω_n))), solved here by fixed-point
      iteration on the database (the sway–roll–yaw coupling moves it by < 1 %; measured 9.006 s
      against 9.007 s);
    - damping ratio from the logarithmic decrement of the successive roll peaks (ζ = δ/√(4π² +
      δ²)) within 15 % of the linear value ζ_v + B44(ω_n) / (2 (I44 + A44) ω_n): the case's
      viscous ratio plus the radiation damping at ω_n (coupling and the peak-picking on the
      output grid make up the tolerance; measured 0.0535 against 0.0557, of which 0.0057 is
      radiation: a factor 2 wrong in the viscous part would be off by 45 %).
    """
    from slosh_cli.vessel.hydro.database import load_database

    dof = int(np.argmax(np.abs(case.vessel.initial.eta[3:]))) + 3
    assert dof == 3, "the check is written for a roll decay"
    db = load_database(case.vessel.database)
    t, roll = r["time"], r["vessel"]["eta"][:, 3]
    assert roll[0] == pytest.approx(case.vessel.initial.eta[3])
    M, C = db.rigid_body_mass[3, 3], db.hydrostatic_stiffness[3, 3]
    w = math.sqrt(C / M)
    for _ in range(100):
        w = math.sqrt(C / (M + np.interp(w, db.omega, db.added_mass[:, 3, 3])))
    assert np.count_nonzero(np.diff(np.sign(roll))) >= 8  # four periods or more
    period = crossing_period(t, roll)
    assert period == pytest.approx(2 * math.pi / w, rel=0.02)
    a44 = np.interp(w, db.omega, db.added_mass[:, 3, 3])
    b44 = np.interp(w, db.omega, db.radiation_damping[:, 3, 3])
    zeta_ref = case.vessel.roll_damping.ratio + b44 / (2 * (M + a44) * w)
    i = signal.argrelmax(roll)[0]
    peaks = roll[i][roll[i] > 0.05 * roll[0]]
    delta = np.log(peaks[:-1] / peaks[1:]).mean()
    zeta = delta / math.sqrt(4 * math.pi**2 + delta**2)
    assert zeta == pytest.approx(zeta_ref, rel=0.15), (zeta, zeta_ref)


def _travel(direction_deg: float) -> np.ndarray:
    a = math.radians(direction_deg)
    return np.array([math.cos(a), math.sin(a)])


def _drift(case, r):
    """Free ship in waves, wind and current: the mean loads push it along the directions they
    travel towards (all of the case's directions in the first quadrant of the bow/starboard
    frame at the initial heading, DESIGN's convention in docs/conventions.md): the low-frequency
    displacement at the end has positive x and y, and the wave elevation's standard deviation
    is within 30 % of H_s/4 (the discretised JONSWAP holds m₀ = H_s²/16; a 200 s record of
    20 components fluctuates by about ±20 %). Measured on supply80_jonswap over 200 s: LF
    displacement (34.1, 10.0) m, σ_ζ = 0.732 m against 0.75 m, largest roll 9.8°."""
    env = case.environment
    dirs = [s.direction_deg for s in (env.waves, env.wind, env.current) if s is not None]
    assert all(0.0 < d < 90.0 + 1e-9 for d in dirs), "the sign check needs the first quadrant"
    t = r["time"]
    lf = r["vessel"]["eta_lf"]
    assert lf[-1, 1] > 0.5 and lf[-1, 0] > 0.0, lf[-1, :2]
    if env.waves is not None:
        late = t > 3 * env.waves.tp
        sd = np.std(r["environment"]["wave_elevation"][late])
        assert sd == pytest.approx(env.waves.hs / 4, rel=0.3)
        assert np.abs(r["vessel"]["eta"][late, 3]).max() < math.radians(20.0)


def _check_dp(path, case, tmp_path):
    """DP station keeping over the shortened run: every unit within its thrust limit; the ship
    within 2 m and 3° of the set-point during the start (measured 1.7 m, 1.5° while the integral
    action builds up) and, over the second half, within the criteria of the hour-long slow test
    in tests/kernels/test_closed_loop.py (mean distance < 1 m, mean |ψ| < 1°; measured
    0.79 m, 0.56°); the thrusters push against the environment: the mean delivered sway force
    over the second half is negative (the case's loads travel towards +y; measured −1.2e5 N)."""
    r = _run_ship(case, tmp_path)
    H = r["thrusters"]
    assert np.all(np.isfinite(H["thrust"]))
    assert np.all(np.abs(H["thrust"]) <= H["unit_limits"] * (1 + 1e-9))
    eta = r["vessel"]["eta"]
    sp = np.asarray(case.thrusters.dp.setpoint, float)
    late = r["time"] > r["time"][-1] / 2
    d = np.hypot(eta[:, 0] - sp[0], eta[:, 1] - sp[1])
    print(
        f"\nDP: max distance {d.max():.3f} m, late mean {d[late].mean():.3f} m, max |psi| "
        f"{math.degrees(np.abs(eta[:, 5] - sp[2]).max()):.3f} deg, late mean "
        f"{math.degrees(np.abs(eta[late, 5] - sp[2]).mean()):.3f} deg, "
        f"late mean Y {H['tau_delivered'][late, 1].mean():.4g} N"
    )
    assert d.max() < 2.0
    assert np.abs(eta[:, 5] - sp[2]).max() < math.radians(3.0)
    assert d[late].mean() < 1.0
    assert np.abs(eta[late, 5] - sp[2]).mean() < math.radians(1.0)
    assert H["tau_delivered"][late, 1].mean() < 0.0


def _check_coupled(path, case, tmp_path):
    """A coupled run: complete, every step's iteration converged, the vessel and tank groups on
    the same rows, the liquid's dynamic roll moment on the ship at least the static
    free-surface moment ρ_l g i_T φ at the largest heel (it also carries inertia), and the
    free surface below the ullage (linear theory holds)."""
    from slosh_cli.runs.coupled import run_coupled_case

    out = run_coupled_case(case, tmp_path / f"{case.name}.h5")
    with h5py.File(out) as f:
        assert f.attrs["status"] == "complete"
        assert f["coupling"].attrs["unconverged_steps"] == 0
        n = f["time"].shape[0]
        phi = f["vessel/eta"][:, 3]
        for t in case.tanks:
            g = f[f"tanks/{t.name}"]
            assert g["base_shear"].shape[0] == n
            assert g.attrs["max_rise_over_ullage"] < 1.0
        tau = f["vessel/tau_tanks"][:, 3]
    t0 = case.tanks[0]
    from slosh_cli.geometry import shape_of

    i_t = shape_of(t0.geometry).properties(t0.fill).i_t
    i = int(np.argmax(np.abs(phi)))
    assert np.all(np.isfinite(phi)) and abs(phi[i]) > 1e-3
    assert np.abs(tau).max() > 0.5 * t0.liquid.density * G * i_t * abs(phi[i])


CHECKS = {"modes": _check_modes, "tank": _check_tank, "vessel": _check_vessel, "dp": _check_dp,
          "coupled": _check_coupled}  # fmt: skip


def test_every_run_kind_is_checked():
    """Every kind of case the command line runs has its result check here."""
    from slosh_cli.cli.run import _LABELS

    assert set(_LABELS) | {"modes"} == set(CHECKS)
