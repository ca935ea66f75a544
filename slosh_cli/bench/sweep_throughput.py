"""Sweep speed benchmark (``make bench`` group ``sweep``): 8 short coupled cases — the paper's
baseline ship–tank system (``cases/supply80_coupled_tank.yaml``) over ``duration`` s with a
coarser tank mesh (1.5 m) and Hs = 1, 1.5, …, 4.5 m (``--set environment.waves.hs=1:4.5:0.5``)
— measured in one run, each figure a fresh process as a user starts it:

* the 8 cases run one after the other in one process (``runner.run``, no sweep machinery):
  the reference time;
* ``slosh sweep`` with 1 worker and with 2 workers (``--no-plots``), wall time of the command;
  and with 1 worker held to one processor (its CPU affinity, as ``taskset -c 0`` sets it): a
  worker on one core runs each case's march and outputs on one thread, as each of 2 workers on
  2 cores does, while a lone worker on 2 cores pipelines them on two threads
  (``sweep.execution._pipelines``);
* the speed-ups (:data:`REPEATS` rounds in turn, the median and each round's): 2 workers over
  1 worker on one core — what a second core adds to the sweep, the figure issue 25 asks ≥ 1.8 of
  (it was measured when a lone worker also ran on one thread) — and 2 workers over 1 worker on
  both cores (bounded by 2 / 1.7: one pipelined case keeps ≈ 1.7 cores busy); the sweep
  machinery's
  overhead per case, (1-worker sweep − reference) / 8 (target < 0.5 s): the validation and
  checks of every case, the worker server's start, the kernel warm-up, the dispatch, the
  statistics and the summary;
* the same two speed-ups from each sweep's best time over the rounds (its least disturbed run,
  the figure ``timeit`` takes): on a shared host whose speed drifts over seconds, a round whose
  two sweeps fell in different phases gives a ratio that says more about the host than the
  sweep (rounds of one run of the bench on 2026-12-25: 1.46–1.99);
* that the two sweeps' results agree (``slosh compare``);
* what the machine gives at the time: the load average before and after, and the speed-up of
  a pure-Python loop on 2 processes against 1 (the same 8 pieces of work): the speed-up a
  sweep can reach at best while other work shares the cores.

``python -m slosh_cli.bench.sweep_throughput [duration]``.

:func:`bench_paper_sweep` (group ``sweep-paper``): the throughput of the paper's Hs × direction
sweep at full size — the baseline case at its default mesh, 1 hour each, Hs = 1, 2, …, 5 m ×
mean wave direction 0°, 30°, …, 180° (35 cases) — as ``slosh sweep --workers 2``: wall time
and cases per hour (the tank set-up cached on disk once, then read by every case).
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

from slosh_cli.runs import run
from slosh_cli.sweep.execution import _case_of, make_task, shortened
from slosh_cli.sweep.spec import build_cases, make_spec, parse_set

CASE = Path(__file__).resolve().parents[2] / "cases" / "supply80_coupled_tank.yaml"
AXIS = "environment.waves.hs=1:4.5:0.5"
N_CASES = 8
#: rounds of sweeps (1 worker, 2 workers, 1 worker on one processor) run in turn; the median
#: round's figures are printed, and each sweep's best
REPEATS = 5


def _write_case(folder: Path, duration: float) -> Path:
    data = yaml.safe_load(CASE.read_text())
    data["name"] = "bench-sweep"
    data["simulation"]["duration"] = duration
    data["tanks"][0]["mesh"] = {"size": 1.5}
    data.setdefault("outputs", {})["plots"] = False
    p = folder / "bench_sweep.yaml"
    p.write_text(yaml.safe_dump(data, sort_keys=False))
    return p


def _sequential(case: str, out: str) -> None:
    """The reference: the sweep's cases one after the other in this process."""

    cases = build_cases(case, make_spec([parse_set(AXIS)]), check=False)
    for c in cases:
        run(c.case, Path(out) / f"{c.hash}.h5")


def _spin(n: int) -> int:
    s = 0
    for i in range(n):
        s += i * i
    return s


