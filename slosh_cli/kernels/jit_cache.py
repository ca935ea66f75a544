"""numba's disk cache of the compiled kernels, in a folder named by what they are compiled from
(docs/performance.md "The kernels' cache").

numba keys a cached kernel on its own source file only. A change in another file — a kernel it
calls (``compiled.march_steps`` calls ``alloc_lp.saturated``), a constant it reads as a global
(``compiled``'s wind coefficients from ``environment.wind``, ``alloc_lp``'s polygon from
``vessel.allocation``) — leaves the old machine code in use, silently: numba's documentation
("Cache invalidation fails to recognize changes in symbols defined in a different file";
numba issue #1833). Here the cache lives in a folder named by a digest of every file the kernels
are compiled from: the modules that define them and the slosh modules those import
(:data:`SOURCES`; ``tests/kernels/test_jit_cache.py`` checks the list against their imports).
A change in any of them starts a new, empty cache (the first run compiles, ≈ 2–3 min); the
process that creates it removes the folders of other digests not used for :data:`KEEP_DAYS`
days.

Where: ``slosh_cli/__pycache__/numba-<digest>/`` when the package folder is writable (a
checkout, an editable install), else ``$XDG_CACHE_HOME/slosh`` (``~/.cache/slosh``); inside
``NUMBA_CACHE_DIR`` when the user set it. The folder is passed to the processes a run starts
(``NUMBA_CACHE_DIR``, with ``SLOSH_NUMBA_CACHE`` marking it as this module's). :func:`configure`
runs when :mod:`slosh_cli.kernels` is first imported, before any kernel is defined (numba picks a
kernel's cache folder when the kernel is decorated).

What the cache holds for given kernels (:func:`cache_is_warm`), and its machine code loaded
without compiling (:func:`load_cached`): by a run before its march's clock starts
(:func:`slosh_cli.runs.coupled.simulate_coupled`), by the server a sweep's workers are forked
from (:mod:`slosh_cli.sweep.preload`, through :mod:`slosh_cli.runs.warm`). Standard library
only: the kernels are passed in.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import sys
import time
from pathlib import Path

#: the package folder (``slosh_cli``)
PACKAGE = Path(__file__).resolve().parents[1]

#: the modules that define compiled kernels (relative to the package folder)
KERNEL_MODULES = (
    "kernels/compiled.py",
    "kernels/alloc_lp.py",
    "kernels/nonlinear_tank.py",
    "kernels/nonlinear_coupled.py",
    "bench/nonlinear_storm.py",
)

#: every file the kernels are compiled from: the kernel modules and each slosh module (a package:
#: its ``__init__.py``) they import, checked against their imports by the tests
SOURCES = KERNEL_MODULES + (
    "config/__init__.py",
    "environment/wind.py",
    "errors.py",
    "kernels/direct_newmark.py",
    "kernels/fnpf2d.py",
    "kernels/step.py",
    "models/nonlinear.py",
    "runs/__init__.py",
    "tank/interface.py",
    "tank/nonlinear/basis.py",
    "tank/nonlinear/model.py",
    "vessel/allocation.py",
)

#: the environment variable naming the folder this module chose (children keep its base)
MARK = "SLOSH_NUMBA_CACHE"
#: folders of other digests unused for this many days are removed
KEEP_DAYS = 7.0
PREFIX = "numba-"


def digest(root: Path = PACKAGE, sources=SOURCES) -> str:
    """16 hex digits of SHA-256 over the names and bytes of ``sources`` (relative to ``root``;
    a missing file counts as such). numba's and the interpreter's versions are not in it: numba
    keeps them in its own index and file names, and reads no cache of another."""
    h = hashlib.sha256()
    for rel in sources:
        p = os.path.normpath(root / rel)
        h.update(rel.encode() + b"\0")
        try:
            with open(p, "rb") as f:
                h.update(f.read())
        except OSError:
            h.update(b"<missing>")
        h.update(b"\0")
    return h.hexdigest()[:16]


def _default_base() -> Path:
    if os.access(PACKAGE, os.W_OK):
        return PACKAGE / "__pycache__"
    xdg = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(xdg) / "slosh"


def folder(environ=None) -> Path:
    """The cache folder for the sources as they are now (module docstring), from ``environ``
    (default ``os.environ``): inside the user's ``NUMBA_CACHE_DIR``, inside the base a parent
    slosh process chose (``NUMBA_CACHE_DIR`` equal to :data:`MARK`), else the default base."""
    env = os.environ if environ is None else environ
    user = env.get("NUMBA_CACHE_DIR", "")
    ours = env.get(MARK, "")
    if user and user != ours:
        base = Path(user)
    elif ours:
        base = Path(ours).parent
    else:
        base = _default_base()
    return base / f"{PREFIX}{digest()}"


def _prune(path: Path, now: float) -> None:
    """Mark ``path`` used; when it is new (the first process of these sources), also remove the
    sibling folders of other digests unused for :data:`KEEP_DAYS` days and the cache files
    numba wrote beside the kernel modules before this folder existed
    (``__pycache__/<module>.*.nbi``, ``.nbc``): a start with the folder in place only touches
    it."""
    try:
        if path.is_dir():
            os.utime(path)
            return
        path.mkdir(parents=True, exist_ok=True)
        for other in path.parent.glob(PREFIX + "*"):
            if other != path and now - other.stat().st_mtime > KEEP_DAYS * 86400.0:
                shutil.rmtree(other, ignore_errors=True)
        for rel in KERNEL_MODULES:
            mod = PACKAGE / rel
            for old in (mod.parent / "__pycache__").glob(f"{mod.stem}.*.nb[ic]"):
                old.unlink(missing_ok=True)
    except OSError:  # a read-only place: numba finds another (its own fallbacks)
        pass


def configure(environ=None) -> Path:
    """Point numba's cache at :func:`folder` (``NUMBA_CACHE_DIR`` of this process and of the
    processes it starts, and numba's configuration if numba is already imported); returns it."""
    env = os.environ if environ is None else environ
    path = folder(env)
    env["NUMBA_CACHE_DIR"] = env[MARK] = str(path)
    config = sys.modules.get("numba.core.config")
    if config is not None:
        config.CACHE_DIR = str(path)
    _prune(path, time.time())
    return path


