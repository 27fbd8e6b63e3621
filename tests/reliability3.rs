//! Reliability, third pass (issue 23, docs/reliability.md): outputs that never destroy
//! inputs or a user's files, sweeps that know their own rows, refused names and values.
//! Each test fails on the behaviour the issue reported.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn exe(name: &str) -> &'static str {
    match name {
        "shake" => env!("CARGO_BIN_EXE_shake"),
        "whirl" => env!("CARGO_BIN_EXE_whirl"),
        "web3d" => env!("CARGO_BIN_EXE_web3d"),
        "network" => env!("CARGO_BIN_EXE_network"),
        "sweep" => env!("CARGO_BIN_EXE_sweep"),
        "report" => env!("CARGO_BIN_EXE_report"),
        _ => env!("CARGO_BIN_EXE_vibrate"),
    }
}

/// Run `name` with `args` in `dir`; stdout is dropped, stderr kept.
fn run_in(dir: &Path, name: &str, args: &[&str]) -> Output {
    Command::new(exe(name))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .output()
        .unwrap()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// Every file under `dir` (relative paths, sorted), for "nothing else was touched".
fn tree(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().display().to_string();
                out.push((rel, std::fs::read(&p).unwrap_or_default()));
            }
        }
    }
    out.sort();
    out
}

fn assert_refused(output: &Output, needles: &[&str]) {
    let text = stderr(output);
    assert_eq!(output.status.code(), Some(2), "stderr: {text}");
    assert!(!text.contains("panicked"), "{text}");
    for needle in needles {
        assert!(text.contains(needle), "stderr lacks {needle:?}: {text}");
    }
}

/// Defect 1: `report --out .` in a folder holding an earlier report and a user's notes
/// deleted the whole folder. Now the current folder is refused, and so is a report folder
/// holding a file the report does not write; nothing is touched either way.
#[test]
fn report_never_deletes_a_folder_it_did_not_write() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("README.md"),
        "# Reproduction report\n\nold\n",
    )
    .unwrap();
    std::fs::write(dir.path().join("notes.txt"), "my notes\n").unwrap();
    let before = tree(dir.path());
    let out = run_in(dir.path(), "report", &["--quick", "--out", "."]);
    assert_refused(&out, &["current folder"]);
    assert_eq!(tree(dir.path()), before);

    let report = dir.path().join("report");
    std::fs::create_dir(&report).unwrap();
    std::fs::write(report.join("README.md"), "# Reproduction report\n\nold\n").unwrap();
    std::fs::write(report.join("fig2.png"), "png").unwrap();
    std::fs::write(report.join("notes.md"), "my notes\n").unwrap();
    let before = tree(dir.path());
    for out_arg in ["report", "report/.", "report/../report"] {
        let out = run_in(dir.path(), "report", &["--quick", "--out", out_arg]);
        assert_refused(&out, &["notes.md", "does not write"]);
        assert_eq!(tree(dir.path()), before, "--out {out_arg}");
    }
}

/// A small whirl scene, 0.2 s.
const WHIRL: &str = "motion = \"whirl\"\nname = \"tiny\"\n[run]\nt_end = 0.2\n";

/// A two-axis whirl sweep of 6 points, 0.2 s each, on `scene` (a file beside it) if given.
fn sweep_spec(dir: &Path, name: &str, scene: Option<&str>, omega_to: f64) -> PathBuf {
    let scene_line = scene.map_or(String::new(), |s| format!("scene = \"{s}\"\n"));
    let path = dir.join(name);
    std::fs::write(
        &path,
        format!(
            "motion = \"whirl\"\n{scene_line}solver = \"ode\"\noutcomes = [\"z_max_m\", \"ode_steps\"]\n\
             [base.run]\nt_end = 0.2\n[base.whirl]\ninitial = [0.04, 0.01, 0.01, 0.05]\n\
             [axes]\n\"whirl.omega\" = {{ from = 5, to = {omega_to}, n = 3 }}\n\"whirl.initial[1]\" = [0.01, 2.0]\n"
        ),
    )
    .unwrap();
    path
}

