"""How a sweep's local workers start (slosh_cli/workers.py): the command lines on which the
`slosh` executable starts their server before it imports the library, and the context they are
forked from."""

from __future__ import annotations

import os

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


def test_one_thread_each_sets_only_the_unset_variables_and_restores_them(monkeypatch):
    monkeypatch.setenv("OMP_NUM_THREADS", "3")
    monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)
    monkeypatch.delenv("MKL_NUM_THREADS", raising=False)
    with workers.one_thread_each():
        assert os.environ["OPENBLAS_NUM_THREADS"] == "1" and os.environ["MKL_NUM_THREADS"] == "1"
        assert os.environ["OMP_NUM_THREADS"] == "3"  # the user's own
    assert "OPENBLAS_NUM_THREADS" not in os.environ and "MKL_NUM_THREADS" not in os.environ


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
