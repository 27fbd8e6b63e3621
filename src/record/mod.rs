//! Sinks for a run. Each writes under a temporary name beside the target and renames it
//! when complete, so a reader never sees a half-written file.
//!
//! The recorders ([`rerun`], [`mcap`]) take a [`RecordedRun`]: the ODE trajectory, and
//! optionally the engine's trajectory of the same motion, drawn by the scene's
//! [`view::View`]. With both, the engine's body is the main drawing, the ODE's a ghost
//! beside it, and the engine − ODE position error is a series of its own.

pub mod csv;
pub mod mcap;
pub mod rerun;
pub mod view;

use crate::analysis::PositionErrors;
use crate::feed::SampleFeed;
use crate::trajectory::{Sample, Solver, Trajectory};
use view::View;

use std::borrow::Cow;

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file being written under a temporary name; [`AtomicFile::commit`] renames it into
/// place, dropping it uncommitted removes it.
///
/// A symlink target is followed: the file is written atomically beside the link's final
/// target, and the link is kept. A target that exists and is neither a regular file nor a
/// folder (a device such as `/dev/null`, a FIFO, a socket) is written to directly — there
/// is nothing to rename over, and renaming would replace the device node with a regular
/// file — so it gets no atomicity (docs/reliability.md).
pub struct AtomicFile {
    target: PathBuf,
    temporary: PathBuf,
    writer: Option<BufWriter<File>>,
    direct: bool,
}

/// Most symlinks followed when resolving a target (the kernel's own limit, `MAXSYMLINKS`).
const MAX_SYMLINKS: usize = 40;

/// The path a write to `target` lands on: `target` with its symlinks followed (a dangling
/// link gives the path it points to, which the write then creates).
pub fn resolve_target(target: &Path) -> io::Result<PathBuf> {
    let mut path = target.to_path_buf();
    for _ in 0..MAX_SYMLINKS {
        match fs::symlink_metadata(&path) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = fs::read_link(&path)?;
                path = match path.parent() {
                    Some(parent) if link.is_relative() => parent.join(link),
                    _ => link,
                };
            }
            _ => return Ok(path),
        }
    }
    Err(io::Error::other(format!(
        "more than {MAX_SYMLINKS} symbolic links to follow"
    )))
}

/// Whether `path` (already resolved) exists and is neither a regular file nor a folder: a
/// device, FIFO or socket, written to directly rather than replaced.
pub fn is_special_file(path: &Path) -> bool {
    fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// The temporary name beside `target` for this process.
fn temporary_name(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    target.with_file_name(format!(".{name}.partial-{}", std::process::id()))
}

/// Remove the temporary files `.NAME.partial-PID` beside `target` left by processes that
/// no longer run (a run killed by SIGKILL or a power cut cannot clean up after itself).
/// A PID that is alive — another run writing the same target — is left alone. Whether a
/// PID is alive is read from `/proc`; where there is no `/proc`, nothing is removed.
pub fn remove_stale_partials(target: &Path) {
    let Some(name) = target.file_name().map(|n| n.to_string_lossy().into_owned()) else {
        return;
    };
    if !Path::new("/proc/self").exists() {
        return;
    }
    let folder = match target.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(p) => p.to_path_buf(),
        None => PathBuf::from("."),
    };
    let prefix = format!(".{name}.partial-");
    let Ok(entries) = fs::read_dir(&folder) else {
        return;
    };
    for entry in entries.flatten() {
        let file_name = entry.file_name().to_string_lossy().into_owned();
        let Some(pid) = file_name
            .strip_prefix(&prefix)
            .and_then(|p| p.parse::<u32>().ok())
        else {
            continue;
        };
        let is_file = entry.file_type().is_ok_and(|t| t.is_file());
        if is_file && pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists() {
            let _ = fs::remove_file(entry.path());
        }
    }
}

