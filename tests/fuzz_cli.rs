//! A bounded fuzz harness for the four commands (issue 13, docs/reliability.md): scene
//! files from scenes/ with one or two values replaced by hostile ones (NaN, ±inf, 1e308,
//! −1, 0, subnormals, huge strings, wrong types, unknown keys) and random flag
//! combinations, each run in a fresh folder with a small t_end and `--no-record` or
//! `--csv`. For every case: the exit code is 0, 1 or 2; no panic; it ends within
//! [`CASE_TIMEOUT`]; exit 2 writes nothing; an exit-0 run's CSVs hold only finite values.
//! Every fourth case is one of issue 23's classes ([`output_case`]): outputs equal to
//! inputs, long file names, control characters in scene names, Slurm option injection,
//! edited or foreign files for --resume and merge, and two sweeps writing one output.
//!
//! Seeded, hand-rolled generator (SplitMix64) so a failure is reproduced by its seed: a
//! fixed seed, plus one that rotates with the day (printed; set `WEBDYN_FUZZ_SEED` to
//! replay it). `WEBDYN_FUZZ_CASES` sets the cases per seed (default 300, ≈ 10 s each).

use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// Longest a case may run before it counts as a hang (the slowest valid case here, an
/// engine run of 0.2 s, takes well under a second).
const CASE_TIMEOUT: Duration = Duration::from_secs(20);

/// SplitMix64: a tiny, well-mixed generator; enough for choosing mutations.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn pick<'a>(&mut self, items: &[&'a str]) -> &'a str {
        items[self.below(items.len())]
    }
    fn chance(&mut self, percent: u64) -> bool {
        self.next() % 100 < percent
    }
}

/// Hostile TOML values for a scene key.
fn toml_value(rng: &mut Rng) -> String {
    let fixed = [
        "nan",
        "inf",
        "-inf",
        "1e308",
        "-1e308",
        "-1",
        "0",
        "-0.0",
        "1e-308",
        "5e-324",
        "1e-320",
        "1",
        "2",
        "1000.5",
        "0.5",
        "3",
        // A 100-strand web3d scene with the damping strategy took ~30 s of ODE for 0.05 s
        // (seed 20800): the sliding posture's bisection at every right-hand side, now a
        // closed form for planar webs (docs/reliability.md).
        "100",
        "9223372036854775807",
        "true",
        "\"x\"",
        "\"pump\"",
        "\"../../x\"",
        "[]",
        "[1, 2]",
        "[nan, 1, 2, 3]",
        "[[0.0, 0.1], [0.1, 0.0]]",
        "{ a = 1 }",
        "1979-05-27",
    ];
    match rng.below(10) {
        0 => format!("\"{}\"", "a".repeat(10_000)),
        1 => format!("{:e}", f64::from_bits(rng.next())),
        _ => rng.pick(&fixed).to_string(),
    }
}

/// Hostile flag values.
fn flag_value(rng: &mut Rng) -> String {
    let fixed = [
        "nan",
        "inf",
        "-inf",
        "1e308",
        "-1",
        "0",
        "1e-308",
        "0.001",
        "0.01",
        "0.5",
        "2",
        "3",
        "x",
        "",
        "1,2",
        "0.01,0,0,0",
        "0.01,0,0,0,0,0",
        "inf,0,0,0",
    ];
    match rng.below(8) {
        0 => "9".repeat(5_000),
        _ => rng.pick(&fixed).to_string(),
    }
}

