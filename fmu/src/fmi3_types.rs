//! The C types of the FMI 3.0 interface (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`), as Rust sees them.
//!
//! As for FMI 2 (`fmi2_types`), cbindgen writes the standard's names into `include/plunge.h`, and every
//! value C hands over that could be out of range for a Rust type is a plain integer here: `fmi3Boolean`
//! (C `bool`) is a `u8`, read as true when non-zero, so a stray byte is never an invalid Rust `bool`.
#![allow(non_camel_case_types)]

use crate::fmi2_types::Status;
use std::ffi::{c_char, c_void};

/// `fmi3Instance`: the opaque instance handle returned by `fmi3InstantiateCoSimulation`.
pub type fmi3Instance = *mut c_void;
/// `fmi3InstanceEnvironment`: the importer's pointer, handed back to its callbacks.
pub type fmi3InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`: an opaque handle of a saved state.
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float32 = f32;
pub type fmi3Float64 = f64;
pub type fmi3Int8 = i8;
pub type fmi3UInt8 = u8;
pub type fmi3Int16 = i16;
pub type fmi3UInt16 = u16;
pub type fmi3Int32 = i32;
pub type fmi3UInt32 = u32;
pub type fmi3Int64 = i64;
pub type fmi3UInt64 = u64;
/// C `bool` (one byte); `fmi3True` is 1, `fmi3False` 0.
pub type fmi3Boolean = u8;
pub type fmi3Char = c_char;
pub type fmi3String = *const fmi3Char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const fmi3Byte;
/// C `bool`, like `fmi3Boolean`.
pub type fmi3Clock = u8;
/// `fmi3DependencyKind`: written to C, never read from it (0 independent … 5 dependent).
pub type fmi3DependencyKind = i32;
/// `fmi3IntervalQualifier`.
pub type fmi3IntervalQualifier = i32;

pub const FMI3_TRUE: fmi3Boolean = 1;
pub const FMI3_FALSE: fmi3Boolean = 0;
/// `fmi3Dependent`: the output depends on the input, with no more to say (here, through the added mass).
pub const FMI3_DEPENDENT: fmi3DependencyKind = 5;

/// `fmi3Status`, returned by every function (never read from C, so a Rust enum is sound).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi3Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl From<Status> for Fmi3Status {
    /// The same codes; `fmi2Pending` (never produced for FMI 3) would be an error.
    fn from(status: Status) -> Fmi3Status {
        match status {
            Status::Ok => Fmi3Status::Ok,
            Status::Warning => Fmi3Status::Warning,
            Status::Discard => Fmi3Status::Discard,
            Status::Error | Status::Pending => Fmi3Status::Error,
            Status::Fatal => Fmi3Status::Fatal,
        }
    }
}

/// `fmi3LogMessageCallback`, which may be NULL (hence the `Option`: a NULL non-`Option` function
/// pointer is undefined behaviour in Rust). Not variadic in FMI 3; the message is plain text.
pub type LogMessageCallback = Option<LogMessageFn>;
/// The function behind a non-NULL [`LogMessageCallback`].
pub type LogMessageFn = unsafe extern "C" fn(
    instance_environment: fmi3InstanceEnvironment,
    status: Fmi3Status,
    category: fmi3String,
    message: fmi3String,
);

/// `fmi3IntermediateUpdateCallback`, which may be NULL.
pub type IntermediateUpdateCallback = Option<IntermediateUpdateFn>;
/// The function behind a non-NULL [`IntermediateUpdateCallback`].
pub type IntermediateUpdateFn = unsafe extern "C" fn(
    instance_environment: fmi3InstanceEnvironment,
    intermediate_update_time: fmi3Float64,
    intermediate_variable_set_requested: fmi3Boolean,
    intermediate_variable_get_allowed: fmi3Boolean,
    intermediate_step_finished: fmi3Boolean,
    can_return_early: fmi3Boolean,
    early_return_requested: *mut fmi3Boolean,
    early_return_time: *mut fmi3Float64,
);

/// `fmi3ClockUpdateCallback` (Scheduled Execution, which this FMU refuses).
pub type ClockUpdateCallback =
    Option<unsafe extern "C" fn(instance_environment: fmi3InstanceEnvironment)>;
/// `fmi3LockPreemptionCallback`.
pub type LockPreemptionCallback = Option<unsafe extern "C" fn()>;
/// `fmi3UnlockPreemptionCallback`.
pub type UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statuses_keep_their_codes() {
        for (two, three) in [
            (Status::Ok, 0),
            (Status::Warning, 1),
            (Status::Discard, 2),
            (Status::Error, 3),
            (Status::Fatal, 4),
            (Status::Pending, 3),
        ] {
            assert_eq!(Fmi3Status::from(two) as i32, three);
        }
    }
}
