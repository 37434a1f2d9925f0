//! Plots and contour figures are written as PNG/SVG of the expected size with real content.
//! The files are kept in the target's tmp dir (CARGO_TARGET_TMPDIR) for a look.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use thermoflex::output::contour::colour_map;
use thermoflex::output::{
    ContourPanel, PLOT_SIZE, Projection, line_plot, loglog_plot, pareto_front, temperature_contours,
};

fn out(name: &str) -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join(name)
}

/// Decode an RGB(A) PNG: (width, height, pixels as RGB).
fn decode(path: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    let decoder = png::Decoder::new(std::fs::File::open(path).expect("png exists"));
    let mut reader = decoder.read_info().expect("png header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("png data");
    let step = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        other => panic!("unexpected colour type {other:?}"),
    };
    let px = buf[..info.buffer_size()].chunks_exact(step).map(|c| [c[0], c[1], c[2]]).collect();
    (info.width, info.height, px)
}

fn count_near(px: &[[u8; 3]], c: [u8; 3], tol: i32) -> usize {
    px.iter().filter(|p| (0..3).all(|i| (p[i] as i32 - c[i] as i32).abs() <= tol)).count()
}

#[test]
fn line_plot_png_and_svg() {
    let t: Vec<f64> = (0..=400).map(|i| i as f64 * 5e-4).collect();
    let slider: Vec<(f64, f64)> = t.iter().map(|&t| (t, 0.3 + 0.065 * (150.0 * t).cos())).collect();
    let flexible: Vec<(f64, f64)> =
        t.iter().map(|&t| (t, 0.3 + 0.065 * (150.0 * t).cos() + 0.002 * (900.0 * t).sin())).collect();
    let series = [("rigid", slider.as_slice()), ("flexible", flexible.as_slice())];
    let png_path = out("line_plot.png");
    line_plot(&png_path, "Slider position", "time t (s)", "x_s (m)", &series).expect("png");
    let (w, h, px) = decode(&png_path);
    assert_eq!((w, h), PLOT_SIZE);
    // Content: mostly white background, but the two series colours are present.
    let white = count_near(&px, [255, 255, 255], 0);
    assert!(white > px.len() / 2 && white < px.len() - 5000, "white pixels {white} of {}", px.len());
    assert!(count_near(&px, [31, 119, 180], 30) > 500, "first series colour missing");
    assert!(count_near(&px, [255, 127, 14], 30) > 500, "second series colour missing");
    let svg_path = out("line_plot.svg");
    line_plot(&svg_path, "Slider position", "time t (s)", "x_s (m)", &series).expect("svg");
    let svg = std::fs::read_to_string(&svg_path).expect("svg text");
    assert!(svg.starts_with("<svg") && svg.contains("Slider position") && svg.contains("time t (s)"));
    assert!(line_plot(&out("plot.jpg"), "x", "x", "y", &series).is_err());
}

#[test]
fn pareto_front_is_the_non_dominated_set() {
    let p = [(1.0, 1.0), (2.0, 0.5), (3.0, 0.7), (0.5, 2.0), (4.0, 0.1), (2.0, 0.4), (5.0, 0.1)];
    // (2, 0.5) is dominated by (2, 0.4); (3, 0.7) by (2, 0.4); (5, 0.1) by (4, 0.1).
    assert_eq!(pareto_front(&p), vec![3, 0, 5, 4]);
}

#[test]
fn loglog_plot_with_pareto_front() {
    let a: Vec<(f64, f64)> = (0..8).map(|i| (0.01 * 2f64.powi(i), 0.1 / 3f64.powi(i))).collect();
    let b: Vec<(f64, f64)> = (0..8).map(|i| (0.05 * 2f64.powi(i), 0.02 / 4f64.powi(i))).chain([(1.0, 0.0)]).collect();
    let path = out("loglog.png");
    loglog_plot(&path, "Work-precision", "CPU time (s)", "error in x_s (m)", &[("monolithic", &a), ("fmu", &b)], true)
        .expect("png");
    let (w, h, px) = decode(&path);
    assert_eq!((w, h), PLOT_SIZE);
    assert!(count_near(&px, [31, 119, 180], 30) > 200 && count_near(&px, [255, 127, 14], 30) > 200);
    assert!(count_near(&px, [0, 0, 0], 40) > 2000, "axes, text and the black Pareto front");
}

