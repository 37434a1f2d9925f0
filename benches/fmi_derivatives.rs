//! Cost of the FMI unit on the default scene's rod (47 states): one
//! `fmi2SetContinuousStates` + `fmi2GetDerivatives` (the call pair a Model Exchange host makes
//! per right-hand side), one `fmi2GetReal` of all outputs, and one `fmi2Instantiate` (load and
//! check the reduced body from `resources/`, build the model) + `fmi2FreeInstance`; and the
//! FMI 3 pair `fmi3SetContinuousStates` + `fmi3GetContinuousStateDerivatives` on the same
//! state (the same model core behind the other signatures).
//! Run: `cargo bench --bench fmi_derivatives`.

#[path = "../tests/fmi_common/mod.rs"]
mod fmi_common;

use criterion::{Criterion, criterion_group, criterion_main};
use std::ffi::CString;
use std::hint::black_box;
use std::ptr::null_mut;
use thermoflex::fmi::fmi2::*;
use thermoflex::fmi::fmi3;

fn bench(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("thermoflex-bench-fmi-{}", std::process::id()));
    fmi_common::write_default_resources(&dir);
    let guid = CString::new(thermoflex::fmi::resources::guid(&dir).unwrap()).unwrap();
    let uri = CString::new(format!("file://{}", dir.display())).unwrap();
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    let instantiate = || unsafe {
        fmi2Instantiate(
            c"bench".as_ptr(),
            fmi2ModelExchange,
            guid.as_ptr(),
            uri.as_ptr(),
            &callbacks,
            fmi2False,
            fmi2False,
        )
    };
    let me = instantiate();
    assert!(!me.is_null());
    let model = thermoflex::fmi::core::Model::new(fmi_common::default_body()).unwrap();
    let n = model.n_states();
    let outputs: Vec<u32> = model
        .variables()
        .iter()
        .filter(|v| matches!(v.slot, thermoflex::fmi::core::Slot::Output(_)))
        .map(|v| v.value_reference)
        .collect();
    let hot = model.variables().iter().find(|v| v.name == "patch.hot_band.temperature").unwrap().value_reference;
    unsafe {
        assert_eq!(fmi2SetupExperiment(me, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(me), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(me), fmi2OK);
        let mut info = std::mem::zeroed::<fmi2EventInfo>();
        assert_eq!(fmi2NewDiscreteStates(me, &mut info), fmi2OK);
        assert_eq!(fmi2EnterContinuousTimeMode(me), fmi2OK);
        assert_eq!(fmi2SetReal(me, &hot, 1, &400.0), fmi2OK);
    }
    // A deformed, moving, warm state: every term of the ODE is evaluated.
    let x: Vec<f64> =
        (0..n).map(|i| model.nominals()[i] * (0.3 * (i as f64 * 1.3).sin() + if i == 3 { 1.0 } else { 0.0 })).collect();
    let mut dx = vec![0.0; n];
    c.bench_function("fmi2SetContinuousStates + fmi2GetDerivatives (default rod, 47 states)", |b| {
        b.iter(|| unsafe {
            fmi2SetContinuousStates(me, black_box(x.as_ptr()), n);
            assert_eq!(fmi2GetDerivatives(me, dx.as_mut_ptr(), n), fmi2OK);
            black_box(dx[n - 1])
        })
    });
    let mut out = vec![0.0; outputs.len()];
    c.bench_function("fmi2GetReal of all 41 outputs (default rod)", |b| {
        b.iter(|| unsafe {
            assert_eq!(fmi2GetReal(me, outputs.as_ptr(), outputs.len(), out.as_mut_ptr()), fmi2OK);
            black_box(out[0])
        })
    });
    unsafe { fmi2FreeInstance(me) };
    let path = CString::new(format!("{}/", dir.display())).unwrap();
    let me3 = unsafe {
        fmi3::fmi3InstantiateModelExchange(
            c"bench3".as_ptr(),
            guid.as_ptr(),
            path.as_ptr(),
            false,
            false,
            null_mut(),
            None,
        )
    };
    assert!(!me3.is_null());
    unsafe {
        assert_eq!(fmi3::fmi3EnterInitializationMode(me3, false, 0.0, 0.0, false, 0.0), fmi3::fmi3OK);
        assert_eq!(fmi3::fmi3ExitInitializationMode(me3), fmi3::fmi3OK);
        assert_eq!(fmi3::fmi3EnterContinuousTimeMode(me3), fmi3::fmi3OK);
        assert_eq!(fmi3::fmi3SetFloat64(me3, &hot, 1, &400.0, 1), fmi3::fmi3OK);
    }
    c.bench_function("fmi3SetContinuousStates + fmi3GetContinuousStateDerivatives (default rod, 47 states)", |b| {
        b.iter(|| unsafe {
            fmi3::fmi3SetContinuousStates(me3, black_box(x.as_ptr()), n);
            assert_eq!(fmi3::fmi3GetContinuousStateDerivatives(me3, dx.as_mut_ptr(), n), fmi3::fmi3OK);
            black_box(dx[n - 1])
        })
    });
    unsafe { fmi3::fmi3FreeInstance(me3) };
    let mut g = c.benchmark_group("instantiate");
    g.sample_size(10);
    g.bench_function("fmi2Instantiate + fmi2FreeInstance (default rod, 1.3 MB body file)", |b| {
        b.iter(|| unsafe {
            let inst = instantiate();
            assert!(!inst.is_null());
            fmi2FreeInstance(inst);
        })
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);
