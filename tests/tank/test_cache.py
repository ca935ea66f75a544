"""The on-disk cache of the tank set-up (slosh_cli.tank.cache), the condensed modal models and the
assembled FE models: a hit is the computed model bit for bit, the key follows everything the model
is computed from, and a broken or unwritable cache never stops a run."""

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


# --------------------------------------------------------------------------- assembled FE models
RECT = dict(type="rectangular", length=LX, width=W, height=1.0)
CYL = dict(type="cylinder", radius=0.5, height=1.0)


def _mesh(monkeypatch, geometry=RECT, fill=0.5):
    """The tank mesh (built with the cache off: nothing stored)."""
    monkeypatch.setenv("SLOSH_CACHE_DIR", "off")
    return tank(geometry, fill, W / 10).mesh


def _same_fe(a, b):
    for f in ("B", "L", "dofs", "fs", "fs_xy", "fs_weights"):
        assert np.array_equal(getattr(a, f), getattr(b, f)), f
    for f in ("K", "M"):
        A, B = getattr(a, f), getattr(b, f)
        assert A.shape == B.shape and (A != B).nnz == 0, f
    assert (a.rho, a.g, a.sound_speed, a.harmonic) == (b.rho, b.g, b.sound_speed, b.harmonic)


@pytest.mark.parametrize(("geometry", "harmonic"), [(RECT, None), (CYL, 0), (CYL, 1)],
                         ids=["3d", "m0", "m1"])  # fmt: skip
def test_an_fe_hit_is_the_assembled_model_bit_for_bit(tmp_path, monkeypatch, geometry, harmonic):
    """Miss (one entry in fe/), then hit: the stored model equals a fresh assembly exactly — 3D and
    both harmonics of a tank of revolution, incompressible and compressible."""
    import slosh_cli.fem.assembly as assembly
    import slosh_cli.fem.axisym as axisym
    from slosh_cli.fem.assembly import assemble_3d
    from slosh_cli.fem.axisym import assemble_harmonic

    tm = _mesh(monkeypatch, geometry)
    monkeypatch.setenv("SLOSH_CACHE_DIR", str(tmp_path))
    refs = {}
    for c in (float("inf"), 1400.0):
        refs[c] = (assemble_3d(tm, 900.0, c, 9.81) if harmonic is None
                   else assemble_harmonic(tm, harmonic, 900.0, c, 9.81))  # fmt: skip
        _same_fe(cache.assemble_cached(tm, 900.0, c, 9.81, harmonic), refs[c])
    assert len(list((tmp_path / "fe").glob("*.npz"))) == 2  # one per sound speed

    def refuse(*args):
        raise AssertionError("assembled again: not a hit")

    monkeypatch.setattr(assembly, "assemble_3d", refuse)
    monkeypatch.setattr(axisym, "assemble_harmonic", refuse)
    for c, ref in refs.items():
        _same_fe(cache.assemble_cached(tm, 900.0, c, 9.81, harmonic), ref)


def test_the_fe_key_follows_mesh_liquid_gravity_and_harmonic(monkeypatch):
    """Another fill (mesh), density, sound speed, g or harmonic gives another key; the same mesh
    built again, the same key; a moved node, another key."""
    tm = _mesh(monkeypatch)
    k = cache.fe_key_of(tm, 900.0, float("inf"), 9.81, None)
    assert cache.fe_key_of(_mesh(monkeypatch), 900.0, float("inf"), 9.81, None) == k
    assert cache.fe_key_of(_mesh(monkeypatch, fill=0.4), 900.0, float("inf"), 9.81, None) != k
    assert cache.fe_key_of(tm, 901.0, float("inf"), 9.81, None) != k
    assert cache.fe_key_of(tm, 900.0, 1400.0, 9.81, None) != k
    assert cache.fe_key_of(tm, 900.0, float("inf"), 9.80, None) != k
    cyl = _mesh(monkeypatch, CYL)
    assert cache.fe_key_of(cyl, 900.0, float("inf"), 9.81, 0) != cache.fe_key_of(
        cyl, 900.0, float("inf"), 9.81, 1
    )
    tm.mesh.p[2, 0] += 1e-9
    try:
        assert cache.fe_key_of(tm, 900.0, float("inf"), 9.81, None) != k
    finally:
        tm.mesh.p[2, 0] -= 1e-9


