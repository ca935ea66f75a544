"""Coupled ship–tank analysis in the frequency domain (``slosh rao``; docs/coupling.md §7).

The same linear model as the time stepper, for harmonic motion X(t) = Re(X̂ e^{iωt}) (e^{+iωt},
as the hydrodynamic database): a tank's rigid accelerations are q̂ = (−ω² S_a + S_x) X̂
(:func:`slosh_cli.tank.interface.motion_maps`), its modes respond as
η̂ = Γ q̂ / (λ − ω² + 2iζ ω_k ω), and its load on the ship is

    τ̂_T = H(ω) X̂,
    H(ω) = T_b Σ_c [C_η,c diag(1/(λ − ω² + 2iζωω_k)) Γ_c + C_q,c] S_c (−ω² S_a + S_x),

(compressible or full tanks: p̂ = (K − ω² M)⁻¹ B S q̂ by a sparse solve per frequency). Written as
a mechanical impedance, −H(ω) = −ω² A_T(ω) + iω B_T(ω) + C_T: C_T = −H(0) the tank's static
restoring (weight moment and free-surface effect), A_T = Re(H − H(0))/ω² its frequency-dependent
"added mass", B_T = −Im H/ω its damping (from ``tanks[i].damping``). The coupled RAO solves

    [−ω²(M_dry + A(ω)) + iω(B(ω) + B_v + D_L) + G_dry − H(ω)] X̂ = F(ω, β),

and the frozen-liquid RAO the same with the loaded ship and no H (the uncoupled comparison of
the time domain). Coupled natural frequencies: the undamped generalised eigenproblem of the ship
and the tanks' sloshing modes (below 3 ω_max; the modes above enter quasi-statically, through
their static residual), with A(ω) iterated to each frequency; the rigid modes of the
unrestrained DOFs (ω² = 0 to round-off) are no natural frequency. Spectral statistics for the
case's sea state (:mod:`slosh_cli.runs.spectral`): response spectra
S_X = Σ_θ w_θ |X̂(ω, β + θ)|² S(ω) on a quadrature grid of their own, refined round every
coupled natural frequency (independent of the RAO grid), σ, the significant single (2σ) and
double (4σ) amplitudes, T_z = 2π √(m₀/m₂) and the most probable maxima σ √(2 ln(T / T_z)) over
the case's duration and over 3 h (Rayleigh; Ochi 1998 §8). The default frequencies reach every
tank's first forced sloshing mode, beyond the database's range with the ship's coefficients
held at its last frequency (a warning says so).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from slosh_cli.errors import SloshInputError
from slosh_cli.fem.linalg import Factor
from slosh_cli.io.validity import rao_validity
from slosh_cli.kernels.tank_set import TankSet
from slosh_cli.models.coupled import CoupledSetup, build_coupled, integrator_of, mass_bookkeeping
from slosh_cli.models.vessel import params_from_case, peak_frequency, ship_attrs
from slosh_cli.runs.points import rao_points
from slosh_cli.runs.spectral import quadrature_omega, sea_headings, spectral_statistics
from slosh_cli.tank.interface import load_map, motion_maps
from slosh_cli.vessel.dynamics import excitation_transfer, interp_matrix

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
#: an eigenvalue ω² below RIGID_TOL times the largest is a rigid mode (round-off of 0)
RIGID_TOL = 1e-10
#: the default grid reaches FIRST_MODE_MARGIN times each tank's highest excited sloshing mode
FIRST_MODE_MARGIN = 1.25
#: an excited sloshing mode: a sloshing mass of at least this fraction of the liquid's mass
EXCITED_MASS = 0.05


# --------------------------------------------------------------------------- tank coefficients
#: the largest complex output block of one batch of frequencies [bytes] (:func:`coupled_raos`)
BLOCK_BYTES = 32 * 2**20


def _modal_response(st, omega):
    """diag(1/(λ − ω² + 2iζω_kω)) (…, n_m) of a modal component (its stepper ``st``: λ and 2ζω_k
    of :class:`~slosh_cli.kernels.modal_newmark.ModalNewmark`) at the frequencies ``omega``
    (scalar or (nω,)) [rad/s]; the zero mode answers 0."""
    zero = st.model.zero
    lam = st.lam
    w = np.asarray(omega, float)[..., None]
    den = lam - w**2 + 1j * st.two_zw * w
    # exactly at an undamped mode the coupled response is finite but H is not: keep it finite
    tiny = 1e-12 * np.maximum(lam, 1e-300)
    den = np.where(np.abs(den) < tiny, tiny, den)
    return np.where(zero, 0.0, 1.0 / np.where(zero, 1.0, den))


class TankResponse:
    """Frequency-domain response of one tank (a started :class:`TankRun`), every method for a
    batch of frequencies ``omega`` (nω,) [rad/s] at once: ``q_hat(ω)`` the tank-axes
    accelerations per unit ship motion, ``component_amplitudes(ω, Q)`` the complex component
    amplitudes, ``apply(name, amps)`` the named outputs of those, ``load(ω)`` the 6 × 6 H(ω) of
    the module docstring (body axes about CO). The sloshing damping is the run's (its modal
    steppers', ``tanks[i].damping``)."""

    def __init__(self, run, g: float):
        self.run = run
        self.S_a, self.S_x = motion_maps(run.model.position, g, 6)
        self.T_b = load_map(run.model.position)

    def q_hat(self, omega) -> np.ndarray:
        """q̂ per unit X̂, −ω² S_a + S_x: (nω, 6, 6) for ``omega`` (nω,), (6, 6) for a scalar."""
        w = np.asarray(omega, float)[..., None, None]
        return -(w**2) * self.S_a + self.S_x

    def component_amplitudes(self, omega, Qm: np.ndarray) -> list:
        """Per component: (η̂ or p̂ (nω, n, k), q̂_c (nω, 6, k)) for tank-axes accelerations
        ``Qm`` (nω, 6, k: k right-hand sides at each of the frequencies ``omega`` (nω,))."""
        r = self.run
        w = np.atleast_1d(np.asarray(omega, float))
        out = []
        for c, st in zip(r.comps, r.steppers, strict=True):
            qc = c.S @ Qm
            if r.solver == "modal":
                eta = _modal_response(st, w)[:, :, None] * (st.model.gamma @ qc)
                out.append((eta, qc))
            else:
                p = [_direct_solve(c.fe, st, wi, c.fe.B @ q) for wi, q in zip(w, qc, strict=True)]
                out.append((np.array(p).reshape(w.size, c.fe.n, qc.shape[-1]), qc))
        return out

    def apply(self, name: str, amps: list) -> np.ndarray:
        """Σ_c of the output ``name`` ("load", "probe", "wprobe", "fs", "wall") of the component
        amplitudes (nω × n_out × k)."""
        r = self.run
        total = None
        for ci, (a, qc) in enumerate(amps):
            if r.solver == "modal":
                P = r.projections[ci][name]
                v = _stacked_product(P.eta, a)
                if P.q is not None:
                    v = v + P.q @ qc
            else:
                op = self._direct_ops(name)[ci]
                v = _stacked_product(op, a)
            total = v if total is None else total + v
        return total

    def _direct_ops(self, name: str) -> list:
        post = self.run.post
        return {"load": post.load_ops, "probe": post.probe_ops, "wprobe": post.wall_probe_ops,
                "fs": post.fs_ops, "wall": post.wall_ops}[name]  # fmt: skip

    def n_rows(self) -> int:
        """The largest number of rows of an output (the free surface's or the walls' nodes) or,
        of a direct tank, of its pressure solution (its DOFs): what one frequency takes per
        right-hand side."""
        r = self.run
        if r.solver == "modal":
            return max([P.eta.shape[0] for ops in r.projections for P in ops.values()] + [6])
        names = ("load", "probe", "wprobe", "fs", "wall")
        rows = [op.shape[0] for name in names for op in self._direct_ops(name)]
        return max(rows + [c.fe.n for c in r.comps] + [6])

    def load(self, omega) -> np.ndarray:
        """H(ω) (nω × 6 × 6 complex for ``omega`` (nω,), 6 × 6 for a scalar): the tank's load on
        the ship [N, N m] per unit ship motion amplitude [m, rad], body axes about CO."""
        w = np.atleast_1d(np.asarray(omega, float))
        H = self.T_b @ self.apply("load", self.component_amplitudes(w, self.q_hat(w)))
        return H if np.ndim(omega) else H[0]


