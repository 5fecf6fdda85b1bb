"""The result of one recorded experiment, read back from its bag.

Every number comes from what the estimator and the model node published during the test
(``/estimator/mean_thrust``, ``/estimator/cycles``, ``/model/prediction``), so a result
read from a bag is exactly what was measured live.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bifr_bench.bag.reader import read_messages

RESULT_TOPICS = ('/estimator/mean_thrust', '/estimator/cycles', '/model/prediction')


class ResultError(ValueError):
    """A bag that holds no result: no estimator output, no steady cycle."""


@dataclass(frozen=True)
class ExperimentResult:
    """What one test measured.

    Attributes:
        bag: the bag it was read from.
        setup: ``'fixed'`` or ``'oscillatory'``.
        robot_model: ``'A'`` or ``'B'``.
        flapping_frequency: f, Hz, from the cycle periods.
        thrust: mean thrust T̄, N.
        thrust_standard_error: N, across cycles.
        thrust_coefficient: C̄_T, 1.
        thrust_coefficient_standard_error: 1.
        cycle_count: steady cycles in the means.
        mean_pendulum_angle: γ₀, rad (0 in the fixed test).
        model_mean_ct0: the model's C̄_T0 over the steady cycles (NaN without predictions).
        model_mean_ctv: the model's C̄_Tv over the same cycles.
        model_relative_change: (C̄_Tv − C̄_T0)/C̄_T0 over those cycles, 1.
        predicted_cycles: steady cycles with a model prediction.
    """

    bag: Path
    setup: str
    robot_model: str
    flapping_frequency: float
    thrust: float
    thrust_standard_error: float
    thrust_coefficient: float
    thrust_coefficient_standard_error: float
    cycle_count: int
    mean_pendulum_angle: float
    model_mean_ct0: float
    model_mean_ctv: float
    model_relative_change: float
    predicted_cycles: int


def read_result(bag: Path | str, steady_cycles: int | None = None) -> ExperimentResult:
    """Read the result of the test recorded in ``bag``.

    Args:
        bag: the bag.
        steady_cycles: take the running mean over this many steady cycles (the test's
            target); None: the last mean recorded.

    Raises:
        ResultError: the bag holds no running mean over steady cycles.
        BagError: the bag cannot be read.
    """
    bag = Path(bag)
    means, steady, predictions = [], set(), {}
    for item in read_messages(bag, RESULT_TOPICS, skip_missing=True):
        if item.topic == '/estimator/mean_thrust':
            means.append(item.message)
        elif item.topic == '/estimator/cycles' and item.message.steady:
            steady.add(item.message.cycle_index)
        elif item.topic == '/model/prediction':
            predictions[item.message.cycle_index] = item.message
    if not means:
        raise ResultError(f'{bag} holds no /estimator/mean_thrust: no steady flapping cycle '
                          'was measured (too short a recording, or the robot never settled)')
    last = means[-1]
    if steady_cycles is not None:
        last = next((m for m in means if m.cycle_count >= steady_cycles), last)
    used = [predictions[k] for k in sorted(steady) if k in predictions
            and k <= last.last_cycle_index]
    ct0 = float(np.mean([p.mean_thrust_coefficient_no_vibration for p in used])) \
        if used else math.nan
    ctv = float(np.mean([p.mean_thrust_coefficient_with_vibration for p in used])) \
        if used else math.nan
    return ExperimentResult(
        bag=bag, setup=last.setup, robot_model=last.robot_model,
        flapping_frequency=last.flapping_frequency, thrust=last.thrust,
        thrust_standard_error=last.thrust_standard_error,
        thrust_coefficient=last.thrust_coefficient,
        thrust_coefficient_standard_error=last.thrust_coefficient_standard_error,
        cycle_count=last.cycle_count, mean_pendulum_angle=last.mean_pendulum_angle,
        model_mean_ct0=ct0, model_mean_ctv=ctv,
        model_relative_change=(ctv - ct0) / ct0 if used else math.nan,
        predicted_cycles=len(used))


@dataclass(frozen=True)
class ModelComparison:
    """One row of the paper's table: a robot's fixed and oscillatory tests side by side."""

    robot_model: str
    fixed: ExperimentResult
    oscillatory: ExperimentResult

    @property
    def measured_change(self) -> float:
        """(C̄_T oscillatory − C̄_T fixed)/C̄_T fixed, 1: the effect of the vibration measured."""
        return (self.oscillatory.thrust_coefficient - self.fixed.thrust_coefficient) \
            / self.fixed.thrust_coefficient

    @property
    def modelled_change(self) -> float:
        """(C̄_Tv − C̄_T0)/C̄_T0 of the model on the oscillatory test's cycles, 1."""
        return self.oscillatory.model_relative_change


def results_table(rows: list[ModelComparison]) -> str:
    """The paper's table as Markdown: per model, C̄_T of both tests and both changes."""
    lines = ['| model | f (Hz) | C̄_T fixed | C̄_T oscillatory | measured change | '
             'model-predicted change | steady cycles (fixed / osc.) |',
             '|---|---|---|---|---|---|---|']
    for row in rows:
        f, o = row.fixed, row.oscillatory
        lines.append(
            f'| {row.robot_model} | {o.flapping_frequency:.2f} | '
            f'{f.thrust_coefficient:.5f} ± {f.thrust_coefficient_standard_error:.5f} | '
            f'{o.thrust_coefficient:.5f} ± {o.thrust_coefficient_standard_error:.5f} | '
            f'{100 * row.measured_change:+.2f} % | {100 * row.modelled_change:+.3f} % | '
            f'{f.cycle_count} / {o.cycle_count} |')
    return '\n'.join(lines)
