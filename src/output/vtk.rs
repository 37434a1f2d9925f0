//! VTK XML output for ParaView: one `.vtu` (UnstructuredGrid) file per frame, and a `.pvd`
//! collection that maps times to frame files.
//!
//! The writer takes plain data: points (N × 3), cells (VTK type code and node indices in VTK
//! node order — the FE module maps its own orders), and named point fields (scalars or
//! 3-vectors). Data arrays are written as ASCII or as inline base64 ("binary" format, a
//! UInt64 byte count then little-endian values, uncompressed). The matching readers exist
//! for tests and tools; they read what the writers write, not every VTK file.

use super::OutputError;
use quick_xml::escape::escape;
use quick_xml::events::{BytesStart, Event};
use std::fmt::Write as _;
use std::path::Path;

/// VTK cell type codes of the elements thermoflex writes.
pub const VTK_TRIANGLE: u8 = 5;
pub const VTK_QUAD: u8 = 9;
pub const VTK_TETRA: u8 = 10;
pub const VTK_HEXAHEDRON: u8 = 12;
pub const VTK_QUADRATIC_TETRA: u8 = 24;
pub const VTK_QUADRATIC_HEXAHEDRON: u8 = 25;

/// Number of nodes of a VTK cell type this writer supports.
pub fn nodes_per_cell(vtk_type: u8) -> Option<usize> {
    match vtk_type {
        VTK_TRIANGLE => Some(3),
        VTK_QUAD => Some(4),
        VTK_TETRA => Some(4),
        VTK_HEXAHEDRON => Some(8),
        VTK_QUADRATIC_TETRA => Some(10),
        VTK_QUADRATIC_HEXAHEDRON => Some(20),
        _ => None,
    }
}

/// One cell: its VTK type code and node indices (into the grid's points, VTK order).
#[derive(Clone, Debug, PartialEq)]
pub struct CellBlock {
    pub vtk_type: u8,
    pub nodes: Vec<usize>,
}

/// Values of a point field: one scalar or one 3-vector per point.
#[derive(Clone, Debug, PartialEq)]
pub enum FieldValues {
    Scalar(Vec<f64>),
    Vector(Vec<[f64; 3]>),
}

impl FieldValues {
    fn len(&self) -> usize {
        match self {
            FieldValues::Scalar(v) => v.len(),
            FieldValues::Vector(v) => v.len(),
        }
    }
}

/// A named point field (e.g. `temperature` in K, `displacement` in m).
#[derive(Clone, Debug, PartialEq)]
pub struct PointField {
    pub name: String,
    pub values: FieldValues,
}

/// A mesh with point data, as written to one `.vtu` file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UnstructuredGrid {
    pub points: Vec<[f64; 3]>,
    pub cells: Vec<CellBlock>,
    pub point_data: Vec<PointField>,
}

impl UnstructuredGrid {
    /// Check cell node counts, node indices and field lengths.
    pub fn check(&self) -> Result<(), OutputError> {
        let n = self.points.len();
        for (i, c) in self.cells.iter().enumerate() {
            let Some(k) = nodes_per_cell(c.vtk_type) else {
                return Err(OutputError::Data(format!("cell {i}: unsupported VTK cell type {}", c.vtk_type)));
            };
            if c.nodes.len() != k {
                return Err(OutputError::Data(format!(
                    "cell {i}: VTK type {} needs {k} nodes, got {}",
                    c.vtk_type,
                    c.nodes.len()
                )));
            }
            if let Some(bad) = c.nodes.iter().find(|&&j| j >= n) {
                return Err(OutputError::Data(format!(
                    "cell {i}: node index {bad} out of range (grid has {n} points)"
                )));
            }
        }
        for f in &self.point_data {
            if f.values.len() != n {
                return Err(OutputError::Data(format!(
                    "point field `{}` has {} values for {n} points",
                    f.name,
                    f.values.len()
                )));
            }
        }
        Ok(())
    }

    /// The point field named `name`.
    pub fn field(&self, name: &str) -> Option<&FieldValues> {
        self.point_data.iter().find(|f| f.name == name).map(|f| &f.values)
    }
}

