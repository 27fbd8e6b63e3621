//! Scene files (TOML) → validated parameters, once, at the edge.
//!
//! Every key defaults to the paper's value, unknown keys are errors, and every invalid
//! value is refused with a [`SceneError`] naming where it came from (the file, or the flag
//! that overrode it), the key and the allowed range. Command-line flags override the
//! scene; the scene overrides the paper's defaults.

use crate::model::continuum::ContinuumWeb;
use crate::model::paper;
use crate::model::shake::{ShakeInitial, ShakeParams, Strategy};
use crate::model::vibrate::{StrandWeb, VibrateInitial, Web};
use crate::model::web3d::{Web3dInitial, Web3dParams, Web3dStrategy};
use crate::model::whirl::{WhirlInitial, WhirlParams};
use crate::ode::OdeSettings;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::fmt;
use std::path::{Path, PathBuf};

/// A value refused at the edge: where it came from, which key, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The scene file, or the flag that set the value.
    pub origin: String,
    /// The key, as `table.key`.
    pub key: String,
    /// What is wrong, with the allowed range.
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.key.is_empty() {
            write!(f, "{}: {}", self.origin, self.message)
        } else {
            write!(f, "{}: {}: {}", self.origin, self.key, self.message)
        }
    }
}

impl std::error::Error for SceneError {}

/// Which of the three motions a scene describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// §2.2/§3.1, the `shake` command.
    Shake,
    /// §3.2, the `whirl` command.
    Whirl,
    /// §2.3/§3.3, the `vibrate` command.
    Vibrate,
    /// §2.3 in three dimensions with §2.2's legs (§4), the `web3d` command.
    Web3d,
}

impl Motion {
    /// The command (and scene `motion` value) of this motion.
    pub fn name(self) -> &'static str {
        match self {
            Motion::Shake => "shake",
            Motion::Whirl => "whirl",
            Motion::Vibrate => "vibrate",
            Motion::Web3d => "web3d",
        }
    }
}

/// Largest number of samples a run may produce.
pub const MAX_SAMPLES: usize = 10_000_000;

/// Time span, sampling and accuracy of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSettings {
    /// End time, s (> 0).
    pub t_end: f64,
    /// Sample spacing of the trajectory, s (0 < sample_dt ≤ t_end; DESIGN: 0.001).
    pub sample_dt: f64,
    /// ODE relative tolerance (0 < rtol < 1; default 1e-10).
    pub rtol: f64,
    /// ODE absolute tolerance (in [1e-18, 1e-2]; default 1e-12).
    pub atol: f64,
    /// Engine step, s, if the scene or `--dt` sets one.
    pub engine_dt: Option<f64>,
}

impl RunSettings {
    /// The ODE side's settings.
    pub fn ode(&self) -> OdeSettings {
        OdeSettings {
            rtol: self.rtol,
            atol: self.atol,
            sample_dt: self.sample_dt,
            max_step: f64::INFINITY,
        }
    }
}

/// A validated shake scene.
#[derive(Debug, Clone, PartialEq)]
pub struct ShakeScene {
    /// Name used for recordings (`shake-<name>`).
    pub name: String,
    /// Run settings.
    pub run: RunSettings,
    /// Model parameters.
    pub params: ShakeParams,
    /// Initial state.
    pub initial: ShakeInitial,
}

/// A validated whirl scene.
#[derive(Debug, Clone, PartialEq)]
pub struct WhirlScene {
    /// Name used for recordings (`whirl-<name>`).
    pub name: String,
    /// Run settings.
    pub run: RunSettings,
    /// Model parameters.
    pub params: WhirlParams,
    /// Initial state.
    pub initial: WhirlInitial,
}

/// A validated vibrate scene.
#[derive(Debug, Clone, PartialEq)]
pub struct VibrateScene {
    /// Name used for recordings (`vibrate-<name>`).
    pub name: String,
    /// Run settings.
    pub run: RunSettings,
    /// The web.
    pub web: Web,
    /// Initial state.
    pub initial: VibrateInitial,
}

/// A validated web3d scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Web3dScene {
    /// Name used for recordings (`web3d-<name>`).
    pub name: String,
    /// Run settings.
    pub run: RunSettings,
    /// Model parameters: the web in space, the legs, the strategy.
    pub params: Web3dParams,
    /// Initial state.
    pub initial: Web3dInitial,
}

// ---- the file format: every field optional, unknown keys refused ----

#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    motion: Option<String>,
    name: Option<String>,
    /// Free text for people reading the scene; not used by the program.
    #[serde(rename = "description")]
    _description: Option<String>,
    run: Option<RawRun>,
    shake: Option<RawShake>,
    whirl: Option<RawWhirl>,
    vibrate: Option<RawVibrate>,
    web3d: Option<RawWeb3d>,
}

#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRun {
    t_end: Option<f64>,
    sample_dt: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
    engine_dt: Option<f64>,
}

#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawShake {
    strategy: Option<Strategy>,
    mass: Option<f64>,
    stiffness: Option<f64>,
    natural_length: Option<f64>,
    anchor_height: Option<f64>,
    leg_length: Option<f64>,
    phi_plus_deg: Option<f64>,
    phi_minus_deg: Option<f64>,
    x0: Option<f64>,
    v0: Option<f64>,
    phi0_deg: Option<f64>,
    damping: Option<f64>,
}

