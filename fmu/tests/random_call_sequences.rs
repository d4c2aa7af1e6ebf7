//! Random FMI 2.0 call sequences through the C ABI (issue 17): instantiation with good and bad
//! arguments, any value reference with any value (NaN, ±inf, 1e300, …), steps of every size and from
//! every point, saved, serialized and damaged states, reset, terminate and free, in any order.
//!
//! A small model of the FMI 2.0 Co-Simulation state machine (written here from the standard's table,
//! independently of `fmu/src/state_machine.rs`) says which calls are legal in which state. Every call
//! is checked: the status is one the standard allows for it (an illegal call is refused with fmi2Error
//! and the message "illegal call sequence", and leaves the state alone), a call whose arguments are
//! good returns fmi2OK, one whose arguments are bad returns fmi2Error, every fmi2Error comes with a
//! message through the logger, no call reports a caught panic, and every Real read after fmi2OK or
//! fmi2Warning (including all outputs after each successful step) is finite.
//!
//! CI runs `PLUNGE_ROBUSTNESS_SEQUENCES` sequences (default 300) from `PLUNGE_ROBUSTNESS_SEED`
//! (default 17); `PLUNGE_ROBUSTNESS_FULL=1` runs 10 000 (scripts/robustness.sh). A failing sequence is
//! shrunk (calls dropped while it still fails) and printed; the shrunk ones found so far are the
//! regression tests at the end of this file.

mod common;
use common::*;
use std::ffi::{c_char, c_int, c_void, CString};
use std::ptr::{null, null_mut};

const SPECIAL_REALS: [f64; 16] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e300,
    -1e300,
    0.0,
    -0.0,
    1e-300,
    5e-324,
    -1.0,
    0.5,
    0.02,
    0.37,
    1e9,
    -0.02,
    2.0,
];
const SPECIAL_INTEGERS: [i32; 7] = [0, 1, 2, -1, i32::MIN, i32::MAX, 3];
const STEP_SIZES: [f64; 13] = [
    1e-3,
    2e-3,
    5e-4,
    0.0,
    -1e-3,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e300,
    1e9,
    1e-300,
    5e-324,
    0.1,
];
const SCENE_STRINGS: [&str; 8] = [
    "",
    "/no/such/scene.toml",
    "/dev/zero",
    "/tmp",
    "default_scene.toml",
    "%s%n%p",
    "sc\u{e8}ne \u{1F30A}.toml",
    "../../../../etc/passwd",
];
const CATEGORIES: [&str; 6] = [
    "logEvents",
    "logStep",
    "logStatusWarning",
    "logStatusError",
    "logNoSuchThing",
    "",
];

// ----- the state machine of FMI 2.0 CS (FMI 2.0.4, section 4.2.4) --------------------------------------

#[derive(Clone, Copy, Debug, PartialEq)]
enum St {
    Instantiated,
    Initialization,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

/// The functions called with an instance.
#[derive(Clone, Copy, Debug, PartialEq)]
enum F {
    SetDebugLogging,
    Setup,
    Enter,
    Exit,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetState,
    SetState,
    FreeState,
    StateSize,
    Serialize,
    Deserialize,
    DirectionalDerivative,
    SetInputDerivatives,
    GetOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

const ALL_F: [F; 30] = [
    F::SetDebugLogging,
    F::Setup,
    F::Enter,
    F::Exit,
    F::Terminate,
    F::Reset,
    F::GetReal,
    F::GetInteger,
    F::GetBoolean,
    F::GetString,
    F::SetReal,
    F::SetInteger,
    F::SetBoolean,
    F::SetString,
    F::GetState,
    F::SetState,
    F::FreeState,
    F::StateSize,
    F::Serialize,
    F::Deserialize,
    F::DirectionalDerivative,
    F::SetInputDerivatives,
    F::GetOutputDerivatives,
    F::DoStep,
    F::CancelStep,
    F::GetStatus,
    F::GetRealStatus,
    F::GetIntegerStatus,
    F::GetBooleanStatus,
    F::GetStringStatus,
];

/// Whether the standard allows `f` in `s` (the table of section 4.2.4; no asynchronous steps, so no
/// "step in progress" or "step canceled").
fn legal(f: F, s: St) -> bool {
    use St::*;
    let states: &[St] = match f {
        F::SetDebugLogging | F::Reset => &[
            Instantiated,
            Initialization,
            StepComplete,
            StepFailed,
            Terminated,
            Error,
        ],
        F::Setup | F::Enter => &[Instantiated],
        F::Exit => &[Initialization],
        F::Terminate => &[StepComplete, StepFailed],
        F::GetReal | F::GetInteger | F::GetBoolean | F::GetString | F::DirectionalDerivative => {
            &[Initialization, StepComplete, StepFailed, Terminated, Error]
        }
        F::SetReal | F::SetInteger | F::SetBoolean | F::SetString | F::SetInputDerivatives => {
            &[Instantiated, Initialization, StepComplete]
        }
        F::GetState | F::SetState | F::FreeState | F::StateSize | F::Serialize | F::Deserialize => {
            &[
                Instantiated,
                Initialization,
                StepComplete,
                StepFailed,
                Terminated,
                Error,
            ]
        }
        F::GetOutputDerivatives => &[StepComplete, StepFailed, Terminated, Error],
        F::DoStep => &[StepComplete],
        F::CancelStep => &[],
        F::GetStatus
        | F::GetRealStatus
        | F::GetIntegerStatus
        | F::GetBooleanStatus
        | F::GetStringStatus => &[StepComplete, StepFailed, Terminated],
    };
    states.contains(&s)
}

// ----- the calls ---------------------------------------------------------------------------------------

/// How an instance is asked for.
#[derive(Clone, Debug)]
struct InstantiateArgs {
    name: Option<&'static str>,
    fmu_type: c_int,
    guid: Option<&'static str>,
    /// None = NULL, Some("") = the test's resources.
    uri: Option<&'static str>,
    callbacks: bool,
    logger: bool,
    logging_on: bool,
}

impl InstantiateArgs {
    fn good() -> InstantiateArgs {
        InstantiateArgs {
            name: Some("random"),
            fmu_type: 1,
            guid: None,
            uri: Some(""),
            callbacks: true,
            logger: true,
            logging_on: false,
        }
    }
    fn is_good(&self) -> bool {
        self.name.is_some_and(|n| !n.is_empty())
            && self.fmu_type == 1
            && self.guid.is_none()
            && self.callbacks
    }
}

/// Which pointer of a call is NULL, or a count that is a negative number cast to size_t.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Arrays {
    Fine,
    NullReferences,
    NullValues,
    NegativeCount,
}

/// A damage done to a serialized state before it is read back.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Damage {
    None,
    Truncate(usize),
    Flip(usize, u8),
    Garbage,
    Empty,
    NegativeSize,
}

