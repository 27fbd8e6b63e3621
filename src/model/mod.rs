//! The paper's reduced models: pure functions of state and parameters, no I/O, no engine.
//! Each file is one motion; `solve` integrates it with [`crate::ode`].

pub mod continuum;
pub mod paper;
pub mod shake;
pub mod vibrate;
pub mod whirl;
