"""Shared fixtures for the FMU tests: the test FMU (the default scene's rod, built by
`cargo run --example make_test_fmu`, or given by THERMOFLEX_TEST_FMU) and its extraction."""

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]

# The default scene's rod: steel (alpha = 1.2e-5 1/K), 0.30 m between its interfaces,
# reference temperature 293.15 K.
T_REF = 293.15
ALPHA = 1.2e-5
LENGTH = 0.30


@pytest.fixture(scope="session")
def fmu_path(tmp_path_factory):
    given = os.environ.get("THERMOFLEX_TEST_FMU")
    if given:
        return given
    out = tmp_path_factory.mktemp("fmu") / "slider_crank_heated.fmu"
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
