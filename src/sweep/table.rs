//! A sweep's CSV: comment lines (`#`) that document the spec and each column's unit, the
//! header row, then one row per grid point in grid order — `point`, the axis values, the
//! `status` (`ok` or `failed`), the measures, and the `reason` of a failed point.
//!
//! Every row is one line (reasons and text cells have no line breaks), so a file can be
//! resumed and shards merged line by line; the bytes of a row depend only on the point,
//! so a merged run is byte for byte the single-machine one. Quoting follows RFC 4180. The
//! `csv` crate would do the quoting, but adding it rebuilds rerun's dependency tree (it
//! changes serde's feature set), for two short functions.

use crate::motion::measure::{Measure, MeasureInfo, number_cell};
use std::io;
use std::path::Path;

/// The comment lines and header row of a sweep's CSV.
pub fn header(spec: &super::Spec, measures: &[&MeasureInfo]) -> String {
    let mut out = String::new();
    let name = spec
        .path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    out.push_str(&format!(
        "# webdyn sweep {name}: motion {}, solver {}\n",
        spec.motion.name(),
        clap::ValueEnum::to_possible_value(&spec.solver)
            .map(|v| v.get_name().to_string())
            .unwrap_or_default()
    ));
    out.push_str(&format!("# points = {}\n", spec.points));
    out.push_str(&format!("# spec digest = {}\n", spec.digest()));
    out.push_str(
        "# point: index in the grid (the last axis varies fastest); axis columns: scene keys, in \
         the scene's units (README, scene format); status: ok or failed (then reason says why)\n",
    );
    for m in measures {
        out.push_str(&format!(
            "# {} [{}]: {}\n",
            m.name,
            m.unit,
            one_line(m.about)
        ));
    }
    let mut columns = vec!["point".to_string()];
    columns.extend(spec.axes.iter().map(|a| a.key.clone()));
    columns.push("status".into());
    columns.extend(measures.iter().map(|m| m.name.to_string()));
    columns.push("reason".into());
    out.push_str(
        &columns
            .iter()
            .map(|c| field(c))
            .collect::<Vec<_>>()
            .join(","),
    );
    out.push('\n');
    out
}

/// A point's row (with its line break).
pub fn row(
    point: usize,
    values: &[&toml::Value],
    result: &Result<Vec<Measure>, String>,
    measures: usize,
) -> String {
    let mut cells = vec![point.to_string()];
    cells.extend(values.iter().map(|v| value_cell(v)));
    match result {
        Ok(measured) => {
            cells.push("ok".into());
            cells.extend(measured.iter().map(Measure::cell));
            cells.push(String::new());
        }
        Err(reason) => {
            cells.push("failed".into());
            cells.extend(std::iter::repeat_n(String::new(), measures));
            cells.push(reason.clone());
        }
    }
    let mut line = cells.iter().map(|c| field(c)).collect::<Vec<_>>().join(",");
    line.push('\n');
    line
}

/// An axis value as a cell: numbers as the measures' ([`number_cell`]), strings bare,
/// arrays as `[a b c]`.
fn value_cell(value: &toml::Value) -> String {
    match value {
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => number_cell(*f),
        toml::Value::String(s) => s.clone(),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::Array(a) => format!(
            "[{}]",
            a.iter().map(value_cell).collect::<Vec<_>>().join(" ")
        ),
        other => other.to_string(),
    }
}

fn one_line(text: &str) -> String {
    text.replace(['\n', '\r'], " ")
}

/// A CSV field: quoted (RFC 4180) when it holds a comma or a quote; line breaks become
/// spaces so every row stays one line.
fn field(text: &str) -> String {
    let text = one_line(text);
    if text.contains([',', '"']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text
    }
}

/// A sweep CSV read back: its header (comments and column row) and its rows as lines.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepFile {
    /// The comment lines and the header row, each with its line break.
    pub header: String,
    /// Grid size from the `# points = N` line.
    pub points: usize,
    /// (point, line with its line break), in file order.
    pub rows: Vec<(usize, String)>,
    /// Bytes of complete lines; a file cut in the middle of a row (a kill while writing)
    /// is longer, and the rest is dropped on resume.
    pub complete_bytes: usize,
}

/// The first line of every sweep CSV (then the spec's file name).
const MARK: &str = "# webdyn sweep ";

/// Whether `text` is a sweep CSV that never got its header: 0 bytes, or a start of the
/// header cut before its column row ended (a full disk, a kill between create and
/// header). Such a file holds nothing and is treated as empty.
pub fn is_unstarted(text: &str) -> bool {
    let ours = text.starts_with(MARK) || MARK.starts_with(text);
    ours && !text
        .split_inclusive('\n')
        .any(|l| l.ends_with('\n') && !l.starts_with('#'))
}

