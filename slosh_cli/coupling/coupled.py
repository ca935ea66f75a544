"""Fully coupled ship–tank runs: case → dry ship + tanks → the vessel kernel → results
(docs/coupling.md).

:func:`build_coupled` turns a case with a ``vessel:`` and ``tanks:`` into the models: the tanks'
FE / modal models (:mod:`slosh_cli.tank`), started at rest in static equilibrium with the
initial heel (or from ``tanks[i].initial``), the mass bookkeeping (§ below) and the
:class:`slosh_cli.coupling.kernels.tank_set.TankSet` closure. :func:`simulate_coupled` marches
them with the one vessel kernel (:class:`slosh_cli.coupling.kernels.step.Kernel`; DP through the
controller of :mod:`slosh_cli.coupling.kernels.closed_loop`) and streams blocks of output rows;
:func:`run_coupled_case` writes them to one HDF5 file (the vessel group of ship runs, one group per
tank as in tank-only runs, and ``/coupling``).

Mass bookkeeping (docs/coupling.md §4). A database ship's loaded condition includes its cargo
by default (``vessel.mass_includes_liquids: true``): each tank's liquid — mass, centre of
gravity, frozen inertia (:func:`slosh_cli.tank.interface.frozen_mass`) and weight moment
(:func:`~slosh_cli.tank.interface.weight_jacobian`) — is subtracted to give the dry ship,
M_RB,dry = M_RB − Σ M_l, G_dry = G + Σ J_w,l, and the liquids act only through their loads
(inertia, heel weight moment, free-surface effect). ``false``: the database (or override) mass
is the dry ship. A ``type: lumped`` vessel's matrices are the dry ship's; the body-axes
components of the liquids' weight in a heeled or trimmed ship are balanced by the buoyancy that
carries them, taken at the waterline below their centres of gravity (G += J_w(m_l, (x_l, y_l, 0))):
the force and yaw-moment rows of the weight cancel, its heel moment comes through the tanks.
Uncoupled (``simulation.coupled: false``, the paper's comparison): the ship carries the liquids
frozen (M_RB,dry + Σ M_l, G_dry − Σ J_w,l), the tanks follow its motion, nothing comes back.
"""

from __future__ import annotations

import dataclasses
import math
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from slosh_cli import G
from slosh_cli.errors import SloshInputError
from slosh_cli.tank.interface import frozen_mass, liquid_cg_body, motion_maps, weight_jacobian


@dataclass
class CoupledSetup:
    """The models of a coupled case. ``p``: the vessel the kernel integrates (dry ship when
    coupled, dry + frozen liquids when uncoupled); ``p_loaded``: the case's vessel as given;
    ``runs``: the tanks (:class:`slosh_cli.coupling.prescribed.TankRun`); ``tanks``: their
    :class:`~slosh_cli.coupling.kernels.tank_set.TankSet`; ``method``: vessel integrator;
    ``bookkeeping``: masses [kg], displacement balance [-], frozen inertia (6 × 6)."""

    case: object
    p: object
    p_loaded: object
    runs: list
    tanks: object
    method: str
    coupled: bool
    bookkeeping: dict = field(default_factory=dict)
    timings: dict = field(default_factory=dict)
    #: the ship carrying its liquids frozen (the uncoupled comparison)
    p_frozen: object = None


def field_every_rows(case) -> int:
    """Output rows between two rows of the fields of a run with a vessel
    (:func:`slosh_cli.coupling.prescribed.field_every_rows`)."""
    from slosh_cli.coupling.prescribed import field_every_rows as rows

    return rows(case, vessel=True)


def integrator_of(case) -> str:
    """The vessel integrator of a case: ``simulation.integrator``, "auto" = trapezoidal with
    tanks (the tanks' Newmark rule), exponential without."""
    m = case.simulation.integrator
    if m == "auto":
        return "trapezoidal" if case.tanks else "exponential"
    return m


