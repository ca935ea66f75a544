"""Ship-only and DP (thruster) runs of a case, written to one HDF5 result file (docs/design.md §8).

:func:`run_ship_case` runs the vessel model of a case with no tanks — open loop
(:func:`slosh_cli.coupling.vessel.simulate_vessel`) or, with ``thrusters.enabled``, in closed loop
with the DP controller (:func:`slosh_cli.coupling.kernels.closed_loop.simulate_dp`) — and writes
the histories
through :class:`slosh_cli.io.hdf5.ResultWriter` (temporary name → ``<case>.h5`` when complete;
an interrupted or failed run leaves ``<case>.incomplete.h5`` with ``status = "incomplete"``).
Both models return whole histories — motions, LF/WF split and the environment loads they
applied — so the file is written at the end of the run, in row blocks
(chunked, resizable datasets); the writer is open during the run so an interruption still leaves
an "incomplete" file.

Layout (every dataset has ``units`` and ``long_name``; SI, radians):

* ``/time`` (N) s;
* ``/vessel/eta`` (N×6) NED [x, y, z, φ, θ, ψ]; ``/vessel/nu``, ``/vessel/nu_dot`` (N×6) body axes;
  ``/vessel/eta_lf``, ``eta_wf``, ``nu_lf``, ``nu_wf`` (the LF/WF split of docs/vessel.md; both
  kinds of run); group attributes: integrator, start ramp, radiation model;
* ``/environment/wave_elevation`` (N) at CO (the earth origin); ``/environment/tau_wave1``,
  ``tau_wave2``, ``tau_wind``, ``tau_current`` (N×6) body axes about CO;
* DP runs: ``/thrusters/tau_commanded``, ``tau_allocated``, ``tau_delivered`` (N×3) body
  [X, Y, N]; per unit ``thrust`` N, ``rpm`` rev/min, ``angle`` rad, ``power`` W (N×m);
  ``eta_ref``, ``eta_hat``, ``nu_hat``, ``bias_hat`` (N×3); static ``setpoint`` (3) NED
  [m, m, rad], ``max_thrust`` (m) N (the achievable limit of each unit), ``axis_limits`` (3) and
  the unit names in the group attribute ``unit_names``.

Root attributes (besides those of the writer: ``version``, ``case_yaml``, ``seed``, ``status``,
``wall_time_s``, ``frames``): ``run_kind`` ("vessel" | "dp") and
``wave_direction_convention``.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from slosh_cli.errors import SloshInputError

WAVE_DIRECTION_CONVENTION = (
    "direction_deg: direction the waves/wind/current travel towards, relative to the bow at the "
    "initial heading; 0 = following sea, 90 = towards starboard (beam sea from port), 180 = head "
    "sea (docs/design.md §3)"
)

SIX = "[surge, sway, heave, roll, pitch, yaw]"
LOAD6 = "N, N, N, N m, N m, N m"

#: dataset → (units, long name) of the histories of a ship run.
HISTORIES: dict[str, tuple[str, str]] = {
    "vessel/eta": ("m, m, m, rad, rad, rad", "position and Euler angles [x, y, z, phi, theta, "
                   "psi] of CO, NED (earth) frame"),
    "vessel/nu": ("m/s, m/s, m/s, rad/s, rad/s, rad/s", "velocity [u, v, w, p, q, r], body axes"),
    "vessel/nu_dot": ("m/s^2, m/s^2, m/s^2, rad/s^2, rad/s^2, rad/s^2",
                      "acceleration d(nu)/dt [u, v, w, p, q, r], body axes"),
    "vessel/eta_lf": ("m, m, m, rad, rad, rad", "low-frequency part of eta (eta - eta_wf), NED"),
    "vessel/eta_wf": ("m, m, m, rad, rad, rad",
                      "wave-frequency part of eta (linear response to tau_wave1), NED"),
    "vessel/nu_lf": ("m/s, m/s, m/s, rad/s, rad/s, rad/s", "low-frequency part of nu, body axes"),
    "vessel/nu_wf": ("m/s, m/s, m/s, rad/s, rad/s, rad/s", "wave-frequency part of nu, body axes"),
    "environment/wave_elevation": ("m", "wave elevation at CO (earth origin), positive up"),
    "environment/tau_wave1": (LOAD6, f"first-order wave load {SIX}, body axes about CO"),
    "environment/tau_wave2": (LOAD6, f"second-order (drift) wave load {SIX}, body axes about CO"),
    "environment/tau_wind": (LOAD6, f"wind load {SIX}, body axes about CO"),
    "environment/tau_current": (LOAD6, f"current load {SIX}, body axes about CO"),
    "thrusters/tau_commanded": ("N, N, N m", "DP controller command [X, Y, N], body axes"),
    "thrusters/tau_allocated": ("N, N, N m", "allocated (achievable) command [X, Y, N], body"),
    "thrusters/tau_delivered": ("N, N, N m",
                                "force delivered by the thrusters [X, Y, N], body axes"),
    "thrusters/thrust": ("N", "thrust of each unit (columns: unit_names)"),
    "thrusters/rpm": ("rev/min", "shaft speed of each unit"),
    "thrusters/angle": ("rad", "thrust direction of each unit from body x towards y"),
    "thrusters/power": ("W", "shaft power of each unit"),
    "thrusters/eta_ref": ("m, m, rad", "reference-model set-point [x, y, psi], NED"),
    "thrusters/eta_hat": ("m, m, rad", "observer LF position estimate [x, y, psi], NED"),
    "thrusters/nu_hat": ("m/s, m/s, rad/s", "observer LF velocity estimate [u, v, r], body"),
    "thrusters/bias_hat": ("N, N, N m", "observer bias estimate [X, Y, N], body axes"),
}  # fmt: skip

VESSEL_KEYS = ("eta", "nu", "nu_dot", "eta_lf", "eta_wf", "nu_lf", "nu_wf")

_DP_KEYS = {
    "tau_command": "thrusters/tau_commanded",
    "tau_allocated": "thrusters/tau_allocated",
    "tau_delivered": "thrusters/tau_delivered",
    "thrust": "thrusters/thrust",
    "rpm": "thrusters/rpm",
    "angle": "thrusters/angle",
    "power": "thrusters/power",
    "eta_ref": "thrusters/eta_ref",
    "eta_hat": "thrusters/eta_hat",
    "nu_hat": "thrusters/nu_hat",
    "bias_hat": "thrusters/bias_hat",
}


def run_kind(case) -> str:
    """What ``slosh run`` does with ``case``: ``"tank"`` (tanks under prescribed motion, no
    vessel), ``"vessel"`` (a vessel, no tanks, thrusters absent or disabled), ``"dp"`` (a vessel
    with ``thrusters.enabled``) or ``"coupled"`` (a vessel with tanks: the coupled ship–sloshing
    problem, with or without DP; :mod:`slosh_cli.coupling.coupled`). Raises
    :class:`SloshInputError` for thrusters without a vessel, or an empty case."""
    has_vessel = case.vessel is not None
    th = case.thrusters
    dp = th is not None and th.enabled
    if has_vessel and case.tanks:
        return "coupled"
    if dp and not has_vessel:
        raise SloshInputError("thrusters need a 'vessel:' section to act on")
    if case.tanks:
        return "tank"
    if not has_vessel:
        raise SloshInputError(
            "nothing to run: the case has neither a 'vessel:' nor 'tanks:' with a 'motion:'"
        )
    return "dp" if dp else "vessel"


def _fraction_progress(progress: Callable[[int, int], None] | None, n_steps: int):
    """Adapt ``progress(step, n_steps)`` to the models' ``progress(fraction)``."""
    if progress is None:
        return None

    def cb(frac: float) -> None:
        progress(min(n_steps, int(round(frac * n_steps))), n_steps)

    return cb


