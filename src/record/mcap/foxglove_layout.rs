//! The Foxglove layout file of a recording (*Import layout*): the 3D panel framed on the
//! scene and the plots the Rerun layout has, made for one run from the solvers it ran and
//! the series its drawing has, so that every topic and message path it names is one of
//! that run's MCAP file (`--foxglove-layout`; docs/foxglove/ holds those of the default
//! runs, made by the same function).

use super::WORLD_FRAME;
use crate::record::atomic::write_atomic;
use crate::record::error::RecordError;
use crate::record::layout::{PlotLine, plots};
use crate::record::run::RecordedRun;
use crate::trajectory::Sample;
use serde_json::{Map, Value, json};
use std::path::Path;

/// The text of the layout file of `run`: [`foxglove_layout`] as indented JSON ending in a
/// newline — what `--foxglove-layout` writes and docs/foxglove/ ships.
pub fn foxglove_layout_text<S: Sample>(run: &RecordedRun<S>) -> String {
    serde_json::to_string_pretty(&foxglove_layout(run)).expect("a layout serialises") + "\n"
}

/// Write the layout file of `run` ([`foxglove_layout_text`]) to `path` atomically (a
/// reader never sees half a layout).
pub fn write_foxglove_layout<S: Sample>(
    path: &Path,
    run: &RecordedRun<S>,
) -> Result<(), RecordError> {
    write_atomic(path, foxglove_layout_text(run).as_bytes()).map_err(|source| RecordError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// A Foxglove layout for the recordings of `run` (Foxglove's *Import layout* file): a 3D
/// panel in the display frame `world` showing every scene topic, its camera aimed at the
/// fixed geometry and the first pose and backed off to frame them (Foxglove's default
/// camera sits 20 m away, far from a scene of centimetres), its grid and axes scaled to
/// the scene; beside it a column of plots made from the run's series as the Rerun layout
/// makes them — the drawn solver's state, the ungrouped series (energy, Jacobi integral)
/// of every solver, each further group (strand tensions) — and the engine − ODE error.
pub fn foxglove_layout<S: Sample>(run: &RecordedRun<S>) -> Value {
    let view = run.view;
    let fixed = view.fixed();
    let mut points: Vec<[f64; 3]> = fixed.anchors.clone();
    for c in &fixed.circles {
        for (dx, dy) in [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)] {
            points.push([
                c.centre[0] + dx * c.radius,
                c.centre[1] + dy * c.radius,
                c.centre[2],
            ]);
        }
    }
    if let Some(first) = run.primary().samples.first() {
        let pose = view.pose(first);
        points.push(pose.body);
        points.extend(pose.legs.iter().flatten());
        points.extend(pose.strands.iter().flat_map(|s| [s.anchor, s.end]));
        points.extend(pose.pivot);
    }
    let (mut low, mut high) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in points.iter().filter(|p| p.iter().all(|v| v.is_finite())) {
        for ((l, h), v) in low.iter_mut().zip(high.iter_mut()).zip(p) {
            *l = l.min(*v);
            *h = h.max(*v);
        }
    }
    let (centre, radius) = if low[0].is_finite() {
        let centre: Vec<f64> = (0..3).map(|i| 0.5 * (low[i] + high[i])).collect();
        let half: Vec<f64> = (0..3).map(|i| 0.5 * (high[i] - low[i])).collect();
        let r = (half[0] * half[0] + half[1] * half[1] + half[2] * half[2]).sqrt();
        (centre, r.max(4.0 * fixed.body_radius))
    } else {
        (vec![0.0; 3], 4.0 * fixed.body_radius)
    };
    // A sphere of radius r fills a 45° field of view from r / sin 22.5° ≈ 2.6 r.
    let distance = round2(3.0 * radius);
    let centre: Vec<f64> = centre
        .iter()
        .map(|&c| round_to(c, distance / 100.0))
        .collect();
    let grid = round2(4.0 * radius);

    let mut topics = Map::new();
    topics.insert("/scene/fixed".into(), json!({ "visible": true }));
    let mut transforms = Map::new();
    transforms.insert("frame:world".into(), json!({ "visible": true }));
    for t in run.trajectories() {
        let solver = t.solver.name();
        topics.insert(format!("/scene/{solver}"), json!({ "visible": true }));
        // The body frames' axes would hide the body: off.
        transforms.insert(format!("frame:{solver}_body"), json!({ "visible": false }));
    }
    let three_d = json!({
        "cameraState": {
            "distance": distance,
            "perspective": true,
            "phi": 60.0,
            "thetaOffset": 45.0,
            "target": centre,
            "targetOffset": [0.0, 0.0, 0.0],
            "targetOrientation": [0.0, 0.0, 0.0, 1.0],
            "fovy": 45.0,
            "near": round2(distance / 1000.0),
            "far": round2(distance * 1000.0),
        },
        "followMode": "follow-none",
        "followTf": WORLD_FRAME,
        "scene": {
            "transforms": { "showLabel": false, "axisScale": round2(radius) },
        },
        "transforms": transforms,
        "topics": topics,
        "layers": {
            "grid": {
                "layerId": "foxglove.Grid",
                "instanceId": "grid",
                "label": "Grid",
                "visible": true,
                "frameLocked": true,
                "size": grid,
                "divisions": 10,
                "lineWidth": 1,
                "color": "#248eff",
                "position": [0.0, 0.0, 0.0],
                "rotation": [0.0, 0.0, 0.0],
                "order": 1,
            },
        },
        "foxglovePanelTitle": "3D scene",
    });

    let mut config = Map::new();
    config.insert("3D!scene".into(), three_d);
    let mut panels = vec!["3D!scene".to_string()];
    for (k, plot) in plots(run).into_iter().enumerate() {
        let id = format!("Plot!{k}");
        let paths: Vec<Value> = plot
            .lines
            .iter()
            .map(|line| {
                let (value, label) = match line {
                    PlotLine::Series {
                        solver,
                        name,
                        label,
                    } => (
                        format!("/{solver}/state.{}", name.replace('/', ".")),
                        label.clone(),
                    ),
                    PlotLine::PositionError => (
                        "/error.position_error".to_string(),
                        "|engine − ODE|".to_string(),
                    ),
                };
                json!({
                    "value": value,
                    "enabled": true,
                    "timestampMethod": "receiveTime",
                    "label": label,
                })
            })
            .collect();
        config.insert(
            id.clone(),
            json!({
                "paths": paths,
                "showLegend": true,
                "legendDisplay": "floating",
                "showPlotValuesInLegend": false,
                "showXAxisLabels": true,
                "showYAxisLabels": true,
                "isSynced": true,
                "xAxisVal": "timestamp",
                "sidebarDimension": 240,
                "foxglovePanelTitle": plot.title,
            }),
        );
        panels.push(id);
    }
    // The plots in one column, equal heights: nested splits, each first part 1/n.
    let mut plot_ids = panels.split_off(1);
    let tree = match plot_ids.pop() {
        None => json!("3D!scene"),
        Some(last) => {
            let mut column = Value::String(last);
            for (n, id) in plot_ids.into_iter().rev().enumerate() {
                column = json!({
                    "first": id,
                    "second": column,
                    "direction": "column",
                    "splitPercentage": round2(100.0 / (n as f64 + 2.0)),
                });
            }
            json!({ "first": "3D!scene", "second": column, "direction": "row", "splitPercentage": 62 })
        }
    };
    json!({
        "configById": config,
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": { "speed": 1.0 },
        "layout": tree,
    })
}

/// `v` to two significant digits (camera and grid sizes need no more, and a layout file
/// should not change with the last digits of a run).
fn round2(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let scale = 10f64.powi(1 - v.abs().log10().floor() as i32);
    (v * scale).round() / scale
}

/// `v` to a multiple of `step`'s leading power of ten.
fn round_to(v: f64, step: f64) -> f64 {
    if step <= 0.0 || !step.is_finite() {
        return v;
    }
    let unit = 10f64.powi(step.log10().floor() as i32);
    let r = (v / unit).round() * unit;
    // Clear the binary noise of the product (0.30000000000000004).
    format!("{r:.12}").parse::<f64>().unwrap_or(r) + 0.0
}
