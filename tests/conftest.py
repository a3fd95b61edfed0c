"""Session-wide test setup: a private Mesa shader cache (no cache leaks between runs, so
compile times and behaviour don't depend on what ran before), the --regen-goldens flag, and
the shared headless session."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

# Must happen before any GL context exists in this process (and is inherited by the CLI
# subprocesses the tests start).
_CACHE = tempfile.mkdtemp(prefix="shaderplay-mesa-cache-")
os.environ["MESA_SHADER_CACHE_DIR"] = _CACHE
# never read or write the user's real presets
os.environ["XDG_CONFIG_HOME"] = tempfile.mkdtemp(prefix="shaderplay-config-")

import pytest  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SHARED_MODELS = ROOT.parent / "shared" / "models"


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--regen-goldens", action="store_true",
                     help="rewrite screenshots/<effect>/<preset>.png from the current renders")


@pytest.fixture(scope="session")
def session():
    """One headless Session (EGL context, effects, meshes) for the whole test run."""
    from app.headless import Session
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
