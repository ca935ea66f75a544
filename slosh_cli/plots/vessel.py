"""PNG plots of a ship-only or DP result file (drawn from the HDF5 file alone; Agg backend).

* ``<stem>_motions.png`` — the six responses against time in the layout of the paper's
  Figs. 5–6 (3 × 2 panels: surge, sway, heave on the left in m; roll, pitch, yaw on the right in
  degrees), the low-frequency part dashed where the file has it;
* ``<stem>_motion_spectra.png`` — Welch spectra of heave [m² s/rad], roll and pitch
  [deg² s/rad] against ω [rad/s], with the case's wave spectrum S(ω) [m² s/rad] (and the Welch
  spectrum of the realised wave elevation at CO) on a twin axis;
* DP runs: ``<stem>_dp_footprint.png`` and ``<stem>_dp_thrust.png`` from
  :func:`slosh_cli.plots.dp.plot_dp`.
"""

from __future__ import annotations

import json
import math
import shutil
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from slosh_cli.environment.spectra import jonswap, pierson_moskowitz
from slosh_cli.io.reading import read_ship_result
from slosh_cli.plots.dp import plot_dp
from slosh_cli.plots.output import HISTORY_LEGEND, envelope, save

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
SYMBOLS = ("x", "y", "z", "φ", "θ", "ψ")


def _stem(result: Path) -> str:
    return result.name[: -len(".h5")] if result.name.endswith(".h5") else result.stem


def _save(fig, path: Path) -> Path:
    return save(fig, path, dpi=110)


