"""Natural modes of every tank shape at every filling (slosh_cli.tank.modes, default mesh).

References: rectangular tank ω² = g k tanh(k h) (Faltinsen & Timokha 2009 eq. 4.13); upright
cylinder ω² = (g ξ_mn/R) tanh(ξ_mn h/R), ξ_mn the roots of J_m′ (Ibrahim 2005 eq. 2.58;
Abramowitz & Stegun Table 9.5); the 90° V-trough and the 45° cone, exact ω² = g/h for the first
transverse / antisymmetric mode (φ = y z, φ = x z; Lamb, *Hydrodynamics*, §258); the half-full
sphere ω₁²R/g = 1.5602 (McIver 1989, J. Fluid Mech. 201:243). Shapes without a closed form (the
horizontal circular cylinder, the sphere and the hemisphere at any filling) are checked against
the same model on a mesh twice as fine (bilinear elements converge at rate 2, so the default
mesh's own error is about 4/3 of that difference) — a convergence check, not a validation.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from slosh_cli.geometry import shape_of
from slosh_cli.mesh import default_size
from slosh_cli.tank.modes import tank_modes
from slosh_cli.tank.tank_model import build_tank
from tests.conftest import tank_config

G = 9.81
#: Tolerance against a closed form [-]: the default mesh gives the first modes within 0.15 %
#: (docs/validation.md, measured 0.12 % worst over the fills 0.02–0.98 below); 0.5 % leaves
#: room for the other fills hypothesis draws without hiding a lost factor (≥ 1 %).
TOL_EXACT = 5e-3
#: Tolerance against the mesh twice as fine [-]: measured ≤ 0.65 % (horizontal cylinder at fill
#: 0.98, where the wall meets the free surface at a steep angle), elsewhere ≤ 0.3 %.
TOL_REFINED = 1e-2
#: Modes asked of each tank.
COUNT = 6

FILLS = st.floats(min_value=0.02, max_value=0.98, allow_nan=False)
PROPERTY = settings(max_examples=3, deadline=None, derandomize=True, database=None)


def modes_of(geometry: dict, fill: float, count: int = COUNT, mesh: dict | None = None):
    model = build_tank(tank_config(geometry, fill, mesh=mesh or {}), harmonics=(0, 1, 2))
    return model, tank_modes(model, count)


def check_listing(found, count: int = COUNT) -> None:
    """``count`` modes, finite, positive and ascending in ω."""
    omegas = np.array([m.omega for m in found])
    assert len(omegas) == count
    assert np.all(np.isfinite(omegas)) and np.all(omegas > 0)
    assert np.all(np.diff(omegas) >= 0)


def first(found, description: str):
    """ω of the lowest mode with this description."""
    return next(m.omega for m in found if m.description == description)


# --------------------------------------------------------------------------- closed forms
@PROPERTY
@given(fill=FILLS)
@example(fill=0.02)
@example(fill=0.98)
def test_rectangular_any_fill(fill):
    """Box 3 × 2 × 2 m: modes (1, 0) and (0, 1) within TOL_EXACT of g k tanh(k h)."""
    L, W, H = 3.0, 2.0, 2.0
    _, found = modes_of({"type": "rectangular", "length": L, "width": W, "height": H}, fill)
    check_listing(found)
    h = fill * H
    for name, k in (("1st longitudinal", math.pi / L), ("1st transverse", math.pi / W)):
        exact = math.sqrt(G * k * math.tanh(k * h))
        assert first(found, name) == pytest.approx(exact, rel=TOL_EXACT), name


@PROPERTY
@given(fill=FILLS)
@example(fill=0.02)
@example(fill=0.98)
def test_v_trough_any_fill(fill):
    """90° V-shaped trough (prismatic polygon, height 1 m): the first transverse mode has exactly
    ω² = g/h (φ = y z). The length is the free-surface breadth 2h (a small mesh at every
    filling)."""
    h = fill * 1.0
    geom = {"type": "prismatic", "length": 2 * h, "section": [[0, 0], [1, 1], [-1, 1]]}
    _, found = modes_of(geom, fill)
    check_listing(found)
    assert first(found, "1st transverse") == pytest.approx(math.sqrt(G / h), rel=TOL_EXACT)


@PROPERTY
@given(fill=FILLS)
@example(fill=0.02)
@example(fill=0.98)
def test_upright_cylinder_any_fill(fill):
    """Upright cylinder R = 1 m, H = 2 m: modes (1, 1), (2, 1), (0, 1) within TOL_EXACT of
    (g ξ/R) tanh(ξ h/R)."""
    R, H = 1.0, 2.0
    _, found = modes_of({"type": "cylinder", "radius": R, "height": H}, fill)
    check_listing(found)
    h = fill * H
    xi = {
        "1st antisymmetric (sway/surge)": 1.841183781,
        "1st of harmonic 2 (double)": 3.054236928,
        "1st axisymmetric": 3.831705970,
    }
    for name, x in xi.items():
        exact = math.sqrt(G * x / R * math.tanh(x * h / R))
        assert first(found, name) == pytest.approx(exact, rel=TOL_EXACT), name


@PROPERTY
@given(fill=FILLS)
@example(fill=0.02)
@example(fill=0.98)
def test_cone_profile_any_fill(fill):
    """A ``revolution`` profile tracing a 45° cone, apex down (height 1 m): the first
    antisymmetric mode has exactly ω² = g/h (φ = x z)."""
    _, found = modes_of({"type": "revolution", "profile": [[0.0, 0.0], [1.0, 1.0]]}, fill)
    check_listing(found)
    omega = first(found, "1st antisymmetric (sway/surge)")
    assert omega == pytest.approx(math.sqrt(G / fill), rel=TOL_EXACT)


# --------------------------------------------------------------------------- refined meshes
def refined_first(geometry: dict, fill: float, description: str, mesh) -> float:
    _, found = modes_of(geometry, fill, count=COUNT, mesh=mesh)
    return first(found, description)


@PROPERTY
@given(fill=FILLS)
@example(fill=0.02)
@example(fill=0.98)
@example(fill=0.1484375)  # just above the 45° level: a millimetre side made slivers (fixed)
def test_horizontal_cylinder_any_fill(fill):
    """Horizontal circular cylinder R = 1 m, as long as its liquid is broad (a small mesh at
    every filling): the first transverse mode within TOL_REFINED of the same mode with the
    section mesh twice as fine (a convergence check; the transverse mode is uniform along x, so
    the refined mesh keeps 2 elements along x)."""
    R, h = 1.0, 2.0 * fill
    breadth = 2.0 * math.sqrt(R * R - (h - R) ** 2) if h < R else 2.0 * R
    geom = {"type": "prismatic", "length": breadth, "radius": R}
    _, found = modes_of(geom, fill)
    check_listing(found)
    size = default_size(shape_of(tank_config(geom, fill).geometry), fill)
    fine = {"size_x": 1.0, "size_y": size / 2, "size_z": size / 2}
    ref = refined_first(geom, fill, "1st transverse", fine)
    assert first(found, "1st transverse") == pytest.approx(ref, rel=TOL_REFINED)


@pytest.mark.parametrize("kind", ["sphere", "hemisphere"])
@PROPERTY
@given(fill=FILLS)
@example(fill=0.02)
@example(fill=0.98)
@example(fill=0.1475)  # the sphere's 45° level (z = 0.293 R): a tiny side before the fix
def test_sphere_and_bowl_any_fill(kind, fill):
    """Sphere and hemispherical bowl, R = 1 m: the first antisymmetric mode within TOL_REFINED
    of the same mode on the mesh twice as fine (convergence check)."""
    geom = {"type": kind, "radius": 1.0}
    _, found = modes_of(geom, fill)
    check_listing(found)
    size = default_size(shape_of(tank_config(geom, fill).geometry), fill)
    name = "1st antisymmetric (sway/surge)"
    ref = refined_first(geom, fill, name, {"size": size / 2})
    assert first(found, name) == pytest.approx(ref, rel=TOL_REFINED)


# --------------------------------------------------------------------------- regressions
@pytest.mark.parametrize(
    ("geometry", "fill"),
    [
        ({"type": "cylinder", "radius": 6.0, "height": 8.0}, 0.55),
        ({"type": "sphere", "radius": 6.0}, 0.2),
        ({"type": "hemisphere", "radius": 6.0}, 0.6),
    ],
    ids=["cylinder-0.55", "sphere-0.2", "hemisphere-0.6"],
)
def test_former_arpack_failures_return_modes(geometry, fill):
    """These tanks of revolution made ARPACK fail (error −9999: its Krylov basis of 23 vectors
    exceeded the 20–21 free-surface DOFs, slosh_cli/fem/eigen.py); they now list 10 modes. The
    cylinder is checked against (g ξ/R) tanh(ξ h/R) (Ibrahim 2005 eq. 2.58, within 0.5 %), the
    bowl against the sphere filled to the same depth (the same liquid region: identical FE
    models, to 1e-9)."""
    harmonics = (0, 1, 2, 3)  # as `slosh modes`
    found = tank_modes(build_tank(tank_config(geometry, fill), harmonics=harmonics), 10)
    check_listing(found, 10)
    if geometry["type"] == "cylinder":
        h = fill * 8.0
        exact = math.sqrt(G * 1.841183781 / 6.0 * math.tanh(1.841183781 * h / 6.0))
        assert found[0].omega == pytest.approx(exact, rel=TOL_EXACT)
    if geometry["type"] == "hemisphere":  # depth 3.6 m = the sphere R 6 m at fill 0.3
        ball = build_tank(tank_config({"type": "sphere", "radius": 6.0}, 0.3), harmonics=harmonics)
        ref = [m.omega for m in tank_modes(ball, 10)]
        np.testing.assert_allclose([m.omega for m in found], ref, rtol=1e-9)


def test_open_bowl_filled_to_the_rim():
    """A hemispherical bowl without lid (``open: true``) filled to its rim is the half-full
    sphere: ω₁²R/g = 1.5602 (McIver 1989; Budiansky 1960: 1.56), within 0.5 % (default mesh:
    +0.002 %, docs/validation.md)."""
    R = 6.0
    model, found = modes_of({"type": "hemisphere", "radius": R, "open": True}, 1.0)
    check_listing(found)
    assert model.properties.fs_area == pytest.approx(math.pi * R * R, rel=1e-12)
    lam = first(found, "1st antisymmetric (sway/surge)") ** 2 * R / G
    assert lam == pytest.approx(1.5602, rel=TOL_EXACT)


def test_closed_full_tank_has_no_sloshing_modes():
    """fill 1 of a closed incompressible tank: no free surface, so no mode at all (the liquid
    moves as a rigid mass); the same bowl with ``open: true`` has them."""
    _, closed = modes_of({"type": "hemisphere", "radius": 6.0}, 1.0)
    assert closed == []
    _, box = modes_of({"type": "rectangular", "length": 4, "width": 2, "height": 2}, 1.0)
    assert box == []
