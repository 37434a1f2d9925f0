"""Running a sweep's cases on Dask.

By default a ``LocalCluster`` on this machine: one worker process per available core, one
thread each (each case is a ``thermoflex simulate`` process; more threads per worker would
only make the solvers fight for the cores). ``scheduler`` connects to an existing cluster
instead (docs/sweeps.md has a recipe for a batch-queue cluster).

Cases that differ only in online keys (solver, mechanism, drivers, …) share their reduced
bodies: each distinct body is reduced once, by the first case that needs it, on a worker,
and its files are shipped to the workers that run the cases sharing it (a no-op where the
workers share the file system). Cases finished in an earlier run of the same description
(their ``result.json`` exists) are not run again; a worker that dies mid-case has the case
rerun on another worker by the scheduler.
"""

from __future__ import annotations

import json
import os
import pathlib
import shutil
import time

from . import results
from .description import Sweep
from .run import RESULT, prepare_bodies, run_case


def find_thermoflex(given: str | None = None) -> str:
    """The thermoflex executable: the one given, $THERMOFLEX, `thermoflex` on PATH, or the
    repository's release (then debug) build next to this package."""
    candidates = [given, os.environ.get("THERMOFLEX"), shutil.which("thermoflex")]
    repo = pathlib.Path(__file__).resolve().parents[2]
    candidates += [str(repo / "target" / "release" / "thermoflex"), str(repo / "target" / "debug" / "thermoflex")]
    for c in candidates:
        if c and os.access(c, os.X_OK) and pathlib.Path(c).is_file():
            return str(pathlib.Path(c).resolve())
    raise FileNotFoundError(
        "thermoflex executable not found: give --thermoflex PATH or set $THERMOFLEX "
        "(cargo build --release builds target/release/thermoflex)"
    )


def _log(out: pathlib.Path, line: str, echo) -> None:
    with open(out / "sweep.log", "a") as f:
        f.write(time.strftime("%Y-%m-%d %H:%M:%S ") + line + "\n")
    if echo:
        echo(line)


def finished(out: pathlib.Path) -> dict:
    """The results of the cases already finished in `out`, by case hash."""
    done = {}
    for p in (out / "cases").glob(f"*/{RESULT}"):
        try:
            r = json.loads(p.read_text())
        except (OSError, ValueError):
            continue
        done[r["case"]] = r
    return done


def run_sweep(
    sweep: Sweep,
    out: str | pathlib.Path,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    thermoflex: str | None = None,
    retry_failed: bool = False,
    client=None,
    echo=print,
) -> list[dict]:
    """Run every case of `sweep` not yet finished in `out` and return the results of all
    cases in case order; writes ``out/results.csv`` and the plots. `client` is an existing
    ``dask.distributed.Client`` (then `scheduler` and `workers` are ignored)."""
    from dask.distributed import Client, LocalCluster, as_completed

    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    cases = sweep.cases()
    for stale in (out / "cases").glob(".*"):
        shutil.rmtree(stale, ignore_errors=True)
    done = finished(out)
    if retry_failed:
        for h in [h for h, r in done.items() if r["status"] != "ok"]:
            shutil.rmtree(out / "cases" / h, ignore_errors=True)
            del done[h]
    todo = [c for c in cases if c.hash not in done]
    (out / "sweep.json").write_text(
        json.dumps(
            {
                "description": str(sweep.source),
                "scene": str(sweep.scene),
                "parameters": [p.key for p in sweep.parameters],
                "cases": [{"case": c.hash, "index": c.index, "values": c.values} for c in cases],
            },
            indent=1,
        )
    )
    _log(out, f"sweep {sweep.name}: {len(cases)} cases, {len(cases) - len(todo)} already finished", echo)
    ctx = {
        "thermoflex": find_thermoflex(thermoflex),
        "scene": str(sweep.scene),
        "out": str(out.resolve()),
        "cache": str((out / "bodies").resolve()),
        "probes": list(sweep.outputs.probes),
        "statistics": list(sweep.outputs.statistics),
        "run_overrides": _run_overrides(sweep),
    }
    if todo:
        own = client is None
        if own:
            if scheduler:
                client = Client(scheduler)
            else:
                n = workers or len(os.sched_getaffinity(0))
                client = Client(LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None))
        try:
            _run_on(client, sweep, todo, ctx, out, echo, as_completed)
        finally:
            if own:
                cluster = getattr(client, "cluster", None)
                client.close()
                if cluster is not None:
                    cluster.close()
    done = finished(out)
    ordered = [done[c.hash] for c in cases if c.hash in done]
    results.write(out, sweep, ordered)
    failed = sum(r["status"] != "ok" for r in ordered)
    _log(out, f"sweep {sweep.name}: {len(ordered)} of {len(cases)} cases finished, {failed} failed; {out / 'results.csv'}", echo)
    return ordered


def _run_overrides(sweep: Sweep) -> list[str]:
    """The case runs' own settings: the sweep's end time and step, no per-case pictures."""
    o = ["output.plots=false", "output.vtk=false"]
    if sweep.end_time is not None:
        o.append(f"solver.end_time={sweep.end_time!r}")
    if sweep.step is not None:
        o.append(f"solver.step={sweep.step!r}")
    return o


def _run_on(client, sweep, todo, ctx, out, echo, as_completed) -> None:
    body_keys = [p.key for p in sweep.parameters if p.affects_bodies()]
    groups: dict = {}
    for c in todo:
        groups.setdefault(tuple(json.dumps(c.values[k]) for k in body_keys), []).append(c)
    _log(out, f"{len(todo)} cases to run on {len(client.scheduler_info()['workers'])} workers, "
         f"{len(groups)} distinct bodies", echo)
    futures = []
    for members in groups.values():
        first = members[0]
        bodies = client.submit(prepare_bodies, ctx, first.overrides() + ctx["run_overrides"], pure=False)
        for c in members:
            spec = {"hash": c.hash, "index": c.index, "values": c.values, "overrides": c.overrides()}
            futures.append(client.submit(run_case, ctx, spec, bodies, key=f"case-{c.hash}", pure=False))
    for k, f in enumerate(as_completed(futures), 1):
        try:
            r = f.result()
        except Exception as e:  # the scheduler gave up on the case (workers died repeatedly)
            _log(out, f"[{k}/{len(futures)}] {f.key}: lost ({e})", echo)
            continue
        params = ", ".join(f"{key}={v}" for key, v in r["values"].items())
        note = "ok" if r["status"] == "ok" else f"FAILED: {r['error'].splitlines()[0]}"
        _log(out, f"[{k}/{len(futures)}] case {r['case']} ({params}) {note} in {r['wall_s']:.2f} s", echo)
