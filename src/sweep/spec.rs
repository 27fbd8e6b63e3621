//! A sweep's spec file (TOML) → a validated [`Spec`], once, before anything runs: the base
//! scene, the axes over scene keys, the solver and the measures. Every problem is a
//! [`SceneError`] naming the spec file, the key and what is allowed (exit code 2).
//!
//! ```toml
//! motion = "whirl"                    # shake | whirl | vibrate | web3d
//! scene = "../scenes/fig4a.toml"      # optional base scene, relative to this file
//! solver = "ode"                      # ode | engine | both (default ode)
//! outcomes = ["z_max_m", "first_contact_s"]
//! zip = [["a.key", "b.key"]]          # optional: axes that move together
//!
//! [base]                              # scene keys set before the axes (a scene fragment)
//! run = { t_end = 20 }
//!
//! [axes]                              # in order: the first varies slowest
//! "whirl.omega" = { from = 5, to = 13, n = 17 }
//! "whirl.initial[0]" = [0.02, 0.6, 1.2]
//! "run.rtol" = { from = 1e-8, to = 1e-12, n = 5, log = true }
//! ```

use crate::motion::SolverChoice;
use crate::scene::{self, SceneError};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use toml::{Table, Value};

/// Most points a grid may have: 10⁹ rows are ~100 GB of CSV, past any machine's sweep.
pub const MAX_POINTS: u128 = 1_000_000_000;

/// Most values one range axis may generate.
pub const MAX_AXIS_VALUES: usize = 10_000_000;

/// Values of a range axis (`{ from, to, n }`) checked against the scene before the sweep
/// runs: both ends and this many evenly spaced between, all of them up to this `n`. A
/// scene's ranges are intervals, so the ends decide; the picks between catch a key whose
/// allowed values are not (a whole number of strands against a range landing between
/// them). Each of the others is checked when its point runs, a refused one becoming that
/// point's failed row with the reason. Checking all 10⁷ values of an axis took 40 s.
pub const CHECKED_RANGE_VALUES: usize = 1000;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpec {
    motion: String,
    #[serde(rename = "description")]
    _description: Option<String>,
    scene: Option<PathBuf>,
    solver: Option<SolverChoice>,
    outcomes: Vec<String>,
    zip: Option<Vec<Vec<String>>>,
    base: Option<Table>,
    axes: Table,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRange {
    from: Option<Value>,
    to: Option<Value>,
    n: Option<i64>,
    log: Option<bool>,
    values: Option<Vec<Value>>,
}

/// One axis of the grid: a scene key and the values it takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The scene key, `table.key`, optionally with array indices (`whirl.initial[0]`) or
    /// nested tables (`vibrate.start.radius`).
    pub key: String,
    /// Its values, in order.
    pub values: Vec<Value>,
    /// Made by a range `{ from, to, n }` (its values monotone from one end to the other),
    /// not listed.
    pub ranged: bool,
}

/// A dimension of the grid: one axis, or several zipped axes moving together.
#[derive(Debug, Clone, PartialEq)]
pub struct Dimension {
    /// Indices into [`Spec::axes`].
    pub axes: Vec<usize>,
    /// Number of values.
    pub len: usize,
}

/// A validated sweep.
#[derive(Debug, Clone)]
pub struct Spec {
    /// The spec file.
    pub path: PathBuf,
    /// The base scene file the spec names (`scene = ...`), relative paths resolved.
    pub scene_file: Option<PathBuf>,
    /// The motion swept.
    pub motion: scene::Motion,
    /// Which solvers run at each point.
    pub solver: SolverChoice,
    /// The measures recorded per point, in column order (checked against the motion's
    /// catalogue by [`super::check_outcomes`]).
    pub outcomes: Vec<String>,
    /// The scene every point starts from: the base scene file's table with `[base]` merged
    /// into it.
    pub base: Table,
    /// The axes, in the spec's order.
    pub axes: Vec<Axis>,
    /// The grid's dimensions (the Cartesian product, the first slowest).
    pub dimensions: Vec<Dimension>,
    /// Number of grid points.
    pub points: usize,
}

