"""Verification of the Fourier-harmonic FE model of tanks of revolution (slosh_cli.fem.axisym).

References: the upright-cylinder sloshing frequencies ω² = (g ξ_mn/R) tanh(ξ_mn h/R) with ξ_mn the
roots of J_m′ (Ibrahim 2005, *Liquid Sloshing Dynamics*, eq. 2.58; Faltinsen & Timokha 2009,
*Sloshing*, §4.3.3; docs/design.md §9); the half-full sphere (Budiansky 1960, J. Aerospace Sci. 27,
161–173; McIver 1989, J. Fluid Mech. 201, 243–257); the shallow-bowl limit (Lamb 1932,
*Hydrodynamics* §193, long waves in a paraboloidal basin); the closed-cylinder acoustic modes
(Morse & Ingard 1968, *Theoretical Acoustics* §9.2).
"""

from __future__ import annotations

import functools
import math
from types import SimpleNamespace

import numpy as np
import pytest
import skfem

from slosh_cli.fem.axisym import assemble_harmonic
from slosh_cli.fem.eigen import natural_modes
from slosh_cli.geometry import shape_of
from slosh_cli.mesh import default_size, mesh_tank

G = 9.81
RHO = 1000.0
INF = math.inf

# the paper's cylindrical tank (Mitra et al. 2012 §5.3): radius 6 m; height 8 m
R_CYL, H_CYL = 6.0, 8.0
# roots of J_m'(ξ) = 0 (Abramowitz & Stegun 1964, Table 9.5), keyed by (m, n)
XI = {
    (1, 1): 1.841183781,
    (1, 2): 5.331442774,
    (0, 1): 3.831705970,
    (2, 1): 3.054236928,
}


def cylinder():
    return shape_of(SimpleNamespace(type="cylinder", radius=R_CYL, height=H_CYL))


def sphere(R=1.0):
    return shape_of(SimpleNamespace(type="sphere", radius=R))


def hemisphere(R=1.0):
    return shape_of(SimpleNamespace(type="hemisphere", radius=R))


def revolution(profile):
    return shape_of(SimpleNamespace(type="revolution", profile=profile))


def omega2(tm, m, count=3, sound_speed=INF):
    """Lowest ``count`` ω² [rad²/s²] of harmonic m on the mesh ``tm``."""
    fe = assemble_harmonic(tm, m, RHO, sound_speed, G)
    w, _ = natural_modes(fe.K, fe.M, count)
    return w**2


def cylinder_exact(m, n, h):
    xi = XI[(m, n)]
    return G * xi / R_CYL * math.tanh(xi * h / R_CYL)


@functools.cache
def cylinder_errors(fill, size=None):
    """Relative ω² errors {(m, n): err} of the four reference modes."""
    tm = mesh_tank(cylinder(), fill, size=size)
    h = fill * H_CYL
    out = {}
    for m in (0, 1, 2):
        lam = omega2(tm, m)
        for (mm, n), _ in XI.items():
            if mm == m:
                out[(m, n)] = lam[n - 1] / cylinder_exact(m, n, h) - 1.0
    return out


def mesh_volume(tm):
    """(volume [m³], z of the centre of volume [m]) of a meridian mesh: 2π ∫∫ r dr dz."""
    basis = skfem.Basis(tm.mesh, skfem.ElementQuad1(), intorder=3)
    vol = 2 * math.pi * skfem.Functional(lambda w: w.x[0]).assemble(basis)
    mom = 2 * math.pi * skfem.Functional(lambda w: w.x[0] * w.x[1]).assemble(basis)
    return vol, mom / vol


# --------------------------------------------------------------------------- upright cylinder
@pytest.mark.parametrize("fill", [0.3, 0.5, 0.8])
@pytest.mark.parametrize("mode", [(1, 1), (2, 1), (1, 2), (0, 1)])
def test_cylinder_default_mesh(fill, mode):
    """Upright cylinder R = 6 m, H = 8 m at the default mesh: ω² within 0.5 % of
    (g ξ_mn/R) tanh(ξ_mn h/R) (Ibrahim 2005 eq. 2.58; docs/design.md §9). The default size puts 20
    elements across the radius (at R/10, (1, 2) was off by 1.1–1.3 %)."""
    err = cylinder_errors(fill)[mode]
    assert abs(err) < 5e-3, f"mode {mode} fill {fill}: ω² error {err:.3%}"


