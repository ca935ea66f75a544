"""Vessel model: lumped 1-DOF oscillator vs the analytic solution; supply80 free decay against
the constant-coefficient oscillator and, for the Cummins memory model, against the exact linear
solution of the frequency-dependent equation (inverse Fourier transform of the database's
frequency-domain response) — natural frequencies and the viscous roll damping written out from
the database arrays (tests/vessel/reference.py); M_RB against Fossen 2011 eq. 3.44 written out.
Consistency (two implementations compared): the linear/nonlinear split of the right-hand side
and the plain-float nonlinear terms; the exponential integrator against RK4."""

import math

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from slosh_cli.kernels.compiled import nonlinear_function
from slosh_cli.kernels.step import Kernel, StepLoads
from slosh_cli.vessel.dynamics import (
    interp_matrix,
    linear_system,
    nonlinear_input,
    params_from_database,
    params_lumped,
    rhs,
    rigid_body_mass,
)
from slosh_cli.vessel.hydro.database import load_database
from tests.rk4 import integrate
from tests.vessel import reference as ref

INTEGRATORS = ("rk4", "fast")


@pytest.fixture(scope="module")
def db():
    return load_database("supply80")


def run(p, x0, dt, n, integrator, tau_half=None, env_half=None):
    """(t, η and ν (N, 12), ν̇ (N, 6)) with either integrator (loads on the half-step grid)."""
    if integrator == "rk4":
        t, X, XD = integrate(p, x0, dt, n, tau_half, env_half)
    else:
        t, X, XD, _ = integrate_fast(p, x0, dt, n, _every_other(tau_half), _every_other(env_half))
    return t, X[:, :12], XD[:, 6:12]


def integrate_fast(p, x0, dt, n, tau=None, env=None, tau_linear=None):
    """The vessel kernel (exponential integrator) from x0 over n steps: (t, x, ẋ, x_WF)."""
    r = Kernel(p, dt).march(x0, n, loads=StepLoads(tau=tau, tau_wf=tau_linear, env=env))
    return r.t, r.x, r.xdot, r.x_wf


def _every_other(a):
    return None if a is None else a[::2]


@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_lumped_heave_spring_mass_damper_is_analytic(integrator):
    m, c, k = 2.0e6, 1.0e5, 4.0e6
    M, D, K = np.eye(6) * m, np.eye(6) * c, np.eye(6) * k
    free = np.array([False, False, True, False, False, False])
    p = params_lumped(M, D, K, free=free)
    z0 = 0.3
    dt, n = 0.01, 2000
    t, X, nd = run(p, p.initial_state([0, 0, z0, 0, 0, 0]), dt, n, integrator)
    wn = math.sqrt(k / m)
    zeta = c / (2 * math.sqrt(k * m))
    wd = wn * math.sqrt(1 - zeta**2)
    ref = z0 * np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t))
    assert np.max(np.abs(X[:, 2] - ref)) < 1e-8
    assert np.all(X[:, [0, 1, 3, 4, 5]] == 0.0)
    assert np.allclose(nd[:, 2], -(k * X[:, 2] + c * X[:, 8]) / m, atol=1e-10)


def _decay(db, dof, x0, radiation, integrator, dt=0.05, duration=40.0):
    free = np.zeros(6, bool)
    free[dof] = True
    wn = ref.natural_frequency(db, dof)
    p = params_from_database(db, radiation=radiation, omega_c=wn, free=free)
    eta0 = np.zeros(6)
    eta0[dof] = x0
    t, X, _ = run(p, p.initial_state(eta0), dt, int(duration / dt), integrator)
    return p, t, X[:, dof]


