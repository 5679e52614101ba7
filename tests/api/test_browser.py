"""The live page in a real browser: Debian's chromium, headless, driven by playwright-core
(tests/viewer/browser_check.mjs): the state updates, the 3-D view draws the robot, a plan and an execution started from the
buttons reach succeeded, and a screenshot is kept as a test artefact (build/artifacts/)."""

import subprocess
from pathlib import Path

from porthos_testing import REPO, SLOWDOWN

VIEWER = REPO / "tests" / "viewer"
ARTIFACTS = REPO / "build" / "artifacts"


def test_the_live_page_drives_a_plan_and_an_execution(server):
    assert Path("/usr/bin/chromium").exists(), "chromium is missing: scripts/deps.sh installs it"
    subprocess.run([str(VIEWER / "install.sh")], check=True, timeout=600)
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    screenshot = ARTIFACTS / "viewer.png"
    result = subprocess.run(["node", str(VIEWER / "browser_check.mjs"),
                             f"http://127.0.0.1:{server.port}", str(screenshot)],
                            capture_output=True, text=True, timeout=180 * SLOWDOWN)
    assert result.returncode == 0, result.stdout + result.stderr
    assert screenshot.stat().st_size > 10000
