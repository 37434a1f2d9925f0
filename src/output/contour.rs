//! Temperature contour figures (the seed's Fig. 3): several panels, each the body's boundary
//! faces at one instant, projected onto a coordinate plane and coloured by temperature, with
//! one shared colour bar in kelvin.
//!
//! Rendering is a painter's algorithm: faces are sorted by depth along the viewing direction
//! and filled far to near. Each face polygon is fanned around its centroid and each fan
//! triangle subdivided, every piece filled with the colour of its interpolated temperature,
//! so the contour looks smooth on coarse meshes without a per-pixel rasteriser.

use super::plot::tick;
use super::{FONT, OutputError, ensure_font};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One panel: a title (e.g. "φ = π/2"), the body at that instant and extra lines.
#[derive(Clone, Debug)]
pub struct ContourPanel<'a> {
    pub title: String,
    /// Node positions, global frame, m (N × 3).
    pub positions: &'a [[f64; 3]],
    /// Node temperatures, K (N).
    pub temperatures: &'a [f64],
    /// Boundary faces as polygons of node indices in cyclic order: triangles, quadrilaterals,
    /// or the 6 / 8 nodes of quadratic faces listed around the boundary.
    pub faces: &'a [Vec<usize>],
    /// Extra polylines drawn in dark grey (e.g. the crank and the slider rail), global, m.
    pub lines: Vec<Vec<[f64; 3]>>,
}

/// The plane the panels show: horizontal axis, vertical axis. The viewer looks along
/// −(horizontal × vertical), e.g. from −y for [`Projection::XZ`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Projection {
    XY,
    #[default]
    XZ,
    YZ,
}

impl Projection {
    /// (horizontal, vertical, depth towards the viewer) of a point.
    fn project(self, p: &[f64; 3]) -> (f64, f64, f64) {
        match self {
            Projection::XY => (p[0], p[1], p[2]),
            Projection::XZ => (p[0], p[2], -p[1]),
            Projection::YZ => (p[1], p[2], p[0]),
        }
    }
    fn labels(self) -> (&'static str, &'static str) {
        match self {
            Projection::XY => ("x", "y"),
            Projection::XZ => ("x", "z"),
            Projection::YZ => ("y", "z"),
        }
    }
}

/// Pixel size of one panel.
const PANEL: (u32, u32) = (620, 430);
/// Width of the colour bar column.
const BAR_COLUMN: u32 = 150;
/// Height of the figure title row.
const TITLE_ROW: u32 = 50;

