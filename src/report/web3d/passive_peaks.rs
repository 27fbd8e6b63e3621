//! The passive sweep's peaks, located by refinement (issue 21, item 2): a resonance tongue is
//! narrow and bends with amplitude, so the 16-ratio grid can miss its peak or report a grid
//! point beside it. Each local maximum of a curve's exact share (a run's largest
//! E_other/(E_∥ + E_n) with the exact energies of the nonlinear motion,
//! [`crate::model::web3d_energy`]) is refined: a fine grid across its two grid neighbours,
//! then golden-section search to [`RESOLUTION`]. The linearised share is reported beside it.

use super::*;
use crate::model::web3d_energy::exact_mode_energies;

/// Half-width in linear ratio f_n/f_∥ to which each peak is located.
pub const RESOLUTION: f64 = 1e-4;
/// A grid local maximum of the exact share counts as a peak (is refined) when it is above
/// this many times the run's own exact share at t = 0: a transfer, not the seed's wobble.
pub const PEAK_GAIN: f64 = 2.0;
/// Intervals of the fine grid across a peak's two grid neighbours.
const FINE: usize = 8;

/// A peak of one curve (web, start, amplitude) of the exact share against the ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassivePeak {
    /// Strands N.
    pub strings: usize,
    /// Which motion the runs start in.
    pub start: Start,
    /// Amplitude of the main motion, m.
    pub amplitude: f64,
    /// Linear ratio of the grid point that is a local maximum.
    pub grid_ratio: f64,
    /// Exact share at that grid point.
    pub grid_share: f64,
    /// Linear ratio of the refined peak.
    pub ratio: f64,
    /// Half-width of the final bracket around `ratio`: the peak is within ± this.
    pub resolution: f64,
    /// Pre-stretch at the refined peak, m.
    pub stretch: f64,
    /// Exact share at the refined peak.
    pub share_exact: f64,
    /// Linearised share of the same run.
    pub share_linearised: f64,
    /// Whether the refined peak sits at the end of the sweep's ratio range (it may lie
    /// beyond it).
    pub at_range_end: bool,
    /// Passive runs the refinement took.
    pub runs: usize,
}

/// Share of the exact energies (E_∥, E_n) of [`exact_mode_energies`] in the in-plane
/// (`true`) or normal motion at one sample.
pub(super) fn exact_share(
    params: &Web3dParams,
    lin: &Web3dLinear,
    s: &Web3dSample,
    in_plane: bool,
) -> f64 {
    let (e_in, e_n) = exact_mode_energies(params, s.position, s.velocity, s.phi, lin.equilibrium);
    let total = e_in + e_n;
    if total > 0.0 {
        if in_plane { e_in / total } else { e_n / total }
    } else {
        0.0
    }
}

/// Largest [`exact_share`] over a run's samples.
pub(super) fn largest_exact_share(
    params: &Web3dParams,
    lin: &Web3dLinear,
    run: &web3d::Web3dRun,
    in_plane: bool,
) -> f64 {
    run.trajectory
        .samples
        .iter()
        .map(|s| exact_share(params, lin, s, in_plane))
        .fold(0.0, f64::max)
}

/// Refine every peak of the exact share over the grid of `passive` (parallel over peaks).
pub(super) fn refine_peaks(passive: &[PassiveCell], sizes: &Web3dSizes) -> Vec<PassivePeak> {
    let mut jobs = Vec::new();
    for &n in &STRINGS {
        for start in [Start::InPlane, Start::Normal] {
            for amplitude in AMPLITUDES {
                let mut curve: Vec<&PassiveCell> = passive
                    .iter()
                    .filter(|c| c.strings == n && c.start == start && c.amplitude == amplitude)
                    .collect();
                curve.sort_by(|a, b| a.ratio.total_cmp(&b.ratio));
                for i in 0..curve.len() {
                    let share = curve[i].transfer_exact;
                    let left = i.checked_sub(1).map(|j| curve[j]);
                    let right = curve.get(i + 1).copied();
                    let is_max = left.is_none_or(|c| c.transfer_exact < share)
                        && right.is_none_or(|c| c.transfer_exact <= share);
                    if is_max && share > PEAK_GAIN * curve[i].start_exact {
                        jobs.push((
                            *curve[i],
                            left.copied().unwrap_or(*curve[i]),
                            right.copied().unwrap_or(*curve[i]),
                        ));
                    }
                }
            }
        }
    }
    let (lo, hi) = {
        let grid = ratio_grid(sizes.ratios);
        (grid[0], grid[grid.len() - 1])
    };
    jobs.par_iter()
        .map(|(cell, left, right)| refine(cell, left, right, sizes.passive_t_end, lo, hi))
        .collect()
}