/// Defect 2: an output that is one of the run's inputs replaced it. Refused with exit 2,
/// the input untouched: the same name, a symlink to it and a hard link, for --csv, --rrd
/// and --mcap; a sweep's --out equal to its spec or its base scene (even with --force);
/// a merge's OUT equal to a shard.
#[test]
fn an_output_that_is_an_input_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("s.toml"), WHIRL).unwrap();
    std::os::unix::fs::symlink("s.toml", d.join("link.csv")).unwrap();
    std::fs::hard_link(d.join("s.toml"), d.join("hard.csv")).unwrap();
    for (flag, target) in [
        ("--csv", "s.toml"),
        ("--csv", "./s.toml"),
        ("--csv", "link.csv"),
        ("--csv", "hard.csv"),
        ("--rrd", "s.toml"),
        ("--mcap", "link.csv"),
    ] {
        let mut args = vec!["--scene", "s.toml", "--solver", "ode", flag, target];
        if flag == "--csv" {
            args.push("--no-record");
        }
        let out = run_in(d, "whirl", &args);
        assert_refused(&out, &[flag, "same file as --scene"]);
        assert_eq!(std::fs::read_to_string(d.join("s.toml")).unwrap(), WHIRL);
    }

    std::fs::write(d.join("base.toml"), WHIRL).unwrap();
    let spec = sweep_spec(d, "spec.toml", Some("base.toml"), 6.0);
    let spec_text = std::fs::read_to_string(&spec).unwrap();
    for (target, what) in [("spec.toml", "the spec"), ("base.toml", "the spec's scene")] {
        let out = run_in(d, "sweep", &["spec.toml", "--out", target, "--force"]);
        assert_refused(&out, &[what]);
        assert_eq!(std::fs::read_to_string(&spec).unwrap(), spec_text);
        assert_eq!(std::fs::read_to_string(d.join("base.toml")).unwrap(), WHIRL);
    }
    let out = run_in(d, "sweep", &["spec.toml", "--out", "a.csv"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let shard = std::fs::read(d.join("a.csv")).unwrap();
    let out = run_in(d, "sweep", &["merge", "a.csv", "a.csv"]);
    assert_refused(&out, &["the shard"]);
    assert_eq!(std::fs::read(d.join("a.csv")).unwrap(), shard);
}

/// A whirl sweep whose points each take seconds (10⁵ s of ODE), for runs that are still
/// going when a second run or a signal comes.
fn long_spec(dir: &Path) -> PathBuf {
    let path = dir.join("long.toml");
    std::fs::write(
        &path,
        "motion = \"whirl\"\noutcomes = [\"z_max_m\"]\n[base.run]\nt_end = 100000.0\nsample_dt = 0.5\n\
         [axes]\n\"whirl.omega\" = [5.0, 6.0, 7.0]\n",
    )
    .unwrap();
    path
}

fn kill(pid: u32, signal: &str) {
    let status = Command::new("kill")
        .args([signal, &pid.to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

/// Wait at most `limit` for `child`; kill it if it is still running then (`None`).
fn wait_bounded(child: &mut std::process::Child, limit: std::time::Duration) -> Option<i32> {
    let started = std::time::Instant::now();
    while started.elapsed() < limit {
        if let Some(status) = child.try_wait().unwrap() {
            return status.code();
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let _ = child.kill();
    let _ = child.wait();
    None
}

/// Defect 3: two sweeps writing the same --out at once both ran and interleaved their
/// rows. The second is refused at once (exit 2, a message naming the lock) whatever it
/// asks — a new file, --resume or --force — and the first's file is left to it.
#[test]
fn a_second_sweep_writing_the_same_output_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    long_spec(d);
    sweep_spec(d, "small.toml", None, 6.0);
    let mut first = Command::new(exe("sweep"))
        .args(["long.toml", "--out", "out.csv", "--threads", "1"])
        .current_dir(d)
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while !d.join("out.csv").exists() && started.elapsed().as_secs() < 20 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    std::thread::sleep(std::time::Duration::from_millis(200));
    let header = std::fs::read(d.join("out.csv")).unwrap();
    for extra in [&["--resume"][..], &["--force"], &[]] {
        for spec in ["long.toml", "small.toml"] {
            let mut args = vec![spec, "--out", "out.csv"];
            args.extend_from_slice(extra);
            let mut second = Command::new(exe("sweep"))
                .args(&args)
                .current_dir(d)
                .stderr(Stdio::piped())
                .spawn()
                .unwrap();
            let code = wait_bounded(&mut second, std::time::Duration::from_secs(20));
            let mut text = String::new();
            std::io::Read::read_to_string(&mut second.stderr.take().unwrap(), &mut text).unwrap();
            assert_eq!(code, Some(2), "{args:?}: {text}");
            if !extra.is_empty() {
                assert!(
                    text.contains("another sweep is writing it"),
                    "{args:?}: {text}"
                );
            }
            assert_eq!(
                std::fs::read(d.join("out.csv")).unwrap(),
                header,
                "{args:?}"
            );
        }
    }
    assert!(
        first.try_wait().unwrap().is_none(),
        "the first run is still going"
    );
    kill(first.id(), "-TERM");
    assert_eq!(first.wait().unwrap().code(), Some(1));
}

/// Defect 4: --force truncated a finished table before its first new row, so a run
/// stopped before that row (here by SIGTERM) left a header-only file. The old table is
/// now kept until the new one has its header and first row, with no temporary file left.
#[test]
fn force_keeps_the_old_table_until_the_first_new_row() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    long_spec(d);
    sweep_spec(d, "small.toml", None, 6.0);
    let out = run_in(d, "sweep", &["small.toml", "--out", "out.csv"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let old = std::fs::read(d.join("out.csv")).unwrap();
    let old_meta = std::fs::read(d.join("out.csv.meta.json")).unwrap();
    let child = Command::new(exe("sweep"))
        .args(["long.toml", "--out", "out.csv", "--force", "--threads", "1"])
        .current_dir(d)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    kill(child.id(), "-TERM");
    let output = child.wait_with_output().unwrap();
    let text = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{text}");
    assert_eq!(std::fs::read(d.join("out.csv")).unwrap(), old, "{text}");
    assert_eq!(
        std::fs::read(d.join("out.csv.meta.json")).unwrap(),
        old_meta,
        "the old table's sidecar is kept with it"
    );
    assert!(text.contains("old table is kept"), "{text}");
    let mut names: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["long.toml", "out.csv", "out.csv.meta.json", "small.toml"]
    );
    // A --force run that gets its rows replaces the table.
    let out = run_in(d, "sweep", &["small.toml", "--out", "out.csv", "--force"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(std::fs::read(d.join("out.csv")).unwrap(), old);
}

/// The rows of a sweep CSV (lines after the column row).
fn rows_of(text: &str) -> Vec<String> {
    let mut lines = text.lines().skip_while(|l| l.starts_with('#'));
    lines.next();
    lines.map(str::to_string).collect()
}

/// The header of a sweep CSV (its column row, with its line break).
fn header_of(text: &str) -> String {
    text.split_inclusive('\n').take(1).collect()
}

/// Defect 5: --resume kept a CSV another spec wrote (a different base value under the
/// same name) and edited rows. The header now carries the spec's digest, and every kept
/// row's cells, status and axis values are checked against its point.
#[test]
fn resume_refuses_a_foreign_spec_and_edited_rows() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = sweep_spec(d, "s.toml", None, 6.0);
    let out = run_in(d, "sweep", &["s.toml", "--out", "a.csv"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let full = std::fs::read_to_string(d.join("a.csv")).unwrap();
    let (header, rows) = (header_of(&full), rows_of(&full));
    assert_eq!(rows.len(), 6);

    // Another base value: the same file name, columns and point count.
    let text = std::fs::read_to_string(&spec).unwrap();
    std::fs::write(&spec, text.replace("t_end = 0.2", "t_end = 0.3")).unwrap();
    let out = run_in(d, "sweep", &["s.toml", "--out", "a.csv", "--resume"]);
    assert_refused(&out, &["a.csv", "another spec"]);
    assert_eq!(std::fs::read_to_string(d.join("a.csv")).unwrap(), full);
    std::fs::write(&spec, &text).unwrap();

    // Edited rows: a cut row, an axis value that is not its point's, a status.
    let cells0: Vec<&str> = rows[1].split(',').collect();
    let edits = [
        format!("{},{},{},ok,GARBAGE", cells0[0], cells0[1], cells0[2]),
        rows[1].replacen(&format!(",{},", cells0[1]), ",7,", 1),
        rows[1].replace(",ok,", ",maybe,"),
    ];
    std::fs::copy(d.join("a.csv.meta.json"), d.join("c.csv.meta.json")).unwrap();
    for edit in edits {
        let cut = format!("{header}{}\n{edit}\n", rows[0]);
        std::fs::write(d.join("c.csv"), &cut).unwrap();
        let out = run_in(d, "sweep", &["s.toml", "--out", "c.csv", "--resume"]);
        assert_refused(&out, &["c.csv", "point 1"]);
        assert_eq!(std::fs::read_to_string(d.join("c.csv")).unwrap(), cut);
    }

    // The digest is of the normalised spec: with only spacing and comments changed, the
    // spec still resumes its own file.
    let sidecar = std::fs::read_to_string(d.join("a.csv.meta.json")).unwrap();
    assert!(sidecar.contains("\"spec_digest\": \""), "{sidecar}");
    std::fs::write(d.join("b.csv.meta.json"), &sidecar).unwrap();
    std::fs::write(
        &spec,
        format!("# a comment\n\n{}", text.replace(" = ", "=")),
    )
    .unwrap();
    std::fs::write(d.join("b.csv"), format!("{header}{}\n", rows[0])).unwrap();
    let out = run_in(d, "sweep", &["s.toml", "--out", "b.csv", "--resume"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(std::fs::read_to_string(d.join("b.csv")).unwrap(), full);
}

/// Defect 6: `sweep merge` joined shards of different specs sharing a header, and rows
/// whose axis values were not their point's. Different digests are refused; with --spec
/// every row is checked against its point; without it, cells and status still are.
#[test]
fn merge_refuses_foreign_shards_and_edited_rows() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("other")).unwrap();
    sweep_spec(d, "s.toml", None, 6.0);
    let other = sweep_spec(&d.join("other"), "s.toml", None, 6.0);
    let text = std::fs::read_to_string(&other).unwrap();
    std::fs::write(&other, text.replace("t_end = 0.2", "t_end = 0.3")).unwrap();
    for (spec, shard, out) in [
        ("s.toml", "0/2", "a0.csv"),
        ("s.toml", "1/2", "a1.csv"),
        ("other/s.toml", "1/2", "b1.csv"),
    ] {
        let o = run_in(d, "sweep", &[spec, "--shard", shard, "--out", out]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let o = run_in(d, "sweep", &["merge", "m.csv", "a0.csv", "b1.csv"]);
    assert_refused(&o, &["different specs"]);
    assert!(!d.join("m.csv").exists());
    let o = run_in(
        d,
        "sweep",
        &[
            "merge",
            "m.csv",
            "a0.csv",
            "a1.csv",
            "--spec",
            "other/s.toml",
        ],
    );
    assert_refused(&o, &["another spec"]);
    assert!(!d.join("m.csv").exists());
    let o = run_in(
        d,
        "sweep",
        &["merge", "m.csv", "a0.csv", "a1.csv", "--spec", "s.toml"],
    );
    assert!(o.status.success(), "{}", stderr(&o));

    // An axis value edited in a shard: refused with --spec.
    let shard = std::fs::read_to_string(d.join("a1.csv")).unwrap();
    let row = rows_of(&shard)[0].clone();
    let omega = row.split(',').nth(1).unwrap().to_string();
    let edited = shard.replacen(&row, &row.replacen(&format!(",{omega},"), ",9,", 1), 1);
    std::fs::write(d.join("e1.csv"), &edited).unwrap();
    for copy in ["e1", "g1"] {
        std::fs::copy(
            d.join("a1.csv.meta.json"),
            d.join(format!("{copy}.csv.meta.json")),
        )
        .unwrap();
    }
    let o = run_in(
        d,
        "sweep",
        &["merge", "n.csv", "a0.csv", "e1.csv", "--spec", "s.toml"],
    );
    assert_refused(&o, &["e1.csv", "whirl.omega"]);
    // A row cut to `ok,GARBAGE`: refused without the spec too.
    let cells: Vec<&str> = row.split(',').collect();
    let garbage = format!("{},{},{},ok,GARBAGE", cells[0], cells[1], cells[2]);
    std::fs::write(d.join("g1.csv"), shard.replacen(&row, &garbage, 1)).unwrap();
    let o = run_in(d, "sweep", &["merge", "n.csv", "a0.csv", "g1.csv"]);
    assert_refused(&o, &["g1.csv", "cells"]);
    assert!(!d.join("n.csv").exists());
}

/// Defect 7: an axis over a whole array and one over its element were both accepted;
/// the element overwrote the array and differently labelled rows were the same scene.
#[test]
fn overlapping_axes_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = "motion = \"whirl\"\noutcomes = [\"z_max_m\"]\n[base.run]\nt_end = 0.2\n\
                [base.whirl]\ninitial = [0.04, 0.01, 0.01, 0.05]\n[axes]\n";
    for axes in [
        "\"whirl.initial\" = [[0.04, 0.01, 0.01, 0.05], [0.03, 0.01, 0.01, 0.05]]\n\"whirl.initial[0]\" = [0.02, 0.05]\n",
        "\"whirl.initial[1]\" = [0.02, 0.05]\n\"whirl.initial[01]\" = [0.03]\n",
    ] {
        std::fs::write(d.join("o.toml"), format!("{base}{axes}")).unwrap();
        let o = run_in(d, "sweep", &["o.toml", "--out", "o.csv"]);
        assert_refused(&o, &["o.toml", "overlaps the axis"]);
        assert!(!d.join("o.csv").exists());
    }
}

/// Defect 8: `--csv DIR` (and `--csv .`) with the default `--solver both` wrote
/// `DIR-ode.csv` beside the folder (`./-ode.csv`); it is refused as with one solver.
#[test]
fn a_folder_as_csv_is_refused_with_both_solvers() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("out")).unwrap();
    for target in ["out", ".", "out/.", "out/.."] {
        let o = run_in(
            d,
            "whirl",
            &["--t-end", "0.1", "--csv", target, "--no-record"],
        );
        assert_refused(&o, &["--csv", "folder"]);
        let mut names: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["out"], "--csv {target}");
        assert_eq!(std::fs::read_dir(d.join("out")).unwrap().count(), 0);
    }
}

/// Defect 21: a 0-byte or header-cut sweep CSV (a full disk, a kill between create and
/// header) blocked --resume for good. It is treated as empty: --resume (and a plain run)
/// writes the whole table.
#[test]
fn an_unstarted_sweep_csv_is_treated_as_empty() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    sweep_spec(d, "s.toml", None, 6.0);
    let o = run_in(d, "sweep", &["s.toml", "--out", "full.csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let full = std::fs::read(d.join("full.csv")).unwrap();
    // Cut inside the column row (the CSV's first line).
    let header_cut = &full[..full.iter().position(|&b| b == b'\n').unwrap() / 2];
    for (start, extra) in [
        (&b""[..], &["--resume"][..]),
        (header_cut, &["--resume"]),
        (&b""[..], &[]),
        (header_cut, &[]),
    ] {
        std::fs::write(d.join("r.csv"), start).unwrap();
        let mut args = vec!["s.toml", "--out", "r.csv"];
        args.extend_from_slice(extra);
        let o = run_in(d, "sweep", &args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        assert_eq!(std::fs::read(d.join("r.csv")).unwrap(), full, "{args:?}");
    }
}

/// Defect 25: a scene name with control characters (a newline, BEL) became a file name.
#[test]
fn scene_names_with_control_characters_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for name in ["a\\nb", "bell\\u0007 -rf", "tab\\there", "del\\u007f"] {
        std::fs::write(
            d.join("c.toml"),
            format!("motion = \"whirl\"\nname = \"{name}\"\n[run]\nt_end = 0.1\n"),
        )
        .unwrap();
        let o = run_in(d, "whirl", &["--scene", "c.toml"]);
        assert_refused(&o, &["c.toml", "name", "control characters"]);
        assert!(!d.join("recordings").exists(), "{name}");
    }
}

/// The flags of `program` (with `sub`commands) as its --help lists them.
fn help_flags(program: &str, sub: &[&str]) -> Vec<String> {
    let mut args: Vec<&str> = sub.to_vec();
    args.push("--help");
    let out = Command::new(exe(program)).args(&args).output().unwrap();
    assert!(out.status.success(), "{program} {args:?}");
    flags_in(&String::from_utf8_lossy(&out.stdout))
}

/// Every `--flag` in `text`.
fn flags_in(text: &str) -> Vec<String> {
    let bytes = text.as_bytes();
    let mut flags = Vec::new();
    let mut i = 0;
    while let Some(at) = text[i..].find("--") {
        let start = i + at;
        let mut end = start + 2;
        while end < bytes.len() && (bytes[end].is_ascii_alphanumeric() || bytes[end] == b'-') {
            end += 1;
        }
        let before_ok = start == 0 || !bytes[start - 1].is_ascii_alphanumeric();
        if before_ok && end > start + 2 && bytes[start + 2].is_ascii_lowercase() {
            flags.push(text[start..end].trim_end_matches('-').to_string());
        }
        i = end.max(start + 2);
    }
    flags
}

/// Defect 26: the README documented `report` flags that do not exist. Every flag the
/// README shows, section by section, is one the commands of that section accept (cargo's
/// and sbatch's own flags aside); the benchmarks' section is the bench harnesses'.
#[test]
fn every_flag_the_readme_shows_exists() {
    let readme = std::fs::read_to_string(repo("README.md")).unwrap();
    let cargo = [
        "--release",
        "--bin",
        "--bench",
        "--example",
        "--test",
        "--lib",
        "--all-targets",
        "--locked",
    ];
    // Every program prints its completions and man page, outside clap's flags (the help
    // does not list them; tests/cli_small.rs runs them).
    let generated = ["--completions", "--man"].map(String::from);
    let commands: Vec<String> = ["shake", "whirl", "vibrate", "web3d", "network"]
        .iter()
        .flat_map(|c| help_flags(c, &[]))
        .chain(generated.clone())
        .collect();
    let mut sweep = help_flags("sweep", &[]);
    for sub in ["merge", "slurm", "outcomes"] {
        sweep.extend(help_flags("sweep", &[sub]));
    }
    // What the Slurm job scripts pass to sbatch, as the README tells.
    sweep.extend(["--array", "--dependency", "--parsable"].map(String::from));
    sweep.extend(generated.clone());
    let mut report = help_flags("report", &[]);
    report.extend(generated);
    let all: Vec<String> = commands
        .iter()
        .chain(&sweep)
        .chain(&report)
        .cloned()
        .collect();
    let mut section = String::new();
    let mut unknown = Vec::new();
    for line in readme.lines() {
        if line.starts_with("## ") {
            section = line.to_string();
        }
        let allowed: &[String] = match section.as_str() {
            "## Commands and flags" | "## Scene files" => &commands,
            "## Sweeps" => &sweep,
            "## The reproduction report" => &report,
            "## Benchmarks" => continue,
            _ => &all,
        };
        for flag in flags_in(line) {
            if !cargo.contains(&flag.as_str()) && !allowed.contains(&flag) {
                unknown.push(format!("{section}: {flag}"));
            }
        }
    }
    assert!(
        unknown.is_empty(),
        "flags the README shows but no command of its section has: {unknown:?}"
    );
}

/// Defect 24: `report` had no signal handler, so SIGTERM left `.NAME.partial-PID/` that no
/// later run removed. SIGTERM now stops it as the other commands stop (exit 1, the old
/// report kept, the staging folder removed), and a run removes the staging folders of
/// dead runs.
#[test]
fn sigterm_stops_the_report_and_leaves_no_staging_folder() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A dead run's staging folder (no PID is above the kernel's pid_max of 2²²).
    std::fs::create_dir_all(d.join(".r.partial-4194305/sweeps")).unwrap();
    let child = Command::new(exe("report"))
        .args(["--quick", "--out", "r"])
        .current_dir(d)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    kill(child.id(), "-TERM");
    let output = child.wait_with_output().unwrap();
    let text = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{text}");
    let left: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}; {text}");
}

/// Defect 13: a newline in `sweep slurm --partition` or `--time` became a shell command in
/// the job script. Every Slurm option is validated (names; Slurm's time formats) and
/// nothing is written when one is refused.
#[test]
fn slurm_options_cannot_inject_commands() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    sweep_spec(d, "s.toml", None, 6.0);
    for (flag, value) in [
        ("--partition", "debug\ntouch injected"),
        ("--partition", "a;touch injected"),
        ("--partition", "$(touch injected)"),
        ("--time", "1:00:00\ntouch injected"),
        ("--time", "one hour"),
        ("--time", "1:2:3:4"),
    ] {
        let o = run_in(
            d,
            "sweep",
            &[
                "slurm", "s.toml", "--tasks", "2", flag, value, "--out", "o.csv",
            ],
        );
        assert_refused(&o, &[flag]);
        let mut names: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["s.toml"], "{flag} {value:?}");
    }
    for time in [
        "30",
        "1:00:00",
        "2-12",
        "2-12:30",
        "2-12:30:00",
        "UNLIMITED",
    ] {
        let o = run_in(
            d,
            "sweep",
            &[
                "slurm",
                "s.toml",
                "--tasks",
                "2",
                "--partition",
                "a,b-c.d_e",
                "--time",
                time,
                "--out",
                "o.csv",
            ],
        );
        assert!(o.status.success(), "--time {time}: {}", stderr(&o));
        let script = std::fs::read_to_string(d.join("o.sbatch")).unwrap();
        assert!(
            script.contains(&format!("#SBATCH --time={time}\n")),
            "{script}"
        );
    }
}

/// Defect 14: `sweep slurm --out` naming a folder or a device wrote `NAME.sbatch` beside
/// it (`/dev/null.sbatch`). Refused; nothing written.
#[test]
fn slurm_out_must_be_a_file_name() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    sweep_spec(d, "s.toml", None, 6.0);
    std::fs::create_dir(d.join("sub")).unwrap();
    let made = Command::new("mkfifo").arg(d.join("fifo")).status().unwrap();
    assert!(made.success());
    for out in ["sub", "fifo"] {
        let o = run_in(
            d,
            "sweep",
            &["slurm", "s.toml", "--tasks", "2", "--out", out],
        );
        assert_refused(&o, &["--out", "folder or a device"]);
        let mut names: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["fifo", "s.toml", "sub"], "--out {out}");
    }
}

