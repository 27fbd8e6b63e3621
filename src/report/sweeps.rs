//! The paper's open questions as measurements (§3.1, §3.2, §4 Discussion). Each sweep runs
//! its grid in parallel over all cores with a progress bar, writes its raw results as CSV,
//! and returns the aggregate the report plots and concludes from. Grids are deterministic,
//! so the same command gives the same numbers.

use crate::analysis::{self, OrbitClass};
use crate::model::paper;
use crate::model::shake::{self, ShakeInitial, ShakeParams};
use crate::model::vibrate::{self, StrandWeb, VibrateInitial, Web};
use crate::model::whirl::{self, Formulation, WhirlInitial, WhirlParams};
use crate::ode::OdeSettings;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::f64::consts::PI;
use std::fmt::Write;

/// Grid sizes of the sweeps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepSizes {
    /// Initial positions per radius and radii, for the orbit and stabilimentum sweeps.
    pub orbit_angles: usize,
    /// Radii of the initial positions within a leg-span (0.01 … 0.05 m).
    pub orbit_radii: usize,
    /// Pre-stretch values a.
    pub stretches: usize,
    /// Stiffening factors of the stabilimentum.
    pub stiffenings: usize,
    /// Pivot speeds ω from 5 to 13 rad/s.
    pub omegas: usize,
    /// Initial θ values of the whirl grid (θ̇ and ζ grids are fixed).
    pub whirl_thetas: usize,
    /// Damping coefficients.
    pub dampings: usize,
}

impl SweepSizes {
    /// The committed report's grids.
    pub fn full() -> Self {
        Self {
            orbit_angles: 12,
            orbit_radii: 3,
            stretches: 7,
            stiffenings: 6,
            omegas: 17,
            whirl_thetas: 7,
            dampings: 9,
        }
    }
    /// Small grids for CI, so the report cannot rot.
    pub fn quick() -> Self {
        Self {
            orbit_angles: 4,
            orbit_radii: 2,
            stretches: 3,
            stiffenings: 3,
            omegas: 5,
            whirl_thetas: 2,
            dampings: 3,
        }
    }
}

fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if n <= 1 {
        return vec![lo];
    }
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

