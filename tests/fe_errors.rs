//! Every bad input to the FE stage gives an error that names the problem: inverted,
//! degenerate, wrongly sized or out-of-range elements, bad materials, unknown face sets,
//! empty selections, bad generator parameters.

use thermoflex::fe::{Element, FeError, Mesh, assemble, build_mesh, select_faces};
use thermoflex::scene::{BoxRegion, ElementKind, FaceSelection, Material, MeshSource};

fn cube(kind: ElementKind) -> Mesh {
    build_mesh(
        &MeshSource::BoxBar { length: 1.0, width: 1.0, height: 1.0, divisions: [1, 1, 1], element: kind, refine: None },
        std::path::Path::new("."),
    )
    .expect("valid cube")
}

fn element_error(r: Result<thermoflex::fe::FeModel, FeError>) -> (usize, String) {
    match r {
        Err(FeError::Element { element, message, .. }) => (element, message),
        Err(e) => panic!("expected an element error, got {e}"),
        Ok(_) => panic!("expected an element error, got a model"),
    }
}

fn mesh_message(r: Result<impl std::fmt::Debug, FeError>) -> String {
    match r {
        Err(e) => e.to_string(),
        Ok(v) => panic!("expected an error, got {v:?}"),
    }
}

#[test]
fn inverted_element_is_named_with_its_nodes() {
    for kind in [ElementKind::Hex8, ElementKind::Hex20, ElementKind::Tet4, ElementKind::Tet10] {
        let mut mesh = cube(kind);
        // Mirror the whole mesh: every element turns inside out.
        for p in &mut mesh.nodes {
            p[0] = -p[0];
        }
        let (e, msg) = element_error(assemble(&mesh, &Material::steel()));
        assert_eq!(e, 0, "{kind:?}");
        assert!(msg.contains("inverted") && msg.contains(&format!("{:?}", mesh.elements[0].nodes)), "{kind:?}: {msg}");
    }
    // A Hex20 whose mid-edge node is pushed past the far corner inverts between nodes.
    let mut mesh = cube(ElementKind::Hex20);
    let mid = mesh.elements[0].nodes[8]; // on edge 0–1 (along x)
    mesh.nodes[mid][0] = 1.4;
    let (_, msg) = element_error(assemble(&mesh, &Material::steel()));
    assert!(msg.contains("inverted"), "{msg}");
}

#[test]
fn degenerate_elements_are_refused() {
    // Collapse the cube's top face onto its bottom: zero volume.
    let mut mesh = cube(ElementKind::Hex8);
    for p in &mut mesh.nodes {
        p[2] = -0.5;
    }
    let (e, msg) = element_error(assemble(&mesh, &Material::steel()));
    assert_eq!(e, 0);
    assert!(msg.contains("degenerate"), "{msg}");
    // A repeated node.
    let mut mesh = cube(ElementKind::Tet4);
    let n0 = mesh.elements[2].nodes[0];
    mesh.elements[2].nodes[1] = n0;
    let (e, msg) = element_error(assemble(&mesh, &Material::steel()));
    assert_eq!(e, 2);
    assert!(msg.contains("degenerate") && msg.contains("appears twice"), "{msg}");
}

#[test]
fn wrong_node_count_and_out_of_range_nodes() {
    let mut mesh = cube(ElementKind::Hex8);
    mesh.elements.push(Element { kind: ElementKind::Tet10, nodes: vec![0, 1, 2, 3] });
    let (e, msg) = element_error(assemble(&mesh, &Material::steel()));
    assert_eq!(e, 1);
    assert!(msg.contains("needs 10 nodes, has 4"), "{msg}");
    let mut mesh = cube(ElementKind::Hex8);
    mesh.elements[0].nodes[3] = 99;
    let (e, msg) = element_error(assemble(&mesh, &Material::steel()));
    assert_eq!(e, 0);
    assert!(msg.contains("node index 99 out of range") && msg.contains("8 nodes"), "{msg}");
}

#[test]
fn bad_materials_name_the_value() {
    let mesh = cube(ElementKind::Hex8);
    type Case = (fn(&mut Material), &'static str);
    let cases: [Case; 7] = [
        (|m| m.youngs_modulus = 0.0, "Young's modulus E = 0"),
        (|m| m.poisson_ratio = 0.5, "Poisson's ratio ν = 0.5"),
        (|m| m.poisson_ratio = -1.0, "Poisson's ratio ν = -1"),
        (|m| m.density = -1.0, "density ρ = -1"),
        (|m| m.conductivity = 0.0, "thermal conductivity k = 0"),
        (|m| m.specific_heat = f64::NAN, "specific heat c = NaN"),
        (|m| m.expansion = f64::INFINITY, "expansion coefficient α = inf"),
    ];
    for (spoil, want) in cases {
        let mut m = Material::steel();
        spoil(&mut m);
        let msg = mesh_message(assemble(&mesh, &m).map(|_| ()));
        assert!(msg.contains(want), "expected \"{want}\" in \"{msg}\"");
    }
}

#[test]
fn face_selection_errors() {
    let mesh = cube(ElementKind::Hex8);
    let msg = mesh_message(select_faces(&mesh, &FaceSelection { set: "pin".into(), within: None }));
    assert!(msg.contains("unknown face set \"pin\"") && msg.contains("end0, end1, lateral"), "{msg}");
    let far = BoxRegion { min: [5.0, 5.0, 5.0], max: [6.0, 6.0, 6.0] };
    let msg = mesh_message(select_faces(&mesh, &FaceSelection { set: "lateral".into(), within: Some(far) }));
    assert!(msg.contains("\"lateral\"") && msg.contains("selects none of its 4 faces"), "{msg}");
    let mut empty = mesh.clone();
    empty.face_sets.insert("hole".into(), vec![]);
    let msg = mesh_message(select_faces(&empty, &FaceSelection { set: "hole".into(), within: None }));
    assert!(msg.contains("face set \"hole\" is empty"), "{msg}");
}

#[test]
fn bad_generator_parameters() {
    let msg = mesh_message(build_mesh(
        &MeshSource::BoxBar {
            length: -1.0,
            width: 1.0,
            height: 1.0,
            divisions: [1, 1, 1],
            element: ElementKind::Hex8,
            refine: None,
        },
        std::path::Path::new("."),
    ));
    assert!(msg.contains("box bar length = -1"), "{msg}");
    let msg = mesh_message(build_mesh(
        &MeshSource::BoxBar {
            length: 1.0,
            width: 1.0,
            height: 1.0,
            divisions: [1, 0, 1],
            element: ElementKind::Hex8,
            refine: None,
        },
        std::path::Path::new("."),
    ));
    assert!(msg.contains("divisions along y"), "{msg}");
    let msg = mesh_message(build_mesh(
        &MeshSource::RoundBar {
            length: 1.0,
            radius: 0.0,
            axial_divisions: 3,
            section_divisions: 1,
            element: ElementKind::Hex8,
            refine: None,
        },
        std::path::Path::new("."),
    ));
    assert!(msg.contains("round bar radius = 0"), "{msg}");
    let msg = mesh_message(build_mesh(
        &MeshSource::Gmsh { path: "no/such.msh".into() },
        std::path::Path::new("/nonexistent"),
    ));
    assert!(msg.contains("/nonexistent/no/such.msh"), "{msg}");
}
