//! Forces, potential energy, tangent stiffness and mass of the bead system.
//!
//! Segment s between beads a and b, d = x_b − x_a, ℓ = |d|, û = d/ℓ, pulls a towards b and b
//! towards a with its tension T (eq. 2 or its silk's law, zero when slack). The potential is
//! V = Σ_s ℓ₀ₛ w(εₛ) − Σ_i m_i g·x_i − m_body g·X with w the law's energy per natural length,
//! and the tangent stiffness K = ∂²V/∂q² in the generalized coordinates is assembled from
//! each taut segment's
//!
//!   k = (dT/dℓ) ûûᵀ + (T/ℓ)(I − ûûᵀ)
//!
//! (elastic along the segment, geometric across it; zero for a slack segment), mapped through
//! each end's Jacobian: the identity for a free bead, [I, −[r]×] onto (X, θ) for a bead
//! gripped at r = T_j − X. A rigid body's rotation adds the geometric term of the forces F_j on
//! its grips, Σ_j (F_j·r_j) I − ½(F_j r_jᵀ + r_j F_jᵀ), the second derivative of −F_j·T_j(θ)
//! under R ← exp([θ]×) R. Tested against finite differences of the forces
//! (tests/network_model.rs).

use super::beads::{BeadModel, Configuration};
use nalgebra::{DMatrix, Matrix3, Vector3};

/// The skew matrix [r]× with [r]× v = r × v.
pub fn skew(r: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

/// A sparse symmetric matrix in the generalized coordinates as (row, column, value)
/// triplets, both triangles, duplicates summed. The pattern depends only on the web (slack
/// segments contribute explicit zeros), so a factorization's symbolic part can be reused.
#[derive(Debug, Clone, PartialEq)]
pub struct Triplets {
    /// Order of the matrix.
    pub order: usize,
    /// The entries.
    pub entries: Vec<(usize, usize, f64)>,
}

impl Triplets {
    /// As a dense matrix (for small webs and tests).
    pub fn to_dense(&self) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(self.order, self.order);
        for &(i, j, v) in &self.entries {
            m[(i, j)] += v;
        }
        m
    }

    fn block(&mut self, row: usize, col: usize, b: &Matrix3<f64>) {
        for i in 0..3 {
            for j in 0..3 {
                self.entries.push((row + i, col + j, b[(i, j)]));
            }
        }
    }
}

/// The lumped mass matrix in the generalized coordinates: diagonal for bead coordinates, a
/// dense block for the rigid body (its mass and inertia, plus the beads it grips, which
/// move with it).
#[derive(Debug, Clone, PartialEq)]
pub struct MassMatrix {
    /// The diagonal, kg; zero on the body's coordinates (see `body`).
    pub diagonal: Vec<f64>,
    /// The body's block (3×3 in kg, or 6×6 with kg·m rotation coupling and kg·m² inertia) and
    /// its first coordinate.
    pub body: Option<(usize, DMatrix<f64>)>,
}

impl MassMatrix {
    /// As a dense matrix.
    pub fn to_dense(&self) -> DMatrix<f64> {
        let mut m = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&self.diagonal));
        if let Some((first, block)) = &self.body {
            let n = block.nrows();
            m.view_mut((*first, *first), (n, n)).copy_from(block);
        }
        m
    }

    /// M v.
    pub fn apply(&self, v: &[f64]) -> Vec<f64> {
        let mut out: Vec<f64> = self.diagonal.iter().zip(v).map(|(m, x)| m * x).collect();
        if let Some((first, block)) = &self.body {
            let n = block.nrows();
            let part = block * nalgebra::DVector::from_column_slice(&v[*first..first + n]);
            out[*first..first + n].copy_from_slice(part.as_slice());
        }
        out
    }
}

/// A segment's forces on its two ends ([`BeadModel::segment_force`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentForce {
    /// Its pull on its first end towards the second, N (on the second end the opposite);
    /// `None` when slack.
    pub pull: Option<Vector3<f64>>,
    /// The air drag's resistance at the first and second end, N (each end's force is minus
    /// this); `None` without drag.
    pub drag: Option<(Vector3<f64>, Vector3<f64>)>,
}

/// One bead's map onto the generalized coordinates: (first coordinate, 3×3 block) pairs,
/// δx = Σ block · δq[first..first + 3].
type BeadJacobian = Vec<(usize, Matrix3<f64>)>;

