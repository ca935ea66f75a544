"""Plots of a coupled ship–tank run: roll coupled and uncoupled (liquids frozen), the tanks'
loads on the ship with the iterations per step, and the free-surface pressure at the probes."""

from __future__ import annotations

from pathlib import Path

import h5py
import matplotlib.pyplot as plt
import numpy as np

from slosh_cli.plots.output import HISTORY_LEGEND, envelope, save

G = 9.81


def _save(fig, path: Path) -> Path:
    return save(fig, path, dpi=110)


def plot_coupled_result(result, out_dir=None) -> list[Path]:
    """``<stem>_coupling.png``: roll [deg] coupled and, when the file holds it, uncoupled
    (``/vessel_uncoupled``), the tank liquids' sway force [MN] and roll moment [MN m] on the ship
    and the nonlinear iterations per step; ``<stem>_<tank>_pressure.png``: the dynamic pressure
    ρ g ζ at the free-surface probes and the pressure at the wall probes [kPa]. Returns the PNG
    paths."""
    result = Path(result)
    out_dir = Path(out_dir) if out_dir is not None else result.parent
    out_dir.mkdir(parents=True, exist_ok=True)
    stem = result.name[: -len(".h5")] if result.name.endswith(".h5") else result.stem
    paths = []
    with h5py.File(result, "r") as f:
        t = f["time"][()]
        roll = np.degrees(f["vessel/eta"][:, 3])
        unc = np.degrees(f["vessel_uncoupled/eta"][:, 3]) if "vessel_uncoupled" in f else None
        tau = f["vessel/tau_tanks"][()] if "vessel/tau_tanks" in f else None
        it = f["coupling/iterations"][()] if "coupling/iterations" in f else None
        coupled = bool(f["coupling"].attrs.get("coupled", True))
        fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
        axes[0].plot(*envelope(t, roll), lw=0.8, label="coupled" if coupled else "uncoupled")
        if unc is not None:
            axes[0].plot(*envelope(t, unc), lw=0.8, ls="--", label="uncoupled (liquids frozen)")
        axes[0].legend(fontsize=8, loc=HISTORY_LEGEND)
        axes[0].set(ylabel="roll φ [deg]", title=f"{stem}: ship-tank run")
        if tau is not None:
            axes[1].plot(*envelope(t, tau[:, 3] / 1e6), lw=0.8, label="roll moment [MN m]")
            axes[1].plot(*envelope(t, tau[:, 1] / 1e6), lw=0.8, label="sway force [MN]")
            axes[1].legend(fontsize=8, loc=HISTORY_LEGEND)
        axes[1].set(ylabel="tank loads on the ship")
        if it is not None:
            axes[2].plot(*envelope(t, it), lw=0.6)
        axes[2].set(xlabel="t [s]", ylabel="iterations / step")
        for ax in axes:
            ax.grid(alpha=0.3)
        paths.append(_save(fig, out_dir / f"{stem}_coupling.png"))
        for name, g in f.get("tanks", {}).items():
            pe = g["probe_elevation"][()] if "probe_elevation" in g else np.zeros((len(t), 0))
            wp = g["wall_probe_pressure"][()] if "wall_probe_pressure" in g else None
            if pe.shape[1] == 0 and wp is None:
                continue
            rho = float(g.attrs.get("density_kg_m3", 1000.0))
            fig, ax = plt.subplots(figsize=(9, 3.5))
            for j, (x, y) in enumerate(g["probe_xy"][()]):
                ax.plot(*envelope(t, rho * G * pe[:, j] / 1e3), lw=0.8,
                        label=f"free surface ({x:g}, {y:g}) m")  # fmt: skip
            if wp is not None:
                for j, (x, y, z) in enumerate(g["wall_probe_xyz"][()]):
                    ax.plot(*envelope(t, wp[:, j] / 1e3), lw=0.8,
                            label=f"wall ({x:g}, {y:g}, {z:g}) m")  # fmt: skip
            ax.set(xlabel="t [s]", ylabel="dynamic pressure [kPa]",
                   title=f"{stem}: tank {name!r}, pressure at the probes")  # fmt: skip
            ax.legend(fontsize=8, loc=HISTORY_LEGEND)
            ax.grid(alpha=0.3)
            paths.append(_save(fig, out_dir / f"{stem}_{name}_pressure.png"))
    return paths
