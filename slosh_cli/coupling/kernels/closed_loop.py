"""Closed-loop DP time stepping (docs/design.md §5, §7; docs/thrusters_dp.md): each step Δt
(paper: 0.02 s)

1. measure y = [x, y, ψ] (total motion, NED);
2. reference model → η_d, η̇_d, η̈_d;
3. controller (nonlinear PID) on the observer's LF estimates (or on y and ν when unfiltered);
4. allocation → unit thrust and angle commands → rpm/pitch commands;
5. thruster actuators advanced over Δt (first-order lag, azimuth rate limit); the delivered
   force over the step is the mean of its values at the step ends;
6. vessel: one step of the model of :func:`slosh_cli.vessel.dynamics.rhs` with
   τ_ext = τ_env + τ_thr (τ_thr held over the step); the observer advanced with y and the
   delivered τ.

Two vessel integrators share steps 1–5 (:class:`DPControl`):

* :func:`run_closed_loop` (the exponential path of :func:`simulate_dp`, which runs it through
  :func:`slosh_cli.coupling.coupled.simulate_coupled`): the vessel kernel
  :class:`slosh_cli.coupling.kernels.step.Kernel` — linear part exact (Φ, P, Q precomputed once),
  first-order hold on the environment loads, the nonlinear terms iterated — with τ_thr as a
  zero-order-hold input. Loads on the step grid.
* :func:`run_closed_loop_rk4`: classical RK4 on ``rhs``, loads on the half-step grid (the
  reference the tests compare the fast path with).

The LF nonlinear terms (Coriolis, current, wind) act on ν − ν_WF as in ship-only runs: ν_WF is
the linear WF run driven by the first-order wave loads alone
(:func:`slosh_cli.coupling.vessel.linear_response`) — it does not depend on the thrusters, so
:func:`simulate_dp` computes it for all steps before the loop. The environment loads start
with the case's ramp (:func:`slosh_cli.coupling.vessel.start_ramp`).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from slosh_cli.coupling.vessel import environment_loads, peak_frequency
from slosh_cli.vessel.allocation import Allocator, BoxAllocator
from slosh_cli.vessel.dp import (
    DOF3,
    PassiveObserver,
    PIDController,
    ReferenceModel,
    StepSetpoint,
    design_gains,
    mass_damping_3dof,
    observer_gains,
)
from slosh_cli.vessel.dynamics import VesselParams, rhs
from slosh_cli.vessel.thrusters import ThrusterSystem, thrust_load, unit_from_config


@dataclass
class DPSystem:
    """Everything the closed loop needs besides the vessel: ``system`` (units) or None (simple
    form), ``allocator``, ``controller``, ``reference``, ``observer`` (None: unfiltered),
    ``setpoint`` (3,) NED [m, m, rad]."""

    system: ThrusterSystem | None
    allocator: Allocator | BoxAllocator
    controller: PIDController
    reference: ReferenceModel | StepSetpoint
    observer: PassiveObserver | None
    setpoint: np.ndarray


def axis_capacity(allocator) -> np.ndarray:
    """Largest |X|, |Y|, |N| each achievable alone [N, N, N m] (the allocator's
    ``axis_capacity``)."""
    return allocator.axis_capacity()


def build_dp(
    p: VesselParams,
    dt: float,
    *,
    max_force=None,
    units=None,
    setpoint=(0.0, 0.0, 0.0),
    bandwidth=(0.1, 0.1, 0.12),
    damping_ratio: float = 0.9,
    integral: float = 0.1,
    feedforward: bool = True,
    priority: str = "yaw",
    low_frequency_mass: bool = False,
    reference: bool | tuple = True,
    reference_damping: float = 1.0,
    observer: bool = True,
    wave_frequency: float = 0.72,
    observer_options: dict | None = None,
    eta0=(0.0, 0.0, 0.0),
) -> DPSystem:
    """A :class:`DPSystem` for vessel ``p`` from explicit settings (SI, radians). ``units``:
    list of :class:`ThrusterUnit`; else ``max_force`` (3,). ``reference``: True (ω_r = half the
    controller bandwidth), a tuple ω_r (3,) [rad/s] or False (set-point steps)."""
    M, D = mass_damping_3dof(p, low_frequency_mass)
    gains = design_gains(M, D, bandwidth, damping_ratio, integral)
    if units:
        system = ThrusterSystem(list(units))
        alloc = Allocator.from_system(system, priority)
    else:
        system = None
        alloc = BoxAllocator(max_force, priority)
    ctrl = PIDController(gains, M, D, axis_capacity(alloc), feedforward)
    eta0 = np.asarray(eta0, float)
    if reference is False:
        ref = StepSetpoint(eta0)
    else:
        w = 0.5 * np.asarray(bandwidth, float) if reference is True else reference
        ref = ReferenceModel(w, reference_damping, dt, eta0)
    obs = None
    if observer:
        og = observer_gains(M, wave_frequency, **(observer_options or {}))
        obs = PassiveObserver(M, D, og, eta0, dt)
    return DPSystem(system, alloc, ctrl, ref, obs, np.asarray(setpoint, float))


def thrust_load_history(system: ThrusterSystem | None, thrust, angle) -> np.ndarray:
    """6-DOF thrust load [N, N m] body axes about CO (N, 6) of unit thrusts ``thrust`` [N] in
    directions ``angle`` [rad] (N, m): :func:`slosh_cli.vessel.thrusters.thrust_load`. Simple
    form (``system`` None): ``thrust`` (N, 3) is the generalised [X, Y, N]."""
    thrust = np.asarray(thrust, float)
    if system is None:
        out = np.zeros((thrust.shape[0], 6))
        out[:, DOF3] = thrust
        return out
    return thrust_load(thrust, angle, system.position3)


class DPControl:
    """Steps 1–5 of the module docstring for one closed loop, on plain floats, and the DP
    histories (one row of ``rec`` per output: τ_command, τ_allocated, τ_delivered, η_ref, η̂,
    ν̂, b̂ (3 each), then the unit control variables c and angles (m each) at the step start).
    ``dp`` None: no thrust.

    The states of the loop — reference model, observer, PID integral, thruster lags and angles —
    are those of a copy of ``dp`` taken here: the :class:`DPSystem` given is not changed, and
    two runs from it start from the same state and give the same result."""

    def __init__(self, dp: DPSystem | None, dt: float, schedule, n_out: int):
        dp = copy.deepcopy(dp)
        self.dp = dp
        self.dt = dt
        self.schedule = schedule
        self.load = [0.0] * 6  # delivered over the step (held)
        self.load_now = [0.0] * 6  # at the step start
        sys_ = self.sys = dp.system if dp is not None else None
        self.m = sys_.m if sys_ is not None else 3
        self.rec = np.zeros((n_out, 21 + (2 * sys_.m if sys_ is not None else 0)))
        if dp is None:
            return
        self.setpoint = dp.setpoint.tolist()
        self.allocate = dp.allocator.allocate_list
        if sys_ is not None:
            self.c = [0.0] * sys_.m
            self.angle = sys_.initial_state().angle.tolist()
            self.load_now = sys_.load_list(sys_.thrust_list(self.c), self.angle)
        else:
            self.c = self.angle = []

    def control(self, t: float, y: list, nu3: list, i: int) -> list:
        """The thrust load (6,) held over the step from t; records output row ``i`` (≥ 0)."""
        dp = self.dp
        if dp is None:
            return self.load
        dp.reference.step(self.setpoint if self.schedule is None else self.schedule(t))
        obs = dp.observer
        if obs is not None:
            eta_h, nu_h = obs.eta.tolist(), obs.nu.tolist()
        else:
            eta_h, nu_h = y, nu3
        ctrl = dp.controller
        tau_cmd = ctrl.command_list(eta_h, nu_h, dp.reference)
        sys_ = self.sys
        _, thrust, angle, tau_a, scale, _ = self.allocate(tau_cmd, self.angle or None)
        ctrl.integrate(self.dt, (scale[0] < 1.0 - 1e-9, scale[1] < 1.0 - 1e-9), tau_cmd)
        if sys_ is not None:
            c1, a1 = sys_.step_list(self.c, self.angle, sys_.commands_list(thrust), angle, self.dt)
            l0 = self.load_now
            l1 = sys_.load_list(sys_.thrust_list(c1), a1)
            load = [0.5 * (a + b) for a, b in zip(l0, l1, strict=True)]
        else:
            c1 = a1 = []
            l0 = l1 = load = [tau_a[0], tau_a[1], 0.0, 0.0, 0.0, tau_a[2]]
        if i >= 0:
            bias = obs.bias.tolist() if obs is not None else [0.0, 0.0, 0.0]
            self.rec[i] = (tau_cmd + tau_a + [load[0], load[1], load[5]]
                           + dp.reference.x[:, 0].tolist() + eta_h + nu_h + bias
                           + self.c + self.angle)  # fmt: skip
        self.load_now = l0  # the force at t (for ν̇ at t)
        self._next = (c1, a1, l1)
        self.load = load
        return load

    def advance(self, y: list) -> None:
        """After the vessel step: the observer with y and the delivered force; actuators."""
        dp = self.dp
        if dp is None:
            return
        if dp.observer is not None:
            ld = self.load
            dp.observer.step(y, (ld[0], ld[1], ld[5]))
        if self.sys is not None:
            self.c, self.angle, self.load_now = self._next

    def histories(self, H: dict) -> None:
        """Split ``rec`` into the histories of :func:`run_closed_loop` (into ``H``)."""
        R = self.rec
        for j, k in enumerate(("tau_command", "tau_allocated", "tau_delivered", "eta_ref",
                               "eta_hat", "nu_hat", "bias_hat")):  # fmt: skip
            H[k] = R[:, 3 * j : 3 * j + 3]
        m = self.m
        n = R.shape[0]
        if self.sys is not None:
            C, ANG = R[:, 21 : 21 + m], R[:, 21 + m :]
            H.update(self.sys.histories(C, ANG))
            H["angle"] = ANG
        else:
            H["thrust"] = H["tau_allocated"].copy() if self.dp is not None else np.zeros((n, 3))
            for k in ("rpm", "angle", "power", "pitch_ratio"):
                H[k] = np.zeros((n, m))


def run_closed_loop(
    p: VesselParams,
    x0,
    dt: float,
    n_steps: int,
    dp: DPSystem | None,
    tau=None,
    env=None,
    output_every: int = 1,
    setpoint_schedule: Callable[[float], np.ndarray] | None = None,
    progress: Callable[[float], None] | None = None,
    tanks=None,
    method: str = "exponential",
    tau_wf=None,
    waves=None,
    on_block=None,
) -> dict:
    """Closed-loop run with the vessel kernel (:class:`slosh_cli.coupling.kernels.step.Kernel`;
    module docstring): ``tau`` (n_steps + 1, 6) state-independent τ_ext on the step grid k dt (None:
    zero); ``env`` (n_steps + 1, 4) current/wind speed and direction or None;
    ``tau_wf`` (n_steps + 1, 6): the first-order wave loads that drive the kernel's WF column
    (whose velocity ν_WF the LF nonlinear terms exclude); ``waves``: per-step wave loads
    (:meth:`Kernel.march`); ``tanks``: a coupled tank
    set (:class:`slosh_cli.coupling.kernels.tank_set.TankSet`); ``dp`` None: no thrusters.
    ``setpoint_schedule(t)`` overrides ``dp.setpoint``. Returns histories at every
    ``output_every``-th step (SI): ``time``, ``eta``, ``nu``, ``nu_dot`` (the model's ν̇ at the
    stored state with the thrust at that instant); the DP histories of :func:`simulate_dp`;
    ``tau_thrust`` (N, 6) the thrust load at the output instants, body axes about CO; and the
    kernel's ``march`` result under ``"march"``."""
    from slosh_cli.coupling.kernels.step import Kernel

    n_out = n_steps // output_every + 1
    ctl = DPControl(dp, dt, setpoint_schedule, n_out)
    k = Kernel(p, dt, method, tanks=tanks)
    r = k.march(x0, n_steps, tau=tau, tau_wf=tau_wf, env=env, waves=waves, controller=ctl,
                output_every=output_every, progress=progress, on_block=on_block)  # fmt: skip
    H = {"time": r.t, "eta": r.x[:, :6], "nu": r.x[:, 6:12], "nu_dot": r.xdot[:, 6:12],
         "march": r}  # fmt: skip
    ctl.histories(H)
    H["tau_thrust"] = thrust_load_history(ctl.sys, H["thrust"], H["angle"])
    return H


