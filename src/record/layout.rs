//! What the default layouts of both recordings show, made from the view alone: the series
//! of a sample ([`series`], [`series_names`], [`series_values`]), the plots beside the 3D
//! scene ([`plots`]: one per quantity, so one unit per axis, each titled with its unit and
//! its legend in the corner the data leaves most free) and the camera on the whole scene
//! ([`camera`]). The .rrd's blueprint and the Foxglove layout both follow them.

use super::run::RecordedRun;
use super::view::{Quantity, Series, View};
use crate::trajectory::{Sample, Solver, Trajectory};

/// Every plotted series of a sample: the sample's CSV columns after `t` as
/// `state/<column>` (named by [`Sample::COLUMNS`], described by [`View::columns`]), then
/// the view's own (energy, tensions).
pub fn series<S: Sample>(view: &dyn View<S>) -> Vec<Series> {
    S::COLUMNS[1..]
        .iter()
        .zip(view.columns())
        .map(|(column, described)| Series {
            name: format!("state/{column}"),
            ..described
        })
        .chain(view.own_series())
        .collect()
}

/// Names of [`series`], `/`-separated (`state/theta`, `energy`, `tension/strand_1`).
pub fn series_names<S: Sample>(view: &dyn View<S>) -> Vec<String> {
    series(view).into_iter().map(|s| s.name).collect()
}

/// Values of [`series_names`] for one sample.
pub fn series_values<S: Sample>(view: &dyn View<S>, sample: &S) -> Vec<f64> {
    let mut values = sample.row();
    values.remove(0);
    values.extend(view.series(sample));
    values
}

/// A plotted line of the default layouts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PlotLine {
    /// Series `name` (of [`series_names`]) of `solver`'s run.
    Series {
        /// Whose run.
        solver: Solver,
        /// The series' `/`-separated name (`state/theta`, `energy`).
        name: String,
        /// Its legend, in words; it names the solver only when the plot has both.
        label: String,
    },
    /// |engine − ODE| of the body position.
    PositionError,
}

/// A corner of a plot, where its legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Corner {
    /// Top left.
    LeftTop,
    /// Top right.
    RightTop,
    /// Bottom left.
    LeftBottom,
    /// Bottom right.
    RightBottom,
}

/// One plot of the default layouts (the .rrd's blueprint, the Foxglove layout).
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    /// Title: the solvers, the quantity and its unit (`engine: angle (rad)`); it differs
    /// from every entity name.
    pub title: String,
    /// What every line of it measures: one unit per plot.
    pub quantity: Quantity,
    /// Its lines.
    pub lines: Vec<PlotLine>,
    /// Where its legend goes, or `None` for no legend (one line: the title names it).
    pub legend: Option<Corner>,
}

/// What the position error plot measures.
pub const POSITION_ERROR: Quantity = Quantity {
    name: "position error",
    unit: "m",
};

