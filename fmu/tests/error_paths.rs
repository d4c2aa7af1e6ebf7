//! Every way an importer can get it wrong returns the right status with a message, never aborts, and
//! leaves the instance recoverable where the standard says so.

mod common;
use common::*;
use std::ffi::c_void;
use std::ptr::{null, null_mut};

fn initialized<'a>(fmu: &'a Fmu, name: &str) -> (Instance<'a>, std::path::PathBuf) {
    let (dir, uri) = resources(name);
    let inst = fmu.instantiate(name, None, &uri);
    let entry = Entry::standard();
    inst.initialize(COARSE_DX, entry.x, entry.y_at(0.0), 0.0, -entry.speed);
    inst.log.take();
    (inst, dir)
}

#[test]
fn every_function_refuses_a_null_instance() {
    let fmu = Fmu::load();
    let f = &fmu.f;
    let c: Component = null_mut();
    let mut real = 0.0;
    let mut int = 0;
    let mut string = null();
    let mut state: *mut c_void = null_mut();
    let mut size = 0usize;
    let r = 0u32;
    // SAFETY: every call passes a NULL instance, which the FMU must refuse before touching anything.
    unsafe {
        let statuses = [
            (f.fmi2SetDebugLogging)(c, 1, 0, null()),
            (f.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0),
            (f.fmi2EnterInitializationMode)(c),
            (f.fmi2ExitInitializationMode)(c),
            (f.fmi2Terminate)(c),
            (f.fmi2Reset)(c),
            (f.fmi2GetReal)(c, &r, 1, &mut real),
            (f.fmi2GetInteger)(c, &r, 1, &mut int),
            (f.fmi2GetBoolean)(c, &r, 1, &mut int),
            (f.fmi2GetString)(c, &r, 1, &mut string),
            (f.fmi2SetReal)(c, &r, 1, &real),
            (f.fmi2SetInteger)(c, &r, 1, &int),
            (f.fmi2SetBoolean)(c, &r, 1, &int),
            (f.fmi2SetString)(c, &r, 1, &string),
            (f.fmi2GetFMUstate)(c, &mut state),
            (f.fmi2SetFMUstate)(c, state),
            (f.fmi2FreeFMUstate)(c, &mut state),
            (f.fmi2SerializedFMUstateSize)(c, state, &mut size),
            (f.fmi2SerializeFMUstate)(c, state, null_mut(), 0),
            (f.fmi2DeSerializeFMUstate)(c, null(), 0, &mut state),
            (f.fmi2GetDirectionalDerivative)(c, null(), 0, null(), 0, null(), null_mut()),
            (f.fmi2SetRealInputDerivatives)(c, null(), 0, null(), null()),
            (f.fmi2GetRealOutputDerivatives)(c, null(), 0, null(), null_mut()),
            (f.fmi2DoStep)(c, 0.0, 0.001, 1),
            (f.fmi2CancelStep)(c),
            (f.fmi2GetStatus)(c, 0, &mut int),
            (f.fmi2GetRealStatus)(c, 2, &mut real),
            (f.fmi2GetIntegerStatus)(c, 0, &mut int),
            (f.fmi2GetBooleanStatus)(c, 3, &mut int),
            (f.fmi2GetStringStatus)(c, 1, &mut string),
        ];
        for (k, s) in statuses.iter().enumerate() {
            assert_eq!(*s, ERROR, "call {k}");
        }
        (f.fmi2FreeInstance)(c);
    }
}

#[test]
fn a_wrong_guid_is_refused_with_the_reason() {
    let fmu = Fmu::load();
    let (_dir, uri) = resources("guid");
    let mut inst = fmu.instantiate(
        "wrong guid",
        Some("{00000000-0000-0000-0000-000000000000}"),
        &uri,
    );
    assert!(inst.c.is_null());
    let messages = inst.log.take();
    assert!(
        messages.iter().any(|m| m.status == ERROR
            && m.text.contains("GUID mismatch")
            && m.text.contains(&guid())),
        "{messages:#?}"
    );
    inst.c = null_mut();
}