fn progress(label: &str, total: usize) -> ProgressBar {
    let bar = ProgressBar::new(total as u64);
    if let Ok(style) = ProgressStyle::with_template(
        "{prefix:>14} [{bar:30}] {pos}/{len} runs, {elapsed} elapsed, ETA {eta}",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_prefix(label.to_string());
    bar
}

fn settings() -> OdeSettings {
    // 1e-9 is ample for classifying orbits and detecting contacts (docs/validation.md:
    // position errors ≤ 1e-7 m over the figure runs) and halves the sweeps' time.
    OdeSettings {
        rtol: 1e-9,
        atol: 1e-11,
        ..OdeSettings::default()
    }
}

/// Innermost ring of the orbit sweep's starts, m (the outermost is the leg-span).
pub const INNER_RING: f64 = 0.01;

/// Tangential speeds of the orbit sweep's starts, m/s: at rest, Figure 5b's impetus
/// (0.03 m/s) and a stronger one.
pub fn orbit_impetus() -> [f64; 3] {
    let [_, vx, _, vy] = paper::FIGURE_5B_INITIAL;
    [0.0, vx.hypot(vy), 0.1]
}

/// Initial conditions within a leg-span: positions on rings of radius 0.01–0.05 m, at rest
/// or with a tangential impetus of 0.03 m/s (Figure 5b's) or 0.1 m/s.
fn orbit_starts(sizes: &SweepSizes) -> Vec<VibrateInitial> {
    let mut starts = Vec::new();
    for r in linspace(INNER_RING, paper::LEG_SPAN, sizes.orbit_radii) {
        for i in 0..sizes.orbit_angles {
            let angle = 2.0 * PI * (i as f64 + 0.25) / sizes.orbit_angles as f64;
            for speed in orbit_impetus() {
                let (s, c) = angle.sin_cos();
                starts.push(VibrateInitial {
                    x: r * c,
                    vx: -speed * s,
                    y: r * s,
                    vy: speed * c,
                });
            }
        }
    }
    starts
}

/// One classified run: the start, its orbit class and its angular-momentum reversals.
type Classified = (VibrateInitial, OrbitClass, usize);

/// One stabilimentum run: the start, the major axis from the vertical (rad), the
/// anisotropy and the orbit class.
type Oriented = (VibrateInitial, f64, f64, OrbitClass);

/// Box-versus-loop fraction for one web over a set of starts, with per-run rows.
fn classify(web: &Web, starts: &[VibrateInitial], t_end: f64) -> Vec<Classified> {
    starts
        .iter()
        .map(|initial| {
            let run = vibrate::solve(web, initial, t_end, &settings());
            let c = |n: &str| run.column(n).unwrap_or_default();
            let (class, reversals) = analysis::orbit_class(&c("x"), &c("y"), &c("vx"), &c("vy"));
            (*initial, class, reversals)
        })
        .collect()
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
    /// order of [`orbit_impetus`]: how the answer depends on the impetus chosen.
    pub by_impetus: Vec<(f64, f64)>,
    /// Box fraction among the starts on each ring (radius m, fraction).
    pub by_ring: Vec<(f64, f64)>,
}

/// Box fraction of the rows whose start satisfies `pick`.
fn box_fraction_where(rows: &[Classified], pick: impl Fn(&VibrateInitial) -> bool) -> f64 {
    let chosen: Vec<&Classified> = rows.iter().filter(|(i, _, _)| pick(i)).collect();
    let boxes = chosen
        .iter()
        .filter(|(_, c, _)| *c == OrbitClass::Box)
        .count();
    boxes as f64 / chosen.len().max(1) as f64
}

/// Box versus loop against web tension, for 3, 4 and 6 strings (§4's claim that box orbits
/// appear more often in tense webs). Returns the cells and the raw CSV.
pub fn orbits_vs_tension(sizes: &SweepSizes) -> (Vec<OrbitCell>, String) {
    let base = StrandWeb::paper();
    let stretches = linspace(0.005, 0.08, sizes.stretches);
    let starts = orbit_starts(sizes);
    let cells: Vec<(usize, f64)> = paper::DISCUSSION_STRING_COUNTS
        .iter()
        .flat_map(|&n| stretches.iter().map(move |&a| (n, a)))
        .collect();
    let bar = progress("box vs loop", cells.len() * starts.len());
    let results: Vec<(usize, f64, Vec<Classified>)> = cells
        .par_iter()
        .map(|&(n, a)| {
            let web = Web::Strands(StrandWeb::regular(
                n,
                base.mass,
                base.stiffness[0],
                base.natural_length,
                a,
            ));
            let rows = classify(&web, &starts, paper::FIGURE_5_DURATION);
            bar.inc(starts.len() as u64);
            (n, a, rows)
        })
        .collect();
    bar.finish_and_clear();
    let mut csv = String::from("strings,stretch,x0,vx0,y0,vy0,class,momentum_reversals\n");
    let mut out = Vec::new();
    for (n, a, rows) in &results {
        let boxes = rows
            .iter()
            .filter(|(_, c, _)| *c == OrbitClass::Box)
            .count();
        for (i, class, reversals) in rows {
            let _ = writeln!(
                csv,
                "{n},{a},{},{},{},{},{},{reversals}",
                i.x,
                i.vx,
                i.y,
                i.vy,
                class.name()
            );
        }
        // Starts were built from exact radii and speeds; compare with a relative tolerance.
        let near = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1e-3);
        let by_impetus = orbit_impetus()
            .iter()
            .map(|&v| (v, box_fraction_where(rows, |i| near(i.vx.hypot(i.vy), v))))
            .collect();
        let by_ring = linspace(INNER_RING, paper::LEG_SPAN, sizes.orbit_radii)
            .iter()
            .map(|&r| (r, box_fraction_where(rows, |i| near(i.x.hypot(i.y), r))))
            .collect();
        out.push(OrbitCell {
            strings: *n,
            stretch: *a,
            tension: base.stiffness[0] * a,
            box_fraction: boxes as f64 / rows.len() as f64,
            runs: rows.len(),
            by_impetus,
            by_ring,
        });
    }
    (out, csv)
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

/// Principal axis (angle from the vertical, rad) and anisotropy of a path's positions.
fn principal_axis(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
        sxy += (a - mx) * (b - my);
    }
    let angle_from_x = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let mean = 0.5 * (sxx + syy);
    let spread = (0.25 * (sxx - syy).powi(2) + sxy * sxy).sqrt();
    let (major, minor) = (mean + spread, (mean - spread).max(0.0));
    (PI / 2.0 - angle_from_x, 1.0 - minor / major)
}

