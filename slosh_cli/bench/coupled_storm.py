"""Coupled ship–tank speed benchmark (``make bench`` group ``coupled``; docs/performance.md).

The paper's baseline system (``cases/supply80_coupled_tank.yaml``: supply80 with the
50 × 12 × 8 m tank half full of oil, default mesh, the baseline sea, wind and current),
Δt = 0.02 s, its standard outputs (every step; the free-surface field and the wall section at
their default 0.5 s stride) written to HDF5. Every run is a fresh process doing what
``slosh run`` does — interpreter, imports, checks, set-up, march, HDF5 — timed from outside, with
the tank set-up cache (:mod:`slosh_cli.tank.cache`) in a folder of the benchmark's own:

1. the set-up cold (empty cache: condensation and the dense eigenproblem) and warm (the model
   read back), from the files' ``/coupling`` attributes;
2. the 3-hour storm with a warm cache, run REPEATS times (the median reported, each run with
   the share of the cores the host took, "steal": the machine is a shared VM): wall time set-up
   included, real-time factor, µs per step, peak memory (RSS) and the file size; the wall time
   of 1 h and 2 h too (linear growth: the march time per simulated hour of each, and its
   spread);
3. the reduced tank model (``tanks[0].modes: REDUCED_MODES``, static residual) on the same 3 h
   storm: its real-time factor and the relative differences from the full model of the peak and
   significant (4σ) roll, slosh height at the probes, base shear and overturning moment;
4. the cost of the coupling: the coupled hour against the uncoupled one
   (``simulation.coupled: false``) and the ship alone.

``python -m slosh_cli.bench.coupled_storm [hours]`` (default 3).
"""

from __future__ import annotations

import gc
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from slosh_cli.bench.memory import peak_rss_mib
from slosh_cli.config import load_case
from slosh_cli.config.schema import Tank, n_steps_of
from slosh_cli.io.summary import statistics
from slosh_cli.runs import run

CASE = Path(__file__).resolve().parents[2] / "cases" / "supply80_coupled_tank.yaml"
#: sloshing modes of the reduced model (of the 472 forced): the 1 % target on the baseline storm
REDUCED_MODES = 20
#: runs of the full 3-hour storm (the median is reported: the machine is a shared VM)
REPEATS = 3


def _child(spec: str) -> None:
    """One run in this (fresh) process: ``spec`` JSON {out, duration, modes, coupled, ship}."""
    import resource

    t0 = time.perf_counter()
    s = json.loads(spec)

    case = load_case(CASE)
    case.simulation.duration = s["duration"]
    case.outputs.plots = False
    case.outputs.uncoupled_reference = False
    if s.get("modes"):
        case.tanks[0].modes = s["modes"]
    if s.get("uncoupled"):
        case.simulation.coupled = False
    if s.get("ship"):
        case.tanks = []
    _kind(case, s.get("kind", "plain"))
    if s.get("no_fields"):  # the free-surface field and wall section: the first and last rows
        case.outputs.field_interval = case.simulation.duration
    marks = []  # (simulated fraction, wall clock [s]) as the march passes each tenth of the run

    def progress(step, n_steps):
        if not marks or step * 10 >= (len(marks)) * n_steps:
            marks.append((step / max(n_steps, 1), time.perf_counter() - t0))

    path = run(case, Path(s["out"]), progress=progress)
    wall = time.perf_counter() - t0
    ru = resource.getrusage(resource.RUSAGE_SELF)
    print(json.dumps({"inner_wall_s": wall, "rss_mib": peak_rss_mib(),
                      "cpu_s": ru.ru_utime + ru.ru_stime, "path": str(path),
                      "marks": marks}))  # fmt: skip
    # the process then ends as the `slosh` executable's does (slosh_cli.cli.run): heap frozen
    gc.freeze()


