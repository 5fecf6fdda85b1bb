"""``fit_bag``: the model fitted to the phase-averaged load-cell thrust of a fixed test.

The steady cycles' thrust and flapping angle are averaged on their common phase grid
(period: the mean period), the load cell's known frequency response is undone
(``load_cell_response``), and the history is handed to ``bifr_model.fit.fit_thrust`` with
the measured φ; the result is written as the configuration YAML the model node loads
(``model_parameters:=FILE``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from bifr_model.config import BenchModelConfig, extra_sections, read_section, save_config
from bifr_model.errors import BifrModelError, ConfigError
from bifr_model.fit import FitResult, ProgressCallback, fit_thrust
from numpy.typing import NDArray

from bifr_bench.analysis.averaging import AverageCycle, average_cycles
from bifr_bench.analysis.bagdata import BagCycles, read_cycles
from bifr_bench.analysis.errors import AnalysisError
from bifr_bench.analysis.load_cell_response import (
    LoadCellSettings,
    load_cell_settings,
    undo_load_cell,
)

Array = NDArray[np.float64]


@dataclass(frozen=True)
class BagFit:
    """A fit from one bag.

    Attributes:
        data: the bag's steady cycles.
        average: their phase average (thrust: as the load cell read it).
        thrust: the fitted history: the average's thrust with the load cell's response
            undone (or as read, without a load-cell correction), N.
        result: the fit (fitted configuration, R², RMS, model thrust on the grid).
    """

    data: BagCycles
    average: AverageCycle
    thrust: Array
    result: FitResult


@dataclass(frozen=True)
class FixedCycle:
    """The phase-averaged cycle of a fixed test, ready for a fit.

    Attributes:
        data: the bag's steady cycles. average: their phase average (thrust as read).
        thrust: the average's thrust with the load cell's response undone (or as read,
            without a load-cell correction), N.
    """

    data: BagCycles
    average: AverageCycle
    thrust: Array


def fixed_cycle(bag: Path | str, robot_model: str,
                load_cell: LoadCellSettings | None = None) -> FixedCycle:
    """Read, phase-average and correct the steady cycles of a fixed-test bag.

    Raises:
        AnalysisError: not a fixed test, another robot, or no steady cycle with a thrust.
    """
    data = read_cycles(bag)
    if data.setup != 'fixed':
        raise AnalysisError(f'{data.bag} is a recording of the {data.setup} test; bifr fit '
                            'needs a fixed test (the load cell measures the thrust history)')
    if data.robot_model != robot_model:
        raise AnalysisError(f'{data.bag} is of Model {data.robot_model}, the configuration of '
                            f'Model {robot_model}')
    average = average_cycles(data.cycles)
    if average.thrust.size == 0:
        raise AnalysisError(f'{data.bag}: its steady cycles carry no load-cell thrust')
    thrust = average.thrust if load_cell is None else \
        undo_load_cell(average.thrust, average.period, load_cell)
    return FixedCycle(data, average, thrust)


def configured_load_cell(source: Path) -> LoadCellSettings | None:
    """The load-cell chain of the configuration file ``source`` (``sensors.load_cell``).

    Returns None when the file has no such section.

    Raises:
        AnalysisError: an unreadable file, or a value the load cell refuses.
    """
    try:
        section = read_section(source, 'sensors').get('load_cell')
    except ConfigError as error:
        raise AnalysisError(str(error)) from error
    return load_cell_settings(section) if isinstance(section, dict) else None


def fit_bag(bag: Path | str, config: BenchModelConfig, *, starts: int = 4,
            max_harmonic: int | None = None, load_cell: LoadCellSettings | None = None,
            agreement: float = 1e-6, progress: ProgressCallback | None = None) -> BagFit:
    """Fit the model to the steady cycles of a fixed-test bag.

    Args:
        bag: the recording of a fixed (load-cell) test.
        config: the robot's configuration (its model options kept, e.g. a variant of
            ``bifr_model.variants``); its coefficients are the fit's first start.
        starts: starts of the multi-start fit.
        max_harmonic: low-pass the measured φ to this harmonic (None: keep every one).
        load_cell: the load-cell chain whose response is undone first (None: fit the
            thrust as read).
        agreement: the starts stop once the two best agree to this fraction of the
            thrust's RMS (``bifr_model.fit.fit_thrust``; 0: run every start).
        progress: called with a line after each start.

    Raises:
        AnalysisError: not a fixed test, another robot, no steady cycle, or a failed fit.
    """
    cycle = fixed_cycle(bag, config.robot.model, load_cell)
    data, average, thrust = cycle.data, cycle.average, cycle.thrust
    try:
        result = fit_thrust(config, average.phase, average.flapping_angle, thrust,
                            average.period, starts=starts, max_harmonic=max_harmonic,
                            agreement=agreement, progress=progress)
    except BifrModelError as error:
        raise AnalysisError(f'{data.bag}: the fit failed: {error}') from error
    if not math.isfinite(result.r_squared):
        raise AnalysisError(f'{data.bag}: the phase-averaged thrust is constant; R² is '
                            'undefined')
    return BagFit(data, average, thrust, result)


def write_parameters(fit: BagFit, path: Path, source_config: Path | None = None,
                     variant: str | None = None) -> None:
    """Write the fitted configuration for the model node (``model_parameters:=path``).

    The robot and bench sections are the input configuration's, the aerodynamics the
    fitted ones (with the model options of ``variant``, named in the header); the other
    sections of ``source_config`` (e.g. ``sensors``) are copied, so the file also serves as
    a ``config_file``.
    """
    result = fit.result
    header = (f'Model {fit.data.robot_model} fitted by `bifr fit` to {fit.data.bag}'
              + (f' (model variant {variant})' if variant else '') + '\n'
              f'{fit.average.count} steady cycles phase-averaged, f = '
              f'{fit.average.frequency:.4f} Hz, {fit.average.phase.size} phase samples, '
              f'load-cell response '
              f'{"undone" if fit.thrust is not fit.average.thrust else "kept"}\n'
              f'R² = {result.r_squared:.6f}, RMS residual = {result.rms:.3e} N, '
              f'{result.evaluations} model evaluations over {result.starts} starts\n'
              f'use: model_parameters:={path}')
    extra = extra_sections(source_config) if source_config is not None else None
    path.parent.mkdir(parents=True, exist_ok=True)
    save_config(result.config, path, extra_sections=extra, header=header)
