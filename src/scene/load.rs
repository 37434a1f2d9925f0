//! Reading scene files: TOML → [`Scene`], with errors that name the file, the position
//! (line:column), the key path and what was expected; then semantic validation.
//!
//! Positions come from a second, spanned parse of the same text ([`toml::de::DeTable`]):
//! a deserialisation error carries a byte span, which is mapped to the key path whose value
//! contains it; a validation issue carries a key path, which is mapped back to the span of
//! the deepest key present in the file.

use super::validate::{Checker, Issue, issues};
use super::{Scene, SystemScene};
use std::ops::Range;
use std::path::{Path, PathBuf};
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// Why a scene could not be read.
///
/// `Parse` and `Invalid` messages have the form
/// `line L, column C: key `a.b[0].c`: what was expected` (position omitted when unknown,
/// e.g. for a scene built in code); several validation issues are separated by newlines.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("cannot read scene file {path}: {source}")]
    Io { path: String, source: std::io::Error },
    #[error("{path}: {message}")]
    Parse { path: String, message: String },
    #[error("{path}: invalid scene: {message}")]
    Invalid { path: String, message: String },
}

/// Read and validate a scene file.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    load_with_dir(path).map(|(scene, _)| scene)
}

/// Read and validate a scene file; also return the directory relative mesh paths are
/// resolved against (the scene file's directory). A Gmsh mesh file must exist.
pub fn load_with_dir(path: &Path) -> Result<(Scene, PathBuf), SceneError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io { path: origin.clone(), source })?;
    let scene = from_toml_str(&text, &origin)?;
    let dir = scene_dir(path);
    if let Some(mesh) = scene.body.mesh.gmsh_path(&dir) {
        if !mesh.is_file() {
            return Err(invalid_at(
                &text,
                &origin,
                &[Issue {
                    key: "body.mesh.path".into(),
                    message: format!("expected an existing Gmsh .msh file, but {} does not exist", mesh.display()),
                }],
            ));
        }
    }
    Ok((scene, dir))
}

/// A format-1 scene's Gmsh mesh must exist (`text` and `origin` place the error).
pub(super) fn check_mesh_files(scene: &SceneFile, text: &str, origin: &str, dir: &Path) -> Result<(), SceneError> {
    if let SceneFile::Single(s) = scene {
        if let Some(mesh) = s.body.mesh.gmsh_path(dir) {
            if !mesh.is_file() {
                return Err(invalid_at(
                    text,
                    origin,
                    &[Issue {
                        key: "body.mesh.path".into(),
                        message: format!("expected an existing Gmsh .msh file, but {} does not exist", mesh.display()),
                    }],
                ));
            }
        }
    }
    Ok(())
}

/// The directory a scene file's relative paths are resolved against.
pub(super) fn scene_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// A scene file of either format.
#[derive(Clone, Debug, PartialEq)]
pub enum SceneFile {
    /// Format 1: one flexible body (`[body]`) in the slider-crank shorthand (`[mechanism]`),
    /// or free.
    Single(Scene),
    /// Format 2 (`format = 2`): a general multibody system.
    System(SystemScene),
}

impl SceneFile {
    /// The scene's name.
    pub fn name(&self) -> &str {
        match self {
            SceneFile::Single(s) => &s.name,
            SceneFile::System(s) => &s.name,
        }
    }
}

/// Read and validate a scene file of either format (a general scene declares `format = 2`);
/// also return the directory relative paths are resolved against.
pub fn load_any(path: &Path) -> Result<(SceneFile, PathBuf), SceneError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io { path: origin.clone(), source })?;
    if declares_general_format(&text) {
        return Ok((SceneFile::System(system_from_toml_str(&text, &origin)?), scene_dir(path)));
    }
    load_with_dir(path).map(|(s, dir)| (SceneFile::Single(s), dir))
}

