"""``slosh operability``: in which sea states and headings a loading condition is acceptable, and
what limits it (docs/operability.md).

The coupled RAOs are computed once per heading (:func:`slosh_cli.runs.frequency.rao_case`,
long-crested waves at each of the criteria's headings); each criterion is a linear response H(ω)
per unit wave amplitude — roll, pitch, the acceleration at a named point, a tank's free surface,
wall pressure, base shear, overturning moment — and each (Hs, Tz) class of the scatter diagram a
spectrum S(ω) = Hs² S₁(ω; Tz). Linear theory makes every statistic proportional to Hs:

    σ(Hs, Tz, β) = Hs σ₁(Tz, β),  σ₁² = ∫ |H(ω, β)|² S₁(ω; Tz) dω    (unit Hs)

so a criterion's limiting significant wave height is, for an RMS limit L, Hs* = L / σ₁, and for
a most-probable-maximum limit L over the duration D, Hs* = L / (σ₁ √(2 ln(D/T_z,r))) with the
response's own zero-crossing period T_z,r = 2π √(m₀/m₂) (Rayleigh maxima; Ochi 1990; DNV-RP-
C205 §3.5.11). A class is operable at a heading when its Hs is at most every criterion's Hs*
there; the operability of a heading is the scatter-weighted fraction of operable classes, the
overall one their mean over the headings (each heading taken as equally likely). The governing
criterion of a (Tz, heading) is the one with the smallest Hs*.

The spectrum of a class is Pierson–Moskowitz with Tp = 1.408 Tz (IACS Rec. 34) or JONSWAP of
peak factor γ with Tp = Tz / (0.6673 + 0.05037 γ − 0.006230 γ² + 0.0003341 γ³) (DNV-RP-C205
eq. 3.5.8).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from slosh_cli.config import read_yaml, validate
from slosh_cli.config.operability import Operability
from slosh_cli.constants import G
from slosh_cli.environment.scatter import Scatter, north_atlantic, read_scatter
from slosh_cli.environment.spectra import jonswap, pierson_moskowitz
from slosh_cli.errors import SloshInputError
from slosh_cli.geometry import shape_of
from slosh_cli.io.operability import criteria_text, write_operability, write_operability_csv
from slosh_cli.runs.frequency import rao_case
from slosh_cli.vessel.hydro.record import is_file
from slosh_cli.vessel.points import point_raos


@dataclass(frozen=True)
class Criterion:
    """One limit: ``name``; the transfer function ``H`` (nω, nβ) per unit wave amplitude [its
    units per m]; ``statistic`` ``rms`` or ``mpm``; the ``limit`` [``units``]; ``source``;
    ``history`` the key of the same response's statistics in a run's file
    (:func:`slosh_cli.io.summary.statistics`), None where no history holds it."""

    name: str
    H: np.ndarray
    statistic: str
    limit: float
    units: str
    source: str
    history: str | None = None


@dataclass
class OperabilityResult:
    """Per criterion (c), heading (β) and Tz class (t): ``sigma1`` σ₁ (c, β, t) [units per m of
    Hs], ``tz_response`` (c, β, t) [s], ``limiting_hs`` (c, β, t) [m]; ``governing`` (β, t)
    criterion index; ``operable`` (β, h, t) bool; ``operability`` (β,) and ``overall`` [-];
    the ``scatter``, ``heading`` [rad], the criteria (without their transfer functions)."""

    heading: np.ndarray
    scatter: Scatter
    criteria: list[dict]
    sigma1: np.ndarray
    tz_response: np.ndarray
    limiting_hs: np.ndarray
    governing: np.ndarray
    operable: np.ndarray
    operability: np.ndarray
    overall: float
    attrs: dict = field(default_factory=dict)


def tp_of_tz(tz, spectrum: str, gamma: float = 3.3):
    """Peak period Tp [s] of a class of mean zero-crossing period ``tz`` [s] (module docstring)."""
    tz = np.asarray(tz, float)
    if spectrum == "pierson-moskowitz":
        return 1.408 * tz
    return tz / (0.6673 + 0.05037 * gamma - 0.006230 * gamma**2 + 0.0003341 * gamma**3)


def unit_spectrum(omega, tz: float, spectrum: str, gamma: float = 3.3) -> np.ndarray:
    """S₁(ω; Tz) [m² s/rad] of unit significant wave height."""
    tp = float(tp_of_tz(tz, spectrum, gamma))
    if spectrum == "pierson-moskowitz":
        return pierson_moskowitz(omega, 1.0, tp)
    return jonswap(omega, 1.0, tp, gamma)


def point_acceleration(X, omega, r, g: float = G) -> tuple[np.ndarray, np.ndarray]:
    """Vertical and lateral acceleration transfer functions [m/s² per m] (nω, nβ) at the point
    ``r`` (3,) [m], body axes from CO, of the motion RAOs ``X`` (nω, nβ, 6): the rigid-body
    transfer of :func:`slosh_cli.vessel.points.point_raos` — vertical −ω² s_z (z down), lateral
    the specific force −ω² s_y − g ξ_roll (the heel's gravity component, as a passenger or a
    lashing feels it)."""
    p = point_raos(X, omega, np.asarray(r, float).reshape(1, 3), g)
    return p["acceleration"][..., 0, 2], p["lateral_acceleration"][..., 0]


def criteria_of(res, case, crit) -> list[Criterion]:
    """The :class:`Criterion` list of an RAO result ``res`` of ``case`` and the criteria file
    ``crit`` (:class:`slosh_cli.config.operability.Operability`)."""
    X = res.coupled
    out = []
    nordforsk = "NORDFORSK (1987) merchant ships"
    if crit.roll_rms_deg is not None:
        out.append(Criterion("roll RMS", X[..., 3], "rms", math.radians(crit.roll_rms_deg),
                             "rad", nordforsk, "vessel.roll"))  # fmt: skip
    if crit.pitch_rms_deg is not None:
        out.append(Criterion("pitch RMS", X[..., 4], "rms", math.radians(crit.pitch_rms_deg),
                             "rad", "NATO STANAG 4154 (2000)", "vessel.pitch"))  # fmt: skip
    for name, pc in crit.points.items():
        az, ay = point_acceleration(X, res.omega, pc.position)
        if pc.vertical_rms_g is not None:
            out.append(Criterion(f"{name}: vertical acceleration RMS", az, "rms",
                                 pc.vertical_rms_g * G, "m/s^2", nordforsk,
                                 f"points.{name}.acceleration_z"))  # fmt: skip
        if pc.lateral_rms_g is not None:
            out.append(Criterion(f"{name}: lateral acceleration RMS", ay, "rms",
                                 pc.lateral_rms_g * G, "m/s^2", nordforsk,
                                 f"points.{name}.lateral"))  # fmt: skip
    tc = crit.tanks
    for tank in case.tanks:
        outs = res.tanks.get(tank.name, {})
        tag = f"tank {tank.name!r}"
        height = float(shape_of(tank.geometry).height)
        ullage = height * (1.0 - tank.fill)
        if tc.roof_contact and "free_surface_max" in outs and ullage > 0:
            out.append(Criterion(f"{tag}: free surface (MPM) below the ullage",
                                 outs["free_surface_max"][..., 0], "mpm", ullage, "m",
                                 "roof contact; the largest amplitude over the surface points "
                                 "(conservative)"))  # fmt: skip
        for key, limit, what in (("wall_pressure_max", tc.wall_pressure, "wall pressure"),
                                 ("base_shear", tc.base_shear, "base shear"),
                                 ("overturning_moment", tc.overturning_moment,
                                  "overturning moment")):  # fmt: skip
            if limit is None or key not in outs:
                continue
            units = {"wall_pressure_max": "Pa", "base_shear": "N"}.get(key, "N m")
            for j in range(outs[key].shape[-1]):
                comp = "" if outs[key].shape[-1] == 1 else f" {'xy'[j]}"
                out.append(Criterion(f"{tag}: {what}{comp} (MPM)", outs[key][..., j], "mpm",
                                     limit, units, "the case's design value"))  # fmt: skip
    if not out:
        raise SloshInputError("operability: no criterion to assess (every limit is off)")
    return out


def assess(
    omega, heading, criteria: list[Criterion], scatter: Scatter, duration: float,
    spectrum: str = "pierson-moskowitz", gamma: float = 3.3,
) -> OperabilityResult:  # fmt: skip
    """The limiting Hs, the governing criterion and the operability of ``criteria`` (module
    docstring) at the headings ``heading`` [rad] over ``scatter``, short-term ``duration`` [s]."""
    w = np.asarray(omega, float)
    nc, nb, nt = len(criteria), len(heading), scatter.tz.size
    S1 = np.stack([unit_spectrum(w, tz, spectrum, gamma) for tz in scatter.tz])  # (t, ω)
    sigma1 = np.zeros((nc, nb, nt))
    tzr = np.zeros((nc, nb, nt))
    hs_lim = np.full((nc, nb, nt), np.inf)
    for c, cr in enumerate(criteria):
        H2 = np.abs(cr.H) ** 2  # (ω, β)
        m0 = np.trapezoid(H2[None, :, :] * S1[:, :, None], w, axis=1).T  # (β, t)
        m2 = np.trapezoid((H2 * w[:, None] ** 2)[None] * S1[:, :, None], w, axis=1).T
        sig = np.sqrt(m0)
        T = 2 * np.pi * np.sqrt(m0 / np.where(m2 > 0, m2, np.inf))
        sigma1[c], tzr[c] = sig, T
        if cr.statistic == "rms":
            factor = sig
        else:
            n = np.where(T > 0, duration / np.where(T > 0, T, 1.0), 1.0)
            factor = sig * np.sqrt(2 * np.log(np.maximum(n, 1.0)))
        with np.errstate(divide="ignore"):
            hs_lim[c] = np.where(factor > 0, cr.limit / np.where(factor > 0, factor, 1), np.inf)
    governing = np.argmin(hs_lim, axis=0)  # (β, t)
    hs_min = np.min(hs_lim, axis=0)
    operable = scatter.hs[None, :, None] <= hs_min[:, None, :]  # (β, h, t)
    op = (operable * scatter.p[None]).sum(axis=(1, 2))
    crit_info = [dict(name=c.name, statistic=c.statistic, limit=c.limit, units=c.units,
                      history=c.history,
                      source=c.source) for c in criteria]  # fmt: skip
    return OperabilityResult(np.asarray(heading, float), scatter, crit_info, sigma1, tzr, hs_lim,
                             governing, operable, op, float(op.mean()))  # fmt: skip


def scatter_of(crit, base_dir=None) -> Scatter:
    """The scatter diagram of the criteria (``north-atlantic`` or a CSV path, relative to
    ``base_dir``)."""
    if crit.scatter == "north-atlantic":
        return north_atlantic()
    p = Path(crit.scatter)
    if base_dir is not None and not p.is_absolute():
        p = Path(base_dir) / p
    if not is_file(p):
        raise SloshInputError(f"scatter: {crit.scatter!r}: no such file (or use north-atlantic)")
    try:
        return read_scatter(p)
    except ValueError as exc:
        raise SloshInputError(f"scatter: {exc}") from None


def operability_of_case(case, crit, base_dir=None, crit_dir=None) -> OperabilityResult:
    """RAOs of ``case`` at the criteria's headings, then :func:`assess` (module docstring)."""
    if case.vessel is None:
        raise SloshInputError("operability needs a 'vessel:' (the tanks alone have no RAO)")
    scatter = scatter_of(crit, crit_dir)  # a bad table is refused before the RAOs
    res = rao_case(case, headings_deg=crit.headings_deg, base_dir=base_dir,
                   n_omega=crit.n_omega)  # fmt: skip
    want = np.radians(np.asarray(crit.headings_deg, float))
    idx = [int(np.argmin(np.abs(np.mod(res.heading - b + np.pi, 2 * np.pi) - np.pi)))
           for b in want]  # fmt: skip
    sub = _Sub(res, idx)
    criteria = criteria_of(sub, case, crit)
    out = assess(res.omega, want, criteria, scatter, crit.duration,
                 crit.spectrum, crit.gamma)  # fmt: skip
    out.attrs = {"duration_s": float(crit.duration), "spectrum": crit.spectrum,
                 "scatter_source": out.scatter.source, **res.attrs}  # fmt: skip
    return out


