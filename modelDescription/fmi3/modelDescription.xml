<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="slider_crank_heated" instantiationToken="{8cb2d354-8cfa-dba1-3f70-214b2fc219a2}" description="thermoflex body slider_crank_heated: 14 structural coordinates, 14 thermal states, 2 interfaces, 3 thermal patches, 55 continuous states" author="The thermoflex developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="thermoflex 0.1.0" generationDateAndTime="2026-12-24T05:04:20Z" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="thermoflex" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" providesPerElementDependencies="true"/>
  <CoSimulation modelIdentifier="thermoflex" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" providesPerElementDependencies="true" canHandleVariableCommunicationStepSize="true" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="1/s2"><BaseUnit s="-2"/></Unit>
    <Unit name="m"><BaseUnit m="1"/><DisplayUnit name="mm" factor="1000"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/><DisplayUnit name="deg/s2" factor="57.29577951308232"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="K"><BaseUnit K="1"/><DisplayUnit name="degC" factor="1" offset="-273.15"/></Unit>
    <Unit name="W/m2"><BaseUnit kg="1" s="-3"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: illegal calls, bad arguments, failed evaluations"/>
    <Category name="logCalls" description="Every FMI function call (when debug logging is on)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="222" causality="independent" variability="continuous" unit="s" description="Simulation time"/>
    <Float64 name="R" valueReference="0" description="frame origin R, global axes" causality="local" variability="continuous" initial="calculated" unit="m" displayUnit="mm" nominal="0.1">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="theta" valueReference="3" description="Euler parameter θ" causality="local" variability="continuous" initial="calculated" unit="1" nominal="1">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="p_f" valueReference="7" description="structural coordinate p_f" causality="local" variability="continuous" initial="calculated" unit="1" nominal="2.5836487772574557e-5">
      <Dimension start="14"/>
    </Float64>
    <Float64 name="R_dot" valueReference="21" description="frame velocity Ṙ, global axes" causality="local" variability="continuous" initial="calculated" unit="m/s" nominal="1">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="omega" valueReference="24" description="angular velocity ω̄, body axes" causality="local" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s" nominal="100">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="p_f_dot" valueReference="27" description="structural velocity ṗ_f" causality="local" variability="continuous" initial="calculated" unit="1/s" nominal="0.048728469388570096">
      <Dimension start="14"/>
    </Float64>
    <Float64 name="z" valueReference="41" description="thermal state z" causality="local" variability="continuous" initial="calculated" unit="1" nominal="7.0981447392933825">
      <Dimension start="14"/>
    </Float64>
    <Float64 name="der(R)" valueReference="55" description="derivative of frame origin R, global axes" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="der(theta)" valueReference="58" description="derivative of Euler parameter θ" causality="local" variability="continuous" initial="calculated" unit="1/s" derivative="3">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="der(p_f)" valueReference="62" description="derivative of structural coordinate p_f" causality="local" variability="continuous" initial="calculated" unit="1/s" derivative="7">
      <Dimension start="14"/>
    </Float64>
    <Float64 name="der(R_dot)" valueReference="76" description="derivative of frame velocity Ṙ, global axes" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="21">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="der(omega)" valueReference="79" description="derivative of angular velocity ω̄, body axes" causality="local" variability="continuous" initial="calculated" unit="rad/s2" displayUnit="deg/s2" derivative="24">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="der(p_f_dot)" valueReference="82" description="derivative of structural velocity ṗ_f" causality="local" variability="continuous" initial="calculated" unit="1/s2" derivative="27">
      <Dimension start="14"/>
    </Float64>
    <Float64 name="der(z)" valueReference="96" description="derivative of thermal state z" causality="local" variability="continuous" initial="calculated" unit="1/s" derivative="41">
      <Dimension start="14"/>
    </Float64>
    <Float64 name="R0" valueReference="110" description="initial frame origin R, global axes" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="theta0" valueReference="113" description="initial Euler parameter θ" causality="parameter" variability="fixed" initial="exact" unit="1" start="1 0 0 0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="p_f0" valueReference="117" description="initial structural coordinate p_f" causality="parameter" variability="fixed" initial="exact" unit="1" start="0 0 0 0 0 0 0 0 0 0 0 0 0 0">
      <Dimension start="14"/>
    </Float64>
    <Float64 name="R_dot0" valueReference="131" description="initial frame velocity Ṙ, global axes" causality="parameter" variability="fixed" initial="exact" unit="m/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="omega0" valueReference="134" description="initial angular velocity ω̄, body axes" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="p_f_dot0" valueReference="137" description="initial structural velocity ṗ_f" causality="parameter" variability="fixed" initial="exact" unit="1/s" start="0 0 0 0 0 0 0 0 0 0 0 0 0 0">
      <Dimension start="14"/>
    </Float64>
    <Float64 name="z0" valueReference="151" description="initial thermal state z" causality="parameter" variability="fixed" initial="exact" unit="1" start="0 0 0 0 0 0 0 0 0 0 0 0 0 0">
      <Dimension start="14"/>
    </Float64>
    <Float64 name="solver.step" valueReference="165" description="Co-Simulation: internal step of the implicit integrator (SDIRK2), s" causality="parameter" variability="fixed" initial="exact" unit="s" start="0.001"/>
    <Float64 name="marker[1].force" valueReference="166" description="force on marker 1, global axes" causality="input" variability="continuous" unit="N" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="marker[1].moment" valueReference="169" description="moment on marker 1, global axes" causality="input" variability="continuous" unit="N.m" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="marker[2].force" valueReference="172" description="force on marker 2, global axes" causality="input" variability="continuous" unit="N" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="marker[2].moment" valueReference="175" description="moment on marker 2, global axes" causality="input" variability="continuous" unit="N.m" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="patch.hot_band.temperature" valueReference="178" description="prescribed temperature of patch `hot_band` (absolute)" causality="input" variability="continuous" unit="K" displayUnit="degC" start="293.15"/>
    <Float64 name="patch.air_left.ambient" valueReference="179" description="ambient temperature of the convection on patch `air_left` (absolute)" causality="input" variability="continuous" unit="K" displayUnit="degC" start="293.15"/>
    <Float64 name="patch.air_right.ambient" valueReference="180" description="ambient temperature of the convection on patch `air_right` (absolute)" causality="input" variability="continuous" unit="K" displayUnit="degC" start="293.15"/>
    <Float64 name="marker[1].position" valueReference="181" description="position of marker 1, global axes" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="marker[1].velocity" valueReference="184" description="velocity of marker 1, global axes" causality="output" variability="continuous" initial="calculated" unit="m/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="marker[1].rotation" valueReference="187" description="rotation matrix marker 1 → global" causality="output" variability="continuous" initial="calculated" unit="1">
      <Dimension start="3"/>
      <Dimension start="3"/>
    </Float64>
    <Float64 name="marker[1].angular_velocity" valueReference="196" description="angular velocity of marker 1, global axes" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="marker[2].position" valueReference="199" description="position of marker 2, global axes" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="marker[2].velocity" valueReference="202" description="velocity of marker 2, global axes" causality="output" variability="continuous" initial="calculated" unit="m/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="marker[2].rotation" valueReference="205" description="rotation matrix marker 2 → global" causality="output" variability="continuous" initial="calculated" unit="1">
      <Dimension start="3"/>
      <Dimension start="3"/>
    </Float64>
    <Float64 name="marker[2].angular_velocity" valueReference="214" description="angular velocity of marker 2, global axes" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="body.midspan_deflection" valueReference="217" description="mid-span deflection relative to the chord of the first two interfaces, body" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="body.elongation" valueReference="219" description="change of the distance between the first two interfaces" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm"/>
    <Float64 name="body.T_max" valueReference="220" description="maximum nodal temperature" causality="output" variability="continuous" initial="calculated" unit="K" displayUnit="degC"/>
    <Float64 name="body.T_mean" valueReference="221" description="heat-capacity-weighted mean temperature" causality="output" variability="continuous" initial="calculated" unit="K" displayUnit="degC"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="181" dependencies="0 3 7 41 178"/>
    <Output valueReference="184" dependencies="0 3 7 21 24 27 41 178"/>
    <Output valueReference="187" dependencies="0 3 7 41 178"/>
    <Output valueReference="196" dependencies="0 3 7 21 24 27 41 178"/>
    <Output valueReference="199" dependencies="0 3 7 41 178"/>
    <Output valueReference="202" dependencies="0 3 7 21 24 27 41 178"/>
    <Output valueReference="205" dependencies="0 3 7 41 178"/>
    <Output valueReference="214" dependencies="0 3 7 21 24 27 41 178"/>
    <Output valueReference="217" dependencies="7 41 178"/>
    <Output valueReference="219" dependencies="7 41 178"/>
    <Output valueReference="220" dependencies="41 178"/>
    <Output valueReference="221" dependencies="41 178"/>
    <ContinuousStateDerivative valueReference="55" dependencies="21"/>
    <ContinuousStateDerivative valueReference="58" dependencies="3 24"/>
    <ContinuousStateDerivative valueReference="62" dependencies="27"/>
    <ContinuousStateDerivative valueReference="76" dependencies="0 3 7 21 24 27 41 166 169 172 175 178 179 180"/>
    <ContinuousStateDerivative valueReference="79" dependencies="0 3 7 21 24 27 41 166 169 172 175 178 179 180"/>
    <ContinuousStateDerivative valueReference="82" dependencies="0 3 7 21 24 27 41 166 169 172 175 178 179 180"/>
    <ContinuousStateDerivative valueReference="96" dependencies="41 178 179 180"/>
    <InitialUnknown valueReference="0" dependencies="110"/>
    <InitialUnknown valueReference="3" dependencies="113"/>
    <InitialUnknown valueReference="7" dependencies="117"/>
    <InitialUnknown valueReference="21" dependencies="131"/>
    <InitialUnknown valueReference="24" dependencies="134"/>
    <InitialUnknown valueReference="27" dependencies="137"/>
    <InitialUnknown valueReference="41" dependencies="151"/>
    <InitialUnknown valueReference="55" dependencies="131"/>
    <InitialUnknown valueReference="58" dependencies="113 134"/>
    <InitialUnknown valueReference="62" dependencies="137"/>
    <InitialUnknown valueReference="76" dependencies="110 113 117 131 134 137 151 166 169 172 175 178 179 180"/>
    <InitialUnknown valueReference="79" dependencies="110 113 117 131 134 137 151 166 169 172 175 178 179 180"/>
    <InitialUnknown valueReference="82" dependencies="110 113 117 131 134 137 151 166 169 172 175 178 179 180"/>
    <InitialUnknown valueReference="96" dependencies="151 178 179 180"/>
    <InitialUnknown valueReference="181" dependencies="110 113 117 151 178"/>
    <InitialUnknown valueReference="184" dependencies="110 113 117 131 134 137 151 178"/>
    <InitialUnknown valueReference="187" dependencies="110 113 117 151 178"/>
    <InitialUnknown valueReference="196" dependencies="110 113 117 131 134 137 151 178"/>
    <InitialUnknown valueReference="199" dependencies="110 113 117 151 178"/>
    <InitialUnknown valueReference="202" dependencies="110 113 117 131 134 137 151 178"/>
    <InitialUnknown valueReference="205" dependencies="110 113 117 151 178"/>
    <InitialUnknown valueReference="214" dependencies="110 113 117 131 134 137 151 178"/>
    <InitialUnknown valueReference="217" dependencies="117 151 178"/>
    <InitialUnknown valueReference="219" dependencies="117 151 178"/>
    <InitialUnknown valueReference="220" dependencies="151 178"/>
    <InitialUnknown valueReference="221" dependencies="151 178"/>
  </ModelStructure>
</fmiModelDescription>
