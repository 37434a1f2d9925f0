//! Export a scene's FE model for another tool (benches/exudyn/compare.py builds the same rod
//! in Exudyn from it):
//!
//!     cargo run --release --example export_fe -- SCENE.toml OUT_DIR
//!
//! Writes to OUT_DIR, all binary little-endian:
//!
//! * `nodes.f64` — N × 3 node coordinates in the body frame the reduction uses (origin at the
//!   first interface's master; the scene's `frame`, whose axes must be the mesh axes, as
//!   for the generated bars along x), row-major, m;
//! * `mass_{rows,cols}.u64`, `mass_vals.f64` — the scalar consistent mass pattern m_ab
//!   (N × N, kg; the structural mass is m ⊗ I₃), as triplets;
//! * `stiffness_{rows,cols}.u64`, `stiffness_vals.f64` — K (3N × 3N, N/m, node a's dofs
//!   3a, 3a+1, 3a+2), as triplets;
//! * `fe.json` — sizes, the interfaces (name, node list, master position in the body frame),
//!   the mid-span probe node (the node nearest the mid-point of the first two masters, as
//!   in the reduction) and the rod mass.
//!
//! Only the public API is used (`scene::load`, `fe::build_mesh`, `fe::select_faces`,
//! `fe::face_nodes`, `fe::assemble`). The body frame is rebuilt here the way the reduction
//! builds it (origin at the first master, x towards the second, y from the mesh y axis).

use nalgebra::{Matrix3, Vector3};
use serde_json::json;
use std::io::Write;
use std::path::Path;
use thermoflex::fe::{self, Sparse};
use thermoflex::scene::FrameSpec;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() != 2 {
        eprintln!("usage: export_fe SCENE.toml OUT_DIR");
        std::process::exit(2);
    }
    if let Err(e) = run(Path::new(&args[0]), Path::new(&args[1])) {
        eprintln!("export_fe: {e}");
        std::process::exit(1);
    }
}

