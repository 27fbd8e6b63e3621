//! The command-line programs' shared part: flags common to every command, parsing of flag
//! values, the one generic command ([`run`]) that takes any [`Motion`]'s scene through the
//! pipeline to its summary, CSV and recordings, and the one place where an error becomes a
//! message and an exit code (0 success, 2 bad input with nothing written, 1 a run that
//! failed after writing what it had).

pub mod events;
pub mod network;
mod progress;
pub mod results;
pub mod shake;
pub mod sweep;
pub mod vibrate;
pub mod web3d;
pub mod whirl;

pub use crate::motion::SolverChoice;
use crate::motion::{self, Motion};
use crate::outcome::Outcome;
use crate::record::{self, FollowedRun, RecordOptions, rerun, view::View};
pub use crate::scene::{ECHO_LIMIT, cap_echo};
use crate::scene::{Overrides, SceneError};
use crate::trajectory::{Sample, Solver, Trajectory};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// What `--version` prints after the program's name: the crate's version, the git commit
/// it was built from (`-dirty` with uncommitted changes; `unknown` outside git unless
/// `WEBDYN_GIT_COMMIT` is set at build time — build.rs) and the Rerun version of its
/// `.rrd` files, which the viewer opening them must match.
pub const VERSION: &str = concat!(
    env!("CARGO_PKG_VERSION"),
    " (commit ",
    env!("WEBDYN_GIT_COMMIT"),
    "; recordings for the Rerun viewer ",
    env!("WEBDYN_RERUN_VERSION"),
    ": `cargo install rerun-cli --version ",
    env!("WEBDYN_RERUN_VERSION"),
    " --locked`)"
);

/// Flags every command takes (DESIGN.md, "Contracts").
#[derive(Debug, Clone, clap::Args)]
pub struct CommonArgs {
    /// Scene file (TOML). Flags override the scene; the scene overrides the paper's values.
    #[arg(long, value_name = "FILE")]
    pub scene: Option<PathBuf>,
    /// End time of the run, s.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub t_end: Option<f64>,
    /// Spacing of the output samples, s [default: 0.001].
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub sample_dt: Option<f64>,
    /// Which solver runs the motion: the reduced ODEs, the rapier engine, or both side by
    /// side (then the summary ends with their agreement).
    #[arg(long, value_enum, default_value_t = SolverChoice::Both)]
    pub solver: SolverChoice,
    /// Engine step, s [default: 0.00025, from the convergence study in docs/validation.md;
    /// scene key run.engine_dt]. Used as sample_dt / ceil(sample_dt / dt).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// Write the trajectory as CSV to FILE. With --solver both, writes <stem>-ode.csv and
    /// <stem>-engine.csv beside FILE instead.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write the Rerun recording to FILE [default: recordings/<command>-<case>.rrd].
    #[arg(long, value_name = "FILE")]
    pub rrd: Option<PathBuf>,
    /// Write the MCAP recording to FILE [default: recordings/<command>-<case>.mcap].
    #[arg(long, value_name = "FILE")]
    pub mcap: Option<PathBuf>,
    /// Write a Foxglove layout for this run's MCAP file to FILE (JSON, for Foxglove's
    /// Layouts → Import from file): the 3D scene and plots of exactly the topics and series
    /// the run's file has, whatever its solvers and strands.
    #[arg(long, value_name = "FILE")]
    pub foxglove_layout: Option<PathBuf>,
    /// Write no recording files (a live viewer from --spawn/--connect still gets the run).
    #[arg(long, conflicts_with_all = ["rrd", "mcap", "foxglove_layout"])]
    pub no_record: bool,
    /// Spawn a Rerun viewer (`rerun` from PATH) and stream the run to it as well.
    #[arg(long, conflicts_with = "connect")]
    pub spawn: bool,
    /// Stream the run to a running Rerun viewer as well
    /// [default URL: rerun+http://127.0.0.1:9876/proxy].
    #[arg(long, value_name = "URL")]
    #[allow(clippy::option_option)]
    // absent / `--connect` / `--connect URL`, as in Rerun's examples
    pub connect: Option<Option<String>>,
    /// Pace the live stream (--spawn/--connect) at simulated time, one simulated second
    /// per second, to watch the run as it happens (the files get the same content).
    #[arg(long)]
    pub realtime: bool,
    /// Samples logged per simulated second to the recordings [default: 200]; the run's
    /// last sample is always logged.
    #[arg(long, value_name = "HZ")]
    pub log_hz: Option<f64>,
    /// Run even when its outputs (CSV and recordings) or its samples in memory would pass
    /// 10 GB (refused otherwise, with the estimate of its size and time).
    #[arg(long)]
    pub large: bool,
    // Solver control and machine-readable results (issue 22, item 5): one block.
    /// ODE relative tolerance, in [1e-14, 1e-2] [default: 1e-10; scene key run.rtol]. The
    /// ODE solver only: refused with --solver engine and by `network` (fixed steps).
    #[arg(long, value_name = "RTOL", allow_negative_numbers = true)]
    pub rtol: Option<f64>,
    /// ODE absolute tolerance, in [1e-18, 1e-2] [default: 1e-12; scene key run.atol]. The
    /// ODE solver only, as --rtol.
    #[arg(long, value_name = "ATOL", allow_negative_numbers = true)]
    pub atol: Option<f64>,
    /// Write the run's summary as JSON to FILE (`-`: stdout, the prose summary then goes to
    /// stderr): the scene, each solver's statistics, end and end state, their agreement,
    /// the exit code (docs/results.md).
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Write every event the solvers located (turning points, halts, touches of the web,
    /// strands going slack or taut) as CSV to FILE, one row per event and solver
    /// (docs/results.md).
    #[arg(long, value_name = "FILE")]
    pub events: Option<PathBuf>,
}

impl CommonArgs {
    /// Put the run flags into `overrides`.
    pub fn overrides(&self, overrides: &mut Overrides) {
        overrides.number("run.t_end", "--t-end", self.t_end);
        overrides.number("run.sample_dt", "--sample-dt", self.sample_dt);
        overrides.number("run.engine_dt", "--dt", self.dt);
        overrides.number("run.rtol", "--rtol", self.rtol);
        overrides.number("run.atol", "--atol", self.atol);
    }

