"""DP plots (PNG, Agg): position footprint (x–y) and heading, thrust use against the limits.
Input: the histories of :func:`slosh_cli.runs.ship.simulate_dp` (a dict of
arrays)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from slosh_cli.plots.output import HISTORY_LEGEND, envelope, save


def plot_dp(histories: dict, folder: str | Path, *, label: str = "", others=None) -> list[Path]:
    """Write ``dp_footprint.png`` (north–east track of CO, heading against time) and
    ``dp_thrust.png`` (each unit's thrust and the commanded/delivered τ against their limits)
    into ``folder``; ``others``: {label: histories} overlaid on the footprint (e.g. thrusters
    off). Returns the paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    runs = {label or "DP": histories, **(others or {})}
    files = []

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 5))
    for name, H in runs.items():
        e = H["eta"]
        a1.plot(e[:, 1], e[:, 0], lw=0.7, label=name)
        a2.plot(*envelope(H["time"], np.degrees(e[:, 5])), lw=0.7, label=name)
    sp = histories.get("setpoint")
    if sp is not None:
        a1.plot(sp[1], sp[0], "k+", ms=12, label="set-point")
    a1.set_xlabel("east y [m]")
    a1.set_ylabel("north x [m]")
    a1.set_aspect("equal", "datalim")
    a1.set_title("position footprint (CO)")
    a1.legend(fontsize=8, loc=HISTORY_LEGEND)
    a2.set_xlabel("time [s]")
    a2.set_ylabel("heading ψ [deg]")
    a2.set_title("heading")
    files.append(save(fig, folder / "dp_footprint.png"))

    if "tau_command" in histories:
        t = histories["time"]
        fig, axes = plt.subplots(2, 1, figsize=(12, 8), sharex=True)
        lim = histories.get("unit_limits")
        names = histories.get("unit_names", [])
        th = histories["thrust"]
        for i in range(th.shape[1]):
            use = np.abs(th[:, i]) / lim[i] if lim is not None else th[:, i]
            axes[0].plot(*envelope(t, use), lw=0.6, label=names[i] if i < len(names) else str(i))
        axes[0].axhline(1.0, color="k", ls="--", lw=0.8)
        axes[0].set_ylabel("|thrust| / limit [-]")
        axes[0].legend(fontsize=8, ncol=4, loc=HISTORY_LEGEND)
        axes[0].set_title("thrust use")
        al = histories.get("axis_limits", np.ones(3))
        for j, n in enumerate(("X", "Y", "N")):
            for key, what in (("tau_command", "commanded"), ("tau_delivered", "delivered")):
                axes[1].plot(*envelope(t, histories[key][:, j] / al[j]), lw=0.5,
                             label=f"{n} {what}")  # fmt: skip
        axes[1].axhline(1.0, color="k", ls="--", lw=0.8)
        axes[1].axhline(-1.0, color="k", ls="--", lw=0.8)
        axes[1].set_ylabel("τ / axis capacity [-]")
        axes[1].set_xlabel("time [s]")
        axes[1].legend(fontsize=8, ncol=3, loc=HISTORY_LEGEND)
        files.append(save(fig, folder / "dp_thrust.png"))
    return files
