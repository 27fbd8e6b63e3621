//! What recording costs: each default run (shake, whirl, vibrate) solved alone, solved and
//! written to MCAP, to .rrd, and to both (what a plain command does), at the default
//! `--log-hz`. Prints the files' sizes first. `cargo bench --bench record`.
//!
//! `whirl-command` is the default `whirl` command's work beside its recording: the ODE
//! and the engine (rapier) runs of the 20 s scene, both drawn into both files, the engine
//! solid and the ODE as its ghost — the share the recording takes of a plain run.

#[path = "../tests/common/mod.rs"]
mod common;

use common::*;
use criterion::{Criterion, criterion_group, criterion_main};
use std::path::Path;
use std::time::Duration;
use webdyn::motion::{self, SolverChoice};
use webdyn::record::rerun::{self as rrd, Live};
use webdyn::record::{self, DEFAULT_LOG_HZ, FollowedRun, RecordOptions, RecordedRun, mcap};
use webdyn::trajectory::{Sample, Trajectory};

/// Both files as a plain command writes them (`record::record`: the two in parallel).
fn both<S: Sample>(run: &RecordedRun<S>, dir: &Path) {
    let options = RecordOptions {
        rrd: Some(dir.join("run.rrd")),
        mcap: Some(dir.join("run.mcap")),
        live: Live::None,
        log_hz: DEFAULT_LOG_HZ,
        realtime: false,
    };
    record::record(run, &options).unwrap();
}

fn bench_motion<S: Sample>(
    c: &mut Criterion,
    name: &str,
    view: &dyn webdyn::record::view::View<S>,
    solve: &dyn Fn() -> Trajectory<S>,
) {
    let dir = tempfile::tempdir().unwrap();
    let trajectory = solve();
    both(&RecordedRun::ode(view, &trajectory), dir.path());
    let size = |f: &str| std::fs::metadata(dir.path().join(f)).unwrap().len();
    eprintln!(
        "{name}: {} samples, .rrd {} bytes, .mcap {} bytes",
        trajectory.samples.len(),
        size("run.rrd"),
        size("run.mcap")
    );

    let mut group = c.benchmark_group(name);
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4));
    group.bench_function("solve", |b| b.iter(solve));
    group.bench_function("solve+mcap", |b| {
        b.iter(|| {
            let t = solve();
            mcap::write(
                &dir.path().join("run.mcap"),
                &RecordedRun::ode(view, &t),
                DEFAULT_LOG_HZ,
            )
            .unwrap();
        })
    });
    group.bench_function("solve+rrd", |b| {
        b.iter(|| {
            let t = solve();
            rrd::write(
                Some(&dir.path().join("run.rrd")),
                &Live::None,
                &RecordedRun::ode(view, &t),
                DEFAULT_LOG_HZ,
            )
            .unwrap();
        })
    });
    group.bench_function("solve+both", |b| {
        b.iter(|| {
            let t = solve();
            both(&RecordedRun::ode(view, &t), dir.path());
        })
    });
    group.finish();
}

/// The default whirl command's work (`whirl --omega 9`: the ODE and the engine of the 20 s
/// scene at once, as `motion::run` runs them), alone and recorded: the way the command
/// records (`run+record`: the recorders follow the engine while it runs,
/// `motion::run_following`) beside recording after the run (`run-then-record`, the way
/// before), then the recording alone of the finished trajectories.
fn bench_whirl_command(c: &mut Criterion) {
    let scene = whirl_scene(20.0);
    let dir = tempfile::tempdir().unwrap();
    let options = RecordOptions {
        rrd: Some(dir.path().join("run.rrd")),
        mcap: Some(dir.path().join("run.mcap")),
        live: Live::None,
        log_hz: DEFAULT_LOG_HZ,
        realtime: false,
    };
    let runs = motion::run(&scene, SolverChoice::Both);
    let (ode, engine) = (
        runs.ode.unwrap().trajectory,
        runs.engine.unwrap().trajectory,
    );
    let run = RecordedRun {
        view: &scene,
        ode: &ode,
        engine: Some(&engine),
    };
    both(&run, dir.path());
    let size = |f: &str| std::fs::metadata(dir.path().join(f)).unwrap().len();
    eprintln!(
        "whirl-command: .rrd {} bytes, .mcap {} bytes",
        size("run.rrd"),
        size("run.mcap")
    );
    let mut group = c.benchmark_group("whirl-command");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(8));
    group.bench_function("run", |b| {
        b.iter(|| motion::run(&scene, SolverChoice::Both))
    });
    group.bench_function("run+record", |b| {
        b.iter(|| {
            let (_, recorded) =
                motion::run_following(&scene, SolverChoice::Both, |reference, engine| {
                    record::record_following(&FollowedRun::new(&scene, reference, engine), &options)
                });
            recorded.unwrap().unwrap();
        })
    });
    group.bench_function("run-then-record", |b| {
        b.iter(|| {
            let runs = motion::run(&scene, SolverChoice::Both);
            let (ode, engine) = (runs.ode.unwrap(), runs.engine.unwrap());
            both(
                &RecordedRun {
                    view: &scene,
                    ode: &ode.trajectory,
                    engine: Some(&engine.trajectory),
                },
                dir.path(),
            );
        })
    });
    // The recording alone, of the same two trajectories.
    group.bench_function("record", |b| b.iter(|| both(&run, dir.path())));
    group.bench_function("record-mcap", |b| {
        b.iter(|| mcap::write(&dir.path().join("run.mcap"), &run, DEFAULT_LOG_HZ).unwrap())
    });
    group.bench_function("record-rrd", |b| {
        b.iter(|| {
            rrd::write(
                Some(&dir.path().join("run.rrd")),
                &Live::None,
                &run,
                DEFAULT_LOG_HZ,
            )
            .unwrap()
        })
    });
    group.finish();
}

fn record(c: &mut Criterion) {
    bench_whirl_command(c);
    let shake = shake_scene();
    bench_motion(c, "shake", &shake, &|| shake_run(&shake));
    let whirl = whirl_scene(20.0);
    bench_motion(c, "whirl", &whirl, &|| whirl_run(&whirl, whirl.run.rtol));
    let vibrate = vibrate_scene();
    bench_motion(c, "vibrate", &vibrate, &|| vibrate_run(&vibrate));
}

criterion_group!(benches, record);
criterion_main!(benches);
