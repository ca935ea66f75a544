"""Thruster units: propeller relations, actuator lag and rate limits, forces about CO."""

import math

import numpy as np
import pytest

from slosh_cli.vessel.thrusters import (
    KQ0,
    KT0,
    RHO,
    ThrusterState,
    ThrusterSystem,
    ThrusterUnit,
    force_3dof,
    thrust_load,
)


def unit(**kw):
    args = dict(name="u", kind="azimuth", position=[-37.8, -5.0, 4.0], max_thrust=2e6)
    args.update(kw)
    return ThrusterUnit(**args)


def test_thrust_and_power_at_max_rpm():
    u = unit()
    n = 150.0 / 60.0
    assert u.n_max == pytest.approx(n)  # 7 MW is not binding at 150 rpm with K_Q = 0.065
    assert u.thrust_at(n) == pytest.approx(RHO * 4.0**4 * KT0 * n * n, rel=1e-12)
    p = 2 * math.pi * n * RHO * 4.0**5 * KQ0 * n * n
    assert u.power_at(n) == pytest.approx(p, rel=1e-12)
    assert 6.0e6 < p < 7.0e6  # consistent with the paper's 7 MW motor
    assert u.thrust_at(-n) == pytest.approx(-u.thrust_at(n))
    assert u.limit == pytest.approx(u.thrust_at(n))  # rated 2 MN above the bollard pull


def test_power_limit_and_rated_thrust_cap():
    u = unit(max_power=1.0e6)
    n_p = (1.0e6 / (2 * math.pi * KQ0 * RHO * 4.0**5)) ** (1 / 3)
    assert u.n_max == pytest.approx(n_p, rel=1e-12)
    assert u.power_at(u.n_max) == pytest.approx(1.0e6, rel=1e-9)
    assert unit(max_thrust=1e5).limit == 1e5


@pytest.mark.parametrize("pitch", ["fixed", "controllable"])
def test_command_inverts_thrust(pitch):
    u = unit(pitch=pitch, max_thrust=3e5)
    for t in (-2.5e5, -1.0, 0.0, 7.0e4, 3e5):
        c = u.command_for(t)
        got = u.thrust_at(u.n_max, c) if pitch == "controllable" else u.thrust_at(c)
        assert got == pytest.approx(t, rel=1e-12, abs=1e-9)
    assert abs(u.command_for(1e9)) <= (u.pitch_ratio if pitch == "controllable" else u.n_max)


def test_controllable_pitch_thrust_linear_in_pitch_and_spinning_torque():
    u = unit(pitch="controllable")
    n = u.n_max
    assert u.thrust_at(n, 0.5) == pytest.approx(0.5 * u.thrust_at(n, 1.0))
    q_full = RHO * 4.0**5 * KQ0 * n * n
    assert u.torque_at(n, 1.0) == pytest.approx(q_full)
    assert u.torque_at(n, 0.0) == pytest.approx(0.1 * q_full)


def test_first_order_lag_time_constant():
    s = ThrusterSystem([unit(kind="tunnel", position=[30, 0, 3], max_thrust=1e6)])
    st = s.initial_state()
    c = np.array([2.0])
    dt = 0.01
    for _ in range(10):  # 0.1 s = one time constant
        st = s.step(st, c, st.angle, dt)
    assert st.c[0] == pytest.approx(2.0 * (1 - math.exp(-1.0)), rel=1e-12)
    assert st.angle[0] == pytest.approx(math.pi / 2)  # a tunnel never turns


def test_azimuth_rate_limit_and_shortest_way():
    s = ThrusterSystem([unit(max_angle_rate=math.radians(30.0))])
    st = ThrusterState(np.zeros(1), np.array([math.radians(170.0)]))
    target = np.array([math.radians(-170.0)])  # 20° away across ±180°
    st = s.step(st, np.zeros(1), target, 0.5)
    assert math.degrees(st.angle[0]) == pytest.approx(185.0)  # turned +15° the short way
    st = s.step(st, np.zeros(1), target, 1.0)
    assert math.degrees(st.angle[0]) % 360 == pytest.approx(190.0)


def test_forces_about_co():
    T = 1e5
    tunnel = force_3dof([T], [math.pi / 2], [[35.0, 0.0]])
    np.testing.assert_allclose(tunnel, [0, T, 35 * T], atol=1e-6)
    main = force_3dof([T], [0.0], [[-30.0, -5.0]])
    np.testing.assert_allclose(main, [T, 0, 5 * T], atol=1e-6)
    az = force_3dof([T], [math.radians(30)], [[-37.8, 5.0]])
    fx, fy = T * math.cos(math.radians(30)), T * math.sin(math.radians(30))
    np.testing.assert_allclose(az, [fx, fy, -37.8 * fy - 5.0 * fx], rtol=1e-12)


def test_bad_kind_is_refused():
    with pytest.raises(ValueError):
        unit(kind="pod")
    with pytest.raises(ValueError):
        unit(pitch="variable")


