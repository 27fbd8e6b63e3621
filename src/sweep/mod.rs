//! Sweeps: a grid over any scene keys ([`spec`]), each point a scene taken through the
//! pipeline ([`crate::motion::run`]) and measured from the motion's catalogue
//! ([`crate::motion::measure`]), one CSV row per point ([`table`]). Points run on all cores;
//! a grid splits into deterministic shards for a cluster, whose outputs [`merge`] joins into
//! the single-machine file byte for byte; [`slurm`] writes and submits the array job.
//!
//! Rows reach the file in grid order, each appended and flushed as soon as the points
//! before it are done: a run killed at any moment (a scheduler's time limit) leaves a
//! valid prefix, and `--resume` continues after it.

pub mod parquet;
pub mod slurm;
pub mod spec;
pub mod table;

use crate::interrupt;
use crate::motion::measure::{self, Measure, MeasureInfo, Needs};
use crate::motion::{self, Motion, MotionFn};
use crate::scene::SceneError;
use crate::trajectory::RunEnd;
pub use spec::Spec;
use std::collections::BTreeMap;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Why a sweep did not finish.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A bad spec, flag or output path (exit 2; nothing written).
    #[error("{0}")]
    BadInput(String),
    /// The sweep stopped (a signal, a write error) after writing the rows it had (exit 1).
    #[error("{0}")]
    Stopped(String),
}

impl From<SceneError> for SweepError {
    fn from(e: SceneError) -> Self {
        SweepError::BadInput(e.to_string())
    }
}

/// The I-th of N deterministic slices of a grid: the points `[I·P/N, (I+1)·P/N)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This slice, 0-based.
    pub index: usize,
    /// Number of slices.
    pub count: usize,
}

impl Shard {
    /// The whole grid.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Parse `I/N` (0 ≤ I < N).
    pub fn parse(text: &str) -> Result<Self, String> {
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| format!("\"{text}\": expected I/N, e.g. 0/4"))?;
        let (index, count) = (
            i.trim()
                .parse::<usize>()
                .map_err(|_| format!("\"{i}\" is not a shard index"))?,
            n.trim()
                .parse::<usize>()
                .map_err(|_| format!("\"{n}\" is not a shard count"))?,
        );
        if count == 0 || index >= count {
            return Err(format!("{index}/{count}: expected 0 ≤ I < N"));
        }
        Ok(Self { index, count })
    }

    /// The grid points of this slice of a grid of `points`.
    pub fn range(&self, points: usize) -> std::ops::Range<usize> {
        let at = |i: usize| (i as u128 * points as u128 / self.count as u128) as usize;
        at(self.index)..at(self.index + 1)
    }

    /// The shard's output beside `out`: `NAME.shard-I-of-N.csv`.
    pub fn output(&self, out: &Path) -> PathBuf {
        let stem = out
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        out.with_file_name(format!("{stem}.shard-{}-of-{}.csv", self.index, self.count))
    }
}

/// Seconds between two progress lines on stderr when it is not a terminal (no bar): the
/// run commands' interval too ([`crate::progress::LOG_SECONDS`]).
pub const PROGRESS_LOG_SECONDS: f64 = crate::progress::LOG_SECONDS;

/// Grids beyond this many points are refused unless asked for (`sweep --large`): 10⁷
/// rows are ≈ 1 GB of CSV and, at a few ms a point, a day of one core.
pub const LARGE_GRID_POINTS: usize = 10_000_000;

/// Most worker threads per core a sweep starts (`--threads` beyond is cut, as it is to the
/// points left to run).
pub const MAX_THREADS_PER_CORE: usize = 4;

/// The format of a sweep's table (`--format`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Format {
    /// CSV with its sidecar `PATH.meta.json` ([`table`]): rows appended as they finish,
    /// so a stopped run resumes and shards merge.
    #[default]
    Csv,
    /// Parquet, typed columns and the sidecar in its key-value metadata ([`parquet`]):
    /// written once the sweep (or merge) ends.
    Parquet,
}

