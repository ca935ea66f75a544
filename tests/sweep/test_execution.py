"""Running sweeps (slosh_cli/sweep/execution.py, summary.py): the cases and summary of a sweep
against separate `slosh run`s of the same resolved cases, resuming after the parent is killed,
a worker killed during a case, a failed case, SIGINT, duplicate cases, seeds, every run kind
(tank-only, ship-only, coupled, `slosh rao`). These are consistency tests of the sweep
machinery: their references are runs of the same code without it."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from slosh_cli.cli import main
from slosh_cli.io.summary import STATISTICS, statistics
from slosh_cli.io.sweep_files import read_summary
from slosh_cli.sweep.execution import CASES, WORK
from tests.sweep.cases import write_coupled, write_ship, write_tank

SLOSH = Path(sys.executable).with_name("slosh")
ENV = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}


def _sweep(*args) -> int:
    return main(["sweep", *map(str, args), "--no-plots", "-q"])


def _stats_table(path) -> dict:
    return {s.key: np.array(s.values()) for s in statistics(path)}


def _row(summary, i) -> dict:
    return {
        q: np.array([summary["statistics"][s][i, j] for s in STATISTICS])
        for j, q in enumerate(summary["quantities"])
    }


def _same(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k], equal_nan=True) for k in a)


def _each_case_equals_its_run(summary, out: Path, tmp_path: Path, stem: str) -> None:
    """Every summary row of the sweep in ``out`` equals (exactly) the statistics of `slosh run`
    of that case's resolved YAML (its file's ``case_yaml``), written to ``<stem>.h5``."""
    for i, h in enumerate(summary["hash"]):
        with h5py.File(out / CASES / f"{h}.h5") as f:
            text = f.attrs["case_yaml"]
        alone = tmp_path / f"alone{i}.yaml"
        alone.write_text(text)
        assert main(["run", str(alone), "-o", str(tmp_path / "alone"), "-q"]) == 0
        assert _same(_row(summary, i), _stats_table(tmp_path / "alone" / f"{stem}.h5"))
        (tmp_path / "alone" / f"{stem}.h5").unlink()


def test_consistency_a_2x3_sweep_equals_six_separate_runs(tmp_path, capsys):
    """6 case files, and every summary value equal (exactly) to the statistics of `slosh run`
    of the case's YAML (the file's ``case_yaml``) — the same resolved case run alone."""
    case = write_tank(tmp_path)
    out = tmp_path / "sweep"
    assert (
        _sweep(
            case,
            "--set",
            "tanks.0.fill=0.3,0.5",
            "--set",
            "tanks.0.motion.period=1.2:1.6:0.2",
            "-o",
            out,
            "-j",
            "2",
        )
        == 0
    )
    files = sorted((out / CASES).glob("*.h5"))
    assert len(files) == 6
    s = read_summary(out)
    assert s["status"] == ["complete"] * 6
    assert sorted(f.stem for f in files) == sorted(s["hash"])
    for i, h in enumerate(s["hash"]):
        with h5py.File(out / CASES / f"{h}.h5") as f:
            params = json.loads(f.attrs["sweep_params"])
        assert params == {k: s["params"][k][i] for k in s["keys"]}
    _each_case_equals_its_run(s, out, tmp_path, "tiny")
    capsys.readouterr()
    csv = (out / "summary.csv").read_text().splitlines()
    assert len(csv) == 7 and csv[0].startswith("hash,status,point,realisation,seed,tanks.0.fill")


def _wait(cond, timeout=120.0, what=""):
    t0 = time.monotonic()
    while not cond():
        if time.monotonic() - t0 > timeout:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.05)


def _start_sweep(case, axis: str, out: Path) -> subprocess.Popen:
    """``slosh sweep`` on one worker as a separate process (to be signalled or killed)."""
    cmd = [str(SLOSH), "sweep", str(case), "--set", axis, "-o", str(out), "-j", "1"]
    return subprocess.Popen(
        [*cmd, "--no-plots", "-q"],
        env=ENV,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )


def _complete(folder: Path) -> list[Path]:
    return [p for p in (folder / CASES).glob("*.h5") if not p.name.endswith(".incomplete.h5")]


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:  # a zombie is not running
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().split(")")[-1].split()[0] != "Z"
    except OSError:
        return False


def _worker_pids(folder: Path) -> set[int]:
    out = set()
    for line in (folder / "sweep.log").read_text().splitlines():
        if " pid " in line:
            out.add(int(line.split(" pid ")[1].split(")")[0]))
    for d in (folder / WORK).glob("*-*-*") if (folder / WORK).exists() else []:
        out.add(int(d.name.split("-")[-2]))
    return out


@pytest.mark.slow
def test_resume_after_the_parent_is_killed(tmp_path):
    """SIGKILL the parent once two cases are finished: its workers end with it; the re-run runs
    only the missing cases (the finished files untouched) and its summary equals that of a
    sweep that was never interrupted."""
    case = write_tank(tmp_path, duration=12.0)
    axis = "tanks.0.motion.period=1.2:2.2:0.2"
    out = tmp_path / "killed"
    p = _start_sweep(case, axis, out)
    _wait(
        lambda: len(_complete(out)) >= 2 if (out / CASES).exists() else False,
        what="two finished cases",
    )
    os.kill(p.pid, signal.SIGKILL)
    p.wait()
    pids = _worker_pids(out)
    assert pids
    _wait(lambda: not any(_alive(q) for q in pids), timeout=10, what="the workers to end")
    done = {f.name: f.stat().st_mtime_ns for f in _complete(out)}
    assert 2 <= len(done) < 6
    assert _sweep(case, "--set", axis, "-o", out, "-j", "2") == 0
    log = (out / "sweep.log").read_text().splitlines()
    assert (
        f"6 case(s), {len(done)} finished before, {6 - len(done)} to run"
        in log[-1 - (6 - len(done))]
    )
    assert sum(" complete in " in line for line in log[-(6 - len(done)) :]) == 6 - len(done)
    assert {f: (out / CASES / f).stat().st_mtime_ns for f in done} == done
    ref = tmp_path / "whole"
    assert _sweep(case, "--set", axis, "-o", ref) == 0
    a, b = read_summary(out), read_summary(ref)
    assert a["hash"] == b["hash"] and a["status"] == b["status"] == ["complete"] * 6
    for k in STATISTICS:
        assert np.array_equal(a["statistics"][k], b["statistics"][k], equal_nan=True)
    assert not list((out / CASES).glob("*.incomplete.h5"))


def test_a_worker_killed_during_a_case_loses_nothing(tmp_path):
    """SIGKILL a worker while it writes a case: that case runs again (attempt 2) on a new
    worker; every case ends complete exactly once."""
    from slosh_cli.sweep.execution import run_sweep
    from slosh_cli.sweep.spec import build_cases, make_spec, parse_set

    case = write_tank(tmp_path, duration=20.0)
    spec = make_spec([parse_set("tanks.0.motion.period=1.2,1.4,1.6")])
    cases = build_cases(case, spec)
    out = tmp_path / "lost"
    killed: list[int] = []

    def killer():
        t0 = time.monotonic()
        while not killed and time.monotonic() - t0 < 60:
            for d in (out / WORK).glob("*-*-*") if (out / WORK).exists() else []:
                if any(p.name.endswith(".tmp") for p in d.iterdir()):
                    pid = int(d.name.split("-")[-2])
                    os.kill(pid, signal.SIGKILL)
                    killed.append(pid)
                    return
            time.sleep(0.02)

    th = threading.Thread(target=killer)
    th.start()
    res = run_sweep(cases, out, spec, case, workers=2)
    th.join()
    assert killed
    assert res["failed"] == [] and len(res["ran"]) == 3
    assert sorted(p.stem for p in _complete(out)) == sorted(c.hash for c in cases)
    assert not list((out / CASES).glob("*.incomplete.h5"))
    log = (out / "sweep.log").read_text()
    assert "(attempt 2," in log
    assert read_summary(out)["status"] == ["complete"] * 3


def test_a_failed_case_is_recorded_and_the_others_run(tmp_path, capsys):
    """A tank swayed by 30 m leaves linear theory (the result writer stops it): that case is
    failed with its error in the summary, the other complete, exit 1."""
    case = write_tank(tmp_path)
    out = tmp_path / "f"
    assert _sweep(case, "--set", "tanks.0.motion.amplitude=0.01,30", "-o", out) == 1
    err = capsys.readouterr().err
    assert "1 of 2 case(s) did not complete" in err and "free_surface_elevation" in err
    s = read_summary(out)
    assert s["status"] == ["complete", "failed"]
    assert "10 x the tank height" in s["error"][1]
    assert (
        np.isnan(s["statistics"]["max"][1]).all() and np.isfinite(s["statistics"]["max"][0]).any()
    )
    assert (out / CASES / f"{s['hash'][1]}.incomplete.h5").exists()
    # the re-run tries the failed case again, and only it
    assert _sweep(case, "--set", "tanks.0.motion.amplitude=0.01,30", "-o", out) == 1
    assert "2 case(s), 1 finished before, 1 to run" in (out / "sweep.log").read_text()


@pytest.mark.slow
def test_sigint_stops_cleanly_and_keeps_the_finished_cases(tmp_path):
    """SIGINT to the parent: exit 130, the finished cases and a summary of them kept (the others
    pending or incomplete), no worker left; the re-run runs only the rest."""
    case = write_tank(tmp_path, duration=12.0)
    axis = "tanks.0.motion.period=1.2:2.2:0.2"
    out = tmp_path / "int"
    p = _start_sweep(case, axis, out)
    _wait(
        lambda: len(_complete(out)) >= 1 if (out / CASES).exists() else False,
        what="a finished case",
    )
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert "interrupted by SIGINT" in err
    pids = _worker_pids(out)
    _wait(lambda: not any(_alive(q) for q in pids), timeout=10, what="the workers to end")
    s = read_summary(out)
    n = s["status"].count("complete")
    assert 1 <= n < 6 and set(s["status"]) <= {"complete", "pending", "incomplete"}
    assert len(_complete(out)) == n
    assert _sweep(case, "--set", axis, "-o", out) == 0
    assert f"6 case(s), {n} finished before, {6 - n} to run" in (out / "sweep.log").read_text()


def test_equal_resolved_cases_run_once(tmp_path):
    """0.5 and 0.50 resolve to one case: one file, one run, two summary rows."""
    case = write_tank(tmp_path)
    out = tmp_path / "d"
    assert _sweep(case, "--set", "tanks.0.fill=0.5,0.50,0.3", "-o", out) == 0
    s = read_summary(out)
    assert len(s["hash"]) == 3 and s["hash"][0] == s["hash"][1] != s["hash"][2]
    assert len(_complete(out)) == 2
    assert "2 case(s), 0 finished before, 2 to run" in (out / "sweep.log").read_text()
    assert np.array_equal(s["statistics"]["max"][0], s["statistics"]["max"][1])


def test_seeds_of_a_ship_give_point_means_and_spreads(tmp_path):
    """A ship alone in an irregular sea, 2 heights x 3 seeds: points.csv and /points hold the
    mean and the sample standard deviation (ddof 1) of the three realisations, computed here
    from the per-case rows; the realisations differ (their seeds do)."""
    ship = write_ship(tmp_path)
    out = tmp_path / "s"
    assert _sweep(ship, "--set", "environment.waves.hs=1.0,2.0", "--seeds", "3", "-o", out) == 0
    s = read_summary(out)
    assert s["seed"].tolist() == [3, 4, 5, 3, 4, 5]
    j = s["quantities"].index("vessel.roll")
    mx = s["statistics"]["max"][:, j]
    assert len(set(mx[:3])) == 3
    p = s["points"]
    assert p["n"].tolist() == [3, 3]
    assert p["mean"]["max"][:, j] == pytest.approx([mx[:3].mean(), mx[3:].mean()], rel=1e-14)
    assert p["std"]["max"][:, j] == pytest.approx(
        [mx[:3].std(ddof=1), mx[3:].std(ddof=1)], rel=1e-12
    )
    assert (out / "points.csv").read_text().count("\n") == 3


def test_a_sweep_of_coupled_cases_and_of_rao(tmp_path):
    """A coupled ship-tank case swept over the filling (time domain), and the same through
    `slosh rao` (--rao): the rao summary holds the file's own spectral statistics."""
    case = write_coupled(tmp_path)
    out = tmp_path / "c"
    assert _sweep(case, "--set", "tanks.0.fill=0.3,0.6", "-o", out) == 0
    s = read_summary(out)
    assert s["status"] == ["complete"] * 2
    assert "tanks.cargo.probe_0.elevation" in s["quantities"] and "vessel.roll" in s["quantities"]
    rao = tmp_path / "r"
    assert _sweep(case, "--set", "tanks.0.fill=0.3,0.6", "-o", rao, "--rao", "--n-omega", "30") == 0
    r = read_summary(rao)
    j = r["quantities"].index("vessel.roll")
    with h5py.File(rao / CASES / f"{r['hash'][0]}.h5") as f:
        assert f.attrs["run_kind"] == "rao"
        st = json.loads(f["statistics"].attrs["json"])
    assert r["statistics"]["significant"][0, j] == st["coupled"]["significant_double_amplitude"][3]
    assert r["statistics"]["mpm_3h"][0, j] == st["coupled"]["mpm_3h"][3]


