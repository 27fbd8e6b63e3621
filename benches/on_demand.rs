//! What a model's `solve` adds to the bare integration (issue 24, "samples on demand"), in
//! one run: `ode::integrate` on the model's right-hand side to the 1 ms grid (the work
//! scipy's `solve_ivp` does, as benches/peers.rs times it) against the model's `solve` on
//! every figure scene; a web3d run against the per-sample quantities its samples carry
//! (the posture and the taut strands); and a whirl sweep point that records only `z_max_m`
//! against the bare integration of the same point.
//!
//! `cargo bench --bench on_demand`; the ratios are printed at the end.

use criterion::Criterion;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use webdyn::model::shake::{ShakeInitial, ShakeParams};
use webdyn::model::vibrate::{StrandWeb, VibrateInitial, Web};
use webdyn::model::whirl::{Formulation, WhirlInitial, WhirlParams};
use webdyn::model::{shake, vibrate, web3d, whirl};
use webdyn::motion::Motion;
use webdyn::ode::{self, EventAction, Events, NoEvents, OdeRun, OdeSettings, State};
use webdyn::scene::{self, Overrides, WhirlScene};
use webdyn::sweep;

fn scene_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(format!("{name}.toml"))
}

/// The shake's turning points as src/model/shake.rs handles them (its event type is
/// private): a restart with the new leg angle, a stop at the Filippov point.
struct TurningPoints<'a> {
    params: &'a ShakeParams,
    direction: f64,
}

impl Events<3> for TurningPoints<'_> {
    fn count(&self) -> usize {
        1
    }
    fn value(&self, _: usize, _: f64, y: &State<3>) -> f64 {
        y[1]
    }
    fn on_event(&mut self, _: usize, _: f64, y: &State<3>) -> EventAction<3> {
        match self.params.departure(y[0], self.direction) {
            None => EventAction::Stop,
            Some(direction) => {
                self.direction = direction;
                EventAction::Restart(State::<3>::new(y[0], 0.0, self.params.posture(direction)))
            }
        }
    }
}

fn shake_integrate(p: &ShakeParams, i: &ShakeInitial, t_end: f64, s: &OdeSettings) -> OdeRun<3> {
    let direction = p
        .first_direction(i)
        .expect("the figure scenes start moving");
    let y0 = State::<3>::new(i.x, i.vx, p.posture(direction));
    let p = *p;
    let rhs = move |_, y: &State<3>| {
        State::<3>::new(y[1], (p.force(y[0], y[2]) - p.damping * y[1]) / p.mass, 0.0)
    };
    let mut events = TurningPoints {
        params: &p,
        direction,
    };
    ode::integrate(rhs, 0.0, y0, t_end, s, &mut events)
}

/// The whirl's Cartesian right-hand side from the figure's start (benches/peers.rs's run).
fn whirl_integrate(p: &WhirlParams, i: &WhirlInitial, t_end: f64, s: &OdeSettings) -> OdeRun<6> {
    let [x, y, z] = p.position(0.0, i.theta, i.zeta);
    let [px, py] = p.pivot(0.0);
    let v = whirl::relative_velocity(p, i);
    let y0 = State::<6>::new(x - px, y - py, z, v.x, v.y, v.z);
    let p = *p;
    let rhs = move |t, y: &State<6>| p.cartesian_rhs(t, y);
    ode::integrate(rhs, 0.0, y0, t_end, s, &mut NoEvents)
}

/// The strands' slack/taut transitions, where src/model/vibrate.rs restarts.
struct Slack<'a>(&'a StrandWeb);

impl Events<4> for Slack<'_> {
    fn count(&self) -> usize {
        self.0.strand_count()
    }
    fn value(&self, index: usize, _: f64, y: &State<4>) -> f64 {
        self.0.strand_length(index, y[0], y[1]) - self.0.natural_length
    }
    fn on_event(&mut self, _: usize, _: f64, y: &State<4>) -> EventAction<4> {
        EventAction::Restart(*y)
    }
}

