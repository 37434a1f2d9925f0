//! The Newton iteration matrix of a mechanism, factorised by its structure:
//!
//!   S = [A  Bᵀ]      A = diag(A_1, …, A_b) over the bodies' velocity blocks,
//!       [C  0 ]      B = J (constraint Jacobian), C = J T (its SO(3) tangent form),
//!
//! with every body block A_k = M_k + K_k/β' + (γ'/β') D_k symmetric positive definite (the
//! mass matrix plus the structural tangent). Each A_k is Cholesky-factorised, A_k = L_k L_kᵀ,
//! and the constraint rows are condensed onto the Schur complement
//!
//!   Σ = C A⁻¹ Bᵀ = Σ_k V_kᵀ W_k,   W_k = L_k⁻¹ B_kᵀ,   V_k = L_k⁻¹ C_kᵀ,
//!
//! where B_k, C_k are body k's columns restricted to the constraint rows that touch it (a
//! joint couples two bodies, so each body sees a few rows). Σ (n_c × n_c, unsymmetric
//! because of T) is LU-factorised. A solve is then
//!
//!   y_k = L_k⁻¹ r_k,   Σ μ = Σ_k V_kᵀ y_k − g,   x_k = L_k⁻ᵀ (y_k − W_k μ_k).
//!
//! For the slider-crank with a 20-coordinate rod (56 unknowns) this is about a tenth of the
//! flops of a dense LU of S. When a body block is not positive definite (the
//! finite-difference tangent is unsymmetric; a body may lack inertia in some direction) the
//! caller factorises S densely instead. See docs/theory.md, "Solving the iteration matrix".

use crate::kernels;
use nalgebra::{DMatrix, DVector, Dyn, LU};
use std::ops::Range;

/// `with_n!(n, |m| body)`: `body` with `m` = n, compiled twice — once with the constant 6 (a
/// rigid body's block, where the inlined kernels then unroll: most of a factorisation's
/// kernel calls are on these short blocks, 2 % fewer instructions per step on the
/// slider-crank) and once for any n.
macro_rules! with_n {
    ($n:expr, |$m:ident| $body:expr) => {
        if $n == 6 {
            let $m = 6;
            $body
        } else {
            #[allow(clippy::redundant_locals)] // the same name in both arms keeps $body one expression
            let $m = $n;
            $body
        }
    };
}

/// One body's part of the factorisation; matrices column-major in flat buffers (the blocks
/// are small, 6–30 rows, where nalgebra's general kernels cost more in overhead than in
/// flops).
struct BodyBlock {
    /// The body's velocity range in v.
    cols: Range<usize>,
    /// The constraint rows that involve the body.
    rows: Vec<usize>,
    /// Cholesky factor L (n × n, lower triangle) and the reciprocals of its diagonal (the
    /// substitutions multiply rather than divide: a division's latency would sit on their
    /// critical path).
    l: Vec<f64>,
    inv_diag: Vec<f64>,
    /// L⁻¹ B_kᵀ and L⁻¹ C_kᵀ, n × rows.len(); `v` is not used when C_k = B_k.
    w: Vec<f64>,
    v: Vec<f64>,
    /// C_k = B_k (T = I on this body): V_k = W_k.
    v_is_w: bool,
}

impl BodyBlock {
    /// V_k (W_k when C_k = B_k).
    fn v(&self) -> &[f64] {
        if self.v_is_w { &self.w } else { &self.v }
    }
}

/// The factorised iteration matrix (see the module documentation). Built once for a
/// mechanism's sparsity ([`BlockSaddle::new`]) and refactorised in place, without
/// allocating, at every rebuild ([`BlockSaddle::factor`]).
pub struct BlockSaddle {
    blocks: Vec<BodyBlock>,
    n_v: usize,
    n_c: usize,
    schur: DMatrix<f64>,
    /// None before the first factorisation and without constraints.
    schur_lu: Option<LU<f64, Dyn, Dyn>>,
}

