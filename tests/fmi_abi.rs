//! The FMI 2.0 C ABI called directly from Rust: the state machine, argument checks, status
//! functions, FMU state and instances in several threads. Every illegal call must return
//! fmi2Error with a logger message naming the function and the state.

use libc::{c_char, c_int, c_void};
use std::ffi::{CStr, CString};
use std::path::PathBuf;
use std::ptr::{null, null_mut};
use std::sync::Mutex;
use thermoflex::fmi::fmi2::*;
use thermoflex::fmi::resources::guid;

use crate::fmi_common;

/// Receives the messages. Rust cannot define a C-variadic function, so this takes the one
/// `%s` argument the FMU always passes explicitly; on the System V x86-64 and AArch64 Linux
/// ABIs that call is made exactly as a variadic one.
unsafe extern "C" fn logger(
    env: *mut c_void,
    _name: *const c_char,
    _status: c_int,
    _cat: *const c_char,
    _fmt: *const c_char,
    msg: *const c_char,
) {
    let log = unsafe { &*(env as *const Mutex<Vec<String>>) };
    log.lock().unwrap().push(unsafe { CStr::from_ptr(msg) }.to_string_lossy().into_owned());
}

struct Fixture {
    dir: PathBuf,
    guid: CString,
    uri: CString,
}

impl Fixture {
    fn new(tag: &str) -> Fixture {
        Fixture::with_body(tag, fmi_common::default_body())
    }
    fn with_body(tag: &str, body: &thermoflex::reduction::ReducedBody) -> Fixture {
        let dir = std::env::temp_dir().join(format!("thermoflex-abi-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        thermoflex::fmi::resources::write_body(&dir, body).unwrap();
        let guid = CString::new(guid(&dir).unwrap()).unwrap();
        let uri = CString::new(format!("file://{}", dir.display()).replace(' ', "%20")).unwrap();
        Fixture { dir, guid, uri }
    }
}

impl Drop for Fixture {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

struct Inst {
    c: fmi2Component,
    log: Box<Mutex<Vec<String>>>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl Inst {
    fn new(f: &Fixture, kind: fmi2Type) -> Inst {
        let log = Box::new(Mutex::new(Vec::new()));
        // SAFETY: see `logger`.
        let lg: fmi2CallbackLogger = unsafe { std::mem::transmute(logger as unsafe extern "C" fn(_, _, _, _, _, _)) };
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: lg,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*log as *const _ as *mut c_void,
        });
        let c = unsafe {
            fmi2Instantiate(c"abi".as_ptr(), kind, f.guid.as_ptr(), f.uri.as_ptr(), &*callbacks, fmi2False, fmi2False)
        };
        assert!(!c.is_null(), "instantiate failed: {:?}", log.lock().unwrap());
        Inst { c, log, _callbacks: callbacks }
    }
    fn last(&self) -> String {
        self.log.lock().unwrap().last().cloned().unwrap_or_default()
    }
    fn init(&self) {
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.c, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(self.c), fmi2OK);
            assert_eq!(fmi2ExitInitializationMode(self.c), fmi2OK);
        }
    }
    /// The call returned fmi2Error and logged a message naming `func` and `state`.
    fn expect_error(&self, status: fmi2Status, func: &str, state: &str) {
        assert_eq!(status, fmi2Error, "{func} should fail");
        let m = self.last();
        assert!(m.contains(func) && m.contains(state), "message {m:?} lacks {func} / {state}");
        assert_eq!(unsafe { fmi2Reset(self.c) }, fmi2OK);
    }
}

impl Drop for Inst {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}

