"""The time-stepping kernels (docs/design.md §7, docs/coupling.md): arrays in, arrays out, never a
case. :mod:`.step` (the one vessel kernel of ship-only, DP and coupled runs), :mod:`.compiled`
(its numba loop, checked against the numpy loop of :mod:`.step`), :mod:`.tank_set` (the tanks
inside the step), :mod:`.tank_run` (a tank's run state and derived outputs), :mod:`.tank_march`
(tanks under prescribed motion), :mod:`.modal_newmark` and :mod:`.direct_newmark` (the tank
integrators), :mod:`.closed_loop` (DP), :mod:`.alloc_lp` (the saturated allocation's linear
program, compiled, for the compiled DP loop), :mod:`.vessel` (the WF response and the LF/WF split),
:mod:`.protocols` (the kernel's collaborators), :mod:`.nonlinear_tank` (the nonlinear multimodal
tank model's time integration), :mod:`.nonlinear_coupled` (the coupled ship + nonlinear tank
step), :mod:`.fnpf2d` (the fully nonlinear 2D reference solver); :mod:`.jit_cache` names numba's
cache folder by the kernels' sources, here, before any kernel is defined."""

from slosh_cli.kernels import jit_cache as _jit_cache

_jit_cache.configure()