class _Sub:
    """The RAO result at the chosen heading indices (the case's own sea directions left out)."""

    def __init__(self, res, idx):
        self.omega = res.omega
        self.coupled = res.coupled[:, idx]
        self.tanks = {k: {q: v[:, idx] for q, v in o.items()} for k, o in res.tanks.items()}


def load_criteria(path):
    """The criteria file (:class:`slosh_cli.config.operability.Operability`; None: the
    defaults) and its folder."""
    if path is None:
        return Operability(), None
    data, root, _ = read_yaml(path)
    return validate(Operability, data, str(path), root), Path(path).parent


def run_operability(case, criteria_path, out_dir):
    """Assess ``case`` with the criteria file at ``criteria_path`` (None: the defaults) and
    write ``<case>_operability.h5`` and its CSV tables in ``out_dir``. Returns (result, h5
    path, CSV paths, warnings, the criteria read)."""
    crit, crit_dir = load_criteria(criteria_path)
    res = operability_of_case(case, crit, case.base_dir, crit_dir)
    warnings = []
    if np.isinf(res.limiting_hs).all(axis=(1, 2)).any():
        off = [c["name"] for c, inf in zip(res.criteria, np.isinf(res.limiting_hs).all(axis=(1, 2)),
                                           strict=True) if inf]  # fmt: skip
        warnings.append(f"operability: no response to the waves for {', '.join(off)}")
    if res.scatter.hs.max() > 8.0:
        warnings.append(
            "operability: linear theory is assumed at every Hs of the scatter diagram (up to "
            f"{res.scatter.hs.max():g} m); the limiting Hs of the tank criteria beyond the "
            "linear-sloshing range are indications only (docs/operability.md)"
        )
    out = Path(out_dir)
    h5 = write_operability(res, out / f"{case.name}_operability.h5", case, criteria_text(crit),
                           warnings)  # fmt: skip
    csvs = write_operability_csv(res, out, case.name)
    return res, h5, csvs, warnings, crit
