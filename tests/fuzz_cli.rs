//! A bounded fuzz harness for the four commands (issue 13, docs/reliability.md): scene
//! files from scenes/ with one or two values replaced by hostile ones (NaN, ±inf, 1e308,
//! −1, 0, subnormals, huge strings, wrong types, unknown keys) and random flag
//! combinations, each run in a fresh folder with a small t_end and `--no-record` or
//! `--csv`. For every case: the exit code is 0, 1 or 2; no panic; it ends within
//! [`CASE_TIMEOUT`]; exit 2 writes nothing; an exit-0 run's CSVs hold only finite values.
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

const COMMANDS: [&str; 4] = ["shake", "whirl", "vibrate", "web3d"];

fn exe(command: &str) -> &'static str {
    match command {
        "shake" => env!("CARGO_BIN_EXE_shake"),
        "whirl" => env!("CARGO_BIN_EXE_whirl"),
        "web3d" => env!("CARGO_BIN_EXE_web3d"),
        _ => env!("CARGO_BIN_EXE_vibrate"),
    }
}

fn motion_flags(command: &str) -> &'static [&'static str] {
    match command {
        "shake" => &["--x0", "--phi-plus", "--phi-minus", "--strategy"],
        "whirl" => &["--omega", "--ic", "--radius", "--leg"],
        "vibrate" => &["--strings", "--ic", "--stretch"],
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
        if let Err(e) = case(&mut rng) {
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
