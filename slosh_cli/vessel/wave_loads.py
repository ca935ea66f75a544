"""First-order and drift wave loads that follow the ship: evaluated every step at the current
(low-frequency) heading and position (docs/vessel.md "Wave loads that follow the ship").

A ship without DP turns under the mean drift yaw moment and drifts; its wave loads then belong
to another heading than the initial one. For each realised component j (frequency ω_j, earth
direction β_j, amplitude a_j, phase φ_j, wave number k_j) the excitation F(ω_j, β) and drift
D(ω_j, β) coefficients of the database are tabulated ONCE on the database's headings [0, π];
a relative heading β in (−π, 0) takes the port–starboard mirror F(−β) = S F(β) (the same linear
interpolation in heading as :func:`slosh_cli.vessel.dynamics.excitation_transfer`),
so that a step costs a table look-up and a sum over components:

    c_j = a_j exp(i(ω_j t + φ_j − k_j (x cos β_j + y sin β_j))),   β_rel,j = β_j − ψ,
    τ_wave1 = Re Σ_j F_j(β_rel,j) c_j,
    τ_wave2 = Re(P̃ Q̃*),  P̃ = Σ √|D_j| c_j,  Q̃ = Σ sgn(D_j) √|D_j| c_j   (Newman 1974),

at the LF pose (x, y, ψ) = η_LF: in linear theory the wave-frequency motion responds to the
loads at the mean pose, it does not move them (Faltinsen 1990 ch. 3). Both are multiplied by
the start-up ramp. A ship held at its initial heading and position gets exactly the loads of
:func:`slosh_cli.vessel.dynamics.wave_loads`.
"""

from __future__ import annotations

import math

import numpy as np

from slosh_cli.vessel.dynamics import MIRROR, drift_transfer, excitation_transfer


class WaveLoadTable:
    """Per-step wave loads (module docstring) for the database ``db`` and the realised field
    ``waves`` (:class:`slosh_cli.environment.waves.WaveField`), ``ramp`` (n_steps + 1,) the
    start-up factor on the step grid k ``dt`` [s]; ``drift``: include the Newman drift load."""

    def __init__(self, db, waves, dt: float, ramp: np.ndarray, drift: bool = True):
        self.grid = np.asarray(db.heading, float)  # [0, π]; negative headings mirrored
        n = waves.n_components
        self.omega = np.asarray(waves.omega, float)
        self.k = np.asarray(waves.k, float)
        self.cb = np.cos(waves.direction)
        self.sb = np.sin(waves.direction)
        self.beta = np.asarray(waves.direction, float)
        self.a = np.asarray(waves.amplitude, float) * np.exp(1j * np.asarray(waves.phase, float))
        ng = self.grid.size
        F = np.empty((ng, n, 6), complex)
        D = np.zeros((ng, n, 6))
        for i, b in enumerate(self.grid):
            F[i] = excitation_transfer(db, self.omega, np.full(n, b))
            if drift:
                D[i] = drift_transfer(db, self.omega, np.full(n, b))
        self.F = F
        self.D = D
        self.drift = drift
        self.dt = float(dt)
        self.ramp = np.asarray(ramp, float)
        self._rows = np.arange(n)

    def at(self, t: float, x: float, y: float, psi: float) -> tuple[np.ndarray, np.ndarray]:
        """(τ_wave1, τ_wave2) (6,) each [N, N m], body axes about CO, at time ``t`` [s] for a
        ship at NED (x, y) [m] with heading ψ [rad] (no ramp)."""
        b = math.pi - np.mod(math.pi - (self.beta - psi), 2 * math.pi)  # (−π, π]
        mirror = np.where((b < 0)[:, None], MIRROR[None, :], 1.0)  # F(−β) = S F(β)
        ab = np.abs(b)
        h = self.grid
        i = np.clip(np.searchsorted(h, ab) - 1, 0, h.size - 2)
        f = np.clip((ab - h[i]) / (h[i + 1] - h[i]), 0.0, 1.0)[:, None]
        c = self.a * np.exp(1j * (self.omega * t - self.k * (x * self.cb + y * self.sb)))
        r = self._rows
        Fj = (self.F[i, r] * (1 - f) + self.F[i + 1, r] * f) * mirror
        tau1 = (c @ Fj).real
        if not self.drift:
            return tau1, np.zeros(6)
        Dj = (self.D[i, r] * (1 - f) + self.D[i + 1, r] * f) * mirror
        sq = np.sqrt(np.abs(Dj))
        P = c @ sq
        Q = c @ (np.sign(Dj) * sq)
        return tau1, (P * np.conj(Q)).real

    def __call__(self, k: int, eta_lf) -> tuple[np.ndarray, np.ndarray]:
        """The kernel's per-step callback: loads at step ``k`` (t = k Δt, ramped) at the LF pose
        ``eta_lf`` (6,) [m, rad, NED]."""
        r = self.ramp[k]
        if r == 0.0:
            return np.zeros(6), np.zeros(6)
        t1, t2 = self.at(k * self.dt, eta_lf[0], eta_lf[1], eta_lf[5])
        return r * t1, r * t2
