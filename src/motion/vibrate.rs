//! In-plane vibration (§2.3, §3.3, Figure 5, appendix A) as a [`Motion`]: the body on N
//! radial strands that pull only when stretched, or on the continuum web.

use super::measure::{Measure, MeasureInfo, Needs};
use super::parameters::{param, run_parameters, strand_parameters, text};
use super::{Motion, Runs};
use crate::analysis;
use crate::engine;
use crate::feed::SampleFeed;
use crate::model::vibrate::{self, StrandWeb, Web};
use crate::ode::OdeSettings;
use crate::outcome::Outcome;
use crate::record::view::{Circle, Fixed, Parameter, Pose, Quantity, Series, Strand, View};
use crate::scene::{self, Overrides, RunSettings, SceneError, VibrateScene};
use crate::trajectory::{Trajectory, VibrateSample};
use std::f64::consts::TAU;
use std::fmt::Write;
use std::path::Path;

impl Motion for VibrateScene {
    type Sample = VibrateSample;
    const COMMAND: &'static str = "vibrate";
    const ENGINE_DT: f64 = engine::defaults::VIBRATE_DT;
    const FIRST_INTEGRAL: &'static str = "(energy, relative)";

    const MEASURES: &'static [MeasureInfo] = &[
        MeasureInfo::new(
            "orbit_class",
            "box/loop",
            Needs::Any,
            "box (the angular momentum about the centre changes sign) or loop (§3.3, Figure 5)",
        ),
        MeasureInfo::new(
            "momentum_reversals",
            "1",
            Needs::Any,
            "sign changes of the angular momentum x ẏ − y ẋ",
        ),
        MeasureInfo::new(
            "major_axis_from_vertical_deg",
            "deg",
            Needs::Any,
            "angle of the orbit's major axis (position covariance) from the vertical, in [0, 180)",
        ),
        MeasureInfo::new(
            "anisotropy",
            "1",
            Needs::Any,
            "1 − λ_min/λ_max of the position covariance: 0 round, 1 a line",
        ),
        MeasureInfo::new(
            "radius_max_m",
            "m",
            Needs::Any,
            "largest distance from the centre",
        ),
        MeasureInfo::new(
            "linear_frequency_x_hz",
            "Hz",
            Needs::Model,
            "linear frequency along x at the centre, √(K_xx/m)/2π (eq. 16 for a regular web); empty for the continuum",
        ),
        MeasureInfo::new(
            "linear_frequency_y_hz",
            "Hz",
            Needs::Model,
            "linear frequency along y (the vertical), √(K_yy/m)/2π; empty for the continuum",
        ),
    ];

    fn load(file: Option<&Path>, overrides: &Overrides) -> Result<Self, SceneError> {
        scene::load_vibrate(file, overrides)
    }
    fn load_text(origin: &Path, text: &str) -> Result<Self, SceneError> {
        scene::load_vibrate_from(Some(origin), Some(text), &Overrides::default())
    }
    fn measure(&self, name: &str, runs: &Runs<VibrateSample>) -> Measure {
        let axis_frequency = |i: usize| match &self.web {
            Web::Strands(w) => Measure::number(Some(w.axis_frequencies()[i])),
            Web::Continuum(_) => Measure::Missing,
        };
        match name {
            "linear_frequency_x_hz" => return axis_frequency(0),
            "linear_frequency_y_hz" => return axis_frequency(1),
            _ => {}
        }
        let Some(outcome) = runs.primary() else {
            return Measure::Missing;
        };
        let samples = &outcome.trajectory.samples;
        let column = |pick: fn(&VibrateSample) -> f64| samples.iter().map(pick).collect::<Vec<_>>();
        let (x, y) = (column(|s| s.x), column(|s| s.y));
        match name {
            "orbit_class" | "momentum_reversals" => {
                let (class, reversals) =
                    analysis::orbit_class(&x, &y, &column(|s| s.vx), &column(|s| s.vy));
                if name == "orbit_class" {
                    Measure::Text(class.name())
                } else {
                    Measure::Count(reversals)
                }
            }
            "major_axis_from_vertical_deg" => {
                let (axis, _) = analysis::principal_axis(&x, &y);
                Measure::number(Some(axis.to_degrees().rem_euclid(180.0)))
            }
            "anisotropy" => Measure::number(Some(analysis::principal_axis(&x, &y).1)),
            "radius_max_m" => {
                Measure::number(x.iter().zip(&y).map(|(a, b)| a.hypot(*b)).reduce(f64::max))
            }
            _ => Measure::Missing,
        }
    }
    fn run_settings(&self) -> &RunSettings {
        &self.run
    }
    fn solve_ode(&self, settings: &OdeSettings) -> Outcome<VibrateSample> {
        vibrate::solve_outcome(&self.web, &self.initial, self.run.t_end, settings)
    }
    fn engine_unavailable(&self) -> Option<&'static str> {
        match self.web {
            Web::Strands(_) => None,
            Web::Continuum(_) => Some(
                "the continuum web (--strings inf, eq. 23) is a closed-form force with no strands to simulate; it is ODE-only (use --solver ode, or a finite --strings N)",
            ),
        }
    }
    /// Measured between `--t-end 0.5` and `1` (or `1` and `2`): 3 strands 348 bytes a logged
    /// sample in the `.rrd` and 260 in the MCAP, 100 strands 2,123 and 1,803, 1000 strands
    /// 17,997 and 14,625 (each strand is drawn, and plotted with its tension): 295 + 18 per
    /// strand and 217 + 14.5 per strand. The continuum web: 849 and 453.
    fn recorded_bytes(&self) -> super::estimate::RecordedBytes {
        match &self.web {
            Web::Strands(web) => {
                let n = web.strand_count() as f64;
                super::estimate::RecordedBytes {
                    rrd: 295.0 + 18.0 * n,
                    mcap: 217.0 + 14.5 * n,
                }
            }
            Web::Continuum(_) => super::estimate::RecordedBytes {
                rrd: 849.0,
                mcap: 453.0,
            },
        }
    }
    fn fastest_frequency(&self) -> Option<f64> {
        match &self.web {
            Web::Strands(web) => Some(web.fastest_frequency()),
            Web::Continuum(web) => Some(web.fastest_frequency()),
        }
    }
    fn ode_event_work(&self) -> Option<super::EventWork> {
        match &self.web {
            Web::Strands(web) => Some(super::EventWork {
                strands: web.strand_count(),
                omega: web.fastest_frequency(),
                keys: "vibrate.strings or --strings, or vibrate.anchors",
                remedy: "use fewer strands, a shorter t_end, --solver engine, or --strings inf \
                         (the continuum limit of many strands)",
                evaluation_seconds: super::STRAND_EVALUATION_SECONDS,
            }),
            Web::Continuum(_) => None,
        }
    }
    /// The strand web on the engine. Callers check [`Motion::engine_unavailable`] first;
    /// the continuum web has no engine form, and gives an empty failed run.
    fn run_engine(
        &self,
        settings: &engine::EngineSettings,
        feed: Option<&SampleFeed<VibrateSample>>,
    ) -> Outcome<VibrateSample> {
        match &self.web {
            Web::Strands(web) => engine::vibrate::run_feeding(
                web,
                &self.initial,
                self.run.t_end,
                self.run.sample_dt,
                settings,
                feed,
            ),
            Web::Continuum(_) => {
                let end = crate::trajectory::RunEnd::Failed {
                    t: 0.0,
                    reason: self.engine_unavailable().unwrap_or_default().into(),
                };
                if let Some(feed) = feed {
                    feed.close(end.clone());
                }
                Outcome::new(
                    Trajectory {
                        solver: crate::trajectory::Solver::Engine,
                        sample_dt: self.run.sample_dt,
                        samples: Vec::new(),
                        end,
                    },
                    Default::default(),
                )
            }
        }
    }

    /// The small-oscillation frequency of eq. (16), or the continuum web's of eqs.
    /// (37)–(38).
    fn model_summary(&self) -> String {
        let mut out = String::new();
        let web = &self.web;
        let description = match web {
            Web::Strands(w) => format!("{} strands", w.strand_count()),
            Web::Continuum(_) => "continuum web".to_string(),
        };
        let _ = writeln!(
            out,
            "vibrate {} ({description}, initial (x, ẋ, y, ẏ) = ({}, {}, {}, {}), {} s)",
            self.name,
            self.initial.x,
            self.initial.vx,
            self.initial.y,
            self.initial.vy,
            self.run.t_end
        );
        match web {
            Web::Strands(w) if is_regular(w) && w.strand_count() >= 3 => {
                let a = w.anchors[0][0].hypot(w.anchors[0][1]) - w.natural_length;
                let _ = writeln!(
                    out,
                    "  small-oscillation frequency (16): {:.4} Hz",
                    StrandWeb::regular_frequency(
                        w.strand_count(),
                        w.mass,
                        w.stiffness[0],
                        w.natural_length,
                        a
                    )
                );
            }
            Web::Continuum(c) => {
                let _ = writeln!(
                    out,
                    "  small-r frequency √A/2π (37): {:.4} Hz; radial frequency about a circular orbit √A/π: {:.4} Hz",
                    c.small_r_rate().sqrt() / std::f64::consts::TAU,
                    c.radial_frequency()
                );
            }
            _ => {}
        }
        out
    }

    /// Frequency, orbit class, taut strands, energy drift.
    fn summary(&self, outcome: &Outcome<VibrateSample>) -> String {
        let mut out = String::new();
        let trajectory = &outcome.trajectory;
        let web = &self.web;
        let col = |name: &str| trajectory.column(name).unwrap_or_default();
        let (t, x, y, vx, vy, taut) = (
            trajectory.times(),
            col("x"),
            col("y"),
            col("vx"),
            col("vy"),
            col("taut"),
        );
        for (name, q, v) in [("x", &x, &vx), ("y", &y, &vy)] {
            if let Some(f) = analysis::frequency(&analysis::turning_points(&t, q, v)) {
                let _ = writeln!(out, "  frequency in {name}:              {f:.4} Hz");
            }
        }
        let (class, reversals) = analysis::orbit_class(&x, &y, &vx, &vy);
        let _ = writeln!(
            out,
            "  orbit class:                  {} (angular momentum about the centre changes sign {reversals} times)",
            class.name()
        );
        let (lo, hi) = taut
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let _ = if matches!(web, Web::Continuum(_)) {
            writeln!(
                out,
                "  taut fraction of the hoop:    between {lo:.4} and {hi:.4}"
            )
        } else {
            writeln!(out, "  taut strands:                 between {lo} and {hi}")
        };
        let e0 = trajectory
            .samples
            .first()
            .map_or(0.0, |s| web.energy(s.x, s.y, s.vx, s.vy));
        let _ = writeln!(
            out,
            "  energy drift:                 {:.2e} (relative to {e0:.4e} J)",
            self.first_integral_drift(trajectory)
        );
        out
    }

    /// Frequency of y between its maxima, Hz.
    fn frequency(&self, trajectory: &Trajectory<VibrateSample>) -> Option<f64> {
        let col = |name: &str| trajectory.column(name).unwrap_or_default();
        analysis::frequency(&analysis::turning_points(
            &trajectory.times(),
            &col("y"),
            &col("vy"),
        ))
    }

    /// Largest relative change of the energy along a run.
    fn first_integral_drift(&self, trajectory: &Trajectory<VibrateSample>) -> f64 {
        let energy: Vec<f64> = trajectory
            .samples
            .iter()
            .map(|s| self.web.energy(s.x, s.y, s.vx, s.vy))
            .collect();
        let e0 = energy.first().copied().unwrap_or(0.0);
        analysis::drift(&energy) / e0.abs().max(f64::MIN_POSITIVE)
    }
}

