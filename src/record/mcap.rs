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

fn stamp(t: f64) -> Value {
    let ns = nanos(t);
    json!({ "sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000 })
}

fn vector(p: [f64; 3]) -> Value {
    json!({ "x": p[0], "y": p[1], "z": p[2] })
}

fn color(c: [u8; 4]) -> Value {
    let f = |v: u8| f64::from(v) / 255.0;
    json!({ "r": f(c[0]), "g": f(c[1]), "b": f(c[2]), "a": f(c[3]) })
}

fn identity_pose() -> Value {
    json!({
        "position": { "x": 0.0, "y": 0.0, "z": 0.0 },
        "orientation": { "x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0 },
    })
}

fn sphere(centre: [f64; 3], radius: f64, c: [u8; 4]) -> Value {
    let d = 2.0 * radius;
    json!({
        "pose": {
            "position": vector(centre),
            "orientation": { "x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0 },
        },
        "size": { "x": d, "y": d, "z": d },
        "color": color(c),
    })
}

/// foxglove.LinePrimitive types.
const LINE_STRIP: u8 = 0;
const LINE_LOOP: u8 = 1;
const LINE_LIST: u8 = 2;

fn line(kind: u8, points: &[[f64; 3]], thickness: f64, c: [u8; 4], colors: &[[u8; 4]]) -> Value {
    json!({
        "type": kind,
        "pose": identity_pose(),
        "thickness": thickness,
        "scale_invariant": false,
        "points": points.iter().map(|p| vector(*p)).collect::<Vec<_>>(),
        "color": color(c),
        "colors": colors.iter().map(|c| color(*c)).collect::<Vec<_>>(),
        "indices": [],
    })
}

fn entity(t: f64, id: &str, spheres: Vec<Value>, lines: Vec<Value>) -> Value {
    json!({
        "timestamp": stamp(t),
        "frame_id": WORLD_FRAME,
        "id": id,
        "lifetime": { "sec": 0, "nsec": 0 },
        "frame_locked": false,
        "metadata": [],
        "spheres": spheres,
        "lines": lines,
    })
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

/// Put `value` at the `/`-separated `path` in `root`, making objects on the way.
fn insert_path(root: &mut Map<String, Value>, path: &str, value: Value) {
    match path.split_once('/') {
        Some((head, rest)) => {
            let child = root
                .entry(head.to_string())
                .or_insert_with(|| Value::Object(Map::new()));
            if let Value::Object(map) = child {
                insert_path(map, rest, value);
            }
        }
        None => {
            root.insert(path.to_string(), value);
        }
    }
}

/// Turn an object of example values into a schema with the same shape.
fn schema_of(title: &str, example: &Value) -> Value {
    match example {
        Value::Object(map) => {
            let properties: Map<String, Value> = map
                .iter()
                .map(|(k, v)| (k.clone(), schema_of(k, v)))
                .collect();
            json!({ "title": title, "type": "object", "properties": properties })
        }
        Value::String(_) => json!({ "type": "string" }),
        Value::Number(n) if n.is_u64() => json!({ "type": "integer" }),
        // A non-finite value is written as null (JSON has no NaN).
        _ => json!({ "type": ["number", "null"] }),
    }
}

fn state_message<S: Sample>(names: &[String], step: usize, sample: &S, values: &[f64]) -> Value {
    let mut root = Map::new();
    root.insert("timestamp".into(), stamp(sample.time()));
    root.insert("t".into(), json!(sample.time()));
    root.insert("step".into(), json!(step as u64));
    for (name, v) in names.iter().zip(values) {
        insert_path(&mut root, name, json!(v));
    }
    Value::Object(root)
}

struct McapOut<W: Write + Seek> {
    writer: Writer<W>,
    sequence: BTreeMap<u16, u32>,
}

impl<W: Write + Seek> McapOut<W> {
    fn new(writer: Writer<W>) -> Self {
        Self {
            writer,
            sequence: BTreeMap::new(),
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

    fn send(&mut self, channel: u16, t: f64, message: &Value) -> ::mcap::McapResult<()> {
        let sequence = self.sequence.entry(channel).or_insert(0);
        let header = MessageHeader {
            channel_id: channel,
            sequence: *sequence,
            log_time: nanos(t),
            publish_time: nanos(t),
        };
        *sequence += 1;
        let data = serde_json::to_vec(message).expect("a JSON value serialises");
        self.writer.write_to_known_channel(&header, &data)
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
        let tf_channel =
            self.channel("/tf", "foxglove.FrameTransform", &frame_transform_schema())?;

        let primary = run.primary();
        let indices = logged_indices(primary.samples.len(), primary.sample_dt, log_hz);
        let max_tension = run.max_tension(&indices);
        let names = series_names(view);
        for trajectory in run.trajectories() {
            let solver = trajectory.solver.name();
            let indices = logged_indices(trajectory.samples.len(), trajectory.sample_dt, log_hz);
            let scene_channel = self.channel(
                &format!("/scene/{solver}"),
                "foxglove.SceneUpdate",
                &scene_schema,
            )?;
            let Some(first) = trajectory.samples.first() else {
                continue;
            };
            let state_name = format!("webdyn.{}.State", view.command());
            let example = state_message(&names, 0, first, &series_values(view, first));
            let state_channel = self.channel(
                &format!("/{solver}/state"),
                &state_name,
                &schema_of(&state_name, &example),
            )?;
            let ghost = run.is_ghost(trajectory.solver);
            for (i, &k) in indices.iter().enumerate() {
                let sample = &trajectory.samples[k];
                let t = sample.time();
                let pose = view.pose(sample);
                let body_frame = format!("{solver}_body");
                self.send(
                    tf_channel,
                    t,
                    &json!({
                        "timestamp": stamp(t),
                        "parent_frame_id": WORLD_FRAME,
                        "child_frame_id": body_frame,
                        "translation": vector(pose.body),
                        "rotation": { "x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0 },
                    }),
                )?;
                let path = trail(trajectory, &indices, i);
                let update = solver_scene(solver, t, &pose, &path, &fixed, ghost, max_tension);
                self.send(scene_channel, t, &update)?;
                let values = series_values(view, sample);
                self.send(state_channel, t, &state_message(&names, k, sample, &values))?;
            }
        }
        if let Some(error) = run.position_error() {
            let schema = object(
                "webdyn.PositionError",
                &[
                    ("timestamp", time_schema()),
                    ("t", number()),
                    ("step", json!({ "type": "integer" })),
                    ("position_error", number()),
                ],
            );
            let channel = self.channel("/error", "webdyn.PositionError", &schema)?;
            for i in logged_indices(error.len(), primary.sample_dt, log_hz) {
                let (k, e) = error[i];
                let t = primary.samples[k].time();
                self.send(
                    channel,
                    t,
                    &json!({ "timestamp": stamp(t), "t": t, "step": k, "position_error": e }),
                )?;
            }
        }
        Ok(())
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

fn fixed_scene(fixed: &Fixed) -> Value {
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
    json!({ "deletions": [], "entities": entities })
}

fn solver_scene(
    solver: &str,
    t: f64,
    pose: &Pose,
    path: &[[f64; 3]],
    fixed: &Fixed,
    ghost: bool,
    max_tension: f64,
) -> Value {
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
    json!({ "deletions": [], "entities": entities })
}
