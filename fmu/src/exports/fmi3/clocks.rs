//! Clocks: this FMU has none, so every clock function is an error that says so (the state unchanged).

use super::unsupported;
use crate::fmi3_types::*;

const NO_CLOCKS: &str = "this FMU has no clocks";

/// No clocks: logged, `fmi3Error`.
///
/// # Safety
/// `instance` must be NULL or a live instance; no array is read or written.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *mut fmi3Clock,
) -> Fmi3Status {
    let _ = (value_references, n_value_references, values);
    unsupported(instance, "fmi3GetClock", NO_CLOCKS)
}

/// No clocks: logged, `fmi3Error`.
///
/// # Safety
/// `instance` must be NULL or a live instance; no array is read or written.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *const fmi3Clock,
) -> Fmi3Status {
    let _ = (value_references, n_value_references, values);
    unsupported(instance, "fmi3SetClock", NO_CLOCKS)
}

/// No clocks: logged, `fmi3Error`.
///
/// # Safety
/// `instance` must be NULL or a live instance; no array is read or written.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetIntervalDecimal(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    intervals: *mut fmi3Float64,
    qualifiers: *mut fmi3IntervalQualifier,
) -> Fmi3Status {
    let _ = (value_references, n_value_references, intervals, qualifiers);
    unsupported(instance, "fmi3GetIntervalDecimal", NO_CLOCKS)
}

/// No clocks: logged, `fmi3Error`.
///
/// # Safety
/// `instance` must be NULL or a live instance; no array is read or written.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetIntervalFraction(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    counters: *mut fmi3UInt64,
    resolutions: *mut fmi3UInt64,
    qualifiers: *mut fmi3IntervalQualifier,
) -> Fmi3Status {
    let _ = (
        value_references,
        n_value_references,
        counters,
        resolutions,
        qualifiers,
    );
    unsupported(instance, "fmi3GetIntervalFraction", NO_CLOCKS)
}

/// No clocks: logged, `fmi3Error`.
///
/// # Safety
/// `instance` must be NULL or a live instance; no array is read or written.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetShiftDecimal(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    shifts: *mut fmi3Float64,
) -> Fmi3Status {
    let _ = (value_references, n_value_references, shifts);
    unsupported(instance, "fmi3GetShiftDecimal", NO_CLOCKS)
}

/// No clocks: logged, `fmi3Error`.
///
/// # Safety
/// `instance` must be NULL or a live instance; no array is read or written.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetShiftFraction(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    counters: *mut fmi3UInt64,
    resolutions: *mut fmi3UInt64,
) -> Fmi3Status {
    let _ = (value_references, n_value_references, counters, resolutions);
    unsupported(instance, "fmi3GetShiftFraction", NO_CLOCKS)
}

/// No clocks: logged, `fmi3Error`.
///
/// # Safety
/// `instance` must be NULL or a live instance; no array is read or written.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetIntervalDecimal(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    intervals: *const fmi3Float64,
) -> Fmi3Status {
    let _ = (value_references, n_value_references, intervals);
    unsupported(instance, "fmi3SetIntervalDecimal", NO_CLOCKS)
}

/// No clocks: logged, `fmi3Error`.
///
/// # Safety
/// `instance` must be NULL or a live instance; no array is read or written.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetIntervalFraction(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    counters: *const fmi3UInt64,
    resolutions: *const fmi3UInt64,
) -> Fmi3Status {
    let _ = (value_references, n_value_references, counters, resolutions);
    unsupported(instance, "fmi3SetIntervalFraction", NO_CLOCKS)
}

/// No clocks: logged, `fmi3Error`.
///
/// # Safety
/// `instance` must be NULL or a live instance; no array is read or written.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetShiftDecimal(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    shifts: *const fmi3Float64,
) -> Fmi3Status {
    let _ = (value_references, n_value_references, shifts);
    unsupported(instance, "fmi3SetShiftDecimal", NO_CLOCKS)
}

/// No clocks: logged, `fmi3Error`.
///
/// # Safety
/// `instance` must be NULL or a live instance; no array is read or written.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetShiftFraction(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    counters: *const fmi3UInt64,
    resolutions: *const fmi3UInt64,
) -> Fmi3Status {
    let _ = (value_references, n_value_references, counters, resolutions);
    unsupported(instance, "fmi3SetShiftFraction", NO_CLOCKS)
}

/// Scheduled Execution only (refused at instantiation): logged, `fmi3Error`.
///
/// # Safety
/// `instance` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3ActivateModelPartition(
    instance: fmi3Instance,
    clock_reference: fmi3ValueReference,
    activation_time: fmi3Float64,
) -> Fmi3Status {
    let _ = (clock_reference, activation_time);
    unsupported(
        instance,
        "fmi3ActivateModelPartition",
        "this FMU implements Co-Simulation only, not Scheduled Execution",
    )
}
