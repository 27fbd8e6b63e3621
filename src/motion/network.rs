//! The whole web as a [`Motion`] (issue 19): a network of silk threads split into beads, the
//! spider a point mass at a node ([`crate::model::network`]). The "ODE" side is the bead
//! system's reference integrator (velocity Verlet within the fastest mode's stability
//! bound, [`crate::model::network::dynamics`]), the engine side the same beads as rapier
//! bodies on one-sided strands ([`crate::engine::network`]).

use super::measure::{Measure, MeasureInfo, Needs};
use super::parameters::{param, run_parameters, text};
use super::{Motion, Runs};
use crate::analysis;
use crate::engine::{self, EngineSettings};
use crate::feed::SampleFeed;
use crate::model::VERLET_STABILITY_LIMIT;
use crate::model::network::dynamics::{
    self, ENGINE_STEP_FRACTION, REFERENCE_STEP_FRACTION, sample_energy,
};
use crate::model::network::{ModeOptions, Modes, modes};
use crate::ode::OdeSettings;
use crate::outcome::Outcome;
use crate::record::view::{Fixed, Parameter, Pose, Quantity, Series, Strand, View};
use crate::scene::{self, NetworkScene, Overrides, RunSettings, SceneError};
use crate::trajectory::{NetworkSample, Trajectory};
use std::fmt::Write;
use std::path::Path;

/// Time of one segment-step of the reference integrator, s: measured 120 ns on the default
/// orb web (`network --t-end 0.4`: 424,000 steps × 176 segments in 9.0 s, two solvers
/// sharing a loaded 2-core machine), rounded up.
pub const REFERENCE_SEGMENT_STEP_SECONDS: f64 = 1.5e-7;

/// Time of one segment-step of the engine, s: measured 780 ns on the same run (106,000
/// steps × 176 segments in 14.6 s; rapier steps every bead as a body), rounded up.
pub const ENGINE_SEGMENT_STEP_SECONDS: f64 = 1e-6;

impl NetworkScene {
    /// The reference integrator's step, s: [`REFERENCE_STEP_FRACTION`] of the stability
    /// limit 2/ω_bound, and at most a quarter of the engine's step (so that the reference
    /// is always 16 times more accurate than the engine it checks, also where the sample
    /// spacing caps the engine's step: the massless radial webs).
    pub fn reference_dt(&self) -> f64 {
        let engine = self.engine_settings().effective_dt(self.run.sample_dt);
        (REFERENCE_STEP_FRACTION * VERLET_STABILITY_LIMIT / self.fastest).min(engine / 4.0)
    }

    /// The engine's default step, s: [`ENGINE_STEP_FRACTION`] of 2/ω_bound (`run.engine_dt`
    /// or `--dt` override it).
    pub fn default_engine_dt(&self) -> f64 {
        ENGINE_STEP_FRACTION * VERLET_STABILITY_LIMIT / self.fastest
    }

    /// The lowest `count` modes about the loaded equilibrium.
    pub fn modes(&self, count: usize) -> Result<Modes, String> {
        modes(
            &self.model,
            &self.equilibrium.config,
            &ModeOptions {
                count,
                ..ModeOptions::default()
            },
        )
        .map_err(|e| e.to_string())
    }

    /// The spider's equilibrium position, m.
    pub fn spider_equilibrium(&self) -> [f64; 3] {
        match self.equilibrium.config.body {
            Some(pose) => pose.position.into(),
            None => self.equilibrium.config.beads[self.spider_node].into(),
        }
    }

    /// Energy of the equilibrium (no motion), J: the zero of the energy the run injects.
    fn equilibrium_energy(&self) -> f64 {
        self.model.potential(&self.equilibrium.config)
    }
}

impl Motion for NetworkScene {
    type Sample = NetworkSample;
    const COMMAND: &'static str = "network";
    /// Not used: the web's default step is its own ([`NetworkScene::default_engine_dt`]).
    const ENGINE_DT: f64 = engine::defaults::WEB3D_DT;
    const FIRST_INTEGRAL: &'static str =
        "(energy, relative to the start's energy above the equilibrium)";

