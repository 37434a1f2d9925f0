"""The FMI 3.0 FMU of the default rod: fmpy validates it; its arrays are what the FMI 2 FMU
has as scalars; fmpy runs it as Model Exchange (CVode, Euler) and Co-Simulation with the
same answers as the FMI 2 FMU of the same body (one library, one model core); and the FMI 3
specific calls (arrays with nValues, time, FMU state, directional and adjoint derivatives,
variable dependencies) work or fail with an error."""

import math
from ctypes import byref, c_int, c_size_t, c_uint32

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Model, FMU3Slave
from fmpy.validation import validate_fmu

from conftest import T_REF
from test_fmu_simulate import DT, OUT, RAMP, check_heated, heated

N_F, N_Z = 14, 14  # the default rod's structural coordinates and thermal states (6 modes, 8 shifted constraint modes)


@pytest.fixture(scope="session")
def md3(fmu3_path):
    return read_model_description(fmu3_path)


@pytest.fixture(scope="session")
def var3(md3):
    return {v.name: v for v in md3.modelVariables}


@pytest.fixture(scope="session")
def unzipped3(fmu3_path, tmp_path_factory):
    return extract(fmu3_path, unzipdir=str(tmp_path_factory.mktemp("unzipped3")))


def test_validate_fmi3_fmu_has_no_problems(fmu3_path):
    assert validate_fmu(fmu3_path) == []


def test_arrays_match_the_fmi2_scalars(md3, var3, md):
    assert md3.fmiVersion == "3.0"
    assert md3.modelExchange.modelIdentifier == md3.coSimulation.modelIdentifier == "thermoflex"
    assert md3.numberOfContinuousStates == len(md.derivatives) == 7 + 6 + 2 * N_F + N_Z
    shapes = {n: tuple(v.shape) if v.shape else () for n, v in var3.items()}
    assert shapes["R"] == (3,) and shapes["theta"] == (4,)
    assert shapes["p_f"] == shapes["p_f_dot"] == shapes["der(p_f)"] == (N_F,)
    assert shapes["z"] == (N_Z,)
    assert shapes["marker[1].rotation"] == (3, 3)
    assert shapes["marker[2].force"] == (3,) and shapes["body.midspan_deflection"] == (2,)
    assert shapes["body.T_max"] == ()
    assert [v.name for v in md3.modelVariables if v.causality == "independent"] == ["time"]
    # Every FMI 2 scalar is one element of an FMI 3 variable: same number of values.
    n3 = sum(int(np.prod(s)) if s else 1 for n, s in shapes.items() if n != "time")
    assert n3 == len(md.modelVariables)
    # The array start values are the FMI 2 scalars' start values, in order.
    start2 = [float(v.start) for v in md.modelVariables if v.name.startswith("p_f0[")]
    start3 = [float(s) for s in var3["p_f0"].start.split()]
    assert start3 == start2


def test_no_direct_feedthrough_fmi3(md3):
    loads = {v.name for v in md3.modelVariables if v.causality == "input" and (".force" in v.name or ".moment" in v.name)}
    assert len(loads) == 4
    for o in md3.outputs:
        assert not any(d.name in loads for d in o.dependencies), o.variable.name
    t_max = next(o for o in md3.outputs if o.variable.name == "body.T_max")
    assert "patch.hot_band.temperature" in {d.name for d in t_max.dependencies}


def as_fmi2_names(r):
    """An FMI 3 result with array columns, as the FMI 2 scalar columns of OUT."""
    out = {}
    for name in OUT:
        if name in r.dtype.names:
            out[name] = r[name]
        else:
            base, idx = name[:-3], int(name[-2]) - 1  # "x[i]" -> "x", i - 1
            out[name] = r[base][:, idx]
    return out


def heated3(fmu3_path, **kw):
    outputs = ["body.elongation", "body.T_max", "body.T_mean", "marker[1].position", "marker[2].position",
               "body.midspan_deflection"]
    signal = np.array([(0.0, T_REF), (RAMP, T_REF + DT), (1.0, T_REF + DT)],
                      dtype=[("time", np.float64), ("patch.hot_band.temperature", np.float64)])
    r = simulate_fmu(fmu3_path, stop_time=RAMP, output_interval=1e-3, input=signal, output=outputs, **kw)
    return as_fmi2_names(r)


