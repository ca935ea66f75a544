"""Checks of a case before it runs (slosh_cli.models.checks): refusals and warnings, with the
physics behind them verified against closed-form results."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from slosh_cli.config import load_case
from slosh_cli.errors import SloshInputError
from slosh_cli.models.checks import (
    STEPS_PER_PERIOD,
    _period_error,
    check_case,
    first_sloshing_period,
    vessel_natural_periods,
)

CASES = Path(__file__).resolve().parents[2] / "cases"
G = 9.81

TANK = """\
name: t
simulation: {{duration: 10.0, dt: {dt}}}
tanks:
  - name: box
    geometry: {{type: rectangular, length: 0.4, width: 1.0, height: 1.0}}
    fill: 0.5
    motion: {{type: harmonic, dof: sway, amplitude: 0.01, period: 1.5}}
outputs: {{snapshots: {snaps}}}
"""


def case_of(tmp_path, text: str):
    p = tmp_path / "case.yaml"
    p.write_text(text)
    return load_case(p)


def test_dt_above_half_the_forcing_period_is_refused(tmp_path):
    """dt 2 s against a 1.5 s forcing: under two samples per period (Nyquist) — exit 2."""
    with pytest.raises(SloshInputError) as err:
        check_case(case_of(tmp_path, TANK.format(dt=2.0, snaps="[]")))
    msg = str(err.value)
    assert "simulation.dt = 2 s is more than half the period 1.5 s" in msg
    assert "tanks[0].motion.period" in msg and "dt <= 0.075 s" in msg


def test_coarse_dt_warns_with_the_steps_per_period(tmp_path):
    w = check_case(case_of(tmp_path, TANK.format(dt=0.1, snaps="[]")))
    assert any("15.0 steps per period of tanks[0].motion.period" in m for m in w), w
    # 20 steps per forcing period are enough; the sloshing mode (1.18 s) gets 15.8: warned
    w = check_case(case_of(tmp_path, TANK.format(dt=0.075, snaps="[]")))
    assert len(w) == 1 and "first sloshing mode of tank 'box'" in w[0], w
    assert check_case(case_of(tmp_path, TANK.format(dt=0.05, snaps="[]"))) == []


@pytest.mark.parametrize("steps", [10, 20, 40])
def test_period_error_of_the_average_acceleration_rule(steps):
    """The lengthening quoted in the warning, Ω/(2 arctan(Ω/2)) − 1, against a free undamped
    oscillator integrated here with the average-acceleration Newmark rule (β = 1/4, γ = 1/2):
    the period measured from its zero crossings over 200 periods agrees to 1e-4 relative."""
    w, T = 2 * math.pi, 1.0
    dt = T / steps
    x, v = 1.0, 0.0
    a = -(w**2) * x
    xs = [x]
    for _ in range(200 * steps + steps):
        # x1 = x + dt v + dt²/4 (a + a1), v1 = v + dt/2 (a + a1), a1 = -w² x1
        x1 = (x + dt * v + dt**2 / 4 * a) / (1 + (w * dt) ** 2 / 4)
        a1 = -(w**2) * x1
        v = v + dt / 2 * (a + a1)
        x, a = x1, a1
        xs.append(x)
    xs = np.array(xs)
    t = dt * np.arange(xs.size)
    i = np.nonzero((xs[:-1] > 0) & (xs[1:] <= 0))[0]
    tc = t[i] + xs[i] * dt / (xs[i] - xs[i + 1])
    measured = (tc[-1] - tc[0]) / (len(tc) - 1) / T - 1.0
    assert measured == pytest.approx(_period_error(w * dt), rel=1e-4)
    if steps == STEPS_PER_PERIOD:
        assert 0.008 < measured < 0.0083  # the 0.8 % of the module docstring


def test_first_sloshing_period_against_closed_forms():
    """Rectangular tank: ω² = g k tanh(k h), k = π/ℓ (ℓ the longer free-surface side); upright
    cylinder: k = ξ₁₁/R, ξ₁₁ = 1.8412 (Abramowitz & Stegun Table 9.5, docs/validation.md); a
    half-full horizontal cylinder (short, so the transverse mode is first): within 3.5 % of the
    published ω²R/g = 1.3557 (docs/validation.md) — the estimate's known error (3.0 %,
    shorter)."""
    from types import SimpleNamespace as NS

    from slosh_cli.config.schema import Tank

    rect = Tank(geometry={"type": "rectangular", "length": 50, "width": 12, "height": 8})
    k, h = math.pi / 50, 4.0
    assert first_sloshing_period(rect) == pytest.approx(
        2 * math.pi / math.sqrt(G * k * math.tanh(k * h)), rel=1e-12
    )
    cyl = Tank(geometry={"type": "cylinder", "radius": 6, "height": 8}, fill=0.25)
    k, h = 1.8412 / 6, 2.0
    assert first_sloshing_period(cyl) == pytest.approx(
        2 * math.pi / math.sqrt(G * k * math.tanh(k * h)), rel=1e-4
    )
    R = 2.0
    hc = Tank(geometry={"type": "prismatic", "length": 1.0, "radius": R}, fill=0.5)
    published = 2 * math.pi / math.sqrt(1.3557 * G / R)
    est = first_sloshing_period(hc)
    assert 0.965 * published < est < published
    assert first_sloshing_period(NS(fill=1.0, geometry=None)) is None


def test_vessel_natural_periods_lumped_and_database(tmp_path):
    """Lumped: heave stiffness 4e6 N/m on 1e6 kg → T = 2π/2 = π s. Database supply80: the roll
    period is the one the free-decay run reproduces (tests/cli/test_run_vessel_cli.py)."""
    stiff = [[0.0] * 6 for _ in range(6)]
    stiff[2][2] = 4e6
    mass = [[1e6 if i == j else 0.0 for j in range(6)] for i in range(6)]
    lumped = case_of(
        tmp_path,
        f"vessel: {{type: lumped, mass: {mass}, stiffness: {stiff}}}\n",
    )
    assert vessel_natural_periods(lumped) == {"highest natural mode": pytest.approx(math.pi)}
    db = case_of(tmp_path, "vessel: {database: supply80, dofs: [roll, heave]}\n")
    T = vessel_natural_periods(db)
    assert set(T) == {"heave", "roll"} and 8.0 < T["roll"] < 10.0


def test_a_coarse_step_against_the_ship_periods_warns(tmp_path):
    c = case_of(
        tmp_path,
        "simulation: {duration: 100, dt: 0.5}\nvessel: {database: supply80}\n",
    )
    w = check_case(c)
    assert {m.split(" natural period")[0].split("vessel ")[-1] for m in w} == {
        "heave",
        "roll",
        "pitch",
    }


def test_waves_outside_the_database_range(tmp_path):
    """Tp 0.5 s (ω_p = 12.6 rad/s, database up to 2 rad/s): every component is outside — the
    wave loads are exactly zero. A Pierson–Moskowitz sea with ω_p = 1.6 rad/s: the share of
    the realised energy above 2 rad/s against the closed-form PM cumulative
    exp(−5/4 (ω_p/ω)⁴) over the realised band [ω_p/2, 4 ω_p] — within half a percentage point
    (400 bins; each component sits at a random point of its bin)."""
    base = "simulation: {{duration: 60, dt: 0.02}}\nvessel: {{database: supply80}}\n"
    c = case_of(tmp_path, base.format() + "environment: {waves: {spectrum: jonswap, hs: 0.1, "
                "tp: 0.5}}\n")  # fmt: skip
    w = check_case(c)
    assert any("the wave loads are exactly zero" in m for m in w), w
    wp = 1.6
    c = case_of(
        tmp_path,
        base.format() + f"environment: {{waves: {{spectrum: pm, hs: 0.5, tp: {2 * math.pi / wp},"
        " n_frequencies: 400}}\n",
    )
    (msg,) = [m for m in check_case(c) if "above the highest frequency" in m]
    share = float(re.search(r"([\d.]+) % of the wave energy", msg)[1]) / 100

    def F(om):
        return math.exp(-1.25 * (wp / om) ** 4)

    exact = (F(4 * wp) - F(2.0)) / (F(4 * wp) - F(0.5 * wp))
    assert share == pytest.approx(exact, abs=0.005)
    # the example sea (Tp 8.7 s) is well inside the database: no warning
    assert check_case(load_case(CASES / "supply80_jonswap.yaml")) == []


def test_water_shallower_than_the_draught_is_refused(tmp_path):
    base = "vessel: {database: supply80}\nenvironment: {waves: {spectrum: pm, hs: 1, tp: 8, "
    with pytest.raises(SloshInputError, match="depth = 3 m is less than the draught 5.6 m"):
        check_case(case_of(tmp_path, base + "depth: 3.0}}\n"))
    w = check_case(case_of(tmp_path, base + "depth: 50.0}}\n"))
    assert any("computed for the water depth inf m" in m for m in w), w


def test_steep_waves_warn(tmp_path):
    """Regular wave H = 4 m, T = 3 s in deep water: λ = g T²/2π = 14.05 m, H/λ = 0.285 > 1/7.
    Hs 50 m, Tp 3 s: 2π Hs/(g Tp²) = 3.56 > 1/10."""
    w = check_case(
        case_of(tmp_path, "environment: {waves: {spectrum: regular, amplitude: 2, period: 3}}\n")
    )
    lam = G * 9 / (2 * math.pi)
    assert any(f"H/λ = {4 / lam:.3g}" in m for m in w), w
    w = check_case(case_of(tmp_path, "environment: {waves: {spectrum: jonswap, hs: 50, tp: 3}}\n"))
    assert any(f"= {2 * math.pi * 50 / (G * 9):.3g}" in m and "break" in m for m in w), w


def test_snapshots_outside_the_run_are_refused(tmp_path):
    with pytest.raises(SloshInputError) as err:
        check_case(case_of(tmp_path, TANK.format(dt=0.05, snaps="[5.0, 12.0, -1.0]")))
    assert "outputs.snapshots: 12 s, -1 s outside the run [0, 10] s" in str(err.value)
    assert check_case(case_of(tmp_path, TANK.format(dt=0.05, snaps="[0.0, 10.0]"))) == []


@pytest.mark.parametrize("path", sorted(CASES.glob("*.yaml")), ids=lambda p: p.name)
def test_the_example_cases_pass_without_warnings(path):
    assert check_case(load_case(path)) == []


# --------------------------------------------------------------------------- nonlinear tanks
NL = """\
name: t
simulation: {{duration: 10.0, dt: {dt}}}
tanks:
  - name: box
    model: {model}
    geometry: {geometry}
    fill: {fill}
    {extra}
    motion: {{type: harmonic, dof: sway, amplitude: 0.01, period: 1.5}}
