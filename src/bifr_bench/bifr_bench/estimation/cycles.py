"""Cycle segmentation from φ(t), and a cycle's profiles on the fixed phase grid.

Phase origin (the paper's): t/τ = 0 at the start of the down-stroke, which is the maximum
of the flapping angle φ. A cycle runs from one maximum of φ to the next.

Maxima are found online with hysteresis: a maximum is confirmed only once φ has fallen
``hysteresis`` below it, and the search for the next maximum opens only once φ has risen
``hysteresis`` above the minimum in between; noise smaller than the hysteresis cannot make
a false extremum. The hysteresis follows the signal: a fraction of the last peak-to-peak
swing, never below a floor. The confirmed maximum is then located between samples by the
vertex of a least-squares parabola through the samples around it; on a stroke that is not
symmetric about its maximum that vertex is biased, and ``parabola_bias`` measures the bias
on the cycle's fitted stroke so that the caller can remove it.
"""

from __future__ import annotations

from collections import deque
from typing import NamedTuple

import numpy as np


def refine_maximum(times: np.ndarray, values: np.ndarray) -> float:
    """Time of the vertex of the least-squares parabola through samples around a maximum.

    Args:
        times: s, shape (k,), k >= 3, the discrete maximum among them.
        values: shape (k,).

    Returns:
        Vertex time, s; the discrete maximum's time when the fit is not a concave
        parabola with its vertex inside the samples' span.
    """
    best = int(np.argmax(values))
    if times.size < 3:
        return float(times[best])
    centre = times[best]
    scale = max(float(times[-1] - times[0]), 1e-12)
    x = (times - centre) / scale  # scaled for a well-conditioned fit
    c2, c1, _ = np.polyfit(x, values, 2)
    if not c2 < 0:
        return float(centre)
    vertex = -c1 / (2 * c2)
    if not (x[0] <= vertex <= x[-1]):
        return float(centre)
    return float(centre + vertex * scale)


class Maximum(NamedTuple):
    """A confirmed maximum of φ.

    Attributes:
        time: s, the vertex of the parabola through the samples around it.
        sample_times: s, the stamps of those samples, shape (k,) (to undo the parabola's
            bias on an asymmetric stroke once the cycle's shape is known).
    """

    time: float
    sample_times: np.ndarray


class CycleSegmenter:
    """Online maxima of φ(t) with hysteresis and sub-sample refinement.

    Args:
        max_gap: s: a longer interval between samples restarts the search (``epoch`` + 1).
        hysteresis_fraction: fraction of the last peak-to-peak swing.
        min_hysteresis: rad: floor of the hysteresis.
        refine_half_width: samples on each side of the discrete maximum for the parabola.

    Attributes:
        epoch: incremented at every restart; maxima of different epochs are not
            consecutive (a cycle must not span a gap).
    """

    def __init__(self, max_gap: float, hysteresis_fraction: float = 0.25,
                 min_hysteresis: float = 0.02, refine_half_width: int = 3):
        self.max_gap = float(max_gap)
        self.hysteresis_fraction = float(hysteresis_fraction)
        self.min_hysteresis = float(min_hysteresis)
        self.refine_half_width = int(refine_half_width)
        self.epoch = 0
        self._recent: deque[tuple[int, float, float]] = deque(maxlen=64)
        self._count = 0
        self._restart()

    def _restart(self) -> None:
        self._mode: str | None = None  # None: direction unknown; 'max' / 'min': searching
        self._extreme_index = -1
        self._extreme_value = np.nan
        self._low = np.inf  # running extremes before the direction is known
        self._high = -np.inf
        self._high_index = -1
        self._swing = np.nan  # last peak-to-peak, rad
        self._last_max_value = np.nan
        self._last_min_value = np.nan
        self._last_time: float | None = None
        self._pending_index: int | None = None  # confirmed maximum awaiting its neighbours
        self._recent.clear()

    @property
    def hysteresis(self) -> float:
        """rad: the swing that currently confirms an extremum."""
        if np.isfinite(self._swing):
            return max(self.min_hysteresis, self.hysteresis_fraction * self._swing)
        return self.min_hysteresis

    def add(self, time: float, flapping_angle: float) -> Maximum | None:
        """Feed one φ sample (stamps increasing); return a newly confirmed maximum or None."""
        if self._last_time is not None and time - self._last_time > self.max_gap:
            self.epoch += 1
            self._restart()
        self._last_time = time
        index = self._count
        self._count += 1
        self._recent.append((index, time, flapping_angle))
        self._step(index, flapping_angle)
        pending = self._pending_index
        if pending is not None and index >= pending + self.refine_half_width:
            self._pending_index = None
            return self._refine(pending)
        return None

    def _step(self, index: int, flapping_angle: float) -> None:
        h = self.hysteresis
        if self._mode is None:
            # Until a first swing is seen, a falling start must not pass for a maximum:
            # the first sample may sit anywhere on the stroke.
            if flapping_angle > self._high:
                self._high, self._high_index = flapping_angle, index
            self._low = min(self._low, flapping_angle)
            if flapping_angle > self._low + h and self._high_index == index:
                self._mode, self._extreme_index, self._extreme_value = 'max', index, flapping_angle
            elif flapping_angle < self._high - h:
                self._mode, self._extreme_index, self._extreme_value = 'min', index, flapping_angle
        elif self._mode == 'max':
            if flapping_angle > self._extreme_value:
                self._extreme_index, self._extreme_value = index, flapping_angle
            elif flapping_angle < self._extreme_value - h:
                self._last_max_value = self._extreme_value
                self._update_swing()
                # Refined once ``refine_half_width`` samples follow it (often already true).
                self._pending_index = self._extreme_index
                self._mode, self._extreme_index, self._extreme_value = 'min', index, flapping_angle
        else:
            if flapping_angle < self._extreme_value:
                self._extreme_index, self._extreme_value = index, flapping_angle
            elif flapping_angle > self._extreme_value + h:
                self._last_min_value = self._extreme_value
                self._update_swing()
                self._mode, self._extreme_index, self._extreme_value = 'max', index, flapping_angle

    def _update_swing(self) -> None:
        if np.isfinite(self._last_max_value) and np.isfinite(self._last_min_value):
            self._swing = self._last_max_value - self._last_min_value

    def _refine(self, extreme_index: int) -> Maximum:
        w = self.refine_half_width
        around = [(t, v) for i, t, v in self._recent if abs(i - extreme_index) <= w]
        times = np.array([t for t, _ in around])
        values = np.array([v for _, v in around])
        return Maximum(refine_maximum(times, values), times)


