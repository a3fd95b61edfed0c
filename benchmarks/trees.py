"""Which source tree a benchmark's subprocess imports: ``--baseline DIR`` runs measure another
checkout (the tree before a change) beside this one, in the same run."""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile
from pathlib import Path

_SHIMS: dict[Path, str] = {}


def tree_env(root: Path) -> dict[str, str]:
    """Environment that makes ``import shaderplay`` load ``root``'s ``app/`` (a folder with a
    ``shaderplay`` link to it, first on PYTHONPATH: ahead of an editable install's finder,
    which would otherwise load the installed tree for every ``--baseline``)."""
    root = Path(root).resolve()
    if root not in _SHIMS:
        shim = Path(tempfile.mkdtemp(prefix="shaderplay-tree-"))
        atexit.register(shutil.rmtree, shim, True)
        (shim / "shaderplay").symlink_to(root / "app", target_is_directory=True)
        _SHIMS[root] = str(shim)
    return {"PYTHONPATH": os.pathsep.join(
        [_SHIMS[root]] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p])}
