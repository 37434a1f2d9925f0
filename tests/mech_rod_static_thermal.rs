//! Heating the connecting rod at rest: the monolithic slider-crank with crank speed 0, a
//! constant prescribed temperature on the upper half of a band of the rod surface
//! (convection to ambient elsewhere) and structural damping, settles to the static thermal
//! deformation of the full FE model.
//!
//! The reference is computed here independently of the reduction: `fe::assemble` of the
//! same mesh, the steady conduction problem (K_T + H) ϑ = 0 with the patch nodes held at
//! ΔT, and the static problem K u = K_uT ϑ with both end faces tied rigidly (RBE2) to
//! their masters and the supports the mechanism imposes at rest, linearised about the
//! initial rod pose: a spherical joint at end0 (master translation fixed), and at end1 the
//! universal joint on the slider (master translation free only along the rail, the twist
//! about y_rod × z_global fixed). These supports are statically determinate, so the rod
//! deforms freely and the elongation and bow relative to the chord are the free thermal
//! deformation with rigid end faces.
//!
//! Why the mechanical run starts at the thermal steady state: the rod's conduction time
//! constants are 10²–10³ s (ρ c r /(2 h) ≈ 110 s for the film, L²/a ≈ 2000 s along the
//! rod), 10⁶ or more steps to reach; the reduced thermal steady state is instead compared
//! with the full FE field directly (first test), and the mechanical run then starts from it
//! with p_f = 0 (the sudden thermal load), so what converges is the damped mechanics.
//!
//! Coarse mesh (12 hex20 layers instead of 30) so that the dense full-FE solve is quick;
//! the comparison is exact in the basis at any mesh, the coarseness only changes both sides.

use crate::mech_rod_common;
use mech_rod_common::*;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use std::sync::OnceLock;
use thermoflex::body::FlexibleBody;
use thermoflex::fe::{self, Sparse};
use thermoflex::model::monolithic::{self, SceneModel, ScheduledThermal};
use thermoflex::model::{ROD, slider_crank};
use thermoflex::reduction::ReducedBody;
use thermoflex::scene::{self, PatchLoad, Scene};
use thermoflex::solver::{GeneralizedAlpha, SolverOptions};

/// Prescribed temperature rise of the hot patch, K.
const DT: f64 = 400.0;

const SCENE: &str = r#"
name = "rod_heated_at_rest"
[body]
mesh = { kind = "round_bar", length = 0.30, radius = 0.003, axial_divisions = 12, section_divisions = 1, element = "hex20" }
material = { youngs_modulus = 200e9, poisson_ratio = 0.3, density = 7870.0, conductivity = 45.0, specific_heat = 460.0, expansion = 1.2e-5, reference_temperature = 293.15 }
[[body.interfaces]]
name = "end0"
faces = { set = "end0" }
[[body.interfaces]]
name = "end1"
faces = { set = "end1" }
# The upper half (z > 0) of a band near mid-span: the rod bows in z as well as stretching.
[[body.patches]]
name = "hot_top"
faces = { set = "lateral", within = { min = [0.10, -1.0, 1e-4], max = [0.20, 1.0, 1.0] } }
load = { kind = "temperature", temperature = 693.15 }
[[body.patches]]
name = "air_left"
faces = { set = "lateral", within = { min = [0.0, -1.0, -1.0], max = [0.10, 1.0, 1.0] } }
load = { kind = "convection", film_coefficient = 50.0, ambient = 293.15 }
[[body.patches]]
name = "air_right"
faces = { set = "lateral", within = { min = [0.20, -1.0, -1.0], max = [0.30, 1.0, 1.0] } }
load = { kind = "convection", film_coefficient = 50.0, ambient = 293.15 }
[effects]
structural_damping = true
[mechanism]
kind = "slider_crank"
crank_length = 0.15
crank_speed = 0.0
offset = 0.10
[reduction]
structural_modes = 8
thermal_modes = 6
# Strong modal damping so the sudden thermal load dies out within ~0.05 s (the first
# bending mode, ≈ 130 Hz, decays as exp(−ζ ω t)).
damping_ratio = 0.4
[solver]
end_time = 0.1
step = 2e-4
rho_inf = 0.5
"#;

struct Setup {
    scene: Scene,
    rb: ReducedBody,
    mesh: fe::Mesh,
    fem: fe::FeModel,
}

