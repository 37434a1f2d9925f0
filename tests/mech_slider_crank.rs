//! The rigid spatial slider-crank against its closed form
//! x_s(φ) = √(L² − e² − r² + 2 e r sin φ), second-order convergence, the dead centres, a
//! long run, and errors for absurd steps and impossible geometry.

use crate::mech_common;
use mech_common::*;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;
use thermoflex::body::RigidBody;
use thermoflex::mechanism::Mechanism;
use thermoflex::model::{ROD, SLIDER, slider_crank};
use thermoflex::solver::{GeneralizedAlpha, SolverError, SolverOptions, Tangent};

const PERIOD: f64 = 2.0 * PI / OMEGA;

fn mechanism() -> Mechanism {
    slider_crank(&spec(), Box::new(rigid_rod()), Vector3::zeros()).expect("default slider-crank builds")
}

/// Max errors of the slider against the closed form over two revolutions with `n` steps
/// each: (position, velocity, acceleration in the second revolution, acceleration in the
/// first revolution).
fn revolution_errors(n: usize, rho_inf: f64, opts: SolverOptions) -> (f64, f64, f64, f64) {
    let m = mechanism();
    let mut s = GeneralizedAlpha::new(&m, PERIOD / n as f64, rho_inf, opts).unwrap();
    let (mut ex, mut ev, mut ea, mut ea1) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let k = m.vel_range(SLIDER).start;
    for i in 0..2 * n {
        s.step().unwrap();
        let phi = OMEGA * s.time();
        ex = ex.max((s.poses()[SLIDER].r.x - x_s(phi)).abs());
        ev = ev.max((s.velocities()[k] - x_s_dot(phi)).abs());
        let e = (s.accelerations()[k] - x_s_ddot(phi)).abs();
        if i < n {
            ea1 = ea1.max(e);
        } else {
            ea = ea.max(e);
        }
    }
    (ex, ev, ea, ea1)
}

#[test]
fn initial_state_is_consistent() {
    let m = mechanism();
    let s = GeneralizedAlpha::new(&m, 1e-4, 0.8, SolverOptions::default()).unwrap();
    let (phi, vel) = s.constraint_residuals();
    assert!(phi.amax() < 1e-12 && vel.amax() < 1e-10, "Φ {:e}, Φ̇ {:e}", phi.amax(), vel.amax());
    let k = m.vel_range(SLIDER).start;
    // Closed form at φ = 0, to round-off.
    assert!((s.poses()[SLIDER].r.x - x_s(0.0)).abs() < 1e-13);
    assert!((s.velocities()[k] - x_s_dot(0.0)).abs() < 1e-10);
    assert!((s.accelerations()[k] - x_s_ddot(0.0)).abs() < 1e-7 * x_s_ddot(0.0).abs());
    // Rigid closed-form stroke.
    assert!((x_s(PI / 2.0) - x_s(-PI / 2.0) - 0.1300).abs() < 5e-5);
    // Rod body x axis along the rod, marker 0 at the crank pin.
    let rod = s.poses()[ROD].clone();
    let u = rod.rot * Vector3::x();
    let d = s.poses()[SLIDER].r - rod.r;
    assert!((d.normalize() - u).norm() < 1e-12 && (rod.r - Vector3::new(0.0, 0.0, R)).norm() < 1e-13);
}

