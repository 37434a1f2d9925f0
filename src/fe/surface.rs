//! Surface terms on boundary faces: convection matrix H = ∫ h N Nᵀ dA and its load per unit
//! ambient temperature rise ∫ h N dA, the heat-flux load per unit flux ∫ N dA, and areas.
//!
//! Faces come from [`super::select_faces`] or a mesh's face sets, whose node indices
//! [`super::build_mesh`] has checked.

use super::quadrature::face_rule;
use super::shape::{face_eval, face_node_count};
use super::{Face, Mesh, Sparse};

/// Calls `f(face, N, dA)` at every quadrature point of every face.
fn for_each_point(mesh: &Mesh, faces: &[Face], mut f: impl FnMut(&Face, &[f64], f64)) {
    let mut n = [0.0; 8];
    let mut dn = [[0.0; 2]; 8];
    for face in faces {
        let nn = face_node_count(face.kind);
        for &(xi, w) in face_rule(face.kind) {
            face_eval(face.kind, xi, &mut n, &mut dn);
            let mut t = [[0.0; 3]; 2];
            for (a, &node) in face.nodes.iter().take(nn).enumerate() {
                let x = mesh.nodes[node];
                for d in 0..2 {
                    for i in 0..3 {
                        t[d][i] += dn[a][d] * x[i];
                    }
                }
            }
            let c = [
                t[0][1] * t[1][2] - t[0][2] * t[1][1],
                t[0][2] * t[1][0] - t[0][0] * t[1][2],
                t[0][0] * t[1][1] - t[0][1] * t[1][0],
            ];
            let da = w * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
            f(face, &n[..nn], da);
        }
    }
}

/// Convection on `faces` with film coefficient h: H = ∫ h N Nᵀ dA (N×N) and the load per
/// unit ambient temperature rise ∫ h N dA (length N).
pub fn convection(mesh: &Mesh, faces: &[Face], film_coefficient: f64) -> (Sparse, Vec<f64>) {
    let n = mesh.nodes.len();
    let mut load = vec![0.0; n];
    let mut triplets = Vec::new();
    for_each_point(mesh, faces, |face, shape, da| {
        let h = film_coefficient * da;
        for (a, &na) in face.nodes.iter().zip(shape) {
            load[*a] += h * na;
            for (b, &nb) in face.nodes.iter().zip(shape) {
                triplets.push(faer::sparse::Triplet::new(*a, *b, h * na * nb));
            }
        }
    });
    let h = Sparse::try_new_from_triplets(n, n, &triplets).unwrap_or_else(|_| {
        // Only reachable if a face node is out of range, which build_mesh excludes.
        Sparse::try_new_from_triplets(n, n, &[]).expect("an empty matrix is valid")
    });
    (h, load)
}

/// Heat-flux load per unit flux: ∫ N_a dA over `faces` (length N).
pub fn surface_load(mesh: &Mesh, faces: &[Face]) -> Vec<f64> {
    let mut load = vec![0.0; mesh.nodes.len()];
    for_each_point(mesh, faces, |face, shape, da| {
        for (&a, &na) in face.nodes.iter().zip(shape) {
            load[a] += na * da;
        }
    });
    load
}

/// Total area of `faces`, m².
pub fn face_area(mesh: &Mesh, faces: &[Face]) -> f64 {
    let mut area = 0.0;
    for_each_point(mesh, faces, |_, _, da| area += da);
    area
}
