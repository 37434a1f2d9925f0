//! The FMI 2.0 C ABI (Model Exchange and Co-Simulation in one binary): all 44 `fmi2…`
//! functions, a thin layer over [`super::core::Model`] that adds the FMI state machine,
//! argument checking, logging and panic containment.
//!
//! Every entry point catches panics and returns `fmi2Error`; illegal call order, null
//! pointers, unknown value references, writes to non-settable variables and non-finite
//! values return `fmi2Error` with a logger message naming the function and the state, and
//! put the instance in the error state (FMI 2.0 §2.1.3: only `fmi2Get…`, `fmi2SetFMUstate`,
//! `fmi2Reset` and `fmi2FreeInstance` are then allowed). Enums are taken as `c_int` (an
//! out-of-range enum from C would be undefined behaviour in Rust). The instance handle is a
//! `Box<Instance>` pointer; there is no global state.

#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals, clippy::missing_safety_doc)]

use super::core::{Causality, Model, ModelState, Slot};
use super::resources;
use libc::{c_char, c_double, c_int, c_uint, c_void, size_t};
use std::ffi::{CStr, CString};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = c_double;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = c_char;
/// `fmi2Status` (an enum in the FMI headers), as `int`.
pub type fmi2Status = c_int;
/// `fmi2Type` (an enum in the FMI headers), as `int`.
pub type fmi2Type = c_int;
/// `fmi2StatusKind` (an enum in the FMI headers), as `int`.
pub type fmi2StatusKind = c_int;

pub const fmi2True: fmi2Boolean = 1;
pub const fmi2False: fmi2Boolean = 0;

pub const fmi2OK: fmi2Status = 0;
pub const fmi2Warning: fmi2Status = 1;
pub const fmi2Discard: fmi2Status = 2;
pub const fmi2Error: fmi2Status = 3;
pub const fmi2Fatal: fmi2Status = 4;
pub const fmi2Pending: fmi2Status = 5;

pub const fmi2ModelExchange: fmi2Type = 0;
pub const fmi2CoSimulation: fmi2Type = 1;

pub const fmi2DoStepStatus: fmi2StatusKind = 0;
pub const fmi2PendingStatus: fmi2StatusKind = 1;
pub const fmi2LastSuccessfulTime: fmi2StatusKind = 2;
pub const fmi2Terminated: fmi2StatusKind = 3;

/// The FMI 2 logger: variadic, printf-style. We always pass the format `"%s"`. (The
/// callback types are `Option`s: a null pointer from C is `None`.)
pub type fmi2CallbackLogger =
    Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...)>;
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(size_t, size_t) -> *mut c_void>;
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

/// The host's callback functions (copied at instantiation).
#[repr(C)]
#[derive(Clone, Copy)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocateMemory: fmi2CallbackAllocateMemory,
    pub freeMemory: fmi2CallbackFreeMemory,
    pub stepFinished: fmi2StepFinished,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// Event information returned by `fmi2NewDiscreteStates`.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct fmi2EventInfo {
    pub newDiscreteStatesNeeded: fmi2Boolean,
    pub terminateSimulation: fmi2Boolean,
    pub nominalsOfContinuousStatesChanged: fmi2Boolean,
    pub valuesOfContinuousStatesChanged: fmi2Boolean,
    pub nextEventTimeDefined: fmi2Boolean,
    pub nextEventTime: fmi2Real,
}

/// States of the FMI 2 state machine (bit flags, so a function's allowed set is a mask).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
enum State {
    Instantiated = 1,
    InitializationMode = 2,
    EventMode = 4,
    ContinuousTimeMode = 8,
    StepComplete = 16,
    StepFailed = 32,
    Terminated = 64,
    Error = 128,
}

impl State {
    fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::EventMode => "EventMode",
            State::ContinuousTimeMode => "ContinuousTimeMode",
            State::StepComplete => "StepComplete",
            State::StepFailed => "StepFailed",
            State::Terminated => "Terminated",
            State::Error => "Error",
        }
    }
    fn from_u8(v: u8) -> Option<State> {
        [
            State::Instantiated,
            State::InitializationMode,
            State::EventMode,
            State::ContinuousTimeMode,
            State::StepComplete,
            State::StepFailed,
            State::Terminated,
            State::Error,
        ]
        .into_iter()
        .find(|s| *s as u32 as u8 == v)
    }
}

