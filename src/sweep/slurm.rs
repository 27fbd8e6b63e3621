//! A sweep as a Slurm array job: one task per shard (`sbatch --array=0-(N-1)`), each
//! running `sweep SPEC --shard I/N --resume` into its own file, and a merge job that
//! starts when every task succeeded (`--dependency=afterok`) and joins the shards. Slurm
//! stops a task at its time limit with SIGTERM (then SIGKILL): the task keeps the rows it
//! finished, so submitting the same script again completes the grid (docs/cluster.md).

use super::Shard;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What goes into the job scripts.
#[derive(Debug, Clone)]
pub struct Job {
    /// The `sweep` binary the tasks run (absolute).
    pub binary: PathBuf,
    /// The spec (absolute).
    pub spec: PathBuf,
    /// The merged table (absolute); shards and logs go beside it.
    pub out: PathBuf,
    /// The merged table's format (the shards are CSV, to resume).
    pub format: super::Format,
    /// Array tasks (shards).
    pub tasks: usize,
    /// CPUs per task; each task runs that many threads.
    pub cpus_per_task: usize,
    /// `--partition`, if given.
    pub partition: Option<String>,
    /// `--time` limit per task, if given (Slurm's format, e.g. `1:00:00`).
    pub time: Option<String>,
    /// `--mem` per task (and for the merge), if given (`4G`, `4000M`).
    pub mem: Option<String>,
    /// `--account` charged for both jobs, if given.
    pub account: Option<String>,
    /// `--qos` of both jobs, if given.
    pub qos: Option<String>,
    /// `--constraint` (node features) of the array tasks, if given.
    pub constraint: Option<String>,
    /// `--signal` of the array tasks ([`DEFAULT_SIGNAL`]; `None`: Slurm's own, SIGTERM at
    /// the limit itself).
    pub signal: Option<String>,
    /// Most array tasks running at once (`--array=0-N%M`), if given.
    pub max_running: Option<u32>,
    /// Other sbatch options for the array tasks, each `--name` or `--name=value`.
    pub extra: Vec<String>,
    /// The merge job's `--time` (none: the partition's default).
    pub merge_time: Option<String>,
    /// The merge job's `--partition` (none: the array's).
    pub merge_partition: Option<String>,
}

/// The array tasks' `--signal` unless told otherwise: SIGTERM to the task (the batch
/// shell, which `exec`s the sweep) 120 s before its time limit, so it stops cleanly,
/// keeping its rows for `--resume`, instead of being killed mid-row at the limit.
pub const DEFAULT_SIGNAL: &str = "B:TERM@120";

/// The options the scripts set themselves, refused in `--sbatch-option`.
const OWN_OPTIONS: &[&str] = &[
    "job-name",
    "output",
    "error",
    "array",
    "cpus-per-task",
    "partition",
    "time",
    "mem",
    "account",
    "qos",
    "constraint",
    "signal",
    "dependency",
    "wrap",
    "parsable",
];

fn echo(text: &str) -> String {
    crate::scene::cap_echo(&text.escape_debug().to_string(), crate::scene::ECHO_LIMIT)
}

/// Comma-separated names, each non-empty and of letters, digits, `_`, `-` and `.` only:
/// nothing a shell or an `#SBATCH` line could read as more than a name.
fn plain_names(text: &str) -> bool {
    text.split(',').all(|name| {
        !name.is_empty()
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
    })
}

/// Check a name-like value (`--account`, `--qos`): letters, digits, `_`, `-`, `.`,
/// comma-separated.
pub fn check_names(flag: &str, text: &str) -> Result<(), String> {
    if plain_names(text) {
        Ok(())
    } else {
        Err(format!(
            "{flag} {}: expected names of letters, digits, _, - and . (comma-separated)",
            echo(text)
        ))
    }
}

/// Check a `--mem` value: a whole number with an optional unit K, M, G or T (`4G`).
pub fn check_mem(text: &str) -> Result<(), String> {
    let digits = text.trim_end_matches(['K', 'M', 'G', 'T']);
    let ok = !digits.is_empty()
        && digits.len() <= 12
        && digits.chars().all(|c| c.is_ascii_digit())
        && text.len() - digits.len() <= 1;
    if ok {
        Ok(())
    } else {
        Err(format!(
            "--mem {}: expected a whole number with an optional unit K, M, G or T (e.g. 4G)",
            echo(text)
        ))
    }
}

