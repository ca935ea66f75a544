"""Estimates before allocation (slosh_cli.mesh.estimate): the figures against what the code then
really builds and writes, the refusals (exit 2, at once, naming the keys) and the slack and
extreme tanks that used to exhaust memory."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest
import yaml

from slosh_cli.cli import main
from slosh_cli.config import load_case
from slosh_cli.errors import SloshInputError
from slosh_cli.fem.linalg import Factor
from slosh_cli.geometry import shape_of
from slosh_cli.mesh.estimate import check_case, estimate_case, factor_nnz
from slosh_cli.mesh.plan import plan_mesh
from slosh_cli.tank.tank_model import build_tank

CASES = Path(__file__).resolve().parents[2] / "cases"
PAPER = {"type": "rectangular", "length": 50.0, "width": 12.0, "height": 8.0}
SWAY = {"type": "harmonic", "dof": "sway", "amplitude": 0.05, "period": 4.8, "ramp": 1.0}


def write_case(tmp_path, tanks, simulation=None, outputs=None, name="c"):
    data = {"name": name, "tanks": tanks}
    if simulation:
        data["simulation"] = simulation
    data["outputs"] = {"plots": False, **(outputs or {})}
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def tank(geometry, fill=0.5, **kw):
    return {"name": "t", "geometry": geometry, "fill": fill, **kw}


# --------------------------------------------------------------------------- figures
def test_estimate_keys_and_plan(tmp_path):
    """estimate_case reports nodes, DOFs per model, memory, steps and output size; the node
    counts are the mesh plan's."""
    path = write_case(
        tmp_path,
        [
            tank(PAPER, motion=SWAY),
            tank({"type": "cylinder", "radius": 6, "height": 8}) | {"name": "c"},
        ],
        simulation={"duration": 10.0, "dt": 0.02, "output_every": 2},
    )
    case = load_case(path)
    est = estimate_case(case)
    box, can = est["tanks"]
    assert box["nodes"] == 19635 and box["dofs"] == {"3d": 19635}
    assert box["free_surface_dofs"] == {"3d": 1785} and box["sloshing_modes"] == 1784
    assert set(can["dofs"]) == {"m0", "m1", "m2", "m3"}
    assert can["dofs"]["m1"] == can["dofs"]["m0"] - (can["mesh"]["nt"] + 1)  # no axis DOFs
    assert est["nodes"] == box["nodes"] + can["nodes"]
    assert est["steps"] == 500 and est["output_rows"] == 251  # only the tank with motion runs
    assert est["output_bytes"] > 8 * 251 * 1785
    assert box["solver"] == "modal" and est["memory_run"] > 0 and est["run_seconds"] > 0


@pytest.mark.parametrize(
    ("geometry", "fill", "mesh"),
    [
        (PAPER, 0.5, {}),
        (PAPER, 0.02, {}),
        ({"type": "prismatic", "length": 30, "radius": 4}, 0.3, {}),
    ],
)
def test_factor_model_against_superlu(make_tank, geometry, fill, mesh):
    """The fill model nnz(L + U) ≈ 25 N √(d₂ d₃) bounds the real nested-dissection factor of K + M
    from above, within a factor 2 (measured 15–24 N √(d₂ d₃))."""
    t = make_tank(geometry, fill, mesh=mesh)
    plan = plan_mesh(shape_of(t.geometry), fill, t.mesh)
    model = build_tank(t)
    fe = model.fe[None]
    real = Factor(fe.K + fe.M, model.mesh.grid[fe.dofs]).nnz
    assert real <= factor_nnz(plan) <= 2.0 * real


def test_output_estimate_against_the_file(tmp_path):
    """The estimated result file of a short run is within 25 % of the file written."""
    path = write_case(
        tmp_path,
        [
            tank(
                {"type": "rectangular", "length": 4.0, "width": 2.0, "height": 2.0},
                motion=SWAY,
                probes=[[0.0, 0.5]],
                wall_probes=[[0.0, 1.0, 0.5]],
            )
        ],
        simulation={"duration": 20.0, "dt": 0.02},
    )
    est = estimate_case(load_case(path))
    out = tmp_path / "out"
    assert main(["run", str(path), "-o", str(out), "-q"]) == 0
    size = (out / "c.h5").stat().st_size
    assert est["output_bytes"] == pytest.approx(size, rel=0.25)


