"""Chord distributions and blade elements."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from bifr_model.config import ChordConfig, default_config
from bifr_model.errors import ConfigError
from bifr_model.geometry import blade_elements, chord_at, chord_cumulative_area
from scipy.integrate import quad

SHAPES = [ChordConfig('rectangular'), ChordConfig('elliptic'),
          ChordConfig('tabulated', (0.0, 0.3, 1.0), (2.0, 1.5, 0.25))]


@pytest.mark.parametrize('chord', SHAPES, ids=lambda c: c.shape)
@pytest.mark.parametrize('count', [2, 7, 50])
def test_element_areas_add_up_to_the_wing_area(chord: ChordConfig, count: int) -> None:
    robot = dataclasses.replace(default_config('A').robot, chord=chord)
    elements = blade_elements(robot, count)
    assert elements.area == pytest.approx(robot.wing_area, rel=1e-13)
    assert np.allclose(elements.width, robot.wing_length / count)
    assert elements.radius[0] == pytest.approx(0.5 * robot.wing_length / count)


@pytest.mark.parametrize('chord', SHAPES, ids=lambda c: c.shape)
def test_local_chord_integrates_to_the_area_and_matches_the_cumulative(chord: ChordConfig
                                                                       ) -> None:
    robot = dataclasses.replace(default_config('A').robot, chord=chord)
    area, _ = quad(lambda r: float(chord_at(robot, np.array(r))), 0.0, robot.wing_length,
                   points=[0.3 * robot.wing_length], limit=200)
    assert area == pytest.approx(robot.wing_area, rel=1e-7)
    x = 0.37
    partial, _ = quad(lambda r: float(chord_at(robot, np.array(r))), 0.0, x * robot.wing_length,
                      points=[0.3 * robot.wing_length], limit=200)
    mean = robot.wing_area / robot.wing_length
    assert float(chord_cumulative_area(chord, np.array(x))) == pytest.approx(
        partial / mean / robot.wing_length, rel=1e-7)


def test_elliptic_chord_is_largest_at_the_root_and_zero_at_the_tip() -> None:
    robot = dataclasses.replace(default_config('A').robot, chord=ChordConfig('elliptic'))
    c = chord_at(robot, np.array([0.0, robot.wing_length]))
    assert c[0] == pytest.approx(4.0 / np.pi * robot.wing_area / robot.wing_length)
    assert c[1] == 0.0


def test_bad_element_count() -> None:
    with pytest.raises(ConfigError, match='blade_elements'):
        blade_elements(default_config('A').robot, 1)