def test_consistency_a_sweep_of_nonlinear_coupled_cases_equals_their_runs(tmp_path, capsys):
    """A coupled case with its tank nonlinear, swept over Hs on 2 local workers: the workers'
    server preloads only the linear runs' kernel (slosh_cli/sweep/preload.py), so each worker
    reads the nonlinear ones at its first case. Every summary value equals (exactly) the
    statistics of `slosh run` of that case's YAML."""
    case = write_coupled(tmp_path, "model: nonlinear", "nonlinear.yaml")
    out = tmp_path / "n"
    assert _sweep(case, "--set", "environment.waves.hs=0.5,1", "-o", out, "-j", "2") == 0
    s = read_summary(out)
    assert s["status"] == ["complete"] * 2
    assert "tanks.cargo.probe_0.elevation" in s["quantities"]
    for h in s["hash"]:
        with h5py.File(out / CASES / f"{h}.h5") as f:
            assert f["tanks/cargo"].attrs["model"].startswith("nonlinear")
    _each_case_equals_its_run(s, out, tmp_path, "ship")
    capsys.readouterr()


def test_the_warm_up_runs_only_on_a_cold_kernel_cache(tmp_path, monkeypatch):
    """The parent's warm-up run (a shortened first case of each compiled kind) is there so that
    workers started together do not compile the kernels at once; with the kernels in numba's
    cache already it would only add its seconds to the sweep's wall time."""
    from slosh_cli.sweep import execution as ex
    from slosh_cli.sweep.spec import build_cases, make_spec, parse_set

    cases = build_cases(write_ship(tmp_path), make_spec([parse_set("simulation.seed=1,2")]),
                        check=False)  # fmt: skip
    tasks = [ex.make_task(c, tmp_path, "") for c in cases]
    assert tasks[0]["kind"] in ex.COMPILED_KINDS
    monkeypatch.setattr(ex, "cache_is_warm", lambda: True)
    assert ex.warm_up(tasks) == {}
    monkeypatch.setattr(ex, "cache_is_warm", lambda: False)
    assert set(ex.warm_up(tasks)) == {tasks[0]["kind"]}


