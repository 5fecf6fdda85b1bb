"""Phase averages of steady cycles and of the model's predictions.

The estimator resamples every cycle on the same grid t/τ = k/n, so the phase average is the
mean over cycles at each grid point; the period of the average is the mean period.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from bifr_bench.analysis.bagdata import Cycle, Prediction
from bifr_bench.analysis.errors import AnalysisError

Array = NDArray[np.float64]


@dataclass(frozen=True)
class AverageCycle:
    """The phase average of steady cycles.

    Attributes:
        phase: t/τ, shape (n,).
        period: mean τ, s.
        flapping_angle: φ, rad. flapping_rate: φ̇, rad/s. delta_v: Δv, m/s.
        thrust: load-cell thrust, N ((0,) when the cycles carry none).
        thrust_spread: standard deviation of the thrust across cycles, N (same shape).
        count: number of cycles averaged.
    """

    phase: Array
    period: float
    flapping_angle: Array
    flapping_rate: Array
    delta_v: Array
    thrust: Array
    thrust_spread: Array
    count: int

    @property
    def frequency(self) -> float:
        """f = 1/τ̄, Hz."""
        return 1.0 / self.period


@dataclass(frozen=True)
class AveragePrediction:
    """The phase average of the model's per-cycle predictions.

    Attributes:
        phase: t/τ, shape (n,). ct0, ctv: C_T0 and C_Tv, 1.
        mean_ct0, mean_ctv: the mean over cycles of the per-cycle means, 1 (what the results
            table reports). count: number of cycles.
    """

    phase: Array
    ct0: Array
    ctv: Array
    mean_ct0: float
    mean_ctv: float
    count: int


def _common_grid(phases: Sequence[Array], what: str) -> Array:
    grid = phases[0]
    for phase in phases[1:]:
        if phase.shape != grid.shape or not np.allclose(phase, grid, atol=1e-12):
            raise AnalysisError(f'the {what} are not on one phase grid '
                                f'({grid.size} and {phase.size} samples)')
    return grid


def average_cycles(cycles: Sequence[Cycle]) -> AverageCycle:
    """Phase-average cycles on their common grid.

    Raises:
        AnalysisError: no cycles, or cycles on different grids.
    """
    if not cycles:
        raise AnalysisError('no steady cycle to average')
    grid = _common_grid([c.phase for c in cycles], 'cycles')
    with_thrust = [c.thrust for c in cycles if c.thrust.size]
    if with_thrust and len(with_thrust) != len(cycles):
        raise AnalysisError('some cycles carry a load-cell thrust and others do not')
    thrust = np.stack(with_thrust) if with_thrust else np.zeros((1, 0))
    return AverageCycle(
        phase=grid, period=float(np.mean([c.period for c in cycles])),
        flapping_angle=np.mean([c.flapping_angle for c in cycles], axis=0),
        flapping_rate=np.mean([c.flapping_rate for c in cycles], axis=0),
        delta_v=np.mean([c.delta_v for c in cycles], axis=0),
        thrust=thrust.mean(axis=0),
        thrust_spread=thrust.std(axis=0, ddof=1) if len(with_thrust) > 1
        else np.zeros(thrust.shape[1]),
        count=len(cycles))


def average_predictions(predictions: Sequence[Prediction]) -> AveragePrediction:
    """Phase-average the model's predictions of cycles on their common grid.

    Raises:
        AnalysisError: no predictions, or predictions on different grids.
    """
    if not predictions:
        raise AnalysisError('no model prediction of a steady cycle to average')
    grid = _common_grid([p.phase for p in predictions], 'predictions')
    return AveragePrediction(
        phase=grid, ct0=np.mean([p.ct0 for p in predictions], axis=0),
        ctv=np.mean([p.ctv for p in predictions], axis=0),
        mean_ct0=float(np.mean([p.mean_ct0 for p in predictions])),
        mean_ctv=float(np.mean([p.mean_ctv for p in predictions])),
        count=len(predictions))
