"""Ship-only time integration (docs/design.md §5; docs/vessel.md).

Two integrators of the same pure model :func:`slosh_cli.vessel.dynamics.rhs`:

* the vessel kernel :class:`slosh_cli.coupling.kernels.step.Kernel` (used by :func:`simulate_vessel`
  through :func:`slosh_cli.coupling.coupled.simulate_coupled`): the linear part — mass,
  radiation (constant or the whole Cummins state space), damping, restoring — discretised
  exactly once with a matrix exponential (first-order hold on the inputs), the nonlinear
  remainder (kinematics, Coriolis, current, wind, quadratic roll damping) as an input iterated
  to the kernel's tolerance;
* :func:`integrate`: classical RK4 on ``rhs`` (the reference the tests compare against).

The state-independent loads (first-order waves, Newman drift) and the environment samples
(current and wind speed/direction) are precomputed for the whole run in one vectorised call
each (WaveField.response). The wave loads use the initial heading ψ₀ and the origin of the
NED frame (station keeping; docs/vessel.md gives the bound). A linear WF model driven by the
first-order wave loads runs in parallel: it gives the LF/WF split and the ν_WF that the LF
nonlinear terms exclude.
"""

from __future__ import annotations

import contextlib
import functools
import math
import warnings
from collections.abc import Callable

import numpy as np

from slosh_cli.vessel.dynamics import (
    VesselParams,
    current_settings,
    params_from_database,
    params_lumped,
    rhs,
    wave_loads,
    wind_settings,
)


