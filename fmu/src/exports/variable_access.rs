//! Getting and setting variables by value reference, and the directional derivatives.

use super::guard::{input_array, output_array, with_instance};
use crate::fmi2_types::{
    fmi2Boolean, fmi2Component, fmi2Integer, fmi2Real, fmi2String, fmi2ValueReference, Status,
};
use crate::fmu_error::FmuError;
use crate::state_machine::FmiFunction;
use std::ffi::CStr;

fn no_boolean(vr: fmi2ValueReference) -> FmuError {
    FmuError::new(format!(
        "value reference {vr}: this FMU has no Boolean variables"
    ))
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must point to `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> Status {
    with_instance(c, FmiFunction::GetReal, |instance| {
        // SAFETY: nvr elements each, by the caller's contract.
        let (refs, out) = unsafe {
            (
                input_array(vr, nvr, "vr")?,
                output_array(value, nvr, "value")?,
            )
        };
        for (r, o) in refs.iter().zip(out.iter_mut()) {
            *o = instance.get_real(*r)?;
        }
        Ok(Status::Ok)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must point to `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> Status {
    with_instance(c, FmiFunction::GetInteger, |instance| {
        // SAFETY: nvr elements each, by the caller's contract.
        let (refs, out) = unsafe {
            (
                input_array(vr, nvr, "vr")?,
                output_array(value, nvr, "value")?,
            )
        };
        for (r, o) in refs.iter().zip(out.iter_mut()) {
            *o = instance.get_integer(*r)?;
        }
        Ok(Status::Ok)
    })
}

/// There are no Boolean variables: any value reference is an error.
///
/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must point to `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> Status {
    with_instance(c, FmiFunction::GetBoolean, |_| {
        // SAFETY: nvr elements each, by the caller's contract.
        let (refs, _) = unsafe {
            (
                input_array(vr, nvr, "vr")?,
                output_array(value, nvr, "value")?,
            )
        };
        match refs.first() {
            Some(r) => Err(no_boolean(*r)),
            None => Ok(Status::Ok),
        }
    })
}

/// The strings stay valid until the next call on this instance.
///
/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must point to `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> Status {
    with_instance(c, FmiFunction::GetString, |instance| {
        // SAFETY: nvr elements each, by the caller's contract.
        let (refs, out) = unsafe {
            (
                input_array(vr, nvr, "vr")?,
                output_array(value, nvr, "value")?,
            )
        };
        instance.get_strings_into(refs, out)?;
        Ok(Status::Ok)
    })
}

/// Sets parameters (before initialization ends) and inputs. A non-finite value is refused.
///
/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must point to `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> Status {
    with_instance(c, FmiFunction::SetReal, |instance| {
        // SAFETY: nvr elements each, by the caller's contract.
        let (refs, values) = unsafe {
            (
                input_array(vr, nvr, "vr")?,
                input_array(value, nvr, "value")?,
            )
        };
        for (r, v) in refs.iter().zip(values) {
            instance.set_real(*r, *v)?;
        }
        Ok(Status::Ok)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must point to `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> Status {
    with_instance(c, FmiFunction::SetInteger, |instance| {
        // SAFETY: nvr elements each, by the caller's contract.
        let (refs, values) = unsafe {
            (
                input_array(vr, nvr, "vr")?,
                input_array(value, nvr, "value")?,
            )
        };
        for (r, v) in refs.iter().zip(values) {
            instance.set_integer(*r, *v)?;
        }
        Ok(Status::Ok)
    })
}

/// There are no Boolean variables: any value reference is an error.
///
/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must point to `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> Status {
    with_instance(c, FmiFunction::SetBoolean, |_| {
        // SAFETY: nvr elements each, by the caller's contract.
        let (refs, _) = unsafe {
            (
                input_array(vr, nvr, "vr")?,
                input_array(value, nvr, "value")?,
            )
        };
        match refs.first() {
            Some(r) => Err(no_boolean(*r)),
            None => Ok(Status::Ok),
        }
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must point to `nvr` elements, each string
/// NUL-terminated.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> Status {
    with_instance(c, FmiFunction::SetString, |instance| {
        // SAFETY: nvr elements each, by the caller's contract.
        let (refs, values) = unsafe {
            (
                input_array(vr, nvr, "vr")?,
                input_array(value, nvr, "value")?,
            )
        };
        for (r, &v) in refs.iter().zip(values) {
            if v.is_null() {
                return Err(FmuError::new(format!(
                    "value reference {r}: the string is NULL"
                )));
            }
            // SAFETY: non-NULL and NUL-terminated by the caller's contract.
            let text = unsafe { CStr::from_ptr(v) }.to_str().map_err(|_| {
                FmuError::new(format!("value reference {r}: the string is not UTF-8"))
            })?;
            instance.set_string(*r, text)?;
        }
        Ok(Status::Ok)
    })
}

/// The force outputs' derivatives with respect to the body's acceleration inputs (−M, the added-mass
/// matrix; `directional_derivative`): dvUnknown = J dvKnown.
///
/// # Safety
/// `c` must be NULL or a live instance; the arrays must hold `n_unknown` and `n_known` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    v_unknown_ref: *const fmi2ValueReference,
    n_unknown: usize,
    v_known_ref: *const fmi2ValueReference,
    n_known: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> Status {
    with_instance(c, FmiFunction::GetDirectionalDerivative, |instance| {
        // SAFETY: n_unknown and n_known elements, by the caller's contract.
        let (unknowns, knowns, dv_known, dv_unknown) = unsafe {
            (
                input_array(v_unknown_ref, n_unknown, "vUnknown_ref")?,
                input_array(v_known_ref, n_known, "vKnown_ref")?,
                input_array(dv_known, n_known, "dvKnown")?,
                output_array(dv_unknown, n_unknown, "dvUnknown")?,
            )
        };
        instance.directional_derivative(unknowns, knowns, dv_known, dv_unknown)?;
        Ok(Status::Ok)
    })
}
