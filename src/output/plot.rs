//! Time-history plots (PNG or SVG, chosen by the file extension) with plotters and the
//! embedded font, and the log-log work-precision plot of `thermoflex study` (error against
//! CPU time, with the Pareto front marked).

use super::{FONT, OutputError, ensure_font};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::ops::Range;
use std::path::Path;

/// Pixel size of every plot.
pub const PLOT_SIZE: (u32, u32) = (1000, 640);

/// A named series of `(x, y)` points.
pub type Series<'a> = (&'a str, &'a [(f64, f64)]);

/// Distinguishable series colours (the "tab10" palette).
const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

fn colour(i: usize) -> RGBColor {
    COLOURS[i % COLOURS.len()]
}

/// Line plot of one or more series against a linear x axis (e.g. slider position against
/// time). The file type follows the extension of `path` (`.png` or `.svg`).
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
) -> Result<(), OutputError> {
    let spec = Spec { title, x_label, y_label, series, log: false, pareto: false };
    render(path, &spec)
}

/// Log-log scatter plot of one or more series (e.g. error against CPU time, one series per
/// study path), points joined per series in x order; with `mark_pareto`, the Pareto front
/// over all points (no other point is both cheaper and more accurate) is drawn as a black
/// line through ringed points. Points with non-positive or non-finite coordinates cannot
/// be shown on log axes and are left out.
pub fn loglog_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
    mark_pareto: bool,
) -> Result<(), OutputError> {
    let spec = Spec { title, x_label, y_label, series, log: true, pareto: mark_pareto };
    render(path, &spec)
}

/// Indices of the Pareto-optimal points (minimising both x and y), sorted by increasing x:
/// a point is kept unless another point is at least as good in both and better in one.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> =
        (0..points.len()).filter(|&i| points[i].0.is_finite() && points[i].1.is_finite()).collect();
    order.sort_by(|&a, &b| points[a].0.total_cmp(&points[b].0).then(points[a].1.total_cmp(&points[b].1)));
    let mut front = Vec::new();
    let mut best_y = f64::INFINITY;
    for i in order {
        if points[i].1 < best_y {
            best_y = points[i].1;
            front.push(i);
        }
    }
    front
}

struct Spec<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    series: &'a [Series<'a>],
    log: bool,
    pareto: bool,
}

impl Spec<'_> {
    /// The points of series `i` that can be drawn.
    fn points(&self, i: usize) -> Vec<(f64, f64)> {
        let ok = |v: f64| v.is_finite() && (!self.log || v > 0.0);
        let mut p: Vec<(f64, f64)> = self.series[i].1.iter().copied().filter(|&(x, y)| ok(x) && ok(y)).collect();
        if self.log {
            p.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        p
    }
}

fn render(path: &Path, spec: &Spec<'_>) -> Result<(), OutputError> {
    ensure_font()?;
    if spec.series.is_empty() {
        return Err(OutputError::Data(format!("{}: nothing to plot (no series)", path.display())));
    }
    let ext = path.extension().and_then(|e| e.to_str());
    if !matches!(ext, Some("png" | "svg")) {
        return Err(OutputError::Data(format!("{}: plot files must end in .png or .svg", path.display())));
    }
    super::produce_atomic(path, |tmp| {
        if ext == Some("png") {
            draw(BitMapBackend::new(tmp, PLOT_SIZE).into_drawing_area(), spec).map_err(|e| OutputError::plot(path, e))
        } else {
            draw(SVGBackend::new(tmp, PLOT_SIZE).into_drawing_area(), spec).map_err(|e| OutputError::plot(path, e))
        }
    })
}

/// Range of `values` with a margin, never empty; for log axes a margin factor.
fn axis_range(values: impl Iterator<Item = f64>, log: bool) -> Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() || !hi.is_finite() {
        return if log { 0.1..10.0 } else { 0.0..1.0 };
    }
    if log {
        let (l, h) = (lo.log10(), hi.log10());
        let pad = ((h - l) * 0.05).max(0.1);
        10f64.powf(l - pad)..10f64.powf(h + pad)
    } else if hi > lo {
        let pad = (hi - lo) * 0.05;
        lo - pad..hi + pad
    } else {
        let pad = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        lo - pad..hi + pad
    }
}

type DrawResult<E> = Result<(), DrawingAreaErrorKind<E>>;

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, spec: &Spec<'_>) -> DrawResult<DB::ErrorType> {
    root.fill(&WHITE)?;
    let all: Vec<Vec<(f64, f64)>> = (0..spec.series.len()).map(|i| spec.points(i)).collect();
    let xr = axis_range(all.iter().flatten().map(|p| p.0), spec.log);
    let yr = axis_range(all.iter().flatten().map(|p| p.1), spec.log);
    let mut builder = ChartBuilder::on(&root);
    builder.caption(spec.title, (FONT, 26)).margin(18).x_label_area_size(56).y_label_area_size(90);
    let text = (FONT, 17).into_font();
    let legend_font = (FONT, 16).into_font();
    if spec.log {
        let mut chart = builder.build_cartesian_2d(xr.log_scale(), yr.log_scale())?;
        chart
            .configure_mesh()
            .x_desc(spec.x_label)
            .y_desc(spec.y_label)
            .label_style(text.clone())
            .axis_desc_style(text)
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()?;
        for (i, pts) in all.iter().enumerate() {
            let c = colour(i);
            chart.draw_series(LineSeries::new(pts.iter().copied(), c.mix(0.5).stroke_width(1)))?;
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 5, c.filled())))?
                .label(spec.series[i].0)
                .legend(move |(x, y)| Circle::new((x + 10, y), 5, c.filled()));
        }
        if spec.pareto {
            let pooled: Vec<(f64, f64)> = all.iter().flatten().copied().collect();
            let front: Vec<(f64, f64)> = pareto_front(&pooled).into_iter().map(|i| pooled[i]).collect();
            chart
                .draw_series(LineSeries::new(front.iter().copied(), BLACK.stroke_width(2)))?
                .label("Pareto front")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
            chart.draw_series(front.iter().map(|&p| Circle::new(p, 9, BLACK.stroke_width(2))))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(legend_font)
            .draw()?;
    } else {
        let mut chart = builder.build_cartesian_2d(xr, yr)?;
        chart
            .configure_mesh()
            .x_desc(spec.x_label)
            .y_desc(spec.y_label)
            .label_style(text.clone())
            .axis_desc_style(text)
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .draw()?;
        for (i, pts) in all.iter().enumerate() {
            let c = colour(i);
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))?
                .label(spec.series[i].0)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(legend_font)
            .draw()?;
    }
    root.present()?;
    Ok(())
}

/// A compact tick label: plain for moderate magnitudes, scientific otherwise.
pub(crate) fn tick(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.1e}")
    } else {
        // Enough decimals for ticks spaced at this magnitude, without trailing zeros.
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" { "0".into() } else { s.to_string() }
    }
}
