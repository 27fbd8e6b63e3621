//! What recording adds to the default whirl command (`whirl --omega 9`), measured in pairs:
//! each round runs the two solvers alone, then with the recorders following the engine
//! (as the command does), then with the recording after the run (as before), so the three
//! see the same machine; the medians of the per-round ratios are robust to the slow drifts
//! of a shared machine that separate criterion's groups (`benches/record.rs`,
//! `whirl-command`, measures the same three one after another).
//!
//! `cargo run --release --example recording_overhead [-- ROUNDS]` (default 40).

use std::time::Instant;
use webdyn::motion::{self, Motion, SolverChoice};
use webdyn::record::{self, FollowedRun, RecordOptions, RecordedRun, rerun::Live};
use webdyn::scene::{Overrides, WhirlScene};

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .map_or(40, |a| a.parse().expect("ROUNDS is a count"));
    let scene = WhirlScene::load(None, &Overrides::default()).expect("the default scene");
    let dir = tempfile_dir();
    let options = RecordOptions {
        rrd: Some(dir.join("run.rrd")),
        mcap: Some(dir.join("run.mcap")),
        live: Live::None,
        log_hz: record::DEFAULT_LOG_HZ,
        realtime: false,
    };
    let time = |f: &mut dyn FnMut()| {
        let start = Instant::now();
        f();
        start.elapsed().as_secs_f64() * 1e3
    };
    let (mut plain, mut following, mut after) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..rounds {
        plain.push(time(&mut || {
            motion::run(&scene, SolverChoice::Both);
        }));
        following.push(time(&mut || {
            let (_, recorded) =
                motion::run_following(&scene, SolverChoice::Both, |reference, engine| {
                    record::record_following(&FollowedRun::new(&scene, reference, engine), &options)
                });
            recorded.expect("a reference").expect("recorded");
        }));
        after.push(time(&mut || {
            let runs = motion::run(&scene, SolverChoice::Both);
            let (ode, engine) = (runs.ode.expect("ode"), runs.engine.expect("engine"));
            let run = RecordedRun {
                view: &scene,
                ode: &ode.trajectory,
                engine: Some(&engine.trajectory),
            };
            record::record(&run, &options).expect("recorded");
        }));
    }
    let ratio = |other: &[f64]| median(plain.iter().zip(other).map(|(p, o)| o / p).collect());
    let (rf, ra) = (ratio(&following), ratio(&after));
    println!(
        "{rounds} rounds, medians: run {:.1} ms; run + recordings following the engine {:.1} ms \
         (paired ratio {rf:.3}: +{:.0} %); run, then recordings {:.1} ms (paired ratio {ra:.3}: +{:.0} %)",
        median(plain.clone()),
        median(following.clone()),
        100.0 * (rf - 1.0),
        median(after.clone()),
        100.0 * (ra - 1.0),
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A fresh folder for the two files (examples have no dev-dependencies' tempfile).
fn tempfile_dir() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("webdyn-overhead-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    dir
}
