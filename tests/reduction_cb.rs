//! The thermomechanical Craig-Bampton reduction against the full-order FE model, solved
//! independently here with dense matrices: the RBE2 couplings and the frame's reference
//! conditions are imposed through a null-space basis of the constraint equations, not
//! through the reduction's own transformation.

use nalgebra::{DMatrix, DVector, SymmetricEigen, Vector3};
use std::path::Path;
use thermoflex::fe::{self, Sparse};
use thermoflex::reduction::{self, ReducedBody};
use thermoflex::scene::*;

/// A small steel box bar (Hex8, 8×2×2) with interfaces at both ends and a prescribed
/// temperature on a lateral band.
fn scene(modes: usize, thermal_modes: usize, induced: bool) -> Scene {
    let toml = format!(
        r#"
name = "small_bar"
[body]
mesh = {{ kind = "box_bar", length = 0.08, width = 0.01, height = 0.012, divisions = [8, 2, 2], element = "hex8", refine = {{ at = [] }} }}
material = {{ youngs_modulus = 200e9, poisson_ratio = 0.3, density = 7870.0, conductivity = 45.0, specific_heat = 460.0, expansion = 1.2e-5, reference_temperature = 293.15 }}
[[body.interfaces]]
name = "end0"
faces = {{ set = "end0" }}
[[body.interfaces]]
name = "end1"
faces = {{ set = "end1" }}
[[body.patches]]
name = "band"
faces = {{ set = "lateral", within = {{ min = [0.03, -1.0, 0.0], max = [0.05, 1.0, 1.0] }} }}
load = {{ kind = "temperature", temperature = 500.0 }}
[reduction]
structural_modes = {modes}
thermal_modes = {thermal_modes}
thermally_induced_modes = {induced}
"#
    );
    from_toml_str(&toml, "test").expect("valid scene")
}

fn reduce(s: &Scene) -> ReducedBody {
    reduction::reduce(&s.body_input(), Path::new("."), &mut |_| {}).expect("reduction succeeds").0
}

fn dense(a: &Sparse) -> DMatrix<f64> {
    let mut d = DMatrix::zeros(a.nrows(), a.ncols());
    let sym = a.symbolic();
    for j in 0..a.ncols() {
        for e in sym.col_ptr()[j]..sym.col_ptr()[j + 1] {
            d[(sym.row_idx()[e], j)] += a.val()[e];
        }
    }
    d
}

/// Full model with constraints: unknowns (u over all nodes, 6 dofs per master). Returns a
/// null-space basis Z of the constraints (RBE2 + chord-frame reference conditions), the
/// full K, M, K_uT over those unknowns, and the node count.
struct Full {
    z: DMatrix<f64>,
    k: DMatrix<f64>,
    m: DMatrix<f64>,
    kut: DMatrix<f64>,
    capacity: DMatrix<f64>,
    conductivity: DMatrix<f64>,
    n: usize,
}

fn full_model(s: &Scene) -> Full {
    let mesh = fe::build_mesh(&s.body.graded_mesh(), Path::new(".")).unwrap();
    let model = fe::assemble(&mesh, &s.body.material).unwrap();
    let n = mesh.nodes.len();
    let nu = 3 * n + 12;
    let mut k = DMatrix::zeros(nu, nu);
    k.view_mut((0, 0), (3 * n, 3 * n)).copy_from(&dense(&model.stiffness));
    let mut m = DMatrix::zeros(nu, nu);
    let ms = dense(&model.mass);
    for a in 0..n {
        for b in 0..n {
            for d in 0..3 {
                m[(3 * a + d, 3 * b + d)] = ms[(a, b)];
            }
        }
    }
    let mut kut = DMatrix::zeros(nu, n);
    kut.view_mut((0, 0), (3 * n, n)).copy_from(&dense(&model.thermal_stress));
    // Constraint rows G u = 0.
    let mut rows: Vec<DVector<f64>> = Vec::new();
    for (k_if, name) in ["end0", "end1"].iter().enumerate() {
        let faces = fe::select_faces(&mesh, &FaceSelection { set: name.to_string(), within: None }).unwrap();
        let nodes = fe::face_nodes(&faces);
        let xm: Vector3<f64> =
            nodes.iter().map(|&a| Vector3::from(mesh.nodes[a])).sum::<Vector3<f64>>() / nodes.len() as f64;
        let base = 3 * n + 6 * k_if;
        for &a in &nodes {
            let r = Vector3::from(mesh.nodes[a]) - xm;
            for d in 0..3 {
                let mut g = DVector::zeros(nu);
                g[3 * a + d] = 1.0;
                g[base + d] = -1.0;
                for e in 0..3 {
                    // −(θ × r)_d
                    g[base + 3 + e] -= Vector3::ith(e, 1.0).cross(&r)[d];
                }
                rows.push(g);
            }
        }
    }
    // Chord-frame reference conditions: end0 ux, uy, uz, rx; end1 uy, uz.
    for idx in [3 * n, 3 * n + 1, 3 * n + 2, 3 * n + 3, 3 * n + 7, 3 * n + 8] {
        let mut g = DVector::zeros(nu);
        g[idx] = 1.0;
        rows.push(g);
    }
    let g = DMatrix::from_rows(&rows.iter().map(|r| r.transpose()).collect::<Vec<_>>());
    // Null space: eigenvectors of GᵀG with zero eigenvalue. (The identity shift keeps
    // nalgebra's symmetric QR away from the exactly zero block, where it returned NaN.)
    let eig = SymmetricEigen::new(g.transpose() * &g + DMatrix::identity(nu, nu));
    let cols: Vec<DVector<f64>> = (0..nu)
        .filter(|&i| (eig.eigenvalues[i] - 1.0).abs() < 1e-10)
        .map(|i| eig.eigenvectors.column(i).into_owned())
        .collect();
    let z = DMatrix::from_columns(&cols);
    Full { z, k, m, kut, capacity: dense(&model.capacity), conductivity: dense(&model.conductivity), n }
}

