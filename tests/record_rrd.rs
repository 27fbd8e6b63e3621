//! .rrd recordings read back with Rerun's own decoder (`re_log_encoding` through the
//! `rerun` crate's `rrd` feature): the entities are there, on the `sim_time` and `step`
//! timelines, and a logged value equals the trajectory's.

mod common;

use common::*;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::external::re_log_types::LogMsg;
use rerun::log::Chunk;
use std::collections::BTreeSet;
use std::path::Path;
use webdyn::record::rerun::{self as rrd, Live};
use webdyn::record::{RecordedRun, logged_indices};
use webdyn::trajectory::Solver;

fn read_chunks(path: &Path) -> Vec<Chunk> {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    DecoderApp::decode_eager(file)
        .unwrap()
        .filter_map(|msg| match msg.unwrap() {
            LogMsg::ArrowMsg(store, arrow) if store.is_recording() => {
                Some(Chunk::from_arrow_msg(&arrow).unwrap())
            }
            _ => None,
        })
        .collect()
}

fn entity_paths(chunks: &[Chunk]) -> BTreeSet<String> {
    chunks.iter().map(|c| c.entity_path().to_string()).collect()
}

/// Every (sim_time ns, scalar) logged at `entity`: its first instance.
fn scalars(chunks: &[Chunk], entity: &str) -> Vec<(i64, f64)> {
    instances(chunks, entity)
        .into_iter()
        .map(|(time, values)| (time, values[0]))
        .collect()
}

/// Every instance of an entity's scalars per `sim_time`, in time order.
fn instances(chunks: &[Chunk], entity: &str) -> Vec<(i64, Vec<f64>)> {
    let component = rerun::Scalars::descriptor_scalars().component;
    let mut values = Vec::new();
    for chunk in chunks
        .iter()
        .filter(|c| c.entity_path().to_string() == entity)
    {
        let times = chunk.iter_component_indices("sim_time".into(), component);
        let data = chunk.iter_component::<rerun::components::Scalar>(component);
        for ((time, _), batch) in times.zip(data) {
            values.push((time.as_i64(), batch.iter().map(|v| v.0.0).collect()));
        }
    }
    values.sort_by_key(|v| v.0);
    values
}

#[test]
fn whirl_rrd_holds_the_scene_plots_and_the_trajectory_values() {
    let scene = whirl_scene(3.0);
    let trajectory = whirl_run(&scene, scene.run.rtol);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("whirl.rrd");
    let log_hz = 50.0;
    rrd::write(
        Some(&path),
        &Live::None,
        &RecordedRun::ode(&scene, &trajectory),
        log_hz,
    )
    .unwrap();
    let chunks = read_chunks(&path);
    let paths = entity_paths(&chunks);
    for expected in [
        "/world",
        "/world/pivot_circle",
        "/world/ode/body",
        "/world/ode/legs",
        "/world/ode/pivot",
        "/world/ode/trail",
        "/plots/ode/state/theta",
        "/plots/ode/state/zeta",
        "/plots/ode/state/theta_dot",
        "/plots/ode/jacobi",
        "/parameters",
        "/run/ode/end",
    ] {
        assert!(
            paths.contains(expected),
            "{expected} missing from {paths:?}"
        );
    }
    for chunk in chunks.iter().filter(|c| !c.is_static()) {
        let timelines: BTreeSet<String> = chunk.timelines().keys().map(|t| t.to_string()).collect();
        assert_eq!(
            timelines,
            BTreeSet::from(["sim_time".to_string(), "step".to_string()]),
            "{}",
            chunk.entity_path()
        );
    }

    let logged = logged_indices(trajectory.samples.len(), trajectory.sample_dt, log_hz);
    let theta = scalars(&chunks, "/plots/ode/state/theta");
    assert_eq!(theta.len(), logged.len());
    for ((time, value), &k) in theta.iter().zip(&logged) {
        let sample = &trajectory.samples[k];
        assert_eq!(*time as u64, nanos(sample.t));
        assert_eq!(*value, sample.theta());
    }
    let body_frames = chunks
        .iter()
        .filter(|c| c.entity_path().to_string() == "/world/ode/body" && !c.is_static())
        .map(|c| c.num_rows())
        .sum::<usize>();
    assert_eq!(body_frames, logged.len());
    // Only the file is left: the temporary name was renamed away.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn engine_beside_ode_in_rrd_has_ghost_and_error_series() {
    let scene = whirl_scene(1.0);
    let ode = whirl_run(&scene, 1e-10);
    let mut engine = whirl_run(&scene, 1e-5);
    engine.solver = Solver::Engine;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("both.rrd");
    let run = RecordedRun {
        view: &scene,
        ode: &ode,
        engine: Some(&engine),
    };
    rrd::write(Some(&path), &Live::None, &run, 100.0).unwrap();
    let chunks = read_chunks(&path);
    let paths = entity_paths(&chunks);
    for expected in [
        "/world/ode/body",
        "/world/engine/body",
        "/plots/engine/state/theta",
        "/plots/error/position",
    ] {
        assert!(
            paths.contains(expected),
            "{expected} missing from {paths:?}"
        );
    }
    let error = scalars(&chunks, "/plots/error/position");
    assert!(!error.is_empty());
    assert!(error.iter().all(|(_, e)| *e >= 0.0 && *e < 1e-3));
}