# --------------------------------------------------------------------------- geometry checks
def _footprint(tank):
    """(kind, centre (x, y) body, half sizes or radius, z top, z bottom) of a tank in body axes
    (z down): 'box' (hx, hy) for prismatic tanks, 'disc' r for tanks of revolution."""
    from slosh_cli.geometry import shape_of

    shape = shape_of(tank.geometry)
    x, y, z = (float(v) for v in tank.position)
    pts, _ = shape.boundary(1.0)
    if shape.kind == "prismatic":
        return "box", (x, y), (shape.length / 2, float(np.ptp(pts[:, 0])) / 2), z - shape.height, z
    return "disc", (x, y), float(pts[:, 0].max()), z - shape.height, z


def _overlap(a, b) -> bool:
    """Do two tank footprints (:func:`_footprint`) share volume? (Vertical extents overlap and
    the horizontal shapes overlap: box–box, box–disc, disc–disc.)"""
    ka, ca, sa, ta, ba = a
    kb, cb, sb, tb, bb = b
    if min(ba, bb) - max(ta, tb) <= 1e-9:
        return False
    dx, dy = cb[0] - ca[0], cb[1] - ca[1]
    if ka == kb == "box":
        return abs(dx) < sa[0] + sb[0] - 1e-9 and abs(dy) < sa[1] + sb[1] - 1e-9
    if ka == kb == "disc":
        return math.hypot(dx, dy) < sa + sb - 1e-9
    box, disc, d = (sa, sb, (dx, dy)) if ka == "box" else (sb, sa, (-dx, -dy))
    qx = max(abs(d[0]) - box[0], 0.0)
    qy = max(abs(d[1]) - box[1], 0.0)
    return math.hypot(qx, qy) < disc - 1e-9


def check_tanks_in_ship(case, db=None) -> None:
    """Input errors (exit 2) for tanks that overlap each other, or, with a hydrodynamic
    database, lie outside the hull's plan (|x| > L/2, |y| > B/2 of the waterplane box) or below
    its keel (tank bottom deeper than the draught; tanks above the deck are allowed)."""
    fps = [_footprint(t) for t in case.tanks]
    for i in range(len(fps)):
        for j in range(i + 1, len(fps)):
            if _overlap(fps[i], fps[j]):
                raise SloshInputError(
                    f"tanks[{j}].position: tank {case.tanks[j].name!r} at "
                    f"{list(case.tanks[j].position)} m overlaps tank {case.tanks[i].name!r} "
                    f"(tanks[{i}], at {list(case.tanks[i].position)} m); tanks must not share "
                    "volume"
                )
    if db is None:
        return
    L, B, T = float(db.length), float(db.beam), float(db.draught)
    for i, (t, fp) in enumerate(zip(case.tanks, fps, strict=True)):
        kind, (x, y), s, _, bottom = fp
        hx, hy = (s, s) if kind == "disc" else s
        tol = 1e-9 * L
        if abs(x) + hx > L / 2 + tol or abs(y) + hy > B / 2 + tol:
            raise SloshInputError(
                f"tanks[{i}].position: tank {t.name!r} at {list(t.position)} m reaches "
                f"x = ±{abs(x) + hx:.3g} m, y = ±{abs(y) + hy:.3g} m, outside the hull's plan "
                f"(length {L:g} m, beam {B:g} m: |x| <= {L / 2:g}, |y| <= {B / 2:g})"
            )
        if bottom > T + tol:
            raise SloshInputError(
                f"tanks[{i}].position: the bottom of tank {t.name!r} is at z = {bottom:g} m "
                f"(body axes, z down from the waterline), below the keel at the draught "
                f"{T:g} m"
            )


# --------------------------------------------------------------------------- set-up
def _settle(run, q_t: np.ndarray) -> None:
    """Start a tank at rest in static equilibrium under the rigid accelerations ``q_t`` (tank
    axes; the heel term of an initial heel): a level free surface in the earth frame."""
    from slosh_cli.coupling.kernels.direct_newmark import State, static_pressure
    from slosh_cli.coupling.kernels.modal_newmark import ModalState

    states = []
    for c, st, s0 in zip(run.comps, run.steppers, run.states, strict=True):
        qc = c.S @ q_t
        if run.solver == "modal":
            eta = st.model.static_amplitudes(qc) + s0.eta
            states.append(ModalState(0.0, eta, np.zeros_like(eta), np.zeros_like(eta), qc))
        else:
            p = static_pressure(c.fe, c.fe.B @ qc, run.model.mesh.grid[c.fe.dofs])
            states.append(State(0.0, p + s0.p, np.zeros_like(p), np.zeros_like(p)))
    run.states = states


