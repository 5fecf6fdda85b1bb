"""Fingerprints of the offline path (bag → estimator and model cores) on the sample bags.

``python -m`` this file (or ``python src/bifr_bench/test/estimation/offline_fingerprint.py``)
prints the fingerprints as JSON: every number of every cycle, mean-thrust and prediction
message the cores give on each bag of ``bags/``, written exactly (float.hex) and hashed, and
per field the sum and the index-weighted sum of its values with the sum of their sizes. The
expected values in ``offline_fingerprints.json`` guard the offline numbers against a change
that should change none (a refactoring): bit for bit (the hashes) on the platform that
took them (numpy version, CPU model, numpy's SIMD kernels), per field to 1e-10 of its size
(the sums) on any other, where numpy's sin and exp differ in the last bits.

History: first computed on the code before the estimator was split into parts, which
reproduced them bit for bit; when the compliant preset became the experiments' default the
sample bags were recorded again (tools/make_sample_bags.sh) and the fingerprints computed
again on them — after checking that the former rigid-pendulum bags, replayed with
``mount='rigid'`` (``python offline_fingerprint.py rigid``), still gave the fingerprints of
before the split. On a new machine (an AVX-512 CPU of the same model name) the hashes
differed although nothing had changed: they were taken again there, on the code whose
hashes had just matched on the former machine, with the sums added. Recompute them
(``python offline_fingerprint.py > offline_fingerprints.json``) only with new bags, a change
meant to change numbers, or on such a check.
"""

from __future__ import annotations

import hashlib
import json
import math
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / 'bifr_model' / 'test'))
from paper_reference import fingerprint as platform_fingerprint  # noqa: E402

REPOSITORY = Path(__file__).resolve().parents[4]
BAGS = REPOSITORY / 'bags'
SAMPLE_BAGS = ('fixed_A', 'fixed_B', 'oscillatory_A', 'oscillatory_B')


def _words(value: Any, out: list[str], field: str, sums: dict[str, list[float]]) -> None:
    """Append an exact text of every number and string in a message, in field order, and
    add each finite float to its field's [sum, index-weighted sum, sum of sizes, count]."""
    if isinstance(value, bool) or value is None or isinstance(value, str):
        out.append(repr(value))
    elif isinstance(value, int):
        out.append(str(value))
    elif isinstance(value, float):
        out.append(value.hex() if math.isfinite(value) else repr(value))
        if math.isfinite(value):
            total = sums.setdefault(field, [0.0, 0.0, 0.0, 0.0])
            total[3] += 1.0
            total[0] += value
            total[1] += total[3] * value
            total[2] += abs(value)
    elif hasattr(value, 'get_fields_and_field_types'):
        for name in value.get_fields_and_field_types():
            out.append(name)
            _words(getattr(value, name), out, f'{field}.{name}', sums)
    elif hasattr(value, '__iter__'):
        items = list(value)
        out.append(f'[{len(items)}]')
        for item in items:
            _words(float(item) if hasattr(item, 'dtype') and item.dtype.kind == 'f' else item,
                   out, f'{field}[]', sums)
    else:
        raise TypeError(f'cannot fingerprint {type(value).__name__}')


def fingerprint(bag: str, directory: Path = BAGS, mount: str | None = None) -> dict[str, Any]:
    """Hashes and a few readable figures of the offline run of one sample bag.

    ``mount``: the pendulum's mount the bag was recorded with (None: the config's).
    """
    from bifr_bench.config import bench_config_path, load_model_config
    from bifr_bench.experiments.offline import replay_bag

    setup, robot = bag.rsplit('_', 1)
    config = load_model_config(bench_config_path(robot)).with_mount(mount)
    run = replay_bag(directory / bag, config, setup)
    result: dict[str, Any] = {}
    for name, messages in (('cycles', run.cycles), ('mean_thrust', run.mean_thrust),
                           ('predictions', run.predictions)):
        words: list[str] = []
        sums: dict[str, list[float]] = {}
        for message in messages:
            _words(message, words, '', sums)
        result[name] = {'count': len(messages),
                        'sha256': hashlib.sha256(' '.join(words).encode()).hexdigest(),
                        'sums': sums}
    last = run.mean_thrust[-1]
    result['last_thrust_N'] = last.thrust
    result['last_thrust_coefficient'] = last.thrust_coefficient
    return result


def main() -> int:
    mount = sys.argv[1] if len(sys.argv) > 1 else None
    json.dump({'platform': platform_fingerprint(),
               'bags': {bag: fingerprint(bag, mount=mount) for bag in SAMPLE_BAGS}},
              sys.stdout, indent=1)
    print()
    return 0


if __name__ == '__main__':
    sys.exit(main())