    /// The tolerance flags given (`--rtol`, `--atol`), for the refusals of a run without
    /// an adaptive ODE solver.
    pub fn tolerance_flags(&self) -> Vec<&'static str> {
        [("--rtol", self.rtol), ("--atol", self.atol)]
            .into_iter()
            .filter_map(|(flag, v)| v.map(|_| flag))
            .collect()
    }

    /// Does this run use the ODE solver?
    pub fn runs_ode(&self) -> bool {
        self.solver.runs_ode()
    }

    /// Does this run use the engine?
    pub fn runs_engine(&self) -> bool {
        self.solver.runs_engine()
    }

    /// Where the CSV of `solver`'s trajectory goes: FILE itself with one solver, or
    /// `<stem>-<solver>.csv` beside FILE with `--solver both` (FILE itself when it is a
    /// device or FIFO).
    pub fn csv_path(&self, solver: Solver) -> Option<PathBuf> {
        let path = self.csv.as_ref()?;
        // A device or FIFO (`--csv /dev/stdout`) gets both CSVs one after the other: a
        // name beside it would be a new file in /dev.
        let special = record::resolve_target(path).is_ok_and(|p| record::is_special_file(&p));
        if self.solver != SolverChoice::Both || special {
            return Some(path.clone());
        }
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        Some(path.with_file_name(format!("{stem}-{}.csv", solver.name())))
    }

