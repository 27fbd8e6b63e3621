//! `webdyn.sweep` and `webdyn.outcomes`: the `sweep` command's grid run on all cores
//! ([`webdyn::sweep::run`]) into the CSV the command writes, which the Python layer reads
//! into a DataFrame — so its rows and values are the command's by construction — and the
//! measure catalogue of a motion, through the motion list's dispatch.

use crate::{SolverError, interruptible, scene_error};
use pyo3::prelude::*;
use std::path::PathBuf;
use webdyn::motion::measure::{self, Needs};
use webdyn::motion::{Motion, MotionFn, with_motion};
use webdyn::sweep::{self, Existing, Options, Shard, SweepError};

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(outcomes, m)?)?;
    Ok(())
}

/// Run the sweep spec at `origin` (its file, or `text` when given, `origin` naming it) into
/// the CSV `out`, on `threads` worker threads (`None`: all cores): `(points, failed,
/// wall_time_s)`. Raises `SceneError` for a bad spec, `SolverError` for a sweep that
/// stopped, `KeyboardInterrupt` on Ctrl-C.
#[pyfunction]
#[pyo3(signature = (origin, text, out, threads=None, large=false))]
fn run_sweep(
    py: Python<'_>,
    origin: PathBuf,
    text: Option<String>,
    out: PathBuf,
    threads: Option<usize>,
    large: bool,
) -> PyResult<(usize, usize, f64)> {
    let result = interruptible(py, || {
        let spec = match &text {
            Some(text) => sweep::load_text(&origin, text),
            None => sweep::load(&origin),
        }?;
        // As `sweep` refuses a grid beyond LARGE_GRID_POINTS without --large (its message,
        // with the keyword for the flag): here the table would also be a DataFrame.
        if spec.points > sweep::LARGE_GRID_POINTS && !large {
            let columns = 3 + spec.axes.len() + spec.outcomes.len();
            let bytes = spec.points as f64 * columns as f64 * 12.0;
            return Err(SweepError::BadInput(format!(
                "{}: {} points to run, a CSV of ≈ {bytes:.1e} bytes and, at a few ms a point, \
                 about {:.0} core-hours; more than {} needs large=True (or split it with \
                 the sweep command's --shard / sweep slurm)",
                origin.display(),
                spec.points,
                spec.points as f64 * 3e-3 / 3600.0,
                sweep::LARGE_GRID_POINTS
            )));
        }
        let options = Options {
            out,
            format: webdyn::sweep::Format::Csv,
            shard: Shard::WHOLE,
            existing: Existing::Replace,
            threads,
            progress: false,
        };
        sweep::run(&spec, &options)
    })?;
    match result {
        Ok(summary) => Ok((summary.points, summary.failed, summary.wall_time)),
        Err(SweepError::BadInput(message)) => Err(scene_error(message)),
        Err(SweepError::Stopped(message)) => Err(SolverError::new_err(message)),
    }
}

/// The measures a sweep of `motion` can ask for: `(name, unit, needs, about)` each, the
/// common ones first (`sweep outcomes MOTION`).
#[pyfunction]
fn outcomes(
    motion: &str,
) -> PyResult<Vec<(&'static str, &'static str, &'static str, &'static str)>> {
    struct Catalogue;
    impl MotionFn for Catalogue {
        type Output = Vec<(&'static str, &'static str, &'static str, &'static str)>;
        fn call<M: Motion>(self) -> Self::Output {
            measure::catalogue::<M>()
                .map(|m| {
                    let needs = match m.needs {
                        Needs::Any => "any",
                        Needs::Ode => "ode",
                        Needs::Engine => "engine",
                        Needs::Both => "both",
                        Needs::Model => "model",
                    };
                    (m.name, m.unit, needs, m.about)
                })
                .collect()
        }
    }
    let Some(m) = webdyn::scene::Motion::from_name(motion) else {
        return Err(scene_error(format!(
            "\"{}\" is not a motion; expected {}",
            webdyn::scene::cap_echo(motion, webdyn::scene::ECHO_LIMIT),
            webdyn::scene::Motion::listed(true)
        )));
    };
    Ok(with_motion(m, Catalogue))
}
