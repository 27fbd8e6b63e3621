//! The shake (§2.2, §3.1, Figure 2) as a [`Motion`]: the web flexed out of its plane,
//! pumped like a swing or damped to a halt.

use super::measure::{Measure, MeasureInfo, Needs};
use super::parameters::{param, run_parameters, text};
use super::{Motion, Runs};
use crate::analysis;
use crate::engine;
use crate::feed::SampleFeed;
use crate::model::shake;
use crate::ode::OdeSettings;
use crate::outcome::Outcome;
use crate::record::view::{Fixed, Parameter, Pose, Quantity, Series, Strand, View};
use crate::scene::{self, Overrides, RunSettings, SceneError, ShakeScene};
use crate::trajectory::{RunEnd, ShakeSample, Trajectory};
use std::fmt::Write;
use std::path::Path;

impl Motion for ShakeScene {
    type Sample = ShakeSample;
    const COMMAND: &'static str = "shake";
    const ENGINE_DT: f64 = engine::defaults::SHAKE_DT;
    const FIRST_INTEGRAL: &'static str = "(energy (10) within swings, relative)";

    const MEASURES: &'static [MeasureInfo] = &[
        MeasureInfo::new(
            "amplitude_m",
            "m",
            Needs::Any,
            "half the peak-to-peak of the last full swing (a maximum and the minimum after it): the amplitude after t_end",
        ),
        MeasureInfo::new("max_abs_x_m", "m", Needs::Any, "largest |x| over the run"),
        MeasureInfo::new(
            "growth_per_cycle_m",
            "m",
            Needs::Any,
            "mean change of the maximum from one cycle to the next (eq. 29 without damping)",
        ),
        MeasureInfo::new("cycles", "1", Needs::Any, "maxima of x in the run"),
        MeasureInfo::new(
            "halted",
            "true/false",
            Needs::Any,
            "the motion stopped at a Filippov pseudo-equilibrium (§3.1's damping strategy)",
        ),
        MeasureInfo::new(
            "halt_time_s",
            "s",
            Needs::Any,
            "time of the halt; empty if none",
        ),
        MeasureInfo::new(
            "halt_x_m",
            "m",
            Needs::Any,
            "where the body rests after the halt; empty if none",
        ),
        MeasureInfo::new(
            "settled_amplitude_m",
            "m",
            Needs::Any,
            "mean half-swing of the last five cycles, where pumping balances dissipation; empty with fewer than five",
        ),
        MeasureInfo::new(
            "settled",
            "true/false",
            Needs::Any,
            "the last half-swing is within 0.1 % of the one before (needs five cycles)",
        ),
        MeasureInfo::new(
            "damping_ratio",
            "1",
            Needs::Model,
            "c/(2mω) at the small-amplitude frequency",
        ),
        MeasureInfo::new(
            "balanced_amplitude_estimate_m",
            "m",
            Needs::Model,
            "linear estimate of the settled amplitude, 2mωh(sin φ₊ − sin φ₋)/(πc)",
        ),
        MeasureInfo::new(
            "growth_per_cycle_model_m",
            "m",
            Needs::Model,
            "eq. (29)'s change of the amplitude per cycle",
        ),
    ];

    fn load(file: Option<&Path>, overrides: &Overrides) -> Result<Self, SceneError> {
        scene::load_shake(file, overrides)
    }
    fn load_text(origin: &Path, text: &str) -> Result<Self, SceneError> {
        scene::load_shake_from(Some(origin), Some(text), &Overrides::default())
    }
    fn measure(&self, name: &str, runs: &Runs<ShakeSample>) -> Measure {
        let p = &self.params;
        match name {
            "damping_ratio" => return Measure::number(Some(p.damping_ratio())),
            "balanced_amplitude_estimate_m" => {
                return Measure::number(Some(p.balanced_amplitude()));
            }
            "growth_per_cycle_model_m" => {
                return Measure::number(Some(p.amplitude_change_per_cycle()));
            }
            _ => {}
        }
        let Some(outcome) = runs.primary() else {
            return Measure::Missing;
        };
        let traj = &outcome.trajectory;
        // Half the peak-to-peak of each cycle: a maximum (the switch to φ₋) and the minimum
        // after it.
        let switches = outcome.switches();
        let swings: Vec<f64> = switches
            .windows(2)
            .filter(|w| w[0].phi_after == p.posture(-1.0))
            .map(|w| 0.5 * (w[0].position[0] - w[1].position[0]))
            .collect();
        let tail = &swings[swings.len().saturating_sub(5)..];
        let halt = match traj.end {
            RunEnd::Halted { t, position } => Some((t, position)),
            _ => None,
        };
        let points = || {
            analysis::turning_points(
                &traj.times(),
                &traj.column("x").unwrap_or_default(),
                &traj.column("vx").unwrap_or_default(),
            )
        };
        match name {
            "amplitude_m" => Measure::number(swings.last().copied()),
            "max_abs_x_m" => {
                Measure::number(traj.samples.iter().map(|s| s.x.abs()).reduce(f64::max))
            }
            "growth_per_cycle_m" => {
                let gains = analysis::amplitude_per_cycle(&points());
                Measure::number(
                    (!gains.is_empty()).then(|| gains.iter().sum::<f64>() / gains.len() as f64),
                )
            }
            "cycles" => Measure::Count(analysis::maxima(&points()).len()),
            "halted" => Measure::Flag(halt.is_some()),
            "halt_time_s" => Measure::number(halt.map(|h| h.0)),
            "halt_x_m" => Measure::number(halt.map(|h| h.1)),
            "settled_amplitude_m" => {
                Measure::number((tail.len() == 5).then(|| tail.iter().sum::<f64>() / 5.0))
            }
            "settled" => {
                Measure::Flag(tail.len() == 5 && (tail[4] - tail[3]).abs() < 1e-3 * tail[4])
            }
            _ => Measure::Missing,
        }
    }
    fn run_settings(&self) -> &RunSettings {
        &self.run
    }
    /// Measured on `shake --t-end 2` and `4` (each solver alone; the larger of the two):
    /// 311 bytes a logged sample in the `.rrd`, 219 in the MCAP.
    fn recorded_bytes(&self) -> super::estimate::RecordedBytes {
        super::estimate::RecordedBytes {
            rrd: 311.0,
            mcap: 220.0,
        }
    }
    fn fastest_frequency(&self) -> Option<f64> {
        Some(self.params.fastest_frequency())
    }
    fn damping_rate(&self) -> Option<f64> {
        Some(self.params.damping_rate())
    }
    fn solve_ode(&self, settings: &OdeSettings) -> Outcome<ShakeSample> {
        shake::solve_outcome(&self.params, &self.initial, self.run.t_end, settings)
    }
    fn run_engine(
        &self,
        settings: &engine::EngineSettings,
        feed: Option<&SampleFeed<ShakeSample>>,
    ) -> Outcome<ShakeSample> {
        engine::shake::run_feeding(
            &self.params,
            &self.initial,
            self.run.t_end,
            self.run.sample_dt,
            settings,
            feed,
        )
    }

    /// The exact small-amplitude frequency beside eq. (24), and the amplitude change per
    /// cycle of eq. (29).
    fn model_summary(&self) -> String {
        let mut out = String::new();
        let p = &self.params;
        let _ = writeln!(
            out,
            "shake {} ({} strategy, φ₊ = {:.1}°, φ₋ = {:.1}°, x0 = {} m, {} s)",
            self.name,
            p.strategy.name(),
            p.phi_plus.to_degrees(),
            p.phi_minus.to_degrees(),
            self.initial.x,
            self.run.t_end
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

    /// Frequency, amplitude per cycle, halt, energy drift.
    fn summary(&self, outcome: &Outcome<ShakeSample>) -> String {
        let mut out = String::new();
        let p = &self.params;
        let traj = &outcome.trajectory;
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
        let switches = outcome.switches();
        let maxima: Vec<_> = switches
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
                last.position[0] * 1e3
            );
        }
        let _ = writeln!(out, "  turning points (switches):     {}", switches.len());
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

    /// Frequency between the maxima of x, Hz.
    fn frequency(&self, trajectory: &Trajectory<ShakeSample>) -> Option<f64> {
        let (t, x, v) = (
            trajectory.times(),
            trajectory.column("x").unwrap_or_default(),
            trajectory.column("vx").unwrap_or_default(),
        );
        analysis::frequency(&analysis::turning_points(&t, &x, &v))
    }

    /// Largest relative change of the energy (10) within a swing.
    fn first_integral_drift(&self, trajectory: &Trajectory<ShakeSample>) -> f64 {
        shake::energy_drift_within_swings(&self.params, trajectory)
    }

    /// How far apart the two solvers' halts are, when both halted.
    fn agreement_details(
        &self,
        ode: &Outcome<ShakeSample>,
        engine: &Outcome<ShakeSample>,
    ) -> String {
        match (&ode.trajectory.end, &engine.trajectory.end) {
            (
                RunEnd::Halted {
                    t: to,
                    position: xo,
                },
                RunEnd::Halted {
                    t: te,
                    position: xe,
                },
            ) => format!(
                "  halt:                         time error {:.2e} s, position error {:.2e} m\n",
                te - to,
                xe - xo
            ),
            _ => String::new(),
        }
    }
}

