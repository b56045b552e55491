<?xml version="1.0" encoding="utf-8" ?>
<!-- The moored body in a tidal current: the tidal current source (TidalCurrent.fmu) drives the
     current inputs of the body (MooredBody.fmu) in the report's nominal case and its default
     moderate regular head sea with quadratic damping (the FMU's defaults: waves.kind = regular,
     settings.damping = quadratic).  Both FMUs are native (no Python).  `moored-body fmu example -o DIR`
     builds them into DIR, copies this file beside them, runs the system in libcosim and writes the
     results as CSV. -->
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
    <StartTime>0.0</StartTime>
    <BaseStepSize>0.05</BaseStepSize>
    <Algorithm>fixedStep</Algorithm>
    <Simulators>
        <Simulator name="body" source="MooredBody.fmu" stepSize="0.05"/>
        <Simulator name="tide" source="TidalCurrent.fmu" stepSize="0.05">
            <InitialValues>
                <!-- 0.4 m/s (0.78 knot) M2 tide, starting at peak flood, coming from 11.5 deg off the
                     starboard bow (flowing toward 168.5 deg from body x): the body sways, yaws and its
                     cable leans (a current along the axis would do nothing: the report has no axial drag) -->
                <InitialValue variable="tide.amplitude">
                    <Real value="0.4"/>
                </InitialValue>
                <InitialValue variable="tide.phase">
                    <Real value="0.0"/>
                </InitialValue>
                <InitialValue variable="tide.flood_direction">
                    <Real value="2.941592653589793"/>
                </InitialValue>
            </InitialValues>
        </Simulator>
    </Simulators>
    <Connections>
        <VariableConnection>
            <Variable simulator="tide" name="current.speed"/>
            <Variable simulator="body" name="current.speed"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="tide" name="current.direction"/>
            <Variable simulator="body" name="current.direction"/>
        </VariableConnection>
    </Connections>
</OspSystemStructure>
