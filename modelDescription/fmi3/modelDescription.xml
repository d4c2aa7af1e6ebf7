<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="plunge"
  instantiationToken="{6be9aa62-9ed4-35f5-a79d-1f2b97bef931}"
  description="2D incompressible SPH basin with a rigid circular cylinder whose motion is prescribed by the inputs; outputs the hydrodynamic force of the fluid on the cylinder per metre of span (SI units, y up, gauge pressure, gravity excluded)."
  generationTool="plunge-fmu 0.1.0"
  version="0.1.0"
  variableNamingConvention="structured">
  <CoSimulation
    modelIdentifier="plunge"
    needsExecutionTool="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    providesDirectionalDerivatives="true"
    providesAdjointDerivatives="true"
    providesPerElementDependencies="false"
    canHandleVariableCommunicationStepSize="true"
    maxOutputDerivativeOrder="0"
    providesIntermediateUpdate="true"
    mightReturnEarlyFromDoStep="true"
    canReturnEarlyAfterIntermediateUpdate="true"
    hasEventMode="false"
    providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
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
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="m2/s">
      <BaseUnit m="2" s="-1"/>
    </Unit>
    <Unit name="kg/m">
      <BaseUnit kg="1" m="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.m/m">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle events: instantiation, initialization (scene, particle count), reset, termination."/>
    <Category name="logStep" description="One line per fmi2DoStep: sub-steps, pressure iterations, force (verbose)."/>
    <Category name="logStatusWarning" description="Warnings, e.g. an input position that jumps away from the body&apos;s trajectory."/>
    <Category name="logStatusError" description="Errors: refused inputs, illegal call sequences, solver failures."/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="36" causality="independent" variability="continuous" unit="s"
      description="Simulation time, s (the master's)."/>
    <Float64 name="fluid.density" valueReference="0" causality="parameter" variability="fixed" unit="kg/m3" start="1000.0"
      description="Reference density of the water, kg/m3 (overrides the scene&apos;s fluid.density)."/>
    <Float64 name="fluid.viscosity" valueReference="1" causality="parameter" variability="fixed" unit="m2/s" start="1e-6"
      description="Kinematic viscosity of the water, m2/s; 0 switches viscosity off (overrides fluid.viscosity)."/>
    <Float64 name="fluid.gravity" valueReference="2" causality="parameter" variability="fixed" unit="m/s2" start="9.81"
      description="Magnitude of gravity, m/s2, acting along -y (overrides fluid.gravity)."/>
    <Float64 name="basin.width" valueReference="3" causality="parameter" variability="fixed" unit="m" start="1.0"
      description="Inner width of the basin, m: walls at x = 0 and x = basin.width (overrides basin.width)."/>
    <Float64 name="basin.height" valueReference="4" causality="parameter" variability="fixed" unit="m" start="0.9"
      description="Height of the basin walls above the floor (y = 0), m (overrides basin.height)."/>
    <Float64 name="basin.water_depth" valueReference="5" causality="parameter" variability="fixed" unit="m" start="0.3"
      description="Depth of the still water, m: the free surface at rest is at y = basin.water_depth (overrides basin.water_depth)."/>
    <Float64 name="body.radius" valueReference="6" causality="parameter" variability="fixed" unit="m" start="0.055"
      description="Radius of the circular cylinder, m (overrides body.radius)."/>
    <Float64 name="numerics.dx" valueReference="7" causality="parameter" variability="fixed" unit="m" start="0.005"
      description="Initial particle spacing, m: the resolution; cost grows as 1/dx^3 (overrides numerics.dx)."/>
    <Float64 name="numerics.dt_max" valueReference="8" causality="parameter" variability="fixed" unit="s" start="0.002"
      description="Upper bound of the internal (sub-)step, s; the solver picks smaller steps for stability (overrides numerics.dt_max)."/>
    <Int32 name="numerics.threads" valueReference="9" causality="parameter" variability="fixed" start="0"
      description="Worker threads of this instance; 0 = RAYON_NUM_THREADS or the CPU count (overrides numerics.threads)."/>
    <Float64 name="input.jump_tolerance" valueReference="10" causality="parameter" variability="fixed" start="0.5"
      description="A new body.x/body.y input that differs from where the body&apos;s trajectory over the last step ended by more than this fraction of numerics.dx is logged as a warning (logStatusWarning) and fmi2DoStep returns fmi2Warning."/>
    <String name="scene" valueReference="11" causality="parameter" variability="fixed"
      description="Path of a plunge scene file (TOML); relative paths are taken from the FMU&apos;s resources folder; empty = resources/default_scene.toml. Parameters set by the master override the file&apos;s values; unset ones keep them.">
      <Start value=""/>
    </String>
    <Float64 name="body.x" valueReference="12" causality="input" variability="continuous" unit="m" start="0.5"
      description="Horizontal position of the cylinder&apos;s centre at the start of the step, m, from the left wall (x = 0)."/>
    <Float64 name="body.y" valueReference="13" causality="input" variability="continuous" unit="m" start="0.855"
      description="Vertical position of the cylinder&apos;s centre at the start of the step, m, above the floor (y = 0, y up); the default puts its bottom 0.5 m above the still water."/>
    <Float64 name="body.vx" valueReference="14" causality="input" variability="continuous" unit="m/s" start="0.0"
      description="Horizontal velocity of the cylinder at the start of the step, m/s, positive towards +x."/>
    <Float64 name="body.vy" valueReference="15" causality="input" variability="continuous" unit="m/s" start="0.0"
      description="Vertical velocity of the cylinder at the start of the step, m/s, positive upward (an entry has body.vy &lt; 0)."/>
    <Float64 name="body.ax" valueReference="16" causality="input" variability="continuous" unit="m/s2" start="0.0"
      description="Horizontal acceleration of the cylinder over the step, m/s2 (optional; within the step x(s) = x + vx s + ax s^2/2)."/>
    <Float64 name="body.ay" valueReference="17" causality="input" variability="continuous" unit="m/s2" start="0.0"
      description="Vertical acceleration of the cylinder over the step, m/s2, positive upward (optional; within the step y(s) = y + vy s + ay s^2/2)."/>
    <Float64 name="force.x" valueReference="18" causality="output" variability="continuous" unit="N/m" intermediateUpdate="true"
      description="Horizontal force of the fluid on the body at the end of the step, N per metre of span, positive towards +x (pressure + viscous, gravity excluded)."/>
    <Float64 name="force.y" valueReference="19" causality="output" variability="continuous" unit="N/m" intermediateUpdate="true"
      description="Vertical force of the fluid on the body at the end of the step, N per metre of span, positive upward (pressure + viscous, gauge pressure, gravity excluded: buoyancy is positive)."/>
    <Float64 name="torque" valueReference="20" causality="output" variability="continuous" unit="N.m/m" intermediateUpdate="true"
      description="Torque of the fluid on the body about its centre at the end of the step, N.m per metre of span, counter-clockwise positive (viscous shear; pressure on a circle has no moment)."/>
    <Float64 name="force.pressure.x" valueReference="21" causality="output" variability="continuous" unit="N/m" intermediateUpdate="true"
      description="Pressure part of force.x (integral of -p n over the surface, gauge pressure), N/m, positive towards +x."/>
    <Float64 name="force.pressure.y" valueReference="22" causality="output" variability="continuous" unit="N/m" intermediateUpdate="true"
      description="Pressure part of force.y (integral of -p n over the surface, gauge pressure), N/m, positive upward."/>
    <Float64 name="force.viscous.x" valueReference="23" causality="output" variability="continuous" unit="N/m" intermediateUpdate="true"
      description="Viscous part of force.x, N/m, positive towards +x."/>
    <Float64 name="force.viscous.y" valueReference="24" causality="output" variability="continuous" unit="N/m" intermediateUpdate="true"
      description="Viscous part of force.y, N/m, positive upward."/>
    <Float64 name="force_mean.x" valueReference="25" causality="output" variability="continuous" unit="N/m" intermediateUpdate="true"
      description="Impulse of the horizontal fluid force over the last communication step divided by its length, N/m, positive towards +x: Σ F Δt over the solver&apos;s sub-steps / h."/>
    <Float64 name="force_mean.y" valueReference="26" causality="output" variability="continuous" unit="N/m" intermediateUpdate="true"
      description="Impulse of the vertical fluid force over the last communication step divided by its length, N/m, positive upward: Σ F Δt over the solver&apos;s sub-steps / h."/>
    <Float64 name="added_mass" valueReference="27" causality="output" variability="continuous" unit="kg/m" intermediateUpdate="true"
      description="Current estimate of the heave added mass M_yy, kg per metre of span, from the pressure response to a unit vertical acceleration of the body, computed at the end of each communication step; 0 before the first step."/>
    <Float64 name="penetration" valueReference="28" causality="output" variability="continuous" unit="m" intermediateUpdate="true"
      description="Still-water level minus the cylinder&apos;s lowest point, m: negative above the water, positive once it enters."/>
    <Float64 name="wall.left.force" valueReference="29" causality="output" variability="continuous" unit="N/m" intermediateUpdate="true"
      description="Pressure force of the water on the left wall (x = 0), N per metre of span, positive pushing the wall outward (-x); only compression counts."/>
    <Float64 name="wall.right.force" valueReference="30" causality="output" variability="continuous" unit="N/m" intermediateUpdate="true"
      description="Pressure force of the water on the right wall (x = basin.width), N per metre of span, positive pushing the wall outward (+x); only compression counts."/>
    <Float64 name="runup.left" valueReference="31" causality="output" variability="continuous" unit="m" intermediateUpdate="true"
      description="Water level at the left wall, m above the floor (y = 0)."/>
    <Float64 name="runup.right" valueReference="32" causality="output" variability="continuous" unit="m" intermediateUpdate="true"
      description="Water level at the right wall, m above the floor (y = 0)."/>
    <Int32 name="solver.substeps" valueReference="33" causality="output" variability="discrete" intermediateUpdate="true"
      description="Internal time steps the solver took in the last communication step."/>
    <Int32 name="solver.ppe_iterations" valueReference="34" causality="output" variability="discrete" intermediateUpdate="true"
      description="Pressure-solver iterations summed over the internal steps of the last communication step."/>
    <Float64 name="solver.dt" valueReference="35" causality="output" variability="continuous" unit="s" intermediateUpdate="true"
      description="Length of the last internal time step, s."/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="18" dependencies="16 17" dependenciesKind="dependent dependent"/>
    <Output valueReference="19" dependencies="16 17" dependenciesKind="dependent dependent"/>
    <Output valueReference="20" dependencies="16 17" dependenciesKind="dependent dependent"/>
    <Output valueReference="21" dependencies="16 17" dependenciesKind="dependent dependent"/>
    <Output valueReference="22" dependencies="16 17" dependenciesKind="dependent dependent"/>
    <Output valueReference="23" dependencies="16 17" dependenciesKind="dependent dependent"/>
    <Output valueReference="24" dependencies="16 17" dependenciesKind="dependent dependent"/>
    <Output valueReference="25" dependencies="16 17" dependenciesKind="dependent dependent"/>
    <Output valueReference="26" dependencies="16 17" dependenciesKind="dependent dependent"/>
    <Output valueReference="27" dependencies=""/>
    <Output valueReference="28" dependencies=""/>
    <Output valueReference="29" dependencies=""/>
    <Output valueReference="30" dependencies=""/>
    <Output valueReference="31" dependencies=""/>
    <Output valueReference="32" dependencies=""/>
    <Output valueReference="33" dependencies=""/>
    <Output valueReference="34" dependencies=""/>
    <Output valueReference="35" dependencies=""/>
    <InitialUnknown valueReference="18"/>
    <InitialUnknown valueReference="19"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="22"/>
    <InitialUnknown valueReference="23"/>
    <InitialUnknown valueReference="24"/>
    <InitialUnknown valueReference="25"/>
    <InitialUnknown valueReference="26"/>
    <InitialUnknown valueReference="27"/>
    <InitialUnknown valueReference="28"/>
    <InitialUnknown valueReference="29"/>
    <InitialUnknown valueReference="30"/>
    <InitialUnknown valueReference="31"/>
    <InitialUnknown valueReference="32"/>
    <InitialUnknown valueReference="33"/>
    <InitialUnknown valueReference="34"/>
    <InitialUnknown valueReference="35"/>
  </ModelStructure>
</fmiModelDescription>
