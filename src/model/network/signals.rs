//! What the spider feels on the whole web (issue 19's questions (b) and (c)): the energy of
//! a run split between the spider and the threads, the waves' speeds along a thread, and the
//! arrival of a disturbance at a node.
//!
//! - **Energy split.** The mechanical energy of a sample is the spider's kinetic energy
//!   ½ m |V|² (a point mass: its node's own mass m, a rigid body: the body's), the threads'
//!   kinetic energy ½ Σ m_b |v_b|² over the beads' thread mass (a gripped or spider bead's
//!   lumped thread mass included: it is thread), the threads' elastic energy
//!   Σ_s ℓ₀ₛ w(εₛ) (eq. 2: w = ½ EA ε² per natural length) and gravity's −Σ m g·x. Measured
//!   above the loaded equilibrium, the spider's share and the threads' say where the work of
//!   §3.1's posture switches goes.
//! - **Wave speeds.** A prestressed thread of tension T, mass per length μ = m/ℓ (current
//!   length) and per natural length μ₀ = m/ℓ₀ carries transverse waves at √(T/μ) and axial
//!   ones at √(EA/μ₀) (docs/network.md, "Convergence of the bead model"; the string
//!   network's exact modes, docs/network-exact.md, use the same two speeds).
//! - **Arrival.** A bead chain spreads a front (its dispersion, docs/network.md): the
//!   arrival of a disturbance is the first time its size passes a stated fraction of its
//!   largest over the window.

use super::beads::{BeadModel, Configuration};
use super::spider::Spider;
use super::web::Web;
use crate::trajectory::NetworkSample;
use nalgebra::Vector3;

/// The mechanical energy of a sample by where it is, J.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EnergySplit {
    /// The spider's kinetic energy ½ m |V|² (its own mass only), J.
    pub spider_kinetic: f64,
    /// The threads' kinetic energy ½ Σ m_b |v_b|² over the beads' thread mass, J.
    pub thread_kinetic: f64,
    /// The threads' elastic energy Σ ℓ₀ w(ε) (eq. 2), J.
    pub elastic: f64,
    /// Gravity's potential −Σ m g·x over beads, spider and body, J.
    pub gravity: f64,
}

impl EnergySplit {
    /// The whole mechanical energy, J.
    pub fn total(&self) -> f64 {
        self.spider_kinetic + self.thread_kinetic + self.elastic + self.gravity
    }

    /// This split less `base`'s (e.g. the loaded equilibrium's), term by term, J.
    pub fn above(&self, base: &EnergySplit) -> EnergySplit {
        EnergySplit {
            spider_kinetic: self.spider_kinetic - base.spider_kinetic,
            thread_kinetic: self.thread_kinetic - base.thread_kinetic,
            elastic: self.elastic - base.elastic,
            gravity: self.gravity - base.gravity,
        }
    }
}

/// The energy split of the web in `config` moving with bead velocities `velocities` (m/s,
/// one per bead) and the rigid body's velocity `body_velocity` (m/s; ignored for a point
/// mass, whose velocity is its bead's).
pub fn energy_split(
    model: &BeadModel,
    config: &Configuration,
    velocities: &[Vector3<f64>],
    body_velocity: Vector3<f64>,
) -> EnergySplit {
    // The point-mass spider's own mass sits in its bead's lumped mass: split it off.
    let (spider_bead, spider_mass) = match &model.spider {
        Some(Spider::PointMass { node, mass }) => (Some(*node), *mass),
        _ => (None, 0.0),
    };
    let mut split = EnergySplit::default();
    for (b, (bead, v)) in model.beads.iter().zip(velocities).enumerate() {
        let v2 = v.norm_squared();
        let thread_mass = if Some(b) == spider_bead {
            split.spider_kinetic += 0.5 * spider_mass * v2;
            bead.mass - spider_mass
        } else {
            bead.mass
        };
        split.thread_kinetic += 0.5 * thread_mass * v2;
        split.gravity -= bead.mass * model.gravity.dot(&config.beads[b]);
    }
    if let (Some(r), Some(pose)) = (model.rigid(), config.body) {
        split.spider_kinetic += 0.5 * r.mass * body_velocity.norm_squared();
        split.gravity -= r.mass * model.gravity.dot(&pose.position);
    }
    split.elastic = (0..model.segments.len())
        .map(|s| {
            let seg = &model.segments[s];
            seg.natural_length
                * model
                    .silk(s)
                    .law
                    .energy_per_length(seg.ea, model.segment_strain(config, s))
        })
        .sum();
    split
}

/// [`energy_split`] of a recorded sample (the configuration it shows, its beads' velocities
/// and the spider's).
pub fn sample_energy_split(model: &BeadModel, sample: &NetworkSample) -> EnergySplit {
    let config = super::dynamics::sample_config(model, sample);
    let velocities: Vec<Vector3<f64>> = sample
        .bead_velocities
        .iter()
        .map(|v| Vector3::from(*v))
        .collect();
    energy_split(model, &config, &velocities, Vector3::from(sample.velocity))
}

/// A thread's two wave speeds, m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveSpeeds {
    /// Transverse √(T/μ), μ = m/ℓ: the string's.
    pub transverse: f64,
    /// Axial √(EA/μ₀), μ₀ = m/ℓ₀: the rod's (through the material, at natural length).
    pub axial: f64,
}

