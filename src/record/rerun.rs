//! A run as a Rerun recording (.rrd, and/or streamed to a live viewer).
//!
//! Entities (docs/recordings.md has the full table):
//! - `world` — the 3D scene, z up: `world/web/anchors`, `world/pivot_circle`, `world/hoop`
//!   (static), and per solver `world/<solver>/{body,legs,strands,trail,pivot}`;
//! - `plots/<solver>/state/<column>`, `plots/<solver>/{energy|jacobi}`,
//!   `plots/<solver>/tension` (one instance per strand), `plots/error/position` — time
//!   series;
//! - `parameters` — the scene as a markdown table; `run/end` — how the run ended.
//!
//! Timelines: `sim_time` (the sample's simulated time, s) and `step` (the sample index).
//! The wall-clock `log_time`/`log_tick` timelines are switched off so a recording's times
//! are the simulation's alone.

use super::atomic::AtomicFile;
use super::error::RecordError;
use super::layout::{Corner, PlotLine, camera, plots, series, series_values};
use super::live::{LiveHandle, LiveSink, Pace};
use super::run::{FollowedRun, RecordedRun};
use super::style::{
    BODY_COLOR, GHOST_COLOR, LEG_COLOR, PIVOT_COLOR, TRAIL_COLOR, tension_color, trail,
};
use super::track::{ErrorTrack, Track};
use super::view::ParameterValue;
use super::view::View;
use crate::feed::SampleFeed;
use crate::trajectory::{RunEnd, Sample, Solver, Trajectory};
use ::rerun::blueprint::components::{Corner2D, Eye3DKind, PanelState};
use ::rerun::blueprint::{
    Blueprint, BlueprintActivation, BlueprintPanel, ContainerLike, Horizontal, SelectionPanel,
    Spatial3DView, TimePanel, TimeSeriesView, Vertical,
};
use ::rerun::external::re_build_info::CrateVersion;
use ::rerun::external::re_log_encoding::{EncodeError, Encoder, EncodingOptions};
use ::rerun::external::re_log_types::LogMsg;
use ::rerun::external::re_sdk_types::blueprint::archetypes::{EyeControls3D, PlotLegend};
use ::rerun::sink::{LogSink, SinkFlushError};
use ::rerun::{
    AnyValues, LineStrips3D, Points3D, RecordingStream, RecordingStreamBuilder, Scalars,
    SeriesLines, TextDocument, TextLog, TimeColumn, ViewCoordinates,
};
use std::f64::consts::TAU;
use std::ops::Range;
use std::path::Path;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

/// The start of the Rerun application id of every webdyn recording ([`application_id`]).
pub const APPLICATION_ID: &str = "webdyn";

mod blueprint;
use blueprint::blueprint_messages;
pub use blueprint::{SCENE_VIEW_TITLE, application_id};

/// Streaming to a live viewer besides (or instead of) the file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Live {
    /// No live viewer.
    None,
    /// Spawn a `rerun` viewer (from PATH) and stream to it (`--spawn`).
    Spawn,
    /// Stream to a running viewer at this URL (`--connect [URL]`), e.g.
    /// `rerun+http://127.0.0.1:9876/proxy`.
    Connect(String),
}

/// The URL `--connect` uses without a value, as in Rerun's own examples.
pub fn default_connect_url() -> String {
    format!(
        "rerun+http://127.0.0.1:{}/proxy",
        ::rerun::DEFAULT_SERVER_PORT
    )
}

fn rerun_error(e: impl std::fmt::Display) -> RecordError {
    RecordError::Rerun(e.to_string())
}

/// The .rrd file being written: an encoder of Rerun's own format into an [`AtomicFile`]
/// that this module owns, shared between the recording stream's sink (which appends each
/// message on the SDK's thread) and [`write`] (which finishes and commits it).
///
/// Rerun's `FileSink` writes on a thread of its own and only logs a write error: on a full
/// disk its thread ended while `flush_blocking` waited forever for its answer (issue 13,
/// item 2). Here the first error is kept, later messages are dropped, and [`write`]
/// returns it as the `io::Error` it was ("No space left on device").
struct RrdFile {
    encoder: Option<Encoder<AtomicFile>>,
    error: Option<EncodeError>,
}