def _cache_index(kernel) -> dict:
    """numba's cache index of ``kernel`` for its source as it is now ({signature key: data
    file}); empty when there is none, when it is stale, without numba (a plain function) or for
    an index numba cannot read."""
    try:
        return kernel._cache._cache_file._load_index()
    except Exception:  # noqa: BLE001 - no numba, or a cache of another numba: no index
        return {}


def cache_is_warm(kernels) -> bool:
    """Whether numba's disk cache holds machine code of every one of ``kernels`` for its source
    as it is now: an index file whose source stamp (the module's modification time and size) is
    the current one — numba's own test when it loads a cached kernel. A process that finds it
    so loads the kernels instead of compiling them, and several such processes started at once
    race for nothing (a sweep's workers need no warm-up run before them). False without numba
    (the numpy loops: nothing to compile) and for a cache numba cannot read."""
    return all(_cache_index(k) for k in kernels)


def load_cached(kernels) -> int:
    """Load into this process the machine code numba's disk cache holds for ``kernels``, compiling
    nothing: each signature of a kernel's index whose whole cache key (the argument types, this
    CPU, the function's bytecode) is the one this process would look up. A process forked after
    it has the kernels in memory (the workers of a sweep, forked from a server that called
    this: :mod:`slosh_cli.sweep.preload`) instead of reading them in its first run. Returns the
    number of signatures loaded; 0 with a cold cache or without numba."""
    n = 0
    for k in kernels:
        for key in _cache_index(k):
            try:
                if k._cache._index_key(key[0], k.targetctx.codegen()) == key:
                    k.compile(key[0])  # found in the cache: loaded, not compiled
                    n += 1
            except Exception:  # noqa: BLE001 - a cache of another numba: not loaded
                continue
    return n
