//! Finite-difference checks of every joint's and the driver's constraint equations: the
//! velocity Jacobian J against central differences of Φ along tangent directions, Φ̇ = J v +
//! Φ_t and Φ̈ = J v̇ − γ against differences along a trajectory with velocity v and
//! acceleration v̇, at random (not assembled) configurations of two rigid bodies and of a
//! body against the ground. Also checks the ModalRod test body's marker against differences.

use crate::mech_common;
use mech_common::{ModalRod, Rng};
use nalgebra::{DVector, Matrix3, Vector3};
use thermoflex::body::RigidBody;
use thermoflex::mechanism::*;

fn random_body(rng: &mut Rng) -> RigidBody {
    let mut b = RigidBody::from_com(
        1.0 + rng.next().abs(),
        rng.vec3() * 0.1,
        Matrix3::from_diagonal(&Vector3::new(0.02, 0.03, 0.04)),
    );
    for _ in 0..2 {
        let o = rng.rot().to_rotation_matrix().into_inner();
        b = b.with_marker(rng.vec3() * 0.3, o);
    }
    b
}

/// Max errors (Jacobian, velocity, acceleration), each relative to the magnitude compared.
fn fd_errors(mech: &Mechanism, t: f64, rng: &mut Rng) -> (f64, f64, f64) {
    let poses: Vec<Pose> = (0..mech.n_bodies())
        .map(|b| Pose {
            r: rng.vec3(),
            rot: rng.rot(),
            p_f: (0..mech.body(b).n_f()).map(|_| rng.next() * 0.1).collect(),
        })
        .collect();
    let nv = mech.n_vel();
    let v = DVector::from_fn(nv, |_, _| rng.next() * 3.0);
    let vdot = DVector::from_fn(nv, |_, _| rng.next() * 3.0);
    let p_t = vec![Vec::new(); mech.n_bodies()];
    let ev = mech.constraints(t, &poses, &v, &p_t);
    let phi = |q: &[Pose], t: f64| mech.constraints(t, q, &v, &p_t).phi;

    // Jacobian: central differences along each tangent direction (ε = 1e-6: truncation
    // O(ε²) ≈ 1e-12, round-off ≈ 1e-16/ε = 1e-10).
    let eps = 1e-6;
    let mut err_j: f64 = 0.0;
    for j in 0..nv {
        let mut d = DVector::zeros(nv);
        d[j] = eps;
        let fd = (phi(&mech.retract(&poses, &d), t) - phi(&mech.retract(&poses, &(-&d)), t)) / (2.0 * eps);
        err_j = err_j.max((fd - ev.jac.column(j)).amax() / (1.0 + ev.jac.amax()));
    }

    // Trajectory q(s) = q ∘ exp(s v + ½ s² v̇): velocity v and acceleration v̇ at s = 0.
    let at = |s: f64| {
        let d = &v * s + &vdot * (0.5 * s * s);
        phi(&mech.retract(&poses, &d), t + s)
    };
    let (e1, e2) = (1e-6, 1e-4);
    let phi_dot = (at(e1) - at(-e1)) / (2.0 * e1);
    let phi_ddot = (at(e2) - 2.0 * at(0.0) + at(-e2)) / (e2 * e2);
    let vel = &ev.jac * &v + &ev.phi_t;
    let acc = &ev.jac * &vdot - &ev.gamma;
    let err_v = (phi_dot - &vel).amax() / (1.0 + vel.amax());
    let err_a = (phi_ddot - &acc).amax() / (1.0 + acc.amax());
    (err_j, err_v, err_a)
}

fn kinds(rng: &mut Rng) -> Vec<JointKind> {
    let a = rng.vec3().normalize();
    let b = rng.vec3().normalize();
    vec![
        JointKind::Spherical,
        JointKind::Universal { axis_a: a, axis_b: b },
        JointKind::Revolute,
        JointKind::Cylindrical,
        JointKind::Prismatic,
        JointKind::Fixed,
    ]
}

#[test]
fn joint_jacobians_and_biases_match_finite_differences() {
    let mut rng = Rng(0x9e3779b97f4a7c15);
    for trial in 0..4 {
        for kind in kinds(&mut rng) {
            for to_ground in [false, true] {
                let mut m = Mechanism::new(Vector3::zeros());
                m.add_body(
                    "a",
                    Box::new(random_body(&mut rng)),
                    Pose::rigid(Vector3::zeros(), Default::default()),
                    DVector::zeros(6),
                )
                .unwrap();
                m.add_body(
                    "b",
                    Box::new(random_body(&mut rng)),
                    Pose::rigid(Vector3::zeros(), Default::default()),
                    DVector::zeros(6),
                )
                .unwrap();
                let a = if to_ground {
                    Attach::Ground(Frame {
                        position: rng.vec3(),
                        rotation: rng.rot().to_rotation_matrix().into_inner(),
                    })
                } else {
                    Attach::Marker { body: 0, marker: 1 }
                };
                m.add_joint(kind, a, Attach::Marker { body: 1, marker: 0 }).unwrap();
                let (ej, ev, ea) = fd_errors(&m, 0.3, &mut rng);
                // Tolerances: a few orders above the difference errors estimated above
                // (second difference with ε = 1e-4: truncation ≈ 1e-8, round-off ≈ 1e-8).
                assert!(
                    ej < 1e-8 && ev < 1e-8 && ea < 1e-6,
                    "trial {trial} {kind:?} ground={to_ground}: J {ej:e}, Φ̇ {ev:e}, Φ̈ {ea:e}"
                );
            }
        }
    }
}

