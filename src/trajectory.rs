//! The one trajectory type both solvers produce: samples at `k * sample_dt`, and how the
//! run ended. Analysis and recorders read it without knowing which solver made it.

use std::fmt;

/// Which solver produced a trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Solver {
    /// The paper's reduced Lagrangian ODEs (src/model, integrated by src/ode.rs).
    Ode,
    /// The rapier rigid-body scene (src/engine).
    Engine,
}

impl Solver {
    /// Lower-case name, as used in file names and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Solver::Ode => "ode",
            Solver::Engine => "engine",
        }
    }
}

impl fmt::Display for Solver {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One sample of a motion. `COLUMNS` and [`Sample::row`] are the CSV contract of DESIGN.md.
pub trait Sample: Clone + fmt::Debug + Send + Sync {
    /// CSV header, in order, starting with `t`.
    const COLUMNS: &'static [&'static str];
    /// Time of the sample, s.
    fn time(&self) -> f64;
    /// Values in the order of [`Sample::COLUMNS`] (SI units, radians).
    fn row(&self) -> Vec<f64>;
    /// Position of the spider's centre of mass in the world frame, m (z up).
    fn position(&self) -> [f64; 3];
    /// Whether every value of [`Sample::row`] is finite. Checked on every sample of every
    /// run, so the sample types answer it without building the row (an allocation per
    /// sample was a third of a short sweep point's time).
    fn is_finite(&self) -> bool {
        self.row().iter().all(|v| v.is_finite())
    }
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum RunEnd {
    /// The run reached `t_end`.
    Completed,
    /// The motion stopped at a Filippov pseudo-equilibrium (the shake's damping strategy,
    /// §3.1): from `t` on the spider rests at `position` with zero velocity.
    Halted {
        /// Halt time, s.
        t: f64,
        /// Position where the motion stopped, m.
        position: f64,
    },
    /// The run failed (non-finite state, solver failure) at time `t`; the samples before
    /// `t` are valid.
    Failed {
        /// Time of the failure, s.
        t: f64,
        /// What went wrong.
        reason: String,
    },
}

/// Samples of one run at a fixed spacing, from one solver.
#[derive(Debug, Clone)]
pub struct Trajectory<S: Sample> {
    /// Solver that produced the samples.
    pub solver: Solver,
    /// Spacing of the samples, s.
    pub sample_dt: f64,
    /// The samples, at `k * sample_dt` for k = 0, 1, …
    pub samples: Vec<S>,
    /// How the run ended.
    pub end: RunEnd,
}

impl<S: Sample> Trajectory<S> {
    /// Sample times, s.
    pub fn times(&self) -> Vec<f64> {
        self.samples.iter().map(Sample::time).collect()
    }

    /// One CSV column by name, or `None` if the sample type has no such column.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let index = S::COLUMNS.iter().position(|c| *c == name)?;
        Some(self.samples.iter().map(|s| s.row()[index]).collect())
    }

    /// True when the run failed before its end time.
    pub fn failed(&self) -> bool {
        matches!(self.end, RunEnd::Failed { .. })
    }

    /// End the trajectory at its first sample with a non-finite value (an overflow the
    /// solver did not catch): that sample and the ones after it are dropped and the run is
    /// marked failed, so no NaN or infinity reaches a CSV, a recording or a summary and the
    /// command exits 1.
    pub fn end_at_non_finite(&mut self) {
        let Some(k) = self.samples.iter().position(|s| !s.is_finite()) else {
            return;
        };
        let row = self.samples[k].row();
        let column = row
            .iter()
            .position(|v| !v.is_finite())
            .map_or("?", |c| S::COLUMNS[c]);
        let t = self.samples[k].time();
        self.samples.truncate(k);
        self.end = RunEnd::Failed {
            t: if t.is_finite() { t } else { 0.0 },
            reason: format!("{column} became non-finite"),
        };
    }
}

/// Shake sample (§2.2): the body's transverse displacement and the leg angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShakeSample {
    /// Time, s.
    pub t: f64,
    /// Transverse displacement x of the centre of mass, m (eq. 4).
    pub x: f64,
    /// Velocity ẋ, m/s.
    pub vx: f64,
    /// Leg angle φ to the vertical, rad (eq. 3). While halted at the Filippov
    /// pseudo-equilibrium this is the posture that holds the body still, asin(x/h).
    pub phi: f64,
}

