#!/usr/bin/env python3
"""Recording throughput of `bifr bag record`, against a bare raw rclpy subscriber.

    python bench/bench_bag.py [--duration S] [--rates R1,R2,...]

For each rate of a rising ladder, a timer-paced publisher process (`bifr topic pub`) sends
WrenchStamped messages on one topic for --duration seconds (reliable, keep last 1000), and a
receiver counts what arrives: a bare subscriber (this script in `--bare` mode: a raw
subscription that only counts, spun like the recorder) and `bifr bag record`, back to back at
each rate. A rate is held when every published message arrived in one of --attempts tries.
Prints each step with the receiver's CPU per message while the publisher ran, the highest
rate each receiver holds and their ratio (the goal: >= 0.9). Run it on an otherwise idle
machine; the figures depend on the CPU. Not a test: it asserts nothing.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

TOPIC, TYPE = '/bench/wrench', 'geometry_msgs/msg/WrenchStamped'
VALUES = '{header: {frame_id: load_cell}, wrench: {force: {z: 0.012}}}'
LADDER = (1000, 2000, 3000, 4000, 5000, 6000, 8000, 10000, 12000, 15000, 20000)


def bare_subscriber() -> int:
    """Count raw messages on TOPIC until SIGINT, then drain and print the count."""
    import rclpy
    from geometry_msgs.msg import WrenchStamped
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.signals import SignalHandlerOptions

    from bifr_bench.bag.qos import bench_qos

    stop = {'now': False}
    signal.signal(signal.SIGINT, lambda *_: stop.update(now=True))
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = Node('bare_subscriber')
    count = {'n': 0}

    def on_message(data: bytes, info: dict[str, Any]) -> None:
        count['n'] += 1

    node.create_subscription(WrenchStamped, TOPIC, on_message, bench_qos(), raw=True)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    print('ready', flush=True)
    while not stop['now']:
        executor.spin_once(timeout_sec=0.1)
    quiet = 0
    while quiet < 2:  # drain, as the recorder does
        before = count['n']
        executor.spin_once(timeout_sec=0.05)
        quiet = quiet + 1 if count['n'] == before else 0
    print(f'received {count["n"]}', flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


def _bifr() -> str:
    from bifr_bench.testing import executable

    return executable('bifr_bench', 'bifr')


def _cpu_seconds(pid: int) -> float:
    """User + system CPU time of a process so far, s (Linux /proc)."""
    fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def _step(receiver: str, rate: int, duration: float, scratch: Path
          ) -> tuple[int, int, float]:
    """One rate with one receiver: (published, received, the receiver's CPU s per message
    while the publisher ran)."""
    from bifr_bench.testing import ManagedProcess

    count = int(rate * duration)
    tag = f'{receiver}_{rate}_{time.monotonic_ns()}'
    if receiver == 'bare':
        argv = [sys.executable, __file__, '--bare']
        ready, done = r'^ready', r'^received (\d+)'
    else:
        argv = [_bifr(), 'bag', 'record', '-o', str(scratch / f'bag_{tag}'), TOPIC]
        ready, done = r'Recording to', r'Recorded (\d+) messages'
    with ManagedProcess(argv, scratch / f'{tag}.log') as process:
        process.wait_for_output(ready, timeout=30)
        cpu = _cpu_seconds(process.pid)
        publish = subprocess.run(
            [_bifr(), 'topic', 'pub', TOPIC, TYPE, VALUES, '--rate', str(rate), '--times',
             str(count), '-w', '1'], capture_output=True, text=True, timeout=duration * 5 + 60)
        published = int(re.search(r'published (\d+)', publish.stdout).group(1))  # type: ignore
        cpu = (_cpu_seconds(process.pid) - cpu) / max(published, 1)
        process.signal(signal.SIGINT)
        received = int(process.wait_for_output(done, timeout=60).group(1))
        process.wait(timeout=30)
    shutil.rmtree(scratch / f'bag_{tag}', ignore_errors=True)
    return published, received, cpu


def main(args: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--bare', action='store_true', help=argparse.SUPPRESS)
    parser.add_argument('--duration', type=float, default=10.0,
                        help='s of publishing per step (default: 10)')
    parser.add_argument('--attempts', type=int, default=2,
                        help='tries per rate and receiver; one lossless try holds it (the '
                             'machine may be shared) (default: 2)')
    parser.add_argument('--rates', default=','.join(map(str, LADDER)),
                        help='the ladder of rates, Hz, comma-separated')
    parsed = parser.parse_args(args)
    if parsed.bare:
        return bare_subscriber()
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    if 'ROS_DOMAIN_ID' not in os.environ:
        from bifr_bench.testing import reserve_domain

        domain, _lock = reserve_domain()   # held until this process ends
        os.environ['ROS_DOMAIN_ID'] = str(domain)
    rates = [int(r) for r in parsed.rates.split(',')]
    held = {'bare': 0, 'record': 0}
    climbing = {'bare': True, 'record': True}
    scratch = Path(tempfile.mkdtemp(prefix='bifr-bench-bag-'))
    try:
        for rate in rates:
            for receiver in ('bare', 'record'):  # back to back: the same machine load
                if not climbing[receiver]:
                    continue
                for attempt in range(1, parsed.attempts + 1):
                    start = time.monotonic()
                    published, received, cpu = _step(receiver, rate, parsed.duration,
                                                     scratch)
                    elapsed = time.monotonic() - start
                    lossless = received == published
                    print(f'{receiver:>6} {rate:>6} Hz (attempt {attempt}): published '
                          f'{published}, received {received} ({elapsed:.1f} s), '
                          f'{cpu * 1e6:.0f} µs CPU per message, {cpu * rate * 100:.1f} % '
                          f'of a core{"" if lossless else "  LOSS"}', flush=True)
                    if lossless:
                        held[receiver] = rate
                        break
                else:
                    climbing[receiver] = False
            if not any(climbing.values()):
                break
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    ceiling = ' (the top of the ladder: raise --rates)' if held['bare'] == rates[-1] else ''
    print(f'bare raw subscriber holds {held["bare"]} msg/s{ceiling}')
    print(f'bifr bag record holds     {held["record"]} msg/s')
    if held['bare']:
        print(f'ratio: {held["record"] / held["bare"]:.2f} (goal >= 0.9)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