@pytest.mark.parametrize("kw", [
    dict(fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-6),
    dict(fmi_type="CoSimulation"),
], ids=["me-cvode", "cs"])
def test_fmi3_heated_band_equals_fmi2(fmu_path, fmu3_path, kw):
    r3 = heated3(fmu3_path, **kw)
    r2 = heated(fmu_path, **kw)
    check_heated(r3)
    # Same body, same model core, same integrator and the same sequence of calls: the two
    # versions agree to rounding (1e-9 of each quantity's range).
    for name in OUT:
        a, b = np.asarray(r3[name]), np.asarray(r2[name])
        scale = max(np.ptp(b), 1e-300)
        assert np.max(np.abs(a - b)) <= 1e-9 * scale + 1e-15, name


def test_fmi3_me_euler_at_rest_stays_at_rest(fmu3_path):
    r = simulate_fmu(fmu3_path, fmi_type="ModelExchange", solver="Euler", stop_time=0.1, output_interval=0.01,
                     output=["body.elongation", "marker[2].velocity", "body.T_max"])
    assert np.all(r["body.elongation"] == 0.0)
    assert np.all(r["marker[2].velocity"] == 0.0)
    assert np.allclose(r["body.T_max"], T_REF, rtol=0, atol=1e-9)


def open_me(md3, unzipped3, name="me3"):
    fmu = FMU3Model(guid=md3.guid, unzipDirectory=unzipped3, modelIdentifier="thermoflex", instanceName=name)
    messages = []
    fmu.instantiate(logMessage=lambda env, status, cat, msg: messages.append(msg.decode()))
    return fmu, messages


def test_fmi3_arrays_time_and_errors(md3, var3, unzipped3):
    fmu, messages = open_me(md3, unzipped3)
    vr = lambda n: var3[n].valueReference
    # Starting the rod spinning through the omega0 array.
    fmu.setFloat64([vr("omega0")], [0.0, 0.0, 50.0])
    fmu.enterInitializationMode(startTime=0.25)
    fmu.exitInitializationMode()
    assert fmu.getFloat64([vr("omega")], 3) == [0.0, 0.0, 50.0]
    assert fmu.getFloat64([vr("time")]) == [0.25]
    rot = fmu.getFloat64([vr("marker[1].rotation")], 9)
    assert np.allclose(np.reshape(rot, (3, 3)) @ np.reshape(rot, (3, 3)).T, np.eye(3), atol=1e-12)
    # Two arrays in one call: values concatenated (theta, unit Euler parameters, after R).
    both = fmu.getFloat64([vr("R"), vr("theta")], 7)
    assert both[:3] == fmu.getFloat64([vr("R")], 3)
    assert math.isclose(sum(x * x for x in both[3:]), 1.0, rel_tol=1e-12)

    def fails(call, text):
        """The call fails with a message containing `text`; then back to a fresh instance."""
        with pytest.raises(FMICallException):
            call()
        assert text in messages[-1], messages[-1]
        fmu.reset()
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()

    # nValues must count every element; a NaN input; a value reference in the middle of an
    # array; time is set by fmi3SetTime only.
    fails(lambda: fmu.getFloat64([vr("R")], 2), "nValues = 2")
    fails(lambda: fmu.setFloat64([vr("marker[2].force")], [0.0, float("nan"), 0.0]), "not a finite number")
    fails(lambda: fmu.getFloat64([vr("p_f") + 1]), "unknown value reference")
    fails(lambda: fmu.setFloat64([vr("time")], [1.0]), "fmi3SetTime")
    # A parameter after initialization, a computed variable.
    fails(lambda: fmu.setFloat64([vr("omega0")], [0.0, 0.0, 1.0]), "settable only before initialization")
    fails(lambda: fmu.setFloat64([vr("body.T_max")], [300.0]), "not settable")
    # A Co-Simulation function on a Model Exchange instance.
    with pytest.raises(FMICallException):
        fmu.fmi3EnterStepMode(fmu.component)
    assert "Co-Simulation function" in messages[-1]
    fmu.freeInstance()


