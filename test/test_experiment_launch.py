"""The experiment launch files under `bifr launch`: the graph comes up, Ctrl-C ends it all,
and a replayed bag gives the estimator's and model's live outputs again."""

from __future__ import annotations

import signal
from pathlib import Path

import numpy as np
import psutil
import pytest

from bifr_bench.experiments.offline import by_start, recorded_outputs
from bifr_bench.testing import GraphProbe, ManagedProcess, executable
from bifr_msgs.msg import CycleKinematics, CyclePrediction

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[1]
EXPECTED = {
    'fixed_test.launch.xml': ['/bench/state', '/load_cell/wrench', '/mocap/markers',
                              '/stroboscope/frequency', '/estimator/cycles',
                              '/model/prediction'],
    'oscillatory_test.launch.xml': ['/bench/state', '/pendulum/joint_states', '/mocap/markers',
                                    '/stroboscope/frequency', '/estimator/delta_v',
                                    '/estimator/cycles', '/model/prediction'],
}


def _descendants(pid: int) -> list[psutil.Process]:
    return psutil.Process(pid).children(recursive=True)


@pytest.mark.parametrize('launch_file', sorted(EXPECTED))
def test_experiment_comes_up_and_ctrl_c_ends_every_process(launch_file: str,
                                                          log_dir: Path) -> None:
    command = [executable('bifr_bench', 'bifr'), 'launch', 'bifr_bench', launch_file,
               'robot_model:=B']
    with GraphProbe() as probe, ManagedProcess(command, log_dir / 'launch.log') as launch:
        topics = EXPECTED[launch_file]

        def all_published() -> bool:
            names = {name for name, _ in probe.node.get_topic_names_and_types()}
            return set(topics) <= names and all(
                probe.node.count_publishers(t) > 0 for t in topics)

        probe.spin_until(all_published, 60, f'the topics of {launch_file}')
        cycles = probe.subscribe('/estimator/cycles', CycleKinematics)
        probe.spin_until(lambda: bool(cycles.messages), 60, 'a flapping cycle')
        children = _descendants(launch.pid)
        assert len(children) >= 6, [c.name() for c in children]
        launch.signal(signal.SIGINT)
        assert launch.wait(timeout=40) == 0, launch.output()[-3000:]
    gone, alive = psutil.wait_procs(children, timeout=5)
    for process in alive:  # not to leave them on the domain the next test reserves
        process.kill()
    assert not alive, f'left behind: {[p.pid for p in alive]}'
    output = launch.output()
    assert 'process has died' not in output, output[-6000:]   # with a slow stop's stacks


def test_replayed_bag_gives_the_live_outputs_again(log_dir: Path) -> None:
    bag = ROOT / 'bags' / 'oscillatory_A'
    command = [executable('bifr_bench', 'bifr'), 'launch', 'bifr_bench', 'replay.launch.xml',
               f'bag:={bag}', 'setup:=oscillatory', 'robot_model:=A']
    live = recorded_outputs(bag)
    live_cycles = by_start(live.cycles)
    last_steady = max(k for k, c in live_cycles.items() if c.steady)
    with GraphProbe() as probe:
        cycles = probe.subscribe('/replay/estimator/cycles', CycleKinematics)
        predictions = probe.subscribe('/replay/model/prediction', CyclePrediction)
        with ManagedProcess(command, log_dir / 'launch.log') as launch:
            probe.spin_until(lambda: 'player-1]: process has finished cleanly' in
                             launch.output(), 60, 'the end of the replay')
            # The bag holds the samples that closed every cycle the live estimator closed:
            # the replay's estimator and model answer the last one too.
            probe.spin_until(lambda: last_steady in by_start(predictions.messages), 30,
                             'the prediction of the last steady live cycle')
            launch.signal(signal.SIGINT)
            assert launch.wait(timeout=40) == 0, launch.output()[-3000:]
    replayed = by_start(cycles.messages)
    common = [k for k in sorted(set(live_cycles) & set(replayed))
              if live_cycles[k].steady and replayed[k].steady]
    assert len(common) >= 10
    for start in common:
        for field in ('flapping_angle', 'delta_v'):
            # To rounding, on the profile's scale (see test_offline.py).
            expected = np.asarray(getattr(live_cycles[start], field))
            np.testing.assert_allclose(getattr(replayed[start], field), expected, rtol=1e-9,
                                       atol=1e-10 * np.max(np.abs(expected), initial=0.0))
    live_predictions, replayed_predictions = by_start(live.predictions), by_start(
        predictions.messages)
    for start in common:
        assert replayed_predictions[start].mean_thrust_coefficient_with_vibration == \
            pytest.approx(live_predictions[start].mean_thrust_coefficient_with_vibration,
                          rel=1e-9)
