//! `network`: the whole web (issue 19) — a network of silk threads split into beads, the
//! spider a point mass at a node, its loaded equilibrium, modes and dynamics with both
//! solvers (the bead system's reference integrator and the rapier engine).

use super::{CliError, CommonArgs};
use crate::model::web3d::Web3dStrategy;
use crate::motion::Runs;
use crate::record::AtomicFile;
use crate::scene::{self, NetworkScene, Overrides};
use crate::trajectory::{NetworkSample, Solver};
use clap::Parser;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The whole web: nodes and threads (a generated orb web, or the two CSV files of a traced
/// web), each thread split into segments whose beads carry its mass, the spider a point mass
/// at a node. Prints the loaded equilibrium (statics under gravity and the spider's weight),
/// the bound of the fastest mode that sets the explicit step, optionally the lowest modes,
/// and runs the dynamics with the reference integrator and the rapier engine. Without
/// --scene: an orb web of 8 radials and 4 rings, 2 segments per thread, the paper's spider
/// at the hub, gravity in the web's plane, the spider started 1 mm out of the plane, 0.4 s.
#[derive(Debug, Parser)]
#[command(name = "network", version)]
pub struct NetworkArgs {
    #[command(flatten)]
    /// The flags every command takes.
    pub common: CommonArgs,
    /// Nodes CSV `id,x,y,z,fixed,mass_kg` (with --threads: the web of these files).
    #[arg(long, value_name = "FILE", requires = "threads")]
    pub nodes: Option<PathBuf>,
    /// Threads CSV `a,b,kind,rest_length_m,ea_n,mass_kg` (with --nodes).
    #[arg(long, value_name = "FILE", requires = "nodes")]
    pub threads: Option<PathBuf>,
    /// Radials of the generated orb web [default: 8].
    #[arg(long, value_name = "N")]
    pub radials: Option<usize>,
    /// Rings of capture spiral of the generated orb web [default: 4].
    #[arg(long, value_name = "N")]
    pub rings: Option<usize>,
    /// Segments per massive thread [default: 2].
    #[arg(long, value_name = "N")]
    pub segments: Option<usize>,
    /// Gravity gx,gy,gz, m/s² (0,0,0 for none) [default: 0,-9.8,0, in the web's plane].
    #[arg(long, value_name = "X,Y,Z", allow_negative_numbers = true,
          value_parser = |s: &str| super::parse_list(s, 3, "(gx,gy,gz)"))]
    pub gravity: Option<super::NumberList>,
    /// The spider's displacement from the loaded equilibrium and its velocity dx,dy,dz,vx,vy,vz
    /// (m, m/s) [default: 0,0,0.001,0,0,0].
    #[arg(long, value_name = "DX,DY,DZ,VX,VY,VZ", allow_negative_numbers = true,
          value_parser = |s: &str| super::parse_list(s, 6, "(dx,dy,dz,vx,vy,vz)"))]
    pub ic: Option<super::NumberList>,
    /// An impulse at t = 0 at a node (its index in the web's node list), N·s.
    #[arg(long, value_name = "NODE,FX,FY,FZ", allow_negative_numbers = true,
          value_parser = |s: &str| super::parse_list(s, 4, "(node,fx,fy,fz)"))]
    pub impulse: Option<super::NumberList>,
    /// Print the lowest K natural frequencies (Hz) with their in-plane share of kinetic energy.
    #[arg(long, value_name = "K")]
    pub modes: Option<usize>,
    /// Write the modes as CSV `mode,frequency_hz,in_plane_share` to FILE (with --modes K;
    /// 20 modes without it).
    #[arg(long, value_name = "FILE")]
    pub modes_csv: Option<PathBuf>,
    /// The spider: a point mass at the hub, or a rigid body whose legs grip the orb web's
    /// hub ring [default: point].
    #[arg(long, value_parser = ["point", "legs"])]
    pub spider: Option<String>,
    /// Leg length h of the spider on legs, m [default: 0.01].
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub leg: Option<f64>,
    /// The spider on legs' strategy: pump (φ₋ while moving against the web's normal, φ₊
    /// along it), damp (the opposite) or none (φ₋ held) [default: pump].
    #[arg(long, value_enum)]
    pub strategy: Option<Web3dStrategy>,
    /// Nodes (indices) whose positions to write to --trace-csv.
    #[arg(long, value_name = "NODE,...", value_delimiter = ',')]
    pub trace: Vec<usize>,
    /// Write the traced nodes as CSV `t,node,x,y,z` to FILE (with --solver both,
    /// <stem>-ode.csv and <stem>-engine.csv beside it).
    #[arg(long, value_name = "FILE", requires = "trace")]
    pub trace_csv: Option<PathBuf>,
}

