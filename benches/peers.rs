//! webdyn's side of the peer benchmarks (benches/peers/run.sh): criterion medians of the
//! ODE on every figure scene and of the engine on the whirl and the three-string web at
//! several steps, with the ODE's step and right-hand-side counts, written to a JSON file;
//! and the trajectories as CSV (the ODE at the scene's tolerance, the reference at
//! rtol = 1e-13, each engine run) for benches/peers/peers.py to measure every solver's
//! error against.
//!
//! Run through `benches/peers/run.sh`; alone:
//! `cargo bench --bench peers -- --work DIR [--smoke]`.

#[path = "engine_step/bead_network.rs"]
mod bead_network;
#[path = "peers/drivers.rs"]
mod drivers;

use criterion::Criterion;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;
use webdyn::engine::{EngineSettings, vibrate as vibrate_engine, whirl as whirl_engine};
use webdyn::model::shake::{ShakeInitial, ShakeParams};
use webdyn::model::vibrate::{VibrateInitial, Web};
use webdyn::model::whirl::{Formulation, WhirlInitial, WhirlParams};
use webdyn::model::{shake, vibrate, whirl};
use webdyn::ode::{self, EventAction, Events, NoEvents, OdeEnd, OdeRun, OdeSettings, State};
use webdyn::record::csv;
use webdyn::scene::{self, Overrides};

/// The reference's tolerance: the top of docs/validation.md's study.
const REFERENCE_RTOL: f64 = 1e-13;

/// Relative tolerances of webdyn's work–precision points: half decades from 1e-6 to 1e-12
/// (atol = rtol × 1e-2, as the shipped scenes' 1e-10 / 1e-12).
const WEBDYN_RTOLS: [f64; 13] = [
    1e-6, 3.16e-7, 1e-7, 3.16e-8, 1e-8, 3.16e-9, 1e-9, 3.16e-10, 1e-10, 3.16e-11, 1e-11, 3.16e-12,
    1e-12,
];
/// The compiled peers' tolerances: decades from 1e-6 to 1e-12.
const PEER_RTOLS: [f64; 4] = [1e-6, 1e-8, 1e-10, 1e-12];

/// Who integrates: webdyn's driver of the Verner 9(8) tableau, or a compiled peer
/// (benches/peers/drivers.rs).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Driver {
    Webdyn,
    CrateDop853,
    CrateVerner,
    OdeSolvers,
}

impl Driver {
    const ALL: [Driver; 4] = [
        Driver::Webdyn,
        Driver::CrateDop853,
        Driver::CrateVerner,
        Driver::OdeSolvers,
    ];

    /// The name in benchmark ids and JSON.
    fn id(self) -> &'static str {
        match self {
            Driver::Webdyn => "webdyn",
            Driver::CrateDop853 => "de-dop853",
            Driver::CrateVerner => "de-rkv989e",
            Driver::OdeSolvers => "ode_solvers-dop853",
        }
    }

    fn rtols(self, smoke: bool) -> &'static [f64] {
        match (self, smoke) {
            (Driver::Webdyn, false) => &WEBDYN_RTOLS,
            (Driver::Webdyn, true) => &[1e-8, 1e-10],
            (_, false) => &PEER_RTOLS,
            (_, true) => &[1e-10],
        }
    }

    /// Integrate with this driver; `None` where it cannot (ode_solvers has no events).
    fn run<const N: usize, F, E>(
        self,
        rhs: F,
        y0: State<N>,
        t_end: f64,
        s: &OdeSettings,
        events: &mut E,
        has_events: bool,
    ) -> Option<OdeRun<N>>
    where
        F: Fn(f64, &State<N>) -> State<N>,
        E: Events<N>,
    {
        Some(match self {
            Driver::Webdyn => ode::integrate(rhs, 0.0, y0, t_end, s, events),
            Driver::CrateDop853 => drivers::crate_dop853(rhs, y0, t_end, s, events),
            Driver::CrateVerner => drivers::crate_verner(rhs, y0, t_end, s, events),
            Driver::OdeSolvers if has_events => return None,
            Driver::OdeSolvers => drivers::ode_solvers_dop853(rhs, y0, t_end, s),
        })
    }
}

