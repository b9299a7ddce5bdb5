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

/// `cyb-sitl fly` of the slow indoor circle with `extra` flags, and its JSON report.
#[allow(dead_code)] // Not every test file flies the circle.
pub fn fly_circle(extra: &[&str]) -> serde_json::Value {
    let mission = root().join("missions/data/indoor_circle_slow.toml");
    let mut args = vec!["fly", "--mission", mission.to_str().unwrap(), "--json"];
    args.extend_from_slice(extra);
    let out = sitl(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}
