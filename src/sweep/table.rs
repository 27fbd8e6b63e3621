//! A sweep's table: a CSV whose first line is the column row, then one row per grid point
//! in grid order — `point`, the axis values, the `status` (`ok` or `failed`), the measures,
//! and the `reason` (`none` on an ok row, why on a failed one) — and beside it a sidecar,
//! `PATH.meta.json` ([`Meta`]): the spec, its digest, the grid size, the software
//! version and each column's unit, type and meaning. So `pandas.read_csv(path)` and
//! `pyarrow.csv.read_csv(path)` read the CSV with no options (the `#` comment lines that
//! used to hold the metadata made both fail).
//!
//! A column's type does not depend on the grid: a float column is written as floats
//! (`9.0`, not `9`, even when every value of the grid is whole — [`float_cell`]), an axis
//! over a float scene key too (whatever the spec's values look like), and `reason` is
//! never empty (`none`), so readers infer a string column even when nothing failed
//! (an all-empty column reads as all-NaN floats).
//!
//! Every row is one line (reasons and text cells have no line breaks), so a file can be
//! resumed and shards merged line by line; the bytes of a row depend only on the point,
//! so a merged run is byte for byte the single-machine one. Quoting follows RFC 4180.

use crate::motion::measure::{Measure, MeasureInfo, number_cell};
use serde::{Deserialize, Serialize};
use std::io;
use std::path::{Path, PathBuf};

/// The `reason` of an ok row: a non-empty token, so the column reads as text.
pub const NO_REASON: &str = "none";

/// The `format` of a sweep table's sidecar.
pub const FORMAT: &str = "webdyn sweep table 1";

/// A sweep table's sidecar (`PATH.meta.json`, [`meta_path`]): what the CSV's `#` lines
/// said, as JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Meta {
    /// [`FORMAT`].
    pub format: String,
    /// The version of webdyn that wrote it (`Cargo.toml`'s).
    pub webdyn: String,
    /// The spec's file name.
    pub spec: String,
    /// The motion (`shake`, `whirl`, …).
    pub motion: String,
    /// The solver (`ode`, `engine`, `both`).
    pub solver: String,
    /// Grid size (rows of the whole table).
    pub points: usize,
    /// The spec's digest ([`super::Spec::digest`]): `--resume` and `sweep merge` refuse
    /// a table another spec wrote.
    pub spec_digest: String,
    /// The columns, in order.
    pub columns: Vec<Column>,
}

/// A column of a sweep table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Column {
    /// Its name (the CSV's column row).
    pub name: String,
    /// Its unit (`1` for counts and ratios).
    pub unit: String,
    /// Its type where the table decides it: `int64`, `float64`, `bool`, `string`;
    /// absent for a measure (its motion's catalogue says what it holds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dtype: Option<String>,
    /// What it is.
    pub about: String,
}

impl Meta {
    /// Whether `other` describes the same table (the software version may differ: a
    /// newer webdyn resumes or merges an older one's table of the same spec).
    pub fn same_table(&self, other: &Meta) -> bool {
        Meta {
            webdyn: String::new(),
            ..self.clone()
        } == Meta {
            webdyn: String::new(),
            ..other.clone()
        }
    }

    /// The sidecar's text (pretty JSON with a final line break).
    pub fn text(&self) -> String {
        let mut text = serde_json::to_string_pretty(self).unwrap_or_default();
        text.push('\n');
        text
    }

    /// The CSV's column row (with its line break).
    pub fn column_row(&self) -> String {
        let mut line = self
            .columns
            .iter()
            .map(|c| field(&c.name))
            .collect::<Vec<_>>()
            .join(",");
        line.push('\n');
        line
    }

    /// Read the sidecar of the table at `csv`. `Ok(None)`: there is none.
    pub fn read(csv: &Path) -> Result<Option<Meta>, String> {
        let path = meta_path(csv);
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(format!("{}: cannot read it: {e}", path.display())),
        };
        let meta: Meta = serde_json::from_str(&text)
            .map_err(|e| format!("{}: not a sweep table's sidecar: {e}", path.display()))?;
        if meta.format != FORMAT {
            return Err(format!(
                "{}: format \"{}\", expected \"{FORMAT}\"",
                path.display(),
                crate::scene::cap_echo(&meta.format, 40)
            ));
        }
        Ok(Some(meta))
    }

    /// Write it beside `csv`, atomically (a temporary file renamed into place).
    pub fn write(&self, csv: &Path) -> io::Result<()> {
        use std::io::Write;
        let mut file = crate::record::AtomicFile::create(&meta_path(csv))?;
        file.writer().write_all(self.text().as_bytes())?;
        file.commit()
    }
}

/// The sidecar of the table at `csv`: `csv` with `.meta.json` appended.
pub fn meta_path(csv: &Path) -> PathBuf {
    let mut name = csv.as_os_str().to_owned();
    name.push(".meta.json");
    PathBuf::from(name)
}

