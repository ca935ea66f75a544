"""Every numba kernel states its fast-math flag (slosh_cli.kernels.compiled, module docstring):
numba gives a function that does not state it the flag of whichever caller compiles it first,
and keeps that version in its cache for every later caller — a helper shared by a fast-math loop
and a loop without it then rounds by the order in which the loops were first compiled."""

from __future__ import annotations

import pytest

from slosh_cli.bench import nonlinear_storm
from slosh_cli.kernels import alloc_lp, compiled, nonlinear_coupled, nonlinear_tank

numba = pytest.importorskip("numba")
from numba.core.registry import CPUDispatcher  # noqa: E402

MODULES = [compiled, alloc_lp, nonlinear_coupled, nonlinear_tank, nonlinear_storm]


@pytest.mark.parametrize("module", MODULES, ids=lambda m: m.__name__)
def test_every_kernel_states_its_fastmath_flag(module):
    own = module.__name__
    kernels = {name: f for name, f in vars(module).items()
               if isinstance(f, CPUDispatcher) and f.py_func.__module__ == own}  # fmt: skip
    assert kernels, module.__name__
    unstated = sorted(name for name, f in kernels.items() if "fastmath" not in f.targetoptions)
    assert not unstated, unstated


def test_the_shared_helpers_are_fast_math_as_the_vessel_loop_compiles_them():
    """The DP loop, the ship's nonlinear input and the allocation's linear program, called by
    both the vessel loop (fast-math) and the nonlinear step (not): fast-math whoever calls them
    first."""
    shared = [compiled.nonlinear, compiled._dp_advance, compiled._dp_command,
              compiled._dp_saturated, compiled._dp_finish, compiled._mv21, alloc_lp.saturated,
              alloc_lp.unit_commands]  # fmt: skip
    assert all(f.targetoptions["fastmath"] is True for f in shared)
    assert compiled.march_steps.targetoptions["fastmath"] is True
    assert nonlinear_coupled.march_mixed.targetoptions["fastmath"] is False