/// One scene file from `scenes/` of `command`, mutated, with a small t_end.
fn mutate_scene(rng: &mut Rng, text: &str) -> String {
    let mut lines: Vec<String> = text
        .lines()
        .map(|l| l.split('#').next().unwrap_or("").trim_end().to_string())
        .filter(|l| !l.is_empty())
        .map(|l| {
            // Keep every case short: the base t_end is 0.05 s.
            if l.starts_with("t_end") {
                "t_end = 0.05".to_string()
            } else {
                l
            }
        })
        .collect();
    let value_lines: Vec<usize> = (0..lines.len())
        .filter(|&i| lines[i].contains('=') && !lines[i].starts_with('['))
        .collect();
    for _ in 0..1 + rng.below(2) {
        match rng.below(6) {
            0 if !value_lines.is_empty() => {
                let i = value_lines[rng.below(value_lines.len())];
                lines.remove(i.min(lines.len() - 1));
            }
            1 => {
                let key = rng
                    .pick(&["bogus", "k".repeat(300).as_str(), "name", "motion"])
                    .to_string();
                let at = rng.below(lines.len() + 1);
                lines.insert(at, format!("{key} = {}", toml_value(rng)));
            }
            2 => {
                let at = rng.below(lines.len() + 1);
                lines.insert(
                    at,
                    rng.pick(&["[run]", "[whirl]", "[shake]", "[bogus]", "[vibrate", "= 1"])
                        .to_string(),
                );
            }
            _ if !value_lines.is_empty() => {
                let i = value_lines[rng.below(value_lines.len())].min(lines.len() - 1);
                if let Some((key, _)) = lines[i].clone().split_once('=') {
                    let value = toml_value(rng);
                    // A long valid run is not a defect: keep t_end small when it parses.
                    let value = if key.trim() == "t_end"
                        && value.parse::<f64>().is_ok_and(|v| v > 0.2 && v < 1e4)
                    {
                        "0.05".to_string()
                    } else {
                        value
                    };
                    lines[i] = format!("{key}= {value}");
                }
            }
            _ => {}
        }
    }
    lines.join("\n") + "\n"
}

const COMMANDS: [&str; 5] = ["shake", "whirl", "vibrate", "web3d", "network"];

fn exe(command: &str) -> &'static str {
    match command {
        "shake" => env!("CARGO_BIN_EXE_shake"),
        "whirl" => env!("CARGO_BIN_EXE_whirl"),
        "web3d" => env!("CARGO_BIN_EXE_web3d"),
        "network" => env!("CARGO_BIN_EXE_network"),
        _ => env!("CARGO_BIN_EXE_vibrate"),
    }
}

fn motion_flags(command: &str) -> &'static [&'static str] {
    match command {
        "shake" => &["--x0", "--phi-plus", "--phi-minus", "--strategy"],
        "whirl" => &["--omega", "--ic", "--radius", "--leg"],
        "vibrate" => &["--strings", "--ic", "--stretch"],
        "network" => &[
            "--radials",
            "--rings",
            "--segments",
            "--gravity",
            "--ic",
            "--impulse",
            "--modes",
        ],
        _ => &["--strings", "--ic", "--stretch", "--leg", "--strategy"],
    }
}

fn scenes_of(command: &str) -> Vec<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut texts = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        // Scene files only: scenes/network/ holds web files (CSV), not scenes.
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        if text.contains(&format!("motion = \"{command}\"")) {
            texts.push(text);
        }
    }
    texts
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = walk(dir);
    names.sort();
    names
}

fn walk(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let path = entry.path();
        if path.is_dir() {
            out.push(format!("{}/", entry.file_name().to_string_lossy()));
            out.extend(walk(&path));
        } else {
            out.push(entry.file_name().to_string_lossy().into_owned());
        }
    }
    out
}

