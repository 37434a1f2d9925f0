//! Mutation fuzzing of the readers of untrusted files: the Gmsh reader (`fe::build_mesh`),
//! the scene loader with its validation (`scene::load_any`, what `thermoflex simulate` runs
//! on a scene file, and its text form `any_from_toml_str`) and the reduced-body file loader
//! (`reduction::file`, then `body::FreeBody::new`, the check every loaded body gets before
//! use).
//!
//! The committed meshes, scenes and a small body file are mutated by a seeded PRNG (byte
//! flips, truncations, deleted, duplicated and swapped lines, numbers replaced by hostile
//! values, duplicated sections; for TOML and the body file's MessagePack payload also keys
//! removed, values of the wrong type and hostile numbers in the parsed tree). Every case must
//! end in `Ok` or in an error naming the file: a panic is caught and listed with its case,
//! and the test fails. An abort (failed allocation, stack overflow) kills the test binary,
//! which fails the run too; set `THERMOFLEX_FUZZ_TRACE=1` to print each case before it runs,
//! so the last line printed names the culprit. `THERMOFLEX_FUZZ_SCALE=k` runs k times the
//! cases (the first run's, then new ones); `THERMOFLEX_FUZZ_CASE=k` runs case k of each
//! input only, which reproduces a listed case (its seed is fixed by input and number).

use std::cell::{Cell, RefCell};
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::Once;
use std::time::{Duration, Instant};
use thermoflex::fe::build_mesh;
use thermoflex::reduction::file;
use thermoflex::scene::{MeshSource, SceneFile, any_from_toml_str, load_any};

/// Cases per reader in one run (each reader some 5 to 20 s in the dev profile on a loaded
/// two-core machine; the readers run in parallel).
const GMSH_CASES: usize = 10_000;
const SCENE_CASES: usize = 20_000;
const BODY_CASES: usize = 20_000;

/// A case slower than this is reported too: validation must stay cheap on any input.
const SLOW: Duration = Duration::from_secs(5);

/// splitmix64: tiny, fast and good enough to pick mutations.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in 0..n (0 when n = 0).
    fn below(&mut self, n: usize) -> usize {
        if n == 0 { 0 } else { (self.next() % n as u64) as usize }
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Hostile replacements for a number in a text file.
const HOSTILE_TEXT: [&str; 24] = [
    "-1",
    "0",
    "1",
    "2",
    "1e15",
    "1e30",
    "-1e30",
    "18446744073709551615",
    "18446744073709551616",
    "9223372036854775807",
    "-9223372036854775808",
    "4294967296",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "-0",
    "1e308",
    "1e309",
    "1e-320",
    "1e999999999",
    "",
    "0.5",
    "0x10",
];

// ---------------------------------------------------------------------------------------
// Panic capture

thread_local! {
    /// Set while a fuzz case runs on this thread: its panic is recorded, not printed.
    static QUIET: Cell<bool> = const { Cell::new(false) };
    static CAUGHT: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// One hook for the whole binary: it records a fuzz case's panic message and location, and
/// hands every other thread's panic to the previous hook (other tests run in parallel).
fn install_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let previous = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            if QUIET.get() {
                CAUGHT.set(Some(info.to_string()));
            } else {
                previous(info)
            }
        }));
    });
}

/// Runs the cases of one reader and collects what went wrong.
struct Campaign {
    reader: &'static str,
    trace: bool,
    cases: usize,
    failures: Vec<String>,
    started: Instant,
}

impl Campaign {
    fn new(reader: &'static str) -> Campaign {
        install_hook();
        let trace = std::env::var_os("THERMOFLEX_FUZZ_TRACE").is_some();
        Campaign { reader, trace, cases: 0, failures: Vec::new(), started: Instant::now() }
    }

