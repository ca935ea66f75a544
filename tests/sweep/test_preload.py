"""What the server of a sweep's local workers loads before it forks them
(slosh_cli/sweep/preload.py): every run module, the linear runs' cached kernel, and then a
frozen heap."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from slosh_cli import workers

CODE = """
import gc, sys
from slosh_cli import workers
workers.prestart()  # as `slosh sweep` starts it
ctx = workers.context()
if ctx.get_start_method() != "forkserver":
    print("no forkserver"); sys.exit(0)
from slosh_cli.runs import warm
with ctx.Pool(1) as pool:
    frozen = pool.apply(gc.get_freeze_count)
    loaded = pool.apply(eval, ("sorted(__import__('sys').modules)",))
    kernel = pool.apply(eval, ("len(__import__('slosh_cli.kernels.compiled').kernels.compiled"
                               ".march_steps.overloads)",))
    served = pool.apply(eval, (f"__import__('os').environ.get({workers.SERVER_ENV!r})",))
print("linear kernel", kernel > 0 or not warm.cache_is_warm(warm.LINEAR_ENTRY_POINTS))
print("frozen", frozen)
print("runs loaded", "slosh_cli.runs.coupled" in loaded and "slosh_cli.sweep.preload" in loaded)
print("parent frozen", gc.get_freeze_count())
print("served", served, __import__("os").environ.get(workers.SERVER_ENV))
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
    out = dict(line.split(" ", 1) if line.startswith("served") else line.rsplit(" ", 1)
               for line in r.stdout.splitlines())  # fmt: skip
    assert int(out["frozen"]) > 100_000  # the library, numpy, scipy, numba: 1.4e5 (2026-12-25)
    assert out["runs loaded"] == "True" and out["linear kernel"] == "True"
    assert int(out["parent frozen"]) == 0
    # the server started with SERVER_ENV (its preload then ends it without the tear-down, below)
    # and the process that started it without
    assert out["served"] == "1 None"


def test_the_server_alone_ends_without_the_tear_down(monkeypatch):
    """The preload in a process started with ``SERVER_ENV`` (the server) ends it at its exit
    handler (``workers.end_on_exit``, tests/test_workers.py): the handlers registered before
    it (the standard library's, with nothing to do in the server; here the probe's) and the
    tear-down are skipped, which held the sweep's output pipes open 0.06 s after the sweep's
    parent had ended. Any other process that imports it ends as before. (Whether the tear-down
    runs cannot be seen here: after the preload's ``gc.freeze`` it frees nothing.)"""
    from tests.test_workers import _probe

    monkeypatch.delenv(workers.SERVER_ENV, raising=False)
    end = "import slosh_cli.sweep.preload\nsys.exit(5)"
    served = _probe(end, {workers.SERVER_ENV: "1"})
    assert (served.returncode, served.stdout) == (0, "out\n"), served.stderr
    other = _probe(end)
    assert (other.returncode, other.stdout) == (5, "out\nhandler\n"), other.stderr
