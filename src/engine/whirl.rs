//! The whirl (§3.2) as a rapier scene: a kinematic pivot driven round its circle, the body
//! hanging from it on a rigid massless leg (a spherical joint), gravity −g ẑ, and the web
//! plane z = 0 as a sensor that reports every touch.
//!
//! The leg is the body's own lever arm: the joint joins the pivot (anchor at its origin)
//! to a point at distance ℓ from the body's centre, so body and leg turn together about
//! the pivot. The paper's body is a point mass, so its moment of inertia about its own
//! centre is made negligible ([`POINT_INERTIA_RATIO`] of mℓ²); otherwise it would be a
//! physical pendulum and swing measurably slower.

use super::{EngineSettings, EngineStats, Vector, array, from_na, na, sample_count, vector};
use crate::model::whirl::{WhirlInitial, WhirlParams, angles_from_relative, relative_velocity};
use crate::trajectory::{RunEnd, Solver, Trajectory, WhirlSample};
use rapier3d_f64::math::Rotation;
use rapier3d_f64::na::Unit;
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::prelude::{
    ColliderBuilder, ImpulseJointHandle, RigidBodyBuilder, SphericalJointBuilder,
};

/// Mass of the whirling body, kg (eq. 25; the whirl's motion does not depend on it).
pub const BODY_MASS: f64 = 0.2e-3;

/// Radius of the body's collider, m: only used to meet the web sensor.
pub const BODY_RADIUS: f64 = 0.005;

/// Moment of inertia of the body about its centre, as a fraction of mℓ² (isotropic). The
/// model's body is a point; this keeps the physical-pendulum correction (of relative size
/// this ratio) far below the validation tolerance, while the solver stays well
/// conditioned in f64.
pub const POINT_INERTIA_RATIO: f64 = 1e-8;

/// One touch of the web: an interval during which the body's centre is above the plane of
/// the web (z > 0), where the model would have it pass through the web (§3.2, Figure 4c).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WebContact {
    /// Time the body reaches the web plane, s (interpolated within the step).
    pub start: f64,
    /// Where it reaches the plane, m.
    pub position: [f64; 3],
    /// Time it leaves again, s; `None` if still above at the end of the run.
    pub end: Option<f64>,
    /// Highest z reached during the touch, m.
    pub max_height: f64,
}

/// An engine run of the whirl.
#[derive(Debug, Clone)]
pub struct WhirlEngineRun {
    /// Samples at `sample_dt` (solver: engine).
    pub trajectory: Trajectory<WhirlSample>,
    /// Every touch of the web plane, as reported by the sensor.
    pub contacts: Vec<WebContact>,
    /// Largest |ℓ_actual − ℓ| of the leg over the run, m: the joint's constraint drift.
    pub max_leg_error: f64,
    /// Steps and step size.
    pub stats: EngineStats,
}

