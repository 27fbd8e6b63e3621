//! Whirling (§3.2): the body hangs from a massless leg of length ℓ whose top, the pivot,
//! circles at radius b with angular speed ω in the plane z = 0 (eq. 30) — a parametrically
//! forced spherical pendulum.
//!
//! Two formulations: the paper's angles (θ, ζ) of eqs. (31)–(32), singular at sin θ = 0,
//! and the body's position relative to the pivot in Cartesian coordinates with the leg's
//! tension as a Lagrange multiplier, which has no singularity. Both share [`WhirlParams`].

use crate::ode::{self, EventAction, Events, OdeSettings, State};
use crate::outcome::{Contact, Event, Outcome, SolverStats};
use crate::trajectory::{Solver, Trajectory, WhirlColumns, WhirlSample, WhirlState};
use nalgebra::{Matrix4, Vector3};
use std::f64::consts::PI;

/// Parameters of the whirling model (eq. 34).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WhirlParams {
    /// Gravitational acceleration g, m/s² (eq. 34: 9.8).
    pub gravity: f64,
    /// Length ℓ of the load-bearing leg, m (eq. 34: 0.05).
    pub leg_length: f64,
    /// Radius b of the pivot's circle, m (eq. 34: ℓ/2).
    pub pivot_radius: f64,
    /// Angular speed ω of the pivot, rad/s (Figure 4: 5, 9, 12).
    pub omega: f64,
}

impl WhirlParams {
    /// The fastest linear angular frequency of the whirl, rad/s: the larger of the drive
    /// ω and the hanging pendulum's small-swing frequency √(g/ℓ) — the rates the engine's
    /// step must resolve (Störmer–Verlet bound ω·dt < 2, [`super::VERLET_STABILITY_LIMIT`]).
    pub fn fastest_frequency(&self) -> f64 {
        self.omega
            .abs()
            .max((self.gravity.abs() / self.leg_length).sqrt())
    }

    /// Eq. (34) with the given ω.
    pub fn paper(omega: f64) -> Self {
        use super::paper;
        Self {
            gravity: paper::GRAVITY,
            leg_length: paper::WHIRL_LEG_LENGTH,
            pivot_radius: paper::PIVOT_RADIUS,
            omega,
        }
    }

    /// Pivot position P = (b cos ωt, b sin ωt, 0), m.
    pub fn pivot(&self, t: f64) -> [f64; 2] {
        pivot_on_circle(self.pivot_radius, self.omega, t)
    }

    /// Pivot velocity Ṗ = (−bω sin ωt, bω cos ωt, 0), m/s.
    pub fn pivot_velocity(&self, t: f64) -> [f64; 2] {
        let (s, c) = (self.omega * t).sin_cos();
        let speed = self.pivot_radius * self.omega;
        [-speed * s, speed * c]
    }

    /// Pivot acceleration a_P = −ω²P, m/s².
    pub fn pivot_acceleration(&self, t: f64) -> [f64; 3] {
        let [px, py] = self.pivot(t);
        let w2 = self.omega * self.omega;
        [-w2 * px, -w2 * py, 0.0]
    }

    /// Acceleration the body feels relative to the pivot, besides the leg's pull, m/s²:
    /// gravity −g ẑ and the inertial force −a_P of the pivot's circular motion,
    /// a_P = −ω²P.
    pub fn applied_relative_acceleration(&self, t: f64) -> Vector3<f64> {
        let [px, py] = self.pivot(t);
        let w2 = self.omega * self.omega;
        Vector3::new(w2 * px, w2 * py, -self.gravity)
    }

    /// The leg's pull per unit length λ, 1/s², that keeps |r| = ℓ for the body at r = C − P
    /// moving at ṙ relative to the pivot under `applied` (from d²|r|²/dt² = 0):
    /// λ = −(|ṙ|² + r·applied)/|r|². The body's relative acceleration is applied + λr.
    pub fn leg_pull(r: &Vector3<f64>, v: &Vector3<f64>, applied: &Vector3<f64>) -> f64 {
        -(v.norm_squared() + r.dot(applied)) / r.norm_squared()
    }

