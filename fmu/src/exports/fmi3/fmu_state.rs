//! Saving, restoring and serializing instance states (`canGetAndSetFMUState`, `canSerializeFMUState`):
//! the same states as FMI 2's, through the same instance methods.

use super::super::guard::{input_array, output_array};
use super::{guarded, out_pointer};
use crate::fmi2_types::Status;
use crate::fmi3_state_machine::Fmi3Function;
use crate::fmi3_types::{fmi3Byte, fmi3FMUState, fmi3Instance, Fmi3Status};
use crate::fmu_error::FmuError;
use crate::instance::Instance;

/// Saves the instance's state into `*FMUState` (a new state if NULL, else the one given).
///
/// # Safety
/// `instance` must be NULL or a live instance; `state` must be NULL or point to a writable `fmi3FMUState`.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    state: *mut fmi3FMUState,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::GetFmuState, |i| {
        // SAFETY: NULL or writable by the caller's contract.
        let slot = unsafe { out_pointer(state, "FMUState")? };
        let handle = i.get_fmu_state(*slot as usize)?;
        *slot = Instance::handle_pointer(handle);
        Ok(Status::Ok)
    })
}

/// Restores a state saved by this instance; works from the error state too.
///
/// # Safety
/// `instance` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    state: fmi3FMUState,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::SetFmuState, |i| {
        if state.is_null() {
            return Err(FmuError::new("FMUState is NULL"));
        }
        i.set_fmu_state(state as usize)?;
        Ok(Status::Ok)
    })
}

/// Frees `*FMUState` and sets it to NULL; a NULL `*FMUState` is a no-op.
///
/// # Safety
/// `instance` must be NULL or a live instance; `state` must be NULL or point to a writable `fmi3FMUState`.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    state: *mut fmi3FMUState,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::FreeFmuState, |i| {
        // SAFETY: NULL or writable by the caller's contract.
        let slot = unsafe { out_pointer(state, "FMUState pointer")? };
        if slot.is_null() {
            return Ok(Status::Ok);
        }
        i.free_fmu_state(*slot as usize)?;
        *slot = std::ptr::null_mut();
        Ok(Status::Ok)
    })
}

/// The number of bytes `fmi3SerializeFMUState` writes for `state`.
///
/// # Safety
/// `instance` must be NULL or a live instance; `size` must be NULL or point to a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::SerializedFmuStateSize, |i| {
        // SAFETY: NULL or writable by the caller's contract.
        let size = unsafe { out_pointer(size, "size")? };
        *size = i.serialized_fmu_state(state as usize)?.len();
        Ok(Status::Ok)
    })
}

/// Writes the byte form of `state` into `serializedState` (at least `fmi3SerializedFMUStateSize` bytes).
///
/// # Safety
/// `instance` must be NULL or a live instance; `serialized_state` must point to `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    state: fmi3FMUState,
    serialized_state: *mut fmi3Byte,
    size: usize,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::SerializeFmuState, |i| {
        let bytes = i.serialized_fmu_state(state as usize)?;
        if size < bytes.len() {
            return Err(FmuError::new(format!(
                "the buffer has {size} bytes, the state needs {} (ask fmi3SerializedFMUStateSize)",
                bytes.len()
            )));
        }
        // SAFETY: `size` ≥ `bytes.len()` writable bytes by the caller's contract; only the state's own
        // bytes are made into a slice.
        let out = unsafe { output_array(serialized_state, bytes.len(), "serializedState")? };
        out.copy_from_slice(bytes);
        Ok(Status::Ok)
    })
}

/// Reads a serialized state into a new `*FMUState` of this instance (restore it with `fmi3SetFMUState`).
/// Bytes that are not a complete, unaltered state of this FMU are refused with a message.
///
/// # Safety
/// `instance` must be NULL or a live instance; `serialized_state` must point to `size` readable bytes;
/// `state` must be NULL or point to a writable `fmi3FMUState`.
#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serialized_state: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::DeserializeFmuState, |i| {
        // SAFETY: NULL or writable by the caller's contract.
        let slot = unsafe { out_pointer(state, "FMUState")? };
        // SAFETY: `size` readable bytes by the caller's contract.
        let bytes = unsafe { input_array(serialized_state, size, "serializedState")? };
        let handle = i.deserialize_fmu_state(bytes)?;
        *slot = Instance::handle_pointer(handle);
        Ok(Status::Ok)
    })
}
