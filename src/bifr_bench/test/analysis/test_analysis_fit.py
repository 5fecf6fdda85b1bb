"""bifr fit: the model fitted to a fixed test's phase-averaged load-cell thrust."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from analysis_bags import SAMPLE_BAGS, sample_messages, write_bag
from bifr_model.config import load_config, read_section
from bifr_model.prediction import predict_cycle

from bifr_bench.analysis.averaging import average_cycles
from bifr_bench.analysis.bagdata import read_cycles
from bifr_bench.analysis.errors import AnalysisError
from bifr_bench.analysis.fitting import fit_bag, write_parameters
from bifr_bench.analysis.load_cell_response import load_cell_settings, undo_load_cell
from bifr_bench.analysis.robots import config_path, robot_config
from bifr_bench.cli.main import main


def r_squared(values: np.ndarray, reference: np.ndarray) -> float:
    return 1.0 - float(np.sum((values - reference) ** 2)
                       / np.sum((reference - reference.mean()) ** 2))


def load_cell(model: str):  # noqa: ANN201
    return load_cell_settings(read_section(config_path(model), 'sensors')['load_cell'])


@pytest.mark.parametrize('model', ['A', 'B'])
def test_fit_recovers_the_generating_thrust_history(model: str) -> None:
    """The bench generated the bag with the installed configuration's coefficients: the
    fitted model, driven by the measured φ, gives that configuration's thrust history."""
    config = robot_config(model)
    fit = fit_bag(SAMPLE_BAGS / f'fixed_{model}', config, starts=1, load_cell=load_cell(model))
    average = fit.average
    assert average.count >= 10 and average.phase.size == 128
    assert abs(average.frequency - 6.0) < 0.01
    assert fit.result.r_squared > 0.999
    generating = predict_cycle(config, average.phase, average.flapping_angle,
                               average.period).thrust0
    fitted = predict_cycle(fit.result.config, average.phase, average.flapping_angle,
                           average.period).thrust0
    assert r_squared(fitted, generating) > 0.99
    # Without undoing the load cell's response the same comparison is visibly worse.
    assert r_squared(average.thrust, generating) < r_squared(fit.thrust, generating)


# The early stop of the multi-start may change R² by no more than this (it picks the best
# of fewer starts that found the same minimum; the last digits of the optimum may differ).
R_SQUARED_TOLERANCE = 1e-9


@pytest.mark.parametrize('model', ['A', 'B'])
def test_stopping_the_starts_early_keeps_the_sample_bag_fit(model: str) -> None:
    """The four starts of `bifr fit` find one minimum: stopping once two agree gives the
    R² of running all four, in fewer starts."""
    config, cell = robot_config(model), load_cell(model)
    early = fit_bag(SAMPLE_BAGS / f'fixed_{model}', config, load_cell=cell)
    every = fit_bag(SAMPLE_BAGS / f'fixed_{model}', config, load_cell=cell, agreement=0.0)
    assert every.result.starts == 4 and early.result.starts < 4
    assert early.result.evaluations < every.result.evaluations
    assert abs(early.result.r_squared - every.result.r_squared) <= R_SQUARED_TOLERANCE
    assert early.result.r_squared > 0.999


def test_undoing_the_load_cell_response_is_exact_on_its_pass_band() -> None:
    """A periodic history run through the sensor's own filter comes back unchanged."""
    from bifr_bench.sensors.load_cell import LoadCellModel, LoadCellSettings

    settings = LoadCellSettings(noise=0.0, offset=0.0, drift=0.0)
    period, n = 1 / 6.25, 160  # 160 samples of 1 ms per cycle
    t = np.arange(40 * n) * 1e-3
    truth = 0.02 + 0.01 * np.sin(2 * np.pi * t / period) + 0.004 * np.cos(6 * np.pi * t / period)
    read = LoadCellModel(settings).read(t, truth)
    last = read[-n:]
    recovered = undo_load_cell(last, period, settings)
    assert np.max(np.abs(recovered - truth[-n:])) < 1e-6
    assert np.max(np.abs(last - truth[-n:])) > 1e-3