fn error(path: &Path, key: &str, message: impl Into<String>) -> SceneError {
    SceneError {
        origin: path.display().to_string(),
        key: key.to_string(),
        message: message.into(),
    }
}

/// Read and validate the spec at `path` (the values are checked against the scene's ranges
/// by [`Spec::check_values`], which needs the motion's loader).
pub fn load(path: &Path) -> Result<Spec, SceneError> {
    let text = scene::read_text_file(path, "sweep spec")?;
    load_text(path, &text)
}

/// [`load`] from the spec's `text` (a spec built in Python, `webdyn.sweep`), with `path`
/// naming it in messages and the CSV's first line; a relative `scene` is resolved against
/// `path`'s folder, as for a file.
pub fn load_text(path: &Path, text: &str) -> Result<Spec, SceneError> {
    let raw: RawSpec =
        toml::from_str(text).map_err(|e| error(path, "", scene::toml_message(&e)))?;
    let Some(motion) = scene::Motion::from_name(&raw.motion) else {
        return Err(error(
            path,
            "motion",
            format!(
                "\"{}\" is not a motion; expected {}",
                crate::scene::cap_echo(&raw.motion, crate::scene::ECHO_LIMIT),
                scene::Motion::listed(true)
            ),
        ));
    };
    let scene_file = raw
        .scene
        .as_ref()
        .map(|file| path.parent().unwrap_or(Path::new("")).join(file));
    let mut base = match &scene_file {
        None => Table::new(),
        Some(file) => {
            let text = scene::read_text_file(file, "scene file")?;
            toml::from_str::<Table>(&text)
                .map_err(|e| error(file, "", format!("not a scene file: {e}")))?
        }
    };
    // A scene file's name and description say nothing about a point.
    base.remove("name");
    base.remove("description");
    if let Some(extra) = raw.base {
        merge(&mut base, extra);
    }
    if raw.outcomes.is_empty() {
        return Err(error(
            path,
            "outcomes",
            "empty: name at least one measure (`sweep outcomes MOTION` lists them)",
        ));
    }
    if raw.axes.is_empty() {
        return Err(error(
            path,
            "axes",
            "empty: a sweep needs at least one axis, e.g. \"whirl.omega\" = [8, 9]",
        ));
    }
    let mut axes = Vec::new();
    for (key, value) in &raw.axes {
        let values = axis_values(path, key, value)?;
        let ranged = matches!(value, Value::Table(t) if t.contains_key("from"));
        // A key that does not parse as a path is refused here; one the scene does not
        // know is refused by check_values.
        parse_key(key).map_err(|m| error(path, &format!("axes.\"{key}\""), m))?;
        axes.push(Axis {
            key: key.clone(),
            values,
            ranged,
        });
    }
    check_overlaps(path, &axes)?;
    let dimensions = dimensions(path, &axes, raw.zip.unwrap_or_default())?;
    let points = dimensions
        .iter()
        .try_fold(1u128, |n, d| {
            let n = n * d.len as u128;
            (n <= MAX_POINTS).then_some(n)
        })
        .ok_or_else(|| {
            error(
                path,
                "axes",
                format!("the grid has more than {MAX_POINTS} points; split the sweep"),
            )
        })? as usize;
    Ok(Spec {
        path: path.to_path_buf(),
        scene_file,
        motion,
        solver: raw.solver.unwrap_or(SolverChoice::Ode),
        outcomes: raw.outcomes,
        base,
        axes,
        dimensions,
        points,
    })
}

/// Merge `extra` into `base`, table by table (a value in `extra` wins).
fn merge(base: &mut Table, extra: Table) {
    for (key, value) in extra {
        match (base.get_mut(&key), value) {
            (Some(Value::Table(b)), Value::Table(e)) => merge(b, e),
            (_, value) => {
                base.insert(key, value);
            }
        }
    }
}

