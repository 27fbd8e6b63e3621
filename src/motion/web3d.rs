//! The web in three dimensions as a [`Motion`]: the spider a point in space on N strands
//! through its legs (eq. 15 with §2.2's legs, [`crate::model::web3d`]), passive or pumping
//! out of the plane as in §3.1 — the extension §2.3 and §4 ask for.

use super::Motion;
use crate::analysis;
use crate::engine;
use crate::model::web3d;
use crate::ode::OdeSettings;
use crate::outcome::Outcome;
use crate::scene::{self, Overrides, RunSettings, SceneError, Web3dScene};
use crate::trajectory::{Trajectory, Web3dSample};
use std::fmt::Write;
use std::path::Path;

impl Motion for Web3dScene {
    type Sample = Web3dSample;
    const COMMAND: &'static str = "web3d";
    const ENGINE_DT: f64 = engine::defaults::WEB3D_DT;
    const FIRST_INTEGRAL: &'static str = "(energy within swings, relative)";

    fn load(file: Option<&Path>, overrides: &Overrides) -> Result<Self, SceneError> {
        scene::load_web3d(file, overrides)
    }
    fn run_settings(&self) -> &RunSettings {
        &self.run
    }
    fn fastest_frequency(&self) -> Option<f64> {
        Some(self.params.fastest_frequency())
    }
    fn solve_ode(&self, settings: &OdeSettings) -> Outcome<Web3dSample> {
        web3d::solve_outcome(&self.params, &self.initial, self.run.t_end, settings)
    }
    fn run_engine(&self, settings: &engine::EngineSettings) -> Outcome<Web3dSample> {
        engine::web3d::run(
            &self.params,
            &self.initial,
            self.run.t_end,
            self.run.sample_dt,
            settings,
        )
    }

    /// The equilibrium and the two linear frequencies, in the plane and out of it.
    fn model_summary(&self) -> String {
        let mut out = String::new();
        let p = &self.params;
        let _ = writeln!(
            out,
            "web3d {} ({} strands, h = {} m, {} strategy, φ₊ = {:.1}°, φ₋ = {:.1}°, {} s)",
            self.name,
            p.strand_count(),
            p.leg_length,
            p.strategy.name(),
            p.phi_plus.to_degrees(),
            p.phi_minus.to_degrees(),
            self.run.t_end
        );
        for (label, phi) in [("φ₋", p.phi_minus), ("φ₊", p.phi_plus)] {
            let [x, y, z] = p.equilibrium(phi);
            let _ = writeln!(
                out,
                "  at {label}: equilibrium ({x:.5}, {y:.5}, {z:.5}) m, linear frequency in the plane {:.4} Hz, out of it {:.4} Hz",
                p.in_plane_frequency(phi),
                p.out_of_plane_frequency(phi)
            );
        }
        out
    }

    /// Frequencies, out-of-plane amplitude per cycle, switches and halt, mode energies,
    /// energy drift.
    fn summary(&self, outcome: &Outcome<Web3dSample>) -> String {
        let mut out = String::new();
        let p = &self.params;
        let trajectory = &outcome.trajectory;
        let t = trajectory.times();
        let col = |name: &str| trajectory.column(name).unwrap_or_default();
        for (name, q, v) in [("x", "x", "vx"), ("y", "y", "vy"), ("z", "z", "vz")] {
            if let Some(f) = analysis::frequency(&analysis::turning_points(&t, &col(q), &col(v))) {
                let _ = writeln!(out, "  frequency in {name}:               {f:.4} Hz");
            }
        }
        let z_points = analysis::turning_points(&t, &col("z"), &col("vz"));
        let gains = analysis::amplitude_per_cycle(&z_points);
        if let (Some(first), Some(last)) = (gains.first(), gains.last()) {
            let _ = writeln!(
                out,
                "  out-of-plane maximum per cycle: first change {:+.3} mm, last {:+.3} mm ({} cycles)",
                first * 1e3,
                last * 1e3,
                gains.len()
            );
        }
        let switches = outcome.switches();
        let _ = writeln!(out, "  posture switches:              {}", switches.len());
        if let crate::trajectory::RunEnd::Halted { t, position } = trajectory.end {
            let _ = writeln!(
                out,
                "  halted (Filippov pseudo-equilibrium) at t = {t:.6} s, z = {:.4} mm",
                position * 1e3
            );
        }
        let energies: Vec<(f64, f64)> = trajectory
            .samples
            .iter()
            .map(|s| p.mode_energies(s.position, s.velocity, s.phi))
            .collect();
        let largest = |f: fn(&(f64, f64)) -> f64| energies.iter().map(f).fold(0.0, f64::max);
        if let Some(first) = energies.first() {
            let _ = writeln!(
                out,
                "  mode energies (linearised):     in plane {:.3e} → largest {:.3e} J, out of plane {:.3e} → largest {:.3e} J",
                first.0,
                largest(|e| e.0),
                first.1,
                largest(|e| e.1)
            );
        }
        let (lo, hi) = trajectory
            .samples
            .iter()
            .fold((usize::MAX, 0), |(a, b), s| (a.min(s.taut), b.max(s.taut)));
        let _ = writeln!(
            out,
            "  taut strands:                  between {lo} and {hi}"
        );
        let _ = writeln!(
            out,
            "  energy drift within swings:    {:.2e} (relative)",
            self.first_integral_drift(trajectory)
        );
        out
    }

    /// Frequency of z between its maxima, Hz: the out-of-plane motion the spider pumps.
    fn frequency(&self, trajectory: &Trajectory<Web3dSample>) -> Option<f64> {
        let col = |name: &str| trajectory.column(name).unwrap_or_default();
        analysis::frequency(&analysis::turning_points(
            &trajectory.times(),
            &col("z"),
            &col("vz"),
        ))
    }

    /// Largest relative change of the energy within a stretch of constant posture (a
    /// first integral there; the spider's switches change it).
    fn first_integral_drift(&self, trajectory: &Trajectory<Web3dSample>) -> f64 {
        web3d::energy_drift_within_swings(&self.params, trajectory)
    }
}
