//! What a recording shows of each motion, independent of the file format: the fixed
//! geometry (anchors, the whirl's pivot circle, the continuum's hoop), the drawing of one
//! sample (body, legs, strands with their tensions, pivot), the series plotted beside the
//! sample's own columns (energy or the Jacobi integral, each strand's tension) and the
//! scene's parameters. The Rerun and MCAP writers draw from this one description, so the
//! two files show the same things.
//!
//! World frame: metres, z up. The shake moves along x with its strands in the (x, z)
//! plane (eq. 4); the whirl's pivot circles in z = 0 with the body below (eq. 30); the
//! vibrate web lies in z = 0 with the body in it ([`Sample::position`]).

use crate::model::vibrate::Web;
use crate::scene::{ShakeScene, VibrateScene, Web3dScene, WhirlScene};
use crate::trajectory::{Sample, ShakeSample, VibrateSample, Web3dSample, WhirlSample};
use std::f64::consts::TAU;

/// One straight strand of web from its anchor to where it meets the spider.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Strand {
    /// Fixed end (frame point), m.
    pub anchor: [f64; 3],
    /// Moving end (leg tip or body), m.
    pub end: [f64; 3],
    /// Tension k{ℓ − ℓ₀}₊, N (for the continuum web, N per radian of hoop); exactly zero
    /// when slack.
    pub tension: f64,
}

/// The drawing of one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    /// Centre of mass of the body, m.
    pub body: [f64; 3],
    /// Legs as segments from the body to their tips, m.
    pub legs: Vec<[[f64; 3]; 2]>,
    /// The strands, in a fixed order within a run.
    pub strands: Vec<Strand>,
    /// The whirl's pivot (the leg's load-bearing top), m.
    pub pivot: Option<[f64; 3]>,
}

/// A circle drawn as part of the fixed scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Circle {
    /// Name of the entity / scene entity (`pivot_circle`, `hoop`).
    pub name: &'static str,
    /// Centre, m.
    pub centre: [f64; 3],
    /// Radius, m.
    pub radius: f64,
}

/// Geometry that does not move during a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Fixed {
    /// Frame points where strands are fixed, m.
    pub anchors: Vec<[f64; 3]>,
    /// Circles: the whirl pivot's path, the continuum web's hoop.
    pub circles: Vec<Circle>,
    /// Radius the body is drawn with, m (a drawing size, not a model parameter).
    pub body_radius: f64,
    /// Unit of the strand tensions ("N", or "N/rad" for the continuum web).
    pub tension_unit: &'static str,
}

/// One scene parameter, as a recording property and a row of the parameter document.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Key, snake_case (`leg_length`).
    pub key: String,
    /// Value.
    pub value: ParameterValue,
    /// Unit ("m", "rad/s", "" for none).
    pub unit: &'static str,
}

/// A parameter's value.
#[derive(Debug, Clone, PartialEq)]
pub enum ParameterValue {
    /// A number in the parameter's unit.
    Number(f64),
    /// A name (strategy, web kind).
    Text(String),
}

/// How a motion is recorded. Implemented by each scene for its sample type.
pub trait View<S: Sample>: Sync {
    /// The command that runs it (`shake`, `whirl`, `vibrate`): the first part of the
    /// default recording name.
    fn command(&self) -> &'static str;
    /// The scene's name: the second part of the default recording name.
    fn case(&self) -> &str;
    /// The scene's parameters.
    fn parameters(&self) -> Vec<Parameter>;
    /// Fixed geometry.
    fn fixed(&self) -> Fixed;
    /// The drawing of one sample.
    fn pose(&self, sample: &S) -> Pose;
    /// Names of the series plotted besides the sample's columns, `/`-separated paths
    /// (`state/theta_dot`, `energy`, `tension/strand_1`).
    fn series_names(&self) -> Vec<String>;
    /// Values of those series for one sample, in the order of [`View::series_names`].
    fn series(&self, sample: &S) -> Vec<f64>;
}

