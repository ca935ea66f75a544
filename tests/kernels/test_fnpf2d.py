"""The fully nonlinear σ-transformed reference solver of a 2D tank section
(slosh_cli/kernels/fnpf2d.py; docs/nonlinear.md §8).

Validation: the linear natural frequency ω² = g k tanh kh with second-order grid convergence;
the amplitude dependence of the free standing wave's frequency against Tadjbakhsh & Keller
(1960) on both sides of the critical depth kh = 1.058. Consistency (solver against solver): the
fast multimodal model against this reference in resonant forced sway. Run time: quick ≈ 1 s,
slow ≈ 12 s.
"""

from __future__ import annotations

import numpy as np
import pytest

from slosh_cli.kernels import fnpf2d as fp
from slosh_cli.kernels import nonlinear_tank as kt
from slosh_cli.tank.nonlinear import build_box, mode_set
from slosh_cli.tank.nonlinear import model as nm
from tests.tank.test_nonlinear_model import mean_period, tk_omega2

L = 1.0
K = np.pi / L


def free_run(grid, eps, periods, per=40):
    """Period-mean frequency ratio ω/ω_lin(exact) of the free first mode from ζ = (ε/k) cos kx."""
    w0 = np.sqrt(grid.g * K * np.tanh(K * grid.depth))
    T = 2 * np.pi / w0
    dt = T / per
    n = periods * per
    shape = np.cos(K * (grid.x + L / 2))
    _, Z, _ = fp.simulate(grid, eps / K * shape, np.zeros(grid.nx), dt, np.zeros((2 * n + 1, 2)))
    return T / mean_period(Z @ shape, dt)


def test_linear_frequency_converges_at_second_order():
    """ω of a small free wave (ε = 0.001) against g k tanh kh at kh = 1.5 on two grids: errors
    below 2 % and 0.5 % (measured −1.1 % on 17 × 7), ratio of the errors 3.2–4.8 (second
    order: 4)."""
    e = []
    for nx, nz in ((17, 7), (33, 13)):
        e.append(free_run(fp.Grid(L, 1.5 / K, nx, nz), 0.001, periods=3) - 1)
    assert abs(e[0]) < 2e-2 and abs(e[1]) < 5e-3
    assert 3.2 < e[0] / e[1] < 4.8, e


def test_energy_and_volume_of_a_steep_free_wave():
    """A steep free wave (ε = 0.15) over 3 periods: energy within 1e-3, volume ∫ζ within 1e-4 of
    the wave's ∫|ζ| (the scheme conserves neither exactly)."""
    grid = fp.Grid(L, 0.5, 33, 13)
    T = 2 * np.pi / np.sqrt(grid.g * K * np.tanh(K * 0.5))
    z0 = 0.15 / K * np.cos(K * (grid.x + L / 2))
    n = 3 * 40
    _, Z, P = fp.simulate(grid, z0, np.zeros(grid.nx), T / 40, np.zeros((2 * n + 1, 2)))
    E0, E1 = fp.energy(grid, Z[0], P[0]), fp.energy(grid, Z[-1], P[-1])
    assert abs(E1 / E0 - 1) < 1e-3
    w = np.full(grid.nx, grid.dx)
    w[[0, -1]] *= 0.5
    assert abs(w @ Z[-1]) < 1e-4 * (w @ np.abs(z0))


def test_consistency_the_banded_solve_is_the_sparse_system():
    """The potential the solver takes from its banded LU solves the sparse system of
    laplace_matrix (A φ = −Top ψ) to round-off, on a rough surface and potential, on three
    grids (the band's width and the reflected entries at the walls and the bottom)."""
    rng = np.random.default_rng(3)
    for nx, nz in ((9, 3), (33, 13), (20, 7)):
        g = fp.Grid(L, 0.4, nx, nz)
        zeta = 0.05 * np.cos(K * (g.x + L / 2)) + 0.01 * rng.standard_normal(nx)
        psi = 0.1 * rng.standard_normal(nx)
        A, Top = fp.laplace_matrix(g, zeta)
        phi = fp._potential(g, zeta, psi)
        b = -(Top @ psi)
        assert np.abs(A @ phi - b).max() < 1e-10 * np.abs(b).max()
        assert A.nnz > 5 * A.shape[0]  # the nine-point stencil, not a diagonal


@pytest.mark.slow
@pytest.mark.parametrize("kh", [0.9, 1.3, 3.0])
def test_reference_standing_wave_frequency_against_tadjbakhsh_keller(kh):
    """The ε² coefficient of ω(ε)/ω(0) − 1 (ε = 0.04, 0.08 with an ε⁴ term; ω(0) the solver's own
    small-amplitude frequency) within 5 % of Tadjbakhsh & Keller's ω₂ (measured −4.3 % at
    kh = 1.3; ten periods, the free second harmonic of the start not averaged out), two depths
    above and one below the critical depth (≈ 2.5 s each)."""
    grid = fp.Grid(L, kh / K, 33, 13)
    w0 = free_run(grid, 0.001, periods=3)
    eps = np.array([0.04, 0.08])
    r = np.array([free_run(grid, e, periods=10) for e in eps]) / w0 - 1
    c, _ = np.linalg.solve(np.column_stack([eps**2, eps**4]), r)
    ref = tk_omega2(kh)
    assert np.sign(c) == np.sign(ref)
    assert abs(c / ref - 1) < 0.05, (c, ref)


@pytest.mark.slow
def test_consistency_fast_model_against_the_reference_in_resonant_sway():
    """Sway at the first natural frequency from rest, h/L = 0.5, amplitude 3 mm (the wall
    elevation grows to 0.10 m, ζ/h = 0.2, over 8 periods): the fast model (12 modes) against the
    reference Richardson-extrapolated from the 33 × 13 and 49 × 17 grids, wall elevation within
    3 % of its peak (measured 2.1 %; the grids alone differ by 2.9 %) (≈ 4 s)."""
    h = 0.5
    w1 = np.sqrt(9.81 * K * np.tanh(K * h))
    T = 2 * np.pi / w1
    per, n = 60, 480
    dt = T / per
    t = np.arange(2 * n + 1) * dt / 2
    ax = 0.003 * w1**2 * np.sin(w1 * t)
    Z = []
    for nx, nz in ((33, 13), (49, 17)):
        g = fp.Grid(L, h, nx, nz)
        _, z, _ = fp.simulate(g, np.zeros(nx), np.zeros(nx), dt, np.column_stack([ax, 0 * ax]))
        Z.append(z[:, -1])
    ref = Z[1] + (Z[1] - Z[0]) / ((48 / 32) ** 2 - 1)
    box = build_box(L, 0.1, h, mode_set(12, 0))
    Q = np.zeros((2 * n + 1, 6))
    Q[:, 0] = ax
    S, _, _ = kt.simulate(box, nm.rest_state(box), dt, Q, with_loads=False)
    fast = S[:, : box.n_modes] @ np.cos(box.kappa * L)  # x = +L/2
    assert np.abs(ref).max() > 0.09
    assert np.abs(fast - ref).max() / np.abs(ref).max() < 0.03
