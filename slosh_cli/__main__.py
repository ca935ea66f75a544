"""The ``slosh`` executable (and ``python -m slosh_cli``): the command line of
:mod:`slosh_cli.cli`. A local ``slosh sweep`` first starts the server its worker processes are
forked from (:func:`slosh_cli.workers.prestart`), so that the server's import of the library
(2–3 s) runs beside this process's own and the validation of the cases, instead of after them
(docs/performance.md "Sweeps")."""

from __future__ import annotations

import sys

from slosh_cli.workers import prestart, sweeps_locally


def main() -> None:
    """Run the command line of ``sys.argv``; exits with its status."""
    if sweeps_locally(sys.argv[1:]):
        prestart()
    from slosh_cli.cli import run  # deferred: the server above starts before the library loads

    run()


if __name__ == "__main__":
    main()
