//! The FMI model core over any body: variable table, nominals, ODE, the implicit
//! Co-Simulation integrator, snapshots and the model description — checked against closed
//! forms, with the rigid example body and with a flexible test body (a rigid body carrying
//! decoupled modal oscillators), so that n_f > 0 is exercised before the reduced body lands.

use nalgebra::{DMatrix, DVector, Vector3};
use thermoflex::body::{Body, Config, Marker, RigidBody};
use thermoflex::fmi::core::{Model, ModelState, Slot};
use thermoflex::fmi::description::model_description;
use thermoflex::fmi::resources::RigidBodySpec;

/// A rigid body plus n_f unit-modal-mass oscillators p̈_i = −ω_i² p_i − 2ζω_i ṗ_i (mass
/// matrix block-diagonal), marker 1 at the frame origin displaced by p along body x.
struct Oscillators {
    rigid: RigidBody,
    omega: Vec<f64>,
    zeta: f64,
}

impl Body for Oscillators {
    fn n_f(&self) -> usize {
        self.omega.len()
    }
    fn mass(&self) -> f64 {
        self.rigid.mass
    }
    fn mass_matrix(&self, c: &Config) -> DMatrix<f64> {
        let n = self.n_vel();
        let mut m = DMatrix::identity(n, n);
        m.view_mut((0, 0), (6, 6)).copy_from(&self.rigid.mass_matrix(c));
        m
    }
    fn forces(&self, c: &Config, g: &Vector3<f64>) -> DVector<f64> {
        let mut h = DVector::zeros(self.n_vel());
        h.rows_mut(0, 6).copy_from(&self.rigid.forces(c, g));
        for (i, w) in self.omega.iter().enumerate() {
            h[6 + i] = -w * w * c.p_f[i] - 2.0 * self.zeta * w * c.p_f_dot[i];
        }
        h
    }
    fn n_markers(&self) -> usize {
        1
    }
    fn marker(&self, k: usize, c: &Config) -> Marker {
        let mut m = self.rigid.marker(k, c);
        let n = self.n_vel();
        let (jv, jw) = (m.jac_v.clone(), m.jac_w.clone());
        m.jac_v = DMatrix::zeros(3, n);
        m.jac_v.view_mut((0, 0), (3, 6)).copy_from(&jv);
        m.jac_w = DMatrix::zeros(3, n);
        m.jac_w.view_mut((0, 0), (3, 6)).copy_from(&jw);
        let a = c.rot.to_rotation_matrix().into_inner();
        let ex = a * Vector3::x();
        for i in 0..self.n_f() {
            m.position += ex * c.p_f[i];
            m.velocity += ex * c.p_f_dot[i];
            m.jac_v.column_mut(6 + i).copy_from(&ex);
        }
        m
    }
}

fn rigid() -> Model {
    Model::new(Box::new(RigidBodySpec::example().to_body().unwrap())).unwrap()
}

fn flexible(omega: Vec<f64>, zeta: f64) -> Model {
    let rigid = RigidBody::from_com(2.0, Vector3::zeros(), nalgebra::Matrix3::identity() * 0.01).with_marker(Vector3::zeros(), nalgebra::Matrix3::identity());
    Model::new(Box::new(Oscillators { rigid, omega, zeta })).unwrap()
}

fn vr(m: &Model, name: &str) -> u32 {
    m.variables().iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no variable {name}")).value_reference
}

#[test]
fn variable_table_is_consistent() {
    for m in [rigid(), flexible(vec![10.0, 200.0], 0.0)] {
        let n_f = m.layout().n_f;
        assert_eq!(m.n_states(), 13 + 2 * n_f);
        let mut names = std::collections::HashSet::new();
        for (i, v) in m.variables().iter().enumerate() {
            assert_eq!(v.value_reference as usize, i);
            assert!(names.insert(v.name.clone()), "duplicate {}", v.name);
        }
        let states = m.variables().iter().filter(|v| matches!(v.slot, Slot::State(_))).count();
        let ders = m.variables().iter().filter(|v| matches!(v.slot, Slot::Derivative(_))).count();
        assert_eq!((states, ders), (m.n_states(), m.n_states()));
        assert!(m.nominals().iter().all(|n| *n > 0.0));
    }
}

