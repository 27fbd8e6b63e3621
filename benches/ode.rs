//! One ODE run of each figure scene at relative tolerance 1e-10 (the shipped scenes'
//! setting), sampled every millisecond: the cost of reproducing each figure.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use webdyn::model::{shake, vibrate, whirl};
use webdyn::scene::{self, Overrides};

fn scene_path(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name)
}

fn figures(c: &mut Criterion) {
    let mut group = c.benchmark_group("ode");
    for name in ["fig2-pump.toml", "fig2-damp.toml"] {
        let s = scene::load_shake(Some(&scene_path(name)), &Overrides::default()).unwrap();
        assert_eq!(s.run.rtol, 1e-10);
        group.bench_function(name.trim_end_matches(".toml"), |b| {
            b.iter(|| shake::solve(black_box(&s.params), &s.initial, s.run.t_end, &s.run.ode()))
        });
    }
    for name in ["fig4a.toml", "fig4b.toml", "fig4c.toml"] {
        let s = scene::load_whirl(Some(&scene_path(name)), &Overrides::default()).unwrap();
        group.bench_function(name.trim_end_matches(".toml"), |b| {
            b.iter(|| {
                whirl::solve(
                    black_box(&s.params),
                    &s.initial,
                    s.run.t_end,
                    &s.run.ode(),
                    whirl::Formulation::Cartesian,
                )
            })
        });
    }
    for name in ["fig5a.toml", "fig5b.toml", "continuum.toml"] {
        let s = scene::load_vibrate(Some(&scene_path(name)), &Overrides::default()).unwrap();
        group.bench_function(name.trim_end_matches(".toml"), |b| {
            b.iter(|| vibrate::solve(black_box(&s.web), &s.initial, s.run.t_end, &s.run.ode()))
        });
    }
    group.finish();
}

criterion_group!(benches, figures);
criterion_main!(benches);
