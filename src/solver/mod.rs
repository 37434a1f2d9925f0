//! Time integrators: generalized-α (Arnold & Brüls 2007, on the group R³ × SO(3) × Rⁿ of
//! each body) for the index-3 constrained mechanical system, with the first-order
//! (thermal) states integrated by the first-order form of the same scheme in the same
//! Newton loop. See docs/theory.md, "Mechanism and integrator". [`sdirk`] integrates
//! first-order systems (the FMU's co-simulation, the co-simulation check's host).

mod generalized_alpha;
mod saddle;
pub mod sdirk;

pub use saddle::BlockSaddle;

pub use generalized_alpha::{GeneralizedAlpha, NewtonStats, SolverError, SolverOptions, StepStats, Tangent, grid_time};