/// The values of one axis: a list, `{ values = [...] }`, or a range `{ from, to, n }`
/// (linear, or geometric with `log = true`). A range of integers that lands on integers
/// stays integer (a strand count): `{ from = 3, to = 9, n = 4 }` gives 3, 5, 7, 9, while
/// `{ from = 5, to = 13, n = 17 }` gives 5.0, 5.5, …
fn axis_values(path: &Path, key: &str, value: &Value) -> Result<Vec<Value>, SceneError> {
    let at = format!("axes.\"{key}\"");
    let values = match value {
        Value::Array(values) => values.clone(),
        Value::Table(table) => {
            let range: RawRange = table.clone().try_into().map_err(|e| {
                error(
                    path,
                    &at,
                    format!(
                        "{e}; expected a list, {{ values = [...] }} or {{ from, to, n [, log] }}"
                    ),
                )
            })?;
            match range {
                RawRange {
                    values: Some(values),
                    from: None,
                    to: None,
                    n: None,
                    log: None,
                } => values,
                RawRange {
                    values: None,
                    from: Some(from),
                    to: Some(to),
                    n: Some(n),
                    log,
                } => range_values(path, &at, &from, &to, n, log.unwrap_or(false))?,
                _ => {
                    return Err(error(
                        path,
                        &at,
                        "expected either values = [...] or all of from, to, n (and optionally log)",
                    ));
                }
            }
        }
        other => vec![other.clone()],
    };
    if values.is_empty() {
        return Err(error(path, &at, "empty axis: give it at least one value"));
    }
    Ok(values)
}

fn range_values(
    path: &Path,
    at: &str,
    from: &Value,
    to: &Value,
    n: i64,
    log: bool,
) -> Result<Vec<Value>, SceneError> {
    let number = |v: &Value, name: &str| match v {
        Value::Integer(i) => Ok(*i as f64),
        Value::Float(f) if f.is_finite() => Ok(*f),
        _ => Err(error(
            path,
            &format!("{at}.{name}"),
            format!("{v} is not allowed; expected a finite number"),
        )),
    };
    let (lo, hi) = (number(from, "from")?, number(to, "to")?);
    if n < 1 || n as u64 > MAX_AXIS_VALUES as u64 {
        return Err(error(
            path,
            &format!("{at}.n"),
            format!("{n} is not allowed; expected an integer in [1, {MAX_AXIS_VALUES}]"),
        ));
    }
    if log && (lo <= 0.0 || hi <= 0.0) {
        return Err(error(
            path,
            at,
            "log = true needs from > 0 and to > 0 (geometric spacing)",
        ));
    }
    let n = n as usize;
    let integers = matches!((from, to), (Value::Integer(_), Value::Integer(_))) && !log;
    let at_fraction = |s: f64| {
        if log {
            (lo.ln() + (hi.ln() - lo.ln()) * s).exp()
        } else {
            lo + (hi - lo) * s
        }
    };
    let values: Vec<f64> = (0..n)
        .map(|i| match (i, n) {
            (0, _) => lo,
            (i, n) if i == n - 1 => hi,
            (i, n) => at_fraction(i as f64 / (n - 1) as f64),
        })
        .collect();
    if integers && values.iter().all(|v| v.fract() == 0.0) {
        return Ok(values.iter().map(|v| Value::Integer(*v as i64)).collect());
    }
    Ok(values.into_iter().map(Value::Float).collect())
}

