//! The short-time thermal response of the default scene's rod (band temperature ramped by
//! 400 K in 0.1 s, convection elsewhere) against the full-order FE transient of the same
//! mesh (`study::FullOrder`, Crank–Nicolson on all nodes, independent of the reduction).
//!
//! With static thermal constraint modes only, the reduced field follows the band quasi-
//! statically: the static constraint mode spreads over the fin decay length (≈ 37 mm) while
//! in 0.2 s heat diffuses ≈ 1.6 mm, and every kept eigenmode is seconds slow, so the mean
//! temperature is over-predicted (docs/accuracy.md). Shifted thermal constraint modes at the
//! input's time scales (`reduction.thermal_time_scales`) interpolate the FE transfer function
//! there, and the reduced transient converges to the FE one.

use nalgebra::{DMatrix, DVector};
use std::path::Path;
use thermoflex::body::{ThermalInputs, ThermalModel};
use thermoflex::reduction::{self, ReducedBody};
use thermoflex::scene::{self, PatchLoad, Scene};
use thermoflex::study::FullOrder;

const END: f64 = 0.2;
const SAMPLES: usize = 20;

fn scene_with(file: &str, time_scales: &[f64]) -> Scene {
    let mut s = scene::load(Path::new(file)).expect("scene loads");
    s.reduction.thermal_time_scales = Some(time_scales.to_vec());
    s
}

fn reduced(s: &Scene) -> ReducedBody {
    reduction::reduce(&s.body_input(), Path::new("scenes"), &mut |_| {}).expect("reduces").0
}

/// The scene's thermal inputs at t, from its patch signals.
fn inputs(s: &Scene, th: &ThermalModel, t: f64) -> ThermalInputs {
    let mut u = ThermalInputs::zeros(th);
    let t_ref = s.body.material.reference_temperature;
    let (mut kt, mut kf, mut kc) = (0, 0, 0);
    for p in &s.body.patches {
        match &p.load {
            PatchLoad::Temperature { temperature } => {
                u.patch_temperature_rise[kt] = temperature.at(t) - t_ref;
                kt += 1;
            }
            PatchLoad::HeatFlux { flux } => {
                u.flux[kf] = flux.at(t);
                kf += 1;
            }
            PatchLoad::Convection { ambient, .. } => {
                u.ambient_rise[kc] = ambient.at(t) - t_ref;
                kc += 1;
            }
        }
    }
    u
}

/// Reduced thermal coordinates p_T at the sample times (Crank–Nicolson on the affine
/// ż = J z + g(t), `sub` steps per sample interval).
fn reduced_transient(s: &Scene, rb: &ReducedBody, sub: usize) -> Vec<DVector<f64>> {
    let th = ThermalModel::new(rb).expect("thermal model");
    let dt = END / SAMPLES as f64 / sub as f64;
    let n = th.n_states();
    let lu = (DMatrix::identity(n, n) - th.jacobian() * (0.5 * dt)).lu();
    let mut z = th.initial_state(&vec![0.0; rb.n_t]).expect("initial state");
    let p_t = |z: &DVector<f64>, t: f64| th.p_t(z.as_slice(), &inputs(s, &th, t)).expect("p_T");
    let mut out = vec![p_t(&z, 0.0)];
    let mut t = 0.0;
    for _ in 0..SAMPLES {
        for _ in 0..sub {
            let f0 = th.rate(z.as_slice(), &inputs(s, &th, t)).expect("rate");
            let f1 = th.rate(z.as_slice(), &inputs(s, &th, t + dt)).expect("rate");
            z += lu.solve(&((f0 + f1) * (0.5 * dt))).expect("solve");
            t += dt;
        }
        out.push(p_t(&z, t));
    }
    out
}