def mass_bookkeeping(case, p, runs, g: float) -> tuple[object, object, dict]:
    """(p_dry, p_frozen, figures): the dry ship and the ship with frozen liquids (module
    docstring), and the displacement balance."""
    v = case.vessel
    M_l = sum(frozen_mass(r.model) for r in runs)
    J_l = sum(weight_jacobian(r.model.mass, liquid_cg_body(r.model), g) for r in runs)
    m_l = float(sum(r.model.mass for r in runs))
    if v.type == "lumped":
        # the buoyancy that carries the liquids acts at the waterline below their centres of
        # gravity: it cancels the body-axes force and yaw-moment components of their weight in
        # a heeled or trimmed ship (the heel moment of the weight stays, through the tanks)
        G_dry = np.array(p.G, float)
        for r in runs:
            cg = liquid_cg_body(r.model)
            G_dry += weight_jacobian(r.model.mass, (cg[0], cg[1], 0.0), g)
        p_dry = dataclasses.replace(p, G=G_dry)
        p_frozen = dataclasses.replace(p, M_RB=p.M_RB + M_l, G=G_dry - J_l)
        info = {
            "dry_mass_kg": float(p.M_RB[0, 0]),
            "liquid_mass_kg": m_l,
            "convention": "lumped: the given matrices are the dry ship's",
        }
        return p_dry, p_frozen, info
    db = p.db
    buoy = float(db.rho * db.displaced_volume)
    m_given = float(p.M_RB[0, 0])
    if m_l >= buoy:
        raise SloshInputError(
            f"tanks: the liquids weigh {m_l:.4g} kg, more than the displacement "
            f"rho V = {buoy:.4g} kg of the vessel: the ship would sink"
        )
    if v.mass_includes_liquids:
        if m_l >= m_given:
            raise SloshInputError(
                f"vessel.mass_includes_liquids: the liquids ({m_l:.4g} kg) weigh more than the "
                f"loaded ship ({m_given:.4g} kg); give the dry ship's mass and set "
                "mass_includes_liquids: false"
            )
        M_dry = p.M_RB - M_l
        G_dry = p.G + J_l
        p_dry = dataclasses.replace(p, M_RB=M_dry, G=G_dry)
        p_frozen = p
        dry = m_given - m_l
    else:
        p_dry = p
        p_frozen = dataclasses.replace(p, M_RB=p.M_RB + M_l, G=p.G - J_l)
        dry = m_given
    ev = np.linalg.eigvalsh(0.5 * (p_dry.M_RB + p_dry.M_RB.T) + p_dry.A_c * 0)
    if ev.min() <= 0:
        raise SloshInputError(
            "vessel: with the tanks' liquid taken out, the dry ship's inertia is not positive "
            f"(smallest eigenvalue {ev.min():.3g}): the liquids' frozen inertia exceeds the "
            "loaded ship's; check vessel.radii_of_gyration, or give the dry ship "
            "(mass_includes_liquids: false)"
        )
    balance = (dry + m_l - buoy) / buoy
    info = {
        "dry_mass_kg": dry,
        "liquid_mass_kg": m_l,
        "displacement_kg": buoy,
        "displacement_balance": balance,
        "convention": (
            "database mass includes the liquids (subtracted: dry ship)"
            if v.mass_includes_liquids
            else "database mass is the dry ship"
        ),
    }
    return p_dry, p_frozen, info


