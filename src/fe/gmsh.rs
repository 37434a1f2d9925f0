//! Gmsh 4.1 ASCII `.msh` import.
//!
//! Volume elements (Tet4, Hex8, Tet10, Hex20) make the mesh; only their nodes are kept,
//! renumbered compactly in node-tag order. Physical groups of surface elements (Tri3, Tri6,
//! Quad4, Quad8) become face sets named by `$PhysicalNames`; each face takes the node order
//! of the volume element face it lies on, so normals point outward whatever the surface's
//! orientation in the file. Physical groups of points and curves become node sets; volume
//! groups are ignored. Every error names the file and the line.

use super::mesh::element_faces;
use super::shape::face_corner_count;
use super::{Element, ElementKind, Face, FaceKind, FeError, Mesh};
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// Reads a Gmsh 4.1 ASCII mesh file.
pub fn read(path: &Path) -> Result<Mesh, FeError> {
    let bytes =
        std::fs::read(path).map_err(|e| FeError::File { path: path.display().to_string(), message: e.to_string() })?;
    parse(&bytes, &path.display().to_string())
}

/// Parses the contents of a Gmsh 4.1 ASCII mesh file; `name` is used in error messages.
pub fn parse(bytes: &[u8], name: &str) -> Result<Mesh, FeError> {
    let lines = bytes.iter().filter(|&&b| b == b'\n').count() + 1;
    let mut r = Reader { bytes, pos: 0, line: 0, lines, name: name.to_string() };
    let file = r.sections()?;
    file.into_mesh(&r)
}

/// What an element type is for this reader.
enum TypeInfo {
    Volume(ElementKind),
    Surface(FaceKind),
    /// Points and curves: their nodes may form node sets.
    Lower(usize),
    Unsupported(&'static str, usize),
}

fn element_type(t: u32) -> Option<TypeInfo> {
    use TypeInfo::*;
    Some(match t {
        4 => Volume(ElementKind::Tet4),
        5 => Volume(ElementKind::Hex8),
        11 => Volume(ElementKind::Tet10),
        17 => Volume(ElementKind::Hex20),
        2 => Surface(FaceKind::Tri3),
        3 => Surface(FaceKind::Quad4),
        9 => Surface(FaceKind::Tri6),
        16 => Surface(FaceKind::Quad8),
        15 => Lower(1),
        1 => Lower(2),
        8 => Lower(3),
        26 => Lower(4),
        27 => Lower(5),
        28 => Lower(6),
        6 => Unsupported("6-node prism", 6),
        7 => Unsupported("5-node pyramid", 5),
        10 => Unsupported("9-node quadrangle", 9),
        12 => Unsupported("27-node hexahedron", 27),
        13 => Unsupported("18-node prism", 18),
        14 => Unsupported("14-node pyramid", 14),
        18 => Unsupported("15-node prism", 15),
        19 => Unsupported("13-node pyramid", 13),
        20 => Unsupported("9-node triangle", 9),
        21 => Unsupported("10-node triangle", 10),
        29 => Unsupported("20-node tetrahedron", 20),
        _ => return None,
    })
}

fn node_count_of(info: &TypeInfo) -> usize {
    match info {
        TypeInfo::Volume(k) => super::shape::node_count(*k),
        TypeInfo::Surface(k) => super::shape::face_node_count(*k),
        TypeInfo::Lower(n) | TypeInfo::Unsupported(_, n) => *n,
    }
}

/// Line-oriented reader over the file bytes, counting lines for error messages.
struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
    /// Lines in the file (an upper bound on what any count in it can describe).
    lines: usize,
    name: String,
}

impl<'a> Reader<'a> {
    fn err(&self, line: usize, message: impl std::fmt::Display) -> FeError {
        FeError::File { path: self.name.clone(), message: format!("line {line}: {message}") }
    }

    /// The next line (trimmed) and its number, or None at end of file.
    fn try_line(&mut self) -> Option<(usize, &'a str)> {
        if self.pos >= self.bytes.len() {
            return None;
        }
        let rest = &self.bytes[self.pos..];
        let end = rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
        self.pos += (end + 1).min(rest.len());
        self.line += 1;
        // A non-UTF-8 line cannot be valid ASCII mesh data; report it as such.
        let text = std::str::from_utf8(&rest[..end]).unwrap_or("\u{fffd}");
        Some((self.line, text.trim()))
    }