# --------------------------------------------------------------------------- refusals
def test_tiny_size_refused_at_once(tmp_path, capsys):
    """mesh.size 0.001 on the paper tank (3e12 nodes; the old code tried to allocate 10 GiB):
    exit 2 within a second for both commands, naming the key, the nodes and the memory."""
    path = write_case(tmp_path, [tank(PAPER, motion=SWAY, mesh={"size": 0.001})])
    for argv in (["modes", str(path)], ["run", str(path), "-o", str(tmp_path / "o")]):
        t0 = time.perf_counter()
        assert main(argv) == 2
        assert time.perf_counter() - t0 < 1.0
        err = capsys.readouterr().err
        assert "tanks[0].mesh.size" in err and "3.33e+12 nodes" in err
        assert "TiB" in err and "mesh.max_nodes = 300000" in err
    assert not (tmp_path / "o").exists()


def test_max_nodes_is_the_limit(tmp_path, monkeypatch):
    """The limit is the case's mesh.max_nodes: lowering it refuses the default mesh, raising it
    admits a 444 000-node mesh (the memory limit, a separate check, lifted here)."""
    path = write_case(tmp_path, [tank(PAPER, mesh={"max_nodes": 10_000})])
    with pytest.raises(SloshInputError, match=r"19635 nodes.*max_nodes = 10000"):
        check_case(load_case(path), modes=10)
    path = write_case(tmp_path, [tank(PAPER, mesh={"size": 0.2})])
    with pytest.raises(SloshInputError, match=r"444019 nodes.*max_nodes = 300000"):
        check_case(load_case(path), modes=10)
    monkeypatch.setenv("SLOSH_MAX_MEMORY_GB", "1000")
    path = write_case(tmp_path, [tank(PAPER, mesh={"size": 0.2, "max_nodes": 500_000})])
    assert check_case(load_case(path), modes=10)["tanks"][0]["nodes"] == 444019


def test_long_duration_refused_at_once(tmp_path, capsys):
    """duration 1e9 s: 5e10 steps, a result file of hundreds of TiB; exit 2 at once with the
    estimated size and the keys that control it, before the result file is opened."""
    path = write_case(tmp_path, [tank(PAPER, motion=SWAY)], simulation={"duration": 1e9})
    t0 = time.perf_counter()
    assert main(["run", str(path), "-o", str(tmp_path / "o")]) == 2
    assert time.perf_counter() - t0 < 2.0
    err = capsys.readouterr().err
    for key in ("simulation.duration", "simulation.output_every", "tanks[i].probes", "TiB"):
        assert key in err
    assert not (tmp_path / "o").exists()


def test_output_limit_from_the_environment(tmp_path, monkeypatch):
    """SLOSH_MAX_OUTPUT_GB sets the result-file limit: 600 s of the paper tank writes ≈ 0.4 GiB,
    refused under a 0.1 GB limit, accepted under the default."""
    path = write_case(tmp_path, [tank(PAPER, motion=SWAY)], simulation={"duration": 600.0})
    case = load_case(path)
    assert 0.35 * 2**30 < check_case(case)["output_bytes"] < 0.5 * 2**30
    monkeypatch.setenv("SLOSH_MAX_OUTPUT_GB", "0.1")
    with pytest.raises(SloshInputError, match="SLOSH_MAX_OUTPUT_GB"):
        check_case(case)
    monkeypatch.setenv("SLOSH_MAX_OUTPUT_GB", "lots")
    with pytest.raises(SloshInputError, match="not a number"):
        check_case(case)


def test_memory_limit_from_the_environment(tmp_path, monkeypatch):
    """SLOSH_MAX_MEMORY_GB sets the memory limit of both commands."""
    path = write_case(tmp_path, [tank(PAPER, motion=SWAY)])
    case = load_case(path)
    monkeypatch.setenv("SLOSH_MAX_MEMORY_GB", "0.1")
    with pytest.raises(SloshInputError, match=r"tanks\[0\].*SLOSH_MAX_MEMORY_GB"):
        check_case(case)
    with pytest.raises(SloshInputError, match=r"-n 10.*SLOSH_MAX_MEMORY_GB"):
        check_case(case, modes=10)


