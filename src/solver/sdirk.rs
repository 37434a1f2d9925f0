//! The implicit integrator of first-order systems ẏ = f(t, y): the 2-stage L-stable SDIRK of
//! Alexander (γ = 1 − 1/√2, order 2, stiffly accurate) with modified Newton on a
//! finite-difference Jacobian. It integrates the FMU's co-simulation steps
//! (`fmi::core::Model::do_step`) and the co-simulation check's host (`check`), so both use
//! the same scheme (docs/theory.md, "External loop").

use nalgebra::{DMatrix, DVector, Dyn, LU};

/// A first-order system ẏ = f(t, y).
pub trait Ode {
    /// f(t, y) into `dy`.
    fn rate(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), String>;
}

/// γ of the scheme.
pub const GAMMA: f64 = 1.0 - std::f64::consts::FRAC_1_SQRT_2;

/// The integrator's state: the factorised Newton matrix I − h γ J and how many steps it has
/// served.
pub struct Sdirk2 {
    /// Steps a Newton matrix may serve before it is rebuilt (0: a fresh one every step).
    pub reuse: usize,
    /// Newton converges when every |δ_i| ≤ `tol` (scale_i + |y_i|).
    pub tol: f64,
    /// Newton iterations per stage before the step is declared failed.
    pub max_iterations: usize,
    lu: Option<(LU<f64, Dyn, Dyn>, f64)>,
    age: usize,
}

impl Sdirk2 {
    /// With a Newton matrix reused for `reuse` steps (rebuilt early when Newton fails).
    pub fn new(reuse: usize) -> Self {
        Sdirk2 { reuse, tol: 1e-10, max_iterations: 12, lu: None, age: 0 }
    }

    /// One step of size `h` from (t, `y`) to t + h, `scale` the states' magnitudes. With a
    /// reused Newton matrix a failed step is retried once with a fresh one; `y` is changed
    /// only on success.
    pub fn step(&mut self, ode: &mut dyn Ode, t: f64, h: f64, y: &mut [f64], scale: &[f64]) -> Result<(), String> {
        let fresh = self.lu.as_ref().is_none_or(|(_, hl)| *hl != h) || self.age >= self.reuse.max(1);
        if fresh {
            self.refresh(ode, t, h, y, scale)?;
        }
        match self.try_step(ode, t, h, y, scale) {
            Ok(x) => {
                y.copy_from_slice(&x);
                self.age += 1;
                Ok(())
            }
            Err(_) if !fresh => {
                self.refresh(ode, t, h, y, scale)?;
                let x = self.try_step(ode, t, h, y, scale)?;
                y.copy_from_slice(&x);
                self.age += 1;
                Ok(())
            }
            Err(e) => Err(e),
        }
    }

    fn refresh(&mut self, ode: &mut dyn Ode, t: f64, h: f64, y: &[f64], scale: &[f64]) -> Result<(), String> {
        let n = y.len();
        let jac = fd_jacobian(ode, t, y, scale)?;
        self.lu = Some(((DMatrix::identity(n, n) - jac * (h * GAMMA)).lu(), h));
        self.age = 0;
        Ok(())
    }

    /// The step's new state, or why Newton failed.
    fn try_step(&self, ode: &mut dyn Ode, t: f64, h: f64, y0: &[f64], scale: &[f64]) -> Result<Vec<f64>, String> {
        let Some((lu, _)) = &self.lu else { return Err("no Newton matrix".into()) };
        let n = y0.len();
        let x0 = DVector::from_column_slice(y0);
        // Stage value Y = x0 + h (known) + h γ f(t + c h, Y); returns f(Y).
        let mut stage = |c: f64, known: &DVector<f64>| -> Result<DVector<f64>, String> {
            let base = &x0 + known * h;
            let mut y = base.clone();
            let mut f = vec![0.0; n];
            for _ in 0..self.max_iterations {
                ode.rate(t + c * h, y.as_slice(), &mut f)?;
                let g = &y - &base - DVector::from_column_slice(&f) * (h * GAMMA);
                let delta = lu.solve(&(-g)).ok_or("singular Newton matrix")?;
                y += &delta;
                if !delta.iter().all(|d| d.is_finite()) {
                    return Err("the Newton iteration diverged".into());
                }
                if (0..n).all(|i| delta[i].abs() <= self.tol * (scale[i] + y[i].abs())) {
                    ode.rate(t + c * h, y.as_slice(), &mut f)?;
                    return Ok(DVector::from_column_slice(&f));
                }
            }
            Err("Newton iteration did not converge".into())
        };
        let k1 = stage(GAMMA, &DVector::zeros(n))?;
        let k2 = stage(1.0, &(&k1 * (1.0 - GAMMA)))?;
        Ok((x0 + (k1 * (1.0 - GAMMA) + k2 * GAMMA) * h).as_slice().to_vec())
    }
}

/// ∂f/∂y by forward differences, step √ε · max(|y_j|, scale_j).
pub fn fd_jacobian(ode: &mut dyn Ode, t: f64, y: &[f64], scale: &[f64]) -> Result<DMatrix<f64>, String> {
    let n = y.len();
    let mut f0 = vec![0.0; n];
    ode.rate(t, y, &mut f0)?;
    let mut j = DMatrix::zeros(n, n);
    let mut yp = y.to_vec();
    let mut fp = vec![0.0; n];
    for c in 0..n {
        let d = f64::EPSILON.sqrt() * y[c].abs().max(scale[c]);
        yp[c] = y[c] + d;
        ode.rate(t, &yp, &mut fp)?;
        yp[c] = y[c];
        for r in 0..n {
            j[(r, c)] = (fp[r] - f0[r]) / d;
        }
    }
    Ok(j)
}
