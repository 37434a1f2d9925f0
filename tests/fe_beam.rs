//! A bar's free-free and clamped-free eigenfrequencies (bending, axial, torsion) against
//! beam theory, converging under refinement, for Hex20, Tet10, Hex8, Tet4 box bars and a
//! Hex20 round bar. Dense eigen solves of the symmetric-definite pencil (K, m ⊗ I₃) on
//! small meshes.
//!
//! Reference: Euler-Bernoulli ω = (βL)² √(EI/(ρA)) / L² with the first-order Timoshenko
//! (shear and rotary inertia) correction factor 1 − ½ (β r)² (1 + E/(κG)), r² = I/A;
//! thin-rod axial ω = nπc/L (free-free), (2n−1)πc/(2L) (clamped-free), c = √(E/ρ);
//! circular-section torsion ω = nπ√(G/ρ)/L. The bars are slender (L/h = 30), so the
//! Timoshenko correction is 0.4 % (mode 1) to 1.2 % (mode 2) and its own error an order
//! smaller; lateral-inertia (Rayleigh-Love) corrections to the axial mode are ~1e-5.
//! The clamped 3D end face also stops the Poisson contraction at the root, which beam
//! theory ignores: measured +0.3–0.5 % on clamped modes that does not vanish under
//! refinement, so the clamped tolerances carry it.

use crate::fe_common;
use fe_common::*;
use thermoflex::fe::{Mesh, assemble, build_mesh, face_nodes, select_faces};
use thermoflex::scene::{ElementKind, FaceSelection, MeshSource};

const L: f64 = 0.3;
const H: f64 = 0.01;
/// Free-free and clamped-free βL of the first three bending modes.
const FREE: [f64; 3] = [4.730_040_745, 7.853_204_624, 10.995_607_838];
const CLAMPED: [f64; 3] = [1.875_104_069, 4.694_091_133, 7.854_757_438];

#[derive(Clone, Copy, Debug, PartialEq)]
enum Family {
    Bending,
    Axial,
    Torsion,
    Rigid,
}

struct Modes {
    /// Frequencies (rad/s) by family, ascending.
    bending: Vec<f64>,
    axial: Vec<f64>,
    torsion: Vec<f64>,
    rigid: usize,
}

/// Classifies a mode by where its kinetic energy is: axial if mostly u_x; torsion if the
/// lateral motion is perpendicular to the radius (ratio of (y u_z − z u_y)² to
/// r²|u_lat|² near 1; bending gives about 1/2).
fn classify(mesh: &Mesh, w: &[f64], phi: &[f64], omega: f64, omega_scale: f64) -> Family {
    if omega < 1e-6 * omega_scale {
        return Family::Rigid;
    }
    let (mut ex, mut elat, mut tors, mut rlat) = (0.0, 0.0, 0.0, 0.0);
    for (a, p) in mesh.nodes.iter().enumerate() {
        let (ux, uy, uz) = (phi[3 * a], phi[3 * a + 1], phi[3 * a + 2]);
        ex += w[a] * ux * ux;
        elat += w[a] * (uy * uy + uz * uz);
        tors += w[a] * (p[1] * uz - p[2] * uy).powi(2);
        rlat += w[a] * (p[1] * p[1] + p[2] * p[2]) * (uy * uy + uz * uz);
    }
    if ex > 0.9 * (ex + elat) {
        Family::Axial
    } else if tors > 0.85 * rlat {
        Family::Torsion
    } else {
        Family::Bending
    }
}

/// Eigenfrequencies of `mesh` (steel), free or with the `end0` face clamped.
fn modes(mesh: &Mesh, clamped: bool, count: usize) -> Modes {
    let fe = assemble(mesh, &steel()).expect("valid model");
    let mut keep: Vec<usize> = (0..3 * mesh.nodes.len()).collect();
    if clamped {
        let end = face_nodes(&select_faces(mesh, &FaceSelection { set: "end0".into(), within: None }).expect("end0"));
        keep.retain(|d| end.binary_search(&(d / 3)).is_err());
    }
    let k = restrict_sparse(&fe.stiffness, &keep);
    let m = restrict_sparse(&mass3_sparse(&fe.mass), &keep);
    let (lam, x) = lowest_modes(&k, &m, count);
    let lumped: Vec<f64> = matvec(&fe.mass, &vec![1.0; mesh.nodes.len()]);
    // Scale for "zero": the largest Rayleigh quotient of a single dof.
    let diag = |a: &thermoflex::fe::Sparse| {
        let mut d = vec![0.0; a.nrows()];
        a.triplet_iter().filter(|t| t.row == t.col).for_each(|t| d[t.row] += *t.val);
        d
    };
    let (kd, md) = (diag(&k), diag(&m));
    let omega_scale = kd.iter().zip(&md).map(|(a, b)| a / b).fold(0.0, f64::max).sqrt();
    let mut out = Modes { bending: vec![], axial: vec![], torsion: vec![], rigid: 0 };
    for j in 0..count.min(lam.len()) {
        let omega = lam[j].max(0.0).sqrt();
        let mut phi = vec![0.0; 3 * mesh.nodes.len()];
        for (r, &d) in keep.iter().enumerate() {
            phi[d] = x[(r, j)];
        }
        match classify(mesh, &lumped, &phi, omega, omega_scale) {
            Family::Rigid => out.rigid += 1,
            Family::Bending => out.bending.push(omega),
            Family::Axial => out.axial.push(omega),
            Family::Torsion => out.torsion.push(omega),
        }
    }
    out
}

