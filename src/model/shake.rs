//! Shaking (§2.2, §3.1): the body on two web strands, pumped like a swing.
//!
//! Coordinates: x is the body's displacement transverse to the web; the strands are fixed
//! at (0, ±z₀) and reach the body through legs of length h at angle φ to the vertical
//! (eqs. 3–5). Within a swing φ is constant; the spider switches it at the turning points
//! (ẋ = 0), where x is continuous (eq. 14).

use crate::ode::{self, EventAction, Events, OdeEnd, OdeSettings, State};
use crate::outcome::{Event, Outcome, SolverStats};
use crate::trajectory::{RunEnd, ShakeSample, Solver, Trajectory};

/// The spider's rule for choosing its leg angle from the direction of the swing (§3.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Strategy {
    /// φ₋ while ẋ < 0, φ₊ while ẋ > 0 (spider on the right of the web): the amplitude grows
    /// by 2h(sin φ₊ − sin φ₋) each cycle (eq. 29).
    Pump,
    /// The opposite: φ₊ while ẋ < 0, φ₋ while ẋ > 0. The amplitude falls by the same amount
    /// each cycle until the motion halts at a Filippov pseudo-equilibrium.
    Damp,
}

impl Strategy {
    /// Name used in scene files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Strategy::Pump => "pump",
            Strategy::Damp => "damp",
        }
    }
}

/// Parameters of the shaking model (eqs. 3, 25–27).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShakeParams {
    /// Spider mass m, kg (eq. 25: 0.2 × 10⁻³).
    pub mass: f64,
    /// Strand stiffness k, N/m (eq. 27: 18π × 10⁻²).
    pub stiffness: f64,
    /// Natural length ℓ₀ of each strand, m (eq. 26: z₀/2).
    pub natural_length: f64,
    /// Height z₀ of the strand anchors above and below the body, m (eq. 25: 0.2).
    pub anchor_height: f64,
    /// Leg length h, m (eq. 25: 0.025).
    pub leg_length: f64,
    /// Leg angle φ₊ to the vertical, rad (Figure 2: 30°).
    pub phi_plus: f64,
    /// Leg angle φ₋ to the vertical, rad (Figure 2: 0).
    pub phi_minus: f64,
    /// Which posture goes with which direction of swing.
    pub strategy: Strategy,
    /// Viscous damping c of the web's motion, N·s/m: adds −c ẋ to eq. (9). The paper has
    /// none (0); §3.1 expects dissipation to limit the amplitude, which this measures.
    pub damping: f64,
}

impl ShakeParams {
    /// The viscous damping's decay rate c/m, 1/s (eq. (9) with −c ẋ): an explicit ODE
    /// solver's steps are bounded by it as by a frequency (stability along the negative
    /// real axis), so a large c makes a run as long as a fast frequency would.
    pub fn damping_rate(&self) -> f64 {
        self.damping / self.mass
    }

    /// The paper's parameters (eqs. 25–27) with Figure 2's postures and the pumping strategy.
    pub fn paper() -> Self {
        use super::paper;
        Self {
            mass: paper::SPIDER_MASS,
            stiffness: paper::SHAKE_STIFFNESS,
            natural_length: paper::SHAKE_NATURAL_LENGTH,
            anchor_height: paper::ANCHOR_HEIGHT,
            leg_length: paper::SHAKE_LEG_LENGTH,
            phi_plus: paper::PHI_PLUS_DEG.to_radians(),
            phi_minus: paper::PHI_MINUS,
            strategy: Strategy::Pump,
            damping: 0.0,
        }
    }

    /// Eq. (5): length ℓ of each strand, m, with the body at x and the legs at angle φ.
    pub fn strand_length(&self, x: f64, phi: f64) -> f64 {
        let (h, z0) = (self.leg_length, self.anchor_height);
        (x - h * phi.sin()).hypot(z0 - h * phi.cos())
    }