impl AtomicFile {
    /// Create the temporary file beside `target` (creating missing parent folders),
    /// following symlinks; open a special file directly (see the type's docs).
    pub fn create(target: &Path) -> io::Result<Self> {
        let target = resolve_target(target)?;
        if is_special_file(&target) {
            let file = fs::OpenOptions::new().write(true).open(&target)?;
            return Ok(Self {
                temporary: target.clone(),
                target,
                writer: Some(BufWriter::new(file)),
                direct: true,
            });
        }
        if let Some(parent) = target.parent().filter(|p| !p.as_os_str().is_empty()) {
            fs::create_dir_all(parent)?;
        }
        remove_stale_partials(&target);
        let temporary = temporary_name(&target);
        let file = File::create(&temporary)?;
        Ok(Self {
            target,
            temporary,
            writer: Some(BufWriter::new(file)),
            direct: false,
        })
    }

    /// The writer for the content.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        self.writer
            .as_mut()
            .expect("writer is present until commit")
    }

    /// Flush, sync and rename into place. On any error the temporary file is removed. A
    /// special file is only flushed (devices such as /dev/null refuse fsync).
    pub fn commit(mut self) -> io::Result<()> {
        let writer = self.writer.take().expect("writer is present until commit");
        if self.direct {
            return writer.into_inner().map(drop).map_err(|e| e.into_error());
        }
        let result = writer
            .into_inner()
            .map_err(|e| e.into_error())
            .and_then(|file| file.sync_all())
            .and_then(|()| fs::rename(&self.temporary, &self.target));
        if result.is_err() {
            let _ = fs::remove_file(&self.temporary);
        }
        result
    }
}

/// Writes go to [`AtomicFile::writer`], so a library's encoder can own the file and hand
/// it back for [`AtomicFile::commit`] (the .rrd's encoder in [`rerun`]).
impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.writer().write(buf)
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.writer().write_all(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.writer().flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.is_some() && !self.direct {
            let _ = fs::remove_file(&self.temporary);
        }
    }
}

/// Check before a run that `target` can be written, creating nothing (a refused run
/// leaves no folder behind): the name does not end in a path separator, it is not a
/// folder, the nearest existing folder on its path is a folder, and a file can be created
/// there (probed with a file that is removed at once). A special file (device, FIFO) is
/// accepted without opening it — opening a FIFO blocks until it has a reader.
pub fn check_writable(target: &Path) -> io::Result<()> {
    let text = target.as_os_str().to_string_lossy();
    if text.ends_with('/') || text.ends_with(std::path::MAIN_SEPARATOR) {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "it ends with a path separator; give a file name",
        ));
    }
    let resolved = resolve_target(target)?;
    if resolved.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::IsADirectory,
            "it is a folder; give a file name",
        ));
    }
    if is_special_file(&resolved) {
        return Ok(());
    }
    if resolved.file_name().is_none() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "it has no file name",
        ));
    }
    // The nearest folder on the path that exists: the run would create the rest.
    let mut folder = match resolved.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(p) => p.to_path_buf(),
        None => PathBuf::from("."),
    };
    while fs::symlink_metadata(&folder).is_err() {
        folder = match folder.parent().filter(|p| !p.as_os_str().is_empty()) {
            Some(p) => p.to_path_buf(),
            None => PathBuf::from("."),
        };
    }
    if !folder.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::NotADirectory,
            format!("{} is not a folder", folder.display()),
        ));
    }
    let probe = folder.join(format!(".webdyn-probe-{}", std::process::id()));
    fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)?;
    fs::remove_file(&probe)
}

/// Write `text` to `target` atomically.
pub fn write_atomic(target: &Path, text: &[u8]) -> io::Result<()> {
    let mut file = AtomicFile::create(target)?;
    file.writer().write_all(text)?;
    file.commit()
}

/// A run to record: the trajectories of one motion and the scene that draws them.
pub struct RecordedRun<'a, S: Sample> {
    /// How the motion is drawn and which series are plotted.
    pub view: &'a dyn View<S>,
    /// The reduced-ODE trajectory (the reference).
    pub ode: &'a Trajectory<S>,
    /// The engine's trajectory of the same motion, if it ran.
    pub engine: Option<&'a Trajectory<S>>,
}

impl<'a, S: Sample> RecordedRun<'a, S> {
    /// A run of the ODE alone.
    pub fn ode(view: &'a dyn View<S>, ode: &'a Trajectory<S>) -> Self {
        Self {
            view,
            ode,
            engine: None,
        }
    }

    /// The default file stem, `<command>-<case>` (`whirl-omega9`).
    pub fn stem(&self) -> String {
        format!("{}-{}", self.view.command(), self.view.case())
    }

