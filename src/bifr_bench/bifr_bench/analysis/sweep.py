"""A frequency sweep: the fixed and oscillatory tests of each robot at each frequency.

One bag per run, ``SWEEP_DIR/bags/<setup>_<model>_<f>Hz`` (e.g. ``fixed_A_6.00Hz``), each
run by ``bifr_bench.experiments.series.run_experiment`` with ``frequency:=F``. A run whose
bag exists is skipped (its result read from the bag) unless ``force``, so an interrupted
sweep resumes where it stopped.
"""

from __future__ import annotations

import math
import shutil
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from bifr_bench.analysis.errors import AnalysisError
from bifr_bench.analysis.runs import FREQUENCY_TOLERANCE
from bifr_bench.bag.errors import BagError
from bifr_bench.experiments.results import ExperimentResult, ResultError, read_result
from bifr_bench.experiments.series import ExperimentError, ExperimentPlan

Runner = Callable[[ExperimentPlan, Callable[[str], None]], ExperimentResult]


@dataclass(frozen=True)
class SweepRun:
    """One run of a sweep: a test at a nominal frequency.

    Attributes:
        frequency: the commanded f, Hz. plan: what ``run_experiment`` runs.
    """

    frequency: float
    plan: ExperimentPlan


@dataclass(frozen=True)
class SweepOutcome:
    """What became of a run.

    Attributes:
        run: the run. status: ``'ran'``, ``'skipped'`` (bag existed) or ``'failed'``.
        result: the test's result (None when it failed). message: why it failed ('' else).
        seconds: wall time of the run.
    """

    run: SweepRun
    status: str
    result: ExperimentResult | None
    message: str
    seconds: float


def run_name(setup: str, robot_model: str, frequency: float) -> str:
    """``fixed_A_6.00Hz``: the name of a run's bag and log."""
    return f'{setup}_{robot_model}_{frequency:.2f}Hz'


def plan_sweep(output: Path, frequencies: Sequence[float], models: Sequence[str],
               setups: Sequence[str], steady_cycles: int,
               launch_arguments: Sequence[str] = ()) -> list[SweepRun]:
    """Every run of a sweep, frequency by frequency, then robot, then setup.

    Raises:
        AnalysisError: a frequency that is not positive, twice the same frequency, two
            within FREQUENCY_TOLERANCE of each other, or a ``frequency:=`` among the launch
            arguments.
    """
    if not frequencies:
        raise AnalysisError('no frequency to sweep')
    for f in frequencies:
        if not (math.isfinite(f) and f > 0.0):
            raise AnalysisError(f'frequency {f:g} Hz: must be a positive number')
    names = [f'{f:.2f}' for f in frequencies]
    if len(set(names)) != len(names):
        raise AnalysisError(f'frequencies {" ".join(names)}: one is given twice')
    ordered = sorted(frequencies)
    for low, high in zip(ordered, ordered[1:], strict=False):
        if high - low <= FREQUENCY_TOLERANCE * high:
            raise AnalysisError(f'frequencies {low:g} and {high:g} Hz lie within '
                                f'{FREQUENCY_TOLERANCE:.0%} of each other: the report would '
                                'take them for one frequency')
    if any(a.startswith('frequency:=') for a in launch_arguments):
        raise AnalysisError('frequency:= is set by the sweep; give --frequencies instead')
    runs = []
    for f in frequencies:
        for model in models:
            for setup in setups:
                name = run_name(setup, model, f)
                runs.append(SweepRun(f, ExperimentPlan(
                    model, setup, output / 'bags' / name, output / 'logs' / f'{name}.log',
                    steady_cycles, (f'frequency:={f:g}', *launch_arguments))))
    return runs


def run_sweep(runs: Sequence[SweepRun], runner: Runner, force: bool = False,
              progress: Callable[[str], None] = print) -> list[SweepOutcome]:
    """Run (or skip) every run; a failed run is reported and the sweep goes on.

    Args:
        runs: from :func:`plan_sweep`.
        runner: runs one plan, e.g. ``run_experiment``.
        force: rerun runs whose bag exists (the old bag is deleted first).
        progress: called with each progress line.
    """
    outcomes = []
    for number, run in enumerate(runs, start=1):
        plan = run.plan
        head = (f'[{number}/{len(runs)}] {plan.setup} test of Model {plan.robot_model} at '
                f'{run.frequency:g} Hz')
        start = time.monotonic()
        if plan.bag.exists() and not force:
            try:
                result = read_result(plan.bag, plan.steady_cycles)
            except (BagError, ResultError) as error:
                message = f'{error}; --force reruns it'
                progress(f'{head}: bag exists but holds no result: {message}')
                outcomes.append(SweepOutcome(run, 'failed', None, message, 0.0))
                continue
            progress(f'{head}: skipped, {plan.bag} exists')
            outcomes.append(SweepOutcome(run, 'skipped', result, '', 0.0))
            continue
        if plan.bag.exists():
            shutil.rmtree(plan.bag)
        progress(f'{head} -> {plan.bag}')
        try:
            result = runner(plan, lambda line: progress(line))
        except (ExperimentError, ResultError, BagError) as error:
            progress(f'  failed: {error}')
            outcomes.append(SweepOutcome(run, 'failed', None, str(error),
                                         time.monotonic() - start))
            continue
        seconds = time.monotonic() - start
        progress(f'  done in {seconds:.0f} s: C_T = {result.thrust_coefficient:.5f} '
                 f'± {result.thrust_coefficient_uncertainty:.5f} over '
                 f'{result.cycle_count} cycles at {result.flapping_frequency:.3f} Hz')
        outcomes.append(SweepOutcome(run, 'ran', result, '', seconds))
    return outcomes


def summary_table(outcomes: Sequence[SweepOutcome]) -> str:
    """The sweep's runs as a Markdown table."""
    lines = ['| model | setup | f set (Hz) | f measured (Hz) | C̄_T ± u_c | T̄ ± u_c (mN) | '
             'steady cycles | status | bag |', '|---|---|---|---|---|---|---|---|---|']
    for o in outcomes:
        plan, r = o.run.plan, o.result
        if r is None:
            values = f'— | — | — | — | failed: {o.message}'
        else:
            values = (f'{r.flapping_frequency:.3f} | {r.thrust_coefficient:.5f} ± '
                      f'{r.thrust_coefficient_uncertainty:.5f} | {1e3 * r.thrust:.3f} ± '
                      f'{1e3 * r.thrust_uncertainty:.3f} | '
                      f'{r.cycle_count} | {o.status}' + (f' ({o.seconds:.0f} s)'
                                                         if o.status == 'ran' else ''))
        lines.append(f'| {plan.robot_model} | {plan.setup} | {o.run.frequency:.2f} | {values} '
                     f'| {plan.bag.name} |')
    return '\n'.join(lines)