type SharedRrdFile = Arc<Mutex<RrdFile>>;

/// Lock `file`, also after a panic on another thread (the state stays consistent: an
/// encoder, or the error that ended it).
fn lock(file: &SharedRrdFile) -> MutexGuard<'_, RrdFile> {
    file.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

impl RrdFile {
    /// Start the .rrd at `target` (under its temporary name; see [`AtomicFile`]) with the
    /// stream header and options Rerun's `FileSink` uses.
    fn create(target: &Path) -> Result<SharedRrdFile, RecordError> {
        let io_error = |source| RecordError::Io {
            path: target.to_path_buf(),
            source,
        };
        let file = AtomicFile::create(target).map_err(io_error)?;
        let encoder = Encoder::new_eager(
            CrateVersion::LOCAL,
            EncodingOptions::PROTOBUF_COMPRESSED,
            file,
        )
        .map_err(|e| encode_error(target, e))?;
        Ok(Arc::new(Mutex::new(Self {
            encoder: Some(encoder),
            error: None,
        })))
    }

    fn append(&mut self, message: &LogMsg) {
        let Some(encoder) = self.encoder.as_mut() else {
            return;
        };
        if let Err(e) = encoder.append(message) {
            self.error = Some(e);
            // Unwrapped, the encoder writes no footer on drop; the file is removed with the
            // AtomicFile.
            if let Some(encoder) = self.encoder.take() {
                drop(encoder.into_inner());
            }
        }
    }

    /// The first write error of the run, if any (the temporary file is then already
    /// removed).
    fn take_error(&mut self, target: &Path) -> Result<(), RecordError> {
        self.error
            .take()
            .map_or(Ok(()), |e| Err(encode_error(target, e)))
    }

    /// Write the footer and rename the file into place.
    fn finish(&mut self, target: &Path) -> Result<(), RecordError> {
        let Some(mut encoder) = self.encoder.take() else {
            return Err(RecordError::Rerun(format!(
                "{}: the recording was already finished",
                target.display()
            )));
        };
        encoder
            .finish()
            .and_then(|()| encoder.into_inner())
            .map_err(|e| encode_error(target, e))?
            .commit()
            .map_err(|source| RecordError::Io {
                path: target.to_path_buf(),
                source,
            })
    }
}

/// An encoder's error as the project's: a write error keeps its `io::Error` (with the OS's
/// text, e.g. "No space left on device (os error 28)").
fn encode_error(target: &Path, e: EncodeError) -> RecordError {
    match e {
        EncodeError::Write(source) => RecordError::Io {
            path: target.to_path_buf(),
            source,
        },
        other => RecordError::Rerun(format!("{}: {other}", target.display())),
    }
}

/// The recording stream's sink for [`RrdFile`]. It encodes on the SDK's thread that calls
/// it, so nothing waits on a thread that may have ended.
struct RrdFileSink(SharedRrdFile);

impl LogSink for RrdFileSink {
    fn send(&self, message: LogMsg) {
        lock(&self.0).append(&message);
    }

    fn send_all(&self, messages: Vec<LogMsg>) {
        let mut file = lock(&self.0);
        for message in &messages {
            file.append(message);
        }
    }

    fn flush_blocking(&self, _timeout: Duration) -> Result<(), SinkFlushError> {
        // Nothing is queued: each message is encoded when it is sent, and the file is
        // flushed and synced on commit. A write error is returned by `write` (from
        // `RrdFile::take_error`) with its io::Error.
        Ok(())
    }
}

/// Record `run` to the .rrd at `path` (if any) and to the live viewer `live` asks for.
/// The file is written under a temporary name and renamed once the stream has ended and
/// its footer is written, so a reader never sees a half-written .rrd; a write error (a
/// full disk) ends the file at once and is returned after the run's messages are sent.
pub fn write<S: Sample>(
    path: Option<&Path>,
    live: &Live,
    run: &RecordedRun<S>,
    log_hz: f64,
) -> Result<(), RecordError> {
    let engine = run.engine.map(SampleFeed::complete);
    write_following(
        path,
        live,
        &FollowedRun::new(run.view, run.ode, engine.as_ref()),
        log_hz,
        false,
    )
}

