"""Hull meshes from files — WAMIT GDF, STL and every surface format meshio reads — their checks,
their placement at a waterline (draft, heel, trim) and their clipping at the free surface.

Frames (docs/hydrodynamics.md "Hull meshes"):

* **mesh frame** — the file's axes: x forward, y to port, z up (WAMIT's and Capytaine's), in the
  file's length unit scaled to metres. The keel point COH is (0, 0, z_keel), z_keel the lowest z
  of the mesh: the baseline below the mesh origin.
* **equilibrium frame** — slosh body axes (x forward, y starboard, z down) aligned with the
  floating ship's waterplane, origin CO on the free surface vertically above COH. A mesh point r_m
  is r_e = R(φ, θ) S (r_m − COH) + (0, 0, T): S = diag(1, −1, −1), R = R_y(θ) R_x(φ) (Fossen 2011
  eq. 2.18 with ψ = 0: heel φ > 0 starboard down, trim θ > 0 bow up), T the draft (the depth of
  COH below the free surface). The wetted part is z_e ≥ 0.
* **BEM frame** — the equilibrium frame turned back by π about x (x, −y, −z): Capytaine's axes,
  origin CO, where :mod:`slosh_cli.vessel.hydro.bem` solves.

Panels are (n, 4) vertex indices; a triangle repeats its last vertex. Normals point out of the
hull (into the water), as WAMIT and Capytaine take them.

GDF is read with Capytaine's loader (``capytaine.load_mesh(path, file_format="gdf")``) when
Capytaine is installed and with :func:`parse_gdf` (a small parser of the same format, WAMIT User
Manual §6.1) otherwise; the header (ULEN, GRAV, ISX, ISY, NPAN) is always read here, for the units
and the checks. Everything else is read by meshio (numpy/scipy only below).
"""

from __future__ import annotations

import hashlib
import logging
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from slosh_cli.errors import SloshInputError
from slosh_cli.vessel.hydro.conventions import S3

#: length units accepted for a mesh file [m per unit]
UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001, "ft": 0.3048, "in": 0.0254}
#: gravity of a GDF header in SI and in feet per second squared (the GDF's length unit)
G_SI, G_FT = 9.80665, 32.174
#: a hull longer than this [m] is taken for a file in other units (mm, cm, in)
MAX_LENGTH = 1000.0


@dataclass
class HullSurface:
    """A hull surface in the mesh frame (module docstring) [m], outward normals.

    ``closed``: every edge is shared by two panels (a watertight hull, deck included): it can be
    floated at any waterline. Otherwise the free edges form a rim, the lowest at ``rim_z``: the
    surface serves up to a waterline below the rim (a wetted-surface mesh: the rim is its
    waterline). ``symmetric``: mirror image of itself in y = 0 panel by panel (half the BEM work).
    """

    vertices: np.ndarray  # (nv, 3) m
    faces: np.ndarray  # (nf, 4) int
    source: str
    sha256: str = ""
    closed: bool = True
    rim_z: float = math.inf
    symmetric: bool = False
    warnings: list[str] = field(default_factory=list)
    rim: np.ndarray = field(default_factory=lambda: np.zeros(0, int))  # free-edge vertices

    @property
    def keel_z(self) -> float:
        """z of the lowest point (the baseline) [m], mesh frame."""
        return float(self.vertices[:, 2].min())

    @property
    def top_z(self) -> float:
        return float(self.vertices[:, 2].max())


@dataclass
class WetSurface:
    """The wetted part of a hull at a waterline, in the BEM frame about CO (z up, y port) [m].

    ``half``: the port half (y > 0) when the wetted surface is mirror-symmetric in y = 0 panel by
    panel, else None. ``waterline``: (m, 2, 2) segments (x, y) of the waterline, BEM frame.
    """

    vertices: np.ndarray
    faces: np.ndarray
    half: np.ndarray | None
    waterline: np.ndarray
    draft: float
    heel: float
    trim: float


