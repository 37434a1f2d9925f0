//! The FMI model core over the default scene's reduced rod: variable table, nominals, the
//! mapping of FMI inputs onto `body::FreeBody` (no ODE of its own), rest, heating,
//! conservation of momentum under the Co-Simulation integrator, directional derivatives,
//! snapshots and the model description.

use crate::fmi_common;

use fmi_common::default_body;
use nalgebra::{UnitQuaternion, Vector3};
use thermoflex::fmi::core::{BODY_OUTPUTS, Layout, Model, ModelState, OUTPUTS_PER_MARKER, Slot};
use thermoflex::fmi::description::model_description;

fn rod() -> Model {
    Model::new(default_body()).unwrap()
}

fn vr(m: &Model, name: &str) -> u32 {
    m.variables().iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no variable {name}")).value_reference
}

const T_REF: f64 = 293.15;

#[test]
fn variable_table_is_consistent() {
    let m = rod();
    let rb = default_body();
    let l = *m.layout();
    assert_eq!((l.n_f, l.n_markers, l.n_patches), (rb.n_f, 2, 3));
    assert_eq!(l.n_z, rb.n_t - rb.n_t_inputs);
    assert_eq!(m.n_states(), 13 + 2 * l.n_f + l.n_z);
    let mut names = std::collections::HashSet::new();
    for (i, v) in m.variables().iter().enumerate() {
        assert_eq!(v.value_reference as usize, i);
        assert!(names.insert(v.name.clone()), "duplicate {}", v.name);
    }
    let states = m.variables().iter().filter(|v| matches!(v.slot, Slot::State(_))).count();
    let ders = m.variables().iter().filter(|v| matches!(v.slot, Slot::Derivative(_))).count();
    assert_eq!((states, ders), (m.n_states(), m.n_states()));
    // The names another host relies on (modelDescription/README.md).
    for n in [
        "marker[1].force[1]",
        "marker[2].moment[3]",
        "patch.hot_band.temperature",
        "patch.air_left.ambient",
        "patch.air_right.ambient",
        "body.midspan_deflection[1]",
        "body.midspan_deflection[2]",
        "body.elongation",
        "body.T_max",
        "body.T_mean",
        "z[1]",
        "z0[1]",
        "solver.step",
        "marker[2].position[1]",
    ] {
        vr(&m, n);
    }
    // Absolute temperature inputs start at T_ref.
    assert_eq!(m.get_real(vr(&m, "patch.hot_band.temperature")).unwrap(), T_REF);
    assert_eq!(m.get_real(vr(&m, "patch.air_left.ambient")).unwrap(), T_REF);
}

#[test]
fn nominals_are_positive_and_thermal_ones_mean_ten_kelvin() {
    let m = rod();
    let rb = default_body();
    assert!(m.nominals().iter().all(|n| *n > 0.0 && n.is_finite()));
    let z0 = m.layout().z0();
    for i in 0..m.layout().n_z {
        // Nominal z_i times the peak of its temperature field is 10 K (to round-off).
        let peak = rb.field.temperature.column(i).amax();
        assert!((m.nominals()[z0 + i] * peak - 10.0).abs() < 1e-12, "z[{}]", i + 1);
    }
}

#[test]
fn derivatives_are_those_of_the_free_body() {
    // The core only maps variables: its ẋ must equal FreeBody::derivatives for the same
    // state and the converted inputs, bit for bit.
    let mut m = rod();
    let l = *m.layout();
    let mut x = m.states().to_vec();
    for (i, v) in x.iter_mut().enumerate() {
        *v += 0.3 * m.nominals()[i] * ((i as f64 * 1.7).sin());
    }
    m.set_states(&x).unwrap();
    m.set_real(vr(&m, "marker[2].force[2]"), 3.0).unwrap();
    m.set_real(vr(&m, "marker[1].moment[1]"), 0.2).unwrap();
    m.set_real(vr(&m, "patch.hot_band.temperature"), 400.0).unwrap();
    m.set_real(vr(&m, "patch.air_right.ambient"), 250.0).unwrap();
    let mut d = vec![0.0; l.n_x()];
    m.derivatives(&mut d).unwrap();
    let fb = m.free_body();
    let mut u = fb.zero_inputs();
    u.forces[1] = Vector3::new(0.0, 3.0, 0.0);
    u.moments[0] = Vector3::new(0.2, 0.0, 0.0);
    u.thermal.patch_temperature_rise[0] = 400.0 - T_REF;
    u.thermal.ambient_rise[1] = 250.0 - T_REF;
    u.gravity = Vector3::new(0.0, 0.0, -9.81);
    let want = fb.derivatives(0.0, &x, &u).unwrap();
    assert_eq!(d.as_slice(), want.as_slice());
}

