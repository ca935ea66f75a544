"""The condensed modal model (slosh_cli.tank.modal): Schur complement, frequencies vs analytic,
exact interior recovery, the constant mode, static heel."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.sparse as sp

from slosh_cli.tank import modal as md
from slosh_cli.tank import response as rsp
from slosh_cli.tank.modes import tank_modes
from tests.tank.analytic import RHO, G, cyl_modes, tank

W, LX, DEPTH = 1.0, 0.2, 0.5


@pytest.fixture(scope="module")
def rect():
    return tank(dict(type="rectangular", length=LX, width=W, height=1.0), DEPTH, W / 25)


def _dense_schur(fe):
    s = fe.fs
    i = np.setdiff1d(np.arange(fe.n), s)
    K = fe.K.toarray()
    X = np.linalg.solve(K[np.ix_(i, i)], np.column_stack([K[np.ix_(i, s)], fe.B[i]]))
    Kt = K[np.ix_(s, s)] - K[np.ix_(s, i)] @ X[:, : len(s)]
    Bt = fe.B[s] - K[np.ix_(s, i)] @ X[:, len(s) :]
    return Kt, Bt


@pytest.mark.parametrize(
    ("method", "split"), [("trailing", True), ("trailing", False), ("blocks", False)]
)
def test_schur_complement_equals_the_dense_elimination(rect, method, split):
    """K̃ = K_ss − K_si K_ii⁻¹ K_is and B̃ = B_s − K_si K_ii⁻¹ B_i by every method (trailing block
    of one LU of K + σM; the same per symmetry class of the mirror-symmetric box; column blocks
    of K_ii⁻¹) vs dense Gaussian elimination; K̃ 1 = 0 and 1ᵀ B̃ = 0 (the constant mode,
    Σ F = 0)."""
    fe = rect.fe[None]
    s, _ = md._split(fe)
    assert len(md._mirror_permutations(fe, s, rect.mesh.grid[fe.dofs])) == 2  # x and y
    Kt, Bt = md.schur_complement(fe, rect.mesh.grid[fe.dofs], method, split)
    Kd, Bd = _dense_schur(fe)
    assert np.max(np.abs(Kt - Kd)) < 1e-11 * np.max(np.abs(Kd))
    assert np.max(np.abs(Bt - Bd)) < 1e-11 * np.max(np.abs(Bd))
    assert np.max(np.abs(Kt.sum(axis=1))) < 1e-11 * np.max(np.abs(Kd))
    assert np.max(np.abs(Bt.sum(axis=0))) < 1e-11 * np.abs(fe.B).sum()


ASYMMETRIC = dict(type="prismatic", length=1.0, section=[[-0.5, 0.0], [0.5, 0.2], [0.5, 1.0],
                                                       [-0.5, 1.0]])  # fmt: skip


def test_consistency_a_tank_symmetric_in_x_alone_is_split_by_x_alone():
    """A prismatic tank with a sloping bottom (mirror-symmetric in x only): one mirror
    permutation, and the split condensation equals the whole one (K̃, B̃ and the interior of an
    operator C_i, rtol 1e-12): a consistency test of two factorizations of one matrix."""
    model = tank(ASYMMETRIC, 0.5, 0.1)
    fe = model.fe[None]
    grid = model.mesh.grid[fe.dofs]
    s, i = md._split(fe)
    perms = md._mirror_permutations(fe, s, grid)
    assert len(perms) == 1
    xyz = model.mesh.mesh.p.T[fe.dofs]
    np.testing.assert_allclose(xyz[perms[0]], xyz * [-1.0, 1.0, 1.0], atol=1e-12)
    whole, split = md._Trailing(fe, s, i, grid), md._Symmetric(fe, s, i, grid, perms)
    C = sp.random(5, len(i), density=0.05, random_state=2, format="csr")
    pairs = [(whole.Kt, split.Kt), (whole.Bt, split.Bt)]
    pairs += list(zip(whole.interior(C), split.interior(C), strict=True))
    for a, b in pairs:
        assert np.abs(a - b).max() <= 1e-12 * np.abs(a).max()


def test_consistency_the_split_modal_model_is_the_whole_pencils(rect):
    """Consistency test (two solves of one model): the box's modal model, condensed and
    diagonalised by its symmetry classes, against ``eigh`` of the pencil (K̃, M_ss) condensed by
    one factor of the whole: the eigenvalues to 1e-11 of the largest, every mode's residual
    ‖K̃ φ − λ M_ss φ‖ to 1e-9 of ‖K̃ φ‖ + λ‖M_ss φ‖, Φᵀ M_ss Φ = I."""
    import scipy.linalg as sl

    fe = rect.fe[None]
    grid = rect.mesh.grid[fe.dofs]
    mm = md.build_modal(fe, grid)
    Kt, _ = md.schur_complement(fe, grid, "trailing", split=False)
    Mss = fe.M[fe.fs][:, fe.fs].toarray()
    lam = sl.eigh(Kt, Mss, eigvals_only=True)
    lam[np.abs(lam) < md.ZERO_TOL * lam.max()] = 0.0
    np.testing.assert_allclose(mm.omega2, lam, rtol=0, atol=1e-11 * lam.max())
    KP, MP = Kt @ mm.phi, Mss @ mm.phi
    res = np.linalg.norm(KP - MP * mm.omega2, axis=0)
    scale = np.linalg.norm(KP, axis=0) + mm.omega2 * np.linalg.norm(MP, axis=0)
    assert np.all(res[~mm.zero] <= 1e-9 * scale[~mm.zero])
    np.testing.assert_allclose(mm.phi.T @ MP, np.eye(mm.n_modes), atol=1e-10)


@pytest.mark.parametrize("matrix", ["K", "M"])
def test_a_model_whose_matrix_is_not_symmetric_is_condensed_whole(rect, matrix):
    """The box's K or M changed at one free-surface node by 1e-6 (as a mesh that is not quite
    symmetric would): neither mirror permutation leaves it unchanged, none is used."""
    fe = rect.fe[None]
    A = getattr(fe, matrix).tolil(copy=True)
    node = fe.fs[1]
    A[node, node] *= 1 + 1e-6
    bent = dataclasses.replace(fe, **{matrix: A.tocsr()})
    s, _ = md._split(bent)
    assert md._mirror_permutations(bent, s, rect.mesh.grid[fe.dofs]) == []


def test_frequencies_are_the_fe_ones_and_near_the_analytic(rect):
    """All n_s modes; one zero (constant) mode, unexcited; the next ones are the FE eigenvalues of
    the full system (shift-invert Lanczos, slosh_cli.tank.modes) to 1e-9 and the first transverse
    one within 0.5 % of g k tanh(k h), k = π/W."""
    fe = rect.fe[None]
    mm = md.build_modal(fe, rect.mesh.grid[fe.dofs])
    assert mm.n_modes == len(fe.fs)
    assert mm.zero.sum() == 1 and mm.zero[0] and mm.omega2[0] == 0.0
    assert np.all(mm.gamma[0] == 0.0)
    lanczos = np.array([m.omega**2 for m in tank_modes(rect, 5)])
    assert mm.omega2[1:6] == pytest.approx(lanczos, rel=1e-9)
    k = np.pi / W
    assert mm.omega2[1] == pytest.approx(G * k * np.tanh(k * DEPTH), rel=0.005)
    # M-orthonormal shapes
    assert np.allclose(mm.phi.T @ (mm.m_ss @ mm.phi), np.eye(mm.n_modes), atol=1e-9)


def test_projection_recovers_the_interior_exactly(rect):
    """C p = C_η η + C_q q with C = I: the recovered p has p_s = Φ η on the free surface and
    satisfies the massless interior rows K_ii p_i + K_is p_s = B_i q to round-off."""
    fe = rect.fe[None]
    mm = md.build_modal(fe, rect.mesh.grid[fe.dofs], {"p": sp.identity(fe.n, format="csr")})
    rng = np.random.default_rng(3)
    eta = rng.standard_normal(mm.n_modes)
    q = np.array([0.3, -0.2, 0.5, 0.1, -0.05, 0.02])
    p = mm.ops["p"].apply(eta, q)
    interior = np.setdiff1d(np.arange(fe.n), fe.fs)
    F = fe.B @ q
    r = (fe.K @ p - F)[interior]
    assert np.max(np.abs(r)) < 1e-10 * (np.max(np.abs(F)) + np.max(np.abs(fe.K @ p)))
    assert np.allclose(p[fe.fs], mm.phi @ eta, rtol=0, atol=1e-12 * np.max(np.abs(p)))


def test_the_constant_mode_check_can_fail(rect):
    """A load matrix with Σ B ≠ 0 would drive the constant mode: refused."""
    fe = rect.fe[None]
    B = fe.B.copy()
    B[fe.fs[0], 1] += 0.1 * np.abs(B[:, 1]).max()
    with pytest.raises(ValueError, match="constant-pressure mode"):
        md.build_modal(dataclasses.replace(fe, B=B), rect.mesh.grid[fe.dofs])


def test_not_for_compressible_or_full_tanks():
    m = tank(dict(type="rectangular", length=0.4, width=1.0, height=1.0), 0.5, 0.1, c=1500.0)
    assert not md.applicable(m.fe[None])
    with pytest.raises(ValueError, match="incompressible"):
        md.build_modal(m.fe[None])
    full = tank(dict(type="rectangular", length=0.4, width=1.0, height=1.0), 1.0, 0.1)
    assert not md.applicable(full.fe[None])


def _static_loads(model, phi):
    """Held roll φ: per component the modal static amplitudes η = Γ q / λ (η₀ = 0: the volume
    unchanged), then ζ and the wall loads from the projected operators."""
    comps = rsp.components(model)
    post = rsp.postprocessor(model)
    disp = np.array([[0, 0, 0, phi, 0, 0.0]])
    q = rsp.rigid_to_q(disp, 0 * disp, model.position, G)[0]
    zeta = loads = 0.0
    for i, c in enumerate(comps):
        ops = {"fs": post.fs_ops[i], "load": post.load_ops[i]}
        mm = md.build_modal(c.fe, model.mesh.grid[c.fe.dofs], ops)
        qc = c.S @ q
        eta = mm.static_amplitudes(qc)
        zeta = zeta + mm.ops["fs"].apply(eta, qc)
        loads = loads + mm.ops["load"].apply(eta, qc)
    return post, zeta, loads


@pytest.mark.parametrize(
    "geometry",
    [
        dict(type="rectangular", length=2.0, width=1.0, height=1.0),
        dict(type="cylinder", radius=0.5, height=1.0),
    ],
)
def test_static_heel_moment_from_the_modal_model(geometry):
    """Held at roll φ: the free surface is level in the earth frame (ζ = −φ y_tank) and the roll
    moment about the tank-bottom centre is (m g z_G + ρ g i_T) φ within 1 %."""
    m = tank(geometry, 0.6, 0.05, position=(3.0, 1.0, -2.0))
    phi = 0.02
    post, zeta, loads = _static_loads(m, phi)
    y = post.fs_xy[:, 1]
    assert np.max(np.abs(zeta + phi * y)) < 0.01 * phi * np.max(np.abs(y))
    p = m.properties
    expected = (m.mass * G * p.cg[2] + RHO * G * p.i_t) * phi
    assert loads[3] == pytest.approx(expected, rel=0.01)


def test_cylinder_m1_frequencies_vs_bessel():
    """Upright cylinder, harmonic m = 1 (no constant mode, axis DOFs removed): the first two
    condensed frequencies vs ω_n² = g k_n tanh(k_n h), k_n = ξ_n/R (J1′(ξ_n) = 0), within 1 %."""
    R, h = 0.5, 0.5
    m = tank(dict(type="cylinder", radius=R, height=1.0), h, R / 20)
    fe = m.fe[1]
    mm = md.build_modal(fe, m.mesh.grid[fe.dofs])
    assert not mm.zero.any()
    _, _, wn, _ = cyl_modes(R, h, 2)
    assert mm.omega2[:2] == pytest.approx(wn**2, rel=0.01)


@pytest.fixture(scope="module")
def box():
    """A rectangular tank on its structured grid: 11 × 7 free-surface nodes."""
    return tank(dict(type="rectangular", length=1.0, width=0.6, height=0.8), 0.5, 0.1)


def _parity(fe, phi):
    """±1 per mode and axis: the sign of φ·(φ mirrored about x = 0, y = 0) on the free surface."""
    xy = np.asarray(fe.fs_xy)
    out = []
    for ax in (0, 1):
        m = xy.copy()
        m[:, ax] *= -1
        j = np.argmin(((xy[:, None, :] - m[None, :, :]) ** 2).sum(axis=2), axis=0)
        out.append(np.sign(np.einsum("ik,ik->k", phi, phi[j])))
    return np.array(out)


def test_unforced_modes_are_the_ones_linear_theory_leaves_at_rest(box):
    """A rigid motion forces the free surface of a rectangular tank with fields odd in x or y: heave
    none, surge/pitch odd in x, sway/roll odd in y, yaw odd in both (Faltinsen & Timokha 2009,
    *Sloshing*, §5.4). So every mode even in both x and y is left out, every mode kept is odd in
    x or y (the constant one apart), and the lowest of each class — surge (odd, even), sway
    (even, odd), yaw (odd, odd) — is kept. (The 11 × 7 grid has a double mode, one surge and one
    sway mode at one frequency that the eigensolver mixes: :func:`concentrate` separates them.)"""
    fe = box.fe[None]
    post = rsp.postprocessor(box)
    mm = md.concentrate(md.build_modal(fe, box.mesh.grid[fe.dofs], {"load": post.load_ops[0]}), 1.0)
    assert mm.n_modes == 77
    par = _parity(fe, mm.phi)
    assert np.all(np.abs(par) == 1)
    even = (par[0] > 0) & (par[1] > 0)
    keep = md.excited_modes(mm, 1.0)
    assert not np.any(even[keep] & ~mm.zero[keep])
    for cls in ((-1, 1), (1, -1), (-1, -1)):
        first = np.nonzero((par[0] == cls[0]) & (par[1] == cls[1]))[0][0]
        assert first in keep
    drop = np.setdiff1d(np.arange(mm.n_modes), keep)
    assert np.abs(mm.gamma[drop]).max() < 1e-12 * np.abs(mm.gamma).max()
    assert np.abs(mm.ops["load"].eta[:, drop]).max() < 1e-12 * np.abs(mm.ops["load"].eta).max()
    reduced = md.prune(mm, keep)
    assert reduced.n_modes == len(keep) and reduced.unforced == len(drop)
    assert np.array_equal(reduced.ops["load"].eta, mm.ops["load"].eta[:, keep])
    assert md.drop_unforced(mm, 1.0).n_modes == len(keep)
    # an initial amplitude in a mode left out keeps it
    eta0 = np.zeros(mm.n_modes)
    eta0[drop[3]] = 1.0
    assert set(md.excited_modes(mm, 1.0, [eta0])) == set(keep) | {drop[3]}
    p0 = mm.phi[:, drop[3]] * 100.0  # free-surface pressure of that mode [Pa]
    assert md.drop_unforced(mm, 1.0, [p0]).n_modes == reduced.n_modes + 1


def test_sparsify_zeroes_the_forces_symmetry_forbids_and_only_those(box):
    """Entry by entry, the same symmetry classes (Faltinsen & Timokha 2009, §5.4): of the modes
    kept, those odd in x and y are forced by yaw (α_z) alone and load the walls in yaw alone;
    those odd in x and even in y by surge and pitch (a_x, α_y) alone, those even in x and odd in y
    by sway and roll (a_y, α_x) alone; heave forces none. :func:`sparsify` makes exactly these
    zeros exact (the entries it cut were below 1e-12 of the largest) and keeps every other entry
    as it was; the model's static response changes by round-off only."""
    fe = box.fe[None]
    post = rsp.postprocessor(box)
    full = md.build_modal(fe, box.mesh.grid[fe.dofs], {"load": post.load_ops[0]})
    mm = md.prune(md.concentrate(full, 1.0), md.excited_modes(md.concentrate(full, 1.0), 1.0))
    sp_ = md.sparsify(mm, 1.0)
    par = _parity(fe, mm.phi)
    allowed = {(-1, -1): [5], (-1, 1): [0, 4], (1, -1): [1, 3]}
    G, C = sp_.gamma, sp_.ops["load"].eta
    assert not np.any(G[:, 2]), "heave forces no mode"
    seen = set()
    for k in np.nonzero(~mm.zero)[0]:
        cls = (int(par[0, k]), int(par[1, k]))
        cols = allowed[cls]
        seen.add(cls)
        assert set(np.flatnonzero(G[k])) <= set(cols), (k, cls, G[k])
        assert np.flatnonzero(G[k]).size > 0
        assert set(np.flatnonzero(C[:, k])) <= set(cols), (k, cls, C[:, k])
    assert seen == set(allowed)
    cut_g = (G == 0) & (mm.gamma != 0)
    assert np.abs(mm.gamma[cut_g]).max() < 1e-12 * np.abs(mm.gamma).max()
    assert np.array_equal(G[~cut_g], mm.gamma[~cut_g])
    cut_c = (C == 0) & (mm.ops["load"].eta != 0)
    assert np.abs(mm.ops["load"].eta[cut_c]).max() < 1e-12 * np.abs(mm.ops["load"].eta).max()
    assert np.array_equal(C[~cut_c], mm.ops["load"].eta[~cut_c])

    def static(model):
        return np.array([model.phi @ model.static_amplitudes(q) for q in np.eye(6)])

    ref = static(mm)
    assert np.abs(static(sp_) - ref).max() <= 1e-11 * np.abs(ref).max()
    assert not md.drop_unforced(full, 1.0).gamma[:, 2].any()  # the pipeline sparsifies
    # the threshold itself: 1e-10 of the largest (rotational columns scaled by the size, 2 m)
    G = np.zeros_like(mm.gamma)
    G[:4, 0] = [1.0, 2e-10, 5e-11, 1e-7]
    G[4, 5] = 1e-10 / 2.0 * 1.5  # 1.5e-10 of the largest once scaled by L = 2 m: kept
    G[5, 5] = 1e-10 / 2.0 * 0.5  # 0.5e-10: cut
    cut = md.sparsify(dataclasses.replace(mm, gamma=G), 2.0).gamma
    assert cut[:4, 0].tolist() == [1.0, 2e-10, 0.0, 1e-7]
    assert cut[4, 5] == G[4, 5] and cut[5, 5] == 0.0