def _n_steps(case, duration: float | None = None) -> int:
    sim = case.simulation
    return int(round((sim.duration if duration is None else duration) / sim.dt))


def _write_histories(w, t: np.ndarray, rows: dict[str, np.ndarray], block: int) -> None:
    for name, a in rows.items():
        units, long_name = HISTORIES[name]
        w.create(name, np.shape(a)[1:], units, long_name)
    for i0 in range(0, t.size, block):
        i1 = min(t.size, i0 + block)
        w.append(t[i0:i1], {k: v[i0:i1] for k, v in rows.items()})


def run_ship_case(
    case,
    out_path,
    progress: Callable[[int, int], None] | None = None,
    *,
    base_dir=None,
    block: int = 4096,
) -> Path:
    """Run the ship-only or DP case ``case`` (a validated case, :func:`run_kind` "vessel" or
    "dp") and write its HDF5 result at ``out_path`` (module docstring; atomically, an
    interrupted run leaves ``<case>.incomplete.h5``). ``progress(step, n_steps)`` is called
    during the run (it may raise to abort it). ``base_dir`` resolves relative files of the case
    (default: the case file's folder). ``block``: rows per write. Returns the path."""
    from slosh_cli.config.checks import check_case
    from slosh_cli.io.hdf5 import ResultWriter

    kind = run_kind(case)
    if kind not in ("vessel", "dp"):
        raise SloshInputError("run_ship_case runs a vessel case (no tanks)")
    if base_dir is None:
        base_dir = case.base_dir
    warnings = check_case(case, base_dir)  # refusals (SloshInputError) before the run
    out_path = Path(out_path)
    n_steps = _n_steps(case)
    cb = _fraction_progress(progress, n_steps)
    attrs = {"run_kind": kind, "wave_direction_convention": WAVE_DIRECTION_CONVENTION}
    with ResultWriter(out_path, case, flush_every=block, attrs=attrs) as w:
        for msg in warnings:
            w.warn(msg)
        if kind == "vessel":
            from slosh_cli.coupling.vessel import simulate_vessel

            H = simulate_vessel(case, cb, base_dir=base_dir)
        else:
            from slosh_cli.coupling.kernels.closed_loop import simulate_dp

            H = simulate_dp(case, progress=cb, base_dir=base_dir)
        rows = {f"vessel/{k}": H[k] for k in VESSEL_KEYS if k in H}
        vattrs = dict(H.get("attrs", {}))
        vattrs.setdefault("nu_dot_method", "model right-hand side at the stored state")
        for k in ("wave_elevation", "tau_wave1", "tau_wave2", "tau_wind", "tau_current"):
            rows[f"environment/{k}"] = np.asarray(H[k], float)
        if kind == "dp":
            for k, name in _DP_KEYS.items():
                if k in H:
                    rows[name] = np.asarray(H[k], float)
        t = np.asarray(H["time"], float)
        _write_histories(w, t, rows, block)
        g = w.file["vessel"]
        for k, v in vattrs.items():
            g.attrs[k] = v
        if kind == "dp":
            g = w.file["thrusters"]
            g.attrs["unit_names"] = list(H.get("unit_names", []))
            g.attrs["form"] = "units" if case.thrusters.units else "max_force"
            statics = {
                "setpoint": (H["setpoint"], "m, m, rad", "DP set-point [x, y, psi], NED"),
                "max_thrust": (
                    H["unit_limits"],
                    "N",
                    "achievable thrust limit of each unit (simple form: axis limits)",
                ),
                "axis_limits": (
                    H["axis_limits"],
                    "N, N, N m",
                    "largest |X|, |Y|, |N| each achievable alone",
                ),
            }
            for k, (a, units, long_name) in statics.items():
                w.add_static(f"thrusters/{k}", a, units, long_name)
        if progress is not None:
            progress(n_steps, n_steps)
    return out_path


