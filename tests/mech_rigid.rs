//! Rigid-body dynamics through the mechanism and solver: a compound pendulum (revolute
//! joint, gravity) against its small-angle period and energy; a heavy symmetric top
//! (spherical joint) conserving energy, the vertical angular momentum and the spin; a free
//! body spinning about its unstable intermediate axis conserving energy and angular momentum.

use nalgebra::{DVector, Matrix3, UnitQuaternion, Vector3};
use std::f64::consts::PI;
use thermoflex::body::RigidBody;
use thermoflex::mechanism::{Attach, Frame, JointKind, Mechanism, Pose};
use thermoflex::solver::{GeneralizedAlpha, SolverOptions};

const G: f64 = 9.81;

/// A slender rod pendulum (length l, mass m) hinged at one end about global z, released at
/// angle θ₀ from the downward vertical.
fn pendulum(theta0: f64) -> (Mechanism, f64) {
    let (m, l) = (1.0, 0.5);
    let ic = m * l * l / 12.0;
    let rod =
        RigidBody::from_com(m, Vector3::new(0.5 * l, 0.0, 0.0), Matrix3::from_diagonal(&Vector3::new(1e-4, ic, ic)))
            .with_marker(Vector3::zeros(), Matrix3::identity());
    let mut mech = Mechanism::new(Vector3::new(0.0, -G, 0.0));
    // Body x axis along the rod; hanging straight down at θ = 0.
    let rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -PI / 2.0 + theta0);
    mech.add_body("pendulum", Box::new(rod), Pose::rigid(Vector3::zeros(), rot), DVector::zeros(6)).unwrap();
    mech.add_joint(
        JointKind::Revolute,
        Attach::Ground(Frame::at(Vector3::zeros())),
        Attach::Marker { body: 0, marker: 0 },
    )
    .unwrap();
    // Small-angle period 2π √(I_O / (m g d)), I_O = m l²/3, d = l/2.
    let t0 = 2.0 * PI * ((m * l * l / 3.0) / (m * G * 0.5 * l)).sqrt();
    (mech, t0)
}

fn angle(s: &GeneralizedAlpha) -> f64 {
    let x = s.poses()[0].rot * Vector3::x();
    x.x.atan2(-x.y)
}

/// Mean period from downward zero crossings over `n` periods, and the max relative energy
/// deviation.
fn run_pendulum(theta0: f64, steps_per_period: usize, n: usize, rho: f64) -> (f64, f64, f64) {
    let (mech, t0) = pendulum(theta0);
    let mut s = GeneralizedAlpha::new(&mech, t0 / steps_per_period as f64, rho, SolverOptions::default()).unwrap();
    let e0 = s.energy();
    let scale = mech.body(0).mass() * G * 0.5; // m g d: the energy scale of a swing
    let mut crossings = Vec::new();
    let mut de: f64 = 0.0;
    let mut prev = (0.0, angle(&s));
    while crossings.len() < n + 1 && s.time() < (n as f64 + 3.0) * t0 {
        s.step().unwrap();
        let th = angle(&s);
        if prev.1 > 0.0 && th <= 0.0 {
            crossings.push(prev.0 + (s.time() - prev.0) * prev.1 / (prev.1 - th));
        }
        prev = (s.time(), th);
        de = de.max((s.energy() - e0).abs() / scale);
    }
    let period = (crossings[n] - crossings[0]) / n as f64;
    (period, t0, de)
}

#[test]
fn pendulum_small_angle_period_and_energy() {
    // θ₀ = 0.02 rad: the finite-amplitude period is T₀ (1 + θ₀²/16) (+2.5e-5). Generalized-α
    // lengthens the period by O((ωh)²); ω h = 2π/200 gives ≈ 1e-4, so 4e-4 relative at 200
    // steps per period, and the error falls ≈ 4× per halving of h.
    let theta0 = 0.02;
    let (p1, t0, _) = run_pendulum(theta0, 200, 5, 0.8);
    let (p2, _, _) = run_pendulum(theta0, 400, 5, 0.8);
    let exact = t0 * (1.0 + theta0 * theta0 / 16.0);
    let (e1, e2) = ((p1 - exact) / exact, (p2 - exact) / exact);
    eprintln!("period errors {e1:e} {e2:e}");
    assert!(e1.abs() < 4e-4 && e2.abs() < 1e-4);
    assert!((3.0..5.0).contains(&(e1 / e2)), "ratio {}", e1 / e2);
}

#[test]
fn pendulum_large_swing_conserves_energy() {
    // θ₀ = 1 rad, ρ∞ = 1 (no numerical dissipation) and ρ∞ = 0.8: over 10 periods at 200
    // steps per period the energy stays within 1e-3 of m g d (O(h²) oscillation, measured);
    // the period (1.0663 T₀ for 1 rad, from the complete elliptic integral) within 1e-3.
    for rho in [1.0, 0.8] {
        let (p, t0, de) = run_pendulum(1.0, 200, 10, rho);
        eprintln!("rho {rho}: energy {de:e}, period/T0 {}", p / t0);
        assert!(de < 1e-3, "rho {rho}: energy deviation {de:e}");
        // 2/π K(sin ½) = 1.0663 for θ₀ = 1 rad.
        assert!((p / t0 - 1.066_27).abs() < 1e-3, "rho {rho}: period ratio {}", p / t0);
    }
}