/// Check a `--constraint` value: feature names joined by Slurm's operators
/// (`&`, `|`, `,`, `*N`, `[...]`, `(...)`, `!`).
pub fn check_constraint(text: &str) -> Result<(), String> {
    let ok = !text.is_empty()
        && text.chars().all(|c| {
            c.is_ascii_alphanumeric()
                || matches!(
                    c,
                    '_' | '-' | '.' | '&' | '|' | ',' | '*' | '[' | ']' | '(' | ')' | '!' | ':'
                )
        });
    if ok {
        Ok(())
    } else {
        Err(format!(
            "--constraint {}: expected node features (letters, digits, _ - . :) joined by & | , * [ ] ( ) !",
            echo(text)
        ))
    }
}

/// Check a `--signal` value: `[B:|R:|RB:]SIG[@SECONDS]`, SIG a signal's name or number.
pub fn check_signal(text: &str) -> Result<(), String> {
    let rest = ["RB:", "BR:", "B:", "R:"]
        .iter()
        .find_map(|p| text.strip_prefix(p))
        .unwrap_or(text);
    let (signal, seconds) = rest
        .split_once('@')
        .map_or((rest, None), |(a, b)| (a, Some(b)));
    let ok = !signal.is_empty()
        && signal.len() <= 12
        && signal.chars().all(|c| c.is_ascii_alphanumeric())
        && seconds
            .is_none_or(|s| !s.is_empty() && s.len() <= 5 && s.chars().all(|c| c.is_ascii_digit()));
    if ok {
        Ok(())
    } else {
        Err(format!(
            "--signal {}: expected [B:]SIGNAL[@SECONDS], e.g. {DEFAULT_SIGNAL}",
            echo(text)
        ))
    }
}

/// Check an `--sbatch-option`: `--name` or `--name=value`, the name of lowercase letters,
/// digits and `-`, not one the scripts set themselves, the value with no line break,
/// control character or `"`.
pub fn check_extra(text: &str) -> Result<(), String> {
    let (name, value) = text
        .split_once('=')
        .map_or((text, None), |(a, b)| (a, Some(b)));
    let Some(bare) = name.strip_prefix("--") else {
        return Err(format!(
            "--sbatch-option {}: expected a long sbatch option, --name or --name=value (e.g. --gres=gpu:1)",
            echo(text)
        ));
    };
    if bare.is_empty()
        || !bare
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
    {
        return Err(format!(
            "--sbatch-option {}: an option name is lowercase letters, digits and -",
            echo(text)
        ));
    }
    if OWN_OPTIONS.contains(&bare) {
        return Err(format!(
            "--sbatch-option {}: --{bare} is set by sweep slurm itself; use its own flag",
            echo(text)
        ));
    }
    if value.is_some_and(|v| v.contains(['"', '\\']) || v.chars().any(char::is_control)) {
        return Err(format!(
            "--sbatch-option {}: a value in a Slurm script cannot hold a line break, a control character, a \" or a \\",
            echo(text)
        ));
    }
    Ok(())
}

/// Check a `--partition` value: Slurm partition names, comma-separated, each of letters,
/// digits, `_`, `-` and `.` (a newline there once became a shell command in the script).
pub fn check_partition(text: &str) -> Result<(), String> {
    if plain_names(text) {
        Ok(())
    } else {
        Err(format!(
            "--partition {}: expected partition names of letters, digits, _, - and . (comma-separated)",
            echo(text)
        ))
    }
}

/// Check a `--time` value in one of Slurm's formats: `M`, `M:S`, `H:M:S`, `D-H`, `D-H:M`,
/// `D-H:M:S` (digits only), or `UNLIMITED`/`INFINITE`.
pub fn check_time(text: &str) -> Result<(), String> {
    let digits = |p: &str| !p.is_empty() && p.len() <= 9 && p.chars().all(|c| c.is_ascii_digit());
    let clock = |t: &str, most: usize| {
        let parts: Vec<&str> = t.split(':').collect();
        parts.len() <= most && parts.iter().all(|p| digits(p))
    };
    let ok = match text.split_once('-') {
        _ if matches!(text, "UNLIMITED" | "INFINITE") => true,
        Some((days, rest)) => digits(days) && clock(rest, 3),
        None => clock(text, 3),
    };
    if ok {
        Ok(())
    } else {
        Err(format!(
            "--time {}: expected a Slurm time limit: minutes, M:S, H:M:S, D-H, D-H:M or D-H:M:S (e.g. 1:00:00)",
            crate::scene::cap_echo(&text.escape_debug().to_string(), crate::scene::ECHO_LIMIT)
        ))
    }
}

