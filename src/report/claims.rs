//! The claims table: every quantitative statement the paper makes about its models — the
//! numbered equations and the numbers, ranges, first integrals and approximations of its
//! prose — with where it is, the paper's value, webdyn's ODE value (and the engine's, where
//! the engine runs that scene), the relative difference and a verdict. Every value is
//! computed by the model when the report runs; the paper's numbers come from
//! [`crate::model::paper`].

use crate::analysis;
use crate::model::continuum::{ContinuumWeb, ForceEvaluation, IntegralForm};
use crate::model::paper;
use crate::model::shake::{self, ShakeInitial, ShakeParams, Strategy};
use crate::model::vibrate::{self, StrandWeb, VibrateInitial, Web};
use crate::model::whirl::{self, Formulation, WhirlInitial, WhirlParams};
use crate::ode::OdeSettings;
use crate::report::Runs;
use crate::report::sweeps::{OrbitCell, WhirlContact};
use crate::trajectory::{RunEnd, ShakeSample, Trajectory, VibrateSample, WhirlSample};
use std::f64::consts::{PI, TAU};

/// Agreement of a claim with the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The model reproduces the claim (within the stated rounding or tolerance).
    Agrees,
    /// The model contradicts the claim; docs/paper-notes.md derives the correct statement.
    Disagrees,
    /// True but weaker than what holds (a remainder of higher order than stated);
    /// docs/paper-notes.md gives the sharp statement.
    NotSharp,
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// Section, equation or figure.
    pub location: &'static str,
    /// The statement, briefly.
    pub statement: &'static str,
    /// The paper's value, as printed.
    pub paper: String,
    /// Numerical paper value, when it has one (for the relative difference).
    pub paper_value: Option<f64>,
    /// webdyn's ODE value.
    pub ode: String,
    /// Numerical ODE value, when it has one.
    pub ode_value: Option<f64>,
    /// The engine's value, when the engine runs the case.
    pub engine: Option<String>,
    /// Verdict.
    pub verdict: Verdict,
    /// Heading of docs/paper-notes.md that derives it (for the link).
    pub note: &'static str,
}

impl Claim {
    /// |ode − paper| / |paper|, when both are numbers.
    pub fn relative_difference(&self) -> Option<f64> {
        match (self.paper_value, self.ode_value) {
            (Some(p), Some(o)) if p != 0.0 => Some((o - p).abs() / p.abs()),
            _ => None,
        }
    }
}

fn tight() -> OdeSettings {
    OdeSettings {
        rtol: 1e-12,
        atol: 1e-14,
        ..OdeSettings::default()
    }
}

#[allow(clippy::too_many_arguments)]
fn claim(
    location: &'static str,
    statement: &'static str,
    paper: String,
    paper_value: Option<f64>,
    ode: String,
    ode_value: Option<f64>,
    verdict: Verdict,
    note: &'static str,
) -> Claim {
    Claim {
        location,
        statement,
        paper,
        paper_value,
        ode,
        ode_value,
        engine: None,
        verdict,
        note,
    }
}

fn agrees(ok: bool) -> Verdict {
    if ok {
        Verdict::Agrees
    } else {
        Verdict::Disagrees
    }
}

/// Headings of docs/paper-notes.md the claims link to.
const N_LEGS: &str = "Eq. (24) neglects the legs; the exact small-amplitude frequency";
const N_29: &str = "Eq. (29) is exact, and holds for φ₋ ≠ 0";
const N_HALT: &str = "The damping strategy's halt";
const N_HOLD: &str = "Statements that hold as printed";
const N_NATURAL: &str = "The natural frequency is below 8 Hz";
const N_GRAVITY: &str = "The Lagrangian's gravity term has the wrong sign as printed";
const N_SECOND: &str = "The second formulation";
const N_PENDULUM: &str = "The spherical pendulum's first integral is its angular momentum";
const N_WHIRL_HZ: &str = "The whirl's frequency range, and how it compares with the shake's";
const N_EQUILIBRIA: &str = "Relative equilibria and eq. (33)";
const N_4C: &str = "Figure 4c cannot reach the web plane: a proof from the Jacobi integral";
const N_16: &str = "Eq. (16) is right, for N ≥ 3";
const N_ORBITS: &str = "Box and loop orbits";
const N_LEG_SPAN: &str = "Figure 5a starts outside the leg-span";
const N_39: &str = "Eq. (39): two sign slips, and eq. (41)'s last term";
const N_44: &str = "Eq. (44) lacks a factor π";
const N_REMAINDER: &str = "The remainder in eq. (37) is of order r³";
const N_38: &str = "Eq. (38)'s frequency: V'' = 4A, so f = √A/π";
const N_DISCUSSION: &str = "The Discussion's box-versus-loop statement: two readings";

fn whirl_start(s: [f64; 4]) -> WhirlInitial {
    WhirlInitial {
        theta: s[0],
        theta_dot: s[1],
        zeta: s[2],
        zeta_dot: s[3],
    }
}

fn vibrate_start(s: [f64; 4]) -> VibrateInitial {
    VibrateInitial {
        x: s[0],
        vx: s[1],
        y: s[2],
        vy: s[3],
    }
}

/// Largest |a − b| / max(|b|, floor) over pairs.
fn worst_relative(pairs: impl Iterator<Item = (f64, f64)>, floor: f64) -> f64 {
    pairs
        .map(|(a, b)| (a - b).abs() / b.abs().max(floor))
        .fold(0.0, f64::max)
}

/// Range (min, max) of a column.
fn range(values: &[f64]) -> (f64, f64) {
    values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        })
}

/// Round to one significant digit (how "0.7" and "2" are printed).
fn one_digit(x: f64) -> f64 {
    let scale = 10f64.powf(x.abs().log10().floor());
    (x / scale).round() * scale
}

/// Compute every claim from the models.
pub fn claims() -> Vec<Claim> {
    let mut out = Vec::new();
    shake_claims(&mut out);
    whirl_claims(&mut out);
    vibrate_claims(&mut out);
    continuum_claims(&mut out);
    out
}

