"""Benchmark of the virtual bench's node graph at the default sensor rates.

Starts bench_sim and the four sensor nodes (plus the estimator and model with --all) as
separate processes, subscribes to every topic from this independent process (raw, as a
recorder does), and reports per topic the samples published (the sensors' sample grid
between the first and last stamp received) vs received, the CPU each node used, and the
physics step cost as a fraction of real time.

    tools/setup.sh && source tools/env.sh && python bench/bench_graph.py [--seconds 60] [--all]
        [--time-scale K]

``--time-scale K`` runs the virtual bench K times faster than real time, so every sensor
publishes K times its default rate (in wall time): with ``--all`` it measures the estimator
at K× its input rate, and prints what the estimator counted as lost in transport or as
gaps in its streams (lossless: zeros). The load average is printed before and after.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import psutil
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from sensor_msgs.msg import JointState

from bifr_bench import topics
from bifr_bench.ros.time import to_nanoseconds
from bifr_bench.testing import GraphProbe, ManagedProcess, node_command, reserve_domain
from bifr_bench.topics import absolute
from bifr_msgs.msg import (
    BenchState,
    CycleKinematics,
    CyclePrediction,
    MarkerFrame,
    StroboscopeFrequency,
    VibrationVelocity,
)

TOPICS = {  # topic: (type, sample period in ns)
    absolute(topics.BENCH_STATE): (BenchState, 10_000_000),
    absolute(topics.LOAD_CELL_WRENCH): (WrenchStamped, 1_000_000),
    absolute(topics.PENDULUM_JOINT_STATES): (JointState, 1_000_000),
    absolute(topics.MOCAP_MARKERS): (MarkerFrame, 5_000_000),
    absolute(topics.STROBOSCOPE_FREQUENCY): (StroboscopeFrequency, 500_000_000),
}


def _percentiles(values: list[float]) -> str:
    p50, p99 = np.percentile(np.asarray(values) * 1e3, [50, 99])
    return f'p50 {p50:7.2f} ms   p99 {p99:7.2f} ms   ({len(values)} messages)'


def _report_latency(delta_v, cycles, predictions, diagnostics) -> None:
    """Wall-clock latency of the estimates from the stamps of the samples they include."""
    newest, signal = [], []
    for message, received in zip(delta_v.messages, delta_v.receive_wall, strict=True):
        last = to_nanoseconds(message.header.stamp) * 1e-9 + message.time_offset[-1]
        # The differentiator's output at t needs the encoder up to t + latency.
        newest.append(received - (last + message.latency))
        signal.append(received - last)
    print('\nlatency, stamp of the newest sample included -> estimate received:')
    print(f'  Δv stream (encoder sample)   {_percentiles(newest)}')
    print(f'  Δv stream (the Δv sample)    {_percentiles(signal)}')
    ends = [received - (to_nanoseconds(c.header.stamp) * 1e-9 + c.period)
            for c, received in zip(cycles.messages, cycles.receive_wall, strict=True)]
    print(f'  cycle (end of cycle)         {_percentiles(ends)}')
    cycle_ends = {c.cycle_index: to_nanoseconds(c.header.stamp) * 1e-9 + c.period
                  for c in cycles.messages}
    model = [received - cycle_ends[p.cycle_index]
             for p, received in zip(predictions.messages, predictions.receive_wall, strict=True)
             if p.cycle_index in cycle_ends]
    print(f'  model prediction (cycle end) {_percentiles(model)}')
    fractions = [float(v.value) for m in diagnostics for s in m.status for v in s.values
                 if v.key == 'compute_fraction_of_period_max']
    if fractions:
        print(f'model per-cycle compute: at most {100 * fractions[-1]:.2f}% of the period')


def _report_estimator_losses(diagnostics) -> None:  # noqa: ANN001
    """What the estimator's last status counted as lost in transport and as stream gaps."""
    values = {}
    for message in diagnostics:
        for status in message.status:
            if 'estimator' in status.name:
                values = {v.key: v.value for v in status.values}
    keys = sorted(k for k in values if k.startswith('lost_in_transport.') or 'gap' in k
                  or k in ('received_messages', 'malformed_messages'))
    print('\nestimator diagnostics (last status): '
          + (', '.join(f'{k} = {values[k]}' for k in keys) if keys else 'none received'))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--seconds', type=float, default=60.0)
    parser.add_argument('--setup', default='oscillatory', choices=('fixed', 'oscillatory'))
    parser.add_argument('--model', default='A', choices=('A', 'B'))
    parser.add_argument('--all', action='store_true',
                        help='also run estimator and model, and measure their latency; this '
                        'probe then subscribes to their outputs only, so that its own load '
                        'does not delay what it measures')
    parser.add_argument('--time-scale', type=float, default=1.0,
                        help='bench_sim time_scale: the sensors publish this many times their '
                        'default rates in wall time (default: 1)')
    args = parser.parse_args()
    print(f'load average before: {" ".join(f"{x:.1f}" for x in os.getloadavg())}')
    if 'ROS_DOMAIN_ID' not in os.environ:
        domain, _lock = reserve_domain()   # held until this process ends
        os.environ['ROS_DOMAIN_ID'] = str(domain)
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    nodes = ['load_cell', 'pendulum', 'mocap', 'stroboscope']
    if args.all:
        nodes += ['estimator', 'model']
    logs = Path(tempfile.mkdtemp(prefix='bifr-bench-graph-'))
    with contextlib.ExitStack() as stack, GraphProbe('bench_probe') as probe:
        collectors = {} if args.all else {topic: probe.subscribe(topic, cls, raw=True)
                                          for topic, (cls, _) in TOPICS.items()}
        diagnostics = probe.subscribe(topics.DIAGNOSTICS, DiagnosticArray)
        delta_v = probe.subscribe(absolute(topics.ESTIMATOR_DELTA_V), VibrationVelocity)
        cycles = probe.subscribe(absolute(topics.ESTIMATOR_CYCLES), CycleKinematics)
        predictions = probe.subscribe(absolute(topics.MODEL_PREDICTION), CyclePrediction)
        processes = {}
        for name in nodes:
            params = {'robot_model': args.model}
            if name == 'estimator':
                params['setup'] = args.setup
            processes[name] = stack.enter_context(ManagedProcess(
                node_command(name, params), logs / f'{name}.log'))
        processes['bench_sim'] = stack.enter_context(ManagedProcess(
            node_command('bench_sim', {'setup': args.setup, 'robot_model': args.model,
                                       'start_delay': 0.0, 'time_scale': args.time_scale}),
            logs / 'bench_sim.log'))
        probe.spin_until(lambda: all(c.messages for c in collectors.values())
                         and (not args.all or bool(cycles.messages)), 60, 'every topic')
        cpu = {name: psutil.Process(p.pid) for name, p in processes.items()}
        start_cpu = {name: sum(p.cpu_times()[:2]) for name, p in cpu.items()}
        first = {topic: len(c.messages) for topic, c in collectors.items()}
        for collector in (delta_v, cycles, predictions):   # latency at steady running
            collector.messages.clear()
            collector.receive_wall.clear()
        start = time.monotonic()
        print(f'running {args.setup} test of Model {args.model} for {args.seconds:g} s ...',
              flush=True)
        probe.spin_for(args.seconds)
        elapsed = time.monotonic() - start
        used = {name: (sum(p.cpu_times()[:2]) - start_cpu[name]) / elapsed
                for name, p in cpu.items()}
    if collectors:
        print(f'\n{"topic":26} {"published":>10} {"received":>10} {"lost":>6}')
    total_lost = 0
    for topic, collector in collectors.items():
        stamps = np.array([to_nanoseconds(m.header.stamp)
                           for m in collector.decoded()[first[topic]:]])
        period = TOPICS[topic][1]
        published = int(round((stamps[-1] - stamps[0]) / period)) + 1
        received = len(np.unique(stamps))
        total_lost += published - received
        print(f'{topic:26} {published:10d} {received:10d} {published - received:6d}')
    print(f'\n{"node":14} {"CPU (% of one core)":>20}')
    for name, fraction in used.items():
        print(f'{name:14} {100 * fraction:20.1f}')
    print(f'{"whole graph":14} {100 * sum(used.values()):20.1f}')
    if args.all and args.time_scale != 1.0:
        # Stamps are bench time, which runs K times faster than the wall clock.
        print('\nlatency: not measured with --time-scale other than 1')
    elif args.all:
        _report_latency(delta_v, cycles, predictions, diagnostics.messages)
    if args.all:
        _report_estimator_losses(diagnostics.messages)
    costs = [float(v.value) for m in diagnostics.messages for s in m.status for v in s.values
             if v.key == 'physics_cost_fraction_of_real_time']
    if costs:
        print(f'\nphysics step cost: {100 * costs[-1]:.2f}% of real time '
              '(bench_sim diagnostics)')
    print(f'\nlost samples in all: {total_lost}; logs in {logs}')
    print(f'load average after: {" ".join(f"{x:.1f}" for x in os.getloadavg())}')
    return 0 if total_lost == 0 else 1


if __name__ == '__main__':
    sys.exit(main())