def build_coupled(case, base_dir=None) -> CoupledSetup:
    """The models of a case with a vessel and tanks (module docstring). Raises
    :class:`SloshInputError` for tanks outside the hull or overlapping, liquids heavier than
    the displacement, a motion on a tank, a solver or damping that does not apply."""

    from slosh_cli.coupling.kernels.tank_set import TankSet
    from slosh_cli.coupling.prescribed import case_runs, merge_timings
    from slosh_cli.coupling.vessel import params_from_case, peak_frequency

    t0 = time.perf_counter()
    sim = case.simulation
    p = params_from_case(case, omega_peak=peak_frequency(case))
    check_tanks_in_ship(case, p.db)
    runs = case_runs(case, sim.dt, base_dir, vessel=True)
    t1 = time.perf_counter()
    g = runs[0].comps[0].fe.g if runs else G
    if runs:
        p_dry, p_frozen, info = mass_bookkeeping(case, p, runs, g)
    else:
        p_dry = p_frozen = p
        info = {}
    if "displacement_balance" in info and abs(info["displacement_balance"]) > 0.01:
        warnings.warn(
            f"dry ship ({info['dry_mass_kg']:.4g} kg) + tank liquids "
            f"({info['liquid_mass_kg']:.4g} kg) and the displacement "
            f"({info['displacement_kg']:.4g} kg) differ by "
            f"{100 * info['displacement_balance']:.1f} %",
            stacklevel=2,
        )
    x0 = p.initial_state(case.vessel.initial.eta, case.vessel.initial.nu)
    for r in runs:
        _, S_x = motion_maps(r.model.position, g, x0.size)
        _settle(r, S_x @ x0)
    coupled = bool(sim.coupled)
    tanks = TankSet(runs, sim.dt, g, feedback=coupled) if runs else None
    timings = {"tanks_s": t1 - t0}
    for r in runs:
        merge_timings(timings, r.timings)
    return CoupledSetup(
        case,
        p_dry if coupled else p_frozen,
        p,
        runs,
        tanks,
        integrator_of(case),
        coupled,
        info,
        timings,
        p_frozen,
    )


