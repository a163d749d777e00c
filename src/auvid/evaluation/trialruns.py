"""Every test run simulated whole by every trained method, as a zigzag (`evaluate.zigzag`,
docs/vessels.md): predictions (`yawbalance.predicted`: the run's inputs and its approach, nothing
later of its states) open-loop from its first state with the measured propeller, under the
measured rudder and under the zigzag rule at the run's nominal check angle, with the yaw balance
`graybox.selection.balance` (`fitted`, the fitted runs' mean, without a selection); and two
diagnostics calibrated on the scored heading (`yawbalance.CASES`: each run's yaw balance from
its rudder's reversals, and fitted on its heading). Dead reckoning (`dr`, the first state's
velocities held) is scored beside them. With `evaluate.manoeuvres`, every trained method also
simulates the standard manoeuvres (`manoeuvre_tables`)."""

import pandas as pd

from auvid.data.runs import prepared_runs
from auvid.evaluation.manoeuvres import standard_manoeuvres
from auvid.evaluation.yawbalance import CASES, balanced_scores, predicted
from auvid.evaluation.zigzag import COLUMNS, Helm
from auvid.models.checkpoint import load_checkpoint
from auvid.schema import Manoeuvres, Method

DRAWN = ("measured", "zigzag rule", CASES["reversals"])  # the cases whose paths are kept
SUFFIX = {"measured": "", "zigzag rule": "_zigzag_rule"}  # the predictions' metrics


def zigzag_scores(
    methods: dict[str, Method], prepared_dir: str, balance: str = "fitted"
) -> tuple[pd.DataFrame, pd.DataFrame, dict[str, dict[str, float]]]:
    """Per test run, rudder case and method (those with a checkpoint, and `dr`): the whole-run
    scores (`zigzag.trial_scores`); the paths of the DRAWN cases (and the measured one, method
    `measured`); and per method its mean heading RMSE per predicted case (the metrics)."""
    trained = {n: m for n, m in methods.items() if m.checkpoint}
    models = {n: load_checkpoint(m.checkpoint, m.family) for n, m in trained.items()}
    models["dr"] = None
    helm = Helm.of(prepared_runs(prepared_dir, ("ident", "val")))
    rows, paths = [], []
    for trial in prepared_runs(prepared_dir, ("test",)):
        measured = trial.table[COLUMNS].assign(rudder="measured", method="measured")
        paths.append(measured.assign(run=trial.name))
        for name, model in models.items():
            cases = predicted(model, trial, helm, balance)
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
        if rudder in SUFFIX:
            headline.setdefault(name, {})[f"heading_rmse_deg{SUFFIX[rudder]}"] = float(value)
    columns = ["run", "rudder", "method", *COLUMNS]
    return scores, pd.concat(paths)[columns].round(6), headline


def manoeuvre_tables(
    methods: dict[str, Method], prepared_dir: str, cfg: Manoeuvres
) -> dict[str, pd.DataFrame]:
    """`manoeuvres.standard_manoeuvres` of every method with a checkpoint, from the approach of
    the ident and val runs: manoeuvres.csv and manoeuvres_paths.csv."""
    models = {
        n: load_checkpoint(m.checkpoint, m.family) for n, m in methods.items() if m.checkpoint
    }
    table, paths = standard_manoeuvres(models, prepared_runs(prepared_dir, ("ident", "val")), cfg)
    return {"manoeuvres.csv": table, "manoeuvres_paths.csv": paths}
