"""The report in the paper's format (Sec. 4): Tables 4-6 as Markdown with the paper's own numbers
beside ours, the improvement sentence computed from the table, and Figures 7-13 as PNG files
(matplotlib, so that they show offline and on GitHub)."""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from auvid.errors import AuvidError
from auvid.hpo.hpobench import median_differences, regrets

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


def state_figure(
    path: Path, number: int, series: pd.DataFrame, methods: list[str], split: str
) -> None:
    """Figure `number` over the test split, named `split` (SplitName.short)."""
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
        ax.set_xlabel(f"time on the {split} (s)")
        fig.axes[0].set_title(f"One-step predicted {title}, {split} (paper Fig. {number})")
        fig.axes[0].legend(fontsize=8, ncol=4)

    _figure(path, draw, size=(8.0, 6.5))


def open_loop_figure(
    path: Path, paths: pd.DataFrame, multistep: pd.DataFrame, dt: float, split: str
) -> None:
    """Open-loop trajectories on the test split `split` (north-east plane, depth) from a few
    start points, and the position error against horizon of every method."""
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
        depth.set(xlabel=f"time on the {split} (s)", ylabel="depth (m)", title="depth")
        depth.invert_yaxis()
        rows = multistep[(multistep["split"] == "test") & (multistep["target"] == "recorded")]
        for method, group in rows.groupby("method", sort=False):
            color, style = METHOD_STYLE[method]
            error.loglog(group["horizon"], group["position_error_m"], "o" + style, color=color)
            error.plot([], [], "o" + style, color=color, label=method)
        error.set(xlabel="horizon H (steps)", ylabel="position error at H (m)", title="error")
        plane.legend(fontsize=8)
        error.legend(fontsize=7)
        fig.suptitle(f"Open-loop rollouts on the {split}")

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


@dataclass(frozen=True)
class SplitName:
    """How the report names the test split: `title` in Table 5's heading, `short` elsewhere."""

    kind: str  # independent | second_log | tail, as prepare writes it
    title: str
    short: str


