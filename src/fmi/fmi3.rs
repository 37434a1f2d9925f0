//! The FMI 3.0 C ABI (Model Exchange and Co-Simulation; Scheduled Execution is refused): all
//! `fmi3…` functions of the standard, a thin layer over [`super::core::Model`] through the
//! same instance frame as FMI 2 ([`super::instance`]), so that the state machine, argument
//! checks, logging, panic containment and FMU states are one code.
//!
//! Variables are `Float64`, with the modal coordinates, vectors and matrices as arrays
//! ([`super::arrays`]): an FMI 3 value reference stands for all elements of its array, in
//! row-major order, and `nValues` must count them. `time` is the independent variable. The
//! model has no variables of the other types, no clocks, no event indicators and no
//! structural parameters: those functions succeed on empty requests and otherwise return
//! `fmi3Error` naming the reference. Co-Simulation runs without event mode
//! (`hasEventMode="false"`) and never returns early.

#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals, clippy::missing_safety_doc)]

use super::arrays::{Arrays, Element};
use super::instance::{
    self, ALL, Api, CONT, ERR, EVENT, FAILED, GETTABLE, INIT, INST, Instance, SETTABLE, STEP, State, TERM, Version,
    check_nx, out_ptr, slice, slice_mut,
};
use libc::{c_char, c_double, c_float, c_int, c_uint, c_void, size_t};
use std::ffi::{CStr, CString};

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = c_uint;
pub type fmi3Float32 = c_float;
pub type fmi3Float64 = c_double;
pub type fmi3Int8 = i8;
pub type fmi3UInt8 = u8;
pub type fmi3Int16 = i16;
pub type fmi3UInt16 = u16;
pub type fmi3Int32 = i32;
pub type fmi3UInt32 = u32;
pub type fmi3Int64 = i64;
pub type fmi3UInt64 = u64;
/// `fmi3Boolean` is C's `bool`.
pub type fmi3Boolean = bool;
pub type fmi3Char = c_char;
pub type fmi3String = *const fmi3Char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const fmi3Byte;
/// `fmi3Clock` is C's `bool`.
pub type fmi3Clock = bool;
/// `fmi3Status` (an enum in the FMI headers), as `int`.
pub type fmi3Status = c_int;
/// `fmi3DependencyKind` (an enum in the FMI headers), as `int`.
pub type fmi3DependencyKind = c_int;
/// `fmi3IntervalQualifier` (an enum in the FMI headers), as `int`.
pub type fmi3IntervalQualifier = c_int;

pub const fmi3OK: fmi3Status = 0;
pub const fmi3Warning: fmi3Status = 1;
pub const fmi3Discard: fmi3Status = 2;
pub const fmi3Error: fmi3Status = 3;
pub const fmi3Fatal: fmi3Status = 4;

/// The dependency kind reported for every dependency: the model's unknowns depend on their
/// knowns nonlinearly.
pub const fmi3Dependent: fmi3DependencyKind = 5;

/// The FMI 3 logger (not variadic): environment, status, category, message.
pub type fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String)>;
/// Co-Simulation intermediate update callback (not used: the unit never calls back).
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Float64,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ),
>;
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

/// The instance frame ([`instance::entry`]) for an FMI 3 function.
fn entry(
    c: fmi3Instance,
    func: &'static str,
    api: Api,
    allowed: u32,
    body: impl FnOnce(&mut Instance) -> Result<fmi3Status, String>,
) -> fmi3Status {
    instance::entry(c, Version::Fmi3, func, api, allowed, body)
}

/// The array view of an instance's variable table.
fn arrays(inst: &Instance) -> &Arrays {
    inst.model.arrays()
}

fn log_fn(env: fmi3InstanceEnvironment, logMessage: fmi3LogMessageCallback) -> instance::LogFn {
    Box::new(move |_name: &CStr, status, category: &CStr, msg: &str| {
        let Some(log) = logMessage else { return };
        let msg = CString::new(msg.replace('\0', " ")).unwrap_or_default();
        // SAFETY: the host promised a valid callback; every pointer is a live C string.
        unsafe { log(env, status, category.as_ptr(), msg.as_ptr()) };
    })
}

