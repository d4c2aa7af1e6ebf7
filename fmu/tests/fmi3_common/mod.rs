//! Loads libplunge.so with libloading and drives its FMI 3.0 functions through the C ABI, as an FMI 3
//! importer would (the signatures of fmi3FunctionTypes.h).
#![allow(dead_code, non_camel_case_types, non_snake_case)]

use std::cell::RefCell;
use std::ffi::{c_char, c_void, CStr, CString};
use std::path::PathBuf;

pub type Inst = *mut c_void;
pub type Status = i32;
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const ERROR: Status = 3;

type LogMessage = unsafe extern "C" fn(*mut c_void, Status, *const c_char, *const c_char);
pub type IntermediateUpdate =
    unsafe extern "C" fn(*mut c_void, f64, bool, bool, bool, bool, *mut bool, *mut f64);
type Vrs = *const u32;

macro_rules! functions {
    ($($name:ident : $ty:ty;)*) => {
        /// The FMI 3 functions the tests call, resolved at load.
        pub struct Functions3 { $(pub $name: $ty,)* }
        impl Functions3 {
            fn resolve(lib: &libloading::Library) -> Functions3 {
                // SAFETY: each symbol is declared with the signature of fmi3FunctionTypes.h (include/plunge.h
                // is compiled against it), under which the library exports it.
                unsafe { Functions3 { $($name: *lib.get::<$ty>(concat!(stringify!($name), "\0").as_bytes())
                    .unwrap_or_else(|e| panic!("{}: {e}", stringify!($name))),)* } }
            }
        }
    };
}

functions! {
    fmi3GetVersion: unsafe extern "C" fn() -> *const c_char;
    fmi3InstantiateCoSimulation: unsafe extern "C" fn(*const c_char, *const c_char, *const c_char, bool, bool, bool, bool, Vrs, usize, *mut c_void, Option<LogMessage>, Option<IntermediateUpdate>) -> Inst;
    fmi3InstantiateModelExchange: unsafe extern "C" fn(*const c_char, *const c_char, *const c_char, bool, bool, *mut c_void, Option<LogMessage>) -> Inst;
    fmi3FreeInstance: unsafe extern "C" fn(Inst);
    fmi3EnterInitializationMode: unsafe extern "C" fn(Inst, bool, f64, f64, bool, f64) -> Status;
    fmi3ExitInitializationMode: unsafe extern "C" fn(Inst) -> Status;
    fmi3EnterEventMode: unsafe extern "C" fn(Inst) -> Status;
    fmi3EnterConfigurationMode: unsafe extern "C" fn(Inst) -> Status;
    fmi3Terminate: unsafe extern "C" fn(Inst) -> Status;
    fmi3Reset: unsafe extern "C" fn(Inst) -> Status;
    fmi3GetFloat64: unsafe extern "C" fn(Inst, Vrs, usize, *mut f64, usize) -> Status;
    fmi3SetFloat64: unsafe extern "C" fn(Inst, Vrs, usize, *const f64, usize) -> Status;
    fmi3GetInt32: unsafe extern "C" fn(Inst, Vrs, usize, *mut i32, usize) -> Status;
    fmi3SetInt32: unsafe extern "C" fn(Inst, Vrs, usize, *const i32, usize) -> Status;
    fmi3GetBoolean: unsafe extern "C" fn(Inst, Vrs, usize, *mut bool, usize) -> Status;
    fmi3GetUInt8: unsafe extern "C" fn(Inst, Vrs, usize, *mut u8, usize) -> Status;
    fmi3GetClock: unsafe extern "C" fn(Inst, Vrs, usize, *mut bool) -> Status;
    fmi3GetNumberOfVariableDependencies: unsafe extern "C" fn(Inst, u32, *mut usize) -> Status;
    fmi3GetVariableDependencies: unsafe extern "C" fn(Inst, u32, *mut usize, *mut u32, *mut usize, *mut i32, usize) -> Status;
    fmi3GetFMUState: unsafe extern "C" fn(Inst, *mut *mut c_void) -> Status;
    fmi3SetFMUState: unsafe extern "C" fn(Inst, *mut c_void) -> Status;
    fmi3FreeFMUState: unsafe extern "C" fn(Inst, *mut *mut c_void) -> Status;
    fmi3GetDirectionalDerivative: unsafe extern "C" fn(Inst, Vrs, usize, Vrs, usize, *const f64, usize, *mut f64, usize) -> Status;
    fmi3GetAdjointDerivative: unsafe extern "C" fn(Inst, Vrs, usize, Vrs, usize, *const f64, usize, *mut f64, usize) -> Status;
    fmi3DoStep: unsafe extern "C" fn(Inst, f64, f64, bool, *mut bool, *mut bool, *mut bool, *mut f64) -> Status;
}

