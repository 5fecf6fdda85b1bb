"""The report's figures, drawn with matplotlib's object-oriented API on the Agg canvas.

No pyplot and no display: every function returns a ``matplotlib.figure.Figure`` that
:func:`png_bytes` renders headless. Axes carry quantities with units, and every figure a
legend.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from io import BytesIO
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter
from numpy.typing import NDArray

Array = NDArray[np.float64]

SETUP_STYLE: dict[str, dict[str, Any]] = {
    'fixed': dict(color='tab:blue', marker='o', label='fixed test (load cell)'),
    'oscillatory': dict(color='tab:red', marker='s', label='oscillatory test (pendulum)')}
DPI = 110


@dataclass(frozen=True)
class CoefficientPoint:
    """One test's mean thrust coefficient.

    Attributes:
        setup: ``'fixed'`` or ``'oscillatory'``. frequency: f, Hz.
        value: C̄_T, 1. standard_error: across cycles, 1.
        uncertainty: combined standard uncertainty u_c(C̄_T), 1 (NaN: not known).
        statistical: its statistical part, 1.
    """

    setup: str
    frequency: float
    value: float
    standard_error: float
    uncertainty: float = float('nan')
    statistical: float = float('nan')


def _figure(width: float = 7.0, height: float = 4.2) -> Figure:
    figure = Figure(figsize=(width, height), dpi=DPI, layout='constrained')
    FigureCanvasAgg(figure)
    return figure


def png_bytes(figure: Figure) -> bytes:
    """Render a figure as PNG (Agg, no display)."""
    buffer = BytesIO()
    figure.savefig(buffer, format='png', dpi=DPI)
    return buffer.getvalue()


def save_png(figure: Figure, path: Path) -> bytes:
    """Write a figure to ``path`` as PNG and return the bytes."""
    data = png_bytes(figure)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)
    return data


def fit_figure(phase: Array, measured: Array, spread: Array, model: Array, r_squared: float,
               title: str, model_label: str = 'fitted model',
               corrected: Array | None = None) -> Figure:
    """Model thrust against the phase-averaged load-cell thrust over one cycle.

    Args:
        phase: t/τ. measured: load-cell thrust, N. spread: its standard deviation across
            cycles, N. model: model thrust, N. r_squared: R² of the model.
        title: the figure's title. model_label: legend entry of the model curve.
        corrected: the load-cell thrust with the cell's response undone (the fitted
            history), N; None: not drawn.
    """
    figure = _figure()
    axes = figure.add_subplot()
    mN = 1e3
    axes.fill_between(phase, (measured - spread) * mN, (measured + spread) * mN,
                      color='tab:blue', alpha=0.2, linewidth=0,
                      label='load cell ± 1 s.d. across cycles')
    axes.plot(phase, measured * mN, color='tab:blue', linewidth=2,
              label='load cell, phase average')
    if corrected is not None:
        axes.plot(phase, corrected * mN, color='tab:green', linewidth=1.5,
                  label='load cell, its response undone (fitted)')
    axes.plot(phase, model * mN, color='black', linestyle='--', linewidth=1.5,
              label=f'{model_label} (R² = {r_squared:.4f})')
    axes.set_xlabel('t/τ (1)')
    axes.set_ylabel('thrust T (mN)')
    axes.set_xlim(0.0, 1.0)
    axes.set_title(title)
    axes.grid(True, alpha=0.3)
    axes.legend(loc='best', fontsize='small')
    return figure


def coefficient_vs_frequency_figure(robot_model: str, points: Sequence[CoefficientPoint]
                                    ) -> Figure:
    """C̄_T against f for one robot: the fixed and the oscillatory tests on one axis.

    Error bars: the combined standard uncertainty (k = 1; thin, with caps) and its
    statistical part (thick, no caps); where no budget is known, the standard error across
    cycles. The axis spans at least ±5 % of the mean, so that a difference is seen at its
    size rather than filling the plot.
    """
    figure = _figure()
    axes = figure.add_subplot()
    spans: list[float] = []
    for setup, style in SETUP_STYLE.items():
        mine = sorted((p for p in points if p.setup == setup), key=lambda p: p.frequency)
        if not mine:
            continue
        total = [p.uncertainty if np.isfinite(p.uncertainty) else p.standard_error
                 for p in mine]
        x, y = [p.frequency for p in mine], [p.value for p in mine]
        axes.errorbar(x, y, yerr=total, capsize=4, linewidth=1.5, markersize=6, **style)
        statistical = [p.statistical if np.isfinite(p.statistical) else 0.0 for p in mine]
        axes.errorbar(x, y, yerr=statistical, fmt='none', elinewidth=4, capsize=0,
                      color=style.get('color'), alpha=0.6)
        spans.extend(v + sign * u for v, u in zip(y, total, strict=True) for sign in (-1, 1))
    if spans:
        centre = float(np.mean(spans))
        half = max(0.05 * abs(centre), 0.55 * (max(spans) - min(spans)))
        axes.set_ylim(centre - half, centre + half)
    axes.set_xlabel('flapping frequency f (Hz)')
    axes.set_ylabel('mean thrust coefficient C̄_T (1)')
    axes.set_title(f'Model {robot_model}: C̄_T vs f (bars: total standard uncertainty; '
                   'thick: statistical part)', fontsize='medium')
    axes.grid(True, alpha=0.3)
    frequencies = [p.frequency for p in points]
    if frequencies and max(frequencies) - min(frequencies) < 0.5:
        centre = float(np.mean(frequencies))
        axes.set_xlim(centre - 1.0, centre + 1.0)
    axes.legend(loc='best', fontsize='small')
    return figure


def vibration_figure(robot_model: str, phase: Array, delta_v: Array, flapping_rate: Array,
                     stations: Sequence[float], wing_length: float, reference_speed: float,
                     frequency: float) -> Figure:
    """Δv/V_ref beside r·φ̇/V_ref over one cycle, one panel per spanwise station.

    Args:
        phase: t/τ. delta_v: Δv, m/s. flapping_rate: φ̇, rad/s (phase averages).
        stations: r/R of the stations. wing_length: R, m.
        reference_speed: V_ref = 2πfRΦ, m/s. frequency: f, Hz (for the title).
    """
    figure = _figure(7.0, 2.2 + 2.3 * len(stations))
    panels = figure.subplots(len(stations), 1, sharex=True, squeeze=False)[:, 0]
    for axes, station in zip(panels, stations, strict=False):
        # one shared axis, as the paper compares them: a Δv twenty times smaller than r·φ̇
        # must look twenty times smaller
        axes.axhline(0.0, color='grey', linewidth=0.8)
        axes.plot(phase, station * wing_length * flapping_rate / reference_speed,
                  color='tab:blue', linewidth=2, label=f'r·φ̇/V_ref at r = {station:.0%} R')
        axes.plot(phase, delta_v / reference_speed, color='tab:red', linewidth=2,
                  label='Δv/V_ref')
        axes.set_ylabel('velocity / V_ref (1)')
        _align_zero(axes)
        axes.set_title(f'{station:.0%} of the span (r = {1e3 * station * wing_length:.1f} mm)',
                       fontsize='medium')
        axes.grid(True, alpha=0.3)
        axes.legend(loc='upper right', fontsize='small')
    panels[-1].set_xlabel('t/τ (1)')
    panels[-1].set_xlim(0.0, 1.0)
    figure.suptitle(f'Model {robot_model}, oscillatory test, f = {frequency:.2f} Hz, '
                    f'V_ref = 2πfRΦ = {reference_speed:.2f} m/s', fontsize='medium')
    return figure


def _align_zero(*axes_list: object) -> None:
    """Scale y axes symmetric about 0 (so that the zeros of twin axes line up)."""
    for axes in axes_list:
        low, high = axes.get_ylim()  # type: ignore[attr-defined]
        bound = max(abs(low), abs(high)) * 1.05
        axes.set_ylim(-bound, bound)  # type: ignore[attr-defined]


def coefficient_profile_figure(robot_model: str, phase: Array, ct0: Array, ctv: Array,
                               mean_ct0: float, mean_ctv: float, frequency: float,
                               cycles: int) -> Figure:
    """The model's C_T0 and C_Tv over one cycle of the oscillatory test, with their means."""
    figure = _figure()
    axes = figure.add_subplot()
    axes.plot(phase, ct0, color='tab:blue', linewidth=2, label='C_T0 (no vibration)')
    axes.plot(phase, ctv, color='tab:red', linewidth=2, label='C_Tv (measured Δv)')
    axes.axhline(mean_ct0, color='tab:blue', linestyle='--', linewidth=1.2,
                 label=f'C̄_T0 = {mean_ct0:.5f}')
    axes.axhline(mean_ctv, color='tab:red', linestyle=':', linewidth=1.5,
                 label=f'C̄_Tv = {mean_ctv:.5f} ({100 * (mean_ctv - mean_ct0) / mean_ct0:+.2f} %)')
    axes.set_xlabel('t/τ (1)')
    axes.set_ylabel('thrust coefficient C_T (1)')
    axes.set_xlim(0.0, 1.0)
    axes.set_title(f"Model {robot_model}: model on the oscillatory test's cycles, "
                   f'f = {frequency:.2f} Hz, {cycles} cycles averaged', fontsize='medium')
    axes.grid(True, alpha=0.3)
    axes.legend(loc='best', fontsize='small')
    return figure


