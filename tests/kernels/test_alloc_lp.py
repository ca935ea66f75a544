"""Consistency of the compiled linear program of the saturated thrust allocation
(slosh_cli.kernels.alloc_lp, an active-set method) with the reference, scipy's HiGHS on the same
program (slosh_cli.vessel.allocation.Allocator._solve_lp): the optimal scales α and β (rtol
1e-10), the delivered force, the objective, and every unit within its limit — on the paper's
four units (two bow tunnels, two azimuths aft) and on random layouts, for independent commands
(cold starts) and for slowly moving ones (warm starts, in and out of saturation). The thrust
vectors themselves are compared only where the optimum is unique: the paper's layout is
symmetric about the centre line, and some commands have several optimal allocations (one is
shown)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from slosh_cli.kernels.alloc_lp import allocator_solver, lp_arrays
from slosh_cli.vessel.allocation import EFFORT, Allocator, effort_weights

POS = np.array([[30.0, 0.0], [26.0, 0.0], [-37.8, -5.0], [-37.8, 5.0]])
AZ = np.array([False, False, True, True])
FIXED = np.array([math.pi / 2, math.pi / 2, 0.0, 0.0])
LIM = np.array([1.5e5, 1.5e5, 3.0e5, 3.0e5])
CASES = Path(__file__).resolve().parents[2] / "cases"


def _objective(al, u, alpha):
    """−α + ε Σ|u_j|/T_j: the program's objective at an allocation (its s_j = |v_j|)."""
    return -alpha + float(effort_weights(al.T.size) @ np.abs(np.asarray(u) / al.T))


def _check(al, solve, tau, prev=None):
    """One saturated command: HiGHS (allocate_list) against the compiled program; returns
    whether it was saturated."""
    ref = al.allocate_list([float(v) for v in tau], prev)
    if not ref[5]:
        return False
    u, thrust, _, out, scale, stats = solve(tau, prev)
    assert stats[3] == 0, "the compiled program failed"
    (a_ref, b_ref), (a, b) = ref[4], scale
    assert a == pytest.approx(a_ref, rel=1e-10, abs=1e-12)
    assert b == pytest.approx(b_ref, rel=1e-10, abs=1e-12)
    big = max(np.abs(tau).max(), 1.0)
    assert np.abs(out - np.array(ref[3])).max() <= 1e-10 * big  # the delivered force
    assert np.abs(out - al.B @ u).max() <= 1e-10 * big
    if al.priority == "yaw" and a > 0:  # [αX, αY, N]: the direction kept, the yaw in full
        want = np.array([a * tau[0], a * tau[1], tau[2]])
        assert np.abs(out - want).max() <= 1e-9 * big
    # the one optimum (effort_weights): the same commands, and so the same objective
    assert np.abs(u - np.array(ref[0])).max() <= 1e-9 * al.T.max()
    sig = a if (al.priority == "direction" or a > 0 or b == 1.0) else b
    sig_ref = a_ref if (al.priority == "direction" or a_ref > 0 or b_ref == 1.0) else b_ref
    assert _objective(al, u, sig) == pytest.approx(_objective(al, ref[0], sig_ref), abs=1e-10)
    assert np.all(np.abs(thrust) <= al.limit * (1 + 1e-12))  # every unit within its limit
    return True


def _capacity(al):
    return al.axis_capacity()


@pytest.mark.parametrize("priority", ["yaw", "direction"])
def test_consistency_compiled_lp_equals_highs_paper_layout(priority):
    """800 random commands up to 2.5 × each axis' capacity (cold and warm starts mixed)."""
    al = Allocator(POS, AZ, FIXED, LIM, priority)
    solve = allocator_solver(al)
    cap = _capacity(al)
    rng = np.random.default_rng(25)
    n_sat = sum(_check(al, solve, rng.uniform(-2.5, 2.5, 3) * cap) for _ in range(800))
    assert n_sat > 400