fn setup() -> &'static Setup {
    static S: OnceLock<Setup> = OnceLock::new();
    S.get_or_init(|| {
        let scene = scene::from_toml_str(SCENE, "rod_heated_at_rest").expect("scene parses");
        let rb = reduce(&scene);
        let mesh = fe::build_mesh(&scene.body.graded_mesh(), &scenes_dir()).expect("mesh");
        let fem = fe::assemble(&mesh, &scene.body.material).expect("FE model");
        Setup { scene, rb, mesh, fem }
    })
}

/// Dense copy of a faer sparse matrix.
fn dense(a: &Sparse) -> DMatrix<f64> {
    let mut d = DMatrix::zeros(a.nrows(), a.ncols());
    for j in 0..a.ncols() {
        for (&i, &v) in a.symbolic().row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            d[(i, j)] += v;
        }
    }
    d
}

/// Nodes of a patch of the scene.
fn patch_faces(s: &Setup, name: &str) -> Vec<fe::Face> {
    let p = s.scene.body.patches.iter().find(|p| p.name == name).expect("patch");
    fe::select_faces(&s.mesh, &p.faces).expect("faces")
}

/// Full-FE steady temperature rise: (K_T + H) ϑ = H ϑ_ambient (= 0) on the free nodes,
/// ϑ = ΔT on the hot patch's nodes.
fn full_steady_temperature(s: &Setup) -> DVector<f64> {
    let n = s.mesh.nodes.len();
    let mut a = dense(&s.fem.conductivity);
    for p in &s.scene.body.patches {
        if let PatchLoad::Convection { film_coefficient, .. } = p.load {
            let (h, _) = fe::convection(&s.mesh, &patch_faces(s, &p.name), film_coefficient);
            a += dense(&h);
        }
    }
    let hot = fe::face_nodes(&patch_faces(s, "hot_top"));
    let mut fixed = vec![false; n];
    for &i in &hot {
        fixed[i] = true;
    }
    let free: Vec<usize> = (0..n).filter(|&i| !fixed[i]).collect();
    let mut aff = DMatrix::zeros(free.len(), free.len());
    let mut b = DVector::zeros(free.len());
    for (r, &i) in free.iter().enumerate() {
        for (c, &j) in free.iter().enumerate() {
            aff[(r, c)] = a[(i, j)];
        }
        b[r] = -hot.iter().map(|&j| a[(i, j)] * DT).sum::<f64>();
    }
    let x = aff.cholesky().expect("conduction matrix is SPD").solve(&b);
    let mut t = DVector::from_element(n, DT);
    for (r, &i) in free.iter().enumerate() {
        t[i] = x[r];
    }
    t
}

