"""Closed-loop DP of supply80: calm-water set-point steps against the linear design, current
rejection by the integral action, the fast (exponential) closed loop against the RK4 one, the
environment ramp and outputs, and (slow) station keeping in the paper's baseline sea state."""

import math
from pathlib import Path

import numpy as np
import pytest
from scipy import signal

from slosh_cli.environment.current import current_load
from slosh_cli.kernels.closed_loop import axis_capacity, run_closed_loop
from slosh_cli.kernels.step import StepLoads
from slosh_cli.models.dp import build_dp
from slosh_cli.runs.ship import simulate_dp
from slosh_cli.vessel.allocation import Allocator, BoxAllocator
from slosh_cli.vessel.dp import mass_damping_3dof, natural_from_bandwidth
from slosh_cli.vessel.dynamics import params_from_database
from slosh_cli.vessel.hydro.database import load_database
from tests.rk4 import run_closed_loop_rk4, simulate_dp_rk4
from tests.vessel import reference

CASES = Path(__file__).resolve().parents[2] / "cases"
FREE3 = np.array([1, 1, 0, 0, 0, 1], bool)  # surge, sway, yaw: the 3-DOF LF design model


@pytest.fixture(scope="module")
def db():
    return load_database("supply80")


def rise_and_overshoot(t, y, final):
    r = y / final
    t10, t90 = t[np.argmax(r >= 0.1)], t[np.argmax(r >= 0.9)]
    return t90 - t10, r.max() - 1.0


def design_step(wn, zeta, t, integral=0.1):
    """Step response of the linear closed loop (K_p s + K_i)/(M s³ + (D + K_d)s² + K_p s + K_i)
    with the pole-placement gains = (ω² s + r ω³)/(s³ + 2ζω s² + ω² s + r ω³)."""
    num = [wn**2, integral * wn**3]
    den = [1, 2 * zeta * wn, wn**2, integral * wn**3]
    return signal.step(signal.lti(num, den), T=t)[1]


@pytest.mark.parametrize("axis,limits", [(0, [3.0e5, 1.2e5, 9.7e6]), (1, [1e7, 1e7, 1e9])])
def test_setpoint_step_matches_the_linear_design(db, axis, limits):
    """5 m step with no reference model (set-point jump), measured feedback: rise time (10–90 %)
    and overshoot within 10 % of the linear closed-loop design. Surge within the paper's
    limits; sway with unsaturated generalised actuators."""
    p = params_from_database(db, free=FREE3, omega_c=0.5)
    dt, T = 0.1, 250.0
    bw, z = (0.05, 0.05, 0.08), 0.9
    sp = np.zeros(3)
    sp[axis] = 5.0
    dp = build_dp(p, dt, max_force=limits, setpoint=sp, bandwidth=bw, damping_ratio=z,
                  reference=False, observer=False)  # fmt: skip
    H = run_closed_loop(p, p.initial_state(), dt, int(T / dt), dp)
    y = H["eta"][:, [0, 1][axis]]
    assert np.abs(H["tau_command"][:, axis]).max() < limits[axis]  # the linear regime
    wn = float(natural_from_bandwidth(bw[axis], z))
    t = H["time"]
    yd = design_step(wn, z, t)
    tr_d, os_d = rise_and_overshoot(t, yd, 1.0)
    tr, os_ = rise_and_overshoot(t, y, 5.0)
    assert tr == pytest.approx(tr_d, rel=0.10)
    assert os_ == pytest.approx(os_d, rel=0.10)
    assert np.abs(y / 5.0 - yd).max() < 0.02


def test_reference_model_step_is_followed(db):
    """With the third-order reference model and feedforward, the ship follows the reference
    model's own step response: rise time within 10 % of the analytic value."""
    p = params_from_database(db, free=FREE3, omega_c=0.5)
    dt, T = 0.1, 300.0
    wr = 0.04
    dp = build_dp(p, dt, max_force=[3.0e5, 1.2e5, 9.7e6], setpoint=(5.0, 0, 0),
                  bandwidth=(0.06, 0.06, 0.08), reference=(wr, wr, wr), observer=False)  # fmt: skip
    H = run_closed_loop(p, p.initial_state(), dt, int(T / dt), dp)
    t = H["time"]
    a = 3 * wr
    yd = signal.step(signal.lti([wr**3], [1, a, a * wr, wr**3]), T=t)[1]
    tr_d, os_d = rise_and_overshoot(t, yd, 1.0)
    tr, os_ = rise_and_overshoot(t, H["eta"][:, 0], 5.0)
    assert tr == pytest.approx(tr_d, rel=0.10)
    assert os_ < 0.02  # critically damped reference: no overshoot
    assert np.abs(H["eta"][:, 0] - 5 * yd).max() < 0.15


