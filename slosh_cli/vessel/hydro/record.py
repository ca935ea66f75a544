"""The vessel hydrodynamic database: the record and its HDF5 file (h5py alone; no Capytaine needed
to read it). :mod:`slosh_cli.vessel.hydro.database` loads a database of any kind.

Everything in the slosh body frame (docs/design.md §3: x forward, y starboard, z down) about CO
(centre
line, undisturbed waterplane, above the keel point COH at midship). Phases e^{+iωt}: a quantity
X(t) = Re(X̂ e^{iωt}) for the incident wave ζ(t) = Re(e^{i(ωt − k(x cos β + y sin β))}) of unit
amplitude. Heading β: direction of travel relative to the bow, 0 = following sea, π/2 = waves
travelling to starboard (beam sea from port), π = head sea.
"""

from __future__ import annotations

import copy
import hashlib
import os
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np

from slosh_cli.errors import SloshInputError

PHASE_CONVENTION = "exp(+i omega t): x(t) = Re(x_hat exp(i omega t)); unit wave amplitude at CO"
HEADING_CONVENTION = (
    "direction of wave travel relative to the bow, body frame: 0 following sea, "
    "pi/2 travelling to starboard (beam sea from port), pi head sea"
)
FRAME = "slosh body frame: x forward, y starboard, z down; origin CO on the waterplane above COH"

#: dataset name -> (units, long name)
DATASETS = {
    "omega": ("rad/s", "wave frequency"),
    "heading": ("rad", "wave heading (travel direction relative to the bow)"),
    "added_mass": ("kg, kg m, kg m^2 (6x6 blocks)", "added mass A(omega)[i, j]"),
    "radiation_damping": ("kg/s, kg m/s, kg m^2/s (6x6 blocks)", "radiation damping B(omega)"),
    "added_mass_inf": ("kg, kg m, kg m^2 (6x6 blocks)", "infinite-frequency added mass"),
    "hydrostatic_stiffness": ("N/m, N, N m/rad (6x6 blocks)", "restoring matrix incl. gravity"),
    "rigid_body_mass": ("kg, kg m, kg m^2 (6x6 blocks)", "rigid-body mass matrix about CO"),
    "excitation_force": ("N/m, N m/m (per m wave amplitude)", "first-order excitation (FK+diff)"),
    "motion_rao": ("m/m, rad/m", "first-order motion RAO (potential damping + drift roll damping)"),
    "drift_force": ("N/m^2, N m/m^2 (per m^2 amplitude)", "mean drift force (far field)"),
}


@dataclass
class HydroDatabase:
    """A vessel hydrodynamic database (all SI, body frame about CO, e^{+iωt})."""

    name: str
    omega: np.ndarray  # (nω,) rad/s
    heading: np.ndarray  # (nβ,) rad
    added_mass: np.ndarray  # (nω, 6, 6)
    radiation_damping: np.ndarray  # (nω, 6, 6)
    added_mass_inf: np.ndarray  # (6, 6)
    hydrostatic_stiffness: np.ndarray  # (6, 6)
    rigid_body_mass: np.ndarray  # (6, 6)
    excitation_force: np.ndarray  # (nω, nβ, 6) complex
    motion_rao: np.ndarray  # (nω, nβ, 6) complex
    drift_force: np.ndarray  # (nω, nβ, 6)
    displaced_volume: float  # m^3
    centre_of_buoyancy: np.ndarray  # (3,) m, body frame
    centre_of_gravity: np.ndarray  # (3,) m, body frame
    mass: float  # kg
    radii_of_gyration: np.ndarray  # (3,) m about the COG
    waterplane_area: float  # m^2
    length: float
    beam: float
    draught: float
    depth: float
    rho: float
    g: float
    water_depth: float
    wind_area: np.ndarray | None = None  # [frontal, lateral] m^2
    current_area: np.ndarray | None = None  # [frontal, lateral] m^2
    hull_yaml: str = ""
    input_hash: str = ""
    attrs: dict = field(default_factory=dict)
    #: where the ship came from (``PROVENANCE``): the database file read and its SHA-256, its
    #: format, the hull mesh and its SHA-256, the waterline (draft [m], heel, trim [rad]) and
    #: the conversions applied — what a run stores (:meth:`provenance_attrs`)
    provenance: dict = field(default_factory=dict)

    @property
    def metacentric_height(self) -> float:
        """Transverse GM [m] = C44 / (ρ g ∇) (about CO with the stored mass properties)."""
        return float(self.hydrostatic_stiffness[3, 3] / (self.rho * self.g * self.displaced_volume))

    def provenance_attrs(self, prefix: str = "ship_") -> dict:
        """The provenance as flat HDF5 attributes (strings and numbers) named ``prefix + key``."""
        out = {}
        for k, v in self.provenance.items():
            out[prefix + k] = "; ".join(map(str, v)) if isinstance(v, list | tuple) else v
        return out


_SCALARS = (
    "displaced_volume",
    "mass",
    "waterplane_area",
    "length",
    "beam",
    "draught",
    "depth",
    "rho",
    "g",
    "water_depth",
)
_VECTORS = ("centre_of_buoyancy", "centre_of_gravity", "radii_of_gyration")
#: provenance entries a database file keeps (root attributes of the same names); the file's own
#: path, SHA-256 and format are the reader's
PROVENANCE = {
    "database": "database file read (or built-in name)",
    "database_sha256": "SHA-256 of the database file(s) read",
    "database_format": "slosh HDF5 | WAMIT | Capytaine NetCDF",
    "database_files": "every file read",
    "mesh": "hull mesh file (or the parametric hull) of the BEM",
    "mesh_sha256": "SHA-256 of the mesh file",
    "draft": "depth of the keel point COH below the free surface [m]",
    "heel": "heel of the BEM waterline [rad], starboard down +",
    "trim": "trim of the BEM waterline [rad], bow up +",
    "converted_from": "the file a converted database was read from",
    "converted_from_sha256": "its SHA-256",
    "converted_from_format": "its format",
    "conversions": "the conversions and assumptions applied when it was read",
}
_KEPT = tuple(k for k in PROVENANCE if not k.startswith("database"))


