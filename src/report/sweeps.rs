//! The paper's open questions as measurements (§3.1, §3.2, §4 Discussion): the four sweeps
//! are spec files in `sweeps/` run through the `sweep` command's machinery
//! ([`crate::sweep`]); each writes its CSV into the report, which is then read back and
//! aggregated here into what the report plots and concludes from. The grids live only in
//! the specs: the prose reads them from there ([`SweepRun::spec`]).

use crate::analysis::OrbitClass;
use crate::model::whirl::WhirlInitial;
use crate::motion::Motion;
use crate::scene::{VibrateScene, WhirlScene};
use crate::sweep::{self, Existing, Options, Shard, Spec, table::Results};
use std::path::{Path, PathBuf};

/// Largest number of values per axis in the quick report (CI).
pub const QUICK_AXIS_VALUES: usize = 3;

/// A sweep of the report: its spec (as run: thinned for `--quick`), its CSV and its rows.
#[derive(Debug, Clone)]
pub struct SweepRun {
    /// The spec as run.
    pub spec: Spec,
    /// The CSV written.
    pub csv: PathBuf,
    /// The rows read back.
    pub results: Results,
}

/// The spec `sweeps/<name>.toml` of the repository.
pub fn spec_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("sweeps")
        .join(format!("{name}.toml"))
}

/// Run the spec `sweeps/<name>.toml` (thinned to [`QUICK_AXIS_VALUES`] per axis when
/// `quick`) into `dir/sweeps/<name>.csv` and read it back.
pub fn run(dir: &Path, name: &str, quick: bool) -> Result<SweepRun, String> {
    let path = spec_path(name);
    let full = sweep::load(&path).map_err(|e| e.to_string())?;
    let spec = if quick {
        full.thinned(QUICK_AXIS_VALUES)
    } else {
        full
    };
    let csv = dir.join("sweeps").join(format!("{name}.csv"));
    sweep::run(
        &spec,
        &Options {
            out: csv.clone(),
            format: sweep::Format::Csv,
            shard: Shard::WHOLE,
            existing: Existing::Replace,
            threads: None,
            progress: std::io::IsTerminal::is_terminal(&std::io::stderr()),
        },
    )
    .map_err(|e| e.to_string())?;
    let results = Results::read(&csv).map_err(|e| e.to_string())?;
    let failed = results
        .column("status")
        .iter()
        .filter(|s| **s != "ok")
        .count();
    if failed > 0 {
        return Err(format!(
            "{}: {failed} points failed (see its reason column)",
            csv.display()
        ));
    }
    Ok(SweepRun { spec, csv, results })
}

/// The scene of grid point `point` of a sweep.
fn point_scene<M: Motion>(spec: &Spec, point: usize) -> Result<M, String> {
    let text = spec.scene_text(point)?;
    M::load_text(&spec.path, &text).map_err(|e| e.to_string())
}

fn class(cell: &str) -> OrbitClass {
    if cell == "loop" {
        OrbitClass::Loop
    } else {
        OrbitClass::Box
    }
}

/// One (strings, pre-stretch) cell of the orbit sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitCell {
    /// Number of strands.
    pub strings: usize,
    /// Pre-stretch a, m.
    pub stretch: f64,
    /// Tension k a of each strand at the centre, N.
    pub tension: f64,
    /// Fraction of starts that give box orbits.
    pub box_fraction: f64,
    /// Runs in the cell.
    pub runs: usize,
    /// Box fraction among the starts with each tangential speed (m/s, fraction), in the
    /// order of the spec's `vibrate.start.speed` axis: how the answer depends on the impetus chosen.
    pub by_impetus: Vec<(f64, f64)>,
    /// Box fraction among the starts on each ring (radius m, fraction).
    pub by_ring: Vec<(f64, f64)>,
}

/// One stiffening factor of the stabilimentum sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StabilimentumCell {
    /// Stiffness of the two vertical strands relative to the others.
    pub factor: f64,
    /// Mean distance of the orbit's major axis from the nearest web axis (0° or 90° from
    /// the vertical), degrees: 22.5° when the orientation follows the start uniformly,
    /// 0° when every orbit locks onto the axes.
    pub axis_offset_deg: f64,
    /// Mean anisotropy 1 − λ_min/λ_max of the position covariance.
    pub anisotropy: f64,
    /// Fraction of box orbits.
    pub box_fraction: f64,
    /// Frequency along the stiff (vertical) axis over that across it, from eq. (16)'s
    /// linearisation with unequal strands.
    pub frequency_ratio: f64,
}

/// One whirl run of the contact sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WhirlContact {
    /// Pivot speed, rad/s.
    pub omega: f64,
    /// Initial state.
    pub initial: WhirlInitial,
    /// First time the body reaches z > 0 (touches the web), s, if it does in 20 s.
    pub first_contact: Option<f64>,
    /// Highest z reached, m; `None` if the point failed.
    pub z_max: Option<f64>,
    /// Jacobi integral of the start, J/kg.
    pub jacobi: f64,
    /// True when J₀ < −½ω²(b + ℓ)²: the start provably never reaches the web plane
    /// ([`crate::model::whirl::WhirlParams::may_reach_web`]); it is run all the same, a check of the bound.
    pub excluded: bool,
    /// Highest z the Jacobi integral allows, −ℓ cos θ_max, m
    /// ([`crate::model::whirl::WhirlParams::highest_reachable_theta`]).
    pub z_bound: f64,
}