def run_closed_loop_rk4(
    p: VesselParams,
    x0,
    dt: float,
    n_steps: int,
    dp: DPSystem | None,
    tau_half=None,
    env_half=None,
    output_every: int = 1,
    setpoint_schedule: Callable[[float], np.ndarray] | None = None,
    progress: Callable[[float], None] | None = None,
    nu_wf_half=None,
) -> dict:
    """Closed-loop run with classical RK4 on :func:`rhs` (the reference of the fast
    :func:`run_closed_loop`; same arguments and histories, but ``tau_half``, ``env_half`` and
    ``nu_wf_half`` on the half-step grid k dt/2, (2 n_steps + 1) rows)."""
    x = np.array(x0, float)
    n_out = n_steps // output_every + 1
    X = np.empty((n_out, 12))
    ND = np.empty((n_out, 6))
    zero6 = np.zeros(6)
    h2 = 0.5 * dt
    tick = max(1, n_steps // 100)
    ctl = DPControl(dp, dt, setpoint_schedule, n_out)

    def tau_at(k):
        return zero6 if tau_half is None else tau_half[k]

    def env_at(k):
        return None if env_half is None else env_half[k]

    def wf_at(k):
        return None if nu_wf_half is None else nu_wf_half[k]

    for n in range(n_steps + 1):
        t = n * dt
        k = 2 * n
        xl = x[:12].tolist()
        y = [xl[0], xl[1], xl[5]]
        i = n // output_every if n % output_every == 0 else -1
        tau6 = np.array(ctl.control(t, y, [xl[6], xl[7], xl[11]], i))
        if i >= 0:
            X[i] = x[:12]
            now = tau_at(k) + np.array(ctl.load_now)
            ND[i] = rhs(t, x, p, now, env_at(k), wf_at(k))[6:12]
        if n == n_steps:
            break
        k1 = rhs(t, x, p, tau_at(k) + tau6, env_at(k), wf_at(k))
        k2 = rhs(t + h2, x + h2 * k1, p, tau_at(k + 1) + tau6, env_at(k + 1), wf_at(k + 1))
        k3 = rhs(t + h2, x + h2 * k2, p, tau_at(k + 1) + tau6, env_at(k + 1), wf_at(k + 1))
        k4 = rhs(t + dt, x + dt * k3, p, tau_at(k + 2) + tau6, env_at(k + 2), wf_at(k + 2))
        x = x + (dt / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)
        ctl.advance(y)
        if progress is not None and n % tick == 0:
            progress(n / n_steps)
    H = {"time": dt * output_every * np.arange(n_out), "eta": X[:, :6], "nu": X[:, 6:12],
         "nu_dot": ND}  # fmt: skip
    ctl.histories(H)
    H["tau_thrust"] = thrust_load_history(ctl.sys, H["thrust"], H["angle"])
    return H


# --------------------------------------------------------------------------- from a case
def dp_from_case(case, p: VesselParams, *, observer: bool | None = None) -> DPSystem | None:
    """The :class:`DPSystem` of ``case.thrusters`` (None when absent or disabled). ``observer``
    overrides ``dp.observer.enabled``."""
    th = getattr(case, "thrusters", None)
    if th is None or not th.enabled:
        return None
    d = th.dp
    o = d.observer
    wp = o.wave_frequency or peak_frequency(case) or 0.8
    eta0 = np.asarray(case.vessel.initial.eta, float)[DOF3]
    sp = np.array([d.setpoint[0], d.setpoint[1], math.radians(d.setpoint[2])])
    ref = d.reference
    return build_dp(
        p, case.simulation.dt,
        max_force=th.max_force, units=[unit_from_config(u) for u in th.units] or None,
        setpoint=sp, bandwidth=d.bandwidth, damping_ratio=d.damping_ratio, integral=d.integral,
        feedforward=d.feedforward, priority=d.priority,
        low_frequency_mass=d.mass == "low_frequency",
        reference=(tuple(ref.bandwidth) if ref.bandwidth else True) if ref.enabled else False,
        reference_damping=ref.damping_ratio,
        observer=o.enabled if observer is None else observer, wave_frequency=wp,
        observer_options=dict(lam=o.relative_damping, zeta_n=o.notch_damping,
                              cutoff_ratio=o.cutoff_ratio, omega_lf=o.lf_bandwidth,
                              T_b=o.bias_time_constant),
        eta0=eta0,
    )  # fmt: skip


def simulate_dp(
    case, duration: float | None = None, *, observer: bool | None = None, progress=None,
    base_dir=None, integrator: str = "exponential",
) -> dict:  # fmt: skip
    """Closed-loop run of a validated ``case`` (``vessel`` and, for DP, ``thrusters``; without
    enabled thrusters the ship is free). ``integrator``: ``exponential`` (:func:`run_closed_loop`)
    or ``rk4`` (:func:`run_closed_loop_rk4`, the reference). Returns histories at every
    ``simulation.output_every``-th step (SI):

    * ``time`` s; ``eta`` (N, 6) NED; ``nu``, ``nu_dot`` (N, 6) body axes (ν̇: the model's
      right-hand side at the stored state with the thrust at that instant);
    * ``eta_lf``, ``eta_wf``, ``nu_lf``, ``nu_wf`` (N, 6): the LF/WF split of
      :func:`slosh_cli.coupling.vessel.split_lf_wf` (WF = the linear run on τ_wave1);
    * ``wave_elevation`` (N) m at CO (earth origin); ``tau_wave1``, ``tau_wave2``, ``tau_wind``,
      ``tau_current`` (N, 6) N, N m body axes about CO — the loads the run applied (ramped;
      wind and current from the LF relative velocities, as the model evaluates them);
      ``tau_thrust`` (N, 6) the thrust load;
    * DP: ``tau_command``, ``tau_allocated``, ``tau_delivered`` (N, 3) body [N, N, N m];
      ``eta_ref``, ``eta_hat``, ``nu_hat``, ``bias_hat`` (N, 3); per unit ``thrust`` N,
      ``rpm`` rev/min, ``angle`` rad, ``power`` W, ``pitch_ratio``; ``unit_names``,
      ``unit_limits``, ``axis_limits``, ``setpoint``;
    * ``attrs``: integrator, LF/WF split, start ramp, radiation model.
    """
    from slosh_cli.coupling.vessel import linear_response, params_from_case, split_lf_wf
    from slosh_cli.environment.current import current_load, relative_velocity
    from slosh_cli.environment.wind import relative_wind, wind_load

    if integrator not in ("exponential", "rk4"):
        raise ValueError(f"integrator must be 'exponential' or 'rk4', not {integrator!r}")
    if integrator == "exponential":
        from slosh_cli.coupling.coupled import simulate_coupled

        H = simulate_coupled(case, progress, base_dir=base_dir, duration=duration,
                             observer=observer)  # fmt: skip
        H.pop("setup", None)
        H["attrs"]["wave_load_heading"] = float(case.vessel.initial.eta[5])
        H["attrs"]["lf_nonlinear_terms"] = "Coriolis, current and wind on nu_LF = nu - nu_WF"
        H["attrs"]["nu_dot_method"] = "model right-hand side at the stored state"
        return H
    sim = case.simulation
    T = sim.duration if duration is None else float(duration)
    n_steps = int(round(T / sim.dt))
    p = params_from_case(case, omega_peak=peak_frequency(case))
    sub = 2  # RK4, the reference: loads on the half-step grid, at the initial heading
    L = environment_loads(case, p, n_steps, base_dir, substeps=sub)
    t1, t2, env = L["tau_wave1"], L["tau_wave2"], L["env"]
    waves = L["waves"]
    dp = dp_from_case(case, p, observer=observer)
    x0 = p.initial_state(case.vessel.initial.eta, case.vessel.initial.nu)
    args = (p, x0, sim.dt, n_steps, dp, t1 + t2, env, sim.output_every)
    sel = slice(0, sub * n_steps + 1, sub * sim.output_every)
    x_wf = linear_response(p, sim.dt / sub, t1) if waves is not None else None
    H = run_closed_loop_rk4(
        *args, progress=progress, nu_wf_half=x_wf[:, 6:12] if x_wf is not None else None
    )
    x_wf = x_wf[sel] if x_wf is not None else None
    N = H["time"].size
    eta, nu = H["eta"], H["nu"]
    H.update(split_lf_wf(eta, nu, x_wf if x_wf is not None else np.zeros((N, 12))))
    H["wave_elevation"] = waves.elevation(H["time"]) if waves is not None else np.zeros(N)
    H["tau_wave1"], H["tau_wave2"] = t1[sel], t2[sel]
    H["tau_wind"], H["tau_current"] = np.zeros((N, 6)), np.zeros((N, 6))
    if env is not None:
        e = env[sel]
        if p.current is not None:
            H["tau_current"] = current_load(
                relative_velocity(H["nu_lf"], eta[:, 5], e[:, 0], e[:, 1]), **p.current
            )
        if p.wind is not None:
            H["tau_wind"] = wind_load(*relative_wind(H["nu_lf"], eta[:, 5], e[:, 2], e[:, 3]),
                                      **p.wind)  # fmt: skip
    v = case.vessel
    H["attrs"] = {
        "integrator": "RK4 on the model rhs",
        "lf_wf_split": "WF = linear model driven by first-order wave loads; LF = total - WF",
        "lf_nonlinear_terms": "Coriolis, current and wind on nu_LF = nu - nu_WF",
        "nu_dot_method": "model right-hand side at the stored state",
        "start_ramp_s": L["ramp_time"], "radiation": v.radiation,
        "omega_c": p.omega_c if p.omega_c is not None else float("nan"),
        "wave_load_heading": float(v.initial.eta[5]),
    }  # fmt: skip
    if dp is not None:
        H["axis_limits"] = axis_capacity(dp.allocator)
        if dp.system is not None:
            H["unit_names"] = [u.name for u in dp.system.units]
            H["unit_limits"] = dp.system.limit.copy()
        else:
            H["unit_names"] = ["surge", "sway", "yaw"]
            H["unit_limits"] = dp.allocator.limit.copy()
        H["setpoint"] = dp.setpoint
    return H
