"""Streaming to a real Rerun viewer process (issue 22): `rerun --serve-grpc --save FILE`
of the pinned rerun-sdk is the viewer's server and writes down everything that arrives.

- what arrives equals the .rrd the same run writes (`rerun rrd compare`);
- mid-run, the viewer already has the engine's plotted series, not only its 3D scene
  (before, series were sent only once a track was complete: empty plots until the end);
- a viewer that exits mid-run ends the command within the documented bound, exit code 1,
  with every file written and no `.partial` left;
- two runs with different layouts get two application ids, so the viewer keeps a layout
  for each (Rerun matches blueprints by application id alone).

The closed-port, `--no-record` and signal cases need no viewer: tests/record_live.rs.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

from conftest import binary, rerun_cli
from test_viewer import free_port

# The bound of docs/recordings.md after the run's end: CONNECT_TIMEOUT + DELIVERY_TIMEOUT
# (src/record/live.rs), with a second for the process.
BOUND_AFTER_RUN = 5 + 10 + 1


class Server:
    """`rerun --serve-grpc --save FILE` in a process group of its own (`python -m rerun`
    runs the real binary as a child; signals go to both)."""

    def __init__(self, save: Path, folder: Path):
        self.port = free_port()
        self.log = (folder / "server.log").open("w")
        self.process = subprocess.Popen(
            [sys.executable, "-m", "rerun", "--serve-grpc", "--port", str(self.port),
             "--save", str(save)],
            stdout=self.log, stderr=subprocess.STDOUT, start_new_session=True,
        )
        deadline = time.monotonic() + 30
        while "Listening for gRPC" not in (folder / "server.log").read_text():
            assert self.process.poll() is None, (folder / "server.log").read_text()
            assert time.monotonic() < deadline, "rerun --serve-grpc did not start"
            time.sleep(0.2)
        self.url = f"rerun+http://127.0.0.1:{self.port}/proxy"

    def stop(self, sig: int = signal.SIGINT) -> None:
        try:
            os.killpg(self.process.pid, sig)
            self.process.wait(timeout=20)
        except (ProcessLookupError, subprocess.TimeoutExpired):
            os.killpg(self.process.pid, signal.SIGKILL)
            self.process.wait(timeout=20)
        self.log.close()


def entities(rrd: Path) -> str:
    """`rerun rrd print` of a (possibly unfinished) .rrd."""
    return rerun_cli("rrd", "print", "--continue-on-error", "true", str(rrd)).stdout


def no_partial(folder: Path) -> None:
    left = [p.name for p in folder.iterdir() if ".partial" in p.name]
    assert not left, left


def test_what_arrives_equals_the_file(tmp_path: Path) -> None:
    got = tmp_path / "got.rrd"
    server = Server(got, tmp_path)
    try:
        run = subprocess.run(
            [str(binary("whirl")), "--connect", server.url, "--rrd", "sent.rrd",
             "--mcap", "sent.mcap"],
            cwd=tmp_path, capture_output=True, text=True, timeout=120,
        )
        assert run.returncode == 0, run.stderr
    finally:
        server.stop()
    compare = rerun_cli("rrd", "compare", str(tmp_path / "sent.rrd"), str(got))
    assert compare.returncode == 0, compare.stdout + compare.stderr


def test_plots_fill_while_the_run_goes(tmp_path: Path) -> None:
    got = tmp_path / "got.rrd"
    server = Server(got, tmp_path)
    try:
        # 8 s paced: at 3 s the run is under way.
        whirl = subprocess.Popen(
            [str(binary("whirl")), "--t-end", "8", "--realtime", "--connect", server.url,
             "--no-record"],
            cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        )
        time.sleep(3)
        snapshot = tmp_path / "mid.rrd"
        shutil.copy(got, snapshot)
        assert whirl.poll() is None, "the paced run ended before its middle"
        _, stderr = whirl.communicate(timeout=60)
        assert whirl.returncode == 0, stderr
    finally:
        server.stop()
    mid = entities(snapshot)
    # The engine's scene and its series both arrived mid-run.
    assert "/world/engine/body" in mid, mid[:2000]
    for entity in ["/plots/engine/state/x", "/plots/error/position"]:
        assert entity in mid, f"{entity} not in what the viewer had at 3 s of 8"


def test_a_viewer_that_exits_mid_run_ends_the_command_in_time(tmp_path: Path) -> None:
    got = tmp_path / "got.rrd"
    server = Server(got, tmp_path)
    t_end = 8.0
    start = time.monotonic()
    whirl = subprocess.Popen(
        [str(binary("whirl")), "--t-end", str(t_end), "--realtime", "--connect", server.url,
         "--csv", "a.csv", "--rrd", "a.rrd", "--mcap", "a.mcap"],
        cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    try:
        time.sleep(2.5)
        server.stop(signal.SIGKILL)
        _, stderr = whirl.communicate(timeout=t_end + BOUND_AFTER_RUN + 30)
    finally:
        if whirl.poll() is None:
            whirl.kill()
    elapsed = time.monotonic() - start
    assert whirl.returncode == 1, stderr
    assert "live viewer" in stderr and "files were written" in stderr, stderr
    assert elapsed < t_end + BOUND_AFTER_RUN, f"{elapsed:.1f} s"
    for name in ["a-ode.csv", "a-engine.csv", "a.rrd", "a.mcap"]:
        assert (tmp_path / name).stat().st_size > 0, name
    verify = rerun_cli("rrd", "verify", str(tmp_path / "a.rrd"))
    assert verify.returncode == 0, verify.stdout + verify.stderr
    no_partial(tmp_path)


def test_a_second_run_with_another_layout_gets_its_own_application(tmp_path: Path) -> None:
    got = tmp_path / "got.rrd"
    server = Server(got, tmp_path)
    try:
        for solver in ["both", "ode"]:
            run = subprocess.run(
                [str(binary("whirl")), "--solver", solver, "--connect", server.url,
                 "--no-record"],
                cwd=tmp_path, capture_output=True, text=True, timeout=120,
            )
            assert run.returncode == 0, run.stderr
    finally:
        server.stop()
    printed = entities(got)
    assert '"webdyn:whirl:ode-engine"' in printed
    assert '"webdyn:whirl:ode"' in printed


def test_spawn_without_a_display_ends_in_time_with_the_files_written(tmp_path: Path) -> None:
    # The pinned viewer on PATH, but no display: the viewer `--spawn` starts exits at once
    # and nothing ever listens (before, the command hung with its .rrd left `.partial`).
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    start = time.monotonic()
    run = subprocess.run(
        [str(binary("whirl")), "--spawn", "--rrd", "a.rrd", "--mcap", "a.mcap"],
        cwd=tmp_path, capture_output=True, text=True, env=env,
        timeout=BOUND_AFTER_RUN + 60,
    )
    elapsed = time.monotonic() - start
    assert run.returncode == 1, run.stderr
    assert "live viewer" in run.stderr, run.stderr
    assert elapsed < BOUND_AFTER_RUN, f"{elapsed:.1f} s"
    assert (tmp_path / "a.rrd").stat().st_size > 0 and (tmp_path / "a.mcap").stat().st_size > 0
    no_partial(tmp_path)
