//! §2.2/§3.1, the shaking model: every quantitative statement of the paper, each checked
//! against an expectation computed from the model (linearisation, symmetry, quadrature of
//! the energy integral), not against numbers copied from a run.

use webdyn::analysis;
use webdyn::model::shake::{self, ShakeInitial, ShakeParams, Strategy};
use webdyn::ode::OdeSettings;
use webdyn::trajectory::RunEnd;

/// Tight settings for the claims checked to 1e-9 and better (docs/validation.md: at
/// rtol 1e-12 positions are good to ~1e-13 m).
fn tight() -> OdeSettings {
    OdeSettings {
        rtol: 1e-12,
        atol: 1e-14,
        ..OdeSettings::default()
    }
}

fn figure2() -> (ShakeParams, ShakeInitial) {
    (
        ShakeParams::paper(),
        ShakeInitial {
            x: 0.001,
            vx: 0.0,
            phi: 0.0,
        },
    )
}

#[test]
fn small_amplitude_frequency_matches_the_linearisation_of_eq_9() {
    // A constant posture (φ₊ = φ₋) and a 0.1 mm swing: a linear oscillator.
    for phi_deg in [0.0f64, 30.0] {
        let phi = phi_deg.to_radians();
        let params = ShakeParams {
            phi_plus: phi,
            phi_minus: phi,
            ..ShakeParams::paper()
        };
        let start = params.swing_centre(phi) + 1e-4;
        let run = shake::solve(
            &params,
            &ShakeInitial {
                x: start,
                vx: 0.0,
                phi,
            },
            2.0,
            &tight(),
        );
        let t = run.trajectory.times();
        let x = run.trajectory.column("x").unwrap();
        let v = run.trajectory.column("vx").unwrap();
        let measured = analysis::frequency(&analysis::turning_points(&t, &x, &v)).unwrap();
        let expected = params.small_amplitude_frequency(phi);
        assert!(
            (measured / expected - 1.0).abs() < 1e-5,
            "φ = {phi_deg}°: measured {measured} Hz, linearisation {expected} Hz"
        );
    }
}

#[test]
fn eq_24_is_the_short_leg_limit_of_the_exact_frequency() {
    let mut params = ShakeParams::paper();
    params.leg_length = 1e-6;
    let exact = params.small_amplitude_frequency(0.0);
    assert!((exact / params.paper_frequency() - 1.0).abs() < 1e-5);
    // With the paper's h = 25 mm, eq. (24) overestimates by several per cent.
    let paper = ShakeParams::paper();
    let overestimate = paper.paper_frequency() / paper.small_amplitude_frequency(0.0) - 1.0;
    assert!(
        overestimate > 0.05,
        "eq. (24) vs exact at h = 25 mm: {overestimate}"
    );
}

#[test]
fn eq_28_gives_about_8_5_hz_for_the_papers_parameters() {
    // With ℓ₀ = z₀/2, eq. (24) reduces to (1/2π)√(k/m) = 15/√π.
    let p = ShakeParams::paper();
    let reduced = (p.stiffness / p.mass).sqrt() / std::f64::consts::TAU;
    assert!((p.paper_frequency() - reduced).abs() < 1e-12);
    assert!((reduced - 15.0 / std::f64::consts::PI.sqrt()).abs() < 1e-12);
    assert!((reduced - 8.5).abs() < 0.05);
}

#[test]
fn amplitude_grows_by_2h_sin_phi_each_cycle() {
    let (params, initial) = figure2();
    let run = shake::solve(&params, &initial, 1.0, &tight());
    let maxima: Vec<f64> = run
        .switches
        .iter()
        .filter(|s| s.phi_after == params.phi_minus)
        .map(|s| s.x)
        .collect();
    assert!(maxima.len() >= 6, "{} maxima", maxima.len());
    let gain = params.amplitude_change_per_cycle();
    assert!(
        (gain - 2.0 * params.leg_length * params.phi_plus.sin()).abs() < 1e-15,
        "eq. (29) with φ₋ = 0"
    );
    let mut previous = initial.x;
    for m in maxima {
        assert!(
            (m - previous - gain).abs() < 1e-12,
            "maximum {m}, previous {previous}, gain {gain}"
        );
        previous = m;
    }
}

#[test]
fn each_swing_is_symmetric_about_h_sin_phi() {
    let (params, initial) = figure2();
    let run = shake::solve(&params, &initial, 0.5, &tight());
    let mut from = initial.x;
    for s in &run.switches {
        let mirror = 2.0 * params.swing_centre(s.phi_before) - from;
        assert!(
            (s.x - mirror).abs() < 1e-12,
            "turning point {} vs mirror image {mirror}",
            s.x
        );
        from = s.x;
    }
}

