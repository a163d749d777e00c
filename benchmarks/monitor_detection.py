"""The monitor's alarm rules at a target false-alarm rate: false alarms per hour of unchanged
missions, and the detection delay against the size of a change (the operating characteristic).

    python benchmarks/monitor_detection.py [--rate 0.05] [--references 1.5 2 3]
        [--from-scores] [--set model=graybox] [--out benchmarks/monitor_detection]

Until its first alarm the monitor scores the model as identified, so each log is scored once
(`monitor.scoring.unretrained_scores`) and every rule and level is applied to the same scores:
- validation: unchanged missions of seeds 31-34 and changed logs of seeds 1-3;
- test: unchanged missions of seeds 11-14 and changed logs of seeds 2022 (the pipeline's), 4-6.
Each rule's level is the lowest at which it alarms at most RATE per hour on the validation
missions (`detection.level_for_rate`, rounded up to 0.01: params.yaml's monitor.sigma, or
monitor.cusum_threshold); the rule (threshold, or cusum at each reference) with the
shortest mean delay over the validation changes is the choice; the test logs are only measured.
Writes OUT/scores.csv.gz (every check's score; --from-scores reads it instead of simulating),
OUT/false_alarms.csv, OUT/operating.csv (the delay per rule, change and seed) and
OUT/choice.json. The models are the pipeline's (run `dvc repro train_hybrid` first).
"""

import argparse
import json
from pathlib import Path

import numpy as np
import pandas as pd
from monitor_changes import changed_log, pipeline_model, with_overrides
from monitor_mission import mission_log

from auvid.monitor.detection import alarm_count, first_alarm_after, level_for_rate, statistic
from auvid.monitor.scoring import unretrained_scores
from auvid.params import Monitor, Params, load_params

SEEDS = {"validation": ([31, 32, 33, 34], [1, 2, 3]), "test": ([11, 12, 13, 14], [2022, 4, 5, 6])}
CHANGES = ["thrust=0.9", "thrust=0.8", "thrust=0.7", "thrust=0.5", "rudder=0.7", "rudder=0.5"]
CHANGES += ["rudder=0.3", "mass=1.1", "mass=1.2", "mass=1.5"]


def all_scores(params: Params, cfg: Monitor, hours: float) -> pd.DataFrame:
    """Every check's score on every log (split, seed, change: `none` for a mission)."""
    model, _ = pipeline_model(params, cfg)
    parts = []
    for split, (missions, changed) in SEEDS.items():
        logs = [("none", s, lambda s=s: mission_log(params, hours, s)) for s in missions]
        logs += [
            (c, s, lambda c=c, s=s: changed_log(params, c, s)) for c in CHANGES for s in changed
        ]
        for change, seed, make in logs:
            scores = unretrained_scores(model, make(), cfg, params.prepare)
            parts.append(scores[["t", "score"]].assign(split=split, seed=seed, change=change))
            print(f"{split} {change} seed {seed}: {len(scores)} checks", flush=True)
    return pd.concat(parts, ignore_index=True)


def rules(cfg: Monitor, references: list[float]) -> list[Monitor]:
    """The threshold rule, and the CUSUM at each reference."""
    cusums = [cfg.model_copy(update={"test": "cusum", "cusum_reference": r}) for r in references]
    return [cfg.model_copy(update={"test": "threshold"}), *cusums]