    /// Eq. (30): the body's position (x, y, z), m, from the angles at time t.
    pub fn position(&self, t: f64, theta: f64, zeta: f64) -> [f64; 3] {
        let [px, py] = self.pivot(t);
        let azimuth = self.omega * t + zeta;
        let l = self.leg_length;
        [
            px + l * theta.sin() * azimuth.cos(),
            py + l * theta.sin() * azimuth.sin(),
            -l * theta.cos(),
        ]
    }

    /// Eqs. (31)–(32) solved for (θ̈, ζ̈), rad/s², at state (θ, θ̇, ζ, ζ̇).
    /// Eq. (32) divides by sin θ: singular when the body is straight below the pivot.
    pub fn angular_acceleration(
        &self,
        theta: f64,
        theta_dot: f64,
        zeta: f64,
        zeta_dot: f64,
    ) -> (f64, f64) {
        let (l, b, w, g) = (self.leg_length, self.pivot_radius, self.omega, self.gravity);
        let spin = w + zeta_dot;
        let theta_dd = spin * spin * theta.cos() * theta.sin()
            + b * w * w * theta.cos() * zeta.cos() / l
            - g * theta.sin() / l;
        let zeta_dd = -(2.0 * l * spin * theta_dot * theta.cos() + b * w * w * zeta.sin())
            / (l * theta.sin());
        (theta_dd, zeta_dd)
    }

    /// Right-hand side of the Cartesian formulation, state (r, ṙ) with r = C − P:
    /// r̈ = −g ẑ − a_P + λ r, λ = −(|ṙ|² + r·(−g ẑ − a_P))/|r|² keeps |r| = ℓ.
    pub fn cartesian_rhs(&self, t: f64, y: &State<6>) -> State<6> {
        let r = Vector3::new(y[0], y[1], y[2]);
        let v = Vector3::new(y[3], y[4], y[5]);
        let applied = self.applied_relative_acceleration(t);
        let a = applied + Self::leg_pull(&r, &v, &applied) * r;
        State::<6>::new(v[0], v[1], v[2], a[0], a[1], a[2])
    }

    /// Jacobi integral per unit mass, J/kg, from the angles: the Lagrangian has no explicit
    /// time dependence in the frame rotating with the pivot, so
    /// J = ½ℓ²(θ̇² + ζ̇² sin²θ) − ½ω²|s_⊥|² − gℓ cos θ is conserved, where s_⊥ is the body's
    /// horizontal position in that frame (docs/paper-notes.md).
    pub fn jacobi(&self, theta: f64, theta_dot: f64, zeta: f64, zeta_dot: f64) -> f64 {
        let (l, b, w, g) = (self.leg_length, self.pivot_radius, self.omega, self.gravity);
        let sx = b + l * theta.sin() * zeta.cos();
        let sy = l * theta.sin() * zeta.sin();
        0.5 * l * l * (theta_dot * theta_dot + zeta_dot * zeta_dot * theta.sin().powi(2))
            - 0.5 * w * w * (sx * sx + sy * sy)
            - g * l * theta.cos()
    }

    /// Residual of eq. (31) at a relative equilibrium (θ̇ = ζ̇ = 0, ζ fixed), m/s²:
    /// −ℓω² cos θ sin θ − bω² cos θ cos ζ + g sin θ.
    pub fn equilibrium_residual(&self, theta: f64, zeta: f64) -> f64 {
        let (l, b, w, g) = (self.leg_length, self.pivot_radius, self.omega, self.gravity);
        -l * w * w * theta.cos() * theta.sin() - b * w * w * theta.cos() * zeta.cos()
            + g * theta.sin()
    }

    /// θ₊ ∈ (0, π/2): the co-rotating relative equilibrium with ζ = 0 (§3.2), rad; `None`
    /// when there is none inside the interval (ω = 0: the body simply hangs at θ = 0).
    pub fn theta_plus(&self) -> Option<f64> {
        bracketed_root(
            |th| self.equilibrium_residual(th, 0.0),
            1e-12,
            PI / 2.0 - 1e-12,
        )
    }