impl Sample for ShakeSample {
    const COLUMNS: &'static [&'static str] = &["t", "x", "vx", "phi"];
    fn time(&self) -> f64 {
        self.t
    }
    fn row(&self) -> Vec<f64> {
        vec![self.t, self.x, self.vx, self.phi]
    }
    fn is_finite(&self) -> bool {
        [self.t, self.x, self.vx, self.phi]
            .iter()
            .all(|v| v.is_finite())
    }
    fn position(&self) -> [f64; 3] {
        [self.x, 0.0, 0.0]
    }
}

/// Whirl sample (§3.2): the body's position, its angles about the moving pivot, the pivot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WhirlSample {
    /// Time, s.
    pub t: f64,
    /// Centre of mass (x, y, z), m (eq. 30); z = 0 is the plane of the web, z up.
    pub position: [f64; 3],
    /// Angle θ between the leg and the downward vertical, rad, in [0, π].
    pub theta: f64,
    /// θ̇, rad/s.
    pub theta_dot: f64,
    /// Angle ζ of the body's azimuth behind the pivot's, rad, wrapped to (−π, π].
    pub zeta: f64,
    /// ζ̇, rad/s.
    pub zeta_dot: f64,
    /// Pivot position (x, y) on its circle, m.
    pub pivot: [f64; 2],
}

impl Sample for WhirlSample {
    const COLUMNS: &'static [&'static str] =
        &["t", "x", "y", "z", "theta", "zeta", "pivot_x", "pivot_y"];
    fn time(&self) -> f64 {
        self.t
    }
    fn row(&self) -> Vec<f64> {
        let [x, y, z] = self.position;
        vec![
            self.t,
            x,
            y,
            z,
            self.theta,
            self.zeta,
            self.pivot[0],
            self.pivot[1],
        ]
    }
    fn is_finite(&self) -> bool {
        let [x, y, z] = self.position;
        [
            self.t,
            x,
            y,
            z,
            self.theta,
            self.zeta,
            self.pivot[0],
            self.pivot[1],
        ]
        .iter()
        .all(|v| v.is_finite())
    }
    fn position(&self) -> [f64; 3] {
        self.position
    }
}

/// Vibrate sample (§2.3, §3.3): the body's position and velocity in the plane of the web.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VibrateSample {
    /// Time, s.
    pub t: f64,
    /// Position x in the web plane, m.
    pub x: f64,
    /// Position y in the web plane, m.
    pub y: f64,
    /// Velocity ẋ, m/s.
    pub vx: f64,
    /// Velocity ẏ, m/s.
    pub vy: f64,
    /// Strands under tension; for the continuum web, the taut fraction of the hoop in [0, 1].
    pub taut: f64,
}

impl Sample for VibrateSample {
    const COLUMNS: &'static [&'static str] = &["t", "x", "y", "vx", "vy", "taut"];
    fn time(&self) -> f64 {
        self.t
    }
    fn row(&self) -> Vec<f64> {
        vec![self.t, self.x, self.y, self.vx, self.vy, self.taut]
    }
    fn is_finite(&self) -> bool {
        [self.t, self.x, self.y, self.vx, self.vy, self.taut]
            .iter()
            .all(|v| v.is_finite())
    }
    fn position(&self) -> [f64; 3] {
        [self.x, self.y, 0.0]
    }
}

/// Web3d sample (§2.3 in ℝ³, §4): the body's position and velocity, the posture, the
/// strands under tension.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Web3dSample {
    /// Time, s.
    pub t: f64,
    /// Centre of mass (x, y, z), m; z = 0 is the web plane, z its normal.
    pub position: [f64; 3],
    /// Velocity, m/s.
    pub velocity: [f64; 3],
    /// Posture φ of the legs to the web plane, rad; while sliding or halted at a Filippov
    /// point, the posture φ* that balances the normal force.
    pub phi: f64,
    /// Number of taut strands.
    pub taut: usize,
}

impl Sample for Web3dSample {
    const COLUMNS: &'static [&'static str] = &["t", "x", "y", "z", "vx", "vy", "vz", "phi", "taut"];
    fn time(&self) -> f64 {
        self.t
    }
    fn row(&self) -> Vec<f64> {
        let [x, y, z] = self.position;
        let [vx, vy, vz] = self.velocity;
        vec![self.t, x, y, z, vx, vy, vz, self.phi, self.taut as f64]
    }
    fn is_finite(&self) -> bool {
        let [x, y, z] = self.position;
        let [vx, vy, vz] = self.velocity;
        [self.t, x, y, z, vx, vy, vz, self.phi]
            .iter()
            .all(|v| v.is_finite())
    }
    fn position(&self) -> [f64; 3] {
        self.position
    }
}
