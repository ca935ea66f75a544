"""Dynamic positioning: set-point (reference) model, passive nonlinear wave-filtering observer and
nonlinear PID with anti-windup (docs/design.md §5; docs/thrusters_dp.md). 3 DOF: surge, sway, yaw;
η = [x, y, ψ] NED (m, m, rad), ν = [u, v, r] body (m/s, m/s, rad/s), τ = [X, Y, N] body about CO.

References
----------
* Fossen, T. I. (2011), *Handbook of Marine Craft Hydrodynamics and Motion Control*, Wiley:
  §11.4 (passive nonlinear observer), §12.1.1 (third-order reference model), §12.3 (nonlinear
  PID, pole placement on M ν̇ + D ν = τ).
* Fossen, T. I., Strand, J. P. (1999), Passive nonlinear observer design for ships using Lyapunov
  methods: full-scale experiments with a supply vessel, Automatica 35(1), 3–16.
* Sørensen, A. J. (2005), Structural issues in the design and operation of marine control
  systems, Annu. Rev. Control 29, 125–149.

Pole placement. With M, D the 3 × 3 LF mass (incl. added mass) and linear damping, and per-axis
natural frequency ω_n and damping ratio ζ (Ω = diag ω_n, Z = diag ζ):

    K_p = M Ω²,   K_d = 2 M Z Ω − D,   K_i = M Ω³ / 10   (K_i = K_p ω_n / 10)

so that M s³ + (D + K_d) s² + K_p s + K_i = M (s³ + 2ζω_n s² + ω_n² s + ω_n³/10) — the same
characteristic polynomial in every axis, decoupled. The case gives the closed-loop bandwidth ω_b,
converted with the second-order relation ω_b = ω_n √(1 − 2ζ² + √(4ζ⁴ − 4ζ² + 2)) (Fossen 2011
§12.3).
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass, field

import numpy as np

DOF3 = [0, 1, 5]


def wrap(a):
    """Angle(s) wrapped to [−π, π)."""
    return np.mod(np.asarray(a, float) + math.pi, 2 * math.pi) - math.pi


def rot(psi: float) -> np.ndarray:
    """R(ψ) 3 × 3 (NED ← body, horizontal plane plus yaw)."""
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def natural_from_bandwidth(omega_b, zeta) -> np.ndarray:
    """ω_n [rad/s] from the closed-loop bandwidth ω_b [rad/s] and damping ratio ζ (second order,
    Fossen 2011 §12.3)."""
    z = np.asarray(zeta, float)
    f = np.sqrt(1 - 2 * z**2 + np.sqrt(4 * z**4 - 4 * z**2 + 2))
    return np.asarray(omega_b, float) / f


def mass_damping_3dof(p, low_frequency: bool = False):
    """3-DOF (surge, sway, yaw) LF inertia M and linear damping D of
    :class:`slosh_cli.vessel.dynamics.VesselParams` — M_RB + A_c and B_c + B_v + D_L as the model
    uses them; ``low_frequency``: added mass and damping of the database at its lowest frequency
    (the ω → 0 limit) instead."""
    ix = np.ix_(DOF3, DOF3)
    if low_frequency and p.db is not None:
        a = np.asarray(p.db.added_mass[0])
        b = np.asarray(p.db.radiation_damping[0]) + p.B_v + p.D_L
        return (p.M_RB + a)[ix], b[ix]
    return (p.M_RB + p.A_c)[ix], (p.B_c + p.B_v + p.D_L)[ix]


@dataclass
class Gains:
    """PID gain matrices (3 × 3, SI) and the design ω_n, ζ (3,)."""

    Kp: np.ndarray
    Kd: np.ndarray
    Ki: np.ndarray
    omega_n: np.ndarray
    zeta: np.ndarray


def design_gains(M, D, bandwidth, zeta, integral_ratio: float = 0.1) -> Gains:
    """Pole-placement PID gains (module docstring). ``bandwidth`` (3,) ω_b [rad/s], ``zeta`` (3,)
    or scalar; ``integral_ratio`` = K_i / (K_p ω_n) (0 disables integral action)."""
    z = np.broadcast_to(np.asarray(zeta, float), (3,)).copy()
    wn = natural_from_bandwidth(np.broadcast_to(np.asarray(bandwidth, float), (3,)), z)
    M = np.asarray(M, float)
    D = np.asarray(D, float)
    Kp = M @ np.diag(wn**2)
    Kd = 2 * M @ np.diag(z * wn) - D
    Ki = M @ np.diag(integral_ratio * wn**3)
    return Gains(Kp, Kd, Ki, wn, z)


# --------------------------------------------------------------------------- reference model
class ReferenceModel:
    """Third-order set-point filter per axis (Fossen 2011 §12.1.1): a first-order low-pass in
    cascade with a mass–damper–spring,

        η_d⁽³⁾ + (2ζ_r + 1) ω_r η̈_d + (2ζ_r + 1) ω_r² η̇_d + ω_r³ η_d = ω_r³ r,

    discretised exactly (zero-order hold on r, matrix exponential). The heading set-point is
    unwrapped to the nearest equivalent of η_d. ``omega`` (3,) ω_r [rad/s], ``zeta`` (3,).
    One step is one 9 × 12 matrix–vector product on [η_d, η̇_d, η̈_d per axis; r]."""

    def __init__(self, omega, zeta, dt: float, eta0):
        from scipy.linalg import expm

        w = np.broadcast_to(np.asarray(omega, float), (3,))
        z = np.broadcast_to(np.asarray(zeta, float), (3,))
        self.phi = np.empty((3, 3, 3))
        self.gam = np.empty((3, 3))
        W = np.zeros((9, 12))
        for i in range(3):
            a = (2 * z[i] + 1) * w[i]
            A = np.array([[0, 1, 0], [0, 0, 1], [-(w[i] ** 3), -a * w[i], -a]], float)
            Bm = np.array([0, 0, w[i] ** 3], float)
            E = expm(np.block([[A, Bm[:, None]], [np.zeros((1, 4))]]) * dt)
            self.phi[i], self.gam[i] = E[:3, :3], E[:3, 3]
            W[3 * i : 3 * i + 3, 3 * i : 3 * i + 3] = self.phi[i]
            W[3 * i : 3 * i + 3, 9 + i] = self.gam[i]
        self._W = W
        self._xr = np.zeros(12)  # [x (3 × 3 row-major), r]
        self._xr[0:9:3] = eta0

    @property
    def x(self) -> np.ndarray:
        """State (3 × 3, a view): rows the axes, columns η_d, η̇_d, η̈_d [m, rad; /s; /s²] NED."""
        return self._xr[:9].reshape(3, 3)

    def step(self, r) -> None:
        xr = self._xr
        psi_d = float(xr[6])
        r2 = float(r[2])
        xr[9], xr[10] = r[0], r[1]
        xr[11] = psi_d + ((r2 - psi_d + math.pi) % (2 * math.pi) - math.pi)
        xr[:9] = self._W @ xr

    @property
    def eta(self):
        return self.x[:, 0]

    @property
    def eta_dot(self):
        return self.x[:, 1]

    @property
    def eta_ddot(self):
        return self.x[:, 2]


class StepSetpoint:
    """No reference model: η_d jumps to the set-point (η̇_d = η̈_d = 0)."""

    def __init__(self, eta0):
        self.x = np.zeros((3, 3))
        self.x[:, 0] = eta0

    def step(self, r) -> None:
        self.x[:, 0] = r

    eta = ReferenceModel.eta
    eta_dot = ReferenceModel.eta_dot
    eta_ddot = ReferenceModel.eta_ddot


# --------------------------------------------------------------------------- observer
@dataclass
class ObserverGains:
    """Fossen & Strand (1999) / Fossen 2011 §11.4.3 gains: wave model peak ω_o (3,) [rad/s],
    relative damping λ, notch ζ_n, cut-off ω_c (3,) [rad/s], K3, K4 (3 × 3) and the bias time
    constant T_b [s]."""

    omega_o: np.ndarray
    lam: np.ndarray
    zeta_n: np.ndarray
    omega_c: np.ndarray
    K3: np.ndarray
    K4: np.ndarray
    T_b: float = 1000.0


def observer_gains(M, omega_o, *, lam=0.1, zeta_n=1.0, cutoff_ratio=1.2, omega_lf=0.1,
                   T_b: float = 1000.0) -> ObserverGains:  # fmt: skip
    """Gains satisfying the passivity conditions 1/T_b ≪ K3/K4 < ω_o < ω_c (Fossen 2011 §11.4.3):
    ω_c = ``cutoff_ratio`` ω_o; K4 = diag(M) ω_c ω_lf, K3 = 0.1 ω_lf K4, which place the LF error
    dynamics s³ + ω_c s² + ω_c ω_lf s + 0.1 ω_c ω_lf² (per axis, D ≈ 0) near −ω_c, −0.89 ω_lf and
    −0.11 ω_lf: ``omega_lf`` [rad/s] is the observer's LF bandwidth, below the wave band."""
    wo = np.broadcast_to(np.asarray(omega_o, float), (3,)).copy()
    wc = cutoff_ratio * wo
    m = np.diag(np.asarray(M, float))
    k4 = m * wc * omega_lf
    K4 = np.diag(k4)
    K3 = np.diag(0.1 * omega_lf * k4)
    ratio = 0.1 * omega_lf
    if not (1.0 / T_b < ratio < wo.min()):
        raise ValueError("observer gains violate 1/T_b < K3/K4 < omega_o")
    return ObserverGains(wo, np.full(3, lam), np.full(3, zeta_n), wc, K3, K4, T_b)


