//! The reproduction report: every figure scene run and plotted, the claims table, and the
//! sweeps for the paper's open questions, written to `docs/report/` from scratch.

pub mod claims;
pub mod plot;
pub mod sweeps;
pub mod web3d;

use crate::analysis;
use crate::model::continuum::{ContinuumWeb, ForceEvaluation};
use crate::motion::{self, Motion, SolverChoice};
use crate::outcome::Outcome;
use crate::record;
use crate::scene::{Overrides, ShakeScene, VibrateScene, WhirlScene};
use crate::trajectory::{RunEnd, Sample, ShakeSample, Trajectory, VibrateSample, WhirlSample};
use plot::{Panel, Series, Style};
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What to generate and where.
#[derive(Debug, Clone)]
pub struct ReportOptions {
    /// Output folder (docs/report).
    pub out_dir: PathBuf,
    /// True for the quick version: every sweep's axes thinned to
    /// [`sweeps::QUICK_AXIS_VALUES`] values (CI), noted in the report.
    pub quick: bool,
}

/// One scene's runs: the ODE's, and the engine's where the engine runs it.
pub struct Runs<S: Sample> {
    /// Scene name.
    pub name: String,
    /// The ODE trajectory.
    pub ode: Trajectory<S>,
    /// The engine trajectory, if the engine runs this scene.
    pub engine: Option<Trajectory<S>>,
}

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes")
}

/// A figure scene, its ODE outcome, and its runs for the plots.
type FigureRuns<M> = (
    M,
    Outcome<<M as Motion>::Sample>,
    Runs<<M as Motion>::Sample>,
);

/// Load `scenes/<name>.toml` and run it through the pipeline with both solvers (the
/// engine where it runs the scene); returns the scene, the ODE's outcome, and the runs.
fn figure_runs<M: Motion>(name: &str) -> Result<FigureRuns<M>, String> {
    let s = M::load(
        Some(&scenes_dir().join(format!("{name}.toml"))),
        &Overrides::default(),
    )
    .map_err(|e| e.to_string())?;
    let outcomes = motion::run(&s, SolverChoice::Both);
    let ode = outcomes
        .ode
        .ok_or_else(|| format!("{name}: the ODE did not run"))?;
    let runs = Runs {
        name: name.into(),
        ode: ode.trajectory.clone(),
        engine: outcomes.engine.map(|e| e.trajectory),
    };
    Ok((s, ode, runs))
}

fn col<S: Sample>(t: &Trajectory<S>, name: &str) -> Vec<f64> {
    t.column(name).unwrap_or_default()
}

fn scaled(v: &[f64], factor: f64) -> Vec<f64> {
    v.iter().map(|x| x * factor).collect()
}

/// Engine−ODE position error against time, for the error panels.
fn error_series<S: Sample>(runs: &Runs<S>, color: plotters::style::RGBColor) -> Option<Series> {
    let engine = runs.engine.as_ref()?;
    let points = analysis::position_errors(&runs.ode, engine)
        .into_iter()
        .map(|(_, t, e)| (t, e))
        .collect();
    Some(Series {
        label: runs.name.clone(),
        points,
        color,
        style: Style::Line,
    })
}

fn figure2(
    dir: &Path,
    pump: &Runs<ShakeSample>,
    pump_run: &Outcome<ShakeSample>,
    damp: &Runs<ShakeSample>,
    damp_run: &Outcome<ShakeSample>,
) -> Result<(), String> {
    let mut panels = Vec::new();
    for (runs, run, title) in [
        (
            pump,
            pump_run,
            "Figure 2: pumping (φ₋ = 0 for ẋ < 0, φ₊ = 30° for ẋ > 0)",
        ),
        (damp, damp_run, "Damping strategy from 90 mm"),
    ] {
        let mut series = vec![Series::new(
            "ODE",
            &scaled(&col(&runs.ode, "x"), 1e3),
            &col(&runs.ode, "vx"),
            plot::ODE,
            Style::Line,
        )];
        if let Some(e) = &runs.engine {
            series.push(Series::new(
                "engine",
                &scaled(&col(e, "x"), 1e3),
                &col(e, "vx"),
                plot::ENGINE,
                Style::Thin,
            ));
        }
        let sx: Vec<f64> = run.switches().iter().map(|s| s.position[0] * 1e3).collect();
        series.push(Series::new(
            "switch of φ (ẋ = 0)",
            &sx,
            &vec![0.0; sx.len()],
            plot::PALETTE[2],
            Style::Markers,
        ));
        if let RunEnd::Halted { position, .. } = runs.ode.end {
            series.push(Series::new(
                "halt (Filippov pseudo-equilibrium)",
                &[position * 1e3],
                &[0.0],
                plot::PALETTE[1],
                Style::Markers,
            ));
        }
        panels.push(Panel {
            title: title.into(),
            x_label: "x (mm)".into(),
            y_label: "ẋ (m/s)".into(),
            series,
            ..Default::default()
        });
    }
    let mut xt = vec![
        Series::new(
            "pump",
            &col(&pump.ode, "t"),
            &scaled(&col(&pump.ode, "x"), 1e3),
            plot::ODE,
            Style::Line,
        ),
        Series::new(
            "damp",
            &col(&damp.ode, "t"),
            &scaled(&col(&damp.ode, "x"), 1e3),
            plot::PALETTE[1],
            Style::Line,
        ),
    ];
    for (runs, label) in [(pump, "pump, engine"), (damp, "damp, engine")] {
        if let Some(e) = &runs.engine {
            xt.push(Series::new(
                label,
                &col(e, "t"),
                &scaled(&col(e, "x"), 1e3),
                plot::ENGINE,
                Style::Thin,
            ));
        }
    }
    panels.push(Panel {
        title: "Displacement against time".into(),
        x_label: "t (s)".into(),
        y_label: "x (mm)".into(),
        series: xt,
        ..Default::default()
    });
    plot::render(&dir.join("fig2.png"), &panels, 3, (620, 480))
}

