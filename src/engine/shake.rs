//! The shake (§2.2, §3.1) as a rapier scene: the spider a rigid body free to move along x
//! only, two strands from the web anchors (0, ±z₀) to its leg tips, and a feedback
//! controller that senses the sign of the body's own velocity and changes the leg angle φ
//! at each turning point.
//!
//! Coordinates: x transverse to the web, z along the central vertical strand, y unused.
//! The legs are massless and move instantly (eq. 14), so changing φ only moves where the
//! strands attach to the body: the leg tips, at (x − h sin φ, ±h cos φ), which makes each
//! strand's length eq. (5). Gravity is off, as in the paper.

use super::strand::{StrandBuilder, StrandSet};
use super::{EngineSettings, EngineStats, Vector, sample_count};
use crate::model::shake::{ShakeInitial, ShakeParams, Switch};
use crate::trajectory::{RunEnd, ShakeSample, Solver, Trajectory};
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::prelude::{
    ColliderBuilder, LockedAxes, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle,
};

/// Radius of the spider's collider, m (it touches nothing; it is there to be drawn).
pub const BODY_RADIUS: f64 = 0.005;

/// An engine run of the shake.
#[derive(Debug, Clone)]
pub struct ShakeEngineRun {
    /// Samples at `sample_dt` (solver: engine).
    pub trajectory: Trajectory<ShakeSample>,
    /// Every turning point the controller sensed, with its switch of φ: time and position
    /// located within the step from the sensed velocity and force.
    pub switches: Vec<Switch>,
    /// Steps and step size.
    pub stats: EngineStats,
}

/// Body-local position of a leg tip with the legs at angle φ, m: upper (`side` = +1) or
/// lower (−1), horizontally h sin φ towards the web, vertically ±h cos φ (eqs. 4–5).
pub fn leg_tip(params: &ShakeParams, phi: f64, side: f64) -> [f64; 3] {
    let h = params.leg_length;
    [-h * phi.sin(), 0.0, side * h * phi.cos()]
}