fn box_bar(kind: ElementKind, divisions: [usize; 3]) -> Mesh {
    build_mesh(
        &MeshSource::BoxBar { length: L, width: H, height: H, divisions, element: kind, refine: None },
        std::path::Path::new("."),
    )
    .expect("valid bar")
}

/// Timoshenko-corrected bending frequency of mode with βL = `bl`, r² = I/A, shear factor κ.
fn bending(bl: f64, area: f64, inertia: f64, kappa: f64) -> f64 {
    let m = steel();
    let g = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
    let eb = bl * bl / (L * L) * (m.youngs_modulus * inertia / (m.density * area)).sqrt();
    let br2 = (bl / L).powi(2) * inertia / area;
    eb * (1.0 - 0.5 * br2 * (1.0 + m.youngs_modulus / (kappa * g)))
}

fn rod_speed() -> f64 {
    let m = steel();
    (m.youngs_modulus / m.density).sqrt()
}

/// Square section: A = h², I = h⁴/12, Cowper's κ = 10(1+ν)/(12+11ν).
fn square_bending(bl: f64) -> f64 {
    let nu = steel().poisson_ratio;
    bending(bl, H * H, H.powi(4) / 12.0, 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b) / b
}

/// Checks the first two bending frequencies (each a repeated pair on a square section) and
/// the first axial frequency of a free-free and a clamped-free bar against beam theory.
/// Returns the relative errors [free b1, free b2, free axial, clamped b1, clamped b2,
/// clamped axial].
fn check_bar(mesh: &Mesh, tol: f64, what: &str) -> [f64; 6] {
    let mut errs = [0.0; 6];
    for (c, clamped) in [false, true].into_iter().enumerate() {
        let md = modes(mesh, clamped, if clamped { 12 } else { 20 });
        assert_eq!(md.rigid, if clamped { 0 } else { 6 }, "{what} clamped={clamped}: rigid modes");
        let bl = if clamped { CLAMPED } else { FREE };
        assert!(md.bending.len() >= 4, "{what}: found {} bending modes", md.bending.len());
        for n in 0..2 {
            let (f1, f2) = (md.bending[2 * n], md.bending[2 * n + 1]);
            // Square section: the y and z bending modes are a repeated pair — exactly on a
            // hex mesh (1e-6: subspace-iteration convergence), to the tetrahedral cut's
            // asymmetry (0.5 %) on a tet mesh.
            let split = if what.starts_with("Tet") { 5e-3 } else { 1e-6 };
            assert!((f1 - f2).abs() < split * f1, "{what}: bending pair {n} split: {f1} {f2}");
            let e = rel(f1, square_bending(bl[n]));
            errs[3 * c + n] = e;
            assert!(e.abs() < tol, "{what} clamped={clamped}: bending mode {} error {:.3} %", n + 1, 100.0 * e);
        }
        let ax = if clamped {
            std::f64::consts::PI * rod_speed() / (2.0 * L)
        } else {
            std::f64::consts::PI * rod_speed() / L
        };
        let e = rel(md.axial[0], ax);
        errs[3 * c + 2] = e;
        assert!(e.abs() < tol, "{what} clamped={clamped}: axial error {:.3} %", 100.0 * e);
    }
    eprintln!("{what}: errors (%) free b1 b2 ax, clamped b1 b2 ax: {:?}", errs.map(|e| (1e5 * e).round() / 1e3));
    errs
}

