"""HDF5 result files (docs/tank_response.md §5, docs/vessel.md), written atomically and in chunks.

The file is written under a temporary name ``.<case>.h5.<pid>.tmp`` in the output folder and
renamed to ``<case>.h5`` only when the run completes (root attribute ``status = "complete"``).
A run that stops early is closed and renamed ``<case>.incomplete.h5``; a file named ``<case>.h5``
is never left incomplete. Its ``status`` says why: ``"incomplete"`` — interrupted (SIGINT,
SIGTERM: :mod:`slosh_cli.io.interrupts`); ``"failed"`` — an error, among them a result that left its
physical range (:mod:`slosh_cli.io.bounds`, checked at every appended block: the rows before the
first bad one are kept); the attribute ``error`` gives the reason. Histories are resizable
chunked datasets appended block by block (the chunks go to the file as they fill, so a long run
never holds its field history in memory) and flushed every ``flush_every`` rows but at most every
:data:`FLUSH_SECONDS` of wall time (a flush every 4 096 rows cost a 3-hour coupled storm 1.8 s of
its output thread, most of it in the kernel, and made the writes of its last hour 2–5 times
slower; docs/performance.md). Each history keeps :data:`CACHE_CHUNKS` chunks in HDF5's chunk
cache (:func:`chunk_cache`): a block is appended once and never read back, so a larger cache only
holds chunks already written — HDF5 2's default of 8 MiB per dataset held ≈ 200 MiB of a 3-hour
coupled storm's rows in memory (docs/performance.md, "Peak memory"). Temporary files left by
killed runs (a pid that no longer runs) are removed when the next run in that folder starts.

**A full disk** stops the run cleanly: before every block the writer asks the file system for
its free space (:func:`free_bytes`) and stops with :class:`~slosh_cli.errors.SloshDiskFullError`
("disk full at t = …") when the block, the chunks HDF5 may still hold in its cache and the
metadata of closing (:data:`DISK_SLACK`) would not fit: the file is then closed readable as
``<case>.incomplete.h5`` with the rows written so far. A disk filled by something else between
two blocks makes HDF5's own write fail — often inside the release of a dataset handle, where
h5py can only print it ("Exception ignored in ObjectID.__dealloc__"): the writer catches those
reports (``sys.unraisablehook``) and stops at its next block. The data HDF5 held may be lost (a
failed chunk write leaves zeros behind), so the file is emptied (its space freed), closed if
HDF5 still can, and removed; the error says so. A file HDF5 could not close makes the
interpreter crash at exit (HDF5's own clean-up flushes it again): :func:`unclosed` lists them,
and ``slosh`` then ends without that clean-up (``os._exit``, the exit code kept).

Layout: root attrs ``version``, ``case_yaml``, ``resolved_case`` (JSON of the validated case with
its units), ``seed``, ``status``, ``error`` (not complete), ``time_reached`` (s, the last time
written), ``warnings`` (list of strings: :meth:`ResultWriter.warn`, the range warnings of
:mod:`slosh_cli.io.bounds` and the validity of linear sloshing of :mod:`slosh_cli.io.validity`,
which also writes the attributes ``linear_validity_*`` of each tank group when the file is
closed), ``wall_time_s``, ``frames``; the group ``/case`` with the same
``yaml`` and ``resolved`` attributes; ``/time`` (N) s;
``/tanks/<name>/<history>`` (N × …) with ``units`` and ``long_name``; static datasets
``free_surface_xy``, ``probe_xy``, ``wall_xyz`` and ``wall_pressure_hydrostatic``.

Every dataset carries HDF5 dimension scales (the netCDF-4 conventions) named by the table of
:mod:`slosh_cli.io.labels` (``dims=`` of :meth:`ResultWriter.create`,
:meth:`~ResultWriter.add_static` and :meth:`~ResultWriter.extend_field`): ``/time`` is the
``time`` scale, the labels (``/dof``, ``/xy`` …) and indices (``/probe`` …) are created at the
root when first needed, the per-tank ones (``surface_point``, ``wall_point``, ``field_time``) in
the tank's group; so ``xarray.open_dataset(path, engine="h5netcdf", group=...)`` reads the file
with named dimensions (docs/results.md).
"""

from __future__ import annotations

import contextlib
import errno
import json
import math
import os
import re
import sys
import threading
import time
from pathlib import Path

import h5py
import numpy as np

from slosh_cli import layout
from slosh_cli.config.fields import units_of
from slosh_cli.constants import __version__
from slosh_cli.errors import SloshDiskFullError, SloshDivergenceError
from slosh_cli.io import interrupts, labels
from slosh_cli.io.bounds import FINITE, Bound, default_bound
from slosh_cli.io.validity import Moments, time_domain_validity