    /// Runs one case: `check` returns `Err` for a refusal that does not name the input.
    fn case(&mut self, label: &str, check: impl FnOnce() -> Result<(), String>) {
        if self.trace {
            eprintln!("fuzz {}: {label}", self.reader);
        }
        self.cases += 1;
        let t0 = Instant::now();
        QUIET.set(true);
        let outcome = panic::catch_unwind(AssertUnwindSafe(check));
        QUIET.set(false);
        let took = t0.elapsed();
        if self.trace {
            eprintln!("  {:.3} s", took.as_secs_f64());
        }
        match outcome {
            Ok(Ok(())) => {}
            Ok(Err(bad)) => self.failures.push(format!("{label}: {bad}")),
            Err(_) => {
                let what = CAUGHT.take().unwrap_or_else(|| "a panic".into());
                self.failures.push(format!("{label}: PANIC {what}"));
            }
        }
        if took > SLOW {
            self.failures.push(format!("{label}: took {:.1} s", took.as_secs_f64()));
        }
    }

    fn finish(self) {
        eprintln!(
            "fuzz {}: {} cases in {:.1} s, {} failures",
            self.reader,
            self.cases,
            self.started.elapsed().as_secs_f64(),
            self.failures.len()
        );
        assert!(
            self.failures.is_empty(),
            "{} of {} {} cases failed:\n{}",
            self.failures.len(),
            self.cases,
            self.reader,
            self.failures.join("\n")
        );
    }
}

/// How many times the default case counts to run.
fn scale() -> usize {
    std::env::var("THERMOFLEX_FUZZ_SCALE").ok().and_then(|s| s.parse().ok()).unwrap_or(1).max(1)
}

/// Whether to run case `k` (all, unless `THERMOFLEX_FUZZ_CASE` names one).
fn wanted(k: usize) -> bool {
    std::env::var("THERMOFLEX_FUZZ_CASE").ok().and_then(|s| s.parse::<usize>().ok()).is_none_or(|only| only == k)
}

/// The seed of case `k` of input `input` of a reader: fixed, so a failure is reproduced by
/// its label.
fn seed(reader: u64, input: usize, k: usize) -> u64 {
    let mut r = Rng(reader ^ ((input as u64) << 40) ^ k as u64);
    r.next()
}

// ---------------------------------------------------------------------------------------
// Text mutations (Gmsh and TOML)

/// The byte ranges of the numbers in `text` (runs of number characters that parse as f64).
fn number_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let is_num = |b: u8| b.is_ascii_digit() || matches!(b, b'.' | b'-' | b'+' | b'e' | b'E' | b'_');
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        if is_num(text[i]) && (i == 0 || !text[i - 1].is_ascii_alphanumeric()) {
            let start = i;
            while i < text.len() && is_num(text[i]) {
                i += 1;
            }
            let end_ok = i == text.len() || !text[i].is_ascii_alphanumeric();
            let word = std::str::from_utf8(&text[start..i]).unwrap_or("");
            if end_ok && word.replace('_', "").parse::<f64>().is_ok() {
                spans.push((start, i));
            }
        } else {
            i += 1;
        }
    }
    spans
}

fn split_lines(data: &[u8]) -> Vec<Vec<u8>> {
    data.split(|&b| b == b'\n').map(<[u8]>::to_vec).collect()
}

fn join_lines(lines: &[Vec<u8>]) -> Vec<u8> {
    lines.join(&b'\n')
}

/// The line ranges of the file's sections: `$Name` … `$EndName` in Gmsh, `[header]` up to the
/// next header in TOML.
fn sections(lines: &[Vec<u8>], toml: bool) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    if toml {
        let heads: Vec<usize> = (0..lines.len()).filter(|&i| lines[i].trim_ascii().starts_with(b"[")).collect();
        for (k, &h) in heads.iter().enumerate() {
            out.push((h, heads.get(k + 1).copied().unwrap_or(lines.len())));
        }
    } else {
        for (i, l) in lines.iter().enumerate() {
            let l = l.trim_ascii();
            if l.starts_with(b"$") && !l.starts_with(b"$End") {
                let end = [b"$End".as_slice(), &l[1..]].concat();
                if let Some(j) = (i + 1..lines.len()).find(|&j| lines[j].trim_ascii() == end.as_slice()) {
                    out.push((i, j + 1));
                }
            }
        }
    }
    out
}

