"""Reference solutions of the linear vessel equations, written out here from the arrays of the
hydrodynamic database alone (``omega``, ``heading``, ``added_mass``, ``radiation_damping``,
``hydrostatic_stiffness``, ``rigid_body_mass``, ``excitation_force``) and the formulas of
docs/vessel.md — nothing from :mod:`slosh_cli.vessel.dynamics` or :mod:`slosh_cli.coupling`, so that
the model can be checked against them (docs/validation.md, "Vessel").

Frequency domain (e^{+iωt}, unit wave amplitude at CO; the linear part of Fossen 2011 eq. 5.61
at one frequency, docs/vessel.md "Frequency domain"):

    (−ω²(M_RB + A(ω)) + iω(B(ω) + B_v + D_L) + C) X = F(ω, β),

viscous roll damping b44 = 2ζ√((I44 + A44(ω_φ)) C44) at the roll natural frequency
ω_φ = √(C44/(I44 + A44(ω_φ))) (docs/vessel.md "Viscous roll damping"). Headings β in degrees, the
database's convention (0 following, 90 travelling to starboard, 180 head); β in (180, 360) by
port–starboard symmetry of the hull, F(360° − β) = S F(β) with S the reflection y → −y (sway,
roll and yaw change sign). Units SI, body axes about CO.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline

#: the reflection y → −y acting on [surge, sway, heave, roll, pitch, yaw]
S = np.diag([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])


def interp_omega(db, table, w) -> np.ndarray:
    """A database table (nω, ...) at the frequencies ``w`` (n,) [rad/s] by linear interpolation
    in ω, each entry on its own (clamped at the ends of the grid) → (n, ...)."""
    t = np.asarray(table)
    flat = t.reshape(t.shape[0], -1)
    w = np.atleast_1d(np.asarray(w, float))
    cols = [np.interp(w, db.omega, flat[:, k].real) for k in range(flat.shape[1])]
    if np.iscomplexobj(flat):
        cols = [c + 1j * np.interp(w, db.omega, flat[:, k].imag) for k, c in enumerate(cols)]
    return np.stack(cols, axis=-1).reshape((w.size,) + t.shape[1:])


def natural_frequency(db, dof: int, inertia: float | None = None, stiffness: float | None = None):
    """Uncoupled natural frequency ω_n [rad/s] of ``dof``: the fixed point of
    ω = √(C_ii / (M_ii + A_ii(ω))) (A linear in ω). ``inertia`` [kg or kg m²] and ``stiffness``
    [N/m or N m/rad] default to the database's M_RB and C diagonal."""
    m = db.rigid_body_mass[dof, dof] if inertia is None else inertia
    c = db.hydrostatic_stiffness[dof, dof] if stiffness is None else stiffness
    w = math.sqrt(c / (m + db.added_mass[-1, dof, dof]))
    for _ in range(100):
        w = math.sqrt(c / (m + np.interp(w, db.omega, db.added_mass[:, dof, dof])))
    return w


def viscous_roll_damping(db, ratio: float, inertia=None, stiffness=None) -> float:
    """b44 = 2ζ√((I44 + A44(ω_φ)) C44) [N m s/rad] for the fraction of critical ``ratio``
    (docs/vessel.md); ``inertia`` I44 [kg m²], ``stiffness`` C44 [N m/rad] as in
    :func:`natural_frequency`."""
    i44 = db.rigid_body_mass[3, 3] if inertia is None else inertia
    c44 = db.hydrostatic_stiffness[3, 3] if stiffness is None else stiffness
    a44 = np.interp(natural_frequency(db, 3, i44, c44), db.omega, db.added_mass[:, 3, 3])
    return 2.0 * ratio * math.sqrt((i44 + a44) * c44)


def excitation(db, w, heading_deg: float) -> np.ndarray:
    """F(ω, β) [N/m, N m/m] (n, 6) complex for a heading ``heading_deg`` on the database's grid
    (0–180°) or its mirror image (180–360°: S F(360° − β)); ``w`` (n,) interpolated linearly."""
    b = float(heading_deg) % 360.0
    mirror = b > 180.0
    grid = np.degrees(db.heading)
    j = int(np.argmin(np.abs(grid - (360.0 - b if mirror else b))))
    assert abs(grid[j] - (360.0 - b if mirror else b)) < 1e-9, "heading not on the database grid"
    F = interp_omega(db, db.excitation_force[:, j, :], w)
    return F @ S if mirror else F


