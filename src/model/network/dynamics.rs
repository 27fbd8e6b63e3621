//! Dynamics of the bead system: the reference integrator the rapier engine is checked
//! against (issue 19, item 5).
//!
//! **Method: velocity Verlet (Störmer–Verlet) at a fixed step inside its stability bound.**
//! The bead system is stiff — an axial wave in silk runs at √(EA/μ) ≈ 1.2 km/s (the paper's
//! silk), so a 6 mm segment rings near ω ≈ 2c/h ≈ 4×10⁵ rad/s beside the spider's tens of
//! Hz — but it is a mechanical system with a diagonal (lumped) mass matrix and forces that
//! cost one pass over the segments: an explicit symplectic method needs no solve, keeps
//! the energy bounded over long runs (no numerical damping of the slow modes the spider
//! feels) and costs one force evaluation per step. Its price is the step: stable for
//! ω_max dt < 2 ([`crate::model::VERLET_STABILITY_LIMIT`]), the frequency error of a mode
//! of ω is (ω dt)²/24. An implicit method (e.g. from `diffsol`) could step past the axial
//! modes, but to be a *reference* it would have to resolve them anyway (it damps or shifts
//! what it steps over), and every step would factor the sparse stiffness.
//!
//! The step comes from a bound of the fastest mode: [`fastest_rate`] is the Gershgorin bound
//! of M⁻¹K_bound ([`BeadModel::stiffness_bound`]: every segment counted taut), so
//! ω_max ≤ √(max_i Σ_j |K_ij| / m_i) holds for the actual web near the configuration; the
//! reference steps at [`REFERENCE_STEP_FRACTION`] of the bound's limit, the engine by default
//! at [`ENGINE_STEP_FRACTION`] (docs/validation.md, "The whole web"). Measured cost: one
//! force evaluation of every segment and bead per step (tests/network_dynamics.rs times it).
//!
//! Velocity-dependent forces (Kelvin–Voigt damping, air drag) are evaluated with the
//! predicted velocity v_n + dt a_n, which keeps the method second order; without them it is
//! exactly velocity Verlet. The spider is a point mass at its node (its mass lumped into the
//! node's bead) or a rigid body on legs that translates with its posture held (a turning
//! body's mass matrix changes with its orientation: not integrated here, refused by
//! [`check_dynamics`]).

use super::beads::{BeadModel, Configuration};
use super::forces::MassMatrix;
use super::loads::{ForceHistory, add_loads};
use crate::model::web3d::Web3dStrategy;
use crate::outcome::{Event, Outcome, SolverStats, Switch};
use crate::trajectory::{NetworkSample, RunEnd, Solver, Trajectory};
use nalgebra::Vector3;
use std::sync::Arc;
use std::time::Instant;

/// The reference integrator's step as a fraction of the stability limit 2/ω_bound: ω_bound
/// dt = 0.25, so the fastest mode's frequency error is below (0.25)²/24 ≈ 2.6×10⁻³ and the
/// spider's modes' far below (docs/validation.md, "The whole web": the engine at its default
/// step differs from the reference by less than its own error against a reference at half
/// this step).
pub const REFERENCE_STEP_FRACTION: f64 = 0.125;

/// The engine's default step as a fraction of the stability limit 2/ω_bound: ω_bound dt = 1,
/// half the limit, so the growth of the bound's looseness under large motion (a segment
/// stretched further, a slack one going taut) keeps it stable (docs/validation.md).
pub const ENGINE_STEP_FRACTION: f64 = 0.5;

/// Why the bead system cannot be integrated, if it cannot: a free bead without mass (a
/// node joined only by massless threads and carrying no point mass has no inertia), or a
/// turning rigid spider.
pub fn check_dynamics(model: &BeadModel) -> Result<(), String> {
    if model.dofs.turning {
        return Err(
            "a turning rigid spider (inertia given) is not integrated yet; give it no inertia (it translates, as web3d's body)"
                .into(),
        );
    }
    for (b, bead) in model.beads.iter().enumerate() {
        if model.dofs.bead[b].is_some()
            && bead.mass.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
        {
            let what = match bead.node {
                Some(n) => format!("node {n}"),
                None => format!("bead {b} inside thread {}", bead.thread.unwrap_or(0)),
            };
            return Err(format!(
                "{what} is free and has no mass (only massless threads and no point mass): give its threads mass, the node a point mass, or fix it"
            ));
        }
    }
    Ok(())
}

