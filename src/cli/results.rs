//! `--json FILE`: the run's summary as JSON (docs/results.md, "JSON summary") — the scene,
//! each solver's statistics, end and end state, their agreement, how the run ended and the
//! exit code — and the JSON forms of a run's end, statistics and events that Python's
//! `webdyn.run` returns too.

use crate::motion::{Motion, Runs, SolverChoice};
use crate::outcome::{Event, Outcome, SolverStats};
use crate::record::AtomicFile;
use crate::trajectory::{RunEnd, Sample};
use serde_json::{Value, json};
use std::io::{self, Write};
use std::path::Path;

/// The reason a run stopped by Ctrl-C or SIGTERM carries ([`RunEnd::Failed`]).
const INTERRUPTED: &str = "interrupted";

/// How a solver's run ended, as its `kind` (`completed`, `halted`, `failed`,
/// `interrupted`) with the time `t` (s) and the halt's `position` (m) or the failure's
/// `reason`.
pub fn end_json(end: &RunEnd) -> Value {
    match end {
        RunEnd::Completed => json!({"kind": "completed"}),
        RunEnd::Halted { t, position } => json!({"kind": "halted", "t": t, "position": position}),
        RunEnd::Failed { t, reason } if reason == INTERRUPTED => {
            json!({"kind": INTERRUPTED, "t": t})
        }
        RunEnd::Failed { t, reason } => json!({"kind": "failed", "t": t, "reason": reason}),
    }
}

/// A solver's statistics: accepted `steps`, `rhs_evaluations` (the ODE's; null for the
/// engine), the engine's fixed `step` (s; null for the ODE), the largest
/// `constraint_drift` (m; null where the scene has no rigid constraint) and `wall_time` (s).
pub fn stats_json(stats: &SolverStats) -> Value {
    json!({
        "steps": stats.steps,
        "rhs_evaluations": stats.rhs_evaluations,
        "step": stats.step,
        "constraint_drift": stats.constraint_drift,
        "wall_time": stats.wall_time,
    })
}

/// One event with its `kind` and time `t` (s), the body's `position` (m) and what its
/// kind adds (a switch's leg angles, rad; a contact's `end`, s, and `max_height`, m; a
/// strand's index; a network break's thread, segment and strain).
pub fn event_json(event: &Event) -> Value {
    let kind = super::events::kind(event);
    match event {
        Event::Switch(s) => json!({
            "kind": kind, "t": s.t, "position": s.position,
            "phi_before": s.phi_before, "phi_after": s.phi_after,
        }),
        Event::Halt { t, position } => json!({"kind": kind, "t": t, "position": position}),
        Event::Contact(c) => json!({
            "kind": kind, "t": c.start, "position": c.position,
            "end": c.end, "max_height": c.max_height,
        }),
        Event::Strand {
            t,
            strand,
            position,
        } => json!({"kind": kind, "t": t, "strand": strand, "position": position}),
        Event::Break(b) => json!({
            "kind": kind, "t": b.t, "thread": b.thread,
            "segment": b.segment, "strain": b.strain,
        }),
    }
}

/// One solver's part of the summary: samples, end, statistics, events by kind, the
/// compared frequency (Hz), the first integral's drift and the last sample's columns.
fn solver_json<M: Motion>(scene: &M, outcome: &Outcome<M::Sample>) -> Value {
    let trajectory = &outcome.trajectory;
    let mut by_kind = serde_json::Map::new();
    for event in &outcome.events {
        let count = by_kind
            .entry(super::events::kind(event))
            .or_insert(Value::from(0));
        *count = Value::from(count.as_u64().unwrap_or(0) + 1);
    }
    // The CSV's last row, column by column: the same numbers (both print f64 shortest
    // round-trip).
    let end_state = trajectory.samples.last().map(|last| {
        M::Sample::COLUMNS
            .iter()
            .zip(last.row())
            .map(|(c, v)| ((*c).to_string(), Value::from(v)))
            .collect::<serde_json::Map<_, _>>()
    });
    json!({
        "samples": trajectory.samples.len(),
        "sample_dt": trajectory.sample_dt,
        "end": end_json(&trajectory.end),
        "stats": stats_json(&outcome.stats),
        "events": {"count": outcome.events.len(), "by_kind": by_kind},
        "frequency_hz": scene.frequency(trajectory),
        "first_integral_drift": scene.first_integral_drift(trajectory),
        "end_state": end_state,
    })
}

