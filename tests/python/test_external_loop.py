"""The external crank-slider loop (examples/external_loop.py): a Python host drives the
default scene's rod FMU by hand through fmpy's FMU2Model, closes the slider-crank around it
with stiff spring-damper joints and an implicit integrator, and must agree with the
monolithic solver's run of the same scene (examples/monolithic_history.rs).

Tolerance. The spring-damper joints of stiffness k stretch by F/k under the joint force F,
which the monolithic model's rigid joints do not allow; the slider position and the rod's
mid-span deflection (measured from the chord between the two joints) may therefore differ by
δ = (max|F_pin| + max|F_slider|)/k — measured during the run. We allow 3 δ plus 1e-3 of each
quantity's excursion for the different time integrators (generalized-α vs SDIRK2, both second
order, same step 1e-4 s over 100–200 steps). The temperatures do not see the joints (the heat
equation is one-way coupled), so they get the integrator allowance alone.
"""

import csv
import importlib.util
import pathlib
import subprocess

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
SCENE = REPO / "scenes" / "slider_crank_heated.toml"
END = 0.02  # s: 200 steps


def _load_example():
    spec = importlib.util.spec_from_file_location("external_loop", REPO / "examples" / "external_loop.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def monolithic(tmp_path_factory):
    """The monolithic history and, packaged from the same reduced body, the rod FMU."""
    d = tmp_path_factory.mktemp("mono")
    out, fmu = d / "history.csv", d / "slider_crank_heated.fmu"
    r = subprocess.run(["cargo", "run", "-q", "--example", "monolithic_history", "--", str(SCENE), str(END), str(out),
                        str(fmu)], cwd=REPO, check=True, capture_output=True, text=True)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}, float(r.stdout.strip()), str(fmu)


def test_external_loop_agrees_with_monolithic(monolithic, tmp_path):
    ex = _load_example()
    mono, mono_wall, rod_fmu = monolithic
    scene = ex.Scene(SCENE)
    loop = ex.ExternalLoop(ex.RodFMU(rod_fmu, unzipdir=str(tmp_path / "unz")), scene, k=1e8)
    rows, wall = loop.run(END, scene.step)
    loop.close()
    ext = {name: rows[:, j] for j, name in enumerate(ex.COLUMNS)}
    assert len(ext["time"]) == len(mono["time"])
    np.testing.assert_allclose(ext["time"], mono["time"], atol=1e-12)
    delta = (loop.max_force[0] + loop.max_force[1]) / loop.k
    assert delta > 0.0
    report = []
    for name, compliance in [("slider_position", 3 * delta), ("rod_midspan_deflection_y", 3 * delta),
                             ("rod_midspan_deflection_z", 3 * delta), ("rod_T_max", 0.0), ("rod_T_mean", 0.0)]:
        m, e = mono[name], ext[name]
        tol = compliance + 1e-3 * (m.max() - m.min()) + 1e-12
        err = float(np.max(np.abs(m - e)))
        report.append(f"{name}: max error {err:.3e}, tolerance {tol:.3e}")
        assert err <= tol, "\n".join(report)
    print(f"\njoint stretch δ = {delta:.3e} m; external loop {wall:.2f} s, monolithic {mono_wall:.2f} s wall")
    print("\n".join(report))
    # The slider really moved (the comparison is not of two constants).
    assert mono["slider_position"].max() - mono["slider_position"].min() > 1e-3
