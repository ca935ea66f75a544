"""Six-DOF vessel equations of motion: a pure right-hand side (the integrator is in
``slosh_cli.kernels``). docs/design.md §3, §5; docs/vessel.md.

One unified 6-DOF model (Fossen 2011 eq. 6.2 / 5.61 with Cummins' radiation; Sørensen 2005):

    η̇ = J(η) ν
    (M_RB + A_c) ν̇ + C_RB(ν) ν + C_A(ν_r) ν_r + (B_c + B_v) ν + D_L ν_r + b44q |p| p e4 + μ
        + G η = τ_wave1 + τ_wave2 + τ_wind + τ_cur(ν_r) + τ_ext

* radiation ``constant``: A_c = A(ω_c), B_c = B(ω_c), no memory (the paper's approach);
  ``memory``: A_c = A∞, B_c = 0 and μ the Cummins convolution as a state-space model
  (:mod:`slosh_cli.vessel.memory`).
* B_v: viscous roll damping, b44 = 2ζ √((I44 + A44(ω_φ)) C44) at the roll natural frequency.
* G η: the linear restoring matrix of the database applied to η (small angles).
* C_RB, C_A: Coriolis–centripetal matrices from the blocks of M_RB and A (Fossen 2011 §3.3,
  Theorem 3.2 / eq. 3.56 form; §6.3.1 for C_A); they are quadratic in ν, so the linear limit of
  the model is M ν̇ + B ν + G η = τ, which is the WF model of docs/design.md §5 — i.e. LF + WF
  superposition holds in the linear limit. The LF nonlinear terms (C_RB, C_A, current, wind)
  act on the low-frequency velocity ν − ν_WF when the caller passes ν_WF (the response of the
  linear model to the first-order wave loads; ship-only and DP runs always do, see
  docs/vessel.md), else on the total velocity.

State x = [η (6, NED: m, rad), ν (6, body: m/s, rad/s), memory states]. Loads are body axes
about CO (N, N m). Excitation conventions: e^{+iωt}, headings as in the database (0 following,
π/2 travelling to starboard, π head); headings in (π, 2π) use port-starboard symmetry
F(−β) = S F(β), S = diag(1, −1, 1, −1, 1, −1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from slosh_cli.environment.current import current_load, relative_velocity
from slosh_cli.environment.wind import (
    OFFSHORE_SUPPLY_VESSEL,
    BlendermannCoefficients,
    relative_wind,
    wind_load,
)
from slosh_cli.vessel.kinematics import eta_dot, rigid_body_mass_matrix
from slosh_cli.vessel.memory import MemoryModel, fit_memory

MIRROR = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])


@dataclass
class VesselParams:
    """Everything the right-hand side needs (SI, body axes about CO).

    ``M_RB`` rigid-body mass, ``A_c`` the added mass in the inertia, ``B_c`` linear radiation
    damping, ``B_v`` viscous (roll) damping, ``D_L`` linear damping on ν_r, ``b44q`` quadratic roll
    damping [N m s²/rad²], ``G`` restoring (6×6); ``free`` mask of free DOFs; ``memory`` or None.
    ``current`` / ``wind``: keyword dicts of :func:`current_load` / :func:`wind_load` or None.
    """

    M_RB: np.ndarray
    A_c: np.ndarray
    B_c: np.ndarray
    B_v: np.ndarray
    D_L: np.ndarray
    G: np.ndarray
    b44q: float = 0.0
    free: np.ndarray = field(default_factory=lambda: np.ones(6, bool))
    memory: MemoryModel | None = None
    coriolis: bool = True
    A_cor: np.ndarray | None = None
    current: dict | None = None
    wind: dict | None = None
    db: object | None = None
    omega_c: float | None = None
    M_inv: np.ndarray = field(init=False)
    D_nu: np.ndarray = field(init=False)

    def __post_init__(self):
        M = self.M_RB + self.A_c
        f = np.asarray(self.free, bool)
        self.free = f
        self.M_inv = np.zeros((6, 6))
        self.M_inv[np.ix_(f, f)] = np.linalg.inv(M[np.ix_(f, f)])
        self.D_nu = self.B_c + self.B_v
        if self.A_cor is None:
            self.A_cor = self.A_c

    @property
    def n_states(self) -> int:
        return 12 + (self.memory.n_states if self.memory is not None else 0)

    def initial_state(self, eta0=None, nu0=None) -> np.ndarray:
        x = np.zeros(self.n_states)
        if eta0 is not None:
            x[:6] = np.where(self.free, eta0, 0.0)
        if nu0 is not None:
            x[6:12] = np.where(self.free, nu0, 0.0)
        return x


# --------------------------------------------------------------------------- construction
def interp_matrix(omega, table, w) -> np.ndarray:
    """Linear interpolation of a (nω, …) table at ``w`` [rad/s] (a scalar: one entry of the
    table's shape; an array (n,): n of them) over the increasing frequencies ``omega`` (nω,),
    clamped to the first and last entries: every entry at once, by numpy's own formula for
    ``np.interp`` (the bracket j with ω_j ≤ w < ω_{j+1}, then (t_{j+1} − t_j)/(ω_{j+1} − ω_j)
    (w − ω_j) + t_j), which it takes one entry at a time."""
    t = np.asarray(table, float)
    xp = np.asarray(omega, float)
    wa = np.asarray(w, float)
    if wa.ndim == 0:
        return interp_matrix(xp, t, wa[None])[0]
    if xp.size == 1:
        return np.repeat(t[:1], wa.size, axis=0)
    j = np.clip(np.searchsorted(xp, wa, side="right") - 1, 0, xp.size - 2)
    tail = (slice(None),) + (None,) * (t.ndim - 1)
    slope = (t[j + 1] - t[j]) / (xp[j + 1] - xp[j])[tail]
    out = slope * (wa - xp[j])[tail] + t[j]
    out[~(wa > xp[0])] = t[0]
    out[~(wa < xp[-1])] = t[-1]
    out[np.isnan(wa)] = np.nan
    return out


def natural_frequency(db, dof: int, M_RB=None, C=None, tol: float = 1e-10) -> float:
    """Uncoupled natural frequency ω_n [rad/s] of DOF ``dof`` solving
    ω = √(C_ii / (M_ii + A_ii(ω))) by fixed-point iteration (A interpolated in ω)."""
    M = db.rigid_body_mass if M_RB is None else M_RB
    C = db.hydrostatic_stiffness if C is None else C
    w = math.sqrt(C[dof, dof] / (M[dof, dof] + db.added_mass_inf[dof, dof]))
    for _ in range(200):
        a = np.interp(w, db.omega, db.added_mass[:, dof, dof])
        w_new = math.sqrt(C[dof, dof] / (M[dof, dof] + a))
        if abs(w_new - w) < tol:
            return w_new
        w = w_new
    return w


def rigid_body_mass(mass: float, cog, gyration) -> np.ndarray:
    """M_RB about CO (Fossen 2011 eq. 3.44) for mass [kg], r_g [m] and radii of gyration about
    the COG [m] (principal axes along the body axes)."""
    return rigid_body_mass_matrix(mass, cog, np.diag(mass * np.asarray(gyration, float) ** 2))


def rigid_body_mass_of(db, mass: float | None = None, cog=None, gyration=None) -> np.ndarray:
    """M_RB (6 × 6) about CO of the database's ship [kg, kg m, kg m²], or of its mass
    properties overridden by ``mass`` [kg], ``cog`` [m, body axes] and ``gyration`` (radii
    about the COG [m]; Fossen 2011 eq. 3.44)."""
    if mass is None and cog is None and gyration is None:
        return np.array(db.rigid_body_mass, float)
    m = db.mass if mass is None else float(mass)
    rg = db.centre_of_gravity if cog is None else np.asarray(cog, float)
    return rigid_body_mass(m, rg, db.radii_of_gyration if gyration is None else gyration)


def restoring_of(db, mass: float | None = None, cog=None) -> np.ndarray:
    """The restoring matrix G (6 × 6) of the database's ship, its gravity part in roll and
    pitch shifted by m g (z_g' − z_g) (z down) for the mass [kg] and centre of gravity [m, body
    axes] overrides."""
    G = np.array(db.hydrostatic_stiffness, float)
    if mass is not None or cog is not None:
        m = db.mass if mass is None else float(mass)
        rg = db.centre_of_gravity if cog is None else np.asarray(cog, float)
        dzg = m * rg[2] - db.mass * db.centre_of_gravity[2]
        G[3, 3] += db.g * dzg
        G[4, 4] += db.g * dzg
    return G


def params_from_database(
    db,
    *,
    radiation: str = "constant",
    omega_c: float | None = None,
    roll_ratio: float = 0.05,
    roll_quadratic: float = 0.0,
    linear_damping=None,
    free=None,
    coriolis: bool = True,
    mass: float | None = None,
    cog=None,
    gyration=None,
    current: dict | None = None,
    wind: dict | None = None,
    memory: MemoryModel | None = None,
) -> VesselParams:
    """Vessel parameters from a :class:`HydroDatabase`. ``omega_c`` [rad/s]: frequency of the
    constant coefficients (default: the roll natural frequency). Mass overrides rebuild M_RB and
    shift the gravity part of C44, C55 by m g (z_g' − z_g) (z down). ``memory``: the fit of
    ``radiation: memory`` when the caller has it (a cached one), else it is fitted here."""
    M_RB = rigid_body_mass_of(db, mass, cog, gyration)
    G = restoring_of(db, mass, cog)
    w_roll = natural_frequency(db, 3, M_RB, G)
    a44 = np.interp(w_roll, db.omega, db.added_mass[:, 3, 3])
    B_v = np.zeros((6, 6))
    B_v[3, 3] = 2.0 * roll_ratio * math.sqrt((M_RB[3, 3] + a44) * G[3, 3])
    D_L = np.diag(np.zeros(6) if linear_damping is None else np.asarray(linear_damping, float))
    if radiation == "memory":
        mem = memory if memory is not None else fit_memory(
            db.omega, db.added_mass, db.radiation_damping, db.added_mass_inf)  # fmt: skip
        A_c, B_c = np.array(db.added_mass_inf), np.zeros((6, 6))
    elif radiation == "constant":
        mem = None
        omega_c = w_roll if omega_c is None else float(omega_c)
        A_c = interp_matrix(db.omega, db.added_mass, omega_c)
        B_c = interp_matrix(db.omega, db.radiation_damping, omega_c)
    else:
        raise ValueError(f"radiation must be 'constant' or 'memory', not {radiation!r}")
    return VesselParams(
        M_RB, A_c, B_c, B_v, D_L, G, roll_quadratic,
        free=np.ones(6, bool) if free is None else np.asarray(free, bool),
        memory=mem, coriolis=coriolis, A_cor=np.array(db.added_mass_inf), current=current,
        wind=wind, db=db, omega_c=omega_c,
    )  # fmt: skip


def params_lumped(mass, damping=None, stiffness=None, *, free=None, coriolis=False):
    """A lumped rigid body: M ν̇ + D ν + K η = τ (6×6 SI matrices; M includes any added mass)."""
    M = np.asarray(mass, float)
    z = np.zeros((6, 6))
    D = z if damping is None else np.asarray(damping, float)
    K = z if stiffness is None else np.asarray(stiffness, float)
    return VesselParams(
        M, z, D, z.copy(), z.copy(), K, free=np.ones(6, bool) if free is None else free,
        coriolis=coriolis, A_cor=z,
    )  # fmt: skip


# --------------------------------------------------------------------------- the RHS
def coriolis_force(M, nu) -> np.ndarray:
    """C(ν) ν [N, N m] for a 6×6 inertia M (Fossen 2011 Theorem 3.2, eq. 3.56 form):
    C(ν) = [[0, −S(M11ν1 + M12ν2)], [−S(M11ν1 + M12ν2), −S(M21ν1 + M22ν2)]]."""
    a = M @ nu
    v1, v2 = nu[:3], nu[3:]
    a1, a2 = a[:3], a[3:]
    return np.concatenate([np.cross(v2, a1), np.cross(v1, a1) + np.cross(v2, a2)])


def rhs(t, x, p: VesselParams, tau_ext, env=None, nu_wf=None) -> np.ndarray:
    """dx/dt of the vessel state x = [η, ν, z_mem] at time t [s].

    ``tau_ext`` (6,) [N, N m] body axes about CO: every load not depending on the state —
    first-order waves, drift, tanks, thrusters (the coupling sums them). ``env`` = (V_c, β_c,
    V_w, β_w) current/wind speed [m/s] and earth direction [rad] at t, or None (no current/wind
    loads). ``nu_wf`` (6,) or None: the WF velocity (response of the linear model to the
    first-order wave loads); the LF nonlinear terms — Coriolis–centripetal, current and wind —
    act on ν_LF = ν − ν_WF (docs/design.md §5: LF nonlinear model + WF linear model; Sørensen 2005;
    Fossen 2011 §7.1), the linear terms, the quadratic roll damping and the kinematics on the
    total ν. Locked DOFs (``p.free``) have ν̇ = η̇ = 0.

    The model is written once: the linear terms here — M ν̇ = τ_ext + τ_nl − (B_c + B_v + D_L) ν
    − G η − μ (Fossen 2011 eqs. 6.2, 5.61) — and every nonlinear term in :func:`nonlinear_input`
    (η̇ = ν + [J(η)ν − ν], τ_nl), the same split as :func:`linear_system`.
    """
    eta, nu_t = x[:6], x[6:12]
    u = nonlinear_input(x, p, env, nu_wf)
    tau = np.asarray(tau_ext, float) + u[6:] - (p.D_nu + p.D_L) @ nu_t - p.G @ eta
    dx = np.empty_like(x)
    if p.memory is not None:
        dz, mu = p.memory.derivative(x[12:], nu_t)
        tau = tau - mu
        dx[12:] = dz
    dx[6:12] = p.M_inv @ tau
    dx[:6] = np.where(p.free, u[:6] + nu_t, 0.0)
    return dx


# ------------------------------------------------------------------- linear / nonlinear split
def linear_system(p: VesselParams) -> tuple[np.ndarray, np.ndarray]:
    """The linear part of :func:`rhs` as ẋ = A x + B u (Fossen 2011 §6.1 with the memory of
    eq. 5.62), x = [η, ν, z_mem], u = [d (6), τ (6)]:

        η̇ = F (ν + d),  ν̇ = M⁻¹ (τ − (B_c + B_v + D_L) ν − G η − C_r z),  ż = A_r z + B_r ν,

    with F = diag(free) and M⁻¹ the inverse on the free DOFs. The remainder of the model is the
    input u = [J(η)ν − ν, τ_ext + τ_nl] (:func:`nonlinear_input`): rhs = A x + B u exactly.
    Units: SI, body axes about CO; A (n, n), B (n, 12).
    """
    n = p.n_states
    f = p.free.astype(float)
    A = np.zeros((n, n))
    B = np.zeros((n, 12))
    A[:6, 6:12] = np.diag(f)
    B[:6, :6] = np.diag(f)
    A[6:12, :6] = -p.M_inv @ p.G
    A[6:12, 6:12] = -p.M_inv @ (p.D_nu + p.D_L)
    B[6:12, 6:] = p.M_inv
    if p.memory is not None:
        Ar, Br, Cr = p.memory.state_space()
        A[12:, 12:] = Ar
        A[12:, 6:12] = Br
        A[6:12, 12:] = -p.M_inv @ Cr
    return A, B


#: The WF column's hold of its horizontal pose with memory radiation (:func:`wf_hold`): corner
#: frequency ω_h [rad/s] and damping ratio ζ_h [-].
WF_HOLD_OMEGA = 0.01
WF_HOLD_ZETA = 0.5


def wf_hold(p: VesselParams) -> np.ndarray:
    """H (6 × 12): the WF run's input is τ_wave1 − H [η_WF; ν_WF] (docs/vessel.md, "LF and WF").

    The WF response is the linear model's response to the first-order wave loads; it has no
    low-frequency part. With memory radiation (A∞, B_c = 0, K(0) = 0) surge, sway and yaw of the
    linear model have neither restoring nor damping at ω → 0, so the WF run integrates whatever
    slow content its loads have (the start-up ramp, the loads' modulation by the ship's heading)
    into a drift without bound; the wave loads that follow the ship, evaluated at the LF pose
    η − η_WF, then turn with that drift: a free supply80 in a beam storm spun 268 turns in three
    hours (docs/performance.md, "The memory storm"). A weak spring and damper on those three
    DOFs of the WF run alone, ω_h = :data:`WF_HOLD_OMEGA`, ζ_h = :data:`WF_HOLD_ZETA` on the
    inertia m_ii + A∞_ii — k = (m + A∞) ω_h², d = 2 ζ_h ω_h (m + A∞) — keep it zero-mean (a
    time constant 1/(ζ_h ω_h) = 200 s) and change its response at ω ≥ 0.3 rad/s by
    (ω_h/ω)² ≤ 0.11 % in amplitude and 2 ζ_h ω_h/ω ≤ 0.033 rad in phase. The total motion
    (the first column) is not held. Zero with constant coefficients, whose B(ω_c) already
    bounds the WF velocity (and whose results stay as they were)."""
    H = np.zeros((6, 12))
    if p.memory is None:
        return H
    M = p.M_RB + p.A_c
    for i in (0, 1, 5):
        if p.free[i]:
            H[i, i] = M[i, i] * WF_HOLD_OMEGA**2
            H[i, 6 + i] = 2.0 * WF_HOLD_ZETA * WF_HOLD_OMEGA * M[i, i]
    return H


def nonlinear_input(x, p: VesselParams, env=None, nu_wf=None) -> np.ndarray:
    """u_nl = [J(η)ν − ν, τ_nl] (12,): what :func:`rhs` adds to :func:`linear_system` besides
    τ_ext. τ_nl [N, N m] = current and wind loads, D_L ν_c (D_L acts on ν_r = ν − ν_c), the
    quadratic roll damping and the Coriolis–centripetal terms; ``env``, ``nu_wf`` as in
    :func:`rhs`."""
    eta, nu_t = np.asarray(x[:6], float), np.asarray(x[6:12], float)
    d = eta_dot(eta, nu_t) - nu_t
    nu = nu_t if nu_wf is None else nu_t - np.asarray(nu_wf, float)
    tau = np.zeros(6)
    nu_r = nu
    if env is not None and p.current is not None:
        nu_r = relative_velocity(nu, eta[5], env[0], env[1])
        tau = tau + current_load(nu_r, **p.current)
    if env is not None and p.wind is not None:
        tau = tau + wind_load(*relative_wind(nu, eta[5], env[2], env[3]), **p.wind)
    tau = tau + p.D_L @ (nu - nu_r)
    if p.b44q:
        tau[3] -= p.b44q * abs(nu_t[3]) * nu_t[3]
    if p.coriolis:
        tau = tau - coriolis_force(p.M_RB, nu) - coriolis_force(p.A_cor, nu_r)
    return np.concatenate([d, tau])


# --------------------------------------------------------------------------- wave loads
def _heading_table(db, beta, table):
    """``table`` (nω', nβ, 6) at headings ``beta`` (n,) [rad], any value: wrapped to (−π, π],
    negative headings mirrored (S F(|β|)). Returns (nω', n, 6)."""
    b = np.pi - np.mod(np.pi - np.asarray(beta, float), 2 * np.pi)
    sgn = np.where(b < 0, -1.0, 1.0)
    ab = np.abs(b)
    h = db.heading
    i = np.clip(np.searchsorted(h, ab) - 1, 0, h.size - 2)
    f = np.clip((ab - h[i]) / (h[i + 1] - h[i]), 0.0, 1.0)
    out = table[:, i, :] * (1 - f)[None, :, None] + table[:, i + 1, :] * f[None, :, None]
    mirror = np.where(sgn[:, None] < 0, MIRROR[None, :], 1.0)
    return out * mirror[None]


def _omega_interp(db, w, tab):
    """Linear interpolation in ω of (nω, n, 6) to per-component ω_j (n,) → (n, 6); clamped below
    ω_min, zero above ω_max (the excitation and drift there are outside the database)."""
    om = db.omega
    j = np.clip(np.searchsorted(om, w) - 1, 0, om.size - 2)
    f = np.clip((w - om[j]) / (om[j + 1] - om[j]), 0.0, 1.0)
    n = np.arange(w.size)
    out = tab[j, n] * (1 - f)[:, None] + tab[j + 1, n] * f[:, None]
    return np.where((w > om[-1] * (1 + 1e-12))[:, None], 0.0, out)


def excitation_transfer(db, omega, beta_rel) -> np.ndarray:
    """First-order excitation F(ω_j, β_j) [N/m, N m/m] (n, 6) complex, e^{+iωt}, for
    components of frequency ``omega`` (n,) [rad/s] and relative heading ``beta_rel`` (n,) [rad]."""
    return _omega_interp(
        db, np.asarray(omega, float), _heading_table(db, beta_rel, db.excitation_force)
    )


def drift_transfer(db, omega, beta_rel) -> np.ndarray:
    """Mean drift coefficients D(ω_j, β_j) [N/m², N m/m²] (n, 6), real."""
    return _omega_interp(db, np.asarray(omega, float), _heading_table(db, beta_rel, db.drift_force))


def wave_loads(t, db, waves, psi: float = 0.0, x: float = 0.0, y: float = 0.0, drift=True):
    """First-order excitation τ_wave1 and Newman drift τ_wave2 [N, N m] at times ``t`` (T,),
    body axes about CO, for the vessel at NED (x, y) with heading ψ [rad] (held fixed over t).

    τ_wave1 = Σ a_j |F_j| cos(ω_j t − k_j·x + φ_j + arg F_j) (WaveField.response).
    τ_wave2 = Re(P̃(t) Q̃(t)*), P̃ = Σ √|D_j| c_j e^{iω_j t}, Q̃ = Σ sgn(D_j) √|D_j| c_j e^{iω_j t}:
    Newman's (1974) approximation with difference frequencies only, mean Σ a_j² D_j (Faltinsen
    1990 §5.6; Fossen 2011 §10.2). Returns (τ1, τ2), each (T, 6).
    """
    beta = waves.direction - psi
    F = excitation_transfer(db, waves.omega, beta)
    if not drift:
        return waves.response(t, F, x, y), np.zeros((np.size(t), 6))
    D = drift_transfer(db, waves.omega, beta)
    p = np.sqrt(np.abs(D))
    q = np.sign(D) * p
    H = np.concatenate([F, p, -1j * p, q, -1j * q], axis=1)
    r = waves.response(t, H, x, y)
    Pt = r[:, 6:12] + 1j * r[:, 12:18]
    Qt = r[:, 18:24] + 1j * r[:, 24:30]
    return r[:, :6], (Pt * np.conj(Qt)).real


def frequency_response(p: VesselParams, omega, F, A=None, B=None) -> np.ndarray:
    """Linear RAO X(ω) [m/m, rad/m] (nω, 6) solving (−ω²(M_RB + A(ω)) + iω(B(ω) + B_v + D_L) + G)
    X = F (e^{+iωt}; the e^{−iωt} literature writes −iωB). ``A``, ``B`` (nω, 6, 6) default to the
    database interpolated at ω (constant params without a database: ``p.A_c``, ``p.B_c``)."""
    w = np.atleast_1d(np.asarray(omega, float))
    f = p.free
    if A is None:
        if p.db is not None:
            A = interp_matrix(p.db.omega, p.db.added_mass, w)
            B = interp_matrix(p.db.omega, p.db.radiation_damping, w)
        else:
            A, B = p.A_c, p.B_c
    w3 = w[:, None, None]
    H = -(w3**2) * (p.M_RB + A) + 1j * w3 * (B + p.B_v + p.D_L) + p.G
    out = np.zeros((w.size, 6), complex)
    rhs = np.asarray(F)[:, f][..., None]
    out[:, f] = np.linalg.solve(H[:, f][:, :, f], rhs)[..., 0]
    return out


def current_settings(db, cfg) -> dict:
    """Keyword arguments of :func:`current_load` from the database areas and a config
    ``environment.current`` (its ``coefficients``)."""
    a = (
        db.current_area
        if db.current_area is not None
        else [db.beam * db.draught, db.length * db.draught]
    )
    return dict(a_frontal=float(a[0]), a_lateral=float(a[1]), length=float(db.length),
                c_x=cfg.coefficients.c_x, c_y=cfg.coefficients.c_y, rho=float(db.rho))  # fmt: skip


def wind_settings(db, cfg) -> dict:
    """Keyword arguments of :func:`wind_load` from the database wind areas and the config
    ``environment.wind``."""

    a = db.wind_area
    c = cfg.coefficients
    coeff = OFFSHORE_SUPPLY_VESSEL
    try:
        coeff = BlendermannCoefficients(c.cd_t, c.cd_l_bow, c.cd_l_stern, c.delta, c.kappa)
    except AttributeError:
        pass
    return dict(a_frontal=float(a[0]), a_lateral=float(a[1]), length=float(db.length),
                coefficients=coeff, rho_air=cfg.air_density)  # fmt: skip
