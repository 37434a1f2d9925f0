//! Gmsh 4.1 import: the committed meshes of tests/data (made by tests/data/make_meshes.py
//! with Gmsh 4.15) give the same frequencies as the built-in generator on the same 0.2 ×
//! 0.02 × 0.02 m box bar, carry outward face sets, and broken files give errors with line
//! numbers.

use crate::fe_common;
use fe_common::*;
use thermoflex::fe::{Mesh, assemble, build_mesh, face_area};
use thermoflex::scene::{ElementKind, MeshSource};

fn data() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

fn gmsh(name: &str) -> Mesh {
    build_mesh(&MeshSource::Gmsh { path: name.into() }, &data()).expect("the committed mesh reads")
}

/// Lowest `count` free-free frequencies (rad/s), rigid modes dropped.
fn frequencies(mesh: &Mesh, count: usize) -> Vec<f64> {
    let fe = assemble(mesh, &steel()).expect("valid model");
    let (lam, _) = lowest_modes(&fe.stiffness, &mass3_sparse(&fe.mass), count + 6);
    lam[6..].iter().map(|l| l.sqrt()).collect()
}

fn generated(divisions: [usize; 3]) -> Mesh {
    build_mesh(
        &MeshSource::BoxBar {
            length: 0.2,
            width: 0.02,
            height: 0.02,
            divisions,
            element: ElementKind::Hex20,
            refine: None,
        },
        std::path::Path::new("."),
    )
    .expect("valid bar")
}

/// Face sets: names from $PhysicalNames, areas exact (end 4e-4 m², lateral 0.016 m²), and
/// normals outward: Σ ∫ n dA over the closed boundary vanishes and end1's points along +x.
fn check_faces(mesh: &Mesh) {
    let names: Vec<&String> = mesh.face_sets.keys().collect();
    assert_eq!(names, ["end0", "end1", "lateral"]);
    for (set, area) in [("end0", 4e-4), ("end1", 4e-4), ("lateral", 0.016)] {
        let a = face_area(mesh, &mesh.face_sets[set]);
        assert!((a - area).abs() < 1e-12, "{set}: area {a}");
    }
    let end1 = &mesh.face_sets["end1"][0];
    let p = |k: usize| mesh.nodes[end1.nodes[k]];
    let (u, v) = ([p(1)[1] - p(0)[1], p(1)[2] - p(0)[2]], [p(2)[1] - p(0)[1], p(2)[2] - p(0)[2]]);
    assert!(u[0] * v[1] - u[1] * v[0] > 0.0, "end1 normal must point along +x");
}

/// The transfinite Hex20 file is the generator's 10×1×1 mesh up to node numbering: the
/// first ten frequencies agree to 1e-8 (subspace-iteration convergence), which also proves
/// the Hex20 node order and the outward face order of the import.
#[test]
fn hex20_file_matches_generator() {
    let mesh = gmsh("box_bar_hex20.msh");
    assert_eq!(mesh.elements.len(), 10);
    assert!(mesh.elements.iter().all(|e| e.kind == ElementKind::Hex20));
    check_faces(&mesh);
    let (a, b) = (frequencies(&mesh, 10), frequencies(&generated([10, 1, 1]), 10));
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-8 * y, "{x} vs {y}");
    }
}

/// The unstructured Tet10 file (element size 0.02 m: one to two tetrahedra across) against
/// the generator's Hex20 20×2×2 on the same bar. Bending and axial modes depend on the
/// axial resolution and agree within 1 % (measured 0.6 %); torsion of a square section
/// needs the warping resolved across the section, which one to two tetrahedra do to about
/// +5 % (measured 3.8 %, 4.6 %; the generator's own Hex20 1×1 is +10 %): 6 % for all ten.
#[test]
fn tet10_file_matches_generator_within_discretisation() {
    let mesh = gmsh("box_bar_tet10.msh");
    assert!(mesh.elements.iter().all(|e| e.kind == ElementKind::Tet10));
    check_faces(&mesh);
    let (a, b) = (frequencies(&mesh, 10), frequencies(&generated([20, 2, 2]), 10));
    let diff: Vec<f64> = a.iter().zip(&b).map(|(x, y)| (x - y) / y).collect();
    eprintln!("Tet10 file vs generator, relative differences: {diff:.4?}");
    // Modes 0–3: the two bending pairs.
    assert!(diff[..4].iter().all(|d| d.abs() < 0.01), "{a:?} vs {b:?}");
    assert!(diff.iter().all(|d| d.abs() < 0.06), "{a:?} vs {b:?}");
}

