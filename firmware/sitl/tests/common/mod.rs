//! What the tests that run the `cyb-sitl` binary share.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository's root (missions are found from it).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `cyb-sitl ARGS`, run to its end.
pub fn sitl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cyb-sitl")).args(args).output().expect("cyb-sitl runs")
}
