//! The `sweep` command: a spec over scene keys becomes one CSV row per grid point; shards
//! merged, thread counts and resumed runs all give the single run's bytes; bad specs are
//! exit 2 naming the key with nothing written; a failing point is a row with its reason.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn sweep(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sweep"))
        .args(args)
        .output()
        .unwrap()
}

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn run_to(spec: &Path, out: &Path, extra: &[&str]) {
    let mut args = vec![spec.to_str().unwrap(), "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = sweep(&args);
    assert!(o.status.success(), "{}", text(&o));
}

fn small() -> PathBuf {
    repo("tests/slurm/small.toml")
}

/// The sidecar of the sweep table `csv` (its metadata: spec, digest, units).
fn meta(csv: &Path) -> PathBuf {
    webdyn::sweep::table::meta_path(csv)
}

#[test]
fn four_shards_merged_equal_the_single_run_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let single = dir.path().join("single.csv");
    run_to(&small(), &single, &[]);
    let mut shards = Vec::new();
    for i in 0..4 {
        let shard = dir.path().join(format!("s{i}.csv"));
        run_to(&small(), &shard, &["--shard", &format!("{i}/4")]);
        shards.push(shard);
    }
    let merged = dir.path().join("merged.csv");
    let mut args = vec!["merge", merged.to_str().unwrap()];
    // Given out of order: the merge orders the points.
    for s in shards.iter().rev() {
        args.push(s.to_str().unwrap());
    }
    let o = sweep(&args);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(
        std::fs::read(&merged).unwrap(),
        std::fs::read(&single).unwrap()
    );
    // The sidecar too: the metadata of a merged table is the single run's.
    assert_eq!(
        std::fs::read(meta(&merged)).unwrap(),
        std::fs::read(meta(&single)).unwrap()
    );
    // A missing shard is refused, and nothing is written.
    let partial = dir.path().join("partial.csv");
    let o = sweep(&[
        "merge",
        partial.to_str().unwrap(),
        shards[0].to_str().unwrap(),
        shards[2].to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("missing"), "{}", text(&o));
    assert!(!partial.exists());
    // The same shard twice is refused.
    let o = sweep(&[
        "merge",
        partial.to_str().unwrap(),
        shards[0].to_str().unwrap(),
        shards[0].to_str().unwrap(),
        shards[1].to_str().unwrap(),
        shards[2].to_str().unwrap(),
        shards[3].to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(!partial.exists());
}

#[test]
fn rows_do_not_depend_on_the_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let (one, two) = (dir.path().join("1.csv"), dir.path().join("2.csv"));
    run_to(&small(), &one, &["--threads", "1"]);
    run_to(&small(), &two, &["--threads", "2"]);
    assert_eq!(std::fs::read(&one).unwrap(), std::fs::read(&two).unwrap());
    let text = std::fs::read_to_string(&one).unwrap();
    let rows: Vec<&str> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .collect();
    assert_eq!(rows.len(), 24, "12 ω × 2 starts");
    for (i, row) in rows.iter().enumerate() {
        assert!(row.starts_with(&format!("{i},")), "row {i}: {row}");
    }
}

#[test]
fn a_run_cut_in_the_middle_of_a_row_resumes_to_the_same_file() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole.csv");
    run_to(&small(), &whole, &[]);
    let bytes = std::fs::read(&whole).unwrap();
    for cut in [bytes.len() / 3, bytes.len() / 2 + 7, bytes.len() - 3] {
        let part = dir.path().join(format!("part{cut}.csv"));
        std::fs::write(&part, &bytes[..cut]).unwrap();
        // Without its sidecar (the spec digest) a table is not resumed, and is kept.
        let o = sweep(&[
            small().to_str().unwrap(),
            "--out",
            part.to_str().unwrap(),
            "--resume",
        ]);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert!(text(&o).contains("sidecar"), "{}", text(&o));
        assert_eq!(std::fs::read(&part).unwrap(), &bytes[..cut]);
        std::fs::copy(meta(&whole), meta(&part)).unwrap();
        run_to(&small(), &part, &["--resume"]);
        assert_eq!(std::fs::read(&part).unwrap(), bytes, "cut at byte {cut}");
    }
    // Without --resume an existing output is refused, and kept.
    let o = sweep(&[small().to_str().unwrap(), "--out", whole.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert_eq!(std::fs::read(&whole).unwrap(), bytes);
}

#[cfg(unix)]
#[test]
fn sigterm_keeps_the_finished_rows_and_resume_completes_them() {
    let dir = tempfile::tempdir().unwrap();
    // Long enough to be mid-way when the signal comes: 20 s whirls.
    let spec = dir.path().join("long.toml");
    std::fs::write(
        &spec,
        "motion = \"whirl\"\noutcomes = [\"z_max_m\", \"touches_web\"]\n[base.run]\nt_end = 20.0\n\
         [axes]\n\"whirl.omega\" = { from = 5.0, to = 13.0, n = 400 }\n",
    )
    .unwrap();
    let whole = dir.path().join("whole.csv");
    run_to(&spec, &whole, &[]);
    let out = dir.path().join("cut.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_sweep"))
        .args([
            spec.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--threads",
            "1",
        ])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(400));
    unsafe_kill(child.id(), 15);
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(1), "SIGTERM is a stopped run, exit 1");
    let cut = std::fs::read(&out).unwrap();
    let full = std::fs::read(&whole).unwrap();
    assert!(cut.len() < full.len(), "the run was stopped before the end");
    assert_eq!(
        &full[..cut.len()],
        &cut[..],
        "what it kept is a prefix of the run"
    );
    run_to(&spec, &out, &["--resume"]);
    assert_eq!(std::fs::read(&out).unwrap(), full);
}