def _period_and_decrement(t, y):
    # zero up/down crossings (linear interpolation) → period; successive extrema → decrement
    s = np.sign(y)
    i = np.nonzero(s[:-1] * s[1:] < 0)[0]
    tc = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    period = 2 * np.mean(np.diff(tc[:5]))
    peaks = [np.max(np.abs(y[i[k] : i[k + 1] + 1])) for k in range(min(4, i.size - 1))]
    dec = np.mean(np.log(np.array(peaks[:-1]) / np.array(peaks[1:]))) * 2  # per full period
    return period, dec


DECAYS = [(2, 0.5), (3, 0.1), (4, 0.01)]


@pytest.mark.parametrize("integrator", INTEGRATORS)
@pytest.mark.parametrize("dof,x0", DECAYS)
def test_free_decay_constant_coefficients(db, dof, x0, integrator):
    """Constant A, B at ω_n (the paper's model) is the single-DOF damped oscillator:
    T_d = 2π/ω_n/√(1 − ζ²), ω_n = √(C/(M + A(ω_n))), decrement 2πζ/√(1 − ζ²), with the
    database's B(ω_n) plus, for roll, the default viscous b44 = 2·0.05·√((I44 + A44)C44)."""
    p, t, y = _decay(db, dof, x0, "constant", integrator)
    period, dec = _period_and_decrement(t, y)
    wn = ref.natural_frequency(db, dof)
    M = db.rigid_body_mass[dof, dof] + np.interp(wn, db.omega, db.added_mass[:, dof, dof])
    b_v = ref.viscous_roll_damping(db, 0.05) if dof == 3 else 0.0
    b = np.interp(wn, db.omega, db.radiation_damping[:, dof, dof]) + b_v
    zeta = b / (2 * math.sqrt(M * db.hydrostatic_stiffness[dof, dof]))
    dec_ref = 2 * math.pi * zeta / math.sqrt(1 - zeta**2)
    t_ref = 2 * math.pi / wn / math.sqrt(1 - zeta**2)
    assert abs(period / t_ref - 1) < 0.005, (period, t_ref)
    assert abs(dec / dec_ref - 1) < 0.03, (dec, dec_ref, zeta)


def exact_free_decay(db, dof, x0, t, b_viscous=0.0, w_max=20.0, n_w=40001):
    """Exact linear free decay of the single-DOF frequency-dependent equation from η(0) = x0,
    ν(0) = 0 and rest before (Cummins 1962): X(iω) = x0 [(M + A∞) iω + K(iω) + b_v] / Z(ω),
    Z = −ω²(M + A(ω)) + iω(B(ω) + b_v) + C, K(iω) = B + iω(A − A∞), and for a causal real
    response η(t) = (2/π) ∫₀^∞ Re X(iω) cos ωt dω (Re X ~ ω⁻⁴: the integral converges fast).
    A, B: cubic splines of the database; below ω_min B ∝ ω², A constant; above ω_max
    B ∝ ω⁻⁴, A − A∞ ∝ ω⁻² (Fossen 2011 §5.3.3 asymptotics) — nothing from the memory fit."""
    om = db.omega
    a_s = CubicSpline(om, db.added_mass[:, dof, dof])
    b_s = CubicSpline(om, db.radiation_damping[:, dof, dof])
    a_inf = db.added_mass_inf[dof, dof]
    w = np.linspace(1e-6, w_max, n_w)
    wc = np.clip(w, om[0], om[-1])
    A, B = a_s(wc), b_s(wc)
    lo, hi = w < om[0], w > om[-1]
    B[lo] *= (w[lo] / om[0]) ** 2
    B[hi] *= (om[-1] / w[hi]) ** 4
    A[hi] = a_inf + (A[hi] - a_inf) * (om[-1] / w[hi]) ** 2
    M = db.rigid_body_mass[dof, dof]
    C = db.hydrostatic_stiffness[dof, dof]
    K = B + 1j * w * (A - a_inf)
    X = (
        x0
        * ((M + a_inf) * 1j * w + K + b_viscous)
        / (-(w**2) * (M + A) + 1j * w * (B + b_viscous) + C)
    )
    return (2 / np.pi) * np.trapezoid(X.real * np.cos(np.outer(t, w)), w, axis=1)


