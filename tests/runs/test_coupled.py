"""Fully coupled ship–tank runs (slosh_cli.runs.coupled, kernel, tanks) against references
independent of the code: the equivalent-mechanical (Graham–Rodriguez) model of a rectangular
tank on a spring, the quasi-static free-surface correction of the roll stiffness, a full tank's
rigid translation and its potential-flow (Zhukovsky) roll inertia, conservation of the
mechanical energy, the integrators' order, and the bad inputs of a coupled case."""

from __future__ import annotations

import math
import threading
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml
from scipy.linalg import eigh

from slosh_cli.config import Case, load_case, validate
from slosh_cli.kernels.step import Kernel, StepLoads
from slosh_cli.layout import DP_DATASETS
from slosh_cli.models.coupled import build_coupled
from slosh_cli.models.energy import coupled_energy, energy_matrices
from slosh_cli.runs.coupled import run_coupled_case, simulate_coupled
from slosh_cli.vessel.hydro.database import load_database
from tests.vessel import reference as ref

G = 9.81
RHO = 1000.0


def _lumped(M, K, dofs, eta0, **extra):
    mass = np.diag([1e5] * 6).astype(float)
    stiff = np.zeros((6, 6))
    for i, (m, k) in enumerate(zip(M, K, strict=True)):
        if m is not None:
            mass[i, i] = m
        if k is not None:
            stiff[i, i] = k
    return {"type": "lumped", "mass": mass.tolist(), "stiffness": stiff.tolist(),
            "dofs": dofs, "coriolis": False, "initial": {"eta": list(eta0)}, **extra}  # fmt: skip


def _case(vessel, tanks, duration, dt, **sim):
    return validate(Case, {"name": "t", "simulation": {"duration": duration, "dt": dt, **sim},
                           "vessel": vessel, "tanks": tanks})  # fmt: skip


def _peaks(t, y, count):
    """The ``count`` strongest spectral peaks [rad/s] of y(t) (Hann window, zero-padded FFT,
    parabolic interpolation of the log-amplitude around each maximum)."""
    from scipy.signal import find_peaks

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


def _period(t, y):
    s = np.sign(y)
    i = np.nonzero(s[:-1] * s[1:] < 0)[0]
    tc = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    return 2 * np.mean(np.diff(tc))


# --------------------------------------------------------------------------- tank on a spring
W_T, H_T, LX_T, D_T = 1.0, 1.0, 0.2, 0.5  # width (sway direction), height, length, depth [m]
M_LIQ = RHO * W_T * D_T * LX_T


def _graham_rodriguez(M_v, K, count=80):
    """Coupled natural frequencies [rad/s] of a mass M_v on a spring K carrying a rectangular
    tank (width W along the motion, depth h), from the equivalent mechanical model of Graham &
    Rodriguez (1952; Ibrahim 2005 §6.2; Faltinsen & Timokha 2009 §5.4.2): sloshing masses
    m_n = m_l 8 tanh(k_n h) / ((2n−1)³ π³ h / W), k_n = (2n−1)π/W, on springs of frequency
    ω_n² = g k_n tanh(k_n h), and the rigid remainder m_0 = m_l − Σ m_n moving with the tank.
    Generalised eigenvalues of [x, u_1, u_2, …] (u_n the slosh masses' relative motions)."""
    n = np.arange(1, count + 1)
    k = (2 * n - 1) * np.pi / W_T
    mn = M_LIQ * 8 * np.tanh(k * D_T) / ((2 * n - 1) ** 3 * np.pi**3 * D_T / W_T)
    wn = np.sqrt(G * k * np.tanh(k * D_T))
    N = count + 1
    M = np.zeros((N, N))
    Kk = np.zeros((N, N))
    M[0, 0] = M_v + M_LIQ
    M[0, 1:] = M[1:, 0] = mn
    M[1:, 1:] = np.diag(mn)
    Kk[0, 0] = K
    Kk[1:, 1:] = np.diag(mn * wn**2)
    return np.sqrt(eigh(Kk, M, eigvals_only=True)), wn[0]


@pytest.mark.parametrize("ratio", [0.2, 1.0, 5.0])
def test_tank_on_a_spring_has_the_equivalent_mechanical_frequencies(ratio):
    """Lumped vessel, sway only (mass M_v = m_l / ratio, spring tuned to the first sloshing
    mode) with a rectangular tank swayed across its width: the two lowest coupled natural
    frequencies of a free vibration equal the Graham–Rodriguez model's within 1 %, at
    liquid/vessel mass ratios 0.2, 1 and 5 (where a naive ship ↔ tank iteration diverges); the
    response stays bounded and every step's iteration converges."""
    M_v = M_LIQ / ratio
    ref, w1 = _graham_rodriguez(M_v, 0.0)
    K = M_v * w1**2
    ref, _ = _graham_rodriguez(M_v, K)
    vessel = _lumped([None, M_v, None, None, None, None], [None, K, None, None, None, None],
                     ["sway"], [0, 1e-3, 0, 0, 0, 0])  # fmt: skip
    tank = {"name": "t", "geometry": {"type": "rectangular", "length": LX_T, "width": W_T,
            "height": H_T}, "fill": D_T / H_T, "liquid": {"density": RHO},
            "mesh": {"size": W_T / 30}}  # fmt: skip
    out = simulate_coupled(_case(vessel, [tank], 80.0, 0.01))
    y = out["eta"][:, 1]
    assert out["attrs"]["unconverged_steps"] == 0
    assert np.max(np.abs(y)) < 3e-3  # bounded: started at 1 mm, no energy input
    w = _peaks(out["time"], y, 2)
    assert w == pytest.approx(ref[:2], rel=0.01), (w, ref[:2])


