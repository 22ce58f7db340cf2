<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="LoadMass" guid="{36d643bc-3cc8-58e7-97d3-842f2d3941e9}" description="One-degree-of-freedom mass with spring and damper for a cylinder's rod port, integrated exactly" author="actuator-fmus contributors" version="0.1.0" license="MIT OR Apache-2.0" generationTool="actuator-fmus 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="LoadMass" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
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
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Force">
      <Real quantity="Force" unit="N"/>
    </SimpleType>
    <SimpleType name="TranslationalDampingConstant">
      <Real quantity="TranslationalDampingConstant" unit="N.s/m"/>
    </SimpleType>
    <SimpleType name="TranslationalSpringConstant">
      <Real quantity="TranslationalSpringConstant" unit="N/m"/>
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
    <SimpleType name="Acceleration">
      <Real quantity="Acceleration" unit="m/s2"/>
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
    <ScalarVariable name="force" valueReference="0" description="Force F of the rod port on the mass (HydraulicCylinder.force), positive accelerates x positively" causality="input" variability="continuous">
      <Real declaredType="Force" unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="external_force" valueReference="1" description="Any other external force F_ext on the mass (gravity, contact), positive accelerates x positively" causality="input" variability="continuous">
      <Real declaredType="Force" unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="position" valueReference="10" description="Position x of the mass (HydraulicCylinder.rod_position)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Position" unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="velocity" valueReference="11" description="Velocity v = x' of the mass (HydraulicCylinder.rod_velocity)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Velocity" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="acceleration" valueReference="12" description="Acceleration x'' = (F + F_ext - B v - K (x - x_0)) / M at the current inputs" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Acceleration" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="mass" valueReference="100" description="Moving mass M (seed 000 Fig. 5: 50 kg, as HydraulicActuator's load_mass)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Mass" unit="kg" start="50" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="damping" valueReference="101" description="Viscous damping B (as HydraulicActuator's load_damping)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TranslationalDampingConstant" unit="N.s/m" start="700" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="stiffness" valueReference="102" description="Spring stiffness K towards position_start; 0 = no spring" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TranslationalSpringConstant" unit="N/m" displayUnit="N/mm" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="position_start" valueReference="103" description="Initial position x_0, also the spring's rest position; the mass starts at rest" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Position" unit="m" displayUnit="mm" start="0.04"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies="1 2"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies="9"/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies="1 2 6"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
