<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ElectricActuator" guid="{3054fc78-fcf7-50d0-b638-a756b533aa70}" description="DC motor driving an inertial load through an elastic harmonic drive (HyQ HAA joint, seed 000), with current loop, amplifier limits, catalogue stiffness, hysteresis, friction, mesh efficiency and heating" author="actuator-fmus contributors" version="0.1.0" license="MIT OR Apache-2.0" generationTool="actuator-fmus 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="ElectricActuator" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
      <DisplayUnit name="%" factor="100"/>
    </Unit>
    <Unit name="1/K">
      <BaseUnit K="-1"/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="H">
      <BaseUnit kg="1" m="2" s="-2" A="-2"/>
      <DisplayUnit name="mH" factor="1000"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
      <DisplayUnit name="degC" factor="1" offset="-273.15"/>
    </Unit>
    <Unit name="K/W">
      <BaseUnit kg="-1" m="-2" s="3" K="1"/>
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
    <Unit name="V.s/rad">
      <BaseUnit kg="1" m="2" s="-2" A="-1" rad="-1"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
      <DisplayUnit name="kW" factor="0.001"/>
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
    <SimpleType name="LinearTemperatureCoefficient">
      <Real quantity="LinearTemperatureCoefficient" unit="1/K"/>
    </SimpleType>
    <SimpleType name="Current">
      <Real quantity="Current" unit="A"/>
    </SimpleType>
    <SimpleType name="Inductance">
      <Real quantity="Inductance" unit="H"/>
    </SimpleType>
    <SimpleType name="Frequency">
      <Real quantity="Frequency" unit="Hz"/>
    </SimpleType>
    <SimpleType name="ThermodynamicTemperature">
      <Real quantity="ThermodynamicTemperature" unit="K"/>
    </SimpleType>
    <SimpleType name="ThermalResistance">
      <Real quantity="ThermalResistance" unit="K/W"/>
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
    <SimpleType name="Power">
      <Real quantity="Power" unit="W"/>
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
    <SimpleType name="DriveMode">
      <Enumeration>
        <Item name="voltage" value="1" description="The voltage input drives the winding, clamped to voltage_limit (seed 000)"/>
        <Item name="current" value="2" description="current_reference drives the winding through the current loop"/>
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
    <ScalarVariable name="voltage" valueReference="0" description="Motor voltage V (drive_mode voltage); clamped to [-voltage_limit, voltage_limit]; positive turns the load in the positive direction" causality="input" variability="continuous">
      <Real declaredType="Voltage" unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="external_torque" valueReference="1" description="External torque on the load, positive in the positive direction" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="current_reference" valueReference="2" description="Current reference I_ref of the amplifier (drive_mode current; ignored in voltage mode)" causality="input" variability="continuous">
      <Real declaredType="Current" unit="A" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="torque" valueReference="10" description="Torque transmitted to the load T_tr = T_k(phi) + T_d; without effects K_te (theta_m / N - theta_l), seed 000 H(17)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="angle" valueReference="11" description="Load (joint) angle theta_l; 0 at the start" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="angular_velocity" valueReference="12" description="Load (joint) angular velocity theta_l'" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="motor_angle" valueReference="13" description="Rotor angle theta_m = N (theta_l + phi), before the gear; 0 at the start" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="motor_velocity" valueReference="14" description="Rotor angular velocity theta_m', before the gear" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="current" valueReference="15" description="Motor current I; with L = 0 in voltage mode (V_a - K_w theta_m') / R(T_w), with the inputs held over the last step" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Current" unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="applied_voltage" valueReference="16" description="Voltage V_a the amplifier puts on the winding (after its voltage and current limits)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Voltage" unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="motor_torque" valueReference="17" description="Electromagnetic torque K_i I, motor side" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m" displayUnit="N.cm"/>
    </ScalarVariable>
    <ScalarVariable name="friction_torque" valueReference="18" description="Input-side friction T_f plus the mesh loss, motor side (viscous motor_damping not included)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m" displayUnit="N.cm"/>
    </ScalarVariable>
    <ScalarVariable name="torsion" valueReference="19" description="Harmonic-drive torsion phi = theta_m / N - theta_l, load side" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad" displayUnit="arcmin"/>
    </ScalarVariable>
    <ScalarVariable name="winding_temperature" valueReference="20" description="Winding temperature T_w (thermal node 1)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC"/>
    </ScalarVariable>
    <ScalarVariable name="housing_temperature" valueReference="21" description="Housing temperature (thermal node 2)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC"/>
    </ScalarVariable>
    <ScalarVariable name="copper_loss" valueReference="22" description="Copper loss I^2 R(T_w)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Power" unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="electrical_power" valueReference="23" description="Electrical power into the winding V_a I" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Power" unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="mechanical_power" valueReference="24" description="Mechanical power delivered to the load T_tr theta_l'" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Power" unit="W"/>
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
    <ScalarVariable name="winding_inductance" valueReference="120" description="Terminal inductance L: L I' = V_a - R(T_w) I - K_w theta_m'; 0 = algebraic current (seed 000)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Inductance" unit="H" displayUnit="mH" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="drive_mode" valueReference="121" description="Amplifier mode: voltage (the voltage input, seed 000) or current (current_reference through the current loop)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="DriveMode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="current_loop_bandwidth" valueReference="122" description="Current-loop bandwidth f_c (current mode, L &gt; 0): K_p = 2 pi f_c L, K_i = 2 pi f_c R" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Frequency" unit="Hz" start="2000" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="current_limit" valueReference="123" description="Amplifier peak current I_max: |I| &lt;= I_max in both modes; 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Current" unit="A" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="torque_t1" valueReference="124" description="Harmonic-drive limit torque T1 of stiffness region 1 (K1 = transmission_stiffness); 0 = one linear region" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="torque_t2" valueReference="125" description="Harmonic-drive limit torque T2 &gt; T1 of stiffness region 2" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="stiffness_k2" valueReference="126" description="Torsional stiffness K2 between T1 and T2, load side" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad" start="27000" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="stiffness_k3" valueReference="127" description="Torsional stiffness K3 beyond T2, load side" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad" start="27000" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="hysteresis_loss" valueReference="128" description="Hysteresis loss theta_h: width at zero torque of the torque-torsion loop (Dahl element); 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" displayUnit="arcmin" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="no_load_running_torque" valueReference="129" description="No-load running torque T_nl at the input (motor side): the Coulomb level of the friction" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" displayUnit="N.cm" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="no_load_starting_torque" valueReference="130" description="No-load starting torque T_st &gt;= T_nl at the input (motor side): the breakaway friction" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" displayUnit="N.cm" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="breakaway_velocity" valueReference="131" description="Motor velocity w_brk at which friction peaks at no_load_starting_torque" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" unit="rad/s" start="1" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="gear_efficiency" valueReference="132" description="Mesh efficiency eta in (0, 1], both ways (LossyGear): 1 = lossless" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Dimensionless" unit="1" start="1" min="2.2250738585072014e-308" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="thermal_resistance_winding_housing" valueReference="133" description="Thermal resistance R_th1 from winding to housing" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="ThermalResistance" unit="K/W" start="3.14" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="thermal_resistance_housing_ambient" valueReference="134" description="Thermal resistance R_th2 from housing to ambient" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="ThermalResistance" unit="K/W" start="32.7" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="winding_thermal_time_constant" valueReference="135" description="Thermal time constant tau_w of the winding: C_w = tau_w / R_th1" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" start="98" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="housing_thermal_time_constant" valueReference="136" description="Thermal time constant tau_h of the housing: C_h = tau_h / R_th2" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" start="4680" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="ambient_temperature" valueReference="137" description="Ambient temperature; both thermal nodes start at it" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="298.15" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="resistance_temperature_coefficient" valueReference="138" description="alpha: R(T_w) = resistance (1 + alpha (T_w - 298.15 K)); copper 3.93e-3; 0 = fixed resistance" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="LinearTemperatureCoefficient" unit="1/K" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="max_winding_temperature" valueReference="139" description="Winding temperature limit: a warning is logged once when the winding crosses it" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="428.15" min="2.2250738585072014e-308"/>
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
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies="1"/>
      <Unknown index="10" dependencies="1 30"/>
      <Unknown index="11" dependencies="1"/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies="46"/>
      <Unknown index="15" dependencies="46"/>
      <Unknown index="16" dependencies="1"/>
      <Unknown index="17" dependencies="1"/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="49" dependencies="19 23 25 26"/>
      <Unknown index="50" dependencies="19 20 21 27"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
