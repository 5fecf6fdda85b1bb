"""ServiceCall against real servers in real processes: an answer that never comes is asked
again, a prompt one is not, and the bench's motor service answers a repeat as one call."""

from __future__ import annotations

import re
import sys
import time
from pathlib import Path

import pytest
from std_srvs.srv import Trigger

from bifr_bench.ros.service_call import ServiceCall
from bifr_bench.testing import GraphProbe, ManagedProcess, node_command

# A Trigger server 'held' that answers 'request N'; with HOLD > 0 it answers the first
# request only HOLD s later (or when it stops), while answering the others at once: to its
# client, the first answer is lost.
SERVER = """
import sys, threading, rclpy
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from std_srvs.srv import Trigger

hold, release, count = float(sys.argv[1]), threading.Event(), [0]

def answer(request, response):
    count[0] += 1
    n = count[0]
    if n == 1 and hold > 0:
        release.wait(hold)
    response.success, response.message = True, f'request {n}'
    return response

rclpy.init()
node = rclpy.create_node('held_server')
node.create_service(Trigger, 'held', answer, callback_group=ReentrantCallbackGroup())
executor = MultiThreadedExecutor(num_threads=2)
executor.add_node(node)
try:
    executor.spin()
except (KeyboardInterrupt, ExternalShutdownException):
    pass
finally:
    release.set()
"""


def _server(log_dir: Path, hold: float) -> ManagedProcess:
    return ManagedProcess([sys.executable, '-c', SERVER, str(hold)], log_dir / 'server.log')


def test_an_answer_that_does_not_come_is_asked_again(log_dir: Path) -> None:
    with _server(log_dir, hold=120), GraphProbe() as probe:
        client = probe.node.create_client(Trigger, '/held')
        probe.spin_until(client.service_is_ready, 30, 'the held server')
        start = time.monotonic()
        call = ServiceCall(client, Trigger.Request(), resend_period=0.5)
        probe.spin_until(call.done, 30, 'an answer')
        elapsed = time.monotonic() - start
        answer = call.result()
    # The first request is held: a later one answered, no sooner than one resend period.
    assert answer.success and answer.message != 'request 1', answer.message
    assert call.sends >= 2 and elapsed >= 0.5


def test_a_prompt_answer_is_asked_once(log_dir: Path) -> None:
    with _server(log_dir, hold=0), GraphProbe() as probe:
        client = probe.node.create_client(Trigger, '/held')
        probe.spin_until(client.service_is_ready, 30, 'the server')
        # A first call, until its answer gets here: then the server has matched this client.
        # (Its first answer can be lost so: it was, once in a fresh-clone run beside a CPU
        # hog, and the server logged "client will not receive response".)
        first = ServiceCall(client, Trigger.Request())
        probe.spin_until(first.done, 30, 'the first answer')
        call = ServiceCall(client, Trigger.Request(), resend_period=20)
        probe.spin_until(call.done, 30, 'an answer')
        assert call.sends == 1
        # The server saw every request of the first call before this one.
        assert call.result().message == f'request {first.sends + 1}'


def test_result_before_an_answer_and_a_bad_period_are_refused() -> None:
    with GraphProbe() as probe:
        client = probe.node.create_client(Trigger, '/nobody')
        with pytest.raises(ValueError, match=r'resend_period = 0: must be > 0 s'):
            ServiceCall(client, Trigger.Request(), resend_period=0)
        with pytest.raises(RuntimeError, match='/nobody: no answer yet'):
            ServiceCall(client, Trigger.Request()).result()


def test_the_motor_service_answers_a_repeat_as_one_call(log_dir: Path) -> None:
    """A start or a stop asked again (its answer lost) succeeds, saying what happened."""
    command = node_command('bench_sim', {'autostart': False})
    with ManagedProcess(command, log_dir / 'bench_sim.log'), GraphProbe() as probe:
        start = probe.node.create_client(Trigger, '/bench_sim/start_motor')
        stop = probe.node.create_client(Trigger, '/bench_sim/stop_motor')
        probe.spin_until(lambda: start.service_is_ready() and stop.service_is_ready(), 30,
                         'the motor services')
        calls = []
        for client in (stop, start, start, stop, stop, start):
            calls.append(ServiceCall(client, Trigger.Request()))
            probe.spin_until(calls[-1].done, 30, f'the answer of {client.srv_name}')
    answers = [c.result() for c in calls]
    assert [a.success for a in answers] == [False, True, True, True, True, False], answers
    messages = [a.message for a in answers]
    assert messages[0] == 'the motor is not running: it has not started'
    # A call sent twice (its first answer lost) may hear the repeat's answer.
    started = re.fullmatch(r'(motor started at|the motor is running since) bench time (\S+) s',
                           messages[1])
    assert started and (calls[1].sends > 1 or started[1] == 'motor started at'), messages
    assert messages[2] == f'the motor is running since bench time {started[2]} s'
    stopped = re.fullmatch(r'(motor stopped at|the motor stopped at) bench time (\S+) s',
                           messages[3])
    assert stopped and (calls[3].sends > 1 or stopped[1] == 'motor stopped at'), messages
    assert messages[4] == f'the motor stopped at bench time {stopped[2]} s'
    assert messages[5] == (f'the motor stopped for good at bench time {stopped[2]} s '
                           '(a run starts it once)')
