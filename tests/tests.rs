//! Integration tests of the `densest` binary: all in one test binary.

mod bad_inputs;
mod billiards;
mod fuzz_cli;
mod gsd;
mod lattice;
mod outputs;
mod run;
mod shapes_cli;
mod solids_cli;
mod standalone;
mod sweep;
mod util;