impl BlockSaddle {
    /// The structure: each body's velocity range and the constraint rows that involve it;
    /// `n_c` constraint rows in all.
    pub fn new(bodies: Vec<(Range<usize>, Vec<usize>)>, n_c: usize) -> Self {
        let n_v = bodies.iter().map(|(c, _)| c.end).max().unwrap_or(0);
        let blocks = bodies
            .into_iter()
            .map(|(cols, rows)| {
                let (n, m) = (cols.len(), rows.len());
                BodyBlock {
                    cols,
                    rows,
                    l: vec![0.0; n * n],
                    inv_diag: vec![0.0; n],
                    w: vec![0.0; n * m],
                    v: vec![0.0; n * m],
                    v_is_w: false,
                }
            })
            .collect();
        BlockSaddle { blocks, n_v, n_c, schur: DMatrix::zeros(n_c, n_c), schur_lu: None }
    }

    /// Factorise S from its blocks: `a` (n_v × n_v, block diagonal over the bodies; only the
    /// lower triangle of each block is read), `b` = B and `c` = C (n_c × n_v, zero outside
    /// the structure's rows; C = J T differs from B = J at most in each body's rotation
    /// columns 3..6, which is where the two are compared). `false` when a body block is not
    /// positive definite or Σ is singular to working precision (the factorisation is then
    /// unusable).
    pub fn factor(&mut self, a: &DMatrix<f64>, b: &DMatrix<f64>, c: &DMatrix<f64>) -> bool {
        #[cfg(target_arch = "x86_64")]
        if kernels::has_avx2() {
            // SAFETY: the CPU has AVX2.
            return unsafe { self.factor_avx2(a, b, c) };
        }
        self.factor_blocks(a, b, c)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn factor_avx2(&mut self, a: &DMatrix<f64>, b: &DMatrix<f64>, c: &DMatrix<f64>) -> bool {
        self.factor_blocks(a, b, c)
    }

    #[inline(always)]
    fn factor_blocks(&mut self, a: &DMatrix<f64>, b: &DMatrix<f64>, c: &DMatrix<f64>) -> bool {
        let (n_c, n_v) = (self.n_c, self.n_v);
        debug_assert!(a.shape() == (n_v, n_v) && b.shape() == (n_c, n_v) && c.shape() == (n_c, n_v));
        self.schur_lu = None;
        self.schur.as_mut_slice().fill(0.0);
        let (a, b, c) = (a.as_slice(), b.as_slice(), c.as_slice());
        for blk in &mut self.blocks {
            let (o, n) = (blk.cols.start, blk.cols.len());
            for j in 0..n {
                blk.l[j * n + j..(j + 1) * n].copy_from_slice(&a[(o + j) * n_v + o + j..(o + j) * n_v + o + n]);
            }
            if !with_n!(n, |n| cholesky_in_place(&mut blk.l, &mut blk.inv_diag, n)) {
                return false;
            }
            // When the body's rows of C equal those of B (the solver leaves T out for small
            // rotation increments) V_k = W_k: half the substitutions.
            // C = J T differs from B = J at most in each body's rotation columns 3..6.
            debug_assert!(b[o * n_c..(o + 3) * n_c] == c[o * n_c..(o + 3) * n_c]);
            debug_assert!(b[(o + 6) * n_c..(o + n) * n_c] == c[(o + 6) * n_c..(o + n) * n_c]);
            blk.v_is_w = b[(o + 3) * n_c..(o + 6) * n_c] == c[(o + 3) * n_c..(o + 6) * n_c];
            for (p, &r) in blk.rows.iter().enumerate() {
                for i in 0..n {
                    blk.w[p * n + i] = b[(o + i) * n_c + r];
                }
                if !blk.v_is_w {
                    for i in 0..n {
                        blk.v[p * n + i] = c[(o + i) * n_c + r];
                    }
                }
            }
            with_n!(n, |n| {
                forward_substitute(&blk.l, &blk.inv_diag, n, &mut blk.w);
                if !blk.v_is_w {
                    forward_substitute(&blk.l, &blk.inv_diag, n, &mut blk.v);
                }
            });
            // Σ += V_kᵀ W_k, symmetric when V_k = W_k: one triangle then.
            let v = blk.v();
            for (p, &rp) in blk.rows.iter().enumerate() {
                let vp = &v[p * n..(p + 1) * n];
                let first = if blk.v_is_w { p } else { 0 };
                for (q, &rq) in blk.rows.iter().enumerate().skip(first) {
                    let x = kernels::dot(vp, &blk.w[q * n..(q + 1) * n]);
                    self.schur[(rp, rq)] += x;
                    if blk.v_is_w && q != p {
                        self.schur[(rq, rp)] += x;
                    }
                }
            }
        }
        if n_c == 0 {
            // (nalgebra's LU does not take 0 × 0: without constraints there is no Σ.)
            return true;
        }
        if !self.schur.as_slice().iter().all(|x| x.is_finite()) {
            return false;
        }
        let lu = self.schur.clone().lu();
        // A zero pivot means redundant constraints.
        if !lu.is_invertible() {
            return false;
        }
        self.schur_lu = Some(lu);
        true
    }

    /// Solve S [x; μ] = [r; g] in place: `rhs` = [r; g] becomes [x; μ]. `false` when there is
    /// no valid factorisation.
    pub fn solve_mut(&self, rhs: &mut DVector<f64>) -> bool {
        #[cfg(target_arch = "x86_64")]
        if kernels::has_avx2() {
            // SAFETY: the CPU has AVX2.
            return unsafe { self.solve_avx2(rhs) };
        }
        self.solve_blocks(rhs)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn solve_avx2(&self, rhs: &mut DVector<f64>) -> bool {
        self.solve_blocks(rhs)
    }

    #[inline(always)]
    fn solve_blocks(&self, rhs: &mut DVector<f64>) -> bool {
        let n_v = self.n_v;
        if self.n_c > 0 && self.schur_lu.is_none() {
            return false;
        }
        let x = rhs.as_mut_slice();
        let (xv, xc) = x.split_at_mut(n_v);
        // y_k = L_k⁻¹ r_k in place; Σ μ = Σ_k V_kᵀ y_k − g.
        xc.iter_mut().for_each(|g| *g = -*g);
        for blk in &self.blocks {
            let n = blk.cols.len();
            let y = &mut xv[blk.cols.clone()];
            with_n!(n, |n| forward_substitute(&blk.l, &blk.inv_diag, n, y));
            let v = blk.v();
            for (p, &r) in blk.rows.iter().enumerate() {
                xc[r] += kernels::dot(&v[p * n..(p + 1) * n], y);
            }
        }
        if let Some(lu) = &self.schur_lu {
            let mut mu = rhs.rows_mut(n_v, self.n_c);
            if !lu.solve_mut(&mut mu) {
                return false;
            }
        }
        let x = rhs.as_mut_slice();
        let (xv, xc) = x.split_at_mut(n_v);
        // x_k = L_k⁻ᵀ (y_k − W_k μ_k).
        for blk in &self.blocks {
            let n = blk.cols.len();
            let y = &mut xv[blk.cols.clone()];
            for (p, &r) in blk.rows.iter().enumerate() {
                kernels::axpy(-xc[r], &blk.w[p * n..(p + 1) * n], y);
            }
            with_n!(n, |n| back_substitute(&blk.l, &blk.inv_diag, n, y));
        }
        true
    }
}

/// Right-looking Cholesky of the n × n column-major `l` (lower triangle read and
/// overwritten with L; the upper triangle is ignored), with `inv_diag` = 1/diag(L). `false`
/// unless positive definite.
#[inline(always)]
fn cholesky_in_place(l: &mut [f64], inv_diag: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let d = l[j * n + j];
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        let inv = 1.0 / d;
        l[j * n + j] = d;
        inv_diag[j] = inv;
        for x in &mut l[j * n + j + 1..(j + 1) * n] {
            *x *= inv;
        }
        // Trailing update: column q (> j) −= L[q, j] · column j, from row q down.
        let (head, tail) = l.split_at_mut((j + 1) * n);
        let col_j = &head[j * n..];
        for q in j + 1..n {
            let f = col_j[q];
            if f != 0.0 {
                let col_q = &mut tail[(q - j - 1) * n..(q - j) * n];
                kernels::axpy(-f, &col_j[q..], &mut col_q[q..]);
            }
        }
    }
    true
}

/// Y ← L⁻¹ Y for the columns of `y` (n × k column-major, k ≥ 0), all columns advanced
/// together at each pivot so that their dependency chains interleave.
#[inline(always)]
fn forward_substitute(l: &[f64], inv_diag: &[f64], n: usize, y: &mut [f64]) {
    for j in 0..n {
        let lj = &l[j * n + j + 1..(j + 1) * n];
        for col in y.chunks_exact_mut(n) {
            let yj = col[j] * inv_diag[j];
            col[j] = yj;
            if yj != 0.0 {
                kernels::axpy(-yj, lj, &mut col[j + 1..]);
            }
        }
    }
}

/// y ← L⁻ᵀ y (row j of Lᵀ is column j of L: a contiguous dot product).
#[inline(always)]
fn back_substitute(l: &[f64], inv_diag: &[f64], n: usize, y: &mut [f64]) {
    for j in (0..n).rev() {
        let s = kernels::dot(&l[j * n + j + 1..(j + 1) * n], &y[j + 1..n]);
        y[j] = (y[j] - s) * inv_diag[j];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A random saddle-point matrix of the solver's structure: SPD body blocks, constraint
    /// rows each touching one or two bodies, C = B with the rotation columns of some bodies
    /// turned (like J T).
    fn random_case(seed: u64) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, Vec<Range<usize>>) {
        let mut state = seed;
        let mut rnd = move || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let sizes = [6, 20, 6];
        let mut cols = Vec::new();
        let mut start = 0;
        for n in sizes {
            cols.push(start..start + n);
            start += n;
        }
        let n_v = start;
        let mut a = DMatrix::zeros(n_v, n_v);
        for r in &cols {
            let n = r.len();
            let g = DMatrix::from_fn(n, n, |_, _| rnd());
            // Widely spread scales, as in a mechanism (kg, kg m², light interface modes).
            let d = DMatrix::from_fn(n, n, |i, j| if i == j { 10f64.powf(-6.0 * (i as f64) / n as f64) } else { 0.0 });
            let blk = &g * g.transpose() * 1e-3 + d;
            a.view_mut((r.start, r.start), (n, n)).copy_from(&blk);
        }
        let touches = [(0, 1), (0, 1), (1, 2), (1, 2), (0, 0), (2, 2), (1, 1)];
        let mut b = DMatrix::zeros(0, n_v);
        for &(p, q) in &touches {
            for _ in 0..3 {
                let mut row = DMatrix::zeros(1, n_v);
                for k in [p, q] {
                    for j in cols[k].clone() {
                        if rnd() > -0.3 {
                            row[(0, j)] = rnd();
                        }
                    }
                }
                let nr = b.nrows();
                b = b.insert_row(nr, 0.0);
                b.row_mut(nr).copy_from(&row);
            }
        }
        // C differs from B on some bodies only (the others take the V = W path).
        let mut c = b.clone();
        for (i, k) in cols.iter().enumerate() {
            if (seed as usize + i) % 2 == 0 {
                continue;
            }
            for j in k.start + 3..k.start + 6 {
                let col = c.column(j) * (1.0 + 0.01 * rnd());
                c.set_column(j, &col);
            }
        }
        (a, b, c, cols)
    }

    /// The structure read off B's pattern (C has B's pattern).
    fn structure(b: &DMatrix<f64>, cols: &[Range<usize>]) -> BlockSaddle {
        let bodies = cols
            .iter()
            .map(|r| (r.clone(), (0..b.nrows()).filter(|&i| r.clone().any(|j| b[(i, j)] != 0.0)).collect()))
            .collect();
        BlockSaddle::new(bodies, b.nrows())
    }

    fn dense(a: &DMatrix<f64>, b: &DMatrix<f64>, c: &DMatrix<f64>) -> DMatrix<f64> {
        let (n_c, n_v) = b.shape();
        let mut s = DMatrix::zeros(n_v + n_c, n_v + n_c);
        s.view_mut((0, 0), (n_v, n_v)).copy_from(a);
        s.view_mut((0, n_v), (n_v, n_c)).copy_from(&b.transpose());
        s.view_mut((n_v, 0), (n_c, n_v)).copy_from(c);
        s
    }

    #[test]
    fn block_solve_satisfies_the_saddle_point_system() {
        for seed in 1..20 {
            let (a, b, c, cols) = random_case(seed);
            let s = dense(&a, &b, &c);
            let mut f = structure(&b, &cols);
            assert!(f.factor(&a, &b, &c), "factor");
            let rhs = DVector::from_fn(s.nrows(), |i, _| ((i * 7919 + seed as usize) % 13) as f64 - 6.0);
            let mut x = rhs.clone();
            assert!(f.solve_mut(&mut x));
            let res = (&s * &x - &rhs).amax() / (s.amax() * x.amax());
            assert!(res < 1e-12, "seed {seed}: relative residual {res:e}");
            let xd = s.clone().lu().solve(&rhs).unwrap();
            let diff = (&x - &xd).amax() / xd.amax();
            assert!(diff < 1e-8, "seed {seed}: block and dense solutions differ by {diff:e}");
        }
    }

    /// The baseline build (what a CPU without AVX2 runs) and the dispatched one (AVX2 here,
    /// when the machine has it) agree to rounding.
    #[test]
    fn baseline_and_dispatched_kernels_agree() {
        for seed in 1..10 {
            let (a, b, c, cols) = random_case(seed);
            let rhs = DVector::from_fn(a.nrows() + b.nrows(), |i, _| ((i * 31 + seed as usize) % 11) as f64 - 5.0);
            let (mut f1, mut f2) = (structure(&b, &cols), structure(&b, &cols));
            assert!(f1.factor_blocks(&a, &b, &c) && f2.factor(&a, &b, &c));
            let (mut x1, mut x2) = (rhs.clone(), rhs.clone());
            assert!(f1.solve_blocks(&mut x1) && f2.solve_mut(&mut x2));
            let diff = (&x1 - &x2).amax() / x1.amax();
            assert!(diff < 1e-12, "seed {seed}: {diff:e}");
        }
    }

    #[test]
    fn without_constraints_the_solve_is_the_block_inverse() {
        let (a, b, _, cols) = random_case(7);
        let none = DMatrix::zeros(0, b.ncols());
        let mut f = BlockSaddle::new(cols.iter().map(|r| (r.clone(), Vec::new())).collect(), 0);
        assert!(f.factor(&a, &none, &none));
        let rhs = DVector::from_fn(a.nrows(), |i, _| (i % 5) as f64 - 2.0);
        let mut x = rhs.clone();
        assert!(f.solve_mut(&mut x));
        assert!((&a * &x - &rhs).amax() < 1e-9 * a.amax() * x.amax());
    }

    #[test]
    fn a_body_block_that_is_not_positive_definite_is_refused() {
        let (mut a, b, c, cols) = random_case(3);
        a[(7, 7)] = -1.0;
        assert!(!structure(&b, &cols).factor(&a, &b, &c));
    }

    #[test]
    fn redundant_constraints_are_refused() {
        let (a, mut b, mut c, cols) = random_case(5);
        let r0 = b.row(0).clone_owned();
        b.row_mut(1).copy_from(&r0);
        let c0 = c.row(0).clone_owned();
        c.row_mut(1).copy_from(&c0);
        assert!(!structure(&b, &cols).factor(&a, &b, &c));
    }
}
