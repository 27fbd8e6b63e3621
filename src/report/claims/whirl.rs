//! The whirl's claims (§3.2, Figure 4): the Lagrangian and its two formulations, the
//! first integrals, the relative equilibria and eq. (33)'s fold, the frequency range,
//! Figure 4's heights.

use super::table::{Claim, agrees, claim, one_digit, range, tight};
use super::table::{N_4C, N_EQUILIBRIA, N_GRAVITY, N_PENDULUM, N_SECOND, N_WHIRL_HZ};
use crate::analysis;
use crate::model::paper;
use crate::model::shake::ShakeParams;
use crate::model::whirl::{self, Formulation, WhirlInitial, WhirlParams};
use crate::trajectory::{Trajectory, WhirlSample};
use std::f64::consts::{PI, TAU};

fn whirl_start(s: [f64; 4]) -> WhirlInitial {
    WhirlInitial {
        theta: s[0],
        theta_dot: s[1],
        zeta: s[2],
        zeta_dot: s[3],
    }
}

pub(super) fn whirl_claims(out: &mut Vec<Claim>) {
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
                .map(|i| (a.position()[i] - b.position()[i]).powi(2))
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
        .map(|s| l2 * s.theta_dot() * s.theta().sin().powi(2))
        .collect();
    let momentum: Vec<f64> = run
        .samples
        .iter()
        .map(|s| l2 * s.theta().sin().powi(2) * (pendulum.omega + s.zeta_dot()))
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
        let (lo, hi) = range(&r.samples.iter().map(WhirlSample::z).collect::<Vec<_>>());
        hi - lo
    };
    let thetas: Vec<f64> = cartesian.samples.iter().map(|s| s.theta()).collect();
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
        .map(WhirlSample::z)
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