/// A stabilimentum: the vertical strands of a six-string web made stiffer (§4). Does the
/// motion acquire a preferred axis, and how strongly? Starts at rest 3 cm from the centre
/// in every direction of a half-turn.
pub fn stabilimentum(sizes: &SweepSizes) -> (Vec<StabilimentumCell>, String) {
    let base = StrandWeb::regular(
        6,
        paper::VIBRATE_MASS,
        paper::VIBRATE_STIFFNESS,
        paper::VIBRATE_NATURAL_LENGTH,
        paper::PRESTRETCH,
    );
    let factors = match sizes.stiffenings {
        0 | 1 => vec![1.0],
        n => (0..n)
            .map(|i| 10f64.powf(i as f64 / (n - 1) as f64))
            .collect(),
    };
    let directions = sizes.orbit_angles * sizes.orbit_radii;
    let starts: Vec<VibrateInitial> = (0..directions)
        .map(|i| {
            let angle = PI * (i as f64 + 0.5) / directions as f64;
            VibrateInitial {
                x: 0.03 * angle.cos(),
                vx: 0.0,
                y: 0.03 * angle.sin(),
                vy: 0.0,
            }
        })
        .collect();
    let bar = progress("stabilimentum", factors.len() * starts.len());
    let results: Vec<(f64, Vec<Oriented>, f64)> = factors
        .par_iter()
        .map(|&factor| {
            let mut web = base.clone();
            for (j, anchor) in web.anchors.iter().enumerate() {
                if anchor[0].abs() < 1e-9 {
                    web.stiffness[j] = base.stiffness[j] * factor;
                }
            }
            let ratio = axis_frequency_ratio(&web);
            let web = Web::Strands(web);
            let rows = starts
                .iter()
                .map(|initial| {
                    let run = vibrate::solve(&web, initial, paper::FIGURE_5_DURATION, &settings());
                    let c = |n: &str| run.column(n).unwrap_or_default();
                    let (axis, anisotropy) = principal_axis(&c("x"), &c("y"));
                    let (class, _) = analysis::orbit_class(&c("x"), &c("y"), &c("vx"), &c("vy"));
                    bar.inc(1);
                    (*initial, axis, anisotropy, class)
                })
                .collect();
            (factor, rows, ratio)
        })
        .collect();
    bar.finish_and_clear();
    let mut csv = String::from("factor,x0,y0,major_axis_from_vertical_deg,anisotropy,class\n");
    let mut out = Vec::new();
    for (factor, rows, ratio) in &results {
        let mut offset = 0.0;
        let mut anisotropy = 0.0;
        let mut boxes = 0;
        for (i, axis, a, class) in rows {
            let deg = axis.to_degrees().rem_euclid(180.0);
            let to_axis = (deg % 90.0).min(90.0 - deg % 90.0);
            offset += to_axis;
            anisotropy += a;
            boxes += usize::from(*class == OrbitClass::Box);
            let _ = writeln!(csv, "{factor},{},{},{deg},{a},{}", i.x, i.y, class.name());
        }
        let n = rows.len() as f64;
        out.push(StabilimentumCell {
            factor: *factor,
            axis_offset_deg: offset / n,
            anisotropy: anisotropy / n,
            box_fraction: boxes as f64 / n,
            frequency_ratio: *ratio,
        });
    }
    (out, csv)
}

/// √(K_yy/K_xx) of the web's stiffness matrix at the centre: strand j contributes
/// k_j r̂r̂ᵀ + (T_j/L_j)(I − r̂r̂ᵀ) (the linearisation behind eq. 16).
fn axis_frequency_ratio(web: &StrandWeb) -> f64 {
    let (mut kxx, mut kyy) = (0.0, 0.0);
    for (j, &[zx, zy]) in web.anchors.iter().enumerate() {
        let length = zx.hypot(zy);
        let (ux, uy) = (zx / length, zy / length);
        let tension_over_length = web.stiffness[j] * (length - web.natural_length) / length;
        kxx += web.stiffness[j] * ux * ux + tension_over_length * (1.0 - ux * ux);
        kyy += web.stiffness[j] * uy * uy + tension_over_length * (1.0 - uy * uy);
    }
    (kyy / kxx).sqrt()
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
    /// Highest z reached, m; `None` for a start the Jacobi bound excludes (not run).
    pub z_max: Option<f64>,
    /// Jacobi integral of the start, J/kg.
    pub jacobi: f64,
    /// True when J₀ < −½ω²(b + ℓ)²: the start provably never reaches the web plane
    /// ([`WhirlParams::may_reach_web`]), so it needs no run.
    pub excluded: bool,
    /// Highest z the Jacobi integral allows, −ℓ cos θ_max, m
    /// ([`WhirlParams::highest_reachable_theta`]).
    pub z_bound: f64,
}