def machine_speedup(n: int = 3_000_000) -> float:
    """Wall time of 8 pure-Python loops on 1 process over that on 2 (a fork pool): the parallel
    speed-up the machine gives at the moment (2 on an idle 2-core machine)."""
    import multiprocessing as mp

    times = []
    for w in (1, 2):
        t0 = time.perf_counter()
        with mp.get_context("fork").Pool(w) as pool:
            pool.map(_spin, [n] * N_CASES)
        times.append(time.perf_counter() - t0)
    return times[0] / times[1]


def _timed(cmd: list[str], cpu: int | None = None) -> float:
    """Wall time [s] of ``cmd``; ``cpu``: the one processor it (and every process it starts)
    may run on."""
    pin = None if cpu is None else (lambda: os.sched_setaffinity(0, {cpu}))
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True, preexec_fn=pin)
    dt = time.perf_counter() - t0
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({r.returncode}): {r.stderr[-2000:]}")
    return dt


def bench_sweep(duration: float = 400.0, repeats: int = REPEATS) -> dict:
    """Run the benchmark, print the figures and return them."""
    slosh = str(Path(sys.executable).with_name("slosh"))
    load0 = os.getloadavg()
    spin0 = machine_speedup()
    with tempfile.TemporaryDirectory(prefix="slosh-bench-sweep-") as tmp:
        tmp = Path(tmp)
        case = _write_case(tmp, duration)
        (tmp / "seq").mkdir()
        # compile (or load) the kernel once, untimed

        first = build_cases(case, make_spec([parse_set(AXIS)]), check=False)[0]
        run(_case_of(shortened(make_task(first, tmp, ""))), tmp / "warm.h5")
        t_seq = _timed(
            [
                sys.executable,
                "-m",
                "slosh_cli.bench.sweep_throughput",
                "--sequential",
                str(case),
                str(tmp / "seq"),
            ]
        )
        base = [slosh, "sweep", str(case), "--set", AXIS, "--no-plots", "-q"]
        cpu = min(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None
        rounds = []  # (1 worker, 2 workers, 1 worker on one core), REPEATS times in turn
        for i in range(repeats):
            one = _timed([*base, "-o", str(tmp / f"w1-{i}"), "--workers", "1"])
            two = _timed([*base, "-o", str(tmp / f"w2-{i}"), "--workers", "2"])
            core = (_timed([*base, "-o", str(tmp / f"c1-{i}"), "--workers", "1"], cpu)
                    if cpu is not None else float("nan"))  # fmt: skip
            rounds.append((one, two, core))
        ratios = [a / b for a, b, _ in rounds]
        per_core = [c / b for _, b, c in rounds]
        k = int(np.argsort(ratios)[len(ratios) // 2])  # the round of the median ratio
        t1, t2, _ = rounds[k]
        kc = int(np.argsort(per_core)[len(per_core) // 2])
        best = np.nanmin(np.array(rounds), axis=0)  # each sweep's least disturbed run
        same = subprocess.run(
            [slosh, "compare", str(tmp / "w2-0"), str(tmp / "w1-0")],
            capture_output=True,
            text=True,
        )
    spin1 = machine_speedup()
    load1 = os.getloadavg()
    res = {
        "load_before": load0,
        "load_after": load1,
        "machine_speedup": (spin0, spin1),
        "sequential_s": t_seq,
        "workers1_s": t1,
        "workers2_s": t2,
        "speedup": t1 / t2,
        "speedups": ratios,
        "workers1_one_core_s": rounds[kc][2],
        "speedup_over_one_core": per_core[kc],
        "speedups_over_one_core": per_core,
        "best_s": tuple(best),
        "best_speedup_over_one_core": best[2] / best[1],
        "best_speedup": best[0] / best[1],
        "overhead_per_case_s": (t1 - t_seq) / N_CASES,
        "identical": same.returncode == 0,
    }
    print(
        f"sweep: {N_CASES} coupled cases (supply80 + 50x12x8 m tank, mesh 1.5 m, {duration:g} s"
        f" at dt 0.02 s), Hs = 1 ... 4.5 m"
    )
    print(
        f"  the cases one after the other in one process: {t_seq:.1f} s "
        f"({t_seq / N_CASES:.2f} s per case, process start included)"
    )
    print(f"  slosh sweep --workers 1: {t1:.1f} s; --workers 2: {t2:.1f} s (the median pair)")
    print(f"  slosh sweep --workers 1 held to one processor: {rounds[kc][2]:.1f} s (the median "
          "round's)")  # fmt: skip
    print(f"  speed-up of 2 workers over 1 worker on one core: {per_core[kc]:.2f}x (target "
          f">= 1.8; each round: {', '.join(f'{r:.2f}' for r in per_core)}); "
          f"{per_core[kc] / max(spin0, spin1):.0%} of the machine's best (the pure-Python loop "
          "below)")  # fmt: skip
    print(f"  speed-up of 2 workers over 1 worker on both cores (its cases pipelined on two "
          f"threads; at most 2 / 1.7): {res['speedup']:.2f}x (each round: "
          f"{', '.join(f'{r:.2f}' for r in ratios)})")  # fmt: skip
    print(f"  the best of the {len(rounds)} rounds (each sweep's least disturbed run, as timeit "
          f"takes it): --workers 1 {best[0]:.1f} s, --workers 2 {best[1]:.1f} s, --workers 1 on "
          f"one processor {best[2]:.1f} s; speed-up over one core {best[2] / best[1]:.2f}x, over "
          f"both cores {best[0] / best[1]:.2f}x")  # fmt: skip
    print(
        f"  sweep machinery overhead per case: {res['overhead_per_case_s']:.2f} s (target < 0.5 s)"
    )
    print(f"  1- and 2-worker results identical (slosh compare): {res['identical']}")
    print(
        f"  machine: {os.cpu_count()} cores, load average (1, 5, 15 min) "
        f"{' '.join(f'{x:.2f}' for x in load0)} before, "
        f"{' '.join(f'{x:.2f}' for x in load1)} after; a pure-Python loop runs "
        f"{spin0:.2f}x / {spin1:.2f}x faster on 2 processes than on 1 (before / after): "
        "the best speed-up available at the time"
    )
    return res


PAPER_AXES = ("environment.waves.hs=1:5:1", "environment.waves.direction_deg=0:180:30")


def bench_paper_sweep(hours: float = 1.0, workers: int = 2) -> dict:
    """Run the 5 × 7 sweep once (a fresh cache folder, the kernel compiled beforehand), print
    and return its wall time and cases per hour."""
    slosh = str(Path(sys.executable).with_name("slosh"))
    load0 = os.getloadavg()
    with tempfile.TemporaryDirectory(prefix="slosh-bench-paper-") as tmp:
        tmp = Path(tmp)
        data = yaml.safe_load(CASE.read_text())
        data["name"] = "bench-paper-sweep"
        data["simulation"]["duration"] = 3600.0 * hours
        data.setdefault("outputs", {})["plots"] = False
        case = tmp / "paper_sweep.yaml"
        case.write_text(yaml.safe_dump(data, sort_keys=False))
        env = {"OPENBLAS_NUM_THREADS": "1", **os.environ, "SLOSH_CACHE_DIR": str(tmp / "cache")}
        cmd = [slosh, "sweep", str(case), "--no-plots", "-q", "-o", str(tmp / "out")]
        for axis in PAPER_AXES:
            cmd += ["--set", axis]
        t0 = time.perf_counter()
        done = subprocess.run([*cmd, "--workers", str(workers)], env=env, capture_output=True,
                              text=True)  # fmt: skip
        wall = time.perf_counter() - t0
        n = len(list((tmp / "out" / "cases").glob("*.h5")))
    if done.returncode != 0:
        raise RuntimeError(f"the sweep failed:\n{done.stderr[-2000:]}")
    res = {"wall_s": wall, "cases": n, "cases_per_hour": 3600.0 * n / wall,
           "load_before": load0, "load_after": os.getloadavg()}  # fmt: skip
    print(
        f"sweep-paper: {n} coupled cases (supply80 + 50x12x8 m tank, default mesh, {hours:g} h "
        f"each at dt 0.02 s: Hs 1..5 m x direction 0..180 deg) on {workers} workers"
    )
    print(
        f"  wall time {wall:.0f} s -> {res['cases_per_hour']:.0f} cases per hour "
        f"({wall / max(n, 1):.1f} s per case); load average {load0[0]:.2f} before, "
        f"{res['load_after'][0]:.2f} after"
    )
    return res


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--sequential":
        _sequential(sys.argv[2], sys.argv[3])
    else:
        bench_sweep(*(float(a) for a in sys.argv[1:2]))
