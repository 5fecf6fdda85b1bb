"""Named variants of the model beyond the paper, and their effect on C̄_T0 and the vibration.

Each variant is the shipped configuration with some ``aerodynamics`` keys changed
(docs/model.md, "Beyond the paper"). :func:`variant_effects` simulates, for each, the
oscillatory bench (the configured mount, the same pendulum as ``bifr_model evaluate``),
takes the steady Δv at the robot and evaluates C̄_T0 and C̄_Tv over one cycle. Printed by
``bifr_model variants``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from .bench_physics import pendulum_cycle
from .config import BenchModelConfig
from .errors import ConfigError
from .prediction import model_cycle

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
