"""params.yaml, validated when read: a wrong type, an out-of-range value or an unknown key stops
the stage with a message that names the key. One model per params section, in pipeline order
(their shared parts, and the simulator's sub-sections, in schema.py)."""

from pathlib import Path
from typing import Annotated, Literal

from pydantic import BaseModel, Field, field_validator, model_validator

from auvid.schema import (
    Ascending,
    Candidates,
    Change,
    DepthHold,
    Envelope,
    Epsilon,
    Excitation,
    Faults,
    Grid,
    Hull,
    Hyperparameters,
    Increasing,
    Initial,
    Manoeuvres,
    Method,
    Noise,
    NonNegative,
    Observer,
    Positive,
    Run,
    Section,
    Table,
    TermGroup,
    WholeRuns,
    check_library,
    check_runs,
    read_params,
    tracked,
)


class Simulate(Section):
    dt: Positive
    substeps: Annotated[int, Field(ge=2)]
    ident_samples: Annotated[int, Field(ge=50)]
    test_samples: Annotated[int, Field(ge=50)]
    initial: Initial
    excitation: Excitation
    depth_hold: DepthHold
    envelope: Envelope
    noise: Noise
    faults: Faults
    change: Change

    @model_validator(mode="after")
    def _change_inside(self) -> "Simulate":
        if not 0 < self.change.at_s < self.change.samples * self.dt:
            raise ValueError(
                f"change.at_s = {self.change.at_s} s is not inside the changed log "
                f"({self.change.samples} samples of {self.dt} s); put it between 0 and "
                f"{self.change.samples * self.dt:g} s"
            )
        return self


class Prepare(Section):
    source: str  # simulated | runs (the `runs` below) | a field log
    runs: list[Run]  # source runs: the logs, each with its role; ident, test and any val runs
    format: Literal["csv", "hsva"]  # how a field log or run is read: CSV | the HSVA .dat format
    profile: str | list[str]  # auv6 | surface | a list of channels (data/profiles.py checks)
    dt: Positive
    time_unit: Literal["s", "ms"]
    test_source: str | None
    test_truth: str | None  # the test log's reference states (noise-free, or a better navigation)
    test_fraction: Annotated[float, Field(gt=0, lt=1)]
    columns: dict[str, str]
    angle_unit: Literal["rad", "deg"]
    propeller_unit: Literal["rpm", "rps"]
    speed_unit: Literal["m/s", "kn"]  # of u v w (or the earth-fixed x_dot y_dot) in the log
    min_rows: Annotated[int, Field(ge=2)]
    max_gap_s: Positive
    spike_threshold: Positive
    spike_window: Annotated[int, Field(ge=3)]
    spike_floor: Noise  # the same four sensor groups, SI units: m, rad, m/s, rad/s
    frozen_samples: Annotated[int, Field(ge=0)]

    _check = field_validator("source", "test_source", "test_truth")(tracked)

    @model_validator(mode="after")
    def _runs(self) -> "Prepare":
        if self.source == "runs":
            check_runs(self.runs, ("ident", "test"), "prepare.runs")
        elif self.runs:
            raise ValueError("prepare.runs is read with prepare.source: runs only; set it")
        return self


class Common(Section):
    ridge_alpha: NonNegative  # every ridge model: the linear references, the hybrid's base
    horizons: Increasing


class Window(Section):
    length: Annotated[int, Field(ge=1)]  # steps a window holds: the longest time step a model reads
    history: Annotated[int, Field(ge=0)]  # rows before them, for the gray-box's actuator lags
    n_train: int | float | str  # a count, a share, or `paper` (windowing.train_count)

    @field_validator("n_train")
    @classmethod
    def _count_or_share(cls, value: int | float | str) -> int | float | str:
        count = isinstance(value, int) and value >= 1
        if not (count or value == "paper" or (isinstance(value, float) and 0 < value < 1)):
            share = "a share in (0, 1), e.g. 0.8, or `paper` (the paper's, 4000 of 4990)"
            raise ValueError(f"must be a number of windows (at least 1), {share}")
        return value