#[cfg(unix)]
fn unsafe_kill(pid: u32, signal: i32) {
    // No libc dependency: the kill command sends the signal.
    let status = Command::new("kill")
        .args([format!("-{signal}"), pid.to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

fn bad_spec(body: &str) -> (Output, PathBuf) {
    let dir = tempfile::tempdir().unwrap().keep();
    let spec = dir.join("bad.toml");
    std::fs::write(&spec, body).unwrap();
    let out = dir.join("out.csv");
    let o = sweep(&[spec.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    (o, out)
}

#[test]
fn bad_specs_exit_2_naming_the_key_and_write_nothing() {
    let cases = [
        (
            "motion = \"whirl\"\noutcomes = [\"z_max_m\"]\n[axes]\n\"whirl.omegaa\" = [8, 9]\n",
            "omegaa",
        ),
        (
            "motion = \"whirl\"\noutcomes = [\"z_max_m\"]\n[axes]\n\"whirl.omega\" = []\n",
            "empty axis",
        ),
        (
            "motion = \"whirl\"\noutcomes = [\"orbit_class\"]\n[axes]\n\"whirl.omega\" = [8, 9]\n",
            "orbit_class",
        ),
        (
            "motion = \"whirl\"\noutcomes = [\"engine_steps\"]\n[axes]\n\"whirl.omega\" = [8, 9]\n",
            "engine_steps",
        ),
        (
            "motion = \"whirl\"\noutcomes = [\"z_max_m\"]\n[axes]\n\"whirl.leg_length\" = [0.05, -1]\n",
            "whirl.leg_length",
        ),
        (
            "motion = \"whirl\"\noutcomes = [\"z_max_m\"]\n[axes]\n\"whirl.omega\" = { from = 1, to = 2, n = 0 }\n",
            "n",
        ),
        (
            "motion = \"swing\"\noutcomes = [\"z_max_m\"]\n[axes]\n\"whirl.omega\" = [8]\n",
            "swing",
        ),
    ];
    for (body, named) in cases {
        let (o, out) = bad_spec(body);
        assert_eq!(o.status.code(), Some(2), "{body}: {}", text(&o));
        assert!(text(&o).contains(named), "{body}: {}", text(&o));
        assert!(
            text(&o).contains("bad.toml"),
            "names the file: {}",
            text(&o)
        );
        assert!(!out.exists(), "{body}: nothing written");
        assert!(!meta(&out).exists(), "{body}: no sidecar written");
    }
}

#[test]
fn a_point_that_fails_is_a_row_with_its_reason() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("mixed.toml");
    // Each value is valid alone; t_end = 0.5 with sample_dt = 1 is not.
    std::fs::write(
        &spec,
        "motion = \"whirl\"\noutcomes = [\"z_max_m\"]\n[axes]\n\"run.t_end\" = [0.5, 2.0]\n\
         \"run.sample_dt\" = [0.001, 1.0]\n",
    )
    .unwrap();
    let out = dir.path().join("out.csv");
    run_to(&spec, &out, &[]);
    let text = std::fs::read_to_string(&out).unwrap();
    let rows: Vec<&str> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .collect();
    assert_eq!(rows.len(), 4);
    assert!(rows[1].starts_with("1,0.5,1.0,failed,,"), "{}", rows[1]);
    assert!(rows[1].contains("run.sample_dt"), "{}", rows[1]);
    for i in [0, 2, 3] {
        assert!(rows[i].contains(",ok,"), "{}", rows[i]);
        assert!(rows[i].ends_with(",none"), "{}", rows[i]);
    }
}

#[test]
fn the_whirl_contacts_spec_reproduces_the_reports_csv() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("whirl-contacts.csv");
    run_to(&repo("sweeps/whirl-contacts.toml"), &out, &[]);
    let committed = repo("docs/report/sweeps/whirl-contacts.csv");
    assert_eq!(
        std::fs::read(&out).unwrap(),
        std::fs::read(&committed).unwrap(),
        "`sweep sweeps/whirl-contacts.toml` must write the committed report's CSV (regenerate the report after changing the model)"
    );
    // The Jacobi bound holds on every run: an excluded start never touches the web, and no
    // run climbs above its bound (by more than the solver's tolerance).
    let results = webdyn::sweep::table::Results::read(&out).unwrap();
    let excluded = results.flags("excluded_by_jacobi");
    let touches = results.flags("touches_web");
    let z_max = results.numbers("z_max_m");
    let bound = results.numbers("z_bound_m");
    assert!(excluded.iter().filter(|e| **e).count() > 0);
    for i in 0..excluded.len() {
        assert!(!(excluded[i] && touches[i]), "row {i}");
        if let (Some(z), Some(b)) = (z_max[i], bound[i]) {
            assert!(
                z <= b + 1e-9,
                "row {i}: z_max {z} above the Jacobi bound {b}"
            );
        }
    }
}

#[test]
fn regular_webs_linear_frequencies_are_eq_16() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("freq.toml");
    std::fs::write(
        &spec,
        "motion = \"vibrate\"\noutcomes = [\"linear_frequency_x_hz\", \"linear_frequency_y_hz\"]\n\
         [base.run]\nt_end = 0.01\n[axes]\n\"vibrate.strings\" = { from = 3, to = 9, n = 4 }\n\
         \"vibrate.stretch\" = [0.01, 0.03]\n",
    )
    .unwrap();
    let out = dir.path().join("out.csv");
    run_to(&spec, &out, &[]);
    let r = webdyn::sweep::table::Results::read(&out).unwrap();
    let (n, a) = (r.numbers("vibrate.strings"), r.numbers("vibrate.stretch"));
    let (fx, fy) = (
        r.numbers("linear_frequency_x_hz"),
        r.numbers("linear_frequency_y_hz"),
    );
    let web = webdyn::model::vibrate::StrandWeb::paper();
    assert_eq!(n.len(), 8);
    for i in 0..n.len() {
        let expected = webdyn::model::vibrate::StrandWeb::regular_frequency(
            n[i].unwrap() as usize,
            web.mass,
            web.stiffness[0],
            web.natural_length,
            a[i].unwrap(),
        );
        for f in [fx[i].unwrap(), fy[i].unwrap()] {
            assert!(
                (f / expected - 1.0).abs() < 1e-12,
                "N = {:?}: {f} vs {expected}",
                n[i]
            );
        }
    }
}

#[test]
fn slurm_scripts_run_the_shards_and_merge_after_them() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("small.csv");
    let o = sweep(&[
        "slurm",
        small().to_str().unwrap(),
        "--tasks",
        "4",
        "--time",
        "0:10:00",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let array = std::fs::read_to_string(dir.path().join("small.sbatch")).unwrap();
    let merge = std::fs::read_to_string(dir.path().join("small.merge.sbatch")).unwrap();
    assert!(array.contains("#SBATCH --array=0-3"), "{array}");
    assert!(array.contains("#SBATCH --time=0:10:00"), "{array}");
    assert!(
        array.contains("--shard \"${SLURM_ARRAY_TASK_ID}/4\" --resume"),
        "{array}"
    );
    assert!(merge.contains(" merge "), "{merge}");
    for i in 0..4 {
        assert!(
            merge.contains(&format!("small.shard-{i}-of-4.csv")),
            "{merge}"
        );
    }
    // A Parquet merge: the merge job passes --format parquet; the shards stay CSV.
    let o = sweep(&[
        "slurm",
        small().to_str().unwrap(),
        "--tasks",
        "4",
        "--out",
        dir.path().join("small.parquet").to_str().unwrap(),
        "--format",
        "parquet",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let merge = std::fs::read_to_string(dir.path().join("small.merge.sbatch")).unwrap();
    assert!(merge.contains(" --format parquet "), "{merge}");
    assert!(merge.contains("small.parquet"), "{merge}");
    assert!(merge.contains("small.shard-3-of-4.csv"), "{merge}");
    // More tasks than points is refused.
    let o = sweep(&["slurm", small().to_str().unwrap(), "--tasks", "100"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
}

/// Issue 22, item 7: the options clusters ask for. Before, `--mem` was refused as an
/// unknown flag, and there was no account, QoS, constraint, pass-through, signal before the
/// time limit, throttle, or merge job of its own; each value is checked (as defect 13 of
/// issue 23 asks: nothing that could become a shell line) and quoted.
#[test]
fn slurm_takes_the_options_clusters_use() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("small.csv");
    let spec = small();
    let base = [
        "slurm",
        spec.to_str().unwrap(),
        "--tasks",
        "4",
        "--out",
        out.to_str().unwrap(),
    ];
    let with = |extra: &[&str]| {
        let mut args: Vec<&str> = base.to_vec();
        args.extend_from_slice(extra);
        sweep(&args)
    };
    let o = with(&[
        "--partition",
        "compute",
        "--time",
        "1:00:00",
        "--mem",
        "4G",
        "--account",
        "proj-42",
        "--qos",
        "normal",
        "--constraint",
        "avx2&ib",
        "--max-running",
        "2",
        "--sbatch-option=--gres=gpu:1",
        "--sbatch-option=--exclusive",
        "--merge-time",
        "0:10:00",
        "--merge-partition",
        "short",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let array = std::fs::read_to_string(dir.path().join("small.sbatch")).unwrap();
    let merge = std::fs::read_to_string(dir.path().join("small.merge.sbatch")).unwrap();
    for line in [
        "#SBATCH --array=0-3%2\n",
        "#SBATCH --partition=compute\n",
        "#SBATCH --time=1:00:00\n",
        "#SBATCH --mem=\"4G\"\n",
        "#SBATCH --account=\"proj-42\"\n",
        "#SBATCH --qos=\"normal\"\n",
        "#SBATCH --constraint=\"avx2&ib\"\n",
        "#SBATCH --signal=\"B:TERM@120\"\n",
        "#SBATCH --gres=\"gpu:1\"\n",
        "#SBATCH --exclusive\n",
    ] {
        assert!(array.contains(line), "array lacks {line:?}: {array}");
    }
    for line in [
        "#SBATCH --partition=short\n",
        "#SBATCH --time=0:10:00\n",
        "#SBATCH --mem=\"4G\"\n",
        "#SBATCH --account=\"proj-42\"\n",
    ] {
        assert!(merge.contains(line), "merge lacks {line:?}: {merge}");
    }
    for absent in ["--signal", "--gres", "--constraint", "1:00:00", "compute"] {
        assert!(!merge.contains(absent), "merge has {absent:?}: {merge}");
    }
    // --signal none leaves Slurm's own; another is written as given.
    let o = with(&["--signal", "none"]);
    assert!(o.status.success(), "{}", text(&o));
    let array = std::fs::read_to_string(dir.path().join("small.sbatch")).unwrap();
    assert!(!array.contains("--signal"), "{array}");
    let o = with(&["--signal", "USR1@300"]);
    assert!(o.status.success(), "{}", text(&o));
    let array = std::fs::read_to_string(dir.path().join("small.sbatch")).unwrap();
    assert!(array.contains("#SBATCH --signal=\"USR1@300\"\n"), "{array}");
    // Every value is checked: nothing that could end the line, or set what the script sets.
    std::fs::remove_file(dir.path().join("small.sbatch")).unwrap();
    for (flag, value) in [
        ("--mem", "4G\ntouch x"),
        ("--mem", "lots"),
        ("--account", "a b"),
        ("--qos", "q\""),
        ("--constraint", "x\ny"),
        ("--signal", "TERM@now"),
        ("--sbatch-option", "--array=0-9"),
        ("--sbatch-option", "gres=gpu:1"),
        ("--sbatch-option", "--gres=\"x\nrm -rf /\""),
        ("--merge-time", "1h"),
        ("--merge-partition", "p;q"),
        ("--max-running", "0"),
    ] {
        let arg = format!("{flag}={value}");
        let o = with(&[&arg]);
        assert_eq!(o.status.code(), Some(2), "{arg:?} accepted: {}", text(&o));
        assert!(
            !dir.path().join("small.sbatch").exists(),
            "{arg:?}: a script was written"
        );
    }
}

#[test]
fn a_polar_start_is_the_cartesian_start_it_names() {
    let origin = Path::new("polar.toml");
    let scene = webdyn::scene::load_vibrate_from(
        Some(origin),
        Some("[vibrate]\nstart = { radius = 0.03, angle_deg = 30.0, speed = 0.1 }\n"),
        &webdyn::scene::Overrides::default(),
    )
    .unwrap();
    let (s, c) = 30f64.to_radians().sin_cos();
    let i = scene.initial;
    for (got, want) in [
        (i.x, 0.03 * c),
        (i.y, 0.03 * s),
        (i.vx, -0.1 * s),
        (i.vy, 0.1 * c),
    ] {
        assert!((got - want).abs() < 1e-15, "{got} vs {want}");
    }
    // The tangential speed is perpendicular to the radius: no radial velocity.
    assert!((i.x * i.vx + i.y * i.vy).abs() < 1e-15);
}

/// Issue 22, item 4: the table opens with no reader options. Its first line is the column
/// row (no `#` lines, which made `pandas.read_csv` fail), the metadata is in the sidecar,
/// and a column's type does not depend on the grid: `whirl.omega` over `[8, 9]` and over an
/// integer range is written as floats (`8.0`), as over floats; `reason` is `none` on an
/// ok row. Before, the first two grids gave an integer column and `reason` was empty.
#[test]
fn tables_have_a_column_row_first_a_sidecar_and_grid_independent_types() {
    let dir = tempfile::tempdir().unwrap();
    let mut omegas = Vec::new();
    for (name, axis) in [
        ("list", "[8, 9]"),
        ("range", "{ from = 8, to = 10, n = 3 }"),
        ("floats", "[8.0, 9.5]"),
    ] {
        let spec = dir.path().join(format!("{name}.toml"));
        std::fs::write(
            &spec,
            format!(
                "motion = \"whirl\"\noutcomes = [\"z_max_m\", \"contacts\"]\n[base.run]\nt_end = 0.2\n\
                 [axes]\n\"whirl.omega\" = {axis}\n"
            ),
        )
        .unwrap();
        let out = dir.path().join(format!("{name}.csv"));
        run_to(&spec, &out, &[]);
        let text = std::fs::read_to_string(&out).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next(),
            Some("point,whirl.omega,status,z_max_m,contacts,reason")
        );
        for line in lines {
            let cells: Vec<&str> = line.split(',').collect();
            assert!(cells[1].contains('.'), "{name}: a float axis cell: {line}");
            assert!(cells[3].contains(['.', 'e']), "{name}: a float: {line}");
            assert!(cells[4].parse::<u64>().is_ok(), "{name}: a count: {line}");
            assert_eq!((cells[2], cells[5]), ("ok", "none"), "{name}: {line}");
            omegas.push(cells[1].to_string());
        }
        let meta = webdyn::sweep::table::Meta::read(&out).unwrap().unwrap();
        let names: Vec<&str> = meta.columns.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "point",
                "whirl.omega",
                "status",
                "z_max_m",
                "contacts",
                "reason"
            ]
        );
        assert_eq!(meta.columns[1].dtype.as_deref(), Some("float64"), "{name}");
        assert_eq!(meta.columns[3].unit, "m");
        assert_eq!(meta.points, text.lines().count() - 1);
    }
    assert_eq!(
        omegas,
        ["8.0", "9.0", "8.0", "9.0", "10.0", "8.0", "9.5"],
        "the spec's values, as floats"
    );
}

/// An integer scene key keeps integer cells: `vibrate.strings` refuses a float, so the
/// probe of `Spec::float_axes` leaves it int64.
#[test]
fn an_integer_scene_key_stays_an_integer_column() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("n.toml");
    std::fs::write(
        &spec,
        "motion = \"vibrate\"\noutcomes = [\"linear_frequency_x_hz\"]\n[base.run]\nt_end = 0.01\n\
         [axes]\n\"vibrate.strings\" = [3, 4]\n",
    )
    .unwrap();
    let out = dir.path().join("n.csv");
    run_to(&spec, &out, &[]);
    let text = std::fs::read_to_string(&out).unwrap();
    let cells: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    assert_eq!(cells, ["3", "4"]);
    let meta = webdyn::sweep::table::Meta::read(&out).unwrap().unwrap();
    assert_eq!(meta.columns[1].dtype.as_deref(), Some("int64"));
}

/// A table of the old format (metadata in `#` lines) is refused by --resume and merge
/// with the reason, and left as it was.
#[test]
fn old_tables_with_comment_lines_are_refused_by_resume_and_merge() {
    let dir = tempfile::tempdir().unwrap();
    let old = dir.path().join("old.csv");
    let old_text = "# webdyn sweep small.toml: motion whirl, solver ode\n# points = 24\n\
                point,whirl.omega,whirl.initial[1],status,z_max_m,reason\n0,5,0.01,ok,0.1,\n";
    std::fs::write(&old, old_text).unwrap();
    let o = sweep(&[
        small().to_str().unwrap(),
        "--out",
        old.to_str().unwrap(),
        "--resume",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("older webdyn"), "{}", text(&o));
    let merged = dir.path().join("m.csv");
    let o = sweep(&["merge", merged.to_str().unwrap(), old.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("older webdyn"), "{}", text(&o));
    assert_eq!(std::fs::read_to_string(&old).unwrap(), old_text);
    assert!(!merged.exists());
}

/// `--format parquet`: the run and the merge of four CSV shards write the same Parquet
/// file byte for byte, leave no working file behind, and refuse --resume and --shard
/// (which need the CSV) with exit 2.
#[test]
fn parquet_tables_from_a_run_and_from_merged_shards_are_equal() {
    let dir = tempfile::tempdir().unwrap();
    let single = dir.path().join("single.parquet");
    run_to(&small(), &single, &["--format", "parquet"]);
    let bytes = std::fs::read(&single).unwrap();
    assert_eq!(&bytes[..4], b"PAR1");
    assert_eq!(&bytes[bytes.len() - 4..], b"PAR1");
    let listed = |dir: &Path| {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    };
    assert_eq!(
        listed(dir.path()),
        ["single.parquet"],
        "no working file left"
    );
    // Refused without --force; replaced with it.
    let o = sweep(&[
        small().to_str().unwrap(),
        "--out",
        single.to_str().unwrap(),
        "--format",
        "parquet",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    run_to(&small(), &single, &["--format", "parquet", "--force"]);
    assert_eq!(std::fs::read(&single).unwrap(), bytes);
    let mut args = vec!["merge".to_string()];
    let merged = dir.path().join("merged.parquet");
    args.push(merged.to_str().unwrap().into());
    for i in 0..4 {
        let shard = dir.path().join(format!("s{i}.csv"));
        run_to(&small(), &shard, &["--shard", &format!("{i}/4")]);
        args.push(shard.to_str().unwrap().into());
    }
    args.extend(["--format".into(), "parquet".into()]);
    let o = sweep(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(std::fs::read(&merged).unwrap(), bytes);
    for extra in [&["--resume"][..], &["--shard", "0/2"]] {
        let out = dir.path().join("refused.parquet");
        let mut args = vec![
            small().to_str().unwrap().to_string(),
            "--out".into(),
            out.to_str().unwrap().into(),
            "--format".into(),
            "parquet".into(),
        ];
        args.extend(extra.iter().map(|s| s.to_string()));
        let o = sweep(&args.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", text(&o));
        assert!(
            text(&o).to_lowercase().contains("csv"),
            "{extra:?}: {}",
            text(&o)
        );
        assert!(!out.exists());
    }
}

/// Every spec shipped in `sweeps/` is a valid grid for its motion (keys, values, measures),
/// the network's included: a spec that drifted from its scene keys would fail only when a
/// user ran it.
#[test]
fn every_shipped_spec_is_accepted() {
    let mut specs: Vec<PathBuf> = std::fs::read_dir(repo("sweeps"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    specs.sort();
    assert!(specs.iter().any(|p| p.ends_with("network-radials.toml")));
    assert!(specs.iter().any(|p| p.ends_with("network-pump.toml")));
    for spec in &specs {
        if let Err(e) = webdyn::sweep::load(spec) {
            panic!("{}: {e}", spec.display());
        }
    }
}

/// Before: no sweep spec for the whole web. `sweeps/network-radials.toml` runs, and its row
/// at 8 radials — the default orb web — has the lowest frequency that `network --modes 1`
/// computes for the default scene through its own path (the modes CSV).
#[test]
fn the_network_radials_spec_runs_and_agrees_with_the_network_command() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("radials.csv");
    run_to(&repo("sweeps/network-radials.toml"), &out, &[]);
    let mut table = csv::Reader::from_path(&out).unwrap();
    let headers = table.headers().unwrap().clone();
    let col = |name: &str| headers.iter().position(|h| h == name).unwrap();
    let (radials, mode, sag, ok) = (
        col("network.radials"),
        col("first_mode_hz"),
        col("hub_sag_m"),
        col("status"),
    );
    let rows: Vec<csv::StringRecord> = table.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 5);
    for row in &rows {
        assert_eq!(&row[ok], "ok", "{row:?}");
        let sag: f64 = row[sag].parse().unwrap();
        assert!(sag > 0.0 && sag < 0.01, "{row:?}");
    }
    let eight = rows
        .iter()
        .find(|r| r[radials].parse::<f64>() == Ok(8.0))
        .unwrap();
    let swept: f64 = eight[mode].parse().unwrap();
    let modes = dir.path().join("modes.csv");
    let o = Command::new(env!("CARGO_BIN_EXE_network"))
        .args([
            "--solver",
            "ode",
            "--t-end",
            "0.02",
            "--no-record",
            "--modes",
            "1",
        ])
        .arg("--modes-csv")
        .arg(&modes)
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let mut m = csv::Reader::from_path(&modes).unwrap();
    let first = m.records().next().unwrap().unwrap();
    let direct: f64 = first[1].parse().unwrap();
    assert!(
        (swept - direct).abs() <= 1e-9 * direct,
        "sweep {swept} Hz, network --modes {direct} Hz"
    );
}
