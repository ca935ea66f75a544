"""Nonlinear-tank speed benchmark (``make bench`` group ``nonlinear``; docs/nonlinear.md §10).

1. The paper's baseline coupled 3-hour storm (``cases/supply80_coupled_tank.yaml``) with its
   tank ``model: nonlinear`` (the transverse section model, 10 modes, the default) through
   ``slosh run``'s library entry point in a fresh process — interpreter, imports, checks,
   set-up, march, HDF5 — timed from outside: the real-time factor set-up included (issue 24
   asks ≥ 200) and the march's µs per step. The baseline sea (Hs 3 m) drives the undamped
   tank past the model's limits (the run stops at t ≈ 250 s, docs/nonlinear.md §11): the
   figures are those of the part that ran, and of the same case at Hs = :data:`HS_COMPLETE`
   (the same spectrum, wind and current), whose 3-hour storm completes.
2. The parts of one coupled step of that 2D tank (µs, compiled repetition loops: no call
   overhead in the figures): the surface fields, the kinematic matrix and solve, the
   accelerations, the load split, the whole tank closure; the rest of the step (ship, wave
   loads, output rows, and the Python that processes the rows between blocks of steps) is the
   march's µs per step less the closure.
3. The cost of one coupled step of the 3D box (the paper's tank with longitudinal and cross
   modes) split into its parts, measured in this process: why it is slow.
4. The 2D fully nonlinear reference solver (:mod:`slosh_cli.kernels.fnpf2d`): ms per RK4 step
   on two grids.

``python -m slosh_cli.bench.nonlinear_storm [hours]`` (default 3).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np

from slosh_cli.config import load_case
from slosh_cli.errors import SloshRunError
from slosh_cli.kernels import fnpf2d as fp
from slosh_cli.kernels import nonlinear_coupled as nc
from slosh_cli.kernels import nonlinear_tank as nk
from slosh_cli.kernels.nonlinear_tank import njit
from slosh_cli.models.nonlinear import build
from slosh_cli.runs import run
from slosh_cli.tank.nonlinear.basis import build_box, mode_set

CASE = Path(__file__).resolve().parents[2] / "cases" / "supply80_coupled_tank.yaml"
#: significant wave height [m] at which the baseline's 3-hour storm with the undamped nonlinear
#: tank completes (slope ≤ 0.22, crest ≤ 0.7 m on 4 m; Hs 1.5 m stops at t ≈ 1300 s, 2 m at
#: t ≈ 491 s; docs/nonlinear.md §11)
HS_COMPLETE = 1.0


def _child(spec: str) -> None:
    """One run in this (fresh) process: ``spec`` JSON {out, duration, hs (null: the case's)}."""
    s = json.loads(spec)
    case = load_case(CASE)
    case.simulation.duration = s["duration"]
    if s.get("hs") is not None:
        case.environment.waves.hs = float(s["hs"])
    case.outputs.plots = False
    case.outputs.uncoupled_reference = False
    case.tanks[0].model = "nonlinear"
    t0 = time.perf_counter()
    stop = ""
    try:
        path = run(case, Path(s["out"]))
    except SloshRunError as exc:  # the model's limits: the rows up to there are kept
        stop = str(exc)
        path = Path(s["out"]).with_suffix(".incomplete.h5")
    with h5py.File(path) as f:
        a = dict(f["coupling"].attrs)
        t_end = float(f["time"][-1])
    print(json.dumps({"run_s": time.perf_counter() - t0, "march_s": float(a["march_s"]),
                      "kernel_loop": str(a["kernel_loop"]), "t_end": t_end,
                      "stop": stop}))  # fmt: skip


def storm(hours: float = 3.0, hs: float | None = None) -> dict:
    """The coupled storm with the nonlinear tank in a fresh process (module docstring), at the
    case's sea or at significant wave height ``hs`` [m]: run, march and wall times [s], the
    simulated end time, why it stopped (empty: it did not), the real-time factor set-up
    included and the march's µs per step."""
    with tempfile.TemporaryDirectory() as tmp:
        spec = json.dumps({"out": str(Path(tmp) / "nl.h5"), "duration": 3600.0 * hours,
                           "hs": hs})  # fmt: skip
        t0 = time.perf_counter()
        cmd = [sys.executable, "-m", "slosh_cli.bench.nonlinear_storm", "--child", spec]
        res = subprocess.run(cmd, capture_output=True, text=True)
        if res.returncode != 0:  # a run stopped by the model's limits: say why
            raise SystemExit(f"the nonlinear storm failed: {res.stderr.strip()[-600:]}")
        wall = time.perf_counter() - t0
    out = json.loads(res.stdout.strip().splitlines()[-1])
    out["wall_s"] = wall
    out["rtf"] = out["t_end"] / wall
    out["us_per_step"] = 1e6 * out["march_s"] / (out["t_end"] / 0.02)
    return out


@njit(cache=True, fastmath=False)
def _reps_closure(P, beta, bd, om, dt, lam, reps):
    acc = 0.0
    for _ in range(reps):
        acc += nc.tank_closure(P, beta, bd, om, dt, lam)[0][0, 0]
    return acc


@njit(cache=True, fastmath=False)
def _reps_surface(P, s, reps):
    acc = 0.0
    for _ in range(reps):
        acc += nk._surface(P, s, True)[0][0]
    return acc


@njit(cache=True, fastmath=False)
def _reps_kinematic(P, s, bd, reps):
    su = nk._surface(P, s, True)
    n = bd.shape[0]
    R = np.empty(n)
    acc = 0.0
    for _ in range(reps):
        A = nk.kinematic_matrix(P, su[1], su[2], su[3], su[4], su[7])
        nc._kinematic_solve(P, A, su[3], su[7], bd, R)
        acc += R[0]
    return acc


@njit(cache=True, fastmath=False)
def _reps_acceleration(P, s, reps):
    su = nk._surface(P, s, True)
    A = nk.kinematic_matrix(P, su[1], su[2], su[3], su[4], su[7])
    acc = 0.0
    for _ in range(reps):
        acc += nk.acceleration_at(P, s, su, A)[0][0]
    return acc


@njit(cache=True, fastmath=False)
def _reps_split(P, s, om, reps):
    b, H, bd, G, zt, psz, _, _, _ = nk.acceleration(P, s)
    acc = 0.0
    for _ in range(reps):
        acc += nk._split(P, s, om, b, H, bd, G, zt, psz)[0][0, 0]
    return acc


@njit(cache=True, fastmath=False)
def _reps_derivative(P, s, reps):
    q = np.zeros(6)
    q[1] = 0.5
    q[3] = 0.01
    acc = 0.0
    for _ in range(reps):
        acc += nk.derivative(P, s, q)[0]
    return acc


def closure_parts(reps: int = 4000, repeats: int = 3) -> dict:
    """µs of the parts of one coupled step of the baseline's 2D tank (the case's cargo tank,
    ``model: nonlinear``, 12 transverse modes), each the least over ``repeats`` compiled loops
    of ``reps`` calls, at a surface of 0.4 m in the first mode (the storm's largest, ζ/h = 0.1)
    and 1/k² in the k-th: the surface fields with the rotational potentials (:func:`slosh_cli.
    kernels.nonlinear_tank._surface`), the kinematic matrix and its solve for R, the
    accelerations b, H at those (:func:`slosh_cli.kernels.nonlinear_tank.acceleration_at`), the
    load split, the whole step closure (:func:`slosh_cli.kernels.nonlinear_coupled.
    tank_closure`) and one derivative of the tank-only model."""
    case = load_case(CASE)
    case.tanks[0].model = "nonlinear"
    box = build(case.tanks[0], case.outputs).box
    P = nk.pack(box)
    k = np.arange(1, box.n_modes + 1)
    beta = 0.4 / k**2
    bd = box.omega * beta
    lam = np.ascontiguousarray(box.omega**2)
    om = np.array([0.01, -0.002, 0.001])
    s = np.concatenate([beta, nc.nk.potential(P, beta, bd)])
    calls = {
        "surface_us": lambda r: _reps_surface(P, s, r),
        "kinematic_us": lambda r: _reps_kinematic(P, s, bd, r),
        "acceleration_us": lambda r: _reps_acceleration(P, s, r),
        "split_us": lambda r: _reps_split(P, s, om, r),
        "closure_us": lambda r: _reps_closure(P, beta, bd, om, 0.02, lam, r),
        "derivative_us": lambda r: _reps_derivative(P, s, r),
    }
    out = {"modes": box.n_modes, "points": int(box.w.size)}
    for name, f in calls.items():
        f(2)  # compile or load
        best = np.inf
        for _ in range(repeats):
            t0 = time.perf_counter()
            f(reps)
            best = min(best, time.perf_counter() - t0)
        out[name] = 1e6 * best / reps
    return out


def step_parts(p_max: int = 6, q_max: int = 12, total: int | None = 14, reps: int = 50) -> dict:
    """µs of the parts of one coupled step of a box tank 50 × 12 × 4 m with the modes
    ``mode_set(p_max, q_max, total)``: the kinematic solve for R (:func:`potential`), the
    accelerations b, H (:func:`slosh_cli.kernels.nonlinear_tank.acceleration`), the load split
    and the whole tank closure of the step."""
    box = build_box(50.0, 12.0, 4.0, mode_set(p_max, q_max, total), 9.81, 820.0, 8.0)
    P = nk.pack(box)
    rng = np.random.default_rng(1)
    beta = 0.05 * rng.standard_normal(box.n_modes) / np.arange(1, box.n_modes + 1)
    bd = 0.05 * rng.standard_normal(box.n_modes) / np.arange(1, box.n_modes + 1)
    lam = box.omega**2
    s = np.concatenate([beta, nc.nk.potential(P, beta, bd)])
    nc.tank_closure(P, beta, bd, np.zeros(3), 0.02, lam)  # compile

    def per(f):
        t0 = time.perf_counter()
        for _ in range(reps):
            f()
        return 1e6 * (time.perf_counter() - t0) / reps

    return {
        "modes": box.n_modes,
        "points": int(box.w.size),
        "potential_us": per(lambda: nc.nk.potential(P, beta, bd)),
        "acceleration_us": per(lambda: nk.acceleration(P, s)),
        "closure_us": per(lambda: nc.tank_closure(P, beta, bd, np.zeros(3), 0.02, lam)),
        "derivative_us": per(lambda: nk.derivative(P, s, np.zeros(6))),
    }


def reference_solver(reps: int = 5) -> dict:
    """ms per RK4 step of the 2D fully nonlinear reference solver on 33 × 13 and 65 × 25."""
    out = {}
    for nx, nz in ((33, 13), (65, 25)):
        grid = fp.Grid(1.0, 0.5, nx, nz)
        x = np.linspace(-0.5, 0.5, nx)
        z0 = 0.01 * np.cos(np.pi * (x + 0.5))
        Q = np.zeros((2 * reps + 1, 2))
        t0 = time.perf_counter()
        fp.simulate(grid, z0, np.zeros(nx), 0.01, Q)
        out[f"{nx}x{nz}_ms"] = 1e3 * (time.perf_counter() - t0) / reps
    return out


def _load() -> str:
    try:
        return "load average " + " ".join(f"{v:.1f}" for v in os.getloadavg())
    except OSError:  # pragma: no cover - platforms without it
        return "load average n/a"


def bench_nonlinear(hours: float = 3.0) -> None:
    """Print the four figures (module docstring)."""
    print(f"nonlinear: the baseline coupled storm, {hours:g} h, tank model nonlinear "
          f"(10 transverse modes, the default), dt 0.02 s ({_load()})")  # fmt: skip
    marches = []
    for hs in (None, HS_COMPLETE):
        r = storm(hours, hs)
        marches.append(r["us_per_step"])
        sea = "the baseline sea (Hs 3 m)" if hs is None else f"Hs {hs:g} m"
        how = f"stopped at t = {r['t_end']:.1f} s ({r['stop']})" if r["stop"] else "completed"
        print(f"  {sea}: {how}, {r['kernel_loop']} loop")
        print(f"    {r['t_end']:.0f} s simulated: wall {r['wall_s']:.1f} s set-up included "
              f"(set-up, imports and output {r['wall_s'] - r['march_s']:.1f} s), march "
              f"{r['march_s']:.1f} s ({r['us_per_step']:.1f} us/step): real-time factor "
              f"{r['rtf']:.0f} (issue 24 asks >= 200)")  # fmt: skip
    cp = closure_parts()
    print(f"  one step of the 2D tank ({cp['modes']} modes, {cp['points']} points; {_load()}): "
          f"tank closure {cp['closure_us']:.1f} us = surface fields {cp['surface_us']:.1f} + "
          f"kinematic matrix and solve {cp['kinematic_us']:.1f} + accelerations "
          f"{cp['acceleration_us']:.1f} + load split {cp['split_us']:.1f}; the rest of the march's "
          f"step (ship, wave loads, output rows; the Python between blocks) "
          f"{marches[-1] - cp['closure_us']:.1f} us; one tank-only "
          f"derivative {cp['derivative_us']:.1f} us")  # fmt: skip
    sp = step_parts()
    print(f"  3D box 50 x 12 x 4 m, {sp['modes']} modes, {sp['points']} quadrature points: "
          f"step closure {sp['closure_us']:.0f} us = potential {sp['potential_us']:.0f} + "
          f"acceleration {sp['acceleration_us']:.0f} + split; one derivative "
          f"{sp['derivative_us']:.0f} us")  # fmt: skip
    rs = reference_solver()
    print("  2D reference solver (fnpf2d, RK4): "
          + ", ".join(f"{k[:-3]} {v:.1f} ms/step" for k, v in rs.items()))  # fmt: skip


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--child":
        _child(sys.argv[2])
    else:
        bench_nonlinear(float(sys.argv[1]) if len(sys.argv) > 1 else 3.0)
