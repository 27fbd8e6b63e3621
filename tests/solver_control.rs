//! Solver control and machine-readable results (issue 22, item 5): `--rtol`/`--atol` on
//! every command, `--json FILE` (the run's summary) and `--events FILE` (every located
//! event), checked against the model's physics and against the CSVs of the same run.

use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};
use webdyn::scene::{self, Overrides};

fn exe(command: &str) -> &'static str {
    match command {
        "shake" => env!("CARGO_BIN_EXE_shake"),
        "whirl" => env!("CARGO_BIN_EXE_whirl"),
        "vibrate" => env!("CARGO_BIN_EXE_vibrate"),
        "web3d" => env!("CARGO_BIN_EXE_web3d"),
        "network" => env!("CARGO_BIN_EXE_network"),
        other => panic!("no command {other}"),
    }
}

fn run(command: &str, args: &[&str], dir: &Path) -> Output {
    Command::new(exe(command))
        .args(args)
        .arg("--no-record")
        .current_dir(dir)
        .output()
        .unwrap()
}

fn succeeded(out: &Output) {
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A CSV with a header and numbers (empty fields NaN; text fields left out).
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn read(path: &Path) -> Table {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        let header = lines.next().unwrap().split(',').map(String::from).collect();
        let rows = lines
            .map(|l| l.split(',').map(String::from).collect())
            .collect();
        Table { header, rows }
    }
    fn column(&self, name: &str) -> usize {
        self.header.iter().position(|h| h == name).unwrap()
    }
    fn number(&self, row: usize, name: &str) -> f64 {
        let text = &self.rows[row][self.column(name)];
        if text.is_empty() {
            f64::NAN
        } else {
            text.parse().unwrap()
        }
    }
    fn text(&self, row: usize, name: &str) -> &str {
        &self.rows[row][self.column(name)]
    }
    /// The rows whose `solver` column is `solver`.
    fn of_solver(&self, solver: &str) -> Vec<usize> {
        (0..self.rows.len())
            .filter(|&r| self.text(r, "solver") == solver)
            .collect()
    }
}

/// Figure 2's pumping (`shake` without a scene) at two tolerances: the turning points are
/// where eq. (29) puts them — each swing is symmetric about its centre h sin φ, so the
/// next turning point is x' = 2h sin φ − x — to within rtol times the amplitude, the
/// looser run needs fewer steps and lands measurably farther from them, and the first
/// half-swing (1 mm about φ₋'s centre) lasts half the small-amplitude period.
#[test]
fn rtol_sets_the_odes_accuracy_at_the_turning_points_of_figure_2() {
    let dir = tempfile::tempdir().unwrap();
    let shake = scene::load_shake(None, &Overrides::default()).unwrap();
    let p = &shake.params;
    let mut errors = Vec::new();
    let mut steps = Vec::new();
    // Measured: 8.2e-7 m at rtol 1e-4 and 3.8e-13 m at 1e-10 (atol = rtol/100), each
    // below rtol × the 0.1 m amplitude.
    for rtol in [1e-4, 1e-10] {
        let atol = rtol / 100.0;
        let (r, a) = (rtol.to_string(), atol.to_string());
        let out = run(
            "shake",
            &[
                "--solver", "ode", "--rtol", &r, "--atol", &a, "--events", "ev.csv", "--json",
                "run.json",
            ],
            dir.path(),
        );
        succeeded(&out);
        let summary = json(&dir.path().join("run.json"));
        assert_eq!(summary["scene"]["run"]["rtol"], rtol);
        assert_eq!(summary["scene"]["run"]["atol"], atol);
        steps.push(
            summary["solvers"]["ode"]["stats"]["steps"]
                .as_u64()
                .unwrap(),
        );
        let events = Table::read(&dir.path().join("ev.csv"));
        // Figure 2: 8 turning points in 0.5 s, the amplitude growing by 25 mm a cycle.
        assert_eq!(events.rows.len(), 8, "{:?}", events.rows);
        assert_eq!(
            summary["solvers"]["ode"]["events"]["by_kind"]["switch"], 8,
            "the JSON counts the CSV's events"
        );
        let mut x = shake.initial.x;
        let mut worst: f64 = 0.0;
        let mut amplitude: f64 = 0.0;
        for row in 0..events.rows.len() {
            assert_eq!(events.text(row, "kind"), "switch");
            assert_eq!(events.text(row, "solver"), "ode");
            // The posture of the swing that ends here, and the next one's: the strategy's.
            let before = events.number(row, "phi_before");
            x = 2.0 * p.leg_length * before.sin() - x;
            let found = events.number(row, "x");
            worst = worst.max((found - x).abs());
            amplitude = amplitude.max(x.abs());
            let after = events.number(row, "phi_after");
            let expected_after = if x > 0.0 { p.phi_minus } else { p.phi_plus };
            assert!(
                (after - expected_after).abs() < 1e-15,
                "row {row}: φ after {after}"
            );
        }
        assert!(
            worst < rtol * amplitude,
            "rtol {rtol:e}: turning points {worst:e} m from eq. (29)'s"
        );
        errors.push(worst);
        // The first half-swing: 1 mm about x = 0 at φ₋ = 0, half the small-amplitude period
        // to within the swing's nonlinearity, O((x0/z0)²) = 2.5e-5.
        let half_period = 0.5 / p.small_amplitude_frequency(p.phi_minus);
        let first = events.number(0, "t");
        assert!(
            ((first - half_period) / half_period).abs() < 1e-4,
            "first turning point at {first} s, half period {half_period} s"
        );
    }
    assert!(
        steps[0] < steps[1],
        "steps at rtol 1e-4 and 1e-10: {steps:?}"
    );
    assert!(
        errors[0] > 100.0 * errors[1],
        "turning-point errors at rtol 1e-4 and 1e-10: {errors:?}"
    );
}