/// The plots beside the 3D scene, one per [`Quantity`] of the view's series, in the order
/// the quantities first appear ([`series`]): each with the drawn solver's series of that
/// quantity and every solver's [`Series::compared`] ones (the first integrals), then the
/// engine − ODE position error when both ran. A legend goes in the corner where the
/// reference run's values leave the most room ([`legend_corner`]; the engine's lines
/// stand in for by the reference's, which they follow to the validated tolerance).
pub fn plots<S: Sample>(run: &RecordedRun<S>) -> Vec<Plot> {
    let primary = run.primary().solver;
    let solvers: Vec<Solver> = run.trajectories().iter().map(|t| t.solver).collect();
    let all = series(run.view);
    let mut quantities: Vec<Quantity> = Vec::new();
    for s in all.iter().filter(|s| s.plotted) {
        if !quantities.contains(&s.quantity) {
            quantities.push(s.quantity);
        }
    }
    let sampled = sampled_values(run.view, run.ode);
    let drafts: Vec<(Plot, Vec<(f64, f64)>)> = quantities
        .into_iter()
        .map(|quantity| {
            // (series index, solver) of every line, in the series' order.
            let members: Vec<(usize, Solver)> = all
                .iter()
                .enumerate()
                .filter(|(_, s)| s.quantity == quantity && s.plotted)
                .flat_map(|(i, s)| {
                    let whose = if s.compared {
                        solvers.clone()
                    } else {
                        vec![primary]
                    };
                    whose.into_iter().map(move |solver| (i, solver))
                })
                .collect();
            let mut whose: Vec<Solver> = Vec::new();
            for (_, solver) in &members {
                if !whose.contains(solver) {
                    whose.push(*solver);
                }
            }
            let both = whose.len() > 1;
            let lines: Vec<PlotLine> = members
                .iter()
                .map(|&(i, solver)| PlotLine::Series {
                    solver,
                    name: all[i].name.clone(),
                    label: if both {
                        format!("{} ({solver})", all[i].label)
                    } else {
                        all[i].label.clone()
                    },
                })
                .collect();
            let points: Vec<(f64, f64)> = members
                .iter()
                .flat_map(|&(i, _)| sampled.iter().map(move |(t, row)| (*t, row[i])))
                .collect();
            let listed: Vec<&str> = whose.iter().map(|s| s.name()).collect();
            (
                Plot {
                    title: title(&listed.join(", "), quantity),
                    quantity,
                    legend: None,
                    lines,
                },
                points,
            )
        })
        .collect();
    // The legend's rows take more of a plot's height the more plots share the column.
    let count = drafts.len() + usize::from(run.engine.is_some());
    let mut plots: Vec<Plot> = drafts
        .into_iter()
        .map(|(mut plot, points)| {
            let rows = plot.lines.len();
            plot.legend = (rows > 1).then(|| legend_corner(&points, rows, count));
            plot
        })
        .collect();
    if run.engine.is_some() {
        plots.push(Plot {
            title: "engine vs ODE position error (m)".into(),
            quantity: POSITION_ERROR,
            lines: vec![PlotLine::PositionError],
            legend: None,
        });
    }
    plots
}

/// `<solvers>: <quantity> (<unit>)`.
fn title(solvers: &str, quantity: Quantity) -> String {
    format!("{solvers}: {} ({})", quantity.name, quantity.unit)
}

/// Most samples of the reference run the legend placement looks at.
const LEGEND_SAMPLES: usize = 2000;

/// (time, every series' value) at up to [`LEGEND_SAMPLES`] evenly spread samples.
fn sampled_values<S: Sample>(
    view: &dyn View<S>,
    trajectory: &Trajectory<S>,
) -> Vec<(f64, Vec<f64>)> {
    let n = trajectory.samples.len();
    let step = n.div_ceil(LEGEND_SAMPLES).max(1);
    trajectory
        .samples
        .iter()
        .step_by(step)
        .map(|s| (s.time(), series_values(view, s)))
        .collect()
}

/// Width of a legend as a fraction of a plot's width (a label of ~25 characters in a plot
/// a third of a 1600-pixel screen wide).
const LEGEND_WIDTH: f64 = 0.4;
/// Height of one legend row, and of the plots' column less one plot's title bar and
/// time axis, in pixels (measured on the 1600 × 900 screenshots of docs/recordings/: rows
/// 23 pixels apart, a column of 840 pixels, 35 of each plot's that are not its area).
const LEGEND_ROW_PIXELS: f64 = 23.0;
const COLUMN_PIXELS: f64 = 840.0;
const PLOT_FRAME_PIXELS: f64 = 35.0;

/// Height of a legend of `rows` rows as a fraction of the area of one of `plots` plots
/// sharing the column.
fn legend_height(rows: usize, plots: usize) -> f64 {
    let area = (COLUMN_PIXELS / plots.max(1) as f64 - PLOT_FRAME_PIXELS).max(LEGEND_ROW_PIXELS);
    (rows as f64 * LEGEND_ROW_PIXELS / area).min(1.0)
}

