"""The assembled FE model of one tank (3D) or one Fourier harmonic of a tank of revolution."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp


@dataclass(frozen=True)
class FEModel:
    """Matrices of ``M p̈ + K p = B q`` over the unknown pressure DOFs ``dofs`` (mesh node ids).

    - ``K`` [m]: ∫ ∇N_i·∇N_j dΩ (for a harmonic m: with the m²/r² term and the θ-integral).
    - ``M`` [s² m]: (1/c²) ∫ N_i N_j dΩ + (1/g) ∫_fs N_i N_j dΓ.
    - ``B`` [kg m^-1 ... i.e. Pa m per (m/s²)]: load influence, F = B q with
      q = [a_x, a_y, a_z, α_x, α_y, α_z] the tank's effective rigid accelerations in tank axes
      (a: m/s² of the tank-frame origin incl. the heel gravity term, α: rad/s²), so that
      F_i = −ρ ∮ N_i a_eff·n dΓ over the whole closed boundary (docs/design.md §4).
      For a harmonic model, the columns belong to its cos mθ component (m = 0: a_z;
      m = 1: a_x and α_y; the sin mθ component of m = 1 carries a_y with column 0 and α_x with
      minus column 4).
    - ``L`` [m², m³]: liquid load on the walls per unit nodal pressure, rows
      [F_x, F_y, F_z, M_x, M_y, M_z] about the tank-frame origin (bottom centre), tank axes:
      F = ∮_wall p n dΓ, M = ∮_wall x × p n dΓ (n outward from the liquid).
    - ``fs``: indices into ``dofs`` of the free-surface DOFs; ``fs_xy`` their (x, y) or (r, 0)
      coordinates [m]; ``fs_weights`` [m²] the lumped free-surface area of each (∫_fs N_i dΓ,
      θ-integral included), which integrates ζ over the surface.
    - ``harmonic``: None for a 3D model, else m.
    """

    K: sp.csr_matrix
    M: sp.csr_matrix
    B: np.ndarray
    L: np.ndarray
    dofs: np.ndarray
    fs: np.ndarray
    fs_xy: np.ndarray
    fs_weights: np.ndarray
    rho: float
    g: float
    sound_speed: float
    harmonic: int | None = None

    @property
    def n(self) -> int:
        return self.K.shape[0]