def _current_run(db, integral, T=700.0, dt=0.2):
    V, beta = 0.5, math.pi / 2  # beam current
    p = params_from_database(db, free=FREE3, omega_c=0.5, current=CUR)
    dp = build_dp(p, dt, max_force=[3.0e5, 1.2e5, 9.7e6], bandwidth=(0.08, 0.08, 0.1),
                  integral=integral, reference=False, observer=False)  # fmt: skip
    n = int(T / dt)
    env = np.tile([V, beta, 0.0, 0.0], (n + 1, 1))  # on the step grid
    return p, dp, run_closed_loop(p, p.initial_state(), dt, n, dp, StepLoads(env=env))


CUR = dict(a_frontal=100.0, a_lateral=430.0, length=80.0, c_x=0.06, c_y=0.7, rho=1025.0)


def test_constant_current_rejected_by_integral_action(db):
    p, dp, H = _current_run(db, 0.1)
    e = H["eta"][H["time"] > 600.0]
    assert np.abs(e[:, [0, 1]]).max() < 0.01  # zero steady error (m)
    assert np.abs(e[:, 5]).max() < 1e-4  # rad


def test_without_integral_the_offset_is_force_over_stiffness(db):
    """Control check that the rejection test can fail: no integral action leaves the static
    offset e = K_p⁻¹ F_c with F_c the current load at rest (analytic cross-flow drag)."""
    p, dp, H = _current_run(db, 0.0, T=300.0)
    F = current_load(np.array([0, -0.5, 0, 0, 0, 0.0]), **CUR)[[0, 1, 5]]
    assert F[1] == pytest.approx(0.5 * 1025 * 0.7 * 430 * 0.25, rel=1e-9)
    e_ss = np.linalg.solve(dp.controller.gains.Kp, F)
    got = H["eta"][-1][[0, 1, 5]]
    np.testing.assert_allclose(got[1], e_ss[1], rtol=0.05)
    assert got[1] > 0.2  # ≫ the 1 cm the integral action leaves


def test_design_mass_is_the_model_inertia(db):
    p = params_from_database(db, omega_c=0.5)
    M, D = mass_damping_3dof(p)
    assert M[0, 0] == pytest.approx(db.mass + p.A_c[0, 0])
    M0, _ = mass_damping_3dof(p, low_frequency=True)
    assert M0[1, 1] == pytest.approx(db.mass + db.added_mass[0][1, 1])


def test_consistency_fast_closed_loop_equals_rk4_in_the_baseline_sea():
    """Consistency test (compares two implementations; not an acceptance test): the production
    closed loop (exponential vessel step, thrust held over the step) and the RK4 reference on
    the same case — baseline sea, wind, current, four units, observer, start ramp, ν_WF — over
    40 s at Δt = 0.02 s agree within 1e-4 of each history's largest value (measured ≈ 2e-5),
    and the same controller, allocation and actuators see the same motions."""
    from slosh_cli.config.loader import load_case

    on = load_case(CASES / "dp_thrusters_on.yaml")
    on.vessel.wave_loads = "initial_heading"  # as the RK4 reference evaluates them
    F = simulate_dp(on, duration=40.0)
    R = simulate_dp_rk4(on, duration=40.0)
    # LF parts are small differences of the total and the WF motion: scaled by the total
    for k, ref in (("eta", "eta"), ("nu", "nu"), ("nu_dot", "nu_dot"), ("eta_wf", "eta"),
                   ("nu_lf", "nu"), ("tau_command", "tau_command"),
                   ("tau_delivered", "tau_delivered"), ("thrust", "thrust"),
                   ("eta_hat", "eta_hat"), ("tau_current", "tau_current"),
                   ("tau_wind", "tau_wind")):  # fmt: skip
        scale = np.abs(R[ref]).max(axis=0)
        err = np.abs(F[k] - R[k]).max(axis=0)
        assert np.all(err <= 1e-4 * scale + 1e-12), (k, err / np.maximum(scale, 1e-300))
    assert np.abs(F["eta"][:, :2]).max() > 0.2  # the ship moves: the comparison is not trivial


