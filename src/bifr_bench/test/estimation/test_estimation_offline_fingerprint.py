"""The offline path gives the same bits as when the fingerprints were taken.

``offline_fingerprints.json`` holds the fingerprints (offline_fingerprint.py) of the sample
bags; the estimator must reproduce every number of every cycle, mean-thrust and prediction
message exactly (first taken before the estimator was split into parts, which reproduced
them; see offline_fingerprint.py for when they were taken again).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from offline_fingerprint import SAMPLE_BAGS, fingerprint

EXPECTED = json.loads((Path(__file__).parent / 'offline_fingerprints.json').read_text())


@pytest.mark.parametrize('bag', SAMPLE_BAGS)
def test_offline_numbers_are_bit_for_bit_those_of_before(bag: str) -> None:
    assert fingerprint(bag) == EXPECTED[bag]
