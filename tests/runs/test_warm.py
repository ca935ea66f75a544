"""The numba warm-up (slosh_cli.runs.warm): its tiny cases reach every compiled kernel with the
argument types of the runs, so that a process started after it loads them from numba's cache."""

from __future__ import annotations

import json
import subprocess
import sys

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


def _never_called(x):  # a kernel whose cache index nothing ever writes
    return x


def test_cache_is_warm_after_the_warm_up_and_not_with_a_kernel_never_compiled(warmed):
    assert warm.cache_is_warm()
    numba = pytest.importorskip("numba")
    fresh = numba.njit(cache=True)(_never_called)
    assert not warm.cache_is_warm((*warm.ENTRY_POINTS, fresh))


def test_load_cached_reads_every_entry_point_and_compiles_nothing(warmed):
    """In a fresh process (as the sweep's worker server): each entry point has a signature
    afterwards, each found in numba's cache (its hits), none compiled (no miss)."""
    code = (
        "import json\n"
        "from slosh_cli.runs import warm\n"
        "n = warm.load_cached()\n"
        "ks = warm.ENTRY_POINTS\n"
        "print(json.dumps([n, [sum(k.stats.cache_hits.values()) for k in ks],\n"
        "                  [sum(k.stats.cache_misses.values()) for k in ks]]))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    n, hits, misses = json.loads(out.stdout.strip().splitlines()[-1])
    assert n >= len(warm.ENTRY_POINTS) and min(hits) >= 1 and max(misses) == 0, (n, hits, misses)