fn read_text(name: &str) -> String {
    std::fs::read_to_string(data().join(name)).expect("readable")
}

fn import_error(text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("thermoflex_gmsh_test_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let name = format!("bad_{:x}.msh", crc32fast::hash(text.as_bytes()));
    std::fs::write(dir.join(&name), text).expect("write");
    let r = build_mesh(&MeshSource::Gmsh { path: name.clone() }, &dir);
    let _ = std::fs::remove_file(dir.join(&name));
    match r {
        Err(e) => e.to_string(),
        Ok(_) => panic!("a broken file was accepted"),
    }
}

/// Line number of the first line equal to `needle` (1-based).
fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.trim() == needle).expect("present") + 1
}

#[test]
fn unknown_element_type_is_reported_with_its_line() {
    let text = read_text("box_bar_hex20.msh");
    // The volume block header "3 1 17 10" → element type 99.
    let bad = text.replacen("\n3 1 17 10\n", "\n3 1 99 10\n", 1);
    let msg = import_error(&bad);
    let line = line_of(&bad, "3 1 99 10");
    assert!(msg.contains(&format!("line {line}: unknown element type 99")), "{msg}");
    // A known but unsupported type (prism) is named.
    let bad = text.replacen("\n3 1 17 10\n", "\n3 1 6 10\n", 1);
    let msg = import_error(&bad);
    assert!(msg.contains(&format!("line {line}")) && msg.contains("6-node prism"), "{msg}");
}

#[test]
fn missing_physical_group_is_reported() {
    let text = read_text("box_bar_hex20.msh");
    // Drop the name of physical surface 3 ("lateral").
    let bad = text.replacen("4\n2 1 \"end0\"", "3\n2 1 \"end0\"", 1).replacen("2 3 \"lateral\"\n", "", 1);
    let msg = import_error(&bad);
    assert!(msg.contains("physical group 3, which $PhysicalNames does not name") && msg.contains("line "), "{msg}");
    // No $PhysicalNames section at all.
    let start = text.find("$PhysicalNames").expect("present");
    let end = text.find("$EndPhysicalNames\n").expect("present") + "$EndPhysicalNames\n".len();
    let bad = format!("{}{}", &text[..start], &text[end..]);
    let msg = import_error(&bad);
    assert!(msg.contains("no $PhysicalNames section"), "{msg}");
}

#[test]
fn truncated_file_is_reported_with_its_line() {
    let text = read_text("box_bar_tet10.msh");
    let lines: Vec<&str> = text.lines().collect();
    let nodes_at = line_of(&text, "$Nodes");
    let cut = lines[..nodes_at + 40].join("\n") + "\n";
    let msg = import_error(&cut);
    assert!(
        msg.contains(&format!(
            "line {}: unexpected end of file inside $Nodes (started at line {nodes_at})",
            nodes_at + 41
        )),
        "{msg}"
    );
    let elems_at = line_of(&text, "$Elements");
    let cut = lines[..elems_at + 5].join("\n") + "\n";
    // Cut inside a block: its count is more than the file's remaining lines.
    let msg = import_error(&cut);
    assert!(msg.contains("$Elements") && msg.contains("truncated"), "{msg}");
    // Garbage where a number belongs.
    let bad = text.replacen("$Nodes\n", "$Nodes\nx y z w\n", 1);
    let msg = import_error(&bad);
    assert!(msg.contains(&format!("line {}: expected numbers in $Nodes", nodes_at + 1)), "{msg}");
    // Not a mesh file / binary / wrong version.
    assert!(import_error("hello\n").contains("line 1"));
    assert!(import_error(&text.replacen("4.1 0 8", "4.1 1 8", 1)).contains("binary"));
    assert!(import_error(&text.replacen("4.1 0 8", "2.2 0 8", 1)).contains("only Gmsh 4.1"));
}

