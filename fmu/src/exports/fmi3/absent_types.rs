//! The getters and setters of the types this FMU has no variables of (its variables are Float64, Int32
//! and String): any value reference is an error that says so; an empty call succeeds.

use super::super::guard::input_array;
use super::guarded;
use crate::fmi2_types::Status;
use crate::fmi3_state_machine::Fmi3Function;
use crate::fmi3_types::*;
use crate::fmu_error::FmuError;

/// The body of every function here: an error naming the first value reference, if there is one.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
unsafe fn absent(
    instance: fmi3Instance,
    function: Fmi3Function,
    type_name: &str,
    vr: *const fmi3ValueReference,
    nvr: usize,
) -> Fmi3Status {
    guarded(instance, function, |_| {
        // SAFETY: nvr value references by the caller's contract.
        let refs = unsafe { input_array(vr, nvr, "valueReferences")? };
        match refs.first() {
            Some(r) => Err(FmuError::new(format!(
                "value reference {r}: this FMU has no {type_name} variables (its variables are Float64, \
                 Int32 and String)"
            ))),
            None => Ok(Status::Ok),
        }
    })
}

/// No Float32 variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat32(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Float32,
    n_values: usize,
) -> Fmi3Status {
    let _ = (values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::GetAbsentType("fmi3GetFloat32"),
            "Float32",
            vr,
            nvr,
        )
    }
}

/// No Float32 variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat32(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Float32,
    n_values: usize,
) -> Fmi3Status {
    let _ = (values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::SetAbsentType("fmi3SetFloat32"),
            "Float32",
            vr,
            nvr,
        )
    }
}

/// No Int8 variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt8(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int8,
    n_values: usize,
) -> Fmi3Status {
    let _ = (values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::GetAbsentType("fmi3GetInt8"),
            "Int8",
            vr,
            nvr,
        )
    }
}

/// No Int8 variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt8(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int8,
    n_values: usize,
) -> Fmi3Status {
    let _ = (values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::SetAbsentType("fmi3SetInt8"),
            "Int8",
            vr,
            nvr,
        )
    }
}

/// No UInt8 variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetUInt8(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3UInt8,
    n_values: usize,
) -> Fmi3Status {
    let _ = (values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::GetAbsentType("fmi3GetUInt8"),
            "UInt8",
            vr,
            nvr,
        )
    }
}

/// No UInt8 variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetUInt8(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3UInt8,
    n_values: usize,
) -> Fmi3Status {
    let _ = (values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::SetAbsentType("fmi3SetUInt8"),
            "UInt8",
            vr,
            nvr,
        )
    }
}

/// No Int16 variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt16(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int16,
    n_values: usize,
) -> Fmi3Status {
    let _ = (values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::GetAbsentType("fmi3GetInt16"),
            "Int16",
            vr,
            nvr,
        )
    }
}

/// No Int16 variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt16(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int16,
    n_values: usize,
) -> Fmi3Status {
    let _ = (values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::SetAbsentType("fmi3SetInt16"),
            "Int16",
            vr,
            nvr,
        )
    }
}

/// No UInt16 variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetUInt16(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3UInt16,
    n_values: usize,
) -> Fmi3Status {
    let _ = (values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::GetAbsentType("fmi3GetUInt16"),
            "UInt16",
            vr,
            nvr,
        )
    }
}

/// No UInt16 variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetUInt16(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3UInt16,
    n_values: usize,
) -> Fmi3Status {
    let _ = (values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::SetAbsentType("fmi3SetUInt16"),
            "UInt16",
            vr,
            nvr,
        )
    }
}

/// No UInt32 variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetUInt32(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3UInt32,
    n_values: usize,
) -> Fmi3Status {
    let _ = (values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::GetAbsentType("fmi3GetUInt32"),
            "UInt32",
            vr,
            nvr,
        )
    }
}

/// No UInt32 variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetUInt32(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3UInt32,
    n_values: usize,
) -> Fmi3Status {
    let _ = (values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::SetAbsentType("fmi3SetUInt32"),
            "UInt32",
            vr,
            nvr,
        )
    }
}

/// No Int64 variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt64(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int64,
    n_values: usize,
) -> Fmi3Status {
    let _ = (values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::GetAbsentType("fmi3GetInt64"),
            "Int64",
            vr,
            nvr,
        )
    }
}

/// No Int64 variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt64(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int64,
    n_values: usize,
) -> Fmi3Status {
    let _ = (values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::SetAbsentType("fmi3SetInt64"),
            "Int64",
            vr,
            nvr,
        )
    }
}

/// No UInt64 variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetUInt64(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3UInt64,
    n_values: usize,
) -> Fmi3Status {
    let _ = (values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::GetAbsentType("fmi3GetUInt64"),
            "UInt64",
            vr,
            nvr,
        )
    }
}

/// No UInt64 variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetUInt64(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3UInt64,
    n_values: usize,
) -> Fmi3Status {
    let _ = (values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::SetAbsentType("fmi3SetUInt64"),
            "UInt64",
            vr,
            nvr,
        )
    }
}

/// No Binary variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value_sizes: *mut usize,
    values: *mut fmi3Binary,
    n_values: usize,
) -> Fmi3Status {
    let _ = (value_sizes, values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::GetAbsentType("fmi3GetBinary"),
            "Binary",
            vr,
            nvr,
        )
    }
}

/// No Binary variables: any value reference is an error.
///
/// # Safety
/// `instance` must be NULL or a live instance; `vr` must point to `nvr` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value_sizes: *const usize,
    values: *const fmi3Binary,
    n_values: usize,
) -> Fmi3Status {
    let _ = (value_sizes, values, n_values);
    // SAFETY: as this function\'s contract.
    unsafe {
        absent(
            instance,
            Fmi3Function::SetAbsentType("fmi3SetBinary"),
            "Binary",
            vr,
            nvr,
        )
    }
}
