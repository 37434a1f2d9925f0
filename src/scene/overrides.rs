//! Scene keys set from outside the file (`--set body.material.conductivity=30`): what a
//! parameter sweep changes between its cases while the scene file stays as it is.
//!
//! A key path is the one the error messages use: table keys joined by dots, array entries by
//! `[i]` (`bodies[1].mesh.length`). Missing tables on the way are created; array entries
//! must exist. The value is TOML (`30`, `1e-3`, `"lumped"`, `[0.0, 1.0]`), and text that is
//! not a TOML value is taken as a string (`--set reduction.heat_capacity=lumped`). The scene
//! with its overrides is validated as a whole, like a file.

use super::load::{DEFAULT_SCENE, SceneError, SceneFile, any_from_toml_str, check_mesh_files, scene_dir};
use std::path::{Path, PathBuf};

/// One `KEY=VALUE` override.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// The key path, e.g. `solver.step`.
    pub key: String,
    /// The value as given.
    pub text: String,
    value: toml::Value,
}

impl std::str::FromStr for Override {
    type Err = String;

    /// Parse `KEY=VALUE` (see the module docs).
    fn from_str(s: &str) -> Result<Override, String> {
        let Some((key, text)) = s.split_once('=') else {
            return Err(format!("`{s}`: expected KEY=VALUE, e.g. solver.step=1e-3"));
        };
        let (key, text) = (key.trim(), text.trim());
        segments(key).map_err(|m| format!("`{s}`: {m}"))?;
        let value = toml::from_str::<toml::Table>(&format!("v = {text}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(text.to_string()));
        Ok(Override { key: key.to_string(), text: text.to_string(), value })
    }
}

impl std::fmt::Display for Override {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}={}", self.key, self.text)
    }
}

/// A step of a key path: a table key, or an array index.
#[derive(Debug, PartialEq)]
enum Segment<'a> {
    Key(&'a str),
    Index(usize),
}

fn segments(key: &str) -> Result<Vec<Segment<'_>>, String> {
    let mut out = Vec::new();
    for part in key.split('.') {
        let (name, mut rest) = part.split_once('[').map_or((part, ""), |(n, r)| (n, r));
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(format!("key `{key}`: `{part}` is not a key name"));
        }
        out.push(Segment::Key(name));
        while !rest.is_empty() {
            let Some((index, after)) = rest.split_once(']') else {
                return Err(format!("key `{key}`: unclosed `[` in `{part}`"));
            };
            let i = index.parse().map_err(|_| format!("key `{key}`: `[{index}]` is not an array index"))?;
            out.push(Segment::Index(i));
            rest = after.strip_prefix('[').unwrap_or(after);
            if !after.is_empty() && !after.starts_with('[') {
                return Err(format!("key `{key}`: unexpected `{after}` after `]`"));
            }
        }
    }
    Ok(out)
}