#[derive(Clone, Debug)]
enum Call {
    Instantiate(InstantiateArgs),
    Free,
    /// A function called with a NULL instance.
    NullInstance(F),
    SetDebugLogging {
        on: bool,
        categories: Vec<&'static str>,
        null_array: bool,
    },
    Setup {
        start: f64,
        stop: Option<f64>,
    },
    Enter,
    Exit,
    Terminate,
    Reset,
    SetReal {
        vrs: Vec<u32>,
        values: Vec<f64>,
        arrays: Arrays,
    },
    GetReal {
        vrs: Vec<u32>,
        arrays: Arrays,
    },
    SetInteger {
        vrs: Vec<u32>,
        values: Vec<i32>,
        arrays: Arrays,
    },
    GetInteger {
        vrs: Vec<u32>,
        arrays: Arrays,
    },
    SetBoolean {
        vrs: Vec<u32>,
    },
    GetBoolean {
        vrs: Vec<u32>,
    },
    SetString {
        vr: u32,
        value: Option<&'static str>,
    },
    GetString {
        vrs: Vec<u32>,
    },
    /// The body's inputs where its trajectory went (the call a master makes before each step).
    SetInputs,
    /// `t` relative to the FMU's time: 0 = the right communication point.
    DoStep {
        offset: f64,
        h: f64,
    },
    GetState {
        overwrite: Option<usize>,
    },
    SetState {
        slot: usize,
    },
    FreeState {
        slot: usize,
        null_pointer: bool,
    },
    StateSize {
        slot: usize,
    },
    /// `short` bytes fewer than needed (0 = the right size).
    Serialize {
        slot: usize,
        short: usize,
    },
    Deserialize {
        blob: usize,
        damage: Damage,
    },
    Unsupported(F),
    Status {
        f: F,
        kind: c_int,
        null_value: bool,
    },
}

impl Call {
    fn function(&self) -> Option<F> {
        Some(match self {
            Call::Instantiate(_) | Call::Free | Call::NullInstance(_) => return None,
            Call::SetDebugLogging { .. } => F::SetDebugLogging,
            Call::Setup { .. } => F::Setup,
            Call::Enter => F::Enter,
            Call::Exit => F::Exit,
            Call::Terminate => F::Terminate,
            Call::Reset => F::Reset,
            Call::SetReal { .. } | Call::SetInputs => F::SetReal,
            Call::GetReal { .. } => F::GetReal,
            Call::SetInteger { .. } => F::SetInteger,
            Call::GetInteger { .. } => F::GetInteger,
            Call::SetBoolean { .. } => F::SetBoolean,
            Call::GetBoolean { .. } => F::GetBoolean,
            Call::SetString { .. } => F::SetString,
            Call::GetString { .. } => F::GetString,
            Call::DoStep { .. } => F::DoStep,
            Call::GetState { .. } => F::GetState,
            Call::SetState { .. } => F::SetState,
            Call::FreeState { .. } => F::FreeState,
            Call::StateSize { .. } => F::StateSize,
            Call::Serialize { .. } => F::Serialize,
            Call::Deserialize { .. } => F::Deserialize,
            Call::Unsupported(f) => *f,
            Call::Status { f, .. } => *f,
        })
    }
}

/// What the model expects of a legal call.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Expect {
    Ok,
    Error,
    Either,
}

// ----- the runner --------------------------------------------------------------------------------------

/// A saved state as the model knows it.
#[derive(Clone)]
struct Saved {
    handle: *mut c_void,
    live: bool,
    state: St,
    time: f64,
    trajectory: [f64; 4],
}

struct Live {
    c: Component,
    log: Box<Log>,
    logs: bool,
}

/// Counts for the report.
#[derive(Default, Clone, Copy, Debug)]
struct Counts {
    sequences: u64,
    calls: u64,
    ok: u64,
    warning: u64,
    discard: u64,
    error: u64,
    illegal: u64,
    steps_ok: u64,
}

struct Runner<'a> {
    fmu: &'a Fmu,
    uri: CString,
    variables: Vec<Described>,
    live: Option<Live>,
    st: St,
    time: f64,
    /// The body's x, y, vx, vy along the trajectory the inputs follow.
    trajectory: [f64; 4],
    saved: Vec<Saved>,
    blobs: Vec<(Vec<u8>, St, f64, [f64; 4])>,
    counts: Counts,
}

const START_TRAJECTORY: [f64; 4] = [0.5, 0.37, 0.0, -1.0];

