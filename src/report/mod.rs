//! The reproduction report: every figure scene run and plotted, the claims table, and the
//! sweeps for the paper's open questions, written to `docs/report/` from scratch.
//!
//! This file generates the report (into a staging folder swapped in at the end); the
//! figures are `figures.rs`, the claims table [`claims`], the sweeps [`sweeps`] with their
//! figures and conclusions in `conclusions.rs`, the web in three dimensions [`web3d`], the
//! whole web as a network of threads [`network`], the
//! README.md `readme.rs`, the PNGs [`plot`].

pub mod claims;
mod conclusions;
mod figures;
pub mod network;
pub mod plot;
mod readme;
pub mod sweeps;
pub mod web3d;

use crate::record;
use crate::scene::{ShakeScene, VibrateScene, WhirlScene};
use crate::trajectory::{Sample, Trajectory, VibrateSample, WhirlSample};
use conclusions::{grid_texts, sweep_figures};
use figures::{
    continuum_figure, error_figure, error_series, figure_runs, figure2, figure4, figure5,
};
use readme::readme;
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
    check_replaceable(&options.out_dir)?;
    // The folder's real place: `docs/report/.` or `x/..` must not put the staging folder
    // inside the folder it replaces (`--out .` once deleted the whole folder).
    let target = real_path(&options.out_dir)
        .map_err(|e| format!("--out {}: {e}", options.out_dir.display()))?;
    // Built beside the target and swapped in at the end: a failed run leaves the old report.
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| format!("--out {}: has no folder name", options.out_dir.display()))?;
    let beside =
        |what: &str| target.with_file_name(format!(".{name}.{what}-{}", std::process::id()));
    remove_stale_stagings(&target, &name);
    let staging = beside("partial");
    if staging.exists() {
        std::fs::remove_dir_all(&staging)
            .map_err(|e| format!("{}: cannot clear: {e}", staging.display()))?;
    }
    std::fs::create_dir_all(staging.join("sweeps"))
        .map_err(|e| format!("{}: {e}", staging.display()))?;
    // A signal stops the solvers early, and a figure or claim computed from a run cut
    // short may panic on its short data: once a signal came, that is the stop, not a bug.
    let built = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        build(options, &staging, started)
    }));
    let built = match built {
        Ok(result) => result,
        Err(_) if crate::interrupt::requested() => Err(String::new()),
        Err(panic) => {
            let _ = std::fs::remove_dir_all(&staging);
            std::panic::resume_unwind(panic)
        }
    };
    let result = built.and_then(|summary| {
        // A signal stops the solvers early: what they made is not the report.
        if crate::interrupt::requested() {
            return Err(String::new());
        }
        swap_in(&staging, &target, &beside("old"))?;
        Ok(summary)
    });
    match result {
        Ok(mut summary) => {
            summary.files = summary
                .files
                .iter()
                .filter_map(|f| {
                    f.strip_prefix(&staging)
                        .ok()
                        .map(|rel| options.out_dir.join(rel))
                })
                .collect();
            Ok(summary)
        }
        Err(e) => {
            let _ = std::fs::remove_dir_all(&staging);
            if crate::interrupt::requested() {
                return Err("interrupted; the old report is kept".into());
            }
            Err(e)
        }
    }
}

