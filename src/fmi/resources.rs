//! What an FMU carries in its `resources/` directory, and the GUID derived from it.
//!
//! TEMPORARY BODY LOADER: [`load_body`] reads a small JSON rigid-body description
//! (`resources/body.json`, written by [`write_rigid_body`]). The lead replaces it with the
//! reduced-body file loader (`crate::reduction::file::load` turned into a `FlexibleBody`);
//! nothing else in `src/fmi/` depends on which body it is.

use crate::body::{Body, RigidBody};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// File name of the body description inside `resources/`.
pub const BODY_FILE: &str = "body.json";

/// Version of the variable table layout; part of the GUID so that an FMU packaged by an
/// older layout is refused rather than misread.
const LAYOUT_VERSION: &str = "fmi-layout-1";

/// A marker of the JSON rigid body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MarkerSpec {
    /// Position x̄ in body axes, m.
    pub position: [f64; 3],
    /// Orientation (marker → body), rows; identity when absent.
    #[serde(default = "identity_rows")]
    pub orientation: [[f64; 3]; 3],
}

fn identity_rows() -> [[f64; 3]; 3] {
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
}

/// The JSON rigid-body description (moments about the body frame origin).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RigidBodySpec {
    /// Mass m, kg.
    pub mass: f64,
    /// First moment s̄ = m c̄, body axes, kg m.
    pub first_moment: [f64; 3],
    /// Inertia J̄ about the frame origin, body axes (rows), kg m².
    pub inertia: [[f64; 3]; 3],
    pub markers: Vec<MarkerSpec>,
}

impl RigidBodySpec {
    /// The example body of the tests and examples (its numbers are repeated in
    /// tests/python/conftest.py for the closed forms): m = 2 kg, centre of mass
    /// c̄ = (0.1, 0, 0) m, inertia about it diag(0.01, 0.05, 0.05) kg m²; marker 1 at the
    /// frame origin, marker 2 at (0.3, 0, 0) rotated +90° about x.
    pub fn example() -> RigidBodySpec {
        let m = 2.0;
        let c = Vector3::new(0.1, 0.0, 0.0);
        let body = RigidBody::from_com(m, c, Matrix3::from_diagonal(&Vector3::new(0.01, 0.05, 0.05)));
        let rows = |a: Matrix3<f64>| [[a[(0, 0)], a[(0, 1)], a[(0, 2)]], [a[(1, 0)], a[(1, 1)], a[(1, 2)]], [a[(2, 0)], a[(2, 1)], a[(2, 2)]]];
        let rot_x90 = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
        RigidBodySpec {
            mass: m,
            first_moment: body.first_moment.into(),
            inertia: rows(body.inertia),
            markers: vec![
                MarkerSpec { position: [0.0; 3], orientation: identity_rows() },
                MarkerSpec { position: [0.3, 0.0, 0.0], orientation: rows(rot_x90) },
            ],
        }
    }

    /// The rigid body it describes, after checking it is physical.
    pub fn to_body(&self) -> Result<RigidBody, String> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(self.mass > 0.0) || !self.mass.is_finite() {
            return Err(format!("mass = {}: must be positive", self.mass));
        }
        if !finite(&self.first_moment) || !self.inertia.iter().all(|r| finite(r)) {
            return Err("first_moment or inertia has a non-finite entry".into());
        }
        let j = Matrix3::from_fn(|r, c| self.inertia[r][c]);
        if (j - j.transpose()).abs().max() > 1e-12 * j.abs().max() {
            return Err("inertia is not symmetric".into());
        }
        let s = Vector3::from(self.first_moment);
        // The rotational block about the centre of mass, J̄ − s̃ᵀ s̃ / m, must be positive
        // definite for the 6×6 mass matrix to be.
        let st = s.cross_matrix();
        let j_c = j + st * st / self.mass;
        if j_c.cholesky().is_none() {
            return Err("inertia about the centre of mass is not positive definite".into());
        }
        let mut body = RigidBody { mass: self.mass, first_moment: s, inertia: j, markers: Vec::new() };
        for (k, m) in self.markers.iter().enumerate() {
            if !finite(&m.position) || !m.orientation.iter().all(|r| finite(r)) {
                return Err(format!("marker {}: non-finite position or orientation", k + 1));
            }
            let o = Matrix3::from_fn(|r, c| m.orientation[r][c]);
            if (o.transpose() * o - Matrix3::identity()).abs().max() > 1e-9 {
                return Err(format!("marker {}: orientation is not a rotation matrix", k + 1));
            }
            body = body.with_marker(Vector3::from(m.position), o);
        }
        Ok(body)
    }
}

/// Load the body from an FMU's resources directory (temporary: see the module docs).
pub fn load_body(resources: &Path) -> Result<Box<dyn Body>, String> {
    let path = resources.join(BODY_FILE);
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let spec: RigidBodySpec = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let body = spec.to_body().map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(Box::new(body))
}

/// Write `spec` as the body file into `dir` (which becomes the FMU's resources).
pub fn write_rigid_body(dir: &Path, spec: &RigidBodySpec) -> Result<(), String> {
    spec.to_body()?;
    let text = serde_json::to_string_pretty(spec).map_err(|e| e.to_string())?;
    let path = dir.join(BODY_FILE);
    std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
}

/// The GUID of an FMU: a 128-bit FNV-1a hash over the layout version and every file of the
/// resources directory (sorted names and contents), written as `{8-4-4-4-12}` hex.
pub fn guid(resources: &Path) -> Result<String, String> {
    let mut files = Vec::new();
    let rd = std::fs::read_dir(resources).map_err(|e| format!("{}: {e}", resources.display()))?;
    for entry in rd {
        let entry = entry.map_err(|e| format!("{}: {e}", resources.display()))?;
        if entry.file_type().map_err(|e| e.to_string())?.is_file() {
            files.push(entry.path());
        }
    }
    files.sort();
    let mut h = Fnv128::new();
    h.update(LAYOUT_VERSION.as_bytes());
    for f in &files {
        let bytes = std::fs::read(f).map_err(|e| format!("{}: {e}", f.display()))?;
        let name = f.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        h.update(name.as_bytes());
        h.update(&[0]);
        h.update(&(bytes.len() as u64).to_le_bytes());
        h.update(&bytes);
    }
    let x = format!("{:032x}", h.0);
    Ok(format!("{{{}-{}-{}-{}-{}}}", &x[0..8], &x[8..12], &x[12..16], &x[16..20], &x[20..32]))
}

/// FNV-1a, 128 bits (a stable content hash; not cryptographic, which a GUID need not be).
struct Fnv128(u128);

impl Fnv128 {
    fn new() -> Self {
        Fnv128(0x6c62272e07bb014262b821756295c58d)
    }
    fn update(&mut self, bytes: &[u8]) {
        const PRIME: u128 = 0x0000000001000000000000000000013b;
        for &b in bytes {
            self.0 ^= b as u128;
            self.0 = self.0.wrapping_mul(PRIME);
        }
    }
}
