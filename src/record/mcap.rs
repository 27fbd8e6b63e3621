//! A run as MCAP, for Foxglove and archives: JSON messages under JSON schemas (no
//! protobuf build), zstd-compressed chunks, message and chunk indexes, and a summary.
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
//! The two Foxglove schemas are written here from Foxglove's published message
//! definitions, restricted to the fields we send; Foxglove recognises a schema by its
//! name (`foxglove.SceneUpdate`) and encoding (`jsonschema`).

use super::view::{Fixed, ParameterValue, Pose};
use super::{
    BODY_COLOR, GHOST_COLOR, LEG_COLOR, PIVOT_COLOR, RecordError, RecordedRun, TRAIL_COLOR,
    logged_indices, series_names, series_values, tension_color, trail,
};
use crate::record::AtomicFile;
use crate::trajectory::{RunEnd, Sample, Trajectory};
use ::mcap::records::{MessageHeader, Metadata};
use ::mcap::{Compression, WriteOptions, Writer};
use serde::Serialize;
use serde_json::{Map, Value, json};
use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::io::{Seek, Write};
use std::path::Path;

/// The frame every scene entity is drawn in.
pub const WORLD_FRAME: &str = "world";

/// Write `run` to the MCAP file at `path` (atomically).
pub fn write<S: Sample>(path: &Path, run: &RecordedRun<S>, log_hz: f64) -> Result<(), RecordError> {
    let io_error = |source| RecordError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mcap_error = |e: ::mcap::McapError| RecordError::Mcap {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let mut file = AtomicFile::create(path).map_err(io_error)?;
    {
        let writer = WriteOptions::new()
            .compression(Some(Compression::Zstd))
            // Single-threaded: identical bytes on every machine, and no extra threads on
            // a shared one.
            .compression_threads(0)
            .profile("")
            .create(file.writer())
            .map_err(mcap_error)?;
        let mut out = McapOut::new(writer);
        out.write_run(run, log_hz).map_err(mcap_error)?;
        out.writer.finish().map_err(mcap_error)?;
    }
    file.commit().map_err(io_error)
}

/// Nanoseconds of a simulated time (≥ 0).
fn nanos(t: f64) -> u64 {
    (t.max(0.0) * 1e9).round() as u64
}

/// `time` of the Foxglove schemas.
#[derive(Serialize, Clone, Copy)]
struct Stamp {
    sec: u64,
    nsec: u64,
}

fn stamp(t: f64) -> Stamp {
    let ns = nanos(t);
    Stamp {
        sec: ns / 1_000_000_000,
        nsec: ns % 1_000_000_000,
    }
}

#[derive(Serialize, Clone, Copy)]
struct Vector3 {
    x: f64,
    y: f64,
    z: f64,
}

fn vector(p: [f64; 3]) -> Vector3 {
    Vector3 {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

#[derive(Serialize, Clone, Copy)]
struct Quaternion {
    x: f64,
    y: f64,
    z: f64,
    w: f64,
}

const IDENTITY: Quaternion = Quaternion {
    x: 0.0,
    y: 0.0,
    z: 0.0,
    w: 1.0,
};

#[derive(Serialize, Clone, Copy)]
struct FoxglovePose {
    position: Vector3,
    orientation: Quaternion,
}

fn pose_at(p: [f64; 3]) -> FoxglovePose {
    FoxglovePose {
        position: vector(p),
        orientation: IDENTITY,
    }
}

#[derive(Serialize, Clone, Copy)]
struct Color {
    r: f64,
    g: f64,
    b: f64,
    a: f64,
}

fn color(c: [u8; 4]) -> Color {
    let f = |v: u8| f64::from(v) / 255.0;
    Color {
        r: f(c[0]),
        g: f(c[1]),
        b: f(c[2]),
        a: f(c[3]),
    }
}

/// `foxglove.SpherePrimitive`.
#[derive(Serialize)]
struct Sphere {
    pose: FoxglovePose,
    size: Vector3,
    color: Color,
}

fn sphere(centre: [f64; 3], radius: f64, c: [u8; 4]) -> Sphere {
    let d = 2.0 * radius;
    Sphere {
        pose: pose_at(centre),
        size: vector([d, d, d]),
        color: color(c),
    }
}

/// foxglove.LinePrimitive types.
const LINE_STRIP: u8 = 0;
const LINE_LOOP: u8 = 1;
const LINE_LIST: u8 = 2;

/// `foxglove.LinePrimitive`.
#[derive(Serialize)]
struct Line {
    #[serde(rename = "type")]
    kind: u8,
    pose: FoxglovePose,
    thickness: f64,
    scale_invariant: bool,
    points: Vec<Vector3>,
    color: Color,
    colors: Vec<Color>,
    indices: Vec<u32>,
}

fn line(kind: u8, points: &[[f64; 3]], thickness: f64, c: [u8; 4], colors: &[[u8; 4]]) -> Line {
    Line {
        kind,
        pose: pose_at([0.0; 3]),
        thickness,
        scale_invariant: false,
        points: points.iter().map(|p| vector(*p)).collect(),
        color: color(c),
        colors: colors.iter().map(|c| color(*c)).collect(),
        indices: Vec::new(),
    }
}

/// `duration` of the Foxglove schemas.
#[derive(Serialize)]
struct Duration {
    sec: i64,
    nsec: u32,
}

/// `foxglove.KeyValuePair`.
#[derive(Serialize)]
struct KeyValue {
    key: String,
    value: String,
}

/// `foxglove.SceneEntity`.
#[derive(Serialize)]
struct Entity {
    timestamp: Stamp,
    frame_id: &'static str,
    id: String,
    lifetime: Duration,
    frame_locked: bool,
    metadata: Vec<KeyValue>,
    spheres: Vec<Sphere>,
    lines: Vec<Line>,
}

fn entity(t: f64, id: &str, spheres: Vec<Sphere>, lines: Vec<Line>) -> Entity {
    Entity {
        timestamp: stamp(t),
        frame_id: WORLD_FRAME,
        id: id.to_string(),
        // Zero: shown until replaced by the next update with the same id.
        lifetime: Duration { sec: 0, nsec: 0 },
        frame_locked: false,
        metadata: Vec::new(),
        spheres,
        lines,
    }
}

/// `foxglove.SceneEntityDeletion` (never sent: entities are replaced by id).
#[derive(Serialize)]
struct Deletion {}

/// `foxglove.SceneUpdate`.
#[derive(Serialize)]
struct SceneUpdate {
    deletions: Vec<Deletion>,
    entities: Vec<Entity>,
}

/// `foxglove.FrameTransform`.
#[derive(Serialize)]
struct FrameTransform {
    timestamp: Stamp,
    parent_frame_id: &'static str,
    child_frame_id: String,
    translation: Vector3,
    rotation: Quaternion,
}

/// `webdyn.PositionError`.
#[derive(Serialize)]
struct PositionError {
    timestamp: Stamp,
    t: f64,
    step: usize,
    position_error: f64,
}

// ---- JSON schemas ----

fn number() -> Value {
    json!({ "type": "number" })
}

fn object(title: &str, fields: &[(&str, Value)]) -> Value {
    let properties: Map<String, Value> = fields
        .iter()
        .map(|(k, v)| (k.to_string(), v.clone()))
        .collect();
    json!({ "title": title, "type": "object", "properties": properties })
}

fn time_schema() -> Value {
    json!({
        "type": "object",
        "title": "time",
        "properties": {
            "sec": { "type": "integer", "minimum": 0 },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 },
        },
    })
}

fn vector_schema() -> Value {
    object(
        "foxglove.Vector3",
        &[("x", number()), ("y", number()), ("z", number())],
    )
}

fn quaternion_schema() -> Value {
    object(
        "foxglove.Quaternion",
        &[
            ("x", number()),
            ("y", number()),
            ("z", number()),
            ("w", number()),
        ],
    )
}

fn color_schema() -> Value {
    object(
        "foxglove.Color",
        &[
            ("r", number()),
            ("g", number()),
            ("b", number()),
            ("a", number()),
        ],
    )
}

fn pose_schema() -> Value {
    object(
        "foxglove.Pose",
        &[
            ("position", vector_schema()),
            ("orientation", quaternion_schema()),
        ],
    )
}

/// `foxglove.SceneUpdate` (entities with sphere and line primitives; deletions).
pub fn scene_update_schema() -> Value {
    let sphere = object(
        "foxglove.SpherePrimitive",
        &[
            ("pose", pose_schema()),
            ("size", vector_schema()),
            ("color", color_schema()),
        ],
    );
    let line = object(
        "foxglove.LinePrimitive",
        &[
            (
                "type",
                json!({
                    "title": "foxglove.LineType",
                    "oneOf": [
                        { "title": "LINE_STRIP", "const": LINE_STRIP },
                        { "title": "LINE_LOOP", "const": LINE_LOOP },
                        { "title": "LINE_LIST", "const": LINE_LIST },
                    ],
                }),
            ),
            ("pose", pose_schema()),
            ("thickness", number()),
            ("scale_invariant", json!({ "type": "boolean" })),
            (
                "points",
                json!({ "type": "array", "items": vector_schema() }),
            ),
            ("color", color_schema()),
            (
                "colors",
                json!({ "type": "array", "items": color_schema() }),
            ),
            (
                "indices",
                json!({ "type": "array", "items": { "type": "integer", "minimum": 0 } }),
            ),
        ],
    );
    let key_value = object(
        "foxglove.KeyValuePair",
        &[
            ("key", json!({ "type": "string" })),
            ("value", json!({ "type": "string" })),
        ],
    );
    let entity = object(
        "foxglove.SceneEntity",
        &[
            ("timestamp", time_schema()),
            ("frame_id", json!({ "type": "string" })),
            ("id", json!({ "type": "string" })),
            (
                "lifetime",
                json!({
                    "type": "object",
                    "title": "duration",
                    "properties": {
                        "sec": { "type": "integer" },
                        "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 },
                    },
                }),
            ),
            ("frame_locked", json!({ "type": "boolean" })),
            ("metadata", json!({ "type": "array", "items": key_value })),
            ("spheres", json!({ "type": "array", "items": sphere })),
            ("lines", json!({ "type": "array", "items": line })),
        ],
    );
    let deletion = object(
        "foxglove.SceneEntityDeletion",
        &[
            ("timestamp", time_schema()),
            (
                "type",
                json!({
                    "title": "foxglove.SceneEntityDeletionType",
                    "oneOf": [
                        { "title": "MATCHING_ID", "const": 0 },
                        { "title": "ALL", "const": 1 },
                    ],
                }),
            ),
            ("id", json!({ "type": "string" })),
        ],
    );
    let mut schema = object(
        "foxglove.SceneUpdate",
        &[
            ("deletions", json!({ "type": "array", "items": deletion })),
            ("entities", json!({ "type": "array", "items": entity })),
        ],
    );
    schema["description"] = json!("An update to the entities displayed in a 3D scene");
    schema
}

/// `foxglove.FrameTransform`.
pub fn frame_transform_schema() -> Value {
    object(
        "foxglove.FrameTransform",
        &[
            ("timestamp", time_schema()),
            ("parent_frame_id", json!({ "type": "string" })),
            ("child_frame_id", json!({ "type": "string" })),
            ("translation", vector_schema()),
            ("rotation", quaternion_schema()),
        ],
    )
}

/// The nesting of the state message: series names split at `/` (`state/theta` is
/// `{"state": {"theta": …}}`), each leaf pointing at its value.
#[derive(Debug)]
enum Node {
    Leaf { key: String, index: usize },
    Group { key: String, children: Vec<Node> },
}

fn layout(names: &[String]) -> Vec<Node> {
    fn insert(nodes: &mut Vec<Node>, path: &str, index: usize) {
        match path.split_once('/') {
            Some((head, rest)) => {
                let position = nodes
                    .iter()
                    .position(|n| matches!(n, Node::Group { key, .. } if key == head));
                let position = position.unwrap_or_else(|| {
                    nodes.push(Node::Group {
                        key: head.to_string(),
                        children: Vec::new(),
                    });
                    nodes.len() - 1
                });
                if let Node::Group { children, .. } = &mut nodes[position] {
                    insert(children, rest, index);
                }
            }
            None => nodes.push(Node::Leaf {
                key: path.to_string(),
                index,
            }),
        }
    }
    let mut nodes = Vec::new();
    for (index, name) in names.iter().enumerate() {
        insert(&mut nodes, name, index);
    }
    nodes
}

fn layout_properties(nodes: &[Node]) -> Map<String, Value> {
    nodes
        .iter()
        .map(|node| match node {
            // A non-finite value is written as null (JSON has no NaN).
            Node::Leaf { key, .. } => (key.clone(), json!({ "type": ["number", "null"] })),
            Node::Group { key, children } => (
                key.clone(),
                json!({ "type": "object", "properties": layout_properties(children) }),
            ),
        })
        .collect()
}

/// The JSON schema of the state messages of `layout`.
fn state_schema(title: &str, nodes: &[Node]) -> Value {
    let mut properties = layout_properties(nodes);
    properties.insert("timestamp".into(), time_schema());
    properties.insert(
        "t".into(),
        json!({ "type": "number", "description": "simulated time, s" }),
    );
    properties.insert(
        "step".into(),
        json!({ "type": "integer", "description": "sample index" }),
    );
    json!({ "title": title, "type": "object", "properties": properties })
}

/// One state message: written straight from the values, without building a JSON tree.
struct StateMessage<'a> {
    nodes: &'a [Node],
    t: f64,
    step: usize,
    values: &'a [f64],
}

struct Group<'a> {
    nodes: &'a [Node],
    values: &'a [f64],
}

