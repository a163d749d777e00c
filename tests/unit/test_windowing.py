"""Windows: targets, shapes, the split, segments, and slicing to a shorter time step."""

import numpy as np
import pandas as pd
import pytest

from auvid.data.scaling import MinMaxScaler
from auvid.data.windowing import (
    FEATURE_NAMES,
    make_windows,
    split,
    state_changes,
    training_rows,
    window_ends,
)
from auvid.errors import AuvidError
from auvid.physics.vehicle import CONTROL_NAMES, STATE_NAMES

COLUMNS = STATE_NAMES + CONTROL_NAMES


def table(n=300, segments=None, seed=0) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    data = pd.DataFrame(np.cumsum(rng.normal(size=(n, len(COLUMNS))), axis=0), columns=COLUMNS)
    data.insert(0, "t", np.arange(n) * 0.1)
    data["segment"] = np.zeros(n, dtype=int) if segments is None else segments
    return data


def test_target_is_next_state_minus_current_with_heading_wrapped():
    data = table()
    data.loc[101, "psi"] = data.loc[100, "psi"] + 2 * np.pi - 0.1  # a wrapped heading jump
    scaler = MinMaxScaler.fit(data, COLUMNS)
    windows = make_windows(data, scaler, 10)
    k = int(np.flatnonzero(np.isclose(windows["t"], data["t"][100]))[0])
    states = data[list(STATE_NAMES)].to_numpy()
    expected = states[101] - states[100]
    expected[STATE_NAMES.index("psi")] = -0.1
    np.testing.assert_allclose(windows["targets"][k], expected / scaler.span[:12], rtol=1e-5)


def test_state_changes_wrap_only_the_heading():
    states = np.zeros((2, 12))
    states[1, [0, 5]] = 7.0  # x and psi both grow by 7
    change = state_changes(states)
    assert change[0, 0] == 7.0
    assert change[0, 5] == pytest.approx(7.0 - 2 * np.pi)


def test_inputs_are_the_normalised_non_position_states_and_controls():
    data = table()
    scaler = MinMaxScaler.fit(data, COLUMNS)
    windows = make_windows(data, scaler, 20)
    assert windows["inputs"].shape == (300 - 20, 20, 12)
    assert windows["targets"].shape == (300 - 20, 12)
    assert windows["inputs"].dtype == np.float32
    last_row = data.loc[19, list(FEATURE_NAMES)].to_numpy(float)
    expected = scaler.select(FEATURE_NAMES).transform(last_row)
    np.testing.assert_allclose(windows["inputs"][0, -1], expected, rtol=1e-5)


def test_a_shorter_time_step_is_a_slice_of_the_longest():
    data = table()
    scaler = MinMaxScaler.fit(data, COLUMNS)
    long, short = make_windows(data, scaler, 20), make_windows(data, scaler, 5)
    same = np.isin(short["t"], long["t"])
    np.testing.assert_array_equal(short["inputs"][same], long["inputs"][:, -5:])
    np.testing.assert_array_equal(short["targets"][same], long["targets"])


def test_history_rows_precede_the_same_windows_and_repeat_a_segments_first_row():
    segments = np.repeat([0, 1], [100, 200])
    data = table(segments=segments)
    scaler = MinMaxScaler.fit(data, COLUMNS)
    plain, long = make_windows(data, scaler, 20), make_windows(data, scaler, 20, history=30)
    assert long["inputs"].shape == (len(plain["t"]), 50, 12)  # the same window ends
    np.testing.assert_array_equal(long["inputs"][:, -20:], plain["inputs"])
    np.testing.assert_array_equal(long["targets"], plain["targets"])
    features = scaler.select(FEATURE_NAMES).transform(data[list(FEATURE_NAMES)].to_numpy(float))
    first = int(np.flatnonzero(np.isclose(long["t"], data["t"][119]))[0])  # segment 1's first
    np.testing.assert_allclose(long["inputs"][first, :31], np.tile(features[100], (31, 1)))
    np.testing.assert_allclose(long["inputs"][first, 31:], features[101:120], rtol=1e-6)


def test_windows_never_cross_a_segment():
    segments = np.repeat([0, 1, 2], [100, 15, 185])  # the middle one is too short for a window
    ends = window_ends(segments, 20)
    assert len(ends) == (100 - 20) + (185 - 20)
    for k in ends:
        assert len(set(segments[k - 19 : k + 2])) == 1


def test_split_is_chronological_and_nothing_of_validation_reaches_training():
    data = table(n=500)
    scaler = MinMaxScaler.fit(data, COLUMNS)
    train, val = split(make_windows(data, scaler, 20), 400)
    assert len(train["targets"]) == 400 and len(val["targets"]) == 80
    rows = training_rows(data["segment"].to_numpy(), 20, 400)
    last_train_row = np.searchsorted(data["t"], train["t"][-1]) + 1  # its target's next state
    first_val_next = np.searchsorted(data["t"], val["t"][0]) + 1
    assert last_train_row == rows - 1
    assert first_val_next >= rows  # each validation target needs a row training never saw
    assert train["t"].max() < val["t"].min()


def test_too_few_windows_for_the_split_is_a_clear_error():
    with pytest.raises(AuvidError, match="window.n_train = 4000"):
        training_rows(np.zeros(1000, dtype=int), 20, 4000)


def test_scaler_round_trips(tmp_path):
    data = table()
    scaler = MinMaxScaler.fit(data, COLUMNS)
    values = data[list(COLUMNS)].to_numpy()
    np.testing.assert_allclose(scaler.inverse(scaler.transform(values)), values)
    assert scaler.transform(values).min() == 0 and scaler.transform(values).max() == 1
    scaler.save(tmp_path / "scaler.json")
    loaded = MinMaxScaler.load(tmp_path / "scaler.json")
    assert loaded.columns == scaler.columns
    np.testing.assert_array_equal(loaded.minimum, scaler.minimum)
    np.testing.assert_array_equal(loaded.maximum, scaler.maximum)


def test_n_train_is_a_count_a_share_or_the_papers_split():
    from auvid.data.windowing import train_count

    assert train_count(4990, "paper", 20) == 4000  # the paper's 4000 of 4990
    assert train_count(3929, "paper", 20) == round(3929 * 4000 / 4990)
    assert train_count(3929, 0.8, 20) == 3143
    assert train_count(3929, 3000, 20) == 3000
    with pytest.raises(AuvidError, match="window.n_train = 4000 gives 4000 .* 3929 windows"):
        train_count(3929, 4000, 20)