/// Max over the samples of |T_mean − T_mean,FE| and of max over nodes |T − T_FE|, K.
fn errors(s: &Scene, rb: &ReducedBody, full: &FullOrder) -> (f64, f64) {
    let t_ref = s.body.material.reference_temperature;
    let (mut e_mean, mut e_field) = (0.0_f64, 0.0_f64);
    for (k, p_t) in reduced_transient(s, rb, 20).iter().enumerate() {
        let mean = t_ref + rb.field.mean_temperature.dot(p_t);
        e_mean = e_mean.max((mean - full.summaries[k][1]).abs());
        e_field = e_field.max((&rb.field.temperature * p_t - &full.temperatures[k]).amax());
    }
    (e_mean, e_field)
}

/// The input time scales of both default scenes (0.1 s ramp, 0.02 s flux rise, 0.2 s run).
const SCALES: [f64; 4] = [0.01, 0.03, 0.1, 0.3];

#[test]
fn prescribed_band_temperature_follows_the_fe_transient_with_shifted_modes() {
    let file = "scenes/slider_crank_heated.toml";
    let plain = scene_with(file, &[]);
    let rb0 = reduced(&plain);
    assert_eq!(rb0.n_t_modes, rb0.time_constants_s.len(), "no shifted modes unless asked for");
    let full =
        FullOrder::new(&plain, Path::new("scenes"), &rb0, END / SAMPLES as f64, SAMPLES, 40).expect("full order");
    let mut last = errors(&plain, &rb0, &full);
    println!(
        "static constraint modes only: T_mean error {:.3} K, field error {:.2} K (p_T {})",
        last.0, last.1, rb0.n_t
    );
    // The FE transient itself undershoots the ambient next to the band (quadratic elements
    // with a consistent capacity matrix under a front much thinner than an element).
    let fe_min = full.temperatures.iter().map(|t| t.min()).fold(0.0, f64::min);
    println!("FE transient: lowest temperature rise {fe_min:.1} K");
    // The quasi-static over-prediction the shifted modes remove (docs/accuracy.md: 393 K
    // against 359 K at 0.2 s).
    assert!(last.0 > 30.0 && last.1 > 200.0, "the static basis was expected to miss the transient: {last:?}");
    for scales in [&SCALES[2..3], &SCALES[1..3], &SCALES[..]] {
        let sc = scene_with(file, scales);
        let rb = reduced(&sc);
        assert_eq!(rb.n_t, rb0.n_t + scales.len(), "one shifted mode per time scale and band coordinate");
        let e = errors(&sc, &rb, &full);
        println!("time scales {scales:?}: T_mean error {:.3} K, field error {:.2} K (p_T {})", e.0, e.1, rb.n_t);
        assert!(e.0 < last.0 && e.1 < last.1, "more time scales must not be worse: {e:?} after {last:?}");
        last = e;
    }
    // With four scales: T_mean to 0.1 K and every node to 15 K of the 400 K rise (measured
    // 0.019 K and 8.4 K; with six scales 0.002 K and 4.3 K, the rest being truncation and the
    // two Crank–Nicolson discretisations).
    assert!(last.0 < 0.1 && last.1 < 15.0, "four time scales: {last:?}");
}

#[test]
fn heat_flux_peak_follows_the_fe_transient_with_shifted_load_responses() {
    let file = "scenes/slider_crank_heat_flux.toml";
    let mut plain = scene_with(file, &[]);
    plain.reduction.thermal_constraint_modes = Some(true);
    let rb0 = reduced(&plain);
    let full =
        FullOrder::new(&plain, Path::new("scenes"), &rb0, END / SAMPLES as f64, SAMPLES, 40).expect("full order");
    let peak = full.summaries.iter().map(|x| x[0]).fold(0.0, f64::max) - plain.body.material.reference_temperature;
    let e0 = errors(&plain, &rb0, &full);
    println!(
        "uniform torch coordinate, static: T_mean error {:.3} K, field error {:.2} K of a {peak:.0} K peak rise",
        e0.0, e0.1
    );
    // A uniform patch coordinate holds the torch band isothermal: the peak under it is lost
    // whatever the time scales (≈ 117 K measured with them).
    assert!(e0.1 > 80.0, "{e0:?}");
    // The flux as a load (no patch coordinate) with its shifted responses (K + C/τ)⁻¹ f.
    let mut sc = scene_with(file, &SCALES);
    sc.reduction.thermal_constraint_modes = Some(false);
    let rb = reduced(&sc);
    let e = errors(&sc, &rb, &full);
    println!(
        "flux load with time scales {SCALES:?}: T_mean error {:.4} K, field error {:.2} K (p_T {})",
        e.0, e.1, rb.n_t
    );
    // Measured 0.002 K and 3.0 K of the 267 K peak rise.
    assert!(e.0 < 0.05 && e.1 < 10.0, "{e:?}");
}

