"""The lab launch files start the real instruments' sources, no virtual bench, and the same
nodes (so the same topics) as the virtual bench's tests."""

from pathlib import Path

import pytest

from bifr_bench.launching.parser import load

LAUNCH = Path(__file__).resolve().parents[1] / 'launch'


def _sources(name: str, arguments: dict[str, str] | None = None) -> dict[str, str]:
    plan = load(LAUNCH / f'{name}.launch.xml', arguments)
    return {p.name: next((a.split(':=', 1)[1] for a in p.argv if a.startswith('source:=')), '')
            for p in plan.processes}


@pytest.mark.parametrize('setup, sensor, source', [
    ('fixed', 'load_cell', 'daqmx'), ('oscillatory', 'pendulum', 'serial')])
def test_lab_launch_files_choose_the_real_sources(setup: str, sensor: str, source: str) -> None:
    lab = _sources(f'lab_{setup}_test')
    virtual = _sources(f'{setup}_test')
    assert set(lab) == set(virtual) - {'bench_sim'}
    assert lab[sensor] == source and lab['mocap'] == 'natnet' and lab['stroboscope'] == 'manual'


def test_each_sensor_source_can_be_chosen() -> None:
    lab = _sources('lab_oscillatory_test', {'encoder_source': 'daqmx',
                                            'stroboscope_source': 'serial'})
    assert lab['pendulum'] == 'daqmx' and lab['stroboscope'] == 'serial'
    assert _sources('oscillatory_test', {'source': 'csv'})['mocap'] == 'csv'
