"""The headline numbers of a result file, read from the file alone (``slosh run`` prints them).

:func:`summarise` gives one :class:`Row` per quantity, for any run kind, from the datasets that
are present (the layout of :mod:`slosh_cli.io.hdf5`):

* per tank (``/tanks/<name>``): the largest |ζ| at each probe and over the whole free surface
  [m], the largest base-shear magnitude |Q| = √(Q_x² + Q_y²) [N] and overturning-moment
  magnitude |M| = √(M_x² + M_y²) [N m] (tank axes, paper eq. 11), each with its time;
* for a vessel (``/vessel/eta``, NED): each of the six motions' largest |value| with its time and
  its significant value 4σ (σ the standard deviation of the history about its mean: the
  significant double amplitude of a narrow-banded response, defined as the significant wave
  height Hs = 4√m0, Faltinsen 1990 ch. 2) [m, rad].

Histories are read in blocks of rows, so a long run's file is never loaded whole.
:func:`run_info` gives the status, error and warnings of the file.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

SIX = ("surge", "sway", "heave", "roll", "pitch", "yaw")
BLOCK = 4096


@dataclass(frozen=True)
class Row:
    """One headline number. ``subject``: "tank 'cargo'" or "vessel"; ``quantity`` in words;
    ``peak``: the largest |value| [``units``] at ``time`` [s]; ``significant``: 4σ [``units``]
    or None; ``units``: SI (angles in rad)."""

    subject: str
    quantity: str
    peak: float
    time: float
    units: str
    significant: float | None = None


def _text(v) -> str:
    return v.decode() if isinstance(v, bytes) else str(v)


def _peak(d: h5py.Dataset, t: np.ndarray, reduce) -> tuple[np.ndarray, np.ndarray]:
    """Per column of ``reduce(block)`` (rows × k): the largest value and its time."""
    best = None
    when = None
    for i0 in range(0, d.shape[0], BLOCK):
        x = reduce(np.asarray(d[i0 : i0 + BLOCK], dtype=float))
        if x.shape[0] == 0:
            continue
        j = np.argmax(x, axis=0)
        v = x[j, np.arange(x.shape[1])]
        tt = t[i0 + j]
        if best is None:
            best, when = v, tt
        else:
            better = v > best
            best = np.where(better, v, best)
            when = np.where(better, tt, when)
    return best, when


def _moments(d: h5py.Dataset) -> np.ndarray:
    """Standard deviation per column (two passes, blocks of rows)."""
    n = d.shape[0]
    s = np.zeros(d.shape[1])
    for i0 in range(0, n, BLOCK):
        s += np.asarray(d[i0 : i0 + BLOCK], dtype=float).sum(axis=0)
    mean = s / max(n, 1)
    q = np.zeros(d.shape[1])
    for i0 in range(0, n, BLOCK):
        q += ((np.asarray(d[i0 : i0 + BLOCK], dtype=float) - mean) ** 2).sum(axis=0)
    return np.sqrt(q / max(n, 1))


def _abs(x):
    return np.abs(x.reshape(len(x), -1))


def _norm(x):
    return np.sqrt((x.reshape(len(x), -1) ** 2).sum(axis=1))[:, None]


def _tank_rows(name: str, g: h5py.Group, t: np.ndarray) -> list[Row]:
    rows: list[Row] = []
    subject = f"tank {name!r}"
    if "probe_elevation" in g and g["probe_elevation"].shape[0] and g["probe_elevation"].ndim == 2:
        d = g["probe_elevation"]
        xy = g["probe_xy"][()] if "probe_xy" in g else np.zeros((d.shape[1], 2))
        if d.shape[1]:
            peak, when = _peak(d, t, _abs)
            for j in range(d.shape[1]):
                x, y = xy[j][:2]
                rows.append(
                    Row(
                        subject,
                        f"|ζ| at probe ({x:g}, {y:g}) m",
                        float(peak[j]),
                        float(when[j]),
                        "m",
                    )  # fmt: skip
                )
    if "free_surface_elevation" in g:
        d = g["free_surface_elevation"]
        tf = g["field_time"][()] if "field_time" in g else t  # fields at their own interval
        if d.shape[0] and d.ndim == 2 and d.shape[1]:
            peak, when = _peak(d, tf, lambda x: _abs(x).max(axis=1, keepdims=True))
            peak, when = float(peak[0]), float(when[0])
            rows.append(Row(subject, "|ζ| on the free surface", peak, when, "m"))
    for key, label, units in (
        ("base_shear", "base shear |Q|", "N"),
        ("overturning_moment", "overturning moment |M|", "N m"),
    ):
        if key in g and g[key].shape[0]:
            peak, when = _peak(g[key], t, _norm)
            rows.append(Row(subject, label, float(peak[0]), float(when[0]), units))
    return rows


def _vessel_rows(f: h5py.File, t: np.ndarray) -> list[Row]:
    d = f["vessel/eta"]
    if not d.shape[0]:
        return []
    peak, when = _peak(d, t, _abs)
    sig = 4.0 * _moments(d)
    units = [u.strip() for u in _text(d.attrs.get("units", "")).split(",")]
    if len(units) != 6:
        units = ["m"] * 3 + ["rad"] * 3
    return [
        Row("vessel", SIX[i], float(peak[i]), float(when[i]), units[i], float(sig[i]))
        for i in range(6)
    ]


def summarise(path: str | Path) -> list[Row]:
    """The headline rows of a result file (module docstring); empty if it has no history."""
    rows: list[Row] = []
    with h5py.File(path, "r") as f:
        if "time" not in f or not f["time"].shape[0]:
            return rows
        t = f["time"][()]
        for name, g in f.get("tanks", {}).items():
            rows += _tank_rows(name, g, t)
        if "vessel/eta" in f:
            rows += _vessel_rows(f, t)
    return rows


def run_info(path: str | Path) -> dict:
    """``status``, ``error`` ("" if none), ``warnings`` (list of str), ``time_reached`` [s] (NaN
    if unknown) of a result file."""
    with h5py.File(path, "r") as f:
        a = f.attrs
        warnings = [_text(w) for w in a.get("warnings", [])]
        reached = float(a.get("time_reached", math.nan))
        return {
            "status": _text(a.get("status", "?")),
            "error": _text(a.get("error", "")),
            "warnings": warnings,
            "time_reached": reached,
        }