fn param(key: impl Into<String>, value: f64, unit: &'static str) -> Parameter {
    Parameter {
        key: key.into(),
        value: ParameterValue::Number(value),
        unit,
    }
}

fn text(key: &'static str, value: impl Into<String>) -> Parameter {
    Parameter {
        key: key.into(),
        value: ParameterValue::Text(value.into()),
        unit: "",
    }
}

fn run_parameters(run: &crate::scene::RunSettings) -> [Parameter; 4] {
    [
        param("t_end", run.t_end, "s"),
        param("sample_dt", run.sample_dt, "s"),
        param("rtol", run.rtol, ""),
        param("atol", run.atol, ""),
    ]
}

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
    fn series_names(&self) -> Vec<String> {
        vec![
            "energy".into(),
            "tension/upper".into(),
            "tension/lower".into(),
        ]
    }
    fn series(&self, s: &ShakeSample) -> Vec<f64> {
        let p = &self.params;
        let tension = p.tension(s.x, s.phi);
        vec![p.energy(s.x, s.vx, s.phi), tension, tension]
    }
}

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
        let pivot = [s.pivot[0], s.pivot[1], 0.0];
        Pose {
            body: s.position,
            legs: vec![[s.position, pivot]],
            strands: Vec::new(),
            pivot: Some(pivot),
        }
    }
    fn series_names(&self) -> Vec<String> {
        vec![
            "state/theta_dot".into(),
            "state/zeta_dot".into(),
            "jacobi".into(),
        ]
    }
    fn series(&self, s: &WhirlSample) -> Vec<f64> {
        vec![
            s.theta_dot,
            s.zeta_dot,
            self.params.jacobi(s.theta, s.theta_dot, s.zeta, s.zeta_dot),
        ]
    }
}

/// Strands drawn for the continuum web: a sample of its infinitely many.
const CONTINUUM_DRAWN_STRANDS: usize = 48;

/// Strands up to which a web's parameters name every strand (`stiffness_j`,
/// `anchor_j_x`, …), as the paper's webs of 3 to 6 strands are recorded. Beyond it each
/// quantity is one parameter. Every parameter is a column of the .rrd's `scene`
/// property, and rerun keeps ≈ 8 KB of descriptors, schema and footer index per column
/// (massif: `vibrate --strings 2000` held 27 MB at its peak in the .rrd writer, most of
/// it in `RrdManifestBuilder::append` and the sorbet column descriptors), so three
/// parameters per strand cost 26 KB a strand, against a few bytes a strand for the value.
pub const STRAND_PARAMETERS_NAMED: usize = 64;

