//! Meshes: the built-in bar generators (box bar, round bar), boundary-face extraction, face
//! selection and connected components.
//!
//! Both bars are a quadrilateral cross-section in the (y, z) plane extruded along x:
//! hexahedra directly, tetrahedra by cutting each section quad into two triangles and each
//! resulting prism into three tetrahedra. The prism cut follows Dompierre et al.: every
//! quad side face is split along the diagonal through its lowest-numbered node, which two
//! neighbouring prisms see alike, so the tetrahedral mesh is conforming. Quadratic kinds
//! add one node per edge, at the midpoint — or, on the round bar's lateral surface, on the
//! cylinder, so the curved boundary is represented to the elements' order.

use super::shape::{edges, face_corner_count, faces};
use super::{Element, ElementKind, Face, FeError, Mesh};
use super::{FaceSelection, MeshSource};
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// Builds the mesh a scene asks for (generators, or a Gmsh file relative to `base_dir`).
pub fn build_mesh(source: &MeshSource, base_dir: &Path) -> Result<Mesh, FeError> {
    match source {
        MeshSource::BoxBar { length, width, height, divisions, element, refine } => {
            for (name, v) in [("length", length), ("width", width), ("height", height)] {
                positive(&format!("box bar {name}"), *v)?;
            }
            for (axis, &d) in ["x", "y", "z"].iter().zip(divisions) {
                if d == 0 {
                    return Err(FeError::Mesh(format!("box bar divisions along {axis} must be at least 1")));
                }
            }
            let section = box_section(*width, *height, divisions[1], divisions[2]);
            let stations = super::axial_stations(*length, divisions[0], refine.as_ref())?;
            Ok(extrude(&section, &stations, *element, None))
        }
        MeshSource::RoundBar { length, radius, axial_divisions, section_divisions, element, refine } => {
            positive("round bar length", *length)?;
            positive("round bar radius", *radius)?;
            if *axial_divisions == 0 || *section_divisions == 0 {
                return Err(FeError::Mesh(format!(
                    "round bar axial_divisions ({axial_divisions}) and section_divisions ({section_divisions}) must be at least 1"
                )));
            }
            let section = round_section(*radius, *section_divisions);
            let stations = super::axial_stations(*length, *axial_divisions, refine.as_ref())?;
            Ok(extrude(&section, &stations, *element, Some(*radius)))
        }
        MeshSource::Gmsh { path } => {
            let p = Path::new(path);
            let full = if p.is_absolute() { p.to_path_buf() } else { base_dir.join(p) };
            super::gmsh::read(&full)
        }
    }
}

fn positive(name: &str, v: f64) -> Result<(), FeError> {
    if v.is_finite() && v > 0.0 { Ok(()) } else { Err(FeError::Mesh(format!("{name} = {v} m (must be > 0)"))) }
}

/// A quadrilateral mesh of the cross-section: (y, z) points and counter-clockwise quads.
struct Section {
    points: Vec<[f64; 2]>,
    quads: Vec<[usize; 4]>,
}

