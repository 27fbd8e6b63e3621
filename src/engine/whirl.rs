//! The whirl (§3.2) as a rapier scene: a kinematic pivot driven round its circle, the body
//! hanging from it on a rigid massless leg (a spherical joint), gravity −g ẑ, and the web
//! plane z = 0 as a sensor that reports every touch.
//!
//! The sensor is the intersection test rapier's narrow phase ran on the body's ball and the
//! web's half-space, called directly: with only these two shapes, a broad phase, a narrow
//! phase and their collider bookkeeping in every step cost more than the test itself
//! (docs/benchmarks.md), so the world holds no collider and steps no collision detection.
//!
//! The leg is the body's own lever arm: the joint joins the pivot (anchor at its origin)
//! to a point at distance ℓ from the body's centre, so body and leg turn together about
//! the pivot. The paper's body is a point mass, so its moment of inertia about its own
//! centre is made negligible ([`POINT_INERTIA_RATIO`] of mℓ²); otherwise it would be a
//! physical pendulum and swing measurably slower.

use super::driver::{self, EngineScene, Finish, Stepping};
use super::{EngineSettings, Vector, array, from_na, na, vector};
use crate::feed::SampleFeed;
use crate::model::whirl::{WhirlInitial, WhirlParams, angles_from_relative, relative_velocity};
use crate::outcome::{Contact, Event, Outcome};
use crate::trajectory::{RunEnd, WhirlColumns, WhirlSample};
use rapier3d_f64::math::{Pose, Rotation};
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::parry::query;
use rapier3d_f64::parry::shape::{Ball, HalfSpace};
use rapier3d_f64::prelude::{
    ImpulseJointHandle, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle, SphericalJointBuilder,
};

/// Mass of the whirling body, kg (eq. 25; the whirl's motion does not depend on it).
pub const BODY_MASS: f64 = 0.2e-3;

/// Radius of the body's ball, m: only used to meet the web sensor.
pub const BODY_RADIUS: f64 = 0.005;

/// Moment of inertia of the body about its centre, as a fraction of mℓ² (isotropic). The
/// model's body is a point; this keeps the physical-pendulum correction (of relative size
/// this ratio) far below the validation tolerance, while the solver stays well
/// conditioned in f64.
pub const POINT_INERTIA_RATIO: f64 = 1e-8;

/// Run the whirl scene from `initial` to `t_end`, sampling every `sample_dt`. The outcome's
/// events are the web sensor's contacts; its constraint drift is the leg's, the largest
/// |ℓ_actual − ℓ| over the run.
pub fn run(
    params: &WhirlParams,
    initial: &WhirlInitial,
    t_end: f64,
    sample_dt: f64,
    settings: &EngineSettings,
) -> Outcome<WhirlSample> {
    run_feeding(params, initial, t_end, sample_dt, settings, None)
}

/// [`run`], handing every sample to `feed` as it is made (the recorders follow the run).
pub fn run_feeding(
    params: &WhirlParams,
    initial: &WhirlInitial,
    t_end: f64,
    sample_dt: f64,
    settings: &EngineSettings,
    feed: Option<&SampleFeed<WhirlSample>>,
) -> Outcome<WhirlSample> {
    driver::run(t_end, sample_dt, settings, feed, |stepping| {
        WhirlWorld::new(params, initial, stepping)
    })
}

/// The web sensor: the body's ball against the half-space z ≥ [`BODY_RADIUS`], whose face
/// the ball meets exactly when its centre reaches z = 0.
struct WebSensor {
    ball: Ball,
    web: HalfSpace,
    /// The half-space's pose: its face one body radius above z = 0.
    web_pose: Pose,
}

impl WebSensor {
    fn new() -> Self {
        Self {
            ball: Ball::new(BODY_RADIUS),
            web: HalfSpace::new(Vector::new(0.0, 0.0, -1.0)),
            web_pose: Pose::from_translation(Vector::new(0.0, 0.0, BODY_RADIUS)),
        }
    }

