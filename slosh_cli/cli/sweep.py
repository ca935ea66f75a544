"""``slosh sweep CASE.yaml``: many runs of one case over swept keys and realisations
(:mod:`slosh_cli.sweep`; docs/sweep.md).

The axes come from ``--set KEY=start:stop:step`` / ``--set KEY=v1,v2,...`` (repeatable; a
cartesian product, or element by element with ``--zip``) and/or a sweep file (``--file``, or
the positional file itself when it has ``axes:``); ``--seeds N`` runs N realisations of each
point. Every case is validated before anything runs (exit 2 naming each invalid combination).
The cases run on ``--workers`` local processes (default: the cores) or on a Dask cluster
(``--scheduler``, reached within ``--scheduler-timeout`` seconds before the folder is touched:
exit 2 otherwise, nothing written); the folder gets one result per case (``cases/<hash>.h5``),
``summary.h5``,
``summary.csv`` (``points.csv`` with seeds) and the plots against each swept key. A re-run skips
the finished cases. Exit 1 when a case failed (the others are run and kept), 130 / 143 when
interrupted (the finished cases and the summary are kept).
"""

from __future__ import annotations

import sys
from collections import Counter
from pathlib import Path

import typer
from rich.console import Console

from slosh_cli.cli import app
from slosh_cli.cli.options import parse_headings
from slosh_cli.errors import SloshInputError, SloshRunError
from slosh_cli.layout import SWEEP_POINTS_CSV as POINTS_CSV
from slosh_cli.layout import SWEEP_SUMMARY_CSV as SUMMARY_CSV
from slosh_cli.layout import SWEEP_SUMMARY_H5 as SUMMARY_H5
from slosh_cli.sweep import plan_sweep
from slosh_cli.sweep.execution import parse_scheduler, run_sweep
from slosh_cli.sweep.summary import warnings_report
from slosh_cli.workers import cores, prestart


