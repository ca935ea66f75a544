"""The tanks of a case, built and started: solver choice, the modal model (reduced, damped),
the initial free surface, the output operators (docs/tank_response.md; docs/design.md §4).

:func:`case_runs` is the one builder of the tanks of every run (tank-only and with a vessel);
:func:`prepare` sets up one tank from its model. The result is a
:class:`~slosh_cli.kernels.tank_run.TankRun` for the kernels.
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import numpy as np
import scipy.sparse as sp

from slosh_cli.errors import SloshInputError
from slosh_cli.fem import linalg
from slosh_cli.fem.eigen import natural_modes
from slosh_cli.kernels import direct_newmark
from slosh_cli.kernels.direct_newmark import Newmark, StaticSolver, volume_weights
from slosh_cli.kernels.modal_newmark import ModalNewmark, ModalState
from slosh_cli.kernels.tank_march import particle_acceleration
from slosh_cli.kernels.tank_run import TankRun
from slosh_cli.mesh.estimate import check_case as check_sizes
from slosh_cli.tank import modal as tank_modal
from slosh_cli.tank import response as rsp
from slosh_cli.tank.cache import arrays_cached, build_modal_cached
from slosh_cli.tank.damping import VISCOSITY, mode_damping
from slosh_cli.tank.modes import nth_sloshing_mode
from slosh_cli.tank.motion import PrescribedMotion, Still, motion_of
from slosh_cli.tank.tank_model import TankModel, build_tank

SOLVERS = ("auto", "modal", "direct")


def liquid_viscosity(liquid) -> float:
    """Kinematic viscosity [m²/s] of a case's ``tanks[i].liquid``: its ``viscosity``, else the
    default of its ``kind`` (:data:`slosh_cli.tank.damping.VISCOSITY`)."""
    return float(liquid.viscosity) if liquid.viscosity is not None else VISCOSITY[liquid.kind]


def choose_solver(model: TankModel, solver: str = "auto") -> str:
    """ "modal" or "direct" for ``model``: "auto" is modal when the liquid is incompressible
    (c = ∞) and there is a free surface, or the tank is closed and full of a compressible
    liquid (its acoustic modes, :func:`_prepare_acoustic`); "modal" on any other tank (a
    compressible liquid with a free surface) is an input error."""
    if solver not in SOLVERS:
        raise ValueError(f"solver must be one of {SOLVERS}, not {solver!r}")
    ok = all(tank_modal.applicable(fe) for fe in model.fe.values()) or acoustic_liquid(model)
    if solver == "auto":
        return "modal" if ok else "direct"
    if solver == "modal" and not ok:
        why = (
            f"its liquid is compressible (sound_speed {model.sound_speed:g} m/s) with a free "
            "surface"
            if np.isfinite(model.sound_speed)
            else "it has no free surface (fill = 1) and an incompressible liquid: no modes"
        )
        raise SloshInputError(
            f"tank {model.name!r}: solver 'modal' needs an incompressible liquid with a free "
            f"surface or a closed full tank of compressible liquid, but {why}; use solver: "
            "direct (or auto)"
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
    damping: float | None = 0.0,
    modes=None,
    viscosity: float | None = None,
) -> TankRun:
    """Set up and start one tank: at rest in the tank frame at t = 0 (flat surface, unless
    ``initial_elevation`` gives ζ₀ [m]: a function ``(x, y)`` of the tank-axes free surface, or
    a mapping {component key: ζ₀ at ``comp.fe.fs``} (:func:`mode_elevation`)). For a tank of
    revolution a function is split into its m = 0 and m = 1 (cos, sin) Fourier parts round
    each free-surface radius; higher harmonics are not simulated and are dropped. ``solver``:
    "auto", "modal" or "direct" (:func:`choose_solver`); ``wall_probes`` [[x, y, z], ...] m,
    tank axes; ``load_point`` [m, body axes] the reference point of ``load_on_vessel``;
    ``damping`` ζ: fraction of critical of every sloshing mode (modal solver), or None: per mode
    the laminar boundary-layer damping of the kinematic viscosity ``viscosity`` [m²/s]
    (:func:`slosh_cli.tank.damping.mode_damping`; default water's); ``modes``: the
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
    if kind == "modal" and acoustic_liquid(model):
        run = _prepare_acoustic(model, motion, dt, comps, post, q0, damping, modes)
    elif kind == "modal":
        if damping is None:
            nu = VISCOSITY["water"] if viscosity is None else float(viscosity)
            damping = functools.partial(mode_damping, model.shape, model.properties, nu=nu,
                                        g=comps[0].fe.g)  # fmt: skip
        run = _prepare_modal(model, motion, dt, comps, post, q0, p_fs0s, pops, damping, modes)
    elif rigid_liquid(model, comps):
        run = _prepare_rigid(model, motion, dt, comps, post, q0)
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
            acc = particle_acceleration(
                pops, gx[None], gy[None], P["pp"].apply(s0.a)[None], q0[None]
            )[0]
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
        zeta = damping(np.sqrt(np.maximum(mm.omega2, 0.0))) if callable(damping) else damping
        st = ModalNewmark(mm, dt, zeta=zeta)
        steppers.append(st)
        states.append(st.start(c.S @ q0, p_fs0))
        # the free-surface field (every field row of the run: the largest product of the
        # outputs) by the mirror symmetry of its points and modes, where they have it
        projections.append({name: P.folded(post.fs_xy) if name == "fs" else P
                            for (name, cj), P in mm.ops.items() if cj == ci})  # fmt: skip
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


def rigid_liquid(model: TankModel, comps) -> bool:
    """A closed tank full of incompressible liquid: no free surface and no compressibility, so
    no dynamics of its own (every component's M is zero)."""
    return not np.isfinite(model.sound_speed) and all(
        len(c.fe.fs) == 0 and not (c.fe.M.nnz and np.any(c.fe.M.data)) for c in comps
    )


def acoustic_liquid(model: TankModel) -> bool:
    """A closed tank full of compressible liquid: no free surface, the compressibility's mass
    1/c² ∫ N_i N_j dV on every DOF (its dynamics are its acoustic modes)."""
    return bool(np.isfinite(model.sound_speed)) and all(len(fe.fs) == 0 for fe in model.fe.values())


#: The acoustic modes a closed compressible tank keeps by default: ω ≤ ACOUSTIC_OMEGA_DT / Δt
#: (resolved by the step), at most ACOUSTIC_MAX_MODES; the others by their static residual
ACOUSTIC_OMEGA_DT = 1.0
ACOUSTIC_MAX_MODES = 60


def _prepare_acoustic(model, motion, dt, comps, post, q0, damping=0.0, modes=None):
    """A closed full tank of compressible liquid as a modal model of its acoustic modes (docs
    /design.md §4, "Acoustic modes"): M p̈ + K p = B q with M = (1/c²)∫N N dV on every DOF;
    the lowest modes K φ = ω² M φ (M-normalised, :func:`slosh_cli.fem.eigen.natural_modes`) —
    ``modes`` (a count, or ``omega_max``), by default those with ω Δt ≤ :data:`ACOUSTIC_OMEGA_DT`
    — and the static residual of the others (the mode-acceleration method):

        p = Φ η + (X − Φ Λ⁻¹ Γ) q,   η̈ + 2ζω η̇ + Λ η = Γ q,   Γ = Φᵀ B,

    X = K⁺ B in the gauge of mass conservation, 1ᵀ M X = 0 (∫ ρ' dV = ∫ p/c² dV = 0 in a closed
    tank). With no mode below the cut (a steel tank of liquid, c ≈ 1 500 m/s, and ship
    frequencies) it is the incompressible tank's constant added inertia (:func:`_prepare_rigid`);
    every output operator C becomes the Projection (C Φ, C (X − Φ Λ⁻¹ Γ)). ``damping`` ζ of
    every acoustic mode (None: undamped — the sloshing modes' boundary layer does not apply).
    Starts in static equilibrium under ``q0`` (η = Λ⁻¹ Γ q₀)."""
    zeta = 0.0 if damping is None or callable(damping) else float(damping)
    count = modes if isinstance(modes, int) else None
    omega_max = getattr(modes, "omega_max", None)
    if count is None and omega_max is None:
        omega_max = ACOUSTIC_OMEGA_DT / dt
    steppers, states, projections = [], [], []
    for ci, c in enumerate(comps):
        fe = c.fe
        grid = model.mesh.grid[fe.dofs]
        B = np.asarray(fe.B.toarray() if hasattr(fe.B, "toarray") else fe.B, dtype=float)
        X = StaticSolver(fe.K, volume_weights(fe), grid).solve(B)
        M = sp.csr_matrix(fe.M)
        if volume_weights(fe) is not None:  # the constant mode: fix it by mass conservation
            m1 = np.asarray(M @ np.ones(fe.n))
            X = X - np.outer(np.ones(fe.n), m1 @ X / m1.sum())
        want = count if count is not None else 10
        while True:
            omega, phi = natural_modes(fe.K, M, want, grid=grid)
            enough = count is not None or len(omega) < want or omega[-1] > omega_max
            if enough or want >= ACOUSTIC_MAX_MODES:
                break
            want = min(2 * want, ACOUSTIC_MAX_MODES)
        keep = np.arange(len(omega)) if omega_max is None else np.flatnonzero(omega <= omega_max)
        keep = keep[:ACOUSTIC_MAX_MODES] if count is None else keep[:count]
        phi, lam = phi[:, keep], omega[keep] ** 2
        gamma = phi.T @ B
        Xr = X - phi @ (gamma / lam[:, None])
        ops = {"fs": post.fs_ops[ci], "probe": post.probe_ops[ci], "wall": post.wall_ops[ci],
               "load": post.load_ops[ci], "wprobe": post.wall_probe_ops[ci]}  # fmt: skip
        proj = {name: tank_modal.Projection(np.asarray(op @ phi), np.asarray(op @ Xr))
                for name, op in ops.items()}  # fmt: skip
        mm = tank_modal.ModalModel(
            n=fe.n, fs=np.arange(fe.n), omega2=lam, phi=phi, gamma=gamma, m_ss=M,
            zero=np.zeros(len(lam), bool), rho=fe.rho, g=fe.g, harmonic=fe.harmonic,
            ops={(name, ci): P for name, P in proj.items()},
        )  # fmt: skip
        st = ModalNewmark(mm, dt, zeta=zeta)
        q = np.asarray(c.S @ q0, dtype=float)
        steppers.append(st)
        states.append(ModalState(0.0, mm.static_amplitudes(q), np.zeros(len(lam)),
                                 np.zeros(len(lam)), q))  # fmt: skip
        projections.append(proj)
    return TankRun(model, motion, comps, post, steppers, states, solver="modal",
                   projections=projections)  # fmt: skip


def _prepare_rigid(model, motion, dt, comps, post, q0):
    """A closed full tank of incompressible liquid as a modal model WITHOUT modes (a
    :class:`TankRun` of the modal solver): its pressure is the static solution of K p = B q_c at
    every instant (docs/design.md §4), p = X q_c with X = K⁺ B (n × 6, one factorization, six
    solves, here once), so every output operator C becomes the constant Projection C X on q_c —
    the wall loads the constant added inertia C_load X of the enclosed liquid (the potential-flow
    inertia verified against Zhukovsky's in tests/tank), no state and no per-step solve."""
    steppers, states, projections = [], [], []
    for ci, c in enumerate(comps):
        fe = c.fe
        B = np.asarray(fe.B.toarray() if hasattr(fe.B, "toarray") else fe.B, dtype=float)
        X = _static_solution(fe, model.mesh.grid[fe.dofs], B)
        ops = {"fs": post.fs_ops[ci], "probe": post.probe_ops[ci], "wall": post.wall_ops[ci],
               "load": post.load_ops[ci], "wprobe": post.wall_probe_ops[ci]}  # fmt: skip
        proj = {name: tank_modal.Projection(np.zeros((op.shape[0], 0)), np.asarray(op @ X))
                for name, op in ops.items()}  # fmt: skip
        mm = tank_modal.ModalModel(
            n=fe.n, fs=np.zeros(0, np.int64), omega2=np.zeros(0), phi=np.zeros((0, 0)),
            gamma=np.zeros((0, 6)), m_ss=sp.csr_matrix((0, 0)),
            zero=np.zeros(0, bool), rho=fe.rho, g=fe.g, harmonic=fe.harmonic,
            ops={(name, ci): P for name, P in proj.items()},
        )  # fmt: skip
        st = ModalNewmark(mm, dt)
        steppers.append(st)
        states.append(st.start(c.S @ q0))
        projections.append(proj)
    return TankRun(model, motion, comps, post, steppers, states, solver="modal",
                   projections=projections)  # fmt: skip


def _static_solution(fe, grid, B: np.ndarray) -> np.ndarray:
    """X = K⁺ B (n × 6) of :func:`_prepare_rigid`, through the set-up cache (keyed by K, the
    constraint's weights, the ordering and B; :func:`slosh_cli.tank.cache.arrays_cached`): the
    factorization took 1.3 s of every run with the 5 × 10 × 6 m tank of the kinds bench."""
    w = volume_weights(fe)
    got = arrays_cached("static-solution", lambda: {"X": StaticSolver(fe.K, w, grid).solve(B)},
                        fe.K, w, grid, B, sources=(direct_newmark, linalg))  # fmt: skip
    return np.asarray(got["X"], float)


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


# --------------------------------------------------------------------------- whole case
def mode_elevation(model: TankModel, n: int, amplitude: float, where: str = "initial") -> dict:
    """ζ₀ of the ``n``-th (1-based) natural sloshing mode of a tank (acoustic modes skipped;
    :func:`slosh_cli.tank.modes.tank_modes`) scaled so that its largest |ζ| is ``amplitude`` [m],
    as {component key: ζ₀ at ``comp.fe.fs``} for :func:`prepare`. A harmonic-m mode of a tank of
    revolution starts as its cos mθ component; only m = 0 and 1 are simulated."""
    md = nth_sloshing_mode(model, n, where)
    key = {None: "3d", 0: "m0", 1: "m1c"}[md.harmonic]
    return {key: amplitude * np.asarray(md.surface, dtype=float)}


def case_runs(
    case, dt: float | None = None, base_dir=None, *, vessel: bool = False, only=None
) -> list[TankRun]:
    """Build, assemble, condense and start the tanks of ``case`` — the one builder of the tanks
    of every run. Tank-only runs (``vessel`` False): the tanks with a ``motion:`` or an
    ``initial:`` section (the latter alone: free decay, no motion). Runs with a vessel: every
    tank, held still in its own frame (the ship moves it), a ``motion:`` refused.

    Each tank gets its solver (``tanks[i].solver``), sloshing damping (``tanks[i].damping``,
    modal solver only) and reduced model (``tanks[i].modes``, modal solver only). ``only``: the
    indices of the tanks to build (None: all; the linear tanks of a case that mixes them with
    nonlinear ones, :func:`slosh_cli.models.nonlinear.build_coupled_nonlinear`). Raises
    :class:`SloshInputError` with the case path of what does not apply."""
    if not vessel:
        check_sizes(case)  # sizes, memory, initial.mode, output size: exit 2 before allocating
    if base_dir is None:
        base_dir = case.base_dir
    dt = case.simulation.dt if dt is None else dt
    runs = []
    for i, tank in enumerate(case.tanks):
        if only is not None and i not in only:
            continue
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
        for key, value in (("damping", (tank.damping or 0.0) > 0),
                           ("liquid.viscosity", tank.liquid.viscosity is not None
                            and bool(np.isfinite(tank.liquid.sound_speed))),
                           ("modes", tank.modes is not None)):  # fmt: skip
            if value and solver != "modal":
                what = {"damping": "sloshing damping", "modes": "a reduced model",
                        "liquid.viscosity": "the viscous sloshing damping"}[key]  # fmt: skip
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
                probes=tank.probes,
                initial_elevation=zeta0,
                solver=tank.solver,
                wall_probes=tank.wall_probes,
                load_point=tank.load_point,
                damping=tank.damping,
                modes=tank.modes,
                viscosity=liquid_viscosity(tank.liquid),
            )
        except SloshInputError as exc:
            key = "wall_probes" if "wall probe" in str(exc) else "probes"
            raise SloshInputError(f"tanks[{i}].{key} (tank {tank.name!r}): {exc}") from exc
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
