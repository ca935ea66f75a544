"""Mesh and polyhedral hydrostatics against closed forms (no Capytaine needed)."""

import math

import numpy as np
import pytest

from slosh_cli.vessel.hydro.hull import (
    fit_section_exponent,
    fit_waterline_exponents,
    hydrostatic_stiffness,
    hydrostatics,
    lid_half_mesh,
    mesh_box,
    mesh_hemisphere,
    mesh_ship,
    superellipse_cm,
)
from slosh_cli.vessel.hydro.schema import BoxHull, HemisphereHull, ShipHull


def closed(mesh):
    """Volume three ways (∫x n_x, ∫y n_y, ∫z n_z over hull + waterplane) must agree."""
    v = mesh.vertices[mesh.faces]
    n = 0.5 * np.cross(v[:, 2] - v[:, 0], v[:, 3] - v[:, 1])  # area-weighted normal
    c = v.mean(axis=1)
    return [float((c[:, i] * n[:, i]).sum()) for i in range(3)]


def test_box_hydrostatics_exact():
    hull = BoxHull(type="box", length=20, beam=4, draught=2, depth=4)
    m = mesh_box(hull, 0.5)
    hs = hydrostatics(m)
    assert hs.volume == pytest.approx(20 * 4 * 2, rel=1e-12)
    assert hs.centre_of_buoyancy == pytest.approx([0, 0, -1], abs=1e-12)
    assert hs.waterplane_area == pytest.approx(80, rel=1e-12)
    assert hs.i_xx == pytest.approx(20 * 4**3 / 12, rel=1e-12)
    assert hs.i_yy == pytest.approx(4 * 20**3 / 12, rel=1e-12)
    for vol in closed(m):  # outward normals everywhere (caps included)
        assert vol == pytest.approx(160, rel=1e-9)


def test_bilge_radius_volume():
    r = 0.8
    hull = BoxHull(type="box", length=20, beam=4, draught=2, depth=4, bilge_radius=r)
    hs = hydrostatics(mesh_box(hull, 0.1))
    exact = 20 * (4 * 2 - 2 * (1 - math.pi / 4) * r**2)
    assert hs.volume == pytest.approx(exact, rel=2e-3)


def test_ship_form_fits_cb_cw_lcb():
    hull = ShipHull(
        type="ship", length=80, beam=17.4, draught=5.6, depth=8, block_coefficient=0.77, lcb=-2.3
    )
    pf, pa = fit_waterline_exponents(hull.cw, -2.3 / 40)
    assert (pf / (pf + 1) + pa / (pa + 1)) / 2 == pytest.approx(hull.cw)
    n = fit_section_exponent(0.77 / hull.cw)
    assert superellipse_cm(n) == pytest.approx(0.77 / hull.cw)
    hs = hydrostatics(mesh_ship(hull, 0.8))
    assert hs.volume == pytest.approx(0.77 * 80 * 17.4 * 5.6, rel=5e-3)
    assert hs.centre_of_buoyancy[0] == pytest.approx(-2.3, abs=0.02)
    assert hs.waterplane_area == pytest.approx(hull.cw * 80 * 17.4, rel=2e-3)
    for vol in closed(mesh_ship(hull, 2.0)):
        assert vol == pytest.approx(closed(mesh_ship(hull, 2.0))[2], rel=1e-6)


@pytest.mark.parametrize(
    "cw, lcb", [(0.85, -2.3 / 40), (0.5, 0.3), (0.95, 0.001), (0.7, -0.2), (0.6, 0.0), (0.4, 0.4)]
)
def test_waterline_exponents_give_cw_and_lcb_by_quadrature(cw, lcb):
    """The closed-form exponents against the waterline they define, integrated by adaptive
    quadrature (scipy.integrate.quad; independent of the quadratic solved): Cw = ∫ y/b dξ / 2 and
    LCB/(L/2) = ∫ ξ y/b dξ / ∫ y/b dξ over ξ = 2x/L in (−1, 1), to 1e-10."""
    from scipy.integrate import quad

    pf, pa = fit_waterline_exponents(cw, lcb)

    def integral(f):
        opts = {"epsabs": 1e-14, "epsrel": 1e-13, "limit": 200}
        return quad(f, 0.0, 1.0, **opts)[0]

    fore = integral(lambda x: 1.0 - x**pf)  # the fore body at +ξ, the aft body at −ξ
    aft = integral(lambda x: 1.0 - x**pa)
    moment = integral(lambda x: x * (1.0 - x**pf)) - integral(lambda x: x * (1.0 - x**pa))
    assert (fore + aft) / 2 == pytest.approx(cw, rel=1e-10)
    assert moment / (fore + aft) == pytest.approx(lcb, rel=1e-10, abs=1e-13)


