"""The building blocks of the params models (params.py): the strict section
every model derives from, the constrained types its keys take, the checks they share, the
sub-sections (a run, a method, the simulator's excitation, noise and faults, ...), and the
reader that validates a file against one."""

from pathlib import Path
from typing import Annotated, Literal

import yaml
from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from auvid.errors import AuvidError

TRACKED_LOGS = (("data", "external"), ("data", "raw"))  # where dvc.yaml tracks a field log
Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]
Rate = Annotated[float, Field(ge=0, lt=0.2)]
Range = Annotated[list[float], Field(min_length=2, max_length=2)]


def distinct(value: list) -> list:
    if len(set(value)) != len(value):
        raise ValueError(f"lists a value twice; give each candidate once: {sorted(set(value))}")
    return value


def increasing(value: list[int]) -> list[int]:
    if any(a >= b for a, b in zip(value, value[1:], strict=False)):
        raise ValueError(f"must be distinct and increasing, e.g. {sorted(set(value))}")
    return value


Increasing = Annotated[
    list[Annotated[int, Field(ge=1)]], Field(min_length=1), AfterValidator(increasing)
]
Grid = Annotated[list[Annotated[int, Field(gt=0)]], Field(min_length=1), AfterValidator(distinct)]
Candidates = Annotated[list[NonNegative], Field(min_length=1), AfterValidator(distinct)]
Gains = Annotated[
    list[Annotated[float, Field(gt=0, le=1)]], Field(min_length=1), AfterValidator(distinct)
]
# the term groups of each gray-box library (models/fossen.py, models/mmg.py GROUPS)
LIBRARY_GROUPS = {
    "fossen": ("linear", "coriolis", "quadratic", "crossflow", "restoring", "thrust", "fins"),
    "mmg": ("linear", "second", "cubic", "rudder", "asymmetric"),
}
LIBRARY_DOFS = {"fossen": ("u", "v", "w", "p", "q", "r"), "mmg": ("u", "v", "r")}
TermGroup = Literal[
    "linear", "coriolis", "quadratic", "crossflow", "restoring", "thrust", "fins",  # fossen's
    "second", "cubic", "rudder", "asymmetric",  # and mmg's
]  # fmt: skip
Hyperparameters = Annotated[list[Annotated[int, Field(gt=0)]], Field(min_length=4, max_length=4)]


class Section(BaseModel):
    """Every key is required (params.yaml is the one place defaults live); unknown keys fail."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


def read_yaml(path: Path) -> dict:
    try:
        return yaml.safe_load(path.read_text()) or {}
    except FileNotFoundError:
        raise AuvidError(f"{path}: not found; run from the project root") from None
    except yaml.YAMLError as exc:
        raise AuvidError(f"{path}: not valid YAML: {exc}") from None


def extended(path: Path) -> dict:
    """A params file's values. One with `extends: BASE` (a path relative to it) gives what
    differs from BASE's: each key of a section it names replaces BASE's value whole, the other
    keys and sections are BASE's."""
    raw = read_yaml(path)
    if "extends" not in raw:
        return raw
    merged = extended(path.parent / raw.pop("extends"))
    for key, value in raw.items():
        both = isinstance(value, dict) and isinstance(merged.get(key), dict)
        merged[key] = merged[key] | value if both else value
    return merged


def read_params(path: Path, model: type[BaseModel]) -> BaseModel:
    """A params file (`extended`) validated against `model`; AuvidError names the file, the key
    and the fix."""
    raw = extended(path)
    try:
        return model.model_validate(raw)
    except ValidationError as exc:
        raise AuvidError(f"{path}: " + "; ".join(_describe(e) for e in exc.errors())) from None


def _describe(error: dict) -> str:
    key = ".".join(str(part) for part in error["loc"]) or "(top level)"
    if error["type"] == "extra_forbidden":
        return f"{key}: unknown key; remove it or check its spelling against the README"
    return f"{key}: {error['msg'].removeprefix('Value error, ')} (got {error.get('input')!r})"


def ascending(value: list[float]) -> list[float]:
    if value[0] > value[1]:
        raise ValueError(f"must be [low, high] with low <= high, got {value}")
    return value


def lengthwise(value: list[float]) -> list[float]:
    if value[0] >= value[1]:
        raise ValueError(f"must be [aft, fore], m along the body x axis, aft < fore; got {value}")
    return value


Ascending = Annotated[Range, AfterValidator(ascending)]
Hull = Annotated[Range, AfterValidator(lengthwise)]  # the hull's extent, aft and fore


def tracked(value: str | None) -> str | None:
    """A log DVC tracks: under data/external/ (or the simulator's data/raw/)."""
    if value in (None, "simulated", "runs") or Path(value).parts[:2] in TRACKED_LOGS:
        return value
    raise ValueError(
        f"{value} is outside data/external/, which dvc.yaml tracks, so editing it later "
        "would not re-run the pipeline; move the log under data/external/ and name it "
        "relative to the project, e.g. data/external/trial.csv"
    )


class Run(Section):  # one recorded run of a vehicle, and what it is for
    path: str  # under data/external/, which dvc.yaml tracks
    role: Literal["ident", "val", "test"]
    check_deg: Positive | None = None  # a zigzag's nominal check angle; an HSVA trial's header
    # gives it (Z20/5: 5)
    scale: Positive = 1.0  # its craft's size over the model's (a full-scale trial of a tank
    # model's ship: lambda); read at the model's scale by Froude's law (physics/froude.py)

    _check = field_validator("path")(tracked)


