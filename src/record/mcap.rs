//! A run as MCAP, for Foxglove and archives: the 3D scene and the body's transform as
//! Foxglove's own protobuf messages (the `foxglove` crate's typed messages and official
//! schemas), the state and error as JSON under JSON schemas that Foxglove's parser takes;
//! zstd-compressed chunks, message and chunk indexes, and a summary.
//!
//! Channels (docs/recordings.md has the full table):
//! - `/scene/fixed` (`foxglove.SceneUpdate`, once at t = 0): anchors, pivot circle, hoop;
//! - `/scene/<solver>` (`foxglove.SceneUpdate`): body, legs, strands coloured by tension,
//!   trail, pivot — one message per logged sample;
//! - `/tf` (`foxglove.FrameTransform`): `world` → `<solver>_body`;
//! - `/<solver>/state` (`webdyn.<command>.State`): the full sample and the plotted series;
//! - `/error` (`webdyn.PositionError`): |engine − ODE| when both ran.
//!
//! Log and publish times are the simulated times in nanoseconds and nothing reads the
//! clock or the machine (compression is single-threaded), so the same run always gives
//! the same bytes.
//!
//! The messages go through the `mcap` crate's writer (not the `foxglove` crate's sink,
//! which stamps wall-clock times and writes no metadata records), so the file keeps its
//! metadata and its bytes stay a function of the run.
//!
//! JSON schemas follow the rules of Foxglove's JSON-schema parser: every property has one
//! `type` (no `["number", "null"]`: a non-finite value is left out of its message rather
//! than written as null), objects have `properties`, arrays have `items`.
//!
//! This file is the writer: channels, the messages in time order, metadata. Beside it in
//! `mcap/`: `time.rs` (simulated times as log times and stamps), `entities.rs` (the 3D
//! scene's Foxglove messages), `wire.rs` (their protobuf bytes, written directly),
//! `json.rs` (the state and error messages and their JSON schemas) and
//! `foxglove_layout.rs` (the layout file, [`foxglove_layout`], written by
//! [`write_foxglove_layout`] for `--foxglove-layout`).

use super::atomic::AtomicFile;
use super::error::RecordError;
use super::layout::{series_names, series_values};
use super::run::{FollowedRun, RecordedRun};
use super::schedule::LogSchedule;
use super::style::trail_into;
use super::track::{ErrorTrack, Track};
use super::view::{Fixed, ParameterValue, View};
use crate::feed::SampleFeed;
use crate::trajectory::{RunEnd, Sample, Trajectory};
use ::mcap::records::{MessageHeader, Metadata};
use ::mcap::{Compression, WriteOptions, Writer};
use entities::{fixed_scene, solver_scene};
use foxglove::Encode;
use foxglove::messages::{FrameTransform, SceneUpdate};
use json::{Node, PositionError, StateMessage, StateSchema, layout, position_error_schema};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::path::Path;
use time::{nanos, stamp, wire_stamp};

mod entities;
mod foxglove_layout;
mod json;
mod time;
mod wire;

pub use foxglove_layout::{foxglove_layout, foxglove_layout_text, write_foxglove_layout};

/// The frame every scene entity is drawn in.
pub const WORLD_FRAME: &str = "world";

/// Write `run` to the MCAP file at `path` (atomically).
pub fn write<S: Sample>(path: &Path, run: &RecordedRun<S>, log_hz: f64) -> Result<(), RecordError> {
    let engine = run.engine.map(SampleFeed::complete);
    write_following(
        path,
        &FollowedRun::new(run.view, run.ode, engine.as_ref()),
        log_hz,
    )
}