#[test]
fn inferred_time_scales_make_the_fmu_scene_follow_the_fe_transient() {
    // scenes/free_rod.toml (the FMU scene) lists no time scales: the scene infers them from
    // the band's 0.1 s ramp and its 0.2 s run (8 of them, 0.002 … 0.5 s).
    let file = "scenes/free_rod.toml";
    let s = scene::load(Path::new(file)).expect("scene loads");
    assert!(s.reduction.thermal_time_scales.is_none(), "the scene leaves them to inference");
    let (scales, why) = s.thermal_time_scales();
    println!("{why}: {scales:?}");
    assert_eq!(scales.len(), 8);
    assert!((scales[0] - 0.002).abs() < 1e-12 && (scales[7] - 0.5).abs() < 1e-12, "{scales:?}");
    let rb = reduced(&s);
    let plain = scene_with(file, &[]);
    let rb0 = reduced(&plain);
    let full =
        FullOrder::new(&plain, Path::new("scenes"), &rb0, END / SAMPLES as f64, SAMPLES, 40).expect("full order");
    let e0 = errors(&plain, &rb0, &full);
    let e = errors(&s, &rb, &full);
    println!(
        "static constraint modes: T_mean error {:.3} K; inferred time scales: {:.4} K, field error {:.2} K (p_T {})",
        e0.0, e.0, e.1, rb.n_t
    );
    // The quasi-static over-prediction (tens of kelvin) is gone: T_mean within 0.5 % of the
    // 400 K rise.
    assert!(e0.0 > 20.0, "{e0:?}");
    assert!(e.0 < 2.0, "{e:?}");
}

#[test]
fn heat_flux_patch_keeps_its_peak_with_default_settings() {
    // The heat-flux scene leaves both the patch form and the time scales to the defaults:
    // the flux is a load, the time scales are inferred.
    let file = "scenes/slider_crank_heat_flux.toml";
    let s = scene::load(Path::new(file)).expect("scene loads");
    assert!(s.reduction.thermal_constraint_modes.is_none() && s.reduction.thermal_time_scales.is_none());
    let rb = reduced(&s);
    assert_eq!(rb.n_t_inputs, 0, "no patch coordinate for the flux");
    let full = FullOrder::new(&s, Path::new("scenes"), &rb, END / SAMPLES as f64, SAMPLES, 40).expect("full order");
    let t_ref = s.body.material.reference_temperature;
    let rise = full.summaries.iter().map(|x| x[0]).fold(0.0, f64::max) - t_ref;
    let mut worst_peak = 0.0_f64;
    for (k, p_t) in reduced_transient(&s, &rb, 20).iter().enumerate() {
        let peak = (&rb.field.temperature * p_t).max() + t_ref;
        worst_peak = worst_peak.max((peak - full.summaries[k][0]).abs());
    }
    let (e_mean, e_field) = errors(&s, &rb, &full);
    println!(
        "default settings: peak within {worst_peak:.2} K of the FE transient's ({:.2} % of its {rise:.0} K rise), \
         T_mean {e_mean:.4} K, field {e_field:.2} K (p_T {})",
        100.0 * worst_peak / rise,
        rb.n_t
    );
    assert!(worst_peak < 0.02 * rise, "peak off by {worst_peak} K of {rise} K");
}
