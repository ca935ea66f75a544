"""Hydrostatics of a hull mesh at any waterline, and the waterline at which it floats freely.

Pure functions of a :class:`~slosh_cli.vessel.hydro.meshes.HullSurface` (mesh frame: x fwd, y port,
z up; keel point COH = (0, 0, z_keel)). A waterline is (draft T [m], heel φ, trim θ [rad]): the
depth of COH below the free surface and the ship's roll and pitch (Fossen 2011 eq. 2.18; φ > 0
starboard down, θ > 0 bow up). Results are in the **equilibrium frame** — slosh body axes (x fwd,
y stbd, z down) aligned with the waterplane, origin CO on the free surface above COH
(:mod:`slosh_cli.vessel.hydro.meshes`); a centre of gravity is given in **keel axes**, the body axes
from COH (x fwd, y stbd, z down: (LCG, TCG, −KG)).

The polyhedron of the wetted panels is integrated exactly (:func:`slosh_cli.vessel.hydro.hull.
hydrostatics`: signed tetrahedra from CO for the volume and its centre, projected panels for the
waterplane); the restoring matrix is Newman's (1977 §6.16; WAMIT User Manual eq. 3.5). Naval-
architecture heights are vertical: KB = T − z_B, BM = I/∇ about the waterplane's centroid axes,
GM = KB + BM − KG (Faltinsen 1990 §3; the metacentric height for a further small inclination at
constant displacement).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from slosh_cli.errors import SloshInputError
from slosh_cli.vessel.hydro.conventions import S3, S6
from slosh_cli.vessel.hydro.hull import Hydrostatics, PanelMesh, hydrostatic_stiffness, hydrostatics
from slosh_cli.vessel.hydro.meshes import (
    HullSurface,
    enclosed_volume,
    max_draft,
    rotation,
    wet_surface,
)

#: largest heel and trim [rad] the equilibrium search explores
MAX_HEEL, MAX_TRIM = math.radians(80.0), math.radians(30.0)


@dataclass
class FloatingState:
    """Hydrostatics at a waterline, equilibrium frame (module docstring), SI."""

    draft: float  # T [m]: depth of COH below the free surface
    heel: float  # φ [rad]
    trim: float  # θ [rad]
    volume: float  # ∇ [m^3]
    centre_of_buoyancy: np.ndarray  # (3,) [m]
    waterplane_area: float  # [m^2]
    waterplane_centre: np.ndarray  # (2,) (x_F, y_F) [m]
    i_xx: float  # ∫ y² dA about CO [m^4]
    i_yy: float  # ∫ x² dA about CO [m^4]
    i_xy: float  # ∫ x y dA [m^4]
    bem: Hydrostatics  # the same in the BEM frame (z up, y port), for the restoring matrix

    @property
    def kb(self) -> float:
        """Height of the centre of buoyancy above COH [m] (vertical)."""
        return self.draft - float(self.centre_of_buoyancy[2])

    @property
    def bm_t(self) -> float:
        """Transverse metacentric radius I_T/∇ [m], I_T about the waterplane's centroid."""
        yf = self.waterplane_centre[1]
        return (self.i_xx - self.waterplane_area * yf**2) / self.volume

    @property
    def bm_l(self) -> float:
        """Longitudinal metacentric radius I_L/∇ [m], about the waterplane's centroid."""
        xf = self.waterplane_centre[0]
        return (self.i_yy - self.waterplane_area * xf**2) / self.volume

    def kg(self, cog_e) -> float:
        """Height above COH [m] (vertical) of a point given in the equilibrium frame."""
        return self.draft - float(np.asarray(cog_e)[2])

    def gm_t(self, cog_e) -> float:
        """Transverse GM = KB + BM_T − KG [m] for the centre of gravity ``cog_e`` (equilibrium
        frame); the solid GM, no free-surface correction."""
        return self.kb + self.bm_t - self.kg(cog_e)

    def gm_l(self, cog_e) -> float:
        """Longitudinal GM_L = KB + BM_L − KG [m]."""
        return self.kb + self.bm_l - self.kg(cog_e)

    def displacement(self, rho: float) -> float:
        """ρ∇ [kg]."""
        return rho * self.volume


def to_equilibrium_frame(cog_keel, draft: float, heel: float = 0.0, trim: float = 0.0):
    """A point in keel axes (body axes from COH, e.g. the COG (LCG, TCG, −KG)) [m] in the
    equilibrium frame of the waterline: R(φ, θ) r + (0, 0, T)."""
    return rotation(heel, trim) @ np.asarray(cog_keel, float) + np.array([0.0, 0.0, draft])


def hydrostatics_at(surface: HullSurface, draft: float, heel: float = 0.0, trim: float = 0.0):
    """:class:`FloatingState` of ``surface`` at the waterline (T [m], φ, θ [rad])."""
    wet = wet_surface(surface, draft, heel, trim)
    hs = hydrostatics(PanelMesh(wet.vertices, wet.faces, np.zeros(len(wet.faces), bool)))
    xf, yf = hs.waterplane_centre
    return FloatingState(
        draft=float(draft), heel=float(heel), trim=float(trim), volume=hs.volume,
        centre_of_buoyancy=S3 @ hs.centre_of_buoyancy, waterplane_area=hs.waterplane_area,
        waterplane_centre=np.array([xf, -yf]), i_xx=hs.i_xx, i_yy=hs.i_yy, i_xy=-hs.i_xy, bem=hs,
    )  # fmt: skip


