"""The search stage on tiny windows: outputs, MLflow runs, the trial cache, resume, edited grids."""

import json
import shutil

import pandas as pd
import pytest
import torch
from helpers import snapshot, write_params
from mlflow import MlflowClient
from stage_scripts import search

import auvid.hpo.trialcache
import auvid.hpo.trials
import auvid.models.training
from auvid.errors import run_stage
from auvid.models.checkpoint import load_checkpoint
from auvid.tracking import EXPERIMENT

ARGS = (
    "data/windows",
    "data/windows/scaler.json",
    "data/prepared",
    "models/best.pt",
    "reports/search",
)


def runs(uri: str) -> list:
    client = MlflowClient(uri)
    return client.search_runs([client.get_experiment_by_name(EXPERIMENT).experiment_id])


def trials(folder) -> pd.DataFrame:
    return pd.read_csv(folder / "reports/search/trials.csv")


def test_search_writes_every_output_and_a_run_per_training(built, mlflow_store):
    assert run_stage(search.main, *ARGS) == 0
    table = trials(built)
    headline = json.loads((built / "reports/search/metrics.json").read_text())
    metrics = json.loads((built / "reports/search/summary.json").read_text())
    best = json.loads((built / "reports/search/best.json").read_text())
    assert metrics["configurations"] == 5 and metrics["trained"] == 5 and metrics["cached"] == 0
    assert headline["best_val_mse_x1e6"] == pytest.approx(1e6 * metrics["best_val_mse"])
    assert set(headline) == {"best_val_mse_x1e6", "configurations", "trained", "cached"} | {
        "search_seconds"
    }
    assert table["configuration"].nunique() == 5 and len(table) == metrics["steps"] + 1
    assert table["best_score"].is_monotonic_decreasing
    assert best["val_mse"] == table["val_mse"].min() == metrics["best_val_mse"]
    model, _ = load_checkpoint(built / "models/best.pt")
    assert model.config.as_dict() == best["configuration"]

    episodes = pd.read_csv(built / "reports/search/episodes.csv")
    assert list(episodes["episode"]) == sorted(table["episode"].unique())
    assert episodes["val_mse"].is_monotonic_decreasing
    assert episodes["val_mse"].iloc[-1] == best["val_mse"]
    losses = pd.read_csv(built / "reports/search/losses.csv")
    assert len(losses) == 5 * 2 and set(losses["configuration"]) == set(table["configuration"])
    assert not pd.read_csv(built / "reports/search/q_table.csv").empty

    all_runs = runs(mlflow_store)
    (parent,) = [r for r in all_runs if r.info.run_name == "search"]
    children = [r for r in all_runs if r.data.tags.get("mlflow.parentRunId") == parent.info.run_id]
    assert len(children) == len(all_runs) - 1 == 5
    assert set(table["run_id"]) == {c.info.run_id for c in children}
    child = children[0]
    assert {"episode", "step"} <= set(child.data.tags) and child.data.params["epochs"] == "2"
    assert len(MlflowClient(mlflow_store).get_metric_history(child.info.run_id, "val_loss")) == 2
    assert parent.info.status == "FINISHED"
    history = MlflowClient(mlflow_store).get_metric_history(parent.info.run_id, "best_score")
    assert [m.step for m in history] == list(range(len(table)))
    artifacts = {a.path for a in MlflowClient(mlflow_store).list_artifacts(parent.info.run_id)}
    assert {"trials.csv", "q_table.csv", "best.pt"} <= artifacts


def test_every_training_run_lasts_its_training_and_holds_its_scores(built, mlflow_store):
    assert run_stage(search.main, *ARGS) == 0
    client = MlflowClient(mlflow_store)
    experiment = client.get_experiment_by_name(EXPERIMENT)
    assert experiment.tags["mlflow.experimentKind"] == "custom_model_development"
    best = json.loads((built / "reports/search/best.json").read_text())
    children = [r for r in runs(mlflow_store) if r.info.run_name != "search"]
    for child in children:
        metrics = child.data.metrics
        assert {"test_mse", "val_mse_attitude", "test_mse_angular_velocity", "best_epoch"} <= set(
            metrics
        )
        duration = (child.info.end_time - child.info.start_time) / 1000
        assert abs(duration - metrics["train_seconds"]) < 1.0, child.info.run_name
    (trained_best,) = [c for c in children if c.info.run_id == best["run_id"]]
    assert [a.path for a in client.list_artifacts(trained_best.info.run_id)] == ["best.pt"]


def test_a_rerun_trains_nothing(built, mlflow_store):
    assert run_stage(search.main, *ARGS) == 0
    first = trials(built)
    assert run_stage(search.main, *ARGS) == 0
    again = trials(built)
    assert set(again["source"]) <= {"cached", "revisit"}
    assert again.drop(columns="source").equals(first.drop(columns="source"))
    assert len(runs(mlflow_store)) == 2 + 5  # two parents, the children of the first only