"""
BOX = "{type: rectangular, length: 0.4, width: 1.0, height: 1.0}"


def nl_case(tmp_path, dt=0.01, model="nonlinear", geometry=BOX, fill=0.5, extra=""):
    return case_of(tmp_path, NL.format(dt=dt, model=model, geometry=geometry, fill=fill,
                                       extra=extra))  # fmt: skip


def test_nonlinear_model_accepts_boxes_and_rectangular_sections(tmp_path):
    """model: nonlinear runs on a box and on a prismatic tank whose section is a rectangle
    centred on y = 0 (the same box); the default modes are 10 transverse."""
    assert check_case(nl_case(tmp_path)) == []
    sec = "{type: prismatic, length: 0.4, section: [[-0.5, 0], [0.5, 0], [0.5, 1], [-0.5, 1]]}"
    assert check_case(nl_case(tmp_path, geometry=sec)) == []
    extra = "nonlinear: {longitudinal: 4, transverse: 6, cross_order: 6}"
    assert check_case(nl_case(tmp_path, extra=extra, dt=0.005)) == []


@pytest.mark.parametrize(
    "geometry, what",
    [
        ("{type: prismatic, length: 2.0, radius: 0.5}", "prismatic"),
        ("{type: prismatic, length: 2.0, section: [[-0.5, 0], [0.5, 0], [0.3, 1], [-0.3, 1]]}",
         "prismatic"),
        ("{type: prismatic, length: 2.0, section: [[0, 0], [1, 0], [1, 1], [0, 1]]}",
         "prismatic"),
        ("{type: cylinder, radius: 1.0, height: 2.0}", "cylinder"),
    ],
)  # fmt: skip
def test_nonlinear_model_refuses_other_shapes(tmp_path, geometry, what):
    """A circle, a trapezoid, an off-centre rectangle, a tank of revolution: exit 2 naming the
    path, the shape and what is allowed."""
    case = nl_case(tmp_path, geometry=geometry)
    with pytest.raises(SloshInputError, match=rf"tanks\[0\]\.model.*{what}.*model: linear"):
        check_case(case)


@pytest.mark.parametrize(
    "extra, fill, path",
    [
        ("modes: 4", 0.5, "modes"),
        ("solver: modal", 0.5, "solver"),
        ("liquid: {density: 1000.0, sound_speed: 1500.0}", 0.5, "liquid.sound_speed"),
        ("", 1.0, "fill"),
    ],
)
def test_nonlinear_model_refuses_keys_that_do_not_apply(tmp_path, extra, fill, path):
    with pytest.raises(SloshInputError, match=rf"tanks\[0\]\.{re.escape(path)}:.*nonlinear"):
        check_case(nl_case(tmp_path, extra=extra, fill=fill))


def test_nonlinear_initial_mode_must_be_one_of_the_model_s(tmp_path):
    """tanks[i].initial.mode numbers the box's modes as `slosh modes` lists them (0.4 × 1 m,
    h = 0.5 m: (0, 1), (0, 2), (1, 0), …): the first two are transverse, held by the default
    section model, and accepted; the third, (1, 0), is refused naming the mode, the model's
    modes and the numbers allowed — and accepted once the model has a longitudinal mode."""
    for mode in (1, 2):
        assert (
            check_case(nl_case(tmp_path, extra=f"initial: {{mode: {mode}, amplitude: 0.01}}")) == []
        )
    with pytest.raises(
        SloshInputError,
        match=r"(?s)tanks\[0\]\.initial\.mode: 3 is the box's "
        r"mode \(p, q\) = \(1, 0\).*transverse 10.*allowed: a mode it holds, e\.g\. 1, 2",
    ):
        check_case(nl_case(tmp_path, extra="initial: {mode: 3, amplitude: 0.01}"))
    extra = "initial: {mode: 3, amplitude: 0.01}\n    nonlinear: {longitudinal: 1, transverse: 4}"
    assert check_case(nl_case(tmp_path, extra=extra)) == []


def test_nonlinear_model_takes_the_viscous_damping_and_the_breaking_model(tmp_path):
    """damping, liquid.viscosity / kind and nonlinear.breaking apply to model: nonlinear
    (docs/nonlinear.md §12): accepted, and the tank's basis carries them — ζ per mode from the
    given damping, or Stokes' boundary layer of the liquid's viscosity (the linear model's
    default), and the breaking model's constants."""
    from slosh_cli.models.nonlinear import build
    from slosh_cli.tank.damping import box_damping

    accepted = (
        "damping: 0.02",
        "liquid: {density: 900.0, viscosity: 2.0e-5}",
        "liquid: {kind: oil}",
        "nonlinear: {breaking: {enabled: false}}",
        "nonlinear: {transverse: 8, breaking: {coefficient: 2.0, onset_slope: 0.4}}",
    )
    for extra in accepted:
        case = nl_case(tmp_path, extra=extra)
        assert check_case(case) == [], extra
    case = nl_case(tmp_path, extra="damping: 0.02")
    box = build(case.tanks[0], case.outputs).box
    assert np.all(box.damping == 0.02)
    case = nl_case(tmp_path, extra="liquid: {density: 900.0, viscosity: 2.0e-5}")
    box = build(case.tanks[0], case.outputs).box
    ref = box_damping(box.omega, 2.0e-5, 0.4, 1.0, 0.5, box.p, box.q)
    assert np.allclose(box.damping, ref, rtol=1e-14) and ref.min() > 0
    assert box.breaking is not None and box.breaking.coefficient == 1.2
    assert math.isclose(box.breaking.onset, math.tan(math.radians(30.0)))
    case = nl_case(tmp_path, extra="nonlinear: {breaking: {enabled: false}}")
    assert build(case.tanks[0], case.outputs).box.breaking is None
    extra = "nonlinear: {transverse: 8, breaking: {coefficient: 2.0, onset_slope: 0.4}}"
    case = nl_case(tmp_path, extra=extra)
    br = build(case.tanks[0], case.outputs).box.breaking
    assert (br.coefficient, br.onset, br.full) == (2.0, 0.4, 1.0)