    /// Whether the ball at the body's pose `body` touches the web: parry's intersection
    /// test, the one rapier's narrow phase runs on a sensor pair.
    fn touches(&self, body: &Pose) -> bool {
        query::intersection_test(body, &self.ball, &self.web_pose, &self.web)
            .is_ok_and(|hit| hit.intersecting)
    }
}

/// The whirl's world: the driven pivot, the body on its leg, the web sensor.
struct WhirlWorld<'a> {
    params: &'a WhirlParams,
    world: PhysicsWorld,
    pivot: RigidBodyHandle,
    body: RigidBodyHandle,
    sensor: WebSensor,
    /// The sensor's reading of the pose the last step started from: what rapier's narrow
    /// phase reported after a step (it tests the poses the step starts from, before the
    /// solver moves the bodies).
    sensed: bool,
    stepping: Stepping,
    /// v(0), m/s: the first sample's velocity (the stored one is v(−dt/2) after the start).
    start_velocity: Vector,
    /// The pivot's velocity at the leapfrog start, v_P(−dt/2) ≈ v_P(0) − (dt/2) a_P(0).
    pivot_start_velocity: Vector,
    /// The body's velocity as stored before the last step (for the sample velocity).
    stored_before: Vector,
    contacts: Vec<Contact>,
    touching: bool,
    previous_z: f64,
    max_leg_error: f64,
    steps: usize,
}

impl<'a> WhirlWorld<'a> {
    fn new(params: &'a WhirlParams, initial: &WhirlInitial, stepping: Stepping) -> Self {
        let mut world = super::world([0.0, 0.0, -params.gravity], stepping.dt, stepping.substeps);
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
        let v_rel = from_na(relative_velocity(params, initial));
        let [pvx, pvy] = params.pivot_velocity(0.0);
        let v_pivot = Vector::new(pvx, pvy, 0.0);
        let r0 = vector(c0) - Vector::new(pivot0[0], pivot0[1], 0.0);
        // Body frame: local +z points along the leg, from the body up to the pivot.
        let up = -r0 / r0.length();
        let rotation = Rotation::from_rotation_arc(Vector::Z, up);
        let inertia = POINT_INERTIA_RATIO * BODY_MASS * l * l;
        let body = world.insert_body(
            RigidBodyBuilder::dynamic()
                .translation(vector(c0))
                .rotation(rotation.to_scaled_axis())
                .linvel(v_pivot + v_rel)
                .additional_mass_properties(MassProperties::new(
                    Vector::ZERO,
                    BODY_MASS,
                    Vector::splat(inertia),
                ))
                .can_sleep(false),
        );
        let _leg: ImpulseJointHandle = world.insert_impulse_joint(
            pivot,
            body,
            SphericalJointBuilder::new()
                .local_anchor1(Vector::ZERO)
                .local_anchor2(Vector::new(0.0, 0.0, l)),
        );

        let a_pivot = vector(params.pivot_acceleration(0.0));
        Self {
            params,
            world,
            pivot,
            body,
            sensor: WebSensor::new(),
            sensed: false,
            stepping,
            start_velocity: v_pivot + v_rel,
            pivot_start_velocity: v_pivot - a_pivot * stepping.half,
            stored_before: v_pivot + v_rel,
            contacts: Vec::new(),
            touching: false,
            previous_z: c0[2],
            max_leg_error: 0.0,
            steps: 0,
        }
    }

    fn relative_position(&self) -> Vector {
        self.world.bodies[self.body].translation() - self.world.bodies[self.pivot].translation()
    }
}