def test_an_interrupted_search_resumes_to_the_uninterrupted_result(
    built, mlflow_store, mlflow_template, monkeypatch, tmp_path
):
    # The reference: an uninterrupted run with its own cache and store.
    reference_store = tmp_path / "reference.db"
    shutil.copy(mlflow_template, reference_store)
    monkeypatch.setenv("MLFLOW_TRACKING_URI", f"sqlite:///{reference_store}")
    monkeypatch.setenv("AUVID_STATE", str(tmp_path / "reference_state"))
    assert run_stage(search.main, *ARGS) == 0
    reference = trials(built).drop(columns="run_id")
    shutil.rmtree(built / "reports/search")
    (built / "models/best.pt").unlink()

    monkeypatch.setenv("MLFLOW_TRACKING_URI", mlflow_store)
    monkeypatch.setenv("AUVID_STATE", str(tmp_path / "state"))
    train_model, calls = auvid.hpo.trials.train_model, []

    def interrupted_on_the_third(*args, **kwargs):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt  # as Ctrl-C in the middle of a training
        return train_model(*args, **kwargs)

    monkeypatch.setattr(auvid.hpo.trials, "train_model", interrupted_on_the_third)
    assert run_stage(search.main, *ARGS) == 130
    assert not (built / "reports/search").exists()
    assert len(list((tmp_path / "state/searches").glob("*.json"))) == 1
    assert run_stage(search.main, *ARGS) == 0
    assert len(calls) == 3 + 3  # two trained before the stop, three after it: none twice
    assert trials(built).drop(columns="run_id").equals(reference)
    parents = [r for r in runs(mlflow_store) if r.info.run_name == "search"]
    assert len(parents) == 1 and parents[0].info.status == "FINISHED"
    assert len(runs(mlflow_store)) == 1 + 5
    assert not list((tmp_path / "state/searches").glob("*.json"))  # done: checkpoint dropped


def test_an_edited_grid_trains_only_new_configurations(built, mlflow_store):
    assert run_stage(search.main, *ARGS) == 0
    before = set(trials(built)["configuration"])
    write_params(
        built / "params.yaml", **{"search.space.lstm.n_n1": [8, 16, 24], "search.max_trainings": 9}
    )
    assert run_stage(search.main, *ARGS) == 0
    after = trials(built)
    new = after[after["source"] != "revisit"]
    assert set(new.loc[new["source"] == "trained", "configuration"]).isdisjoint(before)
    assert set(new.loc[new["source"] == "cached", "configuration"]) <= before
    assert len(runs(mlflow_store)) == 2 + 5 + (new["source"] == "trained").sum()


def test_invalid_grid_fails_cleanly_and_keeps_outputs(built, mlflow_store, capsys):
    assert run_stage(search.main, *ARGS) == 0
    before = snapshot(built / "models", built / "reports/search")
    write_params(built / "params.yaml", **{"search.space.lstm.batch_size": [32, 32]})
    assert run_stage(search.main, *ARGS) == 1
    err = capsys.readouterr().err
    assert "search.space.lstm.batch_size" in err and "twice" in err
    assert snapshot(built / "models", built / "reports/search") == before


def test_the_search_fits_the_graybox_grid_on_its_position_objective(built, mlflow_store):
    changes = {"search.family": "graybox", "search.objective": "position"}
    write_params(built / "params.yaml", **changes, **{"hybrid.config": [16, 16, 32, 10]})
    assert run_stage(search.main, *ARGS) == 0
    table, best = trials(built), json.loads((built / "reports/search/best.json").read_text())
    assert best["family"] == "graybox" and set(best["configuration"]) == {
        "propeller_lag_s",
        "fin_lag_s",
        "sum_steps",
    }
    assert table["configuration"].nunique() == 4  # the tiny grid: 2 x 1 x 2
    assert best["score"] == table["score"].min() and table["best_score"].is_monotonic_decreasing
    assert (table["score"] != table["val_mse"]).all()  # position in m, not the one-step MSE
    model, family = load_checkpoint(built / "models/best.pt", "graybox")
    assert model is None and family.lags_s[:2] == [
        best["configuration"]["propeller_lag_s"],
        best["configuration"]["fin_lag_s"],
    ]
    assert pd.read_csv(built / "reports/search/losses.csv").empty  # fitted, not trained
    assert len([r for r in runs(mlflow_store) if r.info.run_name != "search"]) == 4
    assert run_stage(search.main, *ARGS) == 0  # again: every fit from the cache
    assert set(trials(built)["source"]) <= {"cached", "revisit"}


@pytest.mark.parametrize("bad", [{"search.actions": "jump"}, {"search.epsilon": {"start": 1}}])
def test_bad_search_params_name_the_key(built, bad, capsys):
    write_params(built / "params.yaml", **bad)
    assert run_stage(search.main, *ARGS) == 1
    assert "error: params.yaml: search." in capsys.readouterr().err