#[test]
fn slider_follows_closed_form_and_converges_at_second_order() {
    // Positions: the index-3 scheme enforces Φ(q_n+1, t_n+1) = 0 at every step and the
    // mechanism has no free degree of freedom, so the slider position equals the closed form
    // to the Newton tolerance whatever h. With the default tolerance (atol 1e-11 + rtol 1e-9
    // × |Δq|∞, |Δq|∞ = Ω h = 0.063 rad at 100 steps per revolution: 7e-11) the slider error
    // is a small multiple of it (the convergence test estimates the remaining error from the
    // contraction rate of the last two corrections, which is optimistic by up to an order:
    // measured 6.7e-10 m with the quadratic predictor, below 5e-10 with a linear one): bound
    // 1e-9 m.
    let d = revolution_errors(100, 0.8, SolverOptions::default());
    assert!(d.0 < 1e-9, "slider position error {:e} m", d.0);
    // Velocities carry the O(h²) global error of generalized-α. Accelerations too, after the
    // O(h) oscillating start-up transient of index-3 generalized-α (Arnold, Brüls & Cardona
    // 2015), which decays geometrically per step: compared in the second revolution. An
    // error ε in Δq gives β'ε = O(ε/h²) in v̇, so the convergence study uses a tight
    // Newton tolerance (1e-14 m) to see the truncation error alone.
    let tight = SolverOptions { atol: 1e-14, rtol: 1e-13, ..Default::default() };
    let e100 = revolution_errors(100, 0.8, tight.clone());
    let e200 = revolution_errors(200, 0.8, tight.clone());
    let e400 = revolution_errors(400, 0.8, tight);
    eprintln!("N=100 {e100:?}\nN=200 {e200:?}\nN=400 {e400:?}");
    for e in [e100, e200, e400] {
        assert!(e.0 < 1e-12, "slider position error {:e} m", e.0);
    }
    // Halving h divides the error by 4 for a second-order method (3.5–4.5 allows the
    // higher-order terms still visible at 100 steps per revolution).
    for (coarse, fine) in [(e100, e200), (e200, e400)] {
        let rv = coarse.1 / fine.1;
        let ra = coarse.2 / fine.2;
        assert!((3.5..4.5).contains(&rv), "velocity error ratio {rv}");
        assert!((3.5..4.5).contains(&ra), "acceleration error ratio {ra}");
    }
    // Absolute accuracy at 400 steps per revolution (peak slider speed ≈ 7.9 m/s,
    // acceleration ≈ 2.6e3 m/s²): better than 1e-3 relative.
    assert!(e400.1 < 7.9e-3 && e400.2 < 2.6, "{e400:?}");
    // The start-up transient is the larger acceleration error but stays O(h): halving h
    // halves it (ratio 1.7–2.3), and it has decayed by the second revolution.
    for (coarse, fine) in [(e100, e200), (e200, e400)] {
        let r1 = coarse.3 / fine.3;
        assert!((1.7..2.3).contains(&r1), "transient ratio {r1}");
        assert!(fine.2 < 0.1 * fine.3);
    }
}

#[test]
fn dead_centres_pass_without_trouble() {
    // 100 steps per revolution land exactly on φ = π/2 and 3π/2, where the slider stops
    // and reverses; Newton must converge in a few iterations there, the slider speed must
    // vanish (to the O(h²) velocity error, ≤ 5e-3 m/s at this step) and the positions are
    // on the closed form.
    let m = mechanism();
    let mut s = GeneralizedAlpha::new(&m, PERIOD / 100.0, 0.8, SolverOptions::default()).unwrap();
    let k = m.vel_range(SLIDER).start;
    for i in 1..=100 {
        let st = s.step().unwrap();
        // Start-up steps may need up to 6 iterations (transient, stale matrix).
        assert!(st.iterations <= 6, "step {i}: {} iterations", st.iterations);
        if i == 25 || i == 75 {
            assert!(st.iterations <= 4, "dead centre, step {i}: {} iterations", st.iterations);
            let phi = OMEGA * s.time();
            assert!((s.poses()[SLIDER].r.x - x_s(phi)).abs() < 5e-10);
            assert!(s.velocities()[k].abs() < 0.01, "slider speed {} at a dead centre", s.velocities()[k]);
        }
    }
}

#[test]
fn thousand_revolutions_bounded_drift_unit_euler_parameters() {
    // 100 steps per revolution (h = 4.2e-4 s), 1000 revolutions. Bounds: position constraints
    // at the Newton tolerance (5e-10, see above), velocity constraints at the O(h²) level seen in the
    // first revolution (they are not enforced by the index-3 scheme, so they must not grow),
    // unit quaternions to 1e-12, the slider on the closed form at the end.
    let m = mechanism();
    let n = 100;
    let mut s = GeneralizedAlpha::new(&m, PERIOD / n as f64, 0.8, SolverOptions::default()).unwrap();
    let mut vel_first: f64 = 0.0;
    let mut vel_max: f64 = 0.0;
    let mut phi_max: f64 = 0.0;
    for rev in 0..1000 {
        for _ in 0..n {
            s.step().unwrap();
        }
        if rev == 0 || rev % 50 == 49 {
            let (phi, vel) = s.constraint_residuals();
            phi_max = phi_max.max(phi.amax());
            if rev == 0 {
                vel_first = vel.amax();
            }
            vel_max = vel_max.max(vel.amax());
            for p in s.poses() {
                assert!((p.rot.into_inner().norm() - 1.0).abs() < 1e-12);
            }
        }
    }
    let phi = OMEGA * s.time();
    eprintln!("Φ max {phi_max:e}, Φ̇ first {vel_first:e} max {vel_max:e}, stats {:?}", s.stats());
    assert!(phi_max < 5e-10);
    assert!(vel_max < 2.0 * vel_first.max(1e-12), "velocity drift {vel_max:e} vs {vel_first:e}");
    assert!((s.poses()[SLIDER].r.x - x_s(phi)).abs() < 5e-10);
    // Modified Newton: the iteration matrix is reused over many steps.
    let st = s.stats();
    assert!(st.jacobian_updates < st.steps / 2, "{st:?}");
}