    /// Refuse, before anything runs, an output path that cannot be written (the CSV of each
    /// solver and the default recording paths of `view`'s run), and from here on let Ctrl-C
    /// stop the run cleanly ([`crate::interrupt`]).
    pub fn check_outputs<S: Sample>(&self, view: &dyn View<S>) -> Result<(), CliError> {
        let mut outputs: Vec<(&str, PathBuf)> = Vec::new();
        // Checked as given: the per-solver names derived from it drop a trailing `/`.
        if let Some(csv) = &self.csv
            && csv
                .as_os_str()
                .to_string_lossy()
                .ends_with(['/', std::path::MAIN_SEPARATOR])
        {
            return Err(CliError::BadInput(format!(
                "--csv {}: ends with a path separator; give a file name",
                csv.display()
            )));
        }
        // A folder (`--csv .`, `--csv out`) is refused with both solvers too: the names
        // derived from it (`out-ode.csv` beside the folder, `./-ode.csv`) are not what was
        // asked for.
        if let Some(csv) = &self.csv
            && (csv.file_name().is_none() || record::resolve_target(csv).is_ok_and(|p| p.is_dir()))
        {
            return Err(CliError::BadInput(format!(
                "--csv {}: is a folder; give a file name",
                csv.display()
            )));
        }
        for (flag, given) in [
            ("--csv", &self.csv),
            ("--rrd", &self.rrd),
            ("--mcap", &self.mcap),
            ("--foxglove-layout", &self.foxglove_layout),
            ("--json", &self.json),
            ("--events", &self.events),
        ] {
            if let Some(path) = given {
                check_folder_exists(flag, path)?;
            }
        }
        for solver in [Solver::Ode, Solver::Engine] {
            if let Some(path) = self.csv_path(solver) {
                check_output("--csv", &path)?;
                if !outputs.iter().any(|(_, p)| *p == path) {
                    outputs.push(("--csv", path));
                }
            }
        }
        for (flag, given) in [("--json", &self.json), ("--events", &self.events)] {
            if let Some(path) = given {
                check_output(flag, path)?;
                outputs.push((flag, path.clone()));
            }
        }
        if let Some(hz) = self.log_hz
            && !(hz.is_finite() && hz > 0.0)
        {
            return Err(CliError::BadInput(format!(
                "--log-hz {hz}: expected a positive number of samples per second"
            )));
        }
        let options = self.record_options(view);
        if let Some(path) = &options.rrd {
            check_output("--rrd", path)?;
        }
        if let Some(path) = &options.mcap {
            check_output("--mcap", path)?;
        }
        outputs.extend(options.rrd.iter().map(|p| ("--rrd", p.clone())));
        outputs.extend(options.mcap.iter().map(|p| ("--mcap", p.clone())));
        if let Some(path) = &self.foxglove_layout {
            check_output("--foxglove-layout", path)?;
            outputs.push(("--foxglove-layout", path.clone()));
        }
        check_distinct(&outputs)?;
        if outputs.iter().any(|(_, p)| record::is_stdout(p)) {
            OUTPUT_ON_STDOUT.store(true, std::sync::atomic::Ordering::Relaxed);
        }
        if let Some(scene) = &self.scene {
            for (flag, path) in &outputs {
                record::check_not_input(flag, path, &[("--scene", scene)])
                    .map_err(CliError::BadInput)?;
            }
        }
        if let rerun::Live::Connect(url) = &options.live
            && url.parse::<::rerun::external::re_uri::ProxyUri>().is_err()
        {
            return Err(CliError::BadInput(format!(
                "--connect {url}: expected a Rerun proxy URL like {}",
                rerun::default_connect_url()
            )));
        }
        if self.realtime && options.live == rerun::Live::None {
            return Err(CliError::BadInput(
                "--realtime paces the live viewer's stream: give --spawn or --connect \
                 (files alone are written as fast as the run goes)"
                    .into(),
            ));
        }
        crate::interrupt::install();
        Ok(())
    }

