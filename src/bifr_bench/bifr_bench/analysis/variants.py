"""The model variants beyond the paper, compared on a fixed-test bag (``bifr report --variants``).

The fixed test's steady cycles are phase-averaged and the load cell's response undone, as
for ``bifr fit``; ``bifr_model.variants.compare_variants`` fits every variant to that cycle
(R², residual RMS, AIC and BIC with k the fitted coefficients) and predicts, with each
fitted variant, the change (C̄_Tv − C̄_T0)/C̄_T0 for the phase-averaged Δv of the
oscillatory test. Here only the bag side and the table are added: the differences of the
criteria to the best variant and the standard uncertainty of each predicted change.
"""

from __future__ import annotations

import csv
import io
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from bifr_model.config import BenchModelConfig, read_section
from bifr_model.errors import BifrModelError
from bifr_model.mount import mount_mechanics
from bifr_model.prediction import predict_cycle
from bifr_model.variants import VARIANTS, VariantFit, VibrationCycle, compare_variants

from bifr_bench.analysis.averaging import average_cycles
from bifr_bench.analysis.bagdata import BagCycles
from bifr_bench.analysis.errors import AnalysisError
from bifr_bench.analysis.fitting import configured_load_cell, fixed_cycle
from bifr_bench.estimation.uncertainty import (
    configured_delta_v_uncertainty,
    correlated_standard_error,
)

#: Starts of each variant's multi-start fit (``compare_variants``' default; the shipped
#: coefficients are start 0, so one more start guards against a local minimum).
VARIANT_STARTS = 2


@dataclass(frozen=True)
class VariantRow:
    """One fitted variant of one robot.

    Attributes:
        result: the core's fit and criteria (``VariantFit``).
        delta_aic, delta_bic: AIC and BIC minus the lowest of the robot's variants.
        change_uncertainty: standard uncertainty (k = 1) of ``result.relative_change``: its
            scatter over the oscillatory test's cycles and the measured Δv's scale
            uncertainty (rod length, differentiator gain), 1; NaN without an oscillatory
            test. The fitted coefficients' own uncertainty is not in it.
        seconds: wall time of the variant's fit and predictions, s.
    """

    result: VariantFit
    delta_aic: float
    delta_bic: float
    change_uncertainty: float
    seconds: float


@dataclass(frozen=True)
class VariantComparison:
    """The variants of one robot, fitted to one fixed test.

    Attributes:
        robot_model: ``'A'`` or ``'B'``. fixed_bag: the fixed test. fixed_cycles: cycles
        averaged. load_cell_undone: the load cell's response was undone (the configuration
        has a ``sensors.load_cell`` section). oscillatory_bag: the test whose Δv the changes
        are predicted for (None: no change predicted). measured_change: that test's measured
        change against the fixed test, 1 (NaN: not measured at one frequency).
        rows: the variants, in the order of ``bifr_model.variants.VARIANTS``.
    """

    robot_model: str
    fixed_bag: Path
    fixed_cycles: int
    load_cell_undone: bool
    oscillatory_bag: Path | None
    measured_change: float
    rows: list[VariantRow]


def _change_uncertainty(config: BenchModelConfig, oscillatory: BagCycles,
                        vibration: VibrationCycle, change: float, source: Path) -> float:
    """u of the predicted change: cycle scatter ⊕ the Δv scale (rod length, gain)."""
    per_cycle = [predict_cycle(config, c.phase, c.flapping_angle, c.period,
                               c.delta_v).relative_change for c in oscillatory.cycles]
    statistical = correlated_standard_error(np.array(per_cycle))
    # u(Δv)/Δv from the terms of the sensor that gave Δv (the encoder's l·γ̇ on a rigid
    # mount, the markers on a compliant one), the same as the model node's modelled change
    # (experiments.results).
    delta_v_source = oscillatory.delta_v_source or (
        'markers' if mount_mechanics(config).compliant else 'encoder')
    gain = configured_delta_v_uncertainty(
        delta_v_source, config.bench.rod_length, read_section(source, 'uncertainty'),
        read_section(source, 'sensors').get('mocap', {}))
    scaled = predict_cycle(config, vibration.phase, vibration.flapping_angle,
                           vibration.period, (1.0 + gain) * np.asarray(vibration.delta_v))
    from_delta_v = abs(scaled.relative_change - change)
    return math.hypot(statistical, from_delta_v) if math.isfinite(statistical) \
        else from_delta_v