    const MEASURES: &'static [MeasureInfo] = &[
        MeasureInfo::new(
            "out_of_plane_amplitude_m",
            "m",
            Needs::Any,
            "largest |z − z*| of the spider from its loaded equilibrium",
        ),
        MeasureInfo::new(
            "in_plane_amplitude_m",
            "m",
            Needs::Any,
            "largest in-plane distance of the spider from its loaded equilibrium",
        ),
        MeasureInfo::new(
            "first_mode_hz",
            "Hz",
            Needs::Model,
            "lowest natural frequency of the bead system about the loaded equilibrium",
        ),
        MeasureInfo::new(
            "hub_sag_m",
            "m",
            Needs::Model,
            "distance the spider's node sags from the unloaded web to the loaded equilibrium",
        ),
        MeasureInfo::new(
            "fastest_rate_rad_s",
            "rad/s",
            Needs::Model,
            "Gershgorin bound of the fastest angular frequency (sets the explicit step)",
        ),
    ];

    fn load(file: Option<&Path>, overrides: &Overrides) -> Result<Self, SceneError> {
        scene::load_network(file, overrides)
    }
    fn load_text(origin: &Path, text: &str) -> Result<Self, SceneError> {
        scene::load_network_from(Some(origin), Some(text), &Overrides::default())
    }
    fn measure(&self, name: &str, runs: &Runs<NetworkSample>) -> Measure {
        match name {
            "first_mode_hz" => {
                return Measure::number(self.modes(1).ok().map(|m| m.modes[0].frequency));
            }
            "hub_sag_m" => {
                return Measure::number(self.equilibrium.hub_sag.map(|s| s.norm()));
            }
            "fastest_rate_rad_s" => return Measure::number(Some(self.fastest)),
            _ => {}
        }
        let Some(outcome) = runs.primary() else {
            return Measure::Missing;
        };
        let x = self.spider_equilibrium();
        let samples = &outcome.trajectory.samples;
        let largest = |f: &dyn Fn(&NetworkSample) -> f64| samples.iter().map(f).reduce(f64::max);
        match name {
            "out_of_plane_amplitude_m" => {
                Measure::number(largest(&|s| (s.position[2] - x[2]).abs()))
            }
            "in_plane_amplitude_m" => Measure::number(largest(&|s| {
                (s.position[0] - x[0]).hypot(s.position[1] - x[1])
            })),
            _ => Measure::Missing,
        }
    }
    fn run_settings(&self) -> &RunSettings {
        &self.run
    }
    /// Segments × steps of each solver at its measured cost per segment-step
    /// ([`REFERENCE_SEGMENT_STEP_SECONDS`], [`ENGINE_SEGMENT_STEP_SECONDS`]): refused above
    /// an hour, a warning above a minute.
    fn own_work(&self, solvers: super::SolverChoice) -> Result<Option<String>, String> {
        let segments = self.model.segments.len() as f64;
        let t_end = self.run.t_end;
        let mut estimates = Vec::new();
        if solvers.runs_ode() {
            let steps = t_end / self.reference_dt().min(self.run.sample_dt);
            estimates.push((
                "the reference integrator",
                steps,
                steps * segments * REFERENCE_SEGMENT_STEP_SECONDS,
            ));
        }
        if solvers.runs_engine() && self.engine_unavailable().is_none() {
            let dt = self.engine_settings().effective_dt(self.run.sample_dt);
            let steps = t_end / dt;
            estimates.push((
                "the engine",
                steps,
                steps * segments * ENGINE_SEGMENT_STEP_SECONDS,
            ));
        }
        for (who, steps, seconds) in &estimates {
            if !(seconds.is_finite() && *seconds <= 3600.0) {
                return Err(format!(
                    "{who}: {steps:.3e} steps × {segments} segments over run.t_end = {t_end} s ≈ {seconds:.3e} s of stepping; at most an hour: shorten t_end, use fewer segments (network.segments, --segments) or a smaller web, or a larger --dt (below the stability bound)"
                ));
            }
        }
        let slow: Vec<String> = estimates
            .iter()
            .filter(|(_, _, s)| *s > 60.0)
            .map(|(who, _, s)| format!("{who} ≈ {s:.0} s"))
            .collect();
        Ok((!slow.is_empty()).then(|| {
            format!(
                "warning: the web's dynamics will be slow: {}",
                slow.join(", ")
            )
        }))
    }
    /// Measured between `--t-end 0.2` and `0.4` (`--solver ode`, the default orb web): 176
    /// segments 3,107 bytes a logged sample in the `.rrd` and 3,795 in the MCAP, 528 segments
    /// 10,381 and 14,069, i.e. 20.7 and 29.2 per segment with a small negative intercept.
    /// The slope alone is taken: it overestimates the small web by 17 % and 35 %, which errs
    /// on the side of the refusal.
    fn recorded_bytes(&self) -> super::estimate::RecordedBytes {
        let segments = self.model.segments.len() as f64;
        super::estimate::RecordedBytes {
            rrd: 20.7 * segments,
            mcap: 29.2 * segments,
        }
    }
    fn fastest_frequency(&self) -> Option<f64> {
        Some(self.fastest)
    }
    fn engine_unavailable(&self) -> Option<&'static str> {
        engine::network::unavailable(&self.model)
    }
    fn engine_settings(&self) -> EngineSettings {
        EngineSettings::new(
            self.run
                .engine_dt
                .unwrap_or_else(|| self.default_engine_dt()),
        )
    }
    /// The reference integrator at [`NetworkScene::reference_dt`] (fixed step: the ODE
    /// tolerances do not apply).
    fn solve_ode(&self, settings: &OdeSettings) -> Outcome<NetworkSample> {
        dynamics::solve_acted(
            &self.model,
            &self.start,
            self.run.t_end,
            settings.sample_dt,
            self.reference_dt(),
            self.postures.as_ref(),
            &self.loads,
        )
    }
    fn run_engine(
        &self,
        settings: &EngineSettings,
        feed: Option<&SampleFeed<NetworkSample>>,
    ) -> Outcome<NetworkSample> {
        engine::network::run_acted(
            &self.model,
            &self.start,
            self.postures.as_ref(),
            &self.loads,
            self.run.t_end,
            self.run.sample_dt,
            settings,
            feed,
        )
    }

    /// The web, its loaded equilibrium, the step bound and, with `modes`, the lowest modes.
    fn model_summary(&self) -> String {
        let mut out = String::new();
        let m = &self.model;
        let _ = writeln!(
            out,
            "network {} ({} web: {} nodes, {} threads; {} beads, {} segments, {} coordinates; spider {:.3e} kg at node {}; {} s)",
            self.name,
            self.web_kind.name(),
            self.web.nodes.len(),
            self.web.threads.len(),
            m.beads.len(),
            m.segments.len(),
            m.dofs.count,
            m.spider.as_ref().map_or(0.0, |s| s.mass()),
            self.spider_node,
            self.run.t_end
        );
        let e = &self.equilibrium;
        let sag = e.hub_sag.map_or(0.0, |s| s.norm());
        let _ = writeln!(
            out,
            "  loaded equilibrium: residual {:.2e} N (force scale {:.3e} N), hub sag {:.4e} m, {} Newton iterations, {} relaxation steps, {} slack segments",
            e.residual,
            e.force_scale,
            sag,
            e.newton_iterations,
            e.relaxation_steps,
            e.slack_segments
        );
        let _ = writeln!(
            out,
            "  fastest mode bound ω ≤ {:.4e} rad/s: explicit steps stable below {:.3e} s; reference step {:.3e} s, engine default {:.3e} s",
            self.fastest,
            VERLET_STABILITY_LIMIT / self.fastest,
            self.reference_dt(),
            self.default_engine_dt()
        );
        if self.modes > 0 {
            match self.modes(self.modes) {
                Ok(found) => {
                    let _ = writeln!(
                        out,
                        "  modes (frequency, in-plane share of kinetic energy):"
                    );
                    for (k, mode) in found.modes.iter().enumerate() {
                        let _ = writeln!(
                            out,
                            "    {:>4}  {:>12.5} Hz  {:.4}",
                            k + 1,
                            mode.frequency,
                            mode.in_plane_share
                        );
                    }
                }
                Err(why) => {
                    let _ = writeln!(out, "  modes: failed: {why}");
                }
            }
        }
        out
    }

    /// The spider's frequencies, amplitudes, the energy drift, the cost.
    fn summary(&self, outcome: &Outcome<NetworkSample>) -> String {
        let mut out = String::new();
        let trajectory = &outcome.trajectory;
        let t = trajectory.times();
        let col = |name: &str| trajectory.column(name).unwrap_or_default();
        for (name, q, v) in [("x", "x", "vx"), ("y", "y", "vy"), ("z", "z", "vz")] {
            if let Some(f) = analysis::frequency(&analysis::turning_points(&t, &col(q), &col(v))) {
                let _ = writeln!(out, "  spider's frequency in {name}:      {f:.4} Hz");
            }
        }
        let x = self.spider_equilibrium();
        let largest = |f: &dyn Fn(&NetworkSample) -> f64| {
            trajectory.samples.iter().map(f).fold(0.0, f64::max)
        };
        let _ = writeln!(
            out,
            "  spider's amplitude:           in plane {:.4e} m, out of plane {:.4e} m",
            largest(&|s| (s.position[0] - x[0]).hypot(s.position[1] - x[1])),
            largest(&|s| (s.position[2] - x[2]).abs())
        );
        let stats = &outcome.stats;
        let segment_steps = stats.steps as f64 * self.model.segments.len() as f64;
        let _ = writeln!(
            out,
            "  {} steps of {:.3e} s, {:.3} s wall, {:.1} ns per segment-step",
            stats.steps,
            stats.step.unwrap_or(f64::NAN),
            stats.wall_time,
            1e9 * stats.wall_time / segment_steps.max(1.0)
        );
        if self.postures.is_some() {
            let _ = writeln!(
                out,
                "  posture switches:             {}",
                outcome.switches().len()
            );
        }
        for b in outcome.breaks() {
            let thread = &self.web.threads[b.thread];
            let _ = writeln!(
                out,
                "  thread broke:                 t = {:.6e} s, thread {} ({}, nodes {}–{}), segment {}, strain {:.4}",
                b.t, b.thread, thread.kind, thread.ends[0], thread.ends[1], b.segment, b.strain
            );
        }
        let _ = writeln!(
            out,
            "  energy drift:                 {:.2e} (relative to the energy above the equilibrium)",
            self.first_integral_drift(trajectory)
        );
        out
    }

    /// Frequency of the spider's coordinate of largest swing (z out of the plane, else x or
    /// y) between its maxima, Hz.
    fn frequency(&self, trajectory: &Trajectory<NetworkSample>) -> Option<f64> {
        let col = |name: &str| trajectory.column(name).unwrap_or_default();
        let x = self.spider_equilibrium();
        let swing = |i: usize| {
            trajectory
                .samples
                .iter()
                .map(|s| (s.position[i] - x[i]).abs())
                .fold(0.0, f64::max)
        };
        let i = (0..3)
            .max_by(|&a, &b| swing(a).total_cmp(&swing(b)))
            .unwrap_or(2);
        let (q, v) = [("x", "vx"), ("y", "vy"), ("z", "vz")][i];
        analysis::frequency(&analysis::turning_points(
            &trajectory.times(),
            &col(q),
            &col(v),
        ))
    }

    /// Largest |E(t) − E(0)| over the energy the start put in above the equilibrium,
    /// E(0) − E*.
    fn first_integral_drift(&self, trajectory: &Trajectory<NetworkSample>) -> f64 {
        let energy = |s: &NetworkSample| {
            let (k, v) = sample_energy(&self.model, s);
            k + v
        };
        let Some(first) = trajectory.samples.first() else {
            return 0.0;
        };
        let e0 = energy(first);
        let injected = (e0 - self.equilibrium_energy())
            .abs()
            .max(f64::MIN_POSITIVE);
        trajectory
            .samples
            .iter()
            .map(|s| (energy(s) - e0).abs() / injected)
            .fold(0.0, f64::max)
    }
}

