//! Force histories at web nodes: a prey struggling in the web (issue 19, item 5's "an
//! impulse or force history at any node").
//!
//! A history is a force F(t) (N) at one node, piecewise linear between given times and zero
//! outside them: the prey acts while the history lasts and not before or after (a history
//! that should hold its last value ends with that value at the run's end). Both solvers add
//! F(t) to the node's bead force at every force evaluation — the reference at t_{n+1} in
//! velocity Verlet's second half-kick, the engine at the start of each step, which in the
//! half-kick (Störmer–Verlet) form is the same evaluation — so at equal steps they agree to
//! round-off. A force at a node a leg grips acts on the spider's body through its grip
//! ([`super::BeadModel::generalized_force`]).

use nalgebra::Vector3;

/// A force history at one node: F(t) interpolated linearly between `(times[k], forces[k])`,
/// zero before the first time and after the last.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceHistory {
    /// The node it acts on (index in the web's node list; the bead of the same index).
    pub node: usize,
    /// Times t_k, s, strictly increasing.
    pub times: Vec<f64>,
    /// Forces F_k at those times, N.
    pub forces: Vec<[f64; 3]>,
}

impl ForceHistory {
    /// Why the history cannot be used, if it cannot (the reason a loader prints).
    pub fn check(&self) -> Result<(), String> {
        if self.times.len() != self.forces.len() {
            return Err(format!(
                "{} times but {} forces",
                self.times.len(),
                self.forces.len()
            ));
        }
        if self.times.is_empty() {
            return Err("a force history needs at least one point".into());
        }
        for (k, (t, f)) in self.times.iter().zip(&self.forces).enumerate() {
            if !t.is_finite() || f.iter().any(|v| !v.is_finite()) {
                return Err(format!("point {k} (t = {t} s) is not finite"));
            }
            if k > 0 && *t <= self.times[k - 1] {
                return Err(format!(
                    "point {k}: times must increase strictly ({} s then {t} s)",
                    self.times[k - 1]
                ));
            }
        }
        if self.times[0] < 0.0 {
            return Err(format!(
                "the first time {} s is before the start",
                self.times[0]
            ));
        }
        Ok(())
    }

    /// F(t), N: linear between the points, the point's own force at a single point's time,
    /// zero outside [t_first, t_last].
    pub fn at(&self, t: f64) -> Vector3<f64> {
        let (first, last) = (self.times[0], self.times[self.times.len() - 1]);
        if t < first || t > last {
            return Vector3::zeros();
        }
        let k = self.times.partition_point(|&tk| tk <= t).max(1) - 1;
        if k + 1 == self.times.len() {
            return Vector3::from(self.forces[k]);
        }
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let w = (t - t0) / (t1 - t0);
        Vector3::from(self.forces[k]) * (1.0 - w) + Vector3::from(self.forces[k + 1]) * w
    }

    /// The impulse ∫ F dt over the whole history, N·s (exact for the piecewise-linear F).
    pub fn impulse(&self) -> Vector3<f64> {
        (1..self.times.len())
            .map(|k| {
                0.5 * (self.times[k] - self.times[k - 1])
                    * (Vector3::from(self.forces[k]) + Vector3::from(self.forces[k - 1]))
            })
            .sum()
    }
}

/// Add every history's F(t) to the bead forces (N) of its node.
pub fn add_loads(forces: &mut [Vector3<f64>], loads: &[ForceHistory], t: f64) {
    for load in loads {
        forces[load.node] += load.at(t);
    }
}
