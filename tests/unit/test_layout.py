"""The package's layout is its architecture: folders in the order data flows, each importing only
from the folders below it, with no circle, and no module or function too long to read."""

import ast
from pathlib import Path

from helpers import REPO

from auvid.sources import PACKAGE, auvid_imports

# A folder may import from its own layer and those below; the modules at the top of the package
# (errors, outputs, params, sources, tracking) are below everything.
LAYERS = {"": 0, "physics": 1, "data": 2, "models": 3, "evaluation": 4, "hpo": 5, "monitor": 5}
LAYERS["report"] = 6
MAX_MODULE_LINES, MAX_FUNCTION_LINES = 350, 80


def modules() -> dict[str, Path]:
    return {
        path.relative_to(PACKAGE).with_suffix("").as_posix(): path
        for path in sorted(PACKAGE.rglob("*.py"))
    }


def folder(module: str) -> str:
    return module.rpartition("/")[0]


def test_every_module_sits_in_a_layer_and_folders_have_no_init():
    assert set(map(folder, modules())) == set(LAYERS)
    assert not list(PACKAGE.rglob("__init__.py"))  # namespace packages: an import runs one file


def test_no_folder_imports_from_a_folder_above_it():
    upward = [
        f"{name} imports {imported}"
        for name, path in modules().items()
        for imported in auvid_imports(path)
        if LAYERS[folder(imported)] > LAYERS[folder(name)]
    ]
    assert not upward


def test_the_imports_have_no_circle():
    graph = {name: auvid_imports(path) for name, path in modules().items()}
    done, active = set(), []

    def visit(name: str) -> None:
        assert name not in active, f"import circle: {' -> '.join([*active, name])}"
        if name in done:
            return
        active.append(name)
        for imported in graph[name]:
            visit(imported)
        active.pop()
        done.add(name)

    for name in graph:
        visit(name)
    # and between folders: one folder never imports a folder that imports it back
    folders = {(folder(a), folder(b)) for a, deps in graph.items() for b in deps}
    assert not [(a, b) for a, b in folders if a != b and (b, a) in folders]


def test_no_module_or_function_is_too_long():
    files = [*PACKAGE.rglob("*.py"), *(REPO / "stages").glob("*.py")]
    long_modules = [
        f"{f.name}: {n} lines"
        for f in files
        if (n := len(f.read_text().splitlines())) > MAX_MODULE_LINES
    ]
    long_functions = [
        f"{f.name}:{node.name}: {node.end_lineno - node.lineno + 1} lines"
        for f in files
        for node in ast.walk(ast.parse(f.read_text()))
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef)
        and node.end_lineno - node.lineno + 1 > MAX_FUNCTION_LINES
    ]
    assert not long_modules and not long_functions, long_modules + long_functions


# A vehicle's own code: the reader of its logs' format and its term library; what picks one of
# them by params (the log reader, the gray-box's libraries) is the only module that imports it.
OWN_MODULES = {"data/hsva", "models/fossen", "models/mmg"}
REGISTRIES = {"data/logformat", "models/graybox"}
VEHICLE_WORDS = ("vessel", "ship", "surface", "kvlcc", "sailfish", "auv", "hsva")


def test_a_vehicle_is_configuration_with_only_its_reader_and_term_library_as_code():
    importers = {
        name
        for name, path in modules().items()
        if OWN_MODULES & set(auvid_imports(path)) and name not in OWN_MODULES
    }
    assert importers <= REGISTRIES, (
        f"{sorted(importers - REGISTRIES)} import a vehicle's own module"
    )
    named = [m for m in modules() if m not in OWN_MODULES and any(w in m for w in VEHICLE_WORDS)]
    assert not named, f"{named}: a module for one vehicle; make it configuration"
    assert not list((REPO / "vessels").rglob("*.py")), "a vessel is its params and dvc.yaml"
