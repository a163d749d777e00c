"""The report in the paper's format (Sec. 4): Tables 4-6 as Markdown with the paper's own numbers
beside ours, the improvement sentence computed from the table, and Figures 7-13 as PNG files
(matplotlib, so that they show offline and on GitHub)."""

import math
from pathlib import Path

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
STATE_FIGURES = {  # figure number: (title, states, unit)
    10: ("position", ("x", "y", "z"), "m"),
    11: ("linear velocity", ("u", "v", "w"), "m/s"),
    12: ("angular velocity", ("p", "q", "r"), "rad/s"),
    13: ("attitude", ("phi", "theta", "psi"), "rad"),
}
METHOD_STYLE = {
    "true": ("k", "-"),
    "truth": ("k", "-"),
    "recorded": ("k", "-"),
    "unoptimized": ("tab:orange", "--"),
    "optimized": ("tab:blue", "-"),
    "dr": ("tab:green", ":"),
    "hybrid": ("tab:red", "-"),
    "ridge": ("tab:purple", "-."),
    "ridge_structured": ("tab:brown", "--"),
}
# Every method of the tables: the paper's three, then the hybrid and the two ridge references.
METHODS = {
    "Unoptimized": "unoptimized",
    "DR": "dr",
    "Optimized method": "optimized",
    "Hybrid (physics-structured)": "hybrid",
    "Ridge": "ridge",
    "Ridge, physics-structured": "ridge_structured",
}
GROUPS = ("position", "attitude", "linear_velocity", "angular_velocity")
GROUPS_NOTE = (
    "The paper's tables score the recorded (noisy) state changes, on which a one-step model "
    "gains by predicting the noise of the current reading. Where the log is simulated, the same "
    "predictions are also scored against the noise-free truth: the measure of a model of the "
    "dynamics. The ridge references use the hybrid's time step."
)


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
    """One-step MSE per state group and method (`against`: "" recorded, "_truth" the truth)."""
    rows = [
        [method, *(fmt(details[key][f"{split}{against}_mse_{g}"]) for g in GROUPS)]
        for method, key in METHODS.items()
        if f"{split}{against}_mse" in details[key]
    ]
    return markdown(pd.DataFrame(rows, columns=["Method", *GROUPS]))


def reduction(ours: float, other: float) -> float:
    """How much smaller `ours` is than `other`, in % of `other` (negative: larger)."""
    return 100.0 * (other - ours) / other


def improvement_sentence(
    values: dict[str, dict[str, float]], method: str, others: list[str]
) -> str:
    """The paper's sentence, with the percentages computed from the table's printed values."""
    parts = []
    for m in METRICS:
        shown = {k: float(fmt(v[m])) for k, v in values.items()}  # as printed in the table
        pcts = ", ".join(f"{reduction(shown[method], shown[o]):.2f}%" for o in others)
        parts.append(f"{m.upper()} ({pcts})")
    names = ["the unoptimized approach" if o == "Unoptimized" else o for o in others]
    against = " and ".join([", ".join(names[:-1]), names[-1]] if len(names) > 2 else names)
    return (
        f"Compared with {against}, the {method.lower()} shows less "
        f"{', '.join(parts[:-1])}, and {parts[-1]} (a negative percentage means more error)."
    )


# -- figures ---------------------------------------------------------------------------------
def _figure(path: Path, draw, size=(7.0, 4.0)) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=size, dpi=110)
    draw(fig)
    fig.tight_layout()
    fig.savefig(path, metadata={"Software": None})
    plt.close(fig)


def loss_figure(path: Path, loss: pd.DataFrame, title: str) -> None:
    def draw(fig):
        ax = fig.add_subplot()
        ax.semilogy(loss["epoch"], loss["train_loss"], label="train")
        ax.semilogy(loss["epoch"], loss["val_loss"], label="validation")
        ax.set(xlabel="epoch", ylabel="MSE loss (normalised)", title=title)
        ax.legend()

    _figure(path, draw)


