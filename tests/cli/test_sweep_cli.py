"""`slosh sweep` on the command line: bad sweep specifications are exit 2 with the reason and the
offending values (no traceback), a sweep file as the argument, --dry-run, the folder's files."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from slosh_cli.cli import main
from tests.sweep.cases import write_tank

SLOSH = Path(sys.executable).with_name("slosh")
ENV = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}


@pytest.mark.parametrize(
    "sets, words",
    [
        (["tanks.0.filling=0.3"], ["unknown key 'filling'", "allowed keys there", "fill"]),
        (["tanks.0.fill=0.6:0.2:0.1"], ["empty", "0.6:0.2:0.1"]),
        (["tanks.0.fill=0.2:0.6:0"], ["step 0"]),
        (["tanks.0.fill=half"], ["tanks.0.fill=half", "'half' is not allowed"]),
        (["tanks.0.fill=0.5,1.2,-1"], ["2 of the 3", "tanks.0.fill=1.2", "tanks.0.fill=-1"]),
        (["tanks.0.fill=0.3,0.5", "tanks.0.motion.period=1,2,3"], []),  # valid: the --zip one
    ],
)
def test_bad_sweeps_are_exit_2_with_the_reason_and_the_values(tmp_path, capsys, sets, words):
    case = write_tank(tmp_path)
    args = ["sweep", str(case), "-o", str(tmp_path / "o"), "--dry-run"]
    for s in sets:
        args += ["--set", s]
    if not words:  # the same axes of different lengths under --zip
        args.append("--zip")
        words = ["--zip", "one length", "tanks.0.fill (2)", "tanks.0.motion.period (3)"]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    for w in words:
        assert w in err, err
    assert not (tmp_path / "o").exists()  # nothing was made


def test_through_the_executable(tmp_path):
    case = write_tank(tmp_path)
    r = subprocess.run(
        [str(SLOSH), "sweep", str(case), "--set", "tanks.0.fill=0.5,2"],
        capture_output=True,
        text=True,
        env=ENV,
        timeout=120,
        cwd=tmp_path,
    )
    assert r.returncode == 2 and "tanks.0.fill=2" in r.stderr and "Traceback" not in r.stderr
    r = subprocess.run([str(SLOSH), "sweep", "-h"], capture_output=True, text=True, env=ENV)
    assert r.returncode == 0 and "--set" in r.stdout and "--scheduler" in r.stdout


def test_dry_run_lists_the_cases(tmp_path, capsys):
    case = write_tank(tmp_path)
    assert (
        main(
            [
                "sweep",
                str(case),
                "--set",
                "tanks.0.fill=0.3:0.5:0.1",
                "--dry-run",
                "-o",
                str(tmp_path / "o"),
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "3 case(s)" in out and "0.3" in out and "0.4" in out and "0.5" in out
    assert not (tmp_path / "o").exists()


def test_a_sweep_file_as_the_argument(tmp_path, capsys):
    write_tank(tmp_path)
    sf = tmp_path / "sweep.yaml"
    sf.write_text("case: case.yaml\naxes:\n  tanks.0.fill: [0.3, 0.5]\n")
    out = tmp_path / "o"
    assert main(["sweep", str(sf), "-o", str(out), "-q"]) == 0
    assert capsys.readouterr().out.strip().endswith(str(out))
    names = {p.name for p in out.iterdir()}
    assert {
        "cases",
        "summary.h5",
        "summary.csv",
        "sweep.json",
        "sweep.log",
        "sweep_tanks.0.fill.png",
    } <= names
    sf.write_text("axes:\n  tanks.0.fill: [0.3, 0.5]\n")
    assert main(["sweep", str(sf), "-o", str(out), "-q"]) == 2
    assert "needs 'case:'" in capsys.readouterr().err


def test_seeds_need_random_input(tmp_path, capsys):
    case = write_tank(tmp_path)
    assert main(["sweep", str(case), "--seeds", "3", "--dry-run"]) == 2
    assert "no random input" in capsys.readouterr().err


def test_more_workers_than_processors_is_a_warning(tmp_path, capsys, monkeypatch):
    """--workers above the processors the process may run on: the sweep runs, and says that
    its workers share them (no faster, each holding a case in memory)."""
    import slosh_cli.cli.sweep as cli_sweep

    monkeypatch.setattr(cli_sweep, "cores", lambda: 1)
    case = write_tank(tmp_path, duration=0.4)
    args = ["sweep", str(case), "--set", "tanks.0.fill=0.3,0.5", "--no-plots", "-q"]
    assert main([*args, "-o", str(tmp_path / "two"), "-j", "2"]) == 0
    err = capsys.readouterr().err
    assert "warning: 2 local workers on 1 processor(s)" in err and "--workers" in err
    assert main([*args, "-o", str(tmp_path / "one"), "-j", "1"]) == 0
    assert "local workers on" not in capsys.readouterr().err