def test_a_worker_pipelines_its_cases_only_when_two_threads_each_fit_on_the_cores(monkeypatch):
    """A local worker runs a case's march and its outputs on two threads (kernels.step.PIPELINE)
    only when 2 × workers ≤ cores — one worker on two cores uses both —, else on one core one
    after the other; run_local gives every worker the flag for its pool."""
    from slosh_cli.kernels import step as kernel_step
    from slosh_cli.sweep import execution as ex

    for n, cores, want in ((1, 2, True), (2, 2, False), (2, 4, True), (3, 4, False), (1, 1, False)):
        assert ex._pipelines(n, cores) is want, (n, cores)

    class Conn:  # the parent's end: no task, the worker returns
        def send(self, msg):
            pass

        def recv(self):
            return None

    # the test process keeps its own signal handlers and its parent's death signal
    monkeypatch.setattr(signal, "signal", lambda *a: None)
    monkeypatch.setattr(ex, "_die_with_parent", lambda pid: None)
    for flag in (False, True):
        monkeypatch.setattr(kernel_step, "PIPELINE", not flag)
        ex._worker_main(Conn(), os.getpid(), flag)
        assert kernel_step.PIPELINE is flag

    made = []

    class Stop(Exception):
        pass

    def worker(ctx, main_pid, pipeline=False):
        made.append(pipeline)
        raise Stop

    monkeypatch.setattr(ex, "_Worker", worker)
    for cores, want in ((2, True), (1, False)):
        monkeypatch.setattr(ex, "cores", lambda c=cores: c)
        with pytest.raises(Stop):
            ex.run_local([{"hash": "x"}], 4, lambda rec: None)
        assert made[-1] is want