/// The extent (t0, t1, v0, v1) of the finite `points`, or `None` without any.
fn extent(points: &[(f64, f64)]) -> Option<[f64; 4]> {
    let mut e = [f64::MAX, f64::MIN, f64::MAX, f64::MIN];
    for &(t, v) in points
        .iter()
        .filter(|(t, v)| t.is_finite() && v.is_finite())
    {
        e = [e[0].min(t), e[1].max(t), e[2].min(v), e[3].max(v)];
    }
    (e[0] <= e[1]).then_some(e)
}

/// How many of `points` a legend `height` high (a fraction of the plot) in `corner`
/// covers, in a plot fitted to their extent `e` as a viewer fits it.
fn covered(points: &[(f64, f64)], e: [f64; 4], corner: Corner, height: f64) -> usize {
    let unit = |x: f64, a: f64, b: f64| if b > a { (x - a) / (b - a) } else { 0.5 };
    points
        .iter()
        .filter(|&&(t, v)| {
            let (x, y) = (unit(t, e[0], e[1]), unit(v, e[2], e[3]));
            let inside_x = match corner {
                Corner::LeftTop | Corner::LeftBottom => x <= LEGEND_WIDTH,
                Corner::RightTop | Corner::RightBottom => x >= 1.0 - LEGEND_WIDTH,
            };
            let inside_y = match corner {
                Corner::LeftTop | Corner::RightTop => y >= 1.0 - height,
                Corner::LeftBottom | Corner::RightBottom => y <= height,
            };
            inside_x && inside_y
        })
        .count()
}

/// The corner of a plot of `points` (time, value), fitted to their extent as a viewer
/// fits it, where a legend of `rows` rows covers the fewest points, the plot being one of
/// `plots` in the column: the first of top right, top left, bottom right, bottom left
/// among equals. A signal that fills the plot leaves no corner free; the legend then
/// covers the least of it.
pub fn legend_corner(points: &[(f64, f64)], rows: usize, plots: usize) -> Corner {
    let Some(e) = extent(points) else {
        return Corner::RightTop;
    };
    let height = legend_height(rows, plots);
    // min_by_key keeps the first of equals.
    [
        Corner::RightTop,
        Corner::LeftTop,
        Corner::RightBottom,
        Corner::LeftBottom,
    ]
    .into_iter()
    .min_by_key(|&c| covered(points, e, c, height))
    .unwrap_or(Corner::RightTop)
}

/// Where a 3D view looks from: every point of the drawing in sight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// The eye, m (world frame).
    pub eye: [f64; 3],
    /// The point it looks at and orbits about: the centre of the scene's bounds, m.
    pub target: [f64; 3],
    /// The world's up direction (z).
    pub up: [f64; 3],
}

/// Half the field of view the scene's bounds are fitted in, degrees: under half of Rerun's
/// default vertical field of view (55°), so the scene has a margin, and the 3D view is
/// wider than tall.
const FITTED_HALF_ANGLE_DEG: f64 = 25.0;

