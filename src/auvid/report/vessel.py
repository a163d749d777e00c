"""The report of a vessel's trials: the whole-trial scores of every family per trial, the zigzag
figures of merit measured beside predicted, and a figure per trial (heading against time, and the
track) with the measured trace and every family's simulation."""

import os
from pathlib import Path

import numpy as np
import pandas as pd

from auvid.evaluation.yawbalance import CASES as BALANCED
from auvid.report.figures import save_figure
from auvid.report.tables import markdown
from auvid.schema import Shown

MEASURED = Shown(title="measured", style=["k", "-"])  # the trace every simulation is drawn against


CASES = {  # a rudder case of the scores -> what its table shows
    "measured": "The measured rudder replayed, with the mean yaw balance of the trials the model "
    "was fitted on. Overshoots are measured / predicted.",
    "zigzag rule": "The zigzag rule's rudder. Overshoots are measured / predicted.",
    BALANCED["reversals"]: "The measured rudder replayed, each model's yaw acceleration shifted "
    "by the constant that puts its heading at the switching angle at each of the rudder's "
    "reversals (the trial's yaw balance, from its rudder log and the zigzag rule's switching "
    "angle: a prediction). Overshoots are measured / predicted.",
    BALANCED["own"]: "The measured rudder replayed, each model's yaw acceleration shifted by the "
    "constant that fits the trial's own heading best (a diagnostic: found on the heading it is "
    "scored on, it shows what the dynamics are worth apart from the trial's yaw balance, which "
    "no other trial tells). Overshoots are measured / predicted.",
}
PANELS = {  # the rudder cases a trial's figure draws -> their titles
    "measured": "measured rudder, mean balance",
    BALANCED["reversals"]: "measured rudder, balance from the reversals",
    "zigzag rule": "zigzag rule",
}
BALANCES = {  # graybox.balance -> the replay the selection scores
    "reversals": "each trial's yaw balance from its rudder's reversals",
    "own": "each trial's own yaw balance",
    "fitted": "the mean intercept of the trials the candidate was fitted on",
}


def trial_figure(
    path: Path, name: str, traces: dict[str, dict[str, pd.DataFrame]], methods: dict[str, Shown]
) -> None:
    """Heading (deg) against time under each of `PANELS`, and the track (x against y) under the
    measured rudder, of one trial: `traces[rudder][family]`, drawn as `methods` say."""
    measured = traces["measured"]["measured"]

    def draw(fig):
        *panels, track = (
            fig.add_subplot(1, len(PANELS) + 1, i + 1) for i in range(len(PANELS) + 1)
        )
        for axes, (rudder, title) in zip(panels, PANELS.items(), strict=True):
            for family, trace in ({"measured": measured} | traces[rudder]).items():
                shown = MEASURED if family == "measured" else methods[family]
                colour, line = shown.style
                style = {"color": colour, "linestyle": line, "label": shown.title, "linewidth": 1.1}
                axes.plot(trace["t"], np.degrees(trace["psi"]), **style)
                if rudder == "measured":
                    track.plot(trace["y"], trace["x"], **style)
            axes.set(xlabel="t (s)", ylabel="heading (deg)", title=title)
            axes.set_ylim(*heading_limits(measured))
        track.set(xlabel="y (m)", ylabel="x (m)", title="track (measured rudder)")
        track.set_aspect("equal", adjustable="datalim")
        panels[0].legend(fontsize=7)
        fig.suptitle(name)

    save_figure(path, draw, size=(17.0, 4.2))


def heading_limits(measured: pd.DataFrame) -> tuple[float, float]:
    """The measured heading's range, three times as wide: a simulation that drifts away leaves
    the axes readable."""
    low, high = np.degrees([measured["psi"].min(), measured["psi"].max()])
    middle, half = (low + high) / 2, (high - low) / 2
    return middle - 3 * half, middle + 3 * half


def scores_table(scores: pd.DataFrame, methods: dict[str, Shown]) -> str:
    """One row per trial and family: RMSEs and the overshoots, measured / predicted."""
    rows, prefix = [], common_prefix(scores["trial"])
    for _, row in scores.iterrows():
        rows.append(
            {
                "trial": row["trial"].removeprefix(prefix),
                "family": methods[row["family"]].title,
                "heading RMSE (deg)": f"{row['heading_rmse_deg']:.2f}",
                "yaw rate RMSE (deg/s)": f"{row['yaw_rate_rmse_deg_s']:.3f}",
                "track RMSE (m)": f"{row['track_rmse_m']:.2f}",
                "1st overshoot (deg)": marks(row, 1),
                "2nd overshoot (deg)": marks(row, 2),
            }
        )
    return markdown(pd.DataFrame(rows))


