//! Exact natural frequencies and mode shapes of a network of prestressed elastic strings
//! with distributed mass — the reference the bead model's modes converge to (issue 19,
//! item 4). Derivation, literature and validation: docs/network-exact.md.
//!
//! Each string, linearized about its straight equilibrium, carries a longitudinal wave at
//! √(EA/μ) and two transverse waves at √(T/μ); their exact solutions give its dynamic
//! stiffness ([`member`]), assembled at the nodes with the point masses' −mω² into the
//! network's D(ω) ([`stiffness`]). The natural frequencies are the ω where D(ω) is
//! singular, counted without a miss by the Wittrick–Williams algorithm and located by
//! bisection on that count ([`spectrum`]).

pub mod family;
pub mod member;
pub mod mode;
pub mod spectrum;
pub mod stiffness;
pub mod web;

pub use family::{FamilyBasis, WaveFamily};
pub use member::{EndStiffness, WaveFamilyMember};
pub use mode::ModeShape;
pub use spectrum::NetworkSpectrum;

use nalgebra::Vector3;
use std::f64::consts::TAU;

/// A string's length may differ from the distance between its nodes by this fraction (the
/// two are the same quantity given twice; a larger gap is a transcription error).
pub const LENGTH_TOLERANCE: f64 = 1e-9;

/// A node of the network in its equilibrium.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NetworkNode {
    /// Position in the equilibrium, m.
    pub position: Vector3<f64>,
    /// An anchor: the node does not move.
    pub fixed: bool,
    /// Point mass at the node, kg (0 for none; a fixed node's is ignored).
    pub mass: f64,
}

/// A straight string between two nodes, taut in the equilibrium.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrestressedString {
    /// Indices of its two nodes in [`StringNetwork::nodes`]; ξ runs from the first.
    pub nodes: [usize; 2],
    /// Length L in the equilibrium, m (the distance between its nodes).
    pub length: f64,
    /// Tension T in the equilibrium, N (> 0).
    pub tension: f64,
    /// Axial stiffness EA, N: the tangent L·dT/dL at the equilibrium, so that a small
    /// stretch δL changes the tension by EA·δL/L and the longitudinal wave runs at √(EA/μ).
    /// For eq. (2)'s thread of natural length ℓ₀ and stiffness EA₀/ℓ₀ it is EA₀·L/ℓ₀
    /// ([`tangent_axial_stiffness`]); nlevp_webs' k·s (docs/network-exact.md).
    pub axial_stiffness: f64,
    /// Mass per unit length μ in the equilibrium, kg/m (≥ 0; 0 is a massless spring).
    pub mass_per_length: f64,
}

impl PrestressedString {
    /// Eq. (2)'s thread between `nodes`, of natural length `natural_length` ℓ₀, m, axial
    /// stiffness `ea` EA₀, N (spring constant EA₀/ℓ₀), and whole mass `mass`, kg, stretched
    /// to `length` L > ℓ₀, m: T = EA₀(L − ℓ₀)/ℓ₀, EA = EA₀·L/ℓ₀
    /// ([`tangent_axial_stiffness`]), μ = mass/L.
    pub fn from_thread(
        nodes: [usize; 2],
        length: f64,
        natural_length: f64,
        ea: f64,
        mass: f64,
    ) -> Self {
        Self {
            nodes,
            length,
            tension: ea * (length - natural_length) / natural_length,
            axial_stiffness: tangent_axial_stiffness(ea, natural_length, length),
            mass_per_length: mass / length,
        }
    }

    /// The longitudinal wave: P = EA.
    pub fn longitudinal(&self) -> WaveFamilyMember {
        WaveFamilyMember {
            wave_stiffness: self.axial_stiffness,
            mass_per_length: self.mass_per_length,
            length: self.length,
        }
    }

    /// A transverse wave: P = T.
    pub fn transverse(&self) -> WaveFamilyMember {
        WaveFamilyMember {
            wave_stiffness: self.tension,
            mass_per_length: self.mass_per_length,
            length: self.length,
        }
    }
}