@pytest.mark.parametrize(
    "extra, msg",
    [
        ("breaking: {coefficient: .nan}", "finite"),
        ("breaking: {coefficient: .inf}", "finite"),
        ("breaking: {coefficient: 0.0}", "greater than 0"),
        ("breaking: {coefficient: 6.0}", "less than or equal to 5"),
        ("breaking: {coefficient: '1.2'}", "valid number"),
        ("breaking: {onset_slope: 1.0}", "less than 1"),
        ("breaking: {onset_slope: -0.1}", "greater than 0"),
        ("breaking: {onset_slope: .nan}", "finite"),
        ("breaking: {enabled: 1}", "valid boolean"),
        ("breaking: {enabled: false, coefficient: 1.5}", "coefficient given with enabled: false"),
        ("breaking: {enabled: false, onset_slope: 0.5}", "onset_slope given with enabled: false"),
        ("breaking: {onset: 0.5}", "unknown key .onset."),
        ("breaking: true", "valid dictionary"),
    ],
)  # fmt: skip
def test_nonlinear_breaking_bad_inputs(tmp_path, extra, msg):
    """tanks[i].nonlinear.breaking: non-finite, out of range, wrong type, a combination that
    means nothing (constants of a disabled model), an unknown key: exit 2 with the YAML path."""
    with pytest.raises(SloshInputError, match=rf"(?s)tanks\[0\]\.nonlinear\.breaking.*{msg}"):
        nl_case(tmp_path, extra=f"nonlinear: {{{extra}}}")


