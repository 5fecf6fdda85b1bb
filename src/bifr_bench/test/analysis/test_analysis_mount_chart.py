"""``bifr chart``: the design chart of the compliant mount, from the physics core."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
from bifr_model.config import default_config
from bifr_model.design_chart import CSV_COLUMNS, chart_point, log_ratios, mount_chart
from bifr_model.errors import InputError

from bifr_bench.cli.main import main


def test_resonance_raises_the_vibration_far_above_the_soft_and_stiff_mounts() -> None:
    config = default_config('B')
    cache: dict = {}
    soft, tuned, stiff = (chart_point(config, ratio, samples=96, cycles=4, block_cache=cache)
                          for ratio in (0.3, 1.0, 3.5))
    assert tuned.delta_v_over_v_ref > 3 * max(soft.delta_v_over_v_ref, stiff.delta_v_over_v_ref)
    assert tuned.natural_frequency == pytest.approx(config.bench.flapping_frequency)
    # the shared blocks change nothing: the same point computed alone is identical
    alone = chart_point(config, 1.0, samples=96, cycles=4)
    assert alone == tuned


def test_the_chart_needs_a_compliant_mount_and_a_range() -> None:
    config = default_config('A')
    rigid = config.replace(bench=config.bench.__class__(**{**config.bench.__dict__,
                                                           'mount': 'rigid'}))
    with pytest.raises(InputError, match='bench.mount must be spring or rod'):
        mount_chart(rigid, log_ratios())
    with pytest.raises(InputError, match='0 < low < high'):
        log_ratios(2.0, 1.0)
    assert np.allclose(np.diff(np.log(log_ratios(0.3, 4.0, 20))), np.log(4.0 / 0.3) / 19)


def test_chart_verb_writes_png_and_csv(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                       ) -> None:
    status = main(['chart', '--models', 'A', '--points', '2', '--low', '0.5', '--high', '2',
                   '--samples', '64', '-o', str(tmp_path)])
    assert status == 0
    assert (tmp_path / 'mount_chart.png').read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    with (tmp_path / 'mount_chart.csv').open() as handle:
        rows = list(csv.reader(handle))
    assert tuple(rows[0]) == CSV_COLUMNS and len(rows) == 3
    assert [float(r[1]) for r in rows[1:]] == pytest.approx([0.5, 2.0])
    assert '2 mounts in' in capsys.readouterr().out
    assert main(['chart', '--low', '0', '-o', str(tmp_path)]) == 1     # CliError: one line
