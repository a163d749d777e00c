"""The report's Markdown tables (Tables 4-6, the per-group, multi-step, monitor and
optimizer-difference tables) and the paper's published numbers they are shown beside."""

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd

# The paper's published numbers (Tables 4-6), shown beside the reproduction.
PAPER_TABLE4 = [
    (0, "(50, 50, 8, 10)", 0.001784, 7.167763e-6, 0.002677),
    (25, "(100, 100, 32, 15)", 0.001693, 7.037789e-6, 0.002652),
    (50, "(100, 150, 8, 20)", 0.001503, 6.737789e-6, 0.002302),
    (75, "(150, 50, 32, 15)", 0.001304, 6.397751e-6, 0.002129),
    (100, "(50, 100, 8, 10)", 0.001277, 4.396948e-6, 0.002096),
]

PAPER_TABLE5 = {
    "Unoptimized": (0.001784, 7.167763e-6, 0.002677),
    "DR": (0.001802, 7.203546e-6, 0.002825),
    "Optimized method": (0.001277, 4.396948e-6, 0.002096),
}

PAPER_TABLE6 = {
    "Proposed method": (6.250734, 206.830181, 23.469771),
    "DR": (17.808035, 550.071027, 37.705304),
}

PAPER_TABLE6_NOTE = (
    "The paper's Table 6 is printed as above, but its text gives the proposed method's MSE as "
    "550.830181, and its RMSE 23.469771 is not the root of either MSE: one of its entries is "
    "likely misplaced."
)

METRICS = ("mae", "mse", "rmse")

GROUPS = ("position", "attitude", "linear_velocity", "angular_velocity")


def fmt(value: float) -> str:
    return f"{value:.6f}" if abs(value) >= 1e-3 else f"{value:.6e}"


def markdown(frame: pd.DataFrame) -> str:
    head = "| " + " | ".join(frame.columns) + " |"
    rule = "|" + "|".join("---" for _ in frame.columns) + "|"
    rows = ["| " + " | ".join(str(v) for v in row) + " |" for row in frame.itertuples(index=False)]
    return "\n".join([head, rule, *rows])


def stage_episodes(episodes: pd.DataFrame) -> pd.DataFrame:
    """The rows of Table 4: the first episode and those at 25, 50, 75 and 100 % of the run (the
    best configuration so far at each)."""
    last = int(episodes["episode"].max())
    wanted = [1] + [max(1, math.ceil(f * last)) for f in (0.25, 0.5, 0.75, 1.0)]
    by_episode = episodes.set_index("episode")
    return by_episode.loc[wanted].reset_index()


def table4(stages: pd.DataFrame) -> str:
    rows = []
    for (_, ours), paper in zip(stages.iterrows(), PAPER_TABLE4, strict=True):
        rows.append(
            [
                int(ours["episode"]),
                ours["configuration"],
                *(fmt(ours[f"val_{m}"]) for m in METRICS),
                paper[0],
                paper[1],
                *(fmt(v) for v in paper[2:]),
            ]
        )
    names = ["Mean Absolute Error", "Mean Squared Error", "Root Mean Square Error"]
    columns = [
        "Episode",
        "Hyperparameter Combination",
        *names,
        "Paper: Episode",
        "Paper: Combination",
        *(f"Paper: {name}" for name in names),
    ]
    return markdown(pd.DataFrame(rows, columns=columns))


def method_table(
    values: dict[str, dict[str, float]], paper: dict | None, noise_floor: float | None = None
) -> str:
    """Method | MAE | MSE | RMSE, with the paper's row beside each it has, and the MSE's ratio
    to the noise floor when given."""
    rows = []
    for method, ours in values.items():
        row = [method, *(fmt(ours[m]) for m in METRICS)]
        if noise_floor is not None:
            row.append(f"{ours['mse'] / noise_floor:.2f}")
        if paper is not None:
            row += [fmt(v) for v in paper[method]] if method in paper else ["", "", ""]
        rows.append(row)
    columns = ["Method", "MAE", "MSE", "RMSE"]
    if noise_floor is not None:
        columns.append("MSE / noise floor")
    if paper is not None:
        columns += ["Paper: MAE", "Paper: MSE", "Paper: RMSE"]
    return markdown(pd.DataFrame(rows, columns=columns))


def group_table(details: dict, split: str, against: str = "") -> str:
    """One-step MSE per state group and method (`against`: "" recorded, "_truth" the truth),
    each method under its title."""
    rows = [
        [scores["title"], *(fmt(scores[f"{split}{against}_mse_{g}"]) for g in GROUPS)]
        for scores in details.values()
        if f"{split}{against}_mse" in scores
    ]
    return markdown(pd.DataFrame(rows, columns=["Method", *GROUPS]))


def multistep_table(multistep: pd.DataFrame, split: str, target: str = "recorded") -> str:
    """M^H and position error at every horizon, one column per method, one table per measure."""
    rows = multistep[(multistep["split"] == split) & (multistep["target"] == target)]
    wide = rows.pivot(index="horizon", columns="method", values=["m_h", "position_error_m"])
    methods = sorted(dict.fromkeys(rows["method"]), key=lambda m: m != "limit")  # limit first
    tables = []
    for value, name, show in [
        ("m_h", "M^H", fmt),
        ("position_error_m", "position error (m)", lambda v: f"{v:.3f}"),
    ]:
        table = pd.DataFrame({f"{name}, horizon H": wide.index})
        for m in methods:
            table[m] = [show(v) for v in wide[(value, m)]]
        tables.append(markdown(table))
    starts = int(rows["starts"].iloc[0])
    return "\n\n".join(tables) + (
        f"\n\nFrom {starts} start points; M^H is Eq. 25 (mean over h of half the squared "
        "normalised change error, each change predicted from fed-back states); the position "
        f"error is the distance from the {target} position after H steps."
    )


