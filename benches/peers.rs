//! webdyn's side of the peer benchmarks (benches/peers/run.sh): criterion medians of the
//! ODE on every figure scene and of the engine on the whirl and the three-string web at
//! several steps, with the ODE's step and right-hand-side counts, written to a JSON file;
//! and the trajectories as CSV (the ODE at the scene's tolerance, the reference at
//! rtol = 1e-13, each engine run) for benches/peers/peers.py to measure every solver's
//! error against.
//!
//! Run through `benches/peers/run.sh`; alone:
//! `cargo bench --bench peers -- --work DIR [--smoke]`.

use criterion::Criterion;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;
use webdyn::engine::{EngineSettings, vibrate as vibrate_engine, whirl as whirl_engine};
use webdyn::model::shake::{ShakeInitial, ShakeParams};
use webdyn::model::vibrate::{VibrateInitial, Web};
use webdyn::model::whirl::{Formulation, WhirlInitial, WhirlParams};
use webdyn::model::{shake, vibrate, whirl};
use webdyn::ode::{self, EventAction, Events, NoEvents, OdeRun, OdeSettings, State};
use webdyn::record::csv;
use webdyn::scene::{self, Overrides};

/// The reference's tolerance: the top of docs/validation.md's study.
const REFERENCE_RTOL: f64 = 1e-13;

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
    let direction = p
        .first_direction(initial)
        .expect("the figure scenes start moving");
    let y0 = State::<3>::new(initial.x, initial.vx, p.posture(direction));
    let p = *p;
    ode::integrate(
        move |_, y: &State<3>| {
            State::<3>::new(y[1], (p.force(y[0], y[2]) - p.damping * y[1]) / p.mass, 0.0)
        },
        0.0,
        y0,
        t_end,
        s,
        &mut TurningPoints {
            params: &p,
            direction,
        },
    )
}

fn whirl_run(p: &WhirlParams, initial: &WhirlInitial, t_end: f64, s: &OdeSettings) -> OdeRun<6> {
    let [x, y, z] = p.position(0.0, initial.theta, initial.zeta);
    let [px, py] = p.pivot(0.0);
    let v = whirl::relative_velocity(p, initial);
    let y0 = State::<6>::new(x - px, y - py, z, v.x, v.y, v.z);
    let p = *p;
    ode::integrate(
        move |t, y: &State<6>| p.cartesian_rhs(t, y),
        0.0,
        y0,
        t_end,
        s,
        &mut NoEvents,
    )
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
    let Web::Strands(strands) = web else {
        unreachable!("Figure 5 is a strand web")
    };
    let y0 = State::<4>::new(initial.x, initial.y, initial.vx, initial.vy);
    ode::integrate(
        |_, s: &State<4>| {
            let [fx, fy] = web.force(s[0], s[1]);
            State::<4>::new(s[2], s[3], fx / web.mass(), fy / web.mass())
        },
        0.0,
        y0,
        t_end,
        s,
        &mut Slack(strands),
    )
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
    // solve_ivp does; `solve`: the model's solve, which also turns every sample into the
    // CSV's quantities (for the whirl, angles by atan2 and the pivot by sin/cos).
    let mut record = |name: &str, dir: &Path, run_steps: usize, rhs: usize| {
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
                               "steps": run_steps, "rhs_evaluations": rhs}),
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
        record(name, &criterion_dir, counted.steps, counted.rhs_evaluations);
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
        record(name, &criterion_dir, counted.steps, counted.rhs_evaluations);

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
        record(name, &criterion_dir, counted.steps, counted.rhs_evaluations);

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
    let json = serde_json::json!({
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