/// Absurd counts and tag numbers are errors naming the line, before anything is allocated
/// for them: a negative or astronomically large element or node count, and an entity whose
/// physical-tag count is larger than its line.
#[test]
fn absurd_counts_are_errors_with_their_line() {
    let text = read_text("box_bar_hex20.msh");
    let cases: [(&str, &str, &str); 5] = [
        ("\n3 1 17 10\n", "\n3 1 17 -1\n", "expected a count >= 0, found -1"),
        ("\n3 1 17 10\n", "\n3 1 17 1000000000000000\n", "only"),
        ("\n27 128 1 128\n", "\n1000000000000000 128 1 128\n", "only"),
        ("\n0 1 0 1\n", "\n0 1 0 1000000000000000\n", "only"),
        ("\n1 0 -0.01 0.01 0 \n", "\n1 0 -0.01 0.01 1e30 \n", "physical tags, but the line has room for 0"),
    ];
    for (from, to, expected) in cases {
        assert!(text.contains(from), "the file has `{}`", from.trim());
        let bad = text.replacen(from, to, 1);
        let msg = import_error(&bad);
        let line = line_of(&bad, to.trim());
        assert!(msg.contains(&format!("line {line}:")) && msg.contains(expected), "`{}`: {msg}", to.trim());
    }
}

#[test]
fn a_nan_coordinate_is_an_error_with_its_line() {
    let text = read_text("box_bar_hex20.msh");
    // The first node's coordinates: the line after the first block's single tag line(s).
    let nodes_at = line_of(&text, "$Nodes");
    let lines: Vec<&str> = text.lines().collect();
    let first_coordinates = (nodes_at + 1..lines.len()).find(|&i| lines[i].split_whitespace().count() == 3).unwrap();
    let mut edited: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    edited[first_coordinates] = "nan 0 0".into();
    let msg = import_error(&(edited.join("\n") + "\n"));
    assert!(msg.contains(&format!("line {}:", first_coordinates + 1)) && msg.contains("not a finite number"), "{msg}");
}

/// A bad element of a Gmsh file is named by its tag and line in the file, not by an
/// internal index.
#[test]
fn a_bad_element_is_named_by_its_file_tag_and_line() {
    let text = read_text("box_bar_hex20.msh");
    let lines: Vec<&str> = text.lines().collect();
    let block = line_of(&text, "3 1 17 10"); // 1-based line of the volume block's header
    let first = block; // 0-based index of the block's first element line
    let mut fields: Vec<String> = lines[first].split_whitespace().map(String::from).collect();
    let tag = fields[0].clone();
    // Swap the two end faces' corners (nodes 1-4 with 5-8): an inside-out hexahedron.
    for k in 1..=4 {
        fields.swap(k, k + 4);
    }
    let mut edited: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    edited[first] = fields.join(" ");
    // The mesh reads; its assembly finds the element inverted.
    let dir = std::env::temp_dir().join(format!("thermoflex_gmsh_inverted_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("inverted.msh"), edited.join("\n") + "\n").unwrap();
    let mesh = build_mesh(&MeshSource::Gmsh { path: "inverted.msh".into() }, &dir).expect("the file parses");
    let msg = match thermoflex::fe::assemble(&mesh, &thermoflex::fe::Material::steel()) {
        Ok(_) => panic!("an inverted element was accepted"),
        Err(e) => e.to_string(),
    };
    let _ = std::fs::remove_dir_all(&dir);
    assert!(msg.contains(&format!("element {tag} (")) && msg.contains(&format!("line {})", first + 1)), "{msg}");
}

/// Entity and physical tags are whole numbers within Gmsh's range: a physical tag of -inf
/// became i64::MIN, whose sign could not be dropped (a panic; found by tests/input_fuzz.rs).
#[test]
fn entity_tags_must_be_whole_numbers() {
    let text = read_text("box_bar_hex20.msh");
    let surface = "\n1 -1e-07 -0.0100001 -0.0100001 1e-07 0.0100001 0.0100001 1 1 4 -1 4 3 -2 \n";
    let cases: [(&str, &str, &str); 3] = [
        (surface, &surface.replace(" 1 1 4 ", " 1 -inf 4 "), "entity 1: physical tag -inf is not a whole number"),
        (
            surface,
            &surface.replace(" 1 1 4 ", " 1 1e30 4 "),
            "entity 1: physical tag 1000000000000000000000000000000 is not a whole number",
        ),
        ("\n1 0 -0.01 0.01 0 \n", "\n1.5 0 -0.01 0.01 0 \n", "entity tag 1.5: expected a whole number"),
    ];
    for (from, to, expected) in cases {
        assert!(text.contains(from), "the file has `{}`", from.trim());
        let bad = text.replacen(from, to, 1);
        let msg = import_error(&bad);
        let line = line_of(&bad, to.trim());
        assert!(msg.contains(&format!("line {line}: {expected}")), "`{}`: {msg}", to.trim());
    }
}