impl Serialize for Group<'_> {
    fn serialize<Z: serde::Serializer>(&self, serializer: Z) -> Result<Z::Ok, Z::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(self.nodes.len()))?;
        for node in self.nodes {
            match node {
                Node::Leaf { key, index } => map.serialize_entry(key, &self.values[*index])?,
                Node::Group { key, children } => map.serialize_entry(
                    key,
                    &Group {
                        nodes: children,
                        values: self.values,
                    },
                )?,
            }
        }
        map.end()
    }
}

impl Serialize for StateMessage<'_> {
    fn serialize<Z: serde::Serializer>(&self, serializer: Z) -> Result<Z::Ok, Z::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(None)?;
        map.serialize_entry("timestamp", &stamp(self.t))?;
        map.serialize_entry("t", &self.t)?;
        map.serialize_entry("step", &self.step)?;
        for node in self.nodes {
            match node {
                Node::Leaf { key, index } => map.serialize_entry(key, &self.values[*index])?,
                Node::Group { key, children } => map.serialize_entry(
                    key,
                    &Group {
                        nodes: children,
                        values: self.values,
                    },
                )?,
            }
        }
        map.end()
    }
}

struct McapOut<W: Write + Seek> {
    writer: Writer<W>,
    sequence: BTreeMap<u16, u32>,
    tf_channel: u16,
    buffer: Vec<u8>,
}

