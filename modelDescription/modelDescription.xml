<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="slider_crank_heated" guid="{8cb2d354-8cfa-dba1-3f70-214b2fc219a2}" description="thermoflex body slider_crank_heated: 14 structural coordinates, 14 thermal states, 2 interfaces, 3 thermal patches, 55 continuous states" author="The thermoflex developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="thermoflex 0.1.0" generationDateAndTime="2026-12-24T05:04:01Z" variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="thermoflex" completedIntegratorStepNotNeeded="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true" canNotUseMemoryManagementFunctions="true"/>
  <CoSimulation modelIdentifier="thermoflex" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true" canNotUseMemoryManagementFunctions="true"/>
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
    <!-- index 1 -->
    <ScalarVariable name="R[1]" valueReference="0" description="frame origin R, global axis 1" causality="local" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm" nominal="0.1"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="R[2]" valueReference="1" description="frame origin R, global axis 2" causality="local" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm" nominal="0.1"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="R[3]" valueReference="2" description="frame origin R, global axis 3" causality="local" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm" nominal="0.1"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="theta[1]" valueReference="3" description="Euler parameter θ_0 (θ_0 scalar), body → global" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="1"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="theta[2]" valueReference="4" description="Euler parameter θ_1 (θ_0 scalar), body → global" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="1"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="theta[3]" valueReference="5" description="Euler parameter θ_2 (θ_0 scalar), body → global" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="1"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="theta[4]" valueReference="6" description="Euler parameter θ_3 (θ_0 scalar), body → global" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="1"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="p_f[1]" valueReference="7" description="structural coordinate p_f,1" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="2.5836487772574574e-5"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="p_f[2]" valueReference="8" description="structural coordinate p_f,2" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="2.5836487772574574e-5"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="p_f[3]" valueReference="9" description="structural coordinate p_f,3" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="2.583648777257457e-5"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="p_f[4]" valueReference="10" description="structural coordinate p_f,4" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="2.5836487772574557e-5"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="p_f[5]" valueReference="11" description="structural coordinate p_f,5" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="2.5836487772574564e-5"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="p_f[6]" valueReference="12" description="structural coordinate p_f,6" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="2.5836487772574557e-5"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="p_f[7]" valueReference="13" description="structural coordinate p_f,7" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="2.583648777257458e-5"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="p_f[8]" valueReference="14" description="structural coordinate p_f,8" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="2.5836487772574564e-5"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="p_f[9]" valueReference="15" description="structural coordinate p_f,9" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="0.0034048845040244454"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="p_f[10]" valueReference="16" description="structural coordinate p_f,10" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="0.003404884501633321"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="p_f[11]" valueReference="17" description="structural coordinate p_f,11" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="0.00017309744234329092"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="p_f[12]" valueReference="18" description="structural coordinate p_f,12" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="0.08165166596950503"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="p_f[13]" valueReference="19" description="structural coordinate p_f,13" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="0.003404884503654506"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="p_f[14]" valueReference="20" description="structural coordinate p_f,14" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="0.003404884503368705"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="R_dot[1]" valueReference="21" description="frame velocity Ṙ, global axis 1" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" nominal="1"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="R_dot[2]" valueReference="22" description="frame velocity Ṙ, global axis 2" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" nominal="1"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="R_dot[3]" valueReference="23" description="frame velocity Ṙ, global axis 3" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" nominal="1"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="omega[1]" valueReference="24" description="angular velocity ω̄, body axis 1" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s" nominal="100"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="omega[2]" valueReference="25" description="angular velocity ω̄, body axis 2" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s" nominal="100"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="omega[3]" valueReference="26" description="angular velocity ω̄, body axis 3" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s" nominal="100"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="p_f_dot[1]" valueReference="27" description="structural velocity ṗ_f,1" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" nominal="0.04872846942448257"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="p_f_dot[2]" valueReference="28" description="structural velocity ṗ_f,2" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" nominal="0.048728469388570096"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="p_f_dot[3]" valueReference="29" description="structural velocity ṗ_f,3" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" nominal="0.13402423894874235"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="p_f_dot[4]" valueReference="30" description="structural velocity ṗ_f,4" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" nominal="0.13402423894730153"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="p_f_dot[5]" valueReference="31" description="structural velocity ṗ_f,5" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" nominal="0.2619279641027431"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="p_f_dot[6]" valueReference="32" description="structural velocity ṗ_f,6" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" nominal="0.26192796409946145"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="p_f_dot[7]" valueReference="33" description="structural velocity ṗ_f,7" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" nominal="0.4314302561075721"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="p_f_dot[8]" valueReference="34" description="structural velocity ṗ_f,8" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" nominal="0.4314302561111205"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="p_f_dot[9]" valueReference="35" description="structural velocity ṗ_f,9" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" nominal="5.860785722631813"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="p_f_dot[10]" valueReference="36" description="structural velocity ṗ_f,10" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" nominal="5.860785733003401"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="p_f_dot[11]" valueReference="37" description="structural velocity ṗ_f,11" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" nominal="5.04107870592702"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="p_f_dot[12]" valueReference="38" description="structural velocity ṗ_f,12" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" nominal="1473.823172550416"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="p_f_dot[13]" valueReference="39" description="structural velocity ṗ_f,13" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" nominal="5.860785711444511"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="p_f_dot[14]" valueReference="40" description="structural velocity ṗ_f,14" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" nominal="5.860785723772546"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="z[1]" valueReference="41" description="thermal state z_1 = p_T,1 + (G p_c)_1 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="24.836331619788485"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="z[2]" valueReference="42" description="thermal state z_2 = p_T,2 + (G p_c)_2 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="24.83633161979192"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="z[3]" valueReference="43" description="thermal state z_3 = p_T,3 + (G p_c)_3 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="24.835883033280044"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="z[4]" valueReference="44" description="thermal state z_4 = p_T,4 + (G p_c)_4 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="24.835883033279945"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="z[5]" valueReference="45" description="thermal state z_5 = p_T,5 + (G p_c)_5 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="24.832719397146498"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="z[6]" valueReference="46" description="thermal state z_6 = p_T,6 + (G p_c)_6 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="24.832719397153568"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="z[7]" valueReference="47" description="thermal state z_7 = p_T,7 + (G p_c)_7 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="25.635505668247262"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="z[8]" valueReference="48" description="thermal state z_8 = p_T,8 + (G p_c)_8 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="10.640799987923046"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="z[9]" valueReference="49" description="thermal state z_9 = p_T,9 + (G p_c)_9 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="10.445430428395762"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="z[10]" valueReference="50" description="thermal state z_10 = p_T,10 + (G p_c)_10 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="13.26495219688642"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="z[11]" valueReference="51" description="thermal state z_11 = p_T,11 + (G p_c)_11 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="10.56194641054997"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="z[12]" valueReference="52" description="thermal state z_12 = p_T,12 + (G p_c)_12 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="7.0981447392933825"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="z[13]" valueReference="53" description="thermal state z_13 = p_T,13 + (G p_c)_13 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="8.984518546028808"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="z[14]" valueReference="54" description="thermal state z_14 = p_T,14 + (G p_c)_14 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1" nominal="12.659566926880965"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="der(R[1])" valueReference="55" description="derivative of frame origin R, global axis 1" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="1"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="der(R[2])" valueReference="56" description="derivative of frame origin R, global axis 2" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="2"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="der(R[3])" valueReference="57" description="derivative of frame origin R, global axis 3" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="3"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="der(theta[1])" valueReference="58" description="derivative of Euler parameter θ_0 (θ_0 scalar), body → global" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="4"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="der(theta[2])" valueReference="59" description="derivative of Euler parameter θ_1 (θ_0 scalar), body → global" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="5"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="der(theta[3])" valueReference="60" description="derivative of Euler parameter θ_2 (θ_0 scalar), body → global" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="6"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="der(theta[4])" valueReference="61" description="derivative of Euler parameter θ_3 (θ_0 scalar), body → global" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="7"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="der(p_f[1])" valueReference="62" description="derivative of structural coordinate p_f,1" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="8"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="der(p_f[2])" valueReference="63" description="derivative of structural coordinate p_f,2" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="9"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="der(p_f[3])" valueReference="64" description="derivative of structural coordinate p_f,3" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="10"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="der(p_f[4])" valueReference="65" description="derivative of structural coordinate p_f,4" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="11"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="der(p_f[5])" valueReference="66" description="derivative of structural coordinate p_f,5" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="12"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="der(p_f[6])" valueReference="67" description="derivative of structural coordinate p_f,6" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="13"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="der(p_f[7])" valueReference="68" description="derivative of structural coordinate p_f,7" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="14"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="der(p_f[8])" valueReference="69" description="derivative of structural coordinate p_f,8" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="15"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="der(p_f[9])" valueReference="70" description="derivative of structural coordinate p_f,9" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="16"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="der(p_f[10])" valueReference="71" description="derivative of structural coordinate p_f,10" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="17"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="der(p_f[11])" valueReference="72" description="derivative of structural coordinate p_f,11" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="18"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="der(p_f[12])" valueReference="73" description="derivative of structural coordinate p_f,12" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="19"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="der(p_f[13])" valueReference="74" description="derivative of structural coordinate p_f,13" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="20"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="der(p_f[14])" valueReference="75" description="derivative of structural coordinate p_f,14" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="21"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="der(R_dot[1])" valueReference="76" description="derivative of frame velocity Ṙ, global axis 1" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="22"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="der(R_dot[2])" valueReference="77" description="derivative of frame velocity Ṙ, global axis 2" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="23"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="der(R_dot[3])" valueReference="78" description="derivative of frame velocity Ṙ, global axis 3" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="24"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="der(omega[1])" valueReference="79" description="derivative of angular velocity ω̄, body axis 1" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2" derivative="25"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="der(omega[2])" valueReference="80" description="derivative of angular velocity ω̄, body axis 2" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2" derivative="26"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="der(omega[3])" valueReference="81" description="derivative of angular velocity ω̄, body axis 3" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2" derivative="27"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="der(p_f_dot[1])" valueReference="82" description="derivative of structural velocity ṗ_f,1" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s2" derivative="28"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="der(p_f_dot[2])" valueReference="83" description="derivative of structural velocity ṗ_f,2" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s2" derivative="29"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="der(p_f_dot[3])" valueReference="84" description="derivative of structural velocity ṗ_f,3" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s2" derivative="30"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="der(p_f_dot[4])" valueReference="85" description="derivative of structural velocity ṗ_f,4" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s2" derivative="31"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="der(p_f_dot[5])" valueReference="86" description="derivative of structural velocity ṗ_f,5" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s2" derivative="32"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="der(p_f_dot[6])" valueReference="87" description="derivative of structural velocity ṗ_f,6" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s2" derivative="33"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="der(p_f_dot[7])" valueReference="88" description="derivative of structural velocity ṗ_f,7" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s2" derivative="34"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="der(p_f_dot[8])" valueReference="89" description="derivative of structural velocity ṗ_f,8" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s2" derivative="35"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="der(p_f_dot[9])" valueReference="90" description="derivative of structural velocity ṗ_f,9" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s2" derivative="36"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="der(p_f_dot[10])" valueReference="91" description="derivative of structural velocity ṗ_f,10" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s2" derivative="37"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="der(p_f_dot[11])" valueReference="92" description="derivative of structural velocity ṗ_f,11" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s2" derivative="38"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="der(p_f_dot[12])" valueReference="93" description="derivative of structural velocity ṗ_f,12" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s2" derivative="39"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="der(p_f_dot[13])" valueReference="94" description="derivative of structural velocity ṗ_f,13" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s2" derivative="40"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="der(p_f_dot[14])" valueReference="95" description="derivative of structural velocity ṗ_f,14" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s2" derivative="41"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="der(z[1])" valueReference="96" description="derivative of thermal state z_1 = p_T,1 + (G p_c)_1 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="42"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="der(z[2])" valueReference="97" description="derivative of thermal state z_2 = p_T,2 + (G p_c)_2 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="43"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="der(z[3])" valueReference="98" description="derivative of thermal state z_3 = p_T,3 + (G p_c)_3 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="44"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="der(z[4])" valueReference="99" description="derivative of thermal state z_4 = p_T,4 + (G p_c)_4 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="45"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="der(z[5])" valueReference="100" description="derivative of thermal state z_5 = p_T,5 + (G p_c)_5 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="46"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="der(z[6])" valueReference="101" description="derivative of thermal state z_6 = p_T,6 + (G p_c)_6 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="47"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="der(z[7])" valueReference="102" description="derivative of thermal state z_7 = p_T,7 + (G p_c)_7 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="48"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="der(z[8])" valueReference="103" description="derivative of thermal state z_8 = p_T,8 + (G p_c)_8 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="49"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="der(z[9])" valueReference="104" description="derivative of thermal state z_9 = p_T,9 + (G p_c)_9 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="50"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="der(z[10])" valueReference="105" description="derivative of thermal state z_10 = p_T,10 + (G p_c)_10 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="51"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="der(z[11])" valueReference="106" description="derivative of thermal state z_11 = p_T,11 + (G p_c)_11 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="52"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="der(z[12])" valueReference="107" description="derivative of thermal state z_12 = p_T,12 + (G p_c)_12 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="53"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="der(z[13])" valueReference="108" description="derivative of thermal state z_13 = p_T,13 + (G p_c)_13 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="54"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="der(z[14])" valueReference="109" description="derivative of thermal state z_14 = p_T,14 + (G p_c)_14 (temperature rise coordinate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="55"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="R0[1]" valueReference="110" description="initial frame origin R, global axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="R0[2]" valueReference="111" description="initial frame origin R, global axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="R0[3]" valueReference="112" description="initial frame origin R, global axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="theta0[1]" valueReference="113" description="initial Euler parameter θ_0 (θ_0 scalar), body → global" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="1"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="theta0[2]" valueReference="114" description="initial Euler parameter θ_1 (θ_0 scalar), body → global" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="theta0[3]" valueReference="115" description="initial Euler parameter θ_2 (θ_0 scalar), body → global" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="theta0[4]" valueReference="116" description="initial Euler parameter θ_3 (θ_0 scalar), body → global" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="p_f0[1]" valueReference="117" description="initial structural coordinate p_f,1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="p_f0[2]" valueReference="118" description="initial structural coordinate p_f,2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="p_f0[3]" valueReference="119" description="initial structural coordinate p_f,3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="p_f0[4]" valueReference="120" description="initial structural coordinate p_f,4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="p_f0[5]" valueReference="121" description="initial structural coordinate p_f,5" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="p_f0[6]" valueReference="122" description="initial structural coordinate p_f,6" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="p_f0[7]" valueReference="123" description="initial structural coordinate p_f,7" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="p_f0[8]" valueReference="124" description="initial structural coordinate p_f,8" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="p_f0[9]" valueReference="125" description="initial structural coordinate p_f,9" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="p_f0[10]" valueReference="126" description="initial structural coordinate p_f,10" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="p_f0[11]" valueReference="127" description="initial structural coordinate p_f,11" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="p_f0[12]" valueReference="128" description="initial structural coordinate p_f,12" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="p_f0[13]" valueReference="129" description="initial structural coordinate p_f,13" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="p_f0[14]" valueReference="130" description="initial structural coordinate p_f,14" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="R_dot0[1]" valueReference="131" description="initial frame velocity Ṙ, global axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable name="R_dot0[2]" valueReference="132" description="initial frame velocity Ṙ, global axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable name="R_dot0[3]" valueReference="133" description="initial frame velocity Ṙ, global axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable name="omega0[1]" valueReference="134" description="initial angular velocity ω̄, body axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable name="omega0[2]" valueReference="135" description="initial angular velocity ω̄, body axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable name="omega0[3]" valueReference="136" description="initial angular velocity ω̄, body axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable name="p_f_dot0[1]" valueReference="137" description="initial structural velocity ṗ_f,1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable name="p_f_dot0[2]" valueReference="138" description="initial structural velocity ṗ_f,2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable name="p_f_dot0[3]" valueReference="139" description="initial structural velocity ṗ_f,3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable name="p_f_dot0[4]" valueReference="140" description="initial structural velocity ṗ_f,4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable name="p_f_dot0[5]" valueReference="141" description="initial structural velocity ṗ_f,5" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <!-- index 143 -->
    <ScalarVariable name="p_f_dot0[6]" valueReference="142" description="initial structural velocity ṗ_f,6" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <!-- index 144 -->
    <ScalarVariable name="p_f_dot0[7]" valueReference="143" description="initial structural velocity ṗ_f,7" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <!-- index 145 -->
    <ScalarVariable name="p_f_dot0[8]" valueReference="144" description="initial structural velocity ṗ_f,8" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <!-- index 146 -->
    <ScalarVariable name="p_f_dot0[9]" valueReference="145" description="initial structural velocity ṗ_f,9" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <!-- index 147 -->
    <ScalarVariable name="p_f_dot0[10]" valueReference="146" description="initial structural velocity ṗ_f,10" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <!-- index 148 -->
    <ScalarVariable name="p_f_dot0[11]" valueReference="147" description="initial structural velocity ṗ_f,11" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <!-- index 149 -->
    <ScalarVariable name="p_f_dot0[12]" valueReference="148" description="initial structural velocity ṗ_f,12" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <!-- index 150 -->
    <ScalarVariable name="p_f_dot0[13]" valueReference="149" description="initial structural velocity ṗ_f,13" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <!-- index 151 -->
    <ScalarVariable name="p_f_dot0[14]" valueReference="150" description="initial structural velocity ṗ_f,14" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <!-- index 152 -->
    <ScalarVariable name="z0[1]" valueReference="151" description="initial thermal state z_1 = p_T,1 + (G p_c)_1 (temperature rise coordinate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 153 -->
    <ScalarVariable name="z0[2]" valueReference="152" description="initial thermal state z_2 = p_T,2 + (G p_c)_2 (temperature rise coordinate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 154 -->
    <ScalarVariable name="z0[3]" valueReference="153" description="initial thermal state z_3 = p_T,3 + (G p_c)_3 (temperature rise coordinate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 155 -->
    <ScalarVariable name="z0[4]" valueReference="154" description="initial thermal state z_4 = p_T,4 + (G p_c)_4 (temperature rise coordinate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 156 -->
    <ScalarVariable name="z0[5]" valueReference="155" description="initial thermal state z_5 = p_T,5 + (G p_c)_5 (temperature rise coordinate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 157 -->
    <ScalarVariable name="z0[6]" valueReference="156" description="initial thermal state z_6 = p_T,6 + (G p_c)_6 (temperature rise coordinate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 158 -->
    <ScalarVariable name="z0[7]" valueReference="157" description="initial thermal state z_7 = p_T,7 + (G p_c)_7 (temperature rise coordinate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 159 -->
    <ScalarVariable name="z0[8]" valueReference="158" description="initial thermal state z_8 = p_T,8 + (G p_c)_8 (temperature rise coordinate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 160 -->
    <ScalarVariable name="z0[9]" valueReference="159" description="initial thermal state z_9 = p_T,9 + (G p_c)_9 (temperature rise coordinate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 161 -->
    <ScalarVariable name="z0[10]" valueReference="160" description="initial thermal state z_10 = p_T,10 + (G p_c)_10 (temperature rise coordinate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 162 -->
    <ScalarVariable name="z0[11]" valueReference="161" description="initial thermal state z_11 = p_T,11 + (G p_c)_11 (temperature rise coordinate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 163 -->
    <ScalarVariable name="z0[12]" valueReference="162" description="initial thermal state z_12 = p_T,12 + (G p_c)_12 (temperature rise coordinate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 164 -->
    <ScalarVariable name="z0[13]" valueReference="163" description="initial thermal state z_13 = p_T,13 + (G p_c)_13 (temperature rise coordinate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 165 -->
    <ScalarVariable name="z0[14]" valueReference="164" description="initial thermal state z_14 = p_T,14 + (G p_c)_14 (temperature rise coordinate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <!-- index 166 -->
    <ScalarVariable name="solver.step" valueReference="165" description="Co-Simulation: internal step of the implicit integrator (SDIRK2), s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <!-- index 167 -->
    <ScalarVariable name="marker[1].force[1]" valueReference="166" description="force on marker 1, global axis 1" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 168 -->
    <ScalarVariable name="marker[1].force[2]" valueReference="167" description="force on marker 1, global axis 2" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 169 -->
    <ScalarVariable name="marker[1].force[3]" valueReference="168" description="force on marker 1, global axis 3" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 170 -->
    <ScalarVariable name="marker[1].moment[1]" valueReference="169" description="moment on marker 1, global axis 1" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 171 -->
    <ScalarVariable name="marker[1].moment[2]" valueReference="170" description="moment on marker 1, global axis 2" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 172 -->
    <ScalarVariable name="marker[1].moment[3]" valueReference="171" description="moment on marker 1, global axis 3" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 173 -->
    <ScalarVariable name="marker[2].force[1]" valueReference="172" description="force on marker 2, global axis 1" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 174 -->
    <ScalarVariable name="marker[2].force[2]" valueReference="173" description="force on marker 2, global axis 2" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 175 -->
    <ScalarVariable name="marker[2].force[3]" valueReference="174" description="force on marker 2, global axis 3" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 176 -->
    <ScalarVariable name="marker[2].moment[1]" valueReference="175" description="moment on marker 2, global axis 1" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 177 -->
    <ScalarVariable name="marker[2].moment[2]" valueReference="176" description="moment on marker 2, global axis 2" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 178 -->
    <ScalarVariable name="marker[2].moment[3]" valueReference="177" description="moment on marker 2, global axis 3" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 179 -->
    <ScalarVariable name="patch.hot_band.temperature" valueReference="178" description="prescribed temperature of patch `hot_band` (absolute)" causality="input" variability="continuous">
      <Real unit="K" displayUnit="degC" start="293.15"/>
    </ScalarVariable>
    <!-- index 180 -->
    <ScalarVariable name="patch.air_left.ambient" valueReference="179" description="ambient temperature of the convection on patch `air_left` (absolute)" causality="input" variability="continuous">
      <Real unit="K" displayUnit="degC" start="293.15"/>
    </ScalarVariable>
    <!-- index 181 -->
    <ScalarVariable name="patch.air_right.ambient" valueReference="180" description="ambient temperature of the convection on patch `air_right` (absolute)" causality="input" variability="continuous">
      <Real unit="K" displayUnit="degC" start="293.15"/>
    </ScalarVariable>
    <!-- index 182 -->
    <ScalarVariable name="marker[1].position[1]" valueReference="181" description="position of marker 1, global axis 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 183 -->
    <ScalarVariable name="marker[1].position[2]" valueReference="182" description="position of marker 1, global axis 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 184 -->
    <ScalarVariable name="marker[1].position[3]" valueReference="183" description="position of marker 1, global axis 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 185 -->
    <ScalarVariable name="marker[1].velocity[1]" valueReference="184" description="velocity of marker 1, global axis 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 186 -->
    <ScalarVariable name="marker[1].velocity[2]" valueReference="185" description="velocity of marker 1, global axis 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 187 -->
    <ScalarVariable name="marker[1].velocity[3]" valueReference="186" description="velocity of marker 1, global axis 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 188 -->
    <ScalarVariable name="marker[1].rotation[1,1]" valueReference="187" description="rotation matrix marker 1 → global, row 1 column 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 189 -->
    <ScalarVariable name="marker[1].rotation[1,2]" valueReference="188" description="rotation matrix marker 1 → global, row 1 column 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 190 -->
    <ScalarVariable name="marker[1].rotation[1,3]" valueReference="189" description="rotation matrix marker 1 → global, row 1 column 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 191 -->
    <ScalarVariable name="marker[1].rotation[2,1]" valueReference="190" description="rotation matrix marker 1 → global, row 2 column 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 192 -->
    <ScalarVariable name="marker[1].rotation[2,2]" valueReference="191" description="rotation matrix marker 1 → global, row 2 column 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 193 -->
    <ScalarVariable name="marker[1].rotation[2,3]" valueReference="192" description="rotation matrix marker 1 → global, row 2 column 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 194 -->
    <ScalarVariable name="marker[1].rotation[3,1]" valueReference="193" description="rotation matrix marker 1 → global, row 3 column 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 195 -->
    <ScalarVariable name="marker[1].rotation[3,2]" valueReference="194" description="rotation matrix marker 1 → global, row 3 column 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 196 -->
    <ScalarVariable name="marker[1].rotation[3,3]" valueReference="195" description="rotation matrix marker 1 → global, row 3 column 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 197 -->
    <ScalarVariable name="marker[1].angular_velocity[1]" valueReference="196" description="angular velocity of marker 1, global axis 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 198 -->
    <ScalarVariable name="marker[1].angular_velocity[2]" valueReference="197" description="angular velocity of marker 1, global axis 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 199 -->
    <ScalarVariable name="marker[1].angular_velocity[3]" valueReference="198" description="angular velocity of marker 1, global axis 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 200 -->
    <ScalarVariable name="marker[2].position[1]" valueReference="199" description="position of marker 2, global axis 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 201 -->
    <ScalarVariable name="marker[2].position[2]" valueReference="200" description="position of marker 2, global axis 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 202 -->
    <ScalarVariable name="marker[2].position[3]" valueReference="201" description="position of marker 2, global axis 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 203 -->
    <ScalarVariable name="marker[2].velocity[1]" valueReference="202" description="velocity of marker 2, global axis 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 204 -->
    <ScalarVariable name="marker[2].velocity[2]" valueReference="203" description="velocity of marker 2, global axis 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 205 -->
    <ScalarVariable name="marker[2].velocity[3]" valueReference="204" description="velocity of marker 2, global axis 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 206 -->
    <ScalarVariable name="marker[2].rotation[1,1]" valueReference="205" description="rotation matrix marker 2 → global, row 1 column 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 207 -->
    <ScalarVariable name="marker[2].rotation[1,2]" valueReference="206" description="rotation matrix marker 2 → global, row 1 column 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 208 -->
    <ScalarVariable name="marker[2].rotation[1,3]" valueReference="207" description="rotation matrix marker 2 → global, row 1 column 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 209 -->
    <ScalarVariable name="marker[2].rotation[2,1]" valueReference="208" description="rotation matrix marker 2 → global, row 2 column 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 210 -->
    <ScalarVariable name="marker[2].rotation[2,2]" valueReference="209" description="rotation matrix marker 2 → global, row 2 column 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 211 -->
    <ScalarVariable name="marker[2].rotation[2,3]" valueReference="210" description="rotation matrix marker 2 → global, row 2 column 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 212 -->
    <ScalarVariable name="marker[2].rotation[3,1]" valueReference="211" description="rotation matrix marker 2 → global, row 3 column 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 213 -->
    <ScalarVariable name="marker[2].rotation[3,2]" valueReference="212" description="rotation matrix marker 2 → global, row 3 column 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 214 -->
    <ScalarVariable name="marker[2].rotation[3,3]" valueReference="213" description="rotation matrix marker 2 → global, row 3 column 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 215 -->
    <ScalarVariable name="marker[2].angular_velocity[1]" valueReference="214" description="angular velocity of marker 2, global axis 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 216 -->
    <ScalarVariable name="marker[2].angular_velocity[2]" valueReference="215" description="angular velocity of marker 2, global axis 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 217 -->
    <ScalarVariable name="marker[2].angular_velocity[3]" valueReference="216" description="angular velocity of marker 2, global axis 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 218 -->
    <ScalarVariable name="body.midspan_deflection[1]" valueReference="217" description="mid-span deflection relative to the chord of the first two interfaces, body y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 219 -->
    <ScalarVariable name="body.midspan_deflection[2]" valueReference="218" description="mid-span deflection relative to the chord of the first two interfaces, body z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 220 -->
    <ScalarVariable name="body.elongation" valueReference="219" description="change of the distance between the first two interfaces" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 221 -->
    <ScalarVariable name="body.T_max" valueReference="220" description="maximum nodal temperature" causality="output" variability="continuous" initial="calculated">
      <Real unit="K" displayUnit="degC"/>
    </ScalarVariable>
    <!-- index 222 -->
    <ScalarVariable name="body.T_mean" valueReference="221" description="heat-capacity-weighted mean temperature" causality="output" variability="continuous" initial="calculated">
      <Real unit="K" displayUnit="degC"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="182" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="183" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="184" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="185" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="186" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="187" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="188" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="189" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="190" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="191" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="192" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="193" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="194" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="195" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="196" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="197" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="198" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="199" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="200" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="201" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="202" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="203" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="204" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="205" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="206" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="207" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="208" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="209" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="210" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="211" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="212" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="213" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="214" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="215" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="216" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="217" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="218" dependencies="8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="219" dependencies="8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="220" dependencies="8 9 10 11 12 13 14 15 16 17 18 19 20 21 42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="221" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
      <Unknown index="222" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 179"/>
    </Outputs>
    <Derivatives>
      <Unknown index="56" dependencies="22"/>
      <Unknown index="57" dependencies="23"/>
      <Unknown index="58" dependencies="24"/>
      <Unknown index="59" dependencies="4 5 6 7 25 26 27"/>
      <Unknown index="60" dependencies="4 5 6 7 25 26 27"/>
      <Unknown index="61" dependencies="4 5 6 7 25 26 27"/>
      <Unknown index="62" dependencies="4 5 6 7 25 26 27"/>
      <Unknown index="63" dependencies="28"/>
      <Unknown index="64" dependencies="29"/>
      <Unknown index="65" dependencies="30"/>
      <Unknown index="66" dependencies="31"/>
      <Unknown index="67" dependencies="32"/>
      <Unknown index="68" dependencies="33"/>
      <Unknown index="69" dependencies="34"/>
      <Unknown index="70" dependencies="35"/>
      <Unknown index="71" dependencies="36"/>
      <Unknown index="72" dependencies="37"/>
      <Unknown index="73" dependencies="38"/>
      <Unknown index="74" dependencies="39"/>
      <Unknown index="75" dependencies="40"/>
      <Unknown index="76" dependencies="41"/>
      <Unknown index="77" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="78" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="79" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="80" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="81" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="82" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="83" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="84" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="85" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="86" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="87" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="88" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="89" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="90" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="91" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="92" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="93" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="94" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="95" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="96" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="97" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 179 180 181"/>
      <Unknown index="98" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 179 180 181"/>
      <Unknown index="99" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 179 180 181"/>
      <Unknown index="100" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 179 180 181"/>
      <Unknown index="101" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 179 180 181"/>
      <Unknown index="102" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 179 180 181"/>
      <Unknown index="103" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 179 180 181"/>
      <Unknown index="104" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 179 180 181"/>
      <Unknown index="105" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 179 180 181"/>
      <Unknown index="106" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 179 180 181"/>
      <Unknown index="107" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 179 180 181"/>
      <Unknown index="108" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 179 180 181"/>
      <Unknown index="109" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 179 180 181"/>
      <Unknown index="110" dependencies="42 43 44 45 46 47 48 49 50 51 52 53 54 55 179 180 181"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="1" dependencies="111"/>
      <Unknown index="2" dependencies="112"/>
      <Unknown index="3" dependencies="113"/>
      <Unknown index="4" dependencies="114 115 116 117"/>
      <Unknown index="5" dependencies="114 115 116 117"/>
      <Unknown index="6" dependencies="114 115 116 117"/>
      <Unknown index="7" dependencies="114 115 116 117"/>
      <Unknown index="8" dependencies="118"/>
      <Unknown index="9" dependencies="119"/>
      <Unknown index="10" dependencies="120"/>
      <Unknown index="11" dependencies="121"/>
      <Unknown index="12" dependencies="122"/>
      <Unknown index="13" dependencies="123"/>
      <Unknown index="14" dependencies="124"/>
      <Unknown index="15" dependencies="125"/>
      <Unknown index="16" dependencies="126"/>
      <Unknown index="17" dependencies="127"/>
      <Unknown index="18" dependencies="128"/>
      <Unknown index="19" dependencies="129"/>
      <Unknown index="20" dependencies="130"/>
      <Unknown index="21" dependencies="131"/>
      <Unknown index="22" dependencies="132"/>
      <Unknown index="23" dependencies="133"/>
      <Unknown index="24" dependencies="134"/>
      <Unknown index="25" dependencies="135"/>
      <Unknown index="26" dependencies="136"/>
      <Unknown index="27" dependencies="137"/>
      <Unknown index="28" dependencies="138"/>
      <Unknown index="29" dependencies="139"/>
      <Unknown index="30" dependencies="140"/>
      <Unknown index="31" dependencies="141"/>
      <Unknown index="32" dependencies="142"/>
      <Unknown index="33" dependencies="143"/>
      <Unknown index="34" dependencies="144"/>
      <Unknown index="35" dependencies="145"/>
      <Unknown index="36" dependencies="146"/>
      <Unknown index="37" dependencies="147"/>
      <Unknown index="38" dependencies="148"/>
      <Unknown index="39" dependencies="149"/>
      <Unknown index="40" dependencies="150"/>
      <Unknown index="41" dependencies="151"/>
      <Unknown index="42" dependencies="152"/>
      <Unknown index="43" dependencies="153"/>
      <Unknown index="44" dependencies="154"/>
      <Unknown index="45" dependencies="155"/>
      <Unknown index="46" dependencies="156"/>
      <Unknown index="47" dependencies="157"/>
      <Unknown index="48" dependencies="158"/>
      <Unknown index="49" dependencies="159"/>
      <Unknown index="50" dependencies="160"/>
      <Unknown index="51" dependencies="161"/>
      <Unknown index="52" dependencies="162"/>
      <Unknown index="53" dependencies="163"/>
      <Unknown index="54" dependencies="164"/>
      <Unknown index="55" dependencies="165"/>
      <Unknown index="56" dependencies="132"/>
      <Unknown index="57" dependencies="133"/>
      <Unknown index="58" dependencies="134"/>
      <Unknown index="59" dependencies="114 115 116 117 135 136 137"/>
      <Unknown index="60" dependencies="114 115 116 117 135 136 137"/>
      <Unknown index="61" dependencies="114 115 116 117 135 136 137"/>
      <Unknown index="62" dependencies="114 115 116 117 135 136 137"/>
      <Unknown index="63" dependencies="138"/>
      <Unknown index="64" dependencies="139"/>
      <Unknown index="65" dependencies="140"/>
      <Unknown index="66" dependencies="141"/>
      <Unknown index="67" dependencies="142"/>
      <Unknown index="68" dependencies="143"/>
      <Unknown index="69" dependencies="144"/>
      <Unknown index="70" dependencies="145"/>
      <Unknown index="71" dependencies="146"/>
      <Unknown index="72" dependencies="147"/>
      <Unknown index="73" dependencies="148"/>
      <Unknown index="74" dependencies="149"/>
      <Unknown index="75" dependencies="150"/>
      <Unknown index="76" dependencies="151"/>
      <Unknown index="77" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="78" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="79" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="80" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="81" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="82" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="83" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="84" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="85" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="86" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="87" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="88" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="89" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="90" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="91" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="92" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="93" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="94" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="95" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="96" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="97" dependencies="152 153 154 155 156 157 158 159 160 161 162 163 164 165 179 180 181"/>
      <Unknown index="98" dependencies="152 153 154 155 156 157 158 159 160 161 162 163 164 165 179 180 181"/>
      <Unknown index="99" dependencies="152 153 154 155 156 157 158 159 160 161 162 163 164 165 179 180 181"/>
      <Unknown index="100" dependencies="152 153 154 155 156 157 158 159 160 161 162 163 164 165 179 180 181"/>
      <Unknown index="101" dependencies="152 153 154 155 156 157 158 159 160 161 162 163 164 165 179 180 181"/>
      <Unknown index="102" dependencies="152 153 154 155 156 157 158 159 160 161 162 163 164 165 179 180 181"/>
      <Unknown index="103" dependencies="152 153 154 155 156 157 158 159 160 161 162 163 164 165 179 180 181"/>
      <Unknown index="104" dependencies="152 153 154 155 156 157 158 159 160 161 162 163 164 165 179 180 181"/>
      <Unknown index="105" dependencies="152 153 154 155 156 157 158 159 160 161 162 163 164 165 179 180 181"/>
      <Unknown index="106" dependencies="152 153 154 155 156 157 158 159 160 161 162 163 164 165 179 180 181"/>
      <Unknown index="107" dependencies="152 153 154 155 156 157 158 159 160 161 162 163 164 165 179 180 181"/>
      <Unknown index="108" dependencies="152 153 154 155 156 157 158 159 160 161 162 163 164 165 179 180 181"/>
      <Unknown index="109" dependencies="152 153 154 155 156 157 158 159 160 161 162 163 164 165 179 180 181"/>
      <Unknown index="110" dependencies="152 153 154 155 156 157 158 159 160 161 162 163 164 165 179 180 181"/>
      <Unknown index="182" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="183" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="184" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="185" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="186" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="187" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="188" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="189" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="190" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="191" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="192" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="193" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="194" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="195" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="196" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="197" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="198" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="199" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="200" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="201" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="202" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="203" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="204" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="205" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="206" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="207" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="208" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="209" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="210" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="211" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="212" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="213" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="214" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="215" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="216" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="217" dependencies="111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="218" dependencies="118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="219" dependencies="118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="220" dependencies="118 119 120 121 122 123 124 125 126 127 128 129 130 131 152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="221" dependencies="152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
      <Unknown index="222" dependencies="152 153 154 155 156 157 158 159 160 161 162 163 164 165 179"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
