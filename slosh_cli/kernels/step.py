"""The vessel time-stepping kernel: one step of the six-DOF model, alone, under DP, or coupled
monolithically to the sloshing tanks (docs/coupling.md; docs/vessel.md "Integration").

Every vessel run — ship-only, DP, coupled ship–tank, uncoupled — goes through :class:`Kernel`.

Linear part and inputs
----------------------
The model of :func:`slosh_cli.vessel.dynamics.rhs` is split as ẋ = A x + B u
(:func:`~slosh_cli.vessel.dynamics.linear_system`: mass, radiation incl. the Cummins memory state
space, damping, restoring) with the input u = [J(η)ν − ν, τ] (12): kinematic remainder and the
total load τ = τ_env + τ_nl + τ_tanks. For the fixed step Δt the linear part is discretised once,

    x_{n+1} = Φ x_n + P u_n + Q u_{n+1} + H w_n,

``method="exponential"``: Φ = e^{AΔt} and first-order hold on u (Van Loan 1978): exact for the
linear part; ``method="trapezoidal"``: the trapezoidal rule (Crank–Nicolson, = Newmark's
constant average acceleration for a second-order system, Bathe 1996 §9.2.4) — the scheme of
the tanks, so that a coupled linear system is integrated by ONE trapezoidal rule and keeps its
energy exactly. w_n is a load held constant over the step (zero-order hold: thrust), H = P + Q.

Nonlinear terms
---------------
The nonlinear remainder g(x) = [J(η)ν − ν, τ_nl] (Coriolis, current, wind, quadratic roll
damping; :func:`slosh_cli.kernels.vessel.nonlinear_function`) is part of u_{n+1}: predicted by
linear extrapolation 2 g_n − g_{n−1}, then iterated — x_{n+1} corrected with the exact linear
sensitivity X_g (g_new − g_used) — until the correction is below ``rtol`` of |x_{n+1}|
(the paper's relative tolerance 1e-5). The iteration count of every step is recorded.

Tanks (monolithic coupling)
---------------------------
The tank loads are affine in the ship's acceleration and displacement at the new time level
(the tank model is linear; :mod:`slosh_cli.kernels.tank_set`):

    τ_T,n+1 = τ0 + M_a ν̇_{n+1} + M_x x_{n+1},   ν̇_{n+1} = A_ν x_{n+1} + B_ν (u_{n+1} + [0; w_n]),

with τ0 from the tanks' Newmark predictors. Substituting x_{n+1} = c + Q_τ τ_T gives one 6 × 6
linear system for τ_T with a CONSTANT matrix, inverted once:

    (I − M_a (A_ν Q_τ + M⁻¹) − M_x Q_τ) τ_T = τ0 + (M_a A_ν + M_x) c + M_a B_ν ũ,

after which the tanks are corrected with the new accelerations. No fixed-point iteration between
ship and liquid: it is the exact solution of the discrete coupled equations, stable whatever the
liquid / ship mass ratio (a naive ship ↔ tank iteration diverges once the liquid's added mass
exceeds the ship's, the added-mass instability; Causin, Gerbeau & Nobile 2005).

Wave-frequency column
---------------------
With ``wf=True`` a second column runs the purely linear model (η̇ = ν, no nonlinear input, no
held load, the tanks included) driven by the first-order wave loads alone: ν_WF, the velocity the
LF nonlinear terms exclude (docs/vessel.md), and the LF/WF split.
"""

from __future__ import annotations

import math
import time
from collections import deque
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from slosh_cli.kernels.direct_newmark import BETA
from slosh_cli.kernels.rows import RowStore
from slosh_cli.vessel.dynamics import MIRROR, linear_system, wf_hold
from slosh_cli.vessel.wave_loads import WaveLoadTable

METHODS = ("exponential", "trapezoidal")


def _compiled():
    """The compiled loop's module: numba (0.2–0.6 s to import) is loaded only by the runs that
    step a vessel, not by ``slosh check``, tank-only runs or ``slosh --help``."""
    from slosh_cli.kernels import compiled  # deferred for numba's import time (docstring)

    return compiled


#: calls of the compiled loop queued ahead of the outputs (:meth:`Kernel._march_compiled`)
AHEAD = 8
#: the compiled loop in a thread of its own, pipelined with the outputs (one core each); False:
#: both in the calling thread, one after the other — for processes that share the cores with
#: others (the workers of a local sweep: two threads each would oversubscribe them)
PIPELINE = True


class _Inline:
    """An executor that runs what it is given at once, in the calling thread."""

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def submit(self, fn, *args):
        done: Future = Future()
        done.set_result(fn(*args))
        return done


@dataclass(frozen=True)
class LinearStep:
    """Discretised linear part: x_{n+1} = Φ x_n + P u_n + Q u_{n+1} + H w_n (module docstring).

    ``A6`` (6 × n), ``B6`` (6 × 12): the rows of A, B giving ν̇ = A6 x + B6 u [m/s², rad/s²]."""

    Phi: np.ndarray
    P: np.ndarray
    Q: np.ndarray
    H: np.ndarray
    A: np.ndarray
    B: np.ndarray
    dt: float
    method: str

    @property
    def A6(self) -> np.ndarray:
        return self.A[6:12]

    @property
    def B6(self) -> np.ndarray:
        return self.B[6:12]


