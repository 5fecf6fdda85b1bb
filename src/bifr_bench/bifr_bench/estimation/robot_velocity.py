"""Δv at the robot from the motion-capture markers 1 & 2 (the paper's vibration velocity).

On a compliant mount the robot moves relative to the rod's line through the hinge by its
deflection q (docs/bench.md), which the hinge encoder cannot see: l·γ̇ is the velocity of
the rod's line at the robot, not the robot's. Markers 1 and 2 ride on the robot's side of
the mount (bifr_bench.sensors.mocap), so marker 2 moves at (s₂·γ̇ + q̇)·t̂ − q·γ̇·d̂ and the
robot at P = l·d̂ + q·t̂ at that plus (l − s₂)·γ̇·t̂. Per cycle:

- the bench axes x̂ (markers 5 → 6), ŷ = x̂ × d̂, ẑ = x̂ × ŷ are averaged over the cycle's
  frames (they are fixed; averaging keeps their noise out of the velocity);
- γ of every frame from d̂ = unit(p₂ − p₁), and its cycle mean γ̄; t̂ = cos γ̄·x̂ + sin γ̄·ẑ,
  d̂̄ = sin γ̄·x̂ − cos γ̄·ẑ;
- u = p₂·t̂, w = p₂·d̂̄ and γ are each fitted with a Fourier series of K harmonics
  (``delta_v_harmonics``) plus a linear trend over the cycle, and differentiated
  analytically on the phase grid;
- Δv = cos β·(u̇ + (l − s₂)·γ̇) − sin β·ẇ, the robot's velocity along its thrust axis
  e_T = cos β·t̂ − sin β·d̂.

Projecting on the cycle's mean axes instead of the instantaneous t̂(γ) errs by the square of
the swing (γ − γ̄)²/2, below 1e-4 at the presets' swing. The tracker is assumed fixed to the
stand during a cycle (velocities are taken in its frame).
"""

from __future__ import annotations

import numpy as np

from bifr_bench.estimation.cycles import evaluate_periodic
from bifr_bench.estimation.settings import EstimatorSettings
from bifr_bench.estimation.signals import SampleBuffer


def _unit(vectors: np.ndarray) -> np.ndarray:
    unit: np.ndarray = vectors / np.linalg.norm(vectors, axis=-1, keepdims=True)
    return unit


def fit_trend_periodic(times: np.ndarray, values: np.ndarray, start: float, period: float,
                       harmonics: int, phase: np.ndarray) -> np.ndarray:
    """Time derivative on ``phase`` (t/τ, shape (n,)) of a least-squares fit
    a₀ + c·θ + Σₖ aₖ cos(2πkθ) + bₖ sin(2πkθ), θ = (t − start)/period, unit/s."""
    theta = (times - start) / period
    k = np.arange(1, harmonics + 1)
    angle = 2 * np.pi * np.outer(theta, k)
    basis = np.empty((theta.size, 2 * harmonics + 2))
    basis[:, 0] = 1.0
    basis[:, 1:-1:2] = np.cos(angle)
    basis[:, 2:-1:2] = np.sin(angle)
    basis[:, -1] = theta
    coefficients, *_ = np.linalg.lstsq(basis, values, rcond=None)
    _, rates = evaluate_periodic(coefficients[:-1], phase, period)
    result: np.ndarray = rates + coefficients[-1] / period
    return result


class MarkerDeltaV:
    """The robot's Δv per cycle from markers 1, 2, 5, 6.

    Args:
        settings: l, s₂, β, the number of harmonics K.
    """

    def __init__(self, settings: EstimatorSettings):
        self.settings = settings
        distance = settings.rod_marker_distance
        # m: from marker 2 to the robot along the rod.
        self.offset = settings.rod_length - (settings.rod_length if distance is None
                                             else distance)
        # Columns: p₂ (3), p₂ − p₁ (3), p₆ − p₅ (3), tracker frame, m.
        self.frames = SampleBuffer(9)

    def add(self, stamps: np.ndarray, positions: np.ndarray) -> None:
        """Frames: stamps (k,) s; positions (k, 6, 3) m ordered by id, markers 1, 2, 5, 6
        usable."""
        p = positions
        self.frames.extend_rows(stamps, np.concatenate((p[:, 1], p[:, 1] - p[:, 0],
                                                        p[:, 5] - p[:, 4]), axis=1))

    def cycle(self, start: float, end: float, phase: np.ndarray) -> np.ndarray:
        """Δv, m/s, on the grid ``phase`` (t/τ) of the cycle [start, end] (s); NaN where
        the frames are too few for the fit (fewer than twice its parameters)."""
        s = self.settings
        harmonics = s.delta_v_harmonics
        times, columns = self.frames.window(start, end)
        inside = (times >= start) & (times <= end)
        if np.count_nonzero(inside) < 2 * (2 * harmonics + 2):
            return np.full(phase.size, np.nan)
        times = times[inside]
        data = np.column_stack([c[inside] for c in columns])
        marker, rod, horizon = data[:, 0:3], _unit(data[:, 3:6]), _unit(data[:, 6:9])
        x_hat = _unit(horizon.mean(axis=0))
        y_hat = _unit(np.cross(x_hat, _unit(rod.mean(axis=0))))
        z_hat = np.cross(x_hat, y_hat)
        gamma = np.arctan2(rod @ x_hat, -(rod @ z_hat))
        mean_gamma = float(gamma.mean())
        tangent = np.cos(mean_gamma) * x_hat + np.sin(mean_gamma) * z_hat
        along = np.sin(mean_gamma) * x_hat - np.cos(mean_gamma) * z_hat
        period = end - start

        def rate(values: np.ndarray) -> np.ndarray:
            return fit_trend_periodic(times, values, start, period, harmonics, phase)

        tangential = rate(marker @ tangent)
        if self.offset:
            tangential = tangential + self.offset * rate(gamma)
        beta = s.stroke_plane_angle
        if beta:
            tangential = np.cos(beta) * tangential - np.sin(beta) * rate(marker @ along)
        result: np.ndarray = tangential
        return result

    def trim(self, before: float) -> None:
        """Forget frames before ``before`` (s)."""
        self.frames.trim(before)