/// Write `run` to the MCAP file at `path` (atomically), following the engine's samples as
/// they come: the bytes are those of the finished run's [`write`], however the engine's
/// samples arrive (messages are written in time order, each once its place is certain).
pub fn write_following<S: Sample>(
    path: &Path,
    run: &FollowedRun<S>,
    log_hz: f64,
) -> Result<(), RecordError> {
    let io_error = |source| RecordError::Io {
        path: path.to_path_buf(),
        source,
    };
    // A write error keeps its io::Error: the writer's own text ("I/O error from writing,
    // or reading a compression stream") drops the OS's ("No space left on device").
    let mcap_error = |e: ::mcap::McapError| match e {
        ::mcap::McapError::Io(source) => RecordError::Io {
            path: path.to_path_buf(),
            source,
        },
        e => RecordError::Mcap {
            path: path.to_path_buf(),
            message: e.to_string(),
        },
    };
    let mut file = AtomicFile::create(path).map_err(io_error)?;
    let options = WriteOptions::new()
        .compression(Some(Compression::Zstd))
        // Level 1, not zstd's default 3: measured on the default whirl command's
        // 17.6 MB of messages, level 3 took 26 ms, level 1 19 ms, for a file 2 %
        // larger (1 MiB chunks, the crate's default).
        .compression_level(ZSTD_LEVEL)
        // Single-threaded: identical bytes on every machine, and no extra threads on
        // a shared one.
        .compression_threads(0)
        .profile("");
    // A pipe (`--mcap -`) cannot seek: the writer then keeps each chunk in memory until
    // it is complete instead of seeking back to its header.
    let seekable = !file.is_direct() || file.writer().stream_position().is_ok();
    if seekable {
        write_mcap(options, file.writer(), run, log_hz).map_err(mcap_error)?;
    } else {
        let stream = ::mcap::write::NoSeek::new(file.writer());
        write_mcap(options.disable_seeking(true), stream, run, log_hz).map_err(mcap_error)?;
    }
    file.commit().map_err(io_error)
}

/// Write the MCAP of `run` to `w` with `options`.
fn write_mcap<S: Sample, W: Write + Seek>(
    options: WriteOptions,
    w: W,
    run: &FollowedRun<S>,
    log_hz: f64,
) -> Result<(), ::mcap::McapError> {
    let mut out = McapOut::new(options.create(w)?);
    out.write_run(run, log_hz)?;
    out.writer.finish()?;
    Ok(())
}

/// zstd level of the chunks (see [`write`]).
const ZSTD_LEVEL: u32 = 1;

struct McapOut<W: Write + Seek> {
    writer: Writer<W>,
    sequence: BTreeMap<u16, u32>,
    tf_channel: u16,
    /// The message being encoded; reused for every message.
    buffer: Vec<u8>,
    /// The drawing of the sample being written; reused for every sample.
    scratch: Scratch,
}

/// Buffers of one sample's drawing, kept between samples so writing one allocates
/// nothing.
#[derive(Default)]
struct Scratch {
    trail: Vec<[f64; 3]>,
    legs: Vec<[f64; 3]>,
    strands: Vec<[f64; 3]>,
    strand_colors: Vec<[u8; 4]>,
}

/// One solver's logged samples and channels, and how far they are written.
struct Stream<'a, S: Sample> {
    track: Track<'a, S>,
    scene_channel: u16,
    state_channel: u16,
    cursor: usize,
    /// Drawn as the ghost beside the engine's body.
    ghost: bool,
    /// Names used in every message of the solver, made once.
    names: SolverNames,
}

/// What comes next in a stream of messages whose source may still be running.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Next {
    /// A message at this time, s.
    At(f64),
    /// Not known until the run has gone further.
    Pending,
    /// Nothing: the stream is written.
    Done,
}

/// The next entry of `schedule` from `cursor`, at the time `time` gives it.
fn next_of(schedule: &LogSchedule, cursor: usize, time: impl Fn(usize) -> f64) -> Next {
    match schedule.indices.get(cursor) {
        Some(&k) => Next::At(time(k)),
        None if schedule.complete => Next::Done,
        None => Next::Pending,
    }
}

/// The solver's scene entity ids and body frame.
struct SolverNames {
    body: String,
    legs: String,
    strands: String,
    pivot: String,
    trail: String,
    body_frame: String,
}

impl SolverNames {
    fn new(solver: &str) -> Self {
        Self {
            body: format!("{solver}/body"),
            legs: format!("{solver}/legs"),
            strands: format!("{solver}/strands"),
            pivot: format!("{solver}/pivot"),
            trail: format!("{solver}/trail"),
            body_frame: format!("{solver}_body"),
        }
    }
}

impl<S: Sample> Stream<'_, S> {
    fn next(&self) -> Next {
        let samples = &self.track.trajectory().samples;
        next_of(&self.track.schedule, self.cursor, |k| samples[k].time())
    }
}

impl<W: Write + Seek> McapOut<W> {
    fn new(writer: Writer<W>) -> Self {
        Self {
            writer,
            sequence: BTreeMap::new(),
            tf_channel: 0,
            buffer: Vec::new(),
            scratch: Scratch::default(),
        }
    }

    fn channel(
        &mut self,
        topic: &str,
        schema_name: &str,
        schema: &impl Serialize,
    ) -> ::mcap::McapResult<u16> {
        let data = serde_json::to_vec(schema).expect("a JSON schema serialises");
        let schema_id = self.writer.add_schema(schema_name, "jsonschema", &data)?;
        self.writer
            .add_channel(schema_id, topic, "json", &BTreeMap::new())
    }