class PassiveObserver:
    """Passive nonlinear observer (Fossen & Strand 1999; Fossen 2011 eqs. 11.113–11.118):

        ξ̂̇ = A_w ξ̂ + K1 ỹ,   η̂̇ = R(y_ψ) ν̂ + K2 ỹ,   b̂̇ = −T_b⁻¹ b̂ + K3 ỹ,
        M ν̂̇ = −D ν̂ + Rᵀ(y_ψ) b̂ + τ + Rᵀ(y_ψ) K4 ỹ,   ŷ = η̂ + C_w ξ̂,   ỹ = y − ŷ,

    with a second-order wave model per axis (ξ̇₁ = ξ₂, ξ̇₂ = −ω_o² ξ₁ − 2λω_o ξ₂, η_w = ξ₂) and
    K1 = [−2(ζ_n − λ) ω_c/ω_o; 2 ω_o (ζ_n − λ)], K2 = diag ω_c. Advanced by a classical RK4 step
    with y and τ held over the step. Measurement y = [x, y, ψ] NED (total LF + WF motion).

    With y and τ held, the observer is linear over the step in w = [ξ₁, ξ₂, η̂, b̂, ν̂, y, τ]:
    ẇ = F(ψ) w with F = F₀ + cos ψ F_c + sin ψ F_s (R is linear in cos ψ, sin ψ; the last six
    rows zero), so the RK4 step is the polynomial I + hF + (hF)²/2 + (hF)³/6 + (hF)⁴/24 applied
    to w by Horner's rule — the same numbers as four stage evaluations, in eight small
    matrix–vector operations. The heading innovation is wrapped once per step (y_ψ moved by a
    multiple of 2π to within π of ŷ_ψ).
    """

    def __init__(self, M, D, gains: ObserverGains, eta0, dt: float):
        self.M_inv = np.linalg.inv(np.asarray(M, float))
        self.D = np.asarray(D, float)
        self.g = gains
        wo, lam, zn, wc = gains.omega_o, gains.lam, gains.zeta_n, gains.omega_c
        self.k1a = -2 * (zn - lam) * wc / wo
        self.k1b = 2 * wo * (zn - lam)
        self.dt = dt
        # w: ξ1 (3), ξ2 (3), η̂ (3), b̂ (3), ν̂ (3), y (3), τ (3)
        self._w = np.zeros(21)
        self._w[6:9] = eta0
        zero = self._matrix(np.zeros((3, 3)))
        E0 = np.diag([0.0, 0.0, 1.0])
        Ec = np.diag([1.0, 1.0, 0.0])
        Es = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
        self._F0 = self._matrix(E0) * dt
        self._Fc = (self._matrix(Ec) - zero) * dt
        self._Fs = (self._matrix(Es) - zero) * dt
        self._buf = (np.empty((21, 21)), np.empty((21, 21)), np.empty(21), np.empty(21))

    @property
    def z(self) -> np.ndarray:
        """Observer state [ξ̂₁, ξ̂₂, η̂, b̂, ν̂] (15,) (a view)."""
        return self._w[:15]

    def _matrix(self, R) -> np.ndarray:
        """F of the module docstring for a given R (3 × 3; Rᵀ = R.T): affine in R."""
        g = self.g
        F = np.zeros((21, 21))
        I3 = np.eye(3)
        # ỹ = y − η̂ − ξ̂₂ as a row block on w
        Ey = np.zeros((3, 21))
        Ey[:, 15:18] = I3
        Ey[:, 6:9] = -I3
        Ey[:, 3:6] = -I3
        F[0:3, 3:6] = I3
        F[0:3] += np.diag(self.k1a) @ Ey
        F[3:6, 0:3] = -np.diag(g.omega_o**2)
        F[3:6, 3:6] = -np.diag(2 * g.lam * g.omega_o)
        F[3:6] += np.diag(self.k1b) @ Ey
        F[6:9, 12:15] = R
        F[6:9] += np.diag(g.omega_c) @ Ey
        F[9:12, 9:12] = -I3 / g.T_b
        F[9:12] += g.K3 @ Ey
        F[12:15, 12:15] = -self.M_inv @ self.D
        F[12:15, 9:12] = self.M_inv @ R.T
        F[12:15, 18:21] = self.M_inv
        F[12:15] += self.M_inv @ R.T @ g.K4 @ Ey
        return F

    def step(self, y, tau) -> None:
        w = self._w
        psi = float(y[2])
        yh = float(w[8] + w[5])
        w[15], w[16] = y[0], y[1]
        w[17] = yh + ((psi - yh + math.pi) % (2 * math.pi) - math.pi)
        w[18:21] = tau
        F, tmp, v, u = self._buf
        np.multiply(self._Fc, math.cos(psi), out=F)  # h F, built in place
        F += self._F0
        np.multiply(self._Fs, math.sin(psi), out=tmp)
        F += tmp
        np.matmul(F, w, out=v)
        v *= 0.25
        v += w
        np.matmul(F, v, out=u)
        u *= 1.0 / 3.0
        u += w
        np.matmul(F, u, out=v)
        v *= 0.5
        v += w
        np.matmul(F, v, out=u)
        w += u

    @property
    def eta(self):
        """LF position/heading estimate η̂ [m, m, rad] NED."""
        return self._w[6:9]

    @property
    def nu(self):
        """LF velocity estimate ν̂ [m/s, m/s, rad/s] body."""
        return self._w[12:15]

    @property
    def bias(self):
        """Bias estimate b̂ [N, N, N m] NED."""
        return self._w[9:12]

    @property
    def eta_wf(self):
        """WF motion estimate η̂_w = ξ̂₂."""
        return self._w[3:6]