def test_fmi3_fmu_state_roundtrip_and_derivatives(md3, var3, unzipped3):
    fmu, messages = open_me(md3, unzipped3)
    vr = lambda n: var3[n].valueReference
    nx = md3.numberOfContinuousStates
    fmu.setFloat64([vr("omega0")], [3.0, -2.0, 40.0])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.updateDiscreteStates()
    fmu.enterContinuousTimeMode()
    fmu.setFloat64([vr("marker[2].force")], [10.0, -5.0, 2.0])
    assert fmu.getNumberOfContinuousStates() == nx
    state = fmu.getFMUState()
    blob = fmu.serializeFMUState(state)
    # Change the state, then restore it from the deserialized copy.
    fmu.setFloat64([vr("marker[2].force")], [0.0, 0.0, 0.0])
    fmu.setTime(0.5)
    restored = fmu.deserializeFMUState(blob)
    fmu.setFMUState(restored)
    assert fmu.getFloat64([vr("marker[2].force")], 3) == [10.0, -5.0, 2.0]
    fmu.freeFMUState(state)
    fmu.freeFMUState(restored)

    # Directional derivative d der(omega) / d force (one array each), checked against a
    # central difference of the derivatives themselves.
    seed = [1.0, 0.5, -0.25]
    dd = fmu.getDirectionalDerivative([vr("der(omega)")], [vr("marker[2].force")], seed, 3)
    f0 = np.array([10.0, -5.0, 2.0])
    eps = 1e-3
    fmu.setFloat64([vr("marker[2].force")], list(f0 + eps * np.array(seed)))
    plus = np.array(fmu.getFloat64([vr("der(omega)")], 3))
    fmu.setFloat64([vr("marker[2].force")], list(f0 - eps * np.array(seed)))
    minus = np.array(fmu.getFloat64([vr("der(omega)")], 3))
    fmu.setFloat64([vr("marker[2].force")], list(f0))
    fd = (plus - minus) / (2 * eps)
    # Linear in the force: the central difference is exact up to rounding.
    assert np.allclose(dd, fd, rtol=1e-6, atol=1e-9 * np.max(np.abs(fd))), (dd, fd)
    # Adjoint: v^T J e_j equals the directional derivative with seed e_j, weighted by v.
    v = [0.3, -1.0, 2.0]
    adj = fmu.getAdjointDerivative([vr("der(omega)")], [vr("marker[2].force")], v, 3)
    for j in range(3):
        e = [0.0, 0.0, 0.0]
        e[j] = 1.0
        col = fmu.getDirectionalDerivative([vr("der(omega)")], [vr("marker[2].force")], e, 3)
        assert adj[j] == pytest.approx(float(np.dot(v, col)), rel=1e-12, abs=1e-12)

    # Per-element variable dependencies agree with the model description's (array level).
    # (Called through the raw function: fmpy 0.3.32's getNumberOfVariableDependencies passes
    # the c_size_t type instead of an instance.)
    n = c_size_t()
    fmu.fmi3GetNumberOfVariableDependencies(fmu.component, vr("body.T_max"), byref(n))
    assert n.value > 0
    out = next(o for o in md3.outputs if o.variable.name == "body.T_max")
    declared = {d.valueReference for d in out.dependencies}
    k = n.value
    own, ind, ind_el, kinds = (c_size_t * k)(), (c_uint32 * k)(), (c_size_t * k)(), (c_int * k)()
    fmu.fmi3GetVariableDependencies(fmu.component, vr("body.T_max"), own, ind, ind_el, kinds, k)
    assert set(ind) == declared - {vr("time")}
    assert all(i == 0 for i in own)  # a scalar dependent
    assert all(kd == 5 for kd in kinds)  # fmi3Dependent
    fmu.terminate()
    fmu.freeInstance()


def test_fmi3_co_simulation_do_step(md3, var3, unzipped3, fmu_path, unzipped):
    """fmi3DoStep lands on the communication point and reports it; results equal FMI 2's
    fmi2DoStep for the same inputs."""
    from fmpy.fmi2 import FMU2Slave
    md2 = read_model_description(fmu_path)
    vr2 = {v.name: v.valueReference for v in md2.modelVariables}
    s3 = FMU3Slave(guid=md3.guid, unzipDirectory=unzipped3, modelIdentifier="thermoflex", instanceName="cs3")
    s3.instantiate()
    s3.enterInitializationMode()
    s3.exitInitializationMode()
    s2 = FMU2Slave(guid=md2.guid, unzipDirectory=unzipped, modelIdentifier="thermoflex", instanceName="cs2")
    s2.instantiate()
    s2.setupExperiment(startTime=0.0)
    s2.enterInitializationMode()
    s2.exitInitializationMode()
    t, h = 0.0, 2e-3
    for _ in range(5):
        s3.setFloat64([var3["patch.hot_band.temperature"].valueReference], [T_REF + 300.0])
        s2.setReal([vr2["patch.hot_band.temperature"]], [T_REF + 300.0])
        ret = s3.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        s2.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
        assert ret[-1] == pytest.approx(t, abs=1e-15)  # lastSuccessfulTime
    e3 = s3.getFloat64([var3["body.elongation"].valueReference])[0]
    e2 = s2.getReal([vr2["body.elongation"]])[0]
    assert e3 > 0 and e3 == e2
    for s in (s3, s2):
        s.terminate()
        s.freeInstance()
