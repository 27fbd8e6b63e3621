//! `web3d`: see `webdyn::cli::web3d`. Parses the flags and turns the result into an exit code.

use std::process::ExitCode;
use webdyn::cli::{self, web3d::Web3dArgs};

fn main() -> ExitCode {
    cli::finish("web3d", cli::web3d::run(cli::parse_args::<Web3dArgs>()))
}