/// One solver's logged samples and channels, and how far they are written.
struct Stream<'a, S: Sample> {
    trajectory: &'a Trajectory<S>,
    indices: Vec<usize>,
    scene_channel: u16,
    state_channel: u16,
    cursor: usize,
}

impl<S: Sample> Stream<'_, S> {
    fn next_time(&self) -> Option<f64> {
        let k = *self.indices.get(self.cursor)?;
        Some(self.trajectory.samples[k].time())
    }
}

impl<W: Write + Seek> McapOut<W> {
    fn new(writer: Writer<W>) -> Self {
        Self {
            writer,
            sequence: BTreeMap::new(),
            tf_channel: 0,
            buffer: Vec::new(),
        }
    }

    fn channel(
        &mut self,
        topic: &str,
        schema_name: &str,
        schema: &Value,
    ) -> ::mcap::McapResult<u16> {
        let data = serde_json::to_vec(schema).expect("a JSON value serialises");
        let schema_id = self.writer.add_schema(schema_name, "jsonschema", &data)?;
        self.writer
            .add_channel(schema_id, topic, "json", &BTreeMap::new())
    }

    fn send(&mut self, channel: u16, t: f64, message: &impl Serialize) -> ::mcap::McapResult<()> {
        let sequence = self.sequence.entry(channel).or_insert(0);
        let header = MessageHeader {
            channel_id: channel,
            sequence: *sequence,
            log_time: nanos(t),
            publish_time: nanos(t),
        };
        *sequence += 1;
        self.buffer.clear();
        serde_json::to_writer(&mut self.buffer, message).expect("messages serialise to JSON");
        self.writer.write_to_known_channel(&header, &self.buffer)
    }

