//! `--foxglove-layout`: the layout a command writes names only what its own MCAP file has
//! — every 3D topic a scene channel with messages, every transform a frame of `/tf`, every
//! plotted message path a field of its channel's schema holding a number in its messages —
//! and plots every member of a group it plots (all six tensions of `--strings 6`), for
//! every motion and solver choice (ode, engine, both) and vibrate with 3, 6 and infinitely
//! many strings. The files read back with the mcap crate's reader. The layouts shipped in
//! docs/foxglove/ are those the default runs write (`WEBDYN_UPDATE_LAYOUTS=1` rewrites
//! them), and the shipped whirl layout, made for both solvers, is shown to name dead
//! topics in an ODE-only file: the reason each run writes its own.

use foxglove::messages::FrameTransform;
use prost::Message as _;
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::process::Command;

fn exe(command: &str) -> &'static str {
    match command {
        "shake" => env!("CARGO_BIN_EXE_shake"),
        "whirl" => env!("CARGO_BIN_EXE_whirl"),
        "vibrate" => env!("CARGO_BIN_EXE_vibrate"),
        "web3d" => env!("CARGO_BIN_EXE_web3d"),
        "network" => env!("CARGO_BIN_EXE_network"),
        other => panic!("no command {other}"),
    }
}

/// Simulated time of the runs, s: the layout depends on the solvers, the drawing's series
/// and the first pose only, not on the run's length.
const T_END: &str = "0.05";

/// Run `command` with `args` and `--foxglove-layout`; the MCAP file's bytes and the
/// layout's text.
fn run(command: &str, args: &[&str], dir: &Path) -> (Vec<u8>, String) {
    let mcap = dir.join("run.mcap");
    let layout = dir.join("run.json");
    let output = Command::new(exe(command))
        .args(args)
        .args(["--mcap", mcap.to_str().unwrap(), "--rrd", "/dev/null"])
        .args(["--foxglove-layout", layout.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{command} {args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        stdout.contains(&format!("wrote {}", layout.display())),
        "{command} {args:?} does not report the layout: {stdout}"
    );
    (
        std::fs::read(&mcap).unwrap(),
        std::fs::read_to_string(&layout).unwrap(),
    )
}

/// One channel of a file: its schema's name and data, and its messages.
struct Channel {
    schema_name: String,
    /// Whether the schema is a JSON schema (the others are protobuf).
    json: bool,
    schema: Vec<u8>,
    messages: Vec<Vec<u8>>,
}

fn channels(bytes: &[u8]) -> BTreeMap<String, Channel> {
    let summary = mcap::Summary::read(bytes).unwrap().expect("a summary");
    let mut channels: BTreeMap<String, Channel> = summary
        .channels
        .values()
        .map(|c| {
            let schema = c.schema.as_ref().expect("every channel has a schema");
            (
                c.topic.clone(),
                Channel {
                    schema_name: schema.name.clone(),
                    json: schema.encoding == "jsonschema",
                    schema: schema.data.to_vec(),
                    messages: Vec::new(),
                },
            )
        })
        .collect();
    for message in mcap::MessageStream::new(bytes).unwrap() {
        let message = message.unwrap();
        let channel = channels.get_mut(&message.channel.topic).unwrap();
        channel.messages.push(message.data.into_owned());
    }
    channels
}

/// The JSON schema's node at `fields` (`state.theta`), following `properties`.
fn schema_at<'a>(schema: &'a Value, fields: &str) -> Option<&'a Value> {
    fields
        .split('.')
        .try_fold(schema, |s, f| s.get("properties")?.get(f))
}

