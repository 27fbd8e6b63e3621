//! `sweep`: a grid over any scene keys, run on all cores, in shards, or as a Slurm array
//! job ([`crate::sweep`]).

use super::CliError;
use crate::motion::{self, MotionFn, measure};
use crate::scene::Motion;
use crate::sweep::{self, Existing, Options, Shard, SweepError, slurm};
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};

/// Sweep a motion over a grid of scene values: `sweep SPEC.toml` writes one CSV row per
/// grid point (axis values, then the measures the spec names). The spec format is in the
/// README ("Sweeps") and src/sweep/spec.rs; `sweep outcomes MOTION` lists the measures.
#[derive(Debug, Parser)]
#[command(
    name = "sweep",
    version = super::VERSION,
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true
)]
pub struct SweepArgs {
    #[command(subcommand)]
    /// merge, slurm or outcomes; without one, run SPEC.
    pub command: Option<SweepCommand>,
    #[command(flatten)]
    /// Running a spec.
    pub run: RunArgs,
}

/// Flags of a sweep run.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// The sweep spec (TOML).
    #[arg(value_name = "SPEC", required = true)]
    pub spec: Option<PathBuf>,
    /// The CSV written [default: recordings/sweep-<spec name>.csv; with --shard,
    /// recordings/sweep-<spec name>.shard-I-of-N.csv].
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Continue the output: keep its rows and run only the points after them.
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Start an existing output again (it is refused otherwise).
    #[arg(long)]
    pub force: bool,
    /// Run only the I-th of N deterministic slices of the grid (0-based), for a cluster.
    #[arg(long, value_name = "I/N", value_parser = |s: &str| Shard::parse(s))]
    pub shard: Option<Shard>,
    /// Run a grid of more than 10⁷ points (refused otherwise, with its size).
    #[arg(long)]
    pub large: bool,
    /// Worker threads [default: all cores; at most 4 per core and one per point to run].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// The table's format: csv (rows as they finish, metadata in FILE.meta.json; resumes)
    /// or parquet (typed columns, metadata inside; written when the sweep ends).
    #[arg(long, value_name = "FORMAT", default_value = "csv")]
    pub format: sweep::Format,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
// Parsed once per process: the Slurm variant's size costs nothing worth a Box.
#[allow(clippy::large_enum_variant)]
pub enum SweepCommand {
    /// Join shard outputs into OUT: every grid point exactly once, in grid order — the same
    /// bytes as the single-machine run.
    Merge {
        /// The merged table.
        out: PathBuf,
        /// The shard CSVs.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// The spec the shards were run from: their sidecar must be its (spec digest
        /// included) and every row's axis values its point's.
        #[arg(long, value_name = "SPEC")]
        spec: Option<PathBuf>,
        /// The merged table's format: csv (with OUT.meta.json) or parquet.
        #[arg(long, value_name = "FORMAT", default_value = "csv")]
        format: sweep::Format,
    },
    /// Write the Slurm array job for SPEC (one task per shard, then a merge job that
    /// depends on them) and, with --submit, submit it.
    Slurm {
        /// The sweep spec (TOML).
        spec: PathBuf,
        /// Array tasks (shards).
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=100_000))]
        tasks: u32,
        /// Submit with sbatch (otherwise only write the scripts).
        #[arg(long)]
        submit: bool,
        /// Slurm partition.
        #[arg(long, value_name = "P")]
        partition: Option<String>,
        /// Time limit per task (Slurm's format, e.g. 1:00:00).
        #[arg(long, value_name = "T")]
        time: Option<String>,
        /// Memory per task and for the merge job (Slurm's format, e.g. 4G).
        #[arg(long, value_name = "SIZE")]
        mem: Option<String>,
        /// Account charged for both jobs.
        #[arg(long, value_name = "NAME")]
        account: Option<String>,
        /// Quality of service of both jobs.
        #[arg(long, value_name = "NAME")]
        qos: Option<String>,
        /// Node features the array tasks need (Slurm's --constraint).
        #[arg(long, value_name = "FEATURES")]
        constraint: Option<String>,
        /// Signal to the array tasks before their time limit, so that they stop cleanly
        /// and a resubmission resumes them; `none` for Slurm's own (SIGTERM at the limit).
        #[arg(long, value_name = "[B:]SIG[@S]", default_value = slurm::DEFAULT_SIGNAL)]
        signal: String,
        /// Most array tasks running at once (the array's %N throttle).
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
        max_running: Option<u32>,
        /// Any other sbatch option for the array tasks, as --name or --name=value
        /// (repeatable, e.g. --sbatch-option=--gres=gpu:1).
        #[arg(long, value_name = "OPTION", allow_hyphen_values = true)]
        sbatch_option: Vec<String>,
        /// Time limit of the merge job [default: the partition's default].
        #[arg(long, value_name = "T")]
        merge_time: Option<String>,
        /// Partition of the merge job [default: --partition].
        #[arg(long, value_name = "P")]
        merge_partition: Option<String>,
        /// The merged table's format: csv (with its .meta.json sidecar) or parquet (the
        /// shards stay CSV, so that a resubmitted task resumes).
        #[arg(long, value_name = "FORMAT", default_value = "csv")]
        format: sweep::Format,
        /// CPUs per task (each task runs that many threads).
        #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..))]
        cpus_per_task: u16,
        /// The merged CSV [default: recordings/sweep-<spec name>.csv]; shards, scripts and
        /// logs go beside it.
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
    },
    /// List the measures a motion's sweep can record, with their units.
    Outcomes {
        #[arg(
            help = Motion::listed(false),
            value_parser = clap::builder::PossibleValuesParser::new(Motion::ALL.iter().map(|m| m.name()))
        )]
        motion: String,
    },
}