# --------------------------------------------------------------------------- controller
def _mv(A, v):
    """3 × 3 (nested lists) times 3-vector, plain floats."""
    a, b, c = v
    return [r[0] * a + r[1] * b + r[2] * c for r in A]


@dataclass
class PIDController:
    """Nonlinear PID (Fossen 2011 §12.3; Sørensen 2005):

        e = Rᵀ(ψ̂)(η̂ − η_d)  (ψ error wrapped),   ν̃ = ν̂ − Rᵀ(ψ̂) η̇_d,
        τ = −K_p e − K_d ν̃ − K_i Rᵀ(ψ̂) z + [M Rᵀ η̈_d + D Rᵀ η̇_d]_feedforward,   ż = η̂ − η_d (NED).

    Anti-windup: conditional integration — the integral of an axis group (horizontal, yaw) is
    frozen while the allocation saturated that group in the last step and the error would drive the
    integral term further into the saturation — and a clamp |K_i,ii z_i| ≤ ``tau_limit``_i.
    The per-step arithmetic is on plain floats (3 × 3 products; no arrays are made).
    """

    gains: Gains
    M: np.ndarray
    D: np.ndarray
    tau_limit: np.ndarray
    feedforward: bool = True
    z: list = field(default_factory=lambda: [0.0, 0.0, 0.0])

    def __post_init__(self):
        g = self.gains
        self.z = [float(v) for v in self.z]
        self._Ki = np.asarray(g.Ki, float).tolist()
        # τ = K q, q = [Rᵀe, ν̂, Rᵀz, Rᵀη̇_d, Rᵀη̈_d]: −K_d(ν̂ − ν_d) + D ν_d (feedforward)
        # = −K_d ν̂ + (K_d + D) ν_d; without feedforward K_d ν_d only
        Kd = np.asarray(g.Kd, float)
        ff = self.feedforward
        K = np.hstack([-np.asarray(g.Kp, float), -Kd, -np.asarray(g.Ki, float),
                       Kd + np.asarray(self.D, float) if ff else Kd,
                       np.asarray(self.M, float) if ff else np.zeros((3, 3))])  # fmt: skip
        self._K = [tuple(r) for r in K.tolist()]
        ki = np.abs(np.diag(g.Ki))
        lim = np.broadcast_to(np.asarray(self.tau_limit, float), (3,))
        self._zmax = np.where(ki > 0, lim / np.where(ki > 0, ki, 1.0), np.inf).tolist()
        self._e = [0.0, 0.0, 0.0]
        self._cs = (1.0, 0.0)

    def command_list(self, eta_hat, nu_hat, ref) -> list:
        """:meth:`command` as a list of three floats; ``eta_hat``, ``nu_hat`` sequences of
        floats."""
        (x0, v0, a0), (x1, v1, a1), (x2, v2, a2) = ref.x.tolist()
        h0, h1, h2 = eta_hat
        e2 = (h2 - x2 + math.pi) % (2 * math.pi) - math.pi
        e0, e1 = h0 - x0, h1 - x1
        c, s = math.cos(h2), math.sin(h2)
        self._e = [e0, e1, e2]
        self._cs = (c, s)
        z0, z1, z2 = self.z
        n0, n1, n2 = nu_hat
        q = (
            c * e0 + s * e1, c * e1 - s * e0, e2,  n0, n1, n2,  c * z0 + s * z1, c * z1 - s * z0,
            z2,  c * v0 + s * v1, c * v1 - s * v0, v2,  c * a0 + s * a1, c * a1 - s * a0, a2,
        )  # fmt: skip
        return [sum(map(operator.mul, r, q)) for r in self._K]

    def command(self, eta_hat, nu_hat, ref) -> np.ndarray:
        """τ [N, N, N m] body for estimates η̂ (NED), ν̂ (body) and a reference object with
        ``x`` (3 × 3: η_d, η̇_d, η̈_d per axis)."""
        return np.array(self.command_list([float(v) for v in eta_hat],
                                          [float(v) for v in nu_hat], ref))  # fmt: skip

    def integrate(self, dt: float, saturated=(False, False), tau_cmd=None) -> None:
        """Advance the integral state after the allocation: ``saturated`` (horizontal, yaw)."""
        e0, e1, e2 = self._e
        d0, d1, d2 = e0 * dt, e1 * dt, e2 * dt
        if tau_cmd is not None and (saturated[0] or saturated[1]):
            # an increment that grows the integral term along the saturated command is dropped
            c, s = self._cs
            gi = _mv(self._Ki, [c * d0 + s * d1, -s * d0 + c * d1, d2])
            t0, t1, t2 = (float(v) for v in tau_cmd)
            if saturated[0] and -(gi[0] * t0 + gi[1] * t1) > 0:
                d0 = d1 = 0.0
            if saturated[1] and -gi[2] * t2 > 0:
                d2 = 0.0
        z = self.z
        zm = self._zmax
        z[0] = min(max(z[0] + d0, -zm[0]), zm[0])
        z[1] = min(max(z[1] + d1, -zm[1]), zm[1])
        z[2] = min(max(z[2] + d2, -zm[2]), zm[2])
