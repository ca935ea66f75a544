"""Pressure-based finite elements of the sloshing liquid (docs/design.md §4; Mitra et al. 2012 §2).

``M p̈ + K p = F``, with K_ij = ∫ ∇N_i·∇N_j dΩ, M_ij = (1/c²)∫ N_i N_j dΩ + (1/g)∫_fs N_i N_j dΓ
(paper eqs. 6–8) and the load F = B q, q the six rigid accelerations of the tank.
"""

from slosh_cli.fem.fe_model import FEModel

__all__ = ["FEModel"]
