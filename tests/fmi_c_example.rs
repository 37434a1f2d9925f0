//! examples/c/main.c builds against include/thermoflex.h with `cc -Werror`, links the cdylib,
//! runs the default scene's rod through Model Exchange (free translation against the closed
//! form) and Co-Simulation (heated band: the rod lengthens), the program's exit status
//! telling; under valgrind too when it is installed.

use crate::fmi_common;

use std::path::Path;
use std::process::Command;
use thermoflex::fmi::package::{find_library, package};

#[test]
fn c_program_runs_the_fmu() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let lib = find_library().expect("libthermoflex.so next to the test binary");
    let lib_dir = lib.parent().unwrap();
    let tmp = std::env::temp_dir().join(format!("thermoflex-c-example-{}", std::process::id()));
    let res = tmp.join("res");
    let unpacked = tmp.join("fmu");
    fmi_common::write_default_resources(&res);
    let fmu = tmp.join("t.fmu");
    package(&res, &lib, "slider_crank_heated", &fmu, thermoflex::fmi::FmiVersion::V2).unwrap();
    zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap().extract(&unpacked).unwrap();

    let exe = tmp.join("fmi_c_example");
    let cc = Command::new("cc")
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-I"])
        .arg(root.join("include"))
        .arg(root.join("examples/c/main.c"))
        .arg("-L")
        .arg(lib_dir)
        .arg("-lthermoflex")
        .arg(format!("-Wl,-rpath,{}", lib_dir.display()))
        .args(["-lm", "-o"])
        .arg(&exe)
        .output()
        .expect("cc runs");
    assert!(cc.status.success(), "cc failed:\n{}", String::from_utf8_lossy(&cc.stderr));

    let run = Command::new(&exe).arg(&unpacked).output().unwrap();
    let out = String::from_utf8_lossy(&run.stdout);
    println!("{out}");
    assert!(run.status.success() && out.contains("all checks passed"), "C example failed:\n{out}");

    if Command::new("valgrind").arg("--version").output().is_ok() {
        let vg = Command::new("valgrind")
            .args(["--error-exitcode=1", "--leak-check=full", "--errors-for-leak-kinds=definite", "-q"])
            .arg(&exe)
            .arg(&unpacked)
            .output()
            .unwrap();
        assert!(vg.status.success(), "valgrind reports errors:\n{}", String::from_utf8_lossy(&vg.stderr));
    } else {
        println!("valgrind not installed: memory check skipped");
    }
    let _ = std::fs::remove_dir_all(&tmp);
}