/// Run one generated case; `Err` describes a violated property.
fn case(rng: &mut Rng) -> Result<(), String> {
    let command = COMMANDS[rng.below(COMMANDS.len())];
    let dir = tempfile::tempdir().unwrap();
    let mut args: Vec<String> = Vec::new();
    let scenes = scenes_of(command);
    if !scenes.is_empty() && rng.chance(70) {
        let base = rng.below(scenes.len());
        let text = mutate_scene(rng, &scenes[base]);
        std::fs::write(dir.path().join("s.toml"), &text).unwrap();
        args.extend(["--scene".into(), "s.toml".into()]);
    }
    if !args.iter().any(|a| a == "--scene") || rng.chance(30) {
        args.extend(["--t-end".into(), "0.05".into()]);
    }
    for _ in 0..rng.below(4) {
        let flags = [
            "--t-end",
            "--sample-dt",
            "--dt",
            "--log-hz",
            "--solver",
            motion_flags(command)[rng.below(motion_flags(command).len())],
        ];
        let flag = rng.pick(&flags);
        let value = match flag {
            "--solver" => rng.pick(&["ode", "engine", "both", "rk4"]).to_string(),
            "--strategy" => rng.pick(&["pump", "damp", "none", "up"]).to_string(),
            "--strings" => rng
                .pick(&["inf", "3", "0", "1", "2", "7", "-1", "x", "30"])
                .to_string(),
            // Long valid runs are not defects.
            "--t-end" => rng
                .pick(&["0.05", "0.1", "nan", "-1", "0", "1e308", "1e-308", "inf"])
                .to_string(),
            _ => flag_value(rng),
        };
        args.push(flag.to_string());
        args.push(value);
    }
    let csv = rng.chance(60);
    if csv {
        args.extend(["--csv".into(), "out.csv".into()]);
    }
    args.push("--no-record".into());
    let shown = |args: &[String]| {
        args.iter()
            .map(|a| {
                if a.len() > 40 {
                    format!("{}…", &a[..40])
                } else {
                    a.clone()
                }
            })
            .collect::<Vec<_>>()
            .join(" ")
    };
    let scene_text = std::fs::read_to_string(dir.path().join("s.toml")).unwrap_or_default();
    let describe = |what: String| {
        format!(
            "{command} {}: {what}\nscene:\n{}",
            shown(&args),
            scene_text.chars().take(2000).collect::<String>()
        )
    };

    let mut child = Command::new(exe(command))
        .args(&args)
        .current_dir(dir.path())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stderr_pipe = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = stderr_pipe.read_to_string(&mut text);
        text
    });
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > CASE_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            return Err(describe(format!("still running after {CASE_TIMEOUT:?}")));
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let stderr = reader.join().unwrap();
    let code = status.code();
    if !matches!(code, Some(0..=2)) {
        return Err(describe(format!("exit {code:?}: {stderr}")));
    }
    if stderr.contains("panicked") {
        return Err(describe(format!("panic: {stderr}")));
    }
    let mut written = files_in(dir.path());
    written.retain(|f| f != "s.toml");
    if code == Some(2) && !written.is_empty() {
        return Err(describe(format!("exit 2 wrote {written:?}: {stderr}")));
    }
    if code == Some(0) {
        for name in written.iter().filter(|f| f.ends_with(".csv")) {
            let text = std::fs::read_to_string(dir.path().join(name)).unwrap();
            let bad = text.lines().skip(1).find(|line| {
                line.split(',')
                    .any(|v| !v.parse::<f64>().is_ok_and(f64::is_finite))
            });
            if let Some(line) = bad {
                return Err(describe(format!(
                    "exit 0 with a non-finite CSV row in {name}: {line}"
                )));
            }
        }
    }
    Ok(())
}

/// The sweep binary.
fn sweep_exe() -> &'static str {
    env!("CARGO_BIN_EXE_sweep")
}

/// Run `program` in `dir` to its end (at most [`CASE_TIMEOUT`]): exit code and stderr.
fn run_to_end(program: &str, dir: &Path, args: &[String]) -> Result<(Option<i32>, String), String> {
    let mut child = Command::new(program)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut pipe = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = pipe.read_to_string(&mut text);
        text
    });
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > CASE_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("still running after {CASE_TIMEOUT:?}"));
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let stderr = reader.join().unwrap();
    if stderr.contains("panicked") || !matches!(status.code(), Some(0..=2)) {
        return Err(format!("exit {:?}: {stderr}", status.code()));
    }
    Ok((status.code(), stderr))
}

