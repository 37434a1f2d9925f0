//! Time integrators: generalized-α for the index-3 constrained mechanical system with the
//! first-order thermal equations in the same Newton loop.
