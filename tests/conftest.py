"""Session-wide test setup: a private Mesa shader cache (no cache leaks between runs, so
compile times and behaviour don't depend on what ran before), the --regen-goldens flag, and
the shared headless session."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

# Must happen before any GL context exists in this process (and is inherited by the CLI
# subprocesses the tests start).
_CACHE = tempfile.mkdtemp(prefix="shaderplay-mesa-cache-")
os.environ["MESA_SHADER_CACHE_DIR"] = _CACHE
# never read or write the user's real presets
os.environ["XDG_CONFIG_HOME"] = tempfile.mkdtemp(prefix="shaderplay-config-")
# bakes (shaderplay.bake) cache into a private folder, never the user's ~/.cache
os.environ["XDG_CACHE_HOME"] = tempfile.mkdtemp(prefix="shaderplay-cache-")

import pytest  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SHARED_MODELS = ROOT.parent / "shared" / "models"


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--regen-goldens", action="store_true",
                     help="rewrite screenshots/<effect>/<preset>.png from the current renders")


@pytest.fixture(scope="session")
def session():
    """One headless Session (EGL context, effects, meshes) for the whole test run."""
    from shaderplay.headless import Session
    return Session()


@pytest.fixture(scope="session")
def regen(request) -> bool:
    return bool(request.config.getoption("--regen-goldens"))


def shared_model(name: str) -> Path:
    """A real mesh from ../shared/models, or skip (a user's clone has no ../shared)."""
    p = SHARED_MODELS / name
    if not p.is_file():
        pytest.skip(f"{p} not present (the shared test models live outside the repository)")
    return p


def _free_display() -> int:
    for n in range(120, 260):
        if not Path(f"/tmp/.X{n}-lock").exists() and not Path(f"/tmp/.X11-unix/X{n}").exists():
            return n
    raise RuntimeError("no free X display number")


@pytest.fixture
def xvfb():
    """A private Xvfb display (CI installs Xvfb: there a missing Xvfb is a failure, not a skip)."""
    if shutil.which("Xvfb") is None:
        if os.environ.get("CI"):
            pytest.fail("Xvfb is not installed but CI is set: .ci/run must apt-get install xvfb")
        pytest.skip("Xvfb is not installed (apt-get install -y xvfb xdotool) - the real-window "
                    "tests need an X server")
    n = _free_display()
    proc = subprocess.Popen(["Xvfb", f":{n}", "-screen", "0", "1400x900x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    sock = Path(f"/tmp/.X11-unix/X{n}")
    for _ in range(200):
        if sock.exists() or proc.poll() is not None:
            break
        time.sleep(0.05)
    if proc.poll() is not None or not sock.exists():
        proc.kill()
        pytest.fail(f"Xvfb :{n} did not start")
    yield f":{n}"
    proc.terminate()
    try:
        proc.wait(5)
    except subprocess.TimeoutExpired:
        proc.kill()
