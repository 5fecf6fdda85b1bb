"""Bringing measured or simulated histories onto the uniform phase grid of one cycle."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InputError
from .kinematics import SampledSignal

Array = NDArray[np.float64]


def fourier_shift(values: ArrayLike, shift: float) -> Array:
    """Values of a periodic, uniformly sampled cycle at phases k/n + shift (shift in cycles).

    Exact for a band-limited signal (trigonometric interpolation).
    """
    x = np.asarray(values, dtype=float)
    n = x.size
    spectrum = np.fft.rfft(x)
    harmonic = np.arange(spectrum.size)
    factor = np.exp(2j * np.pi * harmonic * shift)
    if n % 2 == 0:
        # The Nyquist mode of a real signal cannot carry a phase: keep its real part.
        factor[-1] = np.cos(2.0 * np.pi * harmonic[-1] * shift)
    return np.fft.irfft(spectrum * factor, n)


def resample_cycle(phase: ArrayLike, values: ArrayLike, samples: int) -> Array:
    """Resample one cycle given at arbitrary phases t/τ (any order) onto the grid k/n.

    A periodic quintic spline through the samples sorted by phase folded into [0, 1).
    """
    p = np.mod(np.asarray(phase, dtype=float), 1.0)
    x = np.asarray(values, dtype=float)
    if p.shape != x.shape or p.ndim != 1:
        raise InputError(f'phase and values must be 1-D of equal length, got {p.shape} and '
                         f'{x.shape}')
    order = np.argsort(p, kind='stable')
    p, x = p[order], x[order]
    if np.any(np.diff(p) <= 0.0):
        k = int(np.flatnonzero(np.diff(p) <= 0.0)[0])
        raise InputError(f'two samples share the phase {float(p[k])!r}; '
                         f'phase-average them first')
    grid = np.arange(samples) / samples
    if p.size == samples and np.allclose(p, grid, rtol=0.0, atol=1e-9):
        return x
    return SampledSignal(p, x, period=1.0).evaluate(grid)[0]


def phase_average(time: ArrayLike, values: ArrayLike, period: float, samples: int) -> Array:
    """Phase-average a history over many cycles onto the grid k/n (bin means).

    Args:
        time: sample times (s) measured from a cycle start (t/τ = 0), shape (m,).
        values: samples, shape (m,).
        period: τ (s).
        samples: n, the number of phase bins (centred on k/n).

    Raises:
        InputError: a phase bin received no sample.
    """
    t = np.asarray(time, dtype=float)
    x = np.asarray(values, dtype=float)
    if t.shape != x.shape or t.ndim != 1:
        raise InputError(f'time and values must be 1-D of equal length, got {t.shape} and '
                         f'{x.shape}')
    bins = np.mod(np.rint(t / period * samples).astype(np.int64), samples)
    count = np.bincount(bins, minlength=samples)
    if np.any(count == 0):
        raise InputError(f'phase bin {int(np.flatnonzero(count == 0)[0])} of {samples} has '
                         f'no sample: record more cycles or use fewer samples')
    return np.bincount(bins, weights=x, minlength=samples) / count
