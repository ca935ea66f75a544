"""The plots of a coupled result's tanks and histories (slosh_cli/plots/tank.py, coupled.py,
vessel.py): where their legends go, and the times of the snapshot and of the wall pressure."""

from __future__ import annotations

import re

import h5py
import numpy as np
import pytest

from slosh_cli import plots
from slosh_cli.config import Case, validate
from slosh_cli.io import validity
from slosh_cli.runs import run


@pytest.fixture(scope="module")
def coupled(tmp_path_factory):
    tank = {"name": "t", "geometry": {"type": "rectangular", "length": 20.0, "width": 12.0,
            "height": 8.0}, "fill": 0.3, "position": [0.0, 0.0, 1.5], "mesh": {"size": 2.0},
            "probes": [[0.0, 5.9], [9.9, 0.0]], "wall_probes": [[0.0, 6.0, 2.0]]}  # fmt: skip
    case = validate(Case, {"name": "p", "simulation": {"duration": 60.0, "dt": 0.05},
                           "vessel": {"database": "supply80",
                                      "initial": {"eta": [0, 0, 0, 0.05, 0, 0]}},
                           "tanks": [tank],
                           "outputs": {"plots": False, "field_interval": 0.5}})  # fmt: skip
    return run(case, tmp_path_factory.mktemp("plots") / "p.h5")


def test_history_legends_sit_in_a_corner_and_the_fields_are_drawn_at_their_largest(
    coupled, tmp_path, monkeypatch
):
    """Every legend of the drawn figures is in a fixed corner, not matplotlib's "best" (which
    scans every vertex of every line: 12.9 s of a 3-hour storm's 19.6 s of plots,
    docs/performance.md "The plots of a long run"); the free-surface snapshot and the
    wall-pressure plot are at the rows of the largest |ζ| and |p| of their fields, found a block
    of rows at a time (here 3 rows a block) and checked against numpy on the whole arrays."""
    drawn = []
    for mod in (plots.tank, plots.coupled, plots.vessel):
        real = mod.save

        def spy(fig, path, *a, _real=real, **k):
            axes = fig.axes
            drawn.append((path.name, [ax.get_legend() for ax in axes],
                          [ax.get_title() for ax in axes],
                          [[ln.get_ydata() for ln in ax.get_lines()] for ax in axes]))  # fmt: skip
            return _real(fig, path, *a, **k)

        monkeypatch.setattr(mod, "save", spy)
    with h5py.File(coupled) as f:
        g = f["tanks/t"]
        validity_block = 3 * max(g["free_surface_elevation"].shape[1], g["wall_pressure"].shape[1])
    monkeypatch.setattr(validity, "BLOCK_VALUES", validity_block)
    monkeypatch.setattr(plots.output, "HISTORY_POINTS", 100)  # the 1 201 rows drawn as 100
    plots.plot_any(coupled, tmp_path)
    legends = [lg for _, lgs, _, _ in drawn for lg in lgs if lg is not None]
    assert len(legends) >= 5 and all(lg._loc != 0 for lg in legends)  # 0: "best"
    titles = {name: ts for name, _, ts, _ in drawn}
    lines = {name: ys for name, _, _, ys in drawn}
    with h5py.File(coupled) as f:
        g = f["tanks/t"]
        tf = g["field_time"][()]
        fs = tf[np.argmax(np.max(np.abs(g["free_surface_elevation"][()]), axis=1))]
        wp = tf[np.argmax(np.max(np.abs(g["wall_pressure"][()]), axis=1))]
    snap = next(t for n, ts in titles.items() if n.endswith("_snapshot.png") for t in ts if t)
    wall = next(t for n, ts in titles.items() if n.endswith("_wall_pressure.png") for t in ts if t)
    assert float(re.search(r"t = ([\d.]+) s", snap).group(1)) == pytest.approx(fs, abs=0.006)
    assert float(re.search(r"t = ([\d.]+) s", wall).group(1)) == pytest.approx(wp, abs=0.006)
    # the drawn histories: 100 points of the envelope, reaching every extreme of the data
    roll = next(ys for n, ys in lines.items() if n.endswith("_coupling.png"))[0][0]
    probes = next(ys for n, ys in lines.items() if n.endswith("_probes.png"))[0]
    with h5py.File(coupled) as f:
        phi = np.degrees(f["vessel/eta"][:, 3])
        pe = f["tanks/t/probe_elevation"][()]
    assert len(roll) <= 100 and (roll.max(), roll.min()) == (phi.max(), phi.min())
    for j, y in enumerate(probes):
        assert len(y) <= 100 and (y.max(), y.min()) == (pe[:, j].max(), pe[:, j].min())
