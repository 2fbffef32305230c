<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="TrackIrregularity" guid="{c60fbea6-05ef-5c2b-1ab4-e997cfd55e5f}" description="Vertical rail-surface irregularity under the two wheels of a two-axle vehicle (down positive: a dip): cosine dip, dipped joint, sinusoid or a random profile from the German or FRA track spectra, with its rate" generationTool="trackvehicle 0.1.0 (Rust)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="TrackIrregularity" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="2" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="warnings: a status the slave cannot give"/>
    <Category name="logStatusError" description="errors: invalid parameters or calls, with what is allowed"/>
    <Category name="logAll" description="every message, including each call"/>
    <Category name="logModel" description="the profile at initialisation: kind, extent, spectrum, harmonics, rms"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="profile.kind" valueReference="0" description="profile: 0 none, 1 cosine dip, 2 dipped joint, 3 sinusoid, 4 random from a spectrum" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1"/>
    </ScalarVariable>
    <ScalarVariable name="profile.x0" valueReference="0" description="start of the cosine dip or dipped joint; phase origin of the sinusoid (-1e6 to 1e6)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="profile.length" valueReference="1" description="length of the cosine dip or dipped joint (1e-3 to 1e4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="profile.depth" valueReference="2" description="depth of the cosine dip or dipped joint (down positive; negative: a hump; -0.1 to 0.1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="sinusoid.amplitude" valueReference="3" description="amplitude of the sinusoid r = A sin(2 pi (x - x0) / wavelength) (-0.1 to 0.1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="sinusoid.wavelength" valueReference="4" description="wavelength of the sinusoid (1e-3 to 1e4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="random.spectrum" valueReference="1" description="spectrum of the random profile: 1 to 6 FRA class 1 to 6, 7 German low disturbance, 8 German high disturbance" causality="parameter" variability="fixed" initial="exact">
      <Integer start="7"/>
    </ScalarVariable>
    <ScalarVariable name="random.lambda_min" valueReference="5" description="shortest wavelength of the random profile (1e-3 to 1e4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="random.lambda_max" valueReference="6" description="longest wavelength of the random profile (&gt; lambda_min, up to 1e5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="120"/>
    </ScalarVariable>
    <ScalarVariable name="random.harmonics" valueReference="2" description="number of harmonics of the random profile (1 to 100000)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="random.seed" valueReference="3" description="seed of the random frequencies and phases (the same seed, the same profile)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1"/>
    </ScalarVariable>
    <ScalarVariable name="random.scale" valueReference="7" description="factor on the one-sided spectral density (0 to 100; 2 reads the spectrum as two-sided)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="contact1.x" valueReference="8" description="track position of the leading contact point (TrackVehicle's contact1.x)" causality="input" variability="continuous">
      <Real unit="m" start="4.5"/>
    </ScalarVariable>
    <ScalarVariable name="contact2.x" valueReference="9" description="track position of the trailing contact point (TrackVehicle's contact2.x)" causality="input" variability="continuous">
      <Real unit="m" start="-4.5"/>
    </ScalarVariable>
    <ScalarVariable name="irregularity1.r" valueReference="10" description="rail-surface irregularity under the leading wheel (down positive: a dip)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="irregularity1.r_dot" valueReference="11" description="its rate r'(x) dx/dt" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="mm/s"/>
    </ScalarVariable>
    <ScalarVariable name="irregularity2.r" valueReference="12" description="rail-surface irregularity under the trailing wheel (down positive: a dip)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="irregularity2.r_dot" valueReference="13" description="its rate r'(x) dx/dt" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="mm/s"/>
    </ScalarVariable>
    <ScalarVariable name="random.rms" valueReference="14" description="standard deviation of the random profile, sqrt(sum of A_n^2 / 2) (0 for the other kinds)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="15" dependencies="13" dependenciesKind="dependent"/>
      <Unknown index="16" dependencies="13" dependenciesKind="dependent"/>
      <Unknown index="17" dependencies="14" dependenciesKind="dependent"/>
      <Unknown index="18" dependencies="14" dependenciesKind="dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 14"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 14"/>
      <Unknown index="19" dependencies="1 7 8 9 10 11 12"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
