"""The methods the evaluate stage scores (params.yaml `evaluate.methods`), each as a rollout
predictor, the rows of a window it reads and the label of its configuration.

A method is a family's checkpoint (written by its train stage), or a family fitted here on the
train windows: one with a network as its ridge reference (a ridge model in the network's place,
what the family's formulation alone buys), at the longest time step of the networks evaluated;
one without a network (closed form, or nothing to fit) as itself. A new family is scored by
naming it in `evaluate.methods`: nothing here knows any family by name.
"""

from typing import NamedTuple

import numpy as np

from auvid.data.scaling import MinMaxScaler
from auvid.errors import AuvidError
from auvid.models.checkpoint import load_checkpoint
from auvid.models.families import family_class
from auvid.models.ridge import ridge_predictor
from auvid.models.rollout import Predictor
from auvid.models.training import predictor, rows_read
from auvid.schema import Method

SOURCES = ("checkpoint", "ridge", "fitted")  # where a method's model comes from


class Scored(NamedTuple):
    predict: Predictor
    time_step: int  # the rows of a window it reads
    label: str  # its configuration
    source: str  # one of SOURCES


def scored_methods(
    methods: dict[str, Method],
    train: dict[str, np.ndarray],
    scaler: MinMaxScaler,
    dt: float,
    alpha: float,
    params,
) -> dict[str, Scored]:
    """Every method, in order; `alpha` is the ridge references' penalty, `params` gives a
    fitted family its options (`Family.options`)."""
    length = train["inputs"].shape[1]
    loaded = {
        n: load_checkpoint(m.checkpoint, m.family) for n, m in methods.items() if m.checkpoint
    }
    networks = [model.config.time_step for model, _ in loaded.values() if model is not None]
    ridge_step = max(networks, default=length)
    scored = {}
    for name, method in methods.items():
        if name in loaded:
            model, family = loaded[name]
            label = family.label if model is None else model.config.label
            scored[name] = Scored(
                predictor(model, family), rows_read(model, family, length), label, "checkpoint"
            )
            continue
        try:
            cls = family_class(method.family)
        except AuvidError as exc:
            raise AuvidError(f"params.yaml: evaluate.methods.{name}: {exc}") from None
        if cls.n_features:  # a network's family: ridge in the network's place
            family = cls.fit(train, scaler, dt, ridge_step)
            predict = ridge_predictor(family, train, ridge_step, alpha)
            label = f"ridge, time step {ridge_step}"
            scored[name] = Scored(predict, ridge_step, label, "ridge")
        else:
            family = cls.fit(train, scaler, dt, length, **cls.options(params))
            steps = rows_read(None, family, length)
            label = getattr(family, "label", family.name)  # what was fitted, if it says
            scored[name] = Scored(predictor(None, family), steps, label, "fitted")
    return scored
