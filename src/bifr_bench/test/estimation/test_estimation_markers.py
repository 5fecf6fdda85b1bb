"""γ and φ from marker frames: exact in any tracker pose, NaN when a marker is missing."""

import numpy as np
import pytest
from estimation_signals import marker_positions, rotation

from bifr_bench.estimation.markers import (
    bench_axes,
    flapping_angle_from_markers,
    marker_angles,
    pendulum_angle_from_markers,
)


@pytest.mark.parametrize('pose', [(0.0, 0.0, 0.0), (0.05, -0.08, 0.6), (2.0, 1.1, -2.5)])
def test_angles_are_recovered_exactly_in_any_tracker_pose(pose):
    rng = np.random.default_rng(3)
    gamma = rng.uniform(-1.2, 1.2, 500)
    phi = rng.uniform(-1.5, 1.5, 500)
    positions = marker_positions(gamma, phi) @ rotation(*pose).T + np.array([1.0, -2.0, 0.5])
    pendulum_angle, flapping_angle = marker_angles(positions)
    np.testing.assert_allclose(pendulum_angle, gamma, atol=1e-12)
    np.testing.assert_allclose(flapping_angle, phi, atol=1e-12)
    np.testing.assert_allclose(pendulum_angle_from_markers(positions[0]), gamma[0], atol=1e-12)
    np.testing.assert_allclose(flapping_angle_from_markers(positions[0]), phi[0], atol=1e-12)


def test_axes_are_the_bench_axes_in_the_tracker_frame():
    pose = rotation(0.3, -0.2, 1.0)
    positions = marker_positions(np.array([0.4]), np.array([0.2])) @ pose.T + 5.0
    x_hat, y_hat, z_hat, d_hat = bench_axes(positions)
    np.testing.assert_allclose(x_hat[0], pose[:, 0], atol=1e-12)
    np.testing.assert_allclose(y_hat[0], pose[:, 1], atol=1e-12)
    np.testing.assert_allclose(z_hat[0], pose[:, 2], atol=1e-12)
    np.testing.assert_allclose(d_hat[0], pose @ [np.sin(0.4), 0, -np.cos(0.4)], atol=1e-12)


def test_a_missing_marker_gives_nan_only_where_it_is_needed():
    positions = marker_positions(np.array([0.3, 0.3]), np.array([0.1, 0.1]))
    positions[0, 2] = np.nan   # wing root: φ only
    positions[1, 4] = np.nan   # horizon: both
    pendulum_angle, flapping_angle = marker_angles(positions)
    assert np.isfinite(pendulum_angle[0]) and np.isnan(flapping_angle[0])
    assert np.isnan(pendulum_angle[1]) and np.isnan(flapping_angle[1])


def test_coincident_markers_give_nan_not_a_wrong_angle():
    positions = marker_positions(np.array([0.3]), np.array([0.1]))
    positions[0, 3] = positions[0, 2]
    assert np.isnan(flapping_angle_from_markers(positions))[0]


def test_wrong_shape_is_rejected():
    with pytest.raises(ValueError, match=r'\(\.\.\., 6, 3\)'):
        marker_angles(np.zeros((5, 3)))
