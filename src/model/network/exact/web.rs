//! A [`Web`] of the bead model as the exact string network it discretizes: the same nodes,
//! the same threads with the same tension, tangent axial stiffness and mass, so that the
//! bead model's modes and the exact ones are of one system (docs/network-exact.md, "The
//! bead model against the exact solution").

use super::{NetworkError, NetworkNode, PrestressedString, StringNetwork};
use crate::model::network::spider::Spider;
use crate::model::network::web::Web;

impl StringNetwork {
    /// `web` about its reference geometry (its node positions: for a generated web the
    /// prestressed equilibrium), with a point-mass `spider` added to its node's mass.
    ///
    /// Each thread becomes a string of length L = |x_b − x_a|, m, tension T its silk's
    /// tension at that length (eq. 2's (EA₀/ℓ₀)(L − ℓ₀) for the linear law, N), tangent
    /// axial stiffness EA = L·dT/dL = L·T′(ε)/ℓ₀ (EA₀·L/ℓ₀ for the linear law,
    /// [`super::tangent_axial_stiffness`]), N, and mass per length μ = m/L, kg/m — what the
    /// bead model's n segments of ℓ₀/n carry at the same geometry (each at strain
    /// ε = (L − ℓ₀)/ℓ₀, stiffness T′(ε)/(ℓ₀/n) along, T/(L/n) across, beads of m/n).
    /// Kelvin–Voigt damping and drag do not enter the undamped modes, and the rest of the
    /// silk (breaking) none of the linearization.
    ///
    /// Refused: a rigid spider (a body with rotational inertia on rigid legs is not a node
    /// of a string network), and — by [`StringNetwork::validate`] — a slack thread
    /// (tension 0: the linearization of a one-sided thread at rest is not a string) or a
    /// free node linked to no anchor.
    pub fn from_web(web: &Web, spider: Option<&Spider>) -> Result<Self, NetworkError> {
        let mut nodes: Vec<NetworkNode> = web
            .nodes
            .iter()
            .map(|n| NetworkNode {
                position: n.position,
                fixed: n.fixed,
                mass: n.mass,
            })
            .collect();
        match spider {
            Some(Spider::PointMass { node, mass }) => match nodes.get_mut(*node) {
                Some(n) => n.mass += mass,
                None => {
                    return Err(NetworkError::NodeParameter {
                        node: *node,
                        quantity: "spider's node",
                        value: *node as f64,
                        allowed: "a node of the web",
                    });
                }
            },
            Some(Spider::Rigid(_)) => return Err(NetworkError::RigidSpider),
            None => {}
        }
        let strings = web
            .threads
            .iter()
            .enumerate()
            .map(|(t, thread)| {
                let known = thread.ends.iter().all(|&e| e < web.nodes.len());
                // An unknown node is refused by `validate` below, before any length is used.
                let length = if known { web.length(t) } else { f64::NAN };
                let law = web.silk(&thread.kind).law;
                let strain = (length - thread.natural_length) / thread.natural_length;
                PrestressedString {
                    nodes: thread.ends,
                    length,
                    tension: law.tension(thread.ea, strain),
                    axial_stiffness: law.tangent(thread.ea, strain) * length
                        / thread.natural_length,
                    mass_per_length: thread.mass / length,
                }
            })
            .collect();
        let network = Self { nodes, strings };
        network.validate()?;
        Ok(network)
    }
}
