//! The whole web's sample (issue 19): CSV `t,x,y,z,vx,vy,vz,phi` (the spider's, as
//! `web3d`), with every bead's position kept beside it for the node traces and the drawing.

use super::Sample;
use std::sync::Arc;

/// Network sample: the spider's position, velocity and posture, and where every bead of the
/// web is (shared, so that handing samples on does not copy the web).
#[derive(Debug, Clone, PartialEq)]
pub struct NetworkSample {
    /// Time, s.
    pub t: f64,
    /// The spider's centre of mass (a point-mass spider: its node), m.
    pub position: [f64; 3],
    /// Its velocity, m/s.
    pub velocity: [f64; 3],
    /// Leg posture φ, rad (0 for a point-mass spider).
    pub phi: f64,
    /// Position of every bead, m: the web's nodes first (same index as its node list), then
    /// the beads inside threads.
    pub beads: Arc<[[f64; 3]]>,
    /// Velocity of every bead, m/s, in the same order (for the energy and its drift).
    pub bead_velocities: Arc<[[f64; 3]]>,
    /// The bead segments broken by then (indices into the model's segments, increasing;
    /// empty while no thread broke): the drawing leaves them out.
    pub broken: Arc<[usize]>,
}

impl Sample for NetworkSample {
    const COLUMNS: &'static [&'static str] = &["t", "x", "y", "z", "vx", "vy", "vz", "phi"];
    fn time(&self) -> f64 {
        self.t
    }
    fn row(&self) -> Vec<f64> {
        let [x, y, z] = self.position;
        let [vx, vy, vz] = self.velocity;
        vec![self.t, x, y, z, vx, vy, vz, self.phi]
    }
    fn is_finite(&self) -> bool {
        let [x, y, z] = self.position;
        let [vx, vy, vz] = self.velocity;
        [self.t, x, y, z, vx, vy, vz, self.phi]
            .iter()
            .all(|v| v.is_finite())
            && self.beads.iter().flatten().all(|v| v.is_finite())
            && self.bead_velocities.iter().flatten().all(|v| v.is_finite())
    }
    fn position(&self) -> [f64; 3] {
        self.position
    }
}