def test_the_written_yaml_loads_where_the_model_node_loads_it(tmp_path: Path) -> None:
    from bifr_bench.config import load_model_config

    config = robot_config('A')
    fit = fit_bag(SAMPLE_BAGS / 'fixed_A', config, starts=1, load_cell=load_cell('A'))
    path = tmp_path / 'model_parameters.yaml'
    write_parameters(fit, path, config_path('A'))
    loaded = load_model_config(path)
    assert loaded.aerodynamics == fit.result.config.aerodynamics
    assert loaded.robot == config.robot
    assert read_section(path, 'sensors') == read_section(config_path('A'), 'sensors')
    text = path.read_text()
    assert text.startswith('# Model A fitted by `bifr fit`') and 'R² = ' in text
    assert load_config(path) == loaded


def test_fit_command_writes_parameters_figure_and_data(tmp_path: Path,
                                                        capsys: pytest.CaptureFixture[str]
                                                        ) -> None:
    assert main(['fit', str(SAMPLE_BAGS / 'fixed_A'), '-o', str(tmp_path), '--starts',
                 '1']) == 0
    out = capsys.readouterr().out
    assert 'R² = 0.99' in out and 'load-cell response undone' in out
    assert (tmp_path / 'fit.png').read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    rows = np.loadtxt(tmp_path / 'fit.csv', delimiter=',', skiprows=1)
    assert rows.shape == (128, 6)
    load_config(tmp_path / 'model_parameters.yaml')


def test_fit_of_an_oscillatory_test_says_it_needs_a_fixed_one(
        capsys: pytest.CaptureFixture[str]) -> None:
    assert main(['fit', str(SAMPLE_BAGS / 'oscillatory_A')]) == 1
    error = capsys.readouterr().err
    assert 'bifr fit: error:' in error
    assert 'oscillatory test; bifr fit needs a fixed test' in error


def test_a_bag_without_steady_cycles_is_named(tmp_path: Path) -> None:
    cycles = sample_messages('fixed_B', '/estimator/cycles')[:8]
    for cycle in cycles:
        cycle.steady = False
    bag = write_bag(tmp_path / 'unsteady', {
        '/estimator/cycles': ('bifr_msgs/msg/CycleKinematics', cycles)})
    with pytest.raises(AnalysisError, match=r'none of its 8 cycles is steady'):
        fit_bag(bag, robot_config('B'))


@pytest.mark.parametrize('topics, message', [
    ({}, r'holds no /estimator/cycles: it is not the recording of a test'),
    ({'/estimator/cycles': ('bifr_msgs/msg/CycleKinematics', [])},
     r'holds no flapping cycle on /estimator/cycles'),
])
def test_an_empty_bag_is_named(tmp_path: Path, topics: dict, message: str,
                               capsys: pytest.CaptureFixture[str]) -> None:
    bag = write_bag(tmp_path / 'empty', topics)
    with pytest.raises(AnalysisError, match=message):
        read_cycles(bag)
    assert main(['fit', str(bag)]) == 1
    assert message.replace('\\', '') in capsys.readouterr().err.replace('\\', '')


def test_a_bag_of_the_other_robot_is_refused() -> None:
    with pytest.raises(AnalysisError, match='is of Model A, the configuration of Model B'):
        fit_bag(SAMPLE_BAGS / 'fixed_A', robot_config('B'))


def test_phase_average_is_the_mean_over_cycles() -> None:
    data = read_cycles(SAMPLE_BAGS / 'fixed_A')
    average = average_cycles(data.cycles)
    assert average.count == len(data.cycles)
    np.testing.assert_allclose(average.thrust, np.mean([c.thrust for c in data.cycles], 0))
    assert average.period == pytest.approx(np.mean([c.period for c in data.cycles]))
