"""`slosh run` / `slosh plot` for ship-only and DP cases end to end; cases that cannot run exit
2 with a message (coupled ship–tank cases: tests/cli/test_run_coupled_cli.py)."""

from __future__ import annotations

import math
from pathlib import Path

import h5py
import numpy as np
import yaml

from slosh_cli.cli import main
from slosh_cli.vessel.dynamics import natural_frequency
from slosh_cli.vessel.hydro.database import load_database

CASES = Path(__file__).resolve().parents[2] / "cases"

DECAY = """\
name: cli-decay
simulation: {duration: 40.0, dt: 0.02}
vessel:
  database: supply80
  initial: {eta: [0, 0, 0, 0.1, 0, 0]}
"""


def write(tmp_path: Path, text: str, name: str = "case.yaml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def roll_period(f: h5py.File) -> float:
    t, y = f["time"][()], f["vessel/eta"][:, 3]
    s = np.sign(y)
    i = np.nonzero(s[:-1] * s[1:] < 0)[0]
    tc = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    return 2.0 * float(np.mean(np.diff(tc)))


def test_ship_run_file_plots_overwrite_and_replot(tmp_path, capsys):
    c = write(tmp_path, DECAY)
    out = tmp_path / "res"
    assert main(["run", str(c), "-o", str(out), "--quiet"]) == 0
    h5 = out / "cli-decay.h5"
    assert capsys.readouterr().out.strip().splitlines()[-1] == str(h5)
    with h5py.File(h5) as f:
        assert f.attrs["status"] == "complete"
        for name in ("vessel/eta", "vessel/nu", "vessel/nu_dot", "environment/wave_elevation"):
            assert f[name].attrs["units"] and f[name].attrs["long_name"], name
        period = roll_period(f)
    t_ref = 2 * math.pi / natural_frequency(load_database("supply80"), 3)
    assert abs(period / t_ref - 1) < 0.02, (period, t_ref)
    pngs = {p.name for p in out.glob("*.png")}
    assert pngs == {"cli-decay_motions.png", "cli-decay_motion_spectra.png"}
    # refuses to overwrite; --overwrite replaces
    assert main(["run", str(c), "-o", str(out), "--quiet"]) == 2
    assert "--overwrite" in capsys.readouterr().err
    assert main(["run", str(c), "-o", str(out), "--quiet", "--overwrite"]) == 0
    # re-draw from the file alone (case file gone)
    c.unlink()
    for p in out.glob("*.png"):
        p.unlink()
    redo = tmp_path / "redo"
    capsys.readouterr()
    assert main(["plot", str(h5), "-o", str(redo), "--quiet"]) == 0
    assert capsys.readouterr().out.strip().splitlines()[-1] == str(h5)
    assert {p.name for p in redo.glob("*.png")} == pngs


def test_dp_run_and_plot(tmp_path, capsys):
    d = yaml.safe_load((CASES / "dp_thrusters_on.yaml").read_text())
    d["simulation"]["duration"] = 4.0
    c = write(tmp_path, yaml.safe_dump(d))
    out = tmp_path / "res"
    assert main(["run", str(c), "-o", str(out), "--quiet"]) == 0
    h5 = out / "dp-thrusters-on.h5"
    assert capsys.readouterr().out.strip().splitlines()[-1] == str(h5)
    with h5py.File(h5) as f:
        assert f.attrs["status"] == "complete"
        th = f["thrusters/thrust"][()]
        assert th.shape == (f["time"].shape[0], 4)
        assert np.all(np.abs(th) <= f["thrusters/max_thrust"][()] * (1 + 1e-9))
        assert np.any(f["environment/wave_elevation"][()])
    names = {p.name for p in out.glob("*.png")}
    dp_pngs = {"dp-thrusters-on_dp_footprint.png", "dp-thrusters-on_dp_thrust.png"}
    assert dp_pngs <= names and "dp-thrusters-on_motions.png" in names
    redo = tmp_path / "redo"
    assert main(["plot", str(h5), "-o", str(redo), "--quiet"]) == 0
    assert {p.name for p in redo.glob("*.png")} == names


def test_thrusters_without_vessel_and_empty_case_exit_2(tmp_path, capsys):
    c = write(tmp_path, "name: empty\nsimulation: {duration: 1.0}\n")
    assert main(["run", str(c), "-o", str(tmp_path / "o"), "--quiet"]) == 2
    assert "nothing to run" in capsys.readouterr().err
    c = write(
        tmp_path,
        "name: thr\nsimulation: {duration: 1.0}\n"
        "thrusters: {enabled: true, max_force: [3.0e5, 1.2e5, 9.7e6]}\n",
    )
    assert main(["run", str(c), "-o", str(tmp_path / "o"), "--quiet"]) == 2
    assert "thrusters need a 'vessel:'" in capsys.readouterr().err