def measure(scores: pd.DataFrame, rule: Monitor, rate: float, at: float) -> tuple[list, list]:
    """The rule's level on the validation missions, and at it the alarms of every mission and
    the delay on every changed log."""
    logs = {key: g for key, g in scores.groupby(["split", "change", "seed"], sort=False)}
    stats = {key: statistic(g["score"].to_numpy(), rule) for key, g in logs.items()}
    missions = {k: s for k, s in stats.items() if k[1] == "none"}
    hours = {k: (logs[k]["t"].max() - logs[k]["t"].min()) / 3600 for k in missions}
    valid = [k for k in missions if k[0] == "validation"]
    level = level_for_rate([missions[k] for k in valid], sum(hours[k] for k in valid), rate)
    level = np.ceil(level * 100) / 100  # up to what params.yaml holds: no more alarms
    cusum = rule.test == "cusum"
    name = {"rule": f"cusum {rule.cusum_reference:g}" if cusum else "threshold", "test": rule.test}
    name |= {"reference": rule.cusum_reference if cusum else None, "level": level}
    alarms = [
        name
        | {"split": k[0], "seed": k[2], "hours": hours[k]}
        | {"false_alarms": alarm_count(s, level)}
        for k, s in missions.items()
    ]
    delays = []
    for k, s in stats.items():
        if k[1] != "none":
            t = logs[k]["t"].to_numpy()
            before = s[t <= at]
            delay = first_alarm_after(t, s, level, at)
            row = {"split": k[0], "change": k[1], "seed": k[2], "delay_s": delay}
            delays.append(name | row | {"false_alarms": alarm_count(before, level)})
    return alarms, delays


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rate", type=float, default=0.05, help="false alarms per hour")
    parser.add_argument("--references", type=float, nargs="+", default=[1.5, 2.0, 3.0])
    parser.add_argument("--hours", type=float, default=2.5, help="of each unchanged mission")
    parser.add_argument("--from-scores", action="store_true")
    parser.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE")
    parser.add_argument("--out", default="benchmarks/monitor_detection")
    args = parser.parse_args()
    params, out = load_params(), Path(args.out)
    cfg, at = with_overrides(params.monitor, args.set), params.simulate.change.at_s
    out.mkdir(parents=True, exist_ok=True)
    if args.from_scores:
        scores = pd.read_csv(out / "scores.csv.gz")
    else:
        scores = all_scores(params, cfg, args.hours)
        scores.to_csv(out / "scores.csv.gz", index=False)
    remaining = scores.loc[scores["change"] != "none", "t"].max() - at
    alarms, delays = [], []
    for rule in rules(cfg, args.references):
        a, d = measure(scores, rule, args.rate, at)
        alarms, delays = alarms + a, delays + d
    alarms, delays = pd.DataFrame(alarms), pd.DataFrame(delays)
    alarms.to_csv(out / "false_alarms.csv", index=False)
    delays.to_csv(out / "operating.csv", index=False)
    choice = choose(delays, remaining) | {"model": cfg.model, "rate_per_hour": args.rate}
    choice["levels"] = delays.groupby("rule", sort=False)["level"].first().to_dict()
    choice["hours"] = alarms.groupby("split")["hours"].sum().div(alarms["rule"].nunique()).to_dict()
    choice["change_at_s"] = at
    choice["seeds"] = {k: {"missions": m, "changed": c} for k, (m, c) in SEEDS.items()}
    (out / "choice.json").write_text(json.dumps(choice, indent=2) + "\n")
    table = summary(delays, alarms)
    table.to_csv(out / "summary.csv")
    print(table.round(2).to_string())
    print(json.dumps(choice, indent=2), f"-> {out}")


def choose(delays: pd.DataFrame, remaining: float) -> dict:
    """The rule with the shortest mean over the changes of its median delay over the validation
    seeds (a change never seen: `remaining`, the seconds the log runs on after the change)."""
    valid = delays[delays["split"] == "validation"].fillna({"delay_s": remaining})
    medians = valid.groupby(["rule", "change"], sort=False)["delay_s"].median()
    mean_delay = medians.groupby("rule", sort=False).mean().sort_values(kind="stable")
    chosen = delays[delays["rule"] == mean_delay.index[0]].iloc[0]
    reference = None if pd.isna(chosen["reference"]) else float(chosen["reference"])
    out = {"test": chosen["test"], "cusum_reference": reference, "level": float(chosen["level"])}
    return out | {"validation_mean_delay_s": mean_delay.to_dict(), "undetected_s": remaining}


def summary(delays: pd.DataFrame, alarms: pd.DataFrame) -> pd.DataFrame:
    """Per rule: the median delay over the test seeds per change (inf: not seen on most), then
    the false alarms per hour of the validation and the test missions."""
    test = delays[delays["split"] == "test"].fillna({"delay_s": np.inf})
    table = test.pivot_table("delay_s", "change", "rule", "median", sort=False)
    counts = alarms.groupby(["split", "rule"], sort=False)[["false_alarms", "hours"]].sum()
    for split in ("validation", "test"):
        rate = counts.loc[split, "false_alarms"] / counts.loc[split, "hours"]
        table.loc[f"false alarms per hour ({split})"] = rate
    return table.rename_axis("change")


if __name__ == "__main__":
    main()