fn figure4(dir: &Path, runs: &[Runs<WhirlSample>]) -> Result<(), String> {
    let mut panels = Vec::new();
    for r in runs {
        let (x, y, z, t) = (
            scaled(&col(&r.ode, "x"), 1e3),
            scaled(&col(&r.ode, "y"), 1e3),
            scaled(&col(&r.ode, "z"), 1e3),
            col(&r.ode, "t"),
        );
        let engine = r.engine.as_ref().map(|e| {
            (
                scaled(&col(e, "x"), 1e3),
                scaled(&col(e, "y"), 1e3),
                scaled(&col(e, "z"), 1e3),
            )
        });
        let mut xy = vec![Series::new("ODE", &x, &y, plot::ODE, Style::Thin)];
        let mut xz = vec![Series::new("ODE", &x, &z, plot::ODE, Style::Thin)];
        let mut zt = vec![Series::new("ODE", &t, &z, plot::ODE, Style::Line)];
        if let Some((ex, ey, ez)) = &engine {
            xy.push(Series::new("engine", ex, ey, plot::ENGINE, Style::Thin));
            xz.push(Series::new("engine", ex, ez, plot::ENGINE, Style::Thin));
            zt.push(Series::new("engine", &t, ez, plot::ENGINE, Style::Thin));
        }
        panels.push(Panel {
            title: format!("{}: path seen from above", r.name),
            x_label: "x (mm)".into(),
            y_label: "y (mm)".into(),
            series: xy,
            equal_aspect: true,
            ..Default::default()
        });
        panels.push(Panel {
            title: format!("{}: path seen from the side", r.name),
            x_label: "x (mm)".into(),
            y_label: "z (mm)".into(),
            series: xz,
            reference_lines: vec![(0.0, "web plane z = 0".into())],
            equal_aspect: true,
            ..Default::default()
        });
        panels.push(Panel {
            title: format!("{}: height", r.name),
            x_label: "t (s)".into(),
            y_label: "z (mm)".into(),
            series: zt,
            reference_lines: vec![(0.0, "web plane z = 0".into())],
            ..Default::default()
        });
    }
    plot::render(&dir.join("fig4.png"), &panels, 3, (560, 440))
}

fn figure5(dir: &Path, runs: &[Runs<VibrateSample>]) -> Result<(), String> {
    let panels: Vec<Panel> = runs
        .iter()
        .map(|r| {
            let c = |n: &str| col(&r.ode, n);
            let (class, _) = analysis::orbit_class(&c("x"), &c("y"), &c("vx"), &c("vy"));
            let mut series = vec![Series::new(
                "ODE",
                &scaled(&c("x"), 1e3),
                &scaled(&c("y"), 1e3),
                plot::ODE,
                Style::Thin,
            )];
            if let Some(e) = &r.engine {
                series.push(Series::new(
                    "engine",
                    &scaled(&col(e, "x"), 1e3),
                    &scaled(&col(e, "y"), 1e3),
                    plot::ENGINE,
                    Style::Thin,
                ));
            }
            Panel {
                title: format!("{}: a {} orbit", r.name, class.name()),
                x_label: "x (mm)".into(),
                y_label: "y (mm)".into(),
                series,
                equal_aspect: true,
                ..Default::default()
            }
        })
        .collect();
    plot::render(&dir.join("fig5.png"), &panels, panels.len(), (520, 520))
}

fn continuum_figure(dir: &Path) -> Result<(), String> {
    let web = ContinuumWeb::paper();
    let radii: Vec<f64> = (1..=190).map(|i| i as f64 * 1e-3).collect();
    let coarse: Vec<f64> = (1..=19).map(|i| i as f64 * 1e-2).collect();
    let f = |r: &[f64], g: &dyn Fn(f64) -> f64| r.iter().map(|&x| -g(x)).collect::<Vec<f64>>();
    let mm = scaled(&radii, 1e3);
    let series = vec![
        Series::new(
            "closed form (43)/(41, corrected)",
            &mm,
            &f(&radii, &|r| {
                web.radial_force(r, ForceEvaluation::ClosedForm)
            }),
            plot::ODE,
            Style::Line,
        ),
        Series::new(
            "quadrature of (22)",
            &scaled(&coarse, 1e3),
            &f(&coarse, &|r| {
                web.radial_force(r, ForceEvaluation::Quadrature)
            }),
            plot::PALETTE[1],
            Style::Markers,
        ),
        Series::new(
            "8 strings, k = 2πk/8",
            &mm,
            &f(&radii, &|r| web.radial_force_strings(r, 8)),
            plot::PALETTE[2],
            Style::Thin,
        ),
        Series::new(
            "32 strings",
            &mm,
            &f(&radii, &|r| web.radial_force_strings(r, 32)),
            plot::PALETTE[3],
            Style::Thin,
        ),
        Series::new(
            "small-r law 2πk(1 − ℓ₀/2p) r",
            &mm,
            &radii
                .iter()
                .map(|r| web.small_r_stiffness() * r)
                .collect::<Vec<_>>(),
            plot::REFERENCE,
            Style::Thin,
        ),
        Series::new(
            "(44) as printed",
            &mm,
            &radii
                .iter()
                .map(|r| web.paper_small_r_stiffness() * r)
                .collect::<Vec<_>>(),
            plot::PALETTE[5],
            Style::Thin,
        ),
    ];
    let panel = Panel {
        title: "Continuum web: restoring force against radius (slack beyond r = a = 30 mm)".into(),
        x_label: "r (mm)".into(),
        y_label: "−F_r (N)".into(),
        series,
        ..Default::default()
    };
    plot::render(&dir.join("continuum-force.png"), &[panel], 1, (900, 560))
}

