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
            .map(|s| (s.theta() - theta).abs().max(s.zeta().abs()))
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
            .map(|s| p.jacobi(s.theta(), s.theta_dot(), s.zeta(), s.zeta_dot()))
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
        let z: Vec<f64> = run.samples.iter().map(|s| s.position()[2]).collect();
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
            .map(|s| s.position()[2])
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

// ---- The Jacobi bound on reaching the web plane (docs/paper-notes.md, Figure 4c) ----

use webdyn::model::paper;

fn start(s: [f64; 4]) -> WhirlInitial {
    WhirlInitial {
        theta: s[0],
        theta_dot: s[1],
        zeta: s[2],
        zeta_dot: s[3],
    }
}

#[test]
fn jacobi_least_value_on_the_web_plane_is_minus_half_omega_squared_b_plus_l_squared() {
    for omega in [5.0, 9.0, 12.0, 13.0] {
        let p = WhirlParams::paper(omega);
        let bound = p.web_plane_jacobi();
        let reach = p.pivot_radius + p.leg_length;
        assert!((bound + 0.5 * omega * omega * reach * reach).abs() < 1e-15);
        // The model's own Jacobi function on θ = π/2, minimised over ζ, θ̇ and ζ̇.
        let rates = [-1.0, -0.1, 0.0, 0.1, 1.0];
        let mut least = f64::INFINITY;
        for i in 0..=3600 {
            let zeta = -PI + 2.0 * PI * i as f64 / 3600.0;
            for &theta_dot in &rates {
                for &zeta_dot in &rates {
                    least = least.min(p.jacobi(PI / 2.0, theta_dot, zeta, zeta_dot));
                }
            }
        }
        assert!(
            (least - bound).abs() < 1e-12 * bound.abs(),
            "ω = {omega}: grid minimum {least}, bound {bound}"
        );
        assert_eq!(p.jacobi(PI / 2.0, 0.0, 0.0, 0.0), least);
        // And nowhere in z ≥ 0 (θ ∈ [π/2, π]) is J lower.
        for i in 0..=400 {
            let theta = PI / 2.0 + PI / 2.0 * i as f64 / 400.0;
            for j in 0..=360 {
                let zeta = -PI + 2.0 * PI * j as f64 / 360.0;
                assert!(p.jacobi(theta, 0.0, zeta, 0.0) >= bound - 1e-15);
            }
        }
    }
}

#[test]
fn figure_4c_cannot_reach_the_web_plane_by_the_jacobi_bound() {
    let p = WhirlParams::paper(paper::FIGURE_4C_OMEGA);
    let s = start(paper::FIGURE_4C_INITIAL);
    assert_eq!(s, WhirlInitial::figure_4c());
    let (j0, web) = (p.initial_jacobi(&s), p.web_plane_jacobi());
    assert!(j0 < web, "J₀ = {j0} should be below {web}");
    assert!(!p.may_reach_web(&s));
    // The least ω for this start lies above the paper's whole range, and there J₀ = J_web.
    let least = p.least_omega_to_reach_web(&s);
    assert!(least > paper::WHIRL_OMEGA_RANGE.1, "least ω {least}");
    let there = WhirlParams { omega: least, ..p };
    assert!((there.initial_jacobi(&s) - there.web_plane_jacobi()).abs() < 1e-12);
    // At rest below the pivot the threshold is √(2g/(ℓ + 2b)).
    let rest = start([0.0, 0.0, 0.0, 0.0]);
    let expected = (2.0 * p.gravity / (p.leg_length + 2.0 * p.pivot_radius)).sqrt();
    assert!((p.least_omega_to_reach_web(&rest) - expected).abs() < 1e-12);
    // The height bound lies below the web plane and above the run's highest point.
    let theta_max = p.highest_reachable_theta(j0).unwrap();
    assert!(theta_max < PI / 2.0);
    let run = whirl::solve(&p, &s, 20.0, &tight(), Formulation::Cartesian);
    let reached = run
        .samples
        .iter()
        .map(|s| s.theta())
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        reached <= theta_max,
        "θ reached {reached} > bound {theta_max}"
    );
}

