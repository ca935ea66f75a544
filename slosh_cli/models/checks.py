"""Checks of a validated case before it runs: refusals (bad input, exit 2) and warnings.

:func:`check_case` is called by the runners (tank-only, ship-only, DP) before any heavy work and
by ``slosh check``; the warnings it returns are printed and stored in the result file
(:meth:`slosh_cli.io.hdf5.ResultWriter.warn`). What the schema cannot see because it needs
several sections, a database or a little physics:

* **time step against the periods that matter.** The forcing periods (harmonic tank motion,
  regular-wave period, spectral peak period) and the natural periods (first sloshing mode of each
  tank, estimated below; heave, roll and pitch of the vessel). ``dt`` above half a *forcing*
  period cannot represent the forcing at all (fewer than two samples per period, the Nyquist
  limit): refused. Fewer than :data:`STEPS_PER_PERIOD` steps per period (any of them): a warning.
  Why 20: the average-acceleration Newmark rule advances a free oscillation of ω by the phase
  2 arctan(ωΔt/2) per step instead of ωΔt (its amplification matrix has eigenvalues
  (1 − Ω²/4 ± iΩ)/(1 + Ω²/4), Ω = ωΔt), so the period is lengthened by
  Ω / (2 arctan(Ω/2)) − 1 ≈ Ω²/12: 0.8 % at 20 steps per period, 3.3 % at 10.
* **the sea against the vessel database.** The share of the realised wave energy
  (Σ a_j²) above the database's highest frequency — the excitation and drift there are zero
  (:func:`slosh_cli.vessel.dynamics.excitation_transfer`) — and below its lowest (held at the value
  at ω_min). A warning above 5 %; "zero wave loads" when all of it is outside.
* **water depth against the draught** (waves in water shallower than the ship's draught:
  refused) and against the database's own water depth (a warning).
* **wave steepness**: a regular wave steeper than H/λ = 1/7 (the limiting steepness of a
  progressive wave, Michell 1893) or a sea whose significant steepness 2π Hs/(g Tp²) exceeds
  1/10 (severe seas are 1/16–1/20, API RP 2MET 2014) is beyond linear wave theory: a warning.
* **snapshot times** outside [0, duration]: refused (they used to be clamped silently).
* **the outputs against the tanks' exact shapes** (:mod:`slosh_cli.geometry.points`, before any
  meshing): a free-surface probe outside the free surface at rest of a tank that runs, a wall
  probe farther than 1 % of the tank section's smallest size from its wetted walls and bottom (in
  the liquid, in the ullage): refused, every bad probe named.
* **the tank solver** (``tanks[i].solver``, ``damping``, ``modes``) against the liquid and the
  filling: the modal solver needs an incompressible liquid with a free surface; damping and a
  reduced model need the modal solver. A motion table that cannot be read. The initial mode
  of a tank of revolution (``tanks[i].initial.mode``): which harmonic the n-th mode is of
  depends on the shape, so its modes are computed as the run would (mesh, assembly — kept in the
  set-up cache — and the eigen-solve of harmonics 0 … n; seconds on a large mesh), and a mode of
  harmonic m >= 2 is refused (a run carries m = 0 and 1).
* **the liquids against the ship** (database vessels): their exact mass against the
  displacement and, with ``vessel.mass_includes_liquids``, against the loaded ship; the dry
  ship's inertia M_RB − Σ M_l (each liquid frozen: its exact mass, centre of gravity and second
  moments of volume, Fossen 2011 eq. 3.44) positive definite — a tank far above the waterline
  makes its roll inertia exceed the loaded ship's. Refused.
* **the tanks in the hull** (:func:`check_tanks_in_ship`): apart, inside the plan, above the
  keel, and inside the hull's sections where the database's hull is a parametric one (``slosh
  hydro``: the ship's super-elliptic sections, the box barge, the hemisphere): below the
  waterline refused, above it (where the hull's flare is not modelled) a warning; a database
  without a hull form: a warning that only the plan and the keel were checked.
* **the ship's own stability**: its roll and pitch restoring with the mass overrides
  (``vessel.mass``, ``centre_of_gravity``) positive — the roll damping is a fraction of the
  critical damping and needs it. Refused.
* **degrees that look like radians**: a direction (``*.direction_deg``) that is not a whole
  number and lies within 1 % of a multiple of π/12 up to 2π (1.5708, 3.14): a warning.

The first sloshing period of a tank is estimated without meshing from the equivalent
rectangular (prismatic tanks: k = π/ℓ, ℓ the longest horizontal extent of the free surface) or
upright-cylinder (tanks of revolution: k = ξ₁₁/a, ξ₁₁ = 1.8412, a the free-surface radius)
tank, ω² = g k tanh(k h) (the references of docs/validation.md; Ibrahim 2005 eq. 2.58 for the
cylinder). It is exact for rectangular and upright cylindrical tanks and, for the example tanks
of ``cases/``, at most 11 % shorter than the FE period (horizontal cylinder −10.7 %, hemisphere
−7.3 %, chamfered section −3.5 %): on the safe side for a step-size warning.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import yaml

from slosh_cli.config import validate
from slosh_cli.constants import G
from slosh_cli.environment.waves import wave_number, waves_from_config
from slosh_cli.errors import SloshInputError
from slosh_cli.geometry import shape_of
from slosh_cli.geometry.points import (
    probes_outside,
    second_moments,
    wall_distance,
    wall_probe_tolerance,
)
from slosh_cli.mesh.estimate import check_case as check_sizes
from slosh_cli.models.loading import floated_case, loading_condition, vessel_database
from slosh_cli.tank.interface import R_BODY_TANK
from slosh_cli.tank.modes import nth_sloshing_mode
from slosh_cli.tank.motion import motion_of
from slosh_cli.tank.nonlinear.basis import box_modes, mode_set
from slosh_cli.tank.tank_model import build_tank
from slosh_cli.vessel.dynamics import natural_frequency, restoring_of, rigid_body_mass_of
from slosh_cli.vessel.hydro.hull import ship_shape
from slosh_cli.vessel.hydro.schema import Hull
from slosh_cli.vessel.kinematics import rigid_body_mass_matrix

#: Steps per period below which a warning is given (module docstring).
STEPS_PER_PERIOD = 20
#: Share of the wave energy outside the database range above which a warning is given.
ENERGY_SHARE = 0.05
#: Limiting steepness H/λ of a regular progressive wave (Michell 1893).
REGULAR_STEEPNESS = 1.0 / 7.0
#: Significant steepness 2π Hs/(g Tp²) beyond which a sea is not a physical sea state.
SEA_STEEPNESS = 0.1
#: A tank may reach this fraction of the beam outside the hull's sections below the waterline
#: (a warning): a box tank across the full beam of a ship with rounded bilges does (the paper's
#: Kim et al. ship, 0.06 m of 13.7 m); farther it is refused.
HULL_SLACK = 0.1
#: First root of J1' (upright-cylinder sloshing; Abramowitz & Stegun Table 9.5, docs/validation.md).
XI_11 = 1.8412


def first_sloshing_period(tank, g: float = G) -> float | None:
    """Estimated first natural sloshing period [s] of a case-file tank (module docstring);
    None for a full tank (no free surface)."""

    if tank.fill >= 1.0:
        return None
    shape = shape_of(tank.geometry)
    props = shape.properties(tank.fill)
    h = props.depth
    if shape.kind == "prismatic":
        breadth = props.fs_area / shape.length
        k = math.pi / max(shape.length, breadth)
    else:
        a = math.sqrt(props.fs_area / math.pi)
        k = XI_11 / a
    omega = math.sqrt(g * k * math.tanh(k * h))
    return 2.0 * math.pi / omega


def vessel_natural_periods(case) -> dict[str, float]:
    """Undamped heave, roll and pitch periods [s] of the case's vessel (those that are free):
    ω_n² = C_ii / (M_ii + A_ii(ω_n)) from the database (its stored mass properties;
    :func:`slosh_cli.vessel.dynamics.natural_frequency`), or the shortest period of the positive
    eigenvalues of M⁻¹ K of a lumped vessel (its mass and stiffness matrices, free DOFs only)."""
    v = case.vessel
    names = ("heave", "roll", "pitch")
    out: dict[str, float] = {}
    if v.type == "lumped":
        if v.stiffness is None:
            return out
        free = np.array(v.free_mask)
        M = np.asarray(v.mass, dtype=float)[np.ix_(free, free)]
        K = np.asarray(v.stiffness, dtype=float)[np.ix_(free, free)]
        try:
            lam = np.linalg.eigvals(np.linalg.solve(M, K))
        except np.linalg.LinAlgError:
            return out
        lam = np.real(lam[np.abs(np.imag(lam)) <= 1e-9 * np.abs(lam) + 1e-300])
        lam = lam[lam > 0]
        if lam.size:
            out["highest natural mode"] = float(2 * math.pi / math.sqrt(lam.max()))
        return out

    db = vessel_database(case)
    for name, i in zip(names, (2, 3, 4), strict=True):
        if name in v.dofs and db.hydrostatic_stiffness[i, i] > 0:
            out[name] = 2 * math.pi / natural_frequency(db, i)
    return out


def _periods(case) -> list[tuple[str, float, bool]]:
    """(what, period [s], is a forcing period) of the case."""
    out: list[tuple[str, float, bool]] = []
    for i, tank in enumerate(case.tanks):
        m = tank.motion
        if m is not None and m.type == "harmonic":
            out.append((f"tanks[{i}].motion.period (forcing)", m.period, True))
        if m is not None or tank.initial is not None or case.vessel is not None:
            T1 = first_sloshing_period(tank)
            if T1 is not None:
                out.append((f"first sloshing mode of tank {tank.name!r} (estimate)", T1, False))
    env = case.environment
    if env is not None and env.waves is not None:
        w = env.waves
        if w.spectrum == "regular":
            out.append(("environment.waves.period (regular wave)", w.period, True))
        elif w.tp is not None:
            out.append(("environment.waves.tp (spectral peak)", w.tp, True))
    if case.vessel is not None:
        for name, T in vessel_natural_periods(case).items():
            out.append((f"vessel {name} natural period", T, False))
    return out


def _step_checks(case, warnings: list[str]) -> None:
    dt = case.simulation.dt
    for what, T, forcing in _periods(case):
        advised = T / STEPS_PER_PERIOD
        if forcing and dt > T / 2:
            raise SloshInputError(
                f"simulation.dt = {dt:g} s is more than half the period {T:g} s of "
                f"{what}: fewer than two steps per period cannot represent the forcing (the "
                f"result would be meaningless); use dt <= {advised:.3g} s "
                f"({STEPS_PER_PERIOD} steps per period)"
            )
        if T / dt < STEPS_PER_PERIOD:
            warnings.append(
                f"simulation.dt = {dt:g} s gives {T / dt:.1f} steps per period of {what} "
                f"({T:.4g} s); at least {STEPS_PER_PERIOD} are advised (dt <= {advised:.3g} s): "
                f"the period of that response is lengthened by about "
                f"{100 * _period_error(2 * math.pi * dt / T):.1f} %"
            )


def _period_error(omega_dt: float) -> float:
    """Relative period lengthening of the average-acceleration rule (module docstring)."""
    return omega_dt / (2.0 * math.atan(omega_dt / 2.0)) - 1.0


def _wave_checks(case, warnings: list[str], base_dir=None) -> None:
    env = case.environment
    if env is None or env.waves is None:
        return
    w = env.waves
    # steepness
    if w.spectrum == "regular":
        k = float(wave_number(2 * math.pi / w.period, w.depth))
        steep = 2 * w.amplitude * k / (2 * math.pi)
        if steep > REGULAR_STEEPNESS:
            warnings.append(
                f"environment.waves: the regular wave (H = {2 * w.amplitude:g} m, T = "
                f"{w.period:g} s) has H/λ = {steep:.3g}, steeper than the limit 1/7 of a "
                "progressive wave: it would break; linear wave theory is out of range"
            )
    elif w.hs is not None and w.tp is not None:
        steep = 2 * math.pi * w.hs / (G * w.tp**2)
        if steep > SEA_STEEPNESS:
            warnings.append(
                f"environment.waves: Hs = {w.hs:g} m with Tp = {w.tp:g} s has the significant "
                f"steepness 2π Hs/(g Tp²) = {steep:.3g}; severe seas are 1/16 to 1/20 — such a "
                "sea would break; linear wave theory is out of range"
            )
    v = case.vessel
    if v is None or v.type != "database":
        return

    db = vessel_database(case, base_dir)
    if w.depth < db.draught:
        raise SloshInputError(
            f"environment.waves.depth = {w.depth:g} m is less than the draught "
            f"{db.draught:g} m of the vessel {db.name!r}: the ship would sit on the sea bed"
        )
    d_db = float(db.water_depth)
    if (math.isinf(d_db) != math.isinf(w.depth)) or (
        math.isfinite(d_db) and abs(d_db - w.depth) > 0.01 * d_db
    ):
        warnings.append(
            f"environment.waves.depth = {w.depth:g} m, but the vessel database {db.name!r} was "
            f"computed for the water depth {d_db:g} m: its added mass, damping and excitation "
            "are those of that depth"
        )

    try:
        field = waves_from_config(w, case.simulation.seed, base_dir=base_dir)
    except SloshInputError:
        raise
    except Exception:  # a bad table is reported by the run itself
        return
    e = np.asarray(field.amplitude, float) ** 2
    total = float(e.sum())
    if total <= 0:
        return
    om = np.asarray(field.omega, float)
    lo, hi = float(db.omega[0]), float(db.omega[-1])
    above = float(e[om > hi * (1 + 1e-12)].sum()) / total
    below = float(e[om < lo].sum()) / total
    rng = f"[{lo:g}, {hi:g}] rad/s"
    if above >= 1.0 - 1e-12:
        warnings.append(
            f"environment.waves: all the wave energy lies above the highest frequency of the "
            f"vessel database {db.name!r} {rng}: the wave loads are exactly zero (the waves "
            "are too short for the database; extend it with `slosh hydro` or check tp/period)"
        )
    elif above > ENERGY_SHARE:
        warnings.append(
            f"environment.waves: {100 * above:.1f} % of the wave energy lies above the highest "
            f"frequency of the vessel database {db.name!r} {rng}: the wave loads of that part "
            "are zero"
        )
    if below > ENERGY_SHARE:
        warnings.append(
            f"environment.waves: {100 * below:.1f} % of the wave energy lies below the lowest "
            f"frequency of the vessel database {db.name!r} {rng}: the loads of that part use "
            "the coefficients at the lowest frequency"
        )


def _snapshot_checks(case) -> None:
    dur = case.simulation.duration
    bad = [t for t in case.outputs.snapshots if t < 0 or t > dur * (1 + 1e-12)]
    if bad:
        listed = ", ".join(f"{t:g} s" for t in bad)
        raise SloshInputError(
            f"outputs.snapshots: {listed} outside the run [0, {dur:g}] s "
            "(simulation.duration); give times within the run"
        )


def check_case(case, base_dir=None) -> list[str]:
    """Check a validated case before a run (module docstring). Returns the warnings (plain
    sentences naming the case keys); raises :class:`SloshInputError` for what cannot give a
    meaningful result. ``base_dir`` resolves relative files of the case (default: its folder)."""
    if base_dir is None:
        base_dir = case.base_dir

    warnings: list[str] = []
    check_loading(case)
    v = case.vessel
    if v is not None and v.lightship is not None:
        warnings += loading_condition(case, base_dir).notes
    elif v is not None and v.type == "database":
        try:
            db = vessel_database(case, base_dir)
        except SloshInputError as exc:
            raise SloshInputError(f"vessel.database: {exc}") from None
        _stability_checks(case, db)
    _snapshot_checks(case)
    check_sizes(case)  # mesh sizes, memory, initial.mode, output size (slosh_cli.mesh.estimate)
    _solver_checks(case, base_dir)
    check_outputs(case)
    warnings += _coupled_checks(case)
    _nonlinear_checks(case, warnings)
    _wave_checks(case, warnings, base_dir)
    _step_checks(case, warnings)
    warnings += _radian_warnings(case)
    warnings += _memory_drift_warnings(case)
    return warnings


def _memory_drift_warnings(case) -> list[str]:
    """``vessel.radiation: memory`` with nothing to damp the ship's drift: the retardation
    function takes no energy at ω → 0 (K(0) = 0, Ogilvie 1964), so surge, sway and yaw without
    a current (the hull's viscous drag acts on the velocity relative to the water only through
    ``environment.current``), a linear damping, a mooring or DP have no damping at zero
    frequency, and a mean drift load (waves, wind) accelerates the ship without bound: a free
    supply80 in the baseline sea without current reached 1.7 m/s in 10 min and its linear
    model capsized after 26 min (docs/performance.md, "The memory storm")."""
    v = case.vessel
    if v is None or v.type != "database" or v.radiation != "memory":
        return []
    env = case.environment
    if env is None or (env.waves is None and env.wind is None):
        return []  # no mean load
    if env.current is not None or v.mooring is not None:
        return []
    th = getattr(case, "thrusters", None)
    if th is not None and th.enabled:
        return []
    undamped = [n for i, n in ((0, "surge"), (1, "sway"), (5, "yaw"))
                if v.free_mask[i] and not v.linear_damping[i] > 0.0]  # fmt: skip
    if not undamped:
        return []
    return [
        f"vessel.radiation: memory without environment.current, mooring, DP or "
        f"vessel.linear_damping in {', '.join(undamped)}: memory radiation has no damping at "
        "zero frequency there, so the mean wave and wind loads make the ship drift ever faster "
        "and the run may diverge; give environment.current (speed 0 keeps the hull's viscous "
        "drag) or vessel.linear_damping"
    ]


def check_loading(case) -> None:
    """Input errors (exit 2) of a loading condition (``vessel.lightship``, ``vessel.hull``,
    ``vessel.databases``; docs/hydrodynamics.md, "Loading conditions"): the ship's mass is
    either the lightship's plus the tanks' liquids or a database's, never both."""
    v = case.vessel
    if v is None:
        return
    given = v.model_fields_set
    if v.lightship is None:
        for key in ("hull", "databases"):
            if getattr(v, key) is not None:
                raise SloshInputError(
                    f"vessel.{key}: floats a loading condition; give vessel.lightship (mass, "
                    "centre_of_gravity, radii_of_gyration) as well, or drop vessel."
                    f"{key} and use vessel.database"
                )
        return
    if v.type == "lumped":
        raise SloshInputError(
            "vessel.lightship: a lumped vessel has its own 6x6 mass; a lightship needs a hull "
            "(type: database with vessel.hull)"
        )
    if v.hull is None:
        raise SloshInputError(
            "vessel.lightship: needs vessel.hull, the `slosh hydro` HULL.yaml whose hydrostatics "
            "float the lightship and the tanks' liquids (draft, heel, trim)"
        )
    if "database" in given:
        raise SloshInputError(
            f"vessel.database: {v.database!r} with vessel.lightship: the database has its own "
            "mass properties and the lightship gives others; the ship's mass comes from one: "
            "drop vessel.database (the database at the loading's draft comes from vessel.hull, "
            "or from vessel.databases at given drafts) or drop vessel.lightship"
        )
    for key in ("mass", "centre_of_gravity", "radii_of_gyration", "mass_includes_liquids"):
        if key in given:
            raise SloshInputError(
                f"vessel.{key} with vessel.lightship: a database mass override and a lightship "
                f"are two masses for one ship; give the dry ship as vessel.lightship only"
            )
    if len(v.databases or []) == 1:
        raise SloshInputError(
            "vessel.databases: one database; interpolation in draft needs two at least "
            "(or leave vessel.databases out: slosh hydro's BEM at the loading's draft)"
        )


