//! Runs shared by the recording tests: the default scenes, solved by the ODE.

#![allow(dead_code)]

use webdyn::model::{shake, vibrate, whirl};
use webdyn::scene::{self, Overrides, ShakeScene, VibrateScene, WhirlScene};
use webdyn::trajectory::{ShakeSample, Trajectory, VibrateSample, WhirlSample};

pub fn whirl_scene(t_end: f64) -> WhirlScene {
    let mut overrides = Overrides::default();
    overrides.number("run.t_end", "--t-end", Some(t_end));
    scene::load_whirl(None, &overrides).unwrap()
}

pub fn whirl_run(scene: &WhirlScene, rtol: f64) -> Trajectory<WhirlSample> {
    let mut settings = scene.run.ode();
    settings.rtol = rtol;
    whirl::solve(
        &scene.params,
        &scene.initial,
        scene.run.t_end,
        &settings,
        whirl::Formulation::Cartesian,
    )
}

pub fn shake_scene() -> ShakeScene {
    scene::load_shake(None, &Overrides::default()).unwrap()
}

pub fn shake_run(scene: &ShakeScene) -> Trajectory<ShakeSample> {
    shake::solve(
        &scene.params,
        &scene.initial,
        scene.run.t_end,
        &scene.run.ode(),
    )
    .trajectory
}

pub fn vibrate_scene() -> VibrateScene {
    scene::load_vibrate(None, &Overrides::default()).unwrap()
}

pub fn vibrate_run(scene: &VibrateScene) -> Trajectory<VibrateSample> {
    vibrate::solve(
        &scene.web,
        &scene.initial,
        scene.run.t_end,
        &scene.run.ode(),
    )
}

/// Nanoseconds of a simulated time, as the recorders write it.
pub fn nanos(t: f64) -> u64 {
    (t * 1e9).round() as u64
}
