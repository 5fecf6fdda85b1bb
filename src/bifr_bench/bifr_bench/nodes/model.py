"""model: the quasi-steady aerodynamic model's C_T0 and C_Tv for every measured cycle.

Subscribes to ``estimator/cycles`` (bifr_msgs/CycleKinematics) and publishes, for each
cycle, ``model/prediction`` (bifr_msgs/CyclePrediction): bifr_model's ``predict_cycle``
driven by the cycle's measured φ, without vibration (C_T0) and with its measured Δv (C_Tv).
"""

from __future__ import annotations

import time
from collections import Counter

from bifr_model.errors import BifrModelError
from rclpy.node import Node

from bifr_bench.config import config_parameters, load_model_config, resolve_config_path
from bifr_bench.ros.diagnostics import OK, WARN, DiagnosticsPublisher, Status
from bifr_bench.ros.model_io import prediction_message, rejection_reason
from bifr_bench.ros.node_main import run_node
from bifr_bench.ros.parameters import Parameter, declare_parameters
from bifr_bench.ros.qos import SENSOR_QOS
from bifr_bench.topics import ESTIMATOR_CYCLES, MODEL_PREDICTION
from bifr_msgs.msg import CycleKinematics, CyclePrediction

PARAMETERS = [
    *config_parameters(),
    Parameter('model_parameters', '', 'configuration written by a fit (bifr fit, bifr_model '
              'fit) whose model coefficients replace those of config_file (empty: none)'),
    Parameter('max_harmonic', 10, 'harmonics of the measured φ and Δv kept before '
              'differentiating (0: all); the measurement noise lives in the higher ones',
              minimum=0, maximum=1000),
]


class ModelNode(Node):
    """Answers every CycleKinematics with the model's CyclePrediction."""

    def __init__(self) -> None:
        super().__init__('model')
        self.settings = declare_parameters(self, PARAMETERS)
        s = self.settings
        config = load_model_config(resolve_config_path(s['robot_model'], s['config_file']))
        if s['model_parameters']:
            fitted = load_model_config(s['model_parameters'])
            config = config.replace(aerodynamics=fitted.aerodynamics)
        self.config = config
        self.publisher = self.create_publisher(CyclePrediction, MODEL_PREDICTION, SENSOR_QOS)
        self.create_subscription(CycleKinematics, ESTIMATOR_CYCLES, self._on_cycle, SENSOR_QOS)
        self.predicted = 0
        # Every cycle received is predicted or rejected for one counted reason.
        self.rejected: Counter[str] = Counter()
        self.last_error = ''
        self.compute_fraction_max = 0.0
        self.compute_fraction_last = 0.0
        DiagnosticsPublisher(self, self._status)

    def _on_cycle(self, cycle: CycleKinematics) -> None:
        start = time.perf_counter()
        try:
            message = prediction_message(self.config, cycle, self.settings['max_harmonic'])
        except BifrModelError as error:
            self.rejected[rejection_reason(cycle)] += 1
            self.last_error = f'cycle {cycle.cycle_index}: {error}'
            self.get_logger().warning(self.last_error)
            return
        self.publisher.publish(message)
        self.predicted += 1
        self.compute_fraction_last = (time.perf_counter() - start) / cycle.period
        self.compute_fraction_max = max(self.compute_fraction_max, self.compute_fraction_last)

    def _status(self, period: float) -> Status:
        values: dict[str, object] = {
            'cycles_received': self.predicted + self.rejected.total(),
            'cycles_predicted': self.predicted,
            'cycles_rejected': self.rejected.total(),
            **{f'cycles_rejected.{reason}': count
               for reason, count in sorted(self.rejected.items())},
            'compute_fraction_of_period_last': self.compute_fraction_last,
            'compute_fraction_of_period_max': self.compute_fraction_max,
            'last_error': self.last_error or 'none'}
        if self.compute_fraction_last > 0.1:
            return Status(WARN, 'per-cycle compute above 10% of the period', values)
        return Status(OK, 'ok', values)


def main(args: list[str] | None = None) -> int:
    return run_node(ModelNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
