"""The coupled step of a ship with a nonlinear rectangular tank (docs/nonlinear.md §9).

Arrays in, arrays out. The ship is the vessel kernel's (:mod:`slosh_cli.kernels.step`): its
linear part discretised once, x_{n+1} = Φ x_n + P u_n + Q u_{n+1} (trapezoidal: Newmark's
constant average acceleration), its nonlinear input g(x) iterated with the exact linear
sensitivity of the step. The tank is the multimodal model of :mod:`slosh_cli.tank.nonlinear`
in its second-order form, β̈ = b(s) + H(s) q (s = [β, R], q the tank's rigid accelerations in
tank axes), stepped by the same Newmark rule (β = ¼, γ = ½):

    β* = β_n + Δt β̇_n + ¼Δt² β̈_n,   β̇* = β̇_n + ½Δt β̈_n          (predictors)
    β̈_{n+1} = b(s*) + H(s*) q_{n+1} − Λ (β_{n+1} − β*)             (Λ = diag ω_k², the
                                                                     linear restoring)
            = D (b* + H* q_{n+1}),   D = 1/(1 + ¼Δt² Λ),
    β_{n+1} = β* + ¼Δt² β̈_{n+1},     β̇_{n+1} = β̇* + ½Δt β̈_{n+1},

with s* = [β*, R*], R* = A(β*)⁻¹ B(β*)ᵀ β̇_e (the kinematic equation Bᵀβ̇ = A R) at the
velocity β̇_e = β̇_n + Δt β̈_n (β̇_{n+1} to O(Δt²); the Newmark predictor β̇*, O(Δt) off, made
the velocity-squared terms first order: measured). The state dependence of b, H, G and the
inertia is taken there — an O(Δt²) difference in the state, so the step stays second order —
and the linear restoring implicitly, so that in the
small-amplitude limit the step IS the linear modal Newmark of the linear tanks
(docs/coupling.md §3). The load of the liquid on the tank at t_{n+1} (tank axes, about the
bottom centre, weight included; :func:`slosh_cli.tank.nonlinear.model.load_split`) is then
affine in q_{n+1}:

    L = M_I q + L₀,   M_I = −ρ (I(β*) + G*ᵀ D H*) + ΔM,  L₀ = −ρ [… G*ᵀ D b* …] + ΔL,

the instantaneous inertia of the liquid for this step (ΔM, ΔL: the weight moment of the
first-moment change ¼Δt² Gᵀβ̈ over the step, the implicit part of the restoring). With
q = S_a ν̇ + S_x x and τ = T_b (L − L_upright) this is the linear tanks' closure
τ_T = τ0 + M_a ν̇_{n+1} + M_x x_{n+1}, but with M_a, M_x of the step: the 6 × 6 system of
docs/coupling.md §3 is assembled and solved every step (the liquid's instantaneous inertia in
the ship's mass: no ship ↔ tank iteration, stable at any liquid/ship mass ratio). The
centripetal and Coriolis terms of the load take the ship's angular velocity of the linear
predictor. The wave-frequency column (the linear model driven by the first-order wave loads,
docs/vessel.md) steps the tank linearised at rest (:func:`linearised`): the same step at small
amplitude, at the cost of a few products.

:func:`march` (numba, one tank, no Python between steps) and :func:`march_numpy` (the
reference, any number of tanks, built on the pure functions of
:mod:`slosh_cli.tank.nonlinear.model`) do the same arithmetic; tests hold them equal to
rtol 1e-10 (tests/kernels/test_nonlinear_coupled.py). Both step the case's linear tanks in
the same step when it mixes the two kinds (docs/nonlinear.md §13): their closure
τ_T,lin = τ0 + M_a ν̇ + M_x x (docs/coupling.md §3, constant M_a, M_x; τ0 from their Newmark
predictors) is added to the nonlinear tank's in the 6 × 6 system, and they are corrected with
the step's accelerations — by their :class:`~slosh_cli.kernels.tank_set.TankSet` in the
reference, by their packed modes and the modal pieces of :mod:`slosh_cli.kernels.compiled` in
the compiled loop. The compiled loop does its ship side as
:mod:`slosh_cli.kernels.compiled` does (explicit loops over work arrays allocated once per
call): with T = T_b M_I the closure is K = I − T W, L_c x + L_u u = T (V x + U u), W, V, U
fixed per call (:func:`_closure_consts`), the WF column's whole closure factored once per
call, and the nonlinear input's sensitivity applied to each change of the input, δτ =
K⁻¹ T (V Q δg + U δg), instead of being formed as a matrix every step. The tank closure
(:func:`tank_closure`) evaluates the surface once per step for the kinematic solve and the
accelerations, and applies the kinematic matrix A explicitly (docs/nonlinear.md §11).
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from slosh_cli.kernels import compiled as cm
from slosh_cli.kernels import nonlinear_tank as nk
from slosh_cli.kernels.compiled import (
    ANCHOR,
    _correct_predict,
    _dot6,
    _dp_advance,
    _dp_command,
    _dp_finish,
    _dp_saturated,
    _dp_start,
    _predict,
    _rowdot,
    _wave_loads,
    _wf_hold_input,
)
from slosh_cli.kernels.compiled import nonlinear as ship_nonlinear
from slosh_cli.kernels.direct_newmark import BETA
from slosh_cli.kernels.nonlinear_tank import _kinematic_solve, njit
from slosh_cli.kernels.step import _PACKED, _no_tanks
from slosh_cli.tank.interface import load_map, motion_maps
from slosh_cli.tank.nonlinear import model as nm

#: the ship of the step: Φ, P, Q (n × n, n × 12, n × 12), A12, B12 (rows of η̇, ν̇ of ẋ = A x + B u),
#: Δt [s], output stride, columns, rtol, max_iter
Ship = namedtuple("Ship", "Phi P Q A12 B12 dt output_every ncol rtol max_iter wh_on wh")
#: one nonlinear tank: the packed basis (:func:`slosh_cli.kernels.nonlinear_tank.pack`), the
#: rigid maps S_a (6 × 6), S_x (6 × n), the load map T_b (6 × 6), Λ = ω² (N), the upright
#: weight load L_upright (6) [N] in tank axes
NLTank = namedtuple("NLTank", "P Sa Sx Tb lam upright lin")


# --------------------------------------------------------------------------- the tank's pieces
@njit(cache=True, fastmath=False)
def tank_closure(P, beta_s, bd_s, omega, dt, lam):
    """:func:`tank_closure_step` without the previous acceleration (β̈_n = 0: exact for dt = 0,
    the instantaneous relation)."""
    return tank_closure_step(P, beta_s, bd_s, omega, dt, lam, np.zeros(beta_s.shape[0]))


@njit(cache=True, fastmath=False)
def tank_closure_step(P, beta_s, bd_s, omega, dt, lam, bdd_n):
    """The tank's part of one step at the predictors β*, β̇* (module docstring): (M_I (6 × 6),
    L₀ (6), bN (N), HN (N × 6)) with β̈_{n+1} = bN + HN q_{n+1} and the load on the tank
    L = M_I q_{n+1} + L₀ [N, N m] (tank axes about the bottom centre, weight included);
    ``omega`` the tank's angular velocity [rad/s] (tank axes); dt = 0: the instantaneous
    relation (D = 1, no step). The modes' damping γ (docs/nonlinear.md §12) is implicit in the
    velocity like the restoring in the displacement: b(s_e) holds −γ β̇_e, and the step adds
    −γ (β̇_{n+1} − β̇_e) = −½Δt γ (β̈_{n+1} − β̈_n) (``bdd_n`` = β̈_n), so D = 1/(1 + ¼Δt² Λ +
    ½Δt γ) — the linear-limit form of the damping (diagonal in the modes); explicit at the
    predictor, the breaking model's rates made the step diverge at steep crests."""
    n = beta_s.shape[0]
    s = np.zeros(2 * n)
    s[:n] = beta_s
    # one surface evaluation for the kinematic solve and the accelerations (the fields of β*;
    # the velocities of R added once R is known), one kinematic matrix A for both
    surf = nk._surface(P, s, True)
    zeta, zx, zy, C, S, LU, piv, WF, u, v, wz, psi, psz = surf
    A = nk.kinematic_matrix(P, zx, zy, C, S, WF)
    R = np.empty(n)
    _kinematic_solve(P, A, C, WF, bd_s, R)
    F, Fx, Fy = P[3], P[4], P[5]
    m = F.shape[1]
    for i in range(n):
        r = R[i]
        s[n + i] = r
        for j in range(m):
            u[j] += r * Fx[i, j] * C[i, j]
            v[j] += r * Fy[i, j] * C[i, j]
            wz[j] += r * F[i, j] * S[i, j]
    b, H, bd, G, zt, psz, zeta, zx, zy = nk.acceleration_at(P, s, surf, A)
    q4 = 0.25 * dt * dt
    gam = np.empty(n)
    nk._rates(P, zx, zy, bd, gam)
    bN = np.empty(n)
    HN = np.empty((n, 6))
    for i in range(n):
        hg = 0.5 * dt * gam[i]
        Dk = 1.0 / (1.0 + q4 * lam[i] + hg)
        bN[i] = Dk * (b[i] + hg * bdd_n[i])
        for k in range(6):
            HN[i, k] = Dk * H[i, k]
    MI, L0 = nk._split(P, s, omega, bN, HN, bd, G, zt, psz)
    rho, g = P[18][2], P[18][0]
    # the weight moment of the first-moment change ¼Δt² Gᵀβ̈ (M = −ρ S1 × g e_z)
    cx = 0.0
    cy = 0.0
    for i in range(n):
        cx += G[i, 0] * bN[i]
        cy += G[i, 1] * bN[i]
    L0[3] -= rho * g * q4 * cy
    L0[4] += rho * g * q4 * cx
    for k in range(6):
        hx = 0.0
        hy = 0.0
        for i in range(n):
            hx += G[i, 0] * HN[i, k]
            hy += G[i, 1] * HN[i, k]
        MI[3, k] -= rho * g * q4 * hy
        MI[4, k] += rho * g * q4 * hx
    return MI, L0, bN, HN


