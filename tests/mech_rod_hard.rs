//! Hard cases of the monolithic slider-crank with the real reduced connecting rod
//! (issue 3): energy balance of the elastic rod, crank speed near the
//! first bending resonance, a fine mesh with high modes and a large step, a thermal shock,
//! passage through the extreme slider positions, and a long run of 1,000 revolutions.
//!
//! Each case starts from a scene file in scenes/ and changes only what the case is about
//! (speed, mesh, modes, step, signal), so the rod is the one users run.

use crate::mech_rod_common;
use mech_rod_common::*;
use std::f64::consts::PI;
use thermoflex::model::monolithic::{self, SceneModel};
use thermoflex::model::{ROD, Recorder, RunReport, SLIDER, build_system, general_form, simulate};
use thermoflex::reduction::ReducedBody;
use thermoflex::scene::{MechanismSpec, MeshSource, PatchLoad, Scene, Signal};
use thermoflex::solver::GeneralizedAlpha;

fn set_speed(scene: &mut Scene, omega: f64) {
    let Some(MechanismSpec::SliderCrank { crank_speed, .. }) = scene.mechanism.as_mut() else { unreachable!() };
    *crank_speed = omega;
}

fn set_axial_divisions(scene: &mut Scene, n: usize) {
    let MeshSource::RoundBar { axial_divisions, .. } = &mut scene.body.mesh else { unreachable!() };
    *axial_divisions = n;
}

/// Largest |Φ| (position constraints) and ||θ| − 1| over the bodies at the current state.
fn drift(s: &GeneralizedAlpha) -> (f64, f64) {
    let (phi, _) = s.constraint_residuals();
    let unit = s.poses().iter().map(|p| (p.rot.as_ref().norm() - 1.0).abs()).fold(0.0, f64::max);
    (phi.amax(), unit)
}

/// Kinetic plus elastic (strain and thermal-stress) energy of the mechanism, J.
fn mechanical_energy(model: &SceneModel, s: &GeneralizedAlpha) -> f64 {
    s.energy() + model.rod.potential_energy(&s.config(ROD))
}

/// Power of the constraint forces −Jᵀλ on the system: −λᵀ J v = λᵀ Φ_t (only the driver
/// is rheonomic), W.
fn constraint_power(model: &SceneModel, s: &GeneralizedAlpha) -> f64 {
    let ev = model.mechanism.constraints(s.time(), s.poses(), s.velocities(), s.thermal_outputs());
    s.multipliers().dot(&ev.phi_t)
}

/// Run `n` steps, checking at every step that all sampled quantities are finite; returns
/// the samples.
fn run(model: &SceneModel, s: &mut GeneralizedAlpha, n: usize) -> Vec<[f64; 8]> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        s.step().unwrap_or_else(|e| panic!("step {i}: {e}"));
        let q = monolithic::sample(model, s);
        assert!(finite(&q), "non-finite sample at step {i}: {q:?}");
        out.push(q);
    }
    out
}

fn rod_length(rb: &ReducedBody) -> f64 {
    let (a, b) = (rb.interfaces[0].position, rb.interfaces[1].position);
    ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt()
}

#[test]
fn elastic_rod_energy_balance_driver_work() {
    // Elastic rod without structural damping, ρ∞ near 1 (little numerical dissipation): the
    // driver's work must equal the change of kinetic plus strain energy.
    let mut scene = load_scene("slider_crank_elastic");
    scene.effects.structural_damping = Some(false);
    set_axial_divisions(&mut scene, 15);
    scene.reduction.structural_modes = 6;
    let rb = reduce(&scene);
    let model = build(&scene, &rb);
    let period = 2.0 * PI / model.crank_speed;
    // 400 steps per revolution (h ≈ 1e-4 s) and ρ∞ = 0.95. Measured 2026-12-18: max
    // |ΔE − W| = 1.5e-3 J against max |W| = 3.1 J.
    let n_rev = 400;
    let mut s = GeneralizedAlpha::new(&model.mechanism, period / n_rev as f64, 0.95, Default::default()).unwrap();
    let e0 = mechanical_energy(&model, &s);
    let (mut work, mut p_prev) = (0.0, constraint_power(&model, &s));
    let (mut worst, mut w_scale, mut e_scale) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..n_rev {
        s.step().unwrap();
        let p = constraint_power(&model, &s);
        work += 0.5 * s.step_size() * (p + p_prev);
        p_prev = p;
        let de = mechanical_energy(&model, &s) - e0;
        worst = worst.max((de - work).abs());
        w_scale = w_scale.max(work.abs());
        e_scale = e_scale.max(de.abs());
    }
    eprintln!(
        "energy balance over 1 rev: max |ΔE − W| = {worst:e} J, max |W| = {w_scale:e} J, max |ΔE| = {e_scale:e} J"
    );
    // The kinetic energy swings by ~0.1 J per half revolution; the balance is closed to the
    // O(h²) error of the trapezoidal work integral and of the scheme (Ω h = 0.031 rad:
    // ~1e-3 relative) — bound 1 % of the energy swing.
    assert!(e_scale > 1e-2, "the test must exchange energy ({e_scale:e} J)");
    assert!(worst < 1e-2 * w_scale, "energy balance error {worst:e} J vs {w_scale:e} J");
}

