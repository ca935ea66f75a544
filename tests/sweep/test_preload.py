"""What the server of a sweep's local workers loads before it forks them
(slosh_cli/sweep/preload.py): every run module, the linear runs' cached kernel, and then a
frozen heap."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

CODE = """
import gc, sys
from slosh_cli import workers
ctx = workers.context()
if ctx.get_start_method() != "forkserver":
    print("no forkserver"); sys.exit(0)
from slosh_cli.runs import warm
with ctx.Pool(1) as pool:
    frozen = pool.apply(gc.get_freeze_count)
    loaded = pool.apply(eval, ("sorted(__import__('sys').modules)",))
    kernel = pool.apply(eval, ("len(__import__('slosh_cli.kernels.compiled').kernels.compiled"
                               ".march_steps.overloads)",))
print("linear kernel", kernel > 0 or not warm.cache_is_warm(warm.LINEAR_ENTRY_POINTS))
print("frozen", frozen)
print("runs loaded", "slosh_cli.runs.coupled" in loaded and "slosh_cli.sweep.preload" in loaded)
print("parent frozen", gc.get_freeze_count())
"""


def test_a_worker_is_forked_from_a_frozen_heap_that_holds_the_run_modules():
    """A worker forked from the server (``workers.context``) starts with the run modules
    imported, the linear runs' kernel in memory when numba's cache holds it, and the server's
    heap frozen (``gc.freeze`` after the preload): the collector of the worker and of the
    server skips the library's objects, and the server's end after a sweep does not collect
    them all again (docs/performance.md "The end of a process"). The process that asked for
    the worker keeps its own heap as it was."""
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    r = subprocess.run([sys.executable, "-c", CODE], capture_output=True, text=True, env=env,
                       timeout=300)  # fmt: skip
    assert r.returncode == 0, r.stderr
    if "no forkserver" in r.stdout:
        pytest.skip("this platform has no forkserver")
    out = dict(line.rsplit(" ", 1) for line in r.stdout.splitlines())
    assert int(out["frozen"]) > 100_000  # the library, numpy, scipy, numba: 1.4e5 (2026-12-25)
    assert out["runs loaded"] == "True" and out["linear kernel"] == "True"
    assert int(out["parent frozen"]) == 0