impl EngineScene for WhirlWorld<'_> {
    type Sample = WhirlSample;
    fn world(&mut self) -> &mut PhysicsWorld {
        &mut self.world
    }
    fn body(&self) -> RigidBodyHandle {
        self.body
    }
    /// The pivot's part a_P = −ω²P and the part relative to the pivot: gravity, the
    /// inertial force −a_P and the leg's pull λr that keeps |r| = ℓ (model::whirl).
    fn initial_acceleration(&mut self) -> Vector {
        let r = na(self.relative_position());
        let [pvx, pvy] = self.params.pivot_velocity(0.0);
        let v = na(self.world.bodies[self.body].linvel()) - nalgebra::Vector3::new(pvx, pvy, 0.0);
        let applied = self.params.applied_relative_acceleration(0.0);
        let a_rel = applied + WhirlParams::leg_pull(&r, &v, &applied) * r;
        vector(self.params.pivot_acceleration(0.0)) + from_na(a_rel)
    }
    /// The body turns with its leg: its spin follows the relative velocity, so the half
    /// kick of the velocity relative to the pivot turns the body too.
    fn set_start_velocity(&mut self, velocity: Vector) {
        let r0 = self.relative_position();
        let up = -r0 / r0.length();
        let v_rel = velocity - self.pivot_start_velocity;
        let up_rate = -v_rel / self.params.leg_length;
        let b = &mut self.world.bodies[self.body];
        b.set_linvel(velocity, true);
        b.set_angvel(up.cross(up_rate), true);
        self.stored_before = velocity;
    }
    fn before_step(&mut self, t_next: f64) {
        let next = self.params.pivot(t_next);
        self.world.bodies[self.pivot]
            .set_next_kinematic_translation(Vector::new(next[0], next[1], 0.0));
        let b = &self.world.bodies[self.body];
        self.stored_before = b.linvel();
        self.sensed = self.sensor.touches(b.position());
    }
    fn after_step(&mut self, t: f64) {
        self.steps += 1;
        let dt = self.stepping.dt;
        let c = self.world.bodies[self.body].translation();
        self.max_leg_error = self
            .max_leg_error
            .max((self.relative_position().length() - self.params.leg_length).abs());
        let sensed = self.sensed;
        if sensed && !self.touching {
            // Interpolate the crossing of z = 0 within the step.
            let s = (self.previous_z / (self.previous_z - c.z)).clamp(0.0, 1.0);
            let b = &self.world.bodies[self.body];
            let at = b.translation() - b.linvel() * ((1.0 - s) * dt);
            self.contacts.push(Contact {
                start: t - dt + s * dt,
                position: [at.x, at.y, 0.0],
                end: None,
                max_height: c.z,
            });
        } else if !sensed && self.touching {
            let s = (self.previous_z / (self.previous_z - c.z)).clamp(0.0, 1.0);
            if let Some(last) = self.contacts.last_mut() {
                last.end = Some(t - dt + s * dt);
            }
        }
        if sensed && let Some(last) = self.contacts.last_mut() {
            last.max_height = last.max_height.max(c.z);
        }
        self.touching = sensed;
        self.previous_z = c.z;
    }
    fn sample(&mut self, t: f64) -> WhirlSample {
        let b = &self.world.bodies[self.body];
        let (c, p) = (b.translation(), self.world.bodies[self.pivot].translation());
        // The velocity rapier stores is the half-step one; the velocity at a sample is
        // v(t) ≈ v(t − dt/2) + ½[v(t − dt/2) − v(t − 3dt/2)] (second order, like the
        // positions).
        let v = if self.steps == 0 {
            self.start_velocity
        } else if self.stepping.half > 0.0 {
            b.linvel() + (b.linvel() - self.stored_before) * 0.5
        } else {
            b.linvel()
        };
        let pv = self.params.pivot_velocity(t);
        let r = c - p;
        let vr = v - Vector::new(pv[0], pv[1], 0.0);
        let (theta, theta_dot, zeta, zeta_dot) =
            angles_from_relative(self.params.omega, t, na(r), na(vr));
        WhirlSample::new(
            t,
            WhirlColumns {
                position: array(c),
                theta,
                theta_dot,
                zeta,
                zeta_dot,
                pivot: [p.x, p.y],
            },
        )
    }
    fn finish(&mut self, _end: &RunEnd) -> Finish {
        Finish {
            events: self.contacts.iter().map(|c| Event::Contact(*c)).collect(),
            end: None,
            constraint_drift: Some(self.max_leg_error),
        }
    }
}
