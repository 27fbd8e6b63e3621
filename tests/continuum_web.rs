//! Appendix A, infinitely many strings: the closed form (41)/(43), direct quadrature of
//! (22) and N-string sums agree; the small-r law; motion in the continuum web.

use webdyn::analysis;
use webdyn::model::continuum::{ContinuumWeb, ForceEvaluation};
use webdyn::model::vibrate::{self, VibrateInitial, Web};
use webdyn::ode::OdeSettings;

fn tight() -> OdeSettings {
    OdeSettings {
        rtol: 1e-12,
        atol: 1e-14,
        ..OdeSettings::default()
    }
}

const RADII: [f64; 9] = [1e-4, 0.005, 0.02, 0.0299, 0.0301, 0.05, 0.1, 0.15, 0.19];

#[test]
fn closed_form_agrees_with_quadrature_of_eq_22_taut_and_partly_slack() {
    let web = ContinuumWeb::paper();
    for r in RADII {
        // The closed form itself: `radial_force` leaves it for the quadrature where its
        // rounding error estimate is above CLOSED_FORM_MAX_ERROR (here r = 1e-4).
        let closed = web.radial_force_closed_form(r);
        let quadrature = web.radial_force(r, ForceEvaluation::Quadrature);
        assert!(closed < 0.0, "the force points to the centre at r = {r}");
        assert!(
            (closed / quadrature - 1.0).abs() < 1e-9,
            "r = {r}: closed form {closed}, quadrature {quadrature}"
        );
    }
}

#[test]
fn n_string_sums_converge_to_the_continuum_as_n_grows() {
    let web = ContinuumWeb::paper();
    for r in RADII {
        let continuum = web.radial_force(r, ForceEvaluation::Quadrature);
        let errors: Vec<f64> = [16, 64, 256, 1024, 4096]
            .iter()
            .map(|&n| (web.radial_force_strings(r, n) / continuum - 1.0).abs())
            .collect();
        // With all strands taut the sum is a trapezoidal rule of a smooth periodic integrand
        // and converges fast; across a slack edge the integrand has a kink and the error
        // wanders with where the edge falls between strands, so only the trend is checked.
        assert!(
            errors[4] < 1e-5 && (errors[4] < errors[0] / 100.0 || errors[0] < 1e-12),
            "r = {r}: {errors:?}"
        );
    }
}

#[test]
fn small_r_law_is_2_pi_k_times_1_minus_l0_over_2p() {
    let web = ContinuumWeb::paper();
    let r = 1e-5;
    let stiffness = -web.radial_force(r, ForceEvaluation::ClosedForm) / r;
    assert!(
        (stiffness / web.small_r_stiffness() - 1.0).abs() < 1e-3,
        "{stiffness} vs {}",
        web.small_r_stiffness()
    );
    // Eq. (37)'s A (the printed formula, written out here) is that stiffness over m; eq.
    // (44) as printed is not (docs/paper-notes.md).
    let p = web.hoop_radius();
    let a_37 = 2.0 * std::f64::consts::PI * web.stiffness / web.mass
        * (1.0 - web.natural_length / (2.0 * p));
    assert!((stiffness / web.mass / a_37 - 1.0).abs() < 1e-3);
    assert!((web.paper_small_r_stiffness() / stiffness - 1.0).abs() > 0.1);
    // The same law measured on N discrete strands of stiffness 2πk/N (eq. 15), independent
    // of the elliptic closed form.
    let strings = -web.radial_force_strings(r, 256) / r;
    assert!(
        (strings / web.small_r_stiffness() - 1.0).abs() < 1e-3,
        "{strings} vs {}",
        web.small_r_stiffness()
    );
}

#[test]
fn taut_fraction_drops_below_one_beyond_r_equal_a() {
    let web = ContinuumWeb::paper();
    assert_eq!(web.taut_fraction(0.02), 1.0);
    assert_eq!(web.taut_fraction(web.stretch), 1.0);
    let f = web.taut_fraction(0.05);
    assert!(f < 1.0 && f > 0.0);
    // The slack arc's edge is where the strand length equals ℓ₀ (eq. 21).
    let psi = web.slack_angle(0.05);
    let p = web.hoop_radius();
    assert!(
        ((p * p + 0.05f64.powi(2) - 2.0 * p * 0.05 * psi.cos()).sqrt() - web.natural_length).abs()
            < 1e-12
    );
}

#[test]
fn small_oscillations_through_the_centre_have_frequency_sqrt_a_over_2_pi() {
    let web = ContinuumWeb::paper();
    let run = vibrate::solve(
        &Web::Continuum(web),
        &VibrateInitial {
            x: 1e-4,
            vx: 0.0,
            y: 0.0,
            vy: 0.0,
        },
        1.0,
        &tight(),
    );
    let points = analysis::turning_points(
        &run.times(),
        &run.column("x").unwrap(),
        &run.column("vx").unwrap(),
    );
    let measured = analysis::frequency(&points).unwrap();
    let expected = web.small_r_rate().sqrt() / std::f64::consts::TAU;
    assert!(
        (measured / expected - 1.0).abs() < 1e-3,
        "{measured} Hz vs √A/2π = {expected} Hz"
    );
}

