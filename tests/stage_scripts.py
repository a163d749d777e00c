"""The stage scripts, imported as modules so that tests can call their main()."""

import importlib
import sys

from helpers import REPO

sys.path.insert(0, str(REPO / "stages"))
simulate = importlib.import_module("simulate")
prepare = importlib.import_module("prepare")
window = importlib.import_module("window")
train_baseline = importlib.import_module("train_baseline")
search = importlib.import_module("search")
train_hybrid = importlib.import_module("train_hybrid")
train_graybox = importlib.import_module("train_graybox")
evaluate = importlib.import_module("evaluate")
compare = importlib.import_module("compare")
monitor = importlib.import_module("monitor")
report = importlib.import_module("report")

STAGE_ARGS = {  # each stage's paths, in pipeline order, as in dvc.yaml
    "simulate": ["data/raw"],
    "prepare": ["data/raw", "data/prepared", "reports/prepare/metrics.json"],
    "window": ["data/prepared", "data/windows"],
    "train_baseline": [
        "data/windows",
        "data/windows/scaler.json",
        "models/baseline.pt",
        "reports/train_baseline",
    ],
    "search": [
        "data/windows",
        "data/windows/scaler.json",
        "data/prepared",
        "models/best.pt",
        "reports/search",
    ],
    "train_graybox": [
        "data/windows",
        "data/prepared",
        "models/graybox.pt",
        "reports/train_graybox",
    ],
    "train_hybrid": [
        "data/windows",
        "data/windows/scaler.json",
        "reports/search/best.json",
        "models/graybox.pt",
        "models/hybrid.pt",
        "reports/train_hybrid",
    ],
    "evaluate": ["data/windows", "data/prepared", "reports/evaluate"],
    "compare": ["data/windows", "data/prepared", "reports/compare"],
    "monitor": [
        "data/raw",
        "data/windows",
        "data/prepared",
        "models/reidentified.pt",
        "reports/monitor",
    ],
    "report": [
        "reports",
        "reports/REPORT.md",
        "reports/figures",
        "benchmarks/hpo",
        "benchmarks/monitor_detection",
    ],
}
