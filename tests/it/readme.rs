//! README's counts are the repository's: each number between `<!-- NAME -->` and `<!-- /NAME -->` is checked
//! against what it counts, so the README cannot go stale silently.

use crate::common::root;

/// The text between `<!-- name -->` and `<!-- /name -->` in README.md, every occurrence.
fn marked(readme: &str, name: &str) -> Vec<String> {
    let (open, close) = (format!("<!-- {name} -->"), format!("<!-- /{name} -->"));
    readme
        .match_indices(&open)
        .map(|(i, _)| {
            let rest = &readme[i + open.len()..];
            rest[..rest.find(&close).expect("closed marker")].to_string()
        })
        .collect()
}

#[test]
fn the_readme_counts_the_scenes_there_are() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let scenes = std::fs::read_dir(root().join("reference/scenes"))
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "toml"))
        .count();
    let said = marked(&readme, "scenes");
    println!("reference/scenes: {scenes} scene files; README says {said:?}");
    assert!(!said.is_empty(), "README marks its scene count");
    for s in said {
        assert_eq!(s.trim(), scenes.to_string(), "README's scene count");
    }
}
