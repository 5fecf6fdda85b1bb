"""Named variants of the model beyond the paper, and their effect on C̄_T0 and the vibration.

Each variant is the shipped configuration with some ``aerodynamics`` keys changed
(docs/model.md, "Beyond the paper"). :func:`variant_effects` simulates, for each, the
oscillatory bench (the configured mount, the same pendulum as ``bifr_model evaluate``),
takes the steady Δv at the robot and evaluates C̄_T0 and C̄_Tv over one cycle. Printed by
``bifr_model variants``. :func:`compare_variants` fits each variant to a measured
fixed-mount cycle and compares the fits (R², RMS, AIC, BIC) and their predicted vibration
change for a measured oscillatory cycle (the core of a bag report over the variants).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .bench_physics import pendulum_cycle
from .config import BenchModelConfig
from .errors import ConfigError
from .fit import FitResult, fit_thrust
from .prediction import model_cycle, predict_cycle

# name -> (aerodynamics keys changed, what it is); the paper's model first.
VARIANTS: dict[str, tuple[Mapping[str, Any], str]] = {
    'paper': ({}, "the paper's model (the default)"),
    'potential_flow': ({'added_mass': 'potential_flow'},
                       'added mass −d(P·e)/dt with the ω×P and ṁ22 terms'),
    'potential_flow_mid_chord': ({'added_mass': 'potential_flow',
                                  'added_mass_reference': 'mid_chord'},
                                 'the same, momentum of the mid-chord point'),
    'mid_chord': ({'added_mass_reference': 'mid_chord'},
                  "the paper's added-mass form at the mid-chord"),
    'momentum_inflow': ({'inflow': 'momentum'}, 'actuator-disc induced inflow v_i'),
    'dynamic_inflow': ({'inflow': 'dynamic'},
                       'the same with the apparent mass of the disc (periodic v_i(t))'),
    'plate_normal': ({'rotational_force': 'plate_normal'},
                     'rotational and fling force normal to the plate, ρΓ v_x'),
    'leading_edge_pivot': ({'rotational_coefficient': 1.5 * math.pi},
                           'C_R = 3π/2 (thin airfoil, pivot at the leading edge)'),
    'sharp_fling_switch': ({'fling_transition_deg': 0.0},
                           "δ = 0: the paper's sharp fling switch (Model B)"),
    'reviewer': ({'added_mass': 'potential_flow', 'added_mass_reference': 'mid_chord',
                  'inflow': 'momentum', 'rotational_force': 'plate_normal',
                  'rotational_coefficient': 1.5 * math.pi},
                 'potential flow at the mid-chord, momentum inflow, plate-normal, C_R = 3π/2'),
}


def variant_config(config: BenchModelConfig, name: str) -> BenchModelConfig:
    """The configuration with the variant's aerodynamics keys set (validated again)."""
    if name not in VARIANTS:
        raise ConfigError(f'variant = {name!r} is not allowed (allowed: {", ".join(VARIANTS)})')
    changes = dict(VARIANTS[name][0])
    return config.replace(aerodynamics=dataclasses.replace(config.aerodynamics, **changes))


@dataclass(frozen=True)
class VariantEffect:
    """One variant on the oscillatory bench.

    Attributes:
        name: the variant.
        mean_ct0: C̄_T0 (fixed mount).
        ct0_change: C̄_T0 / C̄_T0(paper) − 1 (fraction).
        delta_v_amplitude: half the peak-to-peak Δv at the robot (m/s).
        relative_change: (C̄_Tv − C̄_T0)/C̄_T0 with that Δv (fraction), the vibration effect.
        inflow: v_i without vibration (m/s), 0 without ``inflow: momentum``.
        mean_angle: γ₀ (rad).
    """

    name: str
    mean_ct0: float
    ct0_change: float
    delta_v_amplitude: float
    relative_change: float
    inflow: float
    mean_angle: float


