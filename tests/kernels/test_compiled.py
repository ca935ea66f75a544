"""Consistency of the two loops of the vessel kernel (slosh_cli.kernels.compiled vs the
numpy
loop of slosh_cli.kernels.step, the reference): the same arithmetic, so the same histories
to round-off — a ship alone in waves, wind and current, and a ship with two tanks (a box with
sloshing damping and an upright cylinder: the m = 0 and m = 1 harmonics; the box also without
damping, whose modes the compiled loop steps class by class), with the WF column and the per-step
wave loads, coupled and uncoupled."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from slosh_cli.config import Case, validate
from slosh_cli.kernels import compiled as cm
from slosh_cli.kernels.closed_loop import DPControl
from slosh_cli.kernels.step import Kernel
from slosh_cli.models.coupled import build_coupled
from slosh_cli.models.dp import dp_from_case
from slosh_cli.runs.coupled import simulate_coupled

ENV = {
    "waves": {"spectrum": "jonswap", "hs": 3.0, "tp": 8.7, "direction_deg": 60,
              "spreading": 2, "n_directions": 5},
    "wind": {"speed": 13.79, "direction_deg": 30},
    "current": {"speed": 0.5, "direction_deg": 90, "speed_variation": 0.1},
}  # fmt: skip
TANKS = [
    {"name": "box", "geometry": {"type": "rectangular", "length": 20.0, "width": 12.0,
     "height": 8.0}, "fill": 0.3, "liquid": {"density": 820.0}, "position": [0, 0, 1.5],
     "damping": 0.02, "mesh": {"size": 1.5}},
    {"name": "cyl", "geometry": {"type": "cylinder", "radius": 5.0, "height": 6.0},
     "fill": 0.5, "position": [25.0, 0.0, 1.0]},
]  # fmt: skip


def _case(tanks, radiation="constant", **sim):
    return validate(Case, {
        "name": "c", "simulation": {"duration": 40.0, "dt": 0.02, **sim},
        "vessel": {"database": "supply80", "radiation": radiation,
                   "initial": {"eta": [0, 0, 0, 0.05, 0, 0]}},
        "environment": ENV,
        "tanks": [{**t, "probes": [[0.0, 4.5]], "wall_probes": [[0.0, -5.0, 0.5]]}
                  for t in tanks],
    })  # fmt: skip


def _same(a, b, rtol=1e-11):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape
    assert np.max(np.abs(a - b)) <= rtol * max(np.max(np.abs(a)), 1e-300)


@pytest.mark.parametrize(
    "tanks, sim",
    [
        ([], {}),
        (TANKS, {}),
        ([{**TANKS[0], "damping": 0.0}, TANKS[1]], {}),
        (TANKS, {"coupled": False}),
        (TANKS[:1], {"integrator": "exponential"}),
        (TANKS[:1], {"radiation": "memory"}),
    ],
    ids=[
        "ship-alone",
        "coupled",
        "coupled-undamped",
        "uncoupled",
        "coupled-exponential",
        "coupled-memory",
    ],
)
def test_consistency_compiled_loop_equals_the_numpy_loop(tanks, sim):
    ref = simulate_coupled(_case(tanks, **sim), compiled=False)
    fast = simulate_coupled(_case(tanks, **sim), compiled=True)
    for k in ("eta", "nu", "nu_dot", "eta_wf", "nu_lf", "tau_wave1", "tau_wave2", "tau_tanks",
              "tau_wind", "tau_current"):  # fmt: skip
        _same(ref[k], fast[k])
    assert np.abs(ref["eta"][:, 3]).max() > 0.01  # a run with motion, waves and sloshing
    for name in ref["tanks"]:
        for k, v in ref["tanks"][name].items():
            _same(v, fast["tanks"][name][k])
    assert ref["attrs"]["iterations_total"] == fast["attrs"]["iterations_total"]


UNITS = [
    {"name": "bow1", "type": "tunnel", "position": [30.0, 0.0, 3.0], "max_thrust": 1.5e5},
    {"name": "bow2", "type": "tunnel", "position": [26.0, 0.0, 3.0], "max_thrust": 1.5e5,
     "pitch": "controllable"},
    {"name": "az_port", "type": "azimuth", "position": [-37.8, -5.0, 4.0], "max_thrust": 3.0e5},
    {"name": "az_stbd", "type": "azimuth", "position": [-37.8, 5.0, 4.0], "max_thrust": 3.0e5},
]  # fmt: skip
#: a set-point step 30 m and 20° away: the units saturate (the allocation's linear program, for
#: which the compiled loop pauses; the PID's anti-windup) while the observer and integral move
FAR = {"setpoint": [30.0, -10.0, 20.0], "reference": {"enabled": False}}
BOX = [3.0e5, 1.2e5, 9.7e6]  # the paper's simple form (Table 2)


def _dp_case(tanks, thrusters, **sim):
    case = _case(tanks, **sim)
    return validate(Case, {**case.model_dump(exclude_unset=True), "thrusters": thrusters})


#: twelve azimuth units: 24 allocation variables, more than the DP state's least work space (21)
MANY = [{"name": f"az{i}", "type": "azimuth", "position": [-30.0 + 5.0 * i, 4.0 * (-1) ** i, 4.0],
         "max_thrust": 1.0e5} for i in range(12)]  # fmt: skip
DP_RUNS = [  # (tanks, thrusters, whether the allocation saturates)
    ([], {"units": UNITS, "dp": FAR}, True),
    (TANKS[:1], {"units": UNITS}, False),
    ([], {"max_force": BOX, "dp": {**FAR, "observer": {"enabled": False}}}, True),
    ([], {"max_force": BOX, "dp": {"setpoint": [5.0, 5.0, 5.0], "priority": "direction"}}, False),
    ([], {"units": MANY}, False),
]


@functools.cache
def _numpy_reference(i: int) -> dict:
    """The numpy loop's run of ``DP_RUNS[i]`` (the reference of two tests: made once)."""
    tanks, thrusters, _ = DP_RUNS[i]
    return simulate_coupled(_dp_case(tanks, thrusters), compiled=False)


