"""Laminar boundary-layer damping of the sloshing modes (the default ``tanks[i].damping``;
docs/tank_response.md §3.2).

A mode of small viscosity ν [m²/s] keeps its potential flow u = ∇φ outside Stokes layers of
thickness δ = √(2ν/ω) on the wetted walls and bottom. The mean dissipation per unit wetted area
under a tangential slip velocity of amplitude U_t is ½ ρ U_t² √(νω/2) (Stokes' second problem;
Lamb 1932 §345), the energy of the mode ½ ρ ∫|u|² dV, so its fraction of critical damping is

    ζ = √(ν / (2ω)) · ∮_wetted |u_t|² dS / (2 ∫_V |u|² dV)

(the energy method of Case & Parkinson 1957, J. Fluid Mech. 2, 172; Miles 1958, J. Fluid Mech.
4, 538; Keulegan 1959, J. Fluid Mech. 6, 33; Faltinsen & Timokha 2009, *Sloshing*, §6.3). The
free surface is taken clean (no surface film; the film and the contact line add damping
measured tanks show: this is a lower bound). Closed forms of the two integrals:

* **box** L × B, depth h, mode cos αx cos βy cosh k(z + h), α = pπ/L, β = qπ/B, k² = α² + β²:
  ∫|u|² = α² s_x c_y I_C + β² c_x s_y I_C + k² c_x c_y I_S, with ∫ sin², cos² over a side
  s_x, c_x (L/2, L/2; p = 0: 0, L), I_C = h/2 + sinh 2kh/(4k), I_S = sinh 2kh/(4k) − h/2;
  wetted: the bottom α² s_x c_y + β² c_x s_y, the ends x = 0, L 2(β² s_y I_C + k² c_y I_S),
  the sides y = 0, B 2(α² s_x I_C + k² c_x I_S);
* **upright cylinder** R, mode J_m(kr) cos mθ cosh k(z + h), J_m'(kR) = 0: with
  N = ∫₀^R J_m² r dr = ½R²(1 − m²/(kR)²) J_m(kR)² and c_m = ∫cos² mθ dθ (π, m = 0: 2π),
  ∫|u|² = k sinh kh cosh kh c_m N; wetted: the bottom k² c_m N, the wall
  R J_m(kR)² (π m²/R² I_C + c_m k² I_S).

A mode of the FE model is matched by its frequency: ω² = g k tanh kh gives k, and the box mode
(p, q) or the cylinder mode (m, n) nearest in k gives the integrals. Other shapes take the box of
their free surface (prismatic: length × free-surface breadth) or the cylinder of their
free-surface area (tanks of revolution), at the mean depth volume / free-surface area: an
estimate, exact for boxes and upright cylinders.
"""

from __future__ import annotations

import sys

import numpy as np
import scipy

from slosh_cli.tank.cache import arrays_cached

#: Default kinematic viscosity [m²/s] of ``tanks[i].liquid.kind``: fresh water at 20 °C
#: (1.00e-6; ITTC 2011, 7.5-02-01-03), a light crude or fuel oil at 20 °C (1.0e-5; crude oils
#: range 3e-6 to 1e-4: give ``viscosity`` for the cargo) and LNG at its boiling point
#: (liquid methane at 111 K: μ 1.18e-4 Pa s, ρ 422 kg/m³, ν 2.8e-7; NIST Webbook).
VISCOSITY = {"water": 1.0e-6, "oil": 1.0e-5, "lng": 2.8e-7}

#: mode numbers searched per direction (box) or per harmonic and radial order (cylinder)
_N_SEARCH = 40


def _ics(k, h):
    s2 = np.sinh(np.minimum(2 * k * h, 700.0)) / (4 * k)
    return h / 2 + s2, s2 - h / 2


def box_damping(omega, nu, length, breadth, depth, p, q):
    """ζ [-] of the box mode (p, q) (module docstring) at its frequency ``omega`` [rad/s] for the
    kinematic viscosity ``nu`` [m²/s]; ``length``, ``breadth``, ``depth`` [m]. Arrays broadcast;
    p = q = 0 (the constant mode) answers 0."""
    L, B, h = float(length), float(breadth), float(depth)
    p, q = np.asarray(p, float), np.asarray(q, float)
    a, b = p * np.pi / L, q * np.pi / B
    k = np.sqrt(a * a + b * b)
    ks = np.where(k > 0, k, 1.0)
    IC, IS = _ics(ks, h)
    sx, cx = np.where(p > 0, L / 2, 0.0), np.where(p > 0, L / 2, L)
    sy, cy = np.where(q > 0, B / 2, 0.0), np.where(q > 0, B / 2, B)
    vol = a * a * sx * cy * IC + b * b * cx * sy * IC + ks * ks * cx * cy * IS
    wet = (a * a * sx * cy + b * b * cx * sy + 2 * (b * b * sy * IC + ks * ks * cy * IS)
           + 2 * (a * a * sx * IC + ks * ks * cx * IS))  # fmt: skip
    om = np.maximum(np.asarray(omega, float), 1e-300)
    z = np.sqrt(nu / (2 * om)) * wet / (2 * np.where(vol > 0, vol, 1.0))
    return np.where(k > 0, z, 0.0)


