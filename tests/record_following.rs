//! Recordings written while the engine runs (the CLI's way: the recorders follow the
//! engine's samples as they are made, `motion::run_following`) are the recordings of the
//! finished run: the MCAP byte for byte, the .rrd chunk for chunk (its ids are random, so
//! not its bytes). Each motion with an engine, so the strands' colours, the shake's legs
//! and the whirl's pivot are all covered.

mod common;

use common::*;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::external::re_log_types::LogMsg;
use rerun::log::Chunk;
use std::path::Path;
use webdyn::motion::{self, Motion, SolverChoice};
use webdyn::record::rerun::Live;
use webdyn::record::{self, FollowedRun, RecordOptions, RecordedRun};

/// (entity, rows, first and last `sim_time` in ns) of every recording chunk, sorted.
fn chunk_layout(path: &Path) -> Vec<(String, usize, i64, i64)> {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut layout: Vec<(String, usize, i64, i64)> = DecoderApp::decode_eager(file)
        .unwrap()
        .filter_map(|msg| match msg.unwrap() {
            LogMsg::ArrowMsg(store, arrow) if store.is_recording() => {
                let chunk = Chunk::from_arrow_msg(&arrow).unwrap();
                let times = chunk
                    .timelines()
                    .get(&"sim_time".into())
                    .map(|t| t.times_raw().to_vec())
                    .unwrap_or_default();
                Some((
                    chunk.entity_path().to_string(),
                    chunk.num_rows(),
                    times.first().copied().unwrap_or(-1),
                    times.last().copied().unwrap_or(-1),
                ))
            }
            _ => None,
        })
        .collect();
    layout.sort();
    layout
}

fn options(dir: &Path, name: &str) -> RecordOptions {
    RecordOptions {
        rrd: Some(dir.join(format!("{name}.rrd"))),
        mcap: Some(dir.join(format!("{name}.mcap"))),
        live: Live::None,
        log_hz: record::DEFAULT_LOG_HZ,
        realtime: false,
    }
}

fn check_following_equals_after<M: Motion>(scene: &M) {
    let dir = tempfile::tempdir().unwrap();
    let following = options(dir.path(), "following");
    let (runs, recorded) = motion::run_following(scene, SolverChoice::Both, |reference, engine| {
        assert!(engine.is_some(), "both solvers ran: the engine is followed");
        record::record_following(&FollowedRun::new(scene, reference, engine), &following)
    });
    recorded.expect("a reference trajectory").unwrap();
    let (ode, engine) = (runs.ode.unwrap(), runs.engine.unwrap());
    assert!(
        engine.trajectory.samples.len() > 1000,
        "a run of many feed batches"
    );

    let after = options(dir.path(), "after");
    let finished = RecordedRun {
        view: scene,
        ode: &ode.trajectory,
        engine: Some(&engine.trajectory),
    };
    record::record(&finished, &after).unwrap();

    let read = |p: &Option<std::path::PathBuf>| std::fs::read(p.as_ref().unwrap()).unwrap();
    let (a, b) = (read(&following.mcap), read(&after.mcap));
    assert!(a.len() > 10_000);
    assert!(a == b, "{}: the MCAPs differ", M::COMMAND);
    let layout = chunk_layout(following.rrd.as_ref().unwrap());
    assert!(layout.iter().any(|c| c.0 == "/world/engine/body"));
    assert!(layout.iter().any(|c| c.0 == "/plots/error/position"));
    assert_eq!(
        layout,
        chunk_layout(after.rrd.as_ref().unwrap()),
        "{}: the .rrd chunks differ",
        M::COMMAND
    );
}

#[test]
fn the_whirl_recorded_while_the_engine_runs_is_the_finished_runs_recording() {
    check_following_equals_after(&whirl_scene(3.0));
}

#[test]
fn the_shake_recorded_while_the_engine_runs_is_the_finished_runs_recording() {
    let mut scene = shake_scene();
    scene.run.t_end = 2.0;
    check_following_equals_after(&scene);
}

#[test]
fn the_vibrate_web_recorded_while_the_engine_runs_is_the_finished_runs_recording() {
    let mut scene = vibrate_scene();
    scene.run.t_end = 2.0;
    check_following_equals_after(&scene);
}