/// The inverse of the lumped mass in each generalized coordinate, 1/kg: the bead's own, or
/// the non-turning body's 1/(m + gripped beads) on its three coordinates.
fn inverse_mass(mass: &MassMatrix) -> Vec<f64> {
    let mut inverse: Vec<f64> = mass
        .diagonal
        .iter()
        .map(|m| if *m > 0.0 { 1.0 / m } else { 0.0 })
        .collect();
    if let Some((first, block)) = &mass.body {
        for i in 0..block.nrows() {
            inverse[first + i] = 1.0 / block[(i, i)];
        }
    }
    inverse
}

/// A bound of the fastest angular frequency of the bead system about `config`, rad/s:
/// √(max_i Σ_j |K_ij| / m_i) with K the stiffness bound (every segment taut) — Gershgorin's
/// bound of the eigenvalues of M⁻¹K. Sets the explicit step (stable below 2/ω).
pub fn fastest_rate(model: &BeadModel, config: &Configuration) -> f64 {
    let k = model.stiffness_bound(config);
    let inverse = inverse_mass(&model.mass_matrix(config));
    let mut rows = vec![0.0; k.order];
    for &(i, _, v) in &k.entries {
        rows[i] += v.abs();
    }
    rows.iter()
        .zip(&inverse)
        .map(|(r, w)| r * w)
        .fold(0.0, f64::max)
        .sqrt()
}

/// The rigid spider's postures and its rule for switching them at its turning points (§3.1
/// and `web3d` on the full web): φ₊ while the body moves along its normal n and φ₋ while it
/// moves against it for [`Web3dStrategy::Pump`], the opposite for [`Web3dStrategy::Damp`],
/// φ₋ held for [`Web3dStrategy::None`]. A switch moves the leg tips — and the nodes they
/// grip — with X and V continuous (eq. 14: the legs are massless, the change instantaneous).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Postures {
    /// The rule.
    pub strategy: Web3dStrategy,
    /// φ₊, rad.
    pub phi_plus: f64,
    /// φ₋, rad.
    pub phi_minus: f64,
    /// Shortest time between two switches, s: on the full web the threads' fast modes make
    /// the body's normal velocity change sign thousands of times a swing (measured: 10,143
    /// switches in 0.6 s without it on the small orb web), so the spider senses a turning
    /// point only this long after its last switch — a quarter of the out-of-plane period by
    /// default (the scene), the swing's turning points being half a period apart.
    pub dwell: f64,
}

impl Postures {
    /// The posture while the normal velocity has the sign of `direction`, rad (as
    /// [`crate::model::web3d::Web3dParams::posture`]).
    pub fn posture(&self, direction: f64) -> f64 {
        match (self.strategy, direction > 0.0) {
            (Web3dStrategy::Pump, true) | (Web3dStrategy::Damp, false) => self.phi_plus,
            _ => self.phi_minus,
        }
    }

    /// The direction of the first swing: the sign of the body's normal velocity, or of its
    /// normal acceleration from rest (+1 if both vanish).
    pub fn first_direction(model: &BeadModel, state: &State) -> f64 {
        let (Some(d), Some(r)) = (model.dofs.body, model.rigid()) else {
            return 1.0;
        };
        let n = normal(model, &state.config, r);
        let v = Vector3::from_column_slice(&state.velocity[d..d + 3]).dot(&n);
        if v != 0.0 {
            return v.signum();
        }
        let inverse = inverse_mass(&model.mass_matrix(&state.config));
        let a = acceleration(model, &state.config, &state.velocity, &inverse, false);
        let an = Vector3::from_column_slice(&a[d..d + 3]).dot(&n);
        if an != 0.0 { an.signum() } else { 1.0 }
    }
}

/// The body's normal in the world frame.
fn normal(
    _model: &BeadModel,
    config: &Configuration,
    r: &super::spider::RigidSpider,
) -> Vector3<f64> {
    config
        .body
        .map_or(r.normal, |pose| pose.orientation * r.normal)
}

/// Put the body of `state` in `posture` (rad), its legs' tips and the nodes they grip moved
/// with it, X unchanged.
pub fn set_posture(model: &BeadModel, state: &mut State, posture: f64) {
    if let Some(pose) = state.config.body.as_mut() {
        pose.posture = posture;
    }
    model.place_legs(&mut state.config);
}

/// The state the dynamics starts from: a configuration and the generalized velocity q̇.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Positions of the beads and the body's pose.
    pub config: Configuration,
    /// Generalized velocity, m/s (length [`super::beads::DofMap::count`]).
    pub velocity: Vec<f64>,
}

