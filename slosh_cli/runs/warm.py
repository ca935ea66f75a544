"""Compile the numba kernels once, before several processes need them (docs/performance.md
"CI time").

The compiled kernels (:mod:`slosh_cli.kernels.compiled`, :mod:`~slosh_cli.kernels.alloc_lp`,
:mod:`~slosh_cli.kernels.nonlinear_tank`, :mod:`~slosh_cli.kernels.nonlinear_coupled`) are kept
by numba on disk (``cache=True``, in the folder :mod:`slosh_cli.kernels.jit_cache` names by
their sources). On a fresh checkout that cache is empty, and processes started at once — the
test suite's workers, the command-line runs its tests start — each compile the same kernels at
the same time (minutes of CPU each). :func:`warm` runs a few tiny cases, a handful of steps
each, through the same entry point as ``slosh run`` (:func:`slosh_cli.runs.run`), so that every
kernel is compiled with the argument types the runs use and written to the cache once; later
processes load it.

The cases cover the kernels' signatures: the coupled step of a linear tank (the trapezoidal
vessel step, ``simulation.integrator: auto`` with tanks), the ship alone under DP with its
thrusters (the exponential step, whose Φ and Q are views of one matrix exponential, and the DP
loop with its linear program), the coupled nonlinear tank, and the nonlinear tank alone with
prescribed motion, with one and with two directions of modes. Two groups, each in a process of
its own (``python -m slosh_cli.runs.warm``: both at once, one per core). The nonlinear group runs
its tank-alone cases first: by the time it reaches the coupled nonlinear case, the linear group
has put the vessel step's kernels (the wave loads, the DP loop) in the cache, and that case loads
them instead of compiling them a second time (the warm-up 182 s → 121 s on 2 cores). The tank
set-up cache is off in these runs (``SLOSH_CACHE_DIR=off``): they leave nothing but numba's
cache. Nothing here changes a result: a kernel loaded from the cache is the one a run would
compile.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from slosh_cli.config import Case, validate
from slosh_cli.kernels import compiled, jit_cache, nonlinear_coupled, nonlinear_tank
from slosh_cli.runs import run

_SHIP = {"database": "supply80"}
_SEA = {"spectrum": "jonswap", "hs": 3.0, "tp": 8.7, "direction_deg": 60, "n_frequencies": 5}


def _steps(n: int, dt: float = 0.02) -> dict:
    return {"duration": n * dt, "dt": dt, "seed": 1}


def _coupled_linear() -> dict:
    """supply80 with a small, coarse linear tank: the trapezoidal coupled step."""
    return {
        "name": "warm-coupled",
        "simulation": _steps(10),
        "vessel": _SHIP,
        "tanks": [
            {
                "name": "t",
                "geometry": {"type": "rectangular", "length": 10.0, "width": 6.0, "height": 4.0},
                "fill": 0.5,
                "mesh": {"size": 1.0},
                "position": [0.0, 0.0, 1.5],
                "probes": [[0.0, 2.9]],
                "wall_probes": [[0.0, 3.0, 1.0]],
            }
        ],
        "environment": {
            "waves": _SEA,
            "wind": {"speed": 10.0, "direction_deg": 30},
            "current": {"speed": 0.5, "direction_deg": 90},
        },
    }


def _ship_dp() -> dict:
    """supply80 alone under DP with four units (cases/dp_thrusters_on.yaml, shortened): the
    exponential step and the compiled DP loop."""
    return {
        "name": "warm-dp",
        "simulation": {**_steps(20), "output_every": 5},
        "vessel": _SHIP,
        "environment": {
            "waves": _SEA,
            "wind": {"speed": 13.79, "direction_deg": 30},
            "current": {"speed": 0.5, "direction_deg": 90},
        },
        "thrusters": {
            "enabled": True,
            "dp": {
                "setpoint": [0.0, 0.0, 0.0],
                "bandwidth": [0.1, 0.1, 0.12],
                "observer": {"enabled": True},
            },
            "units": [
                {"name": "b1", "type": "tunnel", "position": [30.0, 0.0, 3.0], "max_thrust": 1.5e5},
                {"name": "b2", "type": "tunnel", "position": [26.0, 0.0, 3.0], "max_thrust": 1.5e5},
                {
                    "name": "ap",
                    "type": "azimuth",
                    "position": [-37.8, -5.0, 4.0],
                    "max_thrust": 3.0e5,
                },
                {
                    "name": "as",
                    "type": "azimuth",
                    "position": [-37.8, 5.0, 4.0],
                    "max_thrust": 3.0e5,
                },
            ],
        },
    }


def _coupled_nonlinear() -> dict:
    """supply80 with a slack nonlinear tank (transverse modes), without the uncoupled reference
    run: that is the vessel step loop, which the linear group compiles (one signature); run
    here it would make this group compile the same ≈ 55 s again whenever it got there before
    the linear group had written it to the cache."""
    return {
        "name": "warm-coupled-nonlinear",
        "simulation": _steps(10, 0.025),
        "outputs": {"uncoupled_reference": False},
        "vessel": {**_SHIP, "wave_loads": "initial_heading"},
        "environment": {
            "waves": {
                "spectrum": "regular",
                "amplitude": 0.05,
                "period": 12.0,
                "direction_deg": 90.0,
            }
        },
        "tanks": [
            {
                "name": "c",
                "geometry": {"type": "rectangular", "length": 20.0, "width": 12.0, "height": 8.0},
                "fill": 0.3,
                "position": [0.0, 0.0, 1.5],
                "model": "nonlinear",
                "nonlinear": {"transverse": 8},
                "probes": [[0.0, 5.5]],
            }
        ],
    }


def _tank_nonlinear(modes: dict) -> dict:
    """A nonlinear tank alone in harmonic sway."""
    return {
        "name": "warm-tank-nonlinear-" + "-".join(modes),
        "simulation": _steps(10, 0.005),
        "tanks": [
            {
                "name": "t",
                "model": "nonlinear",
                "nonlinear": modes,
                "geometry": {"type": "rectangular", "length": 0.6, "width": 1.0, "height": 1.0},
                "fill": 0.5,
                "motion": {
                    "type": "harmonic",
                    "dof": "sway",
                    "amplitude": 0.01,
                    "period": 1.5,
                    "ramp": 0.0,
                },
                "probes": [[0.0, 0.45]],
                "wall_probes": [[0.0, 0.5, 0.3]],
            }
        ],
    }


#: The cases of each group (module docstring).
GROUPS = {
    "linear": (_coupled_linear, _ship_dp),
    "nonlinear": (
        lambda: _tank_nonlinear({"transverse": 8}),
        lambda: _tank_nonlinear({"transverse": 4, "longitudinal": 3}),
        _coupled_nonlinear,
    ),
}


#: The compiled entry points of the runs (each compiled with its callees): the vessel step loop
#: (ship alone, DP, linear tanks), the nonlinear coupled march, the nonlinear tank's step.
ENTRY_POINTS = (compiled.march_steps, nonlinear_coupled.march_mixed, nonlinear_tank.advance)
#: The entry point of every linear time-domain run (ship alone, DP, linear tanks): the one a
#: sweep's worker server loads before it forks the workers (:mod:`slosh_cli.sweep.preload`).
#: A nonlinear run loads its kernels from the cache at its first call (0.06–0.16 s each).
LINEAR_ENTRY_POINTS = ENTRY_POINTS[:1]


def cache_is_warm(kernels=ENTRY_POINTS) -> bool:
    """:func:`slosh_cli.kernels.jit_cache.cache_is_warm` of ``kernels``, by default every entry
    point of the runs."""
    return jit_cache.cache_is_warm(kernels)


def load_cached(kernels=ENTRY_POINTS) -> int:
    """:func:`slosh_cli.kernels.jit_cache.load_cached` of ``kernels``, by default every entry
    point of the runs."""
    return jit_cache.load_cached(kernels)


def warm(group: str) -> dict[str, float]:
    """Run the cases of ``group`` (:data:`GROUPS`) in this process; {case name: seconds}. A case
    that fails raises (the caller decides; a warm-up is never a result)."""

    os.environ["SLOSH_CACHE_DIR"] = "off"
    times = {}
    with tempfile.TemporaryDirectory(prefix="slosh-warm-") as tmp:
        for i, make in enumerate(GROUPS[group]):
            data = make()
            t0 = time.perf_counter()
            run(validate(Case, data), Path(tmp) / f"{i}.h5")
            times[f"{group}/{data['name']}"] = time.perf_counter() - t0
    return times


def warm_all(timeout: float = 1800.0) -> int:
    """Every group at once, each in a process of its own (module docstring); the exit status of
    the worst (0: all warm). Progress and failures go to standard error."""

    env = {**os.environ, "SLOSH_CACHE_DIR": "off"}
    t0 = time.perf_counter()
    procs = {
        g: subprocess.Popen([sys.executable, "-m", "slosh_cli.runs.warm", g], env=env)
        for g in GROUPS
    }
    rc = 0
    for g, p in procs.items():
        try:
            rc = max(rc, p.wait(timeout=timeout))
        except subprocess.TimeoutExpired:
            p.kill()
            rc = max(rc, 1)
            print(f"slosh warm-up: group {g} timed out", file=sys.stderr)
    print(
        f"slosh warm-up: numba kernels ready in {time.perf_counter() - t0:.1f} s"
        + ("" if rc == 0 else f" (exit {rc})"),
        file=sys.stderr,
    )
    return rc


def main(argv: list[str]) -> int:
    if not argv:
        return warm_all()
    for g in argv:
        for name, s in warm(g).items():
            print(f"slosh warm-up: {name} {s:.1f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
