//! The project's own eigensolver for the lowest eigenpairs of a sparse symmetric-definite
//! pencil `K v = λ M v` (K symmetric positive semi-definite, M symmetric positive
//! definite): the fixed-interface structural modes (K_ii, M_ii) and thermal modes
//! (K_T,ii + H_ii, C_ii) of the Craig-Bampton reduction (docs/theory.md, "Thermal modes").
//!
//! Method (sparse path): shift-invert block Lanczos on a faer sparse Cholesky of
//! `K − σM`, with full M-reorthogonalisation and thick restarts.
//!
//! * The operator `Op = (K − σM)⁻¹ M` is self-adjoint in the M-inner product; its largest
//!   eigenvalues `ν = 1/(λ − σ)` belong to the eigenvalues λ nearest above σ.
//! * The start block is `Op R` for a random R (deterministic seed, so runs repeat).
//! * The basis V is kept M-orthonormal (block classical Gram-Schmidt twice, then a
//!   rank-revealing M-orthonormalisation inside the new block); the projection
//!   `T = Vᵀ M Op V` is filled explicitly from the Gram-Schmidt coefficients, so a random
//!   vector that replaces a deflated direction (an invariant subspace was found) needs no
//!   special treatment.
//! * M > 0 is proven by a sparse Cholesky of M (the M-inner product needs it; an
//!   indefinite M with K − σM > 0 would otherwise run without visible trouble).
//! * The block is larger than any multiplicity met in practice (default
//!   `min(count + 8, 2 count)`), so exact pairs of a round or square bar are all found: a
//!   block Krylov space captures an eigenspace of multiplicity up to the block size.
//! * When the basis is full (`count + 6 p` columns) it is restarted from the best
//!   `count + p` Ritz vectors of T plus the unexpanded last block; this keeps the Krylov
//!   relation (`Op Y = Y Θ + F B`), so the kept space loses nothing.
//! * The reported pairs come from a final Rayleigh-Ritz of (K, M) on the converged Ritz
//!   vectors, which makes them exactly M-orthonormal.
//!
//! Convergence test, per Ritz pair (θ its Rayleigh quotient `yᵀKy / yᵀMy`, y the Ritz
//! vector), on the true residual `r = K y − θ M y` (2-norms):
//!
//! `‖r‖ ≤ tol · (|θ| + |σ|) · ‖M y‖`  or  `‖r‖ ≤ 100 ε (‖K‖₁ + |θ| ‖M‖₁) ‖y‖`.
//!
//! The first is the relative residual `‖K y − θ M y‖ / ‖K y‖` (for an eigenvector
//! `‖K y‖ = |θ| ‖M y‖`), with |σ| added so that zero eigenvalues of a free body, found with
//! a negative shift, are measured on the scale of the shift. The second accepts a residual
//! that is at the rounding level of evaluating `K y` itself: on a fine FE mesh
//! `‖K‖ / λ₁` can reach 10⁷ or more and a relative residual of 10⁻¹⁰ is then below what
//! double precision can represent. Eigenvalue errors are quadratic in the residual.
//!
//! Small problems (dimension ≤ [`DENSE_LIMIT`], or `count ≥ dim / 2`) take a dense path:
//! Cholesky-reduce the pencil, `L⁻¹ K L⁻ᵀ`, and nalgebra's `SymmetricEigen` (scaled by a
//! power of two to unit size first). faer's `partial_self_adjoint_eigen` is not used: it
//! hangs on repeated eigenvalues.

use super::linalg::{self, Cholesky, LinalgError};
use crate::fe::Sparse;
use nalgebra::DMatrix;

/// Problems up to this dimension are solved densely.
pub const DENSE_LIMIT: usize = 400;

/// Options of [`lowest_eigenpairs`].
#[derive(Clone, Debug, PartialEq)]
pub struct EigenOptions {
    /// Shift σ: the factorised matrix is `K − σM`, which must be positive definite, so σ
    /// must lie below the lowest eigenvalue. Use a negative shift when K is singular (a
    /// free-free or insulated body has zero eigenvalues), e.g. −(a small fraction of the
    /// lowest elastic eigenvalue).
    pub shift: f64,
    /// Relative residual a Ritz pair must reach (see the module docs).
    pub tol: f64,
    /// Most block iterations (one batched solve with `K − σM` each).
    pub max_iterations: usize,
    /// Block size; `None` chooses `min(count + 8, 2 count)`. It must exceed the largest
    /// multiplicity among the wanted eigenvalues.
    pub block_size: Option<usize>,
    /// Prove M > 0 by a sparse Cholesky of M before iterating (about the cost of the
    /// factorisation of K − σM). A caller whose M is positive definite by construction
    /// (a consistent FE mass or capacity matrix of valid elements) may turn it off; the
    /// cheap checks (positive diagonal, `yᵀMy > 0` for every basis block) stay.
    pub check_mass: bool,
}

