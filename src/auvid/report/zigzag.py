"""The report's whole-run zigzag section (evaluate.zigzag): the whole-run scores of every method
per run and rudder case, the zigzag figures of merit measured beside predicted, the gray-box's
candidates scored on whole held-out runs (graybox.selection), and a figure per run (heading
against time, and the track) with the measured trace and every method's simulation."""

import os
from pathlib import Path

import numpy as np
import pandas as pd

from auvid.evaluation.yawbalance import CASES as BALANCED
from auvid.report.figures import method_styles, save_figure
from auvid.report.splits import runs_of
from auvid.report.tables import markdown

CASES = {  # a rudder case of the scores -> what its table shows
    "measured": "A prediction: the measured rudder replayed, with {balance}. Overshoots are "
    "measured / predicted.",
    "zigzag rule": "A prediction: the zigzag rule at the run's nominal check angle (the rudder "
    "reversed when the simulated heading has turned by it, as SIMMAN simulates a zigzag), with "
    "{balance}. Overshoots are measured / predicted.",
    BALANCED["reversals"]: "Calibrated on the scored heading, not a prediction: the measured "
    "rudder replayed, each model's yaw acceleration shifted by the constant that puts its "
    "heading at the switching angle at each of the rudder's reversals, the switching angle the "
    "median of the measured heading changes there. Overshoots are measured / predicted.",
    BALANCED["own"]: "Calibrated on the scored heading, not a prediction: the measured rudder "
    "replayed, each model's yaw acceleration shifted by the constant that fits the run's own "
    "heading best (what the dynamics are worth apart from the run's yaw balance, which no other "
    "run tells). Overshoots are measured / predicted.",
}
PREDICTIONS = {"measured": "measured rudder", "zigzag rule": "zigzag rule"}  # -> titles
PANELS = PREDICTIONS | {BALANCED["reversals"]: "balance from the reversals (calibrated)"}
BALANCES = {  # graybox.selection.balance -> the yaw balance of the predictions
    "fitted": "the mean yaw balance of the runs the model was fitted on",
    "approach": "the yaw balance fitted on the run's approach (up to its first rudder execute)",
}


def run_figure(path: Path, name: str, paths: pd.DataFrame, details: dict[str, dict]) -> None:
    """Heading (deg) against time under each of `PANELS`, and the track (x against y) under the
    measured rudder, of one run: its rows of zigzag_paths.csv (method `measured`: the record),
    drawn with each method's title and style (details.json; the record as `recorded`)."""
    styles = method_styles(details)
    traces = {
        rudder: {method: rows for method, rows in part.groupby("method", sort=False)}
        for rudder, part in paths.groupby("rudder", sort=False)
    }
    measured = traces["measured"].pop("measured")

    def draw(fig):
        *panels, track = (
            fig.add_subplot(1, len(PANELS) + 1, i + 1) for i in range(len(PANELS) + 1)
        )
        for axes, (rudder, title) in zip(panels, PANELS.items(), strict=True):
            for method, trace in ({"measured": measured} | traces[rudder]).items():
                measured_trace = method == "measured"
                colour, line = styles["recorded" if measured_trace else method]
                label = "measured" if measured_trace else details[method]["title"]
                style = {"color": colour, "linestyle": line, "label": label, "linewidth": 1.1}
                axes.plot(trace["t"], np.degrees(trace["psi"]), **style)
                if rudder == "measured":
                    track.plot(trace["y"], trace["x"], **style)
            axes.set(xlabel="t (s)", ylabel="heading (deg)", title=title)
            axes.set_ylim(*widened(np.degrees(measured["psi"])))
        track.set(xlabel="y (m)", ylabel="x (m)", title="track (measured rudder)")
        track.set(xlim=widened(measured["y"]), ylim=widened(measured["x"]))
        track.set_aspect("equal", adjustable="datalim")
        panels[0].legend(fontsize=7)
        fig.suptitle(name)

    save_figure(path, draw, size=(17.0, 4.2))


def widened(measured: pd.Series) -> tuple[float, float]:
    """A measured trace's range, three times as wide: a simulation that drifts away leaves the
    axes readable."""
    low, high = measured.min(), measured.max()
    middle, half = (low + high) / 2, (high - low) / 2
    return middle - 3 * half, middle + 3 * half


def scores_table(scores: pd.DataFrame, details: dict[str, dict], prefix: str) -> str:
    """One row per run (its name without `prefix`) and method: RMSEs and the overshoots,
    measured / predicted."""
    rows = []
    for _, row in scores.iterrows():
        rows.append(
            {
                "run": row["run"].removeprefix(prefix),
                "method": details[row["method"]]["title"],
                "heading RMSE (deg)": f"{row['heading_rmse_deg']:.2f}",
                "yaw rate RMSE (deg/s)": f"{row['yaw_rate_rmse_deg_s']:.3f}",
                "track RMSE (m)": f"{row['track_rmse_m']:.2f}",
                "1st overshoot (deg)": marks(row, 1),
                "2nd overshoot (deg)": marks(row, 2),
            }
        )
    return markdown(pd.DataFrame(rows))