/// Every topic, frame and message path `layout` names that `bytes` (its MCAP file) does
/// not have, as `"<panel>: <reference>"`.
fn dead_references(layout: &Value, bytes: &[u8]) -> Vec<String> {
    let channels = channels(bytes);
    let mut dead = Vec::new();
    let panels = layout["configById"].as_object().unwrap();
    let three_d = &panels["3D!scene"];
    for topic in three_d["topics"].as_object().unwrap().keys() {
        match channels.get(topic) {
            Some(c) if c.schema_name == "foxglove.SceneUpdate" && !c.messages.is_empty() => {}
            _ => dead.push(format!("3D!scene: topic {topic}")),
        }
    }
    let mut frames = BTreeSet::new();
    if let Some(tf) = channels.get("/tf") {
        for data in &tf.messages {
            let transform = FrameTransform::decode(data.as_slice()).unwrap();
            frames.insert(transform.parent_frame_id);
            frames.insert(transform.child_frame_id);
        }
    }
    let follow = three_d["followTf"].as_str().unwrap();
    if !frames.contains(follow) {
        dead.push(format!("3D!scene: followTf {follow}"));
    }
    for key in three_d["transforms"].as_object().unwrap().keys() {
        let frame = key.strip_prefix("frame:").unwrap();
        if !frames.contains(frame) {
            dead.push(format!("3D!scene: transform {key}"));
        }
    }
    for (id, panel) in panels.iter().filter(|(id, _)| id.starts_with("Plot!")) {
        for path in panel["paths"].as_array().unwrap() {
            let value = path["value"].as_str().unwrap();
            let (topic, fields) = value.split_once('.').unwrap();
            let Some(channel) = channels.get(topic) else {
                dead.push(format!("{id}: {value} (no topic)"));
                continue;
            };
            if !channel.json {
                dead.push(format!("{id}: {value} (not a JSON channel)"));
                continue;
            }
            let schema: Value = serde_json::from_slice(&channel.schema).unwrap();
            let in_schema = schema_at(&schema, fields).is_some_and(|s| s["type"] == "number");
            let in_messages = channel.messages.iter().any(|data| {
                let message: Value = serde_json::from_slice(data).unwrap();
                fields
                    .split('.')
                    .try_fold(&message, |v, f| v.get(f))
                    .is_some_and(Value::is_number)
            });
            if !(in_schema && in_messages) {
                dead.push(format!("{id}: {value}"));
            }
        }
    }
    dead
}

/// Whether `path` parses as Foxglove's message path grammar gives it for our paths
/// (Foxglove Studio's `grammar.ne`, as in Lichtblick's `packages/message-path`): a topic of
/// `/`-separated ids, then `.name` fields, an id being `[a-zA-Z0-9_-]+`.
fn is_message_path(path: &str) -> bool {
    let id = |s: &str| {
        !s.is_empty()
            && s.bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-')
    };
    let Some((topic, fields)) = path.split_once('.') else {
        return false;
    };
    topic.starts_with('/') && topic[1..].split('/').all(id) && fields.split('.').all(id)
}