    /// The trajectories, ODE first.
    pub fn trajectories(&self) -> Vec<&'a Trajectory<S>> {
        std::iter::once(self.ode).chain(self.engine).collect()
    }

    /// The trajectory drawn solid: the engine's when there is one.
    pub fn primary(&self) -> &'a Trajectory<S> {
        self.engine.unwrap_or(self.ode)
    }
}

/// Default of `--log-hz`: samples logged per simulated second. 200 Hz resolves the
/// fastest default motion (the vibrate web's ~11 Hz) with ~18 points per cycle and keeps
/// the 20 s whirl's recordings at a few MB.
pub const DEFAULT_LOG_HZ: f64 = 200.0;

/// Indices of the samples to log out of `len` spaced `sample_dt` apart, at about
/// `log_hz` per simulated second: every n-th sample, and always the last one so the
/// recording reaches the end (or the failure) of the run.
pub fn logged_indices(len: usize, sample_dt: f64, log_hz: f64) -> Vec<usize> {
    let mut schedule = LogSchedule::new(sample_dt, log_hz);
    schedule.update(len, true);
    schedule.indices
}

/// [`logged_indices`] of a sequence that is still growing: the indices are known as the
/// items arrive, except the last one's, which is logged once the sequence is complete.
#[derive(Debug, Clone)]
pub struct LogSchedule {
    stride: usize,
    /// The logged indices known so far; [`logged_indices`] once complete.
    pub indices: Vec<usize>,
    /// Whether the sequence is over and `indices` is whole.
    pub complete: bool,
}

impl LogSchedule {
    /// A schedule logging about `log_hz` of items spaced `sample_dt` apart, s.
    pub fn new(sample_dt: f64, log_hz: f64) -> Self {
        let stride = if log_hz.is_finite() && log_hz > 0.0 {
            ((1.0 / (log_hz * sample_dt)).round() as usize).max(1)
        } else {
            1
        };
        Self {
            stride,
            indices: Vec::new(),
            complete: false,
        }
    }

    /// Bring the indices up to a sequence of `len` items; `complete`: it will not grow.
    pub fn update(&mut self, len: usize, complete: bool) {
        if self.complete {
            return;
        }
        let mut next = self.indices.last().map_or(0, |&k| k + self.stride);
        while next < len {
            self.indices.push(next);
            next += self.stride;
        }
        if complete {
            if len > 0 && self.indices.last() != Some(&(len - 1)) {
                self.indices.push(len - 1);
            }
            self.complete = true;
        }
    }
}

/// One solver's samples as a recorder reads them: a finished trajectory, or a copy that
/// follows a [`SampleFeed`] while the run goes; with its logged samples known so far.
pub struct Track<'a, S: Sample> {
    trajectory: Cow<'a, Trajectory<S>>,
    feed: Option<&'a SampleFeed<S>>,
    /// The logged samples.
    pub schedule: LogSchedule,
}

impl<'a, S: Sample> Track<'a, S> {
    /// A finished trajectory, logged at `log_hz`.
    pub fn whole(trajectory: &'a Trajectory<S>, log_hz: f64) -> Self {
        let mut schedule = LogSchedule::new(trajectory.sample_dt, log_hz);
        schedule.update(trajectory.samples.len(), true);
        Self {
            trajectory: Cow::Borrowed(trajectory),
            feed: None,
            schedule,
        }
    }

    /// The samples of `feed` as they come, logged at `log_hz`.
    pub fn following(feed: &'a SampleFeed<S>, log_hz: f64) -> Self {
        let trajectory = feed.empty_trajectory();
        let schedule = LogSchedule::new(trajectory.sample_dt, log_hz);
        Self {
            trajectory: Cow::Owned(trajectory),
            feed: Some(feed),
            schedule,
        }
    }

    /// The samples so far (the whole run once [`Track::complete`]).
    pub fn trajectory(&self) -> &Trajectory<S> {
        &self.trajectory
    }

    /// The logged samples' indices known so far.
    pub fn indices(&self) -> &[usize] {
        &self.schedule.indices
    }

    /// Whether the run is over and every sample is here.
    pub fn complete(&self) -> bool {
        self.schedule.complete
    }

