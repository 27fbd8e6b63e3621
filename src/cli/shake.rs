//! `shake`: the out-of-plane shaking of §3.1 (Figure 2), pumping or damping.

use super::{CliError, CommonArgs};
use crate::analysis;
use crate::engine;
use crate::model::shake::{self, ShakeRun};
use crate::scene::{self, Overrides, ShakeScene};
use crate::trajectory::{RunEnd, ShakeSample, Trajectory};
use clap::Parser;
use std::fmt::Write;

/// Shake the web out of its plane like a child pumping a swing (§2.2, §3.1). Without
/// --scene, runs Figure 2: pumping from x0 = 1 mm with φ₊ = 30°, φ₋ = 0 (eqs. 25–27).
#[derive(Debug, Parser)]
#[command(name = "shake", version)]
pub struct ShakeArgs {
    #[command(flatten)]
    /// The flags every command takes.
    pub common: CommonArgs,
    /// Strategy: pump (φ₋ while ẋ < 0, φ₊ while ẋ > 0) or damp (the opposite).
    #[arg(long, value_parser = ["pump", "damp"])]
    pub strategy: Option<String>,
    /// Initial displacement x0, m [default: 0.001].
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub x0: Option<f64>,
    /// Leg angle φ₊, degrees in [0, 90) [default: 30].
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub phi_plus: Option<f64>,
    /// Leg angle φ₋, degrees in [0, 90) [default: 0].
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub phi_minus: Option<f64>,
}

/// Load the scene and apply the flags.
pub fn scene(args: &ShakeArgs) -> Result<ShakeScene, CliError> {
    let mut overrides = Overrides::default();
    args.common.overrides(&mut overrides);
    overrides.text("shake.strategy", "--strategy", args.strategy.clone());
    overrides.number("shake.x0", "--x0", args.x0);
    overrides.number("shake.phi_plus_deg", "--phi-plus", args.phi_plus);
    overrides.number("shake.phi_minus_deg", "--phi-minus", args.phi_minus);
    Ok(scene::load_shake(args.common.scene.as_deref(), &overrides)?)
}

/// Run the `shake` command: the ODE, the engine or both, then summary and CSV.
pub fn run(args: ShakeArgs) -> Result<(), CliError> {
    let scene = scene(&args)?;
    args.common.check_outputs(&scene)?;
    let ode = args.common.runs_ode().then(|| {
        shake::solve(
            &scene.params,
            &scene.initial,
            scene.run.t_end,
            &scene.run.ode(),
        )
    });
    let engine = args.common.runs_engine().then(|| {
        let settings = super::engine_settings(&scene.run, engine::defaults::SHAKE_DT);
        let e = engine::shake::run(
            &scene.params,
            &scene.initial,
            scene.run.t_end,
            scene.run.sample_dt,
            &settings,
        );
        let stats = e.stats;
        (
            ShakeRun {
                trajectory: e.trajectory,
                switches: e.switches,
            },
            stats,
        )
    });
    super::say(&model_summary(&scene));
    if let Some(o) = &ode {
        super::say("[ode]\n");
        super::say(&summary(&scene, o));
    }
    let engine = engine.map(|(run, stats)| {
        super::say(
            &(format!(
                "[engine: rapier, {} steps of {:.3e} s]",
                stats.steps, stats.dt
            ) + "\n"),
        );
        super::say(&summary(&scene, &run));
        run
    });
    if let (Some(o), Some(e)) = (&ode, &engine) {
        let p = &scene.params;
        super::say(&super::agreement_summary(
            &o.trajectory,
            &e.trajectory,
            [frequency(&o.trajectory), frequency(&e.trajectory)],
            [
                shake::energy_drift_within_swings(p, &o.trajectory),
                shake::energy_drift_within_swings(p, &e.trajectory),
            ],
            "(energy (10) within swings, relative)",
        ));
        if let (
            RunEnd::Halted {
                t: to,
                position: xo,
            },
            RunEnd::Halted {
                t: te,
                position: xe,
            },
        ) = (&o.trajectory.end, &e.trajectory.end)
        {
            super::say(
                &(format!(
                    "  halt:                         time error {:.2e} s, position error {:.2e} m",
                    te - to,
                    xe - xo
                ) + "\n"),
            );
        }
    }
    for run in [&ode, &engine].into_iter().flatten() {
        super::write_csv(&args.common, &run.trajectory)?;
    }
    super::write_recordings(
        &args.common,
        &scene,
        ode.as_ref().map(|r| &r.trajectory),
        engine.as_ref().map(|r| &r.trajectory),
    )?;
    for run in [&ode, &engine].into_iter().flatten() {
        super::failure(&run.trajectory)?;
    }
    Ok(())
}