    /// The next line inside `section` (which started at line `start`).
    fn line(&mut self, section: &str, start: usize) -> Result<(usize, &'a str), FeError> {
        let at = self.line + 1;
        self.try_line().ok_or_else(|| {
            self.err(
                at,
                format!("unexpected end of file inside ${section} (started at line {start}): the file is truncated"),
            )
        })
    }

    /// The next line parsed as whitespace-separated numbers, with at least `min` of them.
    fn numbers<T: std::str::FromStr>(
        &mut self,
        section: &str,
        start: usize,
        min: usize,
    ) -> Result<(usize, Vec<T>), FeError> {
        let (ln, text) = self.line(section, start)?;
        let v = parse_numbers(text)
            .ok_or_else(|| self.err(ln, format!("expected numbers in ${section}, found \"{}\"", clip(text))))?;
        if v.len() < min {
            return Err(self.err(ln, format!("expected at least {min} numbers in ${section}, found {}", v.len())));
        }
        Ok((ln, v))
    }

    /// A count read at line `ln` of items taking `per_item` lines each: non-negative, and
    /// not more than the file's remaining lines can hold (a count of 1e15 is refused here,
    /// before anything is allocated for it).
    fn count(&self, ln: usize, what: &str, n: i64, per_item: usize) -> Result<usize, FeError> {
        let left = self.lines.saturating_sub(self.line);
        if n < 0 {
            return Err(self.err(ln, format!("{what}: expected a count >= 0, found {n}")));
        }
        let n = usize::try_from(n).unwrap_or(usize::MAX);
        if n.saturating_mul(per_item) > left {
            return Err(self.err(
                ln,
                format!(
                    "{what}: the count {n} needs {} lines, but only {left} lines are left in the file (it is truncated, or \
                     the count is wrong)",
                    n.saturating_mul(per_item)
                ),
            ));
        }
        Ok(n)
    }

    /// How many items of at least `min_bytes` bytes the rest of the file can hold: what a
    /// vector is reserved for, rather than a count that only blank lines back (a count may
    /// be as large as the lines left, and an element takes tens of bytes in memory).
    fn room(&self, min_bytes: usize) -> usize {
        self.bytes.len().saturating_sub(self.pos) / min_bytes.max(1)
    }

    fn end(&mut self, section: &str, start: usize) -> Result<(), FeError> {
        let (ln, text) = self.line(section, start)?;
        if text != format!("$End{section}") {
            return Err(self.err(ln, format!("expected $End{section}, found \"{}\"", clip(text))));
        }
        Ok(())
    }

    fn sections(&mut self) -> Result<File, FeError> {
        let mut f = File::default();
        while let Some((ln, text)) = self.try_line() {
            if text.is_empty() {
                continue;
            }
            let Some(section) = text.strip_prefix('$') else {
                return Err(self.err(ln, format!("expected a section header ($Name), found \"{}\"", clip(text))));
            };
            let section = section.to_string();
            match section.as_str() {
                "MeshFormat" => self.mesh_format(ln)?,
                "PhysicalNames" => self.physical_names(ln, &mut f)?,
                "Entities" => self.entities(ln, &mut f)?,
                "PartitionedEntities" => return Err(self.err(ln, "partitioned meshes are not supported")),
                "Nodes" => self.nodes(ln, &mut f)?,
                "Elements" => self.elements(ln, &mut f)?,
                _ => loop {
                    let (_, t) = self.line(&section, ln)?;
                    if t == format!("$End{section}") {
                        break;
                    }
                },
            }
            f.seen.push((section, ln));
        }
        if !f.seen.iter().any(|(s, _)| s == "MeshFormat") {
            return Err(self.err(1, "no $MeshFormat section: not a Gmsh mesh file"));
        }
        for needed in ["Entities", "Nodes", "Elements"] {
            if !f.seen.iter().any(|(s, _)| s == needed) {
                return Err(self.err(self.line, format!("the file has no ${needed} section")));
            }
        }
        f.physical_names_present = f.seen.iter().any(|(s, _)| s == "PhysicalNames");
        Ok(f)
    }

