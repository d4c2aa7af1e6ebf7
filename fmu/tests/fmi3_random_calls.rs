//! Random FMI 3.0 call sequences through the C ABI: initialization, parameters and inputs with special
//! values, steps of every size (with early return and intermediate updates on), saved states, reset,
//! terminate and the functions of modes this FMU lacks, in any order.
//!
//! A small model of the FMI 3.0 Co-Simulation state machine, written here from the standard and not from
//! `fmu/src/fmi3_state_machine.rs`, says which calls are legal where. Every call is checked: an illegal
//! one returns fmi3Error with "illegal call sequence"; every fmi3Error comes with a message; no call
//! reports a caught panic; after every successful step all outputs are finite and `time` is the step's
//! lastSuccessfulTime.

mod common;
mod fmi3_common;
use fmi3_common::*;
use std::ffi::c_void;

#[derive(Clone, Copy, Debug, PartialEq)]
enum St {
    Instantiated,
    Initialization,
    Step,
    Terminated,
    Error,
}

#[derive(Clone, Copy, Debug)]
enum Call {
    Enter,
    Exit,
    DoStep { h: f64, off_by: f64 },
    Set { name: &'static str, value: f64 },
    GetOutputs,
    Terminate,
    Reset,
    SaveState,
    RestoreState,
    EnterEventMode,
}

const NAMES: [&str; 8] = [
    "body.y",
    "body.vy",
    "body.ay",
    "body.x",
    "numerics.dx",
    "fluid.gravity",
    "numerics.dt_max",
    "time",
];
const VALUES: [f64; 10] = [
    0.37,
    0.3,
    -1.0,
    0.0,
    f64::NAN,
    f64::INFINITY,
    1e300,
    0.02,
    -0.02,
    2.0,
];
const STEPS: [f64; 8] = [1e-3, 2e-3, 5e-3, 0.0, -1e-3, f64::NAN, 1e300, 0.012];
const OUTPUTS: [&str; 6] = [
    "force.x",
    "force.y",
    "torque",
    "added_mass",
    "penetration",
    "solver.dt",
];

fn random_call(rng: &mut common::Rng) -> Call {
    match rng.below(11) {
        0 => Call::Enter,
        1 => Call::Exit,
        2..=4 => Call::DoStep {
            h: rng.pick(&STEPS),
            off_by: if rng.chance(0.1) { 1e-3 } else { 0.0 },
        },
        5 => Call::Set {
            name: rng.pick(&NAMES),
            value: rng.pick(&VALUES),
        },
        6 => Call::GetOutputs,
        7 => match rng.below(3) {
            0 => Call::Terminate,
            1 => Call::Reset,
            _ => Call::EnterEventMode,
        },
        8 => Call::SaveState,
        9 => Call::RestoreState,
        _ => Call::Set {
            name: "body.y",
            value: 0.37,
        },
    }
}

fn legal(call: Call, s: St) -> bool {
    use St::*;
    match call {
        Call::Enter => s == Instantiated,
        Call::Exit => s == Initialization,
        Call::DoStep { .. } | Call::Terminate => s == Step,
        Call::Set { .. } => matches!(s, Instantiated | Initialization | Step),
        Call::GetOutputs => matches!(s, Initialization | Step | Terminated | Error),
        Call::Reset | Call::SaveState | Call::RestoreState | Call::EnterEventMode => true,
    }
}

/// Runs one sequence; returns the number of calls that succeeded.
fn run(fmu: &Fmu3, calls: &[Call]) -> usize {
    let inst = fmu
        .instantiate(
            None,
            common::COARSE_SCENE,
            true,
            Environment::default(),
            Some(on_update),
        )
        .unwrap_or_else(|env| panic!("{:#?}", env.messages.borrow()));
    let (mut state, mut t) = (St::Instantiated, 0.0);
    let mut saved: Option<(*mut c_void, St, f64)> = None;
    let mut succeeded = 0;
    for (k, &call) in calls.iter().enumerate() {
        let where_ = format!("call {k} {call:?} in {state:?}");
        let status = match call {
            Call::Enter => inst.enter(),
            Call::Exit => inst.exit(),
            Call::DoStep { h, off_by } => {
                let step = inst.do_step(t + off_by, h);
                if step.status == OK {
                    t = step.last_successful_time;
                    assert_eq!(inst.get("time"), t, "{where_}");
                    for name in OUTPUTS {
                        assert!(inst.get(name).is_finite(), "{where_}: {name}");
                    }
                }
                step.status
            }
            Call::Set { name, value } => inst.set(name, value),
            Call::GetOutputs => {
                let vrs: Vec<u32> = OUTPUTS.iter().map(|n| vr(n)).collect();
                let mut values = [f64::NAN; OUTPUTS.len()];
                // SAFETY: live instance; arrays of the counts given.
                let s = unsafe {
                    (fmu.f.fmi3GetFloat64)(
                        inst.inst,
                        vrs.as_ptr(),
                        vrs.len(),
                        values.as_mut_ptr(),
                        values.len(),
                    )
                };
                if s == OK {
                    assert!(values.iter().all(|v| v.is_finite()), "{where_}: {values:?}");
                }
                s
            }
            // SAFETY (these four): a live instance, and a state it saved and has not freed.
            Call::Terminate => unsafe { (fmu.f.fmi3Terminate)(inst.inst) },
            Call::Reset => unsafe { (fmu.f.fmi3Reset)(inst.inst) },
            Call::EnterEventMode => unsafe { (fmu.f.fmi3EnterEventMode)(inst.inst) },
            Call::SaveState => {
                let mut handle = saved.map_or(std::ptr::null_mut(), |s| s.0);
                let s = unsafe { (fmu.f.fmi3GetFMUState)(inst.inst, &mut handle) };
                if s == OK {
                    saved = Some((handle, state, t));
                }
                s
            }
            Call::RestoreState => match saved {
                Some((handle, _, _)) => unsafe { (fmu.f.fmi3SetFMUState)(inst.inst, handle) },
                None => {
                    succeeded += 1;
                    continue;
                }
            },
        };
        let messages = std::mem::take(&mut *inst.env.messages.borrow_mut());
        assert!(
            !messages.iter().any(|m| m.2.contains("internal error")),
            "{where_}: {messages:#?}"
        );
        assert!(
            matches!(status, OK | WARNING | ERROR),
            "{where_}: status {status}"
        );
        if !legal(call, state) {
            assert_eq!(status, ERROR, "{where_}");
            assert!(
                messages
                    .iter()
                    .any(|m| m.2.contains("illegal call sequence")),
                "{where_}: {messages:#?}"
            );
            continue;
        }
        if status == ERROR {
            assert!(!messages.is_empty(), "{where_}: an error without a message");
            if !matches!(call, Call::EnterEventMode) {
                state = St::Error;
            }
            continue;
        }
        assert!(
            !matches!(call, Call::EnterEventMode),
            "{where_}: no event mode, yet OK"
        );
        succeeded += 1;
        state = match call {
            Call::Enter => St::Initialization,
            Call::Exit | Call::DoStep { .. } => St::Step,
            Call::Terminate => St::Terminated,
            Call::Reset => {
                t = 0.0;
                St::Instantiated
            }
            Call::RestoreState => {
                let (_, s, saved_t) = saved.expect("restored only when saved");
                t = saved_t;
                s
            }
            _ => state,
        };
    }
    if let Some((mut handle, _, _)) = saved {
        // SAFETY: a live instance and a state it saved.
        unsafe { (fmu.f.fmi3FreeFMUState)(inst.inst, &mut handle) };
    }
    succeeded
}

#[test]
fn random_fmi3_call_sequences_keep_to_the_state_machine_and_never_give_nan() {
    let fmu = Fmu3::load();
    let mut rng = common::Rng(3);
    let mut succeeded = 0;
    for _ in 0..40 {
        let mut calls = vec![Call::Enter, Call::Exit];
        calls.extend((0..30).map(|_| random_call(&mut rng)));
        // Half the sequences start from a proper initialization, the others from anywhere.
        if rng.chance(0.5) {
            calls.drain(..2);
        }
        succeeded += run(&fmu, &calls);
    }
    assert!(
        succeeded > 300,
        "too few calls succeeded to test anything: {succeeded}"
    );
}