FRAMES = layout.FRAMES


def _described(name: str, units: str | None = None, long_name: str | None = None):
    """(units, long name) of dataset ``name``: as given, else from the result layout."""
    if units is None or long_name is None:
        s = layout.spec(name)
        units = s.units if units is None else units
        long_name = s.long_name if long_name is None else long_name
    return units, long_name


def resolved_case_json(case) -> str:
    """The validated case with its units, as JSON (inf kept as Infinity)."""

    def clean(v):
        if isinstance(v, float) and not math.isfinite(v):
            return "inf" if v > 0 else ("-inf" if v < 0 else "nan")
        if isinstance(v, dict):
            return {k: clean(x) for k, x in v.items()}
        if isinstance(v, list | tuple):
            return [clean(x) for x in v]
        return v

    return json.dumps({"values": clean(case.model_dump()), "units": units_of(case)}, default=str)


@contextlib.contextmanager
def complete_file(path, run_kind: str, case):
    """An HDF5 result file written whole or not at all: ``with complete_file(path, kind, case)
    as f:`` yields the file open under a temporary name beside ``path``, with the root
    attributes every result carries (``version``, ``run_kind``, ``status`` complete,
    ``case_yaml``, ``resolved_case``, ``case_name``), and renames it to ``path`` when the block
    ends; an exception removes it. For the files written in one go (``slosh rao``,
    ``capability``, ``operability``); a run's file is :class:`ResultWriter`'s."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with h5py.File(tmp, "w") as f:
            f.attrs["version"] = __version__
            f.attrs["run_kind"] = run_kind
            f.attrs["status"] = "complete"
            f.attrs["case_yaml"] = case.source_text or ""
            f.attrs["resolved_case"] = resolved_case_json(case)
            f.attrs["case_name"] = case.name
            yield f
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def incomplete_path(path: Path) -> Path:
    """``<case>.incomplete.h5`` next to ``<case>.h5``."""
    return path.with_name(path.stem + ".incomplete.h5")


#: Shortest wall time [s] between two flushes of a result file (:meth:`ResultWriter.append`).
FLUSH_SECONDS = 5.0
#: Chunks of each history HDF5 keeps in its chunk cache while a run appends (module docstring):
#: a block of rows spans a few chunks, written as they fill; the partly filled last one stays for
#: the next block. One: the disk-full margin counts every cached chunk as unwritten, and with 4
#: a 3 MB disk was "full" before the first block (tests/cli/test_robustness.py).
CACHE_CHUNKS = 1


def put_rows(d: h5py.Dataset, n0: int, rows: np.ndarray) -> None:
    """Extend the resizable dataset ``d`` to n0 + len(rows) rows and write ``rows`` (n × its row
    shape) from row n0 — ``d.resize`` and ``d[n0:] = rows`` by HDF5's own calls
    (``H5Dset_extent``, a hyperslab, ``H5Dwrite``): h5py's slicing costs ≈ 0.2 ms per call, and
    a 3-hour DP storm makes ≈ 8 000 of them (docs/performance.md, "The serial part and the
    output thread")."""
    tail = d.id.shape[1:]  # its row shape: a row of (n,) goes to a dataset of (N, 1) as before
    a = np.ascontiguousarray(rows, dtype=np.float64).reshape((len(rows), *tail))
    d.id.set_extent((n0 + len(a), *tail))
    if a.size:
        space = d.id.get_space()
        space.select_hyperslab((n0,) + (0,) * (a.ndim - 1), a.shape)
        d.id.write(h5py.h5s.create_simple(a.shape), space, a)


def chunk_cache(chunks: tuple[int, ...], itemsize: int = 8) -> dict:
    """The chunk-cache settings (``rdcc_nbytes``, ``rdcc_nslots``) of a dataset of ``chunks``
    appended block by block: :data:`CACHE_CHUNKS` chunks (module docstring)."""
    nbytes = CACHE_CHUNKS * itemsize * int(np.prod(chunks, dtype=np.int64))
    return {"rdcc_nbytes": max(nbytes, 4096), "rdcc_nslots": 101}


#: Temporary result names: ``.<case>.h5.<pid>.tmp``.
TMP_NAME = re.compile(r"^\.(?P<name>.+\.h5)\.(?P<pid>\d+)\.tmp$")

#: Room [bytes] kept free beyond a block and the chunks in HDF5's cache: the metadata written
#: when the file is closed (object headers, chunk indices, attributes, the warnings).
DISK_SLACK = 2**18

_ACTIVE: list[ResultWriter] = []
#: Files HDF5 could not close after a write failed for lack of space (:func:`unclosed`).
_UNCLOSED: list[Path] = []


def unclosed() -> list[Path]:
    """The result files of this process HDF5 could not close (module docstring): the process
    must end without the library's clean-up at exit (``os._exit``), which would crash on them."""
    return list(_UNCLOSED)


_ACTIVE_LOCK = threading.Lock()


def _alive(pid: int) -> bool:
    """Whether process ``pid`` exists (another user's process counts as alive)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    except OSError:
        return True
    return True


def clean_stale_tmp(folder: str | Path) -> list[Path]:
    """Remove the temporary result files ``.<case>.h5.<pid>.tmp`` of ``folder`` whose process no
    longer runs (a run killed by SIGKILL or a power cut cannot remove its own); returns them."""
    removed = []
    folder = Path(folder)
    if not folder.is_dir():
        return removed
    for p in folder.iterdir():
        m = TMP_NAME.match(p.name)
        if m is None:
            continue
        pid = int(m["pid"])
        if pid == os.getpid() or _alive(pid):
            continue
        try:
            p.unlink()
        except OSError:
            continue
        removed.append(p)
    return removed


def free_bytes(folder: str | Path) -> float:
    """Bytes free for this user on the file system of ``folder`` (inf when it cannot tell)."""
    try:
        st = os.statvfs(folder)
    except (OSError, AttributeError):
        return math.inf
    return float(st.f_bavail) * float(st.f_frsize)


def is_disk_full(exc: BaseException) -> bool:
    """Whether ``exc`` is a write that failed for lack of space (ENOSPC, EDQUOT; HDF5 reports it
    as an OSError or RuntimeError naming errno 28)."""
    if getattr(exc, "errno", None) in (errno.ENOSPC, errno.EDQUOT):
        return True
    text = str(exc)
    return "No space left on device" in text or "errno = 28" in text or "Disk quota" in text


def _strings(values) -> np.ndarray:
    return np.array(list(values), dtype=h5py.string_dtype())


def abort_active(reason: str) -> list[Path]:
    """Close every result file being written by this process as ``incomplete`` with ``reason``
    (from the interrupt watcher thread, :mod:`slosh_cli.io.interrupts`); returns their paths."""
    with _ACTIVE_LOCK:
        writers = list(_ACTIVE)
    out = []
    for w in writers:
        w._finalize("incomplete", reason)
        if w.final_path is not None:
            out.append(w.final_path)
    return out


class ResultWriter:
    """Context manager writing one run. ``path``: the final ``<case>.h5``.

    Use: ``with ResultWriter(path, case) as w: w.add_static(...); w.create(...); w.append(...)``.
    Every appended block is checked against the bounds of its datasets (:meth:`create`); a bad
    row raises :class:`~slosh_cli.errors.SloshDivergenceError`. After the block: ``status``
    ("complete" | "incomplete" | "failed"), ``final_path``, ``warnings`` and ``removed_tmp`` (the
    stale temporary files removed from the folder).
    """

    def __init__(self, path: Path, case=None, flush_every: int = 512, attrs: dict | None = None):
        self.path = Path(path)
        self.case = case
        self.flush_every = flush_every
        self.extra = attrs or {}
        self.tmp = self.path.with_name(f".{self.path.name}.{os.getpid()}.tmp")
        self.status: str | None = None
        self.error: str | None = None
        self.final_path: Path | None = None
        self.warnings: list[str] = []
        self.removed_tmp: list[Path] = []
        self._f: h5py.File | None = None
        self._since_flush = 0
        self._last_flush = time.perf_counter()
        self._n = 0
        self._t_last = math.nan
        self._t0 = time.perf_counter()
        self._bounds: dict[str, Bound] = {}
        self._extremes: dict[str, list] = {}
        self._moments = Moments()  # what the validity assessment of the close takes
        self._lock = threading.RLock()
        self._datasets: dict[str, h5py.Dataset] = {}  # open handles: no lookup per block
        self._cached = 0  # bytes HDF5 may hold unwritten: its chunk cache per history
        self._broken = False  # a write failed for lack of space: the file cannot be trusted

    # ------------------------------------------------------------------ lifecycle
    def __enter__(self) -> ResultWriter:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.removed_tmp = clean_stale_tmp(self.path.parent)
        f = h5py.File(self.tmp, "w")
        self._f = f
        self._hook, self._excepthook = sys.unraisablehook, sys.excepthook
        sys.unraisablehook, sys.excepthook = self._unraisable, self._except
        with _ACTIVE_LOCK:
            _ACTIVE.append(self)
        try:
            self._start(f)
        except BaseException as exc:  # closed (or removed) here: no __exit__ follows
            self.__exit__(type(exc), exc, exc.__traceback__)
            raise
        return self

    def _start(self, f) -> None:
        """The root attributes, the case and ``/time`` of a new file."""
        self._room(0.0, 0.0)
        f.attrs["version"] = __version__
        f.attrs["status"] = "incomplete"
        f.attrs["frames"] = FRAMES
        f.attrs["warnings"] = _strings(self.warnings)
        if self.case is not None:
            f.attrs["case_yaml"] = self.case.source_text or ""
            f.attrs["resolved_case"] = resolved_case_json(self.case)
            f.attrs["seed"] = int(self.case.simulation.seed)
            f.attrs["case_name"] = self.case.name
            g = f.create_group("case")  # the YAML as given and the resolved values
            g.attrs["yaml"] = f.attrs["case_yaml"]
            g.attrs["resolved"] = f.attrs["resolved_case"]
        for k, v in self.extra.items():
            f.attrs[k] = v
        t = f.create_dataset("time", shape=(0,), maxshape=(None,), dtype="f8", chunks=(1024,),
                             **chunk_cache((1024,)))  # fmt: skip
        t.attrs["units"], t.attrs["long_name"] = _described("time")
        labels.make_coordinate(t, "time")
        self._datasets["time"] = t
        self._cached += CACHE_CHUNKS * 8 * 1024

    def __exit__(self, exc_type, exc, tb) -> bool:
        with interrupts.deferred():
            signalled = interrupts.pending() is not None
            if exc_type is None and not signalled:
                status, error = "complete", None
            elif exc_type is None or issubclass(exc_type, KeyboardInterrupt):
                status, error = "incomplete", (str(exc) if exc else "") or interrupts.describe()
            else:
                status, error = "failed", f"{exc_type.__name__}: {exc}"
            self._finalize(status, error)
        if exc_type is None and status == "incomplete":
            raise KeyboardInterrupt(error)  # a signal some library swallowed: stop here
        return False

    def _finalize(self, status: str, error: str | None) -> None:
        """Close the file with ``status`` and rename it (once; from any thread). A close that
        fails for lack of space removes the file (:meth:`_discard`) and raises
        :class:`~slosh_cli.errors.SloshDiskFullError`."""
        with self._lock:
            f = self._f
            if f is None:
                return
            if self._broken:
                self._discard(f, error)
                return
            self._f = None
            self._datasets.clear()
            ok = status == "complete"
            closed = False
            try:
                # flush before closing: a write that fails for lack of space fails here, with
                # the file still open, so that it can be emptied and closed (a failed close
                # leaves HDF5 a file it crashes on at exit)
                f.flush()
                for msg in self._range_warnings(f):
                    self._add_warning(msg, f)
                for msg in self._validity_warnings(f):
                    self._add_warning(msg, f)
                labels.finish(f)
                f.attrs["status"] = status
                f.attrs["wall_time_s"] = time.perf_counter() - self._t0
                f.attrs["time_reached"] = self._t_last
                if error is not None:
                    if not math.isnan(self._t_last):
                        error = f"{error} (results written up to t = {self._t_last:.6g} s)"
                    f.attrs["error"] = error
                f.close()
                closed = True
            except Exception as exc:
                if not (is_disk_full(exc) or self._broken):
                    raise
                full = self._failed_write(exc, self._t_last)
                self._discard(f, str(full))
                raise full from None
            finally:
                self._restore_hook()
                with _ACTIVE_LOCK:
                    if self in _ACTIVE:
                        _ACTIVE.remove(self)
                if not self._broken:
                    self.status = status if closed or not ok else "failed"
                    self.error = error
                if self._broken:
                    pass  # removed by _discard
                elif ok and closed:  # never a <case>.h5 whose status could not be set
                    os.replace(self.tmp, self.path)
                    self.final_path = self.path
                    stale = incomplete_path(self.path)
                    if stale.exists():
                        stale.unlink()
                elif self.tmp.exists():
                    with contextlib.suppress(Exception):
                        f.close()
                    self.final_path = incomplete_path(self.path)
                    os.replace(self.tmp, self.final_path)

    def _unraisable(self, u) -> None:
        """``sys.unraisablehook`` while the file is open: a write that failed for lack of space
        inside the release of an HDF5 handle marks the file broken (module docstring); the rest
        goes to the previous hook."""
        if is_disk_full(u.exc_value):
            self._broken = True
            return
        self._hook(u)

    def _except(self, kind, value, tb) -> None:
        """``sys.excepthook`` while the file is open: h5py prints the traceback of a failed
        release itself (Cython's full-traceback report) through it; the same filter."""
        if is_disk_full(value):
            self._broken = True
            return
        self._excepthook(kind, value, tb)

    def _restore_hook(self) -> None:
        if sys.unraisablehook == self._unraisable:
            sys.unraisablehook = self._hook
        if sys.excepthook == self._except:
            sys.excepthook = self._excepthook

    def _check_broken(self, t0: float) -> None:
        if self._broken:
            raise self._failed_write(OSError(errno.ENOSPC, "No space left on device"), t0)

    def _discard(self, f, error: str | None) -> None:
        """Close and remove a file a failed write left untrustworthy (module docstring): empty
        it first (its space freed, HDF5's close then succeeds), hide HDF5's reports of the
        chunks it could not write."""
        self._f = None
        try:
            with contextlib.suppress(OSError):
                os.truncate(self.tmp, 0)  # first: every handle HDF5 closes below may flush
            self._datasets.clear()
            try:
                f.close()
            except Exception:  # noqa: BLE001 - HDF5 cannot close it: end without its clean-up
                _UNCLOSED.append(self.tmp)
            with contextlib.suppress(OSError):
                self.tmp.unlink()
        finally:
            self._restore_hook()
            with _ACTIVE_LOCK:
                if self in _ACTIVE:
                    _ACTIVE.remove(self)
        self.status, self.error, self.final_path = "failed", error, None

    def _fit(self, row_bytes: float, n: int) -> tuple[int, float, float]:
        """(rows, free, needed): how many of ``n`` rows of ``row_bytes`` each fit on the disk
        beside the chunks in HDF5's cache and :data:`DISK_SLACK` (module docstring), the free
        bytes and the bytes all ``n`` rows need."""
        free = free_bytes(self.tmp.parent)
        need = n * float(row_bytes) + self._cached + DISK_SLACK
        if free >= need:
            return n, free, need
        room = free - self._cached - DISK_SLACK
        return (max(0, min(n, int(room // row_bytes))) if row_bytes > 0 else 0), free, need

    def _room(self, nbytes: float, t0: float) -> None:
        """Stop with :class:`SloshDiskFullError` before writing ``nbytes`` that do not fit."""
        fit, free, need = self._fit(float(nbytes), 1)
        if not fit:
            raise self._disk_full(t0, free, need)

    def _disk_full(self, t0: float, free: float, need: float) -> SloshDiskFullError:
        kept = (
            "nothing was written yet"
            if math.isnan(self._t_last)
            else f"the rows up to t = {self._t_last:.6g} s are kept"
        )
        where = f" at t = {t0:.6g} s" if math.isfinite(t0) else ""
        return SloshDiskFullError(
            f"disk full{where} writing {self.path.name} in {self.path.parent} "
            f"({_mib(free)} free, ≈ {_mib(need)} needed to go on); {kept} in the partial "
            "result; free some space and run again",
            time=t0,
        )

    def _failed_write(self, exc: BaseException, t0: float) -> BaseException:
        """The exception to raise for a write that failed: a full disk marks the file broken
        (removed when it is closed) and becomes :class:`SloshDiskFullError`."""
        if not is_disk_full(exc):
            return exc
        self._broken = True
        return SloshDiskFullError(
            f"disk full at t = {t0:.6g} s writing {self.path.name} in {self.path.parent} "
            f"({exc.strerror if isinstance(exc, OSError) and exc.strerror else 'no space left'}): "
            "the file system ran out of space inside HDF5's write, which may have lost rows "
            "already written, so the partial result was removed; free some space and run again",
            time=t0,
        )

    # ------------------------------------------------------------------ content
    @property
    def file(self) -> h5py.File:
        assert self._f is not None, "use the writer as a context manager"
        return self._f

    def warn(self, message: str) -> None:
        """Record a warning about the run: the root attribute ``warnings`` (list of strings),
        kept in an incomplete file as well; ``slosh run`` prints them."""
        with self._lock:
            self._add_warning(message, self._f)

    def _add_warning(self, message: str, f) -> None:
        if message not in self.warnings:
            self.warnings.append(str(message))
        if f is not None:
            f.attrs["warnings"] = _strings(self.warnings)

    def add_static(
        self,
        name: str,
        data,
        units: str | None = None,
        long_name: str | None = None,
        dims: tuple[str, ...] | None = None,
    ) -> None:
        """A dataset written once (coordinates, hydrostatic fields). ``units``, ``long_name``
        and ``dims`` (the names of its axes, attached as dimension scales) default to the
        result layout's entry of ``name`` (:func:`slosh_cli.layout.spec`)."""
        units, long_name = _described(name, units, long_name)
        data = np.asarray(data)
        self._check_broken(0.0 if math.isnan(self._t_last) else self._t_last)
        self._room(data.nbytes, 0.0 if math.isnan(self._t_last) else self._t_last)
        try:
            d = self.file.create_dataset(name, data=data)
            d.attrs["units"] = units
            d.attrs["long_name"] = long_name
            labels.attach(self.file, name, dims)
        except (OSError, RuntimeError) as exc:
            raise self._failed_write(exc, self._t_last) from exc

    def create(
        self,
        name: str,
        row_shape: tuple[int, ...],
        units: str | None = None,
        long_name: str | None = None,
        bound: Bound | None = None,
        dims: tuple[str, ...] | None = None,
    ) -> None:
        """A resizable history dataset of rows of ``row_shape``. ``bound``: the physical range
        its rows are checked against at every :meth:`append` (default
        :func:`slosh_cli.io.bounds.default_bound` of ``name`` and the case: at least finite).
        ``units``, ``long_name`` and ``dims`` (the names of its axes, rows first, attached as
        dimension scales) default to the result layout's entry of ``name``
        (:func:`slosh_cli.layout.spec`; rows ``time``)."""
        units, long_name = _described(name, units, long_name)
        rows = max(1, min(1024, (1 << 20) // max(8 * int(np.prod(row_shape, dtype=int)), 1)))
        chunks = (rows, *row_shape) if all(row_shape) else None
        d = self.file.create_dataset(
            name,
            shape=(0, *row_shape),
            maxshape=(None, *row_shape),
            dtype="f8",
            chunks=chunks,
            **(chunk_cache(chunks) if chunks is not None else {}),
        )
        d.attrs["units"] = units
        d.attrs["long_name"] = long_name
        labels.attach(self.file, name, dims)
        self._set_bound(name, bound)
        self._datasets[name] = d  # this handle: its chunk cache (a reopened one has HDF5's)
        if d.chunks is not None:
            self._cached += CACHE_CHUNKS * 8 * int(np.prod(d.chunks, dtype=np.int64))

    def _dataset(self, name: str) -> h5py.Dataset:
        d = self._datasets.get(name)
        if d is None:
            d = self._datasets[name] = self.file[name]
        return d

    def _set_bound(self, name: str, bound: Bound | None) -> None:
        self._bounds[name] = bound if bound is not None else default_bound(name, self.case)

    def extend_field(
        self,
        group: str,
        t: np.ndarray,
        fields: dict[str, np.ndarray],
        dims: dict[str, tuple[str, ...]] | None = None,
    ) -> None:
        """Append rows of fields written at their own stride (``group``/``field_time`` [s] and
        ``group``/<name>), e.g. the free-surface elevation of a coupled run; checked like
        :meth:`append`. ``dims``: {name: the names of its axes} (default:
        :func:`slosh_cli.io.labels.dims_of`, rows ``field_time``), attached as dimension scales
        when the fields are created."""
        interrupts.check()
        with self._lock:
            f = self.file
            tname = f"{group}/field_time"
            if tname not in f:
                d = f.create_dataset(tname, shape=(0,), maxshape=(None,), dtype="f8",
                                     chunks=(1024,), **chunk_cache((1024,)))  # fmt: skip
                self._datasets[tname] = d
                s = layout.spec(tname)
                d.attrs["units"] = s.units
                d.attrs["long_name"] = s.long_name
                labels.make_coordinate(d, "field_time")
                for k, v in fields.items():
                    kd = (dims or {}).get(k) or layout.dims_of(f"{group}/{k}", rows="field_time")
                    self.create(f"{group}/{k}", np.shape(v)[1:], dims=kd)
            t = np.asarray(t, dtype=float)
            bad = None
            for k, block in fields.items():
                found = self._first_bad(f"{group}/{k}", block)
                if found is not None and (bad is None or found[0] < bad[0]):
                    bad = (found[0], f"{group}/{k}", *found[1:])
            keep = len(t) if bad is None else bad[0]
            t0 = float(t[0]) if len(t) else self._t_last
            self._check_broken(t0)
            row = 8.0 * (1 + sum(np.prod(np.shape(v)[1:], dtype=int) for v in fields.values()))
            fit, free, need = self._fit(row, keep)
            full = None
            if fit < keep:
                full = (float(t[fit]), free, need)
                keep, bad = fit, None
            with interrupts.deferred():
                items = [(tname, t), *((f"{group}/{k}", v) for k, v in fields.items())]
                try:
                    for name, block in items:
                        d = self._dataset(name)
                        put_rows(d, d.id.shape[0], np.asarray(block)[:keep])
                        if name != tname:
                            self._track(name, t[:keep], np.asarray(block)[:keep])
                except (OSError, RuntimeError) as exc:
                    raise self._failed_write(exc, t0) from exc
            if full is not None:
                raise self._disk_full(*full)
            if bad is not None:
                f.flush()
                raise self._divergence(t, *bad)

    def append(self, t: np.ndarray, rows: dict[str, np.ndarray]) -> None:
        """Append a block: ``t`` (n,) and ``rows`` {dataset path: (n × row_shape)}.

        Each block is checked first: a pending SIGINT/SIGTERM raises ``KeyboardInterrupt``; a
        row with a non-finite value or a value beyond its dataset's bound (:meth:`create`)
        raises :class:`~slosh_cli.errors.SloshDivergenceError` naming the dataset, the column,
        the time and the step, after the rows before it are written."""
        interrupts.check()
        with self._lock:
            f = self.file
            t = np.asarray(t, dtype=float)
            n = len(t)
            bad = None  # (row, name, column, value, limit)
            tb = ~np.isfinite(t)
            if tb.any():
                r = int(np.argmax(tb))
                bad = (r, "time", 0, float(t[r]), math.inf)
            for name, block in rows.items():
                found = self._first_bad(name, block)
                if found is not None and (bad is None or found[0] < bad[0]):
                    bad = (found[0], name, *found[1:])
            keep = n if bad is None else bad[0]
            full = None
            if n:
                self._check_broken(float(t[0]))
            if keep:
                row = 8.0 * (1 + sum(np.prod(np.shape(b)[1:], dtype=int) for b in rows.values()))
                fit, free, need = self._fit(row, keep)
                if fit < keep:
                    full = (float(t[fit]), free, need)
                    keep, bad = fit, None
            if keep:
                try:
                    self._write(t, rows, keep)
                except (OSError, RuntimeError) as exc:
                    raise self._failed_write(exc, float(t[0])) from exc
            if full is not None:
                raise self._disk_full(*full)
            if bad is not None:
                f.flush()
                raise self._divergence(t, *bad)
        interrupts.check()  # a signal that came while the block was written

    def _write(self, t: np.ndarray, rows: dict, keep: int) -> None:
        """Write the first ``keep`` rows of a block; a signal cannot cut it (every dataset of a
        file has the same number of rows)."""
        f = self.file
        with interrupts.deferred():
            n0 = self._n
            put_rows(self._dataset("time"), n0, t[:keep])
            for name, block in rows.items():
                put_rows(self._dataset(name), n0, np.asarray(block)[:keep])
                self._track(name, t[:keep], block[:keep])
            self._n += keep
            self._t_last = float(t[keep - 1])
            self._since_flush += keep
            now = time.perf_counter()
            if self._since_flush >= self.flush_every and now - self._last_flush >= FLUSH_SECONDS:
                f.flush()
                self._since_flush = 0
                self._last_flush = now

    def _first_bad(self, name: str, block) -> tuple | None:
        """(row, column, value, limit) of the first row of ``block`` out of range, or None."""
        x = np.asarray(block, dtype=float)
        if x.size == 0:
            return None
        x = x.reshape(len(x), -1)
        bound = self._bounds.get(name, FINITE)
        lim = np.asarray(bound.limit, dtype=float)
        if lim.ndim and lim.size != x.shape[1]:
            lim = np.full(x.shape[1], float(np.max(lim)))
        with np.errstate(invalid="ignore"):
            ok = np.abs(x) < lim  # NaN and ±inf fail the comparison: one test for both
        if ok.all():
            return None
        r = int(np.argmax(~ok.all(axis=1)))
        c = int(np.argmax(~ok[r]))
        return r, c, float(x[r, c]), float(lim if lim.ndim == 0 else lim[c])

    def _divergence(self, t, row, name, col, value, limit) -> SloshDivergenceError:
        time_ = float(t[row])
        n_row = self._n + row  # output row index of the bad row
        step = n_row
        sim = getattr(self.case, "simulation", None)
        if sim is not None and math.isfinite(time_):
            step = int(round(time_ / sim.dt))
        bound = self._bounds.get(name, FINITE)
        label = ""
        units = ""
        if name in self.file:
            d = self.file[name]
            u = str(d.attrs.get("units", ""))
            cols = int(np.prod(d.shape[1:], dtype=int)) if d.ndim > 1 else 1
            parts = [p.strip() for p in u.split(",")]
            units = parts[col] if len(parts) == cols and cols > 1 else (u if "," not in u else "")
            if bound.labels is not None and col < len(bound.labels):
                label = f" ({bound.labels[col]})"
            elif bound.points is not None and bound.points in self.file:
                xy = np.asarray(self.file[bound.points][()], dtype=float)
                if xy.ndim == 2 and col < len(xy):
                    label = f" at ({', '.join(f'{v:.4g}' for v in xy[col])}) m"
            elif cols > 1:
                label = f" [column {col}]"
        when = f"t = {time_:.6g} s (step {step})" if math.isfinite(time_) else f"row {n_row}"
        if not math.isfinite(value):
            what = f"{value} (not a finite number)"
            why = "the run diverged"
        else:
            unit = f" {units}" if units else ""
            what = f"{value:.6g}{unit}, beyond the bound |value| < {limit:.6g}{unit}"
            why = bound.reason
        msg = f"{name}{label} = {what} at {when}: {why}"
        return SloshDivergenceError(msg, dataset=name, time=time_, step=step, value=value)

    def _track(self, name: str, t: np.ndarray, block) -> None:
        """Largest rise and drop (and their times) of the datasets with a warning range,
        relative to the ullage and the depth; the moments of those the validity assessment takes
        (:class:`~slosh_cli.io.validity.Moments`)."""
        kind = Moments.wants(name)
        if kind is not None:
            self._moments.add(name, kind, block)
        bound = self._bounds.get(name)
        if bound is None or (bound.rise is None and bound.drop is None):
            return
        if len(t) == 0:  # a block with no row of this dataset (fields at their own stride)
            return
        x = np.asarray(block, dtype=float).reshape(len(t), -1)
        if x.shape[1] == 0:
            return
        rise = math.inf if bound.rise is None else float(bound.rise)
        drop = math.inf if bound.drop is None else float(bound.drop)
        i, j = np.unravel_index(np.argmax(x), x.shape)
        k, m = np.unravel_index(np.argmin(x), x.shape)
        # [rise/ullage, rise m, t, drop/depth, drop m, t]
        e = self._extremes.setdefault(name, [-math.inf, 0.0, math.nan, -math.inf, 0.0,
                                             math.nan])  # fmt: skip
        if x[i, j] / rise > e[0]:
            e[0], e[1], e[2] = float(x[i, j] / rise), float(x[i, j]), float(t[i])
        if -x[k, m] / drop > e[3]:
            e[3], e[4], e[5] = float(-x[k, m] / drop), float(-x[k, m]), float(t[k])

    def _validity_warnings(self, f) -> list[str]:
        """The validity of linear sloshing per tank (:func:`slosh_cli.io.validity.
        time_domain_validity`: attributes ``linear_validity_*`` and warnings). A failure to
        assess it is itself a warning: it never keeps the file from closing."""
        try:
            return time_domain_validity(f, self.case, self._moments)
        except (OSError, RuntimeError, KeyError, ValueError, TypeError, AttributeError) as exc:
            return [f"the validity of linear sloshing could not be assessed: {exc}"]

    def _range_warnings(self, f=None) -> list[str]:
        """The warnings of the tracked ranges; the figures also go to the attributes of the
        dataset's group (``max_rise_m``, ``max_rise_time_s``, ``max_rise_over_ullage``,
        ``max_drop_m``, ``max_drop_time_s``, ``max_drop_over_depth``)."""
        out = []
        for name, (ru, hi, t_hi, rd, lo, t_lo) in self._extremes.items():
            b = self._bounds[name]
            who = b.what or name
            g = f[name].parent if f is not None and name in f else None
            if g is not None:
                g.attrs.update({"max_rise_m": hi, "max_rise_time_s": t_hi,
                                "max_rise_over_ullage": ru, "max_drop_m": lo,
                                "max_drop_time_s": t_lo, "max_drop_over_depth": rd,
                                "ullage_m": float(b.rise) if b.rise is not None else math.nan,
                                "depth_still_m": float(b.drop) if b.drop is not None
                                else math.nan})  # fmt: skip
            if b.rise is not None and ru > 1.0:
                out.append(f"{who}: {b.rise_text}; largest rise {hi:.4g} m at t = {t_hi:.6g} s")
            if b.drop is not None and rd > 1.0:
                out.append(f"{who}: {b.drop_text}; largest drop {lo:.4g} m at t = {t_lo:.6g} s")
        return out


def _mib(b: float) -> str:
    return f"{b / 2**20:.3g} MiB" if math.isfinite(b) else "unknown"


def read_result(path: str | Path) -> dict:
    """Read a result file into memory: ``{"attrs": {...}, "time": t, "tanks": {name: {...}}}``
    (datasets as arrays, their ``units`` in ``tanks[name]["_units"]``)."""
    out: dict = {"tanks": {}}
    with h5py.File(path, "r") as f:
        out["attrs"] = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
        out["time"] = f["time"][()]
        if "tanks" in f:
            for name, g in f["tanks"].items():
                entry = {k: g[k][()] for k in g}
                entry["_units"] = {k: g[k].attrs.get("units", "") for k in g}
                entry["_attrs"] = dict(g.attrs)
                out["tanks"][name] = entry
    return out
