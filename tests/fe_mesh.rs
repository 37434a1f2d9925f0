//! The bar generators: counts, face sets, outward normals, the round bar's O-grid on the
//! circle, conformity of the tetrahedral split, face selection and connected components.

use thermoflex::fe::shape::face_corner_count;
use thermoflex::fe::{
    Element, Mesh, boundary_faces, build_mesh, element_components, face_area, face_centroid, face_nodes, select_faces,
    vtk_cell,
};
use thermoflex::scene::{BoxRegion, ElementKind, FaceSelection, MeshSource};

const KINDS: [ElementKind; 4] = [ElementKind::Hex8, ElementKind::Hex20, ElementKind::Tet4, ElementKind::Tet10];

fn round(kind: ElementKind, n: usize) -> Mesh {
    build_mesh(
        &MeshSource::RoundBar {
            length: 0.2,
            radius: 0.01,
            axial_divisions: 5,
            section_divisions: n,
            element: kind,
            refine: None,
        },
        std::path::Path::new("."),
    )
    .expect("valid round bar")
}

fn all(set: &str) -> FaceSelection {
    FaceSelection { set: set.into(), within: None }
}

/// The default rod (round bar, Hex20, 30 axial × section 1): 12 quads per section → 360
/// elements; 17 corner + 28 mid-edge nodes per section plane × 31 planes + 17 axial
/// mid-edge nodes × 30 layers = 1905 nodes. The end face has 12 n² faces.
#[test]
fn round_bar_counts() {
    let mesh = build_mesh(
        &MeshSource::RoundBar {
            length: 0.3,
            radius: 0.01,
            axial_divisions: 30,
            section_divisions: 1,
            element: ElementKind::Hex20,
            refine: None,
        },
        std::path::Path::new("."),
    )
    .expect("valid");
    assert_eq!(mesh.elements.len(), 360);
    assert_eq!(mesh.nodes.len(), 1905);
    for n in 1..=3 {
        let m = round(ElementKind::Hex8, n);
        assert_eq!(m.face_sets["end0"].len(), 12 * n * n);
        assert_eq!(m.face_sets["end1"].len(), 12 * n * n);
        assert_eq!(m.face_sets["lateral"].len(), 8 * n * 5);
    }
}

/// Every lateral-face node of the round bar lies on the cylinder (to 1e-15 relative), and
/// the areas converge to the exact ones: quadratic boundaries to ~1e-4 of πR², the
/// polygonal linear ones to ~(π/8n)²/6.
#[test]
fn round_bar_lies_on_the_circle() {
    let r: f64 = 0.01;
    for kind in KINDS {
        for n in [1, 2] {
            let mesh = round(kind, n);
            for a in face_nodes(&mesh.face_sets["lateral"]) {
                let p = mesh.nodes[a];
                let rho = (p[1] * p[1] + p[2] * p[2]).sqrt();
                assert!((rho - r).abs() < 1e-15, "{kind:?}: node {a} at radius {rho}");
            }
            let end = face_area(&mesh, &mesh.face_sets["end0"]);
            let exact = std::f64::consts::PI * r * r;
            let err = (end - exact).abs() / exact;
            let quadratic = matches!(kind, ElementKind::Hex20 | ElementKind::Tet10);
            let tol = if quadratic { 1e-3 / (n * n) as f64 } else { 0.12 / (n * n) as f64 };
            assert!(err < tol, "{kind:?} n={n}: end area error {err:e}");
        }
    }
}

