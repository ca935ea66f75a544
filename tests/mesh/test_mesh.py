"""Tank meshes: they hold the exact liquid, are graded toward the free surface and refuse bad
elements."""

from __future__ import annotations

import numpy as np
import pytest
import skfem

from slosh_cli.errors import SloshInputError
from slosh_cli.geometry import shape_of
from slosh_cli.mesh import mesh_tank
from slosh_cli.mesh.patch import check_quality, graded

OCTAGON = [[-4, 0], [4, 0], [6, 2], [6, 8], [4, 10], [-4, 10], [-6, 8], [-6, 2]]


def mesh_volume_cg(tm):
    basis = skfem.Basis(tm.mesh, skfem.ElementHex1(), intorder=3)
    vol = skfem.Functional(lambda w: 1.0 + 0 * w.x[0]).assemble(basis)
    zg = skfem.Functional(lambda w: w.x[2]).assemble(basis) / vol
    yg = skfem.Functional(lambda w: w.x[1]).assemble(basis) / vol
    return vol, yg, zg


@pytest.mark.parametrize(
    "geometry",
    [
        {"type": "prismatic", "length": 8.0, "radius": 2.0},
        {"type": "prismatic", "length": 20.0, "section": OCTAGON},
        {"type": "rectangular", "length": 6.0, "width": 3.0, "height": 2.0},
    ],
)
@pytest.mark.parametrize("fill", [0.1, 0.5, 0.95, 1.0])
def test_prismatic_mesh_volume_and_cg(make_tank, geometry, fill):
    """The brick mesh holds the exact liquid volume and centre of gravity within 0.5 %."""
    t = make_tank(geometry, fill)
    shape = shape_of(t.geometry)
    tm = mesh_tank(shape, fill)
    vol, yg, zg = mesh_volume_cg(tm)
    p = shape.properties(fill)
    assert vol == pytest.approx(p.volume, rel=5e-3)
    assert zg == pytest.approx(p.cg[2], rel=5e-3)
    assert abs(yg) < 1e-9 * p.volume


def test_free_surface_facets(make_tank):
    """Free-surface facets lie at z = h and cover the free-surface area; a full tank has none."""
    t = make_tank({"type": "prismatic", "length": 8.0, "section": OCTAGON}, 0.5)
    shape = shape_of(t.geometry)
    tm = mesh_tank(shape, 0.5)
    nodes = tm.free_surface_nodes
    assert np.allclose(tm.mesh.p[2, nodes], 5.0)
    fb = skfem.FacetBasis(tm.mesh, skfem.ElementHex1(), facets=tm.free_surface)
    area = skfem.Functional(lambda w: 1.0 + 0 * w.x[0]).assemble(fb)
    assert area == pytest.approx(shape.properties(0.5).fs_area, rel=1e-12)
    full = mesh_tank(shape, 1.0)
    assert len(full.free_surface) == 0 and len(full.wall) > 0


def test_grading_toward_free_surface(make_tank):
    """With grading g the top layer is g times thinner than the bottom layer."""
    t = make_tank({"type": "rectangular", "length": 4, "width": 2, "height": 4}, 0.75)
    tm = mesh_tank(shape_of(t.geometry), 0.75, size=0.25, grading=3.0)
    z = np.unique(np.round(tm.mesh.p[2], 12))
    dz = np.diff(z)
    assert dz[0] / dz[-1] == pytest.approx(3.0, rel=1e-9)
    assert z[-1] == pytest.approx(3.0)
    assert np.all(np.diff(dz) < 0)


def test_graded_parameters():
    t = graded(5, 2.0)
    assert t[0] == 0 and t[-1] == 1
    d = np.diff(t)
    assert d[0] / d[-1] == pytest.approx(2.0)


def test_quality_check_rejects_inverted_cell():
    s, k = np.meshgrid(np.linspace(0, 1, 4), np.linspace(0, 1, 4), indexing="ij")
    X = np.stack([s, k], axis=-1)
    check_quality(X)  # a regular grid is fine
    X[1, 1] = [2.5, 2.5]  # drag a node far outside its cells: inverts neighbours
    with pytest.raises(SloshInputError, match="inverted or degenerate"):
        check_quality(X)


def test_revolution_mesh_axis_and_boundaries(make_tank):
    t = make_tank({"type": "sphere", "radius": 3.0}, 0.6)
    tm = mesh_tank(shape_of(t.geometry), 0.6)
    assert np.all(tm.mesh.p[0, tm.axis_nodes] == 0.0)
    assert np.all(tm.mesh.p[0] >= 0.0)
    fs = tm.free_surface_nodes
    assert np.allclose(tm.mesh.p[1, fs], 3.6)
    # wall nodes lie on the sphere
    wall_nodes = np.unique(tm.mesh.facets[:, tm.wall])
    r = np.hypot(tm.mesh.p[0, wall_nodes], tm.mesh.p[1, wall_nodes] - 3.0)
    assert np.allclose(r, 3.0, rtol=1e-5)


@pytest.mark.parametrize(
    ("geometry", "fill"),
    [
        ({"type": "prismatic", "length": 2.0, "radius": 1.0}, 0.1484375),
        ({"type": "sphere", "radius": 1.0}, 0.1475),
    ],
    ids=["horizontal-cylinder", "sphere"],
)
def test_no_millimetre_side_above_the_45_degree_level(make_tank, geometry, fill):
    """Just above the level where a circular wall's normal turns past 45° (z = 0.293 R) the
    side classification made a side of a few millimetres (0.0014 m here), its corner cells
    slivers that scikit-fem's facet mapping could not invert ("Newton iteration didn't
    converge"). Such a side is absorbed by its smooth neighbour and cut again at a regular
    share: every side is at least SLIVER_SIDE of the longest, and the FE model assembles."""
    from slosh_cli.mesh.patch import SLIVER_SIDE, four_sides
    from slosh_cli.tank.tank_model import build_tank

    t = make_tank(geometry, fill)
    shape = shape_of(t.geometry)
    pts, fs = shape.boundary(fill)
    lengths = [
        np.sum(np.linalg.norm(np.diff(s, axis=0), axis=1)) for s in four_sides(pts, fs).values()
    ]
    assert min(lengths) >= SLIVER_SIDE * max(lengths)
    assert build_tank(t).mesh.mesh.p.shape[1] > 0


def test_open_bowl_mesh_has_its_rim_surface(make_tank):
    """A hemisphere with open: true at fill 1: free-surface facets on z = R covering πR²; the
    closed bowl has none."""
    R = 2.0
    t = make_tank({"type": "hemisphere", "radius": R, "open": True}, 1.0)
    tm = mesh_tank(shape_of(t.geometry), 1.0)
    nodes = tm.free_surface_nodes
    assert np.allclose(tm.mesh.p[1, nodes], R)
    fb = skfem.FacetBasis(tm.mesh, skfem.ElementQuad1(), facets=tm.free_surface)
    area = 2 * np.pi * skfem.Functional(lambda w: w.x[0]).assemble(fb)
    assert area == pytest.approx(np.pi * R * R, rel=1e-6)
    closed = make_tank({"type": "hemisphere", "radius": R}, 1.0)
    assert len(mesh_tank(shape_of(closed.geometry), 1.0).free_surface) == 0
