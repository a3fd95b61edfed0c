"""Session-wide test setup: a private Mesa shader cache (no cache leaks between runs, so
compile times and behaviour don't depend on what ran before), the --regen-goldens flag, and
the shared headless session."""

from __future__ import annotations

import atexit
import os
import select
import shutil
import subprocess
import tempfile
import time
from pathlib import Path


def _private_dir(prefix: str) -> str:
    """A new temporary folder, removed when the process that made it exits."""
    d = tempfile.mkdtemp(prefix=prefix)
    atexit.register(shutil.rmtree, d, True)
    return d


# Must happen before any GL context exists in this process (and is inherited by the CLI
# subprocesses the tests start).
# One shader cache for the whole run: pytest-xdist's workers inherit the controller's
# environment, so a shader one worker compiled is a cache hit for the other (Mesa's disk cache is
# safe for concurrent processes: 276 JIT compiles in tests/test_goldens.py instead of 368 with
# a cache per worker); a new run still starts empty.
_CACHE = (os.environ.get("PYTEST_XDIST_WORKER") and os.environ.get("SHADERPLAY_TEST_MESA_CACHE")
          or _private_dir("shaderplay-mesa-cache-"))  # the run's own: a worker reuses it
os.environ["SHADERPLAY_TEST_MESA_CACHE"] = _CACHE
os.environ["MESA_SHADER_CACHE_DIR"] = _CACHE
# never read or write the user's real presets
os.environ["XDG_CONFIG_HOME"] = _private_dir("shaderplay-config-")
# bakes (shaderplay.bake) cache into a private folder, never the user's ~/.cache
os.environ["XDG_CACHE_HOME"] = _private_dir("shaderplay-cache-")

import pytest  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SHARED_MODELS = ROOT.parent / "shared" / "models"


#: a test that takes longer than this says why in its docstring ("slow on purpose: ..."); the
#: terminal summary lists the ones that do not (a list, not a failure: a loaded machine may
#: push any test over it)
SLOW_TEST_S = 5.0


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    rep = outcome.get_result()
    if rep.when == "call" and rep.duration > SLOW_TEST_S:
        doc = " ".join((getattr(getattr(item, "obj", None), "__doc__", None) or "").split())
        if "slow on purpose" not in doc.lower():  # also when the words wrap onto a new line
            # user_properties travel from pytest-xdist's workers to the summary
            rep.user_properties.append(("slow_without_reason", rep.duration))


def pytest_terminal_summary(terminalreporter) -> None:
    slow = sorted(((d, r.nodeid) for reports in terminalreporter.stats.values()
                   for r in reports if getattr(r, "when", None) == "call"
                   for k, d in getattr(r, "user_properties", ()) if k == "slow_without_reason"),
                  reverse=True)
    if slow:
        terminalreporter.section(f"tests slower than {SLOW_TEST_S:.0f} s whose docstring does "
                                 "not say why (\"slow on purpose: ...\")")
        for d, nodeid in slow:
            terminalreporter.write_line(f"{d:6.1f} s  {nodeid}")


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


#: real meshes the repository ships (assets/meshes), used instead of ../shared/models' copies so
#: the tests that need them run in any clone (spot: turned to face +z, otherwise the same file)
SHIPPED_MODELS = {"spot.obj": ROOT / "assets" / "meshes" / "spot.obj"}


def shared_model(name: str) -> Path:
    """A real mesh: a shipped one, else from ../shared/models, else skip (a user's clone has no
    ../shared)."""
    if name in SHIPPED_MODELS:
        return SHIPPED_MODELS[name]
    p = SHARED_MODELS / name
    if not p.is_file():
        pytest.skip(f"{p} not present (the shared test models live outside the repository)")
    return p


@pytest.fixture
def xvfb():
    """A private Xvfb display (CI installs Xvfb: there a missing Xvfb is a failure, not a skip).

    Xvfb picks a free display number itself and writes it to a pipe (``-displayfd``) once it
    accepts connections, so parallel test workers (pytest-xdist) never race for one number.
    """
    if shutil.which("Xvfb") is None:
        if os.environ.get("CI"):
            pytest.fail("Xvfb is not installed but CI is set: .ci/run must apt-get install xvfb")
        pytest.skip("Xvfb is not installed (apt-get install -y xvfb xdotool) - the real-window "
                    "tests need an X server")
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(write_fd), "-screen", "0", "1400x900x24",
                             "-nolisten", "tcp"], pass_fds=(write_fd,),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_fd)
    number = b""
    deadline = time.monotonic() + 15
    with os.fdopen(read_fd, "rb", buffering=0) as pipe:
        while not number.endswith(b"\n") and time.monotonic() < deadline:
            if not select.select([pipe], [], [], 0.1)[0]:
                if proc.poll() is not None:
                    break
                continue
            chunk = pipe.read(16)
            if not chunk:
                break
            number += chunk
    if not number.strip().isdigit():
        proc.kill()
        proc.wait()
        pytest.fail("Xvfb did not start (it reported no display number)")
    yield f":{int(number)}"
    proc.terminate()
    try:
        proc.wait(5)
    except subprocess.TimeoutExpired:
        proc.kill()
