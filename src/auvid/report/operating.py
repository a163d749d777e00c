"""The monitor's operating characteristic in the report: the detection delay against the size
of each change and the false alarms per hour, per alarm rule at its level
(benchmarks/monitor_detection.py writes the files this reads)."""

import json
from pathlib import Path

import numpy as np
import pandas as pd

from auvid.report.tables import markdown

FILES = ("summary.csv", "choice.json")
KINDS = {"thrust": "thrust", "rudder": "fin lift", "mass": "payload (mass)"}


def load(folder: str | Path) -> dict | None:
    """The benchmark's summary (per rule: the median test delay per change, the false alarms
    per hour) and its choice, or None without one of them."""
    summary, choice = (Path(folder) / name for name in FILES)
    if not (summary.exists() and choice.exists()):
        return None
    return {
        "summary": pd.read_csv(summary, index_col="change"),
        "choice": json.loads(choice.read_text()),
    }


def delays(summary: pd.DataFrame) -> pd.DataFrame:
    """The summary's rows of changes (kind=factor), without the false alarms."""
    return summary[summary.index.str.contains("=")]


def operating_table(data: dict) -> str:
    """Rows: each change, then the false alarms per hour; a column per rule at its level."""
    summary, levels = data["summary"], data["choice"]["levels"]
    table = delays(summary).map(lambda d: "not seen" if np.isinf(d) else f"{d:g} s")
    table.index = [i.replace("=", " x") for i in table.index]
    rates = summary.loc[summary.index.str.startswith("false alarms")]
    table = pd.concat([table, rates.map(lambda r: f"{r:.2f}")])
    symbol = {r: "sigma" if r == "threshold" else "h" for r in table.columns}
    table.columns = [f"{r} ({symbol[r]} = {levels[r]:.2f})" for r in table.columns]
    return markdown(table.rename_axis("change: median delay over the test seeds").reset_index())


def section(data: dict | None) -> list[str]:
    """The report's "Operating characteristic" subsection, or how to make its files."""
    lines = ["### The monitor's operating characteristic", ""]
    if data is None:
        return lines + [
            f"Not there ({', '.join(FILES)} in benchmarks/monitor_detection/): `python "
            'benchmarks/monitor_detection.py` (README, "Monitoring").',
            "",
        ]
    c = data["choice"]
    hours = c["hours"]
    seeds = {k: {n: ", ".join(map(str, v)) for n, v in s.items()} for k, s in c["seeds"].items()}
    rule = c["test"]
    if c["cusum_reference"] is not None:
        rule += f" {c['cusum_reference']:g}"
    lines += [
        f"From `benchmarks/monitor_detection.py` ({c['model']} model): each rule's level is the "
        f"lowest at which it alarms at most {c['rate_per_hour']:g} times per hour on "
        f"{hours['validation']:.1f} h of unchanged validation missions (seeds "
        f"{seeds['validation']['missions']}); the rule with the shortest mean delay over the "
        f"changed logs of the validation seeds {seeds['validation']['changed']} is "
        f"`{rule}`. "
        f"Below, measured on {hours['test']:.1f} h of test missions (seeds "
        f"{seeds['test']['missions']}) and the changed logs of seeds {seeds['test']['changed']}, "
        f"the change {c['change_at_s']:g} s into each log.",
        "",
        operating_table(data),
        "",
        "![operating characteristic](figures/operating.png)",
        "",
    ]
    return lines
