"""Recordings made by the release binaries, once per test session.

The binaries are built if missing (`cargo build --release`); each command then runs its
default case (ODE and engine side by side) in a temporary folder, with `--csv` beside the
recordings so the tests can compare logged values with the trajectories (`<stem>-ode.csv`
and `<stem>-engine.csv`).
"""

from __future__ import annotations

import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
RELEASE = REPO / "target" / "release"

# The default case of every command and the name its recordings get.
RUNS = {
    "shake": "shake-fig2-pump",
    "whirl": "whirl-omega9",
    "vibrate": "vibrate-strings3",
}


def binary(command: str) -> Path:
    path = RELEASE / command
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "--bins"], cwd=REPO, check=True)
    return path


def rerun_cli(*args: str) -> subprocess.CompletedProcess[str]:
    """The `rerun` CLI of the installed rerun-sdk (the same version as the crate)."""
    return subprocess.run(
        [sys.executable, "-m", "rerun", *args],
        capture_output=True,
        text=True,
        check=False,
    )


@dataclass
class Recorded:
    command: str
    rrd: Path
    mcap: Path
    csv: Path
    returncode: int
    stderr: str


@pytest.fixture(scope="session")
def recordings(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Recorded]:
    folder = tmp_path_factory.mktemp("runs")
    made = {}
    for command, stem in RUNS.items():
        result = subprocess.run(
            [str(binary(command)), "--csv", f"{stem}.csv"],
            cwd=folder,
            capture_output=True,
            text=True,
            check=False,
        )
        made[command] = Recorded(
            command,
            folder / "recordings" / f"{stem}.rrd",
            folder / "recordings" / f"{stem}.mcap",
            folder / f"{stem}-ode.csv",
            result.returncode,
            result.stderr,
        )
    return made


@pytest.fixture(scope="session")
def interrupted(tmp_path_factory: pytest.TempPathFactory) -> Recorded:
    """A long whirl (≈4 s of integration) interrupted by SIGINT after 1.5 s."""
    import signal
    import time

    folder = tmp_path_factory.mktemp("interrupted")
    rrd, mcap = folder / "i.rrd", folder / "i.mcap"
    process = subprocess.Popen(
        [
            str(binary("whirl")),
            "--t-end", "100000", "--sample-dt", "0.5", "--log-hz", "0.5",
            "--rrd", str(rrd), "--mcap", str(mcap),
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(1.5)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=120)
    return Recorded("whirl", rrd, mcap, folder / "none.csv", process.returncode, stderr)