impl Default for EigenOptions {
    fn default() -> Self {
        EigenOptions { shift: 0.0, tol: 1e-10, max_iterations: 300, block_size: None, check_mass: true }
    }
}

/// The lowest eigenpairs: ascending `values`, and `vectors` (one column per value)
/// M-orthonormal, `Vᵀ M V = I`.
#[derive(Clone, Debug, PartialEq)]
pub struct Eigenpairs {
    pub values: Vec<f64>,
    pub vectors: DMatrix<f64>,
}

/// Why the eigenpairs could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum EigenError {
    #[error("the pencil needs square K and M of one size, got K {k_rows}×{k_cols} and M {m_rows}×{m_cols}")]
    Shape { k_rows: usize, k_cols: usize, m_rows: usize, m_cols: usize },
    #[error("the factorisation has dimension {factor} but the pencil has dimension {dim}")]
    FactorDimension { factor: usize, dim: usize },
    #[error("asked for {count} eigenpairs of a pencil of dimension {dim}")]
    TooMany { count: usize, dim: usize },
    #[error("invalid eigensolver options: {0}")]
    Options(String),
    #[error("{matrix} has a non-finite entry: {source}")]
    NotFinite { matrix: &'static str, source: LinalgError },
    #[error("the mass (capacity) matrix M is not positive definite: {0}")]
    MassNotPositiveDefinite(String),
    #[error(
        "K − σM with shift σ = {shift} is not positive definite ({source}); the shift must lie \
         below the lowest eigenvalue — use a negative shift when K is singular (free-free or \
         insulated body)"
    )]
    ShiftNotBelowSpectrum { shift: f64, source: LinalgError },
    #[error(
        "the eigensolver did not converge: {converged} of {requested} eigenpairs reached the \
         relative residual {tol:e} after {iterations} block iterations (worst residual {worst:e})"
    )]
    NotConverged { converged: usize, requested: usize, iterations: usize, tol: f64, worst: f64 },
}

/// The lowest `count` eigenpairs of the pencil (K, M); see the module docs for the method
/// and the convergence test. `count = 0` gives an empty result.
pub fn lowest_eigenpairs(k: &Sparse, m: &Sparse, count: usize, opts: &EigenOptions) -> Result<Eigenpairs, EigenError> {
    let n = check_pencil(k, m, count, opts)?;
    if count == 0 {
        return Ok(empty(n));
    }
    if use_dense(n, count) {
        return dense_eigenpairs(k, m, count);
    }
    let shifted = if opts.shift == 0.0 { k.clone() } else { linalg::sparse_add(k, -opts.shift, m) };
    let factor =
        Cholesky::new(&shifted).map_err(|source| EigenError::ShiftNotBelowSpectrum { shift: opts.shift, source })?;
    block_lanczos(&factor, k, m, count, opts, &mut |_| {})
}

/// As [`lowest_eigenpairs`], reusing a factorisation `factor` of `K − σM` with
/// σ = `opts.shift` (e.g. the factorisation of K_ii the constraint modes need anyway).
pub fn lowest_eigenpairs_with(
    factor: &Cholesky,
    k: &Sparse,
    m: &Sparse,
    count: usize,
    opts: &EigenOptions,
) -> Result<Eigenpairs, EigenError> {
    let n = check_pencil(k, m, count, opts)?;
    if factor.dim() != n {
        return Err(EigenError::FactorDimension { factor: factor.dim(), dim: n });
    }
    if count == 0 {
        return Ok(empty(n));
    }
    if use_dense(n, count) {
        return dense_eigenpairs(k, m, count);
    }
    block_lanczos(factor, k, m, count, opts, &mut |_| {})
}