/// Parse and validate a scene of either format from TOML text.
pub fn any_from_toml_str(text: &str, origin: &str) -> Result<SceneFile, SceneError> {
    if declares_general_format(text) {
        system_from_toml_str(text, origin).map(SceneFile::System)
    } else {
        from_toml_str(text, origin).map(SceneFile::Single)
    }
}

/// True when the text's top-level `format` key is 2 or more.
fn declares_general_format(text: &str) -> bool {
    toml::from_str::<toml::Table>(text).ok().and_then(|t| t.get("format")?.as_integer()).is_some_and(|f| f >= 2)
}

/// Parse and validate a general (format 2) scene from TOML text.
pub fn system_from_toml_str(text: &str, origin: &str) -> Result<SystemScene, SceneError> {
    let scene: SystemScene = toml::from_str(text).map_err(|e| parse_error(text, origin, &e))?;
    let mut c = Checker::default();
    c.system(&scene);
    if c.issues.is_empty() { Ok(scene) } else { Err(invalid_at(text, origin, &c.issues)) }
}

/// Check a general scene (for example one built in code, or completed from body files) for
/// the problems the TOML schema cannot express; the error lists every issue with its key path.
pub fn validate_system(scene: &SystemScene) -> Result<(), SceneError> {
    let mut c = Checker::default();
    c.system(scene);
    listed(&c.issues)
}

/// Parse and validate a scene from TOML text; `origin` names the text in errors.
pub fn from_toml_str(text: &str, origin: &str) -> Result<Scene, SceneError> {
    if declares_general_format(text) {
        return Err(SceneError::Parse {
            path: origin.into(),
            message: "key `format`: this is a general scene (format = 2), which `thermoflex simulate` runs; this \
                      command reads format 1 scenes (one `[body]`) only for now"
                .into(),
        });
    }
    let scene: Scene = toml::from_str(text).map_err(|e| parse_error(text, origin, &e))?;
    let found = issues(&scene);
    if found.is_empty() { Ok(scene) } else { Err(invalid_at(text, origin, &found)) }
}

/// Check a scene (for example one built in code) for the problems the TOML schema cannot
/// express; the error lists every issue with its key path.
pub fn validate(scene: &Scene) -> Result<(), SceneError> {
    listed(&issues(scene))
}

/// The issues of a scene without a file, one per line.
fn listed(found: &[Issue]) -> Result<(), SceneError> {
    if found.is_empty() {
        return Ok(());
    }
    let message = found.iter().map(|i| format!("key `{}`: {}", i.key, i.message)).collect::<Vec<_>>().join("\n");
    Err(SceneError::Invalid { path: "<scene>".into(), message })
}

/// Serialise a scene to TOML (the inverse of [`from_toml_str`]).
pub fn to_toml_string(scene: &Scene) -> Result<String, SceneError> {
    toml::to_string(scene).map_err(|e| SceneError::Parse { path: "<scene>".into(), message: e.to_string() })
}

/// The built-in default scene: the spatial slider-crank with a heated connecting rod
/// (scenes/slider_crank_heated.toml).
pub fn default_scene() -> Scene {
    match from_toml_str(DEFAULT_SCENE, "<built-in default scene>") {
        Ok(s) => s,
        // The file is compiled in and tested (tests/scene_load.rs), so this cannot happen.
        Err(e) => unreachable!("the built-in scene is invalid: {e}"),
    }
}

/// The TOML text of the built-in default scene.
pub const DEFAULT_SCENE: &str = include_str!("../../scenes/slider_crank_heated.toml");

