"""Analytic and published benchmarks of the sloshing model (``slosh validate``, docs/design.md §9).

Each benchmark builds a tank exactly as a user's case would (default mesh unless stated), computes
a quantity and compares it with its reference. The test suite checks the same references.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np

from slosh_cli.config import Case, validate
from slosh_cli.constants import G
from slosh_cli.geometry import shape_of
from slosh_cli.mesh import mesh_tank
from slosh_cli.tank.modes import tank_modes
from slosh_cli.tank.tank_model import build_tank


@dataclass(frozen=True)
class Benchmark:
    """One computed-vs-reference comparison. ``tolerance``: allowed relative error."""

    name: str
    computed: float
    reference: float
    tolerance: float
    source: str

    @property
    def error(self) -> float:
        return self.computed / self.reference - 1.0

    @property
    def ok(self) -> bool:
        return abs(self.error) <= self.tolerance


def _tank(geometry: dict, fill: float, **kw):

    return validate(Case, {"tanks": [dict(geometry=geometry, fill=fill, **kw)]}).tanks[0]


def _modes(geometry: dict, fill: float, count: int = 20, **kw):

    model = build_tank(_tank(geometry, fill, **kw), harmonics=(0, 1, 2))
    return model, tank_modes(model, count)


def rectangular() -> Iterator[Benchmark]:
    """The paper's 50 × 12 × 8 m tank: ω² = g k tanh(k h) (Faltinsen & Timokha 2009 eq. 4.13)."""
    L, W, H = 50.0, 12.0, 8.0
    for fill in (0.2, 0.5, 0.9):
        _, found = _modes({"type": "rectangular", "length": L, "width": W, "height": H}, fill)
        by_idx = {}
        for m in found:
            by_idx.setdefault(m.indices, m.omega)
        for idx in [(1, 0), (2, 0), (3, 0), (0, 1), (0, 2)]:
            k = np.hypot(idx[0] * np.pi / L, idx[1] * np.pi / W)
            ref = np.sqrt(G * k * np.tanh(k * fill * H))
            yield Benchmark(
                f"rectangular 50x12x8 m fill {fill}: mode {idx} ω",
                by_idx[idx],
                ref,
                5e-3,
                "ω² = g k tanh(k h)",
            )


def cylinder() -> Iterator[Benchmark]:
    """Upright cylinder R = 6 m: ω² = (g ξ/R) tanh(ξ h/R), ξ roots of J_m′ (Ibrahim 2005)."""
    R, H = 6.0, 8.0
    roots = {(1, 1): 1.841183781, (1, 2): 5.331442774, (0, 1): 3.831705970, (2, 1): 3.054236928}
    for fill in (0.3, 0.5, 0.8):
        _, found = _modes({"type": "cylinder", "radius": R, "height": H}, fill)
        by_idx = {m.indices: m.omega for m in found}
        for idx, xi in roots.items():
            ref = np.sqrt(G * xi / R * np.tanh(xi * fill * H / R))
            yield Benchmark(
                f"cylinder R 6 m fill {fill}: mode (m={idx[0]}, n={idx[1]}) ω",
                by_idx[idx],
                ref,
                5e-3,
                "ω² = (g ξ/R) tanh(ξ h/R)",
            )


def curved() -> Iterator[Benchmark]:
    """Curved tanks against exact or published values."""
    _, found = _modes(
        {"type": "prismatic", "length": 4.0, "section": [[0, 0], [4, 4], [-4, 4]]}, 0.5
    )
    w = {m.indices: m.omega for m in found}[(0, 1)]
    yield Benchmark(
        "90° V-trough depth 2 m: 1st transverse ω²h/g",
        w**2 * 2.0 / G,
        1.0,
        5e-3,
        "exact, φ = y z (Lamb §258)",
    )
    _, found = _modes({"type": "revolution", "profile": [[0.0, 0.0], [4.0, 4.0]]}, 0.5)
    w = [m.omega for m in found if m.harmonic == 1][0]
    yield Benchmark(
        "45° cone depth 2 m: 1st antisymmetric ω²h/g",
        w**2 * 2.0 / G,
        1.0,
        5e-3,
        "exact, φ = x z",
    )
    _, found = _modes({"type": "prismatic", "length": 8.0, "radius": 2.0}, 0.5)
    w = {m.indices: m.omega for m in found}[(0, 1)]
    yield Benchmark(
        "half-full horizontal cylinder: 1st transverse ω²R/g",
        w**2 * 2.0 / G,
        1.3557,
        5e-3,
        "Evans & Linton 1993; McIver 1989",
    )
    _, found = _modes({"type": "sphere", "radius": 6.0}, 0.5)
    w = [m.omega for m in found if m.harmonic == 1][0]
    yield Benchmark(
        "half-full sphere: 1st antisymmetric ω²R/g",
        w**2 * 6.0 / G,
        1.5602,
        1e-2,
        "McIver 1989; Budiansky 1960",
    )


def acoustic() -> Iterator[Benchmark]:
    """Closed compressible box: ω = cπ√((l/L)² + (m/W)² + (n/H)²)."""
    L, W, H, c = 3.0, 2.0, 1.0, 1500.0
    _, found = _modes(
        {"type": "rectangular", "length": L, "width": W, "height": H},
        1.0,
        count=4,
        liquid={"sound_speed": c},
        mesh={"size": 0.1},
    )
    refs = sorted(
        c * np.pi * np.sqrt((a / L) ** 2 + (b / W) ** 2 + (n / H) ** 2)
        for a in range(4)
        for b in range(4)
        for n in range(3)
        if a + b + n > 0
    )
    for i, (m, ref) in enumerate(zip(found, refs, strict=False), 1):
        yield Benchmark(
            f"closed box 3x2x1 m, c 1500 m/s: acoustic mode {i} ω",
            m.omega,
            ref,
            5e-3,
            "ω = cπ√((l/L)²+(m/W)²+(n/H)²)",
        )


def properties() -> Iterator[Benchmark]:
    """Liquid volume and centre of gravity of the meshes against the exact geometry."""
    import skfem

    R = 6.0
    for fill in (0.25, 0.75):
        shape = shape_of(_tank({"type": "sphere", "radius": R}, fill).geometry)
        tm = mesh_tank(shape, fill)
        basis = skfem.Basis(tm.mesh, skfem.ElementQuad1(), intorder=3)
        vol = 2 * np.pi * skfem.Functional(lambda w: w.x[0]).assemble(basis)
        mom = 2 * np.pi * skfem.Functional(lambda w: w.x[0] * w.x[1]).assemble(basis)
        p = shape.properties(fill)
        yield Benchmark(
            f"sphere R 6 m fill {fill}: mesh volume", vol, p.volume, 5e-3, "π h² (3R − h)/3"
        )
        yield Benchmark(
            f"sphere R 6 m fill {fill}: mesh z_G",
            mom / vol,
            p.cg[2],
            5e-3,
            "spherical-segment centroid",
        )


GROUPS: dict[str, Callable[[], Iterator[Benchmark]]] = {
    "rectangular": rectangular,
    "cylinder": cylinder,
    "curved": curved,
    "acoustic": acoustic,
    "properties": properties,
}


def run(groups: list[str] | None = None) -> Iterator[Benchmark]:
    """All benchmarks of the named groups (default: all)."""
    for name in groups or list(GROUPS):
        yield from GROUPS[name]()