/// The sidecar of `spec`'s table with `measures`; `floats[i]`: axis `i` is over a float
/// scene key ([`super::Spec::float_axes`]).
pub fn meta(spec: &super::Spec, measures: &[&MeasureInfo], floats: &[bool]) -> Meta {
    let name = spec
        .path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let column = |name: &str, unit: &str, dtype: Option<&str>, about: &str| Column {
        name: name.into(),
        unit: unit.into(),
        dtype: dtype.map(str::to_string),
        about: one_line(about),
    };
    let mut columns = vec![column(
        "point",
        "1",
        Some("int64"),
        "index in the grid (the last axis varies fastest)",
    )];
    for (i, axis) in spec.axes.iter().enumerate() {
        let dtype = match axis.values.first() {
            _ if floats.get(i) == Some(&true) => "float64",
            Some(toml::Value::Integer(_)) => "int64",
            Some(toml::Value::Boolean(_)) => "bool",
            _ => "string",
        };
        columns.push(column(
            &axis.key,
            "the scene's (README, scene format)",
            Some(dtype),
            "scene key set at this point",
        ));
    }
    columns.push(column(
        "status",
        "",
        Some("string"),
        "ok, or failed (then reason says why)",
    ));
    for m in measures {
        columns.push(column(m.name, m.unit, None, m.about));
    }
    columns.push(column(
        "reason",
        "",
        Some("string"),
        "why a failed point failed; none on an ok row",
    ));
    Meta {
        format: FORMAT.into(),
        // The version, not the commit: a table's bytes depend on the spec and the
        // version only, so any build of it reproduces a committed table and its sidecar.
        webdyn: env!("CARGO_PKG_VERSION").into(),
        spec: name,
        motion: spec.motion.name().into(),
        solver: clap::ValueEnum::to_possible_value(&spec.solver)
            .map(|v| v.get_name().to_string())
            .unwrap_or_default(),
        points: spec.points,
        spec_digest: spec.digest(),
        columns,
    }
}

/// A point's row (with its line break); `floats` as for [`meta`].
pub fn row(
    point: usize,
    values: &[&toml::Value],
    floats: &[bool],
    result: &Result<Vec<Measure>, String>,
    measures: usize,
) -> String {
    let mut cells = vec![point.to_string()];
    cells.extend(
        values
            .iter()
            .enumerate()
            .map(|(i, v)| value_cell(v, floats.get(i) == Some(&true))),
    );
    match result {
        Ok(measured) => {
            cells.push("ok".into());
            cells.extend(measured.iter().map(measure_cell));
            cells.push(NO_REASON.into());
        }
        Err(reason) => {
            cells.push("failed".into());
            cells.extend(std::iter::repeat_n(String::new(), measures));
            cells.push(if reason.trim().is_empty() || reason == NO_REASON {
                "failed".into()
            } else {
                reason.clone()
            });
        }
    }
    let mut line = cells.iter().map(|c| field(c)).collect::<Vec<_>>().join(",");
    line.push('\n');
    line
}

/// A float as a cell that every reader types as a float: [`number_cell`], with `.0` on a
/// whole number (`9.0`): `9` would make a column of whole values an integer column.
pub fn float_cell(v: f64) -> String {
    let cell = number_cell(v);
    if cell.contains(['.', 'e', 'E']) || !v.is_finite() {
        cell
    } else {
        cell + ".0"
    }
}

/// A measure's cell: [`Measure::cell`], numbers as [`float_cell`].
fn measure_cell(m: &Measure) -> String {
    match m {
        Measure::Number(v) => float_cell(*v),
        other => other.cell(),
    }
}

