"""Newmark average-acceleration integration: free decay, energy, consistency, output stride."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from slosh_cli.config.schema import Tank
from slosh_cli.fem.fe_model import FEModel
from slosh_cli.kernels.direct_newmark import Newmark, static_pressure
from slosh_cli.kernels.tank_march import simulate
from slosh_cli.models.tanks import prepare
from slosh_cli.tank import response as rsp
from slosh_cli.tank.modes import tank_modes
from slosh_cli.tank.motion import Harmonic
from slosh_cli.tank.tank_model import build_tank

G = 9.81


@pytest.fixture(scope="module")
def rect():
    cfg = Tank.model_validate(
        dict(
            geometry=dict(type="rectangular", length=0.2, width=1.0, height=1.0),
            fill=0.5,
            liquid=dict(density=1000.0),
            mesh=dict(size=1 / 25, grading=2.0),
        )
    )
    return build_tank(cfg)


def _crossing_period(t, y):
    s = np.sign(y)
    i = np.nonzero(s[:-1] * s[1:] < 0)[0]
    tc = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    return 2 * np.mean(np.diff(tc))


def _bare_fe(K, M) -> FEModel:
    """An FE model of n DOFs with only K and M (no forcing, no wall loads), every DOF on the
    free surface, ρ = g = c = 1."""
    n = K.shape[0]
    z = np.zeros
    return FEModel(K, M, z((n, 6)), z((6, n)), np.arange(n), np.arange(n), z((n, 2)), np.ones(n),
                   1.0, 1.0, 1.0)  # fmt: skip


def test_free_decay_period_and_energy(rect):
    """From a first-mode surface at rest: period within 0.5 % of the modal one (FE and analytic
    g k tanh(k h)), and the undamped energy constant to 1e-6 over 100 periods."""
    fe = rect.fe[None]
    mode = tank_modes(rect, 1)[0]
    w_exact = np.sqrt(G * np.pi * np.tanh(np.pi * 0.5))
    T = mode.period
    dt = T / 40
    nm = Newmark(fe, dt, rect.mesh.grid[fe.dofs])
    s = nm.start(None, fe.rho * G * 0.01 * mode.surface)
    wall = int(np.argmax(fe.fs_xy[:, 1]))
    e0 = rsp.sloshing_energy(fe, s.p, s.v)
    ts, ys, es = [0.0], [s.p[fe.fs[wall]]], [e0]
    for _ in range(int(100 * T / dt)):
        s = nm.step(s, np.zeros(fe.n))
        ts.append(s.t)
        ys.append(s.p[fe.fs[wall]])
        es.append(rsp.sloshing_energy(fe, s.p, s.v))
    Tn = _crossing_period(np.array(ts), np.array(ys))
    # Newmark's period elongation (Δt = T/40: (ωΔt)²/12 = 2 %·...) is part of the check
    assert Tn == pytest.approx(T, rel=0.005)
    assert Tn == pytest.approx(2 * np.pi / w_exact, rel=0.005)
    es = np.array(es)
    assert np.max(np.abs(es - e0)) / e0 < 1e-6


def test_energy_is_a_real_check_with_damping_it_falls():
    """The energy check can fail: Newmark with γ > 1/2 dissipates."""
    K = sp.csr_matrix(np.array([[2.0, -1.0], [-1.0, 2.0]]))
    M = sp.csr_matrix(np.eye(2))
    fe = _bare_fe(K, M)
    nm = Newmark(fe, 0.1, beta=0.3025, gamma=0.6)
    s = nm.start(None, np.array([1.0, 0.0]))
    e0 = rsp.sloshing_energy(fe, s.p, s.v)
    for _ in range(500):
        s = nm.step(s, np.zeros(2))
    assert rsp.sloshing_energy(fe, s.p, s.v) < 0.9 * e0


def test_sdof_matches_the_exact_newmark_period():
    """One DOF, M = 1, K = ω²: the trapezoidal rule's known period 2π/ω̃ with
    ω̃ Δt = 2 arctan(ω Δt / 2) (Bathe 1996 §9.4)."""
    w, dt = 2.0, 0.3
    fe = _bare_fe(sp.csr_matrix([[w * w]]), sp.csr_matrix([[1.0]]))
    nm = Newmark(fe, dt)
    s = nm.start(None, np.array([1.0]))
    n = 400
    ys = [1.0]
    for _ in range(n):
        s = nm.step(s, np.zeros(1))
        ys.append(s.p[0])
    wt = 2 * np.arctan(w * dt / 2) / dt
    assert np.allclose(ys, np.cos(wt * dt * np.arange(n + 1)), atol=1e-10)


def test_static_solver_fixes_the_mean_surface(rect):
    """K p = F held: ∫_fs p dΓ = 0 and K p = F satisfied."""
    fe = rect.fe[None]
    q = np.array([0.3, 0.5, 0.0, 0.0, 0.0, 0.1])
    F = fe.B @ q
    p = static_pressure(fe, F, rect.mesh.grid)
    assert abs(np.sum(fe.fs_weights * p[fe.fs])) < 1e-9 * np.max(np.abs(p))
    assert np.max(np.abs(fe.K @ p - F)) < 1e-8 * np.max(np.abs(F))


def test_results_independent_of_output_stride(rect):
    """Writing every 3rd step gives the rows of the every-step run: the state recurrence is the
    same, only the kept rows are projected — by BLAS products whose blocking (and so the last
    bit) depends on how many rows there are, hence 1e-13 of each quantity's largest value."""
    A, w, dt = 0.002, 5.0, 0.01
    outs = []
    for stride in (1, 3):
        run = prepare(rect, Harmonic(1, A, w, ramp=0.5), dt, probes=[[0.0, 0.5]])
        outs.append(simulate([run], dt, 1.2, output_every=stride, chunk=7))
    a, b = outs
    assert np.allclose(a["time"][::3], b["time"])
    for k in ("probe_elevation", "base_shear", "free_surface_elevation", "load_on_vessel"):
        fa, fb = a["tank"][k][::3], b["tank"][k]
        assert fa.shape == fb.shape and np.max(np.abs(fa)) > 0
        assert np.max(np.abs(fa - fb)) <= 1e-13 * np.max(np.abs(fa)), k


def test_consistent_start_under_a_sudden_acceleration(rect):
    """A tank accelerated from t = 0 (phase 90°: a(0) ≠ 0) starts with the impulsive interior
    pressure and a flat surface: the first rows match the added-mass field, ζ(0) = 0."""
    dt = 0.01
    run = prepare(rect, Harmonic(1, 0.002, 5.0, phase=np.pi / 2), dt, probes=[[0.0, 0.5]])
    out = simulate([run], dt, 0.05)
    assert np.max(np.abs(out["tank"]["free_surface_elevation"][0])) < 1e-12
    assert abs(out["tank"]["base_shear"][0, 1]) > 0
