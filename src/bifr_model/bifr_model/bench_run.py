"""A run of the virtual bench: at rest, the motor on, at rest again — sample by sample.

The robot rests (wings at the start of a cycle, no thrust, the pendulum hanging) until its
motor starts, then :class:`~bifr_model.bench_physics.Bench` integrates the spin-up and the
flapping; once the motor stops the bench is at rest again (so that a load cell's zero can
be read after the run, the tare protocol of docs/estimator.md; the mount's ringing after
the stop is the load-cell model's). Samples are at bench times t = k·Δt, k = 0, 1, ...
(Δt: the sample period), each the state at the end of its last physics step.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .bench_physics import Bench
from .kinematics import flapping_profile, flapping_state

Array = NDArray[np.float64]

#: The sampled quantities of a run (fields of :class:`~bifr_model.bench_physics.BenchSamples`).
RUN_FIELDS = ('flapping_angle', 'flapping_rate', 'pendulum_angle', 'pendulum_rate', 'delta_v',
              'mount_deflection', 'thrust', 'mount_force')


@dataclass(frozen=True)
class RunBatch:
    """``count`` consecutive samples of a run.

    Attributes:
        start_time: t₀ (s), bench time of the first sample.
        motor_time: t₀ − t_start (s), bench time since the motor started (negative before
            a set start: the time to it); −1 with no start set or after the stop.
        flapping_frequency: f (Hz) at the last sample (θ̇/2π of the spin-up); 0 if the
            motor is off at the first.
        samples: each of RUN_FIELDS (SI units, as BenchSamples), shape (count,).
    """

    start_time: float
    motor_time: float
    flapping_frequency: float
    samples: dict[str, Array]


class BenchRun:
    """The samples of the virtual bench with its motor started and stopped at bench times.

    Args:
        bench: the physics, at rest at t = 0 (its dt a whole fraction of the sample period).
        sample_period: Δt (s) between samples.
        steps_per_sample: physics steps per sample (Δt = steps_per_sample · bench.dt).
        motor_start: bench time at which the motor starts by itself (s); None: it waits
            for :meth:`start_motor`.
    """

    def __init__(self, bench: Bench, sample_period: float, steps_per_sample: int,
                 motor_start: float | None) -> None:
        self.bench = bench
        self.sample_period = sample_period
        self.steps_per_sample = steps_per_sample
        #: Bench time at which the motor starts (s); None: waiting for start_motor.
        self.motor_start = motor_start
        #: Bench time at which the motor stopped (s); None: running or not started.
        self.motor_stop: float | None = None
        self.samples_done = 0
        #: Wall time spent in the physics (s, time.perf_counter).
        self.physics_seconds = 0.0
        # At rest the wings stand at the start of a cycle (the crank at θ = 0).
        rest_angle = float(flapping_state(flapping_profile(bench.config.robot), 0.0, 0.0)[0])
        self.rest = dict.fromkeys(RUN_FIELDS, 0.0) | {'flapping_angle': rest_angle}

    @property
    def time(self) -> float:
        """Bench time of the next sample (s)."""
        return self.samples_done * self.sample_period

    def start_motor(self) -> bool:
        """Start the motor at the next sample; False if it already started."""
        if self.motor_start is not None:
            return False
        self.motor_start = self.time
        return True

    def stop_motor(self) -> bool:
        """Stop the motor at the next sample, for good; False if it is not running."""
        if self.motor_start is None or self.motor_stop is not None:
            return False
        self.motor_stop = self.time
        return True

    def advance(self, count: int) -> RunBatch:
        """The next ``count`` samples."""
        t0 = self.time
        running = self.motor_start is not None and self.motor_stop is None
        # Samples k of the batch are at t0 + k·Δt; the motor starts at motor_start.
        resting = count if not running or self.motor_start is None \
            else int(np.clip(np.ceil((self.motor_start - t0) / self.sample_period - 1e-9),
                             0, count))
        every = self.steps_per_sample
        start = time.perf_counter()
        stepped = self.bench.advance((count - resting) * every) if count > resting else None
        self.physics_seconds += time.perf_counter() - start
        samples: dict[str, Array] = {}
        for name, rest_value in self.rest.items():
            values = np.full(resting, rest_value)
            if stepped is not None:
                # advance() returns the state at the end of each step; keep every sample's.
                values = np.concatenate((values, getattr(stepped, name)[every - 1::every]))
            samples[name] = values
        motor_time = t0 - self.motor_start if running and self.motor_start is not None \
            else -1.0
        last = motor_time + (count - 1) * self.sample_period
        frequency = float(self.bench.clock.evaluate(last)[1] / (2 * np.pi)) \
            if motor_time >= 0 and last >= 0 else 0.0
        self.samples_done += count
        return RunBatch(t0, motor_time, frequency, samples)