    fn mesh_format(&mut self, start: usize) -> Result<(), FeError> {
        let (ln, text) = self.line("MeshFormat", start)?;
        let parts: Vec<&str> = text.split_whitespace().collect();
        if parts.len() < 3 || parts[0] != "4.1" {
            return Err(self.err(ln, format!("unsupported mesh format \"{}\": only Gmsh 4.1 is read", clip(text))));
        }
        if parts[1] != "0" {
            return Err(self.err(ln, "binary .msh files are not supported: save with Mesh.Binary = 0 (ASCII)"));
        }
        self.end("MeshFormat", start)
    }

    fn physical_names(&mut self, start: usize, f: &mut File) -> Result<(), FeError> {
        let (ln, n) = self.numbers::<i64>("PhysicalNames", start, 1)?;
        for _ in 0..self.count(ln, "$PhysicalNames", n[0], 1)? {
            let (ln, text) = self.line("PhysicalNames", start)?;
            let bad = || self.err(ln, format!("expected: dimension tag \"name\", found \"{}\"", clip(text)));
            let (head, name) = text.split_once('"').ok_or_else(bad)?;
            let name = name.strip_suffix('"').ok_or_else(bad)?;
            let nums: Vec<i64> = parse_numbers(head).ok_or_else(bad)?;
            if nums.len() != 2 {
                return Err(bad());
            }
            f.physical_names.insert((nums[0], nums[1]), (name.to_string(), ln));
        }
        self.end("PhysicalNames", start)
    }

    fn entities(&mut self, start: usize, f: &mut File) -> Result<(), FeError> {
        let (ln, counts) = self.numbers::<i64>("Entities", start, 4)?;
        let counts = counts.iter().map(|&c| self.count(ln, "$Entities", c, 1)).collect::<Result<Vec<_>, _>>()?;
        for dim in 0..4 {
            for _ in 0..counts[dim] {
                // Points: tag x y z nPhys phys…; others: tag 6×bbox nPhys phys… nBound bound….
                let skip = if dim == 0 { 4 } else { 7 };
                let (ln, v) = self.numbers::<f64>("Entities", start, skip + 1)?;
                let tag = int_tag(v[0])
                    .ok_or_else(|| self.err(ln, format!("entity tag {}: expected a whole number", v[0])))?;
                let room = v.len() - skip - 1;
                let np = v[skip];
                if !(np >= 0.0 && np.fract() == 0.0 && np <= room as f64) {
                    return Err(self.err(
                        ln,
                        format!("entity {tag}: {np} physical tags, but the line has room for {room} (expected a count 0..={room})"),
                    ));
                }
                let np = np as usize;
                let phys = v[skip + 1..skip + 1 + np]
                    .iter()
                    .map(|&t| {
                        int_tag(t).ok_or_else(|| {
                            self.err(ln, format!("entity {tag}: physical tag {t} is not a whole number"))
                        })
                    })
                    .collect::<Result<Vec<i64>, _>>()?;
                f.entities.insert((dim as i64, tag), (phys, ln));
            }
        }
        self.end("Entities", start)
    }

    fn nodes(&mut self, start: usize, f: &mut File) -> Result<(), FeError> {
        let (hl, head) = self.numbers::<i64>("Nodes", start, 4)?;
        for _ in 0..self.count(hl, "$Nodes blocks", head[0], 1)? {
            let (bl, b) = self.numbers::<i64>("Nodes", start, 4)?;
            // Each node takes two lines: its tag, then its coordinates.
            let (parametric, n) = (b[2] != 0, self.count(bl, "$Nodes block", b[3], 2)?);
            // A node takes at least 8 bytes (tag and coordinates lines).
            let mut tags = Vec::with_capacity(n.min(self.room(8)));
            for _ in 0..n {
                let (_, t) = self.numbers::<usize>("Nodes", start, 1)?;
                tags.push(t[0]);
            }
            for &tag in &tags {
                let (ln, x) = self.numbers::<f64>("Nodes", start, 3)?;
                if x.len() > 3 && !parametric {
                    return Err(self.err(ln, "node coordinates: expected x y z"));
                }
                if let Some(bad) = x[..3].iter().find(|v| !v.is_finite()) {
                    return Err(self.err(ln, format!("node {tag}: coordinate {bad} is not a finite number")));
                }
                if f.nodes.insert(tag, [x[0], x[1], x[2]]).is_some() {
                    return Err(self.err(ln, format!("node tag {tag} is defined twice")));
                }
            }
        }
        self.end("Nodes", start)
    }

