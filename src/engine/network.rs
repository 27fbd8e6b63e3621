//! The whole web (issue 19, [`crate::model::network`]) as a rapier scene: every free bead a
//! rigid body (translation free, rotation locked, its lumped mass, no collider), every
//! segment a one-sided [`Strand`] between its two ends (a bead's body, an anchor's world
//! point, or the point of the spider's body where a leg grips), gravity rapier's own.
//!
//! The spider is its node's bead with its mass added (a point mass), or one body carrying its
//! mass and its gripped beads' at the legs' tips, translating with its posture held (as
//! `engine::web3d`'s body with the strategy `none`).
//!
//! The leapfrog start is every body's, not only the spider's: each stored velocity is set to
//! v(0) − (dt/2) a(0), which makes rapier's kick-drift step Störmer–Verlet for the whole web
//! (docs/validation.md).
//!
//! **Silk.** A segment of eq. (2)'s linear law without internal damping or drag is a
//! [`Strand`] (k = EA/ℓ₀). Any other silk — a stress–strain curve, Kelvin–Voigt damping, air
//! drag — is applied the same way, as external forces measured before every step, but from
//! the model's own segment force ([`BeadModel::segment_force`]: rapier's joint damping is a
//! relative-velocity damping of a joint, not Kelvin–Voigt's along one segment, and it has no
//! drag). The velocities those forces need are the half-step form's estimate of v(t):
//! rapier stores v(t − dt/2) after a step, and v(t) ≈ v(t − dt/2) + (dt/2) a with the last
//! step's acceleration, an O(dt²) error as the reference's predicted velocity
//! ([`crate::model::network::dynamics`]). Force histories at nodes are added at the start
//! of each step at its time; threads whose silk has a breaking strain break after a step
//! with the model's rule ([`crate::model::network::breaking`]): the segment's force is no
//! longer applied, and the break is an event.
//!
//! [`Strand`]: super::strand::Strand

use super::driver::{self, EngineScene, Finish, Stepping};
use super::strand::{StrandBuilder, StrandEnd, StrandSet};
use super::{EngineSettings, Vector, array, vector};
use crate::feed::SampleFeed;
use crate::model::network::BeadModel;
use crate::model::network::RigidSpider;
use crate::model::network::dynamics::{Postures, State};
use crate::model::network::loads::ForceHistory;
use crate::model::network::silk::SilkLaw;
use crate::model::web3d::Web3dStrategy;
use crate::outcome::Outcome;
use crate::outcome::{Event, Switch};
use crate::trajectory::{NetworkSample, RunEnd};
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::prelude::{LockedAxes, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle};
use std::sync::Arc;

/// Radius a bead's or the spider's inertia is computed with, m (rotation is locked: it only
/// keeps rapier's mass properties well-formed).
const BEAD_RADIUS: f64 = 1e-4;

/// Why the engine cannot run this bead system, if so: a turning spider (every silk runs).
pub fn unavailable(model: &BeadModel) -> Option<&'static str> {
    if model.dofs.turning {
        return Some("the engine's spider translates only; this spider turns (inertia given)");
    }
    None
}

/// Whether segment s's silk is more than eq. (2)'s linear undamped, drag-free law (its force
/// then comes from the model's segment force, not from a [`super::strand::Strand`]).
fn beyond_strand(model: &BeadModel, s: usize) -> bool {
    let silk = model.silk(s);
    !matches!(silk.law, SilkLaw::Linear) || silk.damping > 0.0 || silk.drag > 0.0
}

/// Run the bead system from `start` to `t_end`, sampling every `sample_dt`, handing every
/// sample to `feed` if given.
pub fn run_feeding(
    model: &BeadModel,
    start: &State,
    t_end: f64,
    sample_dt: f64,
    settings: &EngineSettings,
    feed: Option<&SampleFeed<NetworkSample>>,
) -> Outcome<NetworkSample> {
    run_switching(model, start, None, t_end, sample_dt, settings, feed)
}