/// What in `layout` is not of Foxglove Studio's layout format (`LayoutData` of its
/// `CurrentLayoutContext`, the panels' config types `PlotConfig` and the 3D panel's
/// `RendererConfig`, as in Lichtblick, Foxglove Studio's open fork): the top-level keys;
/// a layout tree of `{first, second, direction: row|column, splitPercentage}` whose leaves
/// are exactly the panels of `configById`, each id `<panel type>!<id>`; the 3D panel's
/// camera state, follow mode and frame keys `frame:<id>`; each plot's required fields with
/// their allowed values and paths in the message path grammar.
fn format_errors(layout: &Value) -> Vec<String> {
    let mut errors = Vec::new();
    let mut error = |e: String| errors.push(e);
    for key in [
        "configById",
        "globalVariables",
        "userNodes",
        "playbackConfig",
        "layout",
    ] {
        if layout.get(key).is_none() {
            error(format!("no {key}"));
        }
    }
    let panels = layout["configById"]
        .as_object()
        .cloned()
        .unwrap_or_default();
    fn leaves(node: &Value, out: &mut Vec<String>, errors: &mut Vec<String>) {
        match node {
            Value::String(id) => out.push(id.clone()),
            Value::Object(split) => {
                if !matches!(split["direction"].as_str(), Some("row" | "column")) {
                    errors.push(format!("split direction {}", split["direction"]));
                }
                if !split["splitPercentage"]
                    .as_f64()
                    .is_some_and(|p| p > 0.0 && p < 100.0)
                {
                    errors.push(format!("splitPercentage {}", split["splitPercentage"]));
                }
                for part in ["first", "second"] {
                    leaves(&split[part], out, errors);
                }
            }
            other => errors.push(format!("layout node {other}")),
        }
    }
    let mut tree = Vec::new();
    leaves(&layout["layout"], &mut tree, &mut errors);
    let mut error = |e: String| errors.push(e);
    let mut ids: Vec<String> = panels.keys().cloned().collect();
    tree.sort();
    ids.sort();
    if tree != ids {
        error(format!("layout tree {tree:?} is not configById's {ids:?}"));
    }
    for (id, config) in &panels {
        let kind = id.split_once('!').map(|(kind, _)| kind);
        match kind {
            Some("3D") => {
                let camera = &config["cameraState"];
                for key in ["distance", "phi", "thetaOffset", "fovy", "near", "far"] {
                    if !camera[key].is_number() {
                        error(format!("{id}: cameraState.{key}"));
                    }
                }
                for (key, n) in [("target", 3), ("targetOffset", 3), ("targetOrientation", 4)] {
                    let ok = camera[key]
                        .as_array()
                        .is_some_and(|a| a.len() == n && a.iter().all(Value::is_number));
                    if !ok {
                        error(format!("{id}: cameraState.{key}"));
                    }
                }
                if !camera["perspective"].is_boolean() {
                    error(format!("{id}: cameraState.perspective"));
                }
                let follow = config["followMode"].as_str();
                if !matches!(
                    follow,
                    Some("follow-pose" | "follow-position" | "follow-none")
                ) {
                    error(format!("{id}: followMode {follow:?}"));
                }
                for key in config["transforms"]
                    .as_object()
                    .into_iter()
                    .flat_map(|t| t.keys())
                {
                    if !key.starts_with("frame:") {
                        error(format!("{id}: transforms key {key}"));
                    }
                }
                for section in ["scene", "topics", "layers"] {
                    if !config[section].is_object() {
                        error(format!("{id}: {section}"));
                    }
                }
            }
            Some("Plot") => {
                for key in [
                    "showLegend",
                    "showPlotValuesInLegend",
                    "showXAxisLabels",
                    "showYAxisLabels",
                    "isSynced",
                ] {
                    if !config[key].is_boolean() {
                        error(format!("{id}: {key}"));
                    }
                }
                if !matches!(
                    config["legendDisplay"].as_str(),
                    Some("floating" | "top" | "left" | "none")
                ) {
                    error(format!("{id}: legendDisplay"));
                }
                if !matches!(
                    config["xAxisVal"].as_str(),
                    Some("timestamp" | "index" | "custom" | "currentCustom")
                ) {
                    error(format!("{id}: xAxisVal"));
                }
                if !config["sidebarDimension"].is_number() {
                    error(format!("{id}: sidebarDimension"));
                }
                let paths = config["paths"].as_array().cloned().unwrap_or_default();
                if paths.is_empty() {
                    error(format!("{id}: no paths"));
                }
                for path in paths {
                    let value = path["value"].as_str().unwrap_or("");
                    if !is_message_path(value) {
                        error(format!("{id}: {value:?} is no message path"));
                    }
                    if !path["enabled"].is_boolean() {
                        error(format!("{id}: {value}: enabled"));
                    }
                    if !matches!(
                        path["timestampMethod"].as_str(),
                        Some("receiveTime" | "headerStamp")
                    ) {
                        error(format!("{id}: {value}: timestampMethod"));
                    }
                }
            }
            _ => error(format!("{id}: not a 3D or Plot panel id")),
        }
    }
    errors
}

/// The plotted paths of `layout`.
fn plotted(layout: &Value) -> BTreeSet<String> {
    let panels = layout["configById"].as_object().unwrap();
    panels
        .iter()
        .filter(|(id, _)| id.starts_with("Plot!"))
        .flat_map(|(_, panel)| panel["paths"].as_array().unwrap().iter())
        .map(|p| p["value"].as_str().unwrap().to_string())
        .collect()
}

