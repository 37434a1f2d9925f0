//! What the FMI 2 and FMI 3 ABIs share: the instance behind a handle, its state machine, the
//! entry frame every instance function runs in (handle, interface and state checks, panic
//! containment, errors turned into a status and a log message), C argument helpers, setting
//! values with the causality rules, and FMU-state snapshots.
//!
//! The two version modules ([`super::fmi2`], [`super::fmi3`]) only translate their C
//! signatures onto these pieces and onto [`Model`]; the status codes of both versions are the
//! same numbers (OK 0, Warning 1, Discard 2, Error 3, Fatal 4).

use super::core::{Causality, Model, ModelState, Slot};
use super::resources;
use libc::{c_char, c_int, c_void, size_t};
use std::collections::BTreeSet;
use std::ffi::{CStr, CString};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::sync::Mutex;

pub(crate) const OK: c_int = 0;
pub(crate) const DISCARD: c_int = 2;
pub(crate) const ERROR: c_int = 3;

/// Which FMI version made an instance (a handle of one version is refused by the other's
/// functions).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    fn prefix(self) -> &'static str {
        match self {
            Version::Fmi2 => "fmi2",
            Version::Fmi3 => "fmi3",
        }
    }
}

/// States of the FMI state machines (bit flags, so a function's allowed set is a mask).
/// FMI 3's Step Mode is `StepComplete`; `StepFailed` follows a discarded step in both.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub(crate) enum State {
    Instantiated = 1,
    InitializationMode = 2,
    EventMode = 4,
    ContinuousTimeMode = 8,
    StepComplete = 16,
    StepFailed = 32,
    Terminated = 64,
    Error = 128,
}

pub(crate) const INST: u32 = State::Instantiated as u32;
pub(crate) const INIT: u32 = State::InitializationMode as u32;
pub(crate) const EVENT: u32 = State::EventMode as u32;
pub(crate) const CONT: u32 = State::ContinuousTimeMode as u32;
pub(crate) const STEP: u32 = State::StepComplete as u32;
pub(crate) const FAILED: u32 = State::StepFailed as u32;
pub(crate) const TERM: u32 = State::Terminated as u32;
pub(crate) const ERR: u32 = State::Error as u32;
pub(crate) const ALL: u32 = INST | INIT | EVENT | CONT | STEP | FAILED | TERM | ERR;
/// Where values may be read (after instantiation, also for diagnosis after an error).
pub(crate) const GETTABLE: u32 = INIT | EVENT | CONT | STEP | FAILED | TERM | ERR;
/// Where values may be written (which variables, [`set_reals`] decides).
pub(crate) const SETTABLE: u32 = INST | INIT | EVENT | CONT | STEP;

impl State {
    fn name(self, version: Version) -> &'static str {
        match (self, version) {
            (State::Instantiated, _) => "Instantiated",
            (State::InitializationMode, _) => "InitializationMode",
            (State::EventMode, _) => "EventMode",
            (State::ContinuousTimeMode, _) => "ContinuousTimeMode",
            (State::StepComplete, Version::Fmi2) => "StepComplete",
            (State::StepComplete, Version::Fmi3) => "StepMode",
            (State::StepFailed, Version::Fmi2) => "StepFailed",
            (State::StepFailed, Version::Fmi3) => "StepMode after a discarded step",
            (State::Terminated, _) => "Terminated",
            (State::Error, _) => "Error",
        }
    }
    fn from_u8(v: u8) -> Option<State> {
        use State::*;
        [Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete, StepFailed, Terminated, Error]
            .into_iter()
            .find(|s| *s as u32 as u8 == v)
    }
}

/// Which interface a function belongs to.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Api {
    Both,
    ModelExchange,
    CoSimulation,
}

/// The host's logger in a version-neutral form: (instance name, status, category, message).
pub(crate) type LogFn = Box<dyn Fn(&CStr, c_int, &CStr, &str)>;

/// A process-wide set of the live handles of one kind (the addresses of the boxes handed to
/// the host). A handle is looked up here before it is dereferenced, so a freed, foreign or
/// null pointer is refused without reading the memory it points to (reading a magic number
/// through it would itself be a read of freed memory). It cannot tell a stale handle from a
/// new instance the allocator placed at the same address; FMI forbids using a handle after
/// freeing it, so such a host frees or drives the newer instance, not memory that is gone.
struct Registry(Mutex<BTreeSet<usize>>);