/// What to do with an output file that exists.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Existing {
    /// Refuse (exit 2): a finished sweep is not overwritten by accident.
    Refuse,
    /// Keep its rows and run the points after them (`--resume`).
    Resume,
    /// Start it again (`--force`).
    Replace,
}

/// How to run a sweep.
#[derive(Debug, Clone)]
pub struct Options {
    /// The table written.
    pub out: PathBuf,
    /// Its format.
    pub format: Format,
    /// The slice of the grid run here.
    pub shard: Shard,
    /// An existing `out`.
    pub existing: Existing,
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// Draw a progress bar with an ETA on stderr; otherwise write a progress line every
    /// [`PROGRESS_LOG_SECONDS`].
    pub progress: bool,
}

/// What a sweep did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Points of this shard.
    pub points: usize,
    /// Points already in the file (resumed).
    pub resumed: usize,
    /// Points run now.
    pub ran: usize,
    /// Points that failed (a row with its reason).
    pub failed: usize,
    /// Wall time, s.
    pub wall_time: f64,
}

/// The measures `spec` asks for, from `M`'s catalogue, checked against its solver.
pub fn check_outcomes<M: Motion>(spec: &Spec) -> Result<Vec<&'static MeasureInfo>, SceneError> {
    let error = |key: &str, message: String| SceneError {
        origin: spec.path.display().to_string(),
        key: key.into(),
        message,
    };
    let mut measures = Vec::new();
    for name in &spec.outcomes {
        let Some(info) = measure::find::<M>(name) else {
            let known: Vec<&str> = measure::catalogue::<M>().map(|m| m.name).collect();
            return Err(error(
                "outcomes",
                format!(
                    "\"{}\" is not a measure of {}; expected one of: {}",
                    crate::scene::cap_echo(name, crate::scene::ECHO_LIMIT),
                    M::COMMAND,
                    known.join(", ")
                ),
            ));
        };
        let solver = spec.solver;
        let missing = match info.needs {
            Needs::Ode => !solver.runs_ode(),
            Needs::Engine => !solver.runs_engine(),
            Needs::Both => solver != motion::SolverChoice::Both,
            Needs::Any | Needs::Model => false,
        };
        if missing {
            return Err(error(
                "outcomes",
                format!(
                    "\"{name}\" needs the {:?} run(s); this spec's solver does not run it (set solver = \"both\")",
                    info.needs
                ),
            ));
        }
        if measures.iter().any(|m: &&MeasureInfo| m.name == name) {
            return Err(error("outcomes", format!("\"{name}\" is listed twice")));
        }
        measures.push(info);
    }
    Ok(measures)
}

/// Load the spec at `path` and check it completely for its motion: keys, values, measures.
pub fn load(path: &Path) -> Result<Spec, SceneError> {
    let spec = spec::load(path)?;
    check_spec(&spec)?;
    Ok(spec)
}

/// [`load`] from the spec's `text`, `path` naming it ([`spec::load_text`]).
pub fn load_text(path: &Path, text: &str) -> Result<Spec, SceneError> {
    let spec = spec::load_text(path, text)?;
    check_spec(&spec)?;
    Ok(spec)
}

/// Check a spec read by [`spec::load`] for its motion: keys, values, measures (what
/// [`load`] does after reading; a caller that refuses a grid by its size first reads,
/// refuses, then checks).
pub fn check_spec(spec: &Spec) -> Result<(), SceneError> {
    motion::with_motion(spec.motion, Check(spec))
}

/// [`check`] for the spec's motion.
struct Check<'a>(&'a Spec);

impl MotionFn for Check<'_> {
    type Output = Result<(), SceneError>;
    fn call<M: Motion>(self) -> Self::Output {
        check::<M>(self.0)
    }
}

fn check<M: Motion>(spec: &Spec) -> Result<(), SceneError> {
    check_outcomes::<M>(spec)?;
    spec.check_values(M::load_text)
}

/// Run the sweep `spec` (already [`load`]ed) as `options` say.
pub fn run(spec: &Spec, options: &Options) -> Result<Summary, SweepError> {
    match options.format {
        Format::Csv => motion::with_motion(spec.motion, Run { spec, options }),
        Format::Parquet => run_parquet(spec, options),
    }
}