/// The byte ranges of the file's sections (and, in TOML, of the keys before the first
/// header).
fn section_bytes(data: &[u8], toml: bool) -> Vec<(usize, usize)> {
    let lines = split_lines(data);
    let mut starts = Vec::with_capacity(lines.len() + 1);
    let mut at = 0;
    for l in &lines {
        starts.push(at);
        at += l.len() + 1;
    }
    starts.push(at);
    let mut out: Vec<(usize, usize)> = sections(&lines, toml).iter().map(|&(a, b)| (starts[a], starts[b])).collect();
    if toml {
        out.push((0, out.first().map_or(data.len(), |s| s.0)));
    }
    out
}

/// One to three text mutations of `data`; returns their description.
fn mutate_text(rng: &mut Rng, data: &mut Vec<u8>, toml: bool) -> String {
    let mut done = Vec::new();
    for _ in 0..1 + rng.below(3) {
        let op = rng.below(16);
        let n = data.len();
        match op {
            // Numbers are what counts and sizes are made of: the most frequent mutation.
            0..=5 => {
                // A section first, then a number in it: uniformly over the file's numbers,
                // the counts and tags of the short sections would drown among coordinates.
                let spans = number_spans(data);
                let regions: Vec<Vec<(usize, usize)>> = section_bytes(data, toml)
                    .into_iter()
                    .map(|(lo, hi)| spans.iter().copied().filter(|&(a, _)| a >= lo && a < hi).collect::<Vec<_>>())
                    .filter(|r| !r.is_empty())
                    .collect();
                if regions.is_empty() {
                    continue;
                }
                let region = rng.pick(&regions);
                let (a, b) = *rng.pick(region);
                let new = *rng.pick(&HOSTILE_TEXT);
                done.push(format!("number at byte {a} `{}` -> `{new}`", String::from_utf8_lossy(&data[a..b])));
                data.splice(a..b, new.bytes());
            }
            6 if n > 0 => {
                let (at, bit) = (rng.below(n), rng.below(8));
                data[at] ^= 1 << bit;
                done.push(format!("flip bit {bit} of byte {at}"));
            }
            7 if n > 0 => {
                let at = rng.below(n);
                let b = *rng.pick(b"\n \"$[]{}=,.-0e#\\\x00\xff");
                data[at] = b;
                done.push(format!("byte {at} -> {b:#04x}"));
            }
            8 => {
                let at = rng.below(n + 1);
                data.truncate(at);
                done.push(format!("truncate at byte {at}"));
            }
            9..=13 => {
                let mut lines = split_lines(data);
                let (i, j) = (rng.below(lines.len()), rng.below(lines.len()));
                match op {
                    9 => {
                        lines.remove(i);
                        done.push(format!("delete line {}", i + 1));
                    }
                    10 => {
                        let copy = lines[i].clone();
                        lines.insert(i, copy);
                        done.push(format!("duplicate line {}", i + 1));
                    }
                    11 => {
                        lines.swap(i, j);
                        done.push(format!("swap lines {} and {}", i + 1, j + 1));
                    }
                    12 => {
                        let copy = lines[i].clone();
                        lines.insert(j, copy);
                        done.push(format!("copy line {} before line {}", i + 1, j + 1));
                    }
                    _ => {
                        let secs = sections(&lines, toml);
                        if secs.is_empty() {
                            continue;
                        }
                        let (a, b) = *rng.pick(&secs);
                        let copy: Vec<Vec<u8>> = lines[a..b].to_vec();
                        if rng.below(2) == 0 {
                            lines.splice(b..b, copy);
                            done.push(format!("duplicate the section of lines {}..{}", a + 1, b));
                        } else {
                            lines.drain(a..b);
                            done.push(format!("delete the section of lines {}..{}", a + 1, b));
                        }
                    }
                }
                *data = join_lines(&lines);
            }
            _ => {
                // A line of the file replaced by garbage of the file's own vocabulary.
                let mut lines = split_lines(data);
                let i = rng.below(lines.len());
                let words: Vec<&str> = if toml {
                    vec!["x = 1", "[body]", "[[bodies]]", "= =", "kind = 3", "\"", "[", "a.b.c = {", "format = 2"]
                } else {
                    vec!["$Nodes", "$EndNodes", "$Elements", "0 0 0", "1 2 3 4", "-1 -1 -1 -1", "$End", "\""]
                };
                let w = *rng.pick(&words);
                lines[i] = w.as_bytes().to_vec();
                done.push(format!("line {} -> `{w}`", i + 1));
                *data = join_lines(&lines);
            }
        }
    }
    done.join("; ")
}

