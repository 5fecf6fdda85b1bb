"""Clap-and-peel definitions of η_fling and c_eff."""

from __future__ import annotations

import numpy as np
import pytest
from bifr_model.interaction import clap_and_peel


def test_fling_only_while_the_pair_opens_inside_the_zone() -> None:
    phi_int = np.radians(15.0)
    theta = np.linspace(0.0, 2 * np.pi, 721)
    phi = np.radians(20.0) * (1 + np.cos(theta))       # clap at θ = π
    rate = -np.radians(20.0) * np.sin(theta) * 37.7
    state = clap_and_peel(phi, rate, phi_int, 0.5)
    inside = phi < phi_int
    assert np.all(state.fling_rate[~inside] == 0.0)
    assert np.allclose(state.fling_rate[inside], 2 * rate[inside])
    opening = (theta > np.pi) & inside
    closing = (theta < np.pi) & inside
    assert np.all(state.fling_weight[opening[:-1].nonzero()[0][1:]] == 1.0)
    assert not np.any(state.fling_weight[closing])


def test_blended_switch_is_smooth_and_only_where_the_pair_opens() -> None:
    phi_int, delta = np.radians(15.0), np.radians(3.0)
    phi = np.linspace(-0.01, 0.4, 40001)
    opening = clap_and_peel(phi, np.ones_like(phi), phi_int, 0.5, delta)
    closing = clap_and_peel(phi, -np.ones_like(phi), phi_int, 0.5, delta)
    assert not np.any(closing.fling_weight)
    weight = opening.fling_weight
    assert weight[phi <= 0].max() == 0.0 and weight[phi >= phi_int].max() == 0.0
    middle = (phi >= delta) & (phi <= phi_int - delta)
    assert np.all(weight[middle] == 1.0)
    assert np.max(np.abs(np.diff(weight))) < 2e-3      # no jump
    sharp = clap_and_peel(phi, np.ones_like(phi), phi_int, 0.5, 0.0).fling_weight
    assert set(np.unique(sharp)) == {0.0, 1.0}


def test_effective_chord_is_continuous_and_peeled_at_the_clap() -> None:
    phi_int, kappa = np.radians(15.0), 0.4
    phi = np.linspace(-0.01, 0.5, 5001)
    state = clap_and_peel(phi, np.ones_like(phi), phi_int, kappa)
    assert state.chord_factor[0] == pytest.approx(1 - kappa)
    assert np.all(state.chord_factor[phi >= phi_int] == 1.0)
    assert np.max(np.abs(np.diff(state.chord_factor))) < 1e-3


def test_switched_off_is_neutral() -> None:
    phi = np.linspace(0.0, 1.0, 11)
    state = clap_and_peel(phi, np.ones_like(phi), 0.0, 0.0)
    assert not np.any(state.fling_rate)
    assert np.all(state.chord_factor == 1.0)