/// The summary's numbers are the CSVs': each solver's end state is its CSV's last row, its
/// sample count the CSV's rows, the agreement's largest position error the largest
/// distance between the two CSVs' positions, and the statistics what the prose prints.
#[test]
fn json_summary_holds_the_numbers_the_csvs_and_the_summary_show() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(
        "whirl",
        &["--t-end", "2", "--csv", "w.csv", "--json", "w.json"],
        dir.path(),
    );
    succeeded(&out);
    let stdout = String::from_utf8(out.stdout).unwrap();
    let summary = json(&dir.path().join("w.json"));
    assert_eq!(summary["command"], "whirl");
    assert_eq!(summary["solver"], "both");
    assert_eq!(summary["end"], "completed");
    assert_eq!(summary["exit_code"], 0);
    assert!(summary["error"].is_null());
    assert_eq!(summary["scene"]["run"]["t_end"], 2.0);
    let mut positions = Vec::new();
    for solver in ["ode", "engine"] {
        let part = &summary["solvers"][solver];
        let csv = Table::read(&dir.path().join(format!("w-{solver}.csv")));
        assert_eq!(part["samples"], csv.rows.len() as u64);
        assert_eq!(part["end"]["kind"], "completed");
        let last = csv.rows.len() - 1;
        for (c, name) in csv.header.iter().enumerate() {
            let value = part["end_state"][name].as_f64().unwrap();
            assert_eq!(
                value,
                csv.rows[last][c].parse::<f64>().unwrap(),
                "{solver} {name}"
            );
        }
        positions.push(
            (0..csv.rows.len())
                .map(|r| ["x", "y", "z"].map(|c| csv.number(r, c)))
                .collect::<Vec<_>>(),
        );
    }
    let largest = positions[0]
        .iter()
        .zip(&positions[1])
        .map(|(o, e)| (0..3).map(|i| (e[i] - o[i]).powi(2)).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    let agreement = &summary["agreement"];
    let reported = agreement["max_position_error_m"].as_f64().unwrap();
    assert!(
        (reported - largest).abs() <= 1e-12 * largest,
        "{reported} vs {largest} from the CSVs"
    );
    assert_eq!(agreement["samples"], positions[0].len() as u64);
    assert!(stdout.contains(&format!("largest position error:       {reported:.3e} m")));
    let engine = &summary["solvers"]["engine"]["stats"];
    assert!(stdout.contains(&format!(
        "[engine: rapier, {} steps of {:.3e} s]",
        engine["steps"],
        engine["step"].as_f64().unwrap()
    )));
    let ode = &summary["solvers"]["ode"]["stats"];
    assert!(ode["steps"].as_u64().unwrap() > 0 && ode["rhs_evaluations"].as_u64().unwrap() > 0);
    assert!(ode["step"].is_null() && engine["rhs_evaluations"].is_null());
    assert!(stdout.contains("wrote w.json"));
}