def stage_loss_figure(path: Path, stages: pd.DataFrame, losses: pd.DataFrame) -> None:
    def draw(fig):
        ax = fig.add_subplot()
        for i, (_, row) in enumerate(stages.iterrows(), start=1):
            curve = losses[losses["configuration"] == row["configuration"]]
            ax.semilogy(
                curve["epoch"],
                curve["train_loss"],
                label=f"proc{i} (episode {row['episode']}) {row['configuration']}",
            )
        ax.set(
            xlabel="epoch",
            ylabel="training loss (normalised MSE)",
            title="Loss curves of the five stage models (paper Fig. 8)",
        )
        ax.legend(fontsize=8)

    _figure(path, draw)


def stage_error_figure(path: Path, stages: pd.DataFrame) -> None:
    def draw(fig):
        ax = fig.add_subplot()
        x = [f"proc{i}\nep. {e}" for i, e in enumerate(stages["episode"], start=1)]
        ax.plot(x, stages["val_mae"], "o-", label="MAE")
        ax.plot(x, stages["val_mse"] * 1000, "s-", label="MSE x 1000")
        ax.plot(x, stages["val_rmse"], "^-", label="RMSE")
        ax.set(ylabel="validation error (normalised)", title="Errors at the five stages (Fig. 9)")
        ax.legend()

    _figure(path, draw)


def state_figure(path: Path, number: int, series: pd.DataFrame, methods: list[str]) -> None:
    title, states, unit = STATE_FIGURES[number]

    def draw(fig):
        for j, state in enumerate(states, start=1):
            ax = fig.add_subplot(len(states), 1, j)
            for method in ["true", *methods]:
                color, style = METHOD_STYLE[method]
                ax.plot(
                    series["t"],
                    series[f"{state}_{method}"],
                    style,
                    color=color,
                    lw=1.2,
                    label=method,
                )
            ax.set_ylabel(f"{state} ({unit})")
        ax.set_xlabel("time on the test trajectory (s)")
        fig.axes[0].set_title(f"One-step predicted {title}, test trajectory (paper Fig. {number})")
        fig.axes[0].legend(fontsize=8, ncol=4)

    _figure(path, draw, size=(8.0, 6.5))


def open_loop_figure(path: Path, paths: pd.DataFrame, multistep: pd.DataFrame, dt: float) -> None:
    """Open-loop test trajectories (north-east plane, depth) from a few start points, and the
    position error against horizon of every method."""
    shown = [
        m for m in ("truth", "recorded", "dr", "optimized", "hybrid") if m in set(paths.method)
    ]

    def draw(fig):
        plane, depth, error = (fig.add_subplot(1, 3, j) for j in (1, 2, 3))
        for method in shown:
            color, style = METHOD_STYLE[method]
            for k, (_, one) in enumerate(paths[paths["method"] == method].groupby("start_t")):
                label = method if k == 0 else None
                plane.plot(one["y"], one["x"], style, color=color, lw=1.3, label=label)
                time = one["start_t"] + one["step"] * dt
                depth.plot(time, one["z"], style, color=color, lw=1.3)
        plane.set(xlabel="east (m)", ylabel="north (m)", title="open loop, north-east")
        plane.set_aspect("equal", adjustable="datalim")
        depth.set(xlabel="time on the test trajectory (s)", ylabel="depth (m)", title="depth")
        depth.invert_yaxis()
        rows = multistep[(multistep["split"] == "test") & (multistep["target"] == "recorded")]
        for method, group in rows.groupby("method", sort=False):
            color, style = METHOD_STYLE[method]
            error.loglog(group["horizon"], group["position_error_m"], "o" + style, color=color)
            error.plot([], [], "o" + style, color=color, label=method)
        error.set(xlabel="horizon H (steps)", ylabel="position error at H (m)", title="error")
        plane.legend(fontsize=8)
        error.legend(fontsize=7)
        fig.suptitle("Open-loop rollouts on the test trajectory")

    _figure(path, draw, size=(13.0, 4.5))