# --------------------------------------------------------------------------- run
def simulate_coupled(
    case,
    progress: Callable[[float], None] | None = None,
    *,
    base_dir=None,
    setup: CoupledSetup | None = None,
    sink: Callable | None = None,
    duration: float | None = None,
    block: int = 4096,
    keep_states: bool = False,
    observer: bool | None = None,
    compiled: bool | None = None,
) -> dict:
    """March a case with a vessel — coupled to its tanks, uncoupled, or a ship alone (with or
    without DP; ``observer`` overrides ``thrusters.dp.observer.enabled``).
    ``sink(t, vessel_rows, tank_rows, tank_fields)`` receives blocks of output rows
    (``vessel_rows``: {name: (n × …)} of the vessel histories of ship runs, ``tank_rows``:
    {tank: {history: (n × …)}}, ``tank_fields``: {tank: (times (n_f,), {field: (n_f × …)})} —
    the free surface and wall section at their own interval, :func:`field_every_rows`);
    without a sink everything is returned. Returns a dict: the vessel histories (``time``,
    ``eta``, ``nu``, ``nu_dot``, LF/WF split, environment loads, ``tau_tanks``,
    ``iterations``), ``tanks`` {name: histories, fields and ``field_time``} (without a sink),
    the DP histories (with thrusters), ``attrs`` and ``setup``; ``keep_states``: also the
    tanks' modal states (η, η̇) at every output row (``tank_states``, per run and component;
    :func:`slosh_cli.coupling.energy.coupled_energy`; the numpy loop). ``compiled``: the
    kernel's loop (:meth:`slosh_cli.coupling.kernels.step.Kernel.march`; default: compiled when it
    applies)."""
    from slosh_cli.coupling.kernels.closed_loop import DPControl, dp_from_case, thrust_load_history
    from slosh_cli.coupling.kernels.step import Kernel, n_steps_of
    from slosh_cli.coupling.vessel import environment_loads, split_lf_wf

    setup = setup or build_coupled(case, base_dir)
    sim = case.simulation
    T = sim.duration if duration is None else float(duration)
    n_steps = n_steps_of(T, sim.dt)
    p = setup.p
    L = environment_loads(case, p, n_steps, base_dir)
    t1, t2, env = L["tau_wave1"], L["tau_wave2"], L["env"]
    table = L["wave_table"]
    has_waves = L["waves"] is not None and p.db is not None
    dp = dp_from_case(case, setup.p_loaded, observer=observer)  # designed for the loaded ship
    n_out = n_steps // sim.output_every + 1
    ctl = DPControl(dp, sim.dt, None, n_out) if dp is not None else None
    kernel = Kernel(
        p, sim.dt, setup.method, tanks=setup.tanks, rtol=sim.rtol, max_iter=sim.max_iterations
    )
    x0 = p.initial_state(case.vessel.initial.eta, case.vessel.initial.nu)
    sel_every = sim.output_every
    collected: dict = {"tanks": {r.model.name: {} for r in setup.runs}}
    names = [r.model.name for r in setup.runs]
    waves_field = L["waves"]

    def vessel_rows(i0, i1) -> dict:
        live = kernel.live
        X = live["x"][i0:i1]
        XW = live["x_wf"][i0:i1] if live["x_wf"] is not None else np.zeros_like(X)
        eta, nu = X[:, :6], X[:, 6:12]
        t = live["t"][i0:i1]
        rows = {
            "eta": eta,
            "nu": nu,
            "nu_dot": live["xdot"][i0:i1, 6:12],
            **split_lf_wf(eta, nu, XW),
            "wave_elevation": waves_field.elevation(t)
            if waves_field is not None
            else np.zeros(t.size),
            "tau_tanks": live["tau_tanks"][i0:i1],
            "iterations": live["iterations"][i0:i1].astype(float),
        }
        steps = slice(i0 * sel_every, (i1 - 1) * sel_every + 1, sel_every)
        if table is not None:  # the loads the kernel evaluated at the LF pose
            rows["tau_wave1"] = live["tau_waves"][i0:i1, :6]
            rows["tau_wave2"] = live["tau_waves"][i0:i1, 6:]
        else:
            rows["tau_wave1"], rows["tau_wave2"] = t1[steps], t2[steps]
        rows.update(_env_loads(p, rows, None if env is None else env[steps]))
        return rows

    kept = [[] for _ in setup.runs]
    if setup.tanks is not None:
        setup.tanks.keep_states = keep_states
        setup.tanks.field_every = field_every_rows(case)

    def on_block(i0, i1):
        taken = setup.tanks.take() if setup.tanks is not None else []
        t = kernel.live["t"][i0:i1]
        tank_rows, tank_fields = {}, {}
        for r, tk, kr in zip(setup.runs, taken, kept, strict=True):
            tank_rows[r.model.name] = tk["rows"]
            tank_fields[r.model.name] = (kernel.live["t"][tk["field_rows"]], tk["field"])
            if keep_states:
                kr.append(tk["states"])
        vrows = vessel_rows(i0, i1)
        if sink is not None:
            sink(t, vrows, tank_rows, tank_fields)
        else:
            collected.setdefault("time", []).append(t)
            for k, v in vrows.items():
                collected.setdefault("vessel", {}).setdefault(k, []).append(v)
            for name in names:
                dest = collected["tanks"][name]
                for k, v in tank_rows[name].items():
                    dest.setdefault(k, []).append(v)
                tf, fields = tank_fields[name]
                dest.setdefault("field_time", []).append(tf)
                for k, v in fields.items():
                    dest.setdefault(k, []).append(v)

    march_kw = dict(
        tau=t1 + t2 if table is None else None,
        tau_wf=t1 if has_waves and table is None else None,
        waves=table,
        env=env,
        output_every=sel_every,
        progress=progress,
        on_block=on_block,
        block=block,
    )
    t_march = time.perf_counter()
    r = kernel.march(x0, n_steps, controller=ctl, compiled=compiled, **march_kw)
    t_march = time.perf_counter() - t_march
    out: dict = {}
    if sink is None:
        out["time"] = np.concatenate(collected["time"])
        out.update({k: np.concatenate(v) for k, v in collected["vessel"].items()})
        out["tanks"] = {
            name: {k: np.concatenate(v) for k, v in h.items()}
            for name, h in collected["tanks"].items()
        }
    else:
        out["time"] = r.t
    if ctl is not None:
        ctl.histories(out)
        out["tau_thrust"] = thrust_load_history(ctl.sys, out["thrust"], out["angle"])
        out["setpoint"] = dp.setpoint
        out["axis_limits"] = _axis_limits(dp)
        out["unit_names"] = (
            [u.name for u in dp.system.units] if dp.system is not None else ["surge", "sway", "yaw"]
        )
        out["unit_limits"] = (
            dp.system.limit.copy() if dp.system is not None else dp.allocator.limit.copy()
        )
    out["attrs"] = {
        "coupled": setup.coupled,
        "integrator": setup.method,
        "wave_loads": "follow the LF heading and position"
        if table is not None
        else "at the initial heading and the origin",
        "lf_wf_split": "WF = linear model driven by first-order wave loads; LF = total - WF",
        "omega_c": p.omega_c if p.omega_c is not None else float("nan"),
        "b44_viscous": float(p.B_v[3, 3]),
        "rtol": sim.rtol,
        **{k: v for k, v in r.stats.items() if k != "rtol"},
        "start_ramp_s": L["ramp_time"],
        "radiation": case.vessel.radiation if case.vessel.type == "database" else "lumped",
        **{f"mass_{k}" if not k.startswith("mass") else k: v for k, v in setup.bookkeeping.items()},
        **{f"setup_{k}": v for k, v in setup.timings.items()},
        "march_s": t_march,  # the steps with their outputs (wall time)
    }
    out["setup"] = setup
    if keep_states:  # per run, per component: the (η, η̇) rows of every output row
        out["tank_states"] = [
            [{k: np.concatenate([blk[ci][k] for blk in kr]) for k in ("eta", "v")}
             for ci in range(len(kr[0]))]
            for kr in kept
        ]  # fmt: skip
    return out


