//! §4's open question, measured: "the competition between in plane and out of plane
//! motion" on the web in three dimensions (src/model/web3d.rs, docs/web3d.md).
//!
//! (a) Passive: the paper's legs (h = 0.025 m, eq. 25) at a fixed posture φ = 0 on regular
//! N-gon webs (N = 3, 4, 6) over a range of pre-stretch a; the body starts in one motion
//! (in the plane, or along the normal) with 10⁻³ of that energy in the other, and we record
//! the largest share of the linearised mode energy the other motion ever holds. The linear
//! frequency ratio f_n/f_∥ = √(2s/(2s + ℓ₀)), s = a − h, is the same for every N, so the
//! grid is uniform in that ratio and a follows from it.
//! (b) Active: §3.1's pump (φ₊ = 30°, φ₋ = 0) on the same webs, undamped, from a 1 mm
//! normal swing with a 1 µm in-plane seed, for 64 linear normal periods (the swing grows by
//! eq. 29's 2h sin φ₊ per cycle, past Figure 2's ~10 cm to metres): how far the in-plane
//! motion grows, period by period, and the normal amplitude at which it takes off.
//!
//! Pure computation: runs in parallel (rayon), returns the markdown and writes a PNG and the
//! raw CSV; every number in the prose is computed from the runs.

use super::plot::{self, Panel, Series, Style};
use crate::model::web3d::{self, Web3dInitial, Web3dLinear, Web3dParams, Web3dStrategy};
use crate::model::web3d_strain::{
    MAJOR_AMPULLATE_BREAKING_STRAIN, largest_strain, largest_strain_along,
};
use crate::ode::OdeSettings;
use crate::trajectory::Web3dSample;
use rayon::prelude::*;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::io;
use std::path::Path;

mod passive_peaks;
mod prose;
pub use passive_peaks::PassivePeak;
use passive_peaks::*;
use prose::*;

/// Webs of the sweep: numbers of strands.
pub const STRINGS: [usize; 3] = [3, 4, 6];
/// Energy of the seeded motion as a fraction of the main one at t = 0.
pub const SEED_FRACTION: f64 = 1e-3;
/// Leg length h, m (eq. 25).
const LEG: f64 = 0.025;
/// Mass m, kg (eq. 36).
const MASS: f64 = 0.2e-3;
/// Natural length ℓ₀, m (eq. 36).
const NATURAL_LENGTH: f64 = 0.17;
/// In-plane direction of the main or seeded in-plane displacement: 20° from x, off every
/// strand and every symmetry axis of the three webs.
const IN_PLANE_ANGLE_DEG: f64 = 20.0;
/// In-plane displacement seeded in the active runs, m.
const ACTIVE_SEED: f64 = 1e-6;
/// Normal start of the active runs (Figure 2's), m.
const ACTIVE_START: f64 = 1e-3;
/// In-plane growth above which the report calls the in-plane motion excited (taken off).
const EXCITED_GROWTH: f64 = 10.0;
/// Linear normal periods of the old, short active runs, whose growth the prose quotes
/// beside the long runs' (they found no take-off).
const SHORT_PERIODS: usize = 8;
/// Grid indices (into the ratio grid) of the ratios whose growth against periods the
/// figure draws: the ends and the middle.
fn growth_figure_ratios(ratios: usize) -> Vec<usize> {
    let mut picked = vec![0, ratios / 2, ratios.saturating_sub(1)];
    picked.dedup();
    picked
}

/// Sizes of the sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Web3dSizes {
    /// Frequency ratios f_n/f_∥ on the grid.
    pub ratios: usize,
    /// Duration of each passive run, s.
    pub passive_t_end: f64,
    /// Duration of each active run, in periods of the linear normal motion at φ₋.
    pub active_periods: f64,
}

impl Web3dSizes {
    /// The committed report's grid.
    pub fn full() -> Self {
        Self {
            ratios: 16,
            passive_t_end: 10.0,
            // 64 periods: long enough that the in-plane motion takes off (grows more than
            // EXCITED_GROWTH-fold) on every web of the grid; one run costs 0.02 s (ratio 0.8)
            // to 0.19 s (0.25) on one core, measured.
            active_periods: 64.0,
        }
    }
    /// A small grid for CI and tests.
    pub fn quick() -> Self {
        Self {
            ratios: 4,
            passive_t_end: 2.0,
            active_periods: 24.0,
        }
    }
}