impl<'a> Runner<'a> {
    fn new(fmu: &'a Fmu, uri: &str) -> Runner<'a> {
        Runner {
            fmu,
            uri: CString::new(uri).unwrap(),
            variables: described_variables(),
            live: None,
            st: St::Instantiated,
            time: 0.0,
            trajectory: START_TRAJECTORY,
            saved: Vec::new(),
            blobs: Vec::new(),
            counts: Counts::default(),
        }
    }

    fn variable(&self, vr: u32) -> Option<&Described> {
        self.variables.get(vr as usize).filter(|v| v.vr == vr)
    }

    // ----- generation ----------------------------------------------------------------------------

    fn random_vrs(&self, rng: &mut Rng, kind: &str) -> Vec<u32> {
        let n = rng.pick(&[0usize, 1, 1, 1, 2, 3]);
        (0..n)
            .map(|_| {
                if rng.chance(0.8) {
                    let of_kind: Vec<u32> = self
                        .variables
                        .iter()
                        .filter(|v| v.kind == kind)
                        .map(|v| v.vr)
                        .collect();
                    rng.pick(&of_kind)
                } else {
                    let wild = [
                        rng.below(self.variables.len() + 2) as u32,
                        u32::MAX,
                        self.variables.len() as u32,
                    ];
                    rng.pick(&wild)
                }
            })
            .collect()
    }

    fn random_arrays(rng: &mut Rng) -> Arrays {
        if rng.chance(0.9) {
            Arrays::Fine
        } else {
            rng.pick(&[
                Arrays::NullReferences,
                Arrays::NullValues,
                Arrays::NegativeCount,
            ])
        }
    }

    fn random_call(&self, rng: &mut Rng) -> Call {
        let f = rng.pick(&ALL_F);
        match f {
            F::SetDebugLogging => Call::SetDebugLogging {
                on: rng.chance(0.5),
                categories: (0..rng.below(3)).map(|_| rng.pick(&CATEGORIES)).collect(),
                null_array: rng.chance(0.1),
            },
            F::Setup => Call::Setup {
                start: rng.pick(&SPECIAL_REALS),
                stop: rng.chance(0.5).then(|| rng.pick(&SPECIAL_REALS)),
            },
            F::Enter => Call::Enter,
            F::Exit => Call::Exit,
            F::Terminate => Call::Terminate,
            F::Reset => Call::Reset,
            F::GetReal => Call::GetReal {
                vrs: self.random_vrs(rng, "Real"),
                arrays: Self::random_arrays(rng),
            },
            F::SetReal => {
                let vrs = self.random_vrs(rng, "Real");
                let values = vrs.iter().map(|_| rng.pick(&SPECIAL_REALS)).collect();
                Call::SetReal {
                    vrs,
                    values,
                    arrays: Self::random_arrays(rng),
                }
            }
            F::GetInteger => Call::GetInteger {
                vrs: self.random_vrs(rng, "Integer"),
                arrays: Self::random_arrays(rng),
            },
            F::SetInteger => {
                let vrs = self.random_vrs(rng, "Integer");
                let values = vrs.iter().map(|_| rng.pick(&SPECIAL_INTEGERS)).collect();
                Call::SetInteger {
                    vrs,
                    values,
                    arrays: Self::random_arrays(rng),
                }
            }
            F::GetBoolean => Call::GetBoolean {
                vrs: self.random_vrs(rng, "Real"),
            },
            F::SetBoolean => Call::SetBoolean {
                vrs: self.random_vrs(rng, "Real"),
            },
            F::GetString => Call::GetString {
                vrs: self.random_vrs(rng, "String"),
            },
            F::SetString => Call::SetString {
                vr: self.random_vrs(rng, "String").first().copied().unwrap_or(0),
                value: rng.chance(0.9).then(|| rng.pick(&SCENE_STRINGS)),
            },
            F::DoStep => Call::DoStep {
                offset: rng.pick(&[0.0, 0.0, 0.0, 1e-3, -1e-3, 1e-12, f64::NAN, 1e300]),
                h: rng.pick(&STEP_SIZES),
            },
            F::GetState => Call::GetState {
                overwrite: rng.chance(0.3).then(|| rng.below(4)),
            },
            F::SetState => Call::SetState { slot: rng.below(4) },
            F::FreeState => Call::FreeState {
                slot: rng.below(4),
                null_pointer: rng.chance(0.1),
            },
            F::StateSize => Call::StateSize { slot: rng.below(4) },
            F::Serialize => Call::Serialize {
                slot: rng.below(4),
                short: rng.pick(&[0, 0, 0, 1, 100]),
            },
            F::Deserialize => Call::Deserialize {
                blob: rng.below(3),
                damage: match rng.below(8) {
                    0..=2 => Damage::None,
                    3 => Damage::Truncate(rng.below(1 << 16)),
                    4 => Damage::Flip(rng.below(1 << 16), 1 << rng.below(8)),
                    5 => Damage::Garbage,
                    6 => Damage::Empty,
                    _ => Damage::NegativeSize,
                },
            },
            F::DirectionalDerivative
            | F::SetInputDerivatives
            | F::GetOutputDerivatives
            | F::CancelStep => Call::Unsupported(f),
            F::GetStatus
            | F::GetRealStatus
            | F::GetIntegerStatus
            | F::GetBooleanStatus
            | F::GetStringStatus => Call::Status {
                f,
                kind: rng.pick(&[0, 1, 2, 3, -1, 99]),
                null_value: rng.chance(0.1),
            },
        }
    }

    /// The call a well-behaved master would make next.
    fn natural_call(&self, rng: &mut Rng) -> Call {
        match self.st {
            St::Instantiated => rng.pick(&[
                Call::Setup {
                    start: 0.0,
                    stop: None,
                },
                Call::Enter,
            ]),
            St::Initialization => {
                if rng.chance(0.4) {
                    Call::SetInputs
                } else {
                    Call::Exit
                }
            }
            St::StepComplete => match rng.below(10) {
                0..=3 => Call::SetInputs,
                4..=7 => Call::DoStep {
                    offset: 0.0,
                    h: rng.pick(&[1e-3, 2e-3, 5e-4]),
                },
                8 => Call::GetState { overwrite: None },
                _ => Call::Serialize {
                    slot: self.saved.len().saturating_sub(1),
                    short: 0,
                },
            },
            St::StepFailed | St::Terminated | St::Error => match rng.below(4) {
                0 => Call::Reset,
                1 => Call::Free,
                _ => Call::SetState { slot: rng.below(4) },
            },
        }
    }

    fn next_call(&self, rng: &mut Rng) -> Call {
        if self.live.is_none() {
            let mut args = InstantiateArgs::good();
            if rng.chance(0.15) {
                match rng.below(7) {
                    0 => args.name = rng.pick(&[None, Some("")]),
                    1 => args.fmu_type = rng.pick(&[0, 2, -1]),
                    2 => args.guid = rng.pick(&[Some("{not-the-guid}"), Some("")]),
                    3 => {
                        args.uri =
                            rng.pick(&[None, Some("file:///no/such/folder"), Some("http://x")])
                    }
                    4 => args.callbacks = false,
                    5 => args.logger = false,
                    _ => args.logging_on = true,
                }
            }
            return Call::Instantiate(args);
        }
        if rng.chance(0.02) {
            return Call::NullInstance(rng.pick(&ALL_F));
        }
        if rng.chance(0.7) {
            self.natural_call(rng)
        } else {
            self.random_call(rng)
        }
    }

    // ----- execution -----------------------------------------------------------------------------

    fn reset_model(&mut self) {
        self.st = St::Instantiated;
        self.time = 0.0;
        self.trajectory = START_TRAJECTORY;
    }

    fn slot(&self, k: usize) -> Option<&Saved> {
        self.saved.get(k)
    }

    fn instantiate(&self, args: &InstantiateArgs) -> (Component, Box<Log>) {
        let log = Box::new(Log::default());
        let mut callbacks = callbacks_recording_into(&log);
        if !args.logger {
            callbacks.logger = None;
        }
        let guid_text = CString::new(args.guid.map(str::to_string).unwrap_or_else(guid)).unwrap();
        let name = args.name.map(|n| CString::new(n).unwrap());
        let uri = args.uri.map(|u| {
            if u.is_empty() {
                self.uri.clone()
            } else {
                CString::new(u).unwrap()
            }
        });
        // SAFETY: NULL or valid C strings and callbacks; the FMU copies them during the call.
        let c = unsafe {
            (self.fmu.f.fmi2Instantiate)(
                name.as_ref().map_or(null(), |n| n.as_ptr()),
                args.fmu_type,
                guid_text.as_ptr(),
                uri.as_ref().map_or(null(), |u| u.as_ptr()),
                if args.callbacks { &callbacks } else { null() },
                0,
                c_int::from(args.logging_on),
            )
        };
        (c, log)
    }

    /// Runs one call and checks it against the model; Err says what was wrong.
    fn execute(&mut self, call: &Call) -> Result<(), String> {
        match call {
            Call::Instantiate(args) => return self.execute_instantiate(args),
            Call::Free => {
                if let Some(live) = self.live.take() {
                    // SAFETY: a live instance of this library, freed once.
                    unsafe { (self.fmu.f.fmi2FreeInstance)(live.c) };
                    self.counts.calls += 1;
                    self.saved.clear();
                }
                return Ok(());
            }
            Call::NullInstance(f) => {
                let status = call_with_null_instance(self.fmu, *f);
                self.counts.calls += 1;
                self.count(status);
                return if status == ERROR {
                    Ok(())
                } else {
                    Err(format!("{f:?} with a NULL instance returned {status}"))
                };
            }
            _ => {}
        }
        let Some(f) = call.function() else {
            return Ok(());
        };
        let Some(live) = &self.live else {
            return Ok(()); // replaying a shrunk sequence: nothing to call
        };
        let (c, logs) = (live.c, live.logs);
        live.log.take();
        let is_legal = legal(f, self.st);
        let expect = self.expectation(call);
        let (status, reals) = self.invoke(c, call);
        self.counts.calls += 1;
        self.count(status);
        let messages = self.live.as_ref().unwrap().log.take();
        let error_logged = messages.iter().any(|m| m.status == ERROR);
        let illegal_logged = messages
            .iter()
            .any(|m| m.text.contains("illegal call sequence"));
        if let Some(m) = messages.iter().find(|m| m.text.contains("internal error")) {
            return Err(format!("{f:?}: a panic was caught: {}", m.text));
        }
        if !(OK..=ERROR).contains(&status) {
            return Err(format!("{f:?} returned status {status}"));
        }
        if status == DISCARD && f != F::DoStep {
            return Err(format!("{f:?} returned fmi2Discard"));
        }
        if !is_legal {
            self.counts.illegal += 1;
            if status != ERROR || (logs && !illegal_logged) {
                return Err(format!(
                    "{f:?} is illegal in {:?} but returned {status} with {messages:?}",
                    self.st
                ));
            }
            return Ok(());
        }
        if logs && illegal_logged {
            return Err(format!(
                "{f:?} is legal in {:?} but was refused as illegal: {messages:?}",
                self.st
            ));
        }
        if status == ERROR && logs && !error_logged {
            return Err(format!("{f:?} returned fmi2Error without a message"));
        }
        match expect {
            Expect::Ok if status != OK && !(f == F::DoStep && status == WARNING) => {
                return Err(format!(
                    "{call:?} in {:?} should succeed, returned {status}: {messages:?}",
                    self.st
                ))
            }
            Expect::Error if status != ERROR => {
                return Err(format!(
                    "{call:?} in {:?} should be refused, returned {status}",
                    self.st
                ))
            }
            _ => {}
        }
        if status <= WARNING {
            if let Some(bad) = reals.iter().find(|v| !v.is_finite()) {
                return Err(format!("{call:?} returned fmi2OK with the value {bad}"));
            }
        }
        self.transition(call, f, status)?;
        if f == F::DoStep && status <= WARNING || f == F::Exit && status == OK {
            self.check_outputs(c)?;
        }
        Ok(())
    }

    fn execute_instantiate(&mut self, args: &InstantiateArgs) -> Result<(), String> {
        let (c, log) = self.instantiate(args);
        self.counts.calls += 1;
        let messages = log.take();
        if c.is_null() {
            self.counts.error += 1;
            if args.is_good() {
                return Err(format!("good arguments {args:?} gave NULL: {messages:?}"));
            }
            if args.callbacks && args.logger && !messages.iter().any(|m| m.status == ERROR) {
                return Err(format!("{args:?} gave NULL without a message"));
            }
            return Ok(());
        }
        self.counts.ok += 1;
        if !args.is_good() {
            // SAFETY: the instance just made.
            unsafe { (self.fmu.f.fmi2FreeInstance)(c) };
            return Err(format!("bad arguments {args:?} gave an instance"));
        }
        if let Some(previous) = self.live.take() {
            // A second instance beside the first: it is freed at once, the first goes on.
            // SAFETY: the instance just made, freed once.
            unsafe { (self.fmu.f.fmi2FreeInstance)(c) };
            self.live = Some(previous);
            return Ok(());
        }
        self.live = Some(Live {
            c,
            log,
            logs: args.logger,
        });
        self.saved.clear();
        self.reset_model();
        Ok(())
    }

    fn count(&mut self, status: Status) {
        match status {
            OK => self.counts.ok += 1,
            WARNING => self.counts.warning += 1,
            DISCARD => self.counts.discard += 1,
            _ => self.counts.error += 1,
        }
    }

    /// Whether the arguments are good (fmi2OK), bad (fmi2Error) or up to the physics.
    fn expectation(&self, call: &Call) -> Expect {
        let var_ok = |vr: u32, kind: &str| self.variable(vr).is_some_and(|v| v.kind == kind);
        let settable = |vr: u32| {
            self.variable(vr)
                .is_some_and(|v| match v.causality.as_str() {
                    "input" => true,
                    "parameter" => matches!(self.st, St::Instantiated | St::Initialization),
                    _ => false,
                })
        };
        let arrays_fine = |_: &[u32], arrays: Arrays| arrays == Arrays::Fine;
        let verdict = |good: bool| if good { Expect::Ok } else { Expect::Error };
        let live_slot = |k: usize| self.slot(k).is_some_and(|s| s.live);
        match call {
            Call::SetDebugLogging {
                categories,
                null_array,
                ..
            } => verdict(
                categories.is_empty()
                    || (!null_array
                        && categories
                            .iter()
                            .all(|c| !c.is_empty() && *c != "logNoSuchThing")),
            ),
            Call::Setup { start, stop } => {
                verdict(start.is_finite() && stop.is_none_or(|s| s.is_finite() && s >= *start))
            }
            Call::Enter | Call::Terminate | Call::Reset | Call::SetInputs => Expect::Ok,
            Call::Exit => Expect::Either,
            Call::SetReal {
                vrs,
                values,
                arrays,
            } => verdict(
                arrays_fine(vrs, *arrays)
                    && vrs
                        .iter()
                        .zip(values)
                        .all(|(r, v)| var_ok(*r, "Real") && settable(*r) && v.is_finite()),
            ),
            Call::GetReal { vrs, arrays } => {
                verdict(arrays_fine(vrs, *arrays) && vrs.iter().all(|r| var_ok(*r, "Real")))
            }
            Call::SetInteger {
                vrs,
                values,
                arrays,
            } => verdict(
                arrays_fine(vrs, *arrays)
                    && vrs
                        .iter()
                        .zip(values)
                        .all(|(r, v)| var_ok(*r, "Integer") && settable(*r) && *v >= 0),
            ),
            Call::GetInteger { vrs, arrays } => {
                verdict(arrays_fine(vrs, *arrays) && vrs.iter().all(|r| var_ok(*r, "Integer")))
            }
            Call::SetBoolean { vrs } | Call::GetBoolean { vrs } => verdict(vrs.is_empty()),
            Call::SetString { vr, value } => {
                verdict(value.is_some() && var_ok(*vr, "String") && settable(*vr))
            }
            Call::GetString { vrs } => verdict(vrs.iter().all(|r| var_ok(*r, "String"))),
            Call::DoStep { offset, h } => {
                // The documented tolerance on the communication point: 1e-9 of max(1 s, |t|).
                let tolerance = 1e-9 * self.time.abs().max(1.0);
                if !(h.is_finite() && *h > 0.0) || offset.abs() > tolerance || offset.is_nan() {
                    Expect::Error
                } else {
                    Expect::Either
                }
            }
            Call::GetState { overwrite } => verdict(
                self.st != St::Error
                    && overwrite.is_none_or(|k| self.slot(k).is_none_or(|s| s.live)),
            ),
            Call::SetState { slot } | Call::StateSize { slot } => verdict(live_slot(*slot)),
            Call::FreeState { slot, null_pointer } => {
                verdict(!null_pointer && self.slot(*slot).is_none_or(|s| s.live))
            }
            Call::Serialize { slot, short } => verdict(live_slot(*slot) && *short == 0),
            Call::Deserialize { blob, damage } => {
                verdict(*blob < self.blobs.len() && *damage == Damage::None)
            }
            Call::Unsupported(_) => Expect::Error,
            Call::Status {
                f,
                kind,
                null_value,
            } => verdict(
                !null_value
                    && (*f == F::GetRealStatus && *kind == 2
                        || *f == F::GetBooleanStatus && *kind == 3),
            ),
            Call::Instantiate(_) | Call::Free | Call::NullInstance(_) => Expect::Either,
        }
    }

    /// The model's next state after a legal call.
    fn transition(&mut self, call: &Call, f: F, status: Status) -> Result<(), String> {
        if status == ERROR {
            let keeps = matches!(call, Call::Unsupported(_))
                || matches!(call, Call::Status { f, kind, .. }
                    if !(*f == F::GetRealStatus && *kind == 2 || *f == F::GetBooleanStatus && *kind == 3));
            if !keeps {
                self.st = St::Error;
            }
            return Ok(());
        }
        if status == DISCARD {
            self.st = St::StepFailed;
            return Ok(());
        }
        match call {
            Call::Enter => self.st = St::Initialization,
            Call::Exit => self.st = St::StepComplete,
            Call::Terminate => self.st = St::Terminated,
            Call::Reset => self.reset_model(),
            Call::Setup { start, .. } => self.time = *start,
            Call::DoStep { offset, h } => {
                let t = self.time + offset;
                self.time = t + h;
                let [x, y, vx, vy] = self.trajectory;
                self.trajectory = [x + vx * h, y + vy * h, vx, vy];
                self.counts.steps_ok += 1;
            }
            Call::SetReal { vrs, values, .. } => {
                for (r, v) in vrs.iter().zip(values) {
                    let name = self.variable(*r).map(|d| d.name.as_str()).unwrap_or("");
                    let k = ["body.x", "body.y", "body.vx", "body.vy"]
                        .iter()
                        .position(|n| *n == name);
                    if let Some(k) = k {
                        self.trajectory[k] = *v;
                    }
                }
            }
            Call::SetState { slot } => {
                let s = self.saved[*slot].clone();
                self.st = s.state;
                self.time = s.time;
                self.trajectory = s.trajectory;
            }
            _ => {}
        }
        let _ = f;
        Ok(())
    }

    /// After a successful step or initialization: every Real and Integer is readable and finite.
    fn check_outputs(&mut self, c: Component) -> Result<(), String> {
        let reals: Vec<u32> = self
            .variables
            .iter()
            .filter(|v| v.kind == "Real")
            .map(|v| v.vr)
            .collect();
        let mut values = vec![f64::NAN; reals.len()];
        // SAFETY: a live instance, `reals.len()` references and slots.
        let status = unsafe {
            (self.fmu.f.fmi2GetReal)(c, reals.as_ptr(), reals.len(), values.as_mut_ptr())
        };
        self.counts.calls += 1;
        self.count(status);
        if status != OK {
            return Err(format!(
                "reading the outputs after a step returned {status}"
            ));
        }
        for (r, v) in reals.iter().zip(&values) {
            if !v.is_finite() {
                return Err(format!(
                    "output {} = {v} after a successful step",
                    self.variables[*r as usize].name
                ));
            }
        }
        Ok(())
    }

    /// Makes the C call; returns its status and the Reals it read.
    fn invoke(&mut self, c: Component, call: &Call) -> (Status, Vec<f64>) {
        let fmu = self.fmu;
        let f = &fmu.f;
        let mut reals = Vec::new();
        // SAFETY: every pointer handed over is NULL where the call is meant to test that, or points to
        // as many valid elements as announced; a "negative" count is only ever paired with arrays the
        // FMU must refuse before reading (it is announced as usize::MAX).
        let status = unsafe {
            match call {
                Call::SetDebugLogging {
                    on,
                    categories,
                    null_array,
                } => {
                    let texts: Vec<CString> = categories
                        .iter()
                        .map(|t| CString::new(*t).unwrap())
                        .collect();
                    let pointers: Vec<*const c_char> = texts.iter().map(|t| t.as_ptr()).collect();
                    (f.fmi2SetDebugLogging)(
                        c,
                        c_int::from(*on),
                        pointers.len(),
                        if *null_array {
                            null()
                        } else {
                            pointers.as_ptr()
                        },
                    )
                }
                Call::Setup { start, stop } => (f.fmi2SetupExperiment)(
                    c,
                    0,
                    0.0,
                    *start,
                    c_int::from(stop.is_some()),
                    stop.unwrap_or(0.0),
                ),
                Call::Enter => (f.fmi2EnterInitializationMode)(c),
                Call::Exit => (f.fmi2ExitInitializationMode)(c),
                Call::Terminate => (f.fmi2Terminate)(c),
                Call::Reset => (f.fmi2Reset)(c),
                Call::SetReal {
                    vrs,
                    values,
                    arrays,
                } => {
                    let (r, v, n) = arrays_of(vrs, values, *arrays);
                    (f.fmi2SetReal)(c, r, n, v)
                }
                Call::SetInputs => {
                    let names = ["body.x", "body.y", "body.vx", "body.vy"];
                    let refs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
                    (f.fmi2SetReal)(c, refs.as_ptr(), 4, self.trajectory.as_ptr())
                }
                Call::GetReal { vrs, arrays } => {
                    reals = vec![f64::NAN; vrs.len()];
                    let (r, v, n) = arrays_of_mut(vrs, &mut reals, *arrays);
                    let s = (f.fmi2GetReal)(c, r, n, v);
                    if *arrays != Arrays::Fine {
                        reals.clear();
                    }
                    s
                }
                Call::SetInteger {
                    vrs,
                    values,
                    arrays,
                } => {
                    let (r, v, n) = arrays_of(vrs, values, *arrays);
                    (f.fmi2SetInteger)(c, r, n, v)
                }
                Call::GetInteger { vrs, arrays } => {
                    let mut out = vec![0 as c_int; vrs.len()];
                    let (r, v, n) = arrays_of_mut(vrs, &mut out, *arrays);
                    (f.fmi2GetInteger)(c, r, n, v)
                }
                Call::SetBoolean { vrs } => {
                    let values = vec![1 as c_int; vrs.len()];
                    (f.fmi2SetBoolean)(c, vrs.as_ptr(), vrs.len(), values.as_ptr())
                }
                Call::GetBoolean { vrs } => {
                    let mut values = vec![0 as c_int; vrs.len()];
                    (f.fmi2GetBoolean)(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
                }
                Call::SetString { vr, value } => {
                    let text = value.map(|v| CString::new(v).unwrap());
                    let pointer = text.as_ref().map_or(null(), |t| t.as_ptr());
                    (f.fmi2SetString)(c, vr, 1, &pointer)
                }
                Call::GetString { vrs } => {
                    let mut values = vec![null(); vrs.len()];
                    (f.fmi2GetString)(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
                }
                Call::DoStep { offset, h } => (f.fmi2DoStep)(c, self.time + offset, *h, 1),
                Call::GetState { .. }
                | Call::SetState { .. }
                | Call::FreeState { .. }
                | Call::StateSize { .. }
                | Call::Serialize { .. }
                | Call::Deserialize { .. } => self.invoke_state(c, call),
                Call::Unsupported(_) | Call::Status { .. } => {
                    self.invoke_other(c, call, &mut reals)
                }
                Call::Instantiate(_) | Call::Free | Call::NullInstance(_) => unreachable!(),
            }
        };
        (status, reals)
    }

    /// The calls on saved states, as [`Self::invoke`] makes them; records what they save.
    ///
    /// # Safety
    /// As for [`Self::invoke`]: `c` is a live instance and every pointer valid for what it announces.
    unsafe fn invoke_state(&mut self, c: Component, call: &Call) -> Status {
        let fmu = self.fmu;
        let f = &fmu.f;
        // SAFETY: see the function's contract.
        unsafe {
            match call {
                Call::GetState { overwrite } => {
                    let mut handle = overwrite
                        .and_then(|k| self.saved.get(k))
                        .map_or(null_mut(), |s| s.handle);
                    let s = (f.fmi2GetFMUstate)(c, &mut handle);
                    if s == OK {
                        let saved = Saved {
                            handle,
                            live: true,
                            state: self.st,
                            time: self.time,
                            trajectory: self.trajectory,
                        };
                        match overwrite.filter(|k| *k < self.saved.len()) {
                            Some(k) => self.saved[k] = saved,
                            None => self.saved.push(saved),
                        }
                    }
                    s
                }
                Call::SetState { slot } => {
                    let handle = self.slot(*slot).map_or(null_mut(), |s| s.handle);
                    (f.fmi2SetFMUstate)(c, handle)
                }
                Call::FreeState { slot, null_pointer } => {
                    let mut handle = self.slot(*slot).map_or(null_mut(), |s| s.handle);
                    let s = if *null_pointer {
                        (f.fmi2FreeFMUstate)(c, null_mut())
                    } else {
                        (f.fmi2FreeFMUstate)(c, &mut handle)
                    };
                    if s == OK && !null_pointer {
                        if let Some(saved) = self.saved.get_mut(*slot) {
                            saved.live = false;
                        }
                    }
                    s
                }
                Call::StateSize { slot } => {
                    let handle = self.slot(*slot).map_or(null_mut(), |s| s.handle);
                    let mut size = 0usize;
                    (f.fmi2SerializedFMUstateSize)(c, handle, &mut size)
                }
                Call::Serialize { slot, short } => {
                    let saved = self.slot(*slot).cloned();
                    let handle = saved.as_ref().map_or(null_mut(), |s| s.handle);
                    let mut size = 0usize;
                    let s = (f.fmi2SerializedFMUstateSize)(c, handle, &mut size);
                    if s != OK {
                        s
                    } else {
                        self.counts.calls += 1;
                        let mut bytes = vec![0u8; size.saturating_sub(*short)];
                        let s = (f.fmi2SerializeFMUstate)(
                            c,
                            handle,
                            bytes.as_mut_ptr() as *mut c_char,
                            bytes.len(),
                        );
                        if s == OK {
                            let saved = saved.expect("serialized a saved state");
                            self.blobs
                                .push((bytes, saved.state, saved.time, saved.trajectory));
                            if self.blobs.len() > 3 {
                                self.blobs.remove(0);
                            }
                        }
                        s
                    }
                }
                Call::Deserialize { blob, damage } => {
                    let source = self.blobs.get(*blob).cloned();
                    let mut bytes = source
                        .as_ref()
                        .map_or(b"not a state".to_vec(), |b| b.0.clone());
                    let mut size = bytes.len();
                    match *damage {
                        Damage::None => {}
                        Damage::Truncate(n) => {
                            size = n % bytes.len().max(1);
                            bytes.truncate(size);
                        }
                        Damage::Flip(k, mask) => {
                            let k = k % bytes.len();
                            bytes[k] ^= mask;
                        }
                        Damage::Garbage => bytes
                            .iter_mut()
                            .enumerate()
                            .for_each(|(k, b)| *b = (k * 31 % 251) as u8),
                        Damage::Empty => size = 0,
                        Damage::NegativeSize => size = usize::MAX,
                    }
                    let mut handle = null_mut();
                    let s = (f.fmi2DeSerializeFMUstate)(
                        c,
                        bytes.as_ptr() as *const c_char,
                        size,
                        &mut handle,
                    );
                    if s == OK {
                        let (_, state, time, trajectory) = source.expect("read an undamaged blob");
                        self.saved.push(Saved {
                            handle,
                            live: true,
                            state,
                            time,
                            trajectory,
                        });
                    }
                    s
                }
                _ => unreachable!("not a state call"),
            }
        }
    }

    /// The unsupported functions and the status queries; a Real status read goes to `reals`.
    ///
    /// # Safety
    /// As for [`Self::invoke`].
    unsafe fn invoke_other(&mut self, c: Component, call: &Call, reals: &mut Vec<f64>) -> Status {
        let fmu = self.fmu;
        let f = &fmu.f;
        // SAFETY: see the function's contract.
        unsafe {
            match call {
                Call::Unsupported(which) => match which {
                    // A derivative the FMU does not provide (with respect to a position): refused,
                    // the state kept; the provided ones are tested in tests/directional_derivative.rs.
                    F::DirectionalDerivative => {
                        let (unknown, known, dv) = (vr("force.y"), vr("body.y"), 1.0);
                        let mut out = 0.0;
                        (f.fmi2GetDirectionalDerivative)(c, &unknown, 1, &known, 1, &dv, &mut out)
                    }
                    F::SetInputDerivatives => {
                        (f.fmi2SetRealInputDerivatives)(c, null(), 0, null(), null())
                    }
                    F::GetOutputDerivatives => {
                        (f.fmi2GetRealOutputDerivatives)(c, null(), 0, null(), null_mut())
                    }
                    _ => (f.fmi2CancelStep)(c),
                },
                Call::Status {
                    f: which,
                    kind,
                    null_value,
                } => {
                    let mut real = f64::NAN;
                    let mut int: c_int = 0;
                    let mut string = null();
                    let s = match (which, null_value) {
                        (F::GetStatus, false) => (f.fmi2GetStatus)(c, *kind, &mut int),
                        (F::GetRealStatus, false) => (f.fmi2GetRealStatus)(c, *kind, &mut real),
                        (F::GetIntegerStatus, false) => {
                            (f.fmi2GetIntegerStatus)(c, *kind, &mut int)
                        }
                        (F::GetBooleanStatus, false) => {
                            (f.fmi2GetBooleanStatus)(c, *kind, &mut int)
                        }
                        (F::GetStringStatus, false) => {
                            (f.fmi2GetStringStatus)(c, *kind, &mut string)
                        }
                        (F::GetStatus, true) => (f.fmi2GetStatus)(c, *kind, null_mut()),
                        (F::GetRealStatus, true) => (f.fmi2GetRealStatus)(c, *kind, null_mut()),
                        (F::GetIntegerStatus, true) => {
                            (f.fmi2GetIntegerStatus)(c, *kind, null_mut())
                        }
                        (F::GetBooleanStatus, true) => {
                            (f.fmi2GetBooleanStatus)(c, *kind, null_mut())
                        }
                        _ => (f.fmi2GetStringStatus)(c, *kind, null_mut()),
                    };
                    if s == OK && *which == F::GetRealStatus {
                        reals.push(real);
                        if real != self.time {
                            // The FMU's clock and the model's disagree: make the check fail.
                            reals.push(f64::NAN);
                        }
                    }
                    s
                }
                _ => unreachable!("not an unsupported function or a status query"),
            }
        }
    }

    /// Frees what is left at the end of a sequence.
    fn finish(&mut self) {
        self.execute(&Call::Free).expect("freeing never fails");
        self.counts.sequences += 1;
    }
}

impl Drop for Runner<'_> {
    fn drop(&mut self) {
        if let Some(live) = self.live.take() {
            // SAFETY: a live instance, freed once.
            unsafe { (self.fmu.f.fmi2FreeInstance)(live.c) };
        }
    }
}

/// The pointers and count for an array call.
fn arrays_of<T>(vrs: &[u32], values: &[T], arrays: Arrays) -> (*const u32, *const T, usize) {
    if vrs.is_empty() && arrays != Arrays::Fine {
        // No element to point to: both NULL, one value announced.
        return (null(), null(), 1);
    }
    match arrays {
        Arrays::Fine => (vrs.as_ptr(), values.as_ptr(), vrs.len()),
        Arrays::NullReferences => (null(), values.as_ptr(), vrs.len().max(1)),
        Arrays::NullValues => (vrs.as_ptr(), null(), vrs.len().max(1)),
        Arrays::NegativeCount => (vrs.as_ptr(), values.as_ptr(), usize::MAX),
    }
}

/// The same for an output array.
fn arrays_of_mut<T>(vrs: &[u32], values: &mut [T], arrays: Arrays) -> (*const u32, *mut T, usize) {
    if vrs.is_empty() && arrays != Arrays::Fine {
        return (null(), null_mut(), 1);
    }
    match arrays {
        Arrays::Fine => (vrs.as_ptr(), values.as_mut_ptr(), vrs.len()),
        Arrays::NullReferences => (null(), values.as_mut_ptr(), vrs.len().max(1)),
        Arrays::NullValues => (vrs.as_ptr(), null_mut(), vrs.len().max(1)),
        Arrays::NegativeCount => (vrs.as_ptr(), values.as_mut_ptr(), usize::MAX),
    }
}

/// `f` with a NULL instance (and NULL or harmless other arguments).
fn call_with_null_instance(fmu: &Fmu, f: F) -> Status {
    let fs = &fmu.f;
    let c = null_mut();
    let mut real = 0.0;
    let mut int: c_int = 0;
    let mut state = null_mut();
    let mut size = 0usize;
    // SAFETY: the FMU must refuse a NULL instance before it reads any other argument.
    unsafe {
        match f {
            F::SetDebugLogging => (fs.fmi2SetDebugLogging)(c, 1, 0, null()),
            F::Setup => (fs.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0),
            F::Enter => (fs.fmi2EnterInitializationMode)(c),
            F::Exit => (fs.fmi2ExitInitializationMode)(c),
            F::Terminate => (fs.fmi2Terminate)(c),
            F::Reset => (fs.fmi2Reset)(c),
            F::GetReal => (fs.fmi2GetReal)(c, &0, 1, &mut real),
            F::SetReal => (fs.fmi2SetReal)(c, &0, 1, &real),
            F::GetInteger | F::GetBoolean => (fs.fmi2GetInteger)(c, &0, 1, &mut int),
            F::SetInteger | F::SetBoolean => (fs.fmi2SetInteger)(c, &0, 1, &int),
            F::GetString | F::SetString => (fs.fmi2SetString)(c, &0, 0, null()),
            F::GetState => (fs.fmi2GetFMUstate)(c, &mut state),
            F::SetState => (fs.fmi2SetFMUstate)(c, state),
            F::FreeState => (fs.fmi2FreeFMUstate)(c, &mut state),
            F::StateSize => (fs.fmi2SerializedFMUstateSize)(c, state, &mut size),
            F::Serialize => (fs.fmi2SerializeFMUstate)(c, state, null_mut(), 0),
            F::Deserialize => (fs.fmi2DeSerializeFMUstate)(c, null(), 0, &mut state),
            F::DoStep => (fs.fmi2DoStep)(c, 0.0, 1e-3, 1),
            F::CancelStep => (fs.fmi2CancelStep)(c),
            F::GetRealStatus => (fs.fmi2GetRealStatus)(c, 2, &mut real),
            _ => (fs.fmi2GetStatus)(c, 0, &mut int),
        }
    }
}

// ----- the campaign ------------------------------------------------------------------------------------

/// Runs `calls` from a fresh runner; the index of the failing call and why.
fn replay(fmu: &Fmu, uri: &str, calls: &[Call]) -> Result<Counts, (usize, String)> {
    let mut runner = Runner::new(fmu, uri);
    for (k, call) in calls.iter().enumerate() {
        runner.execute(call).map_err(|e| (k, e))?;
    }
    runner.finish();
    Ok(runner.counts)
}

/// Drops calls while the sequence still fails (greedy, one call at a time, then pairs of halves).
fn shrink(fmu: &Fmu, uri: &str, mut calls: Vec<Call>) -> Vec<Call> {
    let mut k = 0;
    while k < calls.len() {
        let mut shorter = calls.clone();
        shorter.remove(k);
        if replay(fmu, uri, &shorter).is_err() {
            calls = shorter;
        } else {
            k += 1;
        }
    }
    calls
}

/// One random sequence from `seed`; on failure the calls made up to the failing one.
fn random_sequence(
    fmu: &Fmu,
    uri: &str,
    seed: u64,
    counts: &mut Counts,
) -> Result<(), (Vec<Call>, String)> {
    let mut rng = Rng(seed);
    let mut runner = Runner::new(fmu, uri);
    let length = 10 + rng.below(50);
    let mut made = Vec::with_capacity(length);
    let trace = std::env::var_os("PLUNGE_ROBUSTNESS_TRACE").is_some();
    for _ in 0..length {
        let call = runner.next_call(&mut rng);
        if trace {
            eprintln!(
                "trace seed {seed} state {:?} time {}: {call:?}",
                runner.st, runner.time
            );
        }
        made.push(call.clone());
        if let Err(why) = runner.execute(&call) {
            return Err((made, why));
        }
    }
    runner.finish();
    let c = runner.counts;
    counts.sequences += c.sequences;
    counts.calls += c.calls;
    counts.ok += c.ok;
    counts.warning += c.warning;
    counts.discard += c.discard;
    counts.error += c.error;
    counts.illegal += c.illegal;
    counts.steps_ok += c.steps_ok;
    Ok(())
}

fn env_number(name: &str) -> Option<u64> {
    std::env::var(name).ok().and_then(|v| v.parse().ok())
}

#[test]
fn random_call_sequences_keep_to_the_state_machine_and_never_give_nan() {
    let full = std::env::var_os("PLUNGE_ROBUSTNESS_FULL").is_some_and(|v| v == "1");
    let sequences =
        env_number("PLUNGE_ROBUSTNESS_SEQUENCES").unwrap_or(if full { 10_000 } else { 300 });
    let seed = env_number("PLUNGE_ROBUSTNESS_SEED").unwrap_or(17);
    let fmu = Fmu::load();
    let (_dir, uri) = resources_with_scene("random sequences", COARSE_SCENE);
    let mut counts = Counts::default();
    let mut failures = Vec::new();
    for k in 0..sequences {
        let sequence_seed = seed.wrapping_mul(1_000_003).wrapping_add(k);
        if let Err((calls, why)) = random_sequence(&fmu, &uri, sequence_seed, &mut counts) {
            let shrunk = shrink(&fmu, &uri, calls);
            let again = replay(&fmu, &uri, &shrunk).err();
            failures.push(format!(
                "sequence {k} (seed {sequence_seed}): {why}\nshrunk to {} calls: {shrunk:#?}\nwhich fails with {again:?}",
                shrunk.len()
            ));
            if failures.len() >= 3 {
                break;
            }
        }
    }
    println!(
        "random FMI call sequences: {} sequences, {} calls ({} fmi2OK, {} fmi2Warning, {} fmi2Discard, \
         {} fmi2Error of which {} illegal call sequences), {} successful steps, seed {seed}, {} failing",
        counts.sequences,
        counts.calls,
        counts.ok,
        counts.warning,
        counts.discard,
        counts.error,
        counts.illegal,
        counts.steps_ok,
        failures.len()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

// ----- regressions: the failures the campaign found, shrunk ------------------------------------------

/// An instance of the coarse scene, initialized (cylinder 5 mm above the water, moving down at 1 m/s).
fn coarse<'a>(fmu: &'a Fmu, name: &str) -> Instance<'a> {
    let (_dir, uri) = resources_with_scene(name, COARSE_SCENE);
    let inst = fmu.instantiate(name, None, &uri);
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.enter(), OK);
    assert_eq!(inst.exit(), OK, "{:#?}", inst.log.take());
    inst.log.take();
    inst
}

/// An instance of the coarse scene with these parameters set, initialized with the cylinder at rest
/// 0.1 m deep (a body that never reaches the floor, so nothing but the step's end stops the solver).
fn coarse_at_rest<'a>(fmu: &'a Fmu, name: &str, parameters: &[(&str, f64)]) -> Instance<'a> {
    let (_dir, uri) = resources_with_scene(name, COARSE_SCENE);
    let inst = fmu.instantiate(name, None, &uri);
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.enter(), OK);
    for (p, v) in parameters {
        assert_eq!(inst.set_real(p, *v), OK);
    }
    inst.set_inputs(0.5, 0.2, 0.0, 0.0);
    assert_eq!(inst.exit(), OK, "{:#?}", inst.log.take());
    inst.log.take();
    inst
}