/// Defect 15: a path with a space broke `#SBATCH --output` (unquoted; sbatch refused the
/// script). The directives' values are quoted as sbatch reads them; a path that cannot be
/// quoted there (a line break, a `"`) is refused.
#[test]
fn slurm_paths_with_spaces_are_quoted() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    sweep_spec(d, "s.toml", None, 6.0);
    std::fs::create_dir(d.join("with space")).unwrap();
    let o = run_in(
        d,
        "sweep",
        &[
            "slurm",
            "s.toml",
            "--tasks",
            "2",
            "--out",
            "with space/o.csv",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let real = std::fs::canonicalize(d.join("with space")).unwrap();
    for (script, log) in [
        ("o.sbatch", "o.slurm-%A_%a.log"),
        ("o.merge.sbatch", "o.slurm-merge-%j.log"),
    ] {
        let text = std::fs::read_to_string(d.join("with space").join(script)).unwrap();
        let expected = format!("#SBATCH --output=\"{}\"\n", real.join(log).display());
        assert!(text.contains(&expected), "{expected:?} not in\n{text}");
    }
    for bad in ["q\"uote.csv", "new\nline.csv"] {
        let o = run_in(
            d,
            "sweep",
            &["slurm", "s.toml", "--tasks", "2", "--out", bad],
        );
        assert_refused(&o, &["Slurm script"]);
    }
}

/// Defect 16: file names of 241–255 bytes passed the pre-run check, ran to the end, then
/// failed with `File name too long` (the temporary `.NAME.partial-PID` is longer). They
/// are refused before the run (exit 2, nothing written) — from --csv, from a long scene
/// `name` (the recordings' names) and from a sweep's --out.
#[test]
fn names_too_long_for_their_temporary_name_are_refused_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let long = format!("{}.csv", "c".repeat(240));
    let o = run_in(
        d,
        "whirl",
        &[
            "--t-end",
            "0.1",
            "--solver",
            "ode",
            "--csv",
            &long,
            "--no-record",
        ],
    );
    assert_refused(&o, &["--csv", "at most 235"]);
    std::fs::write(
        d.join("s.toml"),
        format!(
            "motion = \"whirl\"\nname = \"{}\"\n[run]\nt_end = 0.1\n",
            "n".repeat(240)
        ),
    )
    .unwrap();
    let o = run_in(d, "whirl", &["--scene", "s.toml", "--solver", "ode"]);
    assert_refused(&o, &["--rrd", "at most 235"]);
    sweep_spec(d, "spec.toml", None, 6.0);
    let o = run_in(d, "sweep", &["spec.toml", "--out", &long]);
    assert_refused(&o, &["at most 235"]);
    let mut names: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["s.toml", "spec.toml"]);
    // The longest name allowed is written.
    let longest = format!("{}.csv", "c".repeat(231));
    let o = run_in(
        d,
        "whirl",
        &[
            "--t-end",
            "0.1",
            "--solver",
            "ode",
            "--csv",
            &longest,
            "--no-record",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(d.join(&longest).exists());
}

/// Defect 19: errors that named no file: `sweep merge m.csv missing.csv` ("No such file or
/// directory"), and scene cases refused by the work checks (a non-finite frequency),
/// which named neither the scene nor a key.
#[test]
fn errors_name_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = run_in(d, "sweep", &["merge", "m.csv", "missing.csv"]);
    assert_refused(&o, &["missing.csv", "No such file"]);
    std::fs::write(
        d.join("s.toml"),
        "motion = \"whirl\"\n[run]\nt_end = 0.1\n[whirl]\nleg_length = 1e-308\n",
    )
    .unwrap();
    let o = run_in(d, "whirl", &["--scene", "s.toml", "--no-record"]);
    assert_refused(&o, &["s.toml: ", "not finite"]);
}