// ---------------------------------------------------------------------------------------
// Inputs

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The committed files under `dirs` ending in `ext`, sorted.
fn committed(dirs: &[&str], ext: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for d in dirs {
        for entry in std::fs::read_dir(root().join(d)).expect("a committed folder").flatten() {
            let p = entry.path();
            if p.extension().is_some_and(|e| e == ext) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

fn short(p: &Path) -> String {
    p.strip_prefix(root()).unwrap_or(p).display().to_string()
}

fn scratch_dir(what: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("thermoflex-fuzz-{what}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

// ---------------------------------------------------------------------------------------
// Gmsh

#[test]
fn gmsh_reader_survives_mutated_meshes() {
    let meshes = committed(&["tests/data", "scenes", "examples"], "msh");
    assert!(meshes.len() >= 2, "the committed meshes are found: {meshes:?}");
    let dir = scratch_dir("gmsh");
    let mut c = Campaign::new("gmsh");
    let per_mesh = GMSH_CASES * scale() / meshes.len();
    for (m, path) in meshes.iter().enumerate() {
        let original = std::fs::read(path).expect("readable");
        let name = format!("case_{m}.msh");
        for k in 0..per_mesh {
            if !wanted(k) {
                continue;
            }
            let mut rng = Rng(seed(0x6d5f, m, k));
            let mut data = original.clone();
            let what = mutate_text(&mut rng, &mut data, false);
            let label = format!("{} case {k}: {what}", short(path));
            std::fs::write(dir.join(&name), &data).expect("a scratch file");
            c.case(&label, || match build_mesh(&MeshSource::Gmsh { path: name.clone() }, &dir) {
                Ok(_) => Ok(()),
                Err(e) if e.to_string().contains(&name) => Ok(()),
                Err(e) => Err(format!("the error does not name the file: {e}")),
            });
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    c.finish();
}

// ---------------------------------------------------------------------------------------
// Scenes

/// A path into a TOML tree.
#[derive(Clone, Debug)]
enum Seg {
    Key(String),
    Index(usize),
}

fn paths(v: &toml::Value, at: &mut Vec<Seg>, out: &mut Vec<Vec<Seg>>) {
    match v {
        toml::Value::Table(t) => {
            for (k, x) in t {
                at.push(Seg::Key(k.clone()));
                out.push(at.clone());
                paths(x, at, out);
                at.pop();
            }
        }
        toml::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                at.push(Seg::Index(i));
                out.push(at.clone());
                paths(x, at, out);
                at.pop();
            }
        }
        _ => {}
    }
}

fn child<'a>(v: &'a mut toml::Value, s: &Seg) -> Option<&'a mut toml::Value> {
    match (v, s) {
        (toml::Value::Table(t), Seg::Key(k)) => t.get_mut(k),
        (toml::Value::Array(a), Seg::Index(i)) => a.get_mut(*i),
        _ => None,
    }
}

fn at_path<'a>(mut v: &'a toml::Value, path: &[Seg]) -> Option<&'a toml::Value> {
    for s in path {
        v = match (v, s) {
            (toml::Value::Table(t), Seg::Key(k)) => t.get(k)?,
            (toml::Value::Array(a), Seg::Index(i)) => a.get(*i)?,
            _ => return None,
        };
    }
    Some(v)
}

fn show(path: &[Seg]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Seg::Key(k) if s.is_empty() => s.push_str(k),
            Seg::Key(k) => s.push_str(&format!(".{k}")),
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// Written as 18446744073709551615 once the tree is text: a TOML value cannot hold it, but
/// the reader takes it for a `usize`.
const U64_MAX_STAND_IN: i64 = i64::MIN + 7;

fn hostile_toml(rng: &mut Rng, like: &toml::Value) -> toml::Value {
    use toml::Value as V;
    let numbers = [
        V::Integer(-1),
        V::Integer(0),
        V::Integer(1),
        V::Integer(2),
        V::Integer(1_000_000_000_000_000),
        V::Integer(4_294_967_296),
        V::Integer(i64::MAX),
        V::Integer(i64::MIN),
        V::Integer(U64_MAX_STAND_IN),
        V::Float(f64::NAN),
        V::Float(f64::INFINITY),
        V::Float(f64::NEG_INFINITY),
        V::Float(-0.0),
        V::Float(1e15),
        V::Float(1e30),
        V::Float(-1e30),
        V::Float(1e308),
        V::Float(f64::MAX),
        V::Float(5e-324),
    ];
    let others = [
        V::String(String::new()),
        V::String("x".into()),
        V::String("ground.origin".into()),
        V::Boolean(true),
        V::Array(Vec::new()),
        V::Array(vec![V::Float(f64::NAN); 3]),
        V::Table(toml::Table::new()),
    ];
    // Mostly a hostile number where there was a number, else anything.
    match like {
        V::Integer(_) | V::Float(_) if rng.below(4) != 0 => rng.pick(&numbers).clone(),
        _ if rng.below(2) == 0 => rng.pick(&numbers).clone(),
        _ => rng.pick(&others).clone(),
    }
}

/// One to three mutations of the parsed tree of a TOML text, written back as TOML.
fn mutate_toml(rng: &mut Rng, text: &str) -> Option<(String, String)> {
    let mut root = toml::Value::Table(toml::from_str::<toml::Table>(text).ok()?);
    let mut done = Vec::new();
    for _ in 0..1 + rng.below(3) {
        let mut all = Vec::new();
        paths(&root, &mut Vec::new(), &mut all);
        if all.is_empty() {
            break;
        }
        // Half the time an integer: counts, sizes and indices are where overflows hide.
        let ints: Vec<Vec<Seg>> =
            all.iter().filter(|p| at_path(&root, p).is_some_and(|v| v.is_integer())).cloned().collect();
        let path = if !ints.is_empty() && rng.below(2) == 0 { rng.pick(&ints) } else { rng.pick(&all) }.clone();
        let (last, parent_path) = path.split_last()?;
        let mut parent = &mut root;
        for s in parent_path {
            parent = child(parent, s)?;
        }
        match (rng.below(6), &mut *parent, last) {
            (0, toml::Value::Table(t), Seg::Key(k)) => {
                t.remove(k);
                done.push(format!("remove `{}`", show(&path)));
            }
            (0, toml::Value::Array(a), Seg::Index(i)) => {
                a.remove(*i);
                done.push(format!("remove `{}`", show(&path)));
            }
            (1, toml::Value::Array(a), Seg::Index(i)) => {
                let copy = a[*i].clone();
                a.insert(*i, copy);
                done.push(format!("duplicate `{}`", show(&path)));
            }
            (2, toml::Value::Table(t), _) => {
                t.insert("unknown_key".into(), toml::Value::Integer(1));
                done.push(format!("add unknown_key next to `{}`", show(&path)));
            }
            (_, p, s) => {
                let slot = child(p, s)?;
                let new = hostile_toml(rng, slot);
                done.push(format!("`{}` = {new}", show(&path)));
                *slot = new;
            }
        }
    }
    let toml::Value::Table(t) = root else { return None };
    let text = toml::to_string(&t).ok()?.replace(&U64_MAX_STAND_IN.to_string(), &u64::MAX.to_string());
    Some((text, done.join("; ").replace(&U64_MAX_STAND_IN.to_string(), &u64::MAX.to_string())))
}

#[test]
fn scene_loader_survives_mutated_scenes() {
    let scenes = committed(&["scenes", "tests/data"], "toml");
    assert!(scenes.len() >= 10, "the committed scenes are found: {scenes:?}");
    let dir = scratch_dir("scene");
    let mut c = Campaign::new("scene");
    let per_scene = SCENE_CASES * scale() / scenes.len();
    for (s, path) in scenes.iter().enumerate() {
        let original = std::fs::read_to_string(path).expect("readable");
        let origin = short(path);
        for k in 0..per_scene {
            if !wanted(k) {
                continue;
            }
            let mut rng = Rng(seed(0x5c3e, s, k));
            // Half the cases mutate the parsed tree (well-formed TOML, bad values), half
            // the text.
            let tree = if rng.below(2) == 0 { mutate_toml(&mut rng, &original) } else { None };
            let (text, what) = match tree {
                Some((text, what)) => (text, format!("tree: {what}")),
                None => {
                    let mut data = original.clone().into_bytes();
                    let what = mutate_text(&mut rng, &mut data, true);
                    (String::from_utf8_lossy(&data).into_owned(), format!("text: {what}"))
                }
            };
            let label = format!("{origin} case {k}: {what}");
            if k % 8 == 0 {
                // Through the file, as `simulate` reads it: a format-1 scene's Gmsh path is
                // checked against the scene's folder too.
                let file = dir.join(path.file_name().expect("a file name"));
                std::fs::write(&file, &text).expect("a scratch file");
                c.case(&label, || match load_any(&file) {
                    Ok((scene, _)) => derived(&scene),
                    Err(e) if e.to_string().contains(&file.display().to_string()) => Ok(()),
                    Err(e) => Err(format!("the error does not name the scene: {e}")),
                });
            } else {
                c.case(&label, || load_scene(&text, &origin));
            }
        }
    }
    // Nesting and key depth the parser must bound (a recursion without a limit would
    // overflow the stack: an abort).
    let deep = 100_000;
    let bombs = [
        ("nested arrays", format!("a = {}{}", "[".repeat(deep), "]".repeat(deep))),
        ("nested inline tables", format!("a = {}1{}", "{ b = ".repeat(deep), " }".repeat(deep))),
        ("a long dotted key", format!("a{} = 1", ".a".repeat(deep))),
        ("a long table header", format!("[a{}]", ".a".repeat(deep))),
        ("a long array", format!("name = \"x\"\na = [{}]", "1, ".repeat(deep))),
    ];
    for (what, text) in bombs {
        c.case(what, || load_scene(&text, "bomb.toml"));
    }
    let _ = std::fs::remove_dir_all(&dir);
    c.finish();
}

/// A scene through `simulate`'s loader and what the commands derive from it before any
/// work; `Err` when a refusal does not name the scene.
fn load_scene(text: &str, origin: &str) -> Result<(), String> {
    match any_from_toml_str(text, origin) {
        Ok(scene) => derived(&scene),
        Err(e) if e.to_string().contains(origin) => Ok(()),
        Err(e) => Err(format!("the error does not name the scene: {e}")),
    }
}

/// What the commands derive from a loaded scene before any work.
fn derived(scene: &SceneFile) -> Result<(), String> {
    match scene {
        SceneFile::Single(scene) => {
            let _ = (scene.thermal_time_scales(), scene.body_input());
        }
        SceneFile::System(system) => {
            for i in 0..system.bodies.len() {
                if let Some(scene) = system.body_scene(i) {
                    let _ = (scene.thermal_time_scales(), scene.body_input());
                }
            }
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Body files

/// The header of the body file around `payload`, with its length and CRC right, so that
/// the decoder, not the CRC, meets the mutation.
fn with_header(payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(file::HEADER_LEN + payload.len());
    out.extend_from_slice(&file::MAGIC);
    out.extend_from_slice(&file::FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(payload).to_le_bytes());
    out.extend_from_slice(payload);
    out
}

fn json_paths(v: &serde_json::Value, at: &mut Vec<Seg>, out: &mut Vec<Vec<Seg>>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                at.push(Seg::Key(k.clone()));
                out.push(at.clone());
                json_paths(x, at, out);
                at.pop();
            }
        }
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                at.push(Seg::Index(i));
                out.push(at.clone());
                json_paths(x, at, out);
                at.pop();
            }
        }
        _ => {}
    }
}

