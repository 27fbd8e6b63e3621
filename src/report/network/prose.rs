//! The whole web's section as markdown: tables from the runs and conclusions that say no
//! more than the numbers (each sentence computed from them).

use super::{Arrival, NetworkSizes, PumpEnergy, Reduced, WebModes};
use crate::model::network::signals::EnergySplit;
use std::fmt::Write;

/// A relative difference: in per cent when it is at least 0.1 %, else as a power of ten
/// (the thread mass's effect is 10⁻⁵).
fn pct(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e-3 {
        format!("{:+.1} %", 100.0 * x)
    } else {
        format!("{x:+.1e}")
    }
}

/// Time-averaged shares of the energy above equilibrium over the samples from `from` (s):
/// (spider kinetic, threads kinetic, threads elastic, gravity), each over the total.
pub(super) fn shares(p: &PumpEnergy, from: f64) -> [f64; 4] {
    let rows: Vec<&EnergySplit> =
        p.t.iter()
            .zip(&p.split)
            .filter(|(t, _)| **t >= from)
            .map(|(_, e)| e)
            .collect();
    let total: f64 = rows.iter().map(|e| e.total()).sum();
    let sum = |f: fn(&EnergySplit) -> f64| rows.iter().map(|e| f(e)).sum::<f64>() / total;
    [
        sum(|e| e.spider_kinetic),
        sum(|e| e.thread_kinetic),
        sum(|e| e.elastic),
        sum(|e| e.gravity),
    ]
}