/// Progress of the block Lanczos iteration, reported after each block iteration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EigenProgress {
    /// Block iterations done.
    pub iteration: usize,
    /// Wanted pairs converged so far (consecutively from the lowest).
    pub converged: usize,
    /// Pairs wanted.
    pub requested: usize,
}

/// As [`lowest_eigenpairs_with`], telling `progress` after every block iteration how many
/// pairs have converged (the dense path reports once, at the end).
pub fn lowest_eigenpairs_with_progress(
    factor: &Cholesky,
    k: &Sparse,
    m: &Sparse,
    count: usize,
    opts: &EigenOptions,
    progress: &mut dyn FnMut(EigenProgress),
) -> Result<Eigenpairs, EigenError> {
    let n = check_pencil(k, m, count, opts)?;
    if factor.dim() != n {
        return Err(EigenError::FactorDimension { factor: factor.dim(), dim: n });
    }
    if count == 0 {
        return Ok(empty(n));
    }
    if use_dense(n, count) {
        let pairs = dense_eigenpairs(k, m, count)?;
        progress(EigenProgress { iteration: 1, converged: count, requested: count });
        return Ok(pairs);
    }
    block_lanczos(factor, k, m, count, opts, progress)
}

fn empty(n: usize) -> Eigenpairs {
    Eigenpairs { values: Vec::new(), vectors: DMatrix::zeros(n, 0) }
}

fn use_dense(n: usize, count: usize) -> bool {
    n <= DENSE_LIMIT || 2 * count >= n
}

/// Validate shapes, count and options; return the dimension.
fn check_pencil(k: &Sparse, m: &Sparse, count: usize, opts: &EigenOptions) -> Result<usize, EigenError> {
    let n = k.nrows();
    if k.ncols() != n || m.nrows() != n || m.ncols() != n {
        return Err(EigenError::Shape { k_rows: k.nrows(), k_cols: k.ncols(), m_rows: m.nrows(), m_cols: m.ncols() });
    }
    if count > n {
        return Err(EigenError::TooMany { count, dim: n });
    }
    if !(opts.tol > 0.0 && opts.tol < 1.0) {
        return Err(EigenError::Options(format!("tol must lie in (0, 1), got {}", opts.tol)));
    }
    if !opts.shift.is_finite() {
        return Err(EigenError::Options(format!("shift must be finite, got {}", opts.shift)));
    }
    if opts.max_iterations == 0 {
        return Err(EigenError::Options("max_iterations must be at least 1".into()));
    }
    if opts.block_size == Some(0) {
        return Err(EigenError::Options("block_size must be at least 1".into()));
    }
    linalg::check_finite(k).map_err(|source| EigenError::NotFinite { matrix: "K", source })?;
    linalg::check_finite(m).map_err(|source| EigenError::NotFinite { matrix: "M", source })?;
    // A positive diagonal is necessary for M > 0 and costs nothing; the sparse path also
    // refuses any vector with yᵀMy ≤ 0 that it meets.
    if let Some((i, d)) = linalg::diagonal(m).into_iter().enumerate().find(|&(_, d)| !(d > 0.0)) {
        return Err(EigenError::MassNotPositiveDefinite(format!("diagonal entry {i} is {d}")));
    }
    Ok(n)
}

/// Dense path: the lowest `count` eigenpairs of the sparse pencil via dense matrices.
fn dense_eigenpairs(k: &Sparse, m: &Sparse, count: usize) -> Result<Eigenpairs, EigenError> {
    let (values, vectors) = dense_pencil(&linalg::to_dense(k), &linalg::to_dense(m), count)?;
    Ok(Eigenpairs { values, vectors })
}

