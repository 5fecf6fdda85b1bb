"""The estimator core of the bench: pure numpy, no ROS.

From the sensor streams (encoder γ, load-cell force, motion-capture markers, stroboscope f)
it derives the vibration velocity Δv = l·γ̇, the flapping cycles on a fixed phase grid, and
the running mean thrust T̄ and C_T with their standard errors across steady cycles; the
estimator node only converts messages to calls and results to messages. Methods, latency,
noise gain and the robustness policy: docs/estimator.md.
"""

from bifr_bench.estimation.diagnostics import (
                                               CycleDropReason,
                                               DiagnosticsSnapshot,
                                               DropReason,
                                               StreamStatus,
)
from bifr_bench.estimation.errors import EstimatorError, SettingsError
from bifr_bench.estimation.estimator import Estimator
from bifr_bench.estimation.offline import run_offline
from bifr_bench.estimation.results import Cycle, DeltaVBatch, EstimatorOutput, MeanThrustEstimate
from bifr_bench.estimation.settings import EstimatorSettings

__all__ = [
    'Cycle', 'CycleDropReason', 'DeltaVBatch', 'DiagnosticsSnapshot', 'DropReason', 'Estimator',
    'EstimatorError', 'EstimatorOutput', 'EstimatorSettings', 'MeanThrustEstimate',
    'SettingsError', 'StreamStatus', 'run_offline',
]