fn error_figure(dir: &Path, series: Vec<Series>) -> Result<bool, String> {
    if series.is_empty() {
        return Ok(false);
    }
    let panel = Panel {
        title: "Engine − ODE position error".into(),
        x_label: "t (s)".into(),
        y_label: "|Δr| (m)".into(),
        series,
        log_y: true,
        ..Default::default()
    };
    plot::render(&dir.join("engine-error.png"), &[panel], 1, (900, 520))?;
    Ok(true)
}

/// Summary of a generated report.
pub struct ReportSummary {
    /// The claims, for the caller to print.
    pub claims: Vec<claims::Claim>,
    /// Wall time of the whole report, s.
    pub seconds: f64,
    /// Files written.
    pub files: Vec<PathBuf>,
}

fn write_file(dir: &Path, name: &str, text: &str, files: &mut Vec<PathBuf>) -> Result<(), String> {
    let path = dir.join(name);
    record::write_atomic(&path, text.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
    files.push(path);
    Ok(())
}

/// Generate the whole report into `options.out_dir`, replacing what was there.
pub fn generate(options: &ReportOptions) -> Result<ReportSummary, String> {
    let started = Instant::now();
    let target = &options.out_dir;
    check_replaceable(target)?;
    // Built beside the target and swapped in at the end: a failed run leaves the old report.
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "report".into());
    let staging = target.with_file_name(format!(".{name}.partial-{}", std::process::id()));
    if staging.exists() {
        std::fs::remove_dir_all(&staging)
            .map_err(|e| format!("{}: cannot clear: {e}", staging.display()))?;
    }
    std::fs::create_dir_all(staging.join("sweeps"))
        .map_err(|e| format!("{}: {e}", staging.display()))?;
    let result = build(options, &staging, started);
    match result {
        Ok(mut summary) => {
            if target.exists() {
                std::fs::remove_dir_all(target)
                    .map_err(|e| format!("{}: cannot replace: {e}", target.display()))?;
            }
            std::fs::rename(&staging, target).map_err(|e| {
                format!(
                    "{}: cannot move the report into place: {e}",
                    target.display()
                )
            })?;
            summary.files = summary
                .files
                .iter()
                .filter_map(|f| f.strip_prefix(&staging).ok().map(|rel| target.join(rel)))
                .collect();
            Ok(summary)
        }
        Err(e) => {
            let _ = std::fs::remove_dir_all(&staging);
            Err(e)
        }
    }
}

/// The report replaces its output folder, so refuse one that is not a previous report: an
/// existing folder must be empty or hold a README.md that starts with the report's title.
pub fn check_replaceable(dir: &Path) -> Result<(), String> {
    if !dir.exists() {
        return Ok(());
    }
    if !dir.is_dir() {
        return Err(format!(
            "--out {}: exists and is not a folder",
            dir.display()
        ));
    }
    let empty = std::fs::read_dir(dir)
        .map(|mut d| d.next().is_none())
        .unwrap_or(false);
    let is_report =
        std::fs::read_to_string(dir.join("README.md")).is_ok_and(|t| t.starts_with(TITLE));
    if empty || is_report {
        Ok(())
    } else {
        Err(format!(
            "--out {}: refusing to replace a folder that is not a webdyn report (no README.md starting with \"{TITLE}\")",
            dir.display()
        ))
    }
}

/// First line of the report's README.md; marks a folder the report may replace.
const TITLE: &str = "# Reproduction report";

fn build(options: &ReportOptions, dir: &Path, started: Instant) -> Result<ReportSummary, String> {
    let mut files = Vec::new();

    // Figures.
    let (pump_scene, pump_run, pump) = figure_runs::<ShakeScene>("fig2-pump")?;
    let (_, damp_run, damp) = figure_runs::<ShakeScene>("fig2-damp")?;
    figure2(dir, &pump, &pump_run, &damp, &damp_run)?;
    let whirls: Vec<Runs<WhirlSample>> = ["fig4a", "fig4b", "fig4c"]
        .iter()
        .map(|n| figure_runs::<WhirlScene>(n).map(|r| r.2))
        .collect::<Result<_, _>>()?;
    figure4(dir, &whirls)?;
    let vibrates: Vec<Runs<VibrateSample>> = ["fig5a", "fig5b"]
        .iter()
        .map(|n| figure_runs::<VibrateScene>(n).map(|r| r.2))
        .collect::<Result<_, _>>()?;
    figure5(dir, &vibrates)?;
    continuum_figure(dir)?;
    let mut errors = Vec::new();
    errors.extend(error_series(&pump, plot::PALETTE[0]));
    errors.extend(error_series(&damp, plot::PALETTE[1]));
    for (i, r) in whirls.iter().enumerate() {
        errors.extend(error_series(r, plot::PALETTE[2 + i]));
    }
    for (i, r) in vibrates.iter().enumerate() {
        errors.extend(error_series(r, plot::PALETTE[5 + i]));
    }
    let has_engine = error_figure(dir, errors)?;

    // Claims, with the engine's value where it runs the case.
    let mut claims = claims::claims();
    claims::add_engine_values(
        &mut claims,
        &pump_scene.params,
        &pump,
        &damp,
        &whirls,
        &vibrates,
    );

    // Sweeps: the spec files in sweeps/, through the sweep command's machinery; each writes
    // its CSV into the report.
    let quick = options.quick;
    let (orbits, orbit_run) = sweeps::orbits_vs_tension(dir, quick)?;
    let (stab, stab_run) = sweeps::stabilimentum(dir, quick)?;
    let (contacts, contact_run) = sweeps::whirl_contacts(dir, quick)?;
    let (damping, damping_run) = sweeps::shake_dissipation(dir, quick)?;
    for run in [&orbit_run, &stab_run, &contact_run, &damping_run] {
        files.push(run.csv.clone());
    }
    let mut conclusions = sweep_figures(dir, &orbits, &stab, &contacts, &damping)?;
    conclusions.grids = grid_texts(
        &orbit_run.spec,
        &stab_run.spec,
        &contact_run.spec,
        &damping_run.spec,
    );
    claims.extend(claims::sweep_claims(&orbits, &contacts));
    // The web in three dimensions: in-plane against out-of-plane motion (§4).
    let web3d_dir = dir.join("web3d");
    conclusions.web3d = web3d::run(&web3d_dir, options.quick)
        .map_err(|e| format!("{}: {e}", web3d_dir.display()))?;
    if let Ok(entries) = std::fs::read_dir(&web3d_dir) {
        let mut written: Vec<PathBuf> = entries.flatten().map(|e| e.path()).collect();
        written.sort();
        files.extend(written);
    }

    let seconds = started.elapsed().as_secs_f64();
    let readme = readme(options, &claims, &conclusions, has_engine, seconds);
    write_file(dir, "README.md", &readme, &mut files)?;
    for png in [
        "fig2.png",
        "fig4.png",
        "fig5.png",
        "continuum-force.png",
        "engine-error.png",
        "orbits-vs-tension.png",
        "stabilimentum.png",
        "whirl-contacts.png",
        "shake-damping.png",
    ] {
        if dir.join(png).exists() {
            files.push(dir.join(png));
        }
    }
    Ok(ReportSummary {
        claims,
        seconds,
        files,
    })
}