def _progress(enabled: bool, total: int):
    if not enabled or total == 0:
        return None, None
    from rich.progress import (
        BarColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    bar = Progress(
        TextColumn("[bold]sweep"),
        BarColumn(),
        TextColumn("{task.completed}/{task.total} cases"),
        TextColumn("{task.fields[failed]} failed"),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        console=Console(stderr=True),
        transient=True,
    )
    task = bar.add_task("cases", total=total, failed=0)
    state = {"failed": 0}

    def cb(done: int, n: int, rec: dict) -> None:
        if rec["status"] != "complete":
            state["failed"] += 1
        bar.update(task, completed=done, total=n, failed=state["failed"])

    return bar, cb


@app.command()
def sweep(
    case: Path = typer.Argument(
        ..., help="case file (YAML), or a sweep file (with 'axes:' and 'case:')"
    ),
    set_: list[str] = typer.Option(
        [],
        "--set",
        "-s",
        help="KEY=start:stop:step or KEY=v1,v2,... (dotted case key, list "
        "indices: tanks.0.fill); repeat for more axes",
    ),
    sweep_file: Path | None = typer.Option(
        None, "--file", "-f", help="sweep file (YAML) listing the axes"
    ),
    zip_: bool = typer.Option(
        False, "--zip", help="combine the axes element by element (default: cartesian product)"
    ),
    seeds: int | None = typer.Option(
        None, "--seeds", min=1, help="realisations of each point (simulation.seed varied)"
    ),
    output_dir: Path | None = typer.Option(
        None, "--output-dir", "-o", help="sweep folder (default outputs/<case name>-sweep)"
    ),
    workers: int | None = typer.Option(
        None, "--workers", "-j", min=1, help="local worker processes (default: the cores)"
    ),
    scheduler: str | None = typer.Option(
        None, "--scheduler", help="run on the Dask cluster of this scheduler (tcp://host:8786)"
    ),
    scheduler_timeout: float = typer.Option(
        10.0,
        "--scheduler-timeout",
        min=0.1,
        max=3600.0,
        help="seconds to reach the --scheduler before giving up (exit 2, nothing written)",
    ),
    rao: bool = typer.Option(
        False, "--rao", help="run 'slosh rao' for every case instead of a time-domain run"
    ),
    n_omega: int = typer.Option(
        200, "--n-omega", min=2, max=20000, help="--rao: frequencies per case"
    ),
    headings: str | None = typer.Option(
        None, "--headings", help="--rao: extra wave directions [deg from the bow], e.g. 0,45,90"
    ),
    plots: bool = typer.Option(True, "--plots/--no-plots", help="plots against each swept key"),
    dry_run: bool = typer.Option(
        False, "--dry-run", help="validate and list the cases, run nothing"
    ),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="no progress bar or messages"),
) -> None:
    """Sweep a case over the values of some of its keys (cartesian product or --zip) and over
    realisations of its random sea (--seeds): every case validated first, run on local worker
    processes or a Dask cluster, one HDF5 file per case, a summary (HDF5, CSV) with the maximum,
    significant (4σ), RMS and most probable 3-hour maximum of every response, plots; a re-run
    skips the finished cases."""

    console = Console(stderr=True, quiet=quiet)
    heads = parse_headings(headings)
    if scheduler is not None:
        parse_scheduler(scheduler)  # the address's format: exit 2 before anything else
    if scheduler is None and not dry_run:
        prestart()  # if `slosh` did not start it: it imports while the cases are validated
    plan = plan_sweep(case, set_, sweep_file=sweep_file, zip_=zip_, seeds=seeds)
    base, spec, cases = plan.base, plan.spec, plan.cases
    if rao:
        bad = [c for c in cases if c.case.vessel is None]
        if bad:
            raise SloshInputError(f"--rao needs a vessel; the case {base} has none")
    name = cases[0].case.name if cases else "case"
    folder = output_dir if output_dir is not None else Path("outputs") / f"{name}-sweep"
    n_points = len(spec.points())
    warn = Counter(w for c in cases for w in c.warnings)
    for w, k in warn.items():
        print(f"warning ({k} of {len(cases)} case(s)): {w}", file=sys.stderr)
    if dry_run:
        from rich.table import Table

        t = Table(title=f"{len(cases)} case(s) of {base}")
        for col in ("hash", "point", "seed", *(a.key for a in spec.axes)):
            t.add_column(col)
        for c in cases:
            t.add_row(c.hash, str(c.point), str(c.seed), *(c.labels[a.key] for a in spec.axes))
        Console(file=sys.stdout).print(t)
        return

    state: dict = {}

    def on_plan(n_run: int, n_skip: int) -> None:
        n_cores = cores()
        n_local = min(workers or n_cores, max(n_run, 1))
        where = f"the Dask cluster at {scheduler}" if scheduler else f"{n_local} local worker(s)"
        if not scheduler and n_local > n_cores:
            print(f"warning: {n_local} local workers on {n_cores} processor(s): they share them, "
                  f"so each case takes longer and the sweep runs no faster than on {n_cores}, "
                  "while each worker holds its case in memory at once (--workers, default: "
                  "the processors)", file=sys.stderr)  # fmt: skip
        console.print(
            f"{len(cases)} case(s) ({n_points} point(s) x {spec.seeds} seed(s)): "
            f"{n_skip} finished before, {n_run} to run on {where}"
        )
        b, c = _progress(not quiet and sys.stderr.isatty(), n_run)
        state["bar"], state["cb"] = b, c
        if b is not None:
            b.start()

    def progress(done: int, n: int, rec: dict) -> None:
        if state.get("cb") is not None:
            state["cb"](done, n, rec)
        if rec["status"] != "complete":
            console.print(f"case {rec['hash']} {rec['status']}: {rec['error']}")

    rao_opts = {"n_omega": n_omega, "headings_deg": heads} if rao else None
    try:
        res = run_sweep(
            cases,
            folder,
            spec,
            base,
            workers=workers,
            scheduler=scheduler,
            rao=rao_opts,
            progress=progress,
            on_plan=on_plan,
            scheduler_timeout=scheduler_timeout,
        )
    finally:
        if state.get("bar") is not None:
            state["bar"].stop()
    folder = res["folder"]
    if plots:
        # deferred: matplotlib loads only when plots are drawn
        from slosh_cli.plots.sweep import plot_sweep

        for p in plot_sweep(folder / "summary.h5", folder):
            console.print(f"wrote {p}")

    for n in (SUMMARY_H5, SUMMARY_CSV) + ((POINTS_CSV,) if spec.seeds > 1 else ()):
        console.print(f"wrote {folder / n}")
    s = res["summary"]
    report = warnings_report(s)
    if report:
        print(f"warning: {report}", file=sys.stderr)
    bad = [
        (h, e)
        for h, st, e in zip(s["hash"], s["status"], s["error"], strict=True)
        if st != "complete"
    ]
    if bad:
        seen = dict(bad)
        lines = "\n".join(f"  {h}: {e}" for h, e in list(seen.items())[:10])
        more = f"\n  ... and {len(seen) - 10} more" if len(seen) > 10 else ""
        typer.echo(str(folder))
        raise SloshRunError(
            f"{len(seen)} of {len(set(s['hash']))} case(s) did not complete "
            f"(summary.csv lists them with their values):\n{lines}{more}"
        )
    typer.echo(str(folder))