def _case_units():
    from slosh_cli.vessel.thrusters import ThrusterUnit

    return [ThrusterUnit("bow1", "tunnel", [30.0, 0.0, 3.0], 1.5e5),
            ThrusterUnit("bow2", "tunnel", [26.0, 0.0, 3.0], 1.5e5),
            ThrusterUnit("az_port", "azimuth", [-37.8, -5.0, 4.0], 3.0e5),
            ThrusterUnit("az_stbd", "azimuth", [-37.8, 5.0, 4.0], 3.0e5)]  # fmt: skip


def test_consistency_fast_closed_loop_equals_rk4_in_a_saturated_step(db):
    """Consistency test (compares two implementations: the exponential closed loop and the RK4
    one) in calm water, six DOF with the LF nonlinear terms, the case's four units and a
    20 m / 10 m / 0.1 rad step that saturates them (the allocation's linear program active
    ~20 % of the time): the horizontal motions within 1e-5 and every motion and the delivered
    force within 1e-3 of their largest values (measured: 1.4e-7 in x, y; 1.5e-4 in heave, whose
    scale is 9 mm)."""
    p = params_from_database(db, omega_c=0.5)
    dt, n = 0.05, 1200
    H = []
    for run in (run_closed_loop, run_closed_loop_rk4):
        dp = build_dp(p, dt, units=_case_units(), setpoint=(20.0, 10.0, 0.1), reference=False)
        H.append(run(p, p.initial_state(), dt, n, dp))
    F, R = H
    cmd = np.abs(F["tau_command"]).max(axis=0)
    sat = np.any(np.abs(F["tau_allocated"] - F["tau_command"]) > 1e-6 * cmd, axis=1)
    assert 0.05 < sat.mean() < 0.9  # saturated part of the time
    assert np.all(np.abs(F["thrust"]) <= np.array([1.5e5, 1.5e5, 3.0e5, 3.0e5]) * (1 + 1e-9))
    err = {k: np.abs(F[k] - R[k]).max(axis=0) / np.abs(R[k]).max(axis=0)
           for k in ("eta", "nu", "tau_delivered", "thrust")}  # fmt: skip
    assert np.all(err["eta"][[0, 1, 5]] < 1e-5), err["eta"]
    for k, e in err.items():
        assert np.all(e < 1e-3), (k, e)


def test_a_dp_system_run_twice_gives_the_same_result_and_is_not_changed(db):
    """The closed loop does not mutate the DPSystem it is given: two runs of the same object
    (reference model, observer, PID integral, the case's four units in a step that saturates
    them) give identical histories, equal to those of a run of a freshly built system, and the
    object's states — η_d, the observer state, the integral z — are those it was built with.
    Exact equality: the same arithmetic from the same state (a state carried over from the
    first run would change the second by the 20 m step's own size)."""
    p = params_from_database(db, omega_c=0.5)
    dt, n = 0.05, 400

    def build():
        return build_dp(p, dt, units=_case_units(), setpoint=(20.0, 10.0, 0.1))

    dp = build()
    ref0, obs0, z0 = dp.reference.x.copy(), dp.observer.z.copy(), list(dp.controller.z)
    runs = [run_closed_loop(p, p.initial_state(), dt, n, dp) for _ in range(2)]
    fresh = run_closed_loop(p, p.initial_state(), dt, n, build())
    assert np.abs(runs[0]["eta"][:, 0]).max() > 1.0  # the step was followed
    for k in ("eta", "nu", "tau_command", "tau_delivered", "eta_hat", "bias_hat", "thrust",
              "angle"):  # fmt: skip
        np.testing.assert_array_equal(runs[1][k], runs[0][k], err_msg=k)
        np.testing.assert_array_equal(fresh[k], runs[0][k], err_msg=k)
    np.testing.assert_array_equal(dp.reference.x, ref0)
    np.testing.assert_array_equal(dp.observer.z, obs0)
    assert dp.controller.z == z0


