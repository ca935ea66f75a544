"""The saturated thrust allocation's linear program, compiled (numba; docs/thrusters_dp.md
"The compiled linear program"; docs/performance.md "DP in the compiled step").

The same linear program as :meth:`slosh_cli.vessel.allocation.Allocator._solve_lp` (scipy HiGHS,
the reference): over x = [v (k), s (k), σ] (v = u / T the extended thrust components relative
to their unit's capacity, s ≥ |v| their L1 effort, σ the scale)

    min  −σ + Σ ε_j s_j   (ε_j = :func:`~slosh_cli.vessel.allocation.effort_weights`)
    s.t. (B T v − σ g) / r = f / r        (3 equalities: τ = f + σ g, rows scaled by r)
         cos θ_i v_x + sin θ_i v_y ≤ cos(π/32)   (each azimuth's inscribed 32-gon)
         ±v_j − s_j ≤ 0,   −1 ≤ v_j ≤ 1 (fixed units),   0 ≤ σ ≤ 1,

with f = [0, 0, N], g = [X, Y, 0] (yaw priority: the largest α = σ with [αX, αY, N] feasible),
f = 0, g = [0, 0, N] (its fallback β) or f = 0, g = τ (direction priority). The bounds
0 ≤ s ≤ 1 of the reference and the box rows of the azimuth components are left out: they are
implied (s_j = |v_j| at every optimum since ε_j > 0; the 32-gon lies inside the box), so the
optimal set is the same.

Method: a dense active-set (simplex) method in the inequality form (Fletcher 1987, *Practical
Methods of Optimization* §8.3; Nocedal & Wright 2006 §16.5): a vertex is n = 2k + 1 active
constraints — the 3 equalities and n − 3 inequality rows — whose matrix A_W is inverted
explicitly (Gauss–Jordan with partial pivoting, then a rank-one update per exchange). The
basis of the last solve is the warm start of the next (the command moves little in a step):

* primal and dual feasible: optimal at once (the usual case);
* primal feasible: primal steps (drop the inequality with the most negative multiplier, move
  along its edge to the first blocking row; Dantzig's rule, Bland's after 50 steps);
* dual feasible: dual steps (add the most violated row, drop the active row the multipliers'
  ratio test names; no such row: the program is infeasible);
* neither, or a singular basis: a cold start. The programs with f = 0 start at x = 0 (feasible;
  basis :func:`lp_arrays` ``cold``); the yaw program starts from the optimum of its fallback
  (β = 1 there means [0, 0, N] is feasible, and that vertex with σ = 0 is a vertex of the yaw
  program; β < 1: the yaw program is infeasible and β is the answer).

The vertex is finally refined by one step of iterative refinement on A_W x = b_W (from a fresh
factorisation if the basis was exchanged).

Numba's disk cache does not follow calls across files: after a change here, its cached
``march_steps`` of :mod:`slosh_cli.kernels.compiled` (which calls :func:`saturated`) would keep
the old code. The cache folder is therefore named by a digest of this file among the kernels'
sources (:mod:`slosh_cli.kernels.jit_cache`): a change here starts a new cache.
"""

from __future__ import annotations

import math

import numpy as np

from slosh_cli.vessel.allocation import N_POLY, effort_weights

try:  # numba is a dependency; guarded as in slosh_cli.kernels.compiled
    from numba import njit
except ImportError:  # pragma: no cover - exercised only without numba

    def njit(*args, **kwargs):
        def wrap(f):
            return f

        return wrap if not (args and callable(args[0])) else args[0]


#: tolerances of the active-set method: primal feasibility (rows of norm ~1, variables ≤ 1),
#: dual feasibility (multipliers of order ε … 1), smallest pivot
TOL_P, TOL_D, TOL_PIV = 1e-10, 1e-13, 1e-11
MAX_ITER = 400
#: status codes of :func:`solve_lp`
OPTIMAL, INFEASIBLE, FAILED = 0, 1, 2