@pytest.mark.parametrize(
    "extra, msg",
    [
        ("nonlinear: {transverse: 0}", "both 0"),
        ("nonlinear: {transverse: 33}", "less than or equal to 32"),
        ("nonlinear: {transverse: -1}", "greater than or equal to 0"),
        ("nonlinear: {transverse: 4.5}", "valid integer"),
        ("nonlinear: {transverse: .nan}", "finite"),
        ("nonlinear: {transverse: '6'}", "valid integer"),
        ("nonlinear: {longitudinal: 3, transverse: 3, cross_order: 1}",
         "greater than or equal to 2"),
        ("nonlinear: {transverse: 6, cross_order: 4}", "3D box"),
        ("nonlinear: {modes: 6}", "unknown key .modes."),
    ],
)  # fmt: skip
def test_nonlinear_mode_counts_bad_inputs(tmp_path, extra, msg):
    """tanks[i].nonlinear: out of range, wrong type, non-finite, a combination that means
    nothing, an unknown key: refused by the schema (exit 2, the YAML path in the message)."""
    with pytest.raises(SloshInputError, match=rf"(?s)tanks.*nonlinear.*{msg}"):
        nl_case(tmp_path, extra=extra)


def test_nonlinear_keys_with_the_linear_model_are_refused(tmp_path):
    with pytest.raises(SloshInputError, match=r"tanks\[0\]\.nonlinear:.*model: linear"):
        check_case(nl_case(tmp_path, model="linear", extra="nonlinear: {transverse: 6}"))
    with pytest.raises(SloshInputError, match="model"):
        nl_case(tmp_path, model="nonlinear-3d")