#[test]
fn a_step_of_1e300_s_is_refused_instead_of_running_for_ever() {
    let fmu = Fmu::load();
    let inst = coarse_at_rest(&fmu, "huge step", &[]);
    let (_, saved) = inst.get_state();
    for h in [1e300, 1e9] {
        assert_eq!(inst.do_step(0.0, h), ERROR, "h = {h}");
        assert!(inst.log.has("sub-steps"));
        assert_eq!(inst.set_state(saved), OK);
    }
}

#[test]
fn a_stable_step_of_1e_300_s_is_refused_with_the_reason() {
    let fmu = Fmu::load();
    for (name, value) in [("numerics.dt_max", 1e-300), ("fluid.gravity", 1e300)] {
        let inst = coarse_at_rest(&fmu, name, &[(name, value)]);
        assert_eq!(inst.do_step(0.0, 1e-3), ERROR, "{name} = {value}");
        assert!(inst.log.has("sub-steps"));
    }
}

#[test]
fn a_scene_parameter_naming_a_device_or_a_folder_is_refused_instead_of_read_for_ever() {
    let fmu = Fmu::load();
    let (_dir, uri) = resources_with_scene("device", COARSE_SCENE);
    for path in ["/dev/zero", "/tmp"] {
        let inst = fmu.instantiate("device", None, &uri);
        assert_eq!(inst.set_string("scene", path), OK);
        assert_eq!(inst.setup(0.0), OK);
        assert_eq!(inst.enter(), OK);
        assert_eq!(inst.exit(), ERROR);
        assert!(inst.log.has("not a regular file"), "{path}");
    }
}