@pytest.mark.parametrize("integrator", INTEGRATORS)
@pytest.mark.parametrize("dof,x0", DECAYS)
def test_free_decay_memory_matches_exact_frequency_dependent_solution(db, dof, x0, integrator):
    """The Cummins model against the exact solution of the frequency-dependent linear equation
    (not against the constant-coefficient oscillator: with heave ζ ≈ 0.15 and B(ω) falling by
    ±25 % over ±20 % of ω_n the decay is not that of the oscillator at ω_n — period −2.9 %,
    decrement +23 % for heave). Periods within 0.5 %, decrements within 3 %, the whole history
    within 1.5 % of the initial displacement (measured 1.04 % heave, 1.02 % pitch: the fit is
    constrained to be passive, which costs it band accuracy — A, B within 3.9 %, not 2.9 %;
    docs/vessel.md "Radiation"). Viscous roll damping: the default
    b44 = 2·0.05·√((I44 + A44(ω_φ))C44), written out."""
    p, t, y = _decay(db, dof, x0, "memory", integrator)
    b_v = ref.viscous_roll_damping(db, 0.05) if dof == 3 else 0.0
    exact = exact_free_decay(db, dof, x0, t[::4], b_v)
    period, dec = _period_and_decrement(t, y)
    period_ref, dec_ref = _period_and_decrement(t[::4], exact)
    assert abs(period / period_ref - 1) < 0.005, (period, period_ref)
    assert abs(dec / dec_ref - 1) < 0.03, (dec, dec_ref)
    assert np.max(np.abs(y[::4] - exact)) < 0.015 * x0


def _random_inputs(rng, p):
    """A random state (any heading), external load, current/wind (speed, direction) and ν_WF."""
    x = rng.normal(size=p.n_states) * 0.3
    x[5] = rng.uniform(-4, 4)
    tau = rng.normal(size=6) * 1e5
    env = (abs(rng.normal()), rng.uniform(-7, 7), 15 * abs(rng.normal()), rng.uniform(-7, 7))
    wf = rng.normal(size=6) * 0.2
    return x, tau, env, wf


def _full_params(db, radiation):
    cur = dict(a_frontal=90.0, a_lateral=400.0, length=80.0, c_x=0.06, c_y=0.7, rho=1025.0)
    wnd = dict(a_frontal=330.0, a_lateral=720.0, length=80.0, s_l=3.0, h_l=6.0)
    return params_from_database(
        db, radiation=radiation, current=cur, wind=wnd, roll_quadratic=1e8,
        linear_damping=[1e4, 2e4, 0, 0, 0, 3e5],
    )  # fmt: skip


@pytest.mark.parametrize("radiation", ["constant", "memory"])
def test_consistency_rhs_is_linear_system_plus_nonlinear_input(db, radiation):
    """Consistency test (compares two implementations of the same model): ``rhs`` (linear terms
    written in it, nonlinear terms from ``nonlinear_input``) against the matrices of
    ``linear_system`` + ``nonlinear_input`` (the split the exponential integrator uses), and the
    compiled ``nonlinear_function`` against the numpy ``nonlinear_input``, at 50 random states
    with waves, wind, current, quadratic roll damping and ν_WF. Tolerances: round-off of sums of
    ~10 terms of mixed magnitude (1e-12 relative; 1e-11 for the compiled form, whose sums run in
    another order)."""
    p = _full_params(db, radiation)
    A, B = linear_system(p)
    g = nonlinear_function(p)
    rng = np.random.default_rng(0)
    for _ in range(50):
        x, tau, env, wf = _random_inputs(rng, p)
        ref = rhs(0.0, x, p, tau, env, wf)
        u = nonlinear_input(x, p, env, wf)
        assert np.allclose(A @ x + B @ (u + np.r_[np.zeros(6), tau]), ref, rtol=1e-12, atol=1e-9)
        assert np.allclose(g(x[:12].tolist(), *env, wf.tolist()), u, rtol=1e-11, atol=1e-9)