@pytest.mark.parametrize("cm", [0.501, 0.6, math.pi / 4, 0.9, 0.99])
def test_section_exponent_gives_the_area_coefficient(cm):
    """Γ(1 + 1/n)²/Γ(1 + 2/n) by scipy.special.gamma (not the math.lgamma of the fit) at the fitted
    n equals cm to 1e-13; a circle (cm = π/4) is n = 2; the area of the super-ellipse quadrant
    by quadrature equals it too."""
    from scipy.special import gamma

    n = fit_section_exponent(cm)
    assert gamma(1 + 1 / n) ** 2 / gamma(1 + 2 / n) == pytest.approx(cm, rel=1e-13)
    if cm == math.pi / 4:
        assert n == pytest.approx(2.0, rel=1e-13)
    xg, wg = np.polynomial.legendre.leggauss(400)
    t = 0.5 * (xg + 1.0)  # the quadrant as y = (1 − z^n)^(1/n), z in (0, 1)
    assert (0.5 * wg * (1.0 - t**n) ** (1.0 / n)).sum() == pytest.approx(cm, rel=2e-5)
    with pytest.raises(ValueError, match="outside"):
        fit_section_exponent(0.5)


def test_the_hull_form_of_a_tank_check_imports_no_scipy_optimize():
    """The tank-in-hull check of every case with a ship hull fits its form: without
    scipy.optimize (0.2–0.4 s of each start; docs/performance.md "Start-up")."""
    import subprocess
    import sys

    code = (
        "import sys; from slosh_cli.vessel.hydro.hull import ship_shape; "
        "from slosh_cli.vessel.hydro.schema import ShipHull; "
        "ship_shape(ShipHull(type='ship', length=80, beam=17.4, draught=5.6, depth=8, "
        "block_coefficient=0.77, lcb=-2.3)); print('scipy.optimize' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_lid_covers_waterplane():
    hull = BoxHull(type="box", length=20, beam=4, draught=2, depth=4)
    m = mesh_box(hull, 0.5)
    v, f = lid_half_mesh(m, 0.5)
    p = v[f]
    area = 0.5 * np.abs(np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 1])[:, 2]).sum()
    assert area == pytest.approx(40.0) and np.all(v[:, 2] == 0)


def test_stiffness_gm_box():
    """C44 = ρ g ∇ GM, GM = KB + BM − KG (Faltinsen 1990 §3)."""
    L, B, T, KG = 20.0, 4.0, 2.0, 1.5
    hs = hydrostatics(mesh_box(BoxHull(type="box", length=L, beam=B, draught=T, depth=4), 0.5))
    rho, g = 1025.0, 9.81
    C = hydrostatic_stiffness(hs, rho * hs.volume, np.array([0, 0, KG - T]), rho, g)
    GM = T / 2 + B**2 / (12 * T) - KG
    assert C[3, 3] == pytest.approx(rho * g * L * B * T * GM, rel=1e-10)
    assert C[2, 2] == pytest.approx(rho * g * L * B)


def test_hemisphere_mesh_hydrostatics_and_lid():
    """Sphere of radius a cut at the equator: ∇ = (2/3)πa³, KB = 5a/8 (z_B = −3a/8 below the
    waterplane), A_wp = πa², I_xx = I_yy = πa⁴/4, so BM = 3a/8 and KM = a. The inscribed
    polyhedron converges at second order in the panel size."""
    a = 3.0
    m = mesh_hemisphere(HemisphereHull(type="hemisphere", radius=a), 0.05 * a)
    assert np.allclose(np.linalg.norm(m.vertices, axis=1), a)
    assert np.all(m.vertices[:, 2] <= 1e-12)
    hs = hydrostatics(m)
    assert hs.volume == pytest.approx(2 / 3 * math.pi * a**3, rel=2e-3)
    assert hs.centre_of_buoyancy == pytest.approx([0, 0, -3 * a / 8], abs=2e-3 * a)
    assert hs.waterplane_area == pytest.approx(math.pi * a**2, rel=1e-3)
    assert hs.i_xx == pytest.approx(math.pi * a**4 / 4, rel=2e-3)
    assert hs.i_yy == pytest.approx(hs.i_xx, rel=1e-9)
    # outward normals everywhere, the triangles at the poles included (vertex means are not the
    # centroids of the trapezoidal panels, hence the tolerance)
    for vol in closed(m):
        assert vol == pytest.approx(hs.volume, rel=1e-3)
    hv, hf = m.half_mesh()
    assert np.all(hv[:, 1] >= 0) and 2 * len(hf) == m.nb_faces
    v, f = lid_half_mesh(m, 0.05 * a)
    p = v[f]
    area = 0.5 * np.abs(np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 1])[:, 2]).sum()
    assert 2 * area == pytest.approx(hs.waterplane_area, rel=1e-9) and np.all(v[:, 2] == 0)