/// The tangent axial stiffness L·dT/dL, N, of eq. (2)'s thread T = (EA₀/ℓ₀)(L − ℓ₀) of
/// natural length `natural_length` ℓ₀, m, and axial stiffness `ea` EA₀, N, at length
/// `length` L, m: EA₀·L/ℓ₀. (The wave equation in the stretched coordinate: a material
/// element of the thread carries μ₀ = μL/ℓ₀ per unit natural length and
/// μ₀ ü = EA₀ u_XX = EA₀ (L/ℓ₀)² u_ξξ, so μ ü = EA₀ (L/ℓ₀) u_ξξ.)
pub fn tangent_axial_stiffness(ea: f64, natural_length: f64, length: f64) -> f64 {
    ea * length / natural_length
}

/// A prestressed string network in its equilibrium configuration.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StringNetwork {
    /// The nodes; strings refer to them by index.
    pub nodes: Vec<NetworkNode>,
    /// The strings.
    pub strings: Vec<PrestressedString>,
}

/// Why a network cannot be analysed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NetworkError {
    /// A string refers to a node that does not exist.
    #[error("string {string}: node {node} does not exist (the network has {count} nodes)")]
    NodeOutOfRange {
        string: usize,
        node: usize,
        count: usize,
    },
    /// A string joins a node to itself.
    #[error("string {string} joins node {node} to itself")]
    SelfLoop { string: usize, node: usize },
    /// A string's parameter is outside its range.
    #[error("string {string}: {quantity} = {value} is outside its range ({allowed})")]
    StringParameter {
        string: usize,
        quantity: &'static str,
        value: f64,
        allowed: &'static str,
    },
    /// A node's parameter is outside its range.
    #[error("node {node}: {quantity} = {value} is outside its range ({allowed})")]
    NodeParameter {
        node: usize,
        quantity: &'static str,
        value: f64,
        allowed: &'static str,
    },
    /// A string's length is not the distance between its nodes.
    #[error(
        "string {string}: length {length} m differs from the distance {distance} m between its nodes"
    )]
    LengthMismatch {
        string: usize,
        length: f64,
        distance: f64,
    },
    /// A free node no string path links to an anchor (it would move rigidly, at 0 Hz).
    #[error("node {node} is free and not connected to any fixed node")]
    Unanchored { node: usize },
    /// A planar family asked of a network that is not planar.
    #[error(
        "the {family} family needs a planar network: node {node} is {distance} m off the best plane (allowed {tolerance} m)"
    )]
    NotPlanar {
        family: &'static str,
        node: usize,
        distance: f64,
        tolerance: f64,
    },
    /// A web with a rigid spider asked as a string network ([`StringNetwork::from_web`]).
    #[error(
        "a rigid spider on legs is not part of a string network (a body with rotational inertia on rigid legs): the exact reference takes the web alone or a point-mass spider"
    )]
    RigidSpider,
    /// A mode shape asked at a frequency where a string resonates with its ends held.
    #[error(
        "string {string} resonates with its ends held at {omega} rad/s: the exact mode lives inside strings and their end values do not determine it"
    )]
    MemberResonance { string: usize, omega: f64 },
}

