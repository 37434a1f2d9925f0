"""Shared fixtures for the FMU tests: the test FMUs (the default scene's rod as FMI 2.0 and
FMI 3.0, built by `cargo run --example make_test_fmu`, or given by THERMOFLEX_TEST_FMU and
THERMOFLEX_TEST_FMU3) and their extraction."""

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
def built_fmus(tmp_path_factory):
    """(FMI 2 path, FMI 3 path): from the environment, or built here with one reduction."""
    given = os.environ.get("THERMOFLEX_TEST_FMU"), os.environ.get("THERMOFLEX_TEST_FMU3")
    if all(given):
        return given
    d = tmp_path_factory.mktemp("fmu")
    out2, out3 = d / "slider_crank_heated.fmu", d / "slider_crank_heated_fmi3.fmu"
    subprocess.run(["cargo", "run", "-q", "--example", "make_test_fmu", "--", str(out2), "--fmi3", str(out3)],
                   cwd=REPO, check=True)
    return str(out2), str(out3)


@pytest.fixture(scope="session")
def fmu_path(built_fmus):
    return built_fmus[0]


@pytest.fixture(scope="session")
def fmu3_path(built_fmus):
    return built_fmus[1]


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
