"""The FMU is valid for fmpy, and its model description says what the model is."""

from fmpy.validation import validate_fmu


def test_validate_fmu_has_no_problems(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_model_description_interfaces_and_states(md):
    assert md.fmiVersion == "2.0"
    assert md.modelExchange.modelIdentifier == "thermoflex"
    assert md.coSimulation.modelIdentifier == "thermoflex"
    assert md.modelExchange.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    # Rigid test body: R (3) + theta (4) + Rdot (3) + omega (3) = 13 states.
    assert len(md.derivatives) == 13
    states = [d.variable.derivative.name for d in md.derivatives]
    assert states[:7] == ["R[1]", "R[2]", "R[3]", "theta[1]", "theta[2]", "theta[3]", "theta[4]"]
    # Every state has a positive nominal.
    for d in md.derivatives:
        assert float(d.variable.derivative.nominal) > 0


def test_no_direct_feedthrough(md):
    """Outputs depend on states only, never on the force/moment inputs."""
    inputs = {v.name for v in md.modelVariables if v.causality == "input"}
    assert len(inputs) == 12  # two markers, force and moment
    for o in md.outputs:
        assert o.dependencies is not None
        assert not any(d.name in inputs for d in o.dependencies), o.variable.name
