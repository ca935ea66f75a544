"""On-disk cache of the tank set-up: the assembled FE models and the condensed modal models
(docs/performance.md "Set-up").

The set-up of an incompressible tank — the trailing-block factorization, the dense generalized
eigenproblem of the free surface and the projection of the output operators
(:func:`slosh_cli.tank.modal.build_modal`) — costs seconds and depends on nothing but the FE
matrices and the output operators. A sweep over sea states, headings, seeds, thrusters or the
ship builds the same tank again and again, so the result is kept on disk, keyed by a hash of
exactly what it is computed from:

* the FE model (K, M, B, the free-surface DOFs and their (x, y), ρ, g, c, the harmonic) and the
  structured-grid ordering, by content: any change of geometry, fill, mesh or liquid — or of
  the code that assembles them — changes the key;
* every output operator (the probes, wall probes and wall sections are in them);
* the condensation method and the source of the modules that compute the model
  (:mod:`slosh_cli.tank.modal`, :mod:`slosh_cli.fem.linalg`, :mod:`slosh_cli.fem.symmetry`), so
  a change of the algorithm never reads an old entry.

A run keeps, beside the full model, the model without its unforced modes
(:func:`slosh_cli.tank.modal.drop_unforced`; key: the full model's, the tank size and the initial
free surfaces), which it reads back instead: a quarter of the bytes on the paper's tank.

The assembled FE model itself (:func:`slosh_cli.fem.assembly.assemble_3d`, one harmonic of
:func:`slosh_cli.fem.axisym.assemble_harmonic`: scikit-fem's isoparametric mapping of every cell,
0.5–0.7 s on the paper's tank) is kept too (folder ``fe/``; :func:`assemble_cached`), keyed by
the mesh (node coordinates, cells, the facets of the walls and of the free surface, the nodes on
the axis), ρ, c, g, the harmonic, the source of the assembly modules and the scikit-fem version:
a sweep over sea states then meshes each tank (milliseconds) and reads its matrices back.

A hit gives the same arrays as the computation that stored them (bit for bit: the file holds
the float64 arrays). Entries are ``<key>.npz`` files of plain arrays (no pickles), written to a
temporary name, synced to disk and renamed, so parallel sweep workers may fill the cache at once
and an entry is complete or absent: a write that fails (a full disk) removes its temporary file,
and an entry that cannot be read (a foreign or damaged file) is computed again and replaced.

Location: ``$SLOSH_CACHE_DIR`` if set (``off``, ``0`` or an empty value: no cache), else
``$XDG_CACHE_HOME/slosh`` or ``~/.cache/slosh``; the models are in its ``modal/`` and ``fe/``
folders. It can be deleted at any time.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import tempfile
import time
from pathlib import Path

import numpy as np
import scipy.sparse as sp

# the assembly and the modal reduction by their modules (the tests replace them there; their
# sources are part of the cache keys)
from slosh_cli.fem import assembly, axisym, fe_model, linalg, symmetry
from slosh_cli.fem.fe_model import FEModel
from slosh_cli.tank import modal
from slosh_cli.tank.modal import ModalModel, Projection

#: Bump when the stored layout changes.
FORMAT = 1
_OFF = {"off", "0", "no", "false", ""}


def cache_dir() -> Path | None:
    """The cache folder, or None when the cache is off (module docstring)."""
    env = os.environ.get("SLOSH_CACHE_DIR")
    if env is not None:
        return None if env.strip().lower() in _OFF else Path(env).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "slosh"


def _source_fingerprint() -> bytes:

    h = hashlib.blake2b(digest_size=16)
    for mod in (modal, linalg, symmetry):
        h.update(Path(mod.__file__).read_bytes())
    return h.digest()


def _feed_array(h, a) -> None:
    a = np.ascontiguousarray(a)
    h.update(str(a.dtype).encode())
    h.update(str(a.shape).encode())
    h.update(a.tobytes())


def _feed_matrix(h, C) -> None:
    if sp.issparse(C):
        C = sp.csr_matrix(C)
        C.sum_duplicates()
        C.sort_indices()
        h.update(b"csr")
        h.update(str(C.shape).encode())
        for a in (C.indptr, C.indices, C.data):
            _feed_array(h, a)
    else:
        h.update(b"dense")
        _feed_array(h, np.asarray(C, dtype=float))


def key_of(fe: FEModel, grid, ops: dict, method: str) -> str:
    """The cache key of ``build_modal(fe, grid, ops, method)`` (module docstring)."""
    h = hashlib.blake2b(digest_size=20)
    h.update(f"slosh-modal-{FORMAT}-{method}".encode())
    h.update(_source_fingerprint())
    h.update(
        json.dumps([fe.n, fe.rho, fe.g, str(fe.sound_speed), fe.harmonic], default=str).encode()
    )
    for C in (fe.K, fe.M, fe.B):
        _feed_matrix(h, C)
    _feed_array(h, np.asarray(fe.fs, dtype=np.int64))
    _feed_array(h, np.asarray(fe.fs_xy, dtype=float))  # the symmetry classes of the eigensolve
    _feed_array(h, np.zeros(0) if grid is None else np.asarray(grid))
    for k in sorted(ops, key=repr):
        h.update(repr(k).encode())
        _feed_matrix(h, ops[k])
    return h.hexdigest()


def _pack(mm) -> dict:
    out = {
        "n": np.array(mm.n),
        "fs": mm.fs,
        "omega2": mm.omega2,
        "phi": mm.phi,
        "gamma": mm.gamma,
        "zero": mm.zero,
        "rho": np.array(mm.rho),
        "g": np.array(mm.g),
        "harmonic": np.array(-1 if mm.harmonic is None else mm.harmonic),
        **_csr_parts("m_ss", mm.m_ss),
        "ops_keys": np.array(
            json.dumps([list(k) if isinstance(k, tuple) else k for k in mm.ops])
        ),  # fmt: skip
        "timings": np.array(json.dumps(mm.timings)),
        "unforced": np.array(mm.unforced),
    }
    for i, P in enumerate(mm.ops.values()):
        out[f"op{i}_eta"] = P.eta
        if P.q is not None:
            out[f"op{i}_q"] = P.q
    return out


def _unpack(z):

    keys = [tuple(k) if isinstance(k, list) else k for k in json.loads(str(z["ops_keys"]))]
    ops = {}
    for i, k in enumerate(keys):
        q = z[f"op{i}_q"] if f"op{i}_q" in z.files else None
        ops[k] = Projection(z[f"op{i}_eta"], q)
    harmonic = int(z["harmonic"])
    m_ss = _csr(z, "m_ss")
    timings = json.loads(str(z["timings"]))
    return ModalModel(
        n=int(z["n"]),
        fs=z["fs"],
        omega2=z["omega2"],
        phi=z["phi"],
        gamma=z["gamma"],
        m_ss=m_ss,
        zero=z["zero"],
        rho=float(z["rho"]),
        g=float(z["g"]),
        harmonic=None if harmonic < 0 else harmonic,
        ops=ops,
        timings=timings,
        unforced=int(z["unforced"]) if "unforced" in z.files else 0,
    )


def load(key: str, folder: Path | None = None, kind: str = "modal"):
    """The cached model of ``key`` (``kind`` "modal": a ModalModel, "fe": an FEModel, "arrays":
    a dict of arrays), or None (no entry, an unreadable one, or no cache)."""
    folder = cache_dir() if folder is None else folder
    if folder is None:
        return None
    path = folder / kind / f"{key}.npz"
    if not path.exists():
        return None
    try:
        with np.load(path, allow_pickle=False) as z:
            return _CODECS[kind][1](z)
    except Exception:  # a truncated or foreign file: recompute (and overwrite)
        return None


def store(key: str, mm, folder: Path | None = None, kind: str = "modal") -> Path | None:
    """Write ``mm`` (of ``kind``, as in :func:`load`) under ``key`` (atomically); None when there
    is no cache or it cannot be written (a read-only home is not an error: the run goes on
    without it)."""
    folder = cache_dir() if folder is None else folder
    if folder is None:
        return None
    dest = folder / kind
    tmp = None
    try:
        dest.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{key}.", suffix=".npz", dir=dest)
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **_CODECS[kind][0](mm))
            fh.flush()
            os.fsync(fh.fileno())  # the data on disk before the name: no truncated entry
        os.replace(tmp, dest / f"{key}.npz")
    except OSError:  # a full disk, a read-only home: the run goes on without the entry
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
        return None
    return dest / f"{key}.npz"


# --------------------------------------------------------------------------- assembled FE models
def fe_key_of(tm, rho: float, sound_speed: float, g: float, harmonic: int | None) -> str:
    """The cache key of the FE model of the tank mesh ``tm`` (:class:`slosh_cli.mesh.TankMesh`)
    for ρ [kg/m³], c [m/s], g [m/s²] and the harmonic (None: 3D) (module docstring)."""
    import skfem

    h = hashlib.blake2b(digest_size=20)
    h.update(f"slosh-fe-{FORMAT}-{skfem.__version__}-{type(tm.mesh).__name__}".encode())
    for mod in (assembly, axisym, fe_model):
        h.update(Path(mod.__file__).read_bytes())
    h.update(json.dumps([float(rho), str(float(sound_speed)), float(g), harmonic]).encode())
    mesh = tm.mesh
    _feed_array(h, np.asarray(mesh.p, dtype=float))
    for a in (mesh.t, mesh.facets[:, tm.wall], mesh.facets[:, tm.free_surface], tm.axis_nodes):
        _feed_array(h, np.asarray(a, dtype=np.int64))
    return h.hexdigest()


def _csr_parts(name: str, C) -> dict:
    return {f"{name}_data": C.data, f"{name}_indices": C.indices, f"{name}_indptr": C.indptr,
            f"{name}_shape": np.array(C.shape)}  # fmt: skip


def _csr(z, name: str) -> sp.csr_matrix:
    return sp.csr_matrix(
        (z[f"{name}_data"], z[f"{name}_indices"], z[f"{name}_indptr"]),
        shape=tuple(z[f"{name}_shape"]),
    )


def _pack_fe(fe: FEModel) -> dict:
    out = {**_csr_parts("K", fe.K), **_csr_parts("M", fe.M)}
    out.update(B=fe.B, L=fe.L, dofs=fe.dofs, fs=fe.fs, fs_xy=fe.fs_xy, fs_weights=fe.fs_weights,
               scalars=np.array([fe.rho, fe.g, fe.sound_speed]),
               harmonic=np.array(-1 if fe.harmonic is None else fe.harmonic))  # fmt: skip
    return out


def _unpack_fe(z) -> FEModel:
    rho, g, c = (float(v) for v in z["scalars"])
    harmonic = int(z["harmonic"])
    return FEModel(K=_csr(z, "K"), M=_csr(z, "M"), B=z["B"], L=z["L"], dofs=z["dofs"],
                   fs=z["fs"], fs_xy=z["fs_xy"], fs_weights=z["fs_weights"], rho=rho, g=g,
                   sound_speed=c, harmonic=None if harmonic < 0 else harmonic)  # fmt: skip


#: The entries of each folder of the cache: (pack to arrays, unpack from an open npz).
#: plain named arrays (kind "arrays"): e.g. the vessel's fluid-memory fit
#: (:func:`slosh_cli.models.vessel.memory_fit`)
_CODECS = {
    "modal": (_pack, _unpack),
    "fe": (_pack_fe, _unpack_fe),
    "arrays": (dict, lambda z: {k: np.array(z[k]) for k in z.files}),
}


def arrays_cached(name: str, compute, *parts, sources=()) -> dict:
    """The named arrays (a dict) that ``compute()`` returns, through the cache (kind "arrays"):
    the stored ones when the key is there, else computed and stored. The key is a hash of
    ``name``, of every one of ``parts`` (arrays and sparse matrices by content; numbers, text
    and None by their repr) and of the source of the modules ``sources`` (the code that
    computes them), so a change of any input or of that code never reads an old entry. With the
    cache off: ``compute()``. The set-up figures of the tanks that are not modal models — the
    static solution of a closed full tank, the liquid's volume moments, the Bessel-zero table
    of the viscous damping — come back through it (docs/performance.md "Set-up of every kind of
    tank")."""
    folder = cache_dir()
    if folder is None:
        return compute()
    h = hashlib.blake2b(digest_size=20)
    h.update(f"slosh-arrays-{FORMAT}-{name}".encode())
    for mod in sources:
        h.update(Path(mod.__file__).read_bytes())
    for part in parts:
        if sp.issparse(part):
            _feed_matrix(h, part)
        elif isinstance(part, np.ndarray):
            _feed_array(h, part)
        else:
            h.update(repr(part).encode())
        h.update(b"|")
    key = h.hexdigest()
    got = load(key, folder, "arrays")
    if got is not None:
        return got
    out = compute()
    store(key, out, folder, "arrays")
    return out


def assemble_cached(tm, rho: float, sound_speed: float, g: float,
                    harmonic: int | None = None) -> FEModel:  # fmt: skip
    """The FE model of the tank mesh ``tm``: :func:`slosh_cli.fem.assembly.assemble_3d` (3D,
    ``harmonic`` None) or :func:`slosh_cli.fem.axisym.assemble_harmonic` (the harmonic m of a
    meridian mesh), through the cache (module docstring): the stored matrices when the key is
    there, else assembled and stored."""
    folder = cache_dir()
    key = None if folder is None else fe_key_of(tm, rho, sound_speed, g, harmonic)
    if key is not None:
        fe = load(key, folder, "fe")
        if fe is not None:
            return fe
    if harmonic is None:
        fe = assembly.assemble_3d(tm, rho, sound_speed, g)
    else:
        fe = axisym.assemble_harmonic(tm, harmonic, rho, sound_speed, g)
    if key is not None:
        store(key, fe, folder, "fe")
    return fe


def _unforced_key(key: str, length: float, p_fs0s) -> str:
    """The key of the model of ``key`` without its unforced modes for the tank size ``length``
    and the initial free surfaces ``p_fs0s`` (:func:`slosh_cli.tank.modal.drop_unforced`)."""
    h = hashlib.blake2b(digest_size=20)
    h.update(f"{key}-unforced-{float(length)!r}".encode())
    for p in p_fs0s:
        if p is None:
            h.update(b"none")
        else:
            _feed_array(h, np.asarray(p, dtype=float))
    return h.hexdigest()


def build_modal_cached(fe: FEModel, grid=None, ops=None, method: str = "trailing", *,
                       unforced=None):  # fmt: skip
    """:func:`slosh_cli.tank.modal.build_modal` through the cache: the stored model when the
    key is there, else computed and stored. ``unforced``: None, or (length [m], p_fs0s) for the
    model without its unforced modes (:func:`slosh_cli.tank.modal.drop_unforced`), kept as an
    entry of its own — on the paper's tank a quarter of the full model's bytes, read back in a
    third of the time. ``timings`` gains ``cache`` ("hit", "miss" or "off") and ``cache_load_s``
    or ``cache_store_s``."""

    def finish(mm):
        return mm if unforced is None else modal.drop_unforced(mm, *unforced)

    ops = dict(ops or {})
    folder = cache_dir()
    if folder is None:
        mm = modal.build_modal(fe, grid, ops, method)
        mm.timings["cache"] = "off"
        return finish(mm)
    t0 = time.perf_counter()
    key = key_of(fe, grid, ops, method)
    ukey = None if unforced is None else _unforced_key(key, *unforced)

    def hit(mm):
        mm.timings.clear()
        mm.timings.update(cache="hit", cache_load_s=time.perf_counter() - t0)
        return mm

    mm = load(ukey, folder) if ukey is not None else None
    if mm is not None:
        return hit(mm)
    mm = load(key, folder)
    if mm is not None:
        hit(mm)
    else:
        mm = modal.build_modal(fe, grid, ops, method)
        t1 = time.perf_counter()
        store(key, mm, folder)
        mm.timings.update(cache="miss", cache_store_s=time.perf_counter() - t1)
    if ukey is None:
        return mm
    reduced = finish(mm)
    store(ukey, reduced, folder)
    return reduced
