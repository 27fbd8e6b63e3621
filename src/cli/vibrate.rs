//! `vibrate`: in-plane vibration on radial strands (§2.3, §3.3, Figure 5, appendix A).

use super::{CliError, CommonArgs};
use crate::analysis;
use crate::engine;
use crate::model::vibrate::{self, StrandWeb, Web};
use crate::scene::{self, Overrides, VibrateScene};
use crate::trajectory::{Trajectory, VibrateSample};
use clap::Parser;
use std::fmt::Write;

/// Vibrate in the plane of the web on N radial strands that pull only when stretched
/// (eq. 15), or on the continuum web of infinitely many strands (--strings inf, eq. 23;
/// ODE-only: it has no strands for the engine, so --solver engine with it is refused).
/// Without --scene, runs Figure 5a: three strings (eq. 35), eq. (36)'s parameters, initial
/// condition (0.02, 0, 0.05, 0), 3 s.
#[derive(Debug, Parser)]
#[command(name = "vibrate", version)]
pub struct VibrateArgs {
    #[command(flatten)]
    /// The flags every command takes.
    pub common: CommonArgs,
    /// Number of strands of a regular web (one straight up, as in eq. 35), or `inf` for
    /// the continuum web [default: 3].
    #[arg(long, value_name = "N|inf", value_parser = parse_strings)]
    pub strings: Option<Strings>,
    /// Initial condition x, ẋ, y, ẏ (m, m/s) [default: 0.02,0,0.05,0].
    #[arg(long, value_name = "X,VX,Y,VY", allow_negative_numbers = true,
          value_parser = |s: &str| super::parse_list(s, 4, "(x,vx,y,vy)"))]
    pub ic: Option<super::NumberList>,
    /// Pre-stretch a of each strand with the body at the centre, m [default: 0.03].
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub stretch: Option<f64>,
}

/// `--strings`: a number of strands or the continuum.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Strings {
    /// N strands.
    Count(usize),
    /// Infinitely many (appendix A).
    Infinite,
}

fn parse_strings(text: &str) -> Result<Strings, String> {
    if text == "inf" {
        return Ok(Strings::Infinite);
    }
    match text.parse::<usize>() {
        Ok(n) if n >= 1 => Ok(Strings::Count(n)),
        _ => Err(format!(
            "expected a whole number of strands ≥ 1 or `inf`, got \"{text}\""
        )),
    }
}

/// Load the scene and apply the flags.
pub fn scene(args: &VibrateArgs) -> Result<VibrateScene, CliError> {
    let mut overrides = Overrides::default();
    args.common.overrides(&mut overrides);
    match args.strings {
        Some(Strings::Infinite) => {
            overrides.text("vibrate.web", "--strings", Some("continuum".into()))
        }
        Some(Strings::Count(n)) => {
            overrides.text("vibrate.web", "--strings", Some("regular".into()));
            overrides.number("vibrate.strings", "--strings", Some(n as f64));
        }
        None => {}
    }
    overrides.list("vibrate.initial", "--ic", args.ic.clone().map(|l| l.0));
    overrides.number("vibrate.stretch", "--stretch", args.stretch);
    Ok(scene::load_vibrate(
        args.common.scene.as_deref(),
        &overrides,
    )?)
}

/// Run the `vibrate` command: the ODE, the engine or both, then summary and CSV. The
/// continuum web is ODE-only: `--solver engine` with it is bad input, and `both` runs the
/// ODE alone with a note.
pub fn run(args: VibrateArgs) -> Result<(), CliError> {
    let scene = scene(&args)?;
    let strands = match &scene.web {
        Web::Strands(w) => Some(w),
        Web::Continuum(_) => None,
    };
    if strands.is_none() && args.common.solver == super::SolverChoice::Engine {
        return Err(CliError::BadInput(
            "--solver engine: the continuum web (--strings inf, eq. 23) is a closed-form force with no strands to simulate; it is ODE-only (use --solver ode, or a finite --strings N)".into(),
        ));
    }
    args.common.check_outputs(&scene)?;
    let ode = args.common.runs_ode().then(|| {
        vibrate::solve(
            &scene.web,
            &scene.initial,
            scene.run.t_end,
            &scene.run.ode(),
        )
    });
    let engine = match strands {
        Some(web) if args.common.runs_engine() => {
            let settings = super::engine_settings(&scene.run, engine::defaults::VIBRATE_DT);
            let e = engine::vibrate::run(
                web,
                &scene.initial,
                scene.run.t_end,
                scene.run.sample_dt,
                &settings,
            );
            Some(e)
        }
        _ => None,
    };
    super::say(&model_summary(&scene));
    if let Some(o) = &ode {
        super::say("[ode]\n");
        super::say(&summary(&scene, o));
    }
    if strands.is_none() && args.common.runs_engine() {
        super::say("[engine: skipped — the continuum web is ODE-only]\n");
    }
    let engine = engine.map(|e| {
        super::say(
            &(format!(
                "[engine: rapier, {} steps of {:.3e} s]",
                e.stats.steps, e.stats.dt
            ) + "\n"),
        );
        super::say(&summary(&scene, &e.trajectory));
        e.trajectory
    });
    if let (Some(o), Some(e)) = (&ode, &engine) {
        super::say(&super::agreement_summary(
            o,
            e,
            [frequency(o), frequency(e)],
            [energy_drift(&scene, o), energy_drift(&scene, e)],
            "(energy, relative)",
        ));
    }
    for t in [&ode, &engine].into_iter().flatten() {
        super::write_csv(&args.common, t)?;
    }
    super::write_recordings(&args.common, &scene, ode.as_ref(), engine.as_ref())?;
    for t in [&ode, &engine].into_iter().flatten() {
        super::failure(t)?;
    }
    Ok(())
}

