import numpy as np

from bifr_bench.sensors.mocap import MocapModel, MocapSettings, marker_positions_bench


def _angles_from_markers(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The recovery docs/interfaces.md prescribes, written independently of the model."""
    x = p[:, 5] - p[:, 4]
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    d = p[:, 1] - p[:, 0]
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    y = np.cross(x, d)
    y /= np.linalg.norm(y, axis=1, keepdims=True)
    z = np.cross(x, y)
    gamma = np.arctan2(np.sum(d * x, 1), -np.sum(d * z, 1))
    e = p[:, 3] - p[:, 2]
    e /= np.linalg.norm(e, axis=1, keepdims=True)
    phi = np.arctan2(np.sum(e * -d, 1), np.sum(e * y, 1))
    return gamma, phi


def test_angles_recovered_in_the_rotated_tracker_frame() -> None:
    gamma = np.linspace(0.0, 0.6, 50)
    phi = 0.5 * np.sin(np.linspace(0, 6, 50))
    model = MocapModel(MocapSettings(noise=0.0), rod_length=0.3)
    positions, visible = model.frames(np.arange(50) / 200.0, gamma, phi)
    assert visible.all()
    got_gamma, got_phi = _angles_from_markers(positions)
    np.testing.assert_allclose(got_gamma, gamma, atol=1e-12)
    np.testing.assert_allclose(got_phi, phi, atol=1e-12)
    # The tracker frame really is rotated: raw z differences do not give γ.
    assert not np.allclose(positions[:, 4, 2], positions[:, 5, 2], atol=1e-3)


def test_rigid_distances_and_fixed_horizon() -> None:
    bench = marker_positions_bench(0.3, np.linspace(0, 0.5, 20), np.zeros(20), MocapSettings())
    rod = np.linalg.norm(bench[:, 1] - bench[:, 0], axis=1)
    np.testing.assert_allclose(rod, 0.2, atol=1e-12)
    np.testing.assert_allclose(bench[:, 4:], bench[:1, 4:].repeat(20, 0))


def test_occlusions_are_flagged_and_nan() -> None:
    model = MocapModel(MocapSettings(dropout_rate=5.0, dropout_duration=0.05), 0.3, seed=1)
    times = np.arange(400) / 200.0
    positions, visible = model.frames(times, np.zeros(400), np.zeros(400))
    assert 0 < np.count_nonzero(~visible) < visible.size
    assert np.isnan(positions[~visible]).all()
    assert np.isfinite(positions[visible]).all()
