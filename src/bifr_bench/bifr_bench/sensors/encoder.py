"""The pendulum's hinge encoder: the rod angle, quantized to whole counts."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bifr_bench.parameters import check_fields, out_of_range, setting


@dataclass(frozen=True)
class EncoderSettings:
    """The hinge encoder's sampling rate (Hz) and its resolution, counts per turn (the
    count step is q = 2π/counts_per_revolution rad); the pendulum node's parameters are
    made from the fields' metadata (:func:`bifr_bench.parameters.setting`)."""

    rate: float = setting(1000.0, 'encoder sampling rate', 'Hz', minimum=1.0,
                          maximum=20000.0)
    counts_per_revolution: int = setting(65536, 'encoder resolution', 'counts per turn',
                                         minimum=1, maximum=2**31 - 1)

    def __post_init__(self) -> None:
        check_fields(self, out_of_range('encoder'))


def quantize_angle(angle: np.ndarray, counts_per_revolution: int) -> np.ndarray:
    """Return the angle an encoder of ``counts_per_revolution`` reads for ``angle`` (rad).

    Rounds to the nearest count: the error is uniform within ±π/counts_per_revolution.
    """
    if counts_per_revolution < 1:
        raise ValueError(f'counts_per_revolution must be >= 1, got {counts_per_revolution!r}')
    step = 2 * np.pi / counts_per_revolution
    return np.round(np.asarray(angle, dtype=float) / step) * step
