//! The claims table: every quantitative statement the paper makes about its models, with
//! where it is, the paper's value, webdyn's ODE value (and the engine's, where the engine
//! runs that scene), the relative difference and a verdict.

use crate::analysis;
use crate::model::continuum::{ContinuumWeb, ForceEvaluation};
use crate::model::shake::{self, ShakeInitial, ShakeParams, Strategy};
use crate::model::vibrate::{self, StrandWeb, VibrateInitial, Web};
use crate::model::whirl::{self, Formulation, WhirlInitial, WhirlParams};
use crate::ode::OdeSettings;
use crate::report::Runs;
use crate::trajectory::{RunEnd, ShakeSample, Trajectory, VibrateSample, WhirlSample};

/// Agreement of a claim with the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The model reproduces the claim (within the stated rounding or tolerance).
    Agrees,
    /// The model contradicts the claim; docs/paper-notes.md derives the correct statement.
    Disagrees,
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

/// Compute every claim from the models.
pub fn claims() -> Vec<Claim> {
    let mut out = Vec::new();
    let p = ShakeParams::paper();
    let exact = p.small_amplitude_frequency(0.0);
    out.push(claim(
        "§3.1 eq. (28)",
        "small-amplitude frequency f_a ≈ 8.5 Hz",
        "8.5 Hz".into(),
        Some(8.5),
        format!(
            "{exact:.3} Hz (φ = 0), {:.3} Hz (φ₊)",
            p.small_amplitude_frequency(p.phi_plus)
        ),
        Some(exact),
        agrees((exact - 8.5).abs() < 0.05),
        "Eq. (24) neglects the legs; the exact small-amplitude frequency",
    ));
    let run = shake::solve(
        &p,
        &ShakeInitial {
            x: 0.001,
            vx: 0.0,
            phi: 0.0,
        },
        0.6,
        &tight(),
    );
    let maxima: Vec<_> = run
        .switches
        .iter()
        .filter(|s| s.phi_after == p.phi_minus)
        .collect();
    let fourth = maxima[3];
    out.push(claim(
        "§3.1, Figure 2",
        "1 mm grows to 10 cm within four oscillations",
        "10 cm".into(),
        Some(0.1),
        format!("{:.2} mm", fourth.x * 1e3),
        Some(fourth.x),
        agrees((fourth.x - 0.1).abs() < 0.005),
        "Eq. (29) is exact, and holds for φ₋ ≠ 0",
    ));
    out.push(claim(
        "§3.1, Figure 2",
        "this takes just under half a second",
        "< 0.5 s".into(),
        Some(0.5),
        format!("{:.4} s", fourth.t),
        Some(fourth.t),
        agrees(fourth.t < 0.5 && fourth.t > 0.45),
        "Eq. (24) neglects the legs; the exact small-amplitude frequency",
    ));
    let frequency = 4.0 / fourth.t;
    out.push(claim(
        "§3.1, Figure 2",
        "frequency over the growth 8.03 Hz",
        "8.03 Hz".into(),
        Some(8.03),
        format!("{frequency:.3} Hz"),
        Some(frequency),
        agrees((frequency - 8.03).abs() < 0.01),
        "Eq. (24) neglects the legs; the exact small-amplitude frequency",
    ));
    // From the exact turning-point events (samples blur the kink in ẍ at each switch).
    let gain = maxima[1].x - maxima[0].x;
    out.push(claim(
        "§3.1 eq. (29)",
        "amplitude grows by ΔA = 2h sin φ₊ per oscillation",
        format!("{:.1} mm", 2e3 * p.leg_length * p.phi_plus.sin()),
        Some(2.0 * p.leg_length * p.phi_plus.sin()),
        format!("{:.4} mm", gain * 1e3),
        Some(gain),
        agrees((gain - 2.0 * p.leg_length * p.phi_plus.sin()).abs() < 1e-6),
        "Eq. (29) is exact, and holds for φ₋ ≠ 0",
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
            phi: p.phi_plus,
        },
        1.0,
        &tight(),
    );
    let (halt_text, halt_ok) = match halt.trajectory.end {
        RunEnd::Halted { t, position } => (
            format!("halts at t = {t:.4} s, x = {:.3} mm", position * 1e3),
            position > 0.0 && position < p.leg_length * p.phi_plus.sin(),
        ),
        _ => ("no halt".to_string(), false),
    };
    out.push(claim(
        "§3.1",
        "damping stops the motion in finite time between x = 0 and h sin φ₊",
        format!("0 < x < {:.1} mm", 1e3 * p.leg_length * p.phi_plus.sin()),
        None,
        halt_text,
        None,
        agrees(halt_ok),
        "The damping strategy's halt",
    ));
    for omega in [5.0, 9.0, 12.0] {
        let w = WhirlParams::paper(omega);
        let (tp, tm) = (
            w.theta_plus().unwrap_or(f64::NAN),
            w.theta_minus().unwrap_or(f64::NAN),
        );
        let ok =
            w.growth_rate(tp, 0.0).abs() < 1e-6 && w.growth_rate(tm, std::f64::consts::PI) > 1e-3;
        out.push(claim(
            "§3.2",
            "θ₊ ∈ (0, π/2) stable (ζ = 0); θ₋ ∈ (π/2, π) unstable (ζ = π)",
            "stable / unstable".into(),
            None,
            format!(
                "ω = {omega}: θ₊ = {tp:.4} (centre), θ₋ = {tm:.4} (growth {:.1} s⁻¹)",
                w.growth_rate(tm, std::f64::consts::PI)
            ),
            None,
            agrees(ok),
            "Relative equilibria and eq. (33)",
        ));
    }
    let w = WhirlParams::paper(9.0);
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
        "Relative equilibria and eq. (33)",
    ));
    let resonance = (w.gravity / w.leg_length).sqrt();
    out.push(claim(
        "§3.2",
        "the fold lies above the resonance √(g/ℓ) ≈ 14",
        "≈ 14 rad/s".into(),
        Some(14.0),
        format!("√(g/ℓ) = {resonance:.3}; fold {formula:.2} rad/s"),
        Some(resonance),
        agrees(formula > resonance && (resonance - 14.0).abs() < 0.05),
        "Relative equilibria and eq. (33)",
    ));
    let c4 = whirl::solve(
        &WhirlParams::paper(12.0),
        &WhirlInitial::figure_4c(),
        20.0,
        &tight(),
        Formulation::Cartesian,
    );
    let z_max = c4
        .samples
        .iter()
        .map(|s| s.position[2])
        .fold(f64::NEG_INFINITY, f64::max);
    out.push(claim(
        "§3.2, Figure 4c",
        "ω = 12 gives solutions spending time in z > 0",
        "z > 0".into(),
        None,
        format!("max z = {z_max:.4} m"),
        Some(z_max),
        agrees(z_max > 0.0),
        "Figure 4c does not reach z > 0 with the printed equations",
    ));
    for n in [3usize, 4, 6] {
        let web = StrandWeb::regular(n, 0.2e-3, 18.0 * std::f64::consts::PI * 1e-2, 0.17, 0.03);
        let formula = StrandWeb::regular_frequency(n, web.mass, web.stiffness[0], 0.17, 0.03);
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
            "Eq. (16) is right, for N ≥ 3",
        ));
    }
    let three = Web::Strands(StrandWeb::paper());
    for (label, initial, expected) in [
        (
            "Figure 5a",
            VibrateInitial::figure_5a(),
            analysis::OrbitClass::Box,
        ),
        (
            "Figure 5b",
            VibrateInitial::figure_5b(),
            analysis::OrbitClass::Loop,
        ),
    ] {
        let run = vibrate::solve(&three, &initial, 3.0, &tight());
        let c = |n: &str| run.column(n).unwrap_or_default();
        let (class, _) = analysis::orbit_class(&c("x"), &c("y"), &c("vx"), &c("vy"));
        let statement = if expected == analysis::OrbitClass::Box {
            "a box orbit (narrow range of x)"
        } else {
            "a loop (rotational) orbit"
        };
        out.push(claim(
            if label == "Figure 5a" {
                "§3.3, Figure 5a"
            } else {
                "§3.3, Figure 5b"
            },
            statement,
            expected.name().into(),
            None,
            class.name().into(),
            None,
            agrees(class == expected),
            "Box and loop orbits",
        ));
    }
    let cw = ContinuumWeb::paper();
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
        "Eq. (44) lacks a factor π",
    ));
    out.push(claim(
        "§3.3 eq. (37)",
        "A = 2π(k/m)(1 − ℓ₀/2p)",
        format!("{:.1} s⁻²", cw.small_r_rate()),
        Some(cw.small_r_rate()),
        format!("{:.1} s⁻²", stiffness / cw.mass),
        Some(stiffness / cw.mass),
        agrees((stiffness / cw.mass / cw.small_r_rate() - 1.0).abs() < 1e-3),
        "Eq. (44) lacks a factor π",
    ));
    let a = cw.small_r_rate();
    let paper_f = (2.0 * a).sqrt() / std::f64::consts::TAU;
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
    out.push(claim(
        "§3.3 after eq. (38)",
        "radial oscillation frequency (1/2π)√(2A)",
        format!("{paper_f:.3} Hz"),
        Some(paper_f),
        format!("{measured:.3} Hz (√A/π = {:.3})", cw.radial_frequency()),
        Some(measured),
        agrees((measured / paper_f - 1.0).abs() < 0.01),
        "Eq. (38)'s frequency: V'' = 4A, so f = √A/π",
    ));
    let slack_r = 0.1;
    let closed = cw.radial_force(slack_r, ForceEvaluation::ClosedForm);
    let quadrature = cw.radial_force(slack_r, ForceEvaluation::Quadrature);
    // Eq. (41) as printed has 4pr instead of 2pr in its last term; at the lower limit ψ that
    // shifts the force by 4kp sin ψ (docs/paper-notes.md).
    let printed = closed + 4.0 * cw.stiffness * cw.hoop_radius() * cw.slack_angle(slack_r).sin();
    out.push(claim(
        "App. A eq. (41)",
        "closed form of the force with slack strands (r = 0.1 m)",
        format!("{printed:.6} N (as printed)"),
        Some(printed),
        format!("{quadrature:.6} N (quadrature of 22; corrected 41: {closed:.6} N)"),
        Some(quadrature),
        agrees((printed / quadrature - 1.0).abs() < 1e-6),
        "Eq. (39): a sign slip, and eq. (41)'s last term",
    ));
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
