//! MCAP recordings read back with the mcap crate's own reader: schemas, channels, message
//! counts and time range match the run; a logged state equals the trajectory's sample;
//! the engine path (ghost, error channel) works; the bytes are deterministic. Every
//! message of every `foxglove.*` channel decodes with the schema stored in the file, which
//! is Foxglove's official one, and every JSON schema passes the rules of Foxglove's
//! JSON-schema parser.

mod common;

use common::*;
use foxglove::Encode;
use foxglove::messages::{FrameTransform, SceneUpdate};
use prost::Message as _;
use std::collections::BTreeMap;
use webdyn::record::{self, RecordedRun, logged_indices, mcap as mcap_rec};
use webdyn::trajectory::{RunEnd, Solver, Trajectory, WhirlColumns, WhirlSample};

fn read_summary(bytes: &[u8]) -> mcap::Summary {
    mcap::Summary::read(bytes)
        .unwrap()
        .expect("file has a summary")
}

fn topics(summary: &mcap::Summary) -> BTreeMap<String, (u16, String, String)> {
    summary
        .channels
        .values()
        .map(|c| {
            let schema = c.schema.as_ref().expect("every channel has a schema");
            (
                c.topic.clone(),
                (c.id, schema.name.clone(), schema.encoding.clone()),
            )
        })
        .collect()
}

fn raw_messages_on(bytes: &[u8], topic: &str) -> Vec<(u64, Vec<u8>)> {
    mcap::MessageStream::new(bytes)
        .unwrap()
        .map(|m| m.unwrap())
        .filter(|m| m.channel.topic == topic)
        .map(|m| (m.log_time, m.data.into_owned()))
        .collect()
}

/// The JSON messages on `topic`.
fn messages_on(bytes: &[u8], topic: &str) -> Vec<(u64, serde_json::Value)> {
    raw_messages_on(bytes, topic)
        .into_iter()
        .map(|(t, data)| (t, serde_json::from_slice(&data).unwrap()))
        .collect()
}

/// The scene updates on `topic`, decoded with Foxglove's types.
fn scenes_on(bytes: &[u8], topic: &str) -> Vec<SceneUpdate> {
    raw_messages_on(bytes, topic)
        .into_iter()
        .map(|(_, data)| SceneUpdate::decode(data.as_slice()).unwrap())
        .collect()
}

/// What Foxglove's JSON-schema parser (`parseJsonSchema` of Foxglove Studio, as in
/// Lichtblick) accepts: an object at the root; every property either an enum (`oneOf` of
/// numeric `const`s) or exactly one `type` out of boolean, string, number, integer,
/// object (whose properties follow the same rules) and array (whose `items` is a
/// primitive or an object). Anything else — notably `"type": ["number", "null"]` — makes
/// it reject the field ("Unsupported type …") and drop the topic.
fn foxglove_parser_accepts(schema: &serde_json::Value, path: &str) -> Result<(), String> {
    if schema["type"] != "object" {
        return Err(format!("{path}: expected \"type\": \"object\""));
    }
    let Some(properties) = schema.get("properties") else {
        return Ok(());
    };
    let properties = properties
        .as_object()
        .ok_or_else(|| format!("{path}: properties is not an object"))?;
    for (name, field) in properties {
        let at = format!("{path}.{name}");
        if let Some(alternatives) = field.get("oneOf") {
            let numeric = alternatives
                .as_array()
                .is_some_and(|a| a.iter().all(|v| v["const"].is_number()));
            if !numeric {
                return Err(format!("{at}: oneOf alternatives must be numeric consts"));
            }
            continue;
        }
        match field["type"].as_str() {
            Some("boolean" | "string" | "number" | "integer") => {}
            Some("object") => foxglove_parser_accepts(field, &at)?,
            Some("array") => match field["items"]["type"].as_str() {
                Some("boolean" | "string" | "number" | "integer") => {}
                Some("object") => foxglove_parser_accepts(&field["items"], &at)?,
                other => return Err(format!("{at}: unsupported array items {other:?}")),
            },
            _ => return Err(format!("{at}: unsupported type {}", field["type"])),
        }
    }
    Ok(())
}

