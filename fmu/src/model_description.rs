//! modelDescription.xml, written from the variable table, and the GUID derived from its contents.

use crate::directional_derivative::{DIFFERENTIATED_OUTPUTS, DIFFERENTIATION_INPUTS};
use crate::variables::{Causality, LogCategory, Variable, DEFAULT_EXPERIMENT, UNITS, VARIABLES};
use std::fmt::Write;

/// The model identifier: the binary is `binaries/linux64/plunge.so` and the functions carry no prefix.
pub const MODEL_IDENTIFIER: &str = "plunge";

const GUID_PLACEHOLDER: &str = "@GUID@";

/// The XML text of modelDescription.xml.
pub fn model_description_xml() -> String {
    let template = xml_with_guid(GUID_PLACEHOLDER);
    template.replace(GUID_PLACEHOLDER, &guid_of(&template))
}

/// The GUID of this build's variable table and capabilities: a hash of the XML it writes (with the GUID
/// left out), so any change to a variable, unit, start value or description changes it.
pub fn guid() -> String {
    guid_of(&xml_with_guid(GUID_PLACEHOLDER))
}

pub(crate) fn guid_of(text: &str) -> String {
    let h = fnv1a_128(text.as_bytes());
    let hex = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// FNV-1a, 128 bits.
fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u128::from(b)).wrapping_mul(PRIME))
}

/// Escapes text for an XML attribute value in double quotes.
pub fn xml_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            _ => out.push(c),
        }
    }
    out
}

/// One-line summary used in the XML and the documentation.
pub const MODEL_SUMMARY: &str = "2D incompressible SPH basin with a rigid circular cylinder whose motion is prescribed by the inputs; outputs the hydrodynamic force of the fluid on the cylinder per metre of span (SI units, y up, gauge pressure, gravity excluded).";

fn xml_with_guid(guid: &str) -> String {
    let mut x = String::new();
    let version = env!("CARGO_PKG_VERSION");
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str("<fmiModelDescription\n");
    x.push_str("  fmiVersion=\"2.0\"\n");
    x.push_str("  modelName=\"plunge\"\n");
    writeln!(x, "  guid=\"{guid}\"").unwrap();
    writeln!(x, "  description=\"{}\"", xml_escape(MODEL_SUMMARY)).unwrap();
    writeln!(x, "  generationTool=\"plunge-fmu {version}\"").unwrap();
    writeln!(x, "  version=\"{version}\"").unwrap();
    x.push_str("  variableNamingConvention=\"structured\"\n");
    x.push_str("  numberOfEventIndicators=\"0\">\n");
    writeln!(
        x,
        "  <CoSimulation\n    modelIdentifier=\"{MODEL_IDENTIFIER}\"\n    needsExecutionTool=\"false\"\n    \
         canHandleVariableCommunicationStepSize=\"true\"\n    canInterpolateInputs=\"false\"\n    \
         maxOutputDerivativeOrder=\"0\"\n    canRunAsynchronuously=\"false\"\n    \
         canBeInstantiatedOnlyOncePerProcess=\"false\"\n    canNotUseMemoryManagementFunctions=\"true\"\n    \
         canGetAndSetFMUstate=\"true\"\n    canSerializeFMUstate=\"true\"\n    \
         providesDirectionalDerivative=\"true\"/>"
    )
    .unwrap();

    write_unit_definitions(&mut x);
    write_log_categories(&mut x);

    write_default_experiment(&mut x);

    x.push_str("  <ModelVariables>\n");
    for (k, v) in VARIABLES.iter().enumerate() {
        write_variable(&mut x, k + 1, v);
    }
    x.push_str("  </ModelVariables>\n");

    x.push_str("  <ModelStructure>\n    <Outputs>\n");
    let outputs: Vec<usize> = VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(k, _)| k + 1)
        .collect();
    // The force outputs depend directly on the acceleration inputs (through the added mass, the
    // directional derivatives provided); every other output on no input at a communication point.
    let index_of = |var| {
        VARIABLES
            .iter()
            .position(|v| v.var == var)
            .expect("in the table")
            + 1
    };
    let inputs: Vec<String> = DIFFERENTIATION_INPUTS
        .iter()
        .map(|&v| index_of(v).to_string())
        .collect();
    for index in &outputs {
        let var = VARIABLES[index - 1].var;
        if DIFFERENTIATED_OUTPUTS.contains(&var) {
            let kinds = vec!["dependent"; inputs.len()].join(" ");
            writeln!(
                x,
                "      <Unknown index=\"{index}\" dependencies=\"{}\" dependenciesKind=\"{kinds}\"/>",
                inputs.join(" ")
            )
            .unwrap();
        } else {
            writeln!(x, "      <Unknown index=\"{index}\" dependencies=\"\"/>").unwrap();
        }
    }
    x.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    // Every output is `calculated` at initialization (the fluid is laid out around the body there).
    for index in &outputs {
        writeln!(x, "      <Unknown index=\"{index}\"/>").unwrap();
    }
    x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n");
    x.push_str("</fmiModelDescription>\n");
    x
}

