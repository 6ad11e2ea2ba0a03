//! Compiles the reference suite into the binary (`src/embedded.rs`): the gate's two files, every reference scene
//! and the paper's tables, as `(path under reference/, text)`, so that `xcheck` judges anyone's scenes anywhere
//! and runs the reference suite outside this checkout. Cargo reruns this when anything under reference/ changes
//! (a scene added included), so the embedded copy never goes stale; tests/it/embedded.rs checks it all the same.

use std::path::{Path, PathBuf};

/// What is embedded: these files, and every `*.toml` of these folders.
const FILES: [&str; 2] = ["agreement.toml", "deviations.toml"];
const FOLDERS: [&str; 2] = ["scenes", "paper"];

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let reference = root.join("reference");
    println!("cargo:rerun-if-changed=reference");
    let mut files: Vec<String> = FILES.iter().map(|f| f.to_string()).collect();
    for folder in FOLDERS {
        let mut found: Vec<String> = std::fs::read_dir(reference.join(folder))
            .unwrap_or_else(|e| panic!("reference/{folder}: {e}"))
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .map(|p| format!("{folder}/{}", p.file_name().unwrap().to_string_lossy()))
            .collect();
        found.sort();
        files.extend(found);
    }
    let mut code = String::from(
        "/// Every embedded file: its path under reference/ and its text.\npub static FILES: &[(&str, &str)] = &[\n",
    );
    for f in &files {
        let path = reference.join(f);
        assert!(Path::new(&path).is_file(), "{}: missing", path.display());
        code += &format!("    ({f:?}, include_str!({:?})),\n", path.display().to_string());
    }
    code += "];\n";
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("reference_files.rs");
    std::fs::write(&out, code).unwrap_or_else(|e| panic!("{}: {e}", out.display()));
}