class Train(Section):
    epochs: Annotated[int, Field(ge=1)]
    learning_rate: Positive
    patience: Annotated[int, Field(ge=1)] | None
    device: Literal["auto", "cpu", "cuda"]


class TrainBaseline(Section):
    config: Hyperparameters


class Hybrid(Section):
    config: Literal["search"] | Hyperparameters
    epochs: Annotated[int, Field(ge=1)]
    patience: Annotated[int, Field(ge=1)] | None
    rollout_steps: Annotated[int, Field(ge=1)]
    residual: Literal["ridge", "graybox", "none"]  # the base the network corrects


class Graybox(Section):
    library: Literal["fossen", "mmg"]  # a 6-DOF AUV's terms, or a ship's (docs/vessels.md)
    terms: Annotated[list[TermGroup], Field(min_length=1)]  # docs/graybox.md
    integration: Literal["euler", "trapezoidal"]  # the form of the step (docs/graybox.md)
    instruments: Annotated[int, Field(ge=0)]  # lag of the instrumental variables; 0: least squares
    hull_m: Hull  # the cross-flow integral's stations (docs/graybox.md)
    refine_dofs: list[Literal["u", "v", "w", "p", "q", "r"]]  # refined on rollouts; []: none
    refine_steps: Annotated[int, Field(ge=2)]  # K of the rollouts the refinement's loss runs
    refine_epochs: Annotated[int, Field(ge=1)]  # at most: stopped on the val loss
    observer: Observer  # of the rollouts' start state (models.observer)
    selection: WholeRuns | None  # chosen on whole held-out runs; None: on search.space.graybox

    @model_validator(mode="after")
    def _of_the_library(self) -> "Graybox":
        check_library(self.library, terms=self.terms, refine_dofs=self.refine_dofs)
        for groups in self.selection.terms if self.selection else []:
            check_library(self.library, **{"selection.terms": groups})
        return self


class LstmSpace(Section):
    n_n1: Grid
    n_n2: Grid
    batch_size: Grid
    time_step: Grid


class GrayboxSpace(Section):
    propeller_lag_s: Candidates
    fin_lag_s: Candidates
    sum_steps: Grid


class Space(Section):  # a grid per family
    lstm: LstmSpace
    graybox: GrayboxSpace


class Search(Section):
    family: Literal["lstm", "graybox"]
    objective: Literal["mse", "position"]
    space: Space
    actions: Literal["neighbour", "any"]
    start: Literal["best", "random"]
    max_trainings: Annotated[int, Field(ge=2)]
    max_episodes: Annotated[int, Field(ge=1)]
    steps_per_episode: Annotated[int, Field(ge=1)]
    alpha: Annotated[float, Field(gt=0, le=1)]
    gamma: Annotated[float, Field(ge=0, lt=1)]
    epsilon: Epsilon
    replay: Annotated[int, Field(ge=0)]


class Evaluate(Section):
    methods: Annotated[dict[str, Method], Field(min_length=1)]  # by name, in the tables' order
    zigzag: bool  # every test run also simulated whole as a zigzag (evaluation/zigzag.py)
    manoeuvres: Manoeuvres | None  # the standard manoeuvres from every model (a vessel's runs)


