"""The vessel kernel's step loop compiled with numba (docs/performance.md "Compiled kernel").

The same arithmetic as :meth:`slosh_cli.kernels.step.Kernel.march` (its pure-numpy loop is
the reference; tests/coupling/kernels/test_compiled.py holds them equal to round-off): linear step,
monolithic tank closure, nonlinear iteration, per-step wave loads at the LF pose, Newmark
update of every modal tank component — fused into one loop over the steps of a block, with no
Python between steps. It runs ship-only, coupled and uncoupled runs whose tanks use the modal
solver, and the DP closed loop (its saturated allocation's linear program too,
:mod:`slosh_cli.kernels.alloc_lp`); directly-solved tanks take the reference loop.

:func:`nonlinear` is THE compiled implementation of the model's nonlinear input
u_nl = [J(η)ν − ν, τ_nl] (:func:`slosh_cli.vessel.dynamics.nonlinear_input`, its numpy
reference): Coriolis–centripetal terms (Fossen 2011 eq. 3.56 form) on ν_LF and ν_r,LF, current
cross-flow drag (Faltinsen 1990 ch. 5), Blendermann (1994) wind loads, D_L ν_c, quadratic roll
damping, and the zyx kinematics (Fossen 2011 eqs. 2.18, 2.28). Its parameters are packed by
:func:`pack_nonlinear`.

Every kernel states its ``fastmath`` flag (tests/kernels/test_flags.py). numba gives a function
that does not state it the flag of the caller that compiles it first, and keeps that version for
every later caller and in its cache: the helpers shared by this loop (fast-math) and the
nonlinear step's (:mod:`slosh_cli.kernels.nonlinear_coupled`, without) — the DP loop, the ship's
nonlinear input, the allocation's linear program — then changed their rounding with the order in
which a process (or the cache's history) compiled the two loops, and a saturated DP run's
history by 1e-4 of its scale. Those here and in :mod:`~slosh_cli.kernels.alloc_lp` are
fast-math, as this loop compiled them; the nonlinear tank's and the nonlinear step's are not.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

from slosh_cli.environment.wind import OFFSHORE_SUPPLY_VESSEL
from slosh_cli.kernels import alloc_lp

try:  # numba is a dependency; the import is guarded so that a broken install falls back
    from numba import njit

    AVAILABLE = True
except ImportError:  # pragma: no cover - exercised only without numba
    AVAILABLE = False

    def njit(*args, **kwargs):
        def wrap(f):
            return f

        return wrap if not (args and callable(args[0])) else args[0]


# --------------------------------------------------------------------------- nonlinear terms
#: layout of the packed parameters of :func:`nonlinear` (offsets into the vector)
_FLAGS, _MRB, _ACOR, _DL, _CUR, _WIND = 0, 8, 44, 80, 92, 96
_SIZE = 112


def pack_nonlinear(p) -> np.ndarray:
    """The parameters of :func:`nonlinear` as one float vector: flags (Coriolis, current, wind,
    D_L on ν_c, b44q [N m s²/rad²]), M_RB and A_cor (6 × 6, row-major), the first two columns of
    D_L, the current coefficients (−½ρ c_x A_F, −½ρ c_y A_L/L, L) and the wind data (A_F, A_L,
    L_oa, ρ_air, s_L/L, h_L, A_F/A_L, CD_t, CD_lAF(0), CD_lAF(π), δ, κ) of ``p``
    (:class:`slosh_cli.vessel.dynamics.VesselParams`)."""

    v = np.zeros(_SIZE)
    cur, wnd = p.current, p.wind
    v[0] = 1.0 if p.coriolis else 0.0
    v[1] = 1.0 if cur is not None else 0.0
    v[2] = 1.0 if wnd is not None else 0.0
    v[3] = 1.0 if np.any(p.D_L[:, :2]) else 0.0
    v[4] = float(p.b44q)
    v[_MRB : _MRB + 36] = np.asarray(p.M_RB, float).ravel()
    v[_ACOR : _ACOR + 36] = np.asarray(p.A_cor, float).ravel()
    v[_DL : _DL + 6] = p.D_L[:, 0]
    v[_DL + 6 : _DL + 12] = p.D_L[:, 1]
    if cur is not None:
        v[_CUR] = -0.5 * cur["rho"] * cur["c_x"] * cur["a_frontal"]
        v[_CUR + 1] = -0.5 * cur["rho"] * cur["c_y"] * cur["a_lateral"] / cur["length"]
        v[_CUR + 2] = cur["length"]
    if wnd is not None:
        co = wnd.get("coefficients", OFFSHORE_SUPPLY_VESSEL)
        af, al, lw = wnd["a_frontal"], wnd["a_lateral"], wnd["length"]
        v[_WIND : _WIND + 12] = [af, al, lw, wnd.get("rho_air", 1.226), wnd.get("s_l", 0.0) / lw,
                                 wnd.get("h_l", 0.0), af / al, co.cd_t, co.cd_l_bow,
                                 co.cd_l_stern, co.delta, co.kappa]  # fmt: skip
    return v


@njit(cache=True, fastmath=True, error_model="numpy")
def _crossflow(a, b, length):
    """∫|s|s dx, ∫x|s|s dx over x ∈ [−L/2, L/2] for s = a + b x (closed form;
    :func:`slosh_cli.environment.current._crossflow_integrals`)."""
    h = 0.5 * length
    if abs(a) >= abs(b) * h:
        sg = 1.0 if a > 0.0 else (-1.0 if a < 0.0 else 0.0)
        return sg * (a * a * length + b * b * length**3 / 12.0), sg * a * b * length**3 / 6.0
    s1, s2 = a - b * h, a + b * h
    p01, p02 = abs(s1) * s1 * s1 / 3.0, abs(s2) * s2 * s2 / 3.0
    p11 = abs(s1) * s1**3 / 4.0 - a * p01
    p12 = abs(s2) * s2**3 / 4.0 - a * p02
    return (p02 - p01) / b, (p12 - p11) / (b * b)


@njit(cache=True, fastmath=True, error_model="numpy")
def nonlinear(x, vc, bc, vw, bw, wf, prm, out):
    """u_nl = [J(η)ν − ν, τ_nl] (12,) into ``out`` for x = [η, ν] (≥ 12) [m, rad; m/s, rad/s],
    the current and wind speed [m/s] and earth direction [rad], the WF velocity ``wf`` (6,)
    [m/s, rad/s] the LF terms exclude and the packed parameters ``prm`` (:func:`pack_nonlinear`);
    τ_nl [N, N m] body axes about CO (module docstring)."""
    phi, th, psi = x[3], x[4], x[5]
    u, v, w, pp, q, r = x[6], x[7], x[8], x[9], x[10], x[11]
    cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(th), math.sin(th)
    cp, sp = math.cos(psi), math.sin(psi)
    tt = st / ct
    out[0] = cp * ct * u + (-sp * cf + cp * st * sf) * v + (sp * sf + cp * cf * st) * w - u
    out[1] = sp * ct * u + (cp * cf + sf * st * sp) * v + (-cp * sf + st * sp * cf) * w - v
    out[2] = -st * u + ct * sf * v + ct * cf * w - w
    out[3] = sf * tt * q + cf * tt * r
    out[4] = (cf - 1.0) * q - sf * r
    out[5] = sf / ct * q + cf / ct * r - r
    for i in range(6, 12):
        out[i] = 0.0
    ul, vl, rl = u - wf[0], v - wf[1], r - wf[5]
    uc = 0.0
    vcb = 0.0
    if prm[1] > 0.0:
        rel = bc - psi
        uc, vcb = vc * math.cos(rel), vc * math.sin(rel)
        ur, vr = ul - uc, vl - vcb
        i0, i1 = _crossflow(vr, rl, prm[_CUR + 2])
        out[6] += prm[_CUR] * abs(ur) * ur
        out[7] += prm[_CUR + 1] * i0
        out[11] += prm[_CUR + 1] * i1
    if prm[2] > 0.0:
        af, al, lw, rho_a, s_rel, h_l, ratio = (prm[_WIND], prm[_WIND + 1], prm[_WIND + 2],
                                                prm[_WIND + 3], prm[_WIND + 4], prm[_WIND + 5],
                                                prm[_WIND + 6])  # fmt: skip
        cd_t, cd_bow, cd_stern, delta, kappa = (prm[_WIND + 7], prm[_WIND + 8], prm[_WIND + 9],
                                                prm[_WIND + 10], prm[_WIND + 11])  # fmt: skip
        rel = bw - psi
        urw, vrw = ul - vw * math.cos(rel), vl - vw * math.sin(rel)
        gam = -math.atan2(vrw, urw)
        cg, sg = math.cos(gam), math.sin(gam)
        cdl_af = cd_bow if cg >= 0.0 else cd_stern
        s2 = 2.0 * sg * cg
        den = 1.0 - 0.5 * delta * (1.0 - cdl_af * ratio / cd_t) * s2 * s2
        qa = 0.5 * rho_a * (urw * urw + vrw * vrw)
        cy = cd_t * sg / den
        gw = abs(math.pi - (math.pi - gam) % (2.0 * math.pi))
        out[6] += qa * (-cdl_af * cg / den) * af
        out[7] += qa * cy * al
        out[9] += qa * kappa * cy * al * h_l
        out[11] += qa * (s_rel - 0.18 * (gw - 0.5 * math.pi)) * cy * al * lw
    if prm[3] > 0.0 and (uc != 0.0 or vcb != 0.0):
        for i in range(6):
            out[6 + i] += prm[_DL + i] * uc + prm[_DL + 6 + i] * vcb
    if prm[4] != 0.0:
        out[9] -= prm[4] * abs(pp) * pp
    if prm[0] > 0.0:
        uu, vv, ww = x[6] - wf[0], x[7] - wf[1], x[8] - wf[2]
        p2, q2, r2 = x[9] - wf[3], x[10] - wf[4], x[11] - wf[5]
        for blk in range(2):
            base = _ACOR if blk else _MRB  # M_RB ν, then A_cor ν − A_cor[:, :2] ν_c
            x1 = uu - (uc if blk else 0.0)
            y1 = vv - (vcb if blk else 0.0)
            nu6 = (uu, vv, ww, p2, q2, r2, uc, vcb, blk)
            a1x, a1y, a1z = (
                _row6(prm, base, 0, *nu6),
                _row6(prm, base, 1, *nu6),
                _row6(prm, base, 2, *nu6),
            )
            a2x, a2y, a2z = (
                _row6(prm, base, 3, *nu6),
                _row6(prm, base, 4, *nu6),
                _row6(prm, base, 5, *nu6),
            )
            out[6] -= q2 * a1z - r2 * a1y
            out[7] -= r2 * a1x - p2 * a1z
            out[8] -= p2 * a1y - q2 * a1x
            out[9] -= (y1 * a1z - ww * a1y) + (q2 * a2z - r2 * a2y)
            out[10] -= (ww * a1x - x1 * a1z) + (r2 * a2x - p2 * a2z)
            out[11] -= (x1 * a1y - y1 * a1x) + (p2 * a2y - q2 * a2x)


@njit(cache=True, fastmath=True, error_model="numpy")
def _row6(prm, base, i, u, v, w, p, q, r, uc, vcb, cur):
    """Row i of the 6 × 6 matrix at ``prm[base:]`` times ν (:func:`nonlinear`); with ``cur``
    minus its first two columns times the current (u_c, v_c)."""
    o = base + 6 * i
    s = prm[o] * u + prm[o + 1] * v + prm[o + 2] * w + prm[o + 3] * p + prm[o + 4] * q
    s += prm[o + 5] * r
    if cur:
        s -= prm[o] * uc + prm[o + 1] * vcb
    return s


def nonlinear_function(p):
    """``g(x12, vc, bc, vw, bw, wf) -> list`` of :func:`nonlinear` for the reference loop of
    the kernel (the compiled function, called from Python)."""
    prm = pack_nonlinear(p)
    buf = np.empty(12)

    def g(x, vc, bc, vw, bw, wf):
        nonlinear(np.asarray(x, float), float(vc), float(bc), float(vw), float(bw),
                  np.asarray(wf, float), prm, buf)  # fmt: skip
        return buf.tolist()

    return g


# --------------------------------------------------------------------------- wave loads
#: steps between two exact evaluations of the wave phasors in :func:`_wave_loads`
ANCHOR = 64
#: the largest phase increment |k·Δr| [rad] of one step that :func:`_wave_loads` turns by the
#: Taylor polynomials of cos and sin to the 14th and 15th order (beyond: ``math.cos``,
#: ``math.sin`` per component): their remainders, δ¹⁶/16! and δ¹⁷/17!, are below 3e-22 there,
#: under the rounding of the product itself (2e-16). At Δt = 0.02 s it covers a ship moving at
#: 0.3 / (k Δt) = 16 m/s in the shortest waves of a table (k = 0.9 rad/m, ω = 3 rad/s).
TAYLOR_MAX = 0.3
#: 1/n! of the polynomials above
C2, C3, C4, C5, C6, C7, C8 = (1.0 / math.factorial(n) for n in range(2, 9))
C9, C10, C11, C12, C13, C14, C15 = (1.0 / math.factorial(n) for n in range(9, 16))
#: the components of each direction are padded with zero ones to a multiple of this
#: (:func:`wave_inputs`): the sums of :func:`_wave_loads` over a group then run in whole SIMD
#: blocks (4 doubles, unrolled twice), with no scalar remainder loop (30 components per direction
#: left 6 of them to one: 5 % of the coupled step's time). A zero component adds exact zeros.
WAVE_PAD = 8


@njit(cache=True, fastmath=True, error_model="numpy")
def _wave_loads(t, x, y, psi, gbeta, goff, omega, k, cb, sb, a_re, a_im, grid, F_re, F_im, D,
                ddofs, mirror, out1, out2, zc, zs, rc, rs, track, cr, ci, pq):  # fmt: skip
    """Per-step first-order and Newman drift loads (6,) each at the pose (x, y, ψ) and time t
    (:meth:`slosh_cli.vessel.wave_loads.WaveLoadTable.at`, the reference), into ``out1``,
    ``out2``; ``gbeta`` … ``mirror``: the arrays of the :data:`WaveTable` (its ``beta`` …
    ``mirror``), ``out1`` … ``pq``: work arrays (below). The arrays one by one, not the two
    tuples: a call counts the references of every array it is given, in and out (≈ 20 ns
    each; the tuples hold 43), every step.

    The components come grouped by direction (:func:`wave_inputs`): group g has the heading
    ``gbeta[g]`` and the components ``goff[g]`` … ``goff[g + 1]`` − 1, so the relative heading and
    its interpolation weights are found once per direction; the tables are (heading, DOF,
    component), so the sums over a group's components run over contiguous slices (SIMD). The
    first-order sum is taken at the two bracketing headings and then weighted (the same linear
    interpolation, summed in another order); the drift sums run over ``ddofs`` only, the DOFs
    whose drift coefficients are not all zero (surge, sway and yaw of a Newman table: the others
    would add exact zeros); an empty ``ddofs``: no drift.

    The phasors e^{i(ω_j t − k_j·r)} of the components are kept in (zc, zs) from one step to the
    next: with ``track[0]`` = 0 they are evaluated (cos, sin), else last step's are turned by
    e^{iω_j Δt} (rc, rs) and e^{−ik_j·Δr} (Δr from the pose ``track[1:3]`` of the last call) — one
    complex product each instead of a cosine and a sine, as exact (the rounding of a product,
    2e-16, against that of cos(ω t) at ω t ~ 10⁴ rad, 1e-12); the caller re-evaluates every
    :data:`ANCHOR` steps and at the start of each call. (cr, ci): work arrays, the complex
    amplitudes a_j e^{i(ω_j t − k_j·r)}; ``pq`` (4 × 6) work array of the drift sums."""
    ng = grid.size
    exact = track[0] == 0.0  # exact phase: the first step of a block and every ANCHOR steps
    dx, dy = x - track[1], y - track[2]
    nw = omega.size
    if exact:
        for j in range(nw):
            ph = omega[j] * t - k[j] * (x * cb[j] + y * sb[j])
            zc[j], zs[j] = math.cos(ph), math.sin(ph)
    else:  # last step's phasors turned by ω Δt (rc, rs) and by −k·Δr (docstring)
        big = 0.0
        for j in range(nw):  # the phase increments −k·Δr, first (cr: work space)
            cr[j] = -k[j] * (dx * cb[j] + dy * sb[j])
            big = max(big, abs(cr[j]))
        if big < TAYLOR_MAX:  # Taylor to the 15th order, one branch-free sweep (TAYLOR_MAX)
            for j in range(nw):
                dl = cr[j]
                d2 = dl * dl
                cd = 1.0 - d2 * (C2 - d2 * (C4 - d2 * (C6 - d2 * (C8 - d2 * (C10 - d2 * (
                    C12 - d2 * C14))))))  # fmt: skip
                sd = dl * (1.0 - d2 * (C3 - d2 * (C5 - d2 * (C7 - d2 * (C9 - d2 * (C11 - d2 * (
                    C13 - d2 * C15)))))))  # fmt: skip
                er = zc[j] * rc[j] - zs[j] * rs[j]
                ei = zc[j] * rs[j] + zs[j] * rc[j]
                zc[j] = er * cd - ei * sd
                zs[j] = er * sd + ei * cd
        else:
            for j in range(nw):
                cd, sd = math.cos(cr[j]), math.sin(cr[j])
                er = zc[j] * rc[j] - zs[j] * rs[j]
                ei = zc[j] * rs[j] + zs[j] * rc[j]
                zc[j] = er * cd - ei * sd
                zs[j] = er * sd + ei * cd
    for j in range(nw):
        cr[j] = a_re[j] * zc[j] - a_im[j] * zs[j]
        ci[j] = a_re[j] * zs[j] + a_im[j] * zc[j]
    track[0], track[1], track[2] = 1.0, x, y
    P_re, P_im, Q_re, Q_im = pq[0], pq[1], pq[2], pq[3]
    for d in range(6):
        out1[d] = 0.0
        out2[d] = 0.0
        P_re[d] = P_im[d] = Q_re[d] = Q_im[d] = 0.0
    for g in range(gbeta.size):
        b = math.pi - ((math.pi - (gbeta[g] - psi)) % (2.0 * math.pi))
        neg = b < 0.0
        ab = abs(b)
        i0 = np.searchsorted(grid, ab) - 1
        if i0 < 0:
            i0 = 0
        if i0 > ng - 2:
            i0 = ng - 2
        f = (ab - grid[i0]) / (grid[i0 + 1] - grid[i0])
        if f < 0.0:
            f = 0.0
        if f > 1.0:
            f = 1.0
        f0 = 1.0 - f
        o, e = goff[g], goff[g + 1]
        i1 = i0 + 1
        crg, cig = cr[o:e], ci[o:e]  # 1-D slices: the loops below vectorise
        n = e - o
        for d in range(6):
            m = mirror[d] if neg else 1.0  # the loads of the mirrored heading (±1)
            ar0, ai0, ar1, ai1 = (
                F_re[i0, d, o:e],
                F_im[i0, d, o:e],
                F_re[i1, d, o:e],
                F_im[i1, d, o:e],
            )
            s0 = s1 = 0.0
            for j in range(n):
                s0 += crg[j] * ar0[j] - cig[j] * ai0[j]
                s1 += crg[j] * ar1[j] - cig[j] * ai1[j]
            out1[d] += m * (f0 * s0 + f * s1)
        for d in ddofs:
            m = mirror[d] if neg else 1.0
            d0, d1 = D[i0, d, o:e], D[i1, d, o:e]
            pr = pi = qr = qi = 0.0
            for j in range(n):
                dj = d0[j] * f0 + d1[j] * f
                sq = math.sqrt(abs(dj))
                sg = math.copysign(sq, dj)
                pr += crg[j] * sq
                pi += cig[j] * sq
                qr += crg[j] * sg
                qi += cig[j] * sg
            P_re[d] += pr
            P_im[d] += pi
            Q_re[d] += m * qr
            Q_im[d] += m * qi
    for d in ddofs:  # Newman: the product of the two sums over every component
        out2[d] = P_re[d] * Q_re[d] + P_im[d] * Q_im[d]


def wave_inputs(waves):
    """The wave table's arrays in the order of :func:`_wave_loads`: components sorted (stably) by
    direction, each direction's padded with components of zero amplitude (ω, k, F, D zero too) to
    a multiple of :data:`WAVE_PAD`, the group headings and offsets, the tables as (heading, DOF,
    component), and the DOFs of the drift sums (those with a coefficient ≠ 0; none when the table
    has no drift)."""
    order = np.argsort(waves.beta, kind="stable")
    beta = waves.beta[order]
    starts = np.concatenate(([0], np.nonzero(np.diff(beta))[0] + 1))
    sizes = np.diff(np.append(starts, beta.size))
    padded = -(-sizes // WAVE_PAD) * WAVE_PAD
    goff = np.concatenate(([0], np.cumsum(padded))).astype(np.int64)
    # the padded position of each sorted component: its group's start plus its rank in it
    at = np.repeat(goff[:-1] - starts, sizes) + np.arange(beta.size)

    def spread(v):  # (…, components) in the sorted order → padded, zeros in the gaps
        out = np.zeros(v.shape[:-1] + (int(goff[-1]),))
        out[..., at] = v
        return np.ascontiguousarray(out)

    def table(T):
        return spread(np.transpose(np.asarray(T)[:, order, :], (0, 2, 1)))

    D = table(np.asarray(waves.D, dtype=float))
    ddofs = np.flatnonzero(np.any(D != 0.0, axis=(0, 2))) if waves.drift else []

    return (np.ascontiguousarray(beta[starts]), goff, spread(waves.omega[order]),
            spread(waves.k[order]), spread(waves.cb[order]), spread(waves.sb[order]),
            spread(waves.a.real[order]), spread(waves.a.imag[order]),
            np.ascontiguousarray(waves.grid), table(waves.F.real), table(waves.F.imag), D,
            np.asarray(ddofs, dtype=np.int64))  # fmt: skip


# --------------------------------------------------------------------------- modal tank pieces
@njit(cache=True, fastmath=True, error_model="numpy")
def _predict(ec, vc, ac, esc, vsc, dt, c1, half):
    """Newmark predictors η* = η + Δt η̇ + (½ − β)Δt² η̈, η̇* = η̇ + Δt/2 η̈ (all modes)."""
    for kk in range(ec.size):
        esc[kk] = ec[kk] + dt * vc[kk] + c1 * ac[kk]
        vsc[kk] = vc[kk] + half * ac[kk]


@njit(cache=True, fastmath=True, error_model="numpy")
def _dot6(W, x, o, e):
    """(W[i, o:e] · x[o:e]) for the 6 rows of W (loops from 0 over slices: they vectorise)."""
    out = np.zeros(6)
    xs = x[o:e]
    n = xs.size
    for i in range(6):
        w = W[i, o:e]
        s = 0.0
        for kk in range(n):
            s += w[kk] * xs[kk]
        out[i] = s
    return out


@njit(cache=True, fastmath=True, error_model="numpy")
def _correct_predict(ec, vc, ac, esc, vsc, q, o, e, damped, dt, Gq, Dd, lam, two_zw, W0t, W1t, bb,
                     c1, out6):  # fmt: skip
    """The correction of this step, η̈ = D (Γ q − λ η* − 2ζω η̇*), η = η* + βΔt² η̈,
    η̇ = η̇* + Δt/2 η̈ over modes o … e − 1, then in the same pass the predictors of the next one
    (:func:`_predict`) and their loads W0 η* (+ W1 η̇*) (:func:`_dot6`), added to ``out6``: one
    sweep of the mode arrays per step instead of three. The states η, η̇, η̈ (ec, vc, ac) and the
    predictors η*, η̇* (esc, vsc) of one column, the rigid accelerations ``q`` (6,), the modes'
    constants Gq … c1 of the :data:`TankModes` (its arrays one by one, not the tuple: a call
    counts the references of every array it is given, ≈ 20 ns each)."""
    half = 0.5 * dt
    g0, g1, g2, g3, g4, g5 = Gq[0, o:e], Gq[1, o:e], Gq[2, o:e], Gq[3, o:e], Gq[4, o:e], Gq[5, o:e]
    w0, w1, w2 = W0t[0, o:e], W0t[1, o:e], W0t[2, o:e]
    w3, w4, w5 = W0t[3, o:e], W0t[4, o:e], W0t[5, o:e]
    q0, q1, q2, q3, q4, q5 = q[0], q[1], q[2], q[3], q[4], q[5]
    E, V, A, ES, VS = ec[o:e], vc[o:e], ac[o:e], esc[o:e], vsc[o:e]
    D, L, Z = Dd[o:e], lam[o:e], two_zw[o:e]
    s0 = s1 = s2 = s3 = s4 = s5 = 0.0
    for kk in range(E.size):
        f = g0[kk] * q0 + g1[kk] * q1 + g2[kk] * q2 + g3[kk] * q3 + g4[kk] * q4 + g5[kk] * q5
        a1 = D[kk] * (f - L[kk] * ES[kk] - Z[kk] * VS[kk])
        en = ES[kk] + bb * a1
        vn = VS[kk] + half * a1
        E[kk] = en
        V[kk] = vn
        A[kk] = a1
        esn = en + dt * vn + c1 * a1
        ES[kk] = esn
        VS[kk] = vn + half * a1
        s0 += w0[kk] * esn
        s1 += w1[kk] * esn
        s2 += w2[kk] * esn
        s3 += w3[kk] * esn
        s4 += w4[kk] * esn
        s5 += w5[kk] * esn
    out6[0] += s0
    out6[1] += s1
    out6[2] += s2
    out6[3] += s3
    out6[4] += s4
    out6[5] += s5
    if damped:
        s6 = _dot6(W1t, vsc, o, e)
        for i in range(6):
            out6[i] += s6[i]


@njit(cache=True, fastmath=True, error_model="numpy")
def _advance(esc, vsc, ec, keep_eta, q, o, e, dt, Gq, W0t, W1t, Dd, lam, two_zw, bb, ng, ga, gb,
             nw, wa, wb, out6, damped):  # fmt: skip
    """One step of the modes o … e − 1, which share their pattern of nonzero modal
    forces (``ng`` ≤ 2 rows ``ga``, ``gb`` of Γ S_c) and predictor loads (``nw`` = 0, 1 or 2 rows
    ``wa``, ``wb`` of W0, and so of W1 = −βΔt² D 2ζω C_η, the same columns of C_η scaled; a class
    of any other pattern takes :func:`_correct_predict`; ``nw`` = 0: modes that load no wall,
    as the axisymmetric modes of an upright cylinder): the arithmetic of
    :func:`_correct_predict` on the predictors alone, η̈ = D (Γ q − λ η* − 2ζω η̇*),
    η*' = η* + Δt η̇* + Δt² η̈, η̇*' = η̇* + Δt η̈ (the Newmark weights β + ½ + (½ − β) sum to 1),
    the next step's loads W0 η*' (+ W1 η̇*' when ``damped``) added to ``out6``;
    η = η* + βΔt² η̈ stored only with
    ``keep_eta`` (the total column: probes and fields). η̇ and η̈ are not stored — the last step
    of a call takes :func:`_correct_predict`, so the states a call leaves are complete. Of the
    paper's tank, 420 of the 473 modes are forced by yaw alone and load the walls in yaw alone
    (:func:`slosh_cli.tank.modal.sparsify`): 7 loads per mode instead of 17. One loop, its
    branch inside: a second copy of the loop in the other branch costs numba's reference counts
    of the slices ≈ 0.4 µs per call (measured), more than the loop itself. Gq … bb: the arrays
    of the :data:`TankModes` one by one (not the tuple, whose 26 arrays a call would count);
    ng, (ga, gb), nw, (wa, wb): class k's ``cls_ng[k]``, ``cls_g[k]``, ``cls_nw[k]``,
    ``cls_w[k]``."""
    ES, VS, E = esc[o:e], vsc[o:e], ec[o:e]
    D, L, Z = Dd[o:e], lam[o:e], two_zw[o:e]
    g0, g1 = Gq[ga, o:e], Gq[gb, o:e]
    w0, w1 = W0t[wa, o:e], W0t[wb, o:e]
    v0, v1 = W1t[wa, o:e], W1t[wb, o:e]
    q0 = q[ga] if ng > 0 else 0.0
    q1 = q[gb] if ng > 1 else 0.0  # a single row: g1 is g0, times 0
    dt2 = dt * dt
    s0 = s1 = 0.0
    for kk in range(e - o):
        es, vs = ES[kk], VS[kk]
        f = g0[kk] * q0 + g1[kk] * q1 - L[kk] * es
        if damped:
            f -= Z[kk] * vs
        a1 = D[kk] * f
        if keep_eta:
            E[kk] = es + bb * a1
        esn = es + dt * vs + dt2 * a1
        vsn = vs + dt * a1
        ES[kk] = esn
        VS[kk] = vsn
        s0 += w0[kk] * esn
        s1 += w1[kk] * esn
        if damped:
            s0 += v0[kk] * vsn
            s1 += v1[kk] * vsn
    if nw > 0:
        out6[wa] += s0
    if nw > 1:
        out6[wb] += s1


@njit(cache=True, fastmath=True, error_model="numpy")
def _memory_term(c_, c, x0s, muz, AL, mt):
    """mt[c] = A_sm x_m of the state column c of ``c_`` whose memory states are still to be
    made (:func:`slosh_cli.kernels.step.memory_deferred`): x_m = z − L (x_s' + x_s), so
    A_sm x_m = A_sm z − (A_sm L)(x_s' + x_s), from the ship states x_s' of ``c_`` and x_s at
    the step start ``x0s``."""
    for i in range(6):
        s = muz[c, i]
        for k in range(12):
            s -= AL[i, k] * (c_[k, c] + x0s[c, k])
        mt[c, i] = s


@njit(cache=True, fastmath=True, error_model="numpy")
def _memory_states(xc, c, x0s, zM, ptr, col, val):
    """The memory states at t_{n+1} of column c into ``xc[12:]`` (``xc``: the state column, its
    ship states x_s' at t_{n+1} already in ``xc[:12]``): x_m = z − L y_s, y_s = x_s' + x_s, L by
    runs of rows (:func:`slosh_cli.kernels.step.memory_deferred`: rows ``ptr[r]`` …
    ``ptr[r + 1]`` − 1 driven by the ship state ``col[r]``, one entry ``val`` per row), each run
    one contiguous sweep."""
    zc = zM[c]
    xm = xc[12:]
    for r in range(col.size):
        k = col[r]
        y = xc[k] + x0s[c, k]
        for j in range(ptr[r], ptr[r + 1]):
            xm[j] = zc[j] - val[j] * y


@njit(cache=True, fastmath=True, error_model="numpy")
def _rowdot(w, x):
    s = 0.0
    for kk in range(x.size):
        s += w[kk] * x[kk]
    return s


@njit(cache=True, fastmath=True, error_model="numpy")
def _wf_hold_input(wh, x, ut):
    """The WF run's hold on its state at t_n (:func:`slosh_cli.vessel.dynamics.wf_hold`):
    ut[6:, 1] −= H x[:12, 1]."""
    for i in range(6):
        s = 0.0
        for j in range(12):
            s += wh[i, j] * x[j, 1]
        ut[6 + i, 1] -= s


# --------------------------------------------------------------------------- the step loop
#: The compiled loop's inputs, grouped (numba takes named tuples of arrays as they are; the
#: kernel builds them in :meth:`slosh_cli.kernels.step.Kernel._march_compiled`).
#: The vessel's discretised linear step, its closure with the tanks and its nonlinear input:
#: x_{n+1} = Φ x_n + P u_n + Q u_{n+1}; A12, B12 the rows of ẋ = A x + B u of η̇, ν̇; Xg, Tg the
#: sensitivities of x_{n+1} and τ_T to the nonlinear input; fb: the tanks feed back (Kc, Lc, Lu
#: of the closure); prm: :func:`pack_nonlinear`; rtol, max_iter: the nonlinear iteration;
#: ms_*: the trapezoidal step with memory states by block elimination instead of Φ
#: (:func:`slosh_cli.kernels.step.memory_solve`; ``ms_on`` False: Φ, P, Q), the memory states
#: made once per step from the ship's (:func:`slosh_cli.kernels.step.memory_deferred`: A_sm L,
#: L by runs, the closure's M_a); wh_on, wh: the WF run's hold H (6 × 12) on its own
#: state (:func:`slosh_cli.vessel.dynamics.wf_hold`; ``wh_on`` False: none).
VesselStep = namedtuple(
    "VesselStep",
    "dt output_every ncol Phi P Q A12 B12 Xg Tg fb Kc Lc Lu prm rtol max_iter "
    "ms_on ms_Sinv ms_K2 ms_D ms_L ms_hB ms_AL ms_Lptr ms_Lcol ms_Lv ms_Ma wh_on wh",
)
#: The vessel's state between calls (updated in place): x (n × ncol), u_n (12 × ncol), the tank
#: load tT (6 × ncol), the nonlinear input at t_n and t_{n−1}, the LF pose at t_n and t_{n−1},
#: the per-step wave loads tw (6 × ncol).
VesselState = namedtuple("VesselState", "x u_n tT g_n g_m lf_n lf_m tw")
#: The load tables on the step grid: tau, tau_wf (n_steps + 1 × 6 or empty), env (× 4 or empty).
LoadTables = namedtuple("LoadTables", "tau tau_wf env")
#: The per-step wave loads (:func:`wave_inputs`; ``on`` False: none): group headings and
#: offsets, the components' ω, k, direction cosines and amplitudes, the heading grid, the
#: (heading, DOF, component) tables of F and D, the drift DOFs, the mirror signs, the ramp.
WaveTable = namedtuple(
    "WaveTable", "on beta goff omega k cb sb a_re a_im grid F_re F_im D ddofs mirror ramp"
)
#: The modal tanks, packed (:meth:`slosh_cli.kernels.tank_set.TankSet.pack`): components (mode
#: offsets, counts, tanks, rotations, classes), mode classes (offsets, counts, forced rows,
#: loaded rows), the modes' λ = ω², 2ζω, D = 1/(1 + βΔt² λ …), the wall-load rows W0t, W1t,
#: the modal forces Gq, the rigid maps Sa, Sx, the load maps Tb, MqA, MqX, the probe rows PRe,
#: PRq, the Newmark weights bb = βΔt², c1 = (½ − β)Δt², the field stride and ``damped``.
TankModes = namedtuple(
    "TankModes",
    "comp_off comp_nm comp_tank comp_S comp_cls cls_off cls_n cls_g cls_ng cls_w cls_nw lam "
    "two_zw Dd W0t W1t Gq Sa Sx Tb MqA MqX PRe PRq bb c1 field_every damped",
)
#: The modal states (ncol × modes, in place) and the last component rigid accelerations.
TankState = namedtuple("TankState", "eta v a qc_last")
#: The output rows of one call: vessel rows X, XD, XW, TT, TWV, IT from row ``row0``; tanks' wall
#: loads TL and probe values PR; field rows (frows, FE, FQ, ``nfield[0]`` of them); ``stats``;
#: the DP histories DPR (:class:`slosh_cli.kernels.closed_loop.DPControl` ``rec``).
OutputRows = namedtuple("OutputRows", "row0 X XD XW TT TWV IT TL PR frows FE FQ nfield stats DPR")
#: The work arrays of :func:`_wave_loads`, in its order (the loads out1 = w1, out2 = w2; the
#: phasors zc, zs, their turns rc, rs, the pose ``track``, cr, ci and pq), as the nonlinear
#: coupled loop holds them (:func:`slosh_cli.kernels.nonlinear_coupled.wave_work`). (The name is
#: that of the step loop's work tuple of earlier versions: numba's cache index of a kernel
#: names the types of its signatures, and one that no longer resolves fails to load instead of
#: being recompiled.)
Work = namedtuple("Work", "w1 w2 zc zs rc rs track cr ci pq")


@njit(cache=True, fastmath=True, error_model="numpy", nogil=True)
def march_steps(m0, m1, step, st, ld, wv, tk, ts, out, dpp, dps):
    """Steps m0 … m1 − 1 (from t_m0) of the kernel (module docstring) — ``step``
    :data:`VesselStep`, ``st`` :data:`VesselState`, ``ld`` :data:`LoadTables`, ``wv``
    :data:`WaveTable`, ``tk`` :data:`TankModes`, ``ts`` :data:`TankState`, ``out``
    :data:`OutputRows`. States are updated in place; output rows of the steps that end on a
    multiple of ``output_every`` go to row ``(m + 1) // output_every − row0`` of the output
    arrays: the vessel rows, the tanks' tank-axes wall loads TL and probe values PR; every
    ``field_every``-th output row also the modal states (FE, FQ; their global rows in ``frows``,
    ``nfield[0]`` of them). The modes of component cc form the classes ``comp_cls[cc]`` …
    ``comp_cls[cc + 1]`` − 1 of one pattern of nonzero rows each: class k holds the modes
    ``cls_off[k]`` … + ``cls_n[k]`` − 1, forced by the ``cls_ng[k]`` rows ``cls_g[k]`` of Gq and
    loading the ``cls_nw[k]`` rows ``cls_w[k]`` of W0t (at most two each; ``cls_nw[k]`` = −1: all
    six rows). ``stats``: [iterations, max, unconverged, step at which the state stopped being
    finite (0: never; the loop then returns at once, and so does every later call), step at
    which the loop paused for a DP allocation (0: none; every later call returns at once until
    the caller has made it, :data:`DPState` ``flag``)]. ``dpp`` :data:`DPParams`, ``dps``
    :data:`DPState`: the DP closed loop (``dpp.on``; the numpy reference is the loop of
    :class:`slosh_cli.kernels.step._Loop` with :class:`slosh_cli.kernels.closed_loop.DPControl`):
    the thrust held over each step enters the linear step (H), the tank closure (Lw) and the
    accelerations; after each step the observer and actuators advance and the control for the
    next step is made (:func:`_dp_advance`, :func:`_dp_command`, :func:`_dp_finish`)."""
    # the fields as locals: one loop body over them (its arithmetic, and so its rounding under
    # the fast-math flags, the same as when the fields were arguments of their own)
    dt, output_every, ncol, Phi, P, Q, A12, B12, Xg, Tg, fb, Kc, Lc, Lu, prm, rtol = step[:16]
    max_iter, ms_on, ms_Sinv, ms_K2, ms_D, ms_L, ms_hB = step[16:23]
    ms_AL, ms_Lptr, ms_Lcol, ms_Lv, ms_Ma, wh_on, wh = step[23:]
    x, u_n, tT, g_n, g_m, lf_n, lf_m, tw = st
    tau, tau_wf, env = ld
    wv_on, wv_beta, wv_goff, wv_omega, wv_k, wv_cb, wv_sb, wv_are, wv_aim = wv[:9]
    wv_grid, wv_Fre, wv_Fim, wv_D, wv_ddofs, wv_mirror, wv_ramp = wv[9:]
    comp_off, comp_nm, comp_tank, comp_S, comp_cls, cls_off, cls_n, cls_g, cls_ng = tk[:9]
    cls_w, cls_nw, lam, two_zw, Dd, W0t, W1t, Gq, Sa, Sx, Tb, MqA, MqX, PRe, PRq = tk[9:24]
    bb, c1, field_every = tk.bb, tk.c1, tk.field_every
    eta, v, a, qc_last = ts
    row0, X, XD, XW, TT, TWV, IT, TL, PR, frows, FE, FQ, nfield, stats, DPR = out
    if stats[3] != 0 or stats[4] != 0:  # an earlier call left the numbers, or waits: nothing
        return
    dpon = dpp.on
    wdp, lnow = dps.load, dps.load_now  # the thrust held over the step, and at its start
    dpH, dpLw = dpp.H, dpp.Lw
    dp_obs, dp_units, dp_ref, dp_yaw, dp_dt, dp_f, dp_ut, dp_k, dp_ob, dp_oi, dp_sv, dp_us, \
        dp_m = _dp_start(dpp, dps, DPR, m0, output_every, row0)  # fmt: skip
    pause = False
    n = Phi.shape[0]
    # the columns of the state maps that can be nonzero: the tanks' rigid motion and wall loads
    # depend on η, ν alone (not on the fluid-memory states), η̇ = J ν neither
    nsx = 0
    for t_ in range(Sx.shape[0]):
        for i in range(6):
            for j in range(n):
                if Sx[t_, i, j] != 0.0 or MqX[t_, i, j] != 0.0:
                    nsx = max(nsx, j + 1)
    a12_end = np.zeros(12, np.int64)
    for i in range(12):
        for j in range(n):
            if A12[i, j] != 0.0:
                a12_end[i] = j + 1
    # with the memory states made once per step (ms_on): the rows the step's sums run over
    # are the ship's 12; the memory states enter them through A_sm x_m (ν̇ rows) alone
    nv = 12 if ms_on else n
    nmem = n - 12 if ms_on else 0
    zM = np.empty((ncol, nmem))  # z = 2 D⁻¹ x_m − x_m: x_m at t_{n+1} is z − L (x_s' + x_s)
    muz = np.empty((ncol, 6))  # A_sm z
    x0s = np.empty((ncol, 12))  # the ship states at t_n
    mt = np.zeros((ncol, 6))  # A_sm x_m of the state c_ (its ship part as it stands)
    damped = np.any(two_zw != 0.0)
    ncomp = comp_off.size
    ntank = Sa.shape[0]
    Mtot = lam.size
    g_new = np.empty(12)
    wfv = np.zeros(6)
    xe = np.empty(n)
    # the state columns copied contiguous (the products over the n states vectorise: with the
    # 144 memory states of the Cummins model they are most of the step)
    xT = np.empty((ncol, n))
    uT = np.empty((ncol, 12))
    vT = np.empty((ncol, 12))
    es = np.empty((ncol, Mtot))
    vs = np.empty((ncol, Mtot))
    t0t = np.zeros((ncol, ntank, 6))
    t0n = np.zeros((ncol, ntank, 6))  # the next step's predictor loads (fused correction)
    ut = np.empty((12, ncol))
    c_ = np.empty((n, ncol))
    tauT = np.empty((6, ncol))
    nd = np.empty((6, ncol))
    w1 = np.empty(6)
    w2 = np.empty(6)
    tw1 = np.empty((6, ncol))
    qt = np.empty(6)
    qc = np.empty(6)
    lfp = np.empty(6)
    nw = wv_omega.size
    wzc, wzs = np.empty(nw), np.empty(nw)  # the components' phasors (_wave_loads)
    wcr, wci = np.empty(nw), np.empty(nw)
    wpq = np.empty((4, 6))
    rhs = np.empty(6)
    rhs12 = np.empty(12)
    wrc, wrs = np.cos(wv_omega * dt), np.sin(wv_omega * dt)
    wtrack = np.zeros(3)
    d = np.empty(12)
    half = 0.5 * dt
    for m in range(m0, m1):
        # ---- known input at t_{n+1}
        for c in range(ncol):
            for i in range(12):
                ut[i, c] = 0.0
        if tau.shape[0] > 0:
            for i in range(6):
                ut[6 + i, 0] = tau[m + 1, i]
        if ncol > 1 and tau_wf.shape[0] > 0:
            for i in range(6):
                ut[6 + i, 1] = tau_wf[m + 1, i]
        if wv_on:
            for i in range(6):
                lfp[i] = 2.0 * lf_n[i] - lf_m[i]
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
                for i in range(6):
                    w1[i] = 0.0
                    w2[i] = 0.0
            for i in range(6):
                tw1[i, 0] = r * (w1[i] + w2[i])
                ut[6 + i, 0] += tw1[i, 0]
                if ncol > 1:
                    tw1[i, 1] = r * w1[i]
                    ut[6 + i, 1] += tw1[i, 1]
        if wh_on and ncol > 1:
            _wf_hold_input(wh, x, ut)
        for i in range(12):
            ut[i, 0] += 2.0 * g_n[i] - g_m[i]
        # ---- linear predictor
        for c in range(ncol):
            xc, uc, vc = xT[c], uT[c], vT[c]
            for j in range(n):
                xc[j] = x[j, c]
            for j in range(12):
                uc[j] = u_n[j, c]
                vc[j] = ut[j, c]
        if ms_on:  # the structured solve of the trapezoidal step (memory_solve), O(n); the
            # memory states themselves after the ship's (memory_deferred). K2 x_m = −Δt A_sm D⁻¹ x_m
            # (E = −h A[:12, 12:], zero on the η̇ rows) and A_sm z = 2 A_sm D⁻¹ x_m − A_sm x_m,
            # with A_sm x_m of the states, made at the end of the last step: two products over
            # the memory states per column and step
            nm2 = nmem // 2
            for c in range(ncol):
                xc, uc, vc = xT[c], uT[c], vT[c]
                xm = xc[12:]
                zc = zM[c]
                if m == m0:  # A_sm x_m of the state a call starts from
                    for i in range(6):
                        mt[c, i] = _rowdot(A12[6 + i, 12:], xm)
                for kk in range(nm2):  # D⁻¹ x_m, 2 × 2 blocks
                    i0 = 2 * kk
                    r0, r1 = xm[i0], xm[i0 + 1]
                    zc[i0] = ms_D[kk, 0] * r0 + ms_D[kk, 1] * r1
                    zc[i0 + 1] = ms_D[kk, 2] * r0 + ms_D[kk, 3] * r1
                for i in range(6):
                    arow = A12[6 + i, 12:]
                    s = 0.0
                    for j in range(nmem):
                        s += arow[j] * zc[j]
                    muz[c, i] = 2.0 * s - mt[c, i]
                    rhs12[6 + i] = dt * s
                for j in range(nmem):
                    zc[j] = 2.0 * zc[j] - xm[j]
                for i in range(12):
                    x0s[c, i] = xc[i]
                    s = 2.0 * xc[i] + (rhs12[i] if i >= 6 else 0.0)
                    for j in range(12):
                        s += ms_hB[i, j] * (uc[j] + vc[j])
                    rhs12[i] = s
                for i in range(12):
                    s = 0.0
                    for j in range(12):
                        s += ms_Sinv[i, j] * rhs12[j]
                    c_[i, c] = s - xc[i]
            if dpon:  # the thrust, held over the step (zero-order hold), total column
                for i in range(nv):
                    s = 0.0
                    for j in range(6):
                        s += dpH[i, j] * wdp[j]
                    c_[i, 0] += s
        elif ncol == 2:  # both columns in one pass over Φ, P, Q (read once: with the 144 memory
            # states Φ is 195 kB, beyond the first-level cache); each column's sums as below
            x0_, x1_, u0_, u1_, v0_, v1_ = xT[0], xT[1], uT[0], uT[1], vT[0], vT[1]
            for i in range(n):
                s = 0.0
                s1 = 0.0
                for j in range(n):
                    f = Phi[i, j]
                    s += f * x0_[j]
                    s1 += f * x1_[j]
                for j in range(12):
                    s += P[i, j] * u0_[j] + Q[i, j] * v0_[j]
                    s1 += P[i, j] * u1_[j] + Q[i, j] * v1_[j]
                if dpon:  # the thrust, held over the step (zero-order hold), total column
                    for j in range(6):
                        s += dpH[i, j] * wdp[j]
                c_[i, 0] = s
                c_[i, 1] = s1
        else:
            for c in range(ncol):
                xc, uc, vc = xT[c], uT[c], vT[c]
                for i in range(n):
                    s = 0.0
                    for j in range(n):
                        s += Phi[i, j] * xc[j]
                    for j in range(12):
                        s += P[i, j] * uc[j] + Q[i, j] * vc[j]
                    if dpon and c == 0:  # the thrust, held over the step (zero-order hold)
                        for j in range(6):
                            s += dpH[i, j] * wdp[j]
                    c_[i, c] = s
        # ---- tanks: predictors and the closure
        for c in range(ncol):
            for i in range(6):
                tauT[i, c] = 0.0
        if ncomp > 0:  # (a component without modes: a closed full tank)
            for c in range(ncol):
                if m == m0:  # later steps: made by the previous step's correction
                    _predict(eta[c], v[c], a[c], es[c], vs[c], dt, c1, half)
                    for t_ in range(ntank):
                        for i in range(6):
                            t0t[c, t_, i] = 0.0
                    for cc in range(ncomp):
                        o, e_ = comp_off[cc], comp_off[cc] + comp_nm[cc]
                        t_ = comp_tank[cc]
                        s6 = _dot6(W0t, es[c], o, e_)
                        if damped:
                            s6 += _dot6(W1t, vs[c], o, e_)
                        for i in range(6):
                            t0t[c, t_, i] += s6[i]
                else:
                    for t_ in range(ntank):
                        for i in range(6):
                            t0t[c, t_, i] = t0n[c, t_, i]
                if fb:
                    for i in range(6):
                        rhs[i] = 0.0
                    for t_ in range(ntank):  # τ0 = Σ_t T_b W0 η* … (body axes about CO)
                        for i in range(6):
                            s = 0.0
                            for j in range(6):
                                s += Tb[t_, i, j] * t0t[c, t_, j]
                            rhs[i] += s
                    xc = xT[c]
                    for j in range(nv):
                        xc[j] = c_[j, c]
                    if ms_on:  # Lc_m x_m = M_a A_sm x_m (the tanks see no memory state)
                        _memory_term(c_, c, x0s, muz, ms_AL, mt)
                    for i in range(6):
                        s = rhs[i]
                        for j in range(nv):
                            s += Lc[i, j] * xc[j]
                        if ms_on:
                            for j in range(6):
                                s += ms_Ma[i, j] * mt[c, j]
                        for j in range(12):
                            s += Lu[i, j] * ut[j, c]
                        if dpon and c == 0:
                            for j in range(6):
                                s += dpLw[i, j] * wdp[j]
                        rhs[i] = s
                    for i in range(6):
                        s = 0.0
                        for j in range(6):
                            s += Kc[i, j] * rhs[j]
                        tauT[i, c] = s
        if fb:
            for c in range(ncol):
                for i in range(nv):
                    s = c_[i, c]
                    for j in range(6):
                        s += Q[i, 6 + j] * tauT[j, c]
                    c_[i, c] = s
        # ---- nonlinear iteration (total column)
        if env.shape[0] > 0:
            vc_, bc_, vw_, bw_ = env[m + 1, 0], env[m + 1, 1], env[m + 1, 2], env[m + 1, 3]
        else:
            vc_, bc_, vw_, bw_ = 0.0, 0.0, 0.0, 0.0
        for i in range(12):
            d[i] = 2.0 * g_n[i] - g_m[i]  # g_used
        k_iter = 0
        while True:
            for i in range(nv):
                xe[i] = c_[i, 0]
            if ncol > 1:
                for i in range(6):
                    wfv[i] = c_[6 + i, 1]
            nonlinear(xe, vc_, bc_, vw_, bw_, wfv, prm, g_new)
            k_iter += 1
            err = 0.0
            scale = 0.0
            for i in range(nv):
                s = 0.0
                for j in range(12):
                    s += Xg[i, j] * (g_new[j] - d[j])
                c_[i, 0] += s
                if i < 12:
                    if abs(s) > err:
                        err = abs(s)
            for i in range(6):
                s = 0.0
                for j in range(12):
                    s += Tg[i, j] * (g_new[j] - d[j])
                tauT[i, 0] += s
            for i in range(12):
                ut[i, 0] += g_new[i] - d[i]
                d[i] = g_new[i]
                if abs(c_[i, 0]) > scale:
                    scale = abs(c_[i, 0])
            if err <= rtol * scale or err == 0.0:
                break
            if k_iter >= max_iter:
                stats[2] += 1
                break
        stats[0] += k_iter
        if k_iter > stats[1]:
            stats[1] = k_iter
        for c in range(ncol):
            for i in range(6):
                ut[6 + i, c] += tauT[i, c]
        # ---- accelerations and the tanks' correction
        for c in range(ncol):
            xc = xT[c]  # the new state, contiguous (here, in the tanks' loads and outputs, and
            # the next step's state)
            for j in range(nv):
                xc[j] = c_[j, c]
            if ms_on:  # the memory states at t_{n+1}, from the ship's, and their A_sm x_m from
                # them (not A_sm z − A_sm L y_s: carried to the next step, that recursion would
                # keep its round-off in a mode of factor −1 per step that the states do not have)
                _memory_states(xc, c, x0s, zM, ms_Lptr, ms_Lcol, ms_Lv)
                xm = xc[12:]
                for i in range(6):
                    mt[c, i] = _rowdot(A12[6 + i, 12:], xm)
            for i in range(6):
                s = mt[c, i] if ms_on else 0.0
                for j in range(nv):
                    s += A12[6 + i, j] * xc[j]
                for j in range(12):
                    s += B12[6 + i, j] * ut[j, c]
                if dpon and c == 0:
                    for j in range(6):
                        s += B12[6 + i, 6 + j] * wdp[j]
                nd[i, c] = s
        out_row = (m + 1) % output_every == 0
        row = (m + 1) // output_every - row0
        if dpon:  # DP: the observer and actuators over the step, the control for the next one
            _dp_advance(dp_obs, dp_units, dp_ob, dp_oi, dp_sv, dp_us, dp_m)
            if _dp_command(dp_ref, dp_obs, dp_units, dp_yaw, dp_f, dp_ut, dp_k, dp_sv, dp_us,
                           c_[0, 0], c_[1, 0], c_[5, 0], c_[6, 0], c_[7, 0],
                           c_[11, 0]) or _dp_saturated(dpp, dps):  # fmt: skip
                row_ = row if out_row else -1
                _dp_finish(dp_dt, dp_units, dp_obs, dp_f, dp_ut, dp_sv, dp_us, DPR, row_)
            else:  # the allocation needs its linear program: this step ends the call
                pause = True
        last = m == m1 - 1 or pause
        if ncomp > 0:
            for c in range(ncol):
                for t_ in range(ntank):
                    for i in range(6):
                        t0n[c, t_, i] = 0.0
                for t_ in range(ntank):
                    for i in range(6):
                        s = 0.0
                        for j in range(6):
                            s += Sa[t_, i, j] * nd[j, c]
                        for j in range(nsx):
                            s += Sx[t_, i, j] * xT[c, j]
                        qt[i] = s
                    if c == 0 and out_row:  # the tank's wall loads, tank axes
                        for i in range(6):
                            s = t0t[0, t_, i]
                            for j in range(6):
                                s += MqA[t_, i, j] * nd[j, 0]
                            for j in range(nsx):
                                s += MqX[t_, i, j] * xT[0, j]
                            TL[row, t_, i] = s
                    for cc in range(ncomp):
                        if comp_tank[cc] != t_:
                            continue
                        for i in range(6):
                            s = 0.0
                            for j in range(6):
                                s += comp_S[cc, i, j] * qt[j]
                            qc[i] = s
                            qc_last[cc, i, c] = s
                        o = comp_off[cc]
                        if last:  # the complete states (_advance)
                            _correct_predict(eta[c], v[c], a[c], es[c], vs[c], qt, o,
                                             o + comp_nm[cc], damped, dt, Gq, Dd, lam, two_zw,
                                             W0t, W1t, bb, c1, t0n[c, t_])  # fmt: skip
                        else:  # mode by mode class: only the nonzero rows of Γ S_c and W0, W1
                            for k in range(comp_cls[cc], comp_cls[cc + 1]):
                                ko, ke = cls_off[k], cls_off[k] + cls_n[k]
                                if cls_nw[k] < 0:  # any other pattern: the full update
                                    _correct_predict(eta[c], v[c], a[c], es[c], vs[c], qt, ko, ke,
                                                     damped, dt, Gq, Dd, lam, two_zw, W0t, W1t,
                                                     bb, c1, t0n[c, t_])  # fmt: skip
                                else:
                                    _advance(es[c], vs[c], eta[c], c == 0, qt, ko, ke, dt, Gq, W0t,
                                             W1t, Dd, lam, two_zw, bb, cls_ng[k], cls_g[k, 0],
                                             cls_g[k, 1], cls_nw[k], cls_w[k, 0], cls_w[k, 1],
                                             t0n[c, t_], damped)  # fmt: skip
        # ---- a run that has left the numbers: stop, the caller reports it
        finite = True
        for i in range(12):
            if not np.isfinite(c_[i, 0]):
                finite = False
        # ---- advance
        for c in range(ncol):
            for i in range(n):
                x[i, c] = xT[c, i]
            for i in range(12):
                u_n[i, c] = ut[i, c]
            for i in range(6):
                tT[i, c] = tauT[i, c]
        for i in range(12):
            g_m[i] = g_n[i]
            g_n[i] = d[i]
        if wv_on:
            for c in range(ncol):
                for i in range(6):
                    tw[i, c] = tw1[i, c]
            for i in range(6):
                lf_m[i] = lf_n[i]
            _lf_pose(x, ncol, lf_n)
        if out_row:
            for i in range(12):
                X[row, i] = x[i, 0]
                s = mt[0, i - 6] if ms_on and i >= 6 else 0.0
                for j in range(min(a12_end[i], nv)):
                    s += A12[i, j] * xT[0, j]
                for j in range(12):
                    s += B12[i, j] * u_n[j, 0]
                if dpon:  # with the thrust at that instant
                    for j in range(6):
                        s += B12[i, 6 + j] * lnow[j]
                XD[row, i] = s
                if ncol > 1:
                    XW[row, i] = x[i, 1]
            for i in range(6):
                TT[row, i] = tT[i, 0]
                if wv_on:
                    w1_ = tw[i, 1] if ncol > 1 else tw[i, 0]
                    TWV[row, i] = w1_
                    TWV[row, 6 + i] = tw[i, 0] - w1_
            IT[row] = k_iter
            e0 = eta[0]
            for r_ in range(PRe.shape[0]):
                s = _rowdot(PRe[r_], e0)
                for cc in range(ncomp):
                    for i in range(6):
                        s += PRq[r_, cc, i] * qc_last[cc, i, 0]
                PR[row, r_] = s
            if ((m + 1) // output_every) % field_every == 0 and ncomp > 0:
                jf = nfield[0]
                frows[jf] = (m + 1) // output_every
                for kk in range(Mtot):
                    FE[jf, kk] = e0[kk]
                for cc in range(ncomp):
                    for i in range(6):
                        FQ[jf, cc, i] = qc_last[cc, i, 0]
                nfield[0] = jf + 1
        if not finite:
            stats[3] = m + 1
            return
        if pause:  # the caller makes the allocation and calls again from step m + 1
            stats[4] = m + 1
            dps.flag[0] = 1
            return


@njit(cache=True, fastmath=True, error_model="numpy")
def _lf_pose(x, ncol, out):
    """η_LF = η − η_WF (:func:`slosh_cli.kernels.step.lf_pose`)."""
    for i in range(6):
        out[i] = x[i, 0]
    if ncol < 2:
        return
    c, s = math.cos(x[5, 0]), math.sin(x[5, 0])
    out[0] -= c * x[0, 1] - s * x[1, 1]
    out[1] -= s * x[0, 1] + c * x[1, 1]
    for i in range(2, 6):
        out[i] -= x[i, 1]


# --------------------------------------------------------------------------- DP closed loop
#: The DP system's constants as the compiled loop takes them, from the dict of
#: :meth:`slosh_cli.kernels.closed_loop.DPControl.compiled_inputs` (its other keys in quotes):
#: dt [s]; the set-point "setpoint" (3,) NED; ``ref_model`` the third-order reference model's
#: step matrix "RW" (9 × 12) (False: set-point steps); the observer's "F0", "Fc", "Fs"
#: (21 × 21, times Δt) with ``has_obs``; the PID's "K" (3 × 15), "Ki" (3 × 3) and integral
#: clamp "zmax" (3,); ``units`` (thruster units, the extended-thrust allocator) or the box
#: allocator ("box_lim" (3,), ``yaw_first``); the allocator's "pinv" (k × 3), ``Bt`` (3 × k)
#: and per unit ``az``, ``jx``, ``jy``, ``a_fixed``, ``ulim``; the actuators' "ct", "n_max",
#: "p0", "cp", "cmax", "rate", "lag" = e^{−Δt/τ_m} (m,), "pos3" (m × 3). :func:`pack_dp` packs
#: them into ``dpf``, ``dut``, ``dpk`` and the observer's F on its pattern
#: (:func:`observer_pattern`, :func:`observer_values`) into ``obs``, ``oidx``. Also the
#: kernel's H = (P + Q)[:, 6:12] (n × 6) and Lw (6 × 6, the tank closure's weight of the held
#: load), and the saturated allocation's linear program (``lp_on``; its arrays
#: :func:`slosh_cli.kernels.alloc_lp.lp_inputs`), which takes ``az`` … ``ulim`` and ``Bt``.
DPParams = namedtuple(
    "DPParams",
    "on dt ref_model has_obs units yaw_first az jx jy a_fixed ulim Bt H Lw lp_on lp_G lp_h lp_c "
    "lp_BT lp_T lp_cold dpf dut dpk obs oidx",
)
#: The DP loop's states (in place), all of them in ``dsv`` and ``dus`` (:func:`pack_dp`): the
#: reference model [η_d, η̇_d, η̈_d per axis; r] "xr" (12,), the observer's "w" (21,), the PID
#: integral "z", error "e" and (cos ψ̂, sin ψ̂) "cs"; the actuators "c", ``angle`` (m,); the
#: thrust load at the step start ``load_now`` and over the step ``load`` (6,); the actuators
#: after the step "c1", "a1" and their load "l1"; the measurement "y" (3,); the command
#: ``tau_cmd`` and the estimates "eta_h", "nu_h" (3,) of the last control; the allocation (unit
#: thrusts ``athrust``, angles ``aangle``, force ``atau`` (3,), scale ``ascale`` (2,)); work
#: "v", "u" (21,). The tuple holds the views the loop uses outside its helpers (the loads and
#: the linear program's allocation), ``flag`` (0 running, 1 waiting for the allocation, 2
#: given) and the linear program's warm bases, work arrays and counts (``lp_*``,
#: :func:`slosh_cli.kernels.alloc_lp.lp_inputs`); the dict of
#: :meth:`~slosh_cli.kernels.closed_loop.DPControl.compiled_inputs` keeps every view by name.
DPState = namedtuple(
    "DPState",
    "load_now load tau_cmd angle athrust aangle atau ascale flag lp_W lp_E lp_f lp_A lp_Ai lp_vec "
    "lp_active lp_stats lp_u dsv dus",
)

_TWO_PI = 2.0 * math.pi


def observer_pattern(F0, Fc, Fs) -> tuple[np.ndarray, np.ndarray]:
    """(ptr (n + 1,), idx) int64: the columns of each row where F0, Fc or Fs is not zero (101 of
    the 441 entries of the passive observer's; packed into :data:`DPParams` ``oidx`` by
    :func:`pack_dp`)."""
    nz = (np.asarray(F0) != 0.0) | (np.asarray(Fc) != 0.0) | (np.asarray(Fs) != 0.0)
    ptr = np.concatenate([[0], np.cumsum(nz.sum(axis=1))]).astype(np.int64)
    return ptr, np.nonzero(nz)[1].astype(np.int64)


def observer_values(F0, Fc, Fs, ptr, idx) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The entries of F0, Fc, Fs on the pattern (ptr, idx) of :func:`observer_pattern`, in its
    order (rows 0–2 of :data:`DPParams` ``obs``, :func:`pack_dp`)."""
    rows = np.repeat(np.arange(len(ptr) - 1), np.diff(ptr))
    return tuple(np.ascontiguousarray(np.asarray(M, float)[rows, idx]) for M in (F0, Fc, Fs))


# ---- the DP loop's arrays packed (few arrays per call: numba counts the references of each)
def _offsets(fields) -> dict:
    o, out = 0, {}
    for name, size in fields:
        out[name] = (o, size)
        o += size
    out["_size"] = (o, 0)
    return out


#: The DP loop's fixed-size states in one vector ``dsv`` (:data:`DPState`): name → (offset,
#: size); ``ue``, last, is the allocation's work space: 21 at the least, k where the allocator
#: has more variables (:func:`pack_dp`).
DP_STATE = _offsets((("xr", 12), ("w", 21), ("z", 3), ("e", 3), ("cs", 2), ("load_now", 6),
                     ("load", 6), ("l1", 6), ("y", 3), ("tau_cmd", 3), ("eta_h", 3),
                     ("nu_h", 3), ("atau", 3), ("ascale", 2), ("v", 21), ("u", 21),
                     ("ue", 21)))  # fmt: skip
#: The rows of the units' states ``dus`` (6 × max(m, 3)): c, angle, c1, a1 (m each), athrust,
#: aangle.
DP_UNIT_STATE = ("c", "angle", "c1", "a1", "athrust", "aangle")
#: The DP system's constant vectors and matrices in one vector ``dpf`` (:data:`DPParams`; K,
#: Ki and RW row by row).
DP_CONST = _offsets((("setpoint", 3), ("box_lim", 3), ("zmax", 3), ("Ki", 9), ("K", 45),
                     ("RW", 108)))  # fmt: skip
#: The rows of the units' table ``dut`` (15 × m): the allocator's az, jx, jy, a_fixed, ulim
#: and the actuators' ct, n_max, p0, cp, cmax, rate, lag and position (x, y, z) (the integer
#: ones as floats).
DP_UNITS = ("az", "jx", "jy", "a_fixed", "ulim", "ct", "n_max", "p0", "cp", "cmax", "rate",
            "lag", "px", "py", "pz")  # fmt: skip

_XR, _W, _Z, _E, _CS = (DP_STATE[k][0] for k in ("xr", "w", "z", "e", "cs"))
_LNOW, _LOAD, _L1, _Y, _TC = (DP_STATE[k][0] for k in ("load_now", "load", "l1", "y", "tau_cmd"))
_EH, _NH, _ATAU, _ASC = (DP_STATE[k][0] for k in ("eta_h", "nu_h", "atau", "ascale"))
_V, _U, _UE = (DP_STATE[k][0] for k in ("v", "u", "ue"))
_SET, _BOX, _ZMAX, _KI, _K, _RW = (DP_CONST[k][0] for k in ("setpoint", "box_lim", "zmax", "Ki",
                                                             "K", "RW"))  # fmt: skip
(_AZ, _JX, _JY, _AFIX, _ULIM, _CT, _NMAX, _P0, _CP, _CMAX, _RATE, _LAG, _PX, _PY,
 _PZ) = range(len(DP_UNITS))  # fmt: skip
_UC, _UANG, _UC1, _UA1, _UATH, _UAANG = range(len(DP_UNIT_STATE))


def pack_dp(prm: dict, state: dict) -> None:
    """The packed arrays of the DP loop into ``prm`` (``dpf``, ``dut``, ``dpk`` = [pinv | Btᵀ]
    (k × 6), the observer's values and work row ``obs`` (4 × nnz: F0, Fc, Fs on the pattern
    ``obs_ptr``, ``obs_idx`` in the order of ``obs_F0v`` …, then the work row of F) and
    ``oidx`` = [ptr, idx]) and ``state`` (``dsv``, ``dus``), from their arrays, in place: the
    state's arrays become views of ``dsv`` and ``dus`` (the Python side reads and writes the
    same numbers)."""
    # the work space ue (last) holds every one of the allocator's k variables
    dsv = np.zeros(_UE + max(DP_STATE["ue"][1], prm["pinv"].shape[0]))
    for k, (o, n) in DP_STATE.items():
        if k in state:
            dsv[o : o + n] = state[k]
            state[k] = dsv[o : o + n]
    m = state["c"].size
    M = max(m, state["athrust"].size)
    dus = np.zeros((len(DP_UNIT_STATE), M))
    for r, k in enumerate(DP_UNIT_STATE):
        n = m if r < 4 else M
        dus[r, :n] = state[k]
        state[k] = dus[r, :n]
    state["dsv"], state["dus"] = dsv, dus
    dpf = np.zeros(DP_CONST["_size"][0])
    for k, (o, n) in DP_CONST.items():
        if k in prm:
            dpf[o : o + n] = np.asarray(prm[k], float).ravel()
    pos = np.asarray(prm["pos3"], float).reshape(-1, 3)
    cols = {**{k: prm[k] for k in DP_UNITS[:12]}, "px": pos[:, 0], "py": pos[:, 1],
            "pz": pos[:, 2]}  # fmt: skip
    dut = np.zeros((len(DP_UNITS), pos.shape[0]))
    for r, k in enumerate(DP_UNITS):
        dut[r] = np.asarray(cols[k], float)
    k_ = prm["pinv"].shape[0]
    dpk = np.zeros((k_, 6))
    dpk[:, :3] = prm["pinv"]
    dpk[:, 3:] = np.asarray(prm["Bt"]).T
    prm["dpf"], prm["dut"], prm["dpk"] = dpf, dut, dpk
    prm["obs"] = np.vstack([prm["obs_F0v"], prm["obs_Fcv"], prm["obs_Fsv"],
                            np.zeros(prm["obs_idx"].size)])  # fmt: skip
    prm["oidx"] = np.concatenate([prm["obs_ptr"], prm["obs_idx"]]).astype(np.int64)


def dp_arrays(controller, n_out: int, dt: float, H, Lw) -> tuple:
    """(:data:`DPParams`, :data:`DPState`, the state's arrays by name, the DP history rows) of
    the compiled loops for ``controller`` (a :class:`slosh_cli.kernels.closed_loop.DPControl`
    after its first control; None: DP off — arrays of the same types, ``on`` False): ``n_out``
    output rows, the step ``dt`` [s], ``H`` (n × 6) the linear step's map of a load held over
    the step, ``Lw`` (6 × 6) the tank closure's map of it (zeros where the caller's loop makes
    it itself). The state's arrays are views of the packed ones (:func:`pack_dp`): the
    controller's :meth:`~slosh_cli.kernels.closed_loop.DPControl.allocate_paused` and
    :meth:`~slosh_cli.kernels.closed_loop.DPControl.take_compiled` read and write them."""
    got = controller.compiled_inputs() if controller is not None else None
    if got is None:
        z, zi = np.zeros(0), np.zeros(0, np.int64)
        z21 = np.zeros((21, 21))
        prm = {"on": False, "dt": dt, "setpoint": np.zeros(3), "ref_model": False,
               "RW": np.zeros((9, 12)), "has_obs": False, "F0": z21, "Fc": z21, "Fs": z21,
               "K": np.zeros((3, 15)), "Ki": np.zeros((3, 3)), "zmax": np.zeros(3),
               "units": False, "yaw_first": True, "box_lim": np.ones(3),
               "pinv": np.zeros((0, 3)), "Bt": np.zeros((3, 0)), "az": zi, "jx": zi,
               "jy": zi, "a_fixed": z, "ulim": z, "ct": z, "n_max": z, "p0": z, "cp": zi,
               "cmax": z, "rate": z, "lag": z, "pos3": np.zeros((0, 3))}  # fmt: skip
        state = {k: np.zeros(v) for k, v in (("xr", 12), ("w", 21), ("z", 3), ("e", 3),
                 ("cs", 2), ("c", 0), ("angle", 0), ("load_now", 6), ("load", 6), ("c1", 0),
                 ("a1", 0), ("l1", 6), ("y", 3), ("tau_cmd", 3), ("eta_h", 3), ("nu_h", 3),
                 ("athrust", 3), ("aangle", 3), ("atau", 3), ("ascale", 2), ("v", 21),
                 ("u", 21))}  # fmt: skip
        state["flag"] = np.zeros(1, np.int64)
        lp_prm, lp_state = alloc_lp.lp_inputs(None)
        prm.update(lp_prm)
        prm["obs_ptr"], prm["obs_idx"] = observer_pattern(z21, z21, z21)
        state.update(lp_state)
        rec, dst = np.zeros((n_out, 0)), None
    else:
        prm, state = got
        rec, dst = controller.rec, state
    prm["obs_F0v"], prm["obs_Fcv"], prm["obs_Fsv"] = observer_values(
        prm["F0"], prm["Fc"], prm["Fs"], prm["obs_ptr"], prm["obs_idx"]
    )
    pack_dp(prm, state)  # the step's helpers take the packed arrays (dst: their views)
    prm["H"] = np.ascontiguousarray(H)
    prm["Lw"] = np.ascontiguousarray(Lw)
    return (DPParams(**{k: prm[k] for k in DPParams._fields}),
            DPState(**{k: state[k] for k in DPState._fields}), dst, rec)  # fmt: skip


@njit(cache=True, fastmath=True, error_model="numpy")
def _dp_start(dpp, dps, DPR, m0, every, row0):
    """The start of a call of a compiled loop with the DP loop (:func:`march_steps`,
    :func:`slosh_cli.kernels.nonlinear_coupled.march_mixed`): a call resumed after the caller
    made the allocation the loop paused for (``flag`` 2) finishes that control (its history row,
    when step m0 is an output row); returns the packed arrays the step's helpers take, as the
    loop's locals (has_obs, units, ref_model, yaw_first, dt, dpf, dut, dpk, obs, oidx, dsv, dus,
    m). The helpers take a few arrays, not the ≈ 80 of the tuples: numba counts the references
    of each array a call is given, in and out, ≈ 20 ns each, every step."""
    if dpp.on and dps.flag[0] == 2:
        row_ = m0 // every - row0 if m0 % every == 0 else -1
        _dp_finish(dpp.dt, dpp.units, dpp.has_obs, dpp.dpf, dpp.dut, dps.dsv, dps.dus, DPR, row_)
        dps.flag[0] = 0
    return (dpp.has_obs, dpp.units, dpp.ref_model, dpp.yaw_first, dpp.dt, dpp.dpf, dpp.dut,
            dpp.dpk, dpp.obs, dpp.oidx, dps.dsv, dps.dus, dpp.dut.shape[1])  # fmt: skip


@njit(cache=True, fastmath=True, error_model="numpy")
def _dp_advance(has_obs, units, obs, oidx, dsv, dus, m):
    """After the vessel step (:meth:`slosh_cli.kernels.closed_loop.DPControl.advance`): the
    observer by one RK4 step with the measurement y of the last control and the load delivered
    over the step (:meth:`slosh_cli.vessel.dp.PassiveObserver.step`: Horner's form of the
    polynomial of F), then the m actuators' states after the step (c, angle, load_now ← c1, a1,
    l1). F = F₀ + cos ψ F_c + sin ψ F_s is built and applied over its pattern's entries alone
    (``obs`` rows 0–2: the values in the order of the pattern ``oidx`` = [ptr (22,), idx]; row 3
    the work row Fv; :func:`_mv21`): the dense sums without their exact zeros, so the same
    floats. The packed arrays of :func:`pack_dp`."""
    if has_obs:
        w = dsv[_W : _W + 21]
        psi = dsv[_Y + 2]
        yh = w[8] + w[5]
        w[15] = dsv[_Y]
        w[16] = dsv[_Y + 1]
        w[17] = yh + ((psi - yh + math.pi) % _TWO_PI - math.pi)
        w[18], w[19], w[20] = dsv[_LOAD], dsv[_LOAD + 1], dsv[_LOAD + 5]
        c, sn = math.cos(psi), math.sin(psi)
        nnz = obs.shape[1]
        for q in range(nnz):
            obs[3, q] = (obs[1, q] * c + obs[0, q]) + obs[2, q] * sn
        _mv21(obs, oidx, dsv, _W, _V)
        for i in range(21):
            dsv[_V + i] = dsv[_V + i] * 0.25 + dsv[_W + i]
        _mv21(obs, oidx, dsv, _V, _U)
        for i in range(21):
            dsv[_U + i] = dsv[_U + i] * (1.0 / 3.0) + dsv[_W + i]
        _mv21(obs, oidx, dsv, _U, _V)
        for i in range(21):
            dsv[_V + i] = dsv[_V + i] * 0.5 + dsv[_W + i]
        _mv21(obs, oidx, dsv, _V, _U)
        for i in range(21):
            dsv[_W + i] += dsv[_U + i]
    if units:
        for i in range(m):
            dus[_UC, i] = dus[_UC1, i]
            dus[_UANG, i] = dus[_UA1, i]
        for i in range(6):
            dsv[_LNOW + i] = dsv[_L1 + i]


@njit(cache=True, fastmath=True, error_model="numpy")
def _mv21(obs, oidx, dsv, xo, oo):
    """dsv[oo:oo + 21] = F dsv[xo:xo + 21] over the entries of F's pattern (row i: the values
    ``obs[3, ptr[i]:ptr[i + 1]]`` at the columns ``idx[ptr[i]:ptr[i + 1]]``, in order;
    ``oidx`` = [ptr (22,), idx]): the dense product's sum without its exact zeros, so the same
    floats."""
    for i in range(21):
        t = 0.0
        for q in range(oidx[i], oidx[i + 1]):
            t += obs[3, q] * dsv[xo + oidx[22 + q]]
        dsv[oo + i] = t


@njit(cache=True, fastmath=True, error_model="numpy")
def _dp_command(ref_model, has_obs, units, yaw_first, dpf, dut, dpk, dsv, dus, y0, y1, y5, n0,
                n1, n5):  # fmt: skip
    """The first half of a control (:meth:`slosh_cli.kernels.closed_loop.DPControl.control`):
    the measurement y = [x, y, ψ] NED, the reference model's step, the PID command on the
    observer's estimates (or on y and ν = [u, v, r] unfiltered) and the allocation by the weighted
    pseudo-inverse (or the box limits). Returns True with the allocation in ``athrust``,
    ``aangle``, ``atau``, ``ascale``; False when the pseudo-inverse violates a unit's limit (the
    caller then takes the linear program: :func:`_dp_saturated`). The packed arrays of
    :func:`pack_dp`."""
    dsv[_Y], dsv[_Y + 1], dsv[_Y + 2] = y0, y1, y5
    if ref_model:  # ReferenceModel.step
        psi_d = dsv[_XR + 6]
        dsv[_XR + 9], dsv[_XR + 10] = dpf[_SET], dpf[_SET + 1]
        dsv[_XR + 11] = psi_d + ((dpf[_SET + 2] - psi_d + math.pi) % _TWO_PI - math.pi)
        for i in range(9):
            t = 0.0
            for j in range(12):
                t += dpf[_RW + 12 * i + j] * dsv[_XR + j]
            dsv[_V + i] = t
        for i in range(9):
            dsv[_XR + i] = dsv[_V + i]
    else:  # StepSetpoint
        dsv[_XR], dsv[_XR + 3], dsv[_XR + 6] = dpf[_SET], dpf[_SET + 1], dpf[_SET + 2]
    if has_obs:
        for i in range(3):
            dsv[_EH + i] = dsv[_W + 6 + i]
            dsv[_NH + i] = dsv[_W + 12 + i]
    else:
        dsv[_EH], dsv[_EH + 1], dsv[_EH + 2] = y0, y1, y5
        dsv[_NH], dsv[_NH + 1], dsv[_NH + 2] = n0, n1, n5
    # PIDController.command_list
    x0, v0, a0 = dsv[_XR], dsv[_XR + 1], dsv[_XR + 2]
    x1, v1, a1 = dsv[_XR + 3], dsv[_XR + 4], dsv[_XR + 5]
    x2, v2, a2 = dsv[_XR + 6], dsv[_XR + 7], dsv[_XR + 8]
    h0, h1, h2 = dsv[_EH], dsv[_EH + 1], dsv[_EH + 2]
    e2 = (h2 - x2 + math.pi) % _TWO_PI - math.pi
    e0, e1 = h0 - x0, h1 - x1
    c, sn = math.cos(h2), math.sin(h2)
    dsv[_E], dsv[_E + 1], dsv[_E + 2] = e0, e1, e2
    dsv[_CS], dsv[_CS + 1] = c, sn
    z0, z1, z2 = dsv[_Z], dsv[_Z + 1], dsv[_Z + 2]
    q = dsv[_U : _U + 15]  # work space (15 of 21)
    q[0], q[1], q[2] = c * e0 + sn * e1, c * e1 - sn * e0, e2
    q[3], q[4], q[5] = dsv[_NH], dsv[_NH + 1], dsv[_NH + 2]
    q[6], q[7], q[8] = c * z0 + sn * z1, c * z1 - sn * z0, z2
    q[9], q[10], q[11] = c * v0 + sn * v1, c * v1 - sn * v0, v2
    q[12], q[13], q[14] = c * a0 + sn * a1, c * a1 - sn * a0, a2
    for i in range(3):
        t = 0.0
        for j in range(15):
            t += dpf[_K + 15 * i + j] * q[j]
        dsv[_TC + i] = t
    t0, t1, t2 = dsv[_TC], dsv[_TC + 1], dsv[_TC + 2]
    if not units:  # BoxAllocator.allocate_list
        L0, L1, L2 = dpf[_BOX], dpf[_BOX + 1], dpf[_BOX + 2]
        r0, r1, r2 = abs(t0) / L0, abs(t1) / L1, abs(t2) / L2
        if yaw_first:
            b = 1.0 / max(1.0, r2)
            a = 1.0 / max(1.0, max(r0, r1))
            o0, o1, o2 = a * t0, a * t1, b * t2
        else:
            a = b = 1.0 / max(1.0, max(r0, max(r1, r2)))
            o0, o1, o2 = a * t0, a * t1, a * t2
        o0 = min(max(o0, -L0), L0)
        o1 = min(max(o1, -L1), L1)
        o2 = min(max(o2, -L2), L2)
        dsv[_ATAU], dsv[_ATAU + 1], dsv[_ATAU + 2] = o0, o1, o2
        dus[_UATH, 0], dus[_UATH, 1], dus[_UATH, 2] = o0, o1, o2
        dsv[_ASC], dsv[_ASC + 1] = a, b
        return True
    # Allocator.allocate_list: the weighted pseudo-inverse and the limit check
    k = dpk.shape[0]
    for j in range(k):
        dsv[_UE + j] = dpk[j, 0] * t0 + dpk[j, 1] * t1 + dpk[j, 2] * t2
    ok = True
    for i in range(dut.shape[1]):  # Allocator._unit_list
        ix = int(dut[_JX, i])
        lim = dut[_ULIM, i]
        if dut[_AZ, i] != 0.0:
            ux, uy = dsv[_UE + ix], dsv[_UE + int(dut[_JY, i])]
            mag = math.hypot(ux, uy)
            dus[_UATH, i] = mag
            if mag <= 1e-9 * lim:
                dus[_UAANG, i] = dus[_UANG, i]
            else:
                dus[_UAANG, i] = math.atan2(uy, ux)
        else:
            mag = abs(dsv[_UE + ix])
            dus[_UATH, i] = dsv[_UE + ix]
            dus[_UAANG, i] = dut[_AFIX, i]
        if mag > lim * (1 + 1e-12):
            ok = False
    if not ok:
        return False
    for i in range(3):
        t = 0.0
        for j in range(k):
            t += dpk[j, 3 + i] * dsv[_UE + j]
        dsv[_ATAU + i] = t
    dsv[_ASC] = dsv[_ASC + 1] = 1.0
    return True


@njit(cache=True, fastmath=True, error_model="numpy")
def _dp_saturated(dp, s):
    """The allocation of the command ``tau_cmd`` that :func:`_dp_command` found beyond a unit's
    limit: the linear program of :meth:`slosh_cli.vessel.allocation.Allocator.allocate_list`
    compiled (:func:`slosh_cli.kernels.alloc_lp.saturated`, ``lp_on``), into ``athrust``,
    ``aangle``, ``atau``, ``ascale``. Returns False when that is off or failed — the reference's
    program is then made by the caller (the loop pauses). Rare: it takes the tuples."""
    if not dp.lp_on:
        return False
    t0, t1, t2 = s.tau_cmd[0], s.tau_cmd[1], s.tau_cmd[2]
    # the saturated allocation's linear program, compiled (slosh_cli.kernels.alloc_lp)
    a, b = alloc_lp.saturated(dp.lp_G, dp.lp_h, dp.lp_c, dp.lp_BT, dp.lp_cold, t0, t1, t2,
                              dp.yaw_first, s.lp_W[0], s.lp_W[1], s.lp_E, s.lp_f, s.lp_A,
                              s.lp_Ai, s.lp_vec, s.lp_active, s.lp_stats, s.lp_u,
                              dp.lp_T)  # fmt: skip
    if a < 0.0:  # the method failed (not met in the tests): the reference's program
        return False
    alloc_lp.unit_commands(s.lp_u, dp.az, dp.jx, dp.jy, dp.a_fixed, dp.ulim, s.angle, dp.Bt,
                           s.athrust, s.aangle, s.atau)  # fmt: skip
    s.ascale[0], s.ascale[1] = a, b
    return True


@njit(cache=True, fastmath=True, error_model="numpy")
def _dp_finish(dt, units, has_obs, dpf, dut, dsv, dus, rec, row):
    """The second half of a control: the PID integral with its anti-windup
    (:meth:`slosh_cli.vessel.dp.PIDController.integrate`), the actuators over the step
    (:meth:`slosh_cli.vessel.thrusters.ThrusterSystem.step_list`) and the thrust load held over
    it (the mean of its values at the step ends) into ``load``; the DP history row ``row`` of
    ``rec`` (row < 0: none). The packed arrays of :func:`pack_dp`."""
    sat0 = dsv[_ASC] < 1.0 - 1e-9
    sat1 = dsv[_ASC + 1] < 1.0 - 1e-9
    e0, e1, e2 = dsv[_E], dsv[_E + 1], dsv[_E + 2]
    d0, d1, d2 = e0 * dt, e1 * dt, e2 * dt
    if sat0 or sat1:
        cc_, sn = dsv[_CS], dsv[_CS + 1]
        b0, b1, b2 = cc_ * d0 + sn * d1, -sn * d0 + cc_ * d1, d2
        g0 = dpf[_KI] * b0 + dpf[_KI + 1] * b1 + dpf[_KI + 2] * b2
        g1 = dpf[_KI + 3] * b0 + dpf[_KI + 4] * b1 + dpf[_KI + 5] * b2
        g2 = dpf[_KI + 6] * b0 + dpf[_KI + 7] * b1 + dpf[_KI + 8] * b2
        t0, t1, t2 = dsv[_TC], dsv[_TC + 1], dsv[_TC + 2]
        if sat0 and -(g0 * t0 + g1 * t1) > 0:
            d0 = d1 = 0.0
        if sat1 and -g2 * t2 > 0:
            d2 = 0.0
    z0 = min(max(dsv[_Z] + d0, -dpf[_ZMAX]), dpf[_ZMAX])
    z1 = min(max(dsv[_Z + 1] + d1, -dpf[_ZMAX + 1]), dpf[_ZMAX + 1])
    z2 = min(max(dsv[_Z + 2] + d2, -dpf[_ZMAX + 2]), dpf[_ZMAX + 2])
    dsv[_Z], dsv[_Z + 1], dsv[_Z + 2] = z0, z1, z2
    m = dut.shape[1]
    if units:
        for i in range(m):  # commands_list, step_list
            lim = dut[_ULIM, i]
            t = dus[_UATH, i]
            t = -lim if t < -lim else (lim if t > lim else t)
            ct = dut[_CT, i]
            if dut[_CP, i] != 0.0:
                cc = t / (ct * dut[_NMAX, i] ** 2) * dut[_P0, i]
            else:
                cc = math.copysign(math.sqrt(abs(t) / ct), t)
            cm = dut[_CMAX, i]
            cc = -cm if cc < -cm else (cm if cc > cm else cc)
            dus[_UC1, i] = cc + (dus[_UC, i] - cc) * dut[_LAG, i]
            if dut[_AZ, i] != 0.0:
                d = (dus[_UAANG, i] - dus[_UANG, i] + math.pi) % _TWO_PI - math.pi
                r = dut[_RATE, i] * dt
                dus[_UA1, i] = dus[_UANG, i] + (-r if d < -r else (r if d > r else d))
            else:
                dus[_UA1, i] = dus[_UANG, i]
        X = Y = K = Mo = N = 0.0  # load_list(thrust_list(c1), a1)
        for i in range(m):
            ci = dus[_UC1, i]
            ct = dut[_CT, i]
            if dut[_CP, i] != 0.0:
                t = ct * (ci / dut[_P0, i]) * dut[_NMAX, i] ** 2
            else:
                t = ct * ci * abs(ci)
            lim = dut[_ULIM, i]
            t = -lim if t < -lim else (lim if t > lim else t)
            a = dus[_UA1, i]
            fx, fy = t * math.cos(a), t * math.sin(a)
            X += fx
            Y += fy
            K -= dut[_PZ, i] * fy
            Mo += dut[_PZ, i] * fx
            N += dut[_PX, i] * fy - dut[_PY, i] * fx
        dsv[_L1], dsv[_L1 + 1], dsv[_L1 + 2] = X, Y, 0.0
        dsv[_L1 + 3], dsv[_L1 + 4], dsv[_L1 + 5] = K, Mo, N
        for i in range(6):
            dsv[_LOAD + i] = 0.5 * (dsv[_LNOW + i] + dsv[_L1 + i])
    else:
        dsv[_LOAD], dsv[_LOAD + 1], dsv[_LOAD + 2] = dsv[_ATAU], dsv[_ATAU + 1], 0.0
        dsv[_LOAD + 3], dsv[_LOAD + 4], dsv[_LOAD + 5] = 0.0, 0.0, dsv[_ATAU + 2]
        for i in range(6):  # the simple form's force acts at once
            dsv[_LNOW + i] = dsv[_LOAD + i]
    if row >= 0:
        for i in range(3):
            rec[row, i] = dsv[_TC + i]
            rec[row, 3 + i] = dsv[_ATAU + i]
            rec[row, 9 + i] = dsv[_XR + 3 * i]
            rec[row, 12 + i] = dsv[_EH + i]
            rec[row, 15 + i] = dsv[_NH + i]
            rec[row, 18 + i] = dsv[_W + 9 + i] if has_obs else 0.0
        rec[row, 6], rec[row, 7], rec[row, 8] = dsv[_LOAD], dsv[_LOAD + 1], dsv[_LOAD + 5]
        if units:
            for i in range(m):
                rec[row, 21 + i] = dus[_UC, i]
                rec[row, 21 + m + i] = dus[_UANG, i]