    /// Wait for samples the track lacks, or the end of the run (at once if complete).
    pub fn advance(&mut self) {
        if self.complete() {
            return;
        }
        let closed = match self.feed {
            Some(feed) => feed.follow(self.trajectory.to_mut()),
            None => true,
        };
        self.schedule.update(self.trajectory.samples.len(), closed);
    }
}

/// |engine − ODE| of the body position, m, as the engine's samples arrive (paired by time,
/// [`crate::analysis::position_errors`]), with its logged entries.
pub struct ErrorTrack {
    pairing: PositionErrors,
    paired: Vec<(usize, f64, f64)>,
    /// The logged entries of `values`.
    pub schedule: LogSchedule,
}

impl ErrorTrack {
    /// An error series logged at `log_hz` of samples `sample_dt` apart, s.
    pub fn new(sample_dt: f64, log_hz: f64) -> Self {
        Self {
            pairing: PositionErrors::default(),
            paired: Vec::new(),
            schedule: LogSchedule::new(sample_dt, log_hz),
        }
    }

    /// Pair the engine samples `engine` gained with `reference`'s.
    pub fn update<S: Sample>(&mut self, reference: &Trajectory<S>, engine: &Track<S>) {
        self.pairing
            .extend(reference, engine.trajectory(), &mut self.paired);
        self.schedule.update(self.paired.len(), engine.complete());
    }

    /// Entry `i`: (engine sample index, time in s, error in m).
    pub fn value(&self, i: usize) -> (usize, f64, f64) {
        self.paired[i]
    }
}

/// A run as the recorders write it: the reference trajectory whole (the ODE's, or the
/// engine's when it ran alone) and, when the engine ran beside the ODE, the engine's
/// samples from a feed — complete, or as the run makes them.
pub struct FollowedRun<'a, S: Sample> {
    /// How the motion is drawn and which series are plotted.
    pub view: &'a dyn View<S>,
    /// The reference trajectory, complete.
    pub reference: &'a Trajectory<S>,
    /// The engine's samples beside the reference, if it ran.
    pub engine: Option<&'a SampleFeed<S>>,
    /// An empty engine trajectory standing for the engine's in the layouts.
    engine_shape: Option<Trajectory<S>>,
}

impl<'a, S: Sample> FollowedRun<'a, S> {
    /// The run of `reference` with `engine` beside it.
    pub fn new(
        view: &'a dyn View<S>,
        reference: &'a Trajectory<S>,
        engine: Option<&'a SampleFeed<S>>,
    ) -> Self {
        Self {
            view,
            reference,
            engine,
            engine_shape: engine.map(SampleFeed::empty_trajectory),
        }
    }

    /// The run as the layouts see it ([`plots`], the blueprint): which solvers ran.
    pub fn layout(&self) -> RecordedRun<'_, S> {
        RecordedRun {
            view: self.view,
            ode: self.reference,
            engine: self.engine_shape.as_ref(),
        }
    }

    /// Whether `solver`'s body is drawn as a ghost (the ODE beside an engine).
    pub fn is_ghost(&self, solver: Solver) -> bool {
        self.engine.is_some() && solver == Solver::Ode
    }

    /// The top of the strand colour scale, N: the largest strand tension over the
    /// reference's samples logged at `log_hz` ([`logged_indices`]), at least
    /// `f64::MIN_POSITIVE`. The reference's alone, so the engine's drawing can be written
    /// while the engine still runs; the two runs' tensions agree to the validated
    /// tolerance (docs/validation.md).
    pub fn max_tension(&self, log_hz: f64) -> f64 {
        let reference = self.reference;
        let mut max = f64::MIN_POSITIVE;
        for k in logged_indices(reference.samples.len(), reference.sample_dt, log_hz) {
            for strand in self.view.pose(&self.reference.samples[k]).strands {
                if strand.tension.is_finite() {
                    max = max.max(strand.tension);
                }
            }
        }
        max
    }
}

/// Names of every plotted series of a sample: `state/<column>` for the sample's CSV
/// columns after `t`, then the view's own (energy, tensions).
pub fn series_names<S: Sample>(view: &dyn View<S>) -> Vec<String> {
    S::COLUMNS[1..]
        .iter()
        .map(|c| format!("state/{c}"))
        .chain(view.series_names())
        .collect()
}

