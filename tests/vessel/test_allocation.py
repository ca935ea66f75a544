"""Thrust allocation: exact when feasible, never above a limit, direction and yaw priority."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from slosh_cli.vessel.allocation import Allocator, BoxAllocator

# two bow tunnels, two aft azimuths (the DP case layout)
POS = np.array([[30.0, 0.0], [26.0, 0.0], [-37.8, -5.0], [-37.8, 5.0]])
AZ = np.array([False, False, True, True])
FIXED = np.array([math.pi / 2, math.pi / 2, 0.0, 0.0])
LIM = np.array([1.5e5, 1.5e5, 3.0e5, 3.0e5])


@pytest.fixture(scope="module")
def alloc():
    return Allocator(POS, AZ, FIXED, LIM)


def within_limits(a, limit):
    return np.all(np.abs(a.thrust) <= limit * (1 + 1e-9))


def achievable(rng, scale=0.99):
    """τ = B u for unit forces inside the limits (a feasible command by construction; 0.99 is
    inside the 32-gon the LP uses for an azimuth circle)."""
    t = rng.choice([-1.0, 1.0], 4) * rng.uniform(0.5, 1.0, 4) * LIM * scale
    ang = rng.uniform(-math.pi, math.pi, 4)
    t[AZ] = np.abs(t[AZ])
    ang[~AZ] = FIXED[~AZ]
    fx, fy = t * np.cos(ang), t * np.sin(ang)
    return np.array([fx.sum(), fy.sum(), np.sum(POS[:, 0] * fy - POS[:, 1] * fx)])


def test_feasible_commands_delivered_exactly(alloc):
    rng = np.random.default_rng(3)
    n_lp = 0
    for _ in range(300):
        tau = achievable(rng)
        a = alloc.allocate(tau)
        assert within_limits(a, LIM)
        n_lp += a.saturated
        err = np.abs(a.tau - tau) / np.array([6e5, 6e5, 2.5e7])
        assert err.max() < 1e-6, (tau, a.tau)
        # the unit thrusts and angles themselves give τ
        fx, fy = a.thrust * np.cos(a.angle), a.thrust * np.sin(a.angle)
        back = np.array([fx.sum(), fy.sum(), np.sum(POS[:, 0] * fy - POS[:, 1] * fx)])
        assert np.abs(back - tau).max() / 2.5e7 < 1e-6
    assert n_lp > 0  # some of them needed the constrained solution, not only the pseudo-inverse


def test_pseudo_inverse_is_the_weighted_minimum_norm_solution(alloc):
    tau = np.array([1e4, -2e4, 3e5])
    u = alloc.pinv @ tau
    np.testing.assert_allclose(alloc.B @ u, tau, rtol=1e-12)
    # any null-space change increases Σ (u_i / T_i)²
    _, _, vt = np.linalg.svd(alloc.B)
    for v in vt[3:]:
        for eps in (1e3, -1e3):
            w = u + eps * v
            assert np.sum((w / alloc.T) ** 2) > np.sum((u / alloc.T) ** 2)


def test_fixed_units_analytic_capacity():
    # two main propellers at y = ±5, two tunnels at x = ±30: X cap 2T, Y cap 2T
    T = 1e5
    al = Allocator([[-30, -5], [-30, 5], [30, 0], [-30, 0]], [False] * 4,
                   [0.0, 0.0, math.pi / 2, math.pi / 2], [T] * 4)  # fmt: skip
    a = al.allocate([10 * T, 0.0, 0.0])
    np.testing.assert_allclose(a.tau, [2 * T, 0, 0], atol=1e-3 * T)
    # pure yaw: tunnels give ±T at ±30 m (60 T) and mains ±T at ∓5 (10 T)
    a = al.allocate([0.0, 0.0, 1e9])
    np.testing.assert_allclose(a.tau, [0, 0, 70 * T], rtol=1e-6, atol=1e-3 * T)
    # surge beyond capacity with a feasible yaw: yaw in full, surge scaled to what remains
    a = al.allocate([10 * T, 0.0, 5 * T])  # mains give X = 2T - |N|/5·... at most 2T − 0 with N
    assert a.tau[2] == pytest.approx(5 * T, rel=1e-6)
    assert a.tau[0] == pytest.approx(2 * T, rel=1e-6)  # tunnels supply the yaw, mains surge


def test_infeasible_keeps_horizontal_direction_and_yaw(alloc):
    rng = np.random.default_rng(5)
    for _ in range(100):
        d = rng.normal(size=2)
        tau = np.array([*(2e6 * d / np.linalg.norm(d)), rng.uniform(-2e6, 2e6)])
        a = alloc.allocate(tau)
        assert within_limits(a, LIM)
        assert a.saturated
        assert a.tau[2] == pytest.approx(tau[2], rel=1e-6)  # yaw priority
        cross = a.tau[0] * tau[1] - a.tau[1] * tau[0]
        assert abs(cross) <= 1e-6 * np.hypot(*tau[:2]) * np.hypot(*a.tau[:2]) + 1e-3
        assert a.tau[0] * tau[0] + a.tau[1] * tau[1] >= 0
        # best achievable: 1 % more of the horizontal force is infeasible
        more = np.array([1.01 * a.tau[0], 1.01 * a.tau[1], tau[2]])
        assert alloc.allocate(more).saturated


def test_direction_priority_scales_the_whole_command():
    al = Allocator(POS, AZ, FIXED, LIM, priority="direction")
    tau = np.array([3e6, 1e6, 4e7])
    a = al.allocate(tau)
    assert within_limits(a, LIM)
    s = a.tau / tau
    np.testing.assert_allclose(s, s[0], rtol=1e-6)
    assert 0 < s[0] < 1


def test_box_simple_form():
    box = BoxAllocator([3.0e5, 1.2e5, 9.7e6])
    a = box.allocate([1e5, -5e4, 2e6])
    np.testing.assert_array_equal(a.tau, [1e5, -5e4, 2e6])
    a = box.allocate([6e5, 1.2e5, -2e7])
    np.testing.assert_allclose(a.tau, [3e5, 6e4, -9.7e6])  # yaw clipped, (X, Y) halved
    a = BoxAllocator([3.0e5, 1.2e5, 9.7e6], "direction").allocate([6e5, 1.2e5, -2e7])
    np.testing.assert_allclose(a.tau, np.array([6e5, 1.2e5, -2e7]) * 9.7 / 20)


def test_rank_deficient_layout_is_refused():
    with pytest.raises(ValueError):
        Allocator([[30, 0], [-30, 0]], [False, False], [math.pi / 2] * 2, [1e5, 1e5])


big = st.floats(-1e9, 1e9, allow_nan=False, allow_infinity=False)


@settings(max_examples=150, deadline=None)
@given(st.tuples(big, big, st.floats(-1e11, 1e11, allow_nan=False, allow_infinity=False)))
def test_random_commands_never_nan_or_above_limits(tau):
    al = Allocator(POS, AZ, FIXED, LIM)
    a = al.allocate(np.array(tau))
    assert np.all(np.isfinite(a.thrust)) and np.all(np.isfinite(a.angle))
    assert np.all(np.isfinite(a.tau))
    assert within_limits(a, LIM)
    b = BoxAllocator([3.0e5, 1.2e5, 9.7e6]).allocate(np.array(tau))
    assert np.all(np.abs(b.tau) <= np.array([3.0e5, 1.2e5, 9.7e6]))


def test_consistency_unit_values_give_what_the_former_array_code_gave(alloc):
    """Consistency test (the merged implementation against the former one): ``unit_values``,
    now a wrapper of the per-step float form, gives what its former numpy code gave — written
    out here: fixed units their one component, azimuths |(u_x, u_y)| in the direction
    atan2(u_y, u_x), the previous angle kept at zero thrust — for 50 random extended commands
    (one azimuth at zero thrust in half of them). Tolerance 1e-14 relative (hypot and atan2 of
    the same two numbers)."""
    rng = np.random.default_rng(8)
    prev = rng.uniform(-math.pi, math.pi, 4)
    for k in range(50):
        u = rng.normal(size=alloc.B.shape[1]) * 1e5
        if k % 2:
            u[(alloc.owner == 3)] = 0.0
        first = alloc.comp == 0
        ux, uy = np.zeros(4), np.zeros(4)
        ux[alloc.owner[first]] = u[first]
        uy[alloc.owner[~first]] = u[~first]
        want_t = np.where(AZ, np.hypot(ux, uy), ux)
        want_a = np.where(AZ, np.arctan2(uy, ux), FIXED)
        want_a = np.where(AZ & (want_t <= 1e-9 * LIM), prev, want_a)
        thrust, angle = alloc.unit_values(u, prev)
        np.testing.assert_allclose(thrust, want_t, rtol=1e-14)
        np.testing.assert_allclose(angle, want_a, rtol=1e-14)
        if k % 2:
            assert angle[3] == prev[3]


def _program_solution(al, tau, weights, order):
    """The yaw-priority program of :meth:`Allocator._solve_lp` for the command ``tau`` with the
    L1 ``weights`` (k,), solved by HiGHS with its variables in the order ``order`` (a
    permutation of the k components, applied to v and s alike): the extended commands u [N]."""
    from scipy.optimize import linprog

    A_ub, b_ub, bounds, BT = al._lp_matrices()
    k = al.B.shape[1]
    fixed, g = np.array([0.0, 0.0, tau[2]]), np.array([tau[0], tau[1], 0.0])
    ref = np.maximum(np.abs(fixed) + np.abs(g), 1e-3 * np.abs(BT).sum(axis=1))
    A_eq = np.hstack([BT, np.zeros((3, k)), -g[:, None]]) / ref[:, None]
    c = np.concatenate([np.zeros(k), weights, [-1.0]])
    p = np.concatenate([order, k + order, [2 * k]])
    r = linprog(c[p], A_ub=A_ub[:, p], b_ub=b_ub, A_eq=A_eq[:, p], b_eq=fixed / ref,
                bounds=[bounds[i] for i in p], method="highs")  # fmt: skip
    assert r.status == 0
    x = np.empty(2 * k + 1)
    x[p] = r.x
    return x[:k] * al.T


def test_the_saturated_allocation_is_the_programs_one_optimum(alloc):
    """The twin stern azimuths (the same x) give the same Y and N for any split of their
    y-components: with equal L1 weights the program has an edge of optima, and HiGHS returns
    another end of it when its variables come in another order (checked below: in many of these
    commands, by up to tens of kN). With :func:`effort_weights` the optimum is one point: the
    three orders agree to 1e-6 N, and :meth:`Allocator.allocate` returns it."""
    from slosh_cli.vessel.allocation import EFFORT, effort_weights

    k = alloc.B.shape[1]
    orders = (np.arange(k), np.arange(k)[::-1], np.array([0, 1, 4, 5, 2, 3]))
    rng = np.random.default_rng(1)
    # the first: the command at which the compiled loop and the reference parted (10.05 s of
    # the stepped paper DP case, tests/kernels/test_alloc_lp.py)
    taus = [np.array([2300440.24844808, -2955140.16986496, 1617026.72698625])]
    while len(taus) < 60:
        d = rng.normal(size=2)
        tau = np.array([*(rng.uniform(1e5, 3e6) * d / np.linalg.norm(d)), rng.uniform(-4e6, 4e6)])
        if alloc.allocate(tau).saturated:
            taus.append(tau)
    ties = 0
    for tau in taus:
        equal = [_program_solution(alloc, tau, np.full(k, EFFORT), o) for o in orders]
        ties += max(np.max(np.abs(e - equal[0])) for e in equal) > 1.0
        u = [_program_solution(alloc, tau, effort_weights(k), o) for o in orders]
        for other in u[1:]:
            np.testing.assert_allclose(other, u[0], rtol=0, atol=1e-6)
        np.testing.assert_allclose(alloc.allocate(tau).u, u[0], rtol=0, atol=1e-6)
    assert ties >= 15  # the commands sit on the equal weights' edges of optima