#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWhirl {
    gravity: Option<f64>,
    leg_length: Option<f64>,
    pivot_radius: Option<f64>,
    omega: Option<f64>,
    initial: Option<Vec<f64>>,
}

#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVibrate {
    web: Option<WebKind>,
    strings: Option<i64>,
    mass: Option<f64>,
    stiffness: Option<f64>,
    natural_length: Option<f64>,
    stretch: Option<f64>,
    anchors: Option<Vec<Vec<f64>>>,
    strand_stiffness: Option<Vec<f64>>,
    initial: Option<Vec<f64>>,
    start: Option<RawStart>,
}

/// A vibrate start in polar form (`[vibrate] start = { radius, angle_deg, speed }`): at
/// distance `radius` (m) from the centre, at `angle_deg` from the x axis (counter-clockwise),
/// moving with tangential speed `speed` (m/s, counter-clockwise positive). The form of the
/// orbit sweeps' starts: rings of starts at rest or with an impetus (§4).
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStart {
    radius: Option<f64>,
    angle_deg: Option<f64>,
    speed: Option<f64>,
}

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

#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWeb3d {
    web: Option<WebKind>,
    strings: Option<i64>,
    mass: Option<f64>,
    stiffness: Option<f64>,
    natural_length: Option<f64>,
    stretch: Option<f64>,
    anchors: Option<Vec<Vec<f64>>>,
    strand_stiffness: Option<Vec<f64>>,
    leg_length: Option<f64>,
    phi_plus_deg: Option<f64>,
    phi_minus_deg: Option<f64>,
    phi0_deg: Option<f64>,
    strategy: Option<Web3dStrategy>,
    gravity: Option<Vec<f64>>,
    damping: Option<f64>,
    initial: Option<Vec<f64>>,
}

/// Values set on the command line, each with the flag that set it (for error messages).
#[derive(Debug, Default, Clone)]
pub struct Overrides {
    values: BTreeMap<&'static str, (String, OverrideValue)>,
}

#[derive(Debug, Clone)]
enum OverrideValue {
    Number(f64),
    Text(String),
    List(Vec<f64>),
}

impl Overrides {
    /// Set `key` (as `table.key`) to a number from `flag`.
    pub fn number(&mut self, key: &'static str, flag: &str, value: Option<f64>) {
        if let Some(v) = value {
            self.values
                .insert(key, (flag.to_string(), OverrideValue::Number(v)));
        }
    }
    /// Set `key` to a string from `flag`.
    pub fn text(&mut self, key: &'static str, flag: &str, value: Option<String>) {
        if let Some(v) = value {
            self.values
                .insert(key, (flag.to_string(), OverrideValue::Text(v)));
        }
    }
    /// Set `key` to a list of numbers from `flag`.
    pub fn list(&mut self, key: &'static str, flag: &str, value: Option<Vec<f64>>) {
        if let Some(v) = value {
            self.values
                .insert(key, (flag.to_string(), OverrideValue::List(v)));
        }
    }
    fn flag(&self, key: &str) -> Option<&str> {
        self.values.get(key).map(|(flag, _)| flag.as_str())
    }
    fn get_number(&self, key: &str) -> Option<f64> {
        match self.values.get(key) {
            Some((_, OverrideValue::Number(v))) => Some(*v),
            _ => None,
        }
    }
    fn get_text(&self, key: &str) -> Option<String> {
        match self.values.get(key) {
            Some((_, OverrideValue::Text(v))) => Some(v.clone()),
            _ => None,
        }
    }
    fn get_list(&self, key: &str) -> Option<Vec<f64>> {
        match self.values.get(key) {
            Some((_, OverrideValue::List(v))) => Some(v.clone()),
            _ => None,
        }
    }
}

/// Reads values with their origin, and checks them against their allowed ranges.
struct Checker<'a> {
    file: Option<&'a Path>,
    overrides: &'a Overrides,
}

impl Checker<'_> {
    fn origin(&self, key: &str) -> String {
        match (self.overrides.flag(key), self.file) {
            (Some(flag), _) => flag.to_string(),
            (None, Some(file)) => file.display().to_string(),
            (None, None) => "defaults".to_string(),
        }
    }

    fn error(&self, key: &str, message: String) -> SceneError {
        SceneError {
            origin: self.origin(key),
            key: key.to_string(),
            message,
        }
    }

    /// A number that must be finite and satisfy `allowed` (described by `range`).
    fn number(
        &self,
        key: &str,
        file_value: Option<f64>,
        default: f64,
        range: &str,
        allowed: impl Fn(f64) -> bool,
    ) -> Result<f64, SceneError> {
        let value = self
            .overrides
            .get_number(key)
            .or(file_value)
            .unwrap_or(default);
        if !value.is_finite() || !allowed(value) {
            return Err(self.error(
                key,
                format!(
                    "{} is not allowed; expected a finite number in {range}",
                    show(value)
                ),
            ));
        }
        Ok(value)
    }

    fn positive(
        &self,
        key: &str,
        file_value: Option<f64>,
        default: f64,
    ) -> Result<f64, SceneError> {
        self.number(key, file_value, default, "(0, ∞)", |v| v > 0.0)
    }

    fn list(
        &self,
        key: &str,
        file_value: Option<Vec<f64>>,
        default: &[f64],
        names: &str,
    ) -> Result<Vec<f64>, SceneError> {
        let value = self
            .overrides
            .get_list(key)
            .or(file_value)
            .unwrap_or_else(|| default.to_vec());
        if value.len() != default.len() {
            return Err(self.error(
                key,
                format!(
                    "expected {} numbers ({names}), got {}",
                    default.len(),
                    value.len()
                ),
            ));
        }
        if let Some(bad) = value.iter().find(|v| !v.is_finite()) {
            return Err(self.error(
                key,
                format!("{bad} is not allowed; expected finite numbers ({names})"),
            ));
        }
        Ok(value)
    }
}