def _rhs_in_one_piece(x, p, tau_ext, env, nu_wf):
    """The right-hand side as it was written before it was split into ``rhs`` and
    ``nonlinear_input`` (each term once, in one function; Fossen 2011 eqs. 6.2 and 5.61)."""
    from slosh_cli.environment.current import current_load, relative_velocity
    from slosh_cli.environment.wind import relative_wind, wind_load
    from slosh_cli.vessel.dynamics import coriolis_force
    from slosh_cli.vessel.kinematics import eta_dot

    eta, nu_t = x[:6], x[6:12]
    nu = nu_t - nu_wf
    tau = tau_ext - p.D_nu @ nu_t - p.G @ eta - p.D_L @ (nu_t - nu)
    nu_r = relative_velocity(nu, eta[5], env[0], env[1])
    tau = tau + current_load(nu_r, **p.current)
    tau = tau + wind_load(*relative_wind(nu, eta[5], env[2], env[3]), **p.wind)
    tau = tau - p.D_L @ nu_r
    tau[3] -= p.b44q * abs(nu_t[3]) * nu_t[3]
    tau = tau - coriolis_force(p.M_RB, nu) - coriolis_force(p.A_cor, nu_r)
    dx = np.empty_like(x)
    if p.memory is not None:
        dz, mu = p.memory.derivative(x[12:], nu_t)
        tau = tau - mu
        dx[12:] = dz
    dx[6:12] = p.M_inv @ tau
    dx[:6] = eta_dot(eta, nu_t)
    return dx


@pytest.mark.parametrize("radiation", ["constant", "memory"])
def test_consistency_one_rhs_gives_what_the_one_piece_rhs_gave(db, radiation):
    """Consistency test (the merged implementation against the former one): ``rhs``, now the
    linear terms plus ``nonlinear_input``, equals the right-hand side written in one piece
    (:func:`_rhs_in_one_piece`) at 50 random states with every term on — waves, wind, current,
    D_L on ν_r, quadratic roll damping, Coriolis, memory, ν_WF. Tolerance 1e-12 relative: the
    same terms summed in another order."""
    p = _full_params(db, radiation)
    rng = np.random.default_rng(3)
    for _ in range(50):
        x, tau, env, wf = _random_inputs(rng, p)
        want = _rhs_in_one_piece(x, p, tau, env, wf)
        got = rhs(0.0, x, p, tau, env, wf)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))


def test_consistency_fast_integrator_equals_rk4_with_all_nonlinear_terms(db):
    """Consistency test (compares two implementations: the exponential integrator and RK4 on
    ``rhs``). Waves, wind, current, quadratic roll damping, Coriolis, memory, a 0.3 rad heading
    and an initial heel, LF nonlinear terms on ν − ν_WF: the exponential integrator at
    Δt = 0.05 s and RK4 at Δt = 0.05 s agree within 1e-3 of each history's largest value."""
    from slosh_cli.environment.spectra import jonswap
    from slosh_cli.environment.waves import realise_sea
    from slosh_cli.vessel.dynamics import wave_loads

    p = _full_params(db, "memory")
    waves = realise_sea(
        lambda w: jonswap(w, 4.0, 8.7), (0.36, 2.9), 20, 0.9, np.random.default_rng(1),
        spreading=2, n_directions=3,
    )  # fmt: skip
    dt, n = 0.05, 1200
    th = 0.5 * dt * np.arange(2 * n + 1)
    t1, t2 = wave_loads(th, db, waves, 0.3)
    env = np.column_stack([0.5 + 0.1 * np.sin(0.01 * th), np.full(th.size, 1.5),
                           14 + 2 * np.sin(0.05 * th), np.full(th.size, 0.6)])  # fmt: skip
    x0 = p.initial_state([0, 0, 0.1, 0.05, 0.01, 0.3])
    # ν_WF on the half-step grid for RK4: the exact linear WF run at Δt/2 (the fast path
    # computes it itself, at Δt)
    *_, XL = integrate_fast(p, p.initial_state(), dt / 2, 2 * n, t1, tau_linear=t1)
    t, Xr, XDr = integrate(p, x0, dt, n, t1 + t2, env, nu_wf_half=XL[:, 6:12])
    Xr, NDr = Xr[:, :12], XDr[:, 6:12]
    _, Xf, XDf, _ = integrate_fast(p, x0, dt, n, (t1 + t2)[::2], env[::2], tau_linear=t1[::2])
    NDf = XDf[:, 6:12]
    scale = np.max(np.abs(Xr), axis=0)
    assert np.all(np.max(np.abs(Xf - Xr), axis=0) < 1e-3 * scale)
    assert np.all(np.max(np.abs(NDf - NDr), axis=0) < 1e-3 * np.max(np.abs(NDr), axis=0))


