"""The stroboscope: the flapping frequency, as its display shows it."""

from __future__ import annotations

from dataclasses import dataclass

from bifr_bench.parameters import check_fields, out_of_range, setting


@dataclass(frozen=True)
class StroboscopeSettings:
    """How often the stroboscope is read and how finely its display shows f.

    The stroboscope node's parameters are made from the fields' metadata
    (:func:`bifr_bench.parameters.setting`).

    Attributes:
        rate: reading rate, Hz.
        resolution: resolution of the display, Hz.
    """

    rate: float = setting(2.0, 'reading rate', 'Hz', minimum=0.01, maximum=100.0)
    resolution: float = setting(0.01, 'resolution of the display', 'Hz', minimum=1e-6,
                                maximum=10.0)

    def __post_init__(self) -> None:
        check_fields(self, out_of_range('stroboscope'))


def read_frequency(frequency: float, resolution: float) -> float:
    """Return ``frequency`` (Hz) rounded to the display ``resolution`` (Hz, > 0)."""
    if not resolution > 0:
        raise ValueError(f'stroboscope resolution must be > 0 Hz, got {resolution!r}')
    return round(frequency / resolution) * resolution