#[test]
fn modal_nominals_follow_mass_and_frequency() {
    // Unit modal mass, body mass 2 kg: p_nom = δ √(m / M_ii) = 1e-4 √2; ṗ_nom = p_nom ω.
    let m = flexible(vec![10.0, 200.0], 0.0);
    let p_nom = 1e-4 * 2f64.sqrt();
    let n = m.nominals();
    let (p1, p1d) = (7, 7 + 2 + 6);
    assert!((n[p1] - p_nom).abs() < 1e-15);
    // K_ii from a forward difference on a linear force: exact to round-off (1e-9 relative).
    assert!((n[p1d] - p_nom * 10.0).abs() < 1e-9 * p_nom * 10.0);
    assert!((n[p1d + 1] - p_nom * 200.0).abs() < 1e-9 * p_nom * 200.0);
}

#[test]
fn cs_damped_oscillator_matches_closed_form_at_second_order() {
    // p̈ + 2ζω ṗ + ω² p = 0, p(0) = p0: p = p0 e^{−ζωt} (cos ω_d t + ζω/ω_d sin ω_d t).
    let (w, zeta, p0, t_end): (f64, f64, f64, f64) = (20.0, 0.05, 1e-3, 1.0);
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let exact = p0 * (-zeta * w * t_end).exp() * ((wd * t_end).cos() + zeta * w / wd * (wd * t_end).sin());
    let err = |step: f64| {
        let mut m = flexible(vec![w], zeta);
        m.set_real(vr(&m, "p_f0[1]"), p0).unwrap();
        m.set_real(vr(&m, "solver.step"), step).unwrap();
        m.apply_start_values();
        for _ in 0..10 {
            m.do_step(0.1).unwrap();
        }
        (m.get_real(vr(&m, "p_f[1]")).unwrap() - exact).abs()
    };
    let (e1, e2) = (err(2e-3), err(1e-3));
    // Second order: halving the step divides the error by ≈ 4 (3.5–4.5 allows the O(h³) term).
    assert!(e1 / e2 > 3.5 && e1 / e2 < 4.5, "e1 = {e1:e}, e2 = {e2:e}");
    assert!(e2 < 1e-3 * p0, "error {e2:e} at h = 1 ms");
}

#[test]
fn cs_stiff_mode_with_large_step_decays() {
    // A 16 kHz mode (ω = 1e5 rad/s) with a 1 ms step, ωh = 100: L-stability damps it rather
    // than letting it ring or blow up; the slow 10 rad/s mode stays accurate (its own error
    // at ωh = 0.01 is ~1e-5 relative).
    let mut m = flexible(vec![10.0, 1e5], 0.0);
    m.set_real(vr(&m, "p_f0[1]"), 1e-3).unwrap();
    m.set_real(vr(&m, "p_f0[2]"), 1e-6).unwrap();
    m.apply_start_values();
    for _ in 0..100 {
        m.do_step(0.01).unwrap();
    }
    let p2 = m.get_real(vr(&m, "p_f[2]")).unwrap();
    let p1 = m.get_real(vr(&m, "p_f[1]")).unwrap();
    assert!(p2.abs() < 1e-12, "stiff mode not damped: {p2:e}");
    assert!((p1 - 1e-3 * 10f64.cos()).abs() < 1e-3 * 1e-4, "slow mode: {p1:e} vs {:e}", 1e-3 * 10f64.cos());
}

