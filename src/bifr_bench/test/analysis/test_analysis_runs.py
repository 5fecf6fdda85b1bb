"""Grouping tests by frequency: within the tolerance of a group's lowest test, no chains."""

from __future__ import annotations

from bifr_bench.analysis.runs import _cluster


def test_close_frequencies_form_one_group() -> None:
    assert _cluster([6.05, 6.0, 8.0, 6.1], 0.02) == [[1, 0, 3], [2]]


def test_a_chain_of_close_frequencies_does_not_stretch_a_group() -> None:
    # each is within 2 % of the previous one, 6.2 is not within 2 % of 6.0
    assert _cluster([6.0, 6.1, 6.2, 6.3], 0.02) == [[0, 1], [2, 3]]
