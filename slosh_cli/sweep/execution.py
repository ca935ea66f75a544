"""Running the cases of a sweep: a local process pool or a Dask distributed cluster
(docs/sweep.md, "Execution").

**Files.** A sweep folder holds ``cases/<hash>.h5`` (one result per case, as ``slosh run``
writes it, with the swept values in its root attributes ``sweep_*``), ``cases/<hash>.
incomplete.h5`` (a failed or interrupted case), ``sweep.json`` (the manifest: base case, axes,
every case with its values), ``sweep.log`` (one line per case run), the summary
(:mod:`slosh_cli.sweep.summary`) and ``.work/`` (the worker folders). A case runs in its
worker's own folder ``.work/<host>-<pid>-<thread>/`` and its complete file is then renamed into
``cases/`` (``os.replace``, atomic): a file in ``cases/`` named ``<hash>.h5`` is complete, and
no worker ever sees another's temporary file (``slosh_cli.io.hdf5.clean_stale_tmp`` works per
folder, by process id, which is meaningless across machines).

**Re-running** the same sweep into the same folder skips every case whose ``<hash>.h5`` is there
and complete, and runs the others again (failed, interrupted, never started). One sweep at a
time may run in a folder (a lock on ``.lock``); the worker folders of an earlier sweep that was
killed are removed when the next one starts.

**Local pool** (``workers`` processes, default the number of cores): each worker is a process
started once (``forkserver``: forked from a server process that has imported the library, so a
worker starts in milliseconds; :mod:`slosh_cli.workers`, which the ``slosh`` executable starts
before it imports the library itself), which runs one case at a time, sent by the parent through a
pipe, and sends back its record (status, error, statistics). Workers load OpenBLAS with one
thread each (``OPENBLAS_NUM_THREADS``, ``OMP_NUM_THREADS``, ``MKL_NUM_THREADS`` = 1 unless set):
N workers share N cores without oversubscribing them. A worker that dies during a case
(killed, out of memory) is replaced and its case is run again, at most :data:`MAX_ATTEMPTS`
times in all; then the case is recorded as failed. Workers end with the parent (``prctl
PR_SET_PDEATHSIG`` on Linux, and a thread watching the parent process): a parent killed by
SIGKILL leaves no worker running. On SIGINT/SIGTERM the parent sends SIGTERM to its workers
(their running cases close as ``<hash>.incomplete.h5``), writes the summary of the finished
cases and stops (exit 130 / 143).

**Dask** (``scheduler``: the address of a ``dask scheduler``): the address is checked first
(:func:`parse_scheduler`: ``tcp://HOST:PORT``, exit 2 naming the format) and the scheduler
reached within a stated time (:func:`connect`, ``--scheduler-timeout``, default
:data:`CONNECT_TIMEOUT` s: a TCP connection and, for ``tcp://``, the scheduler's first bytes —
a port that accepts but never answers is not a scheduler), before the sweep folder is made or
touched: a cluster that cannot be reached leaves nothing behind. The cases are then submitted as
one task each (:func:`execute`) and their records stream back as they finish. A worker lost during
a task is the scheduler's business: it runs the task again elsewhere (Dask's
``distributed.scheduler.allowed-failures``, 3 by default; after that the task errs with
``KilledWorker`` and the case is recorded as failed). The workers write into the sweep folder
when they see it (a shared file system: the token of ``.sweep-id`` matches); otherwise they run
the case in a temporary folder of their own and send the file back with the record. Start the
workers with ``--nthreads 1`` (one case per process; the cases of one process are run one at a
time in any case).

**Numba.** The compiled vessel kernel (:mod:`slosh_cli.kernels.compiled`) caches its
machine code on disk (the folder of :mod:`slosh_cli.kernels.jit_cache`). Workers started
together on a cold cache would each compile it (about 20 s) and write the cache at the same
time. So the parent first runs, for each run kind of the
sweep that uses the kernel (ship-only, DP, coupled), the first case of that kind shortened to a
few steps (:func:`warm_up`): the kernel is compiled once and the workers load it from the cache.
A cache that holds the kernels already needs no such run (it would cost seconds of the sweep's
wall time for nothing). A single local worker (``workers`` 1, or one case to run) has nothing
to race with and compiles or loads the kernel itself: no warm-up.
On a Dask cluster the same is done on one worker of each other host before the cases are
submitted.
"""