fn box_section(width: f64, height: f64, ny: usize, nz: usize) -> Section {
    let mut points = Vec::with_capacity((ny + 1) * (nz + 1));
    for j in 0..=nz {
        for i in 0..=ny {
            points.push([width * (i as f64 / ny as f64 - 0.5), height * (j as f64 / nz as f64 - 0.5)]);
        }
    }
    let id = |i: usize, j: usize| j * (ny + 1) + i;
    let mut quads = Vec::with_capacity(ny * nz);
    for j in 0..nz {
        for i in 0..ny {
            quads.push([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    Section { points, quads }
}

/// O-grid: a (2n)×(2n) square core of half-side R/2 and a ring of n layers × 8n quads
/// between the core's boundary and the circle (12 n² quads). Ring nodes interpolate
/// linearly between a square-boundary point and the circle point at the same perimeter
/// index (circle points equally spaced in angle, square corners at ±45°).
fn round_section(radius: f64, n: usize) -> Section {
    let a = 0.5 * radius;
    let m = 2 * n;
    let mut points = Vec::new();
    for j in 0..=m {
        for i in 0..=m {
            points.push([a * (2.0 * i as f64 / m as f64 - 1.0), a * (2.0 * j as f64 / m as f64 - 1.0)]);
        }
    }
    let core = |i: usize, j: usize| j * (m + 1) + i;
    let per = 8 * n;
    // Core boundary node at perimeter index k (counter-clockwise from the corner (a, −a)).
    let boundary = |k: usize| {
        let (side, s) = ((k % per) / m, (k % per) % m);
        match side {
            0 => core(m, s),
            1 => core(m - s, m),
            2 => core(0, m - s),
            _ => core(s, 0),
        }
    };
    // ring[r][k]: node of ring layer r (0 = core boundary) at perimeter index k.
    let mut ring = vec![(0..per).map(boundary).collect::<Vec<_>>()];
    for r in 1..=n {
        let t = r as f64 / n as f64;
        let mut layer = Vec::with_capacity(per);
        for k in 0..per {
            let s = points[boundary(k)];
            let theta = -std::f64::consts::FRAC_PI_4 + 2.0 * std::f64::consts::PI * k as f64 / per as f64;
            let c = [radius * theta.cos(), radius * theta.sin()];
            let p = if r == n { c } else { [s[0] + t * (c[0] - s[0]), s[1] + t * (c[1] - s[1])] };
            layer.push(points.len());
            points.push(p);
        }
        ring.push(layer);
    }
    let mut quads = Vec::with_capacity(12 * n * n);
    for j in 0..m {
        for i in 0..m {
            quads.push([core(i, j), core(i + 1, j), core(i + 1, j + 1), core(i, j + 1)]);
        }
    }
    for r in 0..n {
        for k in 0..per {
            let k1 = (k + 1) % per;
            quads.push([ring[r][k], ring[r + 1][k], ring[r + 1][k1], ring[r][k1]]);
        }
    }
    Section { points, quads }
}

/// Extrudes `section` along x through the layer boundaries `stations` (from 0 to the
/// bar's length) into elements of `kind`; `radius` marks a round bar (mid-edge nodes on the
/// lateral surface go onto the cylinder).
fn extrude(section: &Section, stations: &[f64], kind: ElementKind, radius: Option<f64>) -> Mesh {
    let np = section.points.len();
    let layers = stations.len() - 1;
    let length = stations[layers];
    let mut nodes = Vec::with_capacity(np * (layers + 1));
    for &x in stations {
        nodes.extend(section.points.iter().map(|p| [x, p[0], p[1]]));
    }
    let at = |k: usize, p: usize| k * np + p;
    let mut cells: Vec<Vec<usize>> = Vec::new();
    let linear = match kind {
        ElementKind::Hex8 | ElementKind::Hex20 => ElementKind::Hex8,
        ElementKind::Tet4 | ElementKind::Tet10 => ElementKind::Tet4,
    };
    for k in 0..layers {
        for q in &section.quads {
            if linear == ElementKind::Hex8 {
                let mut c: Vec<usize> = q.iter().map(|&p| at(k, p)).collect();
                c.extend(q.iter().map(|&p| at(k + 1, p)));
                cells.push(c);
            } else {
                for tri in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
                    for tet in split_prism(tri) {
                        let mut c: Vec<usize> = tet.iter().map(|&(p, top)| at(k + top as usize, p)).collect();
                        if signed_volume(&nodes, &c) < 0.0 {
                            c.swap(1, 2);
                        }
                        cells.push(c);
                    }
                }
            }
        }
    }
    if kind != linear {
        add_mid_edge_nodes(&mut nodes, &mut cells, linear, radius);
    }
    let elements: Vec<Element> = cells.into_iter().map(|nodes| Element { kind, nodes }).collect();
    let mut mesh = Mesh { nodes, elements, ..Default::default() };
    let tol = 1e-9 * length;
    for face in boundary_faces(&mesh) {
        let nc = face_corner_count(face.kind);
        let x = face.nodes[..nc].iter().map(|&a| mesh.nodes[a][0]).sum::<f64>() / nc as f64;
        let set = if x.abs() < tol {
            "end0"
        } else if (x - length).abs() < tol {
            "end1"
        } else {
            "lateral"
        };
        mesh.face_sets.entry(set.to_string()).or_default().push(face);
    }
    mesh
}

/// Splits the prism over section triangle `tri` (bottom layer, top layer) into three
/// tetrahedra, as (section point, is-top) nodes. Bottom nodes are numbered below top ones,
/// so the lowest node of the prism is the lowest bottom node.
fn split_prism(tri: [usize; 3]) -> [[(usize, bool); 4]; 3] {
    let r = (0..3).min_by_key(|&i| tri[i]).unwrap_or(0);
    let [a, b, c] = [tri[r], tri[(r + 1) % 3], tri[(r + 2) % 3]];
    let (lo, hi) = (false, true);
    let (d, e, f) = ((a, hi), (b, hi), (c, hi));
    let (a, b, c) = ((a, lo), (b, lo), (c, lo));
    if b.0 < c.0 {
        // Side face b-c-f-e cut along b-f.
        [[a, b, c, f], [a, b, f, e], [a, e, f, d]]
    } else {
        // Cut along c-e.
        [[a, b, c, e], [a, e, c, f], [a, e, f, d]]
    }
}

fn signed_volume(nodes: &[[f64; 3]], c: &[usize]) -> f64 {
    let d = |k: usize| -> [f64; 3] { std::array::from_fn(|i| nodes[c[k]][i] - nodes[c[0]][i]) };
    let (u, v, w) = (d(1), d(2), d(3));
    u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0])
}

/// Appends one node per edge of the linear cells (shared between cells) and the matching
/// mid-edge node indices to every cell, turning Hex8 into Hex20 and Tet4 into Tet10.
fn add_mid_edge_nodes(nodes: &mut Vec<[f64; 3]>, cells: &mut [Vec<usize>], linear: ElementKind, radius: Option<f64>) {
    let on_cylinder = |p: &[f64; 3], r: f64| ((p[1] * p[1] + p[2] * p[2]).sqrt() - r).abs() < 1e-9 * r;
    let mut mid: HashMap<(usize, usize), usize> = HashMap::new();
    for cell in cells.iter_mut() {
        for &[i, j] in edges(linear) {
            let (a, b) = (cell[i].min(cell[j]), cell[i].max(cell[j]));
            let id = *mid.entry((a, b)).or_insert_with(|| {
                let (pa, pb) = (nodes[a], nodes[b]);
                let mut p: [f64; 3] = std::array::from_fn(|k| 0.5 * (pa[k] + pb[k]));
                if let Some(r) = radius {
                    if on_cylinder(&pa, r) && on_cylinder(&pb, r) {
                        let s = r / (p[1] * p[1] + p[2] * p[2]).sqrt();
                        p[1] *= s;
                        p[2] *= s;
                    }
                }
                nodes.push(p);
                nodes.len() - 1
            });
            cell.push(id);
        }
    }
}

/// Corner nodes of a face, sorted, padded: the key that identifies a face from either side.
fn face_key(face_nodes: &[usize], corners: usize) -> [usize; 4] {
    let mut k = [usize::MAX; 4];
    k[..corners].copy_from_slice(&face_nodes[..corners]);
    k.sort_unstable();
    k
}

/// For every element face, keyed by its sorted corners: the face with outward node order
/// and how many elements share it.
pub(crate) fn element_faces(mesh: &Mesh) -> HashMap<[usize; 4], (Face, usize)> {
    let mut map: HashMap<[usize; 4], (Face, usize)> = HashMap::new();
    for el in &mesh.elements {
        for lf in faces(el.kind) {
            let nodes: Vec<usize> = lf.nodes.iter().map(|&a| el.nodes[a]).collect();
            let key = face_key(&nodes, face_corner_count(lf.kind));
            map.entry(key).and_modify(|e| e.1 += 1).or_insert((Face { kind: lf.kind, nodes }, 1));
        }
    }
    map
}

/// The faces that belong to exactly one element, outward, in element order.
pub fn boundary_faces(mesh: &Mesh) -> Vec<Face> {
    let map = element_faces(mesh);
    let mut out = Vec::new();
    for el in &mesh.elements {
        for lf in faces(el.kind) {
            let nodes: Vec<usize> = lf.nodes.iter().map(|&a| el.nodes[a]).collect();
            if map.get(&face_key(&nodes, face_corner_count(lf.kind))).is_some_and(|e| e.1 == 1) {
                out.push(Face { kind: lf.kind, nodes });
            }
        }
    }
    out
}

/// Mean of a face's corner nodes.
pub fn face_centroid(mesh: &Mesh, face: &Face) -> [f64; 3] {
    let nc = face_corner_count(face.kind).min(face.nodes.len());
    let mut c = [0.0; 3];
    for &a in &face.nodes[..nc] {
        for i in 0..3 {
            c[i] += mesh.nodes[a][i] / nc as f64;
        }
    }
    c
}

/// The faces of a named set, optionally only those whose centroid lies in `within`.
pub fn select_faces(mesh: &Mesh, sel: &FaceSelection) -> Result<Vec<Face>, FeError> {
    let Some(set) = mesh.face_sets.get(&sel.set) else {
        let names: Vec<&str> = mesh.face_sets.keys().map(String::as_str).collect();
        return Err(FeError::Mesh(format!(
            "unknown face set \"{}\"; the mesh has {}",
            sel.set,
            if names.is_empty() { "no face sets".to_string() } else { format!("face sets: {}", names.join(", ")) }
        )));
    };
    let n = mesh.nodes.len();
    if let Some(f) = set.iter().find(|f| f.nodes.iter().any(|&a| a >= n)) {
        return Err(FeError::Mesh(format!(
            "face set \"{}\": face {:?} has a node out of range ({n} nodes)",
            sel.set, f.nodes
        )));
    }
    let faces: Vec<Face> = match &sel.within {
        None => set.clone(),
        Some(b) => set
            .iter()
            .filter(|f| {
                let c = face_centroid(mesh, f);
                (0..3).all(|i| b.min[i] <= c[i] && c[i] <= b.max[i])
            })
            .cloned()
            .collect(),
    };
    if faces.is_empty() {
        return Err(FeError::Mesh(match &sel.within {
            None => format!("face set \"{}\" is empty", sel.set),
            Some(b) => format!(
                "face selection \"{}\" within min {:?} max {:?} selects none of its {} faces",
                sel.set,
                b.min,
                b.max,
                set.len()
            ),
        }));
    }
    Ok(faces)
}

/// Sorted unique node indices of `faces`.
pub fn face_nodes(faces: &[Face]) -> Vec<usize> {
    let mut v: Vec<usize> = faces.iter().flat_map(|f| f.nodes.iter().copied()).collect();
    v.sort_unstable();
    v.dedup();
    v
}

/// Connected components of the mesh (elements sharing a node are connected), each a sorted
/// list of element indices; components ordered by their first element.
pub fn element_components(mesh: &Mesh) -> Vec<Vec<usize>> {
    let n = mesh.nodes.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut a: usize) -> usize {
        while parent[a] != a {
            parent[a] = parent[parent[a]];
            a = parent[a];
        }
        a
    }
    for el in &mesh.elements {
        let valid: Vec<usize> = el.nodes.iter().copied().filter(|&a| a < n).collect();
        if let Some(&first) = valid.first() {
            let r0 = root(&mut parent, first);
            for &a in &valid[1..] {
                let r = root(&mut parent, a);
                if r != r0 {
                    parent[r] = r0;
                }
            }
        }
    }
    let mut groups: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    let mut order: Vec<usize> = Vec::new();
    for (e, el) in mesh.elements.iter().enumerate() {
        let r = el.nodes.iter().find(|&&a| a < n).map(|&a| root(&mut parent, a)).unwrap_or(usize::MAX - e);
        let g = groups.entry(r).or_default();
        if g.is_empty() {
            order.push(r);
        }
        g.push(e);
    }
    order.into_iter().filter_map(|r| groups.remove(&r)).collect()
}
