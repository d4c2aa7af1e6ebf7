//! Loads libplunge.so with libloading and drives it through its C ABI, as an importer would.
//!
//! The library is target/<profile>/libplunge.so next to the test binary's deps folder, or the file named
//! by PLUNGE_FMU_LIBRARY. A resources folder with the default scene is written to a temporary folder.
#![allow(dead_code, non_camel_case_types, non_snake_case)]

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

pub type Component = *mut c_void;
pub type Status = c_int;
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;

type Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, ...);
/// The logger as it is implemented here: not variadic (stable Rust cannot define a variadic function).
type FixedLogger = unsafe extern "C" fn(
    *mut c_void,
    *const c_char,
    Status,
    *const c_char,
    *const c_char,
    *const c_char,
);

#[repr(C)]
pub struct CallbackFunctions {
    pub logger: Option<Logger>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    pub component_environment: *mut c_void,
}

/// One logged message.
#[derive(Clone, Debug)]
pub struct Message {
    pub status: Status,
    pub category: String,
    pub text: String,
}

/// Where the logger of an instance writes (its address is the component environment).
#[derive(Default)]
pub struct Log {
    pub messages: Mutex<Vec<Message>>,
}

impl Log {
    pub fn take(&self) -> Vec<Message> {
        std::mem::take(&mut *self.messages.lock().unwrap())
    }
    /// Whether some message since the last `take` contains `text` (and clears them).
    pub fn has(&self, text: &str) -> bool {
        let messages = self.take();
        let found = messages.iter().any(|m| m.text.contains(text));
        if !found {
            eprintln!("no message containing {text:?} among {messages:#?}");
        }
        found
    }
}

unsafe extern "C" fn record_message(
    environment: *mut c_void,
    _instance_name: *const c_char,
    status: Status,
    category: *const c_char,
    format: *const c_char,
    argument: *const c_char,
) {
    // SAFETY: the environment is the address of a `Log` that outlives the instance; the FMU always
    // calls with the format "%s" and one string argument, all NUL-terminated.
    unsafe {
        assert_eq!(
            CStr::from_ptr(format).to_str().unwrap(),
            "%s",
            "the FMU must log with the format %s"
        );
        let log = &*(environment as *const Log);
        log.messages.lock().unwrap().push(Message {
            status,
            category: CStr::from_ptr(category).to_string_lossy().into_owned(),
            text: CStr::from_ptr(argument).to_string_lossy().into_owned(),
        });
    }
}