from __future__ import annotations

import contextlib
import copy
import json
import math
import os
import re
import secrets
import shutil
import signal
import socket
import struct
import sys
import tempfile
import threading
import time
from collections import deque
from collections.abc import Callable
from pathlib import Path

from slosh_cli.config import Case, validate
from slosh_cli.errors import SloshInputError, SloshRunError
from slosh_cli.io import interrupts
from slosh_cli.io.folders import output_folder
from slosh_cli.io.hdf5 import abort_active, incomplete_path
from slosh_cli.io.rao import write_rao
from slosh_cli.io.summary import statistics
from slosh_cli.io.sweep_files import write_manifest
from slosh_cli.kernels import step as kernel_step
from slosh_cli.layout import SWEEP_CASES, SWEEP_MANIFEST
from slosh_cli.runs import run
from slosh_cli.runs.frequency import rao_case
from slosh_cli.runs.warm import cache_is_warm
from slosh_cli.sweep.summary import summarise_sweep
from slosh_cli.workers import context as worker_context
from slosh_cli.workers import cores, server_environment

#: Sub-folders and files of a sweep folder (module docstring).
CASES, WORK, MANIFEST, LOG, TOKEN, LOCK = (
    SWEEP_CASES,
    ".work",
    SWEEP_MANIFEST,
    "sweep.log",
    ".sweep-id",
    ".lock",
)
#: Runs of one case in all when its worker process dies during it.
MAX_ATTEMPTS = 3
#: Run kinds whose runs use the compiled kernel (warmed before the workers start).
COMPILED_KINDS = ("vessel", "dp", "coupled")
#: Seconds the workers get to close their files after SIGTERM before they are killed.
STOP_GRACE = 10.0
#: Seconds to reach a Dask scheduler (``--scheduler-timeout``).
CONNECT_TIMEOUT = 10.0
#: Dask scheduler addresses: ``[scheme://]host[:port]`` (host a name, IPv4 or [IPv6]).
SCHEDULER_ADDRESS = re.compile(
    r"^(?:(?P<scheme>tcp|tls|ucx)://)?(?P<host>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+)(?::(?P<port>\d+))?/?$"
)
#: The port of a Dask scheduler when the address gives none.
DEFAULT_SCHEDULER_PORT = 8786
#: Largest first message [bytes] taken for a Dask scheduler's handshake (its few keys in
#: msgpack: a few hundred bytes). Dask's TCP messages start with their length, a native
#: unsigned 64-bit integer (``distributed/comm/tcp.py``); a server that is not a scheduler (a
#: web server's "HTTP/1.1", random bytes) gives a length of exabytes, which Dask would try to
#: allocate (a MemoryError).
MAX_HANDSHAKE = 2**20

_RUN_LOCK = threading.Lock()


# --------------------------------------------------------------------------- folder
def case_path(folder: str | Path, h: str) -> Path:
    """``<folder>/cases/<hash>.h5``."""
    return Path(folder) / CASES / f"{h}.h5"


def is_finished(folder: str | Path, h: str) -> bool:
    """Whether case ``h`` has a complete result in the sweep folder (its ``status`` attribute
    read; an unreadable file is not finished)."""
    import h5py

    p = case_path(folder, h)
    if not p.exists():
        return False
    try:
        with h5py.File(p, "r") as f:
            st = f.attrs.get("status", "")
            return (st.decode() if isinstance(st, bytes) else str(st)) == "complete"
    except OSError:
        return False


@contextlib.contextmanager
def folder_lock(folder: Path):
    """Hold the sweep folder's lock (module docstring); another sweep in it is an input error."""
    import fcntl

    path = folder / LOCK
    fh = open(path, "a+")  # noqa: SIM115 - held for the block
    try:
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise SloshInputError(
                f"{folder}: another slosh sweep is running in this folder; wait for it or "
                "give another -o folder"
            ) from None
        yield
    finally:
        fh.close()


def prepare_folder(folder: Path) -> str:
    """Create ``cases/`` and ``.work/`` (emptied: the lock is held, so no worker of an earlier
    sweep can still be writing there), write a new token into ``.sweep-id``; returns it."""
    (folder / CASES).mkdir(parents=True, exist_ok=True)
    work = folder / WORK
    if work.exists():
        shutil.rmtree(work, ignore_errors=True)
    work.mkdir(exist_ok=True)
    token = secrets.token_hex(16)
    tmp = folder / f"{TOKEN}.{os.getpid()}.tmp"
    tmp.write_text(token)
    os.replace(tmp, folder / TOKEN)
    return token


