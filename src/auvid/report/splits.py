"""How the report names its data: the introduction's, the test split's (as prepare made it) and
a field log's."""

from dataclasses import dataclass
from pathlib import Path

from auvid.data.profiles import declared
from auvid.errors import AuvidError
from auvid.params import Params, Prepare
from auvid.physics.vehicle import STATE_NAMES


def runs_of(cfg: Prepare, role: str) -> str:
    return ", ".join(Path(run.path).stem for run in cfg.runs if run.role == role)


def data_name(cfg: Prepare) -> str:
    if cfg.source == "runs":
        roles = ("ident", "val", "test")
        counts = {role: sum(run.role == role for run in cfg.runs) for role in roles}
        return "the runs of prepare.runs ({} identification, {} validation, {} test)".format(
            *counts.values()
        )
    return f"the field log `{cfg.source}`"


def intro(params: Params, field: bool) -> str:
    simulated = "the simulated Sailfish-210 (6-DOF model, sensor noise)"
    data = data_name(params.prepare) if field else simulated
    states = [s for s in declared(params.prepare.profile) if s in STATE_NAMES]
    scored = "all 12 state changes"
    if len(states) < len(STATE_NAMES):
        scored = f"the {len(states)} state changes the log records ({', '.join(states)}; "
        scored += "prepare.profile: the others are taken as 0 and not scored)"
    return (
        f"Reproduction of Tables 4-6 and Figures 7-13 of the paper on {data}. Errors are in the "
        f"normalised units of Eq. 23-24 (the paper's scale), over {scored}. The "
        "paper's numbers come from its own vehicle data and noise, so their size is not "
        "comparable one to one; the trends and ratios are."
    )


@dataclass(frozen=True)
class SplitName:
    """How the report names the test split: `title` in Table 5's heading, `short` elsewhere."""

    kind: str  # independent | runs | second_log | tail, as prepare writes it
    title: str
    short: str


def split_name(params: Params, prepare_metrics: dict, path: str) -> SplitName:
    """The test split's names, from prepare's `test_split` key (or, in metrics written before
    prepare wrote it, from params)."""
    cfg = params.prepare
    kind = prepare_metrics.get("test_split")
    if kind is None:
        simulated, second = cfg.source == "simulated", cfg.test_source is not None
        kind = "independent" if simulated else "second_log" if second else "tail"
    if kind == "independent":
        return SplitName(kind, "independent test trajectory", "test trajectory")
    if kind == "runs":
        return SplitName(kind, f"test runs {runs_of(cfg, 'test')}", "test runs")
    if kind == "second_log":
        return SplitName(kind, f"second log `{cfg.test_source}` (test)", "test log")
    if kind == "tail":
        held = f"last {cfg.test_fraction:.0%} of the identification log, held out"
        return SplitName(kind, held, "held-out tail of the log")
    raise AuvidError(
        f"{path}: test_split {kind!r} is none of independent, runs, second_log, tail; "
        "run prepare again (dvc repro prepare)"
    )


def field_label(cfg: Prepare) -> str:
    source = cfg.source
    if source == "runs":
        return f"Data: {data_name(cfg)}; validation on {runs_of(cfg, 'val') or 'the ident runs'}."
    if Path(source).parts[:2] == ("data", "raw"):
        return (
            f"Data: `{source}`, the simulator's faulty field-like log (dropouts, spikes, frozen "
            "readings, duplicated and out-of-order rows). It is synthetic, not a sea trial."
        )
    return f"Data: {data_name(cfg)}."