# --------------------------------------------------------------------------- nonlinear tanks
#: ω_N Δt of the highest mode of a nonlinear tank beyond which the step is refused, and beyond
#: which a warning is given (docs/nonlinear.md §5: 16 modes at 0.52 diverged at ζ/h = 0.18)
NONLINEAR_OMEGA_DT_STOP = 0.5
NONLINEAR_OMEGA_DT_WARN = 0.3


def box_dimensions(tank) -> tuple[float, float, float] | None:
    """(L, B, H) [m] of a tank that is a rectangular box — ``type: rectangular``, or a prismatic
    tank whose section is an axis-aligned rectangle centred on the tank's y = 0 — else None."""
    g = tank.geometry
    if g.type == "rectangular":
        return float(g.length), float(g.width), float(g.height)
    if g.type != "prismatic" or g.section is None:
        return None
    pts = np.asarray(g.section, dtype=float)
    ys, zs = np.unique(pts[:, 0]), np.unique(pts[:, 1])
    if len(pts) != 4 or len(ys) != 2 or len(zs) != 2:
        return None
    width = float(ys[1] - ys[0])
    if abs(ys[0] + ys[1]) > 1e-9 * width or abs(zs[0]) > 1e-12:
        return None
    return float(g.length), width, float(zs[1])


