"""The on-disk cache of the condensed modal models (slosh_cli.tank.cache): a hit is the computed
model bit for bit, the key follows everything the model is computed from, and a broken or
unwritable cache never stops a run."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.sparse as sp

from slosh_cli.tank import cache
from slosh_cli.tank import modal as md
from tests.tank.analytic import tank

W, LX = 1.0, 0.2


def _model(fill=0.5, probe_x=0.3):
    t = tank(dict(type="rectangular", length=LX, width=W, height=1.0), fill, W / 10)
    fe = t.fe[None]
    grid = t.mesh.grid[fe.dofs]
    # one output operator: the potential at one free-surface node (a probe-like row)
    j = fe.fs[np.argmin(np.abs(fe.fs_xy[:, 1] - probe_x))]
    C = sp.csr_matrix(([1.0], ([0], [j])), shape=(1, fe.n))
    return fe, grid, {("probe", 0): C}


def _same(a, b):
    assert a.n == b.n and a.rho == b.rho and a.g == b.g and a.harmonic == b.harmonic
    for f in ("fs", "omega2", "phi", "gamma", "zero"):
        assert np.array_equal(getattr(a, f), getattr(b, f)), f
    assert (a.m_ss != b.m_ss).nnz == 0
    assert list(a.ops) == list(b.ops)
    for k in a.ops:
        assert np.array_equal(a.ops[k].eta, b.ops[k].eta)
        assert (a.ops[k].q is None) == (b.ops[k].q is None)
        if a.ops[k].q is not None:
            assert np.array_equal(a.ops[k].q, b.ops[k].q)


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.setenv("SLOSH_CACHE_DIR", str(tmp_path))
    return tmp_path


def test_a_hit_is_the_computed_model_bit_for_bit(folder):
    """Miss, then hit: the stored model equals a fresh build_modal exactly (float64 arrays, no
    pickles); the timings say which."""
    fe, grid, ops = _model()
    first = cache.build_modal_cached(fe, grid, ops)
    assert first.timings["cache"] == "miss"
    assert len(list((folder / "modal").glob("*.npz"))) == 1
    second = cache.build_modal_cached(fe, grid, ops)
    assert second.timings["cache"] == "hit"
    _same(second, md.build_modal(fe, grid, ops))


def test_the_key_follows_fill_outputs_method_and_liquid():
    """A different fill (geometry/mesh), output operator, condensation method or liquid density
    gives another key; the same inputs built again give the same key."""
    fe, grid, ops = _model()
    k = cache.key_of(fe, grid, ops, "trailing")
    assert cache.key_of(*_model(), "trailing") == k
    assert cache.key_of(*_model(fill=0.4), "trailing") != k
    assert cache.key_of(*_model(probe_x=0.7), "trailing") != k
    assert cache.key_of(fe, grid, ops, "blocks") != k
    assert cache.key_of(fe, grid, {}, "trailing") != k
    assert cache.key_of(dataclasses.replace(fe, rho=2 * fe.rho), grid, ops, "trailing") != k
    assert cache.key_of(dataclasses.replace(fe, B=1.001 * fe.B), grid, ops, "trailing") != k


@pytest.mark.parametrize("value", ["off", "0", ""])
def test_off_means_no_files(tmp_path, monkeypatch, value):
    monkeypatch.setenv("SLOSH_CACHE_DIR", value)
    monkeypatch.chdir(tmp_path)
    assert cache.cache_dir() is None
    mm = cache.build_modal_cached(*_model())
    assert mm.timings["cache"] == "off"
    assert list(tmp_path.iterdir()) == []


def test_a_corrupt_entry_is_recomputed_and_replaced(folder):
    fe, grid, ops = _model()
    cache.build_modal_cached(fe, grid, ops)
    (entry,) = (folder / "modal").glob("*.npz")
    entry.write_bytes(b"not a zip file")
    mm = cache.build_modal_cached(fe, grid, ops)
    assert mm.timings["cache"] == "miss"
    _same(mm, md.build_modal(fe, grid, ops))
    assert cache.build_modal_cached(fe, grid, ops).timings["cache"] == "hit"


def test_an_unwritable_cache_is_not_an_error(tmp_path, monkeypatch):
    """A cache folder that cannot be created (a file is in the way) → the model is computed and
    the run goes on."""
    blocker = tmp_path / "file"
    blocker.write_text("x")
    monkeypatch.setenv("SLOSH_CACHE_DIR", str(blocker / "sub"))
    fe, grid, ops = _model()
    mm = cache.build_modal_cached(fe, grid, ops)
    assert mm.timings["cache"] == "miss"
    _same(mm, md.build_modal(fe, grid, ops))


def test_the_model_without_its_unforced_modes_is_an_entry_of_its_own(folder):
    """``unforced=(length, p_fs0s)``: the stored reduced model equals drop_unforced of a fresh
    build_modal bit for bit, hits on the second call, and another initial surface is another
    entry (it may keep another mode)."""
    fe, grid, ops = _model()
    first = cache.build_modal_cached(fe, grid, ops, unforced=(1.0, [None]))
    ref = md.drop_unforced(md.build_modal(fe, grid, ops), 1.0, [None])
    assert first.n_modes < len(fe.fs) and first.unforced == len(fe.fs) - first.n_modes
    assert len(list((folder / "modal").glob("*.npz"))) == 2  # the full model and this one
    second = cache.build_modal_cached(fe, grid, ops, unforced=(1.0, [None]))
    assert second.timings["cache"] == "hit" and second.unforced == ref.unforced
    _same(second, ref)
    full = md.build_modal(fe, grid, ops)
    drop = np.setdiff1d(np.arange(full.n_modes), md.excited_modes(full, 1.0))
    p0 = full.phi[:, drop[0]]
    third = cache.build_modal_cached(fe, grid, ops, unforced=(1.0, [p0]))
    assert third.n_modes > first.n_modes
    assert len(list((folder / "modal").glob("*.npz"))) == 3
