"""Wind: NORSOK (NPD/Frøya) gust spectrum, realised gusts, and Blendermann wind loads.

Direction convention (docs/environment.md): the wind direction β_w is the earth direction the
air moves *towards* (from north towards east, NED). In the case file ``direction_deg`` is relative
to the bow at the initial heading: 0° = wind from astern, 90° = from port, 180° = head wind.

References
----------
* NORSOK N-003 (2007), *Actions and action effects*, §6.3 (wind profile, the NPD/Frøya spectrum);
  Andersen & Løvseth (2006), J. Wind Eng. Ind. Aerodyn. 94 (the Frøya model).
* Blendermann, W. (1994), Parameter identification of wind loads on ships, J. Wind Eng. Ind.
  Aerodyn. 51, 339–351; the coefficient table as reproduced in Fossen (2011), Table 8.2.
* Fossen, T. I. (2011), *Handbook of Marine Craft Hydrodynamics and Motion Control*, Wiley, §8.1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from slosh_cli.environment.flow import VaryingFlow
from slosh_cli.environment.gauss_markov import GaussMarkov, bounded_gauss_markov
from slosh_cli.environment.streams import stream_rng
from slosh_cli.environment.synthesis import harmonic_sum

RHO_AIR = 1.226  # kg/m³ (Fossen 2011 §8.1; dry air at 15 °C)


# --------------------------------------------------------------------------- NORSOK spectrum
def norsok_spectrum(f, u10: float, z: float = 10.0) -> np.ndarray:
    """NORSOK N-003 (NPD/Frøya) spectrum of the longitudinal gust S(f) [m²/s²/Hz], f in Hz:

    S(f) = 320 (U₀/10)² (z/10)^0.45 / (1 + f̃ⁿ)^{5/(3n)},
    f̃ = 172 f (z/10)^{2/3} (U₀/10)^{−3/4},  n = 0.468,

    U₀ = ``u10`` [m/s], the 1-hour mean wind speed at 10 m; ``z`` [m] height above the sea.
    (The formula is dimensional, as in the standard: U₀ in m/s, z in m, f in Hz.)
    """
    f = np.asarray(f, dtype=float)
    if u10 < 0 or z <= 0:
        raise ValueError("need u10 >= 0 and z > 0")
    if u10 == 0:
        return np.zeros_like(f)
    n = 0.468
    ft = 172.0 * np.maximum(f, 0.0) * (z / 10.0) ** (2.0 / 3.0) * (u10 / 10.0) ** -0.75
    s = 320.0 * (u10 / 10.0) ** 2 * (z / 10.0) ** 0.45 / (1.0 + ft**n) ** (5.0 / (3.0 * n))
    return np.where(f > 0, s, 0.0)


def norsok_mean_speed(u10: float, z: float = 10.0, averaging_time: float = 3600.0) -> float:
    """Mean wind speed U(z, T) [m/s] at height ``z`` [m] for averaging time T [s] ≤ 3600 s
    (NORSOK N-003 §6.3): U = U₀ [1 + C ln(z/10)] [1 − 0.41 I_u(z) ln(T/T₀)], with
    C = 5.73e-2 √(1 + 0.148 U₀), I_u = 0.06 (1 + 0.043 U₀)(z/10)^−0.22, T₀ = 3600 s."""
    c = 5.73e-2 * math.sqrt(1.0 + 0.148 * u10)
    iu = 0.06 * (1.0 + 0.043 * u10) * (z / 10.0) ** -0.22
    return (
        u10 * (1.0 + c * math.log(z / 10.0)) * (1.0 - 0.41 * iu * math.log(averaging_time / 3600.0))
    )


# --------------------------------------------------------------------------- realisation
@dataclass(frozen=True)
class Gust:
    """Realised gust components u_g(t) = Σ_i a_i cos(2π f_i t + φ_i): a [m/s], f [Hz], φ [rad]."""

    amplitude: np.ndarray
    frequency: np.ndarray
    phase: np.ndarray

    @property
    def variance(self) -> float:
        """Σ a_i²/2 [m²/s²] = ∫ S df over the realised band (bin integrals)."""
        return float(0.5 * np.sum(self.amplitude**2))

    def __call__(self, t) -> np.ndarray:
        """Gust speed u_g [m/s] at times ``t`` [s] (any shape): Re Σ_i a_i e^{iφ_i} e^{i2πf_i t}
        (:func:`slosh_cli.environment.synthesis.harmonic_sum`)."""
        tt = np.asarray(t, dtype=float)
        coef = (self.amplitude * np.exp(1j * self.phase))[:, None]
        out = harmonic_sum(tt.reshape(-1), 2.0 * math.pi * self.frequency, coef)[:, 0]
        return out.reshape(tt.shape)


def realise_gust(
    u10: float,
    rng: np.random.Generator,
    *,
    z: float = 10.0,
    n_frequencies: int = 20,
    f_min: float = 1e-4,
    f_max: float = 0.1,
) -> Gust:
    """Realise the NORSOK gust with ``n_frequencies`` components on [f_min, f_max] Hz.

    The band is split into bins of equal width in log f (the spectrum spans three decades);
    a_i = √(2 ∫_bin S df) (24-point Gauss–Legendre in log f), f_i uniform inside bin i, φ_i
    uniform on [0, 2π). Draw order: phases, then frequency offsets.
    """
    if not 0 < f_min < f_max:
        raise ValueError("need 0 < f_min < f_max")
    edges = np.geomspace(f_min, f_max, n_frequencies + 1)
    x, wq = np.polynomial.legendre.leggauss(24)
    lo, hi = np.log(edges[:-1])[:, None], np.log(edges[1:])[:, None]
    nodes = np.exp(0.5 * (hi - lo) * x + 0.5 * (hi + lo))  # ∫ S df = ∫ S f d(ln f)
    energy = np.sum(norsok_spectrum(nodes, u10, z) * nodes * wq, axis=1) * 0.5 * (hi - lo)[:, 0]
    phase = rng.uniform(0.0, 2.0 * math.pi, n_frequencies)
    freq = edges[:-1] + rng.random(n_frequencies) * np.diff(edges)
    return Gust(np.sqrt(2.0 * energy), freq, phase)


@dataclass(frozen=True)
class WindField(VaryingFlow):
    """Realised wind at the reference height: speed U(t) = U_mean + u_g(t) [m/s] and earth
    direction β_w(t) = β_mean + δβ(t) [rad] (towards, from north to east)."""

    mean_speed: float
    mean_direction: float
    gust: Gust | None
    direction_variation: GaussMarkov | None

    def _speed_variation(self):
        return self.gust


def wind_from_config(cfg, seed: int, *, heading: float = 0.0, duration: float = 0.0) -> WindField:
    """The wind of a case section ``environment.wind`` (:class:`slosh_cli.config.environment.Wind`).

    Earth direction = ``heading`` ψ₀ [rad] + ``direction_deg``. The mean speed is U(z) of
    :func:`norsok_mean_speed` at ``cfg.height`` (= U10 at the default 10 m). The gust uses the
    ``wind`` stream; the direction variation (if any) the ``wind_direction`` stream and needs the
    run ``duration`` [s].
    """
    gust = None
    if cfg.spectrum == "norsok" and cfg.speed > 0:
        gust = realise_gust(
            cfg.speed, stream_rng(seed, "wind"), z=cfg.height, n_frequencies=cfg.n_frequencies,
            f_min=cfg.f_min, f_max=cfg.f_max,
        )  # fmt: skip
    var = None
    if cfg.direction_variation_deg > 0:
        (var,) = bounded_gauss_markov(
            duration, cfg.time_constant, math.radians(cfg.direction_variation_deg),
            stream_rng(seed, "wind_direction"),
        )  # fmt: skip
    mean = norsok_mean_speed(cfg.speed, cfg.height)
    return WindField(mean, heading + math.radians(cfg.direction_deg), gust, var)


# --------------------------------------------------------------------------- loads
@dataclass(frozen=True)
class BlendermannCoefficients:
    """Blendermann (1994) parameters: transverse resistance CD_t, longitudinal resistance on the
    frontal area for head (CD_lAF(0)) and stern (CD_lAF(π)) wind, cross-force parameter δ,
    rolling-moment factor κ. All [-]."""

    cd_t: float
    cd_l_bow: float
    cd_l_stern: float
    delta: float
    kappa: float


#: Offshore supply vessel, Blendermann (1994) as tabulated in Fossen (2011) Table 8.2:
#: CD_t = 0.90, CD_lAF(0) = 0.55, CD_lAF(π) = 0.80, δ = 0.55, κ = 1.2.
OFFSHORE_SUPPLY_VESSEL = BlendermannCoefficients(0.90, 0.55, 0.80, 0.55, 1.2)


def relative_wind(nu, psi, speed, direction) -> tuple[np.ndarray, np.ndarray]:
    """Relative wind speed V_rw [m/s] and angle of attack γ_rw [rad] (Fossen 2011 §8.1):

    u_w = V_w cos(β_w − ψ), v_w = V_w sin(β_w − ψ)  (wind velocity in body axes),
    u_rw = u − u_w, v_rw = v − v_w, V_rw = √(u_rw² + v_rw²), γ_rw = −atan2(v_rw, u_rw).

    γ_rw is the angle the relative wind comes *from*, measured from the bow: 0 = head wind,
    +π/2 = from port, ±π = from astern, −π/2 = from starboard. ``nu`` body velocity (..., ≥2)
    [m/s] (only u, v are used); ``psi`` heading [rad]; ``speed`` V_w [m/s]; ``direction`` β_w
    [rad] (towards). All broadcast.
    """
    nu = np.asarray(nu, dtype=float)
    rel = np.asarray(direction, dtype=float) - np.asarray(psi, dtype=float)
    u_rw = nu[..., 0] - speed * np.cos(rel)
    v_rw = nu[..., 1] - speed * np.sin(rel)
    return np.hypot(u_rw, v_rw), -np.arctan2(v_rw, u_rw)


def blendermann_coefficients(
    gamma_rw, a_frontal: float, a_lateral: float, s_l_over_l: float = 0.0,
    coefficients: BlendermannCoefficients = OFFSHORE_SUPPLY_VESSEL,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """Blendermann (1994) load coefficients (C_X, C_Y, C_K, C_N) [-] at γ_rw [rad] (Fossen 2011
    §8.1.1):

    C_X = −CD_lAF(γ) cos γ / den,  C_Y = CD_t sin γ / den,  C_K = κ C_Y,
    C_N = [s_L/L_oa − 0.18 (|γ| − π/2)] C_Y,
    den = 1 − (δ/2)(1 − CD_l/CD_t) sin²(2γ),  CD_l = CD_lAF(γ) A_F/A_L,

    CD_lAF = CD_lAF(0) for |γ| < π/2 (wind from ahead), CD_lAF(π) otherwise. C_X refers to A_F,
    C_Y and C_K to A_L, C_N to A_L L_oa. ``s_l_over_l``: centroid of A_L forward of midship / L_oa.
    """
    g = np.asarray(gamma_rw, dtype=float)
    c = coefficients
    cd_l_af = np.where(np.cos(g) >= 0, c.cd_l_bow, c.cd_l_stern)
    cd_l = cd_l_af * a_frontal / a_lateral
    den = 1.0 - 0.5 * c.delta * (1.0 - cd_l / c.cd_t) * np.sin(2.0 * g) ** 2
    cx = -cd_l_af * np.cos(g) / den
    cy = c.cd_t * np.sin(g) / den
    gw = np.abs(np.pi - np.mod(np.pi - g, 2.0 * np.pi))  # |γ| wrapped to [0, π]
    cn = (s_l_over_l - 0.18 * (gw - 0.5 * np.pi)) * cy
    return cx, cy, c.kappa * cy, cn


def wind_load(
    v_rw,
    gamma_rw,
    *,
    a_frontal: float,
    a_lateral: float,
    length: float,
    s_l: float = 0.0,
    h_l: float = 0.0,
    coefficients: BlendermannCoefficients = OFFSHORE_SUPPLY_VESSEL,
    rho_air: float = RHO_AIR,
) -> np.ndarray:
    """Wind force and moment τ_wind [N, N m] in body axes about CO, shape (..., 6):

    τ = ½ ρ_a V_rw² [C_X A_F, C_Y A_L, 0, C_K A_L H_L, 0, C_N A_L L_oa]   (Fossen 2011 §8.1)

    ``v_rw`` [m/s], ``gamma_rw`` [rad] from :func:`relative_wind` (broadcast); ``a_frontal`` A_F,
    ``a_lateral`` A_L [m²] projected areas above water; ``length`` L_oa [m]; ``s_l`` [m] centroid
    of A_L forward of midship (CO); ``h_l`` [m] height of that centroid above the waterline
    (for the roll moment; 0 ignores it). Sign: Y > 0 to starboard, N > 0 bow to starboard,
    K > 0 starboard down.
    """
    if a_frontal <= 0 or a_lateral <= 0 or length <= 0:
        raise ValueError("projected areas and length must be positive")
    v = np.asarray(v_rw, dtype=float)
    g = np.asarray(gamma_rw, dtype=float)
    v, g = np.broadcast_arrays(v, g)
    cx, cy, ck, cn = blendermann_coefficients(g, a_frontal, a_lateral, s_l / length, coefficients)
    q = 0.5 * rho_air * v**2
    out = np.zeros(v.shape + (6,))
    out[..., 0] = q * cx * a_frontal
    out[..., 1] = q * cy * a_lateral
    out[..., 3] = q * ck * a_lateral * h_l
    out[..., 5] = q * cn * a_lateral * length
    return out
