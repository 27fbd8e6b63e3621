//! `vibrate`: see `webdyn::cli::vibrate`. Parses the flags and turns the result into an exit code.

use std::process::ExitCode;
use webdyn::cli::{self, vibrate::VibrateArgs};

fn main() -> ExitCode {
    cli::finish(
        "vibrate",
        cli::vibrate::run(cli::parse_args::<VibrateArgs>()),
    )
}
