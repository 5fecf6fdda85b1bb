"""``bifr launch [PKG] FILE [name:=value ...]``: run an XML launch file, like ``ros2 launch``."""

from __future__ import annotations

import argparse
import os
import shlex
import time
from pathlib import Path

from bifr_bench.cli.errors import BadEnvironment, CliError, finite_float
from bifr_bench.launching.description import LaunchPlan
from bifr_bench.launching.errors import LaunchError
from bifr_bench.launching.executables import find_launch_file
from bifr_bench.launching.parser import load
from bifr_bench.launching.runner import LaunchRunner
from bifr_bench.network import NetworkSettingsError, network_settings
from bifr_bench.stopping import SIGKILL_TIMEOUT, SIGTERM_TIMEOUT, StopRequest


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``launch`` to ``parser``."""
    parser.add_argument('words', nargs='+', metavar='[PKG] FILE [name:=value]',
                        help='a launch file (path, or package and file name) and its arguments')
    parser.add_argument('-s', '--show-args', action='store_true',
                        help='show the arguments the file declares and exit')
    parser.add_argument('-p', '--print', action='store_true', dest='print_plan',
                        help='print the command line of every process and exit')
    parser.add_argument('--sigterm-timeout', type=finite_float, default=SIGTERM_TIMEOUT,
                        metavar='S', help='s after SIGINT before a process gets SIGTERM '
                        f'(default: {SIGTERM_TIMEOUT:g})')
    parser.add_argument('--sigkill-timeout', type=finite_float, default=SIGKILL_TIMEOUT,
                        metavar='S', help='s after SIGTERM before a process gets SIGKILL '
                        f'(default: {SIGKILL_TIMEOUT:g})')
    parser.set_defaults(run=run)


def _split_words(words: list[str]) -> tuple[Path, dict[str, str]]:
    positional = [w for w in words if ':=' not in w]
    arguments = dict(w.split(':=', 1) for w in words if ':=' in w)
    if len(positional) == 1:
        return Path(positional[0]), arguments
    if len(positional) == 2:
        return find_launch_file(positional[0], positional[1]), arguments
    raise CliError('give a launch file, or a package and a launch file name, then '
                   'name:=value arguments')


def _log_path() -> Path:
    base = Path(os.environ.get('ROS_LOG_DIR') or
                Path(os.environ.get('ROS_HOME', Path.home() / '.ros')) / 'log')
    return base / f'bifr_launch_{time.strftime("%Y-%m-%d-%H-%M-%S")}_{os.getpid()}' / 'launch.log'


def _show_args(plan: LaunchPlan) -> None:
    print("Arguments (pass arguments as '<name>:=<value>'):")
    for argument in plan.arguments:
        print(f"\n    '{argument.name}':")
        print(f'        {argument.description or "no description given"}')
        if argument.choices:
            print(f"        Valid choices are: {', '.join(argument.choices)}")
        print(f"        (default: '{argument.default}')" if argument.default is not None
              else '        (required)')


def run(args: argparse.Namespace) -> int:
    """Run the launch file until its processes end or SIGINT/SIGTERM."""
    try:
        path, arguments = _split_words(args.words)
        plan = load(path, arguments, listing=args.show_args)
    except LaunchError as error:
        raise CliError(str(error)) from error
    if args.show_args:
        _show_args(plan)
        return 0
    if args.print_plan:
        for spec in plan.processes:
            print(f'{spec.name}: {shlex.join(spec.argv)}')
        return 0
    if not plan.processes:
        raise CliError(f'{path} starts no process')
    try:
        # The user's domain, discovery range and static peers pass on to every process.
        network_settings(os.environ)
    except NetworkSettingsError as error:
        raise BadEnvironment(str(error)) from error
    with StopRequest() as stop:
        runner = LaunchRunner(plan.processes, _log_path(), args.sigterm_timeout,
                              args.sigkill_timeout)
        return runner.run(stop)
