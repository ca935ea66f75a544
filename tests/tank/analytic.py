"""Analytic linear sloshing solutions shared by the tank tests (Faltinsen & Timokha 2009 ch. 5;
derivations in docs/tank_response.md §6 for translations, §11 for rotations and full tanks).

Rectangular tank of width W and depth h swayed along W with the tank-axes acceleration a(t):
odd transverse modes k_n = nπ/W, ω_n² = g k_n tanh(k_n h), c_n = 4 sin(nπ/2)/(W k_n²),

    ü_n + ω_n² u_n = ω_n² c_n a(t),   u_n(0) = u̇_n(0) = 0 (at rest),
    ζ(y, t) = −(1/g) Σ u_n sin(k_n y),
    Q_y(t) = −ρ L [a W h + Σ 2 sin(nπ/2) tanh(k_n h)/k_n (u_n − c_n a)]   (force on the walls).

Upright cylinder of radius R (J1 modes, ξ_n the roots of J1′, k_n = ξ_n/R): c_n = 2R/((ξ_n²−1)
J1(ξ_n)), ζ = −(1/g) Σ u_n J1(k_n r) cos θ, Q_x = −ρ[a π R² h + Σ π R J1(ξ_n) tanh(k_n h)/k_n
(u_n − c_n a)].
"""

from __future__ import annotations

import numpy as np
from scipy.special import ive, j1, jnp_zeros

G = 9.81
RHO = 1000.0


def rect_modes(W, h, count=150):
    n = np.arange(1, 2 * count, 2)
    k = n * np.pi / W
    wn = np.sqrt(G * k * np.tanh(k * h))
    cn = 4 * np.sin(n * np.pi / 2) / (W * k * k)
    return n, k, wn, cn


def u_harmonic_from_rest(wn, cn, a0, w, t):
    """u_n for a(t) = a0 sin(ω t) from rest (transient included)."""
    P = wn**2 * cn * a0 / (wn**2 - w**2)
    return P[:, None] * (np.sin(w * t)[None] - (w / wn)[:, None] * np.sin(wn[:, None] * t[None]))


def rect_sway_analytic(W, h, Lx, a0, w, t, y):
    n, k, wn, cn = rect_modes(W, h)
    u = u_harmonic_from_rest(wn, cn, a0, w, t)
    zeta = -(np.sin(k * y) @ u) / G
    a = a0 * np.sin(w * t)
    Q = (
        -RHO
        * Lx
        * (a * W * h + (2 * np.sin(n * np.pi / 2) * np.tanh(k * h) / k) @ (u - cn[:, None] * a))
    )
    return zeta, Q


def rect_steady(W, h, Lx, a0, w, y):
    """Steady-state amplitudes (coefficients of sin ω t) of ζ(y) and Q_y for a = a0 sin ω t."""
    n, k, wn, cn = rect_modes(W, h)
    P = wn**2 * cn * a0 / (wn**2 - w**2)
    zeta = -(np.sin(k * y) @ P) / G
    Q = -RHO * Lx * (a0 * W * h + (2 * np.sin(n * np.pi / 2) * np.tanh(k * h) / k) @ (P - cn * a0))
    return zeta, Q


def cyl_modes(R, h, count=60):
    """(ξ_n, k_n, ω_n, c_n) of the J1 sloshing modes of an upright cylinder."""
    xi = jnp_zeros(1, count)
    k = xi / R
    wn = np.sqrt(G * k * np.tanh(k * h))
    cn = 2 * R / ((xi**2 - 1) * j1(xi))
    return xi, k, wn, cn


def cyl_analytic(R, h, a0, w, t, r):
    xi, k, wn, cn = cyl_modes(R, h)
    u = u_harmonic_from_rest(wn, cn, a0, w, t)
    zeta = -(j1(k * r) @ u) / G
    a = a0 * np.sin(w * t)
    Q = -RHO * (
        a * np.pi * R * R * h + (np.pi * R * j1(xi) * np.tanh(k * h) / k) @ (u - cn[:, None] * a)
    )
    return zeta, Q, wn[0]