/// The full-FE static thermal deformation under the mechanism's supports at rest, as
/// (elongation, mid-span deflection y, z) in the rod frame, and the master displacements.
fn full_static_deformation(s: &Setup, theta: &DVector<f64>, rod_rot: &Matrix3<f64>) -> (f64, f64, f64) {
    let nodes: Vec<Vector3<f64>> = s.mesh.nodes.iter().map(|x| Vector3::from(*x)).collect();
    let n = nodes.len();
    // RBE2: every end-face node follows its master (face centroid) rigidly.
    let mut owner = vec![usize::MAX; n];
    let mut masters = Vec::new();
    for (k, spec) in s.scene.body.interfaces.iter().enumerate() {
        let set = fe::face_nodes(&fe::select_faces(&s.mesh, &spec.faces).unwrap());
        let c = set.iter().map(|&i| nodes[i]).sum::<Vector3<f64>>() / set.len() as f64;
        for &i in &set {
            owner[i] = k;
        }
        masters.push(c);
    }
    // Unknowns w: 3 per free node, then 6 per master (translation, small rotation).
    let mut index = vec![usize::MAX; n];
    let mut nw = 0;
    for i in 0..n {
        if owner[i] == usize::MAX {
            index[i] = nw;
            nw += 3;
        }
    }
    let m0 = nw;
    nw += 12;
    // T rows: u_i,d = Σ (w index, coefficient); slave: u = u_m + θ_m × (x − x_m).
    let t_row = |dof: usize| -> Vec<(usize, f64)> {
        let (i, d) = (dof / 3, dof % 3);
        if owner[i] == usize::MAX {
            return vec![(index[i] + d, 1.0)];
        }
        let base = m0 + 6 * owner[i];
        let r = nodes[i] - masters[owner[i]];
        // (θ × r)_d = Σ_e θ_e (e_e × r)_d.
        let mut row = vec![(base + d, 1.0)];
        for e in 0..3 {
            let c = Vector3::ith(e, 1.0).cross(&r)[d];
            if c != 0.0 {
                row.push((base + 3 + e, c));
            }
        }
        row
    };
    let rows: Vec<Vec<(usize, f64)>> = (0..3 * n).map(t_row).collect();
    // Supports (Lagrange multipliers), in the rod frame at t = 0.
    let rail = rod_rot.transpose() * Vector3::x();
    let slider_z = rod_rot.transpose() * Vector3::z();
    let n1 = rail.cross(&Vector3::y()).normalize();
    let n2 = rail.cross(&n1).normalize();
    let twist = Vector3::y().cross(&slider_z);
    let mut g: Vec<(usize, Vector3<f64>)> = (0..3).map(|d| (m0, Vector3::ith(d, 1.0))).collect();
    g.push((m0 + 6, n1));
    g.push((m0 + 6, n2));
    g.push((m0 + 9, twist));
    let nk = nw + g.len();
    let mut kkt = DMatrix::zeros(nk, nk);
    let k = &s.fem.stiffness;
    for j in 0..k.ncols() {
        for (&i, &v) in k.symbolic().row_idx_of_col_raw(j).iter().zip(k.val_of_col(j)) {
            for &(a, ta) in &rows[i] {
                for &(b, tb) in &rows[j] {
                    kkt[(a, b)] += ta * v * tb;
                }
            }
        }
    }
    for (r, (base, dir)) in g.iter().enumerate() {
        for d in 0..3 {
            kkt[(nw + r, base + d)] = dir[d];
            kkt[(base + d, nw + r)] = dir[d];
        }
    }
    // Load Tᵀ K_uT ϑ.
    let f_u = dense(&s.fem.thermal_stress) * theta;
    let mut rhs = DVector::zeros(nk);
    for (i, row) in rows.iter().enumerate() {
        for &(a, ta) in row {
            rhs[a] += ta * f_u[i];
        }
    }
    let w = kkt.lu().solve(&rhs).expect("supports are statically determinate");
    let u_of = |i: usize| -> Vector3<f64> {
        Vector3::from_fn(|d, _| rows[3 * i + d].iter().map(|&(a, c)| c * w[a]).sum::<f64>())
    };
    let u0 = Vector3::new(w[m0], w[m0 + 1], w[m0 + 2]);
    let u1 = Vector3::new(w[m0 + 6], w[m0 + 7], w[m0 + 8]);
    let chord = masters[1] - masters[0];
    let e = chord.normalize();
    // Mid-span: half-way between the masters, which is a node of this mesh.
    let xp = 0.5 * (masters[0] + masters[1]);
    let ip = (0..n).min_by(|&a, &b| (nodes[a] - xp).norm().total_cmp(&(nodes[b] - xp).norm())).unwrap();
    assert!((nodes[ip] - xp).norm() < 1e-9, "the mid-span point is a node");
    let xi = (xp - masters[0]).dot(&chord) / chord.norm_squared();
    let d = u_of(ip) - ((1.0 - xi) * u0 + xi * u1);
    // Linearised about the rest pose: the rigid rotation left by the supports drops out of
    // e·(u1 − u0) and of d (the probe lies on the chord); the chord turns by O(u/L) only.
    (e.dot(&(u1 - u0)), d.y, d.z)
}

#[test]
fn reduced_steady_temperature_matches_full_fe() {
    let s = setup();
    let thermal = ScheduledThermal::new(&s.scene.body.patches, &s.rb).unwrap();
    let inputs = thermal.inputs(0.0);
    let z = thermal.model().steady_state(&inputs).unwrap();
    let p_t = thermal.model().p_t(z.as_slice(), &inputs).unwrap();
    let rod = FlexibleBody::new(&s.rb);
    let t_red = rod.nodal_temperatures(p_t.as_slice());
    let t_full = full_steady_temperature(s);
    assert_eq!(t_red.len(), t_full.len());
    for (a, b) in s.rb.field.nodes.iter().zip(&s.mesh.nodes) {
        assert!((Vector3::from(*a) - Vector3::from(*b)).norm() < 1e-14, "body frame = mesh frame");
    }
    let t_ref = s.rb.material.reference_temperature;
    let err = t_red.iter().zip(t_full.iter()).map(|(a, b)| (a - t_ref - b).abs()).fold(0.0, f64::max);
    let t_min = t_full.min();
    eprintln!("steady ϑ: max |reduced − full| = {err:e} K (ϑ range {t_min:.3} … {DT} K)");
    // The thermal constraint mode of the patch is the static conduction response (with the
    // film terms) to a unit patch temperature, so the reduced steady state is exact in the
    // basis: agreement to round-off of the two factorisations, bound 1e-8 ΔT.
    assert!(err < 1e-8 * DT, "steady temperature error {err:e} K");
    // Not trivial: the field falls well below the patch temperature at the rod ends.
    assert!(t_min < 0.5 * DT);
}