/// [`run`] into a Parquet table: the rows go to a hidden CSV beside `out` (the same
/// ordered, flushed rows), converted once every point is done and removed. A stopped run
/// writes nothing to `out`.
fn run_parquet(spec: &Spec, options: &Options) -> Result<Summary, SweepError> {
    let out = &options.out;
    let bad = |m: &str| SweepError::BadInput(format!("{}: {m}", out.display()));
    if options.existing == Existing::Resume {
        return Err(bad(
            "--resume needs --format csv: a Parquet table is written once the sweep ends, \
             a CSV row by row",
        ));
    }
    if options.shard != Shard::WHOLE {
        return Err(bad(
            "--shard writes CSV shards (for `sweep merge`, which takes --format parquet)",
        ));
    }
    crate::record::check_writable(out).map_err(|e| bad(&format!("cannot write there: {e}")))?;
    crate::record::check_not_input("--out", out, &spec.inputs()).map_err(SweepError::BadInput)?;
    let target =
        crate::record::resolve_target(out).map_err(|e| bad(&format!("cannot write there: {e}")))?;
    if options.existing == Existing::Refuse
        && target.exists()
        && !crate::record::is_special_file(&target)
    {
        return Err(bad("exists; run with --force to replace it"));
    }
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let work = match crate::record::is_special_file(&target) {
        true => std::env::temp_dir(),
        false => target.parent().map_or_else(PathBuf::new, Path::to_path_buf),
    }
    .join(format!(".{name}.rows-{}.csv", std::process::id()));
    let remove_work = || {
        let _ = std::fs::remove_file(&work);
        let _ = std::fs::remove_file(table::meta_path(&work));
    };
    let summary = run(
        spec,
        &Options {
            out: work.clone(),
            format: Format::Csv,
            existing: Existing::Replace,
            ..options.clone()
        },
    )
    .map_err(|e| {
        remove_work();
        match e {
            SweepError::Stopped(m) => SweepError::Stopped(format!(
                "{}: not written, the sweep stopped ({m}); a Parquet table is written once \
                 every point is done: for a sweep to resume, write --format csv",
                out.display()
            )),
            other => other,
        }
    })?;
    let converted = (|| -> io::Result<()> {
        let file = table::read(&work)?;
        let meta = table::Meta::read(&work)
            .map_err(io::Error::other)?
            .ok_or_else(|| io::Error::other("the rows' sidecar is gone"))?;
        parquet::write(out, &meta, file.rows.iter().map(|(_, l)| l.as_str()))
    })();
    remove_work();
    converted.map_err(|e| SweepError::Stopped(format!("{}: {e}", out.display())))?;
    Ok(summary)
}

/// [`run_motion`] for the spec's motion.
struct Run<'a> {
    spec: &'a Spec,
    options: &'a Options,
}

impl MotionFn for Run<'_> {
    type Output = Result<Summary, SweepError>;
    fn call<M: Motion>(self) -> Self::Output {
        run_motion::<M>(self.spec, self.options)
    }
}

/// The table's sidecar `spec` writes and its float axes ([`Spec::float_axes`]), for the
/// spec's motion.
struct Header<'a>(&'a Spec);

impl MotionFn for Header<'_> {
    type Output = Result<(table::Meta, Vec<bool>), SceneError>;
    fn call<M: Motion>(self) -> Self::Output {
        let floats = self.0.float_axes(M::load_text);
        Ok((
            table::meta(self.0, &check_outcomes::<M>(self.0)?, &floats),
            floats,
        ))
    }
}