def plot_motions(t, eta, path, *, eta_lf=None, title: str = "") -> Path:
    """The six responses η(t) (NED; m and rad, drawn in m and degrees), 3 × 2 panels:
    translations on the left, rotations on the right. ``eta_lf`` (optional): LF part, dashed."""
    fig, axes = plt.subplots(3, 2, figsize=(11, 8), sharex=True)
    for j in range(6):
        ax = axes[j % 3, j // 3]
        scale, unit = (1.0, "m") if j < 3 else (180.0 / math.pi, "deg")
        ax.plot(*envelope(t, scale * eta[:, j]), lw=0.7, label="total")
        if eta_lf is not None:
            ax.plot(*envelope(t, scale * eta_lf[:, j]), "--", lw=0.7, label="LF")
        ax.set_ylabel(f"{DOFS[j]} {SYMBOLS[j]} [{unit}]")
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    if eta_lf is not None:
        axes[0, 0].legend(fontsize=8, loc=HISTORY_LEGEND)
    fig.suptitle(title or "vessel motions (CO, NED)")
    return _save(fig, Path(path))


def welch_omega(t, y, nperseg: int | None = None):
    """One-sided Welch spectrum of ``y`` sampled at ``t`` (uniform) as (ω [rad/s],
    S(ω) [units² s/rad]); S(ω) = S(f)/(2π), so that ∫ S dω is the variance of ``y``.

    Welch (1967): segments of ``nperseg`` samples (default the largest power of two ≤ n/2,
    at least 16), half overlapping, each with its mean removed and a periodic Hann window,
    their periodograms averaged — ``scipy.signal.welch``'s defaults, computed by matplotlib's
    ``mlab.psd`` (the same to round-off, tests/plots/test_vessel.py): a plot then needs no
    ``scipy.signal``, whose import is ≈ 2 s of every ``slosh plot`` of a ship."""
    from matplotlib import mlab

    y = np.asarray(y, float)
    n = y.size
    dt = float(t[1] - t[0])
    if nperseg is None:
        nperseg = 2 ** int(math.log2(max(n // 2, 16)))
    nperseg = min(nperseg, n)
    window = 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(nperseg) / nperseg)
    s, f = mlab.psd(
        y, NFFT=nperseg, Fs=1.0 / dt, detrend="mean", window=window,
        noverlap=nperseg // 2, sides="onesided", scale_by_freq=True,
    )  # fmt: skip
    return 2 * math.pi * f, s / (2 * math.pi)


def wave_spectrum(waves: dict | None, omega):
    """The target wave spectrum S(ω) [m² s/rad] of a case's ``environment.waves`` values
    (resolved JSON), or None (calm water, regular or tabulated waves)."""

    if not waves:
        return None
    kind = waves.get("spectrum")
    if kind == "jonswap":
        return jonswap(omega, waves["hs"], waves["tp"], waves.get("gamma"))
    if kind in ("pm", "ittc"):
        return pierson_moskowitz(omega, waves["hs"], waves["tp"])
    return None


def plot_motion_spectra(t, eta, path, *, waves: dict | None = None, wave_elevation=None,
                        title: str = "") -> Path:  # fmt: skip
    """Welch spectra of heave, roll and pitch (NED η; roll/pitch in degrees) against ω, with the
    wave spectrum S(ω) of ``waves`` (the case's ``environment.waves`` values) and the Welch
    spectrum of ``wave_elevation`` [m] on a twin axis."""
    fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    w_max = 2.5
    for ax, j in zip(axes, (2, 3, 4), strict=True):
        scale, unit = (1.0, "m") if j < 3 else (180.0 / math.pi, "deg")
        w, s = welch_omega(t, scale * eta[:, j])
        sel = w <= w_max
        ax.plot(w[sel], s[sel], lw=1.0, color="C0", label=f"{DOFS[j]}")
        ax.set_ylabel(f"S_{SYMBOLS[j]}(ω) [{unit}² s/rad]", color="C0")
        ax.grid(alpha=0.3)
        tw = ax.twinx()
        ws = np.linspace(0.05, w_max, 400)
        S = wave_spectrum(waves, ws)
        drawn = False
        if S is not None:
            tw.plot(ws, S, color="C3", lw=1.0, label="wave S(ω)")
            drawn = True
        if wave_elevation is not None and np.any(wave_elevation):
            we, se = welch_omega(t, wave_elevation)
            m = we <= w_max
            tw.plot(we[m], se[m], color="C3", lw=0.7, ls=":", label="wave at CO (Welch)")
            drawn = True
        if drawn:
            tw.set_ylabel("S(ω) [m² s/rad]", color="C3")
            lines = ax.get_lines() + tw.get_lines()
            ax.legend(lines, [ln.get_label() for ln in lines], fontsize=8, loc=HISTORY_LEGEND)
        else:
            tw.set_yticks([])
            ax.legend(fontsize=8, loc=HISTORY_LEGEND)
            ax.set_title("calm water" if j == 2 else "", fontsize=9)
    axes[-1].set_xlabel("ω [rad/s]")
    axes[-1].set_xlim(0.0, w_max)
    fig.suptitle(title or "motion spectra (Welch) and wave spectrum")
    return _save(fig, Path(path))


def _case_waves(attrs: dict) -> dict | None:
    try:
        env = json.loads(attrs["resolved_case"])["values"].get("environment") or {}
    except (KeyError, ValueError, TypeError):
        return None
    return env.get("waves")


#: the vessel and environment histories the plots draw (the others are not read)
PLOTTED = ("vessel/eta", "vessel/eta_lf", "environment/wave_elevation")


def plot_vessel_result(result, out_dir=None) -> list[Path]:
    """Draw the plots of a ship-only or DP result file (module docstring) into ``out_dir``
    (default: the file's folder). Returns the PNG paths."""

    result = Path(result)
    out_dir = Path(out_dir) if out_dir is not None else result.parent
    out_dir.mkdir(parents=True, exist_ok=True)
    stem = _stem(result)
    r = read_ship_result(result, only=PLOTTED)
    t, v = r["time"], r["vessel"]
    status = r["attrs"].get("status", "?")
    note = "" if status == "complete" else f" ({status})"
    files = []
    if "eta" in v and t.size >= 2:
        files.append(plot_motions(t, v["eta"], out_dir / f"{stem}_motions.png",
                                  eta_lf=v.get("eta_lf"),
                                  title=f"{stem}: vessel motions (CO, NED){note}"))  # fmt: skip
        if t.size >= 16:
            files.append(
                plot_motion_spectra(
                    t,
                    v["eta"],
                    out_dir / f"{stem}_motion_spectra.png",
                    waves=_case_waves(r["attrs"]),
                    wave_elevation=r["environment"].get("wave_elevation"),
                    title=f"{stem}: motion spectra (Welch) and wave spectrum{note}",
                )  # fmt: skip
            )
    if "thrusters" in r:
        with tempfile.TemporaryDirectory(dir=out_dir) as tmp:
            for p in plot_dp(r["thrusters"], tmp, label="DP"):
                dest = out_dir / f"{stem}_{p.name}"
                shutil.move(str(p), dest)
                files.append(dest)
    return files
