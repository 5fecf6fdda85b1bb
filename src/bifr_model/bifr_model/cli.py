"""Command line of bifr_model, for people without ROS (docs/model.md).

    bifr_model evaluate [CONFIG | --model A|B] [--delta-v CSV] [--frequency F] [--samples N]
    bifr_model fit CONFIG THRUST_CSV --output OUT.yaml [--frequency F] [--starts K]
    bifr_model default A|B            (print the shipped configuration with its comments)

Every user error (bad configuration, bad CSV) prints one line ``error: …`` and exits 2.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence

import numpy as np

from .bench_physics import pendulum_cycle
from .config import (
    MODELS,
    BenchModelConfig,
    default_config,
    default_config_path,
    extra_sections,
    load_config,
    save_config,
)
from .csvio import read_columns, write_columns
from .cycles import phase_average, resample_cycle
from .errors import BifrModelError
from .fit import fit_thrust
from .mount import compliant_frequency
from .prediction import model_cycle, uniform_phase


def _config(args: argparse.Namespace) -> BenchModelConfig:
    if args.config is not None:
        return load_config(args.config)
    return default_config(args.model)


def _delta_v_cycle(path: str, period: float, samples: int) -> np.ndarray:
    columns = read_columns(path, [('phase', 'time'), ('delta_v',)])
    if 'phase' in columns:
        return resample_cycle(columns['phase'], columns['delta_v'], samples)
    return phase_average(columns['time'], columns['delta_v'], period, samples)


def _evaluate(args: argparse.Namespace) -> int:
    config = _config(args)
    frequency = args.frequency or config.bench.flapping_frequency
    period = 1.0 / frequency
    if args.delta_v is not None:
        delta_v = _delta_v_cycle(args.delta_v, period, args.samples)
        source = f'Δv from {args.delta_v}'
    else:
        cycle = pendulum_cycle(config, samples=args.samples, frequency=frequency)
        delta_v = cycle.delta_v
        mount = config.bench.mount
        if mount != 'rigid':
            mount += (f' mount, f_n = {compliant_frequency(config):.3f} Hz, deflection '
                      f'±{1e3 * cycle.deflection_amplitude:.1f} mm')
        else:
            mount += ' mount'
        source = (f'Δv from the simulated pendulum ({mount}): '
                  f'γ₀ = {np.degrees(cycle.mean_angle):.3f}°, '
                  f'hinge vibration ±{np.degrees(cycle.vibration_amplitude):.4f}°, '
                  f'Δv ∈ [{delta_v.min():+.4f}, {delta_v.max():+.4f}] m/s at the robot')
    prediction = model_cycle(config, args.samples, frequency, delta_v)
    print(f'model {config.robot.model}, f = {frequency:g} Hz, {args.samples} phase samples, '
          f'{config.aerodynamics.blade_elements} blade elements')
    print(source)
    print(f'mean C_T0 = {prediction.mean_ct0:.6f}   '
          f'(mean thrust {prediction.thrust0.mean():.6g} N)')
    print(f'mean C_Tv = {prediction.mean_ctv:.6f}   '
          f'(mean thrust {prediction.thrustv.mean():.6g} N)')
    print(f'change (C_Tv - C_T0)/C_T0 = {100.0 * prediction.relative_change:+.4f} %')
    if args.output is not None:
        write_columns(args.output, {'phase': prediction.phase, 'delta_v': delta_v,
                                    'ct0': prediction.ct0, 'ctv': prediction.ctv})
        print(f'wrote {args.output}')
    return 0


def _fit(args: argparse.Namespace) -> int:
    config = load_config(args.config)
    frequency = args.frequency or config.bench.flapping_frequency
    columns = read_columns(args.thrust, [('phase',), ('flapping_angle', 'flapping_angle_deg'),
                                         ('thrust',)])
    phi = (columns['flapping_angle'] if 'flapping_angle' in columns
           else np.radians(columns['flapping_angle_deg']))
    samples = args.samples or columns['phase'].size
    phi = resample_cycle(columns['phase'], phi, samples)
    thrust = resample_cycle(columns['phase'], columns['thrust'], samples)

    def progress(message: str) -> None:
        print(f'  {message}', file=sys.stderr, flush=True)

    start = time.perf_counter()
    result = fit_thrust(config, uniform_phase(samples), phi, thrust, 1.0 / frequency,
                        starts=args.starts, seed=args.seed, fit_peel=not args.no_peel,
                        max_harmonic=args.max_harmonic, progress=progress)
    elapsed = time.perf_counter() - start
    save_config(result.config, args.output, extra_sections=extra_sections(args.config),
                header=f'fitted by bifr_model fit from {args.thrust} (f = {frequency:g} Hz, '
                       f'{samples} samples): RMS {result.rms:.4g} N, R² {result.r_squared:.6f}')
    print(f'fit of {samples} samples: RMS residual {result.rms:.4g} N, '
          f'R² = {result.r_squared:.6f}, {result.evaluations} model evaluations, '
          f'{result.starts} starts, {elapsed:.2f} s')
    for name, value in result.parameters.items():
        print(f'  {name} = {value:.6g}')
    print(f'wrote {args.output}')
    return 0


def _default(args: argparse.Namespace) -> int:
    sys.stdout.write(default_config_path(args.model).read_text(encoding='utf-8'))
    return 0


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog='bifr_model', description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest='command', required=True)

    evaluate = commands.add_parser('evaluate', help='print mean C_T0, C_Tv and the change')
    evaluate.add_argument('config', nargs='?', help='configuration YAML (default: --model)')
    evaluate.add_argument('--model', choices=MODELS, default='A',
                          help='shipped default configuration when no file is given')
    evaluate.add_argument('--delta-v', metavar='CSV',
                          help='Δv history: columns phase (t/τ) or time (s, from a cycle '
                               'start), and delta_v (m/s); default: simulate the pendulum')
    evaluate.add_argument('--frequency', type=float, help='flapping frequency f (Hz)')
    evaluate.add_argument('--samples', type=int, default=256, help='phase samples per cycle')
    evaluate.add_argument('--output', metavar='CSV', help='write phase, delta_v, ct0, ctv')
    evaluate.set_defaults(run=_evaluate)

    fit = commands.add_parser('fit', help='fit the coefficients to a thrust history')
    fit.add_argument('config', help='starting configuration YAML')
    fit.add_argument('thrust', help='CSV: phase (t/τ), flapping_angle (rad) or '
                                    'flapping_angle_deg, thrust (N); one phase-averaged cycle')
    fit.add_argument('--output', '-o', required=True, help='YAML to write')
    fit.add_argument('--frequency', type=float, help='flapping frequency f (Hz)')
    fit.add_argument('--samples', type=int, help='resample the cycle to this many samples')
    fit.add_argument('--starts', type=int, default=4, help='multi-start count')
    fit.add_argument('--seed', type=int, default=0, help='seed of the multi-start')
    fit.add_argument('--max-harmonic', type=int, help='low-pass φ before differentiating')
    fit.add_argument('--no-peel', action='store_true',
                     help='keep φ_int and κ fixed (Model B)')
    fit.set_defaults(run=_fit)

    default = commands.add_parser('default', help='print a shipped configuration')
    default.add_argument('model', choices=MODELS)
    default.set_defaults(run=_default)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    args = _parser().parse_args(argv)
    try:
        return int(args.run(args))
    except BifrModelError as exc:
        print(f'error: {exc}', file=sys.stderr)
        return 2


if __name__ == '__main__':
    sys.exit(main())