def nonlinear_modes(spec) -> tuple[int, int, int | None]:
    """(p_max, q_max, total) of ``tanks[i].nonlinear`` (None: the default, 10 transverse;
    docs/nonlinear.md §12: 12 left the numbers at a 2 m crest of the baseline storm)."""
    if spec is None:
        return 0, 10, None
    return spec.longitudinal, spec.transverse, spec.cross_order


def nonlinear_initial_mode(tank, i: int) -> tuple[int, int, float]:
    """(p, q, ω) of ``tanks[i].initial.mode`` of a nonlinear box (the n-th natural mode of the
    box, as ``slosh modes`` lists them: :func:`slosh_cli.tank.nonlinear.basis.box_modes`);
    a :class:`SloshInputError` when the model's modes (``tanks[i].nonlinear``) do not hold it."""
    L, B, H = box_dimensions(tank)
    n = tank.initial.mode
    ranked = box_modes(L, B, tank.fill * H, max(n, 40))
    p, q, w = ranked[n - 1]
    p_max, q_max, total = nonlinear_modes(tank.nonlinear)
    held = mode_set(p_max, q_max, total)
    if (p, q) not in held:
        first = [k + 1 for k, m in enumerate(ranked) if m[:2] in held][:6]
        raise SloshInputError(
            f"tanks[{i}].initial.mode: {n} is the box's mode (p, q) = ({p}, {q}) "
            f"({w:.4g} rad/s; p half-waves along the length, q across), which the nonlinear "
            f"model's modes (tanks[{i}].nonlinear: longitudinal {p_max}, transverse {q_max}"
            + (f", cross_order {total}" if total is not None else "")
            + f") do not hold; allowed: a mode it holds, e.g. {', '.join(map(str, first))}, "
            "or more modes in tanks[i].nonlinear"
        )
    return p, q, w