/// Hex20: within 1 % of Timoshenko on 15×1×1 elements (the discretisation error of
/// quadratic elements two per bending half-wave, plus the ~0.1 % uncertainty of the
/// first-order Timoshenko estimate), and under nested refinement to 30×1×1 every
/// frequency decreases (Rayleigh-Ritz) and the error does not grow by more than that
/// uncertainty.
#[test]
fn hex20_box_bar_frequencies_converge_to_beam_theory() {
    let coarse = check_bar(&box_bar(ElementKind::Hex20, [15, 1, 1]), 0.01, "Hex20 15x1x1");
    let fine = check_bar(&box_bar(ElementKind::Hex20, [30, 1, 1]), 0.005, "Hex20 30x1x1");
    for k in 0..6 {
        assert!(fine[k] < coarse[k] + 1e-9, "mode {k}: Rayleigh-Ritz monotonicity violated");
        assert!(fine[k].abs() < coarse[k].abs() + 1e-3, "mode {k}: error grew from {} to {}", coarse[k], fine[k]);
    }
}

/// Tet10 (each hex cut into six tetrahedra): within 2 % on 15×1×1 (a coarser space than
/// Hex20 across the section), and the error shrinks on 30×1×1.
#[test]
fn tet10_box_bar_frequencies_converge_to_beam_theory() {
    let coarse = check_bar(&box_bar(ElementKind::Tet10, [15, 1, 1]), 0.02, "Tet10 15x1x1");
    let fine = check_bar(&box_bar(ElementKind::Tet10, [30, 1, 1]), 0.01, "Tet10 30x1x1");
    for k in [0, 1, 3, 4] {
        assert!(fine[k].abs() < coarse[k].abs(), "bending {k}: error did not shrink ({} → {})", coarse[k], fine[k]);
    }
}

/// Linear elements lock in bending (parasitic shear), so only convergence is asserted for
/// bending: the first free-free bending error falls by at least 40 % when the mesh is
/// refined 2× in every direction, starting from above (stiff). Axial: within 1 % on the
/// coarse mesh (linear elements, consistent mass: (πh/L)²/24 ≈ 0.2 %).
#[test]
fn linear_elements_converge_from_above() {
    for kind in [ElementKind::Hex8, ElementKind::Tet4] {
        let c = modes(&box_bar(kind, [15, 1, 1]), false, 20);
        let f = modes(&box_bar(kind, [30, 2, 2]), false, 20);
        let (ec, ef) = (rel(c.bending[0], square_bending(FREE[0])), rel(f.bending[0], square_bending(FREE[0])));
        eprintln!("{kind:?}: free-free bending 1 error {:.2} % → {:.2} %", 100.0 * ec, 100.0 * ef);
        assert!(ec > 0.0 && ef > 0.0 && ef < 0.6 * ec, "{kind:?}: {ec} → {ef}");
        let ax = std::f64::consts::PI * rod_speed() / L;
        let ea = rel(c.axial[0], ax);
        assert!(ea.abs() < 0.01, "{kind:?}: axial error {:.3} %", 100.0 * ea);
    }
}

/// Hex20 round bar (O-grid, 12 quads per section): bending within 1.5 % (circle κ =
/// 6(1+ν)/(7+6ν), I = πR⁴/4; the curved boundary is quadratic), axial within 0.5 %, and
/// torsion — exact for a circular section in beam theory — within 1 %.
#[test]
fn round_bar_bending_axial_torsion() {
    let r = 0.01;
    let mesh = build_mesh(
        &MeshSource::RoundBar {
            length: L,
            radius: r,
            axial_divisions: 8,
            section_divisions: 1,
            element: ElementKind::Hex20,
            refine: None,
        },
        std::path::Path::new("."),
    )
    .expect("valid bar");
    let md = modes(&mesh, false, 20);
    assert_eq!(md.rigid, 6);
    let m = steel();
    let nu = m.poisson_ratio;
    let area = std::f64::consts::PI * r * r;
    let inertia = std::f64::consts::PI * r.powi(4) / 4.0;
    let kappa = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu);
    let eb = rel(md.bending[0], bending(FREE[0], area, inertia, kappa));
    let ea = rel(md.axial[0], std::f64::consts::PI * rod_speed() / L);
    let g = m.youngs_modulus / (2.0 * (1.0 + nu));
    let et = rel(md.torsion[0], std::f64::consts::PI * (g / m.density).sqrt() / L);
    eprintln!("round bar errors (%): bending {:.3} axial {:.3} torsion {:.3}", 100.0 * eb, 100.0 * ea, 100.0 * et);
    assert!(eb.abs() < 0.015 && ea.abs() < 0.005 && et.abs() < 0.01, "bending {eb} axial {ea} torsion {et}");
}
