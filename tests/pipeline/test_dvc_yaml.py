"""dvc.yaml lists, for every stage, each src/auvid module its script imports (directly or not),
and exactly the params it reads, so that editing a module or a param re-runs exactly the stages
that use it; and declares each DVC plot once, titled, on columns the stages write."""

import csv
import importlib.util
from collections import Counter

import yaml
from helpers import REPO
from stage_scripts import STAGE_ARGS

from auvid.sources import import_closure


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


def test_a_vessel_runs_the_pipelines_stages_on_its_params_file():
    main = yaml.safe_load((REPO / "dvc.yaml").read_text())["stages"]
    spec = importlib.util.spec_from_file_location("vessel_dvc", REPO / "tools/vessel_dvc.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    for dvc_file in sorted((REPO / "vessels").glob("*/dvc.yaml")):
        assert dvc_file.read_text() == tool.vessel_dvc(dvc_file.parent.name, REPO), (
            f"{dvc_file} is not current: python tools/vessel_dvc.py {dvc_file.parent.name}"
        )
        params_file = dvc_file.with_name("params.yaml").relative_to(REPO).as_posix()
        stages = yaml.safe_load(dvc_file.read_text())["stages"]
        assert list(stages) == [name for name in main if name != "simulate"], dvc_file
        for name, stage in stages.items():
            assert stage["cmd"].startswith(f"python stages/{name}.py "), name
            assert stage["cmd"].endswith(f"--params {params_file}"), name
            listed = {d for d in stage["deps"] if d.startswith(("src/", "stages/"))}
            assert listed == {d for d in main[name]["deps"] if d.startswith(("src/", "stages/"))}
            # the project's keys the stage reads, and those the vessel's file gives of them
            files = {f: keys for entry in stage["params"] for f, keys in entry.items()}
            assert files["params.yaml"] == main[name].get("params", []), name
            assert set(files.get(params_file, [])) <= set(files["params.yaml"]), name


def covers(listed: str, key: str) -> bool:
    return key == listed or key.startswith(listed + ".")


# Keys a stage reads only under other params than the tiny ones: the search reads the gray-box's
# settings when it searches the gray-box (search.family: graybox; its own test covers that), and
# the horizons when it minimises the position error (search.objective: position).
READ_UNDER_OTHER_PARAMS = {"search": {"graybox.terms", "common.ridge_alpha", "common.horizons"}}


def test_every_stage_lists_exactly_the_params_it_reads(pipeline):
    stages = yaml.safe_load((REPO / "dvc.yaml").read_text())["stages"]
    assert list(stages) == list(STAGE_ARGS)
    for name, seen in pipeline[1].items():
        seen = seen | READ_UNDER_OTHER_PARAMS.get(name, set())
        listed = set(stages[name]["params"])
        unlisted = {key for key in seen if not any(covers(p, key) for p in listed)}
        assert not unlisted, f"{name} reads {sorted(unlisted)}: add them to its params"
        unread = {p for p in listed if not any(covers(p, k) or covers(k, p) for k in seen)}
        assert not unread, f"{name} lists {sorted(unread)} but never reads them"


def plot_series(plot_id: str, spec: dict) -> list[tuple[str, str]]:
    """(file, column) of every curve of a top-level plot: `y` names columns of the file that is
    the plot's id, or maps files to columns."""
    y = spec["y"]
    by_file = y if isinstance(y, dict) else {plot_id: y}
    return [
        (file, column)
        for file, columns in by_file.items()
        for column in ([columns] if isinstance(columns, str) else columns)
    ]


def top_level_plots() -> list[tuple[str, dict]]:
    plots = yaml.safe_load((REPO / "dvc.yaml").read_text())["plots"]
    return [next(iter(entry.items())) for entry in plots]


def test_no_plot_is_declared_twice():
    dvc = yaml.safe_load((REPO / "dvc.yaml").read_text())
    ids = Counter(plot_id for plot_id, _ in top_level_plots())
    assert not [i for i, n in ids.items() if n > 1], f"dvc.yaml plots: {ids} declares one twice"
    curves = Counter(curve for i, spec in top_level_plots() for curve in plot_series(i, spec))
    twice = sorted(c for c, n in curves.items() if n > 1)
    assert not twice, f"dvc.yaml plots: {twice} are drawn twice; keep one definition"
    drawn = {file for file, _ in curves}
    for name, stage in dvc["stages"].items():
        for entry in stage.get("plots", []):
            file = entry if isinstance(entry, str) else next(iter(entry))
            assert file not in drawn, (
                f"dvc.yaml, stage {name}: {file} is also a top-level plot, so DVC draws it twice; "
                "move it from the stage's plots: to its outs: (cache: false, persist: true)"
            )


def test_every_plot_is_titled_on_a_persisted_output():
    outputs = {}
    for stage in yaml.safe_load((REPO / "dvc.yaml").read_text())["stages"].values():
        for kind in ("outs", "metrics", "plots"):
            for entry in stage.get(kind, []):
                file, options = (entry, {}) if isinstance(entry, str) else next(iter(entry.items()))
                outputs[file] = options
    for plot_id, spec in top_level_plots():
        missing = [key for key in ("title", "x", "y", "x_label", "y_label") if key not in spec]
        assert not missing, f"dvc.yaml plots, {plot_id}: add {missing}"
        for file, _ in plot_series(plot_id, spec):
            assert file in outputs, f"dvc.yaml plots, {plot_id}: {file} is no stage's output"
            assert outputs[file] == {"cache": False, "persist": True}, (
                f"dvc.yaml, output {file}: give it cache: false, persist: true (a plot git holds, "
                "kept when its stage fails)"
            )


def test_every_plot_reads_columns_its_stage_writes(pipeline):
    folder = pipeline[0]
    for plot_id, spec in top_level_plots():
        for file, column in plot_series(plot_id, spec):
            with (folder / file).open() as table:
                header = next(csv.reader(table))
            for field in (spec["x"], column):
                assert field in header, (
                    f"dvc.yaml plots, {plot_id}: {file} has no column {field} (it has {header}); "
                    "name one it has"
                )


def test_the_stages_that_read_evaluate_methods_depend_on_their_checkpoints():
    stages = yaml.safe_load((REPO / "dvc.yaml").read_text())["stages"]
    params = yaml.safe_load((REPO / "params.yaml").read_text())
    methods = params["evaluate"]["methods"]
    read = {  # stage -> the checkpoints it reads
        "evaluate": {m["checkpoint"] for m in methods.values() if m["checkpoint"]},
        "monitor": {methods[params["monitor"]["model"]]["checkpoint"]},
    }
    for name, checkpoints in read.items():
        missing = checkpoints - set(stages[name]["deps"])
        assert not missing, f"dvc.yaml, stage {name}: add {sorted(missing)} to its deps"