def _nonlinear_checks(case, warnings: list[str]) -> None:
    """``tanks[i].model: nonlinear``: the shapes and keys it applies to, the time step against
    its highest mode, its depth range. A mix with linear tanks runs with a vessel (both kinds
    in the same step, docs/nonlinear.md "Mixed tanks"); a mix in a tank-only case, DP and
    ``simulation.coupled: false`` with nonlinear tanks are not yet supported."""
    kinds = {t.model for t in case.tanks}
    for i, t in enumerate(case.tanks):
        if t.model == "linear":
            if t.nonlinear is not None:
                raise SloshInputError(
                    f"tanks[{i}].nonlinear: the modes of the nonlinear model apply to "
                    "model: nonlinear, but tank "
                    f"{t.name!r} has model: linear (remove it, or set model: nonlinear)"
                )
            continue
        dims = box_dimensions(t)
        if dims is None:
            what = t.geometry.type + (
                " (a section that is not a rectangle centred on y = 0)"
                if t.geometry.type == "prismatic"
                else ""
            )
            raise SloshInputError(
                f"tanks[{i}].model: 'nonlinear' is for rectangular boxes and prismatic tanks of "
                f"rectangular section, not a {what} tank; allowed: model: linear (any shape)"
            )
        bad = [
            ("fill", t.fill >= 1.0, f"{t.fill:g} (a full tank has no free surface)"),
            ("liquid.sound_speed", math.isfinite(t.liquid.sound_speed),
             f"{t.liquid.sound_speed:g} m/s (the model is incompressible: .inf)"),
            ("modes", t.modes is not None, "given (the FE model's reduction; use "
             "tanks[i].nonlinear)"),
            ("solver", t.solver != "auto", f"{t.solver!r} (the FE model's integrator: auto)"),
        ]  # fmt: skip
        for key, hit, why in bad:
            if hit:
                raise SloshInputError(
                    f"tanks[{i}].{key}: {why} does not apply with model: nonlinear"
                )
        L, B, H = dims
        h = t.fill * H
        p_max, q_max, total = nonlinear_modes(t.nonlinear)
        if t.initial is not None:
            nonlinear_initial_mode(t, i)
        k = math.hypot(p_max * math.pi / L, q_max * math.pi / B)
        if total is not None:
            k = max(math.hypot(p * math.pi / L, (total - p) * math.pi / B)
                    for p in range(max(0, total - q_max), min(total, p_max) + 1))  # fmt: skip
        w_top = math.sqrt(G * k * math.tanh(k * h))
        wdt = w_top * case.simulation.dt
        if wdt > NONLINEAR_OMEGA_DT_STOP:
            raise SloshInputError(
                f"simulation.dt = {case.simulation.dt:g} s with tanks[{i}].nonlinear: the highest "
                f"mode kept ({w_top:.3g} rad/s) gives omega dt = {wdt:.2f} > "
                f"{NONLINEAR_OMEGA_DT_STOP}: the step does not resolve it; use dt <= "
                f"{NONLINEAR_OMEGA_DT_WARN / w_top:.3g} s or fewer modes"
            )
        if wdt > NONLINEAR_OMEGA_DT_WARN:
            warnings.append(
                f"simulation.dt = {case.simulation.dt:g} s: omega dt = {wdt:.2f} of the highest "
                f"nonlinear mode of tanks[{i}] (above {NONLINEAR_OMEGA_DT_WARN}: at large "
                "amplitude the highest modes may not be resolved)"
            )
        for size, name, used in ((L, "length", p_max > 0), (B, "width", q_max > 0)):
            if used and h / size < 0.1:
                warnings.append(
                    f"tanks[{i}]: depth/{name} = {h / size:.3f} below 0.1: shallow liquid, "
                    "the nonlinear modal model is validated from 0.1 up"
                )
    if "nonlinear" in kinds and len(kinds) > 1 and case.vessel is None:
        raise SloshInputError(
            "tanks[*].model: a mix of linear and nonlinear tanks in a tank-only case (no "
            "vessel) is not yet supported; give every tank the same model, or add a vessel "
            "(a coupled case steps both kinds together)"
        )
    if "nonlinear" in kinds and case.vessel is not None:
        if not case.simulation.coupled and len(kinds) > 1:
            raise SloshInputError(
                "simulation.coupled: false with a mix of linear and nonlinear tanks is not yet "
                "supported (one-way runs take nonlinear tanks alone: runs/one_way.py); give "
                "every tank the same model, or simulation.coupled: true"
            )