_LIN_CACHE: dict = {}


def linearised(box, dt, lam, eps: float = 1e-6):
    """The tank's step closure linearised at rest (the WF column's linear model): (M_I,0, L₀,0,
    C = ∂L₀/∂β* (6 × N), H₀ D, C_v = ∂L₀/∂β̇_e (6 × N), B_v = ∂b_N/∂β̇_e (N × N)) of
    :func:`tank_closure_numpy` at β* = 0, β̇ = 0, ω = 0, the derivatives by central differences
    of step ``eps`` h (the quadratic terms cancel; cubic O(eps²)); C_v, B_v (the modes' viscous
    damping, docs/nonlinear.md §12) are zero for an inviscid tank."""
    damp = None if box.damping is None else box.damping.tobytes()
    key = (id(box), float(dt), box.omega.tobytes(), damp)
    if key in _LIN_CACHE:
        return _LIN_CACHE[key]
    n = box.n_modes
    z = np.zeros(n)
    MI, L0, _, HN = tank_closure_numpy(box, z, z, np.zeros(3), dt, lam)
    C = np.zeros((6, n))
    Cv = np.zeros((6, n))
    Bv = np.zeros((n, n))
    h = eps * box.depth
    viscous = box.damping is not None and np.any(box.damping > 0)
    for i in range(n):
        e = np.zeros(n)
        e[i] = h
        Lp = tank_closure_numpy(box, e, z, np.zeros(3), dt, lam)[1]
        Lm = tank_closure_numpy(box, -e, z, np.zeros(3), dt, lam)[1]
        C[:, i] = (Lp - Lm) / (2 * h)
        if viscous:
            ev = e * box.omega[i]
            _, Lp, bp, _ = tank_closure_numpy(box, z, ev, np.zeros(3), dt, lam)
            _, Lm, bm, _ = tank_closure_numpy(box, z, -ev, np.zeros(3), dt, lam)
            Cv[:, i] = (Lp - Lm) / (2 * ev[i])
            Bv[:, i] = (bp - bm) / (2 * ev[i])
    out = (MI, L0, C, HN, Cv, Bv)
    _LIN_CACHE[key] = out
    return out


def tank_closure_numpy(box, beta_s, bd_s, omega, dt, lam, bdd_n=None):
    """Numpy reference of :func:`tank_closure_step` (``bdd_n`` None: :func:`tank_closure`)."""
    n = box.n_modes
    s = np.concatenate([beta_s, nm.potential_amplitudes(box, beta_s, bd_s)])
    acc = nm.acceleration(box, s)
    hg = 0.5 * dt * nm.damping_rates(box, acc.sf, acc.beta_dot)
    Dk = 1.0 / (1.0 + 0.25 * dt * dt * np.asarray(lam) + hg)
    bdd_n = np.zeros(n) if bdd_n is None else np.asarray(bdd_n, float)
    acc.b = Dk * (acc.b + hg * bdd_n)
    acc.H = Dk[:, None] * acc.H
    MI, L0 = nm._load_split(box, s, acc, np.asarray(omega, float))
    q4 = 0.25 * dt * dt
    G = acc.G
    rg = box.rho * box.g * q4
    L0[3] -= rg * G[:, 1] @ acc.b
    L0[4] += rg * G[:, 0] @ acc.b
    MI[3] -= rg * G[:, 1] @ acc.H
    MI[4] += rg * G[:, 0] @ acc.H
    return MI, L0, acc.b[:n], acc.H


# --------------------------------------------------------------------------- compiled march
@njit(cache=True, fastmath=False)
def _closure_consts(A12, B12, Q, Sa, Sx, W, V, U):
    """The constant parts of the step's 6 × 6 closure (docs/coupling.md §3), with
    T = T_b M_I the step's load map: M_a = T S_a, M_x = T S_x and K = I − M_a (A₆ Q_τ + M⁻¹) −
    M_x Q_τ = I − T W, L_c x + L_u u = T (V x + U u): W = S_a (A₆ Q_τ + M⁻¹) + S_x Q_τ (6 × 6),
    V = S_a A₆ + S_x (6 × n), U = S_a B₆ (6 × 12) — filled in place."""
    n = Q.shape[0]
    AQM = np.empty((6, 6))
    for i in range(6):
        for j in range(6):
            s = B12[6 + i, 6 + j]
            for k in range(n):
                s += A12[6 + i, k] * Q[k, 6 + j]
            AQM[i, j] = s
    for i in range(6):
        for j in range(6):
            s = 0.0
            for k in range(6):
                s += Sa[i, k] * AQM[k, j]
            for k in range(n):
                s += Sx[i, k] * Q[k, 6 + j]
            W[i, j] = s
        for j in range(n):
            s = Sx[i, j]
            for k in range(6):
                s += Sa[i, k] * A12[6 + k, j]
            V[i, j] = s
        for j in range(12):
            s = 0.0
            for k in range(6):
                s += Sa[i, k] * B12[6 + k, j]
            U[i, j] = s


@njit(cache=True, fastmath=False)
def _closure_matrix(Tb, MI, W, KLc, T6, K, piv):
    """T = T_b M_I and the LU of K = I − T W − K_lin (:func:`_closure_consts`; K_lin = ``KLc``
    the linear tanks' constant part, :func:`_linear_consts`), in place."""
    for i in range(6):
        for j in range(6):
            s = 0.0
            for k in range(6):
                s += Tb[i, k] * MI[k, j]
            T6[i, j] = s
    for i in range(6):
        for j in range(6):
            s = 1.0 if i == j else 0.0
            s -= KLc[i, j]
            for k in range(6):
                s -= T6[i, k] * W[k, j]
            K[i, j] = s
    nk._lu(K, piv)


