"""The validity of linear sloshing stated in every result file (docs/validation.md, "Validity of
linear sloshing"; the measures and thresholds: :mod:`slosh_cli.tank.validity`).

:func:`time_domain_validity` is called by the result writer when it closes a time-domain file
(:meth:`slosh_cli.io.hdf5.ResultWriter._finalize`): per tank group with a free surface, the
largest |ζ| of the free-surface field and of the probes (kept by the writer as it wrote them, or
read back in blocks), the still depth
(``depth_m``), the ullage from the case's geometry, the free-surface breadth along the tank axis
with the larger base-shear RMS. It writes the attributes ``linear_validity_*`` on the tank's
group and returns the warnings. :func:`frequency_validity` does the same for ``slosh rao`` from
the most probable maximum of the free surface over the case's duration (the spectral statistics
of :func:`slosh_cli.runs.frequency.spectral_statistics`).
"""

from __future__ import annotations

import math

import numpy as np

from slosh_cli.geometry import shape_of
from slosh_cli.tank import validity as tv

#: the datasets of a tank group whose largest |value| the assessment takes (:func:`_abs_max`), and
#: those whose column RMS it takes (:func:`_rms`): the result writer keeps both as it writes
#: them (:class:`Moments`), so that the close does not read the file back
ABS_MAX_KEYS = ("free_surface_elevation", "probe_elevation")
RMS_KEYS = ("base_shear",)

BLOCK = 4096
#: the most values [-] a block read holds (4 MiB of doubles): a free-surface field of 1 785
#: points is read 293 rows at a time (4 096 rows of it held 58 MiB twice over at the close)
BLOCK_VALUES = 1 << 19


