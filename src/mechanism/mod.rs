//! Mechanisms: ground, rigid and flexible bodies, joints (spherical, universal, revolute,
//! prismatic), drivers, and the monolithic constrained system the solver integrates.