@njit(cache=True, fastmath=False)
def _closure_rhs(T6, V, U, LcL, LuL, xc, uc, t0, y6, out):
    """out = t0 + T (V xc + U uc) + L_c,lin xc + L_u,lin uc: the closure's right-hand side
    (:func:`_closure_consts`, :func:`_linear_consts`); ``y6`` work (6)."""
    n = V.shape[1]
    for i in range(6):
        s = 0.0
        for j in range(n):
            s += V[i, j] * xc[j]
        for j in range(12):
            s += U[i, j] * uc[j]
        y6[i] = s
    for i in range(6):
        s = t0[i]
        for j in range(6):
            s += T6[i, j] * y6[j]
        for j in range(n):
            s += LcL[i, j] * xc[j]
        for j in range(12):
            s += LuL[i, j] * uc[j]
        out[i] = s


@njit(cache=True, fastmath=False)
def _linear_consts(A12, B12, Q, lt, KLc, LcL, LuL):
    """The linear tanks' closure in the step's 6 × 6 system (docs/coupling.md §3), constant:
    with M_a = Σ_t T_b,t M_q S_a,t, M_x = Σ_t T_b,t M_q S_x,t (body axes about CO; ``lt`` the
    packed :class:`~slosh_cli.kernels.tank_set.TankSet`, its MqA, MqX, Tb),
    K_lin = M_a (A₆ Q_τ + M⁻¹) + M_x Q_τ (6 × 6), L_c,lin = M_a A₆ + M_x (6 × n),
    L_u,lin = M_a B₆ (6 × 12) — filled in place (zeros without linear tanks)."""
    n = Q.shape[0]
    Ma = np.zeros((6, 6))
    Mx = np.zeros((6, n))
    for t_ in range(lt.Tb.shape[0]):
        for i in range(6):
            for j in range(6):
                s = 0.0
                for k in range(6):
                    s += lt.Tb[t_, i, k] * lt.MqA[t_, k, j]
                Ma[i, j] += s
            for j in range(n):
                s = 0.0
                for k in range(6):
                    s += lt.Tb[t_, i, k] * lt.MqX[t_, k, j]
                Mx[i, j] += s
    for i in range(6):
        for j in range(6):
            s = 0.0
            for k in range(6):
                aq = B12[6 + k, 6 + j]
                for r in range(n):
                    aq += A12[6 + k, r] * Q[r, 6 + j]
                s += Ma[i, k] * aq
            for r in range(n):
                s += Mx[i, r] * Q[r, 6 + j]
            KLc[i, j] = s
        for j in range(n):
            s = Mx[i, j]
            for k in range(6):
                s += Ma[i, k] * A12[6 + k, j]
            LcL[i, j] = s
        for j in range(12):
            s = 0.0
            for k in range(6):
                s += Ma[i, k] * B12[6 + k, j]
            LuL[i, j] = s


def march(ship, x, u_n, g_n, g_m, lf, tw, tables, prm, wv, wk, tk, ts, out, m0, m1, row0,
          linear=None, dp=None):  # fmt: skip
    """:func:`march_mixed` of one nonlinear tank alone (``linear`` None) or with the linear
    tanks ``linear`` = (modes, state, rows) of :func:`linear_pack`; ``dp`` = (DPParams,
    DPState, the DP history rows of this call's output rows) of
    :func:`slosh_cli.kernels.compiled.dp_arrays` (None: DP off)."""
    if linear is None:
        linear = no_linear(x.shape[1], x.shape[0], out[0].shape[0])
    if dp is None:
        dpp, dps, _, _ = cm.dp_arrays(None, 0, ship[5], np.zeros((x.shape[0], 6)),
                                      np.zeros((6, 6)))  # fmt: skip
        dp = (dpp, dps, np.zeros((out[0].shape[0], 0)))
    march_mixed(ship, x, u_n, g_n, g_m, lf, tw, tables, prm, wv, wk, tk, ts, out, m0, m1, row0,
                *linear, *dp)  # fmt: skip


