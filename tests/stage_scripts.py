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
evaluate = importlib.import_module("evaluate")
compare = importlib.import_module("compare")
report = importlib.import_module("report")
