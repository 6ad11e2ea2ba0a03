//! `xcheck validate SCENE.toml|DIR...`: every scene file checked as a run would check it (syntax, fields,
//! ranges, limits, geometry), without running anything; every error of each file, with its line and column.

use std::fmt::Write;
use std::path::PathBuf;

use crate::scene::{Omitted, Scene, SceneError, SceneNote, MAX_SHOWN_PER_KIND};
use crate::Error;

named_enum! {
    /// How `xcheck validate` prints its findings.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum ValidateFormat {
        /// One line per valid file, one per error of the others, and a summary line.
        Text = "text",
        /// A JSON array of `{file, ok, error_count, errors: [{field, expected, found, line, column, message}],
        /// omitted: [{kind, count}], notes: [text]}` (`errors` holds the first hundred of each kind, `error_count`
        /// counts all; `notes` says what a valid file should change, such as a key of a former layout).
        Json = "json",
    }
}

/// One file's result.
#[derive(Debug)]
pub struct FileCheck {
    /// The scene file.
    pub file: PathBuf,
    /// The errors found (none: the scene is valid): of each kind the first [`MAX_SHOWN_PER_KIND`].
    pub errors: Vec<SceneError>,
    /// The kinds with more errors than are in `errors`, and how many more.
    pub omitted: Vec<Omitted>,
    /// What a valid file should change though it loads (a key of a former layout).
    pub notes: Vec<SceneNote>,
}

impl FileCheck {
    /// Every error found in the file, shown or not.
    pub fn total(&self) -> usize {
        self.errors.len() + self.omitted.iter().map(|o| o.count).sum::<usize>()
    }
}

/// The result of `xcheck validate`.
#[derive(Debug)]
pub struct ValidateOutcome {
    /// Each file, in the order given (a folder's `*.toml` sorted).
    pub files: Vec<FileCheck>,
}

/// Checks every scene of `paths` (files or folders; none: the reference suite's).
pub fn validate(paths: &[PathBuf]) -> Result<ValidateOutcome, Error> {
    let files = super::scene_files(paths)?;
    let mut out: Vec<FileCheck> = Vec::new();
    let mut names: Vec<(String, PathBuf)> = Vec::new();
    for file in files {
        let mut notes = Vec::new();
        let (errors, omitted) = match Scene::load_checked(&file) {
            Ok(scene) => match names.iter().find(|(n, _)| *n == scene.name) {
                // Run together, two scenes of one name would write one output folder.
                Some((_, other)) => (
                    vec![SceneError {
                        file: file.clone(),
                        field: "name".into(),
                        expected: format!(
                            "a name no other scene given uses ({} is also '{}')",
                            other.display(),
                            scene.name
                        ),
                        found: format!("{:?}", scene.name),
                        location: None,
                    }],
                    Vec::new(),
                ),
                None => {
                    names.push((scene.name.clone(), file.clone()));
                    notes = scene.notes;
                    (Vec::new(), Vec::new())
                }
            },
            Err(e) => (e.errors, e.omitted),
        };
        out.push(FileCheck { file, errors, omitted, notes });
    }
    Ok(ValidateOutcome { files: out })
}

impl ValidateOutcome {
    /// Whether every file is valid.
    pub fn all_valid(&self) -> bool {
        self.files.iter().all(|f| f.errors.is_empty())
    }

    /// The findings in `format`.
    pub fn render(&self, format: ValidateFormat) -> String {
        match format {
            ValidateFormat::Text => self.text(),
            ValidateFormat::Json => self.json(),
        }
    }

    fn text(&self) -> String {
        let mut s = String::new();
        for f in &self.files {
            if f.errors.is_empty() {
                let _ = writeln!(s, "ok: {}", f.file.display());
            }
            for n in &f.notes {
                let shown = format!("{}: {}", f.file.display(), crate::present::terminal::scene_note(n));
                let _ = writeln!(s, "note: {}", crate::present::printable(&shown));
            }
            for e in &f.errors {
                let _ = writeln!(s, "{}", crate::present::printable(&e.to_string()));
            }
            for o in &f.omitted {
                let _ = writeln!(
                    s,
                    "{}: {} more {} (not shown: the first {MAX_SHOWN_PER_KIND} of a kind are)",
                    crate::present::printable(&f.file.display().to_string()),
                    o.count,
                    o.kind
                );
            }
        }
        let bad: Vec<&FileCheck> = self.files.iter().filter(|f| !f.errors.is_empty()).collect();
        let errors: usize = bad.iter().map(|f| f.total()).sum();
        let shown: usize = bad.iter().map(|f| f.errors.len()).sum();
        let n = self.files.len();
        let _ = match bad.len() {
            0 => writeln!(s, "{n} scene file{}: all valid", if n == 1 { "" } else { "s" }),
            b => writeln!(
                s,
                "{n} scene file{}: {b} with {errors} error{}{}",
                if n == 1 { "" } else { "s" },
                if errors == 1 { "" } else { "s" },
                if shown < errors { format!(" ({shown} shown)") } else { String::new() }
            ),
        };
        s
    }

    fn json(&self) -> String {
        let files: Vec<serde_json::Value> = self
            .files
            .iter()
            .map(|f| {
                let errors: Vec<serde_json::Value> = f
                    .errors
                    .iter()
                    .map(|e| {
                        serde_json::json!({
                            "field": e.field,
                            "expected": e.expected,
                            "found": e.found,
                            "line": e.location.map(|l| l.0),
                            "column": e.location.map(|l| l.1),
                            "message": e.to_string(),
                        })
                    })
                    .collect();
                let omitted: Vec<serde_json::Value> =
                    f.omitted.iter().map(|o| serde_json::json!({ "kind": o.kind, "count": o.count })).collect();
                serde_json::json!({
                    "file": f.file.display().to_string(),
                    "ok": f.errors.is_empty(),
                    "error_count": f.total(),
                    "errors": errors,
                    "omitted": omitted,
                    "notes": f.notes.iter().map(crate::present::terminal::scene_note).collect::<Vec<_>>(),
                })
            })
            .collect();
        crate::files::to_json_pretty(&files) + "\n"
    }
}
