"""thermoflex-sweep on a LocalCluster: results equal to the same cases run one by one, a
killed worker's case completes once, an interrupted sweep resumes without redoing finished
cases, and a bad value fails its case only.

The cases run the elastic slider-crank (a flexible rod, reduced once per distinct
`reduction.structural_modes`) for a few milliseconds with the thermoflex build given by
$THERMOFLEX (tests/run_python.sh sets it)."""

import json
import os
import pathlib
import signal
import subprocess
import sys
import threading
import time

import pytest

from thermoflex_sweep import load, run_sweep
from thermoflex_sweep.execute import find_thermoflex

REPO = pathlib.Path(__file__).resolve().parents[2]
SCENE = REPO / "scenes" / "slider_crank_elastic.toml"


def write_sweep(tmp_path, end_time=0.01, extra_values=None, name="rod"):
    speeds = [100.0, 130.0, 160.0, 190.0]
    modes = [6, 8]
    conductivity = "" if extra_values is None else f"""
[[parameters]]
key = "body.material.conductivity"
values = {json.dumps(extra_values)}
"""
    text = f"""
name = "{name}"
scene = "{SCENE}"
combine = "{'product' if extra_values is None else 'zip'}"

[[parameters]]
key = "mechanism.crank_speed"
values = {json.dumps(speeds if extra_values is None else speeds[:len(extra_values)])}
{'' if extra_values is not None else f'''
[[parameters]]
key = "reduction.structural_modes"
values = {json.dumps(modes)}
'''}{conductivity}
[outputs]
probes = ["slider_position", "rod_midspan_deflection_y"]
statistics = ["final", "max", "rms"]

[run]
end_time = {end_time}
"""
    p = tmp_path / f"{name}.toml"
    p.write_text(text)
    return p


@pytest.fixture(scope="module")
def cluster():
    from dask.distributed import Client, LocalCluster

    c = Client(LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None))
    yield c
    cluster = c.cluster
    c.close()
    cluster.close()


def test_eight_cases_on_two_workers_equal_the_cases_run_one_by_one(tmp_path, cluster):
    sweep = load(write_sweep(tmp_path))
    out = tmp_path / "out"
    records = run_sweep(sweep, out, client=cluster, echo=None)
    assert len(records) == 8 and all(r["status"] == "ok" for r in records), records
    assert len({r["worker_pid"] for r in records}) == 2, "both workers ran cases"
    # Two distinct bodies (structural_modes 6 and 8), each reduced once into the cache.
    assert len(list((out / "bodies").glob("*.tfbody"))) == 2
    log = (out / "sweep.log").read_text()
    assert "2 distinct bodies" in log and "[8/8]" in log
    thermoflex = find_thermoflex()
    for case in sweep.cases():
        one = tmp_path / f"one_{case.index}"
        args = [thermoflex, "simulate", str(SCENE), "--out", str(one), "--cache", str(tmp_path / "own_cache")]
        for o in case.overrides() + ["output.plots=false", "output.vtk=false", "solver.end_time=0.01"]:
            args += ["--set", o]
        subprocess.run(args, check=True, capture_output=True)
        swept = (out / "cases" / case.hash / "history.csv").read_bytes()
        assert swept == (one / "history.csv").read_bytes(), f"case {case.index} {case.values}"
    table = (out / "results.csv").read_text().splitlines()
    assert len(table) == 9 and table[0].startswith("case,index,status,mechanism.crank_speed,reduction.structural_modes")
    assert (out / "plots" / "slider_position.final__mechanism.crank_speed.png").stat().st_size > 1000
    assert (out / "plots" / "slider_position.final__contour.png").exists()


def test_a_killed_worker_has_its_case_rerun_once(tmp_path, cluster):
    sweep = load(write_sweep(tmp_path, end_time=0.1, name="killed"))
    out = tmp_path / "out"
    killed = {}

    def kill_one():
        # Once the first case has finished, kill a worker that is running another.
        t0 = time.time()
        while not list((out / "cases").glob("*/result.json")) and time.time() - t0 < 300:
            time.sleep(0.05)
        pids = cluster.run(os.getpid)
        addr, pid = sorted(pids.items())[0]
        killed["pid"] = pid
        os.kill(pid, signal.SIGKILL)

    t = threading.Thread(target=kill_one)
    t.start()
    records = run_sweep(sweep, out, client=cluster, echo=None)
    t.join()
    assert "pid" in killed
    assert len(records) == 8 and all(r["status"] == "ok" for r in records), records
    assert len({r["case"] for r in records}) == 8
    table = (out / "results.csv").read_text().splitlines()[1:]
    assert len(table) == 8 and len({row.split(",")[0] for row in table}) == 8, "no case twice in the table"
    # One folder per case; the killed attempt may leave its hidden attempt folder (removed by
    # the next sweep into this folder), never a second result.
    folders = [p.name for p in (out / "cases").iterdir()]
    assert sorted(f for f in folders if not f.startswith(".")) == sorted(r["case"] for r in records)
    assert all(f.split(".")[1] in {r["case"] for r in records} for f in folders if f.startswith("."))
    cluster.wait_for_workers(2, timeout=60)


def test_an_interrupted_sweep_resumes_without_redoing_finished_cases(tmp_path):
    path = write_sweep(tmp_path, end_time=0.1, name="resumed")
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "thermoflex_sweep.cli", str(path), "--out", str(out), "--workers", "1"]
    first = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t0 = time.time()
    while len(list((out / "cases").glob("*/result.json"))) < 2 and time.time() - t0 < 300:
        time.sleep(0.05)
    first.send_signal(signal.SIGINT)
    _, err = first.communicate(timeout=120)
    assert first.returncode != 0
    finished = {p.parent.name: p.stat().st_mtime_ns for p in (out / "cases").glob("*/result.json")}
    assert 2 <= len(finished) < 8, (finished, err)
    second = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert second.returncode == 0, second.stderr
    assert f"{len(finished)} already finished" in second.stdout
    after = {p.parent.name: p.stat().st_mtime_ns for p in (out / "cases").glob("*/result.json")}
    assert len(after) == 8
    assert all(after[h] == m for h, m in finished.items()), "finished cases were not run again"


def test_a_bad_value_fails_its_case_and_the_others_complete(tmp_path, cluster):
    sweep = load(write_sweep(tmp_path, extra_values=[45.0, -1.0, 30.0], name="bad"))
    records = run_sweep(sweep, tmp_path / "out", client=cluster, echo=None)
    assert [r["status"] for r in records] == ["ok", "failed", "ok"], records
    assert "body.material.conductivity" in records[1]["error"] and "positive" in records[1]["error"]
    row = (tmp_path / "out" / "results.csv").read_text().splitlines()[2]
    assert "failed" in row and "conductivity" in row
