//! Engine vs ODE on the web in three dimensions (web3d), at the engine's default step:
//! §2.2's strand as a 3D web, the paper's three-string web passive, pumping and damping
//! into the Filippov sliding mode. Each tolerance is about three times the error measured
//! by `cargo run --release --example convergence -- web3d` at the default step
//! (docs/validation.md, "Web3d").

use webdyn::analysis;
use webdyn::engine::{EngineSettings, defaults, web3d};
use webdyn::model::web3d::{self as model, Web3dInitial, Web3dParams, Web3dStrategy};
use webdyn::ode::OdeSettings;
use webdyn::outcome::Outcome;
use webdyn::trajectory::{RunEnd, Trajectory, Web3dSample};

fn tight() -> OdeSettings {
    OdeSettings {
        rtol: 1e-12,
        atol: 1e-14,
        sample_dt: 1e-3,
        max_step: f64::INFINITY,
    }
}

fn at(position: [f64; 3]) -> Web3dInitial {
    Web3dInitial {
        position,
        velocity: [0.0; 3],
        phi: 0.0,
    }
}

/// §2.2's vertical strand as a web3d: two strands from (0, ±z₀, 0), eq. (25)–(27).
fn strand() -> Web3dParams {
    let paper = Web3dParams::paper();
    Web3dParams {
        anchors: vec![[0.0, 0.2, 0.0], [0.0, -0.2, 0.0]],
        stiffness: vec![paper.stiffness[0]; 2],
        natural_length: 0.1,
        ..paper
    }
}

fn both(
    params: &Web3dParams,
    initial: &Web3dInitial,
    t_end: f64,
) -> (model::Web3dRun, Outcome<Web3dSample>) {
    (
        model::solve(params, initial, t_end, &tight()),
        web3d::run(
            params,
            initial,
            t_end,
            1e-3,
            &EngineSettings::new(defaults::WEB3D_DT),
        ),
    )
}

fn error(ode: &Trajectory<Web3dSample>, engine: &Trajectory<Web3dSample>) -> f64 {
    let a = analysis::agreement(ode, engine);
    assert_eq!(a.samples, ode.samples.len(), "every sample compared");
    a.max_position_error
}

#[test]
fn pumping_the_single_strand_in_3d_follows_the_ode_switch_for_switch() {
    let (ode, engine) = both(&strand(), &at([0.0, 0.0, 0.001]), 0.5);
    let e = error(&ode.trajectory, &engine.trajectory);
    // Study: 1.43e-5 m at the default step (second order).
    assert!(e < 5e-5, "position error {e:e} m");
    assert_eq!(engine.switches().len(), ode.switches.len());
    for (a, b) in engine.switches().iter().zip(&ode.switches) {
        assert!((a.t - b.t).abs() < 1e-5, "switch at {} vs {}", a.t, b.t);
    }
    // The motion stays on the normal: the in-plane coordinates never move.
    assert!(
        engine
            .trajectory
            .samples
            .iter()
            .all(|s| s.position[0] == 0.0 && s.position[1] == 0.0)
    );
}

#[test]
fn the_passive_web_in_3d_follows_the_ode_and_keeps_its_energy() {
    let params = Web3dParams {
        strategy: Web3dStrategy::None,
        ..Web3dParams::paper()
    };
    let (ode, engine) = both(&params, &at([0.02, 0.05, 0.001]), 3.0);
    let e = error(&ode.trajectory, &engine.trajectory);
    // Study: 5.36e-5 m at the default step.
    assert!(e < 2e-4, "position error {e:e} m");
    let drift = model::energy_drift_within_swings(&params, &engine.trajectory);
    // Störmer–Verlet's bounded energy error; the slack/taut kinks make it O(dt²) too.
    assert!(drift < 1e-3, "engine energy drift {drift:e}");
}

#[test]
fn pumping_the_three_string_web_follows_the_ode() {
    let params = Web3dParams::paper();
    let (ode, engine) = both(&params, &at([0.02, 0.05, 0.001]), 1.0);
    let e = error(&ode.trajectory, &engine.trajectory);
    // Study: 3.11e-5 m at the default step.
    assert!(e < 1e-4, "position error {e:e} m");
    assert_eq!(engine.switches().len(), ode.switches.len());
}

#[test]
fn damping_into_the_sliding_mode_follows_the_ode() {
    let params = Web3dParams {
        strategy: Web3dStrategy::Damp,
        ..Web3dParams::paper()
    };
    let (ode, engine) = both(&params, &at([0.02, 0.05, 0.02]), 2.0);
    assert!(
        !ode.slides.is_empty(),
        "this start reaches a Filippov point with in-plane motion: the ODE slides"
    );
    let e = error(&ode.trajectory, &engine.trajectory);
    // Study: 4.47e-4 m at the default step; the engine's sliding mode (a projection onto
    // v_n = 0 once per step) converges irregularly, between first and second order.
    assert!(e < 1.5e-3, "position error {e:e} m");
    // While sliding, both hold the body at the same height with v_n = 0.
    let last = engine.trajectory.samples.last().unwrap();
    let reference = ode.trajectory.samples.last().unwrap();
    assert_eq!(last.velocity[2], 0.0);
    assert!((last.position[2] - reference.position[2]).abs() < 1e-3);
}

#[test]
fn damping_the_single_strand_in_3d_halts_where_the_ode_halts() {
    let params = Web3dParams {
        strategy: Web3dStrategy::Damp,
        ..strand()
    };
    let (ode, engine) = both(&params, &at([0.0, 0.0, 0.09]), 1.0);
    let (
        RunEnd::Halted {
            t: to,
            position: zo,
        },
        RunEnd::Halted {
            t: te,
            position: ze,
        },
    ) = (&ode.trajectory.end, &engine.trajectory.end)
    else {
        panic!(
            "both should halt: {:?} / {:?}",
            ode.trajectory.end, engine.trajectory.end
        )
    };
    // Measured 3.0e-6 s, as the shake engine's halt on the same geometry
    // (tests/engine_shake.rs: 2.9e-6 s); the place agrees to the printed 0.1 µm.
    assert!((te - to).abs() < 1e-5, "halt at {te} vs {to}");
    assert!((ze - zo).abs() < 1e-6, "halt at z = {ze} vs {zo}");
}
