//! Saving, restoring and serializing instance states (`canGetAndSetFMUstate`, `canSerializeFMUstate`).

use super::guard::{input_array, output_array, with_instance};
use crate::fmi2_types::{fmi2Byte, fmi2Component, fmi2FMUstate, Status};
use crate::fmu_error::FmuError;
use crate::instance::Instance;
use crate::state_machine::FmiFunction;

/// The value behind an out-pointer, or an error for NULL.
///
/// # Safety
/// A non-NULL `ptr` must point to a writable, unaliased `T` for the returned lifetime.
unsafe fn out_pointer<'a, T>(ptr: *mut T, what: &str) -> Result<&'a mut T, FmuError> {
    // SAFETY: non-NULL pointers are valid and unaliased by the caller's contract.
    unsafe { ptr.as_mut() }.ok_or_else(|| FmuError::new(format!("{what} is NULL")))
}

/// Saves the instance's state into `*state` (a new state if `*state` is NULL, else the one given).
///
/// # Safety
/// `c` must be NULL or a live instance; `state` must be NULL or point to a writable `fmi2FMUstate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> Status {
    with_instance(c, FmiFunction::GetFmuState, |instance| {
        // SAFETY: `state` is NULL or writable by the caller's contract.
        let slot = unsafe { out_pointer(state, "FMUstate")? };
        let handle = instance.get_fmu_state(*slot as usize)?;
        *slot = Instance::handle_pointer(handle);
        Ok(Status::Ok)
    })
}

/// Restores a state saved by this instance; works from the error state too.
///
/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> Status {
    with_instance(c, FmiFunction::SetFmuState, |instance| {
        if state.is_null() {
            return Err(FmuError::new("FMUstate is NULL"));
        }
        instance.set_fmu_state(state as usize)?;
        Ok(Status::Ok)
    })
}

/// Frees `*state` and sets it to NULL; a NULL `*state` is a no-op.
///
/// # Safety
/// `c` must be NULL or a live instance; `state` must be NULL or point to a writable `fmi2FMUstate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> Status {
    with_instance(c, FmiFunction::FreeFmuState, |instance| {
        // SAFETY: `state` is NULL or writable by the caller's contract.
        let slot = unsafe { out_pointer(state, "FMUstate pointer")? };
        if slot.is_null() {
            return Ok(Status::Ok);
        }
        instance.free_fmu_state(*slot as usize)?;
        *slot = std::ptr::null_mut();
        Ok(Status::Ok)
    })
}

/// The number of bytes `fmi2SerializeFMUstate` writes for `state`.
///
/// # Safety
/// `c` must be NULL or a live instance; `size` must be NULL or point to a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> Status {
    with_instance(c, FmiFunction::SerializedFmuStateSize, |instance| {
        // SAFETY: `size` is NULL or writable by the caller's contract.
        let size = unsafe { out_pointer(size, "size")? };
        *size = instance.serialized_fmu_state(state as usize)?.len();
        Ok(Status::Ok)
    })
}

/// Writes the byte form of `state` into `serialized_state` (at least `fmi2SerializedFMUstateSize` bytes).
///
/// # Safety
/// `c` must be NULL or a live instance; `serialized_state` must point to `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized_state: *mut fmi2Byte,
    size: usize,
) -> Status {
    with_instance(c, FmiFunction::SerializeFmuState, |instance| {
        let bytes = instance.serialized_fmu_state(state as usize)?;
        if size < bytes.len() {
            return Err(FmuError::new(format!(
                "the buffer has {size} bytes, the state needs {} (ask fmi2SerializedFMUstateSize)",
                bytes.len()
            )));
        }
        // SAFETY: `size` ≥ `bytes.len()` writable bytes by the caller's contract; only the state's own
        // bytes are written (a larger buffer, or a huge `size`, is never made into a slice).
        let out = unsafe { output_array(serialized_state, bytes.len(), "serializedState")? };
        for (o, b) in out.iter_mut().zip(bytes) {
            *o = *b as fmi2Byte;
        }
        Ok(Status::Ok)
    })
}

/// Reads a serialized state into a new `*state` of this instance (restore it with `fmi2SetFMUstate`).
/// Bytes that are not a complete, unaltered state of this FMU are refused with a message.
///
/// # Safety
/// `c` must be NULL or a live instance; `serialized_state` must point to `size` readable bytes; `state`
/// must point to a writable `fmi2FMUstate`.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serialized_state: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> Status {
    with_instance(c, FmiFunction::DeSerializeFmuState, |instance| {
        // SAFETY: `state` is NULL or writable by the caller's contract.
        let slot = unsafe { out_pointer(state, "FMUstate")? };
        // SAFETY: `size` readable bytes by the caller's contract.
        let bytes = unsafe { input_array(serialized_state as *const u8, size, "serializedState")? };
        let handle = instance.deserialize_fmu_state(bytes)?;
        *slot = Instance::handle_pointer(handle);
        Ok(Status::Ok)
    })
}
