"""Shared fixtures for the FMU tests: the test FMU (built by
`cargo run --example make_test_fmu`, or given by THERMOFLEX_TEST_FMU), its extraction and
the numbers of the test body (examples/make_test_fmu.rs) for the closed forms."""

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]

# The test body (examples/make_test_fmu.rs): m = 2 kg, centre of mass c = (0.1, 0, 0) m in body
# axes, inertia about it diag(0.01, 0.05, 0.05) kg m^2; marker 1 at the frame origin, marker 2
# at (0.3, 0, 0) rotated +90 deg about x.
MASS = 2.0
COM = (0.1, 0.0, 0.0)
J_COM = (0.01, 0.05, 0.05)
MARKER2 = (0.3, 0.0, 0.0)
G = -9.81


@pytest.fixture(scope="session")
def fmu_path(tmp_path_factory):
    given = os.environ.get("THERMOFLEX_TEST_FMU")
    if given:
        return given
    out = tmp_path_factory.mktemp("fmu") / "thermoflex_test_body.fmu"
    subprocess.run(["cargo", "run", "-q", "--example", "make_test_fmu", "--", str(out)], cwd=REPO, check=True)
    return str(out)


@pytest.fixture(scope="session")
def unzipped(fmu_path, tmp_path_factory):
    from fmpy import extract

    return extract(fmu_path, unzipdir=str(tmp_path_factory.mktemp("unzipped")))


@pytest.fixture(scope="session")
def md(fmu_path):
    from fmpy import read_model_description

    return read_model_description(fmu_path)


@pytest.fixture(scope="session")
def vr(md):
    """Value reference by variable name."""
    return {v.name: v.valueReference for v in md.modelVariables}