/// Check that `path` can be written into a job script: an `#SBATCH` line takes it in
/// double quotes (so a space is kept), which cannot hold a line break or a `"`.
pub fn check_script_path(what: &str, path: &Path) -> Result<(), String> {
    let text = path.display().to_string();
    if text.contains(['\n', '\r', '"', '\0']) || text.chars().any(char::is_control) {
        return Err(format!(
            "{what} {}: a path in a Slurm script cannot hold a line break, a control character or a \"",
            crate::scene::cap_echo(&text.escape_debug().to_string(), crate::scene::ECHO_LIMIT)
        ));
    }
    Ok(())
}

/// A value in double quotes for an `#SBATCH` line (sbatch strips them; checked by
/// [`check_script_path`] to hold no `"` or line break).
fn directive_value(text: &str) -> String {
    format!("\"{text}\"")
}

/// Quote `text` for a POSIX shell.
fn quote(text: &str) -> String {
    format!("'{}'", text.replace('\'', r"'\''"))
}

fn path(p: &Path) -> String {
    quote(&p.display().to_string())
}

impl Job {
    fn stem(&self) -> String {
        self.out
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "sweep".into())
    }

    /// The shard files, in order.
    pub fn shards(&self) -> Vec<PathBuf> {
        (0..self.tasks)
            .map(|index| {
                Shard {
                    index,
                    count: self.tasks,
                }
                .output(&self.out)
            })
            .collect()
    }

    /// Check every value the scripts will hold (see [`check_partition`], [`check_time`],
    /// [`check_script_path`]), before anything is written.
    pub fn check(&self) -> Result<(), String> {
        if let Some(p) = &self.partition {
            check_partition(p)?;
        }
        if let Some(t) = &self.time {
            check_time(t)?;
        }
        if let Some(p) = &self.merge_partition {
            check_partition(p).map_err(|m| format!("--merge-{}", &m[2..]))?;
        }
        if let Some(t) = &self.merge_time {
            check_time(t).map_err(|m| format!("--merge-{}", &m[2..]))?;
        }
        if let Some(m) = &self.mem {
            check_mem(m)?;
        }
        if let Some(a) = &self.account {
            check_names("--account", a)?;
        }
        if let Some(q) = &self.qos {
            check_names("--qos", q)?;
        }
        if let Some(c) = &self.constraint {
            check_constraint(c)?;
        }
        if let Some(s) = &self.signal {
            check_signal(s)?;
        }
        for option in &self.extra {
            check_extra(option)?;
        }
        check_script_path("--out", &self.out)?;
        check_script_path("the spec", &self.spec)?;
        check_script_path("the sweep program", &self.binary)
    }

    /// The `#SBATCH` lines of the array job (`merge`: false) or of the merge job.
    fn directives(&self, name: &str, log: &str, merge: bool) -> String {
        let mut s = format!(
            "#SBATCH --job-name={}\n#SBATCH --output={}\n",
            directive_value(name),
            directive_value(log)
        );
        // Partition and time as before (checked to be plain words); the others quoted.
        let mut line = |option: &str, value: &Option<String>| {
            if let Some(v) = value {
                let v = if matches!(option, "partition" | "time") {
                    v.clone()
                } else {
                    directive_value(v)
                };
                s.push_str(&format!("#SBATCH --{option}={v}\n"));
            }
        };
        if merge {
            line(
                "partition",
                &self.merge_partition.clone().or(self.partition.clone()),
            );
            line("time", &self.merge_time);
        } else {
            line("partition", &self.partition);
            line("time", &self.time);
        }
        line("mem", &self.mem);
        line("account", &self.account);
        line("qos", &self.qos);
        if !merge {
            line("constraint", &self.constraint);
            line("signal", &self.signal);
            for option in &self.extra {
                match option.split_once('=') {
                    Some((name, value)) => {
                        s.push_str(&format!("#SBATCH {name}={}\n", directive_value(value)))
                    }
                    None => s.push_str(&format!("#SBATCH {option}\n")),
                }
            }
        }
        s
    }

    /// The array job's script.
    pub fn array_script(&self) -> String {
        let dir = self.out.parent().unwrap_or(Path::new("/"));
        let stem = self.stem();
        let mut s = String::from(
            "#!/bin/bash\n# webdyn sweep: one array task per shard (written by `sweep slurm`).\n",
        );
        s.push_str(
            &self.directives(
                &format!("webdyn-{stem}"),
                &dir.join(format!("{stem}.slurm-%A_%a.log"))
                    .display()
                    .to_string(),
                false,
            ),
        );
        s.push_str(&format!(
            "#SBATCH --array=0-{}{}\n#SBATCH --cpus-per-task={}\n",
            self.tasks - 1,
            self.max_running.map_or(String::new(), |m| format!("%{m}")),
            self.cpus_per_task
        ));
        s.push_str(&format!(
            "# --resume: a resubmitted task continues after the rows it already wrote.\n\
             exec {} {} --shard \"${{SLURM_ARRAY_TASK_ID}}/{}\" --resume --threads {} \\\n  --out {}\"${{SLURM_ARRAY_TASK_ID}}-of-{}.csv\"\n",
            path(&self.binary),
            path(&self.spec),
            self.tasks,
            self.cpus_per_task,
            quote(&dir.join(format!("{stem}.shard-")).display().to_string()),
            self.tasks
        ));
        s
    }

    /// The merge job's script.
    pub fn merge_script(&self) -> String {
        let dir = self.out.parent().unwrap_or(Path::new("/"));
        let stem = self.stem();
        let mut s = String::from(
            "#!/bin/bash\n# webdyn sweep: join the shards once every array task succeeded.\n",
        );
        s.push_str(
            &self.directives(
                &format!("webdyn-{stem}-merge"),
                &dir.join(format!("{stem}.slurm-merge-%j.log"))
                    .display()
                    .to_string(),
                true,
            ),
        );
        let shards: Vec<String> = self.shards().iter().map(|p| path(p)).collect();
        s.push_str(&format!(
            "exec {} merge --spec {}{} {} \\\n  {}\n",
            path(&self.binary),
            path(&self.spec),
            match self.format {
                super::Format::Csv => "",
                super::Format::Parquet => " --format parquet",
            },
            path(&self.out),
            shards.join(" \\\n  ")
        ));
        s
    }

    /// Where the scripts are written: beside the output.
    pub fn script_paths(&self) -> (PathBuf, PathBuf) {
        let stem = self.stem();
        (
            self.out.with_file_name(format!("{stem}.sbatch")),
            self.out.with_file_name(format!("{stem}.merge.sbatch")),
        )
    }

    /// Write both scripts; returns their paths. Call [`Job::check`] first.
    pub fn write(&self) -> std::io::Result<(PathBuf, PathBuf)> {
        let (array, merge) = self.script_paths();
        for (p, text) in [(&array, self.array_script()), (&merge, self.merge_script())] {
            let mut file = crate::record::AtomicFile::create(p)?;
            std::io::Write::write_all(file.writer(), text.as_bytes())?;
            file.commit()?;
        }
        Ok((array, merge))
    }
}

/// Submit `script` with `sbatch --parsable` and the extra `args`; returns the job id.
pub fn submit(script: &Path, args: &[String]) -> Result<String, String> {
    let output = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .arg(script)
        .output()
        .map_err(|e| format!("cannot run sbatch: {e} (is Slurm installed and on PATH?)"))?;
    if !output.status.success() {
        return Err(format!(
            "sbatch {} failed ({}): {}",
            script.display(),
            output.status,
            String::from_utf8_lossy(&output.stderr).trim()
        ));
    }
    // --parsable prints "ID" or "ID;CLUSTER".
    let text = String::from_utf8_lossy(&output.stdout);
    let id = text.trim().split(';').next().unwrap_or("").to_string();
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        return Err(format!("sbatch printed no job id: {}", text.trim()));
    }
    Ok(id)
}
