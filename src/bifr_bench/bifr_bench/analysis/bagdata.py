"""The steady flapping cycles and the model's predictions recorded in one bag.

Reads ``/estimator/cycles`` (bifr_msgs/CycleKinematics) and ``/model/prediction``
(bifr_msgs/CyclePrediction) — what the estimator and the model node published during the
test — into numpy arrays. Only steady cycles are kept, as in the estimator's means.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from bifr_bench.analysis.errors import AnalysisError
from bifr_bench.bag.errors import BagError
from bifr_bench.bag.records import decoded_messages, open_bag
from bifr_bench.topics import DIAGNOSTICS, ESTIMATOR_CYCLES, MODEL_PREDICTION, absolute

Array = NDArray[np.float64]

CYCLES_TOPIC = absolute(ESTIMATOR_CYCLES)
PREDICTION_TOPIC = absolute(MODEL_PREDICTION)
DIAGNOSTICS_TOPIC = DIAGNOSTICS


@dataclass(frozen=True)
class Cycle:
    """One steady flapping cycle on the estimator's phase grid.

    Attributes:
        index: the estimator's cycle_index.
        period: τ, s.
        phase: t/τ, shape (n,).
        flapping_angle: φ, rad, shape (n,).
        flapping_rate: φ̇, rad/s, shape (n,).
        delta_v: Δv, m/s, shape (n,) (zeros in the fixed test).
        thrust: load-cell thrust, N, shape (n,) (fixed test) or (0,) (oscillatory test).
    """

    index: int
    period: float
    phase: Array
    flapping_angle: Array
    flapping_rate: Array
    delta_v: Array
    thrust: Array


@dataclass(frozen=True)
class Prediction:
    """The model node's answer to one cycle.

    Attributes:
        index: cycle_index of the cycle it answers.
        phase: t/τ, shape (n,).
        ct0: C_T0(t/τ), 1. ctv: C_Tv(t/τ), 1.
        mean_ct0: C̄_T0, 1. mean_ctv: C̄_Tv, 1.
    """

    index: int
    phase: Array
    ct0: Array
    ctv: Array
    mean_ct0: float
    mean_ctv: float


@dataclass(frozen=True)
class BagCycles:
    """The steady cycles of one bag and the predictions for them.

    Attributes:
        bag: the bag.
        setup: ``'fixed'`` or ``'oscillatory'``.
        robot_model: ``'A'`` or ``'B'``.
        cycles: the steady cycles, in cycle order.
        predictions: the model's predictions of those cycles, by cycle index (may miss some).
        recorded_cycles: every cycle in the bag, steady or not.
        delta_v_source: the sensor that gave the cycles' Δv (``'encoder'`` or
            ``'markers'``), from the estimator's diagnostics; empty: not recorded.
    """

    bag: Path
    setup: str
    robot_model: str
    cycles: list[Cycle]
    predictions: dict[int, Prediction]
    recorded_cycles: int
    delta_v_source: str = ''

    @property
    def predicted_cycles(self) -> list[Prediction]:
        """The predictions of the steady cycles, in cycle order."""
        return [self.predictions[c.index] for c in self.cycles if c.index in self.predictions]


def _array(values: object) -> Array:
    return np.asarray(values, dtype=float)


def read_cycles(bag: Path | str) -> BagCycles:
    """Read the steady cycles and their predictions from a bag.

    Raises:
        AnalysisError: the bag cannot be read, holds no cycles, or none of them is steady.
    """
    bag = Path(bag)
    try:
        with open_bag(bag) as reader:
            topics = {c.topic for c in reader.connections}
        if CYCLES_TOPIC not in topics:
            raise AnalysisError(
                f'{bag} holds no {CYCLES_TOPIC}: it is not the recording of a test '
                '(record every topic during a test: bifr launch ... record:=true)')
        wanted = [CYCLES_TOPIC] + [t for t in (PREDICTION_TOPIC, DIAGNOSTICS_TOPIC)
                                   if t in topics]
        setups, models, cycles, predictions, recorded = set(), set(), [], {}, 0
        delta_v_source = ''
        for item in decoded_messages(bag, wanted):
            m = item.message
            if item.topic == DIAGNOSTICS_TOPIC:
                delta_v_source = next((v.value for s in m.status if s.name.endswith('estimator')
                                       for v in s.values if v.key == 'delta_v.source'),
                                      delta_v_source)
                continue
            if item.topic == PREDICTION_TOPIC:
                predictions[m.cycle_index] = Prediction(
                    m.cycle_index, _array(m.phase), _array(m.thrust_coefficient_no_vibration),
                    _array(m.thrust_coefficient_with_vibration),
                    m.mean_thrust_coefficient_no_vibration,
                    m.mean_thrust_coefficient_with_vibration)
                continue
            recorded += 1
            setups.add(m.setup)
            models.add(m.robot_model)
            if m.steady:
                cycles.append(Cycle(m.cycle_index, m.period, _array(m.phase),
                                    _array(m.flapping_angle), _array(m.flapping_rate),
                                    _array(m.delta_v), _array(m.thrust)))
    except BagError as error:
        raise AnalysisError(str(error)) from error
    if recorded == 0:
        raise AnalysisError(f'{bag} holds no flapping cycle on {CYCLES_TOPIC}: the recording '
                            'is empty or ended before the first cycle closed')
    if len(setups) != 1 or len(models) != 1:
        raise AnalysisError(f'{bag} mixes setups {sorted(setups)} and robot models '
                            f'{sorted(models)}: one bag must hold one test')
    if not cycles:
        raise AnalysisError(f'{bag}: none of its {recorded} cycles is steady (the bench never '
                            'settled, or the recording is too short); nothing to average')
    cycles.sort(key=lambda c: c.index)
    return BagCycles(bag, setups.pop(), models.pop(), cycles, predictions, recorded,
                     delta_v_source)
