//! The `network` motion's part of the edge: reading webs from files. So far the two CSV
//! files of a traced or user-made web ([`web_files`]); the scene type and its `[network]`
//! table join them here when the command lands (docs/architecture.md, "Adding a motion").

pub mod web_files;

pub use web_files::{
    MAX_WEB_FILE_BYTES, WebFileError, WebFileProblem, WebFiles, read_web, read_web_from, web_to_csv,
};