def _stability_checks(case, db) -> None:
    """The ship's own roll and pitch restoring with the mass overrides positive: its roll
    damping is a fraction of the critical √((I44 + A44) C44) and its natural frequencies
    √(C/(M + A)) (:func:`slosh_cli.vessel.dynamics.params_from_database`) — a ship without
    stability has neither (it capsizes before any sea acts)."""
    v = case.vessel
    G = restoring_of(db, v.mass, v.centre_of_gravity)
    for i, name in ((3, "roll"), (4, "pitch")):
        if not G[i, i] > 0:
            m = db.mass if v.mass is None else float(v.mass)
            zg = (db.centre_of_gravity if v.centre_of_gravity is None else v.centre_of_gravity)[2]
            raise SloshInputError(
                f"vessel: the {name} restoring C{i + 1}{i + 1} = {G[i, i]:.4g} N m/rad of the "
                f"ship of {m:.4g} kg with its centre of gravity at z = {zg:g} m (body axes, z "
                f"down) is not positive: the ship has no {name} stability (the database "
                f"{db.name!r} carries {db.mass:.4g} kg at z = {db.centre_of_gravity[2]:g} m); "
                "check vessel.mass and vessel.centre_of_gravity"
            )


def running_tanks(case) -> list[tuple[int, object]]:
    """(index, tank) of the tanks a run builds: every tank of a case with a vessel; the tanks
    with a ``motion:`` or an ``initial:`` section of a tank-only case
    (:func:`slosh_cli.models.tanks.case_runs`)."""
    if case.vessel is not None:
        return list(enumerate(case.tanks))
    return [(i, t) for i, t in enumerate(case.tanks) if t.motion is not None or t.initial]