def test_initial_mode_limits(tmp_path, capsys):
    """initial.mode 100000: exit 2 at once (the schema's limit, MAX_MODES); a mode number above
    the sloshing modes of the mesh (a 4 × 2 × 1 m box at mesh size 1 m: 5 × 3 surface nodes, 14
    modes): exit 2 before meshing, naming the key and the range."""
    box = {"type": "rectangular", "length": 4.0, "width": 2.0, "height": 2.0}
    path = write_case(tmp_path, [tank(box, initial={"mode": 100000})])
    t0 = time.perf_counter()
    assert main(["run", str(path), "-o", str(tmp_path / "o")]) == 2
    assert time.perf_counter() - t0 < 1.0
    assert "tanks[0].initial.mode" in capsys.readouterr().err
    path = write_case(tmp_path, [tank(box, initial={"mode": 20}, mesh={"size": 1.0})])
    with pytest.raises(SloshInputError, match=r"initial\.mode: 20 .* 14 sloshing modes"):
        check_case(load_case(path))


# --------------------------------------------------------------------------- extreme tanks
SLACK = [
    ("paper", PAPER),
    ("flat", {"type": "rectangular", "length": 100.0, "width": 100.0, "height": 1.0}),
    ("tall", {"type": "rectangular", "length": 1.0, "width": 1.0, "height": 50.0}),
    ("hcyl", {"type": "prismatic", "length": 30.0, "radius": 4.0}),
]


@pytest.mark.parametrize(("name", "geometry"), SLACK, ids=[n for n, _ in SLACK])
def test_slack_tanks_run(tmp_path, name, geometry):
    """The tanks that exhausted memory at fill 0.02 with the old default mesh (paper tank:
    95 s then out of memory; flat 100 × 100 × 1 m, tall 1 × 1 × 50 m, horizontal cylinder)
    run a short sway with the default mesh: exit 0, estimated peak memory under 2 GB (measured
    0.16–0.83 GB, docs/validation.md) and the file within 25 % of its estimate."""
    path = write_case(
        tmp_path, [tank(geometry, 0.02, motion=SWAY)], simulation={"duration": 10.0}, name=name
    )
    est = check_case(load_case(path))
    assert est["memory_run"] < 2e9 and est["nodes"] < 50_000
    out = tmp_path / "out"
    assert main(["run", str(path), "-o", str(out), "-q"]) == 0
    size = (out / f"{name}.h5").stat().st_size
    assert est["output_bytes"] == pytest.approx(size, rel=0.25)


