"""Thrust coefficient C_T = T / (½ρ(2πfRΦ)²SN), cycle means and relative change.

Φ is the stroke of one wing: Φ = 2φ₀ with N = 2 for Model A and Φ = φ₀ with N = 4 for
Model B (the paper); φ₀, R, S and N are taken from the robot configuration, not from the
measured flapping angle, so that the normalisation is one constant per robot and frequency.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .config import RobotConfig
from .errors import InputError


def reference_speed(robot: RobotConfig, frequency: float) -> float:
    """V_ref = 2πfRΦ (m/s), the paper's reference speed of the normalisation.

    It is not the largest wing-tip speed: with the stroke Φ (peak to peak) the tip speed is
    R·(Φ/2)·|p′(θ)|·2πf, at most 0.5·V_ref for the sinusoid (max |p′| = 1) and 0.572·V_ref
    for the shipped crank-rocker 1 : 4 : 2.5 : 4 (max |p′| = 1.145). V_ref = 2πfRΦ is kept
    because the paper normalises with it.
    """
    return 2.0 * np.pi * frequency * robot.wing_length * robot.stroke_amplitude


def thrust_scale(robot: RobotConfig, air_density: float, frequency: float) -> float:
    """½ρV_ref²SN (N), the thrust that corresponds to C_T = 1."""
    if not frequency > 0.0:
        raise InputError(f'frequency = {frequency!r} must be positive (Hz)')
    speed = reference_speed(robot, frequency)
    return 0.5 * air_density * speed * speed * robot.wing_area * robot.wing_count


def thrust_coefficient(thrust: ArrayLike, robot: RobotConfig, air_density: float,
                       frequency: float) -> NDArray[np.float64]:
    """C_T of a thrust T (N), any shape."""
    return np.asarray(thrust, dtype=float) / thrust_scale(robot, air_density, frequency)


def cycle_mean(values: ArrayLike) -> float:
    """Mean over one cycle of uniformly sampled values (the end point not repeated).

    For a periodic signal on a uniform grid this is the trapezoidal rule, which is
    spectrally accurate.
    """
    x = np.asarray(values, dtype=float)
    if x.ndim != 1 or x.size == 0:
        raise InputError(f'values must be a non-empty 1-D array, got shape {x.shape}')
    return float(np.mean(x))


def relative_change(mean_with_vibration: float, mean_without: float) -> float:
    """(C̄_Tv − C̄_T0)/C̄_T0 (a fraction; multiply by 100 for percent)."""
    if mean_without == 0.0:
        raise InputError('the mean thrust coefficient without vibration is 0: '
                         'the relative change is undefined')
    return (mean_with_vibration - mean_without) / mean_without
