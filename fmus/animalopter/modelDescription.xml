<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Animalopter" guid="{b8094169-3cb0-d7f6-b911-f1c172c0cf26}" description="Flapping-wing micro air vehicle (animalopter): rigid flapping and feathering wings, strip theory or panel method, 6-DOF flight" generationTool="animalopter 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Animalopter" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="1/rad">
      <BaseUnit rad="-1"/>
      <DisplayUnit name="1/deg" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="AeroModel" description="Aerodynamic model of the wings">
      <Enumeration>
        <Item name="strip" value="1" description="Modified strip theory (DeLaurier-type, unsteady, with a post-stall branch)"/>
        <Item name="panel" value="2" description="Unsteady vortex-lattice / panel method with a force-free wake"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="StripModel" description="Finite-wing strip theory">
      <Enumeration>
        <Item name="classical" value="1" description="Elliptic wing: lift slope 2 pi AR/(AR + 2), Theodorsen lag, flat-plate cross flow past stall"/>
        <Item name="rectangular" value="2" description="Rectangular wing pair: Weissinger&apos;s lift slope and spanwise loading, DeLaurier&apos;s finite-span lag, the section polar past stall"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="WingSection" description="Wing section: mean surface and section polar">
      <Enumeration>
        <Item name="clarkY" value="1" description="Clark Y, cambered, 12 % thick by default (the paper&apos;s section)"/>
        <Item name="flatPlate" value="2" description="Flat plate: no camber, thin-airfoil polar"/>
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
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="featherAmplitude" valueReference="0" description="gamma0, feathering amplitude (control)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="0" max="0.7853981633974483" start="0.2827024"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="tailDeflection" valueReference="1" description="delta_H, horizontal tail (elevator) deflection, positive trailing edge down (control)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-0.5235987755982988" max="0.5235987755982988" start="0.0642628"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="rudderDeflection" valueReference="2" description="delta_r, rudder deflection on the fin, positive trailing edge left: a side force to the right on the fin, a yaw to the left (control)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-0.5235987755982988" max="0.5235987755982988" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="featherDifferential" valueReference="3" description="Delta, differential feathering: the right wing feathers with amplitude featherAmplitude + Delta/2, the left with featherAmplitude - Delta/2; positive rolls to the left (control)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-0.5235987755982988" max="0.5235987755982988" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="wind.north" valueReference="4" description="Wind: velocity of the air mass over the earth, north component. The initial condition (V0, alpha0) is relative to the air at the start" causality="input" variability="continuous">
      <Real unit="m/s" min="-60" max="60" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="wind.east" valueReference="5" description="Wind: velocity of the air mass over the earth, east component" causality="input" variability="continuous">
      <Real unit="m/s" min="-60" max="60" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="wind.down" valueReference="6" description="Wind: velocity of the air mass over the earth, down component (an updraft is negative)" causality="input" variability="continuous">
      <Real unit="m/s" min="-60" max="60" start="0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="aeroModel" valueReference="7" description="Aerodynamic model: strip (modified strip theory) or panel (unsteady vortex lattice)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="AeroModel" start="1"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="windTunnel" valueReference="8" description="true: the body is held fixed in a uniform stream (the paper&apos;s wind-tunnel experiment); false: free flight" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="V0" valueReference="9" description="Initial airspeed in free flight; stream speed in the wind tunnel (default: the periodic trim at 10 m/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.1" max="60" start="9.9772523"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="alpha0" valueReference="10" description="Initial angle of attack; in the wind tunnel, the body&apos;s incidence to the stream" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="-0.1592221"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="theta0" valueReference="11" description="Initial pitch angle (free flight)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="-0.1492056"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="q0" valueReference="12" description="Initial pitch rate Q (free flight; the periodic trim&apos;s value at t = 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="-100" max="100" start="0.0026424"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="altitude0" valueReference="13" description="Initial altitude above the flat earth" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10000" max="100000" start="10"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="init.followControls" valueReference="14" description="true: controls set between fmi2ExitInitializationMode and the first step fly the warm-up again, so the flight does not depend on when the master passes them. false: the warm-up keeps the controls held at fmi2ExitInitializationMode" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="aero.viscous" valueReference="15" description="false: inviscid (no friction drag, no stall branch, full leading-edge suction), for comparison with potential-flow references" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="strip.count" valueReference="16" description="Strips per wing (strip theory)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="500" start="20"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="strip.model" valueReference="17" description="Finite-wing strip theory: classical (elliptic wing, 13 % above the panel method&apos;s mean lift at the paper&apos;s case) or rectangular (the wing pair&apos;s own planform, within 1 % of it); the controller&apos;s internal model is classical" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="StripModel" start="1"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="strip.stallBlend" valueReference="18" description="Half-width of the stall band: within this angle of either static stall angle a strip&apos;s loads blend smoothly from attached to DeLaurier&apos;s separated flow. 0 gives his sharp switch" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" max="0.17453292519943295" start="0.02617993877991494"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="panel.chordwise" valueReference="19" description="Chordwise panels per wing (panel method, uniform spacing)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="50" start="4"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="panel.spanwise" valueReference="20" description="Spanwise panels per wing (panel method, uniform spacing)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="200" start="12"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="panel.stepsPerCycle" valueReference="21" description="Panel-method time steps per flapping cycle" causality="parameter" variability="fixed" initial="exact">
      <Integer min="8" max="5000" start="80"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="panel.wakeCycles" valueReference="22" description="Wake kept for this many flapping cycles behind the trailing edge; 0 keeps it all" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1000" start="0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="panel.freeWake" valueReference="23" description="true: force-free wake convected with the local velocity; false: wake convected with the free stream only (prescribed), cheaper" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="panel.threads" valueReference="24" description="Threads for the panel method&apos;s Biot-Savart sums; the results are the same bits on any number" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="64" start="1"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="integrator.maxStepFraction" valueReference="25" description="Largest internal integration step as a fraction of the flapping period. A step above the RK4 stability limit of the aerodynamic lag states is shortened to that limit, with a warning in the log" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0001" max="0.25" start="0.01"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="V" valueReference="26" description="Airspeed: speed of O relative to the air" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="alpha" valueReference="27" description="Angle of attack atan2(w_a, u_a) of the velocity relative to the air" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="beta" valueReference="28" description="Sideslip angle asin(v_a / V) of the velocity relative to the air" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="u" valueReference="29" description="Velocity of O over the earth, body x component (forward)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="v" valueReference="30" description="Velocity of O over the earth, body y component (right)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="w" valueReference="31" description="Velocity of O over the earth, body z component (down)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="p" valueReference="32" description="Roll rate P (body x)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="q" valueReference="33" description="Pitch rate Q (body y)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="r" valueReference="34" description="Yaw rate R (body z)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="phi" valueReference="35" description="Roll angle (Euler 3-2-1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="theta" valueReference="36" description="Pitch angle (Euler 3-2-1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="psi" valueReference="37" description="Yaw angle (Euler 3-2-1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="x" valueReference="38" description="Position north over the flat earth" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="y" valueReference="39" description="Position east over the flat earth" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="altitude" valueReference="40" description="Altitude (-z of the north-east-down earth frame)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="groundSpeed" valueReference="41" description="Horizontal speed of O over the earth (0 in the wind tunnel)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="flightPathAngle" valueReference="42" description="Flight-path angle over the earth, atan2(climbRate, groundSpeed)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="climbRate" valueReference="43" description="Rate of climb over the earth (0 in the wind tunnel)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="flapAngle" valueReference="44" description="delta(t), flapping angle of the right wing, positive tip up" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="featherAngle" valueReference="45" description="gamma(t), feathering angle of the right wing, positive leading edge up" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="CL" valueReference="46" description="Instantaneous lift coefficient of both wings (S = 2 wing.span wing.chord, dynamic pressure rho V^2 / 2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="CD" valueReference="47" description="Instantaneous drag coefficient of both wings, positive drag (thrust is negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="Cm" valueReference="48" description="Instantaneous pitching-moment coefficient of both wings about O, reference length wing.chord" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="CL_mean" valueReference="49" description="CL averaged over the last complete flapping cycle" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="CD_mean" valueReference="50" description="CD averaged over the last complete flapping cycle" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="Fx" valueReference="51" description="Total aerodynamic force, body x" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="Fy" valueReference="52" description="Total aerodynamic force, body y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="Fz" valueReference="53" description="Total aerodynamic force, body z" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="Mx" valueReference="54" description="Total aerodynamic moment about O, body x" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="My" valueReference="55" description="Total aerodynamic moment about O, body y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="Mz" valueReference="56" description="Total aerodynamic moment about O, body z" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="power" valueReference="57" description="Mechanical power the wings&apos; actuators deliver (aerodynamic + inertial)" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="accel.x" valueReference="58" description="Specific force at O, body x: what an accelerometer fixed at O reads (acceleration over the earth minus gravity; -g in the wind tunnel)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="accel.y" valueReference="59" description="Specific force at O, body y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="accel.z" valueReference="60" description="Specific force at O, body z (about -9.81 m/s2 in level flight)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="wing.span" valueReference="61" description="Length of one wing, root to tip" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.01" max="2" start="0.2"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="wing.chord" valueReference="62" description="Wing chord (also the reference length of Cm)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.005" max="1" start="0.08"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="wing.thickness" valueReference="63" description="Relative thickness of the wing section; the shipped Clark Y polar is for 12 % only" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.12" max="0.12" start="0.12"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="wing.mass" valueReference="64" description="Mass of one wing (a uniform thin plate over the planform)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" max="1" start="0.00025"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="wing.rootOffset" valueReference="65" description="Distance from the plane of symmetry to each wing root; the flapping hinge is the body-x line through the root leading edge" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="0.5" start="0.001"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="wing.section" valueReference="66" description="Wing section: sets the mean surface and the section polar" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="WingSection" start="1"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="flap.frequency" valueReference="67" description="Flapping frequency f = omega/(2 pi); the paper&apos;s wind-tunnel value is 5 Hz, the free-flight default 10 Hz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.1" max="100" start="10"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="flap.amplitude" valueReference="68" description="Flapping amplitude delta0: the wing flaps through +-delta0 (paper: 20 deg; free-flight default 30 deg)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" max="1.3962634015954636" start="0.5235987755982988"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="feather.mean" valueReference="69" description="Mean feathering angle gamma_m, positive leading edge up" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-0.7853981633974483" max="0.7853981633974483" start="0.17453292519943295"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="feather.phase" valueReference="70" description="Phase lambda of feathering ahead of flapping" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-6.283185307179586" max="6.283185307179586" start="1.5707963267948966"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="feather.axis" valueReference="71" description="Chordwise position of the feathering (pitch) axis, fraction of chord behind the leading edge" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1" start="0.25"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="air.density" valueReference="72" description="Air density rho; positive (the strip theory&apos;s Reynolds number and the coefficients&apos; dynamic pressure need air)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="0.001" max="10" start="1.225"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="gravity" valueReference="73" description="Gravitational acceleration g (0 switches gravity off)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" max="100" start="9.80665"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="body.mass" valueReference="74" description="Mass of the body without the wings" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0001" max="10" start="0.055"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="body.Ixx" valueReference="75" description="Body moment of inertia about body x through the body CG, wings excluded" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" max="10" start="0.00002"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="body.Iyy" valueReference="76" description="Body moment of inertia about body y through the body CG, wings excluded" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" max="10" start="0.0004"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="body.Izz" valueReference="77" description="Body moment of inertia about body z through the body CG, wings excluded" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" max="10" start="0.00041"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="body.Ixz" valueReference="78" description="Body product of inertia Ixz through the body CG, wings excluded" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="-10" max="10" start="0"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="body.xcg" valueReference="79" description="Body CG position along body x from O (positive forward)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="-0.025"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="body.zcg" valueReference="80" description="Body CG position along body z from O (positive down)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="0.01"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="body.dragArea" valueReference="81" description="Body (fuselage) drag area CD*S, acting at the body CG" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="0" max="1" start="0.0003"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="tail.area" valueReference="82" description="Horizontal tail area" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="0" max="1" start="0.006"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="tail.aspectRatio" valueReference="83" description="Horizontal tail aspect ratio (induced drag)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.1" max="50" start="3"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="tail.x" valueReference="84" description="Horizontal tail aerodynamic centre along body x from O (negative: behind O; the tail arm is -tail.x)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="-0.27"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="tail.z" valueReference="85" description="Horizontal tail aerodynamic centre along body z from O (negative: above O)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="-0.01"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="tail.liftSlope" valueReference="86" description="Lift-curve slope of the horizontal tail (finite span)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/rad" min="0" max="6.3" start="3.5"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="tail.incidence" valueReference="87" description="Tail setting angle relative to body x, positive leading edge up" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-0.3490658503988659" max="0.3490658503988659" start="0.10471975511965978"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="tail.elevatorEffectiveness" valueReference="88" description="Elevator effectiveness d(alpha_t)/d(delta_H); 1 for an all-moving tail" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1" start="1"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="tail.downwashPerCL" valueReference="89" description="Downwash angle at the tail per unit cycle-mean wing CL" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" max="1" start="0.12732395447351627"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="tail.CLmax" valueReference="90" description="Largest tail lift coefficient (smooth saturation)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.01" max="3" start="0.9"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="tail.CD0" valueReference="91" description="Horizontal tail profile drag coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1" start="0.02"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="tail.oswald" valueReference="92" description="Horizontal tail Oswald factor (induced drag)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.1" max="1" start="0.8"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="tail.efficiency" valueReference="93" description="Dynamic-pressure ratio at the horizontal tail" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="2" start="0.9"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="fin.area" valueReference="94" description="Vertical tail (fin) area" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="0" max="1" start="0.003"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="fin.x" valueReference="95" description="Fin aerodynamic centre along body x from O (negative: behind O)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="-0.27"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="fin.z" valueReference="96" description="Fin aerodynamic centre along body z from O (negative: above O)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="-0.03"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="fin.liftSlope" valueReference="97" description="Side-force slope of the fin with respect to its sideslip" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/rad" min="0" max="6.3" start="2.5"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="fin.CYmax" valueReference="98" description="Largest fin side-force coefficient (smooth saturation)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.01" max="3" start="0.8"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="fin.CD0" valueReference="99" description="Fin profile drag coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1" start="0.02"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="fin.efficiency" valueReference="100" description="Dynamic-pressure ratio at the fin" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="2" start="0.9"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="fin.rudderEffectiveness" valueReference="101" description="Rudder effectiveness d(beta_fin)/d(rudderDeflection); 1 for an all-moving fin" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1" start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="27" dependencies="5 6 7"/>
      <Unknown index="28" dependencies="5 6 7"/>
      <Unknown index="29" dependencies="5 6 7"/>
      <Unknown index="30" dependencies="5 6 7"/>
      <Unknown index="31" dependencies="5 6 7"/>
      <Unknown index="32" dependencies="5 6 7"/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies="5 6 7"/>
      <Unknown index="43" dependencies="5 6 7"/>
      <Unknown index="44" dependencies="5 6 7"/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies="1 4"/>
      <Unknown index="47" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="48" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="49" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="50" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="51" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="52" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="53" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="54" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="55" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="56" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="57" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="58" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="59" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="60" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="61" dependencies="1 2 3 4 5 6 7"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="27" dependencies="5 6 7 9 10 11 12"/>
      <Unknown index="28" dependencies="5 6 7 9 10 11 12"/>
      <Unknown index="29" dependencies="5 6 7 9 10 11"/>
      <Unknown index="30" dependencies="5 6 7 9 10 11 12"/>
      <Unknown index="31" dependencies="5 6 7 9"/>
      <Unknown index="32" dependencies="5 6 7 9 10 11 12"/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies="9 13"/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies="9 11 12"/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies="14"/>
      <Unknown index="42" dependencies="5 6 7 9 10 11 12"/>
      <Unknown index="43" dependencies="5 6 7 9 10 11 12"/>
      <Unknown index="44" dependencies="5 6 7 9 10 11 12"/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies="1 4 70 71"/>
      <Unknown index="47" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 16 17 18 19 20 21 22 24 26 62 63 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102"/>
      <Unknown index="48" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 16 17 18 19 20 21 22 24 26 62 63 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102"/>
      <Unknown index="49" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 16 17 18 19 20 21 22 24 26 62 63 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102"/>
      <Unknown index="50" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 16 17 18 19 20 21 22 24 26 62 63 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102"/>
      <Unknown index="51" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 16 17 18 19 20 21 22 24 26 62 63 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102"/>
      <Unknown index="52" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 16 17 18 19 20 21 22 24 26 62 63 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102"/>
      <Unknown index="53" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 16 17 18 19 20 21 22 24 26 62 63 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102"/>
      <Unknown index="54" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 16 17 18 19 20 21 22 24 26 62 63 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102"/>
      <Unknown index="55" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 16 17 18 19 20 21 22 24 26 62 63 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102"/>
      <Unknown index="56" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 16 17 18 19 20 21 22 24 26 62 63 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102"/>
      <Unknown index="57" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 16 17 18 19 20 21 22 24 26 62 63 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102"/>
      <Unknown index="58" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 16 17 18 19 20 21 22 24 26 62 63 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102"/>
      <Unknown index="59" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 16 17 18 19 20 21 22 24 26 62 63 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102"/>
      <Unknown index="60" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 16 17 18 19 20 21 22 24 26 62 63 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102"/>
      <Unknown index="61" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 16 17 18 19 20 21 22 24 26 62 63 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