/// How data arrays are stored in the file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Encoding {
    /// Human-readable numbers (exact: shortest round-trip formatting).
    Ascii,
    /// Inline base64 of the raw little-endian bytes: about 3× smaller and faster to load.
    #[default]
    Base64,
}

/// Typed data of one DataArray.
enum Array<'a> {
    F64(&'a [f64]),
    I64(Vec<i64>),
    U8(Vec<u8>),
}

impl Array<'_> {
    fn type_name(&self) -> &'static str {
        match self {
            Array::F64(_) => "Float64",
            Array::I64(_) => "Int64",
            Array::U8(_) => "UInt8",
        }
    }
    fn ascii(&self) -> String {
        let mut s = String::new();
        let mut put = |i: usize, v: &dyn std::fmt::Display| {
            if i > 0 {
                s.push(if i % 9 == 0 { '\n' } else { ' ' });
            }
            let _ = write!(s, "{v}");
        };
        match self {
            Array::F64(a) => a.iter().enumerate().for_each(|(i, v)| put(i, v)),
            Array::I64(a) => a.iter().enumerate().for_each(|(i, v)| put(i, v)),
            Array::U8(a) => a.iter().enumerate().for_each(|(i, v)| put(i, v)),
        }
        s
    }
    fn bytes(&self) -> Vec<u8> {
        match self {
            Array::F64(a) => a.iter().flat_map(|v| v.to_le_bytes()).collect(),
            Array::I64(a) => a.iter().flat_map(|v| v.to_le_bytes()).collect(),
            Array::U8(a) => a.clone(),
        }
    }
}

fn data_array(out: &mut String, name: &str, components: usize, data: Array<'_>, enc: Encoding) {
    let format = match enc {
        Encoding::Ascii => "ascii",
        Encoding::Base64 => "binary",
    };
    let _ = writeln!(
        out,
        r#"        <DataArray type="{}" Name="{}" NumberOfComponents="{components}" format="{format}">"#,
        data.type_name(),
        escape(name)
    );
    match enc {
        Encoding::Ascii => out.push_str(&data.ascii()),
        Encoding::Base64 => {
            let raw = data.bytes();
            let mut framed = (raw.len() as u64).to_le_bytes().to_vec();
            framed.extend_from_slice(&raw);
            out.push_str(&base64_encode(&framed));
        }
    }
    out.push_str("\n        </DataArray>\n");
}

