//! The network web at scale (issue 19, item 7): statics, the first 20 modes and a span of
//! dynamics with both solvers of the default orb web (16 radials × 19 rings, plus hub, frame
//! and moorings) split into S segments per thread, timed, with the process's peak memory.
//!
//! `cargo run --release --example network_scale -- S [K] [options]` (S segments per thread,
//! default 16: 10,496 segments; K modes, default 20). One size per process, so the peak
//! resident memory (VmHWM) is that size's. docs/network.md quotes the runs. Options:
//!
//! - `--span T`: seconds of dynamics from the loaded equilibrium with the spider displaced
//!   1 mm out of the plane (the paper's vibration start), each solver at its default step
//!   (the reference at `REFERENCE_STEP_FRACTION`, the engine at `ENGINE_STEP_FRACTION` of the
//!   stability limit 2/ω_bound); default 1 ms, the cost of 0.1 s extrapolated from it
//!   (the cost per step is constant: no contacts, no events, the same forces every step).
//! - `--length H`: threads cut into segments no longer than H m
//!   (`Discretization::TargetLength`) instead of S per thread.
//! - `--solvers ode,engine`: which solvers run (default both).
//! - `--fine F`: also the reference at 1/F of its step, and every run's spider error
//!   against it (the "fine" reference; default none).
//! - `--export DIR`: the bead system and the runs for benches/peers/network.py (MuJoCo on
//!   the same beads): `beads.csv`, `segments.csv`, `runs.json`, the spider's trajectory of
//!   each run as `DIR/<run>.csv` (`t,x,y,z`).
//! - `--no-modes`: skip the modes (K = 0).

use nalgebra::Vector3;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;
use webdyn::engine::EngineSettings;
use webdyn::model::VERLET_STABILITY_LIMIT;
use webdyn::model::network::dynamics::{self, ENGINE_STEP_FRACTION, REFERENCE_STEP_FRACTION};
use webdyn::model::network::modes::{EigenMethod, ModeOptions};
use webdyn::model::network::{
    BeadModel, Discretization, OrbWeb, Spider, StaticsOptions, equilibrium, modes,
};
use webdyn::trajectory::NetworkSample;

fn peak_memory_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines().find(|l| l.starts_with("VmHWM:")).and_then(|l| {
                l.split_whitespace()
                    .nth(1)
                    .and_then(|v| v.parse::<f64>().ok())
            })
        })
        .map_or(f64::NAN, |kib| kib / 1024.0)
}

/// CPU time of the whole process so far, s (every thread's: rapier's `parallel` feature
/// steps on several). On a shared machine the wall time of a run depends on the load; its
/// CPU time much less, so both are reported.
fn cpu_seconds() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes the timespec it is given and nothing else.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) };
    t.tv_sec as f64 + 1e-9 * t.tv_nsec as f64
}

/// The command line (positional S and K, then options).
struct Args {
    segments: usize,
    count: usize,
    span: f64,
    length: Option<f64>,
    ode: bool,
    engine: bool,
    fine: Option<usize>,
    export: Option<PathBuf>,
}

fn args() -> Args {
    let mut a = Args {
        segments: 16,
        count: 20,
        span: 1e-3,
        length: None,
        ode: true,
        engine: true,
        fine: None,
        export: None,
    };
    let mut positional = 0;
    let mut it = std::env::args().skip(1);
    let value = |it: &mut dyn Iterator<Item = String>, flag: &str| {
        it.next().unwrap_or_else(|| panic!("{flag} needs a value"))
    };
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--span" => a.span = value(&mut it, "--span").parse().expect("--span seconds"),
            "--length" => a.length = Some(value(&mut it, "--length").parse().expect("metres")),
            "--fine" => a.fine = Some(value(&mut it, "--fine").parse().expect("a factor")),
            "--export" => a.export = Some(PathBuf::from(value(&mut it, "--export"))),
            "--no-modes" => a.count = 0,
            "--solvers" => {
                let v = value(&mut it, "--solvers");
                a.ode = v.split(',').any(|s| s == "ode");
                a.engine = v.split(',').any(|s| s == "engine");
            }
            other => {
                let n: usize = other.parse().expect("S and K are whole numbers");
                if positional == 0 {
                    a.segments = n;
                } else {
                    a.count = n;
                }
                positional += 1;
            }
        }
    }
    a
}

/// One dynamics run: its name, step, steps, wall time and spider trajectory.
struct Run {
    name: &'static str,
    dt: f64,
    steps: usize,
    seconds: f64,
    /// Process CPU time of the run, s.
    cpu: f64,
    samples: Vec<NetworkSample>,
}

/// Largest distance between the spider's positions of two runs on the same sample grid, m.
fn spider_error(a: &[NetworkSample], b: &[NetworkSample]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (Vector3::from(p.position) - Vector3::from(q.position)).norm())
        .fold(0.0, f64::max)
}