# --------------------------------------------------------------------------- reading
def file_sha256(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def read_hull_mesh(path: str | Path, units: str | None = None) -> HullSurface:
    """Read and check a hull mesh file (GDF, STL or any meshio surface format), in metres.

    ``units``: the file's length unit (``UNITS``); None: metres, or what a GDF's GRAV says (9.80665
    m/s² or 32.174 ft/s²). Bad files are :class:`SloshInputError` naming the file and the problem:
    unreadable or truncated, no surface panels, edges of more than two panels, panels oriented
    against their neighbours, wrong units. Holes are found where the hull is floated
    (:func:`wet_surface`: free edges under water)."""
    path = Path(path)
    if not path.is_file():
        raise SloshInputError(f"{path}: hull mesh file not found")
    if units is not None and units not in UNITS:
        raise SloshInputError(f"{path}: units {units!r} not known (use one of {sorted(UNITS)})")
    if path.suffix.lower() == ".gdf":
        vertices, faces, gdf_units = read_gdf(path)
        if units is not None and units != gdf_units:
            raise SloshInputError(
                f"{path}: units: {units} given, but the GDF header's GRAV says {gdf_units} "
                f"(GRAV = {G_SI} m/s² for metres, {G_FT} ft/s² for feet)"
            )
        units = gdf_units
    else:
        vertices, faces = _read_meshio(path)
    scale = UNITS[units or "m"]
    surface = check_surface(vertices * scale, faces, str(path))
    surface.sha256 = file_sha256(path)
    extent = np.ptp(surface.vertices, axis=0).max()
    if extent > MAX_LENGTH:
        raise SloshInputError(
            f"{path}: the hull is {extent:.6g} m long in {units or 'm'}: is the file in other "
            f"units? (give units: mm, cm or in)"
        )
    return surface


def read_gdf_header(path: Path) -> tuple[float, float, int, int, int, list[str]]:
    """(ULEN, GRAV, ISX, ISY, NPAN, remaining lines) of a low-order WAMIT GDF file."""
    lines = path.read_text(errors="replace").splitlines()
    if len(lines) < 4:
        raise SloshInputError(f"{path}: truncated GDF file: {len(lines)} lines, the header has 4")
    try:
        ulen, grav = (float(v) for v in lines[1].replace(",", " ").split()[:2])
        isx, isy = (int(v) for v in lines[2].replace(",", " ").split()[:2])
        npan = int(lines[3].replace(",", " ").split()[0])
    except (ValueError, IndexError):
        raise SloshInputError(
            f"{path}: not a WAMIT GDF file: lines 2-4 must hold ULEN GRAV, ISX ISY and NPAN"
        ) from None
    if npan <= 0 or not ulen > 0:
        raise SloshInputError(f"{path}: GDF header with NPAN = {npan}, ULEN = {ulen}")
    return ulen, grav, isx, isy, npan, lines[4:]


def parse_gdf(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Panels of a GDF file as written (before the ISX/ISY mirrors): 12 numbers per panel in free
    format after the 4 header lines (WAMIT User Manual §6.1). Vertices (4·NPAN, 3) in the file's
    unit and faces (NPAN, 4)."""
    _, _, _, _, npan, rest = read_gdf_header(path)
    try:
        numbers = np.array(" ".join(rest).replace(",", " ").split(), dtype=float)
    except ValueError:
        raise SloshInputError(f"{path}: GDF panel data that is not numbers") from None
    if numbers.size < 12 * npan:
        raise SloshInputError(
            f"{path}: truncated GDF file: NPAN = {npan} panels declared, "
            f"{numbers.size // 12} complete panels found"
        )
    vertices = numbers[: 12 * npan].reshape(-1, 3)
    return vertices, np.arange(4 * npan).reshape(npan, 4)


def read_gdf(path: Path) -> tuple[np.ndarray, np.ndarray, str]:
    """Vertices [file unit], faces and the unit ("m" or "ft", from GRAV) of a GDF file, with its
    symmetry planes (ISX, ISY) unfolded into the whole surface."""
    ulen, grav, isx, isy, npan, _ = read_gdf_header(path)
    if abs(grav - G_SI) < 0.05:
        units = "m"
    elif abs(grav - G_FT) < 0.2:
        units = "ft"
    else:
        raise SloshInputError(
            f"{path}: GRAV = {grav:g} in the GDF header is neither {G_SI} m/s² (metres) nor "
            f"{G_FT} ft/s² (feet)"
        )
    vertices, faces = parse_gdf(path)  # counts and truncation, with the file's own message
    try:
        cpt = _capytaine()
    except ImportError:
        cpt = None
    if cpt is not None:  # Capytaine's GDF loader (it unfolds ISX/ISY itself)
        log = logging.getLogger("capytaine")
        level = log.level
        log.setLevel(logging.ERROR)  # its quality notes (non-coplanar quads) are not errors
        try:
            m = cpt.load_mesh(str(path), file_format="gdf")
        except Exception as exc:  # noqa: BLE001 - any reader failure is a bad file
            raise SloshInputError(f"{path}: not a readable GDF file ({exc})") from None
        finally:
            log.setLevel(level)
        m = m.merged() if hasattr(m, "merged") else m
        return np.asarray(m.vertices, float), np.asarray(m.faces, int), units
    for flag, axis in ((isy, 1), (isx, 0)):
        if flag == 1:
            mirrored = vertices * np.where(np.arange(3) == axis, -1.0, 1.0)
            faces = np.vstack([faces, faces[:, ::-1] + len(vertices)])
            vertices = np.vstack([vertices, mirrored])
    return vertices, faces, units


def _capytaine():
    import capytaine  # heavy optional dependency, only for its GDF loader here

    return capytaine


def _read_meshio(path: Path) -> tuple[np.ndarray, np.ndarray]:
    import meshio  # imported on use: only mesh files need it

    try:
        with warnings.catch_warnings():  # its binary-STL size test overflows on ASCII files
            warnings.simplefilter("ignore", RuntimeWarning)
            m = meshio.read(str(path))
    except Exception as exc:  # noqa: BLE001 - meshio raises many kinds for a bad file
        raise SloshInputError(
            f"{path}: not a readable mesh file ({type(exc).__name__}: {exc})"
        ) from None
    kinds = {c.type for c in m.cells}
    volume = kinds & {"tetra", "hexahedron", "wedge", "pyramid", "tetra10", "hexahedron20"}
    parts = []
    for c in m.cells:
        if c.type == "triangle":
            parts.append(np.column_stack([c.data, c.data[:, 2]]))
        elif c.type == "quad":
            parts.append(np.asarray(c.data))
    if not parts:
        what = "a volume mesh" if volume else f"cells {sorted(kinds) or 'none'}"
        raise SloshInputError(f"{path}: no triangle or quad panels ({what}): give the hull surface")
    return np.asarray(m.points, float)[:, :3], np.vstack(parts).astype(int)


# --------------------------------------------------------------------------- checks
def _canonical(faces: np.ndarray) -> np.ndarray:
    """Faces with repeated vertices as quads or triangles (a, b, c, c); < 3 distinct: dropped."""
    f = np.asarray(faces, int)
    same = f == np.roll(f, -1, axis=1)
    bad = same.any(axis=1)
    out = f[~bad]
    fixed = []
    for row in f[bad]:  # only the degenerate faces (a triangle written as a quad)
        u = [int(k) for i, k in enumerate(row) if k != row[(i + 1) % 4]]
        if len(set(u)) >= 3:
            fixed.append(u[:4] + [u[-1]] * (4 - len(u)))
    return np.vstack([out, np.array(fixed, int).reshape(-1, 4)]) if fixed else out


def face_areas(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Vector areas (nf, 3) of the panels (½ d1 × d2 of the diagonals; exact for flat panels)."""
    v = vertices[faces]
    return 0.5 * np.cross(v[:, 2] - v[:, 0], v[:, 3] - v[:, 1])


def directed_edges(faces: np.ndarray) -> np.ndarray:
    """(m, 2) directed edges of the panels, the repeated vertex of a triangle left out."""
    e = np.stack([faces, np.roll(faces, -1, axis=1)], axis=-1).reshape(-1, 2)
    return e[e[:, 0] != e[:, 1]]


def edge_table(faces: np.ndarray):
    """(unique undirected edges (k, 2), use count (k,), orientation sum (k,)): an interior edge of
    a consistently oriented surface is used twice, once in each direction (sum 1)."""
    e = directed_edges(faces)
    key = np.sort(e, axis=1)
    uniq, inv, count = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    forward = np.bincount(inv.ravel(), weights=(e[:, 0] < e[:, 1]), minlength=len(uniq))
    return uniq, count, forward


def merge_vertices(vertices: np.ndarray, faces: np.ndarray, tol: float):
    """Vertices closer than ``tol`` [m] merged into one (STL stores each triangle's own corners)."""
    from scipy.spatial import cKDTree  # here: scipy.spatial is 0.25 s of every start

    pairs = cKDTree(vertices).query_pairs(tol, output_type="ndarray")
    n = len(vertices)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    n_comp, label = connected_components(graph, directed=False)
    first = np.full(n_comp, -1)
    first[label[::-1]] = np.arange(n)[::-1]
    used = np.unique(label[faces])
    new_index = np.full(n_comp, -1)
    new_index[used] = np.arange(len(used))
    return vertices[first[used]], new_index[label[faces]]


def check_surface(vertices: np.ndarray, faces: np.ndarray, source: str) -> HullSurface:
    """Merge coincident vertices, drop degenerate panels, check the topology and orientation; a
    consistently inward surface is turned outward (with a warning)."""
    vertices = np.asarray(vertices, float)
    if not np.all(np.isfinite(vertices)):
        raise SloshInputError(f"{source}: vertex coordinates that are not finite numbers")
    faces = np.asarray(faces, int)
    if faces.size == 0:
        raise SloshInputError(f"{source}: the mesh has no panels")
    extent = float(np.ptp(vertices, axis=0).max())
    if not extent > 0:
        raise SloshInputError(f"{source}: all vertices coincide")
    vertices, faces = merge_vertices(vertices, faces, 1e-7 * extent)
    faces = _canonical(faces)
    area = np.linalg.norm(face_areas(vertices, faces), axis=1)
    faces = faces[area > 1e-12 * extent**2]
    if len(faces) == 0:
        raise SloshInputError(f"{source}: every panel has zero area")
    warnings: list[str] = []
    # two panels on the same vertices (a fin of no thickness, as where the two sides of a sharp
    # end meet at the keel): both dropped, they enclose nothing
    tri = faces[:, 2] == faces[:, 3]
    key = np.sort(np.where(tri[:, None], np.column_stack([faces[:, :3], -np.ones(len(faces), int)]),
                           faces), axis=1)  # fmt: skip
    _, inv, cnt = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    twin = cnt[inv.ravel()] > 1
    if np.any(twin):
        faces = faces[~twin]
        warnings.append(f"{int(twin.sum())} coincident panels (zero-thickness fins) dropped")
    edges, count, forward = edge_table(faces)
    where = lambda k: ", ".join(f"{c:.4g}" for c in vertices[edges[k]].mean(axis=0))  # noqa: E731
    if np.any(count > 2):
        k = int(np.nonzero(count > 2)[0][0])
        raise SloshInputError(
            f"{source}: {int(np.sum(count > 2))} edges shared by more than two panels (the mesh "
            f"is not one surface), e.g. at ({where(k)}) in the file's axes"
        )
    flipped = (count == 2) & (forward != 1)
    if np.any(flipped):
        k = int(np.nonzero(flipped)[0][0])
        raise SloshInputError(
            f"{source}: {int(flipped.sum())} edges between panels of opposite orientation (the "
            f"normals are not all outward or all inward), e.g. at ({where(k)}) in the file's axes"
        )
    free = count == 1
    closed = not np.any(free)
    rim = np.unique(edges[free])
    rim_z = math.inf if closed else float(vertices[rim, 2].min())
    v = vertices[faces]
    apex = vertices[edges[free]].reshape(-1, 3).mean(axis=0) if not closed else v.mean((0, 1))
    p = v - apex
    vol = (np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])) +
           np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 2], p[:, 3]))).sum() / 6.0  # fmt: skip
    if vol < 0:
        faces = faces[:, ::-1]
        warnings.append("the panel normals pointed into the hull; reversed")
    return HullSurface(
        vertices, faces, source, closed=closed, rim_z=rim_z,
        symmetric=mirror_symmetric(vertices, faces), warnings=warnings, rim=rim,
    )  # fmt: skip


