//! Element patch tests on distorted meshes (every element kind): a linear displacement
//! field gives exactly the nodal forces of its constant stress, a rigid motion gives none,
//! a linear temperature field gives exactly its boundary heat flow, the thermal stress
//! coupling of a uniform temperature equals its boundary traction, and the mass and heat
//! capacity sum to ρV and ρcV.

use crate::fe_common;
use fe_common::*;
use thermoflex::fe::shape::{corner_count, edges};
use thermoflex::fe::{Face, Mesh, assemble, build_mesh, surface_load};
use thermoflex::scene::{ElementKind, MeshSource};

const KINDS: [ElementKind; 4] = [ElementKind::Hex8, ElementKind::Hex20, ElementKind::Tet4, ElementKind::Tet10];
const L: f64 = 0.3;
const W: f64 = 0.2;
const H: f64 = 0.1;

fn box_mesh(kind: ElementKind, divisions: [usize; 3]) -> Mesh {
    build_mesh(
        &MeshSource::BoxBar { length: L, width: W, height: H, divisions, element: kind, refine: None },
        std::path::Path::new("."),
    )
    .expect("valid box bar")
}

fn on_boundary(p: &[f64; 3]) -> bool {
    let eps = 1e-12;
    p[0].abs() < eps
        || (p[0] - L).abs() < eps
        || (p[1].abs() - W / 2.0).abs() < eps
        || (p[2].abs() - H / 2.0).abs() < eps
}

/// A 3×3×3 box with every interior corner node moved by up to 0.2 of the element size in
/// each direction (deterministic), mid-edge nodes kept at edge midpoints: straight-edged
/// distorted elements, for which the Gauss rules integrate ∫∇N dV exactly.
fn distorted(kind: ElementKind) -> Mesh {
    let mut mesh = box_mesh(kind, [3, 3, 3]);
    let h = [L / 3.0, W / 3.0, H / 3.0];
    let mut corner = vec![false; mesh.nodes.len()];
    for el in &mesh.elements {
        for &a in &el.nodes[..corner_count(el.kind)] {
            corner[a] = true;
        }
    }
    let mut seed = 12345u64;
    let mut rand = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    for a in 0..mesh.nodes.len() {
        if corner[a] && !on_boundary(&mesh.nodes[a]) {
            for i in 0..3 {
                mesh.nodes[a][i] += 0.2 * h[i] * rand();
            }
        }
    }
    for el in mesh.elements.clone() {
        let nc = corner_count(el.kind);
        if el.nodes.len() > nc {
            for (k, &[i, j]) in edges(el.kind).iter().enumerate() {
                let (p, q) = (mesh.nodes[el.nodes[i]], mesh.nodes[el.nodes[j]]);
                mesh.nodes[el.nodes[nc + k]] = std::array::from_fn(|d| 0.5 * (p[d] + q[d]));
            }
        }
    }
    mesh
}

/// Outward unit normal of a planar face (from its first three corners).
fn normal(mesh: &Mesh, f: &Face) -> [f64; 3] {
    let p = |k: usize| mesh.nodes[f.nodes[k]];
    let u: [f64; 3] = std::array::from_fn(|i| p(1)[i] - p(0)[i]);
    let v: [f64; 3] = std::array::from_fn(|i| p(2)[i] - p(0)[i]);
    let n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    n.map(|c| c / len)
}

/// Σ over boundary faces of t(n) ∫ N_a dA: the consistent nodal load of a traction t(n)
/// (3 components per node) on a body whose boundary faces are planar.
fn boundary_load(mesh: &Mesh, comps: usize, t: impl Fn([f64; 3]) -> Vec<f64>) -> Vec<f64> {
    let mut f = vec![0.0; comps * mesh.nodes.len()];
    for faces in mesh.face_sets.values() {
        for face in faces {
            let tn = t(normal(mesh, face));
            let w = surface_load(mesh, std::slice::from_ref(face));
            for &a in &face.nodes {
                for c in 0..comps {
                    f[comps * a + c] += tn[c] * w[a];
                }
            }
        }
    }
    f
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// K u for u = A x + b equals the nodal load of the constant traction σ n, node by node
/// (interior nodes: zero). Both sides are exact integrals of polynomials here, so the
/// difference is round-off: tolerance 1e-10 of the largest force.
#[test]
fn linear_displacement_gives_exact_nodal_forces() {
    let m = steel();
    let (e, nu) = (m.youngs_modulus, m.poisson_ratio);
    let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    let mu = e / (2.0 * (1.0 + nu));
    let grad = [[1.0e-3, 2.0e-4, -3.0e-4], [5.0e-4, -7.0e-4, 1.0e-4], [-2.0e-4, 3.0e-4, 6.0e-4]];
    let eps: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| 0.5 * (grad[i][j] + grad[j][i])));
    let tr = eps[0][0] + eps[1][1] + eps[2][2];
    let sigma: [[f64; 3]; 3] =
        std::array::from_fn(|i| std::array::from_fn(|j| 2.0 * mu * eps[i][j] + if i == j { lambda * tr } else { 0.0 }));
    for kind in KINDS {
        let mesh = distorted(kind);
        let fe = assemble(&mesh, &m).expect("valid model");
        let u: Vec<f64> = mesh
            .nodes
            .iter()
            .flat_map(|x| (0..3).map(move |i| 1e-4 * (i as f64 + 1.0) + (0..3).map(|j| grad[i][j] * x[j]).sum::<f64>()))
            .collect();
        let f = matvec(&fe.stiffness, &u);
        let want = boundary_load(&mesh, 3, |n| (0..3).map(|i| (0..3).map(|j| sigma[i][j] * n[j]).sum()).collect());
        let err = max_diff(&f, &want) / max_abs(&want);
        assert!(err < 1e-10, "{kind:?}: relative nodal force error {err:e}");
    }
}