def test_rigid_body_mass_is_fossen_eq_3_44():
    """M_RB about CO for m, r_g = (x_g, y_g, z_g) and radii of gyration about the COG (principal
    axes along the body axes): Fossen 2011 eq. 3.44, [[m I, −m S(r_g)], [m S(r_g), I_b]], with
    I_b = I_g − m S²(r_g) by the parallel-axis theorem, written out entry by entry."""
    m, (xg, yg, zg), (rx, ry, rz) = 2.0e6, (-3.0, 0.5, 1.2), (6.0, 20.0, 21.0)
    ix = m * (rx**2 + yg**2 + zg**2)
    iy = m * (ry**2 + xg**2 + zg**2)
    iz = m * (rz**2 + xg**2 + yg**2)
    ixy, ixz, iyz = m * xg * yg, m * xg * zg, m * yg * zg
    want = np.array([
        [m, 0, 0, 0, m * zg, -m * yg],
        [0, m, 0, -m * zg, 0, m * xg],
        [0, 0, m, m * yg, -m * xg, 0],
        [0, -m * zg, m * yg, ix, -ixy, -ixz],
        [m * zg, 0, -m * xg, -ixy, iy, -iyz],
        [-m * yg, m * xg, 0, -ixz, -iyz, iz],
    ])  # fmt: skip
    np.testing.assert_allclose(rigid_body_mass(m, (xg, yg, zg), (rx, ry, rz)), want,
                               rtol=1e-14, atol=1e-6)  # fmt: skip


def test_frequency_response_is_the_steady_state_of_the_damped_oscillator():
    """``frequency_response`` (e^{+iωt}: x(t) = Re(X e^{iωt})) of a lumped vessel with diagonal
    mass m_j, damping c_j and stiffness k_j, against the steady state of m ẍ + c ẋ + k x = F cos ωt
    solved by hand: x = F [(k − mω²) cos ωt + cω sin ωt] / ((k − mω²)² + (cω)²) — below
    resonance the response lags the force, above it is nearly in opposition; the damping's sign
    decides the lag's sign (a conjugated X leads)."""
    from slosh_cli.vessel.dynamics import frequency_response

    m = np.array([2.0e6, 2.5e6, 3.0e6, 4.0e7, 5.0e8, 6.0e8])
    c = np.array([1.0e5, 2.0e5, 8.0e5, 3.0e6, 4.0e7, 5.0e6])
    k = np.array([4.0e5, 6.0e5, 2.0e7, 6.0e7, 9.0e8, 2.0e7])
    p = params_lumped(np.diag(m), np.diag(c), np.diag(k))
    omega = np.array([0.2, 0.5, 0.9, 1.6])
    F = np.tile(np.array([1.0e5, 2.0e5, 3.0e5, 1.0e6, 2.0e6, 3.0e6]), (omega.size, 1))
    X = frequency_response(p, omega, F)
    t = np.linspace(0.0, 20.0, 41)
    for n, w in enumerate(omega):
        d = (k - m * w * w) ** 2 + (c * w) ** 2
        wt = w * t[:, None]
        want = F[n] * ((k - m * w * w) * np.cos(wt) + c * w * np.sin(wt)) / d
        got = (X[n] * np.exp(1j * w * t[:, None])).real
        np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-12 * np.abs(want).max())