# --------------------------------------------------------------------------- quasi-static
def test_slack_tank_in_the_quasi_static_limit_lowers_the_roll_stiffness_by_rho_g_iT():
    """A slack tank whose first sloshing period (5.7 s) is far below the ship's roll period
    (≈ 60 s; lumped vessel, roll only) acts on roll like the free-surface correction of GM: the
    roll period is 2π √(I / (C44 − ρ_l g i_T)) within 2 % (i_T = L W³/12 of the free surface;
    the liquid's centre of gravity at CO height, so its weight adds no moment; the liquid's own
    roll inertia is 0.1 % of the ship's). Without the correction the period would be 16 %
    shorter."""
    L, W, H, fill = 20.0, 12.0, 8.0, 0.25
    i_T = L * W**3 / 12
    C44 = 9.4e7
    C_eff = C44 - RHO * G * i_T
    I = C_eff / (2 * np.pi / 60.0) ** 2
    vessel = _lumped([None, None, None, I, None, None], [None, None, None, C44, None, None],
                     ["roll"], [0, 0, 0, 0.01, 0, 0])  # fmt: skip
    tank = {"name": "t", "geometry": {"type": "rectangular", "length": L, "width": W,
            "height": H}, "fill": fill, "liquid": {"density": RHO},
            "position": [0.0, 0.0, fill * H / 2], "mesh": {"size": 1.0}}  # fmt: skip
    out = simulate_coupled(_case(vessel, [tank], 130.0, 0.05))
    T = _period(out["time"], out["eta"][:, 3])
    assert T == pytest.approx(2 * np.pi * math.sqrt(I / C_eff), rel=0.02)
    assert abs(T / (2 * np.pi * math.sqrt(I / C44)) - 1) > 0.1


def test_static_heel_under_a_constant_moment_has_the_free_surface_correction():
    """supply80 (roll only) with a slack tank of oil, heeled by a constant moment M (ramped over
    100 s, then held): the heel settles at φ = M / (C44 − ρ_l g i_T) within 2 %, C44 the loaded
    ship's (the database, cargo included): the liquid's weight moment leaves the dry ship and
    comes back through the tank (mass bookkeeping), the free-surface effect ρ_l g i_T is the
    tank's alone (27 % of C44 here)."""
    from slosh_cli.vessel.hydro.database import load_database

    db = load_database("supply80")
    L, W, H, fill, rho = 30.0, 12.0, 8.0, 0.3, 820.0
    i_T = L * W**3 / 12
    case = _case({"database": "supply80", "dofs": ["roll"]},
                 [{"name": "t", "geometry": {"type": "rectangular", "length": L, "width": W,
                   "height": H}, "fill": fill, "liquid": {"density": rho},
                   "position": [0.0, 0.0, 1.5], "mesh": {"size": 1.0}, "damping": 0.3}],
                 180.0, 0.05)  # fmt: skip
    setup = build_coupled(case)
    dt = case.simulation.dt
    n = int(round(180.0 / dt))
    t = dt * np.arange(n + 1)
    M = 2.0e6
    tau = np.zeros((n + 1, 6))
    tau[:, 3] = M * 0.5 * (1 - np.cos(np.pi * np.clip(t / 100.0, 0, 1)))
    k = Kernel(setup.p, dt, "trapezoidal", tanks=setup.tanks)
    r = k.march(setup.p.initial_state(), n, loads=StepLoads(tau=tau))
    phi = r.x[-200:, 3].mean()
    C44 = db.hydrostatic_stiffness[3, 3]
    assert phi == pytest.approx(M / (C44 - rho * G * i_T), rel=0.02)
    assert abs(phi / (M / C44) - 1) > 0.2  # the correction is seen


# --------------------------------------------------------------------------- full tank
def _full_box(size, L=0.5, a=2.0, b=2.0):
    return {"name": "t", "geometry": {"type": "rectangular", "length": L, "width": a,
            "height": b}, "fill": 1.0, "liquid": {"density": RHO},
            "position": [0.0, 0.0, b / 2], "mesh": {"size": size}}  # fmt: skip


@pytest.mark.parametrize("dof", [1, 2])  # sway, heave
def test_full_tank_translates_as_a_rigid_mass(dof):
    """A completely full closed tank on a spring: the natural frequency is √(K/(M + m_l)) within
    0.5 % (the liquid moves as a rigid mass in translation)."""
    m_l = RHO * 0.5 * 2.0 * 2.0
    M_v, K = m_l, 4.0 * m_l
    Ms = [None] * 6
    Ks = [None] * 6
    Ms[dof], Ks[dof] = M_v, K
    eta0 = np.zeros(6)
    eta0[dof] = 1e-3
    name = ("surge", "sway", "heave")[dof]
    out = simulate_coupled(_case(_lumped(Ms, Ks, [name], eta0), [_full_box(0.25)], 30.0, 0.01))
    T = _period(out["time"], out["eta"][:, dof])
    assert 2 * np.pi / T == pytest.approx(math.sqrt(K / (M_v + m_l)), rel=0.005)