def multistep_figure(path: Path, multistep: pd.DataFrame, split: str) -> None:
    def draw(fig):
        rows = multistep[(multistep["split"] == split) & (multistep["target"] == "recorded")]
        for j, (column, label) in enumerate(
            [("position_error_m", "position error at H (m)"), ("m_h", "M^H (Eq. 25)")], start=1
        ):
            ax = fig.add_subplot(1, 2, j)
            for method, group in rows.groupby("method", sort=False):
                color, style = METHOD_STYLE[method]
                ax.loglog(group["horizon"], group[column], "o" + style, color=color, label=method)
            ax.set(xlabel="horizon H (steps)", ylabel=label)
        fig.axes[0].legend()
        fig.suptitle(f"Multi-step error against horizon ({split})")

    _figure(path, draw, size=(9.0, 4.0))


# -- text ------------------------------------------------------------------------------------
def intro(params, field: bool) -> str:
    data = (
        f"the field log `{params.prepare.source}`"
        if field
        else "the simulated Sailfish-210 (6-DOF model, sensor noise)"
    )
    return (
        f"Reproduction of Tables 4-6 and Figures 7-13 of the paper on {data}. Errors are in the "
        "normalised units of Eq. 23-24 (the paper's scale), over all 12 state changes. The "
        "paper's numbers come from its own vehicle data and noise, so their size is not "
        "comparable one to one; the trends and ratios are."
    )


def table4_note(search: dict) -> str:
    return (
        f"Episodes are this run's ({search['episodes']} in all, {search['configurations']} "
        f"configurations of {search['grid_size']}, {search['steps']} agent steps); each row is "
        "the best configuration found by the end of that episode. The paper ran 100 episodes."
    )


def field_label(source: str) -> str:
    if Path(source).parts[:2] == ("data", "raw"):
        return (
            f"Data: `{source}`, the simulator's faulty field-like log (dropouts, spikes, frozen "
            "readings, duplicated and out-of-order rows). It is synthetic, not a sea trial."
        )
    return f"Data: the field log `{source}`."


def multistep_table(multistep: pd.DataFrame, split: str, target: str = "recorded") -> str:
    """M^H and position error at every horizon, one column per method, one table per measure."""
    rows = multistep[(multistep["split"] == split) & (multistep["target"] == target)]
    wide = rows.pivot(index="horizon", columns="method", values=["m_h", "position_error_m"])
    methods = [m for m in METHODS.values() if m in rows["method"].values]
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


def accuracy_sections(details: dict, multistep: pd.DataFrame) -> list[str]:
    """The per-group and multi-step sections (test trajectory), against the recorded states and,
    for a simulated log, against the truth."""
    truth = "test_truth_mse" in details["dr"]
    lines = ["## One-step MSE per state group (test trajectory)", "", GROUPS_NOTE, ""]
    lines += ["Against the recorded states:", "", group_table(details, "test"), ""]
    if truth:
        lines += ["Against the truth:", "", group_table(details, "test", "_truth"), ""]
    lines += ["## Multi-step error (test trajectory)", "", "Against the recorded states:", ""]
    lines += [multistep_table(multistep, "test"), ""]
    if truth:
        lines += ["Against the truth:", "", multistep_table(multistep, "test", "truth"), ""]
    return lines


def state_figure_name(number: int) -> str:
    return f"fig{number}_{STATE_FIGURES[number][0].replace(' ', '_')}.png"


def figure_links(field: bool) -> list[str]:
    names = [
        ("fig07_baseline_loss.png", "Figure 7: training loss of the unoptimised network"),
        ("fig08_stage_losses.png", "Figure 8: loss curves of the five stage models of Table 4"),
        ("fig09_stage_errors.png", "Figure 9: MAE, MSE x 1000 and RMSE at the five stages"),
        *[(state_figure_name(n), f"Figure {n}: {STATE_FIGURES[n][0]}") for n in STATE_FIGURES],
        ("multistep.png", "Multi-step error against horizon, every method"),
        ("open_loop.png", "Open-loop trajectories over 10 s and position error against horizon"),
    ]
    return [f"### {title}\n\n![{title}](figures/{name})\n" for name, title in names]


