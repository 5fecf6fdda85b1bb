"""Test files keep distinct basenames: pytest imports them by basename (rootdir mode)."""

from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]


def test_test_file_basenames_are_unique() -> None:
    names = Counter(p.name for d in ('src', 'test') for p in (ROOT / d).rglob('test_*.py'))
    assert not [n for n, c in names.items() if c > 1]