#: the DP system of the kinds ``dp`` and ``all`` (:mod:`slosh_cli.bench.storm_kinds`)
DP_CASE = CASE.parent / "paper" / "supply80_dp.yaml"
#: the DP tuning of the kinds ``dp`` and ``all`` [rad/s] (surge, sway, yaw; the observer's LF)
DP_BANDWIDTH, DP_LF_BANDWIDTH = (0.02, 0.02, 0.03), 0.03
#: the two tanks the kind ``tanks3`` adds: an upright cylinder and a closed full box
MORE_TANKS = (
    {"name": "cylinder", "geometry": {"type": "cylinder", "radius": 4.0, "height": 6.0},
     "fill": 0.5, "liquid": {"density": 1025.0}, "position": [-31.0, 0.0, 1.5]},
    {"name": "full", "geometry": {"type": "rectangular", "length": 5.0, "width": 10.0,
     "height": 6.0}, "fill": 1.0, "liquid": {"density": 1025.0}, "position": [30.0, 0.0, 1.5]},
)  # fmt: skip


def _kind(case, kind: str) -> None:
    """The case of one kind of run (:mod:`slosh_cli.bench.storm_kinds`), in place."""
    if kind in ("dp", "all"):
        case.thrusters = load_case(DP_CASE).thrusters
        # retuned for this tank: with the paper's tuning the DP closed loop feeds the tank's
        # first longitudinal mode (0.39 rad/s; docs/thrusters_dp.md, "DP and sloshing") and the
        # run grows without bound; this tuning's screening is stable (sigma = -9e-5 1/s)
        dp = case.thrusters.dp
        dp.bandwidth = DP_BANDWIDTH
        dp.observer.lf_bandwidth = DP_LF_BANDWIDTH
    if kind in ("memory", "all"):
        case.vessel.radiation = "memory"
    if kind in ("tanks3", "all"):
        case.tanks = [*case.tanks, *(Tank.model_validate(t) for t in MORE_TANKS)]
        for t in case.tanks:  # the same tank-axes point in every tank
            t.probes = [(0.0, 3.5)]
            t.wall_probes = []
    if kind not in ("plain", "dp", "memory", "tanks3", "all"):
        raise ValueError(f"unknown kind {kind!r}")