#[test]
fn shake_and_vibrate_rrds_hold_strands_and_tensions() {
    let dir = tempfile::tempdir().unwrap();
    let shake = shake_scene();
    let trajectory = shake_run(&shake);
    let path = dir.path().join("shake.rrd");
    rrd::write(
        Some(&path),
        &Live::None,
        &RecordedRun::ode(&shake, &trajectory),
        200.0,
    )
    .unwrap();
    let chunks = read_chunks(&path);
    let paths = entity_paths(&chunks);
    for expected in [
        "/world/web/anchors",
        "/world/ode/strands",
        "/world/ode/legs",
        "/plots/ode/tension",
        "/plots/ode/energy",
    ] {
        assert!(
            paths.contains(expected),
            "{expected} missing from {paths:?}"
        );
    }
    let p = &shake.params;
    let s = &trajectory.samples[0];
    let energy = scalars(&chunks, "/plots/ode/energy");
    assert_eq!(energy[0].1, p.energy(s.x, s.vx, s.phi));

    let vibrate = vibrate_scene();
    let trajectory = vibrate_run(&vibrate);
    let path = dir.path().join("vibrate.rrd");
    rrd::write(
        Some(&path),
        &Live::None,
        &RecordedRun::ode(&vibrate, &trajectory),
        200.0,
    )
    .unwrap();
    let chunks = read_chunks(&path);
    // The tensions are one entity with an instance per strand, in strand order.
    let tension = instances(&chunks, "/plots/ode/tension");
    let webdyn::model::vibrate::Web::Strands(web) = &vibrate.web else {
        panic!("default vibrate web has strands");
    };
    let s = &trajectory.samples[0];
    assert_eq!(tension[0].1.len(), web.strand_count());
    for (j, value) in tension[0].1.iter().enumerate() {
        assert_eq!(*value, web.tension(j, s.x, s.y), "strand {j}");
    }
}

#[test]
fn failed_run_leaves_a_finalized_rrd_up_to_the_failure() {
    let scene = whirl_scene(2.0);
    let mut trajectory = whirl_run(&scene, scene.run.rtol);
    trajectory.samples.truncate(700);
    let t_fail = trajectory.samples.last().unwrap().t;
    trajectory.end = webdyn::trajectory::RunEnd::Failed {
        t: t_fail,
        reason: "the state became non-finite".into(),
    };
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("failed.rrd");
    rrd::write(
        Some(&path),
        &Live::None,
        &RecordedRun::ode(&scene, &trajectory),
        100.0,
    )
    .unwrap();
    let chunks = read_chunks(&path);
    let theta = scalars(&chunks, "/plots/ode/state/theta");
    assert_eq!(theta.last().unwrap().0 as u64, nanos(t_fail));
    assert!(entity_paths(&chunks).contains("/run/ode/end"));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

/// The default blueprint is in the file before the recording, as the Python SDK's
/// `rr.save(path, default_blueprint=…)` writes it: sent after the recording (what
/// `RecordingStreamBuilder::with_default_blueprint` does), the viewer had already laid the
/// recording out heuristically and kept that (tests/python/test_viewer.py shows it).
#[test]
fn blueprint_store_and_its_activation_come_before_the_recording() {
    let scene = whirl_scene(1.0);
    let trajectory = whirl_run(&scene, scene.run.rtol);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("whirl.rrd");
    rrd::write(
        Some(&path),
        &Live::None,
        &RecordedRun::ode(&scene, &trajectory),
        50.0,
    )
    .unwrap();
    let file = std::io::BufReader::new(std::fs::File::open(&path).unwrap());
    let messages: Vec<LogMsg> = DecoderApp::decode_eager(file)
        .unwrap()
        .map(|m| m.unwrap())
        .collect();
    let first_recording = messages
        .iter()
        .position(|m| !m.store_id().is_blueprint())
        .expect("a recording");
    assert!(
        matches!(&messages[first_recording], LogMsg::SetStoreInfo(_)),
        "the recording starts with its store info"
    );
    assert!(
        messages[first_recording..]
            .iter()
            .all(|m| !m.store_id().is_blueprint()),
        "no blueprint message after the recording started"
    );
    let before = &messages[..first_recording];
    assert!(matches!(before.first(), Some(LogMsg::SetStoreInfo(_))));
    assert!(before.iter().any(|m| matches!(m, LogMsg::ArrowMsg(..))));
    let Some(LogMsg::BlueprintActivationCommand(activation)) = before.last() else {
        panic!(
            "the blueprint ends with its activation command: {:?}",
            before.last()
        );
    };
    assert!(activation.make_default, "a default blueprint");
    assert_eq!(&activation.blueprint_id, before[0].store_id());
    // The recording of the same application.
    assert_eq!(
        messages[first_recording].store_id().application_id(),
        before[0].store_id().application_id()
    );
}