/// The lowest `count` eigenpairs of the dense symmetric pencil (A, B), B positive
/// definite: `B = L Lᵀ`, eigen-decompose `L⁻¹ A L⁻ᵀ = Y Λ Yᵀ`, `V = L⁻ᵀ Y` (so
/// `Vᵀ B V = I`). Both matrices are symmetrised first.
fn dense_pencil(a: &DMatrix<f64>, b: &DMatrix<f64>, count: usize) -> Result<(Vec<f64>, DMatrix<f64>), EigenError> {
    let n = a.nrows();
    let sym = |x: &DMatrix<f64>| (x + x.transpose()) * 0.5;
    let chol = nalgebra::Cholesky::new(sym(b))
        .ok_or_else(|| EigenError::MassNotPositiveDefinite("its dense Cholesky factorisation failed".into()))?;
    let l = chol.l();
    // L⁻¹ A, then L⁻¹ (L⁻¹ A)ᵀ = L⁻¹ A L⁻ᵀ (A symmetric).
    let la = l
        .solve_lower_triangular(&sym(a))
        .ok_or_else(|| EigenError::MassNotPositiveDefinite("its Cholesky factor is singular".into()))?;
    let c = l
        .solve_lower_triangular(&la.transpose())
        .ok_or_else(|| EigenError::MassNotPositiveDefinite("its Cholesky factor is singular".into()))?;
    // Scale by a power of two (exact) so the eigensolver works near unit size.
    let amax = c.amax();
    let scale = if amax > 0.0 && amax.is_finite() { 2f64.powi(amax.log2().round() as i32) } else { 1.0 };
    let eig = nalgebra::SymmetricEigen::new(sym(&c) / scale);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    order.truncate(count);
    let values = order.iter().map(|&i| eig.eigenvalues[i] * scale).collect();
    let y = DMatrix::from_fn(n, count, |r, c| eig.eigenvectors[(r, order[c])]);
    let v = l
        .tr_solve_lower_triangular(&y)
        .ok_or_else(|| EigenError::MassNotPositiveDefinite("its Cholesky factor is singular".into()))?;
    Ok((values, v))
}

/// Deterministic pseudo-random numbers in [−1, 1) (SplitMix64) for start blocks and for
/// directions that replace deflated ones; deterministic so runs are reproducible.
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    fn block(&mut self, n: usize, cols: usize) -> DMatrix<f64> {
        DMatrix::from_fn(n, cols, |_, _| self.next())
    }
}

/// Columns `from..to` of `v` as an owned matrix.
fn columns(v: &DMatrix<f64>, from: usize, to: usize) -> DMatrix<f64> {
    v.columns(from, to - from).into_owned()
}

/// The M-orthonormal basis of the block Lanczos iteration and its projection.
///
/// `M V` is stored next to `V` and updated with every linear combination applied to `V`,
/// so Gram-Schmidt and the in-block orthonormalisation need no product with the sparse M
/// (measured: those products took about a third of the reduction of a 130k-dof bar).
/// One sparse product per block iteration remains, `M W` for the new block W = Op F.
struct Basis<'a> {
    m: &'a Sparse,
    /// n × capacity; columns `0..len` are M-orthonormal.
    v: DMatrix<f64>,
    /// `M V`, column by column.
    mv: DMatrix<f64>,
    /// `T = Vᵀ M Op V` over the expanded columns `0..expanded`.
    t: DMatrix<f64>,
    len: usize,
    /// Columns `0..expanded` have had Op applied; `expanded..len` is the frontier block.
    expanded: usize,
    rng: Random,
}

/// A block of vectors `w` together with `M w`.
struct Block {
    w: DMatrix<f64>,
    mw: DMatrix<f64>,
}

impl Block {
    fn new(m: &Sparse, w: DMatrix<f64>) -> Block {
        let mw = linalg::sparse_times(m, &w);
        Block { w, mw }
    }

    fn ncols(&self) -> usize {
        self.w.ncols()
    }

    /// The largest M-norm among the columns.
    fn max_m_norm(&self) -> f64 {
        (0..self.ncols()).map(|j| self.w.column(j).dot(&self.mw.column(j)).abs().sqrt()).fold(0.0, f64::max)
    }

    /// Both `w` and `M w` times the small matrix `s` (a change of basis within the block).
    fn times(&self, s: &DMatrix<f64>) -> Block {
        Block { w: linalg::mul(&self.w, s), mw: linalg::mul(&self.mw, s) }
    }
}

/// `out −= a[:, 0..cols] · c` on faer's kernel.
fn subtract_product(out: &mut DMatrix<f64>, a: &DMatrix<f64>, cols: usize, c: &DMatrix<f64>) {
    if cols > 0 && out.ncols() > 0 {
        faer::linalg::matmul::matmul(
            linalg::view_mut(out),
            faer::Accum::Add,
            basis_view(a, 0, cols),
            linalg::view(c),
            -1.0,
            faer::get_global_parallelism(),
        );
    }
}