def common_prefix(names: pd.Series) -> str:
    """What every trial's name starts with, up to its last underscore (HSVA_CPMC_KVLCC2_)."""
    prefix = os.path.commonprefix(list(names))
    return prefix[: prefix.rfind("_") + 1]


def selection_table(selection: pd.DataFrame, balance: str) -> str:
    """Every gray-box candidate with its mean scores on the trials it was not fitted on: the
    measured rudder replayed with the mean intercept and, unless `balance` is `fitted`, with
    each trial's yaw balance of that kind, and the zigzag rule."""
    balanced = f"heading_rmse_deg_{balance}_balance"
    rmse = {"heading RMSE (deg), measured rudder": selection["heading_rmse_deg"]}
    if balance != "fitted":
        rmse[BALANCED[balance].removeprefix("measured, ")] = selection[balanced]
    rmse["zigzag rule"] = selection["heading_rmse_deg_zigzag_rule"]
    return markdown(
        pd.DataFrame(
            {
                "terms": selection["terms"],
                "ridge penalty": selection["ridge_alpha"].map("{:g}".format),
                "offset per trial": selection["trial_offsets"].map({True: "yes", False: "no"}),
                "K": selection["sum_steps"],
            }
            | {name: column.map("{:.2f}".format) for name, column in rmse.items()}
            | {
                "score (deg)": selection["score"].map("{:.2f}".format),
                "track RMSE (m)": selection["track_rmse_m"].map("{:.2f}".format),
                "fit (s)": selection["fit_seconds"].map("{:.3f}".format),
                "chosen as": selection["chosen"].fillna(""),
            }
        )
    )


def marks(row: pd.Series, i: int) -> str:
    measured, predicted = row[f"measured_overshoot_{i}_deg"], row[f"predicted_overshoot_{i}_deg"]
    return f"{measured:.2f} / {predicted:.2f}"


def document(
    details: dict,
    selection: pd.DataFrame,
    scores: pd.DataFrame,
    figures: list[str],
    methods: dict[str, Shown],
) -> str:
    """REPORT.md of the vessel."""
    trials = details["trials"]
    test, val = scores[scores["role"] == "test"], scores[scores["role"] == "val"]
    means = test.groupby(["rudder", "family"])["heading_rmse_deg"].mean()
    best = {rudder: methods[means[rudder].idxmin()].title for rudder in PANELS}
    ident, chooser = ", ".join(trials["ident"]), ", ".join(trials["val"])
    identified = (
        f"Identified on {ident}; every setting chosen on {chooser}"
        if details["selection"] == "val"
        else f"The gray-box and the linear model identified on {ident} and {chooser}, every "
        f"setting chosen by leaving each of these trials out in turn; the LSTM trained on "
        f"{ident}, its epoch chosen on {chooser}"
    )
    lines = [
        f"# {details['vessel']}: manoeuvring models on whole trials",
        "",
        f"{identified}; reported on {', '.join(trials['test'])}, which were named "
        "before any model was fitted. Each trial is simulated open-loop over its whole length "
        "from its first state with the measured propeller: with the measured rudder replayed, "
        "with the mean yaw balance of the trials the model was fitted on and with the trial's "
        "own from its rudder's reversals (predictions both), under the zigzag rule the trial "
        "followed (the rudder reversed when the simulated heading reaches the switching angle, "
        "as SIMMAN simulates a zigzag) and, as a diagnostic, with the measured rudder and the "
        "yaw balance fitted on the trial's heading.",
        "",
        "Lowest mean heading RMSE on the test trials: "
        + "; ".join(f"{PANELS[rudder]}, **{family}**" for rudder, family in best.items())
        + f". The gray-box is {details['graybox']}; the linear model "
        f"{details['linear']}; the hybrid the {details['hybrid']}; the paper's network the "
        f"{details['lstm']}, found by the Q-learning search on the val trials' one-step MSE "
        f"(lstm_search.csv) in {details['lstm_seconds']:.0f} s.",
        "",
    ]
    for title, part in (("Test trials", test), ("Validation trial", val)):
        for rudder, name in (PANELS | {BALANCED["own"]: "measured rudder, own balance"}).items():
            if rudder in set(part["rudder"]):
                lines += [f"## {title}, {name}", "", CASES[rudder]]
                lines += ["", scores_table(part[part["rudder"] == rudder], methods), ""]
    lines += [
        "## The gray-box's candidates, scored on trials they were not fitted on",
        "",
        "Mean heading RMSE (deg) over the trials each was scored on. The score, the lowest "
        "kept, is the mean of the zigzag rule's and the measured rudder's, this one with "
        + BALANCES[details["balance"]]
        + ".",
        "",
        selection_table(selection, details["balance"]),
        "",
        "## Figures",
        "",
        *[f"![{name}]({name}.png)" for name in figures],
        "",
    ]
    return "\n".join(lines)