impl State {
    /// At rest in `config`.
    pub fn at_rest(model: &BeadModel, config: Configuration) -> Self {
        Self {
            config,
            velocity: vec![0.0; model.dofs.count],
        }
    }
}

/// The spider's coordinates in q: its node's bead (point mass) or the body's.
pub fn spider_dof(model: &BeadModel) -> Option<usize> {
    match model.spider_bead() {
        Some(b) => model.dofs.bead[b],
        None => model.dofs.body,
    }
}

/// Move the spider by `offset` (m) and set its velocity to `velocity` (m/s), the other beads
/// where they are: the paper's vibration and shaking starts on the whole web.
pub fn displace_spider(
    model: &BeadModel,
    state: &mut State,
    offset: Vector3<f64>,
    velocity: Vector3<f64>,
) {
    let Some(d) = spider_dof(model) else { return };
    let mut delta = vec![0.0; model.dofs.count];
    delta[d..d + 3].copy_from_slice(offset.as_slice());
    state.config = model.displaced(&state.config, &delta);
    state.velocity[d..d + 3].copy_from_slice(velocity.as_slice());
}

/// An impulse J (N·s) at web node `node` (a prey's impact): Δq̇ = M⁻¹ Jᵀ J, i.e. J/m on a
/// free node, J/(m + gripped beads) on the body for a node a leg grips. `Err` for an anchor
/// or an unknown node.
pub fn apply_impulse(
    model: &BeadModel,
    state: &mut State,
    node: usize,
    impulse: Vector3<f64>,
) -> Result<(), String> {
    if node >= model.beads.len() || model.beads[node].node.is_none() {
        return Err(format!("node {node} is not a node of the web"));
    }
    let d = match (model.dofs.bead[node], model.grip[node]) {
        (Some(d), _) => d,
        (None, Some(_)) => model.dofs.body.expect("a gripped node has a body"),
        (None, None) => return Err(format!("node {node} is an anchor: it cannot move")),
    };
    let inverse = inverse_mass(&model.mass_matrix(&state.config));
    for i in 0..3 {
        state.velocity[d + i] += impulse[i] * inverse[d + i];
    }
    Ok(())
}

/// What acts on the web during a run besides its own forces: force histories at nodes, and
/// the segments broken so far.
#[derive(Debug, Clone, Copy)]
struct Acting<'a> {
    loads: &'a [ForceHistory],
    broken: Option<&'a [bool]>,
}

/// Generalized acceleration M⁻¹ Q(q, q̇, t) (velocities used only if a silk damps).
fn acceleration(
    model: &BeadModel,
    config: &Configuration,
    velocity: &[f64],
    inverse: &[f64],
    damps: bool,
) -> Vec<f64> {
    acceleration_at(
        model,
        config,
        velocity,
        inverse,
        damps,
        0.0,
        Acting {
            loads: &[],
            broken: None,
        },
    )
}

/// [`acceleration`] at time `t` (s) with the force histories and broken segments of `acting`.
fn acceleration_at(
    model: &BeadModel,
    config: &Configuration,
    velocity: &[f64],
    inverse: &[f64],
    damps: bool,
    t: f64,
    acting: Acting,
) -> Vec<f64> {
    let bead_velocities = damps.then(|| model.bead_velocities(config, velocity));
    let mut forces = model.intact_bead_forces(config, bead_velocities.as_deref(), acting.broken);
    add_loads(&mut forces, acting.loads, t);
    let mut q = model.generalized_force(config, &forces);
    for (a, w) in q.iter_mut().zip(inverse) {
        *a *= w;
    }
    q
}

/// Indices of the segments marked broken, increasing.
fn broken_list(broken: &[bool]) -> Arc<[usize]> {
    (0..broken.len()).filter(|&s| broken[s]).collect()
}

/// The sample of `state` at `t`: the spider's position and velocity, every bead's position.
pub fn sample(model: &BeadModel, state: &State, t: f64) -> NetworkSample {
    sample_broken(model, state, t, Arc::from([]))
}

/// [`sample`] with the segments broken by `t`.
fn sample_broken(model: &BeadModel, state: &State, t: f64, broken: Arc<[usize]>) -> NetworkSample {
    let (position, velocity) = match (spider_dof(model), model.spider_bead()) {
        (Some(d), Some(b)) => (
            state.config.beads[b],
            Vector3::from_column_slice(&state.velocity[d..d + 3]),
        ),
        (Some(d), None) => (
            state
                .config
                .body
                .map_or_else(Vector3::zeros, |p| p.position),
            Vector3::from_column_slice(&state.velocity[d..d + 3]),
        ),
        _ => (Vector3::zeros(), Vector3::zeros()),
    };
    NetworkSample {
        t,
        position: position.into(),
        velocity: velocity.into(),
        phi: state.config.body.map_or(0.0, |p| p.posture),
        beads: state.config.beads.iter().map(|x| (*x).into()).collect(),
        bead_velocities: model
            .bead_velocities(&state.config, &state.velocity)
            .iter()
            .map(|v| (*v).into())
            .collect(),
        broken,
    }
}