/// `value` rounded to 9 decimals, for showing angles converted back to degrees.
fn round9(value: f64) -> f64 {
    (value * 1e9).round() / 1e9
}

/// A number as a person reads it in a message: plain, or in exponent form when very large
/// or small.
fn show(value: f64) -> String {
    if value != 0.0 && value.is_finite() && (value.abs() >= 1e6 || value.abs() < 1e-4) {
        format!("{value:e}")
    } else {
        value.to_string()
    }
}

/// Parse a scene file's text; `file` names it in errors.
fn parse(file: &Path, text: &str) -> Result<RawScene, SceneError> {
    toml::from_str::<RawScene>(text).map_err(|e| SceneError {
        origin: file.display().to_string(),
        key: String::new(),
        message: toml_message(&e),
    })
}

/// A TOML parse error as a message. The parser echoes the offending line: each line is
/// capped so a 2 MB key does not become megabytes of stderr.
pub(crate) fn toml_message(error: &toml::de::Error) -> String {
    error
        .to_string()
        .trim_end()
        .lines()
        .map(|line| crate::cli::cap_echo(line, crate::cli::ECHO_LIMIT))
        .collect::<Vec<_>>()
        .join("\n  ")
}

/// Largest scene file read, bytes. The biggest scene in the repository is a few hundred
/// bytes; 1 MiB leaves room for generated scenes and keeps `--scene /dev/zero` from
/// reading without end.
pub const MAX_SCENE_BYTES: u64 = 1 << 20;

/// Read the text file at `path` (`what` it is, for messages: a scene file, a sweep spec) of
/// at most [`MAX_SCENE_BYTES`], so `/dev/zero` is refused instead of read without end.
pub(crate) fn read_text_file(path: &Path, what: &str) -> Result<String, SceneError> {
    use std::io::Read;
    let error = |message: String| SceneError {
        origin: path.display().to_string(),
        key: String::new(),
        message,
    };
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_SCENE_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|e| error(format!("cannot read the {what}: {e}")))?;
    if bytes.len() as u64 > MAX_SCENE_BYTES {
        return Err(error(format!(
            "larger than the {MAX_SCENE_BYTES}-byte (1 MiB) limit for a {what}"
        )));
    }
    String::from_utf8(bytes)
        .map_err(|e| error(format!("cannot read the {what}: not UTF-8 text ({e})")))
}

/// Whether a scene's `name` is a plain file name: not empty, no path separator or NUL,
/// not `.` or `..` (so `recordings/<command>-<name>` stays in `recordings/`).
fn is_plain_name(name: &str) -> bool {
    !name.is_empty() && name != "." && name != ".." && !name.contains(['/', '\\', '\0'])
}

/// Read and parse a scene file — or `text`, the scene's contents given directly (a sweep's
/// point, [`crate::sweep`]), with `file` naming it in errors — refusing a scene written for
/// another command.
fn read(file: Option<&Path>, text: Option<&str>, motion: Motion) -> Result<RawScene, SceneError> {
    let Some(path) = file else {
        return Ok(RawScene::default());
    };
    let raw = match text {
        Some(text) => parse(path, text)?,
        None => parse(path, &read_text_file(path, "scene file")?)?,
    };
    let origin = path.display().to_string();
    if let Some(name) = &raw.name
        && !is_plain_name(name)
    {
        return Err(SceneError {
            origin,
            key: "name".into(),
            message: format!(
                "\"{}\": expected a plain file name (no /, \\, NUL, \".\" or \"..\"): it names \
                 the files in recordings/ and must not leave that folder",
                crate::cli::cap_echo(name, crate::cli::ECHO_LIMIT)
            ),
        });
    }
    if let Some(m) = &raw.motion
        && m != motion.name()
    {
        return Err(SceneError {
            origin,
            key: "motion".into(),
            message: format!(
                "\"{m}\" is a scene for another command; this is `{}` (expected motion = \"{}\")",
                motion.name(),
                motion.name()
            ),
        });
    }
    let others: [(&str, bool); 4] = [
        ("shake", raw.shake.is_some()),
        ("whirl", raw.whirl.is_some()),
        ("vibrate", raw.vibrate.is_some()),
        ("web3d", raw.web3d.is_some()),
    ];
    if let Some((table, _)) = others
        .iter()
        .find(|(table, present)| *present && *table != motion.name())
    {
        return Err(SceneError {
            origin,
            key: format!("[{table}]"),
            message: format!(
                "this table belongs to the `{table}` command; a `{}` scene takes [run] and [{}]",
                motion.name(),
                motion.name()
            ),
        });
    }
    Ok(raw)
}