def test_a_full_tank_of_the_loaded_ship_keeps_its_heave_period():
    """``vessel.mass_includes_liquids`` (the default): the database's mass is the loaded ship's,
    so the liquid is taken out of it (dry ship = loaded − liquid) and comes back through the
    tank's loads. A full closed tank's liquid moves as a rigid mass in heave: the coupled heave
    decay is the loaded ship's own oscillator, ω_n the fixed point of √(C33/(M33 + A33(ω))) and
    ζ = B33(ω_n)/(2√((M33 + A33)C33)), from the database arrays alone (the constant
    coefficients at ω_n, ``radiation_omega``). Within 0.5 % (period) and 3 % (decrement); the
    liquid counted twice (1.18e6 kg beside the ship's 6.15e6 kg and A33 5.9e6 kg) lengthens the
    period by 4.8 %."""
    db = load_database("supply80")
    wn = ref.natural_frequency(db, 2)
    m33, c33 = db.rigid_body_mass[2, 2], db.hydrostatic_stiffness[2, 2]
    a33, b33 = (np.interp(wn, db.omega, a[:, 2, 2]) for a in (db.added_mass, db.radiation_damping))
    t_ref, dec_ref = ref.oscillator(wn, b33 / (2 * math.sqrt((m33 + a33) * c33)))
    tank = {"name": "t", "geometry": {"type": "rectangular", "length": 20.0, "width": 12.0,
            "height": 6.0}, "fill": 1.0, "liquid": {"density": 820.0},
            "position": [0.0, 0.0, 1.0], "mesh": {"size": 1.5}}  # fmt: skip
    vessel = {"database": "supply80", "dofs": ["heave"], "radiation_omega": wn,
              "initial": {"eta": [0, 0, 0.2, 0, 0, 0]}}  # fmt: skip
    r = simulate_coupled(_case(vessel, [tank], 40.0, 0.02))
    period, dec = ref.period_and_decrement(r["time"], r["eta"][:, 2], n=6)
    assert period == pytest.approx(t_ref, rel=5e-3), (period, t_ref)
    assert dec == pytest.approx(dec_ref, rel=3e-2), (dec, dec_ref)


def zhukovsky_rectangle(a: float, b: float, n_terms: int = 400) -> float:
    """Potential-flow moment of inertia per unit length and density [m⁴] of the liquid filling
    a closed a × b rectangle rotating about its centroid (Stokes–Joukowski potential; Lamb,
    *Hydrodynamics*, §72): Ψ = −y z + Σ c_n sin(k_n y) sinh(k_n z)/cosh(k_n b/2),
    k_n = (2n−1)π/a, c_n = 2 d_n / k_n with y = Σ d_n sin(k_n y) on |y| < a/2; J = ∮ Ψ ∂Ψ/∂n ds.
    For a square J = 0.1565 of the frozen polar moment a b (a² + b²)/12."""
    A, B = a / 2, b / 2
    n = np.arange(1, n_terms + 1)
    k = (2 * n - 1) * np.pi / (2 * A)
    c = 2 * ((2 / A) * np.sin(k * A) / k**2) / k

    def psi(y, z):
        kz = np.outer(z, k)
        ratio = (np.exp(kz - k * B) - np.exp(-kz - k * B)) / (1 + np.exp(-2 * k * B))
        return -y * z + (np.sin(np.outer(y, k)) * ratio) @ c

    s = np.linspace(-1, 1, 8001)
    J = 0.0
    for sgn in (1.0, -1.0):
        z = B * s
        J += np.trapezoid(psi(sgn * A + 0 * z, z) * (-z * sgn), z)
        y = A * s
        J += np.trapezoid(psi(y, sgn * B + 0 * y) * (y * sgn), y)
    return float(J)


def test_zhukovsky_series_reproduces_the_square_value():
    """The reference series itself: 0.1565 of the frozen polar inertia for a square (Lamb §72)."""
    J = zhukovsky_rectangle(2.0, 2.0)
    assert J / (2.0 * 2.0 * 8.0 / 12) == pytest.approx(0.1565, abs=5e-4)


def test_full_tank_rolls_with_the_potential_flow_inertia():
    """A full closed 2 × 2 m box rolling about its centroid axis (lumped vessel, roll only, the
    box's centroid at CO): the roll frequency is √(C / (I_v + ρ L J_Zh)) with the Stokes–Joukowski
    inertia J_Zh (series, independent of the FE model) — not the frozen inertia, 6.4× larger.
    The FE value converges at second order; Richardson-extrapolated from meshes a/10 and a/20 it
    is within 0.5 % of the series (a/20 alone: 1.2 % low, a lower bound as Rayleigh–Ritz)."""
    L = 0.5
    J = RHO * L * zhukovsky_rectangle(2.0, 2.0)
    C = J
    est = []
    for size in (0.2, 0.1):
        vessel = _lumped([None, None, None, J, None, None], [None, None, None, C, None, None],
                         ["roll"], [0, 0, 0, 1e-3, 0, 0])  # fmt: skip
        out = simulate_coupled(_case(vessel, [_full_box(size, L)], 25.0, 0.005))
        w = 2 * np.pi / _period(out["time"], out["eta"][:, 3])
        est.append(C / w**2 - J)
    rate = math.log2(abs(est[0] - J) / abs(est[1] - J))
    assert 1.6 < rate < 2.4
    extrapolated = est[1] + (est[1] - est[0]) / 3
    assert extrapolated == pytest.approx(J, rel=0.005)
    assert est[1] == pytest.approx(J, rel=0.02)