#[test]
fn crank_speed_at_the_first_bending_resonance_stays_stable() {
    // The crank speed raised onto the rod's first bending mode in the mechanism. The rod is
    // held by a spherical and a universal joint, so that mode is close to the pinned–pinned
    // one, f_pp ≈ (π² / 22.373) f₁ with f₁ the first clamped-interface (fixed-interface)
    // frequency of the reduction (Euler–Bernoulli ratio of the two first eigenvalues).
    // The crank is shortened so that Ω² r — the inertia loading — stays that of the default
    // scene (150 rad/s, r = 0.15 m): at the default crank length the resonant response of
    // the (linear, lightly damped) model reaches metres, far outside the model's range, and
    // no integrator should be asked to follow it (measured: 7 cm after 25 steps, 2 m after
    // 367). What must hold: the response builds up (it is a resonance), stays bounded,
    // is converged in the step (100 and 200 steps per revolution agree), and Newton
    // converges with the constraints and Euler parameters exact.
    let mut scene = load_scene("slider_crank_elastic");
    set_axial_divisions(&mut scene, 15);
    let rb0 = reduce(&scene);
    let f1 = rb0.frequencies_hz[0];
    let omega = 2.0 * PI * f1 * PI * PI / 22.373;
    set_speed(&mut scene, omega);
    let Some(MechanismSpec::SliderCrank { crank_length, .. }) = scene.mechanism.as_mut() else { unreachable!() };
    *crank_length *= (150.0 / omega).powi(2);
    eprintln!("f₁ = {f1:.1} Hz → Ω = {omega:.1} rad/s (f_pp), crank length {:.3e} m", *crank_length);
    let model = build(&scene, &rb0);
    let period = 2.0 * PI / omega;
    let l = rod_length(&rb0);
    // Largest mid-span deflection per two revolutions, 10 revolutions, at ρ∞ = 0.5.
    let envelope = |steps_per_rev: usize| -> (Vec<f64>, GeneralizedAlpha<'_>) {
        let mut s =
            GeneralizedAlpha::new(&model.mechanism, period / steps_per_rev as f64, 0.5, Default::default()).unwrap();
        let hist = run(&model, &mut s, 10 * steps_per_rev);
        let env =
            hist.chunks(2 * steps_per_rev).map(|c| c.iter().map(|q| q[3].hypot(q[4])).fold(0.0, f64::max)).collect();
        (env, s)
    };
    let (coarse, s) = envelope(100);
    let (fine, _) = envelope(200);
    let st = s.stats();
    let (phi, unit) = drift(&s);
    eprintln!(
        "envelope per 2 rev: {coarse:.3?} (200 steps/rev: {fine:.3?}); Newton {} it / {} steps (max {}), fallbacks {}",
        st.iterations, st.steps, st.max_iterations_in_step, st.fallbacks
    );
    let rel = coarse.iter().zip(&fine).map(|(c, f)| (c - f).abs() / f).fold(0.0, f64::max);
    eprintln!("largest relative difference of the envelopes, h vs h/2: {rel:.1e}");
    // Resonance: measured growth 1.7e-2 → 7.2e-2 m over the 10 revolutions (ζ = 0.01).
    assert!(coarse[4] > 2.5 * coarse[0], "no build-up: {coarse:?}");
    // Bounded: below 0.5 L.
    assert!(coarse.iter().all(|&d| d < 0.5 * l), "{coarse:?}");
    // Converged in h: the envelopes of h and h/2 agree to 1 % (measured 2.6e-3).
    for (c, f) in coarse.iter().zip(&fine) {
        assert!((c - f).abs() < 1e-2 * f, "h vs h/2: {coarse:?} vs {fine:?}");
    }
    assert!(phi < 1e-9 && unit < 1e-12);
    assert!(st.max_iterations_in_step < 20, "{st:?}");
}

#[test]
fn fine_mesh_high_modes_large_step_stays_stable() {
    // The default 30-layer hex20 mesh with 24 structural modes (highest frequencies in the
    // tens of kHz) and h = 1e-3 s: ω_max h ≫ 1, which ρ∞ = 0.5 damps instead of resolving.
    let mut scene = load_scene("slider_crank_elastic");
    scene.reduction.structural_modes = 24;
    let rb = reduce(&scene);
    let f_max = rb.frequencies_hz.iter().copied().fold(0.0, f64::max);
    eprintln!("24 modes: {:.0} … {f_max:.0} Hz, ω_max h = {:.0}", rb.frequencies_hz[0], 2.0 * PI * f_max * 1e-3);
    assert!(2.0 * PI * f_max * 1e-3 > 50.0, "the case must be stiff");
    let model = build(&scene, &rb);
    // The first step from the perturbed starting value a₀ = v̇(Δα h) diverges here (the light
    // interface coordinates accelerate at ~5e5 at t = 0); the solver redoes it from a₀ = v̇₀.
    let mut s = GeneralizedAlpha::new(&model.mechanism, 1e-3, 0.5, Default::default()).unwrap();
    let hist = run(&model, &mut s, 200);
    eprintln!("plain start used: {}", s.stats().plain_start);
    let l = rod_length(&rb);
    let d_max = hist.iter().map(|q| q[3].hypot(q[4])).fold(0.0, f64::max);
    // The slider still follows the closed form up to the rod's tiny elastic stretch.
    let xs_err = hist.iter().map(|q| (q[2] - x_s(l, q[1])).abs()).fold(0.0, f64::max);
    let (phi, unit) = drift(&s);
    eprintln!("h = 1e-3 s, 200 steps: max deflection {d_max:e} m, max |x_s − rigid| {xs_err:e} m, |Φ| {phi:e}");
    // Bounds: the default-step run has a start-up deflection of 1.8e-2 m (forced response
    // 3.3 mm) and a slider deviation of ~1e-5 m; an unstable run leaves 0.1 L and 1e-3 m.
    assert!(d_max < 0.1 * l && xs_err < 1e-3, "deflection {d_max:e}, slider {xs_err:e}");
    assert!(phi < 1e-9 && unit < 1e-12);
}

