"""The report's computed sentences and prose: the notes under the tables, the improvement
sentence computed from a table's printed values, the run's settings, the monitor's description
and the reading of "Is the search worth it?"."""

from dataclasses import dataclass

import pandas as pd

from auvid.hpo.hpobench import regrets
from auvid.params import Monitor, Params
from auvid.report.tables import METRICS, fmt, sides

RESIDUALS = {  # hybrid.residual: what the report says the network corrects
    "ridge": "residual on the structured ridge",
    "graybox": "residual on the gray-box model",
    "none": "no base model",
}

GROUPS_NOTE = (
    "The paper's tables score the recorded (noisy) state changes, on which a one-step model "
    "gains by predicting the noise of the current reading. Where the log is simulated (or a field "
    "log's reference is given, prepare.test_truth), the same predictions are also scored "
    "against the truth: the measure of a model of the dynamics. The ridge references use the "
    "hybrid's time step."
)

# The search's hyperparameters in the replay's column order; the improved agent's name there
# and its rivals' (shown name: replay's name).
HPO_KEYS = ["n_n1", "n_n2", "batch_size", "time_step"]
AGENT = "Q-learning, improved (default)"
RIVALS = {"random search": "random search", "TPE": "TPE (Optuna)"}


def table4_note(search: dict, best: dict) -> str:
    objective = best.get("objective", "mse")
    by = "" if objective == "mse" else f" by `search.objective: {objective}` (its errors beside)"
    return (
        f"Episodes are this run's ({search['episodes']} in all, {search['configurations']} "
        f"configurations of {search['grid_size']}, {search['steps']} agent steps); each row is "
        f"the best configuration{by} found by the end of that episode. The paper ran 100 "
        "episodes."
    )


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


def windows_split(params: Params) -> str:
    if any(run.role == "val" for run in params.prepare.runs):
        return "every window of the identification runs trains, the val runs validate"
    return f"{params.window.n_train} train, the rest of the identification log validate"


def settings(
    params: Params, baseline: dict, search: dict, hybrid: dict, details: dict, split: str
) -> str:
    train = params.train
    items = [
        f"seed {params.seed}; data: `{params.prepare.source}`, dt {params.prepare.dt} s",
        f"windows: {windows_split(params)}; longest time step {params.window.length}",
        f"training: {train.epochs} epochs, Adam lr {train.learning_rate}, "
        f"patience {train.patience}",
        f"unoptimised network {details['unoptimized']['configuration']}: "
        f"{baseline['train_seconds']:.0f} s of training",
        f"search: actions `{params.search.actions}`, start `{params.search.start}`, "
        f"{params.search.steps_per_episode} steps per episode, budget "
        f"{params.search.max_trainings} trainings; {search['trained']} trained, "
        f"{search['cached']} from the trial cache, {search.get('restored', 0)} from its "
        f"committed records, {search['revisits']} revisits; "
        f"{search['search_seconds']:.0f} s",
        f"optimised network {details['optimized']['configuration']}",
        f"hybrid {details['hybrid']['configuration']}: {params.hybrid.epochs} epochs at most "
        f"(patience {params.hybrid.patience}, best epoch {hybrid['best_epoch']}), "
        f"{params.hybrid.rollout_steps}-step training loss, "
        f"{RESIDUALS[params.hybrid.residual]}; "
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


def monitor_intro(cfg: Monitor) -> str:
    simulated = "the simulated log of a vehicle that changes part-way"
    source = simulated if cfg.source == "simulated" else cfg.source
    rule = f"Above sigma = {cfg.sigma:g}"
    if cfg.test == "cusum":
        rule = (
            f"When the CUSUM of ln(score / {cfg.cusum_reference:g}) over the checks exceeds "
            f"{cfg.cusum_threshold:g} (`monitor.test: cusum`; it restarts at a swap)"
        )
    start = "change point in the window that saw it, where the one-step error rose"
    if cfg.change_start == "window":
        start = "start of the window that saw it"
    return (
        f"The {cfg.model} model is checked every {cfg.check_every_s:g} s on the last "
        f"{cfg.window_s:g} s of {source}, received as a vehicle receives it. Its score is in "
        "units of its own validation error: the larger of the worst channel's one-step MSE "
        f"ratio and the ratio of the position error of {cfg.drift_s:g} s open-loop rollouts. "
        f"{rule} a change opens: the model in use then is re-identified on the data since the "
        f"{start} (at least {cfg.min_data_s:g} s, at most the newest "
        f"{cfg.max_data_s:g} s), and swapped in only if it scores better on the newest "
        f"{cfg.holdout_s:g} s, which it did not train on."
    )


@dataclass(frozen=True)
class SearchRun:
    """This run's side of "Is the search worth it?"."""

    winner: tuple[int, ...]
    baseline: tuple[int, ...]
    baseline_mse: float
    search_mse: float
    field: bool  # its data is not the simulated AUV's, on which the table was built
    family: str = "lstm"  # search.family: the table is the LSTM's
    objective: str = "mse"
    score: float = float("nan")  # the winner's value of the objective

    @property
    def gain(self) -> float:
        return 1 - self.search_mse / self.baseline_mse

    @property
    def in_table(self) -> bool:
        """Whether this run's winner and baseline can be looked up in the LSTM's table."""
        return not self.field and self.family == "lstm"


def search_run(details: dict, best: dict, baseline: dict, search: dict, field: bool) -> SearchRun:
    """This run's SearchRun from the evaluated details, search/best.json, train_baseline's
    details and search/summary.json."""
    label = details["unoptimized"]["configuration"]  # "(50, 50, 8, 10)"
    base = tuple(int(v) for v in label.strip("()").split(","))
    family, config = best.get("family", "lstm"), best["configuration"]
    winner = tuple(config[k] for k in HPO_KEYS) if family == "lstm" else tuple(config.values())
    scored = (family, best.get("objective", "mse"), best.get("score", best["val_mse"]))
    return SearchRun(winner, base, baseline["val_mse"], search["best_val_mse"], field, *scored)


def change(gain: float) -> str:
    """A relative change of an MSE as words: `gain` 0.11 is "11.0 % lower"."""
    return f"{gain:.1%} lower" if gain > 0 else f"{-gain:.1%} higher" if gain < 0 else "unchanged"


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


def differences_note(repeats: pd.DataFrame) -> str:
    return (
        "The improved Q-learning agent's median regret minus the other's, at the budgets of the "
        "table above, with 95 % bootstrap intervals over the "
        f"{repeats['repeat'].nunique()} repeats, resampled in pairs (in a repeat every optimizer "
        'sees the same seed draws); "within the noise" where the interval covers zero. The '
        "baseline's regret is that of its configuration, which needs no search."
    )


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
    both = run.in_table and run.winner in spread.index and run.baseline in spread.index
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
    reading = f"Reading: {first} {' '.join(compared)} So the paper's claim that its Q-learning"
    claim = f"finds better hyperparameters {baseline_claim(spread, run)}; on {table} it"
    if run.family != "lstm":  # this run searched another family: only the table speaks
        claim = f"finds better hyperparameters, on {table},"
    return f"{reading} {claim} {rivals_claim(differences)}."
