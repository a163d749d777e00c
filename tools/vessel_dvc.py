"""Write vessels/NAME/dvc.yaml: the stages of dvc.yaml but simulate, on the vessel's params file
(vessels/NAME/params.yaml, which extends params.yaml), with its data, models and reports under
data/NAME/, models/NAME/ and reports/NAME/.

    python tools/vessel_dvc.py NAME

Each stage's params are listed from both files: all of dvc.yaml's keys from params.yaml, and
those of them the vessel's file gives from it, so that an edit of either re-runs exactly the
stages that read the key. Run it again after editing dvc.yaml or adding a section to the
vessel's params (tests/pipeline/test_dvc_yaml.py checks that the file is current).
"""

import os
import sys
from pathlib import Path

import yaml

MOVED = ("data/prepared", "data/windows", "models", "reports")  # a vessel's own outputs
REPORT = {"cache": False, "persist": True}
EXTRA_OUTS = {  # written only where the vessel's params ask for them
    "train_graybox": [{"models/linear.pt": {"persist": True}}],  # graybox.selection
    "evaluate": [  # evaluate.zigzag, evaluate.manoeuvres
        {"reports/evaluate/zigzag.csv": REPORT},
        {"reports/evaluate/zigzag_paths.csv": {"persist": True}},
        {"reports/evaluate/manoeuvres.csv": REPORT},
        {"reports/evaluate/manoeuvres_paths.csv": {"persist": True}},
    ],
}
# Outputs kept in DVC's cache, not in git, for a vessel: its runs are longer than the simulated
# test trajectory (the KVLCC2 runs' one-step series is 8 MB, their zigzag paths 15 MB).
IN_CACHE = {"reports/evaluate/series.csv": {"persist": True}}


def moved(path: str, name: str) -> str:
    for top in MOVED:
        if path == top or path.startswith(top + "/"):
            head, _, tail = top.partition("/")
            return "/".join(filter(None, [head, name, tail])) + path[len(top) :]
    return path


def gives(params: dict, key: str) -> bool:
    for part in key.split("."):
        if not isinstance(params, dict) or part not in params:
            return False
        params = params[part]
    return True


def wrapped(words: list[str], indent: str = "      ", width: int = 96) -> list[str]:
    lines, line = [], indent
    for word in words:
        if line.strip() and len(line) + len(word) >= width:
            lines.append(line.rstrip())
            line = indent
        line += word + " "
    return [*lines, line.rstrip()]


def outputs(kind: str, entries: list, name: str) -> list[str]:
    lines = [f"    {kind}:"]
    for entry in entries:
        ((path, options),) = entry.items() if isinstance(entry, dict) else [(entry, {})]
        options = IN_CACHE.get(path, options)
        lines.append(f"      - {moved(path, name)}:")
        lines += [f"          {k}: {str(v).lower()}" for k, v in (options or {}).items()]
    return lines


def vessel_dvc(name: str, root: Path = Path(".")) -> str:
    """The text of vessels/NAME/dvc.yaml."""
    stages = yaml.safe_load((root / "dvc.yaml").read_text())["stages"]
    params_file = f"vessels/{name}/params.yaml"
    own = yaml.safe_load((root / params_file).read_text())
    runs = os.path.commonpath([run["path"] for run in own["prepare"]["runs"]])
    lines = [
        f"# The {name} runs through the pipeline's stages on {params_file}:",
        f"#   dvc repro vessels/{name}/dvc.yaml",
        f"# Written by `python tools/vessel_dvc.py {name}` from dvc.yaml; run it again after",
        '# editing either (README, "Your own vessel").',
        "stages:",
    ]
    for stage, spec in stages.items():
        if stage == "simulate":
            continue
        words = [moved(w, name) for w in spec["cmd"].split()] + ["--params", params_file]
        lines += [f"  {stage}:", "    wdir: ../..", "    cmd: >-", *wrapped(words), "    deps:"]
        for dep in spec["deps"]:
            if dep != "data/raw":  # a vessel's runs are its data
                lines.append(f"      - {runs if dep == 'data/external' else moved(dep, name)}")
        keys = spec.get("params", [])
        lines += ["    params:", "      - params.yaml:", *(f"          - {k}" for k in keys)]
        if given := [k for k in keys if gives(own, k)]:
            lines += [f"      - {params_file}:", *(f"          - {k}" for k in given)]
        lines += outputs("outs", spec["outs"] + EXTRA_OUTS.get(stage, []), name)
        if "metrics" in spec:
            lines += outputs("metrics", spec["metrics"], name)
        lines.append("")
    return "\n".join(lines)


if __name__ == "__main__":
    vessel = sys.argv[1]
    Path(f"vessels/{vessel}/dvc.yaml").write_text(vessel_dvc(vessel))
    print(f"-> vessels/{vessel}/dvc.yaml")