def face_centres(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(nf, 3) mean of each panel's distinct vertices (a triangle's three)."""
    v = vertices[faces]
    tri = (faces[:, 2] == faces[:, 3])[:, None]
    return np.where(tri, v[:, :3].mean(axis=1), v.mean(axis=1))


def mirror_symmetric(vertices: np.ndarray, faces: np.ndarray) -> bool:
    """Whether the surface is its own mirror image in y = 0 panel by panel (no panel across it)."""
    c = face_centres(vertices, faces)
    tol = 1e-7 * max(1.0, float(np.ptp(vertices, axis=0).max()))
    port, stbd = c[:, 1] > tol, c[:, 1] < -tol
    if np.any(~port & ~stbd) or port.sum() != stbd.sum():
        return False
    from scipy.spatial import cKDTree  # here: scipy.spatial is 0.25 s of every start

    d, _ = cKDTree(c[stbd] * [1.0, -1.0, 1.0]).query(c[port])
    return bool(np.all(d < 10 * tol))


# --------------------------------------------------------------------------- placing and clipping
def rotation(heel: float, trim: float) -> np.ndarray:
    """R = R_y(θ) R_x(φ) (Fossen 2011 eq. 2.18, ψ = 0): body → earth axes [rad]."""
    c, s = math.cos(heel), math.sin(heel)
    Rx = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    c, s = math.cos(trim), math.sin(trim)
    Ry = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    return Ry @ Rx


def keel_frame(surface: HullSurface, points: np.ndarray) -> np.ndarray:
    """Mesh-frame points as body axes from COH (x fwd, y stbd, z down) [m]."""
    return (np.asarray(points, float) - [0.0, 0.0, surface.keel_z]) @ S3


def place(surface: HullSurface, draft: float, heel: float = 0.0, trim: float = 0.0) -> np.ndarray:
    """The surface's vertices in the equilibrium frame (module docstring) [m]."""
    return keel_frame(surface, surface.vertices) @ rotation(heel, trim).T + [0.0, 0.0, draft]