use State as S;
const INST: u32 = S::Instantiated as u32;
const INIT: u32 = S::InitializationMode as u32;
const EVENT: u32 = S::EventMode as u32;
const CONT: u32 = S::ContinuousTimeMode as u32;
const STEP: u32 = S::StepComplete as u32;
const FAILED: u32 = S::StepFailed as u32;
const TERM: u32 = S::Terminated as u32;
const ERR: u32 = S::Error as u32;
const ALL: u32 = INST | INIT | EVENT | CONT | STEP | FAILED | TERM | ERR;
/// Where values may be read (FMI 2.0 tables: after instantiation, also for diagnosis).
const GETTABLE: u32 = INIT | EVENT | CONT | STEP | FAILED | TERM | ERR;

/// Which interface a function belongs to.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Api {
    Both,
    ModelExchange,
    CoSimulation,
}

const MAGIC: u64 = 0x7468_6572_6d6f_666c; // "thermofl"
const DEAD: u64 = 0;
const STATE_MAGIC: u64 = 0x7466_5f73_7461_7465; // "tf_state"

/// One FMU instance.
pub struct Instance {
    magic: u64,
    name: CString,
    co_simulation: bool,
    state: State,
    logger: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    logging_on: bool,
    model: Model,
    /// Co-Simulation: the time the last `fmi2DoStep` reached, and its status.
    last_successful_time: f64,
    last_step_status: fmi2Status,
}

/// A saved FMU state (`fmi2FMUstate` points to one).
struct Snapshot {
    magic: u64,
    machine: State,
    last_successful_time: f64,
    model: ModelState,
}

impl Snapshot {
    fn to_bytes(&self) -> Vec<u8> {
        let mut b = vec![self.machine as u32 as u8];
        b.extend_from_slice(&self.last_successful_time.to_le_bytes());
        b.extend_from_slice(&self.model.to_bytes());
        b
    }
}

/// Log through the host's logger, if any: status, category and message (as a `%s` argument).
fn log_with(logger: fmi2CallbackLogger, env: fmi2ComponentEnvironment, name: &CStr, status: fmi2Status, category: &CStr, msg: &str) {
    let Some(logger) = logger else { return };
    let msg = CString::new(msg.replace('\0', " ")).unwrap_or_default();
    // SAFETY: the host promised a valid logger; every pointer is a live C string.
    unsafe { logger(env, name.as_ptr(), status, category.as_ptr(), c"%s".as_ptr(), msg.as_ptr()) };
}

impl Instance {
    fn log_error(&self, msg: &str) {
        log_with(self.logger, self.environment, &self.name, fmi2Error, c"logStatusError", msg);
    }

    fn log_call(&self, msg: &str) {
        if self.logging_on {
            log_with(self.logger, self.environment, &self.name, fmi2OK, c"logCalls", msg);
        }
    }

    /// Report an error in `func`, enter the error state, return `fmi2Error`.
    fn fail(&mut self, func: &str, msg: &str) -> fmi2Status {
        self.log_error(&format!("{func}: {msg} (instance in state {})", self.state.name()));
        self.state = State::Error;
        fmi2Error
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot { magic: STATE_MAGIC, machine: self.state, last_successful_time: self.last_successful_time, model: self.model.snapshot() }
    }
}

/// The instance behind a handle, if it is one of ours and alive (a freed or foreign pointer
/// is detected on a best-effort basis through the magic number).
unsafe fn instance<'a>(c: fmi2Component) -> Option<&'a mut Instance> {
    if c.is_null() || (c as usize) % std::mem::align_of::<Instance>() != 0 {
        return None;
    }
    // SAFETY: the host passes a handle returned by fmi2Instantiate and not yet freed.
    let inst = unsafe { &mut *(c as *mut Instance) };
    (inst.magic == MAGIC).then_some(inst)
}

