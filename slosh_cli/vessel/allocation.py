"""Thrust allocation: from a commanded 3-DOF force τ = [X, Y, N] (body axes about CO; N, N, N m)
to unit commands (docs/design.md §5; docs/thrusters_dp.md).

* Extended thrust formulation (Sørdalen 1997; Fossen 2011 §12.6.2): every azimuth is two
  orthogonal force components (u_x, u_y), every fixed-direction unit (tunnel, main) one, so
  τ = B u with a constant 3 × k matrix B. Columns: main [1, 0, −l_y], tunnel [0, 1, l_x],
  azimuth [1, 0, −l_y] and [0, 1, l_x].
* Weighted pseudo-inverse (Fossen 2011 eq. 12.252): u = W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹τ with W = diag(1/T_max²)
  (thrust use balanced relative to each unit's capacity); azimuth thrust |u| and angle atan2(u_y,
  u_x).
* Saturation: if the pseudo-inverse violates a limit, a linear program (scipy HiGHS) finds the
  best achievable force with **yaw priority**: the largest α ∈ [0, 1] with [αX, αY, N] feasible
  (the horizontal force keeps its direction, the yaw moment is delivered in full); if even
  [0, 0, N] is infeasible, the largest β with [0, 0, βN]. ``priority="direction"`` instead scales
  the whole command (keeps the direction of τ in all three components). A small L1 penalty picks
  the least thrust among the optimal solutions (:func:`effort_weights`: each extended component
  1 % dearer than the one before it, so that the program has one optimum). Azimuth circles
  |u| ≤ T_max are replaced by inscribed 32-gons, so no solution ever exceeds a limit (at most
  0.5 % of the capacity is lost in that case only).
* The paper's simple form (``max_force``): three generalised actuators with box limits,
  solved in closed form with the same priorities.
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass

import numpy as np

N_POLY = 32
EFFORT = 1e-4  # L1 weight of the thrust use in the LP objective (relative to α = 1)
#: the step between the L1 weights of two consecutive extended components, relative to EFFORT
EFFORT_STEP = 0.01


def effort_weights(k: int) -> np.ndarray:
    """The L1 weights (k,) of the extended components' thrust use |u_j|/T_j in the program's
    objective: EFFORT·(1 + EFFORT_STEP·j), j = 0 … k − 1 in the order of the case's units.

    Equal weights leave an edge of optima wherever two components move the force alike: the
    y-components of two azimuths at the same x (twin stern units) give the same Y and N for any
    split of their sum, at the same L1. Which end of that edge a simplex returns then depends on
    its pivoting and on the processor's rounding: HiGHS and the compiled program
    (:mod:`slosh_cli.kernels.alloc_lp`) returned different splits of the paper's DP ship on a
    processor with AVX-512, and the runs drifted apart (η by 3e-3 m in 120 s). Unequal weights
    make the optimum a single point (at all but isolated commands); a difference of
    EFFORT·EFFORT_STEP = 1e-6 in the reduced costs is ten times HiGHS's dual feasibility
    tolerance (1e-7) and far above the compiled program's (1e-13)."""
    return EFFORT * (1.0 + EFFORT_STEP * np.arange(k, dtype=float))


@dataclass
class Allocation:
    """Result: extended commands ``u`` (k,) [N], each unit's ``thrust`` (m,) [N] and ``angle`` (m,)
    [rad], the force it gives ``tau`` (3,) [N, N, N m], ``scale`` (α, β) and ``saturated``."""

    u: np.ndarray
    thrust: np.ndarray
    angle: np.ndarray
    tau: np.ndarray
    scale: tuple[float, float]
    saturated: bool


