"""dvc.lock records the committed tree: every stage's command, dependencies, params and outputs
in dvc.lock match dvc.yaml, params.yaml and the hashes of the git-tracked files (code, committed
inputs and reports), so that a commit whose code or params changed after the recorded run (and
whose committed results are therefore not that code's) fails CI. No DVC command runs: the check
reads the files, as a clean clone has them, in about a second."""

import hashlib
import json
import shutil
import subprocess
from operator import itemgetter
from pathlib import Path

import pytest
from helpers import REPO
from ruamel.yaml import YAML

MISSING = object()


def load_yaml(path: Path) -> dict:
    # ruamel's YAML 1.2 reader, as DVC's: PyYAML reads dvc.lock's `1e-06` as a string.
    return YAML(typ="safe").load(path.read_text()) or {}


def tracked_files(root: Path) -> set[str]:
    done = subprocess.run(
        ["git", "ls-files", "-z"], cwd=root, capture_output=True, text=True, check=True
    )
    return set(filter(None, done.stdout.split("\0")))


def file_md5(path: Path) -> str:
    """DVC 3's hash of a file (`hash: md5` in dvc.lock): the md5 of its bytes, as they are."""
    digest = hashlib.md5()
    with path.open("rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def dir_md5(root: Path, folder: str, files: list[str]) -> str:
    """DVC 3's hash of a folder (dvc_data's Tree.digest): the md5 of the JSON list of its files'
    md5 and relative path, sorted by path, with `.dir` appended."""
    entries = sorted(
        ({"md5": file_md5(root / f), "relpath": f[len(folder) + 1 :]} for f in files),
        key=itemgetter("relpath"),
    )
    return hashlib.md5(json.dumps(entries, sort_keys=True).encode()).hexdigest() + ".dir"


def lookup(params: dict, dotted: str) -> object:
    node: object = params
    for key in dotted.split("."):
        if not isinstance(node, dict) or key not in node:
            return MISSING
        node = node[key]
    return node


def declared_params(stage: dict) -> dict[str, list[str]]:
    """A stage's `params:` by file: a bare key is read from params.yaml."""
    by_file: dict[str, list[str]] = {}
    for entry in stage.get("params", []):
        items = entry.items() if isinstance(entry, dict) else [("params.yaml", [entry])]
        for file, keys in items:
            by_file.setdefault(file, []).extend(keys or [])
    return by_file


def committed_hash(root: Path, path: str, tracked: set[str]) -> str | None:
    """DVC's hash of `path` over its git-tracked files; None where git holds none of it, or
    `missing` where git lists a file the working tree lacks."""
    inside = sorted(f for f in tracked if f.startswith(path + "/"))
    files = [path] if path in tracked else inside
    if not files:
        return None
    if any(not (root / f).is_file() for f in files):
        return "missing"
    return file_md5(root / path) if path in tracked else dir_md5(root, path, inside)


def declared_outs(stage: dict) -> list[str]:
    return [
        entry if isinstance(entry, str) else next(iter(entry))
        for kind in ("outs", "metrics", "plots")
        for entry in stage.get(kind, [])
    ]


def stale_entries(root: Path, pipeline: str = "dvc.yaml") -> list[str]:
    """One line per place where the dvc.lock beside `pipeline` (a dvc.yaml under `root`, whose
    stages run in `root`) disagrees with the committed tree."""
    stages = load_yaml(root / pipeline)["stages"]
    lock = Path(pipeline).with_name("dvc.lock").as_posix()
    locked_stages = load_yaml(root / lock).get("stages", {}) if (root / lock).is_file() else {}
    target = "" if pipeline == "dvc.yaml" else f"{pipeline}:"
    tracked = tracked_files(root)
    problems: list[str] = []
    for name, stage in stages.items():
        fix = f"fix: `dvc repro {target}{name}` then commit {lock}"
        where = f"{lock}, stage {name}"
        if "foreach" in stage or "matrix" in stage or "${" in str(stage.get("cmd", "")):
            problems.append(f"dvc.yaml, stage {name}: templated stages are not checked here")
            continue
        locked = locked_stages.get(name)
        if locked is None:
            problems.append(f"{where}: no entry; {fix}")
            continue
        if locked.get("cmd") != stage["cmd"]:
            problems.append(f"{where}: cmd differs from dvc.yaml's; {fix}")
        for kind, declared, entries in [
            ("dependency", list(stage.get("deps", [])), locked.get("deps", [])),
            ("output", declared_outs(stage), locked.get("outs", [])),
        ]:
            recorded = {entry["path"]: entry.get("md5") for entry in entries}
            for path in sorted(set(declared) ^ set(recorded)):
                side = "dvc.yaml only" if path in declared else "dvc.lock only"
                problems.append(f"{where}: {kind} {path} is in {side}; {fix}")
            for path in sorted(set(declared) & set(recorded)):
                # Outputs that git does not hold (data/windows, models/*.pt) exist only after a
                # run, so a clean clone cannot hash them; `dvc status` covers them where they
                # exist. A folder is hashed over its git-tracked files: what a clean clone
                # holds, whatever else lies in a local copy (e.g. a field log in data/external).
                actual = committed_hash(root, path, tracked)
                if actual == "missing":
                    problems.append(f"{where}: {kind} {path} is missing from the tree; {fix}")
                elif actual is not None and actual != recorded[path]:
                    what = "changed since" if kind == "dependency" else "is not the output of"
                    committed = "" if kind == "dependency" else " and the outputs"
                    problems.append(f"{where}: {path} {what} the recorded run; {fix}{committed}")
        locked_params = locked.get("params", {})
        for file, keys in declared_params(stage).items():
            values = load_yaml(root / file) if (root / file).is_file() else {}
            recorded_values = locked_params.get(file, {})
            if not keys and values != recorded_values:  # the whole file is a param
                problems.append(f"{where}: params of {file} differ; {fix}")
            for key in keys:
                if lookup(values, key) != recorded_values.get(key, MISSING):
                    problems.append(f"{where}: params key {file}:{key} differs; {fix}")
            for key in sorted(set(recorded_values) - set(keys) if keys else []):
                problems.append(f"{where}: params key {file}:{key} is no longer listed; {fix}")
        for file in sorted(set(locked_params) - set(declared_params(stage))):
            problems.append(f"{where}: params of {file} are no longer listed; {fix}")
    return problems


def test_dvc_lock_matches_the_committed_tree():
    if not (REPO / ".git").exists():
        pytest.skip("not a git checkout: the committed files are unknown")
    problems = stale_entries(REPO)
    assert not problems, "dvc.lock is stale:\n" + "\n".join(problems)


def test_every_vessels_lock_matches_the_committed_tree():
    if not (REPO / ".git").exists():
        pytest.skip("not a git checkout: the committed files are unknown")
    pipelines = sorted(p.relative_to(REPO).as_posix() for p in REPO.glob("vessels/*/dvc.yaml"))
    problems = [line for pipeline in pipelines for line in stale_entries(REPO, pipeline)]
    assert pipelines and not problems, "a vessel's dvc.lock is stale:\n" + "\n".join(problems)


def dump_yaml(path: Path, data: dict) -> None:
    YAML(typ="safe").dump(data, path)


def refresh_lock(root: Path) -> None:
    """Rewrite dvc.lock at `root` to record the tree as it is, in what this check reads (as
    `dvc repro` would), so that a test sees only the problem it makes."""
    lock = load_yaml(root / "dvc.lock")
    tracked = tracked_files(root)

    def entries(paths: list[str], recorded: list[dict]) -> list[dict]:
        by_path = {entry["path"]: entry for entry in recorded}
        fresh = []
        for path in paths:
            entry = dict(by_path.get(path, {"path": path, "hash": "md5"}))
            if (value := committed_hash(root, path, tracked)) is not None:
                entry["md5"] = value
            fresh.append(entry)
        return fresh

    for name, stage in load_yaml(root / "dvc.yaml")["stages"].items():
        old = lock["stages"].get(name, {})
        params = {
            file: {key: lookup(load_yaml(root / file), key) for key in keys}
            for file, keys in declared_params(stage).items()
        }
        lock["stages"][name] = {
            "cmd": stage["cmd"],
            "deps": entries(stage.get("deps", []), old.get("deps", [])),
            "params": params,
            "outs": entries(declared_outs(stage), old.get("outs", [])),
        }
    dump_yaml(root / "dvc.lock", lock)


@pytest.fixture
def project(tmp_path: Path) -> Path:
    """A git repository holding the repository's tracked files that the pipeline names, with a
    dvc.lock that records them: the check finds nothing there."""
    if not (REPO / ".git").exists():
        pytest.skip("not a git checkout: the committed files are unknown")
    stages = load_yaml(REPO / "dvc.yaml")["stages"].values()
    named = {p for s in stages for p in [*s.get("deps", []), *declared_outs(s)]}
    copy = tmp_path / "project"
    for name in tracked_files(REPO):
        inside = name in named or any(name.startswith(p + "/") for p in named)
        if (inside or name in {"dvc.yaml", "dvc.lock", "params.yaml"}) and (REPO / name).is_file():
            (copy / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(REPO / name, copy / name)
    for cmd in (["init", "-q"], ["add", "-A"]):
        subprocess.run(["git", *cmd], cwd=copy, check=True, capture_output=True)
    refresh_lock(copy)
    assert stale_entries(copy) == []
    return copy


def stages_with(project: Path, dep: str) -> list[str]:
    stages = load_yaml(project / "dvc.yaml")["stages"]
    return [name for name, stage in stages.items() if dep in stage.get("deps", [])]


def fix(stage: str) -> str:
    return f"fix: `dvc repro {stage}` then commit dvc.lock"


def test_the_check_catches_an_edited_stage_script(project):
    with (project / "stages/prepare.py").open("a") as script:
        script.write("# edited after the recorded run\n")
    assert stale_entries(project) == [
        f"dvc.lock, stage prepare: stages/prepare.py changed since the recorded run; "
        f"{fix('prepare')}"
    ]


def test_the_check_catches_an_edited_committed_output(project):
    best = "reports/search/best.json"
    (project / best).write_text("{}\n")
    assert set(stale_entries(project)) == {
        f"dvc.lock, stage search: {best} is not the output of the recorded run; "
        f"{fix('search')} and the outputs"
    } | {
        f"dvc.lock, stage {name}: {best} changed since the recorded run; {fix(name)}"
        for name in stages_with(project, best)
    }


def test_the_check_reads_a_committed_input_folder_as_a_clean_clone_has_it(project):
    readers = stages_with(project, "data/external")
    assert readers  # prepare and monitor read field logs from there
    (project / "data/external/trial.csv").write_text("t,x\n0,0\n")
    assert stale_entries(project) == []  # untracked: not in a clean clone
    subprocess.run(["git", "add", "data/external/trial.csv"], cwd=project, check=True)
    assert stale_entries(project) == [
        f"dvc.lock, stage {name}: data/external changed since the recorded run; {fix(name)}"
        for name in readers
    ]


def test_the_check_catches_a_changed_param_and_a_new_dependency(project):
    key = "common.ridge_alpha"
    params = load_yaml(project / "params.yaml")
    params["common"]["ridge_alpha"] *= 10
    dump_yaml(project / "params.yaml", params)
    dvc = load_yaml(project / "dvc.yaml")
    dvc["stages"]["window"]["deps"].append("src/auvid/__init__.py")
    dump_yaml(project / "dvc.yaml", dvc)
    expected = {
        f"dvc.lock, stage {name}: params key params.yaml:{listed} differs; {fix(name)}"
        for name, stage in dvc["stages"].items()
        for listed in stage.get("params", [])
        if key == listed or key.startswith(listed + ".")
    }
    assert len(expected) >= 2  # train_baseline's section, train_hybrid's key, ...
    expected.add(
        "dvc.lock, stage window: dependency src/auvid/__init__.py is in dvc.yaml only; "
        f"{fix('window')}"
    )
    assert set(stale_entries(project)) == expected


def test_the_hashes_are_dvc_3s(tmp_path):
    """file_md5 and dir_md5 agree with dvc_data's own hashing, on text with CRLF line ends
    (which DVC 2's dos2unix hash would have changed) and on nested, unsorted paths."""
    from dvc_data.hashfile.hash import file_md5 as dvc_file_md5
    from dvc_data.hashfile.hash_info import HashInfo
    from dvc_data.hashfile.meta import Meta
    from dvc_data.hashfile.tree import Tree

    files = {"data/in/b.csv": b"t,x\r\n0,1\r\n", "data/in/a/z.txt": b"z", "data/in/a.txt": b""}
    tree = Tree()
    for name, content in files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_bytes(content)
        value = dvc_file_md5(str(tmp_path / name))
        assert file_md5(tmp_path / name) == value, name
        tree.add(tuple(name.split("/")[2:]), Meta(), HashInfo("md5", value))
    tree.digest()
    assert dir_md5(tmp_path, "data/in", list(files)) == tree.hash_info.value