/// [`run_feeding`] with the rigid spider switching its posture by `postures` at the turning
/// points of its normal velocity, sensed at the end of a step as the reference does
/// ([`crate::model::network::dynamics::solve_with`]); the switches are the outcome's events.
pub fn run_switching(
    model: &BeadModel,
    start: &State,
    postures: Option<&Postures>,
    t_end: f64,
    sample_dt: f64,
    settings: &EngineSettings,
    feed: Option<&SampleFeed<NetworkSample>>,
) -> Outcome<NetworkSample> {
    run_acted(
        model,
        start,
        postures,
        &[],
        t_end,
        sample_dt,
        settings,
        feed,
    )
}

/// [`run_switching`] with force histories at nodes (`loads`), as the reference's
/// [`crate::model::network::dynamics::solve_acted`]; threads break as there.
#[allow(clippy::too_many_arguments)]
pub fn run_acted(
    model: &BeadModel,
    start: &State,
    postures: Option<&Postures>,
    loads: &[ForceHistory],
    t_end: f64,
    sample_dt: f64,
    settings: &EngineSettings,
    feed: Option<&SampleFeed<NetworkSample>>,
) -> Outcome<NetworkSample> {
    driver::run(t_end, sample_dt, settings, feed, |stepping| {
        let mut world = NetworkWorld::new(model, start, stepping, loads);
        if let (Some(p), Some(r)) = (postures, model.rigid())
            && p.strategy != Web3dStrategy::None
        {
            let normal = start
                .config
                .body
                .map_or(r.normal, |pose| pose.orientation * r.normal);
            world.switching = Some(Switching {
                postures: *p,
                spider: r.clone(),
                normal: vector(normal.into()),
                direction: Postures::first_direction(model, start),
                orientation: start.config.body.map(|b| b.orientation).unwrap_or_default(),
                last_switch: f64::NEG_INFINITY,
            });
        }
        world
    })
}

/// The rigid spider's posture switches in the engine.
struct Switching {
    postures: Postures,
    spider: RigidSpider,
    normal: Vector,
    direction: f64,
    orientation: nalgebra::Rotation3<f64>,
    last_switch: f64,
}

/// Where a bead is in the world.
#[derive(Debug, Clone, Copy)]
enum Place {
    /// An anchor, m.
    Fixed([f64; 3]),
    /// A bead's own body, with its mass, kg.
    Body(RigidBodyHandle, f64),
    /// Gripped by a leg: this offset from the spider's body, m.
    Leg([f64; 3]),
}

struct NetworkWorld<'m> {
    model: &'m BeadModel,
    world: PhysicsWorld,
    /// The spider's body (its node's bead, or the rigid body).
    spider: RigidBodyHandle,
    /// Every dynamic body with its mass, kg.
    bodies: Vec<(RigidBodyHandle, f64)>,
    places: Vec<Place>,
    strands: StrandSet,
    stepping: Stepping,
    phi: f64,
    /// Segment ends at a leg tip: (strand, which end, leg).
    leg_ends: Vec<(usize, usize, usize)>,
    /// The bead each leg grips.
    leg_beads: Vec<usize>,
    switching: Option<Switching>,
    events: Vec<Event>,
    /// The segments whose force is the model's ([`beyond_strand`]); their strands have
    /// k = 0 and only locate their ends.
    beyond: Vec<usize>,
    /// Force histories at nodes.
    loads: &'m [ForceHistory],
    /// Which segments broke (only if a silk can break).
    broken: Option<Vec<bool>>,
    /// The broken segments' indices, for the samples.
    broken_list: Arc<[usize]>,
    /// Whether the model's segment forces need the bodies' velocities.
    damps: bool,
}

fn body(
    world: &mut PhysicsWorld,
    position: [f64; 3],
    velocity: [f64; 3],
    mass: f64,
) -> RigidBodyHandle {
    world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(vector(position))
            .linvel(vector(velocity))
            .locked_axes(LockedAxes::ROTATION_LOCKED)
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                mass,
                Vector::splat(0.4 * mass * BEAD_RADIUS * BEAD_RADIUS),
            ))
            .can_sleep(false),
    )
}

