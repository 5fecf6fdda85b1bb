"""The results table: both changes with their uncertainty, and their difference in its units."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import pytest

from bifr_bench.experiments.results import ExperimentResult, ModelComparison, results_table


def result(setup: str, thrust: float, u: float, coefficient_scale: float = 1.0,
           change: float = math.nan, change_u: float = math.nan) -> ExperimentResult:
    """A test's result: C_T = T·scale/f² at 6 Hz (the normalization ∝ f²)."""
    frequency = 6.0
    coefficient = coefficient_scale * thrust / frequency ** 2
    return ExperimentResult(
        bag=Path(setup), setup=setup, robot_model='A', flapping_frequency=frequency,
        thrust=thrust, thrust_standard_error=u, thrust_coefficient=coefficient,
        thrust_coefficient_standard_error=coefficient * u / thrust, cycle_count=30,
        mean_pendulum_angle=0.3, model_mean_ct0=0.03, model_mean_ctv=0.03 * (1 + change),
        model_relative_change=change, predicted_cycles=30, thrust_uncertainty=u,
        thrust_statistical_uncertainty=u / 2,
        thrust_coefficient_uncertainty=coefficient * math.hypot(u / thrust, 0.034),
        thrust_coefficient_statistical_uncertainty=coefficient * u / thrust / 2,
        flapping_frequency_uncertainty=1e-4, model_relative_change_uncertainty=change_u,
        model_configured_ct0=0.0295, seed=7)


def test_measured_change_uncertainty_and_the_shared_geometry() -> None:
    fixed = result('fixed', 0.0198, 8e-6)
    oscillatory = result('oscillatory', 0.0199, 4.7e-5, change=6e-4, change_u=2e-5)
    row = ModelComparison('A', fixed, oscillatory)
    expected = (0.0199 / 0.0198) * math.sqrt((4.7e-5 / 0.0199) ** 2 + (8e-6 / 0.0198) ** 2
                                              + 2 * (2e-4 / 6.0) ** 2)
    assert row.measured_change == pytest.approx(0.0199 / 0.0198 - 1)
    assert row.measured_change_uncertainty == pytest.approx(expected)
    # A common factor of the normalization (ρ, R, Φ, S) changes neither the change nor its u.
    scaled = ModelComparison('A', replace(fixed,
                                          thrust_coefficient=1.07 * fixed.thrust_coefficient),
                             replace(oscillatory,
                                     thrust_coefficient=1.07 * oscillatory.thrust_coefficient))
    assert scaled.measured_change == pytest.approx(row.measured_change, rel=1e-9)
    assert scaled.measured_change_uncertainty == pytest.approx(row.measured_change_uncertainty,
                                                               rel=1e-12)
    assert row.difference_uncertainty == pytest.approx(math.hypot(expected, 2e-5))
    table = results_table([row])
    assert f'{100 * row.measured_change:+.2f} ± {100 * expected:.2f} %' in table
    assert '+0.060 ± 0.002 %' in table
    assert f'{row.difference / row.difference_uncertainty:+.1f} |' in table
    assert '0.02950' in table and '7 / 7' in table