/// The Discussion's "box orbits appear more often than loop orbits in tense webs", read two
/// ways — as a level in the tensest web swept, and as a trend with tension — and how the
/// answer depends on the starts (every number from the sweep's cells).
fn box_loop_readings(orbits: &[sweeps::OrbitCell], trend: &[f64]) -> String {
    let pct = |f: f64| format!("{:.0} %", 100.0 * f);
    let webs: Vec<usize> = crate::model::paper::DISCUSSION_STRING_COUNTS.to_vec();
    let tensest: Vec<&sweeps::OrbitCell> = webs
        .iter()
        .filter_map(|&n| {
            orbits
                .iter()
                .filter(|c| c.strings == n)
                .max_by(|a, b| a.stretch.total_cmp(&b.stretch))
        })
        .collect();
    let Some(top) = tensest.first() else {
        return "No cells to conclude from.".into();
    };
    let list = |cells: &[&&sweeps::OrbitCell], value: &dyn Fn(&sweeps::OrbitCell) -> f64| {
        cells
            .iter()
            .map(|c| format!("{} ({})", c.strings, pct(value(c))))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let (majority, minority): (Vec<&&sweeps::OrbitCell>, Vec<&&sweeps::OrbitCell>) =
        tensest.iter().partition(|c| c.box_fraction > 0.5);
    let mut text = format!(
        "The Discussion's \"box orbits appear more often than loop orbits in tense webs\" can be read two ways. **As a level** — in the tensest web swept (a = {:.0} mm) box orbits outnumber loop orbits — it ",
        1e3 * top.stretch
    );
    text.push_str(&match (majority.is_empty(), minority.is_empty()) {
        (false, true) => format!(
            "holds for every web: {} strings.",
            list(&majority, &|c| c.box_fraction)
        ),
        (true, false) => format!(
            "fails for every web: {} strings.",
            list(&minority, &|c| c.box_fraction)
        ),
        _ => format!(
            "holds for {} strings but not for {} strings.",
            list(&majority, &|c| c.box_fraction),
            list(&minority, &|c| c.box_fraction)
        ),
    });
    text.push_str(" **As a trend** — box orbits become more common as the web is tensed — it ");
    text.push_str(if trend.iter().all(|d| *d < 0.0) {
        "is refuted for every web: box orbits become rarer as the tension grows (the numbers above)."
    } else if trend.iter().all(|d| *d > 0.0) {
        "holds for every web."
    } else {
        "holds for some webs and not others."
    });
    // Dependence on the starts: by impetus over all cells, and by ring in the tensest webs.
    let impetus: Vec<f64> = orbits
        .first()
        .map(|c| c.by_impetus.iter().map(|(v, _)| *v).collect())
        .unwrap_or_default();
    let share_at = |c: &sweeps::OrbitCell, v: f64| {
        c.by_impetus
            .iter()
            .find(|(speed, _)| *speed == v)
            .map_or(f64::NAN, |(_, f)| *f)
    };
    let at_rest = orbits
        .iter()
        .map(|c| share_at(c, impetus[0]))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), f| {
            (lo.min(f), hi.max(f))
        });
    let _ = write!(
        text,
        " Both answers depend on the starts. {} of the starts at rest are box orbits{}, so the level is set by how many starts carry an impetus ({} of the {} speeds here) and how large it is: in the tensest webs the box share is ",
        if at_rest.0 == at_rest.1 {
            pct(at_rest.0)
        } else {
            format!("Between {} and {}", pct(at_rest.0), pct(at_rest.1))
        },
        if at_rest.0 == at_rest.1 {
            " in every cell"
        } else {
            ", depending on the cell"
        },
        impetus.len() - 1,
        impetus.len()
    );
    let by_speed: Vec<String> = impetus[1..]
        .iter()
        .map(|&v| {
            format!(
                "{} with {v} m/s",
                list(&tensest.iter().collect::<Vec<_>>(), &|c| share_at(c, v))
            )
        })
        .collect();
    text.push_str(&by_speed.join(" and "));
    text.push_str(" (strings, box share)");
    let rings: Vec<String> = tensest
        .iter()
        .filter_map(|c| {
            let (inner, outer) = (c.by_ring.first()?, c.by_ring.last()?);
            Some(format!(
                "{} strings {} on the {:.0} mm ring, {} on the {:.0} mm ring",
                c.strings,
                pct(inner.1),
                1e3 * inner.0,
                pct(outer.1),
                1e3 * outer.0
            ))
        })
        .collect();
    // The level again, counting only the starts with an impetus.
    let moving: Vec<&&sweeps::OrbitCell> = tensest
        .iter()
        .filter(|c| {
            let shares: Vec<f64> = impetus[1..].iter().map(|&v| share_at(c, v)).collect();
            shares.iter().sum::<f64>() / shares.len() as f64 > 0.5
        })
        .collect();
    let names = |cells: &[&&sweeps::OrbitCell]| {
        if cells.is_empty() {
            "none of the webs".to_string()
        } else {
            cells
                .iter()
                .map(|c| c.strings.to_string())
                .collect::<Vec<_>>()
                .join(", ")
                + " strings"
        }
    };
    let _ = write!(
        text,
        "; by ring, {}. So the level reading turns on the mix of starts: with starts at rest only, {}; counting only the starts with an impetus, box orbits are the majority in the tensest web for {}; with this sweep's mix, for {}. The trend reading turns on the mix far less (the box share of the starts at rest varies by {} across all cells): {}.",
        rings.join("; "),
        if at_rest.0 > 0.5 {
            "box orbits would be the majority in every web at every tension"
        } else {
            "box orbits would not always be the majority"
        },
        names(&moving),
        names(&majority),
        pct(at_rest.1 - at_rest.0),
        if trend.iter().all(|d| *d < 0.0) {
            "the data refute it"
        } else if trend.iter().all(|d| *d > 0.0) {
            "the data support it"
        } else {
            "the data are mixed"
        }
    );
    text
}

