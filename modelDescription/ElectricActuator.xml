<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ElectricActuator" guid="{c8a89030-362a-5a0a-b862-43f7e031f0a2}" description="DC motor driving an inertial load through an elastic harmonic drive (HyQ HAA joint, seed 000)" author="actuator-fmus contributors" version="0.1.0" license="MIT OR Apache-2.0" generationTool="actuator-fmus 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="ElectricActuator" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
      <DisplayUnit name="%" factor="100"/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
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
    <Unit name="V.s/rad">
      <BaseUnit kg="1" m="2" s="-2" A="-1" rad="-1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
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
    <SimpleType name="Current">
      <Real quantity="Current" unit="A"/>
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
    <SimpleType name="ElectricalTorqueConstant">
      <Real quantity="ElectricalTorqueConstant" unit="V.s/rad"/>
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
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: a call succeeded with a caveat"/>
    <Category name="logStatusError" description="Errors: a call was rejected or failed (always logged)"/>
    <Category name="logStatusFatal" description="Fatal errors: the instance cannot be used any more"/>
    <Category name="logAll" description="Every FMI call, for debugging (needs loggingOn)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="0.3" tolerance="1e-7" stepSize="1e-4"/>
  <ModelVariables>
    <ScalarVariable name="voltage" valueReference="0" description="Motor voltage V; clamped to [-voltage_limit, voltage_limit]; positive turns the load in the positive direction" causality="input" variability="continuous">
      <Real declaredType="Voltage" unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="external_torque" valueReference="1" description="External torque on the load, positive in the positive direction" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="torque" valueReference="10" description="Torque transmitted to the load T_l = K_te (theta_m / N - theta_l), seed 000 H(17)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="angle" valueReference="11" description="Load (joint) angle theta_l; 0 at the start" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="angular_velocity" valueReference="12" description="Load (joint) angular velocity theta_l'" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="motor_angle" valueReference="13" description="Rotor angle theta_m, before the gear; 0 at the start" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="motor_velocity" valueReference="14" description="Rotor angular velocity theta_m', before the gear" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="current" valueReference="15" description="Motor current I = (V - K_w theta_m') / R with the voltage held over the last step" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Current" unit="A"/>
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
    <ScalarVariable name="stall_torque" valueReference="200" description="Load torque with the motor stalled at voltage_limit, N K_i V_max / R" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="resonance_frequency" valueReference="201" description="Undamped transmission resonance sqrt(K_te (J_m N^2 + J_l) / (J_m N^2 J_l))" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies="1 15"/>
      <Unknown index="19" dependencies="9 13 15 16"/>
      <Unknown index="20" dependencies="9 10 11 17"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
