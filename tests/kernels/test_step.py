"""The vessel step's linear part (slosh_cli/kernels/step.py): the block-eliminated trapezoidal
step with fluid-memory states (:func:`memory_solve`, and its memory states made after the ship's,
:func:`memory_deferred`) against the dense Φ, P, Q it replaces in the compiled loop (the same
linear algebra by another route, computed here)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from slosh_cli.kernels.step import discretise, linear_step, memory_deferred, memory_solve
from slosh_cli.vessel.dynamics import params_from_database
from slosh_cli.vessel.hydro.database import load_database

DT = 0.02


@pytest.fixture(scope="module")
def memory_ship():
    return params_from_database(load_database("supply80"), radiation="memory")


def _apply(ms, x, u0, u1):
    """x₁ by the structured solve, as the compiled loop does it (loops written out)."""
    on, Sinv, K2, D, L, hB = ms
    ys = Sinv @ (2 * x[:12] + hB @ (u0 + u1) - K2 @ x[12:])
    r = 2 * x[12:]
    ym = np.empty(r.size)
    ym[0::2] = D[:, 0] * r[0::2] + D[:, 1] * r[1::2] - L[0::2] @ ys
    ym[1::2] = D[:, 2] * r[0::2] + D[:, 3] * r[1::2] - L[1::2] @ ys
    return np.concatenate([ys, ym]) - x


def test_memory_solve_is_the_trapezoidal_step(memory_ship):
    ls = linear_step(memory_ship, DT, "trapezoidal")
    ms = memory_solve(ls)
    assert ms[0] and ls.A.shape[0] == 12 + memory_ship.memory.n_states
    rng = np.random.default_rng(3)
    for _ in range(5):
        x = rng.normal(size=ls.A.shape[0]) * np.r_[np.ones(12), 1e3 * np.ones(ls.A.shape[0] - 12)]
        u0, u1 = rng.normal(size=(2, 12)) * 1e6
        ref = ls.Phi @ x + ls.P @ u0 + ls.Q @ u1
        got = _apply(ms, x, u0, u1)
        assert np.abs(got - ref).max() <= 1e-13 * np.abs(ref).max()


def test_memory_solve_applies_only_to_its_structure(memory_ship):
    assert not memory_solve(linear_step(memory_ship, DT, "exponential"))[0]
    plain = dataclasses.replace(memory_ship, memory=None)
    assert not memory_solve(linear_step(plain, DT, "trapezoidal"))[0]
    ls = linear_step(memory_ship, DT, "trapezoidal")
    A = ls.A.copy()
    A[12, 15] = 1e-3  # a coupling between two poles: not 2 × 2 block-diagonal
    Phi, P, Q = discretise(A, ls.B, DT, "trapezoidal")
    assert not memory_solve(dataclasses.replace(ls, A=A, Phi=Phi, P=P, Q=Q))[0]
    B = ls.B.copy()
    B[20, 3] = 1.0  # an input on a memory state
    assert not memory_solve(dataclasses.replace(ls, B=B))[0]


def test_consistency_memory_deferred_gives_the_memory_states_of_the_trapezoidal_step(memory_ship):
    ls = linear_step(memory_ship, DT, "trapezoidal")
    ms = memory_solve(ls)
    on, AL, ptr, col, val, Ma = memory_deferred(ls, ms)
    assert on and np.all(Ma == 0.0)
    N = ls.A.shape[0] - 12
    # each pole driven by one velocity: one entry per row, the rows of one velocity one run
    assert col.size == 6 and np.array_equal(col, np.arange(6, 12))
    assert np.array_equal(ptr, np.arange(0, N + 1, N // 6))
    L = np.zeros((N, 12))
    L[np.arange(N), np.repeat(col, np.diff(ptr))] = val
    assert np.array_equal(L, ms[4])
    D = ms[3]
    A_sm = ls.A[6:12, 12:]
    # the compiled loop's K2 x_m = −Δt A_sm D⁻¹ x_m (no memory state in the η̇ rows)
    Dinv = np.zeros((N, N))
    k = np.arange(0, N, 2)
    Dinv[k, k], Dinv[k, k + 1], Dinv[k + 1, k], Dinv[k + 1, k + 1] = D.T
    assert np.all(ms[2][:6] == 0.0)
    assert np.abs(ms[2][6:] + DT * A_sm @ Dinv).max() <= 1e-13 * np.abs(ms[2]).max()
    rng = np.random.default_rng(5)
    for _ in range(5):
        x = rng.normal(size=12 + N) * np.r_[np.ones(12), 1e3 * np.ones(N)]
        u0, u1 = rng.normal(size=(2, 12)) * 1e6
        ref = ls.Phi @ x + ls.P @ u0 + ls.Q @ u1  # the dense step
        xm = x[12:]
        z = np.empty(N)
        z[0::2] = D[:, 0] * 2 * xm[0::2] + D[:, 1] * 2 * xm[1::2] - xm[0::2]
        z[1::2] = D[:, 2] * 2 * xm[0::2] + D[:, 3] * 2 * xm[1::2] - xm[1::2]
        ys = ref[:12] + x[:12]
        got = z - L @ ys
        assert np.abs(got - ref[12:]).max() <= 1e-13 * np.abs(ref[12:]).max()
        mu_ref = A_sm @ ref[12:]
        mu = A_sm @ z - AL @ ys
        assert np.abs(mu - mu_ref).max() <= 1e-12 * np.abs(A_sm).max() * np.abs(ref[12:]).max()


def test_memory_deferred_applies_only_to_its_structure(memory_ship):
    ls = linear_step(memory_ship, DT, "trapezoidal")
    ms = memory_solve(ls)
    n = ls.A.shape[0]
    Ma, Mx = np.eye(6), np.zeros((6, n))
    on, *_, Ma_got = memory_deferred(ls, ms, Ma, Mx)
    assert on and np.array_equal(Ma_got, Ma)
    Mx[2, 20] = 1.0  # a tank load that depends on a memory state
    assert not memory_deferred(ls, ms, Ma, Mx)[0]
    L = ms[4].copy()
    L[5, 0] = 1e-3  # a memory state driven by two ship states: not by runs
    assert not memory_deferred(ls, (*ms[:4], L, *ms[5:]))[0]
    assert not memory_deferred(ls, memory_solve(linear_step(memory_ship, DT, "exponential")))[0]
    A = ls.A.copy()
    A[3, 20] = 1e-3  # a memory state in the η̇ rows
    assert not memory_solve(dataclasses.replace(ls, A=A))[0]
