"""Time integration of the nonlinear multimodal tank model (docs/nonlinear.md §5).

Arrays in, arrays out: the basis (:class:`slosh_cli.tank.nonlinear.basis.BoxModes`) is packed
once into a tuple of arrays (:func:`pack`); every compiled function takes that tuple and the
state s = [β, R] (2N). Each compiled step has its numpy reference beside it, built on the pure
functions of :mod:`slosh_cli.tank.nonlinear.model` (tests/kernels/test_nonlinear_tank.py holds
them equal to rtol 1e-10):

* :func:`derivative` (compiled) / :func:`slosh_cli.tank.nonlinear.model.derivative` — ds/dt;
* :func:`acceleration` / ``model.acceleration`` — β̈ = b + H q and β̇, G, ζ_t;
* :func:`load_split` / ``model.load_split`` — the instantaneous inertia M_I and the explicit
  load L₀ of the coupled step (L = M_I q + L₀, tank axes about the bottom centre, weight in);
* :func:`rk4_step` / :func:`rk4_step_numpy` — one classical Runge–Kutta step under q, ω given
  at t, t + Δt/2, t + Δt (tank-only runs under prescribed motion);
* :func:`advance` / :func:`advance_numpy` — n steps with the loads and the validity measures of
  every step (:data:`MEASURES`).

The model's cost per derivative is one N × N × M product (the matrix B), two N × N solves and
O(N M) surface sums (N modes, M quadrature points).
"""

from __future__ import annotations

import math

import numpy as np

from slosh_cli.tank.nonlinear import model as nm
from slosh_cli.tank.nonlinear.basis import BoxModes, psi_roll, psi_yaw

try:  # numba is a dependency; guarded so that a broken install still imports (numpy loops)
    from numba import njit

    AVAILABLE = True
except ImportError:  # pragma: no cover
    AVAILABLE = False

    def njit(*args, **kwargs):
        def wrap(f):
            return f

        return wrap if not (args and callable(args[0])) else args[0]


#: the validity measures of every step (columns of ``advance``'s ``measures``)
MEASURES = (
    "max_slope",  # max |∇ζ| over the surface grid [–]
    "zeta_max",  # highest surface point relative to the still level [m]
    "zeta_min",  # lowest [m]
    "tail",  # share of the modal energy ∫f²(β² + β̇²/ω²) in the upper third of the modes by κ [–]
    "swirl",  # |β_a β̇_b − β_b β̇_a| / (ω (β_a² + β_b²)) of the first (1,0), (0,1) pair [–]
)


