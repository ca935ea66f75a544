"""Thruster units: tunnel, azimuth and main propellers (docs/design.md §5; docs/thrusters_dp.md).

Pure functions plus a small state (shaft speed n [rev/s], pitch ratio p, azimuth angle α [rad])
that the closed-loop stepper (:mod:`slosh_cli.kernels.closed_loop`) advances.

Propeller model (open-water, zero advance speed, J = 0 — station keeping; Sørensen 2005 §4;
Fossen 2011 §9.7 (thrust T = ρ D⁴ K_T(J) n|n|); Oosterveld 1970 for the ducted Ka series):

* fixed pitch (rpm control):   T = ρ D⁴ K_T0 n|n|,          Q = ρ D⁵ K_Q0 n|n|
* controllable pitch (constant n = n_max, pitch ratio p = P/D commanded):
      T = ρ D⁴ K_T0 (p / p0) n²,  Q = ρ D⁵ K_Q0 [q0 + (1 − q0) |p/p0|^{3/2}] n²
  (K_T linear in pitch at J = 0 and a zero-pitch spinning torque q0 K_Q0 — an assumption, not a
  fitted quadrant model).
* power P = 2π n Q [W]; first-order actuator lag τ_m ṅ = n_c − n (paper Table 1: 0.1 s).

Default unit: the paper's "Ka 4-70 propeller in 19A duct, P/D = 1.0, EAR = 0.7" (Table 1), 4 blades,
D = 4 m (the paper's text reads "diameter = 4"), max 150 rpm, 7 MW. At J = 0 the Oosterveld (1970)
charts of the Ka 4-70/19A give K_T ≈ 0.55 (propeller + duct) and K_Q ≈ 0.065 at P/D = 1.0 — the
values assumed here (``KT0``, ``KQ0``). They give T(150 rpm) = 0.9 MN and P(150 rpm) = 6.7 MW, in
line with the paper's 7 MW motor.

Geometry (body axes about CO, x forward, y starboard, z down; 3-DOF surge, sway, yaw):
a thrust T in the horizontal direction α (angle from x towards y) at (l_x, l_y) gives
[T cos α, T sin α, l_x T sin α − l_y T cos α]. Tunnel: α = π/2 (positive thrust to starboard);
main: α = 0 (positive thrust forward); azimuth: α is a state with a rate limit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

RHO = 1025.0  # kg/m³
KT0 = 0.55  # Ka 4-70 in 19A duct, P/D = 1.0, J = 0 (Oosterveld 1970), propeller + duct
KQ0 = 0.065  # ditto, torque coefficient
Q0_ZERO_PITCH = 0.1  # CP: torque at zero pitch as a fraction of K_Q0 (assumption)


@dataclass
class ThrusterUnit:
    """One thruster. ``kind``: ``tunnel`` | ``azimuth`` | ``main``; ``position`` (3,) m body axes;
    ``max_thrust`` [N] rated (the achievable limit is also capped by max rpm and power);
    ``time_constant`` [s] of the rpm/pitch lag; ``max_rpm`` [rev/min]; ``max_power`` [W];
    ``max_angle_rate`` [rad/s] (azimuth); ``pitch``: ``fixed`` | ``controllable``;
    ``diameter`` [m]; ``kt``, ``kq`` K_T0, K_Q0 at J = 0; ``pitch_ratio`` design P/D p0."""

    name: str
    kind: str
    position: np.ndarray
    max_thrust: float
    time_constant: float = 0.1
    max_rpm: float = 150.0
    max_power: float = 7.0e6
    max_angle_rate: float = math.radians(30.0)
    pitch: str = "fixed"
    diameter: float = 4.0
    kt: float = KT0
    kq: float = KQ0
    pitch_ratio: float = 1.0
    rho: float = RHO
    initial_angle: float = 0.0
    limit: float = field(init=False)

    def __post_init__(self):
        if self.kind not in ("tunnel", "azimuth", "main"):
            raise ValueError(f"thruster type must be tunnel, azimuth or main, not {self.kind!r}")
        if self.pitch not in ("fixed", "controllable"):
            raise ValueError(f"pitch must be fixed or controllable, not {self.pitch!r}")
        self.position = np.asarray(self.position, float)
        self.limit = min(float(self.max_thrust), self.thrust_at(self.n_max, self.pitch_ratio))

    # ----------------------------------------------------------------- propeller relations
    @property
    def n_max(self) -> float:
        """Largest shaft speed [rev/s]: max rpm, and the power limit at full pitch
        (P = 2π K_Q ρ D⁵ n³)."""
        n_p = (self.max_power / (2 * math.pi * self.kq * self.rho * self.diameter**5)) ** (1 / 3)
        return min(self.max_rpm / 60.0, n_p)

    def thrust_at(self, n, p=None):
        """Thrust T [N] at shaft speed n [rev/s] and pitch ratio p (fixed pitch: p0)."""
        p = self.pitch_ratio if p is None else p
        return self.rho * self.diameter**4 * self.kt * (p / self.pitch_ratio) * n * np.abs(n)

    def torque_at(self, n, p=None):
        """Shaft torque Q [N m] at n [rev/s], pitch ratio p."""
        p = self.pitch_ratio if p is None else p
        r = np.abs(p / self.pitch_ratio)
        kq = self.kq * (Q0_ZERO_PITCH + (1 - Q0_ZERO_PITCH) * r**1.5)
        return self.rho * self.diameter**5 * kq * n * np.abs(n)

    def power_at(self, n, p=None):
        """Shaft power P = 2π n Q [W] (≥ 0)."""
        return 2 * math.pi * np.abs(n * self.torque_at(n, p))

    def command_for(self, thrust: float) -> float:
        """The rpm-control variable for a thrust [N]: shaft speed n [rev/s] (fixed pitch) or
        pitch ratio p (controllable pitch at n_max), inverting T(n) or T(p)."""
        t = float(np.clip(thrust, -self.limit, self.limit))
        c = self.rho * self.diameter**4 * self.kt
        if self.pitch == "fixed":
            return math.copysign(math.sqrt(abs(t) / c), t)
        return t / (c * self.n_max**2) * self.pitch_ratio

    @property
    def direction_fixed(self) -> float | None:
        """Fixed thrust direction α [rad] (tunnel π/2, main 0); None for an azimuth."""
        return {"tunnel": 0.5 * math.pi, "main": 0.0}.get(self.kind)


def unit_from_config(cfg) -> ThrusterUnit:
    """A :class:`ThrusterUnit` from a case entry ``thrusters.units[i]``."""
    return ThrusterUnit(
        name=cfg.name, kind=cfg.type, position=np.array(cfg.position, float),
        max_thrust=cfg.max_thrust, time_constant=cfg.time_constant, max_rpm=cfg.max_rpm,
        max_power=cfg.max_power, max_angle_rate=math.radians(cfg.max_angle_rate_deg),
        pitch=cfg.pitch, diameter=cfg.diameter, kt=cfg.kt, kq=cfg.kq,
        pitch_ratio=cfg.pitch_ratio, initial_angle=math.radians(cfg.initial_angle_deg),
    )  # fmt: skip


def thrust_load(thrust, angle, position) -> np.ndarray:
    """6-DOF load [X, Y, Z, K, M, N] [N, N m] body axes about CO of unit thrusts ``thrust``
    (..., m) [N] in horizontal directions ``angle`` (..., m) [rad] at ``position`` (m, 2 or 3)
    [m] (z 0 when not given), summed over the units → (..., 6). Each force (T cos α, T sin α, 0)
    acts at (l_x, l_y, l_z): K = −Σ l_z Y_i, M = Σ l_z X_i, N = Σ (l_x Y_i − l_y X_i) (the
    moment r × F; module docstring). The one implementation of the thrust load; the closed
    loop's per-step form is :meth:`ThrusterSystem.load_list`."""
    t = np.asarray(thrust, float)
    a = np.asarray(angle, float)
    pos = np.asarray(position, float)
    m = pos.shape[0]
    lz = pos[:, 2] if pos.shape[1] > 2 else np.zeros(m)
    # the sums over the units as products with the (m × 6) maps of X_i and Y_i (a history of
    # 540 000 rows: 0.13 s instead of 0.27 s for the five sums over the last axis)
    Wx, Wy = np.zeros((m, 6)), np.zeros((m, 6))
    Wx[:, 0], Wx[:, 4], Wx[:, 5] = 1.0, lz, -pos[:, 1]
    Wy[:, 1], Wy[:, 3], Wy[:, 5] = 1.0, -lz, pos[:, 0]
    return (t * np.cos(a)) @ Wx + (t * np.sin(a)) @ Wy


