//! Engine vs ODE on the whirl (§3.2, Figure 4): the rapier spherical joint and kinematic
//! pivot against the Cartesian ODE, and the web sensor. Tolerances from
//! `examples/convergence.rs` (docs/validation.md).

use std::path::Path;
use webdyn::analysis;
use webdyn::engine::{EngineSettings, defaults, whirl};
use webdyn::model::whirl::{self as model, Formulation, WhirlInitial, WhirlParams};
use webdyn::ode::OdeSettings;
use webdyn::scene::{self, Overrides, WhirlScene};
use webdyn::trajectory::{Trajectory, WhirlSample};

fn load(file: &str) -> WhirlScene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(file);
    scene::load_whirl(Some(&path), &Overrides::default()).unwrap()
}

fn reference(params: &WhirlParams, initial: &WhirlInitial, t_end: f64) -> Trajectory<WhirlSample> {
    let settings = OdeSettings {
        rtol: 1e-12,
        atol: 1e-14,
        ..OdeSettings::default()
    };
    model::solve(params, initial, t_end, &settings, Formulation::Cartesian)
}

fn error(scene: &WhirlScene, t_end: f64, dt: f64) -> f64 {
    let ode = reference(&scene.params, &scene.initial, t_end);
    let e = whirl::run(
        &scene.params,
        &scene.initial,
        t_end,
        1e-3,
        &EngineSettings::new(dt),
    );
    assert_eq!(e.trajectory.samples.len(), ode.samples.len());
    analysis::agreement(&ode, &e.trajectory).max_position_error
}

#[test]
fn figure_4a_engine_stays_within_10_micrometres_of_the_ode_for_20_s() {
    let scene = load("fig4a.toml");
    let e = error(&scene, 20.0, defaults::WHIRL_DT);
    // Required: 10 µm; measured 2.3e-7 m at the default step.
    assert!(e < 10e-6, "Figure 4a error {e:e} m");
    assert!(e < 1e-6, "Figure 4a error {e:e} m (study: 2.3e-7 m)");
}

#[test]
fn figure_4b_and_4c_engine_track_the_ode_for_20_s() {
    // 4c is the most sensitive (nearby orbits separate), so its bound is larger.
    for (file, bound) in [("fig4b.toml", 1.5e-6), ("fig4c.toml", 1e-4)] {
        let scene = load(file);
        let e = error(&scene, 20.0, defaults::WHIRL_DT);
        assert!(e < bound, "{file}: error {e:e} m");
    }
}

#[test]
fn halving_the_engine_step_at_least_halves_the_whirl_error() {
    // Fixed horizons short enough that the error is still in its asymptotic regime
    // (20 s for 4a; 4b and 4c separate from nearby orbits later on).
    for (file, horizon) in [
        ("fig4a.toml", 20.0),
        ("fig4b.toml", 5.0),
        ("fig4c.toml", 2.0),
    ] {
        let scene = load(file);
        let errors: Vec<f64> = [1e-3, 5e-4, 2.5e-4]
            .iter()
            .map(|&dt| error(&scene, horizon, dt))
            .collect();
        for w in errors.windows(2) {
            assert!(w[1] <= 0.5 * w[0], "{file}: errors {errors:?} do not halve");
        }
    }
}

#[test]
fn the_leg_joint_keeps_its_length() {
    let scene = load("fig4c.toml");
    let e = whirl::run(
        &scene.params,
        &scene.initial,
        20.0,
        1e-3,
        &EngineSettings::new(defaults::WHIRL_DT),
    );
    // Measured 4.2e-7 m at the default step for 4c (O(dt²)).
    let leg_error = e.stats.constraint_drift.expect("the leg joint is measured");
    assert!(leg_error < 2e-6, "leg drift {leg_error:e} m");
}

#[test]
fn web_sensor_reports_each_passage_above_the_web_plane() {
    // A swing started nearly horizontal with a push upwards carries the body above z = 0.
    let params = WhirlParams::paper(9.0);
    let initial = WhirlInitial {
        theta: 1.3,
        theta_dot: 14.0,
        zeta: 0.0,
        zeta_dot: 0.0,
    };
    let t_end = 3.0;
    let e = whirl::run(
        &params,
        &initial,
        t_end,
        1e-3,
        &EngineSettings::new(defaults::WHIRL_DT),
    );
    let ode = reference(&params, &initial, t_end);
    // Passages above z = 0 in the ODE's samples: (first sample above, first sample below).
    let mut passages = Vec::new();
    let mut start = None;
    for s in &ode.samples {
        match (s.position()[2] > 0.0, start) {
            (true, None) => start = Some(s.t),
            (false, Some(t0)) => {
                passages.push((t0, s.t));
                start = None;
            }
            _ => {}
        }
    }
    assert!(
        !passages.is_empty(),
        "this start should reach the web plane"
    );
    let contacts = e.contacts();
    assert_eq!(
        contacts.len(),
        passages.len(),
        "{:?} vs {passages:?}",
        contacts
    );
    for (c, (t0, t1)) in contacts.iter().zip(&passages) {
        // The contact starts within the sample interval before the ODE's first sample above.
        assert!(
            c.start > t0 - 1e-3 - 1e-6 && c.start <= t0 + 1e-6,
            "{c:?} vs {t0}"
        );
        let end = c.end.expect("the body comes back down");
        assert!(end > t1 - 1e-3 - 1e-6 && end <= t1 + 1e-6, "{c:?} vs {t1}");
        assert!(c.max_height > 0.0, "{c:?}");
    }
}