/// The wave speeds of thread `thread` of `web` (split into `model`'s segments) in `config`:
/// its tension the mean over its segments (equal along a thread at rest), its current
/// length the sum of theirs, its mass, natural length and EA the web's. `None` for a massless
/// thread (its waves are instantaneous) or an index out of range.
pub fn wave_speeds(
    model: &BeadModel,
    web: &Web,
    config: &Configuration,
    thread: usize,
) -> Option<WaveSpeeds> {
    let t = web.threads.get(thread)?;
    let range = model.thread_segments.get(thread)?.clone();
    if t.mass.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) || range.is_empty() {
        return None;
    }
    let length: f64 = range
        .clone()
        .map(|s| model.segment_vector(config, s).1)
        .sum();
    let tensions = model.tensions(config);
    let tension = range.clone().map(|s| tensions[s]).sum::<f64>() / range.len() as f64;
    Some(WaveSpeeds {
        transverse: (tension * length / t.mass).sqrt(),
        axial: (t.ea * t.natural_length / t.mass).sqrt(),
    })
}

/// The first time at which |values| reaches `fraction` of its largest over the samples, s:
/// the arrival of a disturbance (values: a node's displacement from its start, or a
/// tension's change). `None` if the values never move.
pub fn arrival_time(times: &[f64], values: &[f64], fraction: f64) -> Option<f64> {
    let largest = values.iter().map(|v| v.abs()).fold(0.0, f64::max);
    if largest.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    times
        .iter()
        .zip(values)
        .find(|(_, v)| v.abs() >= fraction * largest)
        .map(|(t, _)| *t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::network::dynamics::{State, displace_spider, sample, sample_energy};
    use crate::model::network::{Discretization, OrbWeb};

    /// The split sums to the mechanical energy `dynamics::sample_energy` computes (kinetic
    /// plus potential, gravity's included) on a moving web with massive threads, and the
    /// spider's kinetic energy is its own mass's alone.
    #[test]
    fn the_split_adds_up_to_the_mechanical_energy() {
        let orb = OrbWeb {
            radials: 5,
            rings: 2,
            ..OrbWeb::default()
        };
        let generated = orb.generate().unwrap();
        let spider = Spider::PointMass {
            node: generated.hub[0],
            mass: 2e-4,
        };
        let model = BeadModel::new(
            &generated.web,
            Some(spider),
            Discretization::Segments(3),
            Vector3::new(0.0, -9.8, 0.0),
        )
        .unwrap();
        let mut state = State::at_rest(&model, model.reference());
        displace_spider(
            &model,
            &mut state,
            Vector3::new(0.0, 1e-3, 2e-3),
            Vector3::new(0.01, 0.0, 0.02),
        );
        for (i, v) in state.velocity.iter_mut().enumerate() {
            *v += 1e-3 * ((i % 7) as f64 - 3.0);
        }
        let s = sample(&model, &state, 0.0);
        let split = sample_energy_split(&model, &s);
        let (kinetic, potential) = sample_energy(&model, &s);
        let total = kinetic + potential;
        assert!(
            (split.total() - total).abs() <= 1e-12 * (kinetic.abs() + potential.abs()),
            "{split:?} vs {total}"
        );
        let v = Vector3::from(s.velocity);
        assert!((split.spider_kinetic - 0.5 * 2e-4 * v.norm_squared()).abs() < 1e-18);
        assert!(split.thread_kinetic > 0.0 && split.elastic > 0.0);
    }

    /// A radial thread of the generated web at rest: √(T/μ) and √(EA/μ₀) from its own
    /// tension, mass and natural length (the orb web's prestress T = 5 mN on the innermost).
    #[test]
    fn the_wave_speeds_are_the_strings_and_the_rods() {
        let orb = OrbWeb {
            radials: 6,
            rings: 2,
            ..OrbWeb::default()
        };
        let generated = orb.generate().unwrap();
        let model = BeadModel::new(
            &generated.web,
            None,
            Discretization::Segments(4),
            Vector3::zeros(),
        )
        .unwrap();
        let config = model.reference();
        let t = generated
            .web
            .threads
            .iter()
            .position(|t| {
                t.kind == super::super::ThreadKind::Radial && t.ends.contains(&generated.hub[0])
            })
            .unwrap();
        let thread = &generated.web.threads[t];
        let c = wave_speeds(&model, &generated.web, &config, t).unwrap();
        let length = (generated.web.nodes[thread.ends[0]].position
            - generated.web.nodes[thread.ends[1]].position)
            .norm();
        let mu = thread.mass / length;
        assert!((c.transverse - (orb.radial.tension / mu).sqrt()).abs() < 1e-9 * c.transverse);
        let mu0 = thread.mass / thread.natural_length;
        assert!((c.axial - (thread.ea / mu0).sqrt()).abs() < 1e-12 * c.axial);
        // The paper's silk: ≈ 1.2 km/s axially (docs/network.md).
        assert!((1100.0..1400.0).contains(&c.axial), "{}", c.axial);
    }

    #[test]
    fn an_arrival_is_the_first_crossing_of_the_fraction() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let v = [0.0, 0.005, -0.2, 1.0, -0.5];
        assert_eq!(arrival_time(&t, &v, 0.01), Some(2.0));
        assert_eq!(arrival_time(&t, &v, 0.5), Some(3.0));
        assert_eq!(arrival_time(&t, &[0.0; 5], 0.01), None);
    }
}