def log_line(folder: Path, text: str) -> None:
    """Append one time-stamped line to ``sweep.log``."""
    stamp = time.strftime("%Y-%m-%d %H:%M:%S")
    with open(folder / LOG, "a", encoding="utf-8") as fh:
        fh.write(f"{stamp} {text}\n")


# --------------------------------------------------------------------------- one case
def make_task(sc, folder: Path, token: str, rao: dict | None = None) -> dict:
    """The picklable task of a :class:`~slosh_cli.sweep.spec.SweepCase`: its data and text, the
    base case's path (relative files), the folder and its token, the swept values."""
    src = sc.case.source_path
    return {
        "hash": sc.hash,
        "data": sc.data,
        "text": sc.text,
        "source_path": str(src) if src is not None else None,
        "folder": str(folder),
        "token": token,
        "rao": rao,
        "attempt": 1,
        "tags": {
            "sweep_hash": sc.hash,
            "sweep_point": sc.point,
            "sweep_realisation": sc.realisation,
            "sweep_seed": sc.seed,
            "sweep_params": json.dumps(sc.params, default=str),
            "sweep_labels": json.dumps(sc.labels),
        },
        "kind": sc.kind,
    }


def _case_of(task: dict):

    case = validate(Case, copy.deepcopy(task["data"]), f"sweep case {task['hash']}")
    return case.attach_source(task.get("source_path"), task["text"])


def _shared(folder: Path, token: str) -> bool:
    try:
        return (folder / TOKEN).read_text().strip() == token
    except OSError:
        return False


def _tag(path: Path, task: dict) -> None:
    import h5py

    with h5py.File(path, "a") as f:
        for k, v in task["tags"].items():
            f.attrs[k] = v
        if task.get("rao"):
            f.attrs["sweep_rao"] = json.dumps(task["rao"])


def _run_rao(case, out: Path, opts: dict) -> None:

    base = case.base_dir
    res = rao_case(
        case,
        omega=None,
        headings_deg=list(opts.get("headings_deg") or []),
        base_dir=base,
        n_omega=int(opts.get("n_omega", 200)),
    )
    write_rao(res, out, case)


def execute(task: dict) -> dict:
    """Run one sweep case (in a local worker or a Dask worker) and return its record: ``hash``,
    ``status`` ("complete" | "failed" | "interrupted"), ``error``, ``wall_time_s``, ``stats``
    (:func:`slosh_cli.io.summary.statistics` of the complete file, as lists), ``host``,
    ``pid``, ``payload`` (the file's bytes when the worker does not share the folder, else
    None) and ``final`` (the file name in ``cases/``). Never raises for a failed case."""

    t0 = time.perf_counter()
    h = task["hash"]
    folder = Path(task["folder"])
    shared = _shared(folder, task["token"])
    host = socket.gethostname()
    if shared:
        stage = folder / WORK / f"{host}-{os.getpid()}-{threading.get_ident()}"
        stage.mkdir(parents=True, exist_ok=True)
    else:
        stage = Path(tempfile.mkdtemp(prefix="slosh-sweep-"))
    out = stage / f"{h}.h5"
    status, error = "complete", ""
    with _RUN_LOCK:
        try:
            case = _case_of(task)
            if task.get("rao"):
                _run_rao(case, out, task["rao"])
            else:
                run(case, out)
        except KeyboardInterrupt as exc:
            status, error = "interrupted", str(exc) or "interrupted"
        except (SloshRunError, SloshInputError) as exc:
            status, error = "failed", str(exc)
        except Exception as exc:  # a failed case is recorded; the sweep goes on
            status, error = "failed", f"{type(exc).__name__}: {exc}"
    produced = out if status == "complete" else incomplete_path(out)
    stats = None
    payload = None
    final = None
    if produced.exists():
        try:
            _tag(produced, task)
            if status == "complete":
                stats = [[s.key, s.quantity, s.units, *s.values()] for s in statistics(produced)]
        except Exception as exc:  # an unreadable result is a failed case
            status, error = "failed", f"reading the result failed: {type(exc).__name__}: {exc}"
            produced = out if out.exists() else produced
        final = f"{h}.h5" if status == "complete" else f"{h}.incomplete.h5"
        if shared:
            dest = folder / CASES / final
            os.replace(produced, dest)
            if status == "complete":
                with contextlib.suppress(FileNotFoundError):
                    (folder / CASES / f"{h}.incomplete.h5").unlink()
        else:
            payload = produced.read_bytes()
    if shared:
        with contextlib.suppress(OSError):
            for p in stage.iterdir():
                if p.name.startswith(f".{h}.h5."):
                    p.unlink()
            stage.rmdir()
    else:
        shutil.rmtree(stage, ignore_errors=True)
    return {
        "hash": h,
        "status": status,
        "error": error,
        "stats": stats,
        "host": host,
        "pid": os.getpid(),
        "payload": payload,
        "final": final,
        "wall_time_s": time.perf_counter() - t0,
        "attempt": task.get("attempt", 1),
    }


