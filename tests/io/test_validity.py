"""The validity of linear sloshing in every result file (slosh_cli.io.validity): a tank-only run,
a coupled run and `slosh rao`, each on both sides of the thresholds. The reference of the
measures is the definition itself — the largest |ζ| read back from the file's own histories
divided by the depth, the ullage and the breadth computed here from the case's geometry."""

from __future__ import annotations

import json

import h5py
import numpy as np
import pytest

from slosh_cli import load_case, rao, run
from slosh_cli.cli import main
from slosh_cli.io import validity
from slosh_cli.io.summary import run_info
from tests.sweep.cases import TANK

H, UL, W = 0.5, 0.5, 1.0  # the tiny box: depth, ullage, width (the motion is sway)


def _tank_case(tmp_path, amplitude: float, name: str):
    text = TANK.format(duration=4.0).replace("amplitude: 0.01", f"amplitude: {amplitude}")
    text = text.replace("period: 1.5", "period: 1.2").replace("name: tiny", f"name: {name}")
    p = tmp_path / f"{name}.yaml"
    p.write_text(text)
    return p


def _largest(f, tank):
    g = f[f"tanks/{tank}"]
    keys = ("free_surface_elevation", "probe_elevation")
    return max(float(np.abs(g[k][()]).max()) for k in keys if k in g and g[k].size)


@pytest.mark.parametrize(("amplitude", "warns"), [(0.002, False), (0.05, True)])
def test_tank_only_run_states_its_validity(tmp_path, amplitude, warns):
    p = run(load_case(_tank_case(tmp_path, amplitude, "t")), tmp_path / "t.h5")
    with h5py.File(p) as f:
        a = f["tanks/box"].attrs
        z = _largest(f, "box")
        assert a["linear_validity_zeta_max_m"] == pytest.approx(z, rel=1e-12)
        assert a["linear_validity_zeta_over_depth"] == pytest.approx(z / H, rel=1e-12)
        assert a["linear_validity_zeta_over_ullage"] == pytest.approx(z / UL, rel=1e-12)
        assert a["linear_validity_zeta_over_breadth"] == pytest.approx(z / W, rel=1e-12)
        assert a["linear_validity_breadth_axis"] == "y"  # sway: across the 1 m width
        assert a["linear_validity_band"] == "finite"  # h/l = 0.5
    msgs = [w for w in run_info(p)["warnings"] if "linear sloshing" in w]
    if warns:
        assert z / H > 0.1 and any(f"max|ζ|/h = {z / H:.3g}" in w for w in msgs), msgs
        assert z / UL > 0.5 and any(f"max|ζ|/ullage = {z / UL:.3g}" in w for w in msgs)
        assert z / W > 0.05 and any(f"max|ζ|/l = {z / W:.3g}" in w for w in msgs)
        assert all("Faltinsen" in w and "threshold" in w for w in msgs)
    else:
        assert z / W < 0.05 and z / H < 0.1 and msgs == []


COUPLED = """\
name: c
simulation: {{duration: 12.0, dt: 0.1, seed: 2}}
vessel: {{database: supply80}}
tanks:
  - name: cargo
    geometry: {{type: rectangular, length: 10.0, width: 12.0, height: 6.0}}
    fill: 0.4
    liquid: {{density: 820.0}}
    position: [0.0, 0.0, 1.5]
    mesh: {{size: 1.5}}
environment:
  waves: {{spectrum: regular, amplitude: {hs}, period: {tp}, direction_deg: 90}}
outputs: {{plots: false}}
"""


@pytest.mark.parametrize(("hs", "warns"), [(0.02, False), (3.0, True)])
def test_coupled_run_states_its_validity(tmp_path, hs, warns):  # hs: the wave amplitude [m]
    """A coupled run in beam seas at the tank's first sloshing period (h = 2.4 m, l = 12 m):
    ζ/h against 0.1 on both sides."""
    k = np.pi / 12.0
    tp = 2 * np.pi / np.sqrt(9.81 * k * np.tanh(k * 2.4))
    case = tmp_path / "c.yaml"
    case.write_text(COUPLED.format(hs=hs, tp=f"{tp:.4f}"))
    p = run(load_case(case), tmp_path / "c.h5")
    with h5py.File(p) as f:
        z = _largest(f, "cargo")
        a = f["tanks/cargo"].attrs
        assert a["linear_validity_zeta_over_depth"] == pytest.approx(z / 2.4, rel=1e-12)
        assert a["linear_validity_breadth_m"] == pytest.approx(12.0)
        assert a["linear_validity_band"] == "intermediate"  # h/l = 0.2
    msgs = [w for w in run_info(p)["warnings"] if "linear sloshing" in w]
    assert bool(msgs) == warns, (z, msgs)
    assert (z / 2.4 >= 0.1) == warns