#[test]
fn thermal_shock_stays_stable() {
    // The heated scene with its ramp replaced by a 600 K step of the band temperature at
    // t = 0.01 s (over 1e-7 s, far inside one step of 1e-4 s).
    let mut scene = load_scene("slider_crank_heated");
    set_axial_divisions(&mut scene, 15);
    let t_ref = scene.body.material.reference_temperature;
    let hot = t_ref + 600.0;
    for p in &mut scene.body.patches {
        if let PatchLoad::Temperature { temperature } = &mut p.load {
            *temperature = Signal::Table { time: vec![0.0, 0.01, 0.01 + 1e-7], value: vec![t_ref, t_ref, hot] };
        }
    }
    let rb = reduce(&scene);
    let model = build(&scene, &rb);
    let mut s = monolithic::solver(&scene, &model).unwrap();
    let hist = run(&model, &mut s, 600);
    let l = rod_length(&rb);
    let before = &hist[98];
    assert!((before[6] - t_ref).abs() < 1e-9, "cold before the shock");
    let t_max = hist.iter().map(|q| q[6]).fold(0.0, f64::max);
    let t_min = hist.iter().map(|q| q[6]).fold(f64::INFINITY, f64::min);
    let el = hist.iter().map(|q| q[5]).collect::<Vec<_>>();
    let d_max = hist.iter().map(|q| q[3].hypot(q[4])).fold(0.0, f64::max);
    let (phi, unit) = drift(&s);
    eprintln!(
        "shock: T_max {t_max:.2} K (patch {hot:.2} K), elongation at end {:e} m, max deflection {d_max:e} m",
        el.last().unwrap()
    );
    // The peak is the prescribed patch temperature (a maximum principle; the reduced field
    // holds the patch exactly through its constraint mode, overshoot elsewhere from modal
    // truncation bounded by 2 % of ΔT).
    assert!(t_max < hot + 0.02 * 600.0 && t_max > hot - 1e-6 && t_min >= t_ref - 1e-9);
    // The rod heats and stretches after the shock, less than with the whole rod at ΔT.
    let e_end = *el.last().unwrap();
    assert!(e_end > 0.0 && e_end < 1.2e-5 * l * 600.0, "elongation {e_end:e}");
    // The deflection is the mechanical start-up transient (1.8e-2 m without heating, the
    // heated band is axisymmetric): bound 0.1 L.
    assert!(d_max < 0.1 * l && phi < 1e-9 && unit < 1e-12);
}

#[test]
fn passes_the_extreme_positions() {
    // Steps landing exactly on φ = π/2 and 3π/2, where the slider stops and reverses
    // (ẋ_s = e r Ω cos φ / x_s = 0), over two revolutions of the elastic rod.
    // Strong modal damping (ζ = 0.5) so the start-up vibration is gone by the second
    // revolution, where the extremes are checked; 400 steps per revolution.
    let mut scene = load_scene("slider_crank_elastic");
    set_axial_divisions(&mut scene, 15);
    scene.reduction.damping_ratio = 0.5;
    let rb = reduce(&scene);
    let model = build(&scene, &rb);
    let omega = model.crank_speed;
    let n_rev = 400;
    let mut s =
        GeneralizedAlpha::new(&model.mechanism, 2.0 * PI / omega / n_rev as f64, 0.8, Default::default()).unwrap();
    let l = rod_length(&rb);
    let k = model.mechanism.vel_range(SLIDER).start;
    let mut checked = 0;
    for i in 1..=2 * n_rev {
        let st = s.step().unwrap();
        assert!(st.iterations < 20);
        if i > n_rev && i % (n_rev / 4) == 0 && (i / (n_rev / 4)) % 2 == 1 {
            let q = monolithic::sample(&model, &s);
            let v = s.velocities()[k];
            // At the extremes the slider is at x_s(π/2) = √(L² − e² − r² ± 2 e r) up to the
            // rod's elastic stretch (~1e-6 m at 150 rad/s), and nearly at rest: its speed is
            // bounded by the elastic vibration velocity, far below the peak e r Ω / x_s·… ≈
            // 1 m/s of the rigid mechanism.
            assert!((q[2] - x_s(l, q[1])).abs() < 1e-4, "x_s {} vs {}", q[2], x_s(l, q[1]));
            assert!(v.abs() < 2e-2, "slider speed {v} m/s at φ = {}", q[1]);
            checked += 1;
        }
    }
    assert_eq!(checked, 2);
    let (phi, unit) = drift(&s);
    assert!(phi < 1e-9 && unit < 1e-12);
}

/// `revs` revolutions of the coarse elastic rod (8 hex20 layers, 4 modes; 200 steps per
/// revolution, ρ∞ = 0.5 — at 100 steps per revolution Newton fails in the start-up
/// transient, see the report; modal damping on): the peak energy of each revolution
/// repeats, the constraints do not drift, the Euler parameters stay unit.
fn long_run(revs: usize) {
    let mut scene = load_scene("slider_crank_elastic");
    set_axial_divisions(&mut scene, 8);
    scene.reduction.structural_modes = 4;
    scene.reduction.damping_ratio = 0.1;
    let rb = reduce(&scene);
    let model = build(&scene, &rb);
    let n_rev = 200;
    let period = 2.0 * PI / model.crank_speed;
    let mut s = GeneralizedAlpha::new(&model.mechanism, period / n_rev as f64, 0.5, Default::default()).unwrap();
    let (mut phi_max, mut unit_max) = (0.0f64, 0.0f64);
    let mut e_rev = Vec::new();
    for _rev in 0..revs {
        let mut e_max = 0.0f64;
        for _ in 0..n_rev {
            s.step().expect("step converges");
            e_max = e_max.max(mechanical_energy(&model, &s));
        }
        let (phi, unit) = drift(&s);
        phi_max = phi_max.max(phi);
        unit_max = unit_max.max(unit);
        e_rev.push(e_max);
    }
    let (e_first, e_last) = (e_rev[10], e_rev[revs - 1]);
    let spread = e_rev[10..].iter().fold(0.0f64, |m, &e| m.max((e - e_first).abs()));
    let st = s.stats();
    eprintln!(
        "{revs} rev: peak energy rev 10 {e_first:e} J, last {e_last:e} J, max spread {spread:e} J; |Φ| ≤ {phi_max:e}, ||θ|−1| ≤ {unit_max:e}; {} steps, {} Newton it, {} factorisations",
        st.steps, st.iterations, st.jacobian_updates
    );
    // Driven periodic motion: the peak energy per revolution is the same every revolution
    // once the start-up transient has decayed (ζ = 0.1: e^(−ζ ω₁ 10 T) ≈ 1e-15): bound
    // 1e-3 relative. The position constraints hold to the Newton tolerance (≈ 1e-11 m),
    // bound 1e-9 m; the quaternion norm drifts by round-off per step, bound 1e-10.
    assert!(spread < 1e-3 * e_first, "energy spread {spread:e} J");
    assert!(phi_max < 1e-9 && unit_max < 1e-10);
}

