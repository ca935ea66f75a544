"""The sloshing model of a tank: build (mesh + FE, :func:`slosh_cli.tank.tank_model.build_tank`),
natural modes (:func:`slosh_cli.tank.modes.tank_modes`), time response.

The package itself imports nothing: a module that needs one of its light parts (the linear
theory's validity measures, :mod:`slosh_cli.tank.validity`, which every result file's writer
reads) does not load the FE solvers with it (docs/performance.md "Start-up")."""
