"""Whole runs of the virtual bench without DDS: bifr_model physics → sensor models → estimator.

The physics of a robot at one frequency is deterministic, so it is integrated once and each
run draws what differs between runs in a lab: the sensors' noise (a fresh seed) and the
errors of the measured constants the estimator is given — m, m_r, g and the encoder's zero
drawn from their stated standard uncertainties around the values the physics used (the
truth). The fixed test follows the tare protocol: a zero with the motor off before the run,
the run, the motor stops, the mount settles, a second zero.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from bifr_model.bench_physics import Bench, BenchSamples
from bifr_model.config import BenchModelConfig, load_config
from bifr_model.kinematics import flapping_profile, flapping_state

from bifr_bench.config import node_section
from bifr_bench.estimation import Cycle, EstimatorSettings, MeanThrustEstimate, run_offline
from bifr_bench.estimation.signals import interval_mean
from bifr_bench.estimation.uncertainty import zero_standard_uncertainty
from bifr_bench.ros.estimator_io import config_uncertainty, estimator_settings
from bifr_bench.sensors.encoder import quantize_angle
from bifr_bench.sensors.load_cell import LoadCellModel, LoadCellSettings
from bifr_bench.sensors.mocap import MocapModel, MocapSettings

CONFIG_DIRECTORY = Path(__file__).resolve().parents[2] / 'config'
DT = 1e-3
MOCAP_EVERY = 5          # 200 Hz of the 1 kHz physics


def config_path(model: str) -> Path:
    """The bench's configuration file of Model A or B (source tree)."""
    return CONFIG_DIRECTORY / f'model_{model}.yaml'


@dataclass(frozen=True)
class Physics:
    """The physics of one robot on one setup, integrated once."""

    config: BenchModelConfig
    setup: str
    samples: BenchSamples
    settings: EstimatorSettings     # nominal: the true constants and their uncertainties

    @property
    def rest_flapping_angle(self) -> float:
        """rad: φ with the wings at rest (the crank at θ = 0)."""
        return float(flapping_state(flapping_profile(self.config.robot), 0.0, 0.0)[0])


def integrate(model: str, setup: str, duration: float, spin_up_time: float = 1.0,
              frequency: float | None = None, mount: str = 'rigid') -> Physics:
    """Integrate ``duration`` s of the bench physics (motor starting at t = 0).

    ``mount``: the pendulum's (``rigid``, or the config's compliant ``spring``); the
    estimator is given the same.
    """
    path = config_path(model)
    config = load_config(path)
    if setup == 'oscillatory':
        config = config.with_mount(mount)
    bench = Bench(config, setup, frequency=frequency, dt=DT, spin_up_time=spin_up_time)
    samples = bench.advance(int(round(duration / DT)))
    settings = estimator_settings(config, setup, **config_uncertainty(path, config))
    return Physics(config, setup, samples, settings)


@dataclass(frozen=True)
class RunResult:
    """The estimate of one run and the truth over exactly the cycles it used."""

    estimate: MeanThrustEstimate
    truth: float
    cycles: tuple[Cycle, ...] = ()

    @property
    def error(self) -> float:
        """N: T̄_est − T̄_truth."""
        return self.estimate.thrust - self.truth

    @property
    def normalized_error(self) -> float:
        """(T̄_est − T̄_truth)/u_c(T̄)."""
        return self.error / self.estimate.thrust_uncertainty


def _truth(samples: BenchSamples, offset: float, estimate: MeanThrustEstimate) -> float:
    """Mean physics thrust over the cycles of ``estimate`` (physics time = time − offset)."""
    # The exact integral of the piecewise-linear truth over the cycles' very interval: a
    # mean of the 1 ms samples inside it would move its ends by up to a sample.
    time = samples.time + offset
    return interval_mean(time, samples.thrust, estimate.start_time, estimate.stamp, 2 * DT)


