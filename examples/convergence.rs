//! Convergence study of the engine against the ODE: error against engine step for every
//! scene, as the markdown tables of docs/validation.md.
//!
//! Run: `cargo run --release --example convergence` (about a minute on 2 cores), or
//! `... -- web3d` for some of the tables.
//! The ODE reference is integrated at rtol = 1e-12, atol = 1e-14 on the same sample grid.

use webdyn::analysis;
use webdyn::engine::{EngineSettings, shake, vibrate, whirl};
use webdyn::model::shake::{self as shake_model, ShakeInitial, ShakeParams, Strategy};
use webdyn::model::vibrate::{self as vibrate_model, StrandWeb, VibrateInitial, Web};
use webdyn::model::whirl::{self as whirl_model, Formulation, WhirlInitial, WhirlParams};
use webdyn::ode::OdeSettings;
use webdyn::trajectory::{RunEnd, ShakeSample, Trajectory};

const SAMPLE_DT: f64 = 1e-3;
const DIVISIONS: [usize; 6] = [1, 2, 4, 8, 16, 32];

fn reference() -> OdeSettings {
    OdeSettings {
        rtol: 1e-12,
        atol: 1e-14,
        sample_dt: SAMPLE_DT,
        max_step: f64::INFINITY,
    }
}

fn maxima(t: &Trajectory<ShakeSample>) -> Vec<f64> {
    let (time, x, v) = (t.times(), t.column("x").unwrap(), t.column("vx").unwrap());
    analysis::maxima(&analysis::turning_points(&time, &x, &v))
}

fn order(errors: &[f64], i: usize) -> String {
    if i == 0 || errors[i] <= 0.0 {
        "".into()
    } else {
        format!("{:.2}", (errors[i - 1] / errors[i]).log2())
    }
}

