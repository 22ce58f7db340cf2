<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ElectricTorqueController" guid="{bd67bfea-7549-51e9-b34f-c54569e56943}" description="Torque PID with load motion compensation for a geared DC motor, auto-tuned (seed 000, H(11))" author="actuator-fmus contributors" version="0.1.0" license="MIT OR Apache-2.0" generationTool="actuator-fmus 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="ElectricTorqueController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
      <DisplayUnit name="%" factor="100"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="N.cm" factor="100"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.m/A">
      <BaseUnit kg="1" m="2" s="-2" A="-1"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="V.s/(N.m)">
      <BaseUnit A="-1"/>
    </Unit>
    <Unit name="V.s/rad">
      <BaseUnit kg="1" m="2" s="-2" A="-1" rad="-1"/>
    </Unit>
    <Unit name="V/(N.m)">
      <BaseUnit s="-1" A="-1"/>
    </Unit>
    <Unit name="V/(N.m.s)">
      <BaseUnit s="-2" A="-1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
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
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Dimensionless">
      <Real quantity="Dimensionless" unit="1"/>
    </SimpleType>
    <SimpleType name="Frequency">
      <Real quantity="Frequency" unit="Hz"/>
    </SimpleType>
    <SimpleType name="Torque">
      <Real quantity="Torque" unit="N.m"/>
    </SimpleType>
    <SimpleType name="RotationalDampingConstant">
      <Real quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
    </SimpleType>
    <SimpleType name="TorqueConstant">
      <Real quantity="TorqueConstant" unit="N.m/A"/>
    </SimpleType>
    <SimpleType name="RotationalSpringConstant">
      <Real quantity="RotationalSpringConstant" unit="N.m/rad"/>
    </SimpleType>
    <SimpleType name="Resistance">
      <Real quantity="Resistance" unit="Ohm"/>
    </SimpleType>
    <SimpleType name="Voltage">
      <Real quantity="Voltage" unit="V"/>
    </SimpleType>
    <SimpleType name="TorqueDerivativeGain">
      <Real quantity="TorqueDerivativeGain" unit="V.s/(N.m)"/>
    </SimpleType>
    <SimpleType name="ElectricalTorqueConstant">
      <Real quantity="ElectricalTorqueConstant" unit="V.s/rad"/>
    </SimpleType>
    <SimpleType name="TorqueToVoltageGain">
      <Real quantity="TorqueToVoltageGain" unit="V/(N.m)"/>
    </SimpleType>
    <SimpleType name="TorqueIntegralGain">
      <Real quantity="TorqueIntegralGain" unit="V/(N.m.s)"/>
    </SimpleType>
    <SimpleType name="MomentOfInertia">
      <Real quantity="MomentOfInertia" unit="kg.m2"/>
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
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: a call succeeded with a caveat"/>
    <Category name="logStatusError" description="Errors: a call was rejected or failed (always logged)"/>
    <Category name="logStatusFatal" description="Fatal errors: the instance cannot be used any more"/>
    <Category name="logAll" description="Every FMI call, for debugging (needs loggingOn)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="0.3" tolerance="1e-6" stepSize="1e-4"/>
  <ModelVariables>
    <ScalarVariable name="torque_reference" valueReference="0" description="Desired load torque" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="torque_measured" valueReference="1" description="Measured load torque T_l" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="velocity_measured" valueReference="2" description="Measured load angular velocity w_l (the load motion to compensate)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="voltage" valueReference="10" description="sat(PID(torque error) + compensation_voltage) within +-voltage_limit, held over the step" causality="output" variability="discrete" initial="calculated">
      <Real declaredType="Voltage" unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="compensation_voltage" valueReference="11" description="Load motion compensation of H(11): c (N R / K_i)(K_i K_w / R + B_m) w_l [+ (N R / K_i) J_m a_l]" causality="output" variability="discrete" initial="calculated">
      <Real declaredType="Voltage" unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="include_acceleration_term" valueReference="310" description="Add the J_m a_l term of H(11), a_l from a filtered derivative of velocity_measured (seed 000: negligible)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="acceleration_filter_frequency" valueReference="311" description="Corner of the low-pass filter on the derivative of velocity_measured" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Frequency" unit="Hz" start="100" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="gear_ratio" valueReference="100" description="Harmonic-drive reduction ratio N, motor turns per load turn (seed 000: 100)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Dimensionless" unit="1" start="100" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="transmission_stiffness" valueReference="101" description="Torsional stiffness K_te of the transmission, load side (seed 000: 2.7e4 N.m/rad)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad" start="27000" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="motor_inertia" valueReference="102" description="Rotor inertia J_m, motor side" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="MomentOfInertia" unit="kg.m2" start="4e-5" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="motor_damping" valueReference="103" description="Viscous friction B_m of rotor and gear box, motor side" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="1e-4" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="torque_constant" valueReference="104" description="Motor torque constant K_i" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TorqueConstant" unit="N.m/A" start="0.1" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="back_emf_constant" valueReference="105" description="Motor back-emf constant K_w" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="ElectricalTorqueConstant" unit="V.s/rad" start="0.1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="resistance" valueReference="106" description="Winding resistance R" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Resistance" unit="Ohm" start="1" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="voltage_limit" valueReference="107" description="Supply voltage: the voltage input is clamped to plus or minus this value" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Voltage" unit="V" start="48" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="load_inertia" valueReference="108" description="Load inertia J_l, load side (seed 000 Fig. 6: 1 kg.m2)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="MomentOfInertia" unit="kg.m2" start="1" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="load_damping" valueReference="109" description="Viscous load damping B_l, load side (seed 000 Fig. 6: 1 N.m.s/rad)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="compensation_gain" valueReference="300" description="Load motion compensation gain c: 1 = nominal, 0 = off, 0.8 = 20 % under-, 1.2 = 20 % over-compensated" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Dimensionless" unit="1" start="1" min="0" max="10"/>
    </ScalarVariable>
    <ScalarVariable name="auto_tune" valueReference="301" description="Tune the PID at initialisation: fastest non-oscillatory response with PM &gt;= 60 deg on the controller's linearised plant" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="proportional_gain" valueReference="302" description="K_p when auto_tune is off" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TorqueToVoltageGain" unit="V/(N.m)" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="integral_gain" valueReference="303" description="K_i when auto_tune is off" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TorqueIntegralGain" unit="V/(N.m.s)" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="derivative_gain" valueReference="304" description="K_d when auto_tune is off" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TorqueDerivativeGain" unit="V.s/(N.m)" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="derivative_filter_time" valueReference="305" description="Time constant T_f of the derivative filter when auto_tune is off" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="sample_period" valueReference="306" description="Controller period the gains are tuned for; a doStep of any other size is refused (fmi2Error), so set it to the master's communication step" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" displayUnit="ms" start="1e-4" min="1e-6" max="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="proportional_gain_used" valueReference="400" description="K_p in use" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="TorqueToVoltageGain" unit="V/(N.m)"/>
    </ScalarVariable>
    <ScalarVariable name="integral_gain_used" valueReference="401" description="K_i in use" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="TorqueIntegralGain" unit="V/(N.m.s)"/>
    </ScalarVariable>
    <ScalarVariable name="derivative_gain_used" valueReference="402" description="K_d in use" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="TorqueDerivativeGain" unit="V.s/(N.m)"/>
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
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4" dependencies="1 2 3 8 9 10 11 12 13 14 16 17 18 19 24"/>
      <Unknown index="5" dependencies="3 8 11 12 13 14 18"/>
      <Unknown index="25" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="26" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="27" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="28" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="29" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="30" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="31" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="32" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="33" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
