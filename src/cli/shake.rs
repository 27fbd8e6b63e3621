//! `shake`: the out-of-plane shaking of §3.1 (Figure 2), pumping or damping.

use super::{CliError, CommonArgs};
use crate::analysis;
use crate::model::shake::{self, ShakeRun};
use crate::scene::{self, Overrides, ShakeScene};
use clap::Parser;

/// Shake the web out of its plane like a child pumping a swing (§2.2, §3.1). Without
/// --scene, runs Figure 2: pumping from x0 = 1 mm with φ₊ = 30°, φ₋ = 0 (eqs. 25–27).
#[derive(Debug, Parser)]
#[command(name = "shake", version)]
pub struct ShakeArgs {
    #[command(flatten)]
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

/// Run the `shake` command.
pub fn run(args: ShakeArgs) -> Result<(), CliError> {
    let scene = scene(&args)?;
    args.common.check_outputs(&scene)?;
    let run = shake::solve(
        &scene.params,
        &scene.initial,
        scene.run.t_end,
        &scene.run.ode(),
    );
    print_summary(&scene, &run);
    super::write_csv(&args.common, &run.trajectory)?;
    super::write_recordings(&args.common, &scene, &run.trajectory, None)?;
    super::failure(&run.trajectory)
}

/// Summary figures of a shake run: frequency, amplitude per cycle, halt, energy drift.
pub fn print_summary(scene: &ShakeScene, run: &ShakeRun) {
    let p = &scene.params;
    let traj = &run.trajectory;
    println!(
        "shake {} ({} strategy, φ₊ = {:.1}°, φ₋ = {:.1}°, x0 = {} m, {} s)",
        scene.name,
        p.strategy.name(),
        p.phi_plus.to_degrees(),
        p.phi_minus.to_degrees(),
        scene.initial.x,
        scene.run.t_end
    );
    let (t, x, v) = (
        traj.times(),
        traj.column("x").unwrap_or_default(),
        traj.column("vx").unwrap_or_default(),
    );
    let points = analysis::turning_points(&t, &x, &v);
    match analysis::frequency(&points) {
        Some(f) => println!("  frequency (between maxima):    {f:.4} Hz"),
        None => println!("  frequency:                     fewer than two maxima in the run"),
    }
    println!(
        "  small-amplitude frequency:     {:.4} Hz at φ₋, {:.4} Hz at φ₊ (eq. 24 with h → 0: {:.4} Hz)",
        p.small_amplitude_frequency(p.phi_minus),
        p.small_amplitude_frequency(p.phi_plus),
        p.paper_frequency()
    );
    let gains = analysis::amplitude_per_cycle(&points);
    if !gains.is_empty() {
        let list: Vec<String> = gains.iter().map(|g| format!("{:+.3}", g * 1e3)).collect();
        println!(
            "  amplitude change per cycle:    [{}] mm (eq. 29: ±{:.3} mm)",
            list.join(", "),
            p.amplitude_change_per_cycle() * 1e3
        );
    }
    if let Some(s) = traj.samples.iter().find(|s| s.x.abs() >= 0.1) {
        let cycles = points.iter().filter(|q| q.maximum && q.t <= s.t).count();
        println!(
            "  reaches |x| = 10 cm at:        t = {:.4} s (after {cycles} maxima)",
            s.t
        );
    }
    println!("  turning points (switches):     {}", run.switches.len());
    if let crate::trajectory::RunEnd::Halted { t, position } = traj.end {
        println!(
            "  halted (Filippov pseudo-equilibrium) at t = {t:.6} s, x = {:.4} mm (between 0 and h sin φ₊ = {:.4} mm)",
            position * 1e3,
            p.leg_length * p.phi_plus.sin() * 1e3
        );
    }
    println!(
        "  energy (10) drift within swings: {:.2e} (relative)",
        shake::energy_drift_within_swings(p, traj)
    );
}