/// Callbacks whose logger records into `log` (which must outlive the instance they are given to).
pub fn callbacks_recording_into(log: &Log) -> CallbackFunctions {
    CallbackFunctions {
        // SAFETY: see `record_message`; on x86-64 System V a variadic call with pointer arguments passes
        // them exactly as a call of this fixed-arity function does.
        logger: Some(unsafe {
            std::mem::transmute::<FixedLogger, Logger>(record_message as FixedLogger)
        }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: log as *const Log as *mut c_void,
    }
}

macro_rules! functions {
    ($($name:ident : $ty:ty;)*) => {
        /// Every exported function, resolved at load (as fmpy does: a missing one fails the load).
        pub struct Functions { $(pub $name: $ty,)* }
        impl Functions {
            fn resolve(lib: &libloading::Library) -> Result<Functions, libloading::Error> {
                // SAFETY: each symbol is declared with the signature of the FMI 2.0 standard, which the
                // library exports under that name (checked by the C example against fmi2Functions.h).
                unsafe { Ok(Functions { $($name: *lib.get::<$ty>(concat!(stringify!($name), "\0").as_bytes())?,)* }) }
            }
        }
    };
}

type VrPtr = *const c_uint;
functions! {
    fmi2GetTypesPlatform: unsafe extern "C" fn() -> *const c_char;
    fmi2GetVersion: unsafe extern "C" fn() -> *const c_char;
    fmi2SetDebugLogging: unsafe extern "C" fn(Component, c_int, usize, *const *const c_char) -> Status;
    fmi2Instantiate: unsafe extern "C" fn(*const c_char, c_int, *const c_char, *const c_char, *const CallbackFunctions, c_int, c_int) -> Component;
    fmi2FreeInstance: unsafe extern "C" fn(Component);
    fmi2SetupExperiment: unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> Status;
    fmi2EnterInitializationMode: unsafe extern "C" fn(Component) -> Status;
    fmi2ExitInitializationMode: unsafe extern "C" fn(Component) -> Status;
    fmi2Terminate: unsafe extern "C" fn(Component) -> Status;
    fmi2Reset: unsafe extern "C" fn(Component) -> Status;
    fmi2GetReal: unsafe extern "C" fn(Component, VrPtr, usize, *mut f64) -> Status;
    fmi2GetInteger: unsafe extern "C" fn(Component, VrPtr, usize, *mut c_int) -> Status;
    fmi2GetBoolean: unsafe extern "C" fn(Component, VrPtr, usize, *mut c_int) -> Status;
    fmi2GetString: unsafe extern "C" fn(Component, VrPtr, usize, *mut *const c_char) -> Status;
    fmi2SetReal: unsafe extern "C" fn(Component, VrPtr, usize, *const f64) -> Status;
    fmi2SetInteger: unsafe extern "C" fn(Component, VrPtr, usize, *const c_int) -> Status;
    fmi2SetBoolean: unsafe extern "C" fn(Component, VrPtr, usize, *const c_int) -> Status;
    fmi2SetString: unsafe extern "C" fn(Component, VrPtr, usize, *const *const c_char) -> Status;
    fmi2GetFMUstate: unsafe extern "C" fn(Component, *mut *mut c_void) -> Status;
    fmi2SetFMUstate: unsafe extern "C" fn(Component, *mut c_void) -> Status;
    fmi2FreeFMUstate: unsafe extern "C" fn(Component, *mut *mut c_void) -> Status;
    fmi2SerializedFMUstateSize: unsafe extern "C" fn(Component, *mut c_void, *mut usize) -> Status;
    fmi2SerializeFMUstate: unsafe extern "C" fn(Component, *mut c_void, *mut c_char, usize) -> Status;
    fmi2DeSerializeFMUstate: unsafe extern "C" fn(Component, *const c_char, usize, *mut *mut c_void) -> Status;
    fmi2GetDirectionalDerivative: unsafe extern "C" fn(Component, VrPtr, usize, VrPtr, usize, *const f64, *mut f64) -> Status;
    fmi2SetRealInputDerivatives: unsafe extern "C" fn(Component, VrPtr, usize, *const c_int, *const f64) -> Status;
    fmi2GetRealOutputDerivatives: unsafe extern "C" fn(Component, VrPtr, usize, *const c_int, *mut f64) -> Status;
    fmi2DoStep: unsafe extern "C" fn(Component, f64, f64, c_int) -> Status;
    fmi2CancelStep: unsafe extern "C" fn(Component) -> Status;
    fmi2GetStatus: unsafe extern "C" fn(Component, c_int, *mut c_int) -> Status;
    fmi2GetRealStatus: unsafe extern "C" fn(Component, c_int, *mut f64) -> Status;
    fmi2GetIntegerStatus: unsafe extern "C" fn(Component, c_int, *mut c_int) -> Status;
    fmi2GetBooleanStatus: unsafe extern "C" fn(Component, c_int, *mut c_int) -> Status;
    fmi2GetStringStatus: unsafe extern "C" fn(Component, c_int, *mut *const c_char) -> Status;
}

/// Value references of the variables the tests use (checked against modelDescription.xml by `vr`).
pub fn vr(name: &str) -> c_uint {
    let xml = model_description();
    let needle = format!("name=\"{name}\" valueReference=\"");
    let start = xml
        .find(&needle)
        .unwrap_or_else(|| panic!("{name} not in modelDescription.xml"))
        + needle.len();
    let end = start + xml[start..].find('"').unwrap();
    xml[start..end].parse().unwrap()
}

pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

pub fn model_description() -> String {
    std::fs::read_to_string(workspace_root().join("modelDescription/modelDescription.xml")).unwrap()
}

pub fn guid() -> String {
    let xml = model_description();
    let start = xml.find("guid=\"").unwrap() + 6;
    xml[start..start + 38].to_string()
}

pub fn library_path() -> PathBuf {
    if let Some(p) = std::env::var_os("PLUNGE_FMU_LIBRARY") {
        return PathBuf::from(p);
    }
    let exe = std::env::current_exe().unwrap();
    exe.parent().unwrap().parent().unwrap().join("libplunge.so")
}

/// A folder holding resources/default_scene.toml, new for each call; returns its `file:` URI.
pub fn resources(name: &str) -> (PathBuf, String) {
    resources_with_scene(name, &plunge_default_scene())
}

/// A folder holding resources/default_scene.toml with the text `scene`, new for each call (`name`
/// labels it); returns its `file:` URI.
pub fn resources_with_scene(name: &str, scene: &str) -> (PathBuf, String) {
    // One directory per call: tests of one file run in parallel threads of one process, and two of them
    // writing the same default_scene.toml let one read it while the other has just truncated it (an
    // empty scene is the default scene, with its body elsewhere).
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir()
        .join(format!(
            "plunge fmu test {name} {} {call}",
            std::process::id()
        ))
        .join("resources");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("default_scene.toml"), scene).unwrap();
    let uri = format!(
        "file://{}",
        dir.display()
            .to_string()
            .replace('%', "%25")
            .replace(' ', "%20")
    );
    (dir, uri)
}