def lp_arrays(allocator) -> dict:
    """The constant arrays of the linear program for an
    :class:`~slosh_cli.vessel.allocation.Allocator` (module docstring): ``G`` (p × n), ``h``
    (p,) the inequality rows, ``c`` (n,) the cost, ``BT`` = B T (3 × k) [N, N, N m per unit
    capacity], ``T`` (k,) [N], ``cold`` (n,) int the cold-start basis at x = 0 (3 equalities,
    −σ ≤ 0, v_j − s_j ≤ 0 for all j and −v_j − s_j ≤ 0 for all but three components whose columns
    of B are independent). Row numbering of a basis: 0–2 the equalities, 3 + r inequality r."""
    B = np.asarray(allocator.B, float)
    T = np.asarray(allocator.T, float)
    owner, comp, az = allocator.owner, allocator.comp, allocator.azimuth
    k = B.shape[1]
    n = 2 * k + 1
    rows, h = [], []
    rad = math.cos(math.pi / N_POLY)
    th = 2 * math.pi * np.arange(N_POLY) / N_POLY
    for i in np.flatnonzero(az):
        jx = int(np.flatnonzero((owner == i) & (comp == 0))[0])
        jy = int(np.flatnonzero((owner == i) & (comp == 1))[0])
        for t in th:
            r = np.zeros(n)
            r[jx], r[jy] = math.cos(t), math.sin(t)
            rows.append(r)
            h.append(rad)
    abs_start = len(rows)
    for sign in (1.0, -1.0):
        for j in range(k):
            r = np.zeros(n)
            r[j], r[k + j] = sign, -1.0
            rows.append(r)
            h.append(0.0)
    for j in range(k):
        if not az[owner[j]]:
            for sign in (1.0, -1.0):
                r = np.zeros(n)
                r[j] = sign
                rows.append(r)
                h.append(1.0)
    for sign, b in ((1.0, 1.0), (-1.0, 0.0)):
        r = np.zeros(n)
        r[-1] = sign
        rows.append(r)
        h.append(b)
    G = np.array(rows)
    # three independent columns of B (greedy, by Gram–Schmidt on the columns)
    piv: list[int] = []
    basis = np.zeros((3, 0))
    for j in np.argsort(-np.abs(B * T).max(axis=0), kind="stable"):
        col = B[:, j] / np.linalg.norm(B[:, j])
        res = col - basis @ (basis.T @ col)
        if np.linalg.norm(res) > 1e-6:
            piv.append(int(j))
            basis = np.column_stack([basis, res / np.linalg.norm(res)])
        if len(piv) == 3:
            break
    cold = [0, 1, 2, 3 + len(rows) - 1]
    cold += [3 + abs_start + j for j in range(k)]
    cold += [3 + abs_start + k + j for j in range(k) if j not in piv]
    c = np.concatenate([np.zeros(k), effort_weights(k), [-1.0]])
    return {"G": np.ascontiguousarray(G), "h": np.array(h), "c": c,
            "BT": np.ascontiguousarray(B * T), "T": T.copy(),
            "cold": np.array(cold, np.int64)}  # fmt: skip


def lp_work(n: int) -> dict:
    """Work arrays of :func:`solve_lp` for n variables: ``E`` (3 × n), ``f`` (3,), ``A``, ``Ai``
    (n × n), ``vec`` (6 × n), ``basis`` (n,) int, ``stats`` (4,) int [solves, steps, cold starts,
    failures]."""
    return {"E": np.zeros((3, n)), "f": np.zeros(3), "A": np.zeros((n, n)),
            "Ai": np.zeros((n, n)), "vec": np.zeros((6, n)), "basis": np.zeros(n, np.int64),
            "stats": np.zeros(4, np.int64)}  # fmt: skip


