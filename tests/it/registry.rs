//! The engines are a registered list: outside its own folder, an engine is named in code (comments and test
//! modules aside) only where a list cannot hold it, each file here with its reason.

use std::collections::BTreeMap;
use std::path::Path;

use impact_xcheck::model::EngineId;

use super::common::root;

/// The files outside an engine's folder that may name it in code, and why a list cannot replace each.
const ALLOWED: [(&str, &str); 4] = [
    ("src/model/engine.rs", "the engine's id: a closed type that scene files, the command line and records read"),
    ("src/engine/mod.rs", "the registry's one list of descriptors, beside the engines' modules"),
    ("src/engine_settings/mod.rs", "each engine's table in a scene's [engine], one typed field each"),
    ("src/engine_settings/{engine}.rs", "its settings type, below the scene that reads it (the layer order)"),
];

/// Each engine's folder and the word that names it in code (`rapier` for rapier2d and its crates' paths).
const ENGINES: [(EngineId, &str, &str); 2] =
    [(EngineId::Rapier2d, "src/engine/rapier", "rapier"), (EngineId::Box2d, "src/engine/box2d", "box2d")];

fn folder(id: EngineId) -> &'static str {
    ENGINES.iter().find(|e| e.0 == id).expect("the table names every engine").1
}

/// The source's code without comments and without the test module that ends a file.
fn code(text: &str) -> String {
    let text = text.split("#[cfg(test)]\nmod tests").next().unwrap();
    text.lines()
        .map(str::trim_start)
        .filter(|l| !l.starts_with("//"))
        .map(|l| l.split(" // ").next().unwrap())
        .collect::<Vec<_>>()
        .join("\n")
}

fn files(dir: &Path, out: &mut Vec<String>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p.strip_prefix(root()).unwrap().display().to_string());
        }
    }
}

#[test]
fn outside_its_folder_an_engine_is_named_in_at_most_four_files() {
    let mut all = Vec::new();
    files(&root().join("src"), &mut all);
    let mut named: BTreeMap<EngineId, Vec<String>> = BTreeMap::new();
    for file in &all {
        let text = code(&std::fs::read_to_string(root().join(file)).unwrap()).to_lowercase();
        for id in EngineId::ALL {
            let word = ENGINES.iter().find(|e| e.0 == id).expect("the table names every engine").2;
            if !file.starts_with(folder(id)) && text.contains(word) {
                named.entry(id).or_default().push(file.clone());
            }
        }
    }
    for id in EngineId::ALL {
        let files = named.get(&id).cloned().unwrap_or_default();
        println!("{id}: named in {} files outside {}: {files:?}", files.len(), folder(id));
        let allowed: Vec<String> = ALLOWED.iter().map(|(f, _)| f.replace("{engine}", id.name())).collect();
        let stray: Vec<&String> = files.iter().filter(|f| !allowed.contains(f)).collect();
        assert!(
            stray.is_empty(),
            "{id} is named in code outside its folder and the registry's files: {stray:?}; loop over \
             `engine::ENGINES` or its descriptor instead ({})",
            ALLOWED.iter().map(|(f, why)| format!("{f}: {why}")).collect::<Vec<_>>().join("; ")
        );
        assert!(files.len() <= 4);
        assert!(files.iter().any(|f| f == "src/engine/mod.rs"), "the scan finds the registry's list");
    }
}
