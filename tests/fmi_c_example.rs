//! examples/c/main.c builds against include/thermoflex.h with `cc -Werror`, links the cdylib,
//! runs the default scene's rod through Model Exchange (free translation against the closed
//! form) and Co-Simulation (heated band: the rod lengthens), the program's exit status
//! telling; under valgrind too when it is installed. examples/c/misuse.c frees instances
//! twice and passes freed and foreign handles (FMI 2 and FMI 3): every such call must return
//! the error status, and valgrind must find no invalid read or write.

use crate::fmi_common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use thermoflex::fmi::FmiVersion;
use thermoflex::fmi::package::{find_library, package};

/// A scratch directory with the default rod packaged and unpacked as FMI 2 (`fmu2/`) and
/// FMI 3 (`fmu3/`), and the library's folder.
fn unpacked_fmus(tag: &str) -> (PathBuf, PathBuf) {
    let lib = find_library().expect("libthermoflex.so next to the test binary");
    let tmp = std::env::temp_dir().join(format!("thermoflex-c-{tag}-{}", std::process::id()));
    let res = tmp.join("res");
    fmi_common::write_default_resources(&res);
    for (v, dir) in [(FmiVersion::V2, "fmu2"), (FmiVersion::V3, "fmu3")] {
        let fmu = tmp.join(format!("{dir}.fmu"));
        package(&res, &lib, "slider_crank_heated", &fmu, v).unwrap();
        zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap().extract(tmp.join(dir)).unwrap();
    }
    (tmp, lib)
}

/// Compile examples/c/`source` into `exe` against the header and the library.
fn compile(source: &str, lib: &Path, exe: &Path) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let lib_dir = lib.parent().unwrap();
    let cc = Command::new("cc")
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-I"])
        .arg(root.join("include"))
        .arg(root.join("examples/c").join(source))
        .arg("-L")
        .arg(lib_dir)
        .arg("-lthermoflex")
        .arg(format!("-Wl,-rpath,{}", lib_dir.display()))
        .args(["-lm", "-o"])
        .arg(exe)
        .output()
        .expect("cc runs");
    assert!(cc.status.success(), "cc {source} failed:\n{}", String::from_utf8_lossy(&cc.stderr));
}

/// `program` set to load the library in `lib`'s folder. cargo test puts `target/<profile>`
/// first on LD_LIBRARY_PATH, which overrides the executable's run path: without this the
/// program would load a `libthermoflex.so` left there by an earlier `cargo build`, not the
/// library under test.
fn with_library(program: &str, lib: &Path) -> Command {
    let mut c = Command::new(program);
    c.env("LD_LIBRARY_PATH", lib.parent().unwrap());
    c
}

/// Run `exe args` under valgrind (errors and definite leaks make it fail), or `None` with a
/// printed reason when valgrind is not installed.
fn valgrind(exe: &Path, args: &[&Path], lib: &Path) -> Option<Output> {
    if Command::new("valgrind").arg("--version").output().is_err() {
        println!("valgrind not installed: memory check skipped");
        return None;
    }
    let out = with_library("valgrind", lib)
        .args(["--error-exitcode=1", "--leak-check=full", "--errors-for-leak-kinds=definite", "-q"])
        .arg(exe)
        .args(args)
        .output()
        .unwrap();
    Some(out)
}

#[test]
fn c_program_runs_the_fmu() {
    let (tmp, lib) = unpacked_fmus("example");
    let unpacked = tmp.join("fmu2");
    let exe = tmp.join("fmi_c_example");
    compile("main.c", &lib, &exe);

    let run = with_library(exe.to_str().unwrap(), &lib).arg(&unpacked).output().unwrap();
    let out = String::from_utf8_lossy(&run.stdout);
    println!("{out}");
    assert!(run.status.success() && out.contains("all checks passed"), "C example failed:\n{out}");

    if let Some(vg) = valgrind(&exe, &[&unpacked], &lib) {
        assert!(vg.status.success(), "valgrind reports errors:\n{}", String::from_utf8_lossy(&vg.stderr));
    }
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn c_misuse_of_handles_is_refused_cleanly() {
    let (tmp, lib) = unpacked_fmus("misuse");
    let exe = tmp.join("fmi_c_misuse");
    compile("misuse.c", &lib, &exe);
    let args = [tmp.join("fmu2"), tmp.join("fmu3")];
    let args: Vec<&Path> = args.iter().map(PathBuf::as_path).collect();

    let run = with_library(exe.to_str().unwrap(), &lib).args(&args).output().unwrap();
    let out = String::from_utf8_lossy(&run.stdout);
    println!("{out}");
    assert!(run.status.success() && out.contains("all checks passed"), "C misuse program failed:\n{out}");
    assert!(!out.contains("FAIL"), "{out}");

    if let Some(vg) = valgrind(&exe, &args, &lib) {
        let stdout = String::from_utf8_lossy(&vg.stdout);
        assert!(
            vg.status.success() && stdout.contains("all checks passed"),
            "under valgrind:\n{stdout}\n{}",
            String::from_utf8_lossy(&vg.stderr)
        );
        assert!(vg.stderr.is_empty(), "valgrind -q reports:\n{}", String::from_utf8_lossy(&vg.stderr));
    }
    let _ = std::fs::remove_dir_all(&tmp);
}
