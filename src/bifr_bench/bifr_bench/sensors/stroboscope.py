"""The stroboscope: the flapping frequency, as its display shows it."""

from __future__ import annotations


def read_frequency(frequency: float, resolution: float) -> float:
    """Return ``frequency`` (Hz) rounded to the display ``resolution`` (Hz, > 0)."""
    if not resolution > 0:
        raise ValueError(f'stroboscope resolution must be > 0 Hz, got {resolution!r}')
    return round(frequency / resolution) * resolution
