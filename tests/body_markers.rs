//! Interface markers of the flexible body against finite differences of marker positions
//! and rotations along a trajectory; interface loads against virtual power; output helpers
//! against hand-computed values.

use crate::body_common;

use body_common::*;
use nalgebra::{DMatrix, DVector, Matrix3, UnitQuaternion, Vector3};
use thermoflex::body::{Body, Config, FlexibleBody};

/// A configuration on the curve R + εṘ + ½ε²R̈, A exp(εω̄ + ½ε²ω̄̇), p_f + εṗ_f + ½ε²p̈_f
/// (p_T fixed): at ε = 0 it has velocity v and acceleration v̇ (the body angular
/// acceleration of A exp(εω + ½ε²α) at 0 is α, since the ½ ω̃ω term vanishes).
struct Curve {
    st: State,
    acc: DVector<f64>,
}

impl Curve {
    fn at(&self, eps: f64) -> State {
        let n_f = self.st.p_f.len();
        let v3 = |o: usize| Vector3::new(self.acc[o], self.acc[o + 1], self.acc[o + 2]);
        State {
            r: self.st.r + eps * self.st.r_dot + 0.5 * eps * eps * v3(0),
            rot: self.st.rot * UnitQuaternion::from_scaled_axis(eps * self.st.omega + 0.5 * eps * eps * v3(3)),
            p_f: (0..n_f)
                .map(|k| self.st.p_f[k] + eps * self.st.p_f_dot[k] + 0.5 * eps * eps * self.acc[6 + k])
                .collect(),
            p_t: self.st.p_t.clone(),
            r_dot: self.st.r_dot,
            omega: self.st.omega,
            p_f_dot: self.st.p_f_dot.clone(),
        }
    }
}

/// Rotation vector of a rotation matrix, accurate for small angles (atan2 of the skew and
/// symmetric parts; an acos of the trace would lose half the digits).
fn log(m: &Matrix3<f64>) -> Vector3<f64> {
    let s = 0.5 * Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]);
    let c = 0.5 * (m.trace() - 1.0);
    let sn = s.norm();
    if sn == 0.0 { Vector3::zeros() } else { s * (sn.atan2(c) / sn) }
}

fn velocity_vector(st: &State) -> DVector<f64> {
    DVector::from_iterator(6 + st.p_f.len(), st.r_dot.iter().chain(st.omega.iter()).chain(st.p_f_dot.iter()).copied())
}