def test_a_corrupt_fe_entry_is_reassembled_and_replaced(tmp_path, monkeypatch):
    from slosh_cli.fem.assembly import assemble_3d

    tm = _mesh(monkeypatch)
    monkeypatch.setenv("SLOSH_CACHE_DIR", str(tmp_path))
    cache.assemble_cached(tm, 900.0, float("inf"), 9.81)
    (entry,) = (tmp_path / "fe").glob("*.npz")
    entry.write_bytes(b"not a zip file")
    _same_fe(cache.assemble_cached(tm, 900.0, float("inf"), 9.81),
             assemble_3d(tm, 900.0, float("inf"), 9.81))  # fmt: skip
    assert cache.load(entry.stem, tmp_path, "fe") is not None  # replaced by a readable entry


# --------------------------------------------------------------------------- named arrays
def test_named_arrays_miss_then_hit_bit_for_bit(folder):
    """arrays_cached computes once, stores the arrays under the hash of its inputs, and gives
    them back bit for bit on the next call (the function is not called again)."""
    calls = []
    K = sp.random(30, 30, density=0.2, random_state=1, format="csr")
    x = np.random.default_rng(2).standard_normal((30, 6))

    def compute():
        calls.append(1)
        return {"X": K @ x, "n": np.array(3)}

    first = cache.arrays_cached("t", compute, K, x, 1.5, None)
    second = cache.arrays_cached("t", compute, K, x, 1.5, None)
    assert len(calls) == 1 and len(list((folder / "arrays").glob("*.npz"))) == 1
    assert np.array_equal(second["X"], K @ x) and int(second["n"]) == 3
    assert np.array_equal(first["X"], second["X"])


def test_the_key_of_named_arrays_follows_every_input_and_the_source(folder):
    """Another name, array entry, sparse entry, number, None against a value, or module source
    is another entry: each of those calls computes anew."""
    import slosh_cli.tank.damping as damping
    import slosh_cli.tank.interface as interface

    K = sp.identity(4, format="csr")
    x = np.arange(4.0)
    calls = []

    def compute():
        calls.append(1)
        return {"v": np.array(float(len(calls)))}

    base = ("t", compute, K, x, 1.0, None)
    cache.arrays_cached(*base, sources=(damping,))
    variants = [
        ("u", compute, K, x, 1.0, None),
        ("t", compute, 2 * K, x, 1.0, None),
        ("t", compute, K, x + 1e-12, 1.0, None),
        ("t", compute, K, x, 1.0 + 1e-15, None),
        ("t", compute, K, x, 1.0, 0.0),
    ]
    for v in variants:
        cache.arrays_cached(*v, sources=(damping,))
    cache.arrays_cached(*base, sources=(interface,))
    assert len(calls) == 2 + len(variants)
    assert float(cache.arrays_cached(*base, sources=(damping,))["v"]) == 1.0  # still there


def test_named_arrays_with_the_cache_off_are_computed_every_time(tmp_path, monkeypatch):
    monkeypatch.setenv("SLOSH_CACHE_DIR", "off")
    monkeypatch.chdir(tmp_path)
    calls = []
    for _ in range(2):
        cache.arrays_cached("t", lambda: calls.append(1) or {"a": np.zeros(2)}, 1)
    assert len(calls) == 2 and list(tmp_path.iterdir()) == []


def test_the_cached_set_up_figures_are_the_computed_ones(folder):
    """The three users of arrays_cached give, on a hit, exactly what their computation gives:
    the liquid's volume moments (quadrature), the Bessel-zero table of the viscous damping
    (scipy.special.jnp_zeros) and the static solution X = K⁺ B of a closed full tank (one
    StaticSolver factorization)."""
    from scipy.special import jnp_zeros

    from slosh_cli.kernels.direct_newmark import StaticSolver, volume_weights
    from slosh_cli.models.tanks import _static_solution
    from slosh_cli.tank import damping, interface

    t = tank(dict(type="rectangular", length=1.0, width=0.6, height=0.5), 1.0, 0.1)
    for _ in range(2):  # miss, then hit
        got = interface.volume_moments(t)
        table = damping._bessel_table()
        fe = t.fe[None]
        grid = t.mesh.grid[fe.dofs]
        B = np.asarray(fe.B.toarray() if hasattr(fe.B, "toarray") else fe.B, float)
        X = _static_solution(fe, grid, B)
    ref = interface._volume_moments(t)
    assert got[0] == ref[0] and np.array_equal(got[1], ref[1]) and np.array_equal(got[2], ref[2])
    m = np.repeat(np.arange(damping._N_SEARCH), damping._N_SEARCH)
    kr = np.concatenate([jnp_zeros(k, damping._N_SEARCH) for k in range(damping._N_SEARCH)])
    assert np.array_equal(table[0], m) and np.array_equal(table[1], kr)
    assert np.array_equal(X, StaticSolver(fe.K, volume_weights(fe), grid).solve(B))
    assert len(list((folder / "arrays").glob("*.npz"))) == 3
