//! The whirl (§3.2, Figure 4) as a [`Motion`]: a spherical pendulum whose pivot circles at
//! radius b with angular speed ω.

use super::measure::{Measure, MeasureInfo, Needs};
use super::parameters::{param, run_parameters};
use super::{Motion, Runs};
use crate::analysis;
use crate::engine;
use crate::feed::SampleFeed;
use crate::model::whirl::{self, Formulation};
use crate::ode::OdeSettings;
use crate::outcome::Outcome;
use crate::record::view::{Circle, Fixed, Parameter, Pose, Quantity, Series, View};

/// The Jacobi integral per unit mass, J/kg ([`whirl::WhirlParams::jacobi`]): the first
/// integral the whirl's plots compare between the solvers.
const JACOBI: Quantity = Quantity {
    name: "Jacobi integral",
    unit: "J/kg",
};
use crate::scene::{self, Overrides, RunSettings, SceneError, WhirlScene};
use crate::trajectory::{Solver, Trajectory, WhirlSample};
use std::fmt::Write;
use std::path::Path;

impl Motion for WhirlScene {
    type Sample = WhirlSample;
    const COMMAND: &'static str = "whirl";
    const ENGINE_DT: f64 = engine::defaults::WHIRL_DT;
    const FIRST_INTEGRAL: &'static str = "J/kg (Jacobi integral)";
    const MEASURES: &'static [MeasureInfo] = &[
        MeasureInfo::new(
            "z_max_m",
            "m",
            Needs::Any,
            "highest z of the body's centre (z = 0: the web plane)",
        ),
        MeasureInfo::new(
            "touches_web",
            "true/false",
            Needs::Any,
            "the body reaches the web plane z = 0 (§3.2, Figure 4c)",
        ),
        MeasureInfo::new(
            "first_contact_s",
            "s",
            Needs::Any,
            "time of the first touch of z = 0 (an event of the run); empty if none",
        ),
        MeasureInfo::new(
            "contacts",
            "1",
            Needs::Any,
            "number of touches of the web plane",
        ),
        MeasureInfo::new(
            "theta_min_rad",
            "rad",
            Needs::Any,
            "smallest angle θ of the leg from the downward vertical",
        ),
        MeasureInfo::new("theta_max_rad", "rad", Needs::Any, "largest θ"),
        MeasureInfo::new(
            "jacobi0_j_per_kg",
            "J/kg",
            Needs::Model,
            "Jacobi integral of the start (eq. 32)",
        ),
        MeasureInfo::new(
            "jacobi_web_plane_j_per_kg",
            "J/kg",
            Needs::Model,
            "−½ω²(b + ℓ)²: below it a start provably never reaches the web plane",
        ),
        MeasureInfo::new(
            "excluded_by_jacobi",
            "true/false",
            Needs::Model,
            "the Jacobi bound proves the start never reaches z = 0",
        ),
        MeasureInfo::new(
            "z_bound_m",
            "m",
            Needs::Model,
            "highest z the Jacobi integral allows, −ℓ cos θ_max; empty if unbounded",
        ),
    ];

    fn load(file: Option<&Path>, overrides: &Overrides) -> Result<Self, SceneError> {
        scene::load_whirl(file, overrides)
    }
    fn load_text(origin: &Path, text: &str) -> Result<Self, SceneError> {
        scene::load_whirl_from(Some(origin), Some(text), &Overrides::default())
    }
    fn measure(&self, name: &str, runs: &Runs<WhirlSample>) -> Measure {
        let p = &self.params;
        let jacobi = p.initial_jacobi(&self.initial);
        let primary = runs.primary();
        let samples = primary.map_or(&[][..], |o| &o.trajectory.samples[..]);
        let fold = |pick: fn(&WhirlSample) -> f64, max: bool| {
            samples
                .iter()
                .map(pick)
                .reduce(if max { f64::max } else { f64::min })
        };
        match name {
            // The height alone: an ODE sample answers it from its state, with no angles.
            "z_max_m" => Measure::number(samples.iter().map(WhirlSample::z).reduce(f64::max)),
            "touches_web" => primary.map_or(Measure::Missing, |o| {
                Measure::Flag(!o.contacts().is_empty())
            }),
            "first_contact_s" => {
                Measure::number(primary.and_then(|o| o.contacts().first().map(|c| c.start)))
            }
            "contacts" => primary.map_or(Measure::Missing, |o| Measure::Count(o.contacts().len())),
            "theta_min_rad" => Measure::number(fold(WhirlSample::theta, false)),
            "theta_max_rad" => Measure::number(fold(WhirlSample::theta, true)),
            "jacobi0_j_per_kg" => Measure::Number(jacobi),
            "jacobi_web_plane_j_per_kg" => Measure::Number(p.web_plane_jacobi()),
            "excluded_by_jacobi" => Measure::Flag(!p.may_reach_web(&self.initial)),
            "z_bound_m" => Measure::number(
                p.highest_reachable_theta(jacobi)
                    .map(|theta| -p.leg_length * theta.cos()),
            ),
            _ => Measure::Missing,
        }
    }
    fn run_settings(&self) -> &RunSettings {
        &self.run
    }
    /// Measured on `whirl --t-end 2` and `4` (each solver alone; the larger of the two):
    /// 448 bytes a logged sample in the `.rrd`, 312 in the MCAP.
    fn recorded_bytes(&self) -> super::estimate::RecordedBytes {
        super::estimate::RecordedBytes {
            rrd: 448.0,
            mcap: 312.0,
        }
    }
    fn fastest_frequency(&self) -> Option<f64> {
        Some(self.params.fastest_frequency())
    }
    fn solve_ode(&self, settings: &OdeSettings) -> Outcome<WhirlSample> {
        whirl::solve_outcome(
            &self.params,
            &self.initial,
            self.run.t_end,
            settings,
            Formulation::Cartesian,
        )
    }
    fn run_engine(
        &self,
        settings: &engine::EngineSettings,
        feed: Option<&SampleFeed<WhirlSample>>,
    ) -> Outcome<WhirlSample> {
        engine::whirl::run_feeding(
            &self.params,
            &self.initial,
            self.run.t_end,
            self.run.sample_dt,
            settings,
            feed,
        )
    }

    /// The relative equilibria θ± with their stability and the fold of eq. (33).
    fn model_summary(&self) -> String {
        let mut out = String::new();
        let p = &self.params;
        let _ = writeln!(
            out,
            "whirl {} (ω = {} rad/s, ℓ = {} m, b = {} m, g = {} m/s², {} s)",
            self.name, p.omega, p.leg_length, p.pivot_radius, p.gravity, self.run.t_end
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

    /// θ range, height (web contacts), Jacobi drift; for the engine also the leg joint's
    /// drift and the web sensor's contacts.
    fn summary(&self, outcome: &Outcome<WhirlSample>) -> String {
        let mut out = String::new();
        let p = &self.params;
        let trajectory = &outcome.trajectory;
        let samples = &trajectory.samples;
        let (lo, hi) = samples
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
                (a.min(s.theta()), b.max(s.theta()))
            });
        let _ = writeln!(out, "  θ range:      [{lo:.4}, {hi:.4}] rad");
        let z_max = samples
            .iter()
            .map(WhirlSample::z)
            .fold(f64::NEG_INFINITY, f64::max);
        let above: Vec<&WhirlSample> = samples.iter().filter(|s| s.z() > 0.0).collect();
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
        let start = samples.first().map_or(0.0, |s| jacobi(p, s));
        let _ = writeln!(
            out,
            "  Jacobi integral drift: {:.2e} J/kg (of {start:.4e})",
            self.first_integral_drift(trajectory)
        );
        if trajectory.solver == Solver::Engine {
            if let Some(drift) = outcome.stats.constraint_drift {
                let _ = writeln!(
                    out,
                    "  leg (spherical joint) drift:  {drift:.2e} m largest |length − ℓ|"
                );
            }
            let contacts = outcome.contacts();
            let _ = writeln!(
                out,
                "  web sensor contacts:          {}",
                if contacts.is_empty() {
                    "none (never reaches z = 0)".to_string()
                } else {
                    contacts.len().to_string()
                }
            );
            for c in contacts.iter().take(10) {
                let _ = writeln!(
                    out,
                    "    touches at t = {:.4} s, (x, y) = ({:.4}, {:.4}) m, up to z = {:.2e} m, leaves {}",
                    c.start,
                    c.position[0],
                    c.position[1],
                    c.max_height,
                    c.end
                        .map(|t| format!("at t = {t:.4} s"))
                        .unwrap_or_else(|| "after the run".into())
                );
            }
        }
        out
    }

    /// Frequency of θ between its maxima, Hz.
    fn frequency(&self, trajectory: &Trajectory<WhirlSample>) -> Option<f64> {
        let t = trajectory.times();
        let theta: Vec<f64> = trajectory.samples.iter().map(WhirlSample::theta).collect();
        let rate: Vec<f64> = trajectory
            .samples
            .iter()
            .map(WhirlSample::theta_dot)
            .collect();
        analysis::frequency(&analysis::turning_points(&t, &theta, &rate))
    }

    /// Largest change of the Jacobi integral along a run, J/kg.
    fn first_integral_drift(&self, trajectory: &Trajectory<WhirlSample>) -> f64 {
        let p = &self.params;
        let values: Vec<f64> = trajectory.samples.iter().map(|s| jacobi(p, s)).collect();
        analysis::drift(&values)
    }
}

