//! Reference elements: node natural coordinates, edges and faces in Gmsh order, the shape
//! functions of the solid (Hex8, Hex20, Tet4, Tet10) and face (Quad4, Quad8, Tri3, Tri6)
//! elements, and the VTK cell codes and node permutations.
//!
//! Natural coordinates: hexahedra on [−1, 1]³, tetrahedra on the unit simplex
//! (0,0,0), (1,0,0), (0,1,0), (0,0,1); quadrilaterals on [−1, 1]², triangles on the unit
//! triangle. Quadratic elements number their mid-edge nodes after the corners, one per edge
//! of [`edges`], in that order (Gmsh's convention).

use super::{ElementKind, FaceKind};
use std::sync::OnceLock;

/// Number of nodes of a solid element.
pub const fn node_count(kind: ElementKind) -> usize {
    match kind {
        ElementKind::Hex8 => 8,
        ElementKind::Hex20 => 20,
        ElementKind::Tet4 => 4,
        ElementKind::Tet10 => 10,
    }
}

/// Number of corner (vertex) nodes of a solid element.
pub const fn corner_count(kind: ElementKind) -> usize {
    match kind {
        ElementKind::Hex8 | ElementKind::Hex20 => 8,
        ElementKind::Tet4 | ElementKind::Tet10 => 4,
    }
}

/// Number of nodes of a face element.
pub const fn face_node_count(kind: FaceKind) -> usize {
    match kind {
        FaceKind::Tri3 => 3,
        FaceKind::Tri6 => 6,
        FaceKind::Quad4 => 4,
        FaceKind::Quad8 => 8,
    }
}

/// Number of corner nodes of a face element.
pub const fn face_corner_count(kind: FaceKind) -> usize {
    match kind {
        FaceKind::Tri3 | FaceKind::Tri6 => 3,
        FaceKind::Quad4 | FaceKind::Quad8 => 4,
    }
}

const HEX_CORNERS: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];
const TET_CORNERS: [[f64; 3]; 4] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// Hexahedron edges (corner pairs); Hex20 node 8 + k sits on edge k (Gmsh order).
const HEX_EDGES: [[usize; 2]; 12] =
    [[0, 1], [0, 3], [0, 4], [1, 2], [1, 5], [2, 3], [2, 6], [3, 7], [4, 5], [4, 7], [5, 6], [6, 7]];
/// Tetrahedron edges; Tet10 node 4 + k sits on edge k (Gmsh order).
const TET_EDGES: [[usize; 2]; 6] = [[0, 1], [1, 2], [2, 0], [3, 0], [3, 2], [3, 1]];

/// Hexahedron faces by corners, ordered so the right-hand rule gives the outward normal.
const HEX_FACES: [[usize; 4]; 6] = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [3, 7, 6, 2], [0, 4, 7, 3], [1, 2, 6, 5]];
/// Tetrahedron faces by corners, outward by the right-hand rule.
const TET_FACES: [[usize; 3]; 4] = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];

/// Corner pairs of the element's edges (the mid-edge nodes of quadratic kinds follow them).
pub fn edges(kind: ElementKind) -> &'static [[usize; 2]] {
    match kind {
        ElementKind::Hex8 | ElementKind::Hex20 => &HEX_EDGES,
        ElementKind::Tet4 | ElementKind::Tet10 => &TET_EDGES,
    }
}

/// Natural coordinates of the element's nodes.
pub fn natural_nodes(kind: ElementKind) -> &'static [[f64; 3]] {
    static HEX20: OnceLock<Vec<[f64; 3]>> = OnceLock::new();
    static TET10: OnceLock<Vec<[f64; 3]>> = OnceLock::new();
    let with_midpoints = |corners: &[[f64; 3]], edges: &[[usize; 2]]| {
        let mut v = corners.to_vec();
        for &[a, b] in edges {
            v.push(std::array::from_fn(|i| 0.5 * (corners[a][i] + corners[b][i])));
        }
        v
    };
    match kind {
        ElementKind::Hex8 => &HEX_CORNERS,
        ElementKind::Tet4 => &TET_CORNERS,
        ElementKind::Hex20 => HEX20.get_or_init(|| with_midpoints(&HEX_CORNERS, &HEX_EDGES)),
        ElementKind::Tet10 => TET10.get_or_init(|| with_midpoints(&TET_CORNERS, &TET_EDGES)),
    }
}