def cyl_steady(R, h, a0, w, r):
    """Steady-state amplitudes (coefficients of sin ω t) of ζ(r, θ = 0) and Q_x for the lateral
    acceleration a = a0 sin ω t along x of an upright cylinder."""
    xi, k, wn, cn = cyl_modes(R, h)
    P = wn**2 * cn * a0 / (wn**2 - w**2)
    zeta = -(j1(k * r) @ P) / G
    Q = -RHO * (a0 * np.pi * R * R * h + (np.pi * R * j1(xi) * np.tanh(k * h) / k) @ (P - cn * a0))
    return zeta, Q


# --------------------------------------------------------------------------- rotations
# Derivations: docs/tank_response.md §11 (the Stokes–Joukowski potential of the rotating
# container plus the natural sloshing modes, Faltinsen & Timokha 2009 ch. 5). Tank axes, origin at
# the centre of the tank bottom; the forcing is a_y = a0 sin ωt (the acceleration of the origin,
# heel term included) and the rotation α = α0 sin ωt about the x axis through the origin.


def _sech(x):
    """1/cosh x without overflow."""
    e = np.exp(-np.abs(x))
    return 2 * e / (1 + e * e)


def _modal(wn, F, w, t):
    """Free-surface pressure coefficients P_n [Pa] of P̈_n + ω_n² P_n = ω_n² F_n sin ωt and the
    forcing f_n = F_n sin ωt: from rest (P = Ṗ = 0 at t = 0, ``t`` an array: n × N histories) or,
    for ``t`` None, the steady-state amplitudes (coefficients of sin ωt)."""
    amp = wn**2 * F / (wn**2 - w**2)
    if t is None:
        return amp, F
    s = np.sin(w * t)[None]
    return amp[:, None] * (s - (w / wn)[:, None] * np.sin(wn[:, None] * t[None])), F[:, None] * s


def rect_roll_psi_moment(W, h, L, count=400):
    """∮_wall (x × n)_x Ψ dΓ [m⁵] of the Stokes–Joukowski potential Ψ of the W × h rectangle
    (Neumann data (x × n)_x on walls and free surface, origin at the bottom centre), over the
    wetted walls only, times the length L: L [W h (W² + h²)/12 + (48/h) Σ_odd tanh(μ_m W/2)/μ_m⁵],
    μ_m = mπ/h (docs/tank_response.md §11.1)."""
    mu = np.arange(1, 2 * count, 2) * np.pi / h
    return L * (W * h * (W * W + h * h) / 12 + (48 / h) * np.sum(np.tanh(mu * W / 2) / mu**5))


def zhukovsky_rect(a, b, count=400):
    """Zhukovsky (Stokes–Joukowski) moment of inertia per unit density and length [m⁴] of the
    liquid filling a closed a × b rectangle, rotating about its centroid (Lamb, *Hydrodynamics*,
    §72): a³b/12 − a b³/4 + (64/b) Σ_odd tanh(μ_m a/2)/μ_m⁵, μ_m = mπ/b (symmetric in a, b;
    docs/tank_response.md §11.4)."""
    mu = np.arange(1, 2 * count, 2) * np.pi / b
    return a**3 * b / 12 - a * b**3 / 4 + (64 / b) * np.sum(np.tanh(mu * a / 2) / mu**5)