/// The whirl for ω from 5 to 13 over a grid of initial conditions: which runs reach z > 0
/// (the body touching the web, §3.2), and when. Starts the Jacobi bound excludes are not
/// integrated: they provably stay below the web.
pub fn whirl_contacts(sizes: &SweepSizes) -> (Vec<WhirlContact>, String) {
    let (lo, hi) = paper::WHIRL_OMEGA_RANGE;
    let omegas = linspace(lo, hi, sizes.omegas);
    let mut starts = Vec::new();
    for theta in linspace(0.02, 1.2, sizes.whirl_thetas) {
        for theta_dot in [0.0, 2.5, 5.0, 10.0] {
            for zeta in [0.0, PI / 2.0, PI, -PI / 2.0] {
                starts.push(WhirlInitial {
                    theta,
                    theta_dot,
                    zeta,
                    zeta_dot: 0.0,
                });
            }
        }
    }
    let jobs: Vec<(f64, WhirlInitial)> = omegas
        .iter()
        .flat_map(|&w| starts.iter().map(move |s| (w, *s)))
        .collect();
    let bar = progress("whirl contacts", jobs.len());
    let results: Vec<WhirlContact> = jobs
        .par_iter()
        .map(|&(omega, initial)| {
            let params = WhirlParams::paper(omega);
            let jacobi = params.initial_jacobi(&initial);
            let z_bound = params
                .highest_reachable_theta(jacobi)
                .map_or(f64::NAN, |theta| -params.leg_length * theta.cos());
            let excluded = !params.may_reach_web(&initial);
            let (first_contact, z_max) = if excluded {
                (None, None)
            } else {
                let run = whirl::solve(
                    &params,
                    &initial,
                    paper::FIGURE_4_DURATION,
                    &settings(),
                    Formulation::Cartesian,
                );
                let first_contact = run
                    .samples
                    .iter()
                    .find(|s| s.position[2] > 0.0)
                    .map(|s| s.t);
                let z_max = run
                    .samples
                    .iter()
                    .map(|s| s.position[2])
                    .fold(f64::NEG_INFINITY, f64::max);
                (first_contact, Some(z_max))
            };
            bar.inc(1);
            WhirlContact {
                omega,
                initial,
                first_contact,
                z_max,
                jacobi,
                excluded,
                z_bound,
            }
        })
        .collect();
    bar.finish_and_clear();
    let mut csv = String::from(
        "omega,theta0,theta_dot0,zeta0,zeta_dot0,jacobi0,jacobi_web_plane,excluded_by_jacobi,z_bound,touches_web,first_contact_s,z_max\n",
    );
    for r in &results {
        let i = r.initial;
        let contact = r.first_contact.map(|t| t.to_string()).unwrap_or_default();
        let z_max = r.z_max.map(|z| z.to_string()).unwrap_or_default();
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{},{},{contact},{z_max}",
            r.omega,
            i.theta,
            i.theta_dot,
            i.zeta,
            i.zeta_dot,
            r.jacobi,
            WhirlParams::paper(r.omega).web_plane_jacobi(),
            r.excluded,
            r.z_bound,
            r.first_contact.is_some(),
        );
    }
    (results, csv)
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

/// The shake with a dissipative term: the amplitude at which pumping balances it, against
/// the damping coefficient (§3.1: "dissipative effects … preventing the amplitude from
/// becoming too large").
pub fn shake_dissipation(sizes: &SweepSizes) -> (Vec<DampingCell>, String) {
    let dampings: Vec<f64> = linspace(-3.5, -1.5, sizes.dampings)
        .into_iter()
        .map(|e| 10f64.powf(e))
        .collect();
    let bar = progress("shake damping", dampings.len());
    let results: Vec<DampingCell> = dampings
        .par_iter()
        .map(|&damping| {
            let params = ShakeParams {
                damping,
                ..ShakeParams::paper()
            };
            let run = shake::solve(
                &params,
                &ShakeInitial {
                    x: paper::FIGURE_2_X0,
                    vx: 0.0,
                    phi: paper::PHI_MINUS,
                },
                20.0,
                &settings(),
            );
            // Half the peak-to-peak of each cycle: a maximum and the minimum after it.
            let swings: Vec<f64> = run
                .switches
                .windows(2)
                .filter(|w| w[0].phi_after == params.phi_minus)
                .map(|w| 0.5 * (w[0].x - w[1].x))
                .collect();
            let tail = &swings[swings.len().saturating_sub(5)..];
            let amplitude = (tail.len() == 5).then(|| tail.iter().sum::<f64>() / 5.0);
            let settled = tail.len() == 5 && (tail[4] - tail[3]).abs() < 1e-3 * tail[4];
            bar.inc(1);
            DampingCell {
                damping,
                damping_ratio: params.damping_ratio(),
                amplitude,
                estimate: params.balanced_amplitude(),
                settled,
            }
        })
        .collect();
    bar.finish_and_clear();
    let mut csv =
        String::from("damping,damping_ratio,balanced_amplitude,linear_estimate,settled\n");
    for r in &results {
        let amplitude = r.amplitude.map(|a| a.to_string()).unwrap_or_default();
        let _ = writeln!(
            csv,
            "{},{},{amplitude},{},{}",
            r.damping, r.damping_ratio, r.estimate, r.settled
        );
    }
    (results, csv)
}
