"""Runs of a case with a vessel: coupled ship–tank (and the uncoupled comparison), and the one
vessel driver every ship-only and DP run goes through (docs/coupling.md; docs/design.md §7).

:func:`simulate_coupled` marches the models of :func:`slosh_cli.models.coupled.build_coupled`
with the one vessel kernel (:class:`slosh_cli.kernels.step.Kernel`; DP through the controller
of :mod:`slosh_cli.kernels.closed_loop`) and streams blocks of output rows;
:func:`run_coupled_case` writes them to one HDF5 file (the vessel group of ship runs, one group
per tank as in tank-only runs, and ``/coupling``; :mod:`slosh_cli.layout`).
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import threading
import time
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np

from slosh_cli.config.schema import n_steps_of
from slosh_cli.environment.current import current_load, relative_velocity
from slosh_cli.environment.wind import relative_wind, wind_load
from slosh_cli.errors import SloshDivergenceError, SloshRunError
from slosh_cli.io.hdf5 import ResultWriter
from slosh_cli.kernels import nonlinear_coupled as nc
from slosh_cli.kernels import step as kernel_step
from slosh_cli.kernels.closed_loop import DPControl, axis_capacity, thrust_load_history
from slosh_cli.kernels.jit_cache import load_cached
from slosh_cli.kernels.step import Kernel, StepLoads, _wave_columns, lf_pose, linear_step
from slosh_cli.kernels.vessel import split_lf_wf
from slosh_cli.layout import VESSEL_HISTORIES, WAVE_DIRECTION_CONVENTION
from slosh_cli.models import nonlinear as nl
from slosh_cli.models.checks import check_case
from slosh_cli.models.coupled import CoupledSetup, build_coupled
from slosh_cli.models.dp import dp_from_case
from slosh_cli.models.nonlinear import NonlinearSetup, build_coupled_nonlinear
from slosh_cli.models.tanks import field_every_rows
from slosh_cli.models.vessel import environment_loads, heading_warnings, ship_attrs
from slosh_cli.runs import dp_stability, one_way
from slosh_cli.runs.points import write_point_histories
from slosh_cli.runs.results import (
    collect_rows,
    dp_rows,
    fraction_progress,
    nonlinear_result,
    write_tank_statics,
    write_thruster_statics,
)
from slosh_cli.vessel.dynamics import MIRROR, wf_hold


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
    dp_histories: bool = True,
    environment: dict | None = None,
    motion_only: bool = False,
) -> dict:
    """March a case with a vessel — coupled to its tanks, uncoupled, or a ship alone (with or
    without DP; ``observer`` overrides ``thrusters.dp.observer.enabled``).
    ``sink(t, vessel_rows, tank_rows, tank_fields)`` receives blocks of output rows
    (``vessel_rows``: {name: (n × …)} of the vessel histories of ship runs and, with DP, the
    thruster histories by their dataset paths (:data:`slosh_cli.layout.DP_DATASETS`);
    ``tank_rows``: {tank: {history: (n × …)}}; ``tank_fields``: {tank: (times (n_f,),
    {field: (n_f × …)})} — the free surface and wall section at their own interval,
    :func:`field_every_rows`); without a sink everything is returned. Returns a dict: the
    vessel histories (``time``, ``eta``, ``nu``, ``nu_dot``, LF/WF split, environment loads,
    ``tau_tanks``, ``iterations``), ``tanks`` {name: histories, fields and ``field_time``} and
    the DP histories (without a sink), the DP system's set-point and limits, ``attrs`` and
    ``setup``; ``keep_states``: also the tanks' modal states (η, η̇) at every output row
    (``tank_states``, per run and component; :func:`slosh_cli.models.energy.coupled_energy`;
    the numpy loop). ``compiled``: the kernel's loop (:meth:`slosh_cli.kernels.step.Kernel.
    march`; default: compiled when it applies). ``dp_histories`` False: no DP history, in the
    sink's rows or in the result (a run that only needs the ship's motion). ``environment``:
    the case's :func:`~slosh_cli.models.vessel.environment_loads` on this run's step grid,
    computed once for several runs of one sea (the uncoupled reference beside the coupled run:
    they depend on the hull's database alone, not on the masses); default computed here.
    ``motion_only``: the sink's vessel rows are η and ν alone, none of the histories derived
    from them (the uncoupled reference keeps only those; a linear run)."""
    if isinstance(setup, NonlinearSetup) or (setup is None and _nonlinear(case)):
        setup = setup or build_coupled_nonlinear(case, base_dir)
        if not setup.coupled:  # simulation.coupled: false — the frozen ship drives the tanks
            return one_way.simulate_one_way_nonlinear(
                case, simulate_coupled, progress, base_dir=base_dir, setup=setup, sink=sink,
                duration=duration, block=block)  # fmt: skip
        return simulate_coupled_nonlinear(case, progress, base_dir=base_dir, setup=setup,
                                          sink=sink, duration=duration, block=block,
                                          compiled=compiled, keep_states=keep_states,
                                          dp_histories=dp_histories,
                                          environment=environment)  # fmt: skip
    setup = setup or build_coupled(case, base_dir)
    sim = case.simulation
    T = sim.duration if duration is None else float(duration)
    n_steps = n_steps_of(T, sim.dt)
    p = setup.p
    L = _environment(case, p, n_steps, base_dir, environment)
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
    waves_field = L["waves"]

    def vessel_rows(i0, i1) -> dict:
        live = kernel.rows(i0, i1)  # the kernel's block of rows (streamed: kept nowhere else)
        X = live["x"]
        eta, nu = X[:, :6], X[:, 6:12]
        if motion_only:
            return {"eta": eta, "nu": nu}
        # rows past a blow-up of the state hold inf or NaN: the writer names the first one
        # (SloshDivergenceError), so the histories derived from them warn of nothing
        with np.errstate(invalid="ignore", over="ignore"):
            XW = live["x_wf"] if live["x_wf"] is not None else np.zeros_like(X)
            t = live["t"]
            rows = {
                "eta": eta,
                "nu": nu,
                "nu_dot": live["xdot"][:, 6:12],
                **split_lf_wf(eta, nu, XW),
                "wave_elevation": waves_field.elevation(t)
                if waves_field is not None
                else np.zeros(t.size),
                "tau_tanks": live["tau_tanks"],
                "iterations": live["iterations"].astype(float),
            }
            steps = slice(i0 * sel_every, (i1 - 1) * sel_every + 1, sel_every)
            if table is not None:  # the loads the kernel evaluated at the LF pose
                rows["tau_wave1"] = live["tau_waves"][:, :6]
                rows["tau_wave2"] = live["tau_waves"][:, 6:]
            else:
                rows["tau_wave1"], rows["tau_wave2"] = t1[steps], t2[steps]
            rows.update(_env_loads(p, rows, None if env is None else env[steps]))
        return rows

    kept = [[] for _ in setup.runs]
    if setup.tanks is not None:
        setup.tanks.keep_states = keep_states
        setup.tanks.field_every = field_every_rows(case, vessel=True)

    def on_block(i0, i1):
        taken = setup.tanks.take() if setup.tanks is not None else []
        t = kernel.times(np.arange(i0, i1))
        tank_rows, tank_fields = {}, {}
        for r, tk, kr in zip(setup.runs, taken, kept, strict=True):
            tank_rows[r.model.name] = tk["rows"]
            tank_fields[r.model.name] = (kernel.times(tk["field_rows"]), tk["field"])
            if keep_states:
                kr.append(tk["states"])
        vrows = vessel_rows(i0, i1)
        if sink is not None:
            if ctl is not None and dp_histories:  # the DP histories of these rows, by path
                vrows.update(dp_rows(ctl.history_rows(i0, i1)))
            sink(t, vrows, tank_rows, tank_fields)
        else:
            collect_rows(collected, t, vrows, tank_rows, tank_fields)

    loads = StepLoads(
        tau=t1 + t2 if table is None else None,
        tau_wf=t1 if has_waves and table is None else None,
        env=env,
        waves=table,
    )
    # numba's first load of the cached loop in a process (≈ 0.3 s: its registries, the machine
    # code) is set-up, not the march's: march_s grows with the run's length alone. Asked without
    # the DP controller, whose own test needs its first control (made in the march); once in
    # a process (a loaded loop has its overload: numba's index is not read again)
    t_load = time.perf_counter()
    if compiled is not False and kernel.compilable(None, table):
        steps = kernel_step._compiled().march_steps
        if not steps.overloads:
            load_cached((steps,))
    t_march = time.perf_counter()
    t_load = t_march - t_load
    r = kernel.march(x0, n_steps, loads=loads, controller=ctl, output_every=sel_every,
                     progress=progress, on_block=on_block, block=block, compiled=compiled,
                     stream=True)  # fmt: skip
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
    if ctl is not None:  # streamed: the sink had the histories block by block
        _dp_outputs(out, ctl, dp, histories=sink is None and dp_histories)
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
        "kernel_load_s": t_load,  # the compiled loop read from numba's cache (wall time)
        "march_s": t_march,  # the steps with their outputs (wall time)
    }
    out["setup"] = setup
    out["ship"] = ship_attrs(setup.p_loaded)
    if keep_states:  # per run, per component: the (η, η̇) rows of every output row
        out["tank_states"] = [
            [{k: np.concatenate([blk[ci][k] for blk in kr]) for k in ("eta", "v")}
             for ci in range(len(kr[0]))]
            for kr in kept
        ]  # fmt: skip
    return out


def _environment(case, p, n_steps: int, base_dir, given: dict | None) -> dict:
    """:func:`environment_loads` of a run of ``n_steps`` steps: ``given`` (computed once for
    several runs, checked to be on this grid) or computed now."""
    if given is None:
        return environment_loads(case, p, n_steps, base_dir)
    if np.shape(given["t"]) != (n_steps + 1,):
        raise ValueError(f"the environment loads given are on {np.shape(given['t'])[0]} time "
                         f"points; this run has {n_steps + 1}")  # fmt: skip
    return given


def _dp_outputs(out: dict, ctl, dp, histories: bool = True) -> None:
    """The DP outputs of a run into ``out``: its histories (:meth:`DPControl.histories` and the
    thrust's load; ``histories`` False: none, a streamed run's sink had them), the set-point,
    the axes' and the units' limits and names."""
    if histories:
        ctl.histories(out)
        out["tau_thrust"] = thrust_load_history(ctl.sys, out["thrust"], out["angle"])
    out["setpoint"] = dp.setpoint
    out["axis_limits"] = axis_capacity(dp.allocator)
    out["unit_names"] = (
        [u.name for u in dp.system.units] if dp.system is not None else ["surge", "sway", "yaw"]
    )
    out["unit_limits"] = (
        dp.system.limit.copy() if dp.system is not None else dp.allocator.limit.copy()
    )


def _env_loads(p, rows, e) -> dict:
    """Current and wind loads as the model applies them (on ν_LF) at the output rows ``rows``
    (``eta``, ``nu_lf``), from the environment samples ``e`` (n × 4) or None."""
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


#: the group of each vessel row of :func:`simulate_coupled` (the others: ``/environment``)
_VESSEL_ROW_GROUP = {**{k: "vessel" for k in (*VESSEL_HISTORIES, "tau_tanks")},
                     "iterations": "coupling"}  # fmt: skip


def run_coupled_case(case, out_path, progress=None, *, base_dir=None) -> Path:
    """Run a coupled (or uncoupled) ship–tank case and write its HDF5 result at ``out_path``
    (atomically; an interrupted run leaves ``<case>.incomplete.h5``). Layout: the vessel,
    environment (and thrusters) groups of ship runs (:mod:`slosh_cli.runs.ship`), one
    group ``/tanks/<name>`` per tank as in tank-only runs (:mod:`slosh_cli.runs.tank_only`)
    with the linear-validity figures as attributes, ``/vessel/tau_tanks`` and
    ``/coupling/iterations``; attributes of ``/coupling``: coupled, integrator, tolerance,
    iteration statistics, mass bookkeeping. ``progress(step, n_steps)``. Returns the path."""
    if base_dir is None:
        base_dir = case.base_dir
    out_path = Path(out_path)
    n_steps = case.simulation.n_steps
    cb = fraction_progress(progress, n_steps)
    attrs = {"run_kind": "coupled", "wave_direction_convention": WAVE_DIRECTION_CONVENTION}
    notes = check_case(case, base_dir)  # refusals (SloshInputError) before the set-up
    nonlin = _nonlinear(case)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        # input errors before any file is written
        setup = build_coupled_nonlinear(case, base_dir) if nonlin else build_coupled(case, base_dir)
    notes += [str(c.message) for c in caught]
    if nonlin:  # the screening is linear: the case's nonlinear tanks by their linear models
        screened = dp_sloshing_screen(*_linear_copy(case, base_dir), base_dir)
    else:
        screened = dp_sloshing_screen(case, setup, base_dir)
    notes += [msg for _, msg in screened.values() if msg]
    with ResultWriter(out_path, case, flush_every=4096, attrs=attrs) as w:
        for msg in notes:
            w.warn(msg)
        if nonlin:
            for nt in setup.tanks:
                nl.write_statics(w, nt)
            for r in setup.runs:  # the linear tanks of a mix
                write_tank_statics(w, r)
        else:
            for r in setup.runs:
                write_tank_statics(w, r)
        created = {"done": False}

        def sink(t, vrows, tank_rows, tank_fields):
            rows = {}
            for k, v in vrows.items():  # a DP history comes by its dataset path
                rows[k if "/" in k else _VESSEL_ROW_GROUP.get(k, "environment") + f"/{k}"] = v
            for tname, h in tank_rows.items():
                for k, v in h.items():
                    rows[f"tanks/{tname}/{k}"] = v
            if not created["done"]:
                for name, a in rows.items():
                    w.create(name, np.shape(a)[1:])
                created["done"] = True
            try:
                for tname, (tf, fields) in tank_fields.items():
                    w.extend_field(f"tanks/{tname}", tf, fields)
            except SloshDivergenceError as exc:
                # a field out of range: the rows before its time (the vessel's among them) are
                # kept, as when a history leaves its range
                # (past a stop of the march the tanks' rows may end before the vessel's)
                n = min([len(t)] + [len(v) for v in rows.values()])
                before = np.asarray(t)[:n] < exc.time
                if before.any():
                    w.append(np.asarray(t)[:n][before],
                             {k: v[:n][before] for k, v in rows.items()})  # fmt: skip
                raise
            w.append(t, rows)

        reference, env_loads = None, None
        if case.outputs.uncoupled_reference and setup.coupled:
            # the sea's loads once for both runs (the same hull database: only it enters them)
            env_loads = environment_loads(case, setup.p, n_steps, base_dir)
            reference = UncoupledReference(case, setup.frozen() if nonlin else setup, base_dir,
                                           environment=env_loads)  # fmt: skip
        # beside the coupled march when the cores allow; stopped if anything below fails
        with reference if reference is not None else contextlib.nullcontext():
            H = simulate_coupled(case, cb, base_dir=base_dir, setup=setup, sink=sink,
                                 environment=env_loads)  # fmt: skip
            lf = "vessel/eta_lf" if "vessel/eta_lf" in w.file else "vessel/eta"
            # the LF heading alone (one column, not the 6 of the whole history: docs/performance.md)
            for msg in heading_warnings(case, w.file["time"][:], w.file[lf][:, 5]):
                w.warn(msg)
            write_point_histories(w, case)
            w.file.attrs.update(H.pop("ship"))
            g = w.file.require_group("coupling")
            for k, v in H["attrs"].items():
                g.attrs[k] = v
            for name, (tattrs, verdict) in H.get("verdicts", {}).items():
                for k, v in tattrs.items():
                    w.file[f"tanks/{name}"].attrs[k] = v
                for msg in verdict.warnings:
                    w.warn(f"tank {name!r} (nonlinear model): {msg}")
            if H.get("stopped") is not None:
                name, msg = H["stopped"]
                raise SloshRunError(f"tank {name!r}: the nonlinear model stops: {msg}")
            if reference is not None:
                reference.write(w)
        for name, (sattrs, _) in screened.items():
            w.file[f"tanks/{name}"].attrs.update(sattrs)
        if "setpoint" in H:  # DP: the histories came with the rows (streamed), the statics here
            write_thruster_statics(w, H, case)
        if progress is not None:
            progress(n_steps, n_steps)
    return out_path


def _linear_copy(case, base_dir=None) -> tuple:
    """(case, set-up) of ``case`` with every tank linear (a nonlinear tank by the FE model of
    its box: the same at small amplitude, docs/nonlinear.md §9) for the DP screening, or
    (case, None) without DP (nothing to screen)."""
    th = getattr(case, "thrusters", None)
    if th is None or not th.enabled:
        return case, None
    lin = case.model_copy(deep=True)
    for t in lin.tanks:
        t.nonlinear = None
        t.model = "linear"
    return lin, build_coupled(lin, base_dir)


def dp_sloshing_screen(case, setup: CoupledSetup, base_dir=None) -> dict:
    """The screening of the DP closed loop with the sloshing of each tank
    (:mod:`slosh_cli.runs.dp_stability`): {tank: (attributes, warning or None)}; empty without
    enabled thrusters, tank modes or coupling. One calm-water run of the case's own models
    (``setup``, reused: every march starts from the runs' initial states)."""
    th = getattr(case, "thrusters", None)
    if setup is None or th is None or not th.enabled or not setup.coupled or setup.tanks is None:
        return {}
    lowest = {}  # tank: its lowest sloshing frequency [rad/s] (closed full tanks have none)
    for r in setup.runs:
        w2 = np.concatenate([np.asarray(getattr(st, "lam", ()), float)
                             for st in r.steppers] or [np.zeros(0)])  # fmt: skip
        if np.any(w2 > 1e-12):
            lowest[r.model.name] = math.sqrt(float(w2[w2 > 1e-12].min()))
    if not lowest:
        return {}
    w0 = min(lowest.values())
    calm = dp_stability.screening_case(case, w0)
    H = simulate_coupled(calm, None, base_dir=base_dir, setup=setup)
    T = calm.simulation.duration
    return {
        name: dp_stability.assess(name, H["time"], H["tanks"][name]["load_on_vessel"], w, T)
        for name, w in lowest.items()
    }


def _non_finite_stop(bad, dt, every, i, vr, trs, emit) -> str:
    """The stop of a nonlinear coupled run whose state left the numbers at step ``bad``: the
    block's rows before it are emitted (the incomplete file keeps them) and the message gives
    the time and the last finite row's surface (crest, slope: docs/nonlinear.md §6)."""
    good = max(0, min(bad // every - i, len(vr["x"])))
    if good:
        emit(i, i + good, {k: v[:good] for k, v in vr.items()},
             [{k: v[:good] for k, v in tr.items()} for tr in trs])  # fmt: skip
    msg = f"non-finite state at step {bad} (t = {bad * dt:.3f} s)"
    if good:
        me = trs[0]["ME"][good - 1]
        msg += (f"; the last finite row at t = {(i + good - 1) * every * dt:.3f} s: crest "
                f"{me[1]:.3f} m, slope {me[0]:.2f}")  # fmt: skip
    return msg


class _Stopped(Exception):
    """Raised in the uncoupled reference's march to end it (:meth:`UncoupledReference.stop`)."""


class UncoupledReference:
    """``/vessel_uncoupled/eta`` (and ``nu``): the same ship in the same sea carrying its liquids
    frozen and nothing from the tanks (the paper's uncoupled comparison), on the same time rows
    and with the same integrator, at the cost of its march: ``environment``, the sea's loads the
    coupled run computed (the same hull database, the same sea), and rows of η and ν alone
    (``motion_only``): 0.081 → 0.052 s in a sweep-bench case of 0.26 s (docs/performance.md).

    :meth:`start` runs it in a thread beside the coupled march when a run has the cores to
    itself (:data:`slosh_cli.kernels.step.PIPELINE`; its compiled loop releases the GIL), and
    :meth:`write` waits for it; ``with`` it, it is started, and stopped at its next block of
    rows if the block fails (:meth:`stop`). Otherwise (the workers of a local sweep, sharing
    the cores) :meth:`write` runs it then, after the march. The same numbers either way: its
    own state, the set-up only read (tests/runs/test_coupled.py)."""

    def __init__(self, case, setup, base_dir, environment: dict | None = None):
        self.case = case
        self.environment = environment  # the coupled run's environment loads, shared
        self.setup = dataclasses.replace(setup, p=setup.p_frozen, runs=[], tanks=None,
                                         coupled=False)  # fmt: skip
        self.base_dir = base_dir
        sim = case.simulation
        n_rows = n_steps_of(sim.duration, sim.dt) // sim.output_every + 1
        self.kept = {k: np.empty((n_rows, 6)) for k in ("eta", "nu")}
        self.done = 0
        self._halt = threading.Event()
        self._thread: threading.Thread | None = None
        self._error: BaseException | None = None

    def _sink(self, t, vrows, tank_rows, tank_fields) -> None:
        if self._halt.is_set():
            raise _Stopped
        i0, i1 = self.done, self.done + len(t)
        for k, a in self.kept.items():  # its motion alone, not every history of a run
            a[i0:i1] = vrows[k]
        self.done = i1

    def _run(self) -> None:
        simulate_coupled(self.case, None, base_dir=self.base_dir, setup=self.setup,
                         sink=self._sink, dp_histories=False, environment=self.environment,
                         motion_only=True)  # fmt: skip

    def _run_caught(self) -> None:
        try:
            self._run()
        except _Stopped:
            pass
        except BaseException as exc:  # raised again by write(), in the caller's thread
            self._error = exc

    def start(self) -> None:
        """Run it in a thread now, if a run has the cores to itself (class docstring)."""
        if kernel_step.PIPELINE:
            self._thread = threading.Thread(target=self._run_caught, daemon=True,
                                            name="slosh-uncoupled-reference")  # fmt: skip
            self._thread.start()

    def stop(self) -> None:
        """End a started run at its next block and wait for it."""
        self._halt.set()
        if self._thread is not None:
            self._thread.join()

    def __enter__(self) -> UncoupledReference:
        self.start()
        return self

    def __exit__(self, kind, exc, tb) -> bool:
        if kind is not None:  # the coupled run failed or was interrupted: nothing to wait for
            self.stop()
        return False

    def write(self, w) -> None:
        """Wait for the run (or run it now) and write its motion into the result ``w``."""
        if self._thread is None:
            self._run()
        else:
            self._thread.join()
            if self._error is not None:
                raise self._error
        for k in ("eta", "nu"):
            w.add_static(f"vessel_uncoupled/{k}", self.kept[k][: self.done])


# --------------------------------------------------------------------------- nonlinear tanks
def _nonlinear(case) -> bool:
    """Whether any of the case's tanks uses the nonlinear model (the others, linear, are
    stepped in the same step: docs/nonlinear.md, "Mixed tanks")."""
    return any(t.model == "nonlinear" for t in case.tanks)


def simulate_coupled_nonlinear(case, progress=None, *, base_dir=None, setup=None, sink=None,
                               duration=None, block: int = 4096, compiled=None,
                               keep_states: bool = False, dp_histories: bool = True,
                               environment: dict | None = None) -> dict:  # fmt: skip
    """:func:`simulate_coupled` for a ship with nonlinear tanks, and linear ones if the case
    mixes them (their :class:`~slosh_cli.kernels.tank_set.TankSet` closure in the same step):
    the step of :mod:`slosh_cli.kernels.nonlinear_coupled` (compiled for one nonlinear tank,
    alone or with modal linear tanks, with DP or without; the numpy reference for several
    nonlinear tanks, a directly solved linear tank, ``keep_states`` with linear tanks, a DP
    set-point schedule or ``compiled=False``; the attribute ``kernel_loop`` says which), the
    same vessel rows and tank rows (of a nonlinear
    tank the wall-probe pressure histories, the free-surface and wall-pressure fields; a
    linear tank's rows as its coupled linear run writes them), the validity verdict per
    nonlinear tank (``verdicts``) and a stop beyond the model's limits (``stopped``).
    ``keep_states``: the linear tanks' modal states (``tank_states``, as
    :func:`simulate_coupled`) and the nonlinear tanks' β, β̇ (``nonlinear_states``) of every
    output row. ``dp_histories`` False: no DP history; ``environment``: the environment loads
    computed once (:func:`simulate_coupled`)."""
    cm = nc.cm
    setup = setup or build_coupled_nonlinear(case, base_dir)
    sim = case.simulation
    T = sim.duration if duration is None else float(duration)
    n_steps = n_steps_of(T, sim.dt)
    dt, every = sim.dt, sim.output_every
    p = setup.p
    L = _environment(case, p, n_steps, base_dir, environment)
    t1, t2, env = L["tau_wave1"], L["tau_wave2"], L["env"]
    table = L["wave_table"]
    has_waves = L["waves"] is not None and p.db is not None
    waves_field = L["waves"]
    tau = t1 + t2 if table is None else None
    tau_wf = t1 if has_waves and table is None else None
    wf = tau_wf is not None or table is not None
    ncol = 2 if wf else 1
    t_set = time.perf_counter()
    ls = linear_step(p, dt, setup.method)
    n = ls.A.shape[0]
    ship = nc.ship_of(ls, every, ncol, sim.rtol, sim.max_iterations, hold=wf_hold(p))
    g = cm.nonlinear_function(p)
    prm = cm.pack_nonlinear(p)
    x0 = p.initial_state(case.vessel.initial.eta, case.vessel.initial.nu)
    x = np.zeros((n, ncol))
    x[:, 0] = x0
    e0 = env[0].tolist() if env is not None else [0.0] * 4
    g_n = np.array(g(x0[:12].tolist(), *e0, [0.0] * 6))
    g_m = g_n.copy()
    lf = np.array([lf_pose(x, wf), lf_pose(x, wf)])
    tw = np.zeros((6, ncol))
    if table is not None:
        tw = _wave_columns(table(0, lf[0]), ncol)
    u = np.zeros((12, ncol))
    u[:, 0] = g_n
    if tau is not None:
        u[6:, 0] += tau[0]
    if tau_wf is not None:
        u[6:, 1] += tau_wf[0]
    u[6:] += tw
    tanks = setup.tanks
    refs = [nc.tank_of(nt.box, nt.position, n, compiled=False) for nt in tanks]
    states = [tuple(np.zeros((ncol, nt.box.n_modes)) for _ in range(3)) for nt in tanks]
    for nt, st in zip(tanks, states, strict=True):  # tanks[i].initial: that surface, still
        if nt.beta0 is not None:
            st[0][0] = nt.beta0
    linear = setup.linear  # the linear tanks of a mix, or None
    fe = field_every_rows(case, vessel=True)
    if linear is not None:
        linear.prepare(ls)
        linear.start(ncol)
        linear.keep_states, linear.field_every = keep_states, fe
    tT0 = nc.start_numpy(ship, x, u, refs, states, linear=linear)
    if linear is not None:
        linear.record(0)
    n_out = n_steps // every + 1
    dpd = None  # DP (models/dp.py): the controller (kernels/closed_loop.py DPControl)
    dps = dp_from_case(case, setup.p_loaded)
    if dps is not None:
        ctl = DPControl(dps, dt, None, n_out)
        xl = x[:12, 0].tolist()
        y0 = [xl[0], xl[1], xl[5]]
        w0 = np.asarray(ctl.control(0.0, y0, [xl[6], xl[7], xl[11]], 0), float)
        dpd = {"ctl": ctl, "H": np.ascontiguousarray(ls.H), "t0": 0.0, "y": y0, "w": w0}
    # the compiled loop steps one nonlinear tank, alone or with modal linear tanks, with DP or
    # without; several nonlinear tanks, a directly solved linear tank (compressible, full), the
    # linear tanks' modal states of every row (keep_states) or a DP loop the compiled loop does
    # not hold (a set-point schedule): the numpy reference
    compiled = (compiled is not False and len(tanks) == 1 and nc.nk.AVAILABLE
                and (dpd is None or dpd["ctl"].compiled_inputs() is not None)
                and (linear is None or (linear.all_modal and not keep_states)))  # fmt: skip
    dst = None  # the DP state's arrays of the compiled loop (kernels/compiled.py dp_arrays)
    tabs = (np.ascontiguousarray(tau) if tau is not None else np.zeros((0, 6)),
            np.ascontiguousarray(tau_wf) if tau_wf is not None else np.zeros((0, 6)),
            np.ascontiguousarray(env) if env is not None else np.zeros((0, 4)))  # fmt: skip
    if compiled:
        tk = nc.tank_of(tanks[0].box, tanks[0].position, n, dt=dt)
        if table is not None:
            wv = cm.WaveTable(True, *cm.wave_inputs(table), MIRROR.copy(), table.ramp)
        else:
            z = np.zeros(0)
            wv = cm.WaveTable(False, z, np.zeros(1, np.int64), z, z, z, z, z, z, np.zeros(2),
                              np.zeros((2, 6, 0)), np.zeros((2, 6, 0)), np.zeros((2, 6, 0)),
                              np.zeros(0, np.int64), np.ones(6), np.zeros(n_steps + 1))  # fmt: skip
        wk = nc.wave_work(wv)
        nc.wave_turns(wk, wv, dt)
        if linear is not None:  # after the start: the states are the consistent ones
            lmodes, lstate, _, lpack = nc.linear_pack(linear, ncol, 0)
        # the DP loop's arrays (off without DP): the thrust's map is the ship's H (the closure
        # adds M_a M⁻¹ w itself)
        dpp, dpst, dst, REC = cm.dp_arrays(dpd["ctl"] if dpd is not None else None, n_out, dt,
                                           ls.H, np.zeros((6, 6)))  # fmt: skip
    t_set = time.perf_counter() - t_set
    # row 0: the start
    nu_dot0 = ls.A[6:12] @ x[:, 0] + ls.B[6:12] @ u[:, 0]
    tw1 = tw[:, 1] if ncol > 1 else tw[:, 0]
    u_rec = u[:, 0].copy()  # the input at t0 with the thrust there (DP)
    if dpd is not None:
        u_rec[6:] += dpd["ctl"].load_now
    row0 = {"x": x[:12, 0].copy()[None], "xdot": (ls.A[:12] @ x[:, 0] + ls.B[:12] @ u_rec)[None],
            "x_wf": (x[:12, 1] if ncol > 1 else np.zeros(12))[None], "tau_tanks": tT0[:, 0][None],
            "iterations": np.zeros(1),
            "tau_waves": np.concatenate([tw1, tw[:, 0] - tw1])[None]}  # fmt: skip
    tank0 = []
    for nt, ref, st in zip(tanks, refs, states, strict=True):
        q0 = ref[1] @ nu_dot0 + ref[2] @ x[:, 0]
        MI, L0, _, _ = nc.tank_closure_numpy(nt.box, st[0][0], st[1][0], np.zeros(3), 0.0, ref[4])
        tank0.append({"TL": (MI @ q0 + L0 - nt.upright)[None], "BE": st[0][0][None].copy(),
                      "BD": st[1][0][None].copy(), "QT": q0[None],
                      "ME": nc.nk.measures_numpy(nt.box, np.concatenate(
                          [st[0][0], np.zeros(nt.box.n_modes)]))[None]})  # fmt: skip
    collected: dict = {"time": [], "vessel": {}, "tanks": {t.name: {} for t in case.tanks}}
    kept_nl = {nt.name: [] for nt in tanks}
    kept_lin = [[] for _ in setup.runs]
    meas_all = {nt.name: [] for nt in tanks}
    stats = np.zeros(4, dtype=np.int64)
    stopped = None
    t_march = time.perf_counter()

    def emit(i0, i1, vr, trs):
        """Output rows i0 … i1 − 1: ``vr`` the vessel arrays, ``trs`` per tank."""
        nonlocal stopped
        t = i0 * every * dt + every * dt * np.arange(i1 - i0)
        X, XW = vr["x"], vr["x_wf"]
        eta, nu = X[:, :6], X[:, 6:12]
        steps = slice(i0 * every, (i1 - 1) * every + 1, every)
        rows = {"eta": eta, "nu": nu, "nu_dot": vr["xdot"][:, 6:12], **split_lf_wf(eta, nu, XW),
                "wave_elevation": waves_field.elevation(t) if waves_field is not None
                else np.zeros(t.size),
                "tau_tanks": vr["tau_tanks"],
                "iterations": vr["iterations"].astype(float)}  # fmt: skip
        if table is not None:
            rows["tau_wave1"], rows["tau_wave2"] = vr["tau_waves"][:, :6], vr["tau_waves"][:, 6:]
        else:
            rows["tau_wave1"], rows["tau_wave2"] = t1[steps], t2[steps]
        rows.update(_env_loads(p, rows, None if env is None else env[steps]))
        tank_rows, tank_fields = {}, {}
        for nt, tr in zip(tanks, trs, strict=True):
            S, BD = tr["BE"], tr["BD"]  # the pressures' R from the kinematic equation
            h = nl.history_rows(nt, S, tr["QT"], tr["TL"], kernel=nc.nk, rates=BD)
            h["validity_measures"] = tr["ME"]
            tank_rows[nt.name] = h
            fr = np.nonzero((np.arange(i0, i1) % fe) == 0)[0]
            tank_fields[nt.name] = (t[fr], nl.field_rows(nt, S[fr], tr["QT"][fr], kernel=nc.nk,
                                                         rates=BD[fr]))  # fmt: skip
            meas_all[nt.name].append((t, tr["ME"]))
            v = nl.validity.check(nt.box, t, tr["ME"])
            if v.stop is not None and stopped is None:
                stopped = (nt.name, v.stop)
            if keep_states:
                kept_nl[nt.name].append((tr["BE"], tr["BD"]))
        if linear is not None:
            _linear_rows(linear, setup.runs, i0, i1, every * dt, tank_rows, tank_fields,
                         kept_lin if keep_states else None)  # fmt: skip
        if sink is not None:
            if dpd is not None and dp_histories:  # the DP histories of these rows, by path
                rows.update(dp_rows(dpd["ctl"].history_rows(i0, i1)))
            sink(t, rows, tank_rows, tank_fields)
        else:
            collect_rows(collected, t, rows, tank_rows, tank_fields)

    emit(0, 1, row0, tank0)
    rows_per = max(1, min(block, max(1, n_steps // (100 * every))))
    i = 1
    while i < n_out and stopped is None:
        i1 = min(n_out, i + rows_per)
        m0, m1 = (i - 1) * every, (i1 - 1) * every if i1 < n_out else n_steps
        if compiled:
            out = nc.outputs_of(i1 - i, tanks[0].box.n_modes)
            lin_c = None
            if linear is not None:
                lin_c = (lmodes, lstate, nc.linear_rows(lmodes, i1 - i))
            dpc = (dpp, dpst, REC[i:i1])
            try:
                nc.march(ship, x, u, g_n, g_m, lf, tw, tabs, prm, wv, wk, tk, states[0], out,
                         m0, m1, i, linear=lin_c, dp=dpc)  # fmt: skip
                while out[-1][4]:  # paused for an allocation by the reference's linear program
                    dpd["ctl"].allocate_paused(dst)
                    m_p = int(out[-1][4])
                    out[-1][4] = 0
                    nc.march(ship, x, u, g_n, g_m, lf, tw, tabs, prm, wv, wk, tk, states[0],
                             out, m_p, m1, i, linear=lin_c, dp=dpc)  # fmt: skip
            except ZeroDivisionError:  # a singular modal matrix: the state left the numbers
                stopped = (
                    tanks[0].name,
                    f"singular modal system within steps {m0}–{m1} "
                    f"(t = {m0 * dt:.3f}–{m1 * dt:.3f} s): the surface left the model",
                )
                break
            X, XD, XW, TT, IT, TL, BE, BD, ME, QT, TWV, st = out
            stats[0] += st[0]
            stats[1] = max(stats[1], st[1])
            stats[2] += st[2]
            vr = {"x": X, "xdot": XD, "x_wf": XW, "tau_tanks": TT, "iterations": IT,
                  "tau_waves": TWV}  # fmt: skip
            trs = [{"TL": TL, "BE": BE, "BD": BD, "QT": QT, "ME": ME}]
            if lin_c is not None:  # the linear tanks' rows, as the linear kernel's loop gives them
                TLb, PRb, frows, FE, FQ, nfield = lin_c[2]
                nf = int(nfield[0])
                linear.put_block(i, TLb, PRb, frows[:nf], FE[:nf], FQ[:nf])
            bad = st[3]
        else:
            r = nc.march_numpy(ship, x, u, g_n, g_m, tabs, g, refs, states, m0, m1,
                               waves=table, lf=lf, linear=linear, dp=dpd)  # fmt: skip
            st = r["stats"]
            stats[0] += st[0]
            stats[1] = max(stats[1], st[1])
            stats[2] += st[2]
            vr = {k: np.array(r[k]) for k in ("x", "xdot", "x_wf", "tau_tanks", "iterations")}
            vr["tau_waves"] = np.array(r["tau_waves"]) if r["tau_waves"] else np.zeros((i1 - i, 12))
            trs = []
            for nt, rt in zip(tanks, r["tanks"], strict=True):
                BE, BD = np.array(rt["beta"]), np.array(rt["beta_dot"])
                ME = np.array([nc.nk.measures_numpy(nt.box, np.concatenate(
                    [b, nm_potential(nt, b, bd)]))
                    for b, bd in zip(BE, BD, strict=True)])  # fmt: skip
                trs.append({"TL": np.array(rt["wall_loads"]), "BE": BE, "BD": BD,
                            "QT": np.array(rt["q"]), "ME": ME})  # fmt: skip
            bad = st[3]
        if bad:
            stopped = (tanks[0].name, _non_finite_stop(bad, dt, every, i, vr, trs, emit))
            break
        emit(i, i1, vr, trs)
        i = i1
        if progress is not None:
            progress(min(1.0, m1 / max(n_steps, 1)))
    t_march = time.perf_counter() - t_march
    if compiled and linear is not None:
        linear.unpack(lpack)
    if dst is not None:
        dpd["ctl"].take_compiled(dst)
    out_d = nonlinear_result(tanks, meas_all, collected if sink is None else None, stopped,
                             setup)  # fmt: skip
    if keep_states:
        out_d["nonlinear_states"] = {
            name: {"beta": np.concatenate([b for b, _ in kn]),
                   "beta_dot": np.concatenate([bd for _, bd in kn])}
            for name, kn in kept_nl.items()
        }  # fmt: skip
        out_d["tank_states"] = [
            [{k: np.concatenate([blk[ci][k] for blk in kr]) for k in ("eta", "v")}
             for ci in range(len(kr[0]))]
            for kr in kept_lin
        ]  # fmt: skip
    tot = int(stats[0])
    out_d["attrs"] = {
        "coupled": True,
        "integrator": setup.method,
        "tank_model": "nonlinear (kernels/nonlinear_coupled.py: Newmark on the modal amplitudes, "
        "the instantaneous inertia in the ship's 6 x 6 closure each step)",
        "kernel_loop": "compiled" if compiled else "numpy",
        "wave_loads": "follow the LF heading and position" if table is not None
        else "at the initial heading and the origin",
        "lf_wf_split": "WF = linear model driven by first-order wave loads; LF = total - WF",
        "omega_c": p.omega_c if p.omega_c is not None else float("nan"),
        "b44_viscous": float(p.B_v[3, 3]),
        "rtol": sim.rtol,
        "iterations_total": tot, "iterations_max": int(stats[1]),
        "iterations_mean": tot / max(n_steps, 1), "unconverged_steps": int(stats[2]),
        "start_ramp_s": L["ramp_time"],
        "radiation": case.vessel.radiation if case.vessel.type == "database" else "lumped",
        **{f"mass_{k}" if not k.startswith("mass") else k: v for k, v in setup.bookkeeping.items()},
        **{f"setup_{k}": v for k, v in setup.timings.items()},
        "setup_kernel_s": t_set,
        "march_s": t_march,
    }  # fmt: skip
    if dpd is not None:  # streamed: the sink had the histories block by block
        _dp_outputs(out_d, dpd["ctl"], dps, histories=sink is None and dp_histories)
    out_d["ship"] = ship_attrs(setup.p_loaded)
    return out_d


def _linear_rows(linear, runs, i0, i1, dt_row, tank_rows, tank_fields, kept=None) -> None:
    """The rows the linear tanks of a mix recorded (:meth:`~slosh_cli.kernels.tank_set.TankSet.
    take`) as output rows i0 … i1 − 1 (``dt_row`` [s] apart) into ``tank_rows`` and
    ``tank_fields`` by tank name; rows beyond i1 (a run stopped within the block) dropped;
    ``kept``: per run, the list the modal states are appended to."""
    n = i1 - i0
    for j, (r, tk) in enumerate(zip(runs, linear.take(), strict=True)):
        tank_rows[r.model.name] = {k: v[:n] for k, v in tk["rows"].items()}
        sel = tk["field_rows"] < i1
        tank_fields[r.model.name] = (tk["field_rows"][sel] * dt_row,
                                     {k: v[sel] for k, v in tk["field"].items()})  # fmt: skip
        if kept is not None:
            kept[j].append([{k: v[:n] for k, v in c.items()} for c in tk["states"]])


def nm_potential(nt, beta, beta_dot):
    """R of a nonlinear tank's state rows (:func:`slosh_cli.models.nonlinear.states_of`)."""
    return nl.states_of(nt, beta, beta_dot)[0, nt.box.n_modes :]
