//! Small dense kernels of the online stage's hot loops (one body evaluation, the structured
//! factorisation of the iteration matrix): dot products, axpy and column-major
//! matrix–vector products on slices, written as plain loops the compiler vectorises.
//!
//! Hot routines are compiled twice: once for the baseline x86-64 target and once with AVX2
//! (`#[target_feature(enable = "avx2")]` on a wrapper that calls the same `#[inline(always)]`
//! body), and [`has_avx2`] picks one at run time: one binary (and one FMU) runs everywhere
//! and uses 4-wide vectors where the CPU has them. The kernels here are `#[inline(always)]`
//! so that they take the features of the routine that calls them; the two paths differ only
//! in the order of floating-point sums.

/// Whether this CPU runs the AVX2 versions (detected once; a cached flag afterwards).
#[inline(always)]
pub(crate) fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Σ a_i b_i, with four partial sums (so the loop vectorises and its additions overlap).
#[inline(always)]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = [0.0; 4];
    let (ac, bc) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ar, br) = (ac.remainder(), bc.remainder());
    for (x, y) in ac.zip(bc) {
        for k in 0..4 {
            s[k] += x[k] * y[k];
        }
    }
    let mut tail = 0.0;
    for (x, y) in ar.iter().zip(br) {
        tail += x * y;
    }
    (s[0] + s[1]) + (s[2] + s[3]) + tail
}

/// max_i |x_i| (0 for an empty slice; NaN propagates, so a non-finite vector is caught).
#[inline(always)]
pub(crate) fn amax(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m: f64, v| if v.abs() > m || v.is_nan() { v.abs() } else { m })
}

/// y ← y + α x.
#[inline(always)]
pub(crate) fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += alpha * xi;
    }
}

/// y ← A x for the column-major `a` (`y.len()` rows, `x.len()` columns).
#[inline(always)]
pub(crate) fn gemv(a: &[f64], x: &[f64], y: &mut [f64]) {
    y.fill(0.0);
    gemv_add(1.0, a, x, y);
}

/// y ← y + α A x for the column-major `a` (`y.len()` rows, `x.len()` columns).
#[inline(always)]
pub(crate) fn gemv_add(alpha: f64, a: &[f64], x: &[f64], y: &mut [f64]) {
    let m = y.len();
    debug_assert_eq!(a.len(), m * x.len());
    if m == 0 || alpha == 0.0 {
        return;
    }
    for (col, &xj) in a.chunks_exact(m).zip(x) {
        if xj != 0.0 {
            axpy(alpha * xj, col, y);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernels_agree_with_the_plain_sums() {
        let a: Vec<f64> = (0..23).map(|i| (i as f64 * 0.37).sin()).collect();
        let b: Vec<f64> = (0..23).map(|i| (i as f64 * 0.11).cos()).collect();
        let plain: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
        assert!((dot(&a, &b) - plain).abs() < 1e-14);
        // 5 × 3 column-major times a 3-vector (the 23 values cut to 15).
        let m = &a[..15];
        let x = [0.5, -1.0, 2.0];
        let mut y = [0.0; 5];
        gemv(m, &x, &mut y);
        for i in 0..5 {
            let want = m[i] * x[0] + m[5 + i] * x[1] + m[10 + i] * x[2];
            assert!((y[i] - want).abs() < 1e-15, "row {i}");
        }
        // No rows (a rigid body's empty invariants): nothing to do, no panic.
        gemv(&[], &[], &mut []);
        let mut z = b[..15].to_vec();
        axpy(2.0, m, &mut z);
        assert!(z.iter().zip(m.iter().zip(&b)).all(|(z, (m, b))| (z - (b + 2.0 * m)).abs() < 1e-15));
        // gemv_add accumulates α A x onto y.
        let mut w = [1.0; 5];
        gemv_add(-0.5, m, &x, &mut w);
        for i in 0..5 {
            assert!((w[i] - (1.0 - 0.5 * y[i])).abs() < 1e-15, "row {i}");
        }
    }

    #[test]
    fn amax_is_the_largest_magnitude_and_propagates_nan() {
        assert_eq!(amax(&[]), 0.0);
        assert_eq!(amax(&[1.0, -3.0, 2.0]), 3.0);
        // A NaN anywhere, first or later, makes it NaN (the Newton loop stops on it).
        assert!(amax(&[f64::NAN, 5.0]).is_nan());
        assert!(amax(&[1.0, f64::NAN, 5.0]).is_nan());
        assert_eq!(amax(&[1.0, f64::NEG_INFINITY]), f64::INFINITY);
    }
}
