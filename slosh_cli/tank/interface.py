"""The rigid-body interface of a tank with the ship it sits in (docs/coupling.md §2).

Everything that crosses between the vessel equations (body axes, about CO) and a tank's FE model
(tank axes: z up, origin at the tank-bottom centre, placed at r_T with R = diag(1, −1, −1);
docs/conventions.md) is linear in the ship's motion, so it is a handful of constant matrices:

* :func:`motion_maps` — the tank's rigid accelerations q (tank axes, incl. the heel gravity
  term) from the ship's body accelerations ν̇ and Euler angles: q = S_a ν̇ + S_x x;
* :func:`load_map` — tank-axes wall loads about the tank-bottom centre → the load on the ship,
  body axes about CO: τ = T_b F_t;
* :func:`frozen_mass` — the 6 × 6 rigid-body mass matrix of the liquid frozen solid, body axes
  about CO (Fossen 2011 eq. 3.44 form) from the liquid's exact mass, centre of gravity and the
  mesh's second moments of volume;
* :func:`weight_jacobian` — the linear change with heel and trim of the load of a weight m g at
  a body point (what a frozen liquid adds to the restoring matrix, and what the dry ship lacks).
"""

from __future__ import annotations

import math
import sys

import numpy as np

from slosh_cli.tank.cache import arrays_cached
from slosh_cli.tank.tank_model import TankModel
from slosh_cli.vessel.kinematics import rigid_body_mass_matrix, skew

#: Body → tank axes (its own inverse): π about x.
R_BODY_TANK = np.diag([1.0, -1.0, -1.0])


def motion_maps(position, g: float, n_states: int = 12) -> tuple[np.ndarray, np.ndarray]:
    """(S_a, S_x): the tank's effective rigid accelerations q = [a_x, a_y, a_z, α_x, α_y, α_z]
    [m/s², rad/s²] in TANK axes, linear in the ship's body acceleration ν̇ (6) and its state x
    (``n_states``; Euler angles φ = x[3], θ = x[4] [rad]):

        q = S_a ν̇ + S_x x,
        a = R (a_CO + α × r_T),  α_t = R α,  plus the heel gravity term (−g θ_t,y, +g θ_t,x)
        = (+g θ, +g φ) (θ_t = R θ_body; :func:`slosh_cli.tank.response.rigid_to_q`).

    ``position`` r_T [m] body axes; ``g`` [m/s²]. Linear (small motions): the centripetal
    ω × (ω × r) term is second order and dropped, as in the sloshing model."""
    r = np.asarray(position, dtype=float)
    S_a = np.zeros((6, 6))
    S_a[:3, :3] = R_BODY_TANK
    S_a[:3, 3:] = -R_BODY_TANK @ skew(r)  # α × r = −r × α
    S_a[3:, 3:] = R_BODY_TANK
    S_x = np.zeros((6, n_states))
    S_x[0, 4] = g  # −g θ_t,y with θ_t,y = −θ
    S_x[1, 3] = g  # +g θ_t,x with θ_t,x = φ
    return S_a, S_x


def load_map(position, about=(0.0, 0.0, 0.0)) -> np.ndarray:
    """T_b (6 × 6): tank-axes loads [F, M] about the tank-bottom centre → body-axes loads about
    the point ``about`` [m, body axes; default CO]: F_b = R F_t, M_b = R M_t + (r_T − P) × F_b
    (:func:`slosh_cli.tank.response.load_on_vessel`)."""
    r = np.asarray(position, dtype=float) - np.asarray(about, dtype=float)
    T = np.zeros((6, 6))
    T[:3, :3] = R_BODY_TANK
    T[3:, 3:] = R_BODY_TANK
    T[3:, :3] = skew(r) @ R_BODY_TANK
    return T