def write_database(db: HydroDatabase, path: str | Path) -> Path:
    """Write ``db`` to ``path`` atomically (a temporary name in the same folder, then rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with h5py.File(tmp, "w", track_order=True) as f:
            for name, (units, long_name) in DATASETS.items():
                d = f.create_dataset(name, data=np.asarray(getattr(db, name)))
                d.attrs["units"] = units
                d.attrs["long_name"] = long_name
            f.attrs["name"] = db.name
            for key in _SCALARS:
                f.attrs[key] = float(getattr(db, key))
            for key in _VECTORS:
                f.attrs[key] = np.asarray(getattr(db, key), float)
            for key in ("wind_area", "current_area"):
                value = getattr(db, key)
                if value is not None:
                    f.attrs[key] = np.asarray(value, float)
            f.attrs["phase_convention"] = PHASE_CONVENTION
            f.attrs["heading_convention"] = HEADING_CONVENTION
            f.attrs["frame"] = FRAME
            f.attrs["reference_point"] = "CO"
            f.attrs["hull_yaml"] = db.hull_yaml
            f.attrs["input_hash"] = db.input_hash
            for key, value in db.attrs.items():
                f.attrs[key] = value
            prov = dict(db.provenance)
            if prov.get("database_format", "slosh HDF5") != "slosh HDF5":  # a conversion
                prov["converted_from"] = prov.get("database", "")
                prov["converted_from_sha256"] = prov.get("database_sha256", "")
                prov["converted_from_format"] = prov["database_format"]
            for key in _KEPT:
                if key in prov:
                    value = prov[key]
                    f.attrs[key] = list(value) if isinstance(value, list | tuple) else value
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def is_file(path: Path) -> bool:
    """``path.is_file()``, False where the name itself is impossible (too long, a NUL)."""
    try:
        return path.is_file()
    except (OSError, ValueError):
        return False


#: the databases read in this process: (resolved path, device, inode, size, mtime [ns]) → the
#: database as read (:func:`read_database`); a file rewritten in place is read again
_READ: dict[tuple, HydroDatabase] = {}
_READ_MAX = 8


def read_database(path: str | Path) -> HydroDatabase:
    """Read a database written by :func:`write_database` (``slosh hydro``): a new object each
    call, which the caller may change. A file read before in this process and unchanged since
    (the same inode, size and modification time) is copied from memory: the checks and the
    set-up of a case read its database four times, a sweep's parent once per case
    (4–6 ms → 0.3 ms for supply80.h5: the HDF5 reads and the file's SHA-256)."""
    path = Path(path)
    if not is_file(path):
        raise SloshInputError(f"{path}: hydrodynamic database not found")
    try:
        st = path.stat()
        key = (str(path.resolve()), st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns)
    except OSError:
        key = None
    if key is not None and key in _READ:
        return copy.deepcopy(_READ[key])
    db = _read_database(path)
    if key is not None:
        if len(_READ) >= _READ_MAX:
            _READ.pop(next(iter(_READ)))
        _READ[key] = copy.deepcopy(db)
    return db


def _read_database(path: Path) -> HydroDatabase:
    try:
        with h5py.File(path, "r") as f:
            data = {name: f[name][()] for name in DATASETS}
            a = dict(f.attrs)
    except (OSError, KeyError) as exc:
        raise SloshInputError(f"{path}: not a slosh hydrodynamic database ({exc})") from None
    known = set(_SCALARS) | set(_VECTORS) | {"name", "wind_area", "current_area"}
    known |= {"hull_yaml", "input_hash"} | set(_KEPT)
    prov = {
        "database": str(path),
        "database_sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
        "database_format": "slosh HDF5",
    }
    for k in _KEPT:
        if k in a:
            v = a[k]
            prov[k] = [str(x) for x in v] if isinstance(v, np.ndarray) else _plain(v)
    prov.setdefault("draft", float(a["draught"]))
    if a.get("hull_yaml"):  # made by slosh hydro before the provenance was kept
        prov.setdefault("mesh", "the parametric hull of hull_yaml")
        prov.setdefault("heel", 0.0)
        prov.setdefault("trim", 0.0)
    return HydroDatabase(
        name=str(a["name"]),
        **data,
        **{k: float(a[k]) for k in _SCALARS},
        **{k: np.asarray(a[k], float) for k in _VECTORS},
        wind_area=np.asarray(a["wind_area"], float) if "wind_area" in a else None,
        current_area=np.asarray(a["current_area"], float) if "current_area" in a else None,
        hull_yaml=str(a.get("hull_yaml", "")),
        input_hash=str(a.get("input_hash", "")),
        attrs={k: v for k, v in a.items() if k not in known},
        provenance=prov,
    )


def _plain(v):
    """An HDF5 attribute as a plain Python value."""
    if isinstance(v, bytes):
        return v.decode()
    return v.item() if isinstance(v, np.generic) else v


def stored_hash(path: str | Path) -> str | None:
    """The input hash of an existing database file, or None."""
    try:
        with h5py.File(path, "r") as f:
            return str(f.attrs.get("input_hash", "")) or None
    except OSError:
        return None