@njit(cache=True, fastmath=True, error_model="numpy")
def set_equalities(BT, fixed, g, E, f):
    """The scaled equality rows E x = f of the program τ = fixed + σ g (module docstring; the
    scaling r of the reference: max(|fixed| + |g|, 10⁻³ Σ_j |BT_ij|) per row)."""
    k = BT.shape[1]
    for i in range(3):
        a = 0.0
        for j in range(k):
            a += abs(BT[i, j])
        r = max(abs(fixed[i]) + abs(g[i]), 1e-3 * a)
        for j in range(k):
            E[i, j] = BT[i, j] / r
            E[i, k + j] = 0.0
        E[i, 2 * k] = -g[i] / r
        f[i] = fixed[i] / r


@njit(cache=True, fastmath=True, error_model="numpy")
def _row(E, G, f, h, w, out):
    """Row w of the combined numbering (0–2 equalities, 3 + r inequality r) into ``out``;
    returns its right-hand side."""
    if w < 3:
        for j in range(out.size):
            out[j] = E[w, j]
        return f[w]
    for j in range(out.size):
        out[j] = G[w - 3, j]
    return h[w - 3]


@njit(cache=True, fastmath=True, error_model="numpy")
def _invert(A, Ai):
    """Ai = A⁻¹ by Gauss–Jordan with partial pivoting (A is overwritten); False if singular."""
    n = A.shape[0]
    for i in range(n):
        for j in range(n):
            Ai[i, j] = 1.0 if i == j else 0.0
    for col in range(n):
        p = col
        big = abs(A[col, col])
        for i in range(col + 1, n):
            if abs(A[i, col]) > big:
                big, p = abs(A[i, col]), i
        if big < 1e-12:
            return False
        if p != col:
            for j in range(n):
                A[col, j], A[p, j] = A[p, j], A[col, j]
                Ai[col, j], Ai[p, j] = Ai[p, j], Ai[col, j]
        d = 1.0 / A[col, col]
        for j in range(n):
            A[col, j] *= d
            Ai[col, j] *= d
        for i in range(n):
            if i != col:
                a = A[i, col]
                if a != 0.0:
                    for j in range(n):
                        A[i, j] -= a * A[col, j]
                        Ai[i, j] -= a * Ai[col, j]
    return True


@njit(cache=True, fastmath=True, error_model="numpy")
def _vertex(Ai, b, x):
    """x = A_W⁻¹ b_W."""
    n = x.size
    for i in range(n):
        t = 0.0
        for j in range(n):
            t += Ai[i, j] * b[j]
        x[i] = t


@njit(cache=True, fastmath=True, error_model="numpy")
def _multipliers(Ai, c, lam):
    """λ = −A_W⁻ᵀ c (c + A_Wᵀ λ = 0; λ ≥ 0 on the active inequalities at an optimum)."""
    n = c.size
    for i in range(n):
        t = 0.0
        for j in range(n):
            t += Ai[j, i] * c[j]
        lam[i] = -t


@njit(cache=True, fastmath=True, error_model="numpy")
def _exchange(Ai, pos, a, tmp):
    """A_W⁻¹ after row ``pos`` of A_W is replaced by ``a`` (rank-one update; ``tmp`` (n,))."""
    n = a.size
    for j in range(n):
        t = 0.0
        for i in range(n):
            t += a[i] * Ai[i, j]
        tmp[j] = t
    piv = tmp[pos]
    for i in range(n):
        ci = Ai[i, pos] / piv
        Ai[i, pos] = ci
        for j in range(n):
            if j != pos:
                Ai[i, j] -= ci * tmp[j]


@njit(cache=True, fastmath=True, error_model="numpy")
def _factor(E, G, f, h, W, A, Ai, b):
    """A_W, its inverse and b_W for the basis W; False if singular."""
    n = W.size
    for i in range(n):
        b[i] = _row(E, G, f, h, W[i], A[i])
    return _invert(A, Ai)


@njit(cache=True, fastmath=True, error_model="numpy")
def _violation(G, h, x, W, active):
    """The largest violation max_r (G_r x − h_r) over the inactive rows and its row (−1: none
    above TOL_P); ``active`` (p,) bool marks the rows of W."""
    worst, arg = TOL_P, -1
    for r in range(G.shape[0]):
        if active[r]:
            continue
        t = -h[r]
        for j in range(x.size):
            t += G[r, j] * x[j]
        if t > worst:
            worst, arg = t, r
    return arg


