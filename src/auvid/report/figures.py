"""The report's figures as PNG files (matplotlib, so that they show offline and on GitHub):
Figures 7-13 of the paper, the multi-step error against horizon, the open-loop trajectories and
the monitor's score; where each is drawn from and the Markdown that links them."""

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from auvid.errors import AuvidError
from auvid.params import Monitor
from auvid.report.operating import KINDS, delays

STATE_FIGURES = {  # figure number: (title, states, unit)
    10: ("position", ("x", "y", "z"), "m"),
    11: ("linear velocity", ("u", "v", "w"), "m/s"),
    12: ("angular velocity", ("p", "q", "r"), "rad/s"),
    13: ("attitude", ("phi", "theta", "psi"), "rad"),
}

# the references' lines; a method's comes with it (its `style` in evaluate.methods)
REFERENCE_STYLE = {
    "true": ("k", "-"),
    "truth": ("k", "-"),
    "recorded": ("k", "-"),
    "limit": ("tab:gray", ":"),
}
Styles = dict[str, tuple[str, str]]  # method -> (colour, line)


def method_styles(details: dict) -> Styles:
    """The references' styles and every evaluated method's (details.json: its `style`)."""
    return REFERENCE_STYLE | {name: tuple(d["style"]) for name, d in details.items()}


def drawn_methods(details: dict) -> list[str]:
    """The methods the state and open-loop figures draw: all but the ridge references."""
    return [name for name, d in details.items() if d["source"] != "ridge"]


def save_figure(path: Path, draw, size=(7.0, 4.0)) -> None:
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

    save_figure(path, draw)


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

    save_figure(path, draw)


def stage_error_figure(path: Path, stages: pd.DataFrame) -> None:
    def draw(fig):
        ax = fig.add_subplot()
        x = [f"proc{i}\nep. {e}" for i, e in enumerate(stages["episode"], start=1)]
        ax.plot(x, stages["val_mae"], "o-", label="MAE")
        ax.plot(x, stages["val_mse"] * 1000, "s-", label="MSE x 1000")
        ax.plot(x, stages["val_rmse"], "^-", label="RMSE")
        ax.set(ylabel="validation error (normalised)", title="Errors at the five stages (Fig. 9)")
        ax.legend()

    save_figure(path, draw)


def state_figure(
    path: Path,
    number: int,
    series: pd.DataFrame,
    methods: list[str],
    styles: Styles,
    split: str,
    recorded: Sequence[str],
) -> None:
    """Figure `number` over the test split, named `split` (SplitName.short), its states that
    the log `recorded` (prepare.profile) only."""
    title, states, unit = STATE_FIGURES[number]
    states = [s for s in states if s in recorded]

    def draw(fig):
        for j, state in enumerate(states, start=1):
            ax = fig.add_subplot(len(states), 1, j)
            for method in ["true", *methods]:
                color, style = styles[method]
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

    save_figure(path, draw, size=(8.0, 6.5))


def open_loop_figure(
    path: Path,
    paths: pd.DataFrame,
    multistep: pd.DataFrame,
    methods: list[str],
    styles: Styles,
    dt: float,
    split: str,
) -> None:
    """Open-loop trajectories on the test split `split` (north-east plane, depth) from a few
    start points of the references and `methods`, and the position error against horizon of
    every method."""
    shown = [m for m in [*REFERENCE_STYLE, *methods] if m in set(paths.method)]

    def draw(fig):
        plane, depth, error = (fig.add_subplot(1, 3, j) for j in (1, 2, 3))
        for method in shown:
            color, style = styles[method]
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
            color, style = styles[method]
            error.loglog(group["horizon"], group["position_error_m"], "o" + style, color=color)
            error.plot([], [], "o" + style, color=color, label=method)
        error.set(xlabel="horizon H (steps)", ylabel="position error at H (m)", title="error")
        plane.legend(fontsize=8)
        error.legend(fontsize=7)
        fig.suptitle(f"Open-loop rollouts on the {split}")

    save_figure(path, draw, size=(13.0, 4.5))


def multistep_figure(path: Path, multistep: pd.DataFrame, styles: Styles, split: str) -> None:
    def draw(fig):
        rows = multistep[(multistep["split"] == split) & (multistep["target"] == "recorded")]
        for j, (column, label) in enumerate(
            [("position_error_m", "position error at H (m)"), ("m_h", "M^H (Eq. 25)")], start=1
        ):
            ax = fig.add_subplot(1, 2, j)
            for method, group in rows.groupby("method", sort=False):
                color, style = styles[method]
                ax.loglog(group["horizon"], group[column], "o" + style, color=color, label=method)
            ax.set(xlabel="horizon H (steps)", ylabel=label)
        fig.axes[0].legend()
        fig.suptitle(f"Multi-step error against horizon ({split})")

    save_figure(path, draw, size=(9.0, 4.0))


