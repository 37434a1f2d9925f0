//! modelDescription/modelDescription.xml (FMI 2.0) and modelDescription/fmi3/modelDescription.xml
//! (FMI 3.0) are the default scene's generated model descriptions: regenerate them from the
//! built-in default scene and fail if a committed copy differs.
//! The GUID is a content hash of the reduced body, so this also fails when the reduction's
//! numbers change.

use crate::fmi_common;

use thermoflex::fmi::FmiVersion;
use thermoflex::fmi::package::model_description_of;

fn check_committed(version: FmiVersion, file: &str, flag: &str) {
    let xml =
        model_description_of(fmi_common::default_body(), &thermoflex::scene::default_scene().name, version).unwrap();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    // Structure, names, causalities and dependencies must match exactly; the GUID (a hash
    // of the body's bits) and real-valued start/nominal values only to 6 significant
    // digits, since the last bits of a reduction may differ between machines and builds.
    if normalize(&committed) != normalize(&xml) {
        let fresh = std::env::temp_dir().join(format!(
            "thermoflex-modelDescription-{}-{}.xml",
            version.number(),
            std::process::id()
        ));
        let _ = std::fs::write(&fresh, &xml);
        panic!(
            "{} is stale (the fresh one is at {}). Regenerate it with\n    cargo run -- fmu{flag} -o /tmp/default.fmu --write-model-description {file}",
            path.display(),
            fresh.display()
        );
    }
}

#[test]
fn committed_model_description_is_current() {
    check_committed(FmiVersion::V2, "modelDescription/modelDescription.xml", "");
}

#[test]
fn committed_fmi3_model_description_is_current() {
    check_committed(FmiVersion::V3, "modelDescription/fmi3/modelDescription.xml", " --fmi-version 3");
}

/// The XML with the GUID blanked and every real-valued attribute rounded to 6 digits.
fn normalize(xml: &str) -> String {
    let mut out = String::with_capacity(xml.len());
    let mut rest = xml;
    while let Some(i) = rest.find("=\"") {
        out.push_str(&rest[..i + 2]);
        rest = &rest[i + 2..];
        let j = rest.find('"').unwrap_or(rest.len());
        let value = &rest[..j];
        // A real, or a list of reals (FMI 3 array start values).
        let tokens: Vec<&str> = value.split(' ').collect();
        let is_real = value.contains(['.', 'e', 'E']) && tokens.iter().all(|t| t.parse::<f64>().is_ok());
        if out.ends_with("guid=\"") || out.ends_with("instantiationToken=\"") {
            out.push('*');
        } else if is_real {
            let rounded: Vec<String> = tokens.iter().map(|t| format!("{:.5e}", t.parse::<f64>().unwrap())).collect();
            out.push_str(&rounded.join(" "));
        } else {
            out.push_str(value);
        }
        rest = &rest[j..];
    }
    out.push_str(rest);
    out
}

#[test]
fn guid_is_deterministic_and_content_addressed() {
    let body = fmi_common::default_body();
    let a = model_description_of(body, "x", FmiVersion::V2).unwrap();
    assert_eq!(a, model_description_of(body, "x", FmiVersion::V2).unwrap());
    let mut other = body.clone();
    other.k_ff[(0, 0)] *= 1.0 + 1e-12;
    let guid = |xml: &str| xml.split("guid=\"").nth(1).unwrap().split('"').next().unwrap().to_string();
    assert_ne!(guid(&a), guid(&model_description_of(&other, "x", FmiVersion::V2).unwrap()));
    // The FMI 3 instantiation token is the same content hash.
    let b = model_description_of(body, "x", FmiVersion::V3).unwrap();
    assert!(b.contains(&format!("instantiationToken=\"{}\"", guid(&a))));
}