#[test]
fn illegal_call_sequences_are_errors_with_messages() {
    let f = Fixture::new("seq");
    let me = Inst::new(&f, fmi2ModelExchange);
    let cs = Inst::new(&f, fmi2CoSimulation);
    let mut x = vec![0.0; n_states()];
    let mut info = fmi2EventInfo {
        newDiscreteStatesNeeded: 0,
        terminateSimulation: 0,
        nominalsOfContinuousStatesChanged: 0,
        valuesOfContinuousStatesChanged: 0,
        nextEventTimeDefined: 0,
        nextEventTime: 0.0,
    };
    unsafe {
        me.expect_error(fmi2ExitInitializationMode(me.c), "fmi2ExitInitializationMode", "Instantiated");
        me.expect_error(fmi2GetDerivatives(me.c, x.as_mut_ptr(), x.len()), "fmi2GetDerivatives", "Instantiated");
        me.expect_error(fmi2Terminate(me.c), "fmi2Terminate", "Instantiated");
        me.init();
        me.expect_error(fmi2SetContinuousStates(me.c, x.as_ptr(), x.len()), "fmi2SetContinuousStates", "EventMode");
        me.init();
        me.expect_error(fmi2EnterEventMode(me.c), "fmi2EnterEventMode", "EventMode");
        me.init();
        assert_eq!(fmi2NewDiscreteStates(me.c, &mut info), fmi2OK);
        assert_eq!(fmi2EnterContinuousTimeMode(me.c), fmi2OK);
        me.expect_error(fmi2NewDiscreteStates(me.c, &mut info), "fmi2NewDiscreteStates", "ContinuousTimeMode");
        me.expect_error(fmi2DoStep(me.c, 0.0, 0.1, fmi2True), "fmi2DoStep", "Co-Simulation function");
        cs.expect_error(fmi2DoStep(cs.c, 0.0, 0.1, fmi2True), "fmi2DoStep", "Instantiated");
        cs.expect_error(fmi2SetTime(cs.c, 0.0), "fmi2SetTime", "Model Exchange function");
        cs.init();
        cs.expect_error(fmi2DoStep(cs.c, 0.5, 0.1, fmi2True), "fmi2DoStep", "differs from the instance time");
        cs.init();
        cs.expect_error(fmi2DoStep(cs.c, 0.0, f64::NAN, fmi2True), "fmi2DoStep", "StepComplete");
        cs.init();
        cs.expect_error(fmi2CancelStep(cs.c), "fmi2CancelStep", "no asynchronous step");
        cs.init();
        cs.expect_error(
            fmi2SetRealInputDerivatives(cs.c, null(), 0, null(), null()),
            "fmi2SetRealInputDerivatives",
            "not supported",
        );
        // Calls on a null instance fail quietly (there is no logger to call).
        assert_eq!(fmi2GetReal(null_mut(), null(), 0, null_mut()), fmi2Error);
        fmi2FreeInstance(null_mut());
    }
}

#[test]
fn bad_arguments_are_errors() {
    let f = Fixture::new("args");
    let me = Inst::new(&f, fmi2ModelExchange);
    unsafe {
        me.init();
        me.expect_error(fmi2GetReal(me.c, null(), 2, null_mut()), "fmi2GetReal", "null pointer");
        me.init();
        let vr = [9999u32];
        let mut v = [0.0];
        me.expect_error(
            fmi2GetReal(me.c, vr.as_ptr(), 1, v.as_mut_ptr()),
            "fmi2GetReal",
            "unknown value reference 9999",
        );
        me.init();
        me.expect_error(
            fmi2GetEventIndicators(me.c, v.as_mut_ptr(), 1),
            "fmi2GetEventIndicators",
            "no event indicators",
        );
        me.init();
        let cats = [c"nonsense".as_ptr()];
        me.expect_error(
            fmi2SetDebugLogging(me.c, fmi2True, 1, cats.as_ptr()),
            "fmi2SetDebugLogging",
            "unknown log category",
        );
        let mut fs: fmi2FMUstate = null_mut();
        me.expect_error(fmi2SetFMUstate(me.c, fs), "fmi2SetFMUstate", "null");
        // Double free of an FMU state: the first free sets the pointer to NULL.
        assert_eq!(fmi2GetFMUstate(me.c, &mut fs), fmi2OK);
        assert_eq!(fmi2FreeFMUstate(me.c, &mut fs), fmi2OK);
        assert!(fs.is_null());
        assert_eq!(fmi2FreeFMUstate(me.c, &mut fs), fmi2OK);
    }
    // Instantiation failures return NULL with a message.
    let log = Mutex::new(Vec::<String>::new());
    let lg: fmi2CallbackLogger = unsafe { std::mem::transmute(logger as unsafe extern "C" fn(_, _, _, _, _, _)) };
    let cb = fmi2CallbackFunctions {
        logger: lg,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: &log as *const _ as *mut c_void,
    };
    let bad_uri = c"http://example.com/resources";
    for (kind, guid, uri, expect) in [
        (7, f.guid.as_ptr(), f.uri.as_ptr(), "fmuType 7"),
        (fmi2ModelExchange, c"{x}".as_ptr(), f.uri.as_ptr(), "does not match"),
        (fmi2ModelExchange, f.guid.as_ptr(), bad_uri.as_ptr(), "only file URIs"),
        (fmi2ModelExchange, null(), f.uri.as_ptr(), "fmuGUID is a null pointer"),
    ] {
        let c = unsafe { fmi2Instantiate(c"bad".as_ptr(), kind, guid, uri, &cb, fmi2False, fmi2False) };
        assert!(c.is_null());
        let m = log.lock().unwrap().last().cloned().unwrap_or_default();
        assert!(m.contains("fmi2Instantiate") && m.contains(expect), "{m:?} lacks {expect}");
    }
}

