//! Webs of strands in scene files, shared by the motions that have them (vibrate, web3d):
//! the kind of web, the strand count of a regular web, anchors and per-strand stiffness.

use super::check::Checker;
use super::{ECHO_LIMIT, SceneError, cap_echo};
use serde::Deserialize;

/// The kind of web of a vibrate scene (`[vibrate] web`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WebKind {
    /// A regular N-gon of equal strands, one straight up (eq. 35): `strings`, `stretch`.
    Regular,
    /// Strands to given anchors: `anchors`, optional `strand_stiffness`.
    Points,
    /// Infinitely many strands on a hoop (eq. 23): `stretch`.
    Continuum,
}

impl WebKind {
    /// The name in scene files.
    pub fn name(self) -> &'static str {
        match self {
            WebKind::Regular => "regular",
            WebKind::Points => "points",
            WebKind::Continuum => "continuum",
        }
    }
}

/// The number of strands of a regular web (`strings`), from the flag or the file, default
/// 3 (eq. 35): a whole number in [1, 100000].
pub(super) fn strand_count(
    c: &Checker,
    key: &str,
    file_value: Option<i64>,
) -> Result<usize, SceneError> {
    match c.overrides.get_number(key).map(|s| s as i64).or(file_value) {
        None => Ok(3),
        Some(n) if (1..=100_000).contains(&n) => Ok(n as usize),
        Some(n) => Err(c.error(
            key,
            format!("{n} is not allowed; expected a whole number of strands in [1, 100000]"),
        )),
    }
}

/// The anchors Z_j of a web of strands from `points` (`[x, y]` or `[x, y, z]`, m), each
/// farther than `natural_length` from the centre so the web is pre-stretched (§2.3).
pub(super) fn anchor_list<const D: usize>(
    c: &Checker,
    key: &str,
    points: &[Vec<f64>],
    natural_length: f64,
) -> Result<Vec<[f64; D]>, SceneError> {
    let names = ["x", "y", "z"][..D].join(", ");
    if points.is_empty() {
        return Err(c.error(key, "expected at least one strand, got none".into()));
    }
    let mut anchors = Vec::with_capacity(points.len());
    for (j, p) in points.iter().enumerate() {
        let Ok(point) = <[f64; D]>::try_from(p.as_slice()) else {
            return Err(c.error(
                key,
                format!(
                    "anchor {j} = {}: expected {D} finite numbers [{names}] in m",
                    cap_echo(&format!("{p:?}"), ECHO_LIMIT)
                ),
            ));
        };
        if !point.iter().all(|v| v.is_finite()) {
            return Err(c.error(
                key,
                format!(
                    "anchor {j} = {}: expected {D} finite numbers [{names}] in m",
                    cap_echo(&format!("{p:?}"), ECHO_LIMIT)
                ),
            ));
        }
        // Every strand must be taut with the spider at the centre of the web (§2.3).
        let distance = point.iter().map(|v| v * v).sum::<f64>().sqrt();
        if distance <= natural_length {
            return Err(c.error(
                key,
                format!("anchor {j} is {distance:.4} m from the centre: every anchor must lie farther than natural_length = {natural_length} m so the web is pre-stretched"),
            ));
        }
        anchors.push(point);
    }
    Ok(anchors)
}

/// Per-strand stiffness, N/m: the list (one finite positive value per anchor), else
/// `default` for every strand.
pub(super) fn stiffness_list(
    c: &Checker,
    key: &str,
    list: Option<Vec<f64>>,
    count: usize,
    default: f64,
) -> Result<Vec<f64>, SceneError> {
    match list {
        None => Ok(vec![default; count]),
        Some(list) if list.len() == count && list.iter().all(|k| k.is_finite() && *k > 0.0) => {
            Ok(list)
        }
        Some(list) => Err(c.error(
            key,
            format!(
                "expected {count} finite numbers in (0, ∞) N/m, one per strand; got {} ({} numbers)",
                cap_echo(&format!("{list:?}"), ECHO_LIMIT),
                list.len()
            ),
        )),
    }
}
