"""``bifr strobe F``: enter the stroboscope's reading (Hz) into the stroboscope node
(``source:=manual``) through its service ``stroboscope/enter_reading``."""

from __future__ import annotations

import argparse
import time

from bifr_bench.cli.errors import CliError, finite_float
from bifr_bench.cli.graph import command_node
from bifr_bench.topics import STROBOSCOPE_ENTER_READING, absolute

SERVICE = absolute(STROBOSCOPE_ENTER_READING)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('frequency', type=finite_float,
                        help='the flapping frequency read off the stroboscope, Hz')
    parser.add_argument('--service', default=SERVICE,
                        help=f"the node's service (default {SERVICE})")
    parser.add_argument('--timeout', type=finite_float, default=10.0,
                        help='s to wait for the node (default 10)')
    parser.set_defaults(run=run)


def run(parsed: argparse.Namespace) -> int:
    from bifr_bench.ros.service_call import ServiceCall
    from bifr_msgs.srv import EnterStroboscopeReading

    with command_node('bifr_strobe') as command:
        client = command.node.create_client(EnterStroboscopeReading, parsed.service)
        deadline = time.monotonic() + parsed.timeout
        while not client.service_is_ready():
            if time.monotonic() > deadline or not command.running():
                raise CliError(f'no stroboscope node offers {parsed.service} (is it running '
                               f'with source:=manual?)')
            command.executor.spin_once(timeout_sec=0.05)
        call = ServiceCall(client, EnterStroboscopeReading.Request(frequency=parsed.frequency))
        while not call.done():
            if time.monotonic() > deadline or not command.running():
                raise CliError(f'{parsed.service} did not answer within {parsed.timeout:g} s')
            command.executor.spin_once(timeout_sec=0.05)
        response = call.result()
        if not response.success:
            raise CliError(response.message)
        print(response.message, flush=True)
    return 0
