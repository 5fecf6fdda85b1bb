"""The result of one recorded experiment, read back from its bag.

Every number comes from what the estimator and the model node published during the test
(``/estimator/mean_thrust``, ``/estimator/cycles``, ``/model/prediction``), so a result
read from a bag is exactly what was measured live. Two figures are computed here from the
robot's configuration: the uncertainty of the model-predicted change from the measured Δv's
(the model re-run on the same cycles with Δv scaled by 1 + u(Δv)/Δv), and the model's
C̄_T0 for the configured kinematics at the measured frequency.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from bifr_model.errors import BifrModelError
from bifr_model.prediction import predict_cycle

from bifr_bench.bag.records import decoded_messages
from bifr_bench.estimation.uncertainty import (
    configured_delta_v_uncertainty,
    correlated_standard_error,
    relative_change_uncertainty,
)
from bifr_bench.topics import (
    DIAGNOSTICS,
    ESTIMATOR_CYCLES,
    ESTIMATOR_MEAN_THRUST,
    MODEL_PREDICTION,
    absolute,
)

RESULT_TOPICS = tuple(absolute(topic) for topic in (ESTIMATOR_MEAN_THRUST, ESTIMATOR_CYCLES,
                                                     MODEL_PREDICTION))
_MEAN_THRUST, _CYCLES, _PREDICTION = RESULT_TOPICS
_NAN = math.nan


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
        thrust_uncertainty: u_c(T̄), N (k = 1).
        thrust_statistical_uncertainty: N, its statistical part.
        thrust_coefficient_uncertainty: u_c(C̄_T), 1.
        thrust_coefficient_statistical_uncertainty: 1.
        flapping_frequency_uncertainty: u(f), Hz.
        budget: (term, N) pairs of T̄'s budget.
        first_cycle_index, last_cycle_index: the cycles of the mean.
        gap_restarts: restarts of the mean after a gap (it never spans one).
        drift_corrected: fixed test: both zeros read, the drift corrected.
        zero_before, zero_after: N, the zeros' residuals (NaN: not read).
        drift_rate: N/s; drift_correction: N, subtracted from the mean force.
        model_relative_change_uncertainty: u of ``model_relative_change``: its statistical
            part across cycles and the measured Δv's (NaN without a configuration).
        model_configured_ct0: the model's C̄_T0 for the configured kinematics at the
            measured frequency (comparable with the fixed test's C̄_T; NaN without one).
        seed: the noise seed of the run (-1: not known).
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
    thrust_uncertainty: float = _NAN
    thrust_statistical_uncertainty: float = _NAN
    thrust_coefficient_uncertainty: float = _NAN
    thrust_coefficient_statistical_uncertainty: float = _NAN
    flapping_frequency_uncertainty: float = _NAN
    budget: tuple[tuple[str, float], ...] = ()
    first_cycle_index: int = -1
    last_cycle_index: int = -1
    gap_restarts: int = 0
    drift_corrected: bool = False
    zero_before: float = _NAN
    zero_after: float = _NAN
    drift_rate: float = _NAN
    drift_correction: float = _NAN
    model_relative_change_uncertainty: float = _NAN
    model_configured_ct0: float = _NAN
    seed: int = -1


def read_result(bag: Path | str, steady_cycles: int | None = None, seed: int | None = None,
                config_file: Path | str | None = None) -> ExperimentResult:
    """Read the result of the test recorded in ``bag``.

    Args:
        bag: the bag.
        steady_cycles: take the running mean over this many steady cycles (the test's
            target); None: the last mean recorded. A drift-corrected mean (the fixed test's
            tare protocol completed) is taken when there is one.
        seed: the run's noise seed (None: from the sensors' diagnostics in the bag).
        config_file: the robot's configuration (None: the installed one of the robot),
            for the predicted change's uncertainty and the configured C̄_T0.

    Raises:
        ResultError: the bag holds no running mean over steady cycles.
        BagError: the bag cannot be read.
    """
    bag = Path(bag)
    means: list[Any] = []
    cycles: dict[int, Any] = {}
    predictions: dict[int, Any] = {}
    seeds: list[int] = []
    delta_v_source = ''   # the estimator's, from its diagnostics (bags before it: '')
    for item in decoded_messages(bag, [*RESULT_TOPICS, DIAGNOSTICS], skip_missing=True):
        if item.topic == _MEAN_THRUST:
            means.append(item.message)
        elif item.topic == _CYCLES and item.message.steady:
            cycles[item.message.cycle_index] = item.message
        elif item.topic == _PREDICTION:
            predictions[item.message.cycle_index] = item.message
        elif item.topic == DIAGNOSTICS:
            for status in item.message.status:
                for v in status.values:
                    if v.key == 'seed' and v.value.isdigit() and not seeds:
                        seeds.append(int(v.value))
                    elif v.key == 'delta_v.source' and status.name.endswith('estimator'):
                        delta_v_source = v.value
    if not means:
        raise ResultError(f'{bag} holds no {_MEAN_THRUST}: no steady flapping cycle '
                          'was measured (too short a recording, or the robot never settled)')
    last = means[-1]
    if steady_cycles is not None:
        last = next((m for m in means if m.cycle_count >= steady_cycles), last)
    corrected = [m for m in means if getattr(m, 'drift_corrected', False)]
    if corrected:
        last = corrected[-1]
    first_index = int(getattr(last, 'first_cycle_index', 0))
    indices = [k for k in sorted(cycles) if first_index <= k <= last.last_cycle_index]
    used = [predictions[k] for k in indices if k in predictions]
    ct0 = float(np.mean([p.mean_thrust_coefficient_no_vibration for p in used])) \
        if used else math.nan
    ctv = float(np.mean([p.mean_thrust_coefficient_with_vibration for p in used])) \
        if used else math.nan
    change_u, configured_ct0 = _model_figures(
        last.robot_model, config_file, last.flapping_frequency, [cycles[k] for k in indices
                                                                  if k in predictions], used,
        delta_v_source)
    return ExperimentResult(
        bag=bag, setup=last.setup, robot_model=last.robot_model,
        flapping_frequency=last.flapping_frequency, thrust=last.thrust,
        thrust_standard_error=last.thrust_standard_error,
        thrust_coefficient=last.thrust_coefficient,
        thrust_coefficient_standard_error=last.thrust_coefficient_standard_error,
        cycle_count=last.cycle_count, mean_pendulum_angle=last.mean_pendulum_angle,
        model_mean_ct0=ct0, model_mean_ctv=ctv,
        model_relative_change=(ctv - ct0) / ct0 if used else math.nan,
        predicted_cycles=len(used),
        thrust_uncertainty=getattr(last, 'thrust_uncertainty', _NAN),
        thrust_statistical_uncertainty=getattr(last, 'thrust_statistical_uncertainty', _NAN),
        thrust_coefficient_uncertainty=getattr(last, 'thrust_coefficient_uncertainty', _NAN),
        thrust_coefficient_statistical_uncertainty=getattr(
            last, 'thrust_coefficient_statistical_uncertainty', _NAN),
        flapping_frequency_uncertainty=getattr(last, 'flapping_frequency_uncertainty', _NAN),
        budget=tuple(zip(getattr(last, 'budget_terms', ()),
                         (float(v) for v in getattr(last, 'budget_values', ())), strict=True)),
        first_cycle_index=first_index, last_cycle_index=last.last_cycle_index,
        gap_restarts=int(getattr(last, 'gap_restarts', 0)),
        drift_corrected=bool(getattr(last, 'drift_corrected', False)),
        zero_before=getattr(last, 'zero_before', _NAN),
        zero_after=getattr(last, 'zero_after', _NAN),
        drift_rate=getattr(last, 'drift_rate', _NAN),
        drift_correction=getattr(last, 'drift_correction', _NAN),
        model_relative_change_uncertainty=change_u, model_configured_ct0=configured_ct0,
        seed=seed if seed is not None else (seeds[0] if seeds else -1))


def _model_figures(robot_model: str, config_file: Path | str | None, frequency: float,
                   cycles: list[Any], predictions: list[Any], delta_v_source: str = ''
                   ) -> tuple[float, float]:
    """(u of the predicted change, configured C̄_T0); NaN where they cannot be computed.

    ``delta_v_source``: the sensor that gave the cycles' Δv, as the estimator published it
    (its diagnostics' ``delta_v.source``); empty: the configuration's mount decides
    (compliant: the markers), as the estimator would with that file.
    """
    try:
        from bifr_model.mount import mount_mechanics
        from bifr_model.prediction import model_cycle

        from bifr_bench.config import bench_config_path, load_model_config, node_section

        path = Path(config_file) if config_file else bench_config_path(robot_model)
        config = load_model_config(path)
        configured = float(model_cycle(config, frequency=frequency).mean_ct0) \
            if math.isfinite(frequency) else math.nan
    except Exception:   # no installed configuration (a bag read elsewhere): no figures
        return math.nan, math.nan
    if not predictions:
        return math.nan, configured
    ct0 = float(np.mean([p.mean_thrust_coefficient_no_vibration for p in predictions]))
    ctv = float(np.mean([p.mean_thrust_coefficient_with_vibration for p in predictions]))
    per_cycle = np.array([p.mean_thrust_coefficient_with_vibration
                          - p.mean_thrust_coefficient_no_vibration for p in predictions]) / ct0
    statistical = correlated_standard_error(per_cycle)
    # u(Δv)/Δv from the terms of the sensor that gave Δv: the encoder (l·γ̇) or the markers.
    source = delta_v_source or ('markers' if mount_mechanics(config).compliant else 'encoder')
    try:
        gain = configured_delta_v_uncertainty(source, config.bench.rod_length,
                                              node_section(path, 'uncertainty'),
                                              node_section(path, 'sensors', 'mocap'))
    except ValueError:   # a source this code does not know: no u rather than a wrong one
        return math.nan, configured
    scaled = []
    for cycle in cycles:
        # The model node's computation (bifr_bench.ros.model_io.prediction_message) on the
        # cycle with its Δv scaled by 1 + u.
        delta_v = (1.0 + gain) * np.asarray(cycle.delta_v, dtype=float)
        try:
            scaled.append(predict_cycle(config, np.asarray(cycle.phase, dtype=float),
                                        np.asarray(cycle.flapping_angle, dtype=float),
                                        cycle.period, delta_v if delta_v.size else None,
                                        max_harmonic=10))
        except BifrModelError:
            return math.nan, configured
    ct0_s = float(np.mean([p.mean_ct0 for p in scaled]))
    ctv_s = float(np.mean([p.mean_ctv for p in scaled]))
    from_delta_v = abs((ctv_s - ct0_s) / ct0_s - (ctv - ct0) / ct0)
    return (math.hypot(statistical, from_delta_v) if math.isfinite(statistical)
            else from_delta_v), configured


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

    @property
    def measured_change_uncertainty(self) -> float:
        """u of the measured change, 1: T̄ and f of both tests; the geometry cancels."""
        f, o = self.fixed, self.oscillatory
        return relative_change_uncertainty(self.measured_change, [
            o.thrust_uncertainty / o.thrust, f.thrust_uncertainty / f.thrust,
            2 * o.flapping_frequency_uncertainty / o.flapping_frequency,
            2 * f.flapping_frequency_uncertainty / f.flapping_frequency])

    @property
    def modelled_change_uncertainty(self) -> float:
        """u of the model-predicted change, 1 (from the measured Δv's)."""
        return self.oscillatory.model_relative_change_uncertainty

    @property
    def difference(self) -> float:
        """Measured − predicted change, 1."""
        return self.measured_change - self.modelled_change

    @property
    def difference_uncertainty(self) -> float:
        """u of the difference, 1 (the two are independent: T̄ from γ₀, the model from γ̇)."""
        return math.hypot(self.measured_change_uncertainty, self.modelled_change_uncertainty)


def _pm(result: ExperimentResult) -> str:
    """C̄_T ± u_c (statistical part), 5 decimals."""
    return (f'{result.thrust_coefficient:.5f} ± {result.thrust_coefficient_uncertainty:.5f} '
            f'(stat. {result.thrust_coefficient_statistical_uncertainty:.5f})')


def results_table(rows: list[ModelComparison]) -> str:
    """The paper's table as Markdown: per model, C̄_T of both tests and both changes, each
    with its standard uncertainty (k = 1), and their difference in units of its u."""
    lines = ['| model | f (Hz) | C̄_T fixed | C̄_T oscillatory | model C̄_T0 (configured) | '
             'measured change | model-predicted change | difference / u | '
             'steady cycles (fixed / osc.) | seeds |',
             '|---|---|---|---|---|---|---|---|---|---|']
    for row in rows:
        f, o = row.fixed, row.oscillatory
        gaps = ' (after a gap)' if f.gap_restarts or o.gap_restarts else ''
        lines.append(
            f'| {row.robot_model} | {o.flapping_frequency:.2f} | '
            f'{_pm(f)} | {_pm(o)} | '
            f'{f.model_configured_ct0:.5f} | '
            f'{100 * row.measured_change:+.2f} ± {100 * row.measured_change_uncertainty:.2f} % | '
            f'{100 * row.modelled_change:+.3f} ± {100 * row.modelled_change_uncertainty:.3f} % | '
            f'{row.difference / row.difference_uncertainty:+.1f} | '
            f'{f.cycle_count} / {o.cycle_count}{gaps} | {f.seed} / {o.seed} |')
    lines.append('')
    lines.append("± : combined standard uncertainty (k = 1, docs/estimator.md). C̄_T's "
                 'includes the geometry (ρ, R, Φ, S), which both changes share and cancel; '
                 'difference / u: (measured − predicted change) in units of its u.')
    return '\n'.join(lines)
