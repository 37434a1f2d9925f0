//! The first-order state hook: ż = −z/τ + u(t) attached to a body (coupled to nothing)
//! integrated in the generalized-α Newton loop, against the closed form; second-order
//! convergence; a stiff state (τ ≪ h) stays bounded and accurate; p_T reaches Config::p_t.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use thermoflex::body::RigidBody;
use thermoflex::mechanism::{FirstOrder, Mechanism, Pose};
use thermoflex::solver::{GeneralizedAlpha, SolverOptions};

/// Independent states ż_i = −z_i/τ_i + u₀ sin(ω t); p_T = 2 z (to see the output map).
struct Relaxation {
    tau: Vec<f64>,
    u0: f64,
    omega: f64,
}

impl FirstOrder for Relaxation {
    fn n(&self) -> usize {
        self.tau.len()
    }
    fn rate(&self, t: f64, z: &[f64], out: &mut [f64]) {
        for i in 0..z.len() {
            out[i] = -z[i] / self.tau[i] + self.u0 * (self.omega * t).sin();
        }
    }
    fn jacobian(&self) -> DMatrix<f64> {
        DMatrix::from_diagonal(&DVector::from_iterator(self.tau.len(), self.tau.iter().map(|t| -1.0 / t)))
    }
    fn p_t(&self, _t: f64, z: &[f64]) -> Vec<f64> {
        z.iter().map(|z| 2.0 * z).collect()
    }
}

impl Relaxation {
    /// Closed form from z(0) = z0.
    fn exact(&self, i: usize, z0: f64, t: f64) -> f64 {
        let (tau, w, u0) = (self.tau[i], self.omega, self.u0);
        let d = 1.0 + w * w * tau * tau;
        let c = z0 + u0 * tau * tau * w / d;
        c * (-t / tau).exp() + u0 * tau * ((w * t).sin() - w * tau * (w * t).cos()) / d
    }
}

/// Errors at t = 1 s of the three states for step h.
fn errors(h: f64) -> Vec<f64> {
    let model = Relaxation { tau: vec![0.3, 0.05, 1e-5], u0: 2.0, omega: 3.0 };
    let z0 = vec![1.0, -0.5, 0.7];
    let mut m = Mechanism::new(Vector3::zeros());
    let body = RigidBody::from_com(1.0, Vector3::zeros(), Matrix3::identity());
    let b = m
        .add_body("free", Box::new(body), Pose::rigid(Vector3::zeros(), Default::default()), DVector::zeros(6))
        .unwrap();
    m.attach_first_order(b, Box::new(Relaxation { tau: model.tau.clone(), ..model }), z0.clone()).unwrap();
    let mut s = GeneralizedAlpha::new(&m, h, 0.8, SolverOptions::default()).unwrap();
    s.run_to(1.0).unwrap();
    let z = s.first_order_states_of(b).to_vec();
    // The output map reaches the body's configuration.
    let c = s.config(b);
    for i in 0..3 {
        assert!((c.p_t[i] - 2.0 * z[i]).abs() < 1e-15);
    }
    (0..3).map(|i| (z[i] - model.exact(i, z0[i], s.time())).abs()).collect()
}

#[test]
fn first_order_states_match_closed_form_at_second_order() {
    let e1 = errors(0.01);
    let e2 = errors(0.005);
    let e3 = errors(0.0025);
    eprintln!("{e1:?}\n{e2:?}\n{e3:?}");
    // Non-stiff states (τ = 0.3, 0.05 s ≫ h): error ratio ≈ 4 per halving of h.
    for i in 0..2 {
        for (a, b) in [(&e1, &e2), (&e2, &e3)] {
            let r = a[i] / b[i];
            assert!((3.5..4.5).contains(&r), "state {i}: ratio {r}");
        }
    }
    // Accuracy at h = 2.5 ms: the O(h²) truncation constant measured at ≈ 1e-6 relative.
    assert!(e3[0] < 1e-5 && e3[1] < 1e-4, "{e3:?}");
    // Stiff state (τ = 10 µs ≪ h): the scheme damps the fast transient (spectral radius ρ∞
    // at infinity) and follows the quasi-static solution z ≈ τ u(t) ≈ 1e-5: the error is
    // within 1e-6 after 1 s.
    assert!(e1[2] < 1e-6 && e3[2] < 1e-6, "stiff state {:e} {:e}", e1[2], e3[2]);
}

#[test]
fn first_order_attachment_is_validated() {
    let mut m = Mechanism::new(Vector3::zeros());
    let body = RigidBody::from_com(1.0, Vector3::zeros(), Matrix3::identity());
    let b = m
        .add_body("free", Box::new(body), Pose::rigid(Vector3::zeros(), Default::default()), DVector::zeros(6))
        .unwrap();
    let model = || Box::new(Relaxation { tau: vec![1.0, 2.0], u0: 0.0, omega: 0.0 });
    assert!(m.attach_first_order(b, model(), vec![0.0]).is_err(), "wrong z0 length");
    assert!(m.attach_first_order(5, model(), vec![0.0, 0.0]).is_err(), "no such body");
    assert!(m.attach_first_order(b, model(), vec![0.0, 0.0]).is_ok());
    assert!(m.attach_first_order(b, model(), vec![0.0, 0.0]).is_err(), "attached twice");
    assert_eq!(m.n_first_order(), 2);
}