def store_payload(folder: Path, rec: dict) -> None:
    """Write the file a worker sent back (a worker without the shared folder) into ``cases/``,
    atomically."""
    if not rec.get("payload") or not rec.get("final"):
        return
    dest = Path(folder) / CASES / rec["final"]
    tmp = dest.with_name(f".{dest.name}.{os.getpid()}.tmp")
    tmp.write_bytes(rec["payload"])
    os.replace(tmp, dest)
    if rec["status"] == "complete":
        with contextlib.suppress(FileNotFoundError):
            (Path(folder) / CASES / f"{rec['hash']}.incomplete.h5").unlink()
    rec["payload"] = None


# --------------------------------------------------------------------------- numba warm-up
def shortened(task: dict) -> dict:
    """A copy of a task whose case runs only a few steps, writes no plots and no snapshots
    (:func:`warm_up`)."""
    t = copy.deepcopy(task)
    d = t["data"]
    sim = d.setdefault("simulation", {})
    dt = float(sim.get("dt", 0.02))
    every = int(sim.get("output_every", 1))
    sim["duration"] = 5 * dt * every
    out = d.setdefault("outputs", {})
    out["snapshots"] = []
    out["plots"] = False
    return t


def warm_up(tasks: list[dict]) -> dict:
    """Compile (or load from its cache) the numba kernel once in this process before workers
    start (module docstring): a shortened run of the first case of each run kind that uses it,
    in a temporary folder. Returns {kind: seconds}; empty when numba's cache already holds the
    kernels (:func:`slosh_cli.runs.warm.cache_is_warm`: the workers load them, there is no
    compilation to race for, and the run would only cost the sweep its seconds). A warm-up run
    that fails is ignored (the case's own run reports the error)."""

    done: dict[str, float] = {}
    if cache_is_warm():
        return done
    for task in tasks:
        kind = task.get("kind")
        if task.get("rao") or kind not in COMPILED_KINDS or kind in done:
            continue
        t0 = time.perf_counter()
        with tempfile.TemporaryDirectory(prefix="slosh-warm-") as tmp:
            try:
                run(_case_of(shortened(task)), Path(tmp) / "warm.h5")
            except Exception:  # noqa: BLE001 - only a warm-up
                pass
        done[kind] = time.perf_counter() - t0
    return done


# --------------------------------------------------------------------------- local pool
def _die_with_parent(main_pid: int) -> None:
    """End this worker when the sweep's parent process ends (module docstring)."""
    if sys.platform.startswith("linux"):
        with contextlib.suppress(Exception):
            import ctypes

            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG

    def watch() -> None:
        while True:
            time.sleep(0.5)
            try:
                os.kill(main_pid, 0)
            except ProcessLookupError:
                os._exit(1)
            except OSError:
                pass

    threading.Thread(target=watch, daemon=True, name="slosh-sweep-parent-watch").start()


def _pipelines(n_workers: int, cores: int) -> bool:
    """Whether each of ``n_workers`` local workers on ``cores`` processors pipelines a case's
    march and its outputs on two threads (:data:`slosh_cli.kernels.step.PIPELINE`): only when
    two threads per worker fit on the cores; otherwise the workers share them, and each case
    runs its march and outputs on one core, one after the other (docs/performance.md
    "Sweeps")."""
    return 2 * n_workers <= cores


