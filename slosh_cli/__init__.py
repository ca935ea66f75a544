"""slosh: fully coupled ship motion and liquid sloshing in cargo tanks.

The library is organised one subpackage per concern (docs/design.md §1):
``config`` (case schema), ``geometry`` and ``mesh`` (tank shapes, FE meshes), ``fem``
(assembly, eigen-solvers), ``tank`` (the sloshing model), ``environment`` (waves, wind,
current), ``vessel`` (hydrodynamics, 6-DOF model, thrusters), ``coupling`` (time stepper),
``io`` (HDF5), ``plots`` and ``cli``. The library never imports ``cli`` or ``plots``.

:func:`open_result` reads any result file as a labelled :class:`xarray.Dataset`
(:func:`slosh_cli.io.xarray.open_result`, docs/results.md; xarray is imported on first use).
"""

__version__ = "0.1.0"

#: Standard gravity [m/s^2] (docs/design.md §3).
G = 9.81
#: Sea-water density [kg/m^3] (docs/design.md §3).
RHO_WATER = 1025.0

__all__ = ["G", "RHO_WATER", "__version__", "open_result"]


def __getattr__(name: str):
    # ``slosh_cli.open_result`` without importing xarray with every ``import slosh_cli``
    if name == "open_result":
        from slosh_cli.io.xarray import open_result

        return open_result
    raise AttributeError(f"module 'slosh_cli' has no attribute {name!r}")
