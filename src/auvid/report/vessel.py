"""The report of a vessel's trials: the whole-trial scores of every family per trial, the zigzag
figures of merit measured beside predicted, and a figure per trial (heading against time, and the
track) with the measured trace and every family's simulation."""

from pathlib import Path

import numpy as np
import pandas as pd

from auvid.report.figures import _figure
from auvid.report.tables import markdown

FAMILY_STYLE = {  # family: (label, colour, line)
    "measured": ("measured", "k", "-"),
    "graybox": ("gray-box (MMG-type terms)", "tab:cyan", "-"),
    "linear": ("linear", "tab:purple", "-."),
    "lstm": ("LSTM (the paper's)", "tab:blue", "--"),
    "dead_reckoning": ("dead reckoning", "tab:green", ":"),
}


def trial_figure(path: Path, name: str, traces: dict[str, pd.DataFrame]) -> None:
    """Heading (deg) against time and the track (y against x) of one trial."""

    def draw(fig):
        heading, track = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
        for family, trace in traces.items():
            label, colour, line = FAMILY_STYLE[family]
            style = {"color": colour, "linestyle": line, "label": label, "linewidth": 1.2}
            heading.plot(trace["t"], np.degrees(trace["psi"]), **style)
            track.plot(trace["y"], trace["x"], **style)
        heading.set(xlabel="t (s)", ylabel="heading (deg)", title=f"{name}: heading")
        heading.set_ylim(*heading_limits(traces["measured"]))
        track.set(xlabel="y (m)", ylabel="x (m)", title="track")
        track.set_aspect("equal", adjustable="datalim")
        heading.legend(fontsize=7)

    _figure(path, draw, size=(10.0, 4.0))


def heading_limits(measured: pd.DataFrame) -> tuple[float, float]:
    """The measured heading's range, three times as wide: a simulation that drifts away leaves
    the axes readable."""
    low, high = np.degrees([measured["psi"].min(), measured["psi"].max()])
    middle, half = (low + high) / 2, (high - low) / 2
    return middle - 3 * half, middle + 3 * half


def scores_table(scores: pd.DataFrame) -> str:
    """One row per trial and family: RMSEs and the overshoots, measured / predicted."""
    rows = []
    for _, row in scores.iterrows():
        rows.append(
            {
                "trial": row["trial"],
                "family": FAMILY_STYLE[row["family"]][0],
                "heading RMSE (deg)": f"{row['heading_rmse_deg']:.2f}",
                "yaw rate RMSE (deg/s)": f"{row['yaw_rate_rmse_deg_s']:.3f}",
                "track RMSE (m)": f"{row['track_rmse_m']:.2f}",
                "1st overshoot (deg)": marks(row, 1),
                "2nd overshoot (deg)": marks(row, 2),
            }
        )
    return markdown(pd.DataFrame(rows))


def selection_table(selection: pd.DataFrame) -> str:
    """Every gray-box candidate with its mean scores on the val trials."""
    return markdown(
        pd.DataFrame(
            {
                "terms": selection["terms"],
                "ridge penalty": selection["ridge_alpha"].map("{:g}".format),
                "val heading RMSE (deg)": selection["heading_rmse_deg"].map("{:.2f}".format),
                "val track RMSE (m)": selection["track_rmse_m"].map("{:.2f}".format),
                "fit (s)": selection["fit_seconds"].map("{:.3f}".format),
                "chosen as": selection["chosen"].fillna(""),
            }
        )
    )


def marks(row: pd.Series, i: int) -> str:
    measured, predicted = row[f"measured_overshoot_{i}_deg"], row[f"predicted_overshoot_{i}_deg"]
    return f"{measured:.2f} / {predicted:.2f}"


def document(
    details: dict, selection: pd.DataFrame, scores: pd.DataFrame, figures: list[str]
) -> str:
    """REPORT.md of the vessel."""
    trials = details["trials"]
    test = scores[scores["role"] == "test"]
    best = test.groupby("family")["heading_rmse_deg"].mean().idxmin()
    lines = [
        f"# {details['vessel']}: manoeuvring models on whole trials",
        "",
        f"Identified on {', '.join(trials['ident'])}; every setting chosen on "
        f"{', '.join(trials['val'])}; reported on {', '.join(trials['test'])}, which were named "
        "before any model was fitted. Each trial is simulated open-loop from its first state "
        "with the measured rudder and propeller, over its whole length.",
        "",
        f"Lowest mean heading RMSE on the test trials: **{FAMILY_STYLE[best][0]}**. The "
        f"gray-box is {details['graybox']}; the linear model {details['linear']}; the "
        f"{details['lstm']} trained in {details['lstm_seconds']:.0f} s.",
        "",
        "## Test trials",
        "",
        "Overshoots are measured / predicted.",
        "",
        scores_table(test),
        "",
        "## Validation trial (chose the gray-box's terms and penalty)",
        "",
        scores_table(scores[scores["role"] == "val"]),
        "",
        selection_table(selection),
        "",
        "## Figures",
        "",
        *[f"![{name}]({name}.png)" for name in figures],
        "",
    ]
    return "\n".join(lines)