def _worker_main(conn, main_pid: int, pipeline: bool = False) -> None:
    """A local worker: receive tasks, run them (:func:`execute`), send the records;
    ``pipeline``: :func:`_pipelines`."""

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides; it sends SIGTERM
    _die_with_parent(main_pid)
    kernel_step.PIPELINE = pipeline

    conn.send(("ready", os.getpid()))
    with interrupts.handled(on_abort=lambda reason: abort_active(reason)):
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        while True:
            try:
                task = conn.recv()
            except (EOFError, OSError, KeyboardInterrupt):
                return
            if task is None:
                return
            rec = execute(task)
            try:
                conn.send(("done", rec))
            except (OSError, KeyboardInterrupt):
                return
            if rec["status"] == "interrupted":
                return


class _Worker:
    def __init__(self, ctx, main_pid: int, pipeline: bool = False):
        parent, child = ctx.Pipe(duplex=True)
        self.conn = parent
        self.proc = ctx.Process(target=_worker_main, args=(child, main_pid, pipeline),
                                daemon=True, name="slosh-sweep-worker")  # fmt: skip
        with server_environment():
            self.proc.start()
        child.close()
        self.task: dict | None = None
        self.ready = False

    @property
    def pid(self) -> int | None:
        return self.proc.pid


def run_local(
    tasks: list[dict],
    workers: int,
    on_record: Callable[[dict], None],
    on_start: Callable[[dict, int], None] | None = None,
) -> None:
    """Run ``tasks`` on a pool of ``workers`` local processes (module docstring), calling
    ``on_record(record)`` as each case ends (a lost worker's case after its last attempt too).
    On KeyboardInterrupt the workers are stopped (SIGTERM, then SIGKILL after
    :data:`STOP_GRACE` s) and the interrupt goes on."""
    from multiprocessing.connection import wait

    ctx = worker_context()
    main_pid = os.getpid()
    queue = deque(tasks)
    pool: list[_Worker] = []
    n_workers = max(1, min(workers, len(tasks)))
    pipeline = _pipelines(n_workers, cores())
    failed_starts = 0
    try:
        while queue or any(w.task is not None for w in pool):
            while queue and len(pool) < n_workers:
                pool.append(_Worker(ctx, main_pid, pipeline))
            for w in pool:
                if w.ready and w.task is None and queue:
                    w.task = queue.popleft()
                    try:
                        w.conn.send(w.task)
                    except OSError:
                        pass  # the worker died: its sentinel says so below
                    if on_start is not None:
                        on_start(w.task, w.pid)
            ready = wait([w.conn for w in pool] + [w.proc.sentinel for w in pool], timeout=1.0)
            lost: list[_Worker] = []
            for w in pool:
                if w.conn in ready:
                    try:
                        msg = w.conn.recv()
                    except (EOFError, OSError):
                        lost.append(w)
                        continue
                    if msg[0] == "ready":
                        w.ready = True
                    elif msg[0] == "done":
                        w.task = None
                        on_record(msg[1])
                elif w.proc.sentinel in ready:
                    lost.append(w)
            for w in lost:
                w.proc.join(timeout=5.0)
                code = w.proc.exitcode
                pool.remove(w)
                with contextlib.suppress(Exception):
                    w.conn.close()
                t = w.task
                if t is None:
                    if not w.ready:
                        failed_starts += 1
                        if failed_starts > 2 * n_workers:
                            raise RuntimeError(
                                f"the sweep's worker processes fail to start (last exit code "
                                f"{code})"
                            )
                    continue
                why = (
                    f"signal {signal.Signals(-code).name}"
                    if code is not None and code < 0
                    else f"exit code {code}"
                )
                if t["attempt"] < MAX_ATTEMPTS:
                    t = dict(t, attempt=t["attempt"] + 1)
                    queue.appendleft(t)
                else:
                    on_record(
                        {
                            "hash": t["hash"],
                            "status": "failed",
                            "stats": None,
                            "error": f"the worker process running it died {MAX_ATTEMPTS} "
                            f"times (last: {why})",
                            "payload": None,
                            "final": None,
                            "wall_time_s": math.nan,
                            "host": "",
                            "pid": w.pid,
                            "attempt": t["attempt"],
                        }
                    )
            if not queue and all(w.task is None for w in pool):
                break
    except BaseException:
        _stop(pool)
        raise
    for w in pool:
        with contextlib.suppress(Exception):
            w.conn.send(None)
    for w in pool:
        w.proc.join(timeout=5.0)
        if w.proc.is_alive():
            w.proc.kill()
            w.proc.join()