    /// Where this run's recordings go: the flags' paths, else
    /// `recordings/<command>-<case>.{rrd,mcap}`, none with `--no-record`.
    pub fn record_options<S: Sample>(&self, view: &dyn View<S>) -> RecordOptions {
        let stem = format!("{}-{}", view.command(), view.case());
        let default = |ext: &str| Path::new("recordings").join(format!("{stem}.{ext}"));
        let (rrd, mcap) = if self.no_record {
            (None, None)
        } else {
            (
                Some(self.rrd.clone().unwrap_or_else(|| default("rrd"))),
                Some(self.mcap.clone().unwrap_or_else(|| default("mcap"))),
            )
        };
        let live = match (&self.connect, self.spawn) {
            (Some(url), _) => {
                rerun::Live::Connect(url.clone().unwrap_or_else(rerun::default_connect_url))
            }
            (None, true) => rerun::Live::Spawn,
            (None, false) => rerun::Live::None,
        };
        RecordOptions {
            rrd,
            mcap,
            live,
            log_hz: self.log_hz.unwrap_or(record::DEFAULT_LOG_HZ),
            realtime: self.realtime,
        }
    }
}

/// Why a command did not succeed.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad input: a scene value, a flag, an unwritable path. Exit code 2; nothing written.
    #[error("{0}")]
    BadInput(String),
    /// The run failed (non-finite state, solver failure) after writing what it had. Exit 1.
    #[error("{0}")]
    RunFailed(String),
}

impl From<SceneError> for CliError {
    fn from(e: SceneError) -> Self {
        CliError::BadInput(e.to_string())
    }
}

/// Run a motion's command on its loaded `scene`: refuse what cannot run, check the output
/// paths, run the pipeline ([`motion::run`]), print the model's figures, each solver's
/// summary and their agreement, then write the CSVs and recordings and report a failed run.
pub fn run<M: Motion>(args: &CommonArgs, scene: &M) -> Result<(), CliError> {
    run_with(args, scene, |_| Ok(()))
}

