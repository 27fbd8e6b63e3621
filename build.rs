//! Embeds what `--version` prints beyond the crate's version: the git commit the program
//! was built from (`WEBDYN_GIT_COMMIT`: `git rev-parse`, `-dirty` with uncommitted
//! changes; or the variable as set in the build's environment, which wins — for a tarball,
//! and for development worktrees that would otherwise rebuild everything on each commit;
//! else `unknown`) and the Rerun version its recordings are written with, which a viewer must
//! match (`WEBDYN_RERUN_VERSION`, from Cargo.lock).

use std::path::Path;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// The version of package `name` in Cargo.lock (`name = "…"` then `version = "…"`).
fn locked_version(lock: &str, name: &str) -> Option<String> {
    let mut lines = lock.lines();
    while let Some(line) = lines.next() {
        if line.trim() == format!("name = \"{name}\"") {
            let version = lines.next()?.trim().strip_prefix("version = \"")?;
            return Some(version.trim_end_matches('"').to_string());
        }
    }
    None
}

fn main() {
    println!("cargo:rerun-if-env-changed=WEBDYN_GIT_COMMIT");
    // A commit given in the environment wins and stops the watch on `.git`: the embedded
    // commit reaches the whole library, so watching HEAD rebuilds every target on every
    // commit (minutes here). Development worktrees set it to a fixed word; CI and
    // releases leave it unset and get the real commit.
    let commit = match std::env::var("WEBDYN_GIT_COMMIT") {
        Ok(given) if !given.is_empty() => given,
        _ => {
            // Rebuilt when HEAD moves (a commit, a checkout) or the index changes.
            for path in ["HEAD", "index"] {
                if let Some(p) = git(&["rev-parse", "--git-path", path]) {
                    println!("cargo:rerun-if-changed={p}");
                }
            }
            if let Some(head) = git(&["symbolic-ref", "-q", "HEAD"])
                && let Some(p) = git(&["rev-parse", "--git-path", &head])
            {
                println!("cargo:rerun-if-changed={p}");
            }
            git(&["rev-parse", "--short=12", "HEAD"])
                .map(|c| {
                    let dirty = git(&["status", "--porcelain", "--untracked-files=no"])
                        .is_some_and(|s| !s.is_empty());
                    if dirty { format!("{c}-dirty") } else { c }
                })
                .unwrap_or_else(|| "unknown".into())
        }
    };
    println!("cargo:rustc-env=WEBDYN_GIT_COMMIT={commit}");
    let lock = Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.lock");
    println!("cargo:rerun-if-changed={}", lock.display());
    let rerun = std::fs::read_to_string(&lock)
        .ok()
        .and_then(|text| locked_version(&text, "rerun"))
        .unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=WEBDYN_RERUN_VERSION={rerun}");
}
