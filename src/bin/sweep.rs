//! `sweep`: see `webdyn::cli::sweep`. Parses the flags and turns the result into an exit code.

use std::process::ExitCode;
use webdyn::cli::{self, sweep::SweepArgs};

fn main() -> ExitCode {
    cli::finish("sweep", cli::sweep::run(cli::parse_args::<SweepArgs>()))
}