/// `--json -` is the summary on stdout, alone: the prose goes to stderr.
#[test]
fn json_on_stdout_is_alone_there() {
    let dir = tempfile::tempdir().unwrap();
    let out = run("shake", &["--solver", "ode", "--json", "-"], dir.path());
    succeeded(&out);
    let summary: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["command"], "shake");
    assert!(summary["solvers"]["engine"].is_null());
    assert!(String::from_utf8_lossy(&out.stderr).contains("[ode]"));
}

/// A whirl carried above the web plane (θ = 1.3, θ̇ = 14 at ω = 9, as in
/// tests/engine_whirl.rs): each solver's contacts are the passages of its own CSV's z
/// above 0 — starting and ending within the sample interval before the first sample above
/// and below — at z = 0, and rising at most as high as the samples between show.
#[test]
fn events_list_the_whirls_contacts_with_the_web_of_both_solvers() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(
        "whirl",
        &[
            "--omega",
            "9",
            "--ic",
            "1.3,14,0,0",
            "--t-end",
            "3",
            "--csv",
            "w.csv",
            "--events",
            "ev.csv",
            "--json",
            "w.json",
        ],
        dir.path(),
    );
    succeeded(&out);
    let events = Table::read(&dir.path().join("ev.csv"));
    assert_eq!(
        events.header.join(","),
        "t,solver,kind,x,y,z,phi_before,phi_after,contact_end,max_height,strand,thread,segment,strain"
    );
    let summary = json(&dir.path().join("w.json"));
    let dt = 1e-3;
    for solver in ["ode", "engine"] {
        let csv = Table::read(&dir.path().join(format!("w-{solver}.csv")));
        let mut passages = Vec::new();
        let mut start = None;
        for r in 0..csv.rows.len() {
            let (t, z) = (csv.number(r, "t"), csv.number(r, "z"));
            match (z > 0.0, start) {
                (true, None) => start = Some((t, z)),
                (true, Some((t0, top))) => start = Some((t0, f64::max(top, z))),
                (false, Some((t0, top))) => {
                    passages.push((t0, t, top));
                    start = None;
                }
                _ => {}
            }
        }
        let rows = events.of_solver(solver);
        assert!(
            !passages.is_empty(),
            "{solver}: this start reaches the web plane"
        );
        assert_eq!(rows.len(), passages.len(), "{solver}: {passages:?}");
        assert_eq!(
            summary["solvers"][solver]["events"]["by_kind"]["contact"],
            rows.len() as u64
        );
        for (&row, &(t0, t1, top)) in rows.iter().zip(&passages) {
            assert_eq!(events.text(row, "kind"), "contact");
            let (start, end) = (events.number(row, "t"), events.number(row, "contact_end"));
            assert!(
                start > t0 - dt - 1e-9 && start <= t0 + 1e-9,
                "{solver}: {start} vs {t0}"
            );
            assert!(
                end > t1 - dt - 1e-9 && end <= t1 + 1e-9,
                "{solver}: {end} vs {t1}"
            );
            assert_eq!(
                events.number(row, "z"),
                0.0,
                "{solver}: contacts are on the plane"
            );
            let height = events.number(row, "max_height");
            assert!(height >= top && height > 0.0, "{solver}: {height} vs {top}");
        }
    }
}

/// Bad tolerances exit 2 naming the flag, the key and the allowed range, and write
/// nothing; a tolerance where no solver has one is refused the same way.
#[test]
fn bad_tolerances_are_refused_with_the_key_and_range() {
    let dir = tempfile::tempdir().unwrap();
    let cases: &[(&str, &[&str], &[&str])] = &[
        (
            "shake",
            &["--rtol", "0"],
            &["--rtol", "run.rtol", "[1e-14, 1e-2]"],
        ),
        (
            "whirl",
            &["--rtol", "0.5"],
            &["--rtol", "run.rtol", "[1e-14, 1e-2]"],
        ),
        (
            "vibrate",
            &["--rtol", "nan"],
            &["--rtol", "run.rtol", "[1e-14, 1e-2]"],
        ),
        (
            "web3d",
            &["--rtol", "-0.001"],
            &["--rtol", "run.rtol", "[1e-14, 1e-2]"],
        ),
        (
            "shake",
            &["--atol", "1e-20"],
            &["--atol", "run.atol", "[1e-18, 1e-2]"],
        ),
        (
            "whirl",
            &["--atol", "inf"],
            &["--atol", "run.atol", "[1e-18, 1e-2]"],
        ),
        (
            "whirl",
            &["--solver", "engine", "--rtol", "1e-8"],
            &["--rtol", "--solver engine", "--dt"],
        ),
        (
            "network",
            &["--atol", "1e-9"],
            &["--atol", "Verlet", "fixed step"],
        ),
    ];
    for (command, args, named) in cases {
        let mut all = args.to_vec();
        all.extend([
            "--json", "out.json", "--events", "ev.csv", "--csv", "out.csv",
        ]);
        let out = run(command, &all, dir.path());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{command} {args:?}: {stderr}");
        for word in *named {
            assert!(
                stderr.contains(word),
                "{command} {args:?}: {stderr} lacks {word}"
            );
        }
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert!(left.is_empty(), "{command} {args:?} wrote {left:?}");
    }
    // An output whose folder is missing is refused before the run, as --csv's.
    for flag in ["--json", "--events"] {
        let out = run("shake", &[flag, "no/such/dir/out"], dir.path());
        assert_eq!(out.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&out.stderr).contains(flag));
        assert!(!dir.path().join("no").exists());
    }
}