def settings(params, baseline: dict, search: dict, hybrid: dict, details: dict) -> str:
    train = params.train
    items = [
        f"seed {params.seed}; data: `{params.prepare.source}`, dt {params.prepare.dt} s",
        f"windows: {params.window.n_train} train, the rest of the identification log validate; "
        f"longest time step {max(params.search.space.time_step)}",
        f"training: {train.epochs} epochs, Adam lr {train.learning_rate}, "
        f"patience {train.patience}",
        f"unoptimised network {details['unoptimized']['configuration']}: "
        f"{baseline['train_seconds']:.0f} s of training",
        f"search: actions `{params.search.actions}`, start `{params.search.start}`, "
        f"{params.search.steps_per_episode} steps per episode, budget "
        f"{params.search.max_trainings} trainings; {search['trained']} trained, "
        f"{search['cached']} from the trial cache, {search['revisits']} revisits; "
        f"{search['search_seconds']:.0f} s",
        f"optimised network {details['optimized']['configuration']}",
        f"hybrid {details['hybrid']['configuration']}: {params.hybrid.epochs} epochs at most "
        f"(patience {params.hybrid.patience}, best epoch {hybrid['best_epoch']}), "
        f"{params.hybrid.rollout_steps}-step training loss, "
        f"{'residual on the structured ridge' if params.hybrid.residual else 'no base model'}; "
        f"{hybrid['train_seconds']:.0f} s of training; ridge references at time step "
        f"{details['ridge']['configuration'].split()[-1]}, alpha "
        f"{params.train_baseline.ridge_alpha:g}",
        f"multi-step horizons {params.evaluate.horizons}; figures show "
        f"{params.report.stretch_s[0]:g}-{params.report.stretch_s[1]:g} s of the test trajectory",
    ]
    if "noise_floor_mse" in baseline:
        items.append(
            f"noise floor (smallest one-step MSE the sensor noise allows): "
            f"{fmt(baseline['noise_floor_mse'])}"
        )
    return "\n".join(f"- {item}" for item in items) + (
        "\n\nReproduce: `make run` (or `dvc repro`) with this params.yaml:"
    )


def monitor_figure(
    path: Path, checks: pd.DataFrame, events: pd.DataFrame, sigma: float, change_at: float | None
) -> None:
    """The monitor's score against log time, sigma, the change and each re-identification."""

    def draw(fig):
        ax = fig.add_subplot(1, 1, 1)
        ax.semilogy(
            checks["t"], checks["score_never_retrained"], color="0.6", label="never retrained"
        )
        ax.semilogy(checks["t"], checks["score"], "b-", lw=1.5, label="model in use")
        ax.axhline(sigma, color="r", ls="--", label=f"sigma = {sigma:g}")
        if change_at is not None:
            ax.axvline(change_at, color="k", ls=":", lw=2, label="the vehicle changes")
        for kind, color in [("swap", "g"), ("keep", "orange")]:
            for k, t in enumerate(events.loc[events["event"] == kind, "t"]):
                label = f"re-identified ({'swapped in' if kind == 'swap' else 'kept the old'})"
                ax.axvline(t, color=color, alpha=0.7, label=label if k == 0 else None)
        ax.set(xlabel="log time (s)", ylabel="score (x the model's validation error)")
        ax.set_title("Online accuracy check and re-identification")
        ax.legend(fontsize=8)

    _figure(path, draw, size=(9.0, 4.0))


def monitor_intro(cfg) -> str:
    simulated = "the simulated log of a vehicle that changes part-way"
    source = simulated if cfg.source == "simulated" else cfg.source
    return (
        f"The {cfg.model} model is checked every {cfg.check_every_s:g} s on the last "
        f"{cfg.window_s:g} s of {source}, received as a vehicle receives it. Its score is in "
        "units of its own validation error: the larger of the worst channel's one-step MSE "
        f"ratio and the ratio of the position error of {cfg.drift_s:g} s open-loop rollouts. "
        f"Above sigma = {cfg.sigma:g} it is re-identified on the data received since the last "
        f"time (at least {cfg.min_data_s:g} s), and swapped in only if it scores better on "
        f"the newest {cfg.holdout_s:g} s, which it did not train on."
    )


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
                (f"mean one-step MSE {title} (12 changes)", f"{fmt(mse)} / {fmt(never_mse)}")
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


HPO_KEYS = ["n_n1", "n_n2", "batch_size", "time_step"]


