//! What a trajectory says: turning points, frequency, amplitude per cycle, orbit class,
//! first-integral drift, and the agreement of two trajectories. Works on samples only, so
//! it treats the ODE's and the engine's trajectories alike.

use crate::trajectory::{Sample, Trajectory};

/// A turning point of a coordinate: its velocity changes sign.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurningPoint {
    /// Time, s (linear interpolation of the velocity between samples).
    pub t: f64,
    /// Coordinate there (cubic Hermite interpolation from positions and velocities).
    pub value: f64,
    /// True for a maximum (velocity + → −), false for a minimum.
    pub maximum: bool,
}

/// Turning points of a coordinate sampled at `t` with values `q` and velocities `v`.
/// Velocities within 1e-9 of the run's largest are treated as zero (a body at rest, or an
/// overdamped approach whose velocity only rounding flips), and skipped.
pub fn turning_points(t: &[f64], q: &[f64], v: &[f64]) -> Vec<TurningPoint> {
    let mut points = Vec::new();
    let mut last: Option<usize> = None;
    let rest = 1e-9 * v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for i in 0..t.len() {
        if v[i].abs() <= rest {
            continue;
        }
        if let Some(j) = last
            && v[j].signum() != v[i].signum()
        {
            let h = t[i] - t[j];
            let s = v[j] / (v[j] - v[i]);
            // Hermite basis on [t_j, t_i] with s ∈ [0, 1].
            let (h00, h10, h01, h11) = (
                2.0 * s.powi(3) - 3.0 * s * s + 1.0,
                s.powi(3) - 2.0 * s * s + s,
                -2.0 * s.powi(3) + 3.0 * s * s,
                s.powi(3) - s * s,
            );
            let value = h00 * q[j] + h10 * h * v[j] + h01 * q[i] + h11 * h * v[i];
            points.push(TurningPoint {
                t: t[j] + s * h,
                value,
                maximum: v[j] > 0.0,
            });
        }
        last = Some(i);
    }
    points
}

/// Frequency, Hz, from the maxima among `points`: (number of full cycles)/(their span).
/// `None` with fewer than two maxima.
pub fn frequency(points: &[TurningPoint]) -> Option<f64> {
    let maxima: Vec<f64> = points.iter().filter(|p| p.maximum).map(|p| p.t).collect();
    if maxima.len() < 2 {
        return None;
    }
    Some((maxima.len() - 1) as f64 / (maxima[maxima.len() - 1] - maxima[0]))
}

/// Successive maxima, m: the amplitude reached at the end of each cycle.
pub fn maxima(points: &[TurningPoint]) -> Vec<f64> {
    points
        .iter()
        .filter(|p| p.maximum)
        .map(|p| p.value)
        .collect()
}

/// Change of the maximum from one cycle to the next, m.
pub fn amplitude_per_cycle(points: &[TurningPoint]) -> Vec<f64> {
    maxima(points).windows(2).map(|w| w[1] - w[0]).collect()
}

/// Class of a planar orbit about the web's centre (§3.3, [19]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OrbitClass {
    /// The angular momentum about the centre changes sign: the body swings back and forth
    /// through the central region without circulating (Figure 5a).
    Box,
    /// The angular momentum keeps its sign: the body circulates around the centre (5b).
    Loop,
}

impl OrbitClass {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            OrbitClass::Box => "box",
            OrbitClass::Loop => "loop",
        }
    }
}

/// Box or loop, from the angular momentum L = x ẏ − y ẋ about the centre over the run: a
/// loop keeps L of one sign and away from zero (above 1e-3 of max|r|·max|v|); anything else —
/// L changing sign, or a straight-line swing with L ≈ 0 — is a box. Also returns how often
/// L changes sign (ignoring values below 1e-9 of that scale, which are rounding).
pub fn orbit_class(x: &[f64], y: &[f64], vx: &[f64], vy: &[f64]) -> (OrbitClass, usize) {
    let momentum: Vec<f64> = (0..x.len()).map(|i| x[i] * vy[i] - y[i] * vx[i]).collect();
    let reach = (0..x.len()).map(|i| x[i].hypot(y[i])).fold(0.0, f64::max);
    let speed = (0..x.len()).map(|i| vx[i].hypot(vy[i])).fold(0.0, f64::max);
    let scale = reach * speed;
    let mut reversals = 0;
    let mut current = 0.0;
    for l in &momentum {
        if l.abs() > 1e-9 * scale {
            if current != 0.0 && l.signum() != current {
                reversals += 1;
            }
            current = l.signum();
        }
    }
    let sign = momentum.first().copied().unwrap_or(0.0).signum();
    let circulates = scale > 0.0 && momentum.iter().all(|l| l * sign > 1e-3 * scale);
    (
        if circulates {
            OrbitClass::Loop
        } else {
            OrbitClass::Box
        },
        reversals,
    )
}