/// Faces: every boundary face is in exactly one of end0/end1/lateral, and the face sets
/// close: Σ ∫ n dA = 0 over the whole boundary (outward normals, right-hand rule), and
/// the end faces point along ∓x. Interior faces match up (conforming tetrahedra): the
/// boundary of a 2×2×2 box is 6·4 squares (two triangles each for tets).
#[test]
fn face_sets_are_outward_and_closed() {
    for kind in KINDS {
        let mesh = build_mesh(
            &MeshSource::BoxBar {
                length: 2.0,
                width: 1.0,
                height: 1.0,
                divisions: [2, 2, 2],
                element: kind,
                refine: None,
            },
            std::path::Path::new("."),
        )
        .expect("valid");
        let per_square = if matches!(kind, ElementKind::Tet4 | ElementKind::Tet10) { 2 } else { 1 };
        let total: usize = mesh.face_sets.values().map(Vec::len).sum();
        assert_eq!(total, 24 * per_square, "{kind:?}: non-conforming split or missing faces");
        assert_eq!(boundary_faces(&mesh).len(), total);
        let mut closure = [0.0; 3];
        for (name, faces) in &mesh.face_sets {
            for f in faces {
                let p = |k: usize| mesh.nodes[f.nodes[k]];
                let nc = face_corner_count(f.kind);
                // Newell's formula: the vector area of the planar polygon of corners.
                let mut va = [0.0; 3];
                for k in 0..nc {
                    let (a, b) = (p(k), p((k + 1) % nc));
                    va[0] += 0.5 * (a[1] * b[2] - a[2] * b[1]);
                    va[1] += 0.5 * (a[2] * b[0] - a[0] * b[2]);
                    va[2] += 0.5 * (a[0] * b[1] - a[1] * b[0]);
                }
                for i in 0..3 {
                    closure[i] += va[i];
                }
                let c = face_centroid(&mesh, f);
                match name.as_str() {
                    "end0" => assert!(va[0] < 0.0 && c[0].abs() < 1e-12),
                    "end1" => assert!(va[0] > 0.0 && (c[0] - 2.0).abs() < 1e-12),
                    _ => assert!(
                        va[1] * c[1] + va[2] * c[2] > 0.0 && va[0].abs() < 1e-14,
                        "{kind:?}: lateral face inward"
                    ),
                }
            }
        }
        assert!(closure.iter().all(|v| v.abs() < 1e-14), "{kind:?}: boundary not closed {closure:?}");
        assert!((face_area(&mesh, &mesh.face_sets["lateral"]) - 8.0).abs() < 1e-13);
    }
}

/// `within` keeps the faces whose centroid is in the box; face_nodes is sorted and unique.
#[test]
fn select_within_a_box() {
    let mesh = round(ElementKind::Hex20, 1);
    // The lateral faces of the first axial layer (x ∈ [0, 0.04]).
    let sel = FaceSelection {
        set: "lateral".into(),
        within: Some(BoxRegion { min: [-1.0, -1.0, -1.0], max: [0.04, 1.0, 1.0] }),
    };
    let faces = select_faces(&mesh, &sel).expect("some faces");
    assert_eq!(faces.len(), 8);
    let nodes = face_nodes(&faces);
    assert!(nodes.windows(2).all(|w| w[0] < w[1]));
    // 8 quad8 faces around a ring: 8 corners × 2 planes + 8 arc mid-nodes × 2 + 8 axial mids.
    assert_eq!(nodes.len(), 40);
    assert_eq!(select_faces(&mesh, &all("end0")).expect("end0").len(), 12);
}

/// Components: one for a bar; a detached copy of an element is a second one.
#[test]
fn connected_components() {
    let mut mesh = round(ElementKind::Tet10, 1);
    assert_eq!(element_components(&mesh), vec![(0..mesh.elements.len()).collect::<Vec<_>>()]);
    let n0 = mesh.nodes.len();
    let el = mesh.elements[0].clone();
    for &a in &el.nodes {
        let mut p = mesh.nodes[a];
        p[0] += 1.0;
        mesh.nodes.push(p);
    }
    mesh.elements.push(Element { kind: el.kind, nodes: (n0..n0 + el.nodes.len()).collect() });
    let comps = element_components(&mesh);
    assert_eq!(comps.len(), 2);
    assert_eq!(comps[1], vec![mesh.elements.len() - 1]);
}

#[test]
fn vtk_codes() {
    assert_eq!(vtk_cell(ElementKind::Hex8).0, 12);
    assert_eq!(vtk_cell(ElementKind::Hex20).0, 25);
    assert_eq!(vtk_cell(ElementKind::Tet4).0, 10);
    assert_eq!(vtk_cell(ElementKind::Tet10).0, 24);
}