/// Engine steps timed (s): powers-of-two fractions of the 1 ms sample spacing.
const ENGINE_STEPS: [f64; 4] = [1e-3, 5e-4, 2.5e-4, 1.25e-4];

fn scene_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(format!("{name}.toml"))
}

fn reference_settings(settings: &OdeSettings) -> OdeSettings {
    OdeSettings {
        rtol: REFERENCE_RTOL,
        atol: REFERENCE_RTOL * 1e-2,
        ..*settings
    }
}

/// The shake's turning points as src/model/shake.rs handles them (its event type is
/// private), to count the ODE's right-hand-side calls; checked against `shake::solve`.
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

fn shake_run(p: &ShakeParams, initial: &ShakeInitial, t_end: f64, s: &OdeSettings) -> OdeRun<3> {
    shake_run_with(Driver::Webdyn, p, initial, t_end, s).expect("webdyn locates events")
}

fn shake_run_with(
    driver: Driver,
    p: &ShakeParams,
    initial: &ShakeInitial,
    t_end: f64,
    s: &OdeSettings,
) -> Option<OdeRun<3>> {
    let direction = p
        .first_direction(initial)
        .expect("the figure scenes start moving");
    let y0 = State::<3>::new(initial.x, initial.vx, p.posture(direction));
    let p = *p;
    driver.run(
        move |_, y: &State<3>| {
            State::<3>::new(y[1], (p.force(y[0], y[2]) - p.damping * y[1]) / p.mass, 0.0)
        },
        y0,
        t_end,
        s,
        &mut TurningPoints {
            params: &p,
            direction,
        },
        true,
    )
}

/// The body's x on the grid; after a halt (the Filippov stop) it rests where it stopped,
/// as the model's `solve` adds.
fn shake_positions(run: &OdeRun<3>, samples: usize) -> Vec<Vec<f64>> {
    let mut x: Vec<Vec<f64>> = run.y.iter().map(|y| vec![y[0]]).collect();
    if let OdeEnd::Stopped { y, .. } = run.end {
        x.resize(samples, vec![y[0]]);
    }
    x
}

fn whirl_run(p: &WhirlParams, initial: &WhirlInitial, t_end: f64, s: &OdeSettings) -> OdeRun<6> {
    whirl_run_with(Driver::Webdyn, p, initial, t_end, s).expect("every driver runs the whirl")
}

fn whirl_run_with(
    driver: Driver,
    p: &WhirlParams,
    initial: &WhirlInitial,
    t_end: f64,
    s: &OdeSettings,
) -> Option<OdeRun<6>> {
    let [x, y, z] = p.position(0.0, initial.theta, initial.zeta);
    let [px, py] = p.pivot(0.0);
    let v = whirl::relative_velocity(p, initial);
    let y0 = State::<6>::new(x - px, y - py, z, v.x, v.y, v.z);
    let p = *p;
    if driver == Driver::OdeSolvers {
        // ode_solvers 0.6.2's DOP853 tableau has c₁₂ = 0 where it should be 1
        // (butcher_tableau.rs), so a right-hand side that depends on t gets its twelfth stage
        // at the wrong time: on Figure 4b it crawled through 5 million steps and ended 51 m
        // off. The whirl is therefore given to it autonomous, t as a seventh component
        // (ṫ = 1), the same right-hand side evaluated at that t.
        let y0 = State::<7>::from_fn(|i, _| if i < 6 { y0[i] } else { 0.0 });
        let run = drivers::ode_solvers_dop853(
            move |_, y: &State<7>| {
                let d = p.cartesian_rhs(y[6], &y.fixed_rows::<6>(0).into_owned());
                State::<7>::from_fn(|i, _| if i < 6 { d[i] } else { 1.0 })
            },
            y0,
            t_end,
            s,
        );
        return Some(OdeRun {
            t: run.t,
            y: run
                .y
                .iter()
                .map(|y| y.fixed_rows::<6>(0).into_owned())
                .collect(),
            events: Vec::new(),
            end: match run.end {
                OdeEnd::SolverFailed { t, message } => OdeEnd::SolverFailed { t, message },
                _ => OdeEnd::Completed,
            },
            steps: run.steps,
            rhs_evaluations: run.rhs_evaluations,
        });
    }
    driver.run(
        move |t, y: &State<6>| p.cartesian_rhs(t, y),
        y0,
        t_end,
        s,
        &mut NoEvents,
        false,
    )
}