    /// A channel of one of Foxglove's message types, under its official schema.
    fn typed_channel<T: Encode>(&mut self, topic: &str) -> ::mcap::McapResult<u16> {
        let schema = T::get_schema().expect("Foxglove's messages have schemas");
        let schema_id = self
            .writer
            .add_schema(&schema.name, &schema.encoding, &schema.data)?;
        self.writer.add_channel(
            schema_id,
            topic,
            &T::get_message_encoding(),
            &BTreeMap::new(),
        )
    }

    fn header(&mut self, channel: u16, t: f64) -> MessageHeader {
        let sequence = self.sequence.entry(channel).or_insert(0);
        let header = MessageHeader {
            channel_id: channel,
            sequence: *sequence,
            log_time: nanos(t),
            publish_time: nanos(t),
        };
        *sequence += 1;
        header
    }

    /// Send a JSON message.
    fn send(&mut self, channel: u16, t: f64, message: &impl Serialize) -> ::mcap::McapResult<()> {
        let header = self.header(channel, t);
        self.buffer.clear();
        serde_json::to_writer(&mut self.buffer, message).expect("messages serialise to JSON");
        self.writer.write_to_known_channel(&header, &self.buffer)
    }

    /// Send the message in `self.buffer`.
    fn send_buffer(&mut self, channel: u16, t: f64) -> ::mcap::McapResult<()> {
        let header = self.header(channel, t);
        self.writer.write_to_known_channel(&header, &self.buffer)
    }

    /// Send a Foxglove message, protobuf-encoded.
    fn send_typed<T: Encode>(
        &mut self,
        channel: u16,
        t: f64,
        message: &T,
    ) -> ::mcap::McapResult<()> {
        let header = self.header(channel, t);
        self.buffer.clear();
        message
            .encode(&mut self.buffer)
            .expect("a growing buffer holds any message");
        self.writer.write_to_known_channel(&header, &self.buffer)
    }

    fn write_run<S: Sample>(
        &mut self,
        run: &FollowedRun<S>,
        log_hz: f64,
    ) -> ::mcap::McapResult<()> {
        let view = run.view;
        let fixed = view.fixed();
        self.write_scene_metadata(view)?;
        self.write_run_metadata(run.reference)?;
        let fixed_channel = self.typed_channel::<SceneUpdate>("/scene/fixed")?;
        self.send_typed(fixed_channel, 0.0, &fixed_scene(&fixed))?;
        self.tf_channel = self.typed_channel::<FrameTransform>("/tf")?;

        let max_tension = run.max_tension(log_hz);
        let nodes = layout(&series_names(view));
        let state_name = format!("webdyn.{}.State", view.command());
        let state_schema = StateSchema {
            title: &state_name,
            nodes: &nodes,
        };
        let mut tracks = vec![Track::whole(run.reference, log_hz)];
        tracks.extend(run.engine.map(|feed| Track::following(feed, log_hz)));
        let mut streams = Vec::new();
        for track in tracks {
            let solver = track.trajectory().solver;
            // A finished run without samples has no channels; the engine's, still to
            // come, always has (its first sample is made before the first step).
            if track.complete() && track.trajectory().samples.is_empty() {
                continue;
            }
            let name = solver.name();
            let scene_channel = self.typed_channel::<SceneUpdate>(&format!("/scene/{name}"))?;
            let state_channel =
                self.channel(&format!("/{name}/state"), &state_name, &state_schema)?;
            streams.push(Stream {
                track,
                scene_channel,
                state_channel,
                cursor: 0,
                ghost: run.is_ghost(solver),
                names: SolverNames::new(name),
            });
        }
        let engine_stream = run.engine.map(|_| streams.len() - 1);
        let mut error = run
            .engine
            .map(|feed| ErrorTrack::new(feed.sample_dt(), log_hz));
        let error_channel = if error.is_some() {
            let schema = position_error_schema();
            Some(self.channel("/error", "webdyn.PositionError", &schema)?)
        } else {
            None
        };
        let mut error_cursor = 0;
        // Messages in time order across solvers, so chunks' time ranges do not overlap and
        // a streaming reader sees the two bodies side by side. A message is written once
        // nothing can come before it: while the engine's next logged sample (or error) is
        // not yet made, wait for the engine.
        loop {
            let next: Vec<Next> = streams.iter().map(Stream::next).collect();
            let error_next = error.as_ref().map_or(Next::Done, |e| {
                next_of(&e.schedule, error_cursor, |i| e.value(i).1)
            });
            if next.contains(&Next::Pending) || error_next == Next::Pending {
                let Some(s) = engine_stream else { break };
                streams[s].track.advance();
                if let Some(e) = &mut error {
                    e.update(run.reference, &streams[s].track);
                }
                continue;
            }
            let first = next
                .iter()
                .enumerate()
                .filter_map(|(s, n)| match n {
                    Next::At(t) => Some((s, *t)),
                    _ => None,
                })
                .min_by(|a, b| a.1.total_cmp(&b.1));
            match (first, error_next) {
                (None, Next::Done) => break,
                (Some((s, t)), e) if !matches!(e, Next::At(te) if te < t) => {
                    self.write_sample(view, &streams[s], &nodes, &fixed, max_tension)?;
                    streams[s].cursor += 1;
                }
                _ => {
                    let (Some(e), Some(channel)) = (&error, error_channel) else {
                        break;
                    };
                    let (k, t, value) = e.value(e.schedule.indices[error_cursor]);
                    self.send(
                        channel,
                        t,
                        &PositionError {
                            timestamp: stamp(t),
                            t,
                            step: k,
                            position_error: value,
                        },
                    )?;
                    error_cursor += 1;
                }
            }
        }
        if let Some(s) = engine_stream {
            self.write_run_metadata(streams[s].track.trajectory())?;
        }
        Ok(())
    }