/// A sweep spec of 6 short whirl points.
const SPEC: &str = "motion = \"whirl\"\nsolver = \"ode\"\noutcomes = [\"z_max_m\", \"ode_steps\"]\n\
    [base.run]\nt_end = 0.1\n[base.whirl]\ninitial = [0.04, 0.01, 0.01, 0.05]\n\
    [axes]\n\"whirl.omega\" = { from = 5, to = 6, n = 3 }\n\"whirl.initial[1]\" = [0.01, 2.0]\n";

/// The classes of issue 23, one per case: an output that is an input, long file names,
/// control characters in a scene name, Slurm option injection, edited or foreign files
/// given to --resume and merge, and two sweeps writing one output at once. Each checks
/// its own property besides the common ones (exit 0–2, no panic, no hang).
fn output_case(rng: &mut Rng) -> Result<(), String> {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scene = "motion = \"whirl\"\nname = \"n\"\n[run]\nt_end = 0.05\n";
    let strings = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<String>>();
    match rng.below(6) {
        // An output that is the scene: by name, through a symlink or a hard link.
        0 => {
            std::fs::write(d.join("s.toml"), scene).unwrap();
            std::os::unix::fs::symlink("s.toml", d.join("l.out")).unwrap();
            std::fs::hard_link(d.join("s.toml"), d.join("h.out")).unwrap();
            let flag = rng.pick(&["--csv", "--rrd", "--mcap"]);
            let target = rng.pick(&["s.toml", "./s.toml", "l.out", "h.out"]);
            let mut args = strings(&["--scene", "s.toml", "--solver", "ode", flag, target]);
            if flag == "--csv" {
                args.push("--no-record".into());
            }
            let (code, stderr) = run_to_end(exe("whirl"), d, &args)?;
            if code != Some(2) || std::fs::read_to_string(d.join("s.toml")).unwrap() != scene {
                return Err(format!(
                    "whirl {args:?}: exit {code:?}, the scene changed or was not refused: {stderr}"
                ));
            }
        }
        // A long --csv name around the file system's limit: refused up front or written,
        // never a run that fails at its end.
        1 => {
            let len = 225 + rng.below(40);
            let name = format!("{}.csv", "c".repeat(len));
            let args = vec![
                "--t-end".into(),
                "0.05".into(),
                "--solver".into(),
                "ode".into(),
                "--csv".into(),
                name.clone(),
                "--no-record".into(),
            ];
            let (code, stderr) = run_to_end(exe("whirl"), d, &args)?;
            let written = files_in(d);
            match code {
                Some(0) if written == [name.clone()] => {}
                Some(2) if written.is_empty() => {}
                _ => {
                    return Err(format!(
                        "--csv of {} bytes: exit {code:?}, wrote {written:?}: {stderr}",
                        name.len()
                    ));
                }
            }
        }
        // A control character in the scene's name.
        2 => {
            let c = char::from_u32(
                rng.pick(&["0", "7", "8", "9", "10", "13", "27", "127", "133"])
                    .parse()
                    .unwrap(),
            )
            .unwrap();
            let name = format!("a{}b", c.escape_unicode());
            std::fs::write(
                d.join("s.toml"),
                format!("motion = \"whirl\"\nname = \"{name}\"\n[run]\nt_end = 0.05\n"),
            )
            .unwrap();
            let args = strings(&["--scene", "s.toml", "--solver", "ode"]);
            let (code, stderr) = run_to_end(exe("whirl"), d, &args)?;
            if code != Some(2) || files_in(d) != ["s.toml"] {
                return Err(format!(
                    "scene name {name:?}: exit {code:?}, files {:?}: {stderr}",
                    files_in(d)
                ));
            }
        }
        // Slurm options and paths with line breaks, quotes, spaces, shell syntax.
        3 => {
            std::fs::write(d.join("spec.toml"), SPEC).unwrap();
            let hostile = [
                "debug",
                "a,b",
                "x\ntouch injected",
                "x; touch injected",
                "$(touch injected)",
                "`touch injected`",
                "a b",
                "",
                "1:00:00",
                "2-00:00:00",
                "60",
                "1:00:00\ntouch injected",
                "UNLIMITED",
            ];
            let mut args = strings(&["slurm", "spec.toml", "--tasks", "2"]);
            for flag in ["--partition", "--time"] {
                if rng.chance(70) {
                    args.push(flag.into());
                    args.push(rng.pick(&hostile).into());
                }
            }
            let out = rng.pick(&[
                "o.csv",
                "with space/o.csv",
                "q\"uote.csv",
                "nl\nx.csv",
                "sub",
                "/dev/null",
                "$(touch injected).csv",
            ]);
            std::fs::create_dir_all(d.join("sub")).unwrap();
            args.push("--out".into());
            args.push(out.into());
            let (code, stderr) = run_to_end(sweep_exe(), d, &args)?;
            let written: Vec<String> = files_in(d)
                .into_iter()
                .filter(|f| f.ends_with(".sbatch"))
                .collect();
            match code {
                Some(0) => {
                    for script in walk_paths(d)
                        .iter()
                        .filter(|p| p.extension().is_some_and(|e| e == "sbatch"))
                    {
                        let text = std::fs::read_to_string(script).unwrap();
                        // Only comments, directives, the exec line and its continuations.
                        let mut continued = false;
                        for line in text.lines() {
                            let ok =
                                line.starts_with('#') || line.starts_with("exec ") || continued;
                            if !ok {
                                return Err(format!(
                                    "sweep {args:?}: a shell command in {}: {line:?}\n{text}",
                                    script.display()
                                ));
                            }
                            continued = line.ends_with('\\');
                        }
                    }
                }
                Some(2) if written.is_empty() => {}
                _ => {
                    return Err(format!(
                        "sweep {args:?}: exit {code:?}, scripts {written:?}: {stderr}"
                    ));
                }
            }
            if d.join("injected").exists() {
                return Err(format!("sweep {args:?}: an injected command ran"));
            }
        }
        // An edited row or header given to --resume or merge --spec.
        4 => {
            std::fs::write(d.join("spec.toml"), SPEC).unwrap();
            let full_args = strings(&["spec.toml", "--out", "full.csv"]);
            let (code, stderr) = run_to_end(sweep_exe(), d, &full_args)?;
            if code != Some(0) {
                return Err(format!("sweep: exit {code:?}: {stderr}"));
            }
            let full = std::fs::read_to_string(d.join("full.csv")).unwrap();
            let mut lines: Vec<String> = full.lines().map(str::to_string).collect();
            let i = rng.below(lines.len());
            let edit = rng.below(4);
            lines[i] = match edit {
                0 => lines[i].replacen(',', ",9", 1),
                1 => lines[i].replace("ok", "GARBAGE"),
                2 => format!("{},x", lines[i]),
                _ => lines[i].chars().rev().collect(),
            };
            // Merge needs every point; a resumed file may stop after any line.
            let merge = rng.chance(50);
            let keep = if merge {
                lines.len()
            } else {
                i + 1 + rng.below(lines.len() - i)
            };
            let edited: String = lines[..keep].iter().map(|l| format!("{l}\n")).collect();
            let changed = !full.starts_with(&edited);
            std::fs::write(d.join("e.csv"), &edited).unwrap();
            // The sidecar (the spec digest, the columns) is the full run's.
            std::fs::copy(d.join("full.csv.meta.json"), d.join("e.csv.meta.json")).unwrap();
            let args = if merge {
                strings(&["merge", "m.csv", "e.csv", "--spec", "spec.toml"])
            } else {
                strings(&["spec.toml", "--out", "e.csv", "--resume"])
            };
            let (code, stderr) = run_to_end(sweep_exe(), d, &args)?;
            let result = if merge {
                d.join("m.csv")
            } else {
                d.join("e.csv")
            };
            let now = std::fs::read_to_string(&result).unwrap_or_default();
            let fine = match code {
                Some(0) => now == full,
                Some(2) => changed && (merge && !result.exists() || !merge && now == edited),
                _ => false,
            };
            if !fine {
                return Err(format!(
                    "sweep {args:?} on line {i} edited ({edit}): exit {code:?}, result equal to the full run: {}: {stderr}\n{edited}",
                    now == full
                ));
            }
        }
        // Two sweeps writing one output at once: each finishes or is refused, and the file
        // is the single run's.
        _ => {
            std::fs::write(d.join("spec.toml"), SPEC).unwrap();
            let (code, stderr) = run_to_end(
                sweep_exe(),
                d,
                &strings(&["spec.toml", "--out", "full.csv"]),
            )?;
            if code != Some(0) {
                return Err(format!("sweep: exit {code:?}: {stderr}"));
            }
            let modes = [&["--force"][..], &["--resume"], &[]];
            let spawn = |extra: &[&str]| {
                let mut args = strings(&["spec.toml", "--out", "o.csv", "--threads", "1"]);
                args.extend(strings(extra));
                let d = d.to_path_buf();
                std::thread::spawn(move || run_to_end(sweep_exe(), &d, &args))
            };
            let a = spawn(modes[rng.below(3)]);
            let b = spawn(modes[rng.below(3)]);
            let (a, b) = (a.join().unwrap()?, b.join().unwrap()?);
            let full = std::fs::read(d.join("full.csv")).unwrap();
            if ![a.0, b.0].contains(&Some(0)) || std::fs::read(d.join("o.csv")).unwrap() != full {
                return Err(format!(
                    "two sweeps at once: exits {:?} and {:?}, file equal: {}: {} / {}",
                    a.0,
                    b.0,
                    std::fs::read(d.join("o.csv")).unwrap() == full,
                    a.1,
                    b.1
                ));
            }
        }
    }
    Ok(())
}

