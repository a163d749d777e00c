"""The monitor's first tuning: `sigma`, `ridge_alpha` and `epochs` for the hybrid on the structured
ridge, on changed logs of other seeds than the pipeline's. Of its choices only the hybrid's
`epochs: 0` is still in use: today's `sigma` and CUSUM level come from monitor_detection.py, the
gray-box's `ridge_alpha`, `follow_s` and `max_data_s` from monitor_changes.py on seeds 1-3
(monitor_graybox_choice.csv). Kept to reproduce benchmarks/monitor_tuning.*.

    python benchmarks/monitor_tuning.py [--seeds 1 2 3] [--change thrust=0.7]
        [--sigmas 2 2.5 3 4 5] [--alphas 0.01 0.1 1 10] [--epochs 0 5]
        [--out benchmarks/monitor_tuning]

The logs are simulated as `benchmarks/monitor_changes.py` does (its `changed_log`), the model is
the pipeline's (`monitor.model`; run `dvc repro train_hybrid` first). The rules, fixed before
the runs, in this order:
  - `sigma`: one replay per log with alarms off gives the model's score at every check, which
    no sigma changes before the first re-identification; each candidate's false alarms (checks
    before the change above it) and detection delay (first check after the change above it)
    follow from it. Among the candidates with no false alarm and no missed change on any
    selection log, the one with the shortest mean detection delay; a tie goes to the larger
    sigma, which leaves more margin on a new log.
  - then `ridge_alpha` and `epochs` at that sigma (coordinate-wise, to keep the replays few):
    each `--alphas` value with epochs 0, then each `--epochs` value at the best alpha; best is
    the lowest mean score over the windows wholly after the change (`after_change_score`, with
    re-identification), averaged over the selection logs; the other `monitor` params as in
    params.yaml.
Writes OUT.csv (one row per replay), OUT_sigma.csv (per sigma and log: false alarms, delay) and
OUT.json (the rules, the mean figures per candidate, the choices and the params when run).
"""

import argparse
import json
import time
from pathlib import Path

import numpy as np
import pandas as pd
from monitor_changes import changed_log, pipeline_model, replay_row

from auvid.params import load_params


def sigma_rows(checks: pd.DataFrame, at: float, sigmas: list[float]) -> list[dict]:
    """False alarms before the change and detection delay of each sigma, from the
    never-retrained model's scores."""
    before, after = checks[checks["t"] <= at], checks[checks["t"] > at]
    rows = []
    for sigma in sigmas:
        hits = after.loc[after["score_never_retrained"] > sigma, "t"]
        rows.append(
            {
                "sigma": sigma,
                "false_alarms": int((before["score_never_retrained"] > sigma).sum()),
                "delay_s": float(hits.iloc[0] - at) if len(hits) else np.nan,
            }
        )
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--change", nargs="+", default=["thrust=0.7"])
    parser.add_argument("--sigmas", type=float, nargs="+", default=[2.0, 2.5, 3.0, 4.0, 5.0])
    parser.add_argument("--alphas", type=float, nargs="+", default=[0.01, 0.1, 1.0, 10.0])
    parser.add_argument("--epochs", type=int, nargs="+", default=[0, 5])
    parser.add_argument("--out", default="benchmarks/monitor_tuning")
    args = parser.parse_args()
    params = load_params()
    if params.seed in args.seeds:
        parser.error(f"seed {params.seed} is the pipeline's reported log: select on others")
    at, start = params.simulate.change.at_s, time.perf_counter()
    rows, done, pre_change = [], {}, []
    logs = {(c, s): changed_log(params, c, s) for c in args.change for s in args.seeds}
    model, original = pipeline_model(params, params.monitor)

    silent = params.monitor.model_copy(update={"sigma": float("inf")})  # scores, no alarms
    sigma_table = []
    for (change, seed), log in logs.items():
        _, checks = replay_row(log, model, original, silent, params)
        pre_change.append(float(checks.loc[checks["t"] <= at, "score"].max()))
        sigma_table += [
            {"change": change, "seed": seed} | row for row in sigma_rows(checks, at, args.sigmas)
        ]
        print(f"[{time.perf_counter() - start:.0f} s] scores of {change} seed {seed}", flush=True)
    sigma_table = pd.DataFrame(sigma_table)
    sigma_table.to_csv(f"{args.out}_sigma.csv", index=False)
    per_sigma = sigma_table.groupby("sigma").agg(
        false_alarms=("false_alarms", "sum"),
        mean_delay_s=("delay_s", "mean"),
        missed=("delay_s", lambda d: int(d.isna().sum())),
    )
    print(per_sigma.to_string(), flush=True)
    clean = per_sigma[(per_sigma["false_alarms"] == 0) & (per_sigma["missed"] == 0)]
    if len(clean) == 0:
        raise SystemExit(f"no sigma of {args.sigmas} is free of false alarms on these logs")
    sigma = float(clean.sort_index(ascending=False)["mean_delay_s"].idxmin())

    def run(alpha: float, epochs: int) -> float:
        """Replay every selection log with (sigma, alpha, epochs); the mean after-change score."""
        if (alpha, epochs) not in done:
            update = {"sigma": sigma, "ridge_alpha": alpha, "epochs": epochs}
            cfg = params.monitor.model_copy(update=update)
            scores = []
            for (change, seed), log in logs.items():
                row, _ = replay_row(log, model, original, cfg, params)
                rows.append(update | {"change": change, "seed": seed} | row)
                scores.append(row["after_change_score"])
                print(
                    f"[{time.perf_counter() - start:.0f} s] alpha {alpha:g} epochs {epochs} "
                    f"{change} seed {seed}: after-change score {row['after_change_score']:.3f}, "
                    f"swaps {row['swaps']}, replay {row['replay_s']:.0f} s",
                    flush=True,
                )
            done[(alpha, epochs)] = float(np.mean(scores))
            pd.DataFrame(rows).to_csv(f"{args.out}.csv", index=False)  # progress kept
        return done[(alpha, epochs)]

    alpha = min(args.alphas, key=lambda a: run(a, 0))
    epochs = min(args.epochs, key=lambda e: run(alpha, e))

    summary = {
        "selection_logs": {"seeds": args.seeds, "change": args.change},
        "rule_sigma": (
            "no false alarm and no missed change on any selection log, then the shortest mean "
            "detection delay; ties to the larger sigma"
        ),
        "sigma": per_sigma.reset_index().to_dict(orient="records"),
        "max_pre_change_score": max(pre_change),
        "rule_alpha_epochs": (
            "at the chosen sigma, lowest mean after_change_score over the selection logs: "
            "ridge_alpha with epochs 0, then epochs at that ridge_alpha"
        ),
        "mean_after_change_score": [
            {"ridge_alpha": a, "epochs": e, "score": s} for (a, e), s in done.items()
        ],
        "chosen": {"ridge_alpha": alpha, "epochs": epochs, "sigma": sigma},
        "params_yaml_when_run": params.monitor.model_dump(),
        "seconds": round(time.perf_counter() - start),
    }
    Path(f"{args.out}.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(f"chosen on seeds {args.seeds}: {summary['chosen']} -> {args.out}.csv/.json")


if __name__ == "__main__":
    main()