def rect_roll(W, h, L, a0, al0, w, t=None, count=400):
    """Rectangular tank (width W along y, depth h, length L along x) under the tank-axes lateral
    acceleration a_y = a0 sin ωt [m/s²] of its origin (heel term g θ_x included) and the roll
    acceleration α_x = al0 sin ωt [rad/s²] about the x axis through the bottom centre:
    (ζ at y = +W/2 [m], base shear F_y [N], overturning moment M_x about the bottom centre [N m]),
    histories from rest (``t``) or steady amplitudes (``t`` None). Odd modes k_n = nπ/W,
    c_n = 4 sin(nπ/2)/(W k_n²), d_n = −c_n (h − 2 tanh(k_n h/2)/k_n) (docs/tank_response.md §11.1):

        P̈_n + ω_n² P_n = ω_n² F_n sin ωt,  F_n = −ρ (c_n a0 + d_n α0),   ζ = Σ P_n sin(k_n y)/(ρ g),
        F_y = −ρ a W h L + ρ α L W h²/2 + Σ Γ_n tanh(k_n h)/k_n (P_n − f_n),
        M_x = ρ a L (W³/12 + W h²/2) − ρ α J_Ψ − Σ Γ_n [h tanh(k_n h)/k_n
              + (2 sech(k_n h) − 1)/k_n²] (P_n − f_n),   Γ_n = 2 L sin(nπ/2),

    J_Ψ = :func:`rect_roll_psi_moment`. Pitch is the same problem along x (W → the length)."""
    n = np.arange(1, 2 * count, 2)
    k = n * np.pi / W
    s = np.sin(n * np.pi / 2)
    wn = np.sqrt(G * k * np.tanh(k * h))
    c = 4 * s / (W * k * k)
    d = -c * (h - 2 * np.tanh(k * h / 2) / k)
    P, f = _modal(wn, -RHO * (c * a0 + d * al0), w, t)
    sw = 1.0 if t is None else np.sin(w * t)
    a, al = a0 * sw, al0 * sw
    gam = 2 * L * s
    zeta = (s @ P) / (RHO * G)
    Fy = -RHO * a * W * h * L + RHO * al * L * W * h * h / 2 + (gam * np.tanh(k * h) / k) @ (P - f)
    lever = gam * (h * np.tanh(k * h) / k + (2 * _sech(k * h) - 1) / k**2)
    Mx = RHO * a * L * (W**3 / 12 + W * h * h / 2) - RHO * al * rect_roll_psi_moment(W, h, L)
    return zeta, Fy, Mx - lever @ (P - f)


def cyl_roll(R, h, a0, al0, w, t=None, count=100):
    """Upright cylinder (radius R, depth h) under a_y = a0 sin ωt and α_x = al0 sin ωt (tank axes,
    about the bottom centre, as :func:`rect_roll`): (ζ at (x, y) = (0, R) [m], F_y [N], M_x [N m]).
    J1 sin θ modes, ξ_n the roots of J1′, k_n = ξ_n/R, c_n = 2R/((ξ_n² − 1) J1(ξ_n)),
    d_n = −c_n (h − 2 tanh(k_n h/2)/k_n), Γ_n = π R J1(ξ_n), and
    J_Ψ = π [h R⁴/4 + R² h³/12 + (24 R/h) Σ_odd I1(μ_m R)/(μ_m⁵ I1′(μ_m R))], μ_m = mπ/h
    (docs/tank_response.md §11.2)."""
    xi = jnp_zeros(1, count)
    k = xi / R
    J = j1(xi)
    wn = np.sqrt(G * k * np.tanh(k * h))
    c = 2 * R / ((xi**2 - 1) * J)
    d = -c * (h - 2 * np.tanh(k * h / 2) / k)
    P, f = _modal(wn, -RHO * (c * a0 + d * al0), w, t)
    sw = 1.0 if t is None else np.sin(w * t)
    a, al = a0 * sw, al0 * sw
    gam = np.pi * R * J
    zeta = (J @ P) / (RHO * G)
    Fy = (
        -RHO * a * np.pi * R * R * h
        + RHO * al * np.pi * R * R * h * h / 2
        + (gam * np.tanh(k * h) / k) @ (P - f)
    )
    mu = np.arange(1, 800, 2) * np.pi / h
    x = mu * R
    i1_over_di1 = ive(1, x) / (0.5 * (ive(0, x) + ive(2, x)))  # I1/I1′, I1′ = (I0 + I2)/2
    j_psi = np.pi * (h * R**4 / 4 + R * R * h**3 / 12 + (24 * R / h) * np.sum(i1_over_di1 / mu**5))
    lever = gam * (h * np.tanh(k * h) / k + (2 * _sech(k * h) - 1) / k**2)
    Mx = RHO * a * np.pi * (R**4 / 4 + R * R * h * h / 2) - RHO * al * j_psi
    return zeta, Fy, Mx - lever @ (P - f)