impl Registry {
    const fn new() -> Registry {
        Registry(Mutex::new(BTreeSet::new()))
    }
    fn set(&self) -> std::sync::MutexGuard<'_, BTreeSet<usize>> {
        // Nothing panics while the lock is held, so a poisoned set is still consistent.
        self.0.lock().unwrap_or_else(|e| e.into_inner())
    }
    fn insert(&self, p: *mut c_void) {
        self.set().insert(p as usize);
    }
    /// Whether `p` was live; it is not any more. Exactly one of two racing frees gets `true`.
    fn remove(&self, p: *mut c_void) -> bool {
        self.set().remove(&(p as usize))
    }
    fn contains(&self, p: *mut c_void) -> bool {
        self.set().contains(&(p as usize))
    }
}

/// The live instances (`fmi2Component` / `fmi3Instance` handles).
static INSTANCES: Registry = Registry::new();
/// The live FMU states (`fmi2FMUstate` / `fmi3FMUState` handles).
static STATES: Registry = Registry::new();

/// One FMU instance (the handle is a `Box<Instance>` pointer, registered in [`INSTANCES`]
/// while it is alive).
pub(crate) struct Instance {
    pub version: Version,
    name: CString,
    pub co_simulation: bool,
    pub state: State,
    log: LogFn,
    pub logging_on: bool,
    pub model: Model,
    /// Co-Simulation: the time the last step reached, and its status.
    pub last_successful_time: f64,
    pub last_step_status: c_int,
}

impl Instance {
    /// Log an error through the host's logger.
    pub fn log_error(&self, msg: &str) {
        (self.log)(&self.name, ERROR, c"logStatusError", msg);
    }

    fn log_call(&self, msg: &str) {
        if self.logging_on {
            (self.log)(&self.name, OK, c"logCalls", msg);
        }
    }

    /// Report an error in `func`, enter the error state, return the error status.
    fn fail(&mut self, func: &str, msg: &str) -> c_int {
        self.log_error(&format!("{func}: {msg} (instance in state {})", self.state.name(self.version)));
        self.state = State::Error;
        ERROR
    }

    /// Back to the state right after instantiation.
    pub fn reset(&mut self) {
        self.model.reset();
        self.last_successful_time = 0.0;
        self.last_step_status = OK;
        self.state = State::Instantiated;
    }
}

/// Instantiate: check the name and the token against the resources in `resources` (a
/// directory, or why none could be derived), load the body, box the instance. On failure log
/// through `log` and return null.
pub(crate) fn instantiate(
    version: Version,
    name: *const c_char,
    token: *const c_char,
    resources: Result<std::path::PathBuf, String>,
    co_simulation: bool,
    logging_on: bool,
    log: LogFn,
) -> *mut c_void {
    let func = format!(
        "{}Instantiate{}",
        version.prefix(),
        match (version, co_simulation) {
            (Version::Fmi2, _) => "",
            (Version::Fmi3, false) => "ModelExchange",
            (Version::Fmi3, true) => "CoSimulation",
        }
    );
    let token_name = if version == Version::Fmi2 { "fmuGUID" } else { "instantiationToken" };
    let result = catch_unwind(AssertUnwindSafe(|| -> Result<Box<Instance>, (CString, String)> {
        let name = c_str_arg(name, "instanceName").map_err(|e| (CString::from(c"?"), e))?;
        let cname = CString::new(name).unwrap_or_default();
        let err = |e: String| (cname.clone(), e);
        let token = c_str_arg(token, token_name).map_err(err)?;
        let dir = resources.map_err(err)?;
        let expected = resources::guid(&dir).map_err(err)?;
        if token != expected {
            return Err(err(format!(
                "{token_name} {token} does not match the resources at {} ({expected})",
                dir.display()
            )));
        }
        let body = resources::load_body(&dir).map_err(err)?;
        let model = Model::new(&body).map_err(err)?;
        Ok(Box::new(Instance {
            version,
            name: cname.clone(),
            co_simulation,
            state: State::Instantiated,
            log: Box::new(|_: &CStr, _: c_int, _: &CStr, _: &str| {}),
            logging_on,
            model,
            last_successful_time: 0.0,
            last_step_status: OK,
        }))
    }));
    match result {
        Ok(Ok(mut inst)) => {
            inst.log = log;
            let handle = Box::into_raw(inst) as *mut c_void;
            INSTANCES.insert(handle);
            handle
        }
        Ok(Err((name, msg))) => {
            log(&name, ERROR, c"logStatusError", &format!("{func}: {msg}"));
            std::ptr::null_mut()
        }
        Err(_) => {
            log(c"?", ERROR, c"logStatusError", &format!("{func}: internal error (panic caught)"));
            std::ptr::null_mut()
        }
    }
}