/// Defect 22: `--shard 5/1000` on a small grid wrote a header-only file with exit 0, while
/// `sweep slurm` refuses more tasks than points. Both refuse now.
#[test]
fn more_shards_than_points_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    sweep_spec(d, "s.toml", None, 6.0);
    let o = run_in(
        d,
        "sweep",
        &["s.toml", "--shard", "5/1000", "--out", "o.csv"],
    );
    assert_refused(&o, &["--shard 5/1000", "6 points"]);
    assert!(!d.join("o.csv").exists());
    let o = run_in(d, "sweep", &["s.toml", "--shard", "5/6", "--out", "o.csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// Defect 23: unwritable outputs exited 1 in `sweep merge` (a folder as OUT) and `report`
/// (a folder it cannot make), after the work. Bad outputs are bad input: exit 2, first.
#[test]
fn bad_outputs_exit_2_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    sweep_spec(d, "s.toml", None, 6.0);
    let o = run_in(d, "sweep", &["s.toml", "--out", "a.csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::create_dir(d.join("folder")).unwrap();
    let o = run_in(d, "sweep", &["merge", "folder", "a.csv"]);
    assert_refused(&o, &["folder", "cannot write there"]);
    std::fs::write(d.join("file"), "x").unwrap();
    let o = run_in(d, "report", &["--quick", "--out", "file/report"]);
    assert_refused(&o, &["file/report", "cannot write there"]);
    let o = run_in(d, "sweep", &["s.toml", "--out", "file/o.csv"]);
    assert_refused(&o, &["file/o.csv", "cannot write there"]);
    assert_eq!(std::fs::read_to_string(d.join("file")).unwrap(), "x");
}

/// Defect 18: the echo cap was not applied to list errors (a 100,000-value list of the
/// wrong length printed 600 kB to stderr). Lists, anchors, zip groups and axis keys are
/// capped, and every message line has a backstop cap (`cli::MESSAGE_LINE_LIMIT`).
#[test]
fn list_errors_are_capped() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let many = vec!["0.1"; 100_000].join(", ");
    let long_key = "k".repeat(100_000);
    let cases: Vec<(&str, String, String)> = vec![
        (
            "vibrate",
            "v.toml".into(),
            format!("motion = \"vibrate\"\n[vibrate]\nstrand_stiffness = [{many}]\n"),
        ),
        (
            "vibrate",
            "a.toml".into(),
            format!("motion = \"vibrate\"\n[vibrate]\nanchors = [[{many}]]\n"),
        ),
        (
            "web3d",
            "w.toml".into(),
            format!("motion = \"web3d\"\n[web3d]\nstrand_stiffness = [{many}]\n"),
        ),
        (
            "sweep",
            "z.toml".into(),
            format!(
                "motion = \"whirl\"\noutcomes = [\"z_max_m\"]\nzip = [[\"whirl.omega\", \"{long_key}\"]]\n[axes]\n\"whirl.omega\" = [5, 6]\n"
            ),
        ),
        (
            "sweep",
            "k.toml".into(),
            format!(
                "motion = \"whirl\"\noutcomes = [\"z_max_m\"]\n[axes]\n\"whirl.{long_key}[x]\" = [5, 6]\n"
            ),
        ),
    ];
    for (command, file, text) in cases {
        std::fs::write(d.join(&file), text).unwrap();
        let args: Vec<&str> = if command == "sweep" {
            vec![&file, "--out", "o.csv"]
        } else {
            vec!["--scene", &file, "--no-record"]
        };
        let o = run_in(d, command, &args);
        assert_refused(&o, &[&file]);
        assert!(
            o.stderr.len() < 3_000,
            "{command} {file}: {} bytes of stderr",
            o.stderr.len()
        );
    }
}

/// Defect 20: a non-finite failure reported `t = 0.300000 s` when only the t = 0 sample
/// was written (the ODE named the end of the step that went non-finite, one step from
/// 0 to 0.3 s). It now names the last finite time, and the message says which samples
/// were written; the CSV ends there.
#[test]
fn a_non_finite_failure_names_the_time_the_samples_reach() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("n.toml"),
        "[run]\nt_end = 0.3\n[vibrate]\nnatural_length = 1e308\n",
    )
    .unwrap();
    let o = run_in(
        d,
        "vibrate",
        &[
            "--scene",
            "n.toml",
            "--solver",
            "ode",
            "--no-record",
            "--csv",
            "n.csv",
        ],
    );
    let text = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{text}");
    let csv = std::fs::read_to_string(d.join("n.csv")).unwrap();
    let last = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse::<f64>()
        .unwrap();
    assert_eq!(csv.lines().count(), 2, "{csv}");
    assert!(
        text.contains(&format!("stopped at t = {last:.6} s")),
        "last sample at {last}: {text}"
    );
    assert!(
        text.contains(&format!("the one sample, at t = {last:.6} s, was written")),
        "{text}"
    );
    // The engine's failure: no finite sample.
    let o = run_in(
        d,
        "vibrate",
        &[
            "--scene",
            "n.toml",
            "--solver",
            "engine",
            "--no-record",
            "--csv",
            "e.csv",
        ],
    );
    let text = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{text}");
    assert!(text.contains("none was written"), "{text}");
}

