"""What every database read from another tool needs before it is a slosh database: headings in
[0, π] (the port–starboard mirror), the infinite-frequency added mass, the motion RAOs, the main
dimensions when no hull mesh came with it, and one constructor (numpy only)."""

from __future__ import annotations

import hashlib
import math
from pathlib import Path

import numpy as np

from slosh_cli.errors import SloshInputError
from slosh_cli.vessel.hydro.conventions import MIRROR, S3
from slosh_cli.vessel.hydro.record import HydroDatabase
from slosh_cli.vessel.kinematics import rigid_body_mass_matrix

#: the roll damping (fraction of critical) added to the potential damping in the motion RAOs of
#: a database read from another tool — the default of ``slosh hydro`` (``drift_roll_damping``)
RAO_ROLL_DAMPING = 0.05


def files_sha256(paths) -> str:
    """SHA-256 over the files read (their names and bytes, in the order given)."""
    h = hashlib.sha256()
    for p in paths:
        h.update(Path(p).name.encode() + b"\0" + Path(p).read_bytes())
    return h.hexdigest()


def normalise_headings(beta, *tables, source: str = "", notes: list | None = None):
    """Headings β [rad] (any range) and their (nω, nβ, 6) tables on [0, π], sorted: a heading
    β in (π, 2π) is the mirror of 2π − β (port–starboard symmetry, F(−β) = MIRROR F(β), the
    vessel model's own assumption) and is used only where 2π − β itself is missing."""
    b = np.mod(np.asarray(beta, float), 2 * np.pi)
    b = np.where(np.isclose(b, 2 * np.pi, atol=1e-9), 0.0, b)
    direct = b <= np.pi + 1e-9
    mirrored = np.where(direct, b, 2 * np.pi - b)
    keep, order = [], []
    for k in np.argsort(mirrored, kind="stable"):
        same = [j for j in keep if abs(mirrored[j] - mirrored[k]) < 1e-7]
        if not same:
            keep.append(k)
        elif direct[k] and not direct[same[0]]:
            keep[keep.index(same[0])] = k
    keep = sorted(keep, key=lambda j: mirrored[j])
    order = np.array(keep)
    if notes is not None and np.any(~direct[order]):
        n = int(np.sum(~direct[order]))
        notes.append(f"{n} headings of {source} in (180°, 360°) mirrored to [0°, 180°]")
    out = []
    for t in tables:
        t = np.asarray(t)[:, order]
        flip = ~direct[order]
        t = np.where(flip[None, :, None], t * MIRROR[None, None, :], t)
        out.append(t)
    h = np.clip(mirrored[order], 0.0, np.pi)
    if len(h) < 2:
        raise SloshInputError(
            f"{source}: {len(h)} wave heading in [0°, 180°]; the vessel model interpolates "
            f"between headings and needs at least two"
        )
    return h, *out


def infinite_frequency_added_mass(omega, A, B, source: str, notes: list) -> np.ndarray:
    """A(∞) (6×6) when the source has none, by the Kramers–Kronig relation of the radiation
    coefficients (Kotik & Mangulis 1962; Ogilvie 1964):

        A(ω) − A(∞) = (2/π) PV∫₀^∞ B(ν) / (ν² − ω²) dν,

    with B(ν) a cubic spline through the data and B(0) = 0, and beyond ω_max the tail
    B(ω_max) (ω_max/ν)⁴; A(∞) is the median, element by element, of the values this gives at the
    frequencies in [0.3, 0.9] ω_max (noted in the provenance). On supply80 (tests/vessel/hydro/
    test_imported.py) it is within 1.5 % of the BEM's own A(∞) for heave, roll and pitch and
    within 10 % for surge, sway and yaw, whose A(ω) is still far from A(∞) at 2 rad/s. The
    memory model (Cummins) needs A(∞): give it when the source can (WAMIT PER = 0, Capytaine
    ω = ∞)."""
    order = np.argsort(omega)
    omega = np.asarray(omega, float)[order]
    A, B = np.asarray(A, float)[order], np.asarray(B, float)[order]
    top = omega.max()
    use = (omega >= 0.3 * top) & (omega <= 0.9 * top)
    if use.sum() < 3:
        use = omega < top
    if use.sum() == 0 or len(omega) < 3:
        notes.append(f"{source}: no A(inf) and too few frequencies: A at the highest taken")
        return np.array(A[np.argmax(omega)])
    from scipy.interpolate import CubicSpline  # here: scipy.interpolate is 0.1 s of every start

    spline = CubicSpline(np.concatenate([[0.0], omega]), np.concatenate([np.zeros((1, 6, 6)), B]),
                         axis=0)  # fmt: skip
    nu = np.linspace(0.0, top, 4001)
    Bn = spline(nu)
    u = np.linspace(0.0, 1.0, 2001)
    est = []
    for w, Aw in zip(omega[use], A[use], strict=True):
        Bw, dB = spline(w), spline(w, 1)
        d = (nu**2 - w**2)[:, None, None]
        near = np.abs(d) < 1e-9 * top**2
        f = np.where(near, dB / (2 * w), (Bn - Bw) / np.where(near, 1.0, d))
        i1 = np.trapezoid(f, nu, axis=0)
        i2 = Bw * math.log((top - w) / (top + w)) / (2 * w)
        i3 = B[np.argmax(omega)] * top * np.trapezoid(u**4 / (top**2 - w**2 * u**2), u)
        est.append(Aw - 2 / math.pi * (i1 + i2 + i3))
    notes.append(
        f"{source}: no A(inf); by the Kramers-Kronig relation from B(w) up to {top:.4g} rad/s "
        f"(median over {omega[use].min():.4g}-{omega[use].max():.4g} rad/s)"
    )
    return np.median(np.array(est), axis=0)