def split_name(params, prepare_metrics: dict, path: str) -> SplitName:
    """The test split's names, from prepare's `test_split` key (or, in metrics written before
    prepare wrote it, from params)."""
    cfg = params.prepare
    kind = prepare_metrics.get("test_split")
    if kind is None:
        simulated, second = cfg.source == "simulated", cfg.test_source is not None
        kind = "independent" if simulated else "second_log" if second else "tail"
    if kind == "independent":
        return SplitName(kind, "independent test trajectory", "test trajectory")
    if kind == "second_log":
        return SplitName(kind, f"second log `{cfg.test_source}` (test)", "test log")
    if kind == "tail":
        held = f"last {cfg.test_fraction:.0%} of the identification log, held out"
        return SplitName(kind, held, "held-out tail of the log")
    raise AuvidError(
        f"{path}: test_split {kind!r} is none of independent, second_log, tail; "
        "run prepare again (dvc repro prepare)"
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


def accuracy_sections(details: dict, multistep: pd.DataFrame, split: str) -> list[str]:
    """The per-group and multi-step sections on the test split, named `split`, against the
    recorded states and, for a simulated log, against the truth."""
    truth = "test_truth_mse" in details["dr"]
    lines = [f"## One-step MSE per state group ({split})", "", GROUPS_NOTE, ""]
    lines += ["Against the recorded states:", "", group_table(details, "test"), ""]
    if truth:
        lines += ["Against the truth:", "", group_table(details, "test", "_truth"), ""]
    lines += [f"## Multi-step error ({split})", "", "Against the recorded states:", ""]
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


def settings(params, baseline: dict, search: dict, hybrid: dict, details: dict, split: str) -> str:
    train = params.train
    items = [
        f"seed {params.seed}; data: `{params.prepare.source}`, dt {params.prepare.dt} s",
        f"windows: {params.window.n_train} train, the rest of the identification log validate; "
        f"longest time step {params.window.length}",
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
        f"{params.common.ridge_alpha:g}",
        f"multi-step horizons {params.common.horizons}; figures show "
        f"{params.report.stretch_s[0]:g}-{params.report.stretch_s[1]:g} s of the {split}",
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


def monitor_section(cfg, metrics: dict) -> list[str]:
    """The report's Monitoring section: what was checked and its figures, or why nothing was."""
    lines = ["## Monitoring: online accuracy check and re-identification", ""]
    if "nothing_checked" in metrics:
        return [*lines, f"The monitor checked nothing: {metrics['nothing_checked']}.", ""]
    lines += [monitor_intro(cfg), "", monitor_table(metrics), ""]
    return [*lines, "![monitor](figures/monitor.png)", ""]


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
HPO_FILES = ("spread.csv", "summary.csv", "repeats.csv")  # what replay.py writes and this reads
AGENT = "Q-learning, improved (default)"
RIVALS = {"random search": "random search", "TPE": "TPE (Optuna)"}  # shown name: replay's name


@dataclass(frozen=True)
class SearchRun:
    """This run's side of "Is the search worth it?"."""

    winner: tuple[int, ...]
    baseline: tuple[int, ...]
    baseline_mse: float
    search_mse: float
    field: bool  # its data is not the simulated AUV's, on which the table was built

    @property
    def gain(self) -> float:
        return 1 - self.search_mse / self.baseline_mse


def load_hpo(folder: str | Path) -> dict[str, pd.DataFrame] | None:
    """The replay's spread, summary and repeats (benchmarks/hpo/), or None without one of them."""
    paths = {name.removesuffix(".csv"): Path(folder) / name for name in HPO_FILES}
    if not all(path.exists() for path in paths.values()):
        return None
    return {name: pd.read_csv(path) for name, path in paths.items()}


def change(gain: float) -> str:
    """A relative change of an MSE as words: `gain` 0.11 is "11.0 % lower"."""
    return f"{gain:.1%} lower" if gain > 0 else f"{-gain:.1%} higher" if gain < 0 else "unchanged"


def search_worth_section(hpo: dict[str, pd.DataFrame] | None, run: SearchRun) -> list[str]:
    """ "Is the search worth it?": this run's gain over the baseline, then the replay of the
    optimizers on the exhaustive table (benchmarks/hpo/), its seed spread, the ranks of this
    run's winner and baseline there (only where the run's data is the table's) and the
    bootstrapped differences. Without the replay's files, how to make them."""
    data = "the field log" if run.field else "the simulated AUV"
    lines = ["## Is the search worth it?", ""]
    lines += [
        f"In this run ({data}) the search's winner {run.winner} has "
        f"{f'a val MSE {change(run.gain)} than' if run.gain else 'the same val MSE as'} the "
        f"unoptimised baseline {run.baseline}'s "
        f"({fmt(run.baseline_mse)} to {fmt(run.search_mse)}).",
        "",
    ]
    if hpo is None:
        return lines + [
            f"The exhaustive table's replay is not there ({', '.join(HPO_FILES)} in "
            "benchmarks/hpo/): `dvc repro benchmarks/hpo/dvc.yaml`, then `python "
            'benchmarks/hpo/replay.py` (README, "Is the search worth it?").',
            "",
        ]
    spread = hpo["spread"].set_index(HPO_KEYS)
    where = "the simulated AUV's exhaustive table" if run.field else "the exhaustive table"
    lines += [f"### Optimizers replayed on {where}", ""]
    if run.field:
        lines += [
            "This part rests on other data than this run's: the table was built on the "
            "simulated AUV (`prepare.source: simulated`), so it compares the optimizers on that "
            "landscape, and this run's winner and baseline are not looked up in it.",
            "",
        ]
    lines += [
        f"The exhaustive table `benchmarks/hpo/table.csv`: {len(spread)} configurations x "
        f"{int(spread['count'].max())} seeds at the `train` settings "
        "(`dvc repro benchmarks/hpo/dvc.yaml`), and its replay (`python "
        "benchmarks/hpo/replay.py`): each optimizer sees one seed's val MSE per configuration, "
        "regret is on the seed mean, 0 for the best configuration and 1 for the grid's median.",
        "",
        markdown(hpo["summary"].round(3)),
        "",
        "![regret curves](../benchmarks/hpo/regret.png)",
        "",
        f"- Seed-to-seed spread of the val MSE (std / mean), median over configurations: "
        f"{(spread['std'] / spread['mean']).median():.1%}.",
    ]
    if not run.field:
        lines += rank_lines(spread, run)
    differences = hpo_differences(hpo["repeats"], spread, run)
    lines += ["", differences_note(hpo["repeats"]), "", differences_table(differences), ""]
    return lines + [search_reading(spread, differences, run), ""]


def rank_lines(spread: pd.DataFrame, run: SearchRun) -> list[str]:
    """Where this run's winner and baseline stand in the table (spread.csv, indexed by config)."""
    regret = pd.Series(regrets(spread["mean"].to_numpy()), index=spread.index)
    lines = []
    for name, config in [("search's winner", run.winner), ("baseline", run.baseline)]:
        if config in spread.index:
            row = spread.loc[config]
            lines.append(
                f"- The {name} {config}: rank {int(row['rank'])} of {len(spread)} by "
                f"seed mean, regret {regret[config]:.3f}, val MSE {fmt(row['mean'])} +- "
                f"{fmt(row['std'])} (seeds: {fmt(row['min'])} to {fmt(row['max'])})."
            )
        else:
            lines.append(f"- The {name} {config} is not in the table's grid.")
    return lines


def hpo_differences(repeats: pd.DataFrame, spread: pd.DataFrame, run: SearchRun) -> pd.DataFrame:
    """The improved agent's median regret minus random search's, TPE's and (where the run's
    data is the table's) the baseline configuration's regret, with bootstrap intervals."""
    missing = sorted({AGENT, *RIVALS.values()} - set(repeats["optimizer"]))
    if missing:
        raise AuvidError(
            f"benchmarks/hpo/repeats.csv: no rows of the optimizer {', '.join(missing)}; "
            "rerun `python benchmarks/hpo/replay.py`"
        )
    others: dict[str, str | float] = dict(RIVALS)
    if not run.field and run.baseline in spread.index:
        regret = regrets(spread["mean"].to_numpy())[spread.index.get_loc(run.baseline)]
        others[f"the baseline {run.baseline}"] = float(regret)
    return median_differences(repeats, AGENT, others)


def differences_note(repeats: pd.DataFrame) -> str:
    return (
        "The improved Q-learning agent's median regret minus the other's, at the budgets of the "
        "table above, with 95 % bootstrap intervals over the "
        f"{repeats['repeat'].nunique()} repeats, resampled in pairs (in a repeat every optimizer "
        'sees the same seed draws); "within the noise" where the interval covers zero. The '
        "baseline's regret is that of its configuration, which needs no search."
    )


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


def join(words: list[str]) -> str:
    return " and ".join([", ".join(words[:-1]), words[-1]] if len(words) > 2 else words)


def at_budgets(budgets: list[str], every: int) -> str:
    return "at every budget shown" if len(budgets) == every else f"at {join(budgets)} trainings"


def against(rows: pd.DataFrame) -> str:
    """The agent's median regret against one other's over the budgets, as words: where it is
    within the noise, lower or higher, and by how much (the intervals are in the table)."""
    side, budgets = sides(rows), rows["trainings"].astype(str).to_numpy()
    parts = []
    for s, word in [(0, "within the noise"), (-1, "lower"), (1, "higher")]:
        if (side == s).any():
            parts.append(f"{word} {at_budgets(list(budgets[side == s]), len(rows))}")
            size = rows["difference"].abs()[side == s]
            if s and len(size) > 1:
                parts[-1] += f", by {size.min():.3f} to {size.max():.3f}"
            elif s:
                parts[-1] += f", by {size.max():.3f}"
    return "; ".join(parts)


def baseline_claim(spread: pd.DataFrame, run: SearchRun) -> str:
    """Whether the search beat the unoptimised baseline: in this run and, where the run's data
    is the table's, on the seed means of the two configurations."""
    holds, words = run.gain > 0, f"val MSE {change(run.gain)} in this run"
    both = not run.field and run.winner in spread.index and run.baseline in spread.index
    if not both:
        return f"{'holds' if holds else 'does not hold'} against the unoptimised baseline ({words})"
    seed_gain = 1 - spread.loc[run.winner, "mean"] / spread.loc[run.baseline, "mean"]
    words += f", {change(seed_gain)} on the table's seed means"
    verdict = {
        (True, True): "holds",
        (False, False): "does not hold",
        (True, False): "holds in this run but not on the table's seed means",
        (False, True): "does not hold in this run, though it does on the table's seed means",
    }[holds, bool(seed_gain > 0)]
    return f"{verdict} against the unoptimised baseline ({words})"


def rivals_claim(differences: pd.DataFrame) -> str:
    """Whether the agent beat random search and TPE on the table: lower median regret at some
    budget shown and higher at none."""
    held, failed = [], {}  # failed: the reason -> the rivals it is the reason for
    for versus in RIVALS:
        rows = differences[differences["versus"] == versus]
        side, budgets = sides(rows), rows["trainings"].astype(str).to_numpy()
        if (side < 0).any() and not (side > 0).any():
            held.append(versus)
            continue
        reason = "within the noise at every budget shown"
        if (side > 0).any():
            reason = f"lower median regret {at_budgets(list(budgets[side > 0]), len(rows))}"
        if (side < 0).any():
            reason += f", Q-learning's lower {at_budgets(list(budgets[side < 0]), len(rows))}"
        failed.setdefault(reason, []).append(versus)
    lost = join([f"{' or '.join(names)} ({reason})" for reason, names in failed.items()])
    if held and failed:
        return f"holds against {join(held)} but not against {lost}"
    return f"holds against {join(held)}" if held else f"does not hold against {lost}"


def search_reading(spread: pd.DataFrame, differences: pd.DataFrame, run: SearchRun) -> str:
    """The plain sentences on what the replay says about the paper's claim, every comparison
    computed from the numbers it quotes."""
    means = spread["mean"]
    relative = float((spread["std"] / means).median())
    close = int((means <= means.min() * (1 + relative)).sum()) - 1  # the best itself is not
    top = 1 - means.min() / means.median()
    noise = (
        f"one seed-to-seed std ({relative:.1%} of the MSE, the median over configurations) of "
        f"the best's, which is {top:.1%} below the grid's median"
    )
    if close:
        first = (
            f"{close} other configurations of the {len(spread)} have a seed mean within {noise}: "
            "one seed's MSE cannot tell them from the best."
        )
    else:
        first = f"No other configuration has a seed mean within {noise}."
    phrases: dict[str, list[str]] = {}  # the same words for several others: one sentence
    for versus, rows in differences.groupby("versus", sort=False):
        phrases.setdefault(against(rows), []).append(versus)
    compared = [
        f"Against {join(names)}, the improved Q-learning agent's median regret is {phrase}."
        for phrase, names in phrases.items()
    ]
    table = "the simulated AUV's table" if run.field else "the table"
    return (
        f"Reading: {first} {' '.join(compared)} So the paper's claim that its Q-learning finds "
        f"better hyperparameters {baseline_claim(spread, run)}; on {table} it "
        f"{rivals_claim(differences)}."
    )
