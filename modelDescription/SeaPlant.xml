<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SeaPlant" guid="{9e17b61b-313b-5172-b4b1-b44274e2322d}" description="Series elastic actuator in joint coordinates: motor, spring and joint inertia (UT-SEA, seed 002)" author="actuator-fmus contributors" version="0.1.0" license="MIT OR Apache-2.0" generationTool="actuator-fmus 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="SeaPlant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="A">
      <BaseUnit A="1"/>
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
  </UnitDefinitions>
  <TypeDefinitions>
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
  <DefaultExperiment startTime="0" stopTime="1" tolerance="1e-7" stepSize="1e-4"/>
  <ModelVariables>
    <ScalarVariable name="motor_current" valueReference="0" description="Motor current i_m; the motor torque in joint coordinates is beta i_m" causality="input" variability="continuous">
      <Real declaredType="Current" unit="A" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="external_torque" valueReference="1" description="External torque tau_ext on the joint, positive accelerates q_j positively" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="spring_torque" valueReference="10" description="Spring torque tau_k = k (q_m - q_j), seed 002 S(1); the torque sensor reading" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="joint_angle" valueReference="11" description="Joint (load-side) angle q_j" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="joint_velocity" valueReference="12" description="Joint (load-side) angular velocity q_j'" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="motor_angle" valueReference="13" description="Motor angle q_m in joint coordinates (rotor angle divided by the gear ratio N)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="motor_velocity" valueReference="14" description="Motor angular velocity q_m' in joint coordinates" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="motor_inertia" valueReference="100" description="Motor and drivetrain inertia I_m reflected to the joint (times N^2); must be positive" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="MomentOfInertia" unit="kg.m2" start="0.2223" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="motor_damping" valueReference="101" description="Viscous motor and drivetrain friction b_m reflected to the joint (times N^2)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="1.383" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="spring_stiffness" valueReference="102" description="Series spring stiffness k in joint coordinates; must be positive" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad" start="219" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="joint_inertia" valueReference="103" description="Joint (load-side) inertia I_j; must be positive" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="MomentOfInertia" unit="kg.m2" start="0.014" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="joint_damping" valueReference="104" description="Viscous joint friction b_j" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="0.0959" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="current_gain" valueReference="105" description="Current-to-joint-torque gain beta = eta N k_tau, seed 002 S(8); must be positive" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TorqueConstant" unit="N.m/A" start="5.134" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="motor_angle_start" valueReference="106" description="Initial motor angle q_m(0); the motor starts at rest" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="joint_angle_start" valueReference="107" description="Initial joint angle q_j(0); the joint starts at rest, the spring at k (q_m(0) - q_j(0))" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="current_limit" valueReference="120" description="Amplifier current limit I_max: motor_current is clamped to +-I_max; 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Current" unit="A" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="coulomb_friction" valueReference="121" description="Coulomb friction torque T_C at the motor in joint coordinates (smooth Stribeck curve, as ElectricActuator's input-side friction); 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="breakaway_friction" valueReference="122" description="Breakaway (static) friction torque T_brk &gt;= coulomb_friction at the motor, reached at breakaway_velocity; 0 with coulomb_friction 0 = no friction" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="breakaway_velocity" valueReference="123" description="Motor velocity (joint coordinates) at which the friction peaks at breakaway_friction" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="deg/s" start="0.01" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="spring_damping" valueReference="124" description="Damping b_k in parallel with the spring: k (q_m - q_j) + b_k (q_m' - q_j') acts on the joint and, opposite, on the motor; spring_torque stays k (q_m - q_j); 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="0" min="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies="10 14 15"/>
      <Unknown index="4" dependencies="15"/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies="14"/>
      <Unknown index="7" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