def check_outputs(case) -> None:
    """Refuse (module docstring) free-surface probes outside the free surface at rest and wall
    probes off the wetted walls of a tank that runs — from the exact shapes, before meshing
    (:mod:`slosh_cli.geometry.points`). Each tank's probes (``tanks[i].probes``,
    ``tanks[i].wall_probes``) are in its own tank axes. ``outputs.points`` (points of the
    ship) need a vessel."""
    if case.outputs.points and case.vessel is None:
        name = next(iter(case.outputs.points))
        raise SloshInputError(
            f"outputs.points.{name}: points of the ship need a 'vessel:' (a tank-only run has "
            "no ship whose motion they follow); remove outputs.points or add a vessel"
        )
    for i, tank in running_tanks(case):
        probes = np.asarray(tank.probes, dtype=float).reshape(-1, 2)
        walls = np.asarray(tank.wall_probes, dtype=float).reshape(-1, 3)
        shape = shape_of(tank.geometry)
        out, extent = probes_outside(shape, tank.fill, probes)
        if out.any():
            bad = np.nonzero(out)[0]
            j = int(bad[0])
            raise SloshInputError(
                f"tanks[{i}].probes[{j}]: probe ({probes[j, 0]:g}, {probes[j, 1]:g}) m is outside "
                f"the free surface of tank {tank.name!r} at rest: {extent} (tank "
                f"axes, origin at the tank-bottom centre); bad probes: {_listed(bad)}"
            )
        if not len(walls):
            continue
        d = wall_distance(shape, tank.fill, walls)
        tol = wall_probe_tolerance(shape)
        bad = np.nonzero(~(d <= tol))[0]
        if len(bad):
            j = int(bad[0])
            h = tank.fill * shape.height
            why = f"; it is above the liquid at rest (z = {h:g} m)" if walls[j, 2] > h + tol else ""
            raise SloshInputError(
                f"tanks[{i}].wall_probes[{j}]: wall probe "
                f"({', '.join(f'{v:g}' for v in walls[j])}) m is {d[j]:.3g} m from the wetted "
                f"walls and bottom of tank {tank.name!r} (tank axes; at most {tol:.3g} m, 1 % of "
                f"its section's smallest size, is allowed){why}; bad probes: {_listed(bad)}"
            )


def _listed(idx) -> str:
    idx = [int(k) for k in idx]
    return ", ".join(map(str, idx[:10])) + (f" ... ({len(idx)} in all)" if len(idx) > 10 else "")


def modal_applies(tank) -> bool:
    """The modal solver applies to a case-file tank: an incompressible liquid with a free
    surface (:func:`slosh_cli.tank.modal.applicable` of its FE model)."""
    return math.isinf(tank.liquid.sound_speed) and shape_of(tank.geometry).has_free_surface(
        tank.fill
    )


def _solver_checks(case, base_dir) -> None:
    """The solver, damping and reduced model of each running tank against its liquid and
    filling (:func:`slosh_cli.models.tanks.choose_solver`), and its motion table."""
    for i, tank in running_tanks(case):
        ok = modal_applies(tank)
        acoustic = math.isfinite(tank.liquid.sound_speed) and not shape_of(
            tank.geometry).has_free_surface(tank.fill)  # fmt: skip
        if tank.solver == "modal" and not (ok or acoustic):
            why = (
                f"its liquid is compressible (sound_speed {tank.liquid.sound_speed:g} m/s) "
                "with a free surface"
                if math.isfinite(tank.liquid.sound_speed)
                else "it has no free surface (fill = 1) and an incompressible liquid: no modes"
            )
            raise SloshInputError(
                f"tanks[{i}].solver: tank {tank.name!r}: solver 'modal' needs an incompressible "
                "liquid with a free surface or a closed full tank of compressible liquid (its "
                f"acoustic modes), but {why}; use solver: direct (or auto)"
            )
        modal = tank.solver == "modal" or (tank.solver == "auto" and (ok or acoustic))
        for key, value in (("damping", (tank.damping or 0.0) > 0),
                           ("liquid.viscosity", tank.liquid.viscosity is not None
                            and bool(np.isfinite(tank.liquid.sound_speed))),
                           ("modes", tank.modes is not None)):  # fmt: skip
            if value and not modal:
                what = {"damping": "modal damping", "modes": "a reduced model",
                        "liquid.viscosity": "the viscous sloshing damping"}[key]  # fmt: skip
                raise SloshInputError(
                    f"tanks[{i}].{key}: {what} needs the modal solver, but tank {tank.name!r} "
                    "is solved directly or has no modes (a compressible liquid with a free "
                    "surface, solver: direct, or a full tank of incompressible liquid)"
                )
        if tank.motion is not None and case.vessel is None:
            motion_of(tank.motion, base_dir, f"tanks[{i}].motion")
        init = tank.initial
        if init is not None and shape_of(tank.geometry).kind == "revolution":
            # which harmonic the n-th mode is of depends on the shape: computed as the run does
            # (mesh, assembly — kept in the set-up cache for the run — and the eigen-solve)
            model = build_tank(tank, harmonics=tuple(range(max(2, init.mode + 1))))
            nth_sloshing_mode(model, init.mode, f"tanks[{i}].initial")


#: Directions of the case in degrees (:func:`_radian_warnings`).
_DIRECTIONS = ("waves", "wind", "current")


def _radian_warnings(case) -> list[str]:
    """A direction in degrees that looks like radians (module docstring)."""
    env = case.environment
    out = []
    if env is None:
        return out
    for what in _DIRECTIONS:
        sec = getattr(env, what)
        v = None if sec is None else float(sec.direction_deg)
        if v is None or v == round(v) or not 0 < abs(v) <= 2 * math.pi * 1.01:
            continue
        k = round(abs(v) / (math.pi / 12))
        if k >= 1 and abs(abs(v) - k * math.pi / 12) <= 0.01 * k * math.pi / 12:
            out.append(
                f"environment.{what}.direction_deg = {v:g}: directions are in degrees, and "
                f"{v:g} looks like radians ({v:g} rad = {math.degrees(v):.4g}°); give "
                f"{math.degrees(v):.4g} if that is meant"
            )
    return out


def _coupled_checks(case) -> list[str]:
    """A vessel with tanks: no prescribed tank motion, tanks inside the hull and apart
    (:func:`check_tanks_in_ship`), liquids the ship can carry (:func:`check_liquid_masses`).
    Returns the warnings."""
    if case.vessel is None or not case.tanks:
        return []
    for i, t in enumerate(case.tanks):
        if t.motion is not None:
            raise SloshInputError(
                f"tanks[{i}].motion: a tank of a case with a vessel moves with the ship; "
                "'motion:' is for tank-only runs (remove it, or remove the vessel)"
            )

    db = None
    if case.vessel.type == "database":
        db = vessel_database(case)
    check_liquid_masses(case, db)
    return check_tanks_in_ship(floated_case(case), db)


