//! The FMI 3.0 modelDescription.xml, written from the same variable table as FMI 2's, and the
//! instantiation token derived from its contents.
//!
//! FMI 3 names the types by size (`Float64` for FMI 2's Real, `Int32` for Integer), gives a String's
//! start value as a `<Start>` child, refers to variables by value reference in ModelStructure, and
//! declares the Co-Simulation capabilities this FMU has beyond FMI 2's: intermediate updates after
//! every sub-step (the outputs readable there: `intermediateUpdate="true"`) and the early return at the
//! body's contact with the water.

use crate::directional_derivative::{DIFFERENTIATED_OUTPUTS, DIFFERENTIATION_INPUTS};
use crate::model_description::{
    guid_of, write_default_experiment, write_log_categories, write_unit_definitions, xml_escape,
    MODEL_IDENTIFIER, MODEL_SUMMARY,
};
use crate::variables::{Causality, Variable, VariableType, VARIABLES};
use std::fmt::Write;

const TOKEN_PLACEHOLDER: &str = "@INSTANTIATION_TOKEN@";

/// FMI 3's independent variable `time` (every FMI 3 FMU declares exactly one), the value reference after
/// the variable table's (FMI 2 leaves it implicit, so it is not in the table): readable, the master time
/// the instance is at.
pub const TIME_VALUE_REFERENCE: u32 = VARIABLES.len() as u32;

/// The XML text of the FMI 3 modelDescription.xml.
pub fn model_description_fmi3_xml() -> String {
    let template = xml_with_token(TOKEN_PLACEHOLDER);
    template.replace(TOKEN_PLACEHOLDER, &guid_of(&template))
}

/// The instantiation token: a hash of the XML (with the token left out), so any change to a variable,
/// unit or capability changes it. It differs from the FMI 2 GUID (the XML differs).
pub fn instantiation_token() -> String {
    guid_of(&xml_with_token(TOKEN_PLACEHOLDER))
}

fn xml_with_token(token: &str) -> String {
    let mut x = String::new();
    let version = env!("CARGO_PKG_VERSION");
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str("<fmiModelDescription\n");
    x.push_str("  fmiVersion=\"3.0\"\n");
    x.push_str("  modelName=\"plunge\"\n");
    writeln!(x, "  instantiationToken=\"{token}\"").unwrap();
    writeln!(x, "  description=\"{}\"", xml_escape(MODEL_SUMMARY)).unwrap();
    writeln!(x, "  generationTool=\"plunge-fmu {version}\"").unwrap();
    writeln!(x, "  version=\"{version}\"").unwrap();
    x.push_str("  variableNamingConvention=\"structured\">\n");
    writeln!(
        x,
        "  <CoSimulation\n    modelIdentifier=\"{MODEL_IDENTIFIER}\"\n    needsExecutionTool=\"false\"\n    \
         canBeInstantiatedOnlyOncePerProcess=\"false\"\n    canGetAndSetFMUState=\"true\"\n    \
         canSerializeFMUState=\"true\"\n    providesDirectionalDerivatives=\"true\"\n    \
         providesAdjointDerivatives=\"true\"\n    providesPerElementDependencies=\"false\"\n    \
         canHandleVariableCommunicationStepSize=\"true\"\n    maxOutputDerivativeOrder=\"0\"\n    \
         providesIntermediateUpdate=\"true\"\n    mightReturnEarlyFromDoStep=\"true\"\n    \
         canReturnEarlyAfterIntermediateUpdate=\"true\"\n    hasEventMode=\"false\"\n    \
         providesEvaluateDiscreteStates=\"false\"/>"
    )
    .unwrap();
    write_unit_definitions(&mut x);
    write_log_categories(&mut x);
    write_default_experiment(&mut x);
    x.push_str("  <ModelVariables>\n");
    writeln!(
        x,
        "    <Float64 name=\"time\" valueReference=\"{TIME_VALUE_REFERENCE}\" causality=\"independent\" \
         variability=\"continuous\" unit=\"s\"\n      description=\"Simulation time, s (the master's).\"/>"
    )
    .unwrap();
    for v in VARIABLES {
        write_variable(&mut x, v);
    }
    x.push_str("  </ModelVariables>\n");
    write_model_structure(&mut x);
    x.push_str("</fmiModelDescription>\n");
    x
}

/// The FMI 3 element name of a variable's type.
fn element(kind: &VariableType) -> &'static str {
    match kind {
        VariableType::Real { .. } => "Float64",
        VariableType::Integer { .. } => "Int32",
        VariableType::String { .. } => "String",
    }
}

