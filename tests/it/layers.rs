//! The layer order of src/lib.rs holds: no module uses one of a layer above its own, or a sibling of its layer.

use std::collections::BTreeMap;
use std::path::Path;

use super::common::root;

/// The layer table of lib.rs: module -> layer.
fn layers() -> BTreeMap<String, usize> {
    let lib = std::fs::read_to_string(root().join("src/lib.rs")).unwrap();
    let (begin, end) = ("<!-- layers:begin -->", "<!-- layers:end -->");
    let block = &lib[lib.find(begin).expect("lib.rs has the layer table")..lib.find(end).unwrap()];
    let mut out = BTreeMap::new();
    for line in block.lines().map(|l| l.trim_start_matches("//!").trim()) {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let Some(layer) = cells.get(1).and_then(|c| c.parse::<usize>().ok()) else { continue };
        for m in cells[2].split(',') {
            out.insert(m.trim().trim_matches('`').to_string(), layer);
        }
    }
    out
}

/// Every `(file, line number, used module)` of a `crate::X` path in code outside tests (a file's
/// `#[cfg(test)]` module, which comes last, is not the module's code).
fn uses(dir: &Path, out: &mut Vec<(String, usize, String)>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            uses(&p, out);
            continue;
        }
        if p.extension().is_none_or(|x| x != "rs") {
            continue;
        }
        let text = std::fs::read_to_string(&p).unwrap();
        let code = text.split("#[cfg(test)]").next().unwrap();
        for (n, line) in code.lines().enumerate() {
            let line = line.trim_start();
            if line.starts_with("//") {
                continue;
            }
            let line = line.split(" // ").next().unwrap();
            for (i, _) in line.match_indices("crate::") {
                let rest = &line[i + "crate::".len()..];
                let m: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                if !m.is_empty() && !line[..i].ends_with('$') {
                    out.push((p.strip_prefix(root()).unwrap().display().to_string(), n + 1, m));
                }
            }
        }
    }
}

/// The top-level module a source file belongs to (`src/present/words.rs` -> `present`).
fn module_of(file: &str) -> String {
    let rel = file.strip_prefix("src/").unwrap();
    rel.split('/').next().unwrap().trim_end_matches(".rs").to_string()
}

#[test]
fn no_import_runs_back_up_the_layers() {
    let layers = layers();
    println!("layers: {layers:?}");
    assert!(layers.len() >= 15, "the table names every top-level module");
    let mut found = Vec::new();
    uses(&root().join("src"), &mut found);
    let mut bad = Vec::new();
    let mut edges = std::collections::BTreeSet::new();
    for (file, line, used) in &found {
        let from = module_of(file);
        // `crate::Error` is the error module's type, re-exported at the root.
        let used = &if used == "Error" { "error".to_string() } else { used.clone() };
        if from == "lib" || from == "main" || &from == used {
            continue;
        }
        let (Some(a), Some(b)) = (layers.get(&from), layers.get(used)) else {
            bad.push(format!("{file}:{line}: `{from}` or `{used}` is not in lib.rs's layer table"));
            continue;
        };
        edges.insert((from.clone(), used.clone()));
        if b >= a {
            bad.push(format!("{file}:{line}: `{from}` (layer {a}) uses `{used}` (layer {b})"));
        }
    }
    println!("{} crate:: paths, {} module edges: {edges:?}", found.len(), edges.len());
    assert!(found.len() > 200, "the scan found the source's crate:: paths");
    assert!(bad.is_empty(), "imports against the layer order:\n{}", bad.join("\n"));
}

#[test]
fn every_top_level_module_has_a_layer() {
    let layers = layers();
    let lib = std::fs::read_to_string(root().join("src/lib.rs")).unwrap();
    for line in lib.lines().filter(|l| l.starts_with("pub mod ") || l.starts_with("mod ")) {
        let m = line.trim_start_matches("pub ").trim_start_matches("mod ").trim_end_matches(';');
        assert!(layers.contains_key(m), "module `{m}` has no layer in lib.rs's table");
    }
}