def test_nonlinear_time_step_against_the_highest_mode(tmp_path):
    """ω_N Δt of the highest mode (q = 10, the default, of a 1 m wide tank at h = 0.5 m:
    ω = √(g κ tanh κh), κ = 10π: 17.6 rad/s): refused above 0.5 naming simulation.dt, a warning
    above 0.3."""
    k = 10 * math.pi
    w = math.sqrt(G * k * math.tanh(k * 0.5))
    with pytest.raises(SloshInputError, match=r"simulation\.dt.*omega dt = 0\.58"):
        check_case(nl_case(tmp_path, dt=round(0.58 / w, 5)))
    warns = check_case(nl_case(tmp_path, dt=round(0.4 / w, 5)))
    assert any("omega dt = 0.40" in m for m in warns), warns


def test_nonlinear_shallow_liquid_warns(tmp_path):
    warns = check_case(nl_case(tmp_path, fill=0.08, dt=0.005))
    assert any("depth/width = 0.080" in m for m in warns), warns


def test_a_mix_of_linear_and_nonlinear_tanks_in_a_tank_only_case_is_refused(tmp_path):
    text = NL.format(dt=0.01, model="nonlinear", geometry=BOX, fill=0.5, extra="") + (
        "  - name: other\n    geometry: " + BOX + "\n    fill: 0.5\n"
        "    motion: {type: harmonic, dof: sway, amplitude: 0.01, period: 1.5}\n"
    )
    with pytest.raises(SloshInputError, match="mix of linear and nonlinear"):
        check_case(case_of(tmp_path, text))