def _markers(physics: Physics, time: np.ndarray, pendulum: np.ndarray, flapping: np.ndarray,
             seed: int, deflection: np.ndarray | None = None
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    # Markers 1 & 2 where the configuration puts them (the estimator extrapolates from 2).
    distances = node_section(config_path(physics.config.robot.model), 'sensors', 'mocap')
    mocap = MocapModel(MocapSettings(rod_marker_distances=tuple(
        distances['rod_marker_distances'])), physics.config.bench.rod_length, seed=seed)
    frames = slice(None, None, MOCAP_EVERY)
    positions, visible = mocap.frames(time[frames], pendulum[frames], flapping[frames],
                                      None if deflection is None else deflection[frames])
    return time[frames], positions, visible


def fixed_run(physics: Physics, seed: int, rest: float = 1.0, tare_window: float = 1.0,
              settle: float = 0.5, feed_from: float = 1.0, drift: float | None = None,
              zero_after: bool = True, gap: tuple[float, float] | None = None
              ) -> tuple[RunResult, list[MeanThrustEstimate]]:
    """One fixed test with the tare protocol.

    Timeline: rest (the zero before over its last ``tare_window`` s), the motor runs the
    physics' duration, stops, ``settle`` s, the zero after over ``tare_window`` s. The
    estimator is fed from ``feed_from`` s after the motor start (the frequency steady: only
    the cost is saved) to the end of the motor run, and both zeros.
    """
    samples = physics.samples
    motor = samples.time.size
    rest_n, after_n = int(round(rest / DT)), int(round((settle + tare_window) / DT)) + 1
    time = np.arange(1, rest_n + motor + after_n + 1) * DT
    mount = np.concatenate((np.zeros(rest_n), samples.mount_force, np.zeros(after_n)))
    flapping = np.concatenate((np.full(rest_n, physics.rest_flapping_angle),
                               samples.flapping_angle,
                               np.full(after_n, physics.rest_flapping_angle)))
    cell = LoadCellSettings()
    if drift is not None:
        cell = replace(cell, drift=drift)
    raw = LoadCellModel(cell, seed=seed).read(time, mount)
    window = int(round(tare_window / DT))
    before = raw[rest_n - window:rest_n]
    zero = float(before.mean())
    published = raw - zero                   # the tare is applied to what follows
    zeros_time = [float(time[rest_n - window:rest_n].mean())]
    residuals, uncertainties = [0.0], [zero_standard_uncertainty(before)]
    if zero_after:
        first = rest_n + motor + int(round(settle / DT))
        after = published[first:first + window]
        zeros_time.append(float(time[first:first + window].mean()))
        residuals.append(float(after.mean()))
        uncertainties.append(zero_standard_uncertainty(after))
    feed = slice(rest_n + int(round(feed_from / DT)), rest_n + motor)
    markers = _markers(physics, time[feed], np.zeros(time[feed].size), flapping[feed], seed + 1)
    cell_time, cell_force = time[feed], published[feed]
    if gap is not None:
        keep = (cell_time < rest + gap[0]) | (cell_time >= rest + gap[1])
        cell_time, cell_force = cell_time[keep], cell_force[keep]
    outputs = run_offline(physics.settings, load_cell=(cell_time, cell_force),
                          markers=markers, zeros=(np.array(zeros_time), np.array(residuals),
                                                  np.array(uncertainties)))
    estimates = [m for output in outputs for m in output.mean_thrust]
    return RunResult(estimates[-1], _truth(samples, rest, estimates[-1])), estimates


def oscillatory_run(physics: Physics, seed: int, feed_from: float = 3.0) -> RunResult:
    """One oscillatory test: the measured constants and the encoder's zero drawn from their
    uncertainties (the physics holds the true ones), fresh marker noise."""
    s = physics.settings
    rng = np.random.default_rng(10_000 + seed)
    settings = replace(
        s, robot_mass=s.robot_mass + rng.normal(0.0, s.robot_mass_uncertainty),
        rod_mass=s.rod_mass + rng.normal(0.0, s.rod_mass_uncertainty),
        gravity=s.gravity + rng.normal(0.0, s.gravity_uncertainty))
    zero_error = rng.normal(0.0, s.pendulum_zero_uncertainty)
    samples = physics.samples
    feed = samples.time >= feed_from
    time = samples.time[feed]
    counts = round(2 * np.pi / s.encoder_resolution)
    encoder = quantize_angle(samples.pendulum_angle[feed] + zero_error, counts)
    markers = _markers(physics, time, samples.pendulum_angle[feed],
                       samples.flapping_angle[feed], seed, samples.mount_deflection[feed])
    outputs = run_offline(settings, encoder=(time, encoder), markers=markers)
    estimate = [m for output in outputs for m in output.mean_thrust][-1]
    return RunResult(estimate, _truth(samples, 0.0, estimate),
                     tuple(c for output in outputs for c in output.cycles))