#[test]
fn directional_derivative_matches_analytic() {
    let mut m = flexible(vec![30.0], 0.1);
    m.apply_start_values();
    let d_pdd = vr(&m, "der(p_f_dot[1])");
    let mut out = [0.0; 2];
    // ∂p̈/∂p = −ω², ∂p̈/∂ṗ = −2ζω.
    m.directional_derivative(&[d_pdd], &[vr(&m, "p_f[1]")], &[1.0], &mut out[..1]).unwrap();
    m.directional_derivative(&[d_pdd], &[vr(&m, "p_f_dot[1]")], &[1.0], &mut out[1..]).unwrap();
    // Central differences on a linear function: round-off only (1e-6 relative).
    assert!((out[0] + 900.0).abs() < 1e-6 * 900.0, "{}", out[0]);
    assert!((out[1] + 6.0).abs() < 1e-6 * 6.0, "{}", out[1]);
    // Parameters are not knowns.
    assert!(m.directional_derivative(&[d_pdd], &[vr(&m, "g[3]")], &[1.0], &mut out[..1]).is_err());
}

#[test]
fn snapshot_serialization_round_trip_and_rejection() {
    let mut m = flexible(vec![10.0], 0.0);
    m.set_real(vr(&m, "p_f0[1]"), 1e-3).unwrap();
    m.apply_start_values();
    m.do_step(0.05).unwrap();
    let bytes = m.snapshot().to_bytes();
    let s = ModelState::from_bytes(&bytes, m.layout()).unwrap();
    assert_eq!(s, m.snapshot());
    // Truncated, corrupted, and from a model of another size.
    assert!(ModelState::from_bytes(&bytes[..bytes.len() - 1], m.layout()).is_err());
    assert!(ModelState::from_bytes(&[0u8; 64], m.layout()).is_err());
    assert!(ModelState::from_bytes(&rigid().snapshot().to_bytes(), m.layout()).is_err());
}

#[test]
fn bad_values_are_rejected_with_names() {
    let mut m = rigid();
    let e = m.set_real(vr(&m, "marker[1].force[1]"), f64::NAN).unwrap_err();
    assert!(e.contains("marker[1].force[1]") && e.contains("finite"), "{e}");
    let e = m.set_real(vr(&m, "solver.step"), 0.0).unwrap_err();
    assert!(e.contains("positive"), "{e}");
    assert!(m.set_real(vr(&m, "R[1]"), 1.0).unwrap_err().contains("not settable"));
    assert!(m.get_real(123_456).unwrap_err().contains("123456"));
    let mut x = m.states().to_vec();
    x[0] = f64::INFINITY;
    assert!(m.set_states(&x).unwrap_err().contains("R[1]"));
    // θ0 = 0 is no orientation.
    for i in 1..=4 {
        let r = vr(&m, &format!("theta0[{i}]"));
        m.set_real(r, 0.0).unwrap();
    }
    assert!(m.check_start().is_err());
}

#[test]
fn model_description_is_well_formed_and_complete() {
    let m = flexible(vec![10.0, 20.0], 0.0);
    let xml = model_description(&m, "{guid}", "test<&>", "a \"quoted\" body");
    let mut reader = quick_xml::Reader::from_str(&xml);
    let (mut vars, mut derivs, mut unknowns) = (0, 0, 0);
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Eof) => break,
            Ok(quick_xml::events::Event::Start(e)) | Ok(quick_xml::events::Event::Empty(e)) => match e.name().as_ref() {
                b"ScalarVariable" => vars += 1,
                b"Real" => derivs += e.attributes().flatten().filter(|a| a.key.as_ref() == b"derivative").count(),
                b"Unknown" => unknowns += 1,
                _ => {}
            },
            Ok(_) => {}
            Err(e) => panic!("model description is not well-formed XML: {e}"),
        }
    }
    assert_eq!(vars, m.variables().len());
    assert_eq!(derivs, m.n_states());
    // Outputs (18 per marker) + Derivatives (n_x) + InitialUnknowns (outputs, states, derivatives).
    let n_out = 18 * m.layout().n_markers;
    assert_eq!(unknowns, n_out + m.n_states() + n_out + 2 * m.n_states());
    assert!(xml.contains("test&lt;&amp;&gt;") && xml.contains("a &quot;quoted&quot; body"));
}
