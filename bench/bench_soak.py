#!/usr/bin/env python3
"""Soak: the oscillatory graph with the recorder for a long run — losses, memory, CPU.

    tools/setup.sh && source tools/env.sh && python bench/bench_soak.py [--minutes 10]

Runs `bifr launch bifr_bench oscillatory_test.launch.xml record:=true duration:=...` (bench_sim
ends the run by itself after the given bench time; the other nodes then idle and report),
samples every process's RSS and CPU every --sample-every seconds, and afterwards reads the
whole bag back, decoding every message. Per topic it prints what the publisher says it
published (its last /diagnostics in the bag), what the bag holds, the samples it lost
(holes in the stream's stamp grid), and those published before the recorder had matched
the publisher (the publisher's count against the grid up to its last report). Per process:
RSS at the first and last sample and its growth per minute, and mean CPU (% of one core).
Not a test: it asserts nothing; run it on an otherwise idle machine and state the load
beside the figures.
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time
from collections import Counter, defaultdict
from pathlib import Path

import numpy as np
import psutil

from bifr_bench import topics
from bifr_bench.bag.reader import read_messages
from bifr_bench.ros.time import to_nanoseconds
from bifr_bench.testing import executable, reserve_domain
from bifr_bench.topics import absolute

# Sensor topics: (publishing node, sample period in ns). bench/state: batches of 10 samples.
SENSOR_TOPICS = {absolute(topics.PENDULUM_JOINT_STATES): ('pendulum', 1_000_000),
                 absolute(topics.MOCAP_MARKERS): ('mocap', 5_000_000),
                 absolute(topics.STROBOSCOPE_FREQUENCY): ('stroboscope', 500_000_000)}
CYCLES = absolute(topics.ESTIMATOR_CYCLES)
MEAN_THRUST = absolute(topics.ESTIMATOR_MEAN_THRUST)
PREDICTION = absolute(topics.MODEL_PREDICTION)
START_DELAY = 3.0  # s, the launch file's default rest before the motor starts


def _label(process: psutil.Process) -> str:
    try:
        argv = process.cmdline()
    except psutil.Error:
        return f'pid {process.pid}'
    if 'record' in argv:
        return 'recorder'
    if 'launch' in argv:
        return 'launch'
    nodes = [Path(w).name for w in argv if '/lib/bifr_bench/' in w and not w.endswith('/bifr')]
    return nodes[0] if nodes else Path(argv[0]).name if argv else f'pid {process.pid}'


def _sample(launch: psutil.Process, history: dict[str, list[tuple[float, int, float]]]) -> None:
    """Append (time, RSS bytes, CPU seconds) of every process of the launch."""
    now = time.monotonic()
    for process in [launch, *launch.children(recursive=True)]:
        try:
            with process.oneshot():
                cpu = process.cpu_times()
                history[f'{_label(process)} ({process.pid})'].append(
                    (now, process.memory_info().rss, cpu.user + cpu.system))
        except psutil.Error:
            continue


def _last_reports(messages: list[tuple[int, object]]
                  ) -> tuple[dict[str, dict[str, str]], dict[str, int]]:
    """Each node's last diagnostics (key: value) and when the recorder received it (ns)."""
    reports: dict[str, dict[str, str]] = {}
    received: dict[str, int] = {}
    for timestamp, message in messages:
        for status in message.status:  # type: ignore[attr-defined]
            name = status.name.lstrip('/')
            reports[name] = {v.key: v.value for v in status.values}
            received[name] = timestamp
    return reports, received