/// Principal axis and anisotropy of a planar path's positions (x, y): the angle of the
/// major axis of their covariance from the vertical (y), rad, and 1 − λ_min/λ_max of its
/// eigenvalues (0 for a round cloud, 1 for a straight line): does an orbit have a preferred
/// direction (§4's stabilimentum)?
pub fn principal_axis(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
        sxy += (a - mx) * (b - my);
    }
    let angle_from_x = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let mean = 0.5 * (sxx + syy);
    let spread = (0.25 * (sxx - syy).powi(2) + sxy * sxy).sqrt();
    let (major, minor) = (mean + spread, (mean - spread).max(0.0));
    (
        std::f64::consts::FRAC_PI_2 - angle_from_x,
        1.0 - minor / major,
    )
}

/// Largest |I(t) − I(0)| of a first integral along a run, in its own units.
pub fn drift(values: &[f64]) -> f64 {
    let Some(first) = values.first() else {
        return 0.0;
    };
    values.iter().map(|v| (v - first).abs()).fold(0.0, f64::max)
}

/// Largest relative change of a first integral within any stretch of consecutive samples
/// that share a posture (the shake's and web3d's swings, between the spider's switches):
/// zero for the exact undamped solution, so a measure of solver error. `posture` gives a
/// sample's leg angle, `integral` the first integral there; each stretch is measured
/// against its largest |value|.
pub fn drift_within_stretches<S>(
    samples: &[S],
    posture: impl Fn(&S) -> f64,
    integral: impl Fn(&S) -> f64,
) -> f64 {
    let mut worst: f64 = 0.0;
    let mut start = 0;
    for i in 1..=samples.len() {
        if i == samples.len() || posture(&samples[i]) != posture(&samples[start]) {
            let values: Vec<f64> = samples[start..i].iter().map(&integral).collect();
            let scale = values
                .iter()
                .fold(0.0f64, |m, e| m.max(e.abs()))
                .max(f64::MIN_POSITIVE);
            worst = worst.max(drift(&values) / scale);
            start = i;
        }
    }
    worst
}

/// Agreement of two trajectories of the same motion on their common sample times.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Agreement {
    /// Largest distance between the two bodies' positions, m.
    pub max_position_error: f64,
    /// Time of that largest error, s.
    pub at: f64,
    /// Number of common samples compared.
    pub samples: usize,
}

/// |a − b| of the body position at the sample times both trajectories have, m, as
/// (index in `b`, time, error): samples are paired by time (within 1e-6 of the finer
/// spacing), so runs with different `sample_dt` or lengths compare only where they meet.
pub fn position_errors<S: Sample>(a: &Trajectory<S>, b: &Trajectory<S>) -> Vec<(usize, f64, f64)> {
    let mut errors = Vec::new();
    PositionErrors::default().extend(a, b, &mut errors);
    errors
}

/// [`position_errors`] computed piece by piece while `b` grows (a recording following the
/// engine's run): each call pairs the samples of `b` added since the last one.
#[derive(Debug, Clone, Default)]
pub struct PositionErrors {
    /// The sample of `a` the next pairing starts from.
    a_next: usize,
    /// The first sample of `b` not yet paired.
    b_next: usize,
}

impl PositionErrors {
    /// Append to `errors` the (index in `b`, time, |a − b| in m) of `b`'s new samples.
    pub fn extend<S: Sample>(
        &mut self,
        a: &Trajectory<S>,
        b: &Trajectory<S>,
        errors: &mut Vec<(usize, f64, f64)>,
    ) {
        let tolerance = 1e-6 * a.sample_dt.min(b.sample_dt);
        while let Some(sb) = b.samples.get(self.b_next) {
            let t = sb.time();
            while self.a_next < a.samples.len() && a.samples[self.a_next].time() < t - tolerance {
                self.a_next += 1;
            }
            let Some(sa) = a.samples.get(self.a_next) else {
                // `a` has ended: no later sample of `b` can be paired.
                self.b_next = usize::MAX;
                return;
            };
            if (sa.time() - t).abs() <= tolerance {
                let (pa, pb) = (sa.position(), sb.position());
                let e =
                    ((pa[0] - pb[0]).powi(2) + (pa[1] - pb[1]).powi(2) + (pa[2] - pb[2]).powi(2))
                        .sqrt();
                errors.push((self.b_next, t, e));
            }
            self.b_next += 1;
        }
    }
}

/// The agreement of two trajectories of the same motion: the largest position error over
/// the samples they share in time ([`position_errors`]). The one engine−ODE comparison of
/// the CLI, the report and the recordings.
pub fn agreement<S: Sample>(a: &Trajectory<S>, b: &Trajectory<S>) -> Agreement {
    let errors = position_errors(a, b);
    let mut worst = Agreement {
        max_position_error: 0.0,
        at: 0.0,
        samples: errors.len(),
    };
    for (_, t, e) in errors {
        if e > worst.max_position_error {
            worst.max_position_error = e;
            worst.at = t;
        }
    }
    worst
}
