<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="TrackVehicle" guid="{398ab096-5ec7-962c-04ed-ff97021ed02b}" description="Railway track-vehicle in-plane dynamics in closed form: an infinite Euler-Bernoulli beam on a damped Winkler foundation or on rail pads, sleepers, ballast and subgrade (track.foundation), carrying a two-axle vehicle at constant speed (z positive down, SI units)" generationTool="trackvehicle 0.1.0 (Rust)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="TrackVehicle" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="2" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000"/>
      <DisplayUnit name="km/h" factor="3.6"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
      <DisplayUnit name="cm2" factor="10000"/>
    </Unit>
    <Unit name="m4">
      <BaseUnit m="4"/>
      <DisplayUnit name="cm4" factor="100000000"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
      <DisplayUnit name="t" factor="0.001"/>
    </Unit>
    <Unit name="kg/m">
      <BaseUnit kg="1" m="-1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="GPa" factor="0.000000001"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="kN.m" factor="0.001"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
      <DisplayUnit name="kN/mm" factor="0.000001"/>
    </Unit>
    <Unit name="N/m2">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="MN/m2" factor="0.000001"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
      <DisplayUnit name="kN.s/m" factor="0.001"/>
    </Unit>
    <Unit name="N.s/m2">
      <BaseUnit kg="1" m="-1" s="-1"/>
      <DisplayUnit name="kN.s/m2" factor="0.001"/>
    </Unit>
    <Unit name="N.s2/m2">
      <BaseUnit kg="1" m="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="warnings: a growing mode, a step that needed care"/>
    <Category name="logStatusError" description="errors: invalid parameters or calls, with what is allowed"/>
    <Category name="logAll" description="every message, including each call"/>
    <Category name="logModel" description="the spectrum at initialisation: critical velocity, every complex frequency, the vehicle-mode choice"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="track.rho" valueReference="0" description="rail density rho" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" start="7850"/>
    </ScalarVariable>
    <ScalarVariable name="track.A" valueReference="1" description="cross-section area of the two rails A" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" displayUnit="cm2" start="0.015372"/>
    </ScalarVariable>
    <ScalarVariable name="track.I" valueReference="2" description="second moment of area of the two rails I" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m4" displayUnit="cm4" start="0.0000611"/>
    </ScalarVariable>
    <ScalarVariable name="track.E" valueReference="3" description="Young's modulus of the rail E" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="GPa" start="210000000000"/>
    </ScalarVariable>
    <ScalarVariable name="track.s" valueReference="4" description="foundation stiffness per unit length s (both rails; the Winkler layer, track.foundation = 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m2" displayUnit="MN/m2" start="70000000"/>
    </ScalarVariable>
    <ScalarVariable name="track.k" valueReference="5" description="foundation damping per unit length k (the Winkler layer, track.foundation = 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m2" displayUnit="kN.s/m2" start="60000"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.l1" valueReference="6" description="mass centre to the leading wheelset l1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="4.5"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.l2" valueReference="7" description="mass centre to the trailing wheelset l2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="4.5"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.h" valueReference="8" description="height of the air-drag line above the mass centre h" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1.5"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.m1" valueReference="9" description="leading wheelset mass m1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="1300"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.m2" valueReference="10" description="trailing wheelset mass m2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="1300"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.m" valueReference="11" description="carbody mass m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" displayUnit="t" start="30000"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.Theta" valueReference="12" description="carbody pitch moment of inertia Theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="490000"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.s1" valueReference="13" description="leading suspension stiffness s1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" displayUnit="kN/mm" start="2000000"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.s2" valueReference="14" description="trailing suspension stiffness s2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" displayUnit="kN/mm" start="2000000"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.k1" valueReference="15" description="leading suspension damping k1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" displayUnit="kN.s/m" start="20000"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.k2" valueReference="16" description="trailing suspension damping k2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" displayUnit="kN.s/m" start="20000"/>
    </ScalarVariable>
    <ScalarVariable name="vehicle.a" valueReference="17" description="air-drag coefficient a (drag a v^2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s2/m2" start="1.1"/>
    </ScalarVariable>
    <ScalarVariable name="contact.sH" valueReference="18" description="linearised Hertzian contact stiffness per wheelset s_H" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" displayUnit="kN/mm" start="2800000000"/>
    </ScalarVariable>
    <ScalarVariable name="contact.kH" valueReference="19" description="contact damping per wheelset k_H" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" displayUnit="kN.s/m" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="v" valueReference="20" description="vehicle speed v" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="km/h" start="30"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="21" description="gravitational acceleration g" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <ScalarVariable name="initial.z1" valueReference="22" description="initial offset of the carbody point over wheelset 1 (down)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial.z2" valueReference="23" description="initial offset of the carbody point over wheelset 2 (down)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial.Z1" valueReference="24" description="initial offset of wheelset 1 (down)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial.Z2" valueReference="25" description="initial offset of wheelset 2 (down)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial.z1_dot" valueReference="26" description="initial velocity of the carbody point over wheelset 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="mm/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial.z2_dot" valueReference="27" description="initial velocity of the carbody point over wheelset 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="mm/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial.Z1_dot" valueReference="28" description="initial velocity of wheelset 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="mm/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial.Z2_dot" valueReference="29" description="initial velocity of wheelset 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="mm/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="probe.xi" valueReference="30" description="moving-frame position xi = x - v t of the rail-deflection probe" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.x" valueReference="31" description="fixed track position of the rail-deflection sensor" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="v_critical" valueReference="32" description="critical velocity of the undamped beam (4 E I s / (rho A)^2)^(1/4); on a layered foundation the smallest local minimum of a free wave's phase velocity (docs/track.md)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m/s" displayUnit="km/h"/>
    </ScalarVariable>
    <ScalarVariable name="mode[1].re" valueReference="33" description="real part of the vehicle mode's complex frequency (decay rate if negative)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="mode[1].im" valueReference="34" description="imaginary part of the vehicle mode's complex frequency" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="mode[1].hz" valueReference="35" description="damped natural frequency |Im w| / (2 pi)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="mode[1].damping_ratio" valueReference="36" description="damping ratio -Re w / |w| (negative: growing)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="mode[2].re" valueReference="37" description="real part of the vehicle mode's complex frequency (decay rate if negative)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="mode[2].im" valueReference="38" description="imaginary part of the vehicle mode's complex frequency" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="mode[2].hz" valueReference="39" description="damped natural frequency |Im w| / (2 pi)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="mode[2].damping_ratio" valueReference="40" description="damping ratio -Re w / |w| (negative: growing)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="mode[3].re" valueReference="41" description="real part of the vehicle mode's complex frequency (decay rate if negative)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="mode[3].im" valueReference="42" description="imaginary part of the vehicle mode's complex frequency" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="mode[3].hz" valueReference="43" description="damped natural frequency |Im w| / (2 pi)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="mode[3].damping_ratio" valueReference="44" description="damping ratio -Re w / |w| (negative: growing)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="mode[4].re" valueReference="45" description="real part of the vehicle mode's complex frequency (decay rate if negative)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="mode[4].im" valueReference="46" description="imaginary part of the vehicle mode's complex frequency" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="mode[4].hz" valueReference="47" description="damped natural frequency |Im w| / (2 pi)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="mode[4].damping_ratio" valueReference="48" description="damping ratio -Re w / |w| (negative: growing)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="mode[5].re" valueReference="49" description="real part of the vehicle mode's complex frequency (decay rate if negative)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="mode[5].im" valueReference="50" description="imaginary part of the vehicle mode's complex frequency" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="mode[5].hz" valueReference="51" description="damped natural frequency |Im w| / (2 pi)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="mode[5].damping_ratio" valueReference="52" description="damping ratio -Re w / |w| (negative: growing)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="mode[6].re" valueReference="53" description="real part of the vehicle mode's complex frequency (decay rate if negative)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="mode[6].im" valueReference="54" description="imaginary part of the vehicle mode's complex frequency" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="mode[6].hz" valueReference="55" description="damped natural frequency |Im w| / (2 pi)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="mode[6].damping_ratio" valueReference="56" description="damping ratio -Re w / |w| (negative: growing)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="mode[7].re" valueReference="57" description="real part of the vehicle mode's complex frequency (decay rate if negative)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="mode[7].im" valueReference="58" description="imaginary part of the vehicle mode's complex frequency" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="mode[7].hz" valueReference="59" description="damped natural frequency |Im w| / (2 pi)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="mode[7].damping_ratio" valueReference="60" description="damping ratio -Re w / |w| (negative: growing)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="mode[8].re" valueReference="61" description="real part of the vehicle mode's complex frequency (decay rate if negative)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="mode[8].im" valueReference="62" description="imaginary part of the vehicle mode's complex frequency" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="mode[8].hz" valueReference="63" description="damped natural frequency |Im w| / (2 pi)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz"/>
    </ScalarVariable>
    <ScalarVariable name="mode[8].damping_ratio" valueReference="64" description="damping ratio -Re w / |w| (negative: growing)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="65" description="track position of the carbody mass centre v t" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="carbody.z" valueReference="66" description="carbody mass-centre displacement z_0 (down)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="carbody.z_dot" valueReference="67" description="carbody velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="mm/s"/>
    </ScalarVariable>
    <ScalarVariable name="carbody.z_ddot" valueReference="68" description="carbody acceleration" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="carbody.psi" valueReference="69" description="carbody pitch psi (front up positive)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="carbody.psi_dot" valueReference="70" description="carbody pitch rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="carbody.psi_ddot" valueReference="71" description="carbody pitch acceleration" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <ScalarVariable name="carbody.z1" valueReference="72" description="carbody displacement over wheelset 1, z_1 = z_0 - l1 psi" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="carbody.z2" valueReference="73" description="carbody displacement over wheelset 2, z_2 = z_0 + l2 psi" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset1.Z" valueReference="74" description="leading wheelset displacement Z_1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset1.Z_dot" valueReference="75" description="leading wheelset velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="mm/s"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset1.Z_ddot" valueReference="76" description="leading wheelset acceleration" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset2.Z" valueReference="77" description="trailing wheelset displacement Z_2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset2.Z_dot" valueReference="78" description="trailing wheelset velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="mm/s"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset2.Z_ddot" valueReference="79" description="trailing wheelset acceleration" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="suspension1.F" valueReference="80" description="leading suspension force (compression positive)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="suspension2.F" valueReference="81" description="trailing suspension force (compression positive)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="contact1.x" valueReference="82" description="track position of the leading contact point v t + l1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="contact1.rail_z" valueReference="83" description="rail deflection under the leading wheel" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="contact1.F" valueReference="84" description="leading wheel-rail contact force (pressing the rail down)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="contact2.x" valueReference="85" description="track position of the trailing contact point v t - l2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="contact2.rail_z" valueReference="86" description="rail deflection under the trailing wheel" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="contact2.F" valueReference="87" description="trailing wheel-rail contact force (pressing the rail down)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="rail.z_probe" valueReference="88" description="rail deflection at the moving-frame position probe.xi" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="rail.z_sensor" valueReference="89" description="rail deflection at the fixed track position sensor.x as the vehicle passes (static and free response; the inputs' forced part of the rail is represented at the wheels and the probe only)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="irregularity1.r" valueReference="90" description="rail-surface irregularity under the leading wheel, positive down (a dip): the contact force is s_H (Z_1 - rail - r_1) + k_H d/dt(...)" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="irregularity2.r" valueReference="91" description="rail-surface irregularity under the trailing wheel, positive down (a dip)" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="actuator1.F" valueReference="92" description="actuator force between carbody and leading wheelset, acting like the suspension force (positive compresses the suspension)" causality="input" variability="continuous">
      <Real unit="N" displayUnit="kN" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="actuator2.F" valueReference="93" description="actuator force between carbody and trailing wheelset (positive compresses the suspension)" causality="input" variability="continuous">
      <Real unit="N" displayUnit="kN" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="carbody.F" valueReference="94" description="vertical force on the carbody at its mass centre, positive down" causality="input" variability="continuous">
      <Real unit="N" displayUnit="kN" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="carbody.M" valueReference="95" description="pitch moment on the carbody, positive in the sense of carbody.psi" causality="input" variability="continuous">
      <Real unit="N.m" displayUnit="kN.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="forced.band" valueReference="96" description="band the forced response's transfers are held to (1 % of abs(H) or 0.1 % of its largest, from 0.1 Hz), 500 to 2000 Hz: 2000 for the contact forces of short defects, at about ten times the start-up and 50 instead of 28 modes with the defaults (docs/forced.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" start="500"/>
    </ScalarVariable>
    <ScalarVariable name="geometry.dip.x" valueReference="97" description="start of a cosine dip r = depth (1 - cos(2 pi (x - geometry.dip.x) / length)) / 2 in the track coordinate of contact1.x (x = wheel position + v t), -1e6 to 1e6 m (docs/track.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="geometry.dip.length" valueReference="98" description="length of the cosine dip, 1e-3 to 1e3 m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="1000" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="geometry.dip.depth" valueReference="99" description="depth of the cosine dip (positive down, like irregularity1.r), within +-0.1 m; 0: no dip" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="-0.1" max="0.1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="geometry.joint.x" valueReference="100" description="position of a dipped joint (two straight ramps meeting at the joint) in the track coordinate of contact1.x, -1e6 to 1e6 m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="geometry.joint.angle" valueReference="101" description="total dip angle 2 alpha of the dipped joint (each ramp's slope alpha), 0 to 0.1 rad; 0: no joint" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0" max="0.1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="geometry.joint.half_length" valueReference="102" description="length of each ramp of the dipped joint, 1e-3 to 1e3 m (depth at the joint: angle x half_length / 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="1000" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="geometry.sine.start" valueReference="103" description="start of a sinusoid r = amplitude sin(2 pi (x - start) / wavelength), track coordinate of contact1.x, -1e6 to 1e6 m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="geometry.sine.end" valueReference="104" description="end of the sinusoid, -1e6 to 1e6 m (after its start, at most 1000 wavelengths)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="120"/>
    </ScalarVariable>
    <ScalarVariable name="geometry.sine.wavelength" valueReference="105" description="wavelength of the sinusoid, 1e-3 to 1e4 m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="10000" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="geometry.sine.amplitude" valueReference="106" description="amplitude of the sinusoid, within +-0.1 m; 0: no sinusoid" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="-0.1" max="0.1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset1.radius" valueReference="107" description="rolling radius of the wheelset's wheels (its defects repeat every 2 pi radius of rolled distance), 0.2 to 0.7 m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.2" max="0.7" start="0.46"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset1.flat.start" valueReference="108" description="rolled distance at which the wheel flat's leading edge first reaches the rail (v t at that time), -1e6 to 1e6 m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset1.flat.length" valueReference="109" description="length of the wheel flat (rounded: r = depth (1 - cos(2 pi s / length)) / 2), 1e-3 to 0.3 m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0.001" max="0.3" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset1.flat.depth" valueReference="110" description="depth of the wheel flat, -5e-3 to 5e-3 m (a fresh flat of length L: L^2 / (8 radius); negative: a build-up on the tread); 0: no flat" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="-0.005" max="0.005" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset1.oor.amplitude" valueReference="111" description="amplitude of the out-of-roundness, -1e-3 to 1e-3 m; 0: none" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="-0.001" max="0.001" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset1.oor.phase" valueReference="112" description="phase of the out-of-roundness at rolled distance 0, -2 pi to 2 pi rad" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset2.radius" valueReference="113" description="rolling radius of the wheelset's wheels (its defects repeat every 2 pi radius of rolled distance), 0.2 to 0.7 m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.2" max="0.7" start="0.46"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset2.flat.start" valueReference="114" description="rolled distance at which the wheel flat's leading edge first reaches the rail (v t at that time), -1e6 to 1e6 m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset2.flat.length" valueReference="115" description="length of the wheel flat (rounded: r = depth (1 - cos(2 pi s / length)) / 2), 1e-3 to 0.3 m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0.001" max="0.3" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset2.flat.depth" valueReference="116" description="depth of the wheel flat, -5e-3 to 5e-3 m (a fresh flat of length L: L^2 / (8 radius); negative: a build-up on the tread); 0: no flat" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="-0.005" max="0.005" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset2.oor.amplitude" valueReference="117" description="amplitude of the out-of-roundness, -1e-3 to 1e-3 m; 0: none" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="-0.001" max="0.001" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset2.oor.phase" valueReference="118" description="phase of the out-of-roundness at rolled distance 0, -2 pi to 2 pi rad" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="track.foundation.sp" valueReference="119" description="rail pad stiffness per metre, both rails" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m2" displayUnit="MN/m2" min="1000000" max="100000000000" start="217000000"/>
    </ScalarVariable>
    <ScalarVariable name="track.foundation.kp" valueReference="120" description="rail pad damping per metre, both rails" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m2" displayUnit="kN.s/m2" min="1000" max="10000000" start="250000"/>
    </ScalarVariable>
    <ScalarVariable name="track.foundation.ms" valueReference="121" description="sleeper mass per metre" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m" min="1" max="10000" start="418"/>
    </ScalarVariable>
    <ScalarVariable name="track.foundation.sb" valueReference="122" description="ballast stiffness per metre" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m2" displayUnit="MN/m2" min="100000" max="10000000000" start="459000000"/>
    </ScalarVariable>
    <ScalarVariable name="track.foundation.kb" valueReference="123" description="ballast damping per metre" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m2" displayUnit="kN.s/m2" min="1000" max="10000000" start="196000"/>
    </ScalarVariable>
    <ScalarVariable name="track.foundation.mb" valueReference="124" description="ballast mass per metre (three layers)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m" min="1" max="100000" start="1771"/>
    </ScalarVariable>
    <ScalarVariable name="track.foundation.sg" valueReference="125" description="subgrade stiffness per metre (three layers)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m2" displayUnit="MN/m2" min="100000" max="10000000000" start="258000000"/>
    </ScalarVariable>
    <ScalarVariable name="track.foundation.kg" valueReference="126" description="subgrade damping per metre (three layers)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m2" displayUnit="kN.s/m2" min="0" max="10000000" start="104000"/>
    </ScalarVariable>
    <ScalarVariable name="geometry.random.start" valueReference="127" description="start of the random profile in the track coordinate of contact1.x, -1e6 to 1e6 m (faded in and out by a raised cosine over a quarter of its longest wavelength, at most a quarter of the stretch)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="geometry.random.end" valueReference="128" description="end of the random profile, -1e6 to 1e6 m (after its start, at most 1e4 shortest wavelengths)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="1020"/>
    </ScalarVariable>
    <ScalarVariable name="geometry.random.lambda_min" valueReference="129" description="shortest wavelength of the random profile, 0.1 to 1e3 m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.1" max="1000" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="geometry.random.lambda_max" valueReference="130" description="longest wavelength of the random profile, 1 to 1e4 m (above lambda_min)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1" max="10000" start="120"/>
    </ScalarVariable>
    <ScalarVariable name="modes.count" valueReference="0" description="number of zeros of the characteristic function in the search region (vehicle and track modes)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="wheelset1.oor.order" valueReference="1" description="order n of the wheel's out-of-roundness r = amplitude sin(n s / radius + phase) (1: eccentricity), 1 to 40" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="40" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="wheelset2.oor.order" valueReference="2" description="order n of the wheel's out-of-roundness r = amplitude sin(n s / radius + phase) (1: eccentricity), 1 to 40" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="40" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="track.foundation" valueReference="3" description="the rail's foundation: 0 the paper's Winkler layer (track.s, track.k), 1 two layers (rail pads, sleepers, ballast: track.foundation.sp to .kb), 2 three layers (and a ballast mass on the subgrade: .sp to .kg); docs/track.md" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="geometry.random.spectrum" valueReference="4" description="a random profile from a spectrum of vertical track irregularity: 0 none, 1 to 6 FRA class 1 (worst) to 6, 7 German low disturbance, 8 German high disturbance (the TrackIrregularity companion's spectra and synthesis: the same seed, the same harmonics; docs/track.md)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="8" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="geometry.random.seed" valueReference="5" description="seed of the random profile's frequencies and phases, 0 to 2147483647 (the same seed, the same profile)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2147483647" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="initial.rail_static" valueReference="0" description="release with the rail at rest in its static bowl (the physical release) instead of the paper's rail that follows the eight modes; stepped by the forced response (docs/forced.md)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="contact1.lost" valueReference="1" description="the leading wheel's contact force is negative: the wheel would lift off, and the linear contact (which pulls) is no longer valid" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="contact2.lost" valueReference="2" description="the trailing wheel's contact force is negative (see contact1.lost)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="geometry.file" valueReference="0" description="a measured track profile under the wheels: CSV with the header x,r (metres, r positive for a dip, x the track coordinate of contact1.x, linear between samples, zero outside), an absolute path or one relative to the FMU's resources folder (then to the working directory); empty: none (docs/track.md)" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies="91 92 93 94 95" dependenciesKind="fixed fixed fixed fixed fixed"/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies="91 92 93 94 96" dependenciesKind="fixed fixed fixed fixed fixed"/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies="91 92" dependenciesKind="fixed fixed"/>
      <Unknown index="77" dependencies="91 92 93" dependenciesKind="fixed fixed fixed"/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies="91 92" dependenciesKind="fixed fixed"/>
      <Unknown index="80" dependencies="91 92 94" dependenciesKind="fixed fixed fixed"/>
      <Unknown index="81" dependencies="91 92" dependenciesKind="fixed fixed"/>
      <Unknown index="82" dependencies="91 92" dependenciesKind="fixed fixed"/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies="91 92" dependenciesKind="fixed fixed"/>
      <Unknown index="85" dependencies="91 92" dependenciesKind="fixed fixed"/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies="91 92" dependenciesKind="fixed fixed"/>
      <Unknown index="88" dependencies="91 92" dependenciesKind="fixed fixed"/>
      <Unknown index="89" dependencies="91 92" dependenciesKind="fixed fixed"/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="139" dependencies="91 92"/>
      <Unknown index="140" dependencies="91 92"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="33" dependencies="1 2 3 4 5 120 122 123 125 126 135"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="44" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="45" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="46" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="47" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="48" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="49" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="50" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="51" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="52" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="53" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="54" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="55" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="56" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="57" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="58" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="59" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="60" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="61" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="62" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="63" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="64" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="65" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="68" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="69" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 93 94 95 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="70" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="71" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="72" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 93 94 96 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="73" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="74" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="75" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="76" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="77" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 91 92 93 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 133 134 135 136 137 138 141"/>
      <Unknown index="78" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="79" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="80" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 91 92 94 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 133 134 135 136 137 138 141"/>
      <Unknown index="81" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="82" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="83" dependencies="7"/>
      <Unknown index="84" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="85" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 91 92 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 133 134 135 136 137 138 141"/>
      <Unknown index="86" dependencies="8"/>
      <Unknown index="87" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="88" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 91 92 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 133 134 135 136 137 138 141"/>
      <Unknown index="89" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="90" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 32 120 121 122 123 124 125 126 127 135 138"/>
      <Unknown index="132" dependencies="1 2 3 4 5 6 7 8 10 11 12 13 14 15 16 17 19 20 21 120 121 122 123 124 125 126 127 135"/>
      <Unknown index="139" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 91 92 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 133 134 135 136 137 138 141"/>
      <Unknown index="140" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 91 92 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 133 134 135 136 137 138 141"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