#[test]
fn thirty_revolutions_bounded_energy_and_drift() {
    long_run(30);
}

#[test]
fn thousand_revolutions_bounded_energy_and_drift() {
    // 200,000 steps: about 19 s in the dev profile with the structural tangent (it took
    // about 8 min with the finite-difference iteration matrix).
    long_run(1000);
}

/// The rod hinged at interface `marker` (0: the frame origin; 1: the far end, whose
/// position and rotation come from the interface rows) spinning about it.
fn spinning_rod(marker: usize) {
    // A conservative flexible system without a driver: the elastic rod (damping off)
    // hinged at end0 to ground by a spherical joint, spinning at 50 rad/s about the body z
    // axis through the joint, no gravity. Kinetic plus strain energy must stay constant;
    // the start (undeformed rod) excites the centrifugal stretch and bending.
    use nalgebra::{DVector, Matrix3, UnitQuaternion, Vector3};
    use thermoflex::body::FlexibleBody;
    use thermoflex::mechanism::{Attach, Frame, JointKind, Mechanism, Pose};
    let mut scene = load_scene("slider_crank_elastic");
    scene.effects.structural_damping = Some(false);
    set_axial_divisions(&mut scene, 15);
    scene.reduction.structural_modes = 6;
    let rb = reduce(&scene);
    let rod = FlexibleBody::try_new(&rb).unwrap();
    let mut mech = Mechanism::new(Vector3::zeros());
    let mut v0 = DVector::zeros(6 + rb.n_f);
    v0[5] = 50.0;
    // Rigid rotation about the hinge: Ṙ = ω × (R − hinge).
    if marker == 1 {
        v0[1] = -50.0 * rod_length(&rb);
    }
    let r0 = if marker == 0 { Vector3::zeros() } else { -Vector3::new(rod_length(&rb), 0.0, 0.0) };
    mech.add_body(
        "rod",
        Box::new(rod.clone()),
        Pose { r: r0, rot: UnitQuaternion::identity(), p_f: vec![0.0; rb.n_f] },
        v0,
    )
    .unwrap();
    let hinge = Frame { position: Vector3::zeros(), rotation: Matrix3::identity() };
    mech.add_joint(JointKind::Spherical, Attach::Ground(hinge), Attach::Marker { body: 0, marker }).unwrap();
    mech.make_consistent(1e-12).unwrap();
    let energy = |s: &GeneralizedAlpha| s.energy() + rod.potential_energy(&s.config(0));
    for h in [1e-4, 5e-5] {
        let mut s = GeneralizedAlpha::new(&mech, h, 0.95, Default::default()).unwrap();
        let e0 = energy(&s);
        let mut worst = 0.0f64;
        let mut res = Ok(());
        while s.time() < 0.02 {
            if let Err(e) = s.step() {
                res = Err(e);
                break;
            }
            worst = worst.max((energy(&s) - e0).abs());
        }
        let q = rod.elongation(&s.config(0));
        eprintln!(
            "spinning rod (hinge at marker {marker}) h = {h:e}: E0 {e0:e} J, max |E − E0| {worst:e} J, elongation {q:e} m, end t {:.4}, {:?}",
            s.time(),
            res.as_ref().err()
        );
        // Measured at h = 1e-4 s: 2.2e-7 E0 hinged at end0, 3.8e-5 E0 hinged at end1 (the
        // hinge there holds an interface coordinate, so the unresolved axial mode, ω h ≈ 2.4,
        // is excited and slightly damped by ρ∞ = 0.95); O(h²) plus that dissipation.
        // Bound 1e-4 E0; an energy leak through inconsistent joint kinematics is larger.
        assert!(res.is_ok() && worst < 1e-4 * e0, "energy drift {worst:e} J of {e0:e} J");
    }
}

#[test]
fn rod_spinning_on_a_spherical_joint_at_end0_conserves_energy() {
    spinning_rod(0);
}

#[test]
fn rod_spinning_on_a_spherical_joint_at_end1_conserves_energy() {
    spinning_rod(1);
}

#[test]
fn undriven_elastic_slider_crank_conserves_energy() {
    // Measured 2026-12-18 (ρ∞ = 0.95, 0.02 s): max |E − E0| / E0 = 1.8e-5 at h = 1e-4 s;
    // the drift must shrink at about the scheme's second order (factor ≥ 3 per halving) and
    // be below 1e-5 E0 at h = 5e-5 s. An energy leak of the joints or the body would not
    // shrink with h.
    let d1 = undriven_slider_crank_drift(1e-4);
    let d2 = undriven_slider_crank_drift(5e-5);
    eprintln!("undriven slider-crank: drift/E0 {d1:e} (h = 1e-4), {d2:e} (h = 5e-5), ratio {:.2}", d1 / d2);
    assert!(d1 / d2 > 3.0 && d2 < 1e-5, "drift {d1:e} → {d2:e}");
}

