//! The engine on the command line: `--solver engine|ode|both`, `--dt`, the CSV naming with
//! both solvers, and the continuum web refused for the engine.

use std::process::Command;

fn run(bin: &str, args: &[&str]) -> std::process::Output {
    Command::new(bin)
        .args(args)
        .output()
        .expect("the binary runs")
}

#[test]
fn both_solvers_write_stem_ode_and_stem_engine_csv_beside_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("run.csv");
    let out = run(
        env!("CARGO_BIN_EXE_shake"),
        &["--solver", "both", "--csv", file.to_str().unwrap()],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!file.exists());
    for solver in ["ode", "engine"] {
        let text = std::fs::read_to_string(dir.path().join(format!("run-{solver}.csv"))).unwrap();
        assert!(text.starts_with("t,x,vx,phi"), "{solver}: {}", &text[..40]);
        assert_eq!(
            text.lines().count(),
            1 + 501,
            "{solver}: header + 0.5 s of 1 ms samples"
        );
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("largest position error"), "{stdout}");
    assert!(stdout.contains("first-integral drift"), "{stdout}");
}

#[test]
fn one_solver_writes_the_csv_file_itself() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("whirl.csv");
    let out = run(
        env!("CARGO_BIN_EXE_whirl"),
        &[
            "--solver",
            "engine",
            "--t-end",
            "1",
            "--dt",
            "0.0005",
            "--csv",
            file.to_str().unwrap(),
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.starts_with("t,x,y,z,theta,zeta,pivot_x,pivot_y"));
    assert!(String::from_utf8_lossy(&out.stdout).contains("2000 steps of 5.000e-4 s"));
}

#[test]
fn engine_on_the_continuum_web_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("v.csv");
    let out = run(
        env!("CARGO_BIN_EXE_vibrate"),
        &[
            "--strings",
            "inf",
            "--solver",
            "engine",
            "--csv",
            file.to_str().unwrap(),
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("ODE-only"), "{stderr}");
    assert!(
        std::fs::read_dir(dir.path()).unwrap().next().is_none(),
        "nothing written"
    );
}

#[test]
fn help_documents_the_solver_step_and_csv_naming() {
    let out = run(env!("CARGO_BIN_EXE_vibrate"), &["--help"]);
    let help = String::from_utf8_lossy(&out.stdout);
    for needle in [
        "--solver",
        "--dt",
        "<stem>-ode.csv",
        "ODE-only",
        "[default: both]",
    ] {
        assert!(help.contains(needle), "--help lacks {needle}:\n{help}");
    }
}

#[test]
fn web3d_runs_its_default_scene_with_both_solvers_and_writes_the_contract_csv() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("run.csv");
    let out = run(
        env!("CARGO_BIN_EXE_web3d"),
        &[
            "--t-end",
            "0.5",
            "--no-record",
            "--csv",
            file.to_str().unwrap(),
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for solver in ["ode", "engine"] {
        let text = std::fs::read_to_string(dir.path().join(format!("run-{solver}.csv"))).unwrap();
        assert!(
            text.starts_with("t,x,y,z,vx,vy,vz,phi,taut\n"),
            "{solver}: {}",
            &text[..60]
        );
        assert_eq!(text.lines().count(), 1 + 501, "{solver}");
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    for needle in [
        "linear frequency in the plane",
        "posture switches",
        "largest position error",
    ] {
        assert!(stdout.contains(needle), "{needle}: {stdout}");
    }
}

#[test]
fn web3d_flags_override_the_scene_and_bad_values_are_refused() {
    let out = run(
        env!("CARGO_BIN_EXE_web3d"),
        &[
            "--strings",
            "4",
            "--leg",
            "0",
            "--strategy",
            "none",
            "--ic",
            "0.01,0,0,0,0.02,0",
            "--t-end",
            "0.2",
            "--no-record",
            "--solver",
            "ode",
        ],
    );
    assert!(out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("4 strands, h = 0 m, none strategy"),
        "{stdout}"
    );
    for (args, needle) in [
        (&["--leg", "-1"][..], "web3d.leg_length"),
        (&["--stretch", "0.01"][..], "web3d.stretch"),
        (&["--strategy", "wiggle"][..], "--strategy"),
        (&["--ic", "1,0,0,0,0,0"][..], "web3d.initial"),
    ] {
        let out = run(env!("CARGO_BIN_EXE_web3d"), args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
}