@pytest.mark.parametrize("fill", [0.3, 0.5, 0.8])
def test_cylinder_twenty_across_radius(fill):
    """All four reference modes within 0.5 % with 20 elements across the radius (size R/20, and
    at most h/4), the proposed default for tanks of revolution (Ibrahim 2005 eq. 2.58)."""
    size = min(R_CYL / 20, fill * H_CYL / 4)
    errs = cylinder_errors(fill, size)
    for mode, err in errs.items():
        assert abs(err) < 5e-3, f"mode {mode} fill {fill}: ω² error {err:.3%}"


def test_cylinder_convergence_second_order():
    """Bilinear quads: the ω² error falls as size² (fitted rate over three meshes in 1.7–2.3)."""
    sizes = np.array([0.6, 0.3, 0.15])
    errs = np.array([list(cylinder_errors(0.5, s).values()) for s in sizes])
    for j, mode in enumerate(cylinder_errors(0.5, 0.6)):
        e = np.abs(errs[:, j])
        rate = np.polyfit(np.log(sizes), np.log(e), 1)[0]
        assert 1.7 < rate < 2.3, f"mode {mode}: rate {rate:.2f}, errors {e}"
        assert e[-1] < 1e-3


@pytest.mark.parametrize(
    "profile",
    [
        [[R_CYL, 0.0], [R_CYL, H_CYL]],
        [[R_CYL, 0.0], [R_CYL, H_CYL / 2], [R_CYL, H_CYL]],
    ],
    ids=["two-points", "with-midpoint"],
)
def test_revolution_profile_tracing_cylinder(profile):
    """A ``revolution`` meridian tracing the cylinder gives the cylinder's frequencies."""
    for fill in (0.3, 0.8):
        ref, prof = mesh_tank(cylinder(), fill), mesh_tank(revolution(profile), fill)
        for m in (0, 1, 2):
            np.testing.assert_allclose(omega2(prof, m), omega2(ref, m), rtol=1e-9)


def test_closed_cylinder_acoustic_modes():
    """Full closed cylinder, compressible (c = 1500 m/s, no free surface): ω = c √((nπ/H)² +
    (j'_ms/R)²) (Morse & Ingard 1968 §9.2). m = 0: axial mode n = 1; m = 1: the (1, 1) radial
    mode j'_11 = 1.8412 at n = 0."""
    c = 1500.0
    tm = mesh_tank(cylinder(), 1.0, size=0.3)
    w0 = np.sqrt(omega2(tm, 0, 1, sound_speed=c))[0]
    w1 = np.sqrt(omega2(tm, 1, 1, sound_speed=c))[0]
    assert w0 == pytest.approx(c * math.pi / H_CYL, rel=5e-3)
    assert w1 == pytest.approx(c * XI[(1, 1)] / R_CYL, rel=5e-3)


# --------------------------------------------------------------------------- sphere, bowl
def test_half_full_sphere_literature():
    """Half-full sphere (h = R): lowest antisymmetric ω²R/g = 1.560 (Budiansky 1960, 1.56;
    McIver 1989 Table 1, 1.5601). A standard, well-reproduced value; tolerance 1 %."""
    lam = omega2(mesh_tank(sphere(1.0), 0.5), 1, 1)[0] * 1.0 / G
    assert lam == pytest.approx(1.5601, rel=1e-2)


def test_shallow_sphere_pendulum_limit():
    """As the depth → 0, liquid in a spherical bowl of radius R sloshes like a pendulum of length
    R: ω²R/g → 1 (Lamb 1932 §193, long waves in a paraboloidal basin: σ² = 2 g h₀/a², a² = 2 R h₀).
    At h = 0.02 R the O(h/R) dispersion correction is below 1 %."""
    lam = omega2(mesh_tank(sphere(1.0), 0.01), 1, 1)[0] / G
    assert 1.0 < lam < 1.01


