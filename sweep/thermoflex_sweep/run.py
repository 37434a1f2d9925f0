"""What a worker does: prepare a case's reduced bodies, run one case with ``thermoflex
simulate``, reduce its history to the sweep's outputs, and write its
result atomically under the case's hash.

A case runs in a folder of its own attempt (``cases/.HASH.ATTEMPT``), which is renamed to
``cases/HASH`` once its ``result.json`` is written: a result is either whole or absent, a
killed attempt leaves only a hidden folder (removed by the next sweep), and when two
attempts of one case both finish, the first rename wins and the other is discarded, so the
table never holds a case twice.
"""

from __future__ import annotations

import csv
import ctypes
import json
import math
import os
import pathlib
import shutil
import signal
import subprocess
import time
import uuid

RESULT = "result.json"


def _die_with_parent():
    """In the child: get SIGTERM when the worker that started it dies, so that a killed
    worker does not leave its thermoflex run going (it then stops cleanly)."""
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except OSError:
        pass


def _thermoflex(args: list[str], env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(args, capture_output=True, text=True, preexec_fn=_die_with_parent, env=env)


def _error_of(proc: subprocess.CompletedProcess) -> str:
    """The error a failed thermoflex run reported (its `error:` line and what follows)."""
    lines = proc.stderr.strip().splitlines()
    for i, line in enumerate(lines):
        if line.startswith("error:"):
            return "\n".join(lines[i:])[:4000]
    return ("\n".join(lines[-10:]) or f"exit status {proc.returncode}")[:4000]


def prepare_bodies(ctx: dict, overrides: list[str]) -> dict:
    """Reduce (or find) the bodies of a case in this worker's body cache and return them as
    ``{"files": {name: bytes}, "error": message or None}``, for the client to ship to the
    workers that run the cases sharing them."""
    cache = pathlib.Path(ctx["cache"])
    args = [ctx["thermoflex"], "simulate", ctx["scene"], "--cache", str(cache), "--bodies-only"]
    for o in overrides:
        args += ["--set", o]
    proc = _thermoflex(args)
    if proc.returncode != 0:
        return {"files": {}, "error": _error_of(proc)}
    files = {}
    for line in proc.stdout.splitlines():
        # "  body NAME p_f .., p_T ..: reduced in .. s (.. nodes), stored PATH" / "unchanged, loaded PATH"
        for marker in ("stored ", "loaded "):
            if marker in line:
                p = pathlib.Path(line.rsplit(marker, 1)[1].strip())
                files[p.name] = p.read_bytes()
    return {"files": files, "error": None}


def _install_bodies(cache: pathlib.Path, bodies: dict) -> None:
    """Put shipped body files into the local cache (skipped when already there: a shared
    file system, or an earlier case on this worker)."""
    cache.mkdir(parents=True, exist_ok=True)
    for name, data in bodies.get("files", {}).items():
        target = cache / name
        if not target.exists():
            tmp = cache / f".{name}.{uuid.uuid4().hex}"
            tmp.write_bytes(data)
            os.replace(tmp, target)


def read_history(path: pathlib.Path) -> tuple[list[str], list[list[float]]]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(x) for x in r] for r in rows[1:] if r]


def statistics(columns: list[str], rows: list[list[float]], probes, stats) -> dict:
    """`{column.stat: value}` for every column of each probe (a probe name selects the column
    of that name and those named `probe_*`; no probes: every column but time)."""
    wanted = []
    for p in probes or [c for c in columns if c != "time"]:
        match = [c for c in columns if c == p or c.startswith(p + "_")]
        if not match:
            raise KeyError(f"outputs.probes: `{p}` is not a column of the history ({', '.join(columns)})")
        wanted += [c for c in match if c not in wanted]
    out = {}
    for c in wanted:
        j = columns.index(c)
        x = [r[j] for r in rows]
        for s in stats:
            if s == "final":
                v = x[-1]
            elif s == "min":
                v = min(x)
            elif s == "max":
                v = max(x)
            else:
                v = math.sqrt(sum(a * a for a in x) / len(x))
            out[f"{c}.{s}"] = v
    return out


def run_case(ctx: dict, case: dict, bodies: dict) -> dict:
    """Run one case (see the module docs) and return its result record."""
    cases = pathlib.Path(ctx["out"]) / "cases"
    final = cases / case["hash"]
    if (final / RESULT).exists():
        return json.loads((final / RESULT).read_text())
    cases.mkdir(parents=True, exist_ok=True)
    attempt = cases / f".{case['hash']}.{uuid.uuid4().hex[:8]}"
    cache = pathlib.Path(ctx["cache"])
    _install_bodies(cache, bodies)
    t0 = time.perf_counter()
    args = [ctx["thermoflex"], "simulate", ctx["scene"], "--out", str(attempt), "--cache", str(cache)]
    for o in case["overrides"] + ctx["run_overrides"]:
        args += ["--set", o]
    proc = _thermoflex(args)
    status, error = ("ok", None) if proc.returncode == 0 else ("failed", _error_of(proc))
    wall = time.perf_counter() - t0
    result = {"case": case["hash"], "index": case["index"], "values": case["values"], "status": status,
              "error": error, "wall_s": wall, "worker_pid": os.getpid(), "outputs": {}}
    history = attempt / "history.csv"
    if status == "ok":
        try:
            columns, rows = read_history(history)
            result["outputs"] = statistics(columns, rows, ctx["probes"], ctx["statistics"])
        except (OSError, KeyError, ValueError, IndexError) as e:
            result["status"], result["error"] = "failed", f"reading {history}: {e}"
    if history.exists():
        result["history"] = f"cases/{case['hash']}/history.csv"
    attempt.mkdir(parents=True, exist_ok=True)
    tmp = attempt / f".{RESULT}.partial"
    tmp.write_text(json.dumps(result, indent=1))
    os.replace(tmp, attempt / RESULT)
    try:
        os.rename(attempt, final)
    except OSError:
        # Another attempt of this case finished first: keep its result, drop ours.
        shutil.rmtree(attempt, ignore_errors=True)
        return json.loads((final / RESULT).read_text())
    return result