#[test]
fn figure_2_grows_from_1_mm_to_10_cm_in_four_oscillations_in_under_half_a_second() {
    let (params, initial) = figure2();
    let run = shake::solve(&params, &initial, 0.6, &tight());
    let maxima: Vec<_> = run
        .switches
        .iter()
        .filter(|s| s.phi_after == params.phi_minus)
        .collect();
    let fourth = maxima[3];
    // Amplitude: x0 + 4 ΔA, about 10 cm.
    assert!((fourth.x - (initial.x + 4.0 * params.amplitude_change_per_cycle())).abs() < 1e-12);
    assert!((fourth.x - 0.1).abs() < 0.002, "{}", fourth.x);
    // Time: the sum of the eight swing durations from the quadrature of (10).
    let mut from = initial.x;
    let mut expected_time = 0.0;
    for s in run.switches.iter().take(8) {
        expected_time += params.swing_duration(s.phi_before, from);
        from = 2.0 * params.swing_centre(s.phi_before) - from;
    }
    assert!(
        (fourth.t - expected_time).abs() < 1e-9,
        "ODE {} s, quadrature {expected_time} s",
        fourth.t
    );
    assert!(fourth.t < 0.5, "just under half a second: {}", fourth.t);
    // Frequency over the growth: the paper reports 8.03 Hz; the model gives 4/t.
    let frequency = 4.0 / fourth.t;
    assert!(
        (frequency / 8.03 - 1.0).abs() < 0.01,
        "{frequency} Hz vs the paper's 8.03 Hz"
    );
    // The same from the samples alone (what the engine is held to). The acceleration jumps
    // at a switch, so the linear interpolation of ẋ across it is good to a small fraction of
    // sample_dt (1 ms), not to the solver's accuracy.
    let t = run.trajectory.times();
    let points = analysis::turning_points(
        &t,
        &run.trajectory.column("x").unwrap(),
        &run.trajectory.column("vx").unwrap(),
    );
    let fourth_max = points.iter().filter(|p| p.maximum).nth(3).unwrap();
    assert!(
        (fourth_max.t - fourth.t).abs() < 1e-4 && (fourth_max.value - fourth.x).abs() < 1e-6,
        "{:?} vs {:?}",
        fourth_max,
        fourth
    );
}

#[test]
fn energy_10_is_conserved_within_each_swing() {
    let (params, initial) = figure2();
    let run = shake::solve(&params, &initial, 0.5, &tight());
    let drift = shake::energy_drift_within_swings(&params, &run.trajectory);
    assert!(drift < 1e-11, "relative drift {drift}");
    // …and it changes at the switches: pumping does work on the web.
    let first = run.switches[1];
    let before = params.energy(first.x, 0.0, first.phi_before);
    let after = params.energy(first.x, 0.0, first.phi_after);
    assert!((after - before).abs() > 1e-5 * before);
}

#[test]
fn damping_strategy_halts_in_finite_time_between_0_and_h_sin_phi_plus() {
    let params = ShakeParams {
        strategy: Strategy::Damp,
        ..ShakeParams::paper()
    };
    let initial = ShakeInitial {
        x: 0.09,
        vx: 0.0,
        phi: params.phi_plus,
    };
    let run = shake::solve(&params, &initial, 1.0, &tight());
    let RunEnd::Halted { t, position } = run.trajectory.end else {
        panic!("no halt: {:?}", run.trajectory.end)
    };
    let limit = params.leg_length * params.phi_plus.sin();
    assert!(
        position > 0.0 && position < limit,
        "halt at {position}, expected in (0, {limit})"
    );
    // The swing map (each swing mirrors about h sin φ) predicts where and when it stops.
    let (mut x, mut direction, mut time) = (initial.x, -1.0, 0.0);
    while let Some(d) = params.departure(x, -direction) {
        direction = d;
        let phi = params.posture(direction);
        time += params.swing_duration(phi, x);
        x = 2.0 * params.swing_centre(phi) - x;
    }
    assert!(
        (position - x).abs() < 1e-12,
        "ODE halts at {position}, swing map at {x}"
    );
    assert!(
        (t - time).abs() < 1e-9,
        "ODE halts at t = {t}, quadrature {time}"
    );
    // After the halt the body rests (no chattering), up to the end of the run.
    let after: Vec<_> = run.trajectory.samples.iter().filter(|s| s.t > t).collect();
    assert!(!after.is_empty() && after.iter().all(|s| s.vx == 0.0 && s.x == position));
    assert!((run.trajectory.samples.last().unwrap().t - 1.0).abs() < 1e-9);
    // The resting posture balances the web there: h sin φ = x.
    assert!((params.force(position, after[0].phi)).abs() < 1e-12);
}

#[test]
fn damping_from_figure_2s_final_amplitude_retraces_the_pump() {
    // Time reversal: damping from 101 mm retraces Figure 2 back to its 1 mm start.
    let params = ShakeParams {
        strategy: Strategy::Damp,
        ..ShakeParams::paper()
    };
    let run = shake::solve(
        &params,
        &ShakeInitial {
            x: 0.101,
            vx: 0.0,
            phi: params.phi_plus,
        },
        1.0,
        &tight(),
    );
    let RunEnd::Halted { position, .. } = run.trajectory.end else {
        panic!("no halt")
    };
    assert!((position - 0.001).abs() < 1e-12, "{position}");
}

#[test]
fn samples_lie_on_the_fixed_grid() {
    let (params, initial) = figure2();
    let settings = OdeSettings {
        sample_dt: 0.001,
        ..OdeSettings::default()
    };
    let run = shake::solve(&params, &initial, 0.5, &settings);
    assert_eq!(run.trajectory.samples.len(), 501);
    for (k, s) in run.trajectory.samples.iter().enumerate() {
        assert!((s.t - k as f64 * 0.001).abs() < 1e-12);
    }
}
