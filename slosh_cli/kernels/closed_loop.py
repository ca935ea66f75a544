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
  :func:`slosh_cli.runs.coupled.simulate_coupled`): the vessel kernel
  :class:`slosh_cli.kernels.step.Kernel` — linear part exact (Φ, P, Q precomputed once),
  first-order hold on the environment loads, the nonlinear terms iterated — with τ_thr as a
  zero-order-hold input. Loads on the step grid.
* the classical RK4 on ``rhs`` of the tests (tests/rk4.py), loads on the half-step grid (the
  reference the tests compare the fast path with).

The LF nonlinear terms (Coriolis, current, wind) act on ν − ν_WF as in ship-only runs: ν_WF is
the linear WF run driven by the first-order wave loads alone
(:func:`slosh_cli.kernels.vessel.linear_response`) — it does not depend on the thrusters, so
:func:`simulate_dp` computes it for all steps before the loop. The environment loads start
with the case's ramp (:func:`slosh_cli.models.vessel.start_ramp`).
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from slosh_cli.kernels import alloc_lp
from slosh_cli.kernels.step import Kernel, StepLoads
from slosh_cli.vessel.allocation import Allocator, BoxAllocator
from slosh_cli.vessel.dp import (
    DOF3,
    PassiveObserver,
    PIDController,
    ReferenceModel,
    StepSetpoint,
)
from slosh_cli.vessel.dynamics import VesselParams
from slosh_cli.vessel.thrusters import ThrusterSystem, thrust_load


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
    """Largest |X|, |Y|, |N| each achievable alone [N, N, N m]: the allocator's
    ``axis_capacity`` (the reference). For an :class:`~slosh_cli.vessel.allocation.Allocator`
    its three linear programs — max σ s.t. τ = σ b_i e_i (b_i = Σ_j |B_ij| T_j, the bound no
    axis exceeds), the limits — are solved by the compiled program of
    :mod:`slosh_cli.kernels.alloc_lp` from its cold start (x = 0, feasible), the one the DP
    loop runs: the reference's HiGHS would import scipy.optimize at the set-up of every DP
    run (0.4 s; docs/performance.md "Start-up"). A program that fails there is the
    reference's."""
    if not isinstance(allocator, Allocator):
        return allocator.axis_capacity()
    lp = alloc_lp.lp_arrays(allocator)
    n = lp["c"].size
    w = alloc_lp.lp_work(n)
    bound = np.abs(lp["BT"]).sum(axis=1)
    out = np.empty(3)
    for i in range(3):
        g = np.zeros(3)
        g[i] = bound[i]
        basis = np.full(n, -1, np.int64)  # no warm basis: the cold start at x = 0
        active = np.zeros(lp["G"].shape[0], np.bool_)
        st = alloc_lp.solve_lp(lp["G"], lp["h"], lp["c"], lp["BT"], np.zeros(3), g, basis,
                               lp["cold"], w["E"], w["f"], w["A"], w["Ai"], w["vec"], active,
                               w["stats"])  # fmt: skip
        if st != alloc_lp.OPTIMAL:
            return allocator.axis_capacity()
        out[i] = min(max(float(w["vec"][0, -1]), 0.0), 1.0) * bound[i]
    return out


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
    two runs from it start from the same state and give the same result.

    ``compiled_lp`` (class attribute, True): the compiled loop solves the saturated
    allocation's linear program itself (:mod:`slosh_cli.kernels.alloc_lp`); False: it pauses
    for the reference's (HiGHS). ``lp_stats`` after a compiled run: [solves, active-set steps,
    cold starts, failures (the reference's program made instead)]."""

    compiled_lp = True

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
        self._y = list(y)  # the measurement the observer takes at the next advance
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

    # ----------------------------------------------------------------- the compiled loop
    def compiled_inputs(self) -> tuple[dict, dict] | None:
        """The constants and states of this loop as the arrays of the compiled loop, by name
        (the keys of :data:`slosh_cli.kernels.compiled.DPParams` and
        :data:`~slosh_cli.kernels.compiled.DPState` and the arrays they pack:
        :func:`slosh_cli.kernels.compiled.dp_arrays` adds the observer's values on its pattern,
        the loop's H and Lw, and packs them), after the first control; None when it
        does not apply (no DP system, or a set-point schedule: a Python function of time)."""
        dp = self.dp
        if dp is None or self.schedule is not None or not hasattr(self, "_next"):
            return None
        ref, obs, ctl, al, sys_ = dp.reference, dp.observer, dp.controller, dp.allocator, self.sys
        f = np.asarray
        z21 = np.zeros((21, 21))
        units = sys_ is not None
        m = sys_.m if units else 0
        i64 = np.int64
        if units:
            cols = list(zip(*al._units, strict=True))  # az, jx, jy, a_fixed, limit per unit
            az, jx, jy = (f(v, dtype=i64) for v in cols[:3])
            afix, ulim = f(cols[3], dtype=float), f(cols[4], dtype=float)
            lag = np.exp(-self.dt / sys_.tau_m)
            thr = (f(sys_._ct, float), f(sys_._n_max, float), f(sys_._p0, float),
                   f(sys_._cp, i64), f(sys_._cmax, float), f(sys_._rate, float), lag,
                   f(sys_._pos3, float).reshape(m, 3))  # fmt: skip
            pinv, Bt = np.ascontiguousarray(al.pinv), np.ascontiguousarray(al.B)
        else:
            az = jx = jy = np.zeros(0, i64)
            afix = ulim = np.zeros(0)
            thr = (*(np.zeros(0) for _ in range(3)), np.zeros(0, i64), np.zeros(0), np.zeros(0),
                   np.zeros(0), np.zeros((0, 3)))  # fmt: skip
            pinv, Bt = np.zeros((0, 3)), np.zeros((3, 0))
        ref_model = isinstance(ref, ReferenceModel)
        params = {
            "on": True, "dt": float(self.dt), "setpoint": f(self.setpoint, float),
            "ref_model": ref_model, "RW": ref._W.copy() if ref_model else np.zeros((9, 12)),
            "has_obs": obs is not None,
            "F0": obs._F0.copy() if obs is not None else z21,
            "Fc": obs._Fc.copy() if obs is not None else z21,
            "Fs": obs._Fs.copy() if obs is not None else z21,
            "K": f(ctl._K, float), "Ki": f(ctl._Ki, float), "zmax": f(ctl._zmax, float),
            "units": units, "yaw_first": getattr(al, "priority", "yaw") == "yaw",
            "box_lim": f(al.limit, float) if not units else np.ones(3),
            "pinv": pinv, "Bt": Bt, "az": az, "jx": jx, "jy": jy, "a_fixed": afix, "ulim": ulim,
            **dict(zip(("ct", "n_max", "p0", "cp", "cmax", "rate", "lag", "pos3"), thr,
                       strict=True)),
        }  # fmt: skip
        if ref_model:
            xr = ref._xr.copy()
        else:
            xr = np.zeros(12)
            xr[:9] = ref.x.ravel()
        # deferred: numba's import time (slosh_cli.kernels.step._compiled)
        from slosh_cli.kernels import alloc_lp, compiled

        lp_prm, lp_state = alloc_lp.lp_inputs(al if units else None, self.compiled_lp)
        params.update(lp_prm)
        params["obs_ptr"], params["obs_idx"] = compiled.observer_pattern(params["F0"],
                                                                         params["Fc"],
                                                                         params["Fs"])  # fmt: skip
        c1, a1, l1 = self._next
        state = {
            "xr": xr, "w": obs._w.copy() if obs is not None else np.zeros(21),
            "z": f(ctl.z, float), "e": f(ctl._e, float), "cs": f(ctl._cs, float),
            "c": f(self.c, float), "angle": f(self.angle, float),
            "load_now": f(self.load_now, float), "load": f(self.load, float),
            "c1": f(c1, float), "a1": f(a1, float), "l1": f(l1, float),
            "y": f(self._y, float), "tau_cmd": np.zeros(3), "eta_h": np.zeros(3),
            "nu_h": np.zeros(3),
            "athrust": np.zeros(max(m, 3)), "aangle": np.zeros(max(m, 3)), "atau": np.zeros(3),
            "ascale": np.ones(2), "flag": np.zeros(1, np.int64),
            "v": np.zeros(21), "u": np.zeros(21), **lp_state,
        }  # fmt: skip
        return params, state

    def allocate_paused(self, st: dict) -> None:
        """The allocation the compiled loop paused for (its pseudo-inverse violated a limit):
        the linear program of :meth:`~slosh_cli.vessel.allocation.Allocator.allocate_list` for
        the command ``st["tau_cmd"]`` from the units' angles, into ``st``."""
        prev = st["angle"].tolist() if self.sys is not None else None
        _, thrust, angle, tau_a, scale, _ = self.allocate(st["tau_cmd"].tolist(), prev)
        n = len(thrust)
        st["athrust"][:n] = thrust
        if self.sys is not None:
            st["aangle"][:n] = angle
        st["atau"][:] = tau_a
        st["ascale"][:] = scale
        st["flag"][0] = 2

    def take_compiled(self, st: dict) -> None:
        """The states the compiled loop left (``st``) back into this loop's objects."""
        dp = self.dp
        ref, obs, ctl = dp.reference, dp.observer, dp.controller
        if isinstance(ref, ReferenceModel):
            ref._xr[:] = st["xr"]
        else:
            ref.x[:] = st["xr"][:9].reshape(3, 3)
        if obs is not None:
            obs._w[:] = st["w"]
        ctl.z = st["z"].tolist()
        ctl._e, ctl._cs = st["e"].tolist(), tuple(st["cs"].tolist())
        self.load, self.load_now = st["load"].tolist(), st["load_now"].tolist()
        self._y = st["y"].tolist()
        if self.sys is not None:
            self.c, self.angle = st["c"].tolist(), st["angle"].tolist()
            self._next = (st["c1"].tolist(), st["a1"].tolist(), st["l1"].tolist())
        self.lp_stats = st["lp_stats"].tolist()

    def histories(self, H: dict) -> None:
        """Split ``rec`` into the histories of :func:`run_closed_loop` (into ``H``)."""
        H.update(self.history_rows(0, self.rec.shape[0]))

    def history_rows(self, i0: int, i1: int) -> dict:
        """The histories of :meth:`histories` over the output rows i0 … i1 − 1 of ``rec``
        (a streamed run writes them block by block as the rows are made)."""
        R = self.rec[i0:i1]
        H = {}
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
        return H


def run_closed_loop(
    p: VesselParams,
    x0,
    dt: float,
    n_steps: int,
    dp: DPSystem | None,
    loads: StepLoads | None = None,
    output_every: int = 1,
    setpoint_schedule: Callable[[float], np.ndarray] | None = None,
    progress: Callable[[float], None] | None = None,
    tanks=None,
    method: str = "exponential",
    on_block=None,
) -> dict:
    """Closed-loop run with the vessel kernel (:class:`slosh_cli.kernels.step.Kernel`;
    module docstring) under ``loads`` (:class:`slosh_cli.kernels.step.StepLoads`: the
    state-independent τ_ext, the WF column's first-order wave loads — whose velocity ν_WF the LF
    nonlinear terms exclude —, current and wind, per-step wave loads); ``tanks``: a coupled tank
    set (:class:`slosh_cli.kernels.tank_set.TankSet`); ``dp`` None: no thrusters.
    ``setpoint_schedule(t)`` overrides ``dp.setpoint``. Returns histories at every
    ``output_every``-th step (SI): ``time``, ``eta``, ``nu``, ``nu_dot`` (the model's ν̇ at the
    stored state with the thrust at that instant); the DP histories of :func:`simulate_dp`;
    ``tau_thrust`` (N, 6) the thrust load at the output instants, body axes about CO; and the
    kernel's ``march`` result under ``"march"``."""

    n_out = n_steps // output_every + 1
    ctl = DPControl(dp, dt, setpoint_schedule, n_out)
    k = Kernel(p, dt, method, tanks=tanks)
    r = k.march(x0, n_steps, loads=loads, controller=ctl, output_every=output_every,
                progress=progress, on_block=on_block)  # fmt: skip
    H = {"time": r.t, "eta": r.x[:, :6], "nu": r.x[:, 6:12], "nu_dot": r.xdot[:, 6:12],
         "march": r}  # fmt: skip
    ctl.histories(H)
    H["tau_thrust"] = thrust_load_history(ctl.sys, H["thrust"], H["angle"])
    return H