/// Frequency of y between its maxima, Hz.
fn frequency(trajectory: &Trajectory<VibrateSample>) -> Option<f64> {
    let col = |name: &str| trajectory.column(name).unwrap_or_default();
    analysis::frequency(&analysis::turning_points(
        &trajectory.times(),
        &col("y"),
        &col("vy"),
    ))
}

/// Largest relative change of the energy along a run.
fn energy_drift(scene: &VibrateScene, trajectory: &Trajectory<VibrateSample>) -> f64 {
    let energy: Vec<f64> = trajectory
        .samples
        .iter()
        .map(|s| scene.web.energy(s.x, s.y, s.vx, s.vy))
        .collect();
    let e0 = energy.first().copied().unwrap_or(0.0);
    analysis::drift(&energy) / e0.abs().max(f64::MIN_POSITIVE)
}

/// The model's own figures for a scene, printed once: the small-oscillation frequency of
/// eq. (16), or the continuum web's of eqs. (37)–(38).
pub fn model_summary(scene: &VibrateScene) -> String {
    let mut out = String::new();
    let web = &scene.web;
    let description = match web {
        Web::Strands(w) => format!("{} strands", w.strand_count()),
        Web::Continuum(_) => "continuum web".to_string(),
    };
    let _ = writeln!(
        out,
        "vibrate {} ({description}, initial (x, ẋ, y, ẏ) = ({}, {}, {}, {}), {} s)",
        scene.name,
        scene.initial.x,
        scene.initial.vx,
        scene.initial.y,
        scene.initial.vy,
        scene.run.t_end
    );
    match web {
        Web::Strands(w) if is_regular(w) && w.strand_count() >= 3 => {
            let a = w.anchors[0][0].hypot(w.anchors[0][1]) - w.natural_length;
            let _ = writeln!(
                out,
                "  small-oscillation frequency (16): {:.4} Hz",
                StrandWeb::regular_frequency(
                    w.strand_count(),
                    w.mass,
                    w.stiffness[0],
                    w.natural_length,
                    a
                )
            );
        }
        Web::Continuum(c) => {
            let _ = writeln!(
                out,
                "  small-r frequency √A/2π (37): {:.4} Hz; radial frequency about a circular orbit √A/π: {:.4} Hz",
                c.small_r_rate().sqrt() / std::f64::consts::TAU,
                c.radial_frequency()
            );
        }
        _ => {}
    }
    out
}

/// Summary figures of a vibrate run: frequency, orbit class, taut strands, energy drift.
pub fn summary(scene: &VibrateScene, trajectory: &Trajectory<VibrateSample>) -> String {
    let mut out = String::new();
    let web = &scene.web;
    let col = |name: &str| trajectory.column(name).unwrap_or_default();
    let (t, x, y, vx, vy, taut) = (
        trajectory.times(),
        col("x"),
        col("y"),
        col("vx"),
        col("vy"),
        col("taut"),
    );
    for (name, q, v) in [("x", &x, &vx), ("y", &y, &vy)] {
        if let Some(f) = analysis::frequency(&analysis::turning_points(&t, q, v)) {
            let _ = writeln!(out, "  frequency in {name}:              {f:.4} Hz");
        }
    }
    let (class, reversals) = analysis::orbit_class(&x, &y, &vx, &vy);
    let _ = writeln!(
        out,
        "  orbit class:                  {} (angular momentum about the centre changes sign {reversals} times)",
        class.name()
    );
    let (lo, hi) = taut
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let _ = if matches!(web, Web::Continuum(_)) {
        writeln!(
            out,
            "  taut fraction of the hoop:    between {lo:.4} and {hi:.4}"
        )
    } else {
        writeln!(out, "  taut strands:                 between {lo} and {hi}")
    };
    let e0 = trajectory
        .samples
        .first()
        .map_or(0.0, |s| web.energy(s.x, s.y, s.vx, s.vy));
    let _ = writeln!(
        out,
        "  energy drift:                 {:.2e} (relative to {e0:.4e} J)",
        energy_drift(scene, trajectory)
    );
    out
}

/// True when `web` is the regular N-gon of equal strands that eq. (16) describes.
fn is_regular(web: &StrandWeb) -> bool {
    let n = web.strand_count();
    let regular = StrandWeb::regular(
        n,
        web.mass,
        web.stiffness[0],
        web.natural_length,
        web.anchors[0][0].hypot(web.anchors[0][1]) - web.natural_length,
    );
    regular
        .anchors
        .iter()
        .zip(&web.anchors)
        .all(|(a, b)| (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12)
        && web.stiffness.iter().all(|k| *k == web.stiffness[0])
}