fn write_variable(x: &mut String, v: &Variable) {
    let mut attributes = format!(
        "name=\"{}\" valueReference=\"{}\" causality=\"{}\" variability=\"{}\"",
        xml_escape(v.name),
        v.var.value_reference(),
        v.causality.as_str(),
        v.variability.as_str()
    );
    if let Some(unit) = v.kind.unit() {
        write!(attributes, " unit=\"{}\"", xml_escape(unit)).unwrap();
    }
    let string_start = match v.kind {
        VariableType::String { start } => start,
        _ => None,
    };
    if string_start.is_none() {
        if let Some(start) = v.kind.start_text() {
            write!(attributes, " start=\"{}\"", xml_escape(&start)).unwrap();
        }
    }
    if v.causality == Causality::Output {
        // Published after every sub-step and readable inside fmi3DoStep's intermediate updates.
        attributes.push_str(" intermediateUpdate=\"true\"");
    }
    let name = element(&v.kind);
    write!(
        x,
        "    <{name} {attributes}\n      description=\"{}\"",
        xml_escape(v.description)
    )
    .unwrap();
    match string_start {
        Some(start) => writeln!(
            x,
            ">\n      <Start value=\"{}\"/>\n    </{name}>",
            xml_escape(start)
        )
        .unwrap(),
        None => x.push_str("/>\n"),
    }
}

/// Outputs with their dependencies (by value reference): the force outputs depend on the acceleration
/// inputs (through the added mass: the directional derivatives), every other output on no input; every
/// output is an initial unknown, calculated at initialization.
fn write_model_structure(x: &mut String) {
    x.push_str("  <ModelStructure>\n");
    let outputs = VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output);
    let inputs: Vec<String> = DIFFERENTIATION_INPUTS
        .iter()
        .map(|v| v.value_reference().to_string())
        .collect();
    for v in outputs.clone() {
        let vr = v.var.value_reference();
        if DIFFERENTIATED_OUTPUTS.contains(&v.var) {
            let kinds = vec!["dependent"; inputs.len()].join(" ");
            writeln!(
                x,
                "    <Output valueReference=\"{vr}\" dependencies=\"{}\" dependenciesKind=\"{kinds}\"/>",
                inputs.join(" ")
            )
            .unwrap();
        } else {
            writeln!(x, "    <Output valueReference=\"{vr}\" dependencies=\"\"/>").unwrap();
        }
    }
    for v in outputs {
        writeln!(
            x,
            "    <InitialUnknown valueReference=\"{}\"/>",
            v.var.value_reference()
        )
        .unwrap();
    }
    x.push_str("  </ModelStructure>\n");
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model_description::guid;
    use crate::variables::Var;

    #[test]
    fn the_token_is_in_the_xml_and_differs_from_the_fmi2_guid() {
        let xml = model_description_fmi3_xml();
        assert!(xml.contains(&format!("instantiationToken=\"{}\"", instantiation_token())));
        assert_ne!(instantiation_token(), guid());
        assert!(xml.contains("fmiVersion=\"3.0\""));
    }

    #[test]
    fn every_variable_is_declared_once_with_its_fmi3_type() {
        let xml = model_description_fmi3_xml();
        for v in VARIABLES {
            let opening = format!(
                "<{} name=\"{}\" valueReference=\"{}\"",
                element(&v.kind),
                v.name,
                v.var.value_reference()
            );
            assert_eq!(xml.matches(&opening).count(), 1, "{opening}");
        }
        assert!(xml.contains("<Start value=\"\"/>"));
        assert!(!xml.contains("<Real") && !xml.contains("<Integer"));
    }

    #[test]
    fn the_force_outputs_depend_on_the_acceleration_inputs_by_value_reference() {
        let xml = model_description_fmi3_xml();
        let (ax, ay) = (Var::BodyAx.value_reference(), Var::BodyAy.value_reference());
        let line = format!(
            "<Output valueReference=\"{}\" dependencies=\"{ax} {ay}\" dependenciesKind=\"dependent dependent\"/>",
            Var::ForceY.value_reference()
        );
        assert!(xml.contains(&line), "{line}");
        let line = format!(
            "<Output valueReference=\"{}\" dependencies=\"\"/>",
            Var::Penetration.value_reference()
        );
        assert!(xml.contains(&line));
        let n_outputs = VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .count();
        assert_eq!(xml.matches("<InitialUnknown ").count(), n_outputs);
        assert_eq!(
            xml.matches("intermediateUpdate=\"true\"").count(),
            n_outputs
        );
    }
}
