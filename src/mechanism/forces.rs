//! Applied force elements: a point-to-point spring-damper between two markers (or a marker
//! and a ground point), and a prescribed force and torque on a marker. Their generalized
//! forces add to the bodies' h(q, v) (docs/theory.md, "Force elements").

use super::joints::Attach;
use crate::body::Marker;
use nalgebra::{DVector, Vector3};
use std::fmt;

/// A prescribed force and torque at time t (N, N m).
pub type LoadLaw = Box<dyn Fn(f64) -> (Vector3<f64>, Vector3<f64>) + Send + Sync>;

/// A force element.
pub enum Force {
    /// Tension f = k (L − L₀) + c L̇ along the line from `a` to `b` (L = |p_b − p_a|), pulling
    /// the two points together when positive.
    SpringDamper { a: Attach, b: Attach, stiffness: f64, damping: f64, free_length: f64 },
    /// Force and torque `law(t)` on marker `marker` of body `body`, in global axes, or in
    /// the marker's axes when `marker_axes`.
    Load { body: usize, marker: usize, law: LoadLaw, marker_axes: bool },
}

impl fmt::Debug for Force {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Force::SpringDamper { a, b, stiffness, damping, free_length } => write!(
                f,
                "SpringDamper {{ a: {a:?}, b: {b:?}, stiffness: {stiffness}, damping: {damping}, free_length: {free_length} }}"
            ),
            Force::Load { body, marker, marker_axes, .. } => {
                write!(f, "Load {{ body: {body}, marker: {marker}, marker_axes: {marker_axes} }}")
            }
        }
    }
}

/// Position and velocity of an attachment point (a ground point is at rest).
fn point(a: &Attach, m: &Marker) -> (Vector3<f64>, Vector3<f64>) {
    match a {
        Attach::Ground(f) => (f.position, Vector3::zeros()),
        Attach::Marker { .. } => (m.position, m.velocity),
    }
}

/// Add `jac_vᵀ f + jac_wᵀ τ` of marker `m` (of the body at velocity offset `offset`) to `h`.
fn add_wrench(h: &mut DVector<f64>, offset: usize, m: &Marker, f: &Vector3<f64>, tau: &Vector3<f64>) {
    let n = m.jac_v.ncols();
    for j in 0..n {
        let (cv, cw) = (m.jac_v.column(j), m.jac_w.column(j));
        h[offset + j] += cv.dot(f) + cw.dot(tau);
    }
}

impl Force {
    /// The spring-damper's tension (N) and stored energy ½ k (L − L₀)² (J) for its markers'
    /// kinematics `ma`, `mb`; `None` for a load.
    pub fn tension(&self, ma: &Marker, mb: &Marker) -> Option<(f64, f64)> {
        let Force::SpringDamper { a, b, stiffness, damping, free_length } = self else { return None };
        let ((pa, va), (pb, vb)) = (point(a, ma), point(b, mb));
        let d = pb - pa;
        let l = d.norm();
        let n = if l > 0.0 { d / l } else { Vector3::zeros() };
        let stretch = l - free_length;
        Some((stiffness * stretch + damping * n.dot(&(vb - va)), 0.5 * stiffness * stretch * stretch))
    }

    /// The (force, torque) this element applies at time `t` to each of its sides (a, b),
    /// global, given their markers' kinematics (`ma`, `mb`; a load's marker is `ma` and its
    /// side b is the ground, which gets nothing).
    pub fn wrenches(&self, t: f64, ma: &Marker, mb: &Marker) -> [(Vector3<f64>, Vector3<f64>); 2] {
        let zero = Vector3::zeros();
        match self {
            Force::SpringDamper { a, b, .. } => {
                let Some((f, _)) = self.tension(ma, mb) else { return [(zero, zero); 2] };
                let d = point(b, mb).0 - point(a, ma).0;
                let l = d.norm();
                if l == 0.0 {
                    return [(zero, zero); 2];
                }
                // Tension pulls a towards b and b towards a.
                let on_a = d * (f / l);
                [(on_a, zero), (-on_a, zero)]
            }
            Force::Load { law, marker_axes, .. } => {
                let (f, tau) = law(t);
                let (f, tau) = if *marker_axes { (ma.rotation * f, ma.rotation * tau) } else { (f, tau) };
                [(f, tau), (zero, zero)]
            }
        }
    }

    /// Add this element's generalized forces at time `t` to `h`, given its markers'
    /// kinematics (see [`Force::wrenches`]) and the bodies' velocity offsets `offset(body)`.
    pub fn add_to(&self, t: f64, ma: &Marker, mb: &Marker, offset: &dyn Fn(usize) -> usize, h: &mut DVector<f64>) {
        let (a, b) = self.sides();
        for ((side, m), (f, tau)) in [(a, ma), (b, mb)].iter().zip(self.wrenches(t, ma, mb)) {
            if let Attach::Marker { body, .. } = side {
                add_wrench(h, offset(*body), m, &f, &tau);
            }
        }
    }

    /// The attachments whose markers this element reads: (side a, side b); a load reads
    /// only its marker (side b is the ground).
    pub fn sides(&self) -> (Attach, Attach) {
        match self {
            Force::SpringDamper { a, b, .. } => (*a, *b),
            Force::Load { body, marker, .. } => (
                Attach::Marker { body: *body, marker: *marker },
                Attach::Ground(super::joints::Frame::at(Vector3::zeros())),
            ),
        }
    }
}
