"""Command-line conventions: --version, -h/--help on every command, --debug, exit codes, `slosh
check` / `slosh validate CASE`, commands whose module fails to import — through
``slosh_cli.cli.main`` and through the installed ``slosh`` executable."""

from __future__ import annotations

import errno
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from slosh_cli.cli import COMMANDS, SUMMARY, main
from slosh_cli.constants import __version__

SLOSH = Path(sys.executable).with_name("slosh")
ENV = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}

CASE = """\
name: conv
simulation: {duration: 2.0}
tanks:
  - name: box
    geometry: {type: rectangular, length: 0.4, width: 1.0, height: 1.0}
    mesh: {size: 0.1, grading: 1.0}
    motion: {type: harmonic, dof: sway, amplitude: 0.01, period: 1.5}
"""


def slosh(*args: str, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(SLOSH), *args], capture_output=True, text=True, env=ENV, timeout=timeout
    )


def python(code: str, env: dict = ENV) -> subprocess.CompletedProcess:
    """``code`` run by this interpreter in a fresh process (``python -c``)."""
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120
    )


def write(tmp_path: Path, text: str = CASE) -> Path:
    p = tmp_path / "case.yaml"
    p.write_text(text)
    return p


def test_version(capsys):
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"slosh {__version__}"
    r = slosh("--version")
    assert r.returncode == 0 and r.stdout.strip() == f"slosh {__version__}"


@pytest.mark.parametrize("command", [None, *COMMANDS])
def test_short_and_long_help_on_every_command(capsys, command):
    args = [] if command is None else [command]
    for flag in ("-h", "--help"):
        assert main([*args, flag]) == 0
        out = capsys.readouterr().out
        assert "Usage: slosh" in out and "--help" in out and "-h" in out


def test_help_and_usage_errors_through_the_executable():
    r = slosh("-h")
    assert r.returncode == 0 and all(c in r.stdout for c in COMMANDS)
    r = slosh("run", "-h")
    assert r.returncode == 0 and "--overwrite" in r.stdout
    assert slosh("run").returncode == 2  # missing argument
    assert slosh("no-such-command").returncode == 2


def test_exit_codes_through_the_executable(tmp_path):
    r = slosh("check", str(tmp_path / "nope.yaml"))
    assert r.returncode == 2 and "case file not found" in r.stderr
    bad = write(tmp_path, CASE.replace("fill", "fill").replace("length: 0.4", "length: true"))
    r = slosh("check", str(bad))
    assert r.returncode == 2 and "tanks[0].geometry.length" in r.stderr
    assert "Traceback" not in r.stderr
    r = slosh("check", str(write(tmp_path)))
    assert r.returncode == 0 and "ok: 'conv' is a valid case" in r.stdout


def test_the_executable_ends_with_the_heap_frozen_and_its_exit_handlers_run(tmp_path):
    """The console entry point (``cli.run``) ends without the interpreter's tear-down
    (``workers.end_process``: tests/test_workers.py) and with the collector's heap frozen (for
    the ordinary end, where a thread still runs): docs/performance.md "The end of a process".
    It keeps the command's exit code, runs the exit handlers and flushes what was printed."""
    code = (
        "import atexit, gc, sys\n"
        "from slosh_cli import cli\n"
        "atexit.register(lambda: print('frozen', gc.get_freeze_count() > 0, flush=True))\n"
        f"sys.argv = ['slosh', 'check', {str(write(tmp_path))!r}]\n"
        "cli.run()\n"
    )
    buffered = {k: v for k, v in ENV.items() if k != "PYTHONUNBUFFERED"}  # stdout held
    r = python(code, buffered)
    assert r.returncode == 0, r.stderr
    assert "ok: 'conv' is a valid case" in r.stdout and r.stdout.rstrip().endswith("frozen True")
    bad = python(code.replace("case.yaml", "nope.yaml"), buffered)
    assert bad.returncode == 2 and "case file not found" in bad.stderr


def test_unexpected_errors_are_one_line_unless_debug(tmp_path, capsys, monkeypatch):
    """An error that is neither bad input nor a failed simulation: exit 1, one line naming the
    exception and the hint; with --debug (anywhere on the line) or SLOSH_DEBUG=1 the full
    traceback."""
    import slosh_cli.cli.check as check

    def broken(path):
        raise ZeroDivisionError("boom")

    monkeypatch.setattr(check, "check_report", broken)
    case = str(write(tmp_path))
    assert main(["check", case]) == 1
    err = capsys.readouterr().err
    assert "error: unexpected ZeroDivisionError: boom" in err and "--debug" in err
    assert "Traceback" not in err
    for argv in (["--debug", "check", case], ["check", case, "--debug"]):
        assert main(argv) == 1
        err = capsys.readouterr().err
        assert "Traceback (most recent call last)" in err and "ZeroDivisionError: boom" in err
    monkeypatch.setenv("SLOSH_DEBUG", "1")
    assert main(["check", case]) == 1
    assert "Traceback" in capsys.readouterr().err