def _stacked_product(M, a: np.ndarray) -> np.ndarray:
    """M @ a[i] for every frequency i of ``a`` (nω × m × k) as one product of M (n × m, dense or
    sparse) with the columns of every frequency side by side (m × nω k); a complex ``a`` times
    a real dense M as one real product with [Re a, Im a] (m × 2 nω k): numpy's own product would
    first copy M to complex (the free-surface projection of the baseline tank is 1 785 × 473).
    Returns nω × n × k."""
    nw, m, k = a.shape
    A = a.transpose(1, 0, 2).reshape(m, nw * k)
    if np.iscomplexobj(A) and not sp.issparse(M) and not np.iscomplexobj(M):
        V = M @ np.concatenate([A.real, A.imag], axis=1)
        V = V[:, : nw * k] + 1j * V[:, nw * k :]
    else:
        V = np.asarray(M @ A)
    return V.reshape(V.shape[0], nw, k).transpose(1, 0, 2)


def _direct_solve(fe, stepper, omega, F):
    """p̂ = (K − ω² M)⁻¹ F (a full incompressible tank: the static solve)."""
    if stepper.static:
        return stepper.solver.solve(F)
    A = (sp.csr_matrix(fe.K) - omega**2 * sp.csr_matrix(fe.M)).tocsc()
    factor = Factor(A)
    F = np.asarray(F, complex)
    return factor.solve(F.real) + 1j * factor.solve(F.imag)