def max_draft(surface: HullSurface, heel: float = 0.0, trim: float = 0.0) -> float:
    """The deepest draft [m] at the heel and trim: a closed hull's highest point, an open one's
    lowest rim point at the free surface."""
    z0 = place(surface, 0.0, heel, trim)[:, 2]
    return float(-z0.min()) if surface.closed else float(-z0[surface.rim].max())


def enclosed_volume(surface: HullSurface) -> float:
    """Volume inside a closed surface [m³] (signed tetrahedra from the origin)."""
    v = surface.vertices[surface.faces]
    tet = lambda p, q, r: np.einsum("ij,ij->i", p, np.cross(q, r)).sum() / 6.0  # noqa: E731
    return float(tet(v[:, 0], v[:, 1], v[:, 2]) + tet(v[:, 0], v[:, 2], v[:, 3]))


def clip(vertices: np.ndarray, faces: np.ndarray, depth_tol: float):
    """The part z ≥ 0 of a surface (z down): panels wholly wet kept as they are, panels across the
    free surface split into triangles and cut (into a triangle or a quad each), panels dry or lying
    in the free surface dropped. Returns the
    vertices (old ones first, then the cut points, one per cut edge) and faces."""
    s = np.where(np.abs(vertices[:, 2]) <= depth_tol, 0.0, vertices[:, 2])
    vertices = np.column_stack([vertices[:, :2], s])  # points within depth_tol: on the surface
    sf = s[faces]
    keep = np.all(sf >= 0, axis=1) & np.any(sf > 0, axis=1)
    cross = np.any(sf > 0, axis=1) & np.any(sf < 0, axis=1)
    tris = np.vstack([faces[cross][:, [0, 1, 2]], faces[cross][:, [0, 2, 3]]])
    tris = tris[(tris[:, 0] != tris[:, 1]) & (tris[:, 1] != tris[:, 2])]
    st = s[tris]
    whole = np.all(st >= 0, axis=1) & np.any(st > 0, axis=1)  # a wet half of a cut quad
    wet_tris = tris[whole]
    n_wet = (st >= 0).sum(axis=1)
    tris = tris[((n_wet == 1) | (n_wet == 2)) & np.any(st > 0, axis=1)]
    wet = s[tris] >= 0
    n_wet = wet.sum(axis=1)
    # roll each triangle (keeping its orientation) so that the odd vertex comes first
    odd = np.where(n_wet == 1, np.argmax(wet, axis=1), np.argmax(~wet, axis=1))
    idx = (odd[:, None] + np.arange(3)) % 3
    t = np.take_along_axis(tris, idx, axis=1)
    a, b, c = t[:, 0], t[:, 1], t[:, 2]
    # cut points on the edges (a, b) and (a, c), one vertex per edge, shared by both neighbours
    ekeys = np.vstack([np.sort(np.column_stack([a, b]), axis=1),
                       np.sort(np.column_stack([a, c]), axis=1)])  # fmt: skip
    uniq, inv = np.unique(ekeys, axis=0, return_inverse=True)
    inv = inv.ravel()
    i, j = uniq[:, 0], uniq[:, 1]
    w = s[i] / (s[i] - s[j])
    cut = vertices[i] + w[:, None] * (vertices[j] - vertices[i])
    cut[:, 2] = 0.0
    nv = len(vertices)
    # an edge ending on the free surface is cut at that end: its vertex, not a new one
    at = np.where(s[i] == 0, i, np.where(s[j] == 0, j, -1))
    new_point = at < 0
    index = np.where(new_point, nv + np.cumsum(new_point) - 1, at)
    cut = cut[new_point]
    p_ab, p_ac = index[inv[: len(t)]], index[inv[len(t) :]]
    one = n_wet == 1
    new = [np.column_stack([a, p_ab, p_ac, p_ac])[one]]  # the wet corner a
    two = ~one  # a dry: the wet part is the quad (p_ab, b, c, p_ac), planar and convex (a
    # panel of its own: the mirror image of a mirrored panel, whatever its vertex order)
    new.append(np.column_stack([p_ab, b, c, p_ac])[two])
    faces_out = np.vstack([faces[keep], np.column_stack([wet_tris, wet_tris[:, 2]]), *new])
    verts = np.vstack([vertices, cut])
    area = np.linalg.norm(face_areas(verts, faces_out), axis=1)
    scale = max(1.0, float(np.ptp(vertices, axis=0).max()))
    faces_out = faces_out[area > 1e-14 * scale**2]
    used, inverse = np.unique(faces_out, return_inverse=True)
    return verts[used], inverse.reshape(faces_out.shape)