/// True when `web` is the regular N-gon of equal strands that eq. (16) describes.
fn is_regular(web: &StrandWeb) -> bool {
    let n = web.strand_count();
    let regular = StrandWeb::regular(
        n,
        web.mass,
        web.stiffness[0],
        web.natural_length,
        web.anchors[0][0].hypot(web.anchors[0][1]) - web.natural_length,
    );
    regular
        .anchors
        .iter()
        .zip(&web.anchors)
        .all(|(a, b)| (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12)
        && web.stiffness.iter().all(|k| *k == web.stiffness[0])
}

// ---- the drawing: the web lies in z = 0 with the body in it ----

/// Strands drawn for the continuum web: a sample of its infinitely many.
const CONTINUUM_DRAWN_STRANDS: usize = 48;

impl VibrateScene {
    fn continuum_anchor(&self, radius: f64, j: usize) -> [f64; 3] {
        let angle = TAU * j as f64 / CONTINUUM_DRAWN_STRANDS as f64;
        [radius * angle.cos(), radius * angle.sin(), 0.0]
    }
}

impl View<VibrateSample> for VibrateScene {
    fn command(&self) -> &'static str {
        "vibrate"
    }
    fn case(&self) -> &str {
        &self.name
    }
    fn parameters(&self) -> Vec<Parameter> {
        let i = &self.initial;
        let mut list = match &self.web {
            Web::Strands(w) => {
                let mut list = vec![
                    text("web", "strands"),
                    param("strands", w.strand_count() as f64, ""),
                    param("mass", w.mass, "kg"),
                    param("natural_length", w.natural_length, "m"),
                ];
                let anchors: Vec<[f64; 3]> = w.anchors.iter().map(|z| [z[0], z[1], 0.0]).collect();
                list.extend(strand_parameters(&anchors, &w.stiffness, 2));
                list
            }
            Web::Continuum(c) => vec![
                text("web", "continuum"),
                param("mass", c.mass, "kg"),
                param("stiffness_density", c.stiffness, "N/(m rad)"),
                param("natural_length", c.natural_length, "m"),
                param("stretch", c.stretch, "m"),
            ],
        };
        list.extend([
            param("x0", i.x, "m"),
            param("vx0", i.vx, "m/s"),
            param("y0", i.y, "m"),
            param("vy0", i.vy, "m/s"),
        ]);
        list.extend(run_parameters(&self.run));
        list
    }
    fn fixed(&self) -> Fixed {
        match &self.web {
            Web::Strands(w) => {
                let reach = w
                    .anchors
                    .iter()
                    .map(|a| a[0].hypot(a[1]))
                    .fold(0.0, f64::max);
                Fixed {
                    anchors: w.anchors.iter().map(|a| [a[0], a[1], 0.0]).collect(),
                    circles: Vec::new(),
                    body_radius: 0.04 * reach,
                    tension_unit: "N",
                }
            }
            Web::Continuum(c) => {
                let p = c.hoop_radius();
                Fixed {
                    anchors: (0..CONTINUUM_DRAWN_STRANDS)
                        .map(|j| self.continuum_anchor(p, j))
                        .collect(),
                    circles: vec![Circle {
                        name: "hoop",
                        centre: [0.0, 0.0, 0.0],
                        radius: p,
                    }],
                    body_radius: 0.04 * p,
                    tension_unit: "N/rad",
                }
            }
        }
    }
    /// Eq. (15): straight strands from the frame points Z_j to the body, each pulling with
    /// k_j{|Z_j − X| − ℓ₀}₊ (eq. 2). The spider is a point on the web: no legs.
    fn pose(&self, s: &VibrateSample) -> Pose {
        let body = [s.x, s.y, 0.0];
        let strands = match &self.web {
            Web::Strands(w) => (0..w.strand_count())
                .map(|j| Strand {
                    anchor: [w.anchors[j][0], w.anchors[j][1], 0.0],
                    end: body,
                    tension: w.tension(j, s.x, s.y),
                })
                .collect(),
            Web::Continuum(c) => (0..CONTINUUM_DRAWN_STRANDS)
                .map(|j| {
                    let anchor = self.continuum_anchor(c.hoop_radius(), j);
                    let length = (anchor[0] - s.x).hypot(anchor[1] - s.y);
                    Strand {
                        anchor,
                        end: body,
                        tension: crate::model::strand_tension(
                            c.stiffness,
                            c.natural_length,
                            length,
                        ),
                    }
                })
                .collect(),
        };
        Pose {
            body,
            legs: Vec::new(),
            strands,
            pivot: None,
        }
    }
    fn columns(&self) -> Vec<Series> {
        let taut = match &self.web {
            Web::Strands(_) => Series::new("taut", "taut strands", Quantity::TAUT_STRANDS),
            Web::Continuum(_) => {
                Series::new("taut", "taut fraction of the hoop", Quantity::TAUT_FRACTION)
            }
        };
        vec![
            Series::new("x", "x", Quantity::POSITION),
            Series::new("y", "y", Quantity::POSITION),
            Series::new("vx", "dx/dt", Quantity::VELOCITY),
            Series::new("vy", "dy/dt", Quantity::VELOCITY),
            taut,
        ]
    }
    /// The energy; each strand's tension, or for the continuum web (appendix A) the net
    /// force of eq. (23) and the largest tension per radian of the hoop.
    fn own_series(&self) -> Vec<Series> {
        let mut list = vec![Series::compared("energy", "energy", Quantity::ENERGY)];
        match &self.web {
            Web::Strands(w) => list.extend((1..=w.strand_count()).map(|j| {
                Series::new(
                    &format!("tension/strand_{j}"),
                    &format!("strand {j}"),
                    Quantity::TENSION,
                )
            })),
            Web::Continuum(_) => list.extend([
                Series::new("force/web", "net force of the web |F|", Quantity::FORCE),
                Series::new(
                    "tension/largest",
                    "largest, opposite the body",
                    Quantity::TENSION_PER_RADIAN,
                ),
            ]),
        }
        list
    }
    fn series(&self, s: &VibrateSample) -> Vec<f64> {
        let mut values = vec![self.web.energy(s.x, s.y, s.vx, s.vy)];
        match &self.web {
            Web::Strands(w) => {
                values.extend((0..w.strand_count()).map(|j| w.tension(j, s.x, s.y)));
            }
            Web::Continuum(c) => {
                // The force the ODE integrates (eq. 23, `Web::force`).
                let [fx, fy] = self.web.force(s.x, s.y);
                values.extend([fx.hypot(fy), c.largest_tension(s.x.hypot(s.y))]);
            }
        }
        values
    }
}
