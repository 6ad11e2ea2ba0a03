//! Helpers shared by the integration tests that drive the `xcheck` binary.

#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// The crate's root (where reference/ is).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `xcheck` from the crate root and prints the command, its exit code and its output.
pub fn xcheck(args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_xcheck")).current_dir(root()).args(args).output().unwrap();
    println!(
        "$ xcheck {}\nexit {:?}\n{}{}",
        args.join(" "),
        out.status.code(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// A reference scene by name (reference/scenes/<name>.toml).
pub fn reference_scene(name: &str) -> impact_xcheck::Scene {
    impact_xcheck::Scene::load(&root().join(format!("reference/scenes/{name}.toml"))).unwrap()
}
