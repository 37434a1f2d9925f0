//! The reduced-body file: versioned, self-describing and checked. Filled in by the file work.