def _axis_limits(dp):
    from slosh_cli.coupling.kernels.closed_loop import axis_capacity

    return axis_capacity(dp.allocator)


def _env_loads(p, rows, e) -> dict:
    """Current and wind loads as the model applies them (on ν_LF) at the output rows ``rows``
    (``eta``, ``nu_lf``), from the environment samples ``e`` (n × 4) or None."""
    from slosh_cli.environment.current import current_load, relative_velocity
    from slosh_cli.environment.wind import relative_wind, wind_load

    N = rows["eta"].shape[0]
    res = {"tau_wind": np.zeros((N, 6)), "tau_current": np.zeros((N, 6))}
    if e is None:
        return res
    psi, nu_lf = rows["eta"][:, 5], rows["nu_lf"]
    if p.current is not None:
        res["tau_current"] = current_load(
            relative_velocity(nu_lf, psi, e[:, 0], e[:, 1]), **p.current
        )
    if p.wind is not None:
        res["tau_wind"] = wind_load(*relative_wind(nu_lf, psi, e[:, 2], e[:, 3]), **p.wind)
    return res


#: dataset → (units, long name) of the coupling histories.
COUPLING_HISTORIES = {
    "vessel/tau_tanks": (
        "N, N, N, N m, N m, N m",
        "load of all tank liquids on the ship (dynamic, weight excluded) "
        "[surge, sway, heave, roll, pitch, yaw], body axes about CO",
    ),
    "coupling/iterations": (
        "-",
        "iterations of the vessel's nonlinear terms in the step ending at this row",
    ),
}