/// [`run`], with `extra` writing a command's own outputs from the runs (the network's node
/// traces) after the CSVs, before the recordings are reported; like every output it is
/// attempted even when another failed.
pub fn run_with<M: Motion>(
    args: &CommonArgs,
    scene: &M,
    extra: impl FnOnce(&motion::Runs<M::Sample>) -> Result<(), CliError>,
) -> Result<(), CliError> {
    let unavailable = scene.engine_unavailable();
    if let (SolverChoice::Engine, Some(why)) = (args.solver, unavailable) {
        return Err(CliError::BadInput(format!("--solver engine: {why}")));
    }
    // The engine steps at a fixed dt: a tolerance would silently do nothing.
    if let (SolverChoice::Engine, Some(flag)) = (args.solver, args.tolerance_flags().first()) {
        return Err(CliError::BadInput(format!(
            "{flag}: --solver engine runs no ODE solver and the engine has no tolerance (its \
             step is --dt); leave {flag} out, or run --solver ode or both"
        )));
    }
    // The work checks weigh values together; the message names where they came from.
    let origin = args.scene.as_ref().map_or_else(
        || "the flags and the paper's defaults".to_string(),
        |p| p.display().to_string(),
    );
    // The size before anything runs or is written: a refusal of its time says it too.
    let options = args.record_options(scene);
    let estimate = motion::estimate::estimate(
        scene,
        args.solver,
        &motion::estimate::Outputs {
            csv: args.csv.is_some(),
            rrd: options.rrd.is_some(),
            mcap: options.mcap.is_some(),
            log_hz: options.log_hz,
        },
    );
    let warnings = motion::check_work(scene, args.solver).map_err(|m| {
        let size = if estimate.is_large() {
            format!(
                "; and this run would write and hold {}",
                estimate.describe()
            )
        } else {
            String::new()
        };
        CliError::BadInput(format!("{origin}: {m}{size}"))
    })?;
    if estimate.is_large() && !args.large {
        return Err(CliError::BadInput(format!(
            "{origin}: this run would write and hold {}; more than {} on disk or in memory \
             needs --large (or shorten --t-end, raise --sample-dt, lower --log-hz, or leave \
             out --csv / use --no-record)",
            estimate.describe(),
            motion::estimate::bytes_words(motion::estimate::LARGE_RUN_BYTES)
        )));
    }
    args.check_outputs(scene)?;
    for warning in warnings {
        eprintln!("{}: {warning}", M::COMMAND);
    }
    // Off a terminal, a line every few seconds says how far the solvers are.
    let mut clocks = Vec::new();
    if args.runs_ode() {
        clocks.push(crate::progress::Clock::Ode);
    }
    if args.runs_engine() && unavailable.is_none() {
        clocks.push(crate::progress::Clock::Engine);
    }
    let watcher = progress::RunProgress::start(M::COMMAND, scene.run_settings().t_end, clocks);
    // The recordings are written while the engine runs (they follow its samples), so
    // they cost little more than the run itself (docs/benchmarks.md, "Recording").
    let (mut runs, recorded) = if options.records() {
        motion::run_following(scene, args.solver, |reference, engine| {
            record::record_following(&FollowedRun::new(scene, reference, engine), &options)
        })
    } else {
        (motion::run(scene, args.solver), None)
    };
    drop(watcher);
    for outcome in runs.ode.iter_mut().chain(runs.engine.iter_mut()) {
        outcome.trajectory.end_at_non_finite();
    }
    say(&scene.model_summary());
    if let Some(o) = &runs.ode {
        say("[ode]\n");
        say(&scene.summary(o));
    }
    if let (true, Some(why)) = (args.runs_engine(), unavailable) {
        say(&format!("[engine: skipped — {why}]\n"));
    }
    if let Some(e) = &runs.engine {
        say(&format!(
            "[engine: rapier, {} steps of {:.3e} s]\n",
            e.stats.steps,
            e.stats.step.unwrap_or(f64::NAN)
        ));
        say(&scene.summary(e));
    }
    if let (Some(o), Some(e)) = (&runs.ode, &runs.engine) {
        say(&agreement_summary(scene, o, e));
    }
    // Every output is attempted even when one fails (a full disk for the CSV must not
    // cost the recordings); the first failure is reported.
    let mut written: Vec<Result<(), CliError>> = runs
        .outcomes()
        .map(|outcome| write_csv(args, &outcome.trajectory))
        .collect();
    written.push(extra(&runs));
    if let Some(path) = &args.events {
        written.push(write_events(path, &runs));
    }
    if let Some(recorded) = recorded {
        written.push(report_recordings(&options, recorded));
    }
    written.push(write_foxglove_layout(args, scene, &runs));
    let result = outcome_of(&runs, written);
    // The summary last, as it says the exit code: its own failure is the command's.
    if let Some(path) = &args.json {
        let summary = results::summary(scene, args.scene.as_deref(), args.solver, &runs, &result);
        let json = results::write(path, &summary).map_err(|e| {
            CliError::RunFailed(format!("--json {}: writing failed: {e}", path.display()))
        });
        if json.is_ok() && !record::is_stdout(path) {
            say(&format!("wrote {}\n", path.display()));
        }
        return result.and(json);
    }
    result
}

/// The command's result once its outputs are `written`: the first failure to write, else
/// a failed run, else an interruption.
fn outcome_of<S: Sample>(
    runs: &motion::Runs<S>,
    written: Vec<Result<(), CliError>>,
) -> Result<(), CliError> {
    written.into_iter().collect::<Result<Vec<()>, _>>()?;
    for outcome in runs.outcomes() {
        failure(&outcome.trajectory)?;
    }
    // A signal that came after the solvers had finished (while the outputs were being
    // written) still makes the command fail: it did not run to the end it was asked to.
    if crate::interrupt::requested() {
        return Err(CliError::RunFailed(
            "interrupted while the outputs were being written; they were finished first".into(),
        ));
    }
    Ok(())
}

/// Write `--events FILE`: every located event of the runs.
fn write_events<S: Sample>(path: &Path, runs: &motion::Runs<S>) -> Result<(), CliError> {
    let rows = events::write(path, runs.outcomes()).map_err(|e| {
        CliError::RunFailed(format!("--events {}: writing failed: {e}", path.display()))
    })?;
    say(&format!("wrote {} ({rows} events)\n", path.display()));
    Ok(())
}