/// Values of [`series_names`] for one sample.
pub fn series_values<S: Sample>(view: &dyn View<S>, sample: &S) -> Vec<f64> {
    let mut values = sample.row();
    values.remove(0);
    values.extend(view.series(sample));
    values
}

/// A plotted line of the default layouts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PlotLine {
    /// Series `name` (of [`series_names`]) of `solver`'s run.
    Series {
        /// Whose run.
        solver: Solver,
        /// The series' `/`-separated name (`state/theta`, `energy`).
        name: String,
    },
    /// |engine − ODE| of the body position.
    PositionError,
}

/// One plot of the default layouts (the .rrd's blueprint, the Foxglove layout).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Plot {
    /// Title; it names the solver and the group, so it differs from every entity name.
    pub title: String,
    /// Its lines.
    pub lines: Vec<PlotLine>,
}

/// The plots beside the 3D scene, made from the series alone so every motion gets its
/// own: the drawn solver's `state/…` series, the ungrouped series (energy, Jacobi
/// integral) of every solver together, each further group (`tension/…`) of the drawn
/// solver, and the engine − ODE position error when both ran.
pub fn plots<S: Sample>(run: &RecordedRun<S>) -> Vec<Plot> {
    let primary = run.primary().solver;
    let names = series_names(run.view);
    let mut groups: Vec<(&str, Vec<&String>)> = Vec::new();
    let mut leaves: Vec<&String> = Vec::new();
    for name in &names {
        match name.split_once('/') {
            Some((group, _)) => match groups.iter_mut().find(|(g, _)| *g == group) {
                Some((_, members)) => members.push(name),
                None => groups.push((group, vec![name])),
            },
            None => leaves.push(name),
        }
    }
    let unit = run.view.fixed().tension_unit;
    let mut plots: Vec<Plot> = groups
        .iter()
        .map(|(group, members)| Plot {
            title: if *group == "tension" {
                format!("{primary} tension ({unit})")
            } else {
                format!("{primary} {group}")
            },
            lines: members
                .iter()
                .map(|&m| PlotLine::Series {
                    solver: primary,
                    name: m.clone(),
                })
                .collect(),
        })
        .collect();
    if !leaves.is_empty() {
        let solvers: Vec<Solver> = run.trajectories().iter().map(|t| t.solver).collect();
        let listed: Vec<&str> = solvers.iter().map(|s| s.name()).collect();
        let leaf_names: Vec<&str> = leaves.iter().map(|l| l.as_str()).collect();
        plots.insert(
            1.min(plots.len()),
            Plot {
                title: format!("{} ({})", leaf_names.join(", "), listed.join(", ")),
                lines: solvers
                    .iter()
                    .flat_map(|&solver| {
                        leaves.iter().map(move |&l| PlotLine::Series {
                            solver,
                            name: l.clone(),
                        })
                    })
                    .collect(),
            },
        );
    }
    if run.engine.is_some() {
        plots.push(Plot {
            title: "engine vs ODE position error (m)".into(),
            lines: vec![PlotLine::PositionError],
        });
    }
    plots
}

/// Colour of a strand, RGBA: slack strands light grey and translucent; taut ones from
/// yellow (barely taut) to red (at `max_tension`).
pub fn tension_color(tension: f64, max_tension: f64) -> [u8; 4] {
    if tension <= 0.0 || !tension.is_finite() {
        return SLACK_COLOR;
    }
    let f = (tension / max_tension).clamp(0.0, 1.0);
    [
        255,
        (230.0 * (1.0 - f)).round() as u8,
        (40.0 * (1.0 - f)).round() as u8,
        255,
    ]
}

/// Colour of a slack strand.
pub const SLACK_COLOR: [u8; 4] = [160, 160, 160, 110];
/// Colour of the body drawn solid.
pub const BODY_COLOR: [u8; 4] = [40, 90, 200, 255];
/// Colour of the ODE's body drawn as a ghost beside the engine's.
pub const GHOST_COLOR: [u8; 4] = [200, 200, 220, 90];
/// Colour of the legs.
pub const LEG_COLOR: [u8; 4] = [60, 40, 20, 255];
/// Colour of the body's trail.
pub const TRAIL_COLOR: [u8; 4] = [80, 160, 255, 160];
/// Colour of the pivot and its circle.
pub const PIVOT_COLOR: [u8; 4] = [40, 170, 90, 255];