/// [`write`], following the engine's samples as they come: the reference's drawing and
/// series are sent at once, the engine's drawing, series and error in blocks of
/// [`SCENE_ROWS_PER_CHUNK`] logged samples as the run makes them, so a live viewer's plots
/// fill with the 3D view; its end when it is over. With `realtime`, the blocks are paced at
/// simulated time ([`Pace`]).
///
/// A live viewer that cannot be reached, or goes away, never stalls the file: it is
/// reported as [`RecordError::Live`] once the file is written, within the bounds of
/// [`super::live`].
pub fn write_following<S: Sample>(
    path: Option<&Path>,
    live: &Live,
    run: &FollowedRun<S>,
    log_hz: f64,
    realtime: bool,
) -> Result<(), RecordError> {
    let file = match path {
        Some(p) => Some((p, RrdFile::create(p)?)),
        None => None,
    };
    let mut sinks: Vec<Box<dyn LogSink>> = Vec::new();
    if let Some((_, file)) = &file {
        sinks.push(Box::new(RrdFileSink(Arc::clone(file))));
    }
    // A viewer that cannot be spawned must not cost the file: record without it and
    // report it at the end.
    let live_url = match live {
        Live::None => Ok(None),
        Live::Spawn => ::rerun::spawn(&::rerun::SpawnOptions::default())
            .map(|info| Some(format!("rerun+http://127.0.0.1:{}/proxy", info.port)))
            .map_err(|e| format!("could not spawn a Rerun viewer: {e}")),
        Live::Connect(url) => Ok(Some(url.clone())),
    };
    let live_sink = live_url.and_then(|url| url.map(|url| live_sink(&url)).transpose());
    let (live_handle, live_error) = match live_sink {
        Ok(Some((sink, handle))) => {
            sinks.push(Box::new(sink));
            (Some(handle), None)
        }
        Ok(None) => (None, None),
        Err(e) => (None, Some(e)),
    };
    if sinks.is_empty() {
        return live_error.map_or(Ok(()), |e| Err(RecordError::Live(e)));
    }
    // The default blueprint goes to every sink before the recording starts, as the
    // Python SDK's `rr.save(path, default_blueprint=…)` does. Sent after the recording's
    // store info (what `RecordingStreamBuilder::with_default_blueprint` does), it reaches
    // a viewer that has already made a heuristic layout for the recording, and the viewer
    // keeps that (seen in the 0.36.3 web viewer: tests/python/test_viewer.py).
    let layout = run.layout();
    let application_id = application_id(&layout);
    let blueprint = blueprint_messages(&layout, &application_id)?;
    for sink in &sinks {
        sink.send_all(blueprint.clone());
    }
    let rec = RecordingStreamBuilder::new(rerun_application_id(&application_id)?)
        // The id stays random (Rerun's default): two runs of one scene opened together
        // must stay two recordings. An explicit id would also suppress the name.
        .recording_name(layout.stem())
        // Explicit: the RERUN=off environment variable must not silently empty a file
        // the user asked for.
        .enabled(true)
        .set_sinks(sinks)
        .map_err(rerun_error)?;
    rec.set_log_time_enabled(false);
    rec.set_log_tick_enabled(false);
    let pace = Pace::new(realtime, live_handle.as_ref());
    let logged = log_run(&rec, run, log_hz, pace).map_err(rerun_error);
    // The file's sink and the live one never block: this returns at once.
    let flushed = rec.flush_blocking().map_err(rerun_error);
    // Dropping the only handle joins the stream's threads: every message has reached the
    // file's sink before its footer is written.
    drop(rec);
    if let Some((target, file)) = file {
        let mut file = lock(&file);
        // The write error first: after one, logging and flushing fail for the same reason.
        file.take_error(target)?;
        // A recording that could not be logged whole is not committed (dropped, its
        // temporary file is removed).
        logged?;
        file.finish(target)?;
    } else {
        logged?;
    }
    flushed?;
    // The files are complete; only now wait (bounded) for the viewer to have the run.
    let delivered = match (live_error, live_handle) {
        (Some(e), _) => Err(e),
        (None, Some(handle)) => handle.finish(),
        (None, None) => Ok(()),
    };
    delivered.map_err(RecordError::Live)
}