@njit(cache=True, fastmath=True, error_model="numpy")
def _iterate(E, G, f, h, c, W, A, Ai, vec, active, stats):
    """Primal or dual active-set steps from the factored basis W to an optimum: OPTIMAL,
    INFEASIBLE (dual steps found no row to drop) or FAILED (neither primal nor dual feasible,
    or the step limit)."""
    n = W.size
    x, lam, b, d, a, tmp = vec[0], vec[1], vec[2], vec[3], vec[4], vec[5]
    _vertex(Ai, b, x)
    _multipliers(Ai, c, lam)
    dual_ok = True
    for i in range(3, n):
        if lam[i] < -TOL_D:
            dual_ok = False
    r = _violation(G, h, x, W, active)
    if r >= 0 and not dual_ok:
        return FAILED
    if r >= 0:  # dual steps
        for _ in range(MAX_ITER):
            if r < 0:
                break
            stats[1] += 1
            for j in range(n):
                a[j] = G[r, j]
            best, pos = 0.0, -1
            for i in range(3, n):  # μ = A_W⁻ᵀ g_r, ratio λ_i / μ_i over μ_i > 0
                mu = 0.0
                for j in range(n):
                    mu += Ai[j, i] * a[j]
                if mu > TOL_PIV:
                    q = max(lam[i], 0.0) / mu
                    if pos < 0 or q < best:
                        best, pos = q, i
            if pos < 0:
                return INFEASIBLE
            active[W[pos] - 3] = False
            W[pos] = 3 + r
            active[r] = True
            b[pos] = h[r]
            _exchange(Ai, pos, a, tmp)
            _vertex(Ai, b, x)
            _multipliers(Ai, c, lam)
            r = _violation(G, h, x, W, active)
        if r >= 0:
            return FAILED
    for it in range(MAX_ITER):  # primal steps
        bland = it >= 50
        pos, worst = -1, -TOL_D
        for i in range(3, n):
            if bland:
                if lam[i] < -TOL_D and (pos < 0 or W[i] < W[pos]):
                    pos = i
            elif lam[i] < worst:
                worst, pos = lam[i], i
        if pos < 0:
            return OPTIMAL
        stats[1] += 1
        for i in range(n):
            d[i] = -Ai[i, pos]
        step, r = 0.0, -1
        for q in range(G.shape[0]):
            if active[q]:
                continue
            gd = 0.0
            gx = -h[q]
            for j in range(n):
                gd += G[q, j] * d[j]
                gx += G[q, j] * x[j]
            if gd > TOL_PIV:
                t = max(-gx, 0.0) / gd
                if r < 0 or t < step or (bland and t == step and q < r):
                    step, r = t, q
        if r < 0:
            return FAILED  # unbounded: cannot happen (the variables are bounded)
        for j in range(n):
            x[j] += step * d[j]
            a[j] = G[r, j]
        active[W[pos] - 3] = False
        W[pos] = 3 + r
        active[r] = True
        b[pos] = h[r]
        _exchange(Ai, pos, a, tmp)
        _multipliers(Ai, c, lam)
    return FAILED


@njit(cache=True, fastmath=True, error_model="numpy")
def _attempt(E, G, f, h, c, W, A, Ai, vec, active, stats):
    """Factor the basis W and iterate (FAILED when singular)."""
    for r in range(active.size):
        active[r] = False
    for i in range(3, W.size):
        if W[i] < 3 or W[i] - 3 >= active.size or active[W[i] - 3]:
            return FAILED
        active[W[i] - 3] = True
    if not _factor(E, G, f, h, W, A, Ai, vec[2]):
        return FAILED
    return _iterate(E, G, f, h, c, W, A, Ai, vec, active, stats)


