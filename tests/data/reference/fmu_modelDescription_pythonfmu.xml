<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="MooredBody" guid="358f99e8-f96c-11f1-ac88-02fc00000001" generationTool="PythonFMU 0.7.0" generationDateAndTime="2026-12-16T16:17:37+00:00" variableNamingConvention="structured" description="Submerged body moored by a single taut cable in waves and current (DTNSRDC Moored Body Scheme A): surge, sway, heave, pitch, yaw and cable tension. SI units." author="moored-body" license="MIT" version="0.1.0">
  <CoSimulation needsExecutionTool="true" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUstate="true" canSerializeFMUstate="true" modelIdentifier="MooredBody" canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="lbf" factor="0.2248089430997105"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="lbf.ft" factor="0.7375621492772654"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
      <DisplayUnit name="slug.ft2" factor="0.7375621492772654"/>
    </Unit>
    <Unit name="kg/m">
      <BaseUnit kg="1" m="-1"/>
      <DisplayUnit name="slug/ft" factor="0.020885434233150132"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="ft" factor="3.280839895013123"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="knot" factor="1.9438444924406046"/>
      <DisplayUnit name="ft/s" factor="3.280839895013123"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit rad="1" s="-1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="h" factor="0.0002777777777777778"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Log messages with fmi2Warning status."/>
    <Category name="logStatusDiscard" description="Log messages with fmi2Discard status."/>
    <Category name="logStatusError" description="Log messages with fmi2Error status."/>
    <Category name="logStatusFatal" description="Log messages with fmi2Fatal status."/>
    <Category name="logAll" description="Log all messages."/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="300.0" stepSize="0.05"/>
  <ModelVariables>
    <ScalarVariable name="case.depth" valueReference="0" description="water depth h; INF for deep water (then case.submergence is used) [m]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="ft" start="36.576"/>
    </ScalarVariable>
    <ScalarVariable name="case.cable_length" valueReference="1" description="cable length h_B, bottom to baseline; INF with depth INF [m]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="ft" start="6.096"/>
    </ScalarVariable>
    <ScalarVariable name="case.submergence" valueReference="2" description="baseline depth below the calm surface (used only with depth INF) [m]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="ft" start="30.48"/>
    </ScalarVariable>
    <ScalarVariable name="case.static_tension" valueReference="3" description="static cable tension T_s = B - W (Eq. 1) [N]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" displayUnit="lbf" start="266.89329691563"/>
    </ScalarVariable>
    <ScalarVariable name="case.snap_tension" valueReference="4" description="cable breaking tension (Eq. 9); INF if not a limit [N]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" displayUnit="lbf" start="INF"/>
    </ScalarVariable>
    <ScalarVariable name="case.heading" valueReference="5" description="wave heading beta relative to body x; pi = head seas [rad]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="case.zg" valueReference="6" description="vertical CG relative to the axis (Table 1: -0.1917 ft) [m]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="ft" start="-0.05843015999999999"/>
    </ScalarVariable>
    <ScalarVariable name="case.attachment_offset" valueReference="7" description="cable attachment ahead of the CG (report: 2 ft) [m]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="ft" start="0.6096"/>
    </ScalarVariable>
    <ScalarVariable name="case.drag_coefficient" valueReference="8" description="cross-flow drag coefficient C_D [1]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="case.surge_drag" valueReference="9" description="axial quadratic drag X_uu (report: 0) [kg/m]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="case.inertia_cg" valueReference="10" description="pitch/yaw moment of inertia about the CG; 0 = proportional to the mass (Table 1, uniform mass distribution) [kg.m2]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="slug.ft2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="waves.kind" valueReference="11" description="none | regular | irregular" causality="parameter" variability="fixed" initial="exact">
      <String start="regular"/>
    </ScalarVariable>
    <ScalarVariable name="waves.amplitude" valueReference="12" description="regular wave amplitude [m]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="ft" start="0.3048"/>
    </ScalarVariable>
    <ScalarVariable name="waves.omega" valueReference="13" description="regular wave frequency [rad/s]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="waves.hs" valueReference="14" description="significant wave height of the Pierson-Moskowitz sea (Eq. 13) [m]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="ft" start="3.048"/>
    </ScalarVariable>
    <ScalarVariable name="waves.n_components" valueReference="15" description="number of irregular-sea components" causality="parameter" variability="fixed" initial="exact">
      <Integer start="200"/>
    </ScalarVariable>
    <ScalarVariable name="waves.seed" valueReference="16" description="seed of the random phases of the irregular sea" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1"/>
    </ScalarVariable>
    <ScalarVariable name="waves.omega_min" valueReference="17" description="lower end of the irregular-sea band [rad/s]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="waves.omega_max" valueReference="18" description="upper end of the irregular-sea band [rad/s]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="1.6"/>
    </ScalarVariable>
    <ScalarVariable name="settings.damping" valueReference="19" description="linear (frequency-domain equivalent) | quadratic (strip-wise cross-flow drag)" causality="parameter" variability="fixed" initial="exact">
      <String start="quadratic"/>
    </ScalarVariable>
    <ScalarVariable name="settings.cda" valueReference="20" description="damping factor C_D A for damping = linear [m]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="ft" start="0.3048"/>
    </ScalarVariable>
    <ScalarVariable name="settings.cable" valueReference="21" description="taut (the report) | elastic (unilateral, stiffness EA)" causality="parameter" variability="fixed" initial="exact">
      <String start="taut"/>
    </ScalarVariable>
    <ScalarVariable name="settings.axial_stiffness" valueReference="22" description="axial stiffness EA of the elastic cable [N]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" displayUnit="lbf" start="3000000"/>
    </ScalarVariable>
    <ScalarVariable name="settings.orbital_velocity" valueReference="23" description="include the wave orbital velocity in the quadratic drag" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="settings.ramp_time" valueReference="24" description="smooth start of the excitation [s]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="30"/>
    </ScalarVariable>
    <ScalarVariable name="settings.max_step" valueReference="25" description="largest internal sub-step (a communication step is split into equal sub-steps) [s]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="current.speed" valueReference="26" description="current speed (held over the communication step) [m/s]" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="knot" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="current.direction" valueReference="27" description="direction the current flows toward, from body x at rest [rad]" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="external.force.surge" valueReference="28" description="external force on the body at O, x [N]" causality="input" variability="continuous">
      <Real unit="N" displayUnit="lbf" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="external.force.sway" valueReference="29" description="external force on the body at O, y [N]" causality="input" variability="continuous">
      <Real unit="N" displayUnit="lbf" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="external.force.heave" valueReference="30" description="external force on the body at O, z [N]" causality="input" variability="continuous">
      <Real unit="N" displayUnit="lbf" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="external.moment.pitch" valueReference="31" description="external moment on the body about O, y [N.m]" causality="input" variability="continuous">
      <Real unit="N.m" displayUnit="lbf.ft" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="external.moment.yaw" valueReference="32" description="external moment on the body about O, z [N.m]" causality="input" variability="continuous">
      <Real unit="N.m" displayUnit="lbf.ft" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="motion.surge" valueReference="33" description="surge of O [m]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="ft"/>
    </ScalarVariable>
    <ScalarVariable name="motion.sway" valueReference="34" description="sway of O [m]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="ft"/>
    </ScalarVariable>
    <ScalarVariable name="motion.heave" valueReference="35" description="heave of O [m]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="ft"/>
    </ScalarVariable>
    <ScalarVariable name="motion.pitch" valueReference="36" description="pitch angle (about y) [rad]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="motion.yaw" valueReference="37" description="yaw angle (about z) [rad]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="velocity.surge" valueReference="38" description="surge velocity [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="ft/s"/>
    </ScalarVariable>
    <ScalarVariable name="velocity.sway" valueReference="39" description="sway velocity [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="ft/s"/>
    </ScalarVariable>
    <ScalarVariable name="velocity.heave" valueReference="40" description="heave velocity [m/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="ft/s"/>
    </ScalarVariable>
    <ScalarVariable name="velocity.pitch" valueReference="41" description="pitch rate [rad/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="velocity.yaw" valueReference="42" description="yaw rate [rad/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="cable.tension" valueReference="43" description="total cable tension [N]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N" displayUnit="lbf"/>
    </ScalarVariable>
    <ScalarVariable name="cable.tension_oscillatory" valueReference="44" description="cable tension minus T_s [N]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N" displayUnit="lbf"/>
    </ScalarVariable>
    <ScalarVariable name="cable.angle" valueReference="45" description="cable angle from the vertical [rad]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="cable.slack" valueReference="46" description="the cable is slack (tension would fall to zero)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="cable.slack_count" valueReference="47" description="number of slack events so far" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="cable.snap_count" valueReference="48" description="number of snap loads (re-tautening) so far" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="cable.overload_count" valueReference="49" description="number of times the tension reached the snap tension case.snap_tension" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="wave.elevation" valueReference="50" description="wave elevation at O [m]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="ft"/>
    </ScalarVariable>
    <ScalarVariable name="validity.tension_limit" valueReference="51" description="Eq. (11) violated: |T_osc| &gt;= T_s or &gt;= T_snap - T_s" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="validity.angle_limit" valueReference="52" description="a cable, pitch or yaw angle exceeds 30 deg" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
