//! The FMI 3.0 Co-Simulation call sequence (FMI 3.0.1, section 4.2, the state machine of Co-Simulation):
//! which function may be called in which state.
//!
//! An instance has one state, `MachineState`, whichever standard created it; FMI 3's states map onto it
//! one to one where they exist in this FMU: *Instantiated*, *Initialization Mode*, *Step Mode* (FMI 2's
//! step complete), *Intermediate Update Mode* (FMI 2's step in progress: the FMU is inside `fmi3DoStep`
//! and has called the importer's `intermediateUpdate`), *Terminated*, and the error states. This FMU has
//! no Configuration, Event, Clock Activation or Reconfiguration Mode (`hasEventMode = false`, no
//! structural parameters, no clocks): the functions that would enter them are refused where called.

use crate::state_machine::MachineState::{self, *};

/// Every exported `fmi3*` function that takes an instance, for its mask and its name in messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fmi3Function {
    SetDebugLogging,
    FreeInstance,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetFloat64,
    GetInt32,
    GetBoolean,
    GetString,
    SetFloat64,
    SetInt32,
    SetBoolean,
    SetString,
    /// A getter of a type this FMU has no variables of (`fmi3GetFloat32`, `fmi3GetBinary`, ...).
    GetAbsentType(&'static str),
    /// A setter of a type this FMU has no variables of.
    SetAbsentType(&'static str),
    GetNumberOfVariableDependencies,
    GetVariableDependencies,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeserializeFmuState,
    GetDirectionalDerivative,
    GetAdjointDerivative,
    DoStep,
    /// A function of a mode or feature this FMU does not have (`fmi3EnterEventMode`, `fmi3GetClock`,
    /// `fmi3EnterConfigurationMode`, `fmi3GetOutputDerivatives`, ...): callable in any live state,
    /// it explains what is missing and leaves the state as it was.
    Unsupported(&'static str),
}

const fn mask(states: &[MachineState]) -> u32 {
    let mut m = 0;
    let mut k = 0;
    while k < states.len() {
        m |= states[k] as u32;
        k += 1;
    }
    m
}

/// Where an instance exists and has not failed fatally.
const ANY_LIVE: u32 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    Terminated,
    Error,
]);
/// Not inside `fmi3DoStep`'s intermediate update, not fatal.
const NOT_STEPPING: u32 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
]);
/// Where values can be read: also inside an intermediate update (`intermediateVariableGetAllowed`).
const READABLE: u32 = mask(&[
    InitializationMode,
    StepComplete,
    StepInProgress,
    Terminated,
    Error,
]);
/// Where parameters (before initialization ends) and inputs (also in Step Mode) can be set.
const SETTABLE: u32 = mask(&[Instantiated, InitializationMode, StepComplete]);

