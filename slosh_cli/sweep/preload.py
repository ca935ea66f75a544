"""What the server the local workers of a sweep are forked from imports before it forks them
(:data:`slosh_cli.workers.PRELOAD`; no run imports it): every run module (through
:mod:`slosh_cli.sweep.execution`) and the compiled kernels numba's disk cache holds
(:func:`slosh_cli.runs.warm.load_cached`), so that each worker starts with them in memory
instead of reading them in its first case (≈ 0.7–1 s of it). With a cold cache nothing is
loaded: the parent's warm-up compiles the kernels (:func:`slosh_cli.sweep.execution.warm_up`)
and the workers read them.

The heap is then frozen (``gc.freeze``, as the Python documentation advises before a fork):
the cycle collector of the server and of every worker forked from it skips the library's
objects and the loaded kernels (≈ 1.4 × 10⁵) from then on, and the server's own end, after the
sweep's last worker, takes ≈ 0.1 s instead of ≈ 0.6 s (the tear-down of its modules ran the
collector over all of them, and held the sweep's output pipes open meanwhile:
docs/performance.md "The end of a process")."""

from __future__ import annotations

import gc

from slosh_cli.runs.warm import load_cached
from slosh_cli.sweep import execution  # noqa: F401 - imported for the workers: every run module

LOADED = load_cached()
gc.freeze()