def common_prefix(names: list[str]) -> str:
    """What every run's name starts with, up to its last underscore (HSVA_CPMC_KVLCC2_)."""
    prefix = os.path.commonprefix(names)
    return prefix[: prefix.rfind("_") + 1]


def selection_table(selection: pd.DataFrame, prefix: str) -> str:
    """Every gray-box candidate with its mean scores on the runs it was not fitted on (under the
    measured rudder and the zigzag rule), its score and each scored run's (`score_<run>`)."""
    folds = [c for c in selection.columns if c.startswith("score_")]
    table = pd.DataFrame(
        {
            "terms": selection["terms"],
            "ridge penalty": selection["ridge_alpha"].map("{:g}".format),
            "intercept per run": selection["run_offsets"].map({True: "yes", False: "no"}),
            "K": selection["sum_steps"],
            "heading RMSE (deg), measured rudder": selection["heading_rmse_deg"],
            "zigzag rule": selection["heading_rmse_deg_zigzag_rule"],
            "score (deg)": selection["score"],
        }
        | {c.removeprefix("score_").removeprefix(prefix): selection[c] for c in folds}
        | {
            "track RMSE (m)": selection["track_rmse_m"],
            "fit (s)": selection["fit_seconds"].map("{:.3f}".format),
            "chosen as": selection["chosen"].fillna(""),
        }
    )
    return markdown(table.map(lambda v: f"{v:.2f}" if isinstance(v, float) else v))


def marks(row: pd.Series, i: int) -> str:
    measured, predicted = row[f"measured_overshoot_{i}_deg"], row[f"predicted_overshoot_{i}_deg"]
    return f"{measured:.2f} / {predicted:.2f}"


def run_figures(folder: Path, paths: pd.DataFrame, details: dict[str, dict]) -> None:
    """`run_figure` of every run of zigzag_paths.csv, as zigzag_<run>.png in `folder`."""
    for name, rows in paths.groupby("run", sort=False):
        run_figure(folder / f"zigzag_{name}.png", name, rows, details)


def section(
    params, scores_csv: Path, candidates: pd.DataFrame, details: dict[str, dict]
) -> list[str]:
    """The section's lines: the scores (zigzag.csv), the gray-box's `candidates` (with
    graybox.selection), each method's title and configuration from `details`."""
    scores = pd.read_csv(scores_csv)
    configurations = {n: d["configuration"] for n, d in details.items()}
    runs = {role: runs_of(params.prepare, role) for role in ("ident", "val", "test")}
    prefix = common_prefix([Path(r.path).stem for r in params.prepare.runs])
    means = scores.groupby(["rudder", "method"])["heading_rmse_deg"].mean()
    best = {rudder: details[means[rudder].idxmin()]["title"] for rudder in PREDICTIONS}
    selection = params.graybox.selection
    balance = BALANCES["fitted" if selection is None else selection.balance]
    lines = [
        "## Whole runs as zigzags",
        "",
        f"The networks identified on {runs['ident']}, their epochs chosen on {runs['val']}; "
        + (
            "the gray-box fitted on the ident runs"
            if selection is None or selection.folds == "val"
            else "the gray-box and the linear model fitted on the ident and val runs"
        )
        + f"; reported on {runs['test']}. Each test run is "
        "predicted open-loop over its whole length from its first state with the measured "
        "propeller, from its inputs and its approach (its states up to the first rudder "
        "execute, or through a network's first window where that is longer) and nothing later "
        "of its states: with the measured rudder replayed and under the zigzag rule at the "
        f"run's nominal check angle, both with {balance}. Two diagnostics, calibrated on the "
        "scored heading and so not predictions, replay the measured rudder with the run's yaw "
        "balance from its rudder's reversals and with the one fitted on its heading "
        "(evaluation/trialruns.py).",
        "",
        "Lowest mean heading RMSE of the predictions on the test runs: "
        + "; ".join(f"{PREDICTIONS[rudder]}, **{title}**" for rudder, title in best.items())
        + ". "
        + " ".join(f"{details[n]['title']}: {label}." for n, label in configurations.items()),
        "",
    ]
    for rudder, name in (PANELS | {BALANCED["own"]: "own balance (calibrated)"}).items():
        table = scores_table(scores[scores["rudder"] == rudder], details, prefix)
        lines += [
            f"### Test runs, {name}",
            "",
            CASES[rudder].format(balance=balance),
            "",
            table,
            "",
        ]
    if selection is not None:
        lines += [
            "### The gray-box's candidates, scored on runs they were not fitted on",
            "",
            "Mean heading RMSE (deg) of the predictions of the runs each was scored on "
            + ("(the val runs)" if selection.folds == "val" else "(each ident and val run left "
               "out in turn, the chosen one then fitted on them all)")
            + f", with {BALANCES[selection.balance]}. The score, the lowest kept, is the mean of "
            "the zigzag rule's and the measured rudder's, beside it each scored run's.",
            "",
            selection_table(candidates, prefix),
            "",
        ]  # fmt: skip
    figures = [f"![{n}](figures/zigzag_{n}.png)" for n in dict.fromkeys(scores["run"])]
    return lines + figures + [""]
