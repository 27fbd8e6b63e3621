//! Engine vs ODE on the shake (§3.1, Figure 2), at the engine's default step. Tolerances
//! are about three times the errors measured by `examples/convergence.rs`
//! (docs/validation.md).

use std::path::Path;
use webdyn::analysis;
use webdyn::engine::{EngineSettings, defaults, shake};
use webdyn::model::shake as model;
use webdyn::ode::OdeSettings;
use webdyn::outcome::Outcome;
use webdyn::scene::{self, Overrides, ShakeScene};
use webdyn::trajectory::{RunEnd, ShakeSample, Trajectory};

fn load(file: &str) -> ShakeScene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(file);
    scene::load_shake(Some(&path), &Overrides::default()).unwrap()
}

fn reference(scene: &ShakeScene) -> model::ShakeRun {
    let settings = OdeSettings {
        rtol: 1e-12,
        atol: 1e-14,
        ..scene.run.ode()
    };
    model::solve(&scene.params, &scene.initial, scene.run.t_end, &settings)
}

fn engine(scene: &ShakeScene) -> Outcome<ShakeSample> {
    shake::run(
        &scene.params,
        &scene.initial,
        scene.run.t_end,
        scene.run.sample_dt,
        &EngineSettings::new(defaults::SHAKE_DT),
    )
}

fn turning_points(t: &Trajectory<ShakeSample>) -> Vec<analysis::TurningPoint> {
    let (time, x, v) = (t.times(), t.column("x").unwrap(), t.column("vx").unwrap());
    analysis::turning_points(&time, &x, &v)
}

#[test]
fn pumping_engine_amplitude_after_four_cycles_matches_the_ode() {
    let scene = load("fig2-pump.toml");
    let (ode, eng) = (reference(&scene), engine(&scene));
    let (mo, me) = (
        analysis::maxima(&turning_points(&ode.trajectory)),
        analysis::maxima(&turning_points(&eng.trajectory)),
    );
    assert_eq!(mo.len(), me.len(), "same number of maxima");
    assert!(mo.len() >= 4);
    let error = (me[3] - mo[3]).abs();
    // Required: within 0.1 mm; measured 4.8e-9 m at the default step.
    assert!(error < 1e-4, "4th maximum off by {error:e} m");
    assert!(
        error < 2e-8,
        "4th maximum off by {error:e} m (study: 4.8e-9 m)"
    );
}

#[test]
fn pumping_engine_adds_2h_sin_phi_each_cycle_like_the_ode() {
    let scene = load("fig2-pump.toml");
    let (ode, eng) = (reference(&scene), engine(&scene));
    let gains_ode = analysis::amplitude_per_cycle(&turning_points(&ode.trajectory));
    let gains_engine = analysis::amplitude_per_cycle(&turning_points(&eng.trajectory));
    let expected = scene.params.amplitude_change_per_cycle();
    assert_eq!(gains_ode.len(), gains_engine.len());
    for (go, ge) in gains_ode.iter().zip(&gains_engine) {
        assert!((ge - go).abs() < 2e-8, "engine gain {ge}, ODE gain {go}");
        // Both against eq. (29); maxima read from 1 ms samples carry ~4e-7 m of
        // interpolation error (the ODE's own is 4.0e-7 m), hence the looser bound.
        assert!(
            (ge - expected).abs() < 2e-6,
            "engine gain {ge}, eq. (29) {expected}"
        );
    }
}

#[test]
fn pumping_engine_frequency_and_trajectory_match_the_ode() {
    let scene = load("fig2-pump.toml");
    let (ode, eng) = (reference(&scene), engine(&scene));
    let fo = analysis::frequency(&turning_points(&ode.trajectory)).unwrap();
    let fe = analysis::frequency(&turning_points(&eng.trajectory)).unwrap();
    // Study: 5.7e-5 Hz at the default step (second order: the swings' period error).
    assert!((fe - fo).abs() < 2e-4, "frequency {fe} Hz vs ODE {fo} Hz");
    let a = analysis::agreement(&ode.trajectory, &eng.trajectory);
    assert_eq!(a.samples, ode.trajectory.samples.len());
    assert!(
        a.max_position_error < 5e-5,
        "position error {:e} m",
        a.max_position_error
    );
    assert_eq!(eng.switches().len(), ode.switches.len());
}

#[test]
fn damping_engine_halts_where_and_when_the_ode_does_and_holds_still() {
    let scene = load("fig2-damp.toml");
    let (ode, eng) = (reference(&scene), engine(&scene));
    let RunEnd::Halted {
        t: to,
        position: xo,
    } = ode.trajectory.end
    else {
        panic!("ODE did not halt: {:?}", ode.trajectory.end)
    };
    let RunEnd::Halted {
        t: te,
        position: xe,
    } = eng.trajectory.end
    else {
        panic!("engine did not halt: {:?}", eng.trajectory.end)
    };
    assert!((te - to).abs() < 1e-5, "halt time {te} vs {to}");
    assert!((xe - xo).abs() < 2e-9, "halt position {xe} vs {xo}");
    // The halt lies between x = 0 and h sin φ₊ (§3.1).
    assert!(xe > 0.0 && xe < scene.params.swing_centre(scene.params.phi_plus));
    // After the halt the body rests: every later sample is at the halt position.
    for s in eng.trajectory.samples.iter().filter(|s| s.t > te + 1e-3) {
        assert!(
            (s.x - xe).abs() < 1e-12 && s.vx == 0.0,
            "moved after the halt: {s:?}"
        );
    }
    let a = analysis::agreement(&ode.trajectory, &eng.trajectory);
    assert!(
        a.max_position_error < 1e-5,
        "position error {:e} m",
        a.max_position_error
    );
}

#[test]
fn web_damping_is_applied_by_the_engine_and_converges_at_second_order() {
    // Figure 2's pump with a viscous web, c = 1e-3 N·s/m (damping ratio ≈ 0.05), for 3 s.
    let mut scene = load("fig2-pump.toml");
    scene.params.damping = 1e-3;
    scene.run.t_end = 3.0;
    let ode = reference(&scene);
    let error = |dt: f64| {
        let e = shake::run(
            &scene.params,
            &scene.initial,
            scene.run.t_end,
            scene.run.sample_dt,
            &EngineSettings::new(dt),
        );
        analysis::agreement(&ode.trajectory, &e.trajectory).max_position_error
    };
    let (coarse, fine) = (error(defaults::SHAKE_DT), error(defaults::SHAKE_DT / 2.0));
    // Measured 9.6e-5 m at the default step and 2.4e-5 m at half of it (docs/validation.md).
    assert!(coarse < 3e-4, "engine vs ODE with damping: {coarse} m");
    assert!(
        fine <= coarse / 2.0,
        "halving the step: {coarse} → {fine} m"
    );
    // Damping takes effect: the pumped amplitude after 3 s is far below the undamped one.
    let undamped = scene.initial.x + 24.0 * scene.params.amplitude_change_per_cycle();
    let e = shake::run(
        &scene.params,
        &scene.initial,
        scene.run.t_end,
        scene.run.sample_dt,
        &EngineSettings::new(defaults::SHAKE_DT),
    );
    let reach = e.trajectory.samples.iter().map(|s| s.x).fold(0.0, f64::max);
    assert!(
        reach < 0.5 * undamped,
        "reached {reach} m with damping, {undamped} m without"
    );
}