#[test]
fn starts_the_jacobi_bound_excludes_never_reach_the_web_plane() {
    let settings = OdeSettings {
        rtol: 1e-10,
        atol: 1e-12,
        ..OdeSettings::default()
    };
    let (mut excluded, mut allowed) = (0, 0);
    for omega in [5.0, 9.0, 13.0] {
        let p = WhirlParams::paper(omega);
        for theta in [0.02, 0.4, 0.8, 1.2] {
            for theta_dot in [0.0, 2.5, 5.0] {
                for zeta in [0.0, PI / 2.0, PI, -PI / 2.0] {
                    let s = WhirlInitial {
                        theta,
                        theta_dot,
                        zeta,
                        zeta_dot: 0.0,
                    };
                    let run = whirl::solve(&p, &s, 20.0, &settings, Formulation::Cartesian);
                    let theta_max = p.highest_reachable_theta(p.initial_jacobi(&s)).unwrap();
                    let reached = run
                        .samples
                        .iter()
                        .map(|s| s.theta())
                        .fold(f64::NEG_INFINITY, f64::max);
                    // Every run respects its height bound (to the solver's accuracy).
                    assert!(
                        reached <= theta_max + 1e-6,
                        "ω = {omega}, {s:?}: θ reached {reached} > bound {theta_max}"
                    );
                    let z_max = run
                        .samples
                        .iter()
                        .map(|s| s.position()[2])
                        .fold(f64::NEG_INFINITY, f64::max);
                    if p.may_reach_web(&s) {
                        allowed += 1;
                    } else {
                        excluded += 1;
                        assert!(theta_max < PI / 2.0);
                        assert!(z_max < 0.0, "ω = {omega}, {s:?}: excluded yet z = {z_max}");
                    }
                }
            }
        }
    }
    // Neither side of the bound is empty, so the test can fail both ways.
    assert!(
        excluded > 10 && allowed > 10,
        "{excluded} excluded, {allowed} allowed"
    );
}

#[test]
fn the_jacobi_bound_is_sharp() {
    // Start just below the web plane at ζ = 0 moving up, with J₀ a hair above or below
    // J_web: above, the body crosses z = 0 at once; below, it never does.
    let epsilon = 1e-3;
    let theta0 = PI / 2.0 - epsilon;
    for omega in [5.0, 9.0, 12.0, 13.0] {
        let p = WhirlParams::paper(omega);
        let web = p.web_plane_jacobi();
        let potential = p.jacobi(theta0, 0.0, 0.0, 0.0);
        for margin in [1e-2, 1e-3, 1e-4] {
            for side in [1.0, -1.0] {
                let target = web + side * margin * web.abs();
                if target <= potential {
                    continue; // no state at θ₀ has that J
                }
                let theta_dot = (2.0 * (target - potential)).sqrt() / p.leg_length;
                let s = WhirlInitial {
                    theta: theta0,
                    theta_dot,
                    zeta: 0.0,
                    zeta_dot: 0.0,
                };
                assert!((p.initial_jacobi(&s) - target).abs() < 1e-12);
                assert_eq!(p.may_reach_web(&s), side > 0.0);
                // Fine samples: above the bound the body rises only micrometres over z = 0,
                // for under a millisecond.
                let fine = OdeSettings {
                    sample_dt: 1e-5,
                    ..tight()
                };
                let t_end = if side > 0.0 { 0.05 } else { 2.0 };
                let run = whirl::solve(&p, &s, t_end, &fine, Formulation::Cartesian);
                let z_max = run
                    .samples
                    .iter()
                    .map(|s| s.position()[2])
                    .fold(f64::NEG_INFINITY, f64::max);
                if side > 0.0 {
                    assert!(z_max > 0.0, "ω = {omega}, +{margin}: z only {z_max}");
                } else {
                    assert!(z_max < 0.0, "ω = {omega}, −{margin}: z reached {z_max}");
                }
            }
        }
    }
}
