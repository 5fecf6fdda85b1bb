"""``bifr fit BAG``: the model fitted to a fixed test's load-cell thrust, for the model node."""

from __future__ import annotations

import argparse
import csv
import sys
import time
from pathlib import Path

from bifr_model.variants import VARIANTS

from bifr_bench.analysis.errors import AnalysisError
from bifr_bench.cli.errors import CliError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``fit`` to ``parser``."""
    parser.add_argument('bag', type=Path, help='bag of a fixed (load-cell) test')
    parser.add_argument('-o', '--output', type=Path,
                        help='directory for model_parameters.yaml, fit.png and fit.csv '
                        '(default: output/fit_BAGNAME)')
    parser.add_argument('--config', type=Path,
                        help="the robot's configuration, the fit's first start (default: the "
                        "installed config/model_<M>.yaml of the bag's robot)")
    parser.add_argument('--starts', type=int, default=4,
                        help='starts of the multi-start fit (default: 4; it stops early '
                        'once its two best starts agree)')
    parser.add_argument('--raw-load-cell', action='store_true',
                        help="fit the thrust as the load cell read it, without undoing the "
                        "cell's frequency response (sensors.load_cell of the configuration)")
    parser.add_argument('--max-harmonic', type=int,
                        help='low-pass the measured φ to this harmonic first (default: all)')
    parser.add_argument('--variant', choices=list(VARIANTS), metavar='NAME',
                        help='fit this model variant (its aerodynamics options set on the '
                        'configuration, the coefficients fitted; docs/model.md): '
                        + ', '.join(VARIANTS))
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Fit, write the YAML, the figure and the CSV, print R² and the paths."""

    from bifr_model.variants import variant_config

    from bifr_bench.analysis.bagdata import read_cycles
    from bifr_bench.analysis.figures import fit_figure, save_png
    from bifr_bench.analysis.fitting import configured_load_cell, fit_bag, write_parameters
    from bifr_bench.analysis.robots import config_path, robot_config

    if args.starts < 1:
        raise CliError(f'--starts {args.starts}: at least 1')
    start = time.perf_counter()
    try:
        model = read_cycles(args.bag).robot_model
        overrides = {model: args.config} if args.config else None
        source = config_path(model, overrides)
        config = robot_config(model, overrides)
        if args.variant:
            config = variant_config(config, args.variant)
        load_cell = None
        if not args.raw_load_cell:
            load_cell = configured_load_cell(source)
            if load_cell is None:
                raise AnalysisError(f'{source} has no sensors.load_cell section to undo the '
                                    "load cell's response with; give --raw-load-cell")
        fit = fit_bag(args.bag, config, starts=args.starts, max_harmonic=args.max_harmonic,
                      load_cell=load_cell,
                      progress=lambda line: print(f'  {line}', file=sys.stderr, flush=True))
    except AnalysisError as error:
        raise CliError(str(error)) from error
    output = args.output or Path('output') / f'fit_{args.bag.resolve().name}'
    output.mkdir(parents=True, exist_ok=True)
    parameters = output / 'model_parameters.yaml'
    write_parameters(fit, parameters, source, args.variant)
    average, result = fit.average, fit.result
    save_png(fit_figure(average.phase, average.thrust, average.thrust_spread,
                        result.model_thrust, result.r_squared,
                        f'Model {fit.data.robot_model}: model'
                        + (f' ({args.variant})' if args.variant else '')
                        + ' fitted to the load cell, '
                        f'f = {average.frequency:.2f} Hz, {average.count} cycles',
                        corrected=None if load_cell is None else fit.thrust),
             output / 'fit.png')
    with open(output / 'fit.csv', 'w', newline='') as stream:
        writer = csv.writer(stream)
        writer.writerow(['phase', 'flapping_angle', 'thrust_measured', 'thrust_spread',
                         'thrust_fitted', 'thrust_model'])
        for row in zip(average.phase, average.flapping_angle, average.thrust,
                       average.thrust_spread, fit.thrust, result.model_thrust, strict=True):
            writer.writerow([repr(float(v)) for v in row])
    print(f'Model {fit.data.robot_model}, {average.count} steady cycles of {args.bag}, '
          f'f = {average.frequency:.4f} Hz, {average.phase.size} phase samples, load-cell '
          f'response {"kept (--raw-load-cell)" if load_cell is None else "undone"}')
    if args.variant:
        print(f'model variant {args.variant}: {VARIANTS[args.variant][1]}')
    print(f'R² = {result.r_squared:.6f}, RMS residual = {1e3 * result.rms:.4f} mN, '
          f'{result.evaluations} model evaluations, {time.perf_counter() - start:.1f} s')
    for name, value in result.parameters.items():
        print(f'  {name} = {value:.6g}')
    print(f'parameters: {parameters}\n  (bifr launch bifr_bench oscillatory_test.launch.xml '
          f'robot_model:={fit.data.robot_model} model_parameters:={parameters.resolve()})')
    print(f'figure: {output / "fit.png"}\ndata: {output / "fit.csv"}')
    return 0
