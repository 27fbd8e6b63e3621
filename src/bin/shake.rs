//! `shake`: see `webdyn::cli::shake`. Parses the flags and turns the result into an exit code.

use std::process::ExitCode;
use webdyn::cli::{self, shake::ShakeArgs};

fn main() -> ExitCode {
    cli::finish("shake", cli::shake::run(cli::parse_args::<ShakeArgs>()))
}