def check_runs(runs: list[Run], roles: tuple[str, ...], key: str) -> None:
    """Every role of `roles` given to a run, and no run listed twice; ValueError says which."""
    missing = sorted(set(roles) - {run.role for run in runs})
    if missing:
        raise ValueError(
            f"{key}: no run has the role {', '.join(missing)}; give {', '.join(roles)} a run "
            "each: ident runs are identified on, val runs choose the settings, test runs are "
            "reported"
        )
    paths = [run.path for run in runs]
    if len(set(paths)) < len(paths):
        raise ValueError(f"{key}: a run is listed twice; give each one role")


class Observer(Section):  # the gray-box's start-state observer (models.observer)
    rows: Annotated[int, Field(ge=1)]  # the window's last rows it runs over
    attitude: Gains  # candidate gains of roll and pitch
    velocity: Gains  # and of u..r; 1: the reading itself


class Shown(Section):  # how the report shows a method
    title: str  # its row in the report's tables, its label in the figures
    style: Annotated[list[str], Field(min_length=2, max_length=2)]  # matplotlib colour, line


class Method(Shown):  # one method the evaluate stage scores and the report shows
    family: str | None  # a registered family (models.families); None: the checkpoint's
    checkpoint: str | None  # its train stage's model; None: the family fitted by evaluate

    @model_validator(mode="after")
    def _source(self) -> "Method":
        if self.family is None and self.checkpoint is None:
            raise ValueError("give its checkpoint, or the family that evaluate fits")
        return self


class Epsilon(Section):  # the search's exploration rate
    start: Annotated[float, Field(ge=0, le=1)]
    end: Annotated[float, Field(ge=0, le=1)]
    decay: Annotated[float, Field(gt=0, le=1)]  # share of the training budget


def check_library(library: str, **values: list[str]) -> None:
    """Raise ValueError naming the graybox key whose values are not the `library`'s: `terms`
    (its term groups) or `refine_dofs` (its degrees of freedom)."""
    known = {"terms": LIBRARY_GROUPS[library], "refine_dofs": LIBRARY_DOFS[library]}
    for key, given in values.items():
        allowed = known[key.split(".")[-1]]  # selection.terms: terms
        if unknown := [v for v in given if v not in allowed]:
            raise ValueError(
                f"graybox.{key}: {unknown[0]} is not one of the {library} library's "
                f"({', '.join(allowed)}); drop it or change graybox.library"
            )


class Table(Section):  # the exhaustive table of the search's grid (benchmarks/hpo)
    seeds: Annotated[list[Annotated[int, Field(ge=0)]], Field(min_length=1)]
    workers: Annotated[int, Field(ge=0)]  # local Ray workers; 0: one per core
    address: str | None  # an existing Ray cluster; RAY_ADDRESS overrides


def some(item: type) -> type:
    """A list of at least one `item`."""
    return Annotated[list[item], Field(min_length=1)]


class WholeRuns(Section):  # a gray-box chosen on whole held-out runs (evaluation/trialfolds.py)
    terms: some(some(TermGroup))  # candidate term libraries
    ridge_alpha: some(Annotated[float, Field(ge=0)])  # penalty per sample, standardised terms
    run_offsets: some(bool)  # true: an intercept per run (a held-out run gets their mean)
    sum_steps: some(Annotated[int, Field(ge=1)])  # K: each change fitted over K rows
    folds: Literal["val", "leave_one_out"]  # fitted on ident, scored on val | each ident and
    # val run left out in turn (the chosen one then fitted on them all)
    balance: Literal["fitted", "approach"]  # the yaw balance a prediction is made with: the
    # fitted runs' | shifted to fit the run's approach (evaluation/yawbalance.py)


class Manoeuvres(Section):  # the standard manoeuvres from each model (evaluation/manoeuvres.py)
    length_m: Positive  # the model's length between perpendiculars
    scale: Annotated[float, Field(ge=1)]  # lambda: the ship is this many times the model
    turns_deg: some(float)  # turning circles: the rudder angle (+: its positive side)
    zigzags_deg: some(Annotated[list[Positive], Field(min_length=2, max_length=2)])  # zigzags:
    # [the rudder angle, the check angle]
    seconds: Positive  # each manoeuvre's length at the model's scale


class Excitation(Section):
    rpm: Ascending
    rudder_deg: Ascending
    stern_deg: Ascending
    hold_s: Ascending


class Initial(Section):
    z: Positive
    u: NonNegative
    n: NonNegative


class DepthHold(Section):
    z_ref: Positive
    depth_gain: NonNegative  # rad of stern plane per m of depth error
    pitch_gain: NonNegative  # rad of stern plane per rad of pitch


class Envelope(Section):
    max_pitch_deg: Annotated[float, Field(gt=0, lt=90)]
    min_depth_m: NonNegative


class Noise(Section):
    position: NonNegative
    attitude: NonNegative
    linear_velocity: NonNegative
    angular_velocity: NonNegative


class Faults(Section):
    dropout_rate: Rate
    spike_rate: Rate
    spike_size: Positive
    frozen_runs: Annotated[int, Field(ge=0)]
    frozen_length: Annotated[int, Field(ge=2)]
    duplicate_rate: Rate
    out_of_order_rate: Rate
    time_jitter_s: NonNegative


class Change(Section):
    samples: Annotated[int, Field(ge=50)]
    at_s: Positive
    thrust: Positive  # multipliers of the coefficients; 1: unchanged
    rudder: Positive
    mass: Positive
