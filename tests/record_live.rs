//! A live viewer that cannot be reached never hangs a command (issue 22): the command ends
//! within the bound of docs/recordings.md (`record::live::CONNECT_TIMEOUT` after the start,
//! the run being shorter), exits 1 and still writes every file whole, no `.partial` left;
//! SIGTERM while it waits for the viewer ends it at once. Before, each of these hung until
//! killed. The cases against a real viewer process (one that exits mid-run, what arrives
//! equals the file, plots filled mid-run) are tests/python/test_live.py.

use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};
use webdyn::record::live::{CONNECT_TIMEOUT, DELIVERY_TIMEOUT};

/// Nothing listens on port 9 (discard) on a test machine: the connection is refused.
const CLOSED: &str = "rerun+http://127.0.0.1:9/proxy";

fn whirl(dir: &Path, args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_whirl"))
        .args(["--omega", "9", "--t-end", "2"])
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Wait for `child` at most `bound` (killing it after, so a hang fails the test instead of
/// stalling the suite) and return its output and how long it took from `start`.
fn finish_within(mut child: Child, start: Instant, bound: Duration) -> (Output, Duration) {
    loop {
        if child.try_wait().unwrap().is_some() {
            let elapsed = start.elapsed();
            return (child.wait_with_output().unwrap(), elapsed);
        }
        if start.elapsed() > bound {
            child.kill().unwrap();
            let output = child.wait_with_output().unwrap();
            panic!(
                "still running after {bound:?} (killed); stderr: {}",
                String::from_utf8_lossy(&output.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// No file of `dir` is a temporary `.partial` one.
fn no_partial(dir: &Path) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(
            !name.contains(".partial"),
            "{name} left in {}",
            dir.display()
        );
    }
}

/// The bound docs/recordings.md states for an unreachable viewer, plus the run and the
/// start of the process (measured: the 2 s whirl runs in well under a second).
fn bound() -> Duration {
    CONNECT_TIMEOUT + Duration::from_secs(5)
}

#[test]
fn closed_port_ends_after_the_connect_timeout_with_every_file_written() {
    let dir = tempfile::tempdir().unwrap();
    let start = Instant::now();
    let child = whirl(
        dir.path(),
        &[
            "--connect",
            CLOSED,
            "--csv",
            "a.csv",
            "--rrd",
            "a.rrd",
            "--mcap",
            "a.mcap",
        ],
    );
    let (output, elapsed) = finish_within(child, start, bound());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("live viewer") && stderr.contains(CLOSED),
        "{stderr}"
    );
    assert!(
        elapsed >= CONNECT_TIMEOUT,
        "failed before the timeout: {elapsed:?}"
    );
    for file in ["a-ode.csv", "a-engine.csv", "a.rrd", "a.mcap"] {
        let len = std::fs::metadata(dir.path().join(file)).unwrap().len();
        assert!(len > 0, "{file} empty");
    }
    // The .rrd is whole: Rerun's own decoder reads it to its end.
    let rrd = std::fs::File::open(dir.path().join("a.rrd")).unwrap();
    let messages = webdyn_rrd_messages(rrd);
    assert!(messages > 10, "{messages} messages");
    no_partial(dir.path());
}

fn webdyn_rrd_messages(file: std::fs::File) -> usize {
    use rerun::external::re_log_encoding::DecoderApp;
    let mut count = 0;
    for message in DecoderApp::decode_eager(std::io::BufReader::new(file)).unwrap() {
        // Every message decodes, to the end of the file.
        let _ = message.unwrap();
        count += 1;
    }
    count
}

#[test]
fn closed_port_without_files_ends_after_the_connect_timeout() {
    let dir = tempfile::tempdir().unwrap();
    let start = Instant::now();
    let child = whirl(dir.path(), &["--connect", CLOSED, "--no-record"]);
    let (output, elapsed) = finish_within(child, start, bound());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("not connected after 5 s"), "{stderr}");
    assert!(elapsed >= CONNECT_TIMEOUT, "{elapsed:?}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn sigterm_while_connecting_ends_at_once_with_the_files_written() {
    let dir = tempfile::tempdir().unwrap();
    let child = whirl(
        dir.path(),
        &["--connect", CLOSED, "--rrd", "a.rrd", "--mcap", "a.mcap"],
    );
    // The run is over within a second; the command then waits for the viewer.
    std::thread::sleep(Duration::from_secs(1));
    let start = Instant::now();
    // SAFETY: kill(2) on the child's pid, which has not been waited for.
    assert_eq!(
        unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGTERM) },
        0
    );
    let (output, elapsed) = finish_within(child, start, Duration::from_secs(3));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("interrupted"), "{stderr}");
    assert!(
        elapsed < Duration::from_secs(2),
        "{elapsed:?} after SIGTERM"
    );
    assert!(dir.path().join("a.rrd").is_file() && dir.path().join("a.mcap").is_file());
    no_partial(dir.path());
}

#[test]
fn sigint_while_paced_ends_at_once() {
    let dir = tempfile::tempdir().unwrap();
    // A paced 30 s run: without the signal it would take 30 s.
    let child = Command::new(env!("CARGO_BIN_EXE_whirl"))
        .args([
            "--omega",
            "9",
            "--t-end",
            "30",
            "--realtime",
            "--connect",
            CLOSED,
        ])
        .args(["--rrd", "a.rrd", "--mcap", "a.mcap"])
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_secs(2));
    let start = Instant::now();
    // SAFETY: kill(2) on the child's pid, which has not been waited for.
    assert_eq!(
        unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) },
        0
    );
    let (output, elapsed) = finish_within(child, start, Duration::from_secs(5));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(elapsed < Duration::from_secs(3), "{elapsed:?} after SIGINT");
    no_partial(dir.path());
}

#[test]
fn realtime_pacing_stops_once_the_viewer_is_unreachable() {
    // Paced, a 30 s run would take 30 s; once the connection has failed (after
    // CONNECT_TIMEOUT) the rest is written at once.
    let dir = tempfile::tempdir().unwrap();
    let start = Instant::now();
    let child = Command::new(env!("CARGO_BIN_EXE_whirl"))
        .args([
            "--omega",
            "9",
            "--t-end",
            "30",
            "--realtime",
            "--connect",
            CLOSED,
        ])
        .args(["--rrd", "a.rrd", "--mcap", "a.mcap"])
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let (output, _) = finish_within(child, start, CONNECT_TIMEOUT + DELIVERY_TIMEOUT);
    assert_eq!(output.status.code(), Some(1));
    no_partial(dir.path());
}

#[test]
fn realtime_without_a_live_viewer_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let child = whirl(dir.path(), &["--realtime"]);
    let (output, _) = finish_within(child, Instant::now(), Duration::from_secs(10));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--realtime") && stderr.contains("--connect"),
        "{stderr}"
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn spawn_without_a_rerun_binary_is_reported_at_once_with_the_files_written() {
    let dir = tempfile::tempdir().unwrap();
    let start = Instant::now();
    let child = Command::new(env!("CARGO_BIN_EXE_whirl"))
        .args([
            "--omega", "9", "--t-end", "2", "--spawn", "--rrd", "a.rrd", "--mcap", "a.mcap",
        ])
        // A PATH with no `rerun` on it.
        .env("PATH", dir.path())
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let (output, _) = finish_within(child, start, bound());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("could not spawn"), "{stderr}");
    assert!(dir.path().join("a.rrd").is_file() && dir.path().join("a.mcap").is_file());
    no_partial(dir.path());
}