/// A face of a reference solid element: its kind and local node indices in face (Gmsh)
/// order, outward by the right-hand rule.
#[derive(Clone, Debug)]
pub struct LocalFace {
    pub kind: FaceKind,
    pub nodes: Vec<usize>,
}

/// The faces of a solid element kind.
pub fn faces(kind: ElementKind) -> &'static [LocalFace] {
    static TABLES: OnceLock<[Vec<LocalFace>; 4]> = OnceLock::new();
    let tables = TABLES.get_or_init(|| {
        // Quadratic faces: corners, then the mid-edge node of each consecutive corner pair
        // (Gmsh's Quad8/Tri6 order).
        let build = |corner_faces: Vec<Vec<usize>>, quadratic: bool, elem: ElementKind| {
            corner_faces
                .into_iter()
                .map(|c| {
                    let n = c.len();
                    let kind = match (n, quadratic) {
                        (3, false) => FaceKind::Tri3,
                        (3, true) => FaceKind::Tri6,
                        (4, false) => FaceKind::Quad4,
                        _ => FaceKind::Quad8,
                    };
                    let mut nodes = c.clone();
                    if quadratic {
                        let nc = corner_count(elem);
                        for k in 0..n {
                            let (a, b) = (c[k], c[(k + 1) % n]);
                            let e = edges(elem)
                                .iter()
                                .position(|&[p, q]| (p == a && q == b) || (p == b && q == a))
                                .expect("every face side is an element edge");
                            nodes.push(nc + e);
                        }
                    }
                    LocalFace { kind, nodes }
                })
                .collect::<Vec<_>>()
        };
        let hex: Vec<Vec<usize>> = HEX_FACES.iter().map(|f| f.to_vec()).collect();
        let tet: Vec<Vec<usize>> = TET_FACES.iter().map(|f| f.to_vec()).collect();
        [
            build(hex.clone(), false, ElementKind::Hex8),
            build(hex, true, ElementKind::Hex20),
            build(tet.clone(), false, ElementKind::Tet4),
            build(tet, true, ElementKind::Tet10),
        ]
    });
    match kind {
        ElementKind::Hex8 => &tables[0],
        ElementKind::Hex20 => &tables[1],
        ElementKind::Tet4 => &tables[2],
        ElementKind::Tet10 => &tables[3],
    }
}

/// Solid shape functions `n[a]` and their natural derivatives `dn[a] = ∂N_a/∂ξ` at `xi`.
/// `n` and `dn` must hold at least [`node_count`] entries.
pub fn eval(kind: ElementKind, xi: [f64; 3], n: &mut [f64], dn: &mut [[f64; 3]]) {
    match kind {
        ElementKind::Hex8 => {
            for (a, c) in HEX_CORNERS.iter().enumerate() {
                let f: [f64; 3] = std::array::from_fn(|i| 1.0 + xi[i] * c[i]);
                n[a] = 0.125 * f[0] * f[1] * f[2];
                dn[a] = [0.125 * c[0] * f[1] * f[2], 0.125 * f[0] * c[1] * f[2], 0.125 * f[0] * f[1] * c[2]];
            }
        }
        ElementKind::Hex20 => {
            for (a, c) in natural_nodes(kind).iter().enumerate() {
                if a < 8 {
                    let f: [f64; 3] = std::array::from_fn(|i| 1.0 + xi[i] * c[i]);
                    let s = xi[0] * c[0] + xi[1] * c[1] + xi[2] * c[2];
                    n[a] = 0.125 * f[0] * f[1] * f[2] * (s - 2.0);
                    // ∂/∂ξ_i [(1+ξ_i c_i)(s−2)] = c_i (s − 1 + ξ_i c_i)
                    dn[a] = [
                        0.125 * c[0] * f[1] * f[2] * (s - 1.0 + xi[0] * c[0]),
                        0.125 * f[0] * c[1] * f[2] * (s - 1.0 + xi[1] * c[1]),
                        0.125 * f[0] * f[1] * c[2] * (s - 1.0 + xi[2] * c[2]),
                    ];
                } else {
                    // Mid-edge node: one natural coordinate is 0 (the edge direction).
                    let d = (0..3).find(|&i| c[i] == 0.0).unwrap_or(0);
                    let mut g = [0.0; 3];
                    let mut dg = [0.0; 3];
                    for i in 0..3 {
                        if i == d {
                            g[i] = 1.0 - xi[i] * xi[i];
                            dg[i] = -2.0 * xi[i];
                        } else {
                            g[i] = 1.0 + xi[i] * c[i];
                            dg[i] = c[i];
                        }
                    }
                    n[a] = 0.25 * g[0] * g[1] * g[2];
                    dn[a] = [0.25 * dg[0] * g[1] * g[2], 0.25 * g[0] * dg[1] * g[2], 0.25 * g[0] * g[1] * dg[2]];
                }
            }
        }
        ElementKind::Tet4 => {
            let (l, dl) = barycentric3(xi);
            n[..4].copy_from_slice(&l);
            dn[..4].copy_from_slice(&dl);
        }
        ElementKind::Tet10 => {
            let (l, dl) = barycentric3(xi);
            for a in 0..4 {
                n[a] = l[a] * (2.0 * l[a] - 1.0);
                dn[a] = std::array::from_fn(|i| (4.0 * l[a] - 1.0) * dl[a][i]);
            }
            for (k, &[i, j]) in TET_EDGES.iter().enumerate() {
                n[4 + k] = 4.0 * l[i] * l[j];
                dn[4 + k] = std::array::from_fn(|d| 4.0 * (l[j] * dl[i][d] + l[i] * dl[j][d]));
            }
        }
    }
}