# --------------------------------------------------------------------------- liquid masses
def frozen_liquid_mass(tank) -> np.ndarray:
    """M_l (6 × 6) of a case-file tank's liquid frozen solid, body axes about CO (Fossen 2011
    eq. 3.44), from the exact geometry: mass, centre of gravity and the central second moments of
    volume J, inertia ρ(tr(J) I − J) (:func:`slosh_cli.geometry.points.second_moments`; the FE
    model's :func:`slosh_cli.tank.interface.frozen_mass` takes the mesh's)."""
    shape = shape_of(tank.geometry)
    props = shape.properties(tank.fill)
    rho = tank.liquid.density
    V, cg = props.volume, np.asarray(props.cg, float)
    J = rho * (second_moments(shape, tank.fill) - V * np.outer(cg, cg))
    I_t = np.trace(J) * np.eye(3) - J
    I_b = R_BODY_TANK @ I_t @ R_BODY_TANK
    cg_body = np.asarray(tank.position, float) + R_BODY_TANK @ cg
    return rigid_body_mass_matrix(rho * V, cg_body, I_b)


_DOF = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def check_liquid_masses(case, db=None) -> None:
    """Refuse liquids a database ship cannot carry (module docstring): heavier than the
    displacement ρ∇; with ``vessel.mass_includes_liquids``, heavier than the loaded ship, or a
    dry ship M_RB − Σ M_l that is not positive definite (the liquids' frozen inertia about CO
    exceeds the loaded ship's in some direction). Exact masses and inertias of the geometry
    (:func:`frozen_liquid_mass`), before any meshing. Nothing for a lumped vessel (its matrices
    are the dry ship's) or a case without tanks."""
    v = case.vessel
    if db is None or v is None or v.type != "database" or not case.tanks:
        return
    M_l = [frozen_liquid_mass(t) for t in case.tanks]
    m_l = float(sum(M[0, 0] for M in M_l))
    buoy = float(db.rho * db.displaced_volume)
    if m_l >= buoy:
        raise SloshInputError(
            f"tanks: the liquids weigh {m_l:.4g} kg, more than the displacement "
            f"rho V = {buoy:.4g} kg of the vessel: the ship would sink"
        )
    if not v.mass_includes_liquids:
        return
    M_RB = rigid_body_mass_of(db, v.mass, v.centre_of_gravity, v.radii_of_gyration)
    m_given = float(M_RB[0, 0])
    if m_l >= m_given:
        raise SloshInputError(
            f"vessel.mass_includes_liquids: the liquids ({m_l:.4g} kg) weigh more than the "
            f"loaded ship ({m_given:.4g} kg); give the dry ship's mass and set "
            "mass_includes_liquids: false"
        )
    M_dry = M_RB - sum(M_l)
    ev, vec = np.linalg.eigh(0.5 * (M_dry + M_dry.T))
    if ev[0] <= 1e-9 * abs(ev[-1]):
        dof = _DOF[int(np.argmax(np.abs(vec[:, 0])))]
        worst = int(np.argmax([abs(M[3, 3]) + abs(M[4, 4]) for M in M_l]))
        t = case.tanks[worst]
        raise SloshInputError(
            f"vessel: with the tanks' liquid taken out, the dry ship's inertia is not positive "
            f"(smallest eigenvalue {ev[0]:.3g}, mostly {dof}): the liquids' frozen inertia "
            f"about CO exceeds the loaded ship's — tank {t.name!r} at {list(t.position)} m holds "
            f"{M_l[worst][3, 3]:.3g} kg m² of roll inertia against the ship's {M_RB[3, 3]:.3g}; "
            "check tanks[i].position and vessel.radii_of_gyration, or give the dry ship "
            "(mass_includes_liquids: false)"
        )


# --------------------------------------------------------------------------- geometry checks
def _footprint(tank):
    """(kind, centre (x, y) body, half sizes or radius, z top, z bottom) of a tank in body axes
    (z down): 'box' (hx, hy) for prismatic tanks, 'disc' r for tanks of revolution."""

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


def check_tanks_in_ship(case, db=None) -> list[str]:
    """Input errors (exit 2) for tanks that overlap each other, or, with a hydrodynamic
    database, lie outside the hull's plan (|x| > L/2, |y| > B/2 of the waterplane box), below
    its keel (tank bottom deeper than the draught; tanks above the deck are allowed) or, below
    the waterline, outside the sections of the parametric hull the database was computed for
    (:func:`hull_half_breadth`). Returns the warnings: a tank above the waterline wider than the
    waterline there (the hull's flare above it is not modelled), one reaching at most
    :data:`HULL_SLACK` of the beam outside the sections below it, and a database without a hull
    form (checked against the plan and the keel alone)."""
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
        return []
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
    hull = hull_of(db)
    if hull is not None and hull.hull.type == "mesh":
        return [
            f"tanks: the hull of the vessel database {db.name!r} is a mesh: the tanks were "
            f"checked against its plan (length {L:g} m, beam {B:g} m) and its keel only, not "
            "against the mesh's sections — a tank towards the bow or the stern or at the bilge "
            "may lie outside the hull"
        ]
    if hull is None:
        return [
            f"tanks: the vessel database {db.name!r} holds no hull form this version reads (no "
            "hull file of `slosh hydro`): the tanks were checked against its plan (length "
            f"{L:g} m, beam {B:g} m) and its keel only, not against the hull's sections — a "
            "tank towards the bow or the stern or at the bilge may lie outside the hull"
        ]
    notes = []
    for i, t in enumerate(case.tanks):
        p = tank_envelope(t)
        room = hull_half_breadth(hull, p[:, 0], np.maximum(p[:, 2], 0.0))
        excess = np.abs(p[:, 1]) - room
        out = excess > 1e-6 * B
        below = out & (p[:, 2] > 1e-9 * T)
        far = below & (excess > HULL_SLACK * B)
        if far.any():
            k = int(np.argmax(np.where(far, excess, -np.inf)))
            raise SloshInputError(
                f"tanks[{i}].position: tank {t.name!r} at {list(t.position)} m reaches "
                f"outside the hull below the waterline: at x = {p[k, 0]:.4g} m, "
                f"z = {p[k, 2]:.4g} m (body axes, z down) the hull's half-breadth is "
                f"{room[k]:.4g} m, the tank reaches |y| = {abs(p[k, 1]):.4g} m, "
                f"{excess[k]:.3g} m outside (the sections of the {hull.hull.type} hull of the "
                f"vessel database {db.name!r}); move the tank inboard or towards midship"
            )
        if out.any():
            k = int(np.argmax(np.where(out, excess, -np.inf)))
            where = "below" if below[k] else "above"
            why = (
                "the hull's sections round off below the waterline"
                if below[k]
                else "the database's hull above the waterline is not modelled; check the flare"
            )
            notes.append(
                f"tanks[{i}]: tank {t.name!r} reaches |y| = {abs(p[k, 1]):.4g} m at "
                f"x = {p[k, 0]:.4g} m, z = {p[k, 2]:.4g} m ({where} the waterline), "
                f"{excess[k]:.3g} m outside the hull's half-breadth {room[k]:.4g} m there ({why})"
            )
    return notes