/// Refuse two outputs that name the same file (after following symlinks): the second
/// would overwrite the first at the end of the run. Special files (`/dev/null`) may be
/// shared.
fn check_distinct(outputs: &[(&str, PathBuf)]) -> Result<(), CliError> {
    let resolved: Vec<PathBuf> = outputs
        .iter()
        .map(|(_, p)| {
            let r = record::resolve_target(p).unwrap_or_else(|_| p.clone());
            std::path::absolute(&r).unwrap_or(r)
        })
        .collect();
    for i in 0..outputs.len() {
        for j in i + 1..outputs.len() {
            if resolved[i] == resolved[j] && !record::is_special_file(&resolved[i]) {
                return Err(CliError::BadInput(format!(
                    "{} {} and {} {}: the same file; give each output its own path",
                    outputs[i].0,
                    outputs[i].1.display(),
                    outputs[j].0,
                    outputs[j].1.display()
                )));
            }
        }
    }
    Ok(())
}

/// Parse the command line as clap does, but with every line of an error message capped at
/// [`ECHO_LIMIT`] characters (clap echoes a rejected value whole). Help and version are
/// printed as clap prints them; an error exits with code 2.
pub fn parse_args<T: clap::Parser>() -> T {
    if let Some(code) = generated_docs::<T>(std::env::args_os().skip(1).collect()) {
        std::process::exit(code);
    }
    match T::try_parse() {
        Ok(args) => args,
        Err(e) if !e.use_stderr() => e.exit(),
        Err(e) => {
            let text = e.render().to_string();
            let capped: Vec<String> = text
                .lines()
                .map(|line| cap_echo(line, ECHO_LIMIT))
                .collect();
            eprintln!("{}", capped.join("\n"));
            std::process::exit(2)
        }
    }
}

/// `PROGRAM --completions SHELL` (bash, zsh, fish, elvish, powershell) prints the shell's
/// completion script, `PROGRAM --man` the man page (roff), both generated from the clap
/// definitions (README, "Shell completions and man pages"); `Some(exit code)` when one of
/// them was asked for (alone), `None` otherwise.
pub fn generated_docs<T: clap::CommandFactory>(args: Vec<std::ffi::OsString>) -> Option<i32> {
    use std::io::Write;
    let args: Vec<String> = args
        .iter()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    let mut command = T::command();
    let name = command.get_name().to_string();
    let mut out = std::io::stdout().lock();
    match args.iter().map(String::as_str).collect::<Vec<_>>()[..] {
        ["--man"] => {
            let mut page = Vec::new();
            let written = clap_mangen::Man::new(command).render(&mut page);
            let shown = written
                .and_then(|()| out.write_all(&page))
                .and_then(|()| out.flush());
            Some(if shown.is_ok() { 0 } else { 1 })
        }
        ["--completions", shell] => match shell.parse::<clap_complete::Shell>() {
            Ok(shell) => {
                // Into memory first: the crate panics on a closed pipe (`| head`).
                let mut script = Vec::new();
                clap_complete::generate(shell, &mut command, name, &mut script);
                Some(
                    if out.write_all(&script).and_then(|()| out.flush()).is_ok() {
                        0
                    } else {
                        1
                    },
                )
            }
            Err(_) => {
                eprintln!(
                    "{name}: error: --completions {}: expected bash, zsh, fish, elvish or powershell",
                    cap_echo(shell, ECHO_LIMIT)
                );
                Some(2)
            }
        },
        _ => None,
    }
}

/// Most characters of one line of an error message ([`finish`]): a backstop behind the
/// echo cap on user input ([`ECHO_LIMIT`]), well above the longest message the commands
/// write (a work estimate, ≈ 600 characters).
pub const MESSAGE_LINE_LIMIT: usize = 10 * ECHO_LIMIT;

/// Turn a command's result into its message on stderr and its exit code. Every line is
/// capped at [`MESSAGE_LINE_LIMIT`] characters, whatever input a message echoes.
pub fn finish(program: &str, result: Result<(), CliError>) -> ExitCode {
    let capped = |message: &str| {
        message
            .lines()
            .map(|line| cap_echo(line, MESSAGE_LINE_LIMIT))
            .collect::<Vec<_>>()
            .join("\n")
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::BadInput(message)) => {
            eprintln!("{program}: error: {}", capped(&message));
            ExitCode::from(2)
        }
        Err(CliError::RunFailed(message)) => {
            eprintln!("{program}: run failed: {}", capped(&message));
            ExitCode::from(1)
        }
    }
}

