"""Misuse through fmpy's FMU2Model/FMU2Slave and raw ctypes: errors with a message naming the
function and the state, never a crash; the instance recovers through fmi2Reset."""

import math
from ctypes import POINTER, addressof, byref, c_double, c_int, c_size_t, c_uint, c_void_p

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2Error, fmi2OK

from fmu_host import initialize, open_fmu


def fail():
    """Turn a raw ctypes error status into the exception fmpy's wrappers raise."""
    raise FMICallException("raw call", fmi2Error)


def raw(fmu, name, argtypes, restype=c_int):
    f = getattr(fmu.dll, name)
    f.argtypes = argtypes
    f.restype = restype
    return f


def test_get_before_initialization_then_reset(md, unzipped, vr):
    fmu, cb = open_fmu(md, unzipped, "ME")
    fmu.instantiate(callbacks=cb.struct)
    with pytest.raises(FMICallException):
        fmu.getReal([vr["R[1]"]])
    assert "fmi2GetReal" in cb.last() and "Instantiated" in cb.last()
    # Now in the error state: only reset/free/get/setFMUstate are allowed.
    with pytest.raises(FMICallException):
        fmu.enterInitializationMode()
    assert "state Error" in cb.last()
    fmu.reset()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    assert fmu.getReal([vr["theta[1]"]]) == [1.0]
    fmu.terminate()
    fmu.freeInstance()


@pytest.mark.parametrize(
    "action, expected",
    [
        (lambda f, vr: f.getReal([99999]), "unknown value reference 99999"),
        (lambda f, vr: f.setReal([vr["marker[1].force[1]"]], [math.nan]), "not a finite number"),
        (lambda f, vr: f.setReal([vr["marker[1].force[1]"]], [math.inf]), "not a finite number"),
        (lambda f, vr: f.setReal([vr["R[1]"]], [1.0]), "not settable"),
        (lambda f, vr: f.setReal([vr["der(R[1])"]], [1.0]), "not settable"),
        (lambda f, vr: f.setReal([vr["solver.step"]], [1e-4]), "fixed parameter"),
        (lambda f, vr: f.getInteger([0]), "no Integer variables"),
        (lambda f, vr: f.setString([0], ["x"]), "no String variables"),
        (lambda f, vr: f.enterInitializationMode(), "illegal call sequence"),
        (lambda f, vr: raw(f, "fmi2GetRealStatus", [c_void_p, c_int, POINTER(c_double)])(f.component, 2, byref(c_double())) and fail(),
         "Co-Simulation function"),
    ],
)
def test_bad_calls_after_initialization(md, unzipped, vr, action, expected):
    fmu, cb = open_fmu(md, unzipped, "ME")
    initialize(fmu, cb)
    with pytest.raises(FMICallException):
        action(fmu, vr)
    assert expected in cb.last(), cb.messages
    fmu.freeInstance()


def test_raw_ctypes_misuse(md, unzipped, vr):
    fmu, cb = open_fmu(md, unzipped, "ME")
    initialize(fmu, cb)
    get_real = raw(fmu, "fmi2GetReal", [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double)])
    # Null arrays with a nonzero count.
    assert get_real(fmu.component, None, 1, None) == fmi2Error
    assert "null pointer" in cb.last()
    # A null instance, and freeing a null instance, are harmless.
    assert get_real(None, None, 0, None) == fmi2Error
    raw(fmu, "fmi2FreeInstance", [c_void_p], None)(None)
    # Co-Simulation call on a Model Exchange instance.
    fmu.reset()
    do_step = raw(fmu, "fmi2DoStep", [c_void_p, c_double, c_double, c_int])
    assert do_step(fmu.component, 0.0, 0.1, 1) == fmi2Error
    assert "Co-Simulation function" in cb.last()
    # Wrong number of states.
    fmu.reset()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.enterContinuousTimeMode()
    set_x = raw(fmu, "fmi2SetContinuousStates", [c_void_p, POINTER(c_double), c_size_t])
    x = (c_double * 5)()
    assert set_x(fmu.component, x, 5) == fmi2Error
    assert "nx = 5" in cb.last()
    fmu.freeInstance()


def test_wrong_guid_is_refused(md, unzipped):
    from fmpy.fmi2 import FMU2Model

    fmu = FMU2Model(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=unzipped,
                    modelIdentifier="thermoflex", instanceName="bad")
    from fmu_host import RecordingCallbacks

    cb = RecordingCallbacks()
    with pytest.raises(Exception, match="Failed to instantiate"):
        fmu.instantiate(callbacks=cb.struct)
    assert "does not match" in cb.last()


def test_fmu_state_double_free_and_roundtrip(md, unzipped, vr):
    fmu, cb = open_fmu(md, unzipped, "CS")
    initialize(fmu, cb, {"R_dot0[2]": 0.5}, vr)
    out = [vr["marker[2].position[2]"], vr["marker[2].position[3]"]]
    fmu.setReal([vr["marker[1].moment[1]"]], [0.02])
    for k in range(10):
        fmu.doStep(k * 0.01, 0.01)
    state = fmu.getFMUstate()
    blob = fmu.serializeFMUstate(state)
    for k in range(10, 20):
        fmu.doStep(k * 0.01, 0.01)
    ref = fmu.getReal(out)
    # Back to t = 0.1 from the deserialized copy: the same steps give identical numbers.
    copy = fmu.deSerializeFMUstate(blob)
    fmu.setFMUstate(copy)
    assert fmu.getRealStatus(2) == pytest.approx(0.1)
    for k in range(10, 20):
        fmu.doStep(k * 0.01, 0.01)
    assert fmu.getReal(out) == ref
    # Freeing twice: the first free sets the pointer to NULL, the second is a no-op.
    fmu.freeFMUstate(state)
    fmu.freeFMUstate(state)
    fmu.freeFMUstate(copy)
    # Setting a freed (NULL) state is an error, not a crash.
    with pytest.raises(FMICallException):
        fmu.setFMUstate(state)
    assert "FMUstate is null" in cb.last()
    # A corrupted serialized state is refused.
    fmu.reset()
    with pytest.raises(FMICallException):
        fmu.deSerializeFMUstate(b"garbage" * 10)
    assert "not a thermoflex state" in cb.last() or "bad machine state" in cb.last()
    fmu.freeInstance()


