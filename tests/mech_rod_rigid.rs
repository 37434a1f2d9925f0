//! The rigid-rod slider-crank of scenes/slider_crank_rigid.toml, run through the whole
//! pipeline (reduction of the real meshed rod with `rigid = true`, monolithic model,
//! generalized-α), against the closed form x_s(φ) = √(L² − e² − r² + 2 e r sin φ).

use crate::mech_rod_common;
use mech_rod_common::*;
use std::f64::consts::PI;
use thermoflex::model::monolithic;
use thermoflex::model::{ROD, SLIDER};

#[test]
fn rigid_rod_slider_follows_closed_form() {
    let scene = load_scene("slider_crank_rigid");
    let rb = reduce(&scene);
    assert_eq!(rb.n_f, 0, "a rigid rod has no structural coordinates");
    assert_eq!(rb.n_t, 0, "no thermal coordinates without thermal loads");
    let model = build(&scene, &rb);
    // L from the reduced rod's interface masters (the end-face centroids: 0.30 m).
    let l = {
        let (a, b) = (rb.interfaces[0].position, rb.interfaces[1].position);
        ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt()
    };
    assert!((l - 0.30).abs() < 1e-12, "rod length {l}");
    let mut s = monolithic::solver(&scene, &model).unwrap();
    let omega = model.crank_speed;
    let period = 2.0 * PI / omega;
    let (mut err, mut x_min, mut x_max) = (0.0f64, f64::INFINITY, f64::NEG_INFINITY);
    // Two revolutions at the scene's step (1e-4 s, 419 steps per revolution).
    while s.time() < 2.0 * period {
        s.step().unwrap();
        let q = monolithic::sample(&model, &s);
        let phi = q[1];
        let xs = q[2];
        assert!((phi - omega * s.time()).abs() < 1e-12);
        err = err.max((xs - x_s(l, phi)).abs());
        x_min = x_min.min(xs);
        x_max = x_max.max(xs);
        // A rigid rod neither bends nor stretches.
        assert!(q[3].abs() < 1e-15 && q[4].abs() < 1e-15 && q[5].abs() < 1e-12, "{q:?}");
        // The slider stays on its rail y = −e, z = 0.
        let c = s.config(SLIDER);
        assert!((c.r.y + E).abs() < 1e-10 && c.r.z.abs() < 1e-10);
    }
    // The index-3 scheme enforces the position constraints at every step and the
    // mechanism has no free degree of freedom, so the slider matches the closed form to
    // the Newton tolerance (atol 1e-11 + rtol 1e-9 |Δq|∞ ≈ 2e-11 at Ω h = 0.015 rad):
    // bound 1e-9 m, four orders below the 0.13 m stroke's smallest digit of interest.
    eprintln!("max |x_s − closed form| = {err:e} m");
    assert!(err < 1e-9, "slider position error {err:e} m");
    // The closed-form stroke (sampled at 419 points per revolution: the extremes
    // are missed by at most ½ x_s'' (Ω h/Ω)² ≈ 1e-6 m).
    let stroke = x_max - x_min;
    assert!((stroke - 0.1300).abs() < 1e-4, "stroke {stroke}");
    let rod = s.config(ROD);
    assert!((rod.rot.norm() - 1.0).abs() < 1e-12);
}