/// A freed, doubly freed or foreign handle is refused with fmi2Error, without the library
/// reading or writing through it (the registry of live instances decides, not the memory);
/// another instance is unaffected. The fake instance carries the magic number the library
/// once recognised instances by: a pointer check that reads the memory would take it for an
/// instance (and crash on its garbage fields).
#[test]
fn freed_and_foreign_handles_are_refused() {
    let f = Fixture::new("handles");
    let a = Inst::new(&f, fmi2ModelExchange);
    let b = Inst::new(&f, fmi2ModelExchange);
    let vr = [0u32];
    let mut v = [-1.0];
    // Every word the magic: wherever the field lies in the (Rust-ordered) struct.
    let mut fake = [0x7468_6572_6d6f_666cu64; 256];
    let before = fake;
    let mut stack_int: i32 = 42;
    unsafe {
        b.init();
        fmi2FreeInstance(a.c);
        fmi2FreeInstance(a.c);
        assert_eq!(fmi2GetReal(a.c, vr.as_ptr(), 1, v.as_mut_ptr()), fmi2Error);
        assert_eq!(fmi2Reset(a.c), fmi2Error);
        assert_eq!(v, [-1.0], "a refused getter writes nothing");
        for foreign in [fake.as_mut_ptr() as fmi2Component, &mut stack_int as *mut i32 as fmi2Component] {
            assert_eq!(fmi2GetReal(foreign, vr.as_ptr(), 1, v.as_mut_ptr()), fmi2Error);
            assert_eq!(fmi2EnterInitializationMode(foreign), fmi2Error);
            fmi2FreeInstance(foreign);
        }
        assert_eq!((fake, stack_int), (before, 42), "the foreign memory is untouched");
        assert_eq!(fmi2GetReal(b.c, vr.as_ptr(), 1, v.as_mut_ptr()), fmi2OK);
        assert_eq!(v, [0.0]);
        // An FMU state freed through one copy of its pointer is refused through another.
        let mut fs: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(b.c, &mut fs), fmi2OK);
        let mut stale = fs;
        assert_eq!(fmi2FreeFMUstate(b.c, &mut fs), fmi2OK);
        b.expect_error(fmi2SetFMUstate(b.c, stale), "fmi2SetFMUstate", "not a live FMU state");
        b.expect_error(fmi2FreeFMUstate(b.c, &mut stale), "fmi2FreeFMUstate", "not a live FMU state");
    }
    // `a` is dropped (freed a third time) at the end: still refused, still harmless.
}

