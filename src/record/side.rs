//! Which simulation a part of the log belongs to (topic prefix, frame, colour, log-line name).
//!
//! Local to the log for now; a crate-wide side vocabulary is to replace it.

/// A simulation as the log names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoggedSide {
    /// The exact run under the scene's own law.
    Analytic,
    /// The exact run under the like-for-like law the engine is compared with (logged only when it differs from
    /// the scene's).
    Reference,
    /// The engine run.
    Engine,
}

impl LoggedSide {
    /// `analytic`, `reference` or `engine`: the topic prefix `/<name>/...`, the frame `<name>/body`, the name
    /// of its log lines.
    pub fn name(self) -> &'static str {
        match self {
            LoggedSide::Analytic => "analytic",
            LoggedSide::Reference => "reference",
            LoggedSide::Engine => "engine",
        }
    }
}

impl std::fmt::Display for LoggedSide {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