class Allocator:
    """Allocation for units at ``position`` (m, 2) [m] body axes, kinds ``azimuth`` (m,) bool
    (else fixed direction ``angle_fixed`` (m,) [rad]: tunnel π/2, main 0), limits ``limit`` (m,)
    [N]. ``priority``: ``yaw`` (default) or ``direction``."""

    def __init__(self, position, azimuth, angle_fixed, limit, priority: str = "yaw"):
        if priority not in ("yaw", "direction"):
            raise ValueError("priority must be 'yaw' or 'direction'")
        self.priority = priority
        pos = np.asarray(position, float)
        self.azimuth = np.asarray(azimuth, bool)
        self.angle_fixed = np.asarray(angle_fixed, float)
        self.limit = np.asarray(limit, float)
        cols, owner, comp = [], [], []
        for i, (lx, ly) in enumerate(pos[:, :2]):
            dirs = [0.0, 0.5 * math.pi] if self.azimuth[i] else [self.angle_fixed[i]]
            for j, a in enumerate(dirs):
                c, s = math.cos(a), math.sin(a)
                cols.append([c, s, lx * s - ly * c])
                owner.append(i)
                comp.append(j)
        self.B = np.array(cols).T
        self.owner = np.array(owner)
        self.comp = np.array(comp)
        self.T = self.limit[self.owner]  # scale of each extended component
        w_inv = self.T**2
        BW = self.B * w_inv
        G = self.B @ BW.T
        if np.linalg.matrix_rank(G) < 3:
            raise ValueError("the thruster layout cannot produce surge, sway and yaw (rank < 3)")
        self.pinv = BW.T @ np.linalg.inv(G)  # (k, 3)
        self._lp = None
        # plain-float form of the pseudo-inverse path (allocate_list)
        self._pinv_rows = self.pinv.tolist()
        self._B_rows = self.B.tolist()
        self._units = []
        for i in range(self.limit.size):
            js = np.flatnonzero(self.owner == i).tolist()
            self._units.append((bool(self.azimuth[i]), js[0], js[-1], float(self.angle_fixed[i]),
                                float(self.limit[i])))  # fmt: skip

    @classmethod
    def from_system(cls, system, priority: str = "yaw") -> Allocator:
        """From a :class:`slosh_cli.vessel.thrusters.ThrusterSystem`."""
        fixed = [u.direction_fixed if u.direction_fixed is not None else 0.0 for u in system.units]
        return cls(system.position, system.is_azimuth, fixed, system.limit, priority)

    # ----------------------------------------------------------------- helpers
    def unit_values(self, u, previous_angle=None):
        """Unit thrusts [N] and angles [rad] (arrays) from extended commands ``u``. An azimuth
        with zero thrust keeps ``previous_angle`` (:meth:`_unit_list`)."""
        prev = None if previous_angle is None else [float(v) for v in previous_angle]
        thrust, angle, _ = self._unit_list([float(v) for v in u], prev)
        return np.array(thrust), np.array(angle)

    def feasible(self, u, rtol: float = 1e-12) -> bool:
        """All units within their limits."""
        thrust, _ = self.unit_values(u)
        return bool(np.all(np.abs(thrust) <= self.limit * (1 + rtol)))

    # ----------------------------------------------------------------- LP
    def _lp_matrices(self):
        if self._lp is not None:
            return self._lp
        k = self.B.shape[1]
        # variables: v (k, u = T v), s (k, s >= |v|), scale (1)
        rows = []
        th = 2 * math.pi * np.arange(N_POLY) / N_POLY
        rad = math.cos(math.pi / N_POLY)
        for i in np.flatnonzero(self.azimuth):
            jx = np.flatnonzero((self.owner == i) & (self.comp == 0))[0]
            jy = np.flatnonzero((self.owner == i) & (self.comp == 1))[0]
            for t in th:
                r = np.zeros(2 * k + 1)
                r[jx], r[jy] = math.cos(t), math.sin(t)
                rows.append((r, rad))
        for j in range(k):
            r = np.zeros(2 * k + 1)
            r[j], r[k + j] = 1.0, -1.0
            rows.append((r, 0.0))
            r = np.zeros(2 * k + 1)
            r[j], r[k + j] = -1.0, -1.0
            rows.append((r, 0.0))
        A_ub = np.array([r for r, _ in rows])
        b_ub = np.array([b for _, b in rows])
        bounds = [(-1.0, 1.0)] * k + [(0.0, 1.0)] * k + [(0.0, 1.0)]
        BT = self.B * self.T
        self._lp = (A_ub, b_ub, bounds, BT)
        return self._lp

    def _solve_lp(self, fixed_part, scaled_part):
        """max σ s.t. B u = fixed_part + σ scaled_part, limits. Returns (u, σ) or None."""
        from scipy.optimize import linprog

        A_ub, b_ub, bounds, BT = self._lp_matrices()
        k = self.B.shape[1]
        ref = np.maximum(np.abs(fixed_part) + np.abs(scaled_part), 1e-3 * np.abs(BT).sum(axis=1))
        A_eq = np.hstack([BT, np.zeros((3, k)), -scaled_part[:, None]]) / ref[:, None]
        b_eq = fixed_part / ref
        c = np.concatenate([np.zeros(k), effort_weights(k), [-1.0]])
        r = linprog(c, A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=b_eq, bounds=bounds, method="highs")
        if r.status != 0:
            return None
        v = np.clip(r.x[:k], -1.0, 1.0)
        return v * self.T, float(np.clip(r.x[-1], 0.0, 1.0))

    def axis_capacity(self) -> np.ndarray:
        """Largest |X|, |Y|, |N| [N, N, N m] each achievable alone (one linear program per
        axis, :meth:`_solve_lp`)."""
        out = np.empty(3)
        bound = np.abs(self.B * self.T).sum(axis=1)  # no axis can exceed Σ |B_ij| T_j
        for i in range(3):
            e = np.zeros(3)
            e[i] = bound[i]
            r = self._solve_lp(np.zeros(3), e)
            out[i] = 0.0 if r is None else r[1] * bound[i]
        return out

    # ----------------------------------------------------------------- main entry
    def allocate(self, tau, previous_angle=None) -> Allocation:
        """Unit commands for τ = [X, Y, N]; never above a limit (see module docstring)."""
        u, thrust, angle, out, scale, sat = self.allocate_list(
            [float(v) for v in tau], None if previous_angle is None else list(previous_angle)
        )
        return Allocation(np.array(u), np.array(thrust), np.array(angle), np.array(out), scale,
                          sat)  # fmt: skip

    def allocate_list(self, tau, previous_angle=None):
        """:meth:`allocate` on plain floats: ``tau`` three floats, ``previous_angle`` a list or
        None → (u, thrust, angle, tau_delivered (lists), scale, saturated). The weighted
        pseudo-inverse and the limit check are a few dozen float operations; the linear
        program runs only when the pseudo-inverse violates a limit."""
        t0, t1, t2 = tau
        u = [a * t0 + b * t1 + c * t2 for a, b, c in self._pinv_rows]
        thrust, angle, ok = self._unit_list(u, previous_angle)
        if ok:
            out = [sum(map(operator.mul, row, u)) for row in self._B_rows]
            return u, thrust, angle, out, (1.0, 1.0), False
        tau = np.array(tau, float)
        z = np.zeros(3)
        if self.priority == "yaw":
            r = self._solve_lp(np.array([0.0, 0.0, tau[2]]), np.array([tau[0], tau[1], 0.0]))
            if r is not None:
                ua, a = r
                scale = (a, 1.0)
            else:
                r = self._solve_lp(z, np.array([0.0, 0.0, tau[2]]))
                ua, b = r if r is not None else (np.zeros(len(u)), 0.0)
                scale = (0.0, b)
        else:
            r = self._solve_lp(z, tau)
            ua, a = r if r is not None else (np.zeros(len(u)), 0.0)
            scale = (a, a)
        ua = self._shrink(ua)
        u = ua.tolist()
        thrust, angle, _ = self._unit_list(u, previous_angle)
        return u, thrust, angle, (self.B @ ua).tolist(), scale, True

    def _unit_list(self, u, previous_angle):
        """Unit thrusts [N] and angles [rad] (lists) from extended commands ``u`` (list), and
        whether every unit is within its limit (relative 1e-12): an azimuth's thrust is
        |(u_x, u_y)| in the direction atan2(u_y, u_x) (its ``previous_angle`` kept at zero
        thrust), a fixed unit's is its one component. The one implementation
        (:meth:`unit_values` wraps it)."""
        thrust, angle = [], []
        ok = True
        for i, (az, jx, jy, a_fixed, lim) in enumerate(self._units):
            if az:
                ux, uy = u[jx], u[jy]
                mag = math.hypot(ux, uy)
                thrust.append(mag)
                if mag <= 1e-9 * lim:
                    angle.append(a_fixed if previous_angle is None else previous_angle[i])
                else:
                    angle.append(math.atan2(uy, ux))
            else:
                mag = abs(u[jx])
                thrust.append(u[jx])
                angle.append(a_fixed)
            if mag > lim * (1 + 1e-12):
                ok = False
        return thrust, angle, ok

    def _shrink(self, u):
        """Remove round-off above a limit (azimuth norm or fixed |u|)."""
        thrust, _ = self.unit_values(u)
        f = np.minimum(1.0, self.limit / np.maximum(np.abs(thrust), 1e-300))
        return u * f[self.owner]