/// Set `o` in the document `root`.
fn apply(root: &mut toml::Table, o: &Override) -> Result<(), String> {
    let segs = segments(&o.key)?;
    let fail = |m: String| Err(format!("--set {o}: {m}"));
    let mut here = &mut *root;
    let mut i = 0;
    loop {
        let Segment::Key(name) = segs[i] else { unreachable!("segments start with a key") };
        let mut indices = Vec::new();
        let mut j = i + 1;
        while let Some(Segment::Index(k)) = segs.get(j) {
            indices.push(*k);
            j += 1;
        }
        let last = j == segs.len();
        if last && indices.is_empty() {
            here.insert(name.to_string(), o.value.clone());
            return Ok(());
        }
        let entry = here.entry(name.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        let mut value = entry;
        for (n, k) in indices.iter().enumerate() {
            let Some(array) = value.as_array_mut() else {
                return fail(format!("`{name}` is not an array"));
            };
            let len = array.len();
            let Some(v) = array.get_mut(*k) else {
                return fail(format!("`{name}` has {len} entries, there is no [{k}]"));
            };
            if last && n + 1 == indices.len() {
                *v = o.value.clone();
                return Ok(());
            }
            value = v;
        }
        let Some(table) = value.as_table_mut() else {
            return fail(format!("`{name}` is not a table"));
        };
        here = table;
        i = j;
    }
}

/// Read a scene file (or the built-in default scene, `path` = `None`) of either format with
/// `overrides` applied, validated; with the directory its relative paths are resolved
/// against. Errors name the file and the overrides.
pub fn load_with_overrides(path: Option<&Path>, overrides: &[Override]) -> Result<(SceneFile, PathBuf), SceneError> {
    let (origin, text, dir) = match path {
        Some(p) => {
            let origin = p.display().to_string();
            let text = std::fs::read_to_string(p).map_err(|source| SceneError::Io { path: origin.clone(), source })?;
            (origin, text, scene_dir(p))
        }
        None => ("<built-in default scene>".to_string(), DEFAULT_SCENE.to_string(), PathBuf::from(".")),
    };
    if overrides.is_empty() {
        let scene = any_from_toml_str(&text, &origin)?;
        check_mesh_files(&scene, &text, &origin, &dir)?;
        return Ok((scene, dir));
    }
    let mut doc: toml::Table =
        toml::from_str(&text).map_err(|e| SceneError::Parse { path: origin.clone(), message: e.to_string() })?;
    for o in overrides {
        apply(&mut doc, o).map_err(|message| SceneError::Parse { path: origin.clone(), message })?;
    }
    let list: Vec<String> = overrides.iter().map(|o| o.to_string()).collect();
    let origin = format!("{origin} with --set {}", list.join(" "));
    let text = toml::to_string(&doc).map_err(|e| SceneError::Parse { path: origin.clone(), message: e.to_string() })?;
    let checked = any_from_toml_str(&text, &origin).and_then(|scene| {
        check_mesh_files(&scene, &text, &origin, &dir)?;
        Ok(scene)
    });
    // Positions in the rewritten text are not the file's: the messages keep the key paths only.
    let unplaced = |m: String| m.lines().map(without_position).collect::<Vec<_>>().join("\n");
    match checked {
        Ok(scene) => Ok((scene, dir)),
        Err(SceneError::Invalid { path, message }) => Err(SceneError::Invalid { path, message: unplaced(message) }),
        Err(SceneError::Parse { path, message }) => Err(SceneError::Parse { path, message: unplaced(message) }),
        Err(e) => Err(e),
    }
}

/// A message line without its leading `line L, column C: `.
fn without_position(line: &str) -> &str {
    line.strip_prefix("line ")
        .and_then(|r| r.split_once(", column "))
        .and_then(|(l, r)| r.split_once(": ").filter(|(c, _)| l.parse::<u64>().is_ok() && c.parse::<u64>().is_ok()))
        .map_or(line, |(_, rest)| rest)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc(text: &str, sets: &[&str]) -> Result<toml::Table, String> {
        let mut t: toml::Table = toml::from_str(text).unwrap();
        for s in sets {
            apply(&mut t, &s.parse()?)?;
        }
        Ok(t)
    }

    #[test]
    fn keys_tables_arrays_and_values() {
        let t = doc("a = 1\n[[b]]\nc = 2\n[[b]]\nc = 3\n", &["a=5", "b[1].c=7.5", "d.e=\"x\"", "f=lumped"]).unwrap();
        assert_eq!(t["a"].as_integer(), Some(5));
        assert_eq!(t["b"][1]["c"].as_float(), Some(7.5));
        assert_eq!(t["d"]["e"].as_str(), Some("x"));
        assert_eq!(t["f"].as_str(), Some("lumped"));
        let e = doc("[[b]]\nc = 2\n", &["b[3].c=1"]).unwrap_err();
        assert!(e.contains("there is no [3]"), "{e}");
        assert!("nokey".parse::<Override>().unwrap_err().contains("KEY=VALUE"));
        assert!("a..b=1".parse::<Override>().is_err());
        assert!("a[x]=1".parse::<Override>().is_err());
        assert!(doc("a = 1\n", &["a.b=2"]).unwrap_err().contains("not a table"));
    }
}
