//! What probes read from a flexible body besides its markers: points of the body
//! (interpolated in the element that contains them), the deflection of a point from the
//! chord between two markers, temperatures at points and over node sets, and the stored
//! elastic and thermal energies.

use super::{BodyError, FlexibleBody};
use crate::body::Config;
use crate::fe::locate::{bounding_box, interpolation_weights};
use nalgebra::Vector3;

/// A point of a flexible body: its undeformed position (body axes) and the shape-function
/// weights of the element that contains it.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyPoint {
    /// Undeformed position, body axes, m.
    pub position: Vector3<f64>,
    /// (node, weight) over the containing element's nodes; the weights sum to one.
    weights: Vec<(usize, f64)>,
}

impl FlexibleBody {
    /// The point at `x` (body axes, m), or an error when no element of the body contains it.
    pub fn point(&self, x: [f64; 3]) -> Result<BodyPoint, BodyError> {
        let weights = interpolation_weights(&self.field.nodes, &self.field.cells, x).ok_or_else(|| {
            let (lo, hi) = bounding_box(&self.field.nodes);
            BodyError::Input {
                what: format!("point {x:?} of body `{}`", self.name),
                message: format!("no element of the body contains it (body axes, m; the mesh spans {lo:?} to {hi:?})"),
            }
        })?;
        Ok(BodyPoint { position: Vector3::from(x), weights })
    }

    /// The point at `x`, or, when no element contains it (a body without cells, a point
    /// just off a curved surface), the node nearest to it.
    pub fn point_or_nearest_node(&self, x: [f64; 3]) -> BodyPoint {
        self.point(x).unwrap_or_else(|_| {
            let d = |a: &[f64; 3]| (Vector3::from(*a) - Vector3::from(x)).norm();
            let a = (0..self.field.nodes.len())
                .min_by(|&a, &b| d(&self.field.nodes[a]).total_cmp(&d(&self.field.nodes[b])))
                .unwrap_or(0);
            let position = self.field.nodes.get(a).copied().unwrap_or(x);
            BodyPoint { position: Vector3::from(position), weights: vec![(a, 1.0)] }
        })
    }

    /// Body-frame displacement of `pt`, m.
    pub fn displacement_at(&self, pt: &BodyPoint, c: &Config) -> Vector3<f64> {
        let d = &self.field.displacement;
        let mut u = Vector3::zeros();
        for &(a, w) in &pt.weights {
            for i in 0..3 {
                let row = d.row(3 * a + i);
                let mut s = 0.0;
                for k in 0..self.n_f {
                    s += row[k] * c.p_f[k];
                }
                if self.disp_t {
                    for k in 0..self.n_t {
                        s += row[self.n_f_rb + k] * Self::p_t_at(c.p_t, k);
                    }
                }
                u[i] += w * s;
            }
        }
        u
    }

    /// Displacement of `pt` relative to the chord between the masters of interfaces `a` and
    /// `b` (their displacements interpolated linearly at the point's undeformed position
    /// along the chord), body axes, m.
    pub fn chord_deflection(&self, pt: &BodyPoint, a: usize, b: usize, c: &Config) -> Vector3<f64> {
        let (xa, xb) = (self.interfaces[a].x, self.interfaces[b].x);
        let (ua, _) = self.interface_deformed(a, c.p_f, c.p_t);
        let (ub, _) = self.interface_deformed(b, c.p_f, c.p_t);
        let chord = xb - xa;
        let s = (pt.position - xa).dot(&chord) / chord.norm_squared();
        self.displacement_at(pt, c) - ((1.0 - s) * (ua - xa) + s * (ub - xb))
    }

    /// Change of the distance between the masters of interfaces `a` and `b`, m.
    pub fn elongation_between(&self, a: usize, b: usize, c: &Config) -> f64 {
        let (ua, _) = self.interface_deformed(a, c.p_f, c.p_t);
        let (ub, _) = self.interface_deformed(b, c.p_f, c.p_t);
        (ub - ua).norm() - (self.interfaces[b].x - self.interfaces[a].x).norm()
    }

