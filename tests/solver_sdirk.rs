//! The shared implicit integrator (solver::sdirk): second order on a forced linear system
//! with a closed form, L-stable on a stiff one, and a reused Newton matrix refreshed when
//! the step changes.

use thermoflex::solver::sdirk::{Ode, Sdirk2};

/// y' = −λ (y − cos t) − sin t: y = cos t + (y₀ − 1) e^{−λ t}.
struct Relax(f64);

impl Ode for Relax {
    fn rate(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), String> {
        dy[0] = -self.0 * (y[0] - t.cos()) - t.sin();
        Ok(())
    }
}

fn error(lambda: f64, h: f64, reuse: usize) -> f64 {
    let mut ode = Relax(lambda);
    let mut y = vec![2.0];
    let mut s = Sdirk2::new(reuse);
    let n = (1.0 / h).round() as usize;
    for k in 0..n {
        s.step(&mut ode, k as f64 * h, h, &mut y, &[1.0]).unwrap();
    }
    (y[0] - (1.0f64.cos() + (-lambda).exp())).abs()
}

#[test]
fn second_order_and_l_stable() {
    let (e1, e2) = (error(2.0, 0.02, 0), error(2.0, 0.01, 0));
    println!("SDIRK2 on y' = −2 (y − cos t) − sin t: error {e1:.3e} at h = 0.02, {e2:.3e} at h = 0.01");
    let order = (e1 / e2).log2();
    assert!((order - 2.0).abs() < 0.1, "observed order {order}");
    // λ h = 1e4: the transient is gone after one step (L-stability), the solution is cos t
    // to the scheme's accuracy on the slow part.
    let stiff = error(1e6, 0.01, 5);
    assert!(stiff < 1e-5, "stiff error {stiff}");
}
