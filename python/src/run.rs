//! `webdyn.run`: one scene through the pipeline ([`webdyn::motion::run`]) as the command
//! line's `cli::run` takes it — the same refusals and work checks before anything runs,
//! the same trajectories (cut at a first non-finite sample), summaries, agreement and
//! recordings — with nothing printed: the figures come back as values, a warning as a
//! value for Python's `warnings`, a failed run as the CLI's message.

use crate::scene::{WithScene, with_scene};
use crate::{interruptible, scene_error};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use serde_json::{Value, json};
use std::path::PathBuf;
use webdyn::cli::results::{end_json, event_json, stats_json};
use webdyn::motion::{self, Motion, SolverChoice};
use webdyn::outcome::Outcome;
use webdyn::record::{self, RecordOptions, RecordedRun};
use webdyn::trajectory::Sample;

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_scene, m)?)?;
    m.add_function(wrap_pyfunction!(time_rust_run, m)?)?;
    Ok(())
}

/// The solver choice named in Python (`"both"`, `"ode"`, `"engine"`).
pub(crate) fn solver_choice(name: &str) -> PyResult<SolverChoice> {
    match name {
        "both" => Ok(SolverChoice::Both),
        "ode" => Ok(SolverChoice::Ode),
        "engine" => Ok(SolverChoice::Engine),
        other => Err(scene_error(format!(
            "solver={:?}: expected \"both\", \"ode\" or \"engine\"",
            webdyn::scene::cap_echo(other, webdyn::scene::ECHO_LIMIT)
        ))),
    }
}

/// One solver's trajectory, column by column (the CSV contract's columns, each the
/// samples in time order), and what else the run gave, as JSON.
struct Solved {
    solver: &'static str,
    columns: &'static [&'static str],
    samples: usize,
    /// Column-major: column c is `data[c * samples..(c + 1) * samples]`.
    data: Vec<f64>,
    meta: Value,
}

/// A run's result: the solvers' trajectories and the run's figures (JSON), or why it did
/// not run (bad input, the CLI's exit 2).
struct RunResult {
    solved: Vec<Solved>,
    meta: Value,
}

/// The run, for any motion.
struct Run {
    origin: String,
    solvers: SolverChoice,
    recordings: RecordOptions,
    /// Compute the command's summaries (off for loops of many runs: the whirl's fold
    /// search alone is most of a short run's time).
    figures: bool,
}

impl WithScene for Run {
    type Output = Result<RunResult, String>;
    fn call<M: Motion>(self, scene: M) -> Self::Output {
        run_motion(&scene, &self)
    }
}