# --------------------------------------------------------------------------- energy
@pytest.mark.parametrize("geometry, size", [
    ({"type": "rectangular", "length": 2.0, "width": 3.0, "height": 2.0}, 0.25),
    ({"type": "cylinder", "radius": 1.2, "height": 2.0}, 0.15),
])  # fmt: skip
def test_mechanical_energy_of_ship_and_liquid_is_conserved(geometry, size):
    """No damping, no excitation: the ship's and the liquid's mechanical energy
    (slosh_cli.models.energy: kinetic, restoring, non-sloshing mass, each sloshing mode
    relative to the tank, the liquid's weight in heel) stays constant to 1e-6 over 1000 s with
    all six DOFs free, for a prismatic tank and a tank of revolution placed off the centre line.
    The energy is conserved only if the coupling is reciprocal (the load the liquid puts on the
    ship is the adjoint of the forcing it receives) and the bookkeeping of the liquid's weight
    symmetric; the trapezoidal rule then keeps it to round-off (amplitudes 1e-7: the kinematic
    nonlinearity, relative O(amplitude), stays below 1e-6)."""
    M = [3e5, 3e5, 3e5, 2e6, 3e6, 3e6]
    K = [1e5, 2e5, 4e6, 1.5e6, 3e6, 1e6]
    vessel = _lumped(M, K, ["surge", "sway", "heave", "roll", "pitch", "yaw"],
                     [1e-7, 1e-7, 1e-7, 1e-7, 1e-7, 1e-7])  # fmt: skip
    tank = {"name": "t", "geometry": geometry, "fill": 0.4, "liquid": {"density": RHO},
            "position": [0.5, 0.3, -0.5], "mesh": {"size": size},
            "damping": 0.0}  # the inviscid liquid (the default is viscous)  # fmt: skip
    out = simulate_coupled(_case(vessel, [tank], 1000.0, 0.05), keep_states=True)
    setup = out["setup"]
    assert energy_matrices(setup)["asymmetry"] < 1e-12
    E = coupled_energy(setup, out["eta"], out["nu"], out["tank_states"])
    assert np.max(np.abs(E / E[0] - 1)) < 1e-6
    # the liquid exchanges energy with the ship (the test can see a wrong coupling)
    E_ship = 0.5 * np.einsum("ni,ij,nj->n", out["nu"], np.diag(M), out["nu"])
    assert np.ptp(E_ship) > 0.1 * E[0]


# --------------------------------------------------------------------------- order
def test_coupled_response_converges_at_second_order_in_dt():
    """supply80 (heave, roll, pitch free) with a slack tank, free roll decay from 3°: the
    differences of the roll histories between successive halvings of Δt (0.1, 0.05, 0.025,
    0.0125 s) fall by ≈ 4 each time — second order, as both integrators are (the differences
    cancel the unknown exact solution: d(h) = y(h) − y(h/2) = C h² (1 − 1/4) + …)."""
    tank = {"name": "t", "geometry": {"type": "rectangular", "length": 20.0, "width": 12.0,
            "height": 8.0}, "fill": 0.3, "liquid": {"density": 820.0},
            "position": [0.0, 0.0, 1.5], "mesh": {"size": 1.5}}  # fmt: skip
    vessel = {"database": "supply80", "dofs": ["heave", "roll", "pitch"],
              "initial": {"eta": [0, 0, 0, 0.05, 0, 0]}}  # fmt: skip
    res = {}
    for dt in (0.1, 0.05, 0.025, 0.0125):
        out = simulate_coupled(_case(vessel, [tank], 40.0, dt))
        step = int(round(0.1 / dt))
        res[dt] = out["eta"][::step, 3]
    dts = (0.1, 0.05, 0.025, 0.0125)
    errs = [np.max(np.abs(res[a] - res[b])) for a, b in zip(dts[:-1], dts[1:], strict=True)]
    rates = [math.log2(errs[i] / errs[i + 1]) for i in range(2)]
    assert all(1.7 < r < 2.3 for r in rates), (errs, rates)


# --------------------------------------------------------------------------- damping, modes
def test_sloshing_damping_gives_the_decrement_of_its_fraction_of_critical():
    """A held ship (every DOF locked) whose tank starts from its first sloshing mode with
    ``damping: 0.04``: the free-surface decay has the logarithmic decrement
    2πζ/√(1 − ζ²) per period within 2 % and the damped period 2π/(ω₁ √(1 − ζ²)), ω₁ the
    analytic g k tanh k h, within 0.5 %."""
    zeta = 0.04
    k1 = math.pi / W_T
    w1 = math.sqrt(G * k1 * math.tanh(k1 * D_T))
    tank = {"name": "t", "geometry": {"type": "rectangular", "length": LX_T, "width": W_T,
            "height": H_T}, "fill": D_T / H_T, "liquid": {"density": RHO},
            "mesh": {"size": W_T / 30}, "damping": zeta,
            "initial": {"mode": 1, "amplitude": 0.01}, "probes": [[0.0, W_T / 2]]}  # fmt: skip
    vessel = _lumped([None] * 6, [None] * 6, [], [0] * 6)
    case = validate(Case, {"name": "t", "simulation": {"duration": 12.0, "dt": 0.005},
                           "vessel": vessel, "tanks": [tank]})  # fmt: skip
    out = simulate_coupled(case)
    t, z = out["time"], out["tanks"]["t"]["probe_elevation"][:, 0]
    from tests.vessel.reference import period_and_decrement

    T, dec = period_and_decrement(t, z)
    assert dec == pytest.approx(2 * math.pi * zeta / math.sqrt(1 - zeta**2), rel=0.02)
    assert T == pytest.approx(2 * math.pi / (w1 * math.sqrt(1 - zeta**2)), rel=0.005)


