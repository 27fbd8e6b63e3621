//! `whirl`: the body whirling beneath its moving pivot (§3.2, Figure 4).

use super::{CliError, CommonArgs};
use crate::analysis;
use crate::engine;
use crate::model::whirl::{self, Formulation};
use crate::scene::{self, Overrides, WhirlScene};
use crate::trajectory::{Trajectory, WhirlSample};
use clap::Parser;
use std::fmt::Write;

/// Whirl beneath a support: a spherical pendulum whose pivot circles at radius b with
/// angular speed ω (§3.2). Without --scene, runs eq. (34) with ω = 9 from Figure 4a/4b's
/// initial condition (0.04, 0.01, 0.01, 0.05) for 20 s.
#[derive(Debug, Parser)]
#[command(name = "whirl", version)]
pub struct WhirlArgs {
    #[command(flatten)]
    /// The flags every command takes.
    pub common: CommonArgs,
    /// Angular speed ω of the pivot, rad/s [default: 9].
    #[arg(long, value_name = "RAD_PER_S", allow_negative_numbers = true)]
    pub omega: Option<f64>,
    /// Initial condition θ, θ̇, ζ, ζ̇ (rad, rad/s) [default: 0.04,0.01,0.01,0.05].
    #[arg(long, value_name = "THETA,THETA_DOT,ZETA,ZETA_DOT", allow_negative_numbers = true,
          value_parser = |s: &str| super::parse_list(s, 4, "(theta,theta_dot,zeta,zeta_dot)"))]
    pub ic: Option<super::NumberList>,
    /// Radius b of the pivot's circle, m [default: 0.025].
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub radius: Option<f64>,
    /// Length ℓ of the load-bearing leg, m [default: 0.05].
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub leg: Option<f64>,
}

/// Load the scene and apply the flags.
pub fn scene(args: &WhirlArgs) -> Result<WhirlScene, CliError> {
    let mut overrides = Overrides::default();
    args.common.overrides(&mut overrides);
    overrides.number("whirl.omega", "--omega", args.omega);
    overrides.list("whirl.initial", "--ic", args.ic.clone().map(|l| l.0));
    overrides.number("whirl.pivot_radius", "--radius", args.radius);
    overrides.number("whirl.leg_length", "--leg", args.leg);
    Ok(scene::load_whirl(args.common.scene.as_deref(), &overrides)?)
}

/// Run the `whirl` command: the ODE, the engine or both, then summary and CSV.
pub fn run(args: WhirlArgs) -> Result<(), CliError> {
    let scene = scene(&args)?;
    args.common.check_outputs(&scene)?;
    let ode = args.common.runs_ode().then(|| {
        whirl::solve(
            &scene.params,
            &scene.initial,
            scene.run.t_end,
            &scene.run.ode(),
            Formulation::Cartesian,
        )
    });
    let engine = args.common.runs_engine().then(|| {
        let settings = super::engine_settings(&scene.run, engine::defaults::WHIRL_DT);
        engine::whirl::run(
            &scene.params,
            &scene.initial,
            scene.run.t_end,
            scene.run.sample_dt,
            &settings,
        )
    });
    super::say(&model_summary(&scene));
    if let Some(o) = &ode {
        super::say("[ode]\n");
        super::say(&summary(&scene, o));
    }
    if let Some(e) = &engine {
        super::say(
            &(format!(
                "[engine: rapier, {} steps of {:.3e} s]",
                e.stats.steps, e.stats.dt
            ) + "\n"),
        );
        super::say(&summary(&scene, &e.trajectory));
        super::say(
            &(format!(
                "  leg (spherical joint) drift:  {:.2e} m largest |length − ℓ|",
                e.max_leg_error
            ) + "\n"),
        );
        super::say(
            &(format!(
                "  web sensor contacts:          {}",
                if e.contacts.is_empty() {
                    "none (never reaches z = 0)".to_string()
                } else {
                    e.contacts.len().to_string()
                }
            ) + "\n"),
        );
        for c in e.contacts.iter().take(10) {
            super::say(
                &(format!(
                    "    touches at t = {:.4} s, (x, y) = ({:.4}, {:.4}) m, up to z = {:.2e} m, leaves {}",
                    c.start,
                    c.position[0],
                    c.position[1],
                    c.max_height,
                    c.end
                        .map(|t| format!("at t = {t:.4} s"))
                        .unwrap_or_else(|| "after the run".into())
                ) + "\n"),
            );
        }
    }
    if let (Some(o), Some(e)) = (&ode, &engine) {
        super::say(&super::agreement_summary(
            o,
            &e.trajectory,
            [frequency(o), frequency(&e.trajectory)],
            [jacobi_drift(&scene, o), jacobi_drift(&scene, &e.trajectory)],
            "J/kg (Jacobi integral)",
        ));
    }
    let trajectories = [ode.as_ref(), engine.as_ref().map(|e| &e.trajectory)];
    for t in trajectories.into_iter().flatten() {
        super::write_csv(&args.common, t)?;
    }
    super::write_recordings(&args.common, &scene, trajectories[0], trajectories[1])?;
    for t in trajectories.into_iter().flatten() {
        super::failure(t)?;
    }
    Ok(())
}