def discretise(A: np.ndarray, B: np.ndarray, dt: float, method: str = "exponential"):
    """(Φ, P, Q) with x₁ = Φ x₀ + P u₀ + Q u₁ for ẋ = A x + B u over one step ``dt`` [s].

    ``exponential``: u linear in time (first-order hold), Φ = e^{AΔt}, P = Γ₀ − Γ₁, Q = Γ₁ with
    Γ₀ = ∫₀^Δt e^{A(Δt−s)} ds B, Γ₁ = ∫₀^Δt e^{A(Δt−s)} (s/Δt) ds B — one matrix exponential of
    the augmented system [[AΔt, BΔt, 0], [0, 0, I], [0, 0, 0]] (Van Loan 1978; Franklin, Powell
    & Workman 1998 §6.3). ``trapezoidal``: (I − AΔt/2) x₁ = (I + AΔt/2) x₀ + Δt/2 B (u₀ + u₁)."""
    n, m = B.shape
    if method == "exponential":
        from scipy.linalg import expm

        aug = np.zeros((n + 2 * m, n + 2 * m))
        aug[:n, :n] = A * dt
        aug[:n, n : n + m] = B * dt
        aug[n : n + m, n + m :] = np.eye(m)
        E = expm(aug)
        G0, G1 = E[:n, n : n + m], E[:n, n + m :]
        return E[:n, :n], G0 - G1, G1
    if method == "trapezoidal":
        lhs = np.eye(n) - 0.5 * dt * A
        Phi = np.linalg.solve(lhs, np.eye(n) + 0.5 * dt * A)
        P = np.linalg.solve(lhs, 0.5 * dt * B)
        return Phi, P, P.copy()
    raise ValueError(f"method must be one of {METHODS}, not {method!r}")


def memory_solve(ls: LinearStep) -> tuple:
    """The trapezoidal step of a vessel with fluid-memory states solved in O(n) instead of Φ's
    O(n²) product (the compiled loop; the numpy loop keeps Φ, P, Q). With h = Δt/2,
    Φ = (I − hA)⁻¹(I + hA) = 2 (I − hA)⁻¹ − I and P = Q = (I − hA)⁻¹ hB, so

        x₁ = −x₀ + y,   (I − hA) y = r = 2 x₀ + hB (u₀ + u₁),

    and the memory states m (the N = n − 12 states after [η, ν]: pairs (z₁, z₂) of one pole and
    one input, :meth:`slosh_cli.vessel.memory.MemoryModel.state_space`) enter A as a 2 × 2
    block-diagonal A_mm, driven by ν alone (A_ms), loading ν̇ alone (A_sm; η̇ = J ν sees none),
    with no input (B_m = 0).
    Block elimination of the ship states s (12) with D = I − hA_mm, E = −hA_sm, F = −hA_ms,
    G = I − hA_ss:

        y_s = S⁻¹ (r_s − E D⁻¹ r_m),   S = G − E D⁻¹ F,   y_m = D⁻¹ r_m − D⁻¹ F y_s.

    Returns (on, S⁻¹ (12 × 12), K2 = 2 E D⁻¹ (12 × N), the 2 × 2 blocks of D⁻¹ (N/2 × 4, rows
    [d₁₁, d₁₂, d₂₁, d₂₂]), L = D⁻¹ F (N × 12), hB_s (12 × 12)); ``on`` False (and empty arrays)
    for the exponential step, a ship without memory states, or an A or B of another structure."""
    n = ls.A.shape[0]
    off = (False, np.zeros((12, 12)), np.zeros((12, 0)), np.zeros((0, 4)), np.zeros((0, 12)),
           np.zeros((12, 12)))  # fmt: skip
    N = n - 12
    if (ls.method != "trapezoidal" or N <= 0 or N % 2 or np.any(ls.B[12:] != 0.0)
            or np.any(ls.A[:6, 12:] != 0.0)):  # fmt: skip
        return off
    h = 0.5 * ls.dt
    A = ls.A
    Amm = A[12:, 12:]
    blocks = np.stack([Amm[0::2, 0::2].diagonal(), Amm[0::2, 1::2].diagonal(),
                       Amm[1::2, 0::2].diagonal(), Amm[1::2, 1::2].diagonal()], axis=1)  # fmt: skip
    mask = np.zeros((N, N), bool)
    k = np.arange(0, N, 2)
    for a in (0, 1):
        for b in (0, 1):
            mask[k + a, k + b] = True
    if np.any(Amm[~mask] != 0.0):
        return off
    d = np.zeros_like(blocks)  # (I − h A_mm)⁻¹ block by block
    a11, a12, a21, a22 = 1.0 - h * blocks[:, 0], -h * blocks[:, 1], -h * blocks[:, 2], \
        1.0 - h * blocks[:, 3]  # fmt: skip
    det = a11 * a22 - a12 * a21
    d[:, 0], d[:, 1], d[:, 2], d[:, 3] = a22 / det, -a12 / det, -a21 / det, a11 / det
    Dinv = np.zeros((N, N))
    Dinv[k, k], Dinv[k, k + 1], Dinv[k + 1, k], Dinv[k + 1, k + 1] = d.T
    E, F = -h * A[:12, 12:], -h * A[12:, :12]
    G = np.eye(12) - h * A[:12, :12]
    ED = E @ Dinv
    S = G - ED @ F
    return (True, np.linalg.inv(S), 2.0 * ED, d, Dinv @ F, h * ls.B[:12])