impl BeadModel {
    /// Segment s's vector d = x_b − x_a, m, and its length ℓ = |d|.
    pub fn segment_vector(&self, config: &Configuration, s: usize) -> (Vector3<f64>, f64) {
        let [a, b] = self.segments[s].ends;
        let d = config.beads[b] - config.beads[a];
        (d, d.norm())
    }

    /// Strain (ℓ − ℓ₀)/ℓ₀ of segment s.
    pub fn segment_strain(&self, config: &Configuration, s: usize) -> f64 {
        let l0 = self.segments[s].natural_length;
        (self.segment_vector(config, s).1 - l0) / l0
    }

    /// Static tension of every segment, N (zero when slack).
    pub fn tensions(&self, config: &Configuration) -> Vec<f64> {
        (0..self.segments.len())
            .map(|s| {
                let seg = &self.segments[s];
                let (_, l) = self.segment_vector(config, s);
                self.silk(s).tension(seg.ea, seg.natural_length, l, 0.0)
            })
            .collect()
    }

    /// Every force on every bead, N: the segments' tensions, gravity on its lumped mass and,
    /// given the beads' velocities (m/s), Kelvin–Voigt damping in the tensions and air drag
    /// (each segment's drag −c_d ℓ v shared half to each end bead, ℓ its current length).
    /// Anchors' and gripped beads' forces are included (the latter act on the body).
    pub fn bead_forces(
        &self,
        config: &Configuration,
        velocities: Option<&[Vector3<f64>]>,
    ) -> Vec<Vector3<f64>> {
        self.intact_bead_forces(config, velocities, None)
    }

    /// [`BeadModel::bead_forces`] without the segments marked in `broken` (threads broken
    /// during a run, [`super::breaking`]).
    pub fn intact_bead_forces(
        &self,
        config: &Configuration,
        velocities: Option<&[Vector3<f64>]>,
        broken: Option<&[bool]>,
    ) -> Vec<Vector3<f64>> {
        let mut f: Vec<Vector3<f64>> = self.beads.iter().map(|b| b.mass * self.gravity).collect();
        for s in 0..self.segments.len() {
            if broken.is_some_and(|b| b[s]) {
                continue;
            }
            let [a, b] = self.segments[s].ends;
            let v = velocities.map(|v| (v[a], v[b]));
            let sf = self.segment_force(s, config.beads[a], config.beads[b], v);
            if let Some(pull) = sf.pull {
                f[a] += pull;
                f[b] -= pull;
            }
            if let Some((da, db)) = sf.drag {
                f[a] -= da;
                f[b] -= db;
            }
        }
        f
    }

    /// The forces of segment s with its ends at `xa`, `xb` (m) moving at `velocities` (m/s;
    /// `None`: static): its pull on end a (on b the opposite), `None` when it carries no
    /// tension — {T_law(ε) + c ℓ̇/ℓ₀}₊ along the segment ([`super::Silk::tension`]) — and its
    /// air drag's resistance at each end, c_d ℓ v / 2 (subtracted from each end's force),
    /// `None` without drag or velocities. Both solvers' segment forces are this.
    pub fn segment_force(
        &self,
        s: usize,
        xa: Vector3<f64>,
        xb: Vector3<f64>,
        velocities: Option<(Vector3<f64>, Vector3<f64>)>,
    ) -> SegmentForce {
        let seg = &self.segments[s];
        let d = xb - xa;
        let l = d.norm();
        let silk = self.silk(s);
        let rate = velocities.map_or(0.0, |(va, vb)| d.dot(&(vb - va)) / l);
        let t = silk.tension(seg.ea, seg.natural_length, l, rate);
        let pull = (t > 0.0).then(|| d * (t / l));
        let drag = match velocities {
            Some((va, vb)) if silk.drag > 0.0 => {
                let c = 0.5 * silk.drag * l;
                Some((c * va, c * vb))
            }
            _ => None,
        };
        SegmentForce { pull, drag }
    }

