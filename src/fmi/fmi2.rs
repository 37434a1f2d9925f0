//! The FMI 2.0 C ABI (Model Exchange and Co-Simulation in one binary): all 44 `fmi2…`
//! functions, a thin layer over [`super::core::Model`] that adds the FMI state machine,
//! argument checking, logging and panic containment.
//!
//! Every entry point runs in the instance frame of [`super::instance`]: it catches panics and
//! returns `fmi2Error`; illegal call order, null
//! pointers, unknown value references, writes to non-settable variables and non-finite
//! values return `fmi2Error` with a logger message naming the function and the state, and
//! put the instance in the error state (FMI 2.0 §2.1.3: only `fmi2Get…`, `fmi2SetFMUstate`,
//! `fmi2Reset` and `fmi2FreeInstance` are then allowed). Enums are taken as `c_int` (an
//! out-of-range enum from C would be undefined behaviour in Rust). The instance handle is a
//! `Box<Instance>` pointer; there is no global state.

#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals, clippy::missing_safety_doc)]

use super::instance::{
    self, ALL, Api, CONT, ERR, EVENT, FAILED, GETTABLE, INIT, INST, Instance, SETTABLE, STEP, State, TERM, Version,
    check_nx, out_ptr, slice, slice_mut,
};
use libc::{c_char, c_double, c_int, c_uint, c_void, size_t};
use std::ffi::{CStr, CString};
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
    String::from_utf8(out)
        .map(PathBuf::from)
        .map_err(|_| format!("resource location {uri:?}: not UTF-8 after decoding"))
}

/// The instance frame ([`instance::entry`]) for an FMI 2 function.
fn entry(
    c: fmi2Component,
    func: &'static str,
    api: Api,
    allowed: u32,
    body: impl FnOnce(&mut Instance) -> Result<fmi2Status, String>,
) -> fmi2Status {
    instance::entry(c, Version::Fmi2, func, api, allowed, body)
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
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: size_t,
    categories: *const fmi2String,
) -> fmi2Status {
    entry(c, "fmi2SetDebugLogging", Api::Both, ALL, |inst| {
        instance::check_categories(unsafe { slice(categories, nCategories, "categories") }?)?;
        inst.logging_on = loggingOn != fmi2False;
        Ok(fmi2OK)
    })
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
    // SAFETY: a non-null callback struct from the host.
    let callbacks = if functions.is_null() { None } else { Some(unsafe { *functions }) };
    let (logger, env) = callbacks.map_or((None, std::ptr::null_mut()), |f| (f.logger, f.componentEnvironment));
    let log: instance::LogFn = Box::new(move |name: &CStr, status, category: &CStr, msg: &str| {
        let Some(logger) = logger else { return };
        let msg = CString::new(msg.replace('\0', " ")).unwrap_or_default();
        // SAFETY: the host promised a valid logger; every pointer is a live C string. The
        // format is "%s" with the message as its one argument.
        unsafe { logger(env, name.as_ptr(), status, category.as_ptr(), c"%s".as_ptr(), msg.as_ptr()) };
    });
    let resources = if callbacks.is_none() {
        Err("functions (the callback struct) is a null pointer".to_string())
    } else {
        instance::c_str_arg(fmuResourceLocation, "fmuResourceLocation").and_then(|l| resource_path(&l))
    };
    let co_simulation = match fmuType {
        fmi2ModelExchange => false,
        fmi2CoSimulation => true,
        other => {
            let name = instance::c_str_arg(instanceName, "instanceName").unwrap_or_else(|_| "?".into());
            let cname = CString::new(name).unwrap_or_default();
            log(
                &cname,
                fmi2Error,
                c"logStatusError",
                &format!("fmi2Instantiate: fmuType {other} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"),
            );
            return std::ptr::null_mut();
        }
    };
    instance::instantiate(Version::Fmi2, instanceName, fmuGUID, resources, co_simulation, loggingOn != fmi2False, log)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    instance::free(c, Version::Fmi2);
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    entry(c, "fmi2SetupExperiment", Api::Both, INST, |inst| {
        let tol = (toleranceDefined != fmi2False).then_some(tolerance);
        let stop = (stopTimeDefined != fmi2False).then_some(stopTime);
        instance::setup_experiment(inst, tol, startTime, stop)?;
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
        inst.reset();
        Ok(fmi2OK)
    })
}