impl<'m> NetworkWorld<'m> {
    fn new(
        model: &'m BeadModel,
        start: &State,
        stepping: Stepping,
        loads: &'m [ForceHistory],
    ) -> Self {
        let g = model.gravity;
        let mut world = super::world([g.x, g.y, g.z], stepping.dt, stepping.substeps);
        let config = &start.config;
        let q = |d: usize| {
            [
                start.velocity[d],
                start.velocity[d + 1],
                start.velocity[d + 2],
            ]
        };
        let mut bodies = Vec::new();
        let rigid = match (model.rigid(), model.dofs.body, config.body) {
            (Some(r), Some(d), Some(pose)) => {
                let mass = r.mass + r.legs.iter().map(|l| model.beads[l.node].mass).sum::<f64>();
                let h = body(&mut world, pose.position.into(), q(d), mass);
                bodies.push((h, mass));
                Some((h, pose))
            }
            _ => None,
        };
        let places: Vec<Place> = (0..model.beads.len())
            .map(|b| match (model.dofs.bead[b], model.grip[b], rigid) {
                (Some(d), _, _) => {
                    let m = model.beads[b].mass;
                    let h = body(&mut world, config.beads[b].into(), q(d), m);
                    bodies.push((h, m));
                    Place::Body(h, m)
                }
                (None, Some(_), Some((_, pose))) => {
                    Place::Leg((config.beads[b] - pose.position).into())
                }
                _ => Place::Fixed(config.beads[b].into()),
            })
            .collect();
        let spider = match (rigid, model.spider_bead()) {
            (Some((h, _)), _) => h,
            (None, Some(b)) => match places[b] {
                Place::Body(h, _) => h,
                _ => bodies[0].0,
            },
            (None, None) => bodies[0].0,
        };
        let end = |p: Place| match p {
            Place::Fixed(x) => StrandEnd::World(x),
            Place::Body(h, _) => StrandEnd::Body {
                body: h,
                local_anchor: [0.0; 3],
            },
            Place::Leg(offset) => StrandEnd::Body {
                body: spider,
                local_anchor: offset,
            },
        };
        let mut strands = StrandSet::new();
        let mut leg_ends = Vec::new();
        for (i, seg) in model.segments.iter().enumerate() {
            let [a, b] = seg.ends;
            for (end, bead) in [(1, a), (2, b)] {
                if let (Place::Leg(_), Some(j)) = (places[bead], model.grip[bead]) {
                    leg_ends.push((i, end, j));
                }
            }
            // A segment beyond eq. (2)'s strand keeps a strand of k = 0 for its ends.
            let k = if beyond_strand(model, i) {
                0.0
            } else {
                seg.ea / seg.natural_length
            };
            let mut builder = StrandBuilder::new(k, seg.natural_length);
            builder = match end(places[a]) {
                StrandEnd::World(x) => builder.world_anchor1(x),
                StrandEnd::Body { body, local_anchor } => builder.body_anchor1(body, local_anchor),
            };
            builder = match end(places[b]) {
                StrandEnd::World(x) => builder.world_anchor2(x),
                StrandEnd::Body { body, local_anchor } => builder.body_anchor2(body, local_anchor),
            };
            strands.insert(builder.build());
        }
        let leg_beads = model
            .rigid()
            .map_or_else(Vec::new, |r| r.legs.iter().map(|l| l.node).collect());
        let beyond: Vec<usize> = (0..model.segments.len())
            .filter(|&s| beyond_strand(model, s))
            .collect();
        let mut scene = Self {
            model,
            beyond,
            loads,
            broken: model.can_break().then(|| vec![false; model.segments.len()]),
            broken_list: Arc::from([]),
            damps: model.silks.iter().any(|s| s.damping > 0.0 || s.drag > 0.0),
            leg_ends,
            leg_beads,
            switching: None,
            events: Vec::new(),
            world,
            spider,
            bodies,
            places,
            strands,
            stepping,
            phi: config.body.map_or(0.0, |p| p.posture),
        };
        scene.break_threads(0.0);
        // The bodies' velocities are v(0) exactly here (the half-step start comes after).
        scene.apply_forces(0.0, false);
        scene
    }

    /// Where every bead is now, m.
    fn bead_positions(&self) -> Vec<Vector> {
        let spider = self.world.bodies[self.spider].translation();
        self.places
            .iter()
            .map(|p| match *p {
                Place::Fixed(x) => vector(x),
                Place::Body(h, _) => self.world.bodies[h].translation(),
                Place::Leg(offset) => spider + vector(offset),
            })
            .collect()
    }

