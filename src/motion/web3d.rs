//! The web in three dimensions as a [`Motion`]: the spider a point in space on N strands
//! through its legs (eq. 15 with §2.2's legs, [`crate::model::web3d`]), passive or pumping
//! out of the plane as in §3.1 — the extension §2.3 and §4 ask for.

use super::measure::{Measure, MeasureInfo, Needs};
use super::parameters::{param, run_parameters, strand_parameters, text};
use super::{Motion, Runs};
use crate::analysis;
use crate::engine;
use crate::feed::SampleFeed;
use crate::model::web3d;
use crate::ode::OdeSettings;
use crate::outcome::Outcome;
use crate::record::view::{Circle, Fixed, Parameter, Pose, Quantity, Series, Strand, View};
use crate::scene::{self, Overrides, RunSettings, SceneError, Web3dScene};
use crate::trajectory::{Trajectory, Web3dSample};
use std::fmt::Write;
use std::path::Path;

/// Time per estimated strand-force evaluation of the 3D web's ODE, s: measured 1.25 s
/// for `web3d --strings 100 --t-end 0.2 --solver ode` (estimate 2.4·10⁷ evaluations, so
/// 5·10⁻⁸ s each) and 10.3 s at 300 strands (3.8·10⁸, 2.7·10⁻⁸ s): the larger, so the
/// estimate stays an upper one. Fourteen times vibrate's: the 3D state, the legs' posture
/// and the turning events add to every step.
const WEB3D_EVALUATION_SECONDS: f64 = 5e-8;

impl Motion for Web3dScene {
    type Sample = Web3dSample;
    const COMMAND: &'static str = "web3d";
    const ENGINE_DT: f64 = engine::defaults::WEB3D_DT;
    const FIRST_INTEGRAL: &'static str = "(energy within swings, relative)";