/// The grid's dimensions: each zip group is one dimension at the place of its first axis;
/// every other axis is its own.
fn dimensions(
    path: &Path,
    axes: &[Axis],
    zip: Vec<Vec<String>>,
) -> Result<Vec<Dimension>, SceneError> {
    let index = |key: &str| axes.iter().position(|a| a.key == key);
    let mut group_of = vec![None; axes.len()];
    for (g, group) in zip.iter().enumerate() {
        if group.len() < 2 {
            return Err(error(path, "zip", "each zip group names two or more axes"));
        }
        for key in group {
            let Some(i) = index(key) else {
                return Err(error(
                    path,
                    "zip",
                    format!(
                        "\"{}\" is not one of the [axes]",
                        crate::scene::cap_echo(key, crate::scene::ECHO_LIMIT)
                    ),
                ));
            };
            if group_of[i].is_some() {
                return Err(error(
                    path,
                    "zip",
                    format!(
                        "\"{}\" is in two zip groups",
                        crate::scene::cap_echo(key, crate::scene::ECHO_LIMIT)
                    ),
                ));
            }
            group_of[i] = Some(g);
        }
        let lengths: Vec<usize> = group
            .iter()
            .filter_map(|k| index(k))
            .map(|i| axes[i].values.len())
            .collect();
        if lengths.iter().any(|&l| l != lengths[0]) {
            return Err(error(
                path,
                "zip",
                format!(
                    "the axes {} have different lengths {}; zipped axes move together and must be equally long",
                    crate::scene::cap_echo(&format!("{group:?}"), crate::scene::ECHO_LIMIT),
                    crate::scene::cap_echo(&format!("{lengths:?}"), crate::scene::ECHO_LIMIT)
                ),
            ));
        }
    }
    let mut dims: Vec<Dimension> = Vec::new();
    let mut placed = vec![false; zip.len()];
    for (i, axis) in axes.iter().enumerate() {
        match group_of[i] {
            None => dims.push(Dimension {
                axes: vec![i],
                len: axis.values.len(),
            }),
            Some(g) if !placed[g] => {
                placed[g] = true;
                dims.push(Dimension {
                    axes: zip[g].iter().filter_map(|k| index(k)).collect(),
                    len: axis.values.len(),
                });
            }
            Some(_) => {}
        }
    }
    Ok(dims)
}

/// `value` as text in one normal form: tables with their keys sorted, strings and keys
/// quoted, numbers in Rust's shortest round-trip form (an integer and a float stay
/// distinct, as TOML keeps them).
fn canonical(value: &Value, out: &mut String) {
    match value {
        Value::Table(table) => {
            let mut keys: Vec<&String> = table.keys().collect();
            keys.sort();
            out.push('{');
            for key in keys {
                out.push_str(&format!("{key:?}="));
                canonical(&table[key.as_str()], out);
                out.push(',');
            }
            out.push('}');
        }
        Value::Array(values) => {
            out.push('[');
            for v in values {
                canonical(v, out);
                out.push(',');
            }
            out.push(']');
        }
        Value::String(s) => out.push_str(&format!("{s:?}")),
        Value::Integer(i) => out.push_str(&format!("i{i}")),
        Value::Float(f) => out.push_str(&format!("f{f:?}")),
        Value::Boolean(b) => out.push_str(&b.to_string()),
        Value::Datetime(d) => out.push_str(&format!("d{d}")),
    }
}

