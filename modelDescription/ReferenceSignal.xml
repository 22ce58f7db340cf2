<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ReferenceSignal" guid="{edf25aa4-1440-589a-a25e-1fde335da4c2}" description="Reference signal for closed-loop experiments: step, ramp, sine, linear chirp or rectangular impulse" author="actuator-fmus contributors" version="0.1.0" license="MIT OR Apache-2.0" generationTool="actuator-fmus 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="ReferenceSignal" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Frequency">
      <Real quantity="Frequency" unit="Hz"/>
    </SimpleType>
    <SimpleType name="Time">
      <Real quantity="Time" unit="s"/>
    </SimpleType>
    <SimpleType name="SignalShape">
      <Enumeration>
        <Item name="step" value="1" description="offset + amplitude from start_time on"/>
        <Item name="ramp" value="2" description="rises linearly by amplitude over duration from start_time, then holds"/>
        <Item name="sine" value="3" description="offset + amplitude sin(2 pi frequency (t - start_time)) from start_time on"/>
        <Item name="chirp" value="4" description="sine whose frequency sweeps linearly from frequency to frequency_end over duration, then stays at frequency_end"/>
        <Item name="impulse" value="5" description="rectangle of area amplitude and width pulse_width from start_time"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: a call succeeded with a caveat"/>
    <Category name="logStatusError" description="Errors: a call was rejected or failed (always logged)"/>
    <Category name="logStatusFatal" description="Fatal errors: the instance cannot be used any more"/>
    <Category name="logAll" description="Every FMI call, for debugging (needs loggingOn)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" tolerance="1e-6" stepSize="1e-4"/>
  <ModelVariables>
    <ScalarVariable name="signal" valueReference="10" description="The signal at the current communication point; no unit: it takes the unit of the input it drives" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="instantaneous_frequency" valueReference="11" description="Frequency of a sine or chirp at the current communication point (0 for other shapes)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Frequency" unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="shape" valueReference="100" description="Signal shape: step, ramp, sine, chirp or impulse" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="SignalShape" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="amplitude" valueReference="101" description="Step or ramp height, sine or chirp amplitude, impulse area (in the driven input's unit; times s for the impulse)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="offset" valueReference="102" description="Value before start_time, added to every shape after it" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="start_time" valueReference="103" description="When the step, ramp, sine, chirp or impulse begins" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="frequency" valueReference="104" description="Sine frequency; chirp frequency at start_time" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Frequency" unit="Hz" start="1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="frequency_end" valueReference="105" description="Chirp frequency at start_time + duration" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Frequency" unit="Hz" start="10" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="duration" valueReference="106" description="Ramp rise time; chirp sweep time; must be positive" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" start="1" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="pulse_width" valueReference="107" description="Impulse width; the area is exact when it is a whole number of communication steps" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" displayUnit="ms" start="0.001" min="2.2250738585072014e-308"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1" dependencies="5"/>
      <Unknown index="2" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