#[test]
fn heavy_top_conserves_energy_vertical_momentum_and_spin() {
    // Symmetric top on a spherical joint at its tip (the body frame origin), centre of mass
    // at d on the symmetry axis z̄, tilted 0.3 rad, spin 60 rad/s: fast precession-nutation.
    let (m, d) = (1.0, 0.1);
    let (i1, i3) = (0.004, 0.006);
    let body = RigidBody::from_com(m, Vector3::new(0.0, 0.0, d), Matrix3::from_diagonal(&Vector3::new(i1, i1, i3)))
        .with_marker(Vector3::zeros(), Matrix3::identity());
    let j_o = body.inertia;
    let mut mech = Mechanism::new(Vector3::new(0.0, 0.0, -G));
    let rot = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.3);
    let mut v = DVector::zeros(6);
    v[5] = 60.0;
    mech.add_body("top", Box::new(body), Pose::rigid(Vector3::zeros(), rot), v).unwrap();
    mech.add_joint(
        JointKind::Spherical,
        Attach::Ground(Frame::at(Vector3::zeros())),
        Attach::Marker { body: 0, marker: 0 },
    )
    .unwrap();
    let h = 2e-4;
    let mut s = GeneralizedAlpha::new(&mech, h, 0.9, SolverOptions::default()).unwrap();
    let hz = |s: &GeneralizedAlpha| -> f64 {
        let w = Vector3::new(s.velocities()[3], s.velocities()[4], s.velocities()[5]);
        (s.poses()[0].rot * (j_o * w)).z
    };
    let (e0, h0, spin0) = (s.energy(), hz(&s), s.velocities()[5]);
    let (mut de, mut dh, mut ds): (f64, f64, f64) = (0.0, 0.0, 0.0);
    while s.time() < 2.0 {
        s.step().unwrap();
        de = de.max((s.energy() - e0).abs());
        dh = dh.max((hz(&s) - h0).abs());
        ds = ds.max((s.velocities()[5] - spin0).abs());
    }
    let ke = 0.5 * i3 * 60.0f64.powi(2);
    eprintln!("energy {:e} rel, H_z {:e} rel, spin {:e} rel", de / ke, dh / (i3 * 60.0), ds / 60.0);
    // Generalized-α conserves neither exactly: O(h²) errors, measured ≈ 1e-6–1e-5; the
    // bounds are 10× the measurement. H_z and the spin are conserved by the exact flow.
    assert!(de / ke < 1e-4 && dh / (i3 * 60.0) < 1e-4 && ds / 60.0 < 1e-4);
}

#[test]
fn free_body_tumbling_about_intermediate_axis_conserves_energy_and_momentum() {
    let inertia = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
    let body = RigidBody::from_com(2.0, Vector3::zeros(), inertia);
    let mut mech = Mechanism::new(Vector3::zeros());
    let mut v = DVector::zeros(6);
    v[3] = 0.01;
    v[4] = 5.0;
    v[5] = 0.01;
    v[0] = 0.3; // drift of the centre of mass
    mech.add_body("free", Box::new(body), Pose::rigid(Vector3::zeros(), UnitQuaternion::identity()), v).unwrap();
    let mut s = GeneralizedAlpha::new(&mech, 2e-3, 0.9, SolverOptions::default()).unwrap();
    let hvec = |s: &GeneralizedAlpha| -> Vector3<f64> {
        let w = Vector3::new(s.velocities()[3], s.velocities()[4], s.velocities()[5]);
        s.poses()[0].rot * (inertia * w)
    };
    let (e0, h0) = (s.energy(), hvec(&s));
    let (mut de, mut dh): (f64, f64) = (0.0, 0.0);
    let mut flipped = false;
    while s.time() < 10.0 {
        s.step().unwrap();
        de = de.max((s.energy() - e0).abs() / e0);
        dh = dh.max((hvec(&s) - h0).norm() / h0.norm());
        flipped |= s.velocities()[4] < -4.0;
        assert!((s.poses()[0].rot.into_inner().norm() - 1.0).abs() < 1e-13);
    }
    eprintln!("energy {de:e}, H {dh:e}, flipped {flipped}");
    // The tumbling (ω̄_y reverses) happens; the translational drift is exact; energy and the
    // global angular momentum vector are conserved to the O(h²) error, measured ≈ 1e-4 over
    // the flips at h = 2 ms (ω h = 0.01); bound 1e-3.
    assert!(flipped);
    assert!((s.poses()[0].r.x - 0.3 * s.time()).abs() < 1e-10);
    assert!(de < 1e-3 && dh < 1e-3, "energy {de:e}, angular momentum {dh:e}");
}