/// Every channel's schema and messages as Foxglove reads them: `foxglove.*` schemas are
/// Foxglove's official protobuf ones, and each message decodes with the schema stored in
/// the file, completely (re-encoding gives the same bytes: no unknown fields); JSON
/// schemas pass [`foxglove_parser_accepts`] and their messages parse as JSON. Returns the
/// messages checked per topic.
fn check_as_foxglove_reads_it(bytes: &[u8]) -> BTreeMap<String, usize> {
    let official: BTreeMap<String, foxglove::Schema> = [
        SceneUpdate::get_schema().unwrap(),
        FrameTransform::get_schema().unwrap(),
    ]
    .into_iter()
    .map(|s| (s.name.clone(), s))
    .collect();
    let mut checked = BTreeMap::new();
    let mut decoders = BTreeMap::new();
    for message in mcap::MessageStream::new(bytes).unwrap() {
        let message = message.unwrap();
        let channel = &message.channel;
        let schema = channel.schema.as_ref().expect("every channel has a schema");
        if schema.name.starts_with("foxglove.") {
            let reference = &official[&schema.name];
            assert_eq!(schema.encoding, "protobuf", "{}", channel.topic);
            assert_eq!(channel.message_encoding, "protobuf", "{}", channel.topic);
            assert_eq!(
                schema.data.as_ref(),
                reference.data.as_ref(),
                "{}: not Foxglove's official schema",
                channel.topic
            );
            let descriptor = decoders.entry(channel.topic.clone()).or_insert_with(|| {
                prost_reflect::DescriptorPool::decode(schema.data.as_ref())
                    .unwrap()
                    .get_message_by_name(&schema.name)
                    .unwrap_or_else(|| panic!("{} not in its own schema", schema.name))
            });
            let decoded =
                prost_reflect::DynamicMessage::decode(descriptor.clone(), message.data.as_ref())
                    .unwrap_or_else(|e| panic!("{}: {e}", channel.topic));
            assert_eq!(
                decoded.encode_to_vec(),
                message.data.as_ref(),
                "{}",
                channel.topic
            );
        } else {
            assert_eq!(schema.encoding, "jsonschema", "{}", channel.topic);
            assert_eq!(channel.message_encoding, "json", "{}", channel.topic);
            let parsed: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
            foxglove_parser_accepts(&parsed, &schema.name).unwrap();
            let _: serde_json::Value = serde_json::from_slice(&message.data).unwrap();
        }
        *checked.entry(channel.topic.clone()).or_insert(0) += 1;
    }
    checked
}

#[test]
fn whirl_mcap_has_foxglove_schemas_counts_and_time_range_of_the_run() {
    let scene = whirl_scene(4.0);
    let trajectory = whirl_run(&scene, scene.run.rtol);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("whirl.mcap");
    let log_hz = 50.0;
    mcap_rec::write(&path, &RecordedRun::ode(&scene, &trajectory), log_hz).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let summary = read_summary(&bytes);

    let topics = topics(&summary);
    let expect = [
        ("/scene/fixed", "foxglove.SceneUpdate", "protobuf"),
        ("/scene/ode", "foxglove.SceneUpdate", "protobuf"),
        ("/tf", "foxglove.FrameTransform", "protobuf"),
        ("/ode/state", "webdyn.whirl.State", "jsonschema"),
    ];
    assert_eq!(topics.len(), expect.len(), "{topics:?}");
    for (topic, schema, schema_encoding) in expect {
        let (_, name, encoding) = &topics[topic];
        assert_eq!(name, schema);
        assert_eq!(encoding, schema_encoding);
    }
    for channel in summary.channels.values() {
        let expected = if channel.topic.ends_with("/state") {
            "json"
        } else {
            "protobuf"
        };
        assert_eq!(channel.message_encoding, expected, "{}", channel.topic);
    }
    let checked = check_as_foxglove_reads_it(&bytes);
    assert_eq!(checked.len(), expect.len());

    let logged = logged_indices(trajectory.samples.len(), trajectory.sample_dt, log_hz);
    let stats = summary.stats.as_ref().expect("statistics record");
    let count = |topic: &str| stats.channel_message_counts[&topics[topic].0] as usize;
    assert_eq!(count("/scene/fixed"), 1);
    assert_eq!(count("/scene/ode"), logged.len());
    assert_eq!(count("/ode/state"), logged.len());
    assert_eq!(count("/tf"), logged.len());
    assert_eq!(stats.message_start_time, 0);
    assert_eq!(
        stats.message_end_time,
        nanos(trajectory.samples.last().unwrap().t)
    );
    assert!(!summary.chunk_indexes.is_empty(), "chunk indexes present");
    assert!(
        summary
            .chunk_indexes
            .iter()
            .all(|c| c.compression == "zstd"),
        "chunks are zstd-compressed"
    );

    // A logged state equals the trajectory's sample at its step.
    let states = messages_on(&bytes, "/ode/state");
    let (log_time, middle) = &states[states.len() / 2];
    let k = middle["step"].as_u64().unwrap() as usize;
    let sample = &trajectory.samples[k];
    assert_eq!(*log_time, nanos(sample.t));
    assert_eq!(middle["state"]["theta"].as_f64().unwrap(), sample.theta());
    assert_eq!(middle["state"]["x"].as_f64().unwrap(), sample.position()[0]);
    let jacobi = scene.params.jacobi(
        sample.theta(),
        sample.theta_dot(),
        sample.zeta(),
        sample.zeta_dot(),
    );
    assert_eq!(middle["jacobi"].as_f64().unwrap(), jacobi);

    // The body's transform is the sample's position.
    let tf = raw_messages_on(&bytes, "/tf");
    let (_, transform) = tf.iter().find(|(t, _)| *t == nanos(sample.t)).unwrap();
    let transform = FrameTransform::decode(transform.as_slice()).unwrap();
    assert_eq!(transform.parent_frame_id, "world");
    assert_eq!(transform.child_frame_id, "ode_body");
    assert_eq!(transform.translation.unwrap().z, sample.position()[2]);

    let metadata_names: Vec<&str> = summary
        .metadata_indexes
        .iter()
        .map(|m| m.name.as_str())
        .collect();
    assert_eq!(metadata_names, ["scene", "run.ode"]);
}