fn run_motion<M: Motion>(scene: &M, run: &Run) -> Result<RunResult, String> {
    let unavailable = scene.engine_unavailable();
    if let (SolverChoice::Engine, Some(why)) = (run.solvers, unavailable) {
        return Err(format!("solver=\"engine\": {why}"));
    }
    let warnings =
        motion::check_work(scene, run.solvers).map_err(|m| format!("{}: {m}", run.origin))?;
    check_recordings(&run.recordings)?;
    let mut runs = motion::run(scene, run.solvers);
    for outcome in runs.ode.iter_mut().chain(runs.engine.iter_mut()) {
        outcome.trajectory.end_at_non_finite();
    }
    // An interrupted run is no result: nothing is recorded, and the caller raises
    // KeyboardInterrupt.
    if webdyn::interrupt::requested() {
        return Ok(RunResult {
            solved: Vec::new(),
            meta: json!({"interrupted": true}),
        });
    }
    let recording_error = if run.recordings.records() {
        let reference = runs.ode.as_ref().or(runs.engine.as_ref());
        reference.and_then(|reference| {
            let recorded = RecordedRun {
                view: scene,
                ode: &reference.trajectory,
                engine: runs
                    .engine
                    .as_ref()
                    .filter(|_| runs.ode.is_some())
                    .map(|e| &e.trajectory),
            };
            record::record(&recorded, &run.recordings)
                .err()
                .map(|e| format!("recording failed: {e}"))
        })
    } else {
        None
    };
    let failure = runs
        .outcomes()
        .find_map(|o| webdyn::cli::failure(&o.trajectory).err())
        .map(|e| e.to_string());
    let figures = run.figures;
    let agreement = match (&runs.ode, &runs.engine) {
        (Some(o), Some(e)) => {
            let a = webdyn::analysis::agreement(&o.trajectory, &e.trajectory);
            json!({
                "samples": a.samples,
                "max_position_error_m": a.max_position_error,
                "at_s": a.at,
                "summary": figures.then(|| webdyn::cli::agreement_summary(scene, o, e)),
            })
        }
        _ => Value::Null,
    };
    let engine_skipped = match (run.solvers.runs_engine(), unavailable) {
        (true, Some(why)) => Value::from(why),
        _ => Value::Null,
    };
    let solved = runs.outcomes().map(|o| solved(scene, o, figures)).collect();
    Ok(RunResult {
        solved,
        meta: json!({
            "motion": M::COMMAND,
            "name": scene.case(),
            "model_summary": figures.then(|| scene.model_summary()),
            "first_integral": M::FIRST_INTEGRAL,
            "agreement": agreement,
            "engine_skipped": engine_skipped,
            // The command's heading of the engine's summary, in Rust's number format.
            "engine_heading": runs.engine.as_ref().map(|e| format!(
                "[engine: rapier, {} steps of {:.3e} s]\n",
                e.stats.steps,
                e.stats.step.unwrap_or(f64::NAN)
            )),
            "warnings": warnings,
            "failure": failure,
            "recording_error": recording_error,
            "interrupted": false,
        }),
    })
}

/// Refuse recordings that cannot be written, as the CLI refuses `--rrd`/`--mcap`.
fn check_recordings(options: &RecordOptions) -> Result<(), String> {
    for (name, path) in [("rrd", &options.rrd), ("mcap", &options.mcap)] {
        if let Some(path) = path {
            record::check_writable(path)
                .map_err(|e| format!("{name}={}: cannot write there: {e}", path.display()))?;
        }
    }
    if let (Some(a), Some(b)) = (&options.rrd, &options.mcap)
        && std::path::absolute(a).ok() == std::path::absolute(b).ok()
    {
        return Err(format!(
            "rrd={} and mcap={}: the same file; give each recording its own path",
            a.display(),
            b.display()
        ));
    }
    Ok(())
}

/// One solver's outcome as columns and JSON.
fn solved<M: Motion>(scene: &M, outcome: &Outcome<M::Sample>, figures: bool) -> Solved {
    let trajectory = &outcome.trajectory;
    let samples = trajectory.samples.len();
    let columns = M::Sample::COLUMNS;
    // The one copy per sample: from the sample to its place in its column.
    let mut data = vec![0.0; columns.len() * samples];
    for (k, sample) in trajectory.samples.iter().enumerate() {
        for (c, value) in sample.row().into_iter().enumerate() {
            data[c * samples + k] = value;
        }
    }
    let meta = json!({
        "solver": trajectory.solver.name(),
        "sample_dt": trajectory.sample_dt,
        "end": end_json(&trajectory.end),
        "stats": stats_json(&outcome.stats),
        "events": outcome.events.iter().map(event_json).collect::<Vec<_>>(),
        "summary": figures.then(|| scene.summary(outcome)),
        "frequency_hz": if figures { scene.frequency(trajectory) } else { None },
        "first_integral_drift": figures.then(|| scene.first_integral_drift(trajectory)),
    });
    Solved {
        solver: trajectory.solver.name(),
        columns,
        samples,
        data,
        meta,
    }
}

