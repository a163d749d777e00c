"""The alarm rules and their levels for a false-alarm rate."""

import numpy as np
from helpers import params_dict

from auvid.monitor.detection import (
    Detector,
    alarm_count,
    first_alarm_after,
    level_for_rate,
    statistic,
)
from auvid.params import Params

CFG = Params.model_validate(params_dict()).monitor
CUSUM = CFG.model_copy(update={"test": "cusum", "cusum_reference": 2.0, "cusum_threshold": 1.0})


def test_the_cusum_adds_the_log_score_over_its_reference_and_stays_at_or_above_zero():
    scores = np.array([1.0, 4.0, 4.0, np.nan, 1.0, 8.0])
    expected = [0.0, np.log(2), 2 * np.log(2), 2 * np.log(2), np.log(2), 3 * np.log(2)]
    np.testing.assert_allclose(statistic(scores, CUSUM), expected)
    detector = Detector(CUSUM)
    assert [detector.update(s) for s in scores] == [False, False, True, True, False, True]
    detector.reset()
    assert detector.statistic == 0.0 and not detector.update(3.0)


def test_the_threshold_rule_alarms_while_the_score_is_above_sigma():
    detector = Detector(CFG)
    assert [detector.update(s) for s in [1.0, CFG.sigma + 1, 1.0]] == [False, True, False]
    np.testing.assert_array_equal(statistic(np.array([1.0, 2.0]), CFG), [1.0, 2.0])


def test_an_alarm_is_a_rise_above_the_level():
    stat = np.array([3.0, 3.0, 0.0, 5.0, 5.0, 1.0, 4.0])
    assert alarm_count(stat, 2.0) == 3 and alarm_count(stat, 4.0) == 1
    assert alarm_count(stat, 5.0) == 0 and alarm_count(np.zeros(0), 1.0) == 0


def test_the_level_allows_the_rate_times_the_hours():
    logs = [np.array([0.0, 3.0, 0.0, 5.0]), np.array([4.0, 0.0])]
    assert level_for_rate(logs, hours=10.0, rate=0.05) == 5.0  # no alarm
    assert level_for_rate(logs, hours=10.0, rate=0.1) == 4.0  # one: the 5
    assert level_for_rate(logs, hours=10.0, rate=0.25) == 3.0  # two
    assert level_for_rate(logs, hours=10.0, rate=1.0) == 0.0  # as many as there are


def test_the_delay_is_to_the_first_alarm_after_the_change():
    t, stat = np.arange(0.0, 50.0, 5.0), np.array([9, 0, 0, 0, 1, 3, 3, 0, 4, 0.0])
    assert first_alarm_after(t, stat, 2.0, at=12.0) == 13.0
    assert np.isnan(first_alarm_after(t, stat, 5.0, at=12.0))
