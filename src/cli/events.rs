//! `--events FILE`: every event the solvers located, one CSV row per event and solver
//! (docs/results.md, "Events CSV"). The ODE's events are the roots its event functions
//! located (to the solver's tolerance); the engine's are found between its fixed steps.

use crate::outcome::{Event, Outcome};
use crate::record::AtomicFile;
use crate::trajectory::Sample;
use std::io::{self, Write};
use std::path::Path;

/// The events CSV's header: time (s), the solver that located the event, its kind
/// (`switch`, `halt`, `contact`, `strand`, `break`), the body's position there (m; empty where the
/// event has none), the leg angles before and after a switch (rad), the end of a contact
/// (s; empty while it lasts to the run's end) and its highest z (m), the strand's index; a
/// network thread's break: the thread, its removed bead segment and the strain it broke at.
pub const COLUMNS: &[&str] = &[
    "t",
    "solver",
    "kind",
    "x",
    "y",
    "z",
    "phi_before",
    "phi_after",
    "contact_end",
    "max_height",
    "strand",
    "thread",
    "segment",
    "strain",
];

/// The name of an event's kind in the CSV's `kind` column (and the JSON's).
pub fn kind(event: &Event) -> &'static str {
    match event {
        Event::Switch(_) => "switch",
        Event::Halt { .. } => "halt",
        Event::Contact(_) => "contact",
        Event::Strand { .. } => "strand",
        Event::Break(_) => "break",
    }
}

/// One event's row, in the order of [`COLUMNS`] after `t,solver,kind`.
fn fields(event: &Event) -> [String; 11] {
    // `{:?}` keeps a decimal point or an exponent on every number (`0.0`, not `0`), so a
    // reader infers the same float dtype for each column whatever the run (pandas read a
    // column of `0` as integers); it is the shortest text that reads back as the same f64.
    let num = |v: f64| format!("{v:?}");
    let none = String::new;
    let at = |p: &[f64; 3]| [num(p[0]), num(p[1]), num(p[2])];
    match event {
        Event::Switch(s) => {
            let [x, y, z] = at(&s.position);
            let (b, a) = (num(s.phi_before), num(s.phi_after));
            [
                x,
                y,
                z,
                b,
                a,
                none(),
                none(),
                none(),
                none(),
                none(),
                none(),
            ]
        }
        Event::Halt { position, .. } => {
            let [x, y, z] = at(position);
            [
                x,
                y,
                z,
                none(),
                none(),
                none(),
                none(),
                none(),
                none(),
                none(),
                none(),
            ]
        }
        Event::Contact(c) => {
            let [x, y, z] = at(&c.position);
            let end = c.end.map_or_else(none, num);
            [
                x,
                y,
                z,
                none(),
                none(),
                end,
                num(c.max_height),
                none(),
                none(),
                none(),
                none(),
            ]
        }
        Event::Strand {
            strand, position, ..
        } => {
            let [x, y, z] = at(position);
            [
                x,
                y,
                z,
                none(),
                none(),
                none(),
                none(),
                strand.to_string(),
                none(),
                none(),
                none(),
            ]
        }
        // A segment's position is not an event's: the thread, segment and strain say it.
        Event::Break(b) => [
            none(),
            none(),
            none(),
            none(),
            none(),
            none(),
            none(),
            none(),
            b.thread.to_string(),
            b.segment.to_string(),
            num(b.strain),
        ],
    }
}

/// Write the events of `outcomes` (the ODE's first, each in time order) to `out`.
pub fn write_to<'a, S: Sample + 'a>(
    out: &mut impl Write,
    outcomes: impl IntoIterator<Item = &'a Outcome<S>>,
) -> io::Result<usize> {
    writeln!(out, "{}", COLUMNS.join(","))?;
    let mut rows = 0;
    for outcome in outcomes {
        let solver = outcome.trajectory.solver.name();
        for event in &outcome.events {
            let rest = fields(event).join(",");
            writeln!(out, "{:?},{solver},{},{rest}", event.time(), kind(event))?;
            rows += 1;
        }
    }
    Ok(rows)
}

/// Write the events CSV to `path` atomically; the number of events written.
pub fn write<'a, S: Sample + 'a>(
    path: &Path,
    outcomes: impl IntoIterator<Item = &'a Outcome<S>>,
) -> io::Result<usize> {
    let mut file = AtomicFile::create(path)?;
    let rows = write_to(file.writer(), outcomes)?;
    file.commit()?;
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::outcome::{Contact, SolverStats, Switch};
    use crate::trajectory::{RunEnd, ShakeSample, Solver, Trajectory};

    #[test]
    fn every_kind_fills_its_columns_and_leaves_the_others_empty() {
        let trajectory = Trajectory::<ShakeSample> {
            solver: Solver::Ode,
            sample_dt: 1e-3,
            samples: Vec::new(),
            end: RunEnd::Completed,
        };
        let mut outcome = Outcome::new(trajectory, SolverStats::default());
        outcome.events = vec![
            Event::Switch(Switch {
                t: 0.5,
                position: [0.25, 0.0, 0.0],
                phi_before: 0.0,
                phi_after: 0.5,
            }),
            Event::Contact(Contact {
                start: 1.0,
                position: [1.0, 2.0, 0.0],
                end: None,
                max_height: 0.125,
            }),
            Event::Strand {
                t: 2.0,
                strand: 3,
                position: [0.5, -0.5, 0.0],
            },
            Event::Halt {
                t: 3.0,
                position: [0.75, 0.0, 0.0],
            },
            Event::Break(crate::model::network::Break {
                t: 4.0,
                thread: 7,
                segment: 12,
                strain: 0.25,
            }),
        ];
        let mut out = Vec::new();
        assert_eq!(write_to(&mut out, [&outcome]).unwrap(), 5);
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], COLUMNS.join(","));
        assert_eq!(lines[1], "0.5,ode,switch,0.25,0.0,0.0,0.0,0.5,,,,,,");
        assert_eq!(lines[2], "1.0,ode,contact,1.0,2.0,0.0,,,,0.125,,,,");
        assert_eq!(lines[3], "2.0,ode,strand,0.5,-0.5,0.0,,,,,3,,,");
        assert_eq!(lines[4], "3.0,ode,halt,0.75,0.0,0.0,,,,,,,,");
        assert_eq!(lines[5], "4.0,ode,break,,,,,,,,,7,12,0.25");
        for line in &lines {
            assert_eq!(line.split(',').count(), COLUMNS.len(), "{line}");
        }
    }
}
