"""dvc.yaml lists, for every stage, each src/auvid module its script imports (directly or not),
and exactly the params it reads, so that editing a module or a param re-runs exactly the stages
that use it."""

import stage_scripts
import yaml
from helpers import REPO
from pydantic import BaseModel
from stage_scripts import STAGE_ARGS

from auvid.errors import run_stage
from auvid.params import load_params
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


class Recorder:
    """A params model that records the dotted key of everything read from it; `model_dump`
    reads the whole (sub)section."""

    def __init__(self, model: BaseModel, path: str, seen: set[str]):
        self._model, self._path, self._seen = model, path, seen

    def __getattr__(self, name: str):
        if name == "model_dump":  # the whole (sub)section; at the top, every section
            self._seen.update([self._path] if self._path else type(self._model).model_fields)
            return self._model.model_dump
        value = getattr(self._model, name)
        key = f"{self._path}.{name}" if self._path else name
        if isinstance(value, BaseModel):
            return Recorder(value, key, self._seen)
        self._seen.add(key)
        return value


# Read only under other settings than the tiny params': the grid for a `random` baseline.
CONDITIONAL = {"train_baseline": {"search.space"}}


def covers(listed: str, key: str) -> bool:
    return key == listed or key.startswith(listed + ".")


def test_every_stage_lists_exactly_the_params_it_reads(
    tmp_path, tiny_params, mlflow_store, monkeypatch
):
    monkeypatch.chdir(tmp_path)
    stages = yaml.safe_load((REPO / "dvc.yaml").read_text())["stages"]
    assert list(stages) == list(STAGE_ARGS)
    for name, args in STAGE_ARGS.items():
        module, seen = getattr(stage_scripts, name), set()
        monkeypatch.setattr(
            module, "load_params", lambda path, s=seen: Recorder(load_params(path), "", s)
        )
        assert run_stage(module.main, *args) == 0, name
        listed = set(stages[name]["params"])
        unlisted = {key for key in seen if not any(covers(p, key) for p in listed)}
        assert not unlisted, f"{name} reads {sorted(unlisted)}: add them to its params"
        unread = {
            p
            for p in listed - CONDITIONAL.get(name, set())
            if not any(covers(p, k) or covers(k, p) for k in seen)
        }
        assert not unread, f"{name} lists {sorted(unread)} but never reads them"
