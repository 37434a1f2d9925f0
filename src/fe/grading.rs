//! Axial grading of the generated bars: element layers that shrink towards chosen stations
//! (where a heated patch begins or ends) and grow geometrically away from them up to the
//! uniform layer thickness. A temperature front that moves in from such a station is far
//! thinner than a uniform layer during a short run; quadratic elements that do not resolve
//! it pull their neighbours below the surrounding temperature (docs/accuracy.md).

use super::FeError;
use serde::{Deserialize, Serialize};

/// Refinement of a generated bar's layers along x.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxialRefinement {
    /// Stations x (m, strictly inside the bar) where layers are thinnest; each is a layer
    /// boundary.
    pub at: Vec<f64>,
    /// The layer thickness at the stations, m (default: the uniform layer thickness, which
    /// scenes replace by a sixth of the cross-section's element size).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub size: Option<f64>,
    /// Ratio of neighbouring layer thicknesses away from a station (1 < growth ≤ 2).
    #[serde(default = "default_growth")]
    pub growth: f64,
}

fn default_growth() -> f64 {
    1.25
}

/// The most layers a graded bar may have (beyond it the mesh is refused as too large).
pub const MAX_LAYERS: usize = 1_000_000;

/// The number of layers [`axial_stations`] makes, without making them (cheap: a scene's
/// size check runs it before anything is built).
pub fn axial_layer_count(length: f64, layers: usize, refine: Option<&AxialRefinement>) -> Result<usize, FeError> {
    match refine {
        None => Ok(layers),
        Some(r) => Ok(Grading::new(length, layers, r)?.segments.iter().map(|s| s.layers).sum()),
    }
}

/// Layer boundaries x₀ = 0 < x₁ < … < x_n = `length` for `layers` uniform layers, graded
/// towards the stations of `refine` if given.
pub fn axial_stations(length: f64, layers: usize, refine: Option<&AxialRefinement>) -> Result<Vec<f64>, FeError> {
    let Some(r) = refine else {
        return Ok((0..=layers).map(|k| length * k as f64 / layers as f64).collect());
    };
    let grading = Grading::new(length, layers, r)?;
    let mut stations = vec![0.0];
    for seg in &grading.segments {
        let total = grading.count(seg, seg.b);
        for j in 1..seg.layers {
            let target = total * j as f64 / seg.layers as f64;
            let (mut lo, mut hi) = (seg.a, seg.b);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if grading.count(seg, mid) < target { lo = mid } else { hi = mid }
            }
            stations.push(0.5 * (lo + hi));
        }
        stations.push(seg.b);
    }
    Ok(stations)
}

/// One interval between stations (or a bar end): its ends, which of them are stations, and
/// its layer count.
struct Segment {
    a: f64,
    b: f64,
    refined: (bool, bool),
    layers: usize,
}

/// The size field h(d) = min(h_u, s + (g − 1) d) at distance d from the nearest station,
/// split into segments.
struct Grading {
    hu: f64,
    s: f64,
    k: f64,
    segments: Vec<Segment>,
}

impl Grading {
    fn new(length: f64, layers: usize, r: &AxialRefinement) -> Result<Grading, FeError> {
        let hu = length / layers as f64;
        let err = |m: String| Err(FeError::Mesh(format!("axial refinement: {m}")));
        let size = r.size.unwrap_or(hu);
        if !(size.is_finite() && size > 0.0) {
            return err(format!("size = {size} m (must be > 0)"));
        }
        if size < 1e-6 * length {
            return err(format!("size = {size:e} m is below 1e-6 of the bar's length {length} m"));
        }
        if !(r.growth > 1.0 && r.growth <= 2.0) {
            return err(format!("growth = {} (must be in (1, 2])", r.growth));
        }
        let mut at = r.at.clone();
        at.sort_by(f64::total_cmp);
        for &x in &at {
            if !(x.is_finite() && x > 0.0 && x < length) {
                return err(format!("station x = {x} m is not inside the bar (0, {length}) m"));
            }
        }
        if at.windows(2).any(|w| w[1] - w[0] < 1e-9 * length) {
            return err("two stations coincide".into());
        }
        let mut grading = Grading { hu, s: size.min(hu), k: r.growth - 1.0, segments: Vec::new() };
        let mut ends = vec![0.0];
        ends.extend(&at);
        ends.push(length);
        let mut total_layers = 0;
        for (i, w) in ends.windows(2).enumerate() {
            let mut seg = Segment { a: w[0], b: w[1], refined: (i > 0, i + 1 < ends.len() - 1), layers: 0 };
            // (Less a hair, so that a whole number of uniform layers stays whole.)
            seg.layers = (grading.count(&seg, seg.b) - 1e-9).ceil().max(1.0) as usize;
            total_layers += seg.layers;
            if total_layers > MAX_LAYERS {
                return err(format!("more than {MAX_LAYERS} layers (size {size} m too small)"));
            }
            grading.segments.push(seg);
        }
        Ok(grading)
    }

    /// ∫ dx / h over distance d from a station.
    fn g(&self, d: f64) -> f64 {
        let (hu, s, k) = (self.hu, self.s, self.k);
        let dc = (hu - s) / k;
        if d <= dc { (1.0 + k * d / s).ln() / k } else { (hu / s).ln() / k + (d - dc) / hu }
    }

    /// The layer count from the segment's start to x.
    fn count(&self, seg: &Segment, x: f64) -> f64 {
        let (a, b) = (seg.a, seg.b);
        let m = 0.5 * (a + b);
        match seg.refined {
            (true, true) if x <= m => self.g(x - a),
            (true, true) => self.g(m - a) + self.g(b - m) - self.g(b - x),
            (true, false) => self.g(x - a),
            (false, true) => self.g(b - a) - self.g(b - x),
            (false, false) => (x - a) / self.hu,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stations_are_graded_towards_each_station_and_counted_alike() {
        let r = AxialRefinement { at: vec![0.12, 0.18], size: Some(1e-4), growth: 1.25 };
        let st = axial_stations(0.3, 30, Some(&r)).expect("stations");
        assert_eq!(st.len() - 1, axial_layer_count(0.3, 30, Some(&r)).expect("count"));
        for x in [0.0, 0.12, 0.18, 0.3] {
            assert!(st.iter().any(|s| (s - x).abs() < 1e-15), "{x} is a layer boundary");
        }
        let h: Vec<f64> = st.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(h.iter().all(|&v| v > 0.0 && v <= 0.01 + 1e-12), "layers within (0, h_u]");
        let worst = h.windows(2).map(|w| (w[1] / w[0]).max(w[0] / w[1])).fold(0.0, f64::max);
        assert!(worst < 1.3, "neighbouring layers differ by {worst}");
        let thinnest = h.iter().copied().fold(f64::INFINITY, f64::min);
        assert!((thinnest - 1e-4).abs() < 2e-5, "thinnest layer {thinnest}");
        // No stations: uniform, the same count as without a refinement.
        let none = AxialRefinement { at: vec![], size: None, growth: 1.25 };
        assert_eq!(axial_layer_count(0.3, 30, Some(&none)).expect("count"), 30);
    }
}