/// Every command with an ODE solver takes the flags: the run's summary says the values it
/// ran with.
#[test]
fn every_ode_command_runs_with_the_tolerances_given() {
    let dir = tempfile::tempdir().unwrap();
    for command in ["shake", "whirl", "vibrate", "web3d"] {
        let out = run(
            command,
            &[
                "--solver", "ode", "--t-end", "0.05", "--rtol", "1e-7", "--atol", "1e-9", "--json",
                "s.json",
            ],
            dir.path(),
        );
        succeeded(&out);
        let summary = json(&dir.path().join("s.json"));
        assert_eq!(summary["command"], command);
        assert_eq!(summary["scene"]["run"]["rtol"], 1e-7, "{command}");
        assert_eq!(summary["scene"]["run"]["atol"], 1e-9, "{command}");
    }
}

/// Figure 5a's three strings (`vibrate` without a scene): every strand event is where the
/// event function of eq. (15)'s kink is zero — the strand at its natural length ℓ₀ — at
/// the body's position the events file gives.
#[test]
fn events_list_the_strands_going_slack_or_taut_where_they_reach_their_natural_length() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(
        "vibrate",
        &["--solver", "ode", "--t-end", "1", "--events", "ev.csv"],
        dir.path(),
    );
    succeeded(&out);
    let vibrate = scene::load_vibrate(None, &Overrides::default()).unwrap();
    let webdyn::model::vibrate::Web::Strands(web) = &vibrate.web else {
        panic!("Figure 5a is a web of strands");
    };
    let events = Table::read(&dir.path().join("ev.csv"));
    assert!(!events.rows.is_empty(), "Figure 5a's strands go slack");
    for row in 0..events.rows.len() {
        assert_eq!(events.text(row, "kind"), "strand");
        let strand: usize = events.text(row, "strand").parse().unwrap();
        let (x, y) = (events.number(row, "x"), events.number(row, "y"));
        let off = web.strand_length(strand, x, y) - web.natural_length;
        // The root is located to the solver's tolerance (rtol 1e-10 of ~5 cm).
        assert!(
            off.abs() < 1e-10,
            "row {row}: strand {strand} {off:e} m from ℓ₀"
        );
        assert_eq!(events.number(row, "z"), 0.0);
    }
}

/// A run stopped by SIGTERM (a batch scheduler's time limit) still writes its summary,
/// which says so: the run's and each solver's end `interrupted`, exit code 1 — the
/// command's — and the events located before the stop.
#[test]
fn json_of_an_interrupted_run_says_interrupted_and_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    let child = Command::new(exe("whirl"))
        .args([
            "--t-end",
            "100000",
            "--sample-dt",
            "0.5",
            "--no-record",
            "--json",
            "w.json",
            "--events",
            "ev.csv",
        ])
        .current_dir(dir.path())
        .stderr(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let sent = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary = json(&dir.path().join("w.json"));
    assert_eq!(summary["end"], "interrupted");
    assert_eq!(summary["exit_code"], 1);
    assert!(summary["error"].as_str().unwrap().contains("interrupted"));
    for solver in ["ode", "engine"] {
        let end = &summary["solvers"][solver]["end"];
        assert_eq!(end["kind"], "interrupted", "{solver}: {end}");
        let t = end["t"].as_f64().unwrap();
        assert!(t > 0.0 && t < 100_000.0, "{solver} stopped at {t} s");
    }
    // The events file was written too, with its header.
    let events = Table::read(&dir.path().join("ev.csv"));
    assert_eq!(events.header[0], "t");
}