fn rerun_application_id(
    id: &str,
) -> Result<::rerun::external::re_log_types::ApplicationId, RecordError> {
    ::rerun::external::re_log_types::ApplicationId::try_new(id).map_err(rerun_error)
}

/// The live sink for the viewer at `url`, connecting on a thread of its own.
fn live_sink(url: &str) -> Result<(LiveSink, LiveHandle), String> {
    let uri: ::rerun::external::re_uri::ProxyUri = url
        .parse()
        .map_err(|e| format!("{url}: not a Rerun proxy URL: {e}"))?;
    LiveSink::connect(uri, url).map_err(|e| format!("{url}: {e}"))
}

fn f32x3(p: [f64; 3]) -> [f32; 3] {
    [p[0] as f32, p[1] as f32, p[2] as f32]
}

fn circle_points(centre: [f64; 3], radius: f64) -> Vec<[f32; 3]> {
    (0..=96)
        .map(|i| {
            let a = TAU * i as f64 / 96.0;
            f32x3([
                centre[0] + radius * a.cos(),
                centre[1] + radius * a.sin(),
                centre[2],
            ])
        })
        .collect()
}

fn log_run<S: Sample>(
    rec: &RecordingStream,
    run: &FollowedRun<S>,
    log_hz: f64,
    pace: Pace,
) -> Result<(), ::rerun::RecordingStreamError> {
    let view = run.view;
    let fixed = view.fixed();
    rec.log_static("world", &ViewCoordinates::RIGHT_HAND_Z_UP())?;
    if !fixed.anchors.is_empty() {
        rec.log_static(
            "world/web/anchors",
            &Points3D::new(fixed.anchors.iter().map(|a| f32x3(*a)))
                .with_radii([(0.4 * fixed.body_radius) as f32])
                .with_colors([[90, 90, 90, 255]]),
        )?;
    }
    for circle in &fixed.circles {
        rec.log_static(
            format!("world/{}", circle.name),
            &LineStrips3D::new([circle_points(circle.centre, circle.radius)])
                .with_radii([(0.1 * fixed.body_radius) as f32])
                .with_colors([PIVOT_COLOR]),
        )?;
    }
    log_parameters(rec, view)?;

    let max_tension = run.max_tension(log_hz);
    let mut tracks = vec![TrackRows::new(
        Track::whole(run.reference, log_hz),
        run,
        max_tension,
        log_hz,
    )];
    tracks.extend(
        run.engine
            .map(|feed| TrackRows::new(Track::following(feed, log_hz), run, max_tension, log_hz)),
    );
    let t0 = run.reference.samples.first().map_or(0.0, |s| s.time());
    // Unpaced, the reference is sent whole on the first pass and the engine block by
    // block as it runs; paced, both advance together with the clock.
    loop {
        let limit = pace.limit(t0);
        for rows in tracks.iter_mut() {
            rows.log(rec, view, run.reference, limit, pace.paced())?;
        }
        if tracks.iter().all(TrackRows::done) {
            return Ok(());
        }
        pace.wait();
    }
}

/// One solver's track as it is sent: its drawing, its series and (for the engine beside
/// the ODE) the position error, each block by block as its samples become known, then how
/// it ended.
struct TrackRows<'a, S: Sample> {
    track: Track<'a, S>,
    scene: SceneRows,
    series: SeriesRows,
    /// The engine − ODE error, for the engine beside the ODE.
    error: Option<(ErrorTrack, usize)>,
    ended: bool,
}

impl<'a, S: Sample> TrackRows<'a, S> {
    fn new(track: Track<'a, S>, run: &FollowedRun<S>, max_tension: f64, log_hz: f64) -> Self {
        let solver = track.trajectory().solver;
        let following = !track.complete();
        let error = (solver == Solver::Engine && run.engine.is_some())
            .then(|| (ErrorTrack::new(track.trajectory().sample_dt, log_hz), 0));
        Self {
            scene: SceneRows::new(run.is_ghost(solver), max_tension),
            series: SeriesRows::new(following),
            error,
            ended: false,
            track,
        }
    }

    fn done(&self) -> bool {
        self.ended
    }