# --------------------------------------------------------------------------- before the set-up
def test_a_case_for_slosh_modes_is_refused_by_run_kind(tmp_path):
    """Tanks without motion, initial surface or vessel: `slosh check` says what `slosh run`
    says (issue 23: check 0, run 2 before)."""
    from slosh_cli.models.checks import run_kind

    with pytest.raises(SloshInputError, match="no tank of the case has a 'motion:'"):
        run_kind(load_case(CASES / "paper_rect_tank.yaml"))


def test_the_frozen_liquid_mass_of_a_box_against_fossen(tmp_path):
    """M_l of a liquid box (exact geometry): mass m = ρ L W h, centre of gravity at r_T + (0, 0,
    −h/2) body axes, inertia about it m(W² + h²)/12, m(L² + h²)/12, m(L² + W²)/12 (Fossen 2011
    eq. 3.44 with the box's tensor): checked entry by entry."""
    from slosh_cli.models.checks import frozen_liquid_mass

    case = validate_case({"tanks": [{"geometry": {"type": "rectangular", "length": 6.0,
                                                  "width": 2.0, "height": 4.0},
                                     "fill": 0.25, "liquid": {"density": 800.0},
                                     "position": [3.0, -1.0, 2.0]}]})  # fmt: skip
    L, W, h, rho = 6.0, 2.0, 1.0, 800.0
    m = rho * L * W * h
    M = frozen_liquid_mass(case.tanks[0])
    x, y, z = 3.0, -1.0, 2.0 - h / 2
    I = np.diag([m * (W**2 + h**2) / 12, m * (L**2 + h**2) / 12, m * (L**2 + W**2) / 12])
    r = np.array([x, y, z])
    S = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    assert M[:3, :3] == pytest.approx(m * np.eye(3))
    assert M[:3, 3:] == pytest.approx(-m * S)
    assert M[3:, 3:] == pytest.approx(I + m * (r @ r * np.eye(3) - np.outer(r, r)))


def validate_case(data):
    from slosh_cli.config import Case, validate

    return validate(Case, data)


def test_the_hull_form_of_the_database_holds_its_displacement():
    """The hull `slosh hydro` meshed, rebuilt from the database's hull_yaml
    (hull_half_breadth): its volume ∫∫ 2 b(x, z) dz dx and waterplane ∫ 2 b(x, 0) dx against the
    hull's definition (∇ = Cb L B T, Awp = Cw L B for the smooth surface: 0.1 %) and against the
    database's own figures, computed by slosh hydro from its panel mesh (polyhedral
    hydrostatics of inscribed panels, 1.5 m: within 2 %)."""
    from slosh_cli.models.checks import hull_half_breadth, hull_of
    from slosh_cli.vessel.hydro.database import load_database

    for name in ("supply80", CASES / "paper" / "data" / "kim_hull.h5"):
        db = load_database(name)
        hull = hull_of(db)
        L, T = hull.hull.length, hull.hull.draught
        x = np.linspace(-L / 2, L / 2, 2001)
        z = np.linspace(0.0, T, 801)
        X, Z = np.meshgrid(x, z, indexing="ij")
        b = hull_half_breadth(hull, X, Z)
        volume = np.trapezoid(np.trapezoid(2 * b, z, axis=1), x)
        area = np.trapezoid(2 * b[:, 0], x)
        h = hull.hull
        assert volume == pytest.approx(h.block_coefficient * L * h.beam * T, rel=1e-3), name
        assert area == pytest.approx(h.cw * L * h.beam, rel=1e-3), name
        assert volume == pytest.approx(db.displaced_volume, rel=0.02), name
        assert area == pytest.approx(db.waterplane_area, rel=0.02), name