def force_3dof(thrust, angle, position) -> np.ndarray:
    """[X, Y, N] [N, N, N m] body axes about CO: the surge, sway and yaw part of
    :func:`thrust_load`."""
    return thrust_load(thrust, angle, position)[..., [0, 1, 5]]


@dataclass
class ThrusterState:
    """Actuator state of m units: control variable ``c`` (n [rev/s] fixed pitch, p controllable;
    CP units turn at n_max), azimuth angle ``angle`` [rad]."""

    c: np.ndarray
    angle: np.ndarray


class ThrusterSystem:
    """A set of units with vectorised thrust, power and actuator updates."""

    def __init__(self, units: list[ThrusterUnit]):
        if not units:
            raise ValueError("a thruster system needs at least one unit")
        self.units = units
        self.position = np.array([u.position[:2] for u in units])
        self.limit = np.array([u.limit for u in units])
        self.is_azimuth = np.array([u.kind == "azimuth" for u in units])
        self.is_cp = np.array([u.pitch == "controllable" for u in units])
        self.tau_m = np.array([u.time_constant for u in units])
        self.rate = np.array([u.max_angle_rate for u in units])
        self.c_max = np.array([u.pitch_ratio if u.pitch == "controllable" else u.n_max
                               for u in units])  # fmt: skip
        # plain-float constants of the per-step methods (``*_list``)
        self._ct = [u.rho * u.diameter**4 * u.kt for u in units]  # T = c_T n|n| (p/p0)
        self._n_max = [u.n_max for u in units]
        self._p0 = [u.pitch_ratio for u in units]
        self._cp = self.is_cp.tolist()
        self._az = self.is_azimuth.tolist()
        self._lim = self.limit.tolist()
        self._cmax = self.c_max.tolist()
        self._rate = self.rate.tolist()
        self.position3 = np.array([u.position for u in units])  # (m, 3) with l_z
        self._pos3 = self.position3.tolist()
        self._lag: tuple[float, list] | None = None

    @property
    def m(self) -> int:
        return len(self.units)

    def initial_state(self) -> ThrusterState:
        a = np.array([u.direction_fixed if u.direction_fixed is not None else u.initial_angle
                      for u in self.units])  # fmt: skip
        return ThrusterState(np.zeros(self.m), a)

    def thrust(self, s: ThrusterState) -> np.ndarray:
        """Thrust of each unit [N] from its state, capped at its limit (:meth:`thrust_list`)."""
        return np.array(self.thrust_list(s.c.tolist()))

    def shaft_speed(self, s: ThrusterState) -> np.ndarray:
        """Shaft speed of each unit [rev/s] (CP units turn at n_max)."""
        return np.where(self.is_cp, np.array(self._n_max), s.c)

    def power(self, s: ThrusterState) -> np.ndarray:
        """Shaft power of each unit [W] (:meth:`histories`)."""
        return self.histories(s.c[None], s.angle[None])["power"][0]

    def force(self, s: ThrusterState) -> np.ndarray:
        """Delivered [X, Y, N] body axes about CO (:func:`thrust_load`)."""
        return thrust_load(self.thrust(s), s.angle, self.position3)[[0, 1, 5]]

    def commands(self, thrust_cmd, angle_cmd=None) -> np.ndarray:
        """Control variables (n or p) for commanded thrusts [N] (:meth:`commands_list`)."""
        return np.array(self.commands_list([float(t) for t in thrust_cmd]))

    def step(self, s: ThrusterState, c_cmd, angle_cmd, dt: float) -> ThrusterState:
        """Advance the actuators over dt [s]: exact first-order lag of n (or p) toward the
        (clipped) command, azimuth angles toward their command along the shortest way at most
        ``max_angle_rate`` dt. Fixed-direction units keep their angle (:meth:`step_list`)."""
        cc, ac = [float(v) for v in c_cmd], [float(v) for v in angle_cmd]
        c, a = self.step_list(s.c.tolist(), s.angle.tolist(), cc, ac, dt)
        return ThrusterState(np.array(c), np.array(a))

    # ----------------------------------------------------------------- per-step plain floats
    # The closed loop calls these every step on lists of floats (numpy on a few floats costs
    # more than the arithmetic). They are the one implementation of the commands and the
    # actuator step (the array methods above wrap them); thrust and load are held equal to the
    # unit relations (:meth:`ThrusterUnit.thrust_at`, :meth:`ThrusterUnit.command_for`) and to
    # :func:`thrust_load` by tests/vessel/test_thrusters.py.
    def thrust_list(self, c) -> list:
        """Thrust [N] of each unit for control variables ``c`` (list of floats): T = c_T n|n|
        (fixed pitch) or c_T (p/p0) n_max² (CP), capped at the unit's limit."""
        out = []
        for i, ci in enumerate(c):
            if self._cp[i]:
                t = self._ct[i] * (ci / self._p0[i]) * self._n_max[i] ** 2
            else:
                t = self._ct[i] * ci * abs(ci)
            lim = self._lim[i]
            out.append(-lim if t < -lim else (lim if t > lim else t))
        return out

    def commands_list(self, thrust_cmd) -> list:
        """Control variables (n [rev/s] or p) for commanded thrusts [N] (list of floats): each
        unit's :meth:`ThrusterUnit.command_for`."""
        out = []
        for i, t in enumerate(thrust_cmd):
            lim = self._lim[i]
            t = -lim if t < -lim else (lim if t > lim else float(t))
            if self._cp[i]:
                out.append(t / (self._ct[i] * self._n_max[i] ** 2) * self._p0[i])
            else:
                out.append(math.copysign(math.sqrt(abs(t) / self._ct[i]), t))
        return out

    def step_list(self, c, angle, c_cmd, angle_cmd, dt: float) -> tuple[list, list]:
        """(c, angle) after dt [s] from lists (:meth:`step`)."""
        if self._lag is None or self._lag[0] != dt:
            self._lag = (dt, [math.exp(-dt / tm) for tm in self.tau_m.tolist()])
        f = self._lag[1]
        c_new, a_new = [], []
        two_pi = 2.0 * math.pi
        for i in range(len(c)):
            cm = self._cmax[i]
            cc = c_cmd[i]
            cc = -cm if cc < -cm else (cm if cc > cm else cc)
            c_new.append(cc + (c[i] - cc) * f[i])
            if self._az[i]:
                d = (angle_cmd[i] - angle[i] + math.pi) % two_pi - math.pi
                r = self._rate[i] * dt
                a_new.append(angle[i] + (-r if d < -r else (r if d > r else d)))
            else:
                a_new.append(angle[i])
        return c_new, a_new

    def load_list(self, thrust, angle) -> list:
        """:func:`thrust_load` of unit thrusts at angles (lists) → list of six floats [N, N m]
        body axes about CO."""
        X = Y = K = Mo = N = 0.0
        for (lx, ly, lz), t, a in zip(self._pos3, thrust, angle, strict=True):
            fx, fy = t * math.cos(a), t * math.sin(a)
            X += fx
            Y += fy
            K -= lz * fy
            Mo += lz * fx
            N += lx * fy - ly * fx
        return [X, Y, 0.0, K, Mo, N]

    def histories(self, c, angle) -> dict:
        """Vectorised histories from control variables ``c`` and angles (N, m): ``thrust`` N,
        ``rpm`` rev/min, ``power`` W, ``pitch_ratio`` (NaN for fixed pitch) — the unit relations
        :meth:`ThrusterUnit.thrust_at`, :meth:`ThrusterUnit.power_at`."""
        c = np.asarray(c, float)
        n = np.where(self.is_cp, np.array(self._n_max), c)
        thrust = np.empty_like(c)
        power = np.empty_like(c)
        for i, u in enumerate(self.units):
            if self.is_cp[i]:
                thrust[:, i] = u.thrust_at(u.n_max, c[:, i])
                power[:, i] = u.power_at(u.n_max, c[:, i])
            else:
                thrust[:, i] = u.thrust_at(c[:, i])
                power[:, i] = u.power_at(c[:, i])
        thrust = np.clip(thrust, -self.limit, self.limit)
        return {"thrust": thrust, "rpm": 60.0 * n, "power": power,
                "pitch_ratio": np.where(self.is_cp, c, np.nan)}  # fmt: skip