/// Measure one grid point: its scene, the solvers, the measures; `Err` is the reason of a
/// failed point (a scene refused in this combination, a step too coarse, a solver failure,
/// a non-finite state, a panic).
pub fn evaluate<M: Motion>(
    spec: &Spec,
    measures: &[&MeasureInfo],
    point: usize,
) -> Result<Vec<Measure>, String> {
    let attempt = || -> Result<Vec<Measure>, String> {
        let text = spec.scene_text(point)?;
        let scene = M::load_text(&spec.path, &text).map_err(|e| e.message_with_key())?;
        if let (motion::SolverChoice::Engine | motion::SolverChoice::Both, Some(why)) =
            (spec.solver, scene.engine_unavailable())
        {
            return Err(format!("engine: {why}"));
        }
        motion::check_work(&scene, spec.solver)?;
        let mut runs = motion::run(&scene, spec.solver);
        for outcome in runs.ode.iter_mut().chain(runs.engine.iter_mut()) {
            outcome.trajectory.end_at_non_finite();
            if let RunEnd::Failed { t, reason } = &outcome.trajectory.end {
                return Err(format!(
                    "{} failed at t = {t} s: {reason}",
                    outcome.trajectory.solver.name()
                ));
            }
        }
        Ok(measures
            .iter()
            .map(|m| measure::measure(&scene, m, &runs))
            .collect())
    };
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(attempt)).unwrap_or_else(|panic| {
        let text = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        Err(format!("panic: {text}"))
    })
}

/// Rows finished out of order wait here until the points before them are written.
struct Ordered {
    next: usize,
    pending: BTreeMap<usize, String>,
    file: std::fs::File,
    /// The old table a `--force` run replaces, until the new one has its first row.
    replacing: Option<Replacing>,
    error: Option<io::Error>,
}

impl Ordered {
    fn push(&mut self, k: usize, line: String) {
        self.pending.insert(k, line);
        while let Some(line) = self.pending.remove(&self.next) {
            // One write per row, straight to the file (no buffer to lose on a kill).
            if let Err(e) = self.file.write_all(line.as_bytes()) {
                self.error.get_or_insert(e);
                return;
            }
            self.next += 1;
            if let Some(replacing) = self.replacing.take()
                && let Err(e) = replacing.commit(&self.file)
            {
                self.error.get_or_insert(e);
                return;
            }
        }
    }
}

