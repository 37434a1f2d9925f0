//! `thermoflex fmu` end to end: `--fmi-version 3` writes an FMI 3.0 FMU (model description,
//! library under the FMI 3 platform folder, the reduced body), the default stays FMI 2.0, and
//! an unknown version is refused with a message.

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
