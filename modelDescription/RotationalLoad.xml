<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="RotationalLoad" guid="{583f297a-fe67-585a-a121-ae9d03678a21}" description="Rotational joint load (inertia, damping, spring, gravity) for a drive's shaft port" author="actuator-fmus contributors" version="0.1.0" license="MIT OR Apache-2.0" generationTool="actuator-fmus 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="RotationalLoad" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="N.cm" factor="100"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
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
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Torque">
      <Real quantity="Torque" unit="N.m"/>
    </SimpleType>
    <SimpleType name="RotationalDampingConstant">
      <Real quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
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
    <SimpleType name="AngularAcceleration">
      <Real quantity="AngularAcceleration" unit="rad/s2"/>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: a call succeeded with a caveat"/>
    <Category name="logStatusError" description="Errors: a call was rejected or failed (always logged)"/>
    <Category name="logStatusFatal" description="Fatal errors: the instance cannot be used any more"/>
    <Category name="logAll" description="Every FMI call, for debugging (needs loggingOn)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="0.3" tolerance="1e-10" stepSize="1e-4"/>
  <ModelVariables>
    <ScalarVariable name="torque" valueReference="0" description="Torque tau of the shaft port on the load (ElectricDrive.torque), positive accelerates theta positively" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="external_torque" valueReference="1" description="Any other external torque tau_ext on the load (contact, a payload), positive accelerates theta positively" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="angle" valueReference="10" description="Load angle theta (ElectricDrive.shaft_angle)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="angular_velocity" valueReference="11" description="Load angular velocity omega = theta' (ElectricDrive.shaft_velocity)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="angular_acceleration" valueReference="12" description="Angular acceleration theta'' = (tau + tau_ext - B omega - K (theta - theta_0) - G sin(theta - theta_down)) / J at the current inputs" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularAcceleration" unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="inertia" valueReference="100" description="Moment of inertia J of the load about the joint axis" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="MomentOfInertia" unit="kg.m2" start="1" min="2.2250738585072014e-308"/>
    </ScalarVariable>
    <ScalarVariable name="damping" valueReference="101" description="Viscous damping B" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="1" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="stiffness" valueReference="102" description="Spring stiffness K towards angle_start; 0 = no spring" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="angle_start" valueReference="103" description="Initial angle theta_0, also the spring's rest angle; the load starts at rest" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gravity_torque" valueReference="104" description="Largest gravity torque G = m g l (pendulum: mass m at distance l from the axis); 0 = no gravity, and the step is exact" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" start="0" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="angle_down" valueReference="105" description="Angle theta_down at which gravity pulls the load straight down (its stable rest with no spring)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" displayUnit="deg" start="0"/>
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
      <Unknown index="5" dependencies="1 2 6 9 10 11"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
