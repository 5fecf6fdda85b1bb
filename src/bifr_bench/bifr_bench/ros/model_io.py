"""Between the model core and ROS: a measured cycle's message in, the prediction's out.

The model node and the offline path (:mod:`bifr_bench.experiments.offline`, a bag read
back) both call :func:`prediction_message`, so that the same CycleKinematics gives the same
CyclePrediction live and offline (as :mod:`bifr_bench.ros.estimator_io` does for the
estimator).
"""

from __future__ import annotations

import numpy as np
from bifr_model.config import BenchModelConfig
from bifr_model.prediction import predict_cycle

from bifr_msgs.msg import CycleKinematics, CyclePrediction


def prediction_message(config: BenchModelConfig, cycle: CycleKinematics,
                       max_harmonic: int) -> CyclePrediction:
    """The model's answer to one measured cycle (the node's computation, also offline).

    Args:
        config: robot, bench and model coefficients.
        cycle: the estimator's cycle.
        max_harmonic: harmonics of φ and Δv kept (0: all).

    Raises:
        BifrModelError: the cycle's samples are not usable (NaN where a stream was missing).
    """
    prediction = predict_cycle(config, cycle.phase, cycle.flapping_angle, cycle.period,
                               cycle.delta_v if len(cycle.delta_v) else None,
                               max_harmonic=max_harmonic or None)
    message = CyclePrediction(
        robot_model=config.robot.model, cycle_index=cycle.cycle_index,
        mean_thrust_coefficient_no_vibration=prediction.mean_ct0,
        mean_thrust_coefficient_with_vibration=prediction.mean_ctv,
        relative_change=prediction.relative_change, phase=prediction.phase.tolist(),
        thrust_coefficient_no_vibration=prediction.ct0.tolist(),
        thrust_coefficient_with_vibration=prediction.ctv.tolist())
    message.header = cycle.header
    return message


def rejection_reason(cycle: CycleKinematics) -> str:
    """A short name of why ``cycle`` cannot be predicted, for the diagnostics' tallies."""
    for field, what in (('flapping_angle', 'no_flapping_angle'), ('delta_v', 'no_delta_v')):
        values = np.asarray(getattr(cycle, field), dtype=float)
        if values.size and not np.all(np.isfinite(values)):
            return what     # the estimator closed the cycle without that stream
    if not (np.isfinite(cycle.period) and cycle.period > 0):
        return 'bad_period'
    return 'model_error'