#[test]
fn model_exchange_and_missing_arguments_are_refused() {
    let fmu = Fmu::load();
    let (_dir, uri) = resources("arguments");
    let g = std::ffi::CString::new(guid()).unwrap();
    let u = std::ffi::CString::new(uri).unwrap();
    // SAFETY: NULL callbacks and a Model Exchange request must both be refused with NULL.
    unsafe {
        let c = (fmu.f.fmi2Instantiate)(c"x".as_ptr(), 1, g.as_ptr(), u.as_ptr(), null(), 0, 0);
        assert!(c.is_null(), "NULL callbacks");
    }
    let inst = fmu.instantiate("", None, "file:///tmp");
    assert!(inst.c.is_null(), "empty instance name");
    assert!(inst.log.has("instanceName"));
}

#[test]
fn a_missing_resource_folder_fails_initialization_with_the_path() {
    let fmu = Fmu::load();
    let inst = fmu.instantiate("no resources", None, "file:///no/such/folder");
    assert!(
        !inst.c.is_null(),
        "the resource location is only needed when initialization ends"
    );
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.enter(), OK);
    assert_eq!(inst.exit(), ERROR);
    assert!(inst.log.has("/no/such/folder/default_scene.toml"));
}

#[test]
fn illegal_call_sequences_are_refused_and_leave_the_state_alone() {
    let fmu = Fmu::load();
    let (_dir, uri) = resources("sequence");
    let inst = fmu.instantiate("sequence", None, &uri);
    assert_eq!(inst.do_step(0.0, 0.001), ERROR);
    assert!(inst.log.has("fmi2DoStep: illegal call sequence"));
    assert_eq!(inst.exit(), ERROR, "exit without enter");
    assert!(inst.log.has("illegal call sequence"));
    let mut v = 0.0;
    let r = vr("force.y");
    // SAFETY: live instance, one value.
    assert_eq!(
        unsafe { (fmu.f.fmi2GetReal)(inst.c, &r, 1, &mut v) },
        ERROR,
        "no reading before initialization"
    );
    assert!(inst.log.has("illegal call sequence"));
    // The instance is still usable.
    let entry = Entry::standard();
    inst.initialize(COARSE_DX, entry.x, entry.y_at(0.0), 0.0, -entry.speed);
    assert_eq!(inst.setup(0.0), ERROR, "setup after initialization");
    assert!(inst.log.has("fmi2SetupExperiment: illegal call sequence"));
    assert_eq!(entry.step(&inst, 0.0, 0.001), OK);
    assert_eq!(inst.terminate(), OK);
    assert_eq!(inst.do_step(0.001, 0.001), ERROR, "no step after terminate");
    assert!(inst.log.has("illegal call sequence"));
}

#[test]
fn a_fixed_parameter_cannot_change_after_initialization() {
    let fmu = Fmu::load();
    let (inst, _dir) = initialized(&fmu, "fixed");
    assert_eq!(inst.set_real("numerics.dx", 0.01), ERROR);
    assert!(inst.log.has("fixed parameter"));
}

#[test]
fn outputs_unknown_references_and_wrong_types_are_refused() {
    let fmu = Fmu::load();
    let (dir, uri) = resources("types");
    let _ = dir;
    let inst = fmu.instantiate("types", None, &uri);
    assert_eq!(inst.set_real("force.y", 1.0), ERROR);
    assert!(inst.log.has("is an output"));
    assert_eq!(inst.reset(), OK);
    let r = 9999u32;
    let v = 1.0;
    // SAFETY: live instance, one value.
    assert_eq!(unsafe { (fmu.f.fmi2SetReal)(inst.c, &r, 1, &v) }, ERROR);
    assert!(inst.log.has("no variable has value reference 9999"));
    assert_eq!(inst.reset(), OK);
    assert_eq!(inst.set_integer("numerics.dx", 1), ERROR);
    assert!(inst.log.has("not Integer"));
    assert_eq!(inst.reset(), OK);
    // SAFETY: a NULL value array for one value reference.
    let r = vr("body.x");
    assert_eq!(unsafe { (fmu.f.fmi2SetReal)(inst.c, &r, 1, null()) }, ERROR);
    assert!(inst.log.has("value is NULL"));
}

