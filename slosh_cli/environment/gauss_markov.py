"""Bounded first-order Gauss–Markov processes for slowly varying current and wind direction.

ẋ + μ x = w (μ = 1/τ, w white noise), saturated at |x| ≤ b (Fossen 2011 §8.3, eq. for the
slowly varying current speed; Sørensen 2005). The process is generated once on its own uniform
grid t_k = k Δt with the exact discretisation of the linear part,

    x_{k+1} = sat_b( e^{−Δt/τ} x_k + σ √(1 − e^{−2Δt/τ}) n_k ),   n_k ~ N(0, 1),  x_0 = 0,

where σ is the stationary standard deviation of the unsaturated process, and linearly
interpolated at any requested time. The grid step depends only on τ (Δt = τ/50), so a longer
duration extends the same history: the first hours of a run do not depend on its length.
(The saturation makes the recursion nonlinear; it runs over the coarse grid only, a few
thousand steps for hours of simulated time.)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

STEPS_PER_TIME_CONSTANT = 50


@dataclass(frozen=True)
class GaussMarkov:
    """A realised bounded Gauss–Markov history: values ``x`` [unit of the bound] on the uniform
    grid ``t`` [s] (t[0] = 0). Call it with times [s] in [0, t[-1]] to interpolate."""

    t: np.ndarray
    x: np.ndarray
    bound: float
    time_constant: float

    def __call__(self, times) -> np.ndarray:
        tt = np.asarray(times, dtype=float)
        if tt.size and (np.min(tt) < 0 or np.max(tt) > self.t[-1] * (1 + 1e-12)):
            raise ValueError(f"times outside the generated history [0, {self.t[-1]:.6g}] s")
        return np.interp(tt, self.t, self.x)


def bounded_gauss_markov(
    duration: float,
    time_constant: float,
    bound: float,
    rng: np.random.Generator,
    std: float | None = None,
    n_channels: int = 1,
) -> list[GaussMarkov]:
    """Realise ``n_channels`` independent bounded Gauss–Markov processes on [0, ``duration``] s.

    ``time_constant`` τ = 1/μ [s]; ``bound`` b ≥ 0 (saturation, same unit as x); ``std`` σ of the
    unsaturated stationary process (default b/2, so the bound is a 2σ excursion). ``bound`` = 0
    gives x ≡ 0 (and draws nothing). Draws n_channels × n_steps normals, time-major.
    """
    if duration < 0 or time_constant <= 0 or bound < 0:
        raise ValueError("need duration >= 0, time_constant > 0, bound >= 0")
    dt = time_constant / STEPS_PER_TIME_CONSTANT
    n = max(2, math.ceil(duration / dt) + 1)
    t = dt * np.arange(n)
    if bound == 0:
        return [GaussMarkov(t, np.zeros(n), 0.0, time_constant) for _ in range(n_channels)]
    sigma = 0.5 * bound if std is None else float(std)
    phi = math.exp(-dt / time_constant)
    kick = sigma * math.sqrt(1.0 - phi * phi) * rng.standard_normal((n - 1, n_channels))
    x = np.zeros((n, n_channels))
    # linear part by a recursive filter (C loop); the saturated recursion only from the first
    # step that reaches the bound (the clip is the identity before it)
    from scipy.signal import lfilter  # here: importing scipy.signal costs ~1 s of CPU

    x[1:] = lfilter([1.0], [1.0, -phi], kick, axis=0)
    hit = np.flatnonzero(np.any(np.abs(x) > bound, axis=1))
    if hit.size:
        for k in range(hit[0] - 1, n - 1):  # nonlinear: sequential, on the coarse grid only
            x[k + 1] = np.clip(phi * x[k] + kick[k], -bound, bound)
    return [GaussMarkov(t, x[:, c].copy(), float(bound), time_constant) for c in range(n_channels)]