/// The undriven elastic slider-crank at step `h`: max |E − E0| / E0 over 0.02 s.
fn undriven_slider_crank_drift(h: f64) -> f64 {
    // The default slider-crank without its driver: the crank starts at
    // 150 rad/s and turns freely, the elastic rod without damping; a conservative system,
    // so kinetic plus strain energy must stay constant (isolates the joints on the rod's
    // markers from the driver's work).
    use nalgebra::{DVector, Matrix3, Rotation3, UnitQuaternion, Vector3};
    use thermoflex::body::{Body, FlexibleBody, RigidBody};
    use thermoflex::mechanism::{Attach, Frame, JointKind, Mechanism, Pose};
    let mut scene = load_scene("slider_crank_elastic");
    scene.effects.structural_damping = Some(false);
    set_axial_divisions(&mut scene, 15);
    scene.reduction.structural_modes = 6;
    let rb = reduce(&scene);
    let rod = FlexibleBody::try_new(&rb).unwrap();
    let (r, e, omega, l) = (R, E, 150.0, rod_length(&rb));
    let zx = Matrix3::from_columns(&[Vector3::y(), Vector3::z(), Vector3::x()]);
    let mut mech = Mechanism::new(Vector3::zeros());
    let crank_mass = 0.5;
    let ic = crank_mass * r * r / 12.0;
    let crank = RigidBody::from_com(
        crank_mass,
        Vector3::new(0.0, 0.0, 0.5 * r),
        Matrix3::from_diagonal(&Vector3::new(ic, ic, 1e-3 * ic)),
    )
    .with_marker(Vector3::zeros(), zx)
    .with_marker(Vector3::new(0.0, 0.0, r), Matrix3::identity());
    let mut vc = DVector::zeros(6);
    vc[3] = omega;
    mech.add_body("crank", Box::new(crank), Pose::rigid(Vector3::zeros(), UnitQuaternion::identity()), vc).unwrap();
    let pin = Vector3::new(0.0, 0.0, r);
    let slider_pos = Vector3::new(x_s(l, 0.0), -e, 0.0);
    let u0 = (slider_pos - pin).normalize();
    let y0 = Vector3::z().cross(&u0).normalize();
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
        u0,
        y0,
        u0.cross(&y0),
    ])));
    mech.add_body(
        "rod",
        Box::new(rod.clone()),
        Pose { r: pin, rot, p_f: vec![0.0; rb.n_f] },
        DVector::zeros(6 + rb.n_f),
    )
    .unwrap();
    let ms = 0.5 * rod.mass();
    let slider = RigidBody::from_com(ms, Vector3::zeros(), Matrix3::from_diagonal_element(ms * 0.02 * 0.02 / 6.0))
        .with_marker(Vector3::zeros(), zx)
        .with_marker(Vector3::zeros(), Matrix3::identity());
    mech.add_body("slider", Box::new(slider), Pose::rigid(slider_pos, UnitQuaternion::identity()), DVector::zeros(6))
        .unwrap();
    let mk = |body, marker| Attach::Marker { body, marker };
    mech.add_joint(JointKind::Revolute, Attach::Ground(Frame { position: Vector3::zeros(), rotation: zx }), mk(0, 0))
        .unwrap();
    mech.add_joint(JointKind::Spherical, mk(0, 1), mk(1, 0)).unwrap();
    mech.add_joint(JointKind::Universal { axis_a: Vector3::y(), axis_b: Vector3::z() }, mk(1, 1), mk(2, 1)).unwrap();
    mech.add_joint(
        JointKind::Prismatic,
        Attach::Ground(Frame { position: Vector3::new(0.0, -e, 0.0), rotation: zx }),
        mk(2, 0),
    )
    .unwrap();
    mech.make_consistent(1e-12).unwrap();
    let energy = |s: &GeneralizedAlpha| s.energy() + rod.potential_energy(&s.config(1));
    let mut s = GeneralizedAlpha::new(&mech, h, 0.95, Default::default()).unwrap();
    let e0 = energy(&s);
    let (mut worst, mut el) = (0.0f64, 0.0f64);
    let mut res = Ok(());
    while s.time() < 0.02 {
        if let Err(err) = s.step() {
            res = Err(err);
            break;
        }
        worst = worst.max((energy(&s) - e0).abs());
        el = el.max(rod.elongation(&s.config(1)).abs());
    }
    eprintln!(
        "undriven slider-crank h = {h:e}: E0 {e0:e} J, max |E − E0| {worst:e} J, max |elongation| {el:e} m, t {:.4}, {:?}",
        s.time(),
        res.as_ref().err()
    );
    assert!(res.is_ok(), "{res:?}");
    worst / e0
}

/// Crank and elastic rod closed by a joint between the rod's end1 and ground at
/// P = (√(L² − r²), 0, 0) on the crank axis: the crank turns freely (150 rad/s at t = 0),
/// the rod sweeps a cone; a conservative system. Returns max |E − E0| / E0 over 0.02 s.
fn cone(universal: bool) -> f64 {
    cone_with(universal, 1e-4, 0.95, 0.02)
}