/// A rigid motion (translation plus infinitesimal rotation) produces no force:
/// ‖K u‖ ≤ 1e-10 · ‖K‖ ‖u‖ (round-off of sums of ~100 terms of size ‖K‖‖u‖).
#[test]
fn rigid_motion_gives_zero_force() {
    let m = steel();
    for kind in KINDS {
        let mesh = distorted(kind);
        let fe = assemble(&mesh, &m).expect("valid model");
        let (t, w) = ([1e-3, -2e-3, 5e-4], [3e-3, 1e-3, -2e-3]);
        let u: Vec<f64> = mesh
            .nodes
            .iter()
            .flat_map(|x| {
                [t[0] + w[1] * x[2] - w[2] * x[1], t[1] + w[2] * x[0] - w[0] * x[2], t[2] + w[0] * x[1] - w[1] * x[0]]
            })
            .collect();
        let f = matvec(&fe.stiffness, &u);
        let kmax = max_abs(fe.stiffness.val());
        let err = max_abs(&f) / (kmax * max_abs(&u));
        assert!(err < 1e-10, "{kind:?}: rigid-motion force {err:e}");
        // K is symmetric (to round-off of the element sums).
        let d = dense(&fe.stiffness);
        let asym = (0..d.nrows())
            .flat_map(|r| (0..r).map(move |c| (r, c)))
            .fold(0.0f64, |a, (r, c)| a.max((d[(r, c)] - d[(c, r)]).abs()));
        assert!(asym < 1e-12 * kmax, "{kind:?}: K asymmetry {asym:e}");
    }
}

/// Heat patch test: K_T T for T = g·x + T0 equals the boundary heat flow ∫ N_a k g·n dA;
/// and K_uT 1 (uniform ϑ = 1) equals the traction of the thermal stress, ∫ N_a (3λ+2μ)α n dA.
/// Round-off tolerance 1e-10 relative, as above.
#[test]
fn linear_temperature_and_uniform_heating_patch() {
    let m = steel();
    let (e, nu) = (m.youngs_modulus, m.poisson_ratio);
    let beta = e / (1.0 - 2.0 * nu) * m.expansion;
    let g = [30.0, -20.0, 50.0];
    for kind in KINDS {
        let mesh = distorted(kind);
        let fe = assemble(&mesh, &m).expect("valid model");
        let t: Vec<f64> = mesh.nodes.iter().map(|x| 7.0 + g[0] * x[0] + g[1] * x[1] + g[2] * x[2]).collect();
        let q = matvec(&fe.conductivity, &t);
        let want = boundary_load(&mesh, 1, |n| vec![m.conductivity * (g[0] * n[0] + g[1] * n[1] + g[2] * n[2])]);
        let err = max_diff(&q, &want) / max_abs(&want);
        assert!(err < 1e-10, "{kind:?}: heat flow error {err:e}");
        // A uniform temperature conducts no heat.
        let q0 = matvec(&fe.conductivity, &vec![1.0; mesh.nodes.len()]);
        assert!(max_abs(&q0) < 1e-12 * max_abs(fe.conductivity.val()), "{kind:?}: K_T 1 ≠ 0");
        let f = matvec(&fe.thermal_stress, &vec![1.0; mesh.nodes.len()]);
        let want = boundary_load(&mesh, 3, |n| n.iter().map(|c| beta * c).collect());
        let err = max_diff(&f, &want) / max_abs(&want);
        assert!(err < 1e-10, "{kind:?}: thermal stress load error {err:e}");
    }
}

/// Σ m_ab = ρ V, Σ C_ab = ρ c V, and the first moment Σ_ab m_ab x_b = ρ V x_c (centroid at
/// (L/2, 0, 0)) on undistorted meshes, where the integrals are exact: tolerance 1e-12
/// relative. m is symmetric with positive diagonal.
#[test]
fn mass_and_capacity_sum_to_rho_volume() {
    let m = steel();
    let v = L * W * H;
    for kind in KINDS {
        let mesh = box_mesh(kind, [3, 2, 2]);
        let fe = assemble(&mesh, &m).expect("valid model");
        let mass = total(&fe.mass);
        assert!((mass - m.density * v).abs() < 1e-12 * m.density * v, "{kind:?}: mass {mass} vs {}", m.density * v);
        let cap = total(&fe.capacity);
        let want = m.density * m.specific_heat * v;
        assert!((cap - want).abs() < 1e-12 * want, "{kind:?}: capacity {cap} vs {want}");
        let x: Vec<f64> = mesh.nodes.iter().map(|p| p[0]).collect();
        let moment: f64 = matvec(&fe.mass, &x).iter().sum();
        let want = m.density * v * L / 2.0;
        assert!((moment - want).abs() < 1e-12 * want, "{kind:?}: first moment {moment} vs {want}");
        let d = dense(&fe.mass);
        for r in 0..d.nrows() {
            assert!(d[(r, r)] > 0.0);
            for c in 0..r {
                assert!((d[(r, c)] - d[(c, r)]).abs() < 1e-15 * d[(r, r)].abs().max(1.0));
            }
        }
    }
}
