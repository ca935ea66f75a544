"""Heave added mass and radiation damping of a floating hemisphere against Hulme (1982).

Hulme A. (1982) The wave forces acting on a floating hemisphere undergoing forced periodic
oscillations. J Fluid Mech 121:443–463, Table 1: deep water, radius a, waterline at the equator,
K = ω²a/g, μ = A33/(ρ (2/3)π a³), λ = B33/(ρ (2/3)π a³ ω); μ → 0.5 for K → ∞.

The database is built through ``slosh_cli.vessel.hydro.build.build`` (what ``slosh hydro`` runs),
so the BEM-frame → body-frame (S6) and e^{−iωt} → e^{+iωt} conversions are exercised; heave is
S6-invariant, and B ≥ 0 checks the sign. Convergence of the constant-panel BEM is first order
in the panel size h (μ error at K = 0.2: +3.4, +2.5, +1.8, +1.3 % at h/a = 0.25, 0.15, 0.10,
0.07); the lid removes the irregular frequency near K = 3 (without it λ is +12 % there at
h/a = 0.1).
"""

import math

import numpy as np
import pytest

pytest.importorskip("capytaine")

RHO, G = 1025.0, 9.81
A = 5.0  # radius [m]
KG = 0.5 * A  # GM = KM − KG = a − a/2 > 0 (KM = a, the centre of the sphere)

# Hulme (1982), Table 1
K_ALL = np.array([0.1, 0.2, 0.4, 0.6, 0.8, 1.0, 1.4, 2.0, 3.0])
MU_ALL = np.array([0.8627, 0.7938, 0.6452, 0.5381, 0.4698, 0.4284, 0.3924, 0.3884, 0.4111])
LAMBDA_ALL = np.array([0.1816, 0.2793, 0.3410, 0.3271, 0.2899, 0.2484, 0.1756, 0.1031, 0.0452])


def hemisphere_db(tmp_path, panel_size, K):
    from slosh_cli.vessel.hydro.build import build
    from slosh_cli.vessel.hydro.database import read_database

    omega = [float(w) for w in np.sqrt(np.asarray(K) * G / A)]
    (tmp_path / "hemi.yaml").write_text(
        f"""name: hemisphere
hull: {{type: hemisphere, radius: {A}}}
mass_properties: {{kg: {KG}, radii_of_gyration: [{0.5 * A}, {0.5 * A}, {0.5 * A}]}}
mesh: {{panel_size: {panel_size}, lid: true}}
frequencies: {{values: {omega}}}
headings_deg: [0.0]
drift_force: false
"""
    )
    path, computed = build(tmp_path / "hemi.yaml", tmp_path / "hemi.h5")
    assert computed
    return read_database(path), np.asarray(omega)


def mu_lambda(db, omega):
    m0 = RHO * 2.0 / 3.0 * math.pi * A**3
    return db.added_mass[:, 2, 2] / m0, db.radiation_damping[:, 2, 2] / (m0 * omega)


@pytest.fixture(scope="module")
def fine(tmp_path_factory):
    """The database at h = a/10 for all nine K of Table 1 (one BEM run for both tests)."""
    return hemisphere_db(tmp_path_factory.mktemp("fine"), 0.1 * A, K_ALL)


def test_hemisphere_heave_hulme_1982(fine):
    """h = a/10: 1 024 hull + 640 lid panels, all nine K. Measured μ +1.8 … +2.9 %, λ +0.7 …
    +2.9 %."""
    db, omega = fine
    assert db.attrs["n_panels"] == 1024
    mu, lam = mu_lambda(db, omega)
    assert mu == pytest.approx(MU_ALL, rel=0.05)
    assert lam == pytest.approx(LAMBDA_ALL, rel=0.05)
    m0 = RHO * 2.0 / 3.0 * math.pi * A**3
    assert db.added_mass_inf[2, 2] / m0 == pytest.approx(0.5, rel=0.05)
    # hydrostatics of the panelled sphere (inscribed polyhedron: ∇ 0.4 % low)
    V = 2.0 / 3.0 * math.pi * A**3
    assert db.displaced_volume == pytest.approx(V, rel=5e-3)
    assert db.hydrostatic_stiffness[2, 2] == pytest.approx(RHO * G * math.pi * A**2, rel=5e-3)
    assert db.centre_of_buoyancy == pytest.approx([0, 0, 3 * A / 8], abs=5e-3 * A)
    assert db.metacentric_height == pytest.approx(A - KG, rel=1e-2)


@pytest.mark.slow
def test_hemisphere_heave_hulme_1982_converges(tmp_path, fine):
    """All nine K of Table 1 on two meshes, h = 0.15 a (462 hull panels) and 0.1 a (1 024): the
    error falls with h at every K (first order), and the Richardson extrapolation for order one,
    (1.5 X(0.1 a) − X(0.15 a)) / 0.5, is within 1 % of μ and 2 % of λ (measured μ +0.29 … +0.63 %,
    λ −1.5 … +0.63 %, the largest at K = 3 by the irregular frequency the lid removes). It
    replaces one run at h = 0.07 a (2 070 panels, within 2.5 %) at a sixth of its time."""
    coarse = mu_lambda(*hemisphere_db(tmp_path, 0.15 * A, K_ALL))
    for c, f, ref, tol in zip(coarse, mu_lambda(*fine), (MU_ALL, LAMBDA_ALL), (0.01, 0.02),
                              strict=True):  # fmt: skip
        assert np.all(np.abs(f / ref - 1) < np.abs(c / ref - 1))
        ext = (1.5 * f - c) / 0.5
        assert ext == pytest.approx(ref, rel=tol)
