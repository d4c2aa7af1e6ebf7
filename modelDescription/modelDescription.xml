<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="plunge"
  guid="{432103f1-5ab9-60c8-5611-655cabeb1224}"
  description="2D incompressible SPH basin with a rigid circular cylinder whose motion is prescribed by the inputs; outputs the hydrodynamic force of the fluid on the cylinder per metre of span (SI units, y up, gauge pressure, gravity excluded)."
  generationTool="plunge-fmu 0.1.0"
  version="0.1.0"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="plunge"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>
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
    <!-- 1 -->
    <ScalarVariable name="fluid.density" valueReference="0" causality="parameter" variability="fixed"
      description="Reference density of the water, kg/m3 (overrides the scene&apos;s fluid.density).">
      <Real unit="kg/m3" start="1000.0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="fluid.viscosity" valueReference="1" causality="parameter" variability="fixed"
      description="Kinematic viscosity of the water, m2/s; 0 switches viscosity off (overrides fluid.viscosity).">
      <Real unit="m2/s" start="1e-6"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="fluid.gravity" valueReference="2" causality="parameter" variability="fixed"
      description="Magnitude of gravity, m/s2, acting along -y (overrides fluid.gravity).">
      <Real unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="basin.width" valueReference="3" causality="parameter" variability="fixed"
      description="Inner width of the basin, m: walls at x = 0 and x = basin.width (overrides basin.width).">
      <Real unit="m" start="1.0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="basin.height" valueReference="4" causality="parameter" variability="fixed"
      description="Height of the basin walls above the floor (y = 0), m (overrides basin.height).">
      <Real unit="m" start="0.9"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="basin.water_depth" valueReference="5" causality="parameter" variability="fixed"
      description="Depth of the still water, m: the free surface at rest is at y = basin.water_depth (overrides basin.water_depth).">
      <Real unit="m" start="0.3"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="body.radius" valueReference="6" causality="parameter" variability="fixed"
      description="Radius of the circular cylinder, m (overrides body.radius).">
      <Real unit="m" start="0.055"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="numerics.dx" valueReference="7" causality="parameter" variability="fixed"
      description="Initial particle spacing, m: the resolution; cost grows as 1/dx^3 (overrides numerics.dx).">
      <Real unit="m" start="0.005"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="numerics.dt_max" valueReference="8" causality="parameter" variability="fixed"
      description="Upper bound of the internal (sub-)step, s; the solver picks smaller steps for stability (overrides numerics.dt_max).">
      <Real unit="s" start="0.002"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="numerics.threads" valueReference="9" causality="parameter" variability="fixed"
      description="Worker threads of this instance; 0 = RAYON_NUM_THREADS or the CPU count (overrides numerics.threads).">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="input.jump_tolerance" valueReference="10" causality="parameter" variability="fixed"
      description="A new body.x/body.y input that differs from where the body&apos;s trajectory over the last step ended by more than this fraction of numerics.dx is logged as a warning (logStatusWarning) and fmi2DoStep returns fmi2Warning.">
      <Real start="0.5"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="scene" valueReference="11" causality="parameter" variability="fixed"
      description="Path of a plunge scene file (TOML); relative paths are taken from the FMU&apos;s resources folder; empty = resources/default_scene.toml. Parameters set by the master override the file&apos;s values; unset ones keep them.">
      <String start=""/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="body.x" valueReference="12" causality="input" variability="continuous"
      description="Horizontal position of the cylinder&apos;s centre at the start of the step, m, from the left wall (x = 0).">
      <Real unit="m" start="0.5"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="body.y" valueReference="13" causality="input" variability="continuous"
      description="Vertical position of the cylinder&apos;s centre at the start of the step, m, above the floor (y = 0, y up); the default puts its bottom 0.5 m above the still water.">
      <Real unit="m" start="0.855"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="body.vx" valueReference="14" causality="input" variability="continuous"
      description="Horizontal velocity of the cylinder at the start of the step, m/s, positive towards +x.">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="body.vy" valueReference="15" causality="input" variability="continuous"
      description="Vertical velocity of the cylinder at the start of the step, m/s, positive upward (an entry has body.vy &lt; 0).">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="body.ax" valueReference="16" causality="input" variability="continuous"
      description="Horizontal acceleration of the cylinder over the step, m/s2 (optional; within the step x(s) = x + vx s + ax s^2/2).">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="body.ay" valueReference="17" causality="input" variability="continuous"
      description="Vertical acceleration of the cylinder over the step, m/s2, positive upward (optional; within the step y(s) = y + vy s + ay s^2/2).">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="force.x" valueReference="18" causality="output" variability="continuous"
      description="Horizontal force of the fluid on the body at the end of the step, N per metre of span, positive towards +x (pressure + viscous, gravity excluded).">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="force.y" valueReference="19" causality="output" variability="continuous"
      description="Vertical force of the fluid on the body at the end of the step, N per metre of span, positive upward (pressure + viscous, gauge pressure, gravity excluded: buoyancy is positive).">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="torque" valueReference="20" causality="output" variability="continuous"
      description="Torque of the fluid on the body about its centre at the end of the step, N.m per metre of span, counter-clockwise positive (viscous shear; pressure on a circle has no moment).">
      <Real unit="N.m/m"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="force.pressure.x" valueReference="21" causality="output" variability="continuous"
      description="Pressure part of force.x (integral of -p n over the surface, gauge pressure), N/m, positive towards +x.">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="force.pressure.y" valueReference="22" causality="output" variability="continuous"
      description="Pressure part of force.y (integral of -p n over the surface, gauge pressure), N/m, positive upward.">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="force.viscous.x" valueReference="23" causality="output" variability="continuous"
      description="Viscous part of force.x, N/m, positive towards +x.">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="force.viscous.y" valueReference="24" causality="output" variability="continuous"
      description="Viscous part of force.y, N/m, positive upward.">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="force_mean.x" valueReference="25" causality="output" variability="continuous"
      description="Impulse of the horizontal fluid force over the last communication step divided by its length, N/m, positive towards +x: Σ F Δt over the solver&apos;s sub-steps / h.">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="force_mean.y" valueReference="26" causality="output" variability="continuous"
      description="Impulse of the vertical fluid force over the last communication step divided by its length, N/m, positive upward: Σ F Δt over the solver&apos;s sub-steps / h.">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="added_mass" valueReference="27" causality="output" variability="continuous"
      description="Current estimate of the heave added mass M_yy, kg per metre of span, from the pressure response to a unit vertical acceleration of the body, computed at the end of each communication step; 0 before the first step.">
      <Real unit="kg/m"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="penetration" valueReference="28" causality="output" variability="continuous"
      description="Still-water level minus the cylinder&apos;s lowest point, m: negative above the water, positive once it enters.">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="wall.left.force" valueReference="29" causality="output" variability="continuous"
      description="Pressure force of the water on the left wall (x = 0), N per metre of span, positive pushing the wall outward (-x); only compression counts.">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="wall.right.force" valueReference="30" causality="output" variability="continuous"
      description="Pressure force of the water on the right wall (x = basin.width), N per metre of span, positive pushing the wall outward (+x); only compression counts.">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="runup.left" valueReference="31" causality="output" variability="continuous"
      description="Water level at the left wall, m above the floor (y = 0).">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="runup.right" valueReference="32" causality="output" variability="continuous"
      description="Water level at the right wall, m above the floor (y = 0).">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="solver.substeps" valueReference="33" causality="output" variability="discrete"
      description="Internal time steps the solver took in the last communication step.">
      <Integer/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="solver.ppe_iterations" valueReference="34" causality="output" variability="discrete"
      description="Pressure-solver iterations summed over the internal steps of the last communication step.">
      <Integer/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="solver.dt" valueReference="35" causality="output" variability="continuous"
      description="Length of the last internal time step, s.">
      <Real unit="s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="19" dependencies="17 18" dependenciesKind="dependent dependent"/>
      <Unknown index="20" dependencies="17 18" dependenciesKind="dependent dependent"/>
      <Unknown index="21" dependencies="17 18" dependenciesKind="dependent dependent"/>
      <Unknown index="22" dependencies="17 18" dependenciesKind="dependent dependent"/>
      <Unknown index="23" dependencies="17 18" dependenciesKind="dependent dependent"/>
      <Unknown index="24" dependencies="17 18" dependenciesKind="dependent dependent"/>
      <Unknown index="25" dependencies="17 18" dependenciesKind="dependent dependent"/>
      <Unknown index="26" dependencies="17 18" dependenciesKind="dependent dependent"/>
      <Unknown index="27" dependencies="17 18" dependenciesKind="dependent dependent"/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