/// Integrate from `start` to `t_end` with velocity Verlet at a step no larger than `dt`
/// (s; `sample_dt / ceil(sample_dt / dt)`, so every sample falls on a step), sampling every
/// `sample_dt`. The model must pass [`check_dynamics`].
pub fn solve(
    model: &BeadModel,
    start: &State,
    t_end: f64,
    sample_dt: f64,
    dt: f64,
) -> Outcome<NetworkSample> {
    solve_with(model, start, t_end, sample_dt, dt, None)
}

/// [`solve`] with the rigid spider switching its posture by `postures` at every turning
/// point of its normal velocity, sensed at the end of a step (a timing error below one
/// step, µs against the spider's periods of 0.1 s). The switches are the outcome's events.
pub fn solve_with(
    model: &BeadModel,
    start: &State,
    t_end: f64,
    sample_dt: f64,
    dt: f64,
    postures: Option<&Postures>,
) -> Outcome<NetworkSample> {
    solve_acted(model, start, t_end, sample_dt, dt, postures, &[])
}

/// [`solve_with`] with force histories at nodes (`loads`, [`super::loads`]), added at every
/// force evaluation at its time. Threads whose silk has a breaking strain break during the
/// run ([`super::breaking`]: checked after every step, before the next forces); each break is
/// an [`Event::Break`] and the samples list the segments broken so far.
pub fn solve_acted(
    model: &BeadModel,
    start: &State,
    t_end: f64,
    sample_dt: f64,
    dt: f64,
    postures: Option<&Postures>,
    loads: &[ForceHistory],
) -> Outcome<NetworkSample> {
    let started = Instant::now();
    let per_sample = ((sample_dt / dt) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
    let h = sample_dt / per_sample as f64;
    let count = (t_end / sample_dt + 1e-9).floor() as usize + 1;
    let damps = model.silks.iter().any(|s| s.damping > 0.0 || s.drag > 0.0);
    // Non-turning: the mass matrix is constant (the body translates, its grips move with it).
    let inverse = inverse_mass(&model.mass_matrix(&start.config));
    let n = model.dofs.count;
    let mut state = start.clone();
    let can_break = model.can_break();
    let mut broken = vec![false; model.segments.len()];
    let mut broken_now: Arc<[usize]> = Arc::from([]);
    fn acting<'a>(loads: &'a [ForceHistory], broken: &'a [bool], can_break: bool) -> Acting<'a> {
        Acting {
            loads,
            broken: can_break.then_some(broken),
        }
    }
    // Breaks at the start (a start stretched past a breaking strain) happen at t = 0.
    let mut events = Vec::new();
    if can_break {
        let found = model.breaking(
            0.0,
            |s| model.segment_vector(&state.config, s).1,
            &mut broken,
        );
        if !found.is_empty() {
            broken_now = broken_list(&broken);
        }
        events.extend(found.into_iter().map(Event::Break));
    }
    let mut a = acceleration_at(
        model,
        &state.config,
        &state.velocity,
        &inverse,
        damps,
        0.0,
        acting(loads, &broken, can_break),
    );
    let mut samples = Vec::with_capacity(count);
    samples.push(sample_broken(model, &state, 0.0, broken_now.clone()));
    let mut end = RunEnd::Completed;
    let mut steps = 0;
    let mut delta = vec![0.0; n];
    let mut predicted = vec![0.0; n];
    let switching = match (postures, model.dofs.body, model.rigid()) {
        (Some(p), Some(d), Some(r)) if p.strategy != Web3dStrategy::None => {
            Some((p, d, normal(model, &start.config, r)))
        }
        _ => None,
    };
    let mut direction = Postures::first_direction(model, start);
    let mut last_switch = f64::NEG_INFINITY;
    'run: for k in 1..count {
        if crate::interrupt::requested() {
            end = RunEnd::Failed {
                t: (k - 1) as f64 * sample_dt,
                reason: "interrupted".into(),
            };
            break;
        }
        for _ in 0..per_sample {
            for i in 0..n {
                delta[i] = h * state.velocity[i] + 0.5 * h * h * a[i];
                predicted[i] = state.velocity[i] + h * a[i];
            }
            state.config = model.displaced(&state.config, &delta);
            steps += 1;
            let t = steps as f64 * h;
            if can_break {
                let found =
                    model.breaking(t, |s| model.segment_vector(&state.config, s).1, &mut broken);
                if !found.is_empty() {
                    broken_now = broken_list(&broken);
                    events.extend(found.into_iter().map(Event::Break));
                }
            }
            let next = acceleration_at(
                model,
                &state.config,
                &predicted,
                &inverse,
                damps,
                t,
                acting(loads, &broken, can_break),
            );
            for i in 0..n {
                state.velocity[i] += 0.5 * h * (a[i] + next[i]);
            }
            a = next;
            if let Some((p, d, normal)) = switching {
                let vn = Vector3::from_column_slice(&state.velocity[d..d + 3]).dot(&normal);
                if vn * direction < 0.0 && t - last_switch >= p.dwell {
                    last_switch = t;
                    direction = -direction;
                    let before = state.config.body.map_or(0.0, |b| b.posture);
                    let after = p.posture(direction);
                    if after != before {
                        set_posture(model, &mut state, after);
                        a = acceleration_at(
                            model,
                            &state.config,
                            &state.velocity,
                            &inverse,
                            damps,
                            t,
                            acting(loads, &broken, can_break),
                        );
                        let x = state
                            .config
                            .body
                            .map_or_else(Vector3::zeros, |b| b.position);
                        events.push(Event::Switch(Switch {
                            t,
                            position: x.into(),
                            phi_before: before,
                            phi_after: after,
                        }));
                    }
                }
            }
        }
        let s = sample_broken(model, &state, k as f64 * sample_dt, broken_now.clone());
        // How far the run is, for the progress line off a terminal (`crate::progress`).
        crate::progress::reached(crate::progress::Clock::Ode, s.t);
        if !crate::trajectory::Sample::is_finite(&s) {
            end = RunEnd::Failed {
                t: s.t,
                reason: "the web's state became non-finite (a step beyond the stability bound?)"
                    .into(),
            };
            break 'run;
        }
        samples.push(s);
    }
    Outcome {
        trajectory: Trajectory {
            solver: Solver::Ode,
            sample_dt,
            samples,
            end,
        },
        stats: SolverStats {
            steps,
            rhs_evaluations: Some(steps + 1),
            step: Some(h),
            constraint_drift: None,
            wall_time: started.elapsed().as_secs_f64(),
        },
        events,
    }
}