#[test]
fn a_nan_input_is_refused_and_a_saved_state_restores_the_instance() {
    let fmu = Fmu::load();
    let (inst, _dir) = initialized(&fmu, "nan");
    let entry = Entry::standard();
    assert_eq!(entry.step(&inst, 0.0, 0.002), OK);
    let (s, saved) = inst.get_state();
    assert_eq!(s, OK);
    let before = inst.output_bits();
    assert_eq!(inst.set_real("body.vy", f64::NAN), ERROR);
    assert!(inst.log.has("must be finite"));
    assert_eq!(
        inst.do_step(0.002, 0.002),
        ERROR,
        "the instance is in the error state"
    );
    assert!(inst.log.has("illegal call sequence"));
    assert_eq!(
        inst.get_real("force.y").to_bits(),
        before[1],
        "outputs stay readable in the error state"
    );
    assert_eq!(inst.set_state(saved), OK);
    assert_eq!(
        entry.step(&inst, 0.002, 0.002),
        OK,
        "{:#?}",
        inst.log.take()
    );
}

#[test]
fn a_cylinder_through_the_floor_or_a_wall_is_refused_and_recoverable() {
    let fmu = Fmu::load();
    let (inst, _dir) = initialized(&fmu, "floor");
    let (_, saved) = inst.get_state();
    inst.set_inputs(0.5, 0.05, 0.0, 0.0);
    assert_eq!(inst.do_step(0.0, 0.002), ERROR);
    assert!(inst.log.has("through the floor"));
    assert_eq!(inst.set_state(saved), OK);
    inst.set_inputs(0.97, 0.5, 0.0, 0.0);
    assert_eq!(inst.do_step(0.0, 0.002), ERROR);
    assert!(inst.log.has("through a wall"));
    assert_eq!(inst.set_state(saved), OK);
    // A trajectory that reaches the floor within the step is refused by the solver, state unchanged.
    inst.set_inputs(0.5, 0.06, 0.0, -10.0);
    assert_eq!(inst.do_step(0.0, 0.01), ERROR);
    assert!(inst.log.has("floor"));
    assert_eq!(inst.set_state(saved), OK);
    let entry = Entry::standard();
    assert_eq!(entry.step(&inst, 0.0, 0.002), OK);
}

#[test]
fn negative_zero_and_nan_step_sizes_are_refused() {
    let fmu = Fmu::load();
    let (inst, _dir) = initialized(&fmu, "step size");
    let (_, saved) = inst.get_state();
    for h in [-0.001, 0.0, f64::NAN] {
        assert_eq!(inst.do_step(0.0, h), ERROR, "h = {h}");
        assert!(inst.log.has("step size must be positive"));
        assert_eq!(inst.set_state(saved), OK);
    }
}

#[test]
fn a_mismatched_communication_point_is_refused() {
    let fmu = Fmu::load();
    let (inst, _dir) = initialized(&fmu, "point");
    let entry = Entry::standard();
    assert_eq!(entry.step(&inst, 0.0, 0.002), OK);
    let (_, saved) = inst.get_state();
    assert_eq!(inst.do_step(0.003, 0.002), ERROR);
    assert!(inst.log.has("does not match the FMU's time"));
    assert_eq!(inst.set_state(saved), OK);
    assert_eq!(
        inst.do_step(0.0, 0.002),
        ERROR,
        "going back in time needs fmi2SetFMUstate"
    );
    assert!(inst.log.has("does not match"));
    assert_eq!(inst.set_state(saved), OK);
    assert_eq!(entry.step(&inst, 0.002, 0.002), OK);
}

#[test]
fn a_jump_in_the_position_input_is_a_warning() {
    let fmu = Fmu::load();
    let (inst, _dir) = initialized(&fmu, "jump");
    let entry = Entry::standard();
    assert_eq!(entry.step(&inst, 0.0, 0.002), OK);
    assert!(
        inst.log.take().iter().all(|m| m.status != WARNING),
        "a consistent input is no jump"
    );
    inst.set_inputs(0.5, entry.y_at(0.002) + 0.02, 0.0, -1.0);
    assert_eq!(inst.do_step(0.002, 0.002), WARNING);
    let messages = inst.log.take();
    assert!(
        messages.iter().any(|m| m.status == WARNING
            && m.category == "logStatusWarning"
            && m.text.contains("away from")),
        "{messages:#?}"
    );
}