def test_uncoupled_run_is_the_loaded_ship_and_the_tanks_follow_it():
    """Consistency: ``simulation.coupled: false`` moves the ship exactly as the same case without
    tanks (the loaded database ship, liquids frozen) with the same integrator, to round-off, while
    the tanks respond to that motion; the coupled run differs (the sloshing comes back)."""
    tank = {"name": "t", "geometry": {"type": "rectangular", "length": 20.0, "width": 12.0,
            "height": 8.0}, "fill": 0.3, "liquid": {"density": 820.0},
            "position": [0.0, 0.0, 1.5], "mesh": {"size": 1.5}}  # fmt: skip
    vessel = {"database": "supply80", "initial": {"eta": [0, 0, 0, 0.05, 0, 0]}}
    sim = {"integrator": "trapezoidal"}
    unc = simulate_coupled(_case(vessel, [tank], 30.0, 0.05, coupled=False, **sim))
    alone = simulate_coupled(validate(Case, {"name": "a", "simulation": {
        "duration": 30.0, "dt": 0.05, **sim}, "vessel": vessel}))  # fmt: skip
    cpl = simulate_coupled(_case(vessel, [tank], 30.0, 0.05, **sim))
    scale = np.abs(alone["eta"]).max(axis=0) + 1e-300
    assert np.all(np.abs(unc["eta"] - alone["eta"]).max(axis=0) <= 1e-10 * scale)
    assert np.abs(unc["tanks"]["t"]["free_surface_elevation"]).max() > 0.05
    lv = unc["tanks"]["t"]["load_on_vessel"][:, 3]
    assert np.ptp(lv) > 1e5 and np.all(unc["tau_tanks"] == 0.0)  # computed, not applied
    assert np.abs(cpl["eta"][:, 3] - alone["eta"][:, 3]).max() > 0.1 * scale[3]


def _run_peak(case, setup, duration, full_rows=False, monkeypatch=None) -> int:
    """tracemalloc's peak [bytes] of a coupled march streamed to a sink that keeps nothing
    (as ``run_coupled_case`` streams it to the file); ``full_rows``: the kernel made to keep
    full-length rows again (the state before issue 25)."""
    import tracemalloc

    from slosh_cli.kernels import step

    if full_rows:
        march = step.Kernel.march

        def full(self, *a, **k):
            return march(self, *a, **{**k, "stream": False})

        monkeypatch.setattr(step.Kernel, "march", full)
    seen = []

    def sink(t, vrows, tank_rows, tank_fields):
        seen.append(len(t))

    tracemalloc.start()
    try:
        simulate_coupled(case, setup=setup, sink=sink, duration=duration)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
        if full_rows:
            monkeypatch.undo()
    assert sum(seen) == round(duration / case.simulation.dt) + 1
    return peak


def test_a_streamed_coupled_run_holds_no_row_of_its_length(monkeypatch):
    """The peak memory of a coupled run (ship, a sloshing tank, waves, wind and current) 4 times
    longer grows by its load tables (the environment on the step grid: 24 doubles a step, the
    bound 32), not by its rows (the kernel's full-length rows, 56 doubles more a row, make the
    same comparison fail: checked here too; docs/performance.md "Peak memory")."""
    tank = {"name": "t", "geometry": {"type": "rectangular", "length": 20.0, "width": 12.0,
            "height": 8.0}, "fill": 0.3, "liquid": {"density": 820.0},
            "position": [0.0, 0.0, 1.5], "mesh": {"size": 1.5}}  # fmt: skip
    vessel = {"database": "supply80", "initial": {"eta": [0, 0, 0, 0.05, 0, 0]}}
    env = {"waves": {"spectrum": "jonswap", "hs": 3.0, "tp": 8.7, "direction_deg": 60},
           "wind": {"speed": 13.0, "direction_deg": 30},
           "current": {"speed": 0.5, "direction_deg": 90}}  # fmt: skip
    case = validate(Case, {"name": "m", "simulation": {"duration": 100.0, "dt": 0.02},
                           "vessel": vessel, "tanks": [tank], "environment": env})  # fmt: skip
    setup = build_coupled(case)
    n = 10000  # steps of the shorter run
    simulate_coupled(case, setup=setup, sink=lambda *a: None, duration=10.0)  # compiled code in
    grow = _run_peak(case, setup, 4 * n * 0.02) - _run_peak(case, setup, n * 0.02)
    assert grow < 3 * n * 32 * 8
    grow_full = (_run_peak(case, setup, 4 * n * 0.02, True, monkeypatch)
                 - _run_peak(case, setup, n * 0.02, True, monkeypatch))  # fmt: skip
    assert grow_full > grow + 3 * n * 40 * 8


def test_roof_contact_is_reported_as_beyond_linear_theory(tmp_path):
    """A nearly full tank (ullage 0.4 m) released from a 0.6 m first-mode surface: the file
    records the largest rise over the ullage (≥ 1) with its time, and warns that linear theory
    does not apply; a gentle start does not warn."""
    import h5py

    from slosh_cli.runs.coupled import run_coupled_case

    def run(amplitude):
        case = validate(Case, {"name": "roof", "simulation": {"duration": 4.0, "dt": 0.02},
                               "vessel": _lumped([None] * 6, [None] * 6, [], [0] * 6),
                               "tanks": [{"name": "t", "geometry": {"type": "rectangular",
                                          "length": 2.0, "width": 4.0, "height": 4.0},
                                          "fill": 0.9, "mesh": {"size": 0.25},
                                          "initial": {"mode": 1, "amplitude": amplitude}}],
                               "outputs": {"plots": False}})  # fmt: skip
        out = run_coupled_case(case, tmp_path / f"roof{amplitude}.h5")
        with h5py.File(out) as f:
            return dict(f["tanks/t"].attrs), list(f.attrs.get("warnings", []))

    attrs, warns = run(0.6)
    assert attrs["max_rise_over_ullage"] >= 1.0 and attrs["max_rise_m"] >= 0.4
    assert attrs["ullage_m"] == pytest.approx(0.4)
    assert any("rises above the ullage 0.4 m" in str(w) for w in warns)
    attrs, warns = run(0.05)
    assert attrs["max_rise_over_ullage"] < 0.2
    assert not any("roof" in str(w) for w in warns)


