//! Vibrating in the plane of the web (§2.3, §3.3): the body on N radial strands that pull
//! only when stretched (eq. 15).

use crate::model::continuum::ContinuumWeb;
use crate::ode::{self, EventAction, Events, OdeSettings, State};
use crate::outcome::{Event, Outcome, SolverStats};
use crate::trajectory::{Solver, Trajectory, VibrateSample};
use std::f64::consts::{PI, TAU};

/// A web of straight strands from fixed frame points to the body (eq. 15).
#[derive(Debug, Clone, PartialEq)]
pub struct StrandWeb {
    /// Spider mass m, kg (eq. 36: 0.2 × 10⁻³).
    pub mass: f64,
    /// Natural length ℓ₀ of each strand, m (eq. 36: 0.17).
    pub natural_length: f64,
    /// Frame points Z_j where the strands are fixed, m.
    pub anchors: Vec<[f64; 2]>,
    /// Stiffness k_j of each strand, N/m (eq. 36: 18π × 10⁻²); one per anchor.
    pub stiffness: Vec<f64>,
}

impl StrandWeb {
    /// Upper bound on the web's small-oscillation angular frequencies, rad/s:
    /// √(Σk/m) ([`super::strand_frequency_bound`]).
    pub fn fastest_frequency(&self) -> f64 {
        super::strand_frequency_bound(self.mass, &self.stiffness)
    }

    /// Eq. (35): three strands at (ℓ₀ + a)(±√3/2, −½) and (ℓ₀ + a)(0, 1) — the regular
    /// 3-gon of [`StrandWeb::regular`] — with eq. (36)'s parameters.
    pub fn paper() -> Self {
        use super::paper;
        Self::regular(
            paper::THREE_STRINGS,
            paper::VIBRATE_MASS,
            paper::VIBRATE_STIFFNESS,
            paper::VIBRATE_NATURAL_LENGTH,
            paper::PRESTRETCH,
        )
    }

    /// A regular N-gon of frame points at radius ℓ₀ + a (§2.3), turned so that one strand
    /// points straight up, as in eq. (35): Z_j at angle π/2 + 2πj/N, j = 1…N.
    pub fn regular(n: usize, mass: f64, stiffness: f64, natural_length: f64, stretch: f64) -> Self {
        let p = natural_length + stretch;
        let anchors = (1..=n)
            .map(|j| {
                let angle = PI / 2.0 + TAU * j as f64 / n as f64;
                [p * angle.cos(), p * angle.sin()]
            })
            .collect();
        Self {
            mass,
            natural_length,
            anchors,
            stiffness: vec![stiffness; n],
        }
    }

    /// Number of strands.
    pub fn strand_count(&self) -> usize {
        self.anchors.len()
    }

    /// Length |Z_j − X| of strand j with the body at (x, y), m.
    pub fn strand_length(&self, j: usize, x: f64, y: f64) -> f64 {
        let [zx, zy] = self.anchors[j];
        length(zx - x, zy - y)
    }

    /// Tension k_j {|Z_j − X| − ℓ₀}₊ of strand j, N (eq. 2); exactly zero when slack.
    pub fn tension(&self, j: usize, x: f64, y: f64) -> f64 {
        super::strand_tension(
            self.stiffness[j],
            self.natural_length,
            self.strand_length(j, x, y),
        )
    }

    /// Eq. (15): the web's force on the body at (x, y), N.
    pub fn force(&self, x: f64, y: f64) -> [f64; 2] {
        let mut f = [0.0, 0.0];
        for (j, &[zx, zy]) in self.anchors.iter().enumerate() {
            let length = length(zx - x, zy - y);
            let tension = super::strand_tension(self.stiffness[j], self.natural_length, length);
            if tension > 0.0 {
                f[0] += tension * (zx - x) / length;
                f[1] += tension * (zy - y) / length;
            }
        }
        f
    }

    /// Strands under tension with the body at (x, y).
    pub fn taut_count(&self, x: f64, y: f64) -> usize {
        (0..self.strand_count())
            .filter(|&j| self.strand_length(j, x, y) > self.natural_length)
            .count()
    }

    /// Elastic energy Σ ½k_j{ℓ_j − ℓ₀}₊², J.
    pub fn potential(&self, x: f64, y: f64) -> f64 {
        (0..self.strand_count())
            .map(|j| {
                super::strand_energy(
                    self.stiffness[j],
                    self.natural_length,
                    self.strand_length(j, x, y),
                )
            })
            .sum()
    }