fn run(scene_path: &Path, out: &Path) -> Result<(), String> {
    let scene = thermoflex::scene::load(scene_path).map_err(|e| e.to_string())?;
    let base = scene_path.parent().unwrap_or(Path::new("."));
    let mesh = fe::build_mesh(&scene.body.mesh, base).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;

    // Interfaces: face set nodes and master (centroid of the face nodes unless given).
    let mut interfaces = Vec::new();
    for spec in &scene.body.interfaces {
        let faces = fe::select_faces(&mesh, &spec.faces).map_err(|e| format!("interface {}: {e}", spec.name))?;
        let nodes = fe::face_nodes(&faces);
        let master = match spec.master {
            Some(m) => Vector3::from(m),
            None => {
                nodes.iter().map(|&a| Vector3::from(mesh.nodes[a])).sum::<Vector3<f64>>() / nodes.len().max(1) as f64
            }
        };
        interfaces.push((spec.name.clone(), nodes, master));
    }
    if interfaces.len() < 2 {
        return Err("the scene needs two structural interfaces (crank pin, slider)".into());
    }

    // The body frame, as the reduction builds it: origin at the first master; chord frame:
    // x towards the second master, y from the mesh y axis; first-interface frame: mesh axes.
    let origin = interfaces[0].2;
    let axes = match scene.body.frame {
        FrameSpec::Chord => {
            let d = interfaces[1].2 - origin;
            let e1 = d / d.norm();
            let trial = if e1.y.abs() < 0.9 { Vector3::y() } else { Vector3::z() };
            let e2 = (trial - e1 * e1.dot(&trial)).normalize();
            Matrix3::from_columns(&[e1, e2, e1.cross(&e2)])
        }
        FrameSpec::FirstInterface => Matrix3::identity(),
    };
    let to_body = |x: &Vector3<f64>| axes.transpose() * (x - origin);
    // The FE matrices are assembled in mesh coordinates; a rotated frame would need K
    // rotated too. Bars along x give the identity.
    if (axes - Matrix3::identity()).abs().max() > 1e-12 {
        return Err("the body frame is not aligned with the mesh axes; rotating K is not implemented".into());
    }
    let nodes: Vec<Vector3<f64>> = mesh.nodes.iter().map(|x| to_body(&Vector3::from(*x))).collect();
    let masters: Vec<Vector3<f64>> = interfaces.iter().map(|i| to_body(&i.2)).collect();

    let model = fe::assemble(&mesh, &scene.body.material).map_err(|e| e.to_string())?;

    // Probe: nearest node to the mid-point of the first two masters (ties: lowest index).
    let target = 0.5 * (masters[0] + masters[1]);
    let probe = (0..nodes.len())
        .min_by(|&a, &b| (nodes[a] - target).norm().total_cmp(&(nodes[b] - target).norm()))
        .unwrap_or(0);

    let coords: Vec<f64> = nodes.iter().flat_map(|x| [x.x, x.y, x.z]).collect();
    write_f64(&out.join("nodes.f64"), &coords)?;
    let (n_mass, n_stiff) =
        (write_sparse(out, "mass", &model.mass)?, write_sparse(out, "stiffness", &model.stiffness)?);
    let total_mass: f64 = triplets(&model.mass).iter().map(|t| t.2).sum();

    let info = json!({
        "scene": scene.name,
        "nodes": nodes.len(),
        "elements": mesh.elements.len(),
        "mass_nnz": n_mass,
        "stiffness_nnz": n_stiff,
        "rod_mass_kg": total_mass,
        "interfaces": interfaces.iter().zip(&masters).map(|(i, m)| json!({
            "name": i.0, "nodes": i.1, "master": [m.x, m.y, m.z],
        })).collect::<Vec<_>>(),
        "probe": { "node": probe, "position": [nodes[probe].x, nodes[probe].y, nodes[probe].z] },
    });
    std::fs::write(out.join("fe.json"), serde_json::to_string_pretty(&info).expect("json"))
        .map_err(|e| format!("fe.json: {e}"))?;
    println!(
        "export_fe: {} nodes, {} elements, mass {:.6} kg, probe node {} at {:?}, wrote {}",
        nodes.len(),
        mesh.elements.len(),
        total_mass,
        probe,
        [nodes[probe].x, nodes[probe].y, nodes[probe].z],
        out.display()
    );
    Ok(())
}

fn triplets(a: &Sparse) -> Vec<(usize, usize, f64)> {
    let mut t = Vec::new();
    for j in 0..a.ncols() {
        for (&i, &v) in a.symbolic().row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            t.push((i, j, v));
        }
    }
    t
}

fn write_sparse(out: &Path, name: &str, a: &Sparse) -> Result<usize, String> {
    let t = triplets(a);
    let rows: Vec<u64> = t.iter().map(|x| x.0 as u64).collect();
    let cols: Vec<u64> = t.iter().map(|x| x.1 as u64).collect();
    let vals: Vec<f64> = t.iter().map(|x| x.2).collect();
    write_bytes(&out.join(format!("{name}_rows.u64")), rows.iter().flat_map(|v| v.to_le_bytes()))?;
    write_bytes(&out.join(format!("{name}_cols.u64")), cols.iter().flat_map(|v| v.to_le_bytes()))?;
    write_f64(&out.join(format!("{name}_vals.f64")), &vals)?;
    Ok(t.len())
}

fn write_f64(path: &Path, v: &[f64]) -> Result<(), String> {
    write_bytes(path, v.iter().flat_map(|x| x.to_le_bytes()))
}

fn write_bytes(path: &Path, bytes: impl Iterator<Item = u8>) -> Result<(), String> {
    let err = |e: std::io::Error| format!("{}: {e}", path.display());
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).map_err(err)?);
    let buf: Vec<u8> = bytes.collect();
    f.write_all(&buf).map_err(err)?;
    f.flush().map_err(err)
}