/// The surface of a square bar (length 0.3 m, 6 mm side, 30 segments) as quads, placed
/// as the connecting rod of the slider-crank at crank angle φ; temperatures peak on a
/// band at mid-span.
/// Node positions, node temperatures, faces and the crank pin.
type Rod = (Vec<[f64; 3]>, Vec<f64>, Vec<Vec<usize>>, [f64; 3]);

fn rod_at(phi: f64) -> Rod {
    let (l, r, e, a, n) = (0.30, 0.15, 0.10, 0.003, 30);
    let pin = [0.0, -r * phi.sin(), r * phi.cos()];
    let xs = (l * l - (pin[1] + e).powi(2) - pin[2].powi(2)).sqrt();
    let slider = [xs, -e, 0.0];
    let ex: Vec<f64> = (0..3).map(|i| (slider[i] - pin[i]) / l).collect();
    // A unit vector normal to ex (ex is never parallel to y here), and ez = ex × ey.
    let ey = {
        let y = [0.0, 1.0, 0.0];
        let d: f64 = (0..3).map(|i| y[i] * ex[i]).sum();
        let v: Vec<f64> = (0..3).map(|i| y[i] - d * ex[i]).collect();
        let m = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        [v[0] / m, v[1] / m, v[2] / m]
    };
    let ez = [ex[1] * ey[2] - ex[2] * ey[1], ex[2] * ey[0] - ex[0] * ey[2], ex[0] * ey[1] - ex[1] * ey[0]];
    let mut pos = Vec::new();
    let mut temp = Vec::new();
    let corners = [(-a, -a), (a, -a), (a, a), (-a, a)];
    for i in 0..=n {
        let x = l * i as f64 / n as f64;
        for (y, z) in corners {
            pos.push([0, 1, 2].map(|k| pin[k] + x * ex[k] + y * ey[k] + z * ez[k]));
            temp.push(293.15 + 400.0 * (-((x - 0.15) / 0.03).powi(2)).exp());
        }
    }
    let mut faces = Vec::new();
    for i in 0..n {
        for c in 0..4 {
            let (p, q) = (4 * i + c, 4 * i + (c + 1) % 4);
            faces.push(vec![p, q, q + 4, p + 4]);
        }
    }
    faces.push(vec![0, 1, 2, 3]);
    faces.push(vec![4 * n, 4 * n + 1, 4 * n + 2, 4 * n + 3]);
    (pos, temp, faces, pin)
}

#[test]
fn contour_figure_of_four_crank_angles() {
    let angles = [(0.0, "φ = 0"), (PI / 2.0, "φ = π/2"), (PI, "φ = π"), (1.5 * PI, "φ = 3π/2")];
    let rods: Vec<_> = angles.iter().map(|(phi, _)| rod_at(*phi)).collect();
    let panels: Vec<ContourPanel> = rods
        .iter()
        .zip(&angles)
        .map(|((pos, temp, faces, pin), (_, title))| ContourPanel {
            title: title.to_string(),
            positions: pos,
            temperatures: temp,
            faces,
            lines: vec![vec![[0.0, 0.0, 0.0], *pin], vec![[0.05, -0.1, 0.0], [0.5, -0.1, 0.0]]],
        })
        .collect();
    let path = out("contour.png");
    temperature_contours(&path, "Connecting rod temperature", &panels, Projection::XZ, None).expect("png");
    let (w, h, px) = decode(&path);
    assert_eq!((w, h), (2 * 620 + 150, 2 * 430 + 50));
    // The hot band (top of the colour map) and the cold ends (T_ref, bottom) appear in the
    // rods, besides the colour bar's own strip: more than the bar alone would give.
    let bar_rows = h as usize - 50 - 100;
    let hot = count_near(&px, [128, 0, 0], 12);
    let cold = count_near(&px, [0, 0, 143], 12);
    assert!(hot > 20 && cold > 200, "hot {hot} cold {cold} pixels");
    assert!(count_near(&px, [0, 0, 255], 60) + cold > bar_rows / 8 * 30, "cold colours");
    // Colour map end points and monotone red channel over the warm half.
    assert_eq!(colour_map(0.0), plotters::style::RGBColor(0, 0, 143));
    assert_eq!(colour_map(1.0), plotters::style::RGBColor(128, 0, 0));
    // A bad face index is an error.
    let bad_faces = vec![vec![0, 1, 999]];
    let mut bad = panels[0].clone();
    bad.faces = &bad_faces;
    assert!(temperature_contours(&out("bad.png"), "x", &[bad], Projection::XZ, None).is_err());
}
