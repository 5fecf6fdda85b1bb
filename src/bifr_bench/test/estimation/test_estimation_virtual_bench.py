"""The estimator on the virtual bench's physics (bifr_model): crank-rocker φ, real pendulum.

The synthetic signals of the other tests are idealized; here the robot spins up, rises on
the pendulum and vibrates as bifr_model's bench physics integrates it, and the estimator
sees it through the same sensor models (2¹⁶-count encoder, markers with 0.1 mm noise).
"""

from pathlib import Path

import estimation_signals as sig
import numpy as np
import pytest
from bifr_model.bench_physics import Bench
from bifr_model.config import load_config
from bifr_model.normalization import thrust_coefficient

from bifr_bench.estimation import EstimatorSettings, run_offline

CONFIG = Path(__file__).resolve().parents[3] / 'bifr_model/bifr_model/config/model_a.yaml'


@pytest.fixture(scope='module')
def bench():
    config = load_config(CONFIG)
    # the rigid pendulum: markers 1 & 2 on the rod then see the robot's own motion (on the
    # compliant preset's flexure they see the rod's end, not the robot; docs/bench.md)
    samples = Bench(config, 'oscillatory', mount='rigid').advance(10_000)   # 10 s at 1 ms
    rng = np.random.default_rng(5)
    frames = slice(None, None, 5)                            # 200 Hz
    positions = sig.marker_positions(samples.pendulum_angle[frames],
                                     samples.flapping_angle[frames])
    positions = (positions @ sig.rotation(0.05, -0.08, 0.6).T + np.array([1.2, -0.4, 0.9])
                 + rng.normal(0.0, sig.MARKER_NOISE, positions.shape))
    step = 2 * np.pi / sig.COUNTS
    robot, bench_config = config.robot, config.bench
    settings = EstimatorSettings(
        setup='oscillatory', robot_model='A', rod_length=bench_config.rod_length,
        robot_mass=robot.mass, rod_mass=bench_config.rod_mass, gravity=bench_config.gravity,
        thrust_coefficient=lambda t, f: float(thrust_coefficient(t, robot, 1.2, f)))
    result = sig.collect(run_offline(
        settings, encoder=(samples.time, np.round(samples.pendulum_angle / step) * step),
        markers=(samples.time[frames], positions, np.ones((positions.shape[0], 6), bool))))
    return config, samples, result


def test_mean_thrust_of_the_virtual_pendulum(bench):
    config, samples, result = bench
    steady = [c for c in result.cycles if c.steady]
    assert len(steady) >= 12 and steady[0].start_time > 2.0      # after the spin-up
    start, end = steady[0].start_time, steady[-1].end_time
    inside = (samples.time >= start) & (samples.time < end)
    weight = (config.robot.mass + config.bench.rod_mass / 2) * config.bench.gravity
    truth = weight * np.sin(np.mean(samples.pendulum_angle[inside]))
    final = result.means[-1]
    assert final.thrust == pytest.approx(truth, rel=1e-3)
    assert final.thrust == pytest.approx(np.mean(samples.thrust[inside]), rel=0.01)
    assert final.flapping_frequency == pytest.approx(config.bench.flapping_frequency, rel=1e-3)


def test_delta_v_and_phase_origin_on_the_crank_rocker_stroke(bench):
    _, samples, result = bench
    for cycle in (c for c in result.cycles if c.steady):
        times = cycle.start_time + cycle.phase * cycle.period
        truth = np.interp(times, samples.time, samples.delta_v)
        assert np.sqrt(np.mean((cycle.delta_v - truth) ** 2)) < 0.05 * np.max(np.abs(truth))
        # t/τ = 0 at the maximum of φ (the physics' own, located on its 1 ms samples by a
        # local cubic), within 0.6 ms; measured: bias −0.06 ms, 0.11 ms RMS.
        near = np.abs(samples.time - cycle.start_time) < 0.01
        times, values = samples.time[near], samples.flapping_angle[near]
        k = int(np.argmax(values))
        local = slice(k - 3, k + 4)
        cubic = np.polyfit(times[local] - times[k], values[local], 3)
        roots = np.roots(np.polyder(cubic))
        roots = roots[np.isreal(roots)].real
        roots = roots[np.abs(roots) < 3e-3]
        peak = times[k] + roots[np.argmax(np.polyval(cubic, roots))]
        assert abs(peak - cycle.start_time) < 6e-4