def test_consistency_compiled_lp_warm_starts_follow_a_moving_command():
    """A command moving slowly (as in a closed loop: a random walk of 1 500 steps around the
    capacity limit) — the warm starts from the last basis, in and out of saturation and of the
    β fallback."""
    al = Allocator(POS, AZ, FIXED, LIM)
    solve = allocator_solver(al)
    cap = _capacity(al)
    rng = np.random.default_rng(7)
    z = np.array([0.8, -0.5, 0.9])
    n_sat = 0
    prev = [math.pi / 2, math.pi / 2, 0.0, 0.0]
    for _ in range(1500):
        z = np.clip(z + rng.normal(0.0, 0.02, 3), -1.6, 1.6)
        n_sat += _check(al, solve, z * cap, prev)
    stats = solve(z * cap)[5]
    assert n_sat > 500
    assert stats[2] < 0.2 * stats[0]  # the warm start serves (cold starts are few)


def _random_layout(rng):
    m = int(rng.integers(3, 9))
    pos = np.column_stack([rng.uniform(-40, 40, m), rng.uniform(-8, 8, m)])
    kind = rng.integers(0, 3, m)  # 0 azimuth, 1 tunnel, 2 main
    az = kind == 0
    fixed = np.where(kind == 1, math.pi / 2, np.where(kind == 2, 0.0, 0.0))
    lim = rng.uniform(0.5e5, 4e5, m)
    return pos, az, fixed, lim


def test_consistency_compiled_lp_equals_highs_random_layouts():
    """15 random layouts (3–8 units of random kinds, positions and limits), 80 random commands
    each, both priorities."""
    rng = np.random.default_rng(11)
    layouts = 0
    n_sat = 0
    while layouts < 15:
        pos, az, fixed, lim = _random_layout(rng)
        for priority in ("yaw", "direction"):
            try:
                al = Allocator(pos, az, fixed, lim, priority)
            except ValueError:  # rank < 3: refused
                break
            solve = allocator_solver(al)
            cap = _capacity(al)
            for _ in range(80):
                n_sat += _check(al, solve, rng.uniform(-2.5, 2.5, 3) * cap)
        else:
            layouts += 1
    assert n_sat > 1000


def test_a_former_edge_of_optima_has_one_optimum():
    """A command of the DP storm (supply80 + the 50 m tank, t = 357.7 s) with α = 1 on the
    symmetric layout. HiGHS's optimum with the azimuths' thrusts exchanged and the tunnels'
    re-solved for the same force is another feasible allocation: with equal L1 weights it had the
    same objective (an edge of optima, whose ends the two solvers returned at will, and the closed
    loops' histories parted there). With :func:`~slosh_cli.vessel.allocation.effort_weights` it
    costs more, and the compiled program returns HiGHS's allocation itself."""
    al = Allocator(POS, AZ, FIXED, LIM)
    solve = allocator_solver(al)
    before = np.array([-585666.271398174, -180237.998722242, 2880835.3259053803])  # 0.02 s earlier
    tau = np.array([-584942.4816683364, -180831.5880774626, 2864693.446329133])
    prev = [math.pi / 2, math.pi / 2, -9.132025918614834, -9.326603190344699]
    assert _check(al, solve, before, prev)  # a warm start, as in the loop
    assert _check(al, solve, tau, prev)
    ref = al.allocate_list(tau.tolist(), prev)
    assert ref[4] == (1.0, 1.0)
    u = np.array(ref[0])
    other = u.copy()
    other[2:4], other[4:6] = u[4:6], u[2:4]  # port and starboard azimuths exchanged
    rest = tau - al.B[:, 2:] @ other[2:]  # what the two tunnels must give: Y and N
    other[:2] = np.linalg.solve(al.B[1:, :2], rest[1:])
    assert abs(rest[0]) < 1e-6 * np.abs(tau).max()  # surge: the azimuths' alone, unchanged
    assert np.abs(al.B @ other - tau).max() < 1e-8 * np.abs(tau).max()  # the same force …
    assert np.all(np.abs(other[:2]) <= LIM[:2])  # … feasible …
    assert np.abs(other - u).max() > 0.1 * LIM.max()  # … other thrusts …
    flat = np.full(al.T.size, EFFORT)  # … at the same cost with equal weights, more with these
    assert flat @ np.abs(other / al.T) == pytest.approx(flat @ np.abs(u / al.T), abs=1e-12)
    assert _objective(al, other, 1.0) > _objective(al, u, 1.0) + 1e-9
    np.testing.assert_allclose(solve(tau, prev)[0], u, rtol=0, atol=1e-6)