    /// Send what is known of the track up to simulated time `limit`, s: whole blocks, or
    /// everything there is when `flush` (paced) or the track is complete. Waits for the
    /// engine's next samples only when it has none left before `limit`.
    fn log(
        &mut self,
        rec: &RecordingStream,
        view: &dyn View<S>,
        reference: &Trajectory<S>,
        limit: f64,
        flush: bool,
    ) -> Result<(), ::rerun::RecordingStreamError> {
        if self.ended {
            return Ok(());
        }
        let behind = self
            .track
            .trajectory()
            .samples
            .last()
            .is_none_or(|s| s.time() < limit);
        if behind {
            self.track.advance();
        }
        let trajectory = self.track.trajectory();
        let indices = self.track.indices();
        let ready = indices.partition_point(|&k| trajectory.samples[k].time() <= limit);
        let all = self.track.complete() && ready == indices.len();
        self.scene
            .log(rec, view, &self.track, ready, flush || all)?;
        self.series
            .log(rec, view, &self.track, ready, flush || all)?;
        if let Some((error, sent)) = &mut self.error {
            error.update(reference, &self.track);
            let ready = error
                .schedule
                .indices
                .partition_point(|&i| error.value(i).1 <= limit);
            let all = error.schedule.complete && ready == error.schedule.indices.len();
            log_error(rec, error, sent, ready, flush || all, self.series.block)?;
        }
        if all {
            log_end(rec, self.track.trajectory())?;
            self.ended = true;
        }
        Ok(())
    }
}

/// The next block of rows to send, of `sent..ready`: `block` rows, or the rest when
/// `flush`; `None` when there is nothing to send yet.
fn next_block(sent: usize, ready: usize, block: usize, flush: bool) -> Option<Range<usize>> {
    (ready > sent && (ready - sent >= block || flush)).then(|| sent..(sent + block).min(ready))
}

/// |engine − ODE| of the body position as one series, at the logged entries of
/// [`ErrorTrack`]: the entries `sent..ready` in blocks of `block`.
fn log_error(
    rec: &RecordingStream,
    error: &ErrorTrack,
    sent: &mut usize,
    ready: usize,
    flush: bool,
    block: usize,
) -> Result<(), ::rerun::RecordingStreamError> {
    while let Some(rows) = next_block(*sent, ready, block, flush) {
        if *sent == 0 {
            rec.log_static(
                "plots/error/position",
                &SeriesLines::new().with_names(["|engine − ODE| (m)"]),
            )?;
        }
        let entries: Vec<(usize, f64, f64)> = error.schedule.indices[rows.clone()]
            .iter()
            .map(|&i| error.value(i))
            .collect();
        rec.send_columns(
            "plots/error/position",
            [
                TimeColumn::new_sequence("step", entries.iter().map(|e| e.0 as i64)),
                TimeColumn::new_duration_secs("sim_time", entries.iter().map(|e| e.1)),
            ],
            Scalars::new(entries.iter().map(|e| e.2)).columns_of_unit_batches()?,
        )?;
        *sent = rows.end;
    }
    Ok(())
}

fn log_parameters<S: Sample>(
    rec: &RecordingStream,
    view: &dyn View<S>,
) -> Result<(), ::rerun::RecordingStreamError> {
    let parameters = view.parameters();
    let mut markdown = format!(
        "# {} {}\n\n| parameter | value | unit |\n| --- | --- | --- |\n",
        view.command(),
        view.case()
    );
    let mut properties = AnyValues::default()
        .with_component::<::rerun::components::Text>("command", [view.command()])
        .with_component::<::rerun::components::Text>("case", [view.case()]);
    for p in &parameters {
        let Ok(field) = ::rerun::ComponentIdentifier::try_new(&p.key) else {
            continue;
        };
        match &p.value {
            ParameterValue::Number(v) => {
                markdown.push_str(&format!("| {} | {v} | {} |\n", p.key, p.unit));
                properties = properties.with_component::<::rerun::components::Scalar>(field, [*v]);
            }
            ParameterValue::Text(v) => {
                markdown.push_str(&format!("| {} | {v} | |\n", p.key));
                properties =
                    properties.with_component::<::rerun::components::Text>(field, [v.as_str()]);
            }
        }
    }
    markdown.push_str(&format!(
        "\nStrand tensions are in {}; the world frame is in metres, z up.\n",
        view.fixed().tension_unit
    ));
    rec.send_property("scene", &properties)?;
    rec.log_static("parameters", &TextDocument::from_markdown(markdown))
}