/// An axis value as a cell: numbers as the measures' ([`float_cell`]; an integer too on a
/// float key, `float`), strings bare, arrays as `[a b c]`.
fn value_cell(value: &toml::Value, float: bool) -> String {
    match value {
        toml::Value::Integer(i) if float => float_cell(*i as f64),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => float_cell(*f),
        toml::Value::String(s) => s.clone(),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::Array(a) => format!(
            "[{}]",
            a.iter()
                .map(|v| value_cell(v, float))
                .collect::<Vec<_>>()
                .join(" ")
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

/// A sweep CSV read back: its column row and its rows as lines.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepFile {
    /// The column row, with its line break.
    pub header: String,
    /// (point, line with its line break), in file order.
    pub rows: Vec<(usize, String)>,
    /// Bytes of complete lines; a file cut in the middle of a row (a kill while writing)
    /// is longer, and the rest is dropped on resume.
    pub complete_bytes: usize,
}

/// The first line of a sweep CSV of the old format (before [`Meta`]), whose metadata was
/// in `#` comment lines.
const OLD_MARK: &str = "# webdyn sweep ";

/// What `--resume` and `sweep merge` say of a table of the old format: refused, since its
/// rows are not in this format (`reason` empty on ok rows, whole floats without `.0`).
pub const OLD_FORMAT: &str = "a sweep table of an older webdyn (its metadata in `#` comment \
     lines, no .meta.json sidecar); this webdyn neither resumes nor merges it: finish it with \
     the webdyn that started it, or run the sweep again with --force";

/// Whether `text` is a sweep CSV that never got its column row: 0 bytes, or a start of
/// `header` cut before its line break (a full disk, a kill between create and header).
/// Such a file holds nothing and is treated as empty.
pub fn is_unstarted(text: &str, header: &str) -> bool {
    !text.contains('\n') && header.starts_with(text)
}

/// Check a kept row (`line`, of grid point `point`) against the sweep it is said to be
/// from, whose column row `header` it follows: as many cells as columns, the axis values
/// of `point` exactly as the sweep writes them, and a status that is `ok` (reason
/// [`NO_REASON`]) or `failed` (no measures, a reason). An edited or foreign row is refused.
///
/// Without the spec (`sweep merge` given no `--spec`) only the cells and the status are
/// checked; with it, `floats` are its float axes ([`super::Spec::float_axes`]).
pub fn check_row(
    spec: Option<(&super::Spec, &[bool])>,
    header: &str,
    point: usize,
    line: &str,
) -> Result<(), String> {
    let show = || crate::scene::cap_echo(line.trim_end(), 80);
    let names = cells(header);
    let row = cells(line);
    if row.len() != names.len() {
        return Err(format!(
            "the row of point {point} has {} cells, the header {}: {}",
            row.len(),
            names.len(),
            show()
        ));
    }
    if let Some((spec, floats)) = spec {
        if point >= spec.points {
            return Err(format!(
                "point {point} is outside the spec's grid of {}",
                spec.points
            ));
        }
        for (i, ((axis, value), cell)) in spec
            .axes
            .iter()
            .zip(spec.values(point))
            .zip(&row[1..])
            .enumerate()
        {
            let expected = one_line(&value_cell(value, floats.get(i) == Some(&true)));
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
    let Some(status) = names.iter().position(|c| c == "status") else {
        return Err("the header has no status column".into());
    };
    let measures = &row[status + 1..row.len() - 1];
    let reason = &row[row.len() - 1];
    let consistent = match row[status].as_str() {
        "ok" => reason == NO_REASON,
        "failed" => {
            !reason.is_empty() && reason != NO_REASON && measures.iter().all(String::is_empty)
        }
        _ => false,
    };
    if !consistent {
        return Err(format!(
            "the row of point {point} is neither an ok row (measures, reason {NO_REASON}) nor a failed one (a reason, no measures): {}",
            show()
        ));
    }
    Ok(())
}

/// Parse a sweep CSV's text (see [`read`]).
pub fn parse_text(text: &str) -> Result<SweepFile, String> {
    parse(text)
}

/// Read a sweep CSV (the table only; its sidecar is [`Meta::read`]).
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
    if text.starts_with(OLD_MARK) {
        return Err(OLD_FORMAT.into());
    }
    let mut header = None;
    let mut rows = Vec::new();
    let mut complete_bytes = 0;
    for line in text.split_inclusive('\n') {
        if !line.ends_with('\n') {
            break; // a row cut short
        }
        complete_bytes += line.len();
        if header.is_none() {
            header = Some(line.to_string());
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
    let header = header
        .filter(|h| h.starts_with("point,"))
        .ok_or("not a sweep CSV (no column row point,…)")?;
    Ok(SweepFile {
        header,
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
        let columns = cells(&file.header);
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
        let text = "point,x,status,reason\n0,1,ok,none\n1,2,o";
        let file = parse(text).unwrap();
        assert_eq!(file.rows.len(), 1);
        assert_eq!(file.complete_bytes, text.len() - 5);
    }

    #[test]
    fn whole_floats_keep_a_point_and_others_are_unchanged() {
        // Expected cells from the rule: a reader must see a float in every float cell.
        assert_eq!(float_cell(9.0), "9.0");
        assert_eq!(float_cell(-0.0), "-0.0");
        assert_eq!(float_cell(0.25), "0.25");
        assert_eq!(float_cell(3.5e-7), "3.5e-7");
        assert_eq!(float_cell(1e20), "1e20");
        assert_eq!(value_cell(&toml::Value::Integer(9), true), "9.0");
        assert_eq!(value_cell(&toml::Value::Integer(9), false), "9");
    }

    #[test]
    fn old_tables_with_comment_lines_are_refused_with_the_reason() {
        let text = "# webdyn sweep s.toml: motion whirl, solver ode\n# points = 1\npoint,status,reason\n0,ok,\n";
        assert_eq!(parse(text).unwrap_err(), OLD_FORMAT);
    }
}