// ---------------------------------------------------------------------------------------
// Inquire version, logging, instantiation
// ---------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: size_t,
    categories: *const fmi3String,
) -> fmi3Status {
    entry(instance, "fmi3SetDebugLogging", Api::Both, ALL, |inst| {
        instance::check_categories(unsafe { slice(categories, nCategories, "categories") }?)?;
        inst.logging_on = loggingOn;
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = visible;
    let resources = instance::resource_dir(resourcePath);
    instance::instantiate(
        Version::Fmi3,
        instanceName,
        instantiationToken,
        resources,
        false,
        loggingOn,
        log_fn(instanceEnvironment, logMessage),
    )
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    earlyReturnAllowed: fmi3Boolean,
    requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: size_t,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let _ = (visible, earlyReturnAllowed, requiredIntermediateVariables, intermediateUpdate);
    let log = log_fn(instanceEnvironment, logMessage);
    let refuse = |why: &str| {
        log(c"?", fmi3Error, c"logStatusError", &format!("fmi3InstantiateCoSimulation: {why}"));
        std::ptr::null_mut()
    };
    if eventModeUsed {
        return refuse("eventModeUsed = true, but the FMU has no event mode (hasEventMode=\"false\")");
    }
    if nRequiredIntermediateVariables != 0 {
        return refuse("intermediate variables were requested, but the FMU provides no intermediate update");
    }
    let resources = instance::resource_dir(resourcePath);
    instance::instantiate(Version::Fmi3, instanceName, instantiationToken, resources, true, loggingOn, log)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    clockUpdate: fmi3ClockUpdateCallback,
    lockPreemption: fmi3LockPreemptionCallback,
    unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let _ = (
        instanceName,
        instantiationToken,
        resourcePath,
        visible,
        loggingOn,
        clockUpdate,
        lockPreemption,
        unlockPreemption,
    );
    log_fn(instanceEnvironment, logMessage)(
        c"?",
        fmi3Error,
        c"logStatusError",
        "fmi3InstantiateScheduledExecution: not supported (the model description declares Model Exchange and Co-Simulation only)",
    );
    std::ptr::null_mut()
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    instance::free(instance, Version::Fmi3);
}

// ---------------------------------------------------------------------------------------
// Initialization, termination, reset
// ---------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    entry(instance, "fmi3EnterInitializationMode", Api::Both, INST, |inst| {
        instance::setup_experiment(
            inst,
            toleranceDefined.then_some(tolerance),
            startTime,
            stopTimeDefined.then_some(stopTime),
        )?;
        inst.model.apply_start_values();
        inst.state = State::InitializationMode;
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    entry(instance, "fmi3ExitInitializationMode", Api::Both, INIT, |inst| {
        inst.model.check_start()?;
        inst.model.apply_start_values();
        inst.state = if inst.co_simulation { State::StepComplete } else { State::EventMode };
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    entry(instance, "fmi3EnterEventMode", Api::ModelExchange, CONT, |inst| {
        inst.state = State::EventMode;
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    entry(instance, "fmi3Terminate", Api::Both, EVENT | CONT | STEP | FAILED, |inst| {
        inst.state = State::Terminated;
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    entry(instance, "fmi3Reset", Api::Both, ALL, |inst| {
        inst.reset();
        Ok(fmi3OK)
    })
}

// ---------------------------------------------------------------------------------------
// Getting and setting values
// ---------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3Float64,
    nValues: size_t,
) -> fmi3Status {
    entry(instance, "fmi3GetFloat64", Api::Both, GETTABLE, |inst| {
        let vrs = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
        let out = unsafe { slice_mut(values, nValues, "values") }?;
        let elements = arrays(inst).expand(vrs)?;
        if elements.len() != nValues {
            return Err(format!("nValues = {nValues}, but the value references hold {} values", elements.len()));
        }
        let scalars: Vec<u32> =
            elements.iter().filter_map(|e| if let Element::Scalar(s) = e { Some(*s) } else { None }).collect();
        let mut got = vec![0.0; scalars.len()];
        inst.model.get_reals(&scalars, &mut got)?;
        let mut it = got.into_iter();
        for (o, e) in out.iter_mut().zip(&elements) {
            *o = match e {
                Element::Time => inst.model.time(),
                Element::Scalar(_) => it.next().unwrap_or(f64::NAN),
            };
        }
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3Float64,
    nValues: size_t,
) -> fmi3Status {
    entry(instance, "fmi3SetFloat64", Api::Both, SETTABLE, |inst| {
        let vrs = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
        let vals = unsafe { slice(values, nValues, "values") }?;
        let scalars = arrays(inst)
            .scalars(vrs, nValues)
            .map_err(|e| e.replace("not allowed here", "set by fmi3SetTime, not fmi3SetFloat64"))?;
        instance::set_reals(inst, &scalars, vals)?;
        Ok(fmi3OK)
    })
}

/// The variable types the model does not have: a request for no value references
/// succeeds, any value reference is unknown.
fn no_variables_of_type(type_name: &str, vrs: *const fmi3ValueReference, n: size_t) -> Result<fmi3Status, String> {
    instance::no_variables_of_type(type_name, unsafe { slice(vrs, n, "valueReferences") }?)
}

/// A getter of a variable type the model does not have (written out per type, not by a
/// macro, so that cbindgen declares each in the header).
unsafe fn get_absent<T>(
    instance: fmi3Instance,
    func: &'static str,
    type_name: &'static str,
    vrs: *const fmi3ValueReference,
    n: size_t,
    values: *mut T,
    n_values: size_t,
) -> fmi3Status {
    entry(instance, func, Api::Both, GETTABLE, |_| {
        unsafe { slice_mut(values, n_values, "values") }?;
        no_variables_of_type(type_name, vrs, n)
    })
}

/// A setter of a variable type the model does not have.
unsafe fn set_absent<T>(
    instance: fmi3Instance,
    func: &'static str,
    type_name: &'static str,
    vrs: *const fmi3ValueReference,
    n: size_t,
    values: *const T,
    n_values: size_t,
) -> fmi3Status {
    entry(instance, func, Api::Both, SETTABLE, |_| {
        unsafe { slice(values, n_values, "values") }?;
        no_variables_of_type(type_name, vrs, n)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3Float32,
    nValues: size_t,
) -> fmi3Status {
    unsafe { get_absent(instance, "fmi3GetFloat32", "Float32", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3Float32,
    nValues: size_t,
) -> fmi3Status {
    unsafe { set_absent(instance, "fmi3SetFloat32", "Float32", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3Int8,
    nValues: size_t,
) -> fmi3Status {
    unsafe { get_absent(instance, "fmi3GetInt8", "Int8", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3Int8,
    nValues: size_t,
) -> fmi3Status {
    unsafe { set_absent(instance, "fmi3SetInt8", "Int8", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetUInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3UInt8,
    nValues: size_t,
) -> fmi3Status {
    unsafe { get_absent(instance, "fmi3GetUInt8", "UInt8", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetUInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3UInt8,
    nValues: size_t,
) -> fmi3Status {
    unsafe { set_absent(instance, "fmi3SetUInt8", "UInt8", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3Int16,
    nValues: size_t,
) -> fmi3Status {
    unsafe { get_absent(instance, "fmi3GetInt16", "Int16", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3Int16,
    nValues: size_t,
) -> fmi3Status {
    unsafe { set_absent(instance, "fmi3SetInt16", "Int16", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetUInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3UInt16,
    nValues: size_t,
) -> fmi3Status {
    unsafe { get_absent(instance, "fmi3GetUInt16", "UInt16", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetUInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3UInt16,
    nValues: size_t,
) -> fmi3Status {
    unsafe { set_absent(instance, "fmi3SetUInt16", "UInt16", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3Int32,
    nValues: size_t,
) -> fmi3Status {
    unsafe { get_absent(instance, "fmi3GetInt32", "Int32", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3Int32,
    nValues: size_t,
) -> fmi3Status {
    unsafe { set_absent(instance, "fmi3SetInt32", "Int32", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetUInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3UInt32,
    nValues: size_t,
) -> fmi3Status {
    unsafe { get_absent(instance, "fmi3GetUInt32", "UInt32", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetUInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3UInt32,
    nValues: size_t,
) -> fmi3Status {
    unsafe { set_absent(instance, "fmi3SetUInt32", "UInt32", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3Int64,
    nValues: size_t,
) -> fmi3Status {
    unsafe { get_absent(instance, "fmi3GetInt64", "Int64", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3Int64,
    nValues: size_t,
) -> fmi3Status {
    unsafe { set_absent(instance, "fmi3SetInt64", "Int64", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetUInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3UInt64,
    nValues: size_t,
) -> fmi3Status {
    unsafe { get_absent(instance, "fmi3GetUInt64", "UInt64", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetUInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3UInt64,
    nValues: size_t,
) -> fmi3Status {
    unsafe { set_absent(instance, "fmi3SetUInt64", "UInt64", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3Boolean,
    nValues: size_t,
) -> fmi3Status {
    unsafe { get_absent(instance, "fmi3GetBoolean", "Boolean", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3Boolean,
    nValues: size_t,
) -> fmi3Status {
    unsafe { set_absent(instance, "fmi3SetBoolean", "Boolean", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3String,
    nValues: size_t,
) -> fmi3Status {
    unsafe { get_absent(instance, "fmi3GetString", "String", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3String,
    nValues: size_t,
) -> fmi3Status {
    unsafe { set_absent(instance, "fmi3SetString", "String", valueReferences, nValueReferences, values, nValues) }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    valueSizes: *mut size_t,
    values: *mut fmi3Binary,
    nValues: size_t,
) -> fmi3Status {
    entry(instance, "fmi3GetBinary", Api::Both, GETTABLE, |_| {
        unsafe { slice_mut(valueSizes, nValues, "valueSizes") }?;
        unsafe { slice_mut(values, nValues, "values") }?;
        no_variables_of_type("Binary", valueReferences, nValueReferences)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    valueSizes: *const size_t,
    values: *const fmi3Binary,
    nValues: size_t,
) -> fmi3Status {
    entry(instance, "fmi3SetBinary", Api::Both, SETTABLE, |_| {
        unsafe { slice(valueSizes, nValues, "valueSizes") }?;
        unsafe { slice(values, nValues, "values") }?;
        no_variables_of_type("Binary", valueReferences, nValueReferences)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3Clock,
) -> fmi3Status {
    entry(instance, "fmi3GetClock", Api::Both, GETTABLE, |_| {
        unsafe { slice_mut(values, nValueReferences, "values") }?;
        no_variables_of_type("Clock", valueReferences, nValueReferences)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3Clock,
) -> fmi3Status {
    entry(instance, "fmi3SetClock", Api::Both, SETTABLE, |_| {
        unsafe { slice(values, nValueReferences, "values") }?;
        no_variables_of_type("Clock", valueReferences, nValueReferences)
    })
}

// ---------------------------------------------------------------------------------------
// Variable dependencies
// ---------------------------------------------------------------------------------------

/// Per-element dependencies of the output or state derivative `dependent`: (element index of
/// the dependent, independent's FMI 3 value reference, its element index). Element indices
/// are 1-based, 0 for a scalar.
fn dependencies(inst: &Instance, dependent: fmi3ValueReference) -> Result<Vec<(usize, u32, usize)>, String> {
    let a = arrays(inst);
    let var = a
        .get(dependent)
        .ok_or_else(|| format!("unknown value reference {dependent} (or time, which depends on nothing)"))?;
    let model = &inst.model;
    let element = |scalar: u32| -> (u32, usize) {
        match a.containing(scalar) {
            Some(v) if !v.dims.is_empty() => (v.value_reference, (scalar - v.first) as usize + 1),
            Some(v) => (v.value_reference, 0),
            None => (scalar, 0),
        }
    };
    let mut out = Vec::new();
    for k in 0..var.len {
        let scalar = var.first + k as u32;
        let deps = match model.variable(scalar).map(|v| v.slot) {
            Some(super::core::Slot::Output(o)) => model.output_deps(o),
            Some(super::core::Slot::Derivative(i)) => model.derivative_deps(i),
            _ => return Err(format!("{} is neither an output nor a state derivative", var.name)),
        };
        let own = if var.dims.is_empty() { 0 } else { k + 1 };
        for d in deps {
            let slot = match d {
                super::core::Dep::State(s) => super::core::Slot::State(s),
                super::core::Dep::Input(u) => super::core::Slot::Input(u),
                super::core::Dep::Parameter(_) => continue,
            };
            let ind = model.value_reference(slot).ok_or("internal: a dependency has no variable")?;
            let (vr, idx) = element(ind);
            out.push((own, vr, idx));
        }
    }
    Ok(out)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    valueReference: fmi3ValueReference,
    nDependencies: *mut size_t,
) -> fmi3Status {
    entry(instance, "fmi3GetNumberOfVariableDependencies", Api::Both, ALL & !INST, |inst| {
        *unsafe { out_ptr(nDependencies, "nDependencies") }? = dependencies(inst, valueReference)?.len();
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    dependent: fmi3ValueReference,
    elementIndicesOfDependent: *mut size_t,
    independents: *mut fmi3ValueReference,
    elementIndicesOfIndependents: *mut size_t,
    dependencyKinds: *mut fmi3DependencyKind,
    nDependencies: size_t,
) -> fmi3Status {
    entry(instance, "fmi3GetVariableDependencies", Api::Both, ALL & !INST, |inst| {
        let deps = dependencies(inst, dependent)?;
        if deps.len() != nDependencies {
            return Err(format!(
                "nDependencies = {nDependencies}, but the variable has {} (fmi3GetNumberOfVariableDependencies)",
                deps.len()
            ));
        }
        let own = unsafe { slice_mut(elementIndicesOfDependent, nDependencies, "elementIndicesOfDependent") }?;
        let ind = unsafe { slice_mut(independents, nDependencies, "independents") }?;
        let ind_el = unsafe { slice_mut(elementIndicesOfIndependents, nDependencies, "elementIndicesOfIndependents") }?;
        let kinds = unsafe { slice_mut(dependencyKinds, nDependencies, "dependencyKinds") }?;
        for (k, (o, vr, e)) in deps.into_iter().enumerate() {
            own[k] = o;
            ind[k] = vr;
            ind_el[k] = e;
            kinds[k] = fmi3Dependent;
        }
        Ok(fmi3OK)
    })
}

// ---------------------------------------------------------------------------------------
// FMU state
// ---------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
    entry(instance, "fmi3GetFMUState", Api::Both, ALL & !ERR, |inst| {
        unsafe { instance::get_fmu_state(inst, FMUState) }?;
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(instance: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status {
    entry(instance, "fmi3SetFMUState", Api::Both, ALL, |inst| {
        unsafe { instance::set_fmu_state(inst, FMUState) }?;
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
    entry(instance, "fmi3FreeFMUState", Api::Both, ALL, |_| {
        unsafe { instance::free_fmu_state(FMUState) }?;
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut size_t,
) -> fmi3Status {
    entry(instance, "fmi3SerializedFMUStateSize", Api::Both, ALL, |_| {
        *unsafe { out_ptr(size, "size") }? = unsafe { instance::serialized_size(FMUState) }?;
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: size_t,
) -> fmi3Status {
    entry(instance, "fmi3SerializeFMUState", Api::Both, ALL, |_| {
        unsafe { instance::serialize(FMUState, serializedState, size) }?;
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: size_t,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    entry(instance, "fmi3DeserializeFMUState", Api::Both, ALL, |inst| {
        unsafe { instance::deserialize(inst, serializedState, size, FMUState) }?;
        Ok(fmi3OK)
    })
}

// ---------------------------------------------------------------------------------------
// Partial derivatives
// ---------------------------------------------------------------------------------------

/// Where partial derivatives may be evaluated.
const DERIVATIVES: u32 = INIT | EVENT | CONT | STEP | FAILED | TERM;

/// Scalar unknowns and knowns of a partial-derivative request, with the seed and
/// sensitivity lengths checked.
fn derivative_request(
    inst: &Instance,
    unknowns: &[u32],
    knowns: &[u32],
    n_unknown_values: usize,
    n_known_values: usize,
) -> Result<(Vec<u32>, Vec<u32>), String> {
    let a = arrays(inst);
    let u = a.scalars(unknowns, n_unknown_values).map_err(|e| format!("unknowns: {e}"))?;
    let k = a.scalars(knowns, n_known_values).map_err(|e| format!("knowns: {e}"))?;
    Ok((u, k))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: size_t,
    knowns: *const fmi3ValueReference,
    nKnowns: size_t,
    seed: *const fmi3Float64,
    nSeed: size_t,
    sensitivity: *mut fmi3Float64,
    nSensitivity: size_t,
) -> fmi3Status {
    entry(instance, "fmi3GetDirectionalDerivative", Api::Both, DERIVATIVES, |inst| {
        let unknowns = unsafe { slice(unknowns, nUnknowns, "unknowns") }?;
        let knowns = unsafe { slice(knowns, nKnowns, "knowns") }?;
        let seed = unsafe { slice(seed, nSeed, "seed") }?;
        let out = unsafe { slice_mut(sensitivity, nSensitivity, "sensitivity") }?;
        let (u, k) = derivative_request(inst, unknowns, knowns, nSensitivity, nSeed)?;
        inst.model.directional_derivative(&u, &k, seed, out)?;
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: size_t,
    knowns: *const fmi3ValueReference,
    nKnowns: size_t,
    seed: *const fmi3Float64,
    nSeed: size_t,
    sensitivity: *mut fmi3Float64,
    nSensitivity: size_t,
) -> fmi3Status {
    entry(instance, "fmi3GetAdjointDerivative", Api::Both, DERIVATIVES, |inst| {
        let unknowns = unsafe { slice(unknowns, nUnknowns, "unknowns") }?;
        let knowns = unsafe { slice(knowns, nKnowns, "knowns") }?;
        let seed = unsafe { slice(seed, nSeed, "seed") }?;
        let out = unsafe { slice_mut(sensitivity, nSensitivity, "sensitivity") }?;
        // The seed weights the unknowns, the sensitivity is per known: v^T J, one
        // directional derivative (column of J) per known.
        let (u, k) = derivative_request(inst, unknowns, knowns, nSeed, nSensitivity)?;
        let mut column = vec![0.0; u.len()];
        for (j, &known) in k.iter().enumerate() {
            inst.model.directional_derivative(&u, &[known], &[1.0], &mut column)?;
            out[j] = column.iter().zip(seed).map(|(c, s)| c * s).sum();
        }
        Ok(fmi3OK)
    })
}

// ---------------------------------------------------------------------------------------
// Configuration mode, clocks, discrete states (the model has none of them)
// ---------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    entry(instance, "fmi3EnterConfigurationMode", Api::Both, ALL, |_| {
        Err("the model has no structural parameters, so no configuration mode".into())
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    entry(instance, "fmi3ExitConfigurationMode", Api::Both, ALL, |_| Err("the model has no configuration mode".into()))
}

/// The clock functions: the model has no clocks, so any value reference is unknown.
fn no_clocks(instance: fmi3Instance, func: &'static str, vrs: *const fmi3ValueReference, n: size_t) -> fmi3Status {
    entry(instance, func, Api::Both, ALL, |_| no_variables_of_type("Clock", vrs, n))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetIntervalDecimal(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    intervals: *mut fmi3Float64,
    qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    let _ = (intervals, qualifiers);
    no_clocks(instance, "fmi3GetIntervalDecimal", valueReferences, nValueReferences)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetIntervalFraction(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    counters: *mut fmi3UInt64,
    resolutions: *mut fmi3UInt64,
    qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    let _ = (counters, resolutions, qualifiers);
    no_clocks(instance, "fmi3GetIntervalFraction", valueReferences, nValueReferences)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetShiftDecimal(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    shifts: *mut fmi3Float64,
) -> fmi3Status {
    let _ = shifts;
    no_clocks(instance, "fmi3GetShiftDecimal", valueReferences, nValueReferences)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetShiftFraction(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    counters: *mut fmi3UInt64,
    resolutions: *mut fmi3UInt64,
) -> fmi3Status {
    let _ = (counters, resolutions);
    no_clocks(instance, "fmi3GetShiftFraction", valueReferences, nValueReferences)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetIntervalDecimal(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    intervals: *const fmi3Float64,
) -> fmi3Status {
    let _ = intervals;
    no_clocks(instance, "fmi3SetIntervalDecimal", valueReferences, nValueReferences)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetIntervalFraction(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    counters: *const fmi3UInt64,
    resolutions: *const fmi3UInt64,
) -> fmi3Status {
    let _ = (counters, resolutions);
    no_clocks(instance, "fmi3SetIntervalFraction", valueReferences, nValueReferences)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetShiftDecimal(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    shifts: *const fmi3Float64,
) -> fmi3Status {
    let _ = shifts;
    no_clocks(instance, "fmi3SetShiftDecimal", valueReferences, nValueReferences)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetShiftFraction(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    counters: *const fmi3UInt64,
    resolutions: *const fmi3UInt64,
) -> fmi3Status {
    let _ = (counters, resolutions);
    no_clocks(instance, "fmi3SetShiftFraction", valueReferences, nValueReferences)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
    entry(instance, "fmi3EvaluateDiscreteStates", Api::Both, ALL, |_| {
        Err("not provided (providesEvaluateDiscreteStates = false: the model has no discrete states)".into())
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    entry(instance, "fmi3UpdateDiscreteStates", Api::ModelExchange, EVENT, |_| {
        // No discrete states, no events: nothing changes, no next event.
        for (p, what) in [
            (discreteStatesNeedUpdate, "discreteStatesNeedUpdate"),
            (terminateSimulation, "terminateSimulation"),
            (nominalsOfContinuousStatesChanged, "nominalsOfContinuousStatesChanged"),
            (valuesOfContinuousStatesChanged, "valuesOfContinuousStatesChanged"),
            (nextEventTimeDefined, "nextEventTimeDefined"),
        ] {
            *unsafe { out_ptr(p, what) }? = false;
        }
        *unsafe { out_ptr(nextEventTime, "nextEventTime") }? = 0.0;
        Ok(fmi3OK)
    })
}

// ---------------------------------------------------------------------------------------
// Model Exchange
// ---------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    entry(instance, "fmi3EnterContinuousTimeMode", Api::ModelExchange, EVENT, |inst| {
        inst.state = State::ContinuousTimeMode;
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    enterEventMode: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    entry(instance, "fmi3CompletedIntegratorStep", Api::ModelExchange, CONT, |_| {
        *unsafe { out_ptr(enterEventMode, "enterEventMode") }? = false;
        *unsafe { out_ptr(terminateSimulation, "terminateSimulation") }? = false;
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    entry(instance, "fmi3SetTime", Api::ModelExchange, EVENT | CONT, |inst| {
        if !time.is_finite() {
            return Err(format!("time {time} is not finite"));
        }
        inst.model.set_time(time);
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *const fmi3Float64,
    nContinuousStates: size_t,
) -> fmi3Status {
    entry(instance, "fmi3SetContinuousStates", Api::ModelExchange, CONT, |inst| {
        check_nx(inst, nContinuousStates)?;
        inst.model.set_states(unsafe { slice(continuousStates, nContinuousStates, "continuousStates") }?)?;
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: fmi3Instance,
    derivatives: *mut fmi3Float64,
    nContinuousStates: size_t,
) -> fmi3Status {
    entry(instance, "fmi3GetContinuousStateDerivatives", Api::ModelExchange, INIT | EVENT | CONT | TERM | ERR, |inst| {
        check_nx(inst, nContinuousStates)?;
        inst.model.derivatives(unsafe { slice_mut(derivatives, nContinuousStates, "derivatives") }?)?;
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    eventIndicators: *mut fmi3Float64,
    nEventIndicators: size_t,
) -> fmi3Status {
    let _ = eventIndicators;
    entry(instance, "fmi3GetEventIndicators", Api::ModelExchange, INIT | EVENT | CONT | TERM | ERR, |_| {
        if nEventIndicators != 0 {
            return Err(format!("nEventIndicators = {nEventIndicators}, but the model has no event indicators"));
        }
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *mut fmi3Float64,
    nContinuousStates: size_t,
) -> fmi3Status {
    entry(instance, "fmi3GetContinuousStates", Api::ModelExchange, INIT | EVENT | CONT | TERM | ERR, |inst| {
        check_nx(inst, nContinuousStates)?;
        unsafe { slice_mut(continuousStates, nContinuousStates, "continuousStates") }?
            .copy_from_slice(inst.model.states());
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: fmi3Instance,
    nominals: *mut fmi3Float64,
    nContinuousStates: size_t,
) -> fmi3Status {
    entry(
        instance,
        "fmi3GetNominalsOfContinuousStates",
        Api::ModelExchange,
        INST | INIT | EVENT | CONT | TERM | ERR,
        |inst| {
            check_nx(inst, nContinuousStates)?;
            unsafe { slice_mut(nominals, nContinuousStates, "nominals") }?.copy_from_slice(inst.model.nominals());
            Ok(fmi3OK)
        },
    )
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: fmi3Instance,
    nEventIndicators: *mut size_t,
) -> fmi3Status {
    entry(instance, "fmi3GetNumberOfEventIndicators", Api::ModelExchange, ALL, |_| {
        *unsafe { out_ptr(nEventIndicators, "nEventIndicators") }? = 0;
        Ok(fmi3OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: fmi3Instance,
    nContinuousStates: *mut size_t,
) -> fmi3Status {
    entry(instance, "fmi3GetNumberOfContinuousStates", Api::ModelExchange, ALL, |inst| {
        *unsafe { out_ptr(nContinuousStates, "nContinuousStates") }? = inst.model.n_states();
        Ok(fmi3OK)
    })
}

// ---------------------------------------------------------------------------------------
// Co-Simulation
// ---------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    entry(instance, "fmi3EnterStepMode", Api::CoSimulation, ALL, |_| {
        Err("the FMU has no event mode (hasEventMode = false): fmi3ExitInitializationMode enters Step Mode".into())
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    orders: *const fmi3Int32,
    values: *mut fmi3Float64,
    nValues: size_t,
) -> fmi3Status {
    let _ = (valueReferences, nValueReferences, orders, values, nValues);
    entry(instance, "fmi3GetOutputDerivatives", Api::CoSimulation, ALL, |_| {
        Err("not supported (maxOutputDerivativeOrder = 0)".into())
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    entry(instance, "fmi3DoStep", Api::CoSimulation, STEP, |inst| {
        let outs = (
            unsafe { out_ptr(eventHandlingNeeded, "eventHandlingNeeded") }?,
            unsafe { out_ptr(terminateSimulation, "terminateSimulation") }?,
            unsafe { out_ptr(earlyReturn, "earlyReturn") }?,
            unsafe { out_ptr(lastSuccessfulTime, "lastSuccessfulTime") }?,
        );
        let status = instance::do_step(inst, "fmi3DoStep", currentCommunicationPoint, communicationStepSize)?;
        *outs.0 = false;
        *outs.1 = false;
        *outs.2 = false;
        *outs.3 = inst.last_successful_time;
        Ok(status)
    })
}

// ---------------------------------------------------------------------------------------
// Scheduled Execution
// ---------------------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ActivateModelPartition(
    instance: fmi3Instance,
    clockReference: fmi3ValueReference,
    activationTime: fmi3Float64,
) -> fmi3Status {
    let _ = (clockReference, activationTime);
    entry(
        instance,
        "fmi3ActivateModelPartition",
        Api::Both,
        ALL,
        |_| Err("Scheduled Execution is not supported".into()),
    )
}
