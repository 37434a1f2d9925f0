//! Effects that are off cost coordinates and terms: a body without elasticity and heat
//! conduction is exactly the rigid body; thermal expansion, thermal inertia coupling and
//! damping switch their terms off.

use crate::body_common;

use body_common::*;
use nalgebra::{DMatrix, Matrix3, Vector3};
use thermoflex::body::{Body, FlexibleBody, FreeBody, RigidBody};

#[test]
fn rigid_effects_give_the_rigid_body() {
    let mut spec = Spec { seed: 17, ..Spec::default() };
    spec.effects.elasticity = false;
    spec.effects.heat_conduction = false;
    spec.effects.thermal_expansion = false;
    spec.effects.thermal_inertia_coupling = false;
    spec.effects.structural_damping = false;
    let s = build(spec);
    let body = FlexibleBody::new(&s.rb);
    let free = FreeBody::new(&s.rb).unwrap();
    assert_eq!(body.n_f(), 0);
    assert_eq!(body.n_vel(), 6);
    assert_eq!(free.thermal().n_states(), 0);
    assert_eq!(free.n_states(), 13);
    let inv = &s.rb.invariants;
    let mut rigid = RigidBody {
        mass: inv.mass,
        first_moment: inv.s0,
        inertia: inv.i0.trace() * Matrix3::identity() - inv.i0,
        markers: vec![],
    };
    for it in &s.rb.interfaces {
        rigid = rigid.with_marker(Vector3::from(it.position), Matrix3::identity());
    }
    let mut rng = Rng::new(1);
    let g = Vector3::new(0.3, -9.81, 1.0);
    for _ in 0..5 {
        let st = State::random(&mut rng, 0, 0);
        let c = st.config();
        // Same formulas up to summation order: tolerance 1e-13 relative.
        let (mf, mr) = (body.mass_matrix(&c), rigid.mass_matrix(&c));
        assert!(max_abs(&(&mf - &mr)) < 1e-13 * max_abs(&mr), "mass matrices differ");
        let (hf, hr) = (body.forces(&c, &g), rigid.forces(&c, &g));
        assert!((&hf - &hr).amax() < 1e-13 * hr.amax(), "forces differ: {hf} vs {hr}");
        for k in 0..body.n_markers() {
            let (a, b) = (body.marker(k, &c), rigid.marker(k, &c));
            let d = [
                (a.position - b.position).amax(),
                (a.rotation - b.rotation).amax(),
                (a.velocity - b.velocity).amax(),
                (a.angular_velocity - b.angular_velocity).amax(),
                max_abs(&(&a.jac_v - &b.jac_v)),
                max_abs(&(&a.jac_w - &b.jac_w)),
                (a.accel_bias - b.accel_bias).amax(),
                (a.ang_accel_bias - b.ang_accel_bias).amax(),
            ];
            assert!(d.iter().all(|e| *e < 1e-13), "marker {k} differs from the rigid body's: {d:?}");
        }
    }
}

#[test]
fn thermal_switches_remove_their_terms() {
    let on = build(Spec { seed: 23, ..Spec::default() });
    let mut rng = Rng::new(2);
    let st = State::random(&mut rng, on.rb.n_f, on.rb.n_t);
    let mut st0 = State::random(&mut rng, on.rb.n_f, on.rb.n_t);
    // st0: same mechanics, zero p_T.
    st0.r = st.r;
    st0.rot = st.rot;
    st0.p_f = st.p_f.clone();
    st0.r_dot = st.r_dot;
    st0.omega = st.omega;
    st0.p_f_dot = st.p_f_dot.clone();
    st0.p_t.iter_mut().for_each(|p| *p = 0.0);
    let g = Vector3::new(0.0, 0.0, -9.81);
    let close = |a: &DMatrix<f64>, b: &DMatrix<f64>| max_abs(&(a - b)) <= 1e-14 * max_abs(b);

    // All on: p_T changes inertia, forces and markers.
    let b_on = FlexibleBody::new(&on.rb);
    assert!(!close(&b_on.mass_matrix(&st.config()), &b_on.mass_matrix(&st0.config())));

    // Thermal inertia coupling off: the mass matrix and the quadratic velocity vector no
    // longer see p_T, the markers and the thermal stress still do.
    let mut rb = on.rb.clone();
    rb.effects.thermal_inertia_coupling = false;
    let b = FlexibleBody::new(&rb);
    assert!(close(&b.mass_matrix(&st.config()), &b.mass_matrix(&st0.config())));
    let (h, h0) = (b.forces(&st.config(), &g), b.forces(&st0.config(), &g));
    let kft_pt = &rb.k_ft * nalgebra::DVector::from_column_slice(&st.p_t);
    let dh = &h - &h0;
    assert!(dh.rows(0, 6).amax() < 1e-14 * h.amax(), "p_T leaks into the reference rows");
    assert!((dh.rows(6, rb.n_f) + &kft_pt).amax() < 1e-12 * kft_pt.amax(), "thermal stress force missing");
    assert!((b.marker(1, &st.config()).position - b.marker(1, &st0.config()).position).norm() > 1e-3);

    // Thermal expansion off: p_T enters nothing mechanical.
    rb.effects.thermal_expansion = false;
    let b = FlexibleBody::new(&rb);
    assert!(close(&b.mass_matrix(&st.config()), &b.mass_matrix(&st0.config())));
    let dh = b.forces(&st.config(), &g) - b.forces(&st0.config(), &g);
    assert_eq!(dh.amax(), 0.0);
    for k in 0..b.n_markers() {
        assert_eq!(b.marker(k, &st.config()).position, b.marker(k, &st0.config()).position);
    }
    assert_eq!(b.elongation(&st.config()), b.elongation(&st0.config()));
    // …but the temperatures are still there.
    assert_ne!(b.temperature_summary(&st.p_t), b.temperature_summary(&st0.p_t));

    // Damping off: no D̄ ṗ_f term.
    let mut rb = on.rb.clone();
    rb.effects.structural_damping = false;
    let b = FlexibleBody::new(&rb);
    let dh = b_on.forces(&st.config(), &g) - b.forces(&st.config(), &g);
    let d_pd = -(&rb.d_ff * nalgebra::DVector::from_column_slice(&st.p_f_dot));
    assert!((dh.rows(6, rb.n_f) - &d_pd).amax() < 1e-12 * d_pd.amax());
    assert!(dh.rows(0, 6).amax() == 0.0);

    // Elasticity off with thermal expansion on: no p_f, the body still expands thermally.
    let mut rb = on.rb.clone();
    rb.effects.elasticity = false;
    let b = FlexibleBody::new(&rb);
    assert_eq!(b.n_f(), 0);
    let mut s1 = State::random(&mut rng, 0, rb.n_t);
    let mut s2 = State { p_t: vec![0.0; rb.n_t], ..State::random(&mut Rng::new(0), 0, rb.n_t) };
    s2.r = s1.r;
    s2.rot = s1.rot;
    s1.p_f.clear();
    assert!((b.marker(1, &s1.config()).position - b.marker(1, &s2.config()).position).norm() > 1e-3);
}
