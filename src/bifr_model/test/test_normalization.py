"""C_T normalisation, invariance to f and ρ, cycle mean and relative change."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from bifr_model.config import default_config
from bifr_model.errors import InputError
from bifr_model.normalization import (
    cycle_mean,
    reference_speed,
    relative_change,
    thrust_coefficient,
    thrust_scale,
)
from bifr_model.prediction import model_cycle


@pytest.mark.parametrize('model, stroke_factor, wings', [('A', 2.0, 2), ('B', 1.0, 4)])
def test_normalisation_follows_the_paper(model: str, stroke_factor: float, wings: int) -> None:
    robot = default_config(model).robot
    phi0 = math.radians(robot.flapping_amplitude_deg)
    v_ref = 2 * math.pi * 6.0 * robot.wing_length * stroke_factor * phi0
    assert reference_speed(robot, 6.0) == pytest.approx(v_ref, rel=1e-15)
    assert thrust_scale(robot, 1.2, 6.0) == pytest.approx(
        0.5 * 1.2 * v_ref**2 * robot.wing_area * wings, rel=1e-15)
    assert thrust_coefficient(np.array([2.0]), robot, 1.2, 6.0)[0] == pytest.approx(
        2.0 / (0.5 * 1.2 * v_ref**2 * robot.wing_area * wings))


@pytest.mark.parametrize('model', ['A', 'B'])
def test_ct0_is_invariant_to_frequency_and_density(model: str) -> None:
    config = default_config(model)
    reference = model_cycle(config, 128)
    for frequency, density in ((2.0, 1.2), (13.0, 1.2), (6.0, 0.4), (25.0, 3.0)):
        bench = dataclasses.replace(config.bench, air_density=density)
        other = model_cycle(dataclasses.replace(config, bench=bench), 128, frequency=frequency)
        assert np.allclose(other.ct0, reference.ct0, rtol=0, atol=1e-13)
        assert other.mean_ct0 == pytest.approx(reference.mean_ct0, rel=1e-12)
        assert other.thrust0.mean() == pytest.approx(
            reference.thrust0.mean() * density / 1.2 * (frequency / 6.0) ** 2, rel=1e-12)


def test_cycle_mean_and_relative_change() -> None:
    assert cycle_mean([1.0, 2.0, 3.0, 4.0]) == 2.5
    assert relative_change(0.75, 1.0) == -0.25
    with pytest.raises(InputError, match='undefined'):
        relative_change(1.0, 0.0)
    with pytest.raises(InputError):
        cycle_mean(np.zeros((2, 2)))
    with pytest.raises(InputError, match='frequency'):
        thrust_scale(default_config('A').robot, 1.2, 0.0)
