//! A minimal FMI 2.0 Model Exchange *host*: loads an unpacked FMU's shared library with
//! `libloading` and drives it through the `fmi2…` C symbols, exactly as a third-party tool
//! would (nothing here calls the crate's own ABI functions directly). `thermoflex check`
//! uses it to run the rod FMU in the external crank-slider loop.
//!
//! Scope: Model Exchange, Real variables; the variable names and value references come from
//! the FMU's `modelDescription.xml`.
//!
//! The FMI 2 logger is variadic, which stable Rust cannot define. thermoflex FMUs always log
//! with the format `"%s"` and the message as the one variadic argument, so the host's logger
//! is a non-variadic function taking that argument as a sixth parameter; on the SysV x86-64
//! and AArch64 ABIs the first variadic argument of that kind is passed where the sixth fixed
//! one would be. With other FMUs only the format string is shown.

use super::fmi2::{
    fmi2CallbackFunctions, fmi2Component, fmi2ComponentEnvironment, fmi2EventInfo, fmi2ModelExchange, fmi2OK, fmi2Real,
    fmi2Status, fmi2String, fmi2Type, fmi2ValueReference, fmi2Warning,
};
use libc::{c_char, c_int, c_void, size_t};
use std::collections::HashMap;
use std::ffi::{CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// Why the host could not load or drive an FMU; each names the file or the FMI call.
#[derive(Debug, thiserror::Error)]
pub enum HostError {
    #[error("{path}: {msg}")]
    File { path: PathBuf, msg: String },
    #[error("{library}: cannot load: {source}")]
    Load { library: PathBuf, source: libloading::Error },
    #[error("{library}: symbol {symbol} missing: {source}")]
    Symbol { library: PathBuf, symbol: &'static str, source: libloading::Error },
    #[error("{call} returned status {status}{log}")]
    Call { call: &'static str, status: fmi2Status, log: String },
    #[error("modelDescription.xml has no variable named `{0}`")]
    Unknown(String),
}

/// Unpack an `.fmu` (a zip archive) into `dir`.
pub fn unpack(fmu: &Path, dir: &Path) -> Result<(), HostError> {
    let err = |msg: String| HostError::File { path: fmu.to_path_buf(), msg };
    let f = std::fs::File::open(fmu).map_err(|e| err(e.to_string()))?;
    let mut z = zip::ZipArchive::new(f).map_err(|e| err(format!("not a zip archive: {e}")))?;
    z.extract(dir).map_err(|e| err(format!("extracting into {}: {e}", dir.display())))
}

/// What the host needs from `modelDescription.xml`.
#[derive(Clone, Debug)]
pub struct Description {
    pub guid: String,
    /// The Model Exchange model identifier (the library's file name without `.so`).
    pub model_identifier: String,
    /// Value reference of each (Real) variable, by name.
    pub value_references: HashMap<String, u32>,
    /// Number of continuous states (the `der(…)` variables).
    pub n_states: usize,
    /// Name of continuous state i, in state-vector order (the order of `<Derivatives>`
    /// is the state order; the `der(x)` names give x).
    pub state_names: Vec<String>,
}

impl Description {
    /// Parse the `modelDescription.xml` of an unpacked FMU.
    pub fn read(unzipped: &Path) -> Result<Description, HostError> {
        let path = unzipped.join("modelDescription.xml");
        let err = |msg: String| HostError::File { path: path.clone(), msg };
        let text = std::fs::read_to_string(&path).map_err(|e| err(e.to_string()))?;
        let mut reader = quick_xml::Reader::from_str(&text);
        let (mut guid, mut ident) = (None, None);
        let mut vrs = HashMap::new();
        let mut by_index: Vec<String> = Vec::new();
        let mut derivative_indices = Vec::new();
        let mut in_derivatives = false;
        loop {
            use quick_xml::events::Event;
            let ev = reader.read_event().map_err(|e| err(format!("XML: {e}")))?;
            match &ev {
                Event::Start(e) | Event::Empty(e) => {
                    let attr = |key: &[u8]| -> Option<String> {
                        e.attributes()
                            .filter_map(Result::ok)
                            .find(|a| a.key.as_ref() == key)
                            .and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()))
                    };
                    match e.name().as_ref() {
                        b"fmiModelDescription" => guid = attr(b"guid"),
                        b"ModelExchange" => ident = attr(b"modelIdentifier"),
                        b"ScalarVariable" => {
                            let name = attr(b"name").ok_or_else(|| err("a ScalarVariable has no name".into()))?;
                            let vr = attr(b"valueReference")
                                .and_then(|v| v.parse::<u32>().ok())
                                .ok_or_else(|| err(format!("variable `{name}` has no valid valueReference")))?;
                            vrs.insert(name.clone(), vr);
                            by_index.push(name);
                        }
                        b"Derivatives" => in_derivatives = matches!(ev, Event::Start(_)),
                        b"Unknown" if in_derivatives => {
                            let i = attr(b"index")
                                .and_then(|v| v.parse::<usize>().ok())
                                .ok_or_else(|| err("a Derivatives/Unknown has no valid index".into()))?;
                            derivative_indices.push(i);
                        }
                        _ => {}
                    }
                }
                Event::End(e) if e.name().as_ref() == b"Derivatives" => in_derivatives = false,
                Event::Eof => break,
                _ => {}
            }
        }
        let guid = guid.ok_or_else(|| err("no guid attribute".into()))?;
        let model_identifier =
            ident.ok_or_else(|| err("no ModelExchange element (not a Model Exchange FMU)".into()))?;
        let mut state_names = Vec::new();
        for i in &derivative_indices {
            let der =
                by_index.get(i.wrapping_sub(1)).ok_or_else(|| err(format!("derivative index {i} out of range")))?;
            let state = der
                .strip_prefix("der(")
                .and_then(|s| s.strip_suffix(')'))
                .ok_or_else(|| err(format!("derivative `{der}` is not named der(<state>)")))?;
            state_names.push(state.to_string());
        }
        Ok(Description { guid, model_identifier, value_references: vrs, n_states: state_names.len(), state_names })
    }

    /// Value reference of the variable `name`.
    pub fn vr(&self, name: &str) -> Result<u32, HostError> {
        self.value_references.get(name).copied().ok_or_else(|| HostError::Unknown(name.to_string()))
    }
}

type FnInstantiate = unsafe extern "C" fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    c_int,
    c_int,
) -> fmi2Component;
type FnComponent = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
type FnFree = unsafe extern "C" fn(fmi2Component);
type FnSetup = unsafe extern "C" fn(fmi2Component, c_int, fmi2Real, fmi2Real, c_int, fmi2Real) -> fmi2Status;
type FnGetReal = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, size_t, *mut fmi2Real) -> fmi2Status;
type FnSetReal = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, size_t, *const fmi2Real) -> fmi2Status;
type FnNewDiscrete = unsafe extern "C" fn(fmi2Component, *mut fmi2EventInfo) -> fmi2Status;
type FnCompleted = unsafe extern "C" fn(fmi2Component, c_int, *mut c_int, *mut c_int) -> fmi2Status;
type FnSetTime = unsafe extern "C" fn(fmi2Component, fmi2Real) -> fmi2Status;
type FnSetStates = unsafe extern "C" fn(fmi2Component, *const fmi2Real, size_t) -> fmi2Status;
type FnGetVector = unsafe extern "C" fn(fmi2Component, *mut fmi2Real, size_t) -> fmi2Status;