/// What the FMU logged and, for the intermediate-update tests, what the callback saw.
#[derive(Default)]
pub struct Environment {
    pub messages: RefCell<Vec<(Status, String, String)>>,
    /// Set after instantiation, so that the callback can read outputs.
    pub instance: RefCell<Option<(Inst, *const Functions3)>>,
    /// (time, force.y read inside the callback, the status of that read, the status of a DoStep tried
    /// inside it).
    pub updates: RefCell<Vec<(f64, f64, Status, Status)>>,
    /// The callback asks for an early return at this update (0-based), if set.
    pub request_early_return_at: Option<usize>,
}

impl Environment {
    /// Whether a message since the last call contains `text` (and forgets them).
    pub fn has(&self, text: &str) -> bool {
        let messages = std::mem::take(&mut *self.messages.borrow_mut());
        let found = messages.iter().any(|m| m.2.contains(text));
        if !found {
            eprintln!("no message containing {text:?} among {messages:#?}");
        }
        found
    }
}

pub unsafe extern "C" fn record(
    env: *mut c_void,
    status: Status,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the environment is a live `Environment`; the FMU passes NUL-terminated strings.
    unsafe {
        let env = &*(env as *const Environment);
        env.messages.borrow_mut().push((
            status,
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(message).to_string_lossy().into_owned(),
        ));
    }
}

/// Records each update, reads force.y through fmi3GetFloat64 and tries an (illegal) fmi3DoStep.
pub unsafe extern "C" fn on_update(
    env: *mut c_void,
    time: f64,
    _set_requested: bool,
    get_allowed: bool,
    _step_finished: bool,
    can_return_early: bool,
    early_return_requested: *mut bool,
    early_return_time: *mut f64,
) {
    assert!(get_allowed);
    // SAFETY: the environment is a live `Environment` whose instance was set after instantiation; the
    // out-pointers are the FMU's.
    unsafe {
        record_update(
            env,
            time,
            "force.y",
            can_return_early,
            early_return_requested,
            early_return_time,
        )
    }
}

/// [`on_update`] reading `force.pressure.y` instead of `force.y`.
pub unsafe extern "C" fn on_update_pressure(
    env: *mut c_void,
    time: f64,
    _set_requested: bool,
    _get_allowed: bool,
    _step_finished: bool,
    can_return_early: bool,
    early_return_requested: *mut bool,
    early_return_time: *mut f64,
) {
    // SAFETY: as `on_update`.
    unsafe {
        record_update(
            env,
            time,
            "force.pressure.y",
            can_return_early,
            early_return_requested,
            early_return_time,
        )
    }
}

/// # Safety
/// `env` is a live `Environment` with its instance set; the out-pointers are writable.
unsafe fn record_update(
    env: *mut c_void,
    time: f64,
    output: &str,
    can_return_early: bool,
    early_return_requested: *mut bool,
    early_return_time: *mut f64,
) {
    // SAFETY: by this function's contract.
    unsafe {
        let env = &*(env as *const Environment);
        let (inst, f) = env.instance.borrow().expect("set after instantiation");
        let f = &*f;
        let vr = vr(output);
        let mut value = f64::NAN;
        let got = (f.fmi3GetFloat64)(inst, &vr, 1, &mut value, 1);
        let time_vr = self::vr("time");
        let mut now = f64::NAN;
        assert_eq!((f.fmi3GetFloat64)(inst, &time_vr, 1, &mut now, 1), OK);
        assert_eq!(
            now, time,
            "`time` inside an intermediate update is the sub-step's"
        );
        let (mut a, mut b, mut c, mut d) = (false, false, false, 0.0);
        let stepped = (f.fmi3DoStep)(inst, time, 1e-3, true, &mut a, &mut b, &mut c, &mut d);
        let k = env.updates.borrow().len();
        env.updates.borrow_mut().push((time, value, got, stepped));
        if env.request_early_return_at == Some(k) && can_return_early {
            *early_return_requested = true;
            *early_return_time = time;
        }
    }
}

pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

pub fn model_description3() -> String {
    std::fs::read_to_string(workspace_root().join("modelDescription/fmi3/modelDescription.xml"))
        .unwrap()
}

pub fn token() -> String {
    let xml = model_description3();
    let start = xml.find("instantiationToken=\"").unwrap() + 20;
    xml[start..start + 38].to_string()
}

/// A value reference from the FMI 3 modelDescription.xml.
pub fn vr(name: &str) -> u32 {
    let xml = model_description3();
    let needle = format!("name=\"{name}\" valueReference=\"");
    let start = xml.find(&needle).unwrap_or_else(|| panic!("{name}")) + needle.len();
    let end = start + xml[start..].find('"').unwrap();
    xml[start..end].parse().unwrap()
}