    /// Eq. (2) with eq. (5): tension k{ℓ − ℓ₀}₊ of each of the two strands, N.
    pub fn tension(&self, x: f64, phi: f64) -> f64 {
        super::strand_tension(
            self.stiffness,
            self.natural_length,
            self.strand_length(x, phi),
        )
    }

    /// Eq. (9): the web's force m ẍ on the body, N. Both strands pull; the model assumes
    /// they are always taut (checked by the scene loader: z₀ − h cos φ > ℓ₀).
    pub fn force(&self, x: f64, phi: f64) -> f64 {
        let length = self.strand_length(x, phi);
        -2.0 * self.stiffness * (x - self.leg_length * phi.sin()) * (length - self.natural_length)
            / length
    }

    /// Eq. (10): energy ½mẋ² + k(ℓ − ℓ₀)², J, a first integral within each swing.
    pub fn energy(&self, x: f64, vx: f64, phi: f64) -> f64 {
        let stretch = self.strand_length(x, phi) - self.natural_length;
        0.5 * self.mass * vx * vx + self.stiffness * stretch * stretch
    }

    /// Centre of the swing with posture φ, m: the equilibrium x = h sin φ (§3.1).
    pub fn swing_centre(&self, phi: f64) -> f64 {
        self.leg_length * phi.sin()
    }

    /// Amplitude at which pumping balances a small damping c, m: each cycle adds
    /// 2h(sin φ₊ − sin φ₋) (eq. 29) and removes 2πζA with damping ratio ζ = c/(2mω), so
    /// A* = 2h(sin φ₊ − sin φ₋)/(2πζ), with ω the small-amplitude angular frequency at φ₋.
    /// A linear estimate: the web stiffens with amplitude (docs/paper-notes.md).
    pub fn balanced_amplitude(&self) -> f64 {
        self.amplitude_change_per_cycle() / (std::f64::consts::TAU * self.damping_ratio())
    }

    /// Damping ratio ζ = c/(2mω) of the web, with ω the small-amplitude angular frequency
    /// at φ₋ (dimensionless; 1 is critical damping).
    pub fn damping_ratio(&self) -> f64 {
        let omega = std::f64::consts::TAU * self.small_amplitude_frequency(self.phi_minus);
        self.damping / (2.0 * self.mass * omega)
    }

    /// The faster of the two postures' small-amplitude angular frequencies, rad/s (what the
    /// engine's step and the ODE's run length are checked against, docs/reliability.md).
    pub fn fastest_frequency(&self) -> f64 {
        std::f64::consts::TAU
            * self
                .small_amplitude_frequency(self.phi_plus)
                .max(self.small_amplitude_frequency(self.phi_minus))
    }

    /// Small-amplitude frequency about x = h sin φ, Hz, from linearising eq. (9) exactly:
    /// f = (1/2π) √(2k(1 − ℓ₀/(z₀ − h cos φ))/m). Eq. (24) is its limit h → 0
    /// (docs/paper-notes.md).
    pub fn small_amplitude_frequency(&self, phi: f64) -> f64 {
        let rest_length = self.anchor_height - self.leg_length * phi.cos();
        let omega_sq = 2.0 * self.stiffness * (1.0 - self.natural_length / rest_length) / self.mass;
        omega_sq.sqrt() / std::f64::consts::TAU
    }

    /// Eq. (24) as printed, Hz: (1/2π) √(2k(z₀ − ℓ₀)/(m z₀)), valid for h ≪ z₀.
    pub fn paper_frequency(&self) -> f64 {
        let z0 = self.anchor_height;
        (2.0 * self.stiffness * (z0 - self.natural_length) / (self.mass * z0)).sqrt()
            / std::f64::consts::TAU
    }

    /// Eq. (29), generalised to φ₋ ≠ 0: the amplitude added (pump) or removed (damp) per
    /// complete oscillation, m: 2h(sin φ₊ − sin φ₋). Exact, not only for small swings,
    /// because each swing is symmetric about its centre.
    pub fn amplitude_change_per_cycle(&self) -> f64 {
        2.0 * (self.swing_centre(self.phi_plus) - self.swing_centre(self.phi_minus))
    }

