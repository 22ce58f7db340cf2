<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AngleSensor" guid="{c1dd65a9-078e-5168-a9e3-60ce682f9aac}" description="Measurement chain for an angle (an encoder): gain, offset, lag, delay, Gaussian noise, quantisation, range" author="actuator-fmus contributors" version="0.1.0" license="MIT OR Apache-2.0" generationTool="actuator-fmus 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="AngleSensor" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
      <DisplayUnit name="%" factor="100"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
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
    <SimpleType name="Frequency">
      <Real quantity="Frequency" unit="Hz"/>
    </SimpleType>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad"/>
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
  <DefaultExperiment startTime="0" stopTime="0.3" tolerance="1e-7" stepSize="1e-4"/>
  <ModelVariables>
    <ScalarVariable name="signal" valueReference="0" description="The true value of the measured quantity (connect the plant's output)" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="measured" valueReference="10" description="clip(quantise(gain * lag(delay(signal)) + offset + noise)): what the sensor reports" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="gain" valueReference="100" description="Scale factor error of the sensor: 1 = exact" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Dimensionless" unit="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="offset" valueReference="101" description="Offset (bias) added to the scaled signal" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="bandwidth" valueReference="102" description="Corner frequency f of a first-order lag y' = 2 pi f (x - y), exact over each step, starting at the first input; 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Frequency" unit="Hz" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="delay" valueReference="103" description="Transport delay: the input of round(delay / h) steps earlier (the first input before that); 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" displayUnit="ms" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="noise_std_dev" valueReference="104" description="Standard deviation of Gaussian white noise, one sample per communication point, reproducible from seed and the step count; 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" displayUnit="deg" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="105" description="Key of the counter-based noise generator (ChaCha8): the same seed gives the same samples in every run, thread and restored state" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="resolution" valueReference="106" description="Quantisation step: the output is rounded to the nearest multiple; 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" displayUnit="deg" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="minimum" valueReference="107" description="Lower end of the range: the output saturates there (default 1e300: no limit)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" displayUnit="deg" start="-1e300"/>
    </ScalarVariable>
    <ScalarVariable name="maximum" valueReference="108" description="Upper end of the range: the output saturates there (default 1e300: no limit)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" displayUnit="deg" start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="counts_per_revolution" valueReference="109" description="Encoder counts per revolution: resolution = 2 pi / counts (a 14-bit encoder: 16384); 0 = resolution as given" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0" min="0" max="1073741824"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="1"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies="1 4 7 8"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