/// A maximum of a sampled function located by refinement: where, its value, and the
/// half-gap to the nearest evaluated points either side of it (the resolution).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Refined<T> {
    /// Abscissa of the best evaluation.
    pub x: f64,
    /// Value there.
    pub value: f64,
    /// Whatever the evaluation returned there besides its value.
    pub best: T,
    /// The maximum lies within ± this of `x` (the largest gap from `x` to the evaluated
    /// point next to it on either side; on a bracket end, the gap on the inner side).
    pub resolution: f64,
    /// Evaluations made.
    pub evaluations: usize,
}

/// Refine a maximum of `f` bracketed by the grid points `(a, fa)` < `(m, fm)` < `(b, fb)`
/// (a = m or m = b at the ends of the grid): `f` on a fine grid of [`FINE`] intervals over
/// [a, b], then golden-section search between the fine grid's neighbours of its best point
/// until the bracket is narrower than 2 [`RESOLUTION`].
pub(super) fn refine_max<T: Copy>(
    f: impl Fn(f64) -> (f64, T),
    grid: [(f64, f64, T); 3],
) -> Refined<T> {
    let mut seen: Vec<(f64, f64, T)> = grid.to_vec();
    let mut evaluations = 0;
    let mut eval = |x: f64, seen: &mut Vec<(f64, f64, T)>| {
        evaluations += 1;
        let (v, t) = f(x);
        seen.push((x, v, t));
        v
    };
    let (a, b) = (grid[0].0, grid[2].0);
    let step = (b - a) / FINE as f64;
    let mut fine = vec![(a, grid[0].1)];
    for i in 1..FINE {
        let x = a + step * i as f64;
        fine.push((x, eval(x, &mut seen)));
    }
    fine.push((b, grid[2].1));
    let j = (0..fine.len())
        .max_by(|&x, &y| fine[x].1.total_cmp(&fine[y].1))
        .unwrap_or(0);
    let (mut lo, mut hi) = (
        fine[j.saturating_sub(1)].0,
        fine[(j + 1).min(fine.len() - 1)].0,
    );
    if hi > lo {
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let mut x1 = hi - g * (hi - lo);
        let mut x2 = lo + g * (hi - lo);
        let mut f1 = eval(x1, &mut seen);
        let mut f2 = eval(x2, &mut seen);
        while hi - lo > 2.0 * RESOLUTION {
            if f1 >= f2 {
                hi = x2;
                (x2, f2) = (x1, f1);
                x1 = hi - g * (hi - lo);
                f1 = eval(x1, &mut seen);
            } else {
                lo = x1;
                (x1, f1) = (x2, f2);
                x2 = lo + g * (hi - lo);
                f2 = eval(x2, &mut seen);
            }
        }
    }
    seen.sort_by(|p, q| p.0.total_cmp(&q.0));
    seen.dedup_by(|p, q| p.0 == q.0);
    let k = (0..seen.len())
        .max_by(|&x, &y| seen[x].1.total_cmp(&seen[y].1))
        .unwrap_or(0);
    let left = k.checked_sub(1).map_or(0.0, |i| seen[k].0 - seen[i].0);
    let right = seen.get(k + 1).map_or(0.0, |p| p.0 - seen[k].0);
    Refined {
        x: seen[k].0,
        value: seen[k].1,
        best: seen[k].2,
        resolution: left.max(right),
        evaluations,
    }
}

fn refine(
    cell: &PassiveCell,
    left: &PassiveCell,
    right: &PassiveCell,
    t_end: f64,
    range_lo: f64,
    range_hi: f64,
) -> PassivePeak {
    let run = |r: f64| {
        let c = passive(cell.strings, r, cell.start, cell.amplitude, t_end);
        (c.transfer_exact, c)
    };
    let found = refine_max(
        run,
        [left, cell, right].map(|c| (c.ratio, c.transfer_exact, *c)),
    );
    let best = found.best;
    let edge = 2.0 * RESOLUTION;
    PassivePeak {
        strings: cell.strings,
        start: cell.start,
        amplitude: cell.amplitude,
        grid_ratio: cell.ratio,
        grid_share: cell.transfer_exact,
        ratio: best.ratio,
        resolution: found.resolution,
        stretch: best.stretch,
        share_exact: best.transfer_exact,
        share_linearised: best.transfer,
        at_range_end: best.ratio - range_lo < edge || range_hi - best.ratio < edge,
        runs: found.evaluations,
    }
}

