//! The whole web's cost per segment-step (issue 19, item 7): the rapier engine
//! (`engine::network`) and the reference integrator (`model::network::dynamics`, velocity
//! Verlet) on the default orb web (16 radials × 19 rings, hub, frame, moorings, the spider a
//! point mass at the hub, gravity in the plane) at 4, 8 and 16 segments per thread (2,624,
//! 5,248 and 10,496 segments), from the loaded equilibrium with the spider 1 mm out of the
//! plane, each solver at its default step.
//!
//! Each size is measured at two lengths, one step and N steps, both through the solver's
//! public `solve`/`run` (the engine's world built inside), so that
//! (t_N − t_1)/((N − 1) × segments) is the cost of one segment-step with the setup cancelled
//! (docs/benchmarks.md, "The whole web"). rapier's `parallel` feature: build this bench
//! again with `--features parallel` in the same session and compare (docs/benchmarks.md).
//!
//! Timed in wall time, and with `--cpu` in the process's CPU time (every thread's): on the
//! shared 2-core machine the wall time of a run grows with the others' load, its CPU time
//! much less; with rapier's `parallel` feature the CPU time adds up both threads' work, so
//! it shows the parallel overhead and the wall time any gain.
//!
//! `cargo bench --bench network_step [-- [--cpu] FILTER]`.

use criterion::measurement::{Measurement, ValueFormatter};
use criterion::{Criterion, Throughput};
use nalgebra::Vector3;
use std::hint::black_box;
use std::time::Duration;
use webdyn::engine::EngineSettings;
use webdyn::model::VERLET_STABILITY_LIMIT;
use webdyn::model::network::dynamics::{self, ENGINE_STEP_FRACTION, REFERENCE_STEP_FRACTION};
use webdyn::model::network::{
    BeadModel, Discretization, OrbWeb, Spider, StaticsOptions, equilibrium,
};

/// Segments per thread of the sizes measured.
const SIZES: [usize; 3] = [4, 8, 16];

/// Segment-steps per criterion iteration of the reference and the engine (the engine's
/// segment-step costs ~10 times the reference's), so that each iteration takes ~0.2 s.
const REFERENCE_WORK: usize = 2_000_000;
const ENGINE_WORK: usize = 400_000;

/// The process's CPU time (`CLOCK_PROCESS_CPUTIME_ID`, all threads) as criterion's
/// measurement, in ns.
struct CpuTime;

fn cpu_now() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes the timespec it is given and nothing else.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) };
    t.tv_sec as f64 * 1e9 + t.tv_nsec as f64
}

impl Measurement for CpuTime {
    type Intermediate = f64;
    type Value = f64;
    fn start(&self) -> f64 {
        cpu_now()
    }
    fn end(&self, start: f64) -> f64 {
        cpu_now() - start
    }
    fn add(&self, a: &f64, b: &f64) -> f64 {
        a + b
    }
    fn zero(&self) -> f64 {
        0.0
    }
    fn to_f64(&self, v: &f64) -> f64 {
        *v
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &CpuFormatter
    }
}

/// CPU times in ms (every time measured here is ms to s).
struct CpuFormatter;

impl ValueFormatter for CpuFormatter {
    fn scale_values(&self, _typical: f64, values: &mut [f64]) -> &'static str {
        for v in values {
            *v *= 1e-6;
        }
        "ms CPU"
    }
    fn scale_throughputs(
        &self,
        _typical: f64,
        _t: &Throughput,
        _values: &mut [f64],
    ) -> &'static str {
        "per ns CPU"
    }
    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "ns"
    }
}

/// A web, its start and both solvers' default steps.
struct Case {
    model: BeadModel,
    start: dynamics::State,
    ode_dt: f64,
    engine_dt: f64,
}

fn case(segments: usize) -> Case {
    let generated = OrbWeb::default().generate().expect("the default orb web");
    let spider = Spider::PointMass {
        node: generated.hub[0],
        mass: webdyn::model::paper::SPIDER_MASS,
    };
    let model = BeadModel::new(
        &generated.web,
        Some(spider),
        Discretization::Segments(segments),
        Vector3::new(0.0, -9.81, 0.0),
    )
    .expect("a valid web");
    let eq = equilibrium(&model, &model.reference(), &StaticsOptions::default())
        .expect("statics converges");
    let mut start = dynamics::State::at_rest(&model, eq.config);
    dynamics::displace_spider(
        &model,
        &mut start,
        Vector3::new(0.0, 0.0, 1e-3),
        Vector3::zeros(),
    );
    let limit = VERLET_STABILITY_LIMIT / dynamics::fastest_rate(&model, &start.config);
    Case {
        model,
        start,
        ode_dt: REFERENCE_STEP_FRACTION * limit,
        engine_dt: ENGINE_STEP_FRACTION * limit,
    }
}

/// `steps` steps of `solver` ("reference" or "engine"), sampled only at the start and the
/// end (one sample interval of exactly `steps` steps).
fn run(c: &Case, solver: &str, steps: usize) -> usize {
    match solver {
        "reference" => {
            let t_end = steps as f64 * c.ode_dt;
            let o = dynamics::solve(&c.model, black_box(&c.start), t_end, t_end, c.ode_dt);
            black_box(o.trajectory.samples.last().map(|s| s.position));
            o.stats.steps
        }
        _ => {
            let t_end = steps as f64 * c.engine_dt;
            let settings = EngineSettings::new(c.engine_dt);
            let o = webdyn::engine::network::run_feeding(
                &c.model,
                black_box(&c.start),
                t_end,
                t_end,
                &settings,
                None,
            );
            black_box(o.trajectory.samples.last().map(|s| s.position));
            o.stats.steps
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let filter = args
        .iter()
        .find(|a| !a.starts_with('-'))
        .cloned()
        .unwrap_or_default();
    if args.iter().any(|a| a == "--cpu") {
        let mut c = configure(Criterion::default().with_measurement(CpuTime));
        benches(&mut c, "cpu", &filter);
        c.final_summary();
    } else {
        let mut c = configure(Criterion::default());
        benches(&mut c, "wall", &filter);
        c.final_summary();
    }
}

/// Short criterion runs: 10 samples, 2 s each (the machine is shared).
fn configure<M: Measurement>(c: Criterion<M>) -> Criterion<M> {
    c.sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2))
        .without_plots()
}

/// Every size, both solvers, one step and N, timed with `c`'s measurement (`clock`).
fn benches<M: Measurement + 'static>(c: &mut Criterion<M>, clock: &str, filter: &str) {
    let parallel = if cfg!(feature = "parallel") {
        "parallel"
    } else {
        "serial"
    };
    for size in SIZES {
        let ids: Vec<String> = ["reference", "engine"]
            .iter()
            .map(|s| format!("network-step/{clock}/{s}/{parallel}/s{size}"))
            .collect();
        if !ids.iter().any(|id| id.contains(filter)) {
            continue;
        }
        let case = case(size);
        let segments = case.model.segments.len();
        for (solver, work) in [("reference", REFERENCE_WORK), ("engine", ENGINE_WORK)] {
            let steps = (work / segments).max(2);
            for n in [1, steps] {
                let id = format!(
                    "network-step/{clock}/{solver}/{parallel}/s{size}/{segments}-segments/{n}-steps"
                );
                if !id.contains(filter) {
                    continue;
                }
                c.bench_function(&id, |b| {
                    b.iter(|| assert_eq!(run(&case, solver, n), n, "{id}: every step"))
                });
            }
        }
    }
}