def restoring_matrix(state: FloatingState, mass: float, cog_e, rho: float, g: float):
    """Linear restoring matrix C (6×6, hydrostatic and gravity parts) about CO in the equilibrium
    frame's body axes (z down) [N/m, N, N m/rad], for a mass [kg] with its centre ``cog_e``
    (equilibrium frame): Newman's (1977 §6.16) matrix (:func:`slosh_cli.vessel.hydro.hull.
    hydrostatic_stiffness`) turned by S6."""
    C = hydrostatic_stiffness(state.bem, mass, S3 @ np.asarray(cog_e, float), rho, g)
    return S6 @ C @ S6


def draft_for_volume(surface: HullSurface, volume: float, heel=0.0, trim=0.0) -> float:
    """The draft T [m] at which the hull displaces ``volume`` [m³] at the given heel and trim
    (bisection: ∇(T) increases with T)."""
    hi = max_draft(surface, heel, trim)
    if surface.closed:
        total = enclosed_volume(surface)
    else:
        total = hydrostatics_at(surface, hi, heel, trim).volume
    if not volume < total:
        raise SloshInputError(
            f"{surface.source}: the hull cannot displace {volume:.6g} m³: it holds "
            f"{total:.6g} m³ up to its {'deck' if surface.closed else 'rim'} (it sinks)"
        )
    lo = hi * 1e-9
    while True:  # the first draft with something wet
        try:
            hydrostatics_at(surface, lo, heel, trim)
            break
        except SloshInputError:
            lo = 2 * lo

    def f(T):
        if T >= hi:
            return total - volume
        return hydrostatics_at(surface, T, heel, trim).volume - volume

    if f(lo) >= 0:
        return lo
    from scipy.optimize import brentq  # here: scipy.optimize is 0.2-0.3 s of every start

    return brentq(f, lo, hi, xtol=1e-13 * hi, rtol=4 * np.finfo(float).eps)


def equilibrium(surface: HullSurface, mass: float, cog_keel, rho: float, *, tol: float = 1e-9):
    """The free-floating waterline of ``mass`` [kg] with its centre of gravity ``cog_keel`` (keel
    axes, (LCG, TCG, −KG)) [m] in water of density ``rho``: ρ∇ = m and the centre of buoyancy on
    the vertical through G (x_B = x_G, y_B = y_G in the equilibrium frame). Returns the
    :class:`FloatingState`. A stable equilibrium is sought: when the upright one has GM < 0 the
    search restarts heeled (the angle of loll). Residuals below ``tol`` × the hull's size."""
    cog_keel = np.asarray(cog_keel, float)
    if not mass > 0:
        raise SloshInputError(f"mass {mass!r} kg must be positive")
    size = float(np.ptp(surface.vertices, axis=0).max())
    volume = mass / rho
    T0 = draft_for_volume(surface, volume)

    def residual(q):
        T, phi, theta = q
        if abs(phi) > MAX_HEEL or abs(theta) > MAX_TRIM:
            return np.full(3, 10.0 * size)
        try:
            st = hydrostatics_at(surface, T, phi, theta)
        except SloshInputError:
            return np.full(3, 10.0 * size)
        g_e = to_equilibrium_frame(cog_keel, T, phi, theta)
        b = st.centre_of_buoyancy
        return np.array([(st.volume - volume) / st.waterplane_area, b[0] - g_e[0], b[1] - g_e[1]])

    starts = [np.array([T0, 0.0, 0.0])]
    side = math.copysign(1.0, cog_keel[1]) if cog_keel[1] != 0 else 1.0
    starts += [np.array([T0, side * a, 0.0]) for a in (0.3, 0.6, -0.3)]
    best = None
    from scipy.optimize import root  # here: scipy.optimize is 0.2-0.3 s of every start

    for q0 in starts:
        sol = root(residual, q0, method="hybr", options={"xtol": 1e-13})
        if not np.all(np.abs(residual(sol.x)) < tol * size):
            continue
        st = hydrostatics_at(surface, *sol.x)
        g_e = to_equilibrium_frame(cog_keel, *sol.x)
        stable = st.gm_t(g_e) > 0 and st.gm_l(g_e) > 0
        if stable:
            return st
        best = best or st
    if best is not None:
        return best  # an unstable equilibrium only (GM < 0 at every one found)
    raise SloshInputError(
        f"{surface.source}: no floating equilibrium found for mass {mass:.6g} kg with the centre "
        f"of gravity at LCG {cog_keel[0]:g} m, TCG {cog_keel[1]:g} m, KG {-cog_keel[2]:g} m "
        f"(heel within ±{math.degrees(MAX_HEEL):g}°, trim within ±{math.degrees(MAX_TRIM):g}°)"
    )
