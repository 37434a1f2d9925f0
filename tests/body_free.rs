//! The free body (the FMI model core): a spinning, vibrating, heated flexible body without
//! external loads conserves energy and angular momentum under RK4, with the error
//! converging at fourth order; constant forces change the linear momentum as Newton says.

use crate::body_common;

use body_common::*;
use nalgebra::{DVector, UnitQuaternion, Vector3};
use thermoflex::body::{Body, FreeBody, FreeInputs};

fn rk4_step(fb: &FreeBody, t: f64, x: &DVector<f64>, h: f64, u: &FreeInputs) -> DVector<f64> {
    let f = |t: f64, x: &DVector<f64>| fb.derivatives(t, x.as_slice(), u).expect("derivatives");
    let k1 = f(t, x);
    let k2 = f(t + 0.5 * h, &(x + 0.5 * h * &k1));
    let k3 = f(t + 0.5 * h, &(x + 0.5 * h * &k2));
    let k4 = f(t + h, &(x + h * &k3));
    x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
}

/// Energy ½vᵀMv + ½p_fᵀK̄p_f + p_fᵀK̄_fT p_T and global angular momentum about the origin.
fn invariants(fb: &FreeBody, x: &DVector<f64>, u: &FreeInputs) -> (f64, Vector3<f64>) {
    let p_t = fb.p_t(x.as_slice(), &u.thermal).expect("p_T");
    let c = fb.config(x.as_slice(), p_t.as_slice());
    let b = fb.body();
    (b.kinetic_energy(&c) + b.potential_energy(&c), b.momentum(&c).1)
}

struct Run {
    x: DVector<f64>,
    energy_err: f64,
    momentum_err: f64,
    energy: f64,
    theta_drift: f64,
}

fn run(fb: &FreeBody, x0: &DVector<f64>, u: &FreeInputs, h: f64, t_end: f64) -> Run {
    let (e0, l0) = invariants(fb, x0, u);
    let mut x = x0.clone();
    let n = (t_end / h).round() as usize;
    let (mut de, mut dl) = (0.0f64, 0.0f64);
    for i in 0..n {
        x = rk4_step(fb, i as f64 * h, &x, h, u);
        let (e, l) = invariants(fb, &x, u);
        de = de.max((e - e0).abs());
        dl = dl.max((l - l0).norm());
    }
    let th = fb.layout().theta;
    let norm = x.rows(th, 4).norm();
    Run { x, energy_err: de / e0, momentum_err: dl / l0.norm(), energy: e0, theta_drift: (norm - 1.0).abs() }
}

#[test]
fn free_spinning_heated_body_conserves_energy_and_angular_momentum() {
    // Highest fixed-interface circular frequency ~30 rad/s.
    let mut spec = Spec { seed: 5, omega2: (100.0, 900.0), ..Spec::default() };
    spec.effects.structural_damping = false;
    spec.effects.gravity = false;
    let s = build(spec);
    let fb = FreeBody::new(&s.rb).expect("free body");
    let n_f = fb.body().n_f();
    let mut u = fb.zero_inputs();
    u.thermal.patch_temperature_rise = vec![40.0];
    u.thermal.flux = vec![2e5];
    u.thermal.ambient_rise = vec![10.0];
    // Start the heat equation at its steady state: p_T is then constant and non-zero, and
    // its (neglected) rate is zero, so energy is exactly conserved by the exact flow.
    let z = fb.thermal().steady_state(&u.thermal).expect("steady state");
    let p_t0 = fb.thermal().p_t(z.as_slice(), &u.thermal).expect("p_T");
    assert!(p_t0.amax() > 1.0, "p_T should be sizeable: {p_t0}");
    let mut rng = Rng::new(3);
    let x0 = fb
        .initial_state(
            Vector3::new(0.1, -0.2, 0.3),
            rng.rotation(),
            &rng.vec(n_f, 0.05),
            Vector3::new(0.5, 0.2, -0.1),
            Vector3::new(3.0, -8.0, 5.0),
            &rng.vec(n_f, 2.0),
            p_t0.as_slice(),
        )
        .expect("state");
    let t_end = 0.5;
    let coarse = run(&fb, &x0, &u, 4e-3, t_end);
    let fine = run(&fb, &x0, &u, 2e-3, t_end);
    let reference = run(&fb, &x0, &u, 5e-4, t_end);
    eprintln!(
        "E = {:.4e} J; h = 4e-3: dE/E = {:.2e}, dL/L = {:.2e}; h = 2e-3: dE/E = {:.2e}, dL/L = {:.2e}; |θ|−1 = {:.1e}",
        coarse.energy, coarse.energy_err, coarse.momentum_err, fine.energy_err, fine.momentum_err, fine.theta_drift
    );
    // Stated tolerance for h = 2e-3 over 0.5 s (highest mode ~60 rad/s, h ω ≈ 0.12):
    // relative energy and momentum errors below 1e-6.
    assert!(fine.energy_err < 1e-6 && fine.momentum_err < 1e-6);
    // Fourth order: halving the step divides the global state error by ~16 (accept
    // 12 … 20) and the invariant errors by at least ~16 (RK4's energy error on
    // oscillations is of higher order, ~h⁵…h⁶: accept ≥ 12).
    let ex = (&coarse.x - &reference.x).amax() / (&fine.x - &reference.x).amax();
    let re = coarse.energy_err / fine.energy_err;
    let rl = coarse.momentum_err / fine.momentum_err;
    eprintln!("error ratios for h → h/2: state {ex:.1}, energy {re:.1}, angular momentum {rl:.1}");
    assert!((12.0..20.0).contains(&ex), "state error ratio {ex}");
    assert!(re > 12.0, "energy error ratio {re}");
    assert!(rl > 12.0, "momentum error ratio {rl}");
    // The Euler parameter norm drifts only at the integrator's error level.
    assert!(fine.theta_drift < 1e-6);
    let mut x = x0.clone();
    x.rows_mut(fb.layout().theta, 4).scale_mut(1.5);
    fb.normalize(x.as_mut_slice());
    assert!((x.rows(fb.layout().theta, 4).norm() - 1.0).abs() < 1e-15);
}