fn run_motion<M: Motion>(spec: &Spec, options: &Options) -> Result<Summary, SweepError> {
    let started = std::time::Instant::now();
    let measures = check_outcomes::<M>(spec)?;
    let floats = spec.float_axes(M::load_text);
    let meta = table::meta(spec, &measures, &floats);
    let range = options.shard.range(spec.points);
    // As `sweep slurm --tasks` is: a shard count beyond the points would give empty
    // shards, header-only files that look like finished work.
    if options.shard.count > spec.points {
        return Err(SweepError::BadInput(format!(
            "--shard {}/{}: more shards than the grid's {} points",
            options.shard.index, options.shard.count, spec.points
        )));
    }
    // Bad outputs are bad input: refused (exit 2) before any point runs.
    crate::record::check_writable(&options.out).map_err(|e| {
        SweepError::BadInput(format!(
            "{}: cannot write there: {e}",
            options.out.display()
        ))
    })?;
    crate::record::check_not_input("--out", &options.out, &spec.inputs())
        .map_err(SweepError::BadInput)?;
    let OutputFile {
        file,
        resumed,
        replacing,
    } = open_output(
        &options.out,
        spec,
        (&meta, &floats),
        range.clone(),
        options.existing,
    )?;
    let todo: Vec<usize> = range.clone().skip(resumed).collect();
    let bar = if options.progress {
        let bar = indicatif::ProgressBar::new(todo.len() as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{prefix} [{bar:30}] {pos}/{len} points, {elapsed} elapsed, ETA {eta}",
        ) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_prefix(
            spec.path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
        );
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };
    let ordered = Mutex::new(Ordered {
        next: 0,
        pending: BTreeMap::new(),
        file,
        replacing,
        error: None,
    });
    let next = AtomicUsize::new(0);
    let failed = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    // Off a terminal (a batch job's log) there is no bar: a line every
    // PROGRESS_LOG_SECONDS says how far the sweep is.
    let progress_log = Mutex::new(crate::progress::ProgressLog::new(
        started,
        PROGRESS_LOG_SECONDS,
    ));
    let log_progress = |out: &Ordered| {
        if options.progress {
            return;
        }
        let mut log = progress_log.lock().unwrap_or_else(|p| p.into_inner());
        let done = out.next;
        if let Some(line) = log.due(done as f64, todo.len() as f64, || {
            format!(
                "sweep: {} of {} points written",
                resumed + done,
                range.len()
            )
        }) {
            eprintln!("{line}");
        }
    };
    // Bounded by the points left and the cores: `--threads 65535` on a small grid once
    // started 65,535 threads, minutes of start-up with memory growing, for no speed.
    // Up to MAX_THREADS_PER_CORE per core are allowed (oversubscribing on purpose).
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let most = (MAX_THREADS_PER_CORE * cores).min(todo.len()).max(1);
    let threads = options
        .threads
        .unwrap_or_else(rayon::current_num_threads)
        .clamp(1, most);
    if let Some(asked) = options.threads.filter(|&n| n > threads) {
        eprintln!(
            "sweep: --threads {asked}: running {threads} ({cores} cores, at most \
             {MAX_THREADS_PER_CORE} threads each; {} points to run)",
            todo.len()
        );
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SweepError::BadInput(format!("cannot start {threads} threads: {e}")))?;
    // Each worker takes the next point when it is free, so rows finish nearly in order
    // and few wait in `pending` (a split of the range per thread would hold half the grid
    // back until the end).
    pool.scope(|s| {
        for _ in 0..threads {
            s.spawn(|_| {
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    if k >= todo.len() || stop.load(Ordering::Relaxed) || interrupt::requested() {
                        break;
                    }
                    let point = todo[k];
                    let result = evaluate::<M>(spec, &measures, point);
                    // A point cut short by the signal is not a result: leave it to --resume.
                    if interrupt::requested() {
                        break;
                    }
                    if result.is_err() {
                        failed.fetch_add(1, Ordering::Relaxed);
                    }
                    let line =
                        table::row(point, &spec.values(point), &floats, &result, measures.len());
                    let mut out = ordered.lock().unwrap_or_else(|p| p.into_inner());
                    out.push(k, line);
                    if out.error.is_some() {
                        stop.store(true, Ordering::Relaxed);
                    }
                    log_progress(&out);
                    bar.inc(1);
                }
            });
        }
    });
    bar.finish_and_clear();
    let mut ordered = ordered.into_inner().unwrap_or_else(|p| p.into_inner());
    let written = ordered.next;
    // A --force run that wrote no row: a finished one (a shard with no points) puts its
    // header-only table in place; a stopped one leaves the old table.
    if let Some(replacing) = ordered.replacing.take() {
        let finished = ordered.error.is_none() && !interrupt::requested() && written == todo.len();
        if !finished {
            replacing.abandon();
            let why = ordered.error.map_or("stopped".to_string(), |e| {
                format!("writing the first row failed: {e}")
            });
            return Err(SweepError::Stopped(format!(
                "{why} before the first row; {} is unchanged (the old table is kept)",
                options.out.display()
            )));
        }
        replacing.commit(&ordered.file).map_err(|e| {
            SweepError::Stopped(format!(
                "{}: {e}; the old table is kept",
                options.out.display()
            ))
        })?;
    }
    if let Some(e) = ordered.error {
        return Err(SweepError::Stopped(format!(
            "{}: writing a row failed after {} of {} points: {e}",
            options.out.display(),
            resumed + written,
            range.len()
        )));
    }
    if interrupt::requested() || written < todo.len() {
        return Err(SweepError::Stopped(format!(
            "interrupted after {} of {} points; {} holds them — run again with --resume to finish",
            resumed + written,
            range.len(),
            options.out.display()
        )));
    }
    Ok(Summary {
        points: range.len(),
        resumed,
        ran: written,
        failed: failed.into_inner(),
        wall_time: started.elapsed().as_secs_f64(),
    })
}

/// A `--force` run over a finished table: the new table is written under a temporary
/// name beside it and renamed over it once it holds its header and first row, so a run
/// that fails before (a full disk, a signal) leaves the old table as it was. The old
/// file stays open, and locked, until then.
struct Replacing {
    temporary: PathBuf,
    target: PathBuf,
    /// The new table's sidecar and the table's path as given (the sidecar goes beside it).
    meta: table::Meta,
    out: PathBuf,
    _old: std::fs::File,
}

