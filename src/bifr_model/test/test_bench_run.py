"""BenchRun: the virtual bench at rest, with its motor on, and at rest again."""

from __future__ import annotations

import numpy as np
from bifr_model.bench_physics import Bench
from bifr_model.bench_run import RUN_FIELDS, BenchRun
from bifr_model.config import default_config
from bifr_model.kinematics import flapping_profile, flapping_state

PERIOD = 1e-3


def _bench(steps_per_sample: int = 1) -> Bench:
    return Bench(default_config('A'), 'oscillatory', dt=PERIOD / steps_per_sample,
                 spin_up_time=0.05)


def test_the_samples_are_the_rest_until_the_motor_starts_then_the_physics() -> None:
    config = default_config('A')
    rest_angle = float(flapping_state(flapping_profile(config.robot), 0.0, 0.0)[0])
    run = BenchRun(_bench(2), PERIOD, 2, motor_start=0.0042)   # between samples 4 and 5
    before = run.advance(3)
    assert before.start_time == 0.0 and before.motor_time == -0.0042   # time to the start
    assert before.flapping_frequency == 0.0
    np.testing.assert_array_equal(before.samples['flapping_angle'], np.full(3, rest_angle))
    assert all(not before.samples[name].any() for name in RUN_FIELDS if name != 'flapping_angle')
    across = run.advance(10)   # samples 3..12: 3 and 4 at rest, 5.. from the physics
    assert across.motor_time == 3 * PERIOD - 0.0042
    physics = _bench(2).advance(16)
    for name in RUN_FIELDS:
        values = across.samples[name]
        assert values.shape == (10,)
        np.testing.assert_array_equal(values[2:], getattr(physics, name)[1::2])
    assert across.flapping_frequency == 0.0   # the motor was off at its first sample
    assert 0.0 < run.advance(10).flapping_frequency < 6.0   # spinning up
    assert run.time == 23 * PERIOD and run.physics_seconds > 0.0


def test_the_motor_starts_once_and_stops_once_and_the_bench_rests_after() -> None:
    run = BenchRun(_bench(), PERIOD, 1, motor_start=None)
    assert not run.stop_motor()            # not running yet
    assert run.advance(5).motor_time == -1.0
    assert run.start_motor() and run.motor_start == 5 * PERIOD
    assert not run.start_motor()
    running = run.advance(200)
    assert running.motor_time == 0.0 and running.flapping_frequency > 0.0
    assert np.ptp(running.samples['thrust']) > 0.0
    assert run.stop_motor() and run.motor_stop == 205 * PERIOD
    assert not run.stop_motor() and not run.start_motor()
    after = run.advance(4)
    assert after.motor_time == -1.0 and after.flapping_frequency == 0.0
    assert not after.samples['thrust'].any() and not after.samples['pendulum_angle'].any()
