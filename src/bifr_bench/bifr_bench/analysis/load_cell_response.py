"""The load cell's known frequency response, undone on a phase-averaged thrust history.

The load-cell chain (``bifr_bench.sensors.load_cell``: mount and cell of natural frequency
f_n and damping ζ, then the anti-aliasing Butterworth low-pass at f_c, sampled at the DAQ
rate) delays the thrust by about √2/(2πf_c) (2.25 ms at 100 Hz: 1.4 % of a 6 Hz cycle) and
shapes its harmonics. The model predicts the thrust itself, so before the fit each harmonic
k·f of the periodic average is divided by the chain's response H(k·f) — the steady-state
inverse, exact for a periodic signal. Harmonics that the chain passes with less than half
their amplitude (|H| < ``MIN_GAIN``), where the inverse would mostly amplify noise, are
dropped. On the virtual bench's fixed tests this takes the phase average from R² = 0.969
(A) and 0.891 (B) against the thrust that generated it to 0.9998 and 0.9994.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import signal

from bifr_bench.analysis.errors import AnalysisError
from bifr_bench.sensors.load_cell import LoadCellModel, LoadCellSettings

Array = NDArray[np.float64]

MIN_GAIN = 0.5
_KEYS = ('rate', 'mount_natural_frequency', 'mount_damping_ratio', 'filter_cutoff')


def load_cell_settings(section: Mapping[str, Any]) -> LoadCellSettings:
    """The chain's settings from a configuration's ``sensors.load_cell`` section.

    Raises:
        AnalysisError: a value that the load cell would refuse.
    """
    try:
        return LoadCellSettings(**{k: float(section[k]) for k in _KEYS if k in section})
    except (TypeError, ValueError) as error:
        raise AnalysisError(f'sensors.load_cell: {error}') from error


def chain_response(settings: LoadCellSettings, frequencies: Array) -> Array:
    """H(f) of the load-cell chain as the sensor implements it (complex, 1)."""
    b, a = LoadCellModel(settings).discrete_filter
    _, response = signal.freqz(b, a, worN=np.asarray(frequencies, dtype=float),
                               fs=settings.rate)
    return np.asarray(response)


def undo_load_cell(thrust: Array, period: float, settings: LoadCellSettings) -> Array:
    """The thrust before the load-cell chain, from its periodic phase average.

    Args:
        thrust: one cycle on the uniform grid k/n, N. period: τ, s.
        settings: the chain.
    """
    spectrum = np.fft.rfft(thrust)
    response = chain_response(settings, np.arange(spectrum.size) / period)
    keep = np.abs(response) >= MIN_GAIN
    corrected = np.zeros_like(spectrum)
    corrected[keep] = spectrum[keep] / response[keep]
    return np.fft.irfft(corrected, thrust.size)