/// Write a contour figure of `panels` (laid out in a grid, at most 2 per row for up to four)
/// to `path` (`.png` or `.svg`). All panels share one view box (so motion shows) with equal
/// scales on both axes, and one colour scale: `range` (K) or the temperatures' min and max.
pub fn temperature_contours(
    path: &Path,
    title: &str,
    panels: &[ContourPanel<'_>],
    projection: Projection,
    range: Option<(f64, f64)>,
) -> Result<(), OutputError> {
    ensure_font()?;
    check(panels)?;
    let (lo, hi) = match range {
        Some((a, b)) if a.is_finite() && b.is_finite() && b > a => (a, b),
        Some((a, b)) => return Err(OutputError::Data(format!("contour range ({a}, {b}): expected finite min < max"))),
        None => data_range(panels),
    };
    let cols = match panels.len() {
        1 => 1,
        2 | 4 => 2,
        n => (n as f64).sqrt().ceil() as u32,
    };
    let rows = (panels.len() as u32).div_ceil(cols);
    let size = (cols * PANEL.0 + BAR_COLUMN, rows * PANEL.1 + TITLE_ROW);
    let layout = Layout { cols, rows, lo, hi, projection };
    let ext = path.extension().and_then(|e| e.to_str());
    if !matches!(ext, Some("png" | "svg")) {
        return Err(OutputError::Data(format!("{}: contour files must end in .png or .svg", path.display())));
    }
    super::produce_atomic(path, |tmp| {
        if ext == Some("png") {
            draw(BitMapBackend::new(tmp, size).into_drawing_area(), title, panels, &layout)
                .map_err(|e| OutputError::plot(path, e))
        } else {
            draw(SVGBackend::new(tmp, size).into_drawing_area(), title, panels, &layout)
                .map_err(|e| OutputError::plot(path, e))
        }
    })
}

fn check(panels: &[ContourPanel<'_>]) -> Result<(), OutputError> {
    if panels.is_empty() {
        return Err(OutputError::Data("a contour figure needs at least one panel".into()));
    }
    for (k, p) in panels.iter().enumerate() {
        let n = p.positions.len();
        if p.temperatures.len() != n {
            return Err(OutputError::Data(format!(
                "panel {k} `{}`: {} temperatures for {n} nodes",
                p.title,
                p.temperatures.len()
            )));
        }
        for (i, f) in p.faces.iter().enumerate() {
            if f.len() < 3 {
                return Err(OutputError::Data(format!("panel {k}: face {i} has {} nodes (at least 3)", f.len())));
            }
            if let Some(bad) = f.iter().find(|&&j| j >= n) {
                return Err(OutputError::Data(format!("panel {k}: face {i} refers to node {bad} of {n}")));
            }
        }
    }
    Ok(())
}

fn data_range(panels: &[ContourPanel<'_>]) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for t in panels.iter().flat_map(|p| p.temperatures.iter()).filter(|t| t.is_finite()) {
        lo = lo.min(*t);
        hi = hi.max(*t);
    }
    if !lo.is_finite() {
        (0.0, 1.0)
    } else if hi - lo < 1e-9 * lo.abs().max(1.0) {
        (lo - 1.0, hi + 1.0)
    } else {
        (lo, hi)
    }
}

struct Layout {
    cols: u32,
    rows: u32,
    lo: f64,
    hi: f64,
    projection: Projection,
}

/// A rainbow colour map as in FE post-processors: dark blue (cold) → cyan → yellow → dark
/// red (hot), `s` in [0, 1].
pub fn colour_map(s: f64) -> RGBColor {
    const STOPS: [(f64, [f64; 3]); 6] = [
        (0.0, [0.0, 0.0, 0.56]),
        (0.125, [0.0, 0.0, 1.0]),
        (0.375, [0.0, 1.0, 1.0]),
        (0.625, [1.0, 1.0, 0.0]),
        (0.875, [1.0, 0.0, 0.0]),
        (1.0, [0.5, 0.0, 0.0]),
    ];
    let s = if s.is_finite() { s.clamp(0.0, 1.0) } else { 0.0 };
    let k = STOPS.iter().position(|(x, _)| *x >= s).unwrap_or(STOPS.len() - 1).max(1);
    let ((x0, c0), (x1, c1)) = (STOPS[k - 1], STOPS[k]);
    let w = (s - x0) / (x1 - x0);
    let ch = |i: usize| ((c0[i] + w * (c1[i] - c0[i])) * 255.0).round() as u8;
    RGBColor(ch(0), ch(1), ch(2))
}

type DrawResult<E> = Result<(), DrawingAreaErrorKind<E>>;

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    panels: &[ContourPanel<'_>],
    l: &Layout,
) -> DrawResult<DB::ErrorType> {
    root.fill(&WHITE)?;
    let (w, h) = root.dim_in_pixel();
    let (top, body) = root.split_vertically(TITLE_ROW);
    top.draw(&Text::new(title.to_string(), (w as i32 / 2, 14), (FONT, 26).into_font().color(&BLACK).pos(centre())))?;
    let (grid, bar) = body.split_horizontally(w - BAR_COLUMN);
    let cells = grid.split_evenly((l.rows as usize, l.cols as usize));
    // One view box for all panels, equal scales on both axes.
    let proj: Vec<(f64, f64)> = panels
        .iter()
        .flat_map(|p| {
            p.positions.iter().chain(p.lines.iter().flatten()).map(|q| {
                let (a, b, _) = l.projection.project(q);
                (a, b)
            })
        })
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .collect();
    let bounds = bounds(&proj);
    let scale = {
        let (pw, ph) = (PANEL.0 as f64 - 90.0, PANEL.1 as f64 - 90.0);
        let (dx, dy) = ((bounds.1.0 - bounds.0.0).max(1e-12), (bounds.1.1 - bounds.0.1).max(1e-12));
        (pw / dx).min(ph / dy)
    };
    for (panel, cell) in panels.iter().zip(cells.iter()) {
        draw_panel(cell, panel, l, bounds, scale)?;
    }
    draw_colour_bar(&bar, l, h - TITLE_ROW)?;
    root.present()?;
    Ok(())
}

fn centre() -> plotters::style::text_anchor::Pos {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    Pos::new(HPos::Center, VPos::Top)
}

type Bounds = ((f64, f64), (f64, f64));

fn bounds(p: &[(f64, f64)]) -> Bounds {
    let mut b = ((f64::INFINITY, f64::INFINITY), (f64::NEG_INFINITY, f64::NEG_INFINITY));
    for &(x, y) in p {
        b.0.0 = b.0.0.min(x);
        b.0.1 = b.0.1.min(y);
        b.1.0 = b.1.0.max(x);
        b.1.1 = b.1.1.max(y);
    }
    if !b.0.0.is_finite() { ((0.0, 0.0), (1.0, 1.0)) } else { b }
}

fn draw_panel<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    panel: &ContourPanel<'_>,
    l: &Layout,
    b: Bounds,
    scale: f64,
) -> DrawResult<DB::ErrorType> {
    let (cw, ch) = cell.dim_in_pixel();
    cell.draw(&Text::new(panel.title.clone(), (cw as i32 / 2, 8), (FONT, 21).into_font().color(&BLACK).pos(centre())))?;
    // Centre the view box in the panel below the title, leaving room for axis labels.
    let (ox, oy) = (cw as f64 / 2.0, 40.0 + (ch as f64 - 70.0) / 2.0);
    let (mx, my) = ((b.0.0 + b.1.0) / 2.0, (b.0.1 + b.1.1) / 2.0);
    let px = |a: f64, v: f64| -> (i32, i32) {
        ((ox + (a - mx) * scale).round() as i32, (oy - (v - my) * scale).round() as i32)
    };
    // Frame and axis labels: a box around the view with its extent in metres.
    let (x0, y0) = px(b.0.0, b.1.1);
    let (x1, y1) = px(b.1.0, b.0.1);
    let frame = RGBColor(170, 170, 170);
    cell.draw(&Rectangle::new([(x0 - 6, y0 - 6), (x1 + 6, y1 + 6)], frame.stroke_width(1)))?;
    let small = (FONT, 14).into_font();
    let (hl, vl) = l.projection.labels();
    cell.draw(&Text::new(format!("{hl} = {} … {} m", tick(b.0.0), tick(b.1.0)), (x0 - 6, y1 + 10), small.clone()))?;
    cell.draw(&Text::new(format!("{vl} = {} … {} m", tick(b.0.1), tick(b.1.1)), (x0 - 6, y0 - 24), small))?;
    for line in &panel.lines {
        let pts: Vec<(i32, i32)> = line
            .iter()
            .map(|q| {
                let (a, v, _) = l.projection.project(q);
                px(a, v)
            })
            .collect();
        cell.draw(&PathElement::new(pts, RGBColor(70, 70, 70).stroke_width(3)))?;
    }
    // Painter's algorithm: far faces first.
    let q: Vec<(f64, f64, f64)> = panel.positions.iter().map(|p| l.projection.project(p)).collect();
    let mut order: Vec<(f64, usize)> = panel
        .faces
        .iter()
        .enumerate()
        .map(|(i, f)| (f.iter().map(|&n| q[n].2).sum::<f64>() / f.len() as f64, i))
        .filter(|(d, _)| d.is_finite())
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let norm = |t: f64| (t - l.lo) / (l.hi - l.lo);
    for (_, i) in order {
        let f = &panel.faces[i];
        let verts: Vec<((f64, f64), f64)> = f
            .iter()
            .map(|&n| {
                let (a, v, _) = q[n];
                let (x, y) = px(a, v);
                ((x as f64, y as f64), panel.temperatures[n])
            })
            .collect();
        let c = {
            let m = verts.len() as f64;
            let (sx, sy, st) = verts.iter().fold((0.0, 0.0, 0.0), |s, ((x, y), t)| (s.0 + x, s.1 + y, s.2 + t));
            ((sx / m, sy / m), st / m)
        };
        for k in 0..verts.len() {
            let (a, bb) = (verts[k], verts[(k + 1) % verts.len()]);
            fill_triangle(cell, [c, a, bb], &norm)?;
        }
    }
    Ok(())
}

/// Fill a pixel-space triangle with temperatures at its corners, subdivided into n² flat
/// pieces (n from its size) coloured at their centroids.
fn fill_triangle<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    v: [((f64, f64), f64); 3],
    norm: &dyn Fn(f64) -> f64,
) -> DrawResult<DB::ErrorType> {
    let span = |i: usize, j: usize| ((v[i].0.0 - v[j].0.0).hypot(v[i].0.1 - v[j].0.1)) as usize;
    let n = (span(0, 1).max(span(1, 2)).max(span(0, 2)) / 6).clamp(1, 8);
    let at = |i: usize, j: usize| {
        // Barycentric point (i/n, j/n, 1 − (i + j)/n).
        let (a, b) = (i as f64 / n as f64, j as f64 / n as f64);
        let c = 1.0 - a - b;
        let x = a * v[0].0.0 + b * v[1].0.0 + c * v[2].0.0;
        let y = a * v[0].0.1 + b * v[1].0.1 + c * v[2].0.1;
        let t = a * v[0].1 + b * v[1].1 + c * v[2].1;
        ((x, y), t)
    };
    let piece = |p: [((f64, f64), f64); 3]| {
        let t = (p[0].1 + p[1].1 + p[2].1) / 3.0;
        let pts: Vec<(i32, i32)> = p.iter().map(|((x, y), _)| (x.round() as i32, y.round() as i32)).collect();
        let col = colour_map(norm(t));
        // The outline in the same colour closes the hairline gaps between neighbours.
        area.draw(&Polygon::new(pts.clone(), col.filled()))?;
        area.draw(&PathElement::new(vec![pts[0], pts[1], pts[2], pts[0]], col.stroke_width(1)))
    };
    for i in 0..n {
        for j in 0..(n - i) {
            piece([at(i, j), at(i + 1, j), at(i, j + 1)])?;
            if i + j + 1 < n {
                piece([at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)])?;
            }
        }
    }
    Ok(())
}

