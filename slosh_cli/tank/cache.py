"""On-disk cache of the condensed modal models (the tank set-up; docs/performance.md "Set-up").

The set-up of an incompressible tank — the trailing-block factorization, the dense generalized
eigenproblem of the free surface and the projection of the output operators
(:func:`slosh_cli.tank.modal.build_modal`) — costs seconds and depends on nothing but the FE
matrices and the output operators. A sweep over sea states, headings, seeds, thrusters or the
ship builds the same tank again and again, so the result is kept on disk, keyed by a hash of
exactly what it is computed from:

* the FE model (K, M, B, the free-surface DOFs, ρ, g, c, the harmonic) and the structured-grid
  ordering, by content: any change of geometry, fill, mesh or liquid — or of the code that
  assembles them — changes the key;
* every output operator (the probes, wall probes and wall sections are in them);
* the condensation method and the source of the modules that compute the model
  (:mod:`slosh_cli.tank.modal`, :mod:`slosh_cli.fem.linalg`), so a change of the algorithm never
  reads an old entry.

A run keeps, beside the full model, the model without its unforced modes
(:func:`slosh_cli.tank.modal.drop_unforced`; key: the full model's, the tank size and the initial
free surfaces), which it reads back instead: a quarter of the bytes on the paper's tank.

A hit gives the same arrays as the computation that stored them (bit for bit: the file holds
the float64 arrays). Entries are ``<key>.npz`` files of plain arrays (no pickles), written to a
temporary name and renamed, so parallel sweep workers may fill the cache at once.

Location: ``$SLOSH_CACHE_DIR`` if set (``off``, ``0`` or an empty value: no cache), else
``$XDG_CACHE_HOME/slosh`` or ``~/.cache/slosh``; the models are in its ``modal/`` folder. It can
be deleted at any time.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
import time
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from slosh_cli.fem.fe_model import FEModel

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
    import slosh_cli.fem.linalg as linalg
    import slosh_cli.tank.modal as modal

    h = hashlib.blake2b(digest_size=16)
    for mod in (modal, linalg):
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
        "m_ss_data": mm.m_ss.data,
        "m_ss_indices": mm.m_ss.indices,
        "m_ss_indptr": mm.m_ss.indptr,
        "m_ss_shape": np.array(mm.m_ss.shape),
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
    from slosh_cli.tank.modal import ModalModel, Projection

    keys = [tuple(k) if isinstance(k, list) else k for k in json.loads(str(z["ops_keys"]))]
    ops = {}
    for i, k in enumerate(keys):
        q = z[f"op{i}_q"] if f"op{i}_q" in z.files else None
        ops[k] = Projection(z[f"op{i}_eta"], q)
    harmonic = int(z["harmonic"])
    m_ss = sp.csr_matrix(
        (z["m_ss_data"], z["m_ss_indices"], z["m_ss_indptr"]), shape=tuple(z["m_ss_shape"])
    )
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


def load(key: str, folder: Path | None = None):
    """The cached model of ``key``, or None (no entry, an unreadable one, or no cache)."""
    folder = cache_dir() if folder is None else folder
    if folder is None:
        return None
    path = folder / "modal" / f"{key}.npz"
    if not path.exists():
        return None
    try:
        with np.load(path, allow_pickle=False) as z:
            return _unpack(z)
    except Exception:  # a truncated or foreign file: recompute (and overwrite)
        return None


def store(key: str, mm, folder: Path | None = None) -> Path | None:
    """Write ``mm`` under ``key`` (atomically); None when there is no cache or it cannot be
    written (a read-only home is not an error: the run goes on without it)."""
    folder = cache_dir() if folder is None else folder
    if folder is None:
        return None
    dest = folder / "modal"
    try:
        dest.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{key}.", suffix=".npz", dir=dest)
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **_pack(mm))
        os.replace(tmp, dest / f"{key}.npz")
    except OSError:
        return None
    return dest / f"{key}.npz"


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
    from slosh_cli.tank.modal import build_modal, drop_unforced

    def finish(mm):
        return mm if unforced is None else drop_unforced(mm, *unforced)

    ops = dict(ops or {})
    folder = cache_dir()
    if folder is None:
        mm = build_modal(fe, grid, ops, method)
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
        mm = build_modal(fe, grid, ops, method)
        t1 = time.perf_counter()
        store(key, mm, folder)
        mm.timings.update(cache="miss", cache_store_s=time.perf_counter() - t1)
    if ukey is None:
        return mm
    reduced = finish(mm)
    store(ukey, reduced, folder)
    return reduced