/// Refuse an output path given on the command line whose folder does not exist
/// (`--csv /typo/dir/x.csv`): a typo must not become a new folder. Only the default
/// folder (`recordings/`) is created when missing; `report --out` names a folder, which
/// it creates (README).
pub(crate) fn check_folder_exists(flag: &str, path: &Path) -> Result<(), CliError> {
    if record::is_stdout(path) {
        return Ok(());
    }
    // Only a folder that is not there at all: a file in its place is the writability
    // check's "cannot write there".
    let folder = path.parent().filter(|p| !p.as_os_str().is_empty());
    if let Some(folder) = folder
        && std::fs::symlink_metadata(folder).is_err()
    {
        return Err(CliError::BadInput(format!(
            "{flag} {}: the folder {} does not exist (create it first; only the default \
             recordings/ folder is made when missing)",
            path.display(),
            folder.display()
        )));
    }
    Ok(())
}

/// Refuse `path` for `flag` unless [`record::check_writable`] accepts it.
pub(crate) fn check_output(flag: &str, path: &Path) -> Result<(), CliError> {
    record::check_writable(path).map_err(|e| {
        CliError::BadInput(format!(
            "{flag} {}: cannot write there: {e}",
            path.display()
        ))
    })
}

/// Set when an output is standard output (`--csv -`): the summary then goes to stderr, so
/// stdout holds only that output.
static OUTPUT_ON_STDOUT: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Print to stdout — or to stderr when an output goes to stdout — ignoring a closed pipe
/// (`whirl | head` must not panic or lose files).
pub fn say(text: &str) {
    use std::io::Write;
    if OUTPUT_ON_STDOUT.load(std::sync::atomic::Ordering::Relaxed) {
        let _ = std::io::stderr().write_all(text.as_bytes());
    } else {
        let _ = std::io::stdout().write_all(text.as_bytes());
    }
}

/// Write the CSV if asked for.
pub fn write_csv<S: Sample>(args: &CommonArgs, trajectory: &Trajectory<S>) -> Result<(), CliError> {
    if let Some(path) = &args.csv_path(trajectory.solver) {
        record::csv::write(path, trajectory).map_err(|e| {
            CliError::RunFailed(format!("--csv {}: writing failed: {e}", path.display()))
        })?;
        say(&format!(
            "wrote {} ({} samples)\n",
            path.display(),
            trajectory.samples.len()
        ));
    }
    Ok(())
}

/// Report the recordings written as [`CommonArgs::record_options`] asked, or why they
/// failed.
fn report_recordings(
    options: &RecordOptions,
    recorded: Result<(), record::RecordError>,
) -> Result<(), CliError> {
    let live = match recorded {
        // The files are complete: say so, then fail for the viewer.
        Err(record::RecordError::Live(why)) => Some(why),
        Err(e) => return Err(CliError::RunFailed(format!("recording failed: {e}"))),
        Ok(()) => None,
    };
    for path in [&options.rrd, &options.mcap].into_iter().flatten() {
        say(&format!("wrote {}\n", path.display()));
    }
    match live {
        Some(why) => Err(CliError::RunFailed(format!(
            "live viewer: {why} (the CSV and recording files were written)"
        ))),
        None => Ok(()),
    }
}

/// Write the Foxglove layout if asked for (`--foxglove-layout`), of the runs as the MCAP
/// file has them: the ODE's as the reference (the engine's when it ran alone), the
/// engine's beside it.
fn write_foxglove_layout<M: Motion>(
    args: &CommonArgs,
    scene: &M,
    runs: &motion::Runs<M::Sample>,
) -> Result<(), CliError> {
    let Some(path) = &args.foxglove_layout else {
        return Ok(());
    };
    let (reference, engine) = match (&runs.ode, &runs.engine) {
        (Some(ode), engine) => (ode, engine.as_ref()),
        (None, Some(engine)) => (engine, None),
        (None, None) => return Ok(()),
    };
    let run = record::RecordedRun {
        view: scene,
        ode: &reference.trajectory,
        engine: engine.map(|e| &e.trajectory),
    };
    record::mcap::write_foxglove_layout(path, &run).map_err(|e| {
        CliError::RunFailed(format!(
            "--foxglove-layout {}: writing failed: {e}",
            path.display()
        ))
    })?;
    say(&format!("wrote {}\n", path.display()));
    Ok(())
}

