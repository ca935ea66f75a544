"""Command line (Typer). A thin layer over library functions (docs/conventions.md, "Command
line"). Exit codes: 0 success, 1 a failed simulation or an unexpected error,
2 bad input (Typer/Click usage errors are 2 as well; so is a path no file system can hold, met
anywhere: :func:`_impossible_name`), 130 / 143 interrupted by SIGINT / SIGTERM.

Every command takes ``-h`` / ``--help``; ``slosh --version`` prints the version; ``--debug``
(anywhere on the line, or ``SLOSH_DEBUG=1``) shows the full traceback of an unexpected error,
which otherwise is one line with a hint. A command whose module fails to import stays listed and
fails with an error naming the module (exit 1), instead of vanishing.

The help (``slosh``, ``slosh -h``) lists the commands by their one-line summaries
(:data:`SUMMARY`) without importing their modules: a command's module is imported when the line
names it, so the help starts as fast as the package does (docs/performance.md "Start-up").
"""

from __future__ import annotations

import errno
import gc
import importlib
import importlib.util
import os
import sys
import traceback

# Sparse factorizations (SuperLU) are single-threaded and the dense work is small: multi-threaded
# OpenBLAS only thrashes (on 2 cores the modes eigen-solve ran 2.9x slower), and sweeps run one
# process per core anyway. Must be set before numpy loads; a user's own setting wins.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import typer

try:  # typer >= 0.20 vendors its own click
    from typer import _click as click
except ImportError:  # pragma: no cover - older typer depends on click
    import click

from slosh_cli.constants import __version__
from slosh_cli.errors import SloshInputError, SloshRunError
from slosh_cli.io import interrupts
from slosh_cli.io.hdf5 import abort_active, unclosed
from slosh_cli.workers import end_process

app = typer.Typer(
    name="slosh",
    help="Fully coupled ship motion and liquid sloshing in cargo tanks.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)

#: command name → module of ``slosh_cli.cli`` that defines it
COMMANDS = {
    "modes": "modes",
    "run": "run",
    "rao": "rao",
    "check": "check",
    "plot": "plot",
    "hydro": "hydro",
    "validate": "validate",
    "sweep": "sweep",
    "compare": "compare",
    "report": "report",
    "export": "export",
    "capability": "capability",
    "operability": "operability",
}

#: command name → its line in the help's list of commands (the long help is the docstring of
#: the command's function, shown by ``slosh <command> -h``)
SUMMARY = {
    "modes": "Natural sloshing modes of each tank and its GM loss.",
    "run": "Time-domain run: tanks, a ship, or both coupled.",
    "rao": "Coupled RAOs, tank responses and sea-state statistics.",
    "check": "Validate a case; exit 0 when `slosh run` would start.",
    "plot": "Re-draw the plots of a result file.",
    "hydro": "Hull hydrodynamics by BEM, or from another tool's files.",
    "validate": "Run the analytic and published benchmarks, or check a case.",
    "sweep": "Run a case over values of its keys; parallel, resumable.",
    "compare": "Compare two runs; exit 1 beyond the tolerance.",
    "report": "Write a run as one self-contained HTML file.",
    "export": "Write a result file as CSV.",
    "capability": "DP capability: the largest wind held, per direction.",
    "operability": "Operability over a scatter diagram, per heading.",
}

#: command name → why its module could not be imported
UNAVAILABLE: dict[str, str] = {}

#: "registered": the commands whose module was imported; "listed": those standing in the help
#: by their summary alone (their module not imported)
_state = {"registered": set(), "listed": set(), "debug": False}


class CommandUnavailable(RuntimeError):
    """A command whose module failed to import (exit 1)."""


def _version(value: bool) -> None:
    if value:
        typer.echo(f"slosh {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="print the version and exit"
    ),
    debug: bool = typer.Option(
        False, "--debug", help="show the full traceback of an unexpected error"
    ),
) -> None:
    """Fully coupled ship motion and liquid sloshing in cargo tanks."""
    if debug:
        _state["debug"] = True


def _unavailable_command(name: str, module: str, reason: str) -> None:
    def command(ctx: typer.Context) -> None:
        raise CommandUnavailable(
            f"command {name!r} is unavailable: importing {module} failed: {reason}"
        )

    command.__doc__ = f"(unavailable: importing {module} failed)"
    app.command(
        name=name,
        context_settings={"ignore_unknown_options": True, "allow_extra_args": True},
    )(command)


def _named_command(argv: list[str]) -> str | None:
    """The command a command line names (its first word that is not an option), if it is one of
    :data:`COMMANDS`; None otherwise (no command, help, a usage error)."""
    words = [a for a in argv if not a.startswith("-")]
    return words[0] if words and words[0] in COMMANDS else None


def _register(argv: list[str] | None = None) -> None:
    """Make the commands known to ``app``: the named command's module imported (importing it adds
    the command) when the line names one; otherwise (the help, a usage error) every command
    listed by its :data:`SUMMARY` without importing its module — the modules' imports (numba,
    scipy, xarray among them) would add seconds to the help. A module that fails to import, or
    that cannot be found when the help lists it, is replaced by a command that reports the
    failure."""
    named = _named_command(argv or [])
    if named is not None:
        _import_command(named)
        return
    for name, mod in COMMANDS.items():
        if name in _state["registered"] or name in _state["listed"]:
            continue
        module = f"slosh_cli.cli.{mod}"
        if importlib.util.find_spec(module) is None:
            _state["registered"].add(name)
            UNAVAILABLE[name] = f"ModuleNotFoundError: no module named {module!r}"
            _unavailable_command(name, module, UNAVAILABLE[name])
            continue
        _state["listed"].add(name)
        _listed_command(name)


