//! The paper's inline statements (docs/paper-notes.md): the constants of src/model/paper.rs
//! against the models, and the corrections to its prose — the natural frequency, the whirl's
//! frequency range, the spherical pendulum's first integral, Figure 5a's start, the order of
//! eq. (37)'s remainder, eq. (39)'s two sign slips — each computed from the model.

use std::f64::consts::{PI, TAU};
use webdyn::analysis;
use webdyn::model::continuum::{ContinuumWeb, ForceEvaluation, IntegralForm};
use webdyn::model::paper;
use webdyn::model::shake::{self, ShakeInitial, ShakeParams};
use webdyn::model::vibrate::{StrandWeb, VibrateInitial};
use webdyn::model::whirl::{self, Formulation, WhirlInitial, WhirlParams};
use webdyn::ode::OdeSettings;
use webdyn::report::{claims, sweeps};

fn tight() -> OdeSettings {
    OdeSettings {
        rtol: 1e-12,
        atol: 1e-14,
        ..OdeSettings::default()
    }
}

#[test]
fn the_models_paper_constructors_use_the_printed_constants() {
    let s = ShakeParams::paper();
    assert_eq!(s.mass, paper::SPIDER_MASS);
    assert_eq!(s.anchor_height, paper::ANCHOR_HEIGHT);
    assert_eq!(s.leg_length, paper::SHAKE_LEG_LENGTH);
    assert_eq!(s.natural_length, paper::SHAKE_NATURAL_LENGTH);
    assert_eq!(s.stiffness, paper::SHAKE_STIFFNESS);
    assert_eq!(s.phi_plus, paper::PHI_PLUS_DEG.to_radians());
    assert_eq!(s.phi_minus, paper::PHI_MINUS);
    let w = WhirlParams::paper(paper::FIGURE_4C_OMEGA);
    assert_eq!(w.gravity, paper::GRAVITY);
    assert_eq!(w.leg_length, paper::WHIRL_LEG_LENGTH);
    assert_eq!(w.pivot_radius, paper::PIVOT_RADIUS);
    let as_array = |i: WhirlInitial| [i.theta, i.theta_dot, i.zeta, i.zeta_dot];
    assert_eq!(
        as_array(WhirlInitial::figure_4ab()),
        paper::FIGURE_4AB_INITIAL
    );
    assert_eq!(
        as_array(WhirlInitial::figure_4c()),
        paper::FIGURE_4C_INITIAL
    );
    let v = StrandWeb::paper();
    assert_eq!(v.strand_count(), paper::THREE_STRINGS);
    assert_eq!(v.mass, paper::VIBRATE_MASS);
    assert_eq!(v.natural_length, paper::VIBRATE_NATURAL_LENGTH);
    assert!(v.stiffness.iter().all(|&k| k == paper::VIBRATE_STIFFNESS));
    let radius = v.anchors[0][0].hypot(v.anchors[0][1]);
    assert!((radius - paper::VIBRATE_NATURAL_LENGTH - paper::PRESTRETCH).abs() < 1e-15);
    let as_array = |i: VibrateInitial| [i.x, i.vx, i.y, i.vy];
    assert_eq!(
        as_array(VibrateInitial::figure_5a()),
        paper::FIGURE_5A_INITIAL
    );
    assert_eq!(
        as_array(VibrateInitial::figure_5b()),
        paper::FIGURE_5B_INITIAL
    );
    let c = ContinuumWeb::paper();
    assert_eq!(
        (c.mass, c.stiffness, c.natural_length, c.stretch),
        (
            paper::VIBRATE_MASS,
            paper::VIBRATE_STIFFNESS,
            paper::VIBRATE_NATURAL_LENGTH,
            paper::PRESTRETCH
        )
    );
}

/// Frequency of an unpumped swing (φ₊ = φ₋ = 0) from x₀ at rest, measured by the ODE, Hz.
fn swing_frequency(x0: f64) -> f64 {
    let p = ShakeParams {
        phi_plus: 0.0,
        ..ShakeParams::paper()
    };
    let run = shake::solve(
        &p,
        &ShakeInitial {
            x: x0,
            vx: 0.0,
            phi: 0.0,
        },
        1.0,
        &tight(),
    );
    let t = &run.trajectory;
    analysis::frequency(&analysis::turning_points(
        &t.times(),
        &t.column("x").unwrap(),
        &t.column("vx").unwrap(),
    ))
    .unwrap()
}

