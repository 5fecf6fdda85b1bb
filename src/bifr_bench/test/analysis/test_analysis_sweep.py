"""bifr sweep: the plan, the skip rule, failures, the summary; one real run (slow)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from analysis_bags import SAMPLE_BAGS

from bifr_bench.analysis.errors import AnalysisError
from bifr_bench.analysis.sweep import plan_sweep, run_sweep, summary_table
from bifr_bench.experiments.results import read_result
from bifr_bench.experiments.series import ExperimentError, ExperimentPlan, run_experiment


def test_plan_names_one_bag_per_run_and_passes_the_frequency(tmp_path: Path) -> None:
    runs = plan_sweep(tmp_path, [6.0, 7.5], ['A', 'B'], ['fixed', 'oscillatory'], 12,
                      ('seed:=3',))
    assert len(runs) == 8
    assert runs[0].plan.bag == tmp_path / 'bags' / 'fixed_A_6.00Hz'
    assert runs[-1].plan.bag == tmp_path / 'bags' / 'oscillatory_B_7.50Hz'
    assert runs[-1].plan.log == tmp_path / 'logs' / 'oscillatory_B_7.50Hz.log'
    assert runs[5].plan.launch_arguments == ('frequency:=7.5', 'seed:=3')
    assert {r.plan.steady_cycles for r in runs} == {12}


@pytest.mark.parametrize('frequencies, arguments, message', [
    ([6.0, 6.001], (), 'one is given twice'),
    ([6.0, 6.1], (), r'6 and 6.1 Hz lie within 2% of each other'),
    ([0.0], (), 'must be a positive number'),
    ([], (), 'no frequency'),
    ([6.0], ('frequency:=7',), 'set by the sweep'),
])
def test_plan_errors(tmp_path: Path, frequencies: list[float], arguments: tuple[str, ...],
                     message: str) -> None:
    with pytest.raises(AnalysisError, match=message):
        plan_sweep(tmp_path, frequencies, ['A'], ['fixed'], 12, arguments)


def test_existing_bags_are_skipped_unless_forced(tmp_path: Path) -> None:
    runs = plan_sweep(tmp_path, [6.0], ['A'], ['fixed', 'oscillatory'], 12)
    shutil.copytree(SAMPLE_BAGS / 'fixed_A', runs[0].plan.bag)
    ran: list[ExperimentPlan] = []

    def runner(plan: ExperimentPlan, progress: object) -> object:
        ran.append(plan)
        if plan.setup == 'oscillatory':
            raise ExperimentError('the launch ended early (exit 1); see the log')
        shutil.copytree(SAMPLE_BAGS / 'fixed_A', plan.bag)
        return read_result(plan.bag, plan.steady_cycles)

    lines: list[str] = []
    outcomes = run_sweep(runs, runner, progress=lines.append)
    assert [o.status for o in outcomes] == ['skipped', 'failed']
    assert [p.setup for p in ran] == ['oscillatory']
    assert outcomes[0].result == read_result(runs[0].plan.bag, 12)
    assert 'skipped, ' in lines[0] and '[2/2]' in lines[1]
    table = summary_table(outcomes)
    r = outcomes[0].result
    assert (f'| A | fixed | 6.00 | {r.flapping_frequency:.3f} | {r.thrust_coefficient:.5f} ± '
            f'{r.thrust_coefficient_uncertainty:.5f} | {1e3 * r.thrust:.3f} ± ') in table
    assert 'failed: the launch ended early' in table
    ran.clear()
    outcomes = run_sweep(runs[:1], runner, force=True, progress=lines.append)
    assert [o.status for o in outcomes] == ['ran'] and len(ran) == 1


def test_a_bag_without_a_result_is_reported_not_rerun(tmp_path: Path) -> None:
    runs = plan_sweep(tmp_path, [6.0], ['A'], ['fixed'], 12)
    runs[0].plan.bag.mkdir(parents=True)  # an unfinished recording
    outcomes = run_sweep(runs, lambda plan, progress: pytest.fail('must not run'),
                         progress=lambda line: None)
    assert outcomes[0].status == 'failed'
    assert 'no metadata.yaml' in outcomes[0].message and '--force reruns it' in \
        outcomes[0].message


@pytest.mark.slow
def test_one_real_run_at_the_commanded_frequency(log_dir: Path) -> None:
    output = log_dir / 'sweep'  # kept after the test: the launcher's log is in it
    shutil.rmtree(output, ignore_errors=True)
    runs = plan_sweep(output, [7.0], ['A'], ['fixed'], 4)
    lines: list[str] = []
    outcomes = run_sweep(runs, lambda plan, progress: run_experiment(plan, progress,
                                                                     timeout=90.0),
                         progress=lines.append)
    assert outcomes[0].status == 'ran', (outcomes[0].message, lines)
    result = outcomes[0].result
    assert result is not None and result.cycle_count >= 4
    assert result.flapping_frequency == pytest.approx(7.0, rel=2e-3)
    assert (output / 'bags' / 'fixed_A_7.00Hz' / 'metadata.yaml').exists()
    again = run_sweep(runs, lambda plan, progress: pytest.fail('must be skipped'),
                      progress=lines.append)
    assert again[0].status == 'skipped'


def test_sweep_command_refuses_a_bad_plan(tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    from bifr_bench.cli.main import main

    assert main(['sweep', '-f', '6', '6.001', '-o', str(tmp_path / 's')]) == 1
    assert 'bifr sweep: error: frequencies 6.00 6.00: one is given twice' in \
        capsys.readouterr().err
    assert not (tmp_path / 's').exists()