/// `g[1..3]` exist exactly when gravity acts: the default rod (its scene has no
/// `loads.gravity`) has none, in the model and its description; the same rod with the gravity
/// effect has them, and a free body at rest in any orientation then falls with the reference
/// acceleration g that was set (uniform gravity moves every particle alike: ω̇ = 0, p̈_f = 0).
/// The reduction does not read gravity (only the effect switch is stored), so switching the
/// effect on in the reduced default rod gives what reducing its scene with gravity would.
#[test]
fn gravity_acts_where_its_parameters_exist() {
    use thermoflex::fmi::{FmiVersion, package::model_description_of};
    let is_g = |name: &str| name.starts_with("g[");
    assert!(!model().variables().iter().any(|v| is_g(&v.name)));
    let xml = model_description_of(fmi_common::default_body(), "rod", FmiVersion::V2).unwrap();
    assert!(!xml.contains(r#"name="g["#));

    let mut rb = fmi_common::default_body().clone();
    rb.effects.gravity = true;
    let m = thermoflex::fmi::core::Model::new(&rb).unwrap();
    let vr = |name: &str| m.variables().iter().find(|v| v.name == name).unwrap().value_reference;
    assert!(model_description_of(&rb, "rod", FmiVersion::V2).unwrap().contains(r#"name="g[3]""#));
    let f = Fixture::with_body("gravity", &rb);
    let g = [1.5, -2.0, -9.81];
    // Rotated start (a third of a turn about (1, 1, 1)): the weight enters in body axes.
    let theta = [0.5, 0.5, 0.5, 0.5];
    let me = Inst::new(&f, fmi2ModelExchange);
    let n = m.n_states();
    let mut dx = vec![0.0; n];
    unsafe {
        let set = |name: &str, v: f64| assert_eq!(fmi2SetReal(me.c, &vr(name), 1, &v), fmi2OK);
        for i in 0..3 {
            set(&format!("g[{}]", i + 1), g[i]);
        }
        for i in 0..4 {
            set(&format!("theta0[{}]", i + 1), theta[i]);
        }
        me.init();
        assert_eq!(fmi2GetDerivatives(me.c, dx.as_mut_ptr(), n), fmi2OK);
    }
    let der = |name: &str| match m.variables().iter().find(|v| v.name == format!("der({name})")).unwrap().slot {
        thermoflex::fmi::core::Slot::Derivative(i) => dx[i],
        other => panic!("der({name}) is in {other:?}"),
    };
    for i in 0..3 {
        let a = der(&format!("R_dot[{}]", i + 1));
        assert!((a - g[i]).abs() < 1e-9 * 9.81, "R̈_{} = {a}, g = {}", i + 1, g[i]);
        let w = der(&format!("omega[{}]", i + 1));
        assert!(w.abs() < 1e-6, "ω̇_{} = {w}", i + 1);
    }
    // Modal accelerations against those of a vibration at the nominal amplitude, p_nom ω²
    // (ω = nominal rate / nominal amplitude).
    let (l, nom) = (m.layout(), m.nominals());
    for i in 0..l.n_f {
        let a = der(&format!("p_f_dot[{}]", i + 1));
        let scale = nom[l.v0() + 6 + i].powi(2) / nom[7 + i];
        assert!(a.abs() < 1e-6 * scale, "p̈_f,{} = {a} (vibration scale {scale})", i + 1);
    }
}

#[test]
fn co_simulation_status_and_state() {
    let f = Fixture::new("cs");
    let cs = Inst::new(&f, fmi2CoSimulation);
    unsafe {
        cs.init();
        for k in 0..10 {
            assert_eq!(fmi2DoStep(cs.c, k as f64 * 0.01, 0.01, fmi2True), fmi2OK);
        }
        let mut t = 0.0;
        assert_eq!(fmi2GetRealStatus(cs.c, fmi2LastSuccessfulTime, &mut t), fmi2OK);
        assert!((t - 0.1).abs() < 1e-15);
        let mut b = 1;
        assert_eq!(fmi2GetBooleanStatus(cs.c, fmi2Terminated, &mut b), fmi2OK);
        assert_eq!(b, fmi2False);
        let mut s = -1;
        assert_eq!(fmi2GetStatus(cs.c, fmi2DoStepStatus, &mut s), fmi2OK);
        assert_eq!(s, fmi2OK);
        // Serialize, step on, restore: identical numbers after the same steps.
        let mut fs: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(cs.c, &mut fs), fmi2OK);
        let mut size = 0;
        assert_eq!(fmi2SerializedFMUstateSize(cs.c, fs, &mut size), fmi2OK);
        let mut bytes = vec![0 as c_char; size];
        assert_eq!(fmi2SerializeFMUstate(cs.c, fs, bytes.as_mut_ptr(), size), fmi2OK);
        let n = n_states();
        let elongation = vr_of(&f, "body.elongation");
        let hot = vr_of(&f, "patch.hot_band.temperature");
        let run = || {
            let mut x = vec![0.0; n + 1];
            // Heat the band: the rod expands, so the numbers differ from the start.
            assert_eq!(fmi2SetReal(cs.c, &hot, 1, &393.15), fmi2OK);
            for k in 10..20 {
                assert_eq!(fmi2DoStep(cs.c, k as f64 * 0.01, 0.01, fmi2True), fmi2OK);
            }
            let mut vrs: Vec<u32> = (0..n as u32).collect();
            vrs.push(elongation);
            assert_eq!(fmi2GetReal(cs.c, vrs.as_ptr(), n + 1, x.as_mut_ptr()), fmi2OK);
            x
        };
        let a = run();
        let mut fs2: fmi2FMUstate = null_mut();
        assert_eq!(fmi2DeSerializeFMUstate(cs.c, bytes.as_ptr(), size, &mut fs2), fmi2OK);
        assert_eq!(fmi2SetFMUstate(cs.c, fs2), fmi2OK);
        assert_eq!(run(), a);
        assert!(a[n] > 0.0, "a heated rod must lengthen: elongation {}", a[n]);
        assert_eq!(fmi2FreeFMUstate(cs.c, &mut fs), fmi2OK);
        assert_eq!(fmi2FreeFMUstate(cs.c, &mut fs2), fmi2OK);
        cs.expect_error(fmi2SerializeFMUstate(cs.c, fs, bytes.as_mut_ptr(), size), "fmi2SerializeFMUstate", "null");
    }
}

#[test]
fn instances_in_threads_match_one_alone() {
    let f = Fixture::new("threads");
    let run = |moment: f64| -> Vec<f64> {
        let cs = Inst::new(&f, fmi2CoSimulation);
        let names: Vec<&str> = vec!["marker[2].moment[1]", "marker[2].force[2]"];
        let vrs: Vec<u32> = names.iter().map(|n| vr_of(&f, n)).collect();
        let n = n_states();
        let mut out = Vec::new();
        unsafe {
            cs.init();
            assert_eq!(fmi2SetReal(cs.c, vrs.as_ptr(), 2, [moment, 3.0 * moment].as_ptr()), fmi2OK);
            let mut x = vec![0.0; n];
            let all: Vec<u32> = (0..n as u32).collect();
            for k in 0..20 {
                assert_eq!(fmi2DoStep(cs.c, k as f64 * 0.005, 0.005, fmi2True), fmi2OK);
                assert_eq!(fmi2GetReal(cs.c, all.as_ptr(), n, x.as_mut_ptr()), fmi2OK);
                out.extend_from_slice(&x);
            }
        }
        out
    };
    let moments = [0.01, 0.02, 0.03];
    let alone: Vec<Vec<f64>> = moments.iter().map(|m| run(*m)).collect();
    let threaded: Vec<Vec<f64>> = std::thread::scope(|s| {
        let hs: Vec<_> = moments.iter().map(|m| s.spawn(move || run(*m))).collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(threaded, alone);
    assert_ne!(alone[0], alone[1]);
}

/// The default rod's model (for value references and sizes).
fn model() -> &'static thermoflex::fmi::core::Model {
    static M: std::sync::OnceLock<thermoflex::fmi::core::Model> = std::sync::OnceLock::new();
    M.get_or_init(|| thermoflex::fmi::core::Model::new(fmi_common::default_body()).unwrap())
}

fn n_states() -> usize {
    model().n_states()
}

fn vr_of(_f: &Fixture, name: &str) -> u32 {
    model().variables().iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no variable {name}")).value_reference
}

#[test]
fn resource_locations_are_decoded() {
    assert_eq!(resource_path("file:///a%20b/res").unwrap(), PathBuf::from("/a b/res"));
    assert_eq!(resource_path("file:/a/res").unwrap(), PathBuf::from("/a/res"));
    assert_eq!(resource_path("file://localhost/a").unwrap(), PathBuf::from("/a"));
    assert!(resource_path("file:///a%2").is_err());
    assert!(resource_path("file://host/a").is_err());
}