def test_dry_ship_mass_balance_is_reported_and_warned(tmp_path):
    """``mass_includes_liquids: false`` adds the liquid to the database's (loaded) mass: the
    displacement balance (dry + liquids − ρ∇)/ρ∇ is stored and warned above 1 %; the default
    (liquids inside the loaded mass) balances exactly."""
    import h5py

    from slosh_cli.runs.coupled import run_coupled_case

    tank = {"name": "t", "geometry": {"type": "rectangular", "length": 20.0, "width": 12.0,
            "height": 8.0}, "fill": 0.3, "liquid": {"density": 820.0},
            "position": [0.0, 0.0, 1.5], "mesh": {"size": 2.0}}  # fmt: skip
    from slosh_cli.vessel.hydro.database import load_database

    db = load_database("supply80")
    buoy = db.rho * db.displaced_volume
    m_l = 20 * 12 * 2.4 * 820.0
    for flag, balance in ((True, (db.mass - buoy) / buoy),
                          (False, (db.mass + m_l - buoy) / buoy)):  # fmt: skip
        outputs = {"plots": False, "uncoupled_reference": False}
        case = validate(Case, {"name": f"b{flag}", "simulation": {"duration": 1.0, "dt": 0.05},
                               "vessel": {"database": "supply80",
                                          "mass_includes_liquids": flag},
                               "tanks": [tank], "outputs": outputs})  # fmt: skip
        out = run_coupled_case(case, tmp_path / f"b{flag}.h5")
        with h5py.File(out) as f:
            assert f["coupling"].attrs["mass_displacement_balance"] == pytest.approx(
                balance, abs=1e-9
            )
            warned = any("differ by" in str(w) for w in f.attrs.get("warnings", []))
        assert warned == (balance > 0.01)


def test_consistency_the_unforced_modes_left_out_change_no_result(monkeypatch):
    """Consistency: the coupled baseline (supply80 with the 50 × 12 × 8 m tank half full, its
    default mesh, the baseline sea) run without the modes no rigid motion forces
    (:func:`slosh_cli.tank.modal.drop_unforced`) and with every mode gives the same ship motions,
    wall loads, probes and fields to 1e-9 of each quantity's range. The modes kept are the
    number linear theory gives on the tank's 85 × 21 free-surface grid: the constant one, the
    ⌊85/2⌋ surge/pitch modes (odd in x, uniform in y), the ⌊21/2⌋ sway/roll modes and the
    ⌊85/2⌋ ⌊21/2⌋ yaw modes (odd in both): 473 of 1785 (Faltinsen & Timokha 2009, §5.4)."""
    from pathlib import Path

    from slosh_cli.config import load_case
    from slosh_cli.tank import modal

    path = Path(__file__).parents[2] / "cases" / "supply80_coupled_tank.yaml"

    def run():
        case = load_case(path)
        case.simulation.duration = 60.0
        return simulate_coupled(case)

    pruned = run()
    mm = pruned["setup"].runs[0].steppers[0].model
    xy = np.round(np.asarray(pruned["setup"].runs[0].comps[0].fe.fs_xy), 9)
    nx, ny = len(np.unique(xy[:, 0])), len(np.unique(xy[:, 1]))
    assert (nx, ny) == (85, 21)
    assert mm.n_modes == 1 + nx // 2 + ny // 2 + (nx // 2) * (ny // 2) == 473
    assert mm.unforced == nx * ny - 473
    monkeypatch.setattr(modal, "drop_unforced", lambda mm, *a, **k: mm)
    monkeypatch.setenv("SLOSH_CACHE_DIR", "off")  # not the stored model without them
    full = run()
    assert full["setup"].runs[0].steppers[0].model.n_modes == nx * ny
    pairs = [(pruned[k], full[k]) for k in ("eta", "nu", "nu_dot", "tau_tanks")]
    a, b = pruned["tanks"]["cargo"], full["tanks"]["cargo"]
    pairs += [(a[k], b[k]) for k in ("wall_loads", "probe_elevation", "free_surface_elevation",
                                     "wall_pressure", "wall_probe_pressure")]  # fmt: skip
    for x, y in pairs:
        x, y = np.asarray(x), np.asarray(y)
        assert x.shape == y.shape
        scale = np.ptp(y.reshape(len(y), -1), axis=0).max()
        assert scale > 0 and np.abs(x - y).max() <= 1e-9 * scale


@pytest.mark.parametrize("model", ["linear", "nonlinear"])
def test_consistency_a_coupled_dp_file_holds_the_loops_histories_streamed(tmp_path, model):
    """A coupled DP run writes its thruster histories block by block as the rows are made
    (resizable datasets, the vessel's rows), not from the whole history after the march: the
    file's rows are those of the same run kept in memory (``simulate_coupled`` without a
    sink), over two blocks of rows (5 001 of them), and on the file's own time rows; without
    ``dp_histories`` there are none — with the linear tank (the vessel kernel's loop) and with
    the tank nonlinear (the nonlinear step's loop)."""
    root = Path(__file__).resolve().parents[2] / "cases"
    d = yaml.safe_load((root / "supply80_coupled_tank.yaml").read_text())
    d["tanks"][0]["model"] = model
    d["thrusters"] = yaml.safe_load((root / "paper" / "supply80_dp.yaml").read_text())["thrusters"]
    d["simulation"]["duration"] = 100.0
    d["simulation"]["output_every"] = 1
    d["outputs"] = {**d.get("outputs", {}), "plots": False, "uncoupled_reference": False}
    p = tmp_path / "dp.yaml"
    p.write_text(yaml.safe_dump(d))
    case = load_case(p)
    out = run_coupled_case(case, tmp_path / "dp.h5", base_dir=root)
    H = simulate_coupled(case, base_dir=root)
    with h5py.File(out) as f:
        n = f["time"].shape[0]
        assert n == 5001 == H["time"].size
        np.testing.assert_array_equal(f["time"][()], H["time"])
        for k, name in DP_DATASETS.items():
            assert f[name].maxshape[0] is None, name  # a history, appended
            np.testing.assert_array_equal(f[name][()], H[k], err_msg=name)
        assert f["thrusters/setpoint"].shape == (3,)
    # a run that needs only the ship's motion (the uncoupled reference) makes none of them
    bare = simulate_coupled(case, base_dir=root, duration=10.0, dp_histories=False)
    assert not set(DP_DATASETS) & set(bare) and "setpoint" in bare