/// Run the scene `text` (`origin` naming it) with `solver`, recording to `rrd`/`mcap` if
/// given: `(meta_json, [(solver, columns, samples, float64 bytes)])`. Raises `SceneError`
/// for bad input and `KeyboardInterrupt` on Ctrl-C; a failed run comes back with its
/// message in the meta's `failure` (the Python layer raises `SolverError` with the result).
#[pyfunction]
#[pyo3(signature = (origin, text, solver, rrd=None, mcap=None, log_hz=None, figures=true))]
#[allow(clippy::type_complexity, clippy::too_many_arguments)] // Python's keyword arguments, one each
fn run_scene<'py>(
    py: Python<'py>,
    origin: &str,
    text: &str,
    solver: &str,
    rrd: Option<PathBuf>,
    mcap: Option<PathBuf>,
    log_hz: Option<f64>,
    figures: bool,
) -> PyResult<(
    String,
    Vec<(&'static str, Vec<&'static str>, usize, Bound<'py, PyBytes>)>,
)> {
    let solvers = solver_choice(solver)?;
    let log_hz = log_hz.unwrap_or(record::DEFAULT_LOG_HZ);
    if !(log_hz.is_finite() && log_hz > 0.0) {
        return Err(scene_error(format!(
            "log_hz={log_hz}: expected a positive number of samples per second"
        )));
    }
    let run = Run {
        origin: origin.to_string(),
        solvers,
        recordings: RecordOptions {
            rrd,
            mcap,
            live: record::rerun::Live::None,
            log_hz,
            realtime: false,
        },
        figures,
    };
    let result = interruptible(py, || with_scene(origin, text, run))?
        .map_err(scene_error)?
        .map_err(scene_error)?;
    let arrays = result
        .solved
        .iter()
        .map(|s| {
            let bytes = PyBytes::new_with(py, s.data.len() * 8, |buf| {
                for (chunk, value) in buf.chunks_exact_mut(8).zip(&s.data) {
                    chunk.copy_from_slice(&value.to_ne_bytes());
                }
                Ok(())
            })?;
            Ok((s.solver, s.columns.to_vec(), s.samples, bytes))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let mut meta = result.meta;
    meta["outcomes"] = Value::Array(result.solved.into_iter().map(|s| s.meta).collect());
    Ok((meta.to_string(), arrays))
}

/// The same load and run in Rust alone, `repeats` times, with the trajectories' columns
/// made as [`run_scene`] makes them if `columns` (a whirl ODE sample computes its columns
/// when first asked, as much work as its integration): the median wall time, s (for the
/// Python call's overhead, `python/tests/test_overhead.py`).
#[pyfunction]
#[pyo3(signature = (origin, text, solver, repeats, columns=true))]
fn time_rust_run(
    py: Python<'_>,
    origin: &str,
    text: &str,
    solver: &str,
    repeats: usize,
    columns: bool,
) -> PyResult<f64> {
    struct Time(SolverChoice, bool);
    impl WithScene for Time {
        type Output = ();
        fn call<M: Motion>(self, scene: M) {
            let mut runs = motion::run(&scene, self.0);
            for outcome in runs.ode.iter_mut().chain(runs.engine.iter_mut()) {
                outcome.trajectory.end_at_non_finite();
            }
            if self.1 {
                let solved: Vec<Solved> =
                    runs.outcomes().map(|o| solved(&scene, o, false)).collect();
                std::hint::black_box(&solved);
            }
            std::hint::black_box(&runs);
        }
    }
    let solvers = solver_choice(solver)?;
    let mut times = interruptible(py, || {
        let mut times = Vec::new();
        for _ in 0..repeats.max(1) {
            let started = std::time::Instant::now();
            with_scene(origin, text, Time(solvers, columns))?;
            times.push(started.elapsed().as_secs_f64());
        }
        Ok::<_, webdyn::scene::SceneError>(times)
    })?
    .map_err(scene_error)?;
    times.sort_by(f64::total_cmp);
    Ok(times[times.len() / 2])
}
