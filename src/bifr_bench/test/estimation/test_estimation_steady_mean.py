"""The steady-state rule, running statistics and the mean-thrust accumulator."""

import math

import numpy as np
import pytest
from estimation_signals import settings

from bifr_bench.estimation.mean_thrust import (
    MeanThrustAccumulator,
    RunningStatistics,
    pendulum_thrust,
)
from bifr_bench.estimation.steady import SteadyStateDetector


def test_running_statistics_match_numpy():
    values = np.random.default_rng(8).normal(3.0, 0.2, 50)
    statistics = RunningStatistics()
    assert math.isnan(statistics.standard_error)
    for value in values:
        statistics.add(float(value))
    assert statistics.mean == pytest.approx(np.mean(values), rel=1e-14)
    assert statistics.standard_error == pytest.approx(np.std(values, ddof=1) / np.sqrt(50),
                                                      rel=1e-12)


def test_steady_needs_k_agreeing_consecutive_cycles():
    detector = SteadyStateDetector(3, angle_tolerance=1e-3, frequency_tolerance=0.01)
    angles = [0.10, 0.20, 0.2995, 0.3000, 0.3004, 0.3005]
    verdicts = [detector.update(k, 6.0, a).steady for k, a in enumerate(angles)]
    assert verdicts == [False, False, False, False, True, True]
    # A missing index breaks the run; so does a frequency jump.
    assert not detector.update(7, 6.0, 0.3).steady
    assert not detector.update(8, 6.0, 0.3).steady
    assert detector.update(9, 6.0, 0.3).steady
    assert not detector.update(10, 6.2, 0.3).steady
    assert not detector.update(11, 6.0, math.nan).steady


def test_fixed_test_is_steady_once_the_frequency_is():
    detector = SteadyStateDetector(3, angle_tolerance=None, frequency_tolerance=0.01)
    frequencies = [4.0, 5.0, 5.9, 5.99, 6.0, 6.0, 6.01]
    assert [detector.update(k, f, math.nan).steady for k, f in enumerate(frequencies)] == \
        [False, False, False, False, False, True, True]


def test_accumulator_applies_the_moment_balance_on_the_mean_angle():
    s = settings()
    accumulator = MeanThrustAccumulator(s)
    angles = [0.299, 0.300, 0.301]
    for k, angle in enumerate(angles):
        thrust = float(pendulum_thrust(angle, s.robot_mass, s.rod_mass, s.gravity))
        accumulator.add(k, 1.0 + k / 6, 1 / 6, angle, thrust)
    estimate = accumulator.estimate(math.nan)
    expected = (s.robot_mass + s.rod_mass / 2) * s.gravity * np.sin(0.300)
    assert estimate.thrust == pytest.approx(expected, rel=1e-12)
    assert estimate.mean_pendulum_angle == pytest.approx(0.300)
    assert estimate.flapping_frequency == pytest.approx(6.0)
    assert estimate.thrust_coefficient == pytest.approx(s.thrust_coefficient(expected, 6.0))
    per_cycle = pendulum_thrust(np.array(angles), s.robot_mass, s.rod_mass, s.gravity)
    assert estimate.thrust_standard_error == pytest.approx(np.std(per_cycle, ddof=1) / np.sqrt(3))
    assert estimate.cycle_count == 3 and estimate.last_cycle_index == 2
    assert accumulator.matches(6.0, 0.3005) and not accumulator.matches(6.0, 0.31)
    assert not accumulator.matches(6.5, 0.300)
    with pytest.raises(ValueError, match='no steady cycle'):
        MeanThrustAccumulator(s).estimate(math.nan)


def test_sample_buffer_trims_what_is_no_longer_needed():
    from bifr_bench.estimation.signals import SampleBuffer

    plain, queued = SampleBuffer(), SampleBuffer(queued=True)
    for k in range(1000):
        plain.append(k * 1e-3, float(k))
        queued.append(k * 1e-3, float(k))
    plain.trim(0.9)
    assert plain.times[0] == pytest.approx(0.899)   # one neighbour kept
    queued.trim(0.9)
    assert len(queued) == 1000                        # nothing taken yet: all kept
    times, (values,) = queued.take_new()
    assert times.size == 1000 and values[-1] == 999.0
    queued.trim(0.9)
    assert queued.times[0] == pytest.approx(0.899)
    with pytest.raises(RuntimeError, match='queued'):
        plain.take_new()
    times, (values,) = plain.window(0.95, 0.96)
    np.testing.assert_allclose(times, np.arange(949, 962) * 1e-3)