fn scene_name(raw: &RawScene, file: Option<&Path>, default: &str) -> String {
    raw.name
        .clone()
        .or_else(|| {
            file.and_then(|f| f.file_stem())
                .map(|s| s.to_string_lossy().into_owned())
        })
        .unwrap_or_else(|| default.to_string())
}

fn run_settings(
    c: &Checker,
    raw: Option<RawRun>,
    default_t_end: f64,
) -> Result<RunSettings, SceneError> {
    let raw = raw.unwrap_or_default();
    let t_end = c.positive("run.t_end", raw.t_end, default_t_end)?;
    // At most 10⁷ samples per run (memory: a whirl sample is 80 bytes, kept per solver).
    let min_dt = t_end / MAX_SAMPLES as f64;
    let sample_dt = c.number(
        "run.sample_dt",
        raw.sample_dt,
        1e-3,
        &format!(
            "[t_end/{MAX_SAMPLES} = {min_dt:e}, t_end = {t_end}] (at most {MAX_SAMPLES} samples)"
        ),
        |v| v > 0.0 && v <= t_end && v >= min_dt,
    )?;
    let rtol = c.number("run.rtol", raw.rtol, 1e-10, "[1e-14, 1e-2]", |v| {
        (1e-14..=1e-2).contains(&v)
    })?;
    // Below 1e-18 the step control cannot meet atol where a component passes through zero
    // (the repository's scenes fail from 1e-24 at rtol = 1e-10, and 1e-320 hung the shake;
    // docs/reliability.md); 1e-16 (rtol/100 at the smallest rtol) is the tightest in use.
    let atol = c.number("run.atol", raw.atol, 1e-12, "[1e-18, 1e-2]", |v| {
        (1e-18..=1e-2).contains(&v)
    })?;
    // At most 10⁵ engine steps per sample: a smaller step is a typo, not a study.
    let engine_dt = match c.overrides.get_number("run.engine_dt").or(raw.engine_dt) {
        None => None,
        Some(v) => Some(c.number(
            "run.engine_dt",
            Some(v),
            v,
            &format!(
                "[sample_dt/1e5 = {:e}, sample_dt = {sample_dt}]",
                sample_dt * 1e-5
            ),
            |v| v >= sample_dt * 1e-5 && v <= sample_dt,
        )?),
    };
    Ok(RunSettings {
        t_end,
        sample_dt,
        rtol,
        atol,
        engine_dt,
    })
}

/// Load a shake scene (`file` = None: Figure 2's pumping case) and apply `overrides`.
pub fn load_shake(file: Option<&Path>, overrides: &Overrides) -> Result<ShakeScene, SceneError> {
    load_shake_from(file, None, overrides)
}

/// [`load_shake`] from `file`, or from `text` (a sweep's point) with `file` naming it in
/// errors.
pub fn load_shake_from(
    file: Option<&Path>,
    text: Option<&str>,
    overrides: &Overrides,
) -> Result<ShakeScene, SceneError> {
    let raw = read(file, text, Motion::Shake)?;
    let c = Checker { file, overrides };
    let paper = ShakeParams::paper();
    let s = raw.shake.clone().unwrap_or_default();
    let strategy = match c.overrides.get_text("shake.strategy") {
        None => s.strategy.unwrap_or(Strategy::Pump),
        Some(text) => <Strategy as clap::ValueEnum>::from_str(&text, false).map_err(|_| {
            c.error(
                "shake.strategy",
                format!("\"{text}\" is not a strategy; expected \"pump\" or \"damp\""),
            )
        })?,
    };
    let angle = |key: &str, v: Option<f64>, default: f64| {
        c.number(key, v, default, "[0, 90) degrees", |d| {
            (0.0..90.0).contains(&d)
        })
        .map(f64::to_radians)
    };
    let params = ShakeParams {
        mass: c.positive("shake.mass", s.mass, paper.mass)?,
        stiffness: c.positive("shake.stiffness", s.stiffness, paper.stiffness)?,
        natural_length: c.positive(
            "shake.natural_length",
            s.natural_length,
            paper.natural_length,
        )?,
        anchor_height: c.positive("shake.anchor_height", s.anchor_height, paper.anchor_height)?,
        leg_length: c.positive("shake.leg_length", s.leg_length, paper.leg_length)?,
        phi_plus: angle("shake.phi_plus_deg", s.phi_plus_deg, 30.0)?,
        phi_minus: angle("shake.phi_minus_deg", s.phi_minus_deg, 0.0)?,
        strategy,
        damping: c.number("shake.damping", s.damping, 0.0, "[0, ∞) N·s/m", |v| {
            v >= 0.0
        })?,
    };
    if params.leg_length >= params.anchor_height {
        return Err(c.error(
            "shake.leg_length",
            format!("{} is not allowed; the legs must be shorter than the anchor height: (0, anchor_height = {})", params.leg_length, params.anchor_height),
        ));
    }
    // §3.1 assumes both strands taut throughout; the shortest they get is z₀ − h cos φ.
    for (key, phi) in [
        ("shake.phi_plus_deg", params.phi_plus),
        ("shake.phi_minus_deg", params.phi_minus),
    ] {
        let shortest = params.anchor_height - params.leg_length * phi.cos();
        if shortest <= params.natural_length {
            return Err(c.error(
                key,
                format!(
                    "with this posture the strands go slack (shortest length z0 − h cos φ = {shortest:.4} m ≤ natural_length = {} m), \
                     but the model assumes they stay taut; need z0 − h cos φ > natural_length",
                    params.natural_length
                ),
            ));
        }
    }
    let initial = ShakeInitial {
        x: c.number(
            "shake.x0",
            s.x0,
            paper::FIGURE_2_X0,
            "[-anchor_height, anchor_height]",
            |v| v.abs() <= params.anchor_height,
        )?,
        vx: c.number("shake.v0", s.v0, 0.0, "(-∞, ∞)", |_| true)?,
        // The posture at t = 0 is one of the strategy's two (it only breaks the tie of a
        // start at rest); any other angle would be silently replaced.
        phi: c
            .number(
                "shake.phi0_deg",
                s.phi0_deg,
                params.phi_minus.to_degrees(),
                &format!(
                    "{{phi_minus_deg = {}, phi_plus_deg = {}}} degrees",
                    round9(params.phi_minus.to_degrees()),
                    round9(params.phi_plus.to_degrees())
                ),
                |d| {
                    (d - params.phi_minus.to_degrees()).abs() < 1e-9
                        || (d - params.phi_plus.to_degrees()).abs() < 1e-9
                },
            )?
            .to_radians(),
    };
    let default_name = format!("fig2-{}", strategy.name());
    let run = run_settings(&c, raw.run.clone(), paper::FIGURE_2_DURATION)?;
    Ok(ShakeScene {
        name: scene_name(&raw, file, &default_name),
        run,
        params,
        initial,
    })
}