/// The camera on the whole scene of `run`: its bounds are the fixed geometry and every
/// drawn point (body, legs, strands, pivot) of up to [`LEGEND_SAMPLES`] samples of the
/// reference run. The eye looks down on a flat scene (a web, whose thinnest extent is
/// under a fifth of its largest) along the normal of its plane, tilted 30° so the plane is
/// seen as a plane, never edge-on; at any other scene from above, three-quarters on.
pub fn camera<S: Sample>(run: &RecordedRun<S>) -> Camera {
    let view = run.view;
    let fixed = view.fixed();
    let (mut lo, mut hi) = ([f64::MAX; 3], [f64::MIN; 3]);
    let mut add = |p: [f64; 3], margin: f64| {
        if p.iter().all(|c| c.is_finite()) {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k] - margin);
                hi[k] = hi[k].max(p[k] + margin);
            }
        }
    };
    for &a in &fixed.anchors {
        add(a, 0.0);
    }
    for c in &fixed.circles {
        add(c.centre, 0.0);
        add(
            [c.centre[0] - c.radius, c.centre[1] - c.radius, c.centre[2]],
            0.0,
        );
        add(
            [c.centre[0] + c.radius, c.centre[1] + c.radius, c.centre[2]],
            0.0,
        );
    }
    let samples = &run.ode.samples;
    let step = samples.len().div_ceil(LEGEND_SAMPLES).max(1);
    for s in samples.iter().step_by(step) {
        let pose = view.pose(s);
        add(pose.body, fixed.body_radius);
        for leg in &pose.legs {
            add(leg[0], 0.0);
            add(leg[1], 0.0);
        }
        for strand in &pose.strands {
            add(strand.anchor, 0.0);
            add(strand.end, 0.0);
        }
        if let Some(p) = pose.pivot {
            add(p, 0.0);
        }
    }
    if lo[0] > hi[0] {
        (lo, hi) = ([-1.0; 3], [1.0; 3]);
    }
    let target = [0, 1, 2].map(|k| 0.5 * (lo[k] + hi[k]));
    let extent = [0, 1, 2].map(|k| hi[k] - lo[k]);
    let largest = extent.iter().cloned().fold(0.0, f64::max);
    // Half the bounds' diagonal: the least distance of the eye.
    let radius = 0.5 * extent.iter().map(|e| e * e).sum::<f64>().sqrt();
    let radius = if radius > 0.0 { radius } else { 1.0 };
    let thinnest = (0..3)
        .min_by(|&a, &b| extent[a].total_cmp(&extent[b]))
        .unwrap_or(2);
    let direction = if extent[thinnest] < 0.2 * largest {
        // Along the plane's normal, tilted 30° towards −y (or −x for a plane through the
        // y axis), on the upper side.
        let mut d = [0.0; 3];
        d[thinnest] = 30f64.to_radians().cos();
        let tilt = if thinnest == 1 { 0 } else { 1 };
        d[tilt] = -30f64.to_radians().sin();
        if thinnest != 2 {
            // A vertical plane: seen from its −normal side, a little from above.
            d[thinnest] = -d[thinnest];
            d[2] = 0.3;
            d[tilt] = 0.35;
        }
        d
    } else {
        [0.55, -0.95, 0.6]
    };
    let norm = direction.iter().map(|d| d * d).sum::<f64>().sqrt();
    let axis = direction.map(|d| d / norm);
    // The nearest eye on this line that has every corner of the bounds within the fitted
    // cone: a corner c (from the target) is at `along` = D − c·a in front of the eye and
    // `off` = |c − (c·a)a| beside the line of sight, so D ≥ c·a + off / tan(angle).
    let tan = FITTED_HALF_ANGLE_DEG.to_radians().tan();
    let mut distance = radius;
    for corner in 0..8 {
        let c = [0, 1, 2].map(|k| {
            let end = if corner >> k & 1 == 1 { hi[k] } else { lo[k] };
            end - target[k]
        });
        let dot: f64 = (0..3).map(|k| c[k] * axis[k]).sum();
        let off = ((0..3).map(|k| c[k] * c[k]).sum::<f64>() - dot * dot)
            .max(0.0)
            .sqrt();
        distance = distance.max(dot + off / tan);
    }
    Camera {
        eye: [0, 1, 2].map(|k| target[k] + distance * axis[k]),
        target,
        up: [0.0, 0.0, 1.0],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_legend_goes_where_the_data_leaves_room() {
        // A line rising from the bottom left to the top right leaves the top left and the
        // bottom right free.
        let rising: Vec<(f64, f64)> = (0..=100).map(|k| (k as f64, k as f64)).collect();
        let corner = legend_corner(&rising, 2, 5);
        assert!(
            matches!(corner, Corner::LeftTop | Corner::RightBottom),
            "{corner:?}"
        );
        // A decay from the top left: the top right is free.
        let decay: Vec<(f64, f64)> = (0..=100)
            .map(|k| (k as f64, (-(k as f64) / 10.0).exp()))
            .collect();
        assert_eq!(legend_corner(&decay, 2, 5), Corner::RightTop);
        // A growth to the top right: the top left is free.
        let growth: Vec<(f64, f64)> = (0..=100)
            .map(|k| (k as f64, ((k as f64) / 10.0).exp()))
            .collect();
        assert_eq!(legend_corner(&growth, 2, 5), Corner::LeftTop);
    }
}