@njit(cache=True, fastmath=True, error_model="numpy")
def _refine(E, G, f, h, W, A, Ai, vec, fresh):
    """x = A_W⁻¹ b_W from a fresh factorisation (``fresh``: the inverse is one already, no
    exchange since), plus one step of iterative refinement."""
    x, b, tmp = vec[0], vec[2], vec[5]
    if not fresh and not _factor(E, G, f, h, W, A, Ai, b):
        return
    _vertex(Ai, b, x)
    n = x.size
    for i in range(n):
        _row(E, G, f, h, W[i], vec[4])
        t = b[i]
        for j in range(n):
            t -= vec[4, j] * x[j]
        tmp[i] = t
    for i in range(n):
        t = 0.0
        for j in range(n):
            t += Ai[i, j] * tmp[j]
        x[i] += t


@njit(cache=True, fastmath=True, error_model="numpy")
def solve_lp(G, h, c, BT, fixed, g, W, cold, E, f, A, Ai, vec, active, stats):
    """max σ (with the effort term) s.t. τ = fixed + σ g, the limits (module docstring), from
    the warm basis W (updated in place; W[0] < 0: none). Returns the status; the optimum x in
    ``vec[0]``. ``fixed`` = 0 programs start cold from x = 0 when the warm start fails; a yaw
    program (fixed ≠ 0) returns FAILED then (the caller starts it from its fallback)."""
    stats[0] += 1
    set_equalities(BT, fixed, g, E, f)
    st = FAILED
    steps = stats[1]
    if W[0] >= 0:
        st = _attempt(E, G, f, h, c, W, A, Ai, vec, active, stats)
    if st == FAILED and fixed[0] == 0.0 and fixed[1] == 0.0 and fixed[2] == 0.0:
        stats[2] += 1
        for i in range(W.size):
            W[i] = cold[i]
        steps = stats[1]
        st = _attempt(E, G, f, h, c, W, A, Ai, vec, active, stats)
    if st == OPTIMAL:
        _refine(E, G, f, h, W, A, Ai, vec, stats[1] == steps)
    return st


@njit(cache=True, fastmath=True, error_model="numpy")
def _phase1(G, h, BT, fixed, g, cold, Wy, stats):
    """A first vertex of the yaw program τ = fixed + σ g (fixed = [0, 0, N]) into ``Wy``: the
    auxiliary program max β s.t. τ = σ g + β fixed, 0 ≤ σ, β ≤ 1, over [v, s, σ, β], from x = 0
    (its cold basis: that of the f = 0 programs and −β ≤ 0). β = 1 with β ≤ 1 active: that basis
    without it is a vertex of the yaw program (OPTIMAL returned); β < 1: the yaw program is
    infeasible (INFEASIBLE); else FAILED. Rare (cold starts): its arrays are made here."""
    p, n = G.shape
    n1 = n + 1
    G1 = np.zeros((p + 2, n1))
    h1 = np.zeros(p + 2)
    for r in range(p):
        for j in range(n):
            G1[r, j] = G[r, j]
        h1[r] = h[r]
    G1[p, n], h1[p] = 1.0, 1.0
    G1[p + 1, n] = -1.0
    c1 = np.zeros(n1)
    c1[n] = -1.0
    E1 = np.zeros((3, n1))
    f1 = np.zeros(3)
    E = np.zeros((3, n))
    f = np.zeros(3)
    set_equalities(BT, fixed, g, E, f)
    for i in range(3):  # (B T v − σ g − β fixed) / r = 0
        for j in range(n):
            E1[i, j] = E[i, j]
        E1[i, n] = -f[i]
    W1 = np.zeros(n1, np.int64)
    for i in range(n):
        W1[i] = cold[i]
    W1[n] = 3 + p + 1
    A1, Ai1 = np.zeros((n1, n1)), np.zeros((n1, n1))
    vec1 = np.zeros((6, n1))
    act1 = np.zeros(p + 2, np.bool_)
    stats[2] += 1
    st = _attempt(E1, G1, f1, h1, c1, W1, A1, Ai1, vec1, act1, stats)
    if st != OPTIMAL:
        return FAILED
    q = -1
    for i in range(3, n1):
        if W1[i] == 3 + p:
            q = i
    if q < 0:
        return INFEASIBLE if vec1[0, n] < 1.0 - 1e-9 else FAILED
    o = 0
    for i in range(n1):
        if i != q:
            Wy[o] = W1[i]
            o += 1
    return OPTIMAL