impl From<SweepError> for CliError {
    fn from(e: SweepError) -> Self {
        match e {
            SweepError::BadInput(m) => CliError::BadInput(m),
            SweepError::Stopped(m) => CliError::RunFailed(m),
        }
    }
}

fn default_out(spec: &Path) -> PathBuf {
    let stem = spec
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "sweep".into());
    PathBuf::from("recordings").join(format!("sweep-{stem}.csv"))
}

/// Run the `sweep` command.
pub fn run(args: SweepArgs) -> Result<(), CliError> {
    match args.command {
        Some(SweepCommand::Merge {
            out,
            shards,
            spec,
            format,
        }) => {
            super::check_folder_exists("merge OUT", &out)?;
            let spec = spec.map(|s| sweep::load(&s)).transpose()?;
            let points = sweep::merge(&out, &shards, spec.as_ref(), format)?;
            eprintln!(
                "sweep: merged {} shards, {points} points → {}",
                shards.len(),
                out.display()
            );
            Ok(())
        }
        Some(SweepCommand::Outcomes { motion }) => {
            // The parser let only the motions' names through.
            let motion = Motion::from_name(&motion).expect("a motion's name");
            super::say(&motion::with_motion(motion, Catalogue));
            Ok(())
        }
        Some(SweepCommand::Slurm {
            spec,
            tasks,
            submit,
            partition,
            time,
            cpus_per_task,
            out,
            mem,
            account,
            qos,
            constraint,
            signal,
            max_running,
            sbatch_option,
            merge_time,
            merge_partition,
            format,
        }) => {
            if let Some(out) = &out {
                super::check_folder_exists("--out", out)?;
            }
            let loaded = sweep::load(&spec)?;
            let absolute = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
            let out = absolute(&out.unwrap_or_else(|| default_out(&spec)));
            if tasks as usize > loaded.points {
                return Err(CliError::BadInput(format!(
                    "--tasks {tasks}: more tasks than the grid's {} points",
                    loaded.points
                )));
            }
            let job = slurm::Job {
                binary: std::env::current_exe().map_err(|e| {
                    CliError::BadInput(format!("cannot find this program's path: {e}"))
                })?,
                spec: absolute(&spec),
                out,
                format,
                tasks: tasks as usize,
                cpus_per_task: cpus_per_task as usize,
                partition,
                time,
                mem,
                account,
                qos,
                constraint,
                signal: (signal != "none").then_some(signal),
                max_running,
                extra: sbatch_option,
                merge_time,
                merge_partition,
            };
            job.check().map_err(CliError::BadInput)?;
            // Every file the job writes — the merged CSV, the scripts, the shards — lands
            // beside --out: a folder or a device there is refused (`/dev/null` once gave
            // `/dev/null.sbatch`), and none may be an input.
            let resolved = crate::record::resolve_target(&job.out).unwrap_or(job.out.clone());
            if resolved.is_dir() || crate::record::is_special_file(&resolved) {
                return Err(CliError::BadInput(format!(
                    "--out {}: is a folder or a device; give the merged CSV's file name (the scripts and shards go beside it)",
                    job.out.display()
                )));
            }
            let (array_path, merge_path) = job.script_paths();
            // The shards differ only in their index: the last has the longest name.
            let last_shard = job.shards().pop().unwrap_or(job.out.clone());
            for written in [job.out.clone(), array_path, merge_path, last_shard] {
                super::check_output("--out", &written)?;
                crate::record::check_not_input("--out", &written, &loaded.inputs())
                    .map_err(CliError::BadInput)?;
            }
            let (array, merge) = job
                .write()
                .map_err(|e| CliError::BadInput(format!("cannot write the job scripts: {e}")))?;
            eprintln!("sweep: wrote {} and {}", array.display(), merge.display());
            if submit {
                let id = slurm::submit(&array, &[]).map_err(CliError::RunFailed)?;
                println!("array job {id}");
                let merge_id = slurm::submit(&merge, &[format!("--dependency=afterok:{id}")])
                    .map_err(CliError::RunFailed)?;
                println!("merge job {merge_id}");
            } else {
                eprintln!(
                    "sweep: submit with: jobid=$(sbatch --parsable {}) && sbatch --dependency=afterok:$jobid {}",
                    array.display(),
                    merge.display()
                );
            }
            Ok(())
        }
        None => {
            let r = args.run;
            let Some(spec_path) = r.spec else {
                return Err(CliError::BadInput("no SPEC given".into()));
            };
            if let Some(out) = &r.out {
                super::check_folder_exists("--out", out)?;
            }
            // Read, refused by its size, then checked: the size costs nothing, the check
            // of the axes' values a scene load each.
            let spec = sweep::spec::load(&spec_path)?;
            let shard = r.shard.unwrap_or(Shard::WHOLE);
            let points = shard.range(spec.points).len();
            if points > sweep::LARGE_GRID_POINTS && !r.large {
                // A row is about a dozen bytes per column (numbers in shortest form).
                let columns = 3 + spec.axes.len() + spec.outcomes.len();
                let bytes = points as f64 * columns as f64 * 12.0;
                return Err(CliError::BadInput(format!(
                    "{}: {points} points to run, a CSV of ≈ {:.1e} bytes and, at a few ms a \
                     point, about {:.0} core-hours; more than {} needs --large (or split it \
                     with --shard / sweep slurm)",
                    spec_path.display(),
                    bytes,
                    points as f64 * 3e-3 / 3600.0,
                    sweep::LARGE_GRID_POINTS
                )));
            }
            sweep::check_spec(&spec)?;
            let out = r.out.unwrap_or_else(|| {
                let whole = default_out(&spec_path);
                if shard == Shard::WHOLE {
                    whole
                } else {
                    shard.output(&whole)
                }
            });
            crate::interrupt::install();
            use std::io::IsTerminal;
            let summary = sweep::run(
                &spec,
                &Options {
                    out: out.clone(),
                    format: r.format,
                    shard,
                    existing: if r.resume {
                        Existing::Resume
                    } else if r.force {
                        Existing::Replace
                    } else {
                        Existing::Refuse
                    },
                    threads: r.threads.map(usize::from),
                    progress: std::io::stderr().is_terminal(),
                },
            )?;
            eprintln!(
                "sweep: {} points ({} run now, {} kept from before), {} failed, in {:.2} s → {}",
                summary.points,
                summary.ran,
                summary.resumed,
                summary.failed,
                summary.wall_time,
                out.display()
            );
            Ok(())
        }
    }
}

/// The measures of motion `M`, one per line.
/// [`catalogue`] for the motion `sweep outcomes` names.
struct Catalogue;

impl MotionFn for Catalogue {
    type Output = String;
    fn call<M: motion::Motion>(self) -> String {
        catalogue::<M>()
    }
}

fn catalogue<M: motion::Motion>() -> String {
    let mut out = format!("{} measures (CSV column [unit]: meaning):\n", M::COMMAND);
    for m in measure::catalogue::<M>() {
        out.push_str(&format!("  {} [{}]: {}\n", m.name, m.unit, m.about));
    }
    out
}