/// Refuse two axes that set the same value or one inside the other (`whirl.initial` and
/// `whirl.initial[0]`, `vibrate.start` and `vibrate.start.radius`, `x.a[0]` and `x.a[00]`):
/// the later would overwrite part of the earlier, and rows labelled differently would be
/// the same scene.
fn check_overlaps(path: &Path, axes: &[Axis]) -> Result<(), SceneError> {
    /// A key as its path of table names and array indices.
    fn components(key: &str) -> Vec<String> {
        parse_key(key)
            .map(|steps| {
                steps
                    .iter()
                    .flat_map(|s| {
                        std::iter::once(format!("k{}", s.name))
                            .chain(s.indices.iter().map(|i| format!("i{i}")))
                    })
                    .collect()
            })
            .unwrap_or_default()
    }
    let paths: Vec<Vec<String>> = axes.iter().map(|a| components(&a.key)).collect();
    for i in 0..axes.len() {
        for j in i + 1..axes.len() {
            let (a, b) = (&paths[i], &paths[j]);
            let n = a.len().min(b.len());
            if a[..n] == b[..n] {
                return Err(error(
                    path,
                    &format!("axes.\"{}\"", axes[j].key),
                    format!(
                        "overlaps the axis \"{}\" (one sets {} the other sets); give each scene value one axis",
                        axes[i].key,
                        if a.len() == b.len() {
                            "the value"
                        } else {
                            "part of what"
                        }
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// One step of a key path: a table key with the array indices after it.
struct Step<'a> {
    name: &'a str,
    indices: Vec<usize>,
}

/// `whirl.initial[0]` → [`whirl`, `initial`[0]].
fn parse_key(key: &str) -> Result<Vec<Step<'_>>, String> {
    let mut steps = Vec::new();
    for part in key.split('.') {
        let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if name.is_empty() {
            return Err(format!(
                "\"{key}\": empty part in the key path; expected table.key"
            ));
        }
        let mut indices = Vec::new();
        while !rest.is_empty() {
            let close = rest
                .find(']')
                .filter(|_| rest.starts_with('['))
                .ok_or_else(|| format!("\"{key}\": expected [index] after {name}"))?;
            let index = rest[1..close]
                .parse::<usize>()
                .map_err(|_| format!("\"{key}\": \"{}\" is not an index", &rest[1..close]))?;
            indices.push(index);
            rest = &rest[close + 1..];
        }
        steps.push(Step { name, indices });
    }
    if steps.len() < 2 {
        return Err(format!(
            "\"{key}\": expected table.key (e.g. whirl.omega, run.t_end)"
        ));
    }
    Ok(steps)
}

/// Set `key` in `table` to `value`, creating tables on the way; an indexed key needs its
/// array in the base.
fn set(table: &mut Table, key: &str, value: Value) -> Result<(), String> {
    let steps = parse_key(key)?;
    let mut current = table;
    for (n, step) in steps.iter().enumerate() {
        let last = n + 1 == steps.len();
        if step.indices.is_empty() {
            if last {
                current.insert(step.name.to_string(), value);
                return Ok(());
            }
            let next = current
                .entry(step.name.to_string())
                .or_insert_with(|| Value::Table(Table::new()));
            current = match next {
                Value::Table(t) => t,
                _ => return Err(format!("\"{key}\": {} is not a table", step.name)),
            };
            continue;
        }
        let mut slot = current.get_mut(step.name).ok_or_else(|| {
            format!(
                "\"{key}\": the base scene sets no {} to index; give the whole array in [base] \
                 (e.g. {} = [...])",
                step.name, step.name
            )
        })?;
        for &i in &step.indices {
            slot = match slot {
                Value::Array(a) => {
                    let len = a.len();
                    a.get_mut(i).ok_or_else(|| {
                        format!(
                            "\"{key}\": index {i} is past the end of {} ({len} values)",
                            step.name
                        )
                    })?
                }
                _ => return Err(format!("\"{key}\": {} is not an array", step.name)),
            };
        }
        if last {
            *slot = value;
            return Ok(());
        }
        current = match slot {
            Value::Table(t) => t,
            _ => return Err(format!("\"{key}\": {} is not a table", step.name)),
        };
    }
    Ok(())
}

impl Spec {
    /// The files this sweep reads, each with what names it in a message: the spec and its
    /// base scene file. No output may be one of them ([`crate::record::check_not_input`]).
    pub fn inputs(&self) -> Vec<(&'static str, &Path)> {
        let mut inputs = vec![("the spec", self.path.as_path())];
        if let Some(scene) = &self.scene_file {
            inputs.push(("the spec's scene", scene.as_path()));
        }
        inputs
    }

    /// A digest of the sweep's normalised content — the motion, the solver, the
    /// measures, the base scene (the scene file with `[base]` merged in, keys sorted),
    /// every axis's key and values in order and the zip groups — as 64 hex digits
    /// (SHA-256). Comments, spacing and the order of the base's keys do not change it;
    /// any value that changes a row does. The CSV's header carries it, so `--resume` and
    /// `sweep merge` refuse a file another spec wrote.
    pub fn digest(&self) -> String {
        use sha2::Digest;
        let mut text = format!(
            "motion {}\nsolver {:?}\noutcomes {:?}\nbase ",
            self.motion.name(),
            self.solver,
            self.outcomes
        );
        canonical(&Value::Table(self.base.clone()), &mut text);
        for axis in &self.axes {
            text.push_str(&format!("\naxis {:?} ", axis.key));
            canonical(&Value::Array(axis.values.clone()), &mut text);
        }
        for dimension in &self.dimensions {
            text.push_str(&format!("\ndimension {:?}", dimension.axes));
        }
        sha2::Sha256::digest(text.as_bytes())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect()
    }

    /// The same sweep with every dimension cut to at most `max` values, evenly picked and
    /// keeping both ends (the report's `--quick` grids, from the same spec).
    pub fn thinned(&self, max: usize) -> Spec {
        let max = max.max(1);
        let mut spec = self.clone();
        for dim in &mut spec.dimensions {
            if dim.len <= max {
                continue;
            }
            let picks: Vec<usize> = (0..max)
                .map(|i| match max {
                    1 => 0,
                    _ => (i as f64 * (dim.len - 1) as f64 / (max - 1) as f64).round() as usize,
                })
                .collect();
            for &a in &dim.axes {
                spec.axes[a].values = picks
                    .iter()
                    .map(|&i| self.axes[a].values[i].clone())
                    .collect();
            }
            dim.len = max;
        }
        spec.points = spec.dimensions.iter().map(|d| d.len).product();
        spec
    }

    /// The values of the axis `key` (empty if there is none).
    pub fn axis(&self, key: &str) -> &[Value] {
        self.axes
            .iter()
            .find(|a| a.key == key)
            .map_or(&[][..], |a| &a.values[..])
    }

    /// The values of the axis `key` as numbers.
    pub fn axis_numbers(&self, key: &str) -> Vec<f64> {
        self.axis(key)
            .iter()
            .filter_map(|v| match v {
                Value::Integer(i) => Some(*i as f64),
                Value::Float(f) => Some(*f),
                _ => None,
            })
            .collect()
    }

    /// Index of each axis's value at grid point `point` (mixed radix, last dimension
    /// fastest).
    pub fn value_indices(&self, point: usize) -> Vec<usize> {
        let mut indices = vec![0; self.axes.len()];
        let mut rest = point;
        for dim in self.dimensions.iter().rev() {
            let i = rest % dim.len;
            rest /= dim.len;
            for &a in &dim.axes {
                indices[a] = i;
            }
        }
        indices
    }

    /// The axis values at grid point `point`, in axis order.
    pub fn values(&self, point: usize) -> Vec<&Value> {
        self.value_indices(point)
            .iter()
            .zip(&self.axes)
            .map(|(&i, axis)| &axis.values[i])
            .collect()
    }

    /// The scene text of grid point `point`: the base with each axis's value set.
    pub fn scene_text(&self, point: usize) -> Result<String, String> {
        let mut table = self.base.clone();
        for (axis, value) in self.axes.iter().zip(self.values(point)) {
            set(&mut table, &axis.key, value.clone())?;
        }
        toml::to_string(&table).map_err(|e| e.to_string())
    }

    /// Which axes are over a float scene key, for the table to write their values as
    /// floats (`9.0`) whatever the spec's values look like: an axis with a float value is;
    /// an axis of integers (`[8, 9]`, an integer range) is when the scene, with `load`
    /// (the motion's loader), takes its first value as a float (an integer key such as a
    /// strand count refuses `6.0`). Otherwise `whirl.omega = [8, 9]` gave an integer
    /// column and `{ from = 8, to = 9, n = 3 }` a float one.
    pub fn float_axes<T>(&self, load: impl Fn(&Path, &str) -> Result<T, SceneError>) -> Vec<bool> {
        self.axes
            .iter()
            .map(|axis| {
                let number = |v: &Value| matches!(v, Value::Integer(_) | Value::Float(_));
                if !axis.values.iter().all(number) {
                    return false;
                }
                match axis.values.first() {
                    Some(Value::Integer(i)) if axis.values.iter().all(Value::is_integer) => self
                        .single_value_text(axis, &Value::Float(*i as f64))
                        .is_ok_and(|text| load(&self.path, &text).is_ok()),
                    _ => true,
                }
            })
            .collect()
    }

    /// The scene text with only `axis`'s value `value` set on the base.
    fn single_value_text(&self, axis: &Axis, value: &Value) -> Result<String, String> {
        let mut table = self.base.clone();
        set(&mut table, &axis.key, value.clone())?;
        toml::to_string(&table).map_err(|e| e.to_string())
    }

    /// The indices of `axis`'s values [`Spec::check_values`] checks: all of a list's; of a
    /// range's, both ends and [`CHECKED_RANGE_VALUES`] evenly spaced.
    pub fn checked_indices(axis: &Axis) -> Vec<usize> {
        let n = axis.values.len();
        let most = CHECKED_RANGE_VALUES + 2;
        if !axis.ranged || n <= most {
            return (0..n).collect();
        }
        (0..most)
            .map(|i| (i as f64 * (n - 1) as f64 / (most - 1) as f64).round() as usize)
            .collect()
    }

    /// Check the values of every axis against the scene's keys and ranges, one at a time
    /// on the base, with `load` (the motion's loader): an unknown key or a value out of its
    /// range is a bad spec. A list's values are checked all, a range's at its ends and
    /// [`CHECKED_RANGE_VALUES`] between ([`Spec::checked_indices`]); a long check writes a
    /// line on stderr every [`crate::progress::LOG_SECONDS`]. Values valid alone but not
    /// together (a sample spacing beyond an axis's t_end) show up as failed rows.
    pub fn check_values<T>(
        &self,
        load: impl Fn(&Path, &str) -> Result<T, SceneError>,
    ) -> Result<(), SceneError> {
        if let Err(e) = toml::to_string(&self.base)
            .map_err(|e| error(&self.path, "base", e.to_string()))
            .and_then(|text| load(&self.path, &text))
        {
            return Err(error(
                &self.path,
                "base",
                format!("the base scene is refused: {}", e.message_with_key()),
            ));
        }
        let checks: Vec<(&Axis, Vec<usize>)> = self
            .axes
            .iter()
            .map(|a| (a, Self::checked_indices(a)))
            .collect();
        let total: usize = checks.iter().map(|(_, i)| i.len()).sum();
        let mut log = crate::progress::ProgressLog::new(
            std::time::Instant::now(),
            crate::progress::LOG_SECONDS,
        );
        let mut done = 0usize;
        for (axis, indices) in checks {
            for value in indices.into_iter().map(|i| &axis.values[i]) {
                done += 1;
                if let Some(line) = log.due(done as f64, total as f64, || {
                    format!("sweep: checked {done} of {total} axis values")
                }) {
                    eprintln!("{line}");
                }
                let at = format!("axes.\"{}\"", axis.key);
                let text = self
                    .single_value_text(axis, value)
                    .map_err(|m| error(&self.path, &at, m))?;
                load(&self.path, &text).map_err(|e| {
                    error(
                        &self.path,
                        &at,
                        format!(
                            "value {} is refused by the scene: {}",
                            crate::scene::cap_echo(&value.to_string(), crate::scene::ECHO_LIMIT),
                            e.message_with_key()
                        ),
                    )
                })?;
            }
        }
        Ok(())
    }
}

impl SceneError {
    /// The message with its key, without the origin (for wrapping in another error).
    pub fn message_with_key(&self) -> String {
        if self.key.is_empty() {
            self.message.clone()
        } else {
            format!("{}: {}", self.key, self.message)
        }
    }
}