def search_worth_section(
    spread: pd.DataFrame | None,
    bench: pd.DataFrame | None,
    winner: dict[str, int],
    baseline: tuple[tuple[int, ...], float],
    search_mse: float,
) -> list[str]:
    """ "Is the search worth it?": the replay's table and figure, the seed spread beside the
    search's gain, and the ranks of the search's winner and of the baseline in the exhaustive
    table (benchmarks/hpo/spread.csv, summary.csv). Without them, how to build them."""
    lines = ["## Is the search worth it?", ""]
    if spread is None or bench is None:
        return lines + [
            "The exhaustive table is not built: `dvc repro benchmarks/hpo/dvc.yaml`, then "
            '`python benchmarks/hpo/replay.py` (README, "Is the search worth it?").',
            "",
        ]
    spread = spread.set_index(HPO_KEYS)
    relative = float((spread["std"] / spread["mean"]).median())
    (base_config, base_mse), gain = baseline, 1 - search_mse / baseline[1]
    lines += [
        f"From the exhaustive table `benchmarks/hpo/table.csv`: {len(spread)} configurations x "
        f"{int(spread['count'].max())} seeds at the `train` settings "
        "(`dvc repro benchmarks/hpo/dvc.yaml`), and its replay (`python "
        "benchmarks/hpo/replay.py`): each optimizer sees one seed's val MSE per configuration, "
        "regret is on the seed mean, 0 for the best configuration and 1 for the grid's median.",
        "",
        markdown(bench.round(3)),
        "",
        "![regret curves](../benchmarks/hpo/regret.png)",
        "",
        f"- Seed-to-seed spread of the val MSE (std / mean), median over configurations: "
        f"{relative:.1%}; this run's search lowered the val MSE by {gain:.1%} "
        f"({fmt(base_mse)} to {fmt(search_mse)}) from the baseline.",
    ]
    winner_config = tuple(winner[k] for k in HPO_KEYS)
    for name, config in [("search's winner", winner_config), ("baseline", base_config)]:
        if config in spread.index:
            row = spread.loc[config]
            lines.append(
                f"- The {name} {config}: rank {int(row['rank'])} of {len(spread)} by seed "
                f"mean, val MSE {fmt(row['mean'])} +- {fmt(row['std'])} (seeds: "
                f"{fmt(row['min'])} to {fmt(row['max'])})."
            )
        else:
            lines.append(f"- The {name} {config} is not in the table's grid.")
    return lines + ["", search_reading(spread, bench, relative), ""]


def search_reading(spread: pd.DataFrame, bench: pd.DataFrame, relative: float) -> str:
    """The plain sentence on what the replay says about the paper's claim, from the numbers."""
    rows = bench.set_index("optimizer")
    agent, random, tpe = (
        rows.loc[name]
        for name in ("Q-learning, improved (default)", "random search", "TPE (Optuna)")
    )
    top = 1 - spread["mean"].min() / spread["mean"].median()
    at = "median regret @25"

    others = {"random search": random, "TPE": tpe}
    beaten = [name for name, other in others.items() if agent[at] < other[at] - 0.02]
    claim = {
        0: "holds against the unoptimised baseline, not against random search or TPE",
        1: f"holds against the unoptimised baseline and {''.join(beaten)}, not the other",
        2: "holds: it beats random search and TPE as well as the unoptimised baseline",
    }[len(beaten)]
    return (
        f"Reading: the seed-to-seed spread ({relative:.1%} of the MSE) is of the size of the "
        f"whole top of the grid (the best configuration is {top:.1%} below the median), so an "
        "optimizer that ranks configurations by one seed's MSE cannot tell the best ones apart. "
        f"At 25 trainings the improved Q-learning's median regret is {agent[at]:.3f}, random "
        f"search's {random[at]:.3f} and TPE's {tpe[at]:.3f} (a difference under 0.02 is "
        "within the noise of 200 repeats); it trained a top-1 % configuration in "
        f"{agent['top-1% trained @25']:.0%} of the repeats (random search "
        f"{random['top-1% trained @25']:.0%}, TPE {tpe['top-1% trained @25']:.0%}). The "
        f"paper's claim that its Q-learning finds better hyperparameters {claim}."
    )
