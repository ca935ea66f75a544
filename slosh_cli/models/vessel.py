"""The vessel of a case as model objects (docs/design.md §5–6; docs/vessel.md): its
:class:`~slosh_cli.vessel.dynamics.VesselParams` (database or lumped, with the case's current
and wind settings), the liquid it carries, the environment load tables on the step grid (waves,
drift, wind, current with the start-up ramp) and the peak frequency of its sea.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from slosh_cli.environment.current import current_from_config
from slosh_cli.environment.waves import waves_from_config
from slosh_cli.environment.wind import wind_from_config
from slosh_cli.geometry import shape_of
from slosh_cli.models.checks import frozen_liquid_mass
from slosh_cli.models.loading import vessel_database
from slosh_cli.tank import cache as tank_cache
from slosh_cli.vessel import memory as memory_module
from slosh_cli.vessel.dynamics import (
    VesselParams,
    current_settings,
    params_from_database,
    params_lumped,
    wave_loads,
    wind_settings,
)
from slosh_cli.vessel.memory import MemoryModel
from slosh_cli.vessel.mooring import MOORED_DOFS, from_periods, mooring_matrices
from slosh_cli.vessel.wave_loads import WaveLoadTable


def memory_fit(db) -> MemoryModel:
    """The fluid-memory fit of the database ``db`` (:func:`slosh_cli.vessel.memory.fit_memory`,
    ≈ 1.5 s for supply80: its passivity rounds), kept in the set-up cache
    (:mod:`slosh_cli.tank.cache`, kind "arrays") under a hash of the database's ω, A, B, A∞ and
    the source of :mod:`slosh_cli.vessel.memory`: a sweep of memory runs fits once. A hit is
    bit for bit the computed fit (:func:`slosh_cli.tank.cache.arrays_cached`)."""

    def compute():
        mem = memory_module.fit_memory(db.omega, db.added_mass, db.radiation_damping,
                                       db.added_mass_inf)  # fmt: skip
        return {"omega_k": mem.omega_k, "zeta_k": mem.zeta_k, "b": mem.b, "c": mem.c}

    tables = (db.omega, db.added_mass, db.radiation_damping, db.added_mass_inf)
    got = tank_cache.arrays_cached("memory-fit", compute,
                                   *(np.asarray(a, dtype=float) for a in tables),
                                   sources=(memory_module,))  # fmt: skip
    return MemoryModel(got["omega_k"], got["zeta_k"], got["b"], got["c"])


def params_from_case(case, *, omega_peak: float | None = None) -> VesselParams:
    """:class:`VesselParams` of ``case.vessel`` (database or lumped) and its environment. A
    loading condition (``vessel.lightship``) gives the lightship at the loaded waterline
    (:func:`slosh_cli.models.loading.vessel_database`; the liquids are the tanks')."""
    v = case.vessel
    if v.type == "lumped":
        p = params_lumped(v.mass, v.damping, v.stiffness, free=np.array(v.free_mask))
        return with_mooring(case, p)

    db = vessel_database(case)
    env = case.environment
    cur = current_settings(db, env.current) if env is not None and env.current else None
    wnd = wind_settings(db, env.wind) if env is not None and env.wind else None
    p = params_from_database(
        db, radiation=v.radiation,
        omega_c=v.radiation_omega if v.radiation_omega is not None else omega_peak,
        roll_ratio=v.roll_damping.ratio, roll_quadratic=v.roll_damping.quadratic,
        linear_damping=v.linear_damping, free=np.array(v.free_mask), coriolis=v.coriolis,
        mass=v.mass, cog=v.centre_of_gravity, gyration=v.radii_of_gyration,
        current=cur, wind=wnd, memory=memory_fit(db) if v.radiation == "memory" else None,
    )  # fmt: skip
    return with_mooring(case, p)


def mooring_inertia(case, p: VesselParams, period) -> np.ndarray:
    """m_ii + A_ii(ω_n) [kg, kg, kg m²] of surge, sway and yaw, ω_n = 2π/T for the natural
    ``period`` [s] of each (:mod:`slosh_cli.vessel.mooring`): the loaded ship's mass matrix —
    the tanks' liquids frozen (:func:`slosh_cli.models.checks.frozen_liquid_mass`) are added when
    the ship's matrices are the dry ship's (a lumped vessel, a lightship, ``mass_includes_liquids:
    false``) — and the database's added mass at ω_n (linear in ω, clamped to the database's
    frequency range: its lowest frequency stands for the low-frequency limit; a lumped vessel's
    mass matrix includes its added mass)."""
    v = case.vessel
    M = np.array(p.M_RB, float)
    if v.type == "lumped" or v.lightship is not None or not v.mass_includes_liquids:
        for t in case.tanks:
            M = M + frozen_liquid_mass(t)
    out = np.array([M[i, i] for i in MOORED_DOFS])
    if p.db is not None:
        db = p.db
        for j, i in enumerate(MOORED_DOFS):
            out[j] += float(np.interp(2 * math.pi / period[j], db.omega, db.added_mass[:, i, i]))
    return out


def with_mooring(case, p: VesselParams) -> VesselParams:
    """``p`` with ``case.vessel.mooring`` (if any) added to its restoring G and its linear
    damping B_v on ν (:mod:`slosh_cli.vessel.mooring`); ``p`` itself without a mooring."""
    mo = case.vessel.mooring
    if mo is None:
        return p
    if mo.stiffness is not None:
        k, c = mo.stiffness, mo.damping
    else:
        k, c = from_periods(mo.period, mo.damping_ratio, mooring_inertia(case, p, mo.period))
    K, D = mooring_matrices(k, c)
    return dataclasses.replace(p, G=p.G + K, B_v=p.B_v + D)


def ship_attrs(p: VesselParams) -> dict:
    """Where the run's ship came from, as root attributes of its result file: the database's
    provenance (``ship_database``, ``ship_database_sha256``, ``ship_database_format``,
    ``ship_mesh``, ``ship_mesh_sha256``, ``ship_draft`` [m], ``ship_heel``, ``ship_trim`` [rad],
    ``ship_conversions``; a loading condition adds ``ship_hull``, ``ship_hull_sha256`` and
    ``ship_loading_*``: docs/hydrodynamics.md, "Provenance") or ``ship_database`` = "lumped"."""
    if p.db is None:
        return {"ship_database": "lumped (6x6 matrices of the case)"}
    out = {k: v for k, v in p.db.provenance_attrs().items() if v is not None}
    return {k: (float(v) if isinstance(v, np.floating) else v) for k, v in out.items()}


def tank_liquid_mass(case) -> float:
    """Total liquid mass [kg] of ``case.tanks`` at their fillings (exact volumes of
    :func:`slosh_cli.geometry.shape_of`)."""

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


def heading_warnings(case, t, eta_lf) -> list[str]:
    """The warning of a ship whose heading left its initial heading ψ0 (``vessel.initial.eta``)
    by more than ``vessel.heading_tolerance_deg`` at any time of the run: measured on the
    low-frequency heading ψ_LF (``eta_lf[:, 5]``, rad NED; the wave-frequency yaw is an
    oscillation about it), wrapped to (−π, π]. A free ship (no mooring, no DP) in waves turns
    under the mean yaw drift moment (docs/vessel.md, "Mooring"): its statistics are then no
    longer those of the sea direction asked for. ``t`` (N) s. Empty list when it stays within."""
    v = case.vessel
    psi = np.asarray(eta_lf, float)[:, 5] if np.ndim(eta_lf) == 2 else np.asarray(eta_lf, float)
    if psi.size == 0:
        return []
    psi0 = float(v.initial.eta[5])
    dev = np.angle(np.exp(1j * (psi - psi0)))
    k = int(np.argmax(np.abs(dev)))
    tol = math.radians(v.heading_tolerance_deg)
    if not abs(dev[k]) > tol:
        return []
    tail = dev[int(0.75 * psi.size) :]
    held = "a mooring (vessel.mooring)" if v.mooring is not None else "no mooring"
    dp = "DP thrusters" if case.thrusters is not None and case.thrusters.enabled else "no DP"
    return [
        f"vessel heading: the low-frequency heading left the initial heading "
        f"{math.degrees(psi0):.1f}° by up to {math.degrees(dev[k]):+.1f}° (t = {t[k]:.0f} s; "
        f"mean over the last quarter of the run {math.degrees(float(np.mean(tail))):+.1f}°), "
        f"more than vessel.heading_tolerance_deg = {v.heading_tolerance_deg:g}° ({held}, {dp}): "
        f"the waves no longer meet the ship from the direction asked for, so its statistics are "
        f"not those of that sea; keep the ship on station with vessel.mooring or thrusters (DP)"
    ]