/// Run `name` in `dir` with stdout piped: (exit code, stdout bytes, stderr).
fn run_piped(dir: &Path, name: &str, args: &[&str]) -> (Option<i32>, Vec<u8>, String) {
    let o = Command::new(exe(name))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    (
        o.status.code(),
        o.stdout,
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Defect 17: `--csv /dev/stdout` (also `--rrd`, `--mcap`, `sweep merge`) failed with
/// "cannot write there" when stdout is a pipe (the link `/proc/self/fd/1 → pipe:[N]` was
/// followed as a path). Writing to stdout works, as `/dev/stdout` and as `-`; stdout then
/// holds only that output (the summary goes to stderr).
#[test]
fn outputs_can_be_written_to_a_pipe_on_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = ["--t-end", "0.1", "--solver", "ode"];
    let (code, _, text) = run_piped(
        d,
        "whirl",
        &[&base[..], &["--csv", "file.csv", "--no-record"]].concat(),
    );
    assert_eq!(code, Some(0), "{text}");
    let file = std::fs::read(d.join("file.csv")).unwrap();
    for target in ["-", "/dev/stdout"] {
        let (code, stdout, text) = run_piped(
            d,
            "whirl",
            &[&base[..], &["--csv", target, "--no-record"]].concat(),
        );
        assert_eq!(code, Some(0), "--csv {target}: {text}");
        assert_eq!(stdout, file, "--csv {target}: stdout is the CSV alone");
        let (code, stdout, text) = run_piped(
            d,
            "whirl",
            &[&base[..], &["--mcap", target, "--rrd", "r.rrd"]].concat(),
        );
        assert_eq!(code, Some(0), "--mcap {target}: {text}");
        assert_eq!(&stdout[..8], b"\x89MCAP0\r\n", "--mcap {target}");
        let (code, stdout, text) = run_piped(
            d,
            "whirl",
            &[&base[..], &["--rrd", target, "--mcap", "m.mcap"]].concat(),
        );
        assert_eq!(code, Some(0), "--rrd {target}: {text}");
        assert_eq!(&stdout[..4], b"RRF2", "--rrd {target}");
    }
    sweep_spec(d, "s.toml", None, 6.0);
    let o = run_in(d, "sweep", &["s.toml", "--out", "a.csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = std::fs::read(d.join("a.csv")).unwrap();
    for target in ["-", "/dev/stdout"] {
        let (code, stdout, text) = run_piped(d, "sweep", &["merge", target, "a.csv"]);
        assert_eq!(code, Some(0), "merge {target}: {text}");
        assert_eq!(stdout, table, "merge {target}");
        let (code, stdout, text) = run_piped(d, "sweep", &["s.toml", "--out", target]);
        assert_eq!(code, Some(0), "sweep --out {target}: {text}");
        assert_eq!(stdout, table, "sweep --out {target}");
    }
    assert!(!d.join("-").exists());
}

/// Defect 11: `sweep --threads 65535` on a small grid ran for minutes with memory growing
/// (65,535 threads started). The thread count is bounded by the points and the cores,
/// with a note; the rows are the same.
#[test]
fn the_thread_count_is_bounded_by_points_and_cores() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    sweep_spec(d, "s.toml", None, 6.0);
    let o = run_in(d, "sweep", &["s.toml", "--out", "a.csv", "--threads", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut child = Command::new(exe("sweep"))
        .args(["s.toml", "--out", "b.csv", "--threads", "65535"])
        .current_dir(d)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let code = wait_bounded(&mut child, std::time::Duration::from_secs(10));
    let mut text = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut text).unwrap();
    assert_eq!(code, Some(0), "{text}");
    assert!(text.contains("--threads 65535: running"), "{text}");
    assert_eq!(
        std::fs::read(d.join("a.csv")).unwrap(),
        std::fs::read(d.join("b.csv")).unwrap()
    );
}

/// Defect 10: `web3d` had no work estimate (`--strings 100000 --t-end 1` accepted, which
/// `vibrate` refuses as ≈ 1.6e2 days), and damping was outside every motion's work check
/// (`shake` with damping = 1e6 N·s/m would take hours for 20 s: its decay rate c/m bounds
/// the explicit solver's steps). Both are refused up front with their cost.
#[test]
fn web3d_strands_and_strong_damping_are_in_the_work_check() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("d.toml"),
        "motion = \"shake\"\n[run]\nt_end = 20.0\n[shake]\ndamping = 1e6\n",
    )
    .unwrap();
    std::fs::write(
        d.join("w.toml"),
        "motion = \"web3d\"\n[run]\nt_end = 2.0\n[web3d]\ndamping = 1e6\n",
    )
    .unwrap();
    for (command, args, needles) in [
        (
            "shake",
            vec!["--scene", "d.toml", "--solver", "ode"],
            vec!["d.toml", "damping", "c/m"],
        ),
        (
            "web3d",
            vec!["--scene", "w.toml", "--solver", "ode"],
            vec!["w.toml", "damping", "c/m"],
        ),
        (
            "web3d",
            vec!["--strings", "100000", "--t-end", "1", "--solver", "ode"],
            vec!["100000 strands", "days"],
        ),
    ] {
        let mut all = args.clone();
        all.push("--no-record");
        let mut child = Command::new(exe(command))
            .args(&all)
            .current_dir(d)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let code = wait_bounded(&mut child, std::time::Duration::from_secs(20));
        let mut text = String::new();
        std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut text).unwrap();
        assert_eq!(code, Some(2), "{command} {args:?}: {text}");
        for needle in needles {
            assert!(
                text.contains(needle),
                "{command} {args:?}: lacks {needle:?}: {text}"
            );
        }
    }
}

