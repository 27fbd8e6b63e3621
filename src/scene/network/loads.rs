//! The `[[network.force]]` tables: force histories at nodes (a prey struggling; the model's
//! [`ForceHistory`], piecewise linear in time, zero outside its times), given inline or as a
//! CSV file `t,fx,fy,fz` (s, N; a header row; extra columns allowed).
//!
//! ```toml
//! [[network.force]]
//! node = 12
//! t = [0.0, 0.005, 0.01]
//! f = [[0.0, 0.0, 0.0], [0.0, 0.0, 2e-4], [0.0, 0.0, 0.0]]
//!
//! [[network.force]]
//! node = 20
//! file = "prey.csv"    # relative to the scene file's folder
//! ```

use super::super::SceneError;
use super::super::check::Checker;
use crate::model::network::{ForceHistory, Web};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Largest force-history file read, bytes (a million rows).
const MAX_FORCE_FILE_BYTES: u64 = 64 << 20;

/// One history as written.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(in crate::scene) struct RawForce {
    node: Option<i64>,
    t: Option<Vec<f64>>,
    f: Option<Vec<Vec<f64>>>,
    file: Option<String>,
}

/// Read every history, refusing unknown or fixed nodes, missing or doubled data and bad
/// points; `file` is the scene file (a history file is relative to its folder).
pub(in crate::scene) fn read_forces(
    c: &Checker,
    raw: &[RawForce],
    web: &Web,
    file: Option<&Path>,
) -> Result<Vec<ForceHistory>, SceneError> {
    let mut out = Vec::new();
    for (i, r) in raw.iter().enumerate() {
        let key = format!("network.force[{i}]");
        let node = match r.node {
            Some(n) if n >= 0 && (n as usize) < web.nodes.len() && !web.nodes[n as usize].fixed => {
                n as usize
            }
            _ => {
                return Err(c.error(
                    &format!("{key}.node"),
                    format!(
                        "{} is not allowed; expected a free node's index 0..{} of the web",
                        r.node.map_or("nothing".to_string(), |n| n.to_string()),
                        web.nodes.len()
                    ),
                ));
            }
        };
        let (times, forces) = match (&r.t, &r.f, &r.file) {
            (Some(t), Some(f), None) => {
                let mut forces = Vec::with_capacity(f.len());
                for (k, v) in f.iter().enumerate() {
                    let [x, y, z] = v[..] else {
                        return Err(c.error(
                            &format!("{key}.f"),
                            format!(
                                "point {k} has {} numbers; expected 3 (fx, fy, fz in N)",
                                v.len()
                            ),
                        ));
                    };
                    forces.push([x, y, z]);
                }
                (t.clone(), forces)
            }
            (None, None, Some(path)) => {
                let path = file
                    .and_then(Path::parent)
                    .map_or_else(|| PathBuf::from(path), |d| d.join(path));
                read_history(&path).map_err(|why| {
                    c.error(&format!("{key}.file"), format!("{}: {why}", path.display()))
                })?
            }
            _ => {
                return Err(c.error(
                    &key,
                    "give either t (s) and f ([fx, fy, fz] in N per time), or file (CSV t,fx,fy,fz)"
                        .into(),
                ));
            }
        };
        let history = ForceHistory {
            node,
            times,
            forces,
        };
        history.check().map_err(|why| {
            c.error(
                &key,
                format!("{why}; expected finite times from 0, strictly increasing, one force each"),
            )
        })?;
        out.push(history);
    }
    Ok(out)
}

/// A history file's times and forces, or why it cannot be read (with the line).
fn read_history(path: &Path) -> Result<(Vec<f64>, Vec<[f64; 3]>), String> {
    let size = std::fs::metadata(path).map_err(|e| e.to_string())?.len();
    if size > MAX_FORCE_FILE_BYTES {
        return Err(format!(
            "larger than the {MAX_FORCE_FILE_BYTES}-byte (64 MiB) limit"
        ));
    }
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| e.to_string())?;
    let header = reader.headers().map_err(|e| e.to_string())?.clone();
    let column = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| format!("no column \"{name}\" (expected t,fx,fy,fz)"))
    };
    let columns = [column("t")?, column("fx")?, column("fy")?, column("fz")?];
    let (mut times, mut forces) = (Vec::new(), Vec::new());
    for (row, record) in reader.records().enumerate() {
        let line = row + 2;
        let record = record.map_err(|e| format!("line {line}: {e}"))?;
        let mut v = [0.0; 4];
        for (value, (&col, name)) in v
            .iter_mut()
            .zip(columns.iter().zip(["t", "fx", "fy", "fz"]))
        {
            let text = record.get(col).unwrap_or("");
            *value = text
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    format!("line {line}: {name} = \"{text}\" is not a finite number")
                })?;
        }
        times.push(v[0]);
        forces.push([v[1], v[2], v[3]]);
    }
    if times.is_empty() {
        return Err("no rows after the header".into());
    }
    Ok((times, forces))
}