def tank_coefficients(responses, omega, H=None) -> dict:
    """The tanks' 6 × 6 coefficients at the frequencies ``omega`` (nω,) [rad/s], summed over
    tanks, body axes about CO: ``H`` (nω, 6, 6) complex (given: the sum of the tanks'
    ``load(omega)`` already computed), and the impedance split −H = −ω² A_T + iω B_T + C_T:
    ``A_T`` (nω, 6, 6) [kg, kg m, kg m²], ``B_T`` [kg/s …], ``C_T`` (6, 6) [N/m, N, N m/rad]
    (static)."""
    w = np.atleast_1d(np.asarray(omega, float))
    H0 = np.zeros((6, 6), complex)  # a ship without tanks: no tank coefficients
    for t in responses:
        H0 = H0 + t.load(0.0)
    if H is None:
        H = np.zeros((w.size, 6, 6), complex)
        for t in responses:
            H = H + t.load(w)
    C_T = -np.real(H0)
    A_T = np.real(H - H0) / np.where(w > 0, w, np.inf)[:, None, None] ** 2
    B_T = -np.imag(H) / np.where(w > 0, w, np.inf)[:, None, None]
    return {"H": H, "A_T": A_T, "B_T": B_T, "C_T": C_T}


# --------------------------------------------------------------------------- RAOs
def ship_impedance(p, omega) -> np.ndarray:
    """−ω²(M_RB + A(ω)) + iω(B(ω) + B_v + D_L) + G (nω × 6 × 6 complex) of vessel parameters
    ``p`` at the frequencies ``omega`` (nω,) [rad/s] (database A, B interpolated at ω; constant
    A_c, B_c without a database)."""

    w = np.atleast_1d(np.asarray(omega, float))
    if p.db is not None:
        a = interp_matrix(p.db.omega, p.db.added_mass, w)
        b = interp_matrix(p.db.omega, p.db.radiation_damping, w)
    else:
        a, b = p.A_c, p.B_c
    w = w[:, None, None]
    return -(w**2) * (p.M_RB + a) + 1j * w * (b + p.B_v + p.D_L) + p.G


def _solve_free(Z, F, free):
    """X of Z X = F on the free DOFs, 0 on the others, at every frequency: Z (nω, 6, 6), F
    (nω, nβ, 6) — every heading's right-hand side in one solve."""
    X = np.zeros(F.shape, complex)
    f = np.asarray(free, bool)
    Zf = Z[:, f][:, :, f]
    X[..., f] = np.linalg.solve(Zf, F[..., f].transpose(0, 2, 1)).transpose(0, 2, 1)
    return X


def _frequency_blocks(n: int, size: int):
    """Slices of at most ``size`` of range(n)."""
    size = max(1, int(size))
    return [slice(i, min(i + size, n)) for i in range(0, n, size)]


@dataclass
class RAOResult:
    """Frequency-domain results (docs/coupling.md §7): ``omega`` (nω,) rad/s; ``heading`` (nβ,)
    rad (relative wave direction); ``coupled``, ``frozen`` (nω, nβ, 6) complex RAOs [m/m, rad/m]
    (e^{+iωt}, per unit wave amplitude at CO); ``tanks``: per tank name {output: (nω, nβ, n)
    complex per unit wave amplitude}; ``coefficients``: :func:`tank_coefficients`;
    ``natural``: list of coupled natural frequencies (dicts); ``statistics``: spectral values
    for the case's sea state."""

    omega: np.ndarray
    heading: np.ndarray
    coupled: np.ndarray
    frozen: np.ndarray
    tanks: dict = field(default_factory=dict)
    coefficients: dict = field(default_factory=dict)
    natural: list = field(default_factory=list)
    statistics: dict = field(default_factory=dict)
    attrs: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)
    validity: dict = field(default_factory=dict)  # per tank: io.validity.frequency_validity
    #: RAOs of ``outputs.points`` {quantity: (nω, nβ, point[, 3]) complex} (runs/points.py)
    points: dict = field(default_factory=dict)