def test_the_close_reads_no_history_back(tmp_path, monkeypatch):
    """The writer keeps the largest |ζ| and the base shear's RMS as it writes the rows
    (validity.Moments): with the read-back made to fail, the tank's validity is stated all the
    same, and equal to the histories' (read back here)."""

    def no_read(d):
        raise AssertionError(f"{d.name} read back at the close")

    monkeypatch.setattr(validity, "_rows_per_block", no_read)
    p = run(load_case(_tank_case(tmp_path, 0.05, "t")), tmp_path / "t.h5")
    assert not [w for w in run_info(p)["warnings"] if "could not be assessed" in w]
    with h5py.File(p) as f:
        a = f["tanks/box"].attrs
        assert a["linear_validity_zeta_max_m"] == pytest.approx(_largest(f, "box"), rel=1e-15)
        assert a["linear_validity_breadth_axis"] == "y"


def test_moments_of_blocks_equal_those_of_the_whole():
    """Moments.add over blocks of random rows (a NaN-free field, a 6-column shear) against the
    whole array: max |x| exactly, the column RMS to 1e-14; other datasets are not kept."""
    rng = np.random.default_rng(3)
    m = validity.Moments()
    fs, q = rng.normal(size=(97, 40)), rng.normal(size=(97, 6))
    for i0, i1 in ((0, 10), (10, 10), (10, 61), (61, 97)):
        for path, x in (("tanks/a/free_surface_elevation", fs), ("/tanks/a/base_shear", q)):
            m.add(path, validity.Moments.wants(path), x[i0:i1])
    assert m.abs_max["tanks/a/free_surface_elevation"] == np.abs(fs).max()
    s, n = m.sumsq["tanks/a/base_shear"]
    np.testing.assert_allclose(np.sqrt(s / n), np.sqrt((q**2).mean(axis=0)), rtol=1e-14)
    assert validity.Moments.wants("tanks/a/wall_pressure") is None
    assert validity.Moments.wants("vessel/eta") is None
    assert validity.Moments.wants("tanks/a/probe_elevation") == "abs"


RAO = """\
name: rv
simulation: {{duration: 600.0}}
vessel: {{database: supply80}}
environment:
  waves: {{spectrum: jonswap, hs: {hs}, tp: 9.0, direction_deg: 90}}
tanks:
  - name: cargo
    geometry: {{type: rectangular, length: 20.0, width: 12.0, height: 8.0}}
    fill: 0.3
    liquid: {{density: 820.0}}
    position: [0.0, 0.0, 1.5]
    mesh: {{size: 1.5}}
"""


def test_rao_states_its_validity_from_the_most_probable_maximum(tmp_path, capsys):
    """`slosh rao`: ζ_max is the most probable maximum of the free surface over the case's
    duration from the spectral statistics (σ √(2 ln N)); linear in Hs, so the ratio scales by
    Hs exactly; a calm sea has no warning, a rough one warns on stderr, in --json and in the
    file."""
    for hs in (0.05, 2.0):
        (tmp_path / f"r{hs}.yaml").write_text(RAO.format(hs=hs))
    calm = rao(load_case(tmp_path / "r0.05.yaml"), n_omega=40)
    rough = rao(load_case(tmp_path / "r2.0.yaml"), n_omega=40)
    assert [w for w in calm.warnings if "linear sloshing" in w] == []
    st = rough.statistics["tanks"]["cargo"]["free_surface_max"]
    z = float(np.max(st["mpm_duration"]))
    v = rough.validity["cargo"]
    assert v["linear_validity_zeta_over_depth"] == pytest.approx(z / 2.4, rel=1e-12)
    assert calm.validity["cargo"]["linear_validity_zeta_over_depth"] == pytest.approx(
        v["linear_validity_zeta_over_depth"] * 0.05 / 2.0, rel=1e-9
    )
    assert z / 2.4 > 0.1 and any("MPM|ζ| (600 s)/h" in w for w in rough.warnings)
    assert z / 12.0 > 0.05 and any("MPM|ζ| (600 s)/l" in w for w in rough.warnings)
    # the roof 5.6 m above: z/u = 0.47, below its 0.5, no warning
    assert z / 5.6 < 0.5 and not any("/ullage" in w for w in rough.warnings)
    out = tmp_path / "o"
    assert main(["rao", str(tmp_path / "r2.0.yaml"), "-o", str(out), "--json", "-n", "40"]) == 0
    cap = capsys.readouterr()
    data = json.loads(cap.out.strip().splitlines()[-1])
    assert data["warnings"] == rough.warnings and "linear sloshing" in cap.err
    assert data["linear_validity"]["cargo"]["linear_validity_band"] == "intermediate"
    assert run_info(out / "rv_rao.h5")["warnings"] == rough.warnings
    with h5py.File(out / "rv_rao.h5") as f:
        assert f["tanks/cargo"].attrs["linear_validity_zeta_max_m"] == pytest.approx(z)


