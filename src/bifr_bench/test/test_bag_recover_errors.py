"""`bifr bag recover` on what it cannot read: a clear error, and no half-written output."""

from __future__ import annotations

from pathlib import Path

import pytest

from bifr_bench.bag.errors import BagError
from bifr_bench.bag.recover import recover


def test_an_unreadable_storage_file_leaves_no_output_behind(tmp_path: Path) -> None:
    source = tmp_path / 'broken'
    source.mkdir()
    (source / 'broken_0.mcap').write_bytes(b'not an mcap file at all')
    for _ in range(2):  # the second attempt meets the same error, not "exists already"
        with pytest.raises(BagError, match='is no mcap file'):
            recover(source)
        assert not (tmp_path / 'broken_recovered').exists()