impl Fmi3Function {
    /// The C name, for messages.
    pub fn name(self) -> &'static str {
        use Fmi3Function as F;
        match self {
            F::SetDebugLogging => "fmi3SetDebugLogging",
            F::FreeInstance => "fmi3FreeInstance",
            F::EnterInitializationMode => "fmi3EnterInitializationMode",
            F::ExitInitializationMode => "fmi3ExitInitializationMode",
            F::Terminate => "fmi3Terminate",
            F::Reset => "fmi3Reset",
            F::GetFloat64 => "fmi3GetFloat64",
            F::GetInt32 => "fmi3GetInt32",
            F::GetBoolean => "fmi3GetBoolean",
            F::GetString => "fmi3GetString",
            F::SetFloat64 => "fmi3SetFloat64",
            F::SetInt32 => "fmi3SetInt32",
            F::SetBoolean => "fmi3SetBoolean",
            F::SetString => "fmi3SetString",
            F::GetAbsentType(name) | F::SetAbsentType(name) | F::Unsupported(name) => name,
            F::GetNumberOfVariableDependencies => "fmi3GetNumberOfVariableDependencies",
            F::GetVariableDependencies => "fmi3GetVariableDependencies",
            F::GetFmuState => "fmi3GetFMUState",
            F::SetFmuState => "fmi3SetFMUState",
            F::FreeFmuState => "fmi3FreeFMUState",
            F::SerializedFmuStateSize => "fmi3SerializedFMUStateSize",
            F::SerializeFmuState => "fmi3SerializeFMUState",
            F::DeserializeFmuState => "fmi3DeserializeFMUState",
            F::GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
            F::GetAdjointDerivative => "fmi3GetAdjointDerivative",
            F::DoStep => "fmi3DoStep",
        }
    }

    /// The states this function may be called in.
    pub fn allowed_states(self) -> u32 {
        use Fmi3Function as F;
        match self {
            F::SetDebugLogging | F::Unsupported(_) => ANY_LIVE,
            // Freeing is allowed after a fatal error too, so that nothing leaks.
            F::FreeInstance => NOT_STEPPING | Fatal.bit(),
            F::Reset => NOT_STEPPING,
            F::EnterInitializationMode => mask(&[Instantiated]),
            F::ExitInitializationMode => mask(&[InitializationMode]),
            F::Terminate => mask(&[StepComplete]),
            F::GetFloat64 | F::GetInt32 | F::GetBoolean | F::GetString | F::GetAbsentType(_) => {
                READABLE
            }
            F::SetFloat64 | F::SetInt32 | F::SetBoolean | F::SetString | F::SetAbsentType(_) => {
                SETTABLE
            }
            F::GetNumberOfVariableDependencies | F::GetVariableDependencies => {
                READABLE | Instantiated.bit()
            }
            F::GetFmuState
            | F::SetFmuState
            | F::FreeFmuState
            | F::SerializedFmuStateSize
            | F::SerializeFmuState
            | F::DeserializeFmuState => NOT_STEPPING,
            F::GetDirectionalDerivative | F::GetAdjointDerivative => {
                mask(&[InitializationMode, StepComplete, Terminated, Error])
            }
            F::DoStep => mask(&[StepComplete]),
        }
    }

    pub fn allowed_in(self, state: MachineState) -> bool {
        self.allowed_states() & state.bit() != 0
    }
}

/// A state as FMI 3 names it, for messages.
pub fn fmi3_state_name(state: MachineState) -> &'static str {
    match state {
        StartAndEnd => "start and end",
        Instantiated => "instantiated",
        InitializationMode => "initialization mode",
        StepComplete => "step mode",
        StepInProgress => "intermediate update mode",
        StepFailed => "step failed",
        StepCanceled => "step canceled",
        Terminated => "terminated",
        Error => "error",
        Fatal => "fatal",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn do_step_only_in_step_mode() {
        for s in MachineState::ALL {
            assert_eq!(Fmi3Function::DoStep.allowed_in(s), s == StepComplete, "{s}");
        }
    }

    #[test]
    fn inside_an_intermediate_update_values_are_read_only_and_nothing_else_runs() {
        assert!(Fmi3Function::GetFloat64.allowed_in(StepInProgress));
        for f in [
            Fmi3Function::SetFloat64,
            Fmi3Function::DoStep,
            Fmi3Function::FreeInstance,
            Fmi3Function::Reset,
            Fmi3Function::GetFmuState,
            Fmi3Function::Terminate,
            Fmi3Function::GetDirectionalDerivative,
        ] {
            assert!(!f.allowed_in(StepInProgress), "{}", f.name());
        }
    }

    #[test]
    fn after_a_fatal_error_only_freeing_works() {
        assert!(Fmi3Function::FreeInstance.allowed_in(Fatal));
        for f in [
            Fmi3Function::SetDebugLogging,
            Fmi3Function::Reset,
            Fmi3Function::GetFloat64,
            Fmi3Function::Unsupported("fmi3GetClock"),
        ] {
            assert!(!f.allowed_in(Fatal), "{}", f.name());
        }
    }

    #[test]
    fn step_mode_is_named_as_fmi3_names_it() {
        assert_eq!(fmi3_state_name(StepComplete), "step mode");
        assert_eq!(
            Fmi3Function::GetAbsentType("fmi3GetUInt8").name(),
            "fmi3GetUInt8"
        );
    }
}
