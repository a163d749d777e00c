"""Every test run simulated whole by every trained method, as a zigzag (`evaluate.zigzag`,
docs/vessels.md): open-loop from its first state with the measured propeller, under the measured
rudder (with the mean yaw balance of the runs the model was fitted on) and under the zigzag rule
the run followed (`zigzag.simulate_both`), and with each run's own yaw balance (from its
rudder's reversals, and fitted on its heading: `yawbalance.balanced_scores`). Dead reckoning
(`dr`, the first state's velocities held) is scored beside them."""

import pandas as pd

from auvid.data.runs import prepared_runs
from auvid.evaluation.yawbalance import CASES, balanced_scores
from auvid.evaluation.zigzag import COLUMNS, simulate_both
from auvid.models.checkpoint import load_checkpoint
from auvid.schema import Method

DRAWN = ("measured", CASES["reversals"], "zigzag rule")  # the cases whose paths are kept
SUFFIX = {"measured": "", "zigzag rule": "_zigzag_rule"}
SUFFIX |= {case: f"_{balance}_balance" for balance, case in CASES.items()}


def zigzag_scores(
    methods: dict[str, Method], prepared_dir: str
) -> tuple[pd.DataFrame, pd.DataFrame, dict[str, dict[str, float]]]:
    """Per test run, rudder case and method (those with a checkpoint, and `dr`): the whole-run
    scores (`zigzag.trial_scores`); the paths of the DRAWN cases (and the measured one, method
    `measured`); and per method its mean heading RMSE per case."""
    trained = {n: m for n, m in methods.items() if m.checkpoint}
    models = {n: load_checkpoint(m.checkpoint, m.family) for n, m in trained.items()}
    models["dr"] = None
    rows, paths = [], []
    for trial in prepared_runs(prepared_dir, ("test",)):
        measured = trial.table[COLUMNS].assign(rudder="measured", method="measured")
        paths.append(measured.assign(run=trial.name))
        for name, model in models.items():
            cases = simulate_both(model, trial)
            if model is not None:  # no dynamics for a yaw balance to shift
                cases |= {CASES[b]: balanced_scores(model, trial, b) for b in CASES}
            for rudder, (simulated, scores) in cases.items():
                rows.append({"run": trial.name, "role": trial.role, "rudder": rudder})
                rows[-1] |= {"method": name} | scores
                if rudder in DRAWN:
                    path = simulated[COLUMNS].assign(rudder=rudder, method=name)
                    paths.append(path.assign(run=trial.name))
        print(f"evaluate: {trial.name} simulated whole by {len(models)} methods")
    scores = pd.DataFrame(rows)
    means = scores.groupby(["method", "rudder"], sort=False)["heading_rmse_deg"].mean()
    headline = {}
    for (name, rudder), value in means.items():
        headline.setdefault(name, {})[f"heading_rmse_deg{SUFFIX[rudder]}"] = float(value)
    columns = ["run", "rudder", "method", *COLUMNS]
    return scores, pd.concat(paths)[columns].round(6), headline