#[test]
fn same_run_gives_the_same_mcap_bytes() {
    let scene = whirl_scene(2.0);
    let trajectory = whirl_run(&scene, scene.run.rtol);
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.mcap"), dir.path().join("b.mcap"));
    let run = RecordedRun::ode(&scene, &trajectory);
    mcap_rec::write(&a, &run, record::DEFAULT_LOG_HZ).unwrap();
    mcap_rec::write(&b, &run, record::DEFAULT_LOG_HZ).unwrap();
    assert_eq!(std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
}

/// Stand-in for the engine until it lands: a second ODE run with another tolerance,
/// labelled as the engine's.
fn as_engine(mut trajectory: Trajectory<WhirlSample>) -> Trajectory<WhirlSample> {
    trajectory.solver = Solver::Engine;
    trajectory
}

#[test]
fn engine_beside_ode_gives_both_bodies_and_the_position_error() {
    let scene = whirl_scene(2.0);
    let ode = whirl_run(&scene, 1e-10);
    let engine = as_engine(whirl_run(&scene, 1e-5));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("both.mcap");
    let log_hz = 100.0;
    let run = RecordedRun {
        view: &scene,
        ode: &ode,
        engine: Some(&engine),
    };
    mcap_rec::write(&path, &run, log_hz).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let topics = topics(&read_summary(&bytes));
    for topic in ["/scene/ode", "/scene/engine", "/ode/state", "/engine/state"] {
        assert!(topics.contains_key(topic), "{topic} missing: {topics:?}");
    }
    assert_eq!(topics["/error"].1, "webdyn.PositionError");

    let errors = messages_on(&bytes, "/error");
    let logged = logged_indices(engine.samples.len(), engine.sample_dt, log_hz);
    assert_eq!(errors.len(), logged.len());
    for (_, e) in &errors {
        let k = e["step"].as_u64().unwrap() as usize;
        let (a, b) = (engine.samples[k].position(), ode.samples[k].position());
        let expected =
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
        let logged = e["position_error"].as_f64().unwrap();
        assert!(
            (logged - expected).abs() <= 1e-12 * expected,
            "{logged} vs {expected}"
        );
    }

    // The ODE's body is the ghost: translucent.
    let alpha = |scene: &SceneUpdate| scene.entities[0].spheres[0].color.unwrap().a;
    let scenes = scenes_on(&bytes, "/scene/ode");
    assert!(alpha(&scenes[0]) < 0.5, "ghost alpha {}", alpha(&scenes[0]));
    let engine_scenes = scenes_on(&bytes, "/scene/engine");
    assert_eq!(alpha(&engine_scenes[0]), 1.0);
    let checked = check_as_foxglove_reads_it(&bytes);
    assert_eq!(checked["/error"], errors.len());

    // Messages are in time order across the solvers.
    let times: Vec<u64> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| m.unwrap().log_time)
        .collect();
    assert!(times.windows(2).all(|w| w[0] <= w[1]));
}