def test_coriolis_centripetal_terms_do_no_work_and_are_fossens_for_a_diagonal_inertia():
    """C(ν) ν of :func:`coriolis_force`: (i) νᵀ C(ν) ν = 0 for any symmetric inertia (C(ν)
    skew-symmetric, Fossen 2011 Theorem 3.2: the terms do no work), at 50 random M and ν; (ii)
    for a diagonal inertia diag(m11 … m66) (different translational masses: an added mass), the
    six rows written out from Fossen 2011 eqs. 3.63 and 6.46 — surge m33 q w − m22 r v, sway
    m11 r u − m33 p w, heave m22 p v − m11 q u, roll (m33 − m22) v w + (m66 − m55) q r, pitch
    (m11 − m33) w u + (m44 − m66) r p, yaw (m22 − m11) u v + (m55 − m44) p q (the Munk moment in
    the rotational rows)."""
    from slosh_cli.vessel.dynamics import coriolis_force

    rng = np.random.default_rng(7)
    for _ in range(50):
        a = rng.normal(size=(6, 6))
        M = a @ a.T + 6 * np.eye(6)
        nu = rng.normal(size=6)
        f = coriolis_force(M, nu)
        assert abs(nu @ f) < 1e-12 * np.linalg.norm(nu) * np.linalg.norm(f)
    m = np.array([3.0, 5.0, 7.0, 11.0, 13.0, 17.0])
    u, v, w, pp, q, r = nu = np.array([1.5, -0.7, 0.3, 0.2, -0.4, 0.6])
    want = np.array([
        m[2] * q * w - m[1] * r * v,
        m[0] * r * u - m[2] * pp * w,
        m[1] * pp * v - m[0] * q * u,
        (m[2] - m[1]) * v * w + (m[5] - m[4]) * q * r,
        (m[0] - m[2]) * w * u + (m[3] - m[5]) * r * pp,
        (m[1] - m[0]) * u * v + (m[4] - m[3]) * pp * q,
    ])  # fmt: skip
    np.testing.assert_allclose(coriolis_force(np.diag(m), nu), want, rtol=1e-14, atol=1e-14)


def test_consistency_interp_matrix_is_np_interp_entry_by_entry():
    """The whole-table interpolation of A(ω), B(ω) is numpy's np.interp of each entry, bit for
    bit: inside, at every tabulated frequency, below and above the table (clamped), NaN — one
    frequency at a time and all of them in one call (the frequency-domain batches)."""
    rng = np.random.default_rng(1)
    omega = np.sort(rng.uniform(0.1, 3.0, 40))
    table = rng.standard_normal((40, 6, 6)) * 1e7
    flat = table.reshape(40, -1)
    ws = [*rng.uniform(0.0, 3.5, 300), *omega, omega[0] - 1.0, omega[-1] + 1.0, np.nan]
    wants = []
    for w in ws:
        want = np.array([np.interp(w, omega, flat[:, k]) for k in range(36)]).reshape(6, 6)
        np.testing.assert_array_equal(interp_matrix(omega, table, w), want, err_msg=str(w))
        wants.append(want)
    np.testing.assert_array_equal(interp_matrix(omega, table, np.array(ws)), np.array(wants))
    one = interp_matrix(omega[:1], table[:1], np.array([0.0, 5.0]))
    np.testing.assert_array_equal(one, np.repeat(table[:1], 2, axis=0))
