//! The reduced-body file: a round trip reproduces every field bit for bit, and every kind
//! of bad file (foreign, other version, truncated, corrupted, undecodable) is refused with
//! a message naming the file and the problem.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use std::path::PathBuf;
use thermoflex::reduction::file::{self, FORMAT_VERSION, FileError, HEADER_LEN};
use thermoflex::reduction::{FieldRows, InterfaceRows, Invariants, PatchKind, PatchRows, ReducedBody};
use thermoflex::scene::{Effects, Material};

/// Deterministic, irregular values (so a swapped index or field would show).
fn fill(rows: usize, cols: usize, seed: f64) -> DMatrix<f64> {
    DMatrix::from_fn(rows, cols, |i, j| {
        (seed + 1.7 * i as f64 - 0.31 * j as f64).sin() * 10f64.powi((i % 5) as i32 - 2)
    })
}

pub(crate) fn body() -> ReducedBody {
    let (n_f, n_t) = (3, 2);
    let n_p = n_f + n_t;
    let nodes = vec![[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.1, 0.02, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.01]];
    ReducedBody {
        name: "rod ∅ test".into(),
        source: Some(thermoflex::reduction::BodySource { scene: "name = \"x\"".into(), key: "ab12".into() }),
        effects: Effects {
            elasticity: true,
            heat_conduction: true,
            thermal_expansion: true,
            thermal_inertia_coupling: false,
            thermoelastic_heating: false,
            structural_damping: true,
            gravity: true,
        },
        material: Material::steel(),
        n_f,
        n_f_modes: 2,
        n_t,
        n_t_modes: 1,
        n_t_inputs: 1,
        frequencies_hz: vec![412.5, 1130.25],
        time_constants_s: vec![37.5],
        invariants: Invariants {
            mass: 1.234,
            s0: Vector3::new(0.1, -0.2, 0.3),
            s1: fill(3, n_p, 0.5),
            i0: Matrix3::from_fn(|i, j| (i * 3 + j) as f64 * 0.01),
            i1: (0..9).map(|k| DVector::from_fn(n_p, |i, _| (k * n_p + i) as f64 * 1e-3)).collect(),
            i2: (0..9).map(|k| fill(n_p, n_p, k as f64)).collect(),
        },
        k_ff: fill(n_f, n_f, 1.0) * 1e9,
        d_ff: fill(n_f, n_f, 2.0),
        k_ft: fill(n_f, n_t, 3.0),
        k_tt_strain: fill(n_t, n_t, 3.5),
        c_tt: fill(n_t, n_t, 4.0),
        k_tt: fill(n_t, n_t, 5.0),
        interfaces: vec![
            InterfaceRows {
                name: "crank_pin".into(),
                position: [0.0, 0.0, 0.0],
                translation: fill(3, n_p, 6.0),
                rotation: fill(3, n_p, 7.0),
            },
            InterfaceRows {
                name: "piston_pin".into(),
                position: [0.1, 0.0, 0.0],
                translation: fill(3, n_p, 8.0),
                rotation: fill(3, n_p, 9.0),
            },
        ],
        patches: vec![
            PatchRows {
                name: "hot".into(),
                kind: PatchKind::Temperature,
                coordinates: vec![1],
                load: DVector::from_vec(vec![0.0, 1.5]),
                area: 2e-4,
            },
            PatchRows {
                name: "air".into(),
                kind: PatchKind::Convection,
                coordinates: vec![],
                load: DVector::from_vec(vec![-0.25, 3.0]),
                area: 5e-3,
            },
            PatchRows {
                name: "torch".into(),
                kind: PatchKind::HeatFlux,
                coordinates: vec![],
                load: DVector::from_vec(vec![f64::MIN_POSITIVE, 1e300]),
                area: 1e-6,
            },
        ],
        field: FieldRows {
            nodes: nodes.clone(),
            cells: vec![(10, vec![0, 1, 2, 4]), (10, vec![0, 2, 3, 4])],
            displacement: fill(3 * nodes.len(), n_p, 11.0),
            temperature: fill(nodes.len(), n_t, 12.0),
            mean_temperature: DVector::from_vec(vec![0.7, 0.3]),
            surface: vec![vec![0, 1, 2]],
        },
    }
}

fn temp_path(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("thermoflex-file-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn round_trip_reproduces_every_field() {
    let b = body();
    // In memory, and through a file (PartialEq compares every field exactly: f64 values
    // are stored as MessagePack float64, bit for bit).
    assert_eq!(file::from_bytes(&file::to_bytes(&b)).unwrap(), b);
    let path = temp_path("round_trip.tflx");
    file::save(&b, &path).unwrap();
    assert_eq!(file::load(&path).unwrap(), b);
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(&bytes[..8], b"TFLXBODY");
    assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()), FORMAT_VERSION);
    assert_eq!(u64::from_le_bytes(bytes[12..20].try_into().unwrap()) as usize, bytes.len() - HEADER_LEN);
    std::fs::remove_file(&path).unwrap();
}

/// Write `bytes` to a file, load it and return the error message (which must name the
/// file).
fn refusal(name: &str, bytes: &[u8]) -> (FileError, String) {
    let path = temp_path(name);
    std::fs::write(&path, bytes).unwrap();
    let err = file::load(&path).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains(&path.display().to_string()), "message does not name the file: {msg}");
    std::fs::remove_file(&path).unwrap();
    (err, msg)
}

#[test]
fn other_version_is_refused() {
    let mut bytes = file::to_bytes(&body());
    bytes[8..12].copy_from_slice(&7u32.to_le_bytes());
    let (err, msg) = refusal("version.tflx", &bytes);
    assert!(matches!(err, FileError::Version { found: 7, expected: FORMAT_VERSION, .. }));
    assert!(
        msg.contains(&format!("written by format version 7 but this build reads version {FORMAT_VERSION}")),
        "{msg}"
    );
}

