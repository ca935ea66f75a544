"""The modal Newmark stepper (slosh_cli.kernels.modal_newmark) and its use in
prescribed-motion runs:
analytic sway of a rectangular tank and lateral motion of an upright cylinder (J1 modes), free
decay (energy, period), agreement with the direct sparse Newmark, solver selection."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from slosh_cli.config.schema import Tank
from slosh_cli.errors import SloshInputError
from slosh_cli.kernels.modal_newmark import ModalNewmark
from slosh_cli.kernels.tank_march import simulate
from slosh_cli.models.tanks import choose_solver, prepare
from slosh_cli.tank import modal as md
from slosh_cli.tank import response as rsp
from slosh_cli.tank.modes import tank_modes
from slosh_cli.tank.motion import Harmonic
from tests.tank.analytic import (
    G,
    crossing_period,
    cyl_analytic,
    cyl_modes,
    cyl_steady,
    fit,
    phase_diff,
    rect_sway_analytic,
    rel_peak,
    tank,
)

W, LX, DEPTH = 1.0, 0.2, 0.5
W1 = np.sqrt(G * np.pi / W * np.tanh(np.pi / W * DEPTH))
T1 = 2 * np.pi / W1
R_CYL, H_CYL = 0.5, 0.5


@pytest.fixture(scope="module")
def rect():
    return tank(dict(type="rectangular", length=LX, width=W, height=1.0), DEPTH, W / 30)


@pytest.fixture(scope="module")
def cyl():
    return tank(dict(type="cylinder", radius=R_CYL, height=1.0), H_CYL, R_CYL / 30)


# --------------------------------------------------------------------------- analytic
@pytest.mark.parametrize("ratio", [0.7, 1.15, 1.6])
def test_modal_sway_from_rest_follows_the_analytic_modes(rect, ratio):
    """solver="modal", harmonic sway from rest: ζ at the wall and base shear within 3 % of the
    analytic peak over three natural periods (Faltinsen's odd-mode solution, transient included)."""
    w = 2 * np.pi / (ratio * T1)
    A, dt = 0.002, T1 / 200
    run = prepare(rect, Harmonic(1, A, w), dt, probes=[[0.0, W / 2]], solver="modal")
    assert run.solver == "modal"
    out = simulate([run], dt, 3 * T1)
    zeta, Q = rect_sway_analytic(W, DEPTH, LX, A * w * w, w, out["time"], W / 2)
    assert rel_peak(out["tank"]["probe_elevation"][:, 0], zeta) < 0.03
    assert rel_peak(out["tank"]["base_shear"][:, 1], Q) < 0.03


@pytest.mark.parametrize("ratio", [0.8, 1.2])
def test_cylinder_lateral_from_rest_vs_bessel(cyl, ratio):
    """Upright cylinder, surge from rest (modal solver, m = 1 cos part): ζ at the wall θ = 0 and
    base shear vs the J1 modal solution within 3 % of the peak over three natural periods."""
    _, _, wn, _ = cyl_modes(R_CYL, H_CYL, 1)
    T = 2 * np.pi / wn[0]
    w = 2 * np.pi / (ratio * T)
    A, dt = 0.002, T / 200
    run = prepare(cyl, Harmonic(0, A, w), dt, probes=[[R_CYL, 0.0]], solver="modal")
    out = simulate([run], dt, 3 * T)
    zeta, Q, _ = cyl_analytic(R_CYL, H_CYL, -A * w * w, w, out["time"], R_CYL)
    assert rel_peak(out["tank"]["probe_elevation"][:, 0], zeta) < 0.03
    assert rel_peak(out["tank"]["base_shear"][:, 0], Q) < 0.03


@pytest.mark.parametrize(
    "ratio, solver", [(0.8, "modal"), (1.2, "modal"), (1.6, "modal"), (1.2, "direct")]
)
def test_cylinder_ramped_steady_state_amplitude_and_phase(cyl, ratio, solver):
    """Upright cylinder, ramped harmonic surge: the steady-state amplitude of ζ(R, θ = 0) and of
    the base shear within 2 % and their phase within 3° of the analytic J1 steady state (the
    residual free oscillations of the first two modes are fitted away). Both solvers."""
    _, _, wn, _ = cyl_modes(R_CYL, H_CYL, 2)
    T1c = 2 * np.pi / wn[0]
    T = ratio * T1c
    w = 2 * np.pi / T
    A, dt = 0.002, T1c / 100
    ramp = 4 * T
    dur = ramp + 20 * T1c
    run = prepare(cyl, Harmonic(0, A, w, ramp=ramp), dt, probes=[[R_CYL, 0.0]], solver=solver)
    out = simulate([run], dt, dur)
    t = out["time"]
    sel = t > ramp
    # tank a_x = body a_x = −A ω² sin ωt
    z_ref, q_ref = cyl_steady(R_CYL, H_CYL, -A * w * w, w, R_CYL)
    for series, ref in (
        (out["tank"]["probe_elevation"][sel, 0], z_ref),
        (out["tank"]["base_shear"][sel, 0], q_ref),
    ):
        amp, ph = fit(t[sel], series, w, wn)
        assert abs(amp / abs(ref) - 1) < 0.02, (amp, ref)
        assert phase_diff(ph, 0.0 if ref > 0 else 180.0) < 3.0


# --------------------------------------------------------------------------- free decay
def test_free_decay_energy_and_period_rect():
    """From the first FE mode's surface at rest: the period within 0.5 % of the modal one (FE
    Lanczos and analytic g k tanh k h), and the energy (ṗᵀMṗ + pᵀKp)/(2ρ) — evaluated on the
    recovered full pressure with the FE matrices — constant to 1e-6 over 100 periods."""
    rect = tank(dict(type="rectangular", length=LX, width=W, height=1.0), DEPTH, W / 25)
    fe = rect.fe[None]
    mode = tank_modes(rect, 1)[0]
    T = mode.period
    dt = T / 40
    ident = sp.identity(fe.n, format="csr")
    wall = int(np.argmax(fe.fs_xy[:, 1]))
    mm = md.build_modal(fe, rect.mesh.grid[fe.dofs], {"p": ident})
    nm = ModalNewmark(mm, dt)
    s0 = nm.start(None, fe.rho * G * 0.01 * mode.surface)
    n = int(100 * T / dt)
    s1, h = nm.advance(s0, np.zeros((n, 6)))
    t = dt * np.arange(n + 1)
    y = np.concatenate([[mm.phi[wall] @ s0.eta], h.eta @ mm.phi[wall]])
    Tn = crossing_period(t, y)
    assert Tn == pytest.approx(T, rel=0.005)
    assert Tn == pytest.approx(2 * np.pi / W1, rel=0.005)

    def energy(s):
        p, pd = mm.ops["p"].apply(s.eta), mm.ops["p"].apply(s.v)
        return rsp.sloshing_energy(fe, p, pd)

    e0, e1 = energy(s0), energy(s1)
    assert abs(e1 - e0) / e0 < 1e-6
    assert e0 == pytest.approx(mm.energy(s0.eta, s0.v), rel=1e-9)
    # the check can fail: Newmark with γ > 1/2 dissipates
    lossy = ModalNewmark(mm, dt, beta=0.3025, gamma=0.6)
    s2, _ = lossy.advance(lossy.start(None, fe.rho * G * 0.01 * mode.surface), np.zeros((n, 6)))
    assert energy(s2) < 0.9 * e0


def test_free_decay_period_cylinder_first_mode(cyl):
    """Upright cylinder released from the analytic first-mode surface ζ₀ = J1(k₁ r) cos θ: the
    period at the wall within 0.5 % of the FE modal one (Lanczos on the full m = 1 system) and of
    the analytic 2π/ω₁; the energy stays constant to 1e-6 over 100 periods."""
    from scipy.special import j1

    fe = cyl.fe[1]
    _, k, wn, _ = cyl_modes(R_CYL, H_CYL, 1)
    fe_period = max(m.period for m in tank_modes(cyl, 3) if m.harmonic == 1)
    dt = fe_period / 100
    mm = md.build_modal(fe, cyl.mesh.grid[fe.dofs])
    nm = ModalNewmark(mm, dt)
    r = fe.fs_xy[:, 0]
    s0 = nm.start(None, fe.rho * G * 0.01 * j1(k[0] * r))
    n = int(100 * fe_period / dt)
    s1, h = nm.advance(s0, np.zeros((n, 6)))
    wall = int(np.argmax(r))
    y = np.concatenate([[mm.phi[wall] @ s0.eta], h.eta @ mm.phi[wall]])
    Tn = crossing_period(dt * np.arange(n + 1), y)
    assert Tn == pytest.approx(fe_period, rel=0.005)
    assert Tn == pytest.approx(2 * np.pi / wn[0], rel=0.005)
    e0 = mm.energy(s0.eta, s0.v)
    assert abs(mm.energy(s1.eta, s1.v) - e0) / e0 < 1e-6


# --------------------------------------------------------------------------- vs direct
def _assert_same_histories(a, b, tol):
    """max |a − b| within ``tol`` of the peak of b — of at least 1 mm (m/s) for the elevations and
    particle kinematics, which stay at round-off when the motion does not slosh (heave)."""
    for k, va in a.items():
        vb = b[k]
        scale = max(np.max(np.abs(vb)), 1e-3)
        err = np.max(np.abs(va - vb)) / scale
        assert err < tol, (k, err)


MOTIONS = [
    ("sway, a(0) ≠ 0", Harmonic(1, 0.002, 5.0, phase=np.pi / 2)),
    ("roll (gravity term, α)", Harmonic(3, 0.01, 4.0)),
    ("yaw", Harmonic(5, 0.01, 6.0, ramp=0.3)),
]


@pytest.mark.parametrize("motion", [m for _, m in MOTIONS], ids=[n for n, _ in MOTIONS])
def test_full_modal_equals_direct_newmark_rect(motion):
    """A consistency check (both solvers integrate the same discrete equations with the same
    scheme, so they must agree to round-off): every history — free-surface field, probes, wall
    pressure, wall loads, load on the vessel, particle kinematics — within 1e-9 of its peak, for a
    tank off the centre line (lever arms)."""
    m = tank(
        dict(type="rectangular", length=0.6, width=1.0, height=1.0),
        0.5,
        1 / 12,
        position=(2.0, 1.0, -1.0),
    )
    dt = 0.02
    outs = []
    for solver in ("modal", "direct"):
        run = prepare(m, motion, dt, probes=[[0.1, 0.5], [0.0, -0.2]], solver=solver)
        assert run.solver == solver
        outs.append(simulate([run], dt, 3.0)["tank"])
    _assert_same_histories(*outs, 1e-9)


def test_full_modal_equals_direct_from_an_initial_surface(rect):
    """Free decay from a given surface ζ₀(x, y) under a simultaneous sway: modal = direct to
    round-off (consistency of the start from an elevation)."""
    outs = []
    dt = T1 / 50
    for solver in ("modal", "direct"):
        run = prepare(
            rect,
            Harmonic(1, 0.001, 4.0, ramp=1.0),
            dt,
            probes=[[0.0, 0.4]],
            initial_elevation=lambda x, y: 0.01 * np.sin(np.pi * y) + 0.003 * np.cos(2 * np.pi * y),
            solver=solver,
        )
        outs.append(simulate([run], dt, 2 * T1)["tank"])
    _assert_same_histories(*outs, 1e-9)


@pytest.mark.parametrize("dof", [0, 1, 2, 4])
def test_full_modal_equals_direct_cylinder(dof):
    """Tank of revolution (components m = 0, m = 1 cos, m = 1 sin sharing one modal model):
    surge, sway, heave, pitch — modal = direct to round-off."""
    m = tank(dict(type="cylinder", radius=0.5, height=1.0), 0.5, 0.5 / 12, position=(1.0, -0.5, 0))
    motion = Harmonic(dof, 0.002 if dof < 3 else 0.01, 5.0)
    dt = 0.02
    outs = []
    for solver in ("modal", "direct"):
        run = prepare(m, motion, dt, probes=[[0.3, 0.2]], solver=solver)
        outs.append(simulate([run], dt, 2.0)["tank"])
    _assert_same_histories(*outs, 1e-9)


def test_step_is_advance_by_one(rect):
    fe = rect.fe[None]
    mm = md.build_modal(fe, rect.mesh.grid[fe.dofs])
    nm = ModalNewmark(mm, 0.01)
    Q = np.random.default_rng(0).standard_normal((5, 6))
    s = nm.start(Q[0])
    sb, h = nm.advance(s, Q)
    for q in Q:
        s = nm.step(s, q)
    assert np.allclose(s.eta, sb.eta, rtol=1e-13, atol=0)
    assert np.allclose(h.eta[-1], sb.eta)
    assert s.t == pytest.approx(0.05)


# --------------------------------------------------------------------------- selection
def test_solver_selection():
    """auto: modal for an incompressible liquid with a free surface, direct for a compressible
    liquid or a full tank; "direct" is honoured; "modal" where it cannot apply is an input error."""
    geom = dict(type="rectangular", length=0.4, width=1.0, height=1.0)
    inc = tank(geom, 0.5, 0.1)
    comp = tank(geom, 0.5, 0.1, c=1500.0)
    full = tank(geom, 1.0, 0.1)
    assert choose_solver(inc) == "modal"
    assert choose_solver(inc, "direct") == "direct"
    assert choose_solver(comp) == "direct"
    assert choose_solver(full) == "direct"
    with pytest.raises(SloshInputError, match="compressible"):
        choose_solver(comp, "modal")
    with pytest.raises(SloshInputError, match="no free surface"):
        choose_solver(full, "modal")
    assert prepare(comp, Harmonic(1, 0.001, 5.0), 0.02).solver == "direct"


def test_case_solver_key(tmp_path):
    """tanks[i].solver in a case file reaches the run; a bad value is refused by the schema."""
    from pydantic import ValidationError

    from slosh_cli.config import load_case
    from slosh_cli.models.tanks import case_runs

    text = """\
name: s
simulation: {{duration: 0.1, dt: 0.02}}
tanks:
  - geometry: {{type: rectangular, length: 0.4, width: 1.0, height: 1.0}}
    fill: 0.5
    mesh: {{size: 0.1}}
    motion: {{type: harmonic, dof: sway, amplitude: 0.001, period: 2.0}}
    solver: {solver}
"""
    for solver, expected in (("auto", "modal"), ("direct", "direct"), ("modal", "modal")):
        p = tmp_path / f"{solver}.yaml"
        p.write_text(text.format(solver=solver))
        assert case_runs(load_case(p))[0].solver == expected
    assert Tank.model_fields["solver"].default == "auto"
    with pytest.raises(ValidationError):
        Tank.model_validate(
            dict(geometry=dict(type="rectangular", length=1, width=1, height=1), solver="fast")
        )


# --------------------------------------------------------------------------- damping
def test_tank_only_sloshing_damping_gives_its_decrement():
    """``tanks[i].damping`` in a tank-only free decay (``initial: {mode: 1}``): the logarithmic
    decrement 2πζ/√(1 − ζ²) within 2 % and the damped period 2π/(ω₁√(1 − ζ²)) within 0.5 %,
    ω₁ = √(g k tanh k h) (analytic); without damping the decrement is zero."""
    from slosh_cli.config import Case, validate
    from slosh_cli.models.tanks import case_runs
    from tests.vessel.reference import period_and_decrement

    def decay(zeta):
        case = validate(Case, {"name": "d", "simulation": {"duration": 12.0, "dt": 0.005},
                               "tanks": [{"name": "t", "geometry": {"type": "rectangular",
                                          "length": LX, "width": W, "height": 1.0},
                                          "fill": DEPTH, "mesh": {"size": W / 30},
                                          "damping": zeta,
                                          "initial": {"mode": 1, "amplitude": 0.01},
                                          "probes": [[0.0, W / 2]]}]})  # fmt: skip
        out = simulate(case_runs(case), 0.005, 12.0)
        return period_and_decrement(out["time"], out["t"]["probe_elevation"][:, 0])

    zeta = 0.04
    T, dec = decay(zeta)
    assert dec == pytest.approx(2 * np.pi * zeta / np.sqrt(1 - zeta**2), rel=0.02)
    assert T == pytest.approx(2 * np.pi / (W1 * np.sqrt(1 - zeta**2)), rel=0.005)
    assert abs(decay(0.0)[1]) < 1e-3


@pytest.mark.parametrize("key, value", [("damping", 0.05), ("modes", 10)])
def test_damping_and_reduced_models_need_the_modal_solver(key, value):
    """A compressible liquid is solved directly: ``damping`` or ``modes`` on it is an input error
    naming the key (exit 2 at the command line), in tank-only and in vessel runs."""
    from slosh_cli.config import Case, validate
    from slosh_cli.models.tanks import case_runs

    tank = {"name": "t", "geometry": {"type": "rectangular", "length": LX, "width": W,
            "height": 1.0}, "fill": DEPTH, "mesh": {"size": W / 8},
            "liquid": {"sound_speed": 1400.0}, key: value,
            "motion": {"type": "harmonic", "dof": "sway", "amplitude": 0.01,
                       "period": 1.0}}  # fmt: skip
    case = validate(Case, {"name": "d", "simulation": {"duration": 1.0, "dt": 0.01},
                           "tanks": [tank]})  # fmt: skip
    with pytest.raises(SloshInputError, match=rf"tanks\[0\]\.{key}: .*modal solver"):
        case_runs(case)