/// The fmi2 entry points this host calls, resolved once.
struct Functions {
    instantiate: FnInstantiate,
    free_instance: FnFree,
    setup_experiment: FnSetup,
    enter_initialization_mode: FnComponent,
    exit_initialization_mode: FnComponent,
    new_discrete_states: FnNewDiscrete,
    enter_continuous_time_mode: FnComponent,
    terminate: FnComponent,
    get_real: FnGetReal,
    set_real: FnSetReal,
    set_time: FnSetTime,
    set_continuous_states: FnSetStates,
    get_continuous_states: FnGetVector,
    get_derivatives: FnGetVector,
    get_nominals: FnGetVector,
    completed_integrator_step: FnCompleted,
}

/// The messages the FMU logged (shared with the logger callback through the environment
/// pointer).
type Log = Arc<Mutex<Vec<String>>>;

unsafe extern "C" fn logger(
    env: fmi2ComponentEnvironment,
    _instance: fmi2String,
    status: fmi2Status,
    _category: fmi2String,
    format: fmi2String,
    message: *const c_char,
) {
    // SAFETY: env is the `Mutex` the host registered (it outlives the instance); the
    // strings are NUL-terminated C strings from the FMU, valid for the call.
    let text = unsafe {
        let fmt = if format.is_null() { String::new() } else { CStr::from_ptr(format).to_string_lossy().into_owned() };
        if fmt == "%s" && !message.is_null() { CStr::from_ptr(message).to_string_lossy().into_owned() } else { fmt }
    };
    if let Some(log) = unsafe { (env as *const Mutex<Vec<String>>).as_ref() } {
        if let Ok(mut l) = log.lock() {
            l.push(format!("[status {status}] {text}"));
        }
    }
}