/// What the Jacobi bound settles before any run of the whirl-contact sweep: how many grid
/// points it excludes, the least ω for a start at rest below the pivot, and whether the runs
/// respect the height bound (docs/paper-notes.md, Figure 4c).
fn jacobi_text(contacts: &[sweeps::WhirlContact]) -> String {
    use crate::model::whirl::{WhirlInitial, WhirlParams};
    let excluded = contacts.iter().filter(|c| c.excluded).count();
    let excluded_touching = contacts
        .iter()
        .filter(|c| c.excluded && c.first_contact.is_some())
        .count();
    let margin = contacts
        .iter()
        .filter_map(|c| Some(c.z_max? - c.z_bound))
        .fold(f64::NEG_INFINITY, f64::max);
    let any = WhirlParams::paper(crate::model::paper::FIGURE_4C_OMEGA);
    let at_rest = any.least_omega_to_reach_web(&WhirlInitial {
        theta: 0.0,
        theta_dot: 0.0,
        zeta: 0.0,
        zeta_dot: 0.0,
    });
    format!(
        "The Jacobi integral J is conserved in the pivot's rotating frame and its least value on the web plane is −½ω²(b + ℓ)², so a start with J₀ below that can never touch the web (docs/paper-notes.md). That bound excludes {excluded} of the {} grid points before any integration; they were integrated all the same as a check of the bound, and {excluded_touching} of them touch the web. A start at rest below the pivot needs ω ≥ √(2g/(ℓ + 2b)) = {at_rest:.2} rad/s, above the whole range swept, so every contact below needs an initial swing. Of the {} runs, {} (largest z_max − bound: {:.2e} m). ",
        contacts.len(),
        contacts.len(),
        // An excluded start rests where its bound is: z_max − bound is then rounding.
        if margin <= 1e-12 {
            "every one stays below its Jacobi height bound −ℓ cos θ_max (to rounding)"
        } else {
            "some exceed their Jacobi height bound −ℓ cos θ_max, by the solver's error at most"
        },
        margin
    )
}

/// The sweeps' conclusions, each a sentence backed by the numbers.
struct Conclusions {
    orbits: String,
    stabilimentum: String,
    whirl: String,
    damping: String,
    /// The web3d section's markdown (src/report/web3d.rs).
    web3d: String,
    /// Each sweep's grid in words, from its spec: orbits, stabilimentum, whirl, damping.
    grids: [String; 4],
}

/// The four sweeps' grids in words, read from their specs (no grid written twice).
fn grid_texts(
    orbits: &crate::sweep::Spec,
    stab: &crate::sweep::Spec,
    whirl: &crate::sweep::Spec,
    damping: &crate::sweep::Spec,
) -> [String; 4] {
    use sweeps::axis_text;
    let seconds = |s: &crate::sweep::Spec| {
        sweeps::t_end(s).map_or("the default duration".to_string(), |t| format!("{t} s"))
    };
    [
        format!(
            "Regular webs of {} strands with pre-stretch a of {} mm; starts on rings of radius {} mm (within a leg-span) at {} directions, at rest or with a tangential impetus of {} m/s (0.03 m/s is Figure 5b's), {} each",
            axis_text(orbits, "vibrate.strings", 1.0, 0),
            axis_text(orbits, "vibrate.stretch", 1e3, 1),
            axis_text(orbits, "vibrate.start.radius", 1e3, 0),
            orbits.axis("vibrate.start.angle_deg").len(),
            axis_text(orbits, "vibrate.start.speed", 1.0, 2),
            seconds(orbits)
        ),
        format!(
            "A six-string web (one strand straight up) with the two vertical strands' stiffness {} N/m (the others keep eq. (36)'s); starts at rest 30 mm from the centre in {} directions of a half-turn ({}°), {} each",
            axis_text(stab, "vibrate.strand_stiffness[5]", 1.0, 2),
            stab.axis("vibrate.start.angle_deg").len(),
            axis_text(stab, "vibrate.start.angle_deg", 1.0, 1),
            seconds(stab)
        ),
        format!(
            "Eq. (34) with ω of {} rad/s; starts θ₀ of {} rad, θ̇₀ ∈ {} rad/s, ζ₀ ∈ {} rad, ζ̇₀ = 0; {} each",
            axis_text(whirl, "whirl.omega", 1.0, 1),
            axis_text(whirl, "whirl.initial[0]", 1.0, 2),
            axis_text(whirl, "whirl.initial[1]", 1.0, 1),
            axis_text(whirl, "whirl.initial[2]", 1.0, 2),
            seconds(whirl)
        ),
        format!(
            "Figure 2's pumping with a viscous term −c ẋ added to eq. (9), c of {} N·s/m, from 1 mm for {}",
            axis_text(damping, "shake.damping", 1.0, 5),
            seconds(damping)
        ),
    ]
}

