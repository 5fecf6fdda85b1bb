"""Clap-and-peel wing–wing interaction of the four-wing robot (Model B).

The paper (after Armanini et al., 2016) replaces, while the wings fling apart, the
rotational circulation ½C_R c²η̇ by a fling circulation ½C_F c²η̇_fling (η̇_fling > 0), and
uses the effective, already peeled chord c_eff(r,t) in the added mass m22 = ¼πρc_eff². It
defines neither η_fling nor c_eff; bifr defines them as follows, in the Model B
flapping-angle reference (φ = angle of the wing from the clap plane, the plane where it
meets its mirror-image partner):

* **Interaction zone**: 0 ≤ φ < φ_int (``interaction_angle_deg``, default 15°). Outside
  the zone the wings do not interact and the model is the two-wing model.
* **Fling angle** η_fling = 2·clip(φ, 0, φ_int): the opening angle between the two wings of
  a pair while they are close. Hence η̇_fling = 2φ̇ inside the zone, 0 outside; it is
  positive exactly while the pair opens (the peel, after the clap at φ = 0) and negative
  while it closes (the clap), where the rotational term applies, as in the paper.
* **Switch.** The paper switches from ½C_R c²η̇ to ½C_F c²η̇_fling where η̇_fling turns
  positive and back at the edge of the zone; both switches are jumps of the thrust in time,
  which a fixed-step integrator resolves only to first order. bifr blends the two with a
  weight χ ∈ [0, 1], Γ_rot = ½c²[χ·C_F η̇_fling + (1 − χ)·C_R η̇], with χ = 0 wherever
  η̇_fling ≤ 0 and χ rising from 0 to 1 (smootherstep, C²) over the first δ of the opening
  and falling back over the last δ before φ_int (δ = ``fling_transition_deg``, default
  3°). δ = 0 is the paper's sharp switch.
* **Effective chord** c_eff(r,t) = c(r)·(1 − κ(1 − s)), s = clip(φ/φ_int, 0, 1): at the clap a
  fraction κ (``peel_chord_fraction``, default 0.5) of the chord lies on the partner wing
  and carries no added mass; the contact line moves to the trailing edge linearly with the
  opening, so c_eff = c again at the edge of the zone (continuous in time). It applies
  symmetrically to clap and peel.

With the interaction off (``interaction: false``), or φ_int = 0 and κ = 0, the
four-wing model is exactly the two-wing model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]


@dataclass(frozen=True)
class PeelState:
    """Interaction quantities along a time history.

    Attributes:
        fling_rate: η̇_fling (rad/s), shape (n_t,).
        fling_weight: χ, the share of the fling circulation, shape (n_t,), 0 wherever
            η̇_fling ≤ 0.
        chord_factor: c_eff / c, shape (n_t,), in [1 − κ, 1].
        chord_factor_rate: d(c_eff/c)/dt = κφ̇/φ_int inside 0 < φ < φ_int, else 0 (1/s),
            shape (n_t,) (the ṁ22 of the potential-flow added mass).
    """

    fling_rate: Array
    fling_weight: Array
    chord_factor: Array
    chord_factor_rate: Array


def _smootherstep(x: Array) -> Array:
    x = np.clip(x, 0.0, 1.0)
    return x * x * x * (x * (6.0 * x - 15.0) + 10.0)


def clap_and_peel(flapping_angle: ArrayLike, flapping_rate: ArrayLike,
                  interaction_angle: float, peel_chord_fraction: float,
                  transition: float = 0.0) -> PeelState:
    """η̇_fling, the fling weight χ and c_eff/c from the flapping angle (Model B reference).

    Args:
        flapping_angle: φ from the clap plane (rad), shape (n_t,).
        flapping_rate: φ̇ (rad/s), shape (n_t,).
        interaction_angle: φ_int (rad), ≥ 0.
        peel_chord_fraction: κ in [0, 1].
        transition: δ (rad), width of the blend at each end of the zone, in [0, φ_int/2];
            0 is the sharp switch.
    """
    phi = np.asarray(flapping_angle, dtype=float)
    rate = np.asarray(flapping_rate, dtype=float)
    inside = (phi >= 0.0) & (phi < interaction_angle)
    fling_rate = np.where(inside, 2.0 * rate, 0.0)
    flinging = fling_rate > 0.0
    if transition > 0.0:
        ramp = (_smootherstep(phi / transition)
                * _smootherstep((interaction_angle - phi) / transition))
        weight = np.where(flinging, ramp, 0.0)
    else:
        weight = flinging.astype(float)
    if interaction_angle > 0.0:
        opening = np.clip(phi / interaction_angle, 0.0, 1.0)
        opening_rate = np.where((phi > 0.0) & (phi < interaction_angle),
                                rate / interaction_angle, 0.0)
    else:
        opening = np.ones_like(phi)
        opening_rate = np.zeros_like(phi)
    return PeelState(fling_rate, weight, 1.0 - peel_chord_fraction * (1.0 - opening),
                     peel_chord_fraction * opening_rate)
