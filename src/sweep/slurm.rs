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
    /// The merged CSV (absolute); shards and logs go beside it.
    pub out: PathBuf,
    /// Array tasks (shards).
    pub tasks: usize,
    /// CPUs per task; each task runs that many threads.
    pub cpus_per_task: usize,
    /// `--partition`, if given.
    pub partition: Option<String>,
    /// `--time` limit per task, if given (Slurm's format, e.g. `1:00:00`).
    pub time: Option<String>,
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

    fn directives(&self, name: &str, log: &str) -> String {
        let mut s = format!("#SBATCH --job-name={name}\n#SBATCH --output={log}\n");
        if let Some(p) = &self.partition {
            s.push_str(&format!("#SBATCH --partition={p}\n"));
        }
        if let Some(t) = &self.time {
            s.push_str(&format!("#SBATCH --time={t}\n"));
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
            ),
        );
        s.push_str(&format!(
            "#SBATCH --array=0-{}\n#SBATCH --cpus-per-task={}\n",
            self.tasks - 1,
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
            ),
        );
        let shards: Vec<String> = self.shards().iter().map(|p| path(p)).collect();
        s.push_str(&format!(
            "exec {} merge {} \\\n  {}\n",
            path(&self.binary),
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

    /// Write both scripts; returns their paths.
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
