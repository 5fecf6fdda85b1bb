"""The offline path gives the same numbers as when the fingerprints were taken.

``offline_fingerprints.json`` holds the fingerprints (offline_fingerprint.py) of the sample
bags; the estimator must reproduce every number of every cycle, mean-thrust and prediction
message: bit for bit on the platform that took them, and elsewhere each field's sums to
1e-10 of the field's size (another CPU's SIMD kernels differ in the last bits; measured: at
most 1.4e-14 of a value). The counts of messages and of numbers are exact everywhere.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from offline_fingerprint import SAMPLE_BAGS, fingerprint, platform_fingerprint

EXPECTED = json.loads((Path(__file__).parent / 'offline_fingerprints.json').read_text())
# Of a field's sum of sizes: 10^4 × what another CPU's kernels change (above), and far
# below any change of a number that matters (a thrust's 1e-10 is 1e-12 N).
SUM_TOLERANCE = 1e-10


@pytest.mark.parametrize('bag', SAMPLE_BAGS)
def test_offline_numbers_are_those_of_before(bag: str) -> None:
    now, expected = fingerprint(bag), EXPECTED['bags'][bag]
    for kind in ('cycles', 'mean_thrust', 'predictions'):
        assert now[kind]['count'] == expected[kind]['count'], kind
        if EXPECTED['platform'] == platform_fingerprint():
            assert now[kind]['sha256'] == expected[kind]['sha256'], kind
        assert now[kind]['sums'].keys() == expected[kind]['sums'].keys(), kind
        for field, (total, weighted, size, count) in expected[kind]['sums'].items():
            got = now[kind]['sums'][field]
            assert got[3] == count, f'{kind}{field}: {got[3]:g} numbers, expected {count:g}'
            bound = SUM_TOLERANCE * size
            assert abs(got[0] - total) <= bound, f'{kind}{field}: sum {got[0]!r} != {total!r}'
            assert abs(got[1] - weighted) <= bound * count, \
                f'{kind}{field}: index-weighted sum {got[1]!r} != {weighted!r}'
