<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="NidController" guid="{fc8c6700-00ab-a17a-2277-178a41c2f304}" description="Nonlinear inverse dynamics (NID) controller of the animalopter: airspeed by feathering amplitude, pitch attitude by elevator, altitude by an outer loop" generationTool="animalopter 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="NidController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="rad/m">
      <BaseUnit m="-1" rad="1"/>
      <DisplayUnit name="deg/m" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/(m.s)">
      <BaseUnit m="-1" s="-1" rad="1"/>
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
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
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
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="FilterKind" description="Measurement filter against the flapping ripple">
      <Enumeration>
        <Item name="none" value="1" description="Measurements used as they are"/>
        <Item name="firstOrder" value="2" description="First-order low pass with time constant filter.timeConstant"/>
        <Item name="cycleAverage" value="3" description="Moving average over one flapping period 1/flap.frequency (removes every harmonic)"/>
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
    <ScalarVariable name="V" valueReference="0" description="Measured airspeed (plant output V)" causality="input" variability="continuous">
      <Real unit="m/s" min="0" max="100" start="9.9772523"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="alpha" valueReference="1" description="Measured angle of attack (plant output alpha)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="-0.1592221"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="theta" valueReference="2" description="Measured pitch angle (plant output theta)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="-0.1492056"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="q" valueReference="3" description="Measured pitch rate (plant output q)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="altitude" valueReference="4" description="Measured altitude (plant output altitude)" causality="input" variability="continuous">
      <Real unit="m" start="10"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="V_ref" valueReference="5" description="Commanded airspeed" causality="input" variability="continuous">
      <Real unit="m/s" min="0" max="100" start="9.9772523"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="altitude_ref" valueReference="6" description="Commanded altitude" causality="input" variability="continuous">
      <Real unit="m" start="10"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="featherAmplitude" valueReference="7" description="gamma0, commanded feathering amplitude (to the plant input of the same name)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="tailDeflection" valueReference="8" description="delta_H, commanded elevator deflection, positive trailing edge down (to the plant input of the same name)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="theta_ref" valueReference="9" description="Pitch command of the outer altitude loop and the speed protection" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="warning" valueReference="10" description="true: the decoupling matrix D(x) was near-singular (damped inverse) or not finite (control held); logged in logStatusWarning" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="saturated.featherAmplitude" valueReference="11" description="true: featherAmplitude is at a limit" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="saturated.tailDeflection" valueReference="12" description="true: tailDeflection is at a limit" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="saturated.theta_ref" valueReference="13" description="true: the altitude loop&apos;s pitch command is at outer.thetaMin or outer.thetaMax" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="nid.P0_V" valueReference="14" description="Airspeed error dynamics e&apos; + P0_V e = 0 (relative degree 1); 1/P0_V is the time constant" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.001" max="1000" start="3"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="nid.P0_theta" valueReference="15" description="Pitch error dynamics e&apos;&apos; + P1_theta e&apos; + P0_theta e = 0: stiffness (natural frequency squared)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.001" max="100000" start="36"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="nid.P1_theta" valueReference="16" description="Pitch error dynamics e&apos;&apos; + P1_theta e&apos; + P0_theta e = 0: damping (2 zeta omega)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" max="1000" start="9.6"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="nid.airspeedIntegralGain" valueReference="17" description="Integral gain on the airspeed error (beyond Eq. 8, against model mismatch); 0 turns it off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0" max="1000" start="2.25"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="nid.pitchIntegralTime" valueReference="18" description="Integral time T_I of the pitch error (beyond Eq. 8): the pitch setpoint is shifted by the error integral divided by T_I. Stable for T_I above 1/P1_theta; 0 turns it off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="100000" start="1.8"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="nid.minInverseCondition" valueReference="19" description="Smallest accepted inverse condition number of the row-scaled D(x); below it a damped inverse is used and a warning logged" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1" start="0.001"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="trim.V" valueReference="20" description="Airspeed of the model trim that gives the pitch feed-forward and where the relative degrees are checked; 0: V_ref at initialization" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="100" start="0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="outer.Kp" valueReference="21" description="Altitude loop: pitch command per metre of altitude error" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/m" min="0" max="10" start="0.25"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="outer.Ki" valueReference="22" description="Altitude loop: integral gain" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/(m.s)" min="0" max="10" start="0.06"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="outer.Td" valueReference="23" description="Altitude loop: derivative time; the climb rate enters the pitch command with the gain outer.Kp times outer.Td" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="10" start="1.2"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="outer.thetaMin" valueReference="24" description="Lower limit of the pitch command" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="-0.20943951023931956"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="outer.thetaMax" valueReference="25" description="Upper limit of the pitch command" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="0.20943951023931956"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="outer.antiWindup" valueReference="26" description="Stop the altitude integrator while the pitch command or the controls are limited" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="speedProtection.speedPerRad" valueReference="27" description="Speed protection: airspeed error beyond the margin that biases the pitch command by 1 rad (trades climb for airspeed); 0 turns it off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="10" start="5"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="speedProtection.margin" valueReference="28" description="Dead zone of the speed protection" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="100" start="0.3"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="limit.featherAmplitudeMin" valueReference="29" description="Lower limit of the commanded feathering amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" max="0.7853981633974483" start="0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="limit.featherAmplitudeMax" valueReference="30" description="Upper limit of the commanded feathering amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" max="0.7853981633974483" start="0.4363323129985824"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="limit.tailDeflectionMin" valueReference="31" description="Lower limit of the commanded elevator deflection" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-0.5235987755982988" max="0.5235987755982988" start="-0.2617993877991494"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="limit.tailDeflectionMax" valueReference="32" description="Upper limit of the commanded elevator deflection" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-0.5235987755982988" max="0.5235987755982988" start="0.2617993877991494"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="filter.kind" valueReference="33" description="Measurement filter against the flapping ripple" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="FilterKind" start="3"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="filter.timeConstant" valueReference="34" description="Time constant of the firstOrder filter" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0001" max="10" start="0.05"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="filter.predictDelay" valueReference="35" description="Predict the present state from the cycle average with the model and the recent controls (compensates the half-period delay)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="control.samplePeriod" valueReference="36" description="Control update period Ts: the control is recomputed at the first communication point at or after each instant k Ts from the first one, or at a command change, and held in between; the filter and integrators take every point. 0: every point" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="1" start="0.005"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="model.stripCount" valueReference="37" description="Strips per wing of the strip theory whose cycle averages the internal model is fitted to (default: the plant&apos;s default); fewer build it faster and coarser" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="500" start="20"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="model.stepsPerCycle" valueReference="38" description="Internal RK4 steps per flapping cycle of those cycle averages; too few for the lag states&apos; stability are raised to the fewest stable ones, with a warning" causality="parameter" variability="fixed" initial="exact">
      <Integer min="8" max="5000" start="100"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="wing.span" valueReference="39" description="Length of one wing, root to tip (controller&apos;s model: below 0.1 m it may have no level trim at the default V_ref)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.1" max="2" start="0.2"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="wing.chord" valueReference="40" description="Wing chord (also the reference length of Cm)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.005" max="1" start="0.08"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="wing.thickness" valueReference="41" description="Relative thickness of the wing section; the shipped Clark Y polar is for 12 % only" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.12" max="0.12" start="0.12"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="wing.mass" valueReference="42" description="Mass of one wing (a uniform thin plate over the planform)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" max="1" start="0.00025"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="wing.rootOffset" valueReference="43" description="Distance from the plane of symmetry to each wing root; the flapping hinge is the body-x line through the root leading edge" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="0.5" start="0.001"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="wing.section" valueReference="44" description="Wing section: sets the mean surface and the section polar" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="WingSection" start="1"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="flap.frequency" valueReference="45" description="Flapping frequency f = omega/(2 pi); the paper&apos;s wind-tunnel value is 5 Hz, the free-flight default 10 Hz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.1" max="100" start="10"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="flap.amplitude" valueReference="46" description="Flapping amplitude delta0: the wing flaps through +-delta0 (paper: 20 deg; free-flight default 30 deg)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" max="1.3962634015954636" start="0.5235987755982988"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="feather.mean" valueReference="47" description="Mean feathering angle gamma_m, positive leading edge up (controller&apos;s model: above 35 deg it has no level trim at the default V_ref)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-0.7853981633974483" max="0.6108652381980153" start="0.17453292519943295"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="feather.phase" valueReference="48" description="Phase lambda of feathering ahead of flapping" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-6.283185307179586" max="6.283185307179586" start="1.5707963267948966"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="feather.axis" valueReference="49" description="Chordwise position of the feathering (pitch) axis, fraction of chord behind the leading edge" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1" start="0.25"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="air.density" valueReference="50" description="Air density rho (controller&apos;s model: below 0.2 kg/m3 it has no level trim at the default V_ref)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="0.2" max="10" start="1.225"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="gravity" valueReference="51" description="Gravitational acceleration g (0 switches gravity off)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" max="100" start="9.80665"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="body.mass" valueReference="52" description="Mass of the body without the wings" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0001" max="10" start="0.055"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="body.Ixx" valueReference="53" description="Body moment of inertia about body x through the body CG, wings excluded" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" max="10" start="0.00002"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="body.Iyy" valueReference="54" description="Body moment of inertia about body y through the body CG, wings excluded" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" max="10" start="0.0004"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="body.Izz" valueReference="55" description="Body moment of inertia about body z through the body CG, wings excluded" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" max="10" start="0.00041"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="body.Ixz" valueReference="56" description="Body product of inertia Ixz through the body CG, wings excluded" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="-10" max="10" start="0"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="body.xcg" valueReference="57" description="Body CG position along body x from O (positive forward)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="-0.025"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="body.zcg" valueReference="58" description="Body CG position along body z from O (positive down)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="0.01"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="body.dragArea" valueReference="59" description="Body (fuselage) drag area CD*S, acting at the body CG" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="0" max="1" start="0.0003"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="tail.area" valueReference="60" description="Horizontal tail area (controller&apos;s model: positive, the elevator must act for the NID law)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="0.0001" max="1" start="0.006"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="tail.aspectRatio" valueReference="61" description="Horizontal tail aspect ratio (induced drag)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.1" max="50" start="3"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="tail.x" valueReference="62" description="Horizontal tail aerodynamic centre along body x from O (negative: behind O; the tail arm is -tail.x)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="-0.27"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="tail.z" valueReference="63" description="Horizontal tail aerodynamic centre along body z from O (negative: above O)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="-0.01"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="tail.liftSlope" valueReference="64" description="Lift-curve slope of the horizontal tail (finite span) (controller&apos;s model: positive, the elevator must act for the NID law)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/rad" min="0.01" max="6.3" start="3.5"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="tail.incidence" valueReference="65" description="Tail setting angle relative to body x, positive leading edge up" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-0.3490658503988659" max="0.3490658503988659" start="0.10471975511965978"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="tail.elevatorEffectiveness" valueReference="66" description="Elevator effectiveness d(alpha_t)/d(delta_H); 1 for an all-moving tail (controller&apos;s model: positive, the elevator must act for the NID law)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.01" max="1" start="1"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="tail.downwashPerCL" valueReference="67" description="Downwash angle at the tail per unit cycle-mean wing CL" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" max="1" start="0.12732395447351627"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="tail.CLmax" valueReference="68" description="Largest tail lift coefficient (smooth saturation)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.01" max="3" start="0.9"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="tail.CD0" valueReference="69" description="Horizontal tail profile drag coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1" start="0.02"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="tail.oswald" valueReference="70" description="Horizontal tail Oswald factor (induced drag)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.1" max="1" start="0.8"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="tail.efficiency" valueReference="71" description="Dynamic-pressure ratio at the horizontal tail (controller&apos;s model: positive, the elevator must act for the NID law)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.01" max="2" start="0.9"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="fin.area" valueReference="72" description="Vertical tail (fin) area" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="0" max="1" start="0.003"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="fin.x" valueReference="73" description="Fin aerodynamic centre along body x from O (negative: behind O)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="-0.27"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="fin.z" valueReference="74" description="Fin aerodynamic centre along body z from O (negative: above O)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="-0.03"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="fin.liftSlope" valueReference="75" description="Side-force slope of the fin with respect to its sideslip" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/rad" min="0" max="6.3" start="2.5"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="fin.CYmax" valueReference="76" description="Largest fin side-force coefficient (smooth saturation)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.01" max="3" start="0.8"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="fin.CD0" valueReference="77" description="Fin profile drag coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1" start="0.02"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="fin.efficiency" valueReference="78" description="Dynamic-pressure ratio at the fin" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="2" start="0.9"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="fin.rudderEffectiveness" valueReference="79" description="Rudder effectiveness d(beta_fin)/d(rudderDeflection); 1 for an all-moving fin" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1" start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="9" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="10" dependencies="1 2 3 5 6 7"/>
      <Unknown index="11" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="13" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="14" dependencies="1 2 3 5 6 7"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="8" dependencies="1 2 3 4 5 6 7 15 16 17 20 21 22 24 25 26 28 29 30 31 38 39 40 41 43 44 45 46 47 48 49 50 51 52 53 55 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 78 79"/>
      <Unknown index="9" dependencies="1 2 3 4 5 6 7 15 16 17 20 21 22 24 25 26 28 29 30 31 32 33 38 39 40 41 43 44 45 46 47 48 49 50 51 52 53 55 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 78 79"/>
      <Unknown index="10" dependencies="1 2 3 5 6 7 21 22 24 25 26 28 29 30 31 38 39 40 41 43 44 45 46 47 48 49 50 51 52 53 55 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 78 79"/>
      <Unknown index="11" dependencies="1 2 3 4 5 6 7 15 16 17 20 21 22 24 25 26 28 29 30 31 32 33 38 39 40 41 43 44 45 46 47 48 49 50 51 52 53 55 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 78 79"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7 15 16 17 20 21 22 24 25 26 28 29 30 31 38 39 40 41 43 44 45 46 47 48 49 50 51 52 53 55 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 78 79"/>
      <Unknown index="13" dependencies="1 2 3 4 5 6 7 15 16 17 20 21 22 24 25 26 28 29 30 31 32 33 38 39 40 41 43 44 45 46 47 48 49 50 51 52 53 55 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 78 79"/>
      <Unknown index="14" dependencies="1 2 3 5 6 7 21 22 24 25 26 28 29 30 31 38 39 40 41 43 44 45 46 47 48 49 50 51 52 53 55 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 78 79"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