/// Frequency between the maxima of x, Hz.
fn frequency(trajectory: &Trajectory<ShakeSample>) -> Option<f64> {
    let (t, x, v) = (
        trajectory.times(),
        trajectory.column("x").unwrap_or_default(),
        trajectory.column("vx").unwrap_or_default(),
    );
    analysis::frequency(&analysis::turning_points(&t, &x, &v))
}

/// The model's own figures for a scene, printed once: the exact small-amplitude frequency
/// beside eq. (24), and the amplitude change per cycle of eq. (29).
pub fn model_summary(scene: &ShakeScene) -> String {
    let mut out = String::new();
    let p = &scene.params;
    let _ = writeln!(
        out,
        "shake {} ({} strategy, φ₊ = {:.1}°, φ₋ = {:.1}°, x0 = {} m, {} s)",
        scene.name,
        p.strategy.name(),
        p.phi_plus.to_degrees(),
        p.phi_minus.to_degrees(),
        scene.initial.x,
        scene.run.t_end
    );
    let _ = writeln!(
        out,
        "  small-amplitude frequency:     {:.4} Hz at φ₋, {:.4} Hz at φ₊ (eq. 24 with h → 0: {:.4} Hz)",
        p.small_amplitude_frequency(p.phi_minus),
        p.small_amplitude_frequency(p.phi_plus),
        p.paper_frequency()
    );
    out
}

/// Summary figures of a shake run: frequency, amplitude per cycle, halt, energy drift.
pub fn summary(scene: &ShakeScene, run: &ShakeRun) -> String {
    let mut out = String::new();
    let p = &scene.params;
    let traj = &run.trajectory;
    let (t, x, v) = (
        traj.times(),
        traj.column("x").unwrap_or_default(),
        traj.column("vx").unwrap_or_default(),
    );
    let points = analysis::turning_points(&t, &x, &v);
    match analysis::frequency(&points) {
        Some(f) => {
            let _ = writeln!(out, "  frequency (between maxima):    {f:.4} Hz");
        }
        None => {
            let _ = writeln!(
                out,
                "  frequency:                     fewer than two maxima in the run"
            );
        }
    }
    let gains = analysis::amplitude_per_cycle(&points);
    if !gains.is_empty() {
        let mut list: Vec<String> = gains.iter().map(|g| format!("{:+.3}", g * 1e3)).collect();
        if list.len() > 10 {
            let tail = list.split_off(list.len() - 3);
            list.truncate(5);
            list.push("…".into());
            list.extend(tail);
        }
        let _ = writeln!(
            out,
            "  amplitude change per cycle:    [{}] mm (eq. 29: ±{:.3} mm)",
            list.join(", "),
            p.amplitude_change_per_cycle() * 1e3
        );
    }
    if let Some(s) = traj.samples.iter().find(|s| s.x.abs() >= 0.1) {
        let _ = writeln!(out, "  reaches |x| = 10 cm at:        t = {:.4} s", s.t);
    }
    // The paper's measure (§3.1): complete oscillations since t = 0 over their duration.
    let maxima: Vec<_> = run
        .switches
        .iter()
        .filter(|s| s.phi_after == p.posture(-1.0))
        .collect();
    if let Some(last) = maxima.last() {
        let _ = writeln!(
            out,
            "  {} oscillations from t = 0:     {:.4} s, {:.4} Hz (maximum {:.2} mm)",
            maxima.len(),
            last.t,
            maxima.len() as f64 / last.t,
            last.x * 1e3
        );
    }
    let _ = writeln!(
        out,
        "  turning points (switches):     {}",
        run.switches.len()
    );
    if let crate::trajectory::RunEnd::Halted { t, position } = traj.end {
        let _ = writeln!(
            out,
            "  halted (Filippov pseudo-equilibrium) at t = {t:.6} s, x = {:.4} mm (between h sin φ₋ = {:.4} and h sin φ₊ = {:.4} mm)",
            position * 1e3,
            p.swing_centre(p.phi_minus) * 1e3,
            p.swing_centre(p.phi_plus) * 1e3
        );
    }
    let change = shake::energy_drift_within_swings(p, traj);
    if p.damping > 0.0 {
        let _ = writeln!(
            out,
            "  energy lost within a swing:    up to {change:.2e} (relative; damping c = {} N·s/m)",
            p.damping
        );
        let _ = writeln!(
            out,
            "  balanced amplitude (linear estimate): {:.4} m",
            p.balanced_amplitude()
        );
    } else {
        let _ = writeln!(
            out,
            "  energy (10) drift within swings: {change:.2e} (relative)"
        );
    }
    out
}