fn parse_error(text: &str, origin: &str, e: &toml::de::Error) -> SceneError {
    let message = e.message().trim().to_string();
    let Some(span) = e.span() else {
        return SceneError::Parse { path: origin.into(), message };
    };
    // A syntax error leaves no tree to find the key in; the position still says where.
    let root = DeTable::parse(text).ok();
    let mut span = span;
    let mut key = root.as_ref().and_then(|r| key_at(r, span.start));
    // Inside tagged enums serde reports the whole table; point at the unknown key itself.
    if let (Some(r), Some(k), Some(field)) = (&root, &key, unknown_field(&message)) {
        let table = if k.is_empty() { Some(r.get_ref()) } else { table_at(r, k) };
        if let Some((sub, s)) = table.and_then(|t| find_key(t, field)) {
            span = s;
            key = Some(if k.is_empty() { sub } else { format!("{k}.{sub}") });
        }
    }
    let key = match key {
        Some(k) if !k.is_empty() => format!("key `{k}`: "),
        _ => String::new(),
    };
    SceneError::Parse {
        path: origin.into(),
        message: format!("{}: {key}{message}{}", position(text, span.start), snippet(text, &span)),
    }
}

fn invalid_at(text: &str, origin: &str, found: &[Issue]) -> SceneError {
    let root = DeTable::parse(text).ok();
    let lines: Vec<String> = found
        .iter()
        .map(|i| {
            let at = root.as_ref().and_then(|r| span_of(r, &i.key));
            match at {
                Some(span) => format!("{}: key `{}`: {}", position(text, span.start), i.key, i.message),
                None => format!("key `{}`: {}", i.key, i.message),
            }
        })
        .collect();
    SceneError::Invalid { path: origin.into(), message: lines.join("\n") }
}

/// `line L, column C` (1-based, columns in characters) of byte offset `at`.
fn position(text: &str, at: usize) -> String {
    let at = at.min(text.len());
    let before = &text[..floor_char_boundary(text, at)];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    format!("line {line}, column {col}")
}