def test_directional_derivative(md, unzipped, vr):
    fmu, cb = open_fmu(md, unzipped, "ME")
    initialize(fmu, cb)
    fmu.enterContinuousTimeMode()
    # d(der(R_dot[3]))/d(force[3]) against a central difference of getDerivatives (the
    # derivatives are linear in the force: agreement to 1e-6 relative, round-off).
    d = fmu.getDirectionalDerivative([vr["der(R_dot[3])"]], [vr["marker[1].force[3]"]], [1.0])
    from fmpy.fmi2 import fmi2Real

    n = len(md.derivatives)
    k = [i for i, v in enumerate(md.derivatives) if v.variable.name == "der(R_dot[3])"][0]
    f = vr["marker[1].force[3]"]

    def der_k():
        dx = (fmi2Real * n)()
        fmu.getDerivatives(dx, n)
        return dx[k]

    fmu.setReal([f], [1.0])
    plus = der_k()
    fmu.setReal([f], [-1.0])
    minus = der_k()
    fmu.setReal([f], [0.0])
    assert d[0] == pytest.approx((plus - minus) / 2.0, rel=1e-6)
    assert d[0] > 0
    # No direct feedthrough: outputs do not move with the inputs.
    outs = [v.valueReference for v in md.modelVariables if v.causality == "output"]
    ins = [v.valueReference for v in md.modelVariables if v.causality == "input" and (".force[" in v.name or ".moment[" in v.name)]
    for i in ins:
        assert all(x == 0.0 for x in fmu.getDirectionalDerivative(outs, [i], [1.0]))
    fmu.freeInstance()


def test_freed_and_foreign_handles_are_refused(md, unzipped, vr):
    """A freed instance (freed twice) and a foreign pointer get fmi2Error and are not
    touched; the library decides from its registry of live instances, not the memory."""
    fmu, cb = open_fmu(md, unzipped, "ME")
    initialize(fmu, cb)
    handle = fmu.component
    get_real = raw(fmu, "fmi2GetReal", [c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double)])
    free_instance = raw(fmu, "fmi2FreeInstance", [c_void_p], None)
    ref, value = c_uint(vr["R[1]"]), c_double(-1.0)
    assert get_real(handle, byref(ref), 1, byref(value)) == fmi2OK and value.value == 0.0
    free_instance(handle)
    free_instance(handle)
    value.value = -1.0
    assert get_real(handle, byref(ref), 1, byref(value)) == fmi2Error and value.value == -1.0
    foreign = c_int(42)
    assert get_real(addressof(foreign), byref(ref), 1, byref(value)) == fmi2Error
    free_instance(addressof(foreign))
    assert foreign.value == 42
    fmu.freeInstance()  # fmpy frees the handle a third time, then unloads the library


@pytest.mark.parametrize(
    "name, value, expected",
    [
        ("solver.step", -1e-3, "must be positive"),
        ("solver.step", 0.0, "must be positive"),
        ("R0[1]", math.nan, "not a finite number"),
        ("marker[1].force[2]", -math.inf, "not a finite number"),
    ],
)
def test_out_of_range_values_are_refused_before_initialization(md, unzipped, vr, name, value, expected):
    fmu, cb = open_fmu(md, unzipped, "CS")
    fmu.instantiate(callbacks=cb.struct)
    with pytest.raises(FMICallException):
        fmu.setReal([vr[name]], [value])
    assert "fmi2SetReal" in cb.last() and expected in cb.last(), cb.messages
    fmu.freeInstance()


def test_zero_orientation_is_refused_at_initialization(md, unzipped, vr):
    fmu, cb = open_fmu(md, unzipped, "ME")
    fmu.instantiate(callbacks=cb.struct)
    fmu.setupExperiment(startTime=0.0)
    fmu.setReal([vr[f"theta0[{i}]"] for i in (1, 2, 3, 4)], [0.0] * 4)
    with pytest.raises(FMICallException):
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
    assert "theta0" in cb.last(), cb.messages
    fmu.freeInstance()


def test_co_simulation_calls_in_the_wrong_state(md, unzipped, vr):
    fmu, cb = open_fmu(md, unzipped, "CS")
    assert isinstance(fmu, FMU2Slave)
    fmu.instantiate(callbacks=cb.struct)
    with pytest.raises(FMICallException):
        fmu.doStep(0.0, 0.01)
    assert "fmi2DoStep" in cb.last() and "Instantiated" in cb.last()
    fmu.reset()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.doStep(0.0, 0.01)
    fmu.terminate()
    with pytest.raises(FMICallException):
        fmu.doStep(0.01, 0.01)
    assert "fmi2DoStep" in cb.last() and "Terminated" in cb.last()
    fmu.freeInstance()