impl StringNetwork {
    /// Checks indices, ranges, lengths and anchoring (every free node linked to a fixed one).
    pub fn validate(&self) -> Result<(), NetworkError> {
        let count = self.nodes.len();
        for (node, n) in self.nodes.iter().enumerate() {
            for (quantity, value) in [
                ("x", n.position.x),
                ("y", n.position.y),
                ("z", n.position.z),
            ] {
                if !value.is_finite() {
                    return Err(NetworkError::NodeParameter {
                        node,
                        quantity,
                        value,
                        allowed: "finite, m",
                    });
                }
            }
            if !(n.mass >= 0.0 && n.mass.is_finite()) {
                return Err(NetworkError::NodeParameter {
                    node,
                    quantity: "mass",
                    value: n.mass,
                    allowed: "finite and >= 0, kg",
                });
            }
        }
        for (string, s) in self.strings.iter().enumerate() {
            for node in s.nodes {
                if node >= count {
                    return Err(NetworkError::NodeOutOfRange {
                        string,
                        node,
                        count,
                    });
                }
            }
            if s.nodes[0] == s.nodes[1] {
                return Err(NetworkError::SelfLoop {
                    string,
                    node: s.nodes[0],
                });
            }
            for (quantity, value, allowed) in [
                ("length", s.length, "finite and > 0, m"),
                ("tension", s.tension, "finite and > 0, N"),
                ("axial_stiffness", s.axial_stiffness, "finite and > 0, N"),
            ] {
                if !(value > 0.0 && value.is_finite()) {
                    return Err(NetworkError::StringParameter {
                        string,
                        quantity,
                        value,
                        allowed,
                    });
                }
            }
            if !(s.mass_per_length >= 0.0 && s.mass_per_length.is_finite()) {
                return Err(NetworkError::StringParameter {
                    string,
                    quantity: "mass_per_length",
                    value: s.mass_per_length,
                    allowed: "finite and >= 0, kg/m",
                });
            }
            let distance =
                (self.nodes[s.nodes[1]].position - self.nodes[s.nodes[0]].position).norm();
            if (distance - s.length).abs() > LENGTH_TOLERANCE * s.length {
                return Err(NetworkError::LengthMismatch {
                    string,
                    length: s.length,
                    distance,
                });
            }
        }
        self.check_anchored()
    }

    /// Every free node reached from an anchor through strings (a breadth-first search).
    fn check_anchored(&self) -> Result<(), NetworkError> {
        let mut neighbours = vec![Vec::new(); self.nodes.len()];
        for s in &self.strings {
            neighbours[s.nodes[0]].push(s.nodes[1]);
            neighbours[s.nodes[1]].push(s.nodes[0]);
        }
        let mut reached: Vec<bool> = self.nodes.iter().map(|n| n.fixed).collect();
        let mut queue: Vec<usize> = (0..self.nodes.len()).filter(|&i| reached[i]).collect();
        while let Some(node) = queue.pop() {
            for &next in &neighbours[node] {
                if !reached[next] {
                    reached[next] = true;
                    queue.push(next);
                }
            }
        }
        match reached.iter().position(|r| !r) {
            Some(node) => Err(NetworkError::Unanchored { node }),
            None => Ok(()),
        }
    }

    /// Unit vector û from a string's first node to its second.
    pub fn direction(&self, string: usize) -> Vector3<f64> {
        let [a, b] = self.strings[string].nodes;
        (self.nodes[b].position - self.nodes[a].position).normalize()
    }

    /// A string between nodes `a` and `b` of this network, its length the distance between
    /// them: tension `tension`, N, tangent axial stiffness `axial_stiffness`, N, mass per unit
    /// length `mass_per_length`, kg/m.
    pub fn string_between(
        &self,
        a: usize,
        b: usize,
        tension: f64,
        axial_stiffness: f64,
        mass_per_length: f64,
    ) -> PrestressedString {
        PrestressedString {
            nodes: [a, b],
            length: (self.nodes[b].position - self.nodes[a].position).norm(),
            tension,
            axial_stiffness,
            mass_per_length,
        }
    }
}

/// The first `count` natural angular frequencies of `network`'s `family`, rad/s, ascending,
/// each as often as its multiplicity (fewer if the network has fewer: massless strings
/// carry no modes of their own).
pub fn natural_frequencies(
    network: &StringNetwork,
    family: WaveFamily,
    count: usize,
) -> Result<Vec<f64>, NetworkError> {
    Ok(NetworkSpectrum::new(network, family)?.frequencies(count))
}

/// [`natural_frequencies`] in Hz: ω/2π.
pub fn natural_frequencies_hz(
    network: &StringNetwork,
    family: WaveFamily,
    count: usize,
) -> Result<Vec<f64>, NetworkError> {
    Ok(natural_frequencies(network, family, count)?
        .into_iter()
        .map(|omega| omega / TAU)
        .collect())
}
