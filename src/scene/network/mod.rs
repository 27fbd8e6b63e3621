//! The `network` motion's part of the edge: the scene type and its `[network]` table
//! ([`scene`]), the paper's radial webs as scenes ([`radial_webs`]), the silk of each thread
//! kind ([`silk`]), force histories at nodes ([`loads`]), and the two CSV files of a traced
//! or user-made web ([`web_files`]).

pub mod loads;
pub mod radial_webs;
pub mod scene;
pub mod silk;
pub mod web_files;

pub(in crate::scene) use scene::RawNetwork;
pub use scene::{NetworkScene, NetworkWeb, load_network, load_network_from};
pub use web_files::{
    MAX_WEB_FILE_BYTES, WebFileError, WebFileProblem, WebFiles, read_web, read_web_from, web_to_csv,
};
