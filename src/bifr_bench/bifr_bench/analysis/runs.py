"""The bags of a report as runs, grouped by robot model and flapping frequency.

Each bag is one test; its result is what the estimator and the model node recorded
(``bifr_bench.experiments.results.read_result``). Tests of one robot whose measured
frequencies lie within a relative tolerance of each other are one frequency group, so a
fixed and an oscillatory test at "6 Hz" (6.0005 and 6.0003 Hz measured) are compared.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bifr_bench.analysis.errors import AnalysisError
from bifr_bench.bag.errors import BagError
from bifr_bench.experiments.results import ExperimentResult, ResultError, read_result

FREQUENCY_TOLERANCE = 0.02  # relative: tests within 2 % of f are at the same frequency


@dataclass(frozen=True)
class FrequencyGroup:
    """The tests of one robot at one flapping frequency.

    Attributes:
        robot_model: ``'A'`` or ``'B'``.
        frequency: the mean measured f of the group's tests, Hz.
        fixed: the fixed test (None if the set has none at this frequency).
        oscillatory: the oscillatory test (None if none).
    """

    robot_model: str
    frequency: float
    fixed: ExperimentResult | None
    oscillatory: ExperimentResult | None


def read_runs(bags: Iterable[Path | str], steady_cycles: int | None = None
              ) -> list[ExperimentResult]:
    """The result of every bag.

    Args:
        bags: the bags, one test each.
        steady_cycles: take each test's running mean over this many steady cycles (as the
            series' results table); None: the last mean recorded.

    Raises:
        AnalysisError: a bag that cannot be read or holds no result (the message names it).
    """
    results = []
    for bag in bags:
        try:
            results.append(read_result(bag, steady_cycles))
        except (BagError, ResultError) as error:
            raise AnalysisError(str(error)) from error
    if not results:
        raise AnalysisError('no bag given')
    return results


def _cluster(frequencies: Sequence[float], tolerance: float) -> list[list[int]]:
    order = sorted(range(len(frequencies)), key=lambda i: frequencies[i])
    clusters: list[list[int]] = []
    for i in order:
        # Against the cluster's lowest member, so that a chain of close tests cannot
        # stretch one cluster over frequencies further apart than the tolerance.
        if clusters and frequencies[i] - frequencies[clusters[-1][0]] \
                <= tolerance * frequencies[i]:
            clusters[-1].append(i)
        else:
            clusters.append([i])
    return clusters


def group_runs(results: Sequence[ExperimentResult],
               tolerance: float = FREQUENCY_TOLERANCE) -> list[FrequencyGroup]:
    """Group tests by robot and frequency, in model then frequency order.

    Raises:
        AnalysisError: two bags of the same test (robot, setup, frequency).
    """
    groups = []
    for model in sorted({r.robot_model for r in results}):
        mine = [r for r in results if r.robot_model == model]
        for cluster in _cluster([r.flapping_frequency for r in mine], tolerance):
            members = [mine[i] for i in cluster]
            by_setup: dict[str, ExperimentResult] = {}
            for result in members:
                if result.setup in by_setup:
                    raise AnalysisError(
                        f'two bags of the {result.setup} test of Model {model} at '
                        f'{result.flapping_frequency:.2f} Hz: {by_setup[result.setup].bag} '
                        f'and {result.bag}; give one of them')
                by_setup[result.setup] = result
            groups.append(FrequencyGroup(
                model, float(np.mean([r.flapping_frequency for r in members])),
                by_setup.get('fixed'), by_setup.get('oscillatory')))
    return groups


def pick_group(groups: Sequence[FrequencyGroup], robot_model: str, frequency: float | None,
               setup: str) -> FrequencyGroup | None:
    """The group of ``robot_model`` with a ``setup`` test nearest ``frequency``.

    Args:
        frequency: f, Hz; None: the paper's 6 Hz, else the nearest available.

    Raises:
        AnalysisError: ``frequency`` given and no such test within the tolerance.
    """
    mine = [g for g in groups if g.robot_model == robot_model and getattr(g, setup)]
    if not mine:
        return None
    target = 6.0 if frequency is None else frequency
    best = min(mine, key=lambda g: abs(g.frequency - target))
    if frequency is not None and abs(best.frequency - frequency) > FREQUENCY_TOLERANCE * frequency:
        raise AnalysisError(f'no {setup} test of Model {robot_model} at {frequency:g} Hz (it '
                            'has: ' + ', '.join(f'{g.frequency:.2f} Hz' for g in mine) + ')')
    return best