    /// Temperature at `pt`, K.
    pub fn point_temperature(&self, pt: &BodyPoint, p_t: &[f64]) -> f64 {
        if self.n_t == 0 || p_t.is_empty() {
            return self.t_ref;
        }
        let b = &self.field.temperature;
        let mut rise = 0.0;
        for &(a, w) in &pt.weights {
            let row = b.row(a);
            rise += w * (0..self.n_t).map(|k| row[k] * p_t[k]).sum::<f64>();
        }
        self.t_ref + rise
    }

    /// The nodes inside the box `min..=max` (body axes, m).
    pub fn nodes_within(&self, min: [f64; 3], max: [f64; 3]) -> Vec<usize> {
        let inside = |p: &[f64; 3]| (0..3).all(|i| p[i] >= min[i] && p[i] <= max[i]);
        self.field.nodes.iter().enumerate().filter(|(_, p)| inside(p)).map(|(a, _)| a).collect()
    }

    /// (lowest, highest, mean) nodal temperature over `nodes`, K; over the whole body (mean
    /// weighted by heat capacity) when `nodes` is `None`, by node otherwise.
    pub fn temperature_range(&self, nodes: Option<&[usize]>, p_t: &[f64]) -> (f64, f64, f64) {
        if self.n_t == 0 || p_t.is_empty() {
            return (self.t_ref, self.t_ref, self.t_ref);
        }
        let b = &self.field.temperature;
        let at = |a: usize| self.t_ref + (0..self.n_t).map(|k| b[(a, k)] * p_t[k]).sum::<f64>();
        let (mut lo, mut hi, mut sum, mut n) = (f64::INFINITY, f64::NEG_INFINITY, 0.0, 0usize);
        let mut visit = |a: usize| {
            let t = at(a);
            lo = lo.min(t);
            hi = hi.max(t);
            sum += t;
            n += 1;
        };
        match nodes {
            Some(list) => list.iter().for_each(|&a| visit(a)),
            None => (0..self.field.nodes.len()).for_each(&mut visit),
        }
        let mean = match nodes {
            Some(_) => sum / n.max(1) as f64,
            None => self.temperature_summary(p_t).1,
        };
        (lo, hi, mean)
    }

    /// Heat stored above T_ref, m c (T_mean − T_ref), J.
    pub fn thermal_energy(&self, p_t: &[f64]) -> f64 {
        self.heat_capacity * (self.temperature_summary(p_t).1 - self.t_ref)
    }

    /// Strain energy ½ ∫ (ε − ε_θ)ᵀ D (ε − ε_θ) dV of the reduced state, J:
    /// ½ p_fᵀ K̄_ff p_f + p_fᵀ K̄_fT p_T + ½ p_Tᵀ K̄_TT,ε p_T (non-negative).
    pub fn strain_energy(&self, c: &Config) -> f64 {
        let mut e = self.potential_energy(c);
        if let (Some(k), false) = (&self.k_tt_strain, c.p_t.is_empty()) {
            let pt = nalgebra::DVector::from_column_slice(&c.p_t[..self.n_t]);
            e += 0.5 * pt.dot(&(k * &pt));
        }
        e
    }

    /// The nodal rows (mesh, cells, boundary faces) the body's pictures are drawn from.
    pub fn field(&self) -> &crate::reduction::FieldRows {
        &self.field
    }

    /// The length of the diagonal of the undeformed body's bounding box, m.
    pub fn size(&self) -> f64 {
        let (lo, hi) = bounding_box(&self.field.nodes);
        (0..3).map(|i| (hi[i] - lo[i]).powi(2)).sum::<f64>().sqrt()
    }

    /// The reference temperature T_ref, K.
    pub fn reference_temperature(&self) -> f64 {
        self.t_ref
    }

    /// Number of interfaces (the body's markers).
    pub fn n_interfaces(&self) -> usize {
        self.interfaces.len()
    }
}