#[test]
fn corrupt_or_foreign_serialized_states_are_refused() {
    let fmu = Fmu::load();
    let (inst, _dir) = initialized(&fmu, "corrupt");
    let (_, saved) = inst.get_state();
    let bytes = inst.serialize(saved);
    let mut flipped = bytes.clone();
    let k = flipped.len() / 2;
    flipped[k] ^= 1;
    let cases: [(&[u8], &str); 4] = [
        (&flipped, "checksum"),
        (&bytes[..bytes.len() - 10], "payload bytes"),
        (&bytes[..5], "header"),
        (
            b"this is not an FMU state at all, but it is long enough",
            "marker",
        ),
    ];
    for (case, why) in cases {
        let (status, state) = inst.deserialize(case);
        assert_eq!(status, ERROR, "{why}");
        assert!(state.is_null());
        assert!(inst.log.has(why), "{why}");
        assert_eq!(inst.set_state(saved), OK);
    }
    let mut freed = saved;
    assert_eq!(inst.free_state(&mut freed), OK);
    assert!(freed.is_null());
    assert_eq!(inst.set_state(saved), ERROR, "a freed state is refused");
    assert!(inst.log.has("not a live state"));
}

#[test]
fn unsupported_functions_log_and_keep_the_state() {
    let fmu = Fmu::load();
    let (inst, _dir) = initialized(&fmu, "unsupported");
    let f = &fmu.f;
    let mut v = 0.0;
    let mut i = 0;
    // SAFETY: live instance; the pointers are valid or unused.
    unsafe {
        let (unknown, known, dv) = (vr("force.y"), vr("body.y"), 1.0);
        let mut out = 0.0;
        assert_eq!(
            (f.fmi2GetDirectionalDerivative)(inst.c, &unknown, 1, &known, 1, &dv, &mut out),
            ERROR
        );
        assert!(inst.log.has("with respect to `body.y`"));
        assert_eq!(
            (f.fmi2SetRealInputDerivatives)(inst.c, null(), 0, null(), null()),
            ERROR
        );
        assert!(inst.log.has("input derivatives"));
        assert_eq!(
            (f.fmi2GetRealOutputDerivatives)(inst.c, null(), 0, null(), null_mut()),
            ERROR
        );
        assert!(inst.log.has("output derivatives"));
        assert_eq!((f.fmi2CancelStep)(inst.c), ERROR);
        assert!(inst.log.has("illegal call sequence"));
        assert_eq!((f.fmi2GetStatus)(inst.c, 0, &mut i), ERROR);
        assert!(inst.log.has("fmi2DoStepStatus"));
        assert_eq!((f.fmi2GetRealStatus)(inst.c, 0, &mut v), ERROR);
        assert_eq!((f.fmi2GetBooleanStatus)(inst.c, 3, &mut i), OK);
        assert_eq!(i, 0, "fmi2Terminated is false");
        assert_eq!(
            (f.fmi2SetDebugLogging)(inst.c, 1, 1, [c"logNoSuchThing".as_ptr()].as_ptr()),
            ERROR
        );
        assert!(inst.log.has("unknown log category"));
    }
    assert_eq!(
        inst.do_step(0.0, 0.002),
        ERROR,
        "an unknown category is an error like any other"
    );
    assert!(inst.log.has("illegal call sequence"));
}

#[test]
fn debug_logging_categories_are_honoured() {
    let fmu = Fmu::load();
    let (inst, _dir) = initialized(&fmu, "categories");
    let entry = Entry::standard();
    // SAFETY: live instance, one category name.
    unsafe {
        assert_eq!(
            (fmu.f.fmi2SetDebugLogging)(inst.c, 1, 1, [c"logStep".as_ptr()].as_ptr()),
            OK
        );
    }
    assert_eq!(entry.step(&inst, 0.0, 0.002), OK);
    let messages = inst.log.take();
    assert!(
        messages.iter().any(|m| m.category == "logStep"),
        "{messages:#?}"
    );
    // SAFETY: live instance, no categories = all.
    unsafe {
        assert_eq!((fmu.f.fmi2SetDebugLogging)(inst.c, 0, 0, null()), OK);
    }
    assert_eq!(entry.step(&inst, 0.002, 0.002), OK);
    assert!(inst.log.take().is_empty(), "logging off");
}