fn cone_with(universal: bool, h: f64, rho: f64, t_end: f64) -> f64 {
    use nalgebra::{DVector, Matrix3, Rotation3, UnitQuaternion, Vector3};
    use thermoflex::body::{FlexibleBody, RigidBody};
    use thermoflex::mechanism::{Attach, Frame, JointKind, Mechanism, Pose};
    let mut scene = load_scene("slider_crank_elastic");
    scene.effects.structural_damping = Some(false);
    set_axial_divisions(&mut scene, 15);
    scene.reduction.structural_modes = 6;
    let rb = reduce(&scene);
    let rod = FlexibleBody::try_new(&rb).unwrap();
    let (r, l) = (R, rod_length(&rb));
    let zx = Matrix3::from_columns(&[Vector3::y(), Vector3::z(), Vector3::x()]);
    let mut mech = Mechanism::new(Vector3::zeros());
    let ic = 0.5 * r * r / 12.0;
    let crank = RigidBody::from_com(
        0.5,
        Vector3::new(0.0, 0.0, 0.5 * r),
        Matrix3::from_diagonal(&Vector3::new(ic, ic, 1e-3 * ic)),
    )
    .with_marker(Vector3::zeros(), zx)
    .with_marker(Vector3::new(0.0, 0.0, r), Matrix3::identity());
    let mut vc = DVector::zeros(6);
    vc[3] = 150.0;
    mech.add_body("crank", Box::new(crank), Pose::rigid(Vector3::zeros(), UnitQuaternion::identity()), vc).unwrap();
    let pin = Vector3::new(0.0, 0.0, r);
    let p = Vector3::new((l * l - r * r).sqrt(), 0.0, 0.0);
    let u0 = (p - pin).normalize();
    let y0 = Vector3::z().cross(&u0).normalize();
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
        u0,
        y0,
        u0.cross(&y0),
    ])));
    mech.add_body(
        "rod",
        Box::new(rod.clone()),
        Pose { r: pin, rot, p_f: vec![0.0; rb.n_f] },
        DVector::zeros(6 + rb.n_f),
    )
    .unwrap();
    let mk = |body, marker| Attach::Marker { body, marker };
    mech.add_joint(JointKind::Revolute, Attach::Ground(Frame { position: Vector3::zeros(), rotation: zx }), mk(0, 0))
        .unwrap();
    mech.add_joint(JointKind::Spherical, mk(0, 1), mk(1, 0)).unwrap();
    let end = Attach::Ground(Frame { position: p, rotation: Matrix3::identity() });
    let kind = if universal {
        JointKind::Universal { axis_a: Vector3::y(), axis_b: Vector3::z() }
    } else {
        JointKind::Spherical
    };
    mech.add_joint(kind, mk(1, 1), end).unwrap();
    mech.make_consistent(1e-12).unwrap();
    let energy = |s: &GeneralizedAlpha| s.energy() + rod.potential_energy(&s.config(1));
    let mut s = GeneralizedAlpha::new(&mech, h, rho, Default::default()).unwrap();
    // The rod starts as a rigid body (the crank's motion is reachable by rigid-body motion,
    // with redundant rigid-body rows: 12 coordinates, 12 rows, one degree of freedom), not
    // with its nearly massless interface coordinates whipping.
    let v_f = s.velocities().rows(12, rb.n_f).amax();
    assert!(v_f < 1e-9, "initial elastic rates {v_f:e}");
    let e0 = energy(&s);
    let mut worst = 0.0f64;
    while s.time() < t_end {
        if let Err(err) = s.step() {
            eprintln!("cone (universal {universal}): {err}");
            return f64::INFINITY;
        }
        worst = worst.max((energy(&s) - e0).abs());
    }
    eprintln!("cone (universal {universal}): E0 {e0:e} J, max |E − E0| {worst:e} J");
    worst / e0
}

#[test]
fn crank_rod_cone_with_spherical_end_conserves_energy() {
    // Measured 1.3e-5 E0 over 0.02 s at h = 1e-4 s, ρ∞ = 0.95 (7.2e-4 before 2026-12-22,
    // when the consistent start put the crank's motion into the rod's interface coordinates
    // because the rigid-body rows, with the rod's free spin, were redundant). Bound 1e-4.
    assert!(cone(false) < 1e-4);
}

#[test]
fn crank_rod_cone_with_universal_end_conserves_energy() {
    // The universal joint holds the rod's spin through its end1 marker rotation (the
    // rotation rows of the interface, including the twist constraint mode). At the default
    // step, h = 1e-4 s, ρ∞ = 0.95, over 0.02 s: measured 1.8e-5 E0 (bound 1e-4). Until
    // 2026-12-22 this case was unstable there (Newton failed at 1.8 ms): the consistent
    // start, unable to use the redundant rigid-body rows, had the rod's twist coordinate
    // moving at 1350 /s (see Mechanism::least_change).
    let d0 = cone_with(true, 1e-4, 0.95, 0.02);
    eprintln!("cone with universal end, h = 1e-4 s: drift/E0 {d0:e}");
    assert!(d0 < 1e-4, "{d0:e}");
    // Second order in h over 2 ms: measured 3.6e-7, 8.8e-8, 2.2e-8 E0 at h = 2e-5, 1e-5,
    // 5e-6 s (ratio 4.0 per halving); a non-conservative joint or body would not converge.
    let d: Vec<f64> = [2e-5, 1e-5, 5e-6].iter().map(|&h| cone_with(true, h, 0.95, 0.002)).collect();
    eprintln!("cone with universal end: drift/E0 {d:?}");
    assert!(d[0] / d[1] > 3.5 && d[1] / d[2] > 3.5 && d[2] < 1e-7, "{d:?}");
}