def rect_yaw(L, W, h, al0, w, t=None, count=120):
    """Rectangular tank (L along x, W along y, depth h) under the yaw acceleration
    α_z = al0 sin ωt [rad/s²] about the vertical axis through the bottom centre (tank axes):
    (ζ at the corner (L/2, W/2) [m], yaw moment M_z on the walls [N m]). Odd–odd modes
    sin(k_i x) sin(l_j y) cosh(κ z)/cosh(κ h), k_i = iπ/L, l_j = jπ/W, κ² = k_i² + l_j²,
    surface coefficients of the yaw Stokes–Joukowski potential
    e_ij = 16 s_i s_j (l_j² − k_i²)/(L W k_i² l_j² κ²) (s_i = sin(iπ/2)), F_ij = −ρ e_ij α0, and

        M_z = −α ρ h I_zz + Σ 4 s_i s_j (1/k_i² − 1/l_j²) tanh(κ h)/κ (P_ij − f_ij),

    I_zz = :func:`zhukovsky_rect` (L, W) (docs/tank_response.md §11.3)."""
    i = np.arange(1, 2 * count, 2)
    I, J = (v.ravel() for v in np.meshgrid(i, i, indexing="ij"))
    k, l = I * np.pi / L, J * np.pi / W
    ss = np.sin(I * np.pi / 2) * np.sin(J * np.pi / 2)
    kap = np.hypot(k, l)
    wn = np.sqrt(G * kap * np.tanh(kap * h))
    e = 16 * ss * (l * l - k * k) / (L * W * k * k * l * l * kap * kap)
    P, f = _modal(wn, -RHO * e * al0, w, t)
    sw = 1.0 if t is None else np.sin(w * t)
    zeta = (ss @ P) / (RHO * G)
    arm = 4 * ss * (1 / k**2 - 1 / l**2) * np.tanh(kap * h) / kap
    Mz = -al0 * sw * RHO * h * zhukovsky_rect(L, W) + arm @ (P - f)
    return zeta, Mz


def yaw_modes(L, W, h, count=2):
    """ω [rad/s] of the lowest odd–odd (i, j) modes of an L × W rectangular tank of depth h."""
    i = np.arange(1, 2 * count, 2)
    I, J = np.meshgrid(i, i, indexing="ij")
    kap = np.hypot(I * np.pi / L, J * np.pi / W).ravel()
    return np.sort(np.sqrt(G * kap * np.tanh(kap * h)))


def rel_peak(num, ref):
    return float(np.max(np.abs(num - ref)) / np.max(np.abs(ref)))


def fit(t, y, w, free):
    """Amplitude and phase [deg] of the ω-component of y(t), least squares with the free
    oscillations at the frequencies ``free`` fitted away (y ≈ A sin(ω t + phase) + …)."""
    cols = [np.sin(w * t), np.cos(w * t)]
    for wf in free:
        cols += [np.sin(wf * t), np.cos(wf * t)]
    coef, *_ = np.linalg.lstsq(np.column_stack(cols), y, rcond=None)
    return np.hypot(coef[0], coef[1]), np.degrees(np.arctan2(coef[1], coef[0]))


def phase_diff(a, b):
    return abs((a - b + 180.0) % 360.0 - 180.0)


def crossing_period(t, y):
    """Mean period from the zero crossings of y(t) (linear interpolation)."""
    s = np.sign(y)
    i = np.nonzero(s[:-1] * s[1:] < 0)[0]
    tc = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    return 2 * np.mean(np.diff(tc))


def tank(geometry, fill, size, grading=2.0, position=(0.0, 0.0, 0.0), c=float("inf")):
    """A built tank model (mesh + FE) of the test liquid (density RHO, sound speed c [m/s])."""
    from slosh_cli.config.schema import Tank
    from slosh_cli.tank.tank_model import build_tank

    cfg = Tank.model_validate(
        dict(
            geometry=geometry,
            fill=fill,
            liquid=dict(density=RHO, sound_speed=c),
            position=list(position),
            mesh=dict(size=size, grading=grading),
        )
    )
    return build_tank(cfg)
