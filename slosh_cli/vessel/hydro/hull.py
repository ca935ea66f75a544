"""Parametric hulls, their wetted-surface panel mesh and exact polyhedral hydrostatics.

The mesh is built in the *BEM frame* of Capytaine: x forward, y to port, z up, origin CO on the
centre line in the undisturbed waterplane (above the keel point COH at midship). It is the slosh
body frame of docs/design.md §3 (x fwd, y stbd, z down) rotated by π about x: r_bem = S r_body with
S = diag(1, −1, −1). :func:`to_body_frame` applies the 6-DOF form diag(1, −1, −1, 1, −1, −1)
(:mod:`slosh_cli.vessel.hydro.conventions`).

Only numpy/scipy here: Capytaine is needed by :mod:`slosh_cli.vessel.hydro.bem` alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from slosh_cli.errors import SloshInputError
from slosh_cli.vessel.hydro.conventions import S6
from slosh_cli.vessel.hydro.meshes import HullSurface, check_surface
from slosh_cli.vessel.hydro.schema import BoxHull, HemisphereHull, ShipHull
from slosh_cli.vessel.kinematics import rigid_body_mass_matrix


@dataclass
class PanelMesh:
    """Quadrilateral panels (a triangle repeats its last vertex), BEM frame, outward normals.

    ``half`` marks the faces of the port half (y >= 0); the starboard half is its mirror image,
    so the mesh is symmetric about y = 0 face by face (used to halve the BEM work).
    """

    vertices: np.ndarray  # (nv, 3) m
    faces: np.ndarray  # (nf, 4) int
    half: np.ndarray  # (nf,) bool

    @property
    def nb_faces(self) -> int:
        return len(self.faces)

    def half_mesh(self) -> tuple[np.ndarray, np.ndarray]:
        """Vertices and faces of the port half only (y >= 0)."""
        faces = self.faces[self.half]
        used, inverse = np.unique(faces, return_inverse=True)
        return self.vertices[used], inverse.reshape(faces.shape)


# --------------------------------------------------------------------------- section shapes
def superellipse_cm(n: float) -> float:
    """Area coefficient Γ(1 + 1/n)² / Γ(1 + 2/n) of the super-ellipse |y/b|^n + |z/T|^n = 1 in
    its b × T box."""
    return math.exp(_log_superellipse_cm(1.0 / n))


def _log_superellipse_cm(s: float) -> float:
    """ln of :func:`superellipse_cm` at n = 1/s: 2 lnΓ(1 + s) − lnΓ(1 + 2s), decreasing in s."""
    return 2.0 * math.lgamma(1.0 + s) - math.lgamma(1.0 + 2.0 * s)


def fit_section_exponent(cm: float) -> float:
    """Super-ellipse exponent n with :func:`superellipse_cm` (n) = cm (0.5 < cm < 0.995).

    Bisection on s = 1/n in (1/400, 1), where ln cm(s) decreases from ≈ −1e-5 to ln ½, to the
    last bit of s (math.lgamma: no scipy.optimize, which is 0.2–0.4 s of every start of a
    case with a ship hull, whose tank check calls this)."""
    if not 0.5 < cm < 0.995:
        raise ValueError(f"midship coefficient Cb/Cw = {cm:.3f} outside (0.5, 0.995)")
    target = math.log(cm)
    lo, hi = 1.0 / 400.0, 1.0 - 1e-9  # ln cm(lo) > target > ln cm(hi)
    while True:
        mid = 0.5 * (lo + hi)
        if not lo < mid < hi:
            break
        if _log_superellipse_cm(mid) > target:
            lo = mid
        else:
            hi = mid
    return 1.0 / (0.5 * (lo + hi))


def fit_waterline_exponents(cw: float, lcb_over_half_length: float) -> tuple[float, float]:
    """Exponents (p_fwd, p_aft) of y/b = 1 − |ξ|^p (ξ = 2x/L) giving Cw and LCB.

    With u = p/(p+1) (the half-body waterplane coefficient): Cw = (u_f + u_a)/2 and, since the
    section area is proportional to the local half breadth, LCB/(L/2) = [m(p_f) − m(p_a)]/(2 Cw)
    where m(p) = ∫0^1 ξ(1 − ξ^p) dξ = p / (2 (p + 2)).
    """
    if not 0.3 < cw < 0.99:
        raise ValueError(f"waterplane coefficient {cw:.3f} outside (0.3, 0.99)")

    def p_of(u: float) -> float:
        return u / (1.0 - u)

    def lcb(uf: float) -> float:
        pf, pa = p_of(uf), p_of(2 * cw - uf)
        return (pf / (2 * (pf + 2)) - pa / (2 * (pa + 2))) / (2 * cw)

    lo, hi = max(1e-6, 2 * cw - 0.995) + 1e-9, min(0.995, 2 * cw - 1e-6) - 1e-9
    target = lcb_over_half_length
    if not lcb(lo) < target < lcb(hi):
        raise ValueError(f"LCB/(L/2) = {target:.3f} cannot be reached with Cw = {cw:.3f}")
    # m(p(u)) = u / (2 (2 − u)), so with σ = 2 Cw, τ = 4 Cw LCB/(L/2) and u_a = σ − u_f the LCB
    # condition u_f/(2 − u_f) − u_a/(2 − u_a) = τ is the quadratic
    # τ u_f² + (4 − τσ) u_f − 2σ − 2τ(2 − σ) = 0; its root in (lo, hi) in the form without
    # cancellation (τ → 0: u_f = Cw); b > 2 since 0 ≤ m < 1/2 bounds |τσ| = 8 Cw² |LCB/(L/2)|
    # below 2 Cw
    sg, tau = 2.0 * cw, 4.0 * cw * target
    b, c = 4.0 - tau * sg, -2.0 * sg - 2.0 * tau * (2.0 - sg)
    uf = -2.0 * c / (b + math.sqrt(b * b - 4.0 * tau * c))
    return p_of(uf), p_of(2 * cw - uf)


def _resample(points: np.ndarray, n: int) -> np.ndarray:
    """n + 1 points equally spaced in arc length along a polyline."""
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    t = np.linspace(0.0, s[-1], n + 1)
    return np.column_stack([np.interp(t, s, points[:, 0]), np.interp(t, s, points[:, 1])])


def box_contour(b: float, T: float, r: float, h: float) -> np.ndarray:
    """Half section (y, z), BEM frame, from the waterline (b, 0) down to the keel (0, −T)."""
    pieces = []
    n_side = max(1, math.ceil((T - r) / h))
    if T - r > 0:
        pieces.append(
            np.column_stack([np.full(n_side + 1, b), np.linspace(0, -(T - r), n_side + 1)])
        )
    if r > 0:
        n_arc = max(3, math.ceil(0.5 * math.pi * r / h))
        a = np.linspace(0.0, 0.5 * math.pi, n_arc + 1)
        arc = np.column_stack([b - r + r * np.cos(a), -(T - r) - r * np.sin(a)])
        pieces.append(arc if not pieces else arc[1:])
    if b - r > 0:
        n_bot = max(1, math.ceil((b - r) / h))
        bottom = np.column_stack([np.linspace(b - r, 0.0, n_bot + 1), np.full(n_bot + 1, -T)])
        pieces.append(bottom if not pieces else bottom[1:])
    return np.vstack(pieces)


# --------------------------------------------------------------------------- meshing
def _grid_faces(n_i: int, n_j: int, offset: int = 0) -> np.ndarray:
    """Quads of an (n_i+1) × (n_j+1) structured grid of points numbered i*(n_j+1) + j."""
    i, j = np.meshgrid(np.arange(n_i), np.arange(n_j), indexing="ij")
    a = i * (n_j + 1) + j
    return offset + np.stack([a, a + n_j + 1, a + n_j + 2, a + 1], axis=-1).reshape(-1, 4)


def _orient(vertices: np.ndarray, faces: np.ndarray, outward: np.ndarray) -> np.ndarray:
    """Flip faces whose normal points against the given outward direction (per face)."""
    v = vertices[faces]
    normal = np.cross(v[:, 2] - v[:, 0], v[:, 3] - v[:, 1])
    flip = np.einsum("ij,ij->i", normal, outward) < 0
    faces = faces.copy()
    faces[flip] = faces[flip][:, ::-1]
    return faces


def _side_and_caps(stations: np.ndarray, sections: list[np.ndarray], h: float) -> PanelMesh:
    """Mesh from stations x_i and half sections (y, z) (same point count): both sides + end caps."""
    n_i, n_j = len(stations) - 1, len(sections[0]) - 1
    port = np.array(
        [[(x, y, z) for (y, z) in sec] for x, sec in zip(stations, sections, strict=True)]
    )
    port = port.reshape(-1, 3)
    faces = _grid_faces(n_i, n_j)
    v = port[faces]
    normal = np.cross(v[:, 2] - v[:, 0], v[:, 3] - v[:, 1])
    # the surface y(x, z) >= 0: its outward normal has n_y >= 0 or n_z <= 0; test with the sum
    score = normal[:, 1] - normal[:, 2]
    flip = score.sum() < 0
    if flip:
        faces = faces[:, ::-1]
    verts = [port]
    all_faces = [faces]
    half = [np.ones(len(faces), bool)]
    # end caps (only where the end section has a finite breadth), port half of each
    for end, sec, sign in ((0, sections[0], -1.0), (n_i, sections[-1], 1.0)):
        b = sec[:, 0].max()
        if b <= 1e-9:
            continue
        cap_v, cap_f = _cap(stations[end], sec, h)
        cap_f = _orient(cap_v, cap_f, np.tile([sign, 0.0, 0.0], (len(cap_f), 1)))
        offset = sum(len(x) for x in verts)
        verts.append(cap_v)
        all_faces.append(cap_f + offset)
        half.append(np.ones(len(cap_f), bool))
    vertices = np.vstack(verts)
    faces = np.vstack(all_faces)
    # starboard half: mirror y -> -y, reverse the vertex order to keep the normals outward
    mirrored = vertices * np.array([1.0, -1.0, 1.0])
    vertices2 = np.vstack([vertices, mirrored])
    faces2 = np.vstack([faces, faces[:, [0, 3, 2, 1]] + len(vertices)])
    half2 = np.concatenate([np.concatenate(half), np.zeros(len(faces), bool)])
    return PanelMesh(vertices2, faces2, half2)


def _cap(x: float, section: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Port half of a flat end cap x = const bounded by the half section and the centre line.

    Structured: for each section point (y_j, z_j) a line of points to the centre line, the
    line to the keel point ending at (0, −T) along the bottom, all with the same count.
    """
    T = -section[:, 1].min()
    b = section[:, 0].max()
    n_k = max(1, math.ceil(b / h))
    # horizontal lines from each section point (y_j, z_j) to the centre line (0, z_j): strips
    # between consecutive depths cover the cap; strips along the flat bottom have zero area
    pts = []
    for yj, zj in section:
        s = np.linspace(1.0, 0.0, n_k + 1)
        pts.append(np.column_stack([np.full(n_k + 1, x), yj * s, np.full(n_k + 1, zj)]))
    grid = np.array(pts)  # (n_j+1, n_k+1, 3)
    n_j = len(section) - 1
    faces = _grid_faces(n_j, n_k)
    vertices = grid.reshape(-1, 3)
    # drop the zero-area faces along the bottom (z_j = z_{j+1})
    v = vertices[faces]
    area = 0.5 * np.linalg.norm(np.cross(v[:, 2] - v[:, 0], v[:, 3] - v[:, 1]), axis=1)
    faces = faces[area > 1e-12 * max(1.0, b * T)]
    return vertices, faces