/// Frequency of θ between its maxima, Hz.
fn frequency(trajectory: &Trajectory<WhirlSample>) -> Option<f64> {
    let t = trajectory.times();
    let theta: Vec<f64> = trajectory.samples.iter().map(|s| s.theta).collect();
    let rate: Vec<f64> = trajectory.samples.iter().map(|s| s.theta_dot).collect();
    analysis::frequency(&analysis::turning_points(&t, &theta, &rate))
}

/// Largest change of the Jacobi integral along a run, J/kg.
fn jacobi_drift(scene: &WhirlScene, trajectory: &Trajectory<WhirlSample>) -> f64 {
    let p = &scene.params;
    let values: Vec<f64> = trajectory
        .samples
        .iter()
        .map(|s| p.jacobi(s.theta, s.theta_dot, s.zeta, s.zeta_dot))
        .collect();
    analysis::drift(&values)
}

/// The model's own figures for a scene, printed once: the relative equilibria θ± with their
/// stability and the fold of eq. (33).
pub fn model_summary(scene: &WhirlScene) -> String {
    let mut out = String::new();
    let p = &scene.params;
    let _ = writeln!(
        out,
        "whirl {} (ω = {} rad/s, ℓ = {} m, b = {} m, g = {} m/s², {} s)",
        scene.name, p.omega, p.leg_length, p.pivot_radius, p.gravity, scene.run.t_end
    );
    for (label, zeta, root) in [
        ("θ₊ (ζ = 0):", 0.0, p.theta_plus()),
        ("θ₋ (ζ = π):", std::f64::consts::PI, p.theta_minus()),
    ] {
        let _ = match root {
            Some(theta) => {
                let rate = p.growth_rate(theta, zeta);
                writeln!(
                    out,
                    "  {label}   {theta:.6} rad, growth rate {rate:.3e} 1/s ({})",
                    stability(rate)
                )
            }
            None => writeln!(
                out,
                "  {label}   none in its interval (ω = 0, or b = 0 for ζ = π)"
            ),
        };
    }
    let _ = match p.fold_omega_formula() {
        Some(fold) => writeln!(
            out,
            "  fold of eq. (33): ω = {fold:.4} rad/s (formula), extra pair present now: {}",
            !p.fold_pair().is_empty()
        ),
        None => writeln!(
            out,
            "  fold of eq. (33): none — with b ≥ ℓ the ζ = π pair never exists"
        ),
    };
    out
}

/// Summary figures of one whirl trajectory: θ range, height (web contacts), Jacobi drift.
pub fn summary(scene: &WhirlScene, trajectory: &Trajectory<WhirlSample>) -> String {
    let mut out = String::new();
    let p = &scene.params;
    let samples = &trajectory.samples;
    let theta: Vec<f64> = samples.iter().map(|s| s.theta).collect();
    let (lo, hi) = theta
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &t| {
            (a.min(t), b.max(t))
        });
    let _ = writeln!(out, "  θ range:      [{lo:.4}, {hi:.4}] rad");
    let z_max = samples
        .iter()
        .map(|s| s.position[2])
        .fold(f64::NEG_INFINITY, f64::max);
    let above: Vec<&WhirlSample> = samples.iter().filter(|s| s.position[2] > 0.0).collect();
    let _ = writeln!(
        out,
        "  highest z:    {:.5} m ({})",
        z_max,
        if above.is_empty() {
            "never reaches the web plane z = 0".to_string()
        } else {
            format!(
                "z > 0 in {} samples from t = {:.3} s: the body would touch the web",
                above.len(),
                above[0].t
            )
        }
    );
    let start = samples
        .first()
        .map_or(0.0, |s| p.jacobi(s.theta, s.theta_dot, s.zeta, s.zeta_dot));
    let _ = writeln!(
        out,
        "  Jacobi integral drift: {:.2e} J/kg (of {start:.4e})",
        jacobi_drift(scene, trajectory)
    );
    out
}

fn stability(growth_rate: f64) -> &'static str {
    if growth_rate < 1e-6 {
        "linearly stable: a centre"
    } else {
        "unstable"
    }
}