#[test]
fn a_negative_count_cast_to_size_t_is_refused_before_any_array_is_read() {
    let fmu = Fmu::load();
    let inst = coarse(&fmu, "negative count");
    let r = vr("force.y");
    let mut v = 0.0;
    // SAFETY: one valid element behind each pointer; the FMU must refuse the count before reading.
    unsafe {
        let (_, saved) = inst.get_state();
        let bytes = inst.serialize(saved);
        assert_eq!((fmu.f.fmi2GetReal)(inst.c, &r, usize::MAX, &mut v), ERROR);
        assert!(inst.log.has("more than any array can hold"));
        assert_eq!(inst.set_state(saved), OK);
        let mut s = null_mut();
        assert_eq!(
            (fmu.f.fmi2DeSerializeFMUstate)(
                inst.c,
                bytes.as_ptr() as *const c_char,
                usize::MAX,
                &mut s
            ),
            ERROR
        );
        assert!(inst.log.has("more than any array can hold"));
        // A buffer that is large enough with a size announced larger still: only the state is written.
        let mut buffer = vec![0u8; bytes.len()];
        assert_eq!(inst.set_state(saved), OK);
        assert_eq!(
            (fmu.f.fmi2SerializeFMUstate)(
                inst.c,
                saved,
                buffer.as_mut_ptr() as *mut c_char,
                usize::MAX
            ),
            OK
        );
        assert_eq!(buffer, bytes);
    }
}

