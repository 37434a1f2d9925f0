"""Sweep throughput: cases per minute of thermoflex-sweep on a LocalCluster of 1 and 2
workers, and its overhead per case against a plain `thermoflex simulate` of the same cases,
all measured in one run, interleaved, several repetitions (min and median).

    python benches/sweep/throughput.py [--thermoflex PATH] [--reps 3] [--cases 8] [--end-time 5]

The cases are the heated slider-crank at `--cases` crank speeds, `--end-time` seconds each
(about 1 s of computing per case at the default 5 s), its rod reduced once beforehand into a
shared body cache, so that what is measured is the online cases and the sweep machinery."""

import argparse
import json
import os
import pathlib
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "sweep"))

from thermoflex_sweep import load, run_sweep  # noqa: E402
from thermoflex_sweep.execute import find_thermoflex  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--thermoflex")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--cases", type=int, default=8)
    ap.add_argument("--end-time", type=float, default=5.0)
    ap.add_argument("--json")
    a = ap.parse_args()
    tf = find_thermoflex(a.thermoflex)
    work = pathlib.Path(tempfile.mkdtemp(prefix="sweep-bench-"))
    scene = REPO / "scenes" / "slider_crank_heated.toml"
    speeds = [100.0 + 100.0 * k / max(a.cases - 1, 1) for k in range(a.cases)]
    desc = work / "bench.toml"
    desc.write_text(f"""name = "bench"
scene = "{scene}"
[[parameters]]
key = "mechanism.crank_speed"
values = {speeds}
[outputs]
probes = ["slider_position"]
[run]
end_time = {a.end_time}
""")
    sweep = load(desc)
    cache = work / "cache"
    subprocess.run([tf, "simulate", str(scene), "--cache", str(cache), "--bodies-only"], check=True, capture_output=True)

    def plain():
        t0 = time.perf_counter()
        for c in sweep.cases():
            args = [tf, "simulate", str(scene), "--cache", str(cache), "--out", str(work / "plain")]
            for o in c.overrides() + ["output.plots=false", "output.vtk=false", f"solver.end_time={a.end_time}"]:
                args += ["--set", o]
            subprocess.run(args, check=True, capture_output=True)
        return time.perf_counter() - t0

    def swept(workers):
        out = work / f"sweep{workers}"
        shutil.rmtree(out, ignore_errors=True)
        out.mkdir()
        shutil.copytree(cache, out / "bodies")
        t0 = time.perf_counter()
        records = run_sweep(sweep, out, workers=workers, thermoflex=tf, echo=None)
        wall = time.perf_counter() - t0
        assert all(r["status"] == "ok" for r in records)
        return wall, sum(r["wall_s"] for r in records)

    times = {"plain": [], "w1": [], "w2": [], "w1_cases": [], "w2_cases": []}
    load_avg = []
    for _ in range(a.reps):
        times["plain"].append(plain())
        for w in (1, 2):
            wall, cases = swept(w)
            times[f"w{w}"].append(wall)
            times[f"w{w}_cases"].append(cases)
        load_avg.append(os.getloadavg()[0])
    n = len(sweep.cases())
    res = {"cases": n, "end_time_s": a.end_time, "reps": a.reps, "load_average_1min": load_avg}
    for k, v in times.items():
        res[k] = {"min_s": min(v), "median_s": statistics.median(v)}
    for w in (1, 2):
        res[f"cases_per_minute_w{w}"] = {s: 60 * n / res[f"w{w}"][f"{s}_s"] for s in ("min", "median")}
        # Overhead per case: the sweep's wall (cluster start included) over the plain runs.
        res[f"overhead_w{w}"] = {s: res[f"w{w}"][f"{s}_s"] * w / res["plain"][f"{s}_s"] - 1 for s in ("min", "median")}
    res["overhead_in_case_w1"] = {s: res["w1_cases"][f"{s}_s"] / res["plain"][f"{s}_s"] - 1 for s in ("min", "median")}
    print(json.dumps(res, indent=1))
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps(res, indent=1))
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