fn floor_char_boundary(text: &str, mut at: usize) -> usize {
    while at > 0 && !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

/// The source line of `span` with a caret under it, indented, on new lines.
fn snippet(text: &str, span: &Range<usize>) -> String {
    let start = floor_char_boundary(text, span.start.min(text.len()));
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    let line = &text[line_start..line_end];
    let col = text[line_start..start].chars().count();
    let end = floor_char_boundary(text, span.end.clamp(start, line_end));
    let width = text[start..end].chars().count().max(1);
    format!("\n    | {line}\n    | {}{}", " ".repeat(col), "^".repeat(width))
}

/// The key path (`a.b[2].c`) of the innermost key or value containing byte `at`.
///
/// Tables opened by a `[header]` or `[[header]]` have the span of their header only, so a
/// position is also searched for below each entry ([`contains_deep`]).
fn key_at(root: &Spanned<DeTable<'_>>, at: usize) -> Option<String> {
    fn hit(k: &Spanned<impl Sized>, v: &Spanned<DeValue<'_>>, at: usize) -> bool {
        k.span().contains(&at) || v.span().contains(&at) || contains_deep(v.get_ref(), at)
    }
    fn walk(v: &DeValue<'_>, at: usize, path: &mut String) {
        match v {
            DeValue::Table(t) => {
                if let Some((k, x)) = t.iter().find(|(k, x)| hit(*k, x, at)) {
                    if !path.is_empty() {
                        path.push('.');
                    }
                    path.push_str(k.get_ref());
                    walk(x.get_ref(), at, path);
                }
            }
            DeValue::Array(a) => {
                if let Some((i, e)) =
                    a.iter().enumerate().find(|(_, e)| e.span().contains(&at) || contains_deep(e.get_ref(), at))
                {
                    path.push_str(&format!("[{i}]"));
                    walk(e.get_ref(), at, path);
                }
            }
            _ => {}
        }
    }
    let mut path = String::new();
    if let Some((k, v)) = root.get_ref().iter().find(|(k, v)| hit(*k, v, at)) {
        path.push_str(k.get_ref());
        walk(v.get_ref(), at, &mut path);
    }
    Some(path)
}

/// Whether any key or value below `v` contains `at`.
fn contains_deep(v: &DeValue<'_>, at: usize) -> bool {
    match v {
        DeValue::Table(t) => {
            t.iter().any(|(k, x)| k.span().contains(&at) || x.span().contains(&at) || contains_deep(x.get_ref(), at))
        }
        DeValue::Array(a) => a.iter().any(|e| e.span().contains(&at) || contains_deep(e.get_ref(), at)),
        _ => false,
    }
}

/// The span of the deepest existing key along `key` (`a.b[2].c`): the value's span when the
/// key exists, else that of its nearest ancestor present in the file.
fn span_of(root: &Spanned<DeTable<'_>>, key: &str) -> Option<Range<usize>> {
    let mut best: Option<Range<usize>> = None;
    let mut table: Option<&DeTable<'_>> = Some(root.get_ref());
    for seg in key.split('.') {
        let (name, indices) = match seg.find('[') {
            Some(p) => (&seg[..p], &seg[p..]),
            None => (seg, ""),
        };
        let Some((k, v)) = table.and_then(|t| t.iter().find(|(k, _)| k.get_ref() == name)) else { break };
        best = Some(useful_span(k.span(), v.span()));
        let mut cur: &DeValue<'_> = v.get_ref();
        for idx in indices.split(']').filter(|s| !s.is_empty()) {
            let element = match (cur, idx.trim_start_matches('[').parse::<usize>()) {
                (DeValue::Array(a), Ok(i)) => a.get(i),
                _ => None,
            };
            let Some(e) = element else { return best };
            best = Some(e.span());
            cur = e.get_ref();
        }
        table = match cur {
            DeValue::Table(t) => Some(t),
            _ => None,
        };
    }
    best
}

/// The name in serde's "unknown field `name`, expected ..." message.
fn unknown_field(message: &str) -> Option<&str> {
    let rest = message.strip_prefix("unknown field `")?;
    rest.split('`').next()
}

/// The first key named `name` at or below table `t` (depth first): its relative path and
/// the span of the key.
fn find_key(t: &DeTable<'_>, name: &str) -> Option<(String, Range<usize>)> {
    fn in_value(v: &DeValue<'_>, name: &str) -> Option<(String, Range<usize>)> {
        match v {
            DeValue::Table(t) => find_key(t, name).map(|(p, s)| (format!(".{p}"), s)),
            DeValue::Array(a) => a
                .iter()
                .enumerate()
                .find_map(|(i, e)| in_value(e.get_ref(), name).map(|(p, s)| (format!("[{i}]{p}"), s))),
            _ => None,
        }
    }
    if let Some((k, _)) = t.iter().find(|(k, _)| k.get_ref() == name) {
        return Some((name.to_string(), k.span()));
    }
    t.iter().find_map(|(k, v)| in_value(v.get_ref(), name).map(|(p, s)| (format!("{}{p}", k.get_ref()), s)))
}

/// The table at key path `key`, if there is one.
fn table_at<'a, 'i>(root: &'a Spanned<DeTable<'i>>, key: &str) -> Option<&'a DeTable<'i>> {
    let mut table: &DeTable<'i> = root.get_ref();
    for seg in key.split('.') {
        let (name, indices) = seg.find('[').map_or((seg, ""), |p| (&seg[..p], &seg[p..]));
        let mut cur: &DeValue<'i> = table.iter().find(|(k, _)| k.get_ref() == name)?.1.get_ref();
        for idx in indices.split(']').filter(|s| !s.is_empty()) {
            let i: usize = idx.trim_start_matches('[').parse().ok()?;
            cur = match cur {
                DeValue::Array(a) => a.get(i)?.get_ref(),
                _ => return None,
            };
        }
        table = match cur {
            DeValue::Table(t) => t,
            _ => return None,
        };
    }
    Some(table)
}

/// A value's span, or its key's when the value has none worth showing (implicit tables).
fn useful_span(key: Range<usize>, value: Range<usize>) -> Range<usize> {
    if value.is_empty() { key } else { value }
}
