"""Time-domain sloshing of tanks under a prescribed support motion (tank-only runs).

Per block of steps: motion (body axes) → q (tank axes, with the gravity term) → per component
either the exact modal stepper (:mod:`slosh_cli.coupling.kernels.modal_newmark`, default for
incompressible
liquids with a free surface: vectorised over all free-surface modes, outputs as BLAS-3 products
of the amplitude histories) or the direct sparse Newmark
(:mod:`slosh_cli.coupling.kernels.direct_newmark`:
F = B S q, one substitution per step; compressible liquids, full tanks, or ``solver: direct``)
→ the derived quantities of :mod:`slosh_cli.tank.response`. The two solvers give the same
discrete answer to round-off (docs/tank_response.md §3). Outputs leave in blocks of ``chunk``
output rows through ``sink(t, rows)``, so a long run never holds the whole history.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from slosh_cli.coupling.kernels.direct_newmark import Newmark, State
from slosh_cli.coupling.kernels.modal_newmark import History, ModalNewmark
from slosh_cli.errors import SloshInputError
from slosh_cli.tank import modal as tank_modal
from slosh_cli.tank import response as rsp
from slosh_cli.tank.cache import build_modal_cached
from slosh_cli.tank.motion import Kinematics, PrescribedMotion
from slosh_cli.tank.tank_model import TankModel

#: Names, units and long names of the per-tank histories (docs/design.md §8).
HISTORIES = {
    "free_surface_elevation": ("m", "free-surface elevation above the still level, tank axes"),
    "probe_elevation": ("m", "free-surface elevation at the probes, tank axes"),
    "wall_pressure": (
        "Pa",
        "dynamic wall pressure at wall_xyz (total = + wall_pressure_hydrostatic)",
    ),
    "base_shear": ("N", "base shear (Q_x, Q_y), tank axes (paper eq. 11)"),
    "overturning_moment": (
        "N m",
        "overturning moment (M_x, M_y) about the tank-base centre, tank axes",
    ),
    "wall_probe_pressure": ("Pa", "dynamic pressure at the wall probes wall_probe_xyz"),
    "wall_probe_pressure_total": (
        "Pa",
        "total pressure at the wall probes: dynamic + rho g (h - z)",
    ),
    "wall_loads": ("N, N m", "dynamic wall loads [F, M] about the tank-base centre, tank axes"),
    "load_on_vessel": (
        "N, N m",
        "load of the liquid on its support [F, M], body axes about load_point_m (default CO), "
        "weight included",
    ),
    "motion": ("m, rad", "prescribed support displacement [surge..yaw], body axes"),
    "probe_particle_velocity": (
        "m/s",
        "fluid particle velocity at the probes relative to the tank, tank axes (paper 2.6)",
    ),
    "probe_particle_displacement": (
        "m",
        "fluid particle displacement at the probes relative to the tank, tank axes (paper 2.6)",
    ),
}


@dataclass
class TankRun:
    """Run-time state of one tank."""

    model: TankModel
    motion: PrescribedMotion
    comps: list
    post: rsp.Post
    steppers: list
    states: list
    rows: dict = field(default_factory=dict)
    #: free-surface particle kinematics at the probes (3D tanks): ops, acc, vel, disp (n × 3)
    particles: dict | None = None
    #: "modal" or "direct" (:func:`choose_solver`)
    solver: str = "direct"
    #: modal solver: per component, the projected output operators by name
    #: ("fs", "probe", "wall", "load"; 3D with probes also "gx", "gy", "pp")
    projections: list | None = None
    #: set-up times [s] of the modal models (condensation, eigen, projection)
    timings: dict = field(default_factory=dict)
    #: reference point of ``load_on_vessel`` [m, body axes] (CO by default)
    load_point: tuple = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Still(PrescribedMotion):
    """No support motion (free-decay runs from an initial free surface)."""

    def sample(self, t: np.ndarray) -> Kinematics:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        z = np.zeros((len(t), 6))
        return Kinematics(t, z, z.copy(), z.copy())


SOLVERS = ("auto", "modal", "direct")


def choose_solver(model: TankModel, solver: str = "auto") -> str:
    """ "modal" or "direct" for ``model``: "auto" is modal when the liquid is incompressible
    (c = ∞) and there is a free surface; "modal" on any other tank is an input error."""
    if solver not in SOLVERS:
        raise ValueError(f"solver must be one of {SOLVERS}, not {solver!r}")
    ok = all(tank_modal.applicable(fe) for fe in model.fe.values())
    if solver == "auto":
        return "modal" if ok else "direct"
    if solver == "modal" and not ok:
        why = (
            f"its liquid is compressible (sound_speed {model.sound_speed:g} m/s)"
            if np.isfinite(model.sound_speed)
            else "it has no free surface (fill = 1)"
        )
        raise SloshInputError(
            f"tank {model.name!r}: solver 'modal' needs an incompressible liquid with a free "
            f"surface, but {why}; use solver: direct (or auto)"
        )
    return solver


def prepare(
    model: TankModel,
    motion: PrescribedMotion,
    dt: float,
    probes=(),
    initial_elevation: Callable | dict | None = None,
    solver: str = "auto",
    wall_probes=(),
    load_point=(0.0, 0.0, 0.0),
    damping: float = 0.0,
    modes=None,
) -> TankRun:
    """Set up and start one tank: at rest in the tank frame at t = 0 (flat surface, unless
    ``initial_elevation`` gives ζ₀ [m]: a function ``(x, y)`` of the tank-axes free surface, or
    a mapping {component key: ζ₀ at ``comp.fe.fs``} (:func:`mode_elevation`)). For a tank of
    revolution a function is split into its m = 0 and m = 1 (cos, sin) Fourier parts round
    each free-surface radius; higher harmonics are not simulated and are dropped. ``solver``:
    "auto", "modal" or "direct" (:func:`choose_solver`); ``wall_probes`` [[x, y, z], ...] m,
    tank axes; ``load_point`` [m, body axes] the reference point of ``load_on_vessel``;
    ``damping`` ζ: fraction of critical of every sloshing mode (modal solver); ``modes``: the
    reduced modal model — a number of sloshing modes, an object with ``omega_max`` [rad/s], or
    None (every mode; :func:`slosh_cli.tank.modal.truncate`)."""
    kind = choose_solver(model, solver)
    comps = rsp.components(model)
    post = rsp.postprocessor(model, probes, wall_probes=wall_probes)
    kin = motion.sample(np.array([0.0]))
    q0 = rsp.rigid_to_q(kin.disp, kin.acc, model.position, comps[0].fe.g)[0]
    p_fs0s = [None] * len(comps)
    if isinstance(initial_elevation, dict):
        for i, c in enumerate(comps):
            z0 = initial_elevation.get(c.key)
            if z0 is not None:
                p_fs0s[i] = c.fe.rho * c.fe.g * np.asarray(z0, dtype=float)
    elif initial_elevation is not None:
        for i, c in enumerate(comps):
            xy = c.fe.fs_xy
            if not model.is_revolution:
                z0 = initial_elevation(xy[:, 0], xy[:, 1])
            else:
                th = np.linspace(0.0, 2 * np.pi, 4 * rsp.N_THETA, endpoint=False)
                r = xy[:, 0][:, None]
                z = np.asarray(initial_elevation(r * np.cos(th), r * np.sin(th)), dtype=float)
                w = {None: np.ones_like(th), "cos": 2 * np.cos(th), "sin": 2 * np.sin(th)}
                z0 = (z * w[c.angle]).mean(axis=1)
            p_fs0s[i] = c.fe.rho * c.fe.g * np.asarray(z0, dtype=float)
    fe = comps[0].fe
    pops = None
    if not model.is_revolution and len(post.probe_xy) and len(fe.fs):
        pops = rsp.particle_operators(fe, post.probe_xy, model.properties.depth)
    if kind == "modal":
        run = _prepare_modal(model, motion, dt, comps, post, q0, p_fs0s, pops, damping, modes)
    else:
        steppers, states = [], []
        shared = {}
        for c, p_fs0 in zip(comps, p_fs0s, strict=True):
            grid = model.mesh.grid[c.fe.dofs]
            nm = Newmark(c.fe, dt, grid, factor=shared.get(id(c.fe)))
            shared[id(c.fe)] = nm.factor
            steppers.append(nm)
            states.append(nm.start(rsp.forcing(c, q0), p_fs0))
        run = TankRun(model, motion, comps, post, steppers, states)
    run.load_point = tuple(float(v) for v in load_point)
    if pops is not None:
        disp = np.zeros((len(post.probe_xy), 3))
        if run.solver == "modal":
            s0, P = run.states[0], run.projections[0]
            p_probe, gx, gy = P["pp"].apply(s0.eta), P["gx"].apply(s0.eta), P["gy"].apply(s0.eta)
            acc = _particle_acc(pops, gx[None], gy[None], P["pp"].apply(s0.a)[None], q0[None])[0]
        else:
            s0 = run.states[0]
            p_probe = pops.P @ s0.p
            acc = rsp.probe_particle_acceleration(pops, s0.p, s0.a, q0)
        disp[:, 2] = p_probe / (fe.rho * fe.g)  # ζ(0)
        run.particles = {"ops": pops, "acc": acc, "vel": np.zeros_like(disp), "disp": disp}
    return run


def _prepare_modal(model, motion, dt, comps, post, q0, p_fs0s, pops, damping=0.0, modes=None):
    """Condensed modal models (one per distinct FE model: the cos and sin parts of a tank of
    revolution share theirs) with every output operator projected — reduced to ``modes`` with the
    static residual of the others — and their steppers (:class:`TankRun`)."""
    groups: dict = {}
    for ci, c in enumerate(comps):
        ops = groups.setdefault(id(c.fe), (c.fe, {}))[1]
        ops[("fs", ci)] = post.fs_ops[ci]
        ops[("probe", ci)] = post.probe_ops[ci]
        ops[("wall", ci)] = post.wall_ops[ci]
        ops[("load", ci)] = post.load_ops[ci]
        ops[("wprobe", ci)] = post.wall_probe_ops[ci]
        if ci == 0 and pops is not None:
            ops[("gx", ci)], ops[("gy", ci)], ops[("pp", ci)] = pops.Gx, pops.Gy, pops.P
    models = {}
    timings: dict = {}
    for key, (fe, ops) in groups.items():
        p0s = [p0 for c, p0 in zip(comps, p_fs0s, strict=True) if c.fe is fe]
        # without the modes no rigid motion forces (exact: tank.modal.drop_unforced)
        mm = build_modal_cached(fe, model.mesh.grid[fe.dofs], ops, unforced=(_size(fe), p0s))
        merge_timings(timings, mm.timings)
        if modes is not None:
            count = modes if isinstance(modes, int) else None
            omega_max = getattr(modes, "omega_max", None)
            mm = tank_modal.truncate(mm, tank_modal.select_modes(mm, count, omega_max))
        models[key] = mm
    steppers, states, projections = [], [], []
    for ci, (c, p_fs0) in enumerate(zip(comps, p_fs0s, strict=True)):
        mm = models[id(c.fe)]
        st = ModalNewmark(mm, dt, zeta=damping)
        steppers.append(st)
        states.append(st.start(c.S @ q0, p_fs0))
        projections.append({name: P for (name, cj), P in mm.ops.items() if cj == ci})
    return TankRun(
        model,
        motion,
        comps,
        post,
        steppers,
        states,
        solver="modal",
        projections=projections,
        timings=timings,
    )


def _size(fe) -> float:
    """A length of the tank [m]: the extent of its free surface (the scale of the rotational
    columns of Γ in :func:`slosh_cli.tank.modal.excited_modes`)."""
    xy = np.asarray(fe.fs_xy, dtype=float)
    return float(np.ptp(xy, axis=0).max()) if xy.size else 1.0


def merge_timings(into: dict, more: dict) -> dict:
    """Add the set-up times [s] of ``more`` to ``into``; text entries (the cache: "hit", "miss",
    "off") stay when they agree and become "mixed" when they do not."""
    for k, v in more.items():
        if isinstance(v, str):
            into[k] = v if into.get(k, v) == v else "mixed"
        else:
            into[k] = into.get(k, 0.0) + v
    return into


def _particle_acc(ops, gx, gy, pdd, q) -> np.ndarray:
    """Probe particle accelerations (N × n_probes × 3) from ∂p/∂x, ∂p/∂y and p̈ at the probes
    (N × n_probes each) and q (N × 6): :func:`response.euler_particle_acceleration` for N rows."""
    return rsp.euler_particle_acceleration(ops.xy, ops.depth, ops.rho, ops.g, gx, gy, pdd, q)


def _advance_particles(run: TankRun, q: np.ndarray, dt: float) -> None:
    """Trapezoidal integration of the probe particle acceleration (paper §2.6)."""
    pt = run.particles
    s = run.states[0]
    acc = rsp.probe_particle_acceleration(pt["ops"], s.p, s.a, q)
    vel = rsp.integrate_trapezoid(pt["acc"], acc, pt["vel"], dt)
    pt["disp"] = rsp.integrate_trapezoid(pt["vel"], vel, pt["disp"], dt)
    pt["acc"], pt["vel"] = acc, vel


#: the histories written at the field interval (``outputs.field_interval``), not every row
FIELDS = ("free_surface_elevation", "wall_pressure")


def derived_rows(run: TankRun, loads, probe, wprobe) -> dict[str, np.ndarray]:
    """The per-row tank histories (N rows) from the tank-axes wall loads ``loads`` (N × 6, about
    the bottom centre), the probe elevations ``probe`` (N × probes) [m] and the wall-probe
    pressures ``wprobe`` (N × wall probes) [Pa] — the one place they are made, for every solver
    and every kind of run (tank-only, coupled)."""
    post = run.post
    loads = np.asarray(loads, dtype=float).reshape(-1, 6)
    on_vessel = rsp.load_on_vessel(
        loads.T, run.model.position, post.hydrostatic_load, about=run.load_point
    ).T
    rows = {
        "probe_elevation": np.asarray(probe, dtype=float).reshape(len(loads), -1),
        "base_shear": loads[:, :2],
        "overturning_moment": loads[:, 3:5],
        "wall_loads": loads,
        "load_on_vessel": on_vessel,
    }
    if len(post.wall_probe_xyz):
        wp = np.asarray(wprobe, dtype=float).reshape(len(loads), -1)
        rows["wall_probe_pressure"] = wp
        rows["wall_probe_pressure_total"] = wp + post.wall_probe_hydrostatic
    return rows


def field_rows(run: TankRun, kept: list) -> dict[str, np.ndarray]:
    """The free-surface elevation and the wall-pressure section (N × points) of N kept states
    (per component: a :class:`History` of the modal amplitudes, or the pressures N × n_dofs of the
    direct solver) — BLAS-3 products with the projected (modal) or sparse (direct) operators."""
    out = {}
    for name, key in (("fs", "free_surface_elevation"), ("wall", "wall_pressure")):
        total = None
        for ci, h in enumerate(kept):
            if run.solver == "modal":
                v = run.projections[ci][name].apply(h.eta, h.q)
            else:
                ops = run.post.fs_ops if name == "fs" else run.post.wall_ops
                v = (ops[ci] @ np.asarray(h).T).T
            total = v if total is None else total + v
        out[key] = total
    return out


def outputs(run: TankRun, disp: np.ndarray, fields: bool = True) -> dict[str, np.ndarray]:
    """The derived quantities of the current state (one output row per history; the fields
    too unless ``fields`` is False)."""
    if run.solver == "modal":
        hists = [History(s.eta[None], s.a[None], s.q[None]) for s in run.states]
        rows = _modal_rows(run, hists, np.asarray(disp, dtype=float)[None], fields)
        if run.particles is not None:
            rows["probe_particle_velocity"] = run.particles["vel"][None].copy()
            rows["probe_particle_displacement"] = run.particles["disp"][None].copy()
        return {k: v[0] for k, v in rows.items()}
    ps = [s.p for s in run.states]
    post = run.post
    wp = rsp.apply(post.wall_probe_ops, ps) if len(post.wall_probe_xyz) else None
    rows = derived_rows(run, rsp.wall_loads(post, ps), rsp.apply(post.probe_ops, ps), wp)
    rows = {k: v[0] for k, v in rows.items()}
    if fields:
        rows.update({k: v[0] for k, v in field_rows(run, [p[None] for p in ps]).items()})
    rows["motion"] = np.asarray(disp, dtype=float)
    if run.particles is not None:
        rows["probe_particle_velocity"] = run.particles["vel"].copy()
        rows["probe_particle_displacement"] = run.particles["disp"].copy()
    return rows


def _modal_rows(
    run: TankRun, hists: list[History], disp: np.ndarray, fields: bool = True
) -> dict[str, np.ndarray]:
    """The derived quantities (N rows each) of modal histories over N rows (BLAS-3 products of
    the projected operators with the amplitude histories; particle kinematics excluded; the
    fields unless ``fields`` is False)."""

    def total(name):
        out = None
        for P, h in zip(run.projections, hists, strict=True):
            v = P[name].apply(h.eta, h.q)
            out = v if out is None else out + v
        return out

    wp = total("wprobe") if len(run.post.wall_probe_xyz) else None
    rows = derived_rows(run, total("load"), total("probe"), wp)
    if fields:
        rows.update(field_rows(run, hists))
    rows["motion"] = disp
    return rows


def _cumulative_trapezoid(y0, y, integral0, dt: float) -> np.ndarray:
    """:func:`response.integrate_trapezoid` applied step after step over the rows of ``y``
    (same additions in the same order), starting from ``y0`` and ``integral0``."""
    ys = np.concatenate([y0[None], y])
    inc = 0.5 * dt * (ys[:-1] + ys[1:])
    return np.cumsum(np.concatenate([integral0[None], inc]), axis=0)[1:]


def _advance_modal(run: TankRun, q, disp, dt: float, keep, fkeep=None):
    """Advance a modal run over the steps of ``q`` (N × 6, tank axes); the output rows at the
    steps ``keep`` only (the projections cost what is written), the fields in them too
    (``fkeep`` None) or apart at the steps ``fkeep`` (``rows["_fields"]``)."""
    hists = []
    for i, (st, c) in enumerate(zip(run.steppers, run.comps, strict=True)):
        run.states[i], h = st.advance(run.states[i], q @ c.S.T)
        hists.append(h)
    sub = [History(h.eta[keep], h.a[keep], h.q[keep]) for h in hists]
    rows = _modal_rows(run, sub, disp[keep], fields=fkeep is None)
    if fkeep is not None:
        rows["_fields"] = field_rows(run, [History(h.eta[fkeep], h.a[fkeep], h.q[fkeep])
                                           for h in hists])  # fmt: skip
    pt = run.particles
    if pt is not None:  # integrated over every step, kept at the output steps
        P, h = run.projections[0], hists[0]
        acc = _particle_acc(
            pt["ops"], P["gx"].apply(h.eta), P["gy"].apply(h.eta), P["pp"].apply(h.a), q
        )
        vel = _cumulative_trapezoid(pt["acc"], acc, pt["vel"], dt)
        dsp = _cumulative_trapezoid(pt["vel"], vel, pt["disp"], dt)
        pt["acc"], pt["vel"], pt["disp"] = acc[-1], vel[-1], dsp[-1]
        rows["probe_particle_velocity"] = vel[keep]
        rows["probe_particle_displacement"] = dsp[keep]
    return rows


def _advance_direct(run: TankRun, q, disp, dt: float, keep, fkeep=None):
    """Advance a direct run step by step (one substitution each); rows at ``keep`` (the fields
    in them, or apart at ``fkeep``: ``rows["_fields"]``)."""
    rows, fstates = [], []
    want = np.zeros(len(q), dtype=bool)
    want[keep] = True
    fwant = np.zeros(len(q), dtype=bool)
    if fkeep is not None:
        fwant[fkeep] = True
    for j in range(len(q)):
        run.states = [
            nm.step(st, c.fe.B @ (c.S @ q[j]))
            for nm, st, c in zip(run.steppers, run.states, run.comps, strict=True)
        ]
        if run.particles is not None:
            _advance_particles(run, q[j], dt)
        if want[j]:
            rows.append(outputs(run, disp[j], fields=fkeep is None))
        if fwant[j]:
            fstates.append([s.p for s in run.states])
    if not rows:
        return None
    out = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    if fkeep is not None:
        per_comp = [np.array([f[ci] for f in fstates]).reshape(len(fstates), -1)
                    for ci in range(len(run.states))]  # fmt: skip
        out["_fields"] = field_rows(run, per_comp)
    return out


def simulate(
    runs: list[TankRun],
    dt: float,
    duration: float,
    output_every: int = 1,
    sink: Callable | None = None,
    progress: Callable | None = None,
    chunk: int = 256,
    sample_block: int = 512,
    field_every: int | None = None,
    field_sink: Callable | None = None,
) -> dict | None:
    """Integrate ``runs`` (from :func:`prepare`, same ``dt``) over ``duration`` [s].

    Output rows at steps 0, k, 2k, … (k = ``output_every``). ``sink(t, rows)`` receives blocks of
    ``chunk`` rows (the last one shorter): ``t`` (n,) and ``rows[tank][history]`` (n × …).
    Without a sink the whole history is returned as ``{"time": t, tank: {history: array}}``
    (tests, short runs). ``progress(step, n_steps)`` is called every ``sample_block`` steps and at
    the end (it may raise to abort the run). Only the output rows are projected (modal: one
    matrix product per block over the kept rows).

    ``field_every`` (an int): the fields (:data:`FIELDS`) every ``field_every``-th output row,
    apart from the rows: ``field_sink(t_f, {tank: {field: (n_f × …)}})``, or without a sink in
    the returned ``{tank: {"field_time": t_f, field: …}}``; None: the fields are rows like the
    others."""
    n_steps = int(round(duration / dt))
    if abs(n_steps * dt - duration) > 1e-9 * max(duration, 1.0):
        n_steps = int(math.floor(duration / dt + 1e-9))
    collected: dict = {"time": [], **{r.model.name: {} for r in runs}}
    pending: dict = {"t": [], "rows": {r.model.name: {} for r in runs}, "n": 0}

    def emit(t, block):
        if sink is not None:
            sink(t, block)
        else:
            collected["time"].append(t)
            for name, hist in block.items():
                for k, v in hist.items():
                    collected[name].setdefault(k, []).append(v)

    def push(t: np.ndarray, rows: dict, final: bool = False):
        if len(t):
            pending["t"].append(t)
            for name, hist in rows.items():
                for k, v in hist.items():
                    pending["rows"][name].setdefault(k, []).append(v)
            pending["n"] += len(t)
        if pending["n"] < chunk and not (final and pending["n"]):
            return
        tt = np.concatenate(pending["t"])
        cat = {
            name: {k: np.concatenate(v) for k, v in hist.items()}
            for name, hist in pending["rows"].items()
        }
        n_out = len(tt) if final else (len(tt) // chunk) * chunk
        for i0 in range(0, n_out, chunk):
            i1 = min(i0 + chunk, n_out)
            emit(tt[i0:i1], {nm: {k: v[i0:i1] for k, v in h.items()} for nm, h in cat.items()})
        pending["t"] = [tt[n_out:]] if n_out < len(tt) else []
        pending["rows"] = {
            nm: {k: ([v[n_out:]] if n_out < len(tt) else []) for k, v in h.items()}
            for nm, h in cat.items()
        }
        pending["n"] = len(tt) - n_out

    apart = field_every is not None
    fields_out: dict = {r.model.name: {} for r in runs}

    def emit_fields(t_f, fields):
        if not len(t_f):
            return
        if field_sink is not None:
            field_sink(t_f, fields)
            return
        for name, fl in fields.items():
            dest = fields_out[name]
            dest.setdefault("field_time", []).append(t_f)
            for k, v in fl.items():
                dest.setdefault(k, []).append(v)

    row0, f0 = {}, {}
    for r in runs:
        d0 = r.motion.sample(np.array([0.0])).disp[0]
        o = outputs(r, d0)
        row0[r.model.name] = {k: np.asarray(v)[None] for k, v in o.items()
                              if not (apart and k in FIELDS)}  # fmt: skip
        f0[r.model.name] = {k: np.asarray(o[k])[None] for k in FIELDS}
    push(np.array([0.0]), row0)
    if apart:
        emit_fields(np.array([0.0]), f0)
    field_stride = int(output_every) * int(field_every or 1)
    step = 0
    while step < n_steps:
        k1 = min(step + sample_block, n_steps)
        idx = np.arange(step + 1, k1 + 1)
        keep = np.nonzero(idx % output_every == 0)[0]
        fkeep = np.nonzero(idx % field_stride == 0)[0] if apart else None
        times = idx * dt
        block, fblock = {}, {}
        for r in runs:
            kin = r.motion.sample(times)
            q = rsp.rigid_to_q(kin.disp, kin.acc, r.model.position, r.comps[0].fe.g)
            adv = _advance_modal if r.solver == "modal" else _advance_direct
            rows = adv(r, q, kin.disp, dt, keep, fkeep)
            if rows is not None:
                if apart:
                    fblock[r.model.name] = rows.pop("_fields")
                block[r.model.name] = rows
        if len(keep):
            push(idx[keep] * dt, block)
        if apart and len(fkeep):
            emit_fields(idx[fkeep] * dt, fblock)
        step = k1
        if progress is not None:
            progress(step, n_steps)
    push(np.array([]), {}, final=True)
    if sink is not None:
        return None
    out = {"time": np.concatenate(collected["time"])}
    for r in runs:
        name = r.model.name
        out[name] = {k: np.concatenate(v) for k, v in collected[name].items()}
        out[name].update({k: np.concatenate(v) for k, v in fields_out[name].items()})
    return out


def final_states(run: TankRun) -> list[State]:
    """The component states at the end of a run (free-decay checks)."""
    return list(run.states)


# --------------------------------------------------------------------------- whole case
def mode_elevation(model: TankModel, n: int, amplitude: float, where: str = "initial") -> dict:
    """ζ₀ of the ``n``-th (1-based) natural sloshing mode of a tank (acoustic modes skipped;
    :func:`slosh_cli.tank.modes.tank_modes`) scaled so that its largest |ζ| is ``amplitude`` [m],
    as {component key: ζ₀ at ``comp.fe.fs``} for :func:`prepare`. A harmonic-m mode of a tank of
    revolution starts as its cos mθ component; only m = 0 and 1 are simulated."""
    from slosh_cli.tank.modes import tank_modes

    modes = []
    count = n + 4
    while True:
        all_modes = tank_modes(model, count=count)
        modes = [md for md in all_modes if md.description != "acoustic"]
        if len(modes) >= n or len(all_modes) < count:
            break
        count *= 2
    if len(modes) < n:
        raise SloshInputError(
            f"{where}.mode: the tank has only {len(modes)} sloshing modes at this mesh, not {n}"
        )
    md = modes[n - 1]
    if model.is_revolution and md.harmonic not in (0, 1):
        raise SloshInputError(
            f"{where}.mode: mode {n} ({md.description}) is of harmonic m = {md.harmonic}; "
            "the response of a tank of revolution carries m = 0 and m = 1 only"
        )
    key = {None: "3d", 0: "m0", 1: "m1c"}[md.harmonic]
    return {key: amplitude * np.asarray(md.surface, dtype=float)}


def case_runs(
    case, dt: float | None = None, base_dir=None, *, vessel: bool = False
) -> list[TankRun]:
    """Build, assemble, condense and start the tanks of ``case`` — the one builder of the tanks
    of every run. Tank-only runs (``vessel`` False): the tanks with a ``motion:`` or an
    ``initial:`` section (the latter alone: free decay, no motion). Runs with a vessel: every
    tank, held still in its own frame (the ship moves it), a ``motion:`` refused.

    Each tank gets its solver (``tanks[i].solver``), sloshing damping (``tanks[i].damping``,
    modal solver only) and reduced model (``tanks[i].modes``, modal solver only). Raises
    :class:`SloshInputError` with the case path of what does not apply."""
    from slosh_cli.mesh.estimate import check_case
    from slosh_cli.tank.motion import motion_of
    from slosh_cli.tank.tank_model import build_tank

    if not vessel:
        check_case(case)  # sizes, memory, initial.mode, output size: exit 2 before allocating
    if base_dir is None:
        base_dir = case.base_dir
    dt = case.simulation.dt if dt is None else dt
    runs = []
    for i, tank in enumerate(case.tanks):
        init = tank.initial
        if vessel and tank.motion is not None:
            raise SloshInputError(
                f"tanks[{i}].motion: a tank of a case with a vessel moves with the ship; "
                "'motion:' is for tank-only runs (remove it, or remove the vessel)"
            )
        if not vessel and tank.motion is None and init is None:
            continue
        if tank.motion is None:
            motion = Still()
        else:
            motion = motion_of(tank.motion, base_dir, f"tanks[{i}].motion")
        harmonics = (0, 1) if init is None else tuple(range(max(2, init.mode + 1)))
        model = build_tank(tank, harmonics=harmonics)
        try:
            solver = choose_solver(model, tank.solver)
        except SloshInputError as exc:
            raise SloshInputError(f"tanks[{i}].solver: {exc}") from exc
        for key, value in (("damping", tank.damping > 0), ("modes", tank.modes is not None)):
            if value and solver != "modal":
                what = "sloshing damping" if key == "damping" else "a reduced model"
                raise SloshInputError(
                    f"tanks[{i}].{key}: {what} needs the modal solver, but tank {tank.name!r} "
                    "is solved directly (compressible liquid or a full tank)"
                )
        zeta0 = None
        if init is not None:
            zeta0 = mode_elevation(model, init.mode, init.amplitude, f"tanks[{i}].initial")
        try:
            run = prepare(
                model,
                motion,
                dt,
                probes=case.outputs.probes,
                initial_elevation=zeta0,
                solver=tank.solver,
                wall_probes=case.outputs.wall_probes,
                load_point=tank.load_point,
                damping=tank.damping,
                modes=tank.modes,
            )
        except SloshInputError as exc:
            where = "outputs.wall_probes" if "wall probe" in str(exc) else "outputs.probes"
            raise SloshInputError(f"{where} (tank {tank.name!r}): {exc}") from exc
        if vessel:
            run.particles = None  # particle kinematics: tank-only runs
        runs.append(run)
    if not runs and not vessel:
        raise SloshInputError(
            "no tank of the case has a 'motion:' or an 'initial:' section; `slosh run` of a case "
            "needs prescribed tank motion (tanks[i].motion) or an initial free surface "
            "(tanks[i].initial) — vessel-coupled runs are another command's job"
        )
    return runs


#: default interval [s] of the field rows (free surface, wall section) of a run with a vessel
FIELD_INTERVAL = 0.5


def field_every_rows(case, vessel: bool = False) -> int:
    """Output rows between two rows of the fields: ``outputs.field_interval`` [s] over the output
    interval, at least 1; default every output row in tank-only runs, :data:`FIELD_INTERVAL` in
    runs with a vessel."""
    sim = case.simulation
    interval = case.outputs.field_interval
    if interval is None:
        if not vessel:
            return 1
        interval = FIELD_INTERVAL
    return max(1, int(round(interval / (sim.dt * sim.output_every))))


def write_tank_statics(w, r: TankRun) -> None:
    """Coordinates, hydrostatic fields and attributes of the group ``/tanks/<name>`` of one tank
    (every kind of run)."""
    grp = f"tanks/{r.model.name}"
    post = r.post
    w.add_static(f"{grp}/free_surface_xy", post.fs_xy, "m", "free-surface points (x, y), tank axes")
    w.add_static(f"{grp}/probe_xy", post.probe_xy, "m", "free-surface probes (x, y), tank axes")
    w.add_static(f"{grp}/wall_xyz", post.wall_xyz, "m", "wall-pressure points, tank axes")
    if len(post.wall_probe_xyz):
        w.add_static(
            f"{grp}/wall_probe_xyz", post.wall_probe_xyz, "m", "wall probes (x, y, z), tank axes"
        )
    w.add_static(
        f"{grp}/wall_pressure_hydrostatic",
        post.wall_hydrostatic,
        "Pa",
        "upright hydrostatic pressure rho g (h - z) at wall_xyz",
    )
    g = w.file[grp]
    g.attrs["mass_kg"] = r.model.mass
    g.attrs["depth_m"] = r.model.properties.depth
    g.attrs["position_m"] = np.asarray(r.model.position)
    g.attrs["density_kg_m3"] = r.model.density
    g.attrs["load_point_m"] = np.asarray(r.load_point, dtype=float)
    g.attrs["solver"] = r.solver
    modal = r.solver == "modal"
    g.attrs["modes"] = int(sum(st.model.n_modes for st in r.steppers)) if modal else 0
    g.attrs["modes_unforced"] = int(sum(st.model.unforced for st in r.steppers)) if modal else 0


def run_case(
    case,
    out_path,
    progress: Callable | None = None,
    flush_every: int = 512,
    runs: list[TankRun] | None = None,
):
    """Run a tank-only case and write its HDF5 file at ``out_path`` (atomically; an interrupted
    run leaves ``<case>.incomplete.h5``). ``runs``: already prepared tanks (:func:`case_runs`).
    The fields go on the rows' ``time`` (``outputs.field_interval`` unset) or on their own
    ``tanks/<name>/field_time``. Returns the path."""
    from pathlib import Path

    from slosh_cli.config.checks import check_case
    from slosh_cli.io.hdf5 import ResultWriter

    out_path = Path(out_path)
    sim = case.simulation
    warnings = check_case(case)  # refusals (SloshInputError) before any set-up
    runs = case_runs(case) if runs is None else runs
    fe_rows = field_every_rows(case)
    apart = fe_rows > 1 or case.outputs.field_interval is not None
    with ResultWriter(out_path, case, flush_every=flush_every) as w:
        for msg in warnings:
            w.warn(msg)
        for r in runs:
            write_tank_statics(w, r)
            row = outputs(r, np.zeros(6))
            for k in row:
                if apart and k in FIELDS:
                    continue
                units, long_name = HISTORIES[k]
                w.create(f"tanks/{r.model.name}/{k}", np.shape(row[k]), units, long_name)

        def sink(t, block):
            w.append(
                t,
                {f"tanks/{name}/{k}": v for name, hist in block.items() for k, v in hist.items()},
            )

        def field_sink(t_f, fields):
            for name, fl in fields.items():
                w.extend_field(f"tanks/{name}", t_f, fl)

        simulate(
            runs,
            sim.dt,
            sim.duration,
            output_every=sim.output_every,
            sink=sink,
            progress=progress,
            chunk=min(flush_every, 256),
            field_every=fe_rows if apart else None,
            field_sink=field_sink if apart else None,
        )
    return out_path
