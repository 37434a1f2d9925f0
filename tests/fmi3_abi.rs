//! The FMI 3.0 C ABI called directly from Rust, for what fmpy does not reach
//! (tests/python/test_fmi3.py covers the rest): a handle of one FMI version is refused by
//! the other's functions, and instantiation refuses what the FMU does not offer, each with
//! a log message.

use libc::{c_char, c_int, c_void};
use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;
use thermoflex::fmi::fmi2;
use thermoflex::fmi::fmi3::*;
use thermoflex::fmi::resources::guid;

use crate::fmi_common;

unsafe extern "C" fn log_message(env: *mut c_void, _status: c_int, _category: *const c_char, message: *const c_char) {
    let log = unsafe { &*(env as *const Mutex<Vec<String>>) };
    log.lock().unwrap().push(unsafe { CStr::from_ptr(message) }.to_string_lossy().into_owned());
}

struct Resources {
    dir: std::path::PathBuf,
    path: CString,
    token: CString,
}

impl Resources {
    fn new() -> Resources {
        let dir = std::env::temp_dir().join(format!("thermoflex-fmi3-abi-{}", std::process::id()));
        fmi_common::write_default_resources(&dir);
        let token = CString::new(guid(&dir).unwrap()).unwrap();
        let path = CString::new(format!("{}/", dir.display())).unwrap();
        Resources { dir, path, token }
    }
}

impl Drop for Resources {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn last(log: &Mutex<Vec<String>>) -> String {
    log.lock().unwrap().last().cloned().unwrap_or_default()
}

#[test]
fn versions_do_not_mix_and_unsupported_instantiations_are_refused() {
    let r = Resources::new();
    let log = Box::new(Mutex::new(Vec::<String>::new()));
    let env = &*log as *const _ as *mut c_void;
    unsafe {
        let me = fmi3InstantiateModelExchange(
            c"me".as_ptr(),
            r.token.as_ptr(),
            r.path.as_ptr(),
            false,
            false,
            env,
            Some(log_message),
        );
        assert!(!me.is_null(), "{:?}", log.lock().unwrap());
        // An FMI 2 function on an FMI 3 instance: refused, and the instance is not harmed.
        let mut v = [0.0];
        let vr = [0u32];
        assert_eq!(fmi2::fmi2GetReal(me, vr.as_ptr(), 1, v.as_mut_ptr()), fmi2::fmi2Error);
        assert!(last(&log).contains("made by the fmi3 functions"), "{}", last(&log));
        assert_eq!(fmi3EnterInitializationMode(me, false, 0.0, 0.0, false, 0.0), fmi3OK);
        assert_eq!(fmi3ExitInitializationMode(me), fmi3OK);
        let mut n = 0usize;
        assert_eq!(fmi3GetNumberOfContinuousStates(me, &mut n), fmi3OK);
        // R, θ (4), ω, v and p_f, ṗ_f, and the thermal states.
        let rb = fmi_common::default_body();
        assert_eq!(n, 3 + 4 + 3 + 3 + 2 * rb.n_f + rb.n_t - rb.n_t_inputs);
        // Illegal order: a state function in Event Mode names the function and the state.
        let x = vec![0.0; n];
        assert_eq!(fmi3SetContinuousStates(me, x.as_ptr(), n), fmi3Error);
        let m = last(&log);
        assert!(m.contains("fmi3SetContinuousStates") && m.contains("EventMode"), "{m}");
        // fmi2FreeInstance does not free an FMI 3 instance.
        fmi2::fmi2FreeInstance(me);
        assert!(last(&log).contains("not freed"), "{}", last(&log));
        assert_eq!(fmi3Reset(me), fmi3OK);
        fmi3FreeInstance(me);

        // Wrong token, missing resource path, event mode, scheduled execution: null + message.
        let bad = fmi3InstantiateModelExchange(
            c"x".as_ptr(),
            c"{0}".as_ptr(),
            r.path.as_ptr(),
            false,
            false,
            env,
            Some(log_message),
        );
        assert!(bad.is_null());
        assert!(last(&log).contains("instantiationToken {0} does not match"), "{}", last(&log));
        let bad =
            fmi3InstantiateModelExchange(c"x".as_ptr(), r.token.as_ptr(), null(), false, false, env, Some(log_message));
        assert!(bad.is_null());
        assert!(last(&log).contains("resourcePath is a null pointer"), "{}", last(&log));
        let bad = fmi3InstantiateCoSimulation(
            c"x".as_ptr(),
            r.token.as_ptr(),
            r.path.as_ptr(),
            false,
            false,
            true,
            false,
            null(),
            0,
            env,
            Some(log_message),
            None,
        );
        assert!(bad.is_null());
        assert!(last(&log).contains("no event mode"), "{}", last(&log));
        let bad = fmi3InstantiateScheduledExecution(
            c"x".as_ptr(),
            r.token.as_ptr(),
            r.path.as_ptr(),
            false,
            false,
            env,
            Some(log_message),
            None,
            None,
            None,
        );
        assert!(bad.is_null());
        assert!(last(&log).contains("not supported"), "{}", last(&log));
        // A null handle fails quietly.
        assert_eq!(fmi3Terminate(null_mut()), fmi3Error);
        fmi3FreeInstance(null_mut());
    }
}
