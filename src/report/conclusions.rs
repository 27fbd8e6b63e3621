//! The sweeps' figures and conclusions: the paper's open questions (box versus loop orbits
//! against tension, a stabilimentum, the whirl's contacts with the web, the shake under
//! dissipation) plotted from the sweeps' cells, each answered in sentences whose every
//! number comes from the cells.

use super::plot::{self, Panel, Series, Style};
use super::sweeps;
use std::fmt::Write;
use std::path::Path;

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
pub(super) struct Conclusions {
    pub(super) orbits: String,
    pub(super) stabilimentum: String,
    pub(super) whirl: String,
    pub(super) damping: String,
    /// The web3d section's markdown (src/report/web3d.rs).
    pub(super) web3d: String,
    /// The whole web's section's markdown (src/report/network.rs).
    pub(super) network: String,
    /// Each sweep's grid in words, from its spec: orbits, stabilimentum, whirl, damping.
    pub(super) grids: [String; 4],
}

/// The four sweeps' grids in words, read from their specs (no grid written twice).
pub(super) fn grid_texts(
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

pub(super) fn sweep_figures(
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
        network: String::new(),
        grids: Default::default(),
    })
}
