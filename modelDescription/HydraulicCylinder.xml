<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="HydraulicCylinder" guid="{dbd3b75e-f904-5bc6-91b6-6c8eec74f1ef}" description="Valve-controlled asymmetric hydraulic cylinder with a rod port (HydraulicActuator without its load)" author="actuator-fmus contributors" version="0.1.0" license="MIT OR Apache-2.0" generationTool="actuator-fmus 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="HydraulicCylinder" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
      <DisplayUnit name="%" factor="100"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/Pa">
      <BaseUnit m="2"/>
      <DisplayUnit name="N/bar" factor="100000"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
      <DisplayUnit name="N/mm" factor="0.001"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="1e-5"/>
      <DisplayUnit name="MPa" factor="1e-6"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
      <DisplayUnit name="kW" factor="0.001"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
      <DisplayUnit name="cm2" factor="10000"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="cm3" factor="1000000"/>
      <DisplayUnit name="l" factor="1000"/>
    </Unit>
    <Unit name="m3/(s.Pa)">
      <BaseUnit kg="-1" m="4" s="1"/>
      <DisplayUnit name="l/(min.bar)" factor="6e9"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="l/min" factor="60000"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
      <DisplayUnit name="Hz" factor="0.15915494309189535"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Dimensionless">
      <Real quantity="Dimensionless" unit="1"/>
    </SimpleType>
    <SimpleType name="Rate">
      <Real quantity="Rate" unit="1/s"/>
    </SimpleType>
    <SimpleType name="Force">
      <Real quantity="Force" unit="N"/>
    </SimpleType>
    <SimpleType name="TranslationalDampingConstant">
      <Real quantity="TranslationalDampingConstant" unit="N.s/m"/>
    </SimpleType>
    <SimpleType name="ForcePressureCoefficient">
      <Real quantity="ForcePressureCoefficient" unit="N/Pa"/>
    </SimpleType>
    <SimpleType name="TranslationalSpringConstant">
      <Real quantity="TranslationalSpringConstant" unit="N/m"/>
    </SimpleType>
    <SimpleType name="Pressure">
      <Real quantity="Pressure" unit="Pa"/>
    </SimpleType>
    <SimpleType name="Power">
      <Real quantity="Power" unit="W"/>
    </SimpleType>
    <SimpleType name="Position">
      <Real quantity="Position" unit="m"/>
    </SimpleType>
    <SimpleType name="Velocity">
      <Real quantity="Velocity" unit="m/s"/>
    </SimpleType>
    <SimpleType name="Area">
      <Real quantity="Area" unit="m2"/>
    </SimpleType>
    <SimpleType name="Volume">
      <Real quantity="Volume" unit="m3"/>
    </SimpleType>
    <SimpleType name="FlowPressureCoefficient">
      <Real quantity="FlowPressureCoefficient" unit="m3/(s.Pa)"/>
    </SimpleType>
    <SimpleType name="VolumeFlowRate">
      <Real quantity="VolumeFlowRate" unit="m3/s"/>
    </SimpleType>
    <SimpleType name="AngularVelocity">
      <Real quantity="AngularVelocity" unit="rad/s"/>
    </SimpleType>
    <SimpleType name="FrictionModel">
      <Enumeration>
        <Item name="smooth" value="1" description="Smooth Stribeck curve of coulomb_friction, breakaway_friction and breakaway_velocity (no state)"/>
        <Item name="lugre" value="2" description="LuGre: bristles of bristle_stiffness and bristle_damping, steady curve g(v) = F_C + (F_brk - F_C) exp(-(v/v_St)^2); a load below breakaway sticks"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: a call succeeded with a caveat"/>
    <Category name="logStatusError" description="Errors: a call was rejected or failed (always logged)"/>
    <Category name="logStatusFatal" description="Fatal errors: the instance cannot be used any more"/>
    <Category name="logAll" description="Every FMI call, for debugging (needs loggingOn)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="0.3" tolerance="1e-7" stepSize="1e-4"/>
  <ModelVariables>
    <ScalarVariable name="valve_command" valueReference="0" description="Normalised servo-valve command u; clamped to [-1, 1]; positive extends the piston" causality="input" variability="continuous">
      <Real declaredType="Dimensionless" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="rod_position" valueReference="1" description="Rod (piston) position x at the start of the step, 0 = fully retracted; over the step x(t) = rod_position + rod_velocity (t - t_k)" causality="input" variability="continuous">
      <Real declaredType="Position" unit="m" displayUnit="mm" start="0.04"/>
    </ScalarVariable>
    <ScalarVariable name="rod_velocity" valueReference="2" description="Rod velocity v, held over the step; positive extends" causality="input" variability="continuous">
      <Real declaredType="Velocity" unit="m/s" displayUnit="mm/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="force" valueReference="10" description="Force of the cylinder on its rod, A_a p_a - A_b p_b - F_fr + F_stop; positive extends" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="piston_force" valueReference="21" description="Force of the oil on the piston, F = A_a p_a - A_b p_b (HydraulicActuator's load-cell force)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="pressure_a" valueReference="13" description="Pressure in chamber A (piston side), gauge; pure oil holds -1 bar while a cavity is open" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pressure_b" valueReference="14" description="Pressure in chamber B (rod side), gauge; pure oil holds -1 bar while a cavity is open" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="spool_position" valueReference="15" description="Normalised spool position x_s in [-1, 1]" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Dimensionless" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="hydraulic_stiffness" valueReference="16" description="Hydraulic stiffness A_a^2 beta_eff(p_a)/V_a + A_b^2 beta_eff(p_b)/V_b; with pure oil K_th A_e = beta A_a^2 (1/V_a + alpha^2/V_b), seed 000 H(12,14)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="TranslationalSpringConstant" unit="N/m" displayUnit="N/mm"/>
    </ScalarVariable>
    <ScalarVariable name="supply_flow" valueReference="17" description="Flow drawn from the supply port, Q_P = Q_PA + Q_PB" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="VolumeFlowRate" unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <ScalarVariable name="tank_flow" valueReference="18" description="Flow returned to the tank port, Q_T = Q_AT + Q_BT + Q_RA + Q_RB - Q_MA - Q_MB" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="VolumeFlowRate" unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <ScalarVariable name="hydraulic_power" valueReference="19" description="Hydraulic power taken from the supply, p_s Q_P - p_t Q_T" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Power" unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="friction_force" valueReference="20" description="Rod friction F_fr (Coulomb, Stribeck and seal friction, or LuGre's sigma_0 z + sigma_1 z'), opposing the velocity" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="bristle_deflection" valueReference="24" description="LuGre bristle deflection z (0 with the smooth friction curve)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Position" unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="cavity_volume_a" valueReference="22" description="Cavity in chamber A (pure oil at the -1 bar floor): the volume the oil does not fill; V_cav' = V' - Q, so no oil is created" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Volume" unit="m3" displayUnit="cm3"/>
    </ScalarVariable>
    <ScalarVariable name="cavity_volume_b" valueReference="23" description="Cavity in chamber B (pure oil at the -1 bar floor): the volume the oil does not fill; V_cav' = V' - Q, so no oil is created" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Volume" unit="m3" displayUnit="cm3"/>
    </ScalarVariable>
    <ScalarVariable name="piston_diameter" valueReference="100" description="Piston diameter d_p; A_a = pi d_p^2 / 4" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Position" unit="m" displayUnit="mm" start="0.016" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="rod_diameter" valueReference="101" description="Rod diameter d_r &lt; d_p; A_b = pi (d_p^2 - d_r^2) / 4" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Position" unit="m" displayUnit="mm" start="0.01" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="stroke" valueReference="102" description="Cylinder stroke L; end stops at x = 0 and x = L" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Position" unit="m" displayUnit="mm" start="0.08" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="dead_volume_a" valueReference="103" description="Oil volume of chamber A at x = 0 (pipes and manifold)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Volume" unit="m3" displayUnit="cm3" start="1e-6" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="dead_volume_b" valueReference="104" description="Oil volume of chamber B at x = L (pipes and manifold)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Volume" unit="m3" displayUnit="cm3" start="1e-6" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="bulk_modulus" valueReference="105" description="Effective bulk modulus beta of the oil" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar" start="1.3e9" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="supply_pressure" valueReference="106" description="Supply pressure p_s, gauge" causality="input" variability="continuous">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar" start="1.6e7"/>
    </ScalarVariable>
    <ScalarVariable name="tank_pressure" valueReference="107" description="Tank (return) pressure p_t, gauge" causality="input" variability="continuous">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar" start="0" min="-100000"/>
    </ScalarVariable>
    <ScalarVariable name="nominal_flow" valueReference="108" description="Rated flow Q_n of one metering edge at nominal_pressure_drop (Moog E024: 2.5 l/min)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="VolumeFlowRate" unit="m3/s" displayUnit="l/min" start="4.1667e-5" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="nominal_pressure_drop" valueReference="109" description="Pressure drop per metering edge at which nominal_flow is rated" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar" start="3500000" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="valve_natural_frequency" valueReference="110" description="Spool natural frequency w_v, where the spool lags the command by 90 deg (seed 000: 1600 rad/s = 254.6 Hz)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="Hz" start="1600" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="valve_damping" valueReference="111" description="Spool damping ratio D_v (seed 000: 0.5)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Dimensionless" unit="1" start="0.5" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="pressure_b_start" valueReference="116" description="Initial pressure in chamber B; chamber A starts at alpha * pressure_b_start so F(0) = 0" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar" start="8000000" min="-100000"/>
    </ScalarVariable>
    <ScalarVariable name="valve_underlap" valueReference="120" description="Spool underlap x_u as a fraction of the spool travel: &gt; 0 underlapped (leaks Q_null = 2 K_v x_u sqrt((p_s - p_t)/2) at null), &lt; 0 overlapped (dead band |x_s| &lt; -x_u), 0 critically centred" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Dimensionless" unit="1" start="0" min="-1" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="piston_leakage" valueReference="121" description="Cross-piston leakage coefficient C_L: Q_L = C_L (p_a - p_b) from A to B" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="FlowPressureCoefficient" unit="m3/(s.Pa)" displayUnit="l/(min.bar)" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="relief_pressure" valueReference="122" description="Cracking pressure p_cr of a relief valve from each chamber to tank, above tank pressure; 0 = no relief valves" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="relief_flow_gain" valueReference="123" description="Relief valve flow gain K_r: Q_R = K_r max(0, p - p_t - p_cr); from a datasheet, rated flow / pressure override at rated flow (default: 20 l/min at 10 bar)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="FlowPressureCoefficient" unit="m3/(s.Pa)" displayUnit="l/(min.bar)" start="3.3e-10" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="air_fraction" valueReference="124" description="Entrained free air eps, volume fraction at atmospheric pressure; 0 = pure oil (with the -1 bar cavitation floor)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Dimensionless" unit="1" start="0" min="0" max="0.9999999999999999"/>
    </ScalarVariable>
    <ScalarVariable name="coulomb_friction" valueReference="125" description="Coulomb friction F_C of rod and piston seals" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Force" unit="N" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="breakaway_friction" valueReference="126" description="Breakaway (static) friction F_brk &gt;= coulomb_friction, reached at breakaway_velocity" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Force" unit="N" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="breakaway_velocity" valueReference="127" description="Breakaway velocity v_brk: peak of the Stribeck curve; v_St = sqrt(2) v_brk, v_Coul = v_brk/10" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Velocity" unit="m/s" displayUnit="mm/s" start="0.001" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="friction_pressure_coefficient" valueReference="128" description="Seal friction per chamber pressure f_p: F_C and F_brk grow by f_p (max(p_a,0) + max(p_b,0))" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="ForcePressureCoefficient" unit="N/Pa" displayUnit="N/bar" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="end_stop_stiffness" valueReference="129" description="Contact stiffness k_s of the end stops at x = 0 and x = stroke" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TranslationalSpringConstant" unit="N/m" displayUnit="N/mm" start="1e8" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="makeup_flow_gain" valueReference="133" description="Flow gain K_m of an anti-cavitation make-up check valve from tank into each chamber: Q_M = K_m max(0, p_t - p - p_m); 0 = no make-up valves" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="FlowPressureCoefficient" unit="m3/(s.Pa)" displayUnit="l/(min.bar)" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="makeup_cracking_pressure" valueReference="134" description="Cracking pressure p_m of the make-up check valves (tank above chamber)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar" start="30000" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="spool_velocity_limit" valueReference="135" description="Largest spool speed |x_s'| (spool travels per second): large commands respond slower than small ones, as a datasheet's +-100 % and +-25 % frequency responses; 0 = no limit" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Rate" unit="1/s" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="flow_ratio_b" valueReference="136" description="Flow of the B-side edges (P -&gt; B, B -&gt; T) relative to the A side: their K_v is flow_ratio_b K_v; 1 = symmetric valve, 0.5 = a 2:1 valve for a 2:1 cylinder" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Dimensionless" unit="1" start="1" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="rod_diameter_a" valueReference="137" description="Diameter d_a of a second rod through chamber A (double-rod cylinder), below piston_diameter: A_a = pi (d_p^2 - d_a^2) / 4; 0 = single rod" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Position" unit="m" displayUnit="mm" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="friction_model" valueReference="138" description="Rod friction law: smooth Stribeck curve (1) or LuGre with a bristle state (2)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="FrictionModel" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="bristle_stiffness" valueReference="139" description="LuGre bristle stiffness sigma_0: a force F below breakaway deflects them F / sigma_0" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TranslationalSpringConstant" unit="N/m" displayUnit="N/mm" start="1e7" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="bristle_damping" valueReference="140" description="LuGre bristle damping sigma_1 (default critical, 2 sqrt(sigma_0 M), for 50 kg)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TranslationalDampingConstant" unit="N.s/m" start="45000" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="end_stop_damping" valueReference="132" description="Damping c_s of the end-stop contact (default: HydraulicActuator's 2 * 0.7 * sqrt(k_s * 50 kg))" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TranslationalDampingConstant" unit="N.s/m" start="98994.94936611666" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pressure_a_start" valueReference="200" description="Initial pressure in chamber A: alpha * pressure_b_start, so F(0) = 0" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="piston_area" valueReference="201" description="Piston area A_a" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Area" unit="m2"/>
    </ScalarVariable>
    <ScalarVariable name="annulus_area" valueReference="202" description="Annulus area A_b" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Area" unit="m2"/>
    </ScalarVariable>
    <ScalarVariable name="area_ratio" valueReference="203" description="alpha = A_b / A_a" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Dimensionless" unit="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies="2 3"/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies="2"/>
      <Unknown index="10" dependencies="23"/>
      <Unknown index="11" dependencies="24"/>
      <Unknown index="12" dependencies="23 24"/>
      <Unknown index="13" dependencies="3"/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies="2"/>
      <Unknown index="16" dependencies="2"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4" dependencies="2 3 17 18 29 36 38"/>
      <Unknown index="5" dependencies="17 18 29"/>
      <Unknown index="6" dependencies="17 18 29 44"/>
      <Unknown index="7" dependencies="29"/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies="2 17 18 19 20 21 22 34 44"/>
      <Unknown index="10" dependencies="23 30"/>
      <Unknown index="11" dependencies="24 30 32"/>
      <Unknown index="12" dependencies="23 24 30 32"/>
      <Unknown index="13" dependencies="3 36 38"/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies="2"/>
      <Unknown index="16" dependencies="2"/>
      <Unknown index="49" dependencies="17 18 29 44"/>
      <Unknown index="50" dependencies="17 44"/>
      <Unknown index="51" dependencies="17 18"/>
      <Unknown index="52" dependencies="17 18 44"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