#[test]
fn truncated_file_is_refused() {
    let bytes = file::to_bytes(&body());
    let (err, msg) = refusal("truncated.tflx", &bytes[..bytes.len() - 10]);
    let (n, m) = (bytes.len(), bytes.len() - 10);
    assert!(matches!(err, FileError::Truncated { .. }));
    assert!(msg.contains(&format!("truncated (expected {n} bytes, found {m})")), "{msg}");
    // Cut inside the header.
    let (err, _) = refusal("truncated_header.tflx", &bytes[..12]);
    assert!(matches!(err, FileError::Truncated { expected: 24, found: 12, .. }));
    // Extra bytes appended are refused too.
    let mut long = bytes.clone();
    long.extend_from_slice(b"xx");
    let (err, _) = refusal("long.tflx", &long);
    assert!(matches!(err, FileError::TrailingBytes { extra: 2, .. }));
}

#[test]
fn flipped_byte_is_refused() {
    let bytes = file::to_bytes(&body());
    // Flip one bit in every 997th payload byte position, one at a time: each is caught
    // (CRC-32 detects all single-bit errors).
    for at in (HEADER_LEN..bytes.len()).step_by(997) {
        let mut bad = bytes.clone();
        bad[at] ^= 0x10;
        let err = file::from_bytes(&bad).unwrap_err();
        assert!(matches!(err, FileError::Corrupted { .. }), "byte {at}: {err}");
    }
    let mut bad = bytes.clone();
    let last = bad.len() - 1;
    bad[last] ^= 1;
    let (_, msg) = refusal("flipped.tflx", &bad);
    assert!(msg.contains("corrupted (CRC mismatch"), "{msg}");
}

#[test]
fn foreign_file_is_refused() {
    let (err, msg) = refusal("scene.toml", b"name = \"not a body\"\n[body]\n");
    assert!(matches!(err, FileError::NotABodyFile { .. }));
    assert!(msg.contains("is not a thermoflex body file"), "{msg}");
    let (err, _) = refusal("empty.tflx", b"");
    assert!(matches!(err, FileError::NotABodyFile { .. }));
    // A missing file is a read error naming it.
    let missing = temp_path("does_not_exist.tflx");
    let err = file::load(&missing).unwrap_err();
    assert!(matches!(err, FileError::Read { .. }) && err.to_string().contains("does_not_exist.tflx"));
}

/// A correct header (length, CRC) around `payload`.
fn framed(payload: &[u8]) -> Vec<u8> {
    let mut bytes = Vec::new();
    bytes.extend_from_slice(b"TFLXBODY");
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&crc32fast::hash(payload).to_le_bytes());
    bytes.extend_from_slice(payload);
    bytes
}

#[test]
fn valid_header_with_undecodable_payload_is_refused() {
    // A correct header and CRC around a payload that is not a ReducedBody.
    let payload = rmp_serde::to_vec_named(&("not", "a body", 3)).unwrap();
    let (err, msg) = refusal("payload.tflx", &framed(&payload));
    assert!(matches!(err, FileError::Payload { .. }));
    assert!(msg.contains("undecodable payload"), "{msg}");
}

#[test]
fn a_rod_sized_body_round_trips() {
    // About the default rod's size: field rows 3N × n_p with N ≈ 2000 nodes, n_p ≈ 40.
    let mut b = body();
    let n_p = 40;
    let nodes = 2000;
    b.field.nodes = vec![[0.0; 3]; nodes];
    b.field.displacement = fill(3 * nodes, n_p, 1.0);
    b.field.temperature = fill(nodes, n_p, 2.0);
    let bytes = file::to_bytes(&b);
    assert!(bytes.len() > 2_000_000, "{} bytes", bytes.len());
    // Speed is measured by the benchmark (benches/eigen.rs, `body_file`), not here.
    assert_eq!(file::from_bytes(&bytes).unwrap(), b);
}

/// Dimensions and counts the data cannot back are refused (found by tests/input_fuzz.rs).
#[test]
fn hostile_matrix_dimensions_and_counts_are_refused() {
    // A matrix whose rows × columns overflow: nalgebra's deserialiser multiplied them
    // unchecked (a panic in debug builds, a matrix without its data in release).
    let payload = &file::to_bytes(&body())[HEADER_LEN..];
    let mut tree: serde_json::Value = rmp_serde::from_slice(payload).unwrap();
    tree["k_ff"][1] = serde_json::json!(u64::MAX);
    tree["k_ff"][2] = serde_json::json!(2);
    let (err, msg) = refusal("dimensions.tflx", &framed(&rmp_serde::to_vec(&tree).unwrap()));
    assert!(matches!(err, FileError::Payload { .. }), "{err:?}");
    assert!(msg.contains(&format!("a matrix of {} × 2 has 9 entries", u64::MAX)), "{msg}");
    // Coordinate counts that do not match the invariants: n_f + n_t overflowed (a panic)
    // where a body is built from the file.
    let mut b = body();
    b.n_f = usize::MAX;
    let (err, msg) = refusal("counts.tflx", &file::to_bytes(&b));
    assert!(matches!(err, FileError::Inconsistent { .. }), "{err:?}");
    assert!(msg.contains(&format!("n_f = {} and n_t = 2 do not add up to the 5 columns", usize::MAX)), "{msg}");
    let mut b = body();
    b.n_f_modes = 4;
    let (_, msg) = refusal("modes.tflx", &file::to_bytes(&b));
    assert!(msg.contains("inconsistent body: n_f_modes = 4 is more than n_f = 3"), "{msg}");
}