/// The section's markdown; `prefix` is the folder of its files relative to the README.
pub(super) fn markdown(
    sizes: &NetworkSizes,
    r: &Reduced,
    table: &[WebModes],
    pump: &PumpEnergy,
    arrivals: &[Arrival],
    prefix: &str,
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "### The whole web: the reduced models against a network of silk threads (issue 19)\n"
    );
    // (a)
    let _ = writeln!(
        s,
        "**(a) The paper's frequencies on the full web.** The reduced predictions, computed by the other models: eq. (16)'s in-plane frequency of the three strings {:.4} Hz, eq. (24)'s shake {:.4} Hz, web3d's out-of-plane frequency of the three strings (point mass, h = 0) {:.4} Hz. The network's lowest mode with in-plane share < ½ (out of the plane) and ≥ ½ (in the plane), the spider (0.2 g) a point mass at the hub; orb webs hang vertically (gravity in the plane), {} radials × {} rings, {} segments per massive thread; the radial webs with silk mass {} segments. Raw: [{prefix}network-modes.csv]({prefix}network-modes.csv).\n",
        r.eq16,
        r.eq24,
        r.web3d_out,
        sizes.orb.0,
        sizes.orb.1,
        sizes.orb_segments,
        sizes.radial_segments
    );
    let _ = writeln!(
        s,
        "| web | thread mass (kg) | out of plane (Hz) | vs reduced | in plane (Hz) | vs eq. (16) |\n| --- | --- | --- | --- | --- | --- |"
    );
    for w in table {
        let (out_ref, in_ref) = match w.against {
            "eq24" => (r.eq24, f64::NAN),
            _ => (r.web3d_out, r.eq16),
        };
        let in_cell = if in_ref.is_finite() {
            pct(w.in_plane / in_ref - 1.0)
        } else {
            "—".into()
        };
        let _ = writeln!(
            s,
            "| {} | {:.3e} | {:.4} | {} ({}) | {:.4} | {} |",
            w.web,
            w.thread_mass,
            w.out_of_plane,
            pct(w.out_of_plane / out_ref - 1.0),
            if w.against == "eq24" {
                "eq. 24"
            } else {
                "web3d"
            },
            w.in_plane,
            in_cell
        );
    }
    let massless_orb = table
        .iter()
        .find(|w| w.web.contains("realistic") && w.thread_mass == 0.0);
    let massive_orb = table
        .iter()
        .find(|w| w.web.contains("realistic") && w.thread_mass > 0.0);
    // The largest relative change of the spider's two modes between the paper's-silk orb
    // rows and the realistic ones (same mass state).
    let paper_rows: Vec<&WebModes> = table
        .iter()
        .filter(|w| w.web.contains("paper's silk in every"))
        .collect();
    let real_rows: Vec<&WebModes> = table
        .iter()
        .filter(|w| w.web.contains("realistic"))
        .collect();
    let spiral_effect = paper_rows
        .iter()
        .zip(&real_rows)
        .flat_map(|(p, q)| {
            [
                q.out_of_plane / p.out_of_plane - 1.0,
                q.in_plane / p.in_plane - 1.0,
            ]
        })
        .fold(0.0f64, |m, x| if x.abs() > m.abs() { x } else { m });
    // The largest relative change the silk's mass makes on the radial webs' modes.
    let radial_mass_effect = table
        .chunks(2)
        .take(2)
        .flat_map(|p| {
            [
                p[1].out_of_plane / p[0].out_of_plane - 1.0,
                p[1].in_plane / p[0].in_plane - 1.0,
            ]
        })
        .fold(0.0f64, |m, x| if x.abs() > m.abs() { x } else { m });
    if let (Some(a), Some(b)) = (massless_orb, massive_orb) {
        let _ = writeln!(
            s,
            "\nWhat the data support: the massless radial webs reproduce the reduced frequencies (their rows: differences at round-off), and the paper's silk's own mass shifts them by {} or less. On the orb web of realistic silk the spider's out-of-plane mode is {:.4} Hz with massless threads and {:.4} Hz with their mass ({}), {} from web3d's and {} from eq. (24)'s shake; in the plane {:.4} Hz, {} from eq. (16). So on these webs the distance from the reduced predictions is the geometry's — more radials, shorter, at the orb web's tensions, with the spiral and the frame (the massless orb rows) — not the thread mass's; and the spiral's silk (flagelliform or the paper's, at the same 5 µN) changes the spider's modes by {} or less. The glue droplets' mass is not in the realistic silk (docs/network.md). These are these webs' numbers; other radii and prestresses give others.\n",
            pct(radial_mass_effect),
            a.out_of_plane,
            b.out_of_plane,
            pct(b.out_of_plane / a.out_of_plane - 1.0),
            pct(b.out_of_plane / r.web3d_out - 1.0),
            pct(b.out_of_plane / r.eq24 - 1.0),
            b.in_plane,
            pct(b.in_plane / r.eq16 - 1.0),
            pct(spiral_effect)
        );
    }
    // (b)
    let n = pump.split.len();
    let (e0, e1) = (pump.split[0].total(), pump.split[n - 1].total());
    let t_end = pump.t[n - 1];
    // The energy a sample after the first switch, and the swing (half the normal
    // excursion's peak to peak) in the first and the last third of the run.
    let after_first = pump
        .t
        .iter()
        .position(|t| *t > pump.first_switch)
        .map_or(e1, |i| pump.split[i].total());
    let swing = |from: f64, to: f64| {
        let (lo, hi) = pump
            .t
            .iter()
            .zip(&pump.z)
            .filter(|(t, _)| **t >= from && **t <= to)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (_, z)| {
                (lo.min(*z), hi.max(*z))
            });
        0.5 * (hi - lo)
    };
    let (swing0, swing1) = (swing(0.0, t_end / 3.0), swing(2.0 * t_end / 3.0, t_end));
    let sh = shares(pump, 2.0 * t_end / 3.0);
    let _ = writeln!(
        s,
        "**(b) Pumping on a full orb web.** The small orb web (6 radials, 2 rings, one segment a thread, gravity in the plane), the spider on legs (h = 10 mm, φ₋ = 0, φ₊ = 30°) gripping the hub ring, pumping from 1 mm out of the plane for {t_end} s: {} posture switches; the swing (half the normal excursion's peak to peak) grows from {:.2} mm in the first third of the run to {:.2} mm in the last. The energy above the loaded equilibrium is {e0:.3e} J at the start, {after_first:.3e} J just after the first switch ({:.2} ms: the spider switches at its first turning point, which the threads' ringing brings early; the dwell only spaces later switches) and {e1:.3e} J at the end (× {:.1} after the first switch). Averaged over the last third of the run it is {:.1} % the spider's kinetic energy, {:.1} % the threads' kinetic energy, {:.1} % their elastic energy and {:.1} % gravity's. Raw: [{prefix}network-pump-energy.csv]({prefix}network-pump-energy.csv).\n\n![pump energy]({prefix}network-pump-energy.png)\n",
        pump.switches,
        swing0 * 1e3,
        swing1 * 1e3,
        pump.first_switch * 1e3,
        e1 / after_first,
        100.0 * sh[0],
        100.0 * sh[1],
        100.0 * sh[2],
        100.0 * sh[3]
    );
    let _ = writeln!(
        s,
        "What the data support: §3.1's pumping builds amplitude on this full web (× {:.1} in energy after the first switch, × {:.0} in the swing), but the spider's kinetic energy is only {:.1} % of what the switches put in; the threads' kinetic energy, {:.1} %, is the threads' own vibration (their mass, {:.2e} kg, is {:.1e} of the spider's, so only fast motion carries that much), and the elastic term holds both the swing's potential energy and that vibration's. If the swing shares its energy evenly between kinetic and potential over a cycle (a linear swing does), the swing holds ≈ {:.0} % and the threads' vibration the rest: each instantaneous posture switch (eq. 14: massless legs) jerks the gripped nodes by h(sin φ₊ − sin φ₋) and rings the threads, and without damping in the silk that energy stays there. One web, one posture pair, one undamped run: not a law for orb webs; Kelvin–Voigt damping (`Silk::damping`) would take the ringing out, and is not measured here.\n",
        e1 / after_first,
        swing1 / swing0,
        100.0 * sh[0],
        100.0 * sh[1],
        pump.thread_mass,
        pump.thread_mass / crate::model::paper::SPIDER_MASS,
        200.0 * sh[0]
    );
    // (c)
    let _ = writeln!(
        s,
        "**(c) A prey's impulse reaching the spider.** An 8 × 4 orb web of realistic silk ({} segments a thread), gravity in the plane, an impulse of {:.0e} N·s at the outer ring's node on radial 0 (out of the plane: transverse; along the radial: axial), the reference integrator for {:.1} ms. The path runs along the radials to the spider; its time at the radials' transverse speed √(T/μ) and axial speed √(EA/μ₀) (`model::network::signals`) against the first time the spider's displacement reaches 1 % and 10 % of its largest in the window. Raw: [{prefix}network-arrivals.csv]({prefix}network-arrivals.csv).\n",
        sizes.impulse_segments,
        super::IMPULSE,
        super::IMPULSE_WINDOW * 1e3
    );
    let _ = writeln!(
        s,
        "| spider | impulse | path (m) | path / √(T/μ) (ms) | path / √(EA/μ₀) (ms) | arrival 1 % (ms) | arrival 10 % (ms) | largest displacement (m) |\n| --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for a in arrivals {
        let _ = writeln!(
            s,
            "| {} | {} | {:.4} | {:.3} | {:.3} | {:.3} | {:.3} | {:.2e} |",
            a.spider,
            a.direction,
            a.path,
            a.transverse_time * 1e3,
            a.axial_time * 1e3,
            a.arrival_1 * 1e3,
            a.arrival_10 * 1e3,
            a.peak
        );
    }
    let _ = writeln!(s, "\n![arrivals]({prefix}network-arrivals.png)\n");
    let find = |spider: &str, dir: &str| {
        arrivals
            .iter()
            .find(|a| a.spider == spider && a.direction == dir)
    };
    let mut support = String::from("What the data support:");
    for dir in ["transverse", "axial"] {
        if let Some(a) = find("point mass at the hub", dir) {
            let nearer =
                if (a.arrival_10 - a.transverse_time).abs() < (a.arrival_10 - a.axial_time).abs() {
                    "transverse"
                } else {
                    "axial"
                };
            let _ = write!(
                support,
                " the {dir} impulse reaches the hub spider (10 %) at {:.3} ms, nearer the {nearer} wave's path time ({:.3} ms transverse, {:.3} ms axial);",
                a.arrival_10 * 1e3,
                a.transverse_time * 1e3,
                a.axial_time * 1e3
            );
        }
        if let (Some(h), Some(o)) = (
            find("point mass at the hub", dir),
            find("point mass off the hub", dir),
        ) {
            let _ = write!(
                support,
                " off the hub the spider's largest {dir} displacement is {:.2} × the hub spider's, arriving {:+.3} ms later;",
                o.peak / h.peak,
                (o.arrival_10 - h.arrival_10) * 1e3
            );
        }
    }
    if let (Some(h), Some(l)) = (
        find("point mass at the hub", "transverse"),
        find("on legs at the hub", "transverse"),
    ) {
        let _ = write!(
            support,
            " on legs gripping the hub ring the spider feels the transverse impulse {:+.3} ms from the hub spider, with {:.2} × its displacement (the legs end {:.3} m nearer the struck node);",
            (l.arrival_10 - h.arrival_10) * 1e3,
            l.peak / h.peak,
            h.path - l.path
        );
    }
    support.push_str(" one web, one struck node and a linear impulse; the arrival at a threshold depends on the threshold (the bead chain spreads the front), so the times are a bracket, not a measurement of a sharp front.\n");
    let _ = writeln!(s, "{support}");
    s
}