fn json_at<'a>(mut v: &'a serde_json::Value, path: &[Seg]) -> Option<&'a serde_json::Value> {
    for s in path {
        v = match s {
            Seg::Key(k) => v.get(k)?,
            Seg::Index(i) => v.get(*i)?,
        };
    }
    Some(v)
}

fn json_child<'a>(v: &'a mut serde_json::Value, s: &Seg) -> Option<&'a mut serde_json::Value> {
    match (v, s) {
        (serde_json::Value::Object(m), Seg::Key(k)) => m.get_mut(k),
        (serde_json::Value::Array(a), Seg::Index(i)) => a.get_mut(*i),
        _ => None,
    }
}

/// One to three mutations of the payload's tree (decoded generically), encoded again.
fn mutate_payload_tree(rng: &mut Rng, tree: &serde_json::Value) -> Option<(Vec<u8>, String)> {
    use serde_json::{Value as V, json};
    let mut root = tree.clone();
    let mut done = Vec::new();
    for _ in 0..1 + rng.below(3) {
        let mut all = Vec::new();
        json_paths(&root, &mut Vec::new(), &mut all);
        if all.is_empty() {
            break;
        }
        // Half the time an integer: counts, dimensions and indices.
        let ints: Vec<Vec<Seg>> =
            all.iter().filter(|p| json_at(&root, p).is_some_and(|v| v.is_u64())).cloned().collect();
        let path = if !ints.is_empty() && rng.below(2) == 0 { rng.pick(&ints) } else { rng.pick(&all) }.clone();
        let (last, parent_path) = path.split_last()?;
        let mut parent = &mut root;
        for s in parent_path {
            parent = json_child(parent, s)?;
        }
        match (rng.below(6), &mut *parent, last) {
            (0, V::Object(m), Seg::Key(k)) => {
                m.remove(k);
                done.push(format!("remove `{}`", show(&path)));
            }
            (0, V::Array(a), Seg::Index(i)) => {
                a.remove(*i);
                done.push(format!("remove `{}`", show(&path)));
            }
            (1, V::Array(a), Seg::Index(i)) => {
                let copy = a[*i].clone();
                a.insert(*i, copy);
                done.push(format!("duplicate `{}`", show(&path)));
            }
            (_, p, s) => {
                let slot = json_child(p, s)?;
                let new = rng
                    .pick(&[
                        json!(u64::MAX),
                        json!(u64::MAX / 2),
                        json!(1u64 << 32),
                        json!(1u64 << 33),
                        json!(i64::MIN),
                        json!(-1),
                        json!(0),
                        json!(1),
                        json!(3),
                        json!(1e300),
                        json!(-0.0),
                        json!(""),
                        json!(true),
                        json!([]),
                        json!({}),
                        V::Null,
                    ])
                    .clone();
                done.push(format!("`{}` = {new}", show(&path)));
                *slot = new;
            }
        }
    }
    Some((rmp_serde::to_vec(&root).ok()?, done.join("; ")))
}