def _rows_per_block(d) -> int:
    """Rows of dataset ``d`` read at once: :data:`BLOCK`, fewer for wide rows
    (:data:`BLOCK_VALUES`)."""
    width = int(np.prod(d.shape[1:], dtype=np.int64)) if len(d.shape) > 1 else 1
    return max(1, min(BLOCK, BLOCK_VALUES // max(width, 1)))


def ullage_of(tank_cfg, depth: float) -> float:
    """Roof height above the still level [m] of a case's tank (∞ for an open tank)."""
    if tank_cfg is None:
        return math.inf
    shape = shape_of(tank_cfg.geometry)
    if bool(getattr(tank_cfg.geometry, "open", False)):
        return math.inf
    return max(float(shape.height) - float(depth), 0.0)


def _tank_cfg(case, name: str):
    for t in getattr(case, "tanks", None) or []:
        if t.name == name:
            return t
    return None


class Moments:
    """The largest |value| (of :data:`ABS_MAX_KEYS`) and the column sums of squares (of
    :data:`RMS_KEYS`) of the datasets of a file as its rows are written, by dataset path
    (``tanks/<name>/<key>``, no leading slash): what :func:`time_domain_validity` would read
    back at the close."""

    def __init__(self):
        self.abs_max: dict[str, float] = {}
        self.sumsq: dict[str, list] = {}  # path: [column sums of x² (array), rows]

    @staticmethod
    def wants(path: str) -> str | None:
        """``"abs"`` or ``"rms"`` for a dataset path of a tank group that
        :func:`time_domain_validity` assesses, else None."""
        parts = path.strip("/").split("/")
        if len(parts) != 3 or parts[0] != "tanks":
            return None
        return "abs" if parts[2] in ABS_MAX_KEYS else "rms" if parts[2] in RMS_KEYS else None

    def add(self, path: str, kind: str, x: np.ndarray) -> None:
        """Take the rows ``x`` (n × …) as written to ``path``; ``kind`` from :meth:`wants`."""
        path = path.strip("/")
        x = np.asarray(x, dtype=float)
        if not x.size:  # a dataset never seen is read back at the close
            return
        if kind == "abs":
            m = float(np.nanmax(np.abs(x)))
            self.abs_max[path] = max(self.abs_max.get(path, 0.0), m)
        elif x.ndim == 2:
            e = self.sumsq.setdefault(path, [np.zeros(x.shape[1]), 0])
            e[0] = e[0] + (x**2).sum(axis=0)
            e[1] += len(x)


def _abs_max(d, moments: Moments | None = None) -> float:
    key = d.name.strip("/")
    if moments is not None and key in moments.abs_max:
        return moments.abs_max[key]
    best = 0.0
    rows = _rows_per_block(d)
    for i0 in range(0, d.shape[0], rows):
        x = np.asarray(d[i0 : i0 + rows], dtype=float)
        if x.size:
            best = max(best, float(np.nanmax(np.abs(x))))
    return best


def abs_max_row(d) -> int:
    """The row of dataset ``d`` (time × …) that holds its largest |value| (the first such row;
    rows of NaN only are passed over; 0 for no finite value), read in blocks of
    :func:`_rows_per_block` rows: ``np.argmax(np.max(np.abs(d[()]), axis=1))`` without the
    whole dataset in memory (a 3-hour storm's free-surface field at 0.5 s is 308 MB, twice that
    with its |ζ|)."""
    best, where = -np.inf, 0
    rows = _rows_per_block(d)
    for i0 in range(0, d.shape[0], rows):
        x = np.abs(np.asarray(d[i0 : i0 + rows], dtype=float))
        if not x.size:
            continue
        m = np.where(np.isnan(x), -np.inf, x).reshape(len(x), -1).max(axis=1)
        j = int(np.argmax(m))
        if m[j] > best:
            best, where = float(m[j]), i0 + j
    return where


def _rms(d, moments: Moments | None = None) -> np.ndarray:
    key = d.name.strip("/")
    if moments is not None and key in moments.sumsq:
        s, n = moments.sumsq[key]
        return np.sqrt(s / max(n, 1))
    s = np.zeros(d.shape[1])
    n = 0
    rows = _rows_per_block(d)
    for i0 in range(0, d.shape[0], rows):
        x = np.asarray(d[i0 : i0 + rows], dtype=float)
        s += (x**2).sum(axis=0)
        n += len(x)
    return np.sqrt(s / max(n, 1))


def _assess(name: str, depth: float, cfg, zeta_max: float, qx: float, qy: float, what: str,
            basis: str, fs_xy, nonlinear: bool = False) -> tuple[dict, list[str]]:  # fmt: skip
    """(``linear_validity_*`` attributes, warnings) of one tank."""
    if cfg is not None and not math.isfinite(depth):
        depth = float(cfg.fill) * float(shape_of(cfg.geometry).height)
    lx, ly = tv.breadths(fs_xy)
    breadth, axis = tv.breadth_along_motion(lx, ly, qx, qy)
    ullage = ullage_of(cfg, depth)
    m = tv.measures(zeta_max, depth, ullage, breadth)
    attrs = tv.attributes(m, zeta_max=zeta_max, depth=depth, ullage=ullage, breadth=breadth,
                          axis=axis, basis=basis)  # fmt: skip
    if nonlinear:
        return attrs, []  # the nonlinear model states its own limits (docs/nonlinear.md §6)
    return attrs, tv.warnings_of(name, m, what=what, zeta_max=zeta_max, axis=axis)


def time_domain_validity(f, case, moments: Moments | None = None) -> list[str]:
    """Write ``linear_validity_*`` on every tank group of the open result file ``f`` (module
    docstring) and return the warnings. ``moments``: those of the datasets as the writer wrote
    them (:class:`Moments`; a dataset it does not hold is read back from the file)."""
    out: list[str] = []
    if "tanks" not in f:
        return out
    for name, g in f["tanks"].items():
        fs_xy = g["free_surface_xy"][()] if "free_surface_xy" in g else np.zeros((0, 2))
        if not np.size(fs_xy):
            continue  # a full closed tank: no free surface
        zeta = 0.0
        seen = False
        for key in ("free_surface_elevation", "probe_elevation"):
            if key in g and g[key].ndim == 2 and g[key].shape[0] and g[key].shape[1]:
                zeta = max(zeta, _abs_max(g[key], moments))
                seen = True
        if not seen:
            continue
        qx = qy = math.nan
        if "base_shear" in g and g["base_shear"].ndim == 2 and g["base_shear"].shape[0]:
            q = _rms(g["base_shear"], moments)
            if q.size >= 2:
                qx, qy = float(q[0]), float(q[1])
        attrs, warns = _assess(
            name,
            float(g.attrs.get("depth_m", math.nan)),
            _tank_cfg(case, name),
            zeta,
            qx,
            qy,
            "max|ζ|",
            "largest |ζ| of the run (free-surface field and probes)",
            fs_xy,
            nonlinear=str(g.attrs.get("solver", "")) == "nonlinear",
        )
        g.attrs.update(attrs)
        out += warns
    return out


def frequency_validity(statistics: dict, case, fs_points: dict, depths: dict) -> dict:
    """``slosh rao``: {tank: {"attrs": linear_validity_* attributes, "warnings": [...]}} from the
    spectral statistics (``statistics["tanks"][name]["free_surface_max"]["mpm_duration"]``: the
    most probable maximum of the largest free-surface amplitude over ``statistics["duration_s"]``),
    the free-surface points {tank: (n × 2)} and still depths {tank: h [m]}."""
    out: dict = {}
    tanks = (statistics or {}).get("tanks", {})
    dur = float((statistics or {}).get("duration_s", math.nan))
    for name, st in tanks.items():
        fs = st.get("free_surface_max")
        if fs is None or name not in fs_points or not np.size(fs_points[name]):
            continue
        zeta = float(np.max(np.atleast_1d(fs.get("mpm_duration", fs.get("mpm")))))
        qx = qy = math.nan
        if "base_shear" in st:
            q = np.atleast_1d(np.asarray(st["base_shear"]["rms"], float))
            if q.size >= 2:
                qx, qy = float(q[0]), float(q[1])

        what = f"MPM|ζ| ({dur:.6g} s)"
        attrs, warns = _assess(
            name,
            float(depths.get(name, math.nan)),
            _tank_cfg(case, name),
            zeta,
            qx,
            qy,
            what,
            f"most probable maximum of the free surface over {dur:.6g} s (spectral statistics)",
            fs_points[name],
        )
        out[name] = {"attrs": attrs, "warnings": warns}
    return out


def rao_validity(statistics: dict, case, runs) -> tuple[dict, list[str]]:
    """:func:`frequency_validity` for the tank runs of a ``slosh rao`` set-up (their
    free-surface points ``post.fs_xy`` and still depths): ({tank: attributes}, warnings)."""
    pts = {r.model.name: r.post.fs_xy for r in runs}
    depths = {r.model.name: float(r.model.properties.depth) for r in runs}
    v = frequency_validity(statistics, case, pts, depths)
    return {k: e["attrs"] for k, e in v.items()}, [w for e in v.values() for w in e["warnings"]]


def worst_of_file(path) -> dict | None:
    """The measure of the result file ``path`` (run or ``slosh rao``) largest against its
    threshold, from the attributes ``linear_validity_*`` of its tanks: {"tank", "measure" (as
    printed), "value", "threshold", "score" (value / threshold)}; None without a tank."""
    import h5py

    best = None
    with h5py.File(path, "r") as f:
        for name, g in f["tanks"].items() if "tanks" in f else []:
            for th in tv.THRESHOLDS:
                k = f"{tv.PREFIX}{th.key}"
                if k not in g.attrs:
                    continue
                v = float(g.attrs[k])
                score = v / th.limit
                if best is None or score > best["score"]:
                    best = {"tank": name, "measure": th.symbol, "value": v,
                            "threshold": th.limit, "score": score}  # fmt: skip
    return best
