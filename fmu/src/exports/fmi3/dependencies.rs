//! The dependencies of the outputs on the inputs, as ModelStructure declares them: the force outputs
//! depend on body.ax and body.ay (through the added mass, `dependenciesKind = "dependent"`), the other
//! outputs on no input.

use super::super::guard::output_array;
use super::{guarded, out_pointer};
use crate::directional_derivative::{DIFFERENTIATED_OUTPUTS, DIFFERENTIATION_INPUTS};
use crate::fmi2_types::Status;
use crate::fmi3_state_machine::Fmi3Function;
use crate::fmi3_types::{
    fmi3DependencyKind, fmi3Instance, fmi3ValueReference, Fmi3Status, FMI3_DEPENDENT,
};
use crate::fmu_error::FmuError;
use crate::variables::{Causality, Var};

/// The inputs an output depends on, or an error for a value reference that is not an output.
pub fn output_dependencies(vr: u32) -> Result<&'static [Var], FmuError> {
    let var = Var::from_value_reference(vr)
        .ok_or_else(|| FmuError::new(format!("no variable has value reference {vr}")))?;
    if var.spec().causality != Causality::Output {
        return Err(FmuError::new(format!(
            "`{}` (value reference {vr}) is not an output: only outputs have dependencies in \
             ModelStructure",
            var.spec().name
        )));
    }
    Ok(if DIFFERENTIATED_OUTPUTS.contains(&var) {
        &DIFFERENTIATION_INPUTS
    } else {
        &[]
    })
}

/// # Safety
/// `instance` must be NULL or a live instance; `nDependencies` must be NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    value_reference: fmi3ValueReference,
    n_dependencies: *mut usize,
) -> Fmi3Status {
    guarded(
        instance,
        Fmi3Function::GetNumberOfVariableDependencies,
        |_| {
            // SAFETY: NULL or writable by the caller's contract.
            let out = unsafe { out_pointer(n_dependencies, "nDependencies")? };
            *out = output_dependencies(value_reference)?.len();
            Ok(Status::Ok)
        },
    )
}

/// Writes the `nDependencies` inputs `dependent` depends on (every variable is a scalar: element
/// indices 0).
///
/// # Safety
/// `instance` must be NULL or a live instance; the four arrays must hold `nDependencies` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    dependent: fmi3ValueReference,
    element_indices_of_dependent: *mut usize,
    independents: *mut fmi3ValueReference,
    element_indices_of_independents: *mut usize,
    dependency_kinds: *mut fmi3DependencyKind,
    n_dependencies: usize,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::GetVariableDependencies, |_| {
        let inputs = output_dependencies(dependent)?;
        if n_dependencies != inputs.len() {
            return Err(FmuError::new(format!(
                "nDependencies = {n_dependencies}, but value reference {dependent} has {} (ask \
                 fmi3GetNumberOfVariableDependencies)",
                inputs.len()
            )));
        }
        // SAFETY: n_dependencies writable elements each, by the caller's contract.
        let (own, vrs, elements, kinds) = unsafe {
            (
                output_array(
                    element_indices_of_dependent,
                    n_dependencies,
                    "elementIndicesOfDependent",
                )?,
                output_array(independents, n_dependencies, "independents")?,
                output_array(
                    element_indices_of_independents,
                    n_dependencies,
                    "elementIndicesOfIndependents",
                )?,
                output_array(dependency_kinds, n_dependencies, "dependencyKinds")?,
            )
        };
        for (k, input) in inputs.iter().enumerate() {
            own[k] = 0;
            vrs[k] = input.value_reference();
            elements[k] = 0;
            kinds[k] = FMI3_DEPENDENT;
        }
        Ok(Status::Ok)
    })
}