def test_lp_rows_and_cold_basis():
    """The program's rows: 32 per azimuth, the two L1 rows per component, the box rows of the
    fixed units, σ's bounds; the cold basis (x = 0) is nonsingular and x = 0 satisfies it."""
    al = Allocator(POS, AZ, FIXED, LIM)
    lp = lp_arrays(al)
    k = al.B.shape[1]
    n = 2 * k + 1
    assert lp["G"].shape == (32 * 2 + 2 * k + 2 * 2 + 2, n)
    W = lp["cold"]
    assert W.size == n and list(W[:3]) == [0, 1, 2]
    E = np.hstack([lp["BT"], np.zeros((3, k)), np.array([[0.0], [0.0], [1.0]])])
    A = np.vstack([E, lp["G"][W[3:] - 3]])
    assert np.linalg.matrix_rank(A) == n
    assert np.all(lp["h"][W[3:] - 3] == 0.0)  # active at x = 0
    # the 32-gon is inscribed: its vertices lie on the unit circle, so no solution exceeds it
    poly = lp["G"][:32, 2:4]  # the first azimuth's components (columns 2, 3)
    assert np.allclose(np.hypot(poly[:, 0], poly[:, 1]), 1.0)


def _paper_dp_step_case(duration=120.0, dt=None):
    """cases/paper/supply80_dp.yaml without its tank (a closed full tank: the direct solver,
    not the compiled loop), the set-point stepped to [30 m, −10 m, 20°] without the reference
    model: the units saturate in about half the steps, in and out; ``dt`` [s]: the step (None:
    the case's 0.02 s)."""
    from slosh_cli.config import Case, validate
    from slosh_cli.config.loader import load_case

    d = load_case(CASES / "paper" / "supply80_dp.yaml").model_dump(exclude_unset=True)
    d["tanks"] = []
    d["simulation"]["duration"] = duration
    d["thrusters"]["dp"]["setpoint"] = [30.0, -10.0, 20.0]
    d["thrusters"]["dp"]["reference"] = {"enabled": False}
    if dt is not None:
        d["simulation"]["dt"] = dt
    return validate(Case, d)


@pytest.mark.slow
def test_consistency_compiled_dp_loop_with_its_lp_equals_the_numpy_loop(monkeypatch):
    """120 s of the paper's DP case (four units, observer, waves, wind and current; the set-point
    stepped) at Δt = 0.05 s (2 400 steps: the units saturate in 57 % of them, in and out; the
    case's 0.02 s is the same loop over 2.5 × the steps, 32 s of test against 19 s): the compiled
    loop with its own linear program against the numpy loop with HiGHS — eta, nu and the DP
    histories to rtol 1e-10 — and the compiled loop never paused for HiGHS (called only at set-up
    and by the first control, in Python)."""
    from slosh_cli.runs.coupled import simulate_coupled

    calls = {"n": 0}
    solve = Allocator._solve_lp

    def counting(self, *a, **k):
        calls["n"] += 1
        return solve(self, *a, **k)

    monkeypatch.setattr(Allocator, "_solve_lp", counting)
    case = _paper_dp_step_case(dt=0.05)
    fast = simulate_coupled(case, compiled=True)
    n_fast = calls["n"]
    ref = simulate_coupled(case, compiled=False)
    n_ref = calls["n"] - n_fast
    saturated = np.any(np.abs(ref["tau_allocated"] - ref["tau_command"]) > 1.0, axis=1)
    assert saturated.mean() > 0.3 and not saturated.all()
    assert n_ref > 1000 and n_fast <= 8
    for k in ("eta", "nu", "tau_command", "tau_allocated", "tau_delivered", "thrust", "angle",
              "eta_hat", "bias_hat"):  # fmt: skip
        a, b = np.asarray(fast[k]), np.asarray(ref[k])
        assert np.max(np.abs(a - b)) <= 1e-10 * np.max(np.abs(b)), k