#[test]
fn driver_jacobian_time_derivatives_and_bias_match_finite_differences() {
    let mut rng = Rng(12345);
    // Rotation drivers, and translation drivers (from a ground point) with the same laws.
    let cases = [None, Some(Vector3::new(0.1, -0.2, 0.05))].into_iter().flat_map(|slide| {
        [
            (AngleLaw::ConstantSpeed { phi0: 0.4, speed: 7.0 }, slide),
            (AngleLaw::Custom(Box::new(|t: f64| (2.0 * t * t + t, 4.0 * t + 1.0, 4.0))), slide),
        ]
    });
    for (law, slide_from) in cases {
        let mut m = Mechanism::new(Vector3::zeros());
        m.add_body(
            "a",
            Box::new(random_body(&mut rng)),
            Pose::rigid(Vector3::zeros(), Default::default()),
            DVector::zeros(6),
        )
        .unwrap();
        let ground = rng.rot().to_rotation_matrix().into_inner();
        m.add_driver(Driver { body: 0, marker: 1, ground, law, slide_from }).unwrap();
        for _ in 0..4 {
            let (ej, ev, ea) = fd_errors(&m, 0.7, &mut rng);
            assert!(ej < 1e-8 && ev < 1e-8 && ea < 1e-6, "driver: J {ej:e}, Φ̇ {ev:e}, Φ̈ {ea:e}");
        }
    }
}

#[test]
fn flexible_marker_paths_match_finite_differences() {
    // Joints on a body with structural coordinates: the p_f columns of J and the ṗ_f terms
    // of the bias (the ModalRod's marker 1 moves with p_f).
    let mut rng = Rng(777);
    let mut m = Mechanism::new(Vector3::zeros());
    m.add_body(
        "rod",
        Box::new(ModalRod::new(vec![100.0, 200.0, 300.0, 400.0])),
        Pose { r: Vector3::zeros(), rot: Default::default(), p_f: vec![0.0; 4] },
        DVector::zeros(10),
    )
    .unwrap();
    m.add_body(
        "b",
        Box::new(random_body(&mut rng)),
        Pose::rigid(Vector3::zeros(), Default::default()),
        DVector::zeros(6),
    )
    .unwrap();
    m.add_joint(JointKind::Prismatic, Attach::Marker { body: 0, marker: 1 }, Attach::Marker { body: 1, marker: 0 })
        .unwrap();
    m.add_joint(JointKind::Spherical, Attach::Marker { body: 1, marker: 1 }, Attach::Marker { body: 0, marker: 1 })
        .unwrap();
    let (ej, ev, ea) = fd_errors(&m, 0.0, &mut rng);
    assert!(ej < 1e-8 && ev < 1e-8 && ea < 1e-6, "modal: J {ej:e}, Φ̇ {ev:e}, Φ̈ {ea:e}");
}

#[test]
fn invalid_joints_are_errors() {
    let mut m = Mechanism::new(Vector3::zeros());
    let b = RigidBody::from_com(1.0, Vector3::zeros(), Matrix3::identity())
        .with_marker(Vector3::zeros(), Matrix3::identity());
    m.add_body("a", Box::new(b), Pose::rigid(Vector3::zeros(), Default::default()), DVector::zeros(6)).unwrap();
    let g = Attach::Ground(Frame::at(Vector3::zeros()));
    assert!(m.add_joint(JointKind::Spherical, g, Attach::Marker { body: 0, marker: 3 }).is_err());
    assert!(m.add_joint(JointKind::Spherical, g, Attach::Marker { body: 2, marker: 0 }).is_err());
    assert!(m.add_joint(JointKind::Spherical, g, g).is_err());
    let bad = JointKind::Universal { axis_a: Vector3::new(2.0, 0.0, 0.0), axis_b: Vector3::y() };
    assert!(m.add_joint(bad, g, Attach::Marker { body: 0, marker: 0 }).is_err());
    assert!(
        m.add_body(
            "v",
            Box::new(RigidBody::from_com(1.0, Vector3::zeros(), Matrix3::identity())),
            Pose::rigid(Vector3::zeros(), Default::default()),
            DVector::zeros(5)
        )
        .is_err()
    );
    assert_eq!(m.n_constraints(), 0);
}

/// A penalty host (thermoflex::check) weights each joint row as a position or an
/// orientation equation: the flags cover every row, and a row flagged as a position has the
/// dimension of one (its value scales with the joint's size, an orientation row's does not).
#[test]
fn translational_rows_flag_every_row_by_its_dimension() {
    use thermoflex::body::Marker;
    use thermoflex::mechanism::{JointSide, joint_rows};
    let mut rng = Rng(7);
    for kind in kinds(&mut rng) {
        let flags = kind.translational_rows();
        assert_eq!(flags.len(), kind.n_equations(), "{kind:?}");
        // Side b displaced and turned a little from side a; then the same geometry scaled 10×.
        let value = |scale: f64| {
            let mut m = Marker::zeros(6);
            m.position = Vector3::new(0.01, -0.02, 0.015) * scale;
            m.rotation = nalgebra::Rotation3::from_scaled_axis(Vector3::new(0.02, -0.01, 0.03)).into_inner();
            let ground = Frame { position: Vector3::zeros(), rotation: Matrix3::identity() };
            joint_rows(&kind, &JointSide::Ground(ground), &JointSide::Marker { marker: &m, offset: 0 }, 6).phi
        };
        let (small, large) = (value(1.0), value(10.0));
        for (i, &t) in flags.iter().enumerate() {
            if small[i].abs() < 1e-12 {
                continue;
            }
            let ratio = large[i] / small[i];
            let expected = if t { 10.0 } else { 1.0 };
            assert!((ratio - expected).abs() < 1e-9, "{kind:?} row {i}: ratio {ratio}, flagged translational {t}");
        }
    }
}