fn generalized_eigenvalues(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Vec<f64> {
    let l = m.clone().cholesky().expect("M SPD");
    let li = l.l().try_inverse().unwrap();
    let a = &li * k * li.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let mut v: Vec<f64> = SymmetricEigen::new(a).eigenvalues.iter().copied().collect();
    v.sort_by(f64::total_cmp);
    v
}

fn m_ff(rb: &ReducedBody) -> DMatrix<f64> {
    let inv = &rb.invariants;
    let mut m = DMatrix::zeros(rb.n_f, rb.n_f);
    for i in 0..3 {
        m += inv.i2[4 * i].view((0, 0), (rb.n_f, rb.n_f));
    }
    m
}

/// Reduced static thermal deformation: K̄_ff p_f = −K̄_fT p_T, nodal u = Φ (p_f, p_T).
fn reduced_static(rb: &ReducedBody, p_t: &DVector<f64>) -> DVector<f64> {
    let p_f = -rb.k_ff.clone().cholesky().unwrap().solve(&(&rb.k_ft * p_t));
    let mut p = DVector::zeros(rb.n_f + rb.n_t);
    p.rows_mut(0, rb.n_f).copy_from(&p_f);
    p.rows_mut(rb.n_f, rb.n_t).copy_from(p_t);
    &rb.field.displacement * p
}

fn full_static(full: &Full, theta: &DVector<f64>) -> DVector<f64> {
    let kz = full.z.transpose() * &full.k * &full.z;
    let f = full.z.transpose() * (&full.kut * theta);
    let q = kz.cholesky().unwrap().solve(&f);
    (&full.z * q).rows(0, 3 * full.n).into_owned()
}

#[test]
fn static_thermal_deformation_is_exact_with_thermally_induced_modes_and_not_without() {
    let s = scene(4, 4, true);
    let rb = reduce(&s);
    let full = full_model(&s);
    let s_plain = scene(4, 4, false);
    let rb_plain = reduce(&s_plain);
    // Temperature fields in the thermal span: each basis field, and a random combination.
    let mut worst_tm: f64 = 0.0;
    let mut worst_plain: f64 = 0.0;
    for k in 0..=rb.n_t {
        let p_t = if k < rb.n_t {
            DVector::from_fn(rb.n_t, |i, _| if i == k { 100.0 } else { 0.0 })
        } else {
            DVector::from_fn(rb.n_t, |i, _| 50.0 * (1.0 + i as f64).sin())
        };
        let theta = &rb.field.temperature * &p_t;
        let u_full = full_static(&full, &theta);
        let err = (reduced_static(&rb, &p_t) - &u_full).norm() / u_full.norm();
        let err_plain = (reduced_static(&rb_plain, &p_t) - &u_full).norm() / u_full.norm();
        worst_tm = worst_tm.max(err);
        worst_plain = worst_plain.max(err_plain);
    }
    eprintln!("static thermal deformation: thermomechanical basis {worst_tm:.2e}, plain CB {worst_plain:.2e}");
    // The exact solution lies in the thermomechanical span (docs/theory.md), so only
    // round-off of the dense solves (condition ~1e8) remains.
    assert!(worst_tm < 1e-7, "thermomechanical basis error {worst_tm:e}");
    // Four fixed-interface modes cannot represent a local thermal load: percent-level error.
    assert!(worst_plain > 1e-3, "plain CB error {worst_plain:e} unexpectedly small");
}

#[test]
fn with_all_modes_the_reduced_structure_has_the_full_eigenvalues() {
    // 8×2×2 Hex8 bar (uniform layers: `refine.at = []`): 81 nodes, minus 2 × 9 interface nodes → 63 internal nodes, 189 dofs.
    let s = scene(189, 2, true);
    let rb = reduce(&s);
    assert_eq!(rb.n_f_modes, 189);
    let full = full_model(&s);
    let kz = full.z.transpose() * &full.k * &full.z;
    let mz = full.z.transpose() * &full.m * &full.z;
    let lam_full = generalized_eigenvalues(&kz, &mz);
    let lam_red = generalized_eigenvalues(&rb.k_ff, &m_ff(&rb));
    assert_eq!(lam_full.len(), lam_red.len());
    for (a, b) in lam_full.iter().zip(&lam_red).take(20) {
        // Same space, different basis: equal to the eigen-solve's round-off.
        assert!((a - b).abs() < 1e-8 * a.abs(), "full {a} reduced {b}");
    }
    // With 4 modes the lowest frequency is still close (Craig-Bampton converges from above).
    let rb4 = reduce(&scene(4, 2, true));
    let lam4 = generalized_eigenvalues(&rb4.k_ff, &m_ff(&rb4));
    assert!(lam4[0] >= lam_full[0] * (1.0 - 1e-9) && lam4[0] < lam_full[0] * 1.01);
}

#[test]
fn steady_temperature_from_thermal_constraint_modes_is_exact() {
    // Insulated bar, patch at a prescribed temperature: the steady field is uniform; the
    // reduced steady state must reproduce the full one.
    let s = scene(2, 3, true);
    let rb = reduce(&s);
    let full = full_model(&s);
    assert_eq!(rb.n_t_inputs, 1);
    let n_s = rb.n_t - rb.n_t_inputs;
    let k = &rb.k_tt;
    let k_ss = k.view((0, 0), (n_s, n_s)).into_owned();
    let k_sc = k.view((0, n_s), (n_s, 1)).into_owned();
    let p_c = 200.0;
    let p_s = -k_ss.cholesky().unwrap().solve(&(k_sc * p_c));
    let mut p_t = DVector::zeros(rb.n_t);
    p_t.rows_mut(0, n_s).copy_from(&p_s);
    p_t[n_s] = p_c;
    let theta = &rb.field.temperature * p_t;
    let err = theta.iter().map(|t| (t - p_c).abs()).fold(0.0, f64::max);
    assert!(err < 1e-9 * p_c, "steady temperature error {err}");
    // And the thermal time constants match the full model's with the patch held at zero.
    let mesh = fe::build_mesh(&s.body.graded_mesh(), Path::new(".")).unwrap();
    let patch = fe::face_nodes(&fe::select_faces(&mesh, &s.body.patches[0].faces).unwrap());
    let free: Vec<usize> = (0..full.n).filter(|a| !patch.contains(a)).collect();
    let pick = |a: &DMatrix<f64>| DMatrix::from_fn(free.len(), free.len(), |i, j| a[(free[i], free[j])]);
    let lam_full = generalized_eigenvalues(&pick(&full.conductivity), &pick(&full.capacity));
    for (tau, lam) in rb.time_constants_s.iter().zip(&lam_full) {
        assert!((tau * lam - 1.0).abs() < 1e-8, "time constant {tau} vs 1/{lam}");
    }
}

#[test]
fn invariants_total_mass_and_interface_rows() {
    let s = scene(4, 2, true);
    let rb = reduce(&s);
    let volume = 0.08 * 0.01 * 0.012;
    assert!((rb.invariants.mass - 7870.0 * volume).abs() < 1e-12 * rb.invariants.mass.max(1.0) * 1e3);
    // Chord frame: end1 master sits at (L, 0, 0) and its transverse translations are
    // reference conditions (zero rows).
    let end1 = &rb.interfaces[1];
    assert!((end1.position[0] - 0.08).abs() < 1e-12);
    assert!(end1.translation.row(1).norm() == 0.0 && end1.translation.row(2).norm() == 0.0);
    assert!(end1.translation.row(0).norm() > 0.0);
    let end0 = &rb.interfaces[0];
    assert!(end0.translation.norm() == 0.0 && end0.rotation.row(0).norm() == 0.0);
}