    const MEASURES: &'static [MeasureInfo] = &[
        MeasureInfo::new(
            "in_plane_share_max",
            "1",
            Needs::Any,
            "largest share of the linearised mode energy the in-plane motion holds over the run (energy exchange into the plane)",
        ),
        MeasureInfo::new(
            "out_of_plane_share_max",
            "1",
            Needs::Any,
            "largest share the out-of-plane motion holds (exchange out of the plane)",
        ),
        MeasureInfo::new(
            "in_plane_amplitude_m",
            "m",
            Needs::Any,
            "largest in-plane distance from the equilibrium X* of the starting posture",
        ),
        MeasureInfo::new(
            "out_of_plane_amplitude_m",
            "m",
            Needs::Any,
            "largest |z − z*| from that equilibrium",
        ),
        MeasureInfo::new(
            "switches",
            "1",
            Needs::Any,
            "posture switches (turning points of v_n)",
        ),
        MeasureInfo::new(
            "in_plane_frequency_hz",
            "Hz",
            Needs::Model,
            "linear in-plane frequency at the starting posture (the slower of the two in-plane modes)",
        ),
        MeasureInfo::new(
            "out_of_plane_frequency_hz",
            "Hz",
            Needs::Model,
            "linear out-of-plane frequency at the starting posture",
        ),
    ];

    fn load(file: Option<&Path>, overrides: &Overrides) -> Result<Self, SceneError> {
        scene::load_web3d(file, overrides)
    }
    fn load_text(origin: &Path, text: &str) -> Result<Self, SceneError> {
        scene::load_web3d_from(Some(origin), Some(text), &Overrides::default())
    }
    fn measure(&self, name: &str, runs: &Runs<Web3dSample>) -> Measure {
        let linear = self.params.linearise(self.initial.phi);
        match name {
            "in_plane_frequency_hz" => {
                return Measure::number(Some(linear.in_plane_frequencies()[0]));
            }
            "out_of_plane_frequency_hz" => {
                return Measure::number(Some(linear.out_of_plane_frequency()));
            }
            _ => {}
        }
        let Some(outcome) = runs.primary() else {
            return Measure::Missing;
        };
        let samples = &outcome.trajectory.samples;
        let largest = |f: &dyn Fn(&Web3dSample) -> f64| samples.iter().map(f).reduce(f64::max);
        let share = |s: &Web3dSample, in_plane: bool| {
            let (e_in, e_n) = linear.energies(s.position, s.velocity);
            let total = e_in + e_n;
            if total > 0.0 {
                if in_plane { e_in / total } else { e_n / total }
            } else {
                0.0
            }
        };
        let x = linear.equilibrium;
        match name {
            "in_plane_share_max" => Measure::number(largest(&|s| share(s, true))),
            "out_of_plane_share_max" => Measure::number(largest(&|s| share(s, false))),
            "in_plane_amplitude_m" => Measure::number(largest(&|s| {
                (s.position[0] - x[0]).hypot(s.position[1] - x[1])
            })),
            "out_of_plane_amplitude_m" => {
                Measure::number(largest(&|s| (s.position[2] - x[2]).abs()))
            }
            "switches" => Measure::Count(outcome.switches().len()),
            _ => Measure::Missing,
        }
    }
    fn run_settings(&self) -> &RunSettings {
        &self.run
    }
    /// Measured between `--t-end 0.5` and `1` (or `1` and `2`), engine: 3 strands 567 bytes
    /// a logged sample in the `.rrd` and 414 in the MCAP, 100 strands 4,368 and 3,823, 400
    /// strands 15,254 and 13,935: 456 + 38 per strand and 312 + 35 per strand.
    fn recorded_bytes(&self) -> super::estimate::RecordedBytes {
        let n = self.params.strand_count() as f64;
        super::estimate::RecordedBytes {
            rrd: 456.0 + 38.0 * n,
            mcap: 312.0 + 35.0 * n,
        }
    }
    fn fastest_frequency(&self) -> Option<f64> {
        Some(self.params.fastest_frequency())
    }
    fn damping_rate(&self) -> Option<f64> {
        Some(self.params.damping_rate())
    }
    /// Every strand's slack/taut transition is an exact event, as in `vibrate`'s strand
    /// webs: the same estimate of the ODE's work (`vibrate --strings 100000 --t-end 1` was
    /// refused as ≈ 1.6e2 days, `web3d` the same accepted).
    fn ode_event_work(&self) -> Option<super::EventWork> {
        Some(super::EventWork {
            strands: self.params.strand_count(),
            omega: self.params.fastest_frequency(),
            keys: "web3d.strings or --strings, or web3d.anchors",
            remedy: "use fewer strands, a shorter t_end or --solver engine",
            evaluation_seconds: WEB3D_EVALUATION_SECONDS,
        })
    }
    fn solve_ode(&self, settings: &OdeSettings) -> Outcome<Web3dSample> {
        web3d::solve_outcome(&self.params, &self.initial, self.run.t_end, settings)
    }
    fn run_engine(
        &self,
        settings: &engine::EngineSettings,
        feed: Option<&SampleFeed<Web3dSample>>,
    ) -> Outcome<Web3dSample> {
        engine::web3d::run_feeding(
            &self.params,
            &self.initial,
            self.run.t_end,
            self.run.sample_dt,
            settings,
            feed,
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

// ---- the drawing: the web plane is z = 0, the body free in space ----

impl View<Web3dSample> for Web3dScene {
    fn command(&self) -> &'static str {
        "web3d"
    }
    fn case(&self) -> &str {
        &self.name
    }
    fn parameters(&self) -> Vec<Parameter> {
        let p = &self.params;
        let mut out = vec![
            param("mass", p.mass, "kg"),
            param("natural_length", p.natural_length, "m"),
            param("leg_length", p.leg_length, "m"),
            param("phi_plus_deg", p.phi_plus.to_degrees(), "deg"),
            param("phi_minus_deg", p.phi_minus.to_degrees(), "deg"),
            text("strategy", p.strategy.name()),
            param("damping", p.damping, "N·s/m"),
            param("gravity_x", p.gravity[0], "m/s²"),
            param("gravity_y", p.gravity[1], "m/s²"),
            param("gravity_z", p.gravity[2], "m/s²"),
            param("strands", p.strand_count() as f64, ""),
        ];
        out.extend(strand_parameters(&p.anchors, &p.stiffness, 3));
        let i = &self.initial;
        for (key, value, unit) in [
            ("x0", i.position[0], "m"),
            ("y0", i.position[1], "m"),
            ("z0", i.position[2], "m"),
            ("vx0", i.velocity[0], "m/s"),
            ("vy0", i.velocity[1], "m/s"),
            ("vz0", i.velocity[2], "m/s"),
            ("phi0_deg", i.phi.to_degrees(), "deg"),
        ] {
            out.push(param(key, value, unit));
        }
        out.extend(run_parameters(&self.run));
        out
    }
    /// The anchors, and the web plane z = 0 drawn as the circle through the farthest one.
    fn fixed(&self) -> Fixed {
        let p = &self.params;
        let radius = p
            .anchors
            .iter()
            .map(|z| z[0].hypot(z[1]))
            .fold(0.0, f64::max);
        Fixed {
            anchors: p.anchors.clone(),
            circles: vec![Circle {
                name: "web_plane",
                centre: [0.0; 3],
                radius,
            }],
            body_radius: 0.04 * radius,
            tension_unit: "N",
        }
    }
    /// The legs from the body to their tips, and each strand from its anchor to its tip.
    fn pose(&self, s: &Web3dSample) -> Pose {
        let p = &self.params;
        let tips: Vec<[f64; 3]> = (0..p.strand_count())
            .map(|j| p.leg_tip(j, s.position, s.phi))
            .collect();
        Pose {
            body: s.position,
            legs: if p.leg_length > 0.0 {
                tips.iter().map(|t| [s.position, *t]).collect()
            } else {
                Vec::new()
            },
            strands: tips
                .iter()
                .enumerate()
                .map(|(j, tip)| Strand {
                    anchor: p.anchors[j],
                    end: *tip,
                    tension: p.tension(j, s.position, s.phi),
                })
                .collect(),
            pivot: None,
        }
    }
    fn columns(&self) -> Vec<Series> {
        vec![
            Series::new("x", "x", Quantity::POSITION),
            Series::new("y", "y", Quantity::POSITION),
            Series::new("z", "z, normal to the web", Quantity::POSITION),
            Series::new("vx", "dx/dt", Quantity::VELOCITY),
            Series::new("vy", "dy/dt", Quantity::VELOCITY),
            Series::new("vz", "dz/dt", Quantity::VELOCITY),
            Series::new("phi", "leg posture φ to the web", Quantity::ANGLE),
            Series::new("taut", "taut strands", Quantity::TAUT_STRANDS),
        ]
    }
    fn own_series(&self) -> Vec<Series> {
        let mut list = vec![
            Series::compared("energy", "total", Quantity::ENERGY),
            Series::new("mode_energy/in_plane", "in-plane motion", Quantity::ENERGY),
            Series::new(
                "mode_energy/out_of_plane",
                "normal motion",
                Quantity::ENERGY,
            ),
        ];
        list.extend((1..=self.params.strand_count()).map(|j| {
            Series::new(
                &format!("tension/strand_{j}"),
                &format!("strand {j}"),
                Quantity::TENSION,
            )
        }));
        list
    }
    fn series(&self, s: &Web3dSample) -> Vec<f64> {
        let p = &self.params;
        let (inside, outside) = p.mode_energies(s.position, s.velocity, s.phi);
        let mut values = vec![p.energy(s.position, s.velocity, s.phi), inside, outside];
        values.extend((0..p.strand_count()).map(|j| p.tension(j, s.position, s.phi)));
        values
    }
}
