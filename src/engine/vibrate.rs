//! In-plane vibration (§2.3, §3.3) as a rapier scene: the spider a rigid body confined to
//! the plane of the web (z locked, no rotation) on N strands to the web's frame points
//! (eq. 15). Gravity is off, as in the paper.
//!
//! Only webs of finitely many strands exist here: the continuum web of the appendix
//! (eq. 23) is a closed-form force, not strands, and stays ODE-only.

use super::strand::{StrandBuilder, StrandSet};
use super::{EngineSettings, EngineStats, Vector, sample_count};
use crate::model::vibrate::{StrandWeb, VibrateInitial};
use crate::trajectory::{RunEnd, Solver, Trajectory, VibrateSample};
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::prelude::{ColliderBuilder, LockedAxes, RigidBodyBuilder};

/// Radius of the spider's collider, m (it touches nothing; it is there to be drawn).
pub const BODY_RADIUS: f64 = 0.005;

/// An engine run of the vibrating spider.
#[derive(Debug, Clone)]
pub struct VibrateEngineRun {
    /// Samples at `sample_dt` (solver: engine).
    pub trajectory: Trajectory<VibrateSample>,
    /// Steps and step size.
    pub stats: EngineStats,
}

/// Run the vibrate scene on `web` from `initial` to `t_end`, sampling every `sample_dt`.
pub fn run(
    web: &StrandWeb,
    initial: &VibrateInitial,
    t_end: f64,
    sample_dt: f64,
    settings: &EngineSettings,
) -> VibrateEngineRun {
    let per_sample = settings.steps_per_sample(sample_dt);
    let dt = settings.effective_dt(sample_dt);
    let mut world = super::world([0.0; 3], dt, settings.substeps);
    let m = web.mass;
    let body = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(initial.x, initial.y, 0.0))
            .locked_axes(LockedAxes::TRANSLATION_LOCKED_Z | LockedAxes::ROTATION_LOCKED)
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                m,
                Vector::splat(0.4 * m * BODY_RADIUS * BODY_RADIUS),
            ))
            .can_sleep(false),
    );
    world.insert_collider(ColliderBuilder::ball(BODY_RADIUS).density(0.0), Some(body));
    let mut strands = StrandSet::new();
    for (j, &[zx, zy]) in web.anchors.iter().enumerate() {
        strands.insert(
            StrandBuilder::new(web.stiffness[j], web.natural_length)
                .world_anchor1([zx, zy, 0.0])
                .body_anchor2(body, [0.0; 3])
                .build(),
        );
    }
    let half = if settings.half_kick { 0.5 * dt } else { 0.0 };
    strands.apply(&mut world.bodies);
    // Leapfrog start (see engine::shake): v(−dt/2) = v(0) − (dt/2) F(X₀)/m.
    let f0 = world.bodies[body].user_force();
    world.bodies[body].set_linvel(
        Vector::new(initial.vx, initial.vy, 0.0) - f0 * (half / m),
        true,
    );

    let count = sample_count(t_end, sample_dt);
    let mut samples = Vec::with_capacity(count);
    samples.push(VibrateSample {
        t: 0.0,
        x: initial.x,
        y: initial.y,
        vx: initial.vx,
        vy: initial.vy,
        taut: strands.taut_count() as f64,
    });
    let mut steps = 0usize;
    let mut end = RunEnd::Completed;
    'run: for k in 1..count {
        if let Some(stopped) = super::interruption(k, sample_dt) {
            end = stopped;
            break 'run;
        }
        for _ in 0..per_sample {
            world.step();
            steps += 1;
            // Forces for the next step, measured where the body is now.
            strands.apply(&mut world.bodies);
            if !world.bodies[body].translation().is_finite() {
                end = RunEnd::Failed {
                    t: steps as f64 * dt,
                    reason: "the body's position became non-finite".into(),
                };
                break 'run;
            }
        }
        let b = &world.bodies[body];
        let (p, v) = (b.translation(), b.linvel() + b.user_force() * (half / m));
        samples.push(VibrateSample {
            t: k as f64 * sample_dt,
            x: p.x,
            y: p.y,
            vx: v.x,
            vy: v.y,
            taut: strands.taut_count() as f64,
        });
    }
    VibrateEngineRun {
        trajectory: Trajectory {
            solver: Solver::Engine,
            sample_dt,
            samples,
            end,
        },
        stats: EngineStats { steps, dt },
    }
}