/// Load a whirl scene (`file` = None: eq. (34), ω = 9, Figure 4a/4b's initial condition,
/// 20 s) and apply `overrides`.
pub fn load_whirl(file: Option<&Path>, overrides: &Overrides) -> Result<WhirlScene, SceneError> {
    load_whirl_from(file, None, overrides)
}

/// [`load_whirl`] from `file`, or from `text` (a sweep's point) with `file` naming it in
/// errors.
pub fn load_whirl_from(
    file: Option<&Path>,
    text: Option<&str>,
    overrides: &Overrides,
) -> Result<WhirlScene, SceneError> {
    let raw = read(file, text, Motion::Whirl)?;
    let c = Checker { file, overrides };
    let w = raw.whirl.clone().unwrap_or_default();
    let paper = WhirlParams::paper(paper::FIGURE_4B_OMEGA);
    let params = WhirlParams {
        gravity: c.number("whirl.gravity", w.gravity, paper.gravity, "[0, ∞)", |v| {
            v >= 0.0
        })?,
        leg_length: c.positive("whirl.leg_length", w.leg_length, paper.leg_length)?,
        pivot_radius: c.number(
            "whirl.pivot_radius",
            w.pivot_radius,
            paper.pivot_radius,
            "[0, ∞)",
            |v| v >= 0.0,
        )?,
        // 1000 rad/s is far past anything a spider does (§3.2 stays below 13) and keeps a
        // 20 s run within the solver's step budget.
        omega: c.number(
            "whirl.omega",
            w.omega,
            paper.omega,
            "[0, 1000] rad/s",
            |v| (0.0..=1000.0).contains(&v),
        )?,
    };
    let f = WhirlInitial::figure_4ab();
    let ic = c.list(
        "whirl.initial",
        w.initial,
        &[f.theta, f.theta_dot, f.zeta, f.zeta_dot],
        "theta, theta_dot, zeta, zeta_dot",
    )?;
    if !(0.0..=PI).contains(&ic[0]) {
        return Err(c.error(
            "whirl.initial",
            format!(
                "theta = {} is not allowed; expected theta in [0, π] rad",
                ic[0]
            ),
        ));
    }
    let initial = WhirlInitial {
        theta: ic[0],
        theta_dot: ic[1],
        zeta: ic[2],
        zeta_dot: ic[3],
    };
    let default_name = format!("omega{}", params.omega);
    let run = run_settings(&c, raw.run.clone(), paper::FIGURE_4_DURATION)?;
    Ok(WhirlScene {
        name: scene_name(&raw, file, &default_name),
        run,
        params,
        initial,
    })
}

/// Load a vibrate scene (`file` = None: Figure 5a, three strings, eq. (36), 3 s) and apply
/// `overrides`.
pub fn load_vibrate(
    file: Option<&Path>,
    overrides: &Overrides,
) -> Result<VibrateScene, SceneError> {
    load_vibrate_from(file, None, overrides)
}