# --------------------------------------------------------------------------- every run kind
COUPLED = """\
name: {name}
simulation: {{duration: {duration}, dt: 0.05}}
vessel: {{database: supply80}}
tanks:
  - name: cargo
    geometry: {{type: rectangular, length: 10.0, width: 6.0, height: 4.0}}
    fill: 0.5
    mesh: {{size: 1.0}}
    position: [0.0, 0.0, 1.5]
    probes: [[0.0, 1.0]]
    wall_probes: [[0.0, 1.0, 0.0]]
  - name: can
    geometry: {{type: cylinder, radius: 2.0, height: 3.0}}
    fill: 0.4
    mesh: {{size: 0.5}}
    position: [-15.0, 0.0, 1.0]
    probes: [[0.0, 1.0]]
    wall_probes: [[0.0, 1.0, 0.0]]
environment:
  waves: {{spectrum: jonswap, hs: 2.0, tp: 8.0, direction_deg: 90, n_frequencies: 10}}
{extra}
outputs: {{plots: false{outputs}}}
"""
SHIP = """\
name: {name}
simulation: {{duration: {duration}, dt: 0.05, output_every: 2}}
vessel: {{database: supply80}}
environment:
  waves: {{spectrum: jonswap, hs: 2.0, tp: 8.0, direction_deg: 90, n_frequencies: 10}}
{extra}
outputs: {{plots: false}}
"""
TANKS = """\
name: {name}
simulation: {{duration: {duration}, dt: 0.02}}
tanks:
  - name: box
    geometry: {{type: rectangular, length: 0.4, width: 1.0, height: 1.0}}
    mesh: {{size: 0.1, grading: 1.0}}
    motion: {{type: harmonic, dof: sway, amplitude: 0.01, period: 1.5}}
    probes: [[0.0, 0.2]]
    wall_probes: [[0.0, 0.5, 0.25]]
  - name: cyl
    geometry: {{type: cylinder, radius: 0.5, height: 1.0}}
    mesh: {{size: 0.1}}
    motion: {{type: harmonic, dof: surge, amplitude: 0.01, period: 1.5}}
    probes: [[0.0, 0.2]]
    wall_probes: [[0.0, 0.5, 0.25]]
outputs: {{plots: false{outputs}}}
"""
DP = "thrusters: {enabled: true, max_force: [3.0e5, 3.0e5, 1.0e7]}"
KINDS = [
    ("tank-short", TANKS, 4.0, "", ""),
    ("tank-long", TANKS, 60.0, "", ""),  # 3001 rows: three chunks of the narrow histories
    ("tank-fields", TANKS, 20.0, "", ", field_interval: 0.1"),
    ("ship", SHIP, 60.0, "", ""),
    ("dp", SHIP, 60.0, DP, ""),
    ("coupled", COUPLED, 30.0, "", ""),
    ("coupled-long", COUPLED, 200.0, "", ", uncoupled_reference: false"),
    ("coupled-dp", COUPLED, 20.0, DP, ""),
]


@pytest.mark.parametrize(("name", "text", "duration", "extra", "outputs"), KINDS,
                         ids=[k[0] for k in KINDS])  # fmt: skip
def test_result_file_estimate_of_every_run_kind(tmp_path, name, text, duration, extra, outputs):
    """The result file `slosh check` announces (estimate_case's output_bytes: every dataset of
    the run kind, the fields at their interval, whole chunks) against the file `slosh run`
    writes: within 15 % (issue 23 asks a factor 1.5; it was 10 times too large for runs with a
    vessel, whose fields are written every 0.5 s, not every row)."""
    path = tmp_path / f"{name}.yaml"
    path.write_text(text.format(name=name, duration=duration, extra=extra, outputs=outputs))
    est = estimate_case(load_case(path), harmonics=2)
    out = tmp_path / "out"
    assert main(["run", str(path), "-o", str(out), "-q"]) == 0
    size = (out / f"{name}.h5").stat().st_size
    assert est["output_bytes"] == pytest.approx(size, rel=0.15), (est["output_bytes"], size)


def test_slosh_check_prints_the_result_size(tmp_path, capsys):
    """`slosh check` prints the estimate (no "not available in this version" any more)."""
    path = tmp_path / "c.yaml"
    path.write_text(COUPLED.format(name="c", duration=30.0, extra="", outputs=""))
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out
    assert "result file: ≈ " in out and "field rows" in out
    assert "not available" not in out


@pytest.mark.slow
def test_slosh_check_estimates_the_3_hour_storm(tmp_path, capsys):
    """The issue's long case: the paper's coupled storm (cases/supply80_coupled_tank.yaml) for
    3 hours (540 000 steps; without the uncoupled reference, whose two histories are exact):
    the size `slosh check --json` announces against the file `slosh run` writes, within 15 %
    (the issue asks a factor 1.5; measured 727.3 MB announced, 727.8 MB written; it announced
    2.98 GB for 263 MB before). About 20 s of CPU and 0.73 GB of disk: marked slow."""
    data = yaml.safe_load((CASES / "supply80_coupled_tank.yaml").read_text())
    data["simulation"]["duration"] = 10800.0
    data.setdefault("outputs", {}).update(plots=False, uncoupled_reference=False)
    path = tmp_path / "storm.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    assert main(["check", "--json", str(path)]) == 0
    announced = json.loads(capsys.readouterr().out)["result_bytes"]
    out = tmp_path / "out"
    assert main(["run", str(path), "-o", str(out), "-q"]) == 0
    size = (out / f"{data['name']}.h5").stat().st_size
    assert announced == pytest.approx(size, rel=0.15), (announced, size)
