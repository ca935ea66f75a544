"""Time stepping and frequency-domain solution (docs/design.md §1, §7), in three layers:

- :mod:`slosh_cli.coupling.kernels`: the time-stepping kernels (the vessel step with its tanks,
  its compiled loop, the modal and direct Newmark integrators, the DP closed loop) — arrays in,
  arrays out, no case files;
- builders from a validated case to those models:
:func:`slosh_cli.coupling.vessel.params_from_case`,
  :func:`~slosh_cli.coupling.vessel.environment_loads`,
  :func:`slosh_cli.coupling.prescribed.case_runs`, :func:`slosh_cli.coupling.coupled.build_coupled`;
- drivers (case → models → kernel → result file): :mod:`~slosh_cli.coupling.prescribed`
  (tanks under prescribed motion), :mod:`~slosh_cli.coupling.ship_run` (ship-only, DP),
  :mod:`~slosh_cli.coupling.coupled` (ship and tanks), :mod:`~slosh_cli.coupling.runner` (the one
  entry point of a run) and :mod:`~slosh_cli.coupling.frequency` (``slosh rao``).
"""
