"""Realised wave fields: irregular (spectrum × spreading) and regular, in the earth frame.

Frame and signs (docs/design.md §3, docs/environment.md): earth frame NED, x north, y east, z down.
The elevation ζ is positive **up** (the surface is at z = −ζ). Component j travels *towards*
the earth direction β_j [rad], measured from north (x) towards east (y):

    ζ(t, x, y) = Σ_j a_j cos(ω_j t − k_j (x cos β_j + y sin β_j) + φ_j)      (Faltinsen 1990, ch. 2)

that is ζ = Re Σ_j c_j(x, y) e^{iω_j t} with c_j = a_j exp(i(φ_j − k_j·x)). A linear response with
transfer function H(ω, β) in the same e^{+iωt} convention is Re Σ_j H_j c_j e^{iω_j t}
= Σ_j a_j |H_j| cos(ω_j t − k_j·x + φ_j + arg H_j). (A BEM code using e^{−iωt}, as Capytaine
does, gives the complex conjugate of H.)

The heading of a wave relative to a vessel with heading ψ is β_rel = β − ψ (wrapped): 0 =
following sea, π/2 = beam sea from port, π = head sea.

Discretisation of a spectrum S(ω) and spreading D(θ) (double summation, Faltinsen 1990 ch. 2;
DNV-RP-C205 §3.5.8): N equal frequency bins on [ω_min, ω_max], M direction bins; each of the N·M
components has amplitude a = √(2 ∫_bin S dω · ∫_bin D dθ) (= √(2 S Δω D Δθ) for small bins),
a uniform random phase, and its own frequency drawn uniformly inside its frequency bin. Distinct
frequencies make the record aperiodic and the point process ergodic (Jefferys 1987, "Directional
seas should be ergodic", Appl. Ocean Res. 9): with equal frequencies across directions the
variance at a point would depend on the phases.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from slosh_cli.environment.spectra import (
    TableSpectrum,
    jonswap,
    pierson_moskowitz,
    read_spectrum_table,
    spreading_bins,
)
from slosh_cli.environment.streams import stream_rng
from slosh_cli.environment.synthesis import harmonic_sum

G = 9.81


# --------------------------------------------------------------------------- dispersion
def wave_number(omega, depth: float = math.inf, g: float = G) -> np.ndarray:
    """Wave number k [rad/m] from the linear dispersion relation ω² = g k tanh(k h).

    Deep water (``depth`` = inf): k = ω²/g. Finite depth: Newton iteration from the
    Eckart/Fenton start k₀ / √tanh(k₀ h), converged to 1e-14 relative (Faltinsen 1990, ch. 2,
    Table 2.1).
    ``omega`` [rad/s] any shape, ``depth`` h [m].
    """
    w = np.asarray(omega, dtype=float)
    k0 = w**2 / g
    if math.isinf(depth):
        return k0
    if depth <= 0:
        raise ValueError("depth must be positive")
    k = np.where(k0 > 0, k0 / np.sqrt(np.tanh(np.maximum(k0 * depth, 1e-300))), 0.0)
    for _ in range(50):
        th = np.tanh(k * depth)
        f = g * k * th - w**2
        df = g * th + g * k * depth * (1.0 - th**2)
        step = np.where(df > 0, f / np.where(df > 0, df, 1.0), 0.0)
        k = k - step
        if np.all(np.abs(step) <= 1e-14 * np.maximum(k, 1e-300)):
            break
    return k


def _wrap(a):
    return np.pi - np.mod(np.pi - np.asarray(a, dtype=float), 2.0 * np.pi)


def relative_heading(direction, psi) -> np.ndarray:
    """Wave heading relative to the vessel β_rel = β − ψ [rad] wrapped to (−π, π].

    ``direction`` β: earth direction the waves travel towards (from north, towards east);
    ``psi`` ψ: vessel heading (NED yaw). 0 = following, π/2 = from port, ±π = head sea.
    """
    return _wrap(np.asarray(direction, dtype=float) - np.asarray(psi, dtype=float))


# --------------------------------------------------------------------------- the field
@dataclass(frozen=True)
class WaveField:
    """A realised linear wave field: component arrays, all shape (n,), earth frame (NED).

    amplitude a [m]; omega ω [rad/s]; k wave number [rad/m]; direction β [rad] (towards, from
    north to east); phase φ [rad] at the origin and t = 0; depth [m]; g [m/s²].
    """

    amplitude: np.ndarray
    omega: np.ndarray
    k: np.ndarray
    direction: np.ndarray
    phase: np.ndarray
    depth: float = math.inf
    g: float = G

    def __post_init__(self):
        arrays = [np.asarray(getattr(self, n), dtype=float) for n in self._names()]
        if len({a.shape for a in arrays}) != 1 or arrays[0].ndim != 1:
            raise ValueError("wave component arrays must be 1-D and of equal length")
        for name, arr in zip(self._names(), arrays, strict=True):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @staticmethod
    def _names():
        return ("amplitude", "omega", "k", "direction", "phase")

    @property
    def n_components(self) -> int:
        return int(self.amplitude.size)

    @property
    def variance(self) -> float:
        """Σ a_j²/2 [m²]: the variance (m0) of ζ at any point of this realisation."""
        return float(0.5 * np.sum(self.amplitude**2))

    @property
    def hs(self) -> float:
        """4 √m0 [m] of the realised components."""
        return 4.0 * math.sqrt(self.variance)

    def complex_amplitude(self, x=0.0, y=0.0) -> np.ndarray:
        """c_j(x, y) = a_j exp(i(φ_j − k_j (x cos β_j + y sin β_j))) [m], NED x, y [m].

        ``x``, ``y`` broadcast to a shape P; the result has shape P + (n,).
        """
        x = np.asarray(x, dtype=float)[..., None]
        y = np.asarray(y, dtype=float)[..., None]
        kx = self.k * (x * np.cos(self.direction) + y * np.sin(self.direction))
        return self.amplitude * np.exp(1j * (self.phase - kx))

    def elevation(self, t, x=0.0, y=0.0) -> np.ndarray:
        """Free-surface elevation ζ [m], positive up, at times ``t`` [s] and NED points (x, y) [m].

        ``t`` scalar or 1-D (shape T); ``x``, ``y`` broadcast to a point shape P. Result shape
        T + P (a scalar t gives shape P). ζ = Σ a_j cos(ω_j t − k_j·x + φ_j).
        """
        c = self.complex_amplitude(x, y)  # P + (n,)
        pshape = c.shape[:-1]
        out = self._synth(t, c.reshape(-1, self.n_components).T)  # (T, npts)
        return out.reshape(np.shape(t) + pshape)

    def response(self, t, transfer, x=0.0, y=0.0) -> np.ndarray:
        """Linear response Re Σ_j H_j c_j(x, y) e^{iω_j t} at times ``t`` [s], one NED point.

        ``transfer`` H: complex, shape (n,) or (n, m) — the transfer function of each component
        (e.g. first-order excitation force per unit amplitude, F(ω_j, β_j − ψ), in N/m or N m/m,
        e^{+iωt} convention). Result shape T or T + (m,):
        Σ_j a_j |H_j| cos(ω_j t − k_j·x + φ_j + arg H_j).
        """
        h = np.asarray(transfer, dtype=complex)
        if h.shape[0] != self.n_components:
            raise ValueError(f"transfer has {h.shape[0]} rows, the field {self.n_components}")
        c = self.complex_amplitude(x, y)
        hc = h * c[:, None] if h.ndim == 2 else (h * c)[:, None]
        out = self._synth(t, hc)
        return out if h.ndim == 2 else out[..., 0]

    def _synth(self, t, coef: np.ndarray) -> np.ndarray:
        """Re Σ_j coef_jm e^{iω_j t} for 1-D or scalar t → shape T + (m,)
        (:func:`slosh_cli.environment.synthesis.harmonic_sum`)."""
        return harmonic_sum(t, self.omega, coef)


# --------------------------------------------------------------------------- builders
def regular_wave(
    amplitude: float,
    period: float,
    direction: float,
    phase: float = 0.0,
    depth: float = math.inf,
    g: float = G,
) -> WaveField:
    """One regular (Airy) wave ζ = a cos(ωt − k·x + φ): ``amplitude`` [m], ``period`` [s],
    earth ``direction`` towards [rad], ``phase`` [rad]. For RAO checks."""
    w = np.array([2.0 * math.pi / period])
    return WaveField(
        np.array([float(amplitude)]), w, wave_number(w, depth, g), np.array([float(direction)]),
        np.array([float(phase)]), depth, g,
    )  # fmt: skip


def default_omega_range(tp: float) -> tuple[float, float]:
    """Default realised band [0.5 ω_p, 4 ω_p] [rad/s], ω_p = 2π/Tp.

    For Pierson–Moskowitz the energy outside is exp(−20) below and 1 − exp(−5/4 · 4⁻⁴) ≈ 0.49 %
    above (the PM cumulative is exp(−5/4 (ω_p/ω)⁴)), i.e. the realised Hs is ≈ 0.25 % low; JONSWAP
    with γ > 1 loses less.
    """
    wp = 2.0 * math.pi / tp
    return 0.5 * wp, 4.0 * wp


def bin_energy(spectrum, edges: np.ndarray, kinks=()) -> np.ndarray:
    """∫ S dω over each bin [edges_j, edges_j+1] [m²]. Exact for a :class:`TableSpectrum`
    (piecewise linear); otherwise 24-point Gauss–Legendre on each bin, split at the ``kinks``
    [rad/s] where S is not smooth (the JONSWAP peak, where σ changes)."""
    edges = np.asarray(edges, dtype=float)
    inner = [k for k in kinks if edges[0] < k < edges[-1] and k not in edges]
    if inner and not isinstance(spectrum, TableSpectrum):
        fine = np.union1d(edges, inner)
        per_fine = bin_energy(spectrum, fine)
        owner = np.searchsorted(edges, fine[:-1], side="right") - 1
        return np.bincount(owner, weights=per_fine, minlength=edges.size - 1)
    if isinstance(spectrum, TableSpectrum):
        grid = np.union1d(
            edges, spectrum.omega[(spectrum.omega > edges[0]) & (spectrum.omega < edges[-1])]
        )
        s = spectrum(grid)
        cum = np.concatenate([[0.0], np.cumsum(0.5 * (s[1:] + s[:-1]) * np.diff(grid))])
        return np.diff(np.interp(edges, grid, cum))
    x, wq = np.polynomial.legendre.leggauss(24)
    lo, hi = edges[:-1, None], edges[1:, None]
    nodes = 0.5 * (hi - lo) * x + 0.5 * (hi + lo)
    return np.sum(spectrum(nodes) * wq, axis=1) * 0.5 * (hi[:, 0] - lo[:, 0])


def realise_sea(
    spectrum,
    omega_range: tuple[float, float],
    n_frequencies: int,
    direction: float,
    rng: np.random.Generator,
    *,
    spreading: float | None = None,
    spreading_function: str = "cos2s",
    n_directions: int = 1,
    depth: float = math.inf,
    g: float = G,
    kinks=(),
) -> WaveField:
    """Realise an irregular sea from a point spectrum S(ω) [m² s/rad] (callable on arrays).

    ``omega_range`` (ω_min, ω_max) [rad/s]; ``direction`` mean earth direction towards [rad];
    ``spreading`` cos-2s s (or cos-n n) or None for long-crested; ``rng`` from
    :func:`~slosh_cli.environment.streams.stream_rng`; ``kinks`` see :func:`bin_energy`.
    Draw order (fixed, part of the reproducibility contract): phases (N×M), then in-bin
    frequency offsets (N×M).
    """
    w_lo, w_hi = map(float, omega_range)
    if not 0 <= w_lo < w_hi:
        raise ValueError(f"bad frequency range {omega_range}")
    edges = np.linspace(w_lo, w_hi, n_frequencies + 1)
    energy = bin_energy(spectrum, edges, kinks)  # (N,)
    theta, weight = spreading_bins(spreading_function, spreading, n_directions)  # (M,)
    n, m = energy.size, theta.size
    phase = rng.uniform(0.0, 2.0 * math.pi, size=(n, m))
    omega = edges[:-1, None] + rng.random((n, m)) * np.diff(edges)[:, None]
    omega = np.maximum(omega, 1e-9)  # a bin starting at 0 must not give ω = 0 exactly
    amp = np.sqrt(2.0 * energy[:, None] * weight[None, :])
    dirs = np.broadcast_to(direction + theta[None, :], (n, m))
    keep = amp.ravel() > 0
    om = omega.ravel()[keep]
    return WaveField(
        amp.ravel()[keep], om, wave_number(om, depth, g), _wrap(dirs.ravel()[keep]),
        phase.ravel()[keep], depth, g,
    )  # fmt: skip


def spectrum_of(cfg, base_dir: str | Path | None = None):
    """(S, (ω_lo, ω_hi)): the wave spectrum S(ω) [m² s/rad] of a case section
    ``environment.waves`` (not regular) as a function of ω [rad/s], and the frequency band it is
    realised on [rad/s] (``omega_min``/``omega_max`` or the spectrum's default band). Raises
    ValueError for an empty band."""
    if cfg.spectrum == "table":
        path = Path(cfg.table)
        if base_dir is not None and not path.is_absolute():
            path = Path(base_dir) / path
        spec = read_spectrum_table(path)
        lo, hi = float(spec.omega[0]), float(spec.omega[-1])
    else:
        if cfg.spectrum == "jonswap":
            hs, tp, gam = cfg.hs, cfg.tp, cfg.gamma

            def spec(w):
                return jonswap(w, hs, tp, gam)
        else:  # pm, ittc
            hs, tp = cfg.hs, cfg.tp

            def spec(w):
                return pierson_moskowitz(w, hs, tp)

        lo, hi = default_omega_range(cfg.tp)
    lo = cfg.omega_min if cfg.omega_min is not None else lo
    hi = cfg.omega_max if cfg.omega_max is not None else hi
    if lo >= hi:
        raise ValueError(f"omega_min = {lo} rad/s is not below omega_max = {hi} rad/s")
    return spec, (lo, hi)


def waves_from_config(
    cfg, seed: int, *, heading: float = 0.0, g: float = G, base_dir: str | Path | None = None
) -> WaveField:
    """Build the wave field of a case section ``environment.waves`` (a
    :class:`slosh_cli.config.environment.Waves`).

    ``heading`` ψ₀ [rad]: the vessel's initial heading; the earth direction of the waves is
    ψ₀ + ``direction_deg`` (so ``direction_deg`` is relative to the bow at t = 0). ``base_dir``
    resolves a relative ``table`` path (the case file's folder). Phases use the ``waves`` stream.
    """
    direction = heading + math.radians(cfg.direction_deg)
    if cfg.spectrum == "regular":
        return regular_wave(
            cfg.amplitude, cfg.period, direction, math.radians(cfg.phase_deg), cfg.depth, g
        )
    spec, (lo, hi) = spectrum_of(cfg, base_dir)
    return realise_sea(
        spec,
        (lo, hi),
        cfg.n_frequencies,
        direction,
        stream_rng(seed, "waves"),
        spreading=None if cfg.long_crested else cfg.spreading,
        spreading_function=cfg.spreading_function,
        n_directions=cfg.n_directions,
        depth=cfg.depth,
        g=g,
        kinks=() if cfg.spectrum == "table" else (2.0 * math.pi / cfg.tp,),
    )