class BoxAllocator:
    """The paper's simple form: three generalised actuators (surge, sway, yaw) with box limits
    ``max_force`` [N, N, N m] (Table 2: 3.0e5, 1.2e5, 9.7e6). Yaw priority: N clipped to its limit,
    (X, Y) scaled by one factor (keeps the horizontal direction); ``direction``: all three
    scaled by one factor."""

    def __init__(self, max_force, priority: str = "yaw"):
        if priority not in ("yaw", "direction"):
            raise ValueError("priority must be 'yaw' or 'direction'")
        self.limit = np.asarray(max_force, float)
        if self.limit.shape != (3,) or np.any(self.limit <= 0):
            raise ValueError("max_force needs three positive limits [surge N, sway N, yaw N m]")
        self.priority = priority
        self._lim = self.limit.tolist()

    def axis_capacity(self) -> np.ndarray:
        """Largest |X|, |Y|, |N| [N, N, N m] each achievable alone: the box limits."""
        return self.limit.copy()

    def allocate(self, tau, previous_angle=None) -> Allocation:
        out, _, _, _, scale, sat = self.allocate_list([float(v) for v in tau])
        out = np.array(out)
        return Allocation(out, out.copy(), np.zeros(3), out.copy(), scale, sat)

    def allocate_list(self, tau, previous_angle=None):
        """:meth:`allocate` on plain floats → (u, thrust, angle, tau_delivered, scale,
        saturated); here u = thrust = τ_delivered (three generalised actuators)."""
        r = [abs(t) / m for t, m in zip(tau, self._lim, strict=True)]
        if self.priority == "yaw":
            b = 1.0 / max(1.0, r[2])
            a = 1.0 / max(1.0, r[0], r[1])
            out = [a * tau[0], a * tau[1], b * tau[2]]
        else:
            a = b = 1.0 / max(1.0, *r)
            out = [a * t for t in tau]
        out = [min(max(o, -m), m) for o, m in zip(out, self._lim, strict=True)]
        return out, list(out), [0.0, 0.0, 0.0], list(out), (a, b), max(r) > 1.0