def test_environment_loads_start_with_the_ramp_and_outputs_are_the_applied_loads():
    """simulate_dp ramps the wave loads and the wind/current speeds over three peak periods
    (start_ramp), returns the loads it applied and the wave elevation; its WF part is the
    response of the linear model (M_RB + A(ω_p)) ν̇ + (B(ω_p) + B_v) ν + C η = τ_wave1 from rest,
    integrated in the test (reference.linear_time_response: database arrays, adaptive
    Dormand–Prince on a cubic spline of the returned τ_wave1), within 1e-3 of each DOF's largest
    value (measured 2.4e-5: the first-order hold on the 0.02 s step against the spline through
    the 0.1 s output samples)."""
    from slosh_cli.config.loader import load_case
    from slosh_cli.models.vessel import start_ramp

    on = load_case(CASES / "dp_thrusters_on.yaml")
    on.vessel.wave_loads = "initial_heading"  # the tables of wave_loads at the initial heading
    H = simulate_dp(on, duration=60.0)
    t = H["time"]
    Tr = 3 * 8.7
    assert H["attrs"]["start_ramp_s"] == pytest.approx(Tr)
    r = start_ramp(t, None, 2 * math.pi / 8.7)
    assert r[0] == 0.0 and r[t > Tr].min() == 1.0
    assert np.all(H["tau_wave1"][0] == 0.0) and np.all(H["tau_wind"][0] == 0.0)
    # the ramp factor is in the applied loads: τ1 / r is the full-amplitude load
    from slosh_cli.environment.waves import waves_from_config
    from slosh_cli.vessel.dynamics import wave_loads

    waves = waves_from_config(on.environment.waves, on.simulation.seed, heading=0.0)
    full, _ = wave_loads(t, load_database("supply80"), waves, 0.0)
    np.testing.assert_allclose(H["tau_wave1"], full * r[:, None], rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(H["wave_elevation"], waves.elevation(t), rtol=1e-12)
    db = load_database("supply80")
    x = reference.linear_time_response(db, t, H["tau_wave1"], 2 * math.pi / 8.7)
    wf = reference.to_ned(x, H["eta"][:, 5])
    scale = np.abs(wf).max(axis=0)
    assert np.all(np.abs(H["eta_wf"] - wf).max(axis=0) < 1e-3 * scale)
    assert np.all(np.abs(H["nu_wf"] - x[:, 6:]).max(axis=0) < 1e-3 * np.abs(x[:, 6:]).max(axis=0))
    # the WF part carries the wave-frequency heave; LF heave is small next to it
    late = t > 40.0
    assert np.std(H["eta_wf"][late, 2]) > 5 * np.std(H["eta_lf"][late, 2])
    assert np.std(H["eta_wf"][late, 2]) > 0.1


# --------------------------------------------------------------------------- slow: sea state
def wf_energy(H, t0):
    k = H["time"] > t0
    tc = H["tau_command"][k]
    fs = 1.0 / (H["time"][1] - H["time"][0])
    f, P = signal.welch(tc - tc.mean(0), fs=fs, nperseg=4096, axis=0)
    return P[2 * np.pi * f > 0.4].sum(0) * (f[1] - f[0])


@pytest.fixture(scope="module")
def sea_runs():
    from slosh_cli.config.loader import load_case

    on = load_case(CASES / "dp_thrusters_on.yaml")
    off = load_case(CASES / "dp_thrusters_off.yaml")
    return {
        "filtered": simulate_dp(on),
        "unfiltered": simulate_dp(on, observer=False),
        "off": simulate_dp(off),
    }


T_SETTLE = 600.0


@pytest.mark.slow
def test_station_keeping_one_hour(sea_runs):
    H = sea_runs["filtered"]
    k = H["time"] > T_SETTLE
    e = H["eta"][k]
    print(f"\nmean distance {np.hypot(e[:, 0], e[:, 1]).mean():.3f} m, mean offset "
          f"{e[:, [0, 1]].mean(0)} m, mean |psi| {math.degrees(np.abs(e[:, 5]).mean()):.3f} deg, "
          f"mean psi {math.degrees(e[:, 5].mean()):.4f} deg")  # fmt: skip
    assert np.hypot(e[:, 0], e[:, 1]).mean() < 1.0  # mean horizontal distance from set-point
    assert math.degrees(np.abs(e[:, 5]).mean()) < 1.0
    assert np.all(H["thrust"] <= H["unit_limits"] * (1 + 1e-9))


@pytest.mark.slow
def test_wave_filter_cuts_wave_frequency_thrust_by_10_db(sea_runs):
    f = wf_energy(sea_runs["filtered"], T_SETTLE)
    u = wf_energy(sea_runs["unfiltered"], T_SETTLE)
    db_ = 10 * np.log10(u / f)
    print(f"\nwave-frequency thrust reduction [dB] X, Y, N: {db_}")
    assert np.all(db_ >= 10.0), db_


@pytest.mark.slow
def test_thrusters_off_drifts_on_holds(sea_runs):
    on, off = sea_runs["filtered"], sea_runs["off"]
    d_off = np.hypot(off["eta"][-1, 0], off["eta"][-1, 1])
    assert d_off > 50.0  # drifts away
    # LF horizontal motion (2-min moving average) smaller with thrusters
    n = int(120.0 / (on["time"][1] - on["time"][0]))
    ker = np.ones(n) / n

    def lf_extent(H):
        x = np.convolve(H["eta"][:, 0], ker, "valid")
        y = np.convolve(H["eta"][:, 1], ker, "valid")
        return np.hypot(x - x[0], y - y[0]).max()

    print(
        f"\noff: final distance {d_off:.1f} m, LF extent on {lf_extent(on):.2f} m, "
        f"off {lf_extent(off):.1f} m"
    )
    assert lf_extent(on) < 0.1 * lf_extent(off)


def test_case_files_validate_and_plots_are_written(db, tmp_path):
    from slosh_cli.config.loader import load_case
    from slosh_cli.plots.dp import plot_dp

    on = load_case(CASES / "dp_thrusters_on.yaml")
    off = load_case(CASES / "dp_thrusters_off.yaml")
    assert on.thrusters.enabled and not off.thrusters.enabled
    assert len(on.thrusters.units) == 4
    H = simulate_dp(on, duration=2.0)
    assert H["thrust"].shape == (H["time"].size, 4)
    assert np.all(np.isfinite(H["power"])) and np.all(H["rpm"] <= 150.0 + 1e-9)
    files = plot_dp(H, tmp_path, others={"off": simulate_dp(off, duration=2.0)})
    assert all(f.stat().st_size > 1000 for f in files)


def test_axis_capacity_of_fixed_units_is_the_analytic_one():
    """Two mains at y = ±5 m, tunnels at x = ±30 m, each of capacity T: X and Y 2T alone, N 70T
    (tunnels ±T at ±30 m, mains ±T at ∓5 m) — by the compiled linear program of the DP loop."""
    T = 1e5
    al = Allocator([[-30, -5], [-30, 5], [30, 0], [-30, 0]], [False] * 4,
                   [0.0, 0.0, math.pi / 2, math.pi / 2], [T] * 4)  # fmt: skip
    np.testing.assert_allclose(axis_capacity(al), [2 * T, 2 * T, 70 * T], rtol=1e-12)


def test_consistency_axis_capacity_compiled_equals_highs():
    """The compiled programs against the reference's (scipy HiGHS) on 25 random layouts of 3–8
    azimuths, tunnels and mains, both priorities: rtol 1e-10; a box allocator's own."""
    rng = np.random.default_rng(7)
    done = 0
    while done < 25:
        m = int(rng.integers(3, 9))
        pos = np.column_stack([rng.uniform(-40, 40, m), rng.uniform(-8, 8, m)])
        kind = rng.integers(0, 3, m)  # 0 azimuth, 1 tunnel, 2 main
        fixed = np.where(kind == 1, math.pi / 2, 0.0)
        try:
            al = Allocator(pos, kind == 0, fixed, rng.uniform(0.5e5, 4e5, m),
                           "yaw" if done % 2 else "direction")  # fmt: skip
        except ValueError:  # rank < 3: refused
            continue
        np.testing.assert_allclose(axis_capacity(al), al.axis_capacity(), rtol=1e-10)
        done += 1
    box = BoxAllocator([1e5, 2e5, 3e6])
    np.testing.assert_array_equal(axis_capacity(box), box.axis_capacity())
