//! The FMI 3.0 functions' error paths through the C ABI: every refusal returns fmi3Error (or NULL) with
//! a message through logMessage, and never crashes or changes the state when it should not.

mod common;
mod fmi3_common;
use fmi3_common::*;
use std::ffi::{c_void, CStr, CString};
use std::ptr::{null, null_mut};

fn fresh(fmu: &Fmu3) -> Instance3<'_> {
    fmu.instantiate(
        None,
        common::COARSE_SCENE,
        false,
        Environment::default(),
        None,
    )
    .unwrap_or_else(|env| panic!("{:#?}", env.messages.borrow()))
}

#[test]
fn the_version_is_3_0_and_model_exchange_is_refused_with_a_reason() {
    let fmu = Fmu3::load();
    // SAFETY: a static C string.
    assert_eq!(
        unsafe { CStr::from_ptr((fmu.f.fmi3GetVersion)()) }
            .to_str()
            .unwrap(),
        "3.0"
    );
    let env = Box::new(Environment::default());
    let name = CString::new("me").unwrap();
    let token = CString::new(token()).unwrap();
    // SAFETY: valid strings; the environment outlives the call.
    let inst = unsafe {
        (fmu.f.fmi3InstantiateModelExchange)(
            name.as_ptr(),
            token.as_ptr(),
            null(),
            false,
            false,
            &*env as *const Environment as *mut c_void,
            Some(record),
        )
    };
    assert!(inst.is_null());
    assert!(env.has("fmi3InstantiateModelExchange: this FMU implements Co-Simulation only"));
}

#[test]
fn a_wrong_token_event_mode_or_empty_name_is_refused_with_a_message() {
    let fmu = Fmu3::load();
    let env = fmu
        .instantiate(
            Some("{00000000-0000-0000-0000-000000000000}"),
            common::COARSE_SCENE,
            false,
            Environment::default(),
            None,
        )
        .err()
        .expect("a wrong token is refused");
    assert!(env.has("instantiationToken mismatch"));
    // The FMI 2 GUID is not the FMI 3 token.
    let env = fmu
        .instantiate(
            Some(&common::guid()),
            common::COARSE_SCENE,
            false,
            Environment::default(),
            None,
        )
        .err()
        .expect("the FMI 2 GUID is refused");
    assert!(env.has("instantiationToken mismatch"));
    let env = Box::new(Environment::default());
    let token = CString::new(token()).unwrap();
    for (name, event_mode, expected) in [
        ("events", true, "this FMU has no Event Mode"),
        ("", false, "instanceName is NULL or empty"),
    ] {
        let name = CString::new(name).unwrap();
        // SAFETY: valid strings; the environment outlives the call.
        let inst = unsafe {
            (fmu.f.fmi3InstantiateCoSimulation)(
                name.as_ptr(),
                token.as_ptr(),
                null(),
                false,
                false,
                event_mode,
                true,
                null(),
                0,
                &*env as *const Environment as *mut c_void,
                Some(record),
                None,
            )
        };
        assert!(inst.is_null());
        assert!(env.has(expected));
    }
    // A required intermediate variable that is not an output.
    let name = CString::new("required").unwrap();
    let input = vr("body.y");
    // SAFETY: valid strings and one value reference; the environment outlives the call.
    let inst = unsafe {
        (fmu.f.fmi3InstantiateCoSimulation)(
            name.as_ptr(),
            token.as_ptr(),
            null(),
            false,
            false,
            false,
            true,
            &input,
            1,
            &*env as *const Environment as *mut c_void,
            Some(record),
            None,
        )
    };
    assert!(inst.is_null());
    assert!(env.has("is not an output"));
}

#[test]
fn a_null_instance_is_an_error_and_freeing_null_is_a_no_op() {
    let fmu = Fmu3::load();
    let vr = vr("force.y");
    let mut v = 0.0;
    // SAFETY: NULL instances, which the FMU must refuse without dereferencing.
    unsafe {
        assert_eq!((fmu.f.fmi3GetFloat64)(null_mut(), &vr, 1, &mut v, 1), ERROR);
        assert_eq!((fmu.f.fmi3ExitInitializationMode)(null_mut()), ERROR);
        assert_eq!((fmu.f.fmi3EnterEventMode)(null_mut()), ERROR);
        let (mut a, mut b, mut c, mut d) = (false, false, false, 0.0);
        assert_eq!(
            (fmu.f.fmi3DoStep)(null_mut(), 0.0, 1e-3, true, &mut a, &mut b, &mut c, &mut d),
            ERROR
        );
        (fmu.f.fmi3FreeInstance)(null_mut());
    }
}

#[test]
fn illegal_call_orders_are_refused_in_fmi3_terms() {
    let fmu = Fmu3::load();
    let inst = fresh(&fmu);
    assert_eq!(inst.do_step(0.0, 1e-3).status, ERROR);
    assert!(inst
        .env
        .has("fmi3DoStep: illegal call sequence: not allowed in the `instantiated` state"));
    assert_eq!(inst.exit(), ERROR);
    assert!(inst
        .env
        .has("fmi3ExitInitializationMode: illegal call sequence"));
    // SAFETY: live instance.
    assert_eq!(unsafe { (fmu.f.fmi3Terminate)(inst.inst) }, ERROR);
    assert_eq!(inst.enter(), OK);
    assert_eq!(inst.enter(), ERROR);
    assert!(inst
        .env
        .has("not allowed in the `initialization mode` state"));
    assert_eq!(inst.exit(), OK, "{:#?}", inst.env.messages.borrow());
    // In Step Mode a parameter is fixed.
    assert_eq!(inst.set("numerics.dx", 0.01), ERROR);
    assert!(inst.env.has("fixed parameter"));
}