#[test]
fn radial_oscillation_about_a_circular_orbit_has_frequency_sqrt_a_over_pi() {
    // Eq. (38): V(r) = ½Ar² + H²/(2r²) has V''(r*) = 4A, so the radial frequency is
    // √(4A)/2π = √A/π — not the paper's √(2A)/2π (docs/paper-notes.md).
    let web = ContinuumWeb::paper();
    let a = web.small_r_rate();
    let r0 = 0.002;
    let speed = r0 * a.sqrt(); // circular at r0 in the linear force
    let initial = VibrateInitial {
        x: r0 * 1.02,
        vx: 0.0,
        y: 0.0,
        vy: speed,
    };
    let run = vibrate::solve(&Web::Continuum(web), &initial, 1.0, &tight());
    let r: Vec<f64> = run.samples.iter().map(|s| s.x.hypot(s.y)).collect();
    let rdot: Vec<f64> = run
        .samples
        .iter()
        .map(|s| (s.x * s.vx + s.y * s.vy) / s.x.hypot(s.y))
        .collect();
    let measured = analysis::frequency(&analysis::turning_points(&run.times(), &r, &rdot)).unwrap();
    assert!(
        (measured / web.radial_frequency() - 1.0).abs() < 0.01,
        "{measured} Hz vs √A/π = {} Hz",
        web.radial_frequency()
    );
    assert!((measured / ((2.0 * a).sqrt() / std::f64::consts::TAU) - 1.0).abs() > 0.3);
}

#[test]
fn angular_momentum_and_energy_are_conserved_in_the_central_force() {
    let web = ContinuumWeb::paper();
    let initial = VibrateInitial {
        x: 0.04,
        vx: 0.0,
        y: 0.0,
        vy: 0.8,
    };
    let run = vibrate::solve(&Web::Continuum(web), &initial, 3.0, &tight());
    let momentum: Vec<f64> = run
        .samples
        .iter()
        .map(|s| s.x * s.vy - s.y * s.vx)
        .collect();
    let energy: Vec<f64> = run
        .samples
        .iter()
        .map(|s| Web::Continuum(web).energy(s.x, s.y, s.vx, s.vy))
        .collect();
    assert!(analysis::drift(&momentum) / momentum[0].abs() < 1e-10);
    assert!(
        analysis::drift(&energy) / energy[0] < 1e-9,
        "{}",
        analysis::drift(&energy) / energy[0]
    );
    // It starts beyond r = a: part of the hoop goes slack.
    assert!(run.samples.iter().any(|s| s.taut < 1.0));
}

/// A hoop far larger than the body (issue 13, fuzz seed 13 case 941: ℓ₀ ≥ 10⁶ m crawled):
/// the force must still be the physics, not rounding noise. As ℓ₀ → ∞ every strand is
/// parallel to its hoop radius, its stretch is a − r cos θ and eq. (22) becomes
/// F = 2k ∫_ψ^π (a cos θ − r cos² θ) dθ = −2k (a sin ψ + r((π − ψ)/2 − sin 2ψ/4)), with
/// cos ψ = a/r where part of the hoop is slack (ψ = 0, F = −πkr, while r ≤ a). The
/// corrections are of order r/ℓ₀ (4·10⁻¹¹ at ℓ₀ = 10⁹ m). The closed form alone loses
/// (p/r)² ε of its digits (all of them here); eq. (21)'s p² − ℓ₀² kept none at 10¹⁸ m.
#[test]
fn a_hoop_far_larger_than_the_body_gives_the_parallel_strand_limit() {
    for natural_length in [1e9, 1e12, 1e18] {
        let web = ContinuumWeb {
            natural_length,
            ..ContinuumWeb::paper()
        };
        let (a, k) = (web.stretch, web.stiffness);
        for r in [0.005, 0.02, 0.04, 0.1] {
            let psi = if r <= a { 0.0 } else { (a / r).acos() };
            let limit = -2.0
                * k
                * (a * psi.sin()
                    + r * ((std::f64::consts::PI - psi) / 2.0 - (2.0 * psi).sin() / 4.0));
            assert!(
                (web.slack_angle(r) - psi).abs() < 1e-9,
                "ℓ₀ = {natural_length}, r = {r}: ψ = {} against {psi}",
                web.slack_angle(r)
            );
            let force = web.radial_force(r, ForceEvaluation::ClosedForm);
            assert!(
                (force / limit - 1.0).abs() < 1e-9,
                "ℓ₀ = {natural_length}, r = {r}: F = {force} against the limit {limit}"
            );
        }
    }
}