// ---- the drawing: the body moves along x with its strands in the (x, z) plane (eq. 4) ----

impl View<ShakeSample> for ShakeScene {
    fn command(&self) -> &'static str {
        "shake"
    }
    fn case(&self) -> &str {
        &self.name
    }
    fn parameters(&self) -> Vec<Parameter> {
        let p = &self.params;
        let mut list = vec![
            text("strategy", p.strategy.name()),
            param("mass", p.mass, "kg"),
            param("stiffness", p.stiffness, "N/m"),
            param("natural_length", p.natural_length, "m"),
            param("anchor_height", p.anchor_height, "m"),
            param("leg_length", p.leg_length, "m"),
            param("phi_plus", p.phi_plus, "rad"),
            param("phi_minus", p.phi_minus, "rad"),
            param("x0", self.initial.x, "m"),
            param("vx0", self.initial.vx, "m/s"),
        ];
        list.extend(run_parameters(&self.run));
        list
    }
    fn fixed(&self) -> Fixed {
        let z0 = self.params.anchor_height;
        Fixed {
            anchors: vec![[0.0, 0.0, z0], [0.0, 0.0, -z0]],
            circles: Vec::new(),
            body_radius: 0.2 * self.params.leg_length,
            tension_unit: "N",
        }
    }
    /// Eq. (4): the legs reach from the body at (x, 0) to (x − h sin φ, ±h cos φ), where
    /// the strands from (0, ±z₀) end; each pulls with k{ℓ − ℓ₀}₊, ℓ from eq. (5).
    fn pose(&self, s: &ShakeSample) -> Pose {
        let p = &self.params;
        let (h, z0) = (p.leg_length, p.anchor_height);
        let tip_x = s.x - h * s.phi.sin();
        let tip_z = h * s.phi.cos();
        let body = [s.x, 0.0, 0.0];
        let upper = [tip_x, 0.0, tip_z];
        let lower = [tip_x, 0.0, -tip_z];
        let tension = p.tension(s.x, s.phi);
        Pose {
            body,
            legs: vec![[body, upper], [body, lower]],
            strands: vec![
                Strand {
                    anchor: [0.0, 0.0, z0],
                    end: upper,
                    tension,
                },
                Strand {
                    anchor: [0.0, 0.0, -z0],
                    end: lower,
                    tension,
                },
            ],
            pivot: None,
        }
    }
    fn columns(&self) -> Vec<Series> {
        vec![
            Series::new("x", "displacement x", Quantity::POSITION),
            Series::new("vx", "dx/dt", Quantity::VELOCITY),
            Series::new("phi", "leg angle φ to the vertical", Quantity::ANGLE),
        ]
    }
    fn own_series(&self) -> Vec<Series> {
        vec![
            Series::compared("energy", "energy", Quantity::ENERGY),
            Series::new("tension/upper", "upper strand", Quantity::TENSION),
            Series::new("tension/lower", "lower strand", Quantity::TENSION),
        ]
    }
    fn series(&self, s: &ShakeSample) -> Vec<f64> {
        let p = &self.params;
        let tension = p.tension(s.x, s.phi);
        vec![p.energy(s.x, s.vx, s.phi), tension, tension]
    }
}
