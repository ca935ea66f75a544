"""The numba warm-up (slosh_cli.runs.warm): its tiny cases reach every compiled kernel with the
argument types of the runs, so that a process started after it loads them from numba's cache."""

from __future__ import annotations

import pytest

from slosh_cli.kernels import compiled, nonlinear_coupled, nonlinear_tank
from slosh_cli.runs import warm


def _layouts(sig) -> tuple[str, str]:
    """The array layouts ('C' or 'A') of Φ and Q in a march_steps signature (VesselStep fields
    3 and 5)."""
    step = sig[2]
    return step.types[3].layout, step.types[5].layout


@pytest.fixture(scope="module")
def warmed():
    return {g: warm.warm(g) for g in warm.GROUPS}


def test_every_case_of_the_warm_up_runs(warmed):
    names = [n for times in warmed.values() for n in times]
    assert len(names) == sum(len(cases) for cases in warm.GROUPS.values())
    assert len(set(names)) == len(names)  # one name per case


def test_the_warm_up_reaches_the_compiled_kernels_with_one_vessel_step_signature(warmed):
    """The coupled linear tank (trapezoidal step: Φ, Q arrays of their own) and the ship alone
    under DP (exponential step: Φ, Q views of one matrix exponential, passed as contiguous
    copies) share one signature of the step loop (the DP loop and its linear program are
    compiled inside it): a second layout would be a second compilation of ≈ 50 s in every
    fresh process that meets it. The coupled nonlinear tank's march (alone and with linear
    tanks: one signature, the empty packed linear tanks have the types of a mix's) and the
    nonlinear tank's step are compiled too (numba's dispatchers list what this process compiled
    or loaded)."""
    layouts = [_layouts(s) for s in compiled.march_steps.signatures]
    assert layouts == [("C", "C")], layouts
    for kernel in (nonlinear_coupled.march_mixed, nonlinear_tank.advance):
        assert kernel.signatures, kernel
