//! The small things a command-line user expects (issue 22, item 6): an output folder that
//! does not exist is a typo, refused, not made. Each test fails on the behaviour the issue
//! reported.

use std::path::Path;
use std::process::{Command, Output, Stdio};

fn run_in(dir: &Path, exe: &str, args: &[&str]) -> Output {
    Command::new(exe)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .unwrap()
}

/// Before: `whirl --csv /typo/dir/x.csv` made `/typo/dir` and wrote there. Now an output
/// path given on the command line whose folder is missing is refused (exit 2, the folder
/// named), nothing made; the default `recordings/` folder is still made when missing.
#[test]
fn a_missing_output_folder_is_refused_not_made() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let whirl = env!("CARGO_BIN_EXE_whirl");
    let sweep = env!("CARGO_BIN_EXE_sweep");
    let spec = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/slurm/small.toml");
    let spec = spec.to_str().unwrap();
    for (exe, args) in [
        (
            whirl,
            vec!["--t-end", "0.1", "--no-record", "--csv", "typo/dir/x.csv"],
        ),
        (whirl, vec!["--t-end", "0.1", "--rrd", "typo/dir/x.rrd"]),
        (whirl, vec!["--t-end", "0.1", "--mcap", "typo/dir/x.mcap"]),
        (sweep, vec![spec, "--out", "typo/dir/x.csv"]),
        (sweep, vec!["merge", "typo/dir/x.csv", "a.csv"]),
        (
            sweep,
            vec!["slurm", spec, "--tasks", "2", "--out", "typo/dir/x.csv"],
        ),
    ] {
        let o = run_in(d, exe, &args);
        let text = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {text}");
        assert!(
            text.contains("typo/dir") && text.contains("does not exist"),
            "{args:?}: {text}"
        );
        assert!(!d.join("typo").exists(), "{args:?} made the folder");
    }
    // The default folder is made.
    let o = run_in(d, whirl, &["--t-end", "0.1", "--solver", "ode"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(d.join("recordings").is_dir());
}

/// Before: `--version` printed `whirl 0.1.0`, with neither the commit nor the Rerun version
/// the viewer must match. Now both, from the build (build.rs): the commit as git names it
/// (`-dirty` with uncommitted changes), the Rerun version as Cargo.lock locks it.
#[test]
fn the_version_names_the_commit_and_the_rerun_version() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let lock = std::fs::read_to_string(root.join("Cargo.lock")).unwrap();
    let at = lock.find("name = \"rerun\"\nversion = \"").unwrap()
        + "name = \"rerun\"\nversion = \"".len();
    let rerun = &lock[at..at + lock[at..].find('"').unwrap()];
    // A commit given to the build in the environment wins over git's (build.rs).
    let given = std::env::var("WEBDYN_GIT_COMMIT")
        .ok()
        .filter(|c| !c.is_empty());
    let commit = given.or_else(|| {
        Command::new("git")
            .args(["rev-parse", "--short=12", "HEAD"])
            .current_dir(root)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    });
    for exe in [
        env!("CARGO_BIN_EXE_whirl"),
        env!("CARGO_BIN_EXE_shake"),
        env!("CARGO_BIN_EXE_vibrate"),
        env!("CARGO_BIN_EXE_web3d"),
        env!("CARGO_BIN_EXE_sweep"),
        env!("CARGO_BIN_EXE_report"),
    ] {
        let o = run_in(root, exe, &["--version"]);
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success(), "{exe}: {text}");
        assert!(text.contains(env!("CARGO_PKG_VERSION")), "{text}");
        assert!(text.contains(&format!("Rerun viewer {rerun}")), "{text}");
        match &commit {
            Some(c) => assert!(text.contains(&format!("commit {c}")), "{text} lacks {c}"),
            None => assert!(text.contains("commit "), "{text}"),
        }
    }
}

/// Before: no shell completions or man pages. Now every program prints them from its clap
/// definitions: `--completions SHELL`, `--man`.
#[test]
fn completions_and_man_pages_come_from_the_flags() {
    let dir = tempfile::tempdir().unwrap();
    for (name, exe, flag) in [
        ("whirl", env!("CARGO_BIN_EXE_whirl"), "--t-end"),
        ("shake", env!("CARGO_BIN_EXE_shake"), "--large"),
        ("vibrate", env!("CARGO_BIN_EXE_vibrate"), "--strings"),
        ("web3d", env!("CARGO_BIN_EXE_web3d"), "--strategy"),
        ("sweep", env!("CARGO_BIN_EXE_sweep"), "--resume"),
        ("report", env!("CARGO_BIN_EXE_report"), "--quick"),
    ] {
        for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
            let o = run_in(dir.path(), exe, &["--completions", shell]);
            let text = String::from_utf8_lossy(&o.stdout);
            assert!(o.status.success(), "{name} {shell}");
            assert!(
                text.contains(name) && text.contains(flag.trim_start_matches('-')),
                "{name} {shell}: {text}"
            );
        }
        let o = run_in(dir.path(), exe, &["--man"]);
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success());
        assert!(
            text.contains(".TH") && text.contains(flag.replace('-', "\\-").as_str()),
            "{name}: {text}"
        );
        let o = run_in(dir.path(), exe, &["--completions", "tcsh"]);
        assert_eq!(o.status.code(), Some(2), "{name}");
    }
    assert!(
        std::fs::read_dir(dir.path()).unwrap().next().is_none(),
        "a file was written"
    );
}

/// Before: a long run on a terminal showed nothing until its end (a 37 s engine run was
/// silent). Now a bar with the simulated time and an ETA is drawn on the terminal (here a
/// pseudo-terminal from `script`) once the run has taken a second, and cleared at its end;
/// off a terminal there is no bar (the log line of tests/bounded_work.rs instead).
#[test]
fn a_long_run_on_a_terminal_draws_a_bar() {
    let have_script = Command::new("script").arg("--version").output().is_ok();
    if !have_script {
        eprintln!("SKIP: no `script` (util-linux) to give the run a terminal");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let whirl = env!("CARGO_BIN_EXE_whirl");
    let command = format!("{whirl} --solver engine --t-end 400 --sample-dt 0.01 --no-record");
    let o = run_in(dir.path(), "script", &["-qec", &command, "/dev/null"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{text}");
    assert!(
        text.contains("whirl [") && text.contains("of 400 s simulated") && text.contains("ETA"),
        "no bar: {text}"
    );
    // Off a terminal: no bar.
    let o = run_in(
        dir.path(),
        whirl,
        &[
            "--solver",
            "engine",
            "--t-end",
            "100",
            "--sample-dt",
            "0.01",
            "--no-record",
        ],
    );
    assert!(!String::from_utf8_lossy(&o.stderr).contains("whirl ["));
}