/// One damping value of the dissipation sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampingCell {
    /// Damping coefficient c, N·s/m.
    pub damping: f64,
    /// Damping ratio ζ = c/(2mω) at the small-amplitude frequency.
    pub damping_ratio: f64,
    /// Amplitude where pumping balances dissipation, m: half the peak-to-peak swing, mean
    /// over the last five cycles; `None` when the web is overdamped and never swings.
    pub amplitude: Option<f64>,
    /// Linear estimate 2mωh(sin φ₊ − sin φ₋)/(πc), m ([`ShakeParams::balanced_amplitude`]).
    pub estimate: f64,
    /// True if the amplitude changed by < 0.1 % over the last cycle.
    pub settled: bool,
}

/// Box versus loop against web tension, for 3, 4 and 6 strings (§4's claim that box orbits
/// appear more often in tense webs): `sweeps/orbits-vs-tension.toml`.
pub fn orbits_vs_tension(dir: &Path, quick: bool) -> Result<(Vec<OrbitCell>, SweepRun), String> {
    let run = run(dir, "orbits-vs-tension", quick)?;
    let r = &run.results;
    let (strings, stretch) = (r.numbers("vibrate.strings"), r.numbers("vibrate.stretch"));
    let (radius, speed) = (
        r.numbers("vibrate.start.radius"),
        r.numbers("vibrate.start.speed"),
    );
    let classes: Vec<OrbitClass> = r.column("orbit_class").iter().map(|c| class(c)).collect();
    let points: Vec<usize> = r
        .numbers("point")
        .iter()
        .map(|p| p.unwrap_or(0.0) as usize)
        .collect();
    let mut cells = Vec::new();
    for &n in &run.spec.axis_numbers("vibrate.strings") {
        for &a in &run.spec.axis_numbers("vibrate.stretch") {
            let rows: Vec<usize> = (0..classes.len())
                .filter(|&i| strings[i] == Some(n) && stretch[i] == Some(a))
                .collect();
            let Some(&first) = rows.first() else { continue };
            let fraction = |pick: &dyn Fn(usize) -> bool| {
                let chosen: Vec<&usize> = rows.iter().filter(|&&i| pick(i)).collect();
                let boxes = chosen
                    .iter()
                    .filter(|&&&i| classes[i] == OrbitClass::Box)
                    .count();
                boxes as f64 / chosen.len().max(1) as f64
            };
            // The tension k·a of the point's own web, from its scene.
            let scene: VibrateScene = point_scene(&run.spec, points[first])?;
            let stiffness = match &scene.web {
                crate::model::vibrate::Web::Strands(w) => w.stiffness[0],
                crate::model::vibrate::Web::Continuum(w) => w.stiffness,
            };
            cells.push(OrbitCell {
                strings: n as usize,
                stretch: a,
                tension: stiffness * a,
                box_fraction: fraction(&|_| true),
                runs: rows.len(),
                by_impetus: run
                    .spec
                    .axis_numbers("vibrate.start.speed")
                    .iter()
                    .map(|&v| (v, fraction(&|i| speed[i] == Some(v))))
                    .collect(),
                by_ring: run
                    .spec
                    .axis_numbers("vibrate.start.radius")
                    .iter()
                    .map(|&q| (q, fraction(&|i| radius[i] == Some(q))))
                    .collect(),
            });
        }
    }
    Ok((cells, run))
}

/// A stabilimentum: the vertical strands of a six-string web made stiffer (§4). Does the
/// motion acquire a preferred axis, and how strongly? `sweeps/stabilimentum.toml`.
pub fn stabilimentum(
    dir: &Path,
    quick: bool,
) -> Result<(Vec<StabilimentumCell>, SweepRun), String> {
    let run = run(dir, "stabilimentum", quick)?;
    let r = &run.results;
    let base = run
        .spec
        .base
        .get("vibrate")
        .and_then(|v| v.get("strand_stiffness"))
        .and_then(|v| v.get(0))
        .and_then(|v| v.as_float())
        .ok_or("sweeps/stabilimentum.toml: [base.vibrate] strand_stiffness is needed (the unstiffened strands)")?;
    let stiff = r.numbers("vibrate.strand_stiffness[5]");
    let axis = r.numbers("major_axis_from_vertical_deg");
    let anisotropy = r.numbers("anisotropy");
    let classes: Vec<OrbitClass> = r.column("orbit_class").iter().map(|c| class(c)).collect();
    let (fx, fy) = (
        r.numbers("linear_frequency_x_hz"),
        r.numbers("linear_frequency_y_hz"),
    );
    let mut cells = Vec::new();
    for &k in &run.spec.axis_numbers("vibrate.strand_stiffness[5]") {
        let rows: Vec<usize> = (0..classes.len())
            .filter(|&i| stiff[i] == Some(k))
            .collect();
        let n = rows.len().max(1) as f64;
        let mean = |f: &dyn Fn(usize) -> f64| rows.iter().map(|&i| f(i)).sum::<f64>() / n;
        let Some(&first) = rows.first() else { continue };
        cells.push(StabilimentumCell {
            factor: k / base,
            axis_offset_deg: mean(&|i| {
                let deg = axis[i].unwrap_or(f64::NAN);
                (deg % 90.0).min(90.0 - deg % 90.0)
            }),
            anisotropy: mean(&|i| anisotropy[i].unwrap_or(f64::NAN)),
            box_fraction: mean(&|i| f64::from(u8::from(classes[i] == OrbitClass::Box))),
            frequency_ratio: fy[first].unwrap_or(f64::NAN) / fx[first].unwrap_or(f64::NAN),
        });
    }
    Ok((cells, run))
}

