//! The reduced heat equation in z-form against the original C ṗ + K p = Q integrated with
//! the input derivative known analytically; steady state; Jacobian; effect off.

use crate::body_common;

use body_common::*;
use nalgebra::{DMatrix, DVector};
use thermoflex::body::{ThermalInputs, ThermalModel};
use thermoflex::reduction::{PatchKind, PatchRows, ReducedBody};

/// A hand-built reduced thermal system: three coordinates, the last one prescribed, with
/// capacity coupling C_sc ≠ 0 (so the input rate matters in the original form).
fn small_system() -> ReducedBody {
    let mut rb = build(Spec { n_t: 3, n_t_inputs: 1, seed: 13, ..Spec::default() }).rb;
    rb.c_tt = DMatrix::from_row_slice(3, 3, &[2.0, 0.3, 0.4, 0.3, 1.5, 0.2, 0.4, 0.2, 1.0]);
    rb.k_tt = DMatrix::from_row_slice(3, 3, &[3.0, -1.0, -0.5, -1.0, 2.0, -0.3, -0.5, -0.3, 1.5]);
    rb.patches = vec![
        PatchRows {
            name: "hot".into(),
            kind: PatchKind::Temperature,
            coordinates: vec![2],
            load: DVector::zeros(3),
            area: 1.0,
        },
        PatchRows {
            name: "flux".into(),
            kind: PatchKind::HeatFlux,
            coordinates: vec![],
            load: DVector::from_vec(vec![1e-3, 5e-4, 2e-4]),
            area: 1.0,
        },
        PatchRows {
            name: "air".into(),
            kind: PatchKind::Convection,
            coordinates: vec![],
            load: DVector::from_vec(vec![0.3, 0.1, 0.7]),
            area: 1.0,
        },
    ];
    rb
}

fn rk4<F: Fn(f64, &DVector<f64>) -> DVector<f64>>(f: F, x: &DVector<f64>, t: f64, h: f64) -> DVector<f64> {
    let k1 = f(t, x);
    let k2 = f(t + 0.5 * h, &(x + 0.5 * h * &k1));
    let k3 = f(t + 0.5 * h, &(x + 0.5 * h * &k2));
    let k4 = f(t + h, &(x + h * &k3));
    x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
}

#[test]
fn z_form_matches_original_form_with_analytic_input_rate() {
    let rb = small_system();
    let th = ThermalModel::new(&rb).expect("thermal model");
    assert_eq!(th.n_states(), 2);
    // Inputs: prescribed patch ramped at 50 K/s from 10 K, constant flux and ambient rise.
    let ramp = |t: f64| 10.0 + 50.0 * t;
    let inputs =
        |t: f64| ThermalInputs { patch_temperature_rise: vec![ramp(t)], flux: vec![2e4], ambient_rise: vec![15.0] };
    let (c, k) = (&rb.c_tt, &rb.k_tt);
    let q = |u: &ThermalInputs| &rb.patches[1].load * u.flux[0] + &rb.patches[2].load * u.ambient_rise[0];
    // Original form, state rows: C_ss ṗ_s = Q_s − K_ss p_s − K_sc p_c − C_sc ṗ_c, ṗ_c = 50.
    let c_ss = c.view((0, 0), (2, 2)).into_owned();
    let c_ss_inv = c_ss.try_inverse().unwrap();
    let original = |t: f64, ps: &DVector<f64>| {
        let u = inputs(t);
        let pc = ramp(t);
        let rhs = q(&u).rows(0, 2)
            - k.view((0, 0), (2, 2)) * ps
            - k.view((0, 2), (2, 1)) * pc
            - c.view((0, 2), (2, 1)) * 50.0;
        &c_ss_inv * rhs
    };
    let p_t0 = [1.0, -2.0, ramp(0.0)];
    let mut ps = DVector::from_column_slice(&p_t0[..2]);
    let mut z = th.initial_state(&p_t0).unwrap();
    let (h, n) = (1e-3, 2000);
    let mut max_err = 0.0f64;
    for i in 0..n {
        let t = i as f64 * h;
        ps = rk4(original, &ps, t, h);
        z = rk4(|t, z: &DVector<f64>| th.rate(z.as_slice(), &inputs(t)).unwrap(), &z, t, h);
        let p = th.p_t(z.as_slice(), &inputs(t + h)).unwrap();
        max_err = max_err.max((p.rows(0, 2) - &ps).amax());
        assert!((p[2] - ramp(t + h)).abs() < 1e-12);
    }
    eprintln!("z-form vs original over 2 s: max |Δp_T| = {max_err:.2e} (p_T ~ {:.1})", ps.amax());
    // Both RK4 at h = 1e-3 with time constants ~1 s: truncation ~1e-12; tolerance 1e-9.
    assert!(max_err < 1e-9, "z-form differs from the original form by {max_err:e}");
    // The capacity coupling matters: ignoring the −C_sc ṗ_c term would differ by far more.
    assert!(ps.amax() > 1.0);
}

