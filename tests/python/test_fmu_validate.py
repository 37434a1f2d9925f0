"""The FMU is valid for fmpy, and its model description says what the model is."""

from fmpy.validation import validate_fmu


def test_validate_fmu_has_no_problems(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_model_description_interfaces_and_states(md):
    assert md.fmiVersion == "2.0"
    assert md.modelExchange.modelIdentifier == "thermoflex"
    assert md.coSimulation.modelIdentifier == "thermoflex"
    assert md.modelExchange.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    # Default rod: R (3) + theta (4) + p_f (14) + Rdot (3) + omega (3) + p_f_dot (14) + z (14:
    # 6 thermal modes and 8 shifted thermal constraint modes).
    assert len(md.derivatives) == 55
    states = [d.variable.derivative.name for d in md.derivatives]
    assert states[:7] == ["R[1]", "R[2]", "R[3]", "theta[1]", "theta[2]", "theta[3]", "theta[4]"]
    assert states[-14:] == [f"z[{i}]" for i in range(1, 15)]
    # Every state has a positive nominal.
    for d in md.derivatives:
        assert float(d.variable.derivative.nominal) > 0


def test_no_direct_feedthrough(md):
    """No output depends on a force/moment input (the prescribed patch temperature enters
    p_T directly, so outputs may depend on it, and say so)."""
    all_inputs = {v.name for v in md.modelVariables if v.causality == "input"}
    # Two markers (force and moment), the hot band's temperature, two ambient temperatures.
    assert len(all_inputs) == 12 + 3
    assert {"patch.hot_band.temperature", "patch.air_left.ambient", "patch.air_right.ambient"} <= all_inputs
    inputs = {n for n in all_inputs if ".force[" in n or ".moment[" in n}
    t_max = next(o for o in md.outputs if o.variable.name == "body.T_max")
    assert "patch.hot_band.temperature" in {d.name for d in t_max.dependencies}
    for o in md.outputs:
        assert o.dependencies is not None
        assert not any(d.name in inputs for d in o.dependencies), o.variable.name


def test_metadata_display_units_and_no_gravity(md):
    """Provenance attributes, display units per unit, and no g for a rod reduced without
    gravity (the default scene has no loads.gravity)."""
    import re

    assert md.author and md.license and md.version
    assert re.fullmatch(r"\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}Z", md.generationDateAndTime)
    display = {u.name: {d.name: (d.factor, d.offset) for d in u.displayUnits} for u in md.unitDefinitions}
    assert display["m"] == {"mm": (1000.0, 0.0)}
    assert display["K"] == {"degC": (1.0, -273.15)}
    by_name = {v.name: v for v in md.modelVariables}
    assert by_name["R[1]"].displayUnit == "mm"
    assert by_name["body.T_max"].displayUnit == "degC"
    assert by_name["omega[1]"].displayUnit == "deg/s"
    assert not any(name.startswith("g[") for name in by_name)
