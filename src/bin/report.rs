//! `report`: regenerate docs/report/ — figures, claims table, sweeps and conclusions.

use clap::Parser;
use std::path::PathBuf;
use std::process::ExitCode;
use webdyn::report::{self, ReportOptions, sweeps::SweepSizes};

/// Reproduce the paper's figures and numbers and measure its open questions; writes
/// docs/report/README.md with PNG figures and the sweeps' CSVs, from scratch.
#[derive(Debug, Parser)]
#[command(name = "report", version)]
struct Args {
    /// Small sweep grids (what CI runs); the committed report is the full one.
    #[arg(long)]
    quick: bool,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "docs/report")]
    out: PathBuf,
    /// Directions per ring of initial positions (orbit and stabilimentum sweeps).
    #[arg(long, value_name = "N")]
    orbit_angles: Option<usize>,
    /// Pre-stretch values in the orbit sweep.
    #[arg(long, value_name = "N")]
    stretches: Option<usize>,
    /// Pivot speeds ω in the whirl sweep.
    #[arg(long, value_name = "N")]
    omegas: Option<usize>,
    /// Damping values in the dissipation sweep.
    #[arg(long, value_name = "N")]
    dampings: Option<usize>,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let mut sizes = if args.quick {
        SweepSizes::quick()
    } else {
        SweepSizes::full()
    };
    for (slot, value) in [
        (&mut sizes.orbit_angles, args.orbit_angles),
        (&mut sizes.stretches, args.stretches),
        (&mut sizes.omegas, args.omegas),
        (&mut sizes.dampings, args.dampings),
    ] {
        match value {
            Some(0) => {
                eprintln!("report: error: grid sizes must be at least 1");
                return ExitCode::from(2);
            }
            Some(n) => *slot = n,
            None => {}
        }
    }
    if let Err(message) = report::check_replaceable(&args.out) {
        eprintln!("report: error: {message}");
        return ExitCode::from(2);
    }
    match report::generate(&ReportOptions {
        out_dir: args.out.clone(),
        sizes,
        quick: args.quick,
    }) {
        Ok(summary) => {
            let disagree = summary
                .claims
                .iter()
                .filter(|c| c.verdict == report::claims::Verdict::Disagrees)
                .count();
            println!(
                "wrote {} ({} files) in {:.1} s; {} claims, {disagree} disagree with the paper",
                args.out.join("README.md").display(),
                summary.files.len(),
                summary.seconds,
                summary.claims.len()
            );
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("report: failed: {message}");
            ExitCode::from(1)
        }
    }
}
