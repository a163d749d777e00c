"""The params file of a vessel's trials (e.g. vessels/kvlcc2/params.yaml), validated when read as
params.yaml is: every key required, unknown keys refused, messages that name the key."""

from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, model_validator

from auvid.params import LstmSpace, Train, load_params
from auvid.schema import Run, Section, Shown, check_runs

Channel = Literal["t", "x", "y", "psi", "u", "v", "x_dot", "y_dot", "r", "phi", "delta_r", "n"]
Unit = Literal["s", "ms", "m", "m/s", "kn", "rad", "deg", "rad/s", "deg/s", "rps", "rpm"]
Group = Literal["linear", "second", "cubic", "rudder", "asymmetric"]  # models/mmg.py GROUPS
Library = Annotated[list[Group], Field(min_length=1)]
Identified = Literal["graybox", "linear", "hybrid", "lstm", "dead_reckoning"]  # identify's models


class Read(Section):
    format: Literal["hsva", "csv"]
    columns: dict[str, Channel]  # csv: the log's column -> channel
    units: dict[Channel, Unit]  # csv: a channel's unit where it is not SI (rad, rev/s)


class GrayboxCandidates(Section):
    terms: Annotated[list[Library], Field(min_length=1)]  # candidate libraries
    ridge_alpha: Annotated[list[Annotated[float, Field(ge=0)]], Field(min_length=1)]
    trial_offsets: Annotated[list[bool], Field(min_length=1)]  # an intercept per ident trial
    sum_steps: Annotated[list[Annotated[int, Field(ge=1)]], Field(min_length=1)]  # K rows
    selection: Literal["val", "leave_one_out"]  # on the val trials, or on every ident and val
    # trial left out in turn (the model then fitted on them all)
    balance: Literal["reversals", "own", "fitted"]  # the yaw balance a measured-rudder replay is
    # scored with: the scored trial's, from its rudder's reversals or its heading
    # (evaluation/yawbalance.py), or the fitted trials' (their mean)


class LstmSearch(Section):
    space: LstmSpace  # the grid the search moves through, as params.yaml's
    max_trainings: Annotated[int, Field(ge=1)]  # configurations the search trains


class VesselEvaluate(Section):
    # the families evaluate simulates, in the report's order, and how it shows them
    methods: Annotated[dict[Identified, Shown], Field(min_length=1)]


class VesselParams(Section):
    seed: int
    runs: Annotated[list[Run], Field(min_length=3)]
    read: Read
    graybox: GrayboxCandidates
    lstm: LstmSearch
    train: Train  # every network's training, as params.yaml's
    evaluate: VesselEvaluate

    @model_validator(mode="after")
    def _every_role(self) -> "VesselParams":
        check_runs(self.runs, ("ident", "val", "test"), "runs")
        return self


def load_vessel_params(path: str | Path) -> VesselParams:
    """Read and validate a vessel's params; raises AuvidError naming the file, the key and the
    fix."""
    return load_params(path, VesselParams)