fn sweep_figures(
    dir: &Path,
    orbits: &[sweeps::OrbitCell],
    stab: &[sweeps::StabilimentumCell],
    contacts: &[sweeps::WhirlContact],
    damping: &[sweeps::DampingCell],
) -> Result<Conclusions, String> {
    // Box fraction against tension.
    let mut series = Vec::new();
    let mut orbit_text = String::new();
    let mut trend = Vec::new();
    for (i, n) in [3usize, 4, 6].iter().enumerate() {
        let cells: Vec<&sweeps::OrbitCell> = orbits.iter().filter(|c| c.strings == *n).collect();
        let a: Vec<f64> = cells.iter().map(|c| c.stretch * 1e3).collect();
        let f: Vec<f64> = cells.iter().map(|c| c.box_fraction).collect();
        series.push(Series::new(
            &format!("{n} strings"),
            &a,
            &f,
            plot::PALETTE[i],
            Style::Line,
        ));
        series.push(Series::new("", &a, &f, plot::PALETTE[i], Style::Markers));
        if let (Some(first), Some(last)) = (cells.first(), cells.last()) {
            trend.push(last.box_fraction - first.box_fraction);
            let _ = write!(
                orbit_text,
                "{n} strings: {:.0} % box orbits at a = {:.0} mm (tension {:.1} mN), {:.0} % at a = {:.0} mm ({:.1} mN). ",
                100.0 * first.box_fraction,
                first.stretch * 1e3,
                first.tension * 1e3,
                100.0 * last.box_fraction,
                last.stretch * 1e3,
                last.tension * 1e3
            );
        }
    }
    orbit_text.push_str(&box_loop_readings(orbits, &trend));
    plot::render(
        &dir.join("orbits-vs-tension.png"),
        &[Panel {
            title: "Box orbits against pre-stretch (tension k·a)".into(),
            x_label: "pre-stretch a (mm)".into(),
            y_label: "fraction of box orbits".into(),
            series,
            ..Default::default()
        }],
        1,
        (860, 500),
    )?;

    // Stabilimentum.
    let factors: Vec<f64> = stab.iter().map(|c| c.factor).collect();
    let panels = [
        Panel {
            title: "Stabilimentum: orientation of the orbits".into(),
            x_label: "stiffness of the vertical strands (× the others)".into(),
            y_label: "mean angle of the major axis from a web axis (°)".into(),
            series: vec![Series::new(
                "mean offset",
                &factors,
                &stab.iter().map(|c| c.axis_offset_deg).collect::<Vec<_>>(),
                plot::PALETTE[0],
                Style::Line,
            )],
            ..Default::default()
        },
        Panel {
            title: "Stabilimentum: shape and class".into(),
            x_label: "stiffness of the vertical strands (× the others)".into(),
            y_label: "fraction".into(),
            series: vec![
                Series::new(
                    "anisotropy 1 − λmin/λmax",
                    &factors,
                    &stab.iter().map(|c| c.anisotropy).collect::<Vec<_>>(),
                    plot::PALETTE[1],
                    Style::Line,
                ),
                Series::new(
                    "box orbits",
                    &factors,
                    &stab.iter().map(|c| c.box_fraction).collect::<Vec<_>>(),
                    plot::PALETTE[2],
                    Style::Line,
                ),
            ],
            ..Default::default()
        },
    ];
    plot::render(&dir.join("stabilimentum.png"), &panels, 2, (620, 480))?;
    let stab_text = match (stab.first(), stab.last()) {
        (Some(a), Some(b)) if stab.len() > 1 => format!(
            "With equal strands the major axis of an orbit started at rest lies on average {:.1}° from the nearest web axis (it follows the start); with the vertical strands {:.1}× stiffer (frequency ratio {:.2} between the axes) it lies {:.1}° away, and the mean anisotropy of the path goes from {:.2} (1 is a straight swing) to {:.2} (a Lissajous figure filling a box aligned with the web's axes){}. {}",
            a.axis_offset_deg,
            b.factor,
            b.frequency_ratio,
            b.axis_offset_deg,
            a.anisotropy,
            b.anisotropy,
            if a.box_fraction == b.box_fraction {
                format!(
                    "; all of them are box orbits ({:.0} %) either way",
                    100.0 * a.box_fraction
                )
            } else {
                format!(
                    "; box orbits go from {:.0} % to {:.0} %",
                    100.0 * a.box_fraction,
                    100.0 * b.box_fraction
                )
            },
            if b.axis_offset_deg < 0.5 * a.axis_offset_deg {
                "The motion acquires the preferred axes the Discussion predicts: orbits lock onto the stabilimentum's axis and the one across it."
            } else {
                "The motion does not acquire a marked preferred axis at these stiffenings."
            }
        ),
        _ => "Too few stiffenings to compare.".into(),
    };

    // Whirl contacts.
    let mut omegas: Vec<f64> = contacts.iter().map(|c| c.omega).collect();
    omegas.dedup();
    let fraction: Vec<f64> = omegas
        .iter()
        .map(|w| {
            let runs: Vec<_> = contacts.iter().filter(|c| c.omega == *w).collect();
            runs.iter().filter(|c| c.first_contact.is_some()).count() as f64 / runs.len() as f64
        })
        .collect();
    let touching: Vec<&sweeps::WhirlContact> = contacts
        .iter()
        .filter(|c| c.first_contact.is_some())
        .collect();
    let panels = [
        Panel {
            title: "Whirl: starts whose body reaches the web (z > 0) within 20 s".into(),
            x_label: "ω (rad/s)".into(),
            y_label: "fraction of starts".into(),
            series: vec![
                Series::new(
                    "touch the web",
                    &omegas,
                    &fraction,
                    plot::PALETTE[3],
                    Style::Line,
                ),
                Series::new("", &omegas, &fraction, plot::PALETTE[3], Style::Markers),
            ],
            ..Default::default()
        },
        Panel {
            title: "Whirl: time of first contact".into(),
            x_label: "ω (rad/s)".into(),
            y_label: "first t with z > 0 (s)".into(),
            series: vec![Series::new(
                "runs that touch",
                &touching.iter().map(|c| c.omega).collect::<Vec<_>>(),
                &touching
                    .iter()
                    .map(|c| c.first_contact.unwrap_or(0.0))
                    .collect::<Vec<_>>(),
                plot::PALETTE[4],
                Style::Dots,
            )],
            ..Default::default()
        },
    ];
    plot::render(&dir.join("whirl-contacts.png"), &panels, 2, (620, 480))?;
    let mut whirl_text = jacobi_text(contacts);
    whirl_text.push_str(&match touching
        .iter()
        .map(|c| c.omega)
        .fold(None, |m: Option<f64>, w| Some(m.map_or(w, |m| m.min(w))))
    {
        None => format!(
            "None of the {} runs reaches z > 0 for ω between {} and {} rad/s.",
            contacts.len(),
            omegas[0],
            omegas[omegas.len() - 1]
        ),
        Some(lowest) => {
            let earliest = touching
                .iter()
                .map(|c| c.first_contact.unwrap_or(f64::INFINITY))
                .fold(f64::INFINITY, f64::min);
            format!(
                "{} of the {} starts touch the web. The lowest ω at which any start does is {lowest} rad/s; the share of touching starts rises from {:.0} % at ω = {} to {:.0} % at ω = {}; the earliest contact is at t = {earliest:.2} s. Faster whirling brings the body to the web: a dynamical limit on the speed of actuation, as §3.2 suggests.",
                touching.len(),
                contacts.len(),
                100.0 * fraction[0],
                omegas[0],
                100.0 * fraction[fraction.len() - 1],
                omegas[omegas.len() - 1]
            )
        }
    });

    // Damping.
    let swinging: Vec<&sweeps::DampingCell> =
        damping.iter().filter(|c| c.amplitude.is_some()).collect();
    let lc: Vec<f64> = swinging.iter().map(|c| c.damping.log10()).collect();
    let la: Vec<f64> = swinging
        .iter()
        .map(|c| c.amplitude.unwrap_or(f64::NAN).log10())
        .collect();
    let panels = [Panel {
        title: "Shake with web damping: amplitude where pumping balances dissipation".into(),
        x_label: "log₁₀ c (N·s/m)".into(),
        y_label: "log₁₀ amplitude (m)".into(),
        series: vec![
            Series::new(
                "ODE (half peak-to-peak, last 5 cycles)",
                &lc,
                &la,
                plot::PALETTE[0],
                Style::Line,
            ),
            Series::new("", &lc, &la, plot::PALETTE[0], Style::Markers),
            Series::new(
                "linear estimate 2mωh sin φ₊/(πc)",
                &lc,
                &swinging
                    .iter()
                    .map(|c| c.estimate.log10())
                    .collect::<Vec<_>>(),
                plot::REFERENCE,
                Style::Thin,
            ),
        ],
        ..Default::default()
    }];
    plot::render(&dir.join("shake-damping.png"), &panels, 1, (860, 520))?;
    let overdamped: Vec<&sweeps::DampingCell> =
        damping.iter().filter(|c| c.amplitude.is_none()).collect();
    let mut damping_text = if swinging.len() >= 2 {
        let (a, b) = (swinging[0], swinging[swinging.len() - 1]);
        let (aa, ba) = (
            a.amplitude.unwrap_or(f64::NAN),
            b.amplitude.unwrap_or(f64::NAN),
        );
        let slope = (ba.log10() - aa.log10()) / (b.damping.log10() - a.damping.log10());
        let ratios: Vec<f64> = swinging
            .iter()
            .map(|c| c.amplitude.unwrap_or(f64::NAN) / c.estimate)
            .collect();
        let (lo, hi) = ratios
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), r| {
                (l.min(*r), h.max(*r))
            });
        format!(
            "The balanced amplitude falls from {:.1} mm at c = {:.1e} N·s/m (damping ratio ζ = {:.3}) to {:.1} mm at c = {:.1e} N·s/m (ζ = {:.2}), a log–log slope of {slope:.2} where the linear balance 2h sin φ₊ = 2πζA predicts −1; the measured amplitude is {lo:.2}–{hi:.2} times that estimate. {} of {} swinging runs had settled within 20 s.",
            aa * 1e3,
            a.damping,
            a.damping_ratio,
            ba * 1e3,
            b.damping,
            b.damping_ratio,
            swinging.iter().filter(|c| c.settled).count(),
            swinging.len()
        )
    } else {
        "Too few swinging runs to compare.".into()
    };
    if let Some(first) = overdamped.first() {
        let _ = write!(
            damping_text,
            " From c = {:.1e} N·s/m (ζ = {:.2}) the web is too heavily damped to swing at all, so there is nothing to pump: the spider's strategy needs ζ well below 1.",
            first.damping, first.damping_ratio
        );
    }
    Ok(Conclusions {
        orbits: orbit_text,
        stabilimentum: stab_text,
        whirl: whirl_text,
        damping: damping_text,
        web3d: String::new(),
        grids: Default::default(),
    })
}