    /// The generalized force −∂V/∂q from the beads' forces: each free bead's own, and for a
    /// rigid body the sum of its grips' forces plus its weight m g (N), and their torque
    /// Σ (T_j − X) × F_j about X (N·m) if it turns.
    pub fn generalized_force(
        &self,
        config: &Configuration,
        bead_forces: &[Vector3<f64>],
    ) -> Vec<f64> {
        let mut q = vec![0.0; self.dofs.count];
        for (bead, dof) in self.dofs.bead.iter().enumerate() {
            if let Some(d) = *dof {
                q[d..d + 3].copy_from_slice(bead_forces[bead].as_slice());
            }
        }
        if let (Some(d), Some(body), Some(pose)) = (self.dofs.body, self.rigid(), config.body) {
            let mut force = body.mass * self.gravity;
            let mut torque = Vector3::zeros();
            for leg in &body.legs {
                let f = bead_forces[leg.node];
                force += f;
                torque += (config.beads[leg.node] - pose.position).cross(&f);
            }
            q[d..d + 3].copy_from_slice(force.as_slice());
            if self.dofs.turning {
                q[d + 3..d + 6].copy_from_slice(torque.as_slice());
            }
        }
        q
    }

    /// The static generalized force (no velocities): zero at an equilibrium.
    pub fn force(&self, config: &Configuration) -> Vec<f64> {
        self.generalized_force(config, &self.bead_forces(config, None))
    }

    /// Potential energy V, J: the segments' elastic energy and gravity's −m g·x over beads and
    /// body (constant terms of the anchors included).
    pub fn potential(&self, config: &Configuration) -> f64 {
        let elastic: f64 = (0..self.segments.len())
            .map(|s| {
                let seg = &self.segments[s];
                let strain = self.segment_strain(config, s);
                seg.natural_length * self.silk(s).law.energy_per_length(seg.ea, strain)
            })
            .sum();
        let beads: f64 = self
            .beads
            .iter()
            .zip(&config.beads)
            .map(|(b, x)| b.mass * self.gravity.dot(x))
            .sum();
        let body = match (self.rigid(), config.body) {
            (Some(r), Some(pose)) => r.mass * self.gravity.dot(&pose.position),
            _ => 0.0,
        };
        elastic - beads - body
    }

    /// Segment s's 3×3 stiffness k = (dT/dℓ) ûûᵀ + (T/ℓ)(I − ûûᵀ), N/m; zero when slack.
    pub fn segment_stiffness(&self, config: &Configuration, s: usize) -> Matrix3<f64> {
        let seg = &self.segments[s];
        let (d, l) = self.segment_vector(config, s);
        let strain = (l - seg.natural_length) / seg.natural_length;
        if strain <= 0.0 {
            return Matrix3::zeros();
        }
        let law = &self.silk(s).law;
        let tangent = law.tangent(seg.ea, strain) / seg.natural_length;
        let tension_over_length = law.tension(seg.ea, strain) / l;
        let u = d / l;
        let uu = u * u.transpose();
        tangent * uu + tension_over_length * (Matrix3::identity() - uu)
    }

    fn bead_jacobian(&self, config: &Configuration, bead: usize) -> BeadJacobian {
        if let Some(d) = self.dofs.bead[bead] {
            return vec![(d, Matrix3::identity())];
        }
        match (self.grip[bead], self.dofs.body, config.body) {
            (Some(_), Some(d), Some(pose)) => {
                let mut j = vec![(d, Matrix3::identity())];
                if self.dofs.turning {
                    j.push((d + 3, -skew(&(config.beads[bead] - pose.position))));
                }
                j
            }
            _ => Vec::new(),
        }
    }

    /// The tangent stiffness K = ∂²V/∂q², N/m (N, N·m/rad for the body's rotation), as
    /// triplets with a pattern that does not depend on which segments are slack.
    pub fn stiffness(&self, config: &Configuration) -> Triplets {
        self.assemble(config, |s| self.segment_stiffness(config, s))
    }

    /// An upper bound of the tangent stiffness over nearby configurations: every segment
    /// counted taut, with its law's tangent at max(ε, 0) and its tension across it. Its
    /// Gershgorin row sums bound the fastest rate of any coordinate (statics' dynamic
    /// relaxation sizes its fictitious masses with them; an explicit integrator its step).
    pub fn stiffness_bound(&self, config: &Configuration) -> Triplets {
        self.assemble(config, |s| {
            let seg = &self.segments[s];
            let (d, l) = self.segment_vector(config, s);
            let strain = ((l - seg.natural_length) / seg.natural_length).max(f64::MIN_POSITIVE);
            let law = &self.silk(s).law;
            let tangent = law.tangent(seg.ea, strain) / seg.natural_length;
            let tension_over_length = law.tension(seg.ea, strain) / l;
            let u = d / l;
            let uu = u * u.transpose();
            tangent * uu + tension_over_length * (Matrix3::identity() - uu)
        })
    }