/// The body's position on the grid: relative to the pivot, plus the pivot.
fn whirl_positions(p: &WhirlParams, run: &OdeRun<6>) -> Vec<Vec<f64>> {
    run.t
        .iter()
        .zip(&run.y)
        .map(|(t, y)| {
            let [px, py] = p.pivot(*t);
            vec![y[0] + px, y[1] + py, y[2]]
        })
        .collect()
}

/// The strands' slack/taut transitions, as src/model/vibrate.rs restarts at them.
struct Slack<'a>(&'a webdyn::model::vibrate::StrandWeb);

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

fn vibrate_run(web: &Web, initial: &VibrateInitial, t_end: f64, s: &OdeSettings) -> OdeRun<4> {
    vibrate_run_with(Driver::Webdyn, web, initial, t_end, s).expect("webdyn locates events")
}

/// ode_solvers, which has no event location, integrates straight through the slack/taut
/// transitions (the force is continuous there, its derivative is not).
fn vibrate_run_with(
    driver: Driver,
    web: &Web,
    initial: &VibrateInitial,
    t_end: f64,
    s: &OdeSettings,
) -> Option<OdeRun<4>> {
    let Web::Strands(strands) = web else {
        unreachable!("Figure 5 is a strand web")
    };
    let y0 = State::<4>::new(initial.x, initial.y, initial.vx, initial.vy);
    driver.run(
        |_, s: &State<4>| {
            let [fx, fy] = web.force(s[0], s[1]);
            State::<4>::new(s[2], s[3], fx / web.mass(), fy / web.mass())
        },
        y0,
        t_end,
        s,
        &mut Slack(strands),
        driver != Driver::OdeSolvers,
    )
}

fn vibrate_positions(run: &OdeRun<4>) -> Vec<Vec<f64>> {
    run.y.iter().map(|y| vec![y[0], y[1]]).collect()
}

/// Largest Euclidean position error over the grid, m, and whether every sample was there.
fn max_error(positions: &[Vec<f64>], reference: &[Vec<f64>]) -> (f64, bool) {
    let err = positions
        .iter()
        .zip(reference)
        .map(|(a, b)| {
            a.iter()
                .zip(b)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt()
        })
        .fold(0.0, f64::max);
    (err, positions.len() == reference.len())
}

/// Every driver's runs of one scene over its tolerances: time (criterion's median), steps,
/// right-hand sides, and the largest position error against the reference. (Eight
/// arguments: the scene's run and positions, the reference and the bench's settings.)
#[allow(clippy::too_many_arguments)]
fn work_precision<const N: usize>(
    c: &mut Criterion,
    criterion_dir: &Path,
    scene: &str,
    smoke: bool,
    base: &OdeSettings,
    run: &dyn Fn(Driver, &OdeSettings) -> Option<OdeRun<N>>,
    positions: &dyn Fn(&OdeRun<N>) -> Vec<Vec<f64>>,
    reference: &[Vec<f64>],
) -> Vec<serde_json::Value> {
    let mut points = Vec::new();
    for driver in Driver::ALL {
        for &rtol in driver.rtols(smoke) {
            let s = OdeSettings {
                rtol,
                atol: rtol * 1e-2,
                ..*base
            };
            let Some(r) = run(driver, &s) else { continue };
            let (error, complete) = max_error(&positions(&r), reference);
            let id = format!("wp-{scene}-{}-{rtol:.3e}", driver.id());
            c.bench_function(&id, |b| b.iter(|| run(black_box(driver), &s)));
            let seconds = median(criterion_dir, &id);
            println!(
                "{id}: {:.3} ms, {} steps, {} RHS, error {error:.2e} m{}",
                seconds * 1e3,
                r.steps,
                r.rhs_evaluations,
                if complete { "" } else { " (incomplete)" }
            );
            points.push(serde_json::json!({
                "driver": driver.id(), "rtol": rtol, "atol": s.atol, "seconds": seconds,
                "steps": r.steps, "rhs_evaluations": r.rhs_evaluations, "error": error,
                "complete": complete, "end": format!("{:?}", r.end),
            }));
        }
    }
    points
}

