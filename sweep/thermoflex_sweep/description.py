"""The sweep description: a TOML file naming the base scene, the scene keys to vary, how
their values combine into cases, the path each case runs on and the outputs to keep.

Errors name the file and the key, as thermoflex's own scene errors do.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import pathlib
import tomllib

from . import sampling

PATHS = ("monolithic",)
COMBINE = ("product", "zip", "latin_hypercube", "sobol")
STATISTICS = ("final", "min", "max", "rms")
# Scene keys that never change a reduced body: a case that varies only these reuses the
# bodies of the others. Anything else (body sections, reduction, effects) may.
ONLINE_PREFIXES = ("solver.", "mechanism.", "drivers", "forces", "joints", "probes", "output.", "ground")


class SweepError(Exception):
    """A sweep description that cannot be run, with the file and key it concerns."""


@dataclasses.dataclass(frozen=True)
class Parameter:
    """One swept scene key: its explicit values, or the interval it is drawn from."""

    key: str
    values: tuple | None = None
    low: float | None = None
    high: float | None = None
    log: bool = False

    def affects_bodies(self) -> bool:
        return not self.key.startswith(ONLINE_PREFIXES)


@dataclasses.dataclass(frozen=True)
class Outputs:
    """What each case keeps: statistics of probe columns (a probe name selects all its
    columns), and whether its whole history is part of the result table."""

    probes: tuple
    statistics: tuple
    history: bool


@dataclasses.dataclass(frozen=True)
class Case:
    """One run of the sweep: its parameter values and the hash that names its result."""

    index: int
    values: dict
    hash: str

    def overrides(self) -> list[str]:
        """The ``--set KEY=VALUE`` arguments of the case."""
        return [f"{k}={json.dumps(v)}" for k, v in self.values.items()]


@dataclasses.dataclass(frozen=True)
class Sweep:
    """A loaded sweep description (see :func:`load`)."""

    name: str
    source: pathlib.Path
    scene: pathlib.Path
    path: str
    combine: str
    samples: int | None
    seed: int
    parameters: tuple
    outputs: Outputs
    end_time: float | None
    step: float | None

    def cases(self) -> list[Case]:
        """Every case, in a fixed order; each is keyed by a hash of the scene text, the
        path, the run settings and its parameter values."""
        keys = [p.key for p in self.parameters]
        if self.combine == "product":
            rows = [[]]
            for p in self.parameters:
                rows = [r + [v] for r in rows for v in p.values]
        elif self.combine == "zip":
            rows = [list(r) for r in zip(*(p.values for p in self.parameters))]
        else:
            draw = sampling.latin_hypercube if self.combine == "latin_hypercube" else sampling.sobol
            unit = draw(self.samples, len(self.parameters), self.seed)
            rows = [[_scale(p, u) for p, u in zip(self.parameters, point)] for point in unit]
        scene_text = self.scene.read_bytes()
        base = {
            "scene": hashlib.sha256(scene_text).hexdigest(),
            "path": self.path,
            "end_time": self.end_time,
            "step": self.step,
        }
        out = []
        for i, row in enumerate(rows):
            values = dict(zip(keys, row))
            text = json.dumps({**base, "values": values}, sort_keys=True)
            out.append(Case(i, values, hashlib.sha256(text.encode()).hexdigest()[:16]))
        return out


def _scale(p: Parameter, u: float) -> float:
    if p.log:
        return math.exp(math.log(p.low) + u * (math.log(p.high) - math.log(p.low)))
    return p.low + u * (p.high - p.low)


def load(path: str | pathlib.Path) -> Sweep:
    """Read and check a sweep description; relative paths are relative to its folder."""
    path = pathlib.Path(path)
    try:
        doc = tomllib.loads(path.read_text())
    except OSError as e:
        raise SweepError(f"cannot read sweep description {path}: {e}") from e
    except tomllib.TOMLDecodeError as e:
        raise SweepError(f"{path}: not TOML: {e}") from e

    def fail(key: str, message: str):
        raise SweepError(f"{path}: key `{key}`: {message}")

    known = {"name", "scene", "path", "combine", "samples", "seed", "parameters", "outputs", "run"}
    for k in doc:
        if k not in known:
            fail(k, f"unknown key (expected one of {', '.join(sorted(known))})")
    scene = doc.get("scene")
    if not isinstance(scene, str):
        fail("scene", "expected the path of the base scene file")
    scene_path = (path.parent / scene).resolve()
    if not scene_path.is_file():
        fail("scene", f"{scene_path} does not exist")
    run_path = doc.get("path", "monolithic")
    if run_path == "fmu":
        fail("path", "the FMU path (the body's FMU under fmpy) is not available yet; use \"monolithic\"")
    if run_path not in PATHS:
        fail("path", f"expected one of {', '.join(PATHS)}, got {run_path!r}")
    combine = doc.get("combine", "product")
    if combine not in COMBINE:
        fail("combine", f"expected one of {', '.join(COMBINE)}, got {combine!r}")
    samples = doc.get("samples")
    drawn = combine in ("latin_hypercube", "sobol")
    if drawn and not (isinstance(samples, int) and 1 <= samples <= 100_000):
        fail("samples", f"`combine = \"{combine}\"` needs a number of samples from 1 to 100000")
    if not drawn and samples is not None:
        fail("samples", f"only drawn designs have a sample count; `combine = \"{combine}\"` has its values")
    seed = doc.get("seed", 0)
    if not isinstance(seed, int) or seed < 0:
        fail("seed", "expected a non-negative integer")

    params = doc.get("parameters")
    if not isinstance(params, list) or not params:
        fail("parameters", "expected at least one [[parameters]] table")
    parameters = [_parameter(p, i, drawn, fail) for i, p in enumerate(params)]
    if len({p.key for p in parameters}) != len(parameters):
        fail("parameters", "a scene key is swept twice")
    if combine == "zip" and len({len(p.values) for p in parameters}) != 1:
        fail("parameters", "`combine = \"zip\"` needs the same number of values for every parameter")
    if combine == "product" and (count := math.prod(len(p.values) for p in parameters)) > 100_000:
        fail("parameters", f"the full-factorial design has {count} cases, more than 100000")

    o = doc.get("outputs", {})
    if not isinstance(o, dict):
        fail("outputs", "expected a table")
    probes = o.get("probes", [])
    if not isinstance(probes, list) or not all(isinstance(x, str) for x in probes):
        fail("outputs.probes", "expected a list of probe (or history column) names")
    stats = o.get("statistics", ["final"])
    if not isinstance(stats, list) or not stats or any(s not in STATISTICS for s in stats):
        fail("outputs.statistics", f"expected a list of {', '.join(STATISTICS)}")
    history = o.get("history", False)
    if not isinstance(history, bool):
        fail("outputs.history", "expected true or false")

    run = doc.get("run", {})
    for k in run:
        if k not in ("end_time", "step"):
            fail(f"run.{k}", "unknown key (expected end_time or step)")
    end_time, step = run.get("end_time"), run.get("step")
    for k, v in (("run.end_time", end_time), ("run.step", step)):
        if v is not None and not (isinstance(v, (int, float)) and v > 0 and math.isfinite(v)):
            fail(k, "expected a positive number of seconds")
    return Sweep(
        name=str(doc.get("name", path.stem)),
        source=path,
        scene=scene_path,
        path=run_path,
        combine=combine,
        samples=samples,
        seed=seed,
        parameters=tuple(parameters),
        outputs=Outputs(tuple(probes), tuple(stats), history),
        end_time=end_time,
        step=step,
    )


def _parameter(p, i: int, drawn: bool, fail) -> Parameter:
    at = f"parameters[{i}]"
    if not isinstance(p, dict):
        fail(at, "expected a table with `key` and its values")
    key = p.get("key")
    if not isinstance(key, str) or not key:
        fail(f"{at}.key", "expected the scene key path to vary, e.g. mechanism.crank_speed")
    given = [k for k in ("values", "range", "log_range", "bounds") if k in p]
    if len(given) != 1:
        fail(at, "give exactly one of values, range, log_range (explicit designs) or bounds (drawn designs)")
    kind = given[0]
    if drawn != (kind == "bounds"):
        what = "`bounds = [low, high]`" if drawn else "values, range or log_range"
        fail(f"{at}.{kind}", f"this design needs {what}")
    if kind == "values":
        values = p["values"]
        if not isinstance(values, list) or not values:
            fail(f"{at}.values", "expected a non-empty list")
        return Parameter(key, values=tuple(values))
    if kind == "bounds":
        b = p["bounds"]
        log = p.get("log", False)
        if not (isinstance(b, list) and len(b) == 2 and all(isinstance(x, (int, float)) for x in b) and b[0] < b[1]):
            fail(f"{at}.bounds", "expected [low, high] with low < high")
        if log and b[0] <= 0:
            fail(f"{at}.bounds", "a log-scaled interval must be positive")
        return Parameter(key, low=float(b[0]), high=float(b[1]), log=bool(log))
    r = p[kind]
    if not isinstance(r, dict) or set(r) != {"from", "to", "count"}:
        fail(f"{at}.{kind}", "expected { from = A, to = B, count = N }")
    a, b, n = r["from"], r["to"], r["count"]
    if not (isinstance(n, int) and 1 <= n <= 100_000):
        fail(f"{at}.{kind}.count", "expected an integer from 1 to 100000")
    if kind == "log_range" and not (a > 0 and b > 0):
        fail(f"{at}.log_range", "a log range needs positive ends")
    if n == 1:
        return Parameter(key, values=(float(a),))
    if kind == "range":
        values = [a + (b - a) * k / (n - 1) for k in range(n)]
    else:
        values = [math.exp(math.log(a) + (math.log(b) - math.log(a)) * k / (n - 1)) for k in range(n)]
    return Parameter(key, values=tuple(float(v) for v in values))

