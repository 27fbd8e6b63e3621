//! Why a recording could not be written.

use std::io;
use std::path::PathBuf;

/// Why a recording could not be written.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// Creating, writing or renaming the file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What failed.
        source: io::Error,
    },
    /// The Rerun SDK refused (bad URL, viewer not found, sink failure).
    #[error("rerun: {0}")]
    Rerun(String),
    /// The live viewer (`--connect`, `--spawn`) did not get the whole run: it could not be
    /// reached or spawned, it went away, or a signal came first. The files were written.
    #[error("live viewer: {0}")]
    Live(String),
    /// The MCAP writer failed.
    #[error("{path}: mcap: {message}")]
    Mcap {
        /// The file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
}
