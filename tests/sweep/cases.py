"""Small cases of the sweep tests: a 0.4 m x 1 m tank half full, swayed harmonically (0.2–1 s
per run), and the helpers that write them."""

from __future__ import annotations

from pathlib import Path

TANK = """\
name: tiny
simulation: {{duration: {duration}, dt: 0.02}}
tanks:
  - name: box
    geometry: {{type: rectangular, length: 0.4, width: 1.0, height: 1.0}}
    fill: 0.5
    mesh: {{size: 0.1, grading: 1.0}}
    motion: {{type: harmonic, dof: sway, amplitude: 0.01, period: 1.5}}
    probes: [[0.0, 0.45]]
    wall_probes: [[0.0, 0.5, 0.25]]
outputs: {{plots: false}}
"""

#: A ship alone in an irregular sea (seeds matter), 40 s.
SHIP = """\
name: ship
simulation: {duration: 40.0, dt: 0.05, seed: 3, output_every: 2}
vessel: {database: supply80}
environment:
  waves: {spectrum: jonswap, hs: 2.0, tp: 8.0, direction_deg: 90, n_frequencies: 10}
outputs: {plots: false}
"""


def write_tank(folder: Path, duration: float = 4.0, name: str = "case.yaml") -> Path:
    p = Path(folder) / name
    p.write_text(TANK.format(duration=duration))
    return p


def write_ship(folder: Path, name: str = "ship.yaml") -> Path:
    p = Path(folder) / name
    p.write_text(SHIP)
    return p


def write_coupled(folder: Path, tank_key: str = "mesh: {size: 1.0}", name: str = "coupled.yaml"):
    """:data:`SHIP` carrying a 10 × 8 × 4 m tank half full with one probe; ``tank_key``: one
    more key of the tank (its YAML line)."""
    text = SHIP.replace("outputs: {plots: false}\n", "") + (
        "tanks:\n  - name: cargo\n    geometry: {type: rectangular, length: 10.0, width: 8.0,"
        f" height: 4.0}}\n    fill: 0.5\n    position: [0.0, 0.0, 1.0]\n    {tank_key}\n"
        "    probes: [[0.0, 3.9]]\noutputs: {plots: false}\n"
    )
    p = Path(folder) / name
    p.write_text(text)
    return p
