//! The committed C header is current, and the library exports every FMI 2.0 function.

#[allow(dead_code)]
#[path = "../build.rs"]
mod build_script;

use std::path::Path;

/// The 44 functions of the FMI 2.0 standard (fmpy refuses a library that lacks any one).
const FMI2_FUNCTIONS: [&str; 44] = [
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate", "fmi2FreeInstance",
    "fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset",
    "fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger",
    "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate", "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode", "fmi2NewDiscreteStates", "fmi2EnterContinuousTimeMode", "fmi2CompletedIntegratorStep",
    "fmi2SetTime", "fmi2SetContinuousStates", "fmi2GetDerivatives", "fmi2GetEventIndicators", "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates", "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives", "fmi2DoStep",
    "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

#[test]
fn committed_header_is_current() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = build_script::generate_header(dir).expect("cbindgen generates the header");
    let tmp = std::env::temp_dir().join(format!("thermoflex-header-{}.h", std::process::id()));
    std::fs::write(&tmp, &text).unwrap();
    let fresh = std::fs::read_to_string(&tmp).unwrap();
    let _ = std::fs::remove_file(&tmp);
    let committed = std::fs::read_to_string(dir.join("include/thermoflex.h")).expect("include/thermoflex.h exists");
    assert!(fresh == committed, "include/thermoflex.h is stale: run `cargo build` and commit it");
    for f in FMI2_FUNCTIONS {
        assert!(committed.contains(&format!("{f}(")), "{f} is not declared in the header");
    }
}

#[test]
fn library_exports_all_fmi2_functions() {
    let lib = thermoflex::fmi::package::find_library().expect("libthermoflex.so next to the test binary");
    // SAFETY: loading our own cdylib (its initialisers are Rust's, side-effect free).
    let lib = unsafe { libloading::Library::new(&lib) }.expect("dlopen libthermoflex.so");
    for f in FMI2_FUNCTIONS {
        // SAFETY: only the symbol's presence is checked; nothing is called.
        let sym = unsafe { lib.get::<*const ()>(f.as_bytes()) };
        assert!(sym.is_ok(), "{f} is not exported");
    }
}