/// Write `grid` to `path` as a VTK XML UnstructuredGrid (`.vtu`).
pub fn write_vtu(path: &Path, grid: &UnstructuredGrid, encoding: Encoding) -> Result<(), OutputError> {
    grid.check()?;
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\"?>\n");
    s.push_str(
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n",
    );
    s.push_str("  <UnstructuredGrid>\n");
    let _ = writeln!(s, r#"    <Piece NumberOfPoints="{}" NumberOfCells="{}">"#, grid.points.len(), grid.cells.len());
    s.push_str("      <PointData>\n");
    for f in &grid.point_data {
        match &f.values {
            FieldValues::Scalar(v) => data_array(&mut s, &f.name, 1, Array::F64(v), encoding),
            FieldValues::Vector(v) => data_array(&mut s, &f.name, 3, Array::F64(v.as_flattened()), encoding),
        }
    }
    s.push_str("      </PointData>\n      <Points>\n");
    data_array(&mut s, "Points", 3, Array::F64(grid.points.as_flattened()), encoding);
    s.push_str("      </Points>\n      <Cells>\n");
    let connectivity: Vec<i64> = grid.cells.iter().flat_map(|c| c.nodes.iter().map(|&n| n as i64)).collect();
    let offsets: Vec<i64> = grid
        .cells
        .iter()
        .scan(0i64, |acc, c| {
            *acc += c.nodes.len() as i64;
            Some(*acc)
        })
        .collect();
    let types: Vec<u8> = grid.cells.iter().map(|c| c.vtk_type).collect();
    data_array(&mut s, "connectivity", 1, Array::I64(connectivity), encoding);
    data_array(&mut s, "offsets", 1, Array::I64(offsets), encoding);
    data_array(&mut s, "types", 1, Array::U8(types), encoding);
    s.push_str("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
    super::write_atomic(path, s)
}

/// One frame of a `.pvd` collection: its time and the frame file (relative to the `.pvd`).
#[derive(Clone, Debug, PartialEq)]
pub struct PvdEntry {
    pub time: f64,
    pub file: String,
}

/// Write a ParaView collection (`.pvd`) listing `entries` (time → file).
pub fn write_pvd(path: &Path, entries: &[PvdEntry]) -> Result<(), OutputError> {
    let mut s =
        String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n");
    for e in entries {
        if !e.time.is_finite() {
            return Err(OutputError::Data(format!("pvd entry `{}` has time {}", e.file, e.time)));
        }
        let _ = writeln!(s, r#"    <DataSet timestep="{}" part="0" file="{}"/>"#, e.time, escape(&e.file));
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    super::write_atomic(path, s)
}

/// Read a `.pvd` collection written by [`write_pvd`].
pub fn read_pvd(path: &Path) -> Result<Vec<PvdEntry>, OutputError> {
    let text = std::fs::read_to_string(path).map_err(|e| OutputError::io(path, e))?;
    let mut reader = quick_xml::Reader::from_str(&text);
    let mut out = Vec::new();
    loop {
        match reader.read_event().map_err(|e| OutputError::format(path, e.to_string()))? {
            Event::Start(e) | Event::Empty(e) if e.name().as_ref() == b"DataSet" => {
                let time = attr(path, &e, "timestep")?;
                let time = time.parse().map_err(|_| OutputError::format(path, format!("bad timestep `{time}`")))?;
                out.push(PvdEntry { time, file: attr(path, &e, "file")? });
            }
            Event::Eof => break,
            _ => {}
        }
    }
    Ok(out)
}

fn attr(path: &Path, e: &BytesStart<'_>, name: &str) -> Result<String, OutputError> {
    let a = e.try_get_attribute(name).map_err(|x| OutputError::format(path, x.to_string()))?.ok_or_else(|| {
        OutputError::format(path, format!("<{}> has no `{name}`", String::from_utf8_lossy(e.name().as_ref())))
    })?;
    a.unescape_value().map(|v| v.into_owned()).map_err(|x| OutputError::format(path, x.to_string()))
}

/// Read a `.vtu` file written by [`write_vtu`] (ASCII or inline base64, Float64 points and
/// fields, Int64 connectivity/offsets, UInt8 types).
pub fn read_vtu(path: &Path) -> Result<UnstructuredGrid, OutputError> {
    let text = std::fs::read_to_string(path).map_err(|e| OutputError::io(path, e))?;
    let mut reader = quick_xml::Reader::from_str(&text);
    let bad = |m: String| OutputError::format(path, m);
    let mut section = String::new(); // PointData, Points or Cells
    let mut current: Option<(String, String, usize, String)> = None; // name, type, components, format
    let mut body = String::new();
    let mut grid = UnstructuredGrid::default();
    let (mut connectivity, mut offsets, mut types) = (Vec::new(), Vec::new(), Vec::new());
    let mut counts = (0usize, 0usize);
    loop {
        match reader.read_event().map_err(|e| bad(e.to_string()))? {
            Event::Start(e) => match e.name().as_ref() {
                b"Piece" => {
                    let p = attr(path, &e, "NumberOfPoints")?;
                    let c = attr(path, &e, "NumberOfCells")?;
                    counts = (
                        p.parse().map_err(|_| bad(format!("bad NumberOfPoints `{p}`")))?,
                        c.parse().map_err(|_| bad(format!("bad NumberOfCells `{c}`")))?,
                    );
                }
                b"PointData" | b"Points" | b"Cells" => {
                    section = String::from_utf8_lossy(e.name().as_ref()).into_owned()
                }
                b"DataArray" => {
                    let name = attr(path, &e, "Name")?;
                    let ty = attr(path, &e, "type")?;
                    let nc = e
                        .try_get_attribute("NumberOfComponents")
                        .ok()
                        .flatten()
                        .and_then(|a| String::from_utf8_lossy(&a.value).parse().ok())
                        .unwrap_or(1);
                    current = Some((name, ty, nc, attr(path, &e, "format")?));
                    body.clear();
                }
                _ => {}
            },
            Event::Text(t) if current.is_some() => {
                body.push_str(&t.unescape().map_err(|e| bad(e.to_string()))?);
            }
            Event::End(e) if e.name().as_ref() == b"DataArray" => {
                let Some((name, ty, nc, format)) = current.take() else { continue };
                let values = decode(&body, &ty, &format).map_err(|m| bad(format!("DataArray `{name}`: {m}")))?;
                match (section.as_str(), name.as_str()) {
                    ("Points", _) => grid.points = triples(&values).map_err(|m| bad(format!("Points: {m}")))?,
                    ("Cells", "connectivity") => connectivity = values,
                    ("Cells", "offsets") => offsets = values,
                    ("Cells", "types") => types = values,
                    ("PointData", _) => {
                        let values = match nc {
                            1 => FieldValues::Scalar(values),
                            3 => FieldValues::Vector(triples(&values).map_err(|m| bad(format!("`{name}`: {m}")))?),
                            k => return Err(bad(format!("`{name}`: {k} components (1 or 3 expected)"))),
                        };
                        grid.point_data.push(PointField { name, values });
                    }
                    _ => {}
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if offsets.len() != types.len() {
        return Err(bad(format!("{} offsets for {} cell types", offsets.len(), types.len())));
    }
    let mut start = 0usize;
    for (&end, &ty) in offsets.iter().zip(&types) {
        let end = end as usize;
        if end < start || end > connectivity.len() {
            return Err(bad(format!("offset {end} out of range")));
        }
        let nodes = connectivity[start..end].iter().map(|&v| v as usize).collect();
        grid.cells.push(CellBlock { vtk_type: ty as u8, nodes });
        start = end;
    }
    if counts != (grid.points.len(), grid.cells.len()) {
        return Err(bad(format!(
            "Piece declares {} points and {} cells, found {} and {}",
            counts.0,
            counts.1,
            grid.points.len(),
            grid.cells.len()
        )));
    }
    Ok(grid)
}

fn triples(v: &[f64]) -> Result<Vec<[f64; 3]>, String> {
    if v.len() % 3 != 0 {
        return Err(format!("{} values is not a multiple of 3", v.len()));
    }
    Ok(v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
}

/// Decode one DataArray body to f64 (integers are exact in f64 up to 2^53).
fn decode(body: &str, ty: &str, format: &str) -> Result<Vec<f64>, String> {
    match format {
        "ascii" => {
            body.split_whitespace().map(|s| s.parse::<f64>().map_err(|_| format!("`{s}` is not a number"))).collect()
        }
        "binary" => {
            let bytes = base64_decode(body.trim())?;
            if bytes.len() < 8 {
                return Err("binary data shorter than its header".into());
            }
            let (head, data) = bytes.split_at(8);
            let n = u64::from_le_bytes(head.try_into().map_err(|_| "bad header")?) as usize;
            if n != data.len() {
                return Err(format!("header says {n} bytes, found {}", data.len()));
            }
            match ty {
                "Float64" => {
                    Ok(data.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8]))).collect())
                }
                "Int64" => Ok(data
                    .chunks_exact(8)
                    .map(|c| i64::from_le_bytes(c.try_into().unwrap_or([0; 8])) as f64)
                    .collect()),
                "UInt8" => Ok(data.iter().map(|&b| b as f64).collect()),
                t => Err(format!("unsupported type {t}")),
            }
        }
        f => Err(format!("unsupported format `{f}`")),
    }
}

const B64: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Standard base64 with padding (RFC 4648), as VTK's inline binary format expects. Written
/// here because it is twenty lines and the only use.
pub fn base64_encode(data: &[u8]) -> String {
    let mut s = String::with_capacity(data.len().div_ceil(3) * 4);
    for chunk in data.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for i in 0..4 {
            if i <= chunk.len() {
                s.push(B64[((n >> (18 - 6 * i)) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// Inverse of [`base64_encode`] (whitespace ignored).
pub fn base64_decode(text: &str) -> Result<Vec<u8>, String> {
    let mut out = Vec::with_capacity(text.len() / 4 * 3);
    let (mut acc, mut bits) = (0u32, 0u32);
    for c in text.bytes().filter(|c| !c.is_ascii_whitespace()) {
        if c == b'=' {
            break;
        }
        let v = B64.iter().position(|&x| x == c).ok_or_else(|| format!("invalid base64 character `{}`", c as char))?;
        acc = (acc << 6) | v as u32;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Ok(out)
}
