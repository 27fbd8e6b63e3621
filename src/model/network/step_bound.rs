//! What an implicit treatment of the threads' axial stiffness would allow (issue 19, item 7):
//! the explicit step bound left when the axial part k_a ûûᵀ (k_a = dT/dℓ ≈ EA/ℓ₀) of every
//! segment's stiffness is taken implicitly and only its geometric part (T/ℓ)(I − ûûᵀ) — the
//! transverse waves, speed √(T/μ) against the axial √(EA/μ) — is left to the explicit step.
//!
//! An estimate, not an integrator: the bound is Gershgorin's on M⁻¹K_g as
//! [`super::dynamics::fastest_rate`]'s is on M⁻¹K, so the ratio of the two is the step an
//! axially implicit method (e.g. MuJoCo's `discrete`) could take over velocity Verlet's at
//! the same stability margin (docs/benchmarks.md, "The whole web").

use super::beads::{BeadModel, Configuration};

/// A bound of the fastest transverse angular frequency of the bead system about `config`,
/// rad/s: √(max_i Σ_j |K_g,ij| / m_i) over the free beads' coordinates, with K_g the
/// geometric (tension) stiffness: each taut segment's block G = (T/ℓ)(I − ûûᵀ) enters the
/// rows of each free end once on the diagonal and once more off it if its other end is free
/// too (an anchor's coordinates are not in K). Beads gripped by
/// a rigid spider are left out (the body is far heavier than a bead: never the fastest).
pub fn transverse_rate(model: &BeadModel, config: &Configuration) -> f64 {
    let mass = model.mass_matrix(config);
    let tensions = model.tensions(config);
    let mut rows = vec![0.0; model.dofs.count];
    for (s, seg) in model.segments.iter().enumerate() {
        if tensions[s] <= 0.0 {
            continue;
        }
        let (d, l) = model.segment_vector(config, s);
        let u = d / l;
        let g = (tensions[s] / l) * (nalgebra::Matrix3::identity() - u * u.transpose());
        for (k, &bead) in seg.ends.iter().enumerate() {
            if let Some(first) = model.dofs.bead[bead] {
                let blocks = if model.dofs.bead[seg.ends[1 - k]].is_some() {
                    2.0
                } else {
                    1.0
                };
                for i in 0..3 {
                    rows[first + i] += blocks * (0..3).map(|j| g[(i, j)].abs()).sum::<f64>();
                }
            }
        }
    }
    rows.iter()
        .zip(&mass.diagonal)
        .filter(|(_, m)| **m > 0.0)
        .map(|(r, m)| r / m)
        .fold(0.0, f64::max)
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::network::{Discretization, Node, Thread, ThreadKind, Web};
    use nalgebra::Vector3;

    /// A thread between two anchors in two segments: one free bead, whose transverse mode is
    /// exactly ω² = 2T/(ℓ m) (two segments of length ℓ pulling with T) — the bound is exact
    /// there, and ignores the axial stiffness EA/ℓ₀ ≫ T/ℓ.
    #[test]
    fn one_bead_between_anchors_has_the_string_frequency() {
        let (span, natural, ea, mass) = (0.1, 0.09, 0.057, 4e-9);
        let node = |x: f64| Node {
            id: format!("{x}"),
            position: Vector3::new(x, 0.0, 0.0),
            fixed: true,
            mass: 0.0,
        };
        let web = Web {
            nodes: vec![node(0.0), node(span)],
            threads: vec![Thread {
                ends: [0, 1],
                kind: ThreadKind::Radial,
                natural_length: natural,
                ea,
                mass,
            }],
            ..Web::default()
        };
        let model =
            BeadModel::new(&web, None, Discretization::Segments(2), Vector3::zeros()).unwrap();
        let config = model.reference();
        let tension = ea * (span - natural) / natural;
        let bead_mass = model.beads.iter().map(|b| b.mass).fold(0.0, f64::max);
        let exact = (2.0 * tension / (0.5 * span * bead_mass)).sqrt();
        let bound = transverse_rate(&model, &config);
        assert!((bound / exact - 1.0).abs() < 1e-12, "{bound} vs {exact}");
        // The axial bound the explicit step has now is far above it: √(EA/T) times.
        let axial = super::super::dynamics::fastest_rate(&model, &config);
        assert!(axial > 3.0 * bound, "{axial} vs {bound}");
    }
}