def hull_of(db):
    """The parametric hull (:class:`slosh_cli.vessel.hydro.schema.Hull`) a database was computed
    from (its ``hull_yaml``), or None (a database without it). Read once per text
    (:func:`_hull_of_text`): every check of a case asks for it, ≈ 9 ms of YAML each time."""
    text = getattr(db, "hull_yaml", "") or ""
    if not text.strip():
        return None
    return _hull_of_text(text, db.name)


@functools.lru_cache(maxsize=8)
def _hull_of_text(text: str, name: str):
    """The hull of :func:`hull_of` (shared by its callers: they only read it)."""
    try:
        return validate(Hull, yaml.safe_load(text), f"hull of the vessel database {name!r}")
    except Exception:  # noqa: BLE001 - a hull this version cannot read: the plan check only
        return None


def hull_half_breadth(hull, x, z) -> np.ndarray:
    """Half-breadth [m] of the hull at body x [m] and depth z [m] below the waterline (z >= 0;
    z = 0 the waterline, held there above it: wall-sided) — the shape ``slosh hydro`` meshed
    (:mod:`slosh_cli.vessel.hydro.hull`): the ship's waterlines (B/2)(1 − |2x/L|^p) with
    super-elliptic sections |y/b|^n + |z/T|^n = 1, the box barge's bilge radius, the hemisphere.
    0 beyond the ends and below the keel."""
    h = hull.hull
    x = np.asarray(x, float)
    z = np.clip(np.asarray(z, float), 0.0, None)
    T = h.draught
    if h.type == "hemisphere":
        return np.sqrt(np.clip(h.radius**2 - x * x - z * z, 0.0, None))
    zt = np.clip(z / T, 0.0, 1.0)
    if h.type == "box":
        r = h.bilge_radius
        b = np.full_like(x, h.beam / 2)
        if r > 0:
            dz = np.clip(z - (T - r), 0.0, None)
            b = b - r + np.sqrt(np.clip(r * r - dz * dz, 0.0, None))
        return np.where((np.abs(x) <= h.length / 2) & (z <= T), b, 0.0)
    shape = ship_shape(h)
    b = shape.half_breadth(h, x)
    n = shape.n_section
    return np.where(np.abs(x) <= h.length / 2, b * (1.0 - zt**n) ** (1.0 / n), 0.0)


def tank_envelope(tank, n_angles: int = 72, max_points: int = 256) -> np.ndarray:
    """Points (k × 3) [m, body axes] of a case-file tank's outer surface: the section polygon at
    both ends of a prismatic tank; the meridian at ``n_angles`` angles of a tank of revolution
    (at most ``max_points`` meridian points). Against a hull convex in each section and concave
    in x along the waterline, the polygon's corners are where a tank would leave it first."""
    shape = shape_of(tank.geometry)
    pts, _ = shape.boundary(1.0)
    pos = np.asarray(tank.position, float)
    if shape.kind == "prismatic":
        out = []
        for x in (-shape.length / 2, shape.length / 2):
            out.append(np.column_stack([np.full(len(pts), x), pts[:, 0], pts[:, 1]]))
        local = np.vstack(out)
    else:
        mer = pts[pts[:, 0] > 0]
        if len(mer) > max_points:
            mer = mer[np.linspace(0, len(mer) - 1, max_points).round().astype(int)]
        th = np.linspace(0, 2 * np.pi, n_angles, endpoint=False)
        r, z = mer[:, 0][:, None], mer[:, 1][:, None]
        local = np.column_stack(
            [
                (r * np.cos(th)).ravel(),
                (r * np.sin(th)).ravel(),
                np.broadcast_to(z, (len(mer), n_angles)).ravel(),
            ]
        )
    return pos + local @ R_BODY_TANK


def run_kind(case) -> str:
    """What ``slosh run`` does with ``case``: ``"tank"`` (tanks under prescribed motion, no
    vessel), ``"vessel"`` (a vessel, no tanks, thrusters absent or disabled), ``"dp"`` (a vessel
    with ``thrusters.enabled``) or ``"coupled"`` (a vessel with tanks: the coupled ship–sloshing
    problem, with or without DP; :mod:`slosh_cli.runs.coupled`). Raises
    :class:`SloshInputError` for thrusters without a vessel, an empty case, or tanks without a
    vessel none of which has a ``motion:`` or an ``initial:`` section (a case for ``slosh
    modes``: ``slosh run`` has nothing to march)."""
    has_vessel = case.vessel is not None
    th = case.thrusters
    dp = th is not None and th.enabled
    if has_vessel and case.tanks:
        return "coupled"
    if dp and not has_vessel:
        raise SloshInputError("thrusters need a 'vessel:' section to act on")
    if case.tanks:
        if not running_tanks(case):
            raise SloshInputError(
                "no tank of the case has a 'motion:' or an 'initial:' section; `slosh run` of a "
                "case needs prescribed tank motion (tanks[i].motion) or an initial free surface "
                "(tanks[i].initial) — or a 'vessel:' that carries the tanks (`slosh modes` "
                "takes the case as it is)"
            )
        return "tank"
    if not has_vessel:
        raise SloshInputError(
            "nothing to run: the case has neither a 'vessel:' nor 'tanks:' with a 'motion:'"
        )
    return "dp" if dp else "vessel"
