"""Six-DOF kinematics: zyx Euler angles, J(η), body ↔ earth transforms (docs/design.md §3).

Earth frame NED (z down); body frame x forward, y starboard, z down, origin CO.
η = [x, y, z, φ, θ, ψ] (m, rad, NED); ν = [u, v, w, p, q, r] (m/s, rad/s, body axes).

References: Fossen, T. I. (2011) *Handbook of Marine Craft Hydrodynamics and Motion Control*,
Wiley, §2.2: R(Θ) eq. (2.18), T(Θ) eq. (2.28), J(η) eq. (2.40); S(·) the skew matrix (2.10).
All functions broadcast over leading axes.
"""

from __future__ import annotations

import numpy as np


def skew(a) -> np.ndarray:
    """S(a) with S(a) b = a × b (Fossen 2011 eq. 2.10); ``a`` (..., 3) → (..., 3, 3)."""
    a = np.asarray(a, dtype=float)
    z = np.zeros(a.shape[:-1])
    x, y, w = a[..., 0], a[..., 1], a[..., 2]
    return np.stack(
        [np.stack([z, -w, y], -1), np.stack([w, z, -x], -1), np.stack([-y, x, z], -1)], -2
    )


def rigid_body_mass_matrix(mass: float, r_g, I_g) -> np.ndarray:
    """M_RB (6 × 6) about the origin of a body of ``mass`` [kg] with its centre of gravity at
    ``r_g`` [m] and inertia tensor ``I_g`` (3 × 3) [kg m²] about it, in the same axes (Fossen 2011
    eq. 3.44: [[m I, −m S(r_g)], [m S(r_g), I_g − m S(r_g)²]])."""
    S = skew(np.asarray(r_g, dtype=float))
    M = np.zeros((6, 6))
    M[:3, :3] = mass * np.eye(3)
    M[:3, 3:] = -mass * S
    M[3:, :3] = mass * S
    M[3:, 3:] = np.asarray(I_g, dtype=float) - mass * S @ S
    return M


def rotation_matrix(phi, theta, psi) -> np.ndarray:
    """R_b^n(Θ) = R_z(ψ) R_y(θ) R_x(φ) [-] (Fossen 2011 eq. 2.18): body vector → NED vector."""
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    r = np.stack(
        [
            np.stack([cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st], -1),
            np.stack([sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf], -1),
            np.stack([-st, ct * sf, ct * cf], -1),
        ],
        -2,
    )
    return r


def angular_transform(phi, theta) -> np.ndarray:
    """T_Θ(Θ) [-] with Θ̇ = T ω_b (Fossen 2011 eq. 2.28); singular at θ = ±π/2."""
    cf, sf = np.cos(phi), np.sin(phi)
    ct, tt = np.cos(theta), np.tan(theta)
    one, zero = np.ones_like(cf), np.zeros_like(cf)
    return np.stack(
        [
            np.stack([one, sf * tt, cf * tt], -1),
            np.stack([zero, cf, -sf], -1),
            np.stack([zero, sf / ct, cf / ct], -1),
        ],
        -2,
    )


def J(eta) -> np.ndarray:
    """J(η) = blockdiag(R(Θ), T(Θ)) (Fossen 2011 eq. 2.40): η̇ = J(η) ν. ``eta`` (..., 6)."""
    eta = np.asarray(eta, dtype=float)
    out = np.zeros(eta.shape[:-1] + (6, 6))
    out[..., :3, :3] = rotation_matrix(eta[..., 3], eta[..., 4], eta[..., 5])
    out[..., 3:, 3:] = angular_transform(eta[..., 3], eta[..., 4])
    return out


def eta_dot(eta, nu) -> np.ndarray:
    """η̇ = J(η) ν [m/s, rad/s] without forming J (the cheap form the right-hand side uses)."""
    eta = np.asarray(eta, dtype=float)
    nu = np.asarray(nu, dtype=float)
    R = rotation_matrix(eta[..., 3], eta[..., 4], eta[..., 5])
    T = angular_transform(eta[..., 3], eta[..., 4])
    lin = np.einsum("...ij,...j->...i", R, nu[..., :3])
    return np.concatenate([lin, np.einsum("...ij,...j->...i", T, nu[..., 3:])], -1)


def body_to_earth_point(eta, r_b) -> np.ndarray:
    """NED position [m] of a body-fixed point r_b [m] (body axes from CO): p = p_CO + R(Θ) r_b.

    ``eta`` (..., 6), ``r_b`` (..., 3) broadcast (e.g. a tank origin at every time step).
    """
    eta = np.asarray(eta, dtype=float)
    R = rotation_matrix(eta[..., 3], eta[..., 4], eta[..., 5])
    return eta[..., :3] + np.einsum("...ij,...j->...i", R, np.asarray(r_b, dtype=float))


def earth_to_body_point(eta, p_n) -> np.ndarray:
    """Body coordinates [m] (from CO) of a NED point p_n [m]: r_b = R(Θ)ᵀ (p_n − p_CO)."""
    eta = np.asarray(eta, dtype=float)
    R = rotation_matrix(eta[..., 3], eta[..., 4], eta[..., 5])
    d = np.asarray(p_n, dtype=float) - eta[..., :3]
    return np.einsum("...ji,...j->...i", R, d)


def earth_to_body_vector(eta, v_n) -> np.ndarray:
    """A free vector (force, velocity) from NED to body axes: v_b = R(Θ)ᵀ v_n."""
    eta = np.asarray(eta, dtype=float)
    R = rotation_matrix(eta[..., 3], eta[..., 4], eta[..., 5])
    return np.einsum("...ji,...j->...i", R, np.asarray(v_n, dtype=float))


def body_to_earth_vector(eta, v_b) -> np.ndarray:
    """A free vector from body to NED axes: v_n = R(Θ) v_b."""
    eta = np.asarray(eta, dtype=float)
    R = rotation_matrix(eta[..., 3], eta[..., 4], eta[..., 5])
    return np.einsum("...ij,...j->...i", R, np.asarray(v_b, dtype=float))


def point_velocity(nu, r_b) -> np.ndarray:
    """Body-axes velocity [m/s] of a body-fixed point r_b [m]: v + ω × r_b."""
    nu = np.asarray(nu, dtype=float)
    return nu[..., :3] + np.cross(nu[..., 3:], np.asarray(r_b, dtype=float))


def load_about_co(force_b, moment_b, r_b) -> np.ndarray:
    """Generalised load τ [N, N m] about CO in body axes, shape (..., 6), of a force ``force_b``
    [N] and a moment ``moment_b`` [N m] (both body axes) acting at body point ``r_b`` [m]:
    τ = [F, M + r_b × F] (Fossen 2011 §3.1 load transformation H(r)ᵀ).
    """
    f = np.asarray(force_b, dtype=float)
    m = np.asarray(moment_b, dtype=float)
    r = np.asarray(r_b, dtype=float)
    f, m, r = np.broadcast_arrays(f, m, r)
    return np.concatenate([f, m + np.cross(r, f)], -1)