def rao(db, w, heading_deg: float, *, ratio: float = 0.05, linear_damping=None, b44=None):
    """Motion RAO X(ω) [m/m, rad/m] (n, 6) complex of the 6-DOF linear equation above, for the
    database mass and restoring; ``ratio`` the roll damping fraction of critical (or ``b44``
    [N m s/rad] given directly), ``linear_damping`` the diagonal D_L [N s/m, N m s/rad]."""
    w = np.atleast_1d(np.asarray(w, float))
    M, C = db.rigid_body_mass, db.hydrostatic_stiffness
    D = np.zeros((6, 6))
    D[3, 3] = viscous_roll_damping(db, ratio) if b44 is None else b44
    if linear_damping is not None:
        D = D + np.diag(linear_damping)
    A = interp_omega(db, db.added_mass, w)
    B = interp_omega(db, db.radiation_damping, w)
    ww = w[:, None, None]
    H = -(ww**2) * (M + A) + 1j * ww * (B + D) + C
    return np.linalg.solve(H, excitation(db, w, heading_deg)[..., None])[..., 0]


def linear_time_response(db, t, tau, omega_c: float, ratio: float = 0.05) -> np.ndarray:
    """Response from rest of the linear constant-coefficient model
    (M_RB + A(ω_c)) ν̇ + (B(ω_c) + B_v) ν + C η = τ(t), η̇ = ν, to the load history ``tau``
    (N, 6) [N, N m] sampled at ``t`` (N,) [s] (cubic spline between samples), by an adaptive
    Dormand–Prince 8(5,3) integration (scipy ``solve_ivp``, rtol 1e-10). Returns (N, 12) =
    [η, ν] in heading-fixed body axes (m, rad; m/s, rad/s)."""
    Mt = db.rigid_body_mass + interp_omega(db, db.added_mass, [omega_c])[0]
    Bt = interp_omega(db, db.radiation_damping, [omega_c])[0]
    Bt[3, 3] += viscous_roll_damping(db, ratio)
    C = db.hydrostatic_stiffness
    Mi = np.linalg.inv(Mt)
    f = CubicSpline(t, tau)

    def rhs(s, x):
        return np.concatenate([x[6:], Mi @ (f(s) - Bt @ x[6:] - C @ x[:6])])

    sol = solve_ivp(rhs, (t[0], t[-1]), np.zeros(12), t_eval=t, method="DOP853", rtol=1e-10,
                    atol=1e-12, max_step=0.1)  # fmt: skip
    assert sol.success, sol.message
    return sol.y.T


def to_ned(x, psi) -> np.ndarray:
    """Displacements [x, y, z, φ, θ, ψ] of a heading-fixed run (N, ≥6) with the surge/sway part
    turned to NED by the heading ψ(t) (N,) [rad] (docs/vessel.md "LF and WF")."""
    e = np.array(x[:, :6])
    c, s = np.cos(psi), np.sin(psi)
    e[:, 0] = c * x[:, 0] - s * x[:, 1]
    e[:, 1] = s * x[:, 0] + c * x[:, 1]
    return e


def complex_amplitude(t, y, w) -> np.ndarray:
    """Complex amplitude Y (e^{+iωt}: y ≈ y0 + y1 t + Re(Y e^{iωt})) of each column of ``y``
    (N, k) at ω [rad/s], least squares over ``t``; the mean and the linear trend absorb an
    offset and a slow drift of the unrestrained DOFs."""
    tc = t - t.mean()
    basis = np.column_stack([np.ones_like(t), tc, np.cos(w * t), np.sin(w * t)])
    c, *_ = np.linalg.lstsq(basis, y, rcond=None)
    return c[2] - 1j * c[3]


def extrema(t, y):
    """Times and absolute values of the interior extrema of a sampled oscillation ``y`` at
    uniform ``t``, each refined by the parabola through its three samples."""
    a = np.abs(y)
    i = np.nonzero((a[1:-1] >= a[:-2]) & (a[1:-1] > a[2:]))[0] + 1
    y0, y1, y2 = a[i - 1], a[i], a[i + 1]
    d = 0.5 * (y0 - y2) / (y0 - 2.0 * y1 + y2)
    return t[i] + d * (t[1] - t[0]), y1 - 0.25 * (y0 - y2) * d


def period_and_decrement(t, y, n: int | None = None):
    """Damped period T_d [s] and logarithmic decrement δ per period [-] of a free decay ``y``:
    successive extrema are T_d/2 apart and their ratio is e^{δ/2} (first ``n`` extrema)."""
    te, ye = extrema(t, y)
    te, ye = te[:n], ye[:n]
    return 2.0 * float(np.mean(np.diff(te))), 2.0 * float(np.mean(np.log(ye[:-1] / ye[1:])))


def oscillator(wn: float, zeta: float) -> tuple[float, float]:
    """(T_d [s], δ [-]) of the damped linear oscillator: T_d = 2π/(ω_n√(1 − ζ²)),
    δ = 2πζ/√(1 − ζ²) (the free decay x₀ e^{−ζω_n t} cos(ω_d t − ϕ))."""
    r = math.sqrt(1.0 - zeta * zeta)
    return 2.0 * math.pi / (wn * r), 2.0 * math.pi * zeta / r
