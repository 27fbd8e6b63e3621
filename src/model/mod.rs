//! The paper's reduced models: pure functions of state and parameters, no I/O, no engine.
//! Each file is one motion; `solve` integrates it with [`crate::ode`].

pub mod continuum;
pub mod paper;
pub mod shake;
pub mod vibrate;
pub mod web3d;
pub mod whirl;

/// Eq. (2): tension k{ℓ − ℓ₀}₊ of a strand of stiffness k (N/m), natural length ℓ₀ and
/// length ℓ (m), N — exactly zero when slack. Every strand of every model and of the engine
/// pulls with this.
pub fn strand_tension(stiffness: f64, natural_length: f64, length: f64) -> f64 {
    stiffness * (length - natural_length).max(0.0)
}

/// Elastic energy ½k{ℓ − ℓ₀}₊² of one strand, J (the potential of eq. 2's force).
pub fn strand_energy(stiffness: f64, natural_length: f64, length: f64) -> f64 {
    let stretch = (length - natural_length).max(0.0);
    0.5 * stiffness * stretch * stretch
}