/// After the outputs are written: a failed run is exit code 1.
pub fn failure<S: Sample>(trajectory: &Trajectory<S>) -> Result<(), CliError> {
    match &trajectory.end {
        crate::trajectory::RunEnd::Failed { t, reason } => {
            // Say what was written: the samples may end before `t` (a sample grid coarser
            // than the solver's steps), or there may be none.
            let written = match (trajectory.samples.len(), trajectory.samples.last()) {
                (1, Some(last)) => {
                    format!("the one sample, at t = {:.6} s, was written", last.time())
                }
                (n, Some(last)) => {
                    format!(
                        "the {n} samples up to t = {:.6} s were written",
                        last.time()
                    )
                }
                (_, None) => "no sample was finite, none was written".to_string(),
            };
            Err(CliError::RunFailed(format!(
                "{} solver stopped at t = {t:.6} s: {reason}; {written}",
                trajectory.solver
            )))
        }
        _ => Ok(()),
    }
}

/// The last lines of a `--solver both` summary: how far the two solvers' trajectories
/// are apart, and each one's frequency and first-integral drift.
pub fn agreement_summary<M: Motion>(
    scene: &M,
    ode: &Outcome<M::Sample>,
    engine: &Outcome<M::Sample>,
) -> String {
    use std::fmt::Write;
    let (o, e) = (&ode.trajectory, &engine.trajectory);
    let a = crate::analysis::agreement(o, e);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "agreement (engine vs ode, {} common samples):",
        a.samples
    );
    let _ = writeln!(
        out,
        "  largest position error:       {:.3e} m at t = {:.4} s",
        a.max_position_error, a.at
    );
    let _ = match [scene.frequency(o), scene.frequency(e)] {
        [Some(fo), Some(fe)] => writeln!(
            out,
            "  frequency:                    ode {fo:.6} Hz, engine {fe:.6} Hz (error {:.2e} Hz)",
            fe - fo
        ),
        _ => writeln!(
            out,
            "  frequency:                    not measurable (fewer than two maxima)"
        ),
    };
    let _ = writeln!(
        out,
        "  first-integral drift:         ode {:.2e}, engine {:.2e} {}",
        scene.first_integral_drift(o),
        scene.first_integral_drift(e),
        M::FIRST_INTEGRAL
    );
    out.push_str(&scene.agreement_details(ode, engine));
    out
}

/// A comma-separated list of numbers given as one flag value (`--ic 0.04,0.01,0.01,0.05`).
#[derive(Debug, Clone, PartialEq)]
pub struct NumberList(pub Vec<f64>);

/// A flag value that does not parse; clap shows it with the flag's name.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct FlagError(pub String);

/// Parse a comma-separated list of exactly `count` finite numbers (for `--ic`).
pub fn parse_list(text: &str, count: usize, names: &str) -> Result<NumberList, FlagError> {
    let values: Result<Vec<f64>, _> = text.split(',').map(|s| s.trim().parse::<f64>()).collect();
    let values = values.map_err(|_| {
        FlagError(format!(
            "expected {count} comma-separated numbers {names}, got \"{}\"",
            cap_echo(text, ECHO_LIMIT)
        ))
    })?;
    if values.len() != count {
        return Err(FlagError(format!(
            "expected {count} comma-separated numbers {names}, got {}",
            values.len()
        )));
    }
    if values.iter().any(|v| !v.is_finite()) {
        return Err(FlagError(format!(
            "expected finite numbers {names}, got \"{}\"",
            cap_echo(text, ECHO_LIMIT)
        )));
    }
    Ok(NumberList(values))
}