#[test]
fn failed_run_leaves_a_finalized_mcap_up_to_the_failure() {
    let scene = whirl_scene(2.0);
    let mut trajectory = whirl_run(&scene, scene.run.rtol);
    trajectory.samples.truncate(700);
    let t_fail = trajectory.samples.last().unwrap().t;
    trajectory.end = RunEnd::Failed {
        t: t_fail,
        reason: "the state became non-finite".into(),
    };
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("failed.mcap");
    mcap_rec::write(&path, &RecordedRun::ode(&scene, &trajectory), 100.0).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let summary = read_summary(&bytes);
    assert_eq!(summary.stats.unwrap().message_end_time, nanos(t_fail));
    let index = summary
        .metadata_indexes
        .iter()
        .find(|m| m.name == "run.ode")
        .unwrap();
    let metadata = mcap::read::metadata(&bytes, index).unwrap();
    assert!(metadata.metadata["end"].starts_with("failed"));
    // Nothing but the file itself is left in the folder.
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1);
}

#[test]
fn shake_and_vibrate_mcaps_carry_strand_tensions() {
    let dir = tempfile::tempdir().unwrap();
    let shake = shake_scene();
    let trajectory = shake_run(&shake);
    let path = dir.path().join("shake.mcap");
    mcap_rec::write(&path, &RecordedRun::ode(&shake, &trajectory), 200.0).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let (_, state) = &messages_on(&bytes, "/ode/state")[3];
    let k = state["step"].as_u64().unwrap() as usize;
    let s = &trajectory.samples[k];
    let p = &shake.params;
    let tension = p.stiffness * (p.strand_length(s.x, s.phi) - p.natural_length);
    assert_eq!(state["tension"]["upper"].as_f64().unwrap(), tension);
    assert_eq!(
        state["energy"].as_f64().unwrap(),
        p.energy(s.x, s.vx, s.phi)
    );

    let vibrate = vibrate_scene();
    let trajectory = vibrate_run(&vibrate);
    let path = dir.path().join("vibrate.mcap");
    mcap_rec::write(&path, &RecordedRun::ode(&vibrate, &trajectory), 200.0).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let scenes = scenes_on(&bytes, "/scene/ode");
    let strands = scenes[0]
        .entities
        .iter()
        .find(|e| e.id == "ode/strands")
        .unwrap();
    // Three strands as a line list: six points, a colour per point.
    assert_eq!(strands.lines[0].points.len(), 6);
    assert_eq!(strands.lines[0].colors.len(), 6);
    check_as_foxglove_reads_it(&bytes);
}

#[test]
fn a_non_finite_value_is_left_out_of_its_state_message() {
    let scene = whirl_scene(1.0);
    let mut trajectory = whirl_run(&scene, scene.run.rtol);
    let last = trajectory.samples.len() - 1;
    let sample = &trajectory.samples[last];
    let columns = WhirlColumns {
        theta_dot: f64::NAN,
        ..*sample.columns()
    };
    trajectory.samples[last] = WhirlSample::new(sample.t, columns);
    trajectory.end = RunEnd::Failed {
        t: trajectory.samples[last].t,
        reason: "the state became non-finite".into(),
    };
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("nan.mcap");
    mcap_rec::write(&path, &RecordedRun::ode(&scene, &trajectory), 100.0).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let states = messages_on(&bytes, "/ode/state");
    let (_, final_state) = states.last().unwrap();
    assert_eq!(final_state["step"].as_u64().unwrap() as usize, last);
    assert!(
        final_state["state"].get("theta_dot").is_none(),
        "{final_state}"
    );
    assert_eq!(
        final_state["state"]["theta"].as_f64().unwrap(),
        trajectory.samples[last].theta()
    );
    let (_, earlier) = &states[states.len() - 2];
    assert!(earlier["state"]["theta_dot"].is_number());
    check_as_foxglove_reads_it(&bytes);
}

#[test]
fn the_parser_rules_refuse_what_foxglove_refuses() {
    // The check must be able to fail: the old state schema's nullable numbers, a missing
    // type, a nested array.
    let nullable = serde_json::json!({
        "type": "object",
        "properties": { "energy": { "type": ["number", "null"] } },
    });
    assert!(foxglove_parser_accepts(&nullable, "s").is_err());
    let untyped = serde_json::json!({ "type": "object", "properties": { "x": {} } });
    assert!(foxglove_parser_accepts(&untyped, "s").is_err());
    let nested = serde_json::json!({
        "type": "object",
        "properties": { "m": { "type": "array", "items": { "type": "array" } } },
    });
    assert!(foxglove_parser_accepts(&nested, "s").is_err());
    let fine = serde_json::json!({
        "type": "object",
        "properties": {
            "t": { "type": "number" },
            "state": { "type": "object", "properties": { "x": { "type": "number" } } },
        },
    });
    foxglove_parser_accepts(&fine, "s").unwrap();
}

