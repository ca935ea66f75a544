"""Wave spectra and directional spreading functions (docs/design.md §6).

All spectra are one-sided point spectra of the free-surface elevation ζ (positive up).

* ``S(ω)`` in m² s/rad, ω in rad/s;  ``S(f)`` in m²/Hz, f in Hz;  ``S_f(f) = 2π S_ω(2π f)``.
* Directional spreading ``D(θ)`` in 1/rad about the mean direction θ₀, with ∫ D dθ = 1.

References
----------
* DNV-RP-C205 (2010), *Environmental conditions and environmental loads*, §3.5.5 (Pierson–
  Moskowitz and JONSWAP spectra, the γ rule from Tp/√Hs) and §3.5.8 (directional spreading).
* Hasselmann, K. et al. (1973), JONSWAP, Dtsch. Hydrogr. Z. A8(12).
* Faltinsen, O. M. (1990), *Sea Loads on Ships and Offshore Structures*, CUP, ch. 2.
* Longuet-Higgins, M. S., Cartwright, D. E. & Smith, N. D. (1963), cos-2s spreading.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from slosh_cli.errors import SloshInputError

ArrayLike = float | np.ndarray
Spectrum = Callable[[np.ndarray], np.ndarray]

#: Peak-width parameters of JONSWAP (Hasselmann et al. 1973; DNV-RP-C205 §3.5.5).
SIGMA_BELOW = 0.07
SIGMA_ABOVE = 0.09


# --------------------------------------------------------------------------- JONSWAP / PM
def dnv_gamma(hs: float, tp: float) -> float:
    """Peak-enhancement factor γ [-] from Tp/√Hs when it is not given (DNV-RP-C205 §3.5.5).

    γ = 5 for Tp/√Hs ≤ 3.6;  γ = exp(5.75 − 1.15 Tp/√Hs) for 3.6 < Tp/√Hs < 5;  γ = 1 for ≥ 5.
    ``hs`` in m, ``tp`` in s (the ratio is taken in s/√m, as in the standard).
    """
    if hs <= 0 or tp <= 0:
        raise ValueError("hs and tp must be positive")
    r = tp / math.sqrt(hs)
    if r <= 3.6:
        return 5.0
    if r >= 5.0:
        return 1.0
    return math.exp(5.75 - 1.15 * r)


def jonswap_normaliser(gamma: float) -> float:
    """A_γ = 1 − 0.287 ln γ [-] (DNV-RP-C205 §3.5.5), so that 4√m0 ≈ Hs for 1 ≤ γ ≤ 7."""
    return 1.0 - 0.287 * math.log(gamma)


def pierson_moskowitz(omega: ArrayLike, hs: float, tp: float) -> np.ndarray:
    """Pierson–Moskowitz spectrum S(ω) [m² s/rad] in its Hs, Tp form (DNV-RP-C205 §3.5.5).

    S_PM(ω) = 5/16 Hs² ω_p⁴ ω⁻⁵ exp(−5/4 (ω/ω_p)⁻⁴),  ω_p = 2π/Tp.  Zero for ω ≤ 0.
    This two-parameter form is the one also called the ISSC / ITTC (modified PM, Bretschneider)
    spectrum; ``ittc`` in a case file is this function.
    """
    w = np.asarray(omega, dtype=float)
    wp = 2.0 * math.pi / tp
    out = np.zeros_like(w)
    pos = w > 0
    x = w[pos] / wp
    out[pos] = 5.0 / 16.0 * hs**2 * wp**4 * w[pos] ** -5 * np.exp(-1.25 * x**-4)
    return out


def jonswap(omega: ArrayLike, hs: float, tp: float, gamma: float | None = None) -> np.ndarray:
    """JONSWAP spectrum S(ω) [m² s/rad] (Hasselmann et al. 1973; DNV-RP-C205 §3.5.5).

    S_J(ω) = A_γ S_PM(ω) γ^exp(−(ω − ω_p)² / (2 σ² ω_p²)),  σ = 0.07 for ω ≤ ω_p, 0.09 above,
    A_γ = 1 − 0.287 ln γ.  ``gamma=None`` applies the DNV rule :func:`dnv_gamma`.
    ``omega`` [rad/s] any shape; ``hs`` [m]; ``tp`` [s].
    """
    g = dnv_gamma(hs, tp) if gamma is None else float(gamma)
    if g < 1.0:
        raise ValueError(f"gamma must be >= 1, got {g}")
    w = np.asarray(omega, dtype=float)
    wp = 2.0 * math.pi / tp
    sigma = np.where(w <= wp, SIGMA_BELOW, SIGMA_ABOVE)
    peak = g ** np.exp(-0.5 * ((w - wp) / (sigma * wp)) ** 2)
    return jonswap_normaliser(g) * pierson_moskowitz(w, hs, tp) * peak


def jonswap_hz(f: ArrayLike, hs: float, tp: float, gamma: float | None = None) -> np.ndarray:
    """JONSWAP spectrum in frequency form S(f) [m²/Hz], f in Hz: S_f(f) = 2π S_ω(2π f).

    Written out: S_f = A_γ 5/16 Hs² f_p⁴ f⁻⁵ exp(−5/4 (f/f_p)⁻⁴) γ^exp(−(f − f_p)²/(2σ² f_p²)),
    f_p = 1/Tp (DNV-RP-C205 §3.5.5).
    """
    f = np.asarray(f, dtype=float)
    return 2.0 * math.pi * jonswap(2.0 * math.pi * f, hs, tp, gamma)


def pierson_moskowitz_hz(f: ArrayLike, hs: float, tp: float) -> np.ndarray:
    """Pierson–Moskowitz spectrum S(f) [m²/Hz] = 2π S_ω(2π f)."""
    f = np.asarray(f, dtype=float)
    return 2.0 * math.pi * pierson_moskowitz(2.0 * math.pi * f, hs, tp)


# --------------------------------------------------------------------------- user table
@dataclass(frozen=True)
class TableSpectrum:
    """A user spectrum S(ω) [m² s/rad] given at points ω [rad/s], linearly interpolated.

    Zero outside the tabulated range. Calling the object evaluates S at any ω array.
    """

    omega: np.ndarray
    density: np.ndarray

    def __post_init__(self):
        w = np.asarray(self.omega, dtype=float)
        s = np.asarray(self.density, dtype=float)
        if w.ndim != 1 or w.shape != s.shape or w.size < 2:
            raise ValueError("a spectrum table needs at least two rows of (omega, S)")
        if not (np.all(np.isfinite(w)) and np.all(np.isfinite(s))):
            raise ValueError("a spectrum table must hold finite numbers")
        if np.any(w < 0) or np.any(np.diff(w) <= 0):
            raise ValueError("omega in a spectrum table must be >= 0 and strictly increasing")
        if np.any(s < 0):
            raise ValueError("S(omega) in a spectrum table must be >= 0")
        object.__setattr__(self, "omega", w)
        object.__setattr__(self, "density", s)

    def __call__(self, omega: ArrayLike) -> np.ndarray:
        return np.interp(np.asarray(omega, dtype=float), self.omega, self.density, 0.0, 0.0)

    @property
    def m0(self) -> float:
        """Zeroth moment ∫ S dω [m²] of the interpolant (trapezoidal rule is exact for it)."""
        return float(np.trapezoid(self.density, self.omega))


def read_spectrum_table(path: str | Path) -> TableSpectrum:
    """Read a two-column text/CSV file ``omega [rad/s], S [m² s/rad]`` ('#' comments, optional
    one-line header). Errors are :class:`~slosh_cli.errors.SloshInputError` naming the file."""
    p = Path(path)
    try:
        text = p.read_text()
    except FileNotFoundError:
        raise SloshInputError(f"{path}: spectrum table not found") from None
    except (OSError, UnicodeDecodeError) as exc:  # a folder, a name too long, not UTF-8 text
        raise SloshInputError(f"{path}: cannot read the spectrum table ({exc})") from None
    rows: list[list[float]] = []
    for n, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.replace(",", " ").replace(";", " ").split()
        try:
            vals = [float(v) for v in parts]
        except ValueError:
            if not rows:  # a header line
                continue
            raise SloshInputError(f"{path}:{n}: not a number in {raw!r}") from None
        if len(vals) != 2:
            raise SloshInputError(f"{path}:{n}: expected 2 columns (omega, S), got {len(vals)}")
        rows.append(vals)
    if not rows:
        raise SloshInputError(f"{path}: no (omega, S) rows")
    arr = np.asarray(rows)
    try:
        return TableSpectrum(arr[:, 0], arr[:, 1])
    except ValueError as exc:
        raise SloshInputError(f"{path}: {exc}") from None


# --------------------------------------------------------------------------- spreading
def cos2s_spreading(theta: ArrayLike, s: float) -> np.ndarray:
    """cos-2s spreading D(θ) [1/rad], θ relative to the mean direction (Longuet-Higgins 1963):

    D(θ) = Γ(s + 1) / (2 √π Γ(s + ½)) cos^{2s}(θ/2),  |θ| ≤ π  (∫_{−π}^{π} D dθ = 1).
    θ is wrapped to (−π, π]. ``s`` > 0 [-].
    """
    if s <= 0:
        raise ValueError("the cos-2s exponent s must be > 0")
    th = _wrap(np.asarray(theta, dtype=float))
    c = math.exp(math.lgamma(s + 1.0) - math.lgamma(s + 0.5)) / (2.0 * math.sqrt(math.pi))
    return c * np.abs(np.cos(0.5 * th)) ** (2.0 * s)


def cosn_spreading(theta: ArrayLike, n: float) -> np.ndarray:
    """cosⁿ spreading D(θ) [1/rad] (DNV-RP-C205 §3.5.8), θ relative to the mean direction:

    D(θ) = Γ(1 + n/2) / (√π Γ(½ + n/2)) cosⁿ(θ),  |θ| ≤ π/2, zero outside (∫ D dθ = 1).
    n = 2 is the common "cos²" wind-sea spreading.
    """
    if n <= 0:
        raise ValueError("the cos-n exponent n must be > 0")
    th = _wrap(np.asarray(theta, dtype=float))
    c = math.exp(math.lgamma(1.0 + 0.5 * n) - math.lgamma(0.5 + 0.5 * n)) / math.sqrt(math.pi)
    return np.where(np.abs(th) <= 0.5 * math.pi, c * np.abs(np.cos(th)) ** n, 0.0)


def spreading_bins(
    kind: str, exponent: float | None, n_directions: int, energy_cut: float = 1e-3
) -> tuple[np.ndarray, np.ndarray]:
    """Discretise a spreading function into ``n_directions`` equal-width bins.

    Returns ``(theta, weight)``: bin-centre directions θ_m [rad] relative to the mean direction,
    and weights w_m = ∫_bin D dθ [-] (the exact bin integral, so Σ w_m = 1 for any bin count).
    The bins span the symmetric sector holding all but ``energy_cut`` of the spread energy; the
    weights are renormalised over that sector. ``kind`` is ``"cos2s"`` or ``"cosn"``;
    ``exponent`` None or 0 gives the long-crested sea ``([0], [1])``.
    """
    if exponent is None or exponent == 0 or n_directions == 1:
        return np.zeros(1), np.ones(1)
    func = {"cos2s": cos2s_spreading, "cosn": cosn_spreading}.get(kind)
    if func is None:
        raise ValueError(f"unknown spreading function {kind!r}; allowed: cos2s, cosn")
    # cumulative of D on a fine grid over [0, π] (D is even)
    grid = np.linspace(0.0, math.pi, 20001)
    d = func(grid, exponent)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (d[1:] + d[:-1]) * np.diff(grid))])
    cum /= cum[-1]
    half = float(np.interp(1.0 - energy_cut, cum, grid))
    edges = np.linspace(-half, half, n_directions + 1)
    # exact bin integrals from the (even) cumulative
    signed = np.sign(edges) * np.interp(np.abs(edges), grid, cum)
    weight = np.diff(signed)
    weight /= weight.sum()
    return 0.5 * (edges[1:] + edges[:-1]), weight


def _wrap(theta: np.ndarray) -> np.ndarray:
    """Wrap angles [rad] to (−π, π]."""
    return np.pi - np.mod(np.pi - theta, 2.0 * np.pi)