/// [`load_vibrate`] from `file`, or from `text` (a sweep's point) with `file` naming it in
/// errors.
pub fn load_vibrate_from(
    file: Option<&Path>,
    text: Option<&str>,
    overrides: &Overrides,
) -> Result<VibrateScene, SceneError> {
    let raw = read(file, text, Motion::Vibrate)?;
    let c = Checker { file, overrides };
    let v = raw.vibrate.clone().unwrap_or_default();
    let paper = StrandWeb::paper();
    let mass = c.positive("vibrate.mass", v.mass, paper.mass)?;
    let stiffness = c.positive("vibrate.stiffness", v.stiffness, paper.stiffness[0])?;
    let natural_length = c.positive(
        "vibrate.natural_length",
        v.natural_length,
        paper.natural_length,
    )?;
    let kind = match c.overrides.get_text("vibrate.web") {
        None => v.web.unwrap_or(WebKind::Regular),
        Some(text) => match text.as_str() {
            "regular" => WebKind::Regular,
            "points" => WebKind::Points,
            "continuum" => WebKind::Continuum,
            other => {
                return Err(c.error(
                    "vibrate.web",
                    format!("\"{other}\" is not a web; expected \"regular\", \"points\" or \"continuum\""),
                ));
            }
        },
    };
    // A key that belongs to another kind of web would be silently ignored: refuse it.
    // When a flag chose the web (`--strings`), it replaces the scene's web, so only keys from
    // flags are checked against it.
    let web_from_flag = c.overrides.flag("vibrate.web").is_some();
    let given =
        |key: &str, in_file: bool| (in_file && !web_from_flag) || c.overrides.flag(key).is_some();
    for (key, in_file, kinds) in [
        (
            "vibrate.strings",
            v.strings.is_some(),
            [WebKind::Regular, WebKind::Regular],
        ),
        (
            "vibrate.anchors",
            v.anchors.is_some(),
            [WebKind::Points, WebKind::Points],
        ),
        (
            "vibrate.strand_stiffness",
            v.strand_stiffness.is_some(),
            [WebKind::Points, WebKind::Regular],
        ),
        (
            "vibrate.stretch",
            v.stretch.is_some(),
            [WebKind::Regular, WebKind::Continuum],
        ),
    ] {
        if given(key, in_file) && !kinds.contains(&kind) {
            return Err(c.error(
                key,
                format!(
                    "applies only to web = \"{}\"{}; this web is \"{}\"",
                    kinds[0].name(),
                    if kinds[0] != kinds[1] {
                        format!(" or \"{}\"", kinds[1].name())
                    } else {
                        String::new()
                    },
                    kind.name()
                ),
            ));
        }
    }
    let web = match kind {
        WebKind::Regular | WebKind::Continuum => {
            // a > 0 is the model's assumption that the web is pre-stretched (§2.3).
            let stretch = c.positive("vibrate.stretch", v.stretch, paper::PRESTRETCH)?;
            if kind == WebKind::Continuum {
                Web::Continuum(ContinuumWeb {
                    mass,
                    stiffness,
                    natural_length,
                    stretch,
                })
            } else {
                let strings = strand_count(&c, "vibrate.strings", v.strings)?;
                let mut web = StrandWeb::regular(strings, mass, stiffness, natural_length, stretch);
                // Strands of unequal stiffness on the regular web: a stabilimentum (§4).
                web.stiffness = stiffness_list(
                    &c,
                    "vibrate.strand_stiffness",
                    v.strand_stiffness.clone(),
                    strings,
                    stiffness,
                )?;
                Web::Strands(web)
            }
        }
        WebKind::Points => {
            let Some(points) = v.anchors.clone() else {
                return Err(c.error(
                    "vibrate.anchors",
                    "web = \"points\" needs anchors = [[x, y], ...] (at least one strand)".into(),
                ));
            };
            let anchors: Vec<[f64; 2]> =
                anchor_list(&c, "vibrate.anchors", &points, natural_length)?;
            let strand_stiffness = stiffness_list(
                &c,
                "vibrate.strand_stiffness",
                v.strand_stiffness.clone(),
                anchors.len(),
                stiffness,
            )?;
            Web::Strands(StrandWeb {
                mass,
                natural_length,
                anchors,
                stiffness: strand_stiffness,
            })
        }
    };
    let initial = match (&v.start, c.overrides.flag("vibrate.initial")) {
        (Some(start), None) => {
            if v.initial.is_some() {
                return Err(c.error(
                    "vibrate.start",
                    "give the start either as initial = [x, vx, y, vy] or as start = \
                     { radius, angle_deg, speed }, not both"
                        .into(),
                ));
            }
            polar_start(&c, start)?
        }
        _ => {
            let f = VibrateInitial::figure_5a();
            let ic = c.list(
                "vibrate.initial",
                v.initial,
                &[f.x, f.vx, f.y, f.vy],
                "x, vx, y, vy",
            )?;
            VibrateInitial {
                x: ic[0],
                vx: ic[1],
                y: ic[2],
                vy: ic[3],
            }
        }
    };
    if let Web::Continuum(w) = &web
        && initial.x.hypot(initial.y) >= w.hoop_radius()
    {
        return Err(c.error(
            "vibrate.initial",
            format!(
                "the body must start inside the hoop: |(x, y)| < natural_length + stretch = {} m",
                w.hoop_radius()
            ),
        ));
    }
    let run = run_settings(&c, raw.run.clone(), paper::FIGURE_5_DURATION)?;
    let default_name = match &web {
        Web::Continuum(_) => "continuum".to_string(),
        Web::Strands(w) => format!("strings{}", w.strand_count()),
    };
    Ok(VibrateScene {
        name: scene_name(&raw, file, &default_name),
        run,
        web,
        initial,
    })
}

