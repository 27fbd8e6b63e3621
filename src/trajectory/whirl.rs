//! The whirl's sample (§3.2): CSV `t,x,y,z,theta,zeta,pivot_x,pivot_y`.
//!
//! An ODE sample keeps what the integrator produced — the body's position and velocity
//! relative to the pivot — and computes the rest (the pivot, the body's place in the world,
//! the angles) when first asked, once: the conversion costs two atan2, a hypot and the
//! pivot's sine and cosine per sample, as much as the integration itself, and a sweep that
//! records only the height never needs it (docs/benchmarks.md).

use super::Sample;
use std::sync::OnceLock;

/// The whirl's quantities at one sample (§3.2): the body's position, its angles about the
/// moving pivot, the pivot — every CSV column but `t`, and the angles' rates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WhirlColumns {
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

/// What the Cartesian ODE integrates, with what its columns follow from: the body's
/// position r = C − P relative to the pivot and its velocity ṙ, and the pivot's circle.
#[derive(Debug, Clone, Copy)]
pub struct WhirlState {
    /// r = C − P, m. The pivot moves in the plane z = 0, so r's z is the body's z.
    pub relative: [f64; 3],
    /// ṙ, m/s.
    pub relative_velocity: [f64; 3],
    /// Angular speed ω of the pivot, rad/s.
    pub omega: f64,
    /// Radius b of the pivot's circle, m.
    pub pivot_radius: f64,
    /// The model's columns of this state at time t (src/model/whirl.rs: eq. 30 and its
    /// inverse), handed in because this folder imports nothing. For a finite state with
    /// |r| and b at most `f64::MAX / 2` and a finite ωt they must be finite (the angles
    /// come from atan2, the pivot is on its circle): [`Sample::is_finite`] relies on it.
    pub columns: fn(f64, &WhirlState) -> WhirlColumns,
}

/// Where a sample's columns come from.
#[derive(Debug, Clone)]
enum Source {
    /// Given by the solver that made the sample (the engine, the angles formulation).
    Given(WhirlColumns),
    /// Computed from the ODE's state on first use, then kept. Kept out of line: a sample
    /// whose columns nobody asks for (a sweep's) stays as small as the state, and writing
    /// 20,001 samples of twice the size was a tenth of a sweep point's time.
    State(WhirlState, OnceLock<Box<WhirlColumns>>),
}

/// Whirl sample (§3.2): the body's position, its angles about the moving pivot, the pivot.
#[derive(Debug, Clone)]
pub struct WhirlSample {
    /// Time, s.
    pub t: f64,
    source: Source,
}

impl WhirlSample {
    /// A sample whose columns the solver computed.
    pub fn new(t: f64, columns: WhirlColumns) -> Self {
        Self {
            t,
            source: Source::Given(columns),
        }
    }

    /// A sample of the ODE's state, its columns computed when first asked.
    pub fn from_state(t: f64, state: WhirlState) -> Self {
        Self {
            t,
            source: Source::State(state, OnceLock::new()),
        }
    }

    /// The sample's quantities (computed now if this is their first use).
    pub fn columns(&self) -> &WhirlColumns {
        match &self.source {
            Source::Given(columns) => columns,
            Source::State(state, columns) => {
                columns.get_or_init(|| Box::new((state.columns)(self.t, state)))
            }
        }
    }

    /// Whether the columns are at hand: computed already, or given by the solver.
    pub fn columns_computed(&self) -> bool {
        match &self.source {
            Source::Given(_) => true,
            Source::State(_, columns) => columns.get().is_some(),
        }
    }

    /// The ODE's state, if the sample was made from one.
    pub fn state(&self) -> Option<&WhirlState> {
        match &self.source {
            Source::Given(_) => None,
            Source::State(state, _) => Some(state),
        }
    }

    /// Height z of the centre of mass, m (z = 0: the web plane), without the other columns.
    pub fn z(&self) -> f64 {
        match &self.source {
            Source::Given(columns) => columns.position[2],
            Source::State(state, _) => state.relative[2],
        }
    }

    /// Centre of mass (x, y, z), m (eq. 30).
    pub fn position(&self) -> [f64; 3] {
        self.columns().position
    }

    /// θ, rad, in [0, π].
    pub fn theta(&self) -> f64 {
        self.columns().theta
    }

    /// θ̇, rad/s.
    pub fn theta_dot(&self) -> f64 {
        self.columns().theta_dot
    }

    /// ζ, rad, in (−π, π].
    pub fn zeta(&self) -> f64 {
        self.columns().zeta
    }

    /// ζ̇, rad/s.
    pub fn zeta_dot(&self) -> f64 {
        self.columns().zeta_dot
    }

    /// Pivot position (x, y), m.
    pub fn pivot(&self) -> [f64; 2] {
        self.columns().pivot
    }

