#!/usr/bin/env bash
# Regenerate the generated tables of docs/accuracy.md in one command:
#   bash docs/regenerate_accuracy.sh
# runs the full study of the default scene and of the heat-flux scene (release build; about a
# minute each on a 2-core machine, the FMU path needs target/pyvenv from tests/run_python.sh)
# and splices each out/study_<scene>/study.md and effects.md between its
# `<!-- generated: … -->` markers, headings demoted to the document's levels. The prose
# around the tables interprets the numbers it was written with (2026-12-18) and is not
# rewritten: re-read it against the new tables.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --bin thermoflex
for scene in slider_crank_heated slider_crank_heat_flux; do
    target/release/thermoflex study "scenes/$scene.toml" --out "out/study_$scene"
done
python3 - <<'PY'
import pathlib

doc = pathlib.Path("docs/accuracy.md")
text = doc.read_text()

def splice(text, source, levels):
    body = pathlib.Path(source).read_text().strip("\n")
    body = "\n".join("#" * levels + line if line.startswith("#") else line for line in body.split("\n"))
    begin, end = f"<!-- generated: {source} -->", f"<!-- end generated: {source} -->"
    i, j = text.index(begin) + len(begin), text.index(end)
    return text[:i] + "\n" + body + "\n" + text[j:]

for scene in ["slider_crank_heated", "slider_crank_heat_flux"]:
    text = splice(text, f"out/study_{scene}/study.md", 1)
    text = splice(text, f"out/study_{scene}/effects.md", 2)
doc.write_text(text)
print("docs/accuracy.md: generated tables replaced")
PY
