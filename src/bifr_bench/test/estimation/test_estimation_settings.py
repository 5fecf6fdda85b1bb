"""Settings are validated; an error names the setting and its allowed range."""

from dataclasses import replace

import pytest
from estimation_signals import settings

from bifr_bench.estimation import Estimator, SettingsError


@pytest.mark.parametrize('name, value', [
    ('setup', 'free'), ('robot_model', 'C'), ('rod_length', 0.0), ('robot_mass', -1.0),
    ('rod_mass', float('nan')), ('thrust_coefficient', 3.0), ('differentiator_window', 30),
    ('differentiator_window', 3), ('differentiator_window', 203), ('phase_grid_size', 4),
    ('hysteresis_fraction', 0.5), ('hysteresis_fraction', 'a quarter'), ('rod_length', True),
    ('load_cell_offset', float('inf')), ('max_period_deviation', 1.0),
    ('max_frequency', 0.5), ('steady_cycles', 1), ('steady_cycles', 2.5),
    ('encoder_max_gap', 1e-4), ('tare_duration', -1.0), ('staleness_timeout', 0.0),
])
def test_out_of_range_setting_names_itself(name, value):
    with pytest.raises(SettingsError, match=name) as error:
        replace(settings(), **{name: value})
    assert error.value.parameter == name
    assert 'allowed' in str(error.value)


def test_estimator_wants_settings():
    with pytest.raises(TypeError, match='EstimatorSettings'):
        Estimator({'setup': 'fixed'})  # type: ignore[arg-type]


def test_effective_mass():
    assert settings().effective_mass == pytest.approx(0.02 + 0.01 / 2)


def test_latency_and_noise_gain_are_exposed_for_the_node():
    estimator = Estimator(settings())
    assert estimator.latency == pytest.approx(0.015)
    assert estimator.delta_v_noise_gain == pytest.approx(0.35 * 50.39, rel=1e-3)   # m/s/rad