    /// Energy ½m|Ẋ|² + Σ ½k{ℓ − ℓ₀}₊², J: the first integral of eq. (15).
    pub fn energy(&self, x: f64, y: f64, vx: f64, vy: f64) -> f64 {
        0.5 * self.mass * (vx * vx + vy * vy) + self.potential(x, y)
    }

    /// The stiffness matrix of the web at the centre, N/m, as (K_xx, K_xy, K_yy): strand j
    /// contributes k_j r̂r̂ᵀ + (T_j/L_j)(I − r̂r̂ᵀ) — its spring along the strand and its
    /// tension across it (the linearisation behind eq. 16; a slack strand contributes
    /// nothing).
    pub fn centre_stiffness(&self) -> [f64; 3] {
        let (mut kxx, mut kxy, mut kyy) = (0.0, 0.0, 0.0);
        for (j, &[zx, zy]) in self.anchors.iter().enumerate() {
            let length = zx.hypot(zy);
            if length <= self.natural_length {
                continue;
            }
            let (ux, uy) = (zx / length, zy / length);
            let k = self.stiffness[j];
            let tension_over_length = k * (length - self.natural_length) / length;
            kxx += k * ux * ux + tension_over_length * (1.0 - ux * ux);
            kxy += (k - tension_over_length) * ux * uy;
            kyy += k * uy * uy + tension_over_length * (1.0 - uy * uy);
        }
        [kxx, kxy, kyy]
    }

    /// Linear frequencies along x and along y (the vertical) about the centre, Hz:
    /// √(K_xx/m)/2π and √(K_yy/m)/2π of [`StrandWeb::centre_stiffness`] — the normal
    /// modes' frequencies when the web is symmetric about its axes (for a regular N-gon,
    /// N ≥ 3, both are eq. 16's).
    pub fn axis_frequencies(&self) -> [f64; 2] {
        let [kxx, _, kyy] = self.centre_stiffness();
        [
            (kxx / self.mass).max(0.0).sqrt() / TAU,
            (kyy / self.mass).max(0.0).sqrt() / TAU,
        ]
    }

    /// Eq. (16): small-oscillation frequency about the centre of a regular N-gon (N ≥ 3,
    /// equal stiffness k, pre-stretch a), Hz: (1/2π) √((Nk/2m)(1 + a/(ℓ₀ + a))).
    pub fn regular_frequency(
        n: usize,
        mass: f64,
        stiffness: f64,
        natural_length: f64,
        stretch: f64,
    ) -> f64 {
        let omega_sq =
            n as f64 * stiffness / (2.0 * mass) * (1.0 + stretch / (natural_length + stretch));
        omega_sq.sqrt() / TAU
    }
}

/// |(dx, dy)|, m: √(dx² + dy²), not `hypot`. The force sums this over every strand at
/// every stage of the solver, and libm's overflow-safe `hypot` made it 3× dearer
/// (11 ns against 3.8 ns a strand, measured at 1000 strands); the two differ by an ulp. It
/// overflows only beyond 10¹⁵⁴ m, where the run is failed as non-finite either way.
pub(crate) fn length(dx: f64, dy: f64) -> f64 {
    (dx * dx + dy * dy).sqrt()
}

/// The web a vibrate run uses: finitely many strands or the continuum of the appendix.
#[derive(Debug, Clone, PartialEq)]
pub enum Web {
    /// Eq. (15) with explicit strands.
    Strands(StrandWeb),
    /// Eq. (23): infinitely many strands on a hoop.
    Continuum(ContinuumWeb),
}

impl Web {
    /// Mass of the spider, kg.
    pub fn mass(&self) -> f64 {
        match self {
            Web::Strands(w) => w.mass,
            Web::Continuum(w) => w.mass,
        }
    }

    /// The web's force on the body at (x, y), N.
    pub fn force(&self, x: f64, y: f64) -> [f64; 2] {
        match self {
            Web::Strands(w) => w.force(x, y),
            Web::Continuum(w) => w.force_vector(x, y),
        }
    }

    /// The `taut` column: taut strands, or the taut fraction of the hoop.
    pub fn taut(&self, x: f64, y: f64) -> f64 {
        match self {
            Web::Strands(w) => w.taut_count(x, y) as f64,
            Web::Continuum(w) => w.taut_fraction(x.hypot(y)),
        }
    }

