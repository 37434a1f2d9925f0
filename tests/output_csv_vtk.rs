//! CSV histories and VTU/PVD files are read back exactly as written.

use std::path::PathBuf;
use thermoflex::output::vtk::{
    VTK_HEXAHEDRON, VTK_QUADRATIC_TETRA, VTK_TETRA, base64_decode, base64_encode, nodes_per_cell,
};
use thermoflex::output::{
    CellBlock, Encoding, FieldValues, HistoryWriter, OutputError, PointField, PvdEntry, UnstructuredGrid, read_history,
    read_pvd, read_vtu, write_pvd, write_vtu,
};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("thermoflex_output_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

#[test]
fn csv_round_trip_is_exact() {
    let path = temp("history.csv");
    let mut w = HistoryWriter::create(&path, &["t", "x_slider", "T_max"]).expect("create");
    // Values that stress formatting: tiny, huge, negative, irrational, non-finite.
    let rows: Vec<[f64; 3]> = (0..500)
        .map(|i| {
            let t = i as f64 * 1e-4;
            [t, (150.0 * t).sin() * std::f64::consts::PI, 293.15 + 1e-17 * i as f64 + 1e300 * (i % 2) as f64]
        })
        .chain([[f64::NAN, f64::INFINITY, -0.0]])
        .collect();
    for r in &rows {
        w.write_row(r).expect("row");
    }
    assert_eq!(w.rows(), rows.len());
    // A wrong row length is an error, not a panic, and does not corrupt the file.
    assert!(matches!(w.write_row(&[1.0]), Err(OutputError::Data(_))));
    w.finish().expect("finish");
    let h = read_history(&path).expect("read");
    assert_eq!(h.columns, ["t", "x_slider", "T_max"]);
    assert_eq!(h.rows.len(), rows.len());
    for (a, b) in h.rows.iter().zip(&rows) {
        for (x, y) in a.iter().zip(b) {
            // Exact: the writer uses shortest round-trip formatting.
            assert!(x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()), "{x} != {y}");
        }
    }
    assert_eq!(h.column("x_slider").expect("column")[1], rows[1][1]);
    assert!(h.column("nope").is_none());
}

#[test]
fn csv_is_flushed_on_drop_and_errors_are_reported() {
    let path = temp("dropped.csv");
    {
        let mut w = HistoryWriter::create(&path, &["a", "b"]).expect("create");
        w.write_row(&[1.0, 2.0]).expect("row");
    }
    assert_eq!(read_history(&path).expect("read").rows, vec![vec![1.0, 2.0]]);
    assert!(HistoryWriter::create(&path, &["a,b"]).is_err());
    assert!(HistoryWriter::create(&temp("no/such/dir.csv"), &["a"]).is_err());
    std::fs::write(&path, "a,b\n1,x\n").expect("write");
    let msg = read_history(&path).expect_err("bad number").to_string();
    assert!(msg.contains("line 2, column 2") && msg.contains("`x`"), "{msg}");
}

/// Two hex8 cells side by side, one tet4, one tet10 — with scalar and vector fields.
fn sample_grid() -> UnstructuredGrid {
    let mut points = Vec::new();
    for k in 0..2 {
        for j in 0..2 {
            for i in 0..3 {
                points.push([i as f64 * 0.1, j as f64 * 0.01, k as f64 * 0.01 + 1e-9]);
            }
        }
    }
    let id = |i: usize, j: usize, k: usize| i + 3 * j + 6 * k;
    let hex = |i: usize| CellBlock {
        vtk_type: VTK_HEXAHEDRON,
        nodes: vec![
            id(i, 0, 0),
            id(i + 1, 0, 0),
            id(i + 1, 1, 0),
            id(i, 1, 0),
            id(i, 0, 1),
            id(i + 1, 0, 1),
            id(i + 1, 1, 1),
            id(i, 1, 1),
        ],
    };
    let cells = vec![
        hex(0),
        hex(1),
        CellBlock { vtk_type: VTK_TETRA, nodes: vec![0, 1, 3, 6] },
        CellBlock { vtk_type: VTK_QUADRATIC_TETRA, nodes: vec![0, 1, 2, 3, 4, 5, 6, 7, 8, 9] },
    ];
    let n = points.len();
    let temperature: Vec<f64> = (0..n).map(|i| 293.15 + 400.0 * (i as f64 / 7.0).sin().powi(2)).collect();
    let displacement: Vec<[f64; 3]> = (0..n).map(|i| [1e-6 * i as f64, -2e-7, std::f64::consts::E * 1e-5]).collect();
    UnstructuredGrid {
        points,
        cells,
        point_data: vec![
            PointField { name: "temperature".into(), values: FieldValues::Scalar(temperature) },
            PointField { name: "displacement <u>".into(), values: FieldValues::Vector(displacement) },
        ],
    }
}