#[test]
fn absurd_step_is_an_error_not_a_panic() {
    let m = mechanism();
    let mut s = GeneralizedAlpha::new(&m, 0.7 * PERIOD, 0.8, SolverOptions::default()).unwrap();
    let mut failure = None;
    for _ in 0..20 {
        match s.step() {
            Ok(_) => continue,
            Err(e) => {
                failure = Some(e);
                break;
            }
        }
    }
    match failure {
        Some(SolverError::NewtonFailure { time, residual, iterations, hint, .. }) => {
            assert!(time > 0.0 && iterations > 0 && !hint.is_empty());
            eprintln!("{}", SolverError::NewtonFailure { time, step: 0.7 * PERIOD, residual, iterations, hint });
        }
        Some(SolverError::SingularMatrix { .. }) => {}
        other => panic!("expected a Newton failure, got {other:?}"),
    }
    assert!(GeneralizedAlpha::new(&m, -1.0, 0.8, SolverOptions::default()).is_err());
    assert!(GeneralizedAlpha::new(&m, 1e-4, 1.5, SolverOptions::default()).is_err());
}

#[test]
fn impossible_geometry_is_an_error() {
    let short = RigidBody::from_com(0.1, Vector3::zeros(), Matrix3::identity() * 1e-4)
        .with_marker(Vector3::zeros(), Matrix3::identity())
        .with_marker(Vector3::new(0.2, 0.0, 0.0), Matrix3::identity());
    assert!(slider_crank(&spec(), Box::new(short), Vector3::zeros()).is_err());
    let one_marker = RigidBody::from_com(0.1, Vector3::zeros(), Matrix3::identity() * 1e-4)
        .with_marker(Vector3::zeros(), Matrix3::identity());
    assert!(slider_crank(&spec(), Box::new(one_marker), Vector3::zeros()).is_err());
}

#[test]
fn stiff_structural_coordinates_need_and_get_the_structural_tangent() {
    // A synthetic 14-coordinate rod with modes from 1 to 40 kHz at h = 1e-4 s (ω h up to 25):
    // with K_t in the iteration matrix (the structural tangent, the default when n_f > 0,
    // or the finite-difference one) Newton converges in a few iterations and the slider
    // stays on the closed form (the modal coordinates only move the marker by Φ p ≪ 1e-6 m
    // here, since nothing excites them but the coupling through marker 1); without it the
    // modified Newton iteration diverges and the solver reports a Newton failure instead of
    // returning garbage.
    let rod = || ModalRod::new((0..14).map(|k| 2.0 * PI * 1000.0 * (1.0 + 3.0 * k as f64)).collect());
    let m = slider_crank(&spec(), Box::new(rod()), Vector3::zeros()).unwrap();
    let mut s = GeneralizedAlpha::new(&m, 1e-4, 0.8, SolverOptions::default()).unwrap();
    for _ in 0..200 {
        let st = s.step().unwrap();
        assert!(st.iterations <= 8, "{st:?}");
    }
    let st = s.stats();
    assert!(st.iterations <= 4 * st.steps, "{st:?}");
    assert_eq!(st.fallbacks, 0, "the structural tangent alone must do: {st:?}");
    let (phi, _) = s.constraint_residuals();
    assert!(phi.amax() < 1e-9, "Φ {:e}", phi.amax());
    let exact = SolverOptions { tangent: Some(Tangent::FiniteDifference), ..Default::default() };
    let mut s = GeneralizedAlpha::new(&m, 1e-4, 0.8, exact).unwrap();
    for _ in 0..200 {
        let st = s.step().unwrap();
        assert!(st.iterations <= 8, "{st:?}");
    }
    // (Without the fallback and without split steps, which would otherwise rescue it.)
    let mass_only = SolverOptions {
        tangent: Some(Tangent::Mass),
        fallback_to_finite_difference: false,
        max_halvings: 0,
        ..Default::default()
    };
    let mut s = GeneralizedAlpha::new(&m, 1e-4, 0.8, mass_only).unwrap();
    let failed = (0..200).any(|_| s.step().is_err());
    assert!(failed, "expected the iteration without K_t to fail at ω h = 25");
    // With the fallback on, the same settings recover by retrying the failed steps with the
    // finite-difference matrix, and say so.
    let recover = SolverOptions { tangent: Some(Tangent::Mass), ..Default::default() };
    let mut s = GeneralizedAlpha::new(&m, 1e-4, 0.8, recover).unwrap();
    for _ in 0..200 {
        s.step().unwrap();
    }
    assert!(s.stats().fallbacks > 0, "{:?}", s.stats());
}