def _stop(pool: list[_Worker]) -> None:
    """SIGTERM every worker (their running cases close as incomplete), then SIGKILL those still
    running after :data:`STOP_GRACE` seconds."""
    for w in pool:
        if w.proc.is_alive() and w.pid:
            with contextlib.suppress(ProcessLookupError):
                os.kill(w.pid, signal.SIGTERM)
    deadline = time.monotonic() + STOP_GRACE
    for w in pool:
        w.proc.join(timeout=max(0.0, deadline - time.monotonic()))
        if w.proc.is_alive():
            w.proc.kill()
            w.proc.join(timeout=5.0)


# --------------------------------------------------------------------------- dask
def parse_scheduler(address: str) -> tuple[str, str, int]:
    """(scheme, host, port) of a Dask scheduler address ``scheme://host[:port]`` (tcp, tls, ucx;
    default port :data:`DEFAULT_SCHEDULER_PORT`) or ``host:port`` (tcp); anything else — a bare
    word among them — is a :class:`SloshInputError` naming the format."""
    m = SCHEDULER_ADDRESS.match(address.strip())
    port = int(m["port"]) if m and m["port"] else DEFAULT_SCHEDULER_PORT
    bare = m is not None and not m["scheme"] and not m["port"]  # a word, not an address
    if m is None or bare or not 0 < port < 65536 or m["host"].strip(".-") == "":
        raise SloshInputError(
            f"--scheduler {address!r}: not a Dask scheduler address; give "
            f"tcp://HOST:PORT (e.g. tcp://10.0.0.5:{DEFAULT_SCHEDULER_PORT}; tls:// and "
            "ucx:// too; the port 1-65535, by default 8786) — the address `dask scheduler` "
            "prints"
        )
    return m["scheme"] or "tcp", m["host"].strip("[]"), port


def _recv(sock: socket.socket, n: int, deadline: float) -> bytes:
    """Up to ``n`` bytes from ``sock`` before the monotonic ``deadline`` (fewer: the peer
    closed or went quiet)."""
    data = b""
    while len(data) < n:
        left = deadline - time.monotonic()
        if left <= 0:
            break
        sock.settimeout(left)
        try:
            chunk = sock.recv(n - len(data))
        except (TimeoutError, OSError):
            break
        if not chunk:
            break
        data += chunk
    return data


def _probe(address: str, timeout: float) -> None:
    """Reach the scheduler's port within ``timeout`` s and, for tcp://, read its first message
    (a Dask scheduler sends its handshake as soon as a connection opens): its length prefix must
    be that of a handshake (at most :data:`MAX_HANDSHAKE`) and the message must arrive whole."""
    scheme, host, port = parse_scheduler(address)
    where = f"--scheduler {address}: cannot reach the scheduler within {timeout:g} s"
    t0 = time.monotonic()
    try:
        sock = socket.create_connection((host, port), timeout=timeout)
    except TimeoutError:
        raise SloshInputError(
            f"{where} (no answer from {host}:{port}; is the address right and the port open?)"
        ) from None
    except socket.gaierror as exc:
        raise SloshInputError(f"{where} (unknown host {host!r}: {exc.strerror or exc})") from None
    except OSError as exc:
        raise SloshInputError(f"{where} ({exc.strerror or exc})") from None
    with sock:
        if scheme != "tcp":
            return  # tls and ucx speak first from the client side
        deadline = max(t0 + timeout, time.monotonic() + 0.1)
        head = _recv(sock, 8, deadline)
        if not head:
            raise SloshInputError(
                f"{where} ({host}:{port} accepts connections but sent nothing: not a Dask "
                "scheduler?)"
            )
        (n,) = struct.unpack("Q", head) if len(head) == 8 else (0,)
        if not 0 < n <= MAX_HANDSHAKE:
            raise SloshInputError(
                f"--scheduler {address}: {host}:{port} answers, but not as a Dask scheduler (its "
                f"first bytes {head[:8]!r} are not the start of a Dask handshake); give the "
                "address `dask scheduler` prints"
            )
        if len(_recv(sock, n, deadline)) < n:
            raise SloshInputError(
                f"{where} ({host}:{port} began a message of {n} bytes and did not finish it: "
                "not a Dask scheduler, or an overloaded one?)"
            )