    /// Leg angle the strategy uses while the body moves in `direction` (+1 or −1).
    pub fn posture(&self, direction: f64) -> f64 {
        match (self.strategy, direction > 0.0) {
            (Strategy::Pump, true) | (Strategy::Damp, false) => self.phi_plus,
            (Strategy::Pump, false) | (Strategy::Damp, true) => self.phi_minus,
        }
    }

    /// What the strategy does at rest at x (ẋ = 0): the direction it starts to move in
    /// (+1/−1), or `None` when both postures push the body back onto ẋ = 0 — a Filippov
    /// pseudo-equilibrium, where the motion stops. `previous` breaks the tie where both
    /// directions are possible (the body turns back the way it came).
    pub fn departure(&self, x: f64, previous: f64) -> Option<f64> {
        let up = self.force(x, self.posture(1.0)) > 0.0;
        let down = self.force(x, self.posture(-1.0)) < 0.0;
        match (up, down) {
            (true, false) => Some(1.0),
            (false, true) => Some(-1.0),
            (true, true) => Some(-previous),
            (false, false) => None,
        }
    }
}

impl ShakeParams {
    /// The posture that holds the body at rest at x, rad: the one whose swing centre is x,
    /// h sin φ = x (§3.1) — where the spider stays at the Filippov pseudo-equilibrium.
    pub fn rest_posture(&self, x: f64) -> f64 {
        (x / self.leg_length).clamp(-1.0, 1.0).asin()
    }

    /// Direction (+1/−1) of the first swing from `initial`: the sign of its velocity, or, at
    /// rest, where the strategy sends the body, the initial posture breaking a tie (the paper
    /// starts Figure 2 at φ = 0, swinging towards −x); `None` if it starts at a
    /// pseudo-equilibrium.
    pub fn first_direction(&self, initial: &ShakeInitial) -> Option<f64> {
        if initial.vx != 0.0 {
            return Some(initial.vx.signum());
        }
        // `departure` takes the direction of the swing that just ended and turns back.
        let previous = if initial.phi == self.posture(1.0) && initial.phi != self.posture(-1.0) {
            -1.0
        } else {
            1.0
        };
        self.departure(initial.x, previous)
    }
}

/// Initial state of a shake run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShakeInitial {
    /// Initial displacement x₀, m (Figure 2: 1 mm).
    pub x: f64,
    /// Initial velocity, m/s (Figure 2: 0).
    pub vx: f64,
    /// Leg angle at t = 0, rad (Figure 2: φ = 0). Decides the first swing when the body
    /// starts at rest where either direction is possible.
    pub phi: f64,
}

/// A switch of the leg angle at a turning point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Switch {
    /// Time of the turning point, s.
    pub t: f64,
    /// Position of the turning point, m.
    pub x: f64,
    /// Leg angle before the switch, rad.
    pub phi_before: f64,
    /// Leg angle after the switch, rad.
    pub phi_after: f64,
}

/// An ODE run of the shaking model.
#[derive(Debug, Clone)]
pub struct ShakeRun {
    /// Samples at `sample_dt`.
    pub trajectory: Trajectory<ShakeSample>,
    /// Every turning point with its switch, located exactly by the solver.
    pub switches: Vec<Switch>,
}

/// The turning-point event ẋ = 0 and the strategy's switch there.
struct TurningPoints<'a> {
    params: &'a ShakeParams,
    /// Direction of the current swing (+1/−1).
    direction: f64,
    switches: Vec<Switch>,
}

