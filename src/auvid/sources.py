"""Which source files of the package a script or module depends on: the trial cache keys on
them (a change to any makes a cached training stale) and the tests check dvc.yaml's deps.

A module is named by its path under the package without `.py`: `models/training`. The package
and its folders have no `__init__.py` (namespace packages), so an import runs nothing else."""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent


def module_name(dotted: str) -> str | None:
    """`auvid.models.training` -> `models/training`; None for a folder (`auvid.models`)."""
    name = "/".join(dotted.split(".")[1:])
    return name if (PACKAGE / f"{name}.py").is_file() else None


def auvid_imports(path: Path) -> set[str]:
    """The auvid modules a file imports itself."""
    found = set()
    for node in ast.walk(ast.parse(Path(path).read_text())):
        dotted = []
        if isinstance(node, ast.Import):
            dotted = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            # `from auvid.models import training` imports a module; `from x.y import f`, x.y
            dotted = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
        names = {module_name(d) for d in dotted if d == "auvid" or d.startswith("auvid.")}
        found |= names - {None}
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
