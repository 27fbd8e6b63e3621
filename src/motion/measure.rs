//! What a sweep can measure on a motion's runs: each motion's catalogue
//! ([`super::Motion::MEASURES`]) and the measures every motion has ([`COMMON`]). A measure
//! is taken on the run's *primary* outcome — the ODE's when the ODE ran (the reference),
//! else the engine's — unless its name says which solver (`ode_…`, `engine_…`, or the
//! agreement of the two).

use super::{Motion, Runs};
use crate::analysis;
use crate::outcome::Outcome;
use crate::trajectory::Sample;

/// One value measured on a run, as it goes into a sweep's CSV.
#[derive(Debug, Clone, PartialEq)]
pub enum Measure {
    /// A number in the unit of its [`MeasureInfo`].
    Number(f64),
    /// A count (steps, sign changes).
    Count(usize),
    /// Yes or no (`true`/`false` in the CSV).
    Flag(bool),
    /// A class name (`box`, `loop`).
    Text(&'static str),
    /// Not defined for this run (no contact, no halt, fewer than two cycles): an empty cell.
    Missing,
}

impl Measure {
    /// A number, or [`Measure::Missing`] for `None` or a non-finite value.
    pub fn number(value: Option<f64>) -> Self {
        match value {
            Some(v) if v.is_finite() => Measure::Number(v),
            _ => Measure::Missing,
        }
    }

    /// The CSV cell: shortest round-trip numbers ([`number_cell`]), empty when missing.
    pub fn cell(&self) -> String {
        match self {
            Measure::Number(v) => number_cell(*v),
            Measure::Count(n) => n.to_string(),
            Measure::Flag(b) => b.to_string(),
            Measure::Text(t) => (*t).to_string(),
            Measure::Missing => String::new(),
        }
    }
}

/// A number as a CSV cell, in the shortest form that reads back to the same f64: plain
/// (`0.25`, `12`), or with an exponent below 1e-5 and from 1e16 on (`3.5e-7`), where the
/// plain form would spell out tens of zeros.
pub fn number_cell(v: f64) -> String {
    let magnitude = v.abs();
    if v != 0.0 && v.is_finite() && !(1e-5..1e16).contains(&magnitude) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

/// Which runs a measure needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Needs {
    /// Either solver's run (the primary one).
    Any,
    /// The ODE's run.
    Ode,
    /// The engine's run.
    Engine,
    /// Both runs (their agreement).
    Both,
    /// No run: a figure of the model at the scene's parameters.
    Model,
}

/// A measure in a catalogue: its CSV column, unit and meaning.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MeasureInfo {
    /// Column name; the unit is its suffix (`_m`, `_s`, `_hz`, `_deg`, `_j`).
    pub name: &'static str,
    /// Unit, as written in the CSV header.
    pub unit: &'static str,
    /// What it is, for `sweep --list` and the header.
    pub about: &'static str,
    /// Which runs it needs.
    pub needs: Needs,
}

impl MeasureInfo {
    /// A catalogue entry.
    pub const fn new(
        name: &'static str,
        unit: &'static str,
        needs: Needs,
        about: &'static str,
    ) -> Self {
        Self {
            name,
            unit,
            about,
            needs,
        }
    }
}