@njit(cache=True, fastmath=True, error_model="numpy")
def saturated(G, h, c, BT, cold, t0, t1, t2, yaw_first, Wy, Wb, E, f, A, Ai, vec, active,
              stats, u, T):  # fmt: skip
    """The saturated allocation of :meth:`slosh_cli.vessel.allocation.Allocator.allocate_list`
    for the command τ = (t0, t1, t2) [N, N, N m]: the extended commands u = T v [N] into ``u``
    and the scales (α, β), or (−1, −1) if the method failed (the caller falls back on the
    reference). ``Wy``, ``Wb``: the warm bases of the yaw program and of the programs with
    f = 0 (β fallback, direction priority)."""
    k = u.size
    fixed = np.zeros(3)
    g = np.zeros(3)
    x = vec[0]
    if yaw_first:
        fixed[2] = t2
        g[0], g[1] = t0, t1
        st = solve_lp(G, h, c, BT, fixed, g, Wy, cold, E, f, A, Ai, vec, active, stats)
        if st == FAILED:  # no warm start: a first vertex by the auxiliary program
            st = _phase1(G, h, BT, fixed, g, cold, Wy, stats)
            if st == OPTIMAL:
                stats[0] -= 1  # the same solve
                st = solve_lp(G, h, c, BT, fixed, g, Wy, cold, E, f, A, Ai, vec, active, stats)
        if st == OPTIMAL:
            a, b = min(max(x[2 * k], 0.0), 1.0), 1.0
        elif st == INFEASIBLE:  # the fallback: the largest β with [0, 0, βN]
            fixed[2] = 0.0
            g[0], g[1], g[2] = 0.0, 0.0, t2
            sb = solve_lp(G, h, c, BT, fixed, g, Wb, cold, E, f, A, Ai, vec, active, stats)
            if sb != OPTIMAL:
                stats[3] += 1
                return -1.0, -1.0
            a, b = 0.0, min(max(x[2 * k], 0.0), 1.0)
        else:
            Wy[0] = -1
            stats[3] += 1
            return -1.0, -1.0
    else:
        g[0], g[1], g[2] = t0, t1, t2
        st = solve_lp(G, h, c, BT, fixed, g, Wb, cold, E, f, A, Ai, vec, active, stats)
        if st != OPTIMAL:
            stats[3] += 1
            return -1.0, -1.0
        a = min(max(x[2 * k], 0.0), 1.0)
        b = a
    for j in range(k):
        u[j] = min(max(x[j], -1.0), 1.0) * T[j]
    return a, b


@njit(cache=True, fastmath=True, error_model="numpy")
def unit_commands(u, az, jx, jy, a_fixed, ulim, prev_angle, Bt, thrust, angle, tau):
    """After the program (:meth:`~slosh_cli.vessel.allocation.Allocator.allocate_list`): the
    round-off above a limit removed from ``u`` (``_shrink``: each unit's components scaled by
    min(1, T_max/|thrust|)), the units' thrusts [N] and angles [rad] (``_unit_list``: an
    azimuth at zero thrust keeps ``prev_angle``) and the force τ = B u [N, N, N m]."""
    for i in range(az.size):
        j = jx[i]
        lim = ulim[i]
        mag = math.hypot(u[j], u[jy[i]]) if az[i] else abs(u[j])
        fac = min(1.0, lim / max(mag, 1e-300))
        if az[i]:
            u[j] *= fac
            u[jy[i]] *= fac
            ux, uy = u[j], u[jy[i]]
            mag = math.hypot(ux, uy)
            thrust[i] = mag
            angle[i] = prev_angle[i] if mag <= 1e-9 * lim else math.atan2(uy, ux)
        else:
            u[j] *= fac
            thrust[i] = u[j]
            angle[i] = a_fixed[i]
    for i in range(3):
        t = 0.0
        for j in range(u.size):
            t += Bt[i, j] * u[j]
        tau[i] = t