def test_check_and_run_share_the_solver_rules(tmp_path):
    """The solver and damping rules of models/tanks.py before any set-up: modal on a
    compressible liquid with a free surface, damping with the direct solver of a compressible
    liquid or on a full tank of incompressible liquid (no modes); a closed full tank of
    compressible liquid takes them (its acoustic modes)."""
    text = TANK.format(dt=0.05, snaps="[]")
    bad = {
        "solver: modal": "solver 'modal' needs an incompressible liquid",
        "damping: 0.05": "tanks[0].damping: modal damping needs the modal solver",
    }
    for key, message in bad.items():
        t = text.replace("fill: 0.5", f"fill: 0.5\n    liquid: {{sound_speed: 1500.0}}\n    {key}")
        with pytest.raises(SloshInputError, match=re.escape(message)):
            check_case(case_of(tmp_path, t))
    # a closed full tank of compressible liquid: its acoustic modes are the modal solver's
    for key in ("solver: modal", "damping: 0.05", "modes: 4", "modes: {omega_max: 50.0}"):
        t = text.replace("fill: 0.5", f"fill: 1.0\n    liquid: {{sound_speed: 1500.0}}\n    {key}")
        assert check_case(case_of(tmp_path, t)) == [], key
    t = text.replace("fill: 0.5", "fill: 1.0\n    damping: 0.05")  # incompressible: no modes
    with pytest.raises(SloshInputError, match=re.escape("tanks[0].damping: modal damping")):
        check_case(case_of(tmp_path, t))
    t = text.replace("fill: 0.5", "fill: 1.0\n    solver: modal")
    with pytest.raises(SloshInputError, match=r"tanks\[0\]\.solver.*no free surface \(fill = 1\)"):
        check_case(case_of(tmp_path, t))


def test_directions_that_look_like_radians_warn(tmp_path):
    ship = """\
name: s
simulation: {duration: 10.0, dt: 0.05}
vessel: {database: supply80}
environment: {wind: {speed: 10.0, direction_deg: D}}
"""
    for d, warns in (("1.5708", True), ("3.14", True), ("0.785", True), ("90", False),
                     ("6", False), ("2.5", False), ("45.5", False)):  # fmt: skip
        notes = check_case(case_of(tmp_path, ship.replace("D", d)))
        assert any("looks like radians" in n for n in notes) == warns, (d, notes)


TWO = """\
name: two
simulation: {{duration: 1.0, dt: 0.02}}
tanks:
  - name: box
    geometry: {{type: rectangular, length: 4.0, width: 2.0, height: 1.0}}
    fill: 0.5
    motion: {{type: harmonic, dof: sway, amplitude: 0.01, period: 1.5}}
    probes: {box}
  - name: can
    geometry: {{type: cylinder, radius: 1.0, height: 1.0}}
    fill: 0.5
    motion: {{type: harmonic, dof: sway, amplitude: 0.01, period: 1.5}}
    probes: {can}
    wall_probes: {can_wall}
"""


def test_each_tank_s_probes_are_checked_against_its_own_shape(tmp_path):
    """A point on the box's wall (1.9, 0.9) is outside the cylinder: per-tank probes let each tank
    have its own; each is checked against its own tank, the message naming the tank's path."""
    good = TWO.format(box="[[1.9, 0.9], [-1.9, 0.0]]", can="[[0.99, 0.0]]",
                      can_wall="[[0.0, 1.0, 0.25]]")  # fmt: skip
    assert check_case(case_of(tmp_path, good)) == []
    bad = TWO.format(box="[[1.9, 0.9]]", can="[[1.9, 0.9]]", can_wall="[]")
    with pytest.raises(
        SloshInputError,
        match=re.escape(
            "tanks[1].probes[0]: probe (1.9, 0.9) m is outside the free surface of tank 'can'"
        ),
    ):
        check_case(case_of(tmp_path, bad))  # fmt: skip
    bad = TWO.format(box="[[0.0, 0.0]]", can="[]", can_wall="[[0.0, 1.0, 0.25], [0.0, 0.5, 0.25]]")
    with pytest.raises(
        SloshInputError,
        match=re.escape(
            "tanks[1].wall_probes[1]: wall probe (0, 0.5, 0.25) m is 0.25 m from the wetted walls "
            "and bottom of tank 'can'"
        ),
    ):
        check_case(case_of(tmp_path, bad))  # fmt: skip
    bad = TWO.format(box="[[2.1, 0.0]]", can="[]", can_wall="[]")
    with pytest.raises(SloshInputError, match=re.escape("tanks[0].probes[0]: probe (2.1, 0)")):
        check_case(case_of(tmp_path, bad))