@pytest.mark.parametrize(
    "tanks, thrusters, saturates",
    DP_RUNS,
    ids=[
        "units-saturated",
        "units-coupled-tank",
        "box-unfiltered-steps",
        "box-direction",
        "twelve-azimuths",
    ],
)
def test_consistency_compiled_dp_loop_equals_the_numpy_loop(tanks, thrusters, saturates):
    """The DP loop (reference model, observer, PID with anti-windup, allocation with its
    saturation, actuator lags and rate limits) in the compiled step against DPControl in the
    numpy loop (rtol 1e-10)."""
    ref = _numpy_reference(DP_RUNS.index((tanks, thrusters, saturates)))
    fast = simulate_coupled(_dp_case(tanks, thrusters), compiled=True)
    keys = ("eta", "nu", "nu_dot", "tau_tanks", "tau_command", "tau_allocated", "tau_delivered",
            "eta_ref", "eta_hat", "nu_hat", "bias_hat", "thrust", "angle",
            "tau_thrust")  # fmt: skip
    for k in keys:
        _same(ref[k], fast[k], rtol=1e-10)
    if saturates:  # the allocation saturated (with units: the compiled loop paused for it)
        assert np.abs(ref["tau_allocated"] - ref["tau_command"]).max() > 1e4
    for name in ref["tanks"]:
        for k, v in ref["tanks"][name].items():
            _same(v, fast["tanks"][name][k], rtol=1e-10)


@pytest.mark.slow
def test_consistency_the_paused_loop_still_equals_the_numpy_loop(monkeypatch):
    """The compiled loop's fallback (its linear program off: it pauses for HiGHS, as when the
    compiled program fails) against the numpy loop, on the saturating run above (rtol 1e-10)."""
    tanks, thrusters, _ = DP_RUNS[0]
    ref = _numpy_reference(0)
    monkeypatch.setattr(DPControl, "compiled_lp", False)
    fast = simulate_coupled(_dp_case(tanks, thrusters), compiled=True)
    for k in ("eta", "nu", "tau_allocated", "thrust", "angle"):
        _same(ref[k], fast[k], rtol=1e-10)
    assert np.abs(ref["tau_allocated"] - ref["tau_command"]).max() > 1e4


def test_the_dp_states_work_space_holds_every_allocation_variable():
    """The packed DP state (kernels/compiled.py pack_dp) ends in the allocation's work space; with
    more variables than its least size (twelve azimuths: 24) it holds all of them, so the
    pseudo-inverse's product writes inside the vector (the compiled loop checks no bound)."""
    case = _dp_case([], {"units": MANY}, duration=1.0)
    setup = build_coupled(case)
    kernel = Kernel(setup.p, case.simulation.dt, setup.method, tanks=setup.tanks)
    ctl = DPControl(dp_from_case(case, setup.p_loaded), case.simulation.dt, None, 2)
    ctl.control(0.0, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0)  # the first control: its inputs
    dpp, dps, _, _ = kernel._dp_inputs(ctl, 2)
    assert dpp.dpk.shape[0] == 24
    assert dps.dsv.size >= cm.DP_STATE["ue"][0] + 24


