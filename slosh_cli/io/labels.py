"""Named dimensions of the result files: one table of dataset name → dimension names
(docs/results.md), used by the writers to attach HDF5 dimension scales (the netCDF-4 conventions:
``xarray.open_dataset(path, engine="h5netcdf")`` reads the files with named dimensions) and by
:func:`slosh_cli.io.xarray.open_result` to label every dataset (files written before the scales
included).

:data:`DIMENSIONS` maps a dataset path, with a tank's name written ``*`` (``tanks/*/base_shear``),
to the names of its axes. The first axis ``rows`` of a field is the file's ``/time`` or, when the
tank group has one, the group's ``field_time`` (the free surface and the wall section of runs with
a vessel are written every ``outputs.field_interval``). :data:`DIMS` describes each dimension: its
long name and units, its labels (the six DOFs, x/y/z, …) or an index 0 … n−1, and whether it lies
at the root of the file (shared by every group: ``time``, ``dof``, ``probe`` …) or in its tank's
group (``surface_point``, ``wall_point``, ``field_time``: their sizes differ between tanks).
"""

from __future__ import annotations

import re
import warnings
from dataclasses import dataclass

import h5py
import numpy as np

#: The six degrees of freedom (docs/conventions.md): η = [x, y, z, φ, θ, ψ] NED,
#: ν = [u, v, w, p, q, r] and loads [X, Y, Z, K, M, N] body axes (Fossen 2011, §2.1).
DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")

#: The first axis of a field: ``time`` or the tank group's ``field_time``.
ROWS = "rows"


@dataclass(frozen=True)
class Dim:
    """One named dimension. ``labels``: fixed coordinate values (None: an index 0 … n−1, or the
    group attribute ``labels_from`` = (group, attribute) once the run has written it);
    ``own``: the file's own dataset of that name is the coordinate (``time``, ``omega``);
    ``per_group``: the scale lies in the dataset's group, not at the root."""

    long_name: str
    units: str = "-"
    labels: tuple[str, ...] | None = None
    own: bool = False
    per_group: bool = False
    labels_from: tuple[str, str] | None = None


#: Every dimension of the result files (docs/results.md).
DIMS: dict[str, Dim] = {
    "time": Dim("time", "s", own=True),
    "field_time": Dim("time of the field rows", "s", own=True, per_group=True),
    "omega": Dim("wave frequency", "rad/s", own=True),
    "heading": Dim("wave direction relative to the bow", "rad", own=True),
    "dof": Dim("degree of freedom: eta NED, nu and loads body axes (docs/conventions.md)",
               labels=DOF_NAMES),
    "influenced_dof": Dim("degree of freedom of the load (row of a 6 x 6 coefficient)",
                          labels=DOF_NAMES),
    "radiating_dof": Dim("degree of freedom of the motion (column of a 6 x 6 coefficient)",
                         labels=DOF_NAMES),
    "dof3": Dim("horizontal-plane degree of freedom [x, y, psi], [X, Y, N]",
                labels=("surge", "sway", "yaw")),
    "xy": Dim("horizontal component, tank axes", labels=("x", "y")),
    "xyz": Dim("component, tank axes", labels=("x", "y", "z")),
    "load": Dim("force and moment component about the tank-base centre, tank axes",
                labels=("Fx", "Fy", "Fz", "Mx", "My", "Mz")),
    "probe": Dim("free-surface probe (outputs.probes)"),
    "wall_probe": Dim("wall-pressure probe (outputs.wall_probes)"),
    "unit": Dim("thruster unit (thrusters.units; surge, sway, yaw in the simple form)",
                labels_from=("thrusters", "unit_names")),
    "surface_point": Dim("free-surface point (free_surface_xy)", per_group=True),
    "wall_point": Dim("wall-pressure point (wall_xyz)", per_group=True),
    "peak": Dim("largest value over the points (one column)"),
    "mode": Dim("coupled natural mode"),
}  # fmt: skip