def test_changed_network_code_makes_the_cache_stale(built, mlflow_store, monkeypatch):
    assert run_stage(search.main, *ARGS) == 0
    monkeypatch.setattr(auvid.hpo.trialcache, "code_fingerprint", lambda family: "edited model.py")
    assert run_stage(search.main, *ARGS) == 0
    assert set(trials(built)["source"]) == {"trained", "revisit"}


def test_a_failing_training_marks_the_parent_run_failed(built, mlflow_store, monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError("out of memory")

    monkeypatch.setattr(auvid.hpo.trials, "train_model", broken)
    with pytest.raises(RuntimeError):
        run_stage(search.main, *ARGS)
    (parent,) = runs(mlflow_store)
    assert parent.info.run_name == "search" and parent.info.status == "FAILED"


def test_the_trial_key_covers_test_split_threads_and_family(built, monkeypatch):
    from auvid.data.scaling import MinMaxScaler
    from auvid.data.windowing import load_windows
    from auvid.models.hybrid import HybridFamily
    from auvid.models.lstm import LSTMFamily
    from auvid.models.network import LSTMConfig
    from auvid.params import load_params

    params = load_params("params.yaml")
    splits = {s: load_windows(built / f"data/windows/{s}.npz") for s in ("train", "val", "test")}
    scaler = MinMaxScaler.load(built / "data/windows/scaler.json")
    config, family = LSTMConfig(8, 8, 64, 5), LSTMFamily.fit(splits["train"], scaler, 0.1, 5)

    def key(family=family, splits=splits, **kwargs) -> str:
        cache = auvid.hpo.trialcache.trial_cache(params.train, 1, family, splits, built, **kwargs)
        return cache.entry(config).name

    other_test = splits | {"test": splits["test"] | {"targets": splits["test"]["targets"] + 1}}
    assert key() != key(splits=other_test)  # the cache stores test scores
    assert key(threads=1) != key(threads=2)
    penalties = [
        HybridFamily.fit(splits["train"], scaler, 0.1, 5, base_alpha=a) for a in (1e-6, 1.0)
    ]
    assert key(family=penalties[0]) != key(family=penalties[1])
    monkeypatch.setenv("OMP_NUM_THREADS", "3")
    assert key() == key(threads=3) and torch.get_num_threads() != 3  # no side effect


def test_committed_records_stand_in_for_the_trainings_of_a_fresh_clone(
    built, mlflow_store, monkeypatch, tmp_path, capsys
):
    assert run_stage(search.main, *ARGS) == 0
    first, weights = trials(built), torch.load(built / "models/best.pt")["state_dict"]
    records = json.loads((built / "reports/search/records.json").read_text())
    assert len(records) == 5 and all(len(r["key"]) == 20 for r in records)
    # A fresh clone: the committed reports (records.json among them), no cache, no model.
    monkeypatch.setenv("AUVID_STATE", str(tmp_path / "fresh_state"))
    (built / "models/best.pt").unlink()
    train_model, calls = auvid.hpo.trials.train_model, []
    monkeypatch.setattr(
        auvid.hpo.trials, "train_model", lambda *a, **k: calls.append(1) or train_model(*a, **k)
    )
    assert run_stage(search.main, *ARGS) == 0
    again = trials(built)
    assert len(calls) == 1  # only the best configuration, for its model
    assert set(again["source"]) == {"restored", "revisit"}
    assert again.drop(columns=["source", "run_id"]).equals(first.drop(columns=["source", "run_id"]))
    rebuilt = torch.load(built / "models/best.pt")["state_dict"]
    assert all(torch.equal(rebuilt[k], weights[k]) for k in weights)
    restored = [r for r in runs(mlflow_store) if r.data.tags.get("source") == "restored"]
    assert len(restored) == 5 and all("val_mse" in r.data.metrics for r in restored)

    # Records of another machine's arithmetic: the best trained again here says so.
    for record in records:
        record["metrics"]["val_mse"] *= 1.001
    (built / "reports/search/records.json").write_text(json.dumps(records))
    monkeypatch.setenv("AUVID_STATE", str(tmp_path / "another_state"))
    capsys.readouterr()
    assert run_stage(search.main, *ARGS) == 0
    assert "committed record has val MSE" in capsys.readouterr().err

    (built / "reports/search/records.json").write_text('[{"config": 1}]')
    assert run_stage(search.main, *ARGS) == 1  # a broken file is named, with the fix
    assert "records.json: not a list of trial records" in capsys.readouterr().err


def test_records_of_other_settings_are_not_used(built, mlflow_store, monkeypatch, tmp_path):
    assert run_stage(search.main, *ARGS) == 0
    monkeypatch.setenv("AUVID_STATE", str(tmp_path / "fresh_state"))
    write_params(built / "params.yaml", **{"seed": 7})
    assert run_stage(search.main, *ARGS) == 0
    assert set(trials(built)["source"]) == {"trained", "revisit"}
