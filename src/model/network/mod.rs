//! The whole web as a network of silk threads with the spider on it (issue 19): the model
//! behind the `network` motion. Physics only, no I/O.
//!
//! - [`web`]: nodes (position, anchor, point mass) and threads (ends, kind, natural length,
//!   EA, mass), with the silk of each kind; validation with reasons a loader can place.
//! - [`silk`]: eq. (2)'s one-sided linear law, stress–strain curves, breaking strain,
//!   Kelvin–Voigt damping, air drag.
//! - [`beads`]: each thread split into segments whose beads carry its mass (lumped), the
//!   generalized coordinates, configurations.
//! - [`spider`]: a point mass at a node, or a rigid body gripping nodes with legs of length h
//!   at posture φ (§2.2, `model::web3d`).
//! - [`forces`]: forces, potential, tangent stiffness (elastic + geometric) and lumped mass.
//! - [`prestress`], [`orb`], [`radial`]: the rule ℓ₀ = ℓ/(1 + ε(T)), generated orb webs, and
//!   the paper's radial webs (§2.2's strand, eq. 35's three strings, N regular strands).
//! - [`statics`]: the loaded equilibrium (Newton with line search, dynamic relaxation).
//! - [`exact`]: the exact natural frequencies of the same web as a network of prestressed
//!   strings with distributed mass (dynamic stiffness, Wittrick–Williams): the reference
//!   the bead modes converge to (docs/network-exact.md).
//! - [`dynamics`]: the reference integrator (velocity Verlet inside the fastest mode's
//!   stability bound), the spider's starts and a node's impulse.
//! - [`loads`]: force histories at nodes (a prey struggling), piecewise linear in time.
//! - [`breaking`]: threads breaking during a run (the segment past its breaking strain).
//! - [`step_bound`]: the explicit step an implicit treatment of the axial stiffness would
//!   leave (the transverse waves' bound).
//! - [`signals`]: a run's energy split between spider and threads, a thread's transverse
//!   and axial wave speeds, a disturbance's arrival at a node (issue 19's (b) and (c)).
//! - [`modes`]: natural frequencies and shapes (dense, or shift-invert Lanczos on a sparse
//!   Cholesky), with each mode's in-plane share of kinetic energy.
//!
//! The derivations and the measured convergence orders are in docs/network.md.

pub mod beads;
pub mod breaking;
pub mod dynamics;
pub mod exact;
pub mod forces;
pub mod loads;
pub mod modes;
pub mod orb;
pub mod prestress;
pub mod radial;
pub mod signals;
pub mod silk;
pub mod sparse;
pub mod spider;
pub mod statics;
pub mod step_bound;
pub mod web;

pub use beads::{BeadModel, Configuration, Discretization, Pose};
pub use breaking::Break;
pub use loads::ForceHistory;
pub use modes::{EigenMethod, ModeOptions, Modes, modes};
pub use orb::{GeneratedWeb, Hub, KindSpec, OrbWeb};
pub use silk::{Silk, SilkLaw, StressStrain};
pub use spider::{Leg, RigidSpider, Spider};
pub use statics::{Equilibrium, StaticsOptions, equilibrium};
pub use web::{Node, Thread, ThreadKind, Web, WebError, WebItem};