/// The number of strands of a regular web (`strings`), from the flag or the file, default
/// 3 (eq. 35): a whole number in [1, 100000].
fn strand_count(c: &Checker, key: &str, file_value: Option<i64>) -> Result<usize, SceneError> {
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
fn anchor_list<const D: usize>(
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
                format!("anchor {j} = {p:?}: expected {D} finite numbers [{names}] in m"),
            ));
        };
        if !point.iter().all(|v| v.is_finite()) {
            return Err(c.error(
                key,
                format!("anchor {j} = {p:?}: expected {D} finite numbers [{names}] in m"),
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
/// The Cartesian start of a polar `[vibrate] start` ([`RawStart`]).
fn polar_start(c: &Checker, start: &RawStart) -> Result<VibrateInitial, SceneError> {
    let radius = c.number(
        "vibrate.start.radius",
        start.radius,
        0.0,
        "[0, ∞) m",
        |v| v >= 0.0,
    )?;
    let angle = c
        .number(
            "vibrate.start.angle_deg",
            start.angle_deg,
            0.0,
            "(-∞, ∞) degrees",
            |_| true,
        )?
        .to_radians();
    let speed = c.number(
        "vibrate.start.speed",
        start.speed,
        0.0,
        "(-∞, ∞) m/s",
        |_| true,
    )?;
    let (sin, cos) = angle.sin_cos();
    Ok(VibrateInitial {
        x: radius * cos,
        vx: -speed * sin,
        y: radius * sin,
        vy: speed * cos,
    })
}

fn stiffness_list(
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
            format!("expected {count} finite numbers in (0, ∞) N/m, one per strand; got {list:?}"),
        )),
    }
}

/// Load a web3d scene (`file` = None: the paper's three-string web of eqs. (35)–(36) lifted
/// into 3D with §3.1's legs and pumping strategy, started with Figure 5a's in-plane
/// displacement and §3.1's 1 mm out of the plane, 1 s) and apply `overrides`.
pub fn load_web3d(file: Option<&Path>, overrides: &Overrides) -> Result<Web3dScene, SceneError> {
    load_web3d_from(file, None, overrides)
}