/// Check the layout of one run against its file: no dead reference; every topic of the
/// file shown (scene topics in the 3D panel, the others plotted); and of each group of
/// the state (`tension`, `state`, …) that a plot draws, every member.
fn check(case: &str, bytes: &[u8], text: &str) -> Value {
    let layout: Value = serde_json::from_str(text).unwrap();
    let errors = format_errors(&layout);
    assert!(
        errors.is_empty(),
        "{case}: not Foxglove's format: {errors:#?}"
    );
    let dead = dead_references(&layout, bytes);
    assert!(dead.is_empty(), "{case}: dead references {dead:#?}");
    let channels = channels(bytes);
    let paths = plotted(&layout);
    let three_d = &layout["configById"]["3D!scene"]["topics"];
    for (topic, channel) in &channels {
        let shown = match channel.schema_name.as_str() {
            "foxglove.SceneUpdate" => three_d.get(topic).is_some(),
            "foxglove.FrameTransform" => true,
            _ => paths.iter().any(|p| p.starts_with(&format!("{topic}."))),
        };
        assert!(shown, "{case}: the layout leaves out {topic}");
    }
    for (topic, channel) in channels.iter().filter(|(_, c)| c.json) {
        let schema: Value = serde_json::from_slice(&channel.schema).unwrap();
        let Some(properties) = schema["properties"].as_object() else {
            continue;
        };
        for (group, node) in properties {
            // `state` is the sample's columns, of which the drawing plots what moves freely
            // (the whirl's pivot x, y follow the drive: drawn in the 3D scene, not
            // plotted); every other group is a set of instances (the strands' tensions)
            // that a plot must show whole.
            if group == "state" {
                continue;
            }
            let Some(members) = node["properties"].as_object() else {
                continue;
            };
            let path = |m: &str| format!("{topic}.{group}.{m}");
            let drawn: Vec<&String> = members
                .keys()
                .filter(|m| paths.contains(&path(m)))
                .collect();
            if !drawn.is_empty() {
                let missing: Vec<&String> = members
                    .keys()
                    .filter(|m| !paths.contains(&path(m)))
                    .collect();
                assert!(
                    missing.is_empty(),
                    "{case}: {topic}.{group} plotted without {missing:?}"
                );
            }
        }
    }
    layout
}

/// The tension lines of a layout's plots.
fn tension_lines(layout: &Value) -> usize {
    plotted(layout)
        .iter()
        .filter(|p| p.contains(".tension."))
        .count()
}

#[test]
fn every_runs_layout_names_only_and_all_of_what_its_file_has() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &[&str]); 7] = [
        ("shake", &[]),
        ("whirl", &[]),
        ("vibrate", &[]),
        ("vibrate", &["--strings", "6"]),
        ("vibrate", &["--strings", "inf"]),
        ("web3d", &[]),
        ("network", &[]),
    ];
    for (command, extra) in cases {
        for solver in ["ode", "engine", "both"] {
            // The continuum web has no engine form: `--solver engine` is refused, and
            // `both` runs the ODE alone.
            if extra == ["--strings", "inf"] && solver == "engine" {
                continue;
            }
            let mut args = vec!["--solver", solver, "--t-end", T_END];
            args.extend(extra);
            let case = format!("{command} {}", args.join(" "));
            let (bytes, text) = run(command, &args, dir.path());
            let layout = check(&case, &bytes, &text);
            if command == "vibrate" {
                let strands = match extra {
                    ["--strings", "6"] => 6,
                    // The continuum's hoop plots one tension series, the largest
                    // (per radian, the strand opposite the body), not one per strand.
                    ["--strings", "inf"] => 1,
                    _ => 3,
                };
                assert_eq!(tension_lines(&layout), strands, "{case}");
            }
        }
    }
}