def wet_surface(surface: HullSurface, draft: float, heel: float = 0.0, trim: float = 0.0):
    """The wetted surface at the waterline (draft T [m] of COH, heel φ, trim θ [rad]) in the BEM
    frame about CO, checked: its only free edges lie in the free surface (else the mesh is open
    below the waterline — a hole, or a wetted-surface mesh floated above its rim)."""
    if not draft > 0:
        raise SloshInputError(f"{surface.source}: draft {draft!r} m must be positive")
    v_e = place(surface, draft, heel, trim)
    extent = float(np.ptp(surface.vertices, axis=0).max())
    tol = 1e-9 * max(1.0, extent)
    verts, faces = clip(v_e, surface.faces, tol)
    if len(faces) == 0:
        raise SloshInputError(
            f"{surface.source}: nothing of the hull is below the waterline at draft {draft:g} m"
        )
    if float(v_e[:, 2].min()) > -tol and surface.closed:
        raise SloshInputError(
            f"{surface.source}: the whole hull is under water at draft {draft:g} m "
            f"(heel {math.degrees(heel):g}°, trim {math.degrees(trim):g}°)"
        )
    edges, count, _ = edge_table(faces)
    free = edges[count == 1]
    depth = np.abs(verts[free][..., 2]).max(axis=1) if len(free) else np.zeros(0)
    below = depth > 1e-6 * max(1.0, extent)
    if np.any(below):
        k = int(np.argmax(below))
        p = verts[free[k]].mean(axis=0)
        raise SloshInputError(
            f"{surface.source}: the mesh is open below the waterline: {int(below.sum())} free "
            f"edges under water at draft {draft:g} m, e.g. {p[2]:.4g} m deep at x = {p[0]:.4g} m, "
            f"y = {p[1]:.4g} m: a hole, or the rim of a wetted-surface mesh floated deeper than "
            f"its rim (the lowest free edge of the file is at z = {surface.rim_z:.6g} m)"
        )
    verts = verts @ S3  # BEM frame: z up, y port
    segments = verts[free][..., :2]
    half = None
    if heel == 0.0 and surface.symmetric:
        port = face_centres(verts, faces)[:, 1] > 0
        if 2 * port.sum() == len(faces) and mirror_symmetric(verts, faces):
            half = port
    return WetSurface(verts, faces, half, segments, draft, heel, trim)


