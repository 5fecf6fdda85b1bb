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
        measured_change_uncertainty, modelled_change_uncertainty: standard uncertainties
            (k = 1), 1 (the shared geometry cancels in the measured one).
    """

    robot_model: str
    frequency: float
    fixed: ExperimentResult | None
    oscillatory: ExperimentResult
    measured_change: float
    modelled_change: float
    measured_change_uncertainty: float = math.nan
    modelled_change_uncertainty: float = math.nan

    @property
    def normalized_difference(self) -> float:
        """(measured − modelled change) in units of its standard uncertainty."""
        return ((self.measured_change - self.modelled_change)
                / math.hypot(self.measured_change_uncertainty, self.modelled_change_uncertainty))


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
            u_measured = comparison.measured_change_uncertainty
        else:
            measured, modelled = math.nan, osc.model_relative_change
            u_measured = math.nan
        rows.append(ChangeRow(group.robot_model, osc.flapping_frequency, group.fixed, osc,
                              measured, modelled, u_measured,
                              osc.model_relative_change_uncertainty))
    return rows


def _percent(value: float, digits: int, u: float = math.nan) -> str:
    if math.isnan(value):
        return '—'
    return (f'{100 * value:+.{digits}f} %' if math.isnan(u)
            else f'{100 * value:+.{digits}f} ± {100 * u:.{digits}f} %')


def _mean(result: ExperimentResult | None) -> str:
    if result is None:
        return '—'
    return f'{result.thrust_coefficient:.5f} ± {result.thrust_coefficient_uncertainty:.5f}'


def markdown_table(rows: Sequence[ChangeRow]) -> str:
    """The table as Markdown (changes in %)."""
    lines = ['| model | f (Hz) | C̄_T fixed | C̄_T oscillatory | measured change | '
             'model C̄_T0 (configured) | model C̄_T0 | model C̄_Tv | modelled change | '
             'difference / u | steady cycles (fixed / osc.) |',
             '|---|---|---|---|---|---|---|---|---|---|---|']
    for row in rows:
        osc = row.oscillatory
        cycles = f'{row.fixed.cycle_count if row.fixed else "—"} / {osc.cycle_count}'
        difference = row.normalized_difference
        lines.append(f'| {row.robot_model} | {row.frequency:.2f} | {_mean(row.fixed)} | '
                     f'{_mean(osc)} | '
                     f'{_percent(row.measured_change, 2, row.measured_change_uncertainty)} | '
                     f'{osc.model_configured_ct0:.5f} | '
                     f'{osc.model_mean_ct0:.5f} | {osc.model_mean_ctv:.5f} | '
                     f'{_percent(row.modelled_change, 3, row.modelled_change_uncertainty)} | '
                     f'{"—" if math.isnan(difference) else f"{difference:+.1f}"} | {cycles} |')
    return '\n'.join(lines)


#: What the report says under the change table.
CHANGE_TABLE_NOTE = ('± : combined standard uncertainty (k = 1; docs/estimator.md); the '
                     "C̄_T's include the geometry (ρ, R, Φ, S), which the changes share and "
                     'cancel. Difference / u: (measured − modelled change) in units of its '
                     'standard uncertainty. Model C̄_T0 (configured): the model for the '
                     'configured kinematics at the measured f, to compare with the fixed '
                     "test's C̄_T.")


def budget_table(results: Sequence[ExperimentResult]) -> str:
    """Every test's T̄ with its uncertainty budget, the load cell's zeros and the seed."""
    names = sorted({name for r in results for name, _ in r.budget})
    lines = ['| test | f (Hz) | T̄ (mN) | u_c (mN) | statistical (mN) | '
             + ' | '.join(f'{n} (mN)' for n in names)
             + ' | drift rate (N/s) | drift correction (mN) | seed |',
             '|' + '---|' * (8 + len(names))]
    for r in sorted(results, key=lambda r: (r.robot_model, r.flapping_frequency, r.setup)):
        terms = dict(r.budget)
        cells = ['—' if n not in terms else f'{1e3 * terms[n]:.4f}' for n in names]
        drift = (f'{r.drift_rate:.2e}' if r.drift_corrected else '— (one zero)') \
            if r.setup == 'fixed' else '—'
        correction = f'{1e3 * r.drift_correction:.4f}' if math.isfinite(r.drift_correction) \
            else '—'
        lines.append(f'| {r.setup} {r.robot_model} | {r.flapping_frequency:.2f} | '
                     f'{1e3 * r.thrust:.4f} | {1e3 * r.thrust_uncertainty:.4f} | '
                     f'{1e3 * r.thrust_statistical_uncertainty:.4f} | ' + ' | '.join(cells)
                     + f' | {drift} | {correction} | {r.seed} |')
    return '\n'.join(lines)


CSV_COLUMNS = ('robot_model', 'frequency_hz', 'ct_fixed', 'ct_fixed_standard_error',
               'ct_oscillatory', 'ct_oscillatory_standard_error', 'measured_change_percent',
               'model_mean_ct0', 'model_mean_ctv', 'modelled_change_percent',
               'fixed_cycles', 'oscillatory_cycles', 'predicted_cycles', 'fixed_bag',
               'oscillatory_bag', 'ct_fixed_uncertainty', 'ct_oscillatory_uncertainty',
               'measured_change_uncertainty_percent', 'modelled_change_uncertainty_percent',
               'model_configured_ct0')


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
                  str(osc.bag), fixed.thrust_coefficient_uncertainty if fixed else nan,
                  osc.thrust_coefficient_uncertainty, 100 * row.measured_change_uncertainty,
                  100 * row.modelled_change_uncertainty, osc.model_configured_ct0)
        writer.writerow(['' if isinstance(v, float) and math.isnan(v) else
                         repr(v) if isinstance(v, float) else v for v in values])
    return out.getvalue()
