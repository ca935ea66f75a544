"""DP capability: the largest mean wind speed a thruster layout holds, per environment direction,
by a static balance of the mean environmental loads and the thrust (docs/thrusters_dp.md,
"DP capability"; DNV-ST-0111 (2021) Level 1, a prescriptive static method; IMCA M 140).

For an environment direction β (wind, waves and current collinear, travelling towards β relative
to the bow: docs/design.md §3) and a mean wind speed U (1-hour, 10 m):

* the sea is the JONSWAP (γ = 3.3) of the Hs(U), Tp(U) of :data:`LEVEL1`, linearly interpolated
  in U (DNV-ST-0111 Table 3-1, the wind–wave relation of its Level 1 — the sea grows with the
  wind); its mean drift load F̄ = 2 ∫ S(ω) D(ω, β) dω [N, N m] (Faltinsen 1990 eq. 5.41 for a
  sum of regular components with F̄_j = D_j a_j², a_j² = 2 S(ω_j) Δω), D the database's drift
  coefficients;
* the wind load of :func:`slosh_cli.environment.wind.wind_load` at the ship at rest (Fossen
  2011 §8.1, Blendermann 1994 coefficients);
* the current load of :func:`slosh_cli.environment.current.current_load` of a current of fixed
  speed V_c (the case's; DNV-ST-0111 Level 1 keeps it fixed as the wind grows);

and the thrusters must give τ = −F̄_env in surge, sway and yaw: the environment is held when the
allocation (:class:`slosh_cli.vessel.allocation.Allocator`: the weighted pseudo-inverse, or
its linear program when that violates a limit, the azimuth circles then inscribed 32-gons that
lose at most 0.5 % of an azimuth's capacity) delivers it in full. The limit U* per direction
is the first speed on a scan (``du``) at which the balance fails, refined by bisection to
``tol``; the thrust of each unit at U* is the allocation's. No thrust losses (interaction,
ventilation) are modelled: the limits are those of the rated thrusts of the case.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from slosh_cli.environment.current import current_load, relative_velocity
from slosh_cli.environment.spectra import jonswap
from slosh_cli.environment.wind import relative_wind, wind_load
from slosh_cli.vessel.dynamics import drift_transfer

#: DNV-ST-0111 (2021) Table 3-1, the Level 1 environment per Beaufort number: mean wind speed
#: U [m/s] (1 h, 10 m), significant wave height Hs [m], peak period Tp [s] (JONSWAP γ = 3.3)
#: and current speed V_c [m/s] (used only when the case has no current).
LEVEL1 = np.array([
    # Bf, U,    Hs,   Tp,   V_c
    [0, 0.0, 0.0, 0.0, 0.0],
    [1, 1.5, 0.1, 3.5, 0.25],
    [2, 3.4, 0.4, 4.5, 0.50],
    [3, 5.4, 0.8, 5.5, 0.75],
    [4, 7.9, 1.3, 6.5, 0.75],
    [5, 10.7, 2.1, 7.5, 0.75],
    [6, 13.8, 3.1, 8.5, 0.75],
    [7, 17.1, 4.2, 9.0, 0.75],
    [8, 20.7, 5.7, 10.0, 0.75],
    [9, 24.4, 7.4, 10.5, 0.75],
    [10, 28.4, 9.5, 11.5, 0.75],
    [11, 32.6, 12.1, 12.0, 0.75],
])  # fmt: skip

#: The JONSWAP peak factor of the Level 1 seas.
GAMMA = 3.3


#: The largest wind speed of the table [m/s]: the scan stops there (no sea beyond it).
U_MAX = float(LEVEL1[-1, 1])


def level1_sea(u: float) -> tuple[float, float]:
    """Hs [m], Tp [s] of :data:`LEVEL1` at mean wind speed ``u`` [m/s], 0 ≤ u ≤ :data:`U_MAX`
    (linear in U between the Beaufort rows)."""
    U, hs, tp = LEVEL1[:, 1], LEVEL1[:, 2], LEVEL1[:, 3]
    if not 0.0 <= u <= U_MAX * (1 + 1e-12):
        raise ValueError(f"wind speed {u} m/s outside the Level 1 table (0 … {U_MAX} m/s)")
    return float(np.interp(u, U, hs)), float(np.interp(u, U, tp))


def mean_drift_load(db, hs: float, tp: float, beta: float, n: int = 400) -> np.ndarray:
    """Mean wave drift load F̄ = 2 ∫ S(ω) D(ω, β) dω [N, N m] (6,), body axes, of a long-crested
    JONSWAP sea (γ = :data:`GAMMA`) travelling towards ``beta`` [rad] relative to the bow;
    D from the database ``db`` (zero beyond its frequencies); trapezoidal rule on ``n`` points of
    the database's frequency range."""
    if hs <= 0.0:
        return np.zeros(6)
    w = np.linspace(float(db.omega[0]), float(db.omega[-1]), n)
    D = drift_transfer(db, w, np.full(n, beta))
    S = jonswap(w, hs, tp, GAMMA)
    return 2.0 * np.trapezoid(S[:, None] * D, w, axis=0)


