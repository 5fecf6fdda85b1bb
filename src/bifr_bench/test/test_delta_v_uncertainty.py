"""The model-predicted change's u(Δv) takes the terms of the sensor that gave Δv.

On a compliant mount the estimator's Δv is the robot's, from markers 1 & 2; the encoder's
differentiator (``uncertainty.delta_v_gain``) plays no part in it, so the change's u must
not move with that term, and must with the markers' (``delta_v_marker_gain``). On a rigid
mount it is the other way round. The cycles here are the model's own (pure cores, no ROS).
"""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
from bifr_model.prediction import predict_cycle

from bifr_bench.config import bench_config_path, load_model_config
from bifr_bench.estimation.uncertainty import (
    configured_delta_v_uncertainty,
    delta_v_relative_uncertainty,
)
from bifr_bench.experiments.results import _model_figures

FREQUENCY = 6.0   # Hz


def _config_file(tmp_path: Path, name: str, **uncertainty: float) -> Path:
    """Model A's bench configuration with some ``uncertainty`` values replaced."""
    lines = bench_config_path('A').read_text(encoding='utf-8').splitlines()
    for key, value in uncertainty.items():
        index = next(k for k, line in enumerate(lines) if line.startswith(f'  {key}:'))
        lines[index] = f'  {key}: {value!r}'
    path = tmp_path / f'{name}.yaml'
    path.write_text('\n'.join(lines) + '\n', encoding='utf-8')
    return path


def _cycles(path: Path) -> tuple[list[Any], list[Any]]:
    """Four cycles with a Δv of 10 % of V_ref at 2f (its amplitude differing a little from
    cycle to cycle), as the estimator's messages carry them, and the model's predictions."""
    config = load_model_config(path)
    robot = config.robot
    phase = np.arange(64) / 64
    flapping_angle = robot.flapping_amplitude * np.cos(2 * np.pi * phase)
    reference = 2 * np.pi * FREQUENCY * robot.wing_length * robot.flapping_amplitude
    cycles, predictions = [], []
    for k, scale in enumerate((1.0, 1.02, 0.99, 1.01)):
        delta_v = 0.1 * scale * reference * np.sin(4 * np.pi * phase)
        cycles.append(SimpleNamespace(phase=phase, flapping_angle=flapping_angle,
                                      period=1 / FREQUENCY, delta_v=delta_v))
        p = predict_cycle(config, phase, flapping_angle, 1 / FREQUENCY, delta_v,
                          max_harmonic=10)
        predictions.append(SimpleNamespace(cycle_index=k,
                                           mean_thrust_coefficient_no_vibration=p.mean_ct0,
                                           mean_thrust_coefficient_with_vibration=p.mean_ctv))
    return cycles, predictions


def _change_u(path: Path, source: str) -> float:
    cycles, predictions = _cycles(path)
    u, _ = _model_figures('A', path, FREQUENCY, cycles, predictions, source)
    return u


def test_the_markers_delta_v_carries_the_markers_terms(tmp_path: Path) -> None:
    plain = _config_file(tmp_path, 'plain', delta_v_gain=0.0, delta_v_marker_gain=0.0)
    encoder_term = _config_file(tmp_path, 'encoder_term', delta_v_gain=0.2,
                                delta_v_marker_gain=0.0)
    marker_term = _config_file(tmp_path, 'marker_term', delta_v_gain=0.0,
                               delta_v_marker_gain=0.2)
    base = _change_u(plain, 'markers')
    assert math.isfinite(base) and base > 0
    # The differentiator's pass band does not touch the markers' Δv ...
    assert _change_u(encoder_term, 'markers') == pytest.approx(base, rel=1e-12)
    # ... the markers' own term does, and the encoder's Δv is the other way round.
    assert _change_u(marker_term, 'markers') > 10 * base
    assert _change_u(encoder_term, 'encoder') > 10 * _change_u(plain, 'encoder')
    assert _change_u(marker_term, 'encoder') == pytest.approx(_change_u(plain, 'encoder'),
                                                              rel=1e-12)


def test_without_a_published_source_the_configured_mount_decides(tmp_path: Path) -> None:
    """A bag from before the estimator published ``delta_v.source``: the configuration's
    mount (the presets' compliant one: the markers) decides, as the estimator would."""
    marker_term = _config_file(tmp_path, 'marker_term', delta_v_gain=0.0,
                               delta_v_marker_gain=0.2)
    assert load_model_config(marker_term).bench.mount != 'rigid'
    assert _change_u(marker_term, '') == pytest.approx(_change_u(marker_term, 'markers'),
                                                       rel=1e-12)


def test_the_relative_uncertainty_of_each_source() -> None:
    # Encoder: Δv = l·γ̇, u(l)/l and the differentiator's pass band.
    assert delta_v_relative_uncertainty('encoder', 0.4, 5e-4, 0.005, 0.015, 0.3) \
        == pytest.approx(math.hypot(5e-4 / 0.4, 0.005))
    # Markers: l only through the arm l − s₂ (its share (l − s₂)/l of l·γ̇), and the fit's
    # and tracker's term.
    assert delta_v_relative_uncertainty('markers', 0.4, 5e-4, 0.005, 0.015, 0.3) \
        == pytest.approx(math.hypot(5e-4 * 0.1 / 0.4 ** 2, 0.015))
    # Marker 2 at the robot: no arm, no l.
    assert delta_v_relative_uncertainty('markers', 0.4, 5e-4, 0.005, 0.015) \
        == pytest.approx(0.015)
    with pytest.raises(ValueError, match='delta_v source'):
        delta_v_relative_uncertainty('stroboscope', 0.4, 5e-4, 0.005, 0.015)
    # The presets' sections: s₂ from sensors.mocap.rod_marker_distances.
    assert configured_delta_v_uncertainty(
        'markers', 0.4, {'rod_length': 5e-4, 'delta_v_gain': 0.005,
                         'delta_v_marker_gain': 0.015},
        {'rod_marker_distances': [0.05, 0.30]}) \
        == pytest.approx(math.hypot(5e-4 * 0.1 / 0.4 ** 2, 0.015))