def _reference_case(duration: float) -> Case:
    tank = {"name": "t", "geometry": {"type": "rectangular", "length": 20.0, "width": 12.0,
            "height": 8.0}, "fill": 0.3, "liquid": {"density": 820.0},
            "position": [0.0, 0.0, 1.5], "mesh": {"size": 2.0}}  # fmt: skip
    return validate(Case, {"name": "ref", "simulation": {"duration": duration, "dt": 0.05},
                           "vessel": {"database": "supply80",
                                      "initial": {"eta": [0, 0, 0, 0.05, 0, 0]}},
                           "tanks": [tank], "outputs": {"plots": False}})  # fmt: skip


def _reference_threads() -> list[threading.Thread]:
    return [t for t in threading.enumerate()
            if t.name == "slosh-uncoupled-reference" and t.is_alive()]  # fmt: skip


def test_consistency_the_uncoupled_reference_beside_the_march_equals_it_after(
    tmp_path, monkeypatch
):
    """Consistency: ``/vessel_uncoupled`` run in a thread beside the coupled march (a run with
    the cores to itself) equals, bit for bit, the same run after the march (a sweep worker's,
    ``kernels.step.PIPELINE`` False), and the ship of ``simulation.coupled: false`` (the loaded
    ship, liquids frozen) to round-off; the coupled motion itself is the same, and no thread is
    left behind."""
    from slosh_cli.kernels import step as kernel_step
    from slosh_cli.runs import coupled as rc

    started = []
    real_start = rc.UncoupledReference.start

    def start(self):
        real_start(self)
        started.append(self._thread is not None)

    monkeypatch.setattr(rc.UncoupledReference, "start", start)
    case = _reference_case(60.0)
    beside = run_coupled_case(case, tmp_path / "beside.h5")
    monkeypatch.setattr(kernel_step, "PIPELINE", False)
    after = run_coupled_case(case, tmp_path / "after.h5")
    assert started == [True, False] and not _reference_threads()
    frozen = simulate_coupled(_reference_case(60.0).model_copy(
        update={"simulation": case.simulation.model_copy(update={"coupled": False})}))  # fmt: skip
    with h5py.File(beside) as a, h5py.File(after) as b:
        for k in ("vessel_uncoupled/eta", "vessel_uncoupled/nu", "vessel/eta"):
            assert np.array_equal(a[k][:], b[k][:]), k
        unc = a["vessel_uncoupled/eta"][:]
        assert unc.shape == frozen["eta"].shape
        scale = np.abs(frozen["eta"]).max(axis=0) + 1e-300
        assert np.all(np.abs(unc - frozen["eta"]).max(axis=0) <= 1e-10 * scale)
        assert np.abs(a["vessel/eta"][:, 3] - unc[:, 3]).max() > 1e-3  # the coupling shows


def _sea_case(duration: float, follow: bool) -> Case:
    """The reference case in the baseline sea (waves, wind and current, abeam)."""
    data = _reference_case(duration).model_dump(mode="json", exclude_unset=True)
    data["environment"] = {"waves": {"spectrum": "jonswap", "hs": 3.0, "tp": 8.7,
                                     "direction_deg": 90, "spreading": 2, "n_directions": 3},
                           "wind": {"speed": 13.79, "direction_deg": 90},
                           "current": {"speed": 0.5, "direction_deg": 90}}  # fmt: skip
    data["vessel"]["wave_loads"] = "follow" if follow else "initial_heading"
    return validate(Case, data)


@pytest.mark.parametrize("follow", [False, True])
def test_the_uncoupled_reference_shares_the_seas_loads_and_is_the_frozen_ship(
    tmp_path, monkeypatch, follow
):
    """The sea's loads (waves, wind, current) are computed once for the coupled march and its
    uncoupled reference, and the reference is still the ``simulation.coupled: false`` ship in
    that sea (its loads its own) to round-off, the loads at the initial heading or following
    the ship: the frozen ship (more mass, the liquids' restoring) and the dry ship see the same
    sea because the loads depend on the hull's database alone."""
    from slosh_cli.runs import coupled as rc

    calls = []
    real = rc.environment_loads
    monkeypatch.setattr(rc, "environment_loads",
                        lambda *a, **k: (calls.append(1), real(*a, **k))[1])  # fmt: skip
    case = _sea_case(60.0, follow)
    path = run_coupled_case(case, tmp_path / "sea.h5")
    assert len(calls) == 1
    L = real(case, build_coupled(case).p, case.simulation.n_steps)
    if follow:  # the loads at the ship's pose, every step
        assert L["wave_table"] is not None and not np.any(L["tau_wave1"])
    else:  # tabulated at the initial heading: first order and the drift
        assert L["wave_table"] is None and np.abs(L["tau_wave2"][:, 1]).max() > 1e3
    frozen = simulate_coupled(case.model_copy(
        update={"simulation": case.simulation.model_copy(update={"coupled": False})}))  # fmt: skip
    with h5py.File(path) as f:
        unc = f["vessel_uncoupled/eta"][:]
        assert np.abs(f["vessel/eta"][:, 3] - unc[:, 3]).max() > 1e-3  # the coupling shows
    scale = np.abs(frozen["eta"]).max(axis=0)
    assert scale[1] > 1e-2 and scale[3] > 1e-3  # the sea moves the ship (sway, roll)
    assert np.all(np.abs(unc - frozen["eta"]).max(axis=0) <= 1e-10 * (scale + 1e-300))