impl Events<3> for TurningPoints<'_> {
    fn count(&self) -> usize {
        1
    }
    fn value(&self, _: usize, _: f64, y: &State<3>) -> f64 {
        y[1]
    }
    fn on_event(&mut self, _: usize, t: f64, y: &State<3>) -> EventAction<3> {
        match self.params.departure(y[0], self.direction) {
            None => EventAction::Stop,
            Some(direction) => {
                self.direction = direction;
                let phi_after = self.params.posture(direction);
                self.switches.push(Switch {
                    t,
                    x: y[0],
                    phi_before: y[2],
                    phi_after,
                });
                // At the turning point ẋ = 0 exactly; the dense output gives ~1e-16.
                EventAction::Restart(State::<3>::new(y[0], 0.0, phi_after))
            }
        }
    }
}

/// Integrate eq. (9) with the strategy's switching from `initial` to `t_end`.
///
/// The state is (x, ẋ, φ) with φ̇ = 0 between events; at each root of ẋ the strategy picks
/// the new φ. When the damping strategy reaches its pseudo-equilibrium the run records the
/// halt and the body stays at rest there (the Filippov solution) until `t_end`.
pub fn solve(
    params: &ShakeParams,
    initial: &ShakeInitial,
    t_end: f64,
    settings: &OdeSettings,
) -> ShakeRun {
    let outcome = solve_outcome(params, initial, t_end, settings);
    let switches = outcome
        .switches()
        .iter()
        .map(|s| Switch {
            t: s.t,
            x: s.position[0],
            phi_before: s.phi_before,
            phi_after: s.phi_after,
        })
        .collect();
    ShakeRun {
        trajectory: outcome.trajectory,
        switches,
    }
}

/// [`solve`] as the pipeline's [`Outcome`]: the trajectory, the solver's statistics, and
/// the events — every switch, and the halt of the damping strategy.
pub fn solve_outcome(
    params: &ShakeParams,
    initial: &ShakeInitial,
    t_end: f64,
    settings: &OdeSettings,
) -> Outcome<ShakeSample> {
    let started = std::time::Instant::now();
    let first = params.first_direction(initial);
    let halted_at_start = first.is_none();
    let direction = first.unwrap_or(1.0);
    let phi0 = match first {
        Some(d) => params.posture(d),
        None => params.rest_posture(initial.x),
    };
    let y0 = State::<3>::new(initial.x, initial.vx, phi0);
    let mut events = TurningPoints {
        params,
        direction,
        switches: Vec::new(),
    };
    let run = if halted_at_start {
        ode::OdeRun {
            t: vec![0.0],
            y: vec![y0],
            events: Vec::new(),
            end: OdeEnd::Stopped { t: 0.0, y: y0 },
            steps: 0,
            rhs_evaluations: 0,
        }
    } else {
        let p = *params;
        ode::integrate(
            move |_, y: &State<3>| {
                State::<3>::new(y[1], (p.force(y[0], y[2]) - p.damping * y[1]) / p.mass, 0.0)
            },
            0.0,
            y0,
            t_end,
            settings,
            &mut events,
        )
    };
    let mut samples: Vec<ShakeSample> = run
        .t
        .iter()
        .zip(&run.y)
        .map(|(&t, y)| ShakeSample {
            t,
            x: y[0],
            vx: y[1],
            phi: y[2],
        })
        .collect();
    let end = match run.end {
        OdeEnd::Completed => RunEnd::Completed,
        OdeEnd::Stopped { t, y } => {
            // The Filippov solution rests at x with the posture that balances the web there.
            let x = y[0];
            let phi = params.rest_posture(x);
            let mut k = samples.len();
            loop {
                let ts = k as f64 * settings.sample_dt;
                if ts > t_end * (1.0 + 1e-12) {
                    break;
                }
                if ts >= t {
                    samples.push(ShakeSample {
                        t: ts,
                        x,
                        vx: 0.0,
                        phi,
                    });
                }
                k += 1;
            }
            RunEnd::Halted { t, position: x }
        }
        other => other.run_end(),
    };
    let mut outcome_events: Vec<Event> = events
        .switches
        .iter()
        .map(|s| {
            Event::Switch(crate::outcome::Switch {
                t: s.t,
                position: [s.x, 0.0, 0.0],
                phi_before: s.phi_before,
                phi_after: s.phi_after,
            })
        })
        .collect();
    if let RunEnd::Halted { t, position } = end {
        outcome_events.push(Event::Halt {
            t,
            position: [position, 0.0, 0.0],
        });
    }
    Outcome {
        trajectory: Trajectory {
            solver: Solver::Ode,
            sample_dt: settings.sample_dt,
            samples,
            end,
        },
        stats: SolverStats::ode(run.steps, run.rhs_evaluations, started),
        events: outcome_events,
    }
}

