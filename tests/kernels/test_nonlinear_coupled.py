"""The coupled step of a ship with a nonlinear tank (slosh_cli.kernels.nonlinear_coupled):
the compiled loop against its numpy reference, the mechanical energy of the undamped unforced
system and its convergence, the Δt order, the equivalent-mechanical (Graham–Rodriguez) coupled
frequencies at a heavy liquid/ship mass ratio, and the amplitude dependence of the coupled
sloshing frequency against Tadjbakhsh & Keller in the weak-coupling limit.

A lumped ship in sway on a spring carries a rectangular tank swayed across its width (the
setting of Rognebakke & Faltinsen 2003, a hull section in sway with a tank; their hull's
hydrodynamics lumped into the mass and the spring here)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import eigh

from slosh_cli.config import Case, validate
from slosh_cli.kernels import compiled as cm
from slosh_cli.kernels import nonlinear_coupled as nc
from slosh_cli.kernels.closed_loop import DPControl
from slosh_cli.kernels.step import linear_step
from slosh_cli.models.vessel import params_from_case
from slosh_cli.runs.coupled import simulate_coupled
from slosh_cli.tank.nonlinear import model as nm
from slosh_cli.tank.nonlinear.basis import build_box, mode_set, with_dissipation
from tests.kernels.test_compiled import BOX, FAR, UNITS
from tests.tank.test_nonlinear_model import tk_omega2

G = 9.81
RHO = 1000.0
W, LX, H = 1.0, 0.2, 1.0  # tank width (the sway direction), length, height [m]


def _lumped(mv, K, dofs=("sway",)):
    mass = np.diag([1e5] * 6).astype(float)
    stiff = np.zeros((6, 6))
    mass[1, 1] = mv
    stiff[1, 1] = K
    return {"type": "lumped", "mass": mass.tolist(), "stiffness": stiff.tolist(),
            "dofs": list(dofs), "coriolis": False}  # fmt: skip


def _params(mv, K, dt):
    case = validate(Case, {"name": "t", "simulation": {"duration": 1.0, "dt": dt},
                           "vessel": _lumped(mv, K)})  # fmt: skip
    return params_from_case(case)


def march(box, mv, K, dt, T, y0=0.0, beta0=None):
    """Free vibration of the ship (sway y0 [m]) and the tank (surface β0, at rest) by the
    compiled loop: (t, X (rows × 12), β, β̇) every step."""
    p = _params(mv, K, dt)
    ls = linear_step(p, dt, "trapezoidal")
    n = ls.A.shape[0]
    ship = nc.ship_of(ls)
    x = p.initial_state([0, y0, 0, 0, 0, 0])[:, None].copy()
    u = np.zeros((12, 1))
    g = cm.nonlinear_function(p)
    gn = np.array(g(x[:12, 0].tolist(), 0, 0, 0, 0, [0] * 6))
    u[:, 0] = gn
    N = box.n_modes
    st = (np.zeros((1, N)), np.zeros((1, N)), np.zeros((1, N)))
    if beta0 is not None:
        st[0][0] = beta0
    nc.start_numpy(ship, x, u, [nc.tank_of(box, (0, 0, 0), n, compiled=False)], [st])
    steps = int(round(T / dt))
    out = nc.outputs_of(steps + 1, N)
    out[0][0], out[6][0], out[7][0] = x[:12, 0], st[0][0], st[1][0]
    z = np.zeros
    wv = cm.WaveTable(False, z(0), z(1, np.int64), z(0), z(0), z(0), z(0), z(0), z(0), z(2),
                      z((2, 6, 0)), z((2, 6, 0)), z((2, 6, 0)), z(0, np.int64), np.ones(6),
                      z(steps + 1))  # fmt: skip
    wk = nc.wave_work(wv)
    tabs = (z((0, 6)), z((0, 6)), z((0, 4)))
    nc.march(ship, x, u, gn.copy(), gn.copy(), np.zeros((2, 6)), np.zeros((6, 1)), tabs,
             cm.pack_nonlinear(p), wv, wk, nc.tank_of(box, (0, 0, 0), n, dt=dt), st, out, 0,
             steps, 0)  # fmt: skip
    assert out[-1][3] == 0
    return dt * np.arange(steps + 1), out[0], out[6], out[7]


def energy(box, mv, K, X, BE, BD):
    """Mechanical energy [J] of ship and liquid (earth frame, sway only): ½ m_v v² + ½ K y² +
    the liquid's kinetic energy ½ρ(V v_t² + 2 v_t Ṡ1_y + Rᵀ A R) (absolute potential
    v_t y + φ; ∫∇φ dQ = Ṡ1) and its potential energy ½ρg∫ζ² dA (tank axes: v_t = −v)."""
    Gy = (box.F * box.w) @ box.y
    out = []
    for x, b, bd in zip(X, BE, BD, strict=True):
        v, y = x[7], x[1]
        s = np.concatenate([b, nm.potential_amplitudes(box, b, bd)])
        out.append(0.5 * mv * v * v + 0.5 * K * y * y + 0.5 * RHO * box.volume * v * v
                   - RHO * v * (Gy @ bd) + nm.energy(box, s))  # fmt: skip
    return np.array(out)


# --------------------------------------------------------------------------- reference loop
def _case(model="nonlinear", dur=0.5, dt=0.01, **tank):
    t = {"name": "t", "model": model, "geometry": {"type": "rectangular", "length": LX,
         "width": W, "height": H}, "fill": 0.5, **tank}  # fmt: skip
    v = _lumped(RHO * LX * W * 0.5, 50.0, ["sway", "roll"])
    v["mass"][3][3] = 30.0
    v["stiffness"][3][3] = 900.0
    v["initial"] = {"eta": [0, 0.02, 0, 0.03, 0, 0]}
    return validate(
        Case,
        {
            "name": "t",
            "simulation": {"duration": dur, "dt": dt},
            "vessel": v,
            "tanks": [{**t, "probes": [[0, 0.45]]}],
        },
    )


@pytest.mark.parametrize(
    "tank",
    [
        {"nonlinear": {"transverse": 10}},
        {"nonlinear": {"transverse": 10, "breaking": {"onset_slope": 0.001}}, "damping": 0.05},
    ],
    ids=["viscous", "breaking"],
)
def test_compiled_loop_equals_the_numpy_reference(tank):
    """Ship in sway and roll with a 10-mode tank, 50 steps from a heeled, displaced start: the
    compiled loop and the numpy reference agree to rtol 1e-10 (vessel and tank rows) — with the
    default viscous damping of water, and with ζ = 0.05 and the breaking model acting from a
    slope of 0.001 (docs/nonlinear.md §12)."""
    case = _case(**tank)
    a = simulate_coupled(case, compiled=True)
    b = simulate_coupled(case, compiled=False)
    if "breaking" in tank["nonlinear"]:
        assert a["verdicts"]["t"][1].breaking is not None
    for k in ("eta", "nu", "nu_dot", "tau_tanks"):
        scale = np.max(np.abs(b[k]))
        assert np.max(np.abs(a[k] - b[k])) <= 1e-10 * scale, k
    for k in ("probe_elevation", "wall_loads", "mode_amplitudes"):
        scale = np.max(np.abs(b["tanks"]["t"][k]))
        assert np.max(np.abs(a["tanks"]["t"][k] - b["tanks"]["t"][k])) <= 1e-10 * scale, k


def test_consistency_compiled_loop_against_numpy_in_waves_wind_and_current():
    """supply80 with the baseline's slack 50 × 12 m oil tank (12 modes) heeled 0.1 rad in
    irregular beam waves with wind and current, 60 steps: the compiled loop (its per-step wave
    loads at the LF pose, the WF column with the tank linearised at rest, the nonlinear input
    iterated with the step's sensitivity) and the numpy reference agree to rtol 1e-10."""
    case = validate(Case, {
        "name": "w", "simulation": {"duration": 1.2, "dt": 0.02, "seed": 3, "ramp": 0.0},
        "vessel": {"database": "supply80", "initial": {"eta": [0, 0.3, 0, 0.1, 0, 0]}},
        "tanks": [{"name": "t", "model": "nonlinear", "fill": 0.5, "position": [0, 0, 1.5],
                   "geometry": {"type": "rectangular", "length": 50.0, "width": 12.0,
                                "height": 8.0}, "liquid": {"density": 820.0},
                   "probes": [[0.0, 5.9]]}],
        "environment": {"waves": {"spectrum": "jonswap", "hs": 3.0, "tp": 8.7,
                                  "direction_deg": 90},
                        "wind": {"speed": 13.79, "direction_deg": 90},
                        "current": {"speed": 0.5, "direction_deg": 90}},
    })  # fmt: skip
    a = simulate_coupled(case, compiled=True)
    b = simulate_coupled(case, compiled=False)
    assert a["attrs"]["kernel_loop"] == "compiled" and b["attrs"]["kernel_loop"] == "numpy"
    assert np.max(np.abs(b["eta_wf"])) > 0  # the WF column is in play
    for k in ("eta", "nu", "nu_dot", "tau_tanks", "eta_wf", "tau_wave1", "tau_wave2"):
        scale = np.max(np.abs(b[k]))
        assert np.max(np.abs(a[k] - b[k])) <= 1e-10 * scale, k
    for k in ("probe_elevation", "wall_loads", "mode_amplitudes", "validity_measures"):
        scale = np.max(np.abs(b["tanks"]["t"][k]))
        assert np.max(np.abs(a["tanks"]["t"][k] - b["tanks"]["t"][k])) <= 1e-10 * scale, k


@pytest.mark.parametrize("modes", [(0, 12, None), (4, 3, 5)])
def test_consistency_step_closure_against_numpy(modes):
    """The compiled step closure (one surface evaluation shared by the kinematic solve and the
    accelerations, the kinematic matrix applied explicitly) against its numpy reference, on a
    2D section and a 3D box at a steep surface (ζ/h ≈ 0.2) turning at ω: M_I, L₀, β̈'s b and H
    to rtol 1e-10, and R of the kinematic solve."""
    box = build_box(1.0, 0.6, 0.4, mode_set(*modes), G, RHO, 1.0)
    P = nc.nk.pack(box)
    n = box.n_modes
    rng = np.random.default_rng(4)
    k = np.arange(1, n + 1)
    beta = 0.08 * rng.standard_normal(n) / k
    bd = 0.2 * rng.standard_normal(n) / k
    lam = np.ascontiguousarray(box.omega**2)
    om = np.array([0.1, -0.2, 0.05])
    got = nc.tank_closure(P, beta, bd, om, 0.02, lam)
    ref = nc.tank_closure_numpy(box, beta, bd, om, 0.02, lam)
    for a, b in zip(got, ref, strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-12 * np.abs(b).max())
    R = nm.potential_amplitudes(box, beta, bd)
    np.testing.assert_allclose(nc.nk.potential(P, beta, bd), R, rtol=1e-10,
                               atol=1e-12 * np.abs(R).max())  # fmt: skip


# --------------------------------------------------------------------------- energy, order


def _box(n=10, depth=0.5):
    return build_box(LX, W, depth, mode_set(0, n), G, RHO, H)


def test_energy_of_the_undamped_system_is_kept_to_second_order():
    """Ship (m_v = m_l, spring at 1.5 s) started 3 cm off: sloshing to ζ/h ≈ 0.05; over 15 s
    the mechanical energy of ship and liquid drifts by less than 1.5e-4 at Δt = 0.02 s and the
    drift falls at least 4-fold with Δt/2 (measured 1.2e-4, 2.0e-5, 3.8e-6: rates 2.6, 2.4)."""
    box = _box()
    mv = box.mass
    K = mv * (2 * np.pi / 1.5) ** 2
    drift = []
    for dt in (0.02, 0.01):
        t, X, BE, BD = march(box, mv, K, dt, 15.0, y0=0.03)
        E = energy(box, mv, K, X[::25], BE[::25], BD[::25])
        drift.append(np.max(np.abs(E - E[0])) / E[0])
    assert np.max(np.abs(BE[:, 0])) > 0.02  # ζ/h ≈ 0.05: the nonlinear terms at work
    assert drift[0] < 1.5e-4, drift
    assert drift[0] / drift[1] > 4.0, drift


def test_time_step_order_is_two():
    """The modal amplitudes at t = 8 s against a Δt = 0.0025 s run: the error falls by 4 ± 0.8
    from Δt = 0.02 to 0.01 s (Newmark's second order; measured 4.04)."""
    box = _box()
    mv = box.mass
    K = mv * (2 * np.pi / 1.5) ** 2
    res = {}
    for dt in (0.02, 0.01, 0.0025):
        t, X, BE, BD = march(box, mv, K, dt, 8.0, y0=0.03)
        res[dt] = BE[-1]
    e1 = np.max(np.abs(res[0.02] - res[0.0025]))
    e2 = np.max(np.abs(res[0.01] - res[0.0025]))
    assert 3.2 < e1 / e2 < 4.8, (e1, e2)


# --------------------------------------------------------------------------- coupled frequencies
def graham_rodriguez(m_l, M_v, K, depth, count=80):
    """Coupled natural frequencies [rad/s] of a mass M_v on a spring K carrying a rectangular
    tank of width W (along the motion), liquid depth h and mass m_l, from the equivalent
    mechanical model of Graham & Rodriguez (1952; Ibrahim 2005 §6.2): sloshing masses
    m_n = m_l 8 tanh(k_n h) / ((2n−1)³ π³ h / W), k_n = (2n−1)π/W, ω_n² = g k_n tanh(k_n h)."""
    n = np.arange(1, count + 1)
    k = (2 * n - 1) * np.pi / W
    mn = m_l * 8 * np.tanh(k * depth) / ((2 * n - 1) ** 3 * np.pi**3 * depth / W)
    wn = np.sqrt(G * k * np.tanh(k * depth))
    N = count + 1
    M = np.zeros((N, N))
    Kk = np.zeros((N, N))
    M[0, 0] = M_v + m_l
    M[0, 1:] = M[1:, 0] = mn
    M[1:, 1:] = np.diag(mn)
    Kk[0, 0] = K
    Kk[1:, 1:] = np.diag(mn * wn**2)
    return np.sqrt(eigh(Kk, M, eigvals_only=True)), wn[0]


def peak_frequencies(t, y, count):
    """The ``count`` strongest spectral peaks [rad/s] of y(t) (Hann window, zero padding,
    parabolic interpolation of the log amplitude)."""
    from scipy.signal import find_peaks  # noqa: PLC0415  (scipy.signal only here)

    n = 1 << 20
    Y = np.abs(np.fft.rfft((y - y.mean()) * np.hanning(y.size), n=n))
    w = 2 * np.pi * np.fft.rfftfreq(n, t[1] - t[0])
    i, _ = find_peaks(Y)
    i = i[np.argsort(Y[i])[::-1][:count]]
    out = []
    for j in np.sort(i):
        a, b, c = np.log(Y[j - 1 : j + 2])
        out.append(w[j] + 0.5 * (a - c) / (a - 2 * b + c) * (w[1] - w[0]))
    return np.array(out)


def test_heavy_liquid_coupled_frequencies_are_graham_rodriguez():
    """Liquid / ship mass ratio 5, spring tuned to the first sloshing mode, free vibration from
    1 mm of sway (ζ/h ~ 1e-3): the two lowest coupled frequencies equal the Graham–Rodriguez
    model's within 1 % and the run stays bounded (no added-mass instability: the liquid's
    instantaneous inertia is in the ship's step)."""
    box = build_box(LX, W, 0.5, mode_set(0, 16), G, RHO, H)
    m_l = box.mass
    mv = m_l / 5.0
    _, w1 = graham_rodriguez(m_l, mv, 0.0, 0.5)
    K = mv * w1**2
    ref, _ = graham_rodriguez(m_l, mv, K, 0.5)
    t, X, BE, BD = march(box, mv, K, 0.01, 80.0, y0=1e-3)
    y = X[:, 1]
    assert np.max(np.abs(y)) < 3e-3
    w = peak_frequencies(t, y, 2)
    assert w == pytest.approx(ref[:2], rel=0.01), (w, ref[:2])


def coupled_shift(kh, ratio):
    """ε² coefficient of Ω(ε)/Ω(0) − 1 (fitted with an ε⁴ term, ε = k a = 0.04, 0.08) of the
    sloshing-dominated coupled frequency: a ship of m_l / ``ratio`` on a spring at 0.3 ω₁
    carrying the tank (h = kh W/π, 16 modes) started from its first mode, ship at rest."""
    depth = kh * W / np.pi
    box = build_box(LX, W, depth, mode_set(0, 16), G, RHO, H)
    k = box.kappa[0]
    mv = box.mass / ratio
    K = mv * (0.3 * box.omega[0]) ** 2
    T1 = 2 * np.pi / box.omega[0]
    dt = min(T1 / 80, 0.25 / box.omega[-1])  # ω_N Δt ≤ 0.25 (docs/nonlinear.md §5)
    w = []
    for eps in (1e-4, 0.04, 0.08):
        b0 = np.zeros(box.n_modes)
        b0[0] = eps / k
        t, X, BE, BD = march(box, mv, K, dt, 60 * T1, beta0=b0)
        w.append(peak_frequencies(t, BE[:, 0], 1)[0])
    eps = np.array([0.04, 0.08])
    r = np.array(w[1:]) / w[0] - 1
    c, _ = np.linalg.solve(np.column_stack([eps**2, eps**4]), r)
    return c


@pytest.mark.slow
@pytest.mark.parametrize("kh", [0.6, 1.57])
def test_coupled_sloshing_frequency_shifts_with_amplitude_as_tadjbakhsh_keller(kh):
    """The nonlinear shift of the coupled resonance (≈ 80 s each on the shared machine): the
    amplitude dependence of the sloshing-dominated coupled frequency has the sign of
    Tadjbakhsh & Keller's ω₂ — hardening below the critical depth (kh = 0.6), softening above
    (kh = π/2) — tends to it in the weak-coupling limit (liquid / ship mass ratio 0.01: within
    4 %; measured −2.9 %, +0.5 %) and departs from it as the coupling grows (ratio 0.05:
    measured −12.6 %, +5.3 %; the coupled theory's revision of the prescribed-motion one,
    Faltinsen & Timokha 2021, JFM 916 A60)."""
    ref = tk_omega2(kh)
    weak, strong = coupled_shift(kh, 0.01), coupled_shift(kh, 0.05)
    assert np.sign(weak) == np.sign(strong) == np.sign(ref)
    assert abs(weak / ref - 1) < 0.04, (weak, ref)
    assert abs(strong / ref - 1) > 2 * abs(weak / ref - 1), (strong, weak, ref)


# --------------------------------------------------------------------------- dissipation
def test_coupled_step_damps_a_free_wave_as_the_damped_oscillator():
    """A tank with ζ = 0.03 on every mode (docs/nonlinear.md §12) on a ship held by a stiff
    spring (ship mass 10⁴ m_l, natural period 0.05 s: the tank barely moves), the first mode
    released at ka = 0.002: β₁(t) against the damped oscillator's free decay e^(−ζωt)(cos ω_d t
    + ζ/√(1−ζ²) sin ω_d t) (analytic) within 1 % of β₀ over 10 periods at Δt = T₁/80 — the
    damping implicit in the step (D = 1/(1 + ¼Δt²Λ + ½Δtγ)); the error falls with Δt/2 (second
    order: ratio > 3; measured 0.63 %, 0.16 %, ratio 4.0)."""
    box = with_dissipation(_box(), 0.03)
    mv = 1e4 * box.mass
    K = mv * (2 * np.pi / 0.05) ** 2
    w, z = box.omega[0], 0.03
    T1 = 2 * np.pi / w
    b0 = np.zeros(box.n_modes)
    b0[0] = 0.002 / box.kappa[0]
    err = []
    for per in (80, 160):
        t, X, BE, BD = march(box, mv, K, T1 / per, 10 * T1, beta0=b0)
        wd = w * np.sqrt(1 - z * z)
        exact = (
            b0[0] * np.exp(-z * w * t) * (np.cos(wd * t) + z / np.sqrt(1 - z * z) * np.sin(wd * t))
        )
        err.append(np.abs(BE[:, 0] - exact).max() / b0[0])
    assert err[0] < 1e-2, err
    assert err[0] / err[1] > 3.0, err


# --------------------------------------------------------------------------- mixed tanks
def mixed_case(dt, duration, mv_ratio=0.2, y0=0.06):
    """A lumped ship in sway (m_v = ``mv_ratio`` × the liquids' mass, spring at 1.5 s) carrying
    the undamped 10-mode nonlinear box of :func:`_box` (breaking off) and an undamped linear
    upright cylinder (r = 0.3 m, 0.4 m of water) 0.5 m forward, started ``y0`` off."""
    m_box = RHO * LX * W * 0.5
    m_cyl = RHO * np.pi * 0.09 * 0.4
    mv = mv_ratio * (m_box + m_cyl)
    v = _lumped(mv, mv * (2 * np.pi / 1.5) ** 2)
    v["initial"] = {"eta": [0, y0, 0, 0, 0, 0]}
    box = {"name": "box", "model": "nonlinear", "geometry": {"type": "rectangular", "length": LX,
           "width": W, "height": H}, "fill": 0.5, "damping": 0.0,
           "nonlinear": {"transverse": 10, "breaking": {"enabled": False}}}  # fmt: skip
    cyl = {"name": "cyl", "geometry": {"type": "cylinder", "radius": 0.3, "height": 0.8},
           "fill": 0.5, "position": [0.5, 0, 0], "damping": 0.0}  # fmt: skip
    return validate(Case, {"name": "m", "simulation": {"duration": duration, "dt": dt},
                           "vessel": v, "tanks": [box, cyl]})  # fmt: skip


def mixed_energy(out):
    """Mechanical energy [J] of the rows of a mixed run (``keep_states``): the ship and the
    nonlinear box (:func:`energy`) plus the linear tank's liquid — the quadratic form of
    :func:`slosh_cli.models.energy.coupled_energy` less the ship's own ½ m_v v² + ½ K y²."""
    from types import SimpleNamespace

    from slosh_cli.models.energy import coupled_energy

    setup = out["setup"]
    p = setup.p
    mv, K = float(p.M_RB[1, 1] + p.A_c[1, 1]), float(p.G[1, 1])
    box = setup.tanks[0].box
    st = out["nonlinear_states"]["box"]
    v, y = out["nu"][:, 1], out["eta"][:, 1]
    X = np.zeros((len(v), 12))
    X[:, 1], X[:, 7] = y, v
    e_nl = energy(box, mv, K, X, st["beta"], st["beta_dot"])
    lin = SimpleNamespace(p=p, tanks=setup.linear, runs=setup.runs)
    e_lin = coupled_energy(lin, out["eta"], out["nu"], out["tank_states"])
    return e_nl + e_lin - (0.5 * mv * v * v + 0.5 * K * y * y)


def test_energy_of_an_undamped_mix_of_linear_and_nonlinear_tanks_is_kept_to_second_order():
    """The ship (m_v = 0.2 × the liquids: a heavy liquid/ship mass ratio 5) with the nonlinear
    box and the linear cylinder (docs/nonlinear.md, "Mixed tanks"), started 6 cm off (ζ/h ≈
    0.03 in the box): over 15 s the mechanical energy of ship and both liquids drifts by less
    than 1.5e-4 at Δt = 0.02 s and
    falls at least 4-fold with Δt/2 (the linear tank's part is a quadratic invariant the
    trapezoidal rule keeps; the nonlinear tank's is second order); the liquids exchange energy
    with the ship. Drops or double-counts of the linear tanks' closure break the balance."""
    drift = []
    for dt in (0.02, 0.01):
        out = simulate_coupled(mixed_case(dt, 15.0), keep_states=True)
        assert out["attrs"]["kernel_loop"] == "numpy"
        E = mixed_energy(out)[:: int(round(0.25 / dt))]
        drift.append(np.max(np.abs(E - E[0])) / E[0])
        ship = 0.5 * (out["setup"].p.M_RB[1, 1] * out["nu"][:, 1] ** 2
                      + out["setup"].p.G[1, 1] * out["eta"][:, 1] ** 2)  # fmt: skip
        assert np.min(ship) < 0.5 * ship[0]  # the liquids take the ship's energy and give it back
    b = out["nonlinear_states"]["box"]["beta"]
    assert np.max(np.abs(b[:, 0])) > 0.01  # ζ/h of a few %: the nonlinear terms at work
    assert np.max(np.abs(out["tanks"]["cyl"]["base_shear"][:, 1])) > 0
    assert drift[0] < 1.5e-4, drift
    assert drift[0] / drift[1] > 4.0, drift


@pytest.mark.slow
def test_time_step_order_of_a_mix_is_two():
    """The mixed system of :func:`mixed_case` over 8 s against a Δt = 0.0025 s run, on the rows
    every 0.02 s: the largest errors of the ship's sway, the nonlinear box's amplitudes and
    the linear cylinder's base shear fall by 4 ± 0.8 from Δt = 0.02 to 0.01 s (Newmark's second
    order; measured 4.19, 4.15, 4.00; ≈ 20 s of the compiled loop with set-up)."""
    res = {}
    for dt in (0.02, 0.01, 0.0025):
        out = simulate_coupled(mixed_case(dt, 8.0))
        s = int(round(0.02 / dt))
        res[dt] = (out["eta"][::s, 1], out["tanks"]["box"]["mode_amplitudes"][::s],
                   out["tanks"]["cyl"]["base_shear"][::s, 1])  # fmt: skip
    for k in range(3):
        e1 = np.max(np.abs(res[0.02][k] - res[0.0025][k]))
        e2 = np.max(np.abs(res[0.01][k] - res[0.0025][k]))
        assert 3.2 < e1 / e2 < 4.8, (k, e1, e2)


def test_consistency_compiled_mix_against_numpy_in_waves_wind_and_current():
    """The baseline's slack 50 × 12 m oil tank nonlinear (12 modes) and a damped linear upright
    cylinder of water aft, supply80 heeled 0.1 rad in irregular beam waves with wind and current,
    60 steps: the compiled loop (the cylinder's packed modes stepped inside it, its constant
    closure in the step's 6 × 6 system, both columns) and the numpy reference (the cylinder's
    TankSet) agree to rtol 1e-10 — vessel rows, both tanks' rows and fields."""
    case = validate(Case, {
        "name": "w", "simulation": {"duration": 1.2, "dt": 0.02, "seed": 3, "ramp": 0.0},
        "vessel": {"database": "supply80", "initial": {"eta": [0, 0.3, 0, 0.1, 0, 0]}},
        "tanks": [{"name": "t", "model": "nonlinear", "fill": 0.5, "position": [0, 0, 1.5],
                   "geometry": {"type": "rectangular", "length": 50.0, "width": 12.0,
                                "height": 8.0}, "liquid": {"density": 820.0},
                   "nonlinear": {"transverse": 12}, "probes": [[0.0, 5.9]]},
                  {"name": "c", "fill": 0.4, "position": [-31.0, 0, 1.5], "damping": 0.02,
                   "geometry": {"type": "cylinder", "radius": 2.5, "height": 5.0},
                   "probes": [[0.0, 2.4]], "wall_probes": [[2.5, 0.0, 1.0]]}],
        "environment": {"waves": {"spectrum": "jonswap", "hs": 3.0, "tp": 8.7,
                                  "direction_deg": 90},
                        "wind": {"speed": 13.79, "direction_deg": 90},
                        "current": {"speed": 0.5, "direction_deg": 90}},
        "outputs": {"field_interval": 0.1},
    })  # fmt: skip
    a = simulate_coupled(case, compiled=True)
    b = simulate_coupled(case, compiled=False)
    assert a["attrs"]["kernel_loop"] == "compiled" and b["attrs"]["kernel_loop"] == "numpy"
    assert np.max(np.abs(b["eta_wf"])) > 0  # the WF column is in play
    for k in ("eta", "nu", "nu_dot", "tau_tanks", "eta_wf", "tau_wave1", "tau_wave2"):
        scale = np.max(np.abs(b[k]))
        assert np.max(np.abs(a[k] - b[k])) <= 1e-10 * scale, k
    for name in ("t", "c"):
        ta, tb = a["tanks"][name], b["tanks"][name]
        assert set(ta) == set(tb), name
        for k, v in tb.items():
            scale = np.max(np.abs(v)) if np.size(v) else 0.0
            assert np.max(np.abs(ta[k] - v), initial=0.0) <= 1e-10 * scale, (name, k)
    assert np.max(np.abs(b["tanks"]["c"]["base_shear"])) > 0
    assert b["tanks"]["c"]["field_time"].size == 13


# --------------------------------------------------------------------------- DP
#: DP with the units, the far set-point (the allocation saturates: its linear program) and the
#: simple form of the vessel kernel's DP tests
DP_THRUSTERS = {
    "units-saturated": {"units": UNITS, "dp": FAR},
    "units-reference-model": {"units": UNITS},
    "box-unfiltered": {"max_force": BOX, "dp": {**FAR, "observer": {"enabled": False}}},
}  # fmt: skip
DP_KEYS = ("eta", "nu", "nu_dot", "tau_tanks", "eta_wf", "tau_command", "tau_allocated",
           "tau_delivered", "eta_ref", "eta_hat", "nu_hat", "bias_hat", "thrust", "angle",
           "tau_thrust")  # fmt: skip


def _dp_case(thrusters, duration=2.0, linear_too=False):
    """supply80 with the baseline's slack oil tank nonlinear (12 modes; ``linear_too``: and the
    damped linear cylinder of the mix test above) in irregular beam waves, wind and current
    under DP (``thrusters``), heeled 0.1 rad, Δt = 0.02 s."""
    tanks = [{"name": "t", "model": "nonlinear", "fill": 0.5, "position": [0, 0, 1.5],
              "geometry": {"type": "rectangular", "length": 50.0, "width": 12.0, "height": 8.0},
              "liquid": {"density": 820.0}, "nonlinear": {"transverse": 12},
              "probes": [[0.0, 5.9]]}]  # fmt: skip
    if linear_too:
        tanks.append({"name": "c", "fill": 0.4, "position": [-31.0, 0, 1.5], "damping": 0.02,
                      "geometry": {"type": "cylinder", "radius": 2.5, "height": 5.0},
                      "probes": [[0.0, 2.4]]})  # fmt: skip
    return validate(Case, {
        "name": "w", "simulation": {"duration": duration, "dt": 0.02, "seed": 3, "ramp": 0.0},
        "vessel": {"database": "supply80", "initial": {"eta": [0, 0.3, 0, 0.1, 0, 0]}},
        "tanks": tanks, "thrusters": thrusters,
        "environment": {"waves": {"spectrum": "jonswap", "hs": 3.0, "tp": 8.7,
                                  "direction_deg": 90},
                        "wind": {"speed": 13.79, "direction_deg": 90},
                        "current": {"speed": 0.5, "direction_deg": 90}},
    })  # fmt: skip


def _same_runs(a, b, tanks=("t",)):
    assert a["attrs"]["kernel_loop"] == "compiled" and b["attrs"]["kernel_loop"] == "numpy"
    for k in DP_KEYS:
        scale = np.max(np.abs(b[k]))
        assert np.max(np.abs(a[k] - b[k])) <= 1e-10 * scale, k
    for name in tanks:
        ta, tb = a["tanks"][name], b["tanks"][name]
        for k, v in tb.items():
            scale = np.max(np.abs(v)) if np.size(v) else 0.0
            assert np.max(np.abs(ta[k] - v), initial=0.0) <= 1e-10 * scale, (name, k)


@pytest.mark.parametrize("kind", list(DP_THRUSTERS))
def test_consistency_compiled_dp_with_a_nonlinear_tank_equals_the_numpy_loop(kind):
    """The DP loop (reference model or none, observer or none, PID with anti-windup, allocation
    with saturation, actuator lags and rate limits) in the compiled loop of a ship with a
    nonlinear tank, 100 steps in waves, wind and current: equal to the numpy loop with
    DPControl (rtol 1e-10) — the vessel rows, the DP histories, the tank's rows; the thrust
    acts (and, set 30 m away, saturates the allocation)."""
    case = _dp_case(DP_THRUSTERS[kind])
    a = simulate_coupled(case, compiled=True)
    b = simulate_coupled(case, compiled=False)
    _same_runs(a, b)
    assert np.max(np.abs(b["tau_thrust"][:, 1])) > 1e4
    if kind != "units-reference-model":
        assert np.abs(b["tau_allocated"] - b["tau_command"]).max() > 1e4


def test_consistency_compiled_dp_with_a_mix_and_the_paused_allocation(monkeypatch):
    """The nonlinear tank with a linear cylinder (its modes in the compiled loop) under DP with
    the saturating units, the compiled linear program off: the compiled loop pauses for the
    reference's allocation (HiGHS) and goes on from the step it stopped at — equal to the numpy
    loop (rtol 1e-10) with both tanks' rows."""
    case = _dp_case(DP_THRUSTERS["units-saturated"], linear_too=True)
    b = simulate_coupled(case, compiled=False)
    monkeypatch.setattr(DPControl, "compiled_lp", False)
    paused = []
    allocate = DPControl.allocate_paused

    def counted(self, st):
        paused.append(1)
        allocate(self, st)

    monkeypatch.setattr(DPControl, "allocate_paused", counted)
    a = simulate_coupled(case, compiled=True)
    _same_runs(a, b, tanks=("t", "c"))
    assert len(paused) > 10  # the loop paused, and went on
    assert np.abs(b["tau_allocated"] - b["tau_command"]).max() > 1e4