impl Basis<'_> {
    fn capacity(&self) -> usize {
        self.v.ncols()
    }

    /// One block classical Gram-Schmidt pass of the block against the basis in the
    /// M-inner product (`c = Vᵀ M w`, `w −= V c`, `M w −= (M V) c`); returns `c`.
    fn gram_schmidt(&self, b: &mut Block) -> DMatrix<f64> {
        let mut c = DMatrix::zeros(self.len, b.ncols());
        if self.len == 0 || b.ncols() == 0 {
            return c;
        }
        faer::linalg::matmul::matmul(
            linalg::view_mut(&mut c),
            faer::Accum::Replace,
            basis_view(&self.v, 0, self.len).transpose(),
            linalg::view(&b.mw),
            1.0,
            faer::get_global_parallelism(),
        );
        subtract_product(&mut b.w, &self.v, self.len, &c);
        subtract_product(&mut b.mw, &self.mv, self.len, &c);
        c
    }

    /// M-orthogonalise the block against the whole basis (block classical Gram-Schmidt
    /// twice: "twice is enough"); returns the accumulated coefficients `Vᵀ M w₀`.
    fn orthogonalise(&self, b: &mut Block) -> DMatrix<f64> {
        let first = self.gram_schmidt(b);
        first + self.gram_schmidt(b)
    }

    /// Append the block (already M-orthogonal to the basis) as a new M-orthonormal block,
    /// as far as capacity allows. Columns that (nearly) vanish — their directions are
    /// already in the basis (an invariant subspace was found, e.g. one copy of a
    /// block-diagonal pencil) — are replaced by random directions, which keeps the block
    /// full so that no eigenspace is starved. `reference` is the largest M-norm of the
    /// columns before any orthogonalisation.
    fn append(&mut self, b: Block, reference: f64) {
        let n = self.v.nrows();
        let room = self.capacity().min(n) - self.len;
        let keep = b.ncols().min(room);
        let mut b = Block { w: b.w.columns(0, keep).into_owned(), mw: b.mw.columns(0, keep).into_owned() };
        let mut reference = reference;
        // Rarely more than one round of random replacements.
        for _ in 0..4 {
            let wanted = b.ncols();
            if wanted == 0 {
                break;
            }
            let q = self.orthonormalise(b, reference);
            let got = q.ncols();
            let (nrows, start) = (n, self.len);
            self.v.as_mut_slice()[nrows * start..nrows * (start + got)].copy_from_slice(q.w.as_slice());
            self.mv.as_mut_slice()[nrows * start..nrows * (start + got)].copy_from_slice(q.mw.as_slice());
            self.len += got;
            let missing = (wanted - got).min(self.capacity().min(n) - self.len);
            if missing == 0 {
                break;
            }
            b = Block::new(self.m, self.rng.block(n, missing));
            reference = b.max_m_norm();
            self.orthogonalise(&mut b);
        }
    }

    /// M-orthonormalise the block (M-orthogonal to the basis) among itself,
    /// rank-revealing: with `G = wᵀ M w = Q D Qᵀ`, `w Q D^(-1/2)` over the directions whose
    /// M-norm exceeds 10⁻¹⁰ `reference` (the others are dropped). Done twice: the first
    /// pass loses orthogonality like ε·cond(w)², and its cancellation may disturb the
    /// orthogonality to the basis, so a Gram-Schmidt pass against the basis follows it;
    /// the second pass, on a nearly orthonormal block, changes it only at that level.
    fn orthonormalise(&self, mut b: Block, reference: f64) -> Block {
        let mut threshold = (1e-10 * reference).powi(2);
        for pass in 0..2 {
            if b.ncols() == 0 {
                break;
            }
            let g = linalg::mul_tn(&b.w, &b.mw);
            let eig = nalgebra::SymmetricEigen::new((&g + g.transpose()) * 0.5);
            let kept: Vec<usize> = (0..g.nrows()).filter(|&i| eig.eigenvalues[i] > threshold).collect();
            let s = DMatrix::from_fn(g.nrows(), kept.len(), |r, c| {
                eig.eigenvectors[(r, kept[c])] / eig.eigenvalues[kept[c]].sqrt()
            });
            b = b.times(&s);
            if pass == 0 {
                self.gram_schmidt(&mut b);
            }
            // Second pass: w is now nearly orthonormal; drop only what collapsed.
            threshold = 1e-20;
        }
        b
    }
}

