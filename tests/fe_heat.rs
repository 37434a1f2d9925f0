//! Heat conduction and thermal expansion against closed-form solutions: transient 1D
//! conduction (Fourier series), the steady linear profile, a convecting fin, and free
//! uniform heating (ΔL = α L ϑ, no stress).

use crate::fe_common;
use fe_common::*;
use nalgebra::DMatrix;
use thermoflex::fe::{Mesh, assemble, build_mesh, convection, face_area, face_nodes, select_faces};
use thermoflex::scene::{ElementKind, FaceSelection, MeshSource};

fn bar(kind: ElementKind, length: f64, divisions: [usize; 3]) -> Mesh {
    build_mesh(
        &MeshSource::BoxBar { length, width: 0.01, height: 0.01, divisions, element: kind, refine: None },
        std::path::Path::new("."),
    )
    .expect("valid bar")
}

fn set_nodes(mesh: &Mesh, set: &str) -> Vec<usize> {
    face_nodes(&select_faces(mesh, &FaceSelection { set: set.into(), within: None }).expect("face set"))
}

/// Splits nodes into free ones and prescribed ones with their values.
fn partition(n: usize, prescribed: &[(usize, f64)]) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
    let mut value = vec![None; n];
    for &(a, v) in prescribed {
        value[a] = Some(v);
    }
    let free = (0..n).filter(|&a| value[a].is_none()).collect();
    let fixed: Vec<usize> = (0..n).filter(|&a| value[a].is_some()).collect();
    let vals = fixed.iter().map(|&a| value[a].unwrap_or(0.0)).collect();
    (free, fixed, vals)
}

fn sub(a: &DMatrix<f64>, rows: &[usize], cols: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), cols.len(), |r, c| a[(rows[r], cols[c])])
}

/// Steady state with both ends prescribed (ϑ = 1 at x = 0, 0 at x = L), insulated sides:
/// the linear profile lies in the element space, so it is reproduced to round-off (1e-10).
/// Then the transient from ϑ = 0 inside: exact modal time integration of C ϑ̇ + K_T ϑ = 0,
/// against the Fourier series ϑ = 1 − x/L − Σ 2/(nπ) sin(nπx/L) exp(−n²π²κt/L²).
/// The time integration is exact, so what remains is spatial error (measured 7.5e-5 of the
/// step on 20 Hex20 elements, 5.1e-6 on 40): tolerance 2e-4, and refinement must cut it
/// by at least 4 (quadratic elements converge at least as h²).
#[test]
fn transient_conduction_matches_fourier_series() {
    let length = 0.1;
    let mat = steel();
    let kappa = mat.conductivity / (mat.density * mat.specific_heat);
    let mut errs = Vec::new();
    for divisions in [[20, 1, 1], [40, 1, 1]] {
        let mesh = bar(ElementKind::Hex20, length, divisions);
        let fe = assemble(&mesh, &mat).expect("valid model");
        let n = mesh.nodes.len();
        let mut pres: Vec<(usize, f64)> = set_nodes(&mesh, "end0").into_iter().map(|a| (a, 1.0)).collect();
        pres.extend(set_nodes(&mesh, "end1").into_iter().map(|a| (a, 0.0)));
        let (free, fixed, vals) = partition(n, &pres);
        let (k, c) = (dense(&fe.conductivity), dense(&fe.capacity));
        let kff = sub(&k, &free, &free);
        let rhs: Vec<f64> = dense_matvec(&sub(&k, &free, &fixed), &vals).iter().map(|v| -v).collect();
        let steady = solve_spd(&kff, &rhs);
        let lin_err =
            free.iter().zip(&steady).map(|(&a, s)| (s - (1.0 - mesh.nodes[a][0] / length)).abs()).fold(0.0, f64::max);
        assert!(lin_err < 1e-10, "steady linear profile error {lin_err:e}");
        let (lam, x) = gen_eig(&kff, &sub(&c, &free, &free));
        // e = ϑ_f − ϑ_steady, e(0) = −ϑ_steady; modal amplitudes Xᵀ C e(0).
        let cff = sub(&c, &free, &free);
        let e0 = nalgebra::DVector::from_iterator(free.len(), steady.iter().map(|s| -s));
        let amp = x.transpose() * (&cff * e0);
        let mut worst: f64 = 0.0;
        for tau in [0.01, 0.05, 0.2] {
            let t = tau * length * length / kappa;
            let decay = nalgebra::DVector::from_iterator(
                lam.len(),
                lam.iter().zip(amp.iter()).map(|(l, a)| a * (-l * t).exp()),
            );
            let e = &x * decay;
            for (r, &a) in free.iter().enumerate() {
                let xa = mesh.nodes[a][0] / length;
                let series: f64 = (1..2000)
                    .map(|m| {
                        let m = m as f64 * std::f64::consts::PI;
                        2.0 / m * (m * xa).sin() * (-m * m * tau).exp()
                    })
                    .sum();
                let exact = 1.0 - xa - series;
                worst = worst.max((steady[r] + e[r] - exact).abs());
            }
        }
        eprintln!("transient {divisions:?}: max nodal error {worst:.3e}");
        errs.push(worst);
    }
    assert!(errs[0] < 2e-4, "coarse error {}", errs[0]);
    assert!(errs[1] < 0.25 * errs[0], "error did not fall 4×: {errs:?}");
}