/// Common frame of every instance function: check the handle, the interface and the state,
/// run `body` catching panics, and turn an `Err` into `fmi2Error` with a message.
fn entry(c: fmi2Component, func: &'static str, api: Api, allowed: u32, body: impl FnOnce(&mut Instance) -> Result<fmi2Status, String>) -> fmi2Status {
    // SAFETY: see `instance`.
    let Some(inst) = (unsafe { instance(c) }) else { return fmi2Error };
    let result = catch_unwind(AssertUnwindSafe(|| {
        inst.log_call(func);
        match api {
            Api::ModelExchange if inst.co_simulation => {
                return Err("is a Model Exchange function; this instance is Co-Simulation".to_string());
            }
            Api::CoSimulation if !inst.co_simulation => {
                return Err("is a Co-Simulation function; this instance is Model Exchange".to_string());
            }
            _ => {}
        }
        if inst.state as u32 & allowed == 0 {
            return Err("illegal call sequence: not allowed in this state".to_string());
        }
        body(inst)
    }));
    match result {
        Ok(Ok(status)) => status,
        Ok(Err(msg)) => inst.fail(func, &msg),
        Err(_) => inst.fail(func, "internal error (panic caught)"),
    }
}

/// A mutable slice from a C array, or an error naming the argument.
unsafe fn slice_mut<'a, T>(p: *mut T, n: size_t, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(format!("{what} is a null pointer"));
    }
    // SAFETY: the host passes an array of n elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

unsafe fn slice<'a, T>(p: *const T, n: size_t, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(format!("{what} is a null pointer"));
    }
    // SAFETY: the host passes an array of n elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

unsafe fn out_ptr<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T, String> {
    if p.is_null() {
        return Err(format!("{what} is a null pointer"));
    }
    // SAFETY: non-null pointer to a host-owned T.
    Ok(unsafe { &mut *p })
}

/// The snapshot behind an `fmi2FMUstate`.
unsafe fn snapshot_ref<'a>(s: fmi2FMUstate) -> Result<&'a mut Snapshot, String> {
    if s.is_null() || (s as usize) % std::mem::align_of::<Snapshot>() != 0 {
        return Err("FMUstate is null or not an FMU state of this FMU".into());
    }
    // SAFETY: the host passes a state returned by fmi2GetFMUstate/fmi2DeSerializeFMUstate.
    let snap = unsafe { &mut *(s as *mut Snapshot) };
    if snap.magic != STATE_MAGIC {
        return Err("FMUstate is not a live FMU state of this FMU (freed, or foreign)".into());
    }
    Ok(snap)
}

/// The local directory of a resource location URI (`file:///dir`, `file:/dir`,
/// `file://localhost/dir`, or a plain path), percent-decoded.
pub fn resource_path(uri: &str) -> Result<PathBuf, String> {
    let path = if let Some(rest) = uri.strip_prefix("file://") {
        let rest = rest.strip_prefix("localhost").unwrap_or(rest);
        if !rest.starts_with('/') {
            return Err(format!("resource location {uri:?}: only local file URIs are supported"));
        }
        rest
    } else if let Some(rest) = uri.strip_prefix("file:") {
        rest
    } else if uri.contains("://") {
        return Err(format!("resource location {uri:?}: only file URIs are supported"));
    } else {
        uri
    };
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            if i + 2 >= bytes.len() {
                return Err(format!("resource location {uri:?}: truncated percent escape"));
            }
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok().and_then(|h| u8::from_str_radix(h, 16).ok());
            match hex {
                Some(b) => {
                    out.push(b);
                    i += 3;
                    continue;
                }
                None => return Err(format!("resource location {uri:?}: bad percent escape")),
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8(out).map(PathBuf::from).map_err(|_| format!("resource location {uri:?}: not UTF-8 after decoding"))
}

// ---------------------------------------------------------------------------------------
// Common functions
// ---------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(c: fmi2Component, loggingOn: fmi2Boolean, nCategories: size_t, categories: *const fmi2String) -> fmi2Status {
    entry(c, "fmi2SetDebugLogging", Api::Both, ALL, |inst| {
        let cats = unsafe { slice(categories, nCategories, "categories") }?;
        for &cat in cats {
            if cat.is_null() {
                return Err("a category is a null pointer".into());
            }
            let name = unsafe { CStr::from_ptr(cat) }.to_string_lossy();
            if !["logStatusError", "logCalls"].contains(&name.as_ref()) {
                return Err(format!("unknown log category {name:?}"));
            }
        }
        inst.logging_on = loggingOn != fmi2False;
        Ok(fmi2OK)
    })
}

