"""Wing geometry: the chord distribution c(r) and its division into blade elements.

The span r ∈ [0, R] (r from the wing root at the flapping hinge) is cut into n elements of
equal width R/n. Each element is represented by its mid-span radius and by its *mean* chord
(the exact integral of c(r) over the element divided by its width), so that the element
areas add up to the wing area S exactly at every resolution — this keeps the midpoint
quadrature well behaved for the elliptic chord, whose √ singularity at the tip would
otherwise dominate the spanwise error.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .config import ChordConfig, RobotConfig
from .errors import ConfigError


@dataclass(frozen=True)
class BladeElements:
    """Spanwise discretisation of one wing.

    Attributes:
        radius: mid-span radius r of each element (m), shape (n,).
        width: spanwise width dr of each element (m), shape (n,).
        chord: mean chord c of each element (m), shape (n,).
    """

    radius: NDArray[np.float64]
    width: NDArray[np.float64]
    chord: NDArray[np.float64]

    @property
    def area(self) -> float:
        """Σ c·dr (m²), equal to S."""
        return float(self.chord @ self.width)


def chord_cumulative_area(chord: ChordConfig, span_fraction: NDArray[np.float64]
                          ) -> NDArray[np.float64]:
    """Normalised area G(x) = ∫₀ˣ c(ξR)dξ / (S/R) inboard of x = r/R; G(0) = 0, G(1) = 1.

    Args:
        chord: chord distribution.
        span_fraction: x = r/R in [0, 1], any shape.
    """
    x = np.clip(np.asarray(span_fraction, dtype=float), 0.0, 1.0)
    if chord.shape == 'rectangular':
        return np.asarray(x, dtype=np.float64)
    if chord.shape == 'elliptic':
        return np.asarray((2.0 / np.pi) * (x * np.sqrt(1.0 - x * x) + np.arcsin(x)),
                          dtype=np.float64)
    if chord.shape == 'tabulated':
        stations = np.asarray(chord.r_over_R)
        values = np.asarray(chord.chord_over_mean)
        segment = 0.5 * (values[1:] + values[:-1]) * np.diff(stations)
        total = segment.sum()
        cumulative = np.concatenate(([0.0], np.cumsum(segment)))
        k = np.clip(np.searchsorted(stations, x, side='right') - 1, 0, len(stations) - 2)
        dx = x - stations[k]
        slope = (values[k + 1] - values[k]) / (stations[k + 1] - stations[k])
        fraction: NDArray[np.float64] = (cumulative[k] + values[k] * dx
                                         + 0.5 * slope * dx * dx) / total
        return fraction
    raise ConfigError(f'robot.chord.shape = {chord.shape!r} is not allowed '
                      f'(allowed: rectangular, elliptic, tabulated)')


def chord_at(robot: RobotConfig, radius: NDArray[np.float64]) -> NDArray[np.float64]:
    """Local chord c(r) (m) at radii r (m), any shape."""
    x = np.asarray(radius, dtype=float) / robot.wing_length
    mean = robot.wing_area / robot.wing_length
    shape = robot.chord
    if shape.shape == 'rectangular':
        return np.where((x >= 0) & (x <= 1), mean, 0.0)
    if shape.shape == 'elliptic':
        return mean * (4.0 / np.pi) * np.sqrt(np.clip(1.0 - x * x, 0.0, None))
    values = np.asarray(shape.chord_over_mean)
    table_area = float(np.sum(0.5 * (values[1:] + values[:-1])
                              * np.diff(np.asarray(shape.r_over_R))))
    return mean * np.interp(x, shape.r_over_R, shape.chord_over_mean,
                            left=0.0, right=0.0) / table_area


def blade_elements(robot: RobotConfig, count: int) -> BladeElements:
    """Divide the wing into ``count`` equal-width elements with exact element-mean chords."""
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 2:
        raise ConfigError(f'aerodynamics.blade_elements = {count!r} is outside the allowed '
                          f'range: integers in [2, 10000]')
    edges = np.linspace(0.0, 1.0, int(count) + 1)
    area = chord_cumulative_area(robot.chord, edges)
    width = np.full(int(count), robot.wing_length / count)
    chord = robot.wing_area * np.diff(area) / width
    radius = robot.wing_length * 0.5 * (edges[1:] + edges[:-1])
    return BladeElements(radius=radius, width=width, chord=chord)
