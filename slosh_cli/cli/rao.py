"""``slosh rao CASE.yaml``: coupled ship–tank analysis in the frequency domain
(:func:`slosh_cli.runs.frequency.rao_case`)."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import typer
from rich.console import Console
from rich.table import Table

from slosh_cli.cli import app
from slosh_cli.cli.options import parse_headings
from slosh_cli.config import load_case
from slosh_cli.errors import SloshInputError
from slosh_cli.io.rao import export_rao, write_rao
from slosh_cli.runs.frequency import STAT_KEYS, rao_case, rao_summary, summary_statistics

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def _hours(seconds: float) -> str:
    return f"{seconds / 3600:g} h" if seconds >= 3600 else f"{seconds:g} s"


def print_statistics(console, st: dict) -> None:
    """The sea-state statistics (:func:`summary_statistics`) as two tables: the ship's six
    motions (coupled and frozen) and every tank output, in the conventions of
    docs/coupling.md §7.1 (2σ single and 4σ double amplitudes, MPM with its duration)."""
    if not st:
        return
    T = _hours(st["duration_s"])
    heads = ("σ", "signif. ampl. 2σ", "double ampl. 4σ", "T_z (s)", f"MPM {T}", "MPM 3 h")
    t = Table(title="case sea state, ship (Rayleigh; ITTC / DNV-RP-C205 conventions)")
    for col in ("DOF", "kind", *heads, "unit"):
        t.add_column(col)
    for i, d in enumerate(DOFS):
        for kind in ("coupled", "frozen"):
            v = st[kind][d]
            t.add_row(d, kind, *(f"{v[k]:.4g}" for k in STAT_KEYS), "deg" if i >= 3 else "m")
    console.print(t)
    if st.get("tanks"):
        t = Table(title="case sea state, tanks (…_max: the largest amplitude over the points at "
                        "each frequency, a bound)")  # fmt: skip
        for col in ("tank", "output", "#", *heads, "unit"):
            t.add_column(col)
        for name, outs in st["tanks"].items():
            for o, v in outs.items():
                if o == "load_on_vessel":
                    continue
                for j in range(len(v["rms"])):
                    t.add_row(name, o, str(j), *(f"{v[k][j]:.4g}" for k in STAT_KEYS), v["unit"])
        console.print(t)
    frac = st.get("spectrum_fraction")
    if frac is not None:
        lo, hi = st["omega_range"]
        console.print(f"moments over {lo:.3g} to {hi:.3g} rad/s: {100 * frac:.1f} % of the "
                      "sea's m0")  # fmt: skip


@app.command()
def rao(
    case: Path = typer.Argument(..., help="case file (YAML) with a vessel (and tanks)"),
    output_dir: Path = typer.Option(Path("outputs"), "--output-dir", "-o", help="result folder"),
    omega_min: float | None = typer.Option(None, "--omega-min", help="lowest ω [rad/s]"),
    omega_max: float | None = typer.Option(None, "--omega-max", help="highest ω [rad/s]"),
    n_omega: int = typer.Option(200, "--n", "-n", min=2, max=20000, help="frequencies"),
    headings: str | None = typer.Option(
        None, "--headings", help="extra wave directions [deg from the bow], e.g. 0,45,90"
    ),
    as_json: bool = typer.Option(False, "--json", help="machine-readable output on stdout"),
    wamit: Path | None = typer.Option(
        None, "--wamit", help="also write the RAOs as WAMIT .4 files STEM.4, STEM_frozen.4"
    ),
    csv_dir: Path | None = typer.Option(None, "--csv", help="also write the RAOs as DIR/rao.csv"),
    overwrite: bool = typer.Option(False, "--overwrite", help="replace an existing result"),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="no messages"),
) -> None:
    """Coupled RAOs of the six motions with the tanks and with frozen liquid, the tanks'
    responses per unit wave amplitude (free surface, wall pressure, base shear, overturning
    moment), their frequency-dependent coefficients, the coupled natural frequencies and the
    significant / most probable maximum values in the case's sea state (HDF5 + plots);
    ``--wamit`` / ``--csv`` export the RAOs for other tools."""
    import numpy as np

    cfg = load_case(case)
    out = Path(output_dir) / f"{cfg.name}_rao.h5"
    if out.exists() and not overwrite:
        raise SloshInputError(f"{out} exists; pass --overwrite to replace it")
    extra = parse_headings(headings)
    omega = None
    if omega_min is not None or omega_max is not None:
        for name, v in (("--omega-min", omega_min), ("--omega-max", omega_max)):
            if v is not None and not (math.isfinite(v) and v > 0):
                raise SloshInputError(f"{name}: {v} must be a positive finite frequency [rad/s]")
        lo = omega_min if omega_min is not None else 0.05
        hi = omega_max if omega_max is not None else 3.0
        if lo >= hi:
            raise SloshInputError(f"--omega-min {lo} must be below --omega-max {hi}")
        omega = np.linspace(lo, hi, n_omega)
    base = case.parent
    res = rao_case(cfg, omega=omega, headings_deg=extra, base_dir=base, n_omega=n_omega)
    write_rao(res, out, cfg)
    exported = export_rao(res, wamit=wamit, csv_dir=csv_dir)

    # deferred: matplotlib loads only when plots are drawn
    from slosh_cli.plots import plot_any

    pngs = plot_any(out, out.parent)
    for w in res.warnings:  # the validity of linear sloshing (docs/validation.md)
        print(f"warning: {w}", file=sys.stderr)
    if as_json:
        typer.echo(json.dumps({**rao_summary(res), "warnings": list(res.warnings),
                               "linear_validity": res.validity}, default=float))  # fmt: skip
        return
    # a log or a pipe: wide enough for the statistics' ten columns (a terminal: its own width)
    console = Console(stderr=True, quiet=quiet, width=None if sys.stderr.isatty() else 150)
    if not quiet:
        t = Table(title=f"{cfg.name}: coupled natural frequencies")
        for col in ("ω (rad/s)", "period (s)", "dominant", "ship share"):  # [..] is markup
            t.add_column(col)
        for q in res.natural:
            t.add_row(f"{q['omega']:.4f}", f"{q['period']:.3f}", q["dominant"],
                      f"{q['ship_share']:.2f}")  # fmt: skip
        console.print(t)
        print_statistics(console, summary_statistics(res.statistics))
    for w in res.warnings:  # also with --quiet
        Console(stderr=True).print(f"[yellow]warning:[/yellow] {w}", highlight=False)
    for f in [*pngs, *exported]:
        console.print(f"wrote {f}")
    typer.echo(str(out))
