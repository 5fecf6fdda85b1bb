"""γ and φ from a motion-capture frame (docs/interfaces.md, "Bench geometry").

The tracker frame T is the bench frame rotated and offset by an unknown pose, so only
differences of marker positions and dot products between them are used: both are
invariant under that pose. From the six markers:

- x̂ = unit(p₆ − p₅): the local horizon, along +x̂ of the bench;
- d̂ = unit(p₂ − p₁): the rod, hinge → robot;
- ŷ = unit(x̂ × d̂) (the hinge axis), ẑ = x̂ × ŷ;
- γ = atan2(d̂·x̂, −d̂·ẑ): the pendulum angle, 0 hanging down, > 0 risen towards +x̂;
- ê = unit(p₄ − p₃): the wing's leading edge; φ = atan2(ê·(−d̂), ê·ŷ).
"""

from __future__ import annotations

import numpy as np

#: Marker ids (bifr_msgs/Marker): rod 1 & 2, wing leading edge 3 & 4, horizon 5 & 6.
MARKER_IDS = (1, 2, 3, 4, 5, 6)
#: Markers γ needs (0-based positions in a frame ordered by id).
PENDULUM_MARKERS = (0, 1, 4, 5)
#: Markers φ needs: the rod and the horizon give the stroke plane, 3 & 4 the edge.
FLAPPING_MARKERS = (0, 1, 2, 3, 4, 5)


# Written out per component: np.cross and np.sum over the last axis cost more than the
# arithmetic on a frame or a few, and an explicit x + y + z sums in the same order whatever
# the number of frames, so a frame gives the same bits alone and in a batch.


_SIGNS = np.array([1.0, -1.0])


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.asarray(a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2])


def _unit(vector: np.ndarray) -> np.ndarray:
    norm = np.sqrt(_dot(vector, vector))[..., None]
    # A zero-length baseline (coincident markers) gives NaN, never a wrong angle.
    return np.asarray(np.divide(vector, norm, out=np.full(vector.shape, np.nan), where=norm > 0))


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    product = np.empty(a.shape)   # (a and b: vectors of the same frames)
    product[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    product[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    product[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return product


def bench_axes(positions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The bench axes x̂, ŷ, ẑ and the rod direction d̂, expressed in the tracker frame.

    Args:
        positions: marker positions ordered by id, m, shape (..., 6, 3).

    Returns:
        (x̂, ŷ, ẑ, d̂), each of shape (..., 3); NaN where a needed marker is NaN.
    """
    x_hat, y_hat, z_hat, d_hat, _ = _axes(positions)
    return x_hat, y_hat, z_hat, d_hat


def _axes(positions: np.ndarray) -> tuple[np.ndarray, ...]:
    """(x̂, ŷ, ẑ, d̂, ê), each (..., 3): bench_axes and the leading edge's direction."""
    positions = np.asarray(positions, dtype=float)
    if positions.shape[-2:] != (6, 3):
        raise ValueError(f'positions must have shape (..., 6, 3), got {positions.shape}')
    # The three baselines at once: 5 → 6 (x̂), 1 → 2 (d̂), 3 → 4 (ê), shape (..., 3, 3).
    baselines = _unit(positions[..., (5, 1, 3), :] - positions[..., (4, 0, 2), :])
    x_hat, d_hat, edge = baselines[..., 0, :], baselines[..., 1, :], baselines[..., 2, :]
    y_hat = _unit(_cross(x_hat, d_hat))
    z_hat = _cross(x_hat, y_hat)
    return x_hat, y_hat, z_hat, d_hat, edge


def marker_angles(positions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pendulum angle γ and flapping angle φ from marker frames.

    Args:
        positions: marker positions ordered by id, in any rigidly moved frame, m,
            shape (..., 6, 3). Occluded markers are NaN.

    Returns:
        (pendulum_angle γ, flapping_angle φ), rad, each of shape (...). γ is NaN when a
        marker of 1, 2, 5, 6 is NaN; φ when any marker is.
    """
    x_hat, y_hat, z_hat, d_hat, edge = _axes(positions)
    axes = np.concatenate([v[..., None, :] for v in (x_hat, y_hat, z_hat, d_hat, edge)],
                          axis=-2)
    # γ = atan2(d̂·x̂, −d̂·ẑ) and φ = atan2(−ê·d̂, ê·ŷ), both at once (−1 × is negation).
    dots = _dot(axes[..., (3, 3, 4, 4), :], axes[..., (0, 2, 3, 1), :])
    angles = np.arctan2(dots[..., (0, 2)] * _SIGNS, dots[..., (1, 3)] * -_SIGNS)
    return angles[..., 0], angles[..., 1]


def pendulum_angle_from_markers(positions: np.ndarray) -> np.ndarray:
    """γ, rad, shape (...), from markers 1 & 2 against the horizon of 5 & 6."""
    return marker_angles(positions)[0]


def flapping_angle_from_markers(positions: np.ndarray) -> np.ndarray:
    """φ, rad, shape (...), of the leading edge (markers 3 → 4) in the stroke plane."""
    return marker_angles(positions)[1]