/// Run the whirl scene from `initial` to `t_end`, sampling every `sample_dt`.
pub fn run(
    params: &WhirlParams,
    initial: &WhirlInitial,
    t_end: f64,
    sample_dt: f64,
    settings: &EngineSettings,
) -> WhirlEngineRun {
    let per_sample = settings.steps_per_sample(sample_dt);
    let dt = settings.effective_dt(sample_dt);
    let mut world = super::world([0.0, 0.0, -params.gravity], dt, settings.substeps);
    let l = params.leg_length;

    // Pivot: kinematic, driven along its circle.
    let pivot0 = params.pivot(0.0);
    let pivot = world.insert_body(
        RigidBodyBuilder::kinematic_position_based()
            .translation(Vector::new(pivot0[0], pivot0[1], 0.0))
            .can_sleep(false),
    );

    // Body: eq. (30) at t = 0, velocity = pivot's + relative (the leg's swing).
    let c0 = params.position(0.0, initial.theta, initial.zeta);
    let v_rel = relative_velocity(params, initial);
    let v_pivot = pivot_velocity(params, 0.0);
    let (v_rel0, v_pivot0) = (v_rel, v_pivot);
    let r0 = vector(c0) - Vector::new(pivot0[0], pivot0[1], 0.0);
    // Body frame: local +z points along the leg, from the body up to the pivot.
    let up = -r0 / r0.length();
    let rotation = Rotation::from_rotation_arc(Vector::Z, up);
    // Leapfrog start: rapier's step kicks, then drifts, so it is the second-order
    // Störmer–Verlet method (SHAKE, with the joint) when the velocity it stores between
    // steps is the half-step one. The body starts with v(−dt/2) = v(0) − (dt/2) a(0): the
    // pivot's part a_P = −ω²P and the part relative to the pivot, gravity plus the leg's
    // pull. Without it the error is O(dt) (docs/validation.md).
    let half = if settings.half_kick { 0.5 * dt } else { 0.0 };
    let (a_pivot, a_rel) = initial_accelerations(params, r0, from_na(v_rel));
    let v_rel = from_na(v_rel) - a_rel * half;
    let v_pivot = Vector::new(v_pivot[0], v_pivot[1], 0.0) - a_pivot * half;
    let up_rate = -v_rel / l;
    let spin = up.cross(up_rate);
    let inertia = POINT_INERTIA_RATIO * BODY_MASS * l * l;
    let body = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(vector(c0))
            .rotation(rotation.to_scaled_axis())
            .linvel(v_pivot + v_rel)
            .angvel(spin)
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                BODY_MASS,
                Vector::splat(inertia),
            ))
            .can_sleep(false),
    );
    let body_collider =
        world.insert_collider(ColliderBuilder::ball(BODY_RADIUS).density(0.0), Some(body));
    let _leg: ImpulseJointHandle = world.insert_impulse_joint(
        pivot,
        body,
        SphericalJointBuilder::new()
            .local_anchor1(Vector::ZERO)
            .local_anchor2(Vector::new(0.0, 0.0, l)),
    );

    // The web: the half-space z ≥ BODY_RADIUS as a sensor, so the ball meets it exactly
    // when its centre reaches z = 0.
    let web_frame = world.insert_body(RigidBodyBuilder::fixed().translation(Vector::new(
        0.0,
        0.0,
        BODY_RADIUS,
    )));
    let web = world.insert_collider(
        ColliderBuilder::halfspace(Unit::new_unchecked(Vector::new(0.0, 0.0, -1.0))).sensor(true),
        Some(web_frame),
    );

    let count = sample_count(t_end, sample_dt);
    let mut samples = Vec::with_capacity(count);
    let mut contacts: Vec<WebContact> = Vec::new();
    let mut touching = false;
    let mut max_leg_error: f64 = 0.0;
    let mut steps = 0usize;
    let mut end = RunEnd::Completed;
    let sample = |t: f64, c: Vector, v: Vector, p: Vector| {
        let pv = pivot_velocity(params, t);
        let r = c - p;
        let vr = v - Vector::new(pv[0], pv[1], 0.0);
        let (theta, theta_dot, zeta, zeta_dot) = angles_from_relative(params, t, na(r), na(vr));
        WhirlSample {
            t,
            position: array(c),
            theta,
            theta_dot,
            zeta,
            zeta_dot,
            pivot: [p.x, p.y],
        }
    };
    let state = |w: &rapier3d_f64::prelude::PhysicsWorld| {
        let b = &w.bodies[body];
        (b.translation(), b.linvel(), w.bodies[pivot].translation())
    };
    let (c, _, p) = state(&world);
    let v0 = Vector::new(v_pivot0[0], v_pivot0[1], 0.0) + from_na(v_rel0);
    samples.push(sample(0.0, c, v0, p));
    let mut previous_z = c.z;
    // The velocity rapier stores is the half-step one; the velocity at a sample is
    // v(t) ≈ v(t − dt/2) + ½[v(t − dt/2) − v(t − 3dt/2)] (second order, like the positions).
    let mut stored_before = world.bodies[body].linvel();
    'run: for k in 1..count {
        if let Some(stopped) = super::interruption(k, sample_dt) {
            end = stopped;
            break 'run;
        }
        for _ in 0..per_sample {
            steps += 1;
            let t_next = steps as f64 * dt;
            let next = params.pivot(t_next);
            world.bodies[pivot].set_next_kinematic_translation(Vector::new(next[0], next[1], 0.0));
            stored_before = world.bodies[body].linvel();
            world.step();
            let (c, _, p) = state(&world);
            if !c.is_finite() {
                end = RunEnd::Failed {
                    t: t_next,
                    reason: "the body's position became non-finite".into(),
                };
                break 'run;
            }
            max_leg_error = max_leg_error.max(((c - p).length() - l).abs());
            let sensed = world.intersection_pair(web, body_collider) == Some(true);
            if sensed && !touching {
                // Interpolate the crossing of z = 0 within the step.
                let s = (previous_z / (previous_z - c.z)).clamp(0.0, 1.0);
                let t_cross = t_next - dt + s * dt;
                let b = &world.bodies[body];
                let at = b.translation() - b.linvel() * ((1.0 - s) * dt);
                contacts.push(WebContact {
                    start: t_cross,
                    position: [at.x, at.y, 0.0],
                    end: None,
                    max_height: c.z,
                });
            } else if !sensed && touching {
                let s = (previous_z / (previous_z - c.z)).clamp(0.0, 1.0);
                if let Some(last) = contacts.last_mut() {
                    last.end = Some(t_next - dt + s * dt);
                }
            }
            if sensed && let Some(last) = contacts.last_mut() {
                last.max_height = last.max_height.max(c.z);
            }
            touching = sensed;
            previous_z = c.z;
        }
        let (c, v, p) = state(&world);
        let v = if settings.half_kick {
            v + (v - stored_before) * 0.5
        } else {
            v
        };
        samples.push(sample(k as f64 * sample_dt, c, v, p));
    }
    WhirlEngineRun {
        trajectory: Trajectory {
            solver: Solver::Engine,
            sample_dt,
            samples,
            end,
        },
        contacts,
        max_leg_error,
        stats: EngineStats { steps, dt },
    }
}

/// Accelerations at t = 0, m/s²: the pivot's, a_P = −ω²P, and the body's relative to the
/// pivot: gravity and the inertial force −a_P, plus the leg's pull λr that keeps |r| = ℓ
/// (from d²|r|²/dt² = 0: λ = −(|ṙ|² + r·(−gẑ − a_P))/|r|²).
fn initial_accelerations(params: &WhirlParams, r: Vector, v: Vector) -> (Vector, Vector) {
    let p = params.pivot(0.0);
    let w2 = params.omega * params.omega;
    let a_pivot = Vector::new(-w2 * p[0], -w2 * p[1], 0.0);
    let applied = Vector::new(0.0, 0.0, -params.gravity) - a_pivot;
    let lambda = -(v.length_squared() + r.dot(applied)) / r.length_squared();
    (a_pivot, applied + r * lambda)
}

/// Pivot velocity (−bω sin ωt, bω cos ωt), m/s.
pub fn pivot_velocity(params: &WhirlParams, t: f64) -> [f64; 2] {
    let (s, c) = (params.omega * t).sin_cos();
    let speed = params.pivot_radius * params.omega;
    [-speed * s, speed * c]
}
