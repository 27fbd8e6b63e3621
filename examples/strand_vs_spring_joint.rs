//! Which strand tracks the ODE better at the same step: webdyn's [`Strand`] (the pull
//! k{ℓ − ℓ₀}₊ applied as an external force before each step, leapfrog start) or rapier's
//! own `SpringJoint` (rest length ℓ₀, stiffness k, no damping), switched off whenever the
//! strand is slack. Figure 5a/5b (three strands), position error over the first second
//! and energy drift over 3 s, against the ODE.
//!
//! Run: `cargo run --release --example strand_vs_spring_joint`.
//!
//! [`Strand`]: webdyn::engine::strand::Strand

use rapier3d_f64::math::Vector;
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::prelude::{
    IntegrationParameters, LockedAxes, PhysicsWorld, RigidBodyBuilder, SpringJointBuilder,
};
use webdyn::analysis;
use webdyn::engine::{EngineSettings, vibrate};
use webdyn::model::vibrate::{self as model, StrandWeb, VibrateInitial, Web};
use webdyn::ode::OdeSettings;
use webdyn::trajectory::{RunEnd, Solver, Trajectory, VibrateSample};

/// Figure 5 with rapier spring joints instead of strands.
fn spring_joint_run(
    web: &StrandWeb,
    ic: &VibrateInitial,
    t_end: f64,
    dt: f64,
) -> Trajectory<VibrateSample> {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters = IntegrationParameters {
        dt,
        num_solver_iterations: 1,
        num_internal_stabilization_iterations: 0,
        normalized_max_linear_velocity: f64::MAX,
        max_ccd_substeps: 0,
        ..IntegrationParameters::default()
    };
    let m = web.mass;
    let body = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(ic.x, ic.y, 0.0))
            .linvel(Vector::new(ic.vx, ic.vy, 0.0))
            .locked_axes(LockedAxes::TRANSLATION_LOCKED_Z | LockedAxes::ROTATION_LOCKED)
            .additional_mass_properties(MassProperties::new(Vector::ZERO, m, Vector::splat(1e-9)))
            .can_sleep(false),
    );
    let joints: Vec<_> = web
        .anchors
        .iter()
        .enumerate()
        .map(|(j, &[zx, zy])| {
            let frame =
                world.insert_body(RigidBodyBuilder::fixed().translation(Vector::new(zx, zy, 0.0)));
            world.insert_impulse_joint(
                frame,
                body,
                SpringJointBuilder::new(web.natural_length, web.stiffness[j], 0.0),
            )
        })
        .collect();
    let per_sample = (1e-3 / dt).round() as usize;
    let mut samples = Vec::new();
    let count = (t_end / 1e-3).round() as usize + 1;
    for k in 0..count {
        if k > 0 {
            for _ in 0..per_sample {
                // The spring pushes as well as pulls: switch it off while slack (eq. 2).
                let p = world.bodies[body].translation();
                for (j, handle) in joints.iter().enumerate() {
                    let taut = web.strand_length(j, p.x, p.y) > web.natural_length;
                    if let Some(joint) = world.impulse_joints.get_mut(*handle, true) {
                        joint.data.set_enabled(taut);
                    }
                }
                world.step();
            }
        }
        let b = &world.bodies[body];
        let (p, v) = (b.translation(), b.linvel());
        samples.push(VibrateSample {
            t: k as f64 * 1e-3,
            x: p.x,
            y: p.y,
            vx: v.x,
            vy: v.y,
            taut: web.taut_count(p.x, p.y) as f64,
        });
    }
    Trajectory {
        solver: Solver::Engine,
        sample_dt: 1e-3,
        samples,
        end: RunEnd::Completed,
    }
}

fn main() {
    let web = StrandWeb::paper();
    let reference = OdeSettings {
        rtol: 1e-12,
        atol: 1e-14,
        ..OdeSettings::default()
    };
    println!(
        "| scene | dt (s) | Strand: error over 1 s (m) | SpringJoint: error over 1 s (m) | Strand: energy drift over 3 s | SpringJoint: energy drift over 3 s |"
    );
    println!("| --- | --- | --- | --- | --- | --- |");
    for (name, ic) in [
        ("5a", VibrateInitial::figure_5a()),
        ("5b", VibrateInitial::figure_5b()),
    ] {
        let ode = model::solve(&Web::Strands(web.clone()), &ic, 3.0, &reference);
        for dt in [1e-3, 2.5e-4, 6.25e-5] {
            let strand = vibrate::run(&web, &ic, 3.0, 1e-3, &EngineSettings::new(dt)).trajectory;
            let spring = spring_joint_run(&web, &ic, 3.0, dt);
            let first = |t: &Trajectory<VibrateSample>| Trajectory {
                samples: t.samples[..1001].to_vec(),
                ..t.clone()
            };
            let drift = |t: &Trajectory<VibrateSample>| {
                let e: Vec<f64> = t
                    .samples
                    .iter()
                    .map(|s| web.energy(s.x, s.y, s.vx, s.vy))
                    .collect();
                analysis::drift(&e) / e[0]
            };
            println!(
                "| {name} | {dt:.3e} | {:.2e} | {:.2e} | {:.2e} | {:.2e} |",
                analysis::agreement(&first(&ode), &first(&strand)).max_position_error,
                analysis::agreement(&first(&ode), &first(&spring)).max_position_error,
                drift(&strand),
                drift(&spring)
            );
        }
    }
}
