//! What recording costs: each default run (shake, whirl, vibrate) solved alone, solved and
//! written to MCAP, to .rrd, and to both (what a plain command does), at the default
//! `--log-hz`. Prints the files' sizes first. `cargo bench --bench record`.

#[path = "../tests/common/mod.rs"]
mod common;

use common::*;
use criterion::{Criterion, criterion_group, criterion_main};
use std::path::Path;
use std::time::Duration;
use webdyn::record::rerun::{self as rrd, Live};
use webdyn::record::{self, DEFAULT_LOG_HZ, RecordOptions, RecordedRun, mcap};
use webdyn::trajectory::{Sample, Trajectory};

/// Both files as a plain command writes them (`record::record`: the two in parallel).
fn both<S: Sample>(run: &RecordedRun<S>, dir: &Path) {
    let options = RecordOptions {
        rrd: Some(dir.join("run.rrd")),
        mcap: Some(dir.join("run.mcap")),
        live: Live::None,
        log_hz: DEFAULT_LOG_HZ,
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

fn record(c: &mut Criterion) {
    let shake = shake_scene();
    bench_motion(c, "shake", &shake, &|| shake_run(&shake));
    let whirl = whirl_scene(20.0);
    bench_motion(c, "whirl", &whirl, &|| whirl_run(&whirl, whirl.run.rtol));
    let vibrate = vibrate_scene();
    bench_motion(c, "vibrate", &vibrate, &|| vibrate_run(&vibrate));
}

criterion_group!(benches, record);
criterion_main!(benches);
