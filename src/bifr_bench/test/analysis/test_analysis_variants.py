"""bifr fit --variant and bifr report --variants on the sample bags (issue 14)."""

from __future__ import annotations

import csv
import math
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from analysis_bags import SAMPLE_BAGS
from bifr_model.config import load_config
from bifr_model.variants import VARIANTS

from bifr_bench.analysis.errors import AnalysisError
from bifr_bench.analysis.fitting import configured_load_cell, fit_bag, fixed_cycle
from bifr_bench.analysis.report import Report, ReportOptions, build_report
from bifr_bench.analysis.robots import config_path, robot_config
from bifr_bench.analysis.variants import VARIANT_STARTS
from bifr_bench.cli.main import main

BAGS_A = [SAMPLE_BAGS / 'fixed_A', SAMPLE_BAGS / 'oscillatory_A']
# The generating model, one that changes the added mass, one that turns the rotational
# force normal to the plate, and one that changes nothing for Model A (left out).
CHOSEN = ('paper', 'potential_flow', 'plate_normal', 'sharp_fling_switch')


@pytest.fixture(scope='module')
def report(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Report]:
    yield build_report(BAGS_A, tmp_path_factory.mktemp('variants'),
                       ReportOptions(variants=CHOSEN))


def _rows(report: Report) -> dict[str, dict[str, str]]:
    assert report.variants is not None
    with open(report.variants.with_suffix('.csv'), newline='') as stream:
        return {row['variant']: row for row in csv.DictReader(stream)}


def test_the_paper_row_is_the_fit_of_bifr_fit(report: Report) -> None:
    """The table fits the cycle bifr fit fits: same phase average, load cell undone."""
    rows = _rows(report)
    fit = fit_bag(BAGS_A[0], robot_config('A'), starts=VARIANT_STARTS,
                  load_cell=configured_load_cell(config_path('A')))
    paper = rows['paper']
    assert float(paper['r_squared']) == fit.result.r_squared
    assert float(paper['rms_n']) == fit.result.rms
    assert int(paper['parameters']) == len(fit.result.parameters) == 17
    assert paper['load_cell_undone'] == 'True'
    assert int(paper['fixed_cycles']) == fit.average.count


def test_the_criteria_count_the_parameters(report: Report) -> None:
    rows = _rows(report)
    assert list(rows) == ['paper', 'potential_flow', 'plate_normal']   # the fling: not A's
    n = fixed_cycle(BAGS_A[0], 'A').average.phase.size
    for row in rows.values():
        k, rss = int(row['parameters']), n * float(row['rms_n']) ** 2
        assert float(row['aic']) == pytest.approx(n * math.log(rss / n) + 2 * k, rel=1e-9)
        assert float(row['bic']) == pytest.approx(n * math.log(rss / n) + k * math.log(n),
                                                  rel=1e-9)
    assert min(float(r['delta_aic']) for r in rows.values()) == 0.0
    # The bags were made by the paper's model: the plate-normal force cannot fit them as
    # well (decisively: ΔAIC > 10), the generating model is within 2 of the best.
    assert float(rows['plate_normal']['delta_aic']) > 10.0
    assert float(rows['paper']['delta_aic']) < 2.0


def test_each_variant_predicts_a_change_with_its_uncertainty(report: Report) -> None:
    rows = _rows(report)
    page = report.html.read_text()
    for name, row in rows.items():
        change, u = (float(row['predicted_change_percent']),
                     float(row['predicted_change_uncertainty_percent']))
        assert math.isfinite(change) and 0.0 < u < 1.0
        assert row['oscillatory_bag'].endswith('oscillatory_A')
        line = next(row_line for row_line in report.variants.read_text().splitlines()
                    if row_line.startswith(f'| A | {name} |'))
        assert f'{change:+.3f} ± {u:.3f} %' in line
        assert f'<td>{name}</td>' in page
    measured = float(rows['paper']['measured_change_percent'])
    with open(report.csv, newline='') as stream:
        assert measured == float(next(csv.DictReader(stream))['measured_change_percent'])
    assert 'Model variants fitted to the fixed test' in page
    assert set(report.figures) == {f'figures/{kind}_A.png' for kind in
                                   ('ct_vs_f', 'vibration', 'ct_profile', 'thrust')}


def test_without_an_oscillatory_test_no_change_is_predicted(tmp_path: Path) -> None:
    built = build_report(BAGS_A[:1], tmp_path, ReportOptions(variants=('paper',)))
    assert built.variants is not None
    line = built.variants.read_text().splitlines()[2]
    assert line.startswith('| A | paper | 17 |') and line.endswith('| — | — |')


def test_the_report_has_no_variants_table_unless_asked(tmp_path: Path) -> None:
    built = build_report(BAGS_A[:1], tmp_path)
    assert built.variants is None and not (tmp_path / 'variants.md').exists()
    assert 'Model variants' not in built.html.read_text()
    with pytest.raises(AnalysisError, match=r"variant 'wake' is not allowed \(allowed: paper"):
        build_report(BAGS_A[:1], tmp_path, ReportOptions(variants=('wake',)))


@pytest.mark.parametrize('verb', [['fit', str(BAGS_A[0])], ['report', *map(str, BAGS_A)]])
def test_an_unknown_variant_is_one_line_naming_the_allowed_ones(
        verb: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_:
        main([*verb, '--variant', 'wake'])
    assert exit_.value.code == 2
    error = capsys.readouterr().err
    assert len(error.strip().splitlines()) == 1
    assert error.startswith(f'bifr {verb[0]}: error: argument --variant: invalid choice: '
                            "'wake'")
    assert all(f"'{name}'" in error for name in VARIANTS)


def test_fit_command_fits_a_variant(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                    ) -> None:
    assert main(['fit', str(BAGS_A[0]), '-o', str(tmp_path), '--starts', '1',
                 '--variant', 'potential_flow']) == 0
    out = capsys.readouterr().out
    assert 'model variant potential_flow: added mass' in out
    path = tmp_path / 'model_parameters.yaml'
    fitted = load_config(path)
    assert fitted.aerodynamics.added_mass == 'potential_flow'
    assert fitted.aerodynamics.added_mass_reference == 'leading_edge'
    assert '(model variant potential_flow)' in path.read_text().splitlines()[0]
    rows = np.loadtxt(tmp_path / 'fit.csv', delimiter=',', skiprows=1)
    fitted_thrust, model_thrust = rows[:, 4], rows[:, 5]
    residual = np.sum((model_thrust - fitted_thrust) ** 2)
    assert 1.0 - residual / np.sum((fitted_thrust - fitted_thrust.mean()) ** 2) > 0.999