/// faer view of columns `from..to` of `v`.
fn basis_view(v: &DMatrix<f64>, from: usize, to: usize) -> faer::MatRef<'_, f64> {
    let n = v.nrows();
    faer::MatRef::from_column_major_slice(&v.as_slice()[n * from..n * to], n, to - from)
}

/// Ritz pairs checked against the true residual.
struct Check {
    /// n × count Ritz vectors and K times them.
    y: DMatrix<f64>,
    ky: DMatrix<f64>,
    /// Lowest pairs (in ascending order) that passed, consecutively from the lowest.
    converged: usize,
    worst: f64,
}

/// The shift-invert block Lanczos iteration (module docs).
fn block_lanczos(
    factor: &Cholesky,
    k: &Sparse,
    m: &Sparse,
    count: usize,
    opts: &EigenOptions,
    progress: &mut dyn FnMut(EigenProgress),
) -> Result<Eigenpairs, EigenError> {
    let n = k.nrows();
    // M > 0 is what makes the M-inner product (and the answer) meaningful; with K − σM
    // positive definite an indefinite M still gives a definite pencil whose iteration
    // may run without visible trouble, so it is proven here by a Cholesky of M (about the
    // cost of the factorisation of K − σM, once) unless the caller knows it.
    if opts.check_mass {
        Cholesky::new(m).map_err(|e| EigenError::MassNotPositiveDefinite(e.to_string()))?;
    }
    let sigma = opts.shift;
    let p = opts.block_size.unwrap_or((count + 8).min(2 * count)).clamp(1, n);
    let capacity = (count + 6 * p).min(n);
    // Ritz vectors kept at a restart: the wanted ones plus a block of the next ones, which
    // keeps the gap that governs the convergence of the top wanted pairs (measured on the
    // 3D benchmark pencil: 19 block iterations against 25 keeping half a block).
    let keep = count + p;
    let k_norm = linalg::norm_1(k);
    let m_norm_1 = linalg::norm_1(m);

    let mut basis = Basis {
        m,
        v: DMatrix::zeros(n, capacity),
        mv: DMatrix::zeros(n, capacity),
        t: DMatrix::zeros(capacity, capacity),
        len: 0,
        expanded: 0,
        rng: Random(0x7468_6572_6d6f_666c),
    };
    // Start from Op R, R random: one solve damps the components along high eigenvalues
    // (which the residual test amplifies by up to ‖K‖/λ) before they enter the basis.
    let mut start = linalg::sparse_times(m, &basis.rng.block(n, p));
    factor.solve_in_place(&mut start);
    let start = Block::new(m, start);
    let reference = start.max_m_norm();
    basis.append(start, reference);

    let mut last: Option<Check> = None;
    let mut iterations = 0;
    for _ in 0..opts.max_iterations {
        iterations += 1;
        let (e, l) = (basis.expanded, basis.len);
        if l == e {
            // Nothing left to expand: the basis spans an invariant subspace and the
            // Rayleigh-Ritz result cannot improve.
            break;
        }
        // Expand the frontier block F: W = Op F = (K − σM)⁻¹ (M F), M F being stored.
        let mut w = columns(&basis.mv, e, l);
        factor.solve_in_place(&mut w);
        let mut w = Block::new(m, w);
        let reference = w.max_m_norm();
        let c = basis.orthogonalise(&mut w);
        // T[0..l, F] = Vᵀ M Op F; by the M-symmetry of Op, T[F, 0..e] is its transpose
        // and the F×F block is symmetrised.
        for (jj, j) in (e..l).enumerate() {
            for i in 0..e {
                basis.t[(i, j)] = c[(i, jj)];
                basis.t[(j, i)] = c[(i, jj)];
            }
            for (ii, i) in (e..l).enumerate() {
                basis.t[(i, j)] = 0.5 * (c[(e + ii, jj)] + c[(e + jj, ii)]);
            }
        }
        basis.expanded = l;
        basis.append(w, reference);

        if basis.expanded < count {
            progress(EigenProgress { iteration: iterations, converged: 0, requested: count });
            continue;
        }
        // Rayleigh-Ritz on the expanded space; the largest ν are the wanted pairs.
        let ne = basis.expanded;
        let eig = nalgebra::SymmetricEigen::new(basis.t.view((0, 0), (ne, ne)).into_owned());
        let mut order: Vec<usize> = (0..ne).collect();
        order.sort_by(|&i, &j| eig.eigenvalues[j].total_cmp(&eig.eigenvalues[i]));
        let s_wanted = DMatrix::from_fn(ne, count, |r, c| eig.eigenvectors[(r, order[c])]);
        let check = check_ritz(&basis, &s_wanted, k, sigma, opts.tol, k_norm, m_norm_1);
        progress(EigenProgress { iteration: iterations, converged: check.converged, requested: count });
        if check.converged == count {
            return finish(check, m, count);
        }
        last = Some(check);

        // Restart when the next expansion would not fit.
        let frontier = basis.len - basis.expanded;
        if basis.len + frontier > basis.capacity() && ne > keep {
            let s_keep = DMatrix::from_fn(ne, keep, |r, c| eig.eigenvectors[(r, order[c])]);
            let nrows = basis.v.nrows();
            // Move the frontier down to follow the kept Ritz vectors, then store them
            // (likewise for M V).
            let (y, my) = (mul_basis(&basis.v, ne, &s_keep), mul_basis(&basis.mv, ne, &s_keep));
            for (store, y) in [(&mut basis.v, y), (&mut basis.mv, my)] {
                let data = store.as_mut_slice();
                data.copy_within(ne * nrows..(ne + frontier) * nrows, keep * nrows);
                data[..keep * nrows].copy_from_slice(y.as_slice());
            }
            basis.t.fill(0.0);
            for (c, &i) in order.iter().take(keep).enumerate() {
                basis.t[(c, c)] = eig.eigenvalues[i];
            }
            basis.expanded = keep;
            basis.len = keep + frontier;
        }
    }
    let (converged, worst) = last.map(|c| (c.converged, c.worst)).unwrap_or((0, f64::INFINITY));
    Err(EigenError::NotConverged { converged, requested: count, iterations, tol: opts.tol, worst })
}