def mesh_box(hull: BoxHull, h: float) -> PanelMesh:
    """Wetted surface of a box barge (with bilge radius), BEM frame, origin at midship waterline."""
    L, b, T = hull.length, hull.beam / 2, hull.draught
    sec = box_contour(b, T, hull.bilge_radius, h)
    n_x = max(2, math.ceil(L / h))
    stations = np.linspace(-L / 2, L / 2, n_x + 1)
    return _side_and_caps(stations, [sec] * len(stations), h)


@dataclass
class ShipShape:
    """Fitted form parameters of a :class:`ShipHull`."""

    p_fwd: float
    p_aft: float
    n_section: float

    def half_breadth(self, hull: ShipHull, x: np.ndarray) -> np.ndarray:
        xi = np.clip(2 * np.asarray(x) / hull.length, -1.0, 1.0)
        p = np.where(xi >= 0, self.p_fwd, self.p_aft)
        return 0.5 * hull.beam * (1.0 - np.abs(xi) ** p)


def ship_shape(hull: ShipHull) -> ShipShape:
    cw = hull.cw
    pf, pa = fit_waterline_exponents(cw, hull.lcb / (hull.length / 2))
    return ShipShape(pf, pa, fit_section_exponent(hull.block_coefficient / cw))


def _ship_sections(hull: ShipHull, h: float) -> tuple[np.ndarray, list[np.ndarray]]:
    """Stations (cosine-clustered toward the sharp ends) and the half sections (y, z) from the
    waterline to the keel, equally spaced in arc length on the midship section."""
    shape = ship_shape(hull)
    L, T, n = hull.length, hull.draught, shape.n_section
    n_x = max(4, math.ceil(1.15 * L / h))
    u = np.linspace(0.0, math.pi, n_x + 1)
    stations = -0.5 * L * np.cos(u)
    # midship contour, then its parameter values t (angle of the super-ellipse parametrisation)
    t_fine = np.linspace(0.0, 0.5 * math.pi, 2001)
    c, s = np.cos(t_fine), np.sin(t_fine)
    y_f, z_f = (hull.beam / 2) * c ** (2 / n), -T * s ** (2 / n)
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(y_f), np.diff(z_f)))])
    n_c = max(3, math.ceil(arc[-1] / h))
    t = np.interp(np.linspace(0.0, arc[-1], n_c + 1), arc, t_fine)
    cos_t, sin_t = np.clip(np.cos(t), 0, 1), np.clip(np.sin(t), 0, 1)
    sections = []
    for x in stations:
        b = float(shape.half_breadth(hull, x))
        sections.append(np.column_stack([b * cos_t ** (2 / n), -T * sin_t ** (2 / n)]))
    sections[0][:, 0] = 0.0
    sections[-1][:, 0] = 0.0
    return stations, sections


