//! Integration tests of the `densest` binary: all in one test binary.

mod billiards;
mod lattice;
mod util;