    fn elements(&mut self, start: usize, f: &mut File) -> Result<(), FeError> {
        let (hl, head) = self.numbers::<i64>("Elements", start, 4)?;
        for _ in 0..self.count(hl, "$Elements blocks", head[0], 1)? {
            let (bl, b) = self.numbers::<i64>("Elements", start, 4)?;
            let (dim, entity, ty) = (b[0], b[1], b[2]);
            let n = self.count(bl, "$Elements block", b[3], 1)?;
            let info = u32::try_from(ty)
                .ok()
                .and_then(element_type)
                .ok_or_else(|| self.err(bl, format!("unknown element type {ty}")))?;
            if let TypeInfo::Unsupported(what, _) = info {
                return Err(self.err(bl, format!(
                    "element type {ty} ({what}) is not supported (volumes: 4 tet4, 5 hex8, 11 tet10, 17 hex20; surfaces: 2 tri3, 3 quad4, 9 tri6, 16 quad8)"
                )));
            }
            let nn = node_count_of(&info);
            // An element line holds nn + 1 numbers, at least two bytes each.
            let cap = n.min(self.room(2 * (nn + 1)));
            let mut block =
                Block { dim, entity, info, line: bl, elements: Vec::with_capacity(cap), tags: Vec::with_capacity(cap) };
            for _ in 0..n {
                let (ln, v) = self.numbers::<usize>("Elements", start, 1)?;
                if v.len() != nn + 1 {
                    return Err(self.err(
                        ln,
                        format!("element {}: type {ty} needs {nn} nodes, the line has {}", v[0], v.len() - 1),
                    ));
                }
                block.elements.push((v[1..].to_vec(), ln));
                block.tags.push(v[0]);
            }
            f.blocks.push(block);
        }
        self.end("Elements", start)
    }
}

/// A tag the file writes as a number among coordinates: a whole number within Gmsh's
/// (C `int`) range, so that its sign can be dropped (`abs`) and it can be compared exactly.
fn int_tag(x: f64) -> Option<i64> {
    (x.fract() == 0.0 && x.abs() <= i32::MAX as f64).then_some(x as i64)
}

fn parse_numbers<T: std::str::FromStr>(text: &str) -> Option<Vec<T>> {
    text.split_whitespace().map(|t| t.parse().ok()).collect()
}

fn clip(text: &str) -> String {
    text.chars().take(60).collect()
}

struct Block {
    dim: i64,
    entity: i64,
    info: TypeInfo,
    line: usize,
    /// Node tags and line of each element.
    elements: Vec<(Vec<usize>, usize)>,
    /// The file's tag of each element.
    tags: Vec<usize>,
}

#[derive(Default)]
struct File {
    seen: Vec<(String, usize)>,
    physical_names_present: bool,
    physical_names: HashMap<(i64, i64), (String, usize)>,
    /// (dim, entity tag) → physical tags and line.
    entities: HashMap<(i64, i64), (Vec<i64>, usize)>,
    nodes: BTreeMap<usize, [f64; 3]>,
    blocks: Vec<Block>,
}

impl File {
    /// Physical names of an entity's groups.
    fn group_names(&self, r: &Reader, dim: i64, entity: i64, block_line: usize) -> Result<Vec<String>, FeError> {
        let Some((phys, eline)) = self.entities.get(&(dim, entity)) else {
            return Err(r.err(
                block_line,
                format!("element block refers to entity ({dim}, {entity}), which $Entities does not list"),
            ));
        };
        phys.iter()
            .map(|&p| {
                let p = p.abs();
                match self.physical_names.get(&(dim, p)) {
                    Some((name, _)) => Ok(name.clone()),
                    None if !self.physical_names_present => Err(r.err(*eline, format!(
                        "entity ({dim}, {entity}) belongs to physical group {p}, but the file has no $PhysicalNames section to name it"
                    ))),
                    None => Err(r.err(*eline, format!(
                        "entity ({dim}, {entity}) belongs to physical group {p}, which $PhysicalNames does not name"
                    ))),
                }
            })
            .collect()
    }