#[test]
fn natural_frequency_is_below_8_hz_and_rises_with_amplitude() {
    let p = ShakeParams::paper();
    let (lo, _) = paper::NATURAL_FREQUENCY_RANGE;
    let small = swing_frequency(1e-4);
    assert!(
        (small / p.small_amplitude_frequency(0.0) - 1.0).abs() < 1e-4,
        "{small}"
    );
    assert!(small < lo && p.small_amplitude_frequency(p.phi_plus) < lo);
    // A 10 cm swing: the ODE against the energy integral's period, and faster than small.
    let large = swing_frequency(paper::FIGURE_2_AMPLITUDE);
    let expected = 1.0 / (2.0 * p.swing_duration(0.0, paper::FIGURE_2_AMPLITUDE));
    assert!(
        (large / expected - 1.0).abs() < 1e-3,
        "{large} vs {expected}"
    );
    assert!(large > small && large > lo, "{large}");
    // Eq. (28)'s arithmetic is right: eq. (24) = (1/2π)√(k/m) = 15/√π.
    assert!((p.paper_frequency() - 15.0 / PI.sqrt()).abs() < 1e-12);
}

#[test]
fn posture_changes_move_the_body_by_o_dt() {
    // Eq. (13): [x] = O(Δt) → 0; from a turning point (K = 0) the first order vanishes.
    let p = ShakeParams::paper();
    let phi_plus = p.phi_plus;
    let shift = |v0: f64, dt: f64| p.posture_change_shift(0.05, v0, phi_plus, 0.0, dt, &tight());
    let (a, b) = (shift(0.0, 1e-3).abs(), shift(0.0, 1e-4).abs());
    assert!(
        ((a / b).log10() - 2.0).abs() < 0.05,
        "order {}",
        (a / b).log10()
    );
    // With a velocity K/m the leading term is v₀Δt.
    let v0 = 0.3;
    let dt = 1e-5;
    assert!((shift(v0, dt) / (v0 * dt) - 1.0).abs() < 1e-2);
}

#[test]
fn whirl_frequency_range_is_0_8_to_2_1_hz_and_several_times_below_the_shake() {
    let (w_lo, w_hi) = paper::WHIRL_OMEGA_RANGE;
    let (f_lo, f_hi) = (w_lo / TAU, w_hi / TAU);
    let (printed_lo, printed_hi) = paper::WHIRL_FREQUENCY_RANGE;
    // One-digit rounding gives 0.8 and 2, so the printed lower end is off.
    assert_eq!((f_lo * 10.0).round() / 10.0, 0.8);
    assert!(f_lo > printed_lo * 1.1 && (f_hi / printed_hi - 1.0).abs() < 0.05);
    let shake = ShakeParams::paper();
    let slowest_ratio = shake.small_amplitude_frequency(0.0) / f_hi;
    assert!(slowest_ratio > 3.5, "{slowest_ratio}");
}

#[test]
fn spherical_pendulum_conserves_angular_momentum_not_l2_theta_dot_sin2_theta() {
    let p = WhirlParams {
        pivot_radius: 0.0,
        ..WhirlParams::paper(5.0)
    };
    let s = WhirlInitial {
        theta: 0.5,
        theta_dot: 1.0,
        zeta: 0.0,
        zeta_dot: 0.0,
    };
    let run = whirl::solve(&p, &s, 5.0, &tight(), Formulation::Cartesian);
    let l2 = p.leg_length * p.leg_length;
    let momentum: Vec<f64> = run
        .samples
        .iter()
        .map(|s| l2 * s.theta().sin().powi(2) * (p.omega + s.zeta_dot()))
        .collect();
    let printed: Vec<f64> = run
        .samples
        .iter()
        .map(|s| l2 * s.theta_dot() * s.theta().sin().powi(2))
        .collect();
    let h = momentum[0];
    assert!(analysis::drift(&momentum) / h < 1e-8);
    assert!(analysis::drift(&printed) / h > 0.5);
}

#[test]
fn figure_5a_starts_beyond_the_stated_leg_span() {
    let [x, _, y, _] = paper::FIGURE_5A_INITIAL;
    assert!(x.hypot(y) > paper::LEG_SPAN * 1.05);
    let [x, _, y, _] = paper::FIGURE_5B_INITIAL;
    assert!(x.hypot(y) < paper::LEG_SPAN);
}

#[test]
fn remainder_of_eq_37_is_of_order_r_cubed() {
    let web = ContinuumWeb::paper();
    for evaluation in [ForceEvaluation::ClosedForm, ForceEvaluation::Quadrature] {
        let remainder = |r: f64| web.radial_force(r, evaluation) + web.small_r_stiffness() * r;
        for r in [0.0025, 0.005, 0.01] {
            let order = (remainder(2.0 * r) / remainder(r)).abs().log2();
            assert!(
                (order - 3.0).abs() < 0.05,
                "{evaluation:?}, r = {r}: order {order}"
            );
        }
    }
}

