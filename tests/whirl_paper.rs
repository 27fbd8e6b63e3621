//! §3.2, whirling: relative equilibria and their stability, the saddle-node of eq. (33),
//! the two formulations against each other, and the Jacobi integral.

use std::f64::consts::PI;
use webdyn::analysis;
use webdyn::model::whirl::{self, Formulation, WhirlInitial, WhirlParams};
use webdyn::ode::OdeSettings;

fn tight() -> OdeSettings {
    OdeSettings {
        rtol: 1e-12,
        atol: 1e-14,
        ..OdeSettings::default()
    }
}

#[test]
fn theta_plus_is_a_stable_co_rotating_equilibrium_for_figure_4s_omegas() {
    for omega in [5.0, 9.0, 12.0] {
        let p = WhirlParams::paper(omega);
        let theta = p.theta_plus().expect("θ₊ exists for ω > 0");
        assert!(theta > 0.0 && theta < PI / 2.0);
        // The conical pendulum: g tan θ = ω² (b + ℓ sin θ).
        assert!(
            (p.gravity * theta.tan()
                - omega * omega * (p.pivot_radius + p.leg_length * theta.sin()))
            .abs()
                < 1e-9
        );
        assert!(
            p.growth_rate(theta, 0.0).abs() < 1e-6,
            "ω = {omega}: θ₊ should be a centre"
        );
        // Started there, the body stays there (in the Cartesian formulation too).
        let initial = WhirlInitial {
            theta,
            theta_dot: 0.0,
            zeta: 0.0,
            zeta_dot: 0.0,
        };
        let run = whirl::solve(&p, &initial, 5.0, &tight(), Formulation::Cartesian);
        let worst = run
            .samples
            .iter()
            .map(|s| (s.theta - theta).abs().max(s.zeta.abs()))
            .fold(0.0, f64::max);
        assert!(
            worst < 1e-6,
            "ω = {omega}: drifted {worst} rad from the relative equilibrium"
        );
    }
}

#[test]
fn theta_minus_is_an_unstable_equilibrium_above_the_pivot_plane() {
    for omega in [5.0, 9.0, 12.0] {
        let p = WhirlParams::paper(omega);
        let theta = p.theta_minus().expect("θ₋ exists for ω, b > 0");
        assert!(theta > PI / 2.0 && theta < PI);
        assert!(p.equilibrium_residual(theta, PI).abs() < 1e-9);
        assert!(
            p.growth_rate(theta, PI) > 1.0,
            "ω = {omega}: θ₋ should be unstable"
        );
        // ζ = 0 has no other equilibrium in (0, π/2) and ζ = π no pair below the fold.
        assert!(p.fold_pair().is_empty(), "ω = {omega} is below the fold");
    }
}

#[test]
fn saddle_node_of_eq_33_is_where_the_numerics_put_it() {
    for ratio in [0.25, 0.5, 0.75] {
        let p = WhirlParams {
            pivot_radius: ratio * 0.05,
            ..WhirlParams::paper(9.0)
        };
        let formula = p.fold_omega_formula().expect("b < ℓ");
        let numerical = p.fold_omega_numerical(1e-9).expect("b < ℓ");
        assert!(
            (numerical / formula - 1.0).abs() < 1e-6,
            "b/ℓ = {ratio}: numerical {numerical}, eq. (33) {formula}"
        );
        // Just above the fold a pair exists, born at sin θ = (b/ℓ)^{1/3} (docs/paper-notes.md).
        let above = WhirlParams {
            omega: formula * (1.0 + 1e-8),
            ..p
        };
        let pair = above.fold_pair();
        assert_eq!(pair.len(), 2, "{pair:?}");
        let birth = ratio.powf(1.0 / 3.0).asin();
        assert!(
            pair.iter().all(|th| (th - birth).abs() < 1e-3),
            "{pair:?} vs {birth}"
        );
    }
    // The paper: for eq. (34) the fold lies above the resonance √(g/ℓ) ≈ 14, so ω < 13 avoids it.
    let p = WhirlParams::paper(9.0);
    assert!(p.fold_omega_formula().unwrap() > (p.gravity / p.leg_length).sqrt());
    assert!(((p.gravity / p.leg_length).sqrt() - 14.0).abs() < 0.05);
}