def mesh_ship(hull: ShipHull, h: float) -> PanelMesh:
    """Wetted surface of the ship-like hull, BEM frame. Stations are cosine-clustered toward the
    sharp ends; sections are equally spaced in arc length on the midship section."""
    stations, sections = _ship_sections(hull, h)
    return _side_and_caps(stations, sections, h)


def mesh_hemisphere(hull: HemisphereHull, h: float) -> PanelMesh:
    """Wetted surface of the floating hemisphere, BEM frame, origin at its centre (the centre of
    the waterplane disc). Built like the ship: stations x_i = −a cos u_i (u_i equally spaced on
    [0, π], so equal meridian arcs) with circular half sections of radius √(a² − x_i²), equally
    divided in angle from the waterline to the keel. The two poles (x = ±a, the waterline ends) are
    single points: their coincident vertices are merged and the faces there become triangles."""
    a = hull.radius
    n_x = max(4, math.ceil(math.pi * a / h))
    n_c = max(2, math.ceil(0.5 * math.pi * a / h))
    u = np.linspace(0.0, math.pi, n_x + 1)
    stations = -a * np.cos(u)
    t = np.linspace(0.0, 0.5 * math.pi, n_c + 1)
    ring = np.column_stack([np.cos(t), -np.sin(t)])
    sections = [a * math.sin(ui) * ring for ui in u]
    sections[0][:] = 0.0
    sections[-1][:] = 0.0
    m = _side_and_caps(stations, sections, h)
    key = np.round(m.vertices / a, 9)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    faces = np.array([_as_quad(f) for f in inverse.reshape(-1)[m.faces]])
    return PanelMesh(m.vertices[first], faces, m.half)


