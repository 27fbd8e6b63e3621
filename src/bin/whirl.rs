//! `whirl`: see `webdyn::cli::whirl`. Parses the flags and turns the result into an exit code.

use std::process::ExitCode;
use webdyn::cli::{self, whirl::WhirlArgs};

fn main() -> ExitCode {
    cli::finish("whirl", cli::whirl::run(cli::parse_args::<WhirlArgs>()))
}