fn barycentric3(xi: [f64; 3]) -> ([f64; 4], [[f64; 3]; 4]) {
    (
        [1.0 - xi[0] - xi[1] - xi[2], xi[0], xi[1], xi[2]],
        [[-1.0, -1.0, -1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    )
}

const QUAD_CORNERS: [[f64; 2]; 4] = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
const QUAD8_NODES: [[f64; 2]; 8] =
    [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0], [0.0, -1.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]];
/// Triangle sides; Tri6 node 3 + k sits on side k.
const TRI_SIDES: [[usize; 2]; 3] = [[0, 1], [1, 2], [2, 0]];

/// Face shape functions and their natural derivatives at `xi`.
pub fn face_eval(kind: FaceKind, xi: [f64; 2], n: &mut [f64], dn: &mut [[f64; 2]]) {
    match kind {
        FaceKind::Quad4 => {
            for (a, c) in QUAD_CORNERS.iter().enumerate() {
                let (f, g) = (1.0 + xi[0] * c[0], 1.0 + xi[1] * c[1]);
                n[a] = 0.25 * f * g;
                dn[a] = [0.25 * c[0] * g, 0.25 * f * c[1]];
            }
        }
        FaceKind::Quad8 => {
            for (a, c) in QUAD8_NODES.iter().enumerate() {
                if a < 4 {
                    let (f, g) = (1.0 + xi[0] * c[0], 1.0 + xi[1] * c[1]);
                    let s = xi[0] * c[0] + xi[1] * c[1];
                    n[a] = 0.25 * f * g * (s - 1.0);
                    dn[a] = [0.25 * c[0] * g * (s + xi[0] * c[0]), 0.25 * f * c[1] * (s + xi[1] * c[1])];
                } else if c[0] == 0.0 {
                    let g = 1.0 + xi[1] * c[1];
                    n[a] = 0.5 * (1.0 - xi[0] * xi[0]) * g;
                    dn[a] = [-xi[0] * g, 0.5 * (1.0 - xi[0] * xi[0]) * c[1]];
                } else {
                    let f = 1.0 + xi[0] * c[0];
                    n[a] = 0.5 * f * (1.0 - xi[1] * xi[1]);
                    dn[a] = [0.5 * c[0] * (1.0 - xi[1] * xi[1]), -xi[1] * f];
                }
            }
        }
        FaceKind::Tri3 => {
            n[..3].copy_from_slice(&[1.0 - xi[0] - xi[1], xi[0], xi[1]]);
            dn[..3].copy_from_slice(&[[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]]);
        }
        FaceKind::Tri6 => {
            let l = [1.0 - xi[0] - xi[1], xi[0], xi[1]];
            let dl = [[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]];
            for a in 0..3 {
                n[a] = l[a] * (2.0 * l[a] - 1.0);
                dn[a] = std::array::from_fn(|i| (4.0 * l[a] - 1.0) * dl[a][i]);
            }
            for (k, &[i, j]) in TRI_SIDES.iter().enumerate() {
                n[3 + k] = 4.0 * l[i] * l[j];
                dn[3 + k] = std::array::from_fn(|d| 4.0 * (l[j] * dl[i][d] + l[i] * dl[j][d]));
            }
        }
    }
}

/// The VTK cell type code of a solid element kind and the permutation from this project's
/// (Gmsh) node order to VTK's: VTK node `i` is this project's node `perm[i]`.
pub fn vtk_cell(kind: ElementKind) -> (u8, &'static [usize]) {
    const HEX8: [usize; 8] = [0, 1, 2, 3, 4, 5, 6, 7];
    // VTK_QUADRATIC_HEXAHEDRON: edges 01 12 23 30, 45 56 67 74, 04 15 26 37.
    const HEX20: [usize; 20] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 11, 13, 9, 16, 18, 19, 17, 10, 12, 14, 15];
    const TET4: [usize; 4] = [0, 1, 2, 3];
    // VTK_QUADRATIC_TETRA: edges 01 12 20 03 13 23 (Gmsh: 01 12 20 30 32 31).
    const TET10: [usize; 10] = [0, 1, 2, 3, 4, 5, 6, 7, 9, 8];
    match kind {
        ElementKind::Hex8 => (12, &HEX8),
        ElementKind::Hex20 => (25, &HEX20),
        ElementKind::Tet4 => (10, &TET4),
        ElementKind::Tet10 => (24, &TET10),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const KINDS: [ElementKind; 4] = [ElementKind::Hex8, ElementKind::Hex20, ElementKind::Tet4, ElementKind::Tet10];
    const FACE_KINDS: [FaceKind; 4] = [FaceKind::Tri3, FaceKind::Tri6, FaceKind::Quad4, FaceKind::Quad8];

    fn face_natural(kind: FaceKind) -> Vec<[f64; 2]> {
        match kind {
            FaceKind::Quad4 => QUAD_CORNERS.to_vec(),
            FaceKind::Quad8 => QUAD8_NODES.to_vec(),
            FaceKind::Tri3 => vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
            FaceKind::Tri6 => vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.5, 0.0], [0.5, 0.5], [0.0, 0.5]],
        }
    }

    /// Kronecker property N_a(ξ_b) = δ_ab, partition of unity, and derivatives against
    /// central differences (h = 1e-6: truncation ~1e-12, round-off ~1e-10; tolerance 1e-8).
    #[test]
    fn solid_shape_functions() {
        for kind in KINDS {
            let nn = node_count(kind);
            let mut n = vec![0.0; nn];
            let mut dn = vec![[0.0; 3]; nn];
            for (b, xb) in natural_nodes(kind).iter().enumerate() {
                eval(kind, *xb, &mut n, &mut dn);
                for a in 0..nn {
                    let want = if a == b { 1.0 } else { 0.0 };
                    assert!((n[a] - want).abs() < 1e-14, "{kind:?} N_{a}(node {b}) = {}", n[a]);
                }
            }
            let x = [0.21, 0.17, 0.33];
            eval(kind, x, &mut n, &mut dn);
            assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            let h = 1e-6;
            for d in 0..3 {
                let (mut np, mut nm) = (vec![0.0; nn], vec![0.0; nn]);
                let mut scratch = vec![[0.0; 3]; nn];
                let mut xp = x;
                xp[d] += h;
                eval(kind, xp, &mut np, &mut scratch);
                let mut xm = x;
                xm[d] -= h;
                eval(kind, xm, &mut nm, &mut scratch);
                for a in 0..nn {
                    let fd = (np[a] - nm[a]) / (2.0 * h);
                    assert!((fd - dn[a][d]).abs() < 1e-8, "{kind:?} dN_{a}/dξ{d}: {fd} vs {}", dn[a][d]);
                }
            }
        }
    }

    /// Same checks for the face shape functions (same tolerances).
    #[test]
    fn face_shape_functions() {
        for kind in FACE_KINDS {
            let nn = face_node_count(kind);
            let mut n = vec![0.0; nn];
            let mut dn = vec![[0.0; 2]; nn];
            for (b, xb) in face_natural(kind).iter().enumerate() {
                face_eval(kind, *xb, &mut n, &mut dn);
                for a in 0..nn {
                    let want = if a == b { 1.0 } else { 0.0 };
                    assert!((n[a] - want).abs() < 1e-14, "{kind:?} N_{a}(node {b}) = {}", n[a]);
                }
            }
            let x = [0.23, 0.31];
            face_eval(kind, x, &mut n, &mut dn);
            assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            let h = 1e-6;
            for d in 0..2 {
                let (mut np, mut nm) = (vec![0.0; nn], vec![0.0; nn]);
                let mut scratch = vec![[0.0; 2]; nn];
                let mut xp = x;
                xp[d] += h;
                face_eval(kind, xp, &mut np, &mut scratch);
                let mut xm = x;
                xm[d] -= h;
                face_eval(kind, xm, &mut nm, &mut scratch);
                for a in 0..nn {
                    let fd = (np[a] - nm[a]) / (2.0 * h);
                    assert!((fd - dn[a][d]).abs() < 1e-8, "{kind:?} dN_{a}/dξ{d}: {fd} vs {}", dn[a][d]);
                }
            }
        }
    }

    /// Each local face's nodes, in the solid's natural coordinates, are the face's nodes in
    /// face order: the face's own shape functions interpolate them, and the right-hand-rule
    /// normal points away from the element centre.
    #[test]
    fn faces_are_outward_and_in_face_order() {
        for kind in KINDS {
            let xn = natural_nodes(kind);
            let centre: [f64; 3] = std::array::from_fn(|i| xn.iter().map(|p| p[i]).sum::<f64>() / xn.len() as f64);
            for f in faces(kind) {
                assert_eq!(f.nodes.len(), face_node_count(f.kind));
                let nat = face_natural(f.kind);
                // The face map x(ξ) = Σ N_a x_a must reproduce face node b at its own ξ_b.
                let mut n = vec![0.0; f.nodes.len()];
                let mut dn = vec![[0.0; 2]; f.nodes.len()];
                for (b, xb) in nat.iter().enumerate() {
                    face_eval(f.kind, *xb, &mut n, &mut dn);
                    let x: Vec<f64> =
                        (0..3).map(|i| f.nodes.iter().zip(&n).map(|(&a, na)| na * xn[a][i]).sum()).collect();
                    for i in 0..3 {
                        assert!((x[i] - xn[f.nodes[b]][i]).abs() < 1e-14);
                    }
                }
                let c = |k: usize| xn[f.nodes[k]];
                let (p0, p1, p2) = (c(0), c(1), c(2));
                let u: [f64; 3] = std::array::from_fn(|i| p1[i] - p0[i]);
                let v: [f64; 3] = std::array::from_fn(|i| p2[i] - p0[i]);
                let nrm = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
                let out: f64 = (0..3).map(|i| nrm[i] * (p0[i] - centre[i])).sum();
                assert!(out > 0.0, "{kind:?} face {:?} points inward", f.nodes);
            }
        }
    }

    /// The VTK permutations are permutations, and for Hex20 and Tet10 the VTK mid-edge
    /// node i lies on the edge VTK's documentation assigns to it.
    #[test]
    fn vtk_permutations() {
        let vtk_edges_hex: [[usize; 2]; 12] =
            [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4], [0, 4], [1, 5], [2, 6], [3, 7]];
        let vtk_edges_tet: [[usize; 2]; 6] = [[0, 1], [1, 2], [2, 0], [0, 3], [1, 3], [2, 3]];
        for kind in KINDS {
            let (_, perm) = vtk_cell(kind);
            let mut sorted = perm.to_vec();
            sorted.sort();
            assert_eq!(sorted, (0..node_count(kind)).collect::<Vec<_>>());
            let ve: &[[usize; 2]] = match kind {
                ElementKind::Hex20 => &vtk_edges_hex,
                ElementKind::Tet10 => &vtk_edges_tet,
                _ => &[],
            };
            let xn = natural_nodes(kind);
            let nc = corner_count(kind);
            for (k, &[a, b]) in ve.iter().enumerate() {
                let m = xn[perm[nc + k]];
                for i in 0..3 {
                    assert_eq!(m[i], 0.5 * (xn[perm[a]][i] + xn[perm[b]][i]));
                }
            }
        }
    }
}
