"""dvc.yaml lists, for every stage, each src/auvid module its script imports (directly or not),
so that editing a module re-runs exactly the stages that use it."""

import ast
from pathlib import Path

import yaml
from helpers import REPO


def auvid_imports(path: Path) -> set[str]:
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        names = [node.module] if isinstance(node, ast.ImportFrom) and node.module else []
        names += [a.name for a in node.names] if isinstance(node, ast.Import) else []
        if isinstance(node, ast.ImportFrom) and node.module == "auvid":  # from auvid import x
            names += [f"auvid.{a.name}" for a in node.names]
        found |= {n.split(".")[1] for n in names if n.startswith("auvid.")}
    return found


def import_closure(script: Path) -> set[str]:
    seen, todo = set(), list(auvid_imports(script))
    while todo:
        module = todo.pop()
        if module not in seen:
            seen.add(module)
            todo += auvid_imports(REPO / "src/auvid" / f"{module}.py")
    return seen


def test_every_stage_depends_on_the_modules_it_imports():
    stages = yaml.safe_load((REPO / "dvc.yaml").read_text())["stages"]
    for name, stage in stages.items():
        script = REPO / "stages" / f"{name}.py"
        deps = set(stage["deps"])
        assert f"stages/{name}.py" in deps
        needed = {f"src/auvid/{m}.py" for m in import_closure(script)}
        assert needed <= deps, f"{name}: add {sorted(needed - deps)} to its deps"
        listed = {d for d in deps if d.startswith("src/auvid/")}
        assert listed <= needed, f"{name}: {sorted(listed - needed)} are not imported"