def _report_bag(bag: Path) -> None:
    """Decode the whole bag and print what each publisher sent against what it holds."""
    counts: Counter[str] = Counter()
    stamps: dict[str, list[int]] = defaultdict(list)
    received: dict[str, list[int]] = defaultdict(list)
    diagnostics = []
    for item in read_messages(bag):   # decodes every message: the bag's integrity
        counts[item.topic] += 1
        header = getattr(item.message, 'header', None)
        if item.topic in SENSOR_TOPICS and header is not None:
            stamps[item.topic].append(to_nanoseconds(header.stamp))
            received[item.topic].append(item.timestamp)
        if item.topic == topics.DIAGNOSTICS:
            diagnostics.append((item.timestamp, item.message))
    reports, reported_at = _last_reports(diagnostics)
    print(f'\n{sum(counts.values())} messages decoded end to end\n')
    # A sensor publishes on a regular grid of stamps, so a sample the recorder lost is a
    # hole in the bag's grid. The samples published before the recorder matched are those
    # of the publisher's count that the grid does not hold; bench_sim's end shuts the launch
    # down (on_exit="shutdown"), so a sensor's last report is up to its 1 s diagnostics
    # period older than its last sample: its count is compared with the grid up to the last
    # sample received before that report (samples in flight then may count one way or other).
    print(f'{"topic":28} {"published":>10} {"in bag":>10} {"lost":>6} {"before match":>12}'
          '   (lost: holes in the grid; published, before match: at the last report)')
    for topic, (node, period) in SENSOR_TOPICS.items():
        published = int(reports.get(node, {}).get('published_samples', -1))
        grid = np.asarray(stamps[topic])
        until = np.asarray(received[topic]) <= reported_at.get(node, 0)
        inside = int(round((grid[-1] - grid[0]) / period)) + 1 if grid.size else 0
        inside_then = (int(round((grid[until][-1] - grid[0]) / period)) + 1
                       if until.any() else 0)
        print(f'{topic:28} {published:>10} {counts[topic]:>10} {inside - grid.size:>6} '
              f'{published - inside_then:>12}')
    estimator, model = reports.get('estimator', {}), reports.get('model', {})
    print(f'{CYCLES:28} {estimator.get("cycles.completed", "?"):>10} {counts[CYCLES]:>10}')
    print(f'{MEAN_THRUST:28} {estimator.get("cycles.steady", "?"):>10} '
          f'{counts[MEAN_THRUST]:>10}')
    print(f'{PREDICTION:28} {model.get("cycles_predicted", "?"):>10} {counts[PREDICTION]:>10}')
    print(f'\nestimator: cycles incomplete {estimator.get("cycles.incomplete", "?")}, '
          f'encoder gaps {estimator.get("encoder.gaps", "?")}, lost in transport '
          f'{estimator.get("lost_in_transport.pendulum/joint_states", "?")} encoder samples; '
          f'model rejected {model.get("cycles_rejected", "?")} cycles')


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--minutes', type=float, default=10.0, help='bench time of the run')
    parser.add_argument('--sample-every', type=float, default=30.0,
                        help='seconds between two RSS/CPU samples')
    parser.add_argument('--model', default='A', choices=('A', 'B'))
    parser.add_argument('-o', '--output', type=Path, default=None,
                        help='directory for the bag and the log (default: a temporary one)')
    args = parser.parse_args()
    if not (args.minutes > 0 and args.sample_every > 0):
        parser.error('--minutes and --sample-every must be positive')
    out = args.output or Path(tempfile.mkdtemp(prefix='bifr-soak-'))
    out.mkdir(parents=True, exist_ok=True)
    bag = out / 'bag'
    domain, _lock = reserve_domain()
    env = {**os.environ, 'ROS_DOMAIN_ID': str(domain),
           'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST'}
    duration = START_DELAY + 60.0 * args.minutes
    command = [executable('bifr_bench', 'bifr'), 'launch', 'bifr_bench',
               'oscillatory_test.launch.xml', f'robot_model:={args.model}', 'record:=true',
               f'bag:={bag}', f'duration:={duration:g}']
    print(f'soak: oscillatory test of Model {args.model}, {args.minutes:g} min with the '
          f'recorder (load average {os.getloadavg()[0]:.1f}) ...', flush=True)
    history: dict[str, list[tuple[float, int, float]]] = defaultdict(list)
    with open(out / 'launch.log', 'wb') as log:
        launched = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env,
                                    start_new_session=True)
    launch = psutil.Process(launched.pid)
    try:
        time.sleep(5.0)   # the nodes start; the first sample sees them all
        next_sample = time.monotonic()
        while True:
            names = {_label(p) for p in launch.children(recursive=True)}
            if time.monotonic() >= next_sample:
                _sample(launch, history)
                next_sample += args.sample_every
            if 'bench_sim' not in names:
                break   # the run is over: bench_sim has run its duration
            if launched.poll() is not None:
                print(f'the launch ended early ({launched.returncode}); see {out}/launch.log')
                return 1
            time.sleep(0.5)
        _sample(launch, history)
        time.sleep(3.0)   # two more diagnostics of every node reach the bag
    finally:
        os.killpg(launched.pid, signal.SIGINT)
        launched.wait(timeout=60)
    print(f'launch ended with {launched.returncode}; reading {bag} back ...', flush=True)
    _report_bag(bag)
    # Growth over the second half: the first minutes fill the DDS histories (depth 5000)
    # and the estimator's buffers, a one-off; a leak goes on growing.
    print(f'\n{"process":28} {"RSS first":>10} {"RSS last":>10} {"growth, 2nd half":>17} '
          f'{"CPU":>7}')
    for name, samples in sorted(history.items()):
        if len(samples) < 3:
            continue
        (t0, rss0, cpu0), (t1, rss1, cpu1) = samples[0], samples[-1]
        tm, rssm, _ = samples[len(samples) // 2]
        print(f'{name:28} {rss0 / 2**20:>8.1f}MB {rss1 / 2**20:>8.1f}MB '
              f'{(rss1 - rssm) / 2**20 / ((t1 - tm) / 60):>+11.2f}MB/min '
              f'{100 * (cpu1 - cpu0) / (t1 - t0):>6.1f}%')
    print(f'\nload average at the end {os.getloadavg()[0]:.1f}; bag and log in {out}')
    print(f'reproduce: python bench/bench_soak.py --minutes {args.minutes:g} '
          f'--model {args.model}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