def phase_grid(size: int) -> np.ndarray:
    """The fixed phase grid t/τ = k/n, k = 0..n−1, shape (n,)."""
    return np.arange(size) / size


def fit_periodic(times: np.ndarray, values: np.ndarray, start: float, period: float,
                 harmonics: int) -> np.ndarray:
    """Least-squares Fourier series of one cycle's samples.

    φ(t) ≈ a₀ + Σₖ aₖ cos(2πk·θ) + bₖ sin(2πk·θ), θ = (t − start)/period.

    Args:
        times: s, shape (k,), k >= 2·harmonics + 1.
        values: shape (k,).
        start: s, the cycle's start.
        period: τ, s.
        harmonics: K.

    Returns:
        Coefficients [a₀, a₁, b₁, …, a_K, b_K], shape (2K + 1,).
    """
    phase = (np.asarray(times) - start) / period
    basis = _fourier_basis(phase, harmonics)
    coefficients, *_ = np.linalg.lstsq(basis, np.asarray(values, dtype=float), rcond=None)
    return np.asarray(coefficients)


def evaluate_periodic(coefficients: np.ndarray, phase: np.ndarray,
                      period: float) -> tuple[np.ndarray, np.ndarray]:
    """Value and time derivative of a Fourier series from ``fit_periodic``.

    Args:
        coefficients: shape (2K + 1,).
        phase: t/τ, shape (n,).
        period: τ, s.

    Returns:
        (values (n,), rates (n,) in unit/s).
    """
    harmonics = (len(coefficients) - 1) // 2
    k = np.arange(1, harmonics + 1)
    angle = 2 * np.pi * np.outer(phase, k)
    a, b = coefficients[1::2], coefficients[2::2]
    values = coefficients[0] + np.cos(angle) @ a + np.sin(angle) @ b
    omega = 2 * np.pi * k / period
    rates = np.cos(angle) @ (omega * b) - np.sin(angle) @ (omega * a)
    return values, rates


def periodic_maximum(coefficients: np.ndarray, search: float = 0.05) -> float:
    """Phase of the maximum of a Fourier series near t/τ = 0, in cycles.

    Args:
        coefficients: from ``fit_periodic``, shape (2K + 1,).
        search: half-width of the phase interval searched, cycles.

    Returns:
        θ* in (−search, search), or NaN when the series has no maximum inside.
    """
    phase = np.linspace(-search, search, 81)
    values, _ = evaluate_periodic(coefficients, phase, 1.0)
    k = int(np.argmax(values))
    if k in (0, phase.size - 1):
        return float('nan')
    # Vertex of the parabola through three points 1/800 cycle apart: the series is smooth
    # on that scale, so the vertex is exact to ~1e-7 cycle.
    left, centre, right = values[k - 1], values[k], values[k + 1]
    step = phase[1] - phase[0]
    return float(phase[k] + 0.5 * step * (left - right) / (left - 2 * centre + right))


def parabola_bias(coefficients: np.ndarray, start: float, period: float,
                  sample_times: np.ndarray, search: float = 0.05) -> float:
    """Error of ``refine_maximum`` at ``sample_times`` on a cycle's fitted stroke, s.

    The parabola through the samples around a maximum is biased when the stroke is not
    symmetric about its maximum (a crank-rocker's is not). Applied to the noise-free
    Fourier series of the cycle at the very sample times the segmentation used, the same
    parabola shows the bias, which the caller subtracts.

    Args:
        coefficients: the cycle's series (``fit_periodic`` with this start and period).
        start: s, the phase origin of the series (the segmentation's maximum).
        period: τ, s.
        sample_times: s, the samples the parabola went through, shape (k,).
        search: cycles around ``start`` searched for the series' own maximum.

    Returns:
        Parabola vertex minus the series' maximum, s; NaN when either is not found.
    """
    true_phase = periodic_maximum(coefficients, search)
    if not np.isfinite(true_phase) or sample_times.size < 3:
        return float('nan')
    values, _ = evaluate_periodic(coefficients, (sample_times - start) / period, period)
    return refine_maximum(sample_times, values) - (start + true_phase * period)


def _fourier_basis(phase: np.ndarray, harmonics: int) -> np.ndarray:
    k = np.arange(1, harmonics + 1)
    angle = 2 * np.pi * np.outer(phase, k)
    basis = np.empty((phase.size, 2 * harmonics + 1))
    basis[:, 0] = 1.0
    basis[:, 1::2] = np.cos(angle)
    basis[:, 2::2] = np.sin(angle)
    return basis
