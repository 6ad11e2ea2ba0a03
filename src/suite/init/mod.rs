//! `xcheck init [DIR]`: a folder a team can commit to gate their engine on their own scenes in CI, with nothing
//! of this repository: `scenes/` with a starting scene (and the scene schema beside it, for editors),
//! `deviations.toml` (no records yet, a comment saying how to write them), a sweep grid and a GitHub Actions
//! workflow that installs xcheck, judges the scenes (JUnit and the job's summary page) and sweeps one scene
//! over a job matrix (`--shard i/n`, then `merge`). tests/it/init.rs runs the workflow's commands.

use std::path::{Path, PathBuf};

use crate::scene::{schema, template, Scene};
use crate::Error;

/// What `init` is given.
#[derive(Clone, Debug)]
pub struct InitSettings {
    /// The folder to fill (created if missing).
    pub dir: PathBuf,
}

/// The starting scene's name (`scenes/NAME.toml`).
pub const STARTING_SCENE: &str = "first-drop";
/// The number of jobs the workflow's sweep is split over.
pub const SWEEP_SHARDS: usize = 4;
/// The workflow's path in the folder.
pub const WORKFLOW: &str = ".github/workflows/xcheck.yml";

/// Writes the folder's files (refusing, before writing any, when one of them exists) and returns them.
pub fn init(s: &InitSettings) -> Result<Vec<PathBuf>, Error> {
    let files = contents();
    let existing: Vec<String> = files
        .iter()
        .map(|(rel, _)| s.dir.join(rel))
        .filter(|p| std::fs::symlink_metadata(p).is_ok())
        .map(|p| p.display().to_string())
        .collect();
    if !existing.is_empty() {
        return Err(Error::Input(format!(
            "{}: {} already there, refusing to overwrite (init writes a new folder; `xcheck new NAME --dir {}` \
             adds a scene)",
            s.dir.display(),
            existing.join(", "),
            s.dir.join("scenes").display()
        )));
    }
    let mut written = Vec::new();
    for (rel, text) in &files {
        let path = s.dir.join(rel);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(Error::write(parent))?;
        }
        // A folder of the tree that is a link out of DIR (`scenes -> /elsewhere`) is refused, as for --out.
        crate::files::check_confined(&s.dir, &path).map_err(Error::Input)?;
        crate::files::write_atomic(&path, text.as_bytes()).map_err(Error::write(&path))?;
        written.push(path);
    }
    Ok(written)
}

/// Every file of the folder: its path in the folder and its text.
fn contents() -> Vec<(String, String)> {
    let scene = template::starting_scene(STARTING_SCENE, "./scene.schema.json");
    debug_assert!(Scene::parse(&scene, Path::new("first-drop.toml")).is_ok(), "the starting scene validates");
    let shards: Vec<String> = (1..=SWEEP_SHARDS).map(|i| i.to_string()).collect();
    let workflow = include_str!("workflow.yml")
        .replace("{version}", env!("CARGO_PKG_VERSION"))
        .replace("{scene}", STARTING_SCENE)
        .replace("{shard_list}", &shards.join(", "))
        .replace("{shards}", &SWEEP_SHARDS.to_string());
    vec![
        (format!("scenes/{STARTING_SCENE}.toml"), scene),
        ("scenes/scene.schema.json".into(), schema::scene_schema_text()),
        ("deviations.toml".into(), crate::gate::STARTER.to_string()),
        ("sweep.toml".into(), include_str!("sweep.toml").to_string()),
        (WORKFLOW.into(), workflow),
    ]
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_placeholder_of_the_workflow_is_filled() {
        let files = super::contents();
        let workflow = &files.iter().find(|(p, _)| p == super::WORKFLOW).unwrap().1;
        println!("{workflow}");
        for placeholder in ["{version}", "{scene}", "{shards}", "{shard_list}"] {
            assert!(!workflow.contains(placeholder), "{placeholder} left in the workflow");
        }
        assert!(workflow.contains(&format!("impact-xcheck@{}", env!("CARGO_PKG_VERSION"))));
        assert!(workflow.contains("shard: [1, 2, 3, 4]") && workflow.contains("--shard ${{ matrix.shard }}/4"));
    }
}