/// Newton work per step on the default scenes (a) and (c) at their step h = 1e-4 s in steady
/// running (steps 4000–5000, t = 0.4–0.5 s, after the start-up transient and the heated
/// scene's temperature ramp): the structured iteration matrix is rebuilt once per step, and
/// with the quadratic predictor and the thermal block solved first (the heat equation does
/// not depend on the mechanics) two mechanical iterations suffice. Measured 2.0 on both;
/// bound 2.3 (a third iteration in more than 30 % of the steps means the predictor or the
/// matrix lost accuracy). While the rod's temperature changes fast (the ramp, t < 0.2 s)
/// its thermal growth moves the joint ends each step, which the predictor of Δq does not
/// anticipate: 2.4–3.3 iterations per step there.
#[test]
fn newton_iterations_per_step_on_the_default_scenes() {
    for name in ["slider_crank_heated", "slider_crank_elastic"] {
        let scene = load_scene(name);
        let rb = reduce(&scene);
        let model = build(&scene, &rb);
        let mut s = monolithic::solver(&scene, &model).unwrap();
        for _ in 0..4000 {
            s.step().unwrap();
        }
        let before = s.stats();
        for _ in 0..1000 {
            s.step().unwrap();
        }
        let st = s.stats();
        let per_step = (st.iterations - before.iterations) as f64 / 1000.0;
        let updates = (st.jacobian_updates - before.jacobian_updates) as f64 / 1000.0;
        eprintln!(
            "{name}: {per_step} Newton iterations and {updates} factorisations per step, {} fallbacks",
            st.fallbacks
        );
        assert!(per_step <= 2.3, "{name}: {per_step} iterations per step");
        assert!(updates <= 1.0 && st.fallbacks == 0, "{name}: {st:?}");
    }
}

/// What the Newton tolerance costs and leaves (`solver.newton_rtol`), on the slider-crank
/// with an elastic rod over 0.02 s: the answer at the default 1e-9 against a tight 1e-12
/// (the Newton error) lies at least a thousand times below the step's own error (h against
/// h/2, both tight) in the slider position and the mid-span deflection, and the iterations
/// per step rise as the tolerance tightens (loosening to 1e-6 saves some). Measured: Newton
/// error 1e-10–1e-9 m against a step error of 1e-6–1e-5 m (docs/performance.md, "Newton
/// tolerance", has the full-length figures).
#[test]
fn newton_tolerance_error_and_cost() {
    let mut scene = load_scene("slider_crank_elastic");
    let rb = reduce(&scene);
    let model = build(&scene, &rb);
    let end = 0.02;
    let mut run = |h: f64, rtol: f64| {
        scene.solver.step = h;
        scene.solver.newton_rtol = Some(rtol);
        // The tight runs tighten the absolute part too (1e-11 would bound them).
        scene.solver.newton_atol = Some(if rtol < 1e-9 { 1e-14 } else { 1e-11 });
        let mut s = monolithic::solver(&scene, &model).unwrap();
        let mut samples = Vec::new();
        let every = (1e-4 / h).round() as usize;
        for k in 0..(end / h).round() as usize {
            s.step().unwrap();
            if (k + 1) % every == 0 {
                samples.push(monolithic::sample(&model, &s));
            }
        }
        (samples, s.stats().iterations as f64 / s.stats().steps as f64)
    };
    let (tight, it_tight) = run(1e-4, 1e-12);
    let (default, it_default) = run(1e-4, 1e-9);
    let (loose, it_loose) = run(1e-4, 1e-6);
    let (half, _) = run(5e-5, 1e-12);
    // Max over the samples of |a − b| in column q (2 slider, 3/4 deflection y/z).
    let diff = |a: &[[f64; 8]], b: &[[f64; 8]], q: usize| {
        a.iter().zip(b).map(|(x, y)| (x[q] - y[q]).abs()).fold(0.0, f64::max)
    };
    for (q, name) in [(2, "slider position"), (3, "deflection y"), (4, "deflection z")] {
        let newton = diff(&default, &tight, q);
        let step = diff(&tight, &half, q);
        eprintln!(
            "{name}: Newton error {newton:.2e} m at 1e-9 ({:.2e} at 1e-6), step error {step:.2e} m",
            diff(&loose, &tight, q)
        );
        assert!(newton < 1e-3 * step, "{name}: Newton error {newton:e} against step error {step:e}");
    }
    eprintln!("iterations per step: {it_loose} (1e-6), {it_default} (1e-9), {it_tight} (1e-12)");
    assert!(it_loose < it_default && it_default < it_tight, "{it_loose} {it_default} {it_tight}");
}

// The hard cases as a user runs them: through the general form and `model::simulate`, as
// `thermoflex simulate` does, with the scene's own solver settings (ρ∞ = 0.8, the default
// Newton options) and only the case's keys changed. The hand-tuned variants above (ρ∞ = 0.5)
// are extra cases.

/// `thermoflex simulate`'s run of a format-1 scene: the history and the report.
fn run_as_simulate(scene: &Scene, rb: &ReducedBody) -> (Recorder, RunReport) {
    let mut rod = rb.clone();
    rod.name = "rod".into();
    let general = general_form(scene, &rod).expect("general form").expect("a mechanism");
    let model = build_system(&general, &[rod]).expect("model builds");
    let mut rec = Recorder::default();
    let report = simulate(&model, &mut rec);
    (rec, report)
}