def test_thrust_load_roll_and_pitch_of_units_below_co():
    """The 6-DOF load of a unit at (l_x, l_y, l_z) is the moment r × F of its horizontal force
    F = (T cos α, T sin α, 0), written out: K = −l_z F_y, M = l_z F_x, N = l_x F_y − l_y F_x;
    no heave force. Two units summed; a leading time axis is kept."""
    T = np.array([[1e5, 2e5]])
    a = np.array([[math.radians(30.0), math.pi / 2]])
    pos = np.array([[-37.8, 5.0, 4.0], [30.0, -1.0, 3.0]])
    fx, fy = T[0] * np.cos(a[0]), T[0] * np.sin(a[0])
    m = np.cross(pos, np.column_stack([fx, fy, np.zeros(2)])).sum(0)
    want = [fx.sum(), fy.sum(), 0.0, m[0], m[1], m[2]]
    got = thrust_load(T, a, pos)
    assert got.shape == (1, 6)
    np.testing.assert_allclose(got[0], want, rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(got[0, 3], -(4.0 * fy[0] + 3.0 * fy[1]), rtol=1e-12)


def _two_units():
    return ThrusterSystem([unit(kind="tunnel", position=[30.0, 0.0, 3.0], max_thrust=1.5e5),
                           unit(kind="azimuth", position=[-37.8, 5.0, 4.0], max_thrust=3e5,
                                pitch="controllable")])  # fmt: skip


def test_consistency_per_step_float_methods_equal_the_unit_relations():
    """Consistency test (the closed loop's per-step forms against the readable relations): the
    plain-float thrust, commands and 6-DOF load equal each unit's ``thrust_at`` and
    ``command_for`` and the vectorised :func:`thrust_load` along 50 random actuator steps (one
    fixed-pitch tunnel, one CP azimuth). Tolerance 1e-14 relative (the same products in another
    order); loads 1e-12 (sums of terms of both signs)."""
    s = _two_units()
    st = s.initial_state()
    c, a = st.c.tolist(), st.angle.tolist()
    rng = np.random.default_rng(4)
    for _ in range(50):
        t_cmd = rng.uniform(-4e5, 4e5, 2)
        a_cmd = [math.pi / 2, rng.uniform(-math.pi, math.pi)]
        cc = s.commands_list(t_cmd.tolist())
        assert cc == pytest.approx(
            [u.command_for(t) for u, t in zip(s.units, t_cmd, strict=True)], rel=1e-14
        )
        c, a = s.step_list(c, a, cc, a_cmd, 0.05)
        th = s.thrust_list(c)
        want = [u.thrust_at(u.n_max, ci) if u.pitch == "controllable" else u.thrust_at(ci)
                for u, ci in zip(s.units, c, strict=True)]  # fmt: skip
        np.testing.assert_allclose(th, np.clip(want, -s.limit, s.limit), rtol=1e-14)
        assert np.all(np.abs(th) <= s.limit)
        np.testing.assert_allclose(s.load_list(th, a), thrust_load(th, a, s.position3),
                                   rtol=1e-12, atol=1e-6)  # fmt: skip
    h = s.histories(np.array([c]), np.array([a]))
    np.testing.assert_allclose(h["thrust"][0], th, rtol=1e-14)


def test_consistency_array_methods_give_what_the_former_array_code_gave():
    """Consistency test (the merged implementation against the former one): the array methods,
    now wrappers of the per-step float forms, give what their former numpy code gave — written
    out here: the exact lag c_cc + (c − c_cc) e^{−Δt/τ_m} toward the clipped command, the
    azimuth turn clipped to ±rate Δt along the shortest way, [X, Y, N] of the thrusts — along 50
    random steps. Tolerance 1e-14 relative (the same operations in scalar and array form)."""
    s = _two_units()
    st = s.initial_state()
    rng = np.random.default_rng(5)
    for _ in range(50):
        t_cmd = rng.uniform(-4e5, 4e5, 2)
        a_cmd = np.array([math.pi / 2, rng.uniform(-math.pi, math.pi)])
        cmd = s.commands(t_cmd, a_cmd)
        want_c = [u.command_for(t) for u, t in zip(s.units, t_cmd, strict=True)]
        np.testing.assert_allclose(cmd, want_c, rtol=1e-14)
        cc = np.clip(cmd, -s.c_max, s.c_max)
        c_want = cc + (st.c - cc) * np.exp(-0.05 / s.tau_m)
        d = np.mod(a_cmd - st.angle + math.pi, 2 * math.pi) - math.pi
        a_want = np.where(s.is_azimuth, st.angle + np.clip(d, -s.rate * 0.05, s.rate * 0.05),
                          st.angle)  # fmt: skip
        st = s.step(st, cmd, a_cmd, 0.05)
        np.testing.assert_allclose(st.c, c_want, rtol=1e-14)
        np.testing.assert_allclose(st.angle, a_want, rtol=1e-14)
        th = s.thrust(st)
        fx, fy = th * np.cos(st.angle), th * np.sin(st.angle)
        pos = s.position
        np.testing.assert_allclose(
            s.force(st), [fx.sum(), fy.sum(), np.sum(pos[:, 0] * fy - pos[:, 1] * fx)],
            rtol=1e-12, atol=1e-6,
        )  # fmt: skip
    n = s.shaft_speed(st)
    np.testing.assert_allclose(n, [st.c[0], s.units[1].n_max], rtol=1e-15)
    np.testing.assert_allclose(
        s.power(st), [s.units[0].power_at(n[0]), s.units[1].power_at(n[1], st.c[1])], rtol=1e-14
    )