def limit_table(multistep: pd.DataFrame, split: str, horizons: tuple[int, ...]) -> str:
    """Every method's position error against the truth as a multiple of the limit's (the true
    model from the recorded state), at the given horizons."""
    rows = multistep[(multistep["split"] == split) & (multistep["target"] == "truth")]
    wide = rows.pivot(index="method", columns="horizon", values="position_error_m")
    methods = [m for m in dict.fromkeys(rows["method"]) if m != "limit"]
    table = pd.DataFrame({"method": methods})
    for h in horizons:
        table[f"H = {h}: x the limit ({wide.loc['limit', h]:.4f} m)"] = [
            f"{wide.loc[m, h] / wide.loc['limit', h]:.1f}" for m in methods
        ]
    return markdown(table)


def monitor_table(metrics: dict) -> str:
    """The monitor's figures as a two-column table (what is not applicable is left out)."""
    rows = [
        ("checks (alarmed)", f"{metrics['checks']} ({metrics['alarms']})"),
        ("re-identifications (swapped in)", f"{metrics['reidentifications']} ({metrics['swaps']})"),
    ]
    if "change_at_s" in metrics:
        delay = metrics["detection_delay_s"]
        rows += [
            ("the vehicle changes at", f"{metrics['change_at_s']:g} s"),
            ("false alarms before the change (checks)", str(metrics["false_alarms"])),
            ("detection delay", "not detected" if delay is None else f"{delay:g} s"),
        ]
    for span, title in [
        ("after_change", "after the change"),
        ("after_first_swap", "after the first swap"),
    ]:
        if f"{span}_score" in metrics:
            score, never = metrics[f"{span}_score"], metrics[f"{span}_score_never_retrained"]
            rows.append(
                (
                    f"mean score {title}: re-identified / never retrained",
                    f"{score:.2f} / {never:.2f} ({never / score:.1f}x lower)",
                )
            )
            mse, never_mse = metrics[f"{span}_mse"], metrics[f"{span}_mse_never_retrained"]
            rows.append(
                (
                    f"mean one-step MSE {title} (every recorded change)",
                    f"{fmt(mse)} / {fmt(never_mse)}",
                )
            )
    if metrics["reidentifications"]:
        rows += [
            ("longest re-identification", f"{metrics['reidentify_seconds_max']:.2f} s"),
            (
                "its seconds per second of data covered (worst)",
                f"{metrics['reidentify_seconds_per_data_second_max']:.3f}",
            ),
        ]
    return markdown(pd.DataFrame(rows, columns=["", "value"]))


def sides(rows: pd.DataFrame) -> np.ndarray:
    """Per row of differences: -1 where the agent's median regret is lower (the interval below
    zero), 1 where higher, 0 where the interval covers zero."""
    return np.where(rows["high"] < 0, -1, np.where(rows["low"] > 0, 1, 0))


def differences_table(differences: pd.DataFrame) -> str:
    reading = {0: "within the noise", -1: "Q-learning lower"}
    rows = [
        [row.versus, row.trainings, f"{row.difference:+.3f}", f"[{row.low:+.3f}, {row.high:+.3f}]"]
        + [reading.get(side, f"{row.versus} lower")]
        for row, side in zip(differences.itertuples(), sides(differences), strict=True)
    ]
    columns = ["Q-learning minus", "trainings", "median regret", "95 % interval", "reading"]
    return markdown(pd.DataFrame(rows, columns=columns))


def coefficient_table(coefficients: pd.DataFrame, recorded: Sequence[str]) -> str:
    """The gray-box model's coefficients (coefficients.csv): a row per term, a column per degree
    of freedom the log `recorded` (prepare.profile), each value with its standard error; where
    the log lacks some, a term that is 0 for every one of them (it holds a missing channel) is
    left out."""
    if not coefficients["dof"].isin(recorded).all():
        coefficients = coefficients[coefficients["dof"].isin(recorded)]
        used = coefficients.groupby("term")["value"].transform(lambda v: (v != 0).any())
        coefficients = coefficients[used]
    cells = coefficients.assign(
        cell=[
            fmt(v) if pd.isna(e) else f"{fmt(v)} ({fmt(e)})"
            for v, e in zip(coefficients["value"], coefficients["standard_error"], strict=True)
        ]
    )
    wide = cells.pivot(index="term", columns="dof", values="cell")
    order = list(dict.fromkeys(coefficients["term"]))
    wide = wide.loc[order, list(dict.fromkeys(coefficients["dof"]))].reset_index()
    return markdown(wide)


def implied_table(coefficients: pd.DataFrame) -> str:
    """The identified coefficients beside the simulator's (`implied`), with their ratio."""
    rows = coefficients[coefficients["implied"].notna()]
    return markdown(
        pd.DataFrame(
            {
                "term": rows["term"],
                "DOF": rows["dof"],
                "identified": rows["value"].map(fmt),
                "standard error": rows["standard_error"].map(fmt),
                "simulator": rows["implied"].map(fmt),
                "identified / simulator": (rows["value"] / rows["implied"]).map("{:.2f}".format),
            }
        )
    )