fn shake_claims(out: &mut Vec<Claim>) {
    let p = ShakeParams::paper();
    let (h, z0) = (p.leg_length, p.anchor_height);
    let phi_plus = paper::PHI_PLUS_DEG.to_radians();

    // Eq. (5): the two forms of ℓ(x, φ).
    let cosine_rule = |x: f64, phi: f64| {
        (x * x + z0 * z0 + h * h - 2.0 * h * (x * phi.sin() + z0 * phi.cos())).sqrt()
    };
    let grid: Vec<(f64, f64)> = (-20..=20)
        .flat_map(|i| [paper::PHI_MINUS, phi_plus].map(|phi| (i as f64 * 5e-3, phi)))
        .collect();
    let worst = worst_relative(
        grid.iter()
            .map(|&(x, phi)| (cosine_rule(x, phi), p.strand_length(x, phi))),
        1e-12,
    );
    out.push(claim(
        "§2.2 eq. (5)",
        "the cosine rule and the distance form of ℓ(x, φ) agree",
        "equal".into(),
        None,
        format!("largest relative difference {worst:.1e} (|x| ≤ 0.1 m, φ = φ₋, φ₊)"),
        Some(worst),
        agrees(worst < 1e-12),
        N_HOLD,
    ));
    // Eq. (9) is −∂V/∂x of eq. (6).
    let dx = 1e-7;
    let worst = worst_relative(
        grid.iter()
            .filter(|(x, phi)| (x - h * phi.sin()).abs() > 1e-3)
            .map(|&(x, phi)| {
                let derivative =
                    (p.energy(x + dx, 0.0, phi) - p.energy(x - dx, 0.0, phi)) / (2.0 * dx);
                (-derivative, p.force(x, phi))
            }),
        1e-12,
    );
    out.push(claim(
        "§2.2 eqs. (6)–(9)",
        "eq. (9) is the Euler–Lagrange equation of L = ½mẋ² − k(ℓ − ℓ₀)²",
        "m ẍ = −∂V/∂x".into(),
        None,
        format!(
            "(9) against −∂V/∂x by central differences: largest relative difference {worst:.1e}"
        ),
        Some(worst),
        agrees(worst < 1e-6),
        N_HOLD,
    ));
    let figure2 = ShakeInitial {
        x: paper::FIGURE_2_X0,
        vx: 0.0,
        phi: paper::PHI_MINUS,
    };
    let run = shake::solve(&p, &figure2, 0.6, &tight());
    let drift = shake::energy_drift_within_swings(&p, &run.trajectory);
    out.push(claim(
        "§2.2 eq. (10)",
        "the energy is a first integral during each swing (φ fixed)",
        "conserved".into(),
        None,
        format!("largest relative change within a swing {drift:.1e} (Figure 2, rtol 1e-12)"),
        Some(drift),
        agrees(drift < 1e-8),
        N_HOLD,
    ));
    // Eqs. (12)–(14): x does not jump when the legs turn quickly.
    let turning = 0.05;
    let shifts: Vec<(f64, f64)> = [1e-2, 1e-3, 1e-4]
        .iter()
        .map(|&dt| {
            (
                dt,
                p.posture_change_shift(turning, 0.0, phi_plus, paper::PHI_MINUS, dt, &tight())
                    .abs(),
            )
        })
        .collect();
    let slope = (shifts[0].1 / shifts[2].1).log10() / 2.0;
    out.push(claim(
        "§2.2 eqs. (12)–(14)",
        "the change [x] during a posture change of duration Δt is O(Δt), so [x] = 0 when instantaneous",
        "[x] = O(Δt) → 0".into(),
        None,
        format!(
            "[x] = {:.2e}, {:.2e}, {:.2e} m for Δt = 10, 1, 0.1 ms at a turning point 50 mm out: order {slope:.2} (K = 0 there, so O(Δt²))",
            shifts[0].1, shifts[1].1, shifts[2].1
        ),
        Some(slope),
        agrees(slope > 0.9),
        N_HOLD,
    ));
    let stationary = [paper::PHI_MINUS, phi_plus]
        .iter()
        .map(|&phi| p.force(p.swing_centre(phi), phi).abs())
        .fold(0.0, f64::max);
    out.push(claim(
        "§3.1",
        "with φ fixed, eq. (9) has its stationary point at x = h sin φ",
        format!("x = 0 and {:.2} mm", 1e3 * h * phi_plus.sin()),
        None,
        format!("|force| there ≤ {stationary:.1e} N"),
        Some(stationary),
        agrees(stationary < 1e-15),
        N_HOLD,
    ));
    let exact = p.small_amplitude_frequency(paper::PHI_MINUS);
    let exact_plus = p.small_amplitude_frequency(phi_plus);
    out.push(claim(
        "§3.1 eq. (28)",
        "small-amplitude frequency f_a ≈ 8.5 Hz",
        format!("{} Hz", paper::PRINTED_FREQUENCY),
        Some(paper::PRINTED_FREQUENCY),
        format!("{exact:.3} Hz (φ = 0), {exact_plus:.3} Hz (φ₊)"),
        Some(exact),
        agrees((exact - paper::PRINTED_FREQUENCY).abs() < 0.05),
        N_LEGS,
    ));
    let eq24 = p.paper_frequency();
    let short = (p.stiffness / p.mass).sqrt() / TAU;
    let fifteen = 15.0 / PI.sqrt();
    out.push(claim(
        "§3.1 eq. (28)",
        "with eqs. (25)–(27), eq. (24) is (1/2π)√(k/m) = 15√(1/π) ≈ 8.5",
        format!("≈ {}", paper::PRINTED_FREQUENCY),
        Some(paper::PRINTED_FREQUENCY),
        format!("eq. (24) {eq24:.4}, (1/2π)√(k/m) {short:.4}, 15/√π {fifteen:.4} Hz"),
        Some(eq24),
        agrees(
            (eq24 - short).abs() < 1e-12
                && (eq24 - fifteen).abs() < 1e-12
                && (eq24 * 10.0).round() / 10.0 == paper::PRINTED_FREQUENCY,
        ),
        N_HOLD,
    ));
    let strand_area = PI * paper::STRAND_RADIUS.powi(2);
    let k_from_silk = paper::SILK_YOUNGS_MODULUS * strand_area / p.natural_length;
    out.push(claim(
        "§3.1 eq. (27)",
        "k = EA/ℓ₀ = 10EA = 18π × 10⁻² N/m from E = 2 GPa and a 3 μm radius",
        format!("{:.4} N/m", paper::SHAKE_STIFFNESS),
        Some(paper::SHAKE_STIFFNESS),
        format!(
            "EA/ℓ₀ = {k_from_silk:.4} N/m (1/ℓ₀ = {:.1} m⁻¹)",
            1.0 / p.natural_length
        ),
        Some(k_from_silk),
        agrees((k_from_silk / paper::SHAKE_STIFFNESS - 1.0).abs() < 1e-12),
        N_HOLD,
    ));
    // The frequency at Figure 2's final amplitude, from the energy integral's quadrature.
    let large = 1.0 / (2.0 * p.swing_duration(paper::PHI_MINUS, paper::FIGURE_2_AMPLITUDE));
    let (lo, hi) = paper::NATURAL_FREQUENCY_RANGE;
    out.push(claim(
        "§3.1 after eq. (28)",
        "a natural frequency of around 8–9 Hz",
        format!("{lo}–{hi} Hz"),
        Some(lo),
        format!(
            "{exact:.3}–{exact_plus:.3} Hz at small amplitude (φ₋, φ₊); {large:.3} Hz at a 10 cm swing"
        ),
        Some(exact),
        agrees(exact >= lo && exact_plus <= hi),
        N_NATURAL,
    ));
    let lengths: Vec<f64> = run
        .trajectory
        .samples
        .iter()
        .map(|s| p.strand_length(s.x, s.phi))
        .collect();
    let (shortest, longest) = range(&lengths);
    out.push(claim(
        "§3.1",
        "the web is under tension throughout the motion (ℓ > ℓ₀)",
        format!("ℓ > {:.0} mm", 1e3 * p.natural_length),
        None,
        format!(
            "ℓ from {:.1} to {:.1} mm over Figure 2",
            1e3 * shortest,
            1e3 * longest
        ),
        Some(shortest),
        agrees(shortest > p.natural_length),
        N_HOLD,
    ));
    let extension = longest / p.natural_length - 1.0;
    out.push(claim(
        "§3.1 after eq. (26)",
        "ℓ₀ = z₀/2 is reasonable: strands allow around 300 % extension",
        format!("≤ {:.0} %", 100.0 * paper::SILK_EXTENSION_LIMIT),
        None,
        format!(
            "{:.0} % at rest, {:.0} % at most over Figure 2",
            100.0 * (p.strand_length(0.0, 0.0) / p.natural_length - 1.0),
            100.0 * extension
        ),
        Some(extension),
        agrees(extension < paper::SILK_EXTENSION_LIMIT),
        N_HOLD,
    ));
    let maxima: Vec<_> = run
        .switches
        .iter()
        .filter(|s| s.phi_after == p.phi_minus)
        .collect();
    let fourth = maxima[paper::FIGURE_2_OSCILLATIONS - 1];
    out.push(claim(
        "§3.1, Figure 2",
        "1 mm grows to 10 cm within four oscillations",
        format!("{:.0} cm", 100.0 * paper::FIGURE_2_AMPLITUDE),
        Some(paper::FIGURE_2_AMPLITUDE),
        format!("{:.2} mm", fourth.x * 1e3),
        Some(fourth.x),
        agrees((fourth.x - paper::FIGURE_2_AMPLITUDE).abs() < 0.005),
        N_29,
    ));
    out.push(claim(
        "§3.1, Figure 2",
        "this takes just under half a second",
        format!("< {} s", paper::FIGURE_2_DURATION),
        Some(paper::FIGURE_2_DURATION),
        format!("{:.4} s", fourth.t),
        Some(fourth.t),
        agrees(fourth.t < paper::FIGURE_2_DURATION && fourth.t > 0.9 * paper::FIGURE_2_DURATION),
        N_LEGS,
    ));
    let frequency = paper::FIGURE_2_OSCILLATIONS as f64 / fourth.t;
    out.push(claim(
        "§3.1, Figure 2",
        "frequency over the growth 8.03 Hz",
        format!("{} Hz", paper::FIGURE_2_FREQUENCY),
        Some(paper::FIGURE_2_FREQUENCY),
        format!("{frequency:.3} Hz"),
        Some(frequency),
        agrees((frequency - paper::FIGURE_2_FREQUENCY).abs() < 0.01),
        N_LEGS,
    ));
    // From the exact turning-point events (samples blur the kink in ẍ at each switch).
    let gain = maxima[1].x - maxima[0].x;
    out.push(claim(
        "§3.1 eq. (29)",
        "amplitude grows by ΔA = 2h sin φ₊ per oscillation",
        format!("{:.1} mm", 2e3 * h * phi_plus.sin()),
        Some(2.0 * h * phi_plus.sin()),
        format!("{:.4} mm", gain * 1e3),
        Some(gain),
        agrees((gain - 2.0 * h * phi_plus.sin()).abs() < 1e-6),
        N_29,
    ));
    // Each half swing with posture φ maps a turning point x to 2h sin φ − x.
    let mirror = run
        .switches
        .windows(2)
        .map(|w| (w[1].x - (2.0 * p.swing_centre(w[0].phi_after) - w[0].x)).abs())
        .fold(0.0, f64::max);
    out.push(claim(
        "§3.1",
        "each half swing is symmetric about h sin φ: (x, 0) → (2h sin φ − x, 0)",
        "(x, 0) → (−x, 0), (−x, 0) → (2h sin φ₊ + x, 0)".into(),
        None,
        format!(
            "largest miss over Figure 2's {} swings: {mirror:.1e} m",
            run.switches.len().saturating_sub(1)
        ),
        Some(mirror),
        agrees(mirror < 1e-9),
        N_29,
    ));
    let others: Vec<(f64, f64, f64)> = [15.0f64, 45.0]
        .iter()
        .map(|&deg| {
            let q = ShakeParams {
                phi_plus: deg.to_radians(),
                ..p
            };
            let r = shake::solve(&q, &figure2, 0.6, &tight());
            let m: Vec<f64> = r
                .switches
                .iter()
                .filter(|s| s.phi_after == q.phi_minus)
                .map(|s| s.x)
                .collect();
            (deg, m[1] - m[0], q.amplitude_change_per_cycle())
        })
        .collect();
    out.push(claim(
        "§3.1",
        "solutions are similar for other values of φ₊",
        "growth as for 30°".into(),
        None,
        others
            .iter()
            .map(|(deg, g, e)| {
                format!(
                    "φ₊ = {deg}°: +{:.3} mm per cycle (2h sin φ₊ = {:.3})",
                    g * 1e3,
                    e * 1e3
                )
            })
            .collect::<Vec<_>>()
            .join("; "),
        None,
        agrees(others.iter().all(|(_, g, e)| (g - e).abs() < 1e-6)),
        N_29,
    ));
    let damp = ShakeParams {
        strategy: Strategy::Damp,
        ..p
    };
    let halt = shake::solve(
        &damp,
        &ShakeInitial {
            x: 0.09,
            vx: 0.0,
            phi: phi_plus,
        },
        1.0,
        &tight(),
    );
    let (halt_text, halt_ok) = match halt.trajectory.end {
        RunEnd::Halted { t, position } => (
            format!("halts at t = {t:.4} s, x = {:.3} mm", position * 1e3),
            position > 0.0 && position < h * phi_plus.sin(),
        ),
        _ => ("no halt".to_string(), false),
    };
    out.push(claim(
        "§3.1",
        "damping stops the motion in finite time between x = 0 and h sin φ₊",
        format!("0 < x < {:.1} mm", 1e3 * h * phi_plus.sin()),
        None,
        halt_text,
        None,
        agrees(halt_ok),
        N_HALT,
    ));
}