/// Measures every motion has.
pub const COMMON: &[MeasureInfo] = &[
    MeasureInfo {
        name: "first_integral_drift",
        unit: "the motion's first integral (whirl J/kg; others relative)",
        about: "largest change of the motion's first integral along the run",
        needs: Needs::Any,
    },
    MeasureInfo {
        name: "frequency_hz",
        unit: "Hz",
        about: "frequency measured between the run's maxima (the one the solvers are compared on)",
        needs: Needs::Any,
    },
    MeasureInfo {
        name: "engine_ode_max_error_m",
        unit: "m",
        about: "largest distance between the engine's and the ODE's body positions at equal times",
        needs: Needs::Both,
    },
    MeasureInfo {
        name: "ode_steps",
        unit: "1",
        about: "accepted steps of the adaptive ODE solver",
        needs: Needs::Ode,
    },
    MeasureInfo {
        name: "ode_rhs_evaluations",
        unit: "1",
        about: "right-hand-side evaluations of the ODE solver",
        needs: Needs::Ode,
    },
    MeasureInfo {
        name: "ode_wall_time_s",
        unit: "s",
        about: "wall time of the ODE run (not deterministic: leave it out where bytes must match)",
        needs: Needs::Ode,
    },
    MeasureInfo {
        name: "engine_steps",
        unit: "1",
        about: "fixed steps of the engine",
        needs: Needs::Engine,
    },
    MeasureInfo {
        name: "engine_wall_time_s",
        unit: "s",
        about: "wall time of the engine run (not deterministic)",
        needs: Needs::Engine,
    },
];

/// The catalogue of motion `M`: its own measures, then [`COMMON`].
pub fn catalogue<M: Motion>() -> impl Iterator<Item = &'static MeasureInfo> {
    M::MEASURES.iter().chain(COMMON)
}

/// Look `name` up in `M`'s catalogue.
pub fn find<M: Motion>(name: &str) -> Option<&'static MeasureInfo> {
    catalogue::<M>().find(|m| m.name == name)
}

impl<S: Sample> Runs<S> {
    /// The run measures are taken on: the ODE's if it ran, else the engine's.
    pub fn primary(&self) -> Option<&Outcome<S>> {
        self.ode.as_ref().or(self.engine.as_ref())
    }
}

/// Measure `info` on `runs` of `scene`; a measure whose run is absent is missing.
pub fn measure<M: Motion>(scene: &M, info: &MeasureInfo, runs: &Runs<M::Sample>) -> Measure {
    let stats = |o: Option<&Outcome<M::Sample>>| o.map(|o| o.stats);
    match info.name {
        "first_integral_drift" => Measure::number(
            runs.primary()
                .map(|o| scene.first_integral_drift(&o.trajectory)),
        ),
        "frequency_hz" => {
            Measure::number(runs.primary().and_then(|o| scene.frequency(&o.trajectory)))
        }
        "engine_ode_max_error_m" => match (&runs.ode, &runs.engine) {
            (Some(ode), Some(engine)) => Measure::number(
                analysis::position_errors(&engine.trajectory, &ode.trajectory)
                    .iter()
                    .map(|e| e.2)
                    .reduce(f64::max),
            ),
            _ => Measure::Missing,
        },
        "ode_steps" => {
            stats(runs.ode.as_ref()).map_or(Measure::Missing, |s| Measure::Count(s.steps))
        }
        "ode_rhs_evaluations" => stats(runs.ode.as_ref())
            .and_then(|s| s.rhs_evaluations)
            .map_or(Measure::Missing, Measure::Count),
        "ode_wall_time_s" => Measure::number(stats(runs.ode.as_ref()).map(|s| s.wall_time)),
        "engine_steps" => {
            stats(runs.engine.as_ref()).map_or(Measure::Missing, |s| Measure::Count(s.steps))
        }
        "engine_wall_time_s" => Measure::number(stats(runs.engine.as_ref()).map(|s| s.wall_time)),
        name => scene.measure(name, runs),
    }
}

#[cfg(test)]
mod tests {
    use super::number_cell;

    #[test]
    fn number_cells_read_back_exactly_and_stay_short() {
        for v in [
            0.0,
            0.25,
            -12.0,
            5.7e-5,
            3.5e-7,
            1e-300,
            2.5e16,
            0.1 + 0.2,
            f64::MIN_POSITIVE,
        ] {
            let cell = number_cell(v);
            assert_eq!(cell.parse::<f64>().unwrap(), v, "{cell}");
            assert!(cell.len() <= 24, "{cell}");
        }
    }
}