/// The value at a Foxglove message path's fields (`state.theta`) in a JSON message.
fn at_path<'a>(message: &'a serde_json::Value, fields: &str) -> Option<&'a serde_json::Value> {
    fields.split('.').try_fold(message, |v, f| v.get(f))
}

/// Check `layout` against the file it is for: every 3D topic is a scene channel, every
/// plotted path names a topic of the file and a number in its messages.
fn check_layout_against(layout: &serde_json::Value, bytes: &[u8]) {
    let topics = topics(&read_summary(bytes));
    let panels = layout["configById"].as_object().unwrap();
    let three_d = &panels["3D!scene"];
    assert_eq!(three_d["followTf"], "world", "display frame");
    for topic in three_d["topics"].as_object().unwrap().keys() {
        assert_eq!(topics[topic].1, "foxglove.SceneUpdate", "{topic}");
    }
    let mut plotted = 0;
    for (id, panel) in panels.iter().filter(|(id, _)| id.starts_with("Plot!")) {
        for path in panel["paths"].as_array().unwrap() {
            let value = path["value"].as_str().unwrap();
            let (topic, fields) = value.split_once('.').unwrap();
            assert!(topics.contains_key(topic), "{id}: {value}");
            let messages = messages_on(bytes, topic);
            let (_, last) = messages.last().unwrap();
            assert!(
                at_path(last, fields).is_some_and(|v| v.is_number()),
                "{id}: {value}"
            );
            plotted += 1;
        }
    }
    assert!(plotted >= 3, "{plotted} plotted series");
}

/// The Foxglove layouts of the three motions' runs, both solvers: panels and plotted paths
/// of that motion's file, the camera framing its scene. (tests/foxglove_layout.rs checks
/// the layouts the commands write, for every solver choice, and the shipped ones.)
#[test]
fn foxglove_layouts_frame_the_scene_and_name_the_files_paths() {
    let dir = tempfile::tempdir().unwrap();
    let check = |command: &str, bytes: &[u8], layout: serde_json::Value, scale: f64| {
        check_layout_against(&layout, bytes);
        let distance = layout["configById"]["3D!scene"]["cameraState"]["distance"]
            .as_f64()
            .unwrap();
        // The camera frames the scene: a few times its size, not Foxglove's 20 m.
        assert!(
            distance > scale && distance < 10.0 * scale,
            "{command}: camera at {distance} m for a scene of {scale} m"
        );
    };

    let whirl = whirl_scene(20.0);
    let ode = whirl_run(&whirl, whirl.run.rtol);
    let engine = as_engine(ode.clone());
    let run = RecordedRun {
        view: &whirl,
        ode: &ode,
        engine: Some(&engine),
    };
    let path = dir.path().join("whirl.mcap");
    mcap_rec::write(&path, &run, 50.0).unwrap();
    let scale = whirl.params.pivot_radius + whirl.params.leg_length;
    check(
        "whirl",
        &std::fs::read(&path).unwrap(),
        mcap_rec::foxglove_layout(&run),
        scale,
    );

    let shake = shake_scene();
    let ode = shake_run(&shake);
    let mut engine = ode.clone();
    engine.solver = Solver::Engine;
    let run = RecordedRun {
        view: &shake,
        ode: &ode,
        engine: Some(&engine),
    };
    let path = dir.path().join("shake.mcap");
    mcap_rec::write(&path, &run, 50.0).unwrap();
    let scale = shake.params.anchor_height;
    check(
        "shake",
        &std::fs::read(&path).unwrap(),
        mcap_rec::foxglove_layout(&run),
        scale,
    );

    let vibrate = vibrate_scene();
    let ode = vibrate_run(&vibrate);
    let mut engine = ode.clone();
    engine.solver = Solver::Engine;
    let run = RecordedRun {
        view: &vibrate,
        ode: &ode,
        engine: Some(&engine),
    };
    let path = dir.path().join("vibrate.mcap");
    mcap_rec::write(&path, &run, 50.0).unwrap();
    let webdyn::model::vibrate::Web::Strands(web) = &vibrate.web else {
        panic!("default vibrate web has strands");
    };
    let scale = web
        .anchors
        .iter()
        .map(|a| a[0].hypot(a[1]))
        .fold(0.0, f64::max);
    check(
        "vibrate",
        &std::fs::read(&path).unwrap(),
        mcap_rec::foxglove_layout(&run),
        scale,
    );
}