@dataclass(frozen=True)
class Environment:
    """The load model of a capability study: the database ``db`` (drift coefficients), the
    keyword dicts of :func:`wind_load` and :func:`current_load` (``wind``, ``current``) and the
    fixed current speed ``current_speed`` [m/s]."""

    db: object
    wind: dict
    current: dict
    current_speed: float

    def load(self, beta: float, u: float) -> np.ndarray:
        """The mean environmental load [X, Y, N] [N, N, N m] (3,) on the ship at rest, body
        axes about CO, of wind ``u`` [m/s], its Level 1 sea and the current, all travelling
        towards ``beta`` [rad] relative to the bow (module docstring)."""
        nu = np.zeros(6)
        tau = wind_load(*relative_wind(nu, 0.0, u, beta), **self.wind)
        if self.current_speed > 0.0:
            tau = tau + current_load(relative_velocity(nu, 0.0, self.current_speed, beta),
                                     **self.current)  # fmt: skip
        hs, tp = level1_sea(u)
        tau = tau + mean_drift_load(self.db, hs, tp, beta)
        return np.asarray(tau, float)[[0, 1, 5]]


@dataclass(frozen=True)
class Capability:
    """Result of :func:`capability`: per direction ``direction`` (n,) [rad] (towards, relative
    to the bow), the limiting wind speed ``wind_speed`` (n,) [m/s] (``u_max`` where the layout
    holds every speed scanned), the sea there ``hs`` [m] and ``tp`` [s], the environmental load
    ``load`` (n, 3) [N, N, N m], each unit's ``thrust`` (n, m) [N] and its use ``utilisation``
    (n, m) [-] of the rated limit, at the limit; ``held_all`` (n,) bool; ``beaufort`` (n,) the
    largest Beaufort number of :data:`LEVEL1` whose wind speed is held (DNV-ST-0111's DP
    capability number of that direction)."""

    direction: np.ndarray
    wind_speed: np.ndarray
    hs: np.ndarray
    tp: np.ndarray
    load: np.ndarray
    thrust: np.ndarray
    utilisation: np.ndarray
    held_all: np.ndarray

    @property
    def beaufort(self) -> np.ndarray:
        return np.searchsorted(LEVEL1[:, 1], self.wind_speed, side="right") - 1


#: An allocation delivers its command when its scale factors are 1 to this tolerance.
FULL = 1.0 - 1e-9


def _holds(allocator, env: Environment, beta: float, u: float):
    """Whether the allocation delivers −load in full (the weighted pseudo-inverse within the
    limits, or the linear program at scale 1), and the allocation."""
    a = allocator.allocate(-env.load(beta, u))
    return (not a.saturated) or min(a.scale) >= FULL, a


def capability(allocator, env: Environment, directions, *, u_max: float = U_MAX,
               du: float = 0.5, tol: float = 1e-3) -> Capability:  # fmt: skip
    """The DP capability of ``allocator`` (:class:`~slosh_cli.vessel.allocation.Allocator`) in
    ``env`` at each of ``directions`` [rad] (module docstring): the first wind speed on the scan
    0, ``du`` … ``u_max`` [m/s] at which the balance fails, refined by bisection to ``tol``
    [m/s]; the last speed held is reported with its thrusts."""
    directions = np.asarray(directions, float)
    n, m = directions.size, allocator.limit.size
    speed, hs, tp = np.empty(n), np.empty(n), np.empty(n)
    load, thrust = np.empty((n, 3)), np.empty((n, m))
    held_all = np.zeros(n, bool)
    grid = np.append(np.arange(0.0, u_max, du), u_max)
    for i, beta in enumerate(directions):
        lo, a_lo = 0.0, None
        hi = None
        for u in grid:
            ok, a = _holds(allocator, env, beta, u)
            if not ok:
                hi = u
                break
            lo, a_lo = u, a
        if hi is None:
            held_all[i] = True
        else:
            while hi - lo > tol:
                mid = 0.5 * (lo + hi)
                ok, a = _holds(allocator, env, beta, mid)
                if ok:
                    lo, a_lo = mid, a
                else:
                    hi = mid
        if a_lo is None:  # not even calm water: the current alone is too much
            a_lo = allocator.allocate(np.zeros(3))
        speed[i] = lo
        hs[i], tp[i] = level1_sea(lo)
        load[i] = env.load(beta, lo)
        thrust[i] = a_lo.thrust
    util = np.abs(thrust) / allocator.limit[None, :]
    return Capability(directions, speed, hs, tp, load, thrust, util, held_all)