/// Load the scene and apply the flags.
pub fn scene(args: &NetworkArgs) -> Result<NetworkScene, CliError> {
    // Both of the network's solvers step at a fixed dt: a tolerance would do nothing.
    if let Some(flag) = args.common.tolerance_flags().first() {
        return Err(CliError::BadInput(format!(
            "{flag}: the network has no ODE tolerance — its reference integrator is velocity \
             Verlet at a fixed step (ω·dt = 0.25 for its fastest mode) and the engine steps \
             at --dt; leave {flag} out"
        )));
    }
    let mut overrides = Overrides::default();
    args.common.overrides(&mut overrides);
    let path = |p: &Option<PathBuf>| p.as_ref().map(|p| p.display().to_string());
    overrides.text("network.nodes", "--nodes", path(&args.nodes));
    overrides.text("network.threads", "--threads", path(&args.threads));
    overrides.number(
        "network.radials",
        "--radials",
        args.radials.map(|n| n as f64),
    );
    overrides.number("network.rings", "--rings", args.rings.map(|n| n as f64));
    overrides.number(
        "network.segments",
        "--segments",
        args.segments.map(|n| n as f64),
    );
    overrides.list(
        "network.gravity",
        "--gravity",
        args.gravity.clone().map(|l| l.0),
    );
    overrides.list("network.initial", "--ic", args.ic.clone().map(|l| l.0));
    overrides.list(
        "network.impulse",
        "--impulse",
        args.impulse.clone().map(|l| l.0),
    );
    overrides.number("network.modes", "--modes", args.modes.map(|n| n as f64));
    overrides.text("network.spider", "--spider", args.spider.clone());
    overrides.number("network.leg_length", "--leg", args.leg);
    overrides.text(
        "network.strategy",
        "--strategy",
        args.strategy.map(|s| s.name().to_string()),
    );
    Ok(scene::load_network(
        args.common.scene.as_deref(),
        &overrides,
    )?)
}

/// The trace CSV of `solver`'s run: FILE itself with one solver, `<stem>-<solver>.csv`
/// beside it with both.
fn trace_path(args: &NetworkArgs, solver: Solver) -> Option<PathBuf> {
    let path = args.trace_csv.as_ref()?;
    if args.common.solver != crate::motion::SolverChoice::Both {
        return Some(path.clone());
    }
    let stem = path.file_stem()?.to_string_lossy();
    Some(path.with_file_name(format!("{stem}-{}.csv", solver.name())))
}

fn write_file(flag: &str, path: &Path, text: &str) -> Result<(), CliError> {
    let failed = |e: std::io::Error| {
        CliError::RunFailed(format!("{flag} {}: writing failed: {e}", path.display()))
    };
    let mut file = AtomicFile::create(path).map_err(failed)?;
    file.writer().write_all(text.as_bytes()).map_err(failed)?;
    file.commit().map_err(failed)
}

/// `t,node,x,y,z` of the traced nodes, sample by sample.
fn traces(trajectory: &[NetworkSample], nodes: &[usize]) -> String {
    let mut out = String::from("t,node,x,y,z\n");
    for s in trajectory {
        for &n in nodes {
            let [x, y, z] = s.beads[n];
            out.push_str(&format!("{},{n},{x},{y},{z}\n", s.t));
        }
    }
    out
}

/// Run the `network` command: the equilibrium and modes, the reference integrator, the
/// engine or both, then summary, CSVs and recordings.
pub fn run(args: NetworkArgs) -> Result<(), CliError> {
    let scene = scene(&args)?;
    if let Some(&bad) = args.trace.iter().find(|&&n| n >= scene.web.nodes.len()) {
        return Err(CliError::BadInput(format!(
            "--trace {bad}: not a node of the web; expected node indices 0..{}",
            scene.web.nodes.len()
        )));
    }
    for solver in [Solver::Ode, Solver::Engine] {
        if let Some(p) = trace_path(&args, solver) {
            super::check_output("--trace-csv", &p)?;
        }
    }
    if let Some(p) = &args.modes_csv {
        super::check_output("--modes-csv", p)?;
    }
    let modes = match &args.modes_csv {
        None => None,
        Some(_) => Some(
            scene
                .modes(args.modes.unwrap_or(20).max(1))
                .map_err(|why| {
                    CliError::BadInput(format!("--modes-csv: the modes failed: {why}"))
                })?,
        ),
    };
    super::run_with(&args.common, &scene, |runs: &Runs<NetworkSample>| {
        if let (Some(path), Some(found)) = (&args.modes_csv, &modes) {
            let mut text = String::from("mode,frequency_hz,in_plane_share\n");
            for (k, m) in found.modes.iter().enumerate() {
                text.push_str(&format!("{},{},{}\n", k + 1, m.frequency, m.in_plane_share));
            }
            write_file("--modes-csv", path, &text)?;
            super::say(&format!(
                "wrote {} ({} modes)\n",
                path.display(),
                found.modes.len()
            ));
        }
        for outcome in runs.outcomes() {
            if let Some(path) = trace_path(&args, outcome.trajectory.solver) {
                write_file(
                    "--trace-csv",
                    &path,
                    &traces(&outcome.trajectory.samples, &args.trace),
                )?;
                super::say(&format!("wrote {}\n", path.display()));
            }
        }
        Ok(())
    })
}
