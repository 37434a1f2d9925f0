//! Points inside a mesh: the element that contains a point and the shape-function weights
//! that interpolate nodal values there (for probes at arbitrary body points).
//!
//! The cells are given as VTK cells (the code and the VTK node order the reduced body's
//! field rows store); each is mapped back to its solid element and the isoparametric map
//! x(ξ) = Σ N_a(ξ) x_a is inverted by Newton's method.

use super::ElementKind;
use super::shape::{self, natural_nodes, node_count, vtk_cell};

/// The element kind of a VTK cell code (those [`vtk_cell`] writes).
pub fn kind_of_vtk(code: u8) -> Option<ElementKind> {
    [ElementKind::Hex8, ElementKind::Hex20, ElementKind::Tet4, ElementKind::Tet10]
        .into_iter()
        .find(|k| vtk_cell(*k).0 == code)
}

/// The smallest axis-aligned box (min corner, max corner) that holds `points`.
pub fn bounding_box<'a>(points: impl IntoIterator<Item = &'a [f64; 3]>) -> ([f64; 3], [f64; 3]) {
    points.into_iter().fold(([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]), |(lo, hi), p| {
        (std::array::from_fn(|i| lo[i].min(p[i])), std::array::from_fn(|i| hi[i].max(p[i])))
    })
}

/// How far outside its reference domain a natural coordinate may lie and still count as
/// inside (points on a face shared by two elements are found in either).
const INSIDE_TOL: f64 = 1e-8;

fn inside(kind: ElementKind, xi: [f64; 3]) -> bool {
    match kind {
        ElementKind::Hex8 | ElementKind::Hex20 => xi.iter().all(|x| x.abs() <= 1.0 + INSIDE_TOL),
        ElementKind::Tet4 | ElementKind::Tet10 => {
            xi.iter().all(|x| *x >= -INSIDE_TOL) && xi.iter().sum::<f64>() <= 1.0 + INSIDE_TOL
        }
    }
}

/// The natural coordinates of `x` in the element with node positions `xs` (native order),
/// if Newton's method converges to a point inside it.
fn natural_coordinates(kind: ElementKind, xs: &[[f64; 3]], x: [f64; 3]) -> Option<[f64; 3]> {
    let nn = node_count(kind);
    let nat = natural_nodes(kind);
    // Start at the reference centroid.
    let mut xi: [f64; 3] = std::array::from_fn(|i| nat.iter().take(nn).map(|p| p[i]).sum::<f64>() / nn as f64);
    let (mut n, mut dn) = (vec![0.0; nn], vec![[0.0; 3]; nn]);
    let size = xs.iter().flat_map(|p| p.iter()).fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
    for _ in 0..30 {
        shape::eval(kind, xi, &mut n, &mut dn);
        let mut r = [0.0; 3];
        let mut j = nalgebra::Matrix3::zeros();
        for a in 0..nn {
            for i in 0..3 {
                r[i] += n[a] * xs[a][i];
                for k in 0..3 {
                    j[(i, k)] += xs[a][i] * dn[a][k];
                }
            }
        }
        let res = nalgebra::Vector3::new(x[0] - r[0], x[1] - r[1], x[2] - r[2]);
        if res.amax() <= 1e-13 * size {
            return inside(kind, xi).then_some(xi);
        }
        let d = j.lu().solve(&res)?;
        for i in 0..3 {
            // Keep the iterate near the element: a point far outside is not in it anyway.
            xi[i] = (xi[i] + d[i]).clamp(-3.0, 3.0);
        }
    }
    None
}

/// Interpolation weights `(node, N_a)` of the point `x` in the first of `cells` that
/// contains it (VTK code and VTK-ordered node indices into `nodes`); `None` when no cell
/// contains it. The weights sum to one, so nodal values `v` interpolate as Σ N_a v_a.
pub fn interpolation_weights(nodes: &[[f64; 3]], cells: &[(u8, Vec<usize>)], x: [f64; 3]) -> Option<Vec<(usize, f64)>> {
    for (code, vtk_nodes) in cells {
        let Some(kind) = kind_of_vtk(*code) else { continue };
        let (_, perm) = vtk_cell(kind);
        if vtk_nodes.len() != perm.len() || vtk_nodes.iter().any(|&a| a >= nodes.len()) {
            continue;
        }
        // VTK position i holds native node perm[i].
        let mut native = vec![0usize; perm.len()];
        for (i, &p) in perm.iter().enumerate() {
            native[p] = vtk_nodes[i];
        }
        let xs: Vec<[f64; 3]> = native.iter().map(|&a| nodes[a]).collect();
        // Bounding box first (slightly enlarged): most cells are rejected here.
        let (lo, hi) = bounding_box(&xs);
        let pad: f64 = (0..3).map(|i| hi[i] - lo[i]).fold(0.0, f64::max) * 1e-6;
        if (0..3).any(|i| x[i] < lo[i] - pad || x[i] > hi[i] + pad) {
            continue;
        }
        if let Some(xi) = natural_coordinates(kind, &xs, x) {
            let nn = node_count(kind);
            let (mut n, mut dn) = (vec![0.0; nn], vec![[0.0; 3]; nn]);
            shape::eval(kind, xi, &mut n, &mut dn);
            return Some(native.into_iter().zip(n).collect());
        }
    }
    None
}
