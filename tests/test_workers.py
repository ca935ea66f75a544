"""How a sweep's local workers start (slosh_cli/workers.py): the command lines on which the
`slosh` executable starts their server before it imports the library, and the context they are
forked from."""

from __future__ import annotations

import os
import subprocess
import sys
import threading

import pytest

from slosh_cli import workers


@pytest.mark.parametrize(
    "argv, local",
    [
        (["sweep", "case.yaml", "--set", "environment.waves.hs=1:3:1"], True),
        (["--debug", "sweep", "case.yaml", "-j", "2"], True),
        (["sweep", "case.yaml", "--scheduler-timeout", "5"], True),  # not --scheduler
        (["sweep", "case.yaml", "--scheduler", "tcp://h:8786"], False),  # a Dask cluster
        (["sweep", "case.yaml", "--scheduler=tcp://h:8786"], False),
        (["sweep", "case.yaml", "--dry-run"], False),
        (["sweep", "--help"], False),
        (["run", "case.yaml"], False),
        (["--help"], False),
        ([], False),
    ],
)
def test_the_lines_that_start_the_worker_server_early(argv, local):
    assert workers.sweeps_locally(argv) is local


def test_the_server_environment_sets_only_the_unset_variables_and_restores_them(monkeypatch):
    monkeypatch.setenv("OMP_NUM_THREADS", "3")
    monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)
    monkeypatch.delenv("MKL_NUM_THREADS", raising=False)
    monkeypatch.delenv(workers.SERVER_ENV, raising=False)
    with workers.server_environment():
        assert os.environ["OPENBLAS_NUM_THREADS"] == "1" and os.environ["MKL_NUM_THREADS"] == "1"
        assert os.environ["OMP_NUM_THREADS"] == "3"  # the user's own
        assert os.environ[workers.SERVER_ENV] == "1"
    assert "OPENBLAS_NUM_THREADS" not in os.environ and "MKL_NUM_THREADS" not in os.environ
    assert workers.SERVER_ENV not in os.environ


#: a process that prints, registers an exit handler and holds an object whose finaliser only the
#: interpreter's tear-down runs (it clears ``__main__``), then ends as ``END`` says
PROBE = """
import atexit, os, sys
from slosh_cli import workers
class Torn:
    def __del__(self, write=os.write):
        write(1, b"torn down\\n")
probe = Torn()
atexit.register(print, "handler")
print("out")
END
"""


def _probe(end: str, env: dict | None = None) -> subprocess.CompletedProcess:
    """The probe's run, its stdout a pipe with a buffer (``PYTHONUNBUFFERED`` unset)."""
    env = {k: v for k, v in {**os.environ, **(env or {})}.items() if k != "PYTHONUNBUFFERED"}
    return subprocess.run([sys.executable, "-c", PROBE.replace("END", end)], capture_output=True,
                          text=True, timeout=300, env=env)  # fmt: skip


def test_a_process_ended_by_end_process_runs_its_handlers_flushes_and_skips_the_tear_down():
    """``end_process(code)``: the exit status, the exit handlers and what was printed (held in
    the buffer of a piped stdout until flushed) as at an ordinary end, but no tear-down."""
    ordinary = _probe("sys.exit(3)")
    assert (ordinary.returncode, ordinary.stdout) == (3, "out\nhandler\ntorn down\n")
    r = _probe("workers.end_process(3)")
    assert (r.returncode, r.stdout, r.stderr) == (3, "out\nhandler\n", "")


def test_end_process_leaves_the_ordinary_end_to_a_process_whose_threads_still_run():
    """A thread that is not a daemon still runs: the interpreter would wait for it, so
    ``end_process`` raises ``SystemExit`` (the ordinary end) instead of leaving at once."""
    release = threading.Event()
    t = threading.Thread(target=release.wait)
    t.start()
    try:
        with pytest.raises(SystemExit) as exc:
            workers.end_process(4)
        assert exc.value.code == 4
    finally:
        release.set()
        t.join()


def test_end_on_exit_runs_the_later_handlers_then_leaves_without_the_tear_down():
    """The server's end (``end_on_exit``, registered before the library's handlers): those
    registered after it run, then it leaves with status 0, flushed, before the tear-down."""
    r = _probe("workers.end_on_exit()\natexit.register(print, 'later')\nsys.exit(0)")
    assert (r.returncode, r.stdout) == (0, "out\nlater\n")


def test_the_server_preloads_the_module_that_loads_the_kernels():
    ctx = workers.context()
    if ctx.get_start_method() == "forkserver":
        from multiprocessing import forkserver

        assert workers.PRELOAD in forkserver._forkserver._preload_modules
    import importlib.util

    assert importlib.util.find_spec(workers.PRELOAD) is not None


def test_the_cores_are_those_the_process_may_run_on(monkeypatch):
    """A process held to one processor (``taskset -c 0``, a cpuset) counts one core, so a sweep
    there runs one worker, on one thread (``_pipelines(1, 1)`` is False: tests/sweep/
    test_execution.py); without an affinity call, the machine's count."""
    if not hasattr(os, "sched_getaffinity") or len(os.sched_getaffinity(0)) < 2:
        pytest.skip("needs a processor affinity of two processors or more")
    mine = os.sched_getaffinity(0)
    assert workers.cores() == len(mine)
    os.sched_setaffinity(0, {min(mine)})
    try:
        assert workers.cores() == 1
    finally:
        os.sched_setaffinity(0, mine)
    monkeypatch.delattr(os, "sched_getaffinity")
    assert workers.cores() == (os.cpu_count() or 1)
