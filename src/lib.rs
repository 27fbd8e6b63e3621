//! webdyn: the defence motions of spiders in their webs — shaking, whirling and vibrating —
//! from the reduced Lagrangian models of the paper (`../shared/paper.md`).
//!
//! Data flow: flags and a scene file become a validated scene ([`scene`]) once, at the
//! edge; the scene is a [`motion::Motion`], and [`motion::run`] sends its parameters to the
//! reduced models ([`model`]), integrated by [`ode`], and/or to the rapier scenes of
//! [`engine`] (which never call the ODE solver); either way the result is an
//! [`outcome::Outcome`] — a [`trajectory::Trajectory`] of samples at a fixed `sample_dt`,
//! the solver's statistics and the run's events — which [`analysis`] summarises and
//! [`record`] writes. Analysis and recorders never know which solver made a trajectory.
//! A command's recordings follow the engine while it runs ([`motion::run_following`]):
//! its samples reach the recorders through a [`feed::SampleFeed`] as they are made.

pub mod analysis;
pub mod cli;
pub mod engine;
pub mod feed;
pub mod interrupt;
pub mod model;
pub mod motion;
pub mod ode;
pub mod outcome;
pub mod record;
pub mod report;
pub mod scene;
pub mod sweep;
pub mod trajectory;
