//! What one solver run produced — the same type from the reduced ODEs and from the engine:
//! the trajectory, the solver's own statistics, and the discrete events of the run
//! (posture switches, halts, touches of the web, strands going slack or taut, threads
//! breaking).

use crate::trajectory::{Sample, Trajectory};

/// A solver run of one motion.
#[derive(Debug, Clone)]
pub struct Outcome<S: Sample> {
    /// Samples at `k * sample_dt`, and how the run ended.
    pub trajectory: Trajectory<S>,
    /// Steps, right-hand-side evaluations, step size, wall time.
    pub stats: SolverStats,
    /// The run's discrete events, in time order.
    pub events: Vec<Event>,
}

/// What a solver did to produce a trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SolverStats {
    /// Accepted steps: the ODE solver's adaptive steps, or the engine's fixed steps.
    pub steps: usize,
    /// Evaluations of the ODE's right-hand side (`None` for the engine, which has none).
    pub rhs_evaluations: Option<usize>,
    /// The engine's fixed step, s (`None` for the adaptive ODE solver).
    pub step: Option<f64>,
    /// Largest violation of a rigid constraint over the run, m: the engine whirl's leg
    /// (|length − ℓ|); `None` where the scene has no such constraint.
    pub constraint_drift: Option<f64>,
    /// Wall-clock time of the run, s.
    pub wall_time: f64,
}

/// A discrete event of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event {
    /// The spider changed its leg angle at a turning point.
    Switch(Switch),
    /// The motion stopped at a Filippov pseudo-equilibrium (§3.1's damping strategy).
    Halt {
        /// Time of the halt, s.
        t: f64,
        /// Where the body rests, m.
        position: [f64; 3],
    },
    /// The body touched the plane of the web.
    Contact(Contact),
    /// A strand went slack or taut (a kink of eq. 15, where the ODE solver restarts).
    Strand {
        /// Time, s.
        t: f64,
        /// Index of the strand.
        strand: usize,
        /// Where the body is, m: on the circle where the strand has its natural length.
        position: [f64; 3],
    },
    /// A web thread broke: its segment past its kind's breaking strain was removed
    /// (`network`; [`crate::model::network::breaking`]).
    Break(crate::model::network::Break),
}

/// A switch of the leg angle at a turning point of the out-of-plane velocity (§3.1; the
/// shake and web3d strategies), the position continuous (eq. 14).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Switch {
    /// Time of the turning point, s.
    pub t: f64,
    /// Position of the body there, m (the shake's x is the first component).
    pub position: [f64; 3],
    /// Leg angle before, rad.
    pub phi_before: f64,
    /// Leg angle after, rad.
    pub phi_after: f64,
}

/// One touch of the web: an interval during which the body's centre is above the plane of
/// the web (z > 0), where the model would have it pass through the web (§3.2, Figure 4c).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Time the body reaches the web plane, s.
    pub start: f64,
    /// Where it reaches the plane, m.
    pub position: [f64; 3],
    /// Time it leaves again, s; `None` if still above at the end of the run.
    pub end: Option<f64>,
    /// Highest z reached during the touch, m.
    pub max_height: f64,
}

impl Event {
    /// Time of the event, s (the start, for a contact).
    pub fn time(&self) -> f64 {
        match self {
            Event::Switch(s) => s.t,
            Event::Halt { t, .. } | Event::Strand { t, .. } => *t,
            Event::Contact(c) => c.start,
            Event::Break(b) => b.t,
        }
    }
}

impl SolverStats {
    /// The statistics of an ODE run: its accepted steps and RHS evaluations, timed from
    /// `started`.
    pub fn ode(steps: usize, rhs_evaluations: usize, started: std::time::Instant) -> Self {
        Self {
            steps,
            rhs_evaluations: Some(rhs_evaluations),
            step: None,
            constraint_drift: None,
            wall_time: started.elapsed().as_secs_f64(),
        }
    }
}

impl<S: Sample> Outcome<S> {
    /// An outcome with no events.
    pub fn new(trajectory: Trajectory<S>, stats: SolverStats) -> Self {
        Self {
            trajectory,
            stats,
            events: Vec::new(),
        }
    }

    /// The posture switches, in time order.
    pub fn switches(&self) -> Vec<Switch> {
        self.events
            .iter()
            .filter_map(|e| match e {
                Event::Switch(s) => Some(*s),
                _ => None,
            })
            .collect()
    }

    /// The touches of the web plane, in time order.
    pub fn contacts(&self) -> Vec<Contact> {
        self.events
            .iter()
            .filter_map(|e| match e {
                Event::Contact(c) => Some(*c),
                _ => None,
            })
            .collect()
    }

    /// The threads that broke, in time order.
    pub fn breaks(&self) -> Vec<crate::model::network::Break> {
        self.events
            .iter()
            .filter_map(|e| match e {
                Event::Break(b) => Some(*b),
                _ => None,
            })
            .collect()
    }

    /// How many strands went slack or taut.
    pub fn strand_transitions(&self) -> usize {
        self.events
            .iter()
            .filter(|e| matches!(e, Event::Strand { .. }))
            .count()
    }
}
