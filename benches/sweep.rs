//! The sweep machinery: throughput of ODE points at 1 and 2 worker threads (points are
//! independent, so 2 cores should give close to 2×), and the per-point overhead of the
//! machinery (scene text, TOML parse and validation, measures, the row) beside the point's
//! own run through the pipeline. Both variants of each comparison run in the same
//! invocation, since these machines are noisy.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use webdyn::motion::{self, Motion, SolverChoice, measure};
use webdyn::scene::WhirlScene;
use webdyn::sweep::{self, Existing, Options, Shard};

/// 32 whirl points of 20 s each (Figure 4's duration and start) over a range of ω: points
/// of a few milliseconds, as in the report's whirl-contact sweep.
fn spec(dir: &Path) -> PathBuf {
    let path = dir.join("bench.toml");
    std::fs::write(
        &path,
        "motion = \"whirl\"\nsolver = \"ode\"\noutcomes = [\"z_max_m\", \"touches_web\", \"theta_max_rad\"]\n\
         [base.run]\nt_end = 20.0\n[axes]\n\"whirl.omega\" = { from = 5.0, to = 13.0, n = 32 }\n",
    )
    .unwrap();
    path
}

fn benches(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let spec = sweep::load(&spec(dir.path())).unwrap();
    let out = dir.path().join("out.csv");
    let mut group = c.benchmark_group("sweep-32-whirl-points");
    group.sample_size(10);
    for threads in [1, 2] {
        group.bench_function(format!("threads-{threads}"), |b| {
            b.iter(|| {
                sweep::run(
                    black_box(&spec),
                    &Options {
                        out: out.clone(),
                        format: sweep::Format::Csv,
                        shard: Shard::WHOLE,
                        existing: Existing::Replace,
                        threads: Some(threads),
                        progress: false,
                    },
                )
                .unwrap()
            })
        });
    }
    group.finish();

    // One point: the pipeline alone against the sweep's evaluation of the same point.
    let measures = sweep::check_outcomes::<WhirlScene>(&spec).unwrap();
    let scene = WhirlScene::load_text(&spec.path, &spec.scene_text(16).unwrap()).unwrap();
    let mut group = c.benchmark_group("sweep-point-overhead");
    group.bench_function("pipeline-only", |b| {
        b.iter(|| motion::run(black_box(&scene), SolverChoice::Ode))
    });
    group.bench_function("sweep-point", |b| {
        b.iter(|| sweep::evaluate::<WhirlScene>(black_box(&spec), &measures, 16))
    });
    group.bench_function("machinery-only", |b| {
        // Everything the sweep adds around the run: text, parse, validation, measures.
        let runs = motion::run(&scene, SolverChoice::Ode);
        let floats = spec.float_axes(WhirlScene::load_text);
        b.iter(|| {
            let text = spec.scene_text(black_box(16)).unwrap();
            let s = WhirlScene::load_text(&spec.path, &text).unwrap();
            let m: Vec<measure::Measure> = measures
                .iter()
                .map(|m| measure::measure(&s, m, &runs))
                .collect();
            webdyn::sweep::table::row(16, &spec.values(16), &floats, &Ok(m), measures.len())
        })
    });
    group.finish();
}

criterion_group!(sweep_benches, benches);
criterion_main!(sweep_benches);