def motion_raos(omega, M, A, B, C, F, roll_damping: float = RAO_ROLL_DAMPING) -> np.ndarray:
    """First-order motion RAOs (nω, nβ, 6) in slosh's conventions (e^{+iωt}, body axes about CO):
    [−ω²(M + A) + iω(B + B_v) + C] X = F with B_v = 2ζ√(C44 (M44 + A44)) on roll (as
    ``slosh hydro``, docs/hydrodynamics.md "BEM")."""
    X = np.zeros(np.shape(F), complex)
    for i, w in enumerate(omega):
        Bv = np.zeros((6, 6))
        if roll_damping > 0 and C[3, 3] > 0:
            Bv[3, 3] = 2 * roll_damping * math.sqrt(C[3, 3] * (M[3, 3] + A[i, 3, 3]))
        H = -(w**2) * (M + A[i]) + 1j * w * (B[i] + Bv) + C
        X[i] = np.linalg.solve(H, np.asarray(F[i]).T).T
    return X


def radii_about_cog(M_RB: np.ndarray, source: str) -> np.ndarray:
    """Radii of gyration [m] about the centre of gravity (the diagonal of the rotational inertia
    there) of a rigid-body mass matrix about CO (Fossen 2011 eq. 3.44 read backwards)."""
    m = M_RB[0, 0]
    r = np.array([M_RB[1, 5], M_RB[2, 3], M_RB[0, 4]]) / m  # the entries m x_g, m y_g, m z_g
    I_g = M_RB[3:, 3:] - m * (np.dot(r, r) * np.eye(3) - np.outer(r, r))
    d = np.diag(I_g)
    if np.any(d <= 0):
        raise SloshInputError(f"{source}: the inertia about the centre of gravity is not positive")
    return np.sqrt(d / m)


def rigid_body_mass(mass: float, cog, inertia_origin) -> np.ndarray:
    """M_RB (6×6) about the origin from the mass [kg], its centre [m] and the rotational inertia
    about the origin [kg m²] (Fossen 2011 eq. 3.44 with I_O = I_g + parallel-axis term)."""
    r = np.asarray(cog, float)
    I_g = np.asarray(inertia_origin, float) - mass * (np.dot(r, r) * np.eye(3) - np.outer(r, r))
    return rigid_body_mass_matrix(mass, r, I_g)


def equivalent_dimensions(C_src, volume, cob_src, mass, cog_src, rho, g):
    """(L, B, T) [m] of the rectangular waterplane with the source's area and second moments (no
    hull mesh came with the database): A_wp = C33/(ρg), I_T, I_L from C44, C55 (Newman 1977
    §6.16, source axes z up), B = √(12 I_T/A), L = √(12 I_L/A), T = ∇/A_wp."""
    A = C_src[2, 2] / (rho * g)
    i_xx = (C_src[3, 3] + mass * g * cog_src[2]) / (rho * g) - volume * cob_src[2]
    i_yy = (C_src[4, 4] + mass * g * cog_src[2]) / (rho * g) - volume * cob_src[2]
    if not (A > 0 and i_xx > 0 and i_yy > 0):
        raise SloshInputError("the restoring matrix gives no positive waterplane area or moments")
    return math.sqrt(12 * i_yy / A), math.sqrt(12 * i_xx / A), volume / A


def assemble(
    *, name, omega, heading, A, B, A_inf, C, M_RB, F, drift, volume, cob, cog, rho, g,
    water_depth, length, beam, draught, depth, provenance, attrs=None,
) -> HydroDatabase:  # fmt: skip
    """A :class:`HydroDatabase` from arrays already in slosh's conventions (body axes about CO,
    e^{+iωt}, headings on [0, π]); mass and radii from M_RB; the motion RAOs computed."""
    order = np.argsort(omega)
    omega = np.asarray(omega, float)[order]
    A, B, F, drift = (np.asarray(x)[order] for x in (A, B, F, drift))
    if np.any(np.diff(omega) <= 0) or not np.all(omega > 0):
        raise SloshInputError(f"{provenance['database']}: frequencies repeated or not positive")
    mass = float(M_RB[0, 0])
    src = provenance["database"]
    return HydroDatabase(
        name=name, omega=omega, heading=np.asarray(heading, float), added_mass=A,
        radiation_damping=B, added_mass_inf=np.asarray(A_inf, float),
        hydrostatic_stiffness=np.asarray(C, float), rigid_body_mass=np.asarray(M_RB, float),
        excitation_force=np.asarray(F, complex),
        motion_rao=motion_raos(omega, M_RB, A, B, C, F),
        drift_force=np.real(np.asarray(drift)).astype(float),
        displaced_volume=float(volume), centre_of_buoyancy=np.asarray(cob, float),
        centre_of_gravity=np.asarray(cog, float), mass=mass,
        radii_of_gyration=radii_about_cog(M_RB, src), waterplane_area=float(C[2, 2] / (rho * g)),
        length=float(length), beam=float(beam), draught=float(draught), depth=float(depth),
        rho=float(rho), g=float(g), water_depth=float(water_depth),
        attrs={"motion_rao": f"computed by slosh: potential damping + {RAO_ROLL_DAMPING:g} of "
               f"critical roll damping", **(attrs or {})},
        provenance=provenance,
    )  # fmt: skip


def cog_to_body(cog_src) -> np.ndarray:
    """A point of the source frame (z up, y port) in slosh body axes."""
    return S3 @ np.asarray(cog_src, float)