impl Replacing {
    /// Put the new table (the temporary file, `new`) and its sidecar in place of the old.
    fn commit(self, new: &std::fs::File) -> io::Result<()> {
        new.sync_all()?;
        self.meta.write(&self.out)?;
        std::fs::rename(&self.temporary, &self.target)
    }

    /// Give up the new table: the old one stays.
    fn abandon(self) {
        let _ = std::fs::remove_file(&self.temporary);
    }
}

/// The file rows are appended to, locked for the run, and the old table it replaces.
struct OutputFile {
    file: std::fs::File,
    resumed: usize,
    replacing: Option<Replacing>,
}

/// Take the run's advisory lock on `file` (`flock`, released when the file is closed —
/// by the kernel too when the process is killed). `Ok(false)`: another process holds it.
/// A file system without locks (some network mounts) gets no lock, with a warning.
fn lock(file: &std::fs::File, out: &Path) -> Result<bool, SweepError> {
    match file.try_lock() {
        Ok(()) => Ok(true),
        Err(std::fs::TryLockError::WouldBlock) => Ok(false),
        Err(std::fs::TryLockError::Error(e)) => {
            eprintln!(
                "sweep: warning: {}: cannot lock it ({e}); a second sweep writing it at the same time would not be refused",
                out.display()
            );
            Ok(true)
        }
    }
}