    fn write_run<S: Sample>(
        &mut self,
        run: &RecordedRun<S>,
        log_hz: f64,
    ) -> ::mcap::McapResult<()> {
        let view = run.view;
        let fixed = view.fixed();
        self.write_metadata(run)?;
        let scene_schema = scene_update_schema();
        let fixed_channel = self.channel("/scene/fixed", "foxglove.SceneUpdate", &scene_schema)?;
        self.send(fixed_channel, 0.0, &fixed_scene(&fixed))?;
        self.tf_channel =
            self.channel("/tf", "foxglove.FrameTransform", &frame_transform_schema())?;

        let primary = run.primary();
        let indices = logged_indices(primary.samples.len(), primary.sample_dt, log_hz);
        let max_tension = run.max_tension(&indices);
        let nodes = layout(&series_names(view));
        let state_name = format!("webdyn.{}.State", view.command());
        let state_schema = state_schema(&state_name, &nodes);
        let mut streams = Vec::new();
        for trajectory in run.trajectories() {
            let solver = trajectory.solver.name();
            if trajectory.samples.is_empty() {
                continue;
            }
            let scene_channel = self.channel(
                &format!("/scene/{solver}"),
                "foxglove.SceneUpdate",
                &scene_schema,
            )?;
            let state_channel =
                self.channel(&format!("/{solver}/state"), &state_name, &state_schema)?;
            streams.push(Stream {
                trajectory,
                indices: logged_indices(trajectory.samples.len(), trajectory.sample_dt, log_hz),
                scene_channel,
                state_channel,
                cursor: 0,
            });
        }
        let error = run.position_error();
        let error_indices = error
            .as_ref()
            .map(|e| logged_indices(e.len(), primary.sample_dt, log_hz))
            .unwrap_or_default();
        let error_channel = if error.is_some() {
            let schema = object(
                "webdyn.PositionError",
                &[
                    ("timestamp", time_schema()),
                    ("t", number()),
                    ("step", json!({ "type": "integer" })),
                    ("position_error", number()),
                ],
            );
            Some(self.channel("/error", "webdyn.PositionError", &schema)?)
        } else {
            None
        };
        let mut error_cursor = 0;
        // Messages in time order across solvers, so chunks' time ranges do not overlap and
        // a streaming reader sees the two bodies side by side.
        loop {
            let next = streams
                .iter()
                .enumerate()
                .filter_map(|(s, stream)| stream.next_time().map(|t| (s, t)))
                .min_by(|a, b| a.1.total_cmp(&b.1));
            let error_next = error
                .as_ref()
                .zip(error_indices.get(error_cursor))
                .map(|(e, &i)| primary.samples[e[i].0].time());
            match (next, error_next) {
                (None, None) => break,
                (Some((s, t)), e) if e.is_none_or(|te| t <= te) => {
                    self.write_sample(run, &streams[s], &nodes, max_tension)?;
                    streams[s].cursor += 1;
                }
                _ => {
                    let (Some(e), Some(channel)) = (&error, error_channel) else {
                        break;
                    };
                    let (k, value) = e[error_indices[error_cursor]];
                    let t = primary.samples[k].time();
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
        Ok(())
    }

    /// The transform, scene update and state of one logged sample of one solver.
    fn write_sample<S: Sample>(
        &mut self,
        run: &RecordedRun<S>,
        stream: &Stream<S>,
        nodes: &[Node],
        max_tension: f64,
    ) -> ::mcap::McapResult<()> {
        let trajectory = stream.trajectory;
        let solver = trajectory.solver.name();
        let (i, k) = (stream.cursor, stream.indices[stream.cursor]);
        let sample = &trajectory.samples[k];
        let t = sample.time();
        let pose = run.view.pose(sample);
        self.send(
            self.tf_channel,
            t,
            &FrameTransform {
                timestamp: stamp(t),
                parent_frame_id: WORLD_FRAME,
                child_frame_id: format!("{solver}_body"),
                translation: vector(pose.body),
                rotation: IDENTITY,
            },
        )?;
        let path = trail(trajectory, &stream.indices, i);
        let ghost = run.is_ghost(trajectory.solver);
        let fixed = run.view.fixed();
        let update = solver_scene(solver, t, &pose, &path, &fixed, ghost, max_tension);
        self.send(stream.scene_channel, t, &update)?;
        let values = series_values(run.view, sample);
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

    /// Metadata records: the scene's parameters, and how each solver's run ended.
    fn write_metadata<S: Sample>(&mut self, run: &RecordedRun<S>) -> ::mcap::McapResult<()> {
        let view = run.view;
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
        })?;
        for trajectory in run.trajectories() {
            let mut end = BTreeMap::new();
            end.insert("solver".to_string(), trajectory.solver.name().to_string());
            end.insert("samples".to_string(), trajectory.samples.len().to_string());
            end.insert("sample_dt".to_string(), trajectory.sample_dt.to_string());
            end.insert("end".to_string(), end_text(trajectory));
            self.writer.write_metadata(&Metadata {
                name: format!("run.{}", trajectory.solver.name()),
                metadata: end,
            })?;
        }
        Ok(())
    }
}

fn end_text<S: Sample>(trajectory: &Trajectory<S>) -> String {
    match &trajectory.end {
        RunEnd::Completed => "completed".into(),
        RunEnd::Halted { t, position } => format!("halted at t = {t} s, x = {position} m"),
        RunEnd::Failed { t, reason } => format!("failed at t = {t} s: {reason}"),
    }
}

fn fixed_scene(fixed: &Fixed) -> SceneUpdate {
    let mut entities = Vec::new();
    if !fixed.anchors.is_empty() {
        entities.push(entity(
            0.0,
            "web/anchors",
            fixed
                .anchors
                .iter()
                .map(|a| sphere(*a, 0.4 * fixed.body_radius, [90, 90, 90, 255]))
                .collect(),
            Vec::new(),
        ));
    }
    for circle in &fixed.circles {
        let points: Vec<[f64; 3]> = (0..96)
            .map(|i| {
                let a = TAU * i as f64 / 96.0;
                [
                    circle.centre[0] + circle.radius * a.cos(),
                    circle.centre[1] + circle.radius * a.sin(),
                    circle.centre[2],
                ]
            })
            .collect();
        entities.push(entity(
            0.0,
            circle.name,
            Vec::new(),
            vec![line(
                LINE_LOOP,
                &points,
                0.2 * fixed.body_radius,
                PIVOT_COLOR,
                &[],
            )],
        ));
    }
    SceneUpdate {
        deletions: Vec::new(),
        entities,
    }
}

fn solver_scene(
    solver: &str,
    t: f64,
    pose: &Pose,
    path: &[[f64; 3]],
    fixed: &Fixed,
    ghost: bool,
    max_tension: f64,
) -> SceneUpdate {
    let r = fixed.body_radius;
    let tint = |c: [u8; 4]| if ghost { GHOST_COLOR } else { c };
    let mut entities = vec![entity(
        t,
        &format!("{solver}/body"),
        vec![sphere(pose.body, r, tint(BODY_COLOR))],
        Vec::new(),
    )];
    if !pose.legs.is_empty() {
        let points: Vec<[f64; 3]> = pose.legs.iter().flat_map(|l| [l[0], l[1]]).collect();
        entities.push(entity(
            t,
            &format!("{solver}/legs"),
            Vec::new(),
            vec![line(LINE_LIST, &points, 0.3 * r, tint(LEG_COLOR), &[])],
        ));
    }
    if !pose.strands.is_empty() {
        let points: Vec<[f64; 3]> = pose
            .strands
            .iter()
            .flat_map(|s| [s.anchor, s.end])
            .collect();
        let colors: Vec<[u8; 4]> = pose
            .strands
            .iter()
            .flat_map(|s| {
                let c = tint(tension_color(s.tension, max_tension));
                [c, c]
            })
            .collect();
        entities.push(entity(
            t,
            &format!("{solver}/strands"),
            Vec::new(),
            vec![line(LINE_LIST, &points, 0.2 * r, tint(BODY_COLOR), &colors)],
        ));
    }
    if let Some(pivot) = pose.pivot {
        entities.push(entity(
            t,
            &format!("{solver}/pivot"),
            vec![sphere(pivot, 0.5 * r, PIVOT_COLOR)],
            Vec::new(),
        ));
    }
    if path.len() >= 2 {
        entities.push(entity(
            t,
            &format!("{solver}/trail"),
            Vec::new(),
            vec![line(LINE_STRIP, path, 0.15 * r, tint(TRAIL_COLOR), &[])],
        ));
    }
    SceneUpdate {
        deletions: Vec::new(),
        entities,
    }
}
