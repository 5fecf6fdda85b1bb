"""Command line of bifr_model, for people without ROS (docs/model.md).

    bifr_model evaluate [CONFIG | --model A|B] [--delta-v CSV] [--frequency F] [--samples N]
    bifr_model fit CONFIG THRUST_CSV --output OUT.yaml [--frequency F] [--starts K] [--variant V]
    bifr_model default A|B            (print the shipped configuration with its comments)
    bifr_model compare CONFIG THRUST_CSV [--vibration CSV] [--variant NAME ...]
                                      (every variant fitted, RMS, R², AIC, BIC, its ΔC̄_T)
    bifr_model variants [--model A B] [--variant NAME ...] [--samples N]
                                      (C̄_T0 and the vibration change of the model variants)

Every user error (bad configuration, bad CSV) prints one line ``error: …`` and exits 2.
"""

from __future__ import annotations

import argparse
import math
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
from .variants import (
    VARIANTS,
    VariantEffect,
    VibrationCycle,
    compare_variants,
    variant_config,
    variant_effects,
)


def _config(args: argparse.Namespace) -> BenchModelConfig:
    config = load_config(args.config) if args.config is not None else default_config(args.model)
    return variant_config(config, args.variant) if args.variant else config


def _variants(args: argparse.Namespace) -> int:
    names = args.variant or list(VARIANTS)
    for name in names:
        variant_config(default_config('A'), name)      # an unknown name fails before the work
    print('bifr_model variants: each variant on the shipped configuration and its mount; '
          f'{args.samples} phase samples')
    print('reproduce: python -m bifr_model variants --model ' + ' '.join(args.model)
          + ''.join(f' --variant {n}' for n in args.variant or []))
    for model in args.model:
        config = default_config(model)
        print(f'\nModel {model} ({config.bench.mount} mount, f = '
              f'{config.bench.flapping_frequency:g} Hz)')
        print(f'  {"variant":26s} {"mean C_T0":>10s} {"vs paper":>9s} {"v_i m/s":>8s} '
              f'{"dv amp m/s":>10s} {"gamma0 deg":>10s} {"(C_Tv-C_T0)/C_T0":>17s}')

        def line(e: VariantEffect) -> None:
            print(f'  {e.name:26s} {e.mean_ct0:10.6f} {100 * e.ct0_change:+8.2f}% '
                  f'{e.inflow:8.3f} {e.delta_v_amplitude:10.4f} '
                  f'{math.degrees(e.mean_angle):10.3f} {100 * e.relative_change:+16.2f}%',
                  flush=True)

        variant_effects(config, names, args.samples, progress=line)
    print()
    for name in names:
        print(f'  {name}: {VARIANTS[name][1]}')
    return 0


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
    if config.aerodynamics.inflow != 'none':
        print(f'induced inflow v_i = {prediction.inflow0:.4f} m/s (with the vibration '
              f'{prediction.inflowv:.4f} m/s; {prediction.inflow_iterations} evaluations)')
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


def _cycle_columns(path: str, names: Sequence[str], samples: int | None
                   ) -> tuple[int, dict[str, np.ndarray]]:
    """One phase-averaged cycle: phase, φ (rad or _deg) and the named columns on k/n."""
    columns = read_columns(path, [('phase',), ('flapping_angle', 'flapping_angle_deg'),
                                  *[(name,) for name in names]])
    phi = (columns['flapping_angle'] if 'flapping_angle' in columns
           else np.radians(columns['flapping_angle_deg']))
    n = samples or columns['phase'].size
    out = {'flapping_angle': resample_cycle(columns['phase'], phi, n)}
    for name in names:
        out[name] = resample_cycle(columns['phase'], columns[name], n)
    return n, out


def _compare(args: argparse.Namespace) -> int:
    config = load_config(args.config)
    frequency = args.frequency or config.bench.flapping_frequency
    n, fixed = _cycle_columns(args.thrust, ['thrust'], args.samples)
    vibration = None
    if args.vibration is not None:
        m, moving = _cycle_columns(args.vibration, ['delta_v'], args.samples)
        vibration = VibrationCycle(uniform_phase(m), moving['flapping_angle'], 1.0 / frequency,
                                   moving['delta_v'])
    print(f'bifr_model compare: each variant fitted to {args.thrust} ({n} samples, '
          f'f = {frequency:g} Hz, {args.starts} starts)'
          + (f'; vibration change for the Δv of {args.vibration}' if vibration else ''))
    results = compare_variants(config, uniform_phase(n), fixed['flapping_angle'],
                               fixed['thrust'], 1.0 / frequency, names=args.variant,
                               vibration=vibration, starts=args.starts)
    best = min(r.aic for r in results)
    print(f'  {"variant":26s} {"k":>3s} {"RMS N":>10s} {"R2":>9s} {"AIC":>10s} {"dAIC":>8s} '
          f'{"BIC":>10s} {"(C_Tv-C_T0)/C_T0":>17s}')
    for r in results:
        change = '' if r.relative_change is None else f'{100 * r.relative_change:+16.2f}%'
        print(f'  {r.name:26s} {r.parameters:3d} {r.rms:10.3e} {r.r_squared:9.6f} '
              f'{r.aic:10.1f} {r.aic - best:8.1f} {r.bic:10.1f} {change}')
    return 0


def _fit(args: argparse.Namespace) -> int:
    config = load_config(args.config)
    if args.variant:
        config = variant_config(config, args.variant)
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
    evaluate.add_argument('--variant', choices=list(VARIANTS),
                          help='a model variant beyond the paper (bifr_model variants)')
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
    fit.add_argument('--variant', choices=list(VARIANTS),
                     help='fit this model variant (its options kept, the coefficients fitted)')
    fit.set_defaults(run=_fit)

    compare = commands.add_parser('compare', help='fit every variant to a thrust cycle and '
                                                  'compare the fits')
    compare.add_argument('config', help='starting configuration YAML')
    compare.add_argument('thrust', help='CSV of the fixed test: phase, flapping_angle (rad) or '
                                        'flapping_angle_deg, thrust (N); one cycle')
    compare.add_argument('--vibration', metavar='CSV',
                         help='CSV of an oscillatory cycle: phase, flapping_angle or '
                              'flapping_angle_deg, delta_v (m/s)')
    compare.add_argument('--variant', choices=list(VARIANTS), action='append',
                         help='only these variants (repeatable); default all')
    compare.add_argument('--frequency', type=float, help='flapping frequency f (Hz)')
    compare.add_argument('--samples', type=int, help='resample the cycles to this many samples')
    compare.add_argument('--starts', type=int, default=2, help='multi-start count per variant')
    compare.set_defaults(run=_compare)

    variants = commands.add_parser('variants', help='C_T0 and the vibration change of the '
                                                    'model variants beyond the paper')
    variants.add_argument('--model', choices=MODELS, nargs='+', default=list(MODELS))
    variants.add_argument('--variant', choices=list(VARIANTS), action='append',
                          help='only these variants (repeatable); default all')
    variants.add_argument('--samples', type=int, default=256, help='phase samples per cycle')
    variants.set_defaults(run=_variants)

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