def run_coupled_case(case, out_path, progress=None, *, base_dir=None) -> Path:
    """Run a coupled (or uncoupled) ship–tank case and write its HDF5 result at ``out_path``
    (atomically; an interrupted run leaves ``<case>.incomplete.h5``). Layout: the vessel,
    environment (and thrusters) groups of ship runs (:mod:`slosh_cli.coupling.ship_run`), one
    group ``/tanks/<name>`` per tank as in tank-only runs (:mod:`slosh_cli.coupling.prescribed`)
    with the linear-validity figures as attributes, ``/vessel/tau_tanks`` and
    ``/coupling/iterations``; attributes of ``/coupling``: coupled, integrator, tolerance,
    iteration statistics, mass bookkeeping. ``progress(step, n_steps)``. Returns the path."""
    from slosh_cli.coupling.kernels.step import n_steps_of
    from slosh_cli.coupling.prescribed import HISTORIES as TANK_HISTORIES
    from slosh_cli.coupling.prescribed import write_tank_statics
    from slosh_cli.coupling.ship_run import (
        _DP_KEYS,
        HISTORIES,
        WAVE_DIRECTION_CONVENTION,
        _fraction_progress,
    )
    from slosh_cli.io.hdf5 import ResultWriter

    if base_dir is None:
        base_dir = case.base_dir
    out_path = Path(out_path)
    n_steps = n_steps_of(case.simulation.duration, case.simulation.dt)
    cb = _fraction_progress(progress, n_steps)
    attrs = {"run_kind": "coupled", "wave_direction_convention": WAVE_DIRECTION_CONVENTION}
    from slosh_cli.config.checks import check_case

    notes = check_case(case, base_dir)  # refusals (SloshInputError) before the set-up
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        setup = build_coupled(case, base_dir)  # input errors before any file is written
    notes += [str(c.message) for c in caught]
    with ResultWriter(out_path, case, flush_every=4096, attrs=attrs) as w:
        for msg in notes:
            w.warn(msg)
        for r in setup.runs:
            write_tank_statics(w, r)
        created = {"done": False}

        def sink(t, vrows, tank_rows, tank_fields):
            rows = {}
            for k, v in vrows.items():
                name = f"vessel/{k}" if f"vessel/{k}" in HISTORIES or k == "tau_tanks" else None
                if k == "iterations":
                    name = "coupling/iterations"
                elif name is None:
                    name = f"environment/{k}"
                rows[name] = v
            for tname, h in tank_rows.items():
                for k, v in h.items():
                    rows[f"tanks/{tname}/{k}"] = v
            for tname, (tf, fields) in tank_fields.items():
                w.extend_field(f"tanks/{tname}", tf, fields)
            if not created["done"]:
                for name, a in rows.items():
                    if name.startswith("tanks/"):
                        units, long_name = TANK_HISTORIES[name.rsplit("/", 1)[1]]
                    elif name in COUPLING_HISTORIES:
                        units, long_name = COUPLING_HISTORIES[name]
                    else:
                        units, long_name = HISTORIES[name]
                    w.create(name, np.shape(a)[1:], units, long_name)
                created["done"] = True
            w.append(t, rows)

        H = simulate_coupled(case, cb, base_dir=base_dir, setup=setup, sink=sink)
        g = w.file.require_group("coupling")
        for k, v in H["attrs"].items():
            g.attrs[k] = v
        if case.outputs.uncoupled_reference and setup.coupled:
            _write_uncoupled_reference(w, case, setup, base_dir)
        if "tau_command" in H:
            for k, name in _DP_KEYS.items():
                if k in H:
                    units, long_name = HISTORIES[name]
                    w.add_static(name, np.asarray(H[k], float), units, long_name)
            gth = w.file["thrusters"]
            gth.attrs["unit_names"] = list(H["unit_names"])
            gth.attrs["form"] = "units" if case.thrusters.units else "max_force"
            w.add_static(
                "thrusters/setpoint", H["setpoint"], "m, m, rad", "DP set-point [x, y, psi], NED"
            )
            w.add_static(
                "thrusters/max_thrust",
                H["unit_limits"],
                "N",
                "achievable thrust limit of each unit (simple form: axis limits)",
            )
            w.add_static(
                "thrusters/axis_limits",
                H["axis_limits"],
                "N, N, N m",
                "largest |X|, |Y|, |N| each achievable alone",
            )
        if progress is not None:
            progress(n_steps, n_steps)
    return out_path


def _write_uncoupled_reference(w, case, setup, base_dir) -> None:
    """``/vessel_uncoupled/eta`` (and ``nu``): the same ship in the same sea carrying its liquids
    frozen and nothing from the tanks (the paper's uncoupled comparison), on the same time rows
    and with the same integrator, at the cost of a ship-only run."""
    frozen = dataclasses.replace(setup, p=setup.p_frozen, runs=[], tanks=None, coupled=False)
    H = simulate_coupled(case, None, base_dir=base_dir, setup=frozen)
    for k, units, long_name in (
        ("eta", "m, m, m, rad, rad, rad", "position and Euler angles of CO, NED, liquids frozen"),
        ("nu", "m/s, m/s, m/s, rad/s, rad/s, rad/s", "velocity, body axes, liquids frozen"),
    ):
        w.add_static(f"vessel_uncoupled/{k}", H[k], units, long_name)