/// The Jacobi integral of a sample, J/kg ([`whirl::WhirlParams::jacobi`]).
fn jacobi(p: &whirl::WhirlParams, s: &WhirlSample) -> f64 {
    let c = s.columns();
    p.jacobi(c.theta, c.theta_dot, c.zeta, c.zeta_dot)
}

fn stability(growth_rate: f64) -> &'static str {
    if growth_rate < 1e-6 {
        "linearly stable: a centre"
    } else {
        "unstable"
    }
}

// ---- the drawing: the pivot circles in z = 0 with the body below it (eq. 30) ----

impl View<WhirlSample> for WhirlScene {
    fn command(&self) -> &'static str {
        "whirl"
    }
    fn case(&self) -> &str {
        &self.name
    }
    fn parameters(&self) -> Vec<Parameter> {
        let p = &self.params;
        let i = &self.initial;
        let mut list = vec![
            param("gravity", p.gravity, "m/s^2"),
            param("leg_length", p.leg_length, "m"),
            param("pivot_radius", p.pivot_radius, "m"),
            param("omega", p.omega, "rad/s"),
            param("theta0", i.theta, "rad"),
            param("theta_dot0", i.theta_dot, "rad/s"),
            param("zeta0", i.zeta, "rad"),
            param("zeta_dot0", i.zeta_dot, "rad/s"),
        ];
        list.extend(run_parameters(&self.run));
        list
    }
    fn fixed(&self) -> Fixed {
        Fixed {
            anchors: Vec::new(),
            circles: vec![Circle {
                name: "pivot_circle",
                centre: [0.0, 0.0, 0.0],
                radius: self.params.pivot_radius,
            }],
            body_radius: 0.08 * self.params.leg_length,
            tension_unit: "N",
        }
    }
    /// Eq. (30): the leg from the pivot (b cos ωt, b sin ωt, 0) to the body.
    fn pose(&self, s: &WhirlSample) -> Pose {
        let c = s.columns();
        let pivot = [c.pivot[0], c.pivot[1], 0.0];
        Pose {
            body: c.position,
            legs: vec![[c.position, pivot]],
            strands: Vec::new(),
            pivot: Some(pivot),
        }
    }
    fn columns(&self) -> Vec<Series> {
        vec![
            Series::new("x", "body x", Quantity::POSITION),
            Series::new("y", "body y", Quantity::POSITION),
            Series::new("z", "body height z", Quantity::POSITION),
            Series::new("theta", "leg angle θ to the vertical", Quantity::ANGLE),
            Series::new("zeta", "azimuth ζ behind the pivot", Quantity::ANGLE),
            // The pivot's path is prescribed (b cos ωt, b sin ωt): drawn, not plotted.
            Series::unplotted("pivot_x", "pivot x", Quantity::POSITION),
            Series::unplotted("pivot_y", "pivot y", Quantity::POSITION),
        ]
    }
    fn own_series(&self) -> Vec<Series> {
        vec![
            Series::new("state/theta_dot", "dθ/dt", Quantity::ANGULAR_RATE),
            Series::new("state/zeta_dot", "dζ/dt", Quantity::ANGULAR_RATE),
            Series::compared("jacobi", "Jacobi integral", JACOBI),
        ]
    }
    fn series(&self, s: &WhirlSample) -> Vec<f64> {
        vec![s.theta_dot(), s.zeta_dot(), jacobi(&self.params, s)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Figure 4b's default run through the ODE, 2 s.
    fn runs() -> (WhirlScene, Runs<WhirlSample>) {
        let mut overrides = Overrides::default();
        overrides.number("run.t_end", "--t-end", Some(2.0));
        let scene = WhirlScene::load(None, &overrides).unwrap();
        let ode = scene.solve_ode(&scene.ode_settings());
        let runs = Runs {
            ode: Some(ode),
            engine: None,
        };
        (scene, runs)
    }

    #[test]
    fn the_height_measure_leaves_the_angles_uncomputed_and_the_angle_measure_computes_them() {
        let (scene, runs) = runs();
        let samples = &runs.ode.as_ref().unwrap().trajectory.samples;
        let Measure::Number(z_max) = scene.measure("z_max_m", &runs) else {
            panic!("z_max_m is a number")
        };
        assert!(samples.iter().all(|s| !s.columns_computed()));
        let Measure::Number(theta_max) = scene.measure("theta_max_rad", &runs) else {
            panic!("theta_max_rad is a number")
        };
        assert!(samples.iter().all(WhirlSample::columns_computed));
        // The height read from the state is the position's z.
        let from_positions = samples
            .iter()
            .map(|s| s.position()[2])
            .fold(f64::MIN, f64::max);
        assert_eq!(z_max, from_positions);
        // The angles of the ODE's Cartesian state start where the scene does.
        let first = samples[0].columns();
        let i = &scene.initial;
        assert!((first.theta - i.theta).abs() < 1e-15, "{}", first.theta);
        assert!((first.zeta - i.zeta).abs() < 1e-15, "{}", first.zeta);
        assert!((first.theta_dot - i.theta_dot).abs() < 1e-14);
        assert!((first.zeta_dot - i.zeta_dot).abs() < 1e-13);
        assert!(theta_max >= i.theta);
    }
}