@dataclass(frozen=True)
class MountChartSeries:
    """One robot's design chart.

    Attributes:
        robot_model: ``A`` or ``B``. frequency_ratio: f_n/f, 1. delta_v: Δv/V_ref (half
        peak-to-peak), 1. relative_change: (C̄_Tv − C̄_T0)/C̄_T0, 1.
        preset_ratio: f_n/f of the configuration's own mount (None: not marked).
    """

    robot_model: str
    frequency_ratio: Array
    delta_v: Array
    relative_change: Array
    preset_ratio: float | None = None


def mount_chart_figure(series: Sequence[MountChartSeries], frequency: float) -> Figure:
    """Δv/V_ref and the thrust change against the mount's natural frequency f_n/f."""
    figure = _figure(7.0, 6.4)
    top, bottom = figure.subplots(2, 1, sharex=True)
    colors = {'A': 'tab:blue', 'B': 'tab:orange'}
    for item in series:
        style = dict(color=colors.get(item.robot_model, 'tab:grey'), marker='o',
                     markersize=4, linewidth=1.5)
        top.plot(item.frequency_ratio, item.delta_v, label=f'Model {item.robot_model}',
                 **style)
        bottom.plot(item.frequency_ratio, 100.0 * item.relative_change,
                    label=f'Model {item.robot_model}', **style)
        if item.preset_ratio is not None:
            for axes in (top, bottom):
                axes.axvline(item.preset_ratio, color=style['color'], linestyle=':',
                             linewidth=1.2)
    top.axhline(0.1, color='grey', linestyle='--', linewidth=0.8, label='Δv = 0.1 V_ref')
    bottom.axhline(0.0, color='grey', linewidth=0.8)
    top.set_yscale('log')
    top.set_ylabel('Δv/V_ref (half peak-to-peak, 1)')
    bottom.set_ylabel('(C̄_Tv − C̄_T0)/C̄_T0 (%)')
    bottom.set_xscale('log')
    plain = FuncFormatter(lambda value, _: f'{value:g}')
    bottom.xaxis.set_major_formatter(plain)
    bottom.xaxis.set_minor_formatter(plain)
    bottom.set_xlabel('mount natural frequency / flapping frequency, f_n/f (1)')
    for axes in (top, bottom):
        axes.grid(True, which='both', alpha=0.3)
        axes.legend(loc='best', fontsize='small')
    figure.suptitle(f'Design chart of the compliant mount, f = {frequency:g} Hz '
                    f'(dotted: the shipped presets)', fontsize='medium')
    return figure
