//! The hook for first-order states carried by a body (the reduced heat equation of a
//! flexible body): the mechanism integrates them in the same Newton loop as the mechanical
//! states and feeds their output into the body's `Config::p_t`.

use nalgebra::DMatrix;

/// A first-order system ż = f(t, z) attached to one body, with output p_T(t, z).
///
/// The weakly coupled thermomechanical form (docs/theory.md, "Weakly coupled form") makes f independent of the
/// mechanical state, so the solver only needs ∂f/∂z, taken to be constant (the reduced
/// heat equation is linear); prescribed patch temperatures enter through `t` in `rate` and
/// `p_t`, never through their derivative.
pub trait FirstOrder: Send + Sync {
    /// Number of states z.
    fn n(&self) -> usize;
    /// ż = f(t, z), written to `out` (length n).
    fn rate(&self, t: f64, z: &[f64], out: &mut [f64]);
    /// ∂f/∂z, n × n, constant.
    fn jacobian(&self) -> DMatrix<f64>;
    /// The body's thermal coordinates p_T at (t, z) (length as the body expects).
    fn p_t(&self, t: f64, z: &[f64]) -> Vec<f64>;
}