def test_sphere_frequency_grows_with_fill():
    """ω²R/g rises monotonically with fill from the pendulum limit 1 through 1.56 (half full)
    and grows large toward a full sphere (Budiansky 1960; McIver 1989, fig. 3)."""
    fills = [0.05, 0.1, 0.25, 0.5, 0.65, 0.8]
    lam = np.array([omega2(mesh_tank(sphere(1.0), f), 1, 1)[0] / G for f in fills])
    assert np.all(np.diff(lam) > 0), lam
    assert lam[0] > 1.0 and lam[-1] > 2.5


@pytest.mark.parametrize("fill", [0.25, 0.5, 0.8])
def test_sphere_refinement(fill):
    """The FE frequency converges: successive changes of ω² under halving the size are small and
    shrink (about 4× per halving for bilinear elements)."""
    lam = [omega2(mesh_tank(sphere(1.0), fill, size=s), 1, 1)[0] for s in (0.1, 0.05, 0.025)]
    d1, d2 = abs(lam[1] - lam[0]), abs(lam[2] - lam[1])
    assert d1 / lam[2] < 5e-3
    assert d2 < 0.5 * d1


@pytest.mark.parametrize("depth", [0.5, 0.8, 0.95])
def test_hemisphere_is_the_lower_half_sphere(depth):
    """A bowl filled to h ≤ R holds exactly the liquid of a sphere filled to the same h: the same
    frequencies of every harmonic (a geometric identity; both meshes trace the same arc, so they
    coincide and the tolerance is round-off)."""
    bowl = mesh_tank(hemisphere(1.0), depth)
    ball = mesh_tank(sphere(1.0), depth / 2)
    for m in (0, 1, 2):
        np.testing.assert_allclose(omega2(bowl, m), omega2(ball, m), rtol=1e-6)


# --------------------------------------------------------------------------- volume, CG
CONE = [[0.0, 0.0], [3.0, 4.0]]
FRUSTUM = [[1.0, 0.0], [2.5, 2.0], [2.5, 4.0]]


@pytest.mark.parametrize(
    "shape, fill",
    [
        (sphere(2.0), 0.2),
        (sphere(2.0), 0.5),
        (sphere(2.0), 0.8),
        (hemisphere(2.0), 0.4),
        (hemisphere(2.0), 1.0),
        (cylinder(), 0.5),
        (cylinder(), 1.0),
        (revolution(CONE), 0.6),
        (revolution(FRUSTUM), 0.7),
    ],
)
def test_mesh_volume_and_cg(shape, fill):
    """2π ∫∫ r dr dz and its z moment over the mesh equal the exact volume and centre of gravity
    of ``shape.properties`` within 0.5 %."""
    vol, zg = mesh_volume(mesh_tank(shape, fill))
    props = shape.properties(fill)
    assert vol == pytest.approx(props.volume, rel=5e-3)
    assert zg == pytest.approx(props.cg[2], rel=5e-3)


def test_nearly_full_sphere_volume():
    """Sphere at fill 0.95: the mesh holds the exact liquid volume and ω²R/g is above its value at
    fill 0.8 (the frequency grows toward a full sphere; Budiansky 1960)."""
    shape = sphere(1.0)
    tm = mesh_tank(shape, 0.95)
    vol, _ = mesh_volume(tm)
    assert vol == pytest.approx(shape.properties(0.95).volume, rel=5e-3)
    assert omega2(tm, 1, 1)[0] > omega2(mesh_tank(shape, 0.8), 1, 1)[0]


# --------------------------------------------------------------------------- matrix identities
SHAPES = {
    "cylinder": (cylinder(), [0.4, 1.0]),
    "sphere": (sphere(2.0), [0.3, 0.7, 1.0]),
    "cone": (revolution(CONE), [0.6, 1.0]),
    "frustum": (revolution(FRUSTUM), [0.7]),
}
CASES = [(k, f) for k, (_, fills) in SHAPES.items() for f in fills]


