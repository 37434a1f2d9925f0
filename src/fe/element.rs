//! Element kernels: the isoparametric map of one solid element, its validation (inverted or
//! degenerate geometry) and the element integrals every FE matrix is built from.
//!
//! With ∇N_a the physical shape-function gradients and `g` the 3N-vector (∂_i N_a at index
//! 3a + i), one pass over the Gauss points gives
//!
//! * `m = ∫ N Nᵀ dV` (N×N) — mass pattern and heat capacity (times ρ, ρc),
//! * `l = ∫ ∇N ∇Nᵀ dV` (N×N) — conductivity (times k),
//! * `s = ∫ g gᵀ dV` (3N×3N) — isotropic stiffness, since
//!   `K_ab,ij = ∫ λ ∂_i N_a ∂_j N_b + μ ∂_j N_a ∂_i N_b + μ δ_ij ∇N_a·∇N_b`
//!   = `λ s(ai,bj) + μ s(aj,bi) + μ δ_ij l_ab`,
//! * `p = ∫ g Nᵀ dV` (3N×N) — thermal stress coupling, since `D α (1,1,1,0,0,0)ᵀ` is
//!   `(3λ + 2μ) α (1,1,1,0,0,0)ᵀ` and `Bᵀ (1,1,1,0,0,0)ᵀ = g`.
//!
//! The products are dots over the quadrature points of per-point values scaled by
//! `√(w det J)` (symmetric ones computed once per pair), in buffers owned by the kernel,
//! so integrating an element allocates nothing.

use super::ElementKind;
use super::quadrature::solid_rule;
use super::shape::{eval, natural_nodes, node_count};
use nalgebra::{Matrix3, Vector3};

/// An element whose det J relative to its size cube (times the reference volume) falls
/// below this is degenerate (a well-shaped element has about 0.05–0.2).
const DEGENERATE_RATIO: f64 = 1e-8;

/// Per-kind element kernel: tabulated shape functions and reusable work buffers.
pub struct Kernel {
    pub nn: usize,
    weights: Vec<f64>,
    /// Shape values at the quadrature points, row-major (point, node).
    n_q: Vec<f64>,
    /// Natural derivatives at the quadrature points, (point, node).
    dn_q: Vec<[f64; 3]>,
    /// Natural derivatives at the element's own nodes, (node, node): det J is checked there
    /// too, since a misplaced mid-edge node can invert an element between Gauss points.
    dn_nodes: Vec<[f64; 3]>,
    reference_volume: f64,
    /// √(w det J) ∂_i N_a at index (3a + i)·nq + q, and √(w det J) N_a at a·nq + q.
    gt: Vec<f64>,
    nt: Vec<f64>,
    /// ∫ N Nᵀ dV, ∫ ∇N ∇Nᵀ dV (N×N), ∫ g gᵀ dV (3N×3N), ∫ g Nᵀ dV (3N×N), row-major.
    m: Vec<f64>,
    l: Vec<f64>,
    s: Vec<f64>,
    p: Vec<f64>,
    /// ∫ dV.
    pub volume: f64,
}

impl Kernel {
    pub fn new(kind: ElementKind) -> Self {
        let nn = node_count(kind);
        let rule = solid_rule(kind);
        let nq = rule.len();
        let mut n = vec![0.0; nn];
        let mut dn = vec![[0.0; 3]; nn];
        let (mut n_q, mut dn_q, mut weights) = (Vec::new(), Vec::new(), Vec::new());
        for &(xi, w) in rule {
            eval(kind, xi, &mut n, &mut dn);
            n_q.extend_from_slice(&n);
            dn_q.extend_from_slice(&dn);
            weights.push(w);
        }
        let mut dn_nodes = Vec::new();
        for &xi in natural_nodes(kind) {
            eval(kind, xi, &mut n, &mut dn);
            dn_nodes.extend_from_slice(&dn);
        }
        Kernel {
            nn,
            reference_volume: weights.iter().sum(),
            weights,
            n_q,
            dn_q,
            dn_nodes,
            gt: vec![0.0; 3 * nn * nq],
            nt: vec![0.0; nn * nq],
            m: vec![0.0; nn * nn],
            l: vec![0.0; nn * nn],
            s: vec![0.0; 9 * nn * nn],
            p: vec![0.0; 3 * nn * nn],
            volume: 0.0,
        }
    }