#[test]
fn marker_kinematics_match_finite_differences() {
    let s = build(Spec { phi_scale: 0.05, seed: 21, ..Spec::default() });
    let body = FlexibleBody::new(&s.rb);
    let n_f = body.n_f();
    let mut rng = Rng::new(99);
    for trial in 0..3 {
        let mut st = State::random(&mut rng, n_f, s.rb.n_t);
        // Master rotations of ~1 rad (closed-form exp-map tangent), ~0.01 rad (its series
        // branch) and in between.
        let scale = [2.0, 0.02, 0.1][trial];
        st.p_f.iter_mut().for_each(|p| *p *= scale);
        let curve = Curve { acc: DVector::from_vec(rng.vec(6 + n_f, 5.0)), st };
        let v = velocity_vector(&curve.st);
        for k in 0..body.n_markers() {
            let mk = |eps: f64| body.marker(k, &curve.at(eps).config());
            let m0 = mk(0.0);
            // Orthonormal marker frame.
            let ortho = (m0.rotation.transpose() * m0.rotation - Matrix3::identity()).amax();
            assert!(ortho < 1e-12, "marker rotation not orthonormal: {ortho:e}");
            // Velocity: central difference, h = 1e-4, truncation ~h² → tolerance 1e-6 rel.
            let h = 1e-4;
            let (mp, mm) = (mk(h), mk(-h));
            let vel_fd = (mp.position - mm.position) / (2.0 * h);
            let ev = (vel_fd - m0.velocity).norm() / m0.velocity.norm();
            assert!(ev < 1e-6, "marker {k} velocity: relative error {ev:e}");
            assert!((&m0.jac_v * &v - m0.velocity).norm() < 1e-12 * m0.velocity.norm());
            let w_fd = log(&(mp.rotation * mm.rotation.transpose())) / (2.0 * h);
            let ew = (w_fd - m0.angular_velocity).norm() / m0.angular_velocity.norm();
            assert!(ew < 1e-6, "marker {k} angular velocity: relative error {ew:e}");
            assert!((&m0.jac_w * &v - m0.angular_velocity).norm() < 1e-12 * m0.angular_velocity.norm());
            // Acceleration: second difference, h = 1e-3 (truncation ~h², round-off
            // ~1e-16/h² relative) → tolerance 1e-5 relative.
            let h = 1e-3;
            let (mp, mm) = (mk(h), mk(-h));
            let acc_fd = (mp.position - 2.0 * m0.position + mm.position) / (h * h);
            let acc = &m0.jac_v * &curve.acc + m0.accel_bias;
            let ea = (acc_fd - acc).norm() / acc.norm();
            assert!(ea < 1e-5, "marker {k} acceleration: relative error {ea:e}");
            let r0t = m0.rotation.transpose();
            let alpha_fd = (log(&(mp.rotation * r0t)) + log(&(mm.rotation * r0t))) / (h * h);
            let alpha = &m0.jac_w * &curve.acc + m0.ang_accel_bias;
            let eal = (alpha_fd - alpha).norm() / alpha.norm();
            assert!(eal < 1e-5, "marker {k} angular acceleration: relative error {eal:e}");
            // The bias terms are not negligible in this test (large-rotation trial).
            if trial == 0 {
                assert!(m0.accel_bias.norm() > 0.05 * acc.norm(), "{} vs {}", m0.accel_bias.norm(), acc.norm());
                assert!(
                    m0.ang_accel_bias.norm() > 0.05 * alpha.norm(),
                    "{} vs {}",
                    m0.ang_accel_bias.norm(),
                    alpha.norm()
                );
            }
            if trial == 0 {
                eprintln!(
                    "marker {k}: velocity {ev:.1e}, ang. velocity {ew:.1e}, accel {ea:.1e}, ang. accel {eal:.1e}"
                );
            }
        }
        // Jacobian columns one by one: unit velocity, no acceleration.
        for i in 0..6 + n_f {
            let mut st = State { ..curve.at(0.0) };
            let e = DVector::from_fn(6 + n_f, |j, _| if j == i { 1.0 } else { 0.0 });
            st.r_dot = Vector3::new(e[0], e[1], e[2]);
            st.omega = Vector3::new(e[3], e[4], e[5]);
            st.p_f_dot = e.rows(6, n_f).iter().copied().collect();
            let c = Curve { st, acc: DVector::zeros(6 + n_f) };
            for k in 0..body.n_markers() {
                let h = 1e-5;
                let (mp, mm, m0) = (
                    body.marker(k, &c.at(h).config()),
                    body.marker(k, &c.at(-h).config()),
                    body.marker(k, &c.at(0.0).config()),
                );
                let jv = (mp.position - mm.position) / (2.0 * h);
                let jw = log(&(mp.rotation * mm.rotation.transpose())) / (2.0 * h);
                let scale = max_abs(&m0.jac_v).max(max_abs(&m0.jac_w));
                let err = (jv - m0.jac_v.column(i)).amax().max((jw - m0.jac_w.column(i)).amax());
                // Truncation ~h² = 1e-10 times the curvature; tolerance 1e-7 relative.
                assert!(
                    err < 1e-7 * scale,
                    "marker {k} Jacobian column {i}: error {err:e}\n{jv} {}\n{jw} {}",
                    m0.jac_v.column(i),
                    m0.jac_w.column(i)
                );
            }
        }
    }
}

#[test]
fn interface_load_is_the_virtual_power_of_force_and_moment() {
    let s = build(Spec { seed: 4, ..Spec::default() });
    let body = FlexibleBody::new(&s.rb);
    let mut rng = Rng::new(8);
    let st = State::random(&mut rng, body.n_f(), s.rb.n_t);
    let v = velocity_vector(&st);
    let curve = Curve { acc: DVector::zeros(6 + body.n_f()), st };
    let (f, m) = (rng.vec3() * 10.0, rng.vec3());
    for k in 0..body.n_markers() {
        let q = body.interface_load(k, &curve.st.config(), f, m);
        let h = 1e-5;
        let (mp, mm) = (body.marker(k, &curve.at(h).config()), body.marker(k, &curve.at(-h).config()));
        let vel = (mp.position - mm.position) / (2.0 * h);
        let w = log(&(mp.rotation * mm.rotation.transpose())) / (2.0 * h);
        let power = f.dot(&vel) + m.dot(&w);
        // FD velocities to ~1e-9 relative; tolerance 1e-7 relative to the power scale.
        let scale = f.norm() * vel.norm() + m.norm() * w.norm();
        assert!((q.dot(&v) - power).abs() < 1e-7 * scale, "interface {k}: {} vs {power}", q.dot(&v));
    }
}