fn main() {
    let args = args();
    let generated = OrbWeb::default().generate().expect("the default orb web");
    let spider = Spider::PointMass {
        node: generated.hub[0],
        mass: webdyn::model::paper::SPIDER_MASS,
    };
    let discretization = match args.length {
        Some(h) => Discretization::TargetLength(h),
        None => Discretization::Segments(args.segments),
    };
    let model = BeadModel::new(
        &generated.web,
        Some(spider),
        discretization,
        Vector3::new(0.0, -9.81, 0.0),
    )
    .expect("a valid web");
    let segments = model.segments.len();
    let started = Instant::now();
    let eq = equilibrium(&model, &model.reference(), &StaticsOptions::default())
        .expect("statics converges");
    let statics = started.elapsed().as_secs_f64();
    println!(
        "{discretization:?}: segments {segments} beads {} coordinates {} shortest segment {:.3e} m | statics {statics:.3} s ({} Newton, {} relaxation, residual {:.2e} N, hub sag {:.4e} m) | peak memory {:.1} MiB",
        model.beads.len(),
        model.dofs.count,
        model.shortest_segment(),
        eq.newton_iterations,
        eq.relaxation_steps,
        eq.residual,
        eq.hub_sag.map_or(0.0, |s| s.norm()),
        peak_memory_mib()
    );
    if args.count > 0 {
        let started = Instant::now();
        let found = modes(
            &model,
            &eq.config,
            &ModeOptions {
                count: args.count,
                method: EigenMethod::Auto,
                normal: Vector3::z(),
            },
        )
        .expect("modes");
        println!(
            "{} modes {:?} {:.3} s ({} applications, residual {:.1e}) | peak memory {:.1} MiB",
            found.modes.len(),
            found.method,
            started.elapsed().as_secs_f64(),
            found.applications,
            found.residual,
            peak_memory_mib()
        );
        let frequencies: Vec<String> = found
            .modes
            .iter()
            .map(|m| format!("{:.4} Hz ({:.3})", m.frequency, m.in_plane_share))
            .collect();
        println!("frequencies (in-plane share): {}", frequencies.join(", "));
    }
    if args.span <= 0.0 || !(args.ode || args.engine) {
        return;
    }

    // Dynamics: the spider 1 mm out of the plane from the loaded equilibrium, at rest.
    let mut start = dynamics::State::at_rest(&model, eq.config.clone());
    dynamics::displace_spider(
        &model,
        &mut start,
        Vector3::new(0.0, 0.0, 1e-3),
        Vector3::zeros(),
    );
    dynamics::check_dynamics(&model).expect("the web can be integrated");
    let omega = dynamics::fastest_rate(&model, &start.config);
    let limit = VERLET_STABILITY_LIMIT / omega;
    let transverse = webdyn::model::network::step_bound::transverse_rate(&model, &eq.config);
    println!(
        "an implicit axial stiffness: transverse bound {transverse:.4e} rad/s against the full {omega:.4e} rad/s, so a {:.2}× larger explicit step (2/ω {:.4e} s)",
        omega / transverse,
        VERLET_STABILITY_LIMIT / transverse
    );
    // Ten samples over the span: the error is read on them, the memory stays small.
    let sample_dt = args.span / 10.0;
    let ode_dt = REFERENCE_STEP_FRACTION * limit;
    let engine_dt = ENGINE_STEP_FRACTION * limit;
    println!(
        "dynamics over {:.3e} s: ω_bound {omega:.4e} rad/s, stability limit 2/ω {limit:.4e} s, reference step {ode_dt:.3e} s, engine step {engine_dt:.3e} s",
        args.span
    );
    let mut runs = Vec::new();
    let reference = |dt: f64, name: &'static str| {
        let cpu = cpu_seconds();
        let o = dynamics::solve(&model, &start, args.span, sample_dt, dt);
        let cpu = cpu_seconds() - cpu;
        assert!(
            matches!(o.trajectory.end, webdyn::trajectory::RunEnd::Completed),
            "{name}: {:?}",
            o.trajectory.end
        );
        Run {
            name,
            dt: o.stats.step.unwrap_or(dt),
            steps: o.stats.steps,
            seconds: o.stats.wall_time,
            cpu,
            samples: o.trajectory.samples,
        }
    };
    if args.ode {
        runs.push(reference(ode_dt, "reference"));
    }
    if args.engine {
        let settings = EngineSettings::new(engine_dt);
        let cpu = cpu_seconds();
        let o = webdyn::engine::network::run_feeding(
            &model, &start, args.span, sample_dt, &settings, None,
        );
        let cpu = cpu_seconds() - cpu;
        assert!(
            matches!(o.trajectory.end, webdyn::trajectory::RunEnd::Completed),
            "engine: {:?}",
            o.trajectory.end
        );
        runs.push(Run {
            name: "engine",
            dt: settings.effective_dt(sample_dt),
            steps: o.stats.steps,
            seconds: o.stats.wall_time,
            cpu,
            samples: o.trajectory.samples,
        });
    }
    let fine = args
        .fine
        .map(|f| reference(ode_dt / f as f64, "fine reference"));
    for r in &runs {
        let per = r.seconds / (r.steps as f64 * segments as f64);
        let per_cpu = r.cpu / (r.steps as f64 * segments as f64);
        let error = fine.as_ref().map_or(String::new(), |f| {
            format!(
                ", spider error against the fine reference {:.3e} m",
                spider_error(&r.samples, &f.samples)
            )
        });
        println!(
            "{}: step {:.4e} s (ω_bound dt = {:.3}), {} steps in {:.2} s ({:.2} s CPU): {:.0} ns per segment-step ({:.0} ns CPU); 0.1 s would take {:.0} s ({:.0} s CPU, {:.0} steps){error}",
            r.name,
            r.dt,
            omega * r.dt,
            r.steps,
            r.seconds,
            r.cpu,
            per * 1e9,
            per_cpu * 1e9,
            per * segments as f64 * (0.1 / r.dt),
            per_cpu * segments as f64 * (0.1 / r.dt),
            0.1 / r.dt
        );
    }
    println!("peak memory {:.1} MiB", peak_memory_mib());

    if let Some(dir) = &args.export {
        export(
            dir,
            &model,
            &start,
            omega,
            sample_dt,
            args.span,
            &runs,
            fine.as_ref(),
        );
    }
}