_T = ("time",)
_TANK = {
    "free_surface_xy": ("surface_point", "xy"),
    "probe_xy": ("probe", "xy"),
    "wall_xyz": ("wall_point", "xyz"),
    "wall_probe_xyz": ("wall_probe", "xyz"),
    "wall_pressure_hydrostatic": ("wall_point",),
    "free_surface_elevation": (ROWS, "surface_point"),
    "wall_pressure": (ROWS, "wall_point"),
    "probe_elevation": (*_T, "probe"),
    "wall_probe_pressure": (*_T, "wall_probe"),
    "wall_probe_pressure_total": (*_T, "wall_probe"),
    "base_shear": (*_T, "xy"),
    "overturning_moment": (*_T, "xy"),
    "wall_loads": (*_T, "load"),
    "load_on_vessel": (*_T, "dof"),
    "motion": (*_T, "dof"),
    "probe_particle_velocity": (*_T, "probe", "xyz"),
    "probe_particle_displacement": (*_T, "probe", "xyz"),
}
#: Per unit wave amplitude (``slosh rao``): the last axis of each tank output.
_RAO_TANK = {
    "probe_elevation": "probe",
    "wall_probe_pressure": "wall_probe",
    "base_shear": "xy",
    "overturning_moment": "xy",
    "load_on_vessel": "dof",
    "wall_pressure_max": "peak",
    "free_surface_max": "peak",
}

#: dataset path (a tank's name as ``*``) → dimension names of its axes (docs/results.md).
DIMENSIONS: dict[str, tuple[str, ...]] = {
    # run files: root and the dimension scales
    **{name: (name,) for name, d in DIMS.items() if not d.per_group},
    **{f"tanks/*/{name}": (name,) for name, d in DIMS.items() if d.per_group},
    # vessel, environment, coupling (ship-only, DP and coupled runs)
    **{f"vessel/{k}": (*_T, "dof")
       for k in ("eta", "nu", "nu_dot", "eta_lf", "eta_wf", "nu_lf", "nu_wf", "tau_tanks")},
    "vessel_uncoupled/eta": (*_T, "dof"),
    "vessel_uncoupled/nu": (*_T, "dof"),
    "environment/wave_elevation": _T,
    **{f"environment/{k}": (*_T, "dof")
       for k in ("tau_wave1", "tau_wave2", "tau_wind", "tau_current")},
    "coupling/iterations": _T,
    # thrusters (DP runs)
    **{f"thrusters/{k}": (*_T, "dof3")
       for k in ("tau_commanded", "tau_allocated", "tau_delivered", "eta_ref", "eta_hat",
                 "nu_hat", "bias_hat")},
    **{f"thrusters/{k}": (*_T, "unit") for k in ("thrust", "rpm", "angle", "power")},
    "thrusters/setpoint": ("dof3",),
    "thrusters/axis_limits": ("dof3",),
    "thrusters/max_thrust": ("unit",),
    # tanks (tank-only and coupled runs)
    **{f"tanks/*/{k}": v for k, v in _TANK.items()},
    # slosh rao (<case>_rao.h5)
    **{f"rao/{kind}_{part}": ("omega", "heading", "dof")
       for kind in ("coupled", "frozen") for part in ("amplitude", "phase")},
    **{f"tanks/*/{k}_{part}": ("omega", "heading", last)
       for k, last in _RAO_TANK.items() for part in ("amplitude", "phase")},
    "coefficients/A_T": ("omega", "influenced_dof", "radiating_dof"),
    "coefficients/B_T": ("omega", "influenced_dof", "radiating_dof"),
    "coefficients/C_T": ("influenced_dof", "radiating_dof"),
    "natural_frequencies": ("mode",),
}  # fmt: skip

_TANK_PATH = re.compile(r"^tanks/[^/]+/")


def table_key(name: str) -> str:
    """The :data:`DIMENSIONS` key of dataset ``name``: ``tanks/<tank>/x`` → ``tanks/*/x``."""
    return _TANK_PATH.sub("tanks/*/", name.lstrip("/"))


def dims_of(name: str, rows: str = "time") -> tuple[str, ...] | None:
    """Dimension names of dataset ``name`` (None if the table has no entry); the first axis
    ``rows`` of a field becomes ``rows`` (``"time"`` or ``"field_time"``)."""
    dims = DIMENSIONS.get(table_key(name))
    if dims is None:
        return None
    return tuple(rows if d == ROWS else d for d in dims)


