//! Wall time of each shipped scene, engine (at its default step) beside the ODE.
//!
//! Run: `cargo bench --bench engine -- --warm-up-time 1 --measurement-time 3`.
//! Medians are in target/criterion/<scene>/<solver>/new/estimates.json; steps per second
//! and the real-time factor follow from the scene's simulated time and step
//! (docs/validation.md has the table).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use webdyn::engine::{EngineSettings, defaults, shake, vibrate, whirl};
use webdyn::model::vibrate::Web;
use webdyn::model::{shake as shake_model, vibrate as vibrate_model, whirl as whirl_model};
use webdyn::scene::{self, Overrides};

fn scene_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name)
}

fn benches(c: &mut Criterion) {
    let none = Overrides::default();
    for name in ["fig2-pump", "fig2-damp"] {
        let s = scene::load_shake(Some(&scene_file(&format!("{name}.toml"))), &none).unwrap();
        let mut group = c.benchmark_group(name);
        group.sample_size(10);
        group.bench_function("engine", |b| {
            b.iter(|| {
                shake::run(
                    black_box(&s.params),
                    &s.initial,
                    s.run.t_end,
                    s.run.sample_dt,
                    &EngineSettings::new(defaults::SHAKE_DT),
                )
            })
        });
        group.bench_function("ode", |b| {
            b.iter(|| {
                shake_model::solve(black_box(&s.params), &s.initial, s.run.t_end, &s.run.ode())
            })
        });
        group.finish();
    }
    for name in ["fig4a", "fig4b", "fig4c"] {
        let s = scene::load_whirl(Some(&scene_file(&format!("{name}.toml"))), &none).unwrap();
        let mut group = c.benchmark_group(name);
        group.sample_size(10);
        group.bench_function("engine", |b| {
            b.iter(|| {
                whirl::run(
                    black_box(&s.params),
                    &s.initial,
                    s.run.t_end,
                    s.run.sample_dt,
                    &EngineSettings::new(defaults::WHIRL_DT),
                )
            })
        });
        group.bench_function("ode", |b| {
            b.iter(|| {
                whirl_model::solve(
                    black_box(&s.params),
                    &s.initial,
                    s.run.t_end,
                    &s.run.ode(),
                    whirl_model::Formulation::Cartesian,
                )
            })
        });
        group.finish();
    }
    for name in ["fig5a", "fig5b"] {
        let s = scene::load_vibrate(Some(&scene_file(&format!("{name}.toml"))), &none).unwrap();
        let Web::Strands(web) = s.web.clone() else {
            unreachable!("Figure 5 is a strand web")
        };
        let mut group = c.benchmark_group(name);
        group.sample_size(10);
        group.bench_function("engine", |b| {
            b.iter(|| {
                vibrate::run(
                    black_box(&web),
                    &s.initial,
                    s.run.t_end,
                    s.run.sample_dt,
                    &EngineSettings::new(defaults::VIBRATE_DT),
                )
            })
        });
        group.bench_function("ode", |b| {
            b.iter(|| {
                vibrate_model::solve(black_box(&s.web), &s.initial, s.run.t_end, &s.run.ode())
            })
        });
        group.finish();
    }
}

criterion_group!(engine, benches);
criterion_main!(engine);
