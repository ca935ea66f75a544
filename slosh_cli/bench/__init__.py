"""``make bench``: the speed figures the issues ask for, measured in one run on this machine.

Run ``python -m slosh_cli.bench`` (all) or e.g. ``python -m slosh_cli.bench modes vessel``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from slosh_cli.config import load_case
from slosh_cli.fem.assembly import assemble_3d
from slosh_cli.geometry import shape_of
from slosh_cli.mesh import mesh_tank
from slosh_cli.tank.modes import tank_modes
from slosh_cli.tank.tank_model import build_tank

CASES = Path(__file__).resolve().parents[2] / "cases"


def bench_modes() -> None:
    """``slosh modes`` on the paper's 50 m × 12 m rectangular tank at the default mesh (issue 2):
    mesh size, assembly time and eigen time; the target is under 10 s in all."""

    case = load_case(CASES / "paper_rect_tank.yaml")
    tank = case.tanks[0]
    t0 = time.perf_counter()
    shape = shape_of(tank.geometry)
    tm = mesh_tank(shape, tank.fill, tank.mesh.size, tank.mesh.grading)
    t1 = time.perf_counter()
    assemble_3d(tm, tank.liquid.density, tank.liquid.sound_speed, 9.81)
    t2 = time.perf_counter()
    model = build_tank(tank)
    t3 = time.perf_counter()
    found = tank_modes(model, 10)
    t4 = time.perf_counter()
    print("modes: paper rectangular tank 50 x 12 x 8 m, fill 0.5, default mesh")
    print(f"  mesh: {tm.mesh.p.shape[1]} nodes, {tm.mesh.t.shape[1]} bricks ({t1 - t0:.2f} s)")
    print(f"  assembly K, M, B, L: {t2 - t1:.2f} s")
    print(f"  eigen (10 modes, shift-invert Lanczos): {t4 - t3:.2f} s")
    total = (t1 - t0) + (t2 - t1) + (t4 - t3)
    print(f"  total mesh + assembly + eigen: {total:.2f} s (target < 10 s)")
    print(f"  first mode: {found[0].description}, omega = {found[0].omega:.5f} rad/s")


#: ``make bench`` groups: name -> (module, function). Each prints its own figures.
GROUPS = {
    "modes": (__name__, "bench_modes"),
    "tank": ("slosh_cli.bench.tank_response", "bench_tank_response"),
    "vessel": ("slosh_cli.bench.vessel_speed", "bench_vessel"),
    "dp": ("slosh_cli.bench.dp_speed", "bench_dp"),
    "coupled": ("slosh_cli.bench.coupled_storm", "bench_coupled"),
    "nonlinear": ("slosh_cli.bench.nonlinear_storm", "bench_nonlinear"),
    "kinds": ("slosh_cli.bench.storm_kinds", "bench_kinds"),
    "sweep": ("slosh_cli.bench.sweep_throughput", "bench_sweep"),
    "sweep-paper": ("slosh_cli.bench.sweep_throughput", "bench_paper_sweep"),
}


def main(argv: list[str]) -> None:
    import importlib

    which = argv or list(GROUPS)
    unknown = [w for w in which if w not in GROUPS]
    if unknown:
        raise SystemExit(f"unknown benchmark(s) {unknown}; choose from {', '.join(GROUPS)}")
    for name in which:
        module, func = GROUPS[name]
        print(f"== {name}", flush=True)
        getattr(importlib.import_module(module), func)()


if __name__ == "__main__":
    main(sys.argv[1:])