/// The peaks as CSV.
pub(super) fn peaks_csv(peaks: &[PassivePeak]) -> String {
    let mut out = String::from(
        "strings,start,amplitude,grid_ratio,grid_share_exact,peak_ratio,resolution,peak_stretch,peak_share_exact,peak_share_linearised,at_range_end,runs\n",
    );
    for p in peaks {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{}",
            p.strings,
            p.start.name(),
            super::float(p.amplitude),
            super::float(p.grid_ratio),
            super::float(p.grid_share),
            super::float(p.ratio),
            super::float(p.resolution),
            super::float(p.stretch),
            super::float(p.share_exact),
            super::float(p.share_linearised),
            u8::from(p.at_range_end),
            p.runs
        );
    }
    out
}

/// The refined peaks of one curve for the table: "ratio ± resolution: exact (linearised)",
/// "none" when no grid point's exact share passes [`PEAK_SHARE`].
pub(super) fn peak_list(sweep: &Web3dSweep, n: usize, start: Start, amplitude: f64) -> String {
    let list: Vec<String> = sweep
        .peaks
        .iter()
        .filter(|p| p.strings == n && p.start == start && p.amplitude == amplitude)
        .map(|p| {
            format!(
                "{:.4} ± {:.4}{}: {:.4} ({:.4})",
                p.ratio,
                p.resolution,
                if p.at_range_end { " (range end)" } else { "" },
                p.share_exact,
                p.share_linearised
            )
        })
        .collect();
    if list.is_empty() {
        format!("none (no grid run above {PEAK_GAIN}× its start)")
    } else {
        list.join("; ")
    }
}