pub fn plunge_default_scene() -> String {
    std::fs::read_to_string(workspace_root().join("scenes/seed_rho500.toml")).unwrap()
}

/// The loaded library.
pub struct Fmu {
    pub f: Functions,
    _lib: libloading::Library,
}

impl Fmu {
    pub fn load() -> Fmu {
        let path = library_path();
        // SAFETY: loading the FMU runs no initializers with preconditions.
        let lib = unsafe { libloading::Library::new(&path) }
            .unwrap_or_else(|e| panic!("cannot load {}: {e}", path.display()));
        let f = Functions::resolve(&lib).expect("every FMI 2.0 CS function is exported");
        Fmu { f, _lib: lib }
    }

    /// Instantiates with a recording logger; `guid` None = the right one.
    pub fn instantiate(&self, name: &str, guid_override: Option<&str>, uri: &str) -> Instance<'_> {
        let log = Box::new(Log::default());
        let callbacks = Box::new(callbacks_recording_into(&log));
        let name_c = CString::new(name).unwrap();
        let guid_c = CString::new(guid_override.map(str::to_string).unwrap_or_else(guid)).unwrap();
        let uri_c = CString::new(uri).unwrap();
        // SAFETY: valid C strings and callbacks; the FMU copies them.
        let c = unsafe {
            (self.f.fmi2Instantiate)(
                name_c.as_ptr(),
                1,
                guid_c.as_ptr(),
                uri_c.as_ptr(),
                &*callbacks,
                0,
                0,
            )
        };
        drop(callbacks); // the FMU must have copied the struct
        Instance { fmu: self, c, log }
    }
}

/// An instance with its log; freed on drop.
pub struct Instance<'a> {
    pub fmu: &'a Fmu,
    pub c: Component,
    pub log: Box<Log>,
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        if !self.c.is_null() {
            // SAFETY: a live instance of this library, freed once.
            unsafe { (self.fmu.f.fmi2FreeInstance)(self.c) };
        }
    }
}