/// Free an instance; a null, freed or foreign handle is ignored (it is not registered, so
/// nothing is read through it).
pub(crate) fn free(c: *mut c_void, version: Version) {
    // SAFETY: see `instance`.
    let Some(inst) = (unsafe { instance(c) }) else { return };
    if inst.version != version {
        inst.log_error(&format!(
            "{}FreeInstance: the instance was made by the other FMI version's functions; not freed",
            version.prefix()
        ));
        return;
    }
    if INSTANCES.remove(c) {
        let _ = catch_unwind(AssertUnwindSafe(|| {
            inst.log_call(&format!("{}FreeInstance", version.prefix()));
            // SAFETY: the handle came from Box::into_raw in `instantiate` and was live until
            // `remove` unregistered it just now.
            drop(unsafe { Box::from_raw(c as *mut Instance) });
        }));
    }
}

/// The instance behind a handle, if the handle is live: returned by an instantiate function
/// and not yet freed. Anything else (null, freed, a pointer to something else) is `None`,
/// decided from the registry alone.
unsafe fn instance<'a>(c: *mut c_void) -> Option<&'a mut Instance> {
    // SAFETY: a registered handle points to a live `Instance` (FMI forbids concurrent calls
    // on one instance, so no other reference to it is in use).
    INSTANCES.contains(c).then(|| unsafe { &mut *(c as *mut Instance) })
}

/// Common frame of every instance function: check the handle, the version, the interface
/// and the state, run `body` catching panics, and turn an `Err` into the error status with a
/// message naming `func` and the state (the instance then enters the error state).
pub(crate) fn entry(
    c: *mut c_void,
    version: Version,
    func: &'static str,
    api: Api,
    allowed: u32,
    body: impl FnOnce(&mut Instance) -> Result<c_int, String>,
) -> c_int {
    // SAFETY: see `instance`.
    let Some(inst) = (unsafe { instance(c) }) else { return ERROR };
    if inst.version != version {
        // Not ours to put into the error state: the handle belongs to the other ABI.
        inst.log_error(&format!("{func}: the instance was made by the {} functions", inst.version.prefix()));
        return ERROR;
    }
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
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: size_t, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(format!("{what} is a null pointer"));
    }
    // SAFETY: the host passes an array of n elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A slice from a C array, or an error naming the argument.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: size_t, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(format!("{what} is a null pointer"));
    }
    // SAFETY: the host passes an array of n elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// The target of an output pointer, or an error naming the argument.
pub(crate) unsafe fn out_ptr<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T, String> {
    if p.is_null() {
        return Err(format!("{what} is a null pointer"));
    }
    // SAFETY: non-null pointer to a host-owned T.
    Ok(unsafe { &mut *p })
}