#[test]
fn at_rest_at_reference_temperature_stays_at_rest() {
    let mut m = rod();
    m.apply_start_values();
    let x0 = m.states().to_vec();
    let mut d = vec![0.0; m.n_states()];
    m.derivatives(&mut d).unwrap();
    assert!(d.iter().all(|v| *v == 0.0), "ẋ at rest: {d:?}");
    m.do_step(0.02).unwrap();
    assert_eq!(m.states(), x0.as_slice());
    let l = *m.layout();
    let o = l.o_body0() as u32;
    let first_out = m.variables().iter().position(|v| v.slot == Slot::Output(0)).unwrap() as u32;
    let base = first_out + o;
    let get = |k: u32| m.get_real(base + k).unwrap();
    assert_eq!((get(0), get(1), get(2)), (0.0, 0.0, 0.0));
    assert!((get(3) - T_REF).abs() < 1e-9 && (get(4) - T_REF).abs() < 1e-9);
    assert_eq!(BODY_OUTPUTS, 5);
    assert_eq!(m.layout().n_outputs(), 2 * OUTPUTS_PER_MARKER + BODY_OUTPUTS);
}

#[test]
fn heating_the_band_lengthens_the_rod_within_the_uniform_bound() {
    // Band at T_ref + 100 K. Every nodal rise lies in [0, 100] K (maximum principle, up
    // to the reduced basis' small over/undershoot), so 0 < ΔL < α L 100 K = 3.6e-4 m, the
    // elongation of the whole rod uniformly at +100 K.
    let mut m = rod();
    m.apply_start_values();
    m.set_real(vr(&m, "patch.hot_band.temperature"), T_REF + 100.0).unwrap();
    let el = vr(&m, "body.elongation");
    let mut last = 0.0;
    for k in 0..5 {
        m.do_step(0.01).unwrap();
        let e = m.get_real(el).unwrap();
        assert!(e > last, "elongation must grow while heat flows in: step {k}, {e:e} after {last:e}");
        last = e;
    }
    assert!(last < 1.2e-5 * 0.3 * 100.0, "elongation {last:e} beyond the uniform bound");
    let t_max = m.get_real(vr(&m, "body.T_max")).unwrap();
    let t_mean = m.get_real(vr(&m, "body.T_mean")).unwrap();
    // The patch nodes sit at the prescribed 393.15 K; the basis may overshoot by a few K.
    assert!((t_max - (T_REF + 100.0)).abs() < 5.0, "T_max = {t_max}");
    assert!(t_mean > T_REF && t_mean < T_REF + 100.0, "T_mean = {t_mean}");
    println!("elongation after 0.05 s at +100 K: {last:e} m, T_max {t_max:.2} K, T_mean {t_mean:.3} K");
}

#[test]
fn free_rod_keeps_its_momentum() {
    // Spinning and translating, vibrating, no loads: linear and angular momentum (about the
    // origin) are invariants of the exact flow; SDIRK2 keeps them up to its truncation error.
    let momentum = |m: &Model| {
        let fb = m.free_body();
        let p_t = fb.p_t(m.states(), &fb.zero_inputs().thermal).unwrap();
        fb.body().momentum(&fb.config(m.states(), p_t.as_slice()))
    };
    let run = |h: f64| {
        let mut m = rod();
        for (n, v) in [
            ("R_dot0[1]", 0.5),
            ("R_dot0[2]", -0.2),
            ("omega0[2]", 3.0),
            ("omega0[3]", 20.0),
            ("p_f0[1]", 2.0 * m.nominals()[7]),
        ] {
            m.set_real(vr(&m, n), v).unwrap();
        }
        m.set_real(vr(&m, "solver.step"), h).unwrap();
        m.apply_start_values();
        let (l0, h0) = momentum(&m);
        m.do_step(0.02).unwrap();
        let (l1, h1) = momentum(&m);
        let (el, eh) = ((l1 - l0).norm() / l0.norm(), (h1 - h0).norm() / h0.norm());
        println!("h = {h:e}: relative change over 0.02 s: linear momentum {el:e}, angular momentum {eh:e}");
        (el, eh, m)
    };
    let (el1, eh1, _) = run(2e-4);
    let (el, eh, m) = run(1e-4);
    // The drift is the integrator's: it falls as the step is halved (measured ratios 2.5–3.4
    // depending on the body's modes, not yet asymptotic for the order-2 SDIRK with the
    // stiff interface modes damped by L-stability; 2 is asserted),
    // which a missing ODE term would not do; bounds 3e-4 and 1e-6 are the h = 1e-4 values
    // with margin.
    assert!(el1 / el > 2.0 && eh1 / eh > 2.0, "no convergence: linear {el1:e} → {el:e}, angular {eh1:e} → {eh:e}");
    assert!(el < 3e-4 && eh < 1e-6, "linear {el:e}, angular {eh:e}");
    let theta: Vec<f64> = m.states()[3..7].to_vec();
    let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(theta[0], theta[1], theta[2], theta[3]));
    assert!(q.angle() > 0.1, "the rod has turned");
}