def test_double_modes_of_a_square_tank_are_rotated_onto_their_force():
    """Square tank: the modes (m, n) and (n, m) share a frequency. For m, n odd yaw forces one
    combination only (the one symmetric under x ↔ y; the other is odd under the swap, as yaw's
    forcing field xy is not): :func:`concentrate` rotates each pair so that one of the two is
    unforced. The rotated model is the same model: frequencies to 1e-12, and the static response to
    each rigid acceleration (Σ_k φ_k Γ_k q / λ_k) to 1e-10."""
    sq = tank(dict(type="rectangular", length=1.0, width=1.0, height=0.8), 0.5, 0.1)
    fe = sq.fe[None]
    mm = md.build_modal(fe, sq.mesh.grid[fe.dofs])
    cm = md.concentrate(mm, 1.0)
    assert cm.omega2 == pytest.approx(mm.omega2, rel=1e-12, abs=1e-12)
    assert len(md.excited_modes(cm, 1.0)) < len(md.excited_modes(mm, 1.0))

    def static(model):
        return np.array([model.phi @ model.static_amplitudes(q) for q in np.eye(6)])

    ref = static(mm)
    assert np.max(np.abs(static(cm) - ref)) < 1e-10 * np.abs(ref).max()


def test_unforced_modes_stay_at_rest_in_the_direct_solution(box):
    """Independent of the modal model's Γ: the direct sparse Newmark solution (every pressure DOF)
    under a prescribed motion in all six DOFs at once, projected on the modes left out, stays at
    round-off of the response in the modes kept."""
    from slosh_cli.kernels.direct_newmark import Newmark

    fe = box.fe[None]
    mm = md.build_modal(fe, box.mesh.grid[fe.dofs])
    keep = md.excited_modes(mm, 1.0)
    drop = np.setdiff1d(np.arange(mm.n_modes), keep)
    dt, n = 0.01, 400
    t = dt * np.arange(n + 1)
    amp = np.array([0.3, -0.2, 0.5, 0.4, -0.3, 0.6])  # m/s², rad/s²
    w = np.array([2.1, 3.3, 4.0, 2.7, 5.1, 3.9])  # rad/s
    q = amp[None, :] * np.sin(w[None, :] * t[:, None])
    nm = Newmark(fe, dt, box.mesh.grid[fe.dofs])
    s = nm.start(fe.B @ q[0], None)
    amps = []
    for k in range(1, n + 1):
        s = nm.step(s, fe.B @ q[k])
        amps.append(mm.amplitudes(s.p[fe.fs]))
    amps = np.abs(np.array(amps))
    assert amps[:, keep].max() > 0
    assert amps[:, drop].max() < 1e-9 * amps[:, keep].max()
