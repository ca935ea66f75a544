"""Reading a ship run's result file back as the histories dict the plots take
(docs/results.md; :func:`slosh_cli.open_result` reads any file as a labelled dataset)."""

from __future__ import annotations

import h5py

from slosh_cli.layout import DP_DATASETS


def read_ship_result(path, only: tuple[str, ...] | None = None) -> dict:
    """Read a ship-run result file: ``time``, ``attrs`` (root), ``vessel`` and ``environment``
    ({name: array}), and, when present, ``thrusters`` as the histories dict that
    :func:`slosh_cli.plots.dp.plot_dp` takes (``time``, ``eta``, ``tau_command``,
    ``tau_delivered``, ``thrust``, ``rpm``, ``angle``, ``power``, ``setpoint``, ``unit_names``,
    ``unit_limits``, ``axis_limits``). ``units``: {dataset path: units}. ``only``: the
    ``vessel`` and ``environment`` datasets to read by their paths (``"vessel/eta"``), the
    others left out (a 3-hour storm's are 26 MB each); default all."""
    out: dict = {"vessel": {}, "environment": {}, "units": {}}
    with h5py.File(path, "r") as f:
        out["attrs"] = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
        out["time"] = f["time"][()]
        for grp in ("vessel", "environment"):
            if grp in f:
                for k, d in f[grp].items():
                    if only is not None and f"{grp}/{k}" not in only:
                        continue
                    out[grp][k] = d[()]
                    out["units"][f"{grp}/{k}"] = d.attrs.get("units", "")
        if "thrusters" in f:
            g = f["thrusters"]
            H = {"time": out["time"], "eta": out["vessel"].get("eta")}
            inv = {v.split("/", 1)[1]: k for k, v in DP_DATASETS.items()}
            for k, d in g.items():
                H[inv.get(k, k)] = d[()]
                out["units"][f"thrusters/{k}"] = d.attrs.get("units", "")
            H["unit_limits"] = H.pop("max_thrust", None)
            H["unit_names"] = [str(s) for s in g.attrs.get("unit_names", [])]
            out["thrusters"] = H
    return out