/// Open the output for appending rows: a new file with `meta`'s column row and its
/// sidecar beside it ([`table::meta_path`]; none for a device or FIFO), or (resuming) the
/// existing one after checking it and its sidecar are this sweep's, cut after its last
/// complete row; or
/// (replacing) a new table that takes the old one's place at its first row. The output
/// is locked for the run: a second sweep writing it at the same time is refused. A file
/// that holds no complete header (0 bytes, or a run killed while writing it) is treated
/// as empty.
fn open_output(
    out: &Path,
    spec: &Spec,
    (meta, floats): (&table::Meta, &[bool]),
    range: std::ops::Range<usize>,
    existing: Existing,
) -> Result<OutputFile, SweepError> {
    use std::io::{Read, Seek};
    let header = &meta.column_row();
    let bad = |m: String| SweepError::BadInput(format!("{}: {m}", out.display()));
    let busy = || {
        bad(
            "another sweep is writing it now (it holds the file's lock); wait for that run to \
             end, or choose another --out"
                .into(),
        )
    };
    let target =
        crate::record::resolve_target(out).map_err(|e| bad(format!("cannot write there: {e}")))?;
    // A device or FIFO (`--out /dev/null`, `--out -` for stdout) is written to directly:
    // nothing to lock, resume or replace, and no finished table to protect.
    if crate::record::is_special_file(&target) {
        if existing == Existing::Resume {
            return Err(bad("cannot resume: not a regular file".into()));
        }
        let mut file = std::fs::OpenOptions::new()
            .write(true)
            .open(&target)
            .map_err(|e| bad(format!("cannot write there: {e}")))?;
        file.write_all(header.as_bytes())
            .map_err(|e| SweepError::Stopped(format!("{}: {e}", out.display())))?;
        return Ok(OutputFile {
            file,
            resumed: 0,
            replacing: None,
        });
    }
    if let Some(parent) = target.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .map_err(|e| bad(format!("cannot create its folder: {e}")))?;
    }
    // Opened without truncating, then locked, then checked to be still the file at the
    // path (a --force run may have renamed a new table over it in between).
    let mut attempts = 0;
    let (mut file, created) = loop {
        let created = !target.exists();
        let file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&target)
            .map_err(|e| bad(format!("cannot write there: {e}")))?;
        if !lock(&file, out)? {
            return Err(busy());
        }
        if crate::record::same_file_handle(&file, &target) {
            break (file, created);
        }
        attempts += 1;
        if attempts == 3 {
            return Err(busy());
        }
    };
    let mut text = String::new();
    file.read_to_string(&mut text)
        .map_err(|e| bad(format!("cannot read it: {e}")))?;
    let write_header = |file: &mut std::fs::File| -> io::Result<()> {
        file.set_len(0)?;
        file.seek(io::SeekFrom::Start(0))?;
        file.write_all(header.as_bytes())
    };
    if created || table::is_unstarted(&text, header) {
        // The sidecar first: a table is never without its metadata.
        if let Err(e) = meta.write(out).and_then(|()| write_header(&mut file)) {
            // Nothing of value was there: leave no header cut short behind.
            let _ = std::fs::remove_file(&target);
            return Err(SweepError::Stopped(format!("{}: {e}", out.display())));
        }
        return Ok(OutputFile {
            file,
            resumed: 0,
            replacing: None,
        });
    }
    match existing {
        Existing::Refuse => Err(bad(
            "exists; run with --resume to continue it, or --force to start it again".into(),
        )),
        Existing::Resume => {
            let found = table::parse_text(&text).map_err(|e| bad(format!("cannot resume: {e}")))?;
            let kept = table::Meta::read(out)
                .map_err(|e| bad(format!("cannot resume: {e}")))?
                .ok_or_else(|| {
                    bad(format!(
                        "cannot resume: its sidecar {} (the spec digest, the columns) is missing; remove the table or start again with --force",
                        table::meta_path(out).display()
                    ))
                })?;
            if found.header != *header || !kept.same_table(meta) {
                return Err(bad(
                    "was written by another spec (its columns or its sidecar's spec digest differ); remove it or choose another --out".into(),
                ));
            }
            let expected: Vec<usize> = range.clone().take(found.rows.len()).collect();
            let points: Vec<usize> = found.rows.iter().map(|r| r.0).collect();
            if points != expected {
                return Err(bad(format!(
                    "its rows are not the first points of this shard ({}..{}) in order; remove it to start again",
                    range.start, range.end
                )));
            }
            for (point, line) in &found.rows {
                table::check_row(Some((spec, floats)), header, *point, line).map_err(|m| {
                    bad(format!(
                        "cannot resume: {m}; remove it or start again with --force"
                    ))
                })?;
            }
            // Appending after a cut to the last complete row (a kill can leave half a row).
            file.set_len(found.complete_bytes as u64)
                .and_then(|()| file.seek(io::SeekFrom::End(0)))
                .map_err(|e| bad(format!("cannot resume: {e}")))?;
            Ok(OutputFile {
                file,
                resumed: found.rows.len(),
                replacing: None,
            })
        }
        Existing::Replace => {
            crate::record::remove_stale_partials(&target);
            let name = target
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let temporary =
                target.with_file_name(format!(".{name}.partial-{}", std::process::id()));
            let mut new = std::fs::File::create(&temporary)
                .map_err(|e| bad(format!("cannot write there: {e}")))?;
            // Locked before it takes the old one's place, so the lock never lapses.
            lock(&new, out)?;
            if let Err(e) = new.write_all(header.as_bytes()) {
                let _ = std::fs::remove_file(&temporary);
                return Err(SweepError::Stopped(format!(
                    "{}: {e}; the old table is kept",
                    out.display()
                )));
            }
            Ok(OutputFile {
                file: new,
                resumed: 0,
                replacing: Some(Replacing {
                    temporary,
                    target,
                    meta: meta.clone(),
                    out: out.to_path_buf(),
                    _old: file,
                }),
            })
        }
    }
}