fn time_columns<S: Sample>(trajectory: &Trajectory<S>, indices: &[usize]) -> [TimeColumn; 2] {
    [
        TimeColumn::new_sequence("step", indices.iter().map(|&k| k as i64)),
        TimeColumn::new_duration_secs(
            "sim_time",
            indices.iter().map(|&k| trajectory.samples[k].time()),
        ),
    ]
}

/// The entity a plotted series is logged to, below `plots/<solver>/`: the strand tensions
/// (`tension/<strand>`) share one entity `tension`, one instance per strand, so the file
/// has a fixed number of entities whatever the strand count. One entity per strand made
/// memory grow with the square of the strands (rerun's .rrd footer keeps a column per
/// entity and component for every chunk: 264 MB for 1000 strands and 51 samples).
pub fn series_entity(name: &str) -> &str {
    if name.starts_with("tension/") {
        "tension"
    } else {
        name
    }
}

/// A solver's plotted series as they are sent: every series as one column each, far
/// cheaper than a row per sample. Series sharing an entity ([`series_entity`]) are its
/// instances, in the view's order, each named. A finished track goes in blocks of
/// [`SERIES_ROWS_PER_CHUNK`]; one that follows a running engine in blocks of
/// [`SCENE_ROWS_PER_CHUNK`], with its drawing, so that a live viewer's plots grow with the
/// 3D view (they were sent only once the track was complete: empty plots until the end).
struct SeriesRows {
    /// Rows per block.
    block: usize,
    /// Logged samples already sent.
    sent: usize,
}

impl SeriesRows {
    fn new(following: bool) -> Self {
        Self {
            block: if following {
                SCENE_ROWS_PER_CHUNK
            } else {
                SERIES_ROWS_PER_CHUNK
            },
            sent: 0,
        }
    }

    /// Send the whole blocks of the first `ready` logged samples of `track` (all of them
    /// when `flush`).
    fn log<S: Sample>(
        &mut self,
        rec: &RecordingStream,
        view: &dyn View<S>,
        track: &Track<S>,
        ready: usize,
        flush: bool,
    ) -> Result<(), ::rerun::RecordingStreamError> {
        let trajectory = track.trajectory();
        let solver = trajectory.solver.name();
        let described = series(view);
        let names: Vec<&String> = described.iter().map(|s| &s.name).collect();
        // Entities in the order of their first series, with the columns each holds.
        let mut entities: Vec<(&str, Vec<usize>)> = Vec::new();
        for (c, name) in names.iter().enumerate() {
            let entity = series_entity(name);
            match entities.iter_mut().find(|(e, _)| *e == entity) {
                Some((_, columns)) => columns.push(c),
                None => entities.push((entity, vec![c])),
            }
        }
        while let Some(block) = next_block(self.sent, ready, self.block, flush) {
            let indices = &track.indices()[block.clone()];
            let rows: Vec<Vec<f64>> = indices
                .iter()
                .map(|&k| series_values(view, &trajectory.samples[k]))
                .collect();
            for (entity, columns) in &entities {
                let path = format!("plots/{solver}/{entity}");
                if self.sent == 0 {
                    // In words; the solver named where the plot has every solver's line.
                    let labels = columns.iter().map(|&c| match described[c].compared {
                        true => format!("{} ({solver})", described[c].label),
                        false => described[c].label.clone(),
                    });
                    rec.log_static(path.as_str(), &SeriesLines::new().with_names(labels))?;
                }
                let values = rows.iter().flat_map(|r| columns.iter().map(move |&c| r[c]));
                rec.send_columns(
                    path.as_str(),
                    time_columns(trajectory, indices),
                    Scalars::new(values).columns(std::iter::repeat_n(columns.len(), rows.len()))?,
                )?;
            }
            self.sent = block.end;
        }
        Ok(())
    }
}

