"""``build_report``: the figures, the change table and the HTML page of a set of bags.

From any mix of robots, setups and frequencies (one test per bag):

* ``ct_vs_f_<M>.png``: C̄_T against f per robot, fixed and oscillatory on one axis, error
  bars the standard error across cycles (the estimator's running mean);
* ``vibration_<M>.png``: Δv/V_ref beside r·φ̇/V_ref over t/τ at spanwise stations
  (phase average of the oscillatory test's steady cycles, V_ref = 2πfRΦ);
* ``ct_profile_<M>.png``: the model node's C_T0 and C_Tv over t/τ on the oscillatory test's
  cycles, with their means;
* ``thrust_<M>.png``: the fixed test's phase-averaged load-cell thrust beside the model
  node's T0 on the same cycles, with R²;
* ``change_table.md`` / ``.csv``: (C̄_Tv − C̄_T0)/C̄_T0, measured and modelled;
* ``variants.md`` / ``.csv`` (only with ``variants``): the model variants beyond the paper
  fitted to the fixed test, with their predicted change for the oscillatory test's Δv
  (``analysis.variants``);
* ``report.html``: all of it on one self-contained page.

The per-cycle figures are drawn at one frequency per robot (``frequency``; default the
test nearest the paper's 6 Hz).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from bifr_model.fit import r_squared
from bifr_model.normalization import reference_speed, thrust_scale
from bifr_model.variants import VARIANTS

from bifr_bench.analysis import figures
from bifr_bench.analysis.averaging import average_cycles, average_predictions
from bifr_bench.analysis.bagdata import read_cycles
from bifr_bench.analysis.change_table import (
    CHANGE_TABLE_NOTE,
    budget_table,
    change_rows,
    csv_table,
    markdown_table,
)
from bifr_bench.analysis.errors import AnalysisError
from bifr_bench.analysis.html import Section, report_page
from bifr_bench.analysis.robots import PAPER_STATIONS, config_path, robot_config
from bifr_bench.analysis.runs import group_runs, pick_group, read_runs
from bifr_bench.analysis.variants import (
    VARIANTS_NOTE,
    VariantComparison,
    compare_bag_variants,
    variants_csv,
    variants_markdown,
)


@dataclass(frozen=True)
class ReportOptions:
    """What to draw.

    Attributes:
        stations: r/R of the stations of the vibration figure, per robot (the paper's:
            25 % and 35 % for A, 15 % for B).
        frequency: f of the per-cycle figures, Hz (None: the test nearest 6 Hz).
        steady_cycles: each test's mean over this many steady cycles (None: the last
            running mean recorded).
        configs: robot configuration files by model (default: the installed ones).
        variants: the model variants to fit to each robot's fixed test (names of
            ``bifr_model.variants.VARIANTS``; empty: all); None: no variants table (the
            fits take minutes, docs/report.md).
    """

    stations: Mapping[str, tuple[float, ...]] = field(default_factory=lambda:
                                                      dict(PAPER_STATIONS))
    frequency: float | None = None
    steady_cycles: int | None = None
    configs: Mapping[str, Path] = field(default_factory=dict)
    variants: tuple[str, ...] | None = None


@dataclass(frozen=True)
class Report:
    """The files of a built report.

    Attributes:
        directory: where they are. html: the page. figures: the PNGs by name.
        markdown: the change table (Markdown). csv: the change table (CSV).
        table: the Markdown text. seconds: wall time of the build.
        variants: the variants table (Markdown; ``variants.csv`` beside it), None without
            ``ReportOptions.variants``.
    """

    directory: Path
    html: Path
    figures: dict[str, Path]
    markdown: Path
    csv: Path
    table: str
    seconds: float
    variants: Path | None = None


def _check_stations(stations: Mapping[str, Sequence[float]]) -> None:
    for model, values in stations.items():
        if not values:
            raise AnalysisError(f'no spanwise station for Model {model}')
        for value in values:
            if not 0.0 < value <= 1.0:
                raise AnalysisError(f'station r/R = {value:g} of Model {model} is outside '
                                    '(0, 1]')


def build_report(bags: Sequence[Path | str], output: Path,
                 options: ReportOptions | None = None,
                 progress: Callable[[str], None] | None = None) -> Report:
    """Build the report of ``bags`` into ``output`` (created; its report files replaced).

    Raises:
        AnalysisError: a bag that cannot be read or holds no result, two bags of one test,
            a bad option.
    """
    start = time.perf_counter()
    options = options or ReportOptions()
    _check_stations(options.stations)
    unknown = [n for n in options.variants or () if n not in VARIANTS]
    if unknown:
        raise AnalysisError(f'variant {unknown[0]!r} is not allowed (allowed: '
                            f'{", ".join(VARIANTS)})')
    say = progress or (lambda line: None)
    results = read_runs(bags, options.steady_cycles)
    groups = group_runs(results)
    rows = change_rows(groups)
    table = markdown_table(rows)
    output.mkdir(parents=True, exist_ok=True)
    figure_dir = output / 'figures'
    sections: list[Section] = []
    comparisons: list[VariantComparison] = []

    def add(name: str, figure: object, title: str, caption: str) -> None:
        path = figure_dir / name
        png = figures.save_png(figure, path)  # type: ignore[arg-type]
        sections.append(Section(title, caption, png, f'figures/{name}'))
        say(f'  {path}')

    for model in sorted({r.robot_model for r in results}):
        config = robot_config(model, options.configs)
        points = [figures.CoefficientPoint(r.setup, r.flapping_frequency,
                                           r.thrust_coefficient,
                                           r.thrust_coefficient_standard_error,
                                           r.thrust_coefficient_uncertainty,
                                           r.thrust_coefficient_statistical_uncertainty)
                  for r in results if r.robot_model == model]
        add(f'ct_vs_f_{model}.png', figures.coefficient_vs_frequency_figure(model, points),
            f'Model {model}: C̄_T vs f',
            'Mean thrust coefficient of each test, fixed (load cell) and oscillatory '
            '(pendulum); error bars the combined standard uncertainty (k = 1), the thick part '
            'its statistical part (docs/estimator.md).')
        osc_group = pick_group(groups, model, options.frequency, 'oscillatory')
        oscillatory = None
        if osc_group is not None and osc_group.oscillatory is not None:
            data = oscillatory = read_cycles(osc_group.oscillatory.bag)
            average = average_cycles(data.cycles)
            v_ref = reference_speed(config.robot, average.frequency)
            stations = tuple(options.stations.get(model, PAPER_STATIONS.get(model, (0.25,))))
            add(f'vibration_{model}.png', figures.vibration_figure(
                    model, average.phase, average.delta_v, average.flapping_rate, stations,
                    config.robot.wing_length, v_ref, average.frequency),
                f'Model {model}: Δv and r·φ̇ over the cycle',
                f'Phase average of {average.count} steady cycles of the oscillatory test '
                f'({data.bag.name}); both normalized by V_ref = 2πfRΦ.')
            predicted = data.predicted_cycles
            if predicted:
                mean = average_predictions(predicted)
                add(f'ct_profile_{model}.png', figures.coefficient_profile_figure(
                        model, mean.phase, mean.ct0, mean.ctv, mean.mean_ct0, mean.mean_ctv,
                        average.frequency, mean.count),
                    f'Model {model}: C_T0 and C_Tv over the cycle',
                    "The model node's prediction without vibration (C_T0) and with the "
                    "measured Δv (C_Tv), averaged over the oscillatory test's steady "
                    'cycles; dashed: the means.')
        fixed_group = pick_group(groups, model, options.frequency, 'fixed')
        if fixed_group is not None and fixed_group.fixed is not None:
            data = read_cycles(fixed_group.fixed.bag)
            pairs = [(c, data.predictions[c.index]) for c in data.cycles
                     if c.index in data.predictions and c.thrust.size]
            if pairs:
                average = average_cycles([c for c, _ in pairs])
                model_thrust = np.mean([p.ct0 * thrust_scale(
                    config.robot, config.bench.air_density, 1.0 / c.period)
                    for c, p in pairs], axis=0)
                add(f'thrust_{model}.png', figures.fit_figure(
                        average.phase, average.thrust, average.thrust_spread, model_thrust,
                        r_squared(average.thrust, model_thrust),
                        f'Model {model}: fixed test, f = {average.frequency:.2f} Hz, '
                        f'{average.count} cycles', model_label='model node T0'),
                    f'Model {model}: load-cell thrust and model over the cycle',
                    'Phase-averaged load-cell thrust of the fixed test beside the model '
                    "node's T0 on the same cycles (its configured coefficients; bifr fit "
                    'refits them).')
            if options.variants is not None:
                measured = next((r.measured_change for r in rows if r.fixed is not None
                                 and r.fixed.bag == fixed_group.fixed.bag
                                 and oscillatory is not None
                                 and r.oscillatory.bag == oscillatory.bag), math.nan)
                comparisons.append(compare_bag_variants(
                    fixed_group.fixed.bag, config, config_path(model, options.configs),
                    oscillatory, measured, options.variants, progress=say))
    (output / 'change_table.md').write_text(table + '\n', encoding='utf-8')
    (output / 'change_table.csv').write_text(csv_table(rows), encoding='utf-8')
    intro = [f'{len(results)} tests: ' + ', '.join(
                 f'{r.setup} {r.robot_model} at {r.flapping_frequency:.2f} Hz'
                 for r in sorted(results, key=lambda r: (r.robot_model, r.flapping_frequency,
                                                          r.setup))) + '.',
             "Measured change: the oscillatory test's C̄_T against the fixed test's at the "
             'same frequency. Modelled change: (C̄_Tv − C̄_T0)/C̄_T0 of the model node on the '
             "oscillatory test's steady cycles. Built by bifr report on "
             + time.strftime('%Y-%m-%d %H:%M:%S') + '.', CHANGE_TABLE_NOTE]
    tables = [('Change of the mean thrust coefficient', table)] if rows else []
    tables.append(('Uncertainty budget of the mean thrust (standard uncertainties, k = 1)',
                   budget_table(results)))
    variants_path = None
    if comparisons:
        variants = variants_markdown(comparisons)
        variants_path = output / 'variants.md'
        variants_path.write_text(variants + '\n', encoding='utf-8')
        (output / 'variants.csv').write_text(variants_csv(comparisons), encoding='utf-8')
        intro.append(VARIANTS_NOTE)
        tables.append(('Model variants fitted to the fixed test: ' + '; '.join(
            f'Model {c.robot_model}: {c.fixed_bag.name} ({c.fixed_cycles} cycles, load-cell '
            f'response {"undone" if c.load_cell_undone else "kept: no sensors.load_cell"})'
            + (f', Δv of {c.oscillatory_bag.name}' if c.oscillatory_bag else '')
            for c in comparisons), variants))
    page = report_page('bifr report: thrust with and without self-induced vibration', intro,
                       tables, sections, [str(r.bag) for r in results])
    html_path = output / 'report.html'
    html_path.write_text(page, encoding='utf-8')
    return Report(output, html_path, {s.name: output / s.name for s in sections},
                  output / 'change_table.md', output / 'change_table.csv', table,
                  time.perf_counter() - start, variants_path)
