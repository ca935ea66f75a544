"""The mutation list of the physical terms (tests/mutants/mutants.yaml, ``make mutants``) applies to
the code as it is: every entry's original text occurs exactly once in its file and its hint tests
exist. A change that rewrites a perturbed line (the frequency batches of `slosh rao` did, for two
entries) must carry its mutant along, or ``make mutants`` stops on a stale list (exit 2) and the
term goes unchecked."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

RUNNER = Path(__file__).with_name("mutants") / "run.py"


def _runner():
    spec = importlib.util.spec_from_file_location("mutants_run", RUNNER)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def test_every_mutant_of_the_list_applies_to_the_code(capsys):
    try:
        mutants = _runner().load()
    except SystemExit:
        raise AssertionError(capsys.readouterr().err) from None
    assert len(mutants) >= 100
    assert all(m.tests for m in mutants)  # each names the tests expected to kill it
