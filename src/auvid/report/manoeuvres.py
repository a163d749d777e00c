"""The report's section on the standard manoeuvres (evaluate.manoeuvres): each model's turning
circles and zigzags, simulated from the runs' approach, at the ship's scale and per ship length,
and a figure with the turning circles' tracks at the model's and at the ship's scale."""

from pathlib import Path

import pandas as pd

from auvid.report.figures import method_styles, save_figure
from auvid.report.tables import markdown

TURN = {  # a figure of the turning circle -> its column
    "advance / L": "advance_per_length",
    "tactical diameter / L": "tactical_diameter_per_length",
    "tactical diameter (m)": "tactical_diameter_m",
    "steady diameter / L": "steady_diameter_per_length",
    "speed loss (%)": "speed_loss",
    "time to 90 deg (s)": "time_to_90_deg_s",
}
ZIGZAG = {  # a figure of the zigzag -> its column
    "1st overshoot (deg)": "overshoot_1_past_check_deg",
    "2nd overshoot (deg)": "overshoot_2_past_check_deg",
    "time to 1st overshoot (s)": "time_to_overshoot_1_s",
}


def figures_table(table: pd.DataFrame, columns: dict[str, str], details: dict) -> str:
    rows = table.assign(method=table["method"].map(lambda n: details[n]["title"]))
    shown = rows[["method", "manoeuvre"]].rename(columns=str.capitalize)
    for title, column in columns.items():
        values = rows[column] * (100 if column == "speed_loss" else 1)
        shown[title] = values.map(lambda v: "" if pd.isna(v) else f"{v:.2f}")  # NaN: not reached
    return markdown(shown)


def section(params, table_csv: Path, details: dict[str, dict]) -> list[str]:
    """The section's lines from manoeuvres.csv, at the ship's scale."""
    table = pd.read_csv(table_csv)
    cfg, ship = params.evaluate.manoeuvres, table[table["scale"] == "ship"]
    speed = ship["approach_speed_m_s"].iloc[0]
    turns = ship[ship["manoeuvre"].str.startswith("turning")]
    zigzags = ship[ship["manoeuvre"].str.startswith("zigzag")]
    return [
        "## Standard manoeuvres",
        "",
        f"Every trained model's turning circles and zigzags (IMO MSC.137(76)), simulated "
        f"open-loop for {cfg.seconds:g} s at the model's scale from the approach of the ident "
        "and val runs (their speed and propeller speed at the first execute, their rudder "
        f"rate), shown at the ship's scale by Froude's law (lambda {cfg.scale:g}: approach "
        f"{speed:.2f} m/s, L {cfg.length_m * cfg.scale:g} m; evaluate/manoeuvres.csv has both "
        "scales). No trial of these was run: the models' extrapolation, not a score.",
        "",
        figures_table(turns, TURN, details),
        "",
        "Zigzags under the rule, overshoots past the nominal check angle:",
        "",
        figures_table(zigzags, ZIGZAG, details),
        "",
        "![turning circles](figures/turning_circles.png)",
        "",
    ]


def turning_figure(folder: Path, paths_csv: Path, details: dict[str, dict]) -> None:
    """The turning circles' tracks (manoeuvres_paths.csv) at the model's and the ship's scale."""
    styles, paths = method_styles(details), pd.read_csv(paths_csv)

    def draw(fig):
        for i, (scale, rows) in enumerate(paths.groupby("scale", sort=False)):
            axes = fig.add_subplot(1, 2, i + 1)
            # the median method's reach, widened: a model that runs away leaves the axes
            reach = rows[["x", "y"]].abs().groupby(rows["method"]).max().max(axis=1)
            limit = 1.5 * float(reach.median())
            for (method, _), track in rows.groupby(["method", "manoeuvre"], sort=False):
                colour, line = styles[method]
                axes.plot(track["y"], track["x"], color=colour, linestyle=line, linewidth=1.0)
            for method in dict.fromkeys(rows["method"]):
                axes.plot([], [], color=styles[method][0], label=details[method]["title"])
            axes.set(xlabel="y (m)", ylabel="x (m)", title=f"turning circles, {scale} scale")
            axes.set(xlim=(-limit, limit), ylim=(-limit, limit), aspect="equal")
        fig.axes[0].legend(fontsize=7)

    save_figure(folder / "turning_circles.png", draw, size=(11.0, 5.0))