/// Join shard outputs into `out`: every point of the grid exactly once, in grid order, the
/// sidecars ([`table::Meta`], with the spec digest) and column rows checked equal across
/// shards and every row's cells and status checked; with `spec` (`--spec`), the sidecar
/// must be the spec's and every row's axis values those of its point. The bytes (table
/// and sidecar) are those of the single-machine run. Written atomically: on any error
/// nothing is written.
///
/// `format` [`Format::Parquet`] writes the table as Parquet instead ([`parquet::write`]).
pub fn merge(
    out: &Path,
    shards: &[PathBuf],
    spec: Option<&Spec>,
    format: Format,
) -> Result<usize, SweepError> {
    crate::record::check_writable(out)
        .map_err(|e| SweepError::BadInput(format!("{}: cannot write there: {e}", out.display())))?;
    let expected = match spec {
        Some(spec) => Some(motion::with_motion(spec.motion, Header(spec))?),
        None => None,
    };
    let mut header: Option<(String, table::Meta, &Path)> = None;
    let mut rows: BTreeMap<usize, String> = BTreeMap::new();
    let mut duplicates = Vec::new();
    for path in shards {
        crate::record::check_not_input("merge OUT", out, &[("the shard", path)])
            .map_err(SweepError::BadInput)?;
        let file = table::read(path).map_err(|e| SweepError::BadInput(e.to_string()))?;
        let meta = table::Meta::read(path)
            .map_err(SweepError::BadInput)?
            .ok_or_else(|| {
                SweepError::BadInput(format!(
                    "{}: its sidecar {} (the spec digest, the columns) is missing",
                    path.display(),
                    table::meta_path(path).display()
                ))
            })?;
        if let (Some((expected, _)), Some(spec)) = (&expected, spec)
            && (file.header != expected.column_row() || !meta.same_table(expected))
        {
            return Err(SweepError::BadInput(format!(
                "{}: was written by another spec than {} (its columns or its sidecar's spec digest differ)",
                path.display(),
                spec.path.display()
            )));
        }
        let with_spec = spec.zip(expected.as_ref().map(|(_, f)| f.as_slice()));
        for (point, line) in &file.rows {
            table::check_row(with_spec, &file.header, *point, line)
                .map_err(|m| SweepError::BadInput(format!("{}: {m}", path.display())))?;
        }
        match &header {
            None => header = Some((file.header.clone(), meta, path)),
            Some((h, m, first)) if *h != file.header || !m.same_table(&meta) => {
                return Err(SweepError::BadInput(format!(
                    "{} and {}: different columns or spec digests (their sidecars); they come from different specs",
                    first.display(),
                    path.display()
                )));
            }
            _ => {}
        }
        for (point, line) in file.rows {
            if rows.insert(point, line).is_some() {
                duplicates.push(point);
            }
        }
    }
    let Some((header, meta, _)) = header else {
        return Err(SweepError::BadInput("no shard files given".into()));
    };
    let points = meta.points;
    let list = |v: &[usize]| {
        let shown: Vec<String> = v.iter().take(10).map(|p| p.to_string()).collect();
        format!(
            "{}{}",
            shown.join(", "),
            if v.len() > 10 { ", …" } else { "" }
        )
    };
    if !duplicates.is_empty() {
        return Err(SweepError::BadInput(format!(
            "{} points appear in more than one row: {}",
            duplicates.len(),
            list(&duplicates)
        )));
    }
    let missing: Vec<usize> = (0..points).filter(|p| !rows.contains_key(p)).collect();
    if !missing.is_empty() {
        return Err(SweepError::BadInput(format!(
            "{} of {points} points are missing (unfinished shards? resubmit them with --resume): {}",
            missing.len(),
            list(&missing)
        )));
    }
    if let Some(extra) = rows.keys().find(|&&p| p >= points) {
        return Err(SweepError::BadInput(format!(
            "point {extra} is outside the grid of {points}"
        )));
    }
    if format == Format::Parquet {
        parquet::write(out, &meta, rows.values().map(String::as_str))
            .map_err(|e| SweepError::Stopped(format!("{}: {e}", out.display())))?;
        return Ok(points);
    }
    let mut file = crate::record::AtomicFile::create(out)
        .map_err(|e| SweepError::BadInput(format!("{}: cannot write there: {e}", out.display())))?;
    let direct = file.is_direct();
    let written = (|| -> io::Result<()> {
        let w = file.writer();
        w.write_all(header.as_bytes())?;
        for line in rows.values() {
            w.write_all(line.as_bytes())?;
        }
        Ok(())
    })()
    // The sidecar first (a device or FIFO gets none): a table is never without it.
    .and_then(|()| if direct { Ok(()) } else { meta.write(out) })
    .and_then(|()| file.commit());
    written.map_err(|e| SweepError::Stopped(format!("{}: {e}", out.display())))?;
    Ok(points)
}