/// Rows per `send_columns` call of the 3D drawing. Reading cost grows faster than
/// linearly with a scene chunk's rows: one chunk per entity for a long run made `rerun rrd
/// verify` take 8.5 min (77 000 rows); for the default whirl command, 128-row scene chunks
/// verify in 1.2 s, 256-row ones in 2.0 s, 512-row ones in 3.6 s. Writing costs the other
/// way: the .rrd of the default whirl command took 98 ms at 128 rows, 81 ms at 256 and
/// 60 ms at 512 (`benches/record.rs`, `whirl-command/record-rrd`). 256 halves the scene's
/// chunks for most of the gain of the command's recording (both files in parallel).
const SCENE_ROWS_PER_CHUNK: usize = 256;

/// Rows per `send_columns` call of a plotted series: a scalar row is ~44 bytes, so 4096
/// rows (the viewer's own compaction target, `ChunkStoreConfig::DEFAULT.chunk_max_rows`)
/// stay within its 384 KiB chunk limit. Verifying is as fast as with 128-row chunks (the
/// slow reading is the scene's) and the default whirl command's .rrd is 15 % smaller.
const SERIES_ROWS_PER_CHUNK: usize = 4096;

/// The 3D drawing, one row per logged sample, sent as columns: a row at a time through
/// `log` cost ~40 µs per sample (the batcher and per-row serialisation), columns a few.
/// Colours and radii that never change are static. Rows go in blocks of
/// [`SCENE_ROWS_PER_CHUNK`] as the track's logged samples become known, the last block
/// when the track is complete.
struct SceneRows {
    ghost: bool,
    max_tension: f64,
    /// Logged samples already sent.
    sent: usize,
    statics: StaticsLogged,
}

impl SceneRows {
    fn new(ghost: bool, max_tension: f64) -> Self {
        Self {
            ghost,
            max_tension,
            sent: 0,
            statics: StaticsLogged::default(),
        }
    }

    /// Send the whole blocks of the first `ready` logged samples of `track` (all of them
    /// when `flush`).
    fn log<S: Sample>(
        &mut self,
        rec: &RecordingStream,
        view: &dyn View<S>,
        track: &Track<S>,
        ready: usize,
        flush: bool,
    ) -> Result<(), ::rerun::RecordingStreamError> {
        while let Some(rows) = next_block(self.sent, ready, SCENE_ROWS_PER_CHUNK, flush) {
            self.sent = rows.end;
            log_scene_rows(
                rec,
                view,
                self.ghost,
                track.trajectory(),
                track.indices(),
                rows,
                self.max_tension,
                &mut self.statics,
            )?;
        }
        Ok(())
    }
}

/// Which entities of a solver's drawing have had their static radii and colours logged:
/// once each is enough (static data has no time), where re-logging them with every block
/// of rows cost a `log` call per entity and block.
#[derive(Default)]
struct StaticsLogged {
    body: bool,
    legs: bool,
    pivot: bool,
    trail: bool,
}

