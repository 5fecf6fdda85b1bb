"""bifr report from the sample bags: headless, every figure, the table equals the bags."""

from __future__ import annotations

import base64
import csv
import os
import re
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from analysis_bags import SAMPLE_BAGS, sample_messages

from bifr_bench.analysis.errors import AnalysisError
from bifr_bench.analysis.report import Report, ReportOptions, build_report
from bifr_bench.cli.main import main

BAGS = [SAMPLE_BAGS / name for name in ('fixed_A', 'oscillatory_A', 'fixed_B',
                                        'oscillatory_B')]
FIGURES = {f'figures/{kind}_{model}.png' for kind in ('ct_vs_f', 'vibration', 'ct_profile',
                                                      'thrust') for model in 'AB'}


@pytest.fixture(scope='module')
def report(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Report]:
    """The report of the four sample bags, built with no display and a GUI backend asked
    for: the figures must not depend on either."""
    saved = {k: os.environ.pop(k, None) for k in ('DISPLAY', 'WAYLAND_DISPLAY', 'MPLBACKEND')}
    os.environ['MPLBACKEND'] = 'qtagg'
    try:
        yield build_report(BAGS, tmp_path_factory.mktemp('report'))
    finally:
        os.environ.pop('MPLBACKEND')
        os.environ.update({k: v for k, v in saved.items() if v is not None})


def recorded(bag: str) -> dict[str, float]:
    """What the estimator and the model node published in a sample bag, computed here."""
    mean = sample_messages(bag, '/estimator/mean_thrust')[-1]
    steady = {c.cycle_index for c in sample_messages(bag, '/estimator/cycles') if c.steady}
    predictions = [p for p in sample_messages(bag, '/model/prediction')
                   if p.cycle_index in steady
                   and mean.first_cycle_index <= p.cycle_index <= mean.last_cycle_index]
    ct0 = float(np.mean([p.mean_thrust_coefficient_no_vibration for p in predictions]))
    ctv = float(np.mean([p.mean_thrust_coefficient_with_vibration for p in predictions]))
    return {'ct': mean.thrust_coefficient, 'se': mean.thrust_coefficient_standard_error,
            'u': mean.thrust_coefficient_uncertainty,
            'cycles': mean.cycle_count, 'f': mean.flapping_frequency, 'ct0': ct0, 'ctv': ctv}


def test_every_figure_is_a_png_file_and_on_the_page(report: Report) -> None:
    assert set(report.figures) == FIGURES
    page = report.html.read_text()
    images = re.findall(r'<img src="data:image/png;base64,([A-Za-z0-9+/=]+)" alt="([^"]+)"',
                        page)
    assert len(images) == len(FIGURES)
    for data, _ in images:
        assert base64.b64decode(data)[:8] == b'\x89PNG\r\n\x1a\n'
    for name, path in report.figures.items():
        assert path.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
        assert name in page
    assert 'src="http' not in page and '<link' not in page and '<script' not in page


def test_the_table_equals_the_recorded_outputs(report: Report) -> None:
    with open(report.csv, newline='') as stream:
        rows = {row['robot_model']: row for row in csv.DictReader(stream)}
    assert set(rows) == {'A', 'B'}
    for model, row in rows.items():
        fixed, osc = recorded(f'fixed_{model}'), recorded(f'oscillatory_{model}')
        assert float(row['ct_fixed']) == fixed['ct']
        assert float(row['ct_fixed_standard_error']) == fixed['se']
        assert float(row['ct_oscillatory']) == osc['ct']
        assert float(row['frequency_hz']) == osc['f']
        assert float(row['model_mean_ct0']) == osc['ct0']
        assert float(row['model_mean_ctv']) == osc['ctv']
        assert int(row['fixed_cycles']) == fixed['cycles']
        assert float(row['measured_change_percent']) == pytest.approx(
            100 * (osc['ct'] - fixed['ct']) / fixed['ct'], rel=1e-12)
        assert float(row['modelled_change_percent']) == pytest.approx(
            100 * (osc['ctv'] - osc['ct0']) / osc['ct0'], rel=1e-12)
        line = next(row for row in report.markdown.read_text().splitlines()
                    if row.startswith(f'| {model} |'))
        assert f'{fixed["ct"]:.5f} ± {fixed["u"]:.5f}' in line
        assert f'{100 * (osc["ctv"] - osc["ct0"]) / osc["ct0"]:+.3f} ± ' in line
    page = report.html.read_text()
    assert '<table>' in page and 'measured change' in page and 'modelled change' in page


def _results_row(model: str) -> list[str]:
    """The cells of a robot's row of the sample bags' results table (bags/results.md)."""
    line = next(row for row in (SAMPLE_BAGS / 'results.md').read_text().splitlines()
                if row.startswith(f'| {model} |'))
    return [cell.strip() for cell in line.strip().strip('|').split('|')]


def test_the_series_means_over_its_target_cycles(tmp_path: Path) -> None:
    """With --cycles 12 the table matches the series' results table of the sample bags."""
    built = build_report(BAGS[:2], tmp_path, ReportOptions(steady_cycles=12))
    row = _results_row('A')
    # C̄_T ± u_c of both tests (the series adds the statistical part), both changes ± u.
    cells = [row[2].split(' (stat.')[0], row[3].split(' (stat.')[0], row[5], row[6]]
    assert all('±' in cell for cell in cells)
    for cell in cells:
        assert cell in built.table
    assert set(built.figures) == {f for f in FIGURES if f.endswith('_A.png')}


def test_the_experiments_verb_builds_the_report_of_its_bags(tmp_path: Path) -> None:
    from bifr_bench.cli.experiments import _build_report

    page = _build_report(BAGS, tmp_path / 'report', 12)
    assert page == tmp_path / 'report' / 'report.html' and page.exists()
    table = (tmp_path / 'report' / 'change_table.md').read_text()
    # The fixed test's mean holds every cycle until the motor stopped (the tare protocol).
    for model in ('A', 'B'):
        row = _results_row(model)
        assert f'| {row[8].split(" (")[0]} |' in table and row[5] in table


def test_options_and_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(AnalysisError, match='two bags of the fixed test of Model A'):
        build_report([BAGS[0], BAGS[0]], tmp_path)
    with pytest.raises(AnalysisError, match=r'no oscillatory test of Model A at 8 Hz'):
        build_report(BAGS[:2], tmp_path, ReportOptions(frequency=8.0))
    with pytest.raises(AnalysisError, match=r'station r/R = 1.5 of Model A'):
        build_report(BAGS[:2], tmp_path, ReportOptions(stations={'A': (1.5,)}))
    empty = tmp_path / 'empty'
    empty.mkdir()
    assert main(['report', str(empty), '-o', str(tmp_path / 'r')]) == 1
    assert 'has no metadata.yaml' in capsys.readouterr().err


def test_report_command(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(['report', str(BAGS[0]), str(BAGS[1]), '-o', str(tmp_path),
                 '--stations-a', '0.3', '--config', 'B=unused.yaml']) == 0
    out = capsys.readouterr().out
    assert f'report: {(tmp_path / "report.html").resolve()} (4 figures' in out
    assert '| A | 6.00 |' in out
    assert main(['report', str(BAGS[0]), '--config', 'C=x.yaml', '-o', str(tmp_path)]) == 1
    assert "--config 'C=x.yaml': expected MODEL=FILE" in capsys.readouterr().err