def test_tanks_with_different_probe_counts_run_into_one_file(tmp_path):
    """Two tanks with 2 and 1 probes (and 0 and 1 wall probes): each tank group holds its own
    probes and its own probe dimension (``/tanks/<name>/probe``), and the elevations are read
    back by name."""
    import h5py

    from slosh_cli import open_result, run

    case = case_of(tmp_path, TWO.format(box="[[1.9, 0.9], [-1.9, 0.0]]", can="[[0.99, 0.0]]",
                                        can_wall="[[0.0, 1.0, 0.25]]"))  # fmt: skip
    case.outputs.plots = False
    path = run(case, tmp_path / "two.h5")
    with h5py.File(path) as f:
        assert f["tanks/box/probe_elevation"].shape[1] == 2
        assert f["tanks/can/probe_elevation"].shape[1] == 1
        assert f["tanks/can/wall_probe_pressure"].shape[1] == 1
        box_wall = f["tanks/box"].get("wall_probe_pressure")
        assert box_wall is None or box_wall.shape[1] == 0
        np.testing.assert_array_equal(f["tanks/box/probe_xy"][()], [[1.9, 0.9], [-1.9, 0.0]])
    ds = open_result(path)
    assert ds.box_probe_elevation.dims[-1] == "box_probe" and ds.sizes["box_probe"] == 2
    assert ds.can_probe_elevation.dims[-1] == "can_probe" and ds.sizes["can_probe"] == 1
    assert np.abs(ds.box_probe_elevation.values).max() > 0


# --------------------------------------------------------------------------- memory radiation
MEMORY = """\
name: m
simulation: {{duration: 60.0, dt: 0.05}}
vessel: {{database: supply80, radiation: {radiation}{extra}}}
environment:
  waves: {{spectrum: jonswap, hs: 3.0, tp: 8.7, direction_deg: 90}}
{more}"""


@pytest.mark.parametrize(
    ("radiation", "extra", "more", "warned"),
    [
        ("memory", "", "", ["surge", "sway", "yaw"]),
        ("memory", ", linear_damping: [1.0e5, 0, 0, 0, 0, 0]", "", ["sway", "yaw"]),
        ("memory", ", linear_damping: [1.0e5, 1.0e5, 0, 0, 0, 1.0e8]", "", []),
        ("memory", "", "  current: {speed: 0.0, direction_deg: 90}\n", []),
        ("constant", "", "", []),
    ],
)
def test_memory_radiation_without_drift_damping_warns(tmp_path, radiation, extra, more, warned):
    """Memory radiation takes no energy at ω → 0 (K(0) = 0): without a current (whose hull drag
    acts on the relative velocity), a linear damping, a mooring or DP a mean load makes the ship
    drift ever faster (docs/performance.md, "The memory storm"); the check names the DOFs. The
    constant coefficients' B(ω_c) damps the drift: no warning."""
    text = MEMORY.format(radiation=radiation, extra=extra, more=more)
    got = [w for w in check_case(case_of(tmp_path, text)) if "radiation: memory" in w]
    if not warned:
        assert got == []
        return
    assert len(got) == 1
    assert f"vessel.linear_damping in {', '.join(warned)}:" in got[0]


def test_the_hull_of_a_database_is_read_once(monkeypatch):
    """Every check of a case asks for the hull of its database (``hull_of``): its YAML is parsed
    once per text, and each caller gets the same hull; another text is read on its own."""
    import dataclasses

    from slosh_cli.models import checks
    from slosh_cli.vessel.hydro.database import load_database

    checks._hull_of_text.cache_clear()
    parsed = []
    real = checks.yaml.safe_load
    monkeypatch.setattr(checks.yaml, "safe_load", lambda text: parsed.append(1) or real(text))
    db = load_database("supply80")
    first = checks.hull_of(db)
    assert first is not None and checks.hull_of(db) is first and len(parsed) == 1
    other = dataclasses.replace(db, hull_yaml=db.hull_yaml.replace("beam:", "beam:  "))
    assert checks.hull_of(other) is not first and len(parsed) == 2