    /// Every bead's velocity now, m/s: the stored one, plus (dt/2) a of the last applied
    /// forces if `half_step` (rapier stores v(t − dt/2) after a step).
    fn bead_velocities(&self, half_step: bool) -> Vec<Vector> {
        let velocity = |h: RigidBodyHandle, m: f64| {
            let v = self.world.bodies[h].linvel();
            if half_step {
                v + self.acceleration(h, m) * self.stepping.half
            } else {
                v
            }
        };
        let spider = velocity(self.spider, self.spider_mass());
        self.places
            .iter()
            .map(|p| match *p {
                Place::Fixed(_) => Vector::ZERO,
                Place::Body(h, m) => velocity(h, m),
                Place::Leg(_) => spider,
            })
            .collect()
    }

    /// Break the threads stretched past their breaking strain at `t` (s), as the model's rule
    /// says; their segments stop pulling.
    fn break_threads(&mut self, t: f64) {
        let Some(mut broken) = self.broken.take() else {
            return;
        };
        let x = self.bead_positions();
        let model = self.model;
        let found = model.breaking(
            t,
            |s| {
                let [a, b] = model.segments[s].ends;
                (x[b] - x[a]).length()
            },
            &mut broken,
        );
        for b in &found {
            self.strands.strands[b.segment].stiffness = 0.0;
            self.events.push(Event::Break(*b));
        }
        if !found.is_empty() {
            self.broken_list = (0..broken.len()).filter(|&s| broken[s]).collect();
        }
        self.broken = Some(broken);
    }

    /// The forces for the next step at time `t` (s): the strands', then the segments beyond
    /// eq. (2)'s strand from the model (with the beads' velocities, the half-step estimate if
    /// `half_step`), then the force histories.
    fn apply_forces(&mut self, t: f64, half_step: bool) {
        let needs_model = !self.beyond.is_empty() || !self.loads.is_empty();
        let velocities = (needs_model && self.damps).then(|| self.bead_velocities(half_step));
        self.strands.apply(&mut self.world.bodies);
        if !needs_model {
            return;
        }
        let x = self.bead_positions();
        let n = |v: Vector| nalgebra::Vector3::new(v.x, v.y, v.z);
        let mut force = vec![Vector::ZERO; self.places.len()];
        let model = self.model;
        for &s in &self.beyond {
            if self.broken.as_ref().is_some_and(|b| b[s]) {
                continue;
            }
            let [a, b] = model.segments[s].ends;
            let v = velocities.as_ref().map(|v| (n(v[a]), n(v[b])));
            let sf = model.segment_force(s, n(x[a]), n(x[b]), v);
            if let Some(pull) = sf.pull {
                let pull = vector(pull.into());
                force[a] += pull;
                force[b] -= pull;
            }
            if let Some((da, db)) = sf.drag {
                force[a] -= vector(da.into());
                force[b] -= vector(db.into());
            }
        }
        for load in self.loads {
            force[load.node] += vector(load.at(t).into());
        }
        for (bead, f) in force.into_iter().enumerate() {
            if f == Vector::ZERO {
                continue;
            }
            let handle = match self.places[bead] {
                Place::Fixed(_) => continue,
                Place::Body(h, _) => h,
                Place::Leg(_) => self.spider,
            };
            self.world.bodies[handle].add_force(f, true);
        }
    }

    /// Acceleration of a body from the forces last applied and gravity, m/s².
    fn acceleration(&self, handle: RigidBodyHandle, mass: f64) -> Vector {
        self.world.bodies[handle].user_force() / mass + self.world.gravity
    }