#[test]
fn steady_state_is_reached_and_jacobian_is_exact() {
    let rb = small_system();
    let th = ThermalModel::new(&rb).expect("thermal model");
    let u = ThermalInputs { patch_temperature_rise: vec![300.0], flux: vec![5e4], ambient_rise: vec![-20.0] };
    let z_ss = th.steady_state(&u).unwrap();
    // The steady state satisfies the original equations K_ss p_s + K_sc p_c = Q_s.
    let p = th.p_t(z_ss.as_slice(), &u).unwrap();
    let q = &rb.patches[1].load * 5e4 + &rb.patches[2].load * -20.0;
    let res = (rb.k_tt.rows(0, 2) * &p - q.rows(0, 2)).amax();
    assert!(res < 1e-10 * p.amax(), "steady-state residual {res:e}");
    assert!(th.rate(z_ss.as_slice(), &u).unwrap().amax() < 1e-10 * p.amax());
    // Integrating from zero for 40 slowest time constants reaches it.
    let mut z = th.initial_state(&[0.0, 0.0, 300.0]).unwrap();
    let ev = th.jacobian().clone().complex_eigenvalues();
    let slowest = ev.iter().map(|e| -1.0 / e.re).fold(0.0, f64::max);
    let h = 1e-2;
    let n = (40.0 * slowest / h) as usize;
    for i in 0..n {
        z = rk4(|_, z: &DVector<f64>| th.rate(z.as_slice(), &u).unwrap(), &z, i as f64 * h, h);
    }
    let err = (&z - &z_ss).amax() / z_ss.amax();
    // e^(−40) ≈ 4e-18 from the transient; tolerance 1e-12 relative.
    assert!(err < 1e-12, "not at steady state after 40 time constants: {err:e}");
    // The rate is affine in z: its finite difference equals the Jacobian (1e-12 relative).
    let z0 = DVector::from_vec(vec![3.0, -1.0]);
    let r0 = th.rate(z0.as_slice(), &u).unwrap();
    for i in 0..2 {
        let mut z1 = z0.clone();
        z1[i] += 1.0;
        let col = th.rate(z1.as_slice(), &u).unwrap() - &r0;
        assert!((col - th.jacobian().column(i)).amax() < 1e-12 * th.jacobian().amax());
    }
}

#[test]
fn heat_conduction_off_has_no_states_and_bad_inputs_are_errors() {
    let mut spec = Spec::default();
    spec.effects.heat_conduction = false;
    spec.effects.thermal_expansion = false;
    spec.effects.thermal_inertia_coupling = false;
    let rb = build(spec).rb;
    let th = ThermalModel::new(&rb).expect("thermal model");
    assert_eq!(th.n_states(), 0);
    assert_eq!(th.n_t(), 0);
    let u = ThermalInputs::zeros(&th);
    assert_eq!(th.p_t(&[], &u).unwrap().len(), 0);

    let rb = small_system();
    let th = ThermalModel::new(&rb).unwrap();
    let bad = ThermalInputs { patch_temperature_rise: vec![], flux: vec![0.0], ambient_rise: vec![0.0] };
    assert!(th.rate(&[0.0, 0.0], &bad).is_err());
    let nan = ThermalInputs { patch_temperature_rise: vec![f64::NAN], flux: vec![0.0], ambient_rise: vec![0.0] };
    assert!(th.rate(&[0.0, 0.0], &nan).is_err());
    assert!(th.rate(&[0.0], &ThermalInputs::zeros(&th)).is_err());
    // Pure conduction with a flux only has no steady state: an error, not garbage.
    let mut rb2 = small_system();
    rb2.n_t_inputs = 0;
    rb2.patches.remove(0);
    rb2.k_tt = DMatrix::from_fn(3, 3, |i, j| if i == j { 2.0 } else { -1.0 });
    let th2 = ThermalModel::new(&rb2).unwrap();
    assert!(
        th2.steady_state(&ThermalInputs { patch_temperature_rise: vec![], flux: vec![1.0], ambient_rise: vec![0.0] })
            .is_err()
    );
}