class Monitor(Section):
    source: str
    model: str  # a method of evaluate.methods with a checkpoint
    check_every_s: Positive
    window_s: Positive
    drift_s: Positive
    test: Literal["threshold", "cusum"]  # the alarm rule (monitor.detection)
    sigma: Annotated[float, Field(gt=1)]  # in units of the model's own validation error
    cusum_reference: Annotated[float, Field(gt=1)]  # a score above it adds evidence
    cusum_threshold: Positive  # an alarm above this much evidence (a sum of log scores)
    change_start: Literal["window", "change_point"]  # where a change's data begins
    min_data_s: Positive
    holdout_s: Positive
    follow_s: NonNegative  # after a swap, re-identify as the data since the change doubles
    max_data_s: Positive  # a re-identification trains on at most the newest this many seconds
    ridge_alpha: Positive | None
    epochs: Annotated[int, Field(ge=0)]
    learning_rate: Positive
    original_share: NonNegative

    _check = field_validator("source")(tracked)

    @model_validator(mode="after")
    def _spans(self) -> "Monitor":
        for short, long in [("drift_s", "window_s"), ("drift_s", "holdout_s")]:
            if getattr(self, short) >= getattr(self, long):
                raise ValueError(
                    f"{short} = {getattr(self, short)} must be shorter than {long} = "
                    f"{getattr(self, long)}: its rollouts start and end inside that span"
                )
        if self.model == "optimized" and self.epochs == 0:
            raise ValueError("epochs = 0 leaves the paper's LSTM unchanged; set epochs, e.g. 10")
        if self.model == "graybox" and self.ridge_alpha is None:
            raise ValueError("model = graybox is re-identified by its refit; set ridge_alpha")
        if (first := self.min_data_s - self.holdout_s) > self.max_data_s:
            raise ValueError(
                f"max_data_s = {self.max_data_s} must be at least min_data_s - "
                f"holdout_s = {first}, the data of the first re-identification"
            )
        if self.holdout_s >= self.min_data_s:
            raise ValueError(
                f"holdout_s = {self.holdout_s} must be shorter than min_data_s = "
                f"{self.min_data_s}, so that a re-identification has data left to train on"
            )
        return self


class Report(Section):
    stretch_s: Ascending  # [start, end] of the test trajectory shown in Figures 10-13


class Params(Section):
    seed: Annotated[int, Field(ge=0)]
    common: Common
    simulate: Simulate
    prepare: Prepare
    window: Window
    train: Train
    train_baseline: TrainBaseline
    search: Search
    hybrid: Hybrid
    graybox: Graybox
    evaluate: Evaluate
    monitor: Monitor
    report: Report
    table: Table

    @model_validator(mode="after")
    def _windows_fit(self) -> "Params":
        longest, time_step = self.window.length, max(self.search.space.lstm.time_step)
        if time_step > longest:
            raise ValueError(
                f"search.space.lstm.time_step reaches {time_step}, longer than the windows "
                f"(window.length = {longest}); raise window.length or drop the value"
            )
        for key, value, fix in [
            ("hybrid.config", self.hybrid.config, "give it as [N_n1, N_n2, N_b, N_ts]"),
            ("monitor.model", self.monitor.model, "set it to hybrid"),
        ]:
            if self.search.family != "lstm" and value in ("search", "optimized"):
                raise ValueError(
                    f"{key} = {value} takes the search's LSTM, but search.family = "
                    f"{self.search.family}; {fix}, or search the lstm"
                )
        if self.prepare.source == "simulated" and self.simulate.test_samples < longest + 1:
            raise ValueError(
                f"simulate.test_samples = {self.simulate.test_samples} leaves no test window at "
                f"time step {longest}; raise it to at least {longest + 1}"
            )
        if getattr(self.evaluate.methods.get(self.monitor.model), "checkpoint", None) is None:
            named = ", ".join(n for n, m in self.evaluate.methods.items() if m.checkpoint)
            raise ValueError(
                f"monitor.model = {self.monitor.model}: name a trained method: {named}"
            )
        steps = self.monitor.check_every_s / self.prepare.dt
        if abs(steps - round(steps)) > 1e-6:
            raise ValueError(
                f"monitor.check_every_s = {self.monitor.check_every_s} is not a multiple of "
                f"prepare.dt = {self.prepare.dt}; checks fall on whole samples, e.g. "
                f"{max(1, round(steps)) * self.prepare.dt:g}"
            )
        configs = {"train_baseline": self.train_baseline.config, "hybrid": self.hybrid.config}
        for key, config in configs.items():
            if isinstance(config, list) and config[3] > longest:
                raise ValueError(
                    f"{key}.config has time step {config[3]}, longer than the windows "
                    f"(window.length = {longest}); shorten it or raise window.length"
                )
        return self


def load_params(path: str | Path = "params.yaml", model: type[BaseModel] = Params) -> Params:
    """Read and validate a params file against `model`; AuvidError names the file, key and fix."""
    return read_params(Path(path), model)