/// Every file under `dir`, as paths.
fn walk_paths(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let path = entry.path();
        if path.is_dir() {
            out.extend(walk_paths(&path));
        } else {
            out.push(path);
        }
    }
    out
}

fn run_seed(seed: u64) {
    let cases: usize = std::env::var("WEBDYN_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300);
    println!("fuzz seed {seed}, {cases} cases (replay: WEBDYN_FUZZ_SEED={seed})");
    let mut rng = Rng(seed);
    let mut failures = Vec::new();
    let started = Instant::now();
    for k in 0..cases {
        // Every fourth case is one of issue 23's classes.
        let result = if k % 4 == 3 {
            output_case(&mut rng)
        } else {
            case(&mut rng)
        };
        if let Err(e) = result {
            failures.push(format!("case {k}: {e}"));
            if failures.len() >= 5 {
                break;
            }
        }
    }
    println!(
        "seed {seed}: {cases} cases in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    assert!(
        failures.is_empty(),
        "seed {seed}:\n{}",
        failures.join("\n\n")
    );
}

/// The fixed seed: the same cases on every run, so a regression shows as a change.
#[test]
fn fuzz_fixed_seed() {
    run_seed(13);
}

/// A seed that changes daily (printed), so CI explores new cases over time;
/// `WEBDYN_FUZZ_SEED` replays one.
#[test]
fn fuzz_rotating_seed() {
    let seed = std::env::var("WEBDYN_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| {
            SystemTime::now()
                .duration_since(UNIX_EPOCH)
                .unwrap()
                .as_secs()
                / 86_400
        });
    run_seed(seed);
}