/// The layout made for both solvers, used on a run of one (what shipping one layout per
/// motion gave): the checker finds its dead topics and paths.
#[test]
fn a_layout_for_both_solvers_has_dead_references_in_an_ode_only_file() {
    let dir = tempfile::tempdir().unwrap();
    let (_, both) = run("whirl", &["--solver", "both", "--t-end", T_END], dir.path());
    let (ode_file, ode) = run("whirl", &["--solver", "ode", "--t-end", T_END], dir.path());
    let both: Value = serde_json::from_str(&both).unwrap();
    let dead = dead_references(&both, &ode_file);
    // Exactly what the ODE-only file lacks: the engine's scene, frame and series and the
    // engine − ODE error; nothing of the ODE's.
    assert!(
        dead.iter()
            .all(|d| d.contains("engine") || d.contains("/error")),
        "{dead:#?}"
    );
    for reference in [
        "3D!scene: topic /scene/engine",
        "3D!scene: transform frame:engine_body",
    ] {
        assert!(
            dead.iter().any(|d| d == reference),
            "{reference}: {dead:#?}"
        );
    }
    for path in plotted(&both)
        .iter()
        .filter(|p| p.starts_with("/engine/") || p.starts_with("/error"))
    {
        assert!(
            dead.iter().any(|d| d.contains(&format!(": {path}"))),
            "{path}: {dead:#?}"
        );
    }
    let ode: Value = serde_json::from_str(&ode).unwrap();
    assert_eq!(dead_references(&ode, &ode_file), Vec::<String>::new());
}

/// The layouts in docs/foxglove/ are what `<command> --foxglove-layout` writes for the
/// default run of each command (both solvers, the default scene), byte for byte.
#[test]
fn docs_foxglove_layouts_are_those_of_the_default_runs() {
    let docs = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/foxglove");
    let dir = tempfile::tempdir().unwrap();
    for command in ["shake", "whirl", "vibrate", "web3d", "network"] {
        let (bytes, text) = run(command, &["--t-end", T_END], dir.path());
        check(command, &bytes, &text);
        let file = docs.join(format!("{command}.json"));
        if std::env::var("WEBDYN_UPDATE_LAYOUTS").as_deref() == Ok("1") {
            std::fs::write(&file, &text).unwrap();
        }
        let shipped = std::fs::read_to_string(&file).unwrap_or_else(|e| {
            panic!(
                "{}: {e} (WEBDYN_UPDATE_LAYOUTS=1 writes it)",
                file.display()
            )
        });
        assert!(
            shipped == text,
            "{} is stale: WEBDYN_UPDATE_LAYOUTS=1 cargo test --release --test foxglove_layout",
            file.display()
        );
    }
}

/// A layout in a folder that does not exist is refused before the run (exit 2, the flag
/// and the folder named, nothing written), as every other output is; so is a layout with
/// `--no-record` (no MCAP file for it to fit).
#[test]
fn a_layout_in_a_missing_folder_or_without_a_recording_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let mcap = dir.path().join("run.mcap");
    let missing = dir.path().join("typo/layout.json");
    let output = Command::new(exe("whirl"))
        .args(["--t-end", T_END, "--rrd", "/dev/null"])
        .args(["--mcap", mcap.to_str().unwrap()])
        .args(["--foxglove-layout", missing.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--foxglove-layout") && stderr.contains("does not exist"),
        "{stderr}"
    );
    assert!(!mcap.exists() && !dir.path().join("typo").exists());

    let layout = dir.path().join("layout.json");
    let output = Command::new(exe("whirl"))
        .args(["--t-end", T_END, "--no-record"])
        .args(["--foxglove-layout", layout.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--foxglove-layout"), "{stderr}");
    assert!(!layout.exists());
}

/// The format check refuses what Foxglove would not read: a panel missing from the layout
/// tree, a path outside the message path grammar (`tension/0`), an unknown legend place.
#[test]
fn the_format_check_refuses_what_foxglove_does_not_read() {
    let dir = tempfile::tempdir().unwrap();
    let (_, text) = run("vibrate", &["--t-end", T_END], dir.path());
    let good: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(format_errors(&good), Vec::<String>::new());
    let mut lost = good.clone();
    lost["layout"] = Value::String("3D!scene".into());
    let mut slash = good.clone();
    slash["configById"]["Plot!0"]["paths"][0]["value"] = "/ode/state.tension/0".into();
    let mut legend = good.clone();
    legend["configById"]["Plot!0"]["legendDisplay"] = "bottom".into();
    for (what, bad) in [("tree", lost), ("path", slash), ("legend", legend)] {
        assert!(!format_errors(&bad).is_empty(), "{what} not refused");
    }
}
