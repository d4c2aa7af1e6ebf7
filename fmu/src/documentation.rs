//! documentation/index.html of the FMU, written from the variable table.

use crate::model_description::{guid, xml_escape, MODEL_SUMMARY};
use crate::model_description_fmi3::instantiation_token;
use crate::variables::{Causality, LogCategory, VariableType, DEFAULT_EXPERIMENT, VARIABLES};
use std::fmt::Write;

/// The HTML page: what the FMU does, how a step works, and every variable with unit and sign convention.
pub fn documentation_html() -> String {
    let mut h = String::new();
    let e = &DEFAULT_EXPERIMENT;
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    h.push_str("<title>plunge FMU</title>\n");
    h.push_str(
        "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}\
         table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:.2em .5em;vertical-align:top}\
         code{white-space:nowrap}</style>\n",
    );
    h.push_str("</head>\n<body>\n<h1>plunge: FMI 2.0 and FMI 3.0 Co-Simulation FMU</h1>\n");
    writeln!(h, "<p>{}</p>", xml_escape(MODEL_SUMMARY)).unwrap();
    writeln!(
        h,
        "<p>Model identifier <code>plunge</code>; FMI 2.0 GUID <code>{}</code>, FMI 3.0 instantiation token \
         <code>{}</code>. The same shared library serves both standards (<code>plunge.fmu</code> and \
         <code>plunge-fmi3.fmu</code>), from the same variable table and the same solver: the same inputs at \
         the same communication points give the same bits in every output.</p>",
        guid(),
        instantiation_token()
    )
    .unwrap();
    h.push_str(
        "<h2>How it works</h2>\n<ul>\n\
         <li>The scene (basin, water, cylinder, numerics) is read when initialization ends from the \
         <code>scene</code> parameter, or from <code>resources/default_scene.toml</code> when it is empty; \
         every parameter the master sets overrides the file's value.</li>\n\
         <li>The water is laid out at <code>fmi2ExitInitializationMode</code> around the cylinder where the \
         inputs <code>body.x</code>, <code>body.y</code> put it (no water inside the body), so the cylinder \
         may start above the water, on the surface or submerged.</li>\n\
         <li>Within a step from t to t + h the body moves along x + v s + a s&sup2;/2 from the inputs at t; \
         at the next step the inputs are taken as the new state. A position input that jumps away from where \
         the last step ended by more than <code>input.jump_tolerance</code> &times; <code>numerics.dx</code> \
         is logged as a warning; a NaN or a cylinder outside the basin or through the floor is refused with \
         fmi2Error, and the instance can be restored with fmi2SetFMUstate.</li>\n\
         <li>The FMU sub-steps internally with its own adaptive time step and lands exactly on t + h; \
         any communication step size is accepted. Sub-steps also land on every multiple of \
         <code>numerics.sync_interval</code> (1 ms, a scene key), so communication steps that are \
         multiples of it (1 ms, 5 ms, ...) give the same results. A step that would end after the \
         stopTime given to fmi2SetupExperiment is refused.</li>\n\
         <li>fmi2GetFMUstate, fmi2SetFMUstate and state serialization are supported; a restored state \
         continues bit for bit.</li>\n</ul>\n",
    );
    writeln!(
        h,
        "<p>Default experiment: {:?} s to {:?} s, communication step {:?} s.</p>",
        e.start_time, e.stop_time, e.step_size
    )
    .unwrap();
    h.push_str(
        "<h2>Conventions</h2>\n<p>SI units; x to the right from the left wall, y up from the floor; \
         gauge pressure (zero at the free surface); forces per metre of span; the force is that of the \
         fluid on the body, gravity excluded (a body at rest under water feels its buoyancy as a positive \
         <code>force.y</code>).</p>\n",
    );
    h.push_str(
        "<h2>Directional derivatives</h2>\n<p><code>fmi2GetDirectionalDerivative</code> gives the force \
         outputs' response to the acceleration inputs: &#8706;F<sub>i</sub>/&#8706;a<sub>j</sub> = \
         &minus;M<sub>ij</sub> for <code>force.x/y</code>, <code>force.pressure.x/y</code> and \
         <code>force_mean.x/y</code> with respect to <code>body.ax</code>, <code>body.ay</code>, M the \
         added-mass matrix the solver measures at the end of every communication step from the pressure \
         responses to unit accelerations (<code>added_mass</code> is M<sub>yy</sub>); the viscous parts and \
         the torque do not respond (0). It is the Jacobian a master needs to couple a light body stably \
         (moving &minus;M a to the body's side of Newton's law). It holds for an acceleration held over the \
         next step at the geometry of the last step's end, and is zero before the first step and while the \
         body is out of the water. Derivatives with respect to position or velocity, and of other outputs, \
         are not provided: such a request returns fmi2Error with a message and leaves the instance as it \
         was. ModelStructure declares the force outputs dependent on <code>body.ax</code> and \
         <code>body.ay</code> and every other output on no input.</p>\n",
    );
    h.push_str(FMI3_SECTION);
    for (title, causality) in [
        ("Parameters", Causality::Parameter),
        ("Inputs", Causality::Input),
        ("Outputs", Causality::Output),
    ] {
        writeln!(h, "<h2>{title}</h2>").unwrap();
        h.push_str(
            "<table>\n<tr><th>name</th><th>value reference</th><th>type</th><th>unit</th>\
             <th>start</th><th>description</th></tr>\n",
        );
        for v in VARIABLES.iter().filter(|v| v.causality == causality) {
            let start = match v.kind {
                VariableType::String { start: Some("") } => "(empty)".to_string(),
                _ => v.kind.start_text().unwrap_or_default(),
            };
            writeln!(
                h,
                "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                xml_escape(v.name),
                v.var.value_reference(),
                v.kind.element(),
                xml_escape(v.kind.unit().unwrap_or("")),
                xml_escape(&start),
                xml_escape(v.description)
            )
            .unwrap();
        }
        h.push_str("</table>\n");
    }
    h.push_str("<h2>Log categories</h2>\n<ul>\n");
    for c in LogCategory::ALL {
        writeln!(
            h,
            "<li><code>{}</code>: {}</li>",
            c.name(),
            xml_escape(c.description())
        )
        .unwrap();
    }
    h.push_str("</ul>\n</body>\n</html>\n");
    h
}