def _topsides(sec: np.ndarray, freeboard: float, h: float) -> np.ndarray:
    """A half section (y, z) from the waterline down, with the wall-sided topsides above it: from
    the deck's centre line (0, f) to the deck edge (b, f), down to the waterline (b, 0), then the
    section as given (f = D − T the freeboard)."""
    b = float(sec[0, 0])
    n_side = max(1, math.ceil(freeboard / h))
    n_deck = max(1, math.ceil(b / h)) if b > 0 else 1
    deck = np.column_stack([np.linspace(0.0, b, n_deck + 1), np.full(n_deck + 1, freeboard)])
    side = np.column_stack([np.full(n_side, b), np.linspace(freeboard, 0.0, n_side + 1)[1:]])
    return np.vstack([deck, side[:-1], sec])


def closed_surface(hull: ShipHull | BoxHull, panel_size: float) -> HullSurface:
    """The parametric hull closed up to its depth D: the wetted sections of :func:`make_mesh`
    below the design waterline (the same panels), wall-sided topsides above it and a flat deck at
    D, in the mesh frame (x fwd, y port, z up; origin CO of the design draught, so the keel is at
    z = −T). It can be floated at any waterline below the deck (docs/hydrodynamics.md, "Hull
    meshes"); the ship's form above T is its waterline carried straight up."""
    if hull.type == "hemisphere":
        raise SloshInputError("a hemisphere has no topsides: it floats at its equator only")
    h = panel_size
    f = hull.depth - hull.draught
    if hull.type == "box":
        L, b, T = hull.length, hull.beam / 2, hull.draught
        sec = box_contour(b, T, hull.bilge_radius, h)
        n_x = max(2, math.ceil(L / h))
        stations = np.linspace(-L / 2, L / 2, n_x + 1)
        sections = [_topsides(sec, f, h)] * len(stations)
    else:
        stations, wet = _ship_sections(hull, h)
        n_deck = max(1, math.ceil(0.5 * hull.beam / h))
        n_side = max(1, math.ceil(f / h))
        sections = []
        for sec in wet:
            b = float(sec[0, 0])
            deck = np.column_stack([b * np.linspace(0, 1, n_deck + 1), np.full(n_deck + 1, f)])
            side = np.column_stack([np.full(n_side, b), np.linspace(f, 0.0, n_side + 1)[1:]])
            sections.append(np.vstack([deck, side[:-1], sec]))
    m = _side_and_caps(stations, sections, h)
    return check_surface(m.vertices, m.faces, f"parametric {hull.type} hull closed to D = "
                         f"{hull.depth:g} m")  # fmt: skip