    /// The transform, scene update and state of one logged sample of one solver.
    fn write_sample<S: Sample>(
        &mut self,
        view: &dyn View<S>,
        stream: &Stream<S>,
        nodes: &[Node],
        fixed: &Fixed,
        max_tension: f64,
    ) -> ::mcap::McapResult<()> {
        let trajectory = stream.track.trajectory();
        let indices = stream.track.indices();
        let (i, k) = (stream.cursor, indices[stream.cursor]);
        let sample = &trajectory.samples[k];
        let t = sample.time();
        let pose = view.pose(sample);
        let names = &stream.names;
        self.buffer.clear();
        wire::frame_transform(
            &mut self.buffer,
            wire_stamp(t),
            WORLD_FRAME,
            &names.body_frame,
            pose.body,
        );
        self.send_buffer(self.tf_channel, t)?;
        trail_into(trajectory, indices, i, &mut self.scratch.trail);
        self.buffer.clear();
        solver_scene(
            &mut self.buffer,
            &mut self.scratch,
            names,
            t,
            &pose,
            fixed,
            stream.ghost,
            max_tension,
        );
        self.send_buffer(stream.scene_channel, t)?;
        let values = series_values(view, sample);
        self.send(
            stream.state_channel,
            t,
            &StateMessage {
                nodes,
                t,
                step: k,
                values: &values,
            },
        )
    }

    /// The metadata record `scene`: the scene's parameters.
    fn write_scene_metadata<S: Sample>(&mut self, view: &dyn View<S>) -> ::mcap::McapResult<()> {
        let mut scene = BTreeMap::new();
        scene.insert("command".to_string(), view.command().to_string());
        scene.insert("case".to_string(), view.case().to_string());
        for p in view.parameters() {
            let value = match p.value {
                ParameterValue::Number(v) if p.unit.is_empty() => v.to_string(),
                ParameterValue::Number(v) => format!("{v} {}", p.unit),
                ParameterValue::Text(v) => v,
            };
            scene.insert(p.key, value);
        }
        self.writer.write_metadata(&Metadata {
            name: "scene".into(),
            metadata: scene,
        })
    }

    /// The metadata record `run.<solver>`: how the solver's run ended. The engine's is
    /// written after its messages (its end is known only then).
    fn write_run_metadata<S: Sample>(
        &mut self,
        trajectory: &Trajectory<S>,
    ) -> ::mcap::McapResult<()> {
        let mut end = BTreeMap::new();
        end.insert("solver".to_string(), trajectory.solver.name().to_string());
        end.insert("samples".to_string(), trajectory.samples.len().to_string());
        end.insert("sample_dt".to_string(), trajectory.sample_dt.to_string());
        end.insert("end".to_string(), end_text(trajectory));
        self.writer.write_metadata(&Metadata {
            name: format!("run.{}", trajectory.solver.name()),
            metadata: end,
        })
    }
}

fn end_text<S: Sample>(trajectory: &Trajectory<S>) -> String {
    match &trajectory.end {
        RunEnd::Completed => "completed".into(),
        RunEnd::Halted { t, position } => format!("halted at t = {t} s, x = {position} m"),
        RunEnd::Failed { t, reason } => format!("failed at t = {t} s: {reason}"),
    }
}