/// Criterion's median of `group/id`, s, read back from its estimates.
fn median(dir: &Path, id: &str) -> f64 {
    let path = dir.join(id).join("new").join("estimates.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let json: serde_json::Value = serde_json::from_str(&text).expect("criterion's JSON");
    json["median"]["point_estimate"]
        .as_f64()
        .expect("a median estimate")
        * 1e-9
}

fn write_csv<S: webdyn::trajectory::Sample>(
    work: &Path,
    name: &str,
    trajectory: &webdyn::trajectory::Trajectory<S>,
) {
    assert!(!trajectory.failed(), "{name}: {:?}", trajectory.end);
    csv::write(&work.join(name), trajectory).expect("writing a CSV");
}

fn dt_name(dt: f64) -> String {
    format!("{:.0}ns", dt * 1e9)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let work = args
        .iter()
        .position(|a| a == "--work")
        .and_then(|i| args.get(i + 1))
        .map(PathBuf::from)
        .expect("usage: peers --work DIR [--smoke]");
    let smoke = args.iter().any(|a| a == "--smoke");
    std::fs::create_dir_all(&work).expect("creating the work directory");
    let criterion_dir = work.join("criterion");
    let mut c = Criterion::default()
        .output_directory(&criterion_dir)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(if smoke { 200 } else { 1000 }))
        .measurement_time(Duration::from_millis(if smoke { 500 } else { 3000 }))
        .without_plots();
    let none = Overrides::default();
    let mut ode_json = serde_json::Map::new();
    let mut engine_json = serde_json::Map::new();
    let shakes: &[&str] = if smoke {
        &[]
    } else {
        &["fig2-pump", "fig2-damp"]
    };
    let whirls: &[&str] = if smoke {
        &["fig4b"]
    } else {
        &["fig4a", "fig4b", "fig4c"]
    };
    let vibrates: &[&str] = if smoke { &[] } else { &["fig5a", "fig5b"] };
    let engine_steps: &[f64] = if smoke {
        &ENGINE_STEPS[..1]
    } else {
        &ENGINE_STEPS
    };

    // `integrate`: ode::integrate on the model's equations to the 1 ms grid, the work
    // solve_ivp does; `solve`: the model's solve, which also builds the trajectory from the
    // states (the whirl's angles and pivot are computed later, when a sink asks for them).
    // The work–precision runs: shorter measurements (there are ~170 of them), same medians.
    let mut wp = Criterion::default()
        .output_directory(&criterion_dir)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(if smoke { 100 } else { 300 }))
        .measurement_time(Duration::from_millis(if smoke { 300 } else { 1000 }))
        .without_plots();
    let mut record =
        |name: &str, dir: &Path, run_steps: usize, rhs: usize, points: Vec<serde_json::Value>| {
            let integrate = median(dir, &format!("integrate-{name}"));
            let solve = median(dir, &format!("solve-{name}"));
            println!(
                "ode {name}: integrate {:.3} ms, solve {:.3} ms, {run_steps} steps, {rhs} RHS",
                integrate * 1e3,
                solve * 1e3
            );
            ode_json.insert(
                name.into(),
                serde_json::json!({"seconds": integrate, "solve_seconds": solve,
                               "steps": run_steps, "rhs_evaluations": rhs,
                               "work_precision": points}),
            );
        };

    for &name in shakes {
        let s = scene::load_shake(Some(&scene_file(name)), &none).unwrap();
        let o = s.run.ode();
        let solved = shake::solve(&s.params, &s.initial, s.run.t_end, &o);
        let counted = shake_run(&s.params, &s.initial, s.run.t_end, &o);
        // The same run: the model adds only the samples of a halt after the ODE stopped.
        assert!(counted.t.len() <= solved.trajectory.samples.len());
        assert_eq!(counted.t[..], solved.trajectory.times()[..counted.t.len()]);
        c.bench_function(&format!("solve-{name}"), |b| {
            b.iter(|| shake::solve(black_box(&s.params), &s.initial, s.run.t_end, &o))
        });
        c.bench_function(&format!("integrate-{name}"), |b| {
            b.iter(|| shake_run(black_box(&s.params), &s.initial, s.run.t_end, &o))
        });
        write_csv(&work, &format!("ode-{name}.csv"), &solved.trajectory);
        let reference = shake::solve(&s.params, &s.initial, s.run.t_end, &reference_settings(&o));
        write_csv(&work, &format!("ref-{name}.csv"), &reference.trajectory);
        let samples = reference.trajectory.samples.len();
        let reference: Vec<Vec<f64>> = reference
            .trajectory
            .samples
            .iter()
            .map(|s| vec![s.x])
            .collect();
        let points = work_precision(
            &mut wp,
            &criterion_dir,
            name,
            smoke,
            &o,
            &|d, st| shake_run_with(d, &s.params, &s.initial, s.run.t_end, st),
            &|r| shake_positions(r, samples),
            &reference,
        );
        record(
            name,
            &criterion_dir,
            counted.steps,
            counted.rhs_evaluations,
            points,
        );
    }
    for &name in whirls {
        let s = scene::load_whirl(Some(&scene_file(name)), &none).unwrap();
        let o = s.run.ode();
        let f = Formulation::Cartesian;
        let solved = whirl::solve(&s.params, &s.initial, s.run.t_end, &o, f);
        let counted = whirl_run(&s.params, &s.initial, s.run.t_end, &o);
        assert_eq!(counted.t.len(), solved.samples.len());
        c.bench_function(&format!("solve-{name}"), |b| {
            b.iter(|| whirl::solve(black_box(&s.params), &s.initial, s.run.t_end, &o, f))
        });
        c.bench_function(&format!("integrate-{name}"), |b| {
            b.iter(|| whirl_run(black_box(&s.params), &s.initial, s.run.t_end, &o))
        });
        write_csv(&work, &format!("ode-{name}.csv"), &solved);
        let reference = whirl::solve(
            &s.params,
            &s.initial,
            s.run.t_end,
            &reference_settings(&o),
            f,
        );
        write_csv(&work, &format!("ref-{name}.csv"), &reference);
        let reference: Vec<Vec<f64>> = reference
            .samples
            .iter()
            .map(|s| s.position().to_vec())
            .collect();
        let points = work_precision(
            &mut wp,
            &criterion_dir,
            name,
            smoke,
            &o,
            &|d, st| whirl_run_with(d, &s.params, &s.initial, s.run.t_end, st),
            &|r| whirl_positions(&s.params, r),
            &reference,
        );
        record(
            name,
            &criterion_dir,
            counted.steps,
            counted.rhs_evaluations,
            points,
        );

        let mut runs = Vec::new();
        for &dt in engine_steps {
            let id = format!("engine-{name}-{}", dt_name(dt));
            let settings = EngineSettings::new(dt);
            let r = whirl_engine::run(
                &s.params,
                &s.initial,
                s.run.t_end,
                s.run.sample_dt,
                &settings,
            );
            c.bench_function(&id, |b| {
                b.iter(|| {
                    whirl_engine::run(
                        black_box(&s.params),
                        &s.initial,
                        s.run.t_end,
                        s.run.sample_dt,
                        &settings,
                    )
                })
            });
            let csv_name = format!("{id}.csv");
            write_csv(&work, &csv_name, &r.trajectory);
            let t = median(&criterion_dir, &id);
            println!("{id}: {:.3} ms, {} steps", t * 1e3, r.stats.steps);
            runs.push(serde_json::json!({"dt": dt, "steps": r.stats.steps, "seconds": t, "csv": csv_name}));
        }
        engine_json.insert(name.into(), runs.into());
    }
    for &name in vibrates {
        let s = scene::load_vibrate(Some(&scene_file(name)), &none).unwrap();
        let o = s.run.ode();
        let solved = vibrate::solve(&s.web, &s.initial, s.run.t_end, &o);
        let counted = vibrate_run(&s.web, &s.initial, s.run.t_end, &o);
        assert_eq!(counted.t.len(), solved.samples.len());
        c.bench_function(&format!("solve-{name}"), |b| {
            b.iter(|| vibrate::solve(black_box(&s.web), &s.initial, s.run.t_end, &o))
        });
        c.bench_function(&format!("integrate-{name}"), |b| {
            b.iter(|| vibrate_run(black_box(&s.web), &s.initial, s.run.t_end, &o))
        });
        write_csv(&work, &format!("ode-{name}.csv"), &solved);
        let reference = vibrate::solve(&s.web, &s.initial, s.run.t_end, &reference_settings(&o));
        write_csv(&work, &format!("ref-{name}.csv"), &reference);
        let reference: Vec<Vec<f64>> = reference.samples.iter().map(|s| vec![s.x, s.y]).collect();
        let points = work_precision(
            &mut wp,
            &criterion_dir,
            name,
            smoke,
            &o,
            &|d, st| vibrate_run_with(d, &s.web, &s.initial, s.run.t_end, st),
            &vibrate_positions,
            &reference,
        );
        record(
            name,
            &criterion_dir,
            counted.steps,
            counted.rhs_evaluations,
            points,
        );

        if name != "fig5a" {
            continue;
        }
        let Web::Strands(web) = &s.web else {
            unreachable!("Figure 5 is a strand web")
        };
        let mut runs = Vec::new();
        for &dt in engine_steps {
            let id = format!("engine-{name}-{}", dt_name(dt));
            let settings = EngineSettings::new(dt);
            let r = vibrate_engine::run(web, &s.initial, s.run.t_end, s.run.sample_dt, &settings);
            c.bench_function(&id, |b| {
                b.iter(|| {
                    vibrate_engine::run(
                        black_box(web),
                        &s.initial,
                        s.run.t_end,
                        s.run.sample_dt,
                        &settings,
                    )
                })
            });
            let csv_name = format!("{id}.csv");
            write_csv(&work, &csv_name, &r.trajectory);
            let t = median(&criterion_dir, &id);
            println!("{id}: {:.3} ms, {} steps", t * 1e3, r.stats.steps);
            runs.push(serde_json::json!({"dt": dt, "steps": r.stats.steps, "seconds": t, "csv": csv_name}));
        }
        engine_json.insert(name.into(), runs.into());
    }
    // The bead network (benches/engine_step/bead_network.rs), beside MuJoCo's: time per step
    // of a 32 × 32 web at the engine's default step.
    let (side, net_steps) = if smoke { (8, 200) } else { (32, 2000) };
    let dt = webdyn::engine::defaults::WEB3D_DT;
    let id = format!("engine-beads-{}", side * side);
    c.bench_function(&id, |b| {
        b.iter_batched(
            || bead_network::BeadNetwork::new(side, dt),
            |mut net| {
                for _ in 0..net_steps {
                    net.step();
                }
                black_box(net.centre_height())
            },
            criterion::BatchSize::LargeInput,
        )
    });
    let t = median(&criterion_dir, &id);
    println!("{id}: {:.3} ms, {net_steps} steps", t * 1e3);
    let beads = serde_json::json!({"side": side, "beads": side * side, "dt": dt,
        "steps": net_steps, "seconds": t, "strands": 2 * side * (side + 1),
        "spacing": bead_network::SPACING, "natural_fraction": bead_network::NATURAL_FRACTION,
        "stiffness": bead_network::STIFFNESS, "bead_mass": bead_network::BEAD_MASS,
        "lift": bead_network::LIFT});
    let json = serde_json::json!({
        "beads": beads,
        "version": env!("CARGO_PKG_VERSION"),
        "machine": machine(),
        "ode": ode_json,
        "engine": engine_json,
    });
    std::fs::write(
        work.join("webdyn.json"),
        serde_json::to_string_pretty(&json).unwrap(),
    )
    .expect("writing webdyn.json");
}

/// The CPU model and the number of logical CPUs, from /proc/cpuinfo.
fn machine() -> String {
    let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = info
        .lines()
        .find_map(|l| {
            l.strip_prefix("model name")
                .map(|r| r.trim_start_matches([' ', '\t', ':']).to_string())
        })
        .unwrap_or_else(|| "an unknown CPU".into());
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    format!("{model}, {cpus} logical CPUs")
}
