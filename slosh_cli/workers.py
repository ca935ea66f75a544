"""How the local worker processes of a sweep start (docs/sweep.md, "Execution"): forked from a
server process (``forkserver``) that has imported :data:`PRELOAD` (every run module and the
linear runs' kernel from numba's cache), with one thread for each numerical library. A leaf of
the floors (the standard library only): the ``slosh`` executable starts the server from here
before it imports the library itself (:func:`slosh_cli.__main__.main`), and
:mod:`slosh_cli.sweep.execution` forks its workers from it.

And how the ``slosh`` process and the server end: without the interpreter's tear-down of their
modules (:func:`end_process`, :func:`end_on_exit`; docs/performance.md "The end of a process").
"""

from __future__ import annotations

import atexit
import contextlib
import multiprocessing as mp
import os
import sys
import threading
from typing import NoReturn

#: The module the server imports before it forks a worker: every run module, and the linear
#: runs' compiled kernel if numba's disk cache holds it.
PRELOAD = "slosh_cli.sweep.preload"
#: Thread-pool sizes of the numerical libraries, read when they load: a local worker gets one
#: thread each unless the user set them (N workers on N cores; more would oversubscribe them).
THREAD_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
#: Set to "1" in the environment the server starts with (:func:`server_environment`): its
#: preload then ends it without the interpreter's tear-down (:func:`end_on_exit`).
SERVER_ENV = "SLOSH_WORKER_SERVER"


def cores() -> int:
    """The processors this process may run on: its CPU affinity (``os.sched_getaffinity``,
    which ``taskset``, a batch scheduler or a container's cpuset restrict), else the machine's
    (``os.cpu_count``, where the system has no affinity). The default number of local workers,
    and the count :func:`slosh_cli.sweep.execution._pipelines` fits two threads per worker on:
    a sweep held to one processor runs its worker's cases on one thread."""
    try:
        return len(os.sched_getaffinity(0)) or 1
    except (AttributeError, OSError):
        return os.cpu_count() or 1


@contextlib.contextmanager
def server_environment():
    """The environment a worker (or the server it is forked from) starts with, in this
    process's while it starts, restored afterwards (the parent's own libraries are loaded
    already): the unset :data:`THREAD_VARS` set to 1, so that it loads OpenBLAS with one
    thread, and :data:`SERVER_ENV`."""
    added = [v for v in (*THREAD_VARS, SERVER_ENV) if v not in os.environ]
    for v in added:
        os.environ[v] = "1"
    try:
        yield
    finally:
        for v in added:
            os.environ.pop(v, None)


def _flush_and_leave(code: int) -> NoReturn:
    for stream in (sys.stdout, sys.stderr, sys.__stdout__, sys.__stderr__):
        with contextlib.suppress(Exception):
            stream.flush()
    os._exit(code)


def end_process(code: int) -> NoReturn:
    """End this process with exit status ``code`` as the interpreter would, but without its
    tear-down: run the ``atexit`` handlers, flush the standard streams, then ``os._exit``.
    The tear-down (every module's namespace cleared, the cycle collector run over the
    library) frees memory the system takes back anyway: the ``slosh`` process of a sweep took
    0.03–0.07 s from its summary to its end with it, 0.01–0.03 s without (docs/performance.md
    "The end of a process"). With a
    thread other than the main one still running (which the interpreter would wait for),
    ``SystemExit(code)`` instead: the ordinary end."""
    if any(t.is_alive() and not t.daemon for t in threading.enumerate()
           if t is not threading.main_thread()):  # fmt: skip
        raise SystemExit(code)
    atexit._run_exitfuncs()
    _flush_and_leave(code)


def end_on_exit() -> None:
    """Make this process's end skip the interpreter's tear-down (:func:`end_process`) from
    now on: an ``atexit`` handler that flushes the standard streams and leaves with status 0.
    Registered before the handlers of the modules imported after it, it runs after them
    (``atexit`` calls the last registered first); those registered before it are skipped. For
    the worker server (:mod:`slosh_cli.sweep.preload`), whose handlers before its preload are
    the standard library's and have nothing to do in it; its end follows the sweep's parent's
    (``multiprocessing.forkserver``) and held the sweep's output pipes open 0.06 s more."""
    atexit.register(_flush_and_leave, 0)


def context():
    """The multiprocessing context of the local workers: ``forkserver`` preloading
    :data:`PRELOAD` where the platform has it, ``spawn`` elsewhere."""
    if "forkserver" in mp.get_all_start_methods():
        ctx = mp.get_context("forkserver")
        with contextlib.suppress(Exception):
            ctx.set_forkserver_preload([PRELOAD])
        return ctx
    return mp.get_context("spawn")


def prestart() -> None:
    """Start the server the local workers are forked from now (it is started on first use
    otherwise), so that its import of the library (2–3 s) runs while this process imports its
    own and validates the cases. Nothing without ``forkserver``; a server that fails to start
    is started again on first use."""
    ctx = context()
    if ctx.get_start_method() == "forkserver":
        from multiprocessing import forkserver

        with contextlib.suppress(Exception), server_environment():
            forkserver.ensure_running()


def sweeps_locally(argv: list[str]) -> bool:
    """Whether the command line ``argv`` (without the program name) is a ``slosh sweep`` that
    runs on local workers: the first word that is not an option is ``sweep``, and neither
    ``--scheduler`` (a Dask cluster), ``--dry-run`` nor a help option is on the line. A guess
    from the words alone (the command's own parser decides later): a wrong guess costs an idle
    server process or a later start."""
    words = [a for a in argv if not a.startswith("-")]
    if not words or words[0] != "sweep":
        return False
    flags = {a.split("=", 1)[0] for a in argv if a.startswith("-")}
    return not flags & {"--scheduler", "--dry-run", "--help", "-h"}