def test_consistency_compiled_dp_loop_from_a_displaced_start_equals_the_numpy_loop():
    """A ship starting 0.3 m off in sway and 0.05 rad off in yaw under DP with the observer: the
    observer's first step takes the measurement of the first control (not the origin) in both
    loops — the compiled loop equals the numpy loop (rtol 1e-10), the estimates included."""
    case = _dp_case([], {"units": UNITS}, duration=4.0)
    start = {"database": "supply80", "initial": {"eta": [0.2, 0.3, 0, 0.05, 0, 0.05]}}
    case = validate(Case, {**case.model_dump(exclude_unset=True), "vessel": start})
    ref = simulate_coupled(case, compiled=False)
    fast = simulate_coupled(case, compiled=True)
    assert "march_thread_cpu_s" in fast["attrs"] and "march_thread_cpu_s" not in ref["attrs"]
    for k in ("eta", "nu", "nu_dot", "tau_command", "eta_hat", "nu_hat", "bias_hat", "thrust"):
        _same(ref[k], fast[k], rtol=1e-10)


# --------------------------------------------------------------------------- per-step wave loads
@pytest.mark.parametrize("speed, lo, hi", [(0.05, 0.0, 0.01), (2.0, 0.05, cm.TAYLOR_MAX),
                                           (30.0, 1.5, 3.0)])  # fmt: skip
def test_consistency_per_step_wave_loads_of_a_moving_turning_ship(speed, lo, hi):
    """Consistency of two implementations: the compiled per-step wave loads
    (`compiled._wave_loads`: the phasors turned from step to step by e^{iωΔt} and e^{−ik·Δr} —
    by Taylor polynomials for phase increments up to TAYLOR_MAX, by cos and sin beyond — each
    direction's components padded with zero ones to WAVE_PAD) against the direct evaluation
    `WaveLoadTable.at`, for a ship moving at ``speed`` [m/s] and turning, 13 components per
    direction (padded to 16), to 1e-12 of the largest load. The largest phase increment of a step
    lies in [lo, hi) (checked): the three cases take the small and the long Taylor sweep and the
    exact turn; a Taylor sweep at the third case's increments (up to 1.9 rad) would be off by
    1e-9."""
    from slosh_cli.environment.spectra import jonswap
    from slosh_cli.environment.waves import realise_sea
    from slosh_cli.vessel.hydro.database import load_database
    from slosh_cli.vessel.wave_loads import MIRROR, WaveLoadTable

    dt, n = 0.1, 400
    waves = realise_sea(lambda w: jonswap(w, 3.0, 8.7), (0.3, 2.5), 13, 1.0,
                        np.random.default_rng(4), spreading=2, n_directions=5)  # fmt: skip
    tab = WaveLoadTable(load_database("supply80"), waves, dt, np.ones(n + 1))
    (beta, goff, om, k, cb, sb, are, aim, grid, Fre, Fim, D, ddofs) = cm.wave_inputs(tab)
    assert np.all(np.diff(goff) == 16) and goff[-1] == 80
    out1, out2 = np.zeros(6), np.zeros(6)
    zc, zs, cr, ci = (np.empty(om.size) for _ in range(4))
    rc, rs, track, pq = np.cos(om * dt), np.sin(om * dt), np.zeros(3), np.empty((4, 6))
    got, ref, big = [], [], 0.0
    for m in range(n):
        t = m * dt
        x, y, psi = speed * t * np.cos(0.3), speed * t * np.sin(0.3), 0.2 + 0.004 * m
        if m % cm.ANCHOR == 0:
            track[0] = 0.0
        elif m:
            big = max(big, np.max(np.abs(k * ((x - track[1]) * cb + (y - track[2]) * sb))))
        cm._wave_loads(t, x, y, psi, beta, goff, om, k, cb, sb, are, aim, grid, Fre, Fim, D,
                       ddofs, MIRROR, out1, out2, zc, zs, rc, rs, track, cr, ci, pq)  # fmt: skip
        got.append(np.r_[out1, out2])
        ref.append(np.r_[tab.at(t, x, y, psi)])
    assert lo <= big < hi
    got, ref = np.array(got), np.array(ref)
    for part in (slice(0, 6), slice(6, 12)):  # first order, drift
        _same(got[:, part], ref[:, part], rtol=1e-12)