/// Rows `rows` of `indices` of the 3D drawing.
#[allow(clippy::too_many_arguments)]
fn log_scene_rows<S: Sample>(
    rec: &RecordingStream,
    view: &dyn View<S>,
    ghost: bool,
    trajectory: &Trajectory<S>,
    all: &[usize],
    rows: std::ops::Range<usize>,
    max_tension: f64,
    statics: &mut StaticsLogged,
) -> Result<(), ::rerun::RecordingStreamError> {
    let solver = trajectory.solver.name();
    let tint = |c: [u8; 4]| if ghost { GHOST_COLOR } else { c };
    let radius = view.fixed().body_radius as f32;
    let base = format!("world/{solver}");
    let first_row = rows.start;
    let indices = &all[rows];
    let mut body = Vec::with_capacity(indices.len());
    let (mut legs, mut leg_counts) = (Vec::new(), Vec::new());
    let (mut strands, mut strand_colors, mut strand_radii, mut strand_counts) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut pivots, mut pivot_rows) = (Vec::new(), Vec::new());
    let mut trails = Vec::with_capacity(indices.len());
    for (i, &k) in indices.iter().enumerate() {
        let i = first_row + i;
        let pose = view.pose(&trajectory.samples[k]);
        body.push(f32x3(pose.body));
        leg_counts.push(pose.legs.len());
        legs.extend(pose.legs.iter().map(|l| vec![f32x3(l[0]), f32x3(l[1])]));
        strand_counts.push(pose.strands.len());
        for strand in &pose.strands {
            strands.push(vec![f32x3(strand.anchor), f32x3(strand.end)]);
            strand_colors.push(tint(tension_color(strand.tension, max_tension)));
            // Slack strands thinner as well as grey.
            strand_radii.push(if strand.tension > 0.0 { 0.12 } else { 0.06 } * radius);
        }
        if let Some(pivot) = pose.pivot {
            pivots.push(f32x3(pivot));
            pivot_rows.push(k);
        }
        trails.push(
            trail(trajectory, all, i)
                .into_iter()
                .map(f32x3)
                .collect::<Vec<_>>(),
        );
    }

    let body_path = format!("{base}/body");
    if !std::mem::replace(&mut statics.body, true) {
        rec.log_static(
            body_path.as_str(),
            &Points3D::update_fields()
                .with_radii([radius])
                .with_colors([tint(BODY_COLOR)]),
        )?;
    }
    rec.send_columns(
        body_path.as_str(),
        time_columns(trajectory, indices),
        Points3D::update_fields()
            .with_positions(body)
            .columns_of_unit_batches()?,
    )?;
    if !legs.is_empty() {
        let path = format!("{base}/legs");
        if !std::mem::replace(&mut statics.legs, true) {
            rec.log_static(
                path.as_str(),
                &LineStrips3D::update_fields()
                    .with_radii([0.15 * radius])
                    .with_colors([tint(LEG_COLOR)]),
            )?;
        }
        rec.send_columns(
            path.as_str(),
            time_columns(trajectory, indices),
            LineStrips3D::update_fields()
                .with_strips(legs)
                .columns(leg_counts)?,
        )?;
    }
    if !strands.is_empty() {
        rec.send_columns(
            format!("{base}/strands"),
            time_columns(trajectory, indices),
            LineStrips3D::new(strands)
                .with_colors(strand_colors)
                .with_radii(strand_radii)
                .columns(strand_counts)?,
        )?;
    }
    if !pivots.is_empty() {
        let path = format!("{base}/pivot");
        if !std::mem::replace(&mut statics.pivot, true) {
            rec.log_static(
                path.as_str(),
                &Points3D::update_fields()
                    .with_radii([0.5 * radius])
                    .with_colors([PIVOT_COLOR]),
            )?;
        }
        rec.send_columns(
            path.as_str(),
            time_columns(trajectory, &pivot_rows),
            Points3D::update_fields()
                .with_positions(pivots)
                .columns_of_unit_batches()?,
        )?;
    }
    let path = format!("{base}/trail");
    if !std::mem::replace(&mut statics.trail, true) {
        rec.log_static(
            path.as_str(),
            &LineStrips3D::update_fields()
                .with_radii([0.1 * radius])
                .with_colors([tint(TRAIL_COLOR)]),
        )?;
    }
    rec.send_columns(
        path.as_str(),
        time_columns(trajectory, indices),
        LineStrips3D::update_fields()
            .with_strips(trails)
            .columns_of_unit_batches()?,
    )?;
    Ok(())
}

/// How the run ended, at its last sample.
fn log_end<S: Sample>(
    rec: &RecordingStream,
    trajectory: &Trajectory<S>,
) -> Result<(), ::rerun::RecordingStreamError> {
    let Some(last) = trajectory.samples.last() else {
        return Ok(());
    };
    rec.set_time_sequence("step", trajectory.samples.len() as i64 - 1);
    rec.set_duration_secs("sim_time", last.time());
    let (text, level) = match &trajectory.end {
        RunEnd::Completed => ("completed".to_string(), "INFO"),
        RunEnd::Halted { t, position } => (
            format!("halted at t = {t} s, x = {position} m (Filippov pseudo-equilibrium)"),
            "INFO",
        ),
        RunEnd::Failed { t, reason } => (format!("failed at t = {t} s: {reason}"), "ERROR"),
    };
    rec.log(
        format!("run/{}/end", trajectory.solver.name()),
        &TextLog::new(text).with_level(level),
    )
}
