"""Speed and memory of the tank time-domain response (issue 3, "Speed and memory").

``bench_tank_response()`` runs the paper's 50 m × 12 m × 8 m tank (half full, default mesh:
19 635 DOFs, 1 785 on the free surface) under harmonic sway near its first resonance at
Δt = 0.02 s, writing the full HDF5 result (every step, chunked) to a temporary folder, with both
solvers, each in a fresh process (so that each peak memory is its own), one after the other:

- modal (the default for incompressible tanks): the full 600 s;
- direct (sparse Newmark, one substitution per step; the path of compressible tanks, so the
  liquid here has c = 1400 m/s): ``direct_duration`` (60 s by default),
  its wall time extrapolated linearly to 600 s (the per-step cost is constant), together with
  the time per step against one forward/back substitution of the same factor, timed inside the
  run (target ratio < 1.5), the factorization (SuperLU, its ordering) and its fill-in.

Printed and returned: set-up time, wall time, real-time factor (simulated s / wall s), µs per
step, peak memory, and the speed-up modal vs direct measured in this same run.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from slosh_cli.bench.memory import peak_rss_mib
from slosh_cli.config import load_case
from slosh_cli.config.schema import n_steps_of
from slosh_cli.kernels import tank_march
from slosh_cli.models.tanks import case_runs
from slosh_cli.runs.tank_only import run_case

CASE = """\
name: bench-tank
simulation: {{duration: {duration}, dt: {dt}}}
tanks:
  - name: cargo
    geometry: {{type: rectangular, length: 50.0, width: 12.0, height: 8.0}}
    fill: 0.5
    liquid: {{density: 820.0, sound_speed: {c}}}
    position: [0.0, 0.0, 1.5]
    motion: {{type: harmonic, dof: sway, amplitude: 0.05, period: 4.8, ramp: 20.0}}
    solver: {solver}
    probes: [[0.0, 6.0], [0.0, -6.0]]
outputs: {{plots: false}}
"""


def _substitution_time(factor, n: int, repeat: int = 20) -> float:
    b = np.random.default_rng(0).standard_normal(n)
    factor.solve(b)
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        factor.solve(b)
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


@contextlib.contextmanager
def _cache_in(folder: Path):
    """``SLOSH_CACHE_DIR`` = ``folder`` (the tank set-up cache, slosh_cli.tank.cache) inside."""
    old = os.environ.get("SLOSH_CACHE_DIR")
    os.environ["SLOSH_CACHE_DIR"] = str(folder)
    try:
        yield
    finally:
        if old is None:
            os.environ.pop("SLOSH_CACHE_DIR", None)
        else:
            os.environ["SLOSH_CACHE_DIR"] = old


class _Timer:
    """Wraps a callable and accumulates its wall time."""

    def __init__(self, fn):
        self.fn, self.t, self.n = fn, 0.0, 0

    def __call__(self, *args, **kwargs):
        t = time.perf_counter()
        out = self.fn(*args, **kwargs)
        self.t += time.perf_counter() - t
        self.n += 1
        return out


def run_solver(solver: str, duration: float, dt: float) -> dict:
    """One timed run of the benchmark case with ``solver`` ("modal" or "direct"); its set-up
    cold, in an empty tank cache of its own (with a cache hit the set-up has no stages to time,
    and a second ``make bench`` failed on the missing stage times)."""

    out: dict = {"solver": solver, "duration_s": duration, "steps": n_steps_of(duration, dt)}
    with tempfile.TemporaryDirectory() as tmp, _cache_in(Path(tmp) / "cache"):
        path = Path(tmp) / "bench.yaml"
        # the direct path is the compressible tanks' (sound speed of oil): the modal one needs c = ∞
        c = ".inf" if solver == "modal" else "1400.0"
        path.write_text(CASE.format(duration=duration, dt=dt, solver=solver, c=c))
        case = load_case(path)
        t0 = time.perf_counter()
        runs = case_runs(case)
        out["setup_s"] = time.perf_counter() - t0
        run = runs[0]
        assert run.solver == solver
        fe = run.comps[0].fe
        out["dofs"], out["free_surface_dofs"] = fe.n, len(fe.fs)
        patched = []
        if solver == "direct":
            nm = run.steppers[0]
            out["factor_nnz"] = nm.factor.nnz
            out["matrix_nnz"] = (fe.K + fe.M).nnz
            out["ordering"] = (
                "nested dissection of the structured grid"
                if nm.factor.perm is not None
                else "minimum degree (MMD_AT_PLUS_A)"
            )
            out["substitution_alone_s"] = _substitution_time(nm.factor, fe.n)
            timer = _Timer(nm.factor.solve)
            nm.factor.solve = timer
            patched.append((nm.factor, "solve"))
        else:
            out["modes"] = run.steppers[0].model.n_modes
            out["setup_stages_s"] = dict(run.timings)
            timer = _Timer(run.steppers[0].advance)
            run.steppers[0].advance = timer
            patched.append((run.steppers[0], "advance"))
            rows_timer = _Timer(tank_march._modal_rows)
            tank_march._modal_rows = rows_timer
        try:
            t1 = time.perf_counter()
            run_case(case, Path(tmp) / "bench.h5", runs=runs)
            out["wall_s"] = time.perf_counter() - t1
        finally:
            for obj, name in patched:
                delattr(obj, name)
            if solver == "modal":
                tank_march._modal_rows = rows_timer.fn
        out["result_file_mib"] = (Path(tmp) / "bench.h5").stat().st_size / 2**20
    n = out["steps"]
    out["step_s"] = out["wall_s"] / n
    out["real_time_factor"] = duration / out["wall_s"]
    if solver == "direct":
        out["substitution_s"] = timer.t / max(timer.n, 1)
        out["step_over_substitution"] = out["step_s"] / out["substitution_s"]
    else:
        out["recurrence_step_s"] = timer.t / n
        out["outputs_step_s"] = rows_timer.t / n
    out["peak_memory_mib"] = peak_rss_mib()
    return out


def _isolated(fn, *args):
    """``fn(*args)`` in a fresh (spawned) process: its own peak memory, no shared state."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(max_workers=1, mp_context=mp.get_context("spawn")) as ex:
        return ex.submit(fn, *args).result()


