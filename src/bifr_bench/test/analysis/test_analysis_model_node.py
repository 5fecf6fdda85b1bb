"""The YAML bifr fit writes drives the model node: it starts and answers a cycle."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from analysis_bags import SAMPLE_BAGS, sample_messages
from bifr_model.prediction import predict_cycle

from bifr_bench.analysis.fitting import fit_bag, write_parameters
from bifr_bench.analysis.robots import config_path, robot_config
from bifr_bench.ros.qos import SENSOR_QOS
from bifr_bench.testing import GraphProbe, ManagedProcess, node_command
from bifr_msgs.msg import CycleKinematics, CyclePrediction


def test_model_node_answers_with_the_fitted_parameters(tmp_path: Path, log_dir: Path) -> None:
    config = robot_config('A')
    fit = fit_bag(SAMPLE_BAGS / 'fixed_A', config, starts=1)
    parameters = tmp_path / 'model_parameters.yaml'
    write_parameters(fit, parameters, config_path('A'))
    cycle = [c for c in sample_messages('oscillatory_A', '/estimator/cycles') if c.steady][0]
    expected = predict_cycle(fit.result.config, cycle.phase, cycle.flapping_angle, cycle.period,
                             cycle.delta_v, max_harmonic=10)
    unfitted = predict_cycle(config, cycle.phase, cycle.flapping_angle, cycle.period,
                             cycle.delta_v, max_harmonic=10)
    assert abs(expected.mean_ct0 - unfitted.mean_ct0) > 1e-6  # the file makes a difference
    command = node_command('model', {'robot_model': 'A', 'model_parameters': str(parameters)})
    with ManagedProcess(command, log_dir / 'model.log') as node, GraphProbe() as probe:
        answers = probe.subscribe('/model/prediction', CyclePrediction, SENSOR_QOS)
        publisher = probe.node.create_publisher(CycleKinematics, '/estimator/cycles',
                                                SENSOR_QOS)
        probe.spin_until(lambda: publisher.get_subscription_count() > 0 and answers.matched,
                         30.0, 'the model node matching both topics')
        publisher.publish(cycle)
        probe.spin_until(lambda: answers.messages, 30.0, 'a CyclePrediction')
        assert node.poll() is None, node.output()
    answer = answers.messages[0]
    assert answer.cycle_index == cycle.cycle_index
    assert answer.mean_thrust_coefficient_no_vibration == pytest.approx(expected.mean_ct0,
                                                                        rel=1e-12)
    np.testing.assert_allclose(answer.thrust_coefficient_with_vibration, expected.ctv,
                               rtol=1e-12, atol=1e-15)