def _group_of(name: str) -> str:
    name = name.lstrip("/")
    return name.rsplit("/", 1)[0] if "/" in name else ""


def scale_path(name: str, dim: str) -> str:
    """Where the scale of dimension ``dim`` of dataset ``name`` lies: the root, or the
    dataset's group for a per-group dimension."""
    group = _group_of(name) if DIMS[dim].per_group else ""
    return f"{group}/{dim}" if group else dim


def labels_of(dim: str, size: int, file: h5py.File | None = None) -> np.ndarray:
    """The coordinate values of dimension ``dim`` of length ``size``: its fixed labels, the
    labels its group attribute gives (``unit``: ``/thrusters`` ``unit_names``), or 0 … n−1."""
    d = DIMS[dim]
    if d.labels is not None and len(d.labels) == size:
        return np.array(d.labels, dtype=str)
    if d.labels_from is not None:
        group, attr = d.labels_from
        names = None
        if file is not None and group in file:
            names = file[group].attrs.get(attr)
        if names is not None and len(names) == size:
            return np.array([v.decode() if isinstance(v, bytes) else str(v) for v in names])
        return np.array([str(i) for i in range(size)])
    return np.arange(size, dtype=np.int64)


def make_coordinate(dataset: h5py.Dataset, dim: str) -> None:
    """Make ``dataset`` (the file's own ``time``, ``field_time``, ``omega`` …) the dimension scale
    of ``dim``."""
    dataset.make_scale(dim)


def _scale(f: h5py.File, name: str, dim: str, size: int) -> h5py.Dataset | None:
    path = scale_path(name, dim)
    if path in f:
        s = f[path]
        if not h5py.h5ds.is_scale(s.id):
            warnings.warn(f"{path}: a dataset of that name is not a dimension scale", stacklevel=3)
            return None
        if s.maxshape[0] is not None and s.shape[0] != size:
            warnings.warn(
                f"{name}: dimension {dim!r} has {size} entries here, {s.shape[0]} in {path}",
                stacklevel=3,
            )
            return None
        return s
    d = DIMS[dim]
    if d.own:
        warnings.warn(f"{name}: the coordinate {path} is not written yet", stacklevel=3)
        return None
    values = labels_of(dim, size, f)
    if values.dtype.kind == "U":
        values = values.astype(object)
        s = f.create_dataset(path, data=values, dtype=h5py.string_dtype())
    else:
        s = f.create_dataset(path, data=values)
    s.attrs["units"] = d.units
    s.attrs["long_name"] = d.long_name
    s.make_scale(dim)
    return s


def attach(f: h5py.File, name: str, dims: tuple[str, ...] | None = None) -> None:
    """Attach the dimension scales of dataset ``name`` of ``f`` (default: :func:`dims_of`),
    creating the label and index scales at their place (:func:`scale_path`) when first needed.
    A dataset the table does not know is left without scales (``open_result`` still reads it,
    tests/io/test_xarray.py fails for it); one whose shape does not fit its names, too, with a
    warning."""
    d = f[name]
    dims = dims_of(name) if dims is None else tuple(dims)
    if dims is None:
        return
    if len(dims) != d.ndim or any(x not in DIMS for x in dims):
        warnings.warn(
            f"{name}: the dimension names {dims} do not fit its shape {d.shape} "
            "(slosh_cli/io/labels.py DIMENSIONS)",
            stacklevel=2,
        )
        return
    for axis, dim in enumerate(dims):
        s = _scale(f, name, dim, d.shape[axis])
        if s is not None:
            d.dims[axis].attach_scale(s)


def finish(f: h5py.File) -> None:
    """Fill the label scales whose labels the run writes last (``unit``: the group attribute
    ``/thrusters`` ``unit_names``); called when the file is closed."""
    for dim, d in DIMS.items():
        if d.labels_from is None or dim not in f:
            continue
        s = f[dim]
        values = labels_of(dim, s.shape[0], f)
        if s.dtype.kind == "O" and values.dtype.kind == "U":
            s[...] = values.astype(object)
