"""HDF5 file of a frequency-domain analysis (``slosh rao``), written atomically.

Layout (every dataset has ``units`` and ``long_name``): ``/omega`` (nω) rad/s, ``/heading``
(nβ) rad; ``/rao/coupled_amplitude``, ``coupled_phase``, ``frozen_amplitude``, ``frozen_phase``
(nω × nβ × 6) [m/m, rad/m; rad] (e^{+iωt}, phase of the motion relative to the wave crest at
CO); ``/tanks/<name>/<output>_amplitude`` and ``_phase`` (nω × nβ × n) per unit wave amplitude;
``/coefficients/A_T``, ``B_T`` (nω × 6 × 6), ``C_T`` (6 × 6): the tanks' impedance, body axes
about CO; ``/natural_frequencies`` (k) rad/s with attributes ``dominant`` and ``ship_share``;
statistics of the case's sea state as attributes of ``/statistics``; the case as in run files.
Every dataset carries the dimension scales of :mod:`slosh_cli.io.labels` (``omega``, ``heading``,
``dof``, ``probe`` …; docs/results.md), so ``xarray.open_dataset(path, engine="h5netcdf")`` reads
it with named dimensions.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import h5py
import numpy as np

from slosh_cli import __version__
from slosh_cli.io import labels

TANK_UNITS = {
    "probe_elevation": "m/m",
    "wall_probe_pressure": "Pa/m",
    "base_shear": "N/m",
    "overturning_moment": "N m/m",
    "load_on_vessel": "N/m, N m/m",
    "wall_pressure_max": "Pa/m",
    "free_surface_max": "m/m",
}


def write_rao(res, path, case) -> Path:
    """Write a :class:`slosh_cli.coupling.frequency.RAOResult` to ``path`` (temporary name, then
    rename). Returns the path."""
    from slosh_cli.io.hdf5 import resolved_case_json

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")

    def put(f, name, data, units, long_name):
        d = f.create_dataset(name, data=np.asarray(data))
        d.attrs["units"] = units
        d.attrs["long_name"] = long_name
        if name in ("omega", "heading"):
            labels.make_coordinate(d, name)
        else:
            labels.attach(f, name)

    try:
        with h5py.File(tmp, "w") as f:
            f.attrs["version"] = __version__
            f.attrs["run_kind"] = "rao"
            f.attrs["status"] = "complete"
            f.attrs["case_yaml"] = case.source_text or ""
            f.attrs["resolved_case"] = resolved_case_json(case)
            f.attrs["case_name"] = case.name
            f.attrs["phase_convention"] = "exp(+i omega t); unit wave amplitude at CO"
            put(f, "omega", res.omega, "rad/s", "wave frequency")
            put(f, "heading", res.heading, "rad", "wave direction relative to the bow")
            for kind in ("coupled", "frozen"):
                X = getattr(res, kind)
                put(f, f"rao/{kind}_amplitude", np.abs(X), "m/m, rad/m",
                    f"{kind} RAO amplitude [surge..yaw]")  # fmt: skip
                put(f, f"rao/{kind}_phase", np.angle(X), "rad", f"{kind} RAO phase")
            for name, outs in res.tanks.items():
                for k, v in outs.items():
                    u = TANK_UNITS.get(k, "-")
                    put(f, f"tanks/{name}/{k}_amplitude", np.abs(v), u,
                        f"{k.replace('_', ' ')} per unit wave amplitude")  # fmt: skip
                    put(f, f"tanks/{name}/{k}_phase", np.angle(v), "rad", f"{k} phase")
            c = res.coefficients
            if c:
                put(f, "coefficients/A_T", c["A_T"], "kg, kg m, kg m^2",
                    "tanks' frequency-dependent added mass, body axes about CO")  # fmt: skip
                put(f, "coefficients/B_T", c["B_T"], "kg/s, kg m/s, kg m^2/s",
                    "tanks' damping (sloshing damping), body axes about CO")  # fmt: skip
                put(f, "coefficients/C_T", c["C_T"], "N/m, N, N m/rad",
                    "tanks' static restoring (weight moment, free-surface effect)")  # fmt: skip
            nat = res.natural
            d = f.create_dataset("natural_frequencies",
                                 data=np.array([q["omega"] for q in nat], float))  # fmt: skip
            d.attrs["units"] = "rad/s"
            d.attrs["long_name"] = "undamped coupled natural frequencies"
            labels.attach(f, "natural_frequencies")
            d.attrs["dominant"] = [q["dominant"] for q in nat]
            d.attrs["ship_share"] = np.array([q["ship_share"] for q in nat], float)
            g = f.create_group("statistics")
            g.attrs["json"] = json.dumps(res.statistics, default=_jsonable)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def _jsonable(v):
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.generic):
        return v.item()
    raise TypeError(type(v))