    /// Move the leg tips to posture `phi` (rad): the strands' ends at the tips and the
    /// gripped beads' places, then the forces, with every body's stored half-step velocity
    /// re-based on the new force so the step stays Störmer–Verlet across the switch.
    fn switch_posture(&mut self, phi: f64, t: f64) {
        let Some(s) = &self.switching else { return };
        let offsets: Vec<[f64; 3]> = (0..s.spider.legs.len())
            .map(|j| (s.orientation * s.spider.leg_vector(j, phi)).into())
            .collect();
        let before: Vec<Vector> = self
            .bodies
            .iter()
            .map(|&(h, m)| self.acceleration(h, m))
            .collect();
        for &(i, end, j) in &self.leg_ends {
            let strand = &mut self.strands.strands[i];
            let at = StrandEnd::Body {
                body: self.spider,
                local_anchor: offsets[j],
            };
            if end == 1 {
                strand.end1 = at;
            } else {
                strand.end2 = at;
            }
        }
        for (j, &bead) in self.leg_beads.iter().enumerate() {
            self.places[bead] = Place::Leg(offsets[j]);
        }
        self.phi = phi;
        self.apply_forces(t, true);
        let half = self.stepping.half;
        for (k, &(h, m)) in self.bodies.clone().iter().enumerate() {
            let after = self.acceleration(h, m);
            let b = &mut self.world.bodies[h];
            let v = b.linvel() + (before[k] - after) * half;
            b.set_linvel(v, true);
        }
    }

    fn spider_mass(&self) -> f64 {
        self.bodies
            .iter()
            .find(|(h, _)| *h == self.spider)
            .map_or(1.0, |(_, m)| *m)
    }
}

impl EngineScene for NetworkWorld<'_> {
    type Sample = NetworkSample;
    fn world(&mut self) -> &mut PhysicsWorld {
        &mut self.world
    }
    fn body(&self) -> RigidBodyHandle {
        self.spider
    }
    fn initial_acceleration(&mut self) -> Vector {
        self.acceleration(self.spider, self.spider_mass())
    }
    /// Every body's v(0) − (dt/2) a(0), not only the spider's (the argument is the spider's
    /// alone).
    fn set_start_velocity(&mut self, _velocity: Vector) {
        let half = self.stepping.half;
        for &(h, m) in &self.bodies {
            let a = self.acceleration(h, m);
            let b = &mut self.world.bodies[h];
            let v = b.linvel() - a * half;
            b.set_linvel(v, true);
        }
    }
    fn after_step(&mut self, t: f64) {
        self.break_threads(t);
        self.apply_forces(t, true);
        let Some(s) = &self.switching else { return };
        let m = self.spider_mass();
        let v = self.world.bodies[self.spider].linvel()
            + self.acceleration(self.spider, m) * self.stepping.half;
        let vn = v.dot(s.normal);
        if vn * s.direction >= 0.0 || t - s.last_switch < s.postures.dwell {
            return;
        }
        let direction = -s.direction;
        let after = s.postures.posture(direction);
        if let Some(s) = self.switching.as_mut() {
            s.direction = direction;
            s.last_switch = t;
        }
        let before = self.phi;
        if after != before {
            self.switch_posture(after, t);
            self.events.push(Event::Switch(Switch {
                t,
                position: array(self.world.bodies[self.spider].translation()),
                phi_before: before,
                phi_after: after,
            }));
        }
    }
    fn sample(&mut self, t: f64) -> NetworkSample {
        let spider = self.world.bodies[self.spider].translation();
        let a = self.acceleration(self.spider, self.spider_mass());
        let velocity = self.world.bodies[self.spider].linvel() + a * self.stepping.half;
        let beads: Arc<[[f64; 3]]> = self
            .places
            .iter()
            .map(|p| match *p {
                Place::Fixed(x) => x,
                Place::Body(h, _) => array(self.world.bodies[h].translation()),
                Place::Leg(offset) => array(spider + vector(offset)),
            })
            .collect();
        let bead_velocities: Arc<[[f64; 3]]> = self
            .places
            .iter()
            .map(|p| match *p {
                Place::Fixed(_) => [0.0; 3],
                Place::Body(h, m) => array(
                    self.world.bodies[h].linvel() + self.acceleration(h, m) * self.stepping.half,
                ),
                Place::Leg(_) => array(velocity),
            })
            .collect();
        NetworkSample {
            t,
            position: array(spider),
            velocity: array(velocity),
            phi: self.phi,
            beads,
            bead_velocities,
            broken: self.broken_list.clone(),
        }
    }
    fn finish(&mut self, _end: &RunEnd) -> Finish {
        Finish {
            events: std::mem::take(&mut self.events),
            ..Finish::default()
        }
    }
}
