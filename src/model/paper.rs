//! The paper's printed constants, each with the equation, figure or sentence it comes from.
//! Parameters first, then the printed results the claims table checks against. One place
//! for them, so the models' `paper()` constructors, the claims and the sweeps cannot drift
//! apart (`tests/paper_statements.rs` holds the constructors to these values).

use std::f64::consts::PI;

// ---- Shaking (§2.2, §3.1) ----

/// Eq. (25): spider mass m, kg.
pub const SPIDER_MASS: f64 = 0.2e-3;
/// Eq. (25): height z₀ of the strand anchors above and below the body, m.
pub const ANCHOR_HEIGHT: f64 = 0.2;
/// Eq. (25): the spider's leg length h, m.
pub const SHAKE_LEG_LENGTH: f64 = 0.025;
/// Eq. (26): natural length ℓ₀ = z₀/2 of each strand, m.
pub const SHAKE_NATURAL_LENGTH: f64 = 0.5 * ANCHOR_HEIGHT;
/// §3.1 before eq. (27): Young's modulus E of silk, Pa ("in the region of 2 GPa").
pub const SILK_YOUNGS_MODULUS: f64 = 2e9;
/// §3.1 before eq. (27): radius of a strand, m ("in the region of 3 μm").
pub const STRAND_RADIUS: f64 = 3e-6;
/// Eq. (27): strand stiffness k = EA/ℓ₀ = 18π × 10⁻², N/m.
pub const SHAKE_STIFFNESS: f64 = 18.0 * PI * 1e-2;
/// §3.1 and Figure 2: the leg angle φ₊, degrees.
pub const PHI_PLUS_DEG: f64 = 30.0;
/// Figure 1b and Figure 2: the leg angle φ₋, rad ("φ₋ ≈ 0"; Figure 2 uses 0).
pub const PHI_MINUS: f64 = 0.0;
/// Figure 2: initial displacement x₀, m ("a displacement of 1 mm"), at rest with φ = 0.
pub const FIGURE_2_X0: f64 = 0.001;
/// §3.1 after eq. (26): strands allow "around 300 % extension or more" (Risch), as a
/// fraction of the natural length.
pub const SILK_EXTENSION_LIMIT: f64 = 3.0;
/// Eq. (28): the printed small-amplitude frequency f_a ≈ 8.5 Hz.
pub const PRINTED_FREQUENCY: f64 = 8.5;
/// §3.1 after eq. (28): "a natural frequency of around 8–9 Hz", Hz.
pub const NATURAL_FREQUENCY_RANGE: (f64, f64) = (8.0, 9.0);
/// §3.1: Figure 2 grows "to 10 cm within four oscillations", m.
pub const FIGURE_2_AMPLITUDE: f64 = 0.1;
/// §3.1: Figure 2 grows in four oscillations.
pub const FIGURE_2_OSCILLATIONS: usize = 4;
/// §3.1: the growth "takes just under half a second", s.
pub const FIGURE_2_DURATION: f64 = 0.5;
/// §3.1: "the numerically computed frequency over this period of time is 8.03 Hz".
pub const FIGURE_2_FREQUENCY: f64 = 8.03;

// ---- Whirling (§3.2) ----

/// Eq. (34): gravitational acceleration g, m/s².
pub const GRAVITY: f64 = 9.8;
/// Eq. (34): length ℓ of the load-bearing leg, m.
pub const WHIRL_LEG_LENGTH: f64 = 0.05;
/// Eq. (34): radius b = ℓ/2 of the pivot's circle, m.
pub const PIVOT_RADIUS: f64 = 0.5 * WHIRL_LEG_LENGTH;
/// Figure 4a: ω, rad/s.
pub const FIGURE_4A_OMEGA: f64 = 5.0;
/// Figure 4b: ω, rad/s.
pub const FIGURE_4B_OMEGA: f64 = 9.0;
/// Figure 4c: ω, rad/s.
pub const FIGURE_4C_OMEGA: f64 = 12.0;
/// Figures 4a and 4b: initial (θ, θ̇, ζ, ζ̇), rad and rad/s.
pub const FIGURE_4AB_INITIAL: [f64; 4] = [0.04, 0.01, 0.01, 0.05];
/// Figure 4c: initial (θ, θ̇, ζ, ζ̇), rad and rad/s.
pub const FIGURE_4C_INITIAL: [f64; 4] = [0.02, 0.07, -0.05, 0.01];
/// Figure 4: the runs last 0 < t < 20 s.
pub const FIGURE_4_DURATION: f64 = 20.0;
/// §3.2 after eq. (34): "various values of ω between 5 and 13", rad/s.
pub const WHIRL_OMEGA_RANGE: (f64, f64) = (5.0, 13.0);
/// §3.2 after eq. (34): "(between 0.7 and 2 Hz roughly)", Hz.
pub const WHIRL_FREQUENCY_RANGE: (f64, f64) = (0.7, 2.0);
/// §3.2 after eq. (33): "the resonant value √(g/ℓ) ≈ 14", rad/s.
pub const PRINTED_RESONANCE: f64 = 14.0;

// ---- Vibrating (§2.3, §3.3) ----

/// Eq. (36): spider mass m, kg.
pub const VIBRATE_MASS: f64 = 0.2e-3;
/// Eq. (36): natural length ℓ₀ of each strand, m.
pub const VIBRATE_NATURAL_LENGTH: f64 = 0.17;
/// Eq. (36): pre-stretch a of each strand with the body at the centre, m.
pub const PRESTRETCH: f64 = 0.03;
/// Eq. (36): strand stiffness k = 18π × 10⁻², N/m (per radian of hoop for the continuum).
pub const VIBRATE_STIFFNESS: f64 = 18.0 * PI * 1e-2;
/// §3.3 after eq. (36): starts "within a leg-span of the origin, i.e. up to 0.05 m", m.
pub const LEG_SPAN: f64 = 0.05;
/// Eq. (35): the three-string web's number of strands.
pub const THREE_STRINGS: usize = 3;
/// Figure 5a: initial (x, ẋ, y, ẏ), m and m/s.
pub const FIGURE_5A_INITIAL: [f64; 4] = [0.02, 0.0, 0.05, 0.0];
/// Figure 5b: initial (x, ẋ, y, ẏ), m and m/s.
pub const FIGURE_5B_INITIAL: [f64; 4] = [0.0, 0.03, -0.02, 0.0];
/// Figure 5: the runs last 0 < t < 3 s.
pub const FIGURE_5_DURATION: f64 = 3.0;
/// §4: the webs of the box-versus-loop statement, "three, four and six string models".
pub const DISCUSSION_STRING_COUNTS: [usize; 3] = [3, 4, 6];
