"""`slosh compare`: exit 0 on identical runs, 1 on a changed one with the report naming the
quantity; a changed sign or a factor of 1e-4 is caught at the default tolerance, round-off is
not; sweep folders."""

from __future__ import annotations

import shutil

import h5py
import numpy as np
import pytest

from slosh_cli.cli import main
from tests.sweep.cases import write_tank


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("compare")
    case = write_tank(tmp)
    assert main(["run", str(case), "-o", str(tmp / "a"), "-q"]) == 0
    return tmp / "a" / "tiny.h5"


def _copy(run, tmp_path, edit=None):
    b = tmp_path / "b.h5"
    shutil.copy(run, b)
    if edit is not None:
        with h5py.File(b, "a") as f:
            edit(f)
    return b


def test_identical_runs(run, tmp_path, capsys):
    assert main(["compare", str(run), str(_copy(run, tmp_path))]) == 0
    assert "identical within tolerance" in capsys.readouterr().out


def _scale(name, col, factor):
    def edit(f):
        d = f[name]
        x = d[()]
        x[:, col] *= factor
        d[...] = x

    return edit


@pytest.mark.parametrize(
    "name, col, factor, label",
    [
        ("tanks/box/base_shear", 1, -1.0, "tanks/box/base_shear[y]"),  # a sign
        ("tanks/box/probe_elevation", 0, 1.0001, "tanks/box/probe_elevation[0]"),  # a factor
        ("tanks/box/overturning_moment", 0, 1.00001, "tanks/box/overturning_moment[x]"),
    ],
)
def test_a_changed_quantity_is_exit_1_and_named(run, tmp_path, capsys, name, col, factor, label):
    b = _copy(run, tmp_path, _scale(name, col, factor))
    assert main(["compare", str(b), str(run)]) == 1
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if x.startswith(label))
    assert "BEYOND TOLERANCE" in line
    assert "difference(s) beyond tolerance" in out
    # a looser tolerance accepts a small factor (not the sign)
    code = main(["compare", str(b), str(run), "--rtol", "1e-3"])
    assert code == (1 if factor < 0 else 0)


def test_round_off_passes(run, tmp_path):
    """Relative noise of 1e-12 on every value (more than two machines differ by over such a
    run, docs/sweep.md) passes; so does noise on a column that is zero by symmetry (the
    longitudinal shear of a tank in sway), judged against its unit group's scale."""
    rng = np.random.default_rng(1)

    def edit(f):
        def noisy(name, obj):
            if isinstance(obj, h5py.Dataset) and obj.dtype.kind == "f" and obj.size:
                x = obj[()]
                obj[...] = x * (1 + 1e-12 * rng.standard_normal(x.shape))

        f.visititems(noisy)
        d = f["tanks/box/base_shear"]
        x = d[()]
        x[:, 0] = 1e-13 * rng.standard_normal(len(x))
        d[...] = x

    assert main(["compare", str(_copy(run, tmp_path, edit)), str(run)]) == 0


def test_structure_differences(run, tmp_path, capsys):
    def edit(f):
        del f["tanks/box/wall_loads"]
        f.attrs["status"] = "failed"

    assert main(["compare", str(_copy(run, tmp_path, edit)), str(run)]) == 1
    out = capsys.readouterr().out
    assert "tanks/box/wall_loads: only in" in out and "status: 'failed' against 'complete'" in out
    assert main(["compare", str(run), str(tmp_path)]) == 2  # a file against a folder


def test_sweep_folders(tmp_path, capsys):
    case = write_tank(tmp_path)
    for d in ("x", "y"):
        assert (
            main(
                [
                    "sweep",
                    str(case),
                    "--set",
                    "tanks.0.fill=0.3,0.5",
                    "-o",
                    str(tmp_path / d),
                    "-q",
                    "--no-plots",
                ]
            )
            == 0
        )
    assert main(["compare", str(tmp_path / "x"), str(tmp_path / "y")]) == 0
    h = next((tmp_path / "x" / "cases").glob("*.h5"))
    with h5py.File(h, "a") as f:
        f["tanks/box/probe_elevation"][...] = 2 * f["tanks/box/probe_elevation"][()]
    capsys.readouterr()
    assert main(["compare", str(tmp_path / "x"), str(tmp_path / "y")]) == 1
    assert f"{h.stem}: tanks/box/probe_elevation[0]" in capsys.readouterr().out
