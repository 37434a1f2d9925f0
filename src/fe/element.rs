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
//! The products are formed as `Gᵀ G` of per-point rows scaled by `√(w det J)`, in buffers
//! owned by the kernel, so integrating an element allocates nothing.

use super::quadrature::solid_rule;
use super::shape::{eval, natural_nodes, node_count};
use super::ElementKind;
use nalgebra::{DMatrix, Matrix3, Vector3};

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
    rows_g: DMatrix<f64>,
    rows_n: DMatrix<f64>,
    grad: Vec<[f64; 3]>,
    /// ∫ N Nᵀ dV.
    pub m: DMatrix<f64>,
    /// ∫ ∇N ∇Nᵀ dV.
    pub l: DMatrix<f64>,
    /// ∫ g gᵀ dV.
    pub s: DMatrix<f64>,
    /// ∫ g Nᵀ dV.
    pub p: DMatrix<f64>,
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
            rows_g: DMatrix::zeros(nq, 3 * nn),
            rows_n: DMatrix::zeros(nq, nn),
            grad: vec![[0.0; 3]; nn],
            m: DMatrix::zeros(nn, nn),
            l: DMatrix::zeros(nn, nn),
            s: DMatrix::zeros(3 * nn, 3 * nn),
            p: DMatrix::zeros(3 * nn, nn),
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
                self.grad[a] = [g[0], g[1], g[2]];
                for i in 0..3 {
                    self.rows_g[(q, 3 * a + i)] = r * g[i];
                }
                self.rows_n[(q, a)] = r * self.n_q[q * nn + a];
            }
        }
        self.m.gemm_tr(1.0, &self.rows_n, &self.rows_n, 0.0);
        self.s.gemm_tr(1.0, &self.rows_g, &self.rows_g, 0.0);
        self.p.gemm_tr(1.0, &self.rows_g, &self.rows_n, 0.0);
        for b in 0..nn {
            for a in 0..nn {
                self.l[(a, b)] = (0..3).map(|i| self.s[(3 * a + i, 3 * b + i)]).sum();
            }
        }
    }

    /// Stiffness entry K(3a+i, 3b+j) from the last [`Kernel::integrate`], for Lamé
    /// parameters λ, μ.
    #[inline]
    pub fn stiffness(&self, a: usize, i: usize, b: usize, j: usize, lambda: f64, mu: f64) -> f64 {
        let diag = if i == j { mu * self.l[(a, b)] } else { 0.0 };
        lambda * self.s[(3 * a + i, 3 * b + j)] + mu * self.s[(3 * a + j, 3 * b + i)] + diag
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