    /// θ₋ ∈ (π/2, π): the relative equilibrium with ζ = π above the pivot plane, rad;
    /// `None` when there is none (ω = 0 or b = 0: only θ = π).
    pub fn theta_minus(&self) -> Option<f64> {
        bracketed_root(
            |th| self.equilibrium_residual(th, PI),
            PI / 2.0 + 1e-12,
            PI - 1e-12,
        )
    }

    /// Relative equilibria with ζ = π and θ ∈ (0, π/2), rad: the pair born in the
    /// saddle-node of eq. (33); empty below the fold.
    pub fn fold_pair(&self) -> Vec<f64> {
        roots(
            |th| self.equilibrium_residual(th, PI),
            1e-9,
            PI / 2.0 - 1e-9,
            20_000,
        )
    }

    /// Eq. (33): ω above which the pair exists, rad/s:
    /// √(g/ℓ) [1 − (b/ℓ)^{2/3}]^{−3/4}; `None` for b ≥ ℓ, where the pair never exists.
    pub fn fold_omega_formula(&self) -> Option<f64> {
        let ratio = self.pivot_radius / self.leg_length;
        (ratio < 1.0).then(|| {
            (self.gravity / self.leg_length).sqrt() * (1.0 - ratio.powf(2.0 / 3.0)).powf(-0.75)
        })
    }

    /// The fold located numerically: the smallest ω at which [`WhirlParams::fold_pair`] is
    /// non-empty, found by bisection on ω to `tolerance` rad/s; `None` for b ≥ ℓ.
    pub fn fold_omega_numerical(&self, tolerance: f64) -> Option<f64> {
        let has_pair = |w: f64| !WhirlParams { omega: w, ..*self }.fold_pair().is_empty();
        let (mut lo, mut hi) = (
            (self.gravity / self.leg_length).sqrt(),
            2.0 * self.fold_omega_formula()?,
        );
        while hi - lo > tolerance {
            let mid = 0.5 * (lo + hi);
            if has_pair(mid) { hi = mid } else { lo = mid }
        }
        Some(0.5 * (lo + hi))
    }