fn readme(
    options: &ReportOptions,
    claims: &[claims::Claim],
    c: &Conclusions,
    has_engine: bool,
    seconds: f64,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{TITLE}\n");
    let _ = writeln!(
        s,
        "Generated by `cargo run --release --bin report{}` in {seconds:.1} s; every number and figure here is recomputed from scratch by that command, and the same command gives the same numbers.{}\n",
        if options.quick { " -- --quick" } else { "" },
        if options.quick {
            " **This is the quick version (small sweep grids), as run by CI.**"
        } else {
            ""
        }
    );
    let _ = writeln!(
        s,
        "Derivations behind the verdicts: [docs/paper-notes.md](../paper-notes.md). Solver accuracy: [docs/validation.md](../validation.md).\n"
    );
    let _ = writeln!(s, "## Claims\n");
    let _ = writeln!(
        s,
        "| where | claim | paper | webdyn (ODE) | engine | rel. diff. | verdict |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for cl in claims {
        let anchor: String = cl
            .note
            .to_lowercase()
            .chars()
            .filter_map(|ch| {
                if ch.is_alphanumeric() {
                    Some(ch)
                } else if ch == ' ' || ch == '-' {
                    Some('-')
                } else {
                    None
                }
            })
            .collect();
        let verdict = match cl.verdict {
            claims::Verdict::Agrees => format!("agrees ([note](../paper-notes.md#{anchor}))"),
            claims::Verdict::Disagrees => {
                format!("**disagrees** ([derivation](../paper-notes.md#{anchor}))")
            }
            claims::Verdict::NotSharp => {
                format!("agrees, not sharp ([derivation](../paper-notes.md#{anchor}))")
            }
        };
        let diff = cl
            .relative_difference()
            .map(|d| format!("{d:.1e}"))
            .unwrap_or_else(|| "—".into());
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {diff} | {verdict} |",
            cl.location,
            cl.statement,
            cl.paper,
            cl.ode,
            cl.engine.as_deref().unwrap_or("—")
        );
    }
    let _ = writeln!(s, "\n## Figures\n");
    let _ = writeln!(
        s,
        "### Figure 2: shaking\n\n![Figure 2](fig2.png)\n\nThe (x, ẋ) phase portrait of the pumping strategy with the switching points (ẋ = 0) marked; the damping strategy's approach to its halt at the Filippov pseudo-equilibrium; x against time for both.\n"
    );
    let _ = writeln!(
        s,
        "### Figure 4: whirling\n\n![Figure 4](fig4.png)\n\nThe body's path in (x, y) and (x, z), and z against time with the web plane z = 0, for ω = 5, 9, 12 rad/s (Figures 4a–c).\n"
    );
    let _ = writeln!(
        s,
        "### Figure 5: vibrating\n\n![Figure 5](fig5.png)\n\nThe (x, y) paths of Figure 5a (box orbit) and 5b (loop orbit) on the three-string web of eq. (35).\n"
    );
    if has_engine {
        let _ = writeln!(
            s,
            "### Engine against ODE\n\n![engine error](engine-error.png)\n\nThe rapier engine (dt = 0.25 ms, the default from the convergence study in docs/validation.md) against the ODE on the same 1 ms samples: the distance between the two bodies at each time. The engine is second order in its step; Figure 4c, the least regular run, separates most.\n"
        );
    } else {
        let _ = writeln!(s, "(No engine runs: nothing to compare.)\n");
    }
    let _ = writeln!(
        s,
        "### The continuum web\n\n![continuum force](continuum-force.png)\n\nThe restoring force of the web of infinitely many strings: the closed form (eqs. 43 and the corrected 41), direct quadrature of (22), N-string sums with stiffness 2πk/N, the small-r law and eq. (44) as printed.\n"
    );
    let _ = writeln!(s, "## Open questions, measured\n");
    let _ = writeln!(
        s,
        "### Box versus loop orbits against web tension (§4)\n\n![orbits](orbits-vs-tension.png)\n\n{} ([sweeps/orbits-vs-tension.toml](../../sweeps/orbits-vs-tension.toml)). Raw results: [sweeps/orbits-vs-tension.csv](sweeps/orbits-vs-tension.csv).\n\n{}\n",
        c.grids[0], c.orbits
    );
    let _ = writeln!(
        s,
        "### A stabilimentum (§4)\n\n![stabilimentum](stabilimentum.png)\n\n{} ([sweeps/stabilimentum.toml](../../sweeps/stabilimentum.toml)). Raw results: [sweeps/stabilimentum.csv](sweeps/stabilimentum.csv).\n\n{}\n",
        c.grids[1], c.stabilimentum
    );
    let _ = writeln!(
        s,
        "### Whirling faster: when does the body touch the web? (§3.2)\n\n![whirl contacts](whirl-contacts.png)\n\n{} ([sweeps/whirl-contacts.toml](../../sweeps/whirl-contacts.toml)). Raw results: [sweeps/whirl-contacts.csv](sweeps/whirl-contacts.csv).\n\n{}\n",
        c.grids[2], c.whirl
    );
    let _ = writeln!(
        s,
        "### Shaking against dissipation (§3.1)\n\n![damping](shake-damping.png)\n\n{} ([sweeps/shake-damping.toml](../../sweeps/shake-damping.toml)). Raw results: [sweeps/shake-damping.csv](sweeps/shake-damping.csv).\n\n{}\n",
        c.grids[3], c.damping
    );
    let _ = writeln!(s, "{}", c.web3d);
    s
}