def test_run_command_prints_the_validity_warning(tmp_path, capsys):
    case = _tank_case(tmp_path, 0.05, "w")
    assert main(["run", str(case), "-o", str(tmp_path / "o"), "-q"]) == 0
    err = capsys.readouterr().err
    assert "warning: tank 'box': linear sloshing out of range: max|ζ|/h" in err


@pytest.mark.slow
def test_the_readme_baseline_warns_with_its_zeta_over_depth(tmp_path):
    """`make run`'s baseline (cases/supply80_coupled_tank.yaml, 600 s; about 90 s): the README's
    |ζ| = 2.335 m on 4.0 m of oil warns with max|ζ|/h = 0.584, its threshold and the reference."""
    from pathlib import Path

    case = Path(__file__).parents[2] / "cases" / "supply80_coupled_tank.yaml"
    cfg = load_case(case)
    cfg.outputs.plots = False
    p = run(cfg, tmp_path / "b.h5")
    with h5py.File(p) as f:
        z = _largest(f, "cargo")
    msgs = [w for w in run_info(p)["warnings"] if "max|ζ|/h" in w]
    assert z == pytest.approx(2.335, abs=5e-4)
    assert len(msgs) == 1 and f"max|ζ|/h = {z / 4.0:.3g}" in msgs[0]
    assert "threshold 0.1" in msgs[0] and "Faltinsen & Timokha 2009" in msgs[0]


def test_the_row_of_the_largest_value_read_in_blocks_is_that_of_the_whole(tmp_path, monkeypatch):
    """``abs_max_row`` (the plots' snapshot and wall-pressure times) reads a field a block of
    rows at a time and finds the row ``np.argmax(np.max(np.abs(x), axis=1))`` finds in the whole
    array: across block boundaries, the first of tied rows, a negative extreme; rows of NaN
    only are passed over."""
    monkeypatch.setattr(validity, "BLOCK_VALUES", 7 * 5)  # 7 rows of 5 values a block
    rng = np.random.default_rng(3)
    x = rng.normal(size=(50, 5))
    with h5py.File(tmp_path / "f.h5", "w") as f:
        for k, where in enumerate((0, 6, 7, 33, 49)):
            y = x.copy()
            y[where, 2] = -9.0  # the largest |value|, negative
            if where + 8 < len(y):
                y[where + 8, 4] = 9.0  # a tie in a later row (and block): the first row counts
            d = f.create_dataset(f"d{k}", data=y)
            assert validity.abs_max_row(d) == int(np.argmax(np.max(np.abs(y), axis=1))) == where
        y = x.copy()
        y[10:14] = np.nan
        y[20, 1] = np.nan  # a NaN beside finite values: those count
        y[21, 0] = 8.0
        assert validity.abs_max_row(f.create_dataset("nan", data=y)) == 21
        assert validity.abs_max_row(f.create_dataset("none", data=np.full((9, 3), np.nan))) == 0
        field = rng.normal(size=(30, 4, 3))  # rows of 2-D values
        field[17, 3, 2] = 20.0
        assert validity.abs_max_row(f.create_dataset("field", data=field)) == 17