def variant_effects(config: BenchModelConfig, names: list[str] | None = None,
                    samples: int = 256, progress: Callable[[VariantEffect], None] | None = None
                    ) -> list[VariantEffect]:
    """Simulate the pendulum and evaluate C̄_T0 and the vibration change for each variant.

    Variants that change nothing for this robot (the fling switch without the interaction)
    are left out.
    """
    chosen = list(VARIANTS) if names is None else names
    effects: list[VariantEffect] = []
    reference = model_cycle(config, samples).mean_ct0
    for name in chosen:
        variant = variant_config(config, name)
        if name != 'paper' and variant == config:
            continue
        cycle = pendulum_cycle(variant, samples=samples)
        prediction = model_cycle(variant, samples, delta_v=cycle.delta_v)
        effect = VariantEffect(
            name, prediction.mean_ct0, prediction.mean_ct0 / reference - 1.0,
            0.5 * float(cycle.delta_v.max() - cycle.delta_v.min()),
            prediction.relative_change, prediction.inflow0, cycle.mean_angle)
        effects.append(effect)
        if progress is not None:
            progress(effect)
    return effects


@dataclass(frozen=True)
class VariantFit:
    """One variant fitted to a fixed-mount thrust history (:func:`compare_variants`).

    Attributes:
        name: the variant.
        fit: the fit (its ``config`` has the variant's options and the fitted coefficients).
        parameters: k, the number of fitted coefficients (the options are choices, not
            counted).
        rms: residual RMS (N).
        r_squared: R² of the thrust history.
        aic: Akaike's criterion n·ln(RSS/n) + 2k (Gaussian residuals; lower is better).
        bic: the Bayesian (Schwarz) criterion n·ln(RSS/n) + k·ln n.
        relative_change: (C̄_Tv − C̄_T0)/C̄_T0 the fitted variant predicts for the given
            vibration cycle; None without one.
    """

    name: str
    fit: FitResult
    parameters: int
    rms: float
    r_squared: float
    aic: float
    bic: float
    relative_change: float | None


@dataclass(frozen=True)
class VibrationCycle:
    """A measured oscillatory cycle: t/τ on a uniform grid, φ (rad), τ (s), Δv (m/s)."""

    phase: ArrayLike
    flapping_angle: ArrayLike
    period: float
    delta_v: ArrayLike


def compare_variants(config: BenchModelConfig, phase: ArrayLike, flapping_angle: ArrayLike,
                     thrust: ArrayLike, period: float, names: list[str] | None = None,
                     vibration: VibrationCycle | None = None, starts: int = 2,
                     fit_peel: bool = True) -> list[VariantFit]:
    """Fit each variant to one phase-averaged fixed-mount thrust cycle and compare them.

    Args:
        config: the starting configuration (its options are replaced by each variant's).
        phase, flapping_angle, thrust, period: the fixed test's cycle, as :func:`fit_thrust`.
        names: variants (default all of :data:`VARIANTS`; those that change nothing for
            this robot are left out).
        vibration: an oscillatory cycle whose Δv each fitted variant predicts the change for.
        starts, fit_peel: as :func:`fit_thrust`.
    """
    chosen = list(VARIANTS) if names is None else names
    measured = np.asarray(thrust, dtype=float)
    n = measured.size
    results: list[VariantFit] = []
    for name in chosen:
        variant = variant_config(config, name)
        if name != 'paper' and variant == config:
            continue
        fit = fit_thrust(variant, phase, flapping_angle, measured, period, starts=starts,
                         fit_peel=fit_peel)
        k = len(fit.parameters)
        rss = float(np.sum((fit.model_thrust - measured) ** 2))
        likelihood = n * math.log(rss / n) if rss > 0.0 else -math.inf
        change = None
        if vibration is not None:
            change = predict_cycle(fit.config, vibration.phase, vibration.flapping_angle,
                                   vibration.period, vibration.delta_v).relative_change
        results.append(VariantFit(name, fit, k, fit.rms, fit.r_squared, likelihood + 2 * k,
                                  likelihood + k * math.log(n), change))
    return results
