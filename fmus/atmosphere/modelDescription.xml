<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Atmosphere" guid="{59a3b8e3-f973-05eb-032e-5134dae677be}" description="Wind for the animalopter: mean wind, Dryden turbulence sampled along the vehicle&apos;s track, a discrete 1 - cos gust" generationTool="animalopter 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Atmosphere" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="TurbulenceSeverity" description="Dryden turbulence: none, the low-altitude model at a severity, or given scales">
      <Enumeration>
        <Item name="none" value="1" description="No turbulence"/>
        <Item name="light" value="2" description="Low-altitude model (MIL-F-8785C) at the vehicle&apos;s altitude, wind at 20 ft 15 kt"/>
        <Item name="moderate" value="3" description="Low-altitude model, wind at 20 ft 30 kt"/>
        <Item name="severe" value="4" description="Low-altitude model, wind at 20 ft 45 kt"/>
        <Item name="given" value="5" description="Intensities turbulence.sigma* and scale lengths turbulence.length* as set"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Model events: initialization, parameter changes, cycle completion"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard (always logged)"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error (always logged)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal (always logged)"/>
    <Category name="logCalls" description="Every FMI function call (verbose)"/>
    <Category name="logAll" description="Selects all categories in fmi2SetDebugLogging"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="x" valueReference="0" description="Vehicle position north (the plant&apos;s x)" causality="input" variability="continuous">
      <Real unit="m" min="-10000000" max="10000000" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="y" valueReference="1" description="Vehicle position east (the plant&apos;s y)" causality="input" variability="continuous">
      <Real unit="m" min="-10000000" max="10000000" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="altitude" valueReference="2" description="Vehicle altitude (the plant&apos;s altitude): sets the low-altitude turbulence scales" causality="input" variability="continuous">
      <Real unit="m" min="-10000" max="100000" start="10"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="V" valueReference="3" description="Vehicle airspeed (the plant&apos;s V): the turbulence is frozen in the air and flown through at this speed" causality="input" variability="continuous">
      <Real unit="m/s" min="0" max="200" start="10"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="wind.speed" valueReference="4" description="Mean wind speed, uniform" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="50" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="wind.fromDirection" valueReference="5" description="Direction the mean wind blows from, clockwise from north (meteorological: 0 = a north wind, moving the air south)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-6.283185307179586" max="6.283185307179586" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="turbulence.severity" valueReference="6" description="Dryden turbulence: none, light / moderate / severe (MIL-F-8785C low-altitude model at the vehicle&apos;s altitude, clamped to 10 ... 1000 ft) or given (turbulence.sigma*, turbulence.length*)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="TurbulenceSeverity" start="1"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="turbulence.seed" valueReference="7" description="Seed of the turbulence&apos;s random series: the same seed gives the same series" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2147483647" start="1"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="turbulence.sigmaU" valueReference="8" description="Given intensity of the longitudinal component (along the track through the air)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="30" start="1"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="turbulence.sigmaV" valueReference="9" description="Given intensity of the lateral component" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="30" start="1"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="turbulence.sigmaW" valueReference="10" description="Given intensity of the vertical component" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="30" start="1"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="turbulence.lengthU" valueReference="11" description="Given scale length of the longitudinal component" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.1" max="100000" start="200"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="turbulence.lengthV" valueReference="12" description="Given scale length of the lateral component" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.1" max="100000" start="100"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="turbulence.lengthW" valueReference="13" description="Given scale length of the vertical component" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.1" max="100000" start="50"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="gust.start" valueReference="14" description="Time the vehicle enters the 1 - cos gust" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="10000000" start="1"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="gust.length" valueReference="15" description="Length of the gust along the track through the air (full wave: up and back to 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.01" max="100000" start="10"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="gust.amplitude" valueReference="16" description="Peak velocity of the gust (0: no gust)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="-50" max="50" start="0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="gust.azimuth" valueReference="17" description="Direction the gust&apos;s air moves toward, clockwise from north" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-6.283185307179586" max="6.283185307179586" start="0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="gust.elevation" valueReference="18" description="Elevation of the gust&apos;s direction above the horizon: 90 deg is an updraft, -90 deg a downdraft" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="1.5707963267948966"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="wind.north" valueReference="19" description="Wind: velocity of the air over the earth, north component (mean, turbulence, gust)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="wind.east" valueReference="20" description="Wind: velocity of the air over the earth, east component" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="wind.down" valueReference="21" description="Wind: velocity of the air over the earth, down component (an updraft is negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="20" dependencies="3 5 6 7 8 9"/>
      <Unknown index="21" dependencies="3 5 6 7 8 10"/>
      <Unknown index="22" dependencies="7 8 11"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