def bench_tank_response(
    duration: float = 600.0,
    dt: float = 0.02,
    direct_duration: float = 60.0,
    echo=print,
    isolate: bool = True,
) -> dict:
    """Run the benchmark with both solvers; prints and returns the figures (s, MiB)."""
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    call = _isolated if isolate else (lambda fn, *a: fn(*a))
    m = call(run_solver, "modal", duration, dt)
    d = call(run_solver, "direct", min(direct_duration, duration), dt)
    n = m["steps"]
    d_wall = d["step_s"] * n  # extrapolated to the full duration
    res = {
        "modal": m,
        "direct": d,
        "direct_wall_extrapolated_s": d_wall,
        "speedup_per_step": d["step_s"] / m["step_s"],
        "speedup_total": (d["setup_s"] + d_wall) / (m["setup_s"] + m["wall_s"]),
    }
    st = m["setup_stages_s"]
    echo(
        f"tank response: paper tank 50x12x8 m, fill 0.5, default mesh ({m['dofs']} DOFs, "
        f"{m['free_surface_dofs']} on the free surface), dt = {dt:g} s, full HDF5 output every "
        f"step\n"
        f"  modal ({m['modes']} modes, all kept), {duration:g} s ({n} steps):\n"
        f"    setup {m['setup_s']:.2f} s (condensation {st['condensation_s']:.2f} s, eigen "
        f"{st['eigen_s']:.2f} s, projections {st['projection_s']:.2f} s; the rest is mesh and "
        f"assembly)\n"
        f"    wall time {m['wall_s']:.2f} s, real-time factor {m['real_time_factor']:.0f}, "
        f"{m['step_s'] * 1e6:.0f} us per step (modal recurrence {m['recurrence_step_s'] * 1e6:.0f}"
        f" us, output projections {m['outputs_step_s'] * 1e6:.0f} us, the rest motion, "
        f"particles, HDF5)\n"
        f"    peak memory {m['peak_memory_mib']:.0f} MiB (result file "
        f"{m['result_file_mib']:.0f} MiB, written in chunks)\n"
        f"  direct, compressible liquid c = 1400 m/s: SuperLU (scipy splu) with "
        f"{d['ordering']}, factor nnz {d['factor_nnz'] / 1e6:.1f} M = fill-in "
        f"{d['factor_nnz'] / d['matrix_nnz']:.1f} x nnz(K + M); timed over {d['duration_s']:g} s "
        f"({d['steps']} steps) and extrapolated to {duration:g} s:\n"
        f"    setup {d['setup_s']:.2f} s, wall time {d_wall:.0f} s (measured "
        f"{d['wall_s']:.1f} s), real-time factor {d['real_time_factor']:.2f}, "
        f"{d['step_s'] * 1e6:.0f} us per step\n"
        f"    step / substitution {d['step_over_substitution']:.2f} (target < 1.5; one "
        f"substitution {d['substitution_s'] * 1e3:.2f} ms inside the run, "
        f"{d['substitution_alone_s'] * 1e3:.2f} ms alone before it)\n"
        f"    peak memory {d['peak_memory_mib']:.0f} MiB\n"
        f"  speed-up modal vs direct: {res['speedup_per_step']:.0f}x per step, "
        f"{res['speedup_total']:.0f}x for the {duration:g} s run including set-up"
    )
    return res


if __name__ == "__main__":  # pragma: no cover
    bench_tank_response()