def connect(address: str, timeout: float = CONNECT_TIMEOUT):
    """A Dask ``Client`` of the scheduler at ``address`` (module docstring), reached within
    ``timeout`` seconds or a :class:`SloshInputError` (exit 2) saying why."""
    parse_scheduler(address)
    try:
        from distributed import Client
    except ImportError:
        raise SloshInputError(
            "--scheduler needs Dask distributed: pip install -e '.[sweep]' (or 'dask[distributed]')"
        ) from None
    _probe(address, timeout)
    box: dict = {}

    def make() -> None:
        try:
            box["client"] = Client(address, timeout=f"{timeout}s", set_as_default=False)
        except BaseException as exc:  # noqa: BLE001 - reported below as an input error
            box["error"] = exc

    worker = threading.Thread(target=make, daemon=True, name="slosh-dask-connect")
    worker.start()
    worker.join(timeout + 5.0)
    if "client" in box:
        return box["client"]
    exc = box.get("error")
    why = f"{type(exc).__name__}: {exc}" if exc is not None else "no Dask handshake"
    raise SloshInputError(
        f"--scheduler {address}: cannot reach the scheduler within {timeout:g} s ({why})"
    )


def run_dask(
    address: str, tasks: list[dict], on_record: Callable[[dict], None], folder: Path, client=None
) -> None:
    """Run ``tasks`` on the Dask cluster of the scheduler at ``address`` (module docstring);
    ``client``: the connection of :func:`connect` (made here when None)."""
    from distributed import as_completed

    if client is None:
        client = connect(address)
    futures = []
    try:
        _warm_remote(client, tasks)
        tag = secrets.token_hex(4)
        futures = [
            client.submit(execute, t, key=f"slosh-sweep-{t['hash']}-{tag}", pure=False)
            for t in tasks
        ]
        by_key = {f.key: t for f, t in zip(futures, tasks, strict=True)}
        for fut in as_completed(futures, loop=client.loop):
            try:
                rec = fut.result()
            except Exception as exc:  # KilledWorker after repeated worker deaths, ...
                t = by_key[fut.key]
                rec = {
                    "hash": t["hash"],
                    "status": "failed",
                    "stats": None,
                    "error": f"Dask: {type(exc).__name__}: {exc}",
                    "payload": None,
                    "final": None,
                    "wall_time_s": math.nan,
                    "host": "",
                    "pid": None,
                    "attempt": 1,
                }
            store_payload(folder, rec)
            on_record(rec)
            fut.release()
    except BaseException:
        with contextlib.suppress(Exception):
            client.cancel(futures)
        raise
    finally:
        with contextlib.suppress(Exception):
            client.close()


def _warm_remote(client, tasks: list[dict]) -> None:
    """Warm the kernel's cache on one worker of each host other than this one."""
    short = [shortened(t) for t in tasks]
    kinds = {t.get("kind") for t in short}
    if not kinds & set(COMPILED_KINDS):
        return
    here = {"127.0.0.1", "localhost", socket.gethostname()}
    with contextlib.suppress(OSError):
        here.add(socket.gethostbyname(socket.gethostname()))
    hosts: dict[str, str] = {}
    for addr in client.scheduler_info().get("workers", {}):
        host = addr.split("://")[-1].rsplit(":", 1)[0]
        if host not in here:
            hosts.setdefault(host, addr)
    if hosts:
        first = []
        seen = set()
        for t in short:
            if t.get("kind") in COMPILED_KINDS and t["kind"] not in seen:
                seen.add(t["kind"])
                first.append(t)
        client.run(warm_up, first, workers=list(hosts.values()))


@contextlib.contextmanager
def _closing(client):
    try:
        yield client
    finally:
        if client is not None:
            with contextlib.suppress(Exception):
                client.close()


