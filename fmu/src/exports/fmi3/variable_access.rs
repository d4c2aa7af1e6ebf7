//! Getting and setting the FMU's variables by value reference: Float64 (FMI 2's Real), Int32 (Integer),
//! String, and Boolean, of which this FMU has none. Every variable is a scalar: `nValues` must equal
//! `nValueReferences`.

use super::super::guard::{input_array, output_array};
use super::{check_scalar_counts, guarded};
use crate::fmi2_types::Status;
use crate::fmi3_state_machine::Fmi3Function;
use crate::fmi3_types::{
    fmi3Boolean, fmi3Float64, fmi3Instance, fmi3Int32, fmi3String, fmi3ValueReference, Fmi3Status,
};
use crate::fmu_error::FmuError;
use crate::model_description_fmi3::TIME_VALUE_REFERENCE;
use std::ffi::CStr;

/// Reads `nvr` values into `values` with `get`.
///
/// # Safety
/// `vr` and `values` must point to `nvr` and `n_values` elements.
unsafe fn get_each<T>(
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: usize,
    mut get: impl FnMut(u32) -> Result<T, FmuError>,
) -> Result<Status, FmuError> {
    check_scalar_counts(nvr, n_values)?;
    // SAFETY: nvr elements each, by the caller's contract.
    let (refs, out) = unsafe {
        (
            input_array(vr, nvr, "valueReferences")?,
            output_array(values, nvr, "values")?,
        )
    };
    for (r, o) in refs.iter().zip(out.iter_mut()) {
        *o = get(*r)?;
    }
    Ok(Status::Ok)
}

/// Sets `nvr` values from `values` with `set`.
///
/// # Safety
/// `vr` and `values` must point to `nvr` and `n_values` elements.
unsafe fn set_each<T: Copy>(
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    mut set: impl FnMut(u32, T) -> Result<(), FmuError>,
) -> Result<Status, FmuError> {
    check_scalar_counts(nvr, n_values)?;
    // SAFETY: nvr elements each, by the caller's contract.
    let (refs, given) = unsafe {
        (
            input_array(vr, nvr, "valueReferences")?,
            input_array(values, nvr, "values")?,
        )
    };
    for (r, v) in refs.iter().zip(given) {
        set(*r, *v)?;
    }
    Ok(Status::Ok)
}

/// Outputs are readable inside an intermediate update too (`intermediateUpdate = "true"`), with `time`
/// (the independent variable) the sub-step's; otherwise `time` is where the last step ended.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` and `values` must point to their counts' elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::GetFloat64, |i| {
        // SAFETY: as this function's contract.
        unsafe {
            get_each(vr, nvr, values, n_values, |r| match r {
                TIME_VALUE_REFERENCE => Ok(i.fmi3_time()),
                _ => i.get_real(r),
            })
        }
    })
}

/// Sets parameters (before initialization ends) and inputs. A non-finite value is refused.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` and `values` must point to their counts' elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::SetFloat64, |i| {
        // SAFETY: as this function's contract.
        unsafe {
            set_each(vr, nvr, values, n_values, |r, v| {
                match r {
                TIME_VALUE_REFERENCE => Err(FmuError::new(
                    "`time` is the independent variable: it advances with fmi3DoStep and cannot be set",
                )),
                _ => i.set_real(r, v),
            }
            })
        }
    })
}

/// # Safety
/// `instance` must be NULL or a live instance; `vr` and `values` must point to their counts' elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int32,
    n_values: usize,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::GetInt32, |i| {
        // SAFETY: as this function's contract.
        unsafe { get_each(vr, nvr, values, n_values, |r| i.get_integer(r)) }
    })
}

/// # Safety
/// `instance` must be NULL or a live instance; `vr` and `values` must point to their counts' elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int32,
    n_values: usize,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::SetInt32, |i| {
        // SAFETY: as this function's contract.
        unsafe { set_each(vr, nvr, values, n_values, |r, v| i.set_integer(r, v)) }
    })
}

fn no_boolean(vr: u32) -> FmuError {
    FmuError::new(format!(
        "value reference {vr}: this FMU has no Boolean variables"
    ))
}

/// There are no Boolean variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` and `values` must point to their counts' elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetBoolean(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Boolean,
    n_values: usize,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::GetBoolean, |_| {
        // SAFETY: as this function's contract.
        unsafe { get_each(vr, nvr, values, n_values, |r| Err(no_boolean(r))) }
    })
}

/// There are no Boolean variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` and `values` must point to their counts' elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetBoolean(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Boolean,
    n_values: usize,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::SetBoolean, |_| {
        // SAFETY: as this function's contract.
        unsafe { set_each(vr, nvr, values, n_values, |r, _| Err(no_boolean(r))) }
    })
}

/// The strings stay valid until the next call on this instance.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` and `values` must point to their counts' elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetString(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3String,
    n_values: usize,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::GetString, |i| {
        check_scalar_counts(nvr, n_values)?;
        // SAFETY: nvr elements each, by the caller's contract.
        let (refs, out) = unsafe {
            (
                input_array(vr, nvr, "valueReferences")?,
                output_array(values, nvr, "values")?,
            )
        };
        i.get_strings_into(refs, out)?;
        Ok(Status::Ok)
    })
}

/// # Safety
/// `instance` must be NULL or a live instance; `vr` and `values` must point to their counts' elements,
/// each string NUL-terminated.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetString(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3String,
    n_values: usize,
) -> Fmi3Status {
    guarded(instance, Fmi3Function::SetString, |i| {
        let set = |r: u32, v: fmi3String| {
            if v.is_null() {
                return Err(FmuError::new(format!(
                    "value reference {r}: the string is NULL"
                )));
            }
            // SAFETY: non-NULL and NUL-terminated by the caller's contract.
            let text = unsafe { CStr::from_ptr(v) }.to_str().map_err(|_| {
                FmuError::new(format!("value reference {r}: the string is not UTF-8"))
            })?;
            i.set_string(r, text)
        };
        // SAFETY: as this function's contract.
        unsafe { set_each(vr, nvr, values, n_values, set) }
    })
}