    /// Checks det J at every Gauss point and every node of the element with coordinates
    /// `x`: an error message says whether it is inverted or degenerate, and where.
    pub fn check(&self, x: &[[f64; 3]]) -> Result<(), String> {
        let nn = self.nn;
        if x.iter().flatten().any(|c| !c.is_finite()) {
            return Err("a node coordinate is not finite".into());
        }
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in x {
            for i in 0..3 {
                lo[i] = lo[i].min(p[i]);
                hi[i] = hi[i].max(p[i]);
            }
        }
        let size = ((0..3).map(|i| (hi[i] - lo[i]).powi(2)).sum::<f64>()).sqrt();
        let tol = DEGENERATE_RATIO * size.powi(3) / self.reference_volume;
        let points = self.dn_q.chunks(nn).enumerate().map(|(q, d)| (format!("Gauss point {q}"), d));
        let nodes = self.dn_nodes.chunks(nn).enumerate().map(|(a, d)| (format!("local node {a}"), d));
        for (place, dn) in points.chain(nodes) {
            let det = jacobian(x, dn).determinant();
            if det < -tol {
                return Err(format!("inverted element (det J = {det:.3e} < 0 at {place})"));
            }
            if det <= tol {
                return Err(format!("degenerate element (det J = {det:.3e} ≈ 0 at {place}, size {size:.3e} m)"));
            }
        }
        Ok(())
    }

    /// Integrates `m`, `l`, `s`, `p` and the volume for the element with coordinates `x`
    /// (which [`Kernel::check`] has accepted).
    pub fn integrate(&mut self, x: &[[f64; 3]]) {
        let nn = self.nn;
        let nq = self.weights.len();
        let n3 = 3 * nn;
        self.volume = 0.0;
        for (q, &w) in self.weights.iter().enumerate() {
            let dn = &self.dn_q[q * nn..(q + 1) * nn];
            let j = jacobian(x, dn);
            let det = j.determinant();
            // ∇N_a = J⁻ᵀ ∂N_a/∂ξ; check() has excluded singular J.
            let jit = j.try_inverse().unwrap_or_else(Matrix3::zeros).transpose();
            let dv = w * det;
            self.volume += dv;
            let r = dv.sqrt();
            for a in 0..nn {
                let g = jit * Vector3::from(dn[a]);
                for i in 0..3 {
                    self.gt[(3 * a + i) * nq + q] = r * g[i];
                }
                self.nt[a * nq + q] = r * self.n_q[q * nn + a];
            }
        }
        // Products over the quadrature points: contiguous dots of length nq.
        let dot = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
        for r in 0..n3 {
            let gr = &self.gt[r * nq..(r + 1) * nq];
            for c in r..n3 {
                let v = dot(gr, &self.gt[c * nq..(c + 1) * nq]);
                self.s[r * n3 + c] = v;
                self.s[c * n3 + r] = v;
            }
            for b in 0..nn {
                self.p[r * nn + b] = dot(gr, &self.nt[b * nq..(b + 1) * nq]);
            }
        }
        for a in 0..nn {
            for b in a..nn {
                let v = dot(&self.nt[a * nq..(a + 1) * nq], &self.nt[b * nq..(b + 1) * nq]);
                self.m[a * nn + b] = v;
                self.m[b * nn + a] = v;
                let l: f64 = (0..3).map(|i| self.s[(3 * a + i) * n3 + 3 * b + i]).sum();
                self.l[a * nn + b] = l;
                self.l[b * nn + a] = l;
            }
        }
    }

    /// ∫ N_a N_b dV from the last [`Kernel::integrate`].
    #[inline]
    pub fn m(&self, a: usize, b: usize) -> f64 {
        self.m[a * self.nn + b]
    }

    /// ∫ ∇N_a·∇N_b dV.
    #[inline]
    pub fn l(&self, a: usize, b: usize) -> f64 {
        self.l[a * self.nn + b]
    }

    /// ∫ ∂_i N_a N_b dV.
    #[inline]
    pub fn p(&self, a: usize, i: usize, b: usize) -> f64 {
        self.p[(3 * a + i) * self.nn + b]
    }

    /// Stiffness entries K(3a+i, 3b+j), i = 0..3, from the last [`Kernel::integrate`], for
    /// Lamé parameters λ, μ.
    #[inline]
    pub fn stiffness_column(&self, a: usize, b: usize, j: usize, lambda: f64, mu: f64) -> [f64; 3] {
        let n3 = 3 * self.nn;
        let row_j = &self.s[(3 * a + j) * n3 + 3 * b..(3 * a + j) * n3 + 3 * b + 3];
        let diag = mu * self.l(a, b);
        let mut out = [0.0; 3];
        for (i, o) in out.iter_mut().enumerate() {
            *o = lambda * self.s[(3 * a + i) * n3 + 3 * b + j] + mu * row_j[i] + if i == j { diag } else { 0.0 };
        }
        out
    }
}

/// J_ij = Σ_a x_a,i ∂N_a/∂ξ_j.
fn jacobian(x: &[[f64; 3]], dn: &[[f64; 3]]) -> Matrix3<f64> {
    let mut j = Matrix3::zeros();
    for (p, d) in x.iter().zip(dn) {
        for r in 0..3 {
            for c in 0..3 {
                j[(r, c)] += p[r] * d[c];
            }
        }
    }
    j
}
