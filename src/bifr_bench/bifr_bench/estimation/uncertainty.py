"""The uncertainty budget of a mean thrust and its C_T, in the terms of the GUM.

Every term is a standard uncertainty (k = 1) in the unit of the result, its contribution
|c_i|·u(x_i) (c_i: sensitivity coefficient); the terms are uncorrelated and add in
quadrature, u_c = √Σ u_i². docs/estimator.md lists each term, its formula and its size in
the default run.

Statistical part. Neighbouring cycles are not independent (a pendulum still swinging
slowly, a drift), so s/√N would understate the error of the mean; the standard error is
corrected by the integrated autocorrelation time of the per-cycle values (Geyer's initial
positive sequence estimator), never below s/√N.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np


def correlated_standard_error(values: np.ndarray) -> float:
    """Standard error of the mean of a correlated sequence, s·√(τ_int/N), in its unit.

    τ_int = 1 + 2Σρ_k, the sum of the sample autocorrelations ρ_k cut where Geyer's pairs
    ρ_{2m} + ρ_{2m+1} stop being positive (lags up to N/4); τ_int is floored at 1 so that a
    chance anticorrelation never shrinks the error below s/√N. NaN below two values.
    """
    x = np.asarray(values, dtype=float)
    n = x.size
    if n < 2:
        return math.nan
    centred = x - x.mean()
    variance = float(np.dot(centred, centred)) / n
    if variance == 0.0:
        return 0.0
    max_lag = n // 4
    rho = [1.0] + [float(np.dot(centred[:-k], centred[k:])) / (n * variance)
                   for k in range(1, max_lag + 1)]
    tau = -1.0
    for m in range(0, len(rho) - 1, 2):
        pair = rho[m] + rho[m + 1]
        if pair <= 0.0:
            break
        tau += 2.0 * pair
    tau = max(1.0, tau)
    sample_variance = variance * n / (n - 1)
    return math.sqrt(tau * sample_variance / n)


def zero_standard_uncertainty(readings: np.ndarray, batches: int = 20) -> float:
    """Standard uncertainty of the mean of the readings taken at rest (a zero), N.

    Batch means: the window is cut into ``batches`` consecutive batches and the standard
    error of their mean is taken, so that noise correlated over less than a batch (the
    anti-aliasing filter, mount ringing) is counted correctly. The scatter is taken about a
    straight line through the batch means: a drift within the window is not noise (the
    zero stands for the window's middle, where a linear drift's mean is). Fewer readings
    than ``2·batches``: s/√n. NaN below two readings.
    """
    x = np.asarray(readings, dtype=float)
    n = x.size
    if n < 2:
        return math.nan
    if n < 2 * batches:
        return float(np.std(x, ddof=1) / math.sqrt(n))
    size = n // batches
    means = x[:size * batches].reshape(batches, size).mean(axis=1)
    index = np.arange(batches, dtype=float)
    residuals = means - np.polyval(np.polyfit(index, means, 1), index)
    return float(math.sqrt(np.dot(residuals, residuals) / (batches - 2) / batches))


@dataclass(frozen=True)
class LoadCellZero:
    """One zero of the load cell read with the motor off (a tare, or the check after a run).

    Attributes:
        time: s, middle of the window of readings.
        residual: N, mean over the window of the readings as published after this zero
            (0 for a tare that was applied; the drift since the tare for a check).
        uncertainty: N, standard uncertainty of that mean.
    """

    time: float
    residual: float
    uncertainty: float


@dataclass(frozen=True)
class ZeroCorrection:
    """The load-cell zero correction of a fixed-test mean, and its uncertainty terms.

    Attributes:
        before, after: the zeros before and after the cycles (None: not read).
        correction: N, subtracted from the mean force: the zero interpolated linearly
            between the two zeros at the mean time of the cycles (the zero before alone
            without a zero after).
        drift_rate: N/s, (r_after − r_before)/(t_after − t_before) (NaN without both).
        zero_uncertainty: N, of the interpolated zero, √((1−a)²u_b² + a²u_a²).
        drift_uncertainty: N, the drift residual: 0 when both zeros are read (the linear
            correction removes a linear drift exactly); otherwise the assumed drift rate
            bound times the time since the zero.
    """

    before: LoadCellZero | None
    after: LoadCellZero | None
    correction: float
    drift_rate: float
    zero_uncertainty: float
    drift_uncertainty: float

    @property
    def drift_corrected(self) -> bool:
        """Whether both zeros were read and the drift between them is corrected."""
        return self.before is not None and self.after is not None


def zero_correction(before: LoadCellZero | None, after: LoadCellZero | None,
                    mean_time: float, drift_bound: float) -> ZeroCorrection:
    """The correction of a mean force whose cycles are centred at ``mean_time`` (s).

    Args:
        before: the last zero read before the first cycle (None: none).
        after: the first zero read after the last cycle (None: none yet).
        mean_time: s, mean of the cycles' mid times.
        drift_bound: N/s, standard uncertainty of the drift rate when it is not measured.
    """
    if before is not None and after is not None and after.time > before.time:
        a = (mean_time - before.time) / (after.time - before.time)
        rate = (after.residual - before.residual) / (after.time - before.time)
        return ZeroCorrection(
            before, after, before.residual + a * (after.residual - before.residual), rate,
            math.hypot((1.0 - a) * before.uncertainty, a * after.uncertainty), 0.0)
    if before is not None:
        return ZeroCorrection(before, None, before.residual, math.nan, before.uncertainty,
                              drift_bound * abs(mean_time - before.time))
    return ZeroCorrection(None, None, 0.0, math.nan, 0.0, math.nan)


def budget_total(terms: dict[str, float]) -> float:
    """Combined standard uncertainty √Σu_i² of uncorrelated terms (NaN if any is NaN)."""
    return math.sqrt(sum(u * u for u in terms.values()))


def relative_change_uncertainty(change: float, relative_terms: list[float]) -> float:
    """u of a relative change r − 1 of a ratio r, from the ratio's relative terms, 1.

    The ratio C_T,osc/C_T,fixed = (T_osc/T_fix)·(f_fix/f_osc)²: what both tests share
    (ρ, R, Φ, S, N and the f-dependence of the normalization) cancels and is not a term;
    the relative terms are u(T_osc)/T_osc, u(T_fix)/T_fix, 2u(f_osc)/f_osc, 2u(f_fix)/f_fix.
    """
    return (1.0 + change) * math.sqrt(sum(t * t for t in relative_terms))


#: Where the oscillatory test's Δv comes from: the hinge encoder (l·γ̇, rigid mount) or the
#: markers 1 & 2 riding with the robot (a compliant mount; estimation.robot_velocity).
DELTA_V_SOURCES = ('encoder', 'markers')


def delta_v_relative_uncertainty(source: str, rod_length: float, rod_length_uncertainty: float,
                                 encoder_gain: float, marker_gain: float,
                                 marker_distance: float | None = None) -> float:
    """u(Δv)/Δv, 1: the relative standard uncertainty of the measured Δv's amplitude.

    The model-predicted change takes its u from the model re-run with Δv scaled by
    1 + u(Δv)/Δv (docs/estimator.md); the terms are those of the sensor that gave Δv:

    - ``'encoder'``: Δv = l·γ̇, √((u(l)/l)² + g_enc²), g_enc the differentiator's pass band
      at 2f, 4f (``uncertainty.delta_v_gain``);
    - ``'markers'``: Δv = u̇₂ + (l − s₂)·γ̇ (marker 2's velocity along the thrust axis,
      extrapolated over the arm l − s₂ to the robot): √((u(l)·(l − s₂)/l²)² + g_mk²). l
      enters only through the arm, whose share of Δv is taken as that of the rod's line,
      (l − s₂)/l (ASSUMPTION: the arm measured with the rod's ruler, u = u(l)); g_mk
      (``uncertainty.delta_v_marker_gain``) holds the harmonics the per-cycle fit leaves
      out and the tracker's scale. The encoder's differentiator does not enter.

    Args:
        source: one of DELTA_V_SOURCES.
        rod_length: l, m. rod_length_uncertainty: u(l), m.
        encoder_gain: g_enc, 1. marker_gain: g_mk, 1.
        marker_distance: s₂, m from the hinge to marker 2 (None: at the robot, s₂ = l).

    Raises:
        ValueError: an unknown source.
    """
    if source == 'encoder':
        return math.hypot(rod_length_uncertainty / rod_length, encoder_gain)
    if source == 'markers':
        arm = rod_length - (rod_length if marker_distance is None else marker_distance)
        return math.hypot(rod_length_uncertainty * arm / rod_length ** 2, marker_gain)
    raise ValueError(f'delta_v source {source!r}: must be one of {", ".join(DELTA_V_SOURCES)}')


def configured_delta_v_uncertainty(source: str, rod_length: float,
                                   uncertainty: Mapping[str, Any],
                                   mocap: Mapping[str, Any]) -> float:
    """:func:`delta_v_relative_uncertainty` from a configuration file's sections.

    Args:
        source: one of DELTA_V_SOURCES.
        rod_length: l, m.
        uncertainty: the ``uncertainty`` section (``rod_length``, ``delta_v_gain``,
            ``delta_v_marker_gain``; a missing key is 0).
        mocap: the ``sensors.mocap`` section (``rod_marker_distances``: s₁, s₂).
    """
    distances = mocap.get('rod_marker_distances')
    return delta_v_relative_uncertainty(
        source, rod_length, float(uncertainty.get('rod_length', 0.0)),
        float(uncertainty.get('delta_v_gain', 0.0)),
        float(uncertainty.get('delta_v_marker_gain', 0.0)),
        float(distances[1]) if distances is not None else None)