def test_a_march_on_given_environment_loads_is_the_march_on_its_own(tmp_path):
    """Consistency: ``simulate_coupled(environment=…)`` (the loads computed once for several
    runs) gives, bit for bit, the run that computes them, leaves the arrays it was given as they
    were, and refuses loads on another time grid; ``motion_only`` rows are η and ν alone, those
    of the whole rows."""
    from slosh_cli.models.vessel import environment_loads

    case = _sea_case(20.0, follow=False)
    setup = build_coupled(case)
    L = environment_loads(case, setup.p, case.simulation.n_steps)
    before = {k: np.copy(v) for k, v in L.items() if isinstance(v, np.ndarray)}
    rows: dict[str, list] = {"own": [], "given": [], "motion": []}

    def sink_of(name):
        return lambda t, vrows, tank_rows, fields: rows[name].append(vrows)

    simulate_coupled(case, setup=setup, sink=sink_of("own"))
    simulate_coupled(case, setup=setup, sink=sink_of("given"), environment=L)
    simulate_coupled(case, setup=setup, sink=sink_of("motion"), environment=L, motion_only=True)
    for k, v in before.items():
        assert np.array_equal(L[k], v), k
    own = {k: np.concatenate([r[k] for r in rows["own"]]) for k in rows["own"][0]}
    given = {k: np.concatenate([r[k] for r in rows["given"]]) for k in rows["given"][0]}
    assert set(own) == set(given) and {"wave_elevation", "tau_wind", "eta_lf"} <= set(own)
    for k in own:
        assert np.array_equal(own[k], given[k]), k
    assert {k for r in rows["motion"] for k in r} == {"eta", "nu"}
    for k in ("eta", "nu"):
        assert np.array_equal(np.concatenate([r[k] for r in rows["motion"]]), own[k]), k
    with pytest.raises(ValueError, match="time points"):
        simulate_coupled(case, setup=setup, duration=10.0, environment=L)


@pytest.mark.parametrize("which", ["coupled", "reference"])
def test_a_failed_march_stops_the_uncoupled_reference_or_fails_the_run(
    tmp_path, monkeypatch, which
):
    """The coupled march fails while its 3-hour reference runs beside it: the run fails at once
    with the march's error and the reference's thread is stopped and gone; the reference fails:
    the run fails with its error (raised in the caller's thread), the file marked incomplete."""
    from slosh_cli.errors import SloshRunError
    from slosh_cli.runs import coupled as rc

    real = rc.simulate_coupled

    def failing(case, progress=None, **kw):
        if kw["setup"].coupled == (which == "coupled"):
            raise SloshRunError(f"{which} failed")
        return real(case, progress, **kw)

    monkeypatch.setattr(rc, "simulate_coupled", failing)
    refs = []
    real_start = rc.UncoupledReference.start
    monkeypatch.setattr(rc.UncoupledReference, "start",
                        lambda self: (refs.append(self), real_start(self)))  # fmt: skip
    with pytest.raises(SloshRunError, match=f"{which} failed"):
        run_coupled_case(_reference_case(10_800.0), tmp_path / "x.h5")
    assert not _reference_threads()
    if which == "coupled":  # stopped at one of its first blocks, not run to its end
        assert refs[0].done < len(refs[0].kept["eta"]) // 2
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.incomplete.h5"]


def test_numbas_first_load_of_the_loop_is_set_up_not_march(tmp_path):
    """In a fresh process (as ``slosh run``) numba's first load of the cached step loop — its
    registries and the machine code, ≈ 0.3 s — is timed as ``/coupling`` ``kernel_load_s``,
    before the march: ``march_s`` of a 20-s run is then the steps' milliseconds, and the march
    time per simulated hour of a short run is not inflated by a fixed cost (the coupled bench's
    linear growth)."""
    import json
    import subprocess
    import sys

    from slosh_cli.runs.warm import LINEAR_ENTRY_POINTS, cache_is_warm

    if not cache_is_warm(LINEAR_ENTRY_POINTS):
        pytest.skip("numba's cache is cold: the loop is compiled in the march (CI warms it first)")
    case = _reference_case(20.0).model_dump(mode="json", exclude_unset=True)
    case["outputs"]["uncoupled_reference"] = False
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(case))
    code = (f"from slosh_cli.config import load_case; from slosh_cli.runs import run; "
            f"run(load_case({str(path)!r}), {str(tmp_path / 'c.h5')!r})")  # fmt: skip
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)
    with h5py.File(tmp_path / "c.h5") as f:
        a = dict(f["coupling"].attrs)
    assert a["kernel_load_s"] > 0.05, json.dumps({k: str(v) for k, v in a.items()})
    assert a["march_s"] < a["kernel_load_s"]


def test_the_numpy_loop_loads_no_compiled_code(monkeypatch):
    """``compiled=False`` (the numpy reference) reads nothing from numba's cache."""
    from slosh_cli.runs import coupled as rc

    def refuse(*a, **k):
        raise AssertionError("loaded the compiled loop for the numpy one")

    monkeypatch.setattr(rc, "load_cached", refuse)
    H = simulate_coupled(_reference_case(2.0), compiled=False)
    assert H["time"].size == 41  # the run itself, on the numpy loop
