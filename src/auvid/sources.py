"""Which source files of the package a script or module depends on: the trial cache keys on
them (a change to any makes a cached training stale) and the tests check dvc.yaml's deps."""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent


def auvid_imports(path: Path) -> set[str]:
    """Names of the auvid modules a file imports itself (`auvid.x` -> `x`)."""
    found = set()
    for node in ast.walk(ast.parse(Path(path).read_text())):
        names = [node.module] if isinstance(node, ast.ImportFrom) and node.module else []
        names += [a.name for a in node.names] if isinstance(node, ast.Import) else []
        if isinstance(node, ast.ImportFrom) and node.module == "auvid":  # from auvid import x
            names += [f"auvid.{a.name}" for a in node.names]
        found |= {n.split(".")[1] for n in names if n.startswith("auvid.")}
    return found


def import_closure(path: Path) -> set[str]:
    """Every auvid module a file imports, directly or not."""
    seen, todo = set(), list(auvid_imports(path))
    while todo:
        module = todo.pop()
        if module not in seen:
            seen.add(module)
            todo += auvid_imports(PACKAGE / f"{module}.py")
    return seen