#[test]
fn unknown_value_references_absent_types_and_count_mismatches_are_errors() {
    let fmu = Fmu3::load();
    let inst = fresh(&fmu);
    assert_eq!(inst.enter(), OK);
    let bad = 9999u32;
    let mut v = 0.0;
    // SAFETY: live instance; arrays of the counts given.
    unsafe {
        assert_eq!((fmu.f.fmi3GetFloat64)(inst.inst, &bad, 1, &mut v, 1), ERROR);
        assert!(inst.env.has("no variable has value reference 9999"));
        let vr = vr("force.y");
        let mut two = [0.0; 2];
        assert_eq!(
            (fmu.f.fmi3GetFloat64)(inst.inst, &vr, 1, two.as_mut_ptr(), 2),
            ERROR
        );
        assert!(inst.env.has("every variable of this FMU is a scalar"));
        let mut byte = 0u8;
        assert_eq!((fmu.f.fmi3GetUInt8)(inst.inst, &vr, 1, &mut byte, 1), ERROR);
        assert!(inst.env.has("this FMU has no UInt8 variables"));
        let mut flag = false;
        assert_eq!(
            (fmu.f.fmi3GetBoolean)(inst.inst, &vr, 1, &mut flag, 1),
            ERROR
        );
        assert!(inst.env.has("no Boolean variables"));
        // An Int32 variable read as Float64.
        let threads = fmi3_common::vr("numerics.threads");
        assert_eq!(
            (fmu.f.fmi3GetFloat64)(inst.inst, &threads, 1, &mut v, 1),
            ERROR
        );
        assert!(inst.env.has("a Integer variable, not Real"));
        // NULL arrays with values announced.
        assert_eq!(
            (fmu.f.fmi3GetFloat64)(inst.inst, null(), 1, &mut v, 1),
            ERROR
        );
        assert!(inst.env.has("valueReferences is NULL"));
    }
}

#[test]
fn a_nan_input_is_refused_and_the_instance_recovers_by_reset() {
    let fmu = Fmu3::load();
    let inst = fresh(&fmu);
    assert_eq!(inst.set("body.vy", f64::NAN), ERROR);
    assert!(inst.env.has("values must be finite numbers"));
    // SAFETY: live instance.
    assert_eq!(unsafe { (fmu.f.fmi3Reset)(inst.inst) }, OK);
    assert_eq!(inst.enter(), OK);
}

#[test]
fn unsupported_features_are_errors_that_leave_the_state_as_it_was() {
    let fmu = Fmu3::load();
    let inst = fresh(&fmu);
    assert_eq!(inst.enter(), OK);
    inst.set_inputs(0.37, -1.0);
    assert_eq!(inst.exit(), OK, "{:#?}", inst.env.messages.borrow());
    let vr = vr("force.y");
    let mut clock = false;
    // SAFETY: live instance.
    unsafe {
        assert_eq!((fmu.f.fmi3EnterEventMode)(inst.inst), ERROR);
        assert!(inst.env.has("no Event Mode"));
        assert_eq!((fmu.f.fmi3EnterConfigurationMode)(inst.inst), ERROR);
        assert!(inst.env.has("no structural parameters"));
        assert_eq!((fmu.f.fmi3GetClock)(inst.inst, &vr, 1, &mut clock), ERROR);
        assert!(inst.env.has("no clocks"));
    }
    let step = inst.do_step(0.0, 1e-3);
    assert_eq!(step.status, OK, "{:#?}", inst.env.messages.borrow());
    assert_eq!(
        (step.early_return, step.last_successful_time),
        (false, 1e-3)
    );
}

#[test]
fn dependencies_follow_model_structure() {
    let fmu = Fmu3::load();
    let inst = fresh(&fmu);
    let mut n = 99;
    // SAFETY: live instance; arrays of the counts given.
    unsafe {
        assert_eq!(
            (fmu.f.fmi3GetNumberOfVariableDependencies)(inst.inst, vr("force.y"), &mut n),
            OK
        );
        assert_eq!(n, 2);
        let (mut own, mut vrs, mut el, mut kinds) = ([9; 2], [0u32; 2], [9; 2], [0i32; 2]);
        let s = (fmu.f.fmi3GetVariableDependencies)(
            inst.inst,
            vr("force.y"),
            own.as_mut_ptr(),
            vrs.as_mut_ptr(),
            el.as_mut_ptr(),
            kinds.as_mut_ptr(),
            2,
        );
        assert_eq!(s, OK);
        assert_eq!(vrs, [vr("body.ax"), vr("body.ay")]);
        assert_eq!((own, el, kinds), ([0; 2], [0; 2], [5; 2]));
        assert_eq!(
            (fmu.f.fmi3GetNumberOfVariableDependencies)(inst.inst, vr("penetration"), &mut n),
            OK
        );
        assert_eq!(n, 0);
        assert_eq!(
            (fmu.f.fmi3GetNumberOfVariableDependencies)(inst.inst, vr("body.y"), &mut n),
            ERROR
        );
        assert!(inst.env.has("is not an output"));
    }
}