def read_ship_result(path) -> dict:
    """Read a ship-run result file: ``time``, ``attrs`` (root), ``vessel`` and ``environment``
    ({name: array}), and, when present, ``thrusters`` as the histories dict that
    :func:`slosh_cli.plots.dp.plot_dp` takes (``time``, ``eta``, ``tau_command``,
    ``tau_delivered``, ``thrust``, ``rpm``, ``angle``, ``power``, ``setpoint``, ``unit_names``,
    ``unit_limits``, ``axis_limits``). ``units``: {dataset path: units}."""
    import h5py

    out: dict = {"vessel": {}, "environment": {}, "units": {}}
    with h5py.File(path, "r") as f:
        out["attrs"] = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
        out["time"] = f["time"][()]
        for grp in ("vessel", "environment"):
            if grp in f:
                for k, d in f[grp].items():
                    out[grp][k] = d[()]
                    out["units"][f"{grp}/{k}"] = d.attrs.get("units", "")
        if "thrusters" in f:
            g = f["thrusters"]
            H = {"time": out["time"], "eta": out["vessel"].get("eta")}
            inv = {v.split("/", 1)[1]: k for k, v in _DP_KEYS.items()}
            for k, d in g.items():
                H[inv.get(k, k)] = d[()]
                out["units"][f"thrusters/{k}"] = d.attrs.get("units", "")
            H["unit_limits"] = H.pop("max_thrust", None)
            H["unit_names"] = [str(s) for s in g.attrs.get("unit_names", [])]
            out["thrusters"] = H
    return out
