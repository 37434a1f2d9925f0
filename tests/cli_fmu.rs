//! `thermoflex fmu` end to end: `--fmi-version 3` writes an FMI 3.0 FMU (model description,
//! library under the FMI 3 platform folder, the reduced body), the default stays FMI 2.0, and
//! an unknown version is refused with a message; the library is found where `cargo run`
//! leaves it (only in `target/<profile>/deps/`), and its absence is reported with what to do.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

fn temp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("cli_fmu_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// Run `thermoflex fmu` with `args`, return the archive's entry names and its model description.
fn fmu(out: &Path, args: &[&str]) -> (Vec<String>, String) {
    let run = Command::new(env!("CARGO_BIN_EXE_thermoflex"))
        .arg("fmu")
        .args(args)
        .arg("-o")
        .arg(out)
        .output()
        .expect("run thermoflex");
    assert!(run.status.success(), "fmu failed: {}", String::from_utf8_lossy(&run.stderr));
    let mut zip = zip::ZipArchive::new(std::fs::File::open(out).expect("the FMU")).expect("a zip archive");
    let names: Vec<String> = zip.file_names().map(str::to_string).collect();
    let mut xml = String::new();
    zip.by_name("modelDescription.xml").expect("modelDescription.xml").read_to_string(&mut xml).unwrap();
    (names, xml)
}

#[test]
fn fmi3_and_fmi2_archives() {
    let dir = temp_dir("versions");
    let (names, xml) = fmu(&dir.join("rod3.fmu"), &["--fmi-version", "3"]);
    assert!(xml.contains(r#"fmiVersion="3.0""#) && xml.contains("instantiationToken="), "{}", &xml[..300]);
    assert!(names.iter().any(|n| n == "binaries/x86_64-linux/thermoflex.so"), "{names:?}");
    assert!(names.iter().any(|n| n == "resources/body.tfbody"), "{names:?}");
    let (names, xml) = fmu(&dir.join("rod2.fmu"), &[]);
    assert!(xml.contains(r#"fmiVersion="2.0""#));
    assert!(names.iter().any(|n| n == "binaries/linux64/thermoflex.so"), "{names:?}");

    let bad = Command::new(env!("CARGO_BIN_EXE_thermoflex"))
        .args(["fmu", "--fmi-version", "4", "-o"])
        .arg(dir.join("x.fmu"))
        .output()
        .expect("run thermoflex");
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("give 2 or 3"), "{err}");
}

/// A copy of the built binary at `root/target/debug/thermoflex` and, when `with_lib` names a
/// folder under `target/debug` ("." or "deps"), the cdylib there only: the layout a fresh
/// clone has after `cargo run -- simulate` (the library only in deps/) and the one with no
/// library at all. Returns the binary's path.
fn layout(root: &Path, with_lib: Option<&str>) -> PathBuf {
    let debug = root.join("target/debug");
    std::fs::create_dir_all(debug.join("deps")).unwrap();
    let exe = debug.join("thermoflex");
    std::fs::copy(env!("CARGO_BIN_EXE_thermoflex"), &exe).unwrap();
    if let Some(dir) = with_lib {
        let lib = thermoflex::fmi::package::find_library().expect("libthermoflex.so built with the tests");
        std::fs::copy(lib, debug.join(dir).join("libthermoflex.so")).unwrap();
    }
    exe
}

#[test]
fn library_found_in_deps_after_cargo_run_and_missing_one_explained() {
    let dir = temp_dir("library");
    let run =
        |exe: &Path, out: &Path| Command::new(exe).arg("fmu").arg("-o").arg(out).output().expect("run thermoflex");

    let exe = layout(&dir.join("deps_only"), Some("deps"));
    let out = dir.join("deps_only.fmu");
    let r = run(&exe, &out);
    let stdout = String::from_utf8_lossy(&r.stdout);
    assert!(r.status.success(), "fmu failed: {}", String::from_utf8_lossy(&r.stderr));
    assert!(stdout.contains("target/debug/deps/libthermoflex.so"), "{stdout}");
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&out).expect("the FMU")).expect("a zip archive");
    let mut packaged = Vec::new();
    zip.by_name("binaries/linux64/thermoflex.so").expect("the library in the FMU").read_to_end(&mut packaged).unwrap();
    let lib = std::fs::read(dir.join("deps_only/target/debug/deps/libthermoflex.so")).unwrap();
    assert!(packaged == lib, "the FMU carries another library than the one in deps/");

    let exe = layout(&dir.join("none"), None);
    let r = run(&exe, &dir.join("none.fmu"));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success() && !dir.join("none.fmu").exists());
    let searched = dir.join("none/target/debug");
    for want in [
        searched.join("libthermoflex.so").display().to_string(),
        searched.join("deps/libthermoflex.so").display().to_string(),
        "cargo build --release".into(),
        "--library".into(),
    ] {
        assert!(err.contains(&want), "the error lacks {want:?}: {err}");
    }
}