// ---------------------------------------------------------------------------------------
// Getting and setting values
// ---------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Real,
) -> fmi2Status {
    entry(c, "fmi2GetReal", Api::Both, GETTABLE, |inst| {
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        let out = unsafe { slice_mut(value, nvr, "value") }?;
        inst.model.get_reals(vrs, out)?;
        Ok(fmi2OK)
    })
}

/// Integer, Boolean and String: the model has no such variables.
fn no_variables_of_type(type_name: &str, vr: *const fmi2ValueReference, nvr: size_t) -> Result<fmi2Status, String> {
    instance::no_variables_of_type(type_name, unsafe { slice(vr, nvr, "vr") }?)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Integer,
) -> fmi2Status {
    entry(c, "fmi2GetInteger", Api::Both, GETTABLE, |_| {
        unsafe { slice_mut(value, nvr, "value") }?;
        no_variables_of_type("Integer", vr, nvr)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    entry(c, "fmi2GetBoolean", Api::Both, GETTABLE, |_| {
        unsafe { slice_mut(value, nvr, "value") }?;
        no_variables_of_type("Boolean", vr, nvr)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2String,
) -> fmi2Status {
    entry(c, "fmi2GetString", Api::Both, GETTABLE, |_| {
        unsafe { slice_mut(value, nvr, "value") }?;
        no_variables_of_type("String", vr, nvr)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Real,
) -> fmi2Status {
    entry(c, "fmi2SetReal", Api::Both, SETTABLE, |inst| {
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        let vals = unsafe { slice(value, nvr, "value") }?;
        instance::set_reals(inst, vrs, vals)?;
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Integer,
) -> fmi2Status {
    entry(c, "fmi2SetInteger", Api::Both, SETTABLE, |_| {
        unsafe { slice(value, nvr, "value") }?;
        no_variables_of_type("Integer", vr, nvr)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Boolean,
) -> fmi2Status {
    entry(c, "fmi2SetBoolean", Api::Both, SETTABLE, |_| {
        unsafe { slice(value, nvr, "value") }?;
        no_variables_of_type("Boolean", vr, nvr)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2String,
) -> fmi2Status {
    entry(c, "fmi2SetString", Api::Both, SETTABLE, |_| {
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
        unsafe { instance::get_fmu_state(inst, FMUstate) }?;
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    entry(c, "fmi2SetFMUstate", Api::Both, ALL, |inst| {
        unsafe { instance::set_fmu_state(inst, FMUstate) }?;
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    entry(c, "fmi2FreeFMUstate", Api::Both, ALL, |_| {
        unsafe { instance::free_fmu_state(FMUstate) }?;
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut size_t,
) -> fmi2Status {
    entry(c, "fmi2SerializedFMUstateSize", Api::Both, ALL, |_| {
        *unsafe { out_ptr(size, "size") }? = unsafe { instance::serialized_size(FMUstate) }?;
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: size_t,
) -> fmi2Status {
    entry(c, "fmi2SerializeFMUstate", Api::Both, ALL, |_| {
        unsafe { instance::serialize(FMUstate, serializedState as *mut u8, size) }?;
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: size_t,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    entry(c, "fmi2DeSerializeFMUstate", Api::Both, ALL, |inst| {
        unsafe { instance::deserialize(inst, serializedState as *const u8, size, FMUstate) }?;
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
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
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
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    eventIndicators: *mut fmi2Real,
    ni: size_t,
) -> fmi2Status {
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
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: size_t,
) -> fmi2Status {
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
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    let _ = (vr, nvr, order, value);
    entry(c, "fmi2SetRealInputDerivatives", Api::CoSimulation, ALL, |_| {
        Err("not supported: inputs are held constant over a step (canInterpolateInputs = false)".into())
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    let _ = (vr, nvr, order, value);
    entry(c, "fmi2GetRealOutputDerivatives", Api::CoSimulation, ALL, |_| {
        Err("not supported (maxOutputDerivativeOrder = 0)".into())
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    entry(c, "fmi2DoStep", Api::CoSimulation, STEP, |inst| {
        instance::do_step(inst, "fmi2DoStep", currentCommunicationPoint, communicationStepSize)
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
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    let _ = value;
    entry(c, "fmi2GetIntegerStatus", Api::CoSimulation, STATUS_STATES, |_| {
        Err(format!("status kind {s} has no Integer value"))
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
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
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    let _ = value;
    entry(c, "fmi2GetStringStatus", Api::CoSimulation, STATUS_STATES, |_| {
        Err(format!("status kind {s}: no pending step, so no pending status string"))
    })
}
