"""The host's modules form layers: no import circle, counting the imports inside functions too
(only ``if TYPE_CHECKING:`` blocks are exempt). A circle means a module reaches up into a
module above it — the options a render request needs live below cli, watch and window; the
theme below gui and editor; the renderer is handed its registry."""

from __future__ import annotations

import ast
from pathlib import Path

APP = Path(__file__).resolve().parents[1] / "app"


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    skip: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skip.update(id(n) for b in node.body for n in ast.walk(b))
    out = set()
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            mods = [node.module] if node.module != "shaderplay" else \
                [f"shaderplay.{a.name}" for a in node.names]
        elif isinstance(node, ast.Import):
            mods = [a.name for a in node.names]
        else:
            continue
        for m in mods:
            parts = m.split(".")
            if parts[0] == "shaderplay" and len(parts) > 1 and (APP / f"{parts[1]}.py").is_file():
                out.add(parts[1])
    return out


def test_no_import_circles():
    graph = {p.stem: _imports(p) - {p.stem} for p in APP.glob("*.py") if p.stem != "__init__"}
    cycles = []

    def visit(node, stack, seen):
        for nxt in sorted(graph.get(node, ())):
            if nxt in stack:
                cycles.append(" -> ".join(stack[stack.index(nxt):] + [nxt]))
            elif nxt not in seen:
                seen.add(nxt)
                visit(nxt, stack + [nxt], seen)

    for start in sorted(graph):
        visit(start, [start], {start})
    assert not cycles, "import circles:\n" + "\n".join(sorted(set(cycles)))


def test_no_module_imports_the_old_top_level_names():
    root = APP.parent
    bad = []
    for p in [*root.glob("app/**/*.py"), *root.glob("effects/**/*.py"),
              *root.glob("tests/**/*.py"), *root.glob("benchmarks/**/*.py")]:
        for node in ast.walk(ast.parse(p.read_text())):
            names = [node.module or ""] if isinstance(node, ast.ImportFrom) and node.level == 0 \
                else [a.name for a in node.names] if isinstance(node, ast.Import) else []
            bad += [f"{p.relative_to(root)}: {n}" for n in names
                    if n.split(".")[0] in ("app", "effects")]
    assert not bad, bad