/// Defect 12: huge work ran with no estimate, and a sweep off a terminal said nothing
/// until its end. The engine's step limit now scales with the strands (`vibrate
/// --strings 1000 --t-end 250000 --solver engine`, ≈ 22 h, was accepted); a grid beyond
/// 10⁷ points is refused with its size unless `--large`; and a sweep whose stderr is not
/// a terminal writes a progress line every 10 s.
#[test]
fn huge_work_is_estimated_and_refused_and_long_sweeps_report_progress() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("big.toml"),
        "motion = \"whirl\"\noutcomes = [\"z_max_m\"]\n[base.run]\nt_end = 0.1\n[axes]\n\
         \"whirl.omega\" = { from = 5, to = 13, n = 4000 }\n\"whirl.leg_length\" = { from = 0.04, to = 0.06, n = 3000 }\n",
    )
    .unwrap();
    for (command, args, needles) in [
        (
            "vibrate",
            vec![
                "--strings",
                "1000",
                "--t-end",
                "250000",
                "--sample-dt",
                "0.1",
                "--solver",
                "engine",
                "--no-record",
            ],
            vec!["1000 strands", "engine steps"],
        ),
        (
            "sweep",
            vec!["big.toml", "--out", "big.csv"],
            vec!["12000000 points", "--large", "bytes"],
        ),
    ] {
        let mut child = Command::new(exe(command))
            .args(&args)
            .current_dir(d)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let code = wait_bounded(&mut child, std::time::Duration::from_secs(20));
        let mut text = String::new();
        std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut text).unwrap();
        assert_eq!(code, Some(2), "{command} {args:?}: {text}");
        for needle in needles {
            assert!(
                text.contains(needle),
                "{command} {args:?}: lacks {needle:?}: {text}"
            );
        }
    }
    assert!(!d.join("big.csv").exists());

    long_spec(d);
    let mut child = Command::new(exe("sweep"))
        .args(["long.toml", "--out", "long.csv", "--threads", "1"])
        .current_dir(d)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let stderr_pipe = child.stderr.take().unwrap();
    let (send, receive) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        use std::io::BufRead;
        for line in std::io::BufReader::new(stderr_pipe)
            .lines()
            .map_while(Result::ok)
        {
            let _ = send.send(line);
        }
    });
    let started = std::time::Instant::now();
    let mut seen = Vec::new();
    let mut found = false;
    while started.elapsed().as_secs() < 30 && !found {
        if let Ok(line) = receive.recv_timeout(std::time::Duration::from_millis(200)) {
            found = line.contains("of 3 points written") && line.contains("elapsed");
            seen.push(line);
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
    }
    let _ = child.kill();
    let _ = child.wait();
    assert!(found, "no progress line within 30 s: {seen:?}");
}