def memory_deferred(ls: LinearStep, ms: tuple, M_a=None, M_x=None) -> tuple:
    """The memory states of :func:`memory_solve` made once per step, after the ship's (the
    compiled loop): with z = 2 D⁻¹ x_m − x_m (known at the step start) and the ship's
    y_s = x_s' + x_s,

        x_m' = z − L y_s,   A_sm x_m' = A_sm z − (A_sm L) y_s,

    so that the sums of the step (the tank closure, the nonlinear iteration, the thrust, the
    accelerations) run over the 12 ship states and see the memory states through the six
    values A_sm x_m alone (the memory states respond to every input through y_s: B_m = 0).
    ``M_a``, ``M_x``: the tank closure's load sensitivities (None: no tanks; its weight of
    A_sm x_m is M_a, as L_c = M_a A₆ + M_x with M_x zero on the memory states).

    Each pole is driven by one velocity, so each row of L has one entry; the rows come in runs
    driven by the same ship state (the states of one input DOF:
    :meth:`slosh_cli.vessel.memory.MemoryModel.state_space`), and the loop makes a run as one
    contiguous vector sweep x_m' = z − l y_k.

    Returns (on, A_sm L (6 × 12), L by runs — the runs' first rows ptr (R + 1,), the ship state
    of each run col (R,), the entry of each row val (N,) —, M_a (6 × 6)); ``on`` False (and
    empty arrays) where :func:`memory_solve` does not apply, a row of L has other than one
    entry, or the tanks' M_x has memory columns."""
    z = np.zeros((6, 6))
    on = bool(ms[0]) and (M_x is None or not np.any(np.asarray(M_x)[:, 12:] != 0.0))
    L = ms[4]
    nz = L != 0.0
    if not on or not np.all(nz.sum(axis=1) == 1):
        return (False, np.zeros((6, 12)), np.zeros(1, np.int64), np.zeros(0, np.int64),
                np.zeros(0), z)  # fmt: skip
    col = np.argmax(nz, axis=1)
    first = np.flatnonzero(np.r_[True, col[1:] != col[:-1]])
    ptr = np.append(first, col.size).astype(np.int64)
    A_sm = ls.A[6:12, 12:]
    Ma = np.ascontiguousarray(M_a, dtype=float) if M_a is not None else z
    val = np.ascontiguousarray(L[np.arange(col.size), col])
    return True, A_sm @ L, ptr, col[first].astype(np.int64), val, Ma


def linear_step(p, dt: float, method: str = "exponential") -> LinearStep:
    """:class:`LinearStep` of the vessel parameters ``p`` (:class:`VesselParams`)."""

    A, B = linear_system(p)
    Phi, P, Q = discretise(A, B, dt, method)
    return LinearStep(Phi, P, Q, (P + Q)[:, 6:12], A, B, float(dt), method)


def _memory_inputs(ls: LinearStep, tanks) -> tuple:
    """The ``ms_*`` fields of the compiled loop's VesselStep: :func:`memory_solve` and
    :func:`memory_deferred` (``tanks``: a closure that feeds back, or None); both off when the
    second does not apply."""
    ms = memory_solve(ls)
    on, *rest = memory_deferred(ls, ms, *((tanks.M_a, tanks.M_x) if tanks is not None else ()))
    return (on, *ms[1:], *rest)


class NoTanks:
    """The closure of a ship without coupled tanks: no load, nothing to advance."""

    feedback = False

    def prepare(self, ls: LinearStep) -> None:
        """Set the (zero) load sensitivities for the state size of ``ls``."""
        self.M_a = self.M_a0 = np.zeros((6, 6))
        self.M_x = self.M_x0 = np.zeros((6, ls.A.shape[0]))

    def start(self, ncol: int) -> None:
        """Nothing to start."""

    def begin(self, x, nu_dot) -> None:
        """Nothing to make consistent."""

    def initial_load(self, col: int) -> np.ndarray:
        return np.zeros(6)

    def predict(self, col: int) -> np.ndarray:
        return np.zeros(6)

    def correct(self, col: int, nu_dot: np.ndarray, x: np.ndarray) -> None:
        """Nothing to correct."""

    def record(self, i: int) -> None:
        """Nothing to record."""


@dataclass(frozen=True)
class StepLoads:
    """The loads of a march on the step grid t0 + k Δt, k = 0 … n_steps: ``tau`` (n_steps + 1, 6)
    the state-independent loads [N, N m] (first-order hold), ``tau_wf`` (n_steps + 1, 6) the
    loads of the WF column (first-order waves), ``env`` (n_steps + 1, 4) current and wind speed
    [m/s] and direction [rad]; ``waves(k, eta_lf) -> (τ1 (6,), τ2 (6,))``: wave loads at step k
    evaluated at the LF pose η_LF [m, rad, NED] (heading-following loads, a
    :class:`~slosh_cli.vessel.wave_loads.WaveLoadTable`; the pose is extrapolated linearly from
    the two previous steps), added to the total column (τ1 + τ2) and to the WF column (τ1). All
    body axes about CO; None: absent."""

    tau: np.ndarray | None = None
    tau_wf: np.ndarray | None = None
    env: np.ndarray | None = None
    waves: Callable | None = None


@dataclass
class MarchResult:
    """Histories at the output rows of :meth:`Kernel.march` (SI): ``t`` (N,) s; ``x`` (N, 12)
    [η NED, ν body]; ``xdot`` (N, 12) = [η̇, ν̇] from the model at the stored state (ν̇ with the
    tanks' load and the load held over the step that ends there); ``x_wf`` (N, 12) the WF column
    or None; ``tau_tanks`` (N, 6) the tank loads on the ship [N, N m], body axes about CO;
    ``tau_waves`` (N, 12) the first-order and drift wave loads when evaluated per step (else
    None); ``iterations`` (N,) nonlinear iterations of the step ending at each row; ``stats``:
    iteration totals over all steps. A streamed march (``stream=True``) keeps ``t`` and
    ``stats`` only: its rows went to ``on_block`` (:meth:`Kernel.rows`), the others are None."""

    t: np.ndarray
    x: np.ndarray | None
    xdot: np.ndarray | None
    x_wf: np.ndarray | None
    tau_tanks: np.ndarray | None
    tau_waves: np.ndarray | None
    iterations: np.ndarray | None
    stats: dict