fn draw_colour_bar<DB: DrawingBackend>(
    bar: &DrawingArea<DB, Shift>,
    l: &Layout,
    height: u32,
) -> DrawResult<DB::ErrorType> {
    let (x0, x1) = (20, 50);
    let (top, bottom) = (50i32, height as i32 - 50);
    bar.draw(&Text::new("T (K)", (x0 - 4, top - 36), (FONT, 18).into_font()))?;
    let steps = (bottom - top).max(1);
    for k in 0..steps {
        let s = 1.0 - k as f64 / steps as f64;
        bar.draw(&Rectangle::new([(x0, top + k), (x1, top + k + 1)], colour_map(s).filled()))?;
    }
    bar.draw(&Rectangle::new([(x0, top), (x1, bottom)], BLACK.stroke_width(1)))?;
    let label = (FONT, 16).into_font().color(&BLACK).pos(plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Left,
        plotters::style::text_anchor::VPos::Center,
    ));
    let ticks = 6;
    for k in 0..=ticks {
        let s = k as f64 / ticks as f64;
        let y = bottom - ((bottom - top) as f64 * s).round() as i32;
        let t = l.lo + s * (l.hi - l.lo);
        bar.draw(&PathElement::new(vec![(x1, y), (x1 + 6, y)], BLACK.stroke_width(1)))?;
        bar.draw(&Text::new(format!("{t:.1}"), (x1 + 10, y), label.clone()))?;
    }
    Ok(())
}