def _model(name, fill, m, c=INF, coarse=False):
    shape = SHAPES[name][0]
    size = 2 * default_size(shape, fill) if coarse else None
    tm = mesh_tank(shape, fill, size=size)
    return tm, shape, assemble_harmonic(tm, m, RHO, c, G)


@pytest.mark.parametrize("name, fill", CASES)
def test_symmetry_and_definiteness(name, fill):
    """K, M symmetric, M positive semidefinite, K positive definite for m ≥ 1 (axis Dirichlet) and
    with exactly the constant null vector for m = 0."""
    for m in (0, 1, 2):
        _, _, fe = _model(name, fill, m, c=1500.0 if fill == 1.0 else INF, coarse=True)
        K, M = fe.K.toarray(), fe.M.toarray()
        np.testing.assert_allclose(K, K.T, atol=1e-12 * abs(K).max())
        np.testing.assert_allclose(M, M.T, atol=1e-12 * abs(M).max())
        assert np.linalg.eigvalsh(M).min() > -1e-12 * abs(M).max()
        k = np.linalg.eigvalsh(K)
        if m == 0:
            assert abs(k[0]) < 1e-10 * k[-1] < k[1]
            np.testing.assert_allclose(K @ np.ones(fe.n), 0.0, atol=1e-10 * abs(K).max())
        else:
            assert k[0] > 1e-8 * k[-1]


@pytest.mark.parametrize("name, fill", CASES)
def test_rigid_acceleration_identities(name, fill):
    """Consistency of B with K (the discrete form of ∮ ∂p/∂n N dΓ = ∫ ∇p·∇N dΩ, exact for the
    bilinear-representable fields r cos θ and z with 2×2 Gauss on straight-sided quads):

    - a uniform a_x acceleration has the exact pressure p = −ρ a_x x = −ρ a_x r cos θ: K₁ (−ρ r) =
      B₁[:, 0], for any fill (free surface included) and a full tank;
    - a uniform a_z acceleration: p = −ρ a_z z, K₀ (−ρ z) = B₀[:, 2]; and Σ_i B₀[i, 2] = 0 since
      ∮ n_z dΓ = 0 over the closed boundary (no excitation of the constant-pressure mode);
    - harmonics m ≥ 2 carry no rigid forcing: B = 0, L = 0.
    """
    tm, _, f1 = _model(name, fill, 1)
    r, z = tm.mesh.p[0], tm.mesh.p[1]
    scale = RHO * abs(f1.B).max()
    np.testing.assert_allclose(f1.K @ (-RHO * r[f1.dofs]), f1.B[:, 0], atol=1e-10 * scale)
    assert not np.any(f1.B[:, [1, 2, 3, 5]])
    _, _, f0 = _model(name, fill, 0)
    np.testing.assert_allclose(f0.K @ (-RHO * z[f0.dofs]), f0.B[:, 2], atol=1e-10 * scale)
    assert abs(f0.B[:, 2].sum()) < 1e-12 * abs(f0.B[:, 2]).sum()
    assert not np.any(f0.B[:, [0, 1, 3, 4, 5]])
    _, _, f2 = _model(name, fill, 2)
    assert not np.any(f2.B) and not np.any(f2.L)