def volume_moments(model: TankModel) -> tuple[float, np.ndarray, np.ndarray]:
    """(V [m³], ∫x dV (3) [m⁴], ∫x xᵀ dV (3 × 3) [m⁵]) of the liquid mesh, tank axes (Gauss
    quadrature of order 4 on the mesh's isoparametric map, all elements at once: exact for
    straight-sided elements; tanks of revolution by the meridian integrals with
    ∫cos²θ dθ = π). Through the set-up cache, keyed by the mesh (0.2–0.4 s of quadrature on the
    paper's tank; :func:`slosh_cli.tank.cache.arrays_cached`)."""
    import skfem

    mesh = model.mesh.mesh

    def compute():
        V, m1, m2 = _volume_moments(model)
        return {"V": np.array(V), "m1": m1, "m2": m2}

    got = arrays_cached("volume-moments", compute, type(mesh).__name__, skfem.__version__,
                        bool(model.is_revolution), np.asarray(mesh.p, float),
                        np.asarray(mesh.t, np.int64), sources=(sys.modules[__name__],))  # fmt: skip
    return float(got["V"]), np.asarray(got["m1"], float), np.asarray(got["m2"], float)


def _volume_moments(model: TankModel) -> tuple[float, np.ndarray, np.ndarray]:
    """:func:`volume_moments` by quadrature."""
    from skfem.mapping import MappingAffine, MappingIsoparametric
    from skfem.quadrature import get_quadrature

    mesh = model.mesh.mesh
    # a map of its own, dropped on return: the mesh's cached one (``mesh.mapping()``) keeps every
    # Jacobian it evaluates, 31 MiB at these points of the baseline tank, for the model's life
    mapping = (MappingAffine(mesh) if mesh.affine
               else MappingIsoparametric(mesh, mesh.elem(), mesh.bndelem))  # fmt: skip
    X, w = get_quadrature(mesh.refdom, 4)
    x = mapping.F(X)  # (dim, elements, points) [m]
    dx = np.abs(mapping.detDF(X)) * w  # (elements, points) [m^dim]
    if model.is_revolution:
        r, z = x
        dA = r * dx  # ∫ · r dr dz
        two_pi = 2.0 * math.pi
        V = two_pi * float(dA.sum())
        mz = two_pi * float(np.sum(z * dA))
        rr = math.pi * float(np.sum(r * r * dA))  # ∫x² dV = ∫y² dV
        zz = two_pi * float(np.sum(z * z * dA))
        return V, np.array([0.0, 0.0, mz]), np.diag([rr, rr, zz])
    V = float(dx.sum())
    m1 = np.einsum("ieq,eq->i", x, dx)
    m2 = np.einsum("ieq,jeq,eq->ij", x, x, dx)
    return V, m1, m2


def frozen_mass(model: TankModel) -> np.ndarray:
    """Rigid-body mass matrix (6 × 6) of the tank's liquid frozen solid, body axes about CO
    (Fossen 2011 eq. 3.44: [[m I, −m S(r_g)], [m S(r_g), I_g − m S(r_g)²]]) [kg, kg m, kg m²].
    The mass and centre of gravity are the exact ones of the geometry (``model.properties``);
    the inertia about the centre of gravity is ρ(tr(J) I − J) with J the mesh's central second
    moments of volume."""
    rho = model.density
    V, m1, m2 = volume_moments(model)
    cg_mesh = m1 / V
    J = rho * (m2 - V * np.outer(cg_mesh, cg_mesh))  # central second moments [kg m²]
    I_t = np.trace(J) * np.eye(3) - J  # inertia tensor about the CG, tank axes
    I_b = R_BODY_TANK @ I_t @ R_BODY_TANK
    return rigid_body_mass_matrix(model.mass, liquid_cg_body(model), I_b)


def liquid_cg_body(model: TankModel) -> np.ndarray:
    """Centre of gravity of the liquid [m], body axes from CO: r_T + R cg_tank."""
    return np.asarray(model.position, float) + R_BODY_TANK @ np.asarray(model.properties.cg)


def weight_jacobian(mass: float, cg, g: float) -> np.ndarray:
    """J (6 × 6): the linear part of the load of a weight m g at the body point ``cg`` [m] with
    heel φ and trim θ (NED gravity seen in body axes: m g (−θ, φ, 1) linearised; moments r × F),
    τ_w ≈ τ_w(0) + J η: non-zero columns 3 (φ) and 4 (θ). The gravity part of a restoring matrix
    G (restoring load −G η) is −J; e.g. G[3, 3] gets + m g z_g (z down)."""
    x, y, z = (float(v) for v in cg)
    mg = mass * g
    J = np.zeros((6, 6))
    J[0, 4] = -mg
    J[1, 3] = mg
    J[3, 3] = -z * mg
    J[4, 4] = -z * mg
    J[5, 3] = x * mg
    J[5, 4] = y * mg
    return J