def monitor_figure(
    path: Path, checks: pd.DataFrame, events: pd.DataFrame, cfg: Monitor, change_at: float | None
) -> None:
    """The monitor's score against log time, the change and each re-identification; its alarm
    rule's level (monitor.test): sigma on the score, or the CUSUM's statistic and threshold
    below it."""
    cusum = cfg.test == "cusum"

    def draw(fig):
        axes = fig.subplots(2, 1, sharex=True) if cusum else [fig.add_subplot(1, 1, 1)]
        ax = axes[0]
        ax.semilogy(
            checks["t"], checks["score_never_retrained"], color="0.6", label="never retrained"
        )
        ax.semilogy(checks["t"], checks["score"], "b-", lw=1.5, label="model in use")
        if cusum:
            axes[1].plot(checks["t"], checks["statistic"], "b-", lw=1.5)
            axes[1].axhline(cfg.cusum_threshold, color="r", ls="--")
            axes[1].set(ylabel=f"CUSUM of ln(score / {cfg.cusum_reference:g})")
        else:
            ax.axhline(cfg.sigma, color="r", ls="--", label=f"sigma = {cfg.sigma:g}")
        for a in axes:
            if change_at is not None:
                a.axvline(change_at, color="k", ls=":", lw=2, label="the vehicle changes")
            for kind, color in [("swap", "g"), ("keep", "orange")]:
                for k, t in enumerate(events.loc[events["event"] == kind, "t"]):
                    label = f"re-identified ({'swapped in' if kind == 'swap' else 'kept the old'})"
                    a.axvline(t, color=color, alpha=0.7, label=label if k == 0 else None)
        axes[-1].set(xlabel="log time (s)")
        ax.set(ylabel="score (x the model's validation error)")
        ax.set_title("Online accuracy check and re-identification")
        ax.legend(fontsize=8)

    save_figure(path, draw, size=(9.0, 6.0 if cusum else 4.0))


def operating_figure(path: Path, summary: pd.DataFrame) -> None:
    """The median test delay against the change's factor, a panel per kind, a line per rule
    (benchmarks/monitor_detection/summary.csv)."""
    medians = delays(summary)
    kind = medians.index.str.split("=").str[0]

    def draw(fig):
        for i, (name, title) in enumerate(KINDS.items()):
            ax = fig.add_subplot(1, len(KINDS), i + 1)
            rows = medians[kind == name]
            size = rows.index.str.split("=").str[1].astype(float)
            for k, rule in enumerate(rows.columns):  # markers apart: equal delays overlap
                style = {"marker": "os^v"[k % 4], "ms": 9 - 2 * (k % 4), "alpha": 0.8}
                ax.plot(size, rows[rule].replace(np.inf, np.nan), "-", label=rule, **style)
            ax.set_ylim(bottom=0)
            ax.set(xlabel=f"{title} factor", ylabel="median detection delay (s)" if i == 0 else "")
            ax.set_title(title)
        fig.axes[0].legend(fontsize=8)
        fig.suptitle("Detection delay against change size (test seeds; missing: not seen)")

    save_figure(path, draw, size=(11.0, 3.8))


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


def stretch(series: pd.DataFrame, seconds: Sequence[float], split: str) -> pd.DataFrame:
    """The part of the one-step series that Figures 10-13 show: `seconds` (report.stretch_s)
    from the start of the test split, named `split` (SplitName.short)."""
    start, end = seconds
    t0 = series["t"].iloc[0]
    shown = series[(series["t"] >= t0 + start) & (series["t"] <= t0 + end)]
    if len(shown) < 2:
        raise AuvidError(
            f"report.stretch_s: {seconds} s leaves under two samples of the "
            f"{split} ({series['t'].iloc[-1] - t0:.1f} s long); choose a part of it"
        )
    return shown


def draw_all(
    folder: Path,
    *,
    baseline_loss: pd.DataFrame,
    baseline_label: str,
    stages: pd.DataFrame,
    stage_losses: pd.DataFrame,
    stretch: pd.DataFrame,
    multistep: pd.DataFrame,
    paths: pd.DataFrame,
    details: dict,
    checks: pd.DataFrame,
    events: pd.DataFrame,
    change_at: float | None,
    dt: float,
    monitor: Monitor,
    split: str,
    recorded: Sequence[str],
    operating: pd.DataFrame | None = None,
) -> None:
    """Every figure of the report into `folder`, under the names figure_links and the
    monitor section link to; `split` names the test split (SplitName.short), `recorded` the
    channels the log has (the state figures show those), `details` the evaluated methods (their
    styles, which are drawn)."""
    styles, methods = method_styles(details), drawn_methods(details)
    title = f"Baseline {baseline_label} loss (paper Fig. 7)"
    loss_figure(folder / "fig07_baseline_loss.png", baseline_loss, title)
    stage_loss_figure(folder / "fig08_stage_losses.png", stages, stage_losses)
    stage_error_figure(folder / "fig09_stage_errors.png", stages)
    for number in STATE_FIGURES:
        path = folder / state_figure_name(number)
        state_figure(path, number, stretch, methods, styles, split, recorded)
    multistep_figure(folder / "multistep.png", multistep, styles, "test")
    open_loop_figure(folder / "open_loop.png", paths, multistep, methods, styles, dt, split)
    monitor_figure(folder / "monitor.png", checks, events, monitor, change_at)
    if operating is not None:  # benchmarks/monitor_detection/summary.csv
        operating_figure(folder / "operating.png", operating)