    /// Jacobian of eqs. (31)–(32) in (θ, θ̇, ζ, ζ̇) at a relative equilibrium, by central
    /// differences.
    pub fn linearisation(&self, theta: f64, zeta: f64) -> Matrix4<f64> {
        let f = |s: [f64; 4]| {
            let (a, b) = self.angular_acceleration(s[0], s[1], s[2], s[3]);
            [s[1], a, s[3], b]
        };
        let base = [theta, 0.0, zeta, 0.0];
        let mut jac = Matrix4::zeros();
        for j in 0..4 {
            let h = 1e-6;
            let (mut plus, mut minus) = (base, base);
            plus[j] += h;
            minus[j] -= h;
            let (fp, fm) = (f(plus), f(minus));
            for i in 0..4 {
                jac[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        jac
    }

    /// Largest real part of the linearisation's eigenvalues at a relative equilibrium,
    /// 1/s: ≈ 0 (a centre, linearly stable: the system is Hamiltonian) or > 0 (unstable).
    pub fn growth_rate(&self, theta: f64, zeta: f64) -> f64 {
        self.linearisation(theta, zeta)
            .complex_eigenvalues()
            .iter()
            .map(|e| e.re)
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// Initial state (θ, θ̇, ζ, ζ̇) of a whirl run, rad and rad/s (Figure 4's captions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WhirlInitial {
    /// θ(0), rad.
    pub theta: f64,
    /// θ̇(0), rad/s.
    pub theta_dot: f64,
    /// ζ(0), rad.
    pub zeta: f64,
    /// ζ̇(0), rad/s.
    pub zeta_dot: f64,
}

impl WhirlInitial {
    /// Figure 4a/4b: (0.04, 0.01, 0.01, 0.05).
    pub fn figure_4ab() -> Self {
        Self {
            theta: super::paper::FIGURE_4AB_INITIAL[0],
            theta_dot: super::paper::FIGURE_4AB_INITIAL[1],
            zeta: super::paper::FIGURE_4AB_INITIAL[2],
            zeta_dot: super::paper::FIGURE_4AB_INITIAL[3],
        }
    }
    /// Figure 4c: (0.02, 0.07, −0.05, 0.01).
    pub fn figure_4c() -> Self {
        Self {
            theta: super::paper::FIGURE_4C_INITIAL[0],
            theta_dot: super::paper::FIGURE_4C_INITIAL[1],
            zeta: super::paper::FIGURE_4C_INITIAL[2],
            zeta_dot: super::paper::FIGURE_4C_INITIAL[3],
        }
    }
}

/// Which equations a whirl run integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Formulation {
    /// Eqs. (31)–(32) in (θ, θ̇, ζ, ζ̇); fails if the body passes under the pivot.
    Angles,
    /// Cartesian position relative to the pivot with the leg as a constraint; no singularity.
    Cartesian,
}

/// Pivot position (b cos ωt, b sin ωt), m, on the circle of radius b, m, at ω, rad/s (eq. 30).
pub fn pivot_on_circle(radius: f64, omega: f64, t: f64) -> [f64; 2] {
    let psi = omega * t;
    [radius * psi.cos(), radius * psi.sin()]
}

/// Angles and their rates (θ, θ̇, ζ, ζ̇), rad and rad/s, from the relative position
/// r = C − P and velocity ṙ at time t, the pivot turning at ω, rad/s (eq. 30 inverted).
pub fn angles_from_relative(
    omega: f64,
    t: f64,
    r: Vector3<f64>,
    v: Vector3<f64>,
) -> (f64, f64, f64, f64) {
    let horizontal = r.x.hypot(r.y);
    let theta = horizontal.atan2(-r.z);
    let azimuth = r.y.atan2(r.x);
    let zeta = wrap_angle(azimuth - omega * t);
    // θ̇ and the azimuth rate from the velocity's components along e_θ and e_φ. The sines
    // and cosines of θ and the azimuth are read off r rather than recomputed (per sample
    // this conversion cost more than the integration: docs/benchmarks.md).
    let length = r.norm();
    let (s, c) = if horizontal > 0.0 {
        (r.y / horizontal, r.x / horizontal)
    } else {
        azimuth.sin_cos()
    };
    let (sin_theta, cos_theta) = (horizontal / length, -r.z / length);
    let e_theta = Vector3::new(cos_theta * c, cos_theta * s, sin_theta);
    let theta_dot = v.dot(&e_theta) / length;
    let azimuth_dot = if horizontal > 0.0 {
        (r.x * v.y - r.y * v.x) / (horizontal * horizontal)
    } else {
        0.0
    };
    (theta, theta_dot, zeta, azimuth_dot - omega)
}

/// The sample of the Cartesian formulation's state y = (r, ṙ) at time t: it keeps the
/// state, and [`cartesian_columns`] gives its pivot, position and angles when asked.
pub fn cartesian_sample(params: &WhirlParams, t: f64, y: &State<6>) -> WhirlSample {
    WhirlSample::from_state(
        t,
        WhirlState {
            relative: [y[0], y[1], y[2]],
            relative_velocity: [y[3], y[4], y[5]],
            omega: params.omega,
            pivot_radius: params.pivot_radius,
            columns: cartesian_columns,
        },
    )
}

/// A Cartesian state's columns at time t: the pivot P(t) on its circle, the body at
/// C = P + r (eq. 30), the angles from r and ṙ ([`angles_from_relative`]).
pub fn cartesian_columns(t: f64, state: &WhirlState) -> WhirlColumns {
    let [x, y, z] = state.relative;
    let r = Vector3::new(x, y, z);
    let v = Vector3::from(state.relative_velocity);
    let (theta, theta_dot, zeta, zeta_dot) = angles_from_relative(state.omega, t, r, v);
    let pivot = pivot_on_circle(state.pivot_radius, state.omega, t);
    WhirlColumns {
        position: [pivot[0] + x, pivot[1] + y, z],
        theta,
        theta_dot,
        zeta,
        zeta_dot,
        pivot,
    }
}

/// Wrap an angle to (−π, π], rad.
pub fn wrap_angle(angle: f64) -> f64 {
    let wrapped = (angle + PI).rem_euclid(2.0 * PI) - PI;
    if wrapped <= -PI {
        wrapped + 2.0 * PI
    } else {
        wrapped
    }
}

/// Integrate the whirl from `initial` to `t_end` in the chosen formulation.
pub fn solve(
    params: &WhirlParams,
    initial: &WhirlInitial,
    t_end: f64,
    settings: &OdeSettings,
    formulation: Formulation,
) -> Trajectory<WhirlSample> {
    solve_outcome(params, initial, t_end, settings, formulation).trajectory
}

/// The body crossing the plane of the web, z = 0 (the Cartesian formulation's r_z; the
/// angles' −ℓ cos θ): located exactly, the integration restarted there.
struct WebPlane {
    /// Crossing times, s, and whether the body was going up.
    crossings: Vec<(f64, bool)>,
    /// Index of the state component whose sign is that of z, and its velocity's.
    component: (usize, usize),
    /// The angles formulation measures z as −ℓ cos θ.
    angles: bool,
}

impl<const N: usize> Events<N> for WebPlane {
    fn count(&self) -> usize {
        1
    }
    fn value(&self, _: usize, _: f64, y: &State<N>) -> f64 {
        if self.angles {
            -y[self.component.0].cos()
        } else {
            y[self.component.0]
        }
    }
    fn on_event(&mut self, _: usize, t: f64, y: &State<N>) -> EventAction<N> {
        let rate = if self.angles {
            y[self.component.0].sin() * y[self.component.1]
        } else {
            y[self.component.1]
        };
        self.crossings.push((t, rate > 0.0));
        EventAction::Restart(*y)
    }
}

/// The touches of the web from the located crossings of z = 0, with the highest sampled z
/// of each (at least 0).
fn contacts(crossings: &[(f64, bool)], samples: &[WhirlSample]) -> Vec<Contact> {
    let mut contacts: Vec<Contact> = Vec::new();
    for &(t, up) in crossings {
        if up {
            let at = samples
                .iter()
                .rev()
                .find(|s| s.t <= t)
                .map_or([0.0; 3], |s| s.position());
            contacts.push(Contact {
                start: t,
                position: [at[0], at[1], 0.0],
                end: None,
                max_height: 0.0,
            });
        } else if let Some(last) = contacts.last_mut().filter(|c| c.end.is_none()) {
            last.end = Some(t);
        }
    }
    for c in &mut contacts {
        let end = c.end.unwrap_or(f64::INFINITY);
        c.max_height = samples
            .iter()
            .filter(|s| s.t >= c.start && s.t <= end)
            .map(WhirlSample::z)
            .fold(0.0, f64::max);
    }
    contacts
}

/// [`solve`] as the pipeline's [`Outcome`]: the trajectory, the solver's statistics, and
/// every touch of the web plane z = 0 (Figure 4c's question), its times located exactly.
pub fn solve_outcome(
    params: &WhirlParams,
    initial: &WhirlInitial,
    t_end: f64,
    settings: &OdeSettings,
    formulation: Formulation,
) -> Outcome<WhirlSample> {
    let started = std::time::Instant::now();
    let p = *params;
    let mut plane = WebPlane {
        crossings: Vec::new(),
        component: match formulation {
            Formulation::Angles => (0, 1),
            Formulation::Cartesian => (2, 5),
        },
        angles: formulation == Formulation::Angles,
    };
    let mut stats = SolverStats::default();
    let (samples, end) = match formulation {
        Formulation::Angles => {
            let y0 = State::<4>::new(
                initial.theta,
                initial.theta_dot,
                initial.zeta,
                initial.zeta_dot,
            );
            let run = ode::integrate(
                move |_, y: &State<4>| {
                    let (a, b) = p.angular_acceleration(y[0], y[1], y[2], y[3]);
                    State::<4>::new(y[1], a, y[3], b)
                },
                0.0,
                y0,
                t_end,
                settings,
                &mut plane,
            );
            (stats.steps, stats.rhs_evaluations) = (run.steps, Some(run.rhs_evaluations));
            let samples: Vec<WhirlSample> = run
                .t
                .iter()
                .zip(&run.y)
                .map(|(&t, y)| {
                    WhirlSample::new(
                        t,
                        WhirlColumns {
                            position: p.position(t, y[0], y[2]),
                            theta: y[0],
                            theta_dot: y[1],
                            zeta: wrap_angle(y[2]),
                            zeta_dot: y[3],
                            pivot: p.pivot(t),
                        },
                    )
                })
                .collect();
            (samples, run.end.run_end())
        }
        Formulation::Cartesian => {
            let [x, y, z] = p.position(0.0, initial.theta, initial.zeta);
            let [px, py] = p.pivot(0.0);
            let r = Vector3::new(x - px, y - py, z);
            let v = relative_velocity(params, initial);
            let y0 = State::<6>::new(r.x, r.y, r.z, v.x, v.y, v.z);
            let run = ode::integrate(
                move |t, y: &State<6>| p.cartesian_rhs(t, y),
                0.0,
                y0,
                t_end,
                settings,
                &mut plane,
            );
            (stats.steps, stats.rhs_evaluations) = (run.steps, Some(run.rhs_evaluations));
            // The state as the integrator produced it: the angles and the pivot on demand.
            let samples: Vec<WhirlSample> = run
                .t
                .iter()
                .zip(&run.y)
                .map(|(&t, y)| cartesian_sample(&p, t, y))
                .collect();
            (samples, run.end.run_end())
        }
    };
    let events = contacts(&plane.crossings, &samples)
        .into_iter()
        .map(Event::Contact)
        .collect();
    stats.wall_time = started.elapsed().as_secs_f64();
    Outcome {
        trajectory: Trajectory {
            solver: Solver::Ode,
            sample_dt: settings.sample_dt,
            samples,
            end,
        },
        stats,
        events,
    }
}

/// Velocity of the body relative to the pivot, m/s, from the initial angles and rates:
/// the time derivative of ℓ(sin θ cos φ, sin θ sin φ, −cos θ) with φ = ωt + ζ at t = 0.
pub fn relative_velocity(params: &WhirlParams, initial: &WhirlInitial) -> Vector3<f64> {
    let l = params.leg_length;
    let (theta, azimuth) = (initial.theta, initial.zeta);
    let azimuth_dot = params.omega + initial.zeta_dot;
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = azimuth.sin_cos();
    Vector3::new(
        l * (ct * ca * initial.theta_dot - st * sa * azimuth_dot),
        l * (ct * sa * initial.theta_dot + st * ca * azimuth_dot),
        l * st * initial.theta_dot,
    )
}

/// Root of `f` in [lo, hi] by bisection, if f changes sign there.
fn bracketed_root(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> Option<f64> {
    (f(lo).signum() != f(hi).signum()).then(|| bisect(&f, lo, hi))
}

/// Root of `f` in [lo, hi] by bisection (f(lo) and f(hi) of opposite signs).
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let f_lo = f(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == (f_lo > 0.0) {
            lo = mid
        } else {
            hi = mid
        }
        if hi - lo < 1e-15 {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// All sign changes of `f` on a uniform grid of `n` cells in [lo, hi], refined by bisection.
fn roots(f: impl Fn(f64) -> f64, lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let step = (hi - lo) / n as f64;
    let mut found = Vec::new();
    let mut a = lo;
    let mut fa = f(a);
    for i in 1..=n {
        let b = lo + i as f64 * step;
        let fb = f(b);
        if fa.signum() != fb.signum() {
            found.push(bisect(&f, a, b));
        }
        a = b;
        fa = fb;
    }
    found
}

/// What the Jacobi integral allows a whirl start to reach (docs/paper-notes.md, "Figure 4c
/// cannot reach the web plane: a proof from the Jacobi integral").
///
/// J = K − ½ω²|s_⊥|² − gℓ cos θ ([`WhirlParams::jacobi`]) is conserved, and its kinetic part
/// K = ½ℓ²(θ̇² + ζ̇² sin²θ) is ≥ 0, so the body only visits (θ, ζ) with
/// U(θ, ζ) = −½ω²|s_⊥|² − gℓ cos θ ≤ J₀. With |s_⊥|² = b² + 2bℓ sin θ cos ζ + ℓ² sin²θ,
/// U's least value over ζ at fixed θ is at ζ = 0:
/// u(θ) = −½ω²(b + ℓ sin θ)² − gℓ cos θ. Its derivative ℓ[g sin θ − ω² cos θ (b + ℓ sin θ)]
/// is ℓ times eq. (31)'s residual at ζ = 0, negative below θ₊ and positive above it (the
/// residual over cos θ is convex on (0, π/2) and positive on (π/2, π)), so u falls to θ₊ and
/// rises from there to π.
impl WhirlParams {
    /// Least value of the Jacobi integral anywhere on the web plane z = 0 (θ = π/2), J/kg:
    /// −½ω²(b + ℓ)², at ζ = 0 with θ̇ = ζ̇ = 0. Since u rises through θ = π/2, it is also the
    /// least value over the whole region z ≥ 0. A start with J₀ below it never reaches z = 0.
    pub fn web_plane_jacobi(&self) -> f64 {
        let reach = self.pivot_radius + self.leg_length;
        -0.5 * self.omega * self.omega * reach * reach
    }

    /// Jacobi integral of a start, J/kg ([`WhirlParams::jacobi`] at the initial state).
    pub fn initial_jacobi(&self, initial: &WhirlInitial) -> f64 {
        self.jacobi(
            initial.theta,
            initial.theta_dot,
            initial.zeta,
            initial.zeta_dot,
        )
    }

    /// True unless the Jacobi bound proves that the start never reaches the web plane:
    /// J₀ ≥ −½ω²(b + ℓ)². Necessary for contact, not sufficient (the bound is sharp: starts
    /// just above it near θ = π/2, ζ = 0 do cross, `tests/whirl_paper.rs`).
    pub fn may_reach_web(&self, initial: &WhirlInitial) -> bool {
        self.initial_jacobi(initial) >= self.web_plane_jacobi()
    }

    /// Highest angle θ the body can ever reach with Jacobi integral `jacobi`, rad: the
    /// largest θ with u(θ) ≤ J (π when even θ = π is allowed); `None` when J is below u's
    /// minimum (no state has that J). The height bound is z ≤ −ℓ cos θ_max.
    pub fn highest_reachable_theta(&self, jacobi: f64) -> Option<f64> {
        let (l, b, w, g) = (self.leg_length, self.pivot_radius, self.omega, self.gravity);
        let u = |theta: f64| -0.5 * w * w * (b + l * theta.sin()).powi(2) - g * l * theta.cos();
        let lowest = self.theta_plus().unwrap_or(0.0);
        if jacobi < u(lowest) {
            return None;
        }
        if u(PI) <= jacobi {
            return Some(PI);
        }
        // u is increasing on [θ₊, π]: bisect u(θ) = J there.
        Some(bisect(|theta| u(theta) - jacobi, lowest, PI))
    }

    /// Least pivot speed ω at which the start (θ₀, θ̇₀, ζ₀, ζ̇₀) may reach the web plane,
    /// rad/s, whatever `self.omega` is: J₀ − J_web = K₀ − gℓ cos θ₀ + ½ω²[(b + ℓ)² − |s_⊥₀|²]
    /// grows with ω (K₀ and |s_⊥₀| do not depend on it), so the web is reachable only for
    /// ω² ≥ 2(gℓ cos θ₀ − K₀)/[(b + ℓ)² − |s_⊥₀|²]. 0 when any ω allows it; ∞ when none does.
    /// For a start at rest straight below the pivot this is √(2g/(ℓ + 2b)).
    pub fn least_omega_to_reach_web(&self, initial: &WhirlInitial) -> f64 {
        let (l, b, g) = (self.leg_length, self.pivot_radius, self.gravity);
        let (st, ct) = initial.theta.sin_cos();
        let kinetic = 0.5 * l * l * (initial.theta_dot.powi(2) + (initial.zeta_dot * st).powi(2));
        let lift = g * l * ct - kinetic;
        let s_sq = b * b + 2.0 * b * l * st * initial.zeta.cos() + l * l * st * st;
        let room = (b + l).powi(2) - s_sq;
        if lift <= 0.0 {
            0.0
        } else if room <= 0.0 {
            f64::INFINITY
        } else {
            (2.0 * lift / room).sqrt()
        }
    }
}
