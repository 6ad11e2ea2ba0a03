//! Every way a command can fail, each knowing its exit code.
//!
//! Exit codes: 0 success, 1 a check failed (the gate, a stress invariant; not an error, returned by the command),
//! 2 bad input (nothing written), 3 an output could not be written.

use std::path::PathBuf;

use crate::gate::GateFileError;
use crate::record::RecordError;
use crate::report::ReportError;
use crate::scene::SceneError;

/// A failed command.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A malformed scene file (names the file, the line and the field).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A malformed agreement or deviations file.
    #[error(transparent)]
    GateFile(#[from] GateFileError),
    /// A bad flag or input file other than the above; the text names it and says what was expected.
    #[error("{0}")]
    Input(String),
    /// An MCAP log could not be written.
    #[error(transparent)]
    Record(#[from] RecordError),
    /// An MCAP log given to read is damaged or cannot be read.
    #[error(transparent)]
    Unreadable(RecordError),
    /// A flag's value is outside what it accepts.
    #[error("{flag}: expected {expected}, found {found}")]
    Flag {
        /// The flag, as written on the command line (`--threads`).
        flag: &'static str,
        /// What it accepts.
        expected: String,
        /// What it was given.
        found: String,
    },
    /// An input file other than a scene or gate file (a sweep grid, a shard) is malformed.
    #[error("{}: {message}", path.display())]
    InputFile {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        message: String,
    },
    /// A report page or figure could not be written.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// An output could not be made or written (the message says why).
    #[error("writing {}: {message}", path.display())]
    Output {
        /// The file or folder.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// Another output file could not be written.
    #[error("writing {}: {cause}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        cause: std::io::Error,
    },
}

impl Error {
    /// The process exit code for this error: 2 for bad input, 3 for an output that could not be written.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Scene(_)
            | Error::GateFile(_)
            | Error::Input(_)
            | Error::Unreadable(_)
            | Error::Flag { .. }
            | Error::InputFile { .. } => 2,
            Error::Record(_) | Error::Report(_) | Error::Write { .. } | Error::Output { .. } => 3,
        }
    }

    /// A writing error for `path`, for `map_err`.
    pub fn write(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
        move |cause| Error::Write { path: path.to_path_buf(), cause }
    }
}