/// Largest |a − b| of column `name` at the sample times the two histories share.
fn max_difference(a: &Recorder, b: &Recorder, name: &str) -> f64 {
    let (ta, tb) = (a.column("time").unwrap(), b.column("time").unwrap());
    let (ya, yb) = (a.column(name).unwrap(), b.column(name).unwrap());
    ta.iter()
        .zip(&ya)
        .filter_map(|(t, y)| tb.iter().position(|s| (s - t).abs() < 1e-12).map(|j| (y - yb[j]).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn fine_mesh_high_modes_large_step_at_the_scene_settings() {
    // 24 structural modes at h = 1e-3 s with the scene's ρ∞ = 0.8: the full step diverges
    // in Newton; the step is split into substeps and the run completes on the user's grid.
    let mut scene = load_scene("slider_crank_elastic");
    scene.reduction.structural_modes = 24;
    scene.solver.step = 1e-3;
    assert_eq!(scene.solver.rho_inf, 0.8, "the case is about the scene's own ρ∞");
    let rb = reduce(&scene);
    let (rec, report) = run_as_simulate(&scene, &rb);
    eprintln!("{report:?}");
    assert!(report.completed(), "{:?}", report.failure);
    assert!(report.split_steps > 0, "the case must need substeps: {report:?}");
    assert_eq!(rec.rows.len(), 21, "the output grid is the scene's (every 10 steps of 0.2 s)");
    let l = rod_length(&rb);
    let (t, phi, xs) =
        (rec.column("time").unwrap(), rec.column("crank_angle").unwrap(), rec.column("slider_position").unwrap());
    let dy = rec.column("rod_midspan_deflection_y").unwrap();
    let dz = rec.column("rod_midspan_deflection_z").unwrap();
    let d_max = dy.iter().zip(&dz).map(|(y, z)| y.hypot(*z)).fold(0.0, f64::max);
    let xs_err = phi.iter().zip(&xs).map(|(p, x)| (x - x_s(l, *p)).abs()).fold(0.0, f64::max);
    eprintln!(
        "max deflection {d_max:e} m, max |x_s − rigid| {xs_err:e} m at {} samples to t = {}",
        t.len(),
        t[t.len() - 1]
    );
    // As the ρ∞ = 0.5 case: an unstable run leaves 0.1 L and 1e-3 m.
    assert!(d_max < 0.1 * l && xs_err < 1e-3, "deflection {d_max:e}, slider {xs_err:e}");
}

/// The scene run at 20 times its step against the run at its own step.
fn twenty_times_the_step(name: &str) -> (RunReport, Recorder, Recorder) {
    let mut scene = load_scene(name);
    let rb = reduce(&scene);
    let (fine, fine_report) = run_as_simulate(&scene, &rb);
    assert!(fine_report.completed() && fine_report.split_steps == 0, "{fine_report:?}");
    scene.solver.step *= 20.0;
    scene.output.every = 1;
    let (coarse, report) = run_as_simulate(&scene, &rb);
    eprintln!("{name} at 20 h: {report:?}");
    assert!(report.completed(), "{:?}", report.failure);
    (report, coarse, fine)
}

#[test]
fn default_elastic_and_heated_scenes_at_twenty_times_their_step() {
    for name in ["slider_crank_elastic", "slider_crank_heated"] {
        let (report, coarse, fine) = twenty_times_the_step(name);
        assert_eq!(report.steps, 100);
        // What 2e-3 s resolves: the slider (a rigid-body motion, 74 mm of travel) to
        // 8.2e-6 m measured; the temperatures (time scales of seconds) to 2.5e-3 K of T_mean.
        // The rod's bending vibration (the start-up transient at its first mode, a few ms of
        // period) is not resolved at this step and is not compared.
        let slider = max_difference(&coarse, &fine, "slider_position");
        let t_mean = max_difference(&coarse, &fine, "rod_T_mean");
        eprintln!("{name}: slider {slider:e} m, T_mean {t_mean:e} K");
        assert!(slider < 2e-5, "{name}: slider differs by {slider:e} m");
        assert!(t_mean < 1e-2, "{name}: T_mean differs by {t_mean:e} K");
    }
}

#[test]
fn resonance_at_twenty_steps_per_revolution_at_the_scene_settings() {
    // The resonance case above through `simulate` at the scene's ρ∞ = 0.8, at 20 steps per
    // revolution (the coarsest a user might pick) against 100.
    let mut scene = load_scene("slider_crank_elastic");
    set_axial_divisions(&mut scene, 15);
    let rb = reduce(&scene);
    let omega = 2.0 * PI * rb.frequencies_hz[0] * PI * PI / 22.373;
    set_speed(&mut scene, omega);
    let Some(MechanismSpec::SliderCrank { crank_length, .. }) = scene.mechanism.as_mut() else { unreachable!() };
    *crank_length *= (150.0 / omega).powi(2);
    let period = 2.0 * PI / omega;
    scene.solver.end_time = 10.0 * period;
    scene.output.every = 1;
    let envelope = |steps_per_rev: usize| -> (Vec<f64>, RunReport) {
        let mut s = scene.clone();
        s.solver.step = period / steps_per_rev as f64;
        let (rec, report) = run_as_simulate(&s, &rb);
        assert!(report.completed(), "{steps_per_rev} steps per revolution: {:?}", report.failure);
        let (dy, dz) =
            (rec.column("rod_midspan_deflection_y").unwrap(), rec.column("rod_midspan_deflection_z").unwrap());
        let d: Vec<f64> = dy.iter().zip(&dz).map(|(y, z)| y.hypot(*z)).collect();
        (d[1..].chunks(2 * steps_per_rev).map(|c| c.iter().copied().fold(0.0, f64::max)).collect(), report)
    };
    let (coarse, report) = envelope(20);
    let (fine, _) = envelope(100);
    eprintln!("envelope per 2 rev, 20 steps/rev: {coarse:.4?} ({report:?}); 100: {fine:.4?}");
    let rel = coarse.iter().zip(&fine).map(|(c, f)| (c - f).abs() / f).fold(0.0, f64::max);
    eprintln!("largest relative difference 20 vs 100 steps per revolution: {rel:.2e}");
    assert!(coarse[4] > 2.5 * coarse[0], "no build-up: {coarse:?}");
    // 20 steps per period of the resonant mode: generalized-α's period error, (ω h)²/12 ≈ 0.8 %,
    // detunes the resonance; measured 6.0e-2 on the envelope (100 vs 200: 2.6e-3).
    assert!(rel < 0.1, "{coarse:?} vs {fine:?}");
}
