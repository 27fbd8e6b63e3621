"""The .rrd of each motion opened in the real Rerun web viewer, as a person would: the
viewer of the pinned rerun-sdk (`rerun --serve-web`) serves the recording, Debian's
chromium shows it headless (WebGL on SwiftShader: there is no GPU, and the WebGPU path
panics in software), and the screenshot must show the default layout — every view title
the recording's blueprint gives, read back by OCR (tesseract), the 3D scene on the left,
large, the plots in a column on its right, and the time panel on `sim_time`. Rerun's
heuristic layout (what the viewer shows when it ignores the blueprint) has none of
these titles.

Tools: chromium and tesseract-ocr (Debian), node with playwright-core
(`npm ci --prefix tests/viewer`). Without them the test is skipped with a message saying
what is missing; `.ci/run` installs them.

`WEBDYN_UPDATE_SCREENSHOTS=1` copies each final screenshot to
docs/recordings/<command>.png (the ones in the README).
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.parse
import urllib.request
from dataclasses import dataclass
from pathlib import Path

import pytest

from conftest import REPO, binary

VIEWER_DIR = REPO / "tests" / "viewer"
SCREENSHOT_DIR = REPO / "docs" / "recordings"
WIDTH, HEIGHT = 1600, 900
# Seconds to wait for the viewer to load the recording and lay it out (SwiftShader is
# slow: a few seconds for these files on 2 cores).
LOAD_TIMEOUT = float(os.environ.get("WEBDYN_VIEWER_TIMEOUT", "120"))
# Seconds between the layout showing and the last screenshot: the viewer goes on loading
# the recording's data after laying it out (the engine's series come last). Longer when
# the screenshots are kept (WEBDYN_UPDATE_SCREENSHOTS=1), so every plot is full.
SETTLE = float(os.environ.get(
    "WEBDYN_VIEWER_SETTLE", "30" if os.environ.get("WEBDYN_UPDATE_SCREENSHOTS") == "1" else "3"))

# (case, command, arguments, titles the default layout must show). A motion's plots come
# from its series (src/record/layout.rs, `plots`): one per quantity, titled with the
# solvers, the quantity and its unit, then the engine − ODE error.
ERROR = "engine vs ODE position error (m)"
CASES = [
    ("shake", "shake", [], ["3D scene", "engine: position (m)", "engine: velocity (m/s)",
                            "engine: angle (rad)", "ode, engine: energy (J)",
                            "engine: tension (N)", ERROR]),
    ("whirl", "whirl", [], ["3D scene", "engine: position (m)", "engine: angle (rad)",
                            "engine: angular rate (rad/s)",
                            "ode, engine: Jacobi integral (J/kg)", ERROR]),
    ("vibrate", "vibrate", [], ["3D scene", "engine: position (m)", "engine: velocity (m/s)",
                                "engine: taut strands (count)", "ode, engine: energy (J)",
                                "engine: tension (N)", ERROR]),
    ("continuum", "vibrate", ["--scene", str(REPO / "scenes" / "continuum.toml")],
     ["3D scene", "ode: position (m)", "ode: velocity (m/s)", "ode: taut fraction (fraction)",
      "ode: energy (J)", "ode: force (N)", "ode: tension (N/rad)"]),
    ("web3d", "web3d", ["--t-end", "0.5"], ["3D scene", "engine: position (m)",
                                            "engine: velocity (m/s)", "engine: angle (rad)",
                                            "engine: taut strands (count)",
                                            "ode, engine: energy (J)", "engine: tension (N)",
                                            ERROR]),
    ("network", "network", [], ["3D scene", "engine: position (m)", "engine: velocity (m/s)",
                                "engine: angle (rad)", "ode, engine: energy (J)",
                                "engine: tension (N)", ERROR]),
]


def missing_tools() -> list[str]:
    missing = []
    for tool in ["chromium", "tesseract", "node"]:
        if shutil.which(tool) is None:
            missing.append(tool)
    if not (VIEWER_DIR / "node_modules" / "playwright-core").is_dir():
        missing.append("playwright-core (npm ci --prefix tests/viewer)")
    return missing


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def tokens(text: str) -> list[str]:
    return [t for t in (re.sub(r"[^a-z0-9]", "", w.lower()) for w in text.split()) if t]


@dataclass
class Word:
    text: str
    left: int
    top: int
    line: tuple[int, int, int]


def ocr_words(png: Path) -> list[Word]:
    """Words tesseract reads in the screenshot, with their positions in screenshot pixels:
    the reading at the enlargement where tesseract finds the most words. The viewer's fonts
    are small, so the image is enlarged first; tesseract's page segmentation sometimes
    fails on one enlargement of a screenshot it reads well at another (a vibrate
    screenshot gave 22 garbled words at 3x and 144 with every view title at 2x)."""
    return max(ocr_readings(png), key=len)


def ocr_readings(png: Path) -> list[list[Word]]:
    """The screenshot read at each enlargement (3x, 2x, 4x). A title on screen is missed
    now and then by one reading and found by another (the plots' titles of a shake
    screenshot whose layout is visibly right: one or two missed at the enlargement with
    the most words), so the layout check takes a title from any of them."""
    return [ocr_words_at(png, scale) for scale in (3, 2, 4)]


def text_only(png: Path):
    """The screenshot in grey with every coloured pixel white: the plotted lines, the
    strands and the 3D scene's tinted background are coloured, the titles and labels grey
    or black. Tesseract's page segmentation read dense plots as text and lost the titles
    and the time panel's `sim_time` among them (the network's screenshot: a web of
    coloured strands filling the 3D view; a whirl screenshot read 62 garbled words at 2x
    and none of its titles, and all of them with the coloured pixels whitened)."""
    import numpy as np
    from PIL import Image

    rgb = np.asarray(Image.open(png).convert("RGB")).astype(int)
    grey = rgb.mean(axis=2)
    grey[rgb.max(axis=2) - rgb.min(axis=2) > 40] = 255
    return Image.fromarray(grey.astype("uint8"))


def ocr_words_at(png: Path, scale: int) -> list[Word]:
    """Words tesseract reads in the screenshot's text (`text_only`) enlarged `scale`
    times."""
    from PIL import Image

    image = text_only(png)
    big = png.with_suffix(".ocr.png")
    image.resize((image.width * scale, image.height * scale), Image.LANCZOS).save(big)
    result = subprocess.run(
        ["tesseract", str(big), "-", "--psm", "11", "tsv"],
        capture_output=True, text=True, check=True,
    )
    big.unlink()
    words = []
    for row in result.stdout.splitlines()[1:]:
        cells = row.split("\t")
        if len(cells) == 12 and cells[11].strip():
            block, par, line = int(cells[2]), int(cells[3]), int(cells[4])
            words.append(Word(cells[11], int(cells[6]) // scale, int(cells[7]) // scale,
                              (block, par, line)))
    return words


def find_title(words: list[Word], title: str) -> Word | None:
    """The first word of `title` where its words follow one another on one OCR line."""
    wanted = tokens(title)
    normal = [(tokens(w.text) or [""])[0] if tokens(w.text) else "" for w in words]
    for i in range(len(words)):
        j, k = i, 0
        while k < len(wanted) and j < len(words) and words[j].line == words[i].line:
            if normal[j] == "":
                j += 1
                continue
            # The view's icon can run into the first word ("Mengine"): a suffix will do.
            if normal[j] != wanted[k] and not (k == 0 and normal[j].endswith(wanted[0])):
                break
            j, k = j + 1, k + 1
        if k == len(wanted):
            return words[i]
    return None


def layout_problems(readings: list[list[Word]], titles: list[str]) -> list[str]:
    """What the screenshot lacks of the default layout (empty when it has it all), from
    its OCR `readings` (`ocr_readings`): each title where any reading finds it."""
    problems = []
    found = {t: next((w for w in (find_title(r, t) for r in readings) if w), None)
             for t in titles}
    words = [w for r in readings for w in r]
    # OCR misses: measured on screenshots whose layout is visibly right (looked at), the
    # union of the three readings still missed 2 of vibrate's 7 plot titles and 0 of
    # shake's and whirl's; so up to 2 plot titles unread are OCR's, not the layout's. The
    # 3D scene's title, the time panel and every read title's place are still required.
    unread = [t for t, w in found.items() if w is None]
    if len(unread) > 2 or "3D scene" in unread:
        problems += [f"view title {t!r} not on screen" for t in unread]
    scene = found.get("3D scene")
    if scene is not None and scene.left > WIDTH * 0.1:
        problems.append(f"3D scene title at x = {scene.left}, not at the left edge")
    for title, word in found.items():
        if title != "3D scene" and word is not None and word.left < WIDTH * 0.55:
            problems.append(f"plot {title!r} at x = {word.left}: not beside a large 3D view")
    if not any(tokens(w.text) == ["simtime"] for w in words if w.top > HEIGHT * 0.9):
        problems.append("the time panel is not on sim_time")
    return problems


class Browser:
    """tests/viewer/browser.mjs: one chromium page that takes screenshots on request."""

    def __init__(self, url: str, log: Path):
        self.log = log.open("w")
        self.process = subprocess.Popen(
            ["node", str(VIEWER_DIR / "browser.mjs"), url, str(WIDTH), str(HEIGHT)],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self.log, text=True,
        )
        assert self.process.stdout.readline().strip() == "loaded", log.read_text()

    def shot(self, path: Path) -> None:
        self.process.stdin.write(f"shot {path}\n")
        self.process.stdin.flush()
        assert self.process.stdout.readline().strip() == "ok"

    def close(self) -> None:
        try:
            self.process.stdin.write("quit\n")
            self.process.stdin.flush()
            self.process.wait(timeout=20)
        except (BrokenPipeError, subprocess.TimeoutExpired):
            self.process.kill()
            self.process.wait()
        self.log.close()


def open_in_viewer(rrd: Path, titles: list[str], folder: Path) -> tuple[Path, list[str]]:
    """Serve `rrd` with `rerun --serve-web`, open it in chromium, and screenshot it until
    the default layout shows or LOAD_TIMEOUT passes. Returns the last screenshot and what
    it lacked (empty: the layout was applied)."""
    web, grpc = free_port(), free_port()
    server_log = (folder / "rerun.log").open("w")
    server = subprocess.Popen(
        [sys.executable, "-m", "rerun", "--serve-web", "--bind", "127.0.0.1",
         "--web-viewer-port", str(web), "--port", str(grpc), str(rrd)],
        stdout=server_log, stderr=subprocess.STDOUT,
        # `python -m rerun` runs the viewer binary as a child: give the pair a process
        # group of its own, so stopping the server stops both (else the binary lives on).
        start_new_session=True,
    )
    browser = None
    try:
        deadline = time.monotonic() + 30
        while True:
            try:
                urllib.request.urlopen(f"http://127.0.0.1:{web}/", timeout=2).close()
                break
            except OSError:
                assert server.poll() is None, (folder / "rerun.log").read_text()
                assert time.monotonic() < deadline, "rerun --serve-web did not start"
                time.sleep(0.5)
        source = urllib.parse.quote(f"rerun+http://127.0.0.1:{grpc}/proxy", safe="")
        browser = Browser(f"http://127.0.0.1:{web}/?url={source}&renderer=webgl",
                          folder / "browser.log")
        shot = folder / "viewer.png"
        start = time.monotonic()
        problems = ["no screenshot taken"]
        while time.monotonic() - start < LOAD_TIMEOUT:
            time.sleep(4)
            browser.shot(shot)
            problems = layout_problems(ocr_readings(shot), titles)
            if not problems:
                # One more frame: the plots and the scene settle after the layout.
                time.sleep(SETTLE)
                browser.shot(shot)
                problems = layout_problems(ocr_readings(shot), titles)
                if not problems:
                    break
        return shot, problems
    finally:
        if browser is not None:
            browser.close()
        try:
            os.killpg(server.pid, signal.SIGTERM)
            server.wait(timeout=20)
        except (ProcessLookupError, subprocess.TimeoutExpired):
            os.killpg(server.pid, signal.SIGKILL)
            server.wait(timeout=20)
        server_log.close()


@pytest.fixture(scope="module")
def tools() -> None:
    missing = missing_tools()
    if missing:
        pytest.skip("SKIP real-viewer test: missing " + ", ".join(missing) +
                    " (.ci/run installs them: apt-get install chromium tesseract-ocr; "
                    "npm ci --prefix tests/viewer)")


@pytest.mark.parametrize("case,command,args,titles", CASES, ids=[c[0] for c in CASES])
def test_rerun_web_viewer_opens_the_recording_on_its_default_layout(
    tools, tmp_path: Path, case: str, command: str, args: list[str], titles: list[str]
) -> None:
    rrd = tmp_path / f"{case}.rrd"
    run = subprocess.run(
        [str(binary(command)), *args, "--rrd", str(rrd), "--mcap", str(tmp_path / "x.mcap")],
        cwd=tmp_path, capture_output=True, text=True, check=False,
    )
    assert run.returncode == 0, run.stderr
    shot, problems = open_in_viewer(rrd, titles, tmp_path)
    if os.environ.get("WEBDYN_UPDATE_SCREENSHOTS") == "1":
        SCREENSHOT_DIR.mkdir(parents=True, exist_ok=True)
        shutil.copy(shot, SCREENSHOT_DIR / f"{case}.png")
    words = " ".join(w.text for w in ocr_words(shot))
    assert not problems, f"{problems}; screenshot {shot}; OCR read: {words}"


if __name__ == "__main__":
    # Check a given file: python3 tests/python/test_viewer.py CASE FILE.rrd OUT_FOLDER
    # (the CASES titles of CASE); exit 1 with what is missing if the layout is not on
    # screen.
    case, rrd_path, out = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
    out.mkdir(parents=True, exist_ok=True)
    (expected,) = [titles for c, _, _, titles in CASES if c == case]
    shot, problems = open_in_viewer(rrd_path.resolve(), expected, out)
    print(f"screenshot: {shot}")
    print("OCR read:", " ".join(w.text for w in ocr_words(shot)))
    print("problems:", problems or "none: the default layout is on screen")
    sys.exit(1 if problems else 0)