/// The DefaultExperiment element (the same in FMI 2 and 3).
pub(crate) fn write_default_experiment(x: &mut String) {
    let e = &DEFAULT_EXPERIMENT;
    writeln!(
        x,
        "  <DefaultExperiment startTime=\"{:?}\" stopTime=\"{:?}\" stepSize=\"{:?}\"/>",
        e.start_time, e.stop_time, e.step_size
    )
    .unwrap();
}

/// The UnitDefinitions element (the same in FMI 2 and 3).
pub(crate) fn write_unit_definitions(x: &mut String) {
    x.push_str("  <UnitDefinitions>\n");
    for u in UNITS {
        let mut exponents = String::new();
        for (name, e) in [("kg", u.kg), ("m", u.m), ("s", u.s)] {
            if e != 0 {
                write!(exponents, " {name}=\"{e}\"").unwrap();
            }
        }
        writeln!(
            x,
            "    <Unit name=\"{}\">\n      <BaseUnit{exponents}/>\n    </Unit>",
            xml_escape(u.name)
        )
        .unwrap();
    }
    x.push_str("  </UnitDefinitions>\n");
}

/// The LogCategories element (the same in FMI 2 and 3).
pub(crate) fn write_log_categories(x: &mut String) {
    x.push_str("  <LogCategories>\n");
    for c in LogCategory::ALL {
        writeln!(
            x,
            "    <Category name=\"{}\" description=\"{}\"/>",
            c.name(),
            xml_escape(c.description())
        )
        .unwrap();
    }
    x.push_str("  </LogCategories>\n");
}

fn write_variable(x: &mut String, index: usize, v: &Variable) {
    writeln!(x, "    <!-- {index} -->").unwrap();
    writeln!(
        x,
        "    <ScalarVariable name=\"{}\" valueReference=\"{}\" causality=\"{}\" variability=\"{}\"\n      description=\"{}\">",
        xml_escape(v.name),
        v.var.value_reference(),
        v.causality.as_str(),
        v.variability.as_str(),
        xml_escape(v.description)
    )
    .unwrap();
    let mut attributes = String::new();
    if let Some(unit) = v.kind.unit() {
        write!(attributes, " unit=\"{}\"", xml_escape(unit)).unwrap();
    }
    if let Some(start) = v.kind.start_text() {
        write!(attributes, " start=\"{}\"", xml_escape(&start)).unwrap();
    }
    writeln!(x, "      <{}{attributes}/>", v.kind.element()).unwrap();
    x.push_str("    </ScalarVariable>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_guid_is_deterministic_and_in_the_xml() {
        let xml = model_description_xml();
        assert_eq!(guid(), guid());
        assert!(xml.contains(&format!("guid=\"{}\"", guid())));
        assert_eq!(guid().len(), 38);
    }

    #[test]
    fn a_changed_description_changes_the_guid() {
        let a = guid_of(&xml_with_guid(GUID_PLACEHOLDER));
        let b = guid_of(&xml_with_guid(GUID_PLACEHOLDER).replace("N/m", "N/mm"));
        assert_ne!(a, b);
    }

    #[test]
    fn escaping_covers_the_five_entities() {
        assert_eq!(xml_escape("a<b>&\"'"), "a&lt;b&gt;&amp;&quot;&apos;");
    }

    #[test]
    fn outputs_are_listed_in_model_structure_in_index_order() {
        let xml = model_description_xml();
        let n_outputs = VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .count();
        assert_eq!(xml.matches("<Unknown index=").count(), 2 * n_outputs);
        let first_output = VARIABLES
            .iter()
            .position(|v| v.causality == Causality::Output)
            .unwrap()
            + 1;
        assert!(xml.contains(&format!(
            "<Outputs>\n      <Unknown index=\"{first_output}\" dependencies="
        )));
    }

    /// The force outputs declare their dependence on body.ax and body.ay (the directional derivatives
    /// provided), every other output none.
    #[test]
    fn the_force_outputs_depend_on_the_acceleration_inputs() {
        let xml = model_description_xml();
        let index = |name: &str| VARIABLES.iter().position(|v| v.name == name).unwrap() + 1;
        let (ax, ay) = (index("body.ax"), index("body.ay"));
        for name in ["force.y", "force_mean.x", "torque"] {
            let line = format!(
                "<Unknown index=\"{}\" dependencies=\"{ax} {ay}\" dependenciesKind=\"dependent dependent\"/>",
                index(name)
            );
            assert!(xml.contains(&line), "{name}: {line}");
        }
        let line = format!(
            "<Unknown index=\"{}\" dependencies=\"\"/>",
            index("penetration")
        );
        assert!(xml.contains(&line));
        assert!(xml.contains("providesDirectionalDerivative=\"true\""));
    }
}