fn shake_tables() {
    println!("### Shake, Figure 2 (pump from 1 mm, 0.5 s; damp from 90 mm, 1 s)\n");
    println!(
        "| dt (s) | pump: max position error (m) | order | pump: 4th maximum error (m) | pump: frequency error (Hz) | damp: max position error (m) | order | damp: halt time error (s) | damp: halt position error (m) |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    let pump = ShakeParams::paper();
    let damp = ShakeParams {
        strategy: Strategy::Damp,
        ..pump
    };
    let pump_ic = ShakeInitial {
        x: 0.001,
        vx: 0.0,
        phi: 0.0,
    };
    let damp_ic = ShakeInitial {
        x: 0.09,
        vx: 0.0,
        phi: 0.0,
    };
    let pump_ode = shake_model::solve(&pump, &pump_ic, 0.5, &reference());
    let damp_ode = shake_model::solve(&damp, &damp_ic, 1.0, &reference());
    let pump_maxima = maxima(&pump_ode.trajectory);
    let frequency = |t: &Trajectory<ShakeSample>| {
        let (time, x, v) = (t.times(), t.column("x").unwrap(), t.column("vx").unwrap());
        analysis::frequency(&analysis::turning_points(&time, &x, &v)).unwrap()
    };
    let pump_frequency = frequency(&pump_ode.trajectory);
    let RunEnd::Halted {
        t: t_halt,
        position: x_halt,
    } = damp_ode.trajectory.end
    else {
        panic!("the ODE's damped run did not halt")
    };
    let (mut pe, mut de) = (Vec::new(), Vec::new());
    for (i, n) in DIVISIONS.iter().enumerate() {
        let settings = EngineSettings::new(SAMPLE_DT / *n as f64);
        let p = shake::run(&pump, &pump_ic, 0.5, SAMPLE_DT, &settings);
        let d = shake::run(&damp, &damp_ic, 1.0, SAMPLE_DT, &settings);
        pe.push(analysis::agreement(&pump_ode.trajectory, &p.trajectory).max_position_error);
        de.push(analysis::agreement(&damp_ode.trajectory, &d.trajectory).max_position_error);
        let m = maxima(&p.trajectory);
        let RunEnd::Halted { t, position } = d.trajectory.end else {
            panic!("the engine's damped run did not halt")
        };
        println!(
            "| {:.3e} | {:.2e} | {} | {:.2e} | {:.2e} | {:.2e} | {} | {:.2e} | {:.2e} |",
            settings.dt,
            pe[i],
            order(&pe, i),
            (m[3] - pump_maxima[3]).abs(),
            (frequency(&p.trajectory) - pump_frequency).abs(),
            de[i],
            order(&de, i),
            (t - t_halt).abs(),
            (position - x_halt).abs()
        );
    }
    println!();
}

fn whirl_tables() {
    println!("### Whirl, Figure 4 (largest position error over the horizon)\n");
    println!(
        "| dt (s) | 4a, 20 s (m) | order | 4b, 5 s (m) | order | 4b, 20 s (m) | 4c, 2 s (m) | order | 4c, 20 s (m) | 4a leg drift (m) |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    let cases = [
        (5.0, WhirlInitial::figure_4ab()),
        (9.0, WhirlInitial::figure_4ab()),
        (12.0, WhirlInitial::figure_4c()),
    ];
    let refs: Vec<_> = cases
        .iter()
        .map(|(w, ic)| {
            whirl_model::solve(
                &WhirlParams::paper(*w),
                ic,
                20.0,
                &reference(),
                Formulation::Cartesian,
            )
        })
        .collect();
    let err_until = |a: &Trajectory<_>, b: &Trajectory<_>, t_max: f64| {
        let n = (t_max / SAMPLE_DT).round() as usize + 1;
        let cut = |t: &Trajectory<webdyn::trajectory::WhirlSample>| Trajectory {
            samples: t.samples[..n].to_vec(),
            ..t.clone()
        };
        analysis::agreement(&cut(a), &cut(b)).max_position_error
    };
    let (mut e4a, mut e4b, mut e4c) = (Vec::new(), Vec::new(), Vec::new());
    for (i, n) in DIVISIONS.iter().enumerate() {
        let settings = EngineSettings::new(SAMPLE_DT / *n as f64);
        let runs: Vec<_> = cases
            .iter()
            .map(|(w, ic)| whirl::run(&WhirlParams::paper(*w), ic, 20.0, SAMPLE_DT, &settings))
            .collect();
        e4a.push(err_until(&refs[0], &runs[0].trajectory, 20.0));
        e4b.push(err_until(&refs[1], &runs[1].trajectory, 5.0));
        e4c.push(err_until(&refs[2], &runs[2].trajectory, 2.0));
        println!(
            "| {:.3e} | {:.2e} | {} | {:.2e} | {} | {:.2e} | {:.2e} | {} | {:.2e} | {:.1e} |",
            settings.dt,
            e4a[i],
            order(&e4a, i),
            e4b[i],
            order(&e4b, i),
            err_until(&refs[1], &runs[1].trajectory, 20.0),
            e4c[i],
            order(&e4c, i),
            err_until(&refs[2], &runs[2].trajectory, 20.0),
            runs[0].stats.constraint_drift.unwrap_or(f64::NAN)
        );
    }
    println!();
}

fn vibrate_tables() {
    println!("### Vibrate, Figure 5 (three strands; position error over the first second)\n");
    println!("| dt (s) | 5a (m) | order | 5b (m) | order | orbit class over 3 s (5a, 5b) |");
    println!("| --- | --- | --- | --- | --- | --- |");
    let web = StrandWeb::paper();
    let ics = [VibrateInitial::figure_5a(), VibrateInitial::figure_5b()];
    let refs: Vec<_> = ics
        .iter()
        .map(|ic| vibrate_model::solve(&Web::Strands(web.clone()), ic, 3.0, &reference()))
        .collect();
    let class = |t: &Trajectory<webdyn::trajectory::VibrateSample>| {
        let c = |n: &str| t.column(n).unwrap();
        analysis::orbit_class(&c("x"), &c("y"), &c("vx"), &c("vy"))
            .0
            .name()
    };
    let (mut ea, mut eb) = (Vec::new(), Vec::new());
    for (i, n) in DIVISIONS.iter().enumerate() {
        let settings = EngineSettings::new(SAMPLE_DT / *n as f64);
        let runs: Vec<_> = ics
            .iter()
            .map(|ic| vibrate::run(&web, ic, 3.0, SAMPLE_DT, &settings).trajectory)
            .collect();
        let first_second = |a: &Trajectory<_>, b: &Trajectory<_>| {
            let cut = |t: &Trajectory<webdyn::trajectory::VibrateSample>| Trajectory {
                samples: t.samples[..1001].to_vec(),
                ..t.clone()
            };
            analysis::agreement(&cut(a), &cut(b)).max_position_error
        };
        ea.push(first_second(&refs[0], &runs[0]));
        eb.push(first_second(&refs[1], &runs[1]));
        println!(
            "| {:.3e} | {:.2e} | {} | {:.2e} | {} | {}, {} (ODE: {}, {}) |",
            settings.dt,
            ea[i],
            order(&ea, i),
            eb[i],
            order(&eb, i),
            class(&runs[0]),
            class(&runs[1]),
            class(&refs[0]),
            class(&refs[1])
        );
    }
    println!();
    println!("### Vibrate, small oscillations about the centre (eq. 16), x0 = 0.1 mm, 2 s\n");
    println!("| dt (s) | N = 3: relative frequency error | N = 4 | N = 6 |");
    println!("| --- | --- | --- | --- |");
    for n in DIVISIONS {
        let settings = EngineSettings::new(SAMPLE_DT / n as f64);
        let mut row = format!("| {:.3e} |", settings.dt);
        for strands in [3usize, 4, 6] {
            let (m, k, l0, a) = (0.2e-3, 18.0 * std::f64::consts::PI * 1e-2, 0.17, 0.03);
            let web = StrandWeb::regular(strands, m, k, l0, a);
            let ic = VibrateInitial {
                x: 1e-4,
                vx: 0.0,
                y: 0.0,
                vy: 0.0,
            };
            let t = vibrate::run(&web, &ic, 2.0, SAMPLE_DT, &settings).trajectory;
            let c = |n: &str| t.column(n).unwrap();
            let f = analysis::frequency(&analysis::turning_points(&t.times(), &c("x"), &c("vx")))
                .unwrap();
            let expected = StrandWeb::regular_frequency(strands, m, k, l0, a);
            row += &format!(" {:.2e} |", (f - expected).abs() / expected);
        }
        println!("{row}");
    }
    println!();
}

/// The same errors without the leapfrog start (`EngineSettings::with_half_kick(false)`):
/// rapier's plain kick-drift step from v(0), first order.
fn ablation_table() {
    println!("### Without the leapfrog half-kick (first order)\n");
    println!(
        "| dt (s) | shake pump: 4th maximum error (m) | whirl 4a, 20 s (m) | whirl 4b, 5 s (m) | vibrate 5a, 1 s (m) | vibrate 5b, 1 s (m) |"
    );
    println!("| --- | --- | --- | --- | --- | --- |");
    let pump = ShakeParams::paper();
    let pump_ic = ShakeInitial {
        x: 0.001,
        vx: 0.0,
        phi: 0.0,
    };
    let pump_ode = maxima(&shake_model::solve(&pump, &pump_ic, 0.5, &reference()).trajectory);
    let whirls: Vec<_> = [(5.0, 20.0), (9.0, 5.0)]
        .iter()
        .map(|&(w, t)| {
            let p = WhirlParams::paper(w);
            let ic = WhirlInitial::figure_4ab();
            (
                p,
                ic,
                t,
                whirl_model::solve(&p, &ic, t, &reference(), Formulation::Cartesian),
            )
        })
        .collect();
    let web = StrandWeb::paper();
    let vibs: Vec<_> = [VibrateInitial::figure_5a(), VibrateInitial::figure_5b()]
        .into_iter()
        .map(|ic| {
            (
                ic,
                vibrate_model::solve(&Web::Strands(web.clone()), &ic, 1.0, &reference()),
            )
        })
        .collect();
    for n in [1usize, 2, 4] {
        let settings = EngineSettings::new(SAMPLE_DT / n as f64).with_half_kick(false);
        let m = maxima(&shake::run(&pump, &pump_ic, 0.5, SAMPLE_DT, &settings).trajectory);
        let mut row = format!(
            "| {:.3e} | {:.2e} |",
            settings.dt,
            (m[3] - pump_ode[3]).abs()
        );
        for (p, ic, t, ode) in &whirls {
            let e = whirl::run(p, ic, *t, SAMPLE_DT, &settings);
            row += &format!(
                " {:.2e} |",
                analysis::agreement(ode, &e.trajectory).max_position_error
            );
        }
        for (ic, ode) in &vibs {
            let e = vibrate::run(&web, ic, 1.0, SAMPLE_DT, &settings);
            row += &format!(
                " {:.2e} |",
                analysis::agreement(ode, &e.trajectory).max_position_error
            );
        }
        println!("{row}");
    }
    println!();
}

/// The 3D web (web3d): §2.2's strand as a 3D web (pump, 0.5 s), the three-string web
/// passive (3 s), pumping (1 s) and damping into sliding (2 s).
fn web3d_tables() {
    use webdyn::model::web3d::{self as web3d_model, Web3dInitial, Web3dParams, Web3dStrategy};
    println!("### Web3d (the web in 3D)\n");
    println!(
        "| dt (s) | strand (2.2) pump 0.5 s: max position error (m) | order | passive 3 strands 3 s | order | pump 3 strands 1 s | order | damp 3 strands 2 s | order |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    let paper = Web3dParams::paper();
    let strand = Web3dParams {
        anchors: vec![[0.0, 0.2, 0.0], [0.0, -0.2, 0.0]],
        stiffness: vec![paper.stiffness[0]; 2],
        natural_length: 0.1,
        ..paper.clone()
    };
    let at = |position: [f64; 3]| Web3dInitial {
        position,
        velocity: [0.0; 3],
        phi: 0.0,
    };
    let cases = [
        (strand, at([0.0, 0.0, 0.001]), 0.5),
        (
            Web3dParams {
                strategy: Web3dStrategy::None,
                ..paper.clone()
            },
            at([0.02, 0.05, 0.001]),
            3.0,
        ),
        (paper.clone(), at([0.02, 0.05, 0.001]), 1.0),
        (
            Web3dParams {
                strategy: Web3dStrategy::Damp,
                ..paper.clone()
            },
            at([0.02, 0.05, 0.02]),
            2.0,
        ),
    ];
    let references: Vec<_> = cases
        .iter()
        .map(|(p, ic, t)| web3d_model::solve(p, ic, *t, &reference()).trajectory)
        .collect();
    let mut errors = vec![Vec::new(); cases.len()];
    for (i, n) in DIVISIONS.iter().enumerate() {
        let settings = EngineSettings::new(SAMPLE_DT / *n as f64);
        let mut row = format!("| {:.3e} |", SAMPLE_DT / *n as f64);
        for (c, (p, ic, t)) in cases.iter().enumerate() {
            let e = webdyn::engine::web3d::run(p, ic, *t, SAMPLE_DT, &settings);
            let error = analysis::agreement(&references[c], &e.trajectory).max_position_error;
            errors[c].push(error);
            row.push_str(&format!(" {error:.2e} | {} |", order(&errors[c], i)));
        }
        println!("{row}");
    }
    println!();
}

/// All tables, or only those named on the command line (`shake whirl vibrate web3d
/// ablation`).
fn main() {
    let only: Vec<String> = std::env::args().skip(1).collect();
    let wanted = |name: &str| only.is_empty() || only.iter().any(|o| o == name);
    let tables: [(&str, fn()); 5] = [
        ("shake", shake_tables),
        ("whirl", whirl_tables),
        ("vibrate", vibrate_tables),
        ("web3d", web3d_tables),
        ("ablation", ablation_table),
    ];
    for (name, table) in tables {
        if wanted(name) {
            table();
        }
    }
}