    fn assemble(
        &self,
        config: &Configuration,
        segment: impl Fn(usize) -> Matrix3<f64>,
    ) -> Triplets {
        let mut k = Triplets {
            order: self.dofs.count,
            entries: Vec::with_capacity(36 * self.segments.len()),
        };
        let jacobians: Vec<BeadJacobian> = (0..self.beads.len())
            .map(|b| self.bead_jacobian(config, b))
            .collect();
        for s in 0..self.segments.len() {
            let ks = segment(s);
            let [a, b] = self.segments[s].ends;
            for (p, sign_p) in [(a, 1.0), (b, -1.0)] {
                for (q, sign_q) in [(a, 1.0), (b, -1.0)] {
                    let signed = ks * (sign_p * sign_q);
                    for (dp, jp) in &jacobians[p] {
                        for (dq, jq) in &jacobians[q] {
                            k.block(*dp, *dq, &(jp.transpose() * signed * jq));
                        }
                    }
                }
            }
        }
        for d in 0..self.dofs.count {
            // Every diagonal entry present, so a regularized K + τD has the same pattern.
            k.entries.push((d, d, 0.0));
        }
        if let (Some(d), Some(body), Some(pose), true) =
            (self.dofs.body, self.rigid(), config.body, self.dofs.turning)
        {
            let forces = self.bead_forces(config, None);
            let mut g = Matrix3::zeros();
            for leg in &body.legs {
                let f = forces[leg.node];
                let r = config.beads[leg.node] - pose.position;
                g +=
                    f.dot(&r) * Matrix3::identity() - 0.5 * (f * r.transpose() + r * f.transpose());
            }
            k.block(d + 3, d + 3, &g);
        }
        k
    }

    /// The lumped mass matrix in the generalized coordinates at `config` (the body's block
    /// depends on its orientation and grips).
    pub fn mass_matrix(&self, config: &Configuration) -> MassMatrix {
        let mut diagonal = vec![0.0; self.dofs.count];
        for (bead, dof) in self.dofs.bead.iter().enumerate() {
            if let Some(d) = *dof {
                diagonal[d..d + 3].fill(self.beads[bead].mass);
            }
        }
        let body = match (self.dofs.body, self.rigid(), config.body) {
            (Some(d), Some(r), Some(pose)) => {
                let n = if self.dofs.turning { 6 } else { 3 };
                let mut block = DMatrix::zeros(n, n);
                let mut translational = r.mass;
                let mut coupling = Matrix3::zeros();
                let mut rotational = match r.inertia {
                    Some(i) => {
                        pose.orientation.matrix() * i * pose.orientation.matrix().transpose()
                    }
                    None => Matrix3::zeros(),
                };
                for leg in &r.legs {
                    let m = self.beads[leg.node].mass;
                    let rx = skew(&(config.beads[leg.node] - pose.position));
                    translational += m;
                    coupling -= m * rx;
                    rotational -= m * rx * rx;
                }
                block
                    .view_mut((0, 0), (3, 3))
                    .copy_from(&(translational * Matrix3::identity()));
                if self.dofs.turning {
                    block.view_mut((0, 3), (3, 3)).copy_from(&coupling);
                    block
                        .view_mut((3, 0), (3, 3))
                        .copy_from(&coupling.transpose());
                    block.view_mut((3, 3), (3, 3)).copy_from(&rotational);
                }
                Some((d, block))
            }
            _ => None,
        };
        MassMatrix { diagonal, body }
    }

    /// Velocity of every bead, m/s, from the generalized velocity q̇ (gripped beads
    /// v + ω × r, anchors zero).
    pub fn bead_velocities(&self, config: &Configuration, qdot: &[f64]) -> Vec<Vector3<f64>> {
        (0..self.beads.len())
            .map(|b| {
                self.bead_jacobian(config, b)
                    .iter()
                    .map(|(d, j)| j * Vector3::new(qdot[*d], qdot[d + 1], qdot[d + 2]))
                    .sum()
            })
            .collect()
    }
}