    fn into_mesh(self, r: &Reader) -> Result<Mesh, FeError> {
        // Volume nodes, renumbered compactly in tag order.
        let mut used: BTreeMap<usize, usize> = BTreeMap::new();
        for b in &self.blocks {
            if let TypeInfo::Volume(_) = b.info {
                for (tags, ln) in &b.elements {
                    for &t in tags {
                        if !self.nodes.contains_key(&t) {
                            return Err(r.err(*ln, format!("node {t} is not defined in $Nodes")));
                        }
                        used.insert(t, 0);
                    }
                }
            }
        }
        if used.is_empty() {
            return Err(r.err(r.line, "the mesh has no volume elements (tet4, hex8, tet10, hex20)"));
        }
        let mut nodes = Vec::with_capacity(used.len());
        for (tag, idx) in used.iter_mut() {
            *idx = nodes.len();
            nodes.push(self.nodes[tag]);
        }
        let mut mesh = Mesh { nodes, ..Default::default() };
        for b in &self.blocks {
            if let TypeInfo::Volume(kind) = b.info {
                for ((tags, ln), tag) in b.elements.iter().zip(&b.tags) {
                    mesh.elements.push(Element { kind, nodes: tags.iter().map(|t| used[t]).collect() });
                    mesh.element_origins.push(format!("{tag} ({}, line {ln})", r.name));
                }
            }
        }
        let faces = element_faces(&mesh);
        for b in &self.blocks {
            match b.info {
                TypeInfo::Surface(kind) => {
                    let names = self.group_names(r, 2, b.entity, b.line)?;
                    if names.is_empty() {
                        continue;
                    }
                    for (tags, ln) in &b.elements {
                        let face = volume_face(r, &used, &faces, kind, tags, *ln)?;
                        for n in &names {
                            mesh.face_sets.entry(n.clone()).or_default().push(face.clone());
                        }
                    }
                }
                TypeInfo::Lower(_) => {
                    let names = self.group_names(r, b.dim, b.entity, b.line)?;
                    for (tags, ln) in &b.elements {
                        for &t in tags {
                            let Some(&i) = used.get(&t) else {
                                return Err(r.err(
                                    *ln,
                                    format!("node {t} of a physical point/curve is not a node of the volume mesh"),
                                ));
                            };
                            for n in &names {
                                mesh.node_sets.entry(n.clone()).or_default().push(i);
                            }
                        }
                    }
                }
                _ => {}
            }
        }
        for v in mesh.node_sets.values_mut() {
            v.sort_unstable();
            v.dedup();
        }
        if mesh.face_sets.is_empty() {
            return Err(r.err(r.line, "no physical surface group: name the face sets (Physical Surface) so interfaces and patches can refer to them"));
        }
        Ok(mesh)
    }
}

/// The outward volume-element face a surface element lies on (or the surface element as
/// written, if it is an interior face shared by two elements).
fn volume_face(
    r: &Reader,
    used: &BTreeMap<usize, usize>,
    faces: &HashMap<[usize; 4], (Face, usize)>,
    kind: FaceKind,
    tags: &[usize],
    ln: usize,
) -> Result<Face, FeError> {
    let mut nodes = Vec::with_capacity(tags.len());
    for &t in tags {
        nodes.push(
            *used
                .get(&t)
                .ok_or_else(|| r.err(ln, format!("surface element node {t} is not a node of the volume mesh")))?,
        );
    }
    let nc = face_corner_count(kind);
    let mut key = [usize::MAX; 4];
    key[..nc].copy_from_slice(&nodes[..nc]);
    key.sort_unstable();
    match faces.get(&key) {
        None => Err(r.err(ln, "surface element is not a face of any volume element")),
        Some((f, _)) if f.kind != kind => Err(
            r.err(ln, format!("surface element is a {kind:?} but the volume element face under it is a {:?}", f.kind))
        ),
        Some((f, 1)) => Ok(f.clone()),
        Some(_) => Ok(Face { kind, nodes }),
    }
}
