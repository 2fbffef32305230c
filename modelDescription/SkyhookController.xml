<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SkyhookController" guid="{72d3d26d-9197-3468-77ff-658e306c7889}" description="Skyhook (and groundhook) damping law for the two suspension actuators of a two-axle vehicle: forces between carbody and wheelsets from the carbody bounce and pitch rates and the wheelset velocities (z positive down, compression positive), with saturation" generationTool="trackvehicle 0.1.0 (Rust)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="SkyhookController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
      <DisplayUnit name="kN.s/m" factor="0.001"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="warnings: a status the slave cannot give"/>
    <Category name="logStatusError" description="errors: invalid parameters or calls, with what is allowed"/>
    <Category name="logAll" description="every message, including each call"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="vehicle.l1" valueReference="0" description="mass centre to the leading wheelset l1 (as TrackVehicle's)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="4.5"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.l2" valueReference="1" description="mass centre to the trailing wheelset l2 (as TrackVehicle's)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="4.5"/>
    </ScalarVariable>
    <ScalarVariable name="c_sky" valueReference="2" description="skyhook gain: force per absolute carbody velocity over the wheelset (0 to 1e7)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.s/m" displayUnit="kN.s/m" start="40000"/>
    </ScalarVariable>
    <ScalarVariable name="c_ground" valueReference="3" description="groundhook gain: force per wheelset velocity (0 to 1e7)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.s/m" displayUnit="kN.s/m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="F_max" valueReference="4" description="saturation of each actuator force (1 to 1e7)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" displayUnit="kN" start="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="carbody.z_dot" valueReference="5" description="carbody bounce velocity (down positive; TrackVehicle's carbody.z_dot)" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="carbody.psi_dot" valueReference="6" description="carbody pitch rate (TrackVehicle's carbody.psi_dot)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset1.Z_dot" valueReference="7" description="leading wheelset velocity (down positive)" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset2.Z_dot" valueReference="8" description="trailing wheelset velocity (down positive)" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="actuator1.F" valueReference="9" description="leading actuator force between carbody and wheelset (compression positive: carbody up, wheelset down)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="actuator2.F" valueReference="10" description="trailing actuator force between carbody and wheelset (compression positive)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="actuator1.saturated" valueReference="0" description="the leading actuator's demanded force exceeds F_max" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="actuator2.saturated" valueReference="1" description="the trailing actuator's demanded force exceeds F_max" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="10" dependencies="6 7 8" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="11" dependencies="6 7 9" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="12" dependencies="6 7 8" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="13" dependencies="6 7 9" dependenciesKind="dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="10" dependencies="1 3 4 5 6 7 8"/>
      <Unknown index="11" dependencies="2 3 4 5 6 7 9"/>
      <Unknown index="12" dependencies="1 3 4 5 6 7 8"/>
      <Unknown index="13" dependencies="2 3 4 5 6 7 9"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