/// Kinetic energy ½ q̇ᵀ M q̇ of `state`, J.
pub fn kinetic_energy(model: &BeadModel, state: &State) -> f64 {
    let mv = model.mass_matrix(&state.config).apply(&state.velocity);
    0.5 * mv
        .iter()
        .zip(&state.velocity)
        .map(|(a, b)| a * b)
        .sum::<f64>()
}

/// Mechanical energy of a sample, J: ½ Σ m_b |v_b|² over the beads (gripped ones move with
/// the body), ½ m |V|² of a rigid body, and the potential [`BeadModel::potential`] of the
/// segments not broken.
pub fn sample_energy(model: &BeadModel, sample: &NetworkSample) -> (f64, f64) {
    let mut kinetic: f64 = model
        .beads
        .iter()
        .zip(sample.bead_velocities.iter())
        .map(|(b, v)| 0.5 * b.mass * Vector3::from(*v).norm_squared())
        .sum();
    if let Some(r) = model.rigid() {
        kinetic += 0.5 * r.mass * Vector3::from(sample.velocity).norm_squared();
    }
    let config = sample_config(model, sample);
    let mut potential = model.potential(&config);
    // A broken segment stores nothing (its elastic energy went with the break).
    for &s in sample.broken.iter() {
        let seg = &model.segments[s];
        let strain = model.segment_strain(&config, s);
        potential -= seg.natural_length * model.silk(s).law.energy_per_length(seg.ea, strain);
    }
    (kinetic, potential)
}

/// The configuration a sample shows (its beads, the body at the spider's position and
/// posture, orientation as built): what the drawing's tensions and potential are read from.
pub fn sample_config(model: &BeadModel, sample: &NetworkSample) -> Configuration {
    let mut config = model.reference();
    for (x, s) in config.beads.iter_mut().zip(sample.beads.iter()) {
        *x = Vector3::from(*s);
    }
    if let Some(pose) = config.body.as_mut() {
        pose.position = Vector3::from(sample.position);
        pose.posture = sample.phi;
    }
    config
}
