//! What a reduced body was built from, so that a body is reduced once and never used with a
//! scene it does not belong to.
//!
//! The record is the scene the reduction read ([`BodySource::scene`], TOML). Its *offline
//! view* keeps only what the reduction depends on: the body section (mesh, material,
//! interfaces, patches without their signals, frame), the reduction settings, the effect
//! switches and whether gravity is set. Patch signals (temperatures, fluxes, ambient
//! temperatures over time), the mechanism, the solver and the output are online inputs: a
//! scene that changes only those uses the same reduced body. The content key hashes the
//! offline view with the bytes of a Gmsh mesh file and the body-file format version.

use crate::reduction::{BodySource, ReducedBody};
use crate::scene::{Scene, to_toml_string};
use serde_json::Value;
use sha2::{Digest, Sha256};
use std::path::Path;

/// The record of `scene`'s body (with relative mesh paths resolved against `base`).
pub fn record(scene: &Scene, base: &Path) -> Result<BodySource, String> {
    Ok(BodySource { scene: to_toml_string(scene).map_err(|e| e.to_string())?, key: content_key(scene, base)? })
}

/// The scene a record holds.
pub fn recorded_scene(source: &BodySource) -> Result<Scene, String> {
    toml::from_str(&source.scene).map_err(|e| format!("the recorded scene does not parse: {e}"))
}

/// The keys of a patch's load that are online signals.
const SIGNAL_KEYS: [&str; 3] = ["temperature", "flux", "ambient"];

/// The part of `scene` the reduction reads, as a JSON value (see the module doc).
pub fn offline_view(scene: &Scene) -> Value {
    let mut v = serde_json::to_value(scene).unwrap_or(Value::Null);
    if let Value::Object(m) = &mut v {
        for k in ["name", "mechanism", "solver", "output"] {
            m.remove(k);
        }
        // The time scales the basis is built for, inferred ones too (they depend on the
        // signals' timing and the run's end, which the view leaves out).
        if let Some(Value::Object(r)) = m.get_mut("reduction") {
            r.insert("thermal_time_scales".into(), serde_json::json!(scene.thermal_time_scales().0));
        }
        let gravity = scene.loads.gravity.is_some_and(|g| g.iter().any(|x| *x != 0.0));
        m.insert("loads".into(), serde_json::json!({ "gravity": gravity }));
        if let Some(Value::Array(patches)) = m.get_mut("body").and_then(|b| b.get_mut("patches")) {
            for p in patches {
                if let Some(Value::Object(load)) = p.get_mut("load") {
                    for k in SIGNAL_KEYS {
                        load.remove(k);
                    }
                }
            }
        }
    }
    v
}

/// The content key of `scene`'s body: hex SHA-256 over the body-file format version, the
/// offline view and, for a Gmsh mesh, the mesh file's bytes.
pub fn content_key(scene: &Scene, base: &Path) -> Result<String, String> {
    let mut h = Sha256::new();
    h.update(crate::reduction::file::FORMAT_VERSION.to_le_bytes());
    h.update(offline_view(scene).to_string().as_bytes());
    if let Some(path) = scene.body.mesh.gmsh_path(base) {
        let bytes = std::fs::read(&path).map_err(|e| format!("cannot read mesh file {}: {e}", path.display()))?;
        h.update(&bytes);
    }
    Ok(h.finalize().iter().map(|b| format!("{b:02x}")).collect())
}

/// Where the offline views of `recorded` and `scene` differ: one line per key path
/// (`body.patches[0].load.kind: the body file has "heat_flux", the scene "temperature"`).
pub fn differences(recorded: &Scene, scene: &Scene) -> Vec<String> {
    let mut out = Vec::new();
    diff("", &offline_view(recorded), &offline_view(scene), &mut out);
    out
}

fn diff(path: &str, a: &Value, b: &Value, out: &mut Vec<String>) {
    let join = |k: &str| if path.is_empty() { k.to_string() } else { format!("{path}.{k}") };
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                diff(&join(k), x.get(k).unwrap_or(&Value::Null), y.get(k).unwrap_or(&Value::Null), out);
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                diff(&format!("{path}[{i}]"), u, v, out);
            }
        }
        _ if a == b => {}
        _ => out.push(format!("{path}: the body file has {}, the scene {}", show(a), show(b))),
    }
}

fn show(v: &Value) -> String {
    match v {
        Value::Null => "nothing".into(),
        Value::Array(a) => format!("{} entries", a.len()),
        other => other.to_string(),
    }
}

/// Check that `rb` was reduced from a scene whose offline view equals `scene`'s; the error
/// lists every differing key (at most ten).
pub fn check_matches(rb: &ReducedBody, scene: &Scene) -> Result<(), String> {
    let Some(source) = &rb.source else {
        return Err("the body file does not record the scene it was reduced from (reduce it again)".into());
    };
    let recorded = recorded_scene(source)?;
    let d = differences(&recorded, scene);
    if d.is_empty() {
        return Ok(());
    }
    let more = if d.len() > 10 { format!("\n  … and {} more", d.len() - 10) } else { String::new() };
    Err(format!(
        "the body file was reduced from a different body section:\n  {}{more}",
        d.iter().take(10).cloned().collect::<Vec<_>>().join("\n  ")
    ))
}
