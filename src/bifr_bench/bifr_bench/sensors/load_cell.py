"""The load cell: a uni-axial force sensor on an aluminium mount, read through a DAQ.

The chain from the mount's force to the number the DAQ delivers:

1. the mount and cell, a second-order system (natural frequency f_n, damping ratio ζ) with
   unit static gain: what the cell feels rings at f_n after a sharp change;
2. the analog anti-aliasing low-pass in front of the DAQ, a Butterworth filter of order 2
   at f_c;
3. the cell's offset, a slow linear drift and white measurement noise.

Both filters have unit DC gain, so the mean over whole cycles is the mean force plus offset
and drift: the tare removes the offset.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np
from scipy import signal

from bifr_bench.parameters import check_fields, out_of_range, setting


@dataclass(frozen=True)
class LoadCellSettings:
    """Parameters of the load-cell chain.

    The load_cell node's parameters are made from the fields' metadata
    (:func:`bifr_bench.parameters.setting`).

    Attributes:
        rate: DAQ sampling rate, Hz.
        mount_natural_frequency: f_n of the mount and cell, Hz.
        mount_damping_ratio: ζ of the mount, 1.
        filter_cutoff: cut-off of the analog low-pass, Hz (below rate/2).
        noise: standard deviation of the white noise, N.
        offset: force read at zero load before tare, N.
        drift: slow drift of the offset, N/s.
    """

    rate: float = setting(1000.0, 'DAQ sampling rate', 'Hz', minimum=1.0, maximum=20000.0)
    mount_natural_frequency: float = setting(250.0, 'natural frequency of mount and cell',
                                             'Hz', minimum=1.0, maximum=1e5)
    mount_damping_ratio: float = setting(0.05, 'damping ratio of mount and cell', '1',
                                         minimum=1e-4, maximum=10.0)
    filter_cutoff: float = setting(100.0, 'cut-off of the analog low-pass before the DAQ',
                                   'Hz', minimum=0.1, maximum=1e4)
    noise: float = setting(5e-4, 'standard deviation of the measurement noise', 'N',
                           minimum=0.0, maximum=10.0)
    offset: float = setting(0.05, 'reading at zero load before tare', 'N', minimum=-100.0,
                            maximum=100.0)
    drift: float = setting(2e-6, 'slow drift of the offset', 'N/s', minimum=-1.0,
                           maximum=1.0)

    def __post_init__(self) -> None:
        # Each field's own range: its metadata, one source with the node's parameters.
        check_fields(self, out_of_range('load cell'))
        if not self.filter_cutoff < self.rate / 2:
            raise ValueError(f'load cell filter_cutoff = {self.filter_cutoff!r} Hz must be '
                             f'below half the rate ({self.rate / 2:g} Hz)')


class LoadCellModel:
    """Turns the mount force, sampled at the DAQ rate, into load-cell readings.

    Args:
        settings: the chain's parameters.
        seed: seed of the noise (same seed, same readings).
    """

    def __init__(self, settings: LoadCellSettings, seed: int = 0):
        self.settings = settings
        wn = 2 * np.pi * settings.mount_natural_frequency
        mount = ([wn**2], [1.0, 2 * settings.mount_damping_ratio * wn, wn**2])
        lowpass = signal.butter(2, 2 * np.pi * settings.filter_cutoff, analog=True)
        numerator = np.polymul(mount[0], lowpass[0])
        denominator = np.polymul(mount[1], lowpass[1])
        # First-order hold: the mount force is smooth between DAQ samples.
        b, a, _ = signal.cont2discrete((numerator, denominator), 1 / settings.rate,
                                       method='foh')
        self._b = np.ravel(b)
        self._a = np.ravel(a)
        self._state = np.zeros(max(len(self._a), len(self._b)) - 1)
        self._rng = np.random.default_rng(seed)

    @property
    def discrete_filter(self) -> tuple[np.ndarray, np.ndarray]:
        """(b, a): the chain's discrete transfer function at the DAQ rate (lfilter form)."""
        return self._b.copy(), self._a.copy()

    def read(self, times: np.ndarray, mount_force: np.ndarray) -> np.ndarray:
        """Readings at ``times`` (s, DAQ clock) for the mount force there (N), shape (n,)."""
        filtered, self._state = signal.lfilter(self._b, self._a, mount_force, zi=self._state)
        noise = self._rng.normal(0.0, self.settings.noise, len(filtered)) \
            if self.settings.noise > 0 else 0.0
        return np.asarray(filtered + self.settings.offset
                          + self.settings.drift * np.asarray(times) + noise)


def tare_window(noise: float, rate: float, run_statistical_error: float,
                ratio: float = 1.0 / 3.0) -> float:
    """Length of each zero's window, s, so that the zero's noise is at most ``ratio`` of the
    run's statistical error.

    Linear interpolation between two zeros of n readings each, at the middle of the run,
    has the noise σ/√(2n) (white noise σ per reading); σ/√(2n) <= ratio·u_run gives
    n >= σ²/(2·ratio²·u_run²). For a run whose error is the white noise itself,
    u_run = σ/√(rate·T_run), this is 4.5·T_run at ratio 1/3.

    Args:
        noise: σ, N, standard deviation of a reading.
        rate: readings per second, Hz.
        run_statistical_error: u_run, N, statistical standard error of the run's mean.
        ratio: largest zero noise, as a fraction of u_run.
    """
    if not (noise > 0 and rate > 0 and run_statistical_error > 0 and ratio > 0):
        raise ValueError('noise, rate, run_statistical_error and ratio must be > 0')
    return noise ** 2 / (2.0 * ratio ** 2 * run_statistical_error ** 2) / rate


class Tare:
    """Zeroes a force sensor: the mean of its last readings becomes the new zero.

    Args:
        window: number of readings averaged (e.g. 0.2 s at the DAQ rate).
    """

    def __init__(self, window: int):
        if window < 1:
            raise ValueError(f'tare window must be >= 1 reading, got {window!r}')
        self._recent: deque[float] = deque(maxlen=window)
        self._stamps: deque[float] = deque(maxlen=window)
        self.offset = 0.0

    def add(self, readings: np.ndarray, stamps: np.ndarray | None = None) -> None:
        """Remember the latest raw readings (and their stamps, s)."""
        readings = np.asarray(readings, dtype=float)
        self._recent.extend(readings.tolist())
        self._stamps.extend((np.full(readings.size, np.nan) if stamps is None
                             else np.asarray(stamps, dtype=float)).tolist())

    def read(self) -> tuple[float, float, float, int]:
        """The zero the remembered readings give, without applying it.

        Returns:
            (zero N: their mean, its standard uncertainty N (batch means), the middle of
            their stamps s (NaN without stamps), their number).

        Raises:
            RuntimeError: no reading arrived yet.
        """
        if not self._recent:
            raise RuntimeError('no load-cell reading yet to tare with')
        from bifr_bench.estimation.uncertainty import zero_standard_uncertainty

        readings = np.array(self._recent)
        stamps = np.array(self._stamps)
        middle = 0.5 * (stamps[0] + stamps[-1])
        return float(readings.mean()), zero_standard_uncertainty(readings), float(middle), \
            readings.size

    def tare(self) -> float:
        """Set the zero to the mean of the remembered readings and return it (N).

        Raises:
            RuntimeError: no reading arrived yet.
        """
        self.offset = self.read()[0]
        return self.offset

    def apply(self, readings: np.ndarray) -> np.ndarray:
        """Return the readings with the zero subtracted."""
        return np.asarray(readings, dtype=float) - self.offset