/// What the refinement and the two energy measures say, in prose (numbers from the sweep).
pub(super) fn peaks_paragraph(sweep: &Web3dSweep) -> String {
    let mut text = String::new();
    let runs: usize = sweep.peaks.iter().map(|p| p.runs).sum();
    let _ = writeln!(
        text,
        "Two energy measures. The **exact** split (src/model/web3d_energy.rs) is \
         E_in = ½m|V_in|² + V(p, z*) − V(X*), E_n = ½m v_n² + V(p, z) − V(p, z*) with V the \
         model's whole potential: the in-plane energy with the normal coordinate at \
         equilibrium, and what the normal motion adds at the present in-plane position; they \
         sum to the conserved energy above the equilibrium, and E_n is exactly 0 without \
         normal motion. The **linearised** split uses the Hessian at X* (docs/web3d.md); its \
         sum is not conserved once the quartic terms or slack strands matter. Each grid local \
         maximum of the exact share above {PEAK_GAIN} times its run's share at t = 0 is refined ({} peaks, {runs} further \
         runs): a fine grid of {FINE} intervals across its two grid neighbours, then \
         golden-section search to ± {RESOLUTION} in ratio; the CSV is \
         [web3d/web3d-passive-peaks.csv](web3d/web3d-passive-peaks.csv).\n",
        sweep.peaks.len()
    );
    // Where the two measures differ: the extreme ratios exact/linearised of a run's largest
    // share, and the runs that show a transfer by one measure only.
    let ratio_of = |c: &&PassiveCell| c.transfer_exact / c.transfer;
    let by = |a: &&&PassiveCell, b: &&&PassiveCell| ratio_of(a).total_cmp(&ratio_of(b));
    let cells: Vec<&PassiveCell> = sweep.passive.iter().collect();
    let describe = |c: &PassiveCell| {
        format!(
            "N = {}, {} start, {} mm, ratio {:.3}, {} slack events",
            c.strings,
            c.start.name(),
            c.amplitude * 1e3,
            c.ratio,
            c.slack_events
        )
    };
    if let (Some(hi), Some(lo)) = (cells.iter().max_by(by), cells.iter().min_by(by)) {
        let taut_small = cells
            .iter()
            .filter(|c| c.amplitude == AMPLITUDES[0])
            .map(|c| (ratio_of(c) - 1.0).abs())
            .fold(0.0, f64::max);
        let linear_only: Vec<String> = cells
            .iter()
            .filter(|c| {
                c.transfer > PEAK_GAIN * SEED_FRACTION
                    && c.transfer_exact <= PEAK_GAIN * c.start_exact
            })
            .map(|c| {
                format!(
                    "N = {}, {} mm at {:.3}: linearised {:.4}, exact {:.4} from {:.4} at t = 0",
                    c.strings,
                    c.amplitude * 1e3,
                    c.ratio,
                    c.transfer,
                    c.transfer_exact,
                    c.start_exact
                )
            })
            .collect();
        let only_linear = if linear_only.is_empty() {
            "no run".to_string()
        } else {
            format!(
                "{} runs, dropped here ({})",
                linear_only.len(),
                linear_only.join("; ")
            )
        };
        let only_exact = cells
            .iter()
            .filter(|c| {
                c.transfer <= PEAK_GAIN * SEED_FRACTION
                    && c.transfer_exact > PEAK_GAIN * c.start_exact
            })
            .count();
        let _ = writeln!(
            text,
            "The two measures agree to {:.1} % at the {} mm amplitude (every strand taut, the \
             quadratic energy the whole energy to O(A³)). They part at the larger ones: the \
             exact share is up to {:.2} times the linearised one ({}) and down to {:.2} times it \
             ({}). Started in the plane with strands going slack, the linearised in-plane \
             energy ½K_in A² counts the stiffness of strands that are slack and overstates the \
             in-plane energy, so it understates the normal share; started along the normal, \
             ½K_nn w² misses the swing's hardening (the quartic term +Nkℓ₀w⁴/8L³) and \
             understates the normal energy, so the linearised in-plane seed reads {} where the \
             exact one is smaller. A transfer (a largest share over {PEAK_GAIN} times the \
             start's) shows in the linearised split only in {only_linear}: there the exact share \
             never rises far above its value at t = 0, and the linearised shares move because \
             their sum is not conserved once strands go slack; in the exact one only in \
             {only_exact} runs. The table's place of the largest share is given only \
             where the exact measure shows a transfer (elsewhere it is the place of a \
             wobble).\n",
            100.0 * taut_small,
            AMPLITUDES[0] * 1e3,
            ratio_of(hi),
            describe(hi),
            ratio_of(lo),
            describe(lo),
            SEED_FRACTION,
        );
    }
    // The peaks against their grid points.
    for p in &sweep.peaks {
        let _ = write!(
            text,
            "N = {}, {} start, {} mm: the grid's local maximum {:.4} at ratio {:.4} is refined \
             to {:.4} at {:.4} ± {:.4}{} (linearised there {:.4}). ",
            p.strings,
            p.start.name(),
            p.amplitude * 1e3,
            p.grid_share,
            p.grid_ratio,
            p.share_exact,
            p.ratio,
            p.resolution,
            if p.at_range_end {
                ", at the end of the sweep's range"
            } else {
                ""
            },
            p.share_linearised
        );
    }
    text.push_str("\n\n");
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_narrow_peak_between_grid_points_is_found_to_the_resolution() {
        // A tongue-like peak of half-width 2e-3 at 0.4196, between grid points 0.3967 and
        // 0.4333 (the report's grid spacing 0.0367): the grid sees only its tails.
        let peak = 0.4196;
        let f = |x: f64| (1.0 / (1.0 + ((x - peak) / 2e-3).powi(2)), ());
        let grid = [0.36, 0.396_666_7, 0.433_333_3];
        let found = refine_max(f, grid.map(|x| (x, f(x).0, ())));
        assert!(f(grid[1]).0 < 0.05, "the grid's value is the tail");
        assert!((found.x - peak).abs() <= found.resolution, "{found:?}");
        assert!(found.resolution <= 2.0 * RESOLUTION, "{found:?}");
        assert!(found.value > 0.99, "{found:?}");
        // At the end of the range (a = m), a maximum at the end is reported there.
        let g = |x: f64| (-x, ());
        let end = refine_max(g, [0.25, 0.25, 0.2867].map(|x| (x, g(x).0, ())));
        assert_eq!(end.x, 0.25);
        assert!(end.resolution <= 2.0 * RESOLUTION, "{end:?}");
    }
}