/// The strands' anchors (`dimensions` coordinates of each recorded) and stiffnesses as
/// parameters: one per strand and coordinate up to [`STRAND_PARAMETERS_NAMED`] strands;
/// beyond, `stiffness` (one number when the strands are alike, else the list as text)
/// and `anchors`, the list `[[x, y], …]` as text, so the count of parameters does not
/// grow with the strands.
fn strand_parameters(anchors: &[[f64; 3]], stiffness: &[f64], dimensions: usize) -> Vec<Parameter> {
    const AXES: [&str; 3] = ["x", "y", "z"];
    if anchors.len() <= STRAND_PARAMETERS_NAMED {
        let mut list = Vec::new();
        for (j, (z, k)) in anchors.iter().zip(stiffness).enumerate() {
            let stiffness = param(format!("stiffness_{}", j + 1), *k, "N/m");
            // The order each motion has always recorded: vibrate's stiffness first,
            // web3d's after the three coordinates.
            if dimensions == 2 {
                list.push(stiffness.clone());
            }
            for (axis, value) in AXES.iter().zip(z).take(dimensions) {
                list.push(param(format!("anchor_{}_{axis}", j + 1), *value, "m"));
            }
            if dimensions == 3 {
                list.push(stiffness);
            }
        }
        return list;
    }
    let listed = |values: &mut dyn Iterator<Item = String>| {
        format!("[{}]", values.collect::<Vec<_>>().join(", "))
    };
    let stiffness = match stiffness.first() {
        Some(&k) if stiffness.iter().all(|&v| v == k) => param("stiffness", k, "N/m"),
        _ => Parameter {
            key: "stiffness".into(),
            value: ParameterValue::Text(listed(&mut stiffness.iter().map(|k| k.to_string()))),
            unit: "N/m",
        },
    };
    let anchors = Parameter {
        key: "anchors".into(),
        value: ParameterValue::Text(listed(
            &mut anchors
                .iter()
                .map(|z| listed(&mut z[..dimensions].iter().map(|v| v.to_string()))),
        )),
        unit: "m",
    };
    vec![stiffness, anchors]
}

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
    fn series_names(&self) -> Vec<String> {
        let mut names = vec!["energy".to_string()];
        if let Web::Strands(w) = &self.web {
            names.extend((1..=w.strand_count()).map(|j| format!("tension/strand_{j}")));
        }
        names
    }
    fn series(&self, s: &VibrateSample) -> Vec<f64> {
        let mut values = vec![self.web.energy(s.x, s.y, s.vx, s.vy)];
        if let Web::Strands(w) = &self.web {
            values.extend((0..w.strand_count()).map(|j| w.tension(j, s.x, s.y)));
        }
        values
    }
}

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
    fn series_names(&self) -> Vec<String> {
        let mut names = vec![
            "energy".to_string(),
            "mode_energy/in_plane".to_string(),
            "mode_energy/out_of_plane".to_string(),
        ];
        names.extend((1..=self.params.strand_count()).map(|j| format!("tension/strand_{j}")));
        names
    }
    fn series(&self, s: &Web3dSample) -> Vec<f64> {
        let p = &self.params;
        let (inside, outside) = p.mode_energies(s.position, s.velocity, s.phi);
        let mut values = vec![p.energy(s.position, s.velocity, s.phi), inside, outside];
        values.extend((0..p.strand_count()).map(|j| p.tension(j, s.position, s.phi)));
        values
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::vibrate::StrandWeb;
    use crate::scene::{Overrides, load_vibrate};

    fn web_of(n: usize) -> VibrateScene {
        let mut scene = load_vibrate(None, &Overrides::default()).unwrap();
        scene.web = Web::Strands(StrandWeb::regular(n, 2e-4, 0.5, 0.17, 0.03));
        scene
    }

    /// Each parameter is a column of the .rrd's `scene` property with ≈ 8 KB of rerun's
    /// own structures: a web of many strands must not add parameters per strand, but its
    /// recording must still hold every anchor and stiffness.
    #[test]
    fn a_web_of_many_strands_records_a_fixed_number_of_parameters_with_every_anchor() {
        let small = web_of(3).parameters();
        assert!(
            small.iter().any(|p| p.key == "anchor_3_y"),
            "small webs name each strand"
        );
        let count = |n: usize| web_of(n).parameters().len();
        let limit = STRAND_PARAMETERS_NAMED;
        assert_eq!(count(limit), count(3) + 3 * (limit - 3));
        assert_eq!(count(limit + 1), count(10_000));
        let scene = web_of(1000);
        let Web::Strands(web) = &scene.web else {
            unreachable!()
        };
        let parameters = scene.parameters();
        let anchors = parameters.iter().find(|p| p.key == "anchors").unwrap();
        let ParameterValue::Text(text) = &anchors.value else {
            panic!("{anchors:?}")
        };
        let numbers: Vec<f64> = text
            .split(|c: char| "[], ".contains(c))
            .filter(|s| !s.is_empty())
            .map(|s| s.parse().unwrap())
            .collect();
        let expected: Vec<f64> = web.anchors.iter().flatten().copied().collect();
        assert_eq!(numbers, expected, "every anchor, to the last bit");
        let stiffness = parameters.iter().find(|p| p.key == "stiffness").unwrap();
        assert_eq!(stiffness.value, ParameterValue::Number(0.5));
    }
}