/// Defect 9: `web3d --solver ode` with two coincident anchors stalled at t ≈ 0.1 s (the
/// engine and `vibrate` finished). Why: the two strands have the same event function;
/// after the first's restart the second was located at the same time again, whose restart
/// left the first on the old side, and so on (events 0 and 1 alternated at t =
/// 0.11130732295088414 s without end). Simultaneous events now fire together
/// (src/ode.rs). Expected from physics: two strands of stiffness k to one anchor are one
/// strand of 2k, so the run equals that web's, sample for sample.
#[test]
fn coincident_anchors_are_one_strand_of_summed_stiffness() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scene = |anchors: &str, stiffness: &str| {
        format!(
            "motion = \"web3d\"\n[run]\nt_end = 0.5\n[web3d]\nweb = \"points\"\nanchors = {anchors}\nstrand_stiffness = {stiffness}\n"
        )
    };
    std::fs::write(
        d.join("two.toml"),
        scene(
            "[[0.2, 0.0, 0.0], [0.2, 0.0, 0.0], [-0.1, 0.17, 0.0], [-0.1, -0.17, 0.0]]",
            "[1.0, 1.0, 1.0, 1.0]",
        ),
    )
    .unwrap();
    std::fs::write(
        d.join("one.toml"),
        scene(
            "[[0.2, 0.0, 0.0], [-0.1, 0.17, 0.0], [-0.1, -0.17, 0.0]]",
            "[2.0, 1.0, 1.0]",
        ),
    )
    .unwrap();
    for name in ["one", "two"] {
        let scene_file = format!("{name}.toml");
        let csv = format!("{name}.csv");
        let mut child = Command::new(exe("web3d"))
            .args([
                "--scene",
                &scene_file,
                "--solver",
                "ode",
                "--no-record",
                "--csv",
                &csv,
            ])
            .current_dir(d)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let code = wait_bounded(&mut child, std::time::Duration::from_secs(20));
        assert_eq!(code, Some(0), "{name}: did not finish");
    }
    let rows = |name: &str| -> Vec<Vec<f64>> {
        std::fs::read_to_string(d.join(format!("{name}.csv")))
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect()
    };
    let (one, two) = (rows("one"), rows("two"));
    assert_eq!(one.len(), 501);
    assert_eq!(one.len(), two.len());
    for (a, b) in one.iter().zip(&two) {
        // Positions and velocities (not the taut count: 2 strands there are 1 here).
        for c in 0..7 {
            assert!(
                (a[c] - b[c]).abs() <= 1e-9 * (1.0 + a[c].abs()),
                "t = {}: {a:?} vs {b:?}",
                a[0]
            );
        }
    }
}