def test_check_prints_the_resolved_case_the_mesh_and_the_dofs(tmp_path, capsys):
    """A 0.4 × 1 × 1 m box, half full, element size 0.1 m, no grading: 4 × 10 × 5 bricks, 5 × 11
    × 6 = 330 nodes (one pressure DOF each), 5 × 11 = 55 on the free surface; 2 s at the
    default dt 0.02 s: 100 steps."""
    assert main(["check", str(write(tmp_path))]) == 0
    out = capsys.readouterr().out
    assert "dt: 0.02" in out and "sound_speed: .inf" in out and "grading: 1.0" in out
    assert "slosh run: tanks under prescribed motion" in out
    assert "steps: 100, output rows: 101" in out
    assert "tank 'box': 3D bricks: 330 nodes, 200 elements, 55 free-surface nodes" in out
    assert "330 DOFs, 55 free-surface DOFs" in out
    assert "result file: ≈ " in out and "datasets, 101 rows, 101 field rows)" in out
    assert "not available" not in out
    assert main(["check", str(write(tmp_path)), "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["tanks"][0]["dofs"] == 330 and r["run_kind"] == "tank" and r["warnings"] == []
    assert r["resolved"]["tanks"][0]["liquid"]["sound_speed"] == "inf"


def test_check_refuses_what_run_would_refuse(tmp_path, capsys):
    c = write(tmp_path, CASE.replace("duration: 2.0", "duration: 20.0, dt: 2.0"))
    assert main(["check", str(c)]) == 2
    assert "more than half the period 1.5 s" in capsys.readouterr().err
    c = write(tmp_path, CASE + "vessel: {database: supply80}\n")
    assert main(["check", str(c)]) == 2
    assert "tanks[0].motion: a tank of a case with a vessel moves with the ship" in (
        capsys.readouterr().err
    )


def test_check_prints_the_warnings(tmp_path, capsys):
    c = write(tmp_path, CASE.replace("duration: 2.0", "duration: 2.0, dt: 0.1"))
    assert main(["check", str(c)]) == 0
    assert "warning: simulation.dt = 0.1 s gives 15.0 steps per period" in capsys.readouterr().out


def test_validate_with_a_case_checks_it(tmp_path, capsys):
    """`slosh validate CASE` validates the case (as `slosh check`); without a case it runs the
    benchmarks (tests/cli/test_modes_cli.py::test_validate_command)."""
    c = str(write(tmp_path))
    assert main(["validate", c]) == 0
    assert "ok: 'conv' is a valid case" in capsys.readouterr().out
    assert main(["validate", c, "--group", "curved"]) == 2
    assert "does not apply to a case file" in capsys.readouterr().err
    assert main(["validate", str(tmp_path / "nope.yaml")]) == 2


def test_a_command_whose_module_fails_to_import_says_so():
    """The module of `slosh plot` cannot be imported: the command stays listed, and using it
    fails with exit 1 naming the module and the reason; the other commands work."""
    code = (
        "import sys\n"
        "sys.modules['slosh_cli.cli.plot'] = None\n"
        "from slosh_cli.cli import main, UNAVAILABLE\n"
        "assert main(['--version']) == 0\n"
        "assert main(['-h']) == 0\n"
        "sys.exit(main(['plot', 'x.h5', '-o', 'y']))\n"
    )
    r = python(code)
    assert r.returncode == 1, r.stderr
    assert "command 'plot' is unavailable: importing slosh_cli.cli.plot failed" in r.stderr
    assert "ModuleNotFoundError" in r.stderr
    assert "plot" in r.stdout and "unavailable" in r.stdout  # listed in the help


def test_a_named_command_imports_its_own_module_alone():
    """`slosh check …` imports slosh_cli.cli.check and none of the other command modules (nor
    xarray, which `slosh export` needs): a process that runs one command starts without the
    others' imports; the help, asked for afterwards in the same process, lists every command
    and imports none of the others either."""
    code = (
        "import sys\n"
        "from slosh_cli.cli import COMMANDS, main\n"
        "assert main(['check', 'nope.yaml']) == 2\n"
        "print(sorted(m for m in sys.modules if m.startswith('slosh_cli.cli.')),\n"
        "      'xarray' in sys.modules)\n"
        "assert main(['-h']) == 0\n"
        "print(sorted(m for m in sys.modules if m.startswith('slosh_cli.cli.')))\n"
        "assert main(['check', 'nope.yaml']) == 2\n"
    )
    r = python(code)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.strip().splitlines()
    assert lines[0] == "['slosh_cli.cli.check'] False", lines[0]
    assert lines[-1] == "['slosh_cli.cli.check']", lines[-1]
    assert all(c in r.stdout for c in COMMANDS)


def test_a_sweep_imports_no_other_command():
    """`slosh sweep` (here refused: no such case) imports slosh_cli.cli.sweep and the parsers
    it shares with other commands (slosh_cli.cli.options), not `slosh rao`'s module, which it
    took ``--headings``'s parser from."""
    code = (
        "import sys\n"
        "from slosh_cli.cli import main\n"
        "assert main(['sweep', 'nope.yaml', '--set', 'simulation.dt=0.01,0.02']) == 2\n"
        "print(sorted(m for m in sys.modules if m.startswith('slosh_cli.cli.')))\n"
    )
    r = python(code)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "['slosh_cli.cli.options', 'slosh_cli.cli.sweep']", r.stdout


def test_the_help_lists_every_command_without_importing_the_solvers():
    """`slosh -h` in a fresh process: every command on one line of its summary
    (slosh_cli.cli.SUMMARY), and none of the command modules, numba, scipy or xarray imported
    (they made the help take 4.5 s; docs/performance.md "Start-up"). The long help of a command
    is its own: `slosh run -h` shows its options."""
    code = (
        "import sys\n"
        "from slosh_cli.cli import main\n"
        "assert main(['-h']) == 0\n"
        "heavy = ('numba', 'scipy', 'xarray', 'skfem', 'matplotlib')\n"
        "print(sorted(m for m in sys.modules if m.startswith('slosh_cli.cli.')\n"
        "             or m.split('.')[0] in heavy))\n"
    )
    env = {**ENV, "COLUMNS": "200"}
    r = python(code, env)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines()[-1] == "[]"
    assert set(SUMMARY) == set(COMMANDS)
    for name, line in SUMMARY.items():
        assert "\n" not in line and len(line) <= 62, name  # one line of an 80-column help
        assert any(name in row and line in row for row in r.stdout.splitlines()), name
    r = slosh("run", "-h")
    assert r.returncode == 0 and "--overwrite" in r.stdout and SUMMARY["run"] not in r.stdout


LONG_NAME = "a" * 300  # one path part beyond the 255 bytes a Linux file system holds


@pytest.mark.parametrize(
    "argv",
    [
        ["run", LONG_NAME],
        ["check", LONG_NAME],
        ["plot", LONG_NAME],
        ["report", LONG_NAME],
        ["compare", LONG_NAME, LONG_NAME],
        ["sweep", LONG_NAME],
        ["modes", LONG_NAME],
        ["rao", LONG_NAME],
        ["validate", LONG_NAME],
    ],
    ids=lambda a: a[0] if isinstance(a, list) else None,
)
def test_a_file_name_no_file_system_holds_is_bad_input(argv, capsys):
    """A path part longer than the file system allows is an input error wherever the command
    meets it (exit 2, the name shortened and the limit), not an unexpected OSError (exit 1)."""
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "file system cannot hold" in err and "at most 255" in err, err
    assert "unexpected" not in err and "Traceback" not in err


def test_an_output_folder_no_file_system_holds_is_bad_input(tmp_path, capsys):
    assert main(["run", str(write(tmp_path)), "-o", str(tmp_path / LONG_NAME)]) == 2
    err = capsys.readouterr().err
    assert "file system cannot hold" in err and "unexpected" not in err, err


def test_other_os_errors_stay_unexpected(tmp_path, capsys, monkeypatch):
    """Only the impossible name is bad input: a full disk or a denied permission met in the same
    place stays an unexpected error (exit 1), named as such."""
    import slosh_cli.cli.check as check

    for err_no in (errno.ENOSPC, errno.EACCES):

        def broken(path, err_no=err_no):
            raise OSError(err_no, os.strerror(err_no), str(path))

        monkeypatch.setattr(check, "check_report", broken)
        assert main(["check", str(write(tmp_path))]) == 1
        err = capsys.readouterr().err
        assert "error: unexpected" in err and "cannot hold" not in err
