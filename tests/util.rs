//! Helpers shared by the integration tests.

use std::path::PathBuf;
use std::process::{Command, Output};

/// The workspace root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `densest` with the given arguments from the workspace root.
pub fn densest(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_densest")).args(args).current_dir(root()).output().expect("run densest")
}