    /// Whether every value of the CSV row is finite, from the columns themselves (computed
    /// if need be): the engine's samples, and ODE states out of [`Sample::is_finite`]'s bounds.
    #[cold]
    fn columns_finite(&self) -> bool {
        self.values().iter().all(|v| v.is_finite())
    }

    /// The CSV row's values, in [`Sample::COLUMNS`]' order.
    fn values(&self) -> [f64; 8] {
        let c = self.columns();
        let [x, y, z] = c.position;
        [self.t, x, y, z, c.theta, c.zeta, c.pivot[0], c.pivot[1]]
    }
}

/// Two samples are equal when their times and quantities are, whatever they came from.
impl PartialEq for WhirlSample {
    fn eq(&self, other: &Self) -> bool {
        self.t == other.t && self.columns() == other.columns()
    }
}

impl Sample for WhirlSample {
    const COLUMNS: &'static [&'static str] =
        &["t", "x", "y", "z", "theta", "zeta", "pivot_x", "pivot_y"];
    fn time(&self) -> f64 {
        self.t
    }
    fn row(&self) -> Vec<f64> {
        self.values().to_vec()
    }
    /// Checked on every sample of every run (a sweep's points too), so an ODE sample answers
    /// from its state, without its columns: a finite state of bounded size has finite
    /// columns ([`WhirlState::columns`]). Outside those bounds the columns are computed and
    /// checked.
    #[inline]
    fn is_finite(&self) -> bool {
        if let Source::State(s, _) = &self.source {
            let [x, y, z] = s.relative;
            // A NaN or an infinity anywhere makes the sum fail the comparison.
            let size = x.abs() + y.abs() + z.abs() + s.pivot_radius.abs();
            if size <= f64::MAX / 2.0 && self.t.is_finite() && (s.omega * self.t).is_finite() {
                return true;
            }
        }
        self.columns_finite()
    }
    fn position(&self) -> [f64; 3] {
        self.columns().position
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    static CALLS: AtomicUsize = AtomicUsize::new(0);

    /// Stand-in columns (the model's are in src/model/whirl.rs), counting its calls.
    fn counted(t: f64, s: &WhirlState) -> WhirlColumns {
        CALLS.fetch_add(1, Ordering::SeqCst);
        let [x, y, z] = s.relative;
        let pivot = [s.pivot_radius * (s.omega * t).cos(), 0.0];
        WhirlColumns {
            position: [pivot[0] + x, pivot[1] + y, z],
            theta: x.hypot(y).atan2(-z),
            theta_dot: 0.0,
            zeta: 0.0,
            zeta_dot: 0.0,
            pivot,
        }
    }

    fn state(relative: [f64; 3], pivot_radius: f64) -> WhirlState {
        WhirlState {
            relative,
            relative_velocity: [0.0; 3],
            omega: 9.0,
            pivot_radius,
            columns: counted,
        }
    }

    #[test]
    fn an_ode_sample_computes_its_columns_when_first_asked_and_once() {
        let before = CALLS.load(Ordering::SeqCst);
        let s = WhirlSample::from_state(0.5, state([0.01, 0.0, -0.04], 0.025));
        // The height and the finiteness check come from the state.
        assert_eq!(s.z(), -0.04);
        assert!(s.is_finite());
        assert!(!s.columns_computed());
        let row = s.row();
        assert!(s.columns_computed());
        assert_eq!(row, s.row());
        assert_eq!(s.position(), [row[1], row[2], row[3]]);
        assert_eq!(s.theta(), row[4]);
        assert_eq!(CALLS.load(Ordering::SeqCst) - before, 1);
        // A sample made from its columns is equal to it.
        assert_eq!(WhirlSample::new(0.5, *s.columns()), s);
    }

    #[test]
    fn a_state_whose_columns_overflow_or_are_not_numbers_is_not_finite() {
        // r finite, but C = P + r overflows: out of the state check's bounds, the columns
        // themselves are checked.
        let huge = WhirlSample::from_state(0.0, state([f64::MAX, 0.0, -1.0], f64::MAX));
        assert!(!huge.is_finite());
        assert_eq!(huge.position()[0], f64::INFINITY);
        for bad in [f64::NAN, f64::INFINITY] {
            assert!(!WhirlSample::from_state(0.0, state([bad, 0.0, 0.0], 0.025)).is_finite());
            assert!(!WhirlSample::from_state(bad, state([0.0, 0.0, -0.05], 0.025)).is_finite());
        }
        // Large but within bounds: finite, as the columns are.
        let large = WhirlSample::from_state(1e300, state([1e300, -1e300, 1e300], 1e300));
        assert!(large.is_finite());
        assert!(large.columns_finite());
    }
}
