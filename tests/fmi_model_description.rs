//! modelDescription/modelDescription.xml is the default scene's generated model description:
//! regenerate it from the built-in default scene and fail if the committed copy differs.
//! The GUID is a content hash of the reduced body, so this also fails when the reduction's
//! numbers change.

use crate::fmi_common;

use thermoflex::fmi::package::model_description_of;

#[test]
fn committed_model_description_is_current() {
    let xml = model_description_of(fmi_common::default_body(), &thermoflex::scene::default_scene().name).unwrap();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription/modelDescription.xml");
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    // Structure, names, causalities and dependencies must match exactly; the GUID (a hash
    // of the body's bits) and real-valued start/nominal values only to 6 significant
    // digits, since the last bits of a reduction may differ between machines and builds.
    if normalize(&committed) != normalize(&xml) {
        let fresh = std::env::temp_dir().join(format!("thermoflex-modelDescription-{}.xml", std::process::id()));
        let _ = std::fs::write(&fresh, &xml);
        panic!(
            "{} is stale (the fresh one is at {}). Regenerate it with\n    cargo run -- fmu -o /tmp/default.fmu --write-model-description modelDescription/modelDescription.xml",
            path.display(),
            fresh.display()
        );
    }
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
        let is_real = value.contains(['.', 'e', 'E']) && value.parse::<f64>().is_ok();
        if out.ends_with("guid=\"") {
            out.push('*');
        } else if is_real {
            out.push_str(&format!("{:.5e}", value.parse::<f64>().unwrap()));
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
    let a = model_description_of(body, "x").unwrap();
    assert_eq!(a, model_description_of(body, "x").unwrap());
    let mut other = body.clone();
    other.k_ff[(0, 0)] *= 1.0 + 1e-12;
    let guid = |xml: &str| xml.split("guid=\"").nth(1).unwrap().split('"').next().unwrap().to_string();
    assert_ne!(guid(&a), guid(&model_description_of(&other, "x").unwrap()));
}