fn vibrate_integrate(web: &Web, i: &VibrateInitial, t_end: f64, s: &OdeSettings) -> OdeRun<4> {
    let Web::Strands(strands) = web else {
        unreachable!("Figure 5 is a strand web")
    };
    let y0 = State::<4>::new(i.x, i.y, i.vx, i.vy);
    let rhs = |_, s: &State<4>| {
        let [fx, fy] = web.force(s[0], s[1]);
        State::<4>::new(s[2], s[3], fx / web.mass(), fy / web.mass())
    };
    ode::integrate(rhs, 0.0, y0, t_end, s, &mut Slack(strands))
}

/// Criterion's median of `id`, s, read back from its estimates.
fn median(dir: &Path, id: &str) -> f64 {
    let path = dir.join(id).join("new").join("estimates.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let json: serde_json::Value = serde_json::from_str(&text).expect("criterion's JSON");
    json["median"]["point_estimate"]
        .as_f64()
        .expect("a median estimate")
        * 1e-9
}

/// A run's bare part (the integration) and the whole it belongs to.
struct Pair {
    name: String,
    labels: (&'static str, &'static str),
    bare: Box<dyn FnMut() + Send>,
    whole: Box<dyn FnMut() + Send>,
}

impl Pair {
    fn new(
        name: &str,
        labels: (&'static str, &'static str),
        bare: impl FnMut() + Send + 'static,
        whole: impl FnMut() + Send + 'static,
    ) -> Self {
        Self {
            name: name.into(),
            labels,
            bare: Box::new(bare),
            whole: Box::new(whole),
        }
    }

    fn ids(&self) -> (String, String) {
        (
            format!("{}-{}", self.name, self.labels.0),
            format!("{}-{}", self.name, self.labels.1),
        )
    }

    /// whole / bare from `rounds` rounds that each time the two back to back: the ratio of
    /// the best times (the runs the other load disturbed least).
    fn alternating(&mut self, rounds: usize) -> f64 {
        let time = |f: &mut dyn FnMut()| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64()
        };
        let (mut bare, mut whole) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..rounds {
            bare = bare.min(time(&mut self.bare));
            whole = whole.min(time(&mut self.whole));
        }
        whole / bare
    }
}

/// A whirl sweep spec of one point at Figure 4b's ω and start that records only `z_max_m`.
fn z_max_spec(dir: &Path) -> PathBuf {
    let path = dir.join("z-max.toml");
    std::fs::write(
        &path,
        "motion = \"whirl\"\nsolver = \"ode\"\noutcomes = [\"z_max_m\"]\n\
         [base.run]\nt_end = 20.0\n[axes]\n\"whirl.omega\" = [9.0]\n",
    )
    .expect("writing the spec");
    path
}