/// `V[:, 0..cols] · s`.
fn mul_basis(v: &DMatrix<f64>, cols: usize, s: &DMatrix<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(v.nrows(), s.ncols());
    faer::linalg::matmul::matmul(
        linalg::view_mut(&mut out),
        faer::Accum::Replace,
        basis_view(v, 0, cols),
        linalg::view(s),
        1.0,
        faer::get_global_parallelism(),
    );
    out
}

/// Form the wanted Ritz vectors and test each against the true residual (module docs).
/// `M y` comes from the stored `M V` (equal to the sparse product up to rounding, far
/// below the tolerance); `K y` is a sparse product.
fn check_ritz(basis: &Basis, s: &DMatrix<f64>, k: &Sparse, sigma: f64, tol: f64, k_norm: f64, m_norm: f64) -> Check {
    let y = mul_basis(&basis.v, basis.expanded, s);
    let my = mul_basis(&basis.mv, basis.expanded, s);
    let ky = linalg::sparse_times(k, &y);
    let mut passed: Vec<(f64, bool, f64)> = (0..y.ncols())
        .map(|j| {
            let (yj, kyj, myj) = (y.column(j), ky.column(j), my.column(j));
            let theta = yj.dot(&kyj) / yj.dot(&myj);
            let r = (kyj - myj * theta).norm();
            let relative = r / ((theta.abs() + sigma.abs()) * myj.norm());
            let floor = 100.0 * f64::EPSILON * (k_norm + theta.abs() * m_norm) * yj.norm();
            (theta, relative <= tol || r <= floor, relative)
        })
        .collect();
    passed.sort_by(|a, b| a.0.total_cmp(&b.0));
    let converged = passed.iter().take_while(|c| c.1).count();
    let worst = passed.iter().filter(|c| !c.1).map(|c| c.2).fold(0.0, f64::max);
    Check { y, ky, converged, worst }
}

/// Final Rayleigh-Ritz on the converged Ritz vectors: rotates within clusters of
/// (nearly) equal eigenvalues and makes the vectors exactly M-orthonormal (with `M y`
/// recomputed by the sparse product, so no rounding drift of the stored `M V` enters).
fn finish(check: Check, m: &Sparse, count: usize) -> Result<Eigenpairs, EigenError> {
    let my = linalg::sparse_times(m, &check.y);
    let a = linalg::mul_tn(&check.y, &check.ky);
    let b = linalg::mul_tn(&check.y, &my);
    let (values, z) = dense_pencil(&a, &b, count)?;
    Ok(Eigenpairs { values, vectors: linalg::mul(&check.y, &z) })
}