#[test]
fn rod_heated_at_rest_settles_to_full_fe_static_deformation() {
    let s = setup();
    let rb = &s.rb;
    assert!(rb.effects.structural_damping && rb.effects.thermal_expansion);
    let spec = s.scene.mechanism.clone().unwrap();
    let rod = FlexibleBody::try_new(rb).unwrap();
    let mut mech = slider_crank(&spec, Box::new(rod.clone()), Vector3::zeros()).unwrap();
    let thermal = ScheduledThermal::new(&s.scene.body.patches, rb).unwrap();
    let z_ss = thermal.model().steady_state(&thermal.inputs(0.0)).unwrap();
    mech.attach_first_order(ROD, Box::new(thermal), z_ss.as_slice().to_vec()).unwrap();
    mech.make_consistent(1e-12).unwrap();
    let rod_rot = mech.initial_poses()[ROD].rot.to_rotation_matrix().into_inner();
    let model =
        SceneModel { mechanism: mech, rod, crank_speed: 0.0, reference_temperature: rb.material.reference_temperature };
    let mut solver =
        GeneralizedAlpha::new(&model.mechanism, s.scene.solver.step, s.scene.solver.rho_inf, SolverOptions::default())
            .unwrap();

    let t_full = full_steady_temperature(s);
    let (el, dy, dz) = full_static_deformation(s, &t_full, &rod_rot);
    eprintln!("full FE: elongation {el:e} m, bow y {dy:e} m, z {dz:e} m");
    // Sanity of the reference: the elongation lies between 0 and α L ΔT, the bow is
    // mostly in z (heated on top) and of the order of α ΔT L²/(8 r) × the heated share.
    let alpha = s.scene.body.material.expansion;
    assert!(el > 0.0 && el < alpha * 0.30 * DT);
    assert!(dz.abs() > 1e-6 && dy.abs() < 1e-3 * dz.abs(), "bow y {dy:e}, z {dz:e}");

    let mut hist = Vec::new();
    while solver.time() < s.scene.solver.end_time - 1e-12 {
        solver.step().expect("step converges");
        let q = monolithic::sample(&model, &solver);
        hist.push(q);
    }
    let last = hist.last().unwrap();
    let (e_el, e_dy, e_dz) = ((last[5] - el).abs(), (last[3] - dy).abs(), (last[4] - dz).abs());
    eprintln!(
        "monolithic at t = {:.3} s: elongation {:e} (err {e_el:e}), bow y {:e} (err {e_dy:e}), z {:e} (err {e_dz:e})",
        last[0], last[5], last[3], last[4]
    );
    // The transient: the sudden thermal load starts a vibration that must actually decay.
    let early = hist.iter().take(25).map(|q| (q[4] - dz).abs()).fold(0.0, f64::max);
    assert!(early > 1e-3 * dz.abs(), "the run starts away from the static state ({early:e})");
    // Tolerance: the static state of the reduced model is exact (thermally induced modes
    // span the thermal deformation), so what remains is the decayed transient, exp(−ζ ω₁ t)
    // ≈ exp(−0.4 · 830 · 0.1) ≈ 4e-15 for the first bending mode, plus the Newton
    // tolerance (1e-11 m); and the O(u²/L) geometric difference of the exact chord length
    // (≈ 1e-9 m) against the linear reference. Bound: 1e-6 relative to each quantity's scale.
    let scale = el.abs().max(dz.abs());
    assert!(e_el < 1e-6 * scale && e_dz < 1e-6 * scale && e_dy < 1e-6 * scale, "errors {e_el:e} {e_dy:e} {e_dz:e}");
}