def _import_command(name: str) -> None:
    """Import the module of command ``name`` (once); its line in the help is its summary."""
    if name in _state["registered"]:
        return
    _state["registered"].add(name)
    if name in _state["listed"]:  # the help's stand-in gives way to the command itself
        _state["listed"].discard(name)
        app.registered_commands[:] = [c for c in app.registered_commands if c.name != name]
    module = f"slosh_cli.cli.{COMMANDS[name]}"
    try:
        importlib.import_module(module)
    except Exception as exc:  # a broken or missing command module: say so when it is used
        reason = f"{type(exc).__name__}: {exc}"
        UNAVAILABLE[name] = reason
        _unavailable_command(name, module, reason)
        return
    for info in app.registered_commands:
        if (info.name or info.callback.__name__.replace("_", "-")) == name:
            info.short_help = info.short_help or SUMMARY[name]


def _listed_command(name: str) -> None:
    """The help's stand-in for command ``name``: its summary, its module not imported. Never
    run: a line that names the command imports the command itself first (:func:`_register`)."""

    def command(ctx: typer.Context) -> None:
        raise CommandUnavailable(f"command {name!r} was listed but not loaded")

    app.command(
        name=name,
        help=SUMMARY[name],
        context_settings={"ignore_unknown_options": True, "allow_extra_args": True},
    )(command)


def debug_enabled() -> bool:
    """Whether ``--debug`` (or ``SLOSH_DEBUG=1``) was given."""
    return _state["debug"]


def _take_debug(argv: list[str]) -> list[str]:
    """``argv`` without ``--debug`` (accepted anywhere on the line); sets the debug flag."""
    rest = [a for a in argv if a != "--debug"]
    _state["debug"] = len(rest) != len(argv) or os.environ.get("SLOSH_DEBUG", "") not in (
        "",
        "0",
    )
    return rest


def _abort(reason: str) -> None:
    """Interrupt watcher (:mod:`slosh_cli.io.interrupts`): the main thread is stuck in a native
    computation; close the open result files as incomplete and say where they are."""

    paths = abort_active(reason)
    print(f"{reason} (stopped inside a long computation)", file=sys.stderr)
    for p in paths:
        print(f"partial result: {p}", file=sys.stderr)


def _unexpected(exc: BaseException) -> int:
    if debug_enabled():
        traceback.print_exception(type(exc), exc, exc.__traceback__, file=sys.stderr)
    else:
        print(
            f"error: unexpected {type(exc).__name__}: {exc}\n"
            "(run again with --debug for the full traceback)",
            file=sys.stderr,
        )
    return 1


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; returns the exit code instead of raising (tests call this directly)."""
    argv = _take_debug(list(sys.argv[1:] if argv is None else argv))
    _register(argv)
    interrupts.reset()
    try:
        with interrupts.handled(on_abort=_abort):
            result = app(args=argv, standalone_mode=False, prog_name="slosh")
        if interrupts.pending() is not None:
            print(interrupts.describe(), file=sys.stderr)
            return interrupts.exit_code()
        return int(result) if isinstance(result, int) else 0
    except typer.Exit as exc:
        return int(getattr(exc, "exit_code", 0) or 0)
    except click.ClickException as exc:
        exc.show()
        return 2
    except (typer.Abort, KeyboardInterrupt):
        print(interrupts.describe(), file=sys.stderr)
        return interrupts.exit_code()
    except SloshInputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except SloshRunError as exc:
        if debug_enabled():
            traceback.print_exception(type(exc), exc, exc.__traceback__, file=sys.stderr)
        print(f"simulation failed: {exc}", file=sys.stderr)
        return 1
    except CommandUnavailable as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except Exception as exc:
        impossible = _impossible_name(exc)
        if impossible is not None:
            print(f"error: {impossible}", file=sys.stderr)
            return 2
        return _unexpected(exc)


def _impossible_name(exc: BaseException) -> str | None:
    """The message for a path no file system can hold — a part longer than its limit
    (ENAMETOOLONG: 255 bytes on Linux), a NUL byte — given on the command line or in a case or
    criteria file, wherever it reached the operating system: an input error (exit 2), not an
    unexpected one. None for any other error (a full disk, a permission stays exit 1)."""
    if isinstance(exc, OSError) and exc.errno == errno.ENAMETOOLONG:
        name = str(exc.filename) if exc.filename is not None else "a path"
        longest = max((len(part.encode()) for part in name.split(os.sep)), default=0)
        shown = name if len(name) <= 80 else name[:60] + "…" + name[-12:]
        return (
            f"{shown}: a file name the file system cannot hold (a part of {longest} bytes; at "
            "most 255 per part): give an existing file or folder"
        )
    if isinstance(exc, ValueError) and "null byte" in str(exc):
        return (
            "a path holds a NUL byte (\\0), which no file name can: give an existing file or folder"
        )
    return None


def run() -> None:
    """Console-script entry point (``slosh``). A result file HDF5 could not close (a disk that
    filled up inside its write: :func:`slosh_cli.io.hdf5.unclosed`) would crash the library's
    clean-up at exit: the process then ends without it, keeping the exit code.

    Any other command ends without the interpreter's tear-down of its modules
    (:func:`slosh_cli.workers.end_process`: the exit handlers run, the standard streams are
    flushed, then ``os._exit``), which freed memory the system takes back anyway and took
    0.02–0.05 s more after the last output (docs/performance.md "The end of a process"). Where a
    thread still runs, the ordinary end, with the collector's heap frozen (``gc.freeze``):
    the tear-down then does not run the cycle collector over every object the library and
    numba's loaded kernels hold (0.4–0.7 s)."""
    code = main()
    if unclosed():
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    gc.freeze()
    end_process(code)
