"""The paper's change table: (C̄_Tv − C̄_T0)/C̄_T0 in %, measured and modelled, per robot.

Measured: the oscillatory test's C̄_T against the fixed test's at the same frequency
(``ModelComparison.measured_change``). Modelled: the model node's C̄_Tv against C̄_T0 on the
oscillatory test's steady cycles (``ModelComparison.modelled_change``).
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from dataclasses import dataclass

from bifr_bench.analysis.runs import FrequencyGroup
from bifr_bench.experiments.results import ExperimentResult, ModelComparison


@dataclass(frozen=True)
class ChangeRow:
    """One row: a robot at one frequency.

    Attributes:
        robot_model: ``'A'`` or ``'B'``. frequency: f of the oscillatory test, Hz.
        fixed: the fixed test (None: no measured change). oscillatory: the oscillatory test.
        measured_change: (C̄_T osc − C̄_T fixed)/C̄_T fixed, 1 (NaN without a fixed test).
        modelled_change: (C̄_Tv − C̄_T0)/C̄_T0 of the model on the oscillatory cycles, 1.
    """

    robot_model: str
    frequency: float
    fixed: ExperimentResult | None
    oscillatory: ExperimentResult
    measured_change: float
    modelled_change: float


def change_rows(groups: Sequence[FrequencyGroup]) -> list[ChangeRow]:
    """A row for every group with an oscillatory test."""
    rows = []
    for group in groups:
        osc = group.oscillatory
        if osc is None:
            continue
        if group.fixed is not None:
            comparison = ModelComparison(group.robot_model, group.fixed, osc)
            measured, modelled = comparison.measured_change, comparison.modelled_change
        else:
            measured, modelled = math.nan, osc.model_relative_change
        rows.append(ChangeRow(group.robot_model, osc.flapping_frequency, group.fixed, osc,
                              measured, modelled))
    return rows


def _percent(value: float, digits: int) -> str:
    return '—' if math.isnan(value) else f'{100 * value:+.{digits}f} %'


def _mean(result: ExperimentResult | None) -> str:
    if result is None:
        return '—'
    return f'{result.thrust_coefficient:.5f} ± {result.thrust_coefficient_standard_error:.5f}'


def markdown_table(rows: Sequence[ChangeRow]) -> str:
    """The table as Markdown (changes in %)."""
    lines = ['| model | f (Hz) | C̄_T fixed | C̄_T oscillatory | measured change | '
             'model C̄_T0 | model C̄_Tv | modelled change | steady cycles (fixed / osc.) |',
             '|---|---|---|---|---|---|---|---|---|']
    for row in rows:
        osc = row.oscillatory
        cycles = f'{row.fixed.cycle_count if row.fixed else "—"} / {osc.cycle_count}'
        lines.append(f'| {row.robot_model} | {row.frequency:.2f} | {_mean(row.fixed)} | '
                     f'{_mean(osc)} | {_percent(row.measured_change, 2)} | '
                     f'{osc.model_mean_ct0:.5f} | {osc.model_mean_ctv:.5f} | '
                     f'{_percent(row.modelled_change, 3)} | {cycles} |')
    return '\n'.join(lines)


CSV_COLUMNS = ('robot_model', 'frequency_hz', 'ct_fixed', 'ct_fixed_standard_error',
               'ct_oscillatory', 'ct_oscillatory_standard_error', 'measured_change_percent',
               'model_mean_ct0', 'model_mean_ctv', 'modelled_change_percent',
               'fixed_cycles', 'oscillatory_cycles', 'predicted_cycles', 'fixed_bag',
               'oscillatory_bag')


def csv_table(rows: Sequence[ChangeRow]) -> str:
    """The table as CSV, full precision (changes in %; empty cells where there is no value)."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator='\n')
    writer.writerow(CSV_COLUMNS)
    nan = math.nan
    for row in rows:
        fixed, osc = row.fixed, row.oscillatory
        values = (row.robot_model, row.frequency,
                  fixed.thrust_coefficient if fixed else nan,
                  fixed.thrust_coefficient_standard_error if fixed else nan,
                  osc.thrust_coefficient, osc.thrust_coefficient_standard_error,
                  100 * row.measured_change, osc.model_mean_ct0, osc.model_mean_ctv,
                  100 * row.modelled_change, fixed.cycle_count if fixed else '',
                  osc.cycle_count, osc.predicted_cycles, str(fixed.bag) if fixed else '',
                  str(osc.bag))
        writer.writerow(['' if isinstance(v, float) and math.isnan(v) else
                         repr(v) if isinstance(v, float) else v for v in values])
    return out.getvalue()