class Kernel:
    """One time-stepping kernel for the vessel (module docstring).

    ``p``: :class:`~slosh_cli.vessel.dynamics.VesselParams`; ``dt`` [s]; ``method``:
    "exponential" or "trapezoidal"; ``tanks``: a closure (:class:`NoTanks`, or
    :class:`slosh_cli.kernels.tank_set.TankSet`); ``rtol``: relative tolerance of the
    nonlinear iteration; ``max_iter``: its bound (a step that does not converge is counted in
    ``stats["unconverged"]``)."""

    def __init__(self, p, dt: float, method: str = "exponential", tanks=None,
                 rtol: float = 1e-5, max_iter: int = 20):  # fmt: skip

        self.p = p
        self.dt = float(dt)
        self.ls = ls = linear_step(p, dt, method)
        self.wf_hold = np.ascontiguousarray(wf_hold(p))  # the WF run's hold (6 × 12)
        self.tanks = tanks if tanks is not None else NoTanks()
        self.tanks.prepare(ls)
        self.g = _compiled().nonlinear_function(p)
        self.rtol, self.max_iter = float(rtol), int(max_iter)
        n = ls.A.shape[0]
        self.n = n
        T = self.tanks
        Q_tau = ls.Q[:, 6:12]
        Minv = ls.B[6:12, 6:12]
        A6, B6 = ls.A6, ls.B6
        if T.feedback:
            Kmat = np.eye(6) - T.M_a @ (A6 @ Q_tau + Minv) - T.M_x @ Q_tau
            self.Kc = np.linalg.inv(Kmat)
            self.Lc = T.M_a @ A6 + T.M_x  # on c (6 × n)
            self.Lu = T.M_a @ B6  # on ũ (6 × 12)
            self.Lw = T.M_a @ Minv  # on w (6 × 6)
            K0 = np.eye(6) - T.M_a0 @ Minv
            self.K0 = np.linalg.inv(K0)
        else:
            self.Kc = None
        # sensitivity of x_{n+1} and τ_T to the input ũ (nonlinear correction)
        if self.Kc is not None:
            self.Tg = self.Kc @ (self.Lc @ ls.Q + self.Lu)
            self.Xg = ls.Q + Q_tau @ self.Tg
        else:
            self.Tg = np.zeros((6, 12))
            self.Xg = ls.Q.copy()

    # ------------------------------------------------------------------ compiled loop
    def compilable(self, controller=None, waves=None) -> bool:
        """Whether the compiled loop applies: numba importable, no controller or a DP loop the
        compiled step can run (:meth:`slosh_cli.kernels.closed_loop.DPControl.compiled_inputs`:
        after its first control, without a set-point schedule), modal tanks only, per-step
        waves (if any) from a WaveLoadTable."""

        if not _compiled().AVAILABLE:
            return False
        if controller is not None and (not hasattr(controller, "compiled_inputs")
                                       or controller.compiled_inputs() is None):  # fmt: skip
            return False
        if waves is not None and not isinstance(waves, WaveLoadTable):
            return False
        T = self.tanks
        if isinstance(T, NoTanks):
            return True
        return bool(getattr(T, "all_modal", False)) and not getattr(T, "keep_states", False)

    def _march_compiled(self, st, n_steps, ncol, loads, output_every, progress, on_block, block,
                        controller=None):  # fmt: skip
        """The step loop of :meth:`march` by
        :func:`slosh_cli.kernels.compiled.march_steps`, in
        blocks of output rows (``on_block`` between them); states in ``st`` (arrays); the DP
        loop of ``controller`` (a :class:`slosh_cli.kernels.closed_loop.DPControl`) compiled
        too (its saturated allocations by the compiled linear program of
        :mod:`slosh_cli.kernels.alloc_lp`; by the reference's here when the loop pauses for
        one)."""

        cm = _compiled()
        ls, T = self.ls, self.tanks
        store = self._store
        n_out = store.n_out
        tabs, wv = _compiled_step_inputs(n_steps, ncol, loads)
        has_tanks = not isinstance(T, NoTanks)
        pk = T.pack(ncol) if has_tanks else None
        if pk is None:
            pk = _no_tanks(ncol, self.n)
        fe = int(getattr(T, "field_every", 1))
        ntank = pk["Tb"].shape[0]
        npr = pk["PRe"].shape[0]
        fb = bool(T.feedback)
        dt = self.dt
        # Φ and Q contiguous (of the exponential step they are views of one matrix exponential):
        # one layout, one compiled march_steps (each layout is a compilation of its own, ≈ 50 s)
        c = np.ascontiguousarray
        vstep = cm.VesselStep(
            dt, output_every, ncol, c(ls.Phi), ls.P, c(ls.Q), ls.A[:12], ls.B[:12], self.Xg,
            self.Tg, fb,
            self.Kc if fb else np.zeros((6, 6)), self.Lc if fb else np.zeros((6, self.n)),
            self.Lu if fb else np.zeros((6, 12)), cm.pack_nonlinear(self.p), self.rtol,
            self.max_iter, *_memory_inputs(ls, T if fb else None),
            bool(np.any(self.wf_hold != 0.0)), self.wf_hold,
        )  # fmt: skip
        vstate = cm.VesselState(st["x"], st["u_n"], st["tT"], st["g_n"], st["g_m"], st["lf_n"],
                                st["lf_m"], st["tw"])  # fmt: skip
        loads = cm.LoadTables(*tabs)
        wtable = cm.WaveTable(*wv)
        modes = cm.TankModes(*(pk[k] for k in _PACKED), BETA * dt * dt, (0.5 - BETA) * dt * dt,
                             fe, bool(np.any(pk["two_zw"] != 0.0)))  # fmt: skip
        tstate = cm.TankState(pk["eta"], pk["v"], pk["a"], pk["qc_last"])
        dpp, dps, dst, REC = self._dp_inputs(controller, n_out)
        stats = np.zeros(5, dtype=np.int64)
        Mtot = pk["lam"].size
        C = pk["comp_off"].size
        last = 0
        m = 0
        cur = 0  # the last output row written (row 0 by march)
        # one call: about 1 % of the run, and never more than `block` output rows
        rows = max(1, min(block, n_steps // (100 * output_every)))

        cpu = {"march": 0.0, "outputs": 0.0}  # CPU time of each thread [s]

        def march_call(*args):
            t0 = time.thread_time()
            cm.march_steps(*args)
            cpu["march"] += time.thread_time() - t0

        def emit(done):
            """The outputs of a finished call (main thread, while the next call marches)."""
            nonlocal last
            t0 = time.thread_time()
            m_done, rb0, rb1, buffers = done
            if has_tanks:
                TLb, PRb, frows, FE, FQ, nfield = buffers
                nf = int(nfield[0])
                T.put_block(rb0, TLb, PRb, frows[:nf], FE[:nf], FQ[:nf])
            if on_block is not None and (rb1 - last >= block or m_done == n_steps):
                last = self._hand_over(on_block, last, rb1, block)
            if progress is not None:
                progress(m_done / n_steps)
            cpu["outputs"] += time.thread_time() - t0

        # The compiled loop releases the GIL: calls k + 1 … k + AHEAD march on one core (in order:
        # one worker) while the outputs of call k (tank projections, HDF5) are made on the other,
        # so that an output block longer than one call does not stop the march. The calls touch
        # different rows; the states are the march's alone.
        inflight: deque = deque()
        executor = (ThreadPoolExecutor(max_workers=1, thread_name_prefix="slosh-march")
                    if PIPELINE else _Inline())  # fmt: skip
        with executor as pool:
            try:
                while m < n_steps or inflight:
                    while m < n_steps and len(inflight) < AHEAD:
                        r_end = min(n_out - 1, cur + rows)
                        m_end = n_steps if r_end == n_out - 1 else r_end * output_every
                        rb0, rb1 = cur + 1, r_end + 1
                        nrow = rb1 - rb0
                        TLb = np.zeros((nrow, ntank, 6))
                        PRb = np.zeros((nrow, npr))
                        nfb = nrow // fe + 2
                        frows = np.zeros(nfb, np.int64)
                        FE = np.zeros((nfb, Mtot))
                        FQ = np.zeros((nfb, C, 6))
                        nfield = np.zeros(1, np.int64)
                        va = store.arrays(rb0, rb1)
                        rows_out = cm.OutputRows(rb0, va["x"], va["xdot"], va["x_wf"],
                                                 va["tau_tanks"], va["tau_waves"],
                                                 va["iterations"], TLb, PRb, frows, FE, FQ,
                                                 nfield, stats, REC[rb0:rb1])  # fmt: skip
                        args = (m_end, vstep, vstate, loads, wtable, modes, tstate, rows_out, dpp,
                                dps)  # fmt: skip
                        job = pool.submit(march_call, m, *args)
                        inflight.append((job, m_end, rb0, rb1, (TLb, PRb, frows, FE, FQ, nfield),
                                         (m, *args)))  # fmt: skip
                        m, cur = m_end, r_end
                    job, m_done, rb0, rb1, buffers, call = inflight.popleft()
                    job.result()
                    if stats[4]:  # paused for an allocation by linear program (DP)
                        for later in inflight:  # they returned at once (stats[4] is set)
                            later[0].result()
                        while stats[4]:  # the allocation here, then the rest of the call
                            controller.allocate_paused(dst)
                            m_p = int(stats[4])
                            stats[4] = 0
                            pool.submit(march_call, m_p, *call[1:]).result()
                        # the later calls again, in order
                        inflight = deque((pool.submit(march_call, *j[5]), *j[1:]) for j in inflight)
                    # the loop's own test (fastmath) may not see it, or see it late: a later
                    # call, already under way, may have set the stop at its own first step. The
                    # rows of this call (the calls are taken in order) decide: the first row not
                    # finite, its step to the row — the same stop whatever the timing.
                    ok = np.isfinite(call[8].X).all(axis=1)
                    if not ok.all():
                        first = (rb0 + int(np.argmin(ok))) * output_every
                        stats[3] = first if not stats[3] else min(int(stats[3]), first)
                    if stats[3]:  # diverged: the rows after the last finite one are not numbers
                        bad = int(stats[3]) // output_every + (
                            1 if int(stats[3]) % output_every else 0
                        )
                        # the calls under way first (they return at the next step: stats[3] is
                        # set), then the rows past the stop: a call still running would write
                        # its rows (the WF column's are finite) over the NaN
                        for later in inflight:
                            later[0].result()
                        inflight.clear()
                        store.stop_at(bad)
                        m = m_done = n_steps
                        rb1 = n_out
                    emit((m_done, rb0, rb1, buffers))
            finally:
                for job, *_ in inflight:  # the march is never left running behind an exception
                    job.cancel()
        if on_block is not None and last < n_out:
            self._hand_over(on_block, last, n_out, block)
        if has_tanks:
            T.unpack(pk)
        if dst is not None:
            controller.take_compiled(dst)
        tot = int(stats[0])
        self._stats = {"iterations_total": tot, "iterations_max": int(stats[1]),
                       "iterations_mean": tot / max(n_steps, 1),
                       "unconverged_steps": int(stats[2]),
                       "non_finite_step": int(stats[3]),
                       "march_thread_cpu_s": cpu["march"],
                       "output_thread_cpu_s": cpu["outputs"]}  # fmt: skip

    def _dp_inputs(self, controller, n_out):
        """(DPParams, DPState, the state's arrays, the DP history rows) of the compiled loop for
        ``controller`` (None: DP off — arrays of the same types, ``on`` False)."""
        fb = self.tanks.feedback
        return _compiled().dp_arrays(controller, n_out, self.dt, self.ls.H,
                                     self.Lw if fb else np.zeros((6, 6)))  # fmt: skip

    # ------------------------------------------------------------------ march
    def march(
        self,
        x0,
        n_steps: int,
        *,
        loads: StepLoads | None = None,
        controller=None,
        output_every: int = 1,
        progress: Callable[[float], None] | None = None,
        t0: float = 0.0,
        wf: bool | None = None,
        on_block: Callable | None = None,
        block: int = 2048,
        compiled: bool | None = None,
        stream: bool = False,
    ) -> MarchResult:
        """Integrate from the state ``x0`` (n,) over ``n_steps`` steps under ``loads``
        (:class:`StepLoads`; None: no load). ``controller`` (DP): ``control(t, y, nu3, i)``
        returns the load (6,) held over the step from t and records its row i ≥ 0; its
        ``load_now`` (the thrust at t) enters the recorded ν̇; ``advance(y)`` after the step.
        ``wf``: run the WF column (default: when ``tau_wf`` or ``waves`` is given).
        ``on_block(i0, i1)`` is called when output rows i0 … i1 − 1 are complete (at least
        ``block`` rows, and at the end): tanks stream their outputs from there.
        ``progress(fraction)`` every 1 % of the steps (it may raise to abort the run).
        ``compiled``: the numba step loop of :mod:`slosh_cli.kernels.compiled` (default:
        when it applies — no controller or a DP loop without a set-point schedule, modal tanks
        only, per-step waves from a
        :class:`~slosh_cli.vessel.wave_loads.WaveLoadTable`); False: this module's numpy loop,
        the reference. ``stream``: the output rows are held only until ``on_block`` has taken
        them (:meth:`rows`; :mod:`slosh_cli.kernels.rows`): the march holds a few blocks of
        rows whatever its length, and its result has no histories but ``t``."""
        loads = loads if loads is not None else StepLoads()
        tau, tau_wf, env, waves = loads.tau, loads.tau_wf, loads.env, loads.waves
        if wf is None:
            wf = tau_wf is not None or waves is not None
        ncol = 2 if wf else 1
        n_out = n_steps // output_every + 1
        if stream and on_block is None:
            raise ValueError("a streamed march needs on_block: its rows are kept nowhere else")
        #: the output rows while marching (``on_block`` reads the finished rows: :meth:`rows`)
        self._store = store = RowStore(t0, self.dt * output_every, n_out, wf, waves is not None,
                                       stream)  # fmt: skip
        #: the full output arrays (None when streamed)
        self.live = live = store.live
        self._block = block
        st = self._start(x0, ncol, tau, tau_wf, env, waves)
        loop = _Loop(self, st, ncol, tau, tau_wf, env, waves, controller, t0)
        if controller is not None:
            loop.y, loop.w = loop.control(t0, 0)
        loop.record(0, 0)
        if compiled is None:
            compiled = self.compilable(controller, waves)
        elif compiled and not self.compilable(controller, waves):
            raise ValueError("the compiled loop does not apply to this march (Kernel.compilable)")
        if compiled:
            self._march_compiled(st, n_steps, ncol, loads, output_every, progress, on_block,
                                 block, controller)  # fmt: skip
            stats = self._stats
        else:
            stats = loop.run(n_steps, output_every, progress, on_block, block)
        stats["rtol"] = self.rtol
        if live is None:
            return MarchResult(store.times(np.arange(n_out)), None, None, None, None, None, None,
                               stats)  # fmt: skip
        return MarchResult(live["t"], live["x"], live["xdot"], live["x_wf"], live["tau_tanks"],
                           live["tau_waves"], live["iterations"], stats)  # fmt: skip

    def rows(self, i0: int, i1: int) -> dict:
        """The output rows ``i0`` … ``i1`` − 1 of the march (from ``on_block``): ``t`` [s],
        ``x``, ``xdot``, ``x_wf`` (or None), ``tau_tanks``, ``tau_waves`` (or None),
        ``iterations`` (:class:`MarchResult`)."""
        return self._store.rows(i0, i1)

    def times(self, idx) -> np.ndarray:
        """The times [s] of the output rows ``idx`` of the march."""
        return self._store.times(idx)

    def _hand_over(self, on_block, last: int, end: int, block: int) -> int:
        """``on_block`` for the rows ``last`` … ``end`` − 1, then the blocks taken dropped; a
        streamed march past a stop hands the rows no step wrote (NaN) over in blocks of
        ``block`` rows. Returns ``end``."""
        store = self._store
        if store.live is not None:
            on_block(last, end)
            return end
        cut = min(end, max(store.end, last + 1))
        while last < end:
            on_block(last, cut)
            store.release(cut)
            last, cut = cut, min(end, cut + max(1, block))
        return end

    def _start(self, x0, ncol, tau, tau_wf, env, waves) -> dict:
        """The state at t0: x (n × ncol), the known input u_0 with the nonlinear part g_0 and the
        tanks' consistent loads at t0 (the instantaneous relation, no Newmark), g at t_{−1} (=
        g_0: the extrapolation starts flat), the per-step wave loads and the LF pose."""
        ls, T, g = self.ls, self.tanks, self.g
        wf = ncol > 1
        A6, B6 = ls.A6, ls.B6
        x = np.zeros((self.n, ncol))
        x[:, 0] = x0
        e0 = env[0].tolist() if env is not None else [0.0] * 4
        g_n = np.array(g(x[:12, 0].tolist(), *e0, [0.0] * 6))
        g_m = g_n.copy()  # g at t_{n−1}: linear extrapolation of the nonlinear input
        tw = np.zeros((6, ncol))  # per-step wave loads at t_n (total τ1 + τ2; WF τ1)
        lf_n = lf_pose(x, wf)
        lf_m = lf_n.copy()
        if waves is not None:
            tw = _wave_columns(waves(0, lf_n), ncol)
        u_n = np.zeros((12, ncol))
        u_n[:, 0] = g_n
        if tau is not None:
            u_n[6:, 0] += tau[0]
        if wf and tau_wf is not None:
            u_n[6:, 1] += tau_wf[0]
        u_n[6:] += tw
        if wf:
            u_n[6:, 1] -= self.wf_hold @ x[:12, 1]
        tT = np.zeros((6, ncol))
        T.start(ncol)
        if T.feedback:
            for c in range(ncol):
                rhs0 = T.initial_load(c) + T.M_a0 @ (A6 @ x[:, c] + B6 @ u_n[:, c])
                tT[:, c] = self.K0 @ (rhs0 + T.M_x0 @ x[:, c])
        u_n[6:] += tT
        T.begin(x, A6 @ x + B6 @ u_n)
        return {"x": x, "u_n": u_n, "tT": tT, "g_n": g_n, "g_m": g_m, "tw": tw, "lf_n": lf_n,
                "lf_m": lf_m}  # fmt: skip


class _Loop:
    """The numpy step loop of :meth:`Kernel.march` (the reference of the compiled loop): the
    state of the march, one step (:meth:`step`), the output rows (:meth:`record`) and the
    controller's calls (:meth:`control`)."""

    def __init__(self, kernel: Kernel, st: dict, ncol, tau, tau_wf, env, waves, controller, t0):
        self.k, self.ncol, self.t0 = kernel, ncol, t0
        self.tau, self.tau_wf, self.env, self.waves = tau, tau_wf, env, waves
        self.controller = controller
        self.x, self.u_n, self.tT = st["x"], st["u_n"], st["tT"]
        self.g_n, self.g_m, self.tw = st["g_n"], st["g_m"], st["tw"]
        self.lf_n, self.lf_m = st["lf_n"], st["lf_m"]
        self.w = np.zeros(6)  # load held over the coming step (DP)
        self.y = None
        self.tot_it = self.max_it = self.unconv = 0

    def control(self, t, i):
        xl = self.x[:12, 0].tolist()
        yy = [xl[0], xl[1], xl[5]]
        load = self.controller.control(t, yy, [xl[6], xl[7], xl[11]], i)
        return yy, np.asarray(load, float)

    def record(self, i, k_iter):
        """Output row ``i``: the state, ẋ from the model at the stored state (with the thrust at
        that instant), the WF column, the tanks' load, the wave loads, the iterations."""
        ls, wf = self.k.ls, self.ncol > 1
        live, j = self.k._store.at(i, 1 if i == 0 else self.k._block)
        live["x"][j] = self.x[:12, 0]
        un = self.u_n[:, 0].copy()
        if self.controller is not None:
            un[6:] += self.controller.load_now
        live["xdot"][j] = ls.A[:12] @ self.x[:, 0] + ls.B[:12] @ un
        if wf:
            live["x_wf"][j] = self.x[:12, 1]
        live["tau_tanks"][j] = self.tT[:, 0]
        TWV = live["tau_waves"]
        if TWV is not None and self.waves is not None:
            TWV[j, :6] = self.tw[:, 1] if wf else self.tw[:, 0]
            TWV[j, 6:] = self.tw[:, 0] - TWV[j, :6]
        live["iterations"][j] = k_iter
        self.k.tanks.record(i)

    def run(self, n_steps, output_every, progress, on_block, block) -> dict:
        """Steps 0 … n_steps − 1 with their output rows; the iteration statistics."""
        last = 0
        tick = max(1, n_steps // 100)
        n_out = self.k._store.n_out
        for m in range(n_steps):
            k_iter = self.step(m)
            out = (m + 1) % output_every == 0
            i = (m + 1) // output_every if out else -1
            if self.controller is not None:
                self.controller.advance(self.y)
                self.y, self.w = self.control(self.t0 + (m + 1) * self.k.dt, i)
            if out:
                self.record(i, k_iter)
                if on_block is not None and (i + 1 - last >= block or m + 1 == n_steps):
                    last = self.k._hand_over(on_block, last, i + 1, block)
            if progress is not None and m % tick == 0:
                progress(m / n_steps)
        if on_block is not None and last < n_out:
            self.k._hand_over(on_block, last, n_out, block)
        if progress is not None:
            progress(1.0)
        return {"iterations_total": int(self.tot_it), "iterations_max": int(self.max_it),
                "iterations_mean": self.tot_it / max(n_steps, 1),
                "unconverged_steps": int(self.unconv)}  # fmt: skip

    def step(self, m) -> int:
        """Step m → m + 1 (docstring of :mod:`slosh_cli.kernels.step`); returns its nonlinear
        iterations."""
        k, ncol, T = self.k, self.ncol, self.k.tanks
        ls, wf, fb = k.ls, ncol > 1, T.feedback
        Q_tau, A6, B6, Minv = ls.Q[:, 6:12], ls.A6, ls.B6, ls.B[6:12, 6:12]
        # ---- known input at t_{n+1}: tables, per-step waves, predicted nonlinear part
        ut = np.zeros((12, ncol))
        if self.tau is not None:
            ut[6:, 0] = self.tau[m + 1]
        if wf and self.tau_wf is not None:
            ut[6:, 1] = self.tau_wf[m + 1]
        if self.waves is not None:
            tw1 = _wave_columns(self.waves(m + 1, 2.0 * self.lf_n - self.lf_m), ncol)
            ut[6:] += tw1
        if wf:  # the WF run's hold on its state at t_n (zero with constant coefficients)
            ut[6:, 1] -= k.wf_hold @ self.x[:12, 1]
        g_pred = 2.0 * self.g_n - self.g_m
        ut[:, 0] += g_pred
        # ---- linear predictor and the monolithic tank closure
        c_ = ls.Phi @ self.x + ls.P @ self.u_n + ls.Q @ ut
        wc = np.zeros((6, ncol))
        if self.controller is not None:
            c_[:, 0] += ls.H @ self.w
            wc[:, 0] = self.w
        tau_T = np.zeros((6, ncol))
        for c in range(ncol):
            tau0 = T.predict(c)
            if fb:
                tau_T[:, c] = k.Kc @ (tau0 + k.Lc @ c_[:, c] + k.Lu @ ut[:, c] + k.Lw @ wc[:, c])
        xn = c_ + Q_tau @ tau_T if fb else c_
        # ---- nonlinear iteration (total column), the closure kept exact
        e1 = self.env[m + 1].tolist() if self.env is not None else [0.0] * 4
        g_used = g_pred
        k_iter = 0
        while True:
            wfv = xn[6:12, 1].tolist() if wf else [0.0] * 6
            g_new = np.array(k.g(xn[:12, 0].tolist(), *e1, wfv))
            k_iter += 1
            d = g_new - g_used
            dx = k.Xg @ d
            xn[:, 0] += dx
            tau_T[:, 0] += k.Tg @ d
            g_used = g_new
            err = float(np.max(np.abs(dx[:12])))
            if err <= k.rtol * float(np.max(np.abs(xn[:12, 0]))) or err == 0.0:
                break
            if k_iter >= k.max_iter:
                self.unconv += 1
                break
        self.tot_it += k_iter
        self.max_it = max(self.max_it, k_iter)
        ut[:, 0] += g_used - g_pred
        ut[6:] += tau_T
        # ---- tanks: corrected with the new accelerations
        nd = A6 @ xn + B6 @ ut + Minv @ wc
        for c in range(ncol):
            T.correct(c, nd[:, c], xn[:, c])
        # ---- advance
        self.x, self.u_n, self.tT = xn, ut, tau_T
        self.g_m, self.g_n = self.g_n, g_used
        if self.waves is not None:
            self.tw = tw1
            self.lf_m, self.lf_n = self.lf_n, lf_pose(xn, wf)
        return k_iter


#: the arrays of a packed tank set (:meth:`slosh_cli.kernels.tank_set.TankSet.pack`) in the
#: order of :data:`slosh_cli.kernels.compiled.TankModes` (its Newmark weights, field stride and
#: ``damped`` follow)
_PACKED = ("comp_off", "comp_nm", "comp_tank", "comp_S", "comp_cls", "cls_off", "cls_n", "cls_g",
           "cls_ng", "cls_w", "cls_nw", "lam", "two_zw", "Dd", "W0t", "W1t", "Gq", "Sa", "Sx",
           "Tb", "MqA", "MqX", "PRe", "PRq")  # fmt: skip


def _no_tanks(ncol: int, n: int) -> dict:
    """The packed form of no tanks (empty arrays of the compiled loop's shapes)."""
    z = np.zeros(0)
    return {"comp_off": np.zeros(0, np.int64), "comp_nm": np.zeros(0, np.int64),
            "comp_tank": np.zeros(0, np.int64), "comp_S": np.zeros((0, 6, 6)),
            "comp_cls": np.zeros(1, np.int64), "cls_off": np.zeros(0, np.int64),
            "cls_n": np.zeros(0, np.int64), "cls_g": np.zeros((0, 2), np.int64),
            "cls_ng": np.zeros(0, np.int64), "cls_w": np.zeros((0, 2), np.int64),
            "cls_nw": np.zeros(0, np.int64), "lam": z, "two_zw": z, "Dd": z,
            "W0t": np.zeros((6, 0)), "W1t": np.zeros((6, 0)), "Gq": np.zeros((6, 0)),
            "Sa": np.zeros((0, 6, 6)), "Sx": np.zeros((0, 6, n)), "Tb": np.zeros((0, 6, 6)),
            "MqA": np.zeros((0, 6, 6)), "MqX": np.zeros((0, 6, n)), "PRe": np.zeros((0, 0)),
            "PRq": np.zeros((0, 0, 6)), "eta": np.zeros((ncol, 0)), "v": np.zeros((ncol, 0)),
            "a": np.zeros((ncol, 0)), "qc_last": np.zeros((0, 6, ncol))}  # fmt: skip


def _compiled_step_inputs(n_steps, ncol, loads: StepLoads):
    """Arrays of the compiled loop: tables (empty when absent) and the wave table's arrays."""
    tau, tau_wf, env, waves = loads.tau, loads.tau_wf, loads.env, loads.waves
    z6, z4 = np.zeros((0, 6)), np.zeros((0, 4))
    tabs = (np.ascontiguousarray(tau) if tau is not None else z6,
            np.ascontiguousarray(tau_wf) if (ncol > 1 and tau_wf is not None) else z6,
            np.ascontiguousarray(env) if env is not None else z4)  # fmt: skip
    if waves is None:
        z = np.zeros(0)
        wv = (False, z, np.zeros(1, np.int64), z, z, z, z, z, z, np.zeros(2),
              np.zeros((2, 6, 0)), np.zeros((2, 6, 0)), np.zeros((2, 6, 0)), np.zeros(0, np.int64),
              np.ones(6), np.zeros(n_steps + 1))  # fmt: skip
    else:
        wv = (True, *_compiled().wave_inputs(waves), MIRROR.copy(), waves.ramp)
    return tabs, wv


def lf_pose(x: np.ndarray, wf: bool) -> np.ndarray:
    """The low-frequency pose η_LF = η − η_WF [m, rad, NED] of the state columns ``x`` (n ×
    ncol; column 1 the WF run, whose surge/sway are in heading-fixed axes and are turned to NED
    with the heading ψ, as in :func:`slosh_cli.kernels.vessel.split_lf_wf`)."""
    eta = x[:6, 0].copy()
    if not wf:
        return eta
    ew = x[:6, 1]
    c, s = math.cos(eta[5]), math.sin(eta[5])
    eta[0] -= c * ew[0] - s * ew[1]
    eta[1] -= s * ew[0] + c * ew[1]
    eta[2:] -= ew[2:]
    return eta


def _wave_columns(loads, ncol: int) -> np.ndarray:
    """(6, ncol) columns of per-step wave loads (τ1, τ2): total τ1 + τ2, WF τ1."""
    w1, w2 = loads
    out = np.empty((6, ncol))
    out[:, 0] = np.asarray(w1) + np.asarray(w2)
    if ncol > 1:
        out[:, 1] = w1
    return out