/// Which motion a passive run starts in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// In the plane, with a small normal perturbation.
    InPlane,
    /// Along the normal, with a small in-plane perturbation.
    Normal,
}

impl Start {
    fn name(self) -> &'static str {
        match self {
            Start::InPlane => "in-plane",
            Start::Normal => "normal",
        }
    }
}

/// Amplitudes of the main motion, m: small (every strand stays taut), intermediate, and the
/// leg-span of §3.3 (strands go slack in the slack webs; half Figure 2's normal swing).
pub const AMPLITUDES: [f64; 3] = [1e-3, 2e-2, 5e-2];

/// One passive run's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassiveCell {
    /// Strands N.
    pub strings: usize,
    /// Pre-stretch a, m.
    pub stretch: f64,
    /// Linear ratio f_n/f_∥ (measured from the linearisation of the model).
    pub ratio: f64,
    /// Which motion it starts in.
    pub start: Start,
    /// Amplitude of the main motion, m.
    pub amplitude: f64,
    /// Largest share E_other/(E_∥ + E_n) of the linearised mode energies over the run.
    pub transfer: f64,
    /// Largest share E_other/(E_∥ + E_n) of the exact energies of the nonlinear motion
    /// ([`crate::model::web3d_energy::exact_mode_energies`]) over the run.
    pub transfer_exact: f64,
    /// The exact share of the seeded motion at t = 0 (the linearised one is the seed
    /// fraction by construction).
    pub start_exact: f64,
    /// Strand slack/taut transitions during the run.
    pub slack_events: usize,
    /// Largest strand strain (ℓ − ℓ₀)/ℓ₀ over the run's samples.
    pub largest_strain: f64,
    /// Time the run reached, s (its end time unless the solver failed).
    pub t_reached: f64,
    /// Whether the run reached its end time.
    pub completed: bool,
}

/// One active run's result.
#[derive(Debug, Clone, PartialEq)]
pub struct ActiveCell {
    /// Strands N.
    pub strings: usize,
    /// Pre-stretch a, m.
    pub stretch: f64,
    /// Linear ratio f_n/f_∥ at φ₋.
    pub ratio: f64,
    /// Largest in-plane displacement over the seed.
    pub growth: f64,
    /// Largest in-plane share E_∥/(E_∥ + E_n) of the linearised mode energies over the
    /// run's last linear normal period (at φ₋).
    pub in_plane_share: f64,
    /// Largest normal excursion, m.
    pub normal_amplitude: f64,
    /// Linear normal periods (at φ₋) before the in-plane displacement first exceeded
    /// `EXCITED_GROWTH` seeds (take-off); `None` if it never did.
    pub takeoff_periods: Option<f64>,
    /// Largest normal excursion before the take-off, m: the normal amplitude at which the
    /// in-plane motion takes off.
    pub takeoff_normal_amplitude: Option<f64>,
    /// Largest strand strain (ℓ − ℓ₀)/ℓ₀ over the run's samples.
    pub largest_strain: f64,
    /// Largest strand strain before the take-off.
    pub takeoff_strain: Option<f64>,
    /// Linear normal periods before a strand's strain first exceeded the breaking strain
    /// of major ampullate silk (0 if it does at the start); `None` if it never did.
    pub breaking_periods: Option<f64>,
    /// Largest normal excursion before the breaking strain was first exceeded, m.
    pub breaking_normal_amplitude: Option<f64>,
    /// Largest in-plane displacement over the seed before the breaking strain was first
    /// exceeded: how far the in-plane motion grew while the silk would hold.
    pub breaking_growth: Option<f64>,
    /// Per linear normal period k = 1, 2, …: (largest in-plane displacement over the seed,
    /// largest normal excursion in m) within the k-th period.
    pub history: Vec<(f64, f64)>,
    /// Time the run reached, s.
    pub t_reached: f64,
    /// Whether the run reached its end time.
    pub completed: bool,
}

/// Pre-stretch a giving the linear ratio r at posture 0: s = ℓ₀ r²/(2(1 − r²)), a = s + h.
pub fn stretch_for_ratio(ratio: f64) -> f64 {
    let r2 = ratio * ratio;
    NATURAL_LENGTH * r2 / (2.0 * (1.0 - r2)) + LEG
}

