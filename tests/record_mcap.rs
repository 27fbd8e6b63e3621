//! MCAP recordings read back with the mcap crate's own reader: schemas, channels, message
//! counts and time range match the run; a logged state equals the trajectory's sample;
//! the engine path (ghost, error channel) works; the bytes are deterministic.

mod common;

use common::*;
use std::collections::BTreeMap;
use webdyn::record::{self, RecordedRun, logged_indices, mcap as mcap_rec};
use webdyn::trajectory::{RunEnd, Sample, Solver, Trajectory, WhirlSample};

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

fn messages_on(bytes: &[u8], topic: &str) -> Vec<(u64, serde_json::Value)> {
    mcap::MessageStream::new(bytes)
        .unwrap()
        .map(|m| m.unwrap())
        .filter(|m| m.channel.topic == topic)
        .map(|m| (m.log_time, serde_json::from_slice(&m.data).unwrap()))
        .collect()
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
        ("/scene/fixed", "foxglove.SceneUpdate"),
        ("/scene/ode", "foxglove.SceneUpdate"),
        ("/tf", "foxglove.FrameTransform"),
        ("/ode/state", "webdyn.whirl.State"),
    ];
    assert_eq!(topics.len(), expect.len(), "{topics:?}");
    for (topic, schema) in expect {
        let (_, name, encoding) = &topics[topic];
        assert_eq!(name, schema);
        assert_eq!(encoding, "jsonschema");
    }
    for channel in summary.channels.values() {
        assert_eq!(channel.message_encoding, "json");
    }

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
    assert_eq!(middle["state"]["theta"].as_f64().unwrap(), sample.theta);
    assert_eq!(middle["state"]["x"].as_f64().unwrap(), sample.position[0]);
    let jacobi = scene
        .params
        .jacobi(sample.theta, sample.theta_dot, sample.zeta, sample.zeta_dot);
    assert_eq!(middle["jacobi"].as_f64().unwrap(), jacobi);

    // The body's transform is the sample's position.
    let tf = messages_on(&bytes, "/tf");
    let (_, transform) = tf.iter().find(|(t, _)| *t == nanos(sample.t)).unwrap();
    assert_eq!(transform["child_frame_id"], "ode_body");
    assert_eq!(
        transform["translation"]["z"].as_f64().unwrap(),
        sample.position[2]
    );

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
    let scenes = messages_on(&bytes, "/scene/ode");
    let alpha = scenes[0].1["entities"][0]["spheres"][0]["color"]["a"]
        .as_f64()
        .unwrap();
    assert!(alpha < 0.5, "ghost alpha {alpha}");
    let engine_scenes = messages_on(&bytes, "/scene/engine");
    let alpha = engine_scenes[0].1["entities"][0]["spheres"][0]["color"]["a"]
        .as_f64()
        .unwrap();
    assert_eq!(alpha, 1.0);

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
    let scenes = messages_on(&bytes, "/scene/ode");
    let strands = scenes[0].1["entities"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["id"] == "ode/strands")
        .unwrap();
    // Three strands as a line list: six points, a colour per point.
    assert_eq!(strands["lines"][0]["points"].as_array().unwrap().len(), 6);
    assert_eq!(strands["lines"][0]["colors"].as_array().unwrap().len(), 6);
}