@njit(cache=True, fastmath=False)
def march_mixed(ship, x, u_n, g_n, g_m, lf, tw, tables, prm, wv, wk, tk, ts, out, m0, m1, row0,
                lt, lst, lout, dpp, dps, DPR):  # fmt: skip
    """Steps m0 … m1 − 1 of the coupled ship + one nonlinear tank (module docstring), states
    updated in place. ``ship``: :data:`Ship`; ``x`` (n × ncol), ``u_n`` (12 × ncol) the state
    and input at t_m0; ``g_n``, ``g_m`` (12) the ship's nonlinear input at t_m0 and t_m0−1;
    ``lf`` (2 × 6) the LF pose at t_m0 and t_m0−1, ``tw`` (6 × ncol) the per-step wave loads at
    t_m0; ``tables`` = (tau (K × 6 or empty), tau_wf (K × 6 or empty), env (K × 4 or empty)) on
    the step grid; ``prm``: :func:`slosh_cli.kernels.compiled.pack_nonlinear`; ``wv``, ``wk``:
    the per-step wave loads' :data:`slosh_cli.kernels.compiled.WaveTable` and work arrays
    (:func:`slosh_cli.kernels.compiled._wave_loads`); ``tk``: :data:`NLTank`; ``ts`` = (β, β̇,
    β̈) (ncol × N each); ``out`` = (X, XD, XW, TT, IT, TL, BE, BD, ME, QT, TWV, stats) the output
    rows (step m + 1 a multiple of the stride goes to row (m + 1) // stride − row0): ship state,
    ẋ, WF column, tank load on the ship (body axes about CO), iterations, the tank's dynamic wall
    loads (tank axes), β, β̇, the validity measures
    (:data:`slosh_cli.kernels.nonlinear_tank.MEASURES`), q, the wave loads (τ1, τ2);
    ``stats`` = [iterations, max, unconverged, first non-finite step, step at which the loop
    paused for a DP allocation (the caller makes it, :meth:`slosh_cli.kernels.closed_loop.
    DPControl.allocate_paused`, sets it back to 0 and calls again from that step)]. The DP
    loop (``dpp``, ``dps`` :data:`slosh_cli.kernels.compiled.DPParams`, :data:`~slosh_cli.
    kernels.compiled.DPState`; ``DPR`` its history rows, rows as ``out``'s) as in
    :func:`slosh_cli.kernels.compiled.march_steps`: the thrust held over the step enters the
    linear step (H), the tank closure (as an input to the ship's acceleration, M⁻¹ w) and the
    accelerations; after the step the controller advances and makes the next step's load (the
    numpy reference: :func:`march_numpy` with :class:`~slosh_cli.kernels.closed_loop.
    DPControl`). The linear tanks of a
    mix (docs/nonlinear.md §13): ``lt`` their packed modes (:data:`slosh_cli.kernels.compiled.
    TankModes`), ``lst`` their states (:data:`~slosh_cli.kernels.compiled.TankState`, updated),
    ``lout`` = (TL, PR, frows, FE, FQ, nfield) their output rows as
    :func:`slosh_cli.kernels.compiled.march_steps` makes them (wall loads per tank, probes, the
    field rows' states); their closure is constant (:func:`_linear_consts`), their predictor
    loads τ0 enter each step's right-hand side, the modes are corrected with the new
    accelerations by :func:`slosh_cli.kernels.compiled._correct_predict` (every mode: the
    states are complete after every step)."""
    Phi, Pm, Q, A12, B12, dt, every, ncol, rtol, max_iter, wh_on, wh = ship
    tau, tau_wf, env = tables
    beta, bdot, bdd = ts
    X, XD, XW, TT, IT, TL, BE, BD, ME, QT, TWV, stats = out
    if stats[3] != 0 or stats[4] != 0:  # left the numbers, or waits for an allocation
        return
    # the DP loop: its packed arrays as locals (its helpers take them one by one: their counts)
    dpon = dpp.on
    wdp, lnow, dpH = dps.load, dps.load_now, dpp.H
    dp_obs, dp_units, dp_ref, dp_yaw, dp_dt, dp_f, dp_ut, dp_k, dp_ob, dp_oi, dp_sv, dp_us, \
        dp_m = _dp_start(dpp, dps, DPR, m0, every, row0)  # fmt: skip
    pause = False
    P, Sa, Sx, Tb, lam, upright, lin = tk
    MI_l, L0_l, C_l, HN_l, Cv_l, Bv_l = lin
    rate = P[20]  # the modes' viscous damping 2ζω [1/s] (the breaking model rests at rest)
    n = Phi.shape[0]
    N = beta.shape[1]
    q4 = 0.25 * dt * dt
    # ---- the call's constants: the closure's fixed parts, the WF column's whole closure
    W6 = np.empty((6, 6))
    V6 = np.empty((6, n))
    U6 = np.empty((6, 12))
    _closure_consts(A12, B12, Q, Sa, Sx, W6, V6, U6)
    T6 = np.empty((ncol, 6, 6))
    KL = np.empty((ncol, 6, 6))
    piv = np.empty((ncol, 6), dtype=np.int64)
    # ---- the linear tanks of a mix: their constant closure, their work arrays
    KLc = np.zeros((6, 6))
    LcL = np.zeros((6, n))
    LuL = np.zeros((6, 12))
    _linear_consts(A12, B12, Q, lt, KLc, LcL, LuL)
    TLl, PRl, frows, FE, FQ, nfield = lout
    eta_l, v_l, a_l, qc_last = lst.eta, lst.v, lst.a, lst.qc_last
    # _correct_predict takes the modes' arrays one by one (not the tuple: its reference counts)
    lt_Gq, lt_Dd, lt_lam, lt_two_zw = lt.Gq, lt.Dd, lt.lam, lt.two_zw
    lt_W0t, lt_W1t = lt.W0t, lt.W1t
    ncomp = lt.comp_off.shape[0]
    ntl = lt.Tb.shape[0]
    Mtot = lt.lam.shape[0]
    es_l = np.zeros((ncol, Mtot))
    vs_l = np.zeros((ncol, Mtot))
    t0t = np.zeros((ncol, ntl, 6))
    t0n = np.zeros((ncol, ntl, 6))
    qt = np.empty(6)
    nsx = lt.Sx.shape[2]
    if ncol > 1:  # the tank linearised at rest: M_I,0 fixed
        _closure_matrix(Tb, MI_l, W6, KLc, T6[1], KL[1], piv[1])
    Dl = np.empty(N)
    for i in range(N):
        Dl[i] = 1.0 / (1.0 + q4 * lam[i] + 0.5 * dt * rate[i])
    # ---- work arrays (no allocation in the step but the tank closure's own)
    g_new = np.empty(12)
    g_pred = np.empty(12)
    g_used = np.empty(12)
    dg = np.empty(12)
    wfv = np.zeros(6)
    meas = np.empty(5)
    mwork = np.empty((3, P[3].shape[1]))
    e = np.zeros(4)
    ut = np.empty((12, ncol))
    c_ = np.empty((n, ncol))
    xe = np.empty(n)
    qd = np.empty(n)
    tauT = np.empty((6, ncol))
    tw1 = np.zeros((6, ncol))
    nd = np.empty((6, ncol))
    lfp = np.zeros(6)
    om = np.empty(3)
    bsv = np.empty((ncol, N))
    bdsv = np.empty((ncol, N))
    bde = np.empty(N)
    bNv = np.empty((ncol, N))
    HNv = np.empty((ncol, N, 6))
    MI0 = np.empty((6, 6))
    L0v = np.empty((ncol, 6))
    t0 = np.empty(6)
    zero6 = np.zeros(6)
    y6 = np.empty(6)
    r6 = np.empty(6)
    d6 = np.empty(6)
    q = np.empty(6)
    xc = np.empty(n)
    uc = np.empty(12)
    # the wave table and work arrays as locals: _wave_loads takes them one by one
    wv_beta, wv_goff, wv_omega, wv_k, wv_cb, wv_sb, wv_are, wv_aim = wv[1:9]
    wv_grid, wv_Fre, wv_Fim, wv_D, wv_ddofs, wv_mirror, wv_ramp = wv[9:16]
    w1, w2, wzc, wzs, wrc, wrs, wtrack, wcr, wci, wpq = wk
    for m in range(m0, m1):
        # ---- the known input at t_{n+1}
        for c in range(ncol):
            for i in range(12):
                ut[i, c] = 0.0
        if tau.shape[0] > 0:
            for i in range(6):
                ut[6 + i, 0] += tau[m + 1, i]
        if ncol > 1 and tau_wf.shape[0] > 0:
            for i in range(6):
                ut[6 + i, 1] += tau_wf[m + 1, i]
        if wv.on:
            for i in range(6):
                lfp[i] = 2.0 * lf[0, i] - lf[1, i]
            r = wv_ramp[m + 1]
            if r != 0.0:
                if (m - m0) % ANCHOR == 0:
                    wtrack[0] = 0.0
                _wave_loads((m + 1) * dt, lfp[0], lfp[1], lfp[5], wv_beta, wv_goff, wv_omega,
                            wv_k, wv_cb, wv_sb, wv_are, wv_aim, wv_grid, wv_Fre, wv_Fim, wv_D,
                            wv_ddofs, wv_mirror, w1, w2, wzc, wzs, wrc, wrs, wtrack, wcr, wci,
                            wpq)  # fmt: skip
            else:
                wtrack[0] = 0.0
                w1[:] = 0.0
                w2[:] = 0.0
            for i in range(6):
                tw1[i, 0] = r * (w1[i] + w2[i])
                ut[6 + i, 0] += tw1[i, 0]
                if ncol > 1:
                    tw1[i, 1] = r * w1[i]
                    ut[6 + i, 1] += tw1[i, 1]
        if wh_on and ncol > 1:
            _wf_hold_input(wh, x, ut)
        for i in range(12):
            g_pred[i] = 2.0 * g_n[i] - g_m[i]
            ut[i, 0] += g_pred[i]
        # ---- the linear predictor
        for c in range(ncol):
            for i in range(n):
                s = 0.0
                for j in range(n):
                    s += Phi[i, j] * x[j, c]
                for j in range(12):
                    s += Pm[i, j] * u_n[j, c] + Q[i, j] * ut[j, c]
                if dpon and c == 0:  # the thrust, held over the step (zero-order hold)
                    for j in range(6):
                        s += dpH[i, j] * wdp[j]
                c_[i, c] = s
        # ---- the tank's predictors and closure, the 6 × 6 system per column
        for c in range(ncol):
            for i in range(N):
                bsv[c, i] = beta[c, i] + dt * bdot[c, i] + q4 * bdd[c, i]
                bdsv[c, i] = bdot[c, i] + 0.5 * dt * bdd[c, i]
                bde[i] = bdot[c, i] + dt * bdd[c, i]  # β̇ at t_{n+1} to O(Δt²)
            if c == 0:
                om[0] = c_[9, 0]
                om[1] = -c_[10, 0]
                om[2] = -c_[11, 0]
                MI, L0, bN, HN = tank_closure_step(P, bsv[0], bde, om, dt, lam, bdd[0])
                for i in range(6):
                    L0v[0, i] = L0[i]
                    for j in range(6):
                        MI0[i, j] = MI[i, j]
                for i in range(N):
                    bNv[0, i] = bN[i]
                    for k in range(6):
                        HNv[0, i, k] = HN[i, k]
                _closure_matrix(Tb, MI0, W6, KLc, T6[0], KL[0], piv[0])
            else:  # the WF column: the linear model, the tank linearised at rest
                for i in range(6):
                    s = L0_l[i]
                    for j in range(N):
                        s += C_l[i, j] * bsv[c, j] + Cv_l[i, j] * bde[j]
                    L0v[c, i] = s
                for i in range(N):  # β̈ = D(−Λβ* + ½Δt γ β̈_n + H₀ q) + B_v β̇_e (viscous γ implicit)
                    s = 0.0
                    for j in range(N):
                        s += Bv_l[i, j] * bde[j]
                    hg = 0.5 * dt * rate[i]
                    bNv[c, i] = s + (hg * bdd[c, i] - lam[i] * bsv[c, i]) * Dl[i]
                    for k in range(6):
                        HNv[c, i, k] = HN_l[i, k]
            for i in range(6):
                s = 0.0
                for j in range(6):
                    s += Tb[i, j] * (L0v[c, j] - upright[j])
                t0[i] = s
            if ncomp > 0:  # the linear tanks' predictor loads τ0 = Σ_t T_b (W0 η* + W1 η̇*)
                if m == m0:  # later steps: made by the previous step's correction
                    _predict(eta_l[c], v_l[c], a_l[c], es_l[c], vs_l[c], dt, lt.c1, 0.5 * dt)
                    for t_ in range(ntl):
                        for i in range(6):
                            t0t[c, t_, i] = 0.0
                    for cc in range(ncomp):
                        o, e_ = lt.comp_off[cc], lt.comp_off[cc] + lt.comp_nm[cc]
                        s6 = _dot6(lt.W0t, es_l[c], o, e_)
                        if lt.damped:
                            s6 += _dot6(lt.W1t, vs_l[c], o, e_)
                        for i in range(6):
                            t0t[c, lt.comp_tank[cc], i] += s6[i]
                else:
                    for t_ in range(ntl):
                        for i in range(6):
                            t0t[c, t_, i] = t0n[c, t_, i]
                for t_ in range(ntl):
                    for i in range(6):
                        s = 0.0
                        for j in range(6):
                            s += lt.Tb[t_, i, j] * t0t[c, t_, j]
                        t0[i] += s
            for i in range(n):
                xc[i] = c_[i, c]
            for i in range(12):
                uc[i] = ut[i, c]
            if dpon and c == 0:  # the thrust in the ship's acceleration: M_a M⁻¹ w
                for i in range(6):
                    uc[6 + i] += wdp[i]
            _closure_rhs(T6[c], V6, U6, LcL, LuL, xc, uc, t0, y6, r6)
            nk._solve(KL[c], piv[c], r6, d6)
            for i in range(6):
                tauT[i, c] = d6[i]
        for c in range(ncol):  # x_{n+1} with the tank loads
            for i in range(n):
                s = c_[i, c]
                for j in range(6):
                    s += Q[i, 6 + j] * tauT[j, c]
                c_[i, c] = s
        # ---- the ship's nonlinear input (total column), the closure kept exact: the step's
        # sensitivity applied to each change of the input, δτ = K⁻¹ T (V Q δg + U δg),
        # δx = Q δg + Q_τ δτ (never formed as a matrix)
        if env.shape[0] > 0:
            for i in range(4):
                e[i] = env[m + 1, i]
        for i in range(12):
            g_used[i] = g_pred[i]
        k_iter = 0
        while True:
            if ncol > 1:
                for i in range(6):
                    wfv[i] = c_[6 + i, 1]
            for i in range(n):
                xe[i] = c_[i, 0]
            ship_nonlinear(xe, e[0], e[1], e[2], e[3], wfv, prm, g_new)
            k_iter += 1
            for i in range(12):
                dg[i] = g_new[i] - g_used[i]
            for i in range(n):
                s = 0.0
                for j in range(12):
                    s += Q[i, j] * dg[j]
                qd[i] = s
            _closure_rhs(T6[0], V6, U6, LcL, LuL, qd, dg, zero6, y6, r6)
            nk._solve(KL[0], piv[0], r6, d6)
            err = 0.0
            scale = 0.0
            for i in range(n):
                s = qd[i]
                for j in range(6):
                    s += Q[i, 6 + j] * d6[j]
                c_[i, 0] += s
                if i < 12:
                    if abs(s) > err:
                        err = abs(s)
                    if abs(c_[i, 0]) > scale:
                        scale = abs(c_[i, 0])
            for i in range(6):
                tauT[i, 0] += d6[i]
            for i in range(12):
                g_used[i] = g_new[i]
            if err <= rtol * scale or err == 0.0:
                break
            if k_iter >= max_iter:
                stats[2] += 1
                break
        stats[0] += k_iter
        if k_iter > stats[1]:
            stats[1] = k_iter
        for i in range(12):
            ut[i, 0] += g_used[i] - g_pred[i]
        for c in range(ncol):
            for i in range(6):
                ut[6 + i, c] += tauT[i, c]
        # ---- the accelerations, the tank's correction
        for c in range(ncol):
            for i in range(6):
                s = 0.0
                for j in range(n):
                    s += A12[6 + i, j] * c_[j, c]
                for j in range(12):
                    s += B12[6 + i, j] * ut[j, c]
                if dpon and c == 0:
                    for j in range(6):
                        s += B12[6 + i, 6 + j] * wdp[j]
                nd[i, c] = s
        out_row = (m + 1) % every == 0
        row = (m + 1) // every - row0
        if dpon:  # DP: the observer and actuators over the step, the control for the next one
            _dp_advance(dp_obs, dp_units, dp_ob, dp_oi, dp_sv, dp_us, dp_m)
            if _dp_command(dp_ref, dp_obs, dp_units, dp_yaw, dp_f, dp_ut, dp_k, dp_sv, dp_us,
                           c_[0, 0], c_[1, 0], c_[5, 0], c_[6, 0], c_[7, 0],
                           c_[11, 0]) or _dp_saturated(dpp, dps):  # fmt: skip
                _dp_finish(dp_dt, dp_units, dp_obs, dp_f, dp_ut, dp_sv, dp_us, DPR,
                           row if out_row else -1)  # fmt: skip
            else:  # the allocation needs the reference's linear program: this step ends the call
                pause = True
        for c in range(ncol):
            for i in range(6):
                s = 0.0
                for j in range(6):
                    s += Sa[i, j] * nd[j, c]
                for j in range(n):
                    s += Sx[i, j] * c_[j, c]
                q[i] = s
            for i in range(N):
                a = bNv[c, i]
                for k in range(6):
                    a += HNv[c, i, k] * q[k]
                beta[c, i] = bsv[c, i] + q4 * a
                bdot[c, i] = bdsv[c, i] + 0.5 * dt * a
                bdd[c, i] = a
            if c == 0 and out_row:
                for i in range(6):
                    s = L0v[0, i] - upright[i]
                    for j in range(6):
                        s += MI0[i, j] * q[j]
                    TL[row, i] = s
                    QT[row, i] = q[i]
        if ncomp > 0:  # the linear tanks corrected with the new accelerations
            for c in range(ncol):
                for t_ in range(ntl):
                    for i in range(6):
                        t0n[c, t_, i] = 0.0
                for t_ in range(ntl):
                    for i in range(6):  # q_t = S_a ν̇ + S_x x of tank t
                        s = 0.0
                        for j in range(6):
                            s += lt.Sa[t_, i, j] * nd[j, c]
                        for j in range(nsx):
                            s += lt.Sx[t_, i, j] * c_[j, c]
                        qt[i] = s
                    if c == 0 and out_row:  # its wall loads, tank axes
                        for i in range(6):
                            s = t0t[0, t_, i]
                            for j in range(6):
                                s += lt.MqA[t_, i, j] * nd[j, 0]
                            for j in range(nsx):
                                s += lt.MqX[t_, i, j] * c_[j, 0]
                            TLl[row, t_, i] = s
                    for cc in range(ncomp):
                        if lt.comp_tank[cc] != t_:
                            continue
                        for i in range(6):
                            s = 0.0
                            for j in range(6):
                                s += lt.comp_S[cc, i, j] * qt[j]
                            qc_last[cc, i, c] = s
                        o = lt.comp_off[cc]
                        _correct_predict(eta_l[c], v_l[c], a_l[c], es_l[c], vs_l[c], qt, o,
                                         o + lt.comp_nm[cc], lt.damped, dt, lt_Gq, lt_Dd, lt_lam,
                                         lt_two_zw, lt_W0t, lt_W1t, lt.bb, lt.c1,
                                         t0n[c, t_])  # fmt: skip
        # ---- advance
        for c in range(ncol):
            for i in range(n):
                x[i, c] = c_[i, c]
            for i in range(12):
                u_n[i, c] = ut[i, c]
        for i in range(12):
            g_m[i] = g_n[i]
            g_n[i] = g_used[i]
        if wv.on:
            for c in range(ncol):
                for i in range(6):
                    tw[i, c] = tw1[i, c]
            for i in range(6):
                lf[1, i] = lf[0, i]
            _lf_pose_c(x, ncol, lf[0])
        if out_row:
            for i in range(12):
                X[row, i] = x[i, 0]
                s = 0.0
                for j in range(n):
                    s += A12[i, j] * x[j, 0]
                for j in range(12):
                    s += B12[i, j] * ut[j, 0]
                if dpon:  # with the thrust at that instant
                    for j in range(6):
                        s += B12[i, 6 + j] * lnow[j]
                XD[row, i] = s
                if ncol > 1:
                    XW[row, i] = x[i, 1]
            for i in range(6):
                TT[row, i] = tauT[i, 0]
            IT[row] = k_iter
            for i in range(N):
                BE[row, i] = beta[0, i]
                BD[row, i] = bdot[0, i]
            _row_measures(P, beta[0], bdot[0], meas, mwork)
            for i in range(5):
                ME[row, i] = meas[i]
            if wv.on:
                for i in range(6):
                    w1_ = tw[i, 1] if ncol > 1 else tw[i, 0]
                    TWV[row, i] = w1_
                    TWV[row, 6 + i] = tw[i, 0] - w1_
            if ncomp > 0:  # the linear tanks' probes and field rows
                e0 = eta_l[0]
                for r_ in range(lt.PRe.shape[0]):
                    s = _rowdot(lt.PRe[r_], e0)
                    for cc in range(ncomp):
                        for i in range(6):
                            s += lt.PRq[r_, cc, i] * qc_last[cc, i, 0]
                    PRl[row, r_] = s
                if ((m + 1) // every) % lt.field_every == 0:
                    jf = nfield[0]
                    frows[jf] = (m + 1) // every
                    for kk in range(Mtot):
                        FE[jf, kk] = e0[kk]
                    for cc in range(ncomp):
                        for i in range(6):
                            FQ[jf, cc, i] = qc_last[cc, i, 0]
                    nfield[0] = jf + 1
        finite = True
        for i in range(12):
            if not np.isfinite(x[i, 0]):
                finite = False
        for i in range(N):
            if not np.isfinite(beta[0, i]):
                finite = False
        if not finite:
            stats[3] = m + 1
            return
        if pause:  # the caller makes the allocation and calls again from step m + 1
            stats[4] = m + 1
            dps.flag[0] = 1
            return


@njit(cache=True, fastmath=False)
def _lf_pose_c(x, ncol, out):
    """η_LF = η − η_WF (:func:`slosh_cli.kernels.step.lf_pose`)."""
    for i in range(6):
        out[i] = x[i, 0]
    if ncol < 2:
        return
    c = np.cos(x[5, 0])
    s = np.sin(x[5, 0])
    out[0] -= c * x[0, 1] - s * x[1, 1]
    out[1] -= s * x[0, 1] + c * x[1, 1]
    for i in range(2, 6):
        out[i] -= x[i, 1]


@njit(cache=True, fastmath=False)
def _row_measures(P, beta, bd, out, work):
    """The validity measures of the surface β moving at β̇ (:data:`slosh_cli.kernels.
    nonlinear_tank.MEASURES`) into ``out``; ``work`` (3 × M) for ζ, ζ_x, ζ_y."""
    F = P[3]
    n, m = F.shape
    zeta, zx, zy = work[0], work[1], work[2]
    for j in range(m):
        zeta[j] = 0.0
        zx[j] = 0.0
        zy[j] = 0.0
    for i in range(n):
        for j in range(m):
            zeta[j] += beta[i] * F[i, j]
            zx[j] += beta[i] * P[4][i, j]
            zy[j] += beta[i] * P[5][i, j]
    nk._measures(P, beta, bd, zeta, zx, zy, out)


# --------------------------------------------------------------------------- numpy reference
def march_numpy(ship, x, u_n, g_n, g_m, tables, g, tanks, states, m0, m1, waves=None,
                lf=None, linear=None, dp=None):  # fmt: skip
    """Numpy reference of :func:`march` for any number of tanks: ``g(x12, vc, bc, vw, bw, wf)``
    the ship's nonlinear input (:func:`slosh_cli.kernels.compiled.nonlinear_function`),
    ``tanks``: a list of (box, Sa, Sx, Tb, lam, upright), ``states``: per tank (β, β̇, β̈)
    (ncol × N each), updated in place; ``waves(k, eta_lf) -> (τ1, τ2)`` per-step wave loads at
    the LF pose (``lf`` = [η_LF at t_n, at t_n−1], updated) or None; ``linear``: the linear
    tanks of the same ship (:class:`slosh_cli.kernels.tank_set.TankSet`, prepared for this
    step and started; None: none), stepped in the same step (:func:`linear_closure`). Returns
    the rows of every step m0 + 1 … m1: dict of lists (x, xdot, x_wf, tau_tanks, iterations,
    per tank: wall loads, β, β̇, q; per-step wave loads); the linear tanks record their output
    rows themselves (:meth:`~slosh_cli.kernels.tank_set.TankSet.record`, row (m + 1) // stride).
    ``dp``: the DP loop, a dict {"ctl": the controller
    (:class:`slosh_cli.kernels.closed_loop.DPControl`), "H": the step's matrix of a load held
    over it (P + Q), "t0": the start time [s], "y", "w": its last measurement and the load it
    holds over the coming step}, updated in place: as in the vessel kernel's loop
    (:class:`slosh_cli.kernels.step.Kernel`), w enters the step through H w and the ship's
    acceleration through M⁻¹ w (the tanks' closure with it), and after the step the
    controller advances and gives the next load."""
    Phi, Pm, Q, A12, B12, dt, every, ncol, rtol, max_iter, wh_on, wh = ship
    tau, tau_wf, env = tables
    A6, B6 = A12[6:12], B12[6:12]
    Minv = B12[6:12, 6:12]
    Qtau = Q[:, 6:12]
    rows = {
        "x": [],
        "xdot": [],
        "x_wf": [],
        "tau_tanks": [],
        "iterations": [],
        "tau_waves": [],
        "tanks": [{"wall_loads": [], "beta": [], "beta_dot": [], "q": []} for _ in tanks],
    }
    stats = [0, 0, 0, 0]
    for m in range(m0, m1):
        ut = np.zeros((12, ncol))
        if len(tau):
            ut[6:, 0] += tau[m + 1]
        if ncol > 1 and len(tau_wf):
            ut[6:, 1] += tau_wf[m + 1]
        tw1 = None
        if waves is not None:
            w1, w2 = waves(m + 1, 2.0 * lf[0] - lf[1])
            tw1 = np.zeros((6, ncol))
            tw1[:, 0] = np.asarray(w1) + np.asarray(w2)
            if ncol > 1:
                tw1[:, 1] = w1
            ut[6:] += tw1
        if wh_on and ncol > 1:  # the WF run's hold on its state at t_n
            ut[6:, 1] -= wh @ x[:12, 1]
        g_pred = 2.0 * g_n - g_m
        ut[:, 0] += g_pred
        c_ = Phi @ x + Pm @ u_n + Q @ ut
        wc = np.zeros((6, ncol))
        if dp is not None:  # the DP load held over the step
            c_[:, 0] += dp["H"] @ dp["w"]
            wc[:, 0] = dp["w"]
        tauT = np.zeros((6, ncol))
        keep = []
        for c in range(ncol):
            Ma = np.zeros((6, 6))
            Mx = np.zeros((6, x.shape[0]))
            t0 = np.zeros(6)
            per = []
            for (box, Sa, Sx, Tb, lam, upright), (be, bd_, bdd_) in zip(tanks, states,
                                                                       strict=True):  # fmt: skip
                bs = be[c] + dt * bd_[c] + 0.25 * dt * dt * bdd_[c]
                bds = bd_[c] + 0.5 * dt * bdd_[c]
                bde = bd_[c] + dt * bdd_[c]
                om = np.array([c_[9, c], -c_[10, c], -c_[11, c]])
                if c == 0:
                    MI, L0, bN, HN = tank_closure_numpy(box, bs, bde, om, dt, lam, bdd_[c])
                else:  # the WF column: the linear model, the tank linearised at rest
                    MI_l, L0_l, C_l, HN_l, Cv_l, Bv_l = linearised(box, dt, lam)
                    MI, L0 = MI_l, L0_l + C_l @ bs + Cv_l @ bde
                    hg = 0.5 * dt * (0.0 if box.damping is None else 2 * box.damping * box.omega)
                    bN = (hg * bdd_[c] - lam * bs) / (1.0 + 0.25 * dt * dt * lam + hg) + Bv_l @ bde
                    HN = HN_l
                Ma = Ma + Tb @ MI @ Sa
                Mx = Mx + Tb @ MI @ Sx
                t0 = t0 + Tb @ (L0 - upright)
                per.append((bs, bds, bN, HN, MI, L0))
            if linear is not None:
                Ma, Mx, t0 = linear_closure(linear, c, Ma, Mx, t0)
            Km = np.eye(6) - Ma @ (A6 @ Qtau + Minv) - Mx @ Qtau
            Lc = Ma @ A6 + Mx
            Lu = Ma @ B6
            tauT[:, c] = np.linalg.solve(Km, t0 + Lc @ c_[:, c] + Lu @ ut[:, c]
                                         + Ma @ (Minv @ wc[:, c]))  # fmt: skip
            keep.append((per, Km, Lc, Lu))
        xn = c_ + Qtau @ tauT
        e = env[m + 1] if len(env) else np.zeros(4)
        _, Km, Lc, Lu = keep[0]
        Tg = np.linalg.solve(Km, Lc @ Q + Lu)
        Xg = Q + Qtau @ Tg
        g_used = g_pred.copy()
        k_iter = 0
        while True:
            wfv = xn[6:12, 1].tolist() if ncol > 1 else [0.0] * 6
            g_new = np.array(g(xn[:12, 0].tolist(), *e.tolist(), wfv))
            k_iter += 1
            d = g_new - g_used
            dx = Xg @ d
            xn[:, 0] += dx
            tauT[:, 0] += Tg @ d
            g_used = g_new
            err = float(np.max(np.abs(dx[:12])))
            if err <= rtol * float(np.max(np.abs(xn[:12, 0]))) or err == 0.0:
                break
            if k_iter >= max_iter:
                stats[2] += 1
                break
        stats[0] += k_iter
        stats[1] = max(stats[1], k_iter)
        ut[:, 0] += g_used - g_pred
        ut[6:] += tauT
        nd = A6 @ xn + B6 @ ut + Minv @ wc
        out_row = (m + 1) % every == 0
        for c in range(ncol):
            per = keep[c][0]
            for t_, ((_box, Sa, Sx, _Tb, _lam, upright), (be, bd_, bdd_)) in enumerate(
                zip(tanks, states, strict=True)
            ):
                bs, bds, bN, HN, MI, L0 = per[t_]
                q = Sa @ nd[:, c] + Sx @ xn[:, c]
                a = bN + HN @ q
                be[c] = bs + 0.25 * dt * dt * a
                bd_[c] = bds + 0.5 * dt * a
                bdd_[c] = a
                if c == 0 and out_row:
                    rt = rows["tanks"][t_]
                    rt["wall_loads"].append(MI @ q + L0 - upright)
                    rt["beta"].append(be[0].copy())
                    rt["beta_dot"].append(bd_[0].copy())
                    rt["q"].append(q)
            if linear is not None:  # the linear tanks corrected with the new accelerations
                linear.correct(c, nd[:, c], xn[:, c])
        if linear is not None and out_row:
            linear.record((m + 1) // every)
        x[:] = xn
        u_n[:] = ut
        g_m[:] = g_n
        g_n[:] = g_used
        if waves is not None:
            lf[1] = lf[0]
            lf[0] = _lf_pose(xn, ncol)
        un = ut[:, 0]
        if dp is not None:  # the controller advances and gives the load of the next step
            ctl = dp["ctl"]
            ctl.advance(dp["y"])
            xl = xn[:12, 0].tolist()
            dp["y"] = [xl[0], xl[1], xl[5]]
            row = (m + 1) // every if out_row else -1
            load = ctl.control(dp["t0"] + (m + 1) * dt, dp["y"], [xl[6], xl[7], xl[11]], row)
            dp["w"] = np.asarray(load, float)
            un = un.copy()
            un[6:] += ctl.load_now
        if out_row:
            rows["x"].append(xn[:12, 0].copy())
            rows["xdot"].append(A12 @ xn[:, 0] + B12 @ un)
            rows["x_wf"].append(xn[:12, 1].copy() if ncol > 1 else np.zeros(12))
            rows["tau_tanks"].append(tauT[:, 0].copy())
            rows["iterations"].append(k_iter)
            if tw1 is not None:
                w1_ = tw1[:, 1] if ncol > 1 else tw1[:, 0]
                rows["tau_waves"].append(np.concatenate([w1_, tw1[:, 0] - w1_]))
        if not np.isfinite(xn[:12, 0]).all():
            stats[3] = m + 1
            break
    rows["stats"] = stats
    return rows


def linear_closure(linear, col: int, Ma, Mx, t0, start: bool = False):
    """The linear tanks' closure added to the step's: (M_a + M_a,lin, M_x + M_x,lin, τ0 +
    τ0,lin) with the constant Newmark-step sensitivities M_a,lin (6 × 6), M_x,lin (6 × n) of
    ``linear`` (:class:`slosh_cli.kernels.tank_set.TankSet`, body axes about CO) and its
    per-step τ0,lin from the predictors of column ``col`` (docs/coupling.md §3: τ_T = τ0 +
    M_a ν̇_{n+1} + M_x x_{n+1} is additive over tanks); ``start``: the instantaneous
    sensitivities and the tanks' loads at t0 instead (no step)."""
    if start:
        return Ma + linear.M_a0, Mx + linear.M_x0, t0 + linear.initial_load(col)
    return Ma + linear.M_a, Mx + linear.M_x, t0 + linear.predict(col)


def _lf_pose(x, ncol):
    eta = x[:6, 0].copy()
    if ncol < 2:
        return eta
    ew = x[:6, 1]
    c, s = np.cos(eta[5]), np.sin(eta[5])
    eta[0] -= c * ew[0] - s * ew[1]
    eta[1] -= s * ew[0] + c * ew[1]
    eta[2:] -= ew[2:]
    return eta


# --------------------------------------------------------------------------- the start
def start_numpy(ship, x0, u0, tanks, states, linear=None):
    """The consistent start at t0: the tank load τ_T (6 × ncol) and the tanks' β̈ from the
    instantaneous relation (no step: D = 1) with the ship's ν̇ — the 6 × 6 system with the
    instantaneous inertia. ``u0`` (12 × ncol) the known input without the tanks (updated:
    τ_T added); ``states`` per tank (β, β̇, β̈) updated in place; ``linear`` the linear tanks
    (:func:`march_numpy`; started: their loads at t0 and instantaneous sensitivities in the
    system, then their consistent accelerations)."""
    A12, B12, ncol = ship.A12, ship.B12, ship.ncol
    A6, B6 = A12[6:12], B12[6:12]
    Minv = B12[6:12, 6:12]
    tT = np.zeros((6, ncol))
    for c in range(ncol):
        Ma = np.zeros((6, 6))
        Mx = np.zeros((6, x0.shape[0]))
        t0 = np.zeros(6)
        per = []
        for (box, Sa, Sx, Tb, lam, upright), (be, bd_, _) in zip(tanks, states, strict=True):
            om = np.array([x0[9, c], -x0[10, c], -x0[11, c]])
            MI, L0, bN, HN = tank_closure_numpy(box, be[c], bd_[c], om, 0.0, lam)
            Ma += Tb @ MI @ Sa
            Mx += Tb @ MI @ Sx
            t0 += Tb @ (L0 - upright)
            per.append((bN, HN))
        if linear is not None:
            Ma, Mx, t0 = linear_closure(linear, c, Ma, Mx, t0, start=True)
        K0 = np.eye(6) - Ma @ Minv
        tT[:, c] = np.linalg.solve(K0, t0 + Ma @ (A6 @ x0[:, c] + B6 @ u0[:, c]) + Mx @ x0[:, c])
        nd = A6 @ x0[:, c] + B6 @ u0[:, c] + Minv @ tT[:, c]
        for (_box, Sa, Sx, _Tb, _lam, _up), (_be, _bd, bdd_), (bN, HN) in zip(
            tanks, states, per, strict=True
        ):
            bdd_[c] = bN + HN @ (Sa @ nd + Sx @ x0[:, c])
    u0[6:] += tT
    if linear is not None:
        linear.begin(x0, A6 @ x0 + B6 @ u0)
    return tT


# --------------------------------------------------------------------------- set-up helpers
def ship_of(ls, output_every: int = 1, ncol: int = 1, rtol: float = 1e-5,
            max_iter: int = 20, hold=None) -> Ship:  # fmt: skip
    """:data:`Ship` of a :class:`slosh_cli.kernels.step.LinearStep` ``ls``; ``hold`` the WF
    run's hold H (6 × 12, :func:`slosh_cli.vessel.dynamics.wf_hold`; default none)."""
    wh = np.zeros((6, 12)) if hold is None else np.ascontiguousarray(hold, dtype=float)
    return Ship(np.ascontiguousarray(ls.Phi), np.ascontiguousarray(ls.P),
                np.ascontiguousarray(ls.Q), np.ascontiguousarray(ls.A[:12]),
                np.ascontiguousarray(ls.B[:12]), float(ls.dt), int(output_every), int(ncol),
                float(rtol), int(max_iter), bool(np.any(wh != 0.0)), wh)  # fmt: skip


def tank_of(box, position, n_states: int, compiled: bool = True, dt: float = 0.0):
    """One tank of the step: :data:`NLTank` (``compiled``: the basis packed, the linearisation
    at rest for the step ``dt`` [s], :func:`linearised`) or the reference's tuple (box, S_a, S_x,
    T_b, Λ, L_upright), for a tank whose bottom centre is at ``position`` [m, body axes] in a
    ship of ``n_states`` states."""
    S_a, S_x = motion_maps(position, box.g, n_states)
    T_b = load_map(position)
    lam = np.ascontiguousarray(box.omega**2)
    up = nm.hydrostatic(box)
    if compiled:
        lin = tuple(np.ascontiguousarray(a) for a in linearised(box, dt, lam))
        return NLTank(nk.pack(box), S_a, np.ascontiguousarray(S_x), T_b, lam, up, lin)
    return (box, S_a, S_x, T_b, lam, up)


def outputs_of(n_out: int, n_modes: int) -> tuple:
    """The output arrays of :func:`march` for ``n_out`` rows (row 0 = the start, filled by the
    caller)."""
    z = np.zeros
    return (z((n_out, 12)), z((n_out, 12)), z((n_out, 12)), z((n_out, 6)),
            z(n_out, dtype=np.int64), z((n_out, 6)), z((n_out, n_modes)), z((n_out, n_modes)),
            z((n_out, 5)), z((n_out, 6)), z((n_out, 12)), z(5, dtype=np.int64))  # fmt: skip


def wave_work(wv) -> tuple:
    """The work arrays of :func:`slosh_cli.kernels.compiled._wave_loads` for the wave table
    ``wv`` (:data:`slosh_cli.kernels.compiled.WaveTable`) and a step ``dt`` (rc, rs set by
    :func:`wave_turns`), as its :data:`~slosh_cli.kernels.compiled.Work` tuple."""
    nw = wv.omega.size
    e = np.empty
    return cm.Work(np.zeros(6), np.zeros(6), e(nw), e(nw), e(nw), e(nw), np.zeros(3), e(nw),
                   e(nw), e((4, 6)))  # fmt: skip


def wave_turns(wk, wv, dt: float) -> None:
    """The per-step turns e^{iω_j Δt} of the phasors (``wk.rc``, ``wk.rs``)."""
    wk.rc[:] = np.cos(wv.omega * dt)
    wk.rs[:] = np.sin(wv.omega * dt)


# --------------------------------------------------------------------------- linear tanks, packed
def linear_pack(linear, ncol: int, n_rows: int) -> tuple:
    """The compiled loop's form of the linear tanks ``linear`` (a prepared, started
    :class:`slosh_cli.kernels.tank_set.TankSet`): (modes, state, rows) for :func:`march` — the
    packed modes (:data:`slosh_cli.kernels.compiled.TankModes`, every mode stepped by
    :func:`slosh_cli.kernels.compiled._correct_predict`), their states (:data:`~slosh_cli.
    kernels.compiled.TankState`; :meth:`~slosh_cli.kernels.tank_set.TankSet.unpack` takes
    them back) and output rows for ``n_rows`` rows (:func:`linear_rows`)."""
    pk = linear.pack(ncol)
    dt = float(linear.dt)
    fe = int(linear.field_every)
    modes = cm.TankModes(*(pk[k] for k in _PACKED), BETA * dt * dt, (0.5 - BETA) * dt * dt, fe,
                         bool(np.any(pk["two_zw"] != 0.0)))  # fmt: skip
    state = cm.TankState(pk["eta"], pk["v"], pk["a"], pk["qc_last"])
    return modes, state, linear_rows(modes, n_rows), pk


def linear_rows(modes, n_rows: int) -> tuple:
    """Output rows of the linear tanks for ``n_rows`` rows of one call: (TL (rows × tanks × 6),
    PR (rows × probes), frows, FE (field rows × modes), FQ (field rows × components × 6),
    nfield (1))."""
    nf = n_rows // max(int(modes.field_every), 1) + 2
    z = np.zeros
    return (z((n_rows, modes.Tb.shape[0], 6)), z((n_rows, modes.PRe.shape[0])),
            z(nf, np.int64), z((nf, modes.lam.size)), z((nf, modes.comp_off.size, 6)),
            z(1, np.int64))  # fmt: skip


def no_linear(ncol: int, n: int, n_rows: int) -> tuple:
    """:func:`linear_pack` of no linear tanks (empty arrays of the loop's shapes)."""
    pk = _no_tanks(ncol, n)
    modes = cm.TankModes(*(pk[k] for k in _PACKED), 0.0, 0.0, 1, False)
    state = cm.TankState(pk["eta"], pk["v"], pk["a"], pk["qc_last"])
    return modes, state, linear_rows(modes, 0)