#[test]
fn constant_forces_and_gravity_change_linear_momentum_as_newton_says() {
    let s = build(Spec { seed: 9, ..Spec::default() });
    let fb = FreeBody::new(&s.rb).expect("free body");
    let n_f = fb.body().n_f();
    let mut u = fb.zero_inputs();
    u.forces[0] = Vector3::new(0.3, -0.1, 0.2);
    u.forces[1] = Vector3::new(-0.1, 0.4, 0.0);
    u.moments[2] = Vector3::new(0.01, 0.02, -0.01);
    u.gravity = Vector3::new(0.0, 0.0, -9.81);
    u.thermal.patch_temperature_rise = vec![20.0];
    // Thermal steady state: the weakly coupled model neglects ṗ_T in the kinematics, so
    // Newton's law for the total momentum holds exactly only for constant p_T.
    let z = fb.thermal().steady_state(&u.thermal).unwrap();
    let p_t0 = fb.thermal().p_t(z.as_slice(), &u.thermal).unwrap();
    let p_t0 = p_t0.as_slice();
    let x0 = fb
        .initial_state(
            Vector3::zeros(),
            UnitQuaternion::identity(),
            &vec![0.0; n_f],
            Vector3::zeros(),
            Vector3::new(1.0, 2.0, 0.5),
            &vec![0.0; n_f],
            p_t0,
        )
        .expect("state");
    let momentum = |x: &DVector<f64>| {
        let p_t = fb.p_t(x.as_slice(), &u.thermal).unwrap();
        fb.body().momentum(&fb.config(x.as_slice(), p_t.as_slice())).0
    };
    let l0 = momentum(&x0);
    let (h, n) = (1e-3, 300);
    let mut x = x0;
    for i in 0..n {
        x = rk4_step(&fb, i as f64 * h, &x, h, &u);
    }
    let t = h * n as f64;
    let expect = l0 + (fb.body().mass() * u.gravity + u.forces.iter().sum::<Vector3<f64>>()) * t;
    let err = (momentum(&x) - expect).norm() / expect.norm();
    // RK4 at h ω ≲ 0.06 over 0.3 s: error far below 1e-7 relative.
    assert!(err < 1e-7, "linear momentum error {err:e}");
    // Bad inputs are errors, not panics.
    let mut bad = u.clone();
    bad.forces.pop();
    assert!(fb.derivatives(0.0, x.as_slice(), &bad).is_err());
    let mut xb = x.clone();
    xb[0] = f64::NAN;
    assert!(fb.derivatives(0.0, xb.as_slice(), &u).is_err());
    assert!(fb.derivatives(0.0, &x.as_slice()[1..], &u).is_err());
}