/// Simulated seconds of the body's path drawn behind it.
pub const TRAIL_SECONDS: f64 = 1.0;
/// Most points in a drawn trail.
pub const TRAIL_POINTS: usize = 50;

/// The trail behind logged sample `i` of `indices`: the body's positions over the last
/// [`TRAIL_SECONDS`], at most [`TRAIL_POINTS`] of them, oldest first.
pub fn trail<S: Sample>(trajectory: &Trajectory<S>, indices: &[usize], i: usize) -> Vec<[f64; 3]> {
    let mut points = Vec::new();
    trail_into(trajectory, indices, i, &mut points);
    points
}

/// [`trail`] into `points` (cleared first), so a writer can reuse one buffer for every
/// sample.
pub fn trail_into<S: Sample>(
    trajectory: &Trajectory<S>,
    indices: &[usize],
    i: usize,
    points: &mut Vec<[f64; 3]>,
) {
    let k = indices[i];
    let t = trajectory.samples[k].time();
    // Sample times rise with the index, so the samples older than the trail form a prefix:
    // a binary search finds its end (a backward scan cost ~200 steps per logged sample).
    let first =
        indices[..=i].partition_point(|&j| t - trajectory.samples[j].time() > TRAIL_SECONDS);
    let span = &indices[first..=i];
    let step = span.len().div_ceil(TRAIL_POINTS).max(1);
    points.clear();
    points.extend(
        span.iter()
            .rev()
            .step_by(step)
            .map(|&j| trajectory.samples[j].position()),
    );
    points.reverse();
}

/// Where and how a run is recorded (the CLI's `--rrd`, `--mcap`, `--spawn`, `--connect`,
/// `--log-hz`).
#[derive(Debug, Clone, PartialEq)]
pub struct RecordOptions {
    /// The .rrd file, or `None` for none.
    pub rrd: Option<PathBuf>,
    /// The .mcap file, or `None` for none.
    pub mcap: Option<PathBuf>,
    /// Stream to a Rerun viewer as well.
    pub live: rerun::Live,
    /// Samples logged per simulated second.
    pub log_hz: f64,
}

/// Why a recording could not be written.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// Creating, writing or renaming the file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What failed.
        source: io::Error,
    },
    /// The Rerun SDK refused (bad URL, viewer not found, sink failure).
    #[error("rerun: {0}")]
    Rerun(String),
    /// The MCAP writer failed.
    #[error("{path}: mcap: {message}")]
    Mcap {
        /// The file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
}

/// Write every recording `options` asks for, of a finished run.
pub fn record<S: Sample>(run: &RecordedRun<S>, options: &RecordOptions) -> Result<(), RecordError> {
    let engine = run.engine.map(SampleFeed::complete);
    record_following(
        &FollowedRun::new(run.view, run.ode, engine.as_ref()),
        options,
    )
}

/// Write every recording `options` asks for, following the engine's feed while the
/// engine runs ([`crate::motion::run_following`]).
pub fn record_following<S: Sample>(
    run: &FollowedRun<S>,
    options: &RecordOptions,
) -> Result<(), RecordError> {
    // The two files are independent: write them at once, each on a thread of its own at a
    // lower priority, so that while the engine runs they take the core it leaves free and
    // not its own (measured: at equal priority the recorders slowed the engine of the
    // default whirl command from 160 to 230 ms).
    let (mcap_result, rerun_result) = std::thread::scope(|scope| {
        let mcap = scope.spawn(|| {
            yield_to_the_solvers();
            match &options.mcap {
                Some(path) => mcap::write_following(path, run, options.log_hz),
                None => Ok(()),
            }
        });
        let rerun = scope.spawn(|| {
            yield_to_the_solvers();
            if options.rrd.is_some() || options.live != rerun::Live::None {
                rerun::write_following(options.rrd.as_deref(), &options.live, run, options.log_hz)
            } else {
                Ok(())
            }
        });
        (mcap.join(), rerun.join())
    });
    let resume = |panic| std::panic::resume_unwind(panic);
    mcap_result.unwrap_or_else(resume)?;
    rerun_result.unwrap_or_else(resume)?;
    Ok(())
}

