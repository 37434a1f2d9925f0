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

/// Layer boundaries x₀ = 0 < x₁ < … < x_n = `length` for `layers` uniform layers, graded
/// towards the stations of `refine` if given.
pub fn axial_stations(length: f64, layers: usize, refine: Option<&AxialRefinement>) -> Result<Vec<f64>, FeError> {
    let hu = length / layers as f64;
    let Some(r) = refine else {
        return Ok((0..=layers).map(|k| length * k as f64 / layers as f64).collect());
    };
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
    let s = size.min(hu);
    let k = r.growth - 1.0;
    // Layers per metre at distance d from a station: 1/min(hu, s + k d); G(d) its integral.
    let dc = (hu - s) / k;
    let g = |d: f64| if d <= dc { (1.0 + k * d / s).ln() / k } else { (hu / s).ln() / k + (d - dc) / hu };
    let mut ends = vec![0.0];
    ends.extend(&at);
    ends.push(length);
    let mut stations = vec![0.0];
    for (i, w) in ends.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        let (ra, rb) = (i > 0, i + 1 < ends.len() - 1);
        let m = 0.5 * (a + b);
        // N(x): the layer count from a to x.
        let count = |x: f64| match (ra, rb) {
            (true, true) if x <= m => g(x - a),
            (true, true) => g(m - a) + g(b - m) - g(b - x),
            (true, false) => g(x - a),
            (false, true) => g(b - a) - g(b - x),
            (false, false) => (x - a) / hu,
        };
        let total = count(b);
        let n = total.ceil().max(1.0) as usize;
        if stations.len() + n > MAX_LAYERS {
            return err(format!("more than {MAX_LAYERS} layers (size {size} m too small)"));
        }
        for j in 1..n {
            let target = total * j as f64 / n as f64;
            let (mut lo, mut hi) = (a, b);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if count(mid) < target { lo = mid } else { hi = mid }
            }
            stations.push(0.5 * (lo + hi));
        }
        stations.push(b);
    }
    Ok(stations)
}