def _dry(setup):
    """The dry ship's parameters (an uncoupled case's all the same)."""
    if setup.coupled:
        return setup.p
    return mass_bookkeeping(setup.case, setup.p_loaded, setup.runs, setup.tanks.g)[0]


def coupled_raos(setup, omega, headings, natural: bool = True, block: int = 0) -> RAOResult:
    """Coupled and frozen-liquid RAOs of a coupled case's models (:func:`build_coupled`) at the
    frequencies ``omega`` [rad/s] and relative wave headings ``headings`` [rad], with the tanks'
    responses per unit wave amplitude: probe elevation [m/m], wall-probe pressure [Pa/m], base
    shear [N/m], overturning moment [N m/m] and the load on the vessel [N/m, N m/m]. Above the
    database's highest frequency the ship's A, B and wave excitation are held at their values
    there (:func:`omega_range` warns); ``natural``: also the coupled natural frequencies.
    The frequencies go in batches (every product and solve of a batch at once), of ``block``
    frequencies or, by default, as many as keep a batch's largest output under
    :data:`BLOCK_BYTES`."""

    p_dry = _dry(setup)
    g = setup.tanks.g
    _, p_frozen, _ = mass_bookkeeping(setup.case, setup.p_loaded, setup.runs, g)
    resp = [TankResponse(r, g) for r in setup.runs]
    w = np.atleast_1d(np.asarray(omega, float))
    beta = np.atleast_1d(np.asarray(headings, float))
    nw, nb = w.size, beta.size
    Xc = np.zeros((nw, nb, 6), complex)
    Xf = np.zeros((nw, nb, 6), complex)
    H = np.zeros((nw, 6, 6), complex)  # the tanks' loads per unit ship motion
    tank_out = {r.model.name: {} for r in setup.runs}
    free = p_dry.free
    db = p_dry.db
    # frequencies in batches: the largest output of a batch (the free surface's or the walls'
    # nodes × its frequencies × the headings, with its real and imaginary parts and one copy)
    rows = max([t.n_rows() for t in resp] + [6])
    for sl in _frequency_blocks(nw, block or BLOCK_BYTES // (64 * rows * nb)):
        wb = w[sl]
        m = wb.size
        if db is not None:
            # held at the database's last frequency above it (A, B: interp_matrix clamps)
            wf = np.repeat(np.minimum(wb, float(db.omega[-1])), nb)
            F = excitation_transfer(db, wf, np.tile(beta, m)).reshape(m, nb, 6)
        else:
            F = np.zeros((m, nb, 6), complex)
        for t in resp:
            H[sl] += t.load(wb)
        Xc[sl] = _solve_free(ship_impedance(p_dry, wb) - H[sl], F, free)
        Xf[sl] = _solve_free(ship_impedance(p_frozen, wb), F, free)
        for t in resp:
            Qm = t.q_hat(wb) @ Xc[sl].transpose(0, 2, 1)  # m × 6 × nβ
            amps = t.component_amplitudes(wb, Qm)
            loads = t.apply("load", amps)  # tank axes, m × 6 × nβ
            out = {
                "base_shear": loads[:, :2],
                "overturning_moment": loads[:, 3:5],
                "load_on_vessel": t.T_b @ loads,
            }
            if len(t.run.post.probe_xy):
                out["probe_elevation"] = t.apply("probe", amps)
            if len(t.run.post.wall_probe_xyz):
                out["wall_probe_pressure"] = t.apply("wprobe", amps)
            out["wall_pressure_max"] = np.abs(t.apply("wall", amps)).max(axis=1)[:, None, :]
            fs = t.apply("fs", amps)
            if fs.shape[1]:  # a closed full tank has no free surface
                out["free_surface_max"] = np.abs(fs).max(axis=1)[:, None, :]
            dest = tank_out[t.run.model.name]
            for k, v in out.items():
                dest.setdefault(k, np.zeros((nw, nb, v.shape[1]), complex))[sl] = v.transpose(
                    0, 2, 1
                )
    coeff = tank_coefficients(resp, w, H)
    res = RAOResult(w, beta, Xc, Xf, tank_out, coeff)
    if natural:
        res.natural = natural_frequencies(p_dry, resp, w[-1])
    return res


# --------------------------------------------------------------------------- eigenvalues
def natural_frequencies(p, responses, omega_max: float, max_iter: int = 30) -> list[dict]:
    """Undamped coupled natural frequencies [rad/s] of the ship (free DOFs) with its tanks'
    sloshing modes up to ``omega_max`` (module docstring). Each entry: ``omega``, ``period``,
    ``dominant`` (the ship DOF or tank mode with the largest share of the mode's kinetic
    energy), ``ship_share`` (that share of the ship's DOFs). A(ω) is iterated per mode."""

    free = np.nonzero(p.free)[0]
    cut = 3.0 * omega_max
    parts = []  # per component: (T_b Cη_kept, Γ_kept S_c (S_a, S_x), λ_kept, Cq_eff, label)
    for t in responses:
        r = t.run
        if r.solver != "modal":
            continue
        for ci, (c, st) in enumerate(zip(r.comps, r.steppers, strict=True)):
            mm = st.model
            P = r.projections[ci]["load"]
            Gs = mm.gamma @ c.S
            if Gs.shape[0] == 0:  # a closed full tank: a constant inertia, no mode of its own
                continue
            coupling = np.abs(Gs @ t.S_a[:, free]).max(axis=1) + np.abs(Gs @ t.S_x[:, free]).max(
                axis=1
            )
            seen = coupling > 1e-9 * max(coupling.max(), 1e-300)  # modes the ship can excite
            keep = (~mm.zero) & seen & (np.sqrt(np.maximum(mm.omega2, 0)) < cut)
            drop = (~mm.zero) & seen & ~keep
            Cq = (P.q if P.q is not None else 0.0) + (P.eta[:, drop] / mm.omega2[drop]) @ mm.gamma[
                drop
            ]
            Ce = t.T_b @ P.eta[:, keep]
            Gs = Gs[keep]
            parts.append((Ce, Gs @ t.S_a, Gs @ t.S_x, mm.omega2[keep],
                          t.T_b @ Cq @ c.S @ t.S_a, t.T_b @ Cq @ c.S @ t.S_x,
                          r.model.name, r.model.density))  # fmt: skip
    # quasi-static (direct) tanks enter through H(0)
    static = [t for t in responses if t.run.solver != "modal"]

    def matrices(w):
        if p.db is not None:
            A = interp_matrix(p.db.omega, p.db.added_mass, w)
        else:
            A = p.A_c
        Ms = p.M_RB + A
        Ks = np.array(p.G, float)
        for t in static:  # −H(ω) = −H(0) − ω² (H(ω) − H(0))/ω²
            H0 = np.real(t.load(0.0))
            Ks = Ks - H0
            Ms = Ms + (np.real(t.load(w)) - H0) / max(w * w, 1e-12)
        nm = sum(len(pt[3]) for pt in parts)
        n = len(free) + nm
        M = np.zeros((n, n))
        K = np.zeros((n, n))
        nf = len(free)
        M[:nf, :nf] = Ms[np.ix_(free, free)]
        K[:nf, :nf] = Ks[np.ix_(free, free)]
        o = nf
        for Ce, GSa, GSx, lam, CqSa, CqSx, *_ in parts:
            k = len(lam)
            M[:nf, :nf] -= CqSa[np.ix_(free, free)]
            K[:nf, :nf] -= CqSx[np.ix_(free, free)]
            K[:nf, o : o + k] = -Ce[free]
            M[o : o + k, :nf] = -GSa[:, free]
            K[o : o + k, :nf] = -GSx[:, free]
            M[o : o + k, o : o + k] = np.eye(k)
            K[o : o + k, o : o + k] = np.diag(lam)
            o += k
        return M, K

    import scipy.linalg as sl

    def eig(w):
        M, K = matrices(w)
        lam, V = sl.eig(K, M)
        lam = np.real(lam)
        # the rigid modes of the free DOFs without restoring (surge, sway, yaw) are λ = 0 to
        # round-off: no natural frequency (a period of 1e9 s is not a mode)
        big = np.nanmax(np.abs(lam[np.isfinite(lam)])) if np.isfinite(lam).any() else 0.0
        ok = np.isfinite(lam) & (lam > RIGID_TOL * big)
        return np.sqrt(lam[ok]), V[:, ok], M

    w0 = omega_max / 2
    om, V, M = eig(w0)
    order = np.argsort(om)
    om, V = om[order], V[:, order]
    out = []
    nf = len(free)
    for j in range(len(om)):
        if om[j] > omega_max:
            break
        w = om[j]
        v = V[:, j]
        if p.db is not None:
            for _ in range(max_iter):  # A(ω) at the mode's own frequency
                om2, V2, M = eig(w)
                k = int(np.argmin(np.abs(om2 - w)))
                if abs(om2[k] - w) < 1e-10 * w:
                    v = V2[:, k]
                    break
                w, v = om2[k], V2[:, k]
        # kinetic-energy shares: ship ½ M_ii |v_i|², mode k ½ |v_k|² / (ρ λ_k)
        # (slosh_cli.models.energy)
        e_ship = np.abs(v[:nf]) ** 2 * np.abs(np.diag(M[:nf, :nf]))
        o, e_tank = nf, []
        for *_, lam, _, _, name, rho in [(pt[3], pt[4], pt[5], pt[6], pt[7]) for pt in parts]:
            k = len(lam)
            e_tank.append((float((np.abs(v[o : o + k]) ** 2 / (rho * lam)).sum()), name))
            o += k
        tot = e_ship.sum() + sum(e for e, _ in e_tank)
        share = float(e_ship.sum() / tot) if tot > 0 else 0.0
        if share >= 0.5 or not e_tank:
            dom = DOFS[free[int(np.argmax(e_ship))]]
        else:
            dom = f"sloshing in {max(e_tank)[1]}"
        if not any(abs(w - q["omega"]) < 1e-9 * w for q in out):
            out.append({"omega": float(w), "period": 2 * math.pi / float(w), "dominant": dom,
                        "ship_share": share})  # fmt: skip
    out.sort(key=lambda q: q["omega"])
    return out


# --------------------------------------------------------------------------- statistics
# spectral_statistics, sea_headings: slosh_cli.runs.spectral (imported above)


def sloshing_masses(run) -> list[tuple[float, np.ndarray]]:
    """Per forced sloshing mode of a modal tank ``run``: (ω_k [rad/s], its sloshing mass in
    surge and sway [kg]) — the load of the mode's static response to a unit tank-axes
    acceleration, |L_jk Γ_kj| / λ_k (the m_n of the equivalent mechanical model; Graham &
    Rodriguez 1952, Ibrahim 2005 §6.2)."""
    out = []
    if run.solver != "modal":
        return out
    for ci, (c, st) in enumerate(zip(run.comps, run.steppers, strict=True)):
        mm = st.model
        live = (~mm.zero) & (mm.omega2 > 0)
        if not live.any():
            continue
        L = run.projections[ci]["load"].eta[:2][:, live]  # F_x, F_y rows
        Gs = (mm.gamma @ c.S)[live][:, :2]  # surge, sway columns
        m = np.abs(L.T * Gs) / mm.omega2[live][:, None]
        out += list(zip(np.sqrt(mm.omega2[live]).tolist(), m, strict=True))
    return out


def _excited_modes(setup, frac: float = EXCITED_MASS) -> dict:
    """{tank name: (its lowest forced sloshing frequency, its highest excited one) [rad/s]}:
    excited = a sloshing mass (:func:`sloshing_masses`) of at least ``frac`` of the liquid's
    mass in surge or sway."""
    out = {}
    for r in setup.runs:
        modes = sloshing_masses(r)
        if not modes:
            continue
        w = np.array([m[0] for m in modes])
        big = np.array([m[1].max() for m in modes]) >= frac * r.model.mass
        out[r.model.name] = (float(w.min()), float(w[big].max() if big.any() else w.min()))
    return out


def _lowest_modes(setup) -> dict:
    """{tank name: its lowest forced sloshing frequency [rad/s]} (modal tanks)."""
    return {n: lo for n, (lo, _) in _excited_modes(setup).items()}


def omega_range(setup) -> tuple[float, float, list[str]]:
    """(lo, hi [rad/s], warnings) of ``slosh rao``'s default frequencies: the database's range,
    extended to :data:`FIRST_MODE_MARGIN` times each tank's highest excited sloshing mode
    (:func:`_excited_modes`: a sloshing mass of at least 5 % of the liquid) above it, with a
    warning that the ship's coefficients are held there (lumped: up to twice the tanks' third
    sloshing frequency)."""
    p = setup.p
    first = {n: hi for n, (_, hi) in _excited_modes(setup).items()}
    if p.db is None:
        extra = []
        for r in setup.runs:
            if r.solver == "modal":
                for st in r.steppers:
                    lam = st.model.omega2[~st.model.zero]
                    extra += list(np.sqrt(np.sort(lam)[:3]))
        return 0.05, 2.0 * max(extra + [1.0]), []
    lo, top = float(p.db.omega[0]), float(p.db.omega[-1])
    hi = max([top] + [FIRST_MODE_MARGIN * w for w in first.values()])
    notes = []
    if hi > top * (1 + 1e-12):
        above = ", ".join(f"{n!r} up to {w:.4g} rad/s" for n, w in first.items()
                          if w * FIRST_MODE_MARGIN > top)  # fmt: skip
        notes.append(
            f"frequency range extended to {hi:.4g} rad/s, above the hydrodynamic database's "
            f"{top:.4g} rad/s, to cover the tanks' excited sloshing modes ({above}): there the "
            f"ship's added mass, radiation damping and wave excitation are held at their values "
            f"at {top:.4g} rad/s (an extrapolation; the tanks' own coefficients are exact)"
        )
    return lo, hi, notes


def default_omega(setup, n: int = 200) -> np.ndarray:
    """A frequency grid for ``slosh rao``: n points over :func:`omega_range`."""
    lo, hi, _ = omega_range(setup)
    return np.linspace(lo, hi, n)


def _coverage_warnings(setup, w) -> list[str]:
    """Warnings for a grid ``w`` [rad/s] that leaves out a tank's lowest forced sloshing mode."""
    out = []
    for name, wk in _lowest_modes(setup).items():
        if not (w[0] <= wk <= w[-1]):
            out.append(
                f"tank {name!r}: its first sloshing mode ({wk:.4g} rad/s) lies outside the "
                f"frequencies {w[0]:.4g} to {w[-1]:.4g} rad/s: its resonance is not in the RAOs"
            )
    return out


def _undamped_warnings(case) -> list[str]:
    return [
        f"tanks[{i}].damping: 0 (an inviscid liquid): the statistics of tank {t.name!r} and of "
        "the ship near its sloshing modes depend on the quadrature grid (undamped poles); leave "
        "'damping' out for the liquid's viscous damping"
        for i, t in enumerate(case.tanks)
        if t.damping == 0.0
    ]


def rao_case(case, omega=None, headings_deg=None, base_dir=None, n_omega: int = 200,
             refine: float = 1.0) -> RAOResult:  # fmt: skip
    """The frequency-domain analysis of a case with a vessel (and tanks): coupled and
    frozen-liquid RAOs at ``omega`` [rad/s] (default :func:`default_omega` with ``n_omega``
    points) and at the case's
    wave direction with its spreading bins plus ``headings_deg`` [deg, relative to the bow],
    the tanks' responses per unit wave amplitude and coefficients, the coupled natural
    frequencies and the spectral statistics of the case's sea state — integrated on their own
    grid (:func:`slosh_cli.runs.spectral.quadrature_omega` over :func:`omega_range`, refined
    round every coupled natural frequency; ``refine`` multiplies its points), not on ``omega``.
    Raises SloshInputError for a case without a vessel."""

    if case.vessel is None:
        raise SloshInputError("slosh rao needs a 'vessel:' (the tanks alone have no RAO)")
    setup = build_coupled(case, base_dir) if case.tanks else _ship_only_setup(case)
    lo, hi, notes = omega_range(setup)
    w = np.linspace(lo, hi, n_omega) if omega is None else np.asarray(omega, float)
    hs = []
    env = case.environment
    if env is not None and env.waves is not None:
        if env.waves.spectrum == "regular":
            hs.append(math.radians(env.waves.direction_deg))
        else:
            hs.extend(sea_headings(case)[0].tolist())
    hs.extend(math.radians(h) for h in (headings_deg or []))
    if not hs:
        hs = [math.pi / 2]
    hs = np.unique(np.round(np.asarray(hs, float), 12))
    res = coupled_raos(setup, w, hs)
    res.points = rao_points(case, res)
    top = float(setup.p.db.omega[-1]) if setup.p.db is not None else math.inf
    res.warnings = list(notes) if omega is None else []
    if omega is not None and w[-1] > top * (1 + 1e-12):
        res.warnings.append(
            f"frequencies above the hydrodynamic database's {top:.4g} rad/s (up to "
            f"{w[-1]:.4g}): there the ship's added mass, radiation damping and wave excitation "
            f"are held at their values at {top:.4g} rad/s (an extrapolation)"
        )
    res.warnings += _coverage_warnings(setup, w)
    if env is not None and env.waves is not None and env.waves.spectrum != "regular":
        poles = [q["omega"] for q in res.natural]
        if omega is not None:
            resp = [TankResponse(r, setup.tanks.g) for r in setup.runs]
            poles = [q["omega"] for q in natural_frequencies(_dry(setup), resp, hi)]
        wq = quadrature_omega(lo, hi, poles, refine)
        quad = coupled_raos(setup, wq, hs, natural=False)
        quad.points = rao_points(case, quad)
        res.statistics = spectral_statistics(quad, case)
        res.warnings += _undamped_warnings(case)
    res.validity, validity_warnings = rao_validity(res.statistics, case, setup.runs)
    res.warnings += validity_warnings
    res.attrs = {"coupled_case": bool(case.simulation.coupled), "n_tanks": len(case.tanks),
                 **ship_attrs(setup.p_loaded)}  # fmt: skip
    if res.points:
        res.attrs["point_names"] = list(case.outputs.points)
    return res


def _ship_only_setup(case):
    """A :class:`CoupledSetup` of a ship without tanks (coupled = frozen)."""

    p = params_from_case(case, omega_peak=peak_frequency(case))
    return CoupledSetup(case, p, p, [], TankSet([], case.simulation.dt, 9.81), integrator_of(case),
                        True, {}, {}, p)  # fmt: skip


#: the statistics of ``slosh rao --json`` and its table, in that order (slosh_cli.runs.spectral)
STAT_KEYS = ("rms", "significant_amplitude", "significant_double_amplitude",
             "zero_crossing_period", "mpm_duration", "mpm_3h")  # fmt: skip

#: units of the tank outputs in the statistics (SI)
TANK_UNITS = {"probe_elevation": "m", "free_surface_max": "m", "wall_probe_pressure": "Pa",
              "wall_pressure_max": "Pa", "base_shear": "N", "overturning_moment": "N m",
              "load_on_vessel": "N, N m"}  # fmt: skip


def summary_statistics(st: dict) -> dict:
    """The sea-state statistics (:func:`slosh_cli.runs.spectral.spectral_statistics`) as plain
    numbers: ``coupled`` and ``frozen`` {DOF: {key: value}} (m or deg; ``zero_crossing_period``
    s), ``tanks`` {tank: {output: {"unit", key: [one value per component]}}} (SI), with
    ``duration_s`` (the duration of ``mpm_duration``), ``omega_range`` and
    ``spectrum_fraction``; {} without a sea state."""
    if not st:
        return {}
    out = {}
    for kind in ("coupled", "frozen"):
        out[kind] = {
            d: {k: float(st[kind][k][i]) * (180.0 / math.pi if i >= 3 and k !=
                                            "zero_crossing_period" else 1.0) for k in STAT_KEYS}
            for i, d in enumerate(DOFS)
        }  # fmt: skip
    out["tanks"] = {
        name: {o: {"unit": TANK_UNITS.get(o, ""),
                   **{k: np.asarray(v[k], float).tolist() for k in STAT_KEYS}}
               for o, v in outs.items()}
        for name, outs in st.get("tanks", {}).items()
    }  # fmt: skip
    for k in ("duration_s", "omega_range", "spectrum_fraction"):
        out[k] = st.get(k)
    return out


def rao_summary(res: RAOResult) -> dict:
    """The machine-readable answer of ``slosh rao --json``: frequencies [rad/s], headings [deg],
    RAO amplitude [m/m or deg/m] and phase [deg] per DOF (coupled and frozen; rows ω, columns
    heading), the coupled natural frequencies, the warnings and, for the case's sea state, the
    statistics of :func:`summary_statistics`."""

    def table(X):
        out = {}
        for i, d in enumerate(DOFS):
            f = 180.0 / math.pi if i >= 3 else 1.0
            out[d] = {"amplitude": (np.abs(X[:, :, i]) * f).round(10).tolist(),
                      "phase_deg": np.degrees(np.angle(X[:, :, i])).round(6).tolist()}  # fmt: skip
        return out

    stats = summary_statistics(res.statistics)
    return {
        "omega": res.omega.tolist(),
        "headings_deg": np.degrees(res.heading).tolist(),
        "units": {
            "omega": "rad/s",
            "translation": "m/m",
            "rotation": "deg/m",
            "statistics": "m, deg",
        },  # fmt: skip
        "rao": {"coupled": table(res.coupled), "frozen": table(res.frozen)},
        "natural_frequencies": res.natural,
        "statistics": stats,
        "warnings": list(res.warnings),
        **_points_summary(res),
    }


def _points_summary(res: RAOResult) -> dict:
    """``points`` of ``slosh rao --json``: per point and quantity the spectral statistics
    (:data:`slosh_cli.runs.spectral` keys: rms, 2σ, 4σ, MPM over the duration and 3 h; per
    component x, y, z where it has them) [m, m/s, m/s²]; empty without ``outputs.points``."""
    st = res.statistics.get("points")
    if not st:
        return {}
    names = res.attrs.get("point_names", [])
    keys = ("rms", "significant_amplitude", "significant_double_amplitude", "mpm_duration",
            "mpm_3h")  # fmt: skip
    out: dict = {}
    for k, s in st.items():
        per = 3 if res.points[k].ndim == 4 else 1
        for i, name in enumerate(names):
            vals = {key: [float(v) for v in np.atleast_1d(s[key])[i * per : (i + 1) * per]]
                    for key in keys}  # fmt: skip
            out.setdefault(name, {})[k] = vals if per == 3 else {a: b[0] for a, b in vals.items()}
    return {"points": out}
