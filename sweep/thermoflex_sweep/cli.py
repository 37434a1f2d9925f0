"""``thermoflex-sweep SWEEP.toml``: run a sweep description's cases on Dask and write the
table and plots (docs/sweeps.md)."""

from __future__ import annotations

import argparse
import pathlib
import sys

from .description import SweepError, load
from .execute import run_sweep


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="thermoflex-sweep", description=__doc__.split("\n\n")[0])
    ap.add_argument("sweep", help="the sweep description (TOML)")
    ap.add_argument("--out", help="output folder (default: sweeps/<sweep name>)")
    ap.add_argument("--scheduler", help="address of an existing Dask scheduler (default: a LocalCluster here)")
    ap.add_argument("--workers", type=int, help="LocalCluster workers (default: the available cores)")
    ap.add_argument("--thermoflex", help="the thermoflex executable (default: $THERMOFLEX, PATH, this repository's build)")
    ap.add_argument("--retry-failed", action="store_true", help="run again the cases that failed in an earlier run")
    args = ap.parse_args(argv)
    try:
        sweep = load(args.sweep)
        out = pathlib.Path(args.out) if args.out else pathlib.Path("sweeps") / sweep.name
        records = run_sweep(sweep, out, scheduler=args.scheduler, workers=args.workers, thermoflex=args.thermoflex,
                            retry_failed=args.retry_failed)
    except (SweepError, FileNotFoundError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("interrupted: finished cases are kept; run the same command again to complete the rest", file=sys.stderr)
        return 130
    return 0 if all(r["status"] == "ok" for r in records) and len(records) == len(sweep.cases()) else 2


if __name__ == "__main__":
    sys.exit(main())
