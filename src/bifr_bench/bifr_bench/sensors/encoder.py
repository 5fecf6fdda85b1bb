"""The pendulum's hinge encoder: the rod angle, quantized to whole counts."""

from __future__ import annotations

import numpy as np


def quantize_angle(angle: np.ndarray, counts_per_revolution: int) -> np.ndarray:
    """Return the angle an encoder of ``counts_per_revolution`` reads for ``angle`` (rad).

    Rounds to the nearest count: the error is uniform within ±π/counts_per_revolution.
    """
    if counts_per_revolution < 1:
        raise ValueError(f'counts_per_revolution must be >= 1, got {counts_per_revolution!r}')
    step = 2 * np.pi / counts_per_revolution
    return np.round(np.asarray(angle, dtype=float) / step) * step