    /// Total energy, J (a first integral of the motion).
    pub fn energy(&self, x: f64, y: f64, vx: f64, vy: f64) -> f64 {
        match self {
            Web::Strands(w) => w.energy(x, y, vx, vy),
            Web::Continuum(w) => 0.5 * w.mass * (vx * vx + vy * vy) + w.potential(x.hypot(y)),
        }
    }
}

/// Initial state (x, ẋ, y, ẏ) of a vibrate run, in the order of Figure 5's captions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VibrateInitial {
    /// x(0), m.
    pub x: f64,
    /// ẋ(0), m/s.
    pub vx: f64,
    /// y(0), m.
    pub y: f64,
    /// ẏ(0), m/s.
    pub vy: f64,
}

impl VibrateInitial {
    /// Figure 5a: (0.02, 0, 0.05, 0), a box orbit.
    pub fn figure_5a() -> Self {
        Self {
            x: super::paper::FIGURE_5A_INITIAL[0],
            vx: super::paper::FIGURE_5A_INITIAL[1],
            y: super::paper::FIGURE_5A_INITIAL[2],
            vy: super::paper::FIGURE_5A_INITIAL[3],
        }
    }
    /// Figure 5b: (0, 0.03, −0.02, 0), a loop orbit.
    pub fn figure_5b() -> Self {
        Self {
            x: super::paper::FIGURE_5B_INITIAL[0],
            vx: super::paper::FIGURE_5B_INITIAL[1],
            y: super::paper::FIGURE_5B_INITIAL[2],
            vy: super::paper::FIGURE_5B_INITIAL[3],
        }
    }
}

/// The kinks of eq. (15): strand j going slack or taut (|Z_j − X| = ℓ₀), or the continuum
/// web's slack arc appearing (r = a). The solver restarts there so its order holds.
struct SlackEvents<'a>(&'a Web);

impl Events<4> for SlackEvents<'_> {
    fn count(&self) -> usize {
        match self.0 {
            Web::Strands(w) => w.strand_count(),
            Web::Continuum(_) => 1,
        }
    }
    fn value(&self, index: usize, _: f64, y: &State<4>) -> f64 {
        match self.0 {
            Web::Strands(w) => w.strand_length(index, y[0], y[1]) - w.natural_length,
            Web::Continuum(w) => y[0].hypot(y[1]) - w.stretch,
        }
    }
    fn on_event(&mut self, _: usize, _: f64, y: &State<4>) -> EventAction<4> {
        EventAction::Restart(*y)
    }
}

/// Integrate the body's motion in `web` from `initial` to `t_end`. State (x, y, ẋ, ẏ).
pub fn solve(
    web: &Web,
    initial: &VibrateInitial,
    t_end: f64,
    settings: &OdeSettings,
) -> Trajectory<VibrateSample> {
    solve_outcome(web, initial, t_end, settings).trajectory
}

/// [`solve`] as the pipeline's [`Outcome`]: the trajectory, the solver's statistics, and
/// every strand going slack or taut (for the continuum web, the slack arc appearing or
/// vanishing: strand 0).
pub fn solve_outcome(
    web: &Web,
    initial: &VibrateInitial,
    t_end: f64,
    settings: &OdeSettings,
) -> Outcome<VibrateSample> {
    let started = std::time::Instant::now();
    let mass = web.mass();
    let y0 = State::<4>::new(initial.x, initial.y, initial.vx, initial.vy);
    let run = ode::integrate(
        |_, s: &State<4>| {
            let [fx, fy] = web.force(s[0], s[1]);
            State::<4>::new(s[2], s[3], fx / mass, fy / mass)
        },
        0.0,
        y0,
        t_end,
        settings,
        &mut SlackEvents(web),
    );
    let samples = run
        .t
        .iter()
        .zip(&run.y)
        .map(|(&t, s)| VibrateSample {
            t,
            x: s[0],
            y: s[1],
            vx: s[2],
            vy: s[3],
            taut: web.taut(s[0], s[1]),
        })
        .collect();
    let end = run.end.run_end();
    Outcome {
        trajectory: Trajectory {
            solver: Solver::Ode,
            sample_dt: settings.sample_dt,
            samples,
            end,
        },
        stats: SolverStats::ode(run.steps, run.rhs_evaluations, started),
        events: run
            .events
            .iter()
            .map(|e| Event::Strand {
                t: e.t,
                strand: e.index,
                position: [e.y[0], e.y[1], 0.0],
            })
            .collect(),
    }
}