/// What the command's result says about the run as a whole: `interrupted` if a solver or
/// the writing of the outputs was, else `failed` if a solver failed, `halted` if one
/// halted, else `completed`.
fn run_end<S: Sample>(runs: &Runs<S>) -> &'static str {
    let ends: Vec<&RunEnd> = runs.outcomes().map(|o| &o.trajectory.end).collect();
    let interrupted = ends
        .iter()
        .any(|e| matches!(e, RunEnd::Failed { reason, .. } if reason == INTERRUPTED));
    if interrupted || crate::interrupt::requested() {
        INTERRUPTED
    } else if ends.iter().any(|e| matches!(e, RunEnd::Failed { .. })) {
        "failed"
    } else if ends.iter().any(|e| matches!(e, RunEnd::Halted { .. })) {
        "halted"
    } else {
        "completed"
    }
}

/// The run's summary: `command`, `version`, the `scene` (name, file, `[run]` values),
/// the `solver` choice, each solver's part (null if it did not run), their `agreement`
/// (null unless both ran), the run's `end`, the `exit_code` and the `error` message of a
/// failed run (null on success).
pub fn summary<M: Motion>(
    scene: &M,
    scene_file: Option<&Path>,
    solvers: SolverChoice,
    runs: &Runs<M::Sample>,
    result: &Result<(), super::CliError>,
) -> Value {
    let run = scene.run_settings();
    let agreement = match (&runs.ode, &runs.engine) {
        (Some(o), Some(e)) => {
            let a = crate::analysis::agreement(&o.trajectory, &e.trajectory);
            let frequency_error = match [
                scene.frequency(&o.trajectory),
                scene.frequency(&e.trajectory),
            ] {
                [Some(fo), Some(fe)] => Some(fe - fo),
                _ => None,
            };
            json!({
                "samples": a.samples,
                "max_position_error_m": a.max_position_error,
                "at_s": a.at,
                "frequency_error_hz": frequency_error,
            })
        }
        _ => Value::Null,
    };
    let solver =
        |o: &Option<Outcome<M::Sample>>| o.as_ref().map_or(Value::Null, |o| solver_json(scene, o));
    let (exit_code, error) = match result {
        Ok(()) => (0, None),
        Err(e @ super::CliError::RunFailed(_)) => (1, Some(e.to_string())),
        Err(e @ super::CliError::BadInput(_)) => (2, Some(e.to_string())),
    };
    json!({
        "command": M::COMMAND,
        "version": super::VERSION,
        "scene": {
            "name": scene.case(),
            "file": scene_file.map(|p| p.display().to_string()),
            "run": {
                "t_end": run.t_end,
                "sample_dt": run.sample_dt,
                "rtol": run.rtol,
                "atol": run.atol,
                "engine_dt": run.engine_dt,
            },
        },
        "solver": match solvers {
            SolverChoice::Ode => "ode",
            SolverChoice::Engine => "engine",
            SolverChoice::Both => "both",
        },
        "first_integral": M::FIRST_INTEGRAL,
        "solvers": {"ode": solver(&runs.ode), "engine": solver(&runs.engine)},
        "engine_skipped": scene.engine_unavailable().filter(|_| solvers.runs_engine()),
        "agreement": agreement,
        "end": run_end(runs),
        "exit_code": exit_code,
        "error": error,
    })
}

/// Write `value` as pretty JSON (and a final newline) to `path`, atomically.
pub fn write(path: &Path, value: &Value) -> io::Result<()> {
    let mut file = AtomicFile::create(path)?;
    serde_json::to_writer_pretty(&mut *file.writer(), value)?;
    file.writer().write_all(b"\n")?;
    file.commit()
}