def allocator_solver(allocator):
    """``solve(tau, previous_angle=None) -> (u, thrust, angle, tau_delivered, scale, stats)``:
    the compiled saturated allocation for ``allocator`` called from Python, with its warm bases
    kept from call to call (tests; the closed loop calls :func:`saturated` from the compiled
    step). ``scale`` (−1, −1): the method failed."""
    lp = allocator_lp = lp_arrays(allocator)
    k = lp["T"].size
    n = 2 * k + 1
    wk = lp_work(n)
    W = np.full((2, n), -1, np.int64)
    active = np.zeros(lp["G"].shape[0], np.bool_)
    units = list(zip(*allocator._units, strict=True))
    az = np.array(units[0], np.int64)
    jx, jy = np.array(units[1], np.int64), np.array(units[2], np.int64)
    a_fixed, ulim = np.array(units[3], float), np.array(units[4], float)
    Bt = np.ascontiguousarray(allocator.B)
    yaw = allocator.priority == "yaw"

    def solve(tau, previous_angle=None):
        u = np.zeros(k)
        a, b = saturated(allocator_lp["G"], lp["h"], lp["c"], lp["BT"], lp["cold"],
                         float(tau[0]), float(tau[1]), float(tau[2]), yaw, W[0], W[1], wk["E"],
                         wk["f"], wk["A"], wk["Ai"], wk["vec"], active, wk["stats"], u,
                         lp["T"])  # fmt: skip
        prev = a_fixed.copy() if previous_angle is None else np.asarray(previous_angle, float)
        thrust, angle, out = np.zeros(az.size), np.zeros(az.size), np.zeros(3)
        unit_commands(u, az, jx, jy, a_fixed, ulim, prev, Bt, thrust, angle, out)
        return u, thrust, angle, out, (a, b), wk["stats"]

    return solve


def lp_inputs(allocator=None, compiled: bool = True) -> tuple[dict, dict]:
    """The linear program's entries of :data:`slosh_cli.kernels.compiled.DPParams` (``lp_on``,
    ``lp_G``, ``lp_h``, ``lp_c``, ``lp_BT``, ``lp_T``, ``lp_cold``) and of
    :data:`~slosh_cli.kernels.compiled.DPState` (``lp_W`` (2 × n) the warm bases, −1: none;
    the work arrays ``lp_E``, ``lp_f``, ``lp_A``, ``lp_Ai``, ``lp_vec``, ``lp_active``, ``lp_u``;
    ``lp_stats`` [solves, steps, cold starts, failures]) for an
    :class:`~slosh_cli.vessel.allocation.Allocator` (None, or ``compiled`` False: off — the
    compiled loop then pauses for the reference's program)."""
    if allocator is None or not hasattr(allocator, "B"):
        lp = {"G": np.zeros((0, 1)), "h": np.zeros(0), "c": np.zeros(1),
              "BT": np.zeros((3, 0)), "T": np.zeros(0), "cold": np.zeros(1, np.int64)}  # fmt: skip
        compiled = False
    else:
        lp = lp_arrays(allocator)
    n = lp["c"].size
    k = lp["T"].size
    prm = {"lp_on": bool(compiled), **{"lp_" + key: v for key, v in lp.items()}}
    wk = lp_work(n)
    state = {"lp_W": np.full((2, n), -1, np.int64), "lp_E": wk["E"], "lp_f": wk["f"],
             "lp_A": wk["A"], "lp_Ai": wk["Ai"], "lp_vec": wk["vec"],
             "lp_active": np.zeros(lp["G"].shape[0], np.bool_), "lp_stats": wk["stats"],
             "lp_u": np.zeros(k)}  # fmt: skip
    return prm, state