unsafe extern "C" fn allocate(n: size_t, size: size_t) -> *mut c_void {
    unsafe { libc::calloc(n, size) }
}
unsafe extern "C" fn release(p: *mut c_void) {
    unsafe { libc::free(p) }
}

/// One Model Exchange instance of an unpacked FMU, loaded from its shared library.
pub struct ModelExchange {
    // Field order matters for drop: the instance is freed (in `Drop`) before the library
    // is unloaded.
    component: fmi2Component,
    fns: Functions,
    log: Log,
    _callbacks: Box<fmi2CallbackFunctions>,
    _library: libloading::Library,
    pub description: Description,
    n_x: usize,
}

impl ModelExchange {
    /// Load `binaries/linux64/<modelIdentifier>.so` of the FMU unpacked at `unzipped` and
    /// instantiate it for Model Exchange.
    pub fn instantiate(unzipped: &Path, instance_name: &str) -> Result<ModelExchange, HostError> {
        let description = Description::read(unzipped)?;
        let library_path =
            unzipped.join("binaries").join("linux64").join(format!("{}.so", description.model_identifier));
        // SAFETY: loading an FMU library runs its initialisers; that is what an FMU is for.
        let library = unsafe { libloading::Library::new(&library_path) }
            .map_err(|source| HostError::Load { library: library_path.clone(), source })?;
        macro_rules! sym {
            ($name:literal) => {{
                // SAFETY: the FMI 2 standard fixes each symbol's C signature, mirrored by the
                // function-pointer types above.
                let s = unsafe { library.get(concat!($name, "\0").as_bytes()) }
                    .map_err(|source| HostError::Symbol { library: library_path.clone(), symbol: $name, source })?;
                *s
            }};
        }
        let fns = Functions {
            instantiate: sym!("fmi2Instantiate"),
            free_instance: sym!("fmi2FreeInstance"),
            setup_experiment: sym!("fmi2SetupExperiment"),
            enter_initialization_mode: sym!("fmi2EnterInitializationMode"),
            exit_initialization_mode: sym!("fmi2ExitInitializationMode"),
            new_discrete_states: sym!("fmi2NewDiscreteStates"),
            enter_continuous_time_mode: sym!("fmi2EnterContinuousTimeMode"),
            terminate: sym!("fmi2Terminate"),
            get_real: sym!("fmi2GetReal"),
            set_real: sym!("fmi2SetReal"),
            set_time: sym!("fmi2SetTime"),
            set_continuous_states: sym!("fmi2SetContinuousStates"),
            get_continuous_states: sym!("fmi2GetContinuousStates"),
            get_derivatives: sym!("fmi2GetDerivatives"),
            get_nominals: sym!("fmi2GetNominalsOfContinuousStates"),
            completed_integrator_step: sym!("fmi2CompletedIntegratorStep"),
        };
        let log: Log = Arc::new(Mutex::new(Vec::new()));
        // SAFETY (transmute): a non-variadic function used as the variadic logger, see the
        // module documentation.
        let logger_ptr = unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(
                    fmi2ComponentEnvironment,
                    fmi2String,
                    fmi2Status,
                    fmi2String,
                    fmi2String,
                    *const c_char,
                ),
                unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...),
            >(logger)
        };
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(logger_ptr),
            allocateMemory: Some(allocate),
            freeMemory: Some(release),
            stepFinished: None,
            componentEnvironment: Arc::as_ptr(&log) as *mut c_void,
        });
        let file_err = |msg: String| HostError::File { path: unzipped.to_path_buf(), msg };
        let abs =
            std::fs::canonicalize(unzipped.join("resources")).map_err(|e| file_err(format!("resources/: {e}")))?;
        let location = CString::new(format!("file://{}", abs.display())).map_err(|e| file_err(e.to_string()))?;
        let name = CString::new(instance_name).map_err(|e| file_err(e.to_string()))?;
        let guid = CString::new(description.guid.clone()).map_err(|e| file_err(e.to_string()))?;
        // SAFETY: all pointers are valid NUL-terminated strings / a live callback struct.
        let component = unsafe {
            (fns.instantiate)(name.as_ptr(), fmi2ModelExchange, guid.as_ptr(), location.as_ptr(), &*callbacks, 0, 0)
        };
        let n_x = description.n_states;
        let me = ModelExchange { component, fns, log, _callbacks: callbacks, _library: library, description, n_x };
        if me.component.is_null() {
            return Err(HostError::Call { call: "fmi2Instantiate", status: -1, log: me.log_tail() });
        }
        Ok(me)
    }

    /// The last messages the FMU logged, for error reports.
    fn log_tail(&self) -> String {
        let l = self.log.lock().map(|l| l.clone()).unwrap_or_default();
        if l.is_empty() { String::new() } else { format!(": {}", l[l.len().saturating_sub(3)..].join("; ")) }
    }

    /// All messages logged so far.
    pub fn messages(&self) -> Vec<String> {
        self.log.lock().map(|l| l.clone()).unwrap_or_default()
    }

    fn check(&self, call: &'static str, status: fmi2Status) -> Result<(), HostError> {
        if status == fmi2OK || status == fmi2Warning {
            Ok(())
        } else {
            Err(HostError::Call { call, status, log: self.log_tail() })
        }
    }

    pub fn n_states(&self) -> usize {
        self.n_x
    }

    /// Value reference of `name` (see [`Description::vr`]).
    pub fn vr(&self, name: &str) -> Result<u32, HostError> {
        self.description.vr(name)
    }

    pub fn setup_experiment(&mut self, start: f64) -> Result<(), HostError> {
        // SAFETY: live component (all calls below: the component is valid until Drop).
        let s = unsafe { (self.fns.setup_experiment)(self.component, 0, 0.0, start, 0, 0.0) };
        self.check("fmi2SetupExperiment", s)
    }
    pub fn enter_initialization_mode(&mut self) -> Result<(), HostError> {
        let s = unsafe { (self.fns.enter_initialization_mode)(self.component) };
        self.check("fmi2EnterInitializationMode", s)
    }
    /// Leave initialization, run the (empty) event iteration and enter continuous-time mode.
    pub fn exit_initialization_mode(&mut self) -> Result<(), HostError> {
        let s = unsafe { (self.fns.exit_initialization_mode)(self.component) };
        self.check("fmi2ExitInitializationMode", s)?;
        let mut info = fmi2EventInfo {
            newDiscreteStatesNeeded: 1,
            terminateSimulation: 0,
            nominalsOfContinuousStatesChanged: 0,
            valuesOfContinuousStatesChanged: 0,
            nextEventTimeDefined: 0,
            nextEventTime: 0.0,
        };
        while info.newDiscreteStatesNeeded != 0 {
            let s = unsafe { (self.fns.new_discrete_states)(self.component, &mut info) };
            self.check("fmi2NewDiscreteStates", s)?;
            if info.terminateSimulation != 0 {
                return Err(HostError::Call {
                    call: "fmi2NewDiscreteStates (terminateSimulation)",
                    status: s,
                    log: self.log_tail(),
                });
            }
        }
        let s = unsafe { (self.fns.enter_continuous_time_mode)(self.component) };
        self.check("fmi2EnterContinuousTimeMode", s)
    }
    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), HostError> {
        assert_eq!(vrs.len(), values.len(), "one value per value reference");
        let s = unsafe { (self.fns.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check("fmi2SetReal", s)
    }
    pub fn get_reals(&self, vrs: &[u32], values: &mut [f64]) -> Result<(), HostError> {
        assert_eq!(vrs.len(), values.len(), "one value per value reference");
        let s = unsafe { (self.fns.get_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        self.check("fmi2GetReal", s)
    }
    pub fn set_time(&mut self, t: f64) -> Result<(), HostError> {
        let s = unsafe { (self.fns.set_time)(self.component, t) };
        self.check("fmi2SetTime", s)
    }
    pub fn set_states(&mut self, x: &[f64]) -> Result<(), HostError> {
        assert_eq!(x.len(), self.n_x, "state vector length");
        let s = unsafe { (self.fns.set_continuous_states)(self.component, x.as_ptr(), x.len()) };
        self.check("fmi2SetContinuousStates", s)
    }
    pub fn states(&self) -> Result<Vec<f64>, HostError> {
        let mut x = vec![0.0; self.n_x];
        let s = unsafe { (self.fns.get_continuous_states)(self.component, x.as_mut_ptr(), x.len()) };
        self.check("fmi2GetContinuousStates", s).map(|_| x)
    }
    pub fn nominals(&self) -> Result<Vec<f64>, HostError> {
        let mut x = vec![0.0; self.n_x];
        let s = unsafe { (self.fns.get_nominals)(self.component, x.as_mut_ptr(), x.len()) };
        self.check("fmi2GetNominalsOfContinuousStates", s).map(|_| x)
    }
    pub fn derivatives(&self, dx: &mut [f64]) -> Result<(), HostError> {
        assert_eq!(dx.len(), self.n_x, "derivative vector length");
        let s = unsafe { (self.fns.get_derivatives)(self.component, dx.as_mut_ptr(), dx.len()) };
        self.check("fmi2GetDerivatives", s)
    }
    /// Tell the FMU an integrator step is complete; errors if it asks for an event or to
    /// terminate (a thermoflex body has neither).
    pub fn completed_integrator_step(&mut self) -> Result<(), HostError> {
        let (mut event, mut term) = (0, 0);
        let s = unsafe { (self.fns.completed_integrator_step)(self.component, 1, &mut event, &mut term) };
        self.check("fmi2CompletedIntegratorStep", s)?;
        if event != 0 || term != 0 {
            return Err(HostError::Call {
                call: "fmi2CompletedIntegratorStep (event or terminate requested)",
                status: s,
                log: self.log_tail(),
            });
        }
        Ok(())
    }
    pub fn terminate(&mut self) -> Result<(), HostError> {
        let s = unsafe { (self.fns.terminate)(self.component) };
        self.check("fmi2Terminate", s)
    }
}

impl Drop for ModelExchange {
    fn drop(&mut self) {
        // SAFETY: the component came from fmi2Instantiate and is freed once; the library
        // (a later field) is still loaded.
        unsafe { (self.fns.free_instance)(self.component) };
    }
}
