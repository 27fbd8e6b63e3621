//! `whirl`: the body whirling beneath its moving pivot (§3.2, Figure 4).

use super::{CliError, CommonArgs};
use crate::analysis;
use crate::model::whirl::{self, Formulation};
use crate::scene::{self, Overrides, WhirlScene};
use crate::trajectory::{Trajectory, WhirlSample};
use clap::Parser;

/// Whirl beneath a support: a spherical pendulum whose pivot circles at radius b with
/// angular speed ω (§3.2). Without --scene, runs eq. (34) with ω = 9 from Figure 4a/4b's
/// initial condition (0.04, 0.01, 0.01, 0.05) for 20 s.
#[derive(Debug, Parser)]
#[command(name = "whirl", version)]
pub struct WhirlArgs {
    #[command(flatten)]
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

/// Run the `whirl` command.
pub fn run(args: WhirlArgs) -> Result<(), CliError> {
    let scene = scene(&args)?;
    args.common.check_outputs(&scene)?;
    let trajectory = whirl::solve(
        &scene.params,
        &scene.initial,
        scene.run.t_end,
        &scene.run.ode(),
        Formulation::Cartesian,
    );
    print_summary(&scene, &trajectory);
    super::write_csv(&args.common, &trajectory)?;
    super::write_recordings(&args.common, &scene, &trajectory, None)?;
    super::failure(&trajectory)
}

/// Summary figures of a whirl run: relative equilibria, height, web contacts, Jacobi drift.
pub fn print_summary(scene: &WhirlScene, trajectory: &Trajectory<WhirlSample>) {
    let p = &scene.params;
    println!(
        "whirl {} (ω = {} rad/s, ℓ = {} m, b = {} m, g = {} m/s², {} s)",
        scene.name, p.omega, p.leg_length, p.pivot_radius, p.gravity, scene.run.t_end
    );
    let theta_plus = p.theta_plus();
    let theta_minus = p.theta_minus();
    println!(
        "  θ₊ (ζ = 0):   {theta_plus:.6} rad, growth rate {:.2e} 1/s ({})",
        p.growth_rate(theta_plus, 0.0),
        stability(p.growth_rate(theta_plus, 0.0))
    );
    println!(
        "  θ₋ (ζ = π):   {theta_minus:.6} rad, growth rate {:.3} 1/s ({})",
        p.growth_rate(theta_minus, std::f64::consts::PI),
        stability(p.growth_rate(theta_minus, std::f64::consts::PI))
    );
    println!(
        "  fold of eq. (33): ω = {:.4} rad/s (formula), extra pair present now: {}",
        p.fold_omega_formula(),
        !p.fold_pair().is_empty()
    );
    let samples = &trajectory.samples;
    let theta: Vec<f64> = samples.iter().map(|s| s.theta).collect();
    let (lo, hi) = theta
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &t| {
            (a.min(t), b.max(t))
        });
    println!("  θ range:      [{lo:.4}, {hi:.4}] rad");
    let z_max = samples
        .iter()
        .map(|s| s.position[2])
        .fold(f64::NEG_INFINITY, f64::max);
    let above: Vec<&WhirlSample> = samples.iter().filter(|s| s.position[2] > 0.0).collect();
    println!(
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
    let jacobi: Vec<f64> = samples
        .iter()
        .map(|s| p.jacobi(s.theta, s.theta_dot, s.zeta, s.zeta_dot))
        .collect();
    println!(
        "  Jacobi integral drift: {:.2e} J/kg (of {:.4e})",
        analysis::drift(&jacobi),
        jacobi.first().copied().unwrap_or(0.0)
    );
}

fn stability(growth_rate: f64) -> &'static str {
    if growth_rate < 1e-6 {
        "linearly stable: a centre"
    } else {
        "unstable"
    }
}