/// Largest relative change of the energy (10) within any one swing (a stretch of samples
/// with the same leg angle): zero for the exact undamped solution, so a measure of solver
/// error (with `damping` > 0 it is the energy dissipated instead).
pub fn energy_drift_within_swings(
    params: &ShakeParams,
    trajectory: &Trajectory<ShakeSample>,
) -> f64 {
    crate::analysis::drift_within_stretches(
        &trajectory.samples,
        |s| s.phi,
        |s| params.energy(s.x, s.vx, s.phi),
    )
}

impl ShakeParams {
    /// Duration of one swing, s, with posture φ from rest at `from` to rest at the mirror
    /// point 2h sin φ − `from`: the quadrature T = ∫ dx / ẋ of the energy integral (10).
    /// With x = c + A sin u the integrand is smooth; composite 8-point Gauss–Legendre.
    pub fn swing_duration(&self, phi: f64, from: f64) -> f64 {
        let centre = self.swing_centre(phi);
        let amplitude = (from - centre).abs();
        let energy = self.energy(from, 0.0, phi);
        let integrand = |u: f64| {
            let x = centre + amplitude * u.sin();
            let kinetic = (energy - self.energy(x, 0.0, phi)).max(0.0);
            let speed = (2.0 * kinetic / self.mass).sqrt();
            amplitude * u.cos() / speed
        };
        gauss_legendre(
            &integrand,
            -std::f64::consts::FRAC_PI_2,
            std::f64::consts::FRAC_PI_2,
            256,
        )
    }
}

/// Composite 8-point Gauss–Legendre quadrature of `f` over [a, b] with `panels` panels.
/// The nodes avoid the interval's ends, where a swing's integrand is 0/0.
pub fn gauss_legendre(f: &dyn Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    const NODES: [(f64, f64); 4] = [
        (0.183_434_642_495_649_8, 0.362_683_783_378_362),
        (0.525_532_409_916_329, 0.313_706_645_877_887_3),
        (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
        (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
    ];
    let width = (b - a) / panels as f64;
    (0..panels)
        .map(|i| {
            let mid = a + (i as f64 + 0.5) * width;
            let half = 0.5 * width;
            NODES
                .iter()
                .map(|(x, w)| w * (f(mid - half * x) + f(mid + half * x)))
                .sum::<f64>()
                * half
        })
        .sum()
}

impl ShakeParams {
    /// Eqs. (11)–(14): the change [x] of the body's position while the spider turns its legs
    /// from `from` to `to` (rad) at a constant rate over `duration` Δt (s), starting at x₀
    /// with velocity v₀ — m ẍ = F(x, φ(t)) integrated over the actuation, m. The paper's
    /// argument gives [x] = O(Δt) → 0; from a turning point (v₀ = 0) it is O(Δt²).
    pub fn posture_change_shift(
        &self,
        x0: f64,
        v0: f64,
        from: f64,
        to: f64,
        duration: f64,
        settings: &OdeSettings,
    ) -> f64 {
        let p = *self;
        let run = ode::integrate(
            move |t, y: &State<2>| {
                let phi = from + (to - from) * (t / duration).clamp(0.0, 1.0);
                State::<2>::new(y[1], p.force(y[0], phi) / p.mass)
            },
            0.0,
            State::<2>::new(x0, v0),
            duration,
            &OdeSettings {
                sample_dt: duration,
                ..*settings
            },
            &mut ode::NoEvents,
        );
        run.y.last().map_or(f64::NAN, |y| y[0] - x0)
    }
}