/// Remove the staging and set-aside folders (`.NAME.partial-PID`, `.NAME.old-PID`) beside
/// `target` of runs that no longer live (a second signal or SIGKILL ends a run before it
/// can clean up). Whether a PID lives is read from `/proc`; without it nothing is removed.
fn remove_stale_stagings(target: &Path, name: &str) {
    let Some(parent) = target.parent() else {
        return;
    };
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    for entry in entries.flatten() {
        let file_name = entry.file_name().to_string_lossy().into_owned();
        let pid = [".partial-", ".old-"].iter().find_map(|kind| {
            file_name
                .strip_prefix(&format!(".{name}{kind}"))
                .and_then(|p| p.parse::<u32>().ok())
        });
        let Some(pid) = pid else {
            continue;
        };
        let is_dir = entry.file_type().is_ok_and(|t| t.is_dir());
        if is_dir && pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists() {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
}

/// `path` with `.`, `..` and symlinks resolved: the folder itself if it exists, else its
/// parent's real path joined with its name (the parent is created by the report).
fn real_path(path: &Path) -> std::io::Result<PathBuf> {
    if path.exists() {
        return std::fs::canonicalize(path);
    }
    let absolute = std::path::absolute(path)?;
    match (absolute.parent(), absolute.file_name()) {
        (Some(parent), Some(name)) if parent.exists() => {
            Ok(std::fs::canonicalize(parent)?.join(name))
        }
        _ => Ok(absolute),
    }
}

/// Put the finished `staging` folder at `target`: the old report is first moved aside to
/// `old` (so a failed rename puts it back), then removed.
fn swap_in(staging: &Path, target: &Path, old: &Path) -> Result<(), String> {
    let had_old = target.exists();
    if had_old {
        std::fs::rename(target, old).map_err(|e| {
            format!(
                "{}: cannot move the old report aside: {e}",
                target.display()
            )
        })?;
    }
    if let Err(e) = std::fs::rename(staging, target) {
        if had_old {
            let _ = std::fs::rename(old, target);
        }
        return Err(format!(
            "{}: cannot move the report into place: {e}",
            target.display()
        ));
    }
    if had_old {
        std::fs::remove_dir_all(old)
            .map_err(|e| format!("{}: cannot remove the old report: {e}", old.display()))?;
    }
    Ok(())
}

/// The report replaces its output folder, so refuse one that is not a previous report: an
/// existing folder must be empty or hold a README.md that starts with the report's title
/// and nothing but what a report writes (README.md, PNGs and CSVs, the `sweeps/` and
/// `web3d/` folders of CSVs and PNGs) — a user's notes beside it are never deleted — and
/// it must not be the current folder or one that holds it.
pub fn check_replaceable(dir: &Path) -> Result<(), String> {
    // Bad outputs are bad input (exit 2, before any work): the staging folder is made
    // beside the report, and the old report's files are removed from inside it.
    let real = real_path(dir).map_err(|e| format!("--out {}: {e}", dir.display()))?;
    let mut probes = vec![real.with_file_name(".webdyn-report-probe")];
    if real.is_dir() {
        probes.push(real.join(".webdyn-report-probe"));
    }
    for probe in probes {
        record::check_writable(&probe)
            .map_err(|e| format!("--out {}: cannot write there: {e}", dir.display()))?;
    }
    if !dir.exists() {
        return Ok(());
    }
    if !dir.is_dir() {
        return Err(format!(
            "--out {}: exists and is not a folder",
            dir.display()
        ));
    }
    if let (Ok(real), Ok(here)) = (
        std::fs::canonicalize(dir),
        std::env::current_dir().and_then(std::fs::canonicalize),
    ) && here.starts_with(&real)
    {
        return Err(format!(
            "--out {}: is the current folder or holds it; the report replaces its folder              whole, so give it a folder of its own (e.g. --out docs/report)",
            dir.display()
        ));
    }
    let empty = std::fs::read_dir(dir)
        .map(|mut d| d.next().is_none())
        .unwrap_or(false);
    if empty {
        return Ok(());
    }
    let is_report =
        std::fs::read_to_string(dir.join("README.md")).is_ok_and(|t| t.starts_with(TITLE));
    if !is_report {
        return Err(format!(
            "--out {}: refusing to replace a folder that is not a webdyn report (no README.md starting with \"{TITLE}\")",
            dir.display()
        ));
    }
    if let Some(foreign) = foreign_file(dir, true) {
        return Err(format!(
            "--out {}: holds {}, which the report does not write; the report replaces its \
             folder whole, so move that file or choose another --out",
            dir.display(),
            foreign.display()
        ));
    }
    Ok(())
}

/// The first entry of `dir` that a report does not write (see [`check_replaceable`]);
/// `top` is the report folder itself, where `sweeps/`, `web3d/`, `network/` and README.md
/// belong.
fn foreign_file(dir: &Path, top: bool) -> Option<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Some(dir.to_path_buf());
    };
    let mut entries: Vec<_> = entries.flatten().collect();
    entries.sort_by_key(|e| e.file_name());
    for entry in entries {
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        let kind = entry.file_type().ok();
        let is_dir = kind.is_some_and(|k| k.is_dir());
        let is_file = kind.is_some_and(|k| k.is_file());
        let ours = if is_dir {
            top && (name == "sweeps" || name == "web3d" || name == "network")
        } else {
            is_file
                && (name.ends_with(".png")
                    || name.ends_with(".csv")
                    || name.ends_with(".csv.meta.json")
                    || (top && name == "README.md"))
        };
        if !ours {
            return Some(path);
        }
        if is_dir && let Some(inner) = foreign_file(&path, false) {
            return Some(inner);
        }
    }
    None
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
        files.push(crate::sweep::table::meta_path(&run.csv));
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
    // The whole web: the reduced models against a network of silk threads (issue 19).
    let network_dir = dir.join("network");
    conclusions.network = network::run(&network_dir, options.quick)
        .map_err(|e| format!("{}: {e}", network_dir.display()))?;
    if let Ok(entries) = std::fs::read_dir(&network_dir) {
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
