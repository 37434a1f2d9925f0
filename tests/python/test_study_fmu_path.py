"""The FMU path of `thermoflex study` (examples/study_fmu_cvode.py under the Rust study):
the quick study of scenes/study_small.toml with this Python as the FMU path's interpreter
must give one "fmu-cvode" row per CVode tolerance, and those rows must track the monolithic
run of the same basis (the scene's own, packaged as the FMU) at the reference step:

* temperatures: the FMU integrates the same reduced heat equation, which does not see the
  joints (one-way coupling), so its T_max and T_mean errors against the reference equal the
  monolithic row's to within 1e-3 of the range (measured 2026-12-18: equal to 2 digits);
* slider position: within 2x the monolithic row's error plus 1e-4 (measured 7.0e-4 against
  6.9e-4);
* mid-span deflection: below 5 % of its largest magnitude (measured 1.0e-2: the joints of
  stiffness 1e8 N/m stretch by 2.2e-6 m against a largest deflection of 5.9e-4 m — the loop's floor).

A broken path (script failing, wrong initial state, wrong sample times) gives failed or
skipped rows or errors of order 1, and fails here. Cost: a few seconds plus the debug build.
"""

import csv
import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study_small")
    r = subprocess.run(["cargo", "run", "-q", "--bin", "thermoflex", "--", "study", "scenes/study_small.toml",
                        "--quick", "--no-effects", "--out", str(out), "--python", sys.executable],
                       cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "FMU path skipped" not in r.stdout, r.stdout
    with open(out / "study.csv") as f:
        rows = list(csv.DictReader(f))
    return rows, (out / "study.md").read_text()


def test_fmu_rows_track_the_monolithic_run_of_the_same_basis(study):
    rows, md = study
    fmu = [r for r in rows if r["path"] == "fmu-cvode"]
    assert [float(r["rtol"]) for r in fmu] == [1e-3, 1e-5], md
    basis = {k: fmu[0][k] for k in ["structural_modes", "thermal_modes", "thermal_constraint_modes",
                                    "thermally_induced_modes"]}
    assert basis == {"structural_modes": "4", "thermal_modes": "4", "thermal_constraint_modes": "1",
                     "thermally_induced_modes": "1"}, "the FMU is the scene's own basis"
    steps = [float(r["step"]) for r in rows if r["path"] == "monolithic"]
    mono = [r for r in rows if r["path"] == "monolithic" and all(r[k] == v for k, v in basis.items())
            and float(r["step"]) == min(steps)]
    assert len(mono) == 1, "the scene's basis runs at the reference step too"
    m = {k: float(v) for k, v in mono[0].items() if k.startswith("err_")}
    for r in fmu:
        e = {k: float(v) for k, v in r.items() if k.startswith("err_")}
        report = f"FMU rtol {r['rtol']}: {e}\nmonolithic: {m}"
        assert float(r["cpu_seconds"]) > 0.0, report
        assert float(r["joint_stretch"]) > 0.0, report
        # The study compares every probe column by name (err_<probe>).
        for q in ["err_rod_T_max", "err_rod_T_mean"]:
            assert abs(e[q] - m[q]) <= 1e-3, report
        assert e["err_slider_position"] <= 2.0 * m["err_slider_position"] + 1e-4, report
        for q in ["err_rod_midspan_deflection_y", "err_rod_midspan_deflection_z"]:
            assert 0.0 < e[q] < 0.05, report
