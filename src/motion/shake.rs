//! The shake (§2.2, §3.1, Figure 2) as a [`Motion`]: the web flexed out of its plane,
//! pumped like a swing or damped to a halt.

use super::Motion;
use crate::analysis;
use crate::engine;
use crate::model::shake;
use crate::ode::OdeSettings;
use crate::outcome::Outcome;
use crate::scene::{self, Overrides, RunSettings, SceneError, ShakeScene};
use crate::trajectory::{RunEnd, ShakeSample, Trajectory};
use std::fmt::Write;
use std::path::Path;

impl Motion for ShakeScene {
    type Sample = ShakeSample;
    const COMMAND: &'static str = "shake";
    const ENGINE_DT: f64 = engine::defaults::SHAKE_DT;
    const FIRST_INTEGRAL: &'static str = "(energy (10) within swings, relative)";

    fn load(file: Option<&Path>, overrides: &Overrides) -> Result<Self, SceneError> {
        scene::load_shake(file, overrides)
    }
    fn run_settings(&self) -> &RunSettings {
        &self.run
    }
    fn fastest_frequency(&self) -> Option<f64> {
        Some(self.params.fastest_frequency())
    }
    fn solve_ode(&self, settings: &OdeSettings) -> Outcome<ShakeSample> {
        shake::solve_outcome(&self.params, &self.initial, self.run.t_end, settings)
    }
    fn run_engine(&self, settings: &engine::EngineSettings) -> Outcome<ShakeSample> {
        engine::shake::run(
            &self.params,
            &self.initial,
            self.run.t_end,
            self.run.sample_dt,
            settings,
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
