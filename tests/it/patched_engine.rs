//! Judging an unreleased engine (docs/verdicts.md, "Engines under test"): the recipe's `[patch.crates-io]` makes
//! cargo resolve rapier2d, rapier2d-f64 and boxdd to local checkouts. Proven without a build: a copy of this
//! project's manifest with the recipe's section, local copies of the pinned crates (from cargo's registry) as
//! the "checkouts", and `cargo metadata --offline` resolving every engine crate to its copy.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::root;

/// `cargo metadata` of the manifest in `dir`, offline.
fn metadata(dir: &Path) -> serde_json::Value {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out =
        Command::new(cargo).args(["metadata", "--offline", "--format-version", "1"]).current_dir(dir).output().unwrap();
    assert!(out.status.success(), "cargo metadata: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The folder of package `name` as resolved in `meta`.
fn package_dir(meta: &serde_json::Value, name: &str) -> PathBuf {
    let p = meta["packages"].as_array().unwrap().iter().find(|p| p["name"] == name).unwrap_or_else(|| panic!("{name}"));
    PathBuf::from(p["manifest_path"].as_str().unwrap()).parent().unwrap().to_path_buf()
}

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let (src, dst) = (e.path(), to.join(e.file_name()));
        if e.file_type().unwrap().is_dir() {
            copy_tree(&src, &dst);
        } else {
            std::fs::copy(&src, &dst).unwrap();
        }
    }
}

#[test]
fn the_patch_recipe_resolves_every_engine_to_a_local_checkout() {
    let pinned = metadata(&root());
    let tmp = tempfile::tempdir().unwrap();
    // The "checkouts" of the engines: copies of the pinned crates, as a user's clones would be.
    let engines = ["rapier2d", "rapier2d-f64", "boxdd"];
    let mut patch = String::from("\n[patch.crates-io]\n");
    for e in engines {
        let from = package_dir(&pinned, e);
        assert!(from.to_string_lossy().contains("registry"), "{e} is pinned from crates.io: {}", from.display());
        let to = tmp.path().join("engines").join(e);
        copy_tree(&from, &to);
        patch += &format!("{e} = {{ path = {:?} }}\n", to.display().to_string());
    }
    // The project, as the recipe's copy: its manifest and lock with the recipe's section; the rest linked.
    let project = tmp.path().join("impact-xcheck");
    std::fs::create_dir_all(&project).unwrap();
    let manifest = std::fs::read_to_string(root().join("Cargo.toml")).unwrap();
    std::fs::write(project.join("Cargo.toml"), manifest + &patch).unwrap();
    std::fs::copy(root().join("Cargo.lock"), project.join("Cargo.lock")).unwrap();
    for linked in ["src", "benches", "build.rs", "reference", "README.md"] {
        std::os::unix::fs::symlink(root().join(linked), project.join(linked)).unwrap();
    }
    let patched = metadata(&project);
    for e in engines {
        let dir = package_dir(&patched, e);
        println!("{e}: pinned {} -> patched {}", package_dir(&pinned, e).display(), dir.display());
        assert_eq!(dir, tmp.path().join("engines").join(e), "{e} resolves to its local checkout");
    }
}
