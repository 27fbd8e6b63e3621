//! One pipeline for every motion. A motion is its validated scene type implementing
//! [`Motion`]: how it is loaded (scene file and flags), its ODE, its engine scene, its
//! sample type and recording view ([`View`]), and its summary figures. [`run`] takes a
//! scene through the ODE and/or the engine to two [`Outcome`]s of the same type, which the
//! CLI ([`crate::cli::run`]), the report and sweeps summarise, compare
//! ([`crate::analysis::agreement`]) and record ([`crate::record`]).
//!
//! Adding a motion: its model in `src/model/`, its engine scene in `src/engine/` (on
//! [`crate::engine::driver`]), its scene table in [`crate::scene`], its [`View`] in
//! [`crate::record::view`], one file here implementing [`Motion`], and a thin binary.

pub mod shake;
pub mod vibrate;
pub mod web3d;
pub mod whirl;

use crate::engine::EngineSettings;
use crate::ode::OdeSettings;
use crate::outcome::Outcome;
use crate::record::view::View;
use crate::scene::{Overrides, RunSettings, SceneError};
use crate::trajectory::{Sample, Trajectory};
use std::path::Path;

/// Which solver runs a motion (`--solver`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SolverChoice {
    /// The paper's reduced ODEs.
    Ode,
    /// The rapier rigid-body scene.
    Engine,
    /// Both, side by side, with their agreement.
    Both,
}

impl SolverChoice {
    /// Does this choice run the ODE solver?
    pub fn runs_ode(self) -> bool {
        matches!(self, SolverChoice::Ode | SolverChoice::Both)
    }

    /// Does this choice run the engine?
    pub fn runs_engine(self) -> bool {
        matches!(self, SolverChoice::Engine | SolverChoice::Both)
    }
}

/// A motion: implemented by its validated scene type.
pub trait Motion: View<Self::Sample> + Sized + Sync {
    /// The motion's sample: its CSV columns and the body's position.
    type Sample: Sample;
    /// The command, the scene's `motion` value and the first part of recording names.
    const COMMAND: &'static str;
    /// The engine's default step, s, from the convergence study (docs/validation.md).
    const ENGINE_DT: f64;
    /// What the first integral of [`Motion::first_integral_drift`] is, with its unit.
    const FIRST_INTEGRAL: &'static str;

    /// Load the scene (`file` = None: the motion's default figure of the paper) and apply
    /// the flags in `overrides`.
    fn load(file: Option<&Path>, overrides: &Overrides) -> Result<Self, SceneError>;
    /// Time span, sampling, tolerances and engine step of the scene.
    fn run_settings(&self) -> &RunSettings;
    /// Integrate the reduced ODEs with `settings`.
    fn solve_ode(&self, settings: &OdeSettings) -> Outcome<Self::Sample>;
    /// Why the engine cannot run this scene (the continuum web has no strands), if so.
    fn engine_unavailable(&self) -> Option<&'static str> {
        None
    }
    /// Run the rigid-body scene with `settings`.
    fn run_engine(&self, settings: &EngineSettings) -> Outcome<Self::Sample>;
    /// The model's own figures for the scene (equilibria, linear frequencies), printed
    /// once before the solvers' summaries.
    fn model_summary(&self) -> String;
    /// Summary figures of one solver's run.
    fn summary(&self, outcome: &Outcome<Self::Sample>) -> String;
    /// The frequency the two solvers are compared on, Hz (`None` if not measurable).
    fn frequency(&self, trajectory: &Trajectory<Self::Sample>) -> Option<f64>;
    /// Largest change of the motion's first integral along a run, in the units of
    /// [`Motion::FIRST_INTEGRAL`].
    fn first_integral_drift(&self, trajectory: &Trajectory<Self::Sample>) -> f64;

    /// Lines the agreement of the two solvers adds for this motion (the shake's halts).
    fn agreement_details(
        &self,
        _ode: &Outcome<Self::Sample>,
        _engine: &Outcome<Self::Sample>,
    ) -> String {
        String::new()
    }

    /// The ODE settings of the scene.
    fn ode_settings(&self) -> OdeSettings {
        self.run_settings().ode()
    }
    /// The engine settings of the scene: its `run.engine_dt` (or `--dt`), else
    /// [`Motion::ENGINE_DT`].
    fn engine_settings(&self) -> EngineSettings {
        EngineSettings::new(self.run_settings().engine_dt.unwrap_or(Self::ENGINE_DT))
    }
}

/// The outcomes of one scene: the ODE's and the engine's, each if it ran.
#[derive(Debug, Clone)]
pub struct Runs<S: Sample> {
    /// The reduced ODEs' run.
    pub ode: Option<Outcome<S>>,
    /// The engine's run.
    pub engine: Option<Outcome<S>>,
}

impl<S: Sample> Runs<S> {
    /// The runs that happened, ODE first.
    pub fn outcomes(&self) -> impl Iterator<Item = &Outcome<S>> {
        self.ode.iter().chain(self.engine.iter())
    }
}

/// Run `scene` with the chosen solvers at the scene's own settings; the engine is left out
/// where the scene has no engine form. With both, the two run at once (they are
/// independent, and the machines have more than one core).
pub fn run<M: Motion>(scene: &M, solvers: SolverChoice) -> Runs<M::Sample> {
    let engine_runs = solvers.runs_engine() && scene.engine_unavailable().is_none();
    let (ode, engine) = rayon::join(
        || {
            solvers
                .runs_ode()
                .then(|| scene.solve_ode(&scene.ode_settings()))
        },
        || engine_runs.then(|| scene.run_engine(&scene.engine_settings())),
    );
    Runs { ode, engine }
}
