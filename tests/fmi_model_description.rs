//! modelDescription/modelDescription.xml (FMI 2.0) and modelDescription/fmi3/modelDescription.xml
//! (FMI 3.0) are the default scene's generated model descriptions: regenerate them from the
//! built-in default scene and fail if a committed copy differs.
//! The GUID is a content hash of the reduced body, so this also fails when the reduction's
//! numbers change. `generationDateAndTime` differs per generation: it is compared as "a UTC
//! ISO 8601 time" in both, every other attribute exactly (reals to 6 digits).

use crate::fmi_common;

use thermoflex::fmi::FmiVersion;
use thermoflex::fmi::package::model_description_of;

fn check_committed(version: FmiVersion, file: &str, flag: &str) {
    let xml =
        model_description_of(fmi_common::default_body(), &thermoflex::scene::default_scene().name, version).unwrap();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    for (which, text) in [("committed", &committed), ("generated", &xml)] {
        let t = attribute(text, "generationDateAndTime");
        assert!(is_iso8601_utc(&t), "{which} {file}: generationDateAndTime {t:?} is not YYYY-MM-DDThh:mm:ssZ");
    }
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

/// The value of the first attribute `name` (empty when absent).
fn attribute(xml: &str, name: &str) -> String {
    let key = format!(" {name}=\"");
    xml.split(&key).nth(1).and_then(|r| r.split('"').next()).unwrap_or("").to_string()
}

/// `YYYY-MM-DDThh:mm:ssZ` with a plausible month, day and time.
fn is_iso8601_utc(t: &str) -> bool {
    let b = t.as_bytes();
    let num = |r: std::ops::Range<usize>| t.get(r).and_then(|s| s.parse::<u32>().ok());
    b.len() == 20
        && (b[4], b[7], b[10], b[13], b[16], b[19]) == (b'-', b'-', b'T', b':', b':', b'Z')
        && num(0..4).is_some()
        && num(5..7).is_some_and(|m| (1..=12).contains(&m))
        && num(8..10).is_some_and(|d| (1..=31).contains(&d))
        && num(11..13).is_some_and(|h| h < 24)
        && num(14..16).is_some_and(|m| m < 60)
        && num(17..19).is_some_and(|s| s < 60)
}

#[test]
fn generation_time_is_utc_iso8601() {
    use thermoflex::fmi::description::iso8601_utc;
    assert_eq!(iso8601_utc(0), "1970-01-01T00:00:00Z");
    assert_eq!(iso8601_utc(951_782_400), "2000-02-29T00:00:00Z");
    assert_eq!(iso8601_utc(1_798_070_400 + 3661), "2026-12-24T01:01:01Z");
    assert!(is_iso8601_utc(&thermoflex::fmi::description::generation_date_and_time()));
}

/// The XML with the GUID and the generation time blanked and every real-valued attribute
/// rounded to 6 digits.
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
        if out.ends_with("guid=\"")
            || out.ends_with("instantiationToken=\"")
            || out.ends_with("generationDateAndTime=\"")
        {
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
    // Equal but for the generation time (the two may fall in different seconds).
    let undated = |xml: &str| xml.replace(&attribute(xml, "generationDateAndTime"), "");
    assert_eq!(undated(&a), undated(&model_description_of(body, "x", FmiVersion::V2).unwrap()));
    let mut other = body.clone();
    other.k_ff[(0, 0)] *= 1.0 + 1e-12;
    let guid = |xml: &str| xml.split("guid=\"").nth(1).unwrap().split('"').next().unwrap().to_string();
    assert_ne!(guid(&a), guid(&model_description_of(&other, "x", FmiVersion::V2).unwrap()));
    // The FMI 3 instantiation token is the same content hash.
    let b = model_description_of(body, "x", FmiVersion::V3).unwrap();
    assert!(b.contains(&format!("instantiationToken=\"{}\"", guid(&a))));
}