fn whirl_claims(out: &mut Vec<Claim>) {
    let (w_lo, w_hi) = paper::WHIRL_OMEGA_RANGE;
    let (f_lo, f_hi) = (w_lo / TAU, w_hi / TAU);
    let (pf_lo, pf_hi) = paper::WHIRL_FREQUENCY_RANGE;
    out.push(claim(
        "§3.2 after eq. (34)",
        "ω from 5 to 13 rad/s is between 0.7 and 2 Hz roughly",
        format!("{pf_lo}–{pf_hi} Hz"),
        Some(pf_lo),
        format!("ω/2π = {f_lo:.3}–{f_hi:.3} Hz"),
        Some(f_lo),
        agrees(one_digit(f_lo) == pf_lo && one_digit(f_hi) == pf_hi),
        N_WHIRL_HZ,
    ));
    let shake = ShakeParams::paper();
    let shake_lo = shake.small_amplitude_frequency(shake.phi_minus);
    let shake_hi = shake.paper_frequency();
    let (ratio_lo, ratio_hi) = (shake_lo / f_hi, shake_hi / f_lo);
    out.push(claim(
        "§3.2",
        "the whirl frequency ω/2π is a little lower than the shaking frequency of §3.1",
        "a little lower".into(),
        None,
        format!(
            "shake {shake_lo:.2}–{shake_hi:.2} Hz over whirl {f_lo:.2}–{f_hi:.2} Hz: {ratio_lo:.1}–{ratio_hi:.1} times lower"
        ),
        Some(ratio_lo),
        // "A little": within a factor 1.5 at worst.
        agrees(ratio_hi < 1.5),
        N_WHIRL_HZ,
    ));
    // The gravity term: eq. (31)'s restoring rate at ω = 0 against the printed L's.
    let still = WhirlParams {
        omega: 0.0,
        ..WhirlParams::paper(w_lo)
    };
    let d = 1e-4;
    let rate = -(still.angular_acceleration(d, 0.0, 0.0, 0.0).0
        - still.angular_acceleration(-d, 0.0, 0.0, 0.0).0)
        / (2.0 * d);
    // L = T + mgz = T − mgℓ cos θ gives ℓθ̈ = +g sin θ: a restoring rate of −g/ℓ.
    let printed_rate = -still.gravity / still.leg_length;
    out.push(claim(
        "§3.2",
        "L = ½m|ẋ|² + mgz (z = −ℓ cos θ)",
        format!("hanging θ = 0 unstable: θ̈ = +{:.0} θ", -printed_rate),
        Some(printed_rate),
        format!("eq. (31) at ω = 0: θ̈ = −{rate:.1} θ (stable: L = T − mgz)"),
        Some(rate),
        // The printed L agrees with eq. (31) only if both give the same restoring rate.
        agrees((rate - printed_rate).abs() < 1e-6 * rate.abs()),
        N_GRAVITY,
    ));
    let tight_settings = tight();
    let p4a = WhirlParams::paper(paper::FIGURE_4A_OMEGA);
    let start_ab = whirl_start(paper::FIGURE_4AB_INITIAL);
    let angles = whirl::solve(
        &p4a,
        &start_ab,
        paper::FIGURE_4_DURATION,
        &tight_settings,
        Formulation::Angles,
    );
    let cartesian = whirl::solve(
        &p4a,
        &start_ab,
        paper::FIGURE_4_DURATION,
        &tight_settings,
        Formulation::Cartesian,
    );
    let gap = angles
        .samples
        .iter()
        .zip(&cartesian.samples)
        .map(|(a, b)| {
            (0..3)
                .map(|i| (a.position[i] - b.position[i]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .fold(0.0, f64::max);
    out.push(claim(
        "§3.2 eqs. (31)–(32)",
        "the Euler–Lagrange equations of the whirl (with L = T − mgz)",
        "eqs. (31)–(32)".into(),
        None,
        format!(
            "(31)–(32) against the constrained Newton equations: {gap:.1e} m apart over Figure 4a"
        ),
        Some(gap),
        agrees(gap < 1e-8),
        N_SECOND,
    ));
    // b = 0: the spherical pendulum's first integral.
    let pendulum = WhirlParams {
        pivot_radius: 0.0,
        ..WhirlParams::paper(w_lo)
    };
    let swing = WhirlInitial {
        theta: 0.5,
        theta_dot: 1.0,
        zeta: 0.0,
        zeta_dot: 0.0,
    };
    let run = whirl::solve(
        &pendulum,
        &swing,
        5.0,
        &tight_settings,
        Formulation::Cartesian,
    );
    let l2 = pendulum.leg_length.powi(2);
    let printed: Vec<f64> = run
        .samples
        .iter()
        .map(|s| l2 * s.theta_dot * s.theta.sin().powi(2))
        .collect();
    let momentum: Vec<f64> = run
        .samples
        .iter()
        .map(|s| l2 * s.theta.sin().powi(2) * (pendulum.omega + s.zeta_dot))
        .collect();
    let scale = momentum[0].abs();
    let (printed_drift, momentum_drift) = (
        analysis::drift(&printed) / scale,
        analysis::drift(&momentum) / scale,
    );
    out.push(claim(
        "§3.2",
        "b = 0: the spherical pendulum's first integral ℓ²θ̇ sin²θ = H",
        "ℓ²θ̇ sin²θ constant".into(),
        None,
        format!(
            "ℓ²θ̇ sin²θ varies by {printed_drift:.2} of H; ℓ² sin²θ (ω + ζ̇) by {momentum_drift:.1e}"
        ),
        Some(printed_drift),
        agrees(printed_drift < 1e-6),
        N_PENDULUM,
    ));
    for omega in [
        paper::FIGURE_4A_OMEGA,
        paper::FIGURE_4B_OMEGA,
        paper::FIGURE_4C_OMEGA,
    ] {
        let w = WhirlParams::paper(omega);
        let (tp, tm) = (
            w.theta_plus().unwrap_or(f64::NAN),
            w.theta_minus().unwrap_or(f64::NAN),
        );
        let ok = w.growth_rate(tp, 0.0).abs() < 1e-6 && w.growth_rate(tm, PI) > 1e-3;
        out.push(claim(
            "§3.2",
            "θ₊ ∈ (0, π/2) stable (ζ = 0); θ₋ ∈ (π/2, π) unstable (ζ = π)",
            "stable / unstable".into(),
            None,
            format!(
                "ω = {omega}: θ₊ = {tp:.4} (centre), θ₋ = {tm:.4} (growth {:.1} s⁻¹)",
                w.growth_rate(tm, PI)
            ),
            None,
            agrees(ok),
            N_EQUILIBRIA,
        ));
        // "and no other solutions": sign changes of eq. (31)'s residual at ζ = 0 on (0, π).
        let n = 200_000;
        let crossings = (1..n)
            .filter(|&i| {
                let (a, b) = (PI * i as f64 / n as f64, PI * (i + 1) as f64 / n as f64);
                (w.equilibrium_residual(a, 0.0) > 0.0) != (w.equilibrium_residual(b, 0.0) > 0.0)
            })
            .count();
        out.push(claim(
            "§3.2",
            "for ζ = 0 there is a fixed-θ solution θ₊ and no other",
            "one".into(),
            Some(1.0),
            format!("ω = {omega}: {crossings} root(s) of eq. (31) in (0, π)"),
            Some(crossings as f64),
            agrees(crossings == 1),
            N_EQUILIBRIA,
        ));
    }
    let w = WhirlParams::paper(paper::FIGURE_4B_OMEGA);
    let (formula, numerical) = (
        w.fold_omega_formula().unwrap_or(f64::NAN),
        w.fold_omega_numerical(1e-9).unwrap_or(f64::NAN),
    );
    out.push(claim(
        "§3.2 eq. (33)",
        "saddle-node of the ζ = π pair",
        format!("{formula:.4} rad/s (formula)"),
        Some(formula),
        format!("{numerical:.4} rad/s (located numerically)"),
        Some(numerical),
        agrees((numerical / formula - 1.0).abs() < 1e-6),
        N_EQUILIBRIA,
    ));
    let resonance = (w.gravity / w.leg_length).sqrt();
    out.push(claim(
        "§3.2",
        "the fold lies above the resonance √(g/ℓ) ≈ 14",
        format!("≈ {} rad/s", paper::PRINTED_RESONANCE),
        Some(paper::PRINTED_RESONANCE),
        format!("√(g/ℓ) = {resonance:.3}; fold {formula:.2} rad/s"),
        Some(resonance),
        agrees(formula > resonance && (resonance - paper::PRINTED_RESONANCE).abs() < 0.05),
        N_EQUILIBRIA,
    ));
    let wide = WhirlParams {
        pivot_radius: 1.2 * w.leg_length,
        ..w
    };
    let wide_pair = (1..=40)
        .map(|i| {
            WhirlParams {
                omega: 10.0 * i as f64,
                ..wide
            }
            .fold_pair()
            .len()
        })
        .sum::<usize>();
    out.push(claim(
        "§3.2 eq. (33)",
        "the pair exists only if b < ℓ",
        "b < ℓ".into(),
        None,
        format!(
            "b = 1.2ℓ: {wide_pair} pair members for ω = 10…400 rad/s (eq. 33 gives {})",
            wide.fold_omega_formula()
                .map_or("no fold".to_string(), |w| format!("{w:.2}"))
        ),
        None,
        agrees(wide_pair == 0 && wide.fold_omega_formula().is_none()),
        N_EQUILIBRIA,
    ));
    let top = WhirlParams::paper(w_hi);
    let pair_at_top = top.fold_pair().len();
    out.push(claim(
        "§3.2",
        "ω < 13 ensures the pair does not exist and the system is not close to resonance",
        format!("ω < {w_hi}"),
        None,
        format!(
            "{pair_at_top} pair member(s) at ω = {w_hi}; ω/√(g/ℓ) = {:.2}",
            w_hi / resonance
        ),
        Some(w_hi / resonance),
        agrees(pair_at_top == 0 && w_hi < resonance),
        N_EQUILIBRIA,
    ));
    let z_spread = |r: &Trajectory<WhirlSample>| {
        let (lo, hi) = range(&r.samples.iter().map(|s| s.position[2]).collect::<Vec<_>>());
        hi - lo
    };
    let thetas: Vec<f64> = cartesian.samples.iter().map(|s| s.theta).collect();
    let (t_lo, t_hi) = range(&thetas);
    let tp = p4a.theta_plus().unwrap_or(f64::NAN);
    let deviation = (t_hi - tp).max(tp - t_lo);
    out.push(claim(
        "§3.2, Figure 4a",
        "ω = 5: small oscillations around the stable periodic solution",
        format!("about θ₊ = {tp:.4}"),
        None,
        format!("θ ∈ [{t_lo:.4}, {t_hi:.4}] rad: within {deviation:.4} rad of θ₊"),
        Some(deviation),
        agrees(t_lo < tp && tp < t_hi && deviation < tp),
        N_EQUILIBRIA,
    ));
    let run_4b = whirl::solve(
        &WhirlParams::paper(paper::FIGURE_4B_OMEGA),
        &start_ab,
        paper::FIGURE_4_DURATION,
        &tight_settings,
        Formulation::Cartesian,
    );
    let (spread_a, spread_b) = (z_spread(&cartesian), z_spread(&run_4b));
    out.push(claim(
        "§3.2, Figure 4b",
        "ω = 9: larger variation in the height than Figure 4a",
        "larger".into(),
        None,
        format!(
            "height varies by {:.1} mm (4b) against {:.1} mm (4a)",
            1e3 * spread_b,
            1e3 * spread_a
        ),
        Some(spread_b / spread_a),
        agrees(spread_b > spread_a),
        N_EQUILIBRIA,
    ));
    let p4c = WhirlParams::paper(paper::FIGURE_4C_OMEGA);
    let start_c = whirl_start(paper::FIGURE_4C_INITIAL);
    let c4 = whirl::solve(
        &p4c,
        &start_c,
        paper::FIGURE_4_DURATION,
        &tight_settings,
        Formulation::Cartesian,
    );
    let z_max = c4
        .samples
        .iter()
        .map(|s| s.position[2])
        .fold(f64::NEG_INFINITY, f64::max);
    let (j0, j_web) = (p4c.initial_jacobi(&start_c), p4c.web_plane_jacobi());
    let z_bound = p4c
        .highest_reachable_theta(j0)
        .map_or(f64::NAN, |th| -p4c.leg_length * th.cos());
    out.push(claim(
        "§3.2, Figure 4c",
        "ω = 12 gives solutions spending time in z > 0",
        "z > 0".into(),
        None,
        format!(
            "never, by proof: J₀ = {j0:.4} J/kg < −½ω²(b + ℓ)² = {j_web:.4} J/kg, the least J on z = 0, so z ≤ {:.1} mm for ever (this start needs ω ≥ {:.2} rad/s); the run's max z = {:.1} mm",
            1e3 * z_bound,
            p4c.least_omega_to_reach_web(&start_c),
            1e3 * z_max
        ),
        Some(z_max),
        agrees(z_max > 0.0 && p4c.may_reach_web(&start_c)),
        N_4C,
    ));
}

fn vibrate_claims(out: &mut Vec<Claim>) {
    let web = StrandWeb::paper();
    let k = web.stiffness[0];
    let a = paper::PRESTRETCH;
    let centre = web.force(0.0, 0.0);
    let centre_force = centre[0].hypot(centre[1]);
    let tensions: Vec<f64> = (0..web.strand_count())
        .map(|j| web.tension(j, 0.0, 0.0))
        .collect();
    let tension_error = worst_relative(tensions.iter().map(|&t| (t, k * a)), 1e-12);
    out.push(claim(
        "§2.3",
        "the centre is an equilibrium with every strand taut at length ℓ₀ + a",
        format!("F = 0, tension ka = {:.2} mN", 1e3 * k * a),
        None,
        format!("|F| = {centre_force:.1e} N; tensions within {tension_error:.1e} of ka"),
        Some(centre_force),
        agrees(centre_force < 1e-15 && tension_error < 1e-12),
        N_16,
    ));
    let ring = |r: f64| {
        (0..360)
            .map(|i| {
                let angle = TAU * i as f64 / 360.0;
                web.taut_count(r * angle.cos(), r * angle.sin())
            })
            .min()
            .unwrap_or(0)
    };
    let (inside, outside) = (ring(0.99 * a), ring(1.01 * a));
    out.push(claim(
        "§2.3",
        "for sufficiently small perturbations every strand stays taut",
        "all taut near the centre".into(),
        None,
        format!(
            "fewest taut strands: {inside} of {} on the ring r = 0.99a, {outside} on r = 1.01a",
            web.strand_count()
        ),
        None,
        agrees(inside == web.strand_count() && outside < web.strand_count()),
        N_16,
    ));
    for n in paper::DISCUSSION_STRING_COUNTS {
        let web = StrandWeb::regular(
            n,
            paper::VIBRATE_MASS,
            paper::VIBRATE_STIFFNESS,
            paper::VIBRATE_NATURAL_LENGTH,
            a,
        );
        let formula = StrandWeb::regular_frequency(
            n,
            web.mass,
            web.stiffness[0],
            paper::VIBRATE_NATURAL_LENGTH,
            a,
        );
        let run = vibrate::solve(
            &Web::Strands(web),
            &VibrateInitial {
                x: 1e-4,
                vx: 0.0,
                y: 0.0,
                vy: 0.0,
            },
            1.0,
            &tight(),
        );
        let measured = analysis::frequency(&analysis::turning_points(
            &run.times(),
            &run.column("x").unwrap_or_default(),
            &run.column("vx").unwrap_or_default(),
        ))
        .unwrap_or(f64::NAN);
        out.push(claim(
            "§2.3 eq. (16)",
            "small-oscillation frequency (Nk/2m)(1 + a/(ℓ₀ + a))",
            format!("N = {n}: {formula:.4} Hz"),
            Some(formula),
            format!("{measured:.4} Hz (0.1 mm run)"),
            Some(measured),
            agrees((measured / formula - 1.0).abs() < 1e-4),
            N_16,
        ));
    }
    let p = paper::VIBRATE_NATURAL_LENGTH + a;
    let half_root3 = 0.75f64.sqrt();
    let printed =
        [[half_root3, -0.5], [-half_root3, -0.5], [0.0, 1.0]].map(|[x, y]| [p * x, p * y]);
    let anchor_error = printed
        .iter()
        .map(|[x, y]| {
            web.anchors
                .iter()
                .map(|[ax, ay]| (ax - x).hypot(ay - y))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max);
    out.push(claim(
        "§3.3 eq. (35)",
        "three strands at (ℓ₀ + a)(±√3/2, −½) and (ℓ₀ + a)(0, 1)",
        "eq. (35)".into(),
        None,
        format!("the model's anchors are within {anchor_error:.1e} m of them"),
        Some(anchor_error),
        agrees(anchor_error < 1e-15),
        N_16,
    ));
    let shake = ShakeParams::paper();
    let shake_strain = shake.strand_length(0.0, shake.phi_minus) / shake.natural_length - 1.0;
    let strain = a / paper::VIBRATE_NATURAL_LENGTH;
    out.push(claim(
        "§3.3 eq. (36)",
        "parameters like §3.1's but with less stretching of the strings",
        "less stretched".into(),
        None,
        format!(
            "strain at rest {:.1} % (eq. 36) against {:.0} % (§3.1)",
            100.0 * strain,
            100.0 * shake_strain
        ),
        Some(strain),
        agrees(strain < shake_strain),
        N_HOLD,
    ));
    let start_a = vibrate_start(paper::FIGURE_5A_INITIAL);
    let start_b = vibrate_start(paper::FIGURE_5B_INITIAL);
    let (radius_a, radius_b) = (start_a.x.hypot(start_a.y), start_b.x.hypot(start_b.y));
    out.push(claim(
        "§3.3 after eq. (36)",
        "initial positions within a leg-span, up to 0.05 m from the origin",
        format!("≤ {:.0} mm", 1e3 * paper::LEG_SPAN),
        Some(paper::LEG_SPAN),
        format!(
            "Figure 5a starts {:.1} mm out, Figure 5b {:.1} mm",
            1e3 * radius_a,
            1e3 * radius_b
        ),
        Some(radius_a),
        agrees(radius_a <= paper::LEG_SPAN && radius_b <= paper::LEG_SPAN),
        N_LEG_SPAN,
    ));
    let slack_at_span = web.strand_count() - web.taut_count(0.0, paper::LEG_SPAN);
    let slack_5a = web.strand_count() - web.taut_count(start_a.x, start_a.y);
    out.push(claim(
        "§3.3 after eq. (36)",
        "a leg-span is larger than a, so the spider can reach places where some strings are slack",
        format!("{:.0} mm > a = {:.0} mm", 1e3 * paper::LEG_SPAN, 1e3 * a),
        None,
        format!(
            "{slack_at_span} strand(s) slack 50 mm towards the top anchor, {slack_5a} at Figure 5a's start"
        ),
        Some(slack_at_span as f64),
        agrees(paper::LEG_SPAN > a && slack_at_span > 0 && slack_5a > 0),
        N_ORBITS,
    ));
    let three = Web::Strands(StrandWeb::paper());
    let run_a = vibrate::solve(&three, &start_a, paper::FIGURE_5_DURATION, &tight());
    let run_b = vibrate::solve(&three, &start_b, paper::FIGURE_5_DURATION, &tight());
    let class = |run: &Trajectory<VibrateSample>| {
        let c = |n: &str| run.column(n).unwrap_or_default();
        analysis::orbit_class(&c("x"), &c("y"), &c("vx"), &c("vy")).0
    };
    let (class_a, class_b) = (class(&run_a), class(&run_b));
    out.push(claim(
        "§3.3, Figure 5a",
        "a box orbit (narrow range of x)",
        analysis::OrbitClass::Box.name().into(),
        None,
        class_a.name().into(),
        None,
        agrees(class_a == analysis::OrbitClass::Box),
        N_ORBITS,
    ));
    let (x_lo, x_hi) = range(&run_a.column("x").unwrap_or_default());
    let (y_lo, y_hi) = range(&run_a.column("y").unwrap_or_default());
    let narrowness = (x_hi - x_lo) / (y_hi - y_lo);
    out.push(claim(
        "§3.3, Figure 5a",
        "the body oscillates up and down in a fairly narrow range of x",
        "narrow in x".into(),
        None,
        format!(
            "x spans {:.1} mm, y {:.1} mm",
            1e3 * (x_hi - x_lo),
            1e3 * (y_hi - y_lo)
        ),
        Some(narrowness),
        agrees(narrowness < 0.5),
        N_ORBITS,
    ));
    let directions = 12;
    let at_rest_boxes = (0..directions)
        .filter(|i| {
            let angle = TAU * (*i as f64 + 0.5) / directions as f64;
            let start = VibrateInitial {
                x: radius_a * angle.cos(),
                vx: 0.0,
                y: radius_a * angle.sin(),
                vy: 0.0,
            };
            let run = vibrate::solve(&three, &start, paper::FIGURE_5_DURATION, &tight());
            class(&run) == analysis::OrbitClass::Box
        })
        .count();
    out.push(claim(
        "§3.3",
        "similar solutions at other angles from other initial conditions with zero velocity",
        "box orbits".into(),
        None,
        format!(
            "{at_rest_boxes} of {directions} starts at rest {:.1} mm out in every direction are box orbits",
            1e3 * radius_a
        ),
        Some(at_rest_boxes as f64 / directions as f64),
        agrees(at_rest_boxes == directions),
        N_ORBITS,
    ));
    out.push(claim(
        "§3.3, Figure 5b",
        "a loop (rotational) orbit",
        analysis::OrbitClass::Loop.name().into(),
        None,
        class_b.name().into(),
        None,
        agrees(class_b == analysis::OrbitClass::Loop),
        N_ORBITS,
    ));
}

fn continuum_claims(out: &mut Vec<Claim>) {
    let cw = ContinuumWeb::paper();
    let p = cw.hoop_radius();
    let slack_r = 0.1;
    let psi = cw.slack_angle(slack_r);
    let integral = crate::model::continuum::adaptive_simpson(
        &|theta: f64| slack_r - p * theta.cos(),
        psi,
        PI,
        1e-15,
    );
    let closed = (PI - psi) * slack_r + p * psi.sin();
    out.push(claim(
        "§2.3 eqs. (22)–(23)",
        "∫ψ^π (r − p cos θ) dθ = (π − ψ)r + p sin ψ",
        format!("{closed:.9} m"),
        Some(closed),
        format!("{integral:.9} m (quadrature, r = 0.1 m)"),
        Some(integral),
        agrees((integral / closed - 1.0).abs() < 1e-12),
        N_HOLD,
    ));
    let many = cw.radial_force_strings(0.02, 4096);
    let integral22 = cw.radial_force(0.02, ForceEvaluation::Quadrature);
    out.push(claim(
        "§2.3 eqs. (17)–(22)",
        "the strand force's radial component (20), integrated over the taut hoop",
        format!("{integral22:.9} N (eq. 22, r = 20 mm)"),
        Some(integral22),
        format!("{many:.9} N (4096 strands of eq. 15, stiffness 2πk/4096)"),
        Some(many),
        agrees((many / integral22 - 1.0).abs() < 1e-9),
        N_HOLD,
    ));
    let r = 1e-5;
    let stiffness = -cw.radial_force(r, ForceEvaluation::ClosedForm) / r;
    out.push(claim(
        "App. A eq. (44)",
        "small-r force −2k(π − ℓ₀/2p) r",
        format!("{:.4} N/m", cw.paper_small_r_stiffness()),
        Some(cw.paper_small_r_stiffness()),
        format!("{stiffness:.4} N/m (from eq. 43)"),
        Some(stiffness),
        agrees((stiffness / cw.paper_small_r_stiffness() - 1.0).abs() < 1e-3),
        N_44,
    ));
    out.push(claim(
        "§3.3 eq. (37)",
        "A = 2π(k/m)(1 − ℓ₀/2p)",
        format!("{:.1} s⁻²", cw.small_r_rate()),
        Some(cw.small_r_rate()),
        format!("{:.1} s⁻²", stiffness / cw.mass),
        Some(stiffness / cw.mass),
        agrees((stiffness / cw.mass / cw.small_r_rate() - 1.0).abs() < 1e-3),
        N_44,
    ));
    // The remainder F + κr of the closed form (43): its order from two radii.
    let remainder =
        |r: f64| cw.radial_force(r, ForceEvaluation::ClosedForm) + cw.small_r_stiffness() * r;
    let (r1, r2) = (0.005, 0.01);
    let order = (remainder(r2) / remainder(r1)).abs().log2();
    out.push(claim(
        "§3.3 eq. (37)",
        "r̈ − rθ̇² = −Ar + O(r²)",
        "remainder O(r²)".into(),
        Some(2.0),
        format!(
            "remainder {:.2e} N at 5 mm, {:.2e} N at 10 mm: order {order:.3} (the force is odd in r)",
            remainder(r1),
            remainder(r2)
        ),
        Some(order),
        if (order - 3.0).abs() < 0.1 {
            Verdict::NotSharp
        } else {
            agrees((order - 2.0).abs() < 0.1)
        },
        N_REMAINDER,
    ));
    let a = cw.small_r_rate();
    let h = 1e-4;
    // V'(r) = Ar − H²/r³ increases (V'' = A + 3H²/r⁴ > 0): one root, by bisection.
    let (mut lo, mut hi) = (1e-6, 1.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if a * mid - h * h / mid.powi(3) > 0.0 {
            hi = mid
        } else {
            lo = mid
        }
    }
    let r_star = 0.5 * (lo + hi);
    out.push(claim(
        "§3.3 eq. (38)",
        "V = ½Ar² + H²/2r² has a unique minimum in r > 0, at r² = H/√A",
        format!("r² = H/√A = {:.4e} m² (H = 1e-4 m²/s)", h / a.sqrt()),
        Some(h / a.sqrt()),
        format!("V' = 0 at r² = {:.4e} m²", r_star * r_star),
        Some(r_star * r_star),
        agrees((r_star * r_star / (h / a.sqrt()) - 1.0).abs() < 1e-9),
        N_HOLD,
    ));
    let paper_f = (2.0 * a).sqrt() / TAU;
    let r0 = 0.002;
    let run = vibrate::solve(
        &Web::Continuum(cw),
        &VibrateInitial {
            x: r0 * 1.02,
            vx: 0.0,
            y: 0.0,
            vy: r0 * a.sqrt(),
        },
        1.0,
        &tight(),
    );
    let radius: Vec<f64> = run.samples.iter().map(|s| s.x.hypot(s.y)).collect();
    let rate: Vec<f64> = run
        .samples
        .iter()
        .map(|s| (s.x * s.vx + s.y * s.vy) / s.x.hypot(s.y))
        .collect();
    let measured = analysis::frequency(&analysis::turning_points(&run.times(), &radius, &rate))
        .unwrap_or(f64::NAN);
    let momentum: Vec<f64> = run
        .samples
        .iter()
        .map(|s| s.x * s.vy - s.y * s.vx)
        .collect();
    let momentum_drift = analysis::drift(&momentum) / momentum[0].abs();
    out.push(claim(
        "§3.3 eq. (37)",
        "r²θ̇ = H, the initial angular momentum per unit mass",
        "constant".into(),
        None,
        format!("relative change {momentum_drift:.1e} over 1 s on a near-circular orbit"),
        Some(momentum_drift),
        agrees(momentum_drift < 1e-9),
        N_HOLD,
    ));
    out.push(claim(
        "§3.3 after eq. (38)",
        "radial oscillation frequency (1/2π)√(2A)",
        format!("{paper_f:.3} Hz"),
        Some(paper_f),
        format!("{measured:.3} Hz (√A/π = {:.3})", cw.radial_frequency()),
        Some(measured),
        agrees((measured / paper_f - 1.0).abs() < 0.01),
        N_38,
    ));
    let through = vibrate::solve(
        &Web::Continuum(cw),
        &VibrateInitial {
            x: r0,
            vx: 0.0,
            y: 0.0,
            vy: 0.0,
        },
        1.0,
        &tight(),
    );
    let centre_f = analysis::frequency(&analysis::turning_points(
        &through.times(),
        &through.column("x").unwrap_or_default(),
        &through.column("vx").unwrap_or_default(),
    ))
    .unwrap_or(f64::NAN);
    out.push(claim(
        "§3.3 after eq. (38)",
        "H = 0: the centre is stable, small oscillations through it (r̈ = −Ar: frequency √A/2π)",
        format!("{:.3} Hz", a.sqrt() / TAU),
        Some(a.sqrt() / TAU),
        format!("{centre_f:.3} Hz (2 mm swing)"),
        Some(centre_f),
        agrees((centre_f / (a.sqrt() / TAU) - 1.0).abs() < 1e-3),
        N_38,
    ));
    let defined = cw.appendix_integral(slack_r, IntegralForm::Definition);
    let first = cw.appendix_integral(slack_r, IntegralForm::PrintedFirstEquality);
    out.push(claim(
        "App. A before eq. (39)",
        "I = −ℓ₀∫(r − p cos θ)/√D dθ = (ℓ₀/2r)∫(2r² − 2rp cos θ)/√D dθ",
        format!("{first:.6} m (right-hand side)"),
        Some(first),
        format!("{defined:.6} m (I itself, r = 0.1 m): the overall sign is wrong"),
        Some(defined),
        agrees((first / defined - 1.0).abs() < 1e-9),
        N_39,
    ));
    let printed = cw.appendix_integral(slack_r, IntegralForm::Printed39);
    let corrected = cw.appendix_integral(slack_r, IntegralForm::Corrected39);
    out.push(claim(
        "App. A eq. (39)",
        "I = (ℓ₀/2r)[(p² − r²)∫D^{−1/2} dθ + ∫√D dθ]",
        format!("{printed:.6} m (as printed)"),
        Some(printed),
        format!("{defined:.6} m (I); with −∫√D: {corrected:.6} m — only that sign differs"),
        Some(defined),
        agrees((printed / defined - 1.0).abs() < 1e-9),
        N_39,
    ));
    let d = |theta: f64| p * p + slack_r * slack_r - 2.0 * p * slack_r * theta.cos();
    let q = |f: &dyn Fn(f64) -> f64| crate::model::continuum::adaptive_simpson(f, psi, PI, 1e-15);
    let (gr_first, gr_second) = cw.gradshteyn_ryzhik(slack_r, psi, PI);
    let (q_first, q_second) = (q(&|t| 1.0 / d(t).sqrt()), q(&|t| d(t).sqrt()));
    let gr_error = ((gr_first / q_first - 1.0).abs()).max((gr_second / q_second - 1.0).abs());
    let (aa, bb) = (p * p + slack_r * slack_r, 2.0 * p * slack_r);
    let s_error =
        ((2.0 * (p * slack_r).sqrt() / (p + slack_r)) / (2.0 * bb / (aa + bb)).sqrt() - 1.0).abs();
    out.push(claim(
        "App. A, G&R 2.571.5, 2.576.2, eq. (42)",
        "the quoted antiderivatives of D^{−1/2} and √D; s = R",
        "as quoted".into(),
        None,
        format!(
            "from ψ to π at r = 0.1 m they match quadrature to {gr_error:.1e}; s/R − 1 = {s_error:.1e}"
        ),
        Some(gr_error),
        agrees(gr_error < 1e-9 && s_error < 1e-15),
        N_HOLD,
    ));
    let series_order = |k1: f64| {
        let k_res = |k: f64| {
            (ellip::ellipk(k * k).unwrap_or(f64::NAN)
                - PI / 2.0 * (1.0 + k * k / 4.0 + 9.0 * k.powi(4) / 64.0))
                .abs()
        };
        let e_res = |k: f64| {
            (ellip::ellipe(k * k).unwrap_or(f64::NAN)
                - PI / 2.0 * (1.0 - k * k / 4.0 - 3.0 * k.powi(4) / 64.0))
                .abs()
        };
        (
            (k_res(2.0 * k1) / k_res(k1)).log2(),
            (e_res(2.0 * k1) / e_res(k1)).log2(),
        )
    };
    let (order_k, order_e) = series_order(0.05);
    out.push(claim(
        "App. A eq. (40)",
        "F(π/2, k) and E(π/2, k) to O(k⁶)",
        "remainder O(k⁶)".into(),
        Some(6.0),
        format!("remainders' order {order_k:.3} (F), {order_e:.3} (E), k = 0.05 → 0.1"),
        Some(order_k),
        agrees((order_k - 6.0).abs() < 0.1 && (order_e - 6.0).abs() < 0.1),
        N_HOLD,
    ));
    let closed = cw.radial_force(slack_r, ForceEvaluation::ClosedForm);
    let quadrature = cw.radial_force(slack_r, ForceEvaluation::Quadrature);
    // Eq. (41) as printed has 4pr instead of 2pr in its last term; at the lower limit ψ that
    // shifts the force by 4kp sin ψ (docs/paper-notes.md).
    let printed41 = closed + 4.0 * cw.stiffness * p * psi.sin();
    out.push(claim(
        "App. A eq. (41)",
        "closed form of the force with slack strands (r = 0.1 m)",
        format!("{printed41:.6} N (as printed)"),
        Some(printed41),
        format!("{quadrature:.6} N (quadrature of 22; corrected 41: {closed:.6} N)"),
        Some(quadrature),
        agrees((printed41 / quadrature - 1.0).abs() < 1e-6),
        N_39,
    ));
    let taut_r = 0.01;
    let (closed43, quadrature43) = (
        cw.radial_force(taut_r, ForceEvaluation::ClosedForm),
        cw.radial_force(taut_r, ForceEvaluation::Quadrature),
    );
    out.push(claim(
        "App. A eq. (43)",
        "the force with every strand taut (ψ = 0) through complete elliptic integrals",
        format!("{closed43:.9} N (eq. 43, r = 10 mm)"),
        Some(closed43),
        format!("{quadrature43:.9} N (quadrature of 22)"),
        Some(quadrature43),
        agrees((closed43 / quadrature43 - 1.0).abs() < 1e-9),
        N_HOLD,
    ));
}

/// The Discussion's box-versus-loop statement and §3.2's contacts at higher ω, from the
/// sweeps (they run after the claims computed from single runs).
pub fn sweep_claims(orbits: &[OrbitCell], contacts: &[WhirlContact]) -> Vec<Claim> {
    let mut out = Vec::new();
    let tensest: Vec<&OrbitCell> = paper::DISCUSSION_STRING_COUNTS
        .iter()
        .filter_map(|&n| {
            orbits
                .iter()
                .filter(|c| c.strings == n)
                .max_by(|a, b| a.stretch.total_cmp(&b.stretch))
        })
        .collect();
    if let Some(first) = tensest.first() {
        let text = tensest
            .iter()
            .map(|c| format!("{} strings {:.0} %", c.strings, 100.0 * c.box_fraction))
            .collect::<Vec<_>>()
            .join(", ");
        out.push(claim(
            "§4",
            "box orbits appear more often than loop orbits in tense webs (3, 4, 6 strings) — as a level",
            "box > 50 % when tense".into(),
            Some(0.5),
            format!(
                "box share at a = {:.0} mm, sweep's starts: {text}",
                1e3 * first.stretch
            ),
            None,
            agrees(tensest.iter().all(|c| c.box_fraction > 0.5)),
            N_DISCUSSION,
        ));
        let changes: Vec<(usize, f64, f64)> = paper::DISCUSSION_STRING_COUNTS
            .iter()
            .filter_map(|&n| {
                let cells: Vec<&OrbitCell> = orbits.iter().filter(|c| c.strings == n).collect();
                let (lo, hi) = (cells.first()?, cells.last()?);
                Some((n, lo.box_fraction, hi.box_fraction))
            })
            .collect();
        out.push(claim(
            "§4",
            "… as a trend: box orbits become more common as the web is tensed",
            "rises with tension".into(),
            None,
            changes
                .iter()
                .map(|(n, lo, hi)| format!("{n} strings {:.0} % → {:.0} %", 100.0 * lo, 100.0 * hi))
                .collect::<Vec<_>>()
                .join(", "),
            None,
            agrees(changes.iter().all(|(_, lo, hi)| hi > lo)),
            N_DISCUSSION,
        ));
    }
    let mut omegas: Vec<f64> = contacts.iter().map(|c| c.omega).collect();
    omegas.dedup();
    let share = |w: f64| {
        let at: Vec<&WhirlContact> = contacts.iter().filter(|c| c.omega == w).collect();
        at.iter().filter(|c| c.first_contact.is_some()).count() as f64 / at.len().max(1) as f64
    };
    if let (Some(&lo), Some(&hi)) = (omegas.first(), omegas.last()) {
        let excluded = contacts.iter().filter(|c| c.excluded).count();
        out.push(claim(
            "§3.2",
            "as ω increases, solutions that spend time in z > 0 can be found",
            "more at higher ω".into(),
            None,
            format!(
                "{:.0} % of the sweep's starts touch at ω = {lo}, {:.0} % at ω = {hi} ({excluded} of {} excluded by the Jacobi bound)",
                100.0 * share(lo),
                100.0 * share(hi),
                contacts.len()
            ),
            Some(share(hi)),
            agrees(share(hi) > share(lo)),
            N_4C,
        ));
    }
    out
}

/// The fourth maximum of the shake's displacement, from samples.
fn fourth_maximum(t: &Trajectory<ShakeSample>) -> Option<analysis::TurningPoint> {
    let points = analysis::turning_points(
        &t.times(),
        &t.column("x").unwrap_or_default(),
        &t.column("vx").unwrap_or_default(),
    );
    points.into_iter().filter(|p| p.maximum).nth(3)
}

/// Fill the engine column for the claims the engine can speak to: Figure 2's growth,
/// frequency and gain, the damping halt, Figure 4c's height and Figure 5's orbit classes.
pub fn add_engine_values(
    claims: &mut [Claim],
    params: &ShakeParams,
    pump: &Runs<ShakeSample>,
    damp: &Runs<ShakeSample>,
    whirls: &[Runs<WhirlSample>],
    vibrates: &[Runs<VibrateSample>],
) {
    let set = |claims: &mut [Claim], location: &str, statement_start: &str, value: String| {
        if let Some(c) = claims
            .iter_mut()
            .find(|c| c.location == location && c.statement.starts_with(statement_start))
        {
            c.engine = Some(value);
        }
    };
    if let Some(e) = &pump.engine
        && let Some(fourth) = fourth_maximum(e)
    {
        set(
            claims,
            "§3.1, Figure 2",
            "1 mm grows",
            format!("{:.2} mm", fourth.value * 1e3),
        );
        set(
            claims,
            "§3.1, Figure 2",
            "this takes",
            format!("{:.4} s", fourth.t),
        );
        set(
            claims,
            "§3.1, Figure 2",
            "frequency",
            format!("{:.3} Hz", 4.0 / fourth.t),
        );
        let gains = analysis::amplitude_per_cycle(&analysis::turning_points(
            &e.times(),
            &e.column("x").unwrap_or_default(),
            &e.column("vx").unwrap_or_default(),
        ));
        if let Some(g) = gains.first() {
            set(
                claims,
                "§3.1 eq. (29)",
                "amplitude grows",
                format!("{:.4} mm", g * 1e3),
            );
        }
    }
    if let Some(e) = &damp.engine
        && let RunEnd::Halted { t, position } = e.end
    {
        let inside = position > 0.0 && position < params.leg_length * params.phi_plus.sin();
        set(
            claims,
            "§3.1",
            "damping stops",
            format!(
                "halts at t = {t:.4} s, x = {:.3} mm{}",
                position * 1e3,
                if inside {
                    ""
                } else {
                    " (outside the interval)"
                }
            ),
        );
    }
    if let Some(c) = whirls.iter().find(|r| r.name == "fig4c")
        && let Some(e) = &c.engine
    {
        let z_max = e
            .samples
            .iter()
            .map(|s| s.position[2])
            .fold(f64::NEG_INFINITY, f64::max);
        set(
            claims,
            "§3.2, Figure 4c",
            "ω = 12",
            format!("max z = {z_max:.4} m"),
        );
    }
    for (name, location) in [("fig5a", "§3.3, Figure 5a"), ("fig5b", "§3.3, Figure 5b")] {
        if let Some(r) = vibrates.iter().find(|r| r.name == name)
            && let Some(e) = &r.engine
        {
            let c = |n: &str| e.column(n).unwrap_or_default();
            let (class, _) = analysis::orbit_class(&c("x"), &c("y"), &c("vx"), &c("vy"));
            set(claims, location, "a ", class.name().into());
        }
    }
}