/// Run the shake scene from `initial` to `t_end`, sampling every `sample_dt`.
pub fn run(
    params: &ShakeParams,
    initial: &ShakeInitial,
    t_end: f64,
    sample_dt: f64,
    settings: &EngineSettings,
) -> ShakeEngineRun {
    let per_sample = settings.steps_per_sample(sample_dt);
    let dt = settings.effective_dt(sample_dt);
    let mut world = super::world([0.0; 3], dt, settings.substeps);
    let m = params.mass;
    let body = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(initial.x, 0.0, 0.0))
            .linvel(Vector::new(initial.vx, 0.0, 0.0))
            .locked_axes(
                LockedAxes::TRANSLATION_LOCKED_Y
                    | LockedAxes::TRANSLATION_LOCKED_Z
                    | LockedAxes::ROTATION_LOCKED,
            )
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                m,
                Vector::splat(0.4 * m * BODY_RADIUS * BODY_RADIUS),
            ))
            .can_sleep(false),
    );
    world.insert_collider(ColliderBuilder::ball(BODY_RADIUS).density(0.0), Some(body));

    let mut direction = params.first_direction(initial);
    let mut halted: Option<(f64, f64)> = None;
    let mut phi = match direction {
        Some(d) => params.posture(d),
        None => params.rest_posture(initial.x),
    };
    let mut strands = StrandSet::new();
    for (side, z) in [(1.0, params.anchor_height), (-1.0, -params.anchor_height)] {
        strands.insert(
            StrandBuilder::new(params.stiffness, params.natural_length)
                .world_anchor1([0.0, 0.0, z])
                .body_anchor2(body, leg_tip(params, phi, side))
                .build(),
        );
    }
    let set_posture = |strands: &mut StrandSet, phi: f64| {
        strands.strands[0].set_local_anchor2(leg_tip(params, phi, 1.0));
        strands.strands[1].set_local_anchor2(leg_tip(params, phi, -1.0));
    };
    let half = if settings.half_kick { 0.5 * dt } else { 0.0 };
    // Force along x on the body, N, as the strands last measured it.
    let force = |w: &rapier3d_f64::prelude::PhysicsWorld| w.bodies[body].user_force().x;
    apply_forces(&mut world, &mut strands, body, [params.damping, half, m]);
    if direction.is_none() {
        halted = Some((0.0, initial.x));
        world.bodies[body].set_linvel(Vector::ZERO, true);
    } else {
        // Leapfrog start: rapier's step kicks, then drifts, so it is Störmer–Verlet when the
        // velocity it stores between steps is the half-step one, v(t − dt/2). Start from
        // v(−dt/2) = v(0) − (dt/2) F(x₀)/m; the first kick then gives v(dt/2).
        let f = force(&world);
        world.bodies[body].set_linvel(Vector::new(initial.vx - half * f / m, 0.0, 0.0), true);
    }

    let count = sample_count(t_end, sample_dt);
    let mut samples = Vec::with_capacity(count);
    samples.push(ShakeSample {
        t: 0.0,
        x: initial.x,
        vx: if halted.is_some() { 0.0 } else { initial.vx },
        phi,
    });
    let mut switches = Vec::new();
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
            let t = steps as f64 * dt;
            apply_forces(&mut world, &mut strands, body, [params.damping, half, m]);
            let b = &world.bodies[body];
            let x = b.translation().x;
            if !x.is_finite() {
                end = RunEnd::Failed {
                    t,
                    reason: "the body's position became non-finite".into(),
                };
                break 'run;
            }
            let Some(d) = direction else { continue };
            // The velocity at the step's end (the engine's is the mid-step one).
            let f_old = force(&world);
            let v = b.linvel().x + half * f_old / m;
            if v * d > 0.0 {
                continue;
            }
            // A turning point: the controller senses its velocity change sign, here at the
            // end of a step. It locates the turning point within the step from the velocity
            // and the force it had, t* = t − δ with δ = v m / F, and the switch takes effect
            // from t*: the state is corrected as if the new force had acted over the last δ
            // (x += ½Δa δ², v += Δa δ). Without this, switching late by up to one step shifts
            // every later swing in time — an O(dt) position error (docs/validation.md).
            let a_old = f_old / m;
            let delay = if a_old != 0.0 {
                (v / a_old).clamp(0.0, dt)
            } else {
                0.0
            };
            let t_turn = t - delay;
            let x_turn = x - v * delay + 0.5 * a_old * delay * delay;
            let next = params.departure(x_turn, d);
            let phi_after = match next {
                Some(next) => params.posture(next),
                None => params.rest_posture(x_turn),
            };
            if let Some(n) = next {
                switches.push(Switch {
                    t: t_turn,
                    x: x_turn,
                    phi_before: phi,
                    phi_after,
                });
                direction = Some(n);
            } else {
                // The Filippov pseudo-equilibrium: both postures push the body back onto
                // ẋ = 0. The spider holds the posture that balances the web at the turning
                // point (x = h sin φ), so the body rests there.
                halted = Some((t_turn, x_turn));
                direction = None;
            }
            phi = phi_after;
            set_posture(&mut strands, phi);
            let (x_new, v_new) = if next.is_some() {
                // The new force at the turning point, from the strands moved there.
                world.bodies[body].set_translation(Vector::new(x_turn, 0.0, 0.0), true);
                apply_forces(&mut world, &mut strands, body, [params.damping, half, m]);
                let a_new = force(&world) / m;
                let dv = (a_new - a_old) * delay;
                (x + 0.5 * dv * delay, v + dv)
            } else {
                (x_turn, 0.0)
            };
            world.bodies[body].set_translation(Vector::new(x_new, 0.0, 0.0), true);
            apply_forces(&mut world, &mut strands, body, [params.damping, half, m]);
            // Back to the leapfrog's stored half-step velocity (none while at rest).
            let stored = if next.is_some() {
                v_new - half * force(&world) / m
            } else {
                0.0
            };
            world.bodies[body].set_linvel(Vector::new(stored, 0.0, 0.0), true);
        }
        let b = &world.bodies[body];
        let vx = if direction.is_some() {
            b.linvel().x + half * force(&world) / m
        } else {
            b.linvel().x
        };
        samples.push(ShakeSample {
            t: k as f64 * sample_dt,
            x: b.translation().x,
            vx,
            phi,
        });
    }
    if let (RunEnd::Completed, Some((t, position))) = (&end, halted) {
        end = RunEnd::Halted { t, position };
    }
    ShakeEngineRun {
        trajectory: Trajectory {
            solver: Solver::Engine,
            sample_dt,
            samples,
            end,
        },
        switches,
        stats: EngineStats { steps, dt },
    }
}

/// The forces on the body for the next step: the strands' pull, and the web's viscous
/// damping −c ẋ (`ShakeParams::damping`, 0 in the paper) at the step's time. The stored
/// velocity is the half-step one (leapfrog), so the velocity at the step's time is found from
/// it with half a kick.
fn apply_forces(
    world: &mut PhysicsWorld,
    strands: &mut StrandSet,
    body: RigidBodyHandle,
    [damping, half, mass]: [f64; 3],
) {
    strands.apply(&mut world.bodies);
    if damping > 0.0 {
        let b = &mut world.bodies[body];
        // v(t) = v(t − dt/2) + (dt/2)(F − c v(t))/m, solved for v(t): implicit in the damping
        // so the scheme stays second order (measured: explicit is first order).
        let v = (b.linvel().x + half * b.user_force().x / mass) / (1.0 + half * damping / mass);
        b.add_force(Vector::new(-damping * v, 0.0, 0.0), true);
    }
}