def pack(box: BoxModes) -> tuple:
    """The basis as a tuple of arrays for the compiled functions."""
    n = box.n_modes
    Gx = (box.F * box.w) @ box.x
    Gy = (box.F * box.w) @ box.y
    kappa_order = np.argsort(box.kappa, kind="stable")
    tail = np.zeros(n)
    tail[kappa_order[n - max(1, n // 3) :]] = 1.0
    pair = np.array([-1, -1], dtype=np.int64)
    for j, (pp, qq) in enumerate(((1, 0), (0, 1))):
        hit = np.flatnonzero((box.p == pp) & (box.q == qq))
        if len(hit):
            pair[j] = hit[0]
    scal = np.array(
        [box.g, box.depth, box.rho, box.volume, box.length * box.breadth, box.omega.min()]
    )
    # modes along one axis only: κ_n = (p or q) κ_b, integer multiples of the lowest one's base
    one_axis = bool(np.all(box.q == 0) or np.all(box.p == 0))
    mult = (box.p + box.q).astype(np.int64) if one_axis else np.zeros(n, dtype=np.int64)
    # dissipation (docs/nonlinear.md §12): 2 ζ_i ω_i; the breaking model [on, δ_b² h, onset,
    # full, rate cap / ω]
    rate = 2.0 * box.damping * box.omega if box.damping is not None else np.zeros(n)
    br = box.breaking
    brk = np.zeros(5)
    if br is not None:
        brk[:] = (1.0, br.coefficient**2 * box.depth, br.onset, br.full, nm.BREAKING_RATE_CAP)
    return (
        np.ascontiguousarray(box.kappa),
        np.ascontiguousarray(box.t2),
        np.ascontiguousarray(box.norm),
        np.ascontiguousarray(box.F),
        np.ascontiguousarray(box.Fx),
        np.ascontiguousarray(box.Fy),
        np.ascontiguousarray(box.w),
        np.ascontiguousarray(box.x),
        np.ascontiguousarray(box.y),
        np.ascontiguousarray(box.mu),
        np.ascontiguousarray(box.S_roll),
        np.ascontiguousarray(box.S_pitch),
        np.ascontiguousarray(box.psi_z),
        np.ascontiguousarray(box.J0),
        np.ascontiguousarray(Gx),
        np.ascontiguousarray(Gy),
        tail,
        pair,
        scal,
        mult,
        np.ascontiguousarray(rate),
        brk,
        np.ascontiguousarray(box.omega),
    )


@njit(cache=True, fastmath=False)
def _rates(P, zx, zy, bd, out):
    """The damping rates γ (N) [1/s] of the potential amplitudes, Ṙ = … − γ R
    (:func:`slosh_cli.tank.nonlinear.model.damping_rates`): γ_i = 2ζ_iω_i + min(ν_t κ_i²,
    cap ω_i), ν_t the breaking model's eddy viscosity
    (:func:`slosh_cli.tank.nonlinear.model.eddy_viscosity`); returns ν_t [m²/s]."""
    kappa, F, rate, brk, omega = P[0], P[3], P[20], P[21], P[22]
    n, m = F.shape
    nu_t = 0.0
    if brk[0] > 0.0:
        sl = 0.0
        for j in range(m):
            v = zx[j] * zx[j] + zy[j] * zy[j]
            if v > sl:
                sl = v
        ramp = (math.sqrt(sl) - brk[2]) / (brk[3] - brk[2])
        if ramp > 0.0:
            if ramp > 1.0:
                ramp = 1.0
            zt = 0.0
            for j in range(m):
                acc = 0.0
                for i in range(n):
                    acc += bd[i] * F[i, j]
                if abs(acc) > zt:
                    zt = abs(acc)
            nu_t = ramp * brk[1] * zt
    for i in range(n):
        br = nu_t * kappa[i] * kappa[i]
        if br > brk[4] * omega[i]:
            br = brk[4] * omega[i]
        out[i] = rate[i] + br
    return nu_t


# --------------------------------------------------------------------------- small dense LU
@njit(cache=True, fastmath=False)
def _lu(A, piv):
    """In-place LU with partial pivoting (Doolittle): A → L\\U, piv the row order."""
    n = A.shape[0]
    for i in range(n):
        piv[i] = i
    for k in range(n):
        p = k
        big = abs(A[k, k])
        for i in range(k + 1, n):
            if abs(A[i, k]) > big:
                big = abs(A[i, k])
                p = i
        if p != k:
            for j in range(n):
                t = A[k, j]
                A[k, j] = A[p, j]
                A[p, j] = t
            t2 = piv[k]
            piv[k] = piv[p]
            piv[p] = t2
        d = A[k, k]
        for i in range(k + 1, n):
            A[i, k] /= d
            f = A[i, k]
            if f != 0.0:
                for j in range(k + 1, n):
                    A[i, j] -= f * A[k, j]


@njit(cache=True, fastmath=False)
def _solve(LU, piv, b, out):
    """out = A⁻¹ b for A = P⁻¹ L U (:func:`_lu`)."""
    n = LU.shape[0]
    for i in range(n):
        s = b[piv[i]]
        for j in range(i):
            s -= LU[i, j] * out[j]
        out[i] = s
    for i in range(n - 1, -1, -1):
        s = out[i]
        for j in range(i + 1, n):
            s -= LU[i, j] * out[j]
        out[i] = s / LU[i, i]


@njit(cache=True, fastmath=False)
def _solve_t(LU, piv, b, out):
    """out = A⁻ᵀ b for A = P⁻¹ L U: Uᵀ Lᵀ P out = b."""
    n = LU.shape[0]
    y = np.empty(n)
    for i in range(n):
        s = b[i]
        for j in range(i):
            s -= LU[j, i] * y[j]
        y[i] = s / LU[i, i]
    for i in range(n - 1, -1, -1):
        s = y[i]
        for j in range(i + 1, n):
            s -= LU[j, i] * y[j]
        y[i] = s
    for i in range(n):
        out[piv[i]] = y[i]


# --------------------------------------------------------------------------- surface
@njit(cache=True, fastmath=False)
def _surface(P, s, rot):
    """Surface fields of state s: ζ, ζ_x, ζ_y (M); C, S (N × M) [the vertical factors]; B's LU
    and pivots; u, v, wz (M); Ψ, ∂Ψ/∂z (3 × M) when ``rot``."""
    (kappa, t2, norm, F, Fx, Fy, w, x, y, mu, Sr, Sp, psiz_c, J0, Gx, Gy, tail, pair, scal,
     mult) = P[:20]  # fmt: skip
    n, m = F.shape
    h = scal[1]
    zeta = np.zeros(m)
    zx = np.zeros(m)
    zy = np.zeros(m)
    for i in range(n):
        b = s[i]
        if b != 0.0:
            for j in range(m):
                zeta[j] += b * F[i, j]
                zx[j] += b * Fx[i, j]
                zy[j] += b * Fy[i, j]
    C = np.empty((n, m))
    S = np.empty((n, m))
    mult = P[19]
    if mult[0] > 0:  # κ_n = mult_n κ_b (modes along one axis): powers instead of exponentials
        kb = kappa[0] / mult[0]
        tb = math.exp(-2.0 * kb * h)
        top = 0
        for i in range(n):
            top = max(top, mult[i])
        pe = np.empty(top + 1)
        pf = np.empty(top + 1)
        for j in range(m):
            e1 = math.exp(kb * zeta[j])
            f1 = tb / e1
            pe[0] = 1.0
            pf[0] = 1.0
            for r in range(1, top + 1):
                pe[r] = pe[r - 1] * e1
                pf[r] = pf[r - 1] * f1
            for i in range(n):
                e = pe[mult[i]]
                f = pf[mult[i]]
                den = 1.0 / (1.0 + t2[i])
                C[i, j] = (e + f) * den
                S[i, j] = kappa[i] * (e - f) * den
    else:
        for i in range(n):
            den = 1.0 / (1.0 + t2[i])
            k = kappa[i]
            for j in range(m):
                e = math.exp(k * zeta[j])
                f = t2[i] / e
                C[i, j] = (e + f) * den
                S[i, j] = k * (e - f) * den
    # B_in = Σ_j w_j F_ij F_nj C_nj (one matrix product)
    WF = np.empty((n, m))
    Phi = np.empty((n, m))
    for i in range(n):
        for j in range(m):
            WF[i, j] = w[j] * F[i, j]
            Phi[i, j] = F[i, j] * C[i, j]
    B = np.dot(WF, Phi.T)
    piv = np.empty(n, dtype=np.int64)
    _lu(B, piv)
    u = np.zeros(m)
    v = np.zeros(m)
    wz = np.zeros(m)
    for i in range(n):
        r = s[n + i]
        if r != 0.0:
            for j in range(m):
                u[j] += r * Fx[i, j] * C[i, j]
                v[j] += r * Fy[i, j] * C[i, j]
                wz[j] += r * F[i, j] * S[i, j]
    psi = np.zeros((3, m))
    psz = np.zeros((3, m))
    if rot:
        nt = mu.shape[0]
        th0 = math.pi / h
        for j in range(m):
            z = h + zeta[j]
            th = th0 * z
            c1 = math.cos(th)
            s1 = math.sin(th)
            c2 = c1 * c1 - s1 * s1
            s2 = 2.0 * s1 * c1
            cr = c1
            sr = s1
            ar = 0.0
            br = 0.0
            ap = 0.0
            bp = 0.0
            for t in range(nt):
                ar += Sr[j, t] * cr
                br += Sr[j, t] * mu[t] * sr
                ap += Sp[j, t] * cr
                bp += Sp[j, t] * mu[t] * sr
                cn = cr * c2 - sr * s2
                sr = sr * c2 + cr * s2
                cr = cn
            psi[0, j] = y[j] * (z - h) + ar
            psz[0, j] = y[j] - br
            psi[1, j] = -(x[j] * (z - h) + ap)
            psz[1, j] = -(x[j] - bp)
            psi[2, j] = psiz_c[j]
    return zeta, zx, zy, C, S, B, piv, WF, u, v, wz, psi, psz


@njit(cache=True, fastmath=False)
def _forcing(P, s, zeta, WF, psi, rot):
    """G (N × 6) at the surface (:func:`slosh_cli.tank.nonlinear.model.forcing_matrix`)."""
    (kappa, t2, norm, F, Fx, Fy, w, x, y, mu, Sr, Sp, psiz_c, J0, Gx, Gy, tail, pair, scal,
     mult) = P[:20]  # fmt: skip
    n, m = F.shape
    G = np.zeros((n, 6))
    for i in range(n):
        G[i, 0] = Gx[i]
        G[i, 1] = Gy[i]
        acc = 0.0
        for j in range(m):
            acc += WF[i, j] * zeta[j]
        G[i, 2] = acc
        if rot:
            a3 = 0.0
            a4 = 0.0
            a5 = 0.0
            for j in range(m):
                a3 += WF[i, j] * psi[0, j]
                a4 += WF[i, j] * psi[1, j]
                a5 += WF[i, j] * psi[2, j]
            G[i, 3] = a3
            G[i, 4] = a4
            G[i, 5] = a5
    return G


@njit(cache=True, fastmath=False)
def _flux(F, C, w, zx, zy, u, v, wz, out):
    """(A R)_n = ∫ φ_n (w_z − ζ_x u − ζ_y v) dA."""
    n, m = F.shape
    for i in range(n):
        acc = 0.0
        for j in range(m):
            acc += w[j] * F[i, j] * C[i, j] * (wz[j] - zx[j] * u[j] - zy[j] * v[j])
        out[i] = acc


@njit(cache=True, fastmath=False)
def derivative(P, s, q):
    """ds/dt = [β̇, Ṙ] (:func:`slosh_cli.tank.nonlinear.model.derivative`)."""
    rot = q[3] != 0.0 or q[4] != 0.0 or q[5] != 0.0
    n = P[3].shape[0]
    out = np.empty(2 * n)
    _derivative_at(P, s, q, _surface(P, s, rot), rot, out)
    return out


@njit(cache=True, fastmath=False)
def _derivative_at(P, s, q, surf, rot, out):
    """ds/dt = [β̇, Ṙ] into ``out`` at the surface fields ``surf`` of s (:func:`_surface`)."""
    n = P[3].shape[0]
    m = P[3].shape[1]
    g = P[18][0]
    zeta, zx, zy, C, S, LU, piv, WF, u, v, wz, psi, psz = surf
    F = P[3]
    w = P[6]
    AR = np.empty(n)
    _flux(F, C, w, zx, zy, u, v, wz, AR)
    bd = np.empty(n)
    _solve_t(LU, piv, AR, bd)
    G = _forcing(P, s, zeta, WF, psi, rot)
    rhs = np.empty(n)
    for i in range(n):
        acc = 0.0
        for j in range(m):
            acc += WF[i, j] * (u[j] * u[j] + v[j] * v[j] + wz[j] * wz[j])
        r = -0.5 * acc
        r -= G[i, 0] * q[0] + G[i, 1] * q[1] + G[i, 2] * (q[2] + g)
        if rot:
            r -= G[i, 3] * q[3] + G[i, 4] * q[4] + G[i, 5] * q[5]
        rhs[i] = r
    rd = np.empty(n)
    _solve(LU, piv, rhs, rd)
    gam = np.empty(n)
    _rates(P, zx, zy, bd, gam)
    for i in range(n):
        rd[i] -= gam[i] * s[n + i]
    out[:n] = bd
    out[n:] = rd


@njit(cache=True, fastmath=False)
def kinematic_matrix(P, zx, zy, C, S, WF):
    """A (N × N) of the kinematic equation A R = Bᵀ β̇ at the surface fields of :func:`_surface`:
    A_nk = ∫ φ_n (∂_zφ_k − ∇ζ·∇φ_k)|_s dA = Σ_j w_j F_nj C_nj T_kj,
    T_kj = F_kj S_kj − (ζ_x Fx_kj + ζ_y Fy_kj) C_kj (docs/nonlinear.md §5)."""
    F, Fx, Fy = P[3], P[4], P[5]
    n, m = F.shape
    WP = np.empty((n, m))
    T = np.empty((n, m))
    for i in range(n):
        for j in range(m):
            WP[i, j] = WF[i, j] * C[i, j]
            T[i, j] = F[i, j] * S[i, j] - (zx[j] * Fx[i, j] + zy[j] * Fy[i, j]) * C[i, j]
    return np.dot(WP, T.T)


@njit(cache=True, fastmath=False)
def potential(P, beta, bd):
    """R (N) [m²/s] of the surface β (N) [m] moving at β̇ (N) [m/s]: A(β) R = B(β)ᵀ β̇ (the
    kinematic equation; A_nk = ∫ φ_n (∂_zφ_k − ∇ζ·∇φ_k)|_s dA, (Bᵀβ̇)_n = ∫ φ_n|_s ζ_t dA)."""
    n = beta.shape[0]
    s0 = np.zeros(2 * n)
    s0[:n] = beta
    zeta, zx, zy, C, S, LU, piv, WF, u, v, wz, psi, psz = _surface(P, s0, False)
    A = kinematic_matrix(P, zx, zy, C, S, WF)
    R = np.empty(n)
    _kinematic_solve(P, A, C, WF, bd, R)
    return R


@njit(cache=True, fastmath=False)
def _kinematic_solve(P, A, C, WF, bd, R):
    """R = A⁻¹ Bᵀ β̇ into ``R`` ((Bᵀβ̇)_n = Σ_j w_j F_nj C_nj ζ_t,j, ζ_t = Σ_i β̇_i F_i); A kept."""
    F = P[3]
    n, m = F.shape
    zt = np.zeros(m)
    for i in range(n):
        for j in range(m):
            zt[j] += bd[i] * F[i, j]
    rhs = np.empty(n)
    for i in range(n):
        acc = 0.0
        for j in range(m):
            acc += WF[i, j] * C[i, j] * zt[j]
        rhs[i] = acc
    AL = A.copy()
    pv = np.empty(n, dtype=np.int64)
    _lu(AL, pv)
    _solve(AL, pv, rhs, R)


@njit(cache=True, fastmath=False)
def acceleration(P, s):
    """(b, H, β̇, G, ζ_t, ∂Ψ/∂z, ζ, ζ_x, ζ_y): β̈ = b + H q
    (:func:`slosh_cli.tank.nonlinear.model.acceleration`)."""
    surf = _surface(P, s, True)
    return acceleration_at(P, s, surf, kinematic_matrix(P, surf[1], surf[2], surf[3], surf[4],
                                                        surf[7]))  # fmt: skip


@njit(cache=True, fastmath=False)
def acceleration_at(P, s, surf, A):
    """:func:`acceleration` at the surface fields ``surf`` of s (:func:`_surface`, rotations
    on) and its kinematic matrix A (:func:`kinematic_matrix`): A applied to the seven columns
    B⁻¹[d₀, −G] (N² each instead of the surface sums' 4 N M)."""
    F = P[3]
    w = P[6]
    g = P[18][0]
    n, m = F.shape
    zeta, zx, zy, C, S, LU, piv, WF, u, v, wz, psi, psz = surf
    AR = np.empty(n)
    for i in range(n):  # (A R)_n = ∫ φ_n (w_z − ζ_x u − ζ_y v) dA (:func:`_flux`)
        acc = 0.0
        for k in range(n):
            acc += A[i, k] * s[n + k]
        AR[i] = acc
    bd = np.empty(n)
    _solve_t(LU, piv, AR, bd)
    zt = np.zeros(m)
    for i in range(n):
        for j in range(m):
            zt[j] += bd[i] * F[i, j]
    G = _forcing(P, s, zeta, WF, psi, True)
    cols = np.empty((7, n))  # B⁻¹ [d0, −G]
    rhs = np.empty(n)
    tmp = np.empty(n)
    for i in range(n):
        acc = 0.0
        for j in range(m):
            acc += WF[i, j] * (u[j] * u[j] + v[j] * v[j] + wz[j] * wz[j])
        rhs[i] = -0.5 * acc - G[i, 2] * g
    _solve(LU, piv, rhs, tmp)
    gam = np.empty(n)
    _rates(P, zx, zy, bd, gam)
    for i in range(n):
        tmp[i] -= gam[i] * s[n + i]  # Ṙ = B⁻¹ d0 − γ R
    cols[0] = tmp
    for k in range(6):
        for i in range(n):
            rhs[i] = -G[i, k]
        _solve(LU, piv, rhs, tmp)
        cols[k + 1] = tmp
    # A applied to each column; the first also gets Ȧ R − Ḃᵀ β̇
    sol = np.empty((7, n))
    for k in range(7):
        for i in range(n):
            acc = 0.0
            for jj in range(n):
                acc += A[i, jj] * cols[k, jj]
            if k == 0:
                ad = 0.0
                for j in range(m):
                    wt = w[j] * zt[j]
                    ad += wt * (
                        P[4][i, j] * C[i, j] * u[j]
                        + P[5][i, j] * C[i, j] * v[j]
                        + F[i, j] * S[i, j] * (wz[j] - zt[j])
                    )
                acc += ad
            rhs[i] = acc
        _solve_t(LU, piv, rhs, tmp)
        sol[k] = tmp
    b = sol[0].copy()
    H = np.empty((n, 6))
    for k in range(6):
        for i in range(n):
            H[i, k] = sol[k + 1, i]
    return b, H, bd, G, zt, psz, zeta, zx, zy


@njit(cache=True, fastmath=False)
def _cross(a, b):
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


@njit(cache=True, fastmath=False)
def _split(P, s, omega, b, H, bd, G, zt, psz):
    """(M_I, L₀) from an :func:`acceleration` result (:func:`load_split`)."""
    F = P[3]
    w = P[6]
    J0 = P[13]
    scal = P[18]
    g, h, rho, V, area = scal[0], scal[1], scal[2], scal[3], scal[4]
    n, m = F.shape
    x = P[7]
    y = P[8]
    zeta = np.zeros(m)
    for i in range(n):
        for j in range(m):
            zeta[j] += s[i] * F[i, j]
    S1 = np.zeros(3)
    z2 = 0.0
    zt2 = 0.0
    for j in range(m):
        S1[0] += w[j] * x[j] * zeta[j]
        S1[1] += w[j] * y[j] * zeta[j]
        z2 += w[j] * zeta[j] * zeta[j]
        zt2 += w[j] * zt[j] * zt[j]
    S1[2] = 0.5 * h * h * area + 0.5 * z2
    I = np.zeros((6, 6))
    for i in range(3):
        I[i, i] = V
        for j in range(3):
            I[3 + i, 3 + j] = J0[i, j]
    I[0, 4] = S1[2]
    I[0, 5] = -S1[1]
    I[1, 3] = -S1[2]
    I[1, 5] = S1[0]
    I[2, 3] = S1[1]
    I[2, 4] = -S1[0]
    for i in range(3):
        for j in range(3):
            I[3 + j, i] = I[i, 3 + j]
    MI = np.empty((6, 6))
    for a in range(6):
        for c in range(6):
            acc = I[a, c]
            for i in range(n):
                acc += G[i, a] * H[i, c]
            MI[a, c] = -rho * acc
    Sd = np.zeros(3)
    Pd = np.zeros(3)
    S2 = np.zeros(3)
    P2 = np.zeros(3)
    for i in range(n):
        for k in range(3):
            Sd[k] += G[i, k] * bd[i]
            Pd[k] += G[i, 3 + k] * bd[i]
            S2[k] += G[i, k] * b[i]
            P2[k] += G[i, 3 + k] * b[i]
    S2[2] += zt2
    for k in range(3):
        acc = 0.0
        for j in range(m):
            acc += psz[k, j] * w[j] * zt[j] * zt[j]
        P2[k] += acc
    Qt = np.array([0.0, 0.0, g])
    wS = _cross(omega, S1)
    Fv = V * Qt + S2 + _cross(omega, wS) + 2.0 * _cross(omega, Sd)
    J0w = J0 @ omega
    Mv = _cross(S1, Qt) + P2 + _cross(omega, J0w) + _cross(omega, Pd)
    L0 = np.empty(6)
    for k in range(3):
        L0[k] = -rho * Fv[k]
        L0[3 + k] = -rho * Mv[k]
    return MI, L0


@njit(cache=True, fastmath=False)
def load_split(P, s, omega):
    """(M_I (6 × 6), L₀ (6)): the load of the liquid on the tank L = M_I q + L₀, tank axes about
    the bottom centre, weight included (:func:`slosh_cli.tank.nonlinear.model.load_split`)."""
    b, H, bd, G, zt, psz, zeta, zx, zy = acceleration(P, s)
    return _split(P, s, omega, b, H, bd, G, zt, psz)


@njit(cache=True, fastmath=False)
def _measures(P, s, bd, zeta, zx, zy, out):
    norm = P[2]
    tail = P[16]
    pair = P[17]
    wmin = P[18][5]
    n = norm.shape[0]
    m = zeta.shape[0]
    sl = 0.0
    zmax = -1e300
    zmin = 1e300
    for j in range(m):
        v = zx[j] * zx[j] + zy[j] * zy[j]
        if v > sl:
            sl = v
        if zeta[j] > zmax:
            zmax = zeta[j]
        if zeta[j] < zmin:
            zmin = zeta[j]
    tot = 0.0
    top = 0.0
    om = P[22]
    for i in range(n):
        r = bd[i] / om[i]
        e = norm[i] * (s[i] * s[i] + r * r)  # the mode's energy, not only its surface's
        tot += e
        top += tail[i] * e
    out[0] = math.sqrt(sl)
    out[1] = zmax
    out[2] = zmin
    out[3] = top / tot if tot > 0.0 else 0.0
    out[4] = 0.0
    if pair[0] >= 0 and pair[1] >= 0:
        a = s[pair[0]]
        c = s[pair[1]]
        den = wmin * (a * a + c * c)
        if den > 0.0:
            out[4] = abs(a * bd[pair[1]] - c * bd[pair[0]]) / den


@njit(cache=True, fastmath=False)
def rk4_step(P, s, dt, q0, qh, q1):
    """One classical RK4 step of Δt [s] from s under q at t, t + Δt/2, t + Δt (6 each)."""
    k1 = derivative(P, s, q0)
    k2 = derivative(P, s + 0.5 * dt * k1, qh)
    k3 = derivative(P, s + 0.5 * dt * k2, qh)
    k4 = derivative(P, s + dt * k3, q1)
    return s + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


@njit(cache=True, fastmath=False)
def advance(P, s0, dt, Q, W, with_loads):
    """n = (len(Q) − 1)/2 RK4 steps of Δt [s] from s0 under the rigid accelerations Q
    ((2n + 1) × 6, tank axes, the linear model's q at t₀ + k Δt/2) and angular velocities W
    ((2n + 1) × 3) [rad/s]. Returns (states (n + 1) × 2N, loads (n + 1) × 6 [load on the tank,
    weight in; zeros unless ``with_loads``], measures (n + 1) × len(MEASURES))."""
    n_steps = (Q.shape[0] - 1) // 2
    N2 = s0.shape[0]
    states = np.empty((n_steps + 1, N2))
    loads = np.zeros((n_steps + 1, 6))
    meas = np.zeros((n_steps + 1, 5))
    s = s0.copy()
    n = N2 // 2
    F = P[3]
    m = F.shape[1]
    zeta = np.empty(m)
    zx = np.empty(m)
    zy = np.empty(m)
    for k in range(n_steps + 1):
        states[k] = s
        k1 = derivative(P, s, Q[2 * k])
        for j in range(m):
            zeta[j] = 0.0
            zx[j] = 0.0
            zy[j] = 0.0
        for i in range(n):
            for j in range(m):
                zeta[j] += s[i] * F[i, j]
                zx[j] += s[i] * P[4][i, j]
                zy[j] += s[i] * P[5][i, j]
        _measures(P, s, k1[:n], zeta, zx, zy, meas[k])
        if with_loads:
            b, H, bd, G, zt, psz, _z, _zx, _zy = acceleration(P, s)
            MI, L0 = _split(P, s, W[2 * k], b, H, bd, G, zt, psz)
            loads[k] = MI @ Q[2 * k] + L0
        if not np.isfinite(s).all():
            return states[: k + 1], loads[: k + 1], meas[: k + 1]
        if k < n_steps:
            dt_ = dt
            k2 = derivative(P, s + 0.5 * dt_ * k1, Q[2 * k + 1])
            k3 = derivative(P, s + 0.5 * dt_ * k2, Q[2 * k + 1])
            k4 = derivative(P, s + dt_ * k3, Q[2 * k + 2])
            s = s + (dt_ / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return states, loads, meas


# --------------------------------------------------------------------------- numpy references
def rk4_step_numpy(box: BoxModes, s, dt, q0, qh, q1) -> np.ndarray:
    """One RK4 step (numpy reference of the compiled step)."""
    k1 = nm.derivative(box, s, q0)
    k2 = nm.derivative(box, s + 0.5 * dt * k1, qh)
    k3 = nm.derivative(box, s + 0.5 * dt * k2, qh)
    k4 = nm.derivative(box, s + dt * k3, q1)
    return s + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def measures_numpy(box: BoxModes, s) -> np.ndarray:
    """The validity measures (:data:`MEASURES`) of state s (numpy reference)."""
    P = pack(box)
    n = box.n_modes
    beta = s[:n]
    zeta, zx, zy = beta @ box.F, beta @ box.Fx, beta @ box.Fy
    bd = nm.acceleration(box, s).beta_dot
    e = box.norm * (beta**2 + (bd / box.omega) ** 2)
    tail = e[P[16] > 0].sum() / e.sum() if e.sum() > 0 else 0.0
    sw = 0.0
    a_i, b_i = P[17]
    if a_i >= 0 and b_i >= 0:
        a, c = beta[a_i], beta[b_i]
        den = box.omega.min() * (a * a + c * c)
        sw = abs(a * bd[b_i] - c * bd[a_i]) / den if den > 0 else 0.0
    return np.array([np.sqrt(np.max(zx**2 + zy**2)), zeta.max(), zeta.min(), tail, sw])


def advance_numpy(box: BoxModes, s0, dt, Q, W, with_loads=True):
    """Numpy reference of :func:`advance`."""
    n_steps = (len(Q) - 1) // 2
    states = [np.array(s0, float)]
    s = states[0]
    for k in range(1, n_steps + 1):
        s = rk4_step_numpy(box, s, dt, Q[2 * k - 2], Q[2 * k - 1], Q[2 * k])
        states.append(s)
    states = np.array(states)
    loads = np.zeros((n_steps + 1, 6))
    if with_loads:
        for k in range(n_steps + 1):
            loads[k] = nm.loads(box, states[k], Q[2 * k], W[2 * k])
    meas = np.array([measures_numpy(box, st) for st in states])
    return states, loads, meas


def simulate(box: BoxModes, s0, dt: float, Q, W=None, with_loads=True, compiled=True):
    """Integrate the model (:func:`advance` or :func:`advance_numpy`) from s0 under Q
    ((2n + 1) × 6) and W ((2n + 1) × 3, zeros by default)."""
    Q = np.ascontiguousarray(np.atleast_2d(np.asarray(Q, float)))
    if W is None:
        W = np.zeros((len(Q), 3))
    W = np.ascontiguousarray(np.asarray(W, float))
    if len(Q) % 2 != 1 or len(W) != len(Q):
        raise ValueError("Q and W need 2n + 1 rows (t₀ + k Δt/2)")
    if compiled:
        return advance(pack(box), np.asarray(s0, float), float(dt), Q, W, bool(with_loads))
    return advance_numpy(box, s0, dt, Q, W, with_loads)


# --------------------------------------------------------------------------- outputs
def pressure_points(box: BoxModes, xyz) -> tuple:
    """The fixed tables of the pressure points ``xyz`` (n × 3) [m, tank axes] for
    :func:`pressure_rows`: (f, f_x, f_y (N × n), the vertical factors C, S (N × n) at the
    points' depths, the Stokes–Joukowski potentials Ψ (3 × n) [m²], xyz)."""
    xyz = np.ascontiguousarray(np.asarray(xyz, float).reshape(-1, 3))
    x, y, z = xyz.T
    f, fx, fy = nm.shapes(box, x, y)
    e = np.exp(box.kappa[:, None] * (z[None] - box.depth))
    t = box.t2[:, None] * np.exp(-box.kappa[:, None] * (z[None] - box.depth))
    den = 1.0 + box.t2[:, None]
    psi = np.vstack([psi_roll(y, z, box.breadth, box.depth)[0],
                     -psi_roll(x, z, box.length, box.depth)[0],
                     psi_yaw(x, y, box.length, box.breadth)[0]])  # fmt: skip
    c = np.ascontiguousarray
    return (c(f), c(fx), c(fy), c((e + t) / den), c(box.kappa[:, None] * (e - t) / den), c(psi),
            xyz)  # fmt: skip


@njit(cache=True, fastmath=False)
def pressure_rows(P, states, q, pts, out):
    """The dynamic pressure (rows × points) [Pa] over the upright hydrostatic ρ g (h − z) into
    ``out``, at the points of ``pts`` (:func:`pressure_points`), of the rows of states
    [β, R] (rows × 2N) and rigid accelerations ``q`` (rows × 6, tank axes): Ṙ from the dynamic
    equation (:func:`derivative`), then Bernoulli's equation in the tank frame with the
    constant that zeroes the mean surface pressure, dry above the surface
    (:func:`slosh_cli.tank.nonlinear.model.pressure`, its numpy reference)."""
    ds = np.empty(states.shape[1])
    for k in range(states.shape[0]):
        s = states[k]
        _pressure_row(P, s, q[k], _surface(P, s, True), pts, ds, out[k])


@njit(cache=True, fastmath=False)
def pressure_rows_of_rates(P, beta, beta_dot, q, pts, R_out, out):
    """:func:`pressure_rows` of the rows of amplitudes ``beta`` and rates ``beta_dot``
    (rows × N; the coupled step's states): R from the kinematic equation (:func:`potential`,
    into ``R_out``) at the same surface fields, one surface per row."""
    F, Fx, Fy = P[3], P[4], P[5]
    n, m = F.shape
    s = np.zeros(2 * n)
    ds = np.empty(2 * n)
    R = np.empty(n)
    for k in range(beta.shape[0]):
        s[:n] = beta[k]
        s[n:] = 0.0
        surf = _surface(P, s, True)
        zeta, zx, zy, C, S, LU, piv, WF, u, v, wz, psi, psz = surf
        _kinematic_solve(P, kinematic_matrix(P, zx, zy, C, S, WF), C, WF, beta_dot[k], R)
        s[n:] = R
        R_out[k] = R
        for j in range(m):  # the surface velocities of R (those of _surface)
            uu = 0.0
            vv = 0.0
            ww = 0.0
            for i in range(n):
                uu += R[i] * Fx[i, j] * C[i, j]
                vv += R[i] * Fy[i, j] * C[i, j]
                ww += R[i] * F[i, j] * S[i, j]
            u[j] = uu
            v[j] = vv
            wz[j] = ww
        _pressure_row(P, s, q[k], surf, pts, ds, out[k])


@njit(cache=True, fastmath=False)
def _pressure_row(P, s, qk, surf, pts, ds, out):
    """One row of :func:`pressure_rows` at the surface fields ``surf`` of s into ``out``
    (``ds``: work, 2N)."""
    f, fx, fy, Cp, Sp, psip, xyz = pts
    F, w, x, y = P[3], P[6], P[7], P[8]
    g, h, rho = P[18][0], P[18][1], P[18][2]
    n, m = P[3].shape
    zeta, zx, zy, C, S, LU, piv, WF, u, v, wz, psi, psz = surf
    R = s[n:]
    _derivative_at(P, s, qk, surf, True, ds)
    qz = qk[2] + g
    acc = 0.0
    wsum = 0.0
    for j in range(m):
        pt = 0.0
        for i in range(n):
            pt += ds[n + i] * F[i, j] * C[i, j]
        b = (-pt - (qk[3] * psi[0, j] + qk[4] * psi[1, j] + qk[5] * psi[2, j])
             - 0.5 * (u[j] * u[j] + v[j] * v[j] + wz[j] * wz[j])
             - (qk[0] * x[j] + qk[1] * y[j] + qz * (h + zeta[j])))  # fmt: skip
        acc += w[j] * b
        wsum += w[j]
    c = -acc / wsum
    for p in range(xyz.shape[0]):
        pt = 0.0
        gx = 0.0
        gy = 0.0
        gz = 0.0
        el = 0.0
        for i in range(n):
            pt += ds[n + i] * f[i, p] * Cp[i, p]
            gx += R[i] * fx[i, p] * Cp[i, p]
            gy += R[i] * fy[i, p] * Cp[i, p]
            gz += R[i] * f[i, p] * Sp[i, p]
            el += s[i] * f[i, p]
        zp = xyz[p, 2]
        total = 0.0
        if zp <= h + el:
            b = (-pt - (qk[3] * psip[0, p] + qk[4] * psip[1, p] + qk[5] * psip[2, p])
                 - 0.5 * (gx * gx + gy * gy + gz * gz)
                 - (qk[0] * xyz[p, 0] + qk[1] * xyz[p, 1] + qz * zp))  # fmt: skip
            total = rho * (b + c)
        out[p] = total - rho * g * (h - zp)
