//! Reading a scene file: its text (size-limited), the TOML parsed into the file format —
//! every field optional, unknown keys refused, one table per motion of the motion list
//! ([`super::motions`]) — and the checks every scene gets: a plain `name`, the right
//! `motion`, no other motion's table.

use super::run::RawRun;
use super::{ECHO_LIMIT, Motion, SceneError, cap_echo};
use serde::Deserialize;
use std::path::Path;

/// The file format: every field optional, unknown keys refused, and one table per motion,
/// made from the motion list ([`super::motions`]) so a new motion's table is known here
/// without an edit. Field order is the list's: it is the order serde's "expected one of"
/// message names the keys in.
macro_rules! raw_scene {
    ($($(#[$doc:meta])* $variant:ident = $table:ident::{$scene:ident, $raw:ident},)*) => {
        #[derive(Debug, Default, Clone, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub(super) struct RawScene {
            pub(super) motion: Option<String>,
            pub(super) name: Option<String>,
            /// Free text for people reading the scene; not used by the program.
            #[serde(rename = "description")]
            _description: Option<String>,
            pub(super) run: Option<RawRun>,
            $(pub(super) $table: Option<super::$table::$raw>,)*
        }

        impl RawScene {
            /// Every motion's table, with whether the file has it.
            fn tables(&self) -> Vec<(&'static str, bool)> {
                vec![$((stringify!($table), self.$table.is_some())),*]
            }
        }
    };
}
super::motions!(raw_scene);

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
        .map(|line| cap_echo(line, ECHO_LIMIT))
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

/// Whether a scene's `name` is a plain file name: not empty, no path separator, NUL or
/// other control character (a newline or BEL in a file name breaks every listing and
/// script that reads it), not `.` or `..` (so `recordings/<command>-<name>` stays in
/// `recordings/`).
fn is_plain_name(name: &str) -> bool {
    !name.is_empty()
        && name != "."
        && name != ".."
        && !name.contains(['/', '\\'])
        && !name.chars().any(char::is_control)
}

/// Read and parse a scene file — or `text`, the scene's contents given directly (a sweep's
/// point, [`crate::sweep`]), with `file` naming it in errors — refusing a scene written for
/// another command.
pub(super) fn read(
    file: Option<&Path>,
    text: Option<&str>,
    motion: Motion,
) -> Result<RawScene, SceneError> {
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
                "\"{}\": expected a plain file name (no /, \\, control characters such as a \
                 newline or NUL, \".\" or \"..\"): it names the files in recordings/ and must not \
                 leave that folder",
                cap_echo(&name.escape_debug().to_string(), ECHO_LIMIT)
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
    let others = raw.tables();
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

pub(super) fn scene_name(raw: &RawScene, file: Option<&Path>, default: &str) -> String {
    raw.name
        .clone()
        .or_else(|| {
            file.and_then(|f| f.file_stem())
                .map(|s| s.to_string_lossy().into_owned())
        })
        .unwrap_or_else(|| default.to_string())
}
