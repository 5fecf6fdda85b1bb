"""The bench builder's design chart: how the mount's stiffness sets the vibration and the
thrust change.

For each ratio f_n/f the compliant mount of the configuration is given the stiffness that
puts its compliant mode at f_n (:func:`bifr_model.mount.with_natural_frequency`; every
other value of the configuration is kept), the oscillatory test is simulated to steady
state (:func:`bifr_model.bench_physics.pendulum_cycle`) and the model gives
(C̄_Tv − C̄_T0)/C̄_T0 with the simulated Δv, as the paper applies its measured Δv
(:func:`bifr_model.prediction.model_cycle`). Nothing is fitted or tuned: the chart is
the physics core run over a range of one parameter.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .bench_physics import pendulum_cycle
from .config import BenchModelConfig
from .errors import InputError
from .mount import with_natural_frequency
from .normalization import reference_speed
from .prediction import model_cycle

Array = NDArray[np.float64]

CSV_COLUMNS = ('model', 'frequency_ratio', 'natural_frequency_hz', 'stiffness_n_per_m',
               'delta_v_over_v_ref', 'relative_change', 'mean_angle_deg',
               'deflection_amplitude_m')


@dataclass(frozen=True)
class ChartPoint:
    """One mount on the chart.

    Attributes:
        model: robot ``A`` or ``B``.
        frequency_ratio: f_n/f (1).
        natural_frequency: f_n (Hz), the compliant mode hanging at rest.
        stiffness: k (N/m) of the mount (the rod's 3EI/l³ for a ``rod`` mount).
        delta_v_over_v_ref: half the peak-to-peak Δv over V_ref = 2πfRΦ (1).
        relative_change: (C̄_Tv − C̄_T0)/C̄_T0 (1, a fraction).
        mean_angle: γ₀ (rad).
        deflection_amplitude: half the peak-to-peak mount deflection q (m).
    """

    model: str
    frequency_ratio: float
    natural_frequency: float
    stiffness: float
    delta_v_over_v_ref: float
    relative_change: float
    mean_angle: float
    deflection_amplitude: float

    def csv_row(self) -> list[str]:
        """The point as CSV fields in the order of :data:`CSV_COLUMNS`."""
        return [self.model, f'{self.frequency_ratio:.6g}', f'{self.natural_frequency:.6g}',
                f'{self.stiffness:.6g}', f'{self.delta_v_over_v_ref:.6g}',
                f'{self.relative_change:.6g}', f'{np.degrees(self.mean_angle):.6g}',
                f'{self.deflection_amplitude:.6g}']


def log_ratios(low: float = 0.3, high: float = 4.0, count: int = 20) -> Array:
    """``count`` log-spaced ratios f_n/f from ``low`` to ``high``."""
    if not 0.0 < low < high or isinstance(count, bool) or not isinstance(count, int) \
            or count < 2:
        raise InputError(f'ratios from {low!r} to {high!r} in {count!r} points: need '
                         f'0 < low < high and at least 2 points')
    return np.geomspace(low, high, count)


def chart_point(config: BenchModelConfig, ratio: float, samples: int = 128,
                cycles: int = 6, settle_time: float | None = None,
                block_cache: dict[Any, Any] | None = None) -> ChartPoint:
    """Simulate one mount whose compliant mode is at f_n = ratio·f (f from the config);
    ``block_cache`` shares the state-independent terms between the points.

    Args:
        ratio: f_n/f (1).
        samples: steps per flapping cycle; cycles: cycles averaged.
        settle_time: simulated time before averaging (s); default pendulum_cycle's.
    """
    f = config.bench.flapping_frequency
    mounted = with_natural_frequency(config, ratio * f)
    cycle = pendulum_cycle(mounted, samples=samples, cycles=cycles, settle_time=settle_time,
                           block_cache=block_cache)
    prediction = model_cycle(mounted, samples, f, cycle.delta_v)
    bench = mounted.bench
    if bench.mount == 'spring':
        stiffness = bench.mount_stiffness
    else:
        stiffness = (3.0 * bench.rod_youngs_modulus * np.pi * bench.rod_diameter**4 / 64.0
                     / bench.rod_length**3)
    v_ref = reference_speed(mounted.robot, f)
    return ChartPoint(config.robot.model, float(ratio), float(ratio * f), float(stiffness),
                      0.5 * float(np.ptp(cycle.delta_v)) / v_ref,
                      float(prediction.relative_change), cycle.mean_angle,
                      cycle.deflection_amplitude)


def mount_chart(config: BenchModelConfig, ratios: Array, samples: int = 128,
                cycles: int = 6, settle_time: float | None = None) -> list[ChartPoint]:
    """The chart of one robot over the ratios f_n/f (its configuration's mount kind)."""
    if config.bench.mount == 'rigid':
        raise InputError('the design chart varies a compliant mount: bench.mount must be '
                         'spring or rod, not rigid')
    cache: dict[Any, Any] = {}
    return [chart_point(config, float(r), samples, cycles, settle_time, cache) for r in ratios]
