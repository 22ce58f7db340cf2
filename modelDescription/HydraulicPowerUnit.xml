<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="HydraulicPowerUnit" guid="{af075192-3a87-52f5-b7be-ecc88432c12b}" description="Hydraulic power unit: constant-flow pump, relief valve, gas accumulator and supply line" author="actuator-fmus contributors" version="0.1.0" license="MIT OR Apache-2.0" generationTool="actuator-fmus 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="HydraulicPowerUnit" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
      <DisplayUnit name="%" factor="100"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="kJ" factor="0.001"/>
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
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Dimensionless">
      <Real quantity="Dimensionless" unit="1"/>
    </SimpleType>
    <SimpleType name="Energy">
      <Real quantity="Energy" unit="J"/>
    </SimpleType>
    <SimpleType name="Pressure">
      <Real quantity="Pressure" unit="Pa"/>
    </SimpleType>
    <SimpleType name="Power">
      <Real quantity="Power" unit="W"/>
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
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: a call succeeded with a caveat"/>
    <Category name="logStatusError" description="Errors: a call was rejected or failed (always logged)"/>
    <Category name="logStatusFatal" description="Fatal errors: the instance cannot be used any more"/>
    <Category name="logAll" description="Every FMI call, for debugging (needs loggingOn)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="0.3" tolerance="1e-7" stepSize="1e-4"/>
  <ModelVariables>
    <ScalarVariable name="supply_flow" valueReference="0" description="Flow Q_demand drawn from the supply line (HydraulicActuator.supply_flow)" causality="input" variability="continuous">
      <Real declaredType="VolumeFlowRate" unit="m3/s" displayUnit="l/min" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="supply_pressure" valueReference="10" description="Supply pressure p_s, gauge (to HydraulicActuator.supply_pressure); held at -1 bar while a cavity is open" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="relief_flow" valueReference="11" description="Flow through the relief valve to tank, Q_r = K_r max(0, p_s - p_r)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="VolumeFlowRate" unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <ScalarVariable name="accumulator_oil_volume" valueReference="12" description="Oil in the accumulator, V_oil = V_0 (1 - (P_0/P_s)^(1/n)) above the precharge, else 0" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Volume" unit="m3" displayUnit="l"/>
    </ScalarVariable>
    <ScalarVariable name="pump_power" valueReference="13" description="Hydraulic power of the pump, p_s Q_pump" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Power" unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="stored_energy" valueReference="14" description="Energy stored from 0 gauge: V_line p_s^2/(2 beta) in the line's oil plus (P_s V_gas - P_0 V_0)/(n - 1) - p_atm V_oil in the gas" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="cavity_volume" valueReference="15" description="Cavity in the supply line at the -1 bar floor: demand beyond the pump's delivery met from the void, V_cav' = Q_demand + Q_r - Q_pump, refilled before the pressure rises" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Volume" unit="m3" displayUnit="cm3"/>
    </ScalarVariable>
    <ScalarVariable name="pump_flow" valueReference="100" description="Pump delivery Q_pump (constant speed, fixed displacement)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="VolumeFlowRate" unit="m3/s" displayUnit="l/min" start="1.6667e-4" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="relief_pressure" valueReference="101" description="Cracking pressure p_r of the relief valve, gauge" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar" start="1.6e7" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="relief_flow_gain" valueReference="102" description="Relief valve flow gain K_r: Q_r = K_r max(0, p_s - p_r)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="FlowPressureCoefficient" unit="m3/(s.Pa)" displayUnit="l/(min.bar)" start="1e-9" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="line_volume" valueReference="103" description="Oil volume V_line of the supply line (pump outlet to the consumer)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Volume" unit="m3" displayUnit="l" start="1e-4" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="accumulator_volume" valueReference="104" description="Accumulator size V_0: gas volume at and below the precharge; 0 = no accumulator" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Volume" unit="m3" displayUnit="l" start="5e-4" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="precharge_pressure" valueReference="105" description="Gas precharge, gauge: P_0 = precharge_pressure + 101325 Pa absolute" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar" start="1e7" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="polytropic_exponent" valueReference="106" description="Polytropic exponent n of the gas: P V_gas^n constant; 1 isothermal, 1.4 adiabatic nitrogen" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Dimensionless" unit="1" start="1.4" min="1" max="2"/>
    </ScalarVariable>
    <ScalarVariable name="bulk_modulus" valueReference="107" description="Bulk modulus beta of the oil in the line" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar" start="1.3e9" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="supply_pressure_start" valueReference="200" description="Initial supply pressure: the steady value with no demand, p_r + Q_pump/K_r" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real declaredType="Pressure" unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies="8 9 10"/>
      <Unknown index="3" dependencies="8 10"/>
      <Unknown index="4" dependencies="8 9 10 12 13 14"/>
      <Unknown index="5" dependencies="8 9 10"/>
      <Unknown index="6" dependencies="8 9 10 11 12 13 14 15"/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="16" dependencies="8 9 10"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