/// The whirl for ω from 5 to 13 over a grid of initial conditions: which runs reach z > 0
/// (the body touching the web, §3.2), and when; the Jacobi bound beside each.
/// `sweeps/whirl-contacts.toml`.
pub fn whirl_contacts(dir: &Path, quick: bool) -> Result<(Vec<WhirlContact>, SweepRun), String> {
    let run = run(dir, "whirl-contacts", quick)?;
    let r = &run.results;
    let n = |k: &str| r.numbers(k);
    let (omega, theta, theta_dot, zeta) = (
        n("whirl.omega"),
        n("whirl.initial[0]"),
        n("whirl.initial[1]"),
        n("whirl.initial[2]"),
    );
    let (contact, z_max, jacobi, z_bound) = (
        n("first_contact_s"),
        n("z_max_m"),
        n("jacobi0_j_per_kg"),
        n("z_bound_m"),
    );
    let excluded = r.flags("excluded_by_jacobi");
    // ζ̇₀ is the base's unless the spec sweeps it: one scene load, not one per row.
    let swept_zeta_dot = n("whirl.initial[3]");
    let base_zeta_dot = point_scene::<WhirlScene>(&run.spec, 0)?.initial.zeta_dot;
    let mut out = Vec::new();
    for i in 0..omega.len() {
        out.push(WhirlContact {
            omega: omega[i].unwrap_or(f64::NAN),
            initial: WhirlInitial {
                theta: theta[i].unwrap_or(f64::NAN),
                theta_dot: theta_dot[i].unwrap_or(f64::NAN),
                zeta: zeta[i].unwrap_or(f64::NAN),
                zeta_dot: swept_zeta_dot
                    .get(i)
                    .copied()
                    .flatten()
                    .unwrap_or(base_zeta_dot),
            },
            first_contact: contact[i],
            z_max: z_max[i],
            jacobi: jacobi[i].unwrap_or(f64::NAN),
            excluded: excluded[i],
            z_bound: z_bound[i].unwrap_or(f64::NAN),
        });
    }
    Ok((out, run))
}

/// The shake with a dissipative term: the amplitude at which pumping balances it, against
/// the damping coefficient (§3.1: "dissipative effects … preventing the amplitude from
/// becoming too large"). `sweeps/shake-damping.toml`.
pub fn shake_dissipation(dir: &Path, quick: bool) -> Result<(Vec<DampingCell>, SweepRun), String> {
    let run = run(dir, "shake-damping", quick)?;
    let r = &run.results;
    let (damping, ratio, amplitude, estimate) = (
        r.numbers("shake.damping"),
        r.numbers("damping_ratio"),
        r.numbers("settled_amplitude_m"),
        r.numbers("balanced_amplitude_estimate_m"),
    );
    let settled = r.flags("settled");
    let cells = (0..damping.len())
        .map(|i| DampingCell {
            damping: damping[i].unwrap_or(f64::NAN),
            damping_ratio: ratio[i].unwrap_or(f64::NAN),
            amplitude: amplitude[i],
            estimate: estimate[i].unwrap_or(f64::NAN),
            settled: settled[i],
        })
        .collect();
    Ok((cells, run))
}

/// The values of a spec's axis for prose: `{a, b, c}`, or `a–b (n values)` for a range.
pub fn axis_text(spec: &Spec, key: &str, scale: f64, digits: usize) -> String {
    let values = spec.axis_numbers(key);
    let show = |v: f64| format!("{:.*}", digits, v * scale);
    match values.len() {
        0 => String::new(),
        1..=5 => format!(
            "{{{}}}",
            values
                .iter()
                .map(|&v| show(v))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        n => format!("{}–{} ({n} values)", show(values[0]), show(values[n - 1])),
    }
}

/// A spec's base `run.t_end`, s (the motion's default when the spec does not set it).
pub fn t_end(spec: &Spec) -> Option<f64> {
    spec.base
        .get("run")
        .and_then(|r| r.get("t_end"))
        .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
}