fn main() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let criterion_dir = std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| PathBuf::from("target"), PathBuf::from)
        .join("criterion-on-demand");
    let none = Overrides::default();
    let mut pairs: Vec<Pair> = Vec::new();
    let integrate_solve = ("integrate", "solve");

    for name in ["fig2-pump", "fig2-damp"] {
        let s = scene::load_shake(Some(&scene_file(name)), &none).unwrap();
        let (p, i, t, o) = (s.params, s.initial, s.run.t_end, s.run.ode());
        pairs.push(Pair::new(
            name,
            integrate_solve,
            move || drop(black_box(shake_integrate(black_box(&p), &i, t, &o))),
            move || drop(black_box(shake::solve(black_box(&p), &i, t, &o))),
        ));
    }
    for name in ["fig4a", "fig4b", "fig4c"] {
        let s = scene::load_whirl(Some(&scene_file(name)), &none).unwrap();
        let (p, i, t, o) = (s.params, s.initial, s.run.t_end, s.run.ode());
        let f = Formulation::Cartesian;
        pairs.push(Pair::new(
            name,
            integrate_solve,
            move || drop(black_box(whirl_integrate(black_box(&p), &i, t, &o))),
            move || drop(black_box(whirl::solve(black_box(&p), &i, t, &o, f))),
        ));
    }
    for name in ["fig5a", "fig5b"] {
        let s = scene::load_vibrate(Some(&scene_file(name)), &none).unwrap();
        let (i, t, o) = (s.initial, s.run.t_end, s.run.ode());
        let w = std::sync::Arc::new(s.web);
        let w2 = w.clone();
        pairs.push(Pair::new(
            name,
            integrate_solve,
            move || drop(black_box(vibrate_integrate(black_box(&w), &i, t, &o))),
            move || drop(black_box(vibrate::solve(black_box(&w2), &i, t, &o))),
        ));
    }
    // web3d: its events are the model's own (private), so the run is set beside the part of
    // it that is per sample: each sample's taut strands (the posture is the state's, or
    // while sliding the balance the events already found).
    for name in ["web3d-pump", "web3d-passive"] {
        let s = scene::load_web3d(Some(&scene_file(name)), &none).unwrap();
        let (p, i, t, o) = (s.params, s.initial, s.run.t_end, s.run.ode());
        let samples = web3d::solve(&p, &i, t, &o).trajectory.samples;
        let p2 = p.clone();
        pairs.push(Pair::new(
            name,
            ("per-sample", "solve"),
            move || {
                let taut: usize = samples
                    .iter()
                    .map(|s| black_box(&p2).taut_count(s.position, s.phi))
                    .sum();
                black_box(taut);
            },
            move || drop(black_box(web3d::solve(black_box(&p), &i, t, &o))),
        ));
    }
    // A sweep point that records z_max_m: the whole evaluation (scene text, parse, run,
    // measure) against the bare integration at the point's settings.
    let spec = sweep::load(&z_max_spec(dir.path())).unwrap();
    let measures = sweep::check_outcomes::<WhirlScene>(&spec).unwrap();
    let point = WhirlScene::load_text(&spec.path, &spec.scene_text(0).unwrap()).unwrap();
    let (p, i, t, o) = (
        point.params,
        point.initial,
        point.run.t_end,
        point.run.ode(),
    );
    pairs.push(Pair::new(
        "sweep-point-z_max",
        ("integrate", "evaluate"),
        move || drop(black_box(whirl_integrate(black_box(&p), &i, t, &o))),
        move || {
            let row = sweep::evaluate::<WhirlScene>(black_box(&spec), &measures, 0).unwrap();
            black_box(row);
        },
    ));

    // Everything runs on a worker of a one-thread pool, as a sweep's points do: there the
    // pipeline's `rayon::join` of the two solvers stays on the worker, where from the main
    // thread it would hand the run to another thread and back.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a thread pool");
    let alternating: Vec<f64> = pool.install(|| {
        let mut c = Criterion::default()
            .output_directory(&criterion_dir)
            .sample_size(30)
            .warm_up_time(Duration::from_millis(500))
            .measurement_time(Duration::from_secs(2))
            .without_plots();
        for pair in &mut pairs {
            let (bare, whole) = pair.ids();
            c.bench_function(&bare, |b| b.iter(&mut pair.bare));
            c.bench_function(&whole, |b| b.iter(&mut pair.whole));
        }
        pairs.iter_mut().map(|p| p.alternating(40)).collect()
    });
    // The machine is shared: criterion's medians of the two parts are seconds apart and the
    // load changes between them, so the ratio is also taken from 40 rounds that alternate,
    // bare then whole: the ratio of the best times.
    println!(
        "\n| run | bare part (criterion median) | whole | whole / bare | best whole / best bare, alternating |\n| --- | --- | --- | --- | --- |"
    );
    for (pair, alternating) in pairs.iter().zip(alternating) {
        let (bare_id, whole_id) = pair.ids();
        let (b, w) = (
            median(&criterion_dir, &bare_id),
            median(&criterion_dir, &whole_id),
        );
        // web3d's bare part is the run less its per-sample work.
        let (bare_label, b, alternating) = if pair.labels.0 == "per-sample" {
            (
                format!("solve less per-sample ({:.3} ms)", b * 1e3),
                w - b,
                alternating / (alternating - 1.0),
            )
        } else {
            (pair.labels.0.to_string(), b, alternating)
        };
        println!(
            "| {} | {bare_label} {:.3} ms | {} {:.3} ms | {:.2}× | {alternating:.2}× |",
            pair.name,
            b * 1e3,
            pair.labels.1,
            w * 1e3,
            w / b,
        );
    }
}