def integrate(
    p: VesselParams,
    x0: np.ndarray,
    dt: float,
    n_steps: int,
    tau_half: np.ndarray | None = None,
    env_half: np.ndarray | None = None,
    output_every: int = 1,
    progress: Callable[[float], None] | None = None,
    t0: float = 0.0,
    nu_wf_half: np.ndarray | None = None,
):
    """RK4 from x0 over ``n_steps`` steps of ``dt`` [s]. ``tau_half`` (2 n_steps + 1, 6): τ_ext on
    the half-step grid t0 + k dt/2 (None: zero); ``env_half`` (2 n_steps + 1, 4) or None;
    ``nu_wf_half`` (2 n_steps + 1, 6) or None: ν_WF on that grid (see :func:`rhs`).
    Returns (t (N,), x (N, n_states), xdot (N, n_states)) at every ``output_every``-th step,
    xdot = rhs at the stored state (ν̇ is ``xdot[:, 6:12]``)."""
    zero = np.zeros(6)
    n_out = n_steps // output_every + 1
    X = np.empty((n_out, x0.size))
    XD = np.empty((n_out, x0.size))
    T = t0 + dt * output_every * np.arange(n_out)
    x = np.array(x0, float)
    h2 = 0.5 * dt

    def tau(k):
        return zero if tau_half is None else tau_half[k]

    def env(k):
        return None if env_half is None else env_half[k]

    def wf(k):
        return None if nu_wf_half is None else nu_wf_half[k]

    tick = max(1, n_steps // 100)
    for n in range(n_steps):
        t = t0 + n * dt
        k = 2 * n
        k1 = rhs(t, x, p, tau(k), env(k), wf(k))
        if n % output_every == 0:
            X[n // output_every] = x
            XD[n // output_every] = k1
        k2 = rhs(t + h2, x + h2 * k1, p, tau(k + 1), env(k + 1), wf(k + 1))
        k3 = rhs(t + h2, x + h2 * k2, p, tau(k + 1), env(k + 1), wf(k + 1))
        k4 = rhs(t + dt, x + dt * k3, p, tau(k + 2), env(k + 2), wf(k + 2))
        x = x + (dt / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)
        if progress is not None and n % tick == 0:
            progress(n / n_steps)
    if n_steps % output_every == 0:
        X[-1] = x
        XD[-1] = rhs(t0 + n_steps * dt, x, p, tau(2 * n_steps), env(2 * n_steps), wf(2 * n_steps))
    return T, X, XD


# --------------------------------------------------------------------------- fast fixed step
def nonlinear_function(p: VesselParams):
    """``g(x12, vc, bc, vw, bw, wf) -> list`` of 12 floats: the model's nonlinear input
    [J(η)ν − ν, τ_nl] for the kernel — the compiled form
    :func:`slosh_cli.coupling.kernels.compiled.nonlinear_function` of
    :func:`slosh_cli.vessel.dynamics.nonlinear_input` (imported here on first use: numba is not
    loaded by runs that do not step a vessel; tests/vessel/test_dynamics.py holds the two equal)."""
    from slosh_cli.coupling.kernels.compiled import nonlinear_function as compiled

    return compiled(p)


@contextlib.contextmanager
def single_thread_blas():
    """Run the block with one BLAS thread (restored afterwards). The per-step matrix–vector
    products are small (≤ 160 × 180): a threaded OpenBLAS gemv spends more on waking and
    synchronising threads than on the product — 2–3× slower per step on a shared machine.
    Uses threadpoolctl when installed, else the set/get functions of numpy's bundled OpenBLAS;
    a no-op when neither is found."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        pass
    else:
        with threadpool_limits(1, user_api="blas"):
            yield
        return
    lib = _openblas()
    if lib is None:
        yield
        return
    get, put = lib
    old = get()
    put(1)
    try:
        yield
    finally:
        put(old)


@functools.cache
def _openblas():
    import ctypes
    import glob
    import os

    base = os.path.dirname(np.__file__)
    for path in glob.glob(os.path.join(base + ".libs", "*openblas*")) + glob.glob(
        os.path.join(base, ".dylibs", "*openblas*")
    ):
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for pre, suf in (("scipy_openblas", "64_"), ("scipy_openblas", ""), ("openblas", "")):
            get = getattr(lib, f"{pre}_get_num_threads{suf}", None)
            put = getattr(lib, f"{pre}_set_num_threads{suf}", None)
            if get is not None and put is not None:
                get.restype = ctypes.c_int
                put.argtypes = [ctypes.c_int]
                return get, put
    return None


def linear_response(p: VesselParams, dt: float, tau: np.ndarray, chunk: int = 4096):
    """Response from rest of the linear part of the model alone (:func:`linear_system`:
    η̇ = ν, mass, damping, restoring, memory; no nonlinear input) to the load table ``tau``
    (N, 6) [N, N m] on the grid k dt, first-order hold — the WF run (exponential
    discretisation of :func:`slosh_cli.coupling.kernels.step.discretise`). Returns (N, 12) =
    [η_w, ν_w] (memory states not kept)."""
    from slosh_cli.coupling.kernels.step import linear_step

    ls = linear_step(p, dt, "exponential")
    N = tau.shape[0]
    out = np.zeros((N, 12))
    x = np.zeros(ls.A.shape[0])
    Pt, Qt = ls.P[:, 6:12], ls.Q[:, 6:12]
    with single_thread_blas():
        for c0 in range(0, N - 1, chunk):
            c1 = min(N - 1, c0 + chunk)
            bx = tau[c0:c1] @ Pt.T + tau[c0 + 1 : c1 + 1] @ Qt.T
            for k in range(c1 - c0):
                x = ls.Phi @ x
                x += bx[k]
                out[c0 + k + 1] = x[:12]
    return out


def params_from_case(case, *, omega_peak: float | None = None) -> VesselParams:
    """:class:`VesselParams` of ``case.vessel`` (database or lumped) and its environment."""
    v = case.vessel
    if v.type == "lumped":
        return params_lumped(v.mass, v.damping, v.stiffness, free=np.array(v.free_mask))
    from slosh_cli.vessel.hydro.database import load_database

    db = load_database(v.database, case.base_dir)
    env = case.environment
    cur = current_settings(db, env.current) if env is not None and env.current else None
    wnd = wind_settings(db, env.wind) if env is not None and env.wind else None
    return params_from_database(
        db, radiation=v.radiation,
        omega_c=v.radiation_omega if v.radiation_omega is not None else omega_peak,
        roll_ratio=v.roll_damping.ratio, roll_quadratic=v.roll_damping.quadratic,
        linear_damping=v.linear_damping, free=np.array(v.free_mask), coriolis=v.coriolis,
        mass=v.mass, cog=v.centre_of_gravity, gyration=v.radii_of_gyration,
        current=cur, wind=wnd,
    )  # fmt: skip


def tank_liquid_mass(case) -> float:
    """Total liquid mass [kg] of ``case.tanks`` at their fillings (exact volumes of
    :func:`slosh_cli.geometry.shape_of`)."""
    from slosh_cli.geometry import shape_of

    return float(
        sum(shape_of(t.geometry).properties(t.fill).mass(t.liquid.density) for t in case.tanks)
    )


def static_balance(p: VesselParams, liquid_mass: float = 0.0) -> float:
    """(m + m_liquid − ρ∇)/(ρ∇) [-]: weight of the dry ship plus the tank liquids [kg] against
    the buoyancy of the database displacement (docs/design.md §5); 0 without a database."""
    db = p.db
    if db is None:
        return 0.0
    buoy = db.rho * db.displaced_volume
    return float((p.M_RB[0, 0] + liquid_mass - buoy) / buoy)


def split_lf_wf(eta, nu, x_wf) -> dict:
    """LF / WF parts of a run (docs/vessel.md "LF and WF"): WF = the response of the linear
    model (η̇ = ν, radiation, restoring, viscous roll damping) to the first-order wave loads
    alone, from rest; LF = total − WF. The WF surge/sway displacement of the linear model is in
    heading-fixed axes and is turned to NED with the actual heading ψ(t).

    ``eta`` (N, 6) NED, ``nu`` (N, 6) body, ``x_wf`` (N, 12) = [η_w, ν_w] of the linear run.
    Returns eta_wf, eta_lf (N, 6) [m, rad] and nu_wf, nu_lf (N, 6) [m/s, rad/s].
    """
    eta_wf = np.array(x_wf[:, :6])
    c, s = np.cos(eta[:, 5]), np.sin(eta[:, 5])
    eta_wf[:, 0] = c * x_wf[:, 0] - s * x_wf[:, 1]
    eta_wf[:, 1] = s * x_wf[:, 0] + c * x_wf[:, 1]
    nu_wf = np.array(x_wf[:, 6:12])
    return {"eta_wf": eta_wf, "eta_lf": eta - eta_wf, "nu_wf": nu_wf, "nu_lf": nu - nu_wf}


def start_ramp(t: np.ndarray, ramp: float | None, omega_peak: float | None) -> np.ndarray:
    """Start-up factor r(t) = ½(1 − cos(π t / T_r)) for t < T_r, else 1, applied to the
    environment loads (wave loads, wind and current speeds).

    A linear model started from rest under full wave forcing keeps a free drift of its
    unrestrained modes (surge, sway, yaw: no restoring, vanishing radiation damping at low
    frequency) — the wave-frequency part of a run would wander. A smooth start over several wave
    periods reduces that transient by about (ω T_r)⁻². ``ramp`` T_r [s]; None: three peak
    periods (``omega_peak`` [rad/s]) when there are waves, else no ramp.
    """
    ramp = ramp_time(ramp, omega_peak)
    if ramp <= 0.0:
        return np.ones_like(t)
    x = np.clip(t / ramp, 0.0, 1.0)
    return 0.5 * (1.0 - np.cos(math.pi * x))


def ramp_time(ramp: float | None, omega_peak: float | None) -> float:
    """Start-up ramp duration T_r [s]: ``ramp`` if given, else three peak periods
    (``omega_peak`` [rad/s]) with waves, else 0."""
    if ramp is not None:
        return float(ramp)
    return 3.0 * 2.0 * math.pi / omega_peak if omega_peak else 0.0


def environment_loads(case, p: VesselParams, n_steps: int, base_dir=None, substeps: int = 1,
                      follow: bool | None = None):  # fmt: skip
    """The case environment on the grid t_k = k Δt / ``substeps``, k = 0 … substeps·n_steps
    (1: the step grid of :func:`simulate_vessel` and of the DP loop; 2: the half-step grid of
    an RK4 loop), shared by ship-only and DP runs: first-order wave loads and Newman drift at
    the initial heading, current and wind speed/direction, all multiplied by the start-up ramp
    (:func:`start_ramp`, ``simulation.ramp``; default three peak periods with waves).
    Returns a dict: ``t`` (K,) s, ``tau_wave1``, ``tau_wave2`` (K, 6) N,
    N m body axes about CO, ``env`` (K, 4) [V_c m/s, β_c rad, V_w m/s, β_w rad] or None,
    ``waves`` (WaveField or None), ``ramp`` (K,) and ``ramp_time`` s. ``follow`` (default: the
    case's ``vessel.wave_loads`` is "follow", on the step grid): the wave loads follow the
    ship's heading and position — ``wave_table`` is then a
    :class:`slosh_cli.vessel.wave_loads.WaveLoadTable` the kernel evaluates every step, and the
    two tables are zero."""
    from slosh_cli.environment.current import current_from_config
    from slosh_cli.environment.waves import waves_from_config
    from slosh_cli.environment.wind import wind_from_config

    sim, env = case.simulation, case.environment
    psi0 = float(case.vessel.initial.eta[5])
    duration = n_steps * sim.dt
    t = (sim.dt / substeps) * np.arange(substeps * n_steps + 1)
    wpk = peak_frequency(case)
    ramp = start_ramp(t, sim.ramp, wpk)
    t1 = np.zeros((t.size, 6))
    t2 = np.zeros((t.size, 6))
    waves = None
    table = None
    if follow is None:
        follow = getattr(case.vessel, "wave_loads", "initial_heading") == "follow"
    follow = follow and substeps == 1
    if env is not None and env.waves is not None:
        waves = waves_from_config(env.waves, sim.seed, heading=psi0, base_dir=base_dir)
        if p.db is not None and follow:
            from slosh_cli.vessel.wave_loads import WaveLoadTable

            table = WaveLoadTable(p.db, waves, sim.dt, ramp)
        elif p.db is not None:
            t1, t2 = wave_loads(t, p.db, waves, psi0)
            t1 *= ramp[:, None]
            t2 *= ramp[:, None]
    e = None
    if env is not None and (env.current is not None or env.wind is not None):
        e = np.zeros((t.size, 4))
        if env.current is not None:
            cur = current_from_config(env.current, sim.seed, heading=psi0, duration=duration)
            e[:, 0], e[:, 1] = cur.speed(t) * ramp, cur.direction(t)
        if env.wind is not None:
            wnd = wind_from_config(env.wind, sim.seed, heading=psi0, duration=duration)
            e[:, 2], e[:, 3] = wnd.speed(t) * ramp, wnd.direction(t)
    return {"t": t, "tau_wave1": t1, "tau_wave2": t2, "env": e, "waves": waves, "ramp": ramp,
            "ramp_time": ramp_time(sim.ramp, wpk), "wave_table": table}  # fmt: skip


def peak_frequency(case) -> float | None:
    """Peak (or regular-wave) frequency ω_p [rad/s] of the case's waves; None without waves."""
    env = case.environment
    if env is None or env.waves is None:
        return None
    w = env.waves
    T = w.tp if w.tp else w.period
    return 2 * math.pi / T if T else None


def simulate_vessel(case, progress=None, *, base_dir=None) -> dict:
    """Ship-only run of a validated ``case`` (``case.vessel`` set, no tanks) by the vessel
    kernel (:func:`slosh_cli.coupling.coupled.simulate_coupled`, the driver of every vessel
    run). Returns histories (SI, at every ``simulation.output_every``-th step): ``time`` (N) s;
    ``eta`` (N, 6) m, rad NED; ``nu`` (N, 6), ``nu_dot`` (N, 6) body; ``eta_lf``, ``eta_wf``
    (N, 6) and ``nu_lf``, ``nu_wf`` (:func:`split_lf_wf`); ``wave_elevation`` (N) m at CO
    (earth origin); ``tau_wave1``, ``tau_wave2``, ``tau_wind``, ``tau_current`` (N, 6) N, N m
    body axes about CO (as applied); and ``attrs`` (integrator, radiation model, ω_c, b44,
    static balance, wave-load mode, iteration counts).
    """
    from slosh_cli.coupling.coupled import simulate_coupled

    liquid = tank_liquid_mass(case) if getattr(case, "tanks", None) else 0.0
    H = simulate_coupled(case, progress, base_dir=base_dir)
    p = H.pop("setup").p
    bal = static_balance(p, liquid)
    if abs(bal) > 0.01:
        warnings.warn(
            f"vessel weight (dry ship + {liquid:.4g} kg of tank liquid) and buoyancy differ by "
            f"{100 * bal:.1f} %",
            stacklevel=2,
        )
    H["attrs"].update({"static_balance": bal, "liquid_mass": liquid,
                       "wave_load_heading": float(case.vessel.initial.eta[5])})  # fmt: skip
    return H