/// Check a kept row (`line`, of grid point `point`) against the sweep it is said to be
/// from, whose `header` it follows: as many cells as columns, the axis values of
/// `point` exactly as the sweep writes them, and a status that is `ok` (no reason) or
/// `failed` (no measures, a reason). An edited or foreign row is refused.
///
/// Without the spec (`sweep merge` given no `--spec`) only the cells and the status are
/// checked.
pub fn check_row(
    spec: Option<&super::Spec>,
    header: &str,
    point: usize,
    line: &str,
) -> Result<(), String> {
    let show = || crate::scene::cap_echo(line.trim_end(), 80);
    let columns = header
        .lines()
        .find(|l| !l.starts_with('#'))
        .map_or(0, |l| cells(l).len());
    let row = cells(line);
    if row.len() != columns {
        return Err(format!(
            "the row of point {point} has {} cells, the header {columns}: {}",
            row.len(),
            show()
        ));
    }
    if let Some(spec) = spec {
        if point >= spec.points {
            return Err(format!(
                "point {point} is outside the spec's grid of {}",
                spec.points
            ));
        }
        for ((axis, value), cell) in spec.axes.iter().zip(spec.values(point)).zip(&row[1..]) {
            let expected = one_line(&value_cell(value));
            if *cell != expected {
                return Err(format!(
                    "the row of point {point} has {} = {}, but the spec's point {point} has {expected}: {}",
                    axis.key,
                    crate::scene::cap_echo(cell, 40),
                    show()
                ));
            }
        }
    }
    // The status column is the one before the first measure: find it by name.
    let Some(status) = header
        .lines()
        .find(|l| !l.starts_with('#'))
        .and_then(|l| cells(l).iter().position(|c| c == "status"))
    else {
        return Err("the header has no status column".into());
    };
    let measures = &row[status + 1..row.len() - 1];
    let reason = &row[row.len() - 1];
    let consistent = match row[status].as_str() {
        "ok" => reason.is_empty(),
        "failed" => !reason.is_empty() && measures.iter().all(String::is_empty),
        _ => false,
    };
    if !consistent {
        return Err(format!(
            "the row of point {point} is neither an ok row (measures, no reason) nor a failed one (a reason, no measures): {}",
            show()
        ));
    }
    Ok(())
}

/// Parse a sweep CSV's text (see [`read`]).
pub fn parse_text(text: &str) -> Result<SweepFile, String> {
    parse(text)
}

/// Read a sweep CSV.
pub fn read(path: &Path) -> io::Result<SweepFile> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        io::Error::new(e.kind(), format!("{}: cannot read it: {e}", path.display()))
    })?;
    parse(&text).map_err(|m| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!("{}: {m}", path.display()),
        )
    })
}

fn parse(text: &str) -> Result<SweepFile, String> {
    let mut header = String::new();
    let mut rows = Vec::new();
    let mut points = None;
    let mut complete_bytes = 0;
    let mut seen_columns = false;
    for line in text.split_inclusive('\n') {
        if !line.ends_with('\n') {
            break; // a row cut short
        }
        complete_bytes += line.len();
        if !seen_columns {
            header.push_str(line);
            if let Some(n) = line.strip_prefix("# points = ") {
                points = n.trim().parse::<usize>().ok();
            }
            if !line.starts_with('#') {
                seen_columns = true;
            }
            continue;
        }
        let index = line
            .split(',')
            .next()
            .and_then(|p| p.parse::<usize>().ok())
            .ok_or_else(|| {
                format!(
                    "a row that does not start with a point index: {}",
                    crate::scene::cap_echo(line.trim_end(), 80)
                )
            })?;
        rows.push((index, line.to_string()));
    }
    if !seen_columns {
        return Err("not a sweep CSV (no header row)".into());
    }
    let points = points.ok_or("not a sweep CSV (no \"# points = N\" line)")?;
    Ok(SweepFile {
        header,
        points,
        rows,
        complete_bytes,
    })
}

/// The cells of a CSV line (RFC 4180 quoting undone).
pub fn cells(line: &str) -> Vec<String> {
    let line = line.trim_end_matches(['\n', '\r']);
    let mut cells = Vec::new();
    let mut cell = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => cells.push(std::mem::take(&mut cell)),
            (c, _) => cell.push(c),
        }
    }
    cells.push(cell);
    cells
}

/// A sweep's results as a table of cells, for reading columns by name (the report).
#[derive(Debug, Clone)]
pub struct Results {
    /// Column names.
    pub columns: Vec<String>,
    /// Rows of cells, in grid order.
    pub rows: Vec<Vec<String>>,
}

impl Results {
    /// Read the sweep CSV at `path`.
    pub fn read(path: &Path) -> io::Result<Self> {
        let file = read(path)?;
        let columns = file
            .header
            .lines()
            .find(|l| !l.starts_with('#'))
            .map(cells)
            .unwrap_or_default();
        let rows = file.rows.iter().map(|(_, line)| cells(line)).collect();
        Ok(Self { columns, rows })
    }

    /// The cells of column `name` (empty if there is no such column).
    pub fn column(&self, name: &str) -> Vec<&str> {
        match self.columns.iter().position(|c| c == name) {
            Some(i) => self
                .rows
                .iter()
                .map(|r| r.get(i).map_or("", |c| c.as_str()))
                .collect(),
            None => Vec::new(),
        }
    }

    /// Column `name` as numbers (`None` for an empty or non-numeric cell).
    pub fn numbers(&self, name: &str) -> Vec<Option<f64>> {
        self.column(name).iter().map(|c| c.parse().ok()).collect()
    }

    /// Column `name` as yes/no.
    pub fn flags(&self, name: &str) -> Vec<bool> {
        self.column(name).iter().map(|c| *c == "true").collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_fields_round_trip_through_cells() {
        let line = format!(
            "{},{},{}\n",
            field("a,b"),
            field("say \"hi\""),
            field("plain")
        );
        assert_eq!(cells(&line), vec!["a,b", "say \"hi\"", "plain"]);
    }

    #[test]
    fn a_row_cut_short_is_not_read() {
        let text = "# points = 3\npoint,x,status,reason\n0,1,ok,\n1,2,o";
        let file = parse(text).unwrap();
        assert_eq!(file.rows.len(), 1);
        assert_eq!(file.complete_bytes, text.len() - 5);
    }
}
