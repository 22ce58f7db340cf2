<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SeaImpedanceController" guid="{27d1d484-4134-53b0-aba7-f0a33cc9a7a6}" description="Cascaded impedance and torque controller of a series elastic actuator with critically damped gains (seed 002)" author="actuator-fmus contributors" version="0.1.0" license="MIT OR Apache-2.0" generationTool="actuator-fmus 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="SeaImpedanceController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
      <DisplayUnit name="%" factor="100"/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="A.s/(N.m)">
      <BaseUnit kg="-1" m="-2" s="3" A="1"/>
    </Unit>
    <Unit name="A/(N.m)">
      <BaseUnit kg="-1" m="-2" s="2" A="1"/>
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
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
      <DisplayUnit name="arcmin" factor="3437.746770784939"/>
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
    <SimpleType name="Current">
      <Real quantity="Current" unit="A"/>
    </SimpleType>
    <SimpleType name="TorqueRateToCurrentGain">
      <Real quantity="TorqueRateToCurrentGain" unit="A.s/(N.m)"/>
    </SimpleType>
    <SimpleType name="TorqueToCurrentGain">
      <Real quantity="TorqueToCurrentGain" unit="A/(N.m)"/>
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
    <SimpleType name="MomentOfInertia">
      <Real quantity="MomentOfInertia" unit="kg.m2"/>
    </SimpleType>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad"/>
    </SimpleType>
    <SimpleType name="Time">
      <Real quantity="Time" unit="s"/>
    </SimpleType>
    <SimpleType name="GainMode">
      <Enumeration>
        <Item name="critically_damped" value="1" description="K_q, B_q, K_t, B_t from natural_frequency by S(15)-(17), scaled by gain_scale (S(18))"/>
        <Item name="manual" value="2" description="stiffness_gain, damping_gain, torque_gain, torque_derivative_gain as given"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: a call succeeded with a caveat"/>
    <Category name="logStatusError" description="Errors: a call was rejected or failed (always logged)"/>
    <Category name="logStatusFatal" description="Fatal errors: the instance cannot be used any more"/>
    <Category name="logAll" description="Every FMI call, for debugging (needs loggingOn)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="0.5" tolerance="1e-6" stepSize="1e-4"/>
  <ModelVariables>
    <ScalarVariable name="joint_angle_reference" valueReference="0" description="Desired joint angle q_des" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="joint_angle_measured" valueReference="1" description="Measured joint angle q_j" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="spring_torque_measured" valueReference="2" description="Measured spring torque tau_k" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="motor_current" valueReference="10" description="Motor current command i_m, held over the communication step" causality="output" variability="discrete" initial="calculated">
      <Real declaredType="Current" unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="torque_command" valueReference="11" description="Desired torque tau_des of the impedance loop, S(13)" causality="output" variability="discrete" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="natural_frequency" valueReference="100" description="Natural frequency f_n of the critically damped closed loop, S(16)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Frequency" unit="Hz" start="14" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="gain_scale" valueReference="101" description="Gain scale GS of S(18): torque gains times GS, impedance gains divided by GS" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Dimensionless" unit="1" start="1" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="gain_mode" valueReference="102" description="How the gains are chosen: critically damped from natural_frequency, or manual" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="GainMode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="stiffness_gain" valueReference="103" description="Manual virtual stiffness K_q (gain_mode = manual)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad" start="83" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="damping_gain" valueReference="104" description="Manual virtual damping B_q (gain_mode = manual)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="0.76" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="torque_gain" valueReference="105" description="Manual torque-loop proportional gain K_t (gain_mode = manual)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TorqueToCurrentGain" unit="A/(N.m)" start="1.8" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="torque_derivative_gain" valueReference="106" description="Manual torque-loop derivative gain B_t (gain_mode = manual)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TorqueRateToCurrentGain" unit="A.s/(N.m)" start="0.067" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="velocity_filter_frequency" valueReference="110" description="Corner f_qd of the joint-velocity low-pass filter Q_qd" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Frequency" unit="Hz" start="50" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="torque_derivative_filter_frequency" valueReference="111" description="Corner f_td of the torque-error-derivative low-pass filter Q_td" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Frequency" unit="Hz" start="100" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="torque_feedback_delay" valueReference="112" description="Delay T_t of the spring-torque feedback" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" displayUnit="ms" start="5e-4" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="stiffness_feedback_delay" valueReference="113" description="Delay T_qs of the joint-angle feedback of the stiffness loop" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" displayUnit="ms" start="5e-4" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="damping_feedback_delay" valueReference="114" description="Delay T_qd of the joint-velocity feedback of the damping loop" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" displayUnit="ms" start="5e-4" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="motor_inertia" valueReference="120" description="Motor and drivetrain inertia I_m reflected to the joint (times N^2); must be positive" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="MomentOfInertia" unit="kg.m2" start="0.2223" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="motor_damping" valueReference="121" description="Viscous motor and drivetrain friction b_m reflected to the joint (times N^2)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="1.383" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="spring_stiffness" valueReference="122" description="Series spring stiffness k in joint coordinates; must be positive" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad" start="219" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="joint_inertia" valueReference="123" description="Joint (load-side) inertia I_j; must be positive" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="MomentOfInertia" unit="kg.m2" start="0.014" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="joint_damping" valueReference="124" description="Viscous joint friction b_j" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="0.0959" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="current_gain" valueReference="125" description="Current-to-joint-torque gain beta = eta N k_tau, seed 002 S(8); must be positive" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TorqueConstant" unit="N.m/A" start="5.134" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="stiffness_gain_used" valueReference="200" description="K_q in use" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="damping_gain_used" valueReference="201" description="B_q in use" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad"/>
    </ScalarVariable>
    <ScalarVariable name="torque_gain_used" valueReference="202" description="K_t in use" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="TorqueToCurrentGain" unit="A/(N.m)"/>
    </ScalarVariable>
    <ScalarVariable name="torque_derivative_gain_used" valueReference="203" description="B_t in use" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="TorqueRateToCurrentGain" unit="A.s/(N.m)"/>
    </ScalarVariable>
    <ScalarVariable name="phase_margin" valueReference="204" description="Outer-loop phase margin on the controller's model, with its filters and delays" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Angle" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4" dependencies="1 2 3 6 7 8 18 19 20 21 22 23"/>
      <Unknown index="5" dependencies="1 2 6 7 8 18 19 20 21 22"/>
      <Unknown index="24" dependencies="6 7 8 18 19 20 21 22"/>
      <Unknown index="25" dependencies="6 7 8 18 19 20 21 22"/>
      <Unknown index="26" dependencies="6 7 8 18 19 20 21 22 23"/>
      <Unknown index="27" dependencies="6 7 8 18 19 20 21 22 23"/>
      <Unknown index="28" dependencies="6 7 8 13 14 15 16 17 18 19 20 21 22"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