def make_mesh(hull: ShipHull | BoxHull | HemisphereHull, panel_size: float) -> PanelMesh:
    if hull.type == "hemisphere":
        return mesh_hemisphere(hull, panel_size)
    return mesh_box(hull, panel_size) if hull.type == "box" else mesh_ship(hull, panel_size)


def lid_half_mesh(mesh: PanelMesh, panel_size: float) -> tuple[np.ndarray, np.ndarray]:
    """Port half of the interior waterplane lid z = 0 (irregular-frequency removal, Capytaine
    ``lid_mesh``), fitted exactly to the hull's waterline: for each station x_i the waterline
    half breadth b_i, divided in equal parts toward the centre line. Faces are (nf, 4); a face
    whose station has b = 0 repeats a vertex (a triangle)."""
    v = mesh.vertices
    wl = v[(np.abs(v[:, 2]) < 1e-9) & (v[:, 1] >= 0)]
    xs = np.unique(np.round(wl[:, 0], 9))
    b = np.array([wl[np.isclose(wl[:, 0], x, atol=1e-8), 1].max() for x in xs])
    n_k = max(1, math.ceil(b.max() / panel_size))
    s = np.linspace(1.0, 0.0, n_k + 1)
    grid = np.array([[(x, bi * sk, 0.0) for sk in s] for x, bi in zip(xs, b, strict=True)])
    vertices = grid.reshape(-1, 3)
    faces = _grid_faces(len(xs) - 1, n_k)
    # merge the coincident points of a zero-breadth station into one
    zero = np.isclose(b, 0.0, atol=1e-9)
    for i in np.nonzero(zero)[0]:
        first = i * (n_k + 1)
        faces[(faces >= first) & (faces <= first + n_k)] = first
    keep = np.array([len(set(f)) >= 3 for f in faces])
    faces = faces[keep]
    faces = np.array([_as_quad(f) for f in faces])
    return vertices, faces


def _as_quad(face: np.ndarray) -> list[int]:
    """A face with a repeated vertex as a quad whose last vertex repeats (a triangle)."""
    out: list[int] = []
    for k in face:
        if not out or (k != out[-1] and k != out[0]):
            out.append(int(k))
    return out + [out[-1]] * (4 - len(out))


def faces_for_capytaine(faces: np.ndarray) -> list[list[int]]:
    """Faces as lists: quads with a repeated vertex become triangles."""
    out = []
    for f in faces:
        u = _as_quad(f)
        out.append(u[:3] if u[3] == u[2] else u)
    return out


# --------------------------------------------------------------------------- hydrostatics
@dataclass
class Hydrostatics:
    """Hydrostatic properties of the panelled hull, BEM frame (x fwd, y port, z up), about CO.

    Exact for the polyhedron of the panels (triangulated quads): volume and centre of buoyancy
    from signed tetrahedra with apex CO, waterplane moments from the projected panel polygons
    (∫_wp f dA = −∫_hull f n_z dS for f = f(x, y), divergence theorem).
    """

    volume: float  # m^3
    centre_of_buoyancy: np.ndarray  # (3,) m
    waterplane_area: float  # m^2
    waterplane_centre: np.ndarray  # (2,) m, (x_F, y_F)
    i_xx: float  # ∫ y² dA about CO, m^4 (transverse)
    i_yy: float  # ∫ x² dA about CO, m^4 (longitudinal)
    i_xy: float  # ∫ x y dA, m^4