#[test]
fn angle_and_cartesian_formulations_agree_on_figure_4() {
    for (omega, initial) in [
        (5.0, WhirlInitial::figure_4ab()),
        (9.0, WhirlInitial::figure_4ab()),
        (12.0, WhirlInitial::figure_4c()),
    ] {
        let p = WhirlParams::paper(omega);
        let angles = whirl::solve(&p, &initial, 20.0, &tight(), Formulation::Angles);
        let cartesian = whirl::solve(&p, &initial, 20.0, &tight(), Formulation::Cartesian);
        assert!(!angles.failed() && !cartesian.failed());
        let agreement = analysis::agreement(&angles, &cartesian);
        assert_eq!(agreement.samples, 20_001);
        assert!(
            agreement.max_position_error < 1e-9,
            "ω = {omega}: {agreement:?}"
        );
    }
}

#[test]
fn jacobi_integral_is_conserved() {
    for (omega, initial) in [
        (5.0, WhirlInitial::figure_4ab()),
        (9.0, WhirlInitial::figure_4ab()),
        (12.0, WhirlInitial::figure_4c()),
    ] {
        let p = WhirlParams::paper(omega);
        let run = whirl::solve(&p, &initial, 20.0, &tight(), Formulation::Cartesian);
        let jacobi: Vec<f64> = run
            .samples
            .iter()
            .map(|s| p.jacobi(s.theta, s.theta_dot, s.zeta, s.zeta_dot))
            .collect();
        let drift = analysis::drift(&jacobi) / jacobi[0].abs();
        // Measured 5.5e-12 at ω = 12 (docs/validation.md).
        assert!(drift < 1e-10, "ω = {omega}: relative drift {drift}");
    }
}

#[test]
fn figure_4a_oscillates_close_to_theta_plus_and_4b_varies_more() {
    let spread = |omega: f64| {
        let p = WhirlParams::paper(omega);
        let run = whirl::solve(
            &p,
            &WhirlInitial::figure_4ab(),
            20.0,
            &tight(),
            Formulation::Cartesian,
        );
        let z: Vec<f64> = run.samples.iter().map(|s| s.position[2]).collect();
        let (lo, hi) = z
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        (hi - lo) / p.leg_length
    };
    assert!(
        spread(9.0) > 2.0 * spread(5.0),
        "height variation 4b {} vs 4a {}",
        spread(9.0),
        spread(5.0)
    );
}

#[test]
fn figure_4c_as_printed_stays_below_the_web_plane() {
    // The paper reports that Figure 4c spends time in z > 0. With eqs. (31)–(32), eq. (34)
    // and the caption's initial condition both formulations keep z < 0 for 0 < t < 20
    // (docs/paper-notes.md); this test pins the model's answer, from both formulations.
    let p = WhirlParams::paper(12.0);
    for formulation in [Formulation::Angles, Formulation::Cartesian] {
        let run = whirl::solve(&p, &WhirlInitial::figure_4c(), 20.0, &tight(), formulation);
        let z_max = run
            .samples
            .iter()
            .map(|s| s.position[2])
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(z_max < 0.0, "{formulation:?}: z reaches {z_max}");
    }
}

#[test]
fn wrap_angle_maps_into_minus_pi_to_pi() {
    for a in [-7.0, -PI, -1.0, 0.0, 1.0, PI, 4.0, 100.0] {
        let w = whirl::wrap_angle(a);
        assert!(
            w > -PI
                && w <= PI
                && ((a - w) / (2.0 * PI))
                    .fract()
                    .abs()
                    .min(1.0 - ((a - w) / (2.0 * PI)).fract().abs())
                    < 1e-9
        );
    }
}

#[test]
fn degenerate_whirls_have_no_spurious_equilibria() {
    // ω = 0: a plain pendulum hanging at θ = 0, with no relative equilibrium inside (0, π/2).
    let still = WhirlParams::paper(0.0);
    assert_eq!(still.theta_plus(), None);
    assert_eq!(still.theta_minus(), None);
    // b ≥ ℓ: the ζ = π pair of eq. (33) never exists.
    let wide = WhirlParams {
        pivot_radius: 0.06,
        ..WhirlParams::paper(9.0)
    };
    assert_eq!(wide.fold_omega_formula(), None);
    assert!(
        WhirlParams {
            omega: 200.0,
            ..wide
        }
        .fold_pair()
        .is_empty()
    );
    assert!(wide.theta_plus().is_some() && wide.theta_minus().is_some());
}
