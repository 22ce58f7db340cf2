<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="HydraulicForceController" guid="{1e0bbe98-409c-583c-abe9-bd50f266b440}" description="Force PID with load motion compensation for a valve-controlled cylinder, auto-tuned (seed 000, H(10))" author="actuator-fmus contributors" version="0.1.0" license="MIT OR Apache-2.0" generationTool="actuator-fmus 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="HydraulicForceController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
      <DisplayUnit name="%" factor="100"/>
    </Unit>
    <Unit name="1/(N.s)">
      <BaseUnit kg="-1" m="-1" s="1"/>
    </Unit>
    <Unit name="1/N">
      <BaseUnit kg="-1" m="-1" s="2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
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
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="cm3" factor="1000000"/>
      <DisplayUnit name="l" factor="1000"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="l/min" factor="60000"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
      <DisplayUnit name="arcmin" factor="3437.746770784939"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
      <DisplayUnit name="Hz" factor="0.15915494309189535"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
    <Unit name="s/N">
      <BaseUnit kg="-1" m="-1" s="3"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Dimensionless">
      <Real quantity="Dimensionless" unit="1"/>
    </SimpleType>
    <SimpleType name="ForceIntegralGain">
      <Real quantity="ForceIntegralGain" unit="1/(N.s)"/>
    </SimpleType>
    <SimpleType name="ForceToCommandGain">
      <Real quantity="ForceToCommandGain" unit="1/N"/>
    </SimpleType>
    <SimpleType name="Force">
      <Real quantity="Force" unit="N"/>
    </SimpleType>
    <SimpleType name="TranslationalDampingConstant">
      <Real quantity="TranslationalDampingConstant" unit="N.s/m"/>
    </SimpleType>
    <SimpleType name="TranslationalSpringConstant">
      <Real quantity="TranslationalSpringConstant" unit="N/m"/>
    </SimpleType>
    <SimpleType name="Pressure">
      <Real quantity="Pressure" unit="Pa"/>
    </SimpleType>
    <SimpleType name="Mass">
      <Real quantity="Mass" unit="kg"/>
    </SimpleType>
    <SimpleType name="Position">
      <Real quantity="Position" unit="m"/>
    </SimpleType>
    <SimpleType name="Velocity">
      <Real quantity="Velocity" unit="m/s"/>
    </SimpleType>
    <SimpleType name="Volume">
      <Real quantity="Volume" unit="m3"/>
    </SimpleType>
    <SimpleType name="VolumeFlowRate">
      <Real quantity="VolumeFlowRate" unit="m3/s"/>
    </SimpleType>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad"/>
    </SimpleType>
    <SimpleType name="AngularVelocity">
      <Real quantity="AngularVelocity" unit="rad/s"/>
    </SimpleType>
    <SimpleType name="Time">
      <Real quantity="Time" unit="s"/>
    </SimpleType>
    <SimpleType name="ForceDerivativeGain">
      <Real quantity="ForceDerivativeGain" unit="s/N"/>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: a call succeeded with a caveat"/>
    <Category name="logStatusError" description="Errors: a call was rejected or failed (always logged)"/>
    <Category name="logStatusFatal" description="Fatal errors: the instance cannot be used any more"/>
    <Category name="logAll" description="Every FMI call, for debugging (needs loggingOn)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="0.3" tolerance="1e-6" stepSize="1e-4"/>
  <ModelVariables>
    <ScalarVariable name="force_reference" valueReference="0" description="Desired load-cell force" causality="input" variability="continuous">
      <Real declaredType="Force" unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="force_measured" valueReference="1" description="Measured load-cell force F" causality="input" variability="continuous">
      <Real declaredType="Force" unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="position_measured" valueReference="2" description="Measured piston position x (for A_e and K_qe)" causality="input" variability="continuous">
      <Real declaredType="Position" unit="m" displayUnit="mm" start="0.04"/>
    </ScalarVariable>
    <ScalarVariable name="velocity_measured" valueReference="3" description="Measured piston velocity v (the load motion to compensate)" causality="input" variability="continuous">
      <Real declaredType="Velocity" unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="pressure_a_measured" valueReference="4" description="Measured chamber A pressure (for the valve flow gains)" causality="input" variability="continuous">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar" start="4875000"/>
    </ScalarVariable>
    <ScalarVariable name="pressure_b_measured" valueReference="5" description="Measured chamber B pressure (for the valve flow gains)" causality="input" variability="continuous">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar" start="8000000"/>
    </ScalarVariable>
    <ScalarVariable name="valve_command" valueReference="10" description="sat(PID(force error) + compensation_command) in [-1, 1], held over the step" causality="output" variability="discrete" initial="calculated">
      <Real declaredType="Dimensionless" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="compensation_command" valueReference="11" description="Load motion compensation c A_e v / K_qe, H(10)" causality="output" variability="discrete" initial="calculated">
      <Real declaredType="Dimensionless" unit="1"/>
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
    <ScalarVariable name="supply_pressure" valueReference="106" description="Supply pressure p_s, gauge" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar" start="1.6e7"/>
    </ScalarVariable>
    <ScalarVariable name="tank_pressure" valueReference="107" description="Tank (return) pressure p_t, gauge" causality="parameter" variability="fixed" initial="exact">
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
    <ScalarVariable name="load_mass" valueReference="112" description="Load mass M including the piston (seed 000 Fig. 5: 50 kg)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Mass" unit="kg" start="50" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="load_damping" valueReference="113" description="Viscous load and seal friction B (seed 000 Fig. 5: 700 N.s/m)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TranslationalDampingConstant" unit="N.s/m" start="700" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="load_stiffness" valueReference="114" description="Spring from the load to ground K_l, relaxed at position_start" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TranslationalSpringConstant" unit="N/m" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="position_start" valueReference="115" description="Initial piston position, within [0, stroke]" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Position" unit="m" displayUnit="mm" start="0.04" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="pressure_b_start" valueReference="116" description="Initial pressure in chamber B; chamber A starts at alpha * pressure_b_start so F(0) = 0" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar" start="8000000" min="-100000"/>
    </ScalarVariable>
    <ScalarVariable name="compensation_gain" valueReference="300" description="Load motion compensation gain c: 1 = nominal, 0 = off, 0.8 = 20 % under-, 1.2 = 20 % over-compensated" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Dimensionless" unit="1" start="1" min="0" max="10"/>
    </ScalarVariable>
    <ScalarVariable name="auto_tune" valueReference="301" description="Tune the PID at initialisation: fastest non-oscillatory response with PM &gt;= 60 deg on the controller's linearised plant" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="proportional_gain" valueReference="302" description="K_p when auto_tune is off" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="ForceToCommandGain" unit="1/N" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="integral_gain" valueReference="303" description="K_i when auto_tune is off" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="ForceIntegralGain" unit="1/(N.s)" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="derivative_gain" valueReference="304" description="K_d when auto_tune is off" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="ForceDerivativeGain" unit="s/N" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="derivative_filter_time" valueReference="305" description="Time constant T_f of the derivative filter when auto_tune is off" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="sample_period" valueReference="306" description="Controller period the gains are tuned for; a doStep of any other size is refused (fmi2Error), so set it to the master's communication step" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" displayUnit="ms" start="1e-4" min="1e-6" max="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="proportional_gain_used" valueReference="400" description="K_p in use" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="ForceToCommandGain" unit="1/N"/>
    </ScalarVariable>
    <ScalarVariable name="integral_gain_used" valueReference="401" description="K_i in use" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="ForceIntegralGain" unit="1/(N.s)"/>
    </ScalarVariable>
    <ScalarVariable name="derivative_gain_used" valueReference="402" description="K_d in use" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="ForceDerivativeGain" unit="s/N"/>
    </ScalarVariable>
    <ScalarVariable name="derivative_filter_time_used" valueReference="403" description="T_f in use" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Time" unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="phase_margin" valueReference="404" description="Phase margin of the tuned sampled loop on the controller's model (NaN when auto_tune is off)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Angle" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="gain_margin" valueReference="405" description="Gain margin of the tuned loop: smallest 1/|L| at its phase crossovers below |L| = 1 (inf if none, NaN when auto_tune is off)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Dimensionless" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="gain_reduction_margin" valueReference="408" description="Factor by which the loop gain may fall before a conditionally stable tuned loop goes unstable: |L| at its phase crossovers above |L| = 1 (a load spring makes them; inf if none, NaN when auto_tune is off)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Dimensionless" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="crossover_frequency" valueReference="406" description="Gain crossover of the tuned loop" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="predicted_settling_time" valueReference="407" description="2 % settling time of the tuned linear loop's step response" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Time" unit="s" displayUnit="ms"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7" dependencies="1 2 3 4 5 6 9 10 11 12 13 14 15 17 18 19 20 21 22 24 25 26 27 32"/>
      <Unknown index="8" dependencies="3 4 5 6 9 10 11 12 13 15 17 18 26"/>
      <Unknown index="33" dependencies="9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="34" dependencies="9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="35" dependencies="9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="36" dependencies="9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="37" dependencies="9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="38" dependencies="9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="39" dependencies="9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="40" dependencies="9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="41" dependencies="9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