def cylinder_damping(omega, nu, radius, depth, m, kr):
    """ζ [-] of the upright-cylinder mode of harmonic ``m`` and root ``kr`` of J_m' (module
    docstring) at ``omega`` [rad/s]; ``radius``, ``depth`` [m]."""
    R, h = float(radius), float(depth)
    m, kr = np.asarray(m, float), np.asarray(kr, float)
    k = kr / R
    IC, IS = _ics(k, h)
    from scipy.special import jv  # here: scipy.special is 0.1 s of every start

    J = jv(m, kr)
    cm = np.where(m > 0, np.pi, 2 * np.pi)
    N = 0.5 * R * R * (1 - m * m / (kr * kr)) * J * J
    vol = k * np.sinh(k * h) * np.cosh(k * h) * cm * N
    wet = k * k * cm * N + R * J * J * (np.pi * m * m / (R * R) * IC + cm * k * k * IS)
    om = np.maximum(np.asarray(omega, float), 1e-300)
    return np.sqrt(nu / (2 * om)) * wet / (2 * vol)


def _wavenumber(omega, h, g):
    """k [1/m] of ω² = g k tanh kh (Newton from the deep-water root)."""
    w2 = np.asarray(omega, float) ** 2
    k = np.maximum(w2 / g, 1e-12)
    k = np.maximum(k, np.sqrt(w2 / (g * h)))
    for _ in range(60):
        t = np.tanh(k * h)
        f = g * k * t - w2
        df = g * t + g * k * h * (1 - t * t)
        k = np.maximum(k - f / df, 1e-12)
    return k


def _bessel_table() -> tuple[np.ndarray, np.ndarray]:
    """(m, j'_{m,s}): the first ``_N_SEARCH`` zeros of J'_m for m = 0 … ``_N_SEARCH`` − 1
    (scipy.special.jnp_zeros: 0.3 s), through the set-up cache
    (:func:`slosh_cli.tank.cache.arrays_cached`, keyed by the count, scipy's version and this
    module's source)."""

    def compute():
        from scipy.special import jnp_zeros  # here: scipy.special is 0.1 s of every start

        ms, krs = [], []
        for m in range(_N_SEARCH):
            roots = jnp_zeros(m, _N_SEARCH)
            ms += [m] * len(roots)
            krs += list(roots)
        return {"m": np.array(ms, float), "kr": np.array(krs, float)}

    got = arrays_cached("bessel-jnp-zeros", compute, _N_SEARCH, scipy.__version__,
                        sources=(sys.modules[__name__],))  # fmt: skip
    return np.asarray(got["m"], float), np.asarray(got["kr"], float)


def mode_damping(shape, properties, omega, nu, g):
    """ζ_k [-] of the sloshing modes of natural frequencies ``omega`` (n,) [rad/s] of a tank
    (``shape`` a :mod:`slosh_cli.geometry` shape, ``properties`` its
    :class:`~slosh_cli.geometry.LiquidProperties`) for the kinematic viscosity ``nu`` [m²/s]
    (module docstring); 0 for a zero frequency."""
    w = np.asarray(omega, float)
    A = float(properties.fs_area)
    if A <= 0 or w.size == 0:
        return np.zeros(w.shape)
    h = float(properties.volume) / A
    k = _wavenumber(np.where(w > 0, w, 1.0), h, g)
    n = np.arange(_N_SEARCH + 1)
    if shape.kind == "prismatic":
        L = float(shape.length)
        B = A / L
        P, Q = np.meshgrid(n, n, indexing="ij")
        kk = np.pi * np.hypot(P / L, Q / B).ravel()
        kk[0] = np.inf  # the constant mode
        j = np.argmin(np.abs(kk[None, :] - k[:, None]), axis=1)
        z = box_damping(w, nu, L, B, h, P.ravel()[j], Q.ravel()[j])
    else:
        R = float(np.sqrt(A / np.pi))
        ms, krs = _bessel_table()
        j = np.argmin(np.abs(krs[None, :] / R - k[:, None]), axis=1)
        z = cylinder_damping(w, nu, R, h, ms[j], krs[j])
    return np.where(w > 0, z, 0.0)
