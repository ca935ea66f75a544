"""The ship's plots: the Welch spectrum behind the motion-spectra plot."""

from __future__ import annotations

import math

import numpy as np
import pytest

from slosh_cli.plots.vessel import welch_omega


def test_welch_spectrum_of_a_sinusoid_holds_its_variance_at_its_frequency():
    """Validation (Parseval): y = a sin(ω₀ t) + c has variance a²/2 about its mean; its one-sided
    spectrum in ω integrates to a²/2 (mean removed per segment: c leaves nothing at ω = 0
    but the sine's leakage) and peaks
    at the bin of ω₀ (within one bin, Δω = 2π/(nperseg Δt))."""
    dt, a, w0, c = 0.1, 1.5, 0.8, 4.0
    t = np.arange(0.0, 3600.0, dt)
    w, s = welch_omega(t, a * np.sin(w0 * t) + c)
    assert np.trapezoid(s, w) == pytest.approx(a * a / 2, rel=0.02)
    assert abs(w[np.argmax(s)] - w0) <= 2 * math.pi / (16384 * dt)
    assert s[0] < 1e-4 * s.max()  # leakage of the sine alone (measured 2.7e-6)


def test_welch_spectrum_of_white_noise_is_flat_at_its_variance_over_the_band():
    """Validation: white noise of variance σ² sampled at Δt is flat, S(ω) = σ² Δt / π over
    0 < ω < π/Δt (one-sided, in ω); the average over the band within 2 %."""
    rng = np.random.default_rng(7)
    dt, sigma = 0.05, 0.3
    t = np.arange(0.0, 2000.0, dt)
    w, s = welch_omega(t, sigma * rng.standard_normal(t.size))
    band = (w > 0) & (w < w[-1])
    assert np.mean(s[band]) == pytest.approx(sigma**2 * dt / math.pi, rel=0.02)


@pytest.mark.parametrize("n", [37, 100, 4096, 21601])
def test_consistency_welch_spectrum_equals_scipy_welch(n):
    """Consistency test (two implementations of one estimator): matplotlib's Welch of the plot
    against ``scipy.signal.welch`` with its defaults (Hann, half overlap, constant detrend),
    to round-off."""
    signal = pytest.importorskip("scipy.signal")
    rng = np.random.default_rng(n)
    dt = 0.05
    t = np.arange(n) * dt
    y = rng.standard_normal(n) + 2.0
    w, s = welch_omega(t, y)
    nperseg = min(n, 2 ** int(math.log2(max(n // 2, 16))))
    f, ref = signal.welch(y, fs=1 / dt, nperseg=nperseg, detrend="constant")
    np.testing.assert_allclose(w, 2 * math.pi * f, rtol=1e-13)
    np.testing.assert_allclose(s, ref / (2 * math.pi), rtol=1e-10, atol=1e-14 * ref.max())