/// How much nicer a recorder thread is than the solvers (`nice` steps; 19 at most).
#[cfg(target_os = "linux")]
const RECORDER_NICENESS: libc::c_int = 10;

/// Lower the calling thread's scheduling priority by [`RECORDER_NICENESS`]. Linux keeps a
/// nice value per thread (`setpriority(PRIO_PROCESS, 0, …)` sets the caller's), and the
/// threads it starts — the Rerun SDK's batcher and sink — inherit it. Lowering needs no
/// privilege; a failure only leaves the priority as it was. Elsewhere: nothing.
fn yield_to_the_solvers() {
    #[cfg(target_os = "linux")]
    // SAFETY: getpriority/setpriority take and return plain integers and touch no memory.
    unsafe {
        let current = libc::getpriority(libc::PRIO_PROCESS, 0);
        let nicer = (current + RECORDER_NICENESS).min(19);
        libc::setpriority(libc::PRIO_PROCESS, 0, nicer);
    }
}

impl RecordOptions {
    /// Whether anything is to be recorded (a file or a live viewer).
    pub fn records(&self) -> bool {
        self.rrd.is_some() || self.mcap.is_some() || self.live != rerun::Live::None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::{RunEnd, VibrateSample};

    #[test]
    fn a_growing_schedule_ends_with_the_logged_indices_of_the_whole() {
        // Every way of cutting 0..len into arrivals gives the whole run's indices, and
        // before the end no index is announced that the whole run would not log.
        for len in [0, 1, 4, 5, 6, 11, 12, 101] {
            let whole = logged_indices(len, 1e-3, 200.0);
            for step in [1, 2, 3, 5, 64] {
                let mut schedule = LogSchedule::new(1e-3, 200.0);
                let mut have = 0;
                while have < len {
                    have = (have + step).min(len);
                    schedule.update(have, false);
                    assert!(
                        whole.starts_with(&schedule.indices),
                        "len {len} step {step}"
                    );
                }
                schedule.update(len, true);
                assert!(schedule.complete);
                assert_eq!(schedule.indices, whole, "len {len} step {step}");
            }
        }
    }

    #[test]
    fn logged_indices_thin_to_the_rate_and_keep_the_last_sample() {
        // 1 kHz samples logged at 200 Hz: every 5th, plus the last.
        assert_eq!(logged_indices(12, 1e-3, 200.0), [0, 5, 10, 11]);
        assert_eq!(logged_indices(11, 1e-3, 200.0), [0, 5, 10]);
        // A rate above the sample rate logs every sample.
        assert_eq!(logged_indices(3, 1e-3, 1e6), [0, 1, 2]);
        assert!(logged_indices(0, 1e-3, 200.0).is_empty());
    }

    #[test]
    fn slack_strands_are_grey_and_taut_ones_redden_with_tension() {
        assert_eq!(tension_color(0.0, 1.0), SLACK_COLOR);
        let (low, high) = (tension_color(0.1, 1.0), tension_color(1.0, 1.0));
        assert!(low[1] > high[1], "less green at higher tension");
        assert_eq!(high, [255, 0, 0, 255]);
    }

    #[test]
    fn trail_covers_the_last_second_oldest_first() {
        let samples: Vec<VibrateSample> = (0..3001)
            .map(|k| VibrateSample {
                t: k as f64 * 1e-3,
                x: k as f64,
                y: 0.0,
                vx: 0.0,
                vy: 0.0,
                taut: 0.0,
            })
            .collect();
        let trajectory = Trajectory {
            solver: Solver::Ode,
            sample_dt: 1e-3,
            samples,
            end: RunEnd::Completed,
        };
        let indices = logged_indices(3001, 1e-3, 200.0);
        let last = indices.len() - 1;
        let path = trail(&trajectory, &indices, last);
        assert!(path.len() <= TRAIL_POINTS);
        assert_eq!(path.last().unwrap()[0], 3000.0, "ends at the body");
        assert!(path[0][0] >= 2000.0, "starts within the last second");
        assert!(path.windows(2).all(|w| w[0][0] < w[1][0]));
    }
}