// ---- the drawing: every segment from bead to bead, coloured by its tension ----

impl View<NetworkSample> for NetworkScene {
    fn command(&self) -> &'static str {
        "network"
    }
    fn case(&self) -> &str {
        &self.name
    }
    fn parameters(&self) -> Vec<Parameter> {
        let m = &self.model;
        let mut out = vec![
            text("web", self.web_kind.name()),
            param("nodes", self.web.nodes.len() as f64, ""),
            param("threads", self.web.threads.len() as f64, ""),
            param("segments_per_thread", self.segments as f64, ""),
            param("segments", m.segments.len() as f64, ""),
            param("spider_node", self.spider_node as f64, ""),
            param(
                "spider_mass",
                m.spider.as_ref().map_or(0.0, |s| s.mass()),
                "kg",
            ),
            param("gravity_x", m.gravity.x, "m/s²"),
            param("gravity_y", m.gravity.y, "m/s²"),
            param("gravity_z", m.gravity.z, "m/s²"),
            param("fastest_rate", self.fastest, "rad/s"),
        ];
        for (key, value, unit) in [
            ("dx0", self.initial[0], "m"),
            ("dy0", self.initial[1], "m"),
            ("dz0", self.initial[2], "m"),
            ("vx0", self.initial[3], "m/s"),
            ("vy0", self.initial[4], "m/s"),
            ("vz0", self.initial[5], "m/s"),
        ] {
            out.push(param(key, value, unit));
        }
        if let Some(p) = &self.postures {
            out.push(text("strategy", p.strategy.name()));
            out.push(param("phi_plus_deg", p.phi_plus.to_degrees(), "deg"));
            out.push(param("phi_minus_deg", p.phi_minus.to_degrees(), "deg"));
            if let Some(r) = m.rigid() {
                out.push(param("leg_length", r.leg_length, "m"));
            }
        }
        for (k, load) in self.loads.iter().enumerate() {
            let j = load.impulse();
            out.push(param(format!("force{k}_node"), load.node as f64, ""));
            out.push(param(format!("force{k}_impulse_x"), j.x, "N·s"));
            out.push(param(format!("force{k}_impulse_y"), j.y, "N·s"));
            out.push(param(format!("force{k}_impulse_z"), j.z, "N·s"));
        }
        if let Some((node, j)) = self.impulse {
            out.push(param("impulse_node", node as f64, ""));
            out.push(param("impulse_x", j[0], "N·s"));
            out.push(param("impulse_y", j[1], "N·s"));
            out.push(param("impulse_z", j[2], "N·s"));
        }
        out.extend(run_parameters(&self.run));
        out
    }
    /// The anchors.
    fn fixed(&self) -> Fixed {
        let anchors: Vec<[f64; 3]> = self
            .model
            .beads
            .iter()
            .filter(|b| b.fixed)
            .map(|b| b.position.into())
            .collect();
        let size = anchors
            .iter()
            .map(|a| a[0].hypot(a[1]).hypot(a[2]))
            .fold(0.0, f64::max);
        Fixed {
            anchors,
            circles: Vec::new(),
            body_radius: 0.02 * size.max(1e-3),
            tension_unit: "N",
        }
    }
    /// Every segment from its first bead to its second, with its tension (slack: zero); a
    /// broken segment is not drawn.
    fn pose(&self, s: &NetworkSample) -> Pose {
        let config = dynamics::sample_config(&self.model, s);
        let tensions = self.model.tensions(&config);
        let legs = self.model.rigid().map_or_else(Vec::new, |r| {
            r.legs
                .iter()
                .map(|l| [s.position, s.beads[l.node]])
                .collect()
        });
        Pose {
            body: s.position,
            legs,
            strands: self
                .model
                .segments
                .iter()
                .zip(tensions)
                .enumerate()
                .filter(|(i, _)| s.broken.binary_search(i).is_err())
                .map(|(_, (seg, tension))| Strand {
                    anchor: s.beads[seg.ends[0]],
                    end: s.beads[seg.ends[1]],
                    tension,
                })
                .collect(),
            pivot: None,
        }
    }
    fn columns(&self) -> Vec<Series> {
        vec![
            Series::new("x", "spider x", Quantity::POSITION),
            Series::new("y", "spider y", Quantity::POSITION),
            Series::new("z", "spider z", Quantity::POSITION),
            Series::new("vx", "dx/dt", Quantity::VELOCITY),
            Series::new("vy", "dy/dt", Quantity::VELOCITY),
            Series::new("vz", "dz/dt", Quantity::VELOCITY),
            Series::new("phi", "leg posture φ", Quantity::ANGLE),
        ]
    }
    fn own_series(&self) -> Vec<Series> {
        // `kinetic_energy`, not `energy/kinetic`: a series is a field of the MCAP's state
        // message, and `energy` cannot be both the total's number and a group's object
        // (the message had the key twice and Foxglove's plot of the total found an object).
        let mut series = vec![
            Series::compared("energy", "above equilibrium", Quantity::ENERGY),
            Series::new("kinetic_energy", "kinetic", Quantity::ENERGY),
            Series::new("tension/largest", "largest segment", Quantity::TENSION),
        ];
        if self.model.can_break() {
            series.push(Series::new(
                "threads/broken",
                "broken threads",
                Quantity::BROKEN_THREADS,
            ));
        }
        series
    }
    fn series(&self, s: &NetworkSample) -> Vec<f64> {
        let (k, v) = sample_energy(&self.model, s);
        let config = dynamics::sample_config(&self.model, s);
        let tensions = self.model.tensions(&config);
        let largest = tensions
            .iter()
            .enumerate()
            .filter(|(i, _)| s.broken.binary_search(i).is_err())
            .map(|(_, t)| *t)
            .fold(0.0, f64::max);
        let mut out = vec![k + v - self.equilibrium_energy(), k, largest];
        if self.model.can_break() {
            out.push(s.broken.len() as f64);
        }
        out
    }
}
