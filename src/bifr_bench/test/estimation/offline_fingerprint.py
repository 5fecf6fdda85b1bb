"""Fingerprints of the offline path (bag → estimator and model cores) on the sample bags.

``python -m`` this file (or ``python src/bifr_bench/test/estimation/offline_fingerprint.py``)
prints the fingerprints as JSON: every number of every cycle, mean-thrust and prediction
message the cores give on each bag of ``bags/``, written exactly (float.hex) and hashed.
The expected values in ``offline_fingerprints.json`` were computed on the code before the
estimator was split into parts, so the test that compares them proves the split changed no
bit.
"""

from __future__ import annotations

import hashlib
import json
import math
import sys
from pathlib import Path
from typing import Any

REPOSITORY = Path(__file__).resolve().parents[4]
BAGS = REPOSITORY / 'bags'
SAMPLE_BAGS = ('fixed_A', 'fixed_B', 'oscillatory_A', 'oscillatory_B')


def _words(value: Any, out: list[str]) -> None:
    """Append an exact text of every number and string in a message, in field order."""
    if isinstance(value, bool) or value is None or isinstance(value, str):
        out.append(repr(value))
    elif isinstance(value, int):
        out.append(str(value))
    elif isinstance(value, float):
        out.append(value.hex() if math.isfinite(value) else repr(value))
    elif hasattr(value, 'get_fields_and_field_types'):
        for name in value.get_fields_and_field_types():
            out.append(name)
            _words(getattr(value, name), out)
    elif hasattr(value, '__iter__'):
        items = list(value)
        out.append(f'[{len(items)}]')
        for item in items:
            _words(float(item) if hasattr(item, 'dtype') and item.dtype.kind == 'f' else item,
                   out)
    else:
        raise TypeError(f'cannot fingerprint {type(value).__name__}')


def fingerprint(bag: str) -> dict[str, Any]:
    """Hashes and a few readable figures of the offline run of one sample bag."""
    from bifr_bench.config import default_config_path, load_model_config
    from bifr_bench.experiments.offline import replay_bag

    setup, robot = bag.rsplit('_', 1)
    run = replay_bag(BAGS / bag, load_model_config(default_config_path(robot)), setup)
    result: dict[str, Any] = {}
    for name, messages in (('cycles', run.cycles), ('mean_thrust', run.mean_thrust),
                           ('predictions', run.predictions)):
        words: list[str] = []
        for message in messages:
            _words(message, words)
        result[name] = {'count': len(messages),
                        'sha256': hashlib.sha256(' '.join(words).encode()).hexdigest()}
    last = run.mean_thrust[-1]
    result['last_thrust_N'] = last.thrust
    result['last_thrust_coefficient'] = last.thrust_coefficient
    return result


def main() -> int:
    json.dump({bag: fingerprint(bag) for bag in SAMPLE_BAGS}, sys.stdout, indent=1)
    print()
    return 0


if __name__ == '__main__':
    sys.exit(main())
