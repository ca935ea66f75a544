"""Sums of harmonics Re Σ_j c_j e^{iω_j t} over long time grids: the wave elevation and loads
(:mod:`slosh_cli.environment.waves`) and the wind gust (:mod:`slosh_cli.environment.wind`)."""

from __future__ import annotations

import numpy as np

_CHUNK = 2_000_000  # elements of a (time × component) block evaluated at once
_BLOCK = 256  # rows of the block of phasors reused on a uniform time grid


def harmonic_sum(t, omega: np.ndarray, coef: np.ndarray) -> np.ndarray:
    """Re Σ_j coef_jm e^{iω_j t} [units of coef] at times ``t`` [s] (scalar or 1-D, shape T) for
    the angular frequencies ``omega`` (n,) [rad/s] and complex coefficients ``coef`` (n × m):
    shape T + (m,).

    On a uniform time grid t_0 + kΔt the block e^{iω_j kΔt} (L × n, L = 256) is computed once and
    reused for every chunk of L steps: chunk c is Re(block @ (coef e^{iω t_c})), exact up to
    rounding (one product against a cosine of ω t ~ 10⁴ rad), some hundred times cheaper than a
    cosine and a sine at every (t, ω). Other grids: cos and sin, in chunks that bound memory.
    """
    omega = np.asarray(omega, dtype=float)
    tt = np.atleast_1d(np.asarray(t, dtype=float))
    if tt.ndim != 1:
        raise ValueError("t must be a scalar or a 1-D array")
    out = np.empty((tt.size, coef.shape[1]))
    step = max(1, _CHUNK // max(1, omega.size))
    dt = (tt[-1] - tt[0]) / (tt.size - 1) if tt.size > 1 else 0.0
    lb = min(step, _BLOCK)
    uniform = tt.size > 2 * lb and np.allclose(
        tt, tt[0] + dt * np.arange(tt.size), rtol=0.0, atol=1e-9 * max(1.0, abs(tt[-1]))
    )
    if uniform:
        block = np.exp(1j * np.multiply.outer(dt * np.arange(lb), omega))  # (L, n)
        for i0 in range(0, tt.size, lb):  # chunks: one small matrix product each
            shifted = coef * np.exp(1j * omega * (tt[0] + i0 * dt))[:, None]
            n_i = min(lb, tt.size - i0)
            out[i0 : i0 + n_i] = (block[:n_i] @ shifted).real
    else:
        re, im = coef.real, coef.imag
        for i0 in range(0, tt.size, step):  # chunks bound memory; each chunk is vectorised
            arg = np.multiply.outer(tt[i0 : i0 + step], omega)
            out[i0 : i0 + step] = np.cos(arg) @ re - np.sin(arg) @ im
    return out if np.ndim(t) else out[0]