pub struct Fmu3 {
    pub f: Functions3,
    _lib: libloading::Library,
}

/// An instance with its environment (boxed: the FMU keeps its address).
pub struct Instance3<'a> {
    pub fmu: &'a Fmu3,
    pub inst: Inst,
    pub env: Box<Environment>,
    _resources: PathBuf,
}

impl Fmu3 {
    pub fn load() -> Fmu3 {
        let path = std::env::var_os("PLUNGE_FMU_LIBRARY")
            .map(PathBuf::from)
            .unwrap_or_else(|| {
                let exe = std::env::current_exe().unwrap();
                exe.parent().unwrap().parent().unwrap().join("libplunge.so")
            });
        // SAFETY: loading the FMU runs no initializers with preconditions.
        let lib = unsafe { libloading::Library::new(&path) }.unwrap();
        Fmu3 {
            f: Functions3::resolve(&lib),
            _lib: lib,
        }
    }

    /// Instantiates with a recording logger (None if refused; the environment is returned either way).
    pub fn instantiate(
        &self,
        token_override: Option<&str>,
        scene: &str,
        early_return: bool,
        env: Environment,
        intermediate_update: Option<IntermediateUpdate>,
    ) -> Result<Instance3<'_>, Box<Environment>> {
        static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let dir = std::env::temp_dir()
            .join(format!("plunge fmi3 test {} {call}", std::process::id()))
            .join("resources");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("default_scene.toml"), scene).unwrap();
        let env = Box::new(env);
        let name = CString::new("fmi3 test").unwrap();
        let token = CString::new(token_override.map(str::to_string).unwrap_or_else(token)).unwrap();
        let path = CString::new(format!("{}/", dir.display())).unwrap();
        // SAFETY: valid C strings; the environment outlives the instance (dropped after it is freed).
        let inst = unsafe {
            (self.f.fmi3InstantiateCoSimulation)(
                name.as_ptr(),
                token.as_ptr(),
                path.as_ptr(),
                false,
                false,
                false,
                early_return,
                std::ptr::null(),
                0,
                &*env as *const Environment as *mut c_void,
                Some(record),
                intermediate_update,
            )
        };
        if inst.is_null() {
            return Err(env);
        }
        *env.instance.borrow_mut() = Some((inst, &self.f as *const Functions3));
        Ok(Instance3 {
            fmu: self,
            inst,
            env,
            _resources: dir,
        })
    }
}

/// What fmi3DoStep wrote.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    pub status: Status,
    pub early_return: bool,
    pub last_successful_time: f64,
}

impl Instance3<'_> {
    pub fn set(&self, name: &str, value: f64) -> Status {
        let vr = vr(name);
        // SAFETY: live instance, one value.
        unsafe { (self.fmu.f.fmi3SetFloat64)(self.inst, &vr, 1, &value, 1) }
    }
    pub fn get(&self, name: &str) -> f64 {
        let vr = vr(name);
        let mut v = f64::NAN;
        // SAFETY: live instance, one value.
        let s = unsafe { (self.fmu.f.fmi3GetFloat64)(self.inst, &vr, 1, &mut v, 1) };
        assert_eq!(s, OK, "{name}");
        v
    }
    pub fn get_int(&self, name: &str) -> i32 {
        let vr = vr(name);
        let mut v = -1;
        // SAFETY: live instance, one value.
        let s = unsafe { (self.fmu.f.fmi3GetInt32)(self.inst, &vr, 1, &mut v, 1) };
        assert_eq!(s, OK, "{name}");
        v
    }
    pub fn enter(&self) -> Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.f.fmi3EnterInitializationMode)(self.inst, false, 0.0, 0.0, false, 0.0) }
    }
    pub fn exit(&self) -> Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.f.fmi3ExitInitializationMode)(self.inst) }
    }
    pub fn do_step(&self, t: f64, h: f64) -> Step {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        // SAFETY: live instance, writable out-values.
        let status = unsafe {
            (self.fmu.f.fmi3DoStep)(
                self.inst,
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        if status == OK || status == WARNING {
            assert!(!event && !terminate);
        }
        Step {
            status,
            early_return: early,
            last_successful_time: last,
        }
    }
    /// Sets the body's inputs.
    pub fn set_inputs(&self, y: f64, vy: f64) {
        for (name, v) in [
            ("body.x", 0.5),
            ("body.y", y),
            ("body.vx", 0.0),
            ("body.vy", vy),
        ] {
            assert_eq!(self.set(name, v), OK, "{name}");
        }
    }
}

impl Drop for Instance3<'_> {
    fn drop(&mut self) {
        // SAFETY: live instance, freed once.
        unsafe { (self.fmu.f.fmi3FreeInstance)(self.inst) };
    }
}