fn c_str_arg(p: fmi2String, what: &str) -> Result<String, String> {
    if p.is_null() {
        return Err(format!("{what} is a null pointer"));
    }
    // SAFETY: a non-null C string from the host.
    Ok(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let _ = visible;
    let callbacks = if functions.is_null() { None } else { Some(unsafe { *functions }) };
    let (logger, env) = callbacks.map_or((None, std::ptr::null_mut()), |f| (f.logger, f.componentEnvironment));
    let result = catch_unwind(AssertUnwindSafe(|| -> Result<Box<Instance>, (CString, String)> {
        let name = c_str_arg(instanceName, "instanceName").map_err(|e| (CString::from(c"?"), e))?;
        let cname = CString::new(name.clone()).unwrap_or_default();
        let err = |e: String| (cname.clone(), e);
        if callbacks.is_none() {
            return Err(err("functions (the callback struct) is a null pointer".into()));
        }
        let co_simulation = match fmuType {
            fmi2ModelExchange => false,
            fmi2CoSimulation => true,
            other => return Err(err(format!("fmuType {other} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"))),
        };
        let guid = c_str_arg(fmuGUID, "fmuGUID").map_err(err)?;
        let location = c_str_arg(fmuResourceLocation, "fmuResourceLocation").map_err(err)?;
        let dir = resource_path(&location).map_err(err)?;
        let expected = resources::guid(&dir).map_err(err)?;
        if guid != expected {
            return Err(err(format!("fmuGUID {guid} does not match the resources at {} ({expected})", dir.display())));
        }
        let body = resources::load_body(&dir).map_err(err)?;
        let model = Model::new(&body).map_err(err)?;
        Ok(Box::new(Instance {
            magic: MAGIC,
            name: cname.clone(),
            co_simulation,
            state: State::Instantiated,
            logger,
            environment: env,
            logging_on: loggingOn != fmi2False,
            model,
            last_successful_time: 0.0,
            last_step_status: fmi2OK,
        }))
    }));
    match result {
        Ok(Ok(inst)) => Box::into_raw(inst) as fmi2Component,
        Ok(Err((name, msg))) => {
            log_with(logger, env, &name, fmi2Error, c"logStatusError", &format!("fmi2Instantiate: {msg}"));
            std::ptr::null_mut()
        }
        Err(_) => {
            log_with(logger, env, c"?", fmi2Error, c"logStatusError", "fmi2Instantiate: internal error (panic caught)");
            std::ptr::null_mut()
        }
    }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: see `instance`; a null or dead handle is ignored.
    if let Some(inst) = unsafe { instance(c) } {
        let _ = catch_unwind(AssertUnwindSafe(|| {
            inst.log_call("fmi2FreeInstance");
            inst.magic = DEAD;
            // SAFETY: the handle came from Box::into_raw in fmi2Instantiate.
            drop(unsafe { Box::from_raw(c as *mut Instance) });
        }));
    }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(c: fmi2Component, toleranceDefined: fmi2Boolean, tolerance: fmi2Real, startTime: fmi2Real, stopTimeDefined: fmi2Boolean, stopTime: fmi2Real) -> fmi2Status {
    entry(c, "fmi2SetupExperiment", Api::Both, INST, |inst| {
        if toleranceDefined != fmi2False && !(tolerance > 0.0 && tolerance.is_finite()) {
            return Err(format!("tolerance {tolerance} is not a positive number"));
        }
        if !startTime.is_finite() {
            return Err(format!("startTime {startTime} is not finite"));
        }
        if stopTimeDefined != fmi2False && !(stopTime >= startTime) {
            return Err(format!("stopTime {stopTime} is before startTime {startTime}"));
        }
        inst.model.set_time(startTime);
        inst.last_successful_time = startTime;
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    entry(c, "fmi2EnterInitializationMode", Api::Both, INST, |inst| {
        inst.model.apply_start_values();
        inst.state = State::InitializationMode;
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    entry(c, "fmi2ExitInitializationMode", Api::Both, INIT, |inst| {
        inst.model.check_start()?;
        inst.model.apply_start_values();
        inst.state = if inst.co_simulation { State::StepComplete } else { State::EventMode };
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    entry(c, "fmi2Terminate", Api::Both, EVENT | CONT | STEP | FAILED, |inst| {
        inst.state = State::Terminated;
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    entry(c, "fmi2Reset", Api::Both, ALL, |inst| {
        inst.model.reset();
        inst.last_successful_time = 0.0;
        inst.last_step_status = fmi2OK;
        inst.state = State::Instantiated;
        Ok(fmi2OK)
    })
}

// ---------------------------------------------------------------------------------------
// Getting and setting values
// ---------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, value: *mut fmi2Real) -> fmi2Status {
    entry(c, "fmi2GetReal", Api::Both, GETTABLE, |inst| {
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        let out = unsafe { slice_mut(value, nvr, "value") }?;
        inst.model.get_reals(vrs, out)?;
        Ok(fmi2OK)
    })
}

/// Integer, Boolean and String: the model has no such variables, so any value reference
/// is unknown (and an empty request succeeds).
fn no_variables_of_type(type_name: &str, vr: *const fmi2ValueReference, nvr: size_t) -> Result<fmi2Status, String> {
    let vrs = unsafe { slice(vr, nvr, "vr") }?;
    match vrs.first() {
        Some(v) => Err(format!("unknown {type_name} value reference {v} (the model has no {type_name} variables)")),
        None => Ok(fmi2OK),
    }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, value: *mut fmi2Integer) -> fmi2Status {
    entry(c, "fmi2GetInteger", Api::Both, GETTABLE, |_| {
        unsafe { slice_mut(value, nvr, "value") }?;
        no_variables_of_type("Integer", vr, nvr)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, value: *mut fmi2Boolean) -> fmi2Status {
    entry(c, "fmi2GetBoolean", Api::Both, GETTABLE, |_| {
        unsafe { slice_mut(value, nvr, "value") }?;
        no_variables_of_type("Boolean", vr, nvr)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, value: *mut fmi2String) -> fmi2Status {
    entry(c, "fmi2GetString", Api::Both, GETTABLE, |_| {
        unsafe { slice_mut(value, nvr, "value") }?;
        no_variables_of_type("String", vr, nvr)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, value: *const fmi2Real) -> fmi2Status {
    entry(c, "fmi2SetReal", Api::Both, INST | INIT | EVENT | CONT | STEP, |inst| {
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        let vals = unsafe { slice(value, nvr, "value") }?;
        let before_start = matches!(inst.state, State::Instantiated | State::InitializationMode);
        // Check every pair first, so that a rejected call changes nothing.
        let mut starts = false;
        for (&r, &v) in vrs.iter().zip(vals) {
            let var = inst.model.variable(r).ok_or_else(|| format!("unknown value reference {r}"))?;
            match var.causality {
                Causality::Input => {}
                Causality::Parameter if before_start => starts |= matches!(var.slot, Slot::Parameter(p) if p < inst.model.n_states()),
                Causality::Parameter => return Err(format!("{} is a fixed parameter: settable only before initialization ends", var.name)),
                _ => return Err(format!("{} is not settable (causality {:?})", var.name, var.causality)),
            }
            if !v.is_finite() {
                return Err(format!("{} = {v}: not a finite number", var.name));
            }
        }
        for (&r, &v) in vrs.iter().zip(vals) {
            inst.model.set_real(r, v)?;
        }
        if starts {
            inst.model.apply_start_values();
        }
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, value: *const fmi2Integer) -> fmi2Status {
    entry(c, "fmi2SetInteger", Api::Both, INST | INIT | EVENT | CONT | STEP, |_| {
        unsafe { slice(value, nvr, "value") }?;
        no_variables_of_type("Integer", vr, nvr)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, value: *const fmi2Boolean) -> fmi2Status {
    entry(c, "fmi2SetBoolean", Api::Both, INST | INIT | EVENT | CONT | STEP, |_| {
        unsafe { slice(value, nvr, "value") }?;
        no_variables_of_type("Boolean", vr, nvr)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, value: *const fmi2String) -> fmi2Status {
    entry(c, "fmi2SetString", Api::Both, INST | INIT | EVENT | CONT | STEP, |_| {
        unsafe { slice(value, nvr, "value") }?;
        no_variables_of_type("String", vr, nvr)
    })
}

// ---------------------------------------------------------------------------------------
// FMU state
// ---------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    entry(c, "fmi2GetFMUstate", Api::Both, ALL & !ERR, |inst| {
        let slot = unsafe { out_ptr(FMUstate, "FMUstate") }?;
        let snap = inst.snapshot();
        if slot.is_null() {
            *slot = Box::into_raw(Box::new(snap)) as fmi2FMUstate;
        } else {
            // Reuse the state the host passed back (FMI 2.0 §2.1.8).
            *unsafe { snapshot_ref(*slot) }? = snap;
        }
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    entry(c, "fmi2SetFMUstate", Api::Both, ALL, |inst| {
        let snap = unsafe { snapshot_ref(FMUstate) }?;
        inst.model.restore(&snap.model)?;
        inst.state = snap.machine;
        inst.last_successful_time = snap.last_successful_time;
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    entry(c, "fmi2FreeFMUstate", Api::Both, ALL, |_| {
        let slot = unsafe { out_ptr(FMUstate, "FMUstate") }?;
        if slot.is_null() {
            return Ok(fmi2OK); // already freed: the pointer was set to NULL
        }
        let snap = unsafe { snapshot_ref(*slot) }?;
        snap.magic = DEAD;
        // SAFETY: the state came from Box::into_raw in fmi2GetFMUstate/DeSerializeFMUstate.
        drop(unsafe { Box::from_raw(*slot as *mut Snapshot) });
        *slot = std::ptr::null_mut();
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, FMUstate: fmi2FMUstate, size: *mut size_t) -> fmi2Status {
    entry(c, "fmi2SerializedFMUstateSize", Api::Both, ALL, |_| {
        let snap = unsafe { snapshot_ref(FMUstate) }?;
        *unsafe { out_ptr(size, "size") }? = snap.to_bytes().len();
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate, serializedState: *mut fmi2Byte, size: size_t) -> fmi2Status {
    entry(c, "fmi2SerializeFMUstate", Api::Both, ALL, |_| {
        let bytes = unsafe { snapshot_ref(FMUstate) }?.to_bytes();
        if size != bytes.len() {
            return Err(format!("size {size} differs from fmi2SerializedFMUstateSize ({})", bytes.len()));
        }
        let out = unsafe { slice_mut(serializedState as *mut u8, size, "serializedState") }?;
        out.copy_from_slice(&bytes);
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(c: fmi2Component, serializedState: *const fmi2Byte, size: size_t, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    entry(c, "fmi2DeSerializeFMUstate", Api::Both, ALL, |inst| {
        let bytes = unsafe { slice(serializedState as *const u8, size, "serializedState") }?;
        let slot = unsafe { out_ptr(FMUstate, "FMUstate") }?;
        if bytes.len() < 9 {
            return Err(format!("serialized FMU state of {} bytes is too short", bytes.len()));
        }
        let machine = State::from_u8(bytes[0]).ok_or("serialized FMU state: bad machine state")?;
        let last = f64::from_le_bytes(bytes[1..9].try_into().map_err(|_| "serialized FMU state: truncated")?);
        let model = ModelState::from_bytes(&bytes[9..], inst.model.layout())?;
        let snap = Snapshot { magic: STATE_MAGIC, machine, last_successful_time: last, model };
        if slot.is_null() {
            *slot = Box::into_raw(Box::new(snap)) as fmi2FMUstate;
        } else {
            *unsafe { snapshot_ref(*slot) }? = snap;
        }
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: size_t,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: size_t,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    entry(c, "fmi2GetDirectionalDerivative", Api::Both, INIT | EVENT | CONT | STEP | FAILED | TERM, |inst| {
        let unknowns = unsafe { slice(vUnknown_ref, nUnknown, "vUnknown_ref") }?;
        let knowns = unsafe { slice(vKnown_ref, nKnown, "vKnown_ref") }?;
        let dv = unsafe { slice(dvKnown, nKnown, "dvKnown") }?;
        let out = unsafe { slice_mut(dvUnknown, nUnknown, "dvUnknown") }?;
        inst.model.directional_derivative(unknowns, knowns, dv, out)?;
        Ok(fmi2OK)
    })
}

// ---------------------------------------------------------------------------------------
// Model Exchange
// ---------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    entry(c, "fmi2EnterEventMode", Api::ModelExchange, CONT, |inst| {
        inst.state = State::EventMode;
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2NewDiscreteStates(c: fmi2Component, fmi2eventInfo: *mut fmi2EventInfo) -> fmi2Status {
    entry(c, "fmi2NewDiscreteStates", Api::ModelExchange, EVENT, |_| {
        let info = unsafe { out_ptr(fmi2eventInfo, "fmi2eventInfo") }?;
        // The model has no discrete states and no events.
        *info = fmi2EventInfo {
            newDiscreteStatesNeeded: fmi2False,
            terminateSimulation: fmi2False,
            nominalsOfContinuousStatesChanged: fmi2False,
            valuesOfContinuousStatesChanged: fmi2False,
            nextEventTimeDefined: fmi2False,
            nextEventTime: 0.0,
        };
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    entry(c, "fmi2EnterContinuousTimeMode", Api::ModelExchange, EVENT, |inst| {
        inst.state = State::ContinuousTimeMode;
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(c: fmi2Component, noSetFMUStatePriorToCurrentPoint: fmi2Boolean, enterEventMode: *mut fmi2Boolean, terminateSimulation: *mut fmi2Boolean) -> fmi2Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    entry(c, "fmi2CompletedIntegratorStep", Api::ModelExchange, CONT, |_| {
        let enter = unsafe { out_ptr(enterEventMode, "enterEventMode") }?;
        let term = unsafe { out_ptr(terminateSimulation, "terminateSimulation") }?;
        *enter = fmi2False;
        *term = fmi2False;
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    entry(c, "fmi2SetTime", Api::ModelExchange, EVENT | CONT, |inst| {
        if !time.is_finite() {
            return Err(format!("time {time} is not finite"));
        }
        inst.model.set_time(time);
        Ok(fmi2OK)
    })
}

fn check_nx(inst: &Instance, nx: size_t) -> Result<(), String> {
    if nx != inst.model.n_states() {
        return Err(format!("nx = {nx}, but the model has {} continuous states", inst.model.n_states()));
    }
    Ok(())
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetContinuousStates(c: fmi2Component, x: *const fmi2Real, nx: size_t) -> fmi2Status {
    entry(c, "fmi2SetContinuousStates", Api::ModelExchange, CONT, |inst| {
        check_nx(inst, nx)?;
        let xs = unsafe { slice(x, nx, "x") }?;
        inst.model.set_states(xs)?;
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDerivatives(c: fmi2Component, derivatives: *mut fmi2Real, nx: size_t) -> fmi2Status {
    entry(c, "fmi2GetDerivatives", Api::ModelExchange, INIT | EVENT | CONT | TERM | ERR, |inst| {
        check_nx(inst, nx)?;
        let out = unsafe { slice_mut(derivatives, nx, "derivatives") }?;
        inst.model.derivatives(out)?;
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetEventIndicators(c: fmi2Component, eventIndicators: *mut fmi2Real, ni: size_t) -> fmi2Status {
    entry(c, "fmi2GetEventIndicators", Api::ModelExchange, INIT | EVENT | CONT | TERM | ERR, |_| {
        let _ = eventIndicators;
        if ni != 0 {
            return Err(format!("ni = {ni}, but the model has no event indicators"));
        }
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetContinuousStates(c: fmi2Component, x: *mut fmi2Real, nx: size_t) -> fmi2Status {
    entry(c, "fmi2GetContinuousStates", Api::ModelExchange, INIT | EVENT | CONT | TERM | ERR, |inst| {
        check_nx(inst, nx)?;
        let out = unsafe { slice_mut(x, nx, "x") }?;
        out.copy_from_slice(inst.model.states());
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(c: fmi2Component, x_nominal: *mut fmi2Real, nx: size_t) -> fmi2Status {
    entry(c, "fmi2GetNominalsOfContinuousStates", Api::ModelExchange, INST | INIT | EVENT | CONT | TERM | ERR, |inst| {
        check_nx(inst, nx)?;
        let out = unsafe { slice_mut(x_nominal, nx, "x_nominal") }?;
        out.copy_from_slice(inst.model.nominals());
        Ok(fmi2OK)
    })
}

// ---------------------------------------------------------------------------------------
// Co-Simulation
// ---------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status {
    let _ = (vr, nvr, order, value);
    entry(c, "fmi2SetRealInputDerivatives", Api::CoSimulation, ALL, |_| {
        Err("not supported: inputs are held constant over a step (canInterpolateInputs = false)".into())
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: size_t, order: *const fmi2Integer, value: *mut fmi2Real) -> fmi2Status {
    let _ = (vr, nvr, order, value);
    entry(c, "fmi2GetRealOutputDerivatives", Api::CoSimulation, ALL, |_| {
        Err("not supported (maxOutputDerivativeOrder = 0)".into())
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(c: fmi2Component, currentCommunicationPoint: fmi2Real, communicationStepSize: fmi2Real, noSetFMUStatePriorToCurrentPoint: fmi2Boolean) -> fmi2Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    entry(c, "fmi2DoStep", Api::CoSimulation, STEP, |inst| {
        let (t, h) = (currentCommunicationPoint, communicationStepSize);
        if !t.is_finite() || !(h >= 0.0) || !h.is_finite() {
            return Err(format!("currentCommunicationPoint {t} / communicationStepSize {h} must be finite, the step non-negative"));
        }
        let now = inst.model.time();
        if (t - now).abs() > 1e-9 * now.abs().max(1.0) {
            return Err(format!("currentCommunicationPoint {t} differs from the instance time {now}"));
        }
        inst.model.set_time(t);
        match inst.model.do_step(h) {
            Ok(()) => {
                inst.last_successful_time = t + h;
                inst.last_step_status = fmi2OK;
                Ok(fmi2OK)
            }
            Err(msg) => {
                inst.log_error(&format!("fmi2DoStep: step from {t} by {h} discarded: {msg}"));
                inst.last_successful_time = t;
                inst.last_step_status = fmi2Discard;
                inst.state = State::StepFailed;
                Ok(fmi2Discard)
            }
        }
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    entry(c, "fmi2CancelStep", Api::CoSimulation, ALL, |_| {
        Err("no asynchronous step to cancel (fmi2DoStep never returns fmi2Pending)".into())
    })
}

const STATUS_STATES: u32 = STEP | FAILED | TERM;

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    entry(c, "fmi2GetStatus", Api::CoSimulation, STATUS_STATES, |inst| {
        let out = unsafe { out_ptr(value, "value") }?;
        match s {
            fmi2DoStepStatus => {
                *out = inst.last_step_status;
                Ok(fmi2OK)
            }
            _ => Err(format!("status kind {s} has no fmi2Status value (only fmi2DoStepStatus)")),
        }
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    entry(c, "fmi2GetRealStatus", Api::CoSimulation, STATUS_STATES, |inst| {
        let out = unsafe { out_ptr(value, "value") }?;
        match s {
            fmi2LastSuccessfulTime => {
                *out = inst.last_successful_time;
                Ok(fmi2OK)
            }
            _ => Err(format!("status kind {s} has no Real value (only fmi2LastSuccessfulTime)")),
        }
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status {
    let _ = value;
    entry(c, "fmi2GetIntegerStatus", Api::CoSimulation, STATUS_STATES, |_| Err(format!("status kind {s} has no Integer value")))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
    entry(c, "fmi2GetBooleanStatus", Api::CoSimulation, STATUS_STATES, |_| {
        let out = unsafe { out_ptr(value, "value") }?;
        match s {
            fmi2Terminated => {
                *out = fmi2False; // the slave never asks to terminate
                Ok(fmi2OK)
            }
            _ => Err(format!("status kind {s} has no Boolean value (only fmi2Terminated)")),
        }
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status {
    let _ = value;
    entry(c, "fmi2GetStringStatus", Api::CoSimulation, STATUS_STATES, |_| {
        Err(format!("status kind {s}: no pending step, so no pending status string"))
    })
}