/// A C string argument, or an error naming it.
pub(crate) fn c_str_arg(p: *const c_char, what: &str) -> Result<String, String> {
    if p.is_null() {
        return Err(format!("{what} is a null pointer"));
    }
    // SAFETY: a non-null C string from the host.
    Ok(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// Check debug-logging categories (each must be one the model description declares).
pub(crate) fn check_categories(categories: &[*const c_char]) -> Result<(), String> {
    for &cat in categories {
        let name = c_str_arg(cat, "a category")?;
        if !["logStatusError", "logCalls"].contains(&name.as_str()) {
            return Err(format!("unknown log category {name:?}"));
        }
    }
    Ok(())
}

/// A get or set of a variable type the model does not have (all its variables are reals):
/// an empty request succeeds, any value reference is unknown.
pub(crate) fn no_variables_of_type(type_name: &str, vrs: &[u32]) -> Result<c_int, String> {
    match vrs.first() {
        Some(v) => Err(format!("unknown {type_name} value reference {v} (the model has no {type_name} variables)")),
        None => Ok(OK),
    }
}

/// Set the (scalar) variables `vrs` to `vals` with the causality rules: inputs at any
/// settable state, parameters only before initialization ends, nothing else. Every pair is
/// checked first, so that a rejected call changes nothing; changed start parameters are
/// applied to the states at once.
pub(crate) fn set_reals(inst: &mut Instance, vrs: &[u32], vals: &[f64]) -> Result<(), String> {
    let before_start = matches!(inst.state, State::Instantiated | State::InitializationMode);
    let mut starts = false;
    for (&r, &v) in vrs.iter().zip(vals) {
        let var = inst.model.variable(r).ok_or_else(|| format!("unknown value reference {r}"))?;
        match var.causality {
            Causality::Input => {}
            Causality::Parameter if before_start => {
                starts |= matches!(var.slot, Slot::Parameter(p) if p < inst.model.n_states())
            }
            Causality::Parameter => {
                return Err(format!("{} is a fixed parameter: settable only before initialization ends", var.name));
            }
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
    Ok(())
}

/// The number of continuous states the host passed, checked against the model.
pub(crate) fn check_nx(inst: &Instance, nx: size_t) -> Result<(), String> {
    if nx != inst.model.n_states() {
        return Err(format!("nx = {nx}, but the model has {} continuous states", inst.model.n_states()));
    }
    Ok(())
}

/// A Co-Simulation step from `t` by `h` (the version modules add their out-parameters):
/// `Ok(OK)` when it reached `t + h`; `Ok(DISCARD)` when the internal integrator failed (the
/// state is then the last successful one, logged, and the instance waits in `StepFailed`).
pub(crate) fn do_step(inst: &mut Instance, func: &str, t: f64, h: f64) -> Result<c_int, String> {
    if !t.is_finite() || !(h >= 0.0) || !h.is_finite() {
        return Err(format!(
            "currentCommunicationPoint {t} / communicationStepSize {h} must be finite, the step non-negative"
        ));
    }
    let now = inst.model.time();
    if (t - now).abs() > 1e-9 * now.abs().max(1.0) {
        return Err(format!("currentCommunicationPoint {t} differs from the instance time {now}"));
    }
    inst.model.set_time(t);
    match inst.model.do_step(h) {
        Ok(()) => {
            inst.last_successful_time = t + h;
            inst.last_step_status = OK;
            Ok(OK)
        }
        Err(msg) => {
            inst.log_error(&format!("{func}: step from {t} by {h} discarded: {msg}"));
            inst.last_successful_time = t;
            inst.last_step_status = DISCARD;
            inst.state = State::StepFailed;
            Ok(DISCARD)
        }
    }
}

/// Start time and stop time of an experiment, checked.
pub(crate) fn setup_experiment(
    inst: &mut Instance,
    tolerance: Option<f64>,
    start: f64,
    stop: Option<f64>,
) -> Result<(), String> {
    if let Some(tol) = tolerance {
        if !(tol > 0.0 && tol.is_finite()) {
            return Err(format!("tolerance {tol} is not a positive number"));
        }
    }
    if !start.is_finite() {
        return Err(format!("startTime {start} is not finite"));
    }
    if let Some(stop) = stop {
        if !(stop >= start) {
            return Err(format!("stopTime {stop} is before startTime {start}"));
        }
    }
    inst.model.set_time(start);
    inst.last_successful_time = start;
    Ok(())
}

// ---------------------------------------------------------------------------------------
// FMU state snapshots (an `fmi2FMUstate` / `fmi3FMUState` points to a `Snapshot`)
// ---------------------------------------------------------------------------------------

/// A saved FMU state.
struct Snapshot {
    machine: State,
    last_successful_time: f64,
    model: ModelState,
}

impl Snapshot {
    fn of(inst: &Instance) -> Snapshot {
        Snapshot { machine: inst.state, last_successful_time: inst.last_successful_time, model: inst.model.snapshot() }
    }
    fn to_bytes(&self) -> Vec<u8> {
        let mut b = vec![self.machine as u32 as u8];
        b.extend_from_slice(&self.last_successful_time.to_le_bytes());
        b.extend_from_slice(&self.model.to_bytes());
        b
    }
    fn from_bytes(bytes: &[u8], model: &Model) -> Result<Snapshot, String> {
        if bytes.len() < 9 {
            return Err(format!("serialized FMU state of {} bytes is too short", bytes.len()));
        }
        let machine = State::from_u8(bytes[0]).ok_or("serialized FMU state: bad machine state")?;
        let last = f64::from_le_bytes(bytes[1..9].try_into().map_err(|_| "serialized FMU state: truncated")?);
        let model = ModelState::from_bytes(&bytes[9..], model.layout())?;
        Ok(Snapshot { machine, last_successful_time: last, model })
    }
}

/// The snapshot behind an FMU-state pointer, if it is live (registered in [`STATES`]).
unsafe fn snapshot_ref<'a>(s: *mut c_void) -> Result<&'a mut Snapshot, String> {
    if s.is_null() {
        return Err("FMUstate is null".into());
    }
    if !STATES.contains(s) {
        return Err("FMUstate is not a live FMU state of this FMU (freed, or foreign)".into());
    }
    // SAFETY: a registered state points to a live `Snapshot`.
    Ok(unsafe { &mut *(s as *mut Snapshot) })
}

/// Store `snap` in `*slot`: a new state when it is null, else overwrite the state the host
/// passed back (FMI 2.0 §2.1.8, FMI 3.0 §2.2.6.4).
unsafe fn store(slot: *mut *mut c_void, snap: Snapshot) -> Result<(), String> {
    let slot = unsafe { out_ptr(slot, "FMUstate") }?;
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(snap)) as *mut c_void;
        STATES.insert(*slot);
    } else {
        *unsafe { snapshot_ref(*slot) }? = snap;
    }
    Ok(())
}

/// Get the FMU state into `*slot`.
pub(crate) unsafe fn get_fmu_state(inst: &Instance, slot: *mut *mut c_void) -> Result<(), String> {
    unsafe { store(slot, Snapshot::of(inst)) }
}

/// Restore the FMU state `s`.
pub(crate) unsafe fn set_fmu_state(inst: &mut Instance, s: *mut c_void) -> Result<(), String> {
    let snap = unsafe { snapshot_ref(s) }?;
    inst.model.restore(&snap.model)?;
    inst.state = snap.machine;
    inst.last_successful_time = snap.last_successful_time;
    Ok(())
}

/// Free the FMU state in `*slot` and set it to null (a null state is already free).
pub(crate) unsafe fn free_fmu_state(slot: *mut *mut c_void) -> Result<(), String> {
    let slot = unsafe { out_ptr(slot, "FMUstate") }?;
    if slot.is_null() {
        return Ok(());
    }
    if !STATES.remove(*slot) {
        return Err("FMUstate is not a live FMU state of this FMU (freed, or foreign)".into());
    }
    // SAFETY: the state came from Box::into_raw in `store` and was live until now.
    drop(unsafe { Box::from_raw(*slot as *mut Snapshot) });
    *slot = std::ptr::null_mut();
    Ok(())
}

/// The size of the serialized FMU state `s`, bytes.
pub(crate) unsafe fn serialized_size(s: *mut c_void) -> Result<usize, String> {
    Ok(unsafe { snapshot_ref(s) }?.to_bytes().len())
}

/// Serialize the FMU state `s` into the host's buffer of `size` bytes.
pub(crate) unsafe fn serialize(s: *mut c_void, out: *mut u8, size: size_t) -> Result<(), String> {
    let bytes = unsafe { snapshot_ref(s) }?.to_bytes();
    if size != bytes.len() {
        return Err(format!("size {size} differs from the serialized state size ({})", bytes.len()));
    }
    unsafe { slice_mut(out, size, "serializedState") }?.copy_from_slice(&bytes);
    Ok(())
}

/// Deserialize `size` bytes into the FMU state in `*slot` (new or reused).
pub(crate) unsafe fn deserialize(
    inst: &Instance,
    bytes: *const u8,
    size: size_t,
    slot: *mut *mut c_void,
) -> Result<(), String> {
    let bytes = unsafe { slice(bytes, size, "serializedState") }?;
    let snap = Snapshot::from_bytes(bytes, &inst.model)?;
    unsafe { store(slot, snap) }
}

/// The resource directory of an FMI 3 `resourcePath` (a plain absolute path; a null path
/// is an error: the body lives there).
pub(crate) fn resource_dir(path: *const c_char) -> Result<std::path::PathBuf, String> {
    let p = c_str_arg(path, "resourcePath")?;
    if !Path::new(&p).is_dir() {
        return Err(format!("resourcePath {p:?} is not a directory"));
    }
    Ok(p.into())
}