#[test]
fn eq_39_first_equality_has_the_wrong_sign_and_39_the_wrong_sign_of_the_sqrt_d_integral() {
    let web = ContinuumWeb::paper();
    for r in [0.01, 0.05, 0.1, 0.15] {
        let i = web.appendix_integral(r, IntegralForm::Definition);
        let first = web.appendix_integral(r, IntegralForm::PrintedFirstEquality);
        let printed = web.appendix_integral(r, IntegralForm::Printed39);
        let corrected = web.appendix_integral(r, IntegralForm::Corrected39);
        assert!((corrected / i - 1.0).abs() < 1e-9, "r = {r}");
        assert!(
            (first / i + 1.0).abs() < 1e-9,
            "r = {r}: the first equality is −I"
        );
        // Printed (39) is neither I nor −I: it differs by (ℓ₀/r)∫√D.
        assert!((printed / i - 1.0).abs() > 0.1 && (printed / i + 1.0).abs() > 0.1);
        let psi = web.slack_angle(r);
        let p = web.hoop_radius();
        let (_, sqrt_d) = web.gradshteyn_ryzhik(r, psi, PI);
        assert!(
            ((printed - corrected) / (web.natural_length / r * sqrt_d) - 1.0).abs() < 1e-9,
            "r = {r}"
        );
        // The quoted antiderivatives against quadrature.
        let q =
            |f: &dyn Fn(f64) -> f64| webdyn::model::continuum::adaptive_simpson(f, psi, PI, 1e-15);
        let d = |t: f64| p * p + r * r - 2.0 * p * r * t.cos();
        let (inv, root) = web.gradshteyn_ryzhik(r, psi, PI);
        assert!((inv / q(&|t| 1.0 / d(t).sqrt()) - 1.0).abs() < 1e-9);
        assert!((root / q(&|t| d(t).sqrt()) - 1.0).abs() < 1e-9);
    }
}

#[test]
fn box_and_loop_readings_follow_the_cells() {
    let dir = tempfile::tempdir().unwrap();
    let (cells, _) = sweeps::orbits_vs_tension(dir.path(), true).unwrap();
    // Starts at rest are box orbits in every cell: the level depends on the mix of starts.
    for c in &cells {
        assert_eq!(c.by_impetus[0].0, 0.0);
        assert_eq!(
            c.by_impetus[0].1, 1.0,
            "{} strings, a = {}",
            c.strings, c.stretch
        );
        let mean: f64 =
            c.by_impetus.iter().map(|(_, f)| f).sum::<f64>() / c.by_impetus.len() as f64;
        assert!((mean - c.box_fraction).abs() < 1e-12);
    }
    let rows = claims::sweep_claims(&cells, &[]);
    let level = rows
        .iter()
        .find(|c| c.statement.contains("as a level"))
        .unwrap();
    let trend = rows
        .iter()
        .find(|c| c.statement.contains("as a trend"))
        .unwrap();
    let tensest = |n: usize| {
        cells
            .iter()
            .filter(|c| c.strings == n)
            .max_by(|a, b| a.stretch.total_cmp(&b.stretch))
            .unwrap()
            .box_fraction
    };
    let level_holds = paper::DISCUSSION_STRING_COUNTS
        .iter()
        .all(|&n| tensest(n) > 0.5);
    assert_eq!(level.verdict == claims::Verdict::Agrees, level_holds);
    let rising = paper::DISCUSSION_STRING_COUNTS.iter().all(|&n| {
        let of: Vec<f64> = cells
            .iter()
            .filter(|c| c.strings == n)
            .map(|c| c.box_fraction)
            .collect();
        of[of.len() - 1] > of[0]
    });
    assert_eq!(trend.verdict == claims::Verdict::Agrees, rising);
}

#[test]
fn hanging_pendulum_is_stable_so_the_lagrangian_is_t_minus_mgz() {
    // The printed L = T + mgz (z = −ℓ cos θ) would make θ = 0 a maximum of the potential;
    // eq. (31), which the model integrates, keeps the body swinging about it.
    let p = WhirlParams::paper(0.0);
    let s = WhirlInitial {
        theta: 0.01,
        theta_dot: 0.0,
        zeta: 0.0,
        zeta_dot: 0.0,
    };
    let run = whirl::solve(&p, &s, 5.0, &tight(), Formulation::Cartesian);
    let x: Vec<f64> = run.samples.iter().map(|s| s.position()[0]).collect();
    let vx: Vec<f64> = run
        .samples
        .windows(2)
        .map(|w| (w[1].position()[0] - w[0].position()[0]) / (w[1].t - w[0].t))
        .collect();
    let highest = run.samples.iter().map(|s| s.theta()).fold(0.0, f64::max);
    assert!(highest < 0.01 + 1e-9, "θ grew to {highest}");
    let f = analysis::frequency(&analysis::turning_points(
        &run.times()[..vx.len()],
        &x[..vx.len()],
        &vx,
    ))
    .unwrap();
    let expected = (p.gravity / p.leg_length).sqrt() / TAU;
    assert!((f / expected - 1.0).abs() < 1e-3, "{f} vs {expected}");
}