/// Fin: end0 at ϑ = 1, lateral convection (h, ambient ϑ∞), insulated tip:
/// ϑ = ϑ∞ + (1 − ϑ∞) cosh(m(L−x))/cosh(mL), m² = hP/(kA). Biot number h(a/2)/k = 1.3e-3,
/// so the 1D fin model is good to ~1e-3 of the excess; tolerance 2e-3. Also checks
/// ∫ h N dA and H sum to h × lateral area, which is 4aL exactly.
#[test]
fn convecting_fin_matches_closed_form() {
    let (length, a) = (0.2, 0.01);
    let mat = steel();
    let m_fin: f64 = 10.0;
    let h = m_fin * m_fin * mat.conductivity * a / 4.0;
    let ambient = 0.3;
    let mesh = bar(ElementKind::Hex20, length, [20, 1, 1]);
    let fe = assemble(&mesh, &mat).expect("valid model");
    let lateral = select_faces(&mesh, &FaceSelection { set: "lateral".into(), within: None }).expect("lateral");
    let area = face_area(&mesh, &lateral);
    assert!((area - 4.0 * a * length).abs() < 1e-14, "lateral area {area}");
    let (hm, load) = convection(&mesh, &lateral, h);
    assert!((total(&hm) - h * area).abs() < 1e-12 * h * area);
    assert!((load.iter().sum::<f64>() - h * area).abs() < 1e-12 * h * area);
    let n = mesh.nodes.len();
    let pres: Vec<(usize, f64)> = set_nodes(&mesh, "end0").into_iter().map(|a| (a, 1.0)).collect();
    let (free, fixed, vals) = partition(n, &pres);
    let kh = dense(&fe.conductivity) + dense(&hm);
    let kp = dense_matvec(&sub(&kh, &free, &fixed), &vals);
    let rhs: Vec<f64> = free.iter().zip(&kp).map(|(&a, v)| ambient * load[a] - v).collect();
    let t = solve_spd(&sub(&kh, &free, &free), &rhs);
    let mut worst: f64 = 0.0;
    for (r, &node) in free.iter().enumerate() {
        let x = mesh.nodes[node][0];
        let exact = ambient + (1.0 - ambient) * (m_fin * (length - x)).cosh() / (m_fin * length).cosh();
        worst = worst.max((t[r] - exact).abs());
    }
    eprintln!("fin: max nodal error {worst:.3e}");
    assert!(worst < 2e-3, "fin error {worst}");
}

/// Free uniform heating ϑ: K u = K_uT 1 ϑ with a statically determinate 3-2-1 support
/// (node A fixed, B on the x axis through A free in x only, C free in x and y) removing
/// the rigid motions. The exact field u = αϑ(X − X_A) lies in every element space, so it
/// is reproduced to round-off (1e-9 relative), ΔL = αLϑ, and the support reactions — and
/// with them every stress — vanish.
#[test]
fn free_uniform_heating_expands_without_stress() {
    let mat = steel();
    let theta = 100.0;
    let round = MeshSource::RoundBar {
        length: 0.2,
        radius: 0.02,
        axial_divisions: 4,
        section_divisions: 1,
        element: ElementKind::Hex20,
        refine: None,
    };
    let mut meshes: Vec<(String, Mesh, [[f64; 3]; 3])> =
        [ElementKind::Hex8, ElementKind::Hex20, ElementKind::Tet4, ElementKind::Tet10]
            .into_iter()
            .map(|k| {
                (
                    format!("{k:?} box"),
                    bar(k, 0.1, [4, 2, 2]),
                    [[0.0, -0.005, -0.005], [0.1, -0.005, -0.005], [0.0, 0.005, -0.005]],
                )
            })
            .collect();
    meshes.push((
        "Hex20 round".into(),
        build_mesh(&round, std::path::Path::new(".")).expect("round bar"),
        [[0.0; 3], [0.2, 0.0, 0.0], [0.0, 0.01, 0.0]],
    ));
    for (what, mesh, pts) in meshes {
        let fe = assemble(&mesh, &mat).expect("valid model");
        let find = |p: [f64; 3]| {
            (0..mesh.nodes.len())
                .find(|&a| (0..3).all(|i| (mesh.nodes[a][i] - p[i]).abs() < 1e-12))
                .expect("support node exists")
        };
        let (na, nb, nc) = (find(pts[0]), find(pts[1]), find(pts[2]));
        let fixed = [3 * na, 3 * na + 1, 3 * na + 2, 3 * nb + 1, 3 * nb + 2, 3 * nc + 2];
        let n3 = 3 * mesh.nodes.len();
        let free: Vec<usize> = (0..n3).filter(|d| !fixed.contains(d)).collect();
        let k = dense(&fe.stiffness);
        let f = matvec(&fe.thermal_stress, &vec![theta; mesh.nodes.len()]);
        let uf = solve_spd(&restrict(&k, &free), &free.iter().map(|&d| f[d]).collect::<Vec<_>>());
        let mut u = vec![0.0; n3];
        for (r, &d) in free.iter().enumerate() {
            u[d] = uf[r];
        }
        let xa = mesh.nodes[na];
        let scale = mat.expansion * theta * 0.2;
        let field_err = (0..n3)
            .map(|d| (u[d] - mat.expansion * theta * (mesh.nodes[d / 3][d % 3] - xa[d % 3])).abs())
            .fold(0.0, f64::max);
        assert!(field_err < 1e-9 * scale, "{what}: displacement error {field_err:e}");
        let dl = u[3 * nb] - u[3 * na];
        let len = mesh.nodes[nb][0] - xa[0];
        assert!((dl - mat.expansion * len * theta).abs() < 1e-9 * scale, "{what}: ΔL = {dl}");
        // Residual K u − K_uT ϑ everywhere, supports included: the reactions.
        let ku = matvec(&fe.stiffness, &u);
        let fmax = f.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let reaction = ku.iter().zip(&f).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(reaction < 1e-9 * fmax, "{what}: reactions {reaction:e} (thermal loads up to {fmax:e})");
    }
}