fn web(n: usize, stretch: f64, strategy: Web3dStrategy) -> Web3dParams {
    Web3dParams::regular(
        n,
        MASS,
        18.0 * PI * 1e-2,
        NATURAL_LENGTH,
        stretch,
        LEG,
        30f64.to_radians(),
        0.0,
        strategy,
    )
}

fn settings() -> OdeSettings {
    // rtol 1e-9: positions good to ~1e-8 m of a 1–20 mm motion (docs/validation.md), far
    // below the 10⁻³ seed whose growth is measured.
    OdeSettings {
        rtol: 1e-9,
        atol: 1e-12,
        ..OdeSettings::default()
    }
}

fn ratio_grid(n: usize) -> Vec<f64> {
    // 0.25 … 0.8 covers a from just above h (slack-prone) to a very tense web; it holds the
    // 1:3, 1:2 and 2:3 ratios.
    let (lo, hi) = (0.25, 0.8);
    if n <= 1 {
        return vec![lo];
    }
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

fn in_plane_direction() -> [f64; 2] {
    let (s, c) = IN_PLANE_ANGLE_DEG.to_radians().sin_cos();
    [c, s]
}

/// Largest share of the mode energy in the in-plane (`true`) or normal motion over a run.
fn largest_share(lin: &Web3dLinear, run: &web3d::Web3dRun, in_plane: bool) -> f64 {
    largest_share_from(lin, run, in_plane, f64::NEG_INFINITY)
}

/// Largest share of the mode energy in the in-plane (`true`) or normal motion over the
/// samples of a run from time `from`, s.
fn largest_share_from(lin: &Web3dLinear, run: &web3d::Web3dRun, in_plane: bool, from: f64) -> f64 {
    run.trajectory
        .samples
        .iter()
        .filter(|s| s.t >= from)
        .map(|s| {
            let (e_in, e_n) = lin.energies(s.position, s.velocity);
            let total = e_in + e_n;
            if total > 0.0 {
                if in_plane { e_in / total } else { e_n / total }
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max)
}

fn passive(n: usize, ratio: f64, start: Start, amplitude: f64, t_end: f64) -> PassiveCell {
    let stretch = stretch_for_ratio(ratio);
    let params = web(n, stretch, Web3dStrategy::None);
    let lin = params.linearise(0.0);
    let measured_ratio = lin.out_of_plane_frequency() / params.in_plane_frequency(0.0);
    let [dx, dy] = in_plane_direction();
    let k = &lin.stiffness;
    let k_in = k[(0, 0)] * dx * dx + 2.0 * k[(0, 1)] * dx * dy + k[(1, 1)] * dy * dy;
    let k_n = k[(2, 2)];
    // The main displacement A; the other one with SEED_FRACTION of its energy, ½K δ².
    let (d_in, d_n) = match start {
        Start::InPlane => (amplitude, amplitude * (SEED_FRACTION * k_in / k_n).sqrt()),
        Start::Normal => (amplitude * (SEED_FRACTION * k_n / k_in).sqrt(), amplitude),
    };
    let x0 = lin.equilibrium;
    let initial = Web3dInitial {
        position: [x0[0] + d_in * dx, x0[1] + d_in * dy, x0[2] + d_n],
        velocity: [0.0; 3],
        phi: 0.0,
    };
    let run = web3d::solve(&params, &initial, t_end, &settings());
    PassiveCell {
        strings: n,
        stretch,
        ratio: measured_ratio,
        start,
        amplitude,
        transfer: largest_share(&lin, &run, start == Start::Normal),
        transfer_exact: largest_exact_share(&params, &lin, &run, start == Start::Normal),
        start_exact: exact_share(
            &params,
            &lin,
            &run.trajectory.samples[0],
            start == Start::Normal,
        ),
        slack_events: run.slack_events,
        largest_strain: largest_strain_along(&params, &run.trajectory.samples),
        t_reached: run.trajectory.samples.last().map_or(0.0, |s| s.t),
        completed: !run.trajectory.failed(),
    }
}

fn active(n: usize, ratio: f64, periods: f64) -> ActiveCell {
    let stretch = stretch_for_ratio(ratio);
    let params = web(n, stretch, Web3dStrategy::Pump);
    let lin = params.linearise(params.phi_minus);
    let period = 1.0 / lin.out_of_plane_frequency();
    let t_end = periods * period;
    let [dx, dy] = in_plane_direction();
    let x0 = lin.equilibrium;
    let initial = Web3dInitial {
        position: [
            x0[0] + ACTIVE_SEED * dx,
            x0[1] + ACTIVE_SEED * dy,
            x0[2] + ACTIVE_START,
        ],
        velocity: [0.0; 3],
        phi: 0.0,
    };
    let run = web3d::solve(&params, &initial, t_end, &settings());
    let samples = &run.trajectory.samples;
    let in_plane_of = |s: &Web3dSample| (s.position[0] - x0[0]).hypot(s.position[1] - x0[1]);
    let normal_of = |s: &Web3dSample| (s.position[2] - x0[2]).abs();
    let in_plane = samples.iter().map(in_plane_of).fold(0.0, f64::max);
    let normal = samples.iter().map(normal_of).fold(0.0, f64::max);
    let mut history: Vec<(f64, f64)> = Vec::new();
    let mut normal_so_far: f64 = 0.0;
    let mut takeoff = None;
    let mut strain_so_far = f64::NEG_INFINITY;
    let mut in_plane_so_far: f64 = 0.0;
    let mut breaking = None;
    for s in samples {
        let k = ((s.t / period).ceil() as usize).max(1);
        if history.len() < k {
            history.resize(k, (0.0, 0.0));
        }
        let (d, z) = (in_plane_of(s), normal_of(s));
        let window = &mut history[k - 1];
        *window = (window.0.max(d / ACTIVE_SEED), window.1.max(z));
        normal_so_far = normal_so_far.max(z);
        in_plane_so_far = in_plane_so_far.max(d);
        strain_so_far = strain_so_far.max(largest_strain(&params, s.position, s.phi));
        if takeoff.is_none() && d > EXCITED_GROWTH * ACTIVE_SEED {
            takeoff = Some((s.t / period, normal_so_far, strain_so_far));
        }
        if breaking.is_none() && strain_so_far > MAJOR_AMPULLATE_BREAKING_STRAIN {
            breaking = Some((s.t / period, normal_so_far, in_plane_so_far / ACTIVE_SEED));
        }
    }
    ActiveCell {
        strings: n,
        stretch,
        ratio: lin.out_of_plane_frequency() / params.in_plane_frequency(params.phi_minus),
        growth: in_plane / ACTIVE_SEED,
        // Over the run's last linear normal period, not the whole run: the whole run's
        // maximum is the t = 0 share k_∥ seed²/(k_∥ seed² + k_n start²) (the pump only adds
        // normal energy), which depends on the ratio alone. The last period says where the
        // run ended: a share of order one if the in-plane motion took off with the normal
        // one, below the start's if the pump outgrew it.
        in_plane_share: largest_share_from(
            &lin,
            &run,
            true,
            samples.last().map_or(0.0, |s| s.t) - period,
        ),
        normal_amplitude: normal,
        takeoff_periods: takeoff.map(|t| t.0),
        takeoff_normal_amplitude: takeoff.map(|t| t.1),
        largest_strain: strain_so_far,
        takeoff_strain: takeoff.map(|t| t.2),
        breaking_periods: breaking.map(|b| b.0),
        breaking_normal_amplitude: breaking.map(|b| b.1),
        breaking_growth: breaking.map(|b| b.2),
        history,
        t_reached: samples.last().map_or(0.0, |s| s.t),
        completed: !run.trajectory.failed(),
    }
}

/// The measured sweep.
#[derive(Debug, Clone)]
pub struct Web3dSweep {
    /// Passive runs.
    pub passive: Vec<PassiveCell>,
    /// The peaks of the passive runs' exact share against the ratio, located by refinement.
    pub peaks: Vec<PassivePeak>,
    /// Active runs.
    pub active: Vec<ActiveCell>,
}

/// Run the sweep (parallel over all runs).
pub fn sweep(sizes: &Web3dSizes) -> Web3dSweep {
    let ratios = ratio_grid(sizes.ratios);
    let mut jobs = Vec::new();
    for &n in &STRINGS {
        for &r in &ratios {
            for start in [Start::InPlane, Start::Normal] {
                for amplitude in AMPLITUDES {
                    jobs.push((n, r, start, amplitude));
                }
            }
        }
    }
    let passive: Vec<PassiveCell> = jobs
        .par_iter()
        .map(|&(n, r, start, a)| passive(n, r, start, a, sizes.passive_t_end))
        .collect();
    let active_jobs: Vec<(usize, f64)> = STRINGS
        .iter()
        .flat_map(|&n| ratios.iter().map(move |&r| (n, r)))
        .collect();
    let active = active_jobs
        .par_iter()
        .map(|&(n, r)| active(n, r, sizes.active_periods))
        .collect();
    let peaks = refine_peaks(&passive, sizes);
    Web3dSweep {
        passive,
        peaks,
        active,
    }
}

fn passive_csv(cells: &[PassiveCell]) -> String {
    let mut out = String::from(
        "strings,stretch,ratio,start,amplitude,largest_other_share_linearised,largest_other_share_exact,start_share_exact,slack_events,largest_strain,past_breaking_strain,t_reached,completed\n",
    );
    for c in cells {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            c.strings,
            float(c.stretch),
            float(c.ratio),
            c.start.name(),
            float(c.amplitude),
            float(c.transfer),
            float(c.transfer_exact),
            float(c.start_exact),
            c.slack_events,
            float(c.largest_strain),
            u8::from(c.largest_strain > MAJOR_AMPULLATE_BREAKING_STRAIN),
            float(c.t_reached),
            u8::from(c.completed)
        );
    }
    out
}

/// A value ([`float`]) or an empty CSV field.
fn optional(x: Option<f64>) -> String {
    x.map(float).unwrap_or_default()
}

/// A float CSV field that every reader types as a float whatever the grid: the shortest
/// round-trip form, with `.0` on a whole number (`10.0`). A column of whole values
/// written `10` read as integers in one table and as floats in another (`t_reached`).
pub(super) fn float(x: f64) -> String {
    let text = x.to_string();
    if text.contains(['.', 'e']) || !x.is_finite() {
        text
    } else {
        text + ".0"
    }
}

fn active_csv(cells: &[ActiveCell]) -> String {
    let mut out = String::from(
        "strings,stretch,ratio,in_plane_growth,in_plane_share,normal_amplitude,takeoff_periods,takeoff_normal_amplitude,takeoff_strain,largest_strain,past_breaking_strain,breaking_periods,breaking_normal_amplitude,breaking_growth,t_reached,completed\n",
    );
    for c in cells {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            c.strings,
            float(c.stretch),
            float(c.ratio),
            float(c.growth),
            float(c.in_plane_share),
            float(c.normal_amplitude),
            optional(c.takeoff_periods),
            optional(c.takeoff_normal_amplitude),
            optional(c.takeoff_strain),
            float(c.largest_strain),
            u8::from(c.largest_strain > MAJOR_AMPULLATE_BREAKING_STRAIN),
            optional(c.breaking_periods),
            optional(c.breaking_normal_amplitude),
            optional(c.breaking_growth),
            float(c.t_reached),
            u8::from(c.completed)
        );
    }
    out
}

/// The active runs period by period: the in-plane growth and normal excursion within
/// each linear normal period.
fn growth_csv(cells: &[ActiveCell]) -> String {
    let mut out = String::from("strings,stretch,ratio,period,in_plane_growth,normal_amplitude\n");
    for c in cells {
        for (k, (growth, normal)) in c.history.iter().enumerate() {
            let _ = writeln!(
                out,
                "{},{},{},{},{},{}",
                c.strings,
                float(c.stretch),
                float(c.ratio),
                k + 1,
                float(*growth),
                float(*normal)
            );
        }
    }
    out
}

fn figure(path: &Path, sweep: &Web3dSweep) -> Result<(), String> {
    let mut panels = Vec::new();
    for (start, title) in [
        (
            Start::InPlane,
            "started in the plane: largest normal share (exact energies)",
        ),
        (
            Start::Normal,
            "started along the normal: largest in-plane share (exact energies)",
        ),
    ] {
        let mut series = Vec::new();
        for (i, &n) in STRINGS.iter().enumerate() {
            for (style, amplitude) in [(Style::Thin, AMPLITUDES[1]), (Style::Line, AMPLITUDES[2])] {
                let cells: Vec<&PassiveCell> = sweep
                    .passive
                    .iter()
                    .filter(|c| c.strings == n && c.start == start && c.amplitude == amplitude)
                    .collect();
                let x: Vec<f64> = cells.iter().map(|c| c.ratio).collect();
                let y: Vec<f64> = cells.iter().map(|c| c.transfer_exact).collect();
                series.push(Series::new(
                    &format!("N = {n}, {} mm", amplitude * 1e3),
                    &x,
                    &y,
                    plot::PALETTE[i],
                    style,
                ));
            }
            // The refined peaks of this web and start, every amplitude.
            let peaks: Vec<&PassivePeak> = sweep
                .peaks
                .iter()
                .filter(|p| p.strings == n && p.start == start)
                .collect();
            if !peaks.is_empty() {
                let x: Vec<f64> = peaks.iter().map(|p| p.ratio).collect();
                let y: Vec<f64> = peaks.iter().map(|p| p.share_exact).collect();
                series.push(Series::new(
                    &format!("N = {n}, refined peaks"),
                    &x,
                    &y,
                    plot::PALETTE[i],
                    Style::Markers,
                ));
            }
        }
        panels.push(Panel {
            title: title.into(),
            x_label: "linear ratio f_n / f_in".into(),
            y_label: "share of mode energy".into(),
            series,
            reference_lines: vec![(SEED_FRACTION, "seed".into())],
            log_y: true,
            ..Panel::default()
        });
    }
    let mut series = Vec::new();
    for (i, &n) in STRINGS.iter().enumerate() {
        let cells: Vec<&ActiveCell> = sweep.active.iter().filter(|c| c.strings == n).collect();
        let x: Vec<f64> = cells.iter().map(|c| c.ratio).collect();
        let y: Vec<f64> = cells.iter().map(|c| c.growth.max(1e-3)).collect();
        series.push(Series::new(
            &format!("N = {n}"),
            &x,
            &y,
            plot::PALETTE[i],
            Style::Line,
        ));
    }
    panels.push(Panel {
        title: "pumping along the normal: in-plane growth".into(),
        x_label: "linear ratio f_n / f_in".into(),
        y_label: "largest in-plane displacement / seed".into(),
        series,
        reference_lines: vec![(1.0, "seed".into()), (EXCITED_GROWTH, "excited".into())],
        log_y: true,
        ..Panel::default()
    });
    // Growth against periods at a few ratios: N = 3 lines, N = 6 markers (they agree).
    let ratios: Vec<f64> = {
        let mut r: Vec<f64> = sweep.active.iter().map(|c| c.stretch).collect();
        r.sort_by(f64::total_cmp);
        r.dedup();
        r
    };
    let mut series = Vec::new();
    for (i, index) in growth_figure_ratios(ratios.len()).into_iter().enumerate() {
        for (n, style) in [(STRINGS[0], Style::Line), (STRINGS[2], Style::Markers)] {
            let Some(c) = sweep
                .active
                .iter()
                .find(|c| c.strings == n && c.stretch == ratios[index])
            else {
                continue;
            };
            let x: Vec<f64> = (1..=c.history.len()).map(|k| k as f64).collect();
            let y: Vec<f64> = c.history.iter().map(|h| h.0.max(1e-3)).collect();
            series.push(Series::new(
                &format!("N = {n}, ratio {:.2}", c.ratio),
                &x,
                &y,
                plot::PALETTE[i],
                style,
            ));
        }
    }
    panels.push(Panel {
        title: "pumping: in-plane growth within each normal period".into(),
        x_label: "linear normal periods".into(),
        y_label: "in-plane displacement / seed".into(),
        series,
        reference_lines: vec![(1.0, "seed".into()), (EXCITED_GROWTH, "excited".into())],
        log_y: true,
        ..Panel::default()
    });
    let mut series = Vec::new();
    for (i, &n) in STRINGS.iter().enumerate() {
        let cells: Vec<&ActiveCell> = sweep
            .active
            .iter()
            .filter(|c| c.strings == n && c.takeoff_normal_amplitude.is_some())
            .collect();
        let x: Vec<f64> = cells.iter().map(|c| c.ratio).collect();
        let y: Vec<f64> = cells
            .iter()
            .map(|c| c.takeoff_normal_amplitude.unwrap_or(0.0))
            .collect();
        let style = if i == 0 { Style::Line } else { Style::Markers };
        series.push(Series::new(
            &format!("N = {n}"),
            &x,
            &y,
            plot::PALETTE[i],
            style,
        ));
    }
    panels.push(Panel {
        title: "pumping: normal amplitude at the in-plane take-off".into(),
        x_label: "linear ratio f_n / f_in".into(),
        y_label: "largest normal excursion before take-off (m)".into(),
        series,
        ..Panel::default()
    });
    let mut series = Vec::new();
    for (i, &n) in STRINGS.iter().enumerate() {
        let mut cells: Vec<&PassiveCell> = sweep
            .passive
            .iter()
            .filter(|c| c.strings == n && c.start == Start::InPlane && c.amplitude == AMPLITUDES[0])
            .collect();
        cells.sort_by(|a, b| a.stretch.total_cmp(&b.stretch));
        let x: Vec<f64> = cells.iter().map(|c| c.stretch * 1e3).collect();
        let y: Vec<f64> = cells.iter().map(|c| c.ratio).collect();
        let style = if i == 0 { Style::Line } else { Style::Markers };
        series.push(Series::new(
            &format!("N = {n}"),
            &x,
            &y,
            plot::PALETTE[i],
            style,
        ));
    }
    panels.push(Panel {
        title: "linear frequency ratio against pre-stretch (h = 25 mm)".into(),
        x_label: "pre-stretch a (mm)".into(),
        y_label: "f_n / f_in".into(),
        series,
        reference_lines: vec![
            (1.0 / 3.0, "1:3".into()),
            (0.5, "1:2".into()),
            (2.0 / 3.0, "2:3".into()),
        ],
        ..Panel::default()
    });
    plot::render(path, &panels, 2, (640, 480))
}

/// Run the section into `out_dir`: the figure `web3d-competition.png`, the raw
/// `web3d-passive.csv` and `web3d-active.csv`. Returns the markdown, whose links are
/// relative to the parent of `out_dir` (the report's README beside `out_dir`).
pub fn run(out_dir: &Path, quick: bool) -> Result<String, io::Error> {
    let sizes = if quick {
        Web3dSizes::quick()
    } else {
        Web3dSizes::full()
    };
    std::fs::create_dir_all(out_dir)?;
    let sweep = sweep(&sizes);
    std::fs::write(
        out_dir.join("web3d-passive.csv"),
        passive_csv(&sweep.passive),
    )?;
    std::fs::write(
        out_dir.join("web3d-passive-peaks.csv"),
        peaks_csv(&sweep.peaks),
    )?;
    std::fs::write(out_dir.join("web3d-active.csv"), active_csv(&sweep.active))?;
    std::fs::write(
        out_dir.join("web3d-active-growth.csv"),
        growth_csv(&sweep.active),
    )?;
    figure(&out_dir.join("web3d-competition.png"), &sweep).map_err(io::Error::other)?;
    let prefix = out_dir
        .file_name()
        .map(|name| format!("{}/", name.to_string_lossy()))
        .unwrap_or_default();
    Ok(markdown(&sweep, &sizes, &prefix))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_quick_section_writes_its_figure_and_data_and_says_what_it_measured() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("web3d");
        let md = run(&out, true).unwrap();
        let png = std::fs::read(out.join("web3d-competition.png")).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let passive = std::fs::read_to_string(out.join("web3d-passive.csv")).unwrap();
        let sizes = Web3dSizes::quick();
        assert_eq!(
            passive.lines().count(),
            1 + STRINGS.len() * sizes.ratios * 2 * AMPLITUDES.len()
        );
        let active = std::fs::read_to_string(out.join("web3d-active.csv")).unwrap();
        assert_eq!(active.lines().count(), 1 + STRINGS.len() * sizes.ratios);
        // Period by period: one row per linear normal period of every active run, and the
        // largest of a run's rows is its whole-run growth.
        let growth = std::fs::read_to_string(out.join("web3d-active-growth.csv")).unwrap();
        let periods = sizes.active_periods as usize;
        assert_eq!(
            growth.lines().count(),
            1 + STRINGS.len() * sizes.ratios * periods
        );
        let rows: Vec<f64> = growth
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(4).unwrap().parse().unwrap())
            .collect();
        for (run, line) in rows.chunks(periods).zip(active.lines().skip(1)) {
            let whole: f64 = line.split(',').nth(3).unwrap().parse().unwrap();
            assert_eq!(run.iter().copied().fold(0.0, f64::max), whole, "{line}");
        }
        assert!(md.contains("(web3d/web3d-competition.png)"));
        assert!(md.contains("What the data support"));
        // Every share is a share, and no seed vanishes: the linearised one starts at the seed
        // fraction, the exact one (and its start) is positive, and its largest is at least
        // its start.
        for line in passive.lines().skip(1) {
            let field = |i: usize| -> f64 { line.split(',').nth(i).unwrap().parse().unwrap() };
            let (linear, exact, start) = (field(5), field(6), field(7));
            assert!((0.5 * SEED_FRACTION..=1.0).contains(&linear), "{line}");
            assert!(exact <= 1.0 && start > 0.0 && exact >= start, "{line}");
        }
        // The refined peaks: each at least its grid point's share, located to the
        // resolution, and listed in the table.
        let peaks = std::fs::read_to_string(out.join("web3d-passive-peaks.csv")).unwrap();
        for line in peaks.lines().skip(1) {
            let field = |i: usize| -> f64 { line.split(',').nth(i).unwrap().parse().unwrap() };
            assert!(field(8) >= field(4), "{line}");
            assert!(field(6) <= 2.0 * passive_peaks::RESOLUTION, "{line}");
            assert!(
                md.contains(&format!("{:.4} ± {:.4}", field(5), field(6))),
                "{line}"
            );
        }
        assert!(md.contains("refined peaks: ratio ± resolution"));
        // Every run's largest strain is at least the web's prestrain (a − h)/ℓ₀ at rest,
        // and the breaking mark says whether it passes major ampullate silk's.
        for (line, strain_column) in passive
            .lines()
            .skip(1)
            .map(|l| (l, 9))
            .chain(active.lines().skip(1).map(|l| (l, 9)))
        {
            let fields: Vec<&str> = line.split(',').collect();
            let stretch: f64 = fields[1].parse().unwrap();
            let strain: f64 = fields[strain_column].parse().unwrap();
            let prestrain = (stretch - LEG) / NATURAL_LENGTH;
            assert!(strain >= prestrain - 1e-12, "{line}");
            let past = fields[strain_column + 1] == "1";
            assert_eq!(past, strain > MAJOR_AMPULLATE_BREAKING_STRAIN, "{line}");
        }
    }

    /// Regenerates the committed full section: `cargo test --release --lib
    /// report::web3d -- --ignored` writes docs/report/web3d/ and its section.md.
    #[test]
    #[ignore]
    fn regenerate_the_full_section_in_docs_report_web3d() {
        let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/report/web3d");
        let started = std::time::Instant::now();
        let md = run(&out, false).unwrap();
        std::fs::write(out.join("section.md"), &md).unwrap();
        eprintln!("full section in {:.1} s", started.elapsed().as_secs_f64());
    }

    #[test]
    fn the_active_in_plane_share_measures_the_run_not_its_start() {
        // The share at t = 0 follows from the start alone: E_∥ = ½ k_∥ seed², E_n = ½ k_n
        // start² with k_∥ along the seed's direction. It depends on the ratio, not on N.
        let sizes = Web3dSizes::quick();
        let ratio = ratio_grid(sizes.ratios)[0];
        let shares: Vec<f64> = STRINGS
            .iter()
            .map(|&n| {
                let params = web(n, stretch_for_ratio(ratio), Web3dStrategy::Pump);
                let lin = params.linearise(params.phi_minus);
                let [dx, dy] = in_plane_direction();
                let k = &lin.stiffness;
                let k_in = k[(0, 0)] * dx * dx + 2.0 * k[(0, 1)] * dx * dy + k[(1, 1)] * dy * dy;
                let e_in = k_in * ACTIVE_SEED * ACTIVE_SEED;
                let start = e_in / (e_in + k[(2, 2)] * ACTIVE_START * ACTIVE_START);
                let share = active(n, ratio, sizes.active_periods).in_plane_share;
                assert!(
                    (share / start - 1.0).abs() > 1e-3,
                    "N = {n}: share {share} is the start's {start}"
                );
                share
            })
            .collect();
        // The webs' nonlinear in-plane terms differ, so their runs' shares do too.
        let (lo, hi) = shares.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &s| {
            (lo.min(s), hi.max(s))
        });
        assert!(hi / lo - 1.0 > 1e-6, "{shares:?}");
    }

    #[test]
    fn the_grid_hits_the_linear_ratios_it_asks_for() {
        for r in [0.25, 0.5, 0.8] {
            let params = web(3, stretch_for_ratio(r), Web3dStrategy::None);
            let measured = params.out_of_plane_frequency(0.0) / params.in_plane_frequency(0.0);
            assert!((measured - r).abs() < 1e-12, "{measured} vs {r}");
        }
    }
}