def hydrostatics(mesh: PanelMesh) -> Hydrostatics:
    v = mesh.vertices[mesh.faces]  # (nf, 4, 3)
    vol = 0.0
    mom = np.zeros(3)
    for a, b_, c in ((0, 1, 2), (0, 2, 3)):
        p, q, r = v[:, a], v[:, b_], v[:, c]
        tet = np.einsum("ij,ij->i", p, np.cross(q, r)) / 6.0
        vol += tet.sum()
        mom += (tet[:, None] * (p + q + r) / 4.0).sum(axis=0)
    x, y = v[..., 0], v[..., 1]
    x1, y1 = np.roll(x, -1, axis=1), np.roll(y, -1, axis=1)
    cr = x * y1 - x1 * y
    area = -0.5 * cr.sum()
    sx = -(cr * (x + x1)).sum() / 6.0
    sy = -(cr * (y + y1)).sum() / 6.0
    ixx = -(cr * (y**2 + y * y1 + y1**2)).sum() / 12.0
    iyy = -(cr * (x**2 + x * x1 + x1**2)).sum() / 12.0
    ixy = -(cr * (x * y1 + 2 * x * y + 2 * x1 * y1 + x1 * y)).sum() / 24.0
    return Hydrostatics(
        volume=float(vol),
        centre_of_buoyancy=mom / vol,
        waterplane_area=float(area),
        waterplane_centre=np.array([sx, sy]) / area,
        i_xx=float(ixx),
        i_yy=float(iyy),
        i_xy=float(ixy),
    )


def hydrostatic_stiffness(
    hs: Hydrostatics, mass: float, cog: np.ndarray, rho: float, g: float
) -> np.ndarray:
    """Restoring matrix C (6×6) about CO in the BEM frame (z up), hydrostatic plus gravity parts.

    The linear hydrostatics of a floating body (Newman 1977 §6.16; WAMIT User Manual §3.1 eq. 3.5):
    C33 = ρgAwp, C34 = ρg∫y dA, C35 = −ρg∫x dA, C44 = ρg(∫y² dA + ∇ z_B) − m g z_G,
    C45 = −ρg∫xy dA, C46 = −ρg∇x_B + m g x_G, C55 = ρg(∫x² dA + ∇ z_B) − m g z_G,
    C56 = −ρg∇y_B + m g y_G, C43 = C34, C53 = C35, C54 = C45 (C64 = C65 = 0).
    ``cog`` is in the BEM frame. For GM: C44 = ρ g ∇ (KB + BM − KG) when m = ρ∇.
    """
    xb, yb, zb = hs.centre_of_buoyancy
    xg, yg, zg = cog
    V = hs.volume
    C = np.zeros((6, 6))
    rg = rho * g
    sx, sy = hs.waterplane_centre * hs.waterplane_area
    C[2, 2] = rg * hs.waterplane_area
    C[2, 3] = C[3, 2] = rg * sy
    C[2, 4] = C[4, 2] = -rg * sx
    C[3, 3] = rg * (hs.i_xx + V * zb) - mass * g * zg
    C[3, 4] = C[4, 3] = -rg * hs.i_xy
    C[3, 5] = -rg * V * xb + mass * g * xg
    C[4, 4] = rg * (hs.i_yy + V * zb) - mass * g * zg
    C[4, 5] = -rg * V * yb + mass * g * yg
    return C


def rigid_body_mass(mass: float, cog: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """Rigid-body mass matrix M_RB (6×6) about CO for a COG at ``cog`` (any right-handed frame)
    with principal radii of gyration about the COG (Fossen 2011 eq. 3.44)."""
    return rigid_body_mass_matrix(mass, cog, mass * np.diag(np.asarray(radii, float) ** 2))


def to_body_frame(matrix: np.ndarray) -> np.ndarray:
    """6×6 (…×6×6) matrix or 6-vector (…×6) from the BEM frame to the slosh body frame."""
    m = np.asarray(matrix)
    if m.shape[-2:] == (6, 6):
        return S6 @ m @ S6
    return m @ S6
