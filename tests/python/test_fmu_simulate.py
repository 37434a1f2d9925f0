"""fmpy runs the default rod's FMU (ME with CVode and Euler, CS): at rest it stays at rest;
with the hot band heated it lengthens, by less than the whole rod heated uniformly would,
and keeps its momentum (its centre of mass stays put)."""

import numpy as np
from fmpy import simulate_fmu

from conftest import ALPHA, LENGTH, T_REF

DT = 100.0  # K: the hot band is ramped to T_REF + DT
RAMP = 0.05  # s
BOUND = ALPHA * LENGTH * DT  # the elongation of the whole rod uniformly at +DT
OUT = ["body.elongation", "body.T_max", "body.T_mean", "marker[1].position[1]", "marker[2].position[1]",
       "body.midspan_deflection[1]"]


def heated(fmu_path, **kw):
    # A ramp, slow against the rod's axial vibration (8 kHz), so the response is quasi-static.
    inputs = np.array([(0.0, T_REF), (RAMP, T_REF + DT), (1.0, T_REF + DT)],
                      dtype=[("time", np.float64), ("patch.hot_band.temperature", np.float64)])
    return simulate_fmu(fmu_path, stop_time=RAMP, output_interval=1e-3, input=inputs, output=OUT, **kw)


def check_heated(r):
    el = r["body.elongation"]
    n = len(el)
    # The rod lengthens as heat flows in: positive, larger at the end than half-way, and below
    # the uniform-heating bound (every nodal rise lies in [0, DT]).
    assert el[-1] > el[n // 2] > 0.0, (el[n // 2], el[-1])
    assert el.max() < BOUND
    assert r["body.T_max"][-1] > T_REF + 0.9 * DT
    # Momentum: the rod started at rest and the hot band is symmetric about mid-span, so the
    # centre of mass, half-way between the interfaces, stays at x = L / 2: the two ends move
    # apart symmetrically. 2 % of the elongation allows the mesh's and basis' asymmetry.
    mid = 0.5 * (r["marker[1].position[1]"] + r["marker[2].position[1]"])
    assert np.max(np.abs(mid - LENGTH / 2)) < 0.02 * el[-1], np.max(np.abs(mid - LENGTH / 2))
    return el[-1]


def test_me_cvode_heated_band(fmu_path):
    check_heated(heated(fmu_path, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-6))


def test_cs_heated_band_agrees_with_cvode(fmu_path):
    e_cs = check_heated(heated(fmu_path, fmi_type="CoSimulation"))
    e_me = heated(fmu_path, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-6)["body.elongation"][-1]
    # Both integrate the same ODE; the quasi-static response agrees to the integrators'
    # errors (SDIRK2 at 1 ms, CVode at 1e-6) and fmpy's piecewise-constant ME inputs: 2 %.
    assert abs(e_cs - e_me) < 0.02 * e_me, (e_cs, e_me)


def test_me_euler_at_rest_stays_at_rest(fmu_path):
    # Zero loads and T_ref everywhere: the derivatives are exactly zero, so even explicit
    # Euler (one step per output interval) leaves every output at its start value.
    r = simulate_fmu(fmu_path, fmi_type="ModelExchange", solver="Euler", stop_time=0.1, output_interval=0.01,
                     output=OUT + ["marker[2].velocity[2]"])
    assert np.all(r["body.elongation"] == 0.0)
    assert np.all(r["body.midspan_deflection[1]"] == 0.0)
    assert np.all(r["marker[2].velocity[2]"] == 0.0)
    assert np.all(r["marker[1].position[1]"] == r["marker[1].position[1]"][0])
    assert np.allclose(r["body.T_max"], T_REF, rtol=0, atol=1e-9)