/// What the FMI 3.0 FMU adds to the FMI 2.0 one.
const FMI3_SECTION: &str = "<h2>FMI 3.0</h2>\n<ul>\n\
<li>Co-Simulation only (<code>fmi3InstantiateModelExchange</code> and \
<code>fmi3InstantiateScheduledExecution</code> return NULL with the reason logged), without Event Mode \
(<code>hasEventMode=\"false\"</code>: instantiate with <code>eventModeUsed = false</code>), clocks or \
structural parameters. Variables are Float64, Int32 and String (FMI 2's Real, Integer, String), with the \
same value references; <code>time</code> is the independent variable. \
<code>fmi3EnterInitializationMode</code> takes the start and stop time that FMI 2 gives to \
<code>fmi2SetupExperiment</code>.</li>\n\
<li><b>Intermediate updates</b> (<code>providesIntermediateUpdate</code>): with an \
<code>intermediateUpdate</code> callback, the FMU calls it after every internal sub-step of \
<code>fmi3DoStep</code> with that sub-step's time; the outputs are then those of the sub-step \
(<code>intermediateUpdate=\"true\"</code>) and may be read with <code>fmi3GetFloat64</code> or \
<code>fmi3GetInt32</code> inside the callback (nothing may be set).</li>\n\
<li><b>Early return</b> (<code>mightReturnEarlyFromDoStep</code>, \
<code>canReturnEarlyAfterIntermediateUpdate</code>): instantiated with <code>earlyReturnAllowed</code>, \
<code>fmi3DoStep</code> ends at the sub-step where the body touches the water and at the one where it \
leaves it, with <code>*earlyReturn = true</code> and <code>*lastSuccessfulTime</code> that sub-step's time; \
the instance is then at that time, and the next step starts there (with the inputs at that time). The body \
touches the water when the pressure part of the fluid's load on it becomes non-zero: the solver counts a ring \
particle of the body as wet once a fluid particle lies within 1.5 <code>numerics.dx</code> of its surface \
point, so the contact is seen to within that distance (the viscous part reaches about 2 dx and is not \
used). An <code>earlyReturnRequested</code> from the callback ends the step at the sub-step of that \
callback. A contact at the last sub-step of a step is no early return (the step ended there anyway). After \
an early return <code>added_mass</code> and the directional derivatives are those of the last step that \
ran to its end (the added mass is measured at the last sub-step of a complete step).</li>\n\
<li><b>Directional and adjoint derivatives</b> (<code>fmi3GetDirectionalDerivative</code>, \
<code>fmi3GetAdjointDerivative</code>): the same Jacobian as FMI 2's, &#8706;F<sub>i</sub>/&#8706;a<sub>j</sub> \
= &minus;M<sub>ij</sub> of the force outputs by <code>body.ax</code>, <code>body.ay</code>: the added mass, \
valid as the instantaneous linear response of the load to the body's acceleration at fixed positions and \
velocities. The load's actual response over a step is linear in the acceleration; the measured added mass is \
its slope to within the discretisation (15 % below it at dx = 18 mm, 5 % at 10 mm, for a cylinder held \
0.15 m deep). <code>fmi3GetVariableDependencies</code> gives the ModelStructure's dependencies.</li>\n\
<li>FMU states (<code>fmi3GetFMUState</code>, serialization) as in FMI 2; output derivatives are not \
provided.</li>\n</ul>\n";
