"""What the server the local workers of a sweep are forked from imports before it forks them
(:data:`slosh_cli.workers.PRELOAD`; no run imports it): every run module (through
:mod:`slosh_cli.sweep.execution`) and the compiled kernel of the linear runs, if numba's disk
cache holds it (:data:`slosh_cli.runs.warm.LINEAR_ENTRY_POINTS`, loaded by
:func:`~slosh_cli.runs.warm.load_cached`), so that each worker starts with it in memory instead
of reading it in its first case. With a cold cache nothing is loaded: the parent's warm-up
compiles the kernels (:func:`slosh_cli.sweep.execution.warm_up`) and the workers read them.

Only the linear kernel: the server's preload is the longest chain of a 2-worker sweep's start
(it ends after the parent has validated the cases), and numba's first load in a process (its
target's registries, ≈ 0.27 s) and the linear kernel (0.10 s) are all that a linear sweep
needs. The nonlinear kernels (0.16 s and 0.06 s more) are read by a nonlinear case's
worker at its first call, a fraction of such a case's minutes (docs/performance.md "Sweeps").

The heap is then frozen (``gc.freeze``, as the Python documentation advises before a fork):
the cycle collector of the server and of every worker forked from it skips the library's
objects and the loaded kernels (≈ 1.4 × 10⁵) from then on, and the server's own end, after the
sweep's last worker, takes ≈ 0.1 s instead of ≈ 0.6 s (the tear-down of its modules ran the
collector over all of them, and held the sweep's output pipes open meanwhile:
docs/performance.md "The end of a process"). In the server (:data:`slosh_cli.workers.SERVER_ENV`
set), that end also skips the tear-down of its modules (:func:`slosh_cli.workers.end_on_exit`,
first, so that the handlers of the library run before it): ≈ 0.02 s instead of ≈ 0.08 s."""

from __future__ import annotations

import gc
import os

from slosh_cli.workers import SERVER_ENV, end_on_exit

if os.environ.get(SERVER_ENV) == "1":
    end_on_exit()

from slosh_cli.runs.warm import LINEAR_ENTRY_POINTS, load_cached  # noqa: E402
from slosh_cli.sweep import execution  # noqa: E402,F401 - for the workers: every run module

LOADED = load_cached(LINEAR_ENTRY_POINTS)
gc.freeze()
