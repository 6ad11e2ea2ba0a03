//! `xcheck diff BEFORE AFTER`: two result folders (or two summary.json files) side by side.

use std::path::PathBuf;

use crate::files::write_atomic;
use crate::gate::diff::{diff, Diff, ResultSet};
use crate::present;
use crate::Error;

/// What `xcheck diff` was asked for.
#[derive(Clone, Debug, Default)]
pub struct DiffSettings {
    /// The earlier results: an output folder of `xcheck run` or one summary.json.
    pub before: PathBuf,
    /// The later results, the same way.
    pub after: PathBuf,
    /// Also write the changes as a Markdown table here.
    pub markdown: Option<PathBuf>,
    /// Also write the changes as an HTML page here.
    pub html: Option<PathBuf>,
}

/// Both result sets read.
#[derive(Debug)]
pub struct DiffPlan {
    settings: DiffSettings,
    before: ResultSet,
    after: ResultSet,
}

/// What `diff` found and wrote.
#[derive(Debug)]
pub struct DiffOutcome {
    /// The changes.
    pub diff: Diff,
    /// Files written.
    pub written: Vec<PathBuf>,
}

impl DiffPlan {
    /// Reads both result sets; writes nothing.
    pub fn new(settings: DiffSettings) -> Result<DiffPlan, Error> {
        let before = ResultSet::load(&settings.before)?;
        let after = ResultSet::load(&settings.after)?;
        Ok(DiffPlan { settings, before, after })
    }

    /// Compares the sets and writes the pages asked for.
    pub fn run(self) -> Result<DiffOutcome, Error> {
        let d = diff(&self.before, &self.after);
        let mut written = Vec::new();
        for (path, page) in
            [(&self.settings.markdown, present::diff::markdown(&d)), (&self.settings.html, present::diff::html(&d))]
        {
            if let Some(p) = path {
                write_atomic(p, page.as_bytes()).map_err(Error::write(p))?;
                written.push(p.clone());
            }
        }
        Ok(DiffOutcome { diff: d, written })
    }
}