/// Thin safe wrappers; every call goes through the C ABI.
impl Instance<'_> {
    pub fn set_real(&self, name: &str, value: f64) -> Status {
        let r = vr(name);
        // SAFETY: one value reference and one value.
        unsafe { (self.fmu.f.fmi2SetReal)(self.c, &r, 1, &value) }
    }
    pub fn set_integer(&self, name: &str, value: i32) -> Status {
        let r = vr(name);
        // SAFETY: one value reference and one value.
        unsafe { (self.fmu.f.fmi2SetInteger)(self.c, &r, 1, &value) }
    }
    pub fn set_string(&self, name: &str, value: &str) -> Status {
        let r = vr(name);
        let v = CString::new(value).unwrap();
        let p = v.as_ptr();
        // SAFETY: one value reference and one string.
        unsafe { (self.fmu.f.fmi2SetString)(self.c, &r, 1, &p) }
    }
    pub fn get_real(&self, name: &str) -> f64 {
        let r = vr(name);
        let mut v = f64::NAN;
        // SAFETY: one value reference and one slot.
        let s = unsafe { (self.fmu.f.fmi2GetReal)(self.c, &r, 1, &mut v) };
        assert_eq!(s, OK, "fmi2GetReal({name})");
        v
    }
    pub fn get_integer(&self, name: &str) -> i32 {
        let r = vr(name);
        let mut v = -1;
        // SAFETY: one value reference and one slot.
        let s = unsafe { (self.fmu.f.fmi2GetInteger)(self.c, &r, 1, &mut v) };
        assert_eq!(s, OK, "fmi2GetInteger({name})");
        v
    }
    pub fn setup(&self, start: f64) -> Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.f.fmi2SetupExperiment)(self.c, 0, 0.0, start, 0, 0.0) }
    }
    pub fn enter(&self) -> Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.f.fmi2EnterInitializationMode)(self.c) }
    }
    pub fn exit(&self) -> Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.f.fmi2ExitInitializationMode)(self.c) }
    }
    pub fn do_step(&self, t: f64, h: f64) -> Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.f.fmi2DoStep)(self.c, t, h, 1) }
    }
    pub fn terminate(&self) -> Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.f.fmi2Terminate)(self.c) }
    }
    pub fn reset(&self) -> Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.f.fmi2Reset)(self.c) }
    }
    pub fn get_state(&self) -> (Status, *mut c_void) {
        let mut s = std::ptr::null_mut();
        // SAFETY: live instance, writable slot.
        let status = unsafe { (self.fmu.f.fmi2GetFMUstate)(self.c, &mut s) };
        (status, s)
    }
    pub fn set_state(&self, s: *mut c_void) -> Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.f.fmi2SetFMUstate)(self.c, s) }
    }
    pub fn free_state(&self, s: &mut *mut c_void) -> Status {
        // SAFETY: live instance, writable slot.
        unsafe { (self.fmu.f.fmi2FreeFMUstate)(self.c, s) }
    }
    pub fn serialize(&self, s: *mut c_void) -> Vec<u8> {
        let mut size = 0usize;
        // SAFETY: live instance, writable size, then a buffer of that size.
        unsafe {
            assert_eq!(
                (self.fmu.f.fmi2SerializedFMUstateSize)(self.c, s, &mut size),
                OK
            );
            let mut bytes = vec![0u8; size];
            assert_eq!(
                (self.fmu.f.fmi2SerializeFMUstate)(
                    self.c,
                    s,
                    bytes.as_mut_ptr() as *mut c_char,
                    size
                ),
                OK
            );
            bytes
        }
    }
    pub fn deserialize(&self, bytes: &[u8]) -> (Status, *mut c_void) {
        let mut s = std::ptr::null_mut();
        // SAFETY: live instance, `bytes.len()` readable bytes, writable slot.
        let status = unsafe {
            (self.fmu.f.fmi2DeSerializeFMUstate)(
                self.c,
                bytes.as_ptr() as *const c_char,
                bytes.len(),
                &mut s,
            )
        };
        (status, s)
    }

    /// Instantiated → initialized at a coarse resolution with the cylinder at (x, y) moving at (vx, vy).
    pub fn initialize(&self, dx: f64, x: f64, y: f64, vx: f64, vy: f64) {
        assert_eq!(self.setup(0.0), OK);
        assert_eq!(self.enter(), OK);
        assert_eq!(self.set_real("numerics.dx", dx), OK);
        self.set_inputs(x, y, vx, vy);
        assert_eq!(self.exit(), OK, "{:#?}", self.log.take());
    }

    pub fn set_inputs(&self, x: f64, y: f64, vx: f64, vy: f64) {
        for (name, v) in [
            ("body.x", x),
            ("body.y", y),
            ("body.vx", vx),
            ("body.vy", vy),
        ] {
            assert_eq!(self.set_real(name, v), OK, "{name}");
        }
    }

    /// Every Real and Integer output, as bits, for bit-identity checks.
    pub fn output_bits(&self) -> Vec<u64> {
        let mut bits = Vec::new();
        for name in OUTPUTS_REAL {
            bits.push(self.get_real(name).to_bits());
        }
        for name in ["solver.substeps", "solver.ppe_iterations"] {
            bits.push(self.get_integer(name) as u64);
        }
        bits
    }
}

