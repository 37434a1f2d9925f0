//! The project's own sparse symmetric-definite eigensolver (shift-invert block Lanczos on a
//! faer sparse Cholesky). Filled in by the eigensolver work.
