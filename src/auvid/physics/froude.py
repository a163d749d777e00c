"""Froude's law of similitude: a run of a craft, or a model's simulation of one, as it would be at
another scale. With the Froude number U / sqrt(g L) kept, a geometrically similar craft at
`factor` times the length moves `factor` times as far in sqrt(factor) times the time: lengths
scale by factor, times and speeds by sqrt(factor), rates and the propeller's revolutions by
1 / sqrt(factor); angles are unchanged. `factor` is the scale ratio lambda from a tank model to
its ship (1 / lambda back)."""

import numpy as np
import pandas as pd

POWERS = {  # a column -> the power of the length factor it scales by
    **dict.fromkeys(("x", "y", "z"), 1.0),
    **dict.fromkeys(("t", "u", "v", "w", "x_dot", "y_dot"), 0.5),
    **dict.fromkeys(("p", "q", "r", "n"), -0.5),
}


def froude_scaled(table: pd.DataFrame, factor: float) -> pd.DataFrame:
    """`table` (the log format's columns, or any of them) at `factor` times its scale; a column
    POWERS does not name (angles, the segment) is unchanged."""
    if not factor > 0:
        raise ValueError(f"a scale factor must be positive, got {factor}")
    scaled = table.copy()
    for column in scaled.columns.intersection(list(POWERS)):
        scaled[column] = scaled[column] * np.power(factor, POWERS[column])
    return scaled