/// [`load_web3d`] from `file`, or from `text` (a sweep's point) with `file` naming it in
/// errors.
pub fn load_web3d_from(
    file: Option<&Path>,
    text: Option<&str>,
    overrides: &Overrides,
) -> Result<Web3dScene, SceneError> {
    let raw = read(file, text, Motion::Web3d)?;
    let c = Checker { file, overrides };
    let w = raw.web3d.clone().unwrap_or_default();
    let paper = Web3dParams::paper();
    let mass = c.positive("web3d.mass", w.mass, paper.mass)?;
    let stiffness = c.positive("web3d.stiffness", w.stiffness, paper.stiffness[0])?;
    let natural_length = c.positive(
        "web3d.natural_length",
        w.natural_length,
        paper.natural_length,
    )?;
    let kind = match c.overrides.get_text("web3d.web") {
        Some(_) => WebKind::Regular,
        None => w.web.unwrap_or(WebKind::Regular),
    };
    let web_from_flag = c.overrides.flag("web3d.web").is_some();
    let given =
        |key: &str, in_file: bool| (in_file && !web_from_flag) || c.overrides.flag(key).is_some();
    for (key, in_file, allowed) in [
        ("web3d.strings", w.strings.is_some(), WebKind::Regular),
        ("web3d.stretch", w.stretch.is_some(), WebKind::Regular),
        ("web3d.anchors", w.anchors.is_some(), WebKind::Points),
        (
            "web3d.strand_stiffness",
            w.strand_stiffness.is_some(),
            WebKind::Points,
        ),
    ] {
        if given(key, in_file) && kind != allowed {
            return Err(c.error(
                key,
                format!(
                    "applies only to web = \"{}\"; this web is \"{}\"",
                    allowed.name(),
                    kind.name()
                ),
            ));
        }
    }
    let leg_length = c.number(
        "web3d.leg_length",
        w.leg_length,
        paper.leg_length,
        &format!("[0, natural_length = {natural_length}) m"),
        |v| (0.0..natural_length).contains(&v),
    )?;
    let angle = |key: &str, v: Option<f64>, default: f64| {
        c.number(key, v, default, "[0, 90) degrees", |d| {
            (0.0..90.0).contains(&d)
        })
        .map(f64::to_radians)
    };
    let phi_plus = angle(
        "web3d.phi_plus_deg",
        w.phi_plus_deg,
        paper.phi_plus.to_degrees(),
    )?;
    let phi_minus = angle(
        "web3d.phi_minus_deg",
        w.phi_minus_deg,
        paper.phi_minus.to_degrees(),
    )?;
    let strategy = match c.overrides.get_text("web3d.strategy") {
        None => w.strategy.unwrap_or(paper.strategy),
        Some(text) => <Web3dStrategy as clap::ValueEnum>::from_str(&text, false).map_err(|_| {
            c.error(
                "web3d.strategy",
                format!("\"{text}\" is not a strategy; expected \"pump\", \"damp\" or \"none\""),
            )
        })?,
    };
    let (anchors, strand_stiffness) = match kind {
        WebKind::Points => {
            let Some(points) = w.anchors.clone() else {
                return Err(c.error(
                    "web3d.anchors",
                    "web = \"points\" needs anchors = [[x, y, z], ...] (at least one strand)"
                        .into(),
                ));
            };
            let anchors: Vec<[f64; 3]> =
                anchor_list(&c, "web3d.anchors", &points, natural_length + leg_length)?;
            let k = stiffness_list(
                &c,
                "web3d.strand_stiffness",
                w.strand_stiffness.clone(),
                anchors.len(),
                stiffness,
            )?;
            (anchors, k)
        }
        WebKind::Regular => {
            // The web is pre-stretched with the legs in place: the strand from the centre
            // reaches ℓ₀ + a − h cos φ > ℓ₀, so a > h (the legs take up h of the span).
            let stretch = c.number(
                "web3d.stretch",
                w.stretch,
                paper::PRESTRETCH,
                &format!("(leg_length = {leg_length}, ∞) m"),
                |v| v > leg_length,
            )?;
            let strings = strand_count(&c, "web3d.strings", w.strings)?;
            let web = Web3dParams::regular(
                strings,
                mass,
                stiffness,
                natural_length,
                stretch,
                leg_length,
                phi_plus,
                phi_minus,
                strategy,
            );
            (web.anchors, web.stiffness)
        }
        WebKind::Continuum => {
            return Err(c.error(
                "web3d.web",
                "\"continuum\" is not a web3d web; expected \"regular\" or \"points\"".into(),
            ));
        }
    };
    let gravity = c.list(
        "web3d.gravity",
        w.gravity,
        &paper.gravity,
        "gx, gy, gz in m/s²",
    )?;
    let params = Web3dParams {
        mass,
        natural_length,
        anchors,
        stiffness: strand_stiffness,
        leg_length,
        phi_plus,
        phi_minus,
        strategy,
        gravity: [gravity[0], gravity[1], gravity[2]],
        damping: c.number("web3d.damping", w.damping, 0.0, "[0, ∞) N·s/m", |v| {
            v >= 0.0
        })?,
    };
    let ic = c.list(
        "web3d.initial",
        w.initial,
        &[
            paper::FIGURE_5A_INITIAL[0],
            paper::FIGURE_5A_INITIAL[2],
            paper::FIGURE_2_X0,
            0.0,
            0.0,
            0.0,
        ],
        "x, y, z, vx, vy, vz",
    )?;
    // Every leg tip must stay short of its anchor, or the strand's direction flips.
    let reach = params
        .anchors
        .iter()
        .map(|z| z.iter().map(|v| v * v).sum::<f64>().sqrt())
        .fold(f64::INFINITY, f64::min);
    if ic[0].hypot(ic[1]).hypot(ic[2]) + leg_length >= reach {
        return Err(c.error(
            "web3d.initial",
            format!(
                "the body starts too far out: |X| + leg_length must stay below the nearest anchor's distance {reach:.4} m"
            ),
        ));
    }
    let phi0 = c
        .number(
            "web3d.phi0_deg",
            w.phi0_deg,
            phi_minus.to_degrees(),
            "[0, 90) degrees",
            |d| (0.0..90.0).contains(&d),
        )?
        .to_radians();
    let initial = Web3dInitial {
        position: [ic[0], ic[1], ic[2]],
        velocity: [ic[3], ic[4], ic[5]],
        phi: phi0,
    };
    // One second: about seven out-of-plane cycles, the pumped swing growing to ~9 cm as
    // Figure 2's does in four; much longer and it passes the web's frame.
    let run = run_settings(&c, raw.run.clone(), 1.0)?;
    let default_name = format!("strings{}-{}", params.strand_count(), strategy.name());
    Ok(Web3dScene {
        name: scene_name(&raw, file, &default_name),
        run,
        params,
        initial,
    })
}

/// The scene files shipped in `scenes/`, with the motion each is for.
pub fn shipped_scenes() -> Vec<(PathBuf, Motion)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    [
        ("fig2-pump.toml", Motion::Shake),
        ("fig2-damp.toml", Motion::Shake),
        ("fig4a.toml", Motion::Whirl),
        ("fig4b.toml", Motion::Whirl),
        ("fig4c.toml", Motion::Whirl),
        ("fig5a.toml", Motion::Vibrate),
        ("fig5b.toml", Motion::Vibrate),
        ("continuum.toml", Motion::Vibrate),
        ("web3d-pump.toml", Motion::Web3d),
        ("web3d-passive.toml", Motion::Web3d),
        ("web3d-damp.toml", Motion::Web3d),
        ("web3d-shake.toml", Motion::Web3d),
    ]
    .into_iter()
    .map(|(f, m)| (dir.join(f), m))
    .collect()
}