def _run(tmp: Path, name: str, cache: Path, **spec) -> dict:
    """A child run; its wall time from outside (interpreter start included), its figures."""
    import h5py

    out = tmp / f"{name}.h5"
    # as `slosh run` (slosh_cli/cli): one BLAS thread; the march has the other core
    env = {"OPENBLAS_NUM_THREADS": "1", **os.environ, "SLOSH_CACHE_DIR": str(cache)}
    arg = json.dumps({"out": str(out), **spec})
    s0 = _steal_ticks()
    t0 = time.perf_counter()
    done = subprocess.run(
        [
            sys.executable,
            "-c",
            f"from slosh_cli.bench.coupled_storm import _child; _child({arg!r})",
        ],
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    wall = time.perf_counter() - t0
    s1 = _steal_ticks()
    if done.returncode != 0:
        raise RuntimeError(f"benchmark run {name} failed:\n{done.stderr[-2000:]}")
    res = json.loads(done.stdout.strip().splitlines()[-1])
    res["wall_s"] = wall
    # CPU time the host took from this machine's cores during the run (a shared VM): its share
    ncpu = os.cpu_count() or 1
    res["steal"] = (s1 - s0) / (os.sysconf("SC_CLK_TCK") * wall * ncpu) if s0 >= 0 else np.nan
    path = Path(res["path"])
    res["file_mib"] = path.stat().st_size / 2**20
    with h5py.File(path) as f:
        a = dict(f["coupling"].attrs) if "coupling" in f else {}
        res["setup_s"] = float(a.get("setup_tanks_s", 0.0))
        res["cache"] = str(a.get("setup_cache", "-"))
        res["march_s"] = float(a.get("march_s", np.nan))
        res["iterations_mean"] = float(a.get("iterations_mean", np.nan))
        # the two threads of the march (compiled steps | outputs and HDF5): on an idle machine
        # the run takes its serial part (imports, checks, set-up) plus the longer of the two
        mc = float(a.get("march_thread_cpu_s", 0.0))
        oc = float(a.get("output_thread_cpu_s", 0.0))
        res["march_cpu_s"], res["output_cpu_s"] = mc, oc
        res["idle_estimate_s"] = res["cpu_s"] - mc - oc + max(mc, oc)
        has_tanks = "tanks" in f
    if has_tanks:
        res["stats"] = _statistics(path)
    path.unlink()
    return res


def _hourly(marks, hours: float) -> list[float]:
    """Wall time [s] of each simulated hour of a run from its progress marks (fraction, wall
    clock), linearly interpolated at the whole hours."""
    if len(marks) < 2 or hours < 1:
        return []
    f, w = np.array(marks, dtype=float).T
    at = np.interp(np.arange(int(round(hours)) + 1) / hours, f, w)
    return [float(x) for x in np.diff(at)]


def _steal_ticks() -> int:
    """The machine's steal time so far [clock ticks] (/proc/stat), or −1 where there is none."""
    try:
        fields = Path("/proc/stat").read_text().splitlines()[0].split()
        return int(fields[8]) if fields[0] == "cpu" and len(fields) > 8 else -1
    except (OSError, ValueError):
        return -1


def _statistics(path: Path) -> dict:
    """Peak (max |x|) and significant (4σ) values of the quantities of the reduced-model target
    — roll, the elevation at each probe, the sway base shear and the roll overturning moment —
    as `slosh summary` gives them (:func:`slosh_cli.io.summary.statistics`: after the start
    ramp)."""

    wanted = {"vessel.roll": "roll", "base_shear_y": "base shear (sway)",
              "overturning_moment_x": "overturning moment (roll)"}  # fmt: skip
    out = {}
    for st in statistics(path):
        tail = st.key.rsplit(".", 1)[-1]
        if st.key in wanted or tail in wanted:
            out[wanted.get(st.key, wanted.get(tail))] = (st.max, st.significant)
        elif st.key.endswith(".elevation") and ".probe_" in st.key:
            out[f"slosh height, probe {st.key.split('.probe_')[1].split('.')[0]}"] = (
                st.max, st.significant)  # fmt: skip
    return out


def bench_coupled(hours: float = 3.0, echo=print) -> dict:
    """Run the benchmark, print the figures and return them."""
    import h5py  # noqa: F401  (fail before the runs when it is missing)

    duration = 3600.0 * hours
    dt = 0.02
    n = n_steps_of(duration, dt)
    res: dict = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        cache = tmp / "cache"
        # the compiled kernel is cached by numba on disk: compile it before anything is timed
        _run(tmp, "compile", tmp / "other-cache", duration=2.0)
        _run(tmp, "compile-ship", tmp / "other-cache", duration=2.0, ship=True)
        cold = _run(tmp, "cold", cache, duration=60.0)
        warm = {h: _run(tmp, f"warm{h}", cache, duration=3600.0 * h) for h in (1, 2)}
        fulls = [_run(tmp, f"full{i}", cache, duration=duration) for i in range(REPEATS)]
        full = sorted(fulls, key=lambda r: r["wall_s"])[len(fulls) // 2]  # the median run
        reduced_cold = _run(tmp, "reduced-cold", cache, duration=60.0, modes=REDUCED_MODES)
        reduced = _run(tmp, "reduced", cache, duration=duration, modes=REDUCED_MODES)
        unc = _run(tmp, "uncoupled", cache, duration=3600.0, uncoupled=True)
        ship = _run(tmp, "ship", cache, duration=3600.0, ship=True)
    rtf = duration / full["wall_s"]
    per_hour = {1: warm[1]["march_s"], 2: warm[2]["march_s"] / 2, hours: full["march_s"] / hours}
    mean = float(np.mean(list(per_hour.values())))
    spread = max(abs(v / mean - 1.0) for v in per_hour.values())
    inner = _hourly(full["marks"], hours)  # the wall time of each simulated hour of one run
    inner_spread = max(abs(v / np.mean(inner) - 1.0) for v in inner) if inner else np.nan
    diffs = {
        k: (reduced["stats"][k][0] / full["stats"][k][0] - 1.0,
            reduced["stats"][k][1] / full["stats"][k][1] - 1.0)
        for k in full["stats"]
    }  # fmt: skip
    res.update(cold=cold, warm=warm, full=full, fulls=fulls, reduced=reduced, uncoupled=unc,
               ship=ship, rtf=rtf, rtf_reduced=duration / reduced["wall_s"], per_hour=per_hour,
               spread=spread, diffs=diffs, inner=inner, inner_spread=inner_spread)  # fmt: skip
    load = os.getloadavg()
    echo(f"coupled: {CASE.name}, default mesh, dt = {dt:g} s, standard HDF5 outputs; each run a "
         f"fresh process timed from outside (load average before: {load[0]:.2f})")  # fmt: skip
    echo(f"  tank set-up: cold {cold['setup_s']:.2f} s (cache {cold['cache']}), warm "
         f"{full['setup_s']:.2f} s (cache {full['cache']})")  # fmt: skip
    echo(f"  {hours:g} h storm ({n} steps), warm cache: {full['wall_s']:.2f} s wall set-up "
         f"included -> real-time factor {rtf:.0f} (target >= 1000); march {full['march_s']:.2f} s "
         f"({full['march_s'] / n * 1e6:.1f} us/step with outputs); iterations per step "
         f"{full['iterations_mean']:.3f}")  # fmt: skip
    echo(
        f"    {REPEATS} runs: "
        + ", ".join(
            f"{r['wall_s']:.2f} s (real-time factor {duration / r['wall_s']:.0f}, host steal "
            f"{100 * r['steal']:.0f} % of the cores)"
            for r in fulls
        )
        + "; the median is reported"
    )
    echo(f"    CPU: {full['cpu_s']:.2f} s in all; compiled steps {full['march_cpu_s']:.2f} s on "
         f"one core while the outputs took {full['output_cpu_s']:.2f} s on the other -> "
         f"{full['idle_estimate_s']:.2f} s on an idle machine (real-time factor "
         f"{duration / full['idle_estimate_s']:.0f})")  # fmt: skip
    echo(f"    peak memory {full['rss_mib']:.0f} MiB (target < 1024) with the free-surface field; "
         f"result file {full['file_mib']:.0f} MiB")  # fmt: skip
    cold_wall = full["wall_s"] - full["setup_s"] + cold["setup_s"]
    echo(f"    with a cold set-up: {cold_wall:.2f} s (real-time factor "
         f"{duration / cold_wall:.0f})")  # fmt: skip
    echo("  linear growth, march time per simulated hour: "
         + ", ".join(f"{h:g} h: {v:.2f} s" for h, v in per_hour.items())
         + f" (largest deviation from their mean {100 * spread:.1f} %, target 10 %); wall "
         + ", ".join(f"{h} h {warm[h]['wall_s']:.2f} s (steal {100 * warm[h]['steal']:.0f} %)"
                     for h in warm))  # fmt: skip
    echo(
        "    within the 3-hour run (the march's progress): wall time of hour "
        + ", ".join(f"{i + 1}: {v:.2f} s" for i, v in enumerate(inner))
        + f" (largest deviation from their mean {100 * inner_spread:.1f} %, target 10 %)"
    )
    echo(f"  reduced model, {REDUCED_MODES} sloshing modes + static residual: set-up cold "
         f"{reduced_cold['setup_s']:.2f} s, {hours:g} h in {reduced['wall_s']:.2f} s -> real-time "
         f"factor {res['rtf_reduced']:.0f} (host steal {100 * reduced['steal']:.0f} %); against "
         f"the full model (peak, significant; after the start ramp, as `slosh summary`):"
         )  # fmt: skip
    for k, (dp, ds) in diffs.items():
        echo(f"    {k:27s} {100 * dp:+.2f} %  {100 * ds:+.2f} %  (target within 1 %)")
    echo(f"  1 h: coupled {warm[1]['wall_s']:.2f} s, uncoupled (frozen liquid, tank driven) "
         f"{unc['wall_s']:.2f} s, ship alone {ship['wall_s']:.2f} s; coupled / uncoupled march "
         f"{warm[1]['march_s'] / unc['march_s']:.2f}")  # fmt: skip
    return res


if __name__ == "__main__":
    bench_coupled(float(sys.argv[1]) if len(sys.argv) > 1 else 3.0)