def compare_bag_variants(fixed_bag: Path, config: BenchModelConfig, source: Path,
                         oscillatory: BagCycles | None = None,
                         measured_change: float = math.nan,
                         names: Sequence[str] | None = None, starts: int = VARIANT_STARTS,
                         progress: Callable[[str], None] | None = None
                         ) -> VariantComparison:
    """Fit the variants to a fixed-test bag and predict their change for an oscillatory one.

    Args:
        fixed_bag: the fixed test. config: the robot's configuration (each variant's
            options are set on it; its coefficients are the first start). source: its
            file (``sensors.load_cell``, ``uncertainty``).
        oscillatory: the oscillatory test's steady cycles (None: no predicted change).
        measured_change: shown beside the predictions (NaN: none).
        names: variants (default all; those that change nothing for the robot are left out).
        starts: multi-start count of each fit. progress: called with a line per variant.

    Raises:
        AnalysisError: a bag that is not a fixed test of the robot, or a failed fit.
    """
    say = progress or (lambda line: None)
    load_cell = configured_load_cell(source)
    cycle = fixed_cycle(fixed_bag, config.robot.model, load_cell)
    average = cycle.average
    vibration = None
    if oscillatory is not None:
        moving = average_cycles(oscillatory.cycles)
        vibration = VibrationCycle(moving.phase, moving.flapping_angle, moving.period,
                                   moving.delta_v)
    fits: list[tuple[VariantFit, float, float]] = []
    for name in names or list(VARIANTS):
        start = time.perf_counter()
        try:
            found = compare_variants(config, average.phase, average.flapping_angle,
                                     cycle.thrust, average.period, names=[name],
                                     vibration=vibration, starts=starts)
            u = math.nan
            if (found and vibration is not None and oscillatory is not None
                    and found[0].relative_change is not None):
                u = _change_uncertainty(found[0].fit.config, oscillatory, vibration,
                                        float(found[0].relative_change), source)
        except BifrModelError as error:
            raise AnalysisError(f'{cycle.data.bag}: the fit of variant {name} failed: '
                                f'{error}') from error
        for result in found:        # empty: the variant changes nothing for this robot
            seconds = time.perf_counter() - start
            fits.append((result, u, seconds))
            say(f'  variant {name} of Model {config.robot.model}: R² = '
                f'{result.r_squared:.6f}, {result.fit.evaluations} model evaluations, '
                f'{seconds:.1f} s')
    best_aic = min(r.aic for r, _, _ in fits)
    best_bic = min(r.bic for r, _, _ in fits)
    rows = [VariantRow(r, r.aic - best_aic, r.bic - best_bic, u, s) for r, u, s in fits]
    return VariantComparison(config.robot.model, cycle.data.bag, average.count,
                             load_cell is not None,
                             None if oscillatory is None else oscillatory.bag,
                             measured_change, rows)


def _change(value: float | None, u: float) -> str:
    if value is None:
        return '—'
    return f'{100 * value:+.3f} %' if math.isnan(u) else f'{100 * value:+.3f} ± {100 * u:.3f} %'


def variants_markdown(comparisons: Sequence[VariantComparison]) -> str:
    """The variants of every robot as one Markdown table (RMS in mN, changes in %)."""
    lines = ['| model | variant | k | RMS residual (mN) | R² | AIC | ΔAIC | BIC | ΔBIC | '
             'predicted change | measured change |',
             '|---|---|---|---|---|---|---|---|---|---|---|']
    for comparison in comparisons:
        measured = '—' if math.isnan(comparison.measured_change) \
            else f'{100 * comparison.measured_change:+.2f} %'
        for row in comparison.rows:
            r = row.result
            lines.append(f'| {comparison.robot_model} | {r.name} | {r.parameters} | '
                         f'{1e3 * r.rms:.4f} | {r.r_squared:.6f} | {r.aic:.1f} | '
                         f'{row.delta_aic:.1f} | {r.bic:.1f} | {row.delta_bic:.1f} | '
                         f'{_change(r.relative_change, row.change_uncertainty)} | '
                         f'{measured} |')
    return '\n'.join(lines)


VARIANT_CSV_COLUMNS = ('robot_model', 'variant', 'parameters', 'rms_n', 'r_squared', 'aic',
                       'delta_aic', 'bic', 'delta_bic', 'predicted_change_percent',
                       'predicted_change_uncertainty_percent', 'measured_change_percent',
                       'model_evaluations', 'seconds', 'fixed_bag', 'fixed_cycles',
                       'load_cell_undone', 'oscillatory_bag')


def variants_csv(comparisons: Sequence[VariantComparison]) -> str:
    """The same as CSV, full precision (changes in %; empty cells where there is no value)."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator='\n')
    writer.writerow(VARIANT_CSV_COLUMNS)
    for c in comparisons:
        for row in c.rows:
            r = row.result
            change = math.nan if r.relative_change is None else 100 * r.relative_change
            values = (c.robot_model, r.name, r.parameters, r.rms, r.r_squared, r.aic,
                      row.delta_aic, r.bic, row.delta_bic, change,
                      100 * row.change_uncertainty, 100 * c.measured_change,
                      r.fit.evaluations, row.seconds, str(c.fixed_bag), c.fixed_cycles,
                      c.load_cell_undone, '' if c.oscillatory_bag is None
                      else str(c.oscillatory_bag))
            writer.writerow(['' if isinstance(v, float) and math.isnan(v) else
                             repr(v) if isinstance(v, float) else v for v in values])
    return out.getvalue()


#: What the report says above the variants table.
VARIANTS_NOTE = ('Model variants (bifr report --variants; docs/model.md, "Beyond the paper"): '
                 "each variant's options set on the robot's configuration, its coefficients "
                 "fitted to the fixed test's phase-averaged load-cell thrust (the load "
                 "cell's response undone, as bifr fit does), k the fitted coefficients; "
                 'AIC = n·ln(RSS/n) + 2k, BIC = n·ln(RSS/n) + k·ln n (lower is better), '
                 "Δ to the robot's best. Predicted change: (C̄_Tv − C̄_T0)/C̄_T0 of the "
                 "fitted variant for the oscillatory test's phase-averaged Δv and φ, ± its "
                 'scatter over the cycles and the Δv scale uncertainty (not the fitted '
                 "coefficients' uncertainty).")
