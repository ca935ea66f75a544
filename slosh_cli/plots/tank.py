"""PNG plots of a tank-response result file (drawn from the HDF5 file alone)."""

from __future__ import annotations

import json
from pathlib import Path

import h5py
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.tri import Triangulation

from slosh_cli.io.validity import abs_max_row
from slosh_cli.plots.output import HISTORY_LEGEND, envelope, save


def _snapshots(f: h5py.File) -> list[float]:
    try:
        return list(json.loads(f.attrs["resolved_case"])["values"]["outputs"]["snapshots"])
    except (KeyError, ValueError, TypeError):
        return []


def _save(fig, path: Path) -> Path:
    return save(fig, path, dpi=110)


def plot_result(result: str | Path, out_dir: str | Path | None = None) -> list[Path]:
    """Draw, per tank: elevation at the probes, base shear, overturning moment, free-surface
    snapshots at the case's ``outputs.snapshots`` times (default: the time of the largest
    elevation), and the wall-pressure distribution at the time of the maximum wall pressure.
    Returns the PNG paths (``<stem>_<tank>_<what>.png`` in ``out_dir``, default the file's folder).
    """
    result = Path(result)
    out_dir = Path(out_dir) if out_dir is not None else result.parent
    out_dir.mkdir(parents=True, exist_ok=True)
    stem = result.name[: -len(".h5")] if result.name.endswith(".h5") else result.stem
    written: list[Path] = []
    with h5py.File(result, "r") as f:
        t = f["time"][()]
        status = f.attrs.get("status", "?")
        snaps = _snapshots(f)
        for name, g in f.get("tanks", {}).items():
            tag = f"{stem}_{name}"
            title = f"tank {name!r}" + ("" if status == "complete" else f" ({status})")
            # probes
            pe = g["probe_elevation"][()]
            if pe.size:
                fig, ax = plt.subplots(figsize=(8, 3.5))
                for j, (x, y) in enumerate(g["probe_xy"][()]):
                    ax.plot(*envelope(t, pe[:, j]), lw=0.8, label=f"({x:g}, {y:g}) m")
                ax.set(xlabel="t [s]", ylabel="ζ [m]", title=f"{title}: free-surface elevation")
                ax.legend(fontsize=8, loc=HISTORY_LEGEND)
                ax.grid(alpha=0.3)
                written.append(_save(fig, out_dir / f"{tag}_probes.png"))
            # base shear and overturning moment
            for key, ylab, fname in (
                ("base_shear", "Q [kN]", "base_shear"),
                ("overturning_moment", "M [kN m]", "overturning_moment"),
            ):
                v = g[key][()] / 1e3
                fig, ax = plt.subplots(figsize=(8, 3.5))
                for j, c in enumerate("xy"):
                    ax.plot(*envelope(t, v[:, j]), lw=0.8,
                            label=f"{key.split('_')[0]} {c} (tank axes)")  # fmt: skip
                ax.set(xlabel="t [s]", ylabel=ylab, title=f"{title}: {key.replace('_', ' ')}")
                ax.legend(fontsize=8, loc=HISTORY_LEGEND)
                ax.grid(alpha=0.3)
                written.append(_save(fig, out_dir / f"{tag}_{fname}.png"))
            # free-surface snapshots
            xy = g["free_surface_xy"][()]
            fsd = g["free_surface_elevation"]
            tf = g["field_time"][()] if "field_time" in g else t  # fields at their own interval
            if len(xy) >= 3 and len(tf):
                times = snaps or [float(tf[abs_max_row(fsd)])]
                idx = [int(np.argmin(np.abs(tf - s))) for s in times]
                fig, axes = plt.subplots(len(idx), 1, figsize=(8, 3.0 * len(idx)), squeeze=False)
                line = [j for j in (0, 1) if np.ptp(xy[:, 1 - j]) == 0.0]
                for ax, i in zip(axes[:, 0], idx, strict=True):
                    if line:  # a section model's field: one line of points, ζ along it
                        ax.plot(xy[:, line[0]], fsd[i], lw=1.0)
                        ax.set(xlabel=f"{'xy'[line[0]]} [m]", ylabel="ζ [m]",
                               title=f"{title}: surface at t = {tf[i]:.2f} s")  # fmt: skip
                        ax.grid(alpha=0.3)
                        continue
                    z = fsd[i]
                    lim = max(np.max(np.abs(z)), 1e-12)
                    tri = Triangulation(xy[:, 0], xy[:, 1])
                    cs = ax.tricontourf(tri, z, levels=21, cmap="RdBu_r", vmin=-lim, vmax=lim)
                    fig.colorbar(cs, ax=ax, label="ζ [m]")
                    ax.set(
                        xlabel="x [m]",
                        ylabel="y [m]",
                        title=f"{title}: surface at t = {tf[i]:.2f} s",
                    )
                    ax.set_aspect("equal")
                written.append(_save(fig, out_dir / f"{tag}_snapshot.png"))
            # wall pressure at the time of its maximum
            wp = g.get("wall_pressure")  # none in a coupled nonlinear run (docs/nonlinear.md §9)
            if wp is not None and wp.shape[1] and len(tf):
                hyd = g["wall_pressure_hydrostatic"][()]
                i = abs_max_row(wp)  # not the whole field in memory
                dyn = wp[i]
                wxyz = g["wall_xyz"][()]
                fig, axes = plt.subplots(1, 2, figsize=(10, 4))
                for ax, data, lab in (
                    (axes[0], dyn, "dynamic"),
                    (axes[1], dyn + hyd, "total (with hydrostatic)"),
                ):
                    sc = ax.scatter(
                        wxyz[:, 1] if np.ptp(wxyz[:, 1]) > 0 else wxyz[:, 0],
                        wxyz[:, 2],
                        c=data / 1e3,
                        cmap="viridis",
                        s=18,
                    )
                    fig.colorbar(sc, ax=ax, label="p [kPa]")
                    ax.set(xlabel="across [m]", ylabel="z [m]", title=f"{lab}, t = {tf[i]:.2f} s")
                    ax.set_aspect("equal")
                fig.suptitle(f"{title}: wall pressure at the time of the maximum")
                written.append(_save(fig, out_dir / f"{tag}_wall_pressure.png"))
    return written