#[test]
fn errors_are_logged_even_with_every_log_category_switched_off() {
    let fmu = Fmu::load();
    let inst = coarse(&fmu, "logging off");
    // SAFETY: live instance, no categories = all of them.
    assert_eq!(
        unsafe { (fmu.f.fmi2SetDebugLogging)(inst.c, 0, 0, null()) },
        OK
    );
    assert_eq!(inst.do_step(0.0, -1.0), ERROR);
    assert!(inst.log.has("step size must be positive"));
}

#[test]
fn a_body_input_far_above_the_basin_is_refused_instead_of_aborting_the_process() {
    let fmu = Fmu::load();
    let inst = coarse(&fmu, "far above");
    let (_, saved) = inst.get_state();
    inst.set_inputs(0.5, 1e9, 0.0, 0.0);
    assert_eq!(inst.do_step(0.0, 1e-3), ERROR);
    assert!(inst.log.has("cell grid"));
    assert_eq!(inst.set_state(saved), OK);
    inst.set_inputs(0.5, 0.37, 0.0, 0.0);
    assert_eq!(inst.set_real("body.ay", 1e300), OK);
    assert_eq!(inst.do_step(0.0, 1e-3), ERROR);
    assert!(inst.log.has("cell grid"));
    assert_eq!(inst.set_state(saved), OK);
    // A scene that puts the cylinder there is refused when initialization ends.
    let (_dir, uri) = resources_with_scene("far above scene", COARSE_SCENE);
    let other = fmu.instantiate("far above scene", None, &uri);
    assert_eq!(other.setup(0.0), OK);
    assert_eq!(other.enter(), OK);
    assert_eq!(other.set_real("body.y", 1e9), OK);
    assert_eq!(other.exit(), ERROR);
    assert!(other.log.has("body.center"));
}