def waterplane_lid(
    segments: np.ndarray, panel_size: float, symmetric: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """Interior lid (z = 0) of the waterplane bounded by the waterline ``segments`` (m, 2, 2) [m]:
    the squares of a grid of spacing ``panel_size`` whose four corners are inside or on the
    waterline (even–odd rule),
    normals down (into the hull's interior water), for Capytaine's irregular-frequency removal.
    Returns vertices (n, 3) and faces (k, 4); a lid inside the waterline by less than a panel.
    ``symmetric``: the grid mirror-symmetric in y = 0 (an even count across, a row on y = 0)."""
    lo, hi = segments.reshape(-1, 2).min(axis=0), segments.reshape(-1, 2).max(axis=0)
    nx = max(2, math.ceil((hi[0] - lo[0]) / panel_size))
    ny = max(2, math.ceil((hi[1] - lo[1]) / panel_size))
    if symmetric:
        hi[1] = max(hi[1], -lo[1])
        lo[1] = -hi[1]
        ny += ny % 2
    xs, ys = np.linspace(lo[0], hi[0], nx + 1), np.linspace(lo[1], hi[1], ny + 1)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    pts = np.column_stack([X.ravel(), Y.ravel()])
    inside = points_inside(pts, segments)
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    a = (i * (ny + 1) + j).ravel()
    quads = np.column_stack([a, a + 1, a + ny + 2, a + ny + 1])  # normal −z (clockwise from up)
    quads = quads[np.all(inside[quads], axis=1)]
    used, inv = np.unique(quads, return_inverse=True)
    verts = np.column_stack([pts[used], np.zeros(len(used))])
    return verts, inv.reshape(quads.shape)


def points_inside(points: np.ndarray, segments: np.ndarray) -> np.ndarray:
    """Even–odd test of (n, 2) points against the closed polygon(s) of (m, 2, 2) segments; points
    on an edge (within 1e-9 of the size) count as inside."""
    p = points[:, None, :]
    a, b = segments[None, :, 0], segments[None, :, 1]
    size = float(np.ptp(segments.reshape(-1, 2), axis=0).max())
    eps = 1e-9 * max(1.0, size)
    straddle = (a[..., 1] > p[..., 1]) != (b[..., 1] > p[..., 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (p[..., 1] - a[..., 1]) / (b[..., 1] - a[..., 1])
    xc = a[..., 0] + t * (b[..., 0] - a[..., 0])
    crossings = straddle & (xc > p[..., 0])
    d = b - a
    rel = p - a
    cross = np.abs(d[..., 0] * rel[..., 1] - d[..., 1] * rel[..., 0])
    length = np.hypot(d[..., 0], d[..., 1])
    dot = (rel * d).sum(-1)
    on_edge = (cross <= eps * np.maximum(length, eps)) & (dot >= -eps) & (dot <= length**2 + eps)
    return (crossings.sum(axis=1) % 2 == 1) | on_edge.any(axis=1)


# --------------------------------------------------------------------------- writing
def write_gdf(
    path: str | Path,
    vertices: np.ndarray,
    faces: np.ndarray,
    *,
    title: str = "",
    ulen: float = 1.0,
    grav: float = G_SI,
    isx: int = 0,
    isy: int = 0,
) -> Path:
    """A low-order WAMIT GDF of the panels (WAMIT User Manual §6.1), in the unit of ``grav``
    (metres for 9.80665); ``isx``, ``isy`` = 1 declare the planes x = 0, y = 0 of symmetry (the
    panels are then one half, or quarter, of the hull)."""
    path = Path(path)
    v = np.asarray(vertices, float)[np.asarray(faces, int)].reshape(-1, 12)
    with path.open("w") as f:
        f.write(f"{title or 'slosh hull mesh'} (x forward, y port, z up)\n")
        f.write(f" {ulen:.10g} {grav:.10g}   ULEN GRAV\n {isx} {isy}   ISX ISY\n {len(v)}\n")
        for row in v:
            f.write(" ".join(f"{x:.12g}" for x in row) + "\n")
    return path


def write_stl(path: str | Path, vertices: np.ndarray, faces: np.ndarray) -> Path:
    """An ASCII STL of the panels (quads split along their 0–2 diagonal), metres."""
    import meshio  # imported on use: only mesh files need it

    tris = triangles(faces)
    meshio.write(str(path), meshio.Mesh(np.asarray(vertices, float), [("triangle", tris)]),
                 file_format="stl", binary=False)  # fmt: skip
    return Path(path)


def triangles(faces: np.ndarray) -> np.ndarray:
    """(k, 3) triangles of (n, 4) panels: a quad split along its 0–2 diagonal."""
    f = np.asarray(faces, int)
    quad = f[:, 2] != f[:, 3]
    return np.vstack([f[:, :3], f[quad][:, [0, 2, 3]]])
