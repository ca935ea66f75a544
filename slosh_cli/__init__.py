"""slosh: fully coupled ship motion and liquid sloshing in cargo tanks.

The public API, a flat façade over the layers (docs/design.md §1), so that scripts and tests
need not know where a function lives::

    import slosh_cli as slosh

    case = slosh.load_case("cases/supply80_coupled_tank.yaml")   # validated, SI, defaults
    notes = slosh.check_case(case)            # warnings; SloshInputError for what cannot run
    path = slosh.run(case, "outputs/supply80-coupled-tank.h5")   # any kind of run
    ds = slosh.open_result(path)              # labelled xarray.Dataset (docs/results.md)
    res = slosh.rao(case)                     # coupled RAOs (slosh.write_rao(res, path, case))
    out = slosh.sweep("cases/paper/hs_sweep.yaml", output_dir="outputs/hs")
    slosh.compare("a.h5", "b.h5", rtol=0.0).ok

The layers below it, top to bottom: ``cli`` → ``sweep`` → ``runs`` (drivers) → ``models`` (case
→ model objects) → ``kernels`` (arrays in, arrays out) → ``tank`` | ``vessel`` → ``environment``
→ ``fem`` → ``mesh`` → ``geometry``; ``io`` (result files) beside ``models``, ``plots`` beside
``sweep``; the case schema ``config``, the result layout ``layout``, ``constants``,
``errors`` and ``workers`` (how a sweep's worker processes start) are leaves every layer may
import. The contracts are import-linter's
(``pyproject.toml``, ``make lint``).
"""

from __future__ import annotations

import importlib

from slosh_cli.constants import RHO_WATER, G, __version__

#: name → module of the façade's functions (imported on first use: ``import slosh_cli`` stays
#: light, and ``slosh --help`` does not load the solvers).
_API = {
    "load_case": "slosh_cli.config",
    "check_case": "slosh_cli.models.checks",
    "run": "slosh_cli.runs",
    "rao": "slosh_cli.runs.frequency",
    "write_rao": "slosh_cli.io.rao",
    "sweep": "slosh_cli.sweep",  # the package itself, callable as its function sweep()
    "open_result": "slosh_cli.io.xarray",
    "compare": "slosh_cli.io.compare",
}
#: façade name → the function's own name where they differ
_NAMES = {"rao": "rao_case"}

__all__ = ["G", "RHO_WATER", "__version__", *_API]


def __getattr__(name: str):
    if name in _API:
        # the one deferred import of the package: the façade resolves a name when it is used
        module = importlib.import_module(_API[name])
        return module if name == "sweep" else getattr(module, _NAMES.get(name, name))
    raise AttributeError(f"module 'slosh_cli' has no attribute {name!r}")