/// The bead system and every run for benches/peers/network.py.
#[allow(clippy::too_many_arguments)]
fn export(
    dir: &std::path::Path,
    model: &BeadModel,
    start: &dynamics::State,
    omega: f64,
    sample_dt: f64,
    span: f64,
    runs: &[Run],
    fine: Option<&Run>,
) {
    std::fs::create_dir_all(dir).expect("the export folder");
    let mass = model.mass_matrix(&start.config);
    let mut beads = String::from("bead,x,y,z,mass_kg,fixed,vx,vy,vz\n");
    for (b, x) in start.config.beads.iter().enumerate() {
        let (m, fixed, v) = match model.dofs.bead[b] {
            Some(d) => (mass.diagonal[d], 0, &start.velocity[d..d + 3]),
            None => (0.0, 1, &[0.0; 3][..]),
        };
        writeln!(
            beads,
            "{b},{:?},{:?},{:?},{m:?},{fixed},{:?},{:?},{:?}",
            x.x, x.y, x.z, v[0], v[1], v[2]
        )
        .unwrap();
    }
    std::fs::write(dir.join("beads.csv"), beads).unwrap();
    let mut segments = String::from("a,b,stiffness_n_per_m,natural_length_m\n");
    for s in &model.segments {
        writeln!(
            segments,
            "{},{},{:?},{:?}",
            s.ends[0],
            s.ends[1],
            s.ea / s.natural_length,
            s.natural_length
        )
        .unwrap();
    }
    std::fs::write(dir.join("segments.csv"), segments).unwrap();
    let mut json = format!(
        "{{\"segments\": {}, \"beads\": {}, \"spider_bead\": {}, \"gravity\": [{:?}, {:?}, {:?}], \"omega_bound\": {omega:?}, \"sample_dt\": {sample_dt:?}, \"span\": {span:?}, \"runs\": [",
        model.segments.len(),
        model.beads.len(),
        model.spider_bead().expect("a point-mass spider"),
        model.gravity.x,
        model.gravity.y,
        model.gravity.z,
    );
    let all: Vec<&Run> = runs.iter().chain(fine).collect();
    for (i, r) in all.iter().enumerate() {
        let file = r.name.replace(' ', "-");
        let mut csv = String::from("t,x,y,z\n");
        for s in &r.samples {
            let p = s.position;
            writeln!(csv, "{:?},{:?},{:?},{:?}", s.t, p[0], p[1], p[2]).unwrap();
        }
        std::fs::write(dir.join(format!("{file}.csv")), csv).unwrap();
        write!(
            json,
            "{}{{\"name\": \"{}\", \"csv\": \"{file}.csv\", \"dt\": {:?}, \"steps\": {}, \"seconds\": {:?}, \"cpu_seconds\": {:?}}}",
            if i > 0 { ", " } else { "" },
            r.name,
            r.dt,
            r.steps,
            r.seconds,
            r.cpu
        )
        .unwrap();
    }
    json += "]}\n";
    std::fs::write(dir.join("runs.json"), json).unwrap();
    println!("exported to {}", dir.display());
}