#[test]
fn thermal_directional_derivative_is_the_heat_equation_jacobian() {
    let mut m = rod();
    m.apply_start_values();
    let l = *m.layout();
    let jac = m.free_body().thermal().jacobian().clone();
    let mut out = vec![0.0; l.n_z];
    let unknowns: Vec<u32> = (0..l.n_z).map(|i| vr(&m, &format!("der(z[{}])", i + 1))).collect();
    m.directional_derivative(&unknowns, &[vr(&m, "z[1]")], &[1.0], &mut out).unwrap();
    // Linear rows: central differences are exact to round-off (1e-7 of the largest entry).
    let scale = jac.amax();
    for i in 0..l.n_z {
        assert!((out[i] - jac[(i, 0)]).abs() < 1e-7 * scale, "row {i}: {} vs {}", out[i], jac[(i, 0)]);
    }
    // Parameters are not knowns.
    assert!(m.directional_derivative(&unknowns[..1], &[vr(&m, "solver.step")], &[1.0], &mut out[..1]).is_err());
}

#[test]
fn snapshot_serialization_round_trip_and_rejection() {
    let mut m = rod();
    m.set_real(vr(&m, "p_f0[1]"), m.nominals()[7]).unwrap();
    m.apply_start_values();
    m.set_real(vr(&m, "patch.hot_band.temperature"), 350.0).unwrap();
    m.do_step(0.005).unwrap();
    let bytes = m.snapshot().to_bytes();
    let s = ModelState::from_bytes(&bytes, m.layout()).unwrap();
    assert_eq!(s, m.snapshot());
    assert!(ModelState::from_bytes(&bytes[..bytes.len() - 1], m.layout()).is_err());
    assert!(ModelState::from_bytes(&[0u8; 64], m.layout()).is_err());
    let other = Layout { n_z: m.layout().n_z + 1, ..*m.layout() };
    assert!(ModelState::from_bytes(&bytes, &other).is_err());
}

#[test]
fn bad_values_are_rejected_with_names() {
    let mut m = rod();
    for name in ["marker[1].force[1]", "patch.hot_band.temperature", "patch.air_left.ambient"] {
        for bad in [f64::NAN, f64::INFINITY] {
            let e = m.set_real(vr(&m, name), bad).unwrap_err();
            assert!(e.contains(name) && e.contains("finite"), "{e}");
        }
    }
    let e = m.set_real(vr(&m, "solver.step"), 0.0).unwrap_err();
    assert!(e.contains("positive"), "{e}");
    assert!(m.set_real(vr(&m, "R[1]"), 1.0).unwrap_err().contains("not settable"));
    assert!(m.get_real(123_456).unwrap_err().contains("123456"));
    let mut x = m.states().to_vec();
    x[0] = f64::INFINITY;
    assert!(m.set_states(&x).unwrap_err().contains("R[1]"));
    for i in 1..=4 {
        let r = vr(&m, &format!("theta0[{i}]"));
        m.set_real(r, 0.0).unwrap();
    }
    assert!(m.check_start().is_err());
}

#[test]
fn model_description_is_well_formed_and_complete() {
    let m = rod();
    let xml = model_description(&m, "{guid}", "test<&>", "a \"quoted\" body");
    let mut reader = quick_xml::Reader::from_str(&xml);
    let (mut vars, mut derivs, mut unknowns) = (0, 0, 0);
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Eof) => break,
            Ok(quick_xml::events::Event::Start(e)) | Ok(quick_xml::events::Event::Empty(e)) => {
                match e.name().as_ref() {
                    b"ScalarVariable" => vars += 1,
                    b"Real" => derivs += e.attributes().flatten().filter(|a| a.key.as_ref() == b"derivative").count(),
                    b"Unknown" => unknowns += 1,
                    _ => {}
                }
            }
            Ok(_) => {}
            Err(e) => panic!("model description is not well-formed XML: {e}"),
        }
    }
    assert_eq!(vars, m.variables().len());
    assert_eq!(derivs, m.n_states());
    let n_out = m.layout().n_outputs();
    assert_eq!(unknowns, n_out + m.n_states() + n_out + 2 * m.n_states());
    assert!(xml.contains("test&lt;&amp;&gt;") && xml.contains("a &quot;quoted&quot; body"));
    // No output depends on a force or moment input (no direct feedthrough).
    let forces: Vec<usize> = m
        .variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.name.contains(".force[") || v.name.contains(".moment["))
        .map(|(i, _)| i + 1)
        .collect();
    let outputs = xml.split("<Outputs>").nth(1).unwrap().split("</Outputs>").next().unwrap();
    for line in outputs.lines().filter(|l| l.contains("dependencies")) {
        let deps = line.split("dependencies=\"").nth(1).unwrap().split('"').next().unwrap();
        assert!(deps.split_whitespace().all(|d| !forces.contains(&d.parse().unwrap())), "feedthrough in {line}");
    }
}
