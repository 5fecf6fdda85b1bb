"""The command line: evaluate and fit, and its error messages."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from bifr_model.cli import main
from bifr_model.config import default_config, default_config_path, load_config, read_section
from bifr_model.csvio import read_columns, write_columns
from bifr_model.kinematics import flapping_profile
from bifr_model.prediction import model_cycle, uniform_phase


def test_evaluate_with_a_delta_v_history(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    phase = uniform_phase(128)
    delta_v = 0.05 * np.sin(2 * np.pi * phase)
    write_columns(tmp_path / 'dv.csv', {'phase': phase, 'delta_v': delta_v})
    status = main(['evaluate', str(default_config_path('A')), '--delta-v',
                   str(tmp_path / 'dv.csv'), '--samples', '128', '--output',
                   str(tmp_path / 'ct.csv')])
    assert status == 0
    out = capsys.readouterr().out
    expected = model_cycle(default_config('A'), 128, delta_v=delta_v)
    assert f'mean C_T0 = {expected.mean_ct0:.6f}' in out
    assert f'mean C_Tv = {expected.mean_ctv:.6f}' in out
    assert f'{100 * expected.relative_change:+.4f} %' in out
    table = read_columns(tmp_path / 'ct.csv', [('ctv',)])
    assert np.allclose(table['ctv'], expected.ctv, rtol=1e-15)


def test_evaluate_with_a_timed_history_folds_it_by_the_period(
        tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    period = 1 / 6.0
    time = np.arange(64 * 5) * period / 64
    write_columns(tmp_path / 'dv.csv', {'time': time,
                                        'delta_v': 0.05 * np.cos(2 * np.pi * time / period)})
    assert main(['evaluate', '--model', 'B', '--delta-v', str(tmp_path / 'dv.csv'),
                 '--samples', '64']) == 0
    expected = model_cycle(default_config('B'), 64,
                           delta_v=0.05 * np.cos(2 * np.pi * uniform_phase(64)))
    assert f'mean C_Tv = {expected.mean_ctv:.6f}' in capsys.readouterr().out


def test_fit_writes_a_loadable_configuration_keeping_other_sections(
        tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    config = default_config('A')
    source = tmp_path / 'robot.yaml'
    source.write_text(default_config_path('A').read_text()
                      + 'sensors:\n  load_cell: {rate: 1000}\n')
    phase = uniform_phase(64)
    phi = flapping_profile(config.robot).evaluate(2 * np.pi * phase)[0]
    thrust = model_cycle(config, 64).thrust0 * 1.1
    write_columns(tmp_path / 'thrust.csv', {'phase': phase, 'flapping_angle_deg': np.degrees(phi),
                                            'thrust': thrust})
    out_path = tmp_path / 'fitted.yaml'
    assert main(['fit', str(source), str(tmp_path / 'thrust.csv'), '-o', str(out_path),
                 '--starts', '1']) == 0
    captured = capsys.readouterr()
    assert 'R² = ' in captured.out and 'start 1/1' in captured.err
    fitted = load_config(out_path)
    assert fitted.robot == config.robot
    assert read_section(out_path, 'sensors') == {'load_cell': {'rate': 1000}}
    assert model_cycle(fitted, 64).thrust0.mean() == pytest.approx(thrust.mean(), rel=1e-3)


def test_user_errors_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    bad = tmp_path / 'bad.yaml'
    bad.write_text(default_config_path('A').read_text().replace('mass: 0.005', 'mass: -5'))
    assert main(['evaluate', str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.startswith('error: ') and 'robot.mass = -5.0' in err and 'Traceback' not in err
    (tmp_path / 'dv.csv').write_text('phase,delta_v\n0.0,1\n0.5,abc\n')
    assert main(['evaluate', '--delta-v', str(tmp_path / 'dv.csv')]) == 2
    assert "row 3, column 'delta_v': 'abc'" in capsys.readouterr().err
    (tmp_path / 'dv.csv').write_text('t,dv\n0.0,1\n')
    assert main(['evaluate', '--delta-v', str(tmp_path / 'dv.csv')]) == 2
    assert "no column 'phase' or 'time'" in capsys.readouterr().err


def test_default_prints_the_commented_file(capsys: pytest.CaptureFixture) -> None:
    assert main(['default', 'B']) == 0
    assert 'ASSUMPTION' in capsys.readouterr().out
