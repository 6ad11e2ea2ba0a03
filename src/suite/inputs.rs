//! Scene files from the command line: files and folders, loaded and checked before anything runs.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use crate::scene::Scene;
use crate::Error;

/// The reference suite's folder in a checkout, used when no scene is given there.
pub const DEFAULT_SCENES: &str = "reference/scenes";

/// Expands files and folders into scene files (a folder gives its `*.toml`, sorted); no input means
/// [`DEFAULT_SCENES`] in a checkout, and is an error elsewhere (the suite compiled in has no files: see
/// [`load_scenes`]).
pub fn scene_files(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, Error> {
    let defaults = [PathBuf::from(DEFAULT_SCENES)];
    if inputs.is_empty() && super::ReferenceSuite::here() != super::ReferenceSuite::Checkout {
        return Err(Error::Input(
            "no scene file or folder given (and this folder is not an impact-xcheck checkout, whose \
             reference/scenes/ is the default): name scene files or folders, or see `xcheck reference`"
                .into(),
        ));
    }
    let inputs = if inputs.is_empty() { &defaults[..] } else { inputs };
    let mut files = Vec::new();
    for p in inputs {
        if p.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| Error::Input(format!("{}: cannot read this folder: {e}", p.display())))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|x| x == "toml"))
                .collect();
            found.sort();
            if found.is_empty() {
                return Err(Error::Input(format!("{}: no *.toml scene files in this folder", p.display())));
            }
            files.extend(found);
        } else if p.is_file() {
            files.push(p.clone());
        } else {
            return Err(Error::Input(format!("{}: no such scene file or folder", p.display())));
        }
    }
    Ok(files)
}

/// Loads and validates every scene of `inputs`; two scenes may not share a name (their output folders would).
/// No input is the reference suite `suite` (the checkout's files, or the copy compiled in).
pub fn load_scenes(inputs: &[PathBuf], suite: super::ReferenceSuite) -> Result<Vec<Scene>, Error> {
    if inputs.is_empty() {
        return suite.scenes();
    }
    let mut scenes: Vec<Scene> = Vec::new();
    for f in scene_files(inputs)? {
        let s = Scene::load(&f)?;
        if let Some(prev) = scenes.iter().find(|p| p.name == s.name) {
            return Err(Error::Input(format!(
                "{}: scene name '{}' is also used by {}; output folders would collide",
                f.display(),
                s.name,
                prev.source.display()
            )));
        }
        scenes.push(s);
    }
    Ok(scenes)
}

/// The names of the scenes in folder `dir`: of each `*.toml`, its `name` and its file stem, read without
/// validating the scene (one being edited still names itself). Unreadable files give their stem only.
pub fn scene_names(dir: &Path) -> BTreeSet<String> {
    let mut names = BTreeSet::new();
    for f in scene_files(&[dir.to_path_buf()]).unwrap_or_default() {
        if let Some(stem) = f.file_stem().and_then(|s| s.to_str()) {
            names.insert(stem.to_string());
        }
        let text = crate::files::read_text(&f, crate::files::MAX_SCENE_BYTES).unwrap_or_default();
        if let Some(name) = text.parse::<toml::Table>().ok().and_then(|t| t.get("name")?.as_str().map(str::to_string)) {
            names.insert(name);
        }
    }
    names
}
