//! `xcheck inspect FILE.mcap`: what a log holds, after checking that it is whole.

use std::path::PathBuf;

use crate::Error;

/// What `xcheck inspect` was asked for.
#[derive(Clone, Debug, Default)]
pub struct InspectSettings {
    /// The MCAP file.
    pub file: PathBuf,
}

/// Checks the log and describes it (channels, schemas, counts, time range, CRCs): the text for the terminal.
pub fn inspect(settings: &InspectSettings) -> Result<String, Error> {
    crate::record::inspect(&settings.file).map_err(Error::Unreadable)
}
