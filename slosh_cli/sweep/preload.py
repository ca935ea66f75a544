"""What the server the local workers of a sweep are forked from imports before it forks them
(:data:`slosh_cli.workers.PRELOAD`; no run imports it): every run module (through
:mod:`slosh_cli.sweep.execution`) and the compiled kernels numba's disk cache holds
(:func:`slosh_cli.runs.warm.load_cached`), so that each worker starts with them in memory
instead of reading them in its first case (≈ 0.7–1 s of it). With a cold cache nothing is
loaded: the parent's warm-up compiles the kernels (:func:`slosh_cli.sweep.execution.warm_up`)
and the workers read them."""

from __future__ import annotations

from slosh_cli.runs.warm import load_cached
from slosh_cli.sweep import execution  # noqa: F401 - imported for the workers: every run module

LOADED = load_cached()