/// MessagePack heads that announce far more than any file holds, and odd scalars.
const HOSTILE_MSGPACK: [&[u8]; 9] = [
    &[0xdd, 0xff, 0xff, 0xff, 0xff],                         // array of 4 Gi elements
    &[0xdf, 0xff, 0xff, 0xff, 0xff],                         // map of 4 Gi entries
    &[0xdb, 0xff, 0xff, 0xff, 0xff],                         // string of 4 GiB
    &[0xc6, 0xff, 0xff, 0xff, 0xff],                         // binary of 4 GiB
    &[0xcf, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff], // u64::MAX
    &[0xd3, 0x80, 0, 0, 0, 0, 0, 0, 0],                      // i64::MIN
    &[0xcb, 0x7f, 0xf8, 0, 0, 0, 0, 0, 0],                   // NaN
    &[0xcb, 0x7f, 0xf0, 0, 0, 0, 0, 0, 0],                   // inf
    &[0xc1],                                                 // never used
];

#[test]
fn body_file_loader_survives_mutated_files() {
    let body = crate::reduction_file::body();
    let original = file::to_bytes(&body);
    let payload = original[file::HEADER_LEN..].to_vec();
    let tree: serde_json::Value = rmp_serde::from_slice(&payload).expect("the payload decodes generically");
    let mut c = Campaign::new("body file");
    for k in 0..BODY_CASES * scale() {
        if !wanted(k) {
            continue;
        }
        let mut rng = Rng(seed(0xb0d7, 0, k));
        let (bytes, what) = match rng.below(8) {
            // Raw mutations of the whole file: the header checks meet them.
            0 => {
                let mut data = original.clone();
                let what = mutate_text(&mut rng, &mut data, false);
                (data, format!("raw: {what}"))
            }
            // Bytes of the payload (header fixed up).
            1..=2 => {
                let mut data = payload.clone();
                let mut done = Vec::new();
                for _ in 0..1 + rng.below(3) {
                    if data.is_empty() {
                        break;
                    }
                    let at = rng.below(data.len());
                    match rng.below(4) {
                        0 => {
                            let bit = rng.below(8);
                            data[at] ^= 1 << bit;
                            done.push(format!("flip bit {bit} of payload byte {at}"));
                        }
                        1 => {
                            data.truncate(at);
                            done.push(format!("truncate the payload at {at}"));
                        }
                        _ => {
                            let h = rng.below(HOSTILE_MSGPACK.len());
                            let end = (at + HOSTILE_MSGPACK[h].len()).min(data.len());
                            data.splice(at..end, HOSTILE_MSGPACK[h].iter().copied());
                            done.push(format!("payload bytes at {at} -> hostile head {h}"));
                        }
                    }
                }
                (with_header(&data), format!("payload: {}", done.join("; ")))
            }
            // The payload's tree (well-formed MessagePack, bad values).
            _ => match mutate_payload_tree(&mut rng, &tree) {
                Some((p, what)) => (with_header(&p), format!("tree: {what}")),
                None => continue,
            },
        };
        let label = format!("case {k}: {what}");
        c.case(&label, || match file::from_bytes(&bytes) {
            // A body that loads is checked as every user of a loaded body checks it.
            Ok(rb) => {
                let _ = thermoflex::body::FreeBody::new(&rb);
                Ok(())
            }
            Err(e) if e.to_string().contains("<bytes>") => Ok(()),
            Err(e) => Err(format!("the error does not name the file: {e}")),
        });
    }
    c.finish();
}
