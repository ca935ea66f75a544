"""Option values shared by commands (slosh_cli/cli/options.py): ``--headings`` of `slosh rao`
and `slosh sweep --rao`."""

from __future__ import annotations

from pathlib import Path

import pytest

from slosh_cli.cli import main
from slosh_cli.cli.options import parse_headings
from slosh_cli.errors import SloshInputError

CASE = Path(__file__).resolve().parents[2] / "cases" / "supply80_coupled_tank.yaml"


def test_headings_are_finite_degrees():
    assert parse_headings(None) == [] and parse_headings("") == []
    assert parse_headings("0, 45,90,") == [0.0, 45.0, 90.0]
    assert parse_headings("-30.5") == [-30.5]


@pytest.mark.parametrize(
    "bad, says",
    [
        ("north", "comma-separated"),
        ("0;45", "comma-separated"),
        ("nan", "finite"),
        ("0,inf", "finite"),
    ],  # fmt: skip
)
def test_bad_headings_name_the_option_and_the_value(bad, says):
    with pytest.raises(SloshInputError, match=says) as e:
        parse_headings(bad)
    assert "--headings" in str(e.value) and repr(bad) in str(e.value)


@pytest.mark.parametrize(
    "command", [["rao"], ["sweep", "--rao", "--set", "environment.waves.hs=1,2"]]
)
def test_bad_headings_exit_2_before_anything_runs(tmp_path, capsys, command):
    out = tmp_path / "out"
    argv = [command[0], str(CASE), *command[1:], "--headings", "0,east", "-o", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "--headings" in err and "Traceback" not in err
    assert not out.exists()
