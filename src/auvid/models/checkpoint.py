"""A trained model on disk: the network's weights, its configuration, the family (its kind and
what it fitted) and the scaler, read back into a model of the right family."""

from pathlib import Path

import torch

from auvid.data.scaling import MinMaxScaler
from auvid.errors import AuvidError
from auvid.models.base import Family
from auvid.models.families import family_class
from auvid.models.network import IdentificationLSTM, LSTMConfig


def save_checkpoint(path: str | Path, model: IdentificationLSTM | None, family: Family) -> None:
    """The state dict, the configuration, the family (its kind and what it fitted) and the
    scaler the model was trained against; a family identified in closed form has no network
    (None) and is all the checkpoint holds besides the scaler."""
    torch.save(
        {
            "state_dict": {}
            if model is None
            else {k: v.cpu() for k, v in model.state_dict().items()},
            "config": None if model is None else model.config.as_dict(),
            "scaler": family.scaler.to_dict(),
            "family": family.to_dict(),
        },
        path,
    )


def residual_base(residual: str, graybox_path: str | Path) -> Family | None:
    """The base of the hybrid's network under `hybrid.residual`: the gray-box model stage
    train_graybox identified (graybox), else None (the structured ridge is fitted with it)."""
    return load_checkpoint(graybox_path, "graybox")[1] if residual == "graybox" else None


def load_checkpoint(
    path: str | Path, kind: str | None = None
) -> tuple[IdentificationLSTM | None, Family]:
    """A checkpoint's model and family; with `kind`, it must be of that family. A checkpoint
    from before families is the paper's `lstm`."""
    data = torch.load(path, map_location="cpu", weights_only=True)
    spec = data.get("family", {"kind": "lstm", "dt": None})
    if kind is not None and spec["kind"] != kind:
        raise AuvidError(
            f"{path}: a {spec['kind']!r} checkpoint where a {kind!r} one is expected; "
            "point to the right model file or rebuild it (dvc repro)"
        )
    family = family_class(spec["kind"]).from_dict(spec, MinMaxScaler.from_dict(data["scaler"]))
    if data["config"] is None:
        return None, family
    model = family.build(LSTMConfig(**data["config"]))
    model.load_state_dict(data["state_dict"])
    return model, family
