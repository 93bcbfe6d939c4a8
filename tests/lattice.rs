//! Integration tests of `densest lattice`.
