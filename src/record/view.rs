//! What a recording shows of a motion, independent of the file format: the fixed geometry
//! (anchors, circles), the drawing of one sample (body, legs, strands with their tensions,
//! a pivot), the series plotted beside the sample's own columns (an energy or another
//! first integral, each strand's tension) and the scene's parameters. Each motion
//! implements [`View`] beside its `Motion` (`src/motion/`); the Rerun and MCAP writers draw
//! from this one description, so the two files show the same things, and know no motion.
//!
//! World frame: metres, z up ([`Sample::position`]); each motion's `View` says where its
//! motion lies in it.
//!
//! Every plotted series says what it measures ([`Quantity`]: words and an SI unit) and
//! how a legend names it, so the layouts give each quantity a plot of its own, titled with
//! its unit, and never put metres and radians per second on one axis.

use crate::trajectory::Sample;

/// One straight strand of web from its anchor to where it meets the spider.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Strand {
    /// Fixed end (frame point), m.
    pub anchor: [f64; 3],
    /// Moving end (leg tip or body), m.
    pub end: [f64; 3],
    /// Tension k{ℓ − ℓ₀}₊, in [`Fixed::tension_unit`] (N, or N per radian of a hoop of
    /// strands); exactly zero when slack.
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
    /// The pivot a leg hangs from (its load-bearing top), if the motion has one, m.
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
    /// Circles: a pivot's path, a hoop of strands, the rim of the web plane.
    pub circles: Vec<Circle>,
    /// Radius the body is drawn with, m (a drawing size, not a model parameter).
    pub body_radius: f64,
    /// Unit of the strand tensions ("N", or "N/rad" for a hoop of infinitely many strands).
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

/// What a plotted series measures: the default layouts give each quantity one plot
/// (`src/record/layout.rs`), titled with its name and unit, so one plot never mixes units.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Quantity {
    /// In words, as a plot title reads it ("position", "angular rate").
    pub name: &'static str,
    /// SI unit ("m", "rad/s", "J"), or what a pure number counts ("count", "fraction").
    pub unit: &'static str,
}

impl Quantity {
    /// A position or displacement, m.
    pub const POSITION: Quantity = Quantity {
        name: "position",
        unit: "m",
    };
    /// A velocity, m/s.
    pub const VELOCITY: Quantity = Quantity {
        name: "velocity",
        unit: "m/s",
    };
    /// An angle, rad.
    pub const ANGLE: Quantity = Quantity {
        name: "angle",
        unit: "rad",
    };
    /// An angular rate, rad/s.
    pub const ANGULAR_RATE: Quantity = Quantity {
        name: "angular rate",
        unit: "rad/s",
    };
    /// An energy, J.
    pub const ENERGY: Quantity = Quantity {
        name: "energy",
        unit: "J",
    };
    /// A strand's tension or another force, N.
    pub const TENSION: Quantity = Quantity {
        name: "tension",
        unit: "N",
    };
    /// A net force on the body, N.
    pub const FORCE: Quantity = Quantity {
        name: "force",
        unit: "N",
    };
    /// Tension per radian of a hoop of infinitely many strands (appendix A), N/rad.
    pub const TENSION_PER_RADIAN: Quantity = Quantity {
        name: "tension",
        unit: "N/rad",
    };
    /// How many strands are taut, a count.
    pub const TAUT_STRANDS: Quantity = Quantity {
        name: "taut strands",
        unit: "count",
    };
    /// The taut fraction of a hoop of strands, in [0, 1].
    pub const TAUT_FRACTION: Quantity = Quantity {
        name: "taut fraction",
        unit: "fraction",
    };
    /// How many threads of a whole web have broken, a count.
    pub const BROKEN_THREADS: Quantity = Quantity {
        name: "broken threads",
        unit: "count",
    };
}

/// One plotted series: its name in both files, its legend and what it measures.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Series {
    /// `/`-separated name (`theta_dot`, `energy`, `tension/strand_1`); the files' entity
    /// and topic paths are made from it, so it stays as it is when its label changes.
    pub name: String,
    /// The legend's name for it, in words ("leg angle θ to the vertical").
    pub label: String,
    /// What it measures, with its unit.
    pub quantity: Quantity,
    /// Plotted for every solver that ran (a first integral: its drift tells the solvers
    /// apart), or for the drawn solver alone (false).
    pub compared: bool,
    /// In a plot of the default layouts; a series left out (a prescribed drive) is still
    /// in both files.
    pub plotted: bool,
}

impl Series {
    /// A series of the drawn solver alone.
    pub fn new(name: &str, label: &str, quantity: Quantity) -> Self {
        Self {
            name: name.to_string(),
            label: label.to_string(),
            quantity,
            compared: false,
            plotted: true,
        }
    }

    /// A series plotted for every solver that ran ([`Series::compared`]).
    pub fn compared(name: &str, label: &str, quantity: Quantity) -> Self {
        Self {
            compared: true,
            ..Self::new(name, label, quantity)
        }
    }

    /// A series logged to both files but in no plot of the default layouts
    /// ([`Series::plotted`]).
    pub fn unplotted(name: &str, label: &str, quantity: Quantity) -> Self {
        Self {
            plotted: false,
            ..Self::new(name, label, quantity)
        }
    }
}

/// How a motion is recorded. Implemented by each motion's scene for its sample type,
/// beside its `Motion` (`src/motion/`).
pub trait View<S: Sample>: Sync {
    /// The command that runs it: the first part of the default recording name.
    fn command(&self) -> &'static str;
    /// The scene's name: the second part of the default recording name.
    fn case(&self) -> &str;
    /// The scene's parameters.
    fn parameters(&self) -> Vec<Parameter>;
    /// Fixed geometry.
    fn fixed(&self) -> Fixed;
    /// The drawing of one sample.
    fn pose(&self, sample: &S) -> Pose;
    /// The sample's CSV columns after `t` as plotted series, in [`Sample::COLUMNS`]'
    /// order, each named by its column (`x`, `theta`).
    fn columns(&self) -> Vec<Series>;
    /// The series plotted besides the sample's columns (`theta_dot` as `state/theta_dot`,
    /// `energy`, `tension/strand_1`).
    fn own_series(&self) -> Vec<Series>;
    /// Values of those series for one sample, in the order of [`View::own_series`].
    fn series(&self, sample: &S) -> Vec<f64>;
}
