"""Wave scatter diagrams: joint probabilities of the significant wave height Hs and the mean
zero-up-crossing period Tz of short-term sea states (docs/operability.md).

The shipped one is the North Atlantic of DNV's joint model (DNV Classification Note 30.5, 2000,
§2.2.5, Table 2-2; DNV-RP-C205, 2010, §3.6.3 and App. C; the model behind the IACS Rec. 34
North Atlantic table): Hs a three-parameter Weibull,

    F(h) = 1 − exp(−((h − γ)/α)^β),  α = 3.041 m, β = 1.484, γ = 0.661 m,

and Tz given Hs a log-normal, ln Tz ~ N(μ(h), σ(h)²) with

    μ(h) = 0.70 + 1.27 h^0.131,  σ(h) = 0.1334 + 0.0264 exp(−0.3469 h),

integrated over the 1 m × 1 s classes of IACS Rec. 34 (Hs 0–1 … 16–17 m, Tz 1–2 … 18–19 s;
:func:`north_atlantic`). :func:`read_scatter` reads a user's table (CSV).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

#: DNV CN 30.5 (2000) Table 2-2, North Atlantic: Weibull (α [m], β, γ [m]) of Hs and the
#: coefficients (a0, a1, a2), (b0, b1, b2) of μ(h) = a0 + a1 h^a2, σ(h) = b0 + b1 exp(b2 h).
NORTH_ATLANTIC = {
    "weibull": (3.041, 1.484, 0.661),
    "mu": (0.70, 1.27, 0.131),
    "sigma": (0.1334, 0.0264, -0.3469),
}


@dataclass(frozen=True)
class Scatter:
    """A scatter diagram: class centres ``hs`` (n,) [m] and ``tz`` (m,) [s], the probability
    ``p`` (n, m) of each class (Σ p = 1), its ``source`` (provenance text)."""

    hs: np.ndarray
    tz: np.ndarray
    p: np.ndarray
    source: str


def weibull_cdf(h, alpha: float, beta: float, gamma: float):
    """F(h) = 1 − exp(−((h − γ)/α)^β) for h > γ, else 0."""
    x = np.maximum((np.asarray(h, float) - gamma) / alpha, 0.0)
    return 1.0 - np.exp(-(x**beta))


def north_atlantic(n_gauss: int = 40) -> Scatter:
    """The North Atlantic of :data:`NORTH_ATLANTIC` over IACS Rec. 34's classes (module
    docstring): each class's probability ∫_{Hs class} f_H(h) P(Tz class | h) dh by Gauss–Legendre
    quadrature (``n_gauss`` points per Hs class), normalised over the table (the mass beyond
    17 m or outside 1–19 s, below 1e-5, is left out)."""
    alpha, beta, gamma = NORTH_ATLANTIC["weibull"]
    a0, a1, a2 = NORTH_ATLANTIC["mu"]
    b0, b1, b2 = NORTH_ATLANTIC["sigma"]
    h_edges = np.arange(0.0, 18.0)
    t_edges = np.arange(1.0, 20.0)
    x, w = np.polynomial.legendre.leggauss(n_gauss)
    from scipy.special import ndtr  # here: scipy.special is 0.1 s of every start

    p = np.zeros((h_edges.size - 1, t_edges.size - 1))
    for i, (lo, hi) in enumerate(zip(h_edges[:-1], h_edges[1:], strict=True)):
        lo = max(lo, gamma)
        if hi <= lo:
            continue
        h = 0.5 * (hi - lo) * x + 0.5 * (hi + lo)
        z = np.maximum((h - gamma) / alpha, 1e-300)
        f = beta / alpha * z ** (beta - 1) * np.exp(-(z**beta))  # Weibull density [1/m]
        mu = a0 + a1 * h**a2
        sig = b0 + b1 * np.exp(b2 * h)
        cdf = ndtr((np.log(t_edges)[None, :] - mu[:, None]) / sig[:, None])
        p[i] = 0.5 * (hi - lo) * (w * f) @ np.diff(cdf, axis=1)
    src = ("North Atlantic: DNV Classification Note 30.5 (2000) Table 2-2 joint model (Weibull "
           "Hs, log-normal Tz | Hs) over the IACS Rec. 34 classes")  # fmt: skip
    return Scatter(0.5 * (h_edges[1:] + h_edges[:-1]), 0.5 * (t_edges[1:] + t_edges[:-1]),
                   p / p.sum(), src)  # fmt: skip


def read_scatter(path: str | Path) -> Scatter:
    """A user's scatter diagram from CSV: the first row ``hs\\tz`` (any text) then the Tz class
    centres [s]; each further row an Hs class centre [m] then the class counts or probabilities
    (normalised here). Raises ValueError naming the row and the bad value."""
    path = Path(path)
    with open(path, newline="", encoding="utf-8") as fh:
        rows = [r for r in csv.reader(fh) if r and any(c.strip() for c in r)]
    if len(rows) < 2:
        raise ValueError(f"{path}: a header row of Tz values and at least one Hs row are needed")

    def num(v, where):
        try:
            x = float(v)
        except ValueError:
            raise ValueError(f"{path}: {where}: {v!r} is not a number") from None
        if not math.isfinite(x):
            raise ValueError(f"{path}: {where}: {v!r} is not finite")
        return x

    tz = np.array([num(v, f"row 1, column {j + 2}") for j, v in enumerate(rows[0][1:])])
    hs, p = [], []
    for i, r in enumerate(rows[1:], start=2):
        if len(r) != tz.size + 1:
            raise ValueError(f"{path}: row {i} has {len(r) - 1} values for {tz.size} Tz classes")
        hs.append(num(r[0], f"row {i}, column 1"))
        p.append([num(v, f"row {i}, column {j + 2}") for j, v in enumerate(r[1:])])
    hs, p = np.array(hs), np.array(p)
    if np.any(tz <= 0) or np.any(hs <= 0):
        raise ValueError(f"{path}: the Hs and Tz class centres must be positive")
    if np.any(np.diff(tz) <= 0) or np.any(np.diff(hs) <= 0):
        raise ValueError(f"{path}: the Hs and Tz class centres must increase")
    if np.any(p < 0) or p.sum() <= 0:
        raise ValueError(f"{path}: the probabilities must be >= 0 and not all zero")
    return Scatter(hs, tz, p / p.sum(), f"user table {path.name}")
