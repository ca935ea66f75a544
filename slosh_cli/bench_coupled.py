"""Coupled ship–tank speed benchmark (``make bench`` group ``coupled``): the paper's baseline
system (``cases/supply80_coupled_tank.yaml``: supply80 with the 50 × 12 × 8 m tank half full of
oil, the baseline sea, wind and current) over ``hours`` of simulated time at Δt = 0.02 s, with
its standard outputs written to HDF5. Measured in one run, each in a fresh file:

* the coupled run (compiled kernel): set-up, march, wall time, real-time factor, iterations per
  step — without and with the uncoupled reference ship (``outputs.uncoupled_reference``);
* the uncoupled run (``simulation.coupled: false``: the frozen-liquid ship, and the tank driven
  by its motion with nothing coming back — the sum of an uncoupled ship run and a tank run, in
  one run with the same outputs), the ship alone, and the cost of the coupling: the coupled run
  over the uncoupled one (target: < 20 % extra).

``python -m slosh_cli.bench_coupled [hours]``.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

CASE = Path(__file__).resolve().parent.parent / "cases" / "supply80_coupled_tank.yaml"


def _timed(fn) -> tuple[float, object]:
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def bench_coupled(hours: float = 1.0) -> dict:
    """Run the benchmark, print the figures and return them."""
    import h5py

    from slosh_cli.config import load_case
    from slosh_cli.coupling.coupled import run_coupled_case
    from slosh_cli.coupling.ship_run import run_ship_case

    duration = 3600.0 * hours
    base = load_case(CASE)
    n = int(round(duration / base.simulation.dt))

    def case(**outputs):
        c = base.model_copy(deep=True)
        c.simulation.duration = duration
        c.outputs.plots = False
        for k, v in outputs.items():
            setattr(c.outputs, k, v)
        return c

    res = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        # the coupled run alone (compile the kernel first: numba caches it on disk)
        run_coupled_case(_short(case(uncoupled_reference=False)), tmp / "warm.h5")
        t_c, out = _timed(lambda: run_coupled_case(case(uncoupled_reference=False),
                                                   tmp / "c.h5"))  # fmt: skip
        with h5py.File(out) as f:
            it = f["coupling"].attrs["iterations_mean"]
            it_max = f["coupling"].attrs["iterations_max"]
        t_cu, _ = _timed(lambda: run_coupled_case(case(uncoupled_reference=True), tmp / "cu.h5"))
        unc = case(uncoupled_reference=False)
        unc.simulation.coupled = False
        t_u, _ = _timed(lambda: run_coupled_case(unc, tmp / "u.h5"))
        ship = case()
        ship.tanks = []
        t_s, _ = _timed(lambda: run_ship_case(ship, tmp / "s.h5"))
    rtf = duration / t_c
    res.update(coupled_s=t_c, coupled_with_reference_s=t_cu, uncoupled_s=t_u, ship_s=t_s,
               rtf=rtf, iterations_mean=float(it), overhead=t_c / t_u - 1.0)  # fmt: skip
    print(f"coupled: {CASE.name}, {hours:g} h simulated, dt = 0.02 s ({n} steps), HDF5 outputs")
    print(f"  coupled run: {t_c:.2f} s wall ({t_c / n * 1e6:.1f} us/step incl. set-up and "
          f"output), real-time factor {rtf:.0f}; iterations per step: mean {it:.3f}, "
          f"max {it_max}")  # fmt: skip
    print(f"  with the uncoupled reference ship: {t_cu:.2f} s (real-time factor "
          f"{duration / t_cu:.0f})")  # fmt: skip
    print(f"  uncoupled run (ship + tank, nothing back): {t_u:.2f} s; ship alone: {t_s:.2f} s")
    print(f"  cost of the coupling: coupled / uncoupled = {t_c / t_u:.3f} "
          f"({100 * res['overhead']:+.1f} %, target < +20 %)")  # fmt: skip
    return res


def _short(c):
    s = c.model_copy(deep=True)
    s.simulation.duration = 10.0
    return s


if __name__ == "__main__":
    bench_coupled(float(sys.argv[1]) if len(sys.argv) > 1 else 1.0)
