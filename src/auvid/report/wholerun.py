"""The report's whole-run section: the test log's longest run simulated whole by every method
(evaluation/wholerun.py), its errors as a table per target and its paths as a figure."""

from pathlib import Path

import numpy as np
import pandas as pd

from auvid.evaluation.wholerun import ERRORS
from auvid.report.figures import REFERENCE_STYLE, drawn_methods, method_styles, save_figure
from auvid.report.tables import markdown

COLUMNS = {  # whole_run.csv's error -> its column in the table, and its format
    "heading_rmse_deg": ("heading RMSE (deg)", "{:.3f}"),
    "yaw_rate_rmse_deg_s": ("yaw-rate RMSE (deg/s)", "{:.4f}"),
    "track_rmse_m": ("track RMSE (m)", "{:.3f}"),
    "surge_rmse_m_s": ("surge RMSE (m/s)", "{:.4f}"),
}
TARGETS = {"recorded": "the recorded states", "truth": "the truth"}
FIGURE = "whole_run.png"


def run_table(runs: pd.DataFrame, details: dict, target: str) -> str:
    """Method | each of ERRORS against `target`, the limit first; a diverged run shows inf."""
    rows = runs[runs["target"] == target]
    rows = rows.iloc[np.argsort(rows["method"].to_numpy() != "limit", kind="stable")]
    table = pd.DataFrame(
        {"Method": [details.get(m, {"title": m})["title"] for m in rows["method"]]}
    )
    for error in ERRORS:
        column, shown = COLUMNS[error]
        table[column] = [shown.format(v) for v in rows[error]]
    return markdown(table)


def section(runs: pd.DataFrame, details: dict, split: str) -> list[str]:
    """The section's lines: what was simulated, a table per target, the figure."""
    seconds = runs["seconds"].iloc[0]
    lines = [f"## Whole-run simulation ({split})", ""]
    what = f"the longest of the {split}" if split.endswith("runs") else f"the {split}"
    limit = "; `limit` is the simulator's own model from the same recorded state"
    lines += [
        f"Each method simulates {what} open-loop over {seconds:.0f} s, from the end of its "
        "first window to its end, with the recorded commands and its own states fed back "
        '(docs/definitions.md, "Whole-run error")'
        f"{limit if 'limit' in set(runs['method']) else ''}. Errors over the whole run:",
        "",
    ]
    for target in dict.fromkeys(runs["target"]):
        lines += [f"Against {TARGETS[target]}:", "", run_table(runs, details, target), ""]
    return lines + [f"![whole run](figures/{FIGURE})", ""]


def run_figure(folder: Path, paths: pd.DataFrame, details: dict, split: str) -> None:
    """The whole run's track (north-east) and heading against time, of the reference, the
    limit and every method the state figures draw."""
    styles = method_styles(details)
    shown = [m for m in [*REFERENCE_STYLE, *drawn_methods(details)] if m in set(paths.method)]

    def draw(fig):
        plane, heading = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
        for method in shown:
            one = paths[paths["method"] == method]
            color, style = styles[method]
            plane.plot(one["y"], one["x"], style, color=color, lw=1.2, label=method)
            heading.plot(one["t"], np.degrees(np.unwrap(one["psi"])), style, color=color, lw=1.2)
        plane.set(xlabel="east (m)", ylabel="north (m)", title="track")
        plane.set_aspect("equal", adjustable="datalim")
        heading.set(xlabel=f"time on the {split} (s)", ylabel="heading (deg)", title="heading")
        plane.legend(fontsize=7)
        fig.suptitle(f"The {split} simulated whole, open loop")

    save_figure(folder / FIGURE, draw, size=(11.0, 4.5))