pub const OUTPUTS_REAL: [&str; 16] = [
    "force.x",
    "force.y",
    "torque",
    "force.pressure.x",
    "force.pressure.y",
    "force.viscous.x",
    "force.viscous.y",
    "force_mean.x",
    "force_mean.y",
    "added_mass",
    "penetration",
    "wall.left.force",
    "wall.right.force",
    "runup.left",
    "runup.right",
    "solver.dt",
];

/// The coarse scene of the robustness tests (issue 17): dx = 20 mm, so a step costs little; the
/// cylinder's radius is 65 mm because the body needs dx ≤ r/3. Its bottom starts 5 mm above the still
/// water, moving down at 1 m/s.
pub const COARSE_SCENE: &str = r#"
[basin]
width = 1.0
height = 0.6
water_depth = 0.3

[numerics]
dx = 0.02
threads = 1

[body]
radius = 0.065
center = [0.5, 0.37]
velocity = [0.0, -1.0]
motion = "prescribed"
"#;

/// The spacing of [`COARSE_SCENE`].
pub const COARSE_SCENE_DX: f64 = 0.02;

/// The coarse spacing the tests run at (the default cylinder needs dx ≤ r/3).
pub const COARSE_DX: f64 = 0.018;

/// Constant-speed entry: the cylinder's bottom starts `gap` above the water and moves down at `speed`.
pub struct Entry {
    pub x: f64,
    pub y0: f64,
    pub speed: f64,
}

impl Entry {
    pub fn standard() -> Entry {
        Entry {
            x: 0.5,
            y0: 0.3 + 0.055 + 0.004,
            speed: 1.0,
        }
    }
    pub fn y_at(&self, t: f64) -> f64 {
        self.y0 - self.speed * t
    }
    /// Sets the inputs for time t and steps by h.
    pub fn step(&self, inst: &Instance, t: f64, h: f64) -> Status {
        inst.set_inputs(self.x, self.y_at(t), 0.0, -self.speed);
        inst.do_step(t, h)
    }
}

/// One variable of modelDescription.xml, as an importer reads it.
#[derive(Clone, Debug)]
pub struct Described {
    pub name: String,
    pub vr: c_uint,
    /// `Real`, `Integer` or `String`.
    pub kind: String,
    /// `parameter`, `input` or `output`.
    pub causality: String,
}

/// Every variable of modelDescription.xml, in value-reference order.
pub fn described_variables() -> Vec<Described> {
    let xml = model_description();
    let attribute = |text: &str, key: &str| -> String {
        let needle = format!("{key}=\"");
        let start = text.find(&needle).unwrap() + needle.len();
        text[start..start + text[start..].find('"').unwrap()].to_string()
    };
    let mut found: Vec<Described> = xml
        .split("<ScalarVariable ")
        .skip(1)
        .map(|chunk| {
            let body = &chunk[..chunk.find("</ScalarVariable>").unwrap()];
            let kind = ["Real", "Integer", "String", "Boolean"]
                .into_iter()
                .find(|k| body.contains(&format!("<{k}")))
                .unwrap()
                .to_string();
            Described {
                name: attribute(body, "name"),
                vr: attribute(body, "valueReference").parse().unwrap(),
                kind,
                causality: attribute(body, "causality"),
            }
        })
        .collect();
    found.sort_by_key(|v| v.vr);
    found
}

/// The random tests' generator. SplitMix64: small, fast, and the same sequence everywhere.
#[derive(Clone)]
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    pub fn chance(&mut self, p: f64) -> bool {
        ((self.next() >> 11) as f64) / ((1u64 << 53) as f64) < p
    }
    pub fn pick<T: Clone>(&mut self, items: &[T]) -> T {
        items[self.below(items.len())].clone()
    }
}
