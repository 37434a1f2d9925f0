"""The sweep's results as a user looks at them: one table of every case (parameters and
outputs) and plots of each output against each swept parameter, plus a contour of each
output over the first two parameters when there are two or more."""

from __future__ import annotations

import csv
import math
import os
import pathlib


def _atomic_csv(path: pathlib.Path, header: list[str], rows: list[list]) -> None:
    tmp = path.with_name(f".{path.name}.partial")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    os.replace(tmp, path)


def write(out: pathlib.Path, sweep, records: list[dict]) -> None:
    """`out/results.csv` and `out/plots/*.png` from the case records."""
    keys = [p.key for p in sweep.parameters]
    outputs = sorted({k for r in records for k in r["outputs"]})
    header = ["case", "index", "status", *keys, *outputs, "wall_s", "history", "error"]
    rows = [
        [r["case"], r["index"], r["status"], *(r["values"][k] for k in keys), *(r["outputs"].get(o, "") for o in outputs),
         f"{r['wall_s']:.4f}", r.get("history", "") if sweep.outputs.history else "", (r["error"] or "").replace("\n", " ")]
        for r in records
    ]
    _atomic_csv(out / "results.csv", header, rows)
    ok = [r for r in records if r["status"] == "ok"]
    if ok and outputs:
        plots(out / "plots", keys, outputs, ok)


def _numeric(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def plots(folder: pathlib.Path, keys: list[str], outputs: list[str], ok: list[dict]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder.mkdir(parents=True, exist_ok=True)
    numeric = [k for k in keys if all(_numeric(r["values"][k]) for r in ok)]
    for o in outputs:
        y = [r["outputs"][o] for r in ok]
        for k in numeric:
            x = [r["values"][k] for r in ok]
            fig, ax = plt.subplots(figsize=(6, 4))
            ax.plot(x, y, "o")
            ax.set_xlabel(k)
            ax.set_ylabel(o)
            ax.set_title(f"{o} against {k} ({len(ok)} cases)")
            ax.grid(True, alpha=0.3)
            _save(fig, folder / f"{_file(o)}__{_file(k)}.png")
        if len(numeric) >= 2 and len(ok) >= 4:
            a, b = numeric[:2]
            xa, xb = [r["values"][a] for r in ok], [r["values"][b] for r in ok]
            if len(set(xa)) >= 2 and len(set(xb)) >= 2:
                fig, ax = plt.subplots(figsize=(6, 5))
                try:
                    c = ax.tricontourf(xa, xb, y, levels=12)
                    fig.colorbar(c, ax=ax, label=o)
                except (ValueError, RuntimeError):  # too few distinct points to triangulate
                    ax.scatter(xa, xb, c=y)
                ax.plot(xa, xb, "k.", ms=3)
                ax.set_xlabel(a)
                ax.set_ylabel(b)
                ax.set_title(o)
                _save(fig, folder / f"{_file(o)}__contour.png")


def _file(name: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "._-" else "_" for ch in name)


def _save(fig, path: pathlib.Path) -> None:
    import matplotlib.pyplot as plt

    tmp = path.with_name(f".{path.stem}.partial.png")
    fig.tight_layout()
    fig.savefig(tmp, dpi=100)
    plt.close(fig)
    os.replace(tmp, path)