#[test]
fn vtu_round_trip_ascii_and_base64() {
    let grid = sample_grid();
    for (enc, name) in [(Encoding::Ascii, "grid_ascii.vtu"), (Encoding::Base64, "grid_b64.vtu")] {
        let path = temp(name);
        write_vtu(&path, &grid, enc).expect("write");
        let text = std::fs::read_to_string(&path).expect("read text");
        assert!(text.contains(r#"NumberOfPoints="12" NumberOfCells="4""#));
        assert!(text.contains(if enc == Encoding::Ascii { r#"format="ascii""# } else { r#"format="binary""# }));
        // The field name is XML-escaped in the file and unescaped on reading.
        assert!(text.contains("displacement &lt;u&gt;"));
        let back = read_vtu(&path).expect("parse back");
        // Exact equality: both encodings carry the f64 bits unchanged.
        assert_eq!(back, grid, "{name}");
        for c in &back.cells {
            assert_eq!(Some(c.nodes.len()), nodes_per_cell(c.vtk_type));
        }
    }
}

#[test]
fn vtu_rejects_inconsistent_data() {
    let mut g = sample_grid();
    g.cells[0].nodes.pop();
    let msg = write_vtu(&temp("bad.vtu"), &g, Encoding::Ascii).expect_err("7 nodes").to_string();
    assert!(msg.contains("cell 0") && msg.contains("needs 8 nodes"), "{msg}");
    let mut g = sample_grid();
    g.cells[2].nodes[0] = 99;
    assert!(write_vtu(&temp("bad.vtu"), &g, Encoding::Ascii).expect_err("index").to_string().contains("99"));
    let mut g = sample_grid();
    g.point_data[0].values = FieldValues::Scalar(vec![1.0]);
    assert!(write_vtu(&temp("bad.vtu"), &g, Encoding::Ascii).expect_err("len").to_string().contains("`temperature`"));
}

#[test]
fn pvd_round_trip() {
    let entries: Vec<PvdEntry> =
        (0..5).map(|i| PvdEntry { time: i as f64 * 0.005, file: format!("frames/rod_{i:04}.vtu") }).collect();
    let path = temp("series.pvd");
    write_pvd(&path, &entries).expect("write");
    assert_eq!(read_pvd(&path).expect("read"), entries);
    assert!(write_pvd(&path, &[PvdEntry { time: f64::NAN, file: "x.vtu".into() }]).is_err());
}

#[test]
fn base64_known_vectors() {
    // RFC 4648 section 10 test vectors.
    for (raw, enc) in [
        ("", ""),
        ("f", "Zg=="),
        ("fo", "Zm8="),
        ("foo", "Zm9v"),
        ("foob", "Zm9vYg=="),
        ("fooba", "Zm9vYmE="),
        ("foobar", "Zm9vYmFy"),
    ] {
        assert_eq!(base64_encode(raw.as_bytes()), enc);
        assert_eq!(base64_decode(enc).expect("decode"), raw.as_bytes());
    }
    let all: Vec<u8> = (0..=255).collect();
    assert_eq!(base64_decode(&base64_encode(&all)).expect("decode"), all);
    assert!(base64_decode("Zm9*").is_err());
}