# --------------------------------------------------------------------------- the sweep
def run_sweep(
    cases: list,
    folder: str | Path,
    spec,
    base_case: str | Path,
    workers: int | None = None,
    scheduler: str | None = None,
    rao: dict | None = None,
    progress: Callable[[int, int, dict], None] | None = None,
    on_plan: Callable[[int, int], None] | None = None,
    scheduler_timeout: float = CONNECT_TIMEOUT,
) -> dict:
    """Run the validated ``cases`` (:func:`slosh_cli.sweep.spec.build_cases` of ``spec`` on
    ``base_case``) into the sweep folder ``folder`` and write its summary (module docstring;
    :func:`slosh_cli.sweep.summary.summarise_sweep`). ``workers``: local processes (default
    the number of cores); ``scheduler``: a Dask scheduler address instead, reached within
    ``scheduler_timeout`` s before the folder is touched (:func:`connect`); ``rao``: run ``slosh
    rao`` for every case ({"n_omega", "headings_deg"}) instead of a time-domain run.
    ``on_plan(n_to_run, n_skipped)`` is called once before the runs, ``progress(done, total,
    record)`` after each case. Returns {"summary", "records" (hash → record of the cases run),
    "ran" (their hashes), "skipped" (finished before), "failed" (hashes), "warm_up"
    ({kind: s})}. On KeyboardInterrupt the summary of the finished cases is written first."""

    # the cluster first: one that cannot be reached leaves no folder, lock or manifest behind
    client = connect(scheduler, scheduler_timeout) if scheduler and cases else None
    try:
        folder = output_folder(folder, "-o/--output-dir")
    except BaseException:
        if client is not None:
            with contextlib.suppress(Exception):
                client.close()
        raise
    workers = workers or cores()
    with folder_lock(folder), _closing(client):
        token = prepare_folder(folder)
        write_manifest(
            folder,
            {
                "kind": "slosh sweep",
                "case": str(Path(base_case).resolve()),
                "case_name": cases[0].case.name if cases else "",
                "mode": spec.mode,
                "seeds": spec.seeds,
                "rao": rao,
                "axes": [
                    {"key": a.key, "values": list(a.values), "labels": list(a.labels)}
                    for a in spec.axes
                ],
                "cases": [
                    {
                        "hash": c.hash,
                        "point": c.point,
                        "realisation": c.realisation,
                        "seed": c.seed,
                        "params": c.params,
                        "labels": c.labels,
                        "kind": c.kind,
                    }
                    for c in cases
                ],
            },
        )
        unique: dict[str, object] = {}
        for c in cases:
            unique.setdefault(c.hash, c)
        todo = [c for h, c in unique.items() if not is_finished(folder, h)]
        skipped = len(unique) - len(todo)
        log_line(
            folder,
            f"sweep of {base_case}: {len(unique)} case(s), {skipped} finished "
            f"before, {len(todo)} to run",
        )
        if on_plan is not None:
            on_plan(len(todo), skipped)
        tasks = [make_task(c, folder, token, rao) for c in todo]
        warm: dict[str, float] = {}
        records: dict[str, dict] = {}

        def on_record(rec: dict) -> None:
            records[rec["hash"]] = rec
            err = f": {rec['error']}" if rec.get("error") else ""
            log_line(
                folder,
                f"{rec['hash']} {rec['status']} in {rec['wall_time_s']:.3g} s "
                f"(attempt {rec.get('attempt', 1)}, {rec.get('host', '')} pid "
                f"{rec.get('pid')}){err}",
            )
            if progress is not None:
                progress(len(records), len(tasks), rec)

        interrupted: BaseException | None = None
        try:
            if tasks and (scheduler or min(workers, len(tasks)) > 1):
                warm = warm_up(tasks)  # one local worker compiles alone: no race to avoid
            if tasks and scheduler:
                run_dask(scheduler, tasks, on_record, folder, client=client)
            elif tasks:
                run_local(tasks, workers, on_record)
        except KeyboardInterrupt as exc:
            interrupted = exc
            log_line(folder, f"interrupted after {len(records)} of {len(tasks)} case(s)")
        summary = summarise_sweep(folder, records)
        with contextlib.suppress(OSError):
            (folder / WORK).rmdir()
        if interrupted is not None:
            raise interrupted
    failed = [h for h, r in records.items() if r["status"] != "complete"]
    return {
        "summary": summary,
        "records": records,
        "ran": list(records),
        "skipped": skipped,
        "failed": failed,
        "warm_up": warm,
        "folder": folder,
    }