@pytest.mark.parametrize("name, fill", CASES)
def test_wall_loads_and_free_surface_weights(name, fill):
    """L against closed-form wall integrals (Gauss's theorem on the mesh region Ω, volume V, z_G):

    - m = 0, p = 1: F_z = −(free-surface area); p = ρ g (h − z) (hydrostatic): F_z = −ρ g V
      (the liquid's weight on the tank);
    - m = 1, p = r cos θ = x: F_x = ∮_wall x n_x dΓ = V; M_y = ∮_wall x (z n_x − x n_z) dΓ
      = V z_G + i_T (i_T = π a⁴/4 the free-surface second moment); B₁[:, 0] = −ρ L₁[0] (n_r = 0
      on the free surface); and B₁[:, 4]·r = −ρ ∮ x (z n_x − x n_z) dΓ = −ρ V z_G;
    - fs_weights sum to the free-surface area for m = 0; for m ≥ 1 they are half the m = 0 weights
      (∫ N_i cos² mθ dA) at the off-axis nodes (the axis node carries p_m = 0).
    """
    tm, shape, f0 = _model(name, fill, 0)
    props = shape.properties(fill)
    vol, zg = mesh_volume(tm)
    r, z = tm.mesh.p[0], tm.mesh.p[1]
    h = tm.level
    a = float(tm.mesh.p[0, tm.free_surface_nodes].max()) if len(tm.free_surface) else 0.0
    fs_area, i_t = math.pi * a * a, math.pi * a**4 / 4
    assert a == pytest.approx(math.sqrt(props.fs_area / math.pi), rel=1e-9, abs=1e-12)
    tol = 1e-9 * vol
    assert f0.L[2] @ np.ones(f0.n) == pytest.approx(-fs_area, abs=tol)
    assert f0.L[2] @ (RHO * G * (h - z)) == pytest.approx(-RHO * G * vol, rel=1e-9)
    assert f0.fs_weights.sum() == pytest.approx(fs_area, abs=tol)
    _, _, f1 = _model(name, fill, 1)
    x = r[f1.dofs]
    assert f1.L[0] @ x == pytest.approx(vol, rel=1e-9)
    assert f1.L[4] @ x == pytest.approx(vol * zg + i_t, rel=1e-9)
    assert f1.B[:, 4] @ x == pytest.approx(-RHO * vol * zg, rel=1e-9)
    np.testing.assert_allclose(f1.B[:, 0], -RHO * f1.L[0], atol=1e-12 * RHO * abs(f1.L[0]).max())
    assert not np.any(f1.L[[1, 2, 3, 5]])
    # m = 1: the cos² θ-weighted areas, c_1/c_0 = 1/2 of the m = 0 ones at the kept (off-axis) DOFs
    kept = np.isin(f0.dofs[f0.fs], f1.dofs)
    np.testing.assert_allclose(f1.fs_weights, f0.fs_weights[kept] / 2, rtol=1e-12)


def test_dofs_and_free_surface_bookkeeping():
    """m ≥ 1 drops exactly the axis nodes; ``fs`` indexes ``dofs`` at the free-surface nodes,
    ``fs_xy`` = (r, 0) of them; m = 0 keeps every node."""
    tm = mesh_tank(sphere(2.0), 0.4)
    f0 = assemble_harmonic(tm, 0, RHO, INF, G)
    f1 = assemble_harmonic(tm, 1, RHO, INF, G)
    n = tm.mesh.p.shape[1]
    np.testing.assert_array_equal(f0.dofs, np.arange(n))
    assert f1.n == n - len(tm.axis_nodes)
    assert not np.isin(tm.axis_nodes, f1.dofs).any()
    fsn = tm.free_surface_nodes
    np.testing.assert_array_equal(f0.dofs[f0.fs], fsn)
    np.testing.assert_array_equal(f1.dofs[f1.fs], fsn[tm.mesh.p[0, fsn] > 0])
    np.testing.assert_allclose(f1.fs_xy[:, 0], tm.mesh.p[0, f1.dofs[f1.fs]])
    assert not np.any(f1.fs_xy[:, 1])
    assert f0.harmonic == 0 and f1.harmonic == 1
    with pytest.raises(ValueError):
        assemble_harmonic(tm, -1, RHO, INF, G)


@pytest.mark.parametrize("fill", [0.3, 0.6, 0.9])
def test_right_cone_exact_antisymmetric_mode(make_tank, fill):
    """A cone of 45° semi-apex angle (apex down) filled to depth h: φ = x z is harmonic, has no
    normal derivative on the wall r = z and satisfies the free-surface condition with ω² = g / h
    exactly, at every depth (the axisymmetric analogue of the 90° V-trough; Lamb §258)."""
    from slosh_cli.tank.modes import tank_modes
    from slosh_cli.tank.tank_model import build_tank

    t = make_tank({"type": "revolution", "profile": [[0.0, 0.0], [4.0, 4.0]]}, fill)
    found = tank_modes(build_tank(t), 4)
    w = [m.omega for m in found if m.harmonic == 1][0]
    assert w**2 == pytest.approx(9.81 / (fill * 4.0), rel=2e-3)