#[test]
fn output_helpers_match_hand_computed_values() {
    let mut s = build(Spec { n_f: 3, n_t: 2, n_t_inputs: 1, seed: 2, ..Spec::default() });
    let n_p = 5;
    // Interfaces 0 and 1 on the x axis, probe half-way; hand-made rows:
    // p_f[0] moves the probe by (0, 1, 0.5); p_f[1] moves interface 1 by (1, 2, 0);
    // p_T[0] (column 3) moves interface 1 by (0.5, 0, 0).
    let rows = |entries: &[(usize, usize, f64)]| {
        let mut m = DMatrix::zeros(3, n_p);
        for &(i, j, v) in entries {
            m[(i, j)] = v;
        }
        m
    };
    s.rb.interfaces[0].position = [0.0, 0.0, 0.0];
    s.rb.interfaces[0].translation = rows(&[]);
    s.rb.interfaces[1].position = [0.3, 0.0, 0.0];
    s.rb.interfaces[1].translation = rows(&[(0, 1, 1.0), (1, 1, 2.0), (0, 3, 0.5)]);
    // The mid-span point is the field node at (0.15, 0, 0) (the synthetic body has no
    // cells, so the node nearest to half-way between the interfaces).
    s.rb.field.nodes[0] = [0.15, 0.0, 0.0];
    s.rb.field.displacement.rows_mut(0, 3).copy_from(&rows(&[(1, 0, 1.0), (2, 0, 0.5)]));
    s.x[0] = s.rb.field.nodes[0];
    s.phi.rows_mut(0, 3).copy_from(&s.rb.field.displacement.rows(0, 3));
    let body = FlexibleBody::new(&s.rb);
    let st = State {
        r: Vector3::new(1.0, 2.0, 3.0),
        rot: UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.2, 0.1)),
        p_f: vec![1e-3, 2e-3, 0.0],
        p_t: vec![4e-3, 0.0],
        r_dot: Vector3::zeros(),
        omega: Vector3::zeros(),
        p_f_dot: vec![0.0; 3],
    };
    let c: Config = st.config();
    // Chord at the probe moves by ½ (1, 2, 0)·2e-3 + ½ (0.5, 0, 0)·4e-3 → y = 2e-3;
    // probe y = 1e-3, z = 0.5e-3. Deflection (1e-3 − 2e-3, 0.5e-3).
    let d = body.midspan_deflection(&c);
    assert!((d[0] + 1e-3).abs() < 1e-15 && (d[1] - 0.5e-3).abs() < 1e-15, "deflection {d:?}");
    // Interface 1 at (0.3 + 2e-3 + 2e-3, 4e-3, 0): elongation |.| − 0.3.
    let expect = (0.304f64.powi(2) + 0.004f64.powi(2)).sqrt() - 0.3;
    let e = body.elongation(&c);
    assert!((e - expect).abs() < 1e-15, "elongation {e} vs {expect}");
    // Nodal positions from the field rows agree with a direct evaluation.
    let pos = body.nodal_positions(&c);
    let a = st.rot.to_rotation_matrix();
    let p = DVector::from_iterator(n_p, st.p_f.iter().chain(st.p_t.iter()).copied());
    let u = nodal_u(&s, &p);
    for (x, ua) in pos.iter().zip(&u) {
        assert!((Vector3::from(*x) - (st.r + a * ua)).norm() < 1e-14);
    }
    // Temperatures: T_ref + B_TT p_T; summary max and capacity-weighted mean.
    let t = body.nodal_temperatures(&st.p_t);
    let rise = &s.rb.field.temperature * DVector::from_column_slice(&st.p_t);
    let t_ref = s.rb.material.reference_temperature;
    for (ti, ri) in t.iter().zip(rise.iter()) {
        assert!((ti - t_ref - ri).abs() < 1e-12);
    }
    let (t_max, t_mean) = body.temperature_summary(&st.p_t);
    assert!((t_max - t_ref - rise.max()).abs() < 1e-12);
    assert!((t_mean - t_ref - s.rb.field.mean_temperature.dot(&DVector::from_column_slice(&st.p_t))).abs() < 1e-12);
}
